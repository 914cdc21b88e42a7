/*
 * The built-in robust F (src/models/model_f.c): 7-point LO-MSAC with DEGENSAC, outlier
 * levels, PROSAC, reproducibility, a dominant plane, degenerate input, VGG data.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "porient.h"
#include "testutil.h"
#include "models_fixtures.h"

static size_t count_true(const unsigned char *mask, size_t n_in)
{
    size_t i, k = 0;
    for (i = 0; i < n_in; i++)
        k += mask[i] != 0;
    return k;
}

static void fundamental_outlier_levels(void **state)
{
    static const double outl[] = {0.0, 0.3, 0.6, 0.7, 0.8};
    /* precision: at 70–80% outliers, 3–4 uniform outliers per inlier fall into the band
     * of ± t around an epipolar line estimated to ± 0.1–0.2 px (measured 97.9% at 70%) */
    static const double min_prec[] = {0.99, 0.99, 0.99, 0.97, 0.96};
    static scene s;
    size_t k, n = 500;
    (void)state;
    for (k = 0; k < 5; k++) {
        double F[9], Ft[9], Fall[9], r2[1200], q[1200], rms_all, rms;
        unsigned char mask[1200];
        size_t n_in = (size_t)((1.0 - outl[k]) * (double)n + 0.5), cnt;
        po_robust_options opt;
        po_robust_info info;
        tu_rng r;
        tu_seed(&r, 200 + k);
        make_scene(&r, &s, n, n_in, 0, 0.5);
        assert_int_equal(po_fundamental_from_projections(s.P[0], s.P[1], Ft), PO_OK);
        po_robust_options_init(&opt);
        info.size = sizeof info;
        opt.info = &info;
        if (outl[k] > 0.65) { /* 7-point samples at ≥ 70% outliers: PROSAC with qualities */
            make_quality(&r, n, n_in, q);
            opt.quality = q;
        }
        assert_int_equal(po_ransac_fundamental(n, s.x[0], s.x[1], &opt, F, mask, &cnt), PO_OK);
        sampson_r2(Ft, n, s.x[0], s.x[1], r2);
        check_marks(mask, n, n_in, r2, 1.0, 0.93, min_prec[k]);
        assert_true(info.iterations <= info.cap);
        assert_int_equal(info.n_inliers, cnt);
        /* as accurate as the all-inlier estimate */
        assert_int_equal(po_fundamental_8pt(n_in, s.x[0], s.x[1], Fall), PO_OK);
        rms_all = tu_sampson_rms(Fall, n_in, s.x[0], s.x[1]);
        rms = tu_sampson_rms(F, n_in, s.x[0], s.x[1]);
        if (rms > 1.02 * rms_all)
            fail_msg("outliers %.0f%%: true-inlier Sampson RMS %.4f vs all-inlier 8-point %.4f",
                     100 * outl[k], rms, rms_all);
        /* the model itself: Sampson RMS of the noise-free image points under F (the error of
         * F), within 25% of the all-inlier 8-point estimate's (an oracle that knows the
         * inliers; measured ratios 1.03, 0.79, 1.17, 1.05 from 0% to 70%), 50% at 80%
         * (100 inliers: the ratio moved between 1.0 and 1.41 with the sampling path) */
        {
            static double y1[3 * 1200], y2[3 * 1200];
            double e, e_all;
            tu_project(s.P[0], n_in, s.X, 0, NULL, y1);
            tu_project(s.P[1], n_in, s.X, 0, NULL, y2);
            e = tu_sampson_rms(F, n_in, y1, y2);
            e_all = tu_sampson_rms(Fall, n_in, y1, y2);
            if (e > (outl[k] > 0.75 ? 1.5 : 1.25) * e_all)
                fail_msg("outliers %.0f%%: F error %.4f px vs all-inlier 8-point %.4f px",
                         100 * outl[k], e, e_all);
        }
        assert_true(info.rms > 0.25 && info.rms < 0.6);
    }
}

/*
 * PROSAC's stopping rule (non-randomness and maximality on the best matches): with qualities
 * that rank the inliers first (overlapping: make_quality), PROSAC stops after far fewer
 * samples than uniform sampling at the same outlier rate, with the same accuracy (both
 * within 2% of the all-inlier 8-point estimate's true-inlier Sampson RMS, the same marks
 * within 1%),
 * and the same seed gives the same result bit for bit. Uniform sampling gets the samples its
 * bound asks for (tens of thousands at 70% outliers: max_iterations raised), so that both
 * stop by confidence.
 */
static void fundamental_prosac_stops_early(void **state)
{
    static const double outl[] = {0.5, 0.6, 0.7};
    static scene s;
    size_t k, n = 1000;
    (void)state;
    for (k = 0; k < 3; k++) {
        double F[2][9], F2[9], Ft[9], Fall[9], r2[1000], q[1000], rms_all, rms[2];
        unsigned char mask[2][1000], mask2[1000];
        size_t n_in = (size_t)((1.0 - outl[k]) * (double)n + 0.5), it[2], v;
        po_robust_options opt;
        po_robust_info info;
        tu_rng r;
        tu_seed(&r, 700 + k);
        make_scene(&r, &s, n, n_in, 0, 0.5);
        make_quality(&r, n, n_in, q);
        assert_int_equal(po_fundamental_from_projections(s.P[0], s.P[1], Ft), PO_OK);
        sampson_r2(Ft, n, s.x[0], s.x[1], r2);
        assert_int_equal(po_fundamental_8pt(n_in, s.x[0], s.x[1], Fall), PO_OK);
        rms_all = tu_sampson_rms(Fall, n_in, s.x[0], s.x[1]);
        for (v = 0; v < 2; v++) { /* 0: uniform, 1: PROSAC */
            po_robust_options_init(&opt);
            info.size = sizeof info;
            opt.info = &info;
            opt.quality = v ? q : NULL;
            opt.max_iterations = 200000;
            assert_int_equal(po_ransac_fundamental(n, s.x[0], s.x[1], &opt, F[v], mask[v], NULL),
                             PO_OK);
            it[v] = info.iterations;
            assert_int_equal(info.stop_reason, PO_STOP_CONFIDENCE);
            rms[v] = tu_sampson_rms(F[v], n_in, s.x[0], s.x[1]);
            if (v == 0)
                check_marks(mask[v], n, n_in, r2, 1.0, 0.93, outl[k] > 0.65 ? 0.97 : 0.99);
            if (rms[v] > 1.02 * rms_all)
                fail_msg("outliers %.0f%%, %s: true-inlier Sampson RMS %.4f vs all-inlier "
                         "8-point %.4f", 100 * outl[k], v ? "PROSAC" : "uniform", rms[v], rms_all);
        }
        /* PROSAC's result as good as uniform sampling's: the true-inlier Sampson RMS within
         * 1% (both within 2% of the oracle above; measured differences 0.1–0.6%), the true
         * inliers marked within 1% of n_in, the precision of check_marks */
        {
            size_t tp0 = count_true(mask[0], n_in), tp1 = count_true(mask[1], n_in), i,
                   wrong = 0;
            for (i = n_in; i < n; i++)
                wrong += mask[1][i] && !(r2[i] <= 1.0);
            if (rms[1] > 1.01 * rms[0] || tp1 + n_in / 100 < tp0 ||
                (double)wrong > (outl[k] > 0.65 ? 0.03 : 0.01) * (double)(tp1 + wrong))
                fail_msg("outliers %.0f%%: PROSAC RMS %.4f, %zu true inliers, %zu wrong; "
                         "uniform RMS %.4f, %zu true inliers", 100 * outl[k], rms[1], tp1,
                         wrong, rms[0], tp0);
        }
        /* PROSAC stopped by its own rule, after a tenth of the uniform samples or fewer */
        if (10 * it[1] > it[0])
            fail_msg("outliers %.0f%%: PROSAC %zu samples, uniform %zu", 100 * outl[k], it[1],
                     it[0]);
        /* same seed, same qualities: bit-identical */
        assert_int_equal(po_ransac_fundamental(n, s.x[0], s.x[1], &opt, F2, mask2, NULL), PO_OK);
        assert_memory_equal(F2, F[1], sizeof F2);
        assert_memory_equal(mask2, mask[1], n);
        assert_int_equal(info.iterations, it[1]);
        printf("PROSAC %.0f%% outliers: %zu samples, uniform %zu\n", 100 * outl[k], it[1], it[0]);
    }
}

static void fundamental_reproducible(void **state)
{
    static scene s;
    double F1[9], F2[9];
    unsigned char m1[400], m2[400];
    size_t n = 400, c1, c2, need;
    po_robust_options opt;
    void *ws;
    tu_rng r;
    (void)state;
    tu_seed(&r, 31);
    make_scene(&r, &s, n, 200, 0, 0.5);
    po_robust_options_init(&opt);
    opt.seed = 99;
    assert_int_equal(po_ransac_fundamental(n, s.x[0], s.x[1], &opt, F1, m1, &c1), PO_OK);
    need = po_robust_workspace_size(NULL, n);
    ws = malloc(need);
    assert_non_null(ws);
    opt.workspace = ws;
    opt.workspace_size = need;
    assert_int_equal(po_ransac_fundamental(n, s.x[0], s.x[1], &opt, F2, m2, &c2), PO_OK);
    assert_memory_equal(F1, F2, sizeof F1);
    assert_memory_equal(m1, m2, n);
    assert_int_equal(c1, c2);
    opt.workspace_size = need - 1;
    assert_int_equal(po_ransac_fundamental(n, s.x[0], s.x[1], &opt, F2, m2, &c2),
                     PO_EWORKSPACE);
    free(ws);
}

/* the same seed gives bit-identical results at 60% outliers too (a run of thousands of
 * samples, SPRT and LO), statistics included; another seed takes another path */
static void fundamental_reproducible_long(void **state)
{
    static scene s;
    double F1[9], F2[9];
    unsigned char m1[500], m2[500];
    size_t n = 500, c1, c2;
    po_robust_options opt;
    po_robust_info i1, i2;
    tu_rng r;
    (void)state;
    tu_seed(&r, 33);
    make_scene(&r, &s, n, 200, 0, 0.5);
    po_robust_options_init(&opt);
    i1.size = i2.size = sizeof i1;
    opt.info = &i1;
    assert_int_equal(po_ransac_fundamental(n, s.x[0], s.x[1], &opt, F1, m1, &c1), PO_OK);
    opt.info = &i2;
    assert_int_equal(po_ransac_fundamental(n, s.x[0], s.x[1], &opt, F2, m2, &c2), PO_OK);
    assert_memory_equal(F1, F2, sizeof F1);
    assert_memory_equal(m1, m2, n);
    assert_int_equal(c1, c2);
    assert_int_equal(i1.iterations, i2.iterations);
    assert_int_equal(i1.models, i2.models);
    assert_int_equal(i1.local_optimizations, i2.local_optimizations);
    assert_memory_equal(&i1.rms, &i2.rms, sizeof i1.rms);
    assert_memory_equal(&i1.score, &i2.score, sizeof i1.score);
    assert_true(i1.iterations > 1000); /* a long run: 0.4⁷ of the samples are clean */
    opt.seed = 12345;
    assert_int_equal(po_ransac_fundamental(n, s.x[0], s.x[1], &opt, F2, m2, &c2), PO_OK);
    assert_true(i2.iterations != i1.iterations || memcmp(F1, F2, sizeof F1) != 0);
}

/*
 * The adaptive bound follows the final inlier count: the local optimisation iterates its
 * least squares until the inlier set stops growing, so the bound it sets is within a few
 * percent of k = log(1 − p) / log(1 − εᵐ) of the FINAL inlier ratio ε (one refit from a
 * 7-point F's inliers left 10–20% outside: 331 samples instead of 108 on bench_robust's
 * scene at 30% outliers; at most four refits still drew 575 against a bound of 101 on this
 * test's 30% scene). Checked against 1.4 k (the SPRT's factor 1 − 1/A and a bound set
 * before the last LO gains add a little; and the run waits past the bound for a sample
 * that confirms the best consensus: 133 samples here where the bound is 101, the SPRT at
 * the LO's ε = 0.67 rejecting the models of three of the four all-inlier samples first).
 */
static void fundamental_bound_follows_lo(void **state)
{
    static const double outl[] = {0.0, 0.3, 0.5};
    static scene s;
    size_t k, n = 500;
    (void)state;
    for (k = 0; k < 3; k++) {
        double F[9], eps, kb;
        size_t n_in = (size_t)((1.0 - outl[k]) * (double)n + 0.5), cnt;
        po_robust_options opt;
        po_robust_info info;
        tu_rng r;
        tu_seed(&r, 300 + k);
        make_scene(&r, &s, n, n_in, 0, 0.5);
        po_robust_options_init(&opt);
        info.size = sizeof info;
        opt.info = &info;
        assert_int_equal(po_ransac_fundamental(n, s.x[0], s.x[1], &opt, F, NULL, &cnt), PO_OK);
        eps = (double)cnt / (double)n;
        kb = log(1.0 - opt.confidence) / log(1.0 - pow(eps, 7.0));
        assert_int_equal(info.stop_reason, PO_STOP_CONFIDENCE);
        if (!((double)info.iterations <= 1.4 * kb + 2.0))
            fail_msg("outliers %.0f%%: %zu samples drawn, bound from the final %zu inliers %.1f",
                     100 * outl[k], info.iterations, cnt, kb);
    }
}

/* a dominant plane: 150 of 180 inliers on Z = 12, 40% outliers; DEGENSAC keeps the 30 off
 * the plane */
static void fundamental_dominant_plane(void **state)
{
    static scene s;
    double F[9], Ft[9], r2[300];
    unsigned char mask[300];
    size_t n = 300, n_in = 180, cnt, i, off = 0;
    po_robust_options opt;
    tu_rng r;
    (void)state;
    tu_seed(&r, 41);
    make_scene(&r, &s, n, n_in, 150, 0.5);
    assert_int_equal(po_fundamental_from_projections(s.P[0], s.P[1], Ft), PO_OK);
    po_robust_options_init(&opt);
    assert_int_equal(po_ransac_fundamental(n, s.x[0], s.x[1], &opt, F, mask, &cnt), PO_OK);
    sampson_r2(Ft, n, s.x[0], s.x[1], r2);
    check_marks(mask, n, n_in, r2, 1.0, 0.93, 0.99);
    for (i = 150; i < n_in; i++)
        off += mask[i] != 0;
    assert_true(off >= 27);
    /* the epipolar geometry, not just the plane: the true F explains the estimate's inliers */
    assert_true(tu_sampson_rms(F, 30, s.x[0] + 450, s.x[1] + 450) < 0.8);
}

static void fundamental_degenerate_input(void **state)
{
    static scene s;
    double F[9] = {0}, Fref[9], q[100];
    unsigned char mask[100];
    size_t n = 100, cnt = 5, i;
    po_robust_options opt;
    po_robust_info info;
    tu_rng r;
    (void)state;
    tu_seed(&r, 51);
    /* all points on a plane: F is not determined */
    make_scene(&r, &s, n, 70, 70, 0.5);
    po_robust_options_init(&opt);
    info.size = sizeof info;
    opt.info = &info;
    memcpy(Fref, F, sizeof F);
    assert_int_equal(po_ransac_fundamental(n, s.x[0], s.x[1], &opt, F, mask, &cnt),
                     PO_EDEGENERATE);
    assert_memory_equal(F, Fref, sizeof F);
    assert_int_equal(cnt, 5);
    /* duplicates: every sample degenerate */
    for (i = 0; i < n; i++) {
        memcpy(s.x[0] + 3 * i, s.x[0], 3 * sizeof(double));
        memcpy(s.x[1] + 3 * i, s.x[1], 3 * sizeof(double));
    }
    assert_int_equal(po_ransac_fundamental(n, s.x[0], s.x[1], &opt, F, mask, &cnt),
                     PO_EDEGENERATE);
    assert_true(info.iterations <= info.cap);
    /* no sample gave a model: the run gave up after 10⁴ samples, not at the cap */
    assert_int_equal(info.stop_reason, PO_STOP_NO_MODEL);
    assert_true(info.iterations <= 10000);
    /* the automatic cap of 7-point samples at the default confidence 0.999:
     * 3 log(0.001) / log(1 − 0.2⁷) = 1618994.8 (the bound at 80% outliers, tripled) */
    assert_int_equal(info.cap, 1618995);
    /* the iteration bound holds at 90% outliers, and the stop says the cap ended the run
     * below the requested confidence: 1 − (1 − 0.1⁷)²⁰ at most */
    make_scene(&r, &s, n, 10, 0, 0.5);
    opt.max_iterations = 20;
    assert_int_equal(po_ransac_fundamental(n, s.x[0], s.x[1], &opt, F, mask, &cnt), PO_OK);
    assert_int_equal(info.iterations, 20);
    assert_int_equal(info.cap, 20);
    assert_int_equal(info.stop_reason, PO_STOP_MAX_ITERATIONS);
    assert_true(info.confidence < 1e-3);
    /* too few, NULL, NaN, bad options */
    po_robust_options_init(&opt);
    assert_int_equal(po_ransac_fundamental(6, s.x[0], s.x[1], &opt, F, mask, &cnt),
                     PO_ETOOFEW);
    assert_int_equal(po_ransac_fundamental(n, NULL, s.x[1], &opt, F, mask, &cnt), PO_EINVAL);
    assert_int_equal(po_ransac_fundamental(n, s.x[0], s.x[1], &opt, NULL, mask, &cnt),
                     PO_EINVAL);
    opt.threshold = 0;
    assert_int_equal(po_ransac_fundamental(n, s.x[0], s.x[1], &opt, F, mask, &cnt),
                     PO_EINVAL);
    po_robust_options_init(&opt);
    for (i = 0; i < n; i++)
        q[i] = 1.0;
    q[5] = INFINITY;
    opt.quality = q;
    assert_int_equal(po_ransac_fundamental(n, s.x[0], s.x[1], &opt, F, mask, &cnt),
                     PO_ENONFINITE);
    s.x[1][7] = NAN;
    assert_int_equal(po_ransac_fundamental(n, s.x[0], s.x[1], NULL, F, mask, &cnt),
                     PO_ENONFINITE);
    /* a point at infinity is an outlier, not an error */
    s.x[1][7] = 1.0;
    s.x[1][8] = 0.0;
    assert_int_equal(po_ransac_fundamental(n, s.x[0], s.x[1], NULL, F, mask, &cnt), PO_OK);
    assert_int_equal(mask[2], 0);
}

/* correspondences of the views va, vb (pixels, homogeneous); returns their count */
static size_t vgg_pairs(int va, int vb, int vc, double *xa, double *xb, double *xc,
                        size_t cap)
{
    char rel[128];
    double *ca = NULL, *cb = NULL, *cc = NULL;
    long na, nb, nc;
    FILE *f;
    char line[512];
    size_t k = 0;
    snprintf(rel, sizeof rel, "vgg/model_house/2D/house.%03d.corners", va);
    na = tu_read_doubles(tu_data_path(rel), &ca);
    snprintf(rel, sizeof rel, "vgg/model_house/2D/house.%03d.corners", vb);
    nb = tu_read_doubles(tu_data_path(rel), &cb);
    snprintf(rel, sizeof rel, "vgg/model_house/2D/house.%03d.corners", vc);
    nc = tu_read_doubles(tu_data_path(rel), &cc);
    f = fopen(tu_data_path("vgg/model_house/2D/house.nview-corners"), "r");
    assert_true(na > 0 && nb > 0 && nc > 0 && f != NULL);
    while (k < cap && fgets(line, sizeof line, f)) {
        long id[10];
        int v = 0;
        char *p = line, *end;
        while (v < 10) {
            while (*p == ' ' || *p == '\t')
                p++;
            if (*p == '*') {
                id[v++] = -1;
                p++;
                continue;
            }
            id[v] = strtol(p, &end, 10);
            if (end == p)
                break;
            p = end;
            v++;
        }
        if (v < 10 || id[va] < 0 || id[vb] < 0 || id[vc] < 0)
            continue;
        xa[3 * k] = ca[2 * id[va]];
        xa[3 * k + 1] = ca[2 * id[va] + 1];
        xb[3 * k] = cb[2 * id[vb]];
        xb[3 * k + 1] = cb[2 * id[vb] + 1];
        xc[3 * k] = cc[2 * id[vc]];
        xc[3 * k + 1] = cc[2 * id[vc] + 1];
        xa[3 * k + 2] = xb[3 * k + 2] = xc[3 * k + 2] = 1.0;
        k++;
    }
    fclose(f);
    free(ca);
    free(cb);
    free(cc);
    return k;
}

/* replace the correspondences from n_in on by random points in the images' extent */
static void inject_outliers(tu_rng *r, size_t n_in, size_t n, double *x)
{
    size_t i;
    for (i = n_in; i < n; i++) {
        x[3 * i] = tu_uniform(r, 0, 768);
        x[3 * i + 1] = tu_uniform(r, 0, 576);
        x[3 * i + 2] = 1.0;
    }
}

static void read_P(const char *rel, double P[12])
{
    double *v = NULL;
    long k = tu_read_doubles(tu_data_path(rel), &v);
    assert_int_equal(k, 12);
    memcpy(P, v, sizeof(double) * 12);
    free(v);
}

/* keep the correspondences within 1 px (Sampson) of the F of the given cameras: the
 * "true inliers" of the real data (a few VGG corners are mismatched by several pixels) */
static size_t keep_consistent(const double F[9], size_t n, double *x1, double *x2, double *x3)
{
    size_t i, k = 0;
    for (i = 0; i < n; i++) {
        double d;
        if (po_sampson_distance(F, x1 + 3 * i, x2 + 3 * i, &d) != PO_OK || !(d <= 1.0))
            continue;
        memmove(x1 + 3 * k, x1 + 3 * i, 3 * sizeof(double));
        memmove(x2 + 3 * k, x2 + 3 * i, 3 * sizeof(double));
        memmove(x3 + 3 * k, x3 + 3 * i, 3 * sizeof(double));
        k++;
    }
    return k;
}

/*
 * Real data, five VGG model house pairs with ≥ 150 correspondences consistent with the
 * given cameras, as many random outliers injected (50%): ≥ 95% of the true correspondences
 * marked, few false marks, and the true-inlier Sampson RMS within 10% of the 8-point
 * estimate from exactly the true correspondences (an oracle; measured ratios 0.99–1.04: on
 * these weakly determined pairs a couple of outliers inside the 1 px bands move F).
 */
static void fundamental_vgg(void **state)
{
    static const int pairs[5][2] = {{0, 1}, {0, 3}, {2, 3}, {2, 5}, {4, 5}};
    static double x1[3 * 1200], x2[3 * 1200], x3[3 * 1200];
    int p;
    (void)state;
    for (p = 0; p < 5; p++) {
        double F[9], Fall[9], Fgt[9], P1[12], P2[12], rms, rms_all;
        unsigned char mask[1200];
        char ra[64], rb[64];
        size_t n_in, n, cnt, tp;
        tu_rng r;
        n_in = vgg_pairs(pairs[p][0], pairs[p][1], pairs[p][1], x1, x2, x3, 600);
        snprintf(ra, sizeof ra, "vgg/model_house/3D/house.%03d.P", pairs[p][0]);
        snprintf(rb, sizeof rb, "vgg/model_house/3D/house.%03d.P", pairs[p][1]);
        read_P(ra, P1);
        read_P(rb, P2);
        assert_int_equal(po_fundamental_from_projections(P1, P2, Fgt), PO_OK);
        n_in = keep_consistent(Fgt, n_in, x1, x2, x3);
        assert_true(n_in >= 150);
        n = 2 * n_in;
        tu_seed(&r, 61);
        inject_outliers(&r, n_in, n, x1);
        inject_outliers(&r, n_in, n, x2);
        assert_int_equal(po_ransac_fundamental(n, x1, x2, NULL, F, mask, &cnt), PO_OK);
        assert_int_equal(po_fundamental_8pt(n_in, x1, x2, Fall), PO_OK);
        rms_all = tu_sampson_rms(Fall, n_in, x1, x2);
        rms = tu_sampson_rms(F, n_in, x1, x2);
        tp = count_true(mask, n_in);
        if (!((double)tp >= 0.95 * (double)n_in) || rms > 1.10 * rms_all || cnt - tp > n_in / 50)
            fail_msg("VGG %d-%d: %zu of %zu true marked (%zu in all), Sampson RMS %.3f vs %.3f",
                     pairs[p][0], pairs[p][1], tp, n_in, cnt, rms, rms_all);
    }
}

/*
 * The built-in F gives the models it gave before its SSE2 Sampson pass went through the
 * public residuals hook (po_robust_model.residuals; the engine used a private batch entry
 * before): on two VGG pairs with 50% injected outliers, the F, the inlier count and the
 * statistics of po_ransac_fundamental, and the F of po_refine_fundamental from it (IRLS,
 * which now takes the hook too), as the library of the previous interface gave them.
 * Pinned to 1e-9 relative (the LAPACK and the built-in kernels' builds agree to that).
 */
static void fundamental_batch_hook_same_models(void **state)
{
    static const int pairs[2][2] = {{0, 1}, {2, 5}};
    static const double pinned[2][2][9] = {
        {{2.0104237559209185e-08, 7.3379961482723018e-05, -0.00094529509831296451,
          3.2153242010125456e-05, -1.8225288947211655e-06, 0.38304717184569709,
          -0.00050493779690050588, -0.42338649151622254, 0.82098574163978222},
         {-3.5516354997896354e-07, 7.6396562610948665e-05, -0.0023421644648598879,
          2.9453301447175714e-05, -1.9223954721382431e-06, 0.38425993606038478,
          0.001039270409899082, -0.4246555866897963, 0.81975933157658865}},
        {{5.9772546723115144e-06, -0.00015094457437428159, 0.0065674150193572867,
          -9.1010975607473156e-05, 6.640575900570075e-06, -0.32151210250376339,
          -0.010958831004701778, 0.41014161065969446, 0.85337598342405219},
         {5.9772546723115144e-06, -0.00015094457437428159, 0.0065674150193572867,
          -9.1010975607473156e-05, 6.640575900570075e-06, -0.32151210250376339,
          -0.010958831004701778, 0.41014161065969446, 0.85337598342405219}}};
    static const size_t pinned_in[2] = {299, 173};
    static double x1[3 * 1200], x2[3 * 1200], x3[3 * 1200];
    int p;
    (void)state;
    for (p = 0; p < 2; p++) {
        double F[9], Fr[9], Fgt[9], P1[12], P2[12], big = 0.0;
        char ra[64], rb[64];
        size_t n_in, n, cnt, i;
        po_robust_options opt;
        po_robust_info info;
        tu_rng r;
        n_in = vgg_pairs(pairs[p][0], pairs[p][1], pairs[p][1], x1, x2, x3, 600);
        snprintf(ra, sizeof ra, "vgg/model_house/3D/house.%03d.P", pairs[p][0]);
        snprintf(rb, sizeof rb, "vgg/model_house/3D/house.%03d.P", pairs[p][1]);
        read_P(ra, P1);
        read_P(rb, P2);
        assert_int_equal(po_fundamental_from_projections(P1, P2, Fgt), PO_OK);
        n_in = keep_consistent(Fgt, n_in, x1, x2, x3);
        n = 2 * n_in;
        tu_seed(&r, 61);
        inject_outliers(&r, n_in, n, x1);
        inject_outliers(&r, n_in, n, x2);
        po_robust_options_init(&opt);
        info.size = sizeof info;
        opt.info = &info;
        assert_int_equal(po_ransac_fundamental(n, x1, x2, &opt, F, NULL, &cnt), PO_OK);
        memcpy(Fr, pinned[p][1], sizeof Fr);
#ifndef PORIENT_NO_MALLOC /* po_refine_* allocate (they say PO_EUNSUPPORTED without) */
        memcpy(Fr, F, sizeof F);
        assert_int_equal(po_refine_fundamental(n, x1, x2, PO_MEST_TUKEY, 2.0, 5, Fr), PO_OK);
#endif
        for (i = 0; i < 9; i++)
            big = fmax(big, fabs(pinned[p][0][i]));
        for (i = 0; i < 9; i++) {
            assert_near(F[i], pinned[p][0][i], 1e-9 * big);
            assert_near(Fr[i], pinned[p][1][i], 1e-9 * big);
        }
        assert_int_equal(cnt, pinned_in[p]);
        assert_int_equal(info.n_inliers, cnt);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(fundamental_outlier_levels),
        cmocka_unit_test(fundamental_prosac_stops_early),
        cmocka_unit_test(fundamental_reproducible),
        cmocka_unit_test(fundamental_reproducible_long),
        cmocka_unit_test(fundamental_bound_follows_lo),
        cmocka_unit_test(fundamental_dominant_plane),
        cmocka_unit_test(fundamental_degenerate_input),
        cmocka_unit_test(fundamental_vgg),
        cmocka_unit_test(fundamental_batch_hook_same_models),
    };
    return cmocka_run_group_tests_name("model_f", tests, NULL, NULL);
}
