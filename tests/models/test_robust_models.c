/*
 * The skeleton of the built-in models (src/models/robust_models.c): repeated points in
 * samples, many-to-one matches set aside, the po_refine_* entry points, refits with one
 * observation far from the others.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "porient.h"
#include "testutil.h"
#include "models_fixtures.h"

/*
 * Many-to-one matches (issue 12, §3): 60 true correspondences (σ = 0.5 px), 100 points of
 * one image all matched to ONE point of the other (the point of the true match 0, as a
 * matcher without a ratio test does on repeated texture) and 40 uniform outliers. An F whose
 * epipole is that point explains all 100 trivially (x1ᵀ F q = 0 for F q = 0), more than the
 * 60 true matches; the estimators must return the geometry of the true ones: true-inlier
 * Sampson RMS (transfer RMS for T) below twice the all-inlier estimate's, and the epipoles
 * (for T: the transfers) away from the repeated point. `view` is the image of the repeated
 * point (0 or 1; 2 for the third view of T).
 */
static void make_many_to_one(tu_rng *r, scene *s, size_t view)
{
    size_t i;
    make_scene(r, s, 200, 60, 0, 0.5);
    for (i = 60; i < 160; i++)
        memcpy(s->x[view] + 3 * i, s->x[view], 3 * sizeof(double));
}

/* how many of the 100 repeated matches a mask marks */
static size_t many_to_one_marked(const unsigned char *mask)
{
    size_t i, k = 0;
    for (i = 60; i < 160; i++)
        k += mask[i] != 0;
    return k;
}

/* distance in pixels of the homogeneous point e from the Euclidean point of x (∞ for an
 * e at infinity) */
static double dist_h(const double e[3], const double x[3])
{
    double dx, dy;
    if (e[2] == 0.0)
        return HUGE_VAL;
    dx = e[0] / e[2] - x[0] / x[2];
    dy = e[1] / e[2] - x[1] / x[2];
    return sqrt(dx * dx + dy * dy);
}

/* kind 0: F, 1: E; returns the number of scenes (of 10) with a wrong result */
static size_t many_to_one_two_views(int kind, size_t view)
{
    static scene s;
    size_t seed, wrong = 0;
    for (seed = 0; seed < 10; seed++) {
        double F[9], Fall[9], E[9], Ki[9], e[2][3], rms, rms_all, de, q[200];
        unsigned char mask[200];
        size_t marked, cnt, i, k = 0;
        po_robust_options opt;
        po_robust_info info;
        tu_rng r;
        tu_seed(&r, 1700 + 10 * view + seed);
        make_many_to_one(&r, &s, view);
        po_robust_options_init(&opt);
        if (seed % 2) { /* PROSAC on half of the scenes: the qualities of the kept matches */
            make_quality(&r, 200, 60, q);
            opt.quality = q;
        }
        info.size = sizeof info;
        opt.info = &info;
        if (kind == 0) {
            assert_int_equal(po_ransac_fundamental(200, s.x[0], s.x[1], &opt, F, mask, &cnt),
                             PO_OK);
            assert_int_equal(po_fundamental_8pt(60, s.x[0], s.x[1], Fall), PO_OK);
        } else {
            invK(s.K, Ki);
            assert_int_equal(po_ransac_essential(200, s.x[0], s.x[1], s.K, s.K, &opt, E, mask,
                                                 &cnt), PO_OK);
            f_of_e(Ki, E, F);
            assert_int_equal(po_ransac_essential(60, s.x[0], s.x[1], s.K, s.K, NULL, E, NULL,
                                                 NULL), PO_OK);
            f_of_e(Ki, E, Fall);
        }
        for (i = 0; i < 200; i++) /* the marks over all matches, the statistics with them */
            k += mask[i] != 0;
        assert_int_equal(k, cnt);
        assert_int_equal(info.n_inliers, cnt);
        rms = tu_sampson_rms(F, 60, s.x[0], s.x[1]);
        rms_all = tu_sampson_rms(Fall, 60, s.x[0], s.x[1]);
        assert_int_equal(po_epipoles_from_fundamental(F, e[0], e[1]), PO_OK);
        de = dist_h(e[view], s.x[view]);
        marked = many_to_one_marked(mask);
        if (!(rms < 2.0 * rms_all) || !(de > 50.0) || marked >= 10) {
            print_message("%s, repeated point in image %zu, scene %zu: true-inlier Sampson "
                          "RMS %.3f px (all-inlier %.3f), epipole %.1f px from it, %zu of the "
                          "repeated matches marked\n",
                          kind ? "E" : "F", view + 1, seed, rms, rms_all, de, marked);
            wrong++;
        }
    }
    return wrong;
}

/* object point 1 moved next to object point 0, so that its image in `view` lies `dist`
 * pixels from point 0's there; all views reprojected (exact) */
static void place_near(scene *s, size_t view, double dist)
{
    double dir[3] = {0.3, -0.5, 0.8}, step = 0.01;
    size_t v, it, i;
    for (it = 0; it < 8; it++) { /* secant on the (nearly linear) image distance */
        double d;
        for (i = 0; i < 3; i++)
            s->X[4 + i] = s->X[i] + step * dir[i];
        s->X[7] = 1.0;
        for (v = 0; v < 3; v++)
            tu_project(s->P[v], 2, s->X, 0.0, NULL, s->x[v]);
        d = dist_h(s->x[view] + 3, s->x[view]);
        step *= dist / d;
    }
}

/*
 * The sample check itself: a scene of exactly one minimal sample (7 matches for F and T, 5
 * for E, 6 for P) of exact correspondences, two of them distinct points whose images lie
 * 0.5 t apart in one image: the robust estimators must skip that sample (PO_EDEGENERATE, no
 * hypothesis scored); 3 t apart, it is taken. Why a repeated point is degenerate for F: one
 * root of po_fundamental_7pt has its epipole in image 2 on the shared point (F x2 = 0).
 */
static void repeated_point_samples(void **state)
{
    static scene s;
    double F[27], E[9], T[27], P[12], e2[3];
    int nsol, k, best = 0;
    size_t v, view;
    const double dist[2] = {0.5, 3.0};
    po_robust_options opt;
    po_robust_info info;
    tu_rng r;
    (void)state;
    tu_seed(&r, 1900);
    make_scene(&r, &s, 7, 7, 0, 0.0);
    memcpy(s.x[1] + 3, s.x[1], 3 * sizeof(double)); /* match 1 → the point of match 0 */
    assert_int_equal(po_fundamental_7pt(s.x[0], s.x[1], F, &nsol), PO_OK);
    for (k = 0; k < nsol; k++) {
        assert_int_equal(po_epipoles_from_fundamental(F + 9 * k, NULL, e2), PO_OK);
        best += dist_h(e2, s.x[1]) < 1e-6;
    }
    assert_int_equal(best, 1);
    for (v = 0; v < 2; v++) { /* 0: within t (rejected), 1: 3 t apart (taken) */
        po_status want = v ? PO_OK : PO_EDEGENERATE;
        for (k = 0; k < 4; k++) /* F, E, T, P */
            for (view = 0; view < (k == 2 ? 3u : k == 3 ? 1u : 2u); view++) {
                size_t m = k == 1 ? 5 : k == 3 ? 6 : 7;
                tu_seed(&r, 1901 + 10 * (size_t)k + view);
                make_scene(&r, &s, m, m, 0, 0.0);
                place_near(&s, view, dist[v]);
                po_robust_options_init(&opt);
                info.size = sizeof info;
                opt.info = &info;
                if (k == 0)
                    assert_int_equal(po_ransac_fundamental(m, s.x[0], s.x[1], &opt, F, NULL,
                                                           NULL), want);
                else if (k == 1)
                    assert_int_equal(po_ransac_essential(m, s.x[0], s.x[1], s.K, s.K, &opt, E,
                                                         NULL, NULL), want);
                else if (k == 2)
                    assert_int_equal(po_ransac_trifocal(m, s.x[0], s.x[1], s.x[2], &opt, T,
                                                        NULL, NULL), want);
                else
                    assert_int_equal(po_ransac_dlt(m, s.x[0], s.X, &opt, P, NULL, NULL), want);
                if (!v)
                    assert_int_equal(info.models, 0);
            }
    }
    /* P: a repeated object point (homogeneous scale 2; its image point another's) */
    tu_seed(&r, 1950);
    make_scene(&r, &s, 6, 6, 0, 0.0);
    for (k = 0; k < 4; k++)
        s.X[4 + k] = 2.0 * s.X[k];
    po_robust_options_init(&opt);
    info.size = sizeof info;
    opt.info = &info;
    assert_int_equal(po_ransac_dlt(6, s.x[0], s.X, &opt, P, NULL, NULL), PO_EDEGENERATE);
    assert_int_equal(info.models, 0);
    opt.degeneracy = 0; /* without the degeneracy tests the sample is taken */
    opt.max_iterations = 1000; /* its model is never confirmed: a run to the cap, kept short */
    assert_int_equal(po_ransac_dlt(6, s.x[0], s.X, &opt, P, NULL, NULL), PO_OK);
    assert_int_not_equal(info.models, 0);
}

static void many_to_one_fundamental_essential(void **state)
{
    size_t kind, view, wrong[2][2];
    (void)state;
    for (kind = 0; kind < 2; kind++)
        for (view = 0; view < 2; view++)
            wrong[kind][view] = many_to_one_two_views((int)kind, view);
    print_message("many-to-one, wrong of 10 scenes: F %zu, %zu; E %zu, %zu (repeated point in "
                  "image 1, 2)\n", wrong[0][0], wrong[0][1], wrong[1][0], wrong[1][1]);
    for (kind = 0; kind < 2; kind++)
        for (view = 0; view < 2; view++)
            assert_int_equal(wrong[kind][view], 0);
}

/* the M-estimators of the built-in models: from a start contaminated by outliers (least
 * squares over the inliers and 4 outliers: F off by 10 px), Cauchy IRLS (c = 1 px) over all
 * 400 points comes back to the accuracy of the estimate from the true inliers alone (Tukey
 * with c = 3 px does not from there: its weights vanish beyond c, a start that far off
 * needs the non-redescending Cauchy or a small c) */
/*
 * Many-to-one triplets and DLT correspondences (see make_many_to_one): for T the repeated
 * point in view 1, 2 or 3 (a tensor that transfers every pair to the repeated point of view
 * 3 explains its 100 triplets), for P 100 object points matched to one image point (a rank-1
 * P = q aᵀ projects them all there) or one object point matched to 100 image points. The
 * true-inlier transfer (reprojection) RMS below twice the all-inlier linear estimate's,
 * fewer than 10 of the 100 repeated matches marked.
 */
static void many_to_one_trifocal_dlt(void **state)
{
    static scene s;
    size_t view, seed, wrong[5] = {0, 0, 0, 0, 0};
    (void)state;
    for (view = 0; view < 5; view++)
        for (seed = 0; seed < 10; seed++) {
            double T[27], Tall[27], P[12], Pall[12], rms, rms_all, y[3];
            unsigned char mask[200];
            size_t i, marked;
            po_robust_options opt;
            tu_rng r;
            tu_seed(&r, 1800 + 10 * view + seed);
            po_robust_options_init(&opt);
            if (view < 3) {
                make_many_to_one(&r, &s, view);
                opt.threshold = 2.0; /* as trifocal_outlier_levels */
                assert_int_equal(po_ransac_trifocal(200, s.x[0], s.x[1], s.x[2], &opt, T, mask,
                                                    NULL), PO_OK);
                assert_int_equal(po_trifocal_linear(60, s.x[0], s.x[1], s.x[2], 0, NULL, NULL,
                                                    NULL, Tall), PO_OK);
                rms = HUGE_VAL; /* a tensor that fails to transfer a true inlier is wrong */
                for (i = 0; i < 60; i++)
                    if (po_trifocal_transfer(T, s.x[0] + 3 * i, s.x[1] + 3 * i, y) != PO_OK)
                        break;
                if (i == 60)
                    rms = transfer_rms(T, 60, s.x[0], s.x[1], s.x[2]);
                rms_all = transfer_rms(Tall, 60, s.x[0], s.x[1], s.x[2]);
            } else { /* 3: many object points to one image point; 4: the mirror */
                make_scene(&r, &s, 200, 60, 0, 0.5);
                for (i = 60; i < 160; i++) {
                    if (view == 3)
                        memcpy(s.x[0] + 3 * i, s.x[0], 3 * sizeof(double));
                    else
                        memcpy(s.X + 4 * i, s.X, 4 * sizeof(double));
                }
                assert_int_equal(po_ransac_dlt(200, s.x[0], s.X, &opt, P, mask, NULL), PO_OK);
                assert_int_equal(po_dlt(60, s.x[0], s.X, Pall), PO_OK);
                rms = tu_reproj_rms(P, 60, s.X, s.x[0]);
                rms_all = tu_reproj_rms(Pall, 60, s.X, s.x[0]);
            }
            marked = many_to_one_marked(mask);
            if (!(rms < 2.0 * rms_all) || marked >= 10) {
                print_message("%s, case %zu, scene %zu: true-inlier RMS %.3f px (all-inlier "
                              "%.3f), %zu of the repeated matches marked\n",
                              view < 3 ? "T" : "P", view, seed, rms, rms_all, marked);
                wrong[view]++;
            }
        }
    print_message("many-to-one, wrong of 10 scenes: T %zu, %zu, %zu (repeated point in view "
                  "1, 2, 3); P %zu, %zu (one image point, one object point)\n", wrong[0],
                  wrong[1], wrong[2], wrong[3], wrong[4]);
    for (view = 0; view < 5; view++)
        assert_int_equal(wrong[view], 0);
}

static void refine_builtin_models(void **state)
{
    static scene s;
    double F[9], Fall[9], P[12], Pall[12], T[27], Tall[27], E[9], Eall[9], Ki[9], FE[9],
        FEall[9];
    size_t n = 400, n_in = 280, m = 284;
    tu_rng r;
    (void)state;
    tu_seed(&r, 600);
    make_scene(&r, &s, n, n_in, 0, 0.5);
#ifdef PORIENT_NO_MALLOC
    /* without an allocator the workspace-less conveniences refuse, outputs untouched */
    assert_int_equal(po_fundamental_8pt(m, s.x[0], s.x[1], F), PO_OK);
    memcpy(Fall, F, sizeof F);
    assert_int_equal(po_refine_fundamental(n, s.x[0], s.x[1], PO_MEST_CAUCHY, 1.0, 30, F),
                     PO_EUNSUPPORTED);
    assert_int_equal(po_refine_dlt(n, s.x[0], s.X, PO_MEST_CAUCHY, 1.0, 30, P), PO_EUNSUPPORTED);
    assert_int_equal(po_refine_trifocal(n, s.x[0], s.x[1], s.x[2], PO_MEST_CAUCHY, 2.0, 30, T),
                     PO_EUNSUPPORTED);
    assert_int_equal(po_refine_essential(n, s.x[0], s.x[1], s.K, s.K, PO_MEST_CAUCHY, 1.0, 30,
                                         E), PO_EUNSUPPORTED);
    assert_memory_equal(Fall, F, sizeof F);
    (void)Pall; (void)Tall; (void)Eall; (void)Ki; (void)FE; (void)FEall;
    skip();
#endif
    /* F */
    assert_int_equal(po_fundamental_8pt(m, s.x[0], s.x[1], F), PO_OK);
    assert_int_equal(po_fundamental_8pt(n_in, s.x[0], s.x[1], Fall), PO_OK);
    assert_true(tu_sampson_rms(F, n_in, s.x[0], s.x[1]) > 1.5 * tu_sampson_rms(Fall, n_in, s.x[0], s.x[1]));
    assert_int_equal(po_refine_fundamental(n, s.x[0], s.x[1], PO_MEST_CAUCHY, 1.0, 30, F), PO_OK);
    assert_true(tu_sampson_rms(F, n_in, s.x[0], s.x[1]) <= 1.02 * tu_sampson_rms(Fall, n_in, s.x[0], s.x[1]));
    /* P */
    assert_int_equal(po_dlt(m, s.x[0], s.X, P), PO_OK);
    assert_int_equal(po_dlt(n_in, s.x[0], s.X, Pall), PO_OK);
    assert_true(tu_reproj_rms(P, n_in, s.X, s.x[0]) > 1.5 * tu_reproj_rms(Pall, n_in, s.X, s.x[0]));
    assert_int_equal(po_refine_dlt(n, s.x[0], s.X, PO_MEST_CAUCHY, 1.0, 30, P), PO_OK);
    assert_true(tu_reproj_rms(P, n_in, s.X, s.x[0]) <= 1.02 * tu_reproj_rms(Pall, n_in, s.X, s.x[0]));
    /* T (its refit takes the triplets of weight ≥ 0.5: iterated least squares, which needs
     * a start near the solution: the robust estimate without M-estimation here) */
    {
        po_robust_options opt;
        po_robust_options_init(&opt);
        opt.mestimator = PO_MEST_NONE;
        opt.threshold = 2.0;
        assert_int_equal(po_ransac_trifocal(n, s.x[0], s.x[1], s.x[2], &opt, T, NULL, NULL),
                         PO_OK);
    }
    assert_int_equal(po_trifocal_linear(n_in, s.x[0], s.x[1], s.x[2], 0, NULL, NULL, NULL, Tall),
                     PO_OK);
    assert_int_equal(po_refine_trifocal(n, s.x[0], s.x[1], s.x[2], PO_MEST_CAUCHY, 2.0, 30, T),
                     PO_OK);
    assert_true(transfer_rms(T, n_in, s.x[0], s.x[1], s.x[2]) <=
                1.05 * transfer_rms(Tall, n_in, s.x[0], s.x[1], s.x[2]));
    /* E: from the robust estimate without M-estimation, compared with the robust E of the
     * true inliers alone */
    {
        po_robust_options opt;
        po_robust_options_init(&opt);
        opt.mestimator = PO_MEST_NONE;
        invK(s.K, Ki);
        assert_int_equal(po_ransac_essential(n, s.x[0], s.x[1], s.K, s.K, &opt, E, NULL, NULL),
                         PO_OK);
        assert_int_equal(po_ransac_essential(n_in, s.x[0], s.x[1], s.K, s.K, NULL, Eall, NULL,
                                             NULL), PO_OK);
        assert_int_equal(po_refine_essential(n, s.x[0], s.x[1], s.K, s.K, PO_MEST_CAUCHY, 1.0,
                                             10, E), PO_OK);
        f_of_e(Ki, E, FE);
        f_of_e(Ki, Eall, FEall);
        assert_true(tu_sampson_rms(FE, n_in, s.x[0], s.x[1]) <=
                    1.02 * tu_sampson_rms(FEall, n_in, s.x[0], s.x[1]));
    }
    /* bad input: outputs untouched */
    memcpy(Fall, F, sizeof F);
    assert_int_equal(po_refine_fundamental(n, s.x[0], s.x[1], 9, 3.0, 20, F), PO_EINVAL);
    assert_int_equal(po_refine_fundamental(n, s.x[0], s.x[1], PO_MEST_HUBER, 0.0, 20, F),
                     PO_EINVAL);
    assert_int_equal(po_refine_fundamental(n, s.x[0], s.x[1], PO_MEST_HUBER, 1.0, 0, F),
                     PO_EINVAL);
    assert_int_equal(po_refine_fundamental(7, s.x[0], s.x[1], PO_MEST_HUBER, 1.0, 5, F),
                     PO_ETOOFEW);
    assert_int_equal(po_refine_dlt(n, s.x[0], NULL, PO_MEST_HUBER, 1.0, 5, P), PO_EINVAL);
    assert_int_equal(po_refine_trifocal(6, s.x[0], s.x[1], s.x[2], PO_MEST_HUBER, 1.0, 5, T),
                     PO_ETOOFEW);
    assert_int_equal(po_refine_essential(n, s.x[0], s.x[1], s.K, NULL, PO_MEST_HUBER, 1.0, 5, E),
                     PO_EINVAL);
    F[3] = NAN;
    assert_int_equal(po_refine_fundamental(n, s.x[0], s.x[1], PO_MEST_HUBER, 1.0, 5, F),
                     PO_ENONFINITE);
    assert_true(isnan(F[3]));
    F[3] = Fall[3];
    assert_memory_equal(F, Fall, sizeof F);
}

/* The DLT reference: RMS conditioning (√2, √3), the rows (−X̃ᵀ, 0ᵀ, ũ X̃ᵀ), (0ᵀ, −X̃ᵀ, ṽ X̃ᵀ)
 * solved by the SVD of A itself (tu_svd), P = T⁻¹ P̃ S. */
static void svd_dlt(size_t n, const double *x, const double *X, double P[12])
{
    double c2[2] = {0, 0}, c3[3] = {0, 0, 0}, s2 = 0, s3 = 0, A[2 * 16 * 12], sv[12], Vt[144];
    size_t i;
    int k;
    assert_true(n <= 16);
    for (i = 0; i < n; i++) {
        for (k = 0; k < 2; k++)
            c2[k] += x[3 * i + k] / x[3 * i + 2] / (double)n;
        for (k = 0; k < 3; k++)
            c3[k] += X[4 * i + k] / X[4 * i + 3] / (double)n;
    }
    for (i = 0; i < n; i++) {
        for (k = 0; k < 2; k++)
            s2 += pow(x[3 * i + k] / x[3 * i + 2] - c2[k], 2);
        for (k = 0; k < 3; k++)
            s3 += pow(X[4 * i + k] / X[4 * i + 3] - c3[k], 2);
    }
    s2 = sqrt(2.0 * (double)n / s2);
    s3 = sqrt(3.0 * (double)n / s3);
    for (i = 0; i < n; i++) {
        double u = s2 * (x[3 * i] / x[3 * i + 2] - c2[0]), v = s2 * (x[3 * i + 1] / x[3 * i + 2] - c2[1]);
        double Xc[4], *r1 = A + 24 * i, *r2 = r1 + 12;
        for (k = 0; k < 3; k++)
            Xc[k] = s3 * (X[4 * i + k] / X[4 * i + 3] - c3[k]);
        Xc[3] = 1.0;
        for (k = 0; k < 4; k++) {
            r1[k] = -Xc[k]; r1[4 + k] = 0;      r1[8 + k] = u * Xc[k];
            r2[k] = 0;      r2[4 + k] = -Xc[k]; r2[8 + k] = v * Xc[k];
        }
    }
    tu_svd(2 * n, 12, A, sv, Vt);
    for (k = 0; k < 4; k++) { /* T⁻¹ P̃ (T⁻¹ = [1/s 0 cx; 0 1/s cy; 0 0 1]), then · S */
        double p8 = Vt[132 + 8 + k];
        P[k] = Vt[132 + k] / s2 + c2[0] * p8;
        P[4 + k] = Vt[132 + 4 + k] / s2 + c2[1] * p8;
        P[8 + k] = p8;
    }
    for (i = 0; i < 3; i++) {
        double t = 0;
        for (k = 0; k < 3; k++) {
            t += P[4 * i + k] * c3[k];
            P[4 * i + k] *= s3;
        }
        P[4 * i + 3] -= s3 * t;
    }
}

/*
 * Exact data with one observation 10…10⁴ times farther out than the rest, the start a little
 * off: the refits of po_refine_fundamental (f_refit) and po_refine_dlt (p_refit) summed
 * normal equations, whose rank tests on λ rejected the far cases (the refit failed and the
 * start came back) and whose vectors were off by the square of the condition number. Now the
 * Sampson RMS (reprojection RMS) at most 10 times that of an SVD of the conditioned system
 * (plus 1e-11 px and 1e-15 of the largest coordinate: rounding).
 */
static void refine_far_point(void **state)
{
    static scene s;
    tu_rng r;
    int k, t, i;
    (void)state;
#ifdef PORIENT_NO_MALLOC
    skip(); /* po_refine_* need an allocator (PO_EUNSUPPORTED: refine_builtin_models) */
#endif
    tu_seed(&r, 620);
    for (k = 1; k <= 4; k++)
        for (t = 0; t < 4; t++) {
            double Ft[9], F[9], Fr[9], P[12], Pr[12], est, ref, eps_floor, far = pow(10.0, k);
            double a = tu_uniform(&r, 0, 6.283);
            make_scene(&r, &s, 16, 16, 0, 0.0);
            /* F: the last correspondence far out in image 1 */
            assert_int_equal(po_fundamental_from_projections(s.P[0], s.P[1], Ft), PO_OK);
            tu_far_correspondence(16, s.x[0], s.x[1], Ft, far, 1, a);
            for (i = 0; i < 9; i++)
                F[i] = Ft[i] * (1.0 + 1e-4 * tu_uniform(&r, -1, 1));
            assert_int_equal(po_refine_fundamental(16, s.x[0], s.x[1], PO_MEST_CAUCHY, 1.0, 5, F),
                             PO_OK);
            tu_svd_8pt(16, s.x[0], s.x[1], Fr);
            est = tu_sampson_rms(F, 16, s.x[0], s.x[1]);
            ref = tu_sampson_rms(Fr, 16, s.x[0], s.x[1]);
            eps_floor = 1e-11 + 1e-15 * fmax(tu_absmax(s.x[0], 48), tu_absmax(s.x[1], 48));
            if (getenv("PORIENT_TEST_VERBOSE") || !(est <= 10.0 * ref + eps_floor))
                print_message("far 1e%d in image 1, seed %d: F Sampson RMS %.3g, SVD %.3g\n",
                              k, t, est, ref);
            assert_true(est <= 10.0 * ref + eps_floor);
            /* P: the last object point far out along camera 1's image plane */
            for (i = 0; i < 3; i++)
                s.X[60 + i] = s.X0[0][i] + 12.0 * s.R[0][6 + i] +
                              far * (cos(a) * s.R[0][i] + sin(a) * s.R[0][3 + i]);
            tu_project(s.P[0], 16, s.X, 0, NULL, s.x[0]);
            for (i = 0; i < 12; i++)
                P[i] = s.P[0][i] * (1.0 + 1e-4 * tu_uniform(&r, -1, 1));
            assert_int_equal(po_refine_dlt(16, s.x[0], s.X, PO_MEST_CAUCHY, 1.0, 5, P), PO_OK);
            svd_dlt(16, s.x[0], s.X, Pr);
            est = tu_reproj_rms(P, 16, s.X, s.x[0]);
            ref = tu_reproj_rms(Pr, 16, s.X, s.x[0]);
            eps_floor = 1e-11 + 1e-15 * tu_absmax(s.x[0], 48);
            if (getenv("PORIENT_TEST_VERBOSE") || !(est <= 10.0 * ref + eps_floor))
                print_message("far 1e%d in image 1, seed %d: P reprojection RMS %.3g, SVD %.3g\n",
                              k, t, est, ref);
            assert_true(est <= 10.0 * ref + eps_floor);
        }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(repeated_point_samples),
        cmocka_unit_test(many_to_one_fundamental_essential),
        cmocka_unit_test(many_to_one_trifocal_dlt),
        cmocka_unit_test(refine_builtin_models),
        cmocka_unit_test(refine_far_point),
    };
    return cmocka_run_group_tests_name("robust_models", tests, NULL, NULL);
}
