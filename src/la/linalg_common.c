/*
 * Back-end independent parts of the linear algebra layer (see linalg.h): 3×3 RQ, small LU
 * and Cholesky solves, the streaming QR accumulator and its null vector.
 */
#include <float.h>
#include <math.h>
#include <string.h>

#include "internal.h"
#include "linalg.h"
#include "small_tmpl.h"

int poi_cholesky(int n, double *A)
{
    return poi_chol_lower(n, A);
}

void poi_cholesky_solve(int n, const double *G, double *b)
{
    int i, k;
    for (i = 0; i < n; i++) {
        double s = b[i];
        for (k = 0; k < i; k++)
            s -= G[n * i + k] * b[k];
        b[i] = s / G[n * i + i];
    }
    for (i = n - 1; i >= 0; i--) {
        double s = b[i];
        for (k = i + 1; k < n; k++)
            s -= G[n * k + i] * b[k];
        b[i] = s / G[n * i + i];
    }
}

/* ---- 3×3 RQ by Givens rotations ------------------------------------------------------ */

/* Right-multiply M (3×3) by the rotation G on columns p, q with M[r][p] := 0. */
static void givens_right(double M[9], double Q[9], int r, int p, int q)
{
    double a = M[3 * r + p], b = M[3 * r + q], h = hypot(a, b), c, s;
    int i;
    if (h == 0.0)
        return;
    c = b / h;
    s = a / h;
    for (i = 0; i < 3; i++) {
        double mp = M[3 * i + p], mq = M[3 * i + q];
        M[3 * i + p] = c * mp - s * mq;
        M[3 * i + q] = s * mp + c * mq;
    }
    /* Q := Gᵀ Q, so that M_original = M_current Q throughout */
    for (i = 0; i < 3; i++) {
        double qp = Q[3 * p + i], qq = Q[3 * q + i];
        Q[3 * p + i] = c * qp - s * qq;
        Q[3 * q + i] = s * qp + c * qq;
    }
}

void poi_rq3(const double M[9], double K[9], double Q[9])
{
    double A[9], R[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
    double d0, d1, d2;
    int i;
    memcpy(A, M, sizeof A);
    givens_right(A, R, 2, 1, 2); /* zero (2,1) */
    givens_right(A, R, 2, 0, 2); /* zero (2,0) */
    givens_right(A, R, 1, 0, 1); /* zero (1,0) */
    A[3] = A[6] = A[7] = 0.0;
    /* K[0], K[4] ≥ 0 by D = diag(d0, d1, d0·d1): det D = +1 keeps det Q = +1 */
    d0 = A[0] < 0.0 ? -1.0 : 1.0;
    d1 = A[4] < 0.0 ? -1.0 : 1.0;
    d2 = d0 * d1;
    for (i = 0; i < 3; i++) {
        A[3 * i + 0] *= d0;
        A[3 * i + 1] *= d1;
        A[3 * i + 2] *= d2;
        R[0 + i] *= d0;
        R[3 + i] *= d1;
        R[6 + i] *= d2;
    }
    memcpy(K, A, sizeof A);
    memcpy(Q, R, sizeof R);
}

/* ---- small dense solve ----------------------------------------------------------------- */

po_status poi_solve(int n, double *A, double *b)
{
    int i, j, k;
    double amax = 0.0;
    if (n < 1 || n > POI_MAXN || !A || !b)
        return PO_EINVAL;
    for (i = 0; i < n * n; i++)
        amax = fmax(amax, fabs(A[i]));
    if (!(amax > 0.0))
        return PO_EDEGENERATE;
    for (k = 0; k < n; k++) {
        int piv = k;
        double best = fabs(A[k * n + k]);
        for (i = k + 1; i < n; i++)
            if (fabs(A[i * n + k]) > best) {
                best = fabs(A[i * n + k]);
                piv = i;
            }
        if (!(best > 64.0 * DBL_EPSILON * amax))
            return PO_EDEGENERATE;
        if (piv != k) {
            for (j = 0; j < n; j++) {
                double t = A[k * n + j];
                A[k * n + j] = A[piv * n + j];
                A[piv * n + j] = t;
            }
            { double t = b[k]; b[k] = b[piv]; b[piv] = t; }
        }
        for (i = k + 1; i < n; i++) {
            double f = A[i * n + k] / A[k * n + k];
            if (f == 0.0)
                continue;
            for (j = k; j < n; j++)
                A[i * n + j] -= f * A[k * n + j];
            b[i] -= f * b[k];
        }
    }
    for (i = n - 1; i >= 0; i--) {
        double s = b[i];
        for (j = i + 1; j < n; j++)
            s -= A[i * n + j] * b[j];
        b[i] = s / A[i * n + i];
    }
    return PO_OK;
}

/* ---- streaming QR ------------------------------------------------------------------------ */

void poi_qr_init(poi_qr *q, int n)
{
    q->n = n;
    q->rows = 0;
    memset(q->R, 0, sizeof(double) * (size_t)n * (size_t)n);
}

void poi_qr_add(poi_qr *q, const double *row)
{
    double r[POI_MAXN];
    memcpy(r, row, sizeof(double) * (size_t)q->n);
    poi_qr_add_inplace(q, r);
}

void poi_qr_add_inplace(poi_qr *q, double *r)
{
    poi_qr_update(q->n, q->R, r);
    q->rows++;
}

void poi_qr_update(int n, double *R, double *r)
{
    int k, j;
    for (k = 0; k < n; k++) {
        double *Rk = R + (size_t)k * (size_t)n;
        double a = Rk[k], b = r[k], h, c, s;
        if (b == 0.0)
            continue;
        /* √(a² + b²) directly where the squares can neither overflow nor underflow (hypot
         * costs several times as much, and this runs n times a row) */
        h = fabs(a) < 1e150 && fabs(b) < 1e150 && (fabs(a) > 1e-150 || fabs(b) > 1e-150)
                ? sqrt(a * a + b * b)
                : hypot(a, b);
        c = a / h;
        s = b / h;
        Rk[k] = h;
        r[k] = 0.0;
        for (j = k + 1; j < n; j++) {
            double x = Rk[j], y = r[j];
            Rk[j] = c * x + s * y;
            r[j] = c * y - s * x;
        }
    }
}

/* ---- normal equations: when to leave them (see linalg.h) --------------------------------- */

int poi_normal_accurate(double lam2, double tr, double tol)
{
    return isfinite(tr) && tr > 0.0 && lam2 > 0.0 && DBL_EPSILON * tr <= tol * lam2;
}

/* vᵀ N v for the n×n N */
static double quad_form(int n, const double *N, const double *v)
{
    double q = 0.0;
    int i, j;
    for (i = 0; i < n; i++) {
        double r = 0.0;
        for (j = 0; j < n; j++)
            r += N[n * i + j] * v[j];
        q += v[i] * r;
    }
    return q;
}

/* u := u − (vᵀu) v, then ‖u‖ = 1; returns the norm before scaling */
static double deflate_unit(int n, const double *v, double *u)
{
    double c = 0.0, nu;
    int i;
    for (i = 0; i < n; i++)
        c += u[i] * v[i];
    for (i = 0; i < n; i++)
        u[i] -= c * v[i];
    nu = poi_norm(u, (size_t)n);
    if (nu > 0.0)
        for (i = 0; i < n; i++)
            u[i] /= nu;
    return nu;
}

double poi_normal_lam2(int n, const double *N, const double *v, double *G)
{
    double u[POI_MAXN], tr = 0.0;
    int i, it;
    for (i = 0; i < n; i++)
        tr += N[(n + 1) * i];
    if (!(tr > 0.0) || !isfinite(tr))
        return 0.0;
    memcpy(G, N, sizeof(double) * (size_t)n * (size_t)n);
    for (i = 0; i < n; i++)
        G[(n + 1) * i] += 1e-13 * tr;
    if (!poi_cholesky(n, G))
        return 0.0;
    for (i = 0; i < n; i++)
        u[i] = cos(0.3 + 1.3 * i); /* a fixed start in general position */
    for (it = 0; it < 4; it++) {
        if (!(deflate_unit(n, v, u) > 0.0))
            return 0.0;
        poi_cholesky_solve(n, G, u);
    }
    if (!(deflate_unit(n, v, u) > 0.0) || !poi_finite(u, (size_t)n))
        return 0.0;
    return quad_form(n, N, u);
}

/* x := (RᵀR)⁻¹ x for the n×n upper triangular R, diagonal entries below `tiny` in
 * magnitude taken as ±tiny (a perturbation of R far below its rounding) */
static void rtr_solve(int n, const double *R, double tiny, double *x)
{
    int i, k;
    for (i = 0; i < n; i++) { /* Rᵀ y = x */
        double s = x[i], d = R[(n + 1) * i];
        for (k = 0; k < i; k++)
            s -= R[n * k + i] * x[k];
        x[i] = s / (fabs(d) > tiny ? d : copysign(tiny, d));
    }
    for (i = n - 1; i >= 0; i--) { /* R x = y */
        double s = x[i], d = R[(n + 1) * i];
        for (k = i + 1; k < n; k++)
            s -= R[n * i + k] * x[k];
        x[i] = s / (fabs(d) > tiny ? d : copysign(tiny, d));
    }
}

/* ‖R u‖ for the n×n upper triangular R */
static double r_norm_of(int n, const double *R, const double *u)
{
    double r[POI_MAXN];
    int i, k;
    for (i = 0; i < n; i++) {
        double s = 0.0;
        for (k = i; k < n; k++)
            s += R[n * i + k] * u[k];
        r[i] = s;
    }
    return poi_norm(r, (size_t)n);
}

po_status poi_qr_null(int n, double *R, double *Vt, double *v)
{
    double u[POI_MAXN], nr, tiny, dmin = HUGE_VAL;
    int i, it, kmin = 0;
    po_status st;
    nr = poi_norm(R, (size_t)n * (size_t)n); /* ‖R‖_F = ‖A‖_F ≥ σ1 */
    if (!(nr > 0.0) || !isfinite(nr))
        return PO_EDEGENERATE;
    tiny = 1e-2 * DBL_EPSILON * nr;
    /* start: R⁻¹ e_k with k the smallest diagonal entry, the classical "fix the best
     * determined coordinates" solution, exact for exact data of rank n − 1 */
    for (i = 0; i < n; i++)
        if (fabs(R[(n + 1) * i]) < dmin) {
            dmin = fabs(R[(n + 1) * i]);
            kmin = i;
        }
    memset(v, 0, sizeof(double) * (size_t)n);
    v[kmin] = 1.0;
    rtr_solve(n, R, tiny, v);
    for (it = 0; it < 30; it++) {
        double dv = 0.0, c = 0.0, nv;
        memcpy(u, v, sizeof(double) * (size_t)n);
        nv = poi_norm(u, (size_t)n);
        if (!(nv > 0.0) || !isfinite(nv))
            break;
        for (i = 0; i < n; i++)
            u[i] /= nv;
        memcpy(v, u, sizeof(double) * (size_t)n);
        rtr_solve(n, R, tiny, u);
        nv = poi_norm(u, (size_t)n);
        if (!(nv > 0.0) || !isfinite(nv))
            break;
        for (i = 0; i < n; i++)
            c += u[i] * v[i];
        for (i = 0; i < n; i++) {
            double w = (c < 0.0 ? -u[i] : u[i]) / nv;
            dv = fmax(dv, fabs(w - v[i]));
            v[i] = w;
        }
        if (dv < 4.0 * DBL_EPSILON)
            break;
    }
    if (it < 30 && poi_finite(v, (size_t)n)) {
        /* σ_{n−1} from above: inverse iteration orthogonal to v from a fixed start */
        for (i = 0; i < n; i++)
            u[i] = cos(0.3 + 1.3 * i);
        for (it = 0; it < 4; it++) {
            if (!(deflate_unit(n, v, u) > 0.0))
                break;
            rtr_solve(n, R, tiny, u);
        }
        if (it == 4 && deflate_unit(n, v, u) > 0.0 && poi_finite(u, (size_t)n))
            return r_norm_of(n, R, u) > POI_RANK_TOL * nr ? PO_OK : PO_EDEGENERATE;
    }
    /* no clear gap between σ_n and σ_{n−1} (or no finite iterate): the SVD of R */
    {
        double sv[POI_MAXN];
        if ((st = poi_svd_inplace(n, n, R, sv, NULL, Vt)) != PO_OK)
            return st;
        if (!(sv[n - 2] > POI_RANK_TOL * sv[0]))
            return PO_EDEGENERATE;
        memcpy(v, Vt + (size_t)(n - 1) * (size_t)n, sizeof(double) * (size_t)n);
    }
    return PO_OK;
}
