/*
 * Uncertainty of the one-image estimates (docs/uncertainty.md): the
 * first-order covariance of the DLT's P and of the maximum-likelihood P of
 * po_refine_projection, σ0, and the covariance of the 11 parameters of P = λ K R [I | −X0]
 * (EN §4.2, DE (13)). Declarations in include/porient/one_image.h, section "Uncertainty".
 */
#include <math.h>
#include <string.h>

#include "conditioning.h"
#include "covariance_internal.h"
#include "internal.h"
#include "porient/camera.h"
#include "porient/one_image.h"

/* |cos φ| below: gimbal lock, ω and κ not separately determined (cos φ of a rotation
 * rounds at ~1e-16; the Jacobian of ω, φ, κ grows as 1 / cos φ) */
#define GIMBAL_TOL 1e-12

/* P̃ = T P S⁻¹ (the inverse of poi_uncondition_P): T = [s I, −s c; 0ᵀ, 1] of the image,
 * S⁻¹ = [I/s, c; 0ᵀ, 1] of object space, so that P̃ X̃ = T P X */
static void condition_P(const poi_cond2 *t, const poi_cond3 *S, const double P[12],
                        double Pc[12])
{
    double Q[12];
    int i, k;
    for (k = 0; k < 4; k++) {
        Q[k] = t->s * (P[k] - t->c[0] * P[8 + k]);
        Q[4 + k] = t->s * (P[4 + k] - t->c[1] * P[8 + k]);
        Q[8 + k] = P[8 + k];
    }
    for (i = 0; i < 3; i++) {
        const double *q = Q + 4 * i;
        Pc[4 * i + 3] = q[0] * S->c[0] + q[1] * S->c[1] + q[2] * S->c[2] + q[3];
        for (k = 0; k < 3; k++)
            Pc[4 * i + k] = q[k] / S->s;
    }
}

/* the conditioned object point: Euclidean (w̃ = 1) for a finite X as the DLT's rows take
 * it, the direction s X_{1..3} (unit) for a point at infinity */
static void condition_X(const poi_cond3 *S, const double X[4], double Y[4])
{
    if (poi_cond_at_infinity(X, 4)) {
        int k;
        for (k = 0; k < 3; k++)
            Y[k] = X[k];
        Y[3] = 0.0;
        poi_scale_unit(Y, 4);
    } else {
        poi_cond3_apply(S, X, Y);
    }
}

/*
 * The covariance of the unit P from the conditioned normal equations.
 *
 * Direct (ml = 0): the DLT's p̃ minimises ‖Ã p‖ with ‖p‖ = 1; to first order its error is
 * δp̃ = −N⁺ Ãᵀ δe with N = ÃᵀÃ and δe = (p̃3·X̃) δx̃ the error of the constraints
 * x̃'(3·X̃) − (1·X̃), ỹ'(3·X̃) − (2·X̃) (EN §4.2) caused by the image noise, so
 * Σp̃p̃ = N⁺ (Σ Ãᵢᵀ Σeᵢ Ãᵢ) N⁺ with Σeᵢ = (p̃3·X̃ᵢ)² s² Σxxᵢ (H&Z 5.2; the sandwich, because
 * the DLT's rows are not weighted). At exact data Ã p̃ = 0 and this is the same for any
 * conditioning: only the normalisation differs, and it is projected out below.
 * Maximum likelihood (ml = 1): the inverse of the Gauss–Newton normal matrix
 * Σ Jᵢᵀ (s² Σxxᵢ)⁻¹ Jᵢ of the reprojection π(P X) at P (the minimum of po_refine_projection).
 * Both pseudo-inverses in the tangent space ‖p̃‖ = 1; then p = vec(T⁻¹ P̃ S)/‖·‖ by the Jacobian
 * of the unconditioning and the normalisation.
 * Three 12×12 buffers hold the six matrices, each reused once its content is dead (the
 * stack limit, issue 8): N, then Ni S (non-ml), then L, then the result; S, then Sp
 * (non-ml) or J (ml); Ni, then Sp (ml) or J (non-ml). cov_P is written only on success.
 */
static po_status projection_covariance(size_t n, const double *x, const double *X,
                                       const double *w, const double *cov_x, double sigma,
                                       const double P[12], int ml, double cov_P[144],
                                       double *omega)
{
    poi_cond2 ct;
    poi_cond3 cX;
    double pc[12], N[144], S[144], Ni[144], q[12], eta, om = 0.0;
    double *Sp, *L, *J;
    size_t i;
    int a, b;
    po_status st;
    if ((st = poi_cond2_points(n, x, 0, &ct)) != PO_OK ||
        (st = poi_cond3_points(n, X, NULL, POI_COND_SKIP_INF, &cX)) != PO_OK)
        return st == PO_ETOOFEW ? PO_EDEGENERATE : st;
    condition_P(&ct, &cX, P, pc);
    if (!(poi_scale_unit(pc, 12) > 0.0))
        return PO_EDEGENERATE;
    memset(N, 0, sizeof N);
    memset(S, 0, sizeof S);
    for (i = 0; i < n; i++) {
        double u[3], Y[4], C[4], W[4], r[2][12], d, nu, nv, res[2], wc[4];
        double wi = w ? w[i] : 1.0; /* the weighted DLT of the robust refit: rows √wᵢ */
        int j, k;
        poi_cond2_apply(&ct, x + 3 * i, u);
        condition_X(&cX, X + 4 * i, Y);
        d = poi_dot4(pc + 8, Y);
        if (!(fabs(d) > POI_TOL_INFINITY * poi_norm(pc + 8, 4) * poi_norm(Y, 4)))
            return PO_EDEGENERATE; /* X on the principal plane: no image point */
        nu = poi_dot4(pc, Y) / d;
        nv = poi_dot4(pc + 4, Y) / d;
        poi_cov2_get(cov_x, sigma, i, C);
        poi_cov2_inverse(C, W);
        res[0] = (u[0] - nu) / ct.s; /* pixels */
        res[1] = (u[1] - nv) / ct.s;
        om += wi * (res[0] * (W[0] * res[0] + W[1] * res[1]) +
                    res[1] * (W[2] * res[0] + W[3] * res[1]));
        memset(r, 0, sizeof r);
        for (k = 0; k < 4; k++) {
            r[0][k] = -Y[k];
            r[1][4 + k] = -Y[k];
            r[0][8 + k] = (ml ? nu : u[0]) * Y[k];
            r[1][8 + k] = (ml ? nv : u[1]) * Y[k];
        }
        if (ml) { /* J = −r/d: weights (s² Σxx)⁻¹ / d² */
            for (k = 0; k < 4; k++)
                wc[k] = W[k] / (ct.s * ct.s * d * d);
            for (j = 0; j < 2; j++)
                for (k = 0; k < 2; k++)
                    for (a = 0; a < 12; a++)
                        for (b = 0; b < 12; b++)
                            N[12 * a + b] += wc[2 * j + k] * r[j][a] * r[k][b];
        } else {
            for (k = 0; k < 4; k++)
                wc[k] = C[k] * ct.s * ct.s * d * d; /* Σe */
            for (j = 0; j < 2; j++)
                for (a = 0; a < 12; a++)
                    for (b = 0; b < 12; b++) {
                        N[12 * a + b] += wi * r[j][a] * r[j][b];
                        for (k = 0; k < 2; k++)
                            S[12 * a + b] += wi * wi * wc[2 * j + k] * r[j][a] * r[k][b];
                    }
        }
    }
    if ((st = poi_tangent_pinv(12, N, 1, pc, Ni)) != PO_OK)
        return st;
    if (ml) {
        Sp = Ni;
        J = S;
    } else {
        poi_matmul(12, 12, 12, Ni, S, N);
        poi_matmul(12, 12, 12, N, Ni, S);
        Sp = S;
        J = Ni;
    }
    L = N;
    /* L: vec P̃ ↦ vec(T⁻¹ P̃ S), column by column; J = (I − p pᵀ) L / ‖L p̃‖ */
    for (b = 0; b < 12; b++) {
        double e[12] = {0}, c[12];
        e[b] = 1.0;
        poi_uncondition_P(&ct, &cX, e, c);
        for (a = 0; a < 12; a++)
            L[12 * a + b] = c[a];
    }
    poi_matmul(12, 12, 1, L, pc, q);
    eta = poi_scale_unit(q, 12);
    if (!(eta > 0.0))
        return PO_EDEGENERATE;
    for (a = 0; a < 12; a++)
        for (b = 0; b < 12; b++) {
            double s = 0.0;
            int k;
            for (k = 0; k < 12; k++)
                s += ((a == k ? 1.0 : 0.0) - q[a] * q[k]) * L[12 * k + b];
            J[12 * a + b] = s / eta;
        }
    poi_propagate(12, 12, J, Sp, N);
    if (!poi_finite(N, 144))
        return PO_ENONFINITE;
    memcpy(cov_P, N, sizeof N);
    *omega = om;
    return PO_OK;
}

/* the argument checks of both P covariances; PO_OK when they may proceed */
static po_status check_projection_args(size_t n, const double *x, const double *X,
                                       const double *cov_x, double sigma, const double P[12],
                                       const double *cov_P)
{
    size_t i;
    if (!x || !X || !P || !cov_P || !poi_count_ok(n))
        return PO_EINVAL;
    if (n < 6)
        return PO_ETOOFEW;
    if (!poi_finite(x, 3 * n) || !poi_finite(X, 4 * n) || !poi_finite(P, 12))
        return PO_ENONFINITE;
    for (i = 0; i < n; i++)
        if (poi_cond_at_infinity(x + 3 * i, 3))
            return PO_EDEGENERATE;
    return poi_cov2_check(n, cov_x, sigma);
}

static po_status projection_entry(size_t n, const double *x, const double *X,
                                  const double *cov_x, double sigma, const double P[12],
                                  int ml, double cov_P[144], double *sigma0)
{
    double om;
    po_status st = check_projection_args(n, x, X, cov_x, sigma, P, cov_P);
    if (st != PO_OK)
        return st;
    if ((st = projection_covariance(n, x, X, NULL, cov_x, sigma, P, ml, cov_P, &om)) != PO_OK)
        return st;
    if (sigma0)
        *sigma0 = sqrt(om / (double)(2 * n - 11)); /* redundancy 2n − 11 */
    return PO_OK;
}

po_status po_dlt_covariance(size_t n, const double *x, const double *X, const double *cov_x,
                            double sigma, const double P[12], double cov_P[144],
                            double *sigma0)
{
    return projection_entry(n, x, X, cov_x, sigma, P, 0, cov_P, sigma0);
}

po_status po_refine_projection_covariance(size_t n, const double *x, const double *X,
                                          const double *cov_x, double sigma,
                                          const double P[12], double cov_P[144],
                                          double *sigma0)
{
    return projection_entry(n, x, X, cov_x, sigma, P, 1, cov_P, sigma0);
}

po_status po_dlt_covariance_weighted(size_t n, const double *x, const double *X,
                                     const double *w, const double *cov_x, double sigma,
                                     const double P[12], double cov_P[144], double *sigma0)
{
    double om, sw = 0.0;
    size_t k = 0;
    po_status st = check_projection_args(n, x, X, cov_x, sigma, P, cov_P);
    if (st == PO_OK && !w)
        st = PO_EINVAL;
    if (st != PO_OK)
        return st;
    if ((st = poi_weights_check(n, w, &sw, &k)) != PO_OK)
        return st;
    if (k < 6 || !(2.0 * sw > 11.0))
        return PO_ETOOFEW;
    if ((st = projection_covariance(n, x, X, w, cov_x, sigma, P, 0, cov_P, &om)) != PO_OK)
        return st;
    if (sigma0)
        *sigma0 = sqrt(om / (2.0 * sw - 11.0)); /* redundancy 2 Σ wᵢ − 11 */
    return PO_OK;
}

/* ---- the parameters of the decomposition ----------------------------------------- */

/*
 * The differential of the 11 parameters for a change dP of P = λ K R [I | −X0] (DE (13)),
 * with M = λ K R and p4 = −M X0:
 *   G = K⁻¹ dM Rᵀ / λ = (dλ/λ) I + K⁻¹ dK + dR Rᵀ, where K⁻¹ dK is upper triangular with
 *   (K⁻¹ dK)33 = 0 (K33 = 1) and Ω = dR Rᵀ is skew: Ω's lower triangle is G's, dλ/λ = G33,
 *   dK = K (G − Ω − G33 I), dR = Ω R;  dX0 = −M⁻¹ (dp4 + dM X0);
 * the interior parameters c = K11, s = K12/K11, m = K22/K11 − 1, xH = K13, yH = K23
 * (po_calibration_to_params) and the angles of R = (R_x(ω) R_y(φ) R_z(κ))ᵀ
 * (po_rotation_to_opk): the angular velocity of Rᵀ, −Rᵀ w with Ω = S(w), equals
 * dω e1 + dφ R_x e2 + dκ R_x R_y e3.
 */
static void krx_differential(const double K[9], const double R[9], const double X0[3],
                             const double Minv[9], const double A_inv[9], double lambda,
                             const double dP[12], double d[11])
{
    double dM[9], Ki[9], G[9], T[9], Rt[9], Om[9], U[9], dK[9], w[3], v[3], t[3];
    int i, j;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            dM[3 * i + j] = dP[4 * i + j];
    poi_inv3(K, Ki, 0.0);
    poi_transpose3(R, Rt);
    poi_matmul(3, 3, 3, Ki, dM, T);
    poi_matmul(3, 3, 3, T, Rt, G);
    for (i = 0; i < 9; i++)
        G[i] /= lambda;
    memset(Om, 0, sizeof Om);
    Om[3] = G[3];
    Om[6] = G[6];
    Om[7] = G[7];
    Om[1] = -G[3];
    Om[2] = -G[6];
    Om[5] = -G[7];
    for (i = 0; i < 9; i++)
        U[i] = G[i] - Om[i] - (i % 4 == 0 ? G[8] : 0.0);
    poi_matmul(3, 3, 3, K, U, dK);
    d[0] = dK[0];
    d[1] = dK[1] / K[0] - K[1] * dK[0] / (K[0] * K[0]);
    d[2] = dK[4] / K[0] - K[4] * dK[0] / (K[0] * K[0]);
    d[3] = dK[2];
    d[4] = dK[5];
    /* angles: A (dω, dφ, dκ) = −Rᵀ w */
    w[0] = Om[7];
    w[1] = Om[2];
    w[2] = Om[3];
    poi_matTvec3(R, w, v);
    for (i = 0; i < 3; i++)
        v[i] = -v[i];
    poi_matvec3(A_inv, v, d + 5);
    /* dX0 = −M⁻¹ (dp4 + dM X0) */
    poi_matvec3(dM, X0, t);
    for (i = 0; i < 3; i++)
        t[i] += dP[4 * i + 3];
    poi_matvec3(Minv, t, v);
    for (i = 0; i < 3; i++)
        d[8 + i] = -v[i];
}

po_status po_decompose_krx_covariance(const double P[12], const double cov_P[144],
                                      double cov[121])
{
    double K[9], R[9], X0[3], lambda, M[9], Minv[9], opk[3], A[9], Ai[9], Jt[12 * 11],
        J[11 * 12], C[121];
    int i, j;
    po_status st;
    if (!P || !cov_P || !cov)
        return PO_EINVAL;
    if (!poi_finite(P, 12))
        return PO_ENONFINITE;
    if ((st = poi_cov_check_psd(12, cov_P)) != PO_OK)
        return st;
    if ((st = po_decompose_krx_ex(P, 0, K, R, X0, &lambda)) != PO_OK)
        return st;
    if ((st = po_rotation_to_opk(R, opk)) != PO_OK)
        return st;
    if (fabs(cos(opk[1])) < GIMBAL_TOL)
        return PO_EDEGENERATE; /* gimbal lock: ω and κ not separately determined */
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            M[3 * i + j] = P[4 * i + j];
    if (!poi_inv3(M, Minv, 1e-14))
        return PO_EDEGENERATE;
    {
        /* the columns e1, R_x(ω) e2, R_x(ω) R_y(φ) e3 */
        double co = cos(opk[0]), so = sin(opk[0]), cp = cos(opk[1]), sp = sin(opk[1]);
        double Am[9] = {1.0, 0.0, sp, 0.0, co, -so * cp, 0.0, so, co * cp};
        memcpy(A, Am, sizeof A);
        if (!poi_inv3(A, Ai, POI_TOL_SINGULAR))
            return PO_EDEGENERATE;
    }
    for (j = 0; j < 12; j++) {
        double e[12] = {0};
        e[j] = 1.0;
        krx_differential(K, R, X0, Minv, Ai, lambda, e, Jt + 11 * j);
    }
    for (i = 0; i < 11; i++)
        for (j = 0; j < 12; j++)
            J[12 * i + j] = Jt[11 * j + i];
    poi_propagate(11, 12, J, cov_P, C);
    if (!poi_finite(C, 121))
        return PO_ENONFINITE;
    memcpy(cov, C, sizeof C);
    return PO_OK;
}
