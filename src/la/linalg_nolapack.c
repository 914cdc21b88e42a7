/*
 * linalg.h without LAPACK (-Dlapack=disabled): the SVD and eigen routines run on the
 * built-in kernels of linalg_builtin.c. The rest of linalg.h is in linalg_common.c.
 */
#include "linalg_builtin.h"

po_status poi_svd(int m, int n, const double *A, double *s, double *U, double *Vt)
{
    return poi_jacobi_svd(m, n, A, s, U, Vt);
}

po_status poi_svd_inplace(int m, int n, double *A, double *s, double *U, double *Vt)
{
    return poi_jacobi_svd_inplace(m, n, A, s, U, Vt);
}

po_status poi_eig_sym(int n, const double *A, double *w, double *Z)
{
    return poi_jacobi_eig_sym(n, A, w, Z);
}
