/*
 * Covariance of the segments' ML tensor (po_trifocal_optimal_segments_covariance,
 * three/trifocal_covariance.c + the line blocks of three/three_images_optimal.c): against
 * the numerical propagation through po_trifocal_optimal_segments itself, against
 * po_trifocal_optimal_covariance without segments, and Monte Carlo at σ = 0.5 px
 * (../shared/UNCERTAINTY.md): the mean squared Mahalanobis distance of the estimates from
 * the truth over the rank 18, and the mean σ0².
 */
#include <stdlib.h>
#include <string.h>

#include "porient.h"
#include "testutil.h"
#include "covariance_fixtures.h"


/* the n points and m segments of a scene: each 3D segment Y Z, seen in image k as another
 * piece of its line (t ∈ [−0.2, 0.4] and [0.6, 1.2]), noise sigma on every coordinate */
typedef struct obs {
    size_t n, m;
    double *X, *Y, *Z, *x[3], *s[3];
    double tt[3][64][2]; /* the pieces' parameters, kept over the trials */
} obs;

static void obs_init(tu_rng *r, size_t n, size_t m, obs *o)
{
    int k;
    size_t j;
    o->n = n;
    o->m = m;
    o->X = malloc(sizeof(double) * 4 * (n + 1));
    o->Y = malloc(sizeof(double) * 4 * (m + 1));
    o->Z = malloc(sizeof(double) * 4 * (m + 1));
    points(r, n, o->X);
    points(r, m, o->Y);
    points(r, m, o->Z);
    for (k = 0; k < 3; k++) {
        o->x[k] = malloc(sizeof(double) * 3 * (n + 1));
        o->s[k] = malloc(sizeof(double) * 4 * (m + 1));
        for (j = 0; j < m && j < 64; j++) {
            o->tt[k][j][0] = tu_uniform(r, -0.2, 0.4);
            o->tt[k][j][1] = tu_uniform(r, 0.6, 1.2);
        }
    }
}

static void obs_free(obs *o)
{
    int k;
    for (k = 0; k < 3; k++) {
        free(o->x[k]);
        free(o->s[k]);
    }
    free(o->X);
    free(o->Y);
    free(o->Z);
}

static void observe(const scene *sc, tu_rng *r, double sigma, obs *o)
{
    size_t j;
    int k, e, q;
    for (k = 0; k < 3; k++) {
        tu_project(sc->P[k], o->n, o->X, sigma, r, o->x[k]);
        for (j = 0; j < o->m; j++)
            for (e = 0; e < 2; e++) {
                double W[4], w[3];
                for (q = 0; q < 4; q++)
                    W[q] = o->Y[4 * j + q] + o->tt[k][j][e] * (o->Z[4 * j + q] - o->Y[4 * j + q]);
                tu_project(sc->P[k], 1, W, sigma, r, w);
                o->s[k][4 * j + 2 * e] = w[0];
                o->s[k][4 * j + 2 * e + 1] = w[1];
            }
    }
}

static po_status estimate(const obs *o, double T[27], double P2[12], double P3[12])
{
    return po_trifocal_optimal_segments(o->n, o->x[0], o->x[1], o->x[2], o->m, o->s[0],
                                        o->s[1], o->s[2], T, P2, P3, NULL);
}

static po_status covariance(const obs *o, const double P2[12], const double P3[12],
                            double CT[729], double *s0)
{
    return po_trifocal_optimal_segments_covariance(o->n, o->x[0], o->x[1], o->x[2], NULL,
                                                   NULL, NULL, SIG, o->m, o->s[0], o->s[1],
                                                   o->s[2], SIG, P2, P3, CT, s0);
}

/* cov_T in the conditioned coordinates of the points (Jc cov_T Jcᵀ) */
static void conditioned(const obs *o, const double T[27], const double CT[729], double Jc[729],
                        double Cc[729])
{
    const double *xc[3];
    xc[0] = o->x[0]; xc[1] = o->x[1]; xc[2] = o->x[2];
    conditioning_jacobian(o->n, xc, T, Jc);
    propagate(27, 27, Jc, CT, Cc);
}

/* exact data: cov_T = σ² J Jᵀ, J the numerical Jacobian of po_trifocal_optimal_segments over
 * its 6n + 12m observations (the first-order covariance of the ML estimate); rank 18 */
static void matches_numerical(void **state)
{
#ifdef PORIENT_NO_MALLOC
    skip(); /* the functions it calls allocate: PO_EUNSUPPORTED without malloc */
#endif
    enum { n = 8, m = 8, nobs = 6 * n + 12 * m };
    tu_rng r;
    scene s;
    obs o;
    double T[27], P2[12], P3[12], CT[729], s0, Jc[729], Cc[729], sv[27], Vt[729];
    double *J = malloc(sizeof(double) * 27 * nobs), *S = calloc(nobs * nobs, sizeof(double));
    double Cn[729], Cnc[729];
    int q, c;
    (void)state;
    tu_seed(&r, 2431);
    make_scene(&r, 2.0, &s);
    obs_init(&r, n, m, &o);
    observe(&s, &r, 0.0, &o);
    assert_int_equal(estimate(&o, T, P2, P3), PO_OK);
    assert_int_equal(covariance(&o, P2, P3, CT, &s0), PO_OK);
    assert_true(s0 < 1e-6);
    conditioned(&o, T, CT, Jc, Cc);
    tu_svd(27, 27, Cc, sv, Vt);
    print_message("conditioned cov_T: σ1 %.3e σ18 %.3e σ19 %.3e\n", sv[0], sv[17], sv[18]);
    assert_true(sv[17] > 1e-6 * sv[0]);
    assert_true(sv[18] < 1e-8 * sv[0]);
    for (q = 0; q < nobs; q++) {
        double Tp[27], Tm[27], h = 1e-3, *v;
        if (q < 6 * n) {
            int k = q / (2 * n), i = (q % (2 * n)) / 2;
            v = o.x[k] + 3 * i + q % 2;
        } else {
            int p = q - 6 * n, k = p / (4 * m);
            v = o.s[k] + p % (4 * m);
        }
        *v += h;
        assert_int_equal(estimate(&o, Tp, NULL, NULL), PO_OK);
        *v -= 2 * h;
        assert_int_equal(estimate(&o, Tm, NULL, NULL), PO_OK);
        *v += h;
        unit_aligned(Tp, T);
        unit_aligned(Tm, T);
        for (c = 0; c < 27; c++)
            J[nobs * c + q] = (Tp[c] - Tm[c]) / (2 * h);
    }
    for (q = 0; q < nobs; q++)
        S[(nobs + 1) * q] = SIG * SIG;
    propagate(27, nobs, J, S, Cn);
    propagate(27, 27, Jc, Cn, Cnc);
    {
        double err = 0.0, ref = max_abs(Cnc, 729);
        int i;
        for (i = 0; i < 729; i++)
            err = fmax(err, fabs(Cc[i] - Cnc[i]));
        print_message("segments' covariance vs numerical propagation: max |Δ| / max |Σ| = "
                      "%.2e\n", err / ref);
        /* measured 2.1e-7 (LAPACK), 4.4e-7 (the built-in kernels): the stopping rule of the
         * bundle; with h = 1e-4 px 3.2e-7 and 1.4e-6 */
        assert_true(err <= 1e-6 * ref);
    }
    free(J);
    free(S);
    obs_free(&o);
}

typedef struct mc_result {
    double maha, sigma0_sq;
    int runs, failed;
} mc_result;

static mc_result monte_carlo(unsigned long long seed, double base, size_t n, size_t m, int N)
{
    tu_rng r;
    scene s;
    obs o;
    double Ttrue[27];
    mc_result out = {0.0, 0.0, 0, 0};
    int t, i;
    tu_seed(&r, seed);
    make_scene(&r, base, &s);
    obs_init(&r, n, m, &o);
    assert_int_equal(po_trifocal_from_projections(s.P[0], s.P[1], s.P[2], Ttrue), PO_OK);
    unit_aligned(Ttrue, Ttrue);
    for (t = 0; t < N; t++) {
        double T[27], P2[12], P3[12], CT[729], s0, d[27], Jc[729], Cc[729], dc[27];
        int a, b;
        observe(&s, &r, SIG, &o);
        if (estimate(&o, T, P2, P3) != PO_OK || covariance(&o, P2, P3, CT, &s0) != PO_OK) {
            out.failed++;
            continue;
        }
        unit_aligned(T, Ttrue);
        for (i = 0; i < 27; i++)
            d[i] = T[i] - Ttrue[i];
        conditioned(&o, T, CT, Jc, Cc);
        for (a = 0; a < 27; a++) {
            dc[a] = 0.0;
            for (b = 0; b < 27; b++)
                dc[a] += Jc[27 * a + b] * d[b];
        }
        out.maha += mahalanobis(27, Cc, dc, 18);
        out.sigma0_sq += s0 * s0;
        out.runs++;
    }
    out.maha /= 18.0 * out.runs;
    out.sigma0_sq /= out.runs;
    obs_free(&o);
    return out;
}

#ifndef PO_MC_TRIALS
#define PO_MC_TRIALS 1000
#endif

static void segments_monte_carlo(void **state)
{
#ifdef PORIENT_NO_MALLOC
    skip(); /* the functions it calls allocate: PO_EUNSUPPORTED without malloc */
#endif
    mc_result g = monte_carlo(2432, 2.0, 8, 10, PO_MC_TRIALS);
    (void)state;
    print_message("segments' ML tensor, 8 points + 10 segments, base 2: %d runs (%d failed), "
                  "mean d²/18 = %.3f, mean σ0² = %.4f\n", g.runs, g.failed, g.maha,
                  g.sigma0_sq);
    assert_true(g.runs >= PO_MC_TRIALS - PO_MC_TRIALS / 100);
    assert_true(g.maha >= 0.9 && g.maha <= 1.1);
    assert_true(fabs(g.sigma0_sq - 1.0) <= 0.03);
}


/* without segments: po_trifocal_optimal_covariance; both σ scaled by λ: cov_T by λ²; with
 * segments alone (no points) a rank-18 covariance too */
static void special_cases(void **state)
{
#ifdef PORIENT_NO_MALLOC
    skip(); /* the functions it calls allocate: PO_EUNSUPPORTED without malloc */
#endif
    tu_rng r;
    scene s;
    obs o;
    double T[27], P2[12], P3[12], C1[729], C2[729], s1, s2, ref, err = 0.0;
    int i;
    (void)state;
    tu_seed(&r, 2433);
    make_scene(&r, 2.0, &s);
    obs_init(&r, 10, 14, &o);
    observe(&s, &r, SIG, &o);
    o.m = 0;
    assert_int_equal(estimate(&o, T, P2, P3), PO_OK);
    assert_int_equal(covariance(&o, P2, P3, C1, &s1), PO_OK);
    assert_int_equal(po_trifocal_optimal_covariance(10, o.x[0], o.x[1], o.x[2], NULL, NULL,
                                                    NULL, SIG, P2, P3, C2, &s2), PO_OK);
    ref = max_abs(C2, 729);
    for (i = 0; i < 729; i++)
        err = fmax(err, fabs(C1[i] - C2[i]));
    assert_true(err <= 1e-12 * ref);
    assert_true(fabs(s1 - s2) <= 1e-12 * s2);
    o.m = 14;
    assert_int_equal(estimate(&o, T, P2, P3), PO_OK);
    assert_int_equal(covariance(&o, P2, P3, C1, &s1), PO_OK);
    assert_int_equal(po_trifocal_optimal_segments_covariance(10, o.x[0], o.x[1], o.x[2], NULL,
                                                             NULL, NULL, 2 * SIG, 14, o.s[0],
                                                             o.s[1], o.s[2], 2 * SIG, P2, P3,
                                                             C2, &s2), PO_OK);
    err = 0.0;
    ref = max_abs(C1, 729);
    for (i = 0; i < 729; i++)
        err = fmax(err, fabs(4.0 * C1[i] - C2[i]));
    assert_true(err <= 1e-9 * 4.0 * ref);
    assert_true(fabs(2.0 * s2 - s1) <= 1e-9 * s1);
    /* segments alone */
    o.n = 0;
    assert_int_equal(estimate(&o, T, P2, P3), PO_OK);
    assert_int_equal(po_trifocal_optimal_segments_covariance(0, NULL, NULL, NULL, NULL, NULL,
                                                             NULL, 0.0, 14, o.s[0], o.s[1],
                                                             o.s[2], SIG, P2, P3, C1, &s1),
                     PO_OK);
    o.n = 10; /* the conditioning of the comparison from the points */
    {
        double sv[27], Vt[729], Jc[729], Cc[729];
        conditioned(&o, T, C1, Jc, Cc);
        tu_svd(27, 27, Cc, sv, Vt);
        assert_true(sv[17] > 1e-6 * sv[0]);
        assert_true(sv[18] < 1e-8 * sv[0]);
    }
    obs_free(&o);
}

static void bad_input(void **state)
{
    tu_rng r;
    scene s;
    obs o;
    double P2[12], P3[12], C[729], Cs[729], s0 = -1.0, cov[40];
    double Tt[27];
    int i;
    (void)state;
    tu_seed(&r, 2434);
    make_scene(&r, 2.0, &s);
    obs_init(&r, 8, 8, &o);
    observe(&s, &r, 0.0, &o);
    /* cameras in the frame of camera 1 = [I | 0]: the true ones transformed */
    memcpy(P2, s.P[1], sizeof P2);
    memcpy(P3, s.P[2], sizeof P3);
    (void)Tt;
    for (i = 0; i < 729; i++)
        C[i] = Cs[i] = 7.0;
#define CALL(np, x1, sg, m, s1, ss, p2, out)                                                 \
    po_trifocal_optimal_segments_covariance(np, x1, o.x[1], o.x[2], NULL, NULL, NULL, sg, m, \
                                            s1, o.s[1], o.s[2], ss, p2, P3, out, &s0)
    assert_int_equal(CALL(8, o.x[0], SIG, 8, o.s[0], SIG, NULL, C), PO_EINVAL);
    assert_int_equal(CALL(8, o.x[0], SIG, 8, o.s[0], SIG, P2, NULL), PO_EINVAL);
    assert_int_equal(CALL(8, NULL, SIG, 8, o.s[0], SIG, P2, C), PO_EINVAL);
    assert_int_equal(CALL(8, o.x[0], SIG, 8, NULL, SIG, P2, C), PO_EINVAL);
    assert_int_equal(CALL(5, o.x[0], SIG, 2, o.s[0], SIG, P2, C), PO_ETOOFEW);
    assert_int_equal(CALL(0, NULL, SIG, 9, o.s[0], SIG, P2, C), PO_ETOOFEW);
    assert_int_equal(CALL(8, o.x[0], 0.0, 8, o.s[0], SIG, P2, C), PO_EINVAL);
    assert_int_equal(CALL(8, o.x[0], SIG, 8, o.s[0], -1.0, P2, C), PO_EINVAL);
    assert_int_equal(CALL(8, o.x[0], NAN, 8, o.s[0], SIG, P2, C), PO_ENONFINITE);
    assert_int_equal(CALL(8, o.x[0], SIG, 8, o.s[0], NAN, P2, C), PO_ENONFINITE);
    o.s[0][5] = NAN;
    assert_int_equal(CALL(8, o.x[0], SIG, 8, o.s[0], SIG, P2, C), PO_ENONFINITE);
    o.s[0][5] = o.s[0][7];
    o.s[0][4] = o.s[0][6];
    assert_int_equal(CALL(8, o.x[0], SIG, 8, o.s[0], SIG, P2, C), PO_EDEGENERATE);
    observe(&s, &r, 0.0, &o);
    o.x[0][3 * 2 + 2] = 0.0;
    assert_int_equal(CALL(8, o.x[0], SIG, 8, o.s[0], SIG, P2, C), PO_EDEGENERATE);
    observe(&s, &r, 0.0, &o);
    P2[3] = INFINITY;
    assert_int_equal(CALL(8, o.x[0], SIG, 8, o.s[0], SIG, P2, C), PO_ENONFINITE);
    memcpy(P2, s.P[1], sizeof P2);
    /* point covariances: not symmetric, singular, negative definite, NaN */
    for (i = 0; i < 8; i++) {
        cov[4 * i] = cov[4 * i + 3] = SIG * SIG;
        cov[4 * i + 1] = cov[4 * i + 2] = 0.0;
    }
    cov[1] = 0.1;
    assert_int_equal(po_trifocal_optimal_segments_covariance(8, o.x[0], o.x[1], o.x[2], cov,
                     NULL, NULL, SIG, 8, o.s[0], o.s[1], o.s[2], SIG, P2, P3, C, &s0),
                     PO_EINVAL);
    cov[1] = 0.0;
    cov[0] = 0.0;
    assert_int_equal(po_trifocal_optimal_segments_covariance(8, o.x[0], o.x[1], o.x[2], cov,
                     NULL, NULL, SIG, 8, o.s[0], o.s[1], o.s[2], SIG, P2, P3, C, &s0),
                     PO_EINVAL);
    cov[0] = -1.0;
    cov[3] = -1.0;
    assert_int_equal(po_trifocal_optimal_segments_covariance(8, o.x[0], o.x[1], o.x[2], cov,
                     NULL, NULL, SIG, 8, o.s[0], o.s[1], o.s[2], SIG, P2, P3, C, &s0),
                     PO_EINVAL);
    cov[0] = NAN;
    assert_int_equal(po_trifocal_optimal_segments_covariance(8, o.x[0], o.x[1], o.x[2], cov,
                     NULL, NULL, SIG, 8, o.s[0], o.s[1], o.s[2], SIG, P2, P3, C, &s0),
                     PO_ENONFINITE);
#ifndef PORIENT_NO_MALLOC
    /* degenerate: all points and segments on a plane through camera 1's centre is not
     * constructed here; the cameras themselves rank-deficient (P3 = 0 except one entry):
     * the normal equations are singular outside the gauge */
    {
        double Z3[12] = {0};
        Z3[11] = 1.0;
        assert_int_equal(po_trifocal_optimal_segments_covariance(8, o.x[0], o.x[1], o.x[2],
                         NULL, NULL, NULL, SIG, 8, o.s[0], o.s[1], o.s[2], SIG, P2, Z3, C,
                         &s0), PO_EDEGENERATE);
    }
#else
    assert_int_equal(CALL(8, o.x[0], SIG, 8, o.s[0], SIG, P2, C), PO_EUNSUPPORTED);
#endif
#undef CALL
    for (i = 0; i < 729; i++)
        assert_true(C[i] == Cs[i]); /* untouched */
    assert_true(s0 == -1.0);
    obs_free(&o);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(matches_numerical),
        cmocka_unit_test(segments_monte_carlo),
        cmocka_unit_test(special_cases),
        cmocka_unit_test(bad_input),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
