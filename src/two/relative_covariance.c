/*
 * Uncertainty of the calibrated pair (docs/uncertainty.md): the covariance
 * of the linear essential matrix (po_essential_8pt), of the relative orientation R, T taken
 * from it, and of a point triangulated by po_triangulate_optimal. Declarations in
 * include/porient/relative.h, section "Uncertainty".
 */
#include <math.h>
#include <string.h>

#include "covariance_internal.h"
#include "fundamental_covariance.h"
#include "internal.h"
#include "linalg.h"
#include "porient/relative.h"

/*
 * Σ of the essential estimate from Σ of the unit linear estimate f (≈ ±E/√2, rank 8):
 * E = U diag(1, 1, 0) Vᵀ of f is, to first order, √2 times the orthogonal projection of δf
 * onto the 5-dimensional tangent of the essential manifold at E, whose normal space is
 * spanned by U Nₖ Vᵀ, Nₖ ∈ {e1e1ᵀ, e2e2ᵀ, e3e3ᵀ, (e1e2ᵀ + e2e1ᵀ)/√2}: the changes of the
 * singular values and the rotation of the two equal ones (tr(D(AD − DB)) = 0 for skew A, B).
 */
static po_status essential_projector(const double E[9], double Pt[81])
{
    double s[3], U[9], Vt[9], nv[4][9];
    int a, b, k;
    po_status st;
    if ((st = poi_svd(3, 3, E, s, U, Vt)) != PO_OK)
        return st == PO_ENONFINITE ? st : PO_ELAPACK;
    if (!(s[1] > POI_TOL_RANK * s[0]))
        return PO_EDEGENERATE;
    for (a = 0; a < 3; a++)
        for (b = 0; b < 3; b++) {
            for (k = 0; k < 3; k++)
                nv[k][3 * a + b] = U[3 * a + k] * Vt[3 * k + b];
            nv[3][3 * a + b] = (U[3 * a] * Vt[3 + b] + U[3 * a + 1] * Vt[b]) / sqrt(2.0);
        }
    for (a = 0; a < 9; a++)
        for (b = 0; b < 9; b++) {
            double t = a == b ? 1.0 : 0.0;
            for (k = 0; k < 4; k++)
                t -= nv[k][a] * nv[k][b];
            Pt[9 * a + b] = t;
        }
    return PO_OK;
}

po_status po_essential_covariance(size_t n, const double *x1, const double *x2,
                                  const double *cov1, const double *cov2, double sigma,
                                  const double E[9], double cov_E[81], double *sigma0)
{
    double Sf[81], Pt[81], C[81], om, e2;
    int k;
    po_status st = poi_epipolar_args(n, 8, x1, x2, cov1, cov2, sigma, E);
    if (st == PO_OK && !cov_E)
        st = PO_EINVAL;
    if (st != PO_OK)
        return st;
    if ((st = essential_projector(E, Pt)) != PO_OK)
        return st;
    if ((st = poi_linear_epipolar_covariance(n, x1, x2, cov1, cov2, sigma, E, 1, Sf, &om)) !=
        PO_OK)
        return st;
    poi_propagate(9, 9, Pt, Sf, C);
    e2 = poi_sq(poi_norm(E, 9)); /* δE = ‖E‖ Pt δf: E = ‖E‖ U diag(1,1,0) Vᵀ / √2 … */
    for (k = 0; k < 81; k++)
        C[k] *= e2;
    memcpy(cov_E, C, sizeof C);
    if (sigma0)
        *sigma0 = sqrt(om / (double)(n - 5)); /* redundancy n − 5 */
    return PO_OK;
}

void poi_base_basis(const double T[3], double B[6])
{
    double u0[3], u1[3];
    int i;
    /* e_k × T = −(T × e_k) and T × b1 = −(T × u0): poi_complement3's basis, negated */
    poi_complement3(T, u0, u1);
    for (i = 0; i < 3; i++) {
        B[i] = -u0[i];
        B[3 + i] = -u1[i];
    }
    poi_scale_unit(B + 3, 3);
}

po_status po_relative_orientation_covariance(size_t n, const double *x1, const double *x2,
                                             const double *cov1, const double *cov2,
                                             double sigma, const double R[9],
                                             const double T[3], double cov_RT[25],
                                             double basis_T[6], double *sigma0)
{
    double E[9], Sf[81], St[9], Rt[9], B[6], Jm[45], JtJ[25], Jp[45], C[25], u[3], om;
    int a, b, k;
    po_status st;
    if (!R || !T || !cov_RT)
        return PO_EINVAL;
    if (!poi_finite(R, 9) || !poi_finite(T, 3))
        return PO_ENONFINITE;
    memcpy(u, T, sizeof u);
    if (!(poi_scale_unit(u, 3) > 0.0))
        return PO_EDEGENERATE;
    if ((st = po_essential_from_orientation(R, u, E)) != PO_OK)
        return st;
    if ((st = poi_epipolar_args(n, 8, x1, x2, cov1, cov2, sigma, E)) != PO_OK)
        return st;
    if ((st = poi_linear_epipolar_covariance(n, x1, x2, cov1, cov2, sigma, E, 1, Sf, &om)) !=
        PO_OK)
        return st;
    /* dE for R = R̂ exp(S(θ)) and T = T̂ + b1 τ1 + b2 τ2 (E = S(T) Rᵀ, EN (3)):
     * ∂E/∂θk = −S(T) S(ek) Rᵀ, ∂E/∂τa = S(ba) Rᵀ; columns of the 9×5 Jm */
    poi_skew3(u, St);
    poi_transpose3(R, Rt);
    poi_base_basis(u, B);
    for (k = 0; k < 5; k++) {
        double v[3] = {0, 0, 0}, S[9], A[9], D[9];
        if (k < 3) {
            v[k] = 1.0;
            poi_skew3(v, S);
            poi_matmul(3, 3, 3, St, S, A);
            for (a = 0; a < 9; a++)
                A[a] = -A[a];
        } else {
            poi_skew3(B + 3 * (k - 3), A);
        }
        poi_matmul(3, 3, 3, A, Rt, D);
        for (a = 0; a < 9; a++)
            Jm[5 * a + k] = D[a];
    }
    /* (θ, τ) = J⁺ δE with J⁺ = (JᵀJ)⁻¹ Jᵀ; δE = √2 Pt δf and J⁺ Pt = J⁺ (range J = the
     * tangent): Σ = 2 J⁺ Σff J⁺ᵀ */
    for (a = 0; a < 5; a++)
        for (b = 0; b < 5; b++) {
            double t = 0.0;
            for (k = 0; k < 9; k++)
                t += Jm[5 * k + a] * Jm[5 * k + b];
            JtJ[5 * a + b] = t;
        }
    for (k = 0; k < 9; k++) {
        double y[5];
        double A[25];
        for (a = 0; a < 5; a++)
            y[a] = Jm[5 * k + a];
        memcpy(A, JtJ, sizeof A);
        if ((st = poi_solve(5, A, y)) != PO_OK)
            return PO_EDEGENERATE;
        for (a = 0; a < 5; a++)
            Jp[9 * a + k] = y[a];
    }
    poi_propagate(5, 9, Jp, Sf, C);
    for (k = 0; k < 25; k++)
        C[k] *= 2.0;
    if (!poi_finite(C, 25))
        return PO_ENONFINITE;
    memcpy(cov_RT, C, sizeof C);
    if (basis_T)
        memcpy(basis_T, B, sizeof B);
    if (sigma0)
        *sigma0 = sqrt(om / (double)(n - 5));
    return PO_OK;
}

/* ---- triangulation ------------------------------------------------------------------ */

/* ∂π(P X)/∂X (2×3) of the Euclidean X; 0 when X is on the principal plane of P */
static int projection_jacobian(const double P[12], const double X[3], double J[6])
{
    double y[3];
    int i, k;
    for (i = 0; i < 3; i++)
        y[i] = P[4 * i] * X[0] + P[4 * i + 1] * X[1] + P[4 * i + 2] * X[2] + P[4 * i + 3];
    if (!(fabs(y[2]) > POI_TOL_INFINITY * (fabs(y[0]) + fabs(y[1]) + fabs(y[2]))))
        return 0;
    for (i = 0; i < 2; i++)
        for (k = 0; k < 3; k++)
            J[3 * i + k] = (P[4 * i + k] - y[i] / y[2] * P[8 + k]) / y[2];
    return 1;
}

po_status po_triangulate_covariance(const double P1[12], const double P2[12],
                                    const double x1[3], const double x2[3],
                                    const double cov_x1[4], const double cov_x2[4],
                                    double sigma, double X[3], double cov_X[9])
{
    const double *P[2] = {P1, P2}, *cv[2] = {cov_x1, cov_x2};
    double Xh[4], Xe[3], N[9] = {0}, S[9] = {0}, Ni[9], T[9], C[9], w[3];
    int c, i, j, k;
    po_status st;
    if (!P1 || !P2 || !x1 || !x2 || !X || !cov_X)
        return PO_EINVAL;
    if (!poi_finite(P1, 12) || !poi_finite(P2, 12) || !poi_finite(x1, 3) ||
        !poi_finite(x2, 3))
        return PO_ENONFINITE;
    for (c = 0; c < 2; c++)
        if ((st = poi_cov2_check(1, cv[c], sigma)) != PO_OK)
            return st;
    if ((st = po_triangulate_optimal(P1, P2, x1, x2, Xh, NULL, NULL)) != PO_OK)
        return st;
    if (!(fabs(Xh[3]) > POI_TOL_INFINITY)) /* ‖Xh‖ = 1: a point at infinity has no Euclidean form */
        return PO_EDEGENERATE;
    for (k = 0; k < 3; k++)
        Xe[k] = Xh[k] / Xh[3];
    /*
     * The optimal triangulation minimises Σ ‖xc − xc_obs‖² (unweighted), to first order the
     * least squares in X of the two reprojections: δX = N⁻¹ Σ Jcᵀ δxc with N = Σ Jcᵀ Jc, so
     * ΣXX = N⁻¹ (Σ Jcᵀ Σxxc Jc) N⁻¹ — the inverse of the weighted normal matrix when both
     * images have the same σ² I (then the estimate is the maximum-likelihood one).
     */
    for (c = 0; c < 2; c++) {
        double J[6], Cx[4];
        if (!projection_jacobian(P[c], Xe, J))
            return PO_EDEGENERATE;
        poi_cov2_get(cv[c], sigma, 0, Cx);
        for (i = 0; i < 3; i++)
            for (j = 0; j < 3; j++) {
                N[3 * i + j] += J[i] * J[j] + J[3 + i] * J[3 + j];
                S[3 * i + j] += J[i] * (Cx[0] * J[j] + Cx[1] * J[3 + j]) +
                                J[3 + i] * (Cx[2] * J[j] + Cx[3] * J[3 + j]);
            }
    }
    if ((st = poi_eig_sym(3, N, w, NULL)) != PO_OK)
        return st == PO_ENONFINITE ? st : PO_ELAPACK;
    if (!(w[0] > POI_TOL_RANK * w[2]) || !poi_inv3(N, Ni, 0.0))
        return PO_EDEGENERATE; /* the rays do not fix the point in depth (on the base line) */
    poi_matmul(3, 3, 3, Ni, S, T);
    poi_matmul(3, 3, 3, T, Ni, C);
    for (i = 0; i < 3; i++)
        for (j = 0; j < i; j++)
            C[3 * i + j] = C[3 * j + i] = 0.5 * (C[3 * i + j] + C[3 * j + i]);
    if (!poi_finite(C, 9) || !poi_finite(Xe, 3))
        return PO_ENONFINITE;
    memcpy(X, Xe, sizeof Xe);
    memcpy(cov_X, C, sizeof C);
    return PO_OK;
}
