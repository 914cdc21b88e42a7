/*
 * The built-in robust E (src/models/model_e.c): 5-point samples, the LM refit.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "porient.h"
#include "testutil.h"
#include "models_fixtures.h"

static double norm9(const double *v)
{
    return sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2] + v[3] * v[3] + v[4] * v[4] +
                v[5] * v[5] + v[6] * v[6] + v[7] * v[7] + v[8] * v[8]);
}

static const double levels[] = {0.0, 0.3, 0.6, 0.8};

static void essential_outlier_levels(void **state)
{
    static scene s;
    static double y1[3 * 1200], y2[3 * 1200];
    size_t k, n = 400;
    (void)state;
    for (k = 0; k < 4; k++) {
        double E[9], Eall[9], F[9], Fall[9], Ft[9], Ki[9], r2[1200], q[1200], e, e_all;
        unsigned char mask[1200];
        size_t n_in = (size_t)((1.0 - levels[k]) * (double)n + 0.5), cnt;
        po_robust_options opt;
        tu_rng r;
        tu_seed(&r, 300 + k);
        make_scene(&r, &s, n, n_in, 0, 0.5);
        invK(s.K, Ki);
        po_robust_options_init(&opt);
        if (levels[k] > 0.65) {
            make_quality(&r, n, n_in, q);
            opt.quality = q;
        }
        assert_int_equal(po_ransac_essential(n, s.x[0], s.x[1], s.K, s.K, &opt, E, mask, &cnt),
                         PO_OK);
        assert_near(norm9(E), sqrt(2.0), 1e-9);
        assert_int_equal(po_fundamental_from_projections(s.P[0], s.P[1], Ft), PO_OK);
        sampson_r2(Ft, n, s.x[0], s.x[1], r2);
        check_marks(mask, n, n_in, r2, 1.0, 0.93, levels[k] > 0.65 ? 0.96 : 0.99);
        /* accuracy against the same estimator on exactly the true inliers (the linear
         * po_essential_8pt is no yardstick here: its F errs by 0.5–1 px on these scenes,
         * this refit by 0.07–0.15 px) */
        assert_int_equal(po_ransac_essential(n_in, s.x[0], s.x[1], s.K, s.K, NULL, Eall, NULL,
                                             NULL), PO_OK);
        f_of_e(Ki, E, F);
        f_of_e(Ki, Eall, Fall);
        /* at 80% (80 inliers, 320 outliers) four outliers lie within the bands of the true
         * geometry and pull E: measured 1.03 there */
        if (tu_sampson_rms(F, n_in, s.x[0], s.x[1]) >
            (levels[k] > 0.65 ? 1.04 : 1.02) * tu_sampson_rms(Fall, n_in, s.x[0], s.x[1]))
            fail_msg("E at %.0f%%: true-inlier Sampson RMS %.4f vs %.4f", 100 * levels[k],
                     tu_sampson_rms(F, n_in, s.x[0], s.x[1]),
                     tu_sampson_rms(Fall, n_in, s.x[0], s.x[1]));
        tu_project(s.P[0], n_in, s.X, 0, NULL, y1);
        tu_project(s.P[1], n_in, s.X, 0, NULL, y2);
        e = tu_sampson_rms(F, n_in, y1, y2);
        e_all = tu_sampson_rms(Fall, n_in, y1, y2);
        /* at 80% outliers the final Tukey step (c = 3t) takes in the outliers within 3 px:
         * measured 2.3 (0.15 px; 1.45 without the M-estimator) */
        if (e > (levels[k] > 0.65 ? 2.5 : 1.25) * e_all || e > 0.2)
            fail_msg("E at %.0f%%: error %.4f px vs all-inlier %.4f px", 100 * levels[k], e, e_all);
    }
}

/*
 * The precision bound (≥ 99% of the marks true inliers at 0–80% outliers) for F and
 * E on gross outliers: each outlier of make_scene redrawn in image 2 until its Sampson
 * distance to the TRUE geometry exceeds 4t. A uniform outlier within t of the true
 * epipolar line is an inlier of the true model, and one just beyond is marked by an
 * estimate that is off by its own error there: at 70–80% uniform outliers that is 2–4% of
 * the marks (fundamental_outlier_levels), a rate set by the geometry, not the estimator
 * (with a 2t margin, outliers at 2.0–3.0 px from the true geometry were still marked at
 * 70–80%: the Sampson distance of a point far from the model varies with F more than an
 * inlier's). Outliers that violate the geometry by more than 4t are not marked.
 */
static void make_gross(tu_rng *r, scene *s, const double Ft[9], double margin)
{
    double lo[2] = {1e300, 1e300}, hi[2] = {-1e300, -1e300};
    size_t i;
    int k;
    for (i = 0; i < s->n_in; i++)
        for (k = 0; k < 2; k++) {
            lo[k] = fmin(lo[k], s->x[1][3 * i + k]);
            hi[k] = fmax(hi[k], s->x[1][3 * i + k]);
        }
    for (i = s->n_in; i < s->n; i++) {
        double d = 0.0;
        while (po_sampson_distance(Ft, s->x[0] + 3 * i, s->x[1] + 3 * i, &d) == PO_OK &&
               d <= margin) {
            s->x[1][3 * i] = tu_uniform(r, lo[0], hi[0]);
            s->x[1][3 * i + 1] = tu_uniform(r, lo[1], hi[1]);
        }
    }
}

static void fundamental_essential_gross_outliers(void **state)
{
    static const double outl[] = {0.0, 0.3, 0.6, 0.7, 0.8};
    static scene s;
    size_t k, n = 500, wrong_max = 0;
    (void)state;
    for (k = 0; k < 5; k++) {
        double F[9], E[9], Ft[9], r2[1200], q[1200];
        unsigned char mask[1200];
        size_t n_in = (size_t)((1.0 - outl[k]) * (double)n + 0.5), v, i, wrong, tt, tp;
        po_robust_options opt;
        tu_rng r;
        tu_seed(&r, 1300 + k);
        make_scene(&r, &s, n, n_in, 0, 0.5);
        assert_int_equal(po_fundamental_from_projections(s.P[0], s.P[1], Ft), PO_OK);
        make_gross(&r, &s, Ft, 4.0);
        make_quality(&r, n, n_in, q);
        sampson_r2(Ft, n, s.x[0], s.x[1], r2);
        for (v = 0; v < 2; v++) { /* 0: F, 1: E */
            po_robust_options_init(&opt);
            if (outl[k] > 0.65) /* as in fundamental_outlier_levels */
                opt.quality = q;
            if (v == 0)
                assert_int_equal(po_ransac_fundamental(n, s.x[0], s.x[1], &opt, F, mask, NULL),
                                 PO_OK);
            else
                assert_int_equal(po_ransac_essential(n, s.x[0], s.x[1], s.K, s.K, &opt, E,
                                                     mask, NULL), PO_OK);
            /* recall: as many true inliers as the true geometry marks but 3% of n_in (this
             * seed's noise leaves only 93.1% of them within t at 30%; an estimate off by
             * δ ≈ 0.15 px moves the band's edge over the 1-D residuals' density 0.11/px at
             * 2σ: ±3%; measured −1.5% to +1.3%) */
            for (i = 0, tt = 0, tp = 0; i < n_in; i++) {
                tt += r2[i] <= 1.0;
                tp += mask[i] != 0;
            }
            if (tp + 3 * n_in / 100 < tt)
                fail_msg("%s at %.0f%% gross outliers: %zu true inliers marked, the true "
                         "geometry %zu", v ? "E" : "F", 100 * outl[k], tp, tt);
            check_marks(mask, n, n_in, r2, 1.0, 0.90, 0.99);
            for (i = n_in, wrong = 0; i < n; i++)
                wrong += mask[i] != 0;
            if (wrong > wrong_max)
                wrong_max = wrong;
        }
    }
    print_message("gross outliers, F and E at 0-80%%: at most %zu outliers marked\n", wrong_max);
    assert_int_equal(wrong_max, 0); /* measured: none at any level */
}

static void essential_bad_input(void **state)
{
    static scene s;
    double E[9], K0[9] = {0};
    size_t cnt;
    tu_rng r;
    (void)state;
    tu_seed(&r, 310);
    make_scene(&r, &s, 60, 40, 0, 0.5);
    assert_int_equal(po_ransac_essential(4, s.x[0], s.x[1], s.K, s.K, NULL, E, NULL, &cnt),
                     PO_ETOOFEW);
    assert_int_equal(po_ransac_essential(60, s.x[0], s.x[1], NULL, s.K, NULL, E, NULL, &cnt),
                     PO_EINVAL);
    assert_int_equal(po_ransac_essential(60, s.x[0], s.x[1], s.K, K0, NULL, E, NULL, &cnt),
                     PO_EDEGENERATE);
    s.x[0][4] = NAN;
    assert_int_equal(po_ransac_essential(60, s.x[0], s.x[1], s.K, s.K, NULL, E, NULL, &cnt),
                     PO_ENONFINITE);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(essential_outlier_levels),
        cmocka_unit_test(fundamental_essential_gross_outliers),
        cmocka_unit_test(essential_bad_input),
    };
    return cmocka_run_group_tests_name("model_e", tests, NULL, NULL);
}
