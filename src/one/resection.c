/*
 * Spatial resection with known calibration from n ≥ 4 points (PnP) and its
 * maximum-likelihood refinement (resection.h): P3P starts on spread triples (p3p.c), the
 * one Levenberg–Marquardt driver (la/lm.h) on the reprojection error in pixels, the
 * rotation updated by Rodrigues (internal.h poi_rotation_exp).
 */
#include <math.h>
#include <string.h>

#include "internal.h"
#include "la/lm.h"
#include "resection_internal.h"
#include "porient/resection.h"

/* the observation i of o: the pixel u and the homogeneous object point Xh */
static inline void obs_get(const poi_resect_obs *o, size_t i, double u[2], double Xh[4])
{
    const size_t j = o->idx ? o->idx[i] : i;
    if (o->euclid) {
        const double *x = o->x + 2 * j, *X = o->X + 3 * j;
        u[0] = x[0];
        u[1] = x[1];
        Xh[0] = X[0];
        Xh[1] = X[1];
        Xh[2] = X[2];
        Xh[3] = 1.0;
    } else {
        const double *x = o->x + 3 * j, iw = 1.0 / x[2]; /* one division, not two */
        u[0] = x[0] * iw;
        u[1] = x[1] * iw;
        memcpy(Xh, o->X + 4 * j, sizeof(double) * 4);
    }
}

/*
 * The camera point Xc = R (X − X4 X0) of the homogeneous X, taken with X4 ≥ 0 (a point and
 * its negative are one point; at infinity X4 = 0 the direction as given), and its pixel
 * (u, v) through K (K33 = 1). 0 if it is not strictly in front (Xc3 ≤ 0) or not finite.
 */
static inline int project(const double K[9], const double R[9], const double X0[3], const double *X,
                   double Xc[3], double uv[2])
{
    double d[3], s = X[3] < 0.0 ? -1.0 : 1.0, xn, yn, iz;
    int k;
    for (k = 0; k < 3; k++)
        d[k] = s * (X[k] - X[3] * X0[k]);
    poi_matvec3(R, d, Xc);
    if (!(Xc[2] > 0.0))
        return 0;
    iz = 1.0 / Xc[2];
    xn = Xc[0] * iz;
    yn = Xc[1] * iz;
    uv[0] = K[0] * xn + K[1] * yn + K[2];
    uv[1] = K[4] * yn + K[5];
    return isfinite(uv[0]) && isfinite(uv[1]);
}

/* the cost, or a value > bail as soon as the partial sum exceeds it (HUGE_VAL: all) */
static double cost_bail(const poi_resect_obs *o, const double K[9], const double R[9],
                        const double X0[3], double bail)
{
    double c = 0.0;
    size_t i;
    for (i = 0; i < o->k && c <= bail; i++) {
        double Xc[3], uv[2], u[2], Xh[4], du, dv;
        obs_get(o, i, u, Xh);
        if (!project(K, R, X0, Xh, Xc, uv))
            return HUGE_VAL;
        du = uv[0] - u[0];
        dv = uv[1] - u[1];
        c += (o->w ? o->w[i] : 1.0) * (du * du + dv * dv);
    }
    return isfinite(c) ? c : HUGE_VAL;
}

/* cost_bail for all n homogeneous points, unweighted, no bail (the LM of po_resection
 * and po_refine_resection): the same sum in the same order, with the branches on the
 * observation's form out of the loop (a fifth of the instructions per point) */
static double cost_plain(size_t n, const double *x, const double *X, const double K[9],
                         const double R[9], const double X0[3])
{
    double c = 0.0;
    size_t i;
    for (i = 0; i < n; i++) {
        /* project's point, unsigned: the sign of X4 flips Xc, not Xc1/Xc3, Xc2/Xc3; a term
         * that is not finite makes c so, which the end tests */
        const double *xi = x + 3 * i, *Xi = X + 4 * i;
        const double iw = xi[2] == 1.0 ? 1.0 : 1.0 / xi[2]; /* no division for w = 1 */
        const double d0 = Xi[0] - Xi[3] * X0[0], d1 = Xi[1] - Xi[3] * X0[1],
                     d2 = Xi[2] - Xi[3] * X0[2];
        const double z = R[6] * d0 + R[7] * d1 + R[8] * d2, iz = 1.0 / z;
        const double xn = (R[0] * d0 + R[1] * d1 + R[2] * d2) * iz,
                     yn = (R[3] * d0 + R[4] * d1 + R[5] * d2) * iz;
        const double du = K[0] * xn + K[1] * yn + K[2] - xi[0] * iw,
                     dv = K[4] * yn + K[5] - xi[1] * iw;
        if (!((Xi[3] < 0.0 ? -z : z) > 0.0))
            return HUGE_VAL;
        c += du * du + dv * dv;
    }
    return isfinite(c) ? c : HUGE_VAL;
}

/* cost_bail for Euclidean observations (the refit of the RANSAC model: pixels n×2, points
 * n×3, a subset idx, weights w), no bail: the same sum in the same order */
static double cost_euclid(const poi_resect_obs *o, const double K[9], const double R[9],
                          const double X0[3])
{
    double c = 0.0;
    size_t i;
    for (i = 0; i < o->k; i++) {
        const size_t j = o->idx ? o->idx[i] : i;
        const double *xi = o->x + 2 * j, *Xi = o->X + 3 * j;
        const double d0 = Xi[0] - X0[0], d1 = Xi[1] - X0[1], d2 = Xi[2] - X0[2];
        const double z = R[6] * d0 + R[7] * d1 + R[8] * d2, iz = 1.0 / z;
        const double xn = (R[0] * d0 + R[1] * d1 + R[2] * d2) * iz,
                     yn = (R[3] * d0 + R[4] * d1 + R[5] * d2) * iz;
        const double du = K[0] * xn + K[1] * yn + K[2] - xi[0], dv = K[4] * yn + K[5] - xi[1];
        if (!(z > 0.0))
            return HUGE_VAL;
        c += (o->w ? o->w[i] : 1.0) * (du * du + dv * dv);
    }
    return isfinite(c) ? c : HUGE_VAL;
}

/* Σ w ‖x − π(K R (X − X0))‖² over the observations, HUGE_VAL if a point is behind the
 * camera (or on its principal plane) or a term is not finite */
static double resection_cost(const poi_resect_obs *o, const double K[9], const double R[9],
                             const double X0[3])
{
    if (!o->idx && !o->w && !o->euclid)
        return cost_plain(o->k, o->x, o->X, K, R, X0);
    if (o->euclid)
        return cost_euclid(o, K, R, X0);
    return cost_bail(o, K, R, X0, HUGE_VAL);
}

/*
 * The damping of the resection's LM: λ from 1e-3, ×10 on a rejected step, ÷10 on an
 * accepted one down to 1e-12; three rejected steps in a row or λ above 1e10 (no descent:
 * at the minimum a Gauss–Newton step only rounds, and raising λ from 1e-12 to the cap
 * would cost 22 more evaluations of the cost) or 100 linearisations end it, as does a step
 * decreasing the cost by ≤ 1e-10 of it (near the minimum the steps converge
 * quadratically: the next one would gain ~1e-20).
 * D = diag(N) (Marquardt's scaling: ω in radians, X0 in object units, c and xH, yH in
 * pixels have no common unit); a zero diagonal (a parameter the data do not see) gets 1.
 */
static const poi_lm_policy RESECTION_LM = {
    .lambda0 = 1e-3, .up = 10.0, .down = 10.0, .cap = 1e10, .floor = POI_LM_LAMBDA_FLOOR, .floor_clamps = 1,
    .max_tries = 3, .max_iter = 100, .accept_equal = 0, .rel_tol = 1e-10, .damp_add = 0.0,
    .damp_zero = 1.0,
    .singular = PO_OK};

/* the trial state: R ← exp(S(δω)) R, X0 ← X0 + δX0, c ← c + δc (K12, K22 scaled with it:
 * skew s and aspect 1 + m kept), xH, yH ← + δ */
static void apply_step(const double *delta, unsigned flags, const double K[9],
                       const double R[9], const double X0[3], double Kn[9], double Rn[9],
                       double X0n[3])
{
    double dR[9];
    int k = 6;
    poi_rotation_exp(delta, dR);
    poi_matmul(3, 3, 3, dR, R, Rn);
    X0n[0] = X0[0] + delta[3];
    X0n[1] = X0[1] + delta[4];
    X0n[2] = X0[2] + delta[5];
    memcpy(Kn, K, sizeof(double) * 9);
    if (flags & PO_RESECT_FOCAL) {
        const double f = (K[0] + delta[k++]) / K[0];
        Kn[0] = K[0] * f;
        Kn[1] = K[1] * f;
        Kn[4] = K[4] * f;
    }
    if (flags & PO_RESECT_PRINCIPAL) {
        Kn[2] = K[2] + delta[k++];
        Kn[5] = K[5] + delta[k];
    }
}

/* N = Jᵀ W J and g = −Jᵀ W r at (K, R, X0) for np parameters (ω, X0, [c], [xH, yH]) */
static void normal_equations(const poi_resect_obs *o, unsigned flags, int np, const double K[9],
                             const double R[9], const double X0[3], double *N, double *g)
{
    double NN[81] = {0}, gg[9] = {0};
    size_t i;
    int a, b;
    for (i = 0; i < o->k; i++) {
        const double w = o->w ? o->w[i] : 1.0;
        double Xc[3], uv[2], u[2], X[4], r[2], ju[3], jv[3], J[2][9], iz, s4;
        int l;
        obs_get(o, i, u, X);
        s4 = fabs(X[3]);
        if (!project(K, R, X0, X, Xc, uv) || !(w > 0.0))
            continue;
        iz = 1.0 / Xc[2];
        r[0] = uv[0] - u[0];
        r[1] = uv[1] - u[1];
        /* ∂(u, v)/∂Xc through xn = Xc1/Xc3, yn = Xc2/Xc3 */
        {
            const double xn = Xc[0] * iz, yn = Xc[1] * iz;
            ju[0] = K[0] * iz;
            ju[1] = K[1] * iz;
            ju[2] = -(K[0] * xn + K[1] * yn) * iz;
            jv[0] = 0.0;
            jv[1] = K[4] * iz;
            jv[2] = -K[4] * yn * iz;
        }
        /* ∂Xc/∂ω = −S(Xc) (left increment), ∂Xc/∂X0 = −|X4| R: jᵀ(−S(Xc)) = (Xc × j)ᵀ */
        for (l = 0; l < 2; l++) {
            const double *jj = l ? jv : ju;
            double cr[3], jR[3];
            poi_cross3(Xc, jj, cr);
            poi_matTvec3(R, jj, jR);
            J[l][0] = cr[0];
            J[l][1] = cr[1];
            J[l][2] = cr[2];
            J[l][3] = -s4 * jR[0];
            J[l][4] = -s4 * jR[1];
            J[l][5] = -s4 * jR[2];
        }
        a = 6;
        if (flags & PO_RESECT_FOCAL) {
            J[0][a] = (uv[0] - K[2]) / K[0];
            J[1][a] = (uv[1] - K[5]) / K[0];
            a++;
        }
        if (flags & PO_RESECT_PRINCIPAL) {
            J[0][a] = 1.0;
            J[1][a] = 0.0;
            J[0][a + 1] = 0.0;
            J[1][a + 1] = 1.0;
        }
        if (np == 6) /* the pose alone: fixed bounds the compiler unrolls (2× faster) */
            for (l = 0; l < 2; l++)
                for (a = 0; a < 6; a++) {
                    const double wa = w * J[l][a];
                    gg[a] -= wa * r[l];
                    for (b = 0; b <= a; b++)
                        NN[9 * a + b] += wa * J[l][b];
                }
        else
            for (l = 0; l < 2; l++)
                for (a = 0; a < np; a++) {
                    const double wa = w * J[l][a];
                    gg[a] -= wa * r[l];
                    for (b = 0; b <= a; b++)
                        NN[9 * a + b] += wa * J[l][b];
                }
    }
    for (a = 0; a < np; a++) {
        g[a] = gg[a];
        for (b = 0; b <= a; b++)
            N[np * a + b] = N[np * b + a] = NN[9 * a + b];
    }
}

/* one point's share of Σ w h hᵀ (packed lower triangle H) and −Σ w h r (gc) for
 * normal_equations_pose: p = (xn, yn, 1), s4 = |X4| / Xc3, residual (r0, r1) in pixels; a
 * weight w enters as √w on both rows, that is on K11, K12, K22 (the rows are linear in
 * them) and on r */
static inline void pose_point(const double K[9], double xn, double yn, double s4, double r0,
                              double r1, double H[21], double gc[6])
{
    double ea, eb, hu0, hu1, hu2, hu3, hu4, hu5, hv0, hv1, hv2, hv4, hv5;
    ea = K[0] * xn + K[1] * yn;
    eb = K[4] * yn;
    /* the rows hu (for u) and hv (for v) in scalars: written to an array and read
     * back as pairs they stalled on store forwarding */
    hu0 = -yn * ea - K[1];
    hu1 = K[0] + xn * ea;
    hu2 = xn * K[1] - yn * K[0];
    hu3 = s4 * K[0];
    hu4 = s4 * K[1];
    hu5 = -s4 * ea;
    hv0 = -yn * eb - K[4];
    hv1 = xn * eb;
    hv2 = xn * K[4];
    hv4 = s4 * K[4];
    hv5 = -s4 * eb;
    gc[0] -= hu0 * r0 + hv0 * r1;
    gc[1] -= hu1 * r0 + hv1 * r1;
    gc[2] -= hu2 * r0 + hv2 * r1;
    gc[3] -= hu3 * r0;
    gc[4] -= hu4 * r0 + hv4 * r1;
    gc[5] -= hu5 * r0 + hv5 * r1;
    H[0] += hu0 * hu0 + hv0 * hv0;
    H[1] += hu1 * hu0 + hv1 * hv0; H[2] += hu1 * hu1 + hv1 * hv1;
    H[3] += hu2 * hu0 + hv2 * hv0; H[4] += hu2 * hu1 + hv2 * hv1;
    H[5] += hu2 * hu2 + hv2 * hv2;
    H[6] += hu3 * hu0; H[7] += hu3 * hu1; H[8] += hu3 * hu2;
    H[9] += hu3 * hu3;
    H[10] += hu4 * hu0 + hv4 * hv0; H[11] += hu4 * hu1 + hv4 * hv1;
    H[12] += hu4 * hu2 + hv4 * hv2; H[13] += hu4 * hu3;
    H[14] += hu4 * hu4 + hv4 * hv4;
    H[15] += hu5 * hu0 + hv5 * hv0; H[16] += hu5 * hu1 + hv5 * hv1;
    H[17] += hu5 * hu2 + hv5 * hv2; H[18] += hu5 * hu3;
    H[19] += hu5 * hu4 + hv5 * hv4; H[20] += hu5 * hu5 + hv5 * hv5;
}

/*
 * The pose alone (np = 6), the same N and g as normal_equations, accumulated in the camera
 * frame: with p = Xc / Xc3 the rows of ∂(u, v)/∂(ω, X0) are h T, h = [p × q, |X4| j] for
 * j = q / Xc3 the pixel gradient (q = (K11, K12, −K11 xn − K12 yn) for u, (0, K22, −K22 yn)
 * for v) and T = diag(I, −R), so N = Tᵀ (Σ w h hᵀ) T and g = Tᵀ (−Σ w h r): the cross
 * products need no division by Xc3 and Rᵀ j is taken once on the sums instead of per point
 * (a third of the flops of the general form, where the iterations of PnP spend their time).
 */
static void normal_equations_pose(const poi_resect_obs *o, const double K[9], const double R[9],
                                  const double X0[3], double N[36], double g[6])
{
    double H[21] = {0}, gc[6] = {0}, A[3][3], B[3][3], C[3][3], BR[9], CR[9], Kw[9];
    const int plain = !o->idx && !o->w && !o->euclid;
    size_t i;
    int a, b, k;
    memcpy(Kw, K, sizeof Kw);
    for (i = 0; i < o->k; i++) {
        double xn, yn, s4, r0, r1;
        if (plain) { /* all points, unweighted: cost_plain's form */
            const double *xi = o->x + 3 * i, *Xi = o->X + 4 * i;
            const double iw = xi[2] == 1.0 ? 1.0 : 1.0 / xi[2];
            const double d0 = Xi[0] - Xi[3] * X0[0], d1 = Xi[1] - Xi[3] * X0[1],
                         d2 = Xi[2] - Xi[3] * X0[2];
            const double z = R[6] * d0 + R[7] * d1 + R[8] * d2, iz = 1.0 / z;
            xn = (R[0] * d0 + R[1] * d1 + R[2] * d2) * iz;
            yn = (R[3] * d0 + R[4] * d1 + R[5] * d2) * iz;
            r0 = K[0] * xn + K[1] * yn + K[2] - xi[0] * iw;
            r1 = K[4] * yn + K[5] - xi[1] * iw;
            s4 = fabs(Xi[3] * iz);
            if (!((Xi[3] < 0.0 ? -z : z) > 0.0) || !isfinite(r0) || !isfinite(r1))
                continue;
        } else if (o->euclid) { /* the RANSAC refit: cost_euclid's form, a weight as √w */
            const size_t j = o->idx ? o->idx[i] : i;
            const double *xi = o->x + 2 * j, *Xi = o->X + 3 * j, w = o->w ? o->w[i] : 1.0;
            const double d0 = Xi[0] - X0[0], d1 = Xi[1] - X0[1], d2 = Xi[2] - X0[2];
            const double z = R[6] * d0 + R[7] * d1 + R[8] * d2, iz = 1.0 / z;
            const double sw = o->w ? sqrt(w) : 1.0;
            xn = (R[0] * d0 + R[1] * d1 + R[2] * d2) * iz;
            yn = (R[3] * d0 + R[4] * d1 + R[5] * d2) * iz;
            r0 = K[0] * xn + K[1] * yn + K[2] - xi[0];
            r1 = K[4] * yn + K[5] - xi[1];
            s4 = iz;
            if (!(z > 0.0) || !(w > 0.0) || !isfinite(r0) || !isfinite(r1))
                continue;
            Kw[0] = sw * K[0];
            Kw[1] = sw * K[1];
            Kw[4] = sw * K[4];
            r0 *= sw;
            r1 *= sw;
        } else {
            const double w = o->w ? o->w[i] : 1.0;
            double Xc[3], uv[2], u[2], X[4], iz, sw;
            obs_get(o, i, u, X);
            if (!project(K, R, X0, X, Xc, uv) || !(w > 0.0))
                continue;
            iz = 1.0 / Xc[2];
            xn = Xc[0] * iz;
            yn = Xc[1] * iz;
            s4 = fabs(X[3]) * iz;
            sw = o->w ? sqrt(w) : 1.0;
            Kw[0] = sw * K[0];
            Kw[1] = sw * K[1];
            Kw[4] = sw * K[4];
            r0 = sw * (uv[0] - u[0]);
            r1 = sw * (uv[1] - u[1]);
        }
        pose_point(Kw, xn, yn, s4, r0, r1, H, gc);
    }
    /* the blocks of Σ w h hᵀ: A (ω ω), B (ω t), C (t t), from the packed lower triangle */
    for (a = 0, k = 0; a < 6; a++)
        for (b = 0; b <= a; b++, k++) {
            if (a < 3)
                A[a][b] = A[b][a] = H[k];
            else if (b < 3)
                B[b][a - 3] = H[k];
            else
                C[a - 3][b - 3] = C[b - 3][a - 3] = H[k];
        }
    poi_matmul(3, 3, 3, &B[0][0], R, BR);
    poi_matmul(3, 3, 3, &C[0][0], R, CR);
    for (a = 0; a < 3; a++) {
        g[a] = gc[a];
        g[3 + a] = -(R[a] * gc[3] + R[3 + a] * gc[4] + R[6 + a] * gc[5]);
        for (b = 0; b < 3; b++) {
            N[6 * a + b] = A[a][b];
            N[6 * a + 3 + b] = N[6 * (3 + b) + a] = -BR[3 * a + b];
            /* Rᵀ C R */
            N[6 * (3 + a) + 3 + b] = R[a] * CR[b] + R[3 + a] * CR[3 + b] + R[6 + a] * CR[6 + b];
        }
    }
}

static int param_count(unsigned flags)
{
    return 6 + ((flags & PO_RESECT_FOCAL) ? 1 : 0) + ((flags & PO_RESECT_PRINCIPAL) ? 2 : 0);
}

po_status poi_resection_lm(const poi_resect_obs *o, unsigned flags, double K[9], double R[9],
                           double X0[3], double *cost)
{
    double work[POI_LM_WORK(9)], Kc[9], Rc[9], Xc[3], Kt[9], Rt[9], Xt[3];
    const int np = param_count(flags);
    poi_lm lm;
    int rq;
    memcpy(Kc, K, sizeof Kc);
    memcpy(Rc, R, sizeof Rc);
    memcpy(Xc, X0, sizeof Xc);
    memcpy(Kt, K, sizeof Kt);
    memcpy(Rt, R, sizeof Rt);
    memcpy(Xt, X0, sizeof Xt);
    poi_lm_start(&lm, &RESECTION_LM, np, work, resection_cost(o, Kc, Rc, Xc));
    if (!isfinite(lm.cost))
        return PO_EDEGENERATE;
    while ((rq = poi_lm_next(&lm)) != POI_LM_DONE) {
        if (rq == POI_LM_LINEARIZE) {
            if (np == 6)
                normal_equations_pose(o, Kc, Rc, Xc, lm.N, lm.g);
            else
                normal_equations(o, flags, np, Kc, Rc, Xc, lm.N, lm.g);
        } else if (rq == POI_LM_TRIAL) {
            apply_step(lm.delta, flags, Kc, Rc, Xc, Kt, Rt, Xt);
            lm.trial = resection_cost(o, Kt, Rt, Xt);
        } else {
            memcpy(Kc, Kt, sizeof Kc);
            memcpy(Rc, Rt, sizeof Rc);
            memcpy(Xc, Xt, sizeof Xc);
        }
    }
    if (lm.status != PO_OK || !poi_finite(Rc, 9) || !poi_finite(Xc, 3) || !poi_finite(Kc, 9))
        return lm.status != PO_OK ? lm.status : PO_EDEGENERATE;
    memcpy(K, Kc, sizeof Kc);
    memcpy(R, Rc, sizeof Rc);
    memcpy(X0, Xc, sizeof Xc);
    if (cost)
        *cost = lm.cost;
    return PO_OK;
}

/* ---- checks of the public entry points ---- */

/* an entry below the diagonal of K up to this fraction of ‖K‖ counts as 0: a K that was
 * printed and read back, or computed from a decomposition, holds rounding there */
#define K_LOWER_TOL 1e-12

/* K / K33 into Kn; 0 unless upper triangular (|K21|, |K31|, |K32| ≤ 1e-12 ‖K‖) and regular */
static int calibration(const double K[9], double Kn[9], double Ki[9])
{
    const double s = poi_norm(K, 9);
    int i;
    if (K[8] == 0.0 || fabs(K[3]) > K_LOWER_TOL * s || fabs(K[6]) > K_LOWER_TOL * s ||
        fabs(K[7]) > K_LOWER_TOL * s)
        return 0;
    for (i = 0; i < 9; i++)
        Kn[i] = K[i] / K[8];
    Kn[3] = Kn[6] = Kn[7] = 0.0;
    Kn[8] = 1.0;
    return Kn[0] != 0.0 && Kn[4] != 0.0 && poi_inv3(Kn, Ki, 0.0);
}

/* every image point finite (w ≠ 0) and, when need_finite, every object point (X4 ≠ 0) */
static int points_usable(size_t n, const double *x, const double *X, int need_finite)
{
    size_t i;
    for (i = 0; i < n; i++)
        if (x[3 * i + 2] == 0.0 || (need_finite && X[4 * i + 3] == 0.0) ||
            (X[4 * i] == 0.0 && X[4 * i + 1] == 0.0 && X[4 * i + 2] == 0.0 &&
             X[4 * i + 3] == 0.0))
            return 0;
    return 1;
}

/* ---- PnP: P3P starts on spread triples, LM on all points ---- */

static void euclid3(const double *X, double e[3])
{
    /* one division, not three, and none for the common X4 = 1 (spread_points runs five
     * passes over the points) */
    const double iw = X[3] == 1.0 ? 1.0 : 1.0 / X[3];
    e[0] = X[0] * iw;
    e[1] = X[1] * iw;
    e[2] = X[2] * iw;
}

static double dist2(const double a[3], const double b[3])
{
    return poi_sq(a[0] - b[0]) + poi_sq(a[1] - b[1]) + poi_sq(a[2] - b[2]);
}

/*
 * The four corners of the starts: a the point farthest from the centroid, b the farthest
 * from a, c the farthest from the line ab, d the farthest from the plane abc or, for planar
 * points (d within 1e-6 |ab| of it), the one whose nearest of a, b, c is farthest.
 * 0 for collinear points (c within 1e-9 |ab| of the line).
 */
static int spread_points(size_t n, const double *X, size_t q[4])
{
    double m[3] = {0, 0, 0}, e[3], A[3], B[3], C[3], ab[3], nrm[3], best;
    size_t i;
    int k;
    for (i = 0; i < n; i++) {
        euclid3(X + 4 * i, e);
        for (k = 0; k < 3; k++)
            m[k] += e[k] / (double)n;
    }
    for (k = 0; k < 4; k++)
        q[k] = 0;
    for (best = -1.0, i = 0; i < n; i++) {
        euclid3(X + 4 * i, e);
        if (dist2(e, m) > best) {
            best = dist2(e, m);
            q[0] = i;
        }
    }
    euclid3(X + 4 * q[0], A);
    for (best = -1.0, i = 0; i < n; i++) {
        euclid3(X + 4 * i, e);
        if (dist2(e, A) > best) {
            best = dist2(e, A);
            q[1] = i;
        }
    }
    euclid3(X + 4 * q[1], B);
    for (k = 0; k < 3; k++)
        ab[k] = B[k] - A[k];
    for (best = -1.0, i = 0; i < n; i++) {
        double d[3], cr[3];
        euclid3(X + 4 * i, e);
        for (k = 0; k < 3; k++)
            d[k] = e[k] - A[k];
        poi_cross3(ab, d, cr);
        if (poi_dot3(cr, cr) > best) {
            best = poi_dot3(cr, cr);
            q[2] = i;
        }
    }
    /* best = (|ab| · dist(c, ab))² */
    if (!(best > 1e-18 * poi_sq(poi_dot3(ab, ab))))
        return 0;
    euclid3(X + 4 * q[2], C);
    {
        double ac[3];
        for (k = 0; k < 3; k++)
            ac[k] = C[k] - A[k];
        poi_cross3(ab, ac, nrm);
        poi_scale_unit(nrm, 3);
    }
    for (best = -1.0, i = 0; i < n; i++) {
        double d[3], h;
        euclid3(X + 4 * i, e);
        for (k = 0; k < 3; k++)
            d[k] = e[k] - A[k];
        h = fabs(poi_dot3(nrm, d));
        if (h > best) {
            best = h;
            q[3] = i;
        }
    }
    if (best <= 1e-6 * sqrt(poi_dot3(ab, ab))) {
        for (best = -1.0, i = 0; i < n; i++) {
            double h;
            euclid3(X + 4 * i, e);
            h = fmin(dist2(e, A), fmin(dist2(e, B), dist2(e, C)));
            if (h > best) {
                best = h;
                q[3] = i;
            }
        }
    }
    return 1;
}

/* the poses of P3P on the triple t: unit rays through K⁻¹; their number (0 if degenerate) */
static int triple_poses(const double *x, const double *X, const double Ki[9], const size_t t[3],
                        double R[36], double X0[12])
{
    double y[9], Xe[9];
    int k, n;
    for (k = 0; k < 3; k++) {
        double r[3];
        poi_matvec3(Ki, x + 3 * t[k], r);
        if (!poi_unit_ray(r, y + 3 * k))
            return 0;
        euclid3(X + 4 * t[k], Xe + 3 * k);
    }
    n = poi_p3p(y, Xe, R, X0);
    return n > 0 ? n : 0;
}

/* the starts refined: the best by the spread score, and those within this factor of it */
#define START_FACTOR 4.0
#define SCORE_POINTS 32

po_status po_resection(size_t n, const double *x, const double *X, const double K[9],
                       double R[9], double X0[3])
{
    static const int tri[4][3] = {{0, 1, 2}, {0, 1, 3}, {0, 2, 3}, {1, 2, 3}};
    double Kn[9], Ki[9], Rs[16 * 9], Xs[16 * 3], score[16], Rb[9], Xb[3], cb = HUGE_VAL,
        extent = 0.0, best;
    size_t q[4], sidx[SCORE_POINTS], i;
    poi_resect_obs all, sub;
    double Rr[16 * 9], Xr[16 * 3]; /* the minima found */
    int ns = 0, t, k, order[16], nd = 0;
    if (!x || !X || !K || !R || !X0 || !poi_count_ok(n))
        return PO_EINVAL;
    if (n < 4)
        return PO_ETOOFEW;
    if (!poi_finite(x, 3 * n) || !poi_finite(X, 4 * n) || !poi_finite(K, 9))
        return PO_ENONFINITE;
    if (!calibration(K, Kn, Ki) || !points_usable(n, x, X, 1) || !spread_points(n, X, q))
        return PO_EDEGENERATE;
    {
        double A[3], B[3];
        euclid3(X + 4 * q[0], A);
        euclid3(X + 4 * q[1], B);
        extent = sqrt(dist2(A, B));
    }
    for (t = 0; t < 4; t++) {
        const size_t tr[3] = {q[tri[t][0]], q[tri[t][1]], q[tri[t][2]]};
        if (tr[0] == tr[1] || tr[0] == tr[2] || tr[1] == tr[2])
            continue;
        ns += triple_poses(x, X, Ki, tr, Rs + 9 * ns, Xs + 3 * ns);
    }
    if (ns == 0)
        return PO_EDEGENERATE;
    /* score every pose on up to SCORE_POINTS points spread through the list */
    sub.x = x;
    sub.X = X;
    sub.w = NULL;
    sub.idx = sidx;
    sub.euclid = 0;
    sub.k = n < SCORE_POINTS ? n : SCORE_POINTS;
    for (i = 0; i < sub.k; i++)
        sidx[i] = i * n / sub.k;
    /* branch and bound: a pose is only scored to where it exceeds START_FACTOR times the
     * best so far (it would not be refined) */
    for (k = 0, best = HUGE_VAL; k < ns; k++) {
        score[k] = cost_bail(&sub, Kn, Rs + 9 * k, Xs + 3 * k, START_FACTOR * best);
        if (score[k] < best)
            best = score[k];
        order[k] = k;
    }
    for (k = 1; k < ns; k++) /* insertion sort by score (stable: ties in P3P order) */
        for (t = k; t > 0 && score[order[t]] < score[order[t - 1]]; t--) {
            int tmp = order[t];
            order[t] = order[t - 1];
            order[t - 1] = tmp;
        }
    all.x = x;
    all.X = X;
    all.w = NULL;
    all.idx = NULL;
    all.euclid = 0;
    all.k = n;
    for (k = 0; k < ns && isfinite(score[order[k]]); k++) {
        const int j = order[k];
        double Rj[9], Xj[3], Kj[9], c;
        int dup = 0;
        /* another start only if it fits the scored points nearly as well as the refined
         * minimum fits them on average: a start of the same basin fits its three points
         * exactly and the others worse than the minimum, one of another basin far worse */
        if (k > 0 && !(score[j] <= START_FACTOR * score[order[0]] &&
                       score[j] / (double)sub.k <= START_FACTOR * cb / (double)n))
            break;
        /* a start near a minimum already found (the same solution from another triple, in
         * its basin: the distinct solutions of P3P are far apart, a mirror or a turn) */
        for (t = 0; t < nd && !dup; t++) {
            const double *Rd = Rr + 9 * t, *Xd = Xr + 3 * t;
            double dr = 0.0;
            int l;
            for (l = 0; l < 9; l++)
                dr += fabs(Rd[l] - Rs[9 * j + l]);
            dup = dr < 0.05 && sqrt(dist2(Xd, Xs + 3 * j)) < 0.02 * extent;
        }
        if (dup)
            continue;
        memcpy(Rj, Rs + 9 * j, sizeof Rj);
        memcpy(Xj, Xs + 3 * j, sizeof Xj);
        memcpy(Kj, Kn, sizeof Kj);
        if (poi_resection_lm(&all, 0, Kj, Rj, Xj, &c) != PO_OK)
            continue;
        memcpy(Rr + 9 * nd, Rj, sizeof Rj);
        memcpy(Xr + 3 * nd, Xj, sizeof Xj);
        nd++;
        if (c < cb) {
            cb = c;
            memcpy(Rb, Rj, sizeof Rb);
            memcpy(Xb, Xj, sizeof Xb);
        }
    }
    if (!isfinite(cb))
        return PO_EDEGENERATE;
    memcpy(R, Rb, sizeof Rb);
    memcpy(X0, Xb, sizeof Xb);
    return PO_OK;
}

/* ---- the maximum-likelihood refinement ---- */

po_status po_refine_resection(size_t n, const double *x, const double *X, unsigned flags,
                              double K[9], double R[9], double X0[3], double *rms)
{
    const unsigned known = PO_RESECT_FOCAL | PO_RESECT_PRINCIPAL;
    double Kn[9], Ki[9], Rc[9], Xc[3], c;
    poi_resect_obs all;
    po_status st;
    if (!x || !X || !K || !R || !X0 || !poi_count_ok(n) || (flags & ~known))
        return PO_EINVAL;
    if (n < 4 || 2 * n < (size_t)param_count(flags) + 1)
        return PO_ETOOFEW;
    if (!poi_finite(x, 3 * n) || !poi_finite(X, 4 * n) || !poi_finite(K, 9) ||
        !poi_finite(R, 9) || !poi_finite(X0, 3))
        return PO_ENONFINITE;
    if (!calibration(K, Kn, Ki) || !points_usable(n, x, X, 0))
        return PO_EDEGENERATE;
    memcpy(Rc, R, sizeof Rc);
    memcpy(Xc, X0, sizeof Xc);
    all.x = x;
    all.X = X;
    all.w = NULL;
    all.idx = NULL;
    all.euclid = 0;
    all.k = n;
    st = poi_resection_lm(&all, flags, Kn, Rc, Xc, &c);
    if (st != PO_OK)
        return st;
    if (flags)
        memcpy(K, Kn, sizeof Kn);
    memcpy(R, Rc, sizeof Rc);
    memcpy(X0, Xc, sizeof Xc);
    if (rms)
        *rms = sqrt(c / (double)n);
    return PO_OK;
}

/* ---- for the resection from lines and points (resection_lines.c) ---- */

int poi_resection_calibration(const double K[9], double Kn[9], double Ki[9])
{
    return calibration(K, Kn, Ki);
}

double poi_resection_points_cost(const poi_resect_obs *o, const double K[9], const double R[9],
                                 const double X0[3], double bail)
{
    return cost_bail(o, K, R, X0, bail);
}

void poi_resection_points_normal(const poi_resect_obs *o, const double K[9], const double R[9],
                                 const double X0[3], double N[36], double g[6])
{
    normal_equations(o, 0, 6, K, R, X0, N, g);
}
