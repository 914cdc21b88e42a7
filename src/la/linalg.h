/*
 * The linear algebra layer. linalg.c is the only file that includes lapacke.h; it calls
 * only LAPACKE's _work routines in column-major order with workspaces on the stack, so
 * nothing here allocates. A row-major m×n matrix *is* the column-major n×m matrix Aᵀ:
 * instead of transposing, the code takes the singular vectors of Aᵀ.
 *
 * All matrices in this interface are row-major. Sizes are bounded by POI_MAXN (the
 * largest system the estimators reduce to after accumulating observations: 27 columns
 * for the trifocal tensor); callers with many rows accumulate them first (poi_qr_*).
 * When built with -Dlapack=disabled the same functions run on built-in kernels.
 */
#ifndef PORIENT_LINALG_H
#define PORIENT_LINALG_H

#include <float.h>

#include "porient/common.h"

#define POI_MAXN 27

/*
 * SVD A = U diag(s) Vt of a row-major m×n matrix, 1 ≤ m, n ≤ POI_MAXN.
 * s: min(m, n) singular values, descending. U: m×m (row-major, may be NULL),
 * Vt: n×n (row-major, rows are the right singular vectors, may be NULL).
 * Returns PO_OK, PO_EINVAL (size), PO_ENONFINITE (NaN/Inf in A, before any kernel runs),
 * PO_ELAPACK.
 */
po_status poi_svd(int m, int n, const double *A, double *s, double *U, double *Vt);

/*
 * poi_svd for a caller that no longer needs A: A (row-major m×n, 1 ≤ m, n ≤ POI_MAXN) is
 * destroyed, used as the working matrix, so no copy of it goes on the stack (embedded stack bounds: a
 * 27×27 copy is 5.8 KiB). s, U, Vt as for poi_svd (U, Vt may be NULL), the same values.
 */
po_status poi_svd_inplace(int m, int n, double *A, double *s, double *U, double *Vt);

/*
 * Eigen decomposition of a symmetric n×n matrix (upper and lower triangle both read as
 * given; n ≤ POI_MAXN): w ascending, Z (may be NULL) row i = unit eigenvector of w[i].
 */
po_status poi_eig_sym(int n, const double *A, double *w, double *Z);

/* Cholesky factor A = G Gᵀ of a symmetric n×n matrix, in place (G in the lower triangle;
 * the upper one is left as it was); 0 if A is not positive definite. */
int poi_cholesky(int n, double *A);
/* b := (G Gᵀ)⁻¹ b with the factor of poi_cholesky (forward, then back substitution) */
void poi_cholesky_solve(int n, const double *G, double *b);

/*
 * RQ decomposition of a 3×3 matrix: M = K Q with K upper triangular, K[0] ≥ 0, K[4] ≥ 0,
 * and Q a proper rotation (det Q = +1), so K[8] carries the sign of det M. Givens
 * rotations, no LAPACK. The caller fixes further signs as its convention needs.
 */
void poi_rq3(const double M[9], double K[9], double Q[9]);

/* Solve A x = b for n×n row-major A (n ≤ POI_MAXN) by LU with partial pivoting.
 * A and b are overwritten (b by x). Returns PO_OK or PO_EDEGENERATE (singular). */
po_status poi_solve(int n, double *A, double *b);

/*
 * Streaming least squares: the upper-triangular factor R of the QR decomposition of a
 * tall matrix, fed one row at a time (Givens rotations). The singular values and right
 * singular vectors of R equal those of the stacked rows, so a null vector of n ≥ 10⁴
 * rows costs O(n) time and no memory beyond this struct.
 */
typedef struct poi_qr {
    int n;                           /* number of columns, ≤ POI_MAXN */
    long rows;                       /* rows fed so far */
    double R[POI_MAXN * POI_MAXN];   /* row-major n×n upper triangle, stride n */
} poi_qr;

void poi_qr_init(poi_qr *q, int n);
/* The Givens step of poi_qr_add on a caller's n×n row-major upper triangle R (n ≤ POI_MAXN):
 * R := the triangular factor of (R; rᵀ). r (n entries) is destroyed. For a small factor on
 * the stack instead of a poi_qr. */
void poi_qr_update(int n, double *R, double *r);
void poi_qr_add(poi_qr *q, const double *row);
/* As poi_qr_add, for a row the caller no longer needs: r (n entries) is destroyed, so no
 * copy of it goes on the stack. */
void poi_qr_add_inplace(poi_qr *q, double *r);

/*
 * Normal equations and when to leave them. The estimators sum the normal matrix N = AᵀA of
 * their (conditioned, weighted) design matrix A in O(n) without storing A, and take its
 * smallest eigenvector. N squares the condition number: its null vector is off by about
 * ε·tr N/λ2 (λ2 the second smallest eigenvalue), that of an SVD of A by about ε·√(tr N/λ2).
 * The two agree to rounding on ordinary data; one observation far from the others (a point
 * near a camera's principal plane, a wide-angle image, a mismatch) drives λ2/tr N down and
 * the error of N up by the square. So: keep N's vector while its predicted error stays below
 * POI_NORMAL_TOL, otherwise stream the rows of A again into a QR factor R (poi_qr_update;
 * the largest row first, which keeps a far point's rounding out of R's other rows) and take
 * R's null vector (poi_qr_null), testing the rank on the singular values of A: σ, not
 * σ² = λ (a rank test on λ declares rank loss where σ is merely small).
 */
#define POI_NORMAL_TOL (1e3 * DBL_EPSILON)

/* The rank test of the SVD path: σ_k ≤ POI_RANK_TOL σ1 counts as zero. Exact degenerate data
 * leave σ_k at rounding (~1e-15 σ1); one observation 10⁴ times farther out than the rest can
 * push the last σ that matters to ~1e-8 σ1 (the DLT's rows u·X grow with the square of the
 * distance) with the null vector still determined to ~1e-8. */
#define POI_RANK_TOL 1e-11

/* 1 if lam2 (an estimate of λ2 of N, from above) and tr = tr N let N's null vector be kept:
 * its predicted error ε tr / lam2 ≤ tol; 0 otherwise, and for non-finite or non-positive
 * values. tol = POI_NORMAL_TOL: tr/λ2 ≤ 1000 (σmax/σ2 ≤ 32), an error below 2e-13; the
 * 8-point F of an ordinary scene has tr/λ2 ≈ 600, the same scene with one point 10 times
 * farther out than the rest 1e3–1e4 (and there N's vector is 50 times worse than A's). */
int poi_normal_accurate(double lam2, double tr, double tol);

/*
 * The null vector of rows accumulated into the n×n upper triangular QR factor R (row-major,
 * n ≤ POI_MAXN, by poi_qr_update): v (unit) the right singular vector of R's smallest
 * singular value, by inverse iteration on RᵀR with two triangular solves a step — the
 * accuracy of an SVD of the rows (ε σ1/σ_{n−1}: R is their backward-stable factor, and each
 * solve is backward stable in R) at n² flops a step; the rank from four steps of inverse
 * iteration orthogonal to v: ‖R u‖ ≥ σ_{n−1}. Falls back to the SVD of R (poi_svd_inplace,
 * Vt n×n scratch) when the iteration stalls (σ_n ≈ σ_{n−1}). R is destroyed (left as it
 * is, or overwritten by the SVD). Returns PO_OK, PO_EDEGENERATE (σ_{n−1} ≤ POI_RANK_TOL σ1:
 * a second null vector) or PO_ELAPACK.
 */
po_status poi_qr_null(int n, double *R, double *Vt, double *v);

/* An estimate from above of λ2 of the symmetric positive semidefinite n×n N (n ≤ POI_MAXN)
 * given the unit eigenvector v of its smallest eigenvalue: the Rayleigh quotient after four
 * steps of inverse iteration orthogonal to v, on the Cholesky factor of N + 1e-13 tr N I,
 * which it leaves in G (n×n scratch). 0 if there is no factor (N not finite, or 0). */
double poi_normal_lam2(int n, const double *N, const double *v, double *G);

#endif /* PORIENT_LINALG_H */
