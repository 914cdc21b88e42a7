/*
 * Built-in dense kernels (see linalg_builtin.h): one-sided Jacobi SVD and cyclic Jacobi for
 * symmetric eigenproblems, the back end of linalg.h without LAPACK.
 *
 * Everything works on one POI_MAXN² scratch matrix on the stack (frames of 6.0–6.4 KiB
 * on x86-64 and Cortex-M, measured by tools/stack-usage.sh) and the
 * caller's outputs, or for poi_jacobi_svd_inplace on the caller's matrix itself; nothing
 * allocates. Inputs are first scaled by a power of two so that
 * the largest entry lies in [0.5, 1): exact, and it keeps squared norms clear of overflow
 * and underflow for matrices of any magnitude.
 */
#include <float.h>
#include <math.h>
#include <string.h>

#include "internal.h"
#include "linalg_builtin.h"

#define MAX_SWEEPS 60   /* Jacobi converges quadratically: 6–12 sweeps at n ≤ 27 */

/* The exponent e with max|A| · 2⁻ᵉ in [0.5, 1); 0 for a zero matrix. */
static int scale_exponent(const double *A, int count)
{
    double amax = 0.0;
    int i, e = 0;
    for (i = 0; i < count; i++)
        amax = fmax(amax, fabs(A[i]));
    if (amax > 0.0)
        (void)frexp(amax, &e);
    return e;
}

static void set_identity(int n, double *Q)
{
    int i;
    memset(Q, 0, sizeof(double) * (size_t)n * (size_t)n);
    for (i = 0; i < n; i++)
        Q[i * n + i] = 1.0;
}

static void transpose_square(int n, double *Q)
{
    int i, j;
    for (i = 0; i < n; i++)
        for (j = i + 1; j < n; j++) {
            double t = Q[i * n + j];
            Q[i * n + j] = Q[j * n + i];
            Q[j * n + i] = t;
        }
}

/* tan of the smaller rotation angle: the root of t² + 2ζt − 1 = 0 of least magnitude,
 * sign(ζ) / (|ζ| + √(1 + ζ²)); for huge ζ, 1/(2ζ) (ζ² would overflow) */
static double small_root(double zeta)
{
    double z = fabs(zeta);
    double t = z < 1e150 ? 1.0 / (z + sqrt(1.0 + z * z)) : 0.5 / z;
    return zeta >= 0.0 ? t : -t;
}

/* Plane rotation of rows x, y (length len): x := c x − s y, y := s x + c y. */
static void rotate_rows(double *x, double *y, int len, double c, double s)
{
    int k;
    for (k = 0; k < len; k++) {
        double a = x[k], b = y[k];
        x[k] = c * a - s * b;
        y[k] = s * a + c * b;
    }
}

static void swap_rows(double *x, double *y, int len)
{
    int k;
    for (k = 0; k < len; k++) {
        double t = x[k];
        x[k] = y[k];
        y[k] = t;
    }
}

/* ---- SVD -------------------------------------------------------------------------------- */

/*
 * Hestenes: rotate pairs of the c rows of G (each of length r) until all are mutually
 * orthogonal, applying the same rotations to the rows of Q (c×c) when given, so that
 * G = Q G₀ throughout. A pair counts as orthogonal when |gᵢ·gⱼ| ≤ tol ‖gᵢ‖ ‖gⱼ‖: the
 * relative criterion, which keeps even tiny singular values accurate. Returns 0 when
 * converged.
 */
static double dot(const double *x, const double *y, int len)
{
    double d = 0.0;
    int k;
    for (k = 0; k < len; k++)
        d += x[k] * y[k];
    return d;
}

static int orthogonalize_rows(int c, int r, double *G, double *Q)
{
    const double tol = DBL_EPSILON * (double)r;
    double nrm[POI_MAXN], floor2 = 0.0;
    int sweep, i, j, k;
    /* A row that has to be rotated while its norm is below ε²‖A‖ is rounding noise of a
     * zero singular value (rank-deficient A): rotating it only makes new noise of ε times
     * its size in a random direction, for ever. It is set to zero instead, and its
     * singular vector is completed later. */
    for (k = 0; k < c * r; k++)
        floor2 += G[k] * G[k];
    floor2 *= DBL_EPSILON * DBL_EPSILON * DBL_EPSILON * DBL_EPSILON;
    for (sweep = 0; sweep < MAX_SWEEPS; sweep++) {
        int rotated = 0;
        /* squared row norms, recomputed each sweep and updated by the rotations in
         * between (one dot product per pair instead of three) */
        for (k = 0; k < c; k++)
            nrm[k] = dot(G + k * r, G + k * r, r);
        for (i = 0; i < c - 1; i++)
            for (j = i + 1; j < c; j++) {
                double *gi = G + i * r, *gj = G + j * r;
                double a = nrm[i], b = nrm[j], g, zeta, t, cs, sn;
                if (a == 0.0 || b == 0.0)
                    continue;
                g = dot(gi, gj, r);
                if (!(fabs(g) > tol * sqrt(a * b)))
                    continue;
                rotated = 1;
                if (a <= floor2 || b <= floor2) {
                    k = a <= b ? i : j;
                    memset(G + k * r, 0, sizeof(double) * (size_t)r);
                    nrm[k] = 0.0;
                    continue;
                }
                /* the rotation making the new pair orthogonal */
                zeta = (b - a) / (2.0 * g);
                t = small_root(zeta);
                cs = 1.0 / sqrt(1.0 + t * t);
                sn = cs * t;
                rotate_rows(gi, gj, r, cs, sn);
                if (Q)
                    rotate_rows(Q + i * c, Q + j * c, c, cs, sn);
                /* ‖gᵢ‖² − t g and ‖gⱼ‖² + t g; recomputed where the update cancels */
                nrm[i] = a - t * g;
                nrm[j] = b + t * g;
                if (!(nrm[i] > 0.25 * a))
                    nrm[i] = dot(gi, gi, r);
                if (!(nrm[j] > 0.25 * b))
                    nrm[j] = dot(gj, gj, r);
            }
        if (!rotated)
            return 0;
    }
    return 1;
}

/*
 * Rows 0..have−1 of the d×d row-major B are orthonormal; fill rows have..d−1 so that B is
 * orthogonal. Each new row starts from the unit vector eₚ least covered by the rows so far
 * (its residual is ≥ 1/d), orthogonalized twice (Gram–Schmidt needs the second pass).
 */
static void complete_basis(int d, int have, double *B)
{
    int k, i, j, pass;
    for (k = have; k < d; k++) {
        double *v = B + k * d, best = HUGE_VAL, nv;
        int p = 0;
        for (j = 0; j < d; j++) {
            double cover = 0.0;
            for (i = 0; i < k; i++)
                cover += B[i * d + j] * B[i * d + j];
            if (cover < best) {
                best = cover;
                p = j;
            }
        }
        memset(v, 0, sizeof(double) * (size_t)d);
        v[p] = 1.0;
        for (pass = 0; pass < 2; pass++)
            for (i = 0; i < k; i++) {
                const double *b = B + i * d;
                double h = 0.0;
                for (j = 0; j < d; j++)
                    h += b[j] * v[j];
                for (j = 0; j < d; j++)
                    v[j] -= h * b[j];
            }
        nv = poi_norm(v, (size_t)d);
        for (j = 0; j < d; j++)
            v[j] /= nv;
    }
}

/*
 * The SVD from the c = min(m, n) rows of G (each of length r = max(m, n)): the rows of Aᵀ
 * (m ≥ n) or of A (m < n), scaled by 2⁻ᵉ. Orthogonalizing them, G = Q G₀ = diag(s) Bᵀ:
 * for m ≥ n, Q = Vt and the normalized rows of G are the columns of U; for m < n, Q = Uᵀ
 * and the normalized rows of G are the rows of Vt. G is overwritten.
 */
static po_status svd_of_rows(int m, int n, double *G, int e, double *s, double *U, double *Vt)
{
    const int tall = m >= n, r = tall ? m : n, c = tall ? n : m;
    double *Q = tall ? Vt : U, *B = tall ? U : Vt;
    int j, k, have;
    if (Q)
        set_identity(c, Q);
    if (orthogonalize_rows(c, r, G, Q) != 0)
        return PO_ELAPACK;
    for (k = 0; k < c; k++)
        s[k] = poi_norm(G + k * r, (size_t)r);
    /* descending order (selection sort: c ≤ 27) */
    for (k = 0; k < c; k++) {
        int best = k;
        for (j = k + 1; j < c; j++)
            if (s[j] > s[best])
                best = j;
        if (best != k) {
            double t = s[k];
            s[k] = s[best];
            s[best] = t;
            swap_rows(G + k * r, G + best * r, r);
            if (Q)
                swap_rows(Q + k * c, Q + best * c, c);
        }
    }
    if (B) {
        /* singular values below ~1e-140 of the largest have lost their direction to
         * underflow: their vectors are completed like the missing ones */
        for (have = 0; have < c && s[have] > 1e-140; have++)
            for (j = 0; j < r; j++)
                B[have * r + j] = G[have * r + j] / s[have];
        complete_basis(r, have, B);
    }
    if (U)
        transpose_square(m, U);
    for (k = 0; k < c; k++)
        s[k] = ldexp(s[k], e);
    return PO_OK;
}

po_status poi_jacobi_svd(int m, int n, const double *A, double *s, double *U, double *Vt)
{
    double G[POI_MAXN * POI_MAXN];
    const int tall = m >= n, r = tall ? m : n;
    int i, j, e;
    if (m < 1 || n < 1 || m > POI_MAXN || n > POI_MAXN || !A || !s)
        return PO_EINVAL;
    if (!poi_finite(A, (size_t)m * (size_t)n))
        return PO_ENONFINITE;
    e = scale_exponent(A, m * n);
    for (i = 0; i < m; i++)
        for (j = 0; j < n; j++)
            G[tall ? j * r + i : i * r + j] = ldexp(A[i * n + j], -e);
    return svd_of_rows(m, n, G, e, s, U, Vt);
}

/* Transpose the row-major m×n matrix A in place into the row-major n×m Aᵀ: entry k = i n + j
 * moves to j m + i; each cycle of that permutation is followed once (a bit per entry). */
static void transpose_in_place(int m, int n, double *A)
{
    unsigned char moved[(POI_MAXN * POI_MAXN + 7) / 8];
    const int mn = m * n;
    int k0;
    if (m == n) {
        transpose_square(n, A);
        return;
    }
    memset(moved, 0, sizeof moved);
    for (k0 = 1; k0 < mn - 1; k0++) { /* entries 0 and mn − 1 stay */
        double v;
        int k = k0;
        if (moved[k0 >> 3] & (1u << (k0 & 7)))
            continue;
        v = A[k0];
        do {
            int dst = (k % n) * m + k / n;
            double t = A[dst];
            A[dst] = v;
            v = t;
            moved[dst >> 3] |= (unsigned char)(1u << (dst & 7));
            k = dst;
        } while (k != k0);
    }
}

po_status poi_jacobi_svd_inplace(int m, int n, double *A, double *s, double *U, double *Vt)
{
    int k, e;
    if (m < 1 || n < 1 || m > POI_MAXN || n > POI_MAXN || !A || !s)
        return PO_EINVAL;
    if (!poi_finite(A, (size_t)m * (size_t)n))
        return PO_ENONFINITE;
    e = scale_exponent(A, m * n);
    /* the rows to orthogonalize, as poi_jacobi_svd builds them in its scratch G */
    if (m >= n)
        transpose_in_place(m, n, A);
    for (k = 0; k < m * n; k++)
        A[k] = ldexp(A[k], -e);
    return svd_of_rows(m, n, A, e, s, U, Vt);
}

/* ---- symmetric eigenproblem ------------------------------------------------------------- */

po_status poi_jacobi_eig_sym(int n, const double *A, double *w, double *Z)
{
    double a[POI_MAXN * POI_MAXN], norm = 0.0, floor_;
    int i, j, k, p, q, e, sweep, converged = 0;
    if (n < 1 || n > POI_MAXN || !A || !w)
        return PO_EINVAL;
    for (i = 0; i < n; i++)
        if (!poi_finite(A + i * n + i, (size_t)(n - i)))
            return PO_ENONFINITE;
    for (i = 0; i < n; i++)
        for (j = i; j < n; j++)
            norm = fmax(norm, fabs(A[i * n + j]));
    e = 0;
    if (norm > 0.0)
        (void)frexp(norm, &e);
    norm = 0.0;
    /* the upper triangle, mirrored (what LAPACK's dsyev reads of the row-major matrix) */
    for (i = 0; i < n; i++)
        for (j = i; j < n; j++) {
            a[i * n + j] = a[j * n + i] = ldexp(A[i * n + j], -e);
            norm += (i == j ? 1.0 : 2.0) * a[i * n + j] * a[i * n + j];
        }
    /* off-diagonal entries this small change no eigenvalue or vector at working
     * precision; the absolute floor makes the iteration end also for zero eigenvalues */
    floor_ = DBL_EPSILON * DBL_EPSILON * sqrt(norm);
    if (Z)
        set_identity(n, Z);
    for (sweep = 0; sweep < MAX_SWEEPS && !converged; sweep++) {
        converged = 1;
        for (p = 0; p < n - 1; p++)
            for (q = p + 1; q < n; q++) {
                double apq = a[p * n + q], theta, t, c, s;
                if (fabs(apq) <= floor_ ||
                    fabs(apq) <= DBL_EPSILON * sqrt(fabs(a[p * n + p] * a[q * n + q])))
                    continue;
                converged = 0;
                /* the rotation that zeroes a_pq: tan of the smaller angle */
                theta = (a[q * n + q] - a[p * n + p]) / (2.0 * apq);
                t = small_root(theta);
                c = 1.0 / sqrt(1.0 + t * t);
                s = t * c;
                a[p * n + p] -= t * apq;
                a[q * n + q] += t * apq;
                a[p * n + q] = a[q * n + p] = 0.0;
                for (k = 0; k < n; k++) {
                    double g, h;
                    if (k == p || k == q)
                        continue;
                    g = a[k * n + p];
                    h = a[k * n + q];
                    a[k * n + p] = a[p * n + k] = c * g - s * h;
                    a[k * n + q] = a[q * n + k] = s * g + c * h;
                }
                /* Z holds Vᵀ: the columns p, q of V are its rows */
                if (Z)
                    rotate_rows(Z + p * n, Z + q * n, n, c, s);
            }
    }
    if (!converged)
        return PO_ELAPACK;
    for (k = 0; k < n; k++)
        w[k] = a[k * n + k];
    for (k = 0; k < n; k++) {
        int best = k;
        for (j = k + 1; j < n; j++)
            if (w[j] < w[best])
                best = j;
        if (best != k) {
            double t = w[k];
            w[k] = w[best];
            w[best] = t;
            if (Z)
                swap_rows(Z + k * n, Z + best * n, n);
        }
    }
    for (k = 0; k < n; k++)
        w[k] = ldexp(w[k], e);
    return PO_OK;
}
