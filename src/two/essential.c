/*
 * Two images, EN §5.1–5.2 / DE §4, calibrated: the essential matrix E = S(T) Rᵀ
 * (n1ᵀ E n2 = 0) from an orientation and from F with K1, K2, F from E, the projection onto
 * the essential manifold, and the linear estimate from n ≥ 8 reduced points. Conventions in
 * include/porient/relative.h.
 */
#include <math.h>
#include <string.h>

#include "internal.h"
#include "linalg.h"
#include "two_images_internal.h"
#include "porient/relative.h"
#include "porient/two_images.h"
#include "porient/geometry.h"

/* ---- small helpers ------------------------------------------------------------------ */

/* E scaled to the library's norm ‖E‖ = √2 (two singular values 1), sign such that the entry
 * of largest magnitude is > 0 (two_images_internal.h) */
void poi_essential_scale(double E[9])
{
    double nrm = 0.0, norm = sqrt(2.0);
    int i;
    for (i = 0; i < 9; i++)
        nrm += E[i] * E[i];
    nrm = nrm > 0.0 && nrm < HUGE_VAL ? sqrt(nrm) : poi_norm(E, 9);
    norm *= poi_sign_of_largest(E, 9);
    for (i = 0; i < 9; i++)
        E[i] *= norm / nrm;
}

/* ---- EN §5.1: the essential matrix ------------------------------------------------ */

po_status po_essential_from_orientation(const double R[9], const double T[3], double E[9])
{
    double S[9], Rt[9], G[9];
    if (!R || !T || !E)
        return PO_EINVAL;
    if (!poi_finite(R, 9) || !poi_finite(T, 3))
        return PO_ENONFINITE;
    if (!(poi_norm(T, 3) > 0.0))
        return PO_EDEGENERATE;
    /* EN (3): E = S_T R^-1 = S(T) R^T */
    po_skew(T, S);
    poi_transpose3(R, Rt);
    poi_matmul(3, 3, 3, S, Rt, G);
    if (!poi_finite(G, 9))
        return PO_ENONFINITE; /* the product overflows */
    memcpy(E, G, sizeof G);
    return PO_OK;
}

po_status po_essential_from_fundamental(const double F[9], const double K1[9],
                                        const double K2[9], double E[9])
{
    double K1t[9], A[9], G[9];
    if (!F || !K1 || !K2 || !E)
        return PO_EINVAL;
    if (!poi_finite(F, 9) || !poi_finite(K1, 9) || !poi_finite(K2, 9))
        return PO_ENONFINITE;
    /* x1^T F x2 = n1^T (K1^T F K2) n2 with x = K n */
    poi_transpose3(K1, K1t);
    poi_matmul(3, 3, 3, K1t, F, A);
    poi_matmul(3, 3, 3, A, K2, G);
    if (!poi_finite(G, 9))
        return PO_ENONFINITE; /* the product overflows */
    memcpy(E, G, sizeof G);
    return PO_OK;
}

po_status po_fundamental_from_essential(const double E[9], const double K1[9],
                                        const double K2[9], double F[9])
{
    double K1i[9], K2i[9], K1it[9], A[9], G[9];
    if (!E || !K1 || !K2 || !F)
        return PO_EINVAL;
    if (!poi_finite(E, 9) || !poi_finite(K1, 9) || !poi_finite(K2, 9))
        return PO_ENONFINITE;
    if (!poi_inv3(K1, K1i, 0.0) || !poi_inv3(K2, K2i, 0.0))
        return PO_EDEGENERATE;
    poi_transpose3(K1i, K1it);
    poi_matmul(3, 3, 3, K1it, E, A);
    poi_matmul(3, 3, 3, A, K2i, G);
    if (!(poi_norm(G, 9) > 0.0) || !poi_finite(G, 9))
        return PO_EDEGENERATE;
    {
        /* unit Frobenius norm; the sign of the formula is kept (E -> F -> E round trips) */
        double nrm = poi_norm(G, 9);
        int i;
        for (i = 0; i < 9; i++)
            G[i] /= nrm;
    }
    memcpy(F, G, sizeof G);
    return PO_OK;
}

po_status po_essential_project(const double M[9], double E[9])
{
    double s[3], U[9], Vt[9], G[9];
    int i, j;
    po_status st;
    if (!M || !E)
        return PO_EINVAL;
    if (!poi_finite(M, 9))
        return PO_ENONFINITE;
    st = poi_svd(3, 3, M, s, U, Vt);
    if (st != PO_OK)
        return st;
    if (!(s[1] > POI_TOL_RANK * s[0]))
        return PO_EDEGENERATE;
    /* E = U diag(1, 1, 0) V^T: the nearest matrix with singular values (σ, σ, 0) */
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            G[3 * i + j] = U[3 * i] * Vt[j] + U[3 * i + 1] * Vt[3 + j];
    poi_essential_scale(G);
    memcpy(E, G, sizeof G);
    return PO_OK;
}

/* ---- EN §5.2: linear estimate from n >= 8 points ----------------------------------- */

po_status po_essential_8pt(size_t n, const double *x1, const double *x2, double E[9])
{
    /* The linear estimate is the conditioned 8-point F of the reduced points: projecting its
     * rank-2 truncation onto the essential manifold gives the same E as projecting the
     * unconstrained estimate (both have the same singular vectors), so po_fundamental_8pt
     * does all the work, with its degeneracy checks. */
    double F[9];
    po_status st;
    if (!x1 || !x2 || !E || !poi_count_ok(n))
        return PO_EINVAL;
    st = po_fundamental_8pt(n, x1, x2, F);
    if (st != PO_OK)
        return st;
    return po_essential_project(F, E);
}
