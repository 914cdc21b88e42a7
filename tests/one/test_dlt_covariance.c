/*
 * Issue 14, one image: po_dlt_covariance, po_refine_projection_covariance,
 * po_decompose_krx_covariance. Checked against a numerical Jacobian of the estimators
 * themselves (central differences through po_dlt, po_refine_projection, po_decompose_krx)
 * and by Monte Carlo at σ = 0.5 px (docs/uncertainty.md): the mean squared Mahalanobis
 * distance of the estimates from the truth per rank, and the mean σ0².
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "covtest.h"
#include "porient.h"
#include "testutil.h"

#define MAXPT 64

typedef struct scene {
    size_t n;
    double P[12];      /* unit, sign of po_dlt's estimate on exact data */
    double X[4 * MAXPT];
    double x[3 * MAXPT]; /* exact pixels */
    double q[11];      /* true parameters c, s, m, xH, yH, ω, φ, κ, X0 */
} scene;

/* a camera 10 units from a cube of side 2·half around the origin, seeded points */
static void make_scene(scene *s, size_t n, double half, uint64_t seed)
{
    double K[9], R[9], X0[3], z[3] = {0, 0, 10}, Rt[9];
    ct_rng r;
    size_t i;
    int k;
    ct_seed(&r, seed);
    s->n = n;
    po_calibration_from_params(800.0, 0.002, 0.01, 320.0, 240.0, K);
    po_rotation_from_opk(0.1, -0.2, 0.3, R);
    tu_mat3_transpose(R, Rt);
    tu_mat3_vec(Rt, z, X0);
    for (k = 0; k < 3; k++)
        X0[k] = -X0[k];
    po_compose_krx(K, R, X0, s->P);
    for (i = 0; i < n; i++) {
        for (k = 0; k < 3; k++)
            s->X[4 * i + k] = half * (2.0 * ct_uniform(&r) - 1.0);
        s->X[4 * i + 3] = 1.0;
    }
    po_project_points(s->P, n, s->X, s->x);
    for (i = 0; i < n; i++) {
        s->x[3 * i] /= s->x[3 * i + 2];
        s->x[3 * i + 1] /= s->x[3 * i + 2];
        s->x[3 * i + 2] = 1.0;
    }
    assert_int_equal(po_dlt(n, s->x, s->X, s->P), PO_OK);
    s->q[0] = 800.0;
    s->q[1] = 0.002;
    s->q[2] = 0.01;
    s->q[3] = 320.0;
    s->q[4] = 240.0;
    s->q[5] = 0.1;
    s->q[6] = -0.2;
    s->q[7] = 0.3;
    for (k = 0; k < 3; k++)
        s->q[8 + k] = X0[k];
}

static void cov_points(size_t n, double *cov)
{
    size_t i;
    for (i = 0; i < n; i++) { /* anisotropic, correlated, different per point */
        double a = 0.2 + 0.01 * (double)(i % 7);
        cov[4 * i] = a;
        cov[4 * i + 1] = cov[4 * i + 2] = 0.05;
        cov[4 * i + 3] = 0.3 - 0.01 * (double)(i % 5);
    }
}

static void align(double *p, const double *ref, int n)
{
    double d = 0.0;
    int k;
    for (k = 0; k < n; k++)
        d += p[k] * ref[k];
    if (d < 0.0)
        for (k = 0; k < n; k++)
            p[k] = -p[k];
}

typedef po_status (*estimator)(size_t n, const double *x, const double *X, const double P0[12],
                               double P[12]);

static po_status est_dlt(size_t n, const double *x, const double *X, const double P0[12],
                         double P[12])
{
    (void)P0;
    return po_dlt(n, x, X, P);
}

static po_status est_ml(size_t n, const double *x, const double *X, const double P0[12],
                        double P[12])
{
    memcpy(P, P0, 12 * sizeof(double));
    return po_refine_projection(n, x, X, P);
}

/* Σ = Σᵢ Jᵢ Σxxᵢ Jᵢᵀ with Jᵢ the central difference of the estimator in point i */
static void numeric_cov(const scene *s, estimator f, const double *cov, double h,
                        double C[144])
{
    double x[3 * MAXPT], Pp[12], Pm[12], J[24];
    size_t i;
    int a, b, k;
    memset(C, 0, 144 * sizeof(double));
    memcpy(x, s->x, sizeof x);
    for (i = 0; i < s->n; i++) {
        for (k = 0; k < 2; k++) {
            x[3 * i + k] = s->x[3 * i + k] + h;
            assert_int_equal(f(s->n, x, s->X, s->P, Pp), PO_OK);
            x[3 * i + k] = s->x[3 * i + k] - h;
            assert_int_equal(f(s->n, x, s->X, s->P, Pm), PO_OK);
            x[3 * i + k] = s->x[3 * i + k];
            align(Pp, s->P, 12);
            align(Pm, s->P, 12);
            for (a = 0; a < 12; a++)
                J[2 * a + k] = (Pp[a] - Pm[a]) / (2.0 * h);
        }
        for (a = 0; a < 12; a++)
            for (b = 0; b < 12; b++) {
                const double *c = cov + 4 * i;
                C[12 * a + b] += J[2 * a] * (c[0] * J[2 * b] + c[1] * J[2 * b + 1]) +
                                 J[2 * a + 1] * (c[2] * J[2 * b] + c[3] * J[2 * b + 1]);
            }
    }
}

static void dlt_matches_numerical_jacobian(void **state)
{
    scene s;
    double cov[4 * MAXPT], C[144], Cn[144], s0 = -1.0;
    (void)state;
    make_scene(&s, 20, 2.0, 1);
    cov_points(s.n, cov);
    assert_int_equal(po_dlt_covariance(s.n, s.x, s.X, cov, 0.0, s.P, C, &s0), PO_OK);
    numeric_cov(&s, est_dlt, cov, 1e-3, Cn);
    printf("dlt: analytic vs numerical Jacobian %.2e\n", ct_rel_diff(C, Cn, 144));
    assert_true(ct_rel_diff(C, Cn, 144) < 1e-6);
    assert_true(s0 < 1e-6); /* exact data */
}

static void refine_matches_numerical_jacobian(void **state)
{
    scene s;
    double cov[4 * MAXPT], C[144], Cn[144];
    (void)state;
    make_scene(&s, 20, 2.0, 2);
    cov_points(s.n, cov);
    /* po_refine_projection minimises the unweighted reprojection error: the ML estimate of
     * i.i.d. noise, so its Jacobian is compared under σ² I; with cov_x, an anisotropic
     * noise, the function gives the bound of the weighted ML estimate (checked to differ) */
    assert_int_equal(po_refine_projection_covariance(s.n, s.x, s.X, cov, 0.0, s.P, C, NULL),
                     PO_OK);
    numeric_cov(&s, est_ml, cov, 1e-2, Cn);
    assert_true(ct_rel_diff(C, Cn, 144) > 1e-3);
    {
        double Ci[144], Cni[144];
        assert_int_equal(
            po_refine_projection_covariance(s.n, s.x, s.X, NULL, 0.5, s.P, Ci, NULL), PO_OK);
        {
            double iso[4 * MAXPT];
            size_t i;
            for (i = 0; i < s.n; i++) {
                iso[4 * i] = iso[4 * i + 3] = 0.25;
                iso[4 * i + 1] = iso[4 * i + 2] = 0.0;
            }
            numeric_cov(&s, est_ml, iso, 1e-2, Cni);
        }
        printf("refine (σ I): analytic vs numerical Jacobian %.2e\n",
               ct_rel_diff(Ci, Cni, 144));
        assert_true(ct_rel_diff(Ci, Cni, 144) < 1e-6);
    }
}

/* the 11 parameters of P as po_decompose_krx_covariance orders them */
static void params(const double P[12], double q[11])
{
    double K[9], R[9], X0[3];
    assert_int_equal(po_decompose_krx(P, K, R, X0), PO_OK);
    assert_int_equal(po_calibration_to_params(K, q), PO_OK);
    assert_int_equal(po_rotation_to_opk(R, q + 5), PO_OK);
    memcpy(q + 8, X0, sizeof X0);
}

static void decompose_matches_numerical_jacobian(void **state)
{
    scene s;
    double C[144], Q[121], Qn[121], J[11 * 12], P[12], qp[11], qm[11], h;
    double worst = 0.0;
    int a, b, k, j;
    (void)state;
    make_scene(&s, 20, 2.0, 3);
    assert_int_equal(po_dlt_covariance(s.n, s.x, s.X, NULL, 0.5, s.P, C, NULL), PO_OK);
    assert_int_equal(po_decompose_krx_covariance(s.P, C, Q), PO_OK);
    for (j = 0; j < 12; j++) {
        h = 1e-4 * fabs(s.P[j]) + 1e-9; /* relative: the entries range over 1e-3 … 1 */
        memcpy(P, s.P, sizeof P);
        P[j] += h;
        params(P, qp);
        P[j] = s.P[j] - h;
        params(P, qm);
        for (a = 0; a < 11; a++)
            J[12 * a + j] = (qp[a] - qm[a]) / (2.0 * h);
    }
    for (a = 0; a < 11; a++)
        for (b = 0; b < 11; b++) {
            double t = 0.0;
            for (j = 0; j < 12; j++)
                for (k = 0; k < 12; k++)
                    t += J[12 * a + j] * C[12 * j + k] * J[12 * b + k];
            Qn[11 * a + b] = t;
        }
    /* entry by entry relative to its row's and column's scale (c in pixels, angles in rad) */
    for (a = 0; a < 11; a++)
        for (b = 0; b < 11; b++) {
            double sc = sqrt(Qn[12 * a] * Qn[12 * b]);
            worst = fmax(worst, fabs(Q[11 * a + b] - Qn[11 * a + b]) / sc);
            assert_true(fabs(Q[11 * a + b] - Qn[11 * a + b]) <= 1e-6 * sc);
        }
    printf("decompose: analytic vs numerical Jacobian %.2e\n", worst);
    printf("decompose: σ(c) %.3f px, σ(xH) %.3f px, σ(ω) %.2e rad, σ(X0x) %.2e\n",
           sqrt(Q[0]), sqrt(Q[36]), sqrt(Q[60]), sqrt(Q[96]));
}

/*
 * Monte Carlo: trials of σ-noise on the scene, the estimate, its predicted covariance;
 * mean d²/11 of P (tangent of ‖P‖ = 1) and of the 11 parameters, mean σ0².
 */
static void monte_carlo(const scene *s, int ml, int trials, double sigma, uint64_t seed,
                        double *mp, double *mq, double *ms0)
{
    double x[3 * MAXPT], P[12], C[144], Q[121], q[11], dq[11], d[12], s0, sp = 0, sq = 0,
                                                                         ss = 0;
    ct_rng r;
    int t, k;
    size_t i;
    ct_seed(&r, seed);
    for (t = 0; t < trials; t++) {
        memcpy(x, s->x, sizeof x);
        for (i = 0; i < s->n; i++) {
            x[3 * i] += sigma * ct_gauss(&r);
            x[3 * i + 1] += sigma * ct_gauss(&r);
        }
        assert_int_equal(po_dlt(s->n, x, s->X, P), PO_OK);
        if (ml) {
            assert_int_equal(po_refine_projection(s->n, x, s->X, P), PO_OK);
            assert_int_equal(po_refine_projection_covariance(s->n, x, s->X, NULL, sigma, P, C,
                                                             &s0),
                             PO_OK);
        } else {
            assert_int_equal(po_dlt_covariance(s->n, x, s->X, NULL, sigma, P, C, &s0), PO_OK);
        }
        align(P, s->P, 12);
        for (k = 0; k < 12; k++)
            d[k] = P[k] - s->P[k];
        sp += ct_mahalanobis(12, C, 1, P, d);
        assert_int_equal(po_decompose_krx_covariance(P, C, Q), PO_OK);
        params(P, q);
        for (k = 0; k < 11; k++)
            dq[k] = q[k] - s->q[k];
        sq += ct_mahalanobis(11, Q, 0, NULL, dq);
        ss += s0 * s0;
    }
    *mp = sp / trials / 11.0;
    *mq = sq / trials / 11.0;
    *ms0 = ss / trials;
}

static void mc_case(const char *name, size_t n, double half, int ml, double tol_s0,
                    int strict)
{
    scene s;
    double mp, mq, ms0;
    make_scene(&s, n, half, 7 + n);
    monte_carlo(&s, ml, 1000, 0.5, 11 + n, &mp, &mq, &ms0);
    printf("MC %-28s n=%2zu: mean d²/11 P %.3f, params %.3f, mean σ0² %.3f\n", name, n, mp, mq,
           ms0);
    if (strict) {
        assert_true(mp >= 0.9 && mp <= 1.1);
        assert_true(mq >= 0.9 && mq <= 1.1);
    }
    assert_true(fabs(ms0 - 1.0) <= tol_s0);
}

static void mc_dlt_good(void **state)
{
    (void)state;
    mc_case("DLT, well conditioned", 50, 2.0, 0, 0.07, 1);
}

static void mc_dlt_weak(void **state)
{
    (void)state;
    mc_case("DLT, weak (8 points)", 8, 2.0, 0, 0.07, 0);
}

/* the fewest points at which the parameters' first-order covariance holds (d²/11 1.045;
 * 8 points: 4.48, 12: 1.78, 20: 1.22 — the curvature of the decomposition against the
 * smallest directions of its covariance; P itself and the linearised parameter error
 * J (P̂ − P) follow the prediction at 8 points: docs/uncertainty.md) */
static void mc_dlt_weakest(void **state)
{
    (void)state;
    mc_case("DLT, 30 points", 30, 2.0, 0, 0.07, 1);
}

static void mc_ml_good(void **state)
{
    (void)state;
    mc_case("refine, well conditioned", 50, 2.0, 1, 0.03, 1);
}

static void mc_ml_weak(void **state)
{
    (void)state;
    mc_case("refine, weak (8 points)", 8, 2.0, 1, 0.03, 0);
}

/*
 * The weighted DLT of the robust refit: one Tukey IRLS step of po_refine_dlt from a start
 * off the truth on exact points, whose reprojection errors give the weights; the covariance
 * with those weights equals the central differences of that step. Bad input.
 */
static void weighted_matches_refine(void **state)
{
    scene s;
    double x[3 * MAXPT], w[MAXPT], P0[12], P[12], Pp[12], Pm[12], C[144], Cn[144], Cs[144];
    double J[12 * 2 * MAXPT], s0, c = 10.0;
    size_t n = 20, i;
    int k, a, b;
    ct_rng r;
    (void)state;
    make_scene(&s, n, 2.0, 31);
    memcpy(x, s.x, sizeof x);
    ct_seed(&r, 32);
    for (k = 0; k < 12; k++)
        P0[k] = s.P[k] * (1.0 + 4e-3 * (ct_uniform(&r) - 0.5));
    for (i = 0; i < n; i++) {
        double y[3], d2;
        po_project_points(P0, 1, s.X + 4 * i, y);
        d2 = pow(y[0] / y[2] - x[3 * i], 2) + pow(y[1] / y[2] - x[3 * i + 1], 2);
        w[i] = d2 < c * c ? pow(1.0 - d2 / (c * c), 2) : 0.0;
        assert_true(w[i] > 0.3 && w[i] < 1.0);
    }
#ifndef PORIENT_NO_MALLOC
    memcpy(P, P0, sizeof P);
    assert_int_equal(po_refine_dlt(n, x, s.X, PO_MEST_TUKEY, c, 1, P), PO_OK);
    assert_int_equal(po_dlt_covariance_weighted(n, x, s.X, w, NULL, 0.5, P, C, &s0), PO_OK);
    assert_true(s0 < 1e-6);
    for (i = 0; i < n; i++)
        for (k = 0; k < 2; k++) {
            double h = 1e-4;
            x[3 * i + k] = s.x[3 * i + k] + h;
            memcpy(Pp, P0, sizeof P);
            assert_int_equal(po_refine_dlt(n, x, s.X, PO_MEST_TUKEY, c, 1, Pp), PO_OK);
            x[3 * i + k] = s.x[3 * i + k] - h;
            memcpy(Pm, P0, sizeof P);
            assert_int_equal(po_refine_dlt(n, x, s.X, PO_MEST_TUKEY, c, 1, Pm), PO_OK);
            x[3 * i + k] = s.x[3 * i + k];
            align(Pp, P, 12);
            align(Pm, P, 12);
            for (a = 0; a < 12; a++)
                J[2 * MAXPT * a + 2 * i + (size_t)k] = (Pp[a] - Pm[a]) / (2.0 * h);
        }
    memset(Cn, 0, sizeof Cn);
    for (a = 0; a < 12; a++)
        for (b = 0; b < 12; b++)
            for (i = 0; i < 2 * n; i++)
                Cn[12 * a + b] += 0.25 * J[2 * MAXPT * a + i] * J[2 * MAXPT * b + i];
    printf("weighted DLT vs central differences of po_refine_dlt: %.2e\n", ct_rel_diff(C, Cn, 144));
    assert_true(ct_rel_diff(C, Cn, 144) < 1e-6);
#else
    memcpy(P, s.P, sizeof P); /* po_refine_dlt allocates: PO_EUNSUPPORTED */
    (void)Pp; (void)Pm; (void)J; (void)Cn; (void)a; (void)b;
#endif
    for (k = 0; k < 144; k++)
        Cs[k] = C[k] = 5.0;
    s0 = -1.0;
    assert_int_equal(po_dlt_covariance_weighted(n, x, s.X, NULL, NULL, 0.5, P, C, &s0),
                     PO_EINVAL);
    w[2] = -0.5;
    assert_int_equal(po_dlt_covariance_weighted(n, x, s.X, w, NULL, 0.5, P, C, &s0), PO_EINVAL);
    w[2] = NAN;
    assert_int_equal(po_dlt_covariance_weighted(n, x, s.X, w, NULL, 0.5, P, C, &s0),
                     PO_ENONFINITE);
    for (i = 0; i < n; i++)
        w[i] = i < 5 ? 1.0 : 0.0;
    assert_int_equal(po_dlt_covariance_weighted(n, x, s.X, w, NULL, 0.5, P, C, &s0),
                     PO_ETOOFEW);
    for (i = 0; i < n; i++)
        w[i] = 1.0;
    assert_int_equal(po_dlt_covariance_weighted(n, x, s.X, w, NULL, -1.0, P, C, &s0),
                     PO_EINVAL);
    {
        double cv[4 * MAXPT];
        for (i = 0; i < n; i++) {
            cv[4 * i] = cv[4 * i + 3] = 0.25;
            cv[4 * i + 1] = cv[4 * i + 2] = 0.0;
        }
        cv[4] = 0.0; /* singular */
        assert_int_equal(po_dlt_covariance_weighted(n, x, s.X, w, cv, 0.5, P, C, &s0),
                         PO_EINVAL);
        cv[4] = NAN;
        assert_int_equal(po_dlt_covariance_weighted(n, x, s.X, w, cv, 0.5, P, C, &s0),
                         PO_ENONFINITE);
    }
    for (k = 0; k < 144; k++)
        assert_true(C[k] == Cs[k]);
    assert_true(s0 == -1.0);
}

static void bad_input(void **state)
{
    scene s;
    double C[144], Q[121], keep[144], cov[4 * MAXPT], s0 = 42.0, X[4 * MAXPT], P[12];
    (void)state;
    make_scene(&s, 10, 2.0, 5);
    memset(keep, 0x5a, sizeof keep);
    memcpy(C, keep, sizeof C);
    assert_int_equal(po_dlt_covariance(s.n, NULL, s.X, NULL, 1.0, s.P, C, &s0), PO_EINVAL);
    assert_int_equal(po_dlt_covariance(s.n, s.x, s.X, NULL, 1.0, s.P, NULL, &s0), PO_EINVAL);
    assert_int_equal(po_dlt_covariance(5, s.x, s.X, NULL, 1.0, s.P, C, &s0), PO_ETOOFEW);
    assert_int_equal(po_dlt_covariance(s.n, s.x, s.X, NULL, 0.0, s.P, C, &s0), PO_EINVAL);
    assert_int_equal(po_dlt_covariance(s.n, s.x, s.X, NULL, -1.0, s.P, C, &s0), PO_EINVAL);
    assert_int_equal(po_dlt_covariance(s.n, s.x, s.X, NULL, NAN, s.P, C, &s0), PO_ENONFINITE);
    cov_points(s.n, cov);
    cov[5] = 0.2; /* point 1 not symmetric */
    assert_int_equal(po_dlt_covariance(s.n, s.x, s.X, cov, 0, s.P, C, &s0), PO_EINVAL);
    cov_points(s.n, cov);
    cov[4] = -0.2; /* negative */
    assert_int_equal(po_dlt_covariance(s.n, s.x, s.X, cov, 0, s.P, C, &s0), PO_EINVAL);
    cov_points(s.n, cov);
    cov[4] = cov[7] = cov[5] = cov[6] = 0.2; /* singular */
    assert_int_equal(po_dlt_covariance(s.n, s.x, s.X, cov, 0, s.P, C, &s0), PO_EINVAL);
    cov_points(s.n, cov);
    cov[4] = NAN;
    assert_int_equal(po_dlt_covariance(s.n, s.x, s.X, cov, 0, s.P, C, &s0), PO_ENONFINITE);
    memcpy(P, s.P, sizeof P);
    P[3] = INFINITY;
    assert_int_equal(po_dlt_covariance(s.n, s.x, s.X, NULL, 1.0, P, C, &s0), PO_ENONFINITE);
    /* coplanar object points: P undetermined */
    memcpy(X, s.X, sizeof X);
    {
        size_t i;
        for (i = 0; i < s.n; i++)
            X[4 * i + 2] = 0.0;
    }
    assert_int_equal(po_dlt_covariance(s.n, s.x, X, NULL, 1.0, s.P, C, &s0),
                     PO_EDEGENERATE);
    assert_int_equal(po_refine_projection_covariance(s.n, s.x, X, NULL, 1.0, s.P, C, &s0),
                     PO_EDEGENERATE);
    assert_int_equal(po_refine_projection_covariance(s.n, s.x, s.X, NULL, 1.0, s.P, NULL, &s0),
                     PO_EINVAL);
    assert_memory_equal(C, keep, sizeof C);
    assert_true(s0 == 42.0);
    /* decomposition */
    assert_int_equal(po_dlt_covariance(s.n, s.x, s.X, NULL, 1.0, s.P, C, NULL), PO_OK);
    memset(Q, 0, sizeof Q);
    assert_int_equal(po_decompose_krx_covariance(NULL, C, Q), PO_EINVAL);
    memcpy(keep, C, sizeof C);
    C[1] += 1e-3; /* not symmetric */
    assert_int_equal(po_decompose_krx_covariance(s.P, C, Q), PO_EINVAL);
    memcpy(C, keep, sizeof C);
    C[0] = -1.0; /* indefinite */
    assert_int_equal(po_decompose_krx_covariance(s.P, C, Q), PO_EINVAL);
    memcpy(C, keep, sizeof C);
    C[13] = NAN;
    assert_int_equal(po_decompose_krx_covariance(s.P, C, Q), PO_ENONFINITE);
    memcpy(C, keep, sizeof C);
    memset(P, 0, sizeof P);
    P[0] = P[5] = 1.0; /* left 3×3 singular */
    assert_int_equal(po_decompose_krx_covariance(P, C, Q), PO_EDEGENERATE);
    {
        double Z[121] = {0};
        assert_memory_equal(Q, Z, sizeof Q);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(dlt_matches_numerical_jacobian),
        cmocka_unit_test(refine_matches_numerical_jacobian),
        cmocka_unit_test(decompose_matches_numerical_jacobian),
        cmocka_unit_test(mc_dlt_good),
        cmocka_unit_test(mc_dlt_weak),
        cmocka_unit_test(mc_dlt_weakest),
        cmocka_unit_test(weighted_matches_refine),
        cmocka_unit_test(mc_ml_good),
        cmocka_unit_test(mc_ml_weak),
        cmocka_unit_test(bad_input),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
