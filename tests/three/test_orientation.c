/*
 * Three images, DE §5.2.3 / §5.3: the oriented triplet from T and K (src/three/orientation.c),
 * the Euclidean estimate (src/three/euclidean.c).
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "porient.h"
#include "testutil.h"
#include "three_fixtures.h"

static corr g_corr; /* large: not on the stack */

static void orientation_exact(void **state)
{
    tu_rng r;
    int trial;
    (void)state;
    tu_seed(&r, 561);
    for (trial = 0; trial < 10; trial++) {
        scene s;
        double T[27], X[4 * 20], x1[3 * 20], x2[3 * 20], R2[9], R3[9], X02[3], X03[3];
        double Rt2[9], Rt3[9], B2[3], B3[3], b = 0.0;
        int i, j, n;
        make_scene(&r, trial % 2, &s);
        true_tensor(&s, T);
        random_points(&r, 20, X);
        for (n = 0; n < 20; n++) {
            project(s.P[0], X + 4 * n, x1 + 3 * n);
            project(s.P[1], X + 4 * n, x2 + 3 * n);
        }
        assert_int_equal(po_trifocal_orientation(T, s.K[0], s.K[1], s.K[2], 20, x1, x2, R2,
                                                 X02, R3, X03), PO_OK);
        /* truth in camera 1's frame: R_k R1ᵀ, R1 (X0_k − X0_1) / |X0_2 − X0_1| */
        for (i = 0; i < 3; i++)
            for (j = 0; j < 3; j++) {
                int m;
                Rt2[3 * i + j] = Rt3[3 * i + j] = 0.0;
                for (m = 0; m < 3; m++) {
                    Rt2[3 * i + j] += s.R[1][3 * i + m] * s.R[0][3 * j + m];
                    Rt3[3 * i + j] += s.R[2][3 * i + m] * s.R[0][3 * j + m];
                }
            }
        for (i = 0; i < 3; i++) {
            B2[i] = B3[i] = 0.0;
            for (j = 0; j < 3; j++) {
                B2[i] += s.R[0][3 * i + j] * (s.C[1][j] - s.C[0][j]);
                B3[i] += s.R[0][3 * i + j] * (s.C[2][j] - s.C[0][j]);
            }
            b += B2[i] * B2[i];
        }
        b = sqrt(b);
        for (i = 0; i < 3; i++) {
            B2[i] /= b;
            B3[i] /= b;
        }
        assert_vec_near(R2, Rt2, 9, 1e-9);
        assert_vec_near(R3, Rt3, 9, 1e-9);
        assert_vec_near(X02, B2, 3, 1e-9);
        assert_vec_near(X03, B3, 3, 1e-9);
        /* the tensor's sign does not matter */
        for (i = 0; i < 27; i++)
            T[i] = -T[i];
        assert_int_equal(po_trifocal_orientation(T, s.K[0], s.K[1], s.K[2], 20, x1, x2, R2,
                                                 X02, R3, X03), PO_OK);
        assert_vec_near(X03, B3, 3, 1e-9);
    }
}

static void orientation_bad_input(void **state)
{
    tu_rng r;
    scene s;
    double T[27], X[8], x1[6], x2[6], R2[9], R3[9], X02[3] = {3, 3, 3}, X03[3], K[9] = {0};
    int n, i;
    (void)state;
    tu_seed(&r, 562);
    make_scene(&r, 0, &s);
    true_tensor(&s, T);
    random_points(&r, 2, X);
    /* the second point mirrored through camera 1's centre: behind both cameras */
    for (i = 0; i < 3; i++)
        X[4 + i] = 2.0 * s.C[0][i] - X[4 + i];
    for (n = 0; n < 2; n++) {
        project(s.P[0], X + 4 * n, x1 + 3 * n);
        project(s.P[1], X + 4 * n, x2 + 3 * n);
    }
    assert_int_equal(po_trifocal_orientation(NULL, s.K[0], s.K[1], s.K[2], 1, x1, x2, R2, X02,
                                             R3, X03), PO_EINVAL);
    assert_int_equal(po_trifocal_orientation(T, s.K[0], s.K[1], s.K[2], 1, NULL, x2, R2, X02,
                                             R3, X03), PO_EINVAL);
    assert_int_equal(po_trifocal_orientation(T, s.K[0], s.K[1], s.K[2], 1, x1, x2, R2, NULL,
                                             R3, X03), PO_EINVAL);
    assert_int_equal(po_trifocal_orientation(T, s.K[0], s.K[1], s.K[2], 0, x1, x2, R2, X02,
                                             R3, X03), PO_ETOOFEW);
    assert_int_equal(po_trifocal_orientation(T, K, s.K[1], s.K[2], 1, x1, x2, R2, X02, R3,
                                             X03), PO_EDEGENERATE);
    /* one point in front, one behind: no majority */
    assert_int_equal(po_trifocal_orientation(T, s.K[0], s.K[1], s.K[2], 2, x1, x2, R2, X02,
                                             R3, X03), PO_ECHEIRALITY);
    x1[1] = NAN;
    assert_int_equal(po_trifocal_orientation(T, s.K[0], s.K[1], s.K[2], 2, x1, x2, R2, X02,
                                             R3, X03), PO_ENONFINITE);
    memset(T, 0, sizeof T);
    x1[1] = 1.0;
    assert_int_equal(po_trifocal_orientation(T, s.K[0], s.K[1], s.K[2], 1, x1, x2, R2, X02,
                                             R3, X03), PO_EDEGENERATE);
    assert_near(X02[0], 3, 0);
}

/* the Euclidean tensor: exact data stays exact; with noise it is metric (its orientation
 * is the returned one) and transfers better than the projective estimates */
static void euclidean_estimate(void **state)
{
    tu_rng r;
    int col;
    (void)state;
    tu_seed(&r, 571);
    for (col = 0; col < 2; col++) {
        scene s;
        double T[27], Te[27], Ta[27], Tl[27], R2[9], X02[3], R3[9], X03[3];
        double Q2[9], Y02[3], Q3[9], Y03[3], el, ea, ee;
        static corr test;
        make_scene(&r, col, &s);
        true_tensor(&s, T);
        make_corr(&r, &s, 40, 10, 0.0, &g_corr);
        assert_int_equal(po_trifocal_euclidean(g_corr.np, g_corr.x[0], g_corr.x[1],
                                               g_corr.x[2], g_corr.nl, g_corr.l[0],
                                               g_corr.l[1], g_corr.l[2], s.K[0], s.K[1],
                                               s.K[2], Te, R2, X02, R3, X03), PO_OK);
        assert_up_to_scale(Te, T, 27, 1e-9);
        make_corr(&r, &s, 40, 0, 1.0, &g_corr);
        make_corr(&r, &s, 200, 0, 0.0, &test);
        assert_int_equal(po_trifocal_euclidean(g_corr.np, g_corr.x[0], g_corr.x[1],
                                               g_corr.x[2], 0, NULL, NULL, NULL, s.K[0],
                                               s.K[1], s.K[2], Te, R2, X02, R3, X03), PO_OK);
        assert_int_equal(po_trifocal_orientation(Te, s.K[0], s.K[1], s.K[2], g_corr.np,
                                                 g_corr.x[0], g_corr.x[1], Q2, Y02, Q3, Y03),
                         PO_OK);
        assert_vec_near(Q2, R2, 9, 1e-8);
        assert_vec_near(Y03, X03, 3, 1e-8);
        assert_int_equal(estimate(&g_corr, 0, Tl), PO_OK);
        assert_int_equal(estimate(&g_corr, 1, Ta), PO_OK);
        el = transfer_error(Tl, &test);
        ea = transfer_error(Ta, &test);
        ee = transfer_error(Te, &test);
        print_message("1 px noise, 40 points (%s centres): transfer error on exact points "
                      "%.3f px linear, %.3f algebraic, %.3f Euclidean\n",
                      col ? "collinear" : "general", el, ea, ee);
        assert_true(ee < ea && ee < el);
        /* bad input */
        assert_int_equal(po_trifocal_euclidean(g_corr.np, g_corr.x[0], g_corr.x[1],
                                               g_corr.x[2], 0, NULL, NULL, NULL, NULL,
                                               s.K[1], s.K[2], Te, R2, X02, R3, X03),
                         PO_EINVAL);
        assert_int_equal(po_trifocal_euclidean(0, NULL, NULL, NULL, 13, g_corr.l[0],
                                               g_corr.l[1], g_corr.l[2], s.K[0], s.K[1],
                                               s.K[2], Te, R2, X02, R3, X03), PO_ETOOFEW);
        assert_int_equal(po_trifocal_euclidean(6, g_corr.x[0], g_corr.x[1], g_corr.x[2], 0,
                                               NULL, NULL, NULL, s.K[0], s.K[1], s.K[2], Te,
                                               R2, X02, R3, X03), PO_ETOOFEW);
        s.K[2][4] = NAN;
        assert_int_equal(po_trifocal_euclidean(g_corr.np, g_corr.x[0], g_corr.x[1],
                                               g_corr.x[2], 0, NULL, NULL, NULL, s.K[0],
                                               s.K[1], s.K[2], Te, R2, X02, R3, X03),
                         PO_ENONFINITE);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(orientation_exact),
        cmocka_unit_test(orientation_bad_input),
        cmocka_unit_test(euclidean_estimate),
    };
    return cmocka_run_group_tests_name("orientation", tests, NULL, NULL);
}
