/*
 * Three images, EN §6.2 / DE §5.2.3: the Euclidean parametrisation of the tensor by the 11
 * orientation parameters of the triplet with known calibrations, by Levenberg–Marquardt
 * from the algebraic estimate.
 */
#include <float.h>
#include <math.h>
#include <string.h>

#include "conditioning.h"
#include "internal.h"
#include "la/lm.h"
#include "linalg.h"
#include "three_estimate.h"
#include "three_internal.h"
#include "porient/three_images.h"
#include "porient/geometry.h"

#define LA_N 3
#include "small_tmpl.h"

/* ---- Euclidean parametrisation: 11 orientation parameters (EN §6.2, DE §5.2.3) ---- */

/* the state moved by the 11 parameters p: rotation vectors of cameras 2, 3 (applied on the
 * left), a step of X02 in its tangent plane (basis B), a step of X03 */
static void euclid_step(const euclid *e, const double B[6], const double p[11], euclid *out)
{
    double dR[9];
    int i;
    poi_rotation_exp(p, dR);
    poi_matmul(3, 3, 3, dR, e->R2, out->R2);
    poi_rotation_exp(p + 3, dR);
    poi_matmul(3, 3, 3, dR, e->R3, out->R3);
    for (i = 0; i < 3; i++) {
        out->X02[i] = e->X02[i] + p[6] * B[i] + p[7] * B[3 + i];
        out->X03[i] = e->X03[i] + p[8 + i];
    }
    poi_scale_unit(out->X02, 3);
}

static void euclid_projection(const double K[9], const double R[9], const double X0[3],
                              double P[12])
{
    double KR[9];
    int i;
    poi_matmul(3, 3, 3, K, R, KR);
    for (i = 0; i < 3; i++) {
        P[4 * i] = KR[3 * i]; P[4 * i + 1] = KR[3 * i + 1]; P[4 * i + 2] = KR[3 * i + 2];
        P[4 * i + 3] = -poi_dot3(KR + 3 * i, X0);
    }
}

/* the tensor of the state in image coordinates (unit norm) */
static po_status euclid_tensor(const euclid *e, const double K[27], double T[27])
{
    double P1[12] = {0}, P2[12], P3[12];
    int i;
    po_status st;
    for (i = 0; i < 3; i++) {
        P1[4 * i] = K[3 * i]; P1[4 * i + 1] = K[3 * i + 1]; P1[4 * i + 2] = K[3 * i + 2];
    }
    euclid_projection(K + 9, e->R2, e->X02, P2);
    euclid_projection(K + 18, e->R3, e->X03, P3);
    if ((st = po_trifocal_from_projections(P1, P2, P3, T)) != PO_OK)
        return st;
    poi_scale_unit(T, 27);
    return PO_OK;
}

/* the algebraic residual R t̃ / ‖t̃‖ of the state, t̃ its tensor in conditioned coordinates
 * (R packed upper triangular) */
static po_status euclid_residual(const euclid *e, const double K[27], const poi_cond2 c[3],
                                 const double *R, double r[27])
{
    double T[27], Tc[27], C1i[9], C2[9], C3[9];
    po_status st = euclid_tensor(e, K, T);
    if (st != PO_OK)
        return st;
    /* t̃ = T ×1 C1⁻ᵀ ×2 C2 ×3 C3, the inverse of poi_uncondition_T */
    poi_cond2_inverse(c, C1i);
    poi_cond2_matrix(c + 1, C2);
    poi_cond2_matrix(c + 2, C3);
    poi_tensor_transform(T, C1i, C2, C3, Tc);
    poi_scale_unit(Tc, 27);
    packed_mul(R, Tc, r);
    return PO_OK;
}

/* the damping of the Euclidean refinement: λ from 1e-3 (the start is the algebraic
 * tensor's orientation), ×10 per rejected step up to 1e8, ÷10 while above 1e-6; a step
 * keeping the error is taken; 50 linearisations, a relative decrease ≤ 1e-12 is the
 * minimum. D = diag(N), applied as N_kk (1 + λ). A singular damped system: more damping. */
static const poi_lm_policy EUCLID_LM = {
    .lambda0 = 1e-3, .up = 10.0, .down = 10.0, .cap = 1e8, .floor = 1e-6, .max_iter = 50,
    .accept_equal = 1, .rel_tol = POI_LM_REL_TOL, .damp_mul = 1, .singular = PO_OK};

po_status po_trifocal_euclidean(size_t npts, const double *x1, const double *x2,
                                const double *x3, size_t nlines, const double *l1,
                                const double *l2, const double *l3, const double K1[9],
                                const double K2[9], const double K3[9], double T[27],
                                double R2[9], double X02[3], double R3[9], double X03[3])
{
    tri_input in;
    tri_work w;
    const double *R = w.R;
    /* after the algebraic estimate: in the scratch of the earlier stages */
    double *Ta = w.u.lm.Ta, *r = w.u.lm.r, *K = w.u.lm.K, *B = w.u.lm.B, *J = w.R + NPACK;
    euclid *e = &w.u.lm.e;
    double Tc[27], *t = w.R + NPACK + N27 * 11, Ki[9]; /* t: after R is packed */
    poi_lm lm;
    int i, j, rq;
    po_status st = poi_trifocal_check_input(npts, x1, x2, x3, nlines, l1, l2, l3, T);
    if (st != PO_OK)
        return st;
    if (!K1 || !K2 || !K3 || !R2 || !X02 || !R3 || !X03)
        return PO_EINVAL;
    if (npts == 0)
        return PO_ETOOFEW; /* the sign of the base needs points */
    if (!poi_finite(K1, 9) || !poi_finite(K2, 9) || !poi_finite(K3, 9))
        return PO_ENONFINITE;
    if (!poi_inv3(K1, Ki, 1e-14) || !poi_inv3(K2, Ki, 1e-14) || !poi_inv3(K3, Ki, 1e-14))
        return PO_EDEGENERATE;
    /* approximate values: the algebraic tensor and its orientation */
    poi_trifocal_set_input(&in, npts, x1, x2, x3, nlines, l1, l2, l3);
    if ((st = poi_trifocal_linear_conditioned(&in, 1, &w, Tc)) != PO_OK)
        return st;
    pack_upper(w.R);
    if ((st = poi_trifocal_algebraic_conditioned(&w, Tc, t)) != PO_OK)
        return st;
    poi_uncondition_T(in.c, t, Ta);
    poi_scale_unit(Ta, 27);
    memcpy(K, K1, 9 * sizeof(double));
    memcpy(K + 9, K2, 9 * sizeof(double));
    memcpy(K + 18, K3, 9 * sizeof(double));
    if ((st = po_trifocal_orientation(Ta, K1, K2, K3, npts, x1, x2, e->R2, e->X02, e->R3,
                                      e->X03)) != PO_OK)
        return st;
    /* Levenberg–Marquardt over the 11 parameters on the same algebraic error */
    if ((st = euclid_residual(e, K, in.c, R, r)) != PO_OK)
        return st;
    poi_lm_start(&lm, &EUCLID_LM, 11, w.u.lm.work, poi_dot27(r, r));
    while ((rq = poi_lm_next(&lm)) != POI_LM_DONE) {
        double *rn = w.u.lm.rn;
        euclid *en = &w.u.lm.en;
        if (rq == POI_LM_LINEARIZE) {
            const double h = 1e-7;
            /* the tangent basis of X02 */
            double a[3] = {1, 0, 0};
            if (fabs(e->X02[0]) > 0.6) {
                a[0] = 0; a[1] = 1;
            }
            poi_cross3(e->X02, a, B);
            poi_scale_unit(B, 3);
            poi_cross3(e->X02, B, B + 3);
            for (j = 0; j < 11; j++) {
                double *pj = w.u.lm.pj, *rj = w.u.lm.rj;
                memset(pj, 0, sizeof(double) * 11);
                pj[j] = h;
                euclid_step(e, B, pj, en);
                if ((st = euclid_residual(en, K, in.c, R, rj)) != PO_OK)
                    return st;
                for (i = 0; i < N27; i++)
                    J[i * 11 + j] = (rj[i] - r[i]) / h;
            }
            poi_trifocal_normal_equations(J, r, 11, lm.N, lm.g);
        } else if (rq == POI_LM_TRIAL) {
            euclid_step(e, B, lm.delta, en);
            if ((st = euclid_residual(en, K, in.c, R, rn)) != PO_OK)
                return st;
            lm.trial = poi_dot27(rn, rn);
        } else {
            *e = *en;
            memcpy(r, rn, sizeof(double) * N27);
        }
    }
    if ((st = euclid_tensor(e, K, t)) != PO_OK)
        return st;
    memcpy(T, t, sizeof(double) * N27);
    memcpy(R2, e->R2, sizeof e->R2);
    memcpy(X02, e->X02, sizeof e->X02);
    memcpy(R3, e->R3, sizeof e->R3);
    memcpy(X03, e->X03, sizeof e->X03);
    return PO_OK;
}
