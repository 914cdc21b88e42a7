/*
 * The built-in robust trifocal tensor (src/models/model_t.c).
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "porient.h"
#include "testutil.h"
#include "models_fixtures.h"

static const double levels[] = {0.0, 0.3, 0.6, 0.8};

/* the trifocal tensor: transfer error with noise in three images (σ = 0.5 px each) is about
 * 1 px RMS, so the threshold is 2 px here (t = 1 px would keep under half the inliers) */
static void trifocal_outlier_levels(void **state)
{
    static scene s;
    static double y1[3 * 1200], y2[3 * 1200], y3[3 * 1200];
    size_t k, n = 400;
    (void)state;
    for (k = 0; k < 4; k++) {
        double T[27], Tall[27], Tt[27], r2[1200], q[1200], e, e_all, y[3];
        unsigned char mask[1200];
        size_t n_in = (size_t)((1.0 - levels[k]) * (double)n + 0.5), cnt, i;
        po_robust_options opt;
        tu_rng r;
        tu_seed(&r, 500 + k);
        make_scene(&r, &s, n, n_in, 0, 0.5);
        assert_int_equal(po_trifocal_from_projections(s.P[0], s.P[1], s.P[2], Tt), PO_OK);
        po_robust_options_init(&opt);
        opt.threshold = 2.0;
        if (levels[k] > 0.65) {
            make_quality(&r, n, n_in, q);
            opt.quality = q;
        }
        assert_int_equal(po_ransac_trifocal(n, s.x[0], s.x[1], s.x[2], &opt, T, mask, &cnt),
                         PO_OK);
        for (i = 0; i < n; i++) {
            r2[i] = HUGE_VAL;
            if (po_trifocal_transfer(Tt, s.x[0] + 3 * i, s.x[1] + 3 * i, y) == PO_OK)
                r2[i] = (y[0] / y[2] - s.x[2][3 * i]) * (y[0] / y[2] - s.x[2][3 * i]) +
                        (y[1] / y[2] - s.x[2][3 * i + 1]) * (y[1] / y[2] - s.x[2][3 * i + 1]);
        }
        check_marks(mask, n, n_in, r2, 2.0, 0.84, 0.99);
        assert_int_equal(po_trifocal_linear(n_in, s.x[0], s.x[1], s.x[2], 0, NULL, NULL, NULL,
                                            Tall), PO_OK);
        if (transfer_rms(T, n_in, s.x[0], s.x[1], s.x[2]) >
            1.02 * transfer_rms(Tall, n_in, s.x[0], s.x[1], s.x[2]))
            fail_msg("T at %.0f%%: true-inlier transfer RMS %.4f vs %.4f", 100 * levels[k],
                     transfer_rms(T, n_in, s.x[0], s.x[1], s.x[2]),
                     transfer_rms(Tall, n_in, s.x[0], s.x[1], s.x[2]));
        tu_project(s.P[0], n_in, s.X, 0, NULL, y1);
        tu_project(s.P[1], n_in, s.X, 0, NULL, y2);
        tu_project(s.P[2], n_in, s.X, 0, NULL, y3);
        e = transfer_rms(T, n_in, y1, y2, y3);
        e_all = transfer_rms(Tall, n_in, y1, y2, y3);
        if (e > 1.25 * e_all)
            fail_msg("T at %.0f%%: error %.4f px vs all-inlier %.4f px", 100 * levels[k], e, e_all);
    }
}

static void trifocal_bad_input(void **state)
{
    static scene s;
    double T[27];
    size_t cnt, i;
    tu_rng r;
    (void)state;
    tu_seed(&r, 510);
    make_scene(&r, &s, 60, 40, 0, 0.5);
    assert_int_equal(po_ransac_trifocal(6, s.x[0], s.x[1], s.x[2], NULL, T, NULL, &cnt),
                     PO_ETOOFEW);
    assert_int_equal(po_ransac_trifocal(60, s.x[0], NULL, s.x[2], NULL, T, NULL, &cnt),
                     PO_EINVAL);
    for (i = 0; i < 60; i++) {
        memcpy(s.x[0] + 3 * i, s.x[0], 3 * sizeof(double));
        memcpy(s.x[1] + 3 * i, s.x[1], 3 * sizeof(double));
        memcpy(s.x[2] + 3 * i, s.x[2], 3 * sizeof(double));
    }
    assert_int_equal(po_ransac_trifocal(60, s.x[0], s.x[1], s.x[2], NULL, T, NULL, &cnt),
                     PO_EDEGENERATE);
    s.x[2][0] = NAN;
    assert_int_equal(po_ransac_trifocal(60, s.x[0], s.x[1], s.x[2], NULL, T, NULL, &cnt),
                     PO_ENONFINITE);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(trifocal_outlier_levels),
        cmocka_unit_test(trifocal_bad_input),
    };
    return cmocka_run_group_tests_name("model_t", tests, NULL, NULL);
}
