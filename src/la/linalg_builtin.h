/*
 * Built-in dense kernels (linalg_builtin.c): the back end of linalg.h with -Dlapack=disabled
 * (linalg_nolapack.c forwards poi_svd, poi_svd_inplace and poi_eig_sym to them). With LAPACK
 * nothing calls them, and the library leaves them out; tests/embedded/test_kernels.c compiles
 * them to compare them with LAPACK. Same conventions as linalg.h: row-major, sizes ≤ POI_MAXN,
 * no allocation, stack use a few KiB (one POI_MAXN² scratch matrix).
 */
#ifndef PORIENT_LINALG_BUILTIN_H
#define PORIENT_LINALG_BUILTIN_H

#include "linalg.h"

/*
 * SVD A = U diag(s) Vt of a row-major m×n matrix (1 ≤ m, n ≤ POI_MAXN, m < n allowed) by
 * one-sided Jacobi rotations (Hestenes) on the shorter side: s gets min(m, n) values,
 * descending; U (m×m) and Vt (n×n) are full and orthogonal, may be NULL. Singular vectors
 * of zero singular values and the extra columns of U (m > n) or rows of Vt (m < n) are
 * completed to an orthonormal basis. Returns PO_OK, PO_EINVAL (size, NULL A or s),
 * PO_ENONFINITE, PO_ELAPACK (no convergence; not seen in practice).
 */
po_status poi_jacobi_svd(int m, int n, const double *A, double *s, double *U, double *Vt);

/*
 * poi_jacobi_svd in place: A is destroyed (it holds the rotated rows), so the frame has no
 * POI_MAXN² scratch matrix. The same values and return codes as poi_jacobi_svd.
 */
po_status poi_jacobi_svd_inplace(int m, int n, double *A, double *s, double *U, double *Vt);

/*
 * Symmetric eigen decomposition by cyclic Jacobi rotations (n ≤ POI_MAXN; the upper
 * triangle is read): w ascending, Z (may be NULL) row i = unit eigenvector of w[i].
 * Returns PO_OK, PO_EINVAL, PO_ENONFINITE, PO_ELAPACK (no convergence).
 */
po_status poi_jacobi_eig_sym(int n, const double *A, double *w, double *Z);

#endif /* PORIENT_LINALG_BUILTIN_H */
