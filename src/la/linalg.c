/*
 * LAPACKE back end of the linear algebra layer (see linalg.h). The only file that
 * includes lapacke.h. Only the _work routines, column-major, stack workspaces.
 */
#include <string.h>

#include <lapacke.h>

#include "internal.h"
#include "linalg.h"

/* enough for the unblocked paths of dgesvd and dsyev at n ≤ POI_MAXN (3.4 KiB) */
#define LWORK_SVD (16 * POI_MAXN)

po_status poi_svd(int m, int n, const double *A, double *s, double *U, double *Vt)
{
    /* Row-major A (m×n) is column-major At (n×m). SVD At = V S Uᵀ: LAPACK's "U" of At is
     * V (n×n, column-major = Vt row-major) and its "VT" is Uᵀ (m×m, column-major = U
     * row-major). So no transposition is needed on either side, and LAPACK writes straight
     * into the caller's arrays (no copies on the stack). */
    double a[POI_MAXN * POI_MAXN], work[LWORK_SVD];
    lapack_int info;
    if (m < 1 || n < 1 || m > POI_MAXN || n > POI_MAXN || !A || !s)
        return PO_EINVAL;
    /* dgesvd can iterate forever on NaN (found by the fuzz helper); the built-in kernel
     * returns PO_ENONFINITE for the same input, which every caller passes on */
    if (!poi_finite(A, (size_t)m * (size_t)n))
        return PO_ENONFINITE;
    memcpy(a, A, sizeof(double) * (size_t)m * (size_t)n);
    info = LAPACKE_dgesvd_work(LAPACK_COL_MAJOR, Vt ? 'A' : 'N', U ? 'A' : 'N', n, m, a, n, s,
                               Vt, n, U, m, work, LWORK_SVD);
    return info == 0 ? PO_OK : PO_ELAPACK;
}

po_status poi_svd_inplace(int m, int n, double *A, double *s, double *U, double *Vt)
{
    /* the LAPACK call of poi_svd, working on A itself */
    double work[LWORK_SVD];
    lapack_int info;
    if (m < 1 || n < 1 || m > POI_MAXN || n > POI_MAXN || !A || !s)
        return PO_EINVAL;
    if (!poi_finite(A, (size_t)m * (size_t)n)) /* as poi_svd: dgesvd can loop on NaN */
        return PO_ENONFINITE;
    info = LAPACKE_dgesvd_work(LAPACK_COL_MAJOR, Vt ? 'A' : 'N', U ? 'A' : 'N', n, m, A, n, s,
                               Vt, n, U, m, work, LWORK_SVD);
    return info == 0 ? PO_OK : PO_ELAPACK;
}

po_status poi_eig_sym(int n, const double *A, double *w, double *Z)
{
    /* Symmetric: row-major = column-major. Eigenvectors come back in the columns of the
     * column-major result, i.e. in the rows of the row-major view. */
    double a[POI_MAXN * POI_MAXN], work[LWORK_SVD];
    lapack_int info;
    if (n < 1 || n > POI_MAXN || !A || !w)
        return PO_EINVAL;
    memcpy(a, A, sizeof(double) * (size_t)n * (size_t)n);
    info = LAPACKE_dsyev_work(LAPACK_COL_MAJOR, Z ? 'V' : 'N', 'L', n, a, n, w, work, LWORK_SVD);
    if (info != 0)
        return PO_ELAPACK;
    if (Z)
        memcpy(Z, a, sizeof(double) * (size_t)n * (size_t)n);
    return PO_OK;
}
