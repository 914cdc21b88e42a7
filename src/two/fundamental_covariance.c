/*
 * Uncertainty of the epipolar geometry (docs/uncertainty.md; Zhang 1998,
 * Csurka et al. 1997): the first-order covariance of the 8-point F and of the linear E, the
 * covariance of an epipolar line, and the test of a correspondence against an uncertain F.
 * Declarations in include/porient/two_images.h and relative.h, sections "Uncertainty".
 */
#include <math.h>
#include <string.h>

#include "conditioning.h"
#include "covariance_internal.h"
#include "fundamental_covariance.h"
#include "internal.h"
#include "linalg.h"
#include "porient/relative.h"
#include "porient/two_images.h"

/*
 * The covariance of the linear estimate f (EN §5.2) at the unit f̃ (conditioned points, 9):
 * f minimises ‖A f‖ with the rows aᵢ = x̃1ᵢ ⊗ x̃2ᵢ; to first order δf = −N⁺ Aᵀ δg with
 * N = AᵀA and δgᵢ = (F̃ x̃2)ᵀ δx̃1 + (F̃ᵀ x̃1)ᵀ δx̃2 the error of the constraint x̃1ᵀ F̃ x̃2,
 * of variance σgᵢ² = l̃1ᵀ Σ̃1 l̃1 + l̃2ᵀ Σ̃2 l̃2 (Σ̃ = s² Σ): Σff = N⁺ (Σ σgᵢ² aᵢ aᵢᵀ) N⁺ in the
 * tangent of ‖f‖ = 1 (the sandwich: the rows are not weighted). Ω = Σ gᵢ² / σgᵢ², the sum of
 * the squared Sampson distances in units of their σ (invariant to the conditioning).
 */
static po_status linear_covariance(size_t n, const double *x1, const double *x2,
                                   const double *w, const double *cov1, const double *cov2,
                                   double sigma, const poi_cond2 *c1, const poi_cond2 *c2,
                                   const double f[9], double Sff[81], double *omega)
{
    double N[81], S[81], Ni[81], om = 0.0; /* N holds Ni S once N⁺ is taken (stack, issue 8) */
    size_t i;
    int a, b;
    po_status st;
    memset(N, 0, sizeof N);
    memset(S, 0, sizeof S);
    for (i = 0; i < n; i++) {
        double p[3], q[3], l1[3], l2[3], r[9], C1[4], C2[4], g, vg, wi = w ? w[i] : 1.0;
        if (!(wi > 0.0))
            continue; /* a row of weight 0 (a robust refit's outlier) */
        poi_cond2_apply(c1, x1 + 3 * i, p);
        poi_cond2_apply(c2, x2 + 3 * i, q);
        poi_matvec3(f, q, l1);
        poi_matTvec3(f, p, l2);
        g = poi_dot3(p, l1);
        poi_cov2_get(cov1, sigma, i, C1);
        poi_cov2_get(cov2, sigma, i, C2);
        vg = c1->s * c1->s *
                 (l1[0] * (C1[0] * l1[0] + C1[1] * l1[1]) +
                  l1[1] * (C1[2] * l1[0] + C1[3] * l1[1])) +
             c2->s * c2->s *
                 (l2[0] * (C2[0] * l2[0] + C2[1] * l2[1]) +
                  l2[1] * (C2[2] * l2[0] + C2[3] * l2[1]));
        if (!(vg > 0.0))
            return PO_EDEGENERATE; /* both points on their epipoles */
        om += wi * g * g / vg;
        for (a = 0; a < 3; a++)
            for (b = 0; b < 3; b++)
                r[3 * a + b] = p[a] * q[b];
        /* weighted rows √wᵢ aᵢ (the robust refit's): N = Σ wᵢ aᵢaᵢᵀ, S = Σ wᵢ² σgᵢ² aᵢaᵢᵀ */
        for (a = 0; a < 9; a++)
            for (b = 0; b < 9; b++) {
                N[9 * a + b] += wi * r[a] * r[b];
                S[9 * a + b] += wi * wi * vg * r[a] * r[b];
            }
    }
    if ((st = poi_tangent_pinv(9, N, 1, f, Ni)) != PO_OK)
        return st;
    poi_matmul(9, 9, 9, Ni, S, N);
    poi_matmul(9, 9, 9, N, Ni, Sff);
    *omega = om;
    return PO_OK;
}

/* J = (I − f fᵀ) L / ‖L f̃‖ with L: vec F̃ ↦ vec(T1ᵀ F̃ T2), f = L f̃ / ‖L f̃‖ */
static po_status uncondition_jacobian(const poi_cond2 *c1, const poi_cond2 *c2,
                                      const double fc[9], double J[81])
{
    double L[81], f[9], eta;
    int a, b, k;
    for (b = 0; b < 9; b++) {
        double e[9] = {0}, c[9];
        e[b] = 1.0;
        poi_uncondition_F(c1, c2, e, c);
        for (a = 0; a < 9; a++)
            L[9 * a + b] = c[a];
    }
    poi_matmul(9, 9, 1, L, fc, f);
    eta = poi_scale_unit(f, 9);
    if (!(eta > 0.0) || !isfinite(eta))
        return PO_EDEGENERATE;
    for (a = 0; a < 9; a++)
        for (b = 0; b < 9; b++) {
            double s = 0.0;
            for (k = 0; k < 9; k++)
                s += ((a == k ? 1.0 : 0.0) - f[a] * f[k]) * L[9 * k + b];
            J[9 * a + b] = s / eta;
        }
    return PO_OK;
}

po_status poi_epipolar_args(size_t n, size_t nmin, const double *x1, const double *x2,
                            const double *cov1, const double *cov2, double sigma,
                            const double M[9])
{
    size_t i;
    po_status st;
    if (!x1 || !x2 || !M || !poi_count_ok(n))
        return PO_EINVAL;
    if (n < nmin)
        return PO_ETOOFEW;
    if (!poi_finite(x1, 3 * n) || !poi_finite(x2, 3 * n) || !poi_finite(M, 9))
        return PO_ENONFINITE;
    for (i = 0; i < n; i++)
        if (poi_cond_at_infinity(x1 + 3 * i, 3) || poi_cond_at_infinity(x2 + 3 * i, 3))
            return PO_EDEGENERATE;
    if ((st = poi_cov2_check(n, cov1, sigma)) != PO_OK)
        return st;
    return poi_cov2_check(n, cov2, sigma);
}

po_status poi_linear_epipolar_covariance(size_t n, const double *x1, const double *x2,
                                         const double *cov1, const double *cov2, double sigma,
                                         const double M[9], int rank2, double cov[81],
                                         double *omega)
{
    /* the 8-point F's conditioning (centroid, mean distance √2): its rank-2 step is taken
     * there, and the derivative of that step depends on the metric it is taken in */
    return poi_linear_epipolar_covariance_w(n, x1, x2, NULL, POI_COND_MEAN, cov1, cov2, sigma,
                                            M, rank2, cov, omega);
}

po_status poi_linear_epipolar_covariance_w(size_t n, const double *x1, const double *x2,
                                           const double *w, int cond_flags,
                                           const double *cov1, const double *cov2,
                                           double sigma, const double M[9], int rank2,
                                           double cov[81], double *omega)
{
    poi_cond2 c1, c2;
    double fc[9];
    po_status st;
    if ((st = poi_cond2_points(n, x1, cond_flags, &c1)) != PO_OK ||
        (st = poi_cond2_points(n, x2, cond_flags, &c2)) != PO_OK)
        return st == PO_ETOOFEW ? PO_EDEGENERATE : st;
    poi_condition_F(&c1, &c2, M, fc);
    if (!(poi_scale_unit(fc, 9) > 0.0))
        return PO_EDEGENERATE;
    if ((st = linear_covariance(n, x1, x2, w, cov1, cov2, sigma, &c1, &c2, fc, cov,
                                omega)) != PO_OK)
        return st;
    if (rank2) {
        /* F = U diag(σ1, σ2, 0) Vᵀ of the linear estimate (EN §5.2): to first order the
         * orthogonal projection onto the tangent of det F = 0, δf ↦ (I − g gᵀ) δf with
         * g = vec(u3 v3ᵀ) (the normal of that manifold at F̃) */
        double s[3], U[9], Vt[9], g[9], Pg[81], T[81];
        int a, b;
        if ((st = poi_svd(3, 3, fc, s, U, Vt)) != PO_OK)
            return st == PO_ENONFINITE ? st : PO_ELAPACK;
        if (!(s[1] > POI_TOL_RANK * s[0]))
            return PO_EDEGENERATE;
        for (a = 0; a < 3; a++)
            for (b = 0; b < 3; b++)
                g[3 * a + b] = U[3 * a + 2] * Vt[6 + b];
        for (a = 0; a < 9; a++)
            for (b = 0; b < 9; b++)
                Pg[9 * a + b] = (a == b ? 1.0 : 0.0) - g[a] * g[b];
        poi_propagate(9, 9, Pg, cov, T);
        memcpy(cov, T, sizeof T);
    }
    {
        /* J and the result in their own block, cov the Σ of f̃ until here: the stack slots
         * of the blocks above are reused (the stack limit, issue 8) */
        double J[81], C[81];
        if ((st = uncondition_jacobian(&c1, &c2, fc, J)) != PO_OK)
            return st;
        poi_propagate(9, 9, J, cov, C);
        memcpy(cov, C, sizeof C);
    }
    if (!poi_finite(cov, 81))
        return PO_ENONFINITE;
    return PO_OK;
}

po_status po_fundamental_covariance(size_t n, const double *x1, const double *x2,
                                    const double *cov1, const double *cov2, double sigma,
                                    const double F[9], double cov_F[81], double *sigma0)
{
    double C[81], om;
    po_status st = poi_epipolar_args(n, 8, x1, x2, cov1, cov2, sigma, F);
    if (st == PO_OK && !cov_F)
        st = PO_EINVAL;
    if (st != PO_OK)
        return st;
    if ((st = poi_linear_epipolar_covariance(n, x1, x2, cov1, cov2, sigma, F, 1, C, &om)) !=
        PO_OK)
        return st;
    memcpy(cov_F, C, sizeof C);
    if (sigma0)
        *sigma0 = sqrt(om / (double)(n - 7)); /* redundancy n − 7 */
    return PO_OK;
}

po_status po_fundamental_covariance_weighted(size_t n, const double *x1, const double *x2,
                                             const double *w, const double *cov1,
                                             const double *cov2, double sigma,
                                             const double F[9], double cov_F[81],
                                             double *sigma0)
{
    double C[81], om, sw = 0.0;
    size_t k = 0;
    po_status st = poi_epipolar_args(n, 8, x1, x2, cov1, cov2, sigma, F);
    if (st == PO_OK && (!cov_F || !w))
        st = PO_EINVAL;
    if (st != PO_OK)
        return st;
    if ((st = poi_weights_check(n, w, &sw, &k)) != PO_OK)
        return st;
    if (k < 8 || !(sw > 7.0))
        return PO_ETOOFEW;
    /* the robust refit's conditioning: RMS over all the observations (model_f's f_setup) */
    if ((st = poi_linear_epipolar_covariance_w(n, x1, x2, w, 0, cov1, cov2, sigma, F, 1, C,
                                               &om)) != PO_OK)
        return st;
    memcpy(cov_F, C, sizeof C);
    if (sigma0)
        *sigma0 = sqrt(om / (sw - 7.0)); /* redundancy Σ wᵢ − 7 */
    return PO_OK;
}

/* ---- epipolar lines and the test of a correspondence -------------------------------- */

po_status po_epipolar_line_covariance(const double F[9], const double cov_F[81],
                                      const double x1[3], const double cov_x1[9], double l2[3],
                                      double cov_l2[9])
{
    double l[3], C[9] = {0}, J[27];
    int i, j, k;
    po_status st;
    if (!F || !x1 || !l2 || !cov_l2)
        return PO_EINVAL;
    if (!poi_finite(F, 9) || !poi_finite(x1, 3))
        return PO_ENONFINITE;
    if (cov_F && (st = poi_cov_check_psd(9, cov_F)) != PO_OK)
        return st;
    if (cov_x1 && (st = poi_cov_check_psd(3, cov_x1)) != PO_OK)
        return st;
    poi_matTvec3(F, x1, l); /* l2 = Fᵀ x1 (DE (18)) */
    if (!poi_finite(l, 3))
        return PO_ENONFINITE;
    if (cov_F) { /* ∂l2_j / ∂F_ij = x1_i */
        memset(J, 0, sizeof J);
        for (j = 0; j < 3; j++)
            for (i = 0; i < 3; i++)
                J[9 * j + 3 * i + j] = x1[i];
        poi_propagate(3, 9, J, cov_F, C);
    }
    if (cov_x1) { /* + Fᵀ Σx1 F */
        double T[9], Ft[9], D[9];
        poi_transpose3(F, Ft);
        poi_matmul(3, 3, 3, Ft, cov_x1, T);
        poi_matmul(3, 3, 3, T, F, D);
        for (k = 0; k < 9; k++)
            C[k] += D[k];
        for (i = 0; i < 3; i++) /* symmetric to rounding */
            for (j = 0; j < i; j++)
                C[3 * i + j] = C[3 * j + i] = 0.5 * (C[3 * i + j] + C[3 * j + i]);
    }
    if (!poi_finite(C, 9))
        return PO_ENONFINITE;
    memcpy(l2, l, sizeof l);
    memcpy(cov_l2, C, sizeof C);
    return PO_OK;
}

po_status po_test_epipolar(const double F[9], const double cov_F[81], const double x1[3],
                           const double x2[3], const double cov_x1[4], const double cov_x2[4],
                           double sigma, double *statistic)
{
    double p[3], q[3], l1[3], l2[3], C1[4], C2[4], a[9], d, vd, vf = 0.0;
    int i, j;
    po_status st;
    if (!F || !x1 || !x2 || !statistic)
        return PO_EINVAL;
    if (!poi_finite(F, 9) || !poi_finite(x1, 3) || !poi_finite(x2, 3))
        return PO_ENONFINITE;
    if (cov_F && (st = poi_cov_check_psd(9, cov_F)) != PO_OK)
        return st;
    if ((!cov_x1 || !cov_x2) && (st = poi_cov2_check(1, NULL, sigma)) != PO_OK)
        return st;
    if ((cov_x1 && (st = poi_cov2_check(1, cov_x1, 0.0)) != PO_OK) ||
        (cov_x2 && (st = poi_cov2_check(1, cov_x2, 0.0)) != PO_OK))
        return st;
    if (poi_cond_at_infinity(x1, 3) || poi_cond_at_infinity(x2, 3))
        return PO_EDEGENERATE;
    for (i = 0; i < 3; i++) { /* Euclidean: the covariances are those of (u, v) */
        p[i] = x1[i] / x1[2];
        q[i] = x2[i] / x2[2];
    }
    poi_matvec3(F, q, l1);
    poi_matTvec3(F, p, l2);
    d = poi_dot3(p, l1); /* the residual x1ᵀ F x2 (DE (17)) */
    poi_cov2_get(cov_x1, sigma, 0, C1);
    poi_cov2_get(cov_x2, sigma, 0, C2);
    vd = l1[0] * (C1[0] * l1[0] + C1[1] * l1[1]) + l1[1] * (C1[2] * l1[0] + C1[3] * l1[1]) +
         l2[0] * (C2[0] * l2[0] + C2[1] * l2[1]) + l2[1] * (C2[2] * l2[0] + C2[3] * l2[1]);
    if (cov_F) { /* + (x1 ⊗ x2)ᵀ Σff (x1 ⊗ x2) */
        for (i = 0; i < 3; i++)
            for (j = 0; j < 3; j++)
                a[3 * i + j] = p[i] * q[j];
        for (i = 0; i < 9; i++)
            for (j = 0; j < 9; j++)
                vf += a[i] * cov_F[9 * i + j] * a[j];
        vd += vf;
    }
    if (!(vd > 0.0) || !isfinite(vd) || !isfinite(d))
        return isfinite(vd) && isfinite(d) ? PO_EDEGENERATE : PO_ENONFINITE;
    *statistic = d * d / vd;
    return PO_OK;
}
