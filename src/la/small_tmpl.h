/*
 * The small dense kernels, one source for every size: define LA_N (the order of the
 * matrices) before each inclusion, as relative_schur.h does; the functions get the size
 * as a suffix (poi_chol_9, poi_jacobi_4, ...). They are static inline, so each caller
 * compiles only the sizes and kernels it uses, with fixed loop bounds the compiler
 * unrolls and vectorises (the 8-point F, the robust F refit and the 27×27 trifocal
 * normal equations are hot paths), and nothing calls LAPACK where the copies these
 * replace did not. All matrices row-major N×N. Private: not installed; the part of the
 * file without LA_N has an include guard, the sized part by design none.
 *
 * Which kernel for what:
 *   poi_chol_N, poi_chol_solve_N     Cholesky factor and solve (SPD systems, shifted normal
 *                                    matrices)
 *   poi_ldl_factor_N, poi_ldl_solve_N pivoted LDLᵀ with a pivot floor (for a shift so small
 *                                    that the unpivoted factor may break down)
 *   poi_jacobi_N                     symmetric eigen decomposition (cyclic Jacobi, sorted,
 *                                    optional warm start)
 *   poi_inverse_iter_N, poi_lam2_N   smallest eigenvector by inverse iteration on either
 *                                    factor, and an estimate of λ2 from above
 *   poi_smallest_eig_N               the full eigensolver, the fallback of the iteration
 *   poi_nullvec_N                    the null vector of a small m×N matrix (SVD in place)
 *   poi_nullvec_adj_4, poi_adj_4     4×4 only: the least-squares null vector by the adjugate
 *   poi_quad_N, poi_dot_N, poi_unit_N  vᵀMv, aᵀb, v/‖v‖
 */
#ifndef PORIENT_LA_SMALL_TMPL_H
#define PORIENT_LA_SMALL_TMPL_H

#include <math.h>
#include <string.h>

#include "internal.h"
#include "linalg.h"

#define POI_LA_CAT2(a, b) a##_##b
#define POI_LA_CAT(a, b) POI_LA_CAT2(a, b)
#define POI_LA(name) POI_LA_CAT(name, LA_N)

/* x := M⁻¹ x with a factor of M (poi_chol_step_N or poi_ldl_step_N), for the iterations */
typedef void (*poi_la_solve_fn)(const void *factor, double *x);

/*
 * The Cholesky factor A = L Lᵀ of a symmetric positive definite n×n A in place, L in the
 * lower triangle (the upper one left as it was), reading A's lower triangle; 0 if A is not
 * positive definite (a pivot ≤ 0 or NaN). The one factor of the library: poi_cholesky
 * (linalg_common.c) for any n, poi_chol_N below with n fixed (inlined, so its loops have
 * constant bounds).
 */
static inline int poi_chol_lower(int n, double *A)
{
    int i, j, k;
    for (j = 0; j < n; j++) {
        double d = A[n * j + j];
        for (k = 0; k < j; k++)
            d -= A[n * j + k] * A[n * j + k];
        if (!(d > 0.0))
            return 0;
        d = sqrt(d);
        A[n * j + j] = d;
        for (i = j + 1; i < n; i++) {
            double s = A[n * i + j];
            for (k = 0; k < j; k++)
                s -= A[n * i + k] * A[n * j + k];
            A[n * i + j] = s / d;
        }
    }
    return 1;
}

#endif /* PORIENT_LA_SMALL_TMPL_H */

/* without LA_N only the part above (poi_chol_lower, for poi_cholesky) */
#ifdef LA_N

/* aᵀb, summed in index order */
static inline double POI_LA(poi_dot)(const double *a, const double *b)
{
    double s = 0.0;
    int i;
    for (i = 0; i < LA_N; i++)
        s += a[i] * b[i];
    return s;
}

/*
 * v := v / ‖v‖ for the iterations below; returns ‖v‖, v left as it is when ‖v‖ is 0 or not
 * finite. The plain 2-norm: the iterates stay far from overflow (a solve scales them by at
 * most 1/shift), and poi_scale_unit's division per entry cost the 8-point 3% of its
 * instructions. Define LA_SCALED_UNIT before the inclusion for poi_scale_unit instead (the
 * 27×27 trifocal iteration: it had it, and the algebraic minimisation started from its
 * vector moves by 6e-9 on a change of rounding).
 */
static inline double POI_LA(poi_unit)(double *v)
{
#ifdef LA_SCALED_UNIT
    return poi_scale_unit(v, LA_N);
#else
    double s = sqrt(POI_LA(poi_dot)(v, v));
    int i;
    if (s > 0.0 && isfinite(s))
        for (i = 0; i < LA_N; i++)
            v[i] /= s;
    return s;
#endif
}

/* vᵀ M v (the Rayleigh quotient of a unit v) */
static inline double POI_LA(poi_quad)(const double *M, const double *v)
{
    double s = 0.0;
    int i, j;
    for (i = 0; i < LA_N; i++) {
        double r = 0.0;
        for (j = 0; j < LA_N; j++)
            r += M[LA_N * i + j] * v[j];
        s += v[i] * r;
    }
    return s;
}

/*
 * Cholesky factor A = L Lᵀ of a symmetric positive definite A, in place: L in the lower
 * triangle, then mirrored into the upper one, so that A holds L below and Lᵀ above, both
 * with contiguous rows for poi_chol_solve_N (no second matrix on the stack: a 27×27 one is
 * 5.8 KiB). Reads A's lower triangle; poi_chol_lower's factor. 0 if A is not positive
 * definite (a pivot ≤ 0 or NaN), A then partly overwritten.
 */
static inline int POI_LA(poi_chol)(double *A)
{
    int i, j;
    if (!poi_chol_lower(LA_N, A))
        return 0;
    for (i = 0; i < LA_N; i++)
        for (j = i + 1; j < LA_N; j++)
            A[LA_N * i + j] = A[LA_N * j + i];
    return 1;
}

/* x := (L Lᵀ)⁻¹ x with the factor of poi_chol_N; both substitutions as column updates
 * (x[i] −= l_ik x_k over a contiguous row of Lᵀ or L), which the compiler vectorises */
static inline void POI_LA(poi_chol_solve)(const double *LR, double *x)
{
    int i, k;
    for (k = 0; k < LA_N; k++) {
        const double *r = LR + LA_N * k; /* row k of Lᵀ: column k of L */
        double xk = x[k] / r[k];
        x[k] = xk;
        for (i = k + 1; i < LA_N; i++)
            x[i] -= r[i] * xk;
    }
    for (i = LA_N - 1; i >= 0; i--) {
        const double *row = LR + LA_N * i; /* row i of L: column i of Lᵀ */
        double xi = x[i] / row[i];
        x[i] = xi;
        for (k = 0; k < i; k++)
            x[k] -= row[k] * xi;
    }
}

/* poi_chol_solve_N as a poi_la_solve_fn */
static inline void POI_LA(poi_chol_step)(const void *LR, double *x)
{
    POI_LA(poi_chol_solve)((const double *)LR, x);
}

/*
 * Pivoted LDLᵀ: P M Pᵀ = L D Lᵀ of a symmetric positive semidefinite M with diagonal
 * pivoting (|L_ij| ≤ 1); pivots below `floor` are raised to it, which perturbs M by at most
 * `floor` and keeps the solves finite on an exactly singular M. For a shift of M so small
 * that the plain Cholesky factor may break down by rounding (see smallest_eigvec9); the
 * pivot order also names the best and second-best determined coordinates (perm[N−1],
 * perm[N−2]), good starts for inverse iteration.
 */
typedef struct POI_LA(poi_ldl) {
    double L[LA_N * LA_N], d[LA_N];
    int perm[LA_N];
} POI_LA(poi_ldl);

static inline void POI_LA(poi_ldl_factor)(const double *M, double floor,
                                          POI_LA(poi_ldl) *f)
{
    double A[LA_N * LA_N];
    int i, j, k;
    memcpy(A, M, sizeof A);
    for (i = 0; i < LA_N; i++)
        f->perm[i] = i;
    memset(f->L, 0, sizeof f->L);
    for (k = 0; k < LA_N; k++) {
        int p = k;
        double dk;
        for (i = k + 1; i < LA_N; i++)
            if (A[LA_N * i + i] > A[LA_N * p + p])
                p = i;
        if (p != k) { /* symmetric swap of rows and columns k, p (and of L's rows < k) */
            int t = f->perm[k];
            f->perm[k] = f->perm[p];
            f->perm[p] = t;
            for (j = 0; j < LA_N; j++) {
                double a = A[LA_N * k + j];
                A[LA_N * k + j] = A[LA_N * p + j];
                A[LA_N * p + j] = a;
            }
            for (j = 0; j < LA_N; j++) {
                double a = A[LA_N * j + k];
                A[LA_N * j + k] = A[LA_N * j + p];
                A[LA_N * j + p] = a;
            }
            for (j = 0; j < k; j++) {
                double a = f->L[LA_N * k + j];
                f->L[LA_N * k + j] = f->L[LA_N * p + j];
                f->L[LA_N * p + j] = a;
            }
        }
        dk = A[LA_N * k + k] > floor ? A[LA_N * k + k] : floor;
        f->d[k] = dk;
        f->L[LA_N * k + k] = 1.0;
        for (i = k + 1; i < LA_N; i++)
            f->L[LA_N * i + k] = A[LA_N * i + k] / dk;
        for (i = k + 1; i < LA_N; i++)
            for (j = k + 1; j < LA_N; j++)
                A[LA_N * i + j] -= f->L[LA_N * i + k] * A[LA_N * k + j];
    }
}

/* x = M⁻¹ b with the pivoted factor (b and x may alias) */
static inline void POI_LA(poi_ldl_solve)(const POI_LA(poi_ldl) *f, const double *b,
                                         double *x)
{
    double y[LA_N];
    int i, j;
    for (i = 0; i < LA_N; i++) {
        double s = b[f->perm[i]];
        for (j = 0; j < i; j++)
            s -= f->L[LA_N * i + j] * y[j];
        y[i] = s;
    }
    for (i = 0; i < LA_N; i++)
        y[i] /= f->d[i];
    for (i = LA_N - 1; i >= 0; i--) {
        double s = y[i];
        for (j = i + 1; j < LA_N; j++)
            s -= f->L[LA_N * j + i] * y[j];
        y[i] = s;
    }
    for (i = 0; i < LA_N; i++)
        x[f->perm[i]] = y[i];
}

/* poi_ldl_solve_N in place, as a poi_la_solve_fn */
static inline void POI_LA(poi_ldl_step)(const void *f, double *x)
{
    POI_LA(poi_ldl_solve)((const POI_LA(poi_ldl) *)f, x, x);
}

/*
 * Cyclic Jacobi for a symmetric A: w ascending, row i of V the unit eigenvector of w[i]
 * (Golub & Van Loan 8.5.2). W (may be NULL) is a warm start, an orthonormal basis (rows)
 * close to the eigenvectors: the sweeps then run on W A Wᵀ, nearly diagonal, and take one
 * or two rounds. Stops when the squared off-diagonal falls to tol times the squared
 * diagonal (the rounding of the diagonal for tol ≈ 1e-32) or after `sweeps` sweeps. Small
 * and on the stack: poi_eig_sym without LAPACK sizes its buffers for POI_MAXN.
 */
static inline void POI_LA(poi_jacobi)(const double *Ain, const double *W, double tol,
                                      int sweeps, double *w, double *V)
{
    double A[LA_N * LA_N], Z[LA_N * LA_N];
    int sweep, p, q, i, j, order[LA_N];
    if (W) {
        double T[LA_N * LA_N];
        poi_matmul(LA_N, LA_N, LA_N, W, Ain, T);
        for (i = 0; i < LA_N; i++) /* A = T Wᵀ */
            for (j = 0; j < LA_N; j++)
                A[LA_N * i + j] = POI_LA(poi_dot)(T + LA_N * i, W + LA_N * j);
        memcpy(Z, W, sizeof Z);
    } else {
        memcpy(A, Ain, sizeof A);
        memset(Z, 0, sizeof Z);
        for (i = 0; i < LA_N; i++)
            Z[(LA_N + 1) * i] = 1.0;
    }
    for (sweep = 0; sweep < sweeps; sweep++) {
        double off = 0.0, dg = 0.0;
        for (p = 0; p < LA_N; p++) {
            dg += A[(LA_N + 1) * p] * A[(LA_N + 1) * p];
            for (q = p + 1; q < LA_N; q++)
                off += A[LA_N * p + q] * A[LA_N * p + q];
        }
        if (!(off > tol * dg))
            break;
        for (p = 0; p < LA_N - 1; p++)
            for (q = p + 1; q < LA_N; q++) {
                double apq = A[LA_N * p + q], th, t, c, s;
                if (apq == 0.0)
                    continue;
                th = (A[(LA_N + 1) * q] - A[(LA_N + 1) * p]) / (2.0 * apq);
                t = (th >= 0.0 ? 1.0 : -1.0) / (fabs(th) + sqrt(th * th + 1.0));
                c = 1.0 / sqrt(t * t + 1.0);
                s = t * c;
                for (i = 0; i < LA_N; i++) { /* A := A G (columns p, q) */
                    double aip = A[LA_N * i + p], aiq = A[LA_N * i + q];
                    A[LA_N * i + p] = c * aip - s * aiq;
                    A[LA_N * i + q] = s * aip + c * aiq;
                }
                for (i = 0; i < LA_N; i++) { /* A := Gᵀ A (rows p, q) */
                    double api = A[LA_N * p + i], aqi = A[LA_N * q + i];
                    A[LA_N * p + i] = c * api - s * aqi;
                    A[LA_N * q + i] = s * api + c * aqi;
                }
                A[LA_N * p + q] = A[LA_N * q + p] = 0.0;
                for (i = 0; i < LA_N; i++) { /* rows of Z are the eigenvectors */
                    double zp = Z[LA_N * p + i], zq = Z[LA_N * q + i];
                    Z[LA_N * p + i] = c * zp - s * zq;
                    Z[LA_N * q + i] = s * zp + c * zq;
                }
            }
    }
    for (i = 0; i < LA_N; i++)
        order[i] = i;
    for (i = 1; i < LA_N; i++) /* sort ascending (insertion: stable, N is small) */
        for (j = i; j > 0 && A[(LA_N + 1) * order[j - 1]] > A[(LA_N + 1) * order[j]]; j--) {
            int t = order[j];
            order[j] = order[j - 1];
            order[j - 1] = t;
        }
    for (i = 0; i < LA_N; i++) {
        w[i] = A[(LA_N + 1) * order[i]];
        for (j = 0; j < LA_N; j++)
            V[LA_N * i + j] = Z[LA_N * order[i] + j];
    }
}

/*
 * Inverse iteration v := M⁻¹v / ‖M⁻¹v‖ with a factor of M (or of M + δI, the same
 * eigenvectors; solve and factor: poi_chol_step_N with the poi_chol_N matrix, or
 * poi_ldl_step_N with a poi_ldl_N), from the caller's unit start v (a warm start: the
 * previous model, which a refit moves little). Each new vector takes the sign of the last
 * one; converged when a step moves it by ‖Δv‖² < tol2 (tol2 = 0: exactly max_iter steps).
 * Returns 1 when converged, 0 after max_iter steps without (λ1 ≈ λ2), −1 when a step gives
 * no finite nonzero vector; v holds the last good vector.
 */
static inline int POI_LA(poi_inverse_iter)(poi_la_solve_fn solve, const void *factor,
                                           double *v, int max_iter, double tol2)
{
    int i, it;
    for (it = 0; it < max_iter; it++) {
        double x[LA_N], d = 0.0, sg, s;
        memcpy(x, v, sizeof x);
        solve(factor, x);
        s = POI_LA(poi_unit)(x);
        if (!(s > 0.0) || !isfinite(s))
            return -1;
        sg = POI_LA(poi_dot)(x, v) < 0.0 ? -1.0 : 1.0;
        for (i = 0; i < LA_N; i++) {
            double t = sg * x[i] - v[i];
            d += t * t;
            v[i] = sg * x[i];
        }
        if (d < tol2)
            return 1;
    }
    return 0;
}

/*
 * An estimate from above of λ2, the second smallest eigenvalue of the symmetric positive
 * semidefinite M, given the unit eigenvector t of its smallest: `steps` steps of inverse
 * iteration orthogonal to t (with the factor of poi_inverse_iter_N) from the caller's start
 * u (destroyed; in general position), then the Rayleigh quotient of M. Tiny exactly when
 * M has a second null vector. NaN if an iterate has no finite nonzero norm.
 */
static inline double POI_LA(poi_lam2)(const double *M, poi_la_solve_fn solve,
                                      const void *factor, const double *t, double *u,
                                      int steps)
{
    int i, it;
    for (it = 0;; it++) {
        double c = POI_LA(poi_dot)(u, t), s;
        for (i = 0; i < LA_N; i++)
            u[i] -= c * t[i];
        s = POI_LA(poi_unit)(u);
        if (!(s > 0.0) || !isfinite(s))
            return (double)NAN;
        if (it == steps)
            break;
        solve(factor, u);
    }
    return POI_LA(poi_quad)(M, u);
}

/*
 * The fallback of the iterations: the unit eigenvector v of the smallest eigenvalue of the
 * symmetric M by the full eigensolver (poi_eig_sym: LAPACK, or the built-in Jacobi), with
 * λ2 and λmax (either may be NULL) for the caller's rank test.
 */
static inline po_status POI_LA(poi_smallest_eig)(const double *M, double *v, double *lam2,
                                                 double *lmax)
{
    double ev[LA_N], Z[LA_N * LA_N];
    po_status st = poi_eig_sym(LA_N, M, ev, Z);
    if (st != PO_OK)
        return st;
    memcpy(v, Z, sizeof(double) * LA_N);
    if (lam2)
        *lam2 = ev[1];
    if (lmax)
        *lmax = ev[LA_N - 1];
    return PO_OK;
}

/*
 * The null vector v (unit) of the m×N matrix A (m ≤ POI_MAXN), which is destroyed: the last
 * right singular vector, with the min(m, N) singular values in s (descending) for the
 * caller's rank test; poi_svd_inplace, so no copy of A goes on the stack. u (may be NULL;
 * only for a square A, m = N): the left null vector, uᵀA ≈ 0, of the same decomposition.
 */
static inline po_status POI_LA(poi_nullvec)(int m, double *A, double *s, double *v, double *u)
{
    double Vt[LA_N * LA_N], U[LA_N * LA_N];
    po_status st;
    int i;
    if (u && m != LA_N)
        return PO_EINVAL;
    st = poi_svd_inplace(m, LA_N, A, s, u ? U : NULL, Vt);
    if (st != PO_OK)
        return st;
    memcpy(v, Vt + LA_N * (LA_N - 1), sizeof(double) * LA_N);
    if (u)
        for (i = 0; i < LA_N; i++)
            u[i] = U[LA_N * i + LA_N - 1];
    return PO_OK;
}

#if LA_N == 4
/* 4×4 only: the triangulation's null vector by the adjugate (relative.c, the cost of a
 * point there), no SVD */

/* Adjugate of a 4×4 matrix (row-major): adj(A) A = det(A) I. */
static inline void poi_adj_4(const double *m, double *a)
{
    /* 2×2 minors of rows 0,1 (s) and rows 2,3 (c) */
    double s0 = m[0] * m[5] - m[4] * m[1], s1 = m[0] * m[6] - m[4] * m[2];
    double s2 = m[0] * m[7] - m[4] * m[3], s3 = m[1] * m[6] - m[5] * m[2];
    double s4 = m[1] * m[7] - m[5] * m[3], s5 = m[2] * m[7] - m[6] * m[3];
    double c5 = m[10] * m[15] - m[14] * m[11], c4 = m[9] * m[15] - m[13] * m[11];
    double c3 = m[9] * m[14] - m[13] * m[10], c2 = m[8] * m[15] - m[12] * m[11];
    double c1 = m[8] * m[14] - m[12] * m[10], c0 = m[8] * m[13] - m[12] * m[9];
    a[0] = m[5] * c5 - m[6] * c4 + m[7] * c3;
    a[1] = -m[1] * c5 + m[2] * c4 - m[3] * c3;
    a[2] = m[13] * s5 - m[14] * s4 + m[15] * s3;
    a[3] = -m[9] * s5 + m[10] * s4 - m[11] * s3;
    a[4] = -m[4] * c5 + m[6] * c2 - m[7] * c1;
    a[5] = m[0] * c5 - m[2] * c2 + m[3] * c1;
    a[6] = -m[12] * s5 + m[14] * s2 - m[15] * s1;
    a[7] = m[8] * s5 - m[10] * s2 + m[11] * s1;
    a[8] = m[4] * c4 - m[5] * c2 + m[7] * c0;
    a[9] = -m[0] * c4 + m[1] * c2 - m[3] * c0;
    a[10] = m[12] * s4 - m[13] * s2 + m[15] * s0;
    a[11] = -m[8] * s4 + m[9] * s2 - m[11] * s0;
    a[12] = -m[4] * c3 + m[5] * c1 - m[6] * c0;
    a[13] = m[0] * c3 - m[1] * c1 + m[2] * c0;
    a[14] = -m[12] * s3 + m[13] * s1 - m[14] * s0;
    a[15] = m[8] * s3 - m[9] * s1 + m[10] * s0;
}

/*
 * Least-squares null vector of the 4×4 system A X = 0. adj(A) = Σ_j (Π_k σ_k / σ_j) v_j u_j^T
 * is dominated by the smallest right singular vector v_4: its largest column has an error
 * O(σ4/σ3); two steps of inverse iteration X := A^-1 A^-T X = adj(A) adj(A)^T X (up to
 * scale) reduce it to O((σ4/σ3)^5): the least-squares vector for any realistic noise.
 * With H = adj(A)^T adj(A) and column b the start, the two steps are
 *     adj adj^T adj adj^T adj e_b = adj H H e_b = adj (H h_b),   h_b = column b of H,
 * and the squared column norms of adj(A) are the diagonal of H: three short products in a
 * row instead of five (the latency of this chain is the cost of a point). Scaled by
 * 1/‖column b‖² = 1/H_bb twice so that X stays O(‖adj‖). X is left unnormalised.
 * Returns 0 if rank A < 3 (adj(A) vanishes: the rays do not fix a point).
 */
static inline int poi_nullvec_adj_4(const double A[16], double X[4])
{
    double J[16], H[16], u[4], best, amax, inv;
    double r0 = poi_dot4(A, A), r1 = poi_dot4(A + 4, A + 4), r2 = poi_dot4(A + 8, A + 8);
    double r3 = poi_dot4(A + 12, A + 12);
    const double *h;
    int b = 0, i, j;
    r0 = r0 > r1 ? r0 : r1; /* not fmax: a library call at -O2 */
    r2 = r2 > r3 ? r2 : r3;
    amax = r0 > r2 ? r0 : r2;
    poi_adj_4(A, J);
    /* row i of H = sum_k J_ki (row k of J): a form the compiler vectorises */
    for (i = 0; i < 4; i++)
        for (j = 0; j < 4; j++)
            H[4 * i + j] = J[i] * J[j] + J[4 + i] * J[4 + j] + J[8 + i] * J[8 + j] +
                           J[12 + i] * J[12 + j];
    best = H[0];
    for (i = 1; i < 4; i++)
        if (H[5 * i] > best) {
            best = H[5 * i];
            b = i;
        }
    /* |cofactor| ≤ product of three row norms ≤ amax^(3/2): rank < 3 below rounding */
    if (!(best > 1e-26 * amax * amax * amax))
        return 0;
    inv = 1.0 / best;
    h = H + 4 * b; /* H is symmetric: row b = column b */
    for (j = 0; j < 4; j++)
        u[j] = (h[0] * H[j] + h[1] * H[4 + j] + h[2] * H[8 + j] + h[3] * H[12 + j]) * inv;
    for (i = 0; i < 4; i++)
        X[i] = poi_dot4(J + 4 * i, u) * inv;
    return 1;
}
#endif

#undef LA_N
#undef LA_SCALED_UNIT
#endif /* LA_N */
