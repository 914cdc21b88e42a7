/*
 * Covariances of three-image results (three/trifocal_covariance.c): the analytic
 * propagation against numerical Jacobians of the public functions themselves (central
 * differences of po_trifocal_transfer; of po_trifocal_optimal over every observation), and
 * Monte Carlo at σ = 0.5 px (../shared/UNCERTAINTY.md): the mean squared Mahalanobis
 * distance of the estimates from the truth over the rank, and the mean σ0².
 */
#include <stdlib.h>
#include <string.h>

#include "porient.h"
#include "testutil.h"
#include "covariance_fixtures.h"

/* ---- transfer ---- */

static void transfer_matches_numerical(void **state)
{
    tu_rng r;
    scene s;
    int trial;
    (void)state;
    tu_seed(&r, 1431);
    for (trial = 0; trial < 10; trial++) {
        double X[4], T[27], x1[3], x2[3], x3[2], CT[729], A[27 * 27], C1[4], C2[4], Cx[4];
        double J[2 * 31], Sall[31 * 31], Cn[4], ref[3];
        int i, j, m;
        make_scene_k(&r, 2.0, 0, &s);
        points(&r, 1, X);
        assert_int_equal(po_trifocal_from_projections(s.P[0], s.P[1], s.P[2], T), PO_OK);
        unit_aligned(T, T);
        tu_project(s.P[0], 1, X, 0.0, &r, x1);
        tu_project(s.P[1], 1, X, 0.0, &r, x2);
        for (i = 0; i < 27 * 27; i++)
            A[i] = 1e-5 * tu_gauss(&r);
        for (i = 0; i < 27; i++)
            for (j = 0; j < 27; j++) {
                int k;
                CT[27 * i + j] = 0.0;
                for (k = 0; k < 27; k++)
                    CT[27 * i + j] += A[27 * i + k] * A[27 * j + k];
            }
        C1[0] = 3e-7; C1[1] = C1[2] = 1e-7; C1[3] = 2e-7; /* (0.5 px)² at c = 1000 */
        C2[0] = 2.5e-7; C2[1] = C2[2] = -0.5e-7; C2[3] = 4e-7;
        assert_int_equal(po_trifocal_transfer_covariance(T, CT, x1, C1, x2, C2, x3, Cx), PO_OK);
        assert_int_equal(po_trifocal_transfer(T, x1, x2, ref), PO_OK);
        assert_near(x3[0], ref[0], 1e-12 * fabs(ref[0]) + 1e-12);
        assert_near(x3[1], ref[1], 1e-12 * fabs(ref[1]) + 1e-12);
        /* central differences of po_trifocal_transfer over T and the pixel coordinates */
        for (m = 0; m < 31; m++) {
            double Tp[27], Tm[27], ap[3], am[3], bp[3], bm[3], yp[3], ym[3], h;
            memcpy(Tp, T, sizeof T); memcpy(Tm, T, sizeof T);
            memcpy(ap, x1, sizeof ap); memcpy(am, x1, sizeof am);
            memcpy(bp, x2, sizeof bp); memcpy(bm, x2, sizeof bm);
            if (m < 27) {
                h = 1e-6;
                Tp[m] += h; Tm[m] -= h;
            } else if (m < 29) {
                h = 1e-6;
                ap[m - 27] += h; am[m - 27] -= h;
            } else {
                h = 1e-6;
                bp[m - 29] += h; bm[m - 29] -= h;
            }
            assert_int_equal(po_trifocal_transfer(Tp, ap, bp, yp), PO_OK);
            assert_int_equal(po_trifocal_transfer(Tm, am, bm, ym), PO_OK);
            J[m] = (yp[0] - ym[0]) / (2 * h);
            J[31 + m] = (yp[1] - ym[1]) / (2 * h);
        }
        memset(Sall, 0, sizeof Sall);
        for (i = 0; i < 27; i++)
            for (j = 0; j < 27; j++)
                Sall[31 * i + j] = CT[27 * i + j];
        for (i = 0; i < 2; i++)
            for (j = 0; j < 2; j++) {
                Sall[31 * (27 + i) + 27 + j] = C1[2 * i + j];
                Sall[31 * (29 + i) + 29 + j] = C2[2 * i + j];
            }
        propagate(2, 31, J, Sall, Cn);
        for (i = 0; i < 4; i++)
            assert_near(Cx[i], Cn[i], 1e-6 * max_abs(Cn, 4));
    }
}

/* ---- the optimal tensor ---- */

typedef struct mc_result {
    double maha_T, maha_x3, sigma0_sq;
    int runs, cov_failed; /* cov_failed: estimates whose covariance was refused */
} mc_result;

/* n points of a scene, σ noise in all images, N trials of po_trifocal_optimal with its
 * covariance; a held-out point transferred with the tensor's and its points' covariances */
static mc_result monte_carlo(unsigned long long seed, double base, size_t n, int N)
{
    tu_rng r;
    scene s;
    double *X = malloc(sizeof(double) * 4 * (n + 1)), *x[3], Ttrue[27], xh[3][3];
    mc_result out = {0.0, 0.0, 0.0, 0, 0};
    int k, t;
    tu_seed(&r, seed);
    make_scene(&r, base, &s);
    points(&r, n + 1, X);
    assert_int_equal(po_trifocal_from_projections(s.P[0], s.P[1], s.P[2], Ttrue), PO_OK);
    unit_aligned(Ttrue, Ttrue);
    for (k = 0; k < 3; k++) {
        x[k] = malloc(sizeof(double) * 3 * n);
        tu_project(s.P[k], 1, X + 4 * n, 0.0, &r, xh[k]);
    }
    for (t = 0; t < N; t++) {
        double T[27], P2[12], P3[12], CT[729], s0, d[27], y1[3], y2[3], x3[2], C3[4], e[2];
        double Cp[4] = {SIG * SIG, 0.0, 0.0, SIG * SIG};
        int i;
        for (k = 0; k < 3; k++)
            tu_project(s.P[k], n, X, SIG, &r, x[k]);
        if (po_trifocal_optimal(n, x[0], x[1], x[2], T, P2, P3, NULL) != PO_OK)
            continue;
        k = po_trifocal_optimal_covariance(n, x[0], x[1], x[2], NULL, NULL, NULL, SIG, P2, P3,
                                           CT, &s0);
        if (k != PO_OK) {
            print_message("trial %d: covariance refused, status %d\n", t, k);
            assert_int_equal(k, PO_EDEGENERATE);
            out.cov_failed++;
            continue;
        }
        unit_aligned(T, Ttrue);
        for (i = 0; i < 27; i++)
            d[i] = T[i] - Ttrue[i];
        {
            double Jc[729], Cc[729], dc[27];
            const double *xc[3];
            int a, b;
            xc[0] = x[0]; xc[1] = x[1]; xc[2] = x[2];
            conditioning_jacobian(n, xc, T, Jc);
            propagate(27, 27, Jc, CT, Cc);
            for (a = 0; a < 27; a++) {
                dc[a] = 0.0;
                for (b = 0; b < 27; b++)
                    dc[a] += Jc[27 * a + b] * d[b];
            }
            out.maha_T += mahalanobis(27, Cc, dc, 18);
        }
        out.sigma0_sq += s0 * s0;
        for (i = 0; i < 2; i++) {
            y1[i] = xh[0][i] + SIG * tu_gauss(&r);
            y2[i] = xh[1][i] + SIG * tu_gauss(&r);
        }
        y1[2] = y2[2] = 1.0;
        /* cov_T is of T as returned (unit, sign of po_trifocal_optimal): unit_aligned only
         * flipped its sign, which leaves cov_T as it is */
        assert_int_equal(po_trifocal_transfer_covariance(T, CT, y1, Cp, y2, Cp, x3, C3), PO_OK);
        e[0] = x3[0] - xh[2][0];
        e[1] = x3[1] - xh[2][1];
        {
            double det = C3[0] * C3[3] - C3[1] * C3[2];
            out.maha_x3 += (C3[3] * e[0] * e[0] - 2 * C3[1] * e[0] * e[1] + C3[0] * e[1] * e[1]) /
                           det;
        }
        out.runs++;
    }
    out.maha_T /= 18.0 * out.runs;
    out.maha_x3 /= 2.0 * out.runs;
    out.sigma0_sq /= out.runs;
    for (k = 0; k < 3; k++)
        free(x[k]);
    free(X);
    return out;
}

/* the long runs of the meson suite mc (-DPO_MC_TRIALS=5000) */
#ifndef PO_MC_TRIALS
#define PO_MC_TRIALS 1000
#endif

static void optimal_monte_carlo(void **state)
{
#ifdef PORIENT_NO_MALLOC
    skip(); /* the functions it calls allocate: PO_EUNSUPPORTED without malloc */
#endif
    mc_result good = monte_carlo(1432, 2.0, 30, PO_MC_TRIALS);
    mc_result weak = monte_carlo(1433, 0.4, 9, PO_MC_TRIALS);
    (void)state;
    print_message("optimal, 30 points, base 2: %d runs, mean d²/18 = %.3f (T), d²/2 = %.3f "
                  "(transfer), mean σ0² = %.4f\n", good.runs, good.maha_T, good.maha_x3,
                  good.sigma0_sq);
    print_message("optimal, 9 points, base 0.4 (weak): %d runs, mean d²/18 = %.3f (T), "
                  "d²/2 = %.3f (transfer), mean σ0² = %.4f\n", weak.runs, weak.maha_T,
                  weak.maha_x3, weak.sigma0_sq);
    print_message("covariance refused: %d (good), %d (weak)\n", good.cov_failed,
                  weak.cov_failed);
    assert_true(good.runs >= PO_MC_TRIALS - PO_MC_TRIALS / 100);
    assert_true(good.cov_failed == 0);
    assert_true(good.maha_T >= 0.9 && good.maha_T <= 1.1);
    assert_true(good.maha_x3 >= 0.9 && good.maha_x3 <= 1.1);
    assert_true(fabs(good.sigma0_sq - 1.0) <= 0.03);
}

/* a tensor estimate from n point triplets (po_trifocal_optimal, po_trifocal_linear) */
typedef po_status (*tensor_estimate)(size_t n, const double *x1, const double *x2,
                                     const double *x3, double T[27]);

static po_status optimal_tensor(size_t n, const double *x1, const double *x2, const double *x3,
                                double T[27])
{
    return po_trifocal_optimal(n, x1, x2, x3, T, NULL, NULL, NULL);
}

static po_status linear_tensor(size_t n, const double *x1, const double *x2, const double *x3,
                               double T[27])
{
    return po_trifocal_linear(n, x1, x2, x3, 0, NULL, NULL, NULL, T);
}

/* Cn = σ² J Jᵀ, J the numerical Jacobian of est over the 6n coordinates of x (central
 * differences, step 1e-4 px; each perturbed tensor unit and aligned with T), the
 * propagation the covariance functions must match; J (27 × 6n) and S (6n × 6n) are the
 * caller's scratch, x is restored */
static void numerical_covariance(tensor_estimate est, int n, double *const x[3],
                                 const double T[27], double *J, double *S, double Cn[729])
{
    int k, i, c, m;
    for (m = 0; m < 6 * n; m++) {
        double Tp[27], Tm[27], h = 1e-4;
        k = m / (2 * n);
        i = (m % (2 * n)) / 2;
        c = m % 2;
        x[k][3 * i + c] += h;
        assert_int_equal(est((size_t)n, x[0], x[1], x[2], Tp), PO_OK);
        x[k][3 * i + c] -= 2 * h;
        assert_int_equal(est((size_t)n, x[0], x[1], x[2], Tm), PO_OK);
        x[k][3 * i + c] += h;
        unit_aligned(Tp, T);
        unit_aligned(Tm, T);
        for (c = 0; c < 27; c++)
            J[6 * n * c + m] = (Tp[c] - Tm[c]) / (2 * h);
    }
    memset(S, 0, sizeof(double) * (size_t)(36 * n * n));
    for (m = 0; m < 6 * n; m++)
        S[(6 * n + 1) * m] = SIG * SIG;
    propagate(27, 6 * n, J, S, Cn);
}

/* exact data: the covariance equals σ² J Jᵀ with J the numerical Jacobian of
 * po_trifocal_optimal over its 6n observations (the first-order covariance of the ML
 * estimate is that propagation); also rank 18 */
static void optimal_matches_numerical(void **state)
{
#ifdef PORIENT_NO_MALLOC
    skip(); /* the functions it calls allocate: PO_EUNSUPPORTED without malloc */
#endif
    enum { n = 10 };
    tu_rng r;
    scene s;
    double X[4 * n], x[3][3 * n], T[27], P2[12], P3[12], CT[729], J[27 * 6 * n], Cn[729];
    double sv[27], Vt[27 * 27], s0, S[6 * n * 6 * n], Jc[729], Cc[729], Cnc[729];
    int k, i;
    (void)state;
    tu_seed(&r, 1434);
    make_scene(&r, 2.0, &s);
    points(&r, n, X);
    for (k = 0; k < 3; k++)
        tu_project(s.P[k], n, X, 0.0, &r, x[k]);
    assert_int_equal(po_trifocal_optimal(n, x[0], x[1], x[2], T, P2, P3, NULL), PO_OK);
    assert_int_equal(po_trifocal_optimal_covariance(n, x[0], x[1], x[2], NULL, NULL, NULL, SIG,
                                                    P2, P3, CT, &s0), PO_OK);
    assert_true(s0 < 1e-6);
    {
        const double *xc[3];
        xc[0] = x[0]; xc[1] = x[1]; xc[2] = x[2];
        conditioning_jacobian(n, xc, T, Jc);
    }
    propagate(27, 27, Jc, CT, Cc);
    tu_svd(27, 27, Cc, sv, Vt);
    print_message("conditioned cov_T: σ1 %.3e σ18 %.3e σ19 %.3e\n", sv[0], sv[17], sv[18]);
    assert_true(sv[17] > 1e-6 * sv[0]);
    assert_true(sv[18] < 1e-8 * sv[0]); /* the rounding of the pixel-scale computation */
    {
        double *const xs[3] = {x[0], x[1], x[2]};
        numerical_covariance(optimal_tensor, n, xs, T, J, S, Cn);
    }
    propagate(27, 27, Jc, Cn, Cnc);
    {
        double err = 0.0, ref = max_abs(Cnc, 729);
        for (i = 0; i < 729; i++)
            err = fmax(err, fabs(Cc[i] - Cnc[i]));
        print_message("optimal covariance vs numerical propagation: max |Δ| / max |Σ| = %.2e\n",
                      err / ref);
        /* measured 1.5e-4, the same for steps 1e-2…1e-4 px: the stopping rule of
         * po_trifocal_optimal (relative decrease 1e-12) leaves a fixed fraction of its
         * start's error in each perturbed estimate; the Monte Carlo checks the rest */
        assert_true(err <= 1e-3 * ref);
    }
}

/* ---- the linear tensor ---- */

/* exact data: cov_T = σ² J Jᵀ with J the numerical Jacobian of po_trifocal_linear over the
 * 6n observations (deterministic linear algebra: central differences are accurate) */
static void linear_matches_numerical(void **state)
{
    enum { n = 12 };
    tu_rng r;
    scene s;
    double X[4 * n], x[3][3 * n], T[27], CT[729], J[27 * 6 * n], Cn[729], S[6 * n * 6 * n];
    double Jc[729], Cc[729], Cnc[729], sv[27], Vt[729], s0, err = 0.0, ref;
    const double *xc[3];
    int k, i;
    (void)state;
    tu_seed(&r, 1441);
    make_scene(&r, 2.0, &s);
    points(&r, n, X);
    for (k = 0; k < 3; k++)
        tu_project(s.P[k], n, X, 0.0, &r, x[k]);
    assert_int_equal(po_trifocal_linear(n, x[0], x[1], x[2], 0, NULL, NULL, NULL, T), PO_OK);
#ifdef PORIENT_NO_MALLOC
    /* its 27×27 matrices are allocated: refused after the checks of the arguments */
    assert_int_equal(po_trifocal_linear_covariance(n, x[0], x[1], x[2], NULL, NULL, NULL, SIG,
                                                   T, CT, &s0), PO_EUNSUPPORTED);
    assert_int_equal(po_trifocal_linear_covariance(6, x[0], x[1], x[2], NULL, NULL, NULL, SIG,
                                                   T, CT, &s0), PO_ETOOFEW);
    skip();
#endif
    assert_int_equal(po_trifocal_linear_covariance(n, x[0], x[1], x[2], NULL, NULL, NULL, SIG,
                                                   T, CT, &s0), PO_OK);
    assert_true(s0 < 1e-6);
    {
        double *const xs[3] = {x[0], x[1], x[2]};
        numerical_covariance(linear_tensor, n, xs, T, J, S, Cn);
    }
    xc[0] = x[0]; xc[1] = x[1]; xc[2] = x[2];
    conditioning_jacobian(n, xc, T, Jc);
    propagate(27, 27, Jc, CT, Cc);
    propagate(27, 27, Jc, Cn, Cnc);
    ref = max_abs(Cnc, 729);
    for (i = 0; i < 729; i++)
        err = fmax(err, fabs(Cc[i] - Cnc[i]));
    print_message("linear covariance vs numerical propagation: max |Δ| / max |Σ| = %.2e\n",
                  err / ref);
    assert_true(err <= 1e-6 * ref);
    tu_svd(27, 27, Cc, sv, Vt);
    print_message("conditioned linear cov_T, exact data: σ1 %.3e σ18 %.3e σ19 %.3e σ25 %.3e "
                  "σ26 %.3e σ27 %.3e\n", sv[0], sv[17], sv[18], sv[24], sv[25], sv[26]);
    /* exact data: no clean rank below 26 (measured σ19..σ24 decaying from 5e-8 to 1e-12
     * of σ1 4.7e-4: the directions off the consistent tensors are weakly excited), T
     * itself the null vector */
    assert_true(sv[17] > 1e-6 * sv[0]);
    assert_true(sv[26] < 1e-12 * sv[0]);
}

/* Monte Carlo of the linear tensor: N trials, d²/18 (the 18 directions of the consistent
 * tensors), d²/26 (all) and σ0² */
static void linear_mc(unsigned long long seed, double base, size_t n, int N, double maha[2],
                      double *s0sq)
{
    tu_rng r;
    scene s;
    double *X = malloc(sizeof(double) * 4 * n), *x[3], Ttrue[27];
    int k, t, runs = 0;
    tu_seed(&r, seed);
    make_scene(&r, base, &s);
    points(&r, n, X);
    assert_int_equal(po_trifocal_from_projections(s.P[0], s.P[1], s.P[2], Ttrue), PO_OK);
    unit_aligned(Ttrue, Ttrue);
    for (k = 0; k < 3; k++)
        x[k] = malloc(sizeof(double) * 3 * n);
    maha[0] = maha[1] = *s0sq = 0.0;
    for (t = 0; t < N; t++) {
        double T[27], CT[729], s0, d[27], Jc[729], Cc[729], dc[27];
        const double *xc[3];
        int a, b;
        for (k = 0; k < 3; k++)
            tu_project(s.P[k], n, X, SIG, &r, x[k]);
        assert_int_equal(po_trifocal_linear(n, x[0], x[1], x[2], 0, NULL, NULL, NULL, T), PO_OK);
        assert_int_equal(po_trifocal_linear_covariance(n, x[0], x[1], x[2], NULL, NULL, NULL,
                                                       SIG, T, CT, &s0), PO_OK);
        unit_aligned(T, Ttrue);
        for (a = 0; a < 27; a++)
            d[a] = T[a] - Ttrue[a];
        xc[0] = x[0]; xc[1] = x[1]; xc[2] = x[2];
        conditioning_jacobian(n, xc, T, Jc);
        propagate(27, 27, Jc, CT, Cc);
        for (a = 0; a < 27; a++) {
            dc[a] = 0.0;
            for (b = 0; b < 27; b++)
                dc[a] += Jc[27 * a + b] * d[b];
        }
        maha[0] += mahalanobis(27, Cc, dc, 18);
        maha[1] += mahalanobis(27, Cc, dc, 26);
        *s0sq += s0 * s0;
        runs++;
    }
    maha[0] /= 18.0 * runs;
    maha[1] /= 26.0 * runs;
    *s0sq /= runs;
    for (k = 0; k < 3; k++)
        free(x[k]);
    free(X);
}

static void linear_monte_carlo(void **state)
{
#ifdef PORIENT_NO_MALLOC
    skip(); /* po_trifocal_linear_covariance allocates: PO_EUNSUPPORTED without malloc */
#endif
    double mg[2], sg, mw[2], sw;
    (void)state;
    linear_mc(1437, 2.0, 30, PO_MC_TRIALS, mg, &sg);
    linear_mc(1438, 0.4, 9, PO_MC_TRIALS, mw, &sw);
    print_message("linear, 30 points, base 2: mean d²/18 = %.3f (rank 18), d²/26 = %.3f "
                  "(rank 26), mean σ0² = %.4f\n", mg[0], mg[1], sg);
    print_message("linear, 9 points, base 0.4 (weak): mean d²/18 = %.3f, d²/26 = %.3f, mean "
                  "σ0² = %.4f\n", mw[0], mw[1], sw);
    /* the directions off the consistent tensors are weakly excited at first order (their
     * variances orders below the others) and their first-order variances optimistic:
     * measured 1.14 in d²/26, 0.99 in d²/18 over the 18 largest */
    assert_true(mg[0] >= 0.9 && mg[0] <= 1.1);
    assert_true(mg[1] >= 0.9 && mg[1] <= 1.2);
    assert_true(fabs(sg - 1.0) <= 0.07);
}

static void bad_input(void **state)
{
#ifdef PORIENT_NO_MALLOC
    skip(); /* the functions it calls allocate: PO_EUNSUPPORTED without malloc */
#endif
    tu_rng r;
    scene s;
    double X[4 * 8], x[3][3 * 8], T[27], P2[12], P3[12], CT[729], s0 = 7.0, x3[2], C3[4];
    double C[4] = {0.25, 0, 0, 0.25}, bad[4] = {0.25, 0.1, 0, 0.25}, cov[4 * 8], CTbad[729];
    int k;
    (void)state;
    tu_seed(&r, 1435);
    make_scene(&r, 2.0, &s);
    points(&r, 8, X);
    for (k = 0; k < 3; k++)
        tu_project(s.P[k], 8, X, 0.0, &r, x[k]);
    assert_int_equal(po_trifocal_optimal(8, x[0], x[1], x[2], T, P2, P3, NULL), PO_OK);
    /* transfer */
    assert_int_equal(po_trifocal_transfer_covariance(NULL, NULL, x[0], C, x[1], C, x3, C3),
                     PO_EINVAL);
    assert_int_equal(po_trifocal_transfer_covariance(T, NULL, x[0], C, x[1], C, x3, NULL),
                     PO_EINVAL);
    assert_int_equal(po_trifocal_transfer_covariance(T, NULL, x[0], bad, x[1], C, x3, C3),
                     PO_EINVAL);
    bad[1] = 0.0; bad[0] = -0.25;
    assert_int_equal(po_trifocal_transfer_covariance(T, NULL, x[0], bad, x[1], C, x3, C3),
                     PO_EINVAL);
    bad[0] = NAN;
    assert_int_equal(po_trifocal_transfer_covariance(T, NULL, x[0], bad, x[1], C, x3, C3),
                     PO_ENONFINITE);
    memset(CTbad, 0, sizeof CTbad);
    CTbad[0] = -1.0;
    assert_int_equal(po_trifocal_transfer_covariance(T, CTbad, x[0], C, x[1], C, x3, C3),
                     PO_EINVAL);
    {
        double inf[3] = {1, 2, 0};
        assert_int_equal(po_trifocal_transfer_covariance(T, NULL, inf, C, x[1], C, x3, C3),
                         PO_EDEGENERATE);
    }
    /* optimal */
    assert_int_equal(po_trifocal_optimal_covariance(8, NULL, x[1], x[2], NULL, NULL, NULL, SIG,
                                                    P2, P3, CT, &s0), PO_EINVAL);
    assert_int_equal(po_trifocal_optimal_covariance(6, x[0], x[1], x[2], NULL, NULL, NULL, SIG,
                                                    P2, P3, CT, &s0), PO_ETOOFEW);
    assert_int_equal(po_trifocal_optimal_covariance(8, x[0], x[1], x[2], NULL, NULL, NULL, 0.0,
                                                    P2, P3, CT, &s0), PO_EINVAL);
    assert_int_equal(po_trifocal_optimal_covariance(8, x[0], x[1], x[2], NULL, NULL, NULL, NAN,
                                                    P2, P3, CT, &s0), PO_ENONFINITE);
    for (k = 0; k < 8; k++)
        memcpy(cov + 4 * k, C, sizeof C);
    cov[4 * 3 + 1] = 0.2; /* not symmetric */
    assert_int_equal(po_trifocal_optimal_covariance(8, x[0], x[1], x[2], cov, NULL, NULL, SIG,
                                                    P2, P3, CT, &s0), PO_EINVAL);
    cov[4 * 3 + 1] = 0.0;
    cov[4 * 3 + 3] = 0.0; /* singular: no weight */
    assert_int_equal(po_trifocal_optimal_covariance(8, x[0], x[1], x[2], cov, NULL, NULL, SIG,
                                                    P2, P3, CT, &s0), PO_EINVAL);
    cov[4 * 3 + 3] = NAN;
    assert_int_equal(po_trifocal_optimal_covariance(8, x[0], x[1], x[2], cov, NULL, NULL, SIG,
                                                    P2, P3, CT, &s0), PO_ENONFINITE);
    x[1][5] = 0.0; /* a point at infinity */
    assert_int_equal(po_trifocal_optimal_covariance(8, x[0], x[1], x[2], NULL, NULL, NULL, SIG,
                                                    P2, P3, CT, &s0), PO_EDEGENERATE);
    x[1][5] = 1.0;
    P3[7] = INFINITY;
    assert_int_equal(po_trifocal_optimal_covariance(8, x[0], x[1], x[2], NULL, NULL, NULL, SIG,
                                                    P2, P3, CT, &s0), PO_ENONFINITE);
    /* all points on one plane (exact, in the frame of P1 = [I | 0], P2, P3): the cameras
     * P_k + a_k πᵀ see them alike, T is not determined by the points */
    P3[7] = 0.0;
    assert_int_equal(po_trifocal_optimal(8, x[0], x[1], x[2], T, P2, P3, NULL), PO_OK);
    {
        static const double I34[12] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0};
        const double *Pk[3];
        Pk[0] = I34; Pk[1] = P2; Pk[2] = P3;
        for (k = 0; k < 8; k++) { /* on the plane 0.1 u + 0.2 v + w − 0.05 t = 0 */
            X[4 * k] = tu_uniform(&r, -0.5, 0.5);
            X[4 * k + 1] = tu_uniform(&r, -0.5, 0.5);
            X[4 * k + 3] = tu_uniform(&r, 0.5, 2.0);
            X[4 * k + 2] = 0.05 * X[4 * k + 3] - 0.1 * X[4 * k] - 0.2 * X[4 * k + 1];
        }
        for (k = 0; k < 3; k++)
            tu_project(Pk[k], 8, X, 0.0, &r, x[k]);
    }
    assert_int_equal(po_trifocal_optimal_covariance(8, x[0], x[1], x[2], NULL, NULL, NULL, SIG,
                                                    P2, P3, CT, &s0), PO_EDEGENERATE);
    assert_true(s0 == 7.0);
}

/* one source, two programs of the default suite (each under ~10 s of CPU): the transfer
 * and the optimal tensor; with -DPO_LINEAR_ONLY the linear tensor */
int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(transfer_matches_numerical),
        cmocka_unit_test(optimal_matches_numerical),
        cmocka_unit_test(optimal_monte_carlo),
        cmocka_unit_test(bad_input),
    };
    const struct CMUnitTest linear[] = {
        cmocka_unit_test(linear_matches_numerical),
        cmocka_unit_test(linear_monte_carlo),
    };
#ifdef PO_LINEAR_ONLY
    (void)tests;
    return cmocka_run_group_tests(linear, NULL, NULL);
#else
    (void)linear;
    return cmocka_run_group_tests(tests, NULL, NULL);
#endif
}
