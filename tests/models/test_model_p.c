/*
 * The built-in robust DLT (src/models/model_p.c).
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "porient.h"
#include "testutil.h"
#include "models_fixtures.h"

static const double levels[] = {0.0, 0.3, 0.6, 0.8};

static double reproj_r2(const double P[12], const double *X, const double *x)
{
    double y[3];
    int i;
    for (i = 0; i < 3; i++)
        y[i] = P[4 * i] * X[0] + P[4 * i + 1] * X[1] + P[4 * i + 2] * X[2] + P[4 * i + 3] * X[3];
    return (y[0] / y[2] - x[0]) * (y[0] / y[2] - x[0]) + (y[1] / y[2] - x[1]) * (y[1] / y[2] - x[1]);
}

static void dlt_outlier_levels(void **state)
{
    static scene s;
    static double y[3 * 1200];
    size_t k, n = 400;
    (void)state;
    for (k = 0; k < 4; k++) {
        double P[12], Pall[12], r2[1200], q[1200], e, e_all;
        unsigned char mask[1200];
        size_t n_in = (size_t)((1.0 - levels[k]) * (double)n + 0.5), cnt, i;
        po_robust_options opt;
        tu_rng r;
        tu_seed(&r, 400 + k);
        make_scene(&r, &s, n, n_in, 0, 0.5);
        /* outliers: wrong image points for the object points */
        po_robust_options_init(&opt);
        if (levels[k] > 0.65) {
            make_quality(&r, n, n_in, q);
            opt.quality = q;
        }
        assert_int_equal(po_ransac_dlt(n, s.x[0], s.X, &opt, P, mask, &cnt), PO_OK);
        for (i = 0; i < n; i++)
            r2[i] = reproj_r2(s.P[0], s.X + 4 * i, s.x[0] + 3 * i);
        check_marks(mask, n, n_in, r2, 1.0, 0.84, 0.99);
        assert_int_equal(po_dlt(n_in, s.x[0], s.X, Pall), PO_OK);
        if (tu_reproj_rms(P, n_in, s.X, s.x[0]) > 1.02 * tu_reproj_rms(Pall, n_in, s.X, s.x[0]))
            fail_msg("P at %.0f%%: true-inlier reprojection RMS %.4f vs %.4f", 100 * levels[k],
                     tu_reproj_rms(P, n_in, s.X, s.x[0]), tu_reproj_rms(Pall, n_in, s.X, s.x[0]));
        tu_project(s.P[0], n_in, s.X, 0, NULL, y);
        e = tu_reproj_rms(P, n_in, s.X, y);
        e_all = tu_reproj_rms(Pall, n_in, s.X, y);
        if (e > 1.25 * e_all)
            fail_msg("P at %.0f%%: error %.4f px vs all-inlier %.4f px", 100 * levels[k], e, e_all);
    }
}

static void dlt_bad_input(void **state)
{
    static scene s;
    double P[12];
    size_t cnt, i;
    tu_rng r;
    (void)state;
    tu_seed(&r, 410);
    make_scene(&r, &s, 60, 60, 60, 0.5); /* coplanar object points: the DLT is degenerate */
    assert_int_equal(po_ransac_dlt(60, s.x[0], s.X, NULL, P, NULL, &cnt), PO_EDEGENERATE);
    assert_int_equal(po_ransac_dlt(5, s.x[0], s.X, NULL, P, NULL, &cnt), PO_ETOOFEW);
    assert_int_equal(po_ransac_dlt(60, s.x[0], NULL, NULL, P, NULL, &cnt), PO_EINVAL);
    s.X[9] = INFINITY;
    assert_int_equal(po_ransac_dlt(60, s.x[0], s.X, NULL, P, NULL, &cnt), PO_ENONFINITE);
    for (i = 0; i < 60; i++) { /* duplicates */
        memcpy(s.X + 4 * i, s.X, 4 * sizeof(double));
        memcpy(s.x[0] + 3 * i, s.x[0], 3 * sizeof(double));
    }
    assert_int_equal(po_ransac_dlt(60, s.x[0], s.X, NULL, P, NULL, &cnt), PO_EDEGENERATE);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(dlt_outlier_levels),
        cmocka_unit_test(dlt_bad_input),
    };
    return cmocka_run_group_tests_name("model_p", tests, NULL, NULL);
}
