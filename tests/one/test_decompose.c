/*
 * One image, DE (13)–(16): P = K R [I | −X0] composed and decomposed (src/one/decompose.c).
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "linalg.h"
#include "one_image_internal.h"
#include "porient.h"
#include "testutil.h"
#include "one_fixtures.h"

static void compose_matches_testutil(void **state)
{
    tu_rng r;
    double K[9], R[9], X0[3], P[12], Q[12];
    int t;
    (void)state;
    tu_seed(&r, 1);
    for (t = 0; t < 20; t++) {
        random_camera(&r, K, R, X0, P);
        po_compose_krx(K, R, X0, Q);
        assert_vec_near(Q, P, 12, 1e-12 * 1e4);
    }
}

static void decompose_round_trip(void **state)
{
    tu_rng r;
    double K[9], R[9], X0[3], P[12], K2[9], R2[9], X2[3], lam;
    int t, k;
    (void)state;
    tu_seed(&r, 2);
    for (t = 0; t < 200; t++) {
        double l0 = (t % 2 ? -1.0 : 1.0) * tu_uniform(&r, 1e-3, 1e3);
        random_camera(&r, K, R, X0, P);
        for (k = 0; k < 12; k++)
            P[k] *= l0;
        assert_int_equal(po_decompose_krx_ex(P, 0, K2, R2, X2, &lam), PO_OK);
        for (k = 0; k < 9; k++) {
            assert_near(K2[k], K[k], 1e-10 * 1500);
            assert_near(R2[k], R[k], 1e-10);
        }
        for (k = 0; k < 3; k++)
            assert_near(X2[k], X0[k], 1e-10 * 8);
        assert_rel(lam, l0, 1e-10);
        assert_true(K2[0] > 0 && K2[4] > 0 && K2[8] == 1.0);
        assert_near(tu_det3(R2), 1.0, 1e-12);
        /* the plain variant gives the same */
        assert_int_equal(po_decompose_krx(P, K2, R2, X2), PO_OK);
        assert_near(K2[1], K[1], 1e-10 * 1500);
    }
}

static void decompose_photogrammetric(void **state)
{
    tu_rng r;
    double K[9], R[9], X0[3], P[12], Kp[9], Rp[9], Xp[3], lam, Q[12], q[5], q2[5];
    int k;
    (void)state;
    tu_seed(&r, 3);
    random_camera(&r, K, R, X0, P);
    for (k = 0; k < 12; k++)
        P[k] *= -2.5;
    assert_int_equal(po_decompose_krx_ex(P, PO_KRX_PHOTOGRAMMETRIC, Kp, Rp, Xp, &lam), PO_OK);
    assert_true(Kp[0] < 0 && Kp[4] < 0 && Kp[8] == 1.0);
    assert_near(tu_det3(Rp), 1.0, 1e-12);
    assert_rel(lam, -2.5, 1e-12);
    /* R' = diag(−1, −1, 1) R: same viewing axis row, x and y flipped */
    for (k = 0; k < 3; k++) {
        assert_near(Rp[k], -R[k], 1e-12);
        assert_near(Rp[3 + k], -R[3 + k], 1e-12);
        assert_near(Rp[6 + k], R[6 + k], 1e-12);
    }
    /* P = λ K' R' [I | −X0] and the same s, m, xH, yH with c' = −c */
    po_compose_krx(Kp, Rp, Xp, Q);
    for (k = 0; k < 12; k++)
        assert_near(lam * Q[k], P[k], 1e-9 * 1e4);
    assert_int_equal(po_calibration_to_params(K, q), PO_OK);
    assert_int_equal(po_calibration_to_params(Kp, q2), PO_OK);
    assert_near(q2[0], -q[0], 1e-9);
    for (k = 1; k < 5; k++)
        assert_near(q2[k], q[k], 1e-9);
}

static void decompose_bad_input(void **state)
{
    double P[12] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0}, K[9], R[9], X0[3], lam = 7;
    double Pinf[12] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0, 1}; /* affine camera: M singular */
    double K0[9];
    (void)state;
    memset(K, 0, sizeof K);
    memcpy(K0, K, sizeof K);
    assert_int_equal(po_decompose_krx(NULL, K, R, X0), PO_EINVAL);
    assert_int_equal(po_decompose_krx(P, NULL, R, X0), PO_EINVAL);
    assert_int_equal(po_decompose_krx_ex(P, 4u, K, R, X0, &lam), PO_EINVAL);
    assert_int_equal(po_decompose_krx(Pinf, K, R, X0), PO_EDEGENERATE);
    assert_memory_equal(K, K0, sizeof K);
    P[5] = NAN;
    assert_int_equal(po_decompose_krx(P, K, R, X0), PO_ENONFINITE);
    P[5] = INFINITY;
    assert_int_equal(po_decompose_krx_ex(P, 0, K, R, X0, &lam), PO_ENONFINITE);
    assert_near(lam, 7, 0);
    memset(P, 0, sizeof P);
    assert_int_equal(po_decompose_krx(P, K, R, X0), PO_EDEGENERATE);
    /* optional outputs NULL */
    {
        double Q[12] = {2, 0, 0, 1, 0, 2, 0, 1, 0, 0, 1, 3};
        assert_int_equal(po_decompose_krx_ex(Q, 0, NULL, NULL, X0, NULL), PO_OK);
        assert_near(X0[2], -3, 1e-15);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(compose_matches_testutil),
        cmocka_unit_test(decompose_round_trip),
        cmocka_unit_test(decompose_photogrammetric),
        cmocka_unit_test(decompose_bad_input),
    };
    return cmocka_run_group_tests_name("decompose", tests, NULL, NULL);
}
