/*
 * Two images: the focal lengths of both cameras from F with known principal points
 * (Bougnoux 1998), in the orientation x1ᵀ F x2 = 0 of DE (17), EN (3).
 */
#include <math.h>
#include <string.h>

#include "internal.h"
#include "linalg.h"
#include "two_images_internal.h"
#include "porient/two_images.h"

/* ---- focal lengths (Bougnoux) -------------------------------------------------------- */

/*
 * Bougnoux's f² of the camera whose principal point is p (here e3) in the Hartley–Zisserman
 * form x'ᵀ Fh x = 0 with e' the epipole of the other image (Fhᵀ e' = 0), Ĩ = diag(1, 1, 0):
 *   f² = −(p'ᵀ [e']× Ĩ Fh p)(pᵀ Fhᵀ p') / (p'ᵀ [e']× Ĩ Fh Ĩ Fhᵀ p').
 * With p = p' = e3 the factor pᵀ Fhᵀ p' = Fh33 vanishes exactly when the optical axes meet
 * (are coplanar with the base); the denominator then vanishes too.
 */
static int bougnoux_f2(const double Fh[9], const double ep[3], double *f2)
{
    static const double p[3] = {0.0, 0.0, 1.0};
    double S[9], SI[9], SIF[9], IFt[9], A[9], Fht[9], num1, num2, den, fn = poi_norm(Fh, 9);
    int i;
    poi_skew3(ep, S);
    memcpy(SI, S, sizeof S);
    for (i = 0; i < 3; i++)
        SI[3 * i + 2] = 0.0; /* [e']× Ĩ */
    poi_matmul(3, 3, 3, SI, Fh, SIF);
    poi_transpose3(Fh, Fht);
    memcpy(IFt, Fht, sizeof Fht);
    IFt[6] = IFt[7] = IFt[8] = 0.0; /* Ĩ Fhᵀ */
    poi_matmul(3, 3, 3, SIF, IFt, A);
    num1 = poi_bilinear3(p, SIF, p);
    num2 = poi_bilinear3(p, Fht, p);
    den = poi_bilinear3(p, A, p);
    /* critical: the axes' coplanarity with the base makes both vanish (0/0) */
    if (!(fabs(num2) > 1e-10 * fn) || !(fabs(den) > 1e-10 * fn * fn * fn))
        return 0;
    *f2 = -num1 * num2 / den;
    return isfinite(*f2) && *f2 > 0.0;
}

po_status po_focal_lengths_from_fundamental(const double F[9], const double pp1[2],
                                            const double pp2[2], double *f1, double *f2)
{
    double H1[9] = {0}, H2[9] = {0}, A[9], Ft[9], Fh[9], Fht[9], e1[3], e2[3], L, g1, g2;
    po_status st;
    if (!F || !pp1 || !pp2 || !f1 || !f2)
        return PO_EINVAL;
    if (!poi_finite(F, 9) || !poi_finite(pp1, 2) || !poi_finite(pp2, 2))
        return PO_ENONFINITE;
    /* centre each image on its principal point and scale by a nominal length L (pixels) so
     * that f is of order one in the new units and the thresholds are meaningful:
     * x = Hi x̃ with Hi = [[L, 0, px], [0, L, py], [0, 0, 1]], F̃ = H1ᵀ F H2 */
    L = fmax(1.0, fmax(fmax(fabs(pp1[0]), fabs(pp1[1])), fmax(fabs(pp2[0]), fabs(pp2[1]))));
    H1[0] = H1[4] = L;
    H1[2] = pp1[0];
    H1[5] = pp1[1];
    H1[8] = 1.0;
    H2[0] = H2[4] = L;
    H2[2] = pp2[0];
    H2[5] = pp2[1];
    H2[8] = 1.0;
    poi_transpose3(H1, A);
    poi_matmul(3, 3, 3, A, F, Ft);
    poi_matmul(3, 3, 3, Ft, H2, Fht); /* F̃ (our convention) */
    if (!poi_normalize_signed(Fht, 9))
        return PO_EDEGENERATE;
    st = poi_null_vectors_F(Fht, e1, e2);
    if (st != PO_OK)
        return st;
    /* camera 1: Fh = F̃ᵀ (x2ᵀ Fh x1 = 0), e' = e2; camera 2: the roles swap, Fh = F̃, e' = e1 */
    poi_transpose3(Fht, Fh);
    if (!bougnoux_f2(Fh, e2, &g1) || !bougnoux_f2(Fht, e1, &g2))
        return PO_EDEGENERATE;
    *f1 = L * sqrt(g1);
    *f2 = L * sqrt(g2);
    return PO_OK;
}
