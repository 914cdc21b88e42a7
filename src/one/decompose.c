/*
 * One image, DE (13)–(16): the decomposition P = λ K R [I | −X0] by the RQ decomposition of
 * the left 3×3 of P. Conventions (signs of K, the photogrammetric c < 0) in
 * include/porient/one_image.h.
 */
#include <math.h>
#include <string.h>

#include "internal.h"
#include "linalg.h"
#include "porient/one_image.h"

/* ---- decomposition, DE (13)–(16) ----------------------------------------------- */

po_status po_decompose_krx_ex(const double P[12], unsigned flags, double K[9], double R[9],
                              double X0[3], double *lambda)
{
    double M[9], Kq[9], Q[9], A[9], p4[3], X[3], Ko[9], Ro[9], det, nm, lam, sg;
    int i, j;
    if (!P || (flags & ~PO_KRX_PHOTOGRAMMETRIC) != 0)
        return PO_EINVAL;
    if (!poi_finite(P, 12))
        return PO_ENONFINITE;
    for (i = 0; i < 3; i++) {
        for (j = 0; j < 3; j++)
            M[3 * i + j] = P[4 * i + j];
        p4[i] = P[4 * i + 3];
    }
    det = poi_det3(M);
    nm = poi_norm(M, 9);
    if (!(fabs(det) > POI_TOL_SINGULAR * nm * nm * nm))
        return PO_EDEGENERATE; /* camera at infinity, or rank P < 3 */
    /* DE (13): X0 = −M⁻¹ p4 = −adj(M) p4 / det M */
    poi_adj3(M, A);
    for (i = 0; i < 3; i++)
        X[i] = -poi_dot3(A + 3 * i, p4) / det;
    /*
     * M = λ K R. The RQ decomposition M = Kq Q (Q proper, Kq11, Kq22 ≥ 0) is unique up to
     * Kq D, D Q with D = diag(±1, ±1, ±1), det D = +1. K33 = 1 and K11, K22 > 0 leave one
     * choice: λ = Kq33, which has the sign of det M (det K > 0, det R = 1), and
     * D = diag(sign λ, sign λ, 1), so K = Kq D / λ has a positive diagonal and R = D Q stays
     * proper. (The Cholesky route of DE (14)–(15), K Kᵀ = M Mᵀ, gives the same K, R but
     * squares the condition number of M.)
     */
    poi_rq3(M, Kq, Q);
    lam = Kq[8];
    sg = lam < 0.0 ? -1.0 : 1.0;
    if (flags & PO_KRX_PHOTOGRAMMETRIC)
        sg = -sg; /* c < 0: K D' and D' R with D' = diag(−1, −1, 1) on top of the above */
    for (i = 0; i < 3; i++) {
        Ko[3 * i + 0] = Kq[3 * i + 0] * sg / lam;
        Ko[3 * i + 1] = Kq[3 * i + 1] * sg / lam;
        Ko[3 * i + 2] = Kq[3 * i + 2] / lam;
        Ro[i] = Q[i] * sg;
        Ro[3 + i] = Q[3 + i] * sg;
        Ro[6 + i] = Q[6 + i];
    }
    Ko[3] = Ko[6] = Ko[7] = 0.0;
    Ko[8] = 1.0;
    if (!poi_finite(X, 3) || !poi_finite(Ko, 9) || !poi_finite(Ro, 9))
        return PO_ENONFINITE; /* finite input whose products overflow (det, adj(M) p4) */
    if (K)
        memcpy(K, Ko, sizeof Ko);
    if (R)
        memcpy(R, Ro, sizeof Ro);
    if (X0)
        memcpy(X0, X, sizeof X);
    if (lambda)
        *lambda = lam;
    return PO_OK;
}

po_status po_decompose_krx(const double P[12], double K[9], double R[9], double X0[3])
{
    if (!K || !R || !X0)
        return PO_EINVAL;
    return po_decompose_krx_ex(P, 0u, K, R, X0, NULL);
}
