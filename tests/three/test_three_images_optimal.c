/*
 * Three images, EN §6.2: the maximum-likelihood tensor from points and from points and
 * segments (src/three/three_images_optimal.c); real data from tests/data/vgg.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "porient.h"
#include "testutil.h"
#include "three_fixtures.h"

/* camera [I|0] and the other two transformed by H with P1 H = [I|0] */

static corr g_corr; /* large: not on the stack */

#ifdef PORIENT_NO_MALLOC
#define DEGENERATE_OR_UNSUPPORTED PO_EUNSUPPORTED /* checked before the data */
#else
#define DEGENERATE_OR_UNSUPPORTED PO_EDEGENERATE

static double sq_(double a)
{
    return a * a;
}

/* squared reprojection error (pixels²) of X in the three cameras */
static double reproj_cost(const double *const P[3], const double X[4], const double *const x[3])
{
    double c = 0.0, y[3];
    int k;
    for (k = 0; k < 3; k++) {
        project(P[k], X, y);
        c += sq_(y[0] - x[k][0] / x[k][2]) + sq_(y[1] - x[k][1] / x[k][2]);
    }
    return c;
}

/*
 * Optimal triangulation from three views, computed independently of the library's bundle:
 * po_triangulate from views 1 and 2, then Gauss–Newton on the homogeneous X (unit norm,
 * its largest coordinate held, central-difference Jacobian) with step halving, so that the
 * cost never increases. Returns the minimal squared reprojection error (pixels²).
 */
static double triangulate3(const double *const P[3], const double *const x[3])
{
    double X[4], c;
    int it, m = 0, j;
    assert_int_equal(po_triangulate(P[0], P[1], x[0], x[1], X), PO_OK);
    for (j = 1; j < 4; j++)
        if (fabs(X[j]) > fabs(X[m]))
            m = j;
    c = reproj_cost(P, X, x);
    for (it = 0; it < 50; it++) {
        double J[6][3], r0[6], N[9] = {0}, Ni[9], g[3] = {0}, d[3], Xt[4], ct = c, y[3];
        int k, q, a, b, col[3], halve;
        for (a = 0, q = 0; q < 4; q++)
            if (q != m)
                col[a++] = q;
        for (k = 0; k < 3; k++) {
            project(P[k], X, y);
            r0[2 * k] = y[0] - x[k][0] / x[k][2];
            r0[2 * k + 1] = y[1] - x[k][1] / x[k][2];
        }
        for (q = 0; q < 3; q++) {
            double Xp[4], Xm[4], yp[3], ym[3], h = 1e-6 * fabs(X[m]);
            memcpy(Xp, X, sizeof Xp);
            memcpy(Xm, X, sizeof Xm);
            Xp[col[q]] += h;
            Xm[col[q]] -= h;
            for (k = 0; k < 3; k++) {
                project(P[k], Xp, yp);
                project(P[k], Xm, ym);
                J[2 * k][q] = (yp[0] - ym[0]) / (2 * h);
                J[2 * k + 1][q] = (yp[1] - ym[1]) / (2 * h);
            }
        }
        for (a = 0; a < 3; a++) {
            for (b = 0; b < 3; b++)
                for (k = 0; k < 6; k++)
                    N[3 * a + b] += J[k][a] * J[k][b];
            for (k = 0; k < 6; k++)
                g[a] += J[k][a] * r0[k];
        }
        tu_inv3(N, Ni);
        tu_mat3_vec(Ni, g, d);
        for (halve = 0; halve < 20; halve++) {
            memcpy(Xt, X, sizeof Xt);
            for (q = 0; q < 3; q++)
                Xt[col[q]] -= d[q];
            ct = reproj_cost(P, Xt, x);
            if (ct <= c)
                break;
            for (q = 0; q < 3; q++)
                d[q] *= 0.5;
        }
        if (!(ct <= c))
            break;
        memcpy(X, Xt, sizeof X);
        if (c - ct <= 1e-14 * c) {
            c = ct;
            break;
        }
        c = ct;
    }
    return c;
}

/* RMS of the 6n coordinate residuals (pixels) of the cameras with every point of c
 * triangulated optimally */
static double rms_optimal_points(const double P1[12], const double P2[12],
                                 const double P3[12], const corr *c)
{
    const double *const P[3] = {P1, P2, P3};
    double s = 0.0;
    size_t n;
    for (n = 0; n < c->np; n++) {
        const double *const x[3] = {c->x[0] + 3 * n, c->x[1] + 3 * n, c->x[2] + 3 * n};
        s += triangulate3(P, x);
    }
    return sqrt(s / (6.0 * (double)c->np));
}

static double dot_n(const double *a, const double *b, int n)
{
    double s = 0.0;
    int i;
    for (i = 0; i < n; i++)
        s += a[i] * b[i];
    return s;
}

/* What an ML tensor Te with its cameras P2, P3 and RMS must be on exact data c of the true
 * tensor T, from points (optimal_exact) or points and segments (optimal_segments_exact):
 * T to 1e-9 up to scale, RMS 0, P2 and P3 reproduce Te as a positive multiple, and the
 * algebraic tensor of c has Te's sign */
static void assert_exact_ml(const corr *c, const double T[27], const double Te[27],
                            const double P2[12], const double P3[12], double rms)
{
    double Tp[27], Ta[27];
    assert_up_to_scale(Te, T, 27, 1e-9);
    assert_true(rms >= 0.0 && rms < 1e-9);
    assert_int_equal(po_trifocal_from_projections(I34, P2, P3, Tp), PO_OK);
    assert_up_to_scale(Tp, Te, 27, 1e-12);
    assert_true(dot_n(Tp, Te, 27) > 0.0); /* a positive multiple */
    assert_int_equal(estimate(c, 1, Ta), PO_OK);
    assert_true(dot_n(Ta, Te, 27) > 0.0); /* the algebraic tensor's sign */
}
#endif

static po_status optimal(const corr *c, double T[27], double P2[12], double P3[12],
                         double *rms)
{
    return po_trifocal_optimal(c->np, c->x[0], c->x[1], c->x[2], T, P2, P3, rms);
}

#ifdef PORIENT_NO_MALLOC
/* the no-malloc build has no memory for the points: PO_EUNSUPPORTED (after the checks of
 * the arguments) */
static void optimal_exact(void **state)
{
    tu_rng r;
    scene s;
    double T[27];
    (void)state;
    tu_seed(&r, 581);
    make_scene(&r, 0, &s);
    make_corr(&r, &s, 20, 0, 0.0, &g_corr);
    assert_int_equal(optimal(&g_corr, T, NULL, NULL, NULL), PO_EUNSUPPORTED);
    assert_int_equal(po_trifocal_optimal(6, g_corr.x[0], g_corr.x[1], g_corr.x[2], T, NULL,
                                         NULL, NULL), PO_ETOOFEW);
}
#else
/* exact triplets (general and collinear centres, 7 to 300 points): the true tensor to
 * 1e-9 up to scale, RMS 0, and P2, P3 reproduce T */
static void optimal_exact(void **state)
{
    static const size_t ns[] = {7, 12, 50, 300};
    tu_rng r;
    int col, c;
    (void)state;
    tu_seed(&r, 581);
    for (col = 0; col < 2; col++)
        for (c = 0; c < 4; c++) {
            scene s;
            double T[27], Te[27], Tp[27], P2[12], P3[12], rms = -1.0;
            make_scene(&r, col, &s);
            true_tensor(&s, T);
            make_corr(&r, &s, ns[c], 0, 0.0, &g_corr);
            assert_int_equal(optimal(&g_corr, Te, P2, P3, &rms), PO_OK);
            assert_exact_ml(&g_corr, T, Te, P2, P3, rms);
            assert_near(sqrt(dot4(P2, P2) + dot4(P2 + 4, P2 + 4) + dot4(P2 + 8, P2 + 8)), 1.0,
                        1e-12);
            /* optional outputs */
            assert_int_equal(optimal(&g_corr, Tp, NULL, NULL, NULL), PO_OK);
            assert_vec_near(Tp, Te, 27, 0.0);
        }
}
#endif

/*
 * σ = 0.5 px, 50 and 300 points, general and collinear centres. Checked against quantities
 * computed another way: the cost is the minimum, so no lower than that of the algebraic
 * tensor's cameras or the TRUE cameras with the points triangulated optimally (the
 * independent Gauss–Newton triangulate3); the RMS is near its expectation
 * σ √((6n − (3n + 18)) / (6n)) (6n measurements; 3n + 33 unknowns less the 15 of the
 * projective gauge); the tensor transfers exact triplets better than the algebraic one.
 */
static void optimal_noisy(void **state)
{
#ifdef PORIENT_NO_MALLOC
    (void)state;
#else
    static const size_t ns[] = {50, 300};
    static corr test;
    tu_rng r;
    int col, c;
    (void)state;
    tu_seed(&r, 582);
    for (col = 0; col < 2; col++)
        for (c = 0; c < 2; c++) {
            const double sigma = 0.5;
            size_t n = ns[c];
            scene s;
            double T[27], Ta[27], Tm[27], P2[12], P3[12], Q2[12], Q3[12], Tp[27];
            double rms, ra, rt, expect, em, ea, eg, P1h[12], P2h[12], P3h[12], H[16], M[9];
            int i, j;
            make_scene(&r, col, &s);
            true_tensor(&s, T);
            make_corr(&r, &s, n, 0, sigma, &g_corr);
            make_corr(&r, &s, 200, 0, 0.0, &test);
            assert_int_equal(optimal(&g_corr, Tm, P2, P3, &rms), PO_OK);
            assert_int_equal(po_trifocal_from_projections(I34, P2, P3, Tp), PO_OK);
            assert_up_to_scale(Tp, Tm, 27, 1e-12);
            assert_int_equal(estimate(&g_corr, 1, Ta), PO_OK);
            assert_int_equal(po_trifocal_projections(Ta, Q2, Q3), PO_OK);
            ra = rms_optimal_points(I34, Q2, Q3, &g_corr);
            /* the true cameras, transformed so that P1 = [I | 0] (any frame will do) */
            memcpy(M, s.P[0], 3 * sizeof(double));
            memcpy(M + 3, s.P[0] + 4, 3 * sizeof(double));
            memcpy(M + 6, s.P[0] + 8, 3 * sizeof(double));
            {
                double Mi[9], p4[3] = {s.P[0][3], s.P[0][7], s.P[0][11]}, t[3];
                tu_inv3(M, Mi);
                tu_mat3_vec(Mi, p4, t);
                for (i = 0; i < 4; i++)
                    for (j = 0; j < 4; j++)
                        H[4 * i + j] = i < 3 ? (j < 3 ? Mi[3 * i + j] : -t[i])
                                             : (j < 3 ? 0.0 : 1.0);
            }
            for (i = 0; i < 3; i++)
                for (j = 0; j < 4; j++) {
                    int q;
                    P1h[4 * i + j] = P2h[4 * i + j] = P3h[4 * i + j] = 0.0;
                    for (q = 0; q < 4; q++) {
                        P1h[4 * i + j] += s.P[0][4 * i + q] * H[4 * q + j];
                        P2h[4 * i + j] += s.P[1][4 * i + q] * H[4 * q + j];
                        P3h[4 * i + j] += s.P[2][4 * i + q] * H[4 * q + j];
                    }
                }
            assert_vec_near(P1h, I34, 12, 1e-12);
            rt = rms_optimal_points(I34, P2h, P3h, &g_corr);
            expect = sigma * sqrt((double)(3 * n - 18) / (double)(6 * n));
            em = transfer_error(Tm, &test);
            ea = transfer_error(Ta, &test);
            eg = transfer_error(T, &test);
            print_message("ML, %zu points, σ = %.1f (%s centres): RMS %.4f px (expected %.4f; "
                          "algebraic cameras %.4f, true cameras %.4f); transfer of exact "
                          "triplets %.4f px (algebraic %.4f, true %.1e)\n", n, sigma,
                          col ? "collinear" : "general", rms, expect, ra, rt, em, ea, eg);
            /* the same cost evaluated independently */
            assert_true(rms <= ra);
            assert_true(rms <= rt);
            /* χ² with 3n − 18 dof: relative spread of the RMS ≈ 1/√(2(3n − 18)), 6 % and
             * 2.4 %; allow about three of them */
            assert_true(fabs(rms / expect - 1.0) < (n < 100 ? 0.2 : 0.08));
            /* a single sample may transfer worse than the algebraic tensor (measured
             * 0.237 against 0.209 px in the first case): see optimal_transfer */
            assert_true(em <= 1.35 * ea);
            assert_true(eg < 1e-6);
        }
#endif
}

/*
 * Point transfer of the ML tensor against the algebraic one, exact test triplets, σ = 0.5
 * px, 50 points, over NTRIAL scenes per kind of centres: the ML tensor is better on
 * average (it is the efficient estimate), not in every sample. Measured here: mean 0.382
 * against 0.457 px (general centres), 0.469 against 0.517 (collinear), better in 7 of the
 * 10 each, the worst ratios 1.17 and 1.14; in numpy runs of 20 similar scenes the median
 * ratio was 0.93–0.94, single samples up to 1.27.
 */
#define NTRIAL 10

static void optimal_transfer(void **state)
{
#ifdef PORIENT_NO_MALLOC
    (void)state;
#else
    static corr test;
    tu_rng r;
    int col, t;
    (void)state;
    tu_seed(&r, 584);
    for (col = 0; col < 2; col++) {
        double sm = 0.0, sa = 0.0, worst = 0.0;
        int better = 0;
        for (t = 0; t < NTRIAL; t++) {
            scene s;
            double Tm[27], Ta[27], em, ea;
            make_scene(&r, col, &s);
            make_corr(&r, &s, 50, 0, 0.5, &g_corr);
            make_corr(&r, &s, 200, 0, 0.0, &test);
            assert_int_equal(optimal(&g_corr, Tm, NULL, NULL, NULL), PO_OK);
            assert_int_equal(estimate(&g_corr, 1, Ta), PO_OK);
            em = transfer_error(Tm, &test);
            ea = transfer_error(Ta, &test);
            sm += em;
            sa += ea;
            better += em <= ea;
            worst = fmax(worst, em / ea);
        }
        print_message("ML, %d scenes of 50 points, σ = 0.5 (%s centres): mean transfer of "
                      "exact triplets %.4f px (algebraic %.4f), better in %d, worst ratio "
                      "%.3f\n", NTRIAL, col ? "collinear" : "general", sm / NTRIAL,
                      sa / NTRIAL, better, worst);
        assert_true(sm <= sa);
        assert_true(better >= NTRIAL / 2);
        assert_true(worst <= 1.35);
    }
#endif
}

static void optimal_bad_input(void **state)
{
    tu_rng r;
    scene s;
    double T[27], P2[12], P3[12], rms = 7.0, X[4 * 20], keep;
    size_t i;
    int k;
    (void)state;
    tu_seed(&r, 583);
    make_scene(&r, 0, &s);
    make_corr(&r, &s, 20, 0, 0.3, &g_corr);
    for (i = 0; i < 27; i++)
        T[i] = 9.0;
    P2[0] = P3[0] = 9.0;
    assert_int_equal(po_trifocal_optimal(20, NULL, g_corr.x[1], g_corr.x[2], T, P2, P3,
                                         &rms), PO_EINVAL);
    assert_int_equal(po_trifocal_optimal(20, g_corr.x[0], NULL, g_corr.x[2], T, P2, P3,
                                         &rms), PO_EINVAL);
    assert_int_equal(po_trifocal_optimal(20, g_corr.x[0], g_corr.x[1], NULL, T, P2, P3,
                                         &rms), PO_EINVAL);
    assert_int_equal(po_trifocal_optimal(20, g_corr.x[0], g_corr.x[1], g_corr.x[2], NULL, P2,
                                         P3, &rms), PO_EINVAL);
    assert_int_equal(po_trifocal_optimal(6, g_corr.x[0], g_corr.x[1], g_corr.x[2], T, P2, P3,
                                         &rms), PO_ETOOFEW);
    assert_int_equal(po_trifocal_optimal(0, NULL, NULL, NULL, T, P2, P3, &rms), PO_EINVAL);
    keep = g_corr.x[1][7];
    g_corr.x[1][7] = NAN;
    assert_int_equal(optimal(&g_corr, T, P2, P3, &rms), PO_ENONFINITE);
    g_corr.x[1][7] = INFINITY;
    assert_int_equal(optimal(&g_corr, T, P2, P3, &rms), PO_ENONFINITE);
    g_corr.x[1][7] = keep;
    keep = g_corr.x[2][3 * 5 + 2];
    g_corr.x[2][3 * 5 + 2] = 0.0; /* a point at infinity */
    assert_int_equal(optimal(&g_corr, T, P2, P3, &rms), PO_EDEGENERATE);
    g_corr.x[2][3 * 5 + 2] = keep;
    /* all points identical */
    for (k = 0; k < 3; k++)
        for (i = 1; i < 20; i++)
            memcpy(g_corr.x[k] + 3 * i, g_corr.x[k], 3 * sizeof(double));
    assert_int_equal(optimal(&g_corr, T, P2, P3, &rms), DEGENERATE_OR_UNSUPPORTED);
    /* all 3D points on one line (collinear images), and on one plane */
    for (i = 0; i < 20; i++) {
        double t = tu_uniform(&r, -2.0, 2.0);
        X[4 * i] = t;
        X[4 * i + 1] = 0.5 * t;
        X[4 * i + 2] = 10.0 + 0.3 * t;
        X[4 * i + 3] = 1.0;
    }
    for (k = 0; k < 3; k++)
        for (i = 0; i < 20; i++)
            project(s.P[k], X + 4 * i, g_corr.x[k] + 3 * i);
    assert_int_equal(optimal(&g_corr, T, P2, P3, &rms), DEGENERATE_OR_UNSUPPORTED);
    for (i = 0; i < 20; i++) {
        X[4 * i] = tu_uniform(&r, -2.0, 2.0);
        X[4 * i + 1] = tu_uniform(&r, -2.0, 2.0);
        X[4 * i + 2] = 10.0 + 0.2 * X[4 * i] - 0.1 * X[4 * i + 1];
    }
    for (k = 0; k < 3; k++)
        for (i = 0; i < 20; i++)
            project(s.P[k], X + 4 * i, g_corr.x[k] + 3 * i);
    assert_int_equal(optimal(&g_corr, T, P2, P3, &rms), DEGENERATE_OR_UNSUPPORTED);
    /* outputs untouched on error */
    for (i = 0; i < 27; i++)
        assert_near(T[i], 9.0, 0.0);
    assert_near(P2[0], 9.0, 0.0);
    assert_near(P3[0], 9.0, 0.0);
    assert_near(rms, 7.0, 0.0);
}

static vgg g_vgg;

/*
 * The ML tensor of the VGG triplets (views 0–2, all point triplets) against a maximum-
 * likelihood bundle computed independently: numpy, three projective cameras (the first
 * fixed) and the points, dense Levenberg–Marquardt with central-difference Jacobians,
 * started from the GIVEN cameras and 3D points (not from an algebraic tensor). Its tensors
 * (unit norm) and median transfer errors: Model House point 0.482 px, line 0.377 px;
 * Corridor 0.334, 0.164. Same minimum: the tensors agree to ~2e-7 (scale-free), the medians
 * to 1e-6 relative. The bounds: within 10 % of the given cameras' (0.476 / 0.346,
 * 0.347 / 0.177).
 */
static const double T_ml_house[27] = {
    -5.118122408368e-02, -4.720917501239e-03, -2.023081980374e-05, 2.354230748023e-03,
    1.446543612390e-06,  -1.198906786272e-06, 2.982980830037e-05,  1.223302746475e-06,
    -3.295324601093e-09, 3.371185342912e-06,  6.310810245766e-02,  1.983653890216e-06,
    -1.116327279831e-01, -2.287924859772e-03, 1.252618707180e-05,  -1.778364489243e-06,
    -1.523109437444e-07, 1.959057632765e-10,  9.784329642475e-01,  4.903522013268e-02,
    7.468910544325e-02,  -2.456329479298e-02, -6.790894173140e-04, 2.702328986096e-03,
    -1.222816696905e-01, -5.001127035107e-03, 1.354833546071e-05};

static const double T_ml_corridor[27] = {
    -6.835046781311e-02, -1.121377459826e-01, -6.125855850424e-04, 6.037274807616e-02,
    -3.689662971254e-04, -4.018720238404e-06, 3.346529839219e-04,  1.367533938320e-06,
    -3.564271519654e-09, 1.741193761079e-04,  8.769687580392e-02,  1.827699622923e-06,
    -1.556506822017e-01, -5.107899345499e-02, -6.116019056620e-04, -8.858843642908e-07,
    3.357813861299e-04,  9.041614476524e-10,  6.226281121385e-01,  -1.757264134863e-01,
    8.675145990243e-02,  6.894767442223e-01,  5.872103618740e-02,  6.196706016875e-02,
    -1.522269239189e-01, -1.125596111162e-01, -2.750710045457e-04};

static po_status optimal_seg(const vgg *g, double T[27], double P2[12], double P3[12],
                             double *rms);

/* the ML tensor of a VGG triplet's points (segments = 0) or points and segments against
 * the numpy bundle's tensor Tref and its median point / line transfer e_ref, l_ref */
static void vgg_optimal(const char *set, const char *prefix, int nviews, int segments,
                        const double Tref[27], double e_ref, double l_ref)
{
    double Tg[27], Tm[27], P2[12], P3[12], rms, eg, lg, em, lm, dist;
    po_status st;
    load_vgg(set, prefix, nviews, &g_vgg);
    assert_int_equal(po_trifocal_from_projections(g_vgg.P[0], g_vgg.P[1], g_vgg.P[2], Tg),
                     PO_OK);
    st = segments ? optimal_seg(&g_vgg, Tm, P2, P3, &rms) : optimal(&g_vgg.c, Tm, P2, P3, &rms);
#ifdef PORIENT_NO_MALLOC
    assert_int_equal(st, PO_EUNSUPPORTED);
    (void)Tref; (void)e_ref; (void)l_ref; (void)eg; (void)lg; (void)em; (void)lm; (void)dist;
#else
    assert_int_equal(st, PO_OK);
    eg = transfer_error(Tg, &g_vgg.c);
    lg = line_transfer_error(Tg, &g_vgg);
    em = transfer_error(Tm, &g_vgg.c);
    lm = line_transfer_error(Tm, &g_vgg);
    dist = tu_scale_free_dist(Tm, Tref, 27);
    print_message("%s: ML tensor of %zu points + %zu segments: RMS %.4f px, median point "
                  "transfer %.4f px (given cameras %.4f, numpy bundle %.4f), line %.4f (given "
                  "%.4f, numpy %.4f); distance to the numpy tensor %.1e\n", set, g_vgg.c.np,
                  segments ? g_vgg.c.nl : 0, rms, em, eg, e_ref, lm, lg, l_ref, dist);
    assert_true(dist < 1e-5);
    assert_true(fabs(em / e_ref - 1.0) < 0.01);
    assert_true(fabs(lm / l_ref - 1.0) < 0.01);
    assert_true(em <= 1.1 * eg);
    assert_true(lm <= 1.1 * lg);
#endif
}

static void vgg_model_house_optimal(void **state)
{
    (void)state;
    vgg_optimal("model_house", "house", 10, 0, T_ml_house, 0.482, 0.377);
}

static void vgg_corridor_optimal(void **state)
{
    (void)state;
    vgg_optimal("corridor", "bt", 11, 0, T_ml_corridor, 0.334, 0.164);
}

/* the same over NCHOICE seeded random choices of ten points. Measured: median ratio 0.891 to
 * the points alone, 19 of the 20 better (≤ 0.98), one 1.25 times worse (there the weighted
 * points alone give 0.49: the ten leave a weak direction of the tensor, which any weight of
 * the lines decides). Before (lines' segment position ignored, weights capped at 0.1 σ,
 * factor from variance components) 20 other random choices ranged from 0.27 to 2.2.
 * The lines hold more than a linear estimate can use: a maximum-likelihood bundle (numpy,
 * the ten points and the 69 segments) is 0.30–0.89 times the bundle of the ten alone on
 * these 20 choices, median 0.63, and a linear estimate whitened with the segments' end
 * points known still ranges up to 1.2–1.9 (tests/data/vgg/README.md). */
#define NCHOICE 20

static void vgg_corridor_random_ten_points_and_lines(void **state)
{
    static double x[3][3 * 10];
    double ratio[NCHOICE], worst = 0.0, med;
    tu_rng r;
    int c, nworse = 0;
    (void)state;
    load_vgg("corridor", "bt", 11, &g_vgg);
    tu_seed(&r, 1705);
    for (c = 0; c < NCHOICE; c++) {
        size_t pick[10];
        double Tp[27], Tm[27];
        pick_ten(&r, &g_vgg.c, pick, x);
        assert_int_equal(po_trifocal_linear(10, x[0], x[1], x[2], 0, NULL, NULL, NULL, Tp),
                         PO_OK);
        assert_int_equal(po_trifocal_linear(10, x[0], x[1], x[2], g_vgg.c.nl, g_vgg.c.l[0],
                                            g_vgg.c.l[1], g_vgg.c.l[2], Tm), PO_OK);
        ratio[c] = transfer_error(Tm, &g_vgg.c) / transfer_error(Tp, &g_vgg.c);
        if (ratio[c] > worst)
            worst = ratio[c];
        nworse += ratio[c] > 1.0;
    }
    med = tu_median(ratio, NCHOICE);
    print_message("corridor, 20 random choices of 10 points + 69 lines: transfer ratio to the "
                  "points alone median %.3f, worst %.3f\n", med, worst);
    assert_true(med <= 0.9);
    assert_true(nworse <= 1);
    assert_true(worst <= 1.3);
}

/* np points and nseg segments of the scene in g (g->P the true cameras): each segment's 3D
 * end points Y, Z, its end points in image k those of a different piece of the line
 * Y + t (Z − Y) (t ∈ [−0.2, 0.4] and [0.6, 1.2]), pixel noise sigma on the points and
 * the end points; returns the squared residuals (pixels²) at the TRUE cameras, points
 * and lines (the noise) */
static double make_segments(tu_rng *r, const scene *s, size_t np, size_t nseg, double sigma,
                            vgg *g)
{
    static double X[4 * MAXC], Y[4 * MAXC], Z[4 * MAXC];
    double cost = 0.0;
    size_t n;
    int k, e, q;
    memcpy(g->P, s->P, sizeof g->P);
    g->c.np = np;
    g->c.nl = nseg;
    random_points(r, np, X);
    random_points(r, nseg, Y);
    random_points(r, nseg, Z);
    for (k = 0; k < 3; k++) {
        for (n = 0; n < np; n++) {
            double *x = g->c.x[k] + 3 * n, dx = sigma * tu_gauss(r), dy = sigma * tu_gauss(r);
            project(s->P[k], X + 4 * n, x);
            x[0] += dx;
            x[1] += dy;
            cost += dx * dx + dy * dy;
        }
        for (n = 0; n < nseg; n++) {
            double ya[3], zb[3], lt[3], h, *sg = g->seg[k] + 4 * n;
            project(s->P[k], Y + 4 * n, ya);
            project(s->P[k], Z + 4 * n, zb);
            cross(ya, zb, lt);
            h = hypot(lt[0], lt[1]);
            for (e = 0; e < 2; e++) {
                double t = e ? tu_uniform(r, 0.6, 1.2) : tu_uniform(r, -0.2, 0.4), W[4], w[3], d;
                for (q = 0; q < 4; q++)
                    W[q] = Y[4 * n + q] + t * (Z[4 * n + q] - Y[4 * n + q]);
                project(s->P[k], W, w);
                sg[2 * e] = w[0] + sigma * tu_gauss(r);
                sg[2 * e + 1] = w[1] + sigma * tu_gauss(r);
                d = (lt[0] * sg[2 * e] + lt[1] * sg[2 * e + 1] + lt[2]) / h;
                cost += d * d;
            }
            {
                double a[3] = {sg[0], sg[1], 1.0}, b[3] = {sg[2], sg[3], 1.0};
                cross(a, b, g->c.l[k] + 3 * n);
            }
        }
    }
    return cost;
}

static po_status optimal_seg(const vgg *g, double T[27], double P2[12], double P3[12],
                             double *rms)
{
    const double *x[3], *sg[3];
    int k;
    for (k = 0; k < 3; k++) {
        x[k] = g->c.np ? g->c.x[k] : NULL;
        sg[k] = g->c.nl ? g->seg[k] : NULL;
    }
    return po_trifocal_optimal_segments(g->c.np, x[0], x[1], x[2], g->c.nl, sg[0], sg[1],
                                        sg[2], T, P2, P3, rms);
}

static vgg g_seg;

/* exact points and segments (general and collinear centres; segments alone; the minimal
 * counts 7 points, 13 segments, 4 + 5): the true tensor to 1e-9 up to scale, RMS 0, P2, P3
 * reproduce T; without segments the result of po_trifocal_optimal */
static void optimal_segments_exact(void **state)
{
    static const size_t cases[][2] = {{20, 10}, {7, 0}, {0, 13}, {4, 5}, {0, 40}, {50, 50}};
    tu_rng r;
    int col, c;
    (void)state;
    tu_seed(&r, 591);
    for (col = 0; col < 2; col++)
        for (c = 0; c < (int)(sizeof cases / sizeof cases[0]); c++) {
            scene s;
            double T[27], Te[27], Tp[27], P2[12], P3[12], rms = -1.0;
            make_scene(&r, col, &s);
            true_tensor(&s, T);
            make_segments(&r, &s, cases[c][0], cases[c][1], 0.0, &g_seg);
#ifdef PORIENT_NO_MALLOC
            assert_int_equal(optimal_seg(&g_seg, Te, P2, P3, &rms), PO_EUNSUPPORTED);
            (void)Tp;
#else
            assert_int_equal(optimal_seg(&g_seg, Te, P2, P3, &rms), PO_OK);
            assert_exact_ml(&g_seg.c, T, Te, P2, P3, rms);
            if (cases[c][1] == 0) {
                assert_int_equal(optimal(&g_seg.c, Tp, NULL, NULL, NULL), PO_OK);
                assert_vec_near(Tp, Te, 27, 0.0);
            }
            assert_int_equal(optimal_seg(&g_seg, Tp, NULL, NULL, NULL), PO_OK);
            assert_vec_near(Tp, Te, 27, 0.0);
#endif
        }
}

/*
 * σ = 0.5 px on points and end points, 10 points + 20 segments, NTRIAL scenes per kind of
 * centres. The cost is no higher than at the TRUE cameras, points and lines (the noise
 * itself), the RMS near its expectation σ √((3n + 2m − 18) / (6n + 6m)) (6n + 6m
 * observations, 3n + 4m + 18 essential unknowns), and the segments improve the point
 * transfer (exact test triplets) of the ML tensor of the ten points alone on average.
 * Measured: RMS / expected 1.021 (general centres), 0.964 (collinear) on average; mean
 * transfer 0.755 px against 1.446 for the points alone, better in 10 of 10, worst ratio
 * 0.734 (general); 1.195 against 2.655, better in 9, worst 1.034 (collinear).
 */
static void optimal_segments_noisy(void **state)
{
#ifdef PORIENT_NO_MALLOC
    (void)state;
#else
    static corr test;
    tu_rng r;
    int col, t;
    (void)state;
    tu_seed(&r, 592);
    for (col = 0; col < 2; col++) {
        double sm = 0.0, sp = 0.0, sr = 0.0, worst = 0.0;
        int better = 0;
        for (t = 0; t < NTRIAL; t++) {
            const size_t n = 10, m = 20;
            scene s;
            double Tm[27], Tp[27], rms, em, ep, truth, expect;
            make_scene(&r, col, &s);
            truth = make_segments(&r, &s, n, m, 0.5, &g_seg);
            make_corr(&r, &s, 200, 0, 0.0, &test);
            assert_int_equal(optimal_seg(&g_seg, Tm, NULL, NULL, &rms), PO_OK);
            assert_int_equal(optimal(&g_seg.c, Tp, NULL, NULL, NULL), PO_OK);
            assert_true(sq_(rms) * 6.0 * (double)(n + m) <= truth);
            expect = 0.5 * sqrt((double)(3 * n + 2 * m - 18) / (double)(6 * (n + m)));
            sr += rms / expect;
            em = transfer_error(Tm, &test);
            ep = transfer_error(Tp, &test);
            sm += em;
            sp += ep;
            better += em <= ep;
            worst = fmax(worst, em / ep);
        }
        print_message("ML with segments, %d scenes of 10 points + 20 segments, σ = 0.5 (%s "
                      "centres): mean RMS / expected %.3f; mean transfer of exact triplets "
                      "%.4f px (ML of the points alone %.4f), better in %d, worst ratio %.3f\n",
                      NTRIAL, col ? "collinear" : "general", sr / NTRIAL, sm / NTRIAL,
                      sp / NTRIAL, better, worst);
        /* 52 degrees of freedom: relative spread of one RMS ≈ 10 %, of the mean ≈ 3 % */
        assert_true(fabs(sr / NTRIAL - 1.0) < 0.12);
        assert_true(sm <= 0.7 * sp);
        assert_true(better >= NTRIAL - 2);
        assert_true(worst <= 1.2);
    }
#endif
}

static void optimal_segments_bad_input(void **state)
{
    tu_rng r;
    scene s;
    double T[27], P2[12], P3[12], rms = 7.0, keep, *x[3], *sg[3];
    size_t i;
    int k;
    (void)state;
    tu_seed(&r, 593);
    make_scene(&r, 0, &s);
    make_segments(&r, &s, 10, 10, 0.3, &g_seg);
    for (i = 0; i < 27; i++)
        T[i] = 9.0;
    P2[0] = P3[0] = 9.0;
    for (k = 0; k < 3; k++) {
        x[k] = g_seg.c.x[k];
        sg[k] = g_seg.seg[k];
    }
    /* NULL with a nonzero count (NULL with a zero count is fine, see the exact test) */
    for (k = 0; k < 3; k++) {
        double *keepx = x[k], *keeps = sg[k];
        x[k] = NULL;
        assert_int_equal(po_trifocal_optimal_segments(10, x[0], x[1], x[2], 10, sg[0], sg[1],
                                                      sg[2], T, P2, P3, &rms), PO_EINVAL);
        x[k] = keepx;
        sg[k] = NULL;
        assert_int_equal(po_trifocal_optimal_segments(10, x[0], x[1], x[2], 10, sg[0], sg[1],
                                                      sg[2], T, P2, P3, &rms), PO_EINVAL);
        sg[k] = keeps;
    }
    assert_int_equal(po_trifocal_optimal_segments(10, x[0], x[1], x[2], 10, sg[0], sg[1],
                                                  sg[2], NULL, P2, P3, &rms), PO_EINVAL);
    /* too few: 4·6 + 2·0, 4·0 + 2·12, 4·4 + 2·4 < 26 */
    assert_int_equal(po_trifocal_optimal_segments(6, x[0], x[1], x[2], 0, NULL, NULL, NULL, T,
                                                  P2, P3, &rms), PO_ETOOFEW);
    assert_int_equal(po_trifocal_optimal_segments(0, NULL, NULL, NULL, 12, sg[0], sg[1], sg[2],
                                                  T, P2, P3, &rms), PO_ETOOFEW);
    assert_int_equal(po_trifocal_optimal_segments(4, x[0], x[1], x[2], 4, sg[0], sg[1], sg[2],
                                                  T, P2, P3, &rms), PO_ETOOFEW);
    assert_int_equal(po_trifocal_optimal_segments(0, NULL, NULL, NULL, 0, NULL, NULL, NULL, T,
                                                  P2, P3, &rms), PO_ETOOFEW);
    /* NaN / Inf in a point and in an end point */
    keep = g_seg.c.x[1][4];
    g_seg.c.x[1][4] = NAN;
    assert_int_equal(optimal_seg(&g_seg, T, P2, P3, &rms), PO_ENONFINITE);
    g_seg.c.x[1][4] = keep;
    keep = g_seg.seg[2][4 * 3 + 1];
    g_seg.seg[2][4 * 3 + 1] = INFINITY;
    assert_int_equal(optimal_seg(&g_seg, T, P2, P3, &rms), PO_ENONFINITE);
    g_seg.seg[2][4 * 3 + 1] = NAN;
    assert_int_equal(optimal_seg(&g_seg, T, P2, P3, &rms), PO_ENONFINITE);
    g_seg.seg[2][4 * 3 + 1] = keep;
    /* a point at infinity, a segment of zero length */
    keep = g_seg.c.x[0][3 * 2 + 2];
    g_seg.c.x[0][3 * 2 + 2] = 0.0;
    assert_int_equal(optimal_seg(&g_seg, T, P2, P3, &rms), PO_EDEGENERATE);
    g_seg.c.x[0][3 * 2 + 2] = keep;
    {
        double ks[2];
        memcpy(ks, g_seg.seg[1] + 4 * 7 + 2, sizeof ks);
        memcpy(g_seg.seg[1] + 4 * 7 + 2, g_seg.seg[1] + 4 * 7, sizeof ks);
        assert_int_equal(optimal_seg(&g_seg, T, P2, P3, &rms), PO_EDEGENERATE);
        memcpy(g_seg.seg[1] + 4 * 7 + 2, ks, sizeof ks);
    }
    /* degenerate: every segment the same (one 3D line), no points: the algebraic start or
     * the conditioning fails */
    for (k = 0; k < 3; k++)
        for (i = 1; i < 13; i++)
            memcpy(g_seg.seg[k] + 4 * i, g_seg.seg[k], 4 * sizeof(double));
    assert_int_equal(po_trifocal_optimal_segments(0, NULL, NULL, NULL, 13, sg[0], sg[1], sg[2],
                                                  T, P2, P3, &rms), DEGENERATE_OR_UNSUPPORTED);
    /* all points and end points of an image identical: no conditioning */
    make_segments(&r, &s, 10, 10, 0.3, &g_seg);
    for (i = 0; i < 10; i++) {
        memcpy(g_seg.c.x[2] + 3 * i, g_seg.c.x[2], 3 * sizeof(double));
    }
    assert_int_equal(po_trifocal_optimal_segments(10, x[0], x[1], x[2], 0, NULL, NULL, NULL,
                                                  T, P2, P3, &rms), DEGENERATE_OR_UNSUPPORTED);
    /* outputs untouched on error */
    for (i = 0; i < 27; i++)
        assert_near(T[i], 9.0, 0.0);
    assert_near(P2[0], 9.0, 0.0);
    assert_near(P3[0], 9.0, 0.0);
    assert_near(rms, 7.0, 0.0);
}

/*
 * The VGG triplets (views 0–2) with all their point AND segment triplets against the
 * independent numpy bundle of tests/data/vgg/README.md (dense LM, numerical Jacobians,
 * each line two 3D points, started from the given cameras and 3D points and lines), its
 * tensors (unit norm) and median transfers: Model House point 0.4795 px, line 0.3583 px
 * (points alone 0.482, 0.377; given cameras 0.476, 0.346); Corridor 0.3319, 0.1621
 * (points alone 0.334, 0.164; given 0.347, 0.177). The same minimum: measured distance of
 * the tensors 1.8e-7 and 2.2e-8, the medians equal to 1e-6 relative.
 */
static const double T_mlseg_house[27] = {
    -5.146797209907e-02, -4.739616435137e-03, -2.037379914274e-05, 2.359911059374e-03,
    2.116852145929e-06,  -1.195859927994e-06, 3.008838453208e-05,  1.230154534152e-06,
    -3.338327363217e-09, -1.217973844022e-06, 6.359965104599e-02,  2.000045518791e-06,
    -1.124030792576e-01, -2.317247781808e-03, 1.263574225073e-05,  -1.800703725190e-06,
    -1.341976014917e-07, 1.993727557720e-10,  9.780314587955e-01,  4.739609716397e-02,
    7.526875595453e-02,  -3.136470251907e-02, -1.012451634838e-03, 2.692598915362e-03,
    -1.231409861097e-01, -5.024273944105e-03, 1.369270369300e-05};

static const double T_mlseg_corridor[27] = {
    -6.858992704530e-02, -1.123620508348e-01, -6.138320167970e-04, 6.040422521242e-02,
    -3.675560235400e-04, -4.011897142688e-06, 3.348995206671e-04,  1.371037039441e-06,
    -3.551750671672e-09, 1.919612342080e-04,  8.775636768851e-02,  1.900223300996e-06,
    -1.559114926284e-01, -5.125568812045e-02, -6.127413394104e-04, -8.587426290909e-07,
    3.360381402880e-04,  1.019470104366e-09,  6.229978237807e-01,  -1.752968164003e-01,
    8.680034510390e-02,  6.890198206413e-01,  5.856149352015e-02,  6.199463883720e-02,
    -1.524975495302e-01, -1.127715149021e-01, -2.760114149938e-04};

static void vgg_model_house_optimal_segments(void **state)
{
    (void)state;
    vgg_optimal("model_house", "house", 10, 1, T_mlseg_house, 0.4795, 0.3583);
}

static void vgg_corridor_optimal_segments(void **state)
{
    (void)state;
    vgg_optimal("corridor", "bt", 11, 1, T_mlseg_corridor, 0.3319, 0.1621);
}

/*
 * Corridor 0–2, the NCHOICE seeded choices of ten points of
 * vgg_corridor_random_ten_points_and_lines and all 69 segments: the ML tensor with the
 * segments against the ML tensor of the ten points alone (median point transfer over all
 * 409 triplets). Measured: ratio median 0.778, better in all 20, worst 0.970. From the
 * algebraic start alone it was median 0.785, 17 better, worst 1.216: choice 8 ended in a
 * local minimum, cost 3.42 px² (transfer 0.919 px), where a bundle started from the ML
 * tensor of the points (the second start) or (numpy) from the GIVEN cameras and 3D points
 * and lines reaches 2.35 (0.347 px). The numpy bundle from the given cameras has median
 * 0.63 on these choices, partly because its ML of ten points alone is another minimum
 * too: choice 12 ends here at a LOWER cost than numpy's (0.110 against 0.216 px²) but
 * transfers at 2.37 px (numpy 0.81) — ten points leave the minimum ill-defined.
 */
static void vgg_corridor_random_ten_points_optimal_segments(void **state)
{
#ifdef PORIENT_NO_MALLOC
    (void)state;
#else
    static double x[3][3 * 10];
    double ratio[NCHOICE], worst = 0.0, med;
    tu_rng r;
    int c, nbetter = 0;
    (void)state;
    load_vgg("corridor", "bt", 11, &g_vgg);
    tu_seed(&r, 1705);
    for (c = 0; c < NCHOICE; c++) {
        size_t pick[10];
        double Tp[27], Tm[27];
        pick_ten(&r, &g_vgg.c, pick, x);
        assert_int_equal(po_trifocal_optimal(10, x[0], x[1], x[2], Tp, NULL, NULL, NULL),
                         PO_OK);
        assert_int_equal(po_trifocal_optimal_segments(10, x[0], x[1], x[2], g_vgg.c.nl,
                                                      g_vgg.seg[0], g_vgg.seg[1],
                                                      g_vgg.seg[2], Tm, NULL, NULL, NULL),
                         PO_OK);
        ratio[c] = transfer_error(Tm, &g_vgg.c) / transfer_error(Tp, &g_vgg.c);
        worst = fmax(worst, ratio[c]);
        nbetter += ratio[c] < 1.0;
    }
    med = tu_median(ratio, NCHOICE);
    print_message("corridor, 20 random choices of 10 points + 69 segments, ML: transfer ratio "
                  "to the ML of the points alone median %.3f, better in %d, worst %.3f\n", med,
                  nbetter, worst);
    assert_true(med <= 0.85);
    assert_true(nbetter >= 18);
    assert_true(worst <= 1.1);
#endif
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(optimal_exact),
        cmocka_unit_test(optimal_noisy),
        cmocka_unit_test(optimal_transfer),
        cmocka_unit_test(optimal_bad_input),
        cmocka_unit_test(vgg_model_house_optimal),
        cmocka_unit_test(vgg_corridor_optimal),
        cmocka_unit_test(vgg_corridor_random_ten_points_and_lines),
        cmocka_unit_test(optimal_segments_exact),
        cmocka_unit_test(optimal_segments_noisy),
        cmocka_unit_test(optimal_segments_bad_input),
        cmocka_unit_test(vgg_model_house_optimal_segments),
        cmocka_unit_test(vgg_corridor_optimal_segments),
        cmocka_unit_test(vgg_corridor_random_ten_points_optimal_segments),
    };
    return cmocka_run_group_tests_name("three_images_optimal", tests, NULL, NULL);
}
