/*
 * EN §3 / DE §3.1.1: K from and to (c, s, m, xH, yH), and rotations (ω-φ-κ,
 * quaternion, axis-angle): round trips, the documented sequence and direction checked
 * against elementary rotations multiplied here, gimbal lock, bad input.
 */
#include <string.h>

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

#include "porient.h"
#include "testutil.h"

static void elementary(int axis, double a, double E[9])
{
    int i = (axis + 1) % 3, j = (axis + 2) % 3;
    memset(E, 0, 9 * sizeof(double));
    E[4 * axis] = 1;
    E[4 * i] = cos(a);
    E[3 * i + j] = -sin(a);
    E[3 * j + i] = sin(a);
    E[4 * j] = cos(a);
}

static void calibration_round_trip(void **state)
{
    tu_rng r;
    double K[9], q[5], K2[9];
    int t, k;
    (void)state;
    tu_seed(&r, 21);
    for (t = 0; t < 50; t++) {
        double c = tu_uniform(&r, 100, 3000), s = tu_uniform(&r, -0.1, 0.1);
        double m = tu_uniform(&r, -0.2, 0.2), xH = tu_uniform(&r, -500, 500);
        double yH = tu_uniform(&r, -500, 500);
        assert_int_equal(po_calibration_from_params(c, s, m, xH, yH, K), PO_OK);
        /* EN (2): K = (1 s xH; 0 1+m yH; 0 0 1) Diag(c, c, 1) */
        assert_near(K[0], c, 0);
        assert_near(K[1], s * c, 1e-12 * c);
        assert_near(K[4], c * (1 + m), 1e-12 * c);
        assert_near(K[2], xH, 0);
        assert_near(K[5], yH, 0);
        assert_true(K[3] == 0 && K[6] == 0 && K[7] == 0 && K[8] == 1);
        /* any scale of K gives the same parameters */
        for (k = 0; k < 9; k++)
            K2[k] = -3.5 * K[k];
        assert_int_equal(po_calibration_to_params(K2, q), PO_OK);
        assert_rel(q[0], c, 1e-13);
        assert_near(q[1], s, 1e-13);
        assert_near(q[2], m, 1e-13);
        assert_rel(q[3], xH, 1e-13);
        assert_rel(q[4], yH, 1e-13);
    }
}

static void calibration_bad_input(void **state)
{
    double K[9] = {0}, q[5] = {0}, q0[5] = {0};
    double Kl[9] = {1000, 0, 300, 1, 1000, 200, 0, 0, 1};
    (void)state;
    assert_int_equal(po_calibration_from_params(1000, 0, 0, 0, 0, NULL), PO_EINVAL);
    assert_int_equal(po_calibration_from_params(NAN, 0, 0, 0, 0, K), PO_ENONFINITE);
    assert_int_equal(po_calibration_from_params(1, INFINITY, 0, 0, 0, K), PO_ENONFINITE);
    assert_int_equal(po_calibration_from_params(0, 0, 0, 0, 0, K), PO_EDEGENERATE);
    assert_int_equal(po_calibration_from_params(1, 0, -1, 0, 0, K), PO_EDEGENERATE);
    assert_int_equal(po_calibration_to_params(NULL, q), PO_EINVAL);
    assert_int_equal(po_calibration_to_params(Kl, NULL), PO_EINVAL);
    assert_int_equal(po_calibration_to_params(Kl, q), PO_EDEGENERATE); /* K21 ≠ 0 */
    Kl[3] = 0;
    Kl[8] = 0;
    assert_int_equal(po_calibration_to_params(Kl, q), PO_EDEGENERATE); /* K33 = 0 */
    Kl[8] = 1;
    Kl[0] = 0;
    assert_int_equal(po_calibration_to_params(Kl, q), PO_EDEGENERATE); /* c = 0 */
    Kl[0] = NAN;
    assert_int_equal(po_calibration_to_params(Kl, q), PO_ENONFINITE);
    assert_memory_equal(q, q0, sizeof q);
}

static void opk_sequence_and_direction(void **state)
{
    /* R = (R_x(ω) R_y(φ) R_z(κ))ᵀ with active elementary rotations */
    double o = 0.3, p = -0.7, k = 1.9, Rx[9], Ry[9], Rz[9], T[9], Rcw[9], R[9];
    int i, j;
    (void)state;
    elementary(0, o, Rx);
    elementary(1, p, Ry);
    elementary(2, k, Rz);
    tu_mat3_mul(Rx, Ry, T);
    tu_mat3_mul(T, Rz, Rcw);
    po_rotation_from_opk(o, p, k, R);
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            assert_near(R[3 * i + j], Rcw[3 * j + i], 1e-15);
    /* active: R_z(π/2) turns the x axis into the y axis */
    elementary(2, M_PI / 2, Rz);
    assert_near(Rz[3], 1.0, 1e-15);
}

static void opk_round_trip_and_gimbal_lock(void **state)
{
    tu_rng r;
    double R[9], R2[9], a[3];
    int t, k;
    (void)state;
    tu_seed(&r, 22);
    for (t = 0; t < 200; t++) {
        double o = tu_uniform(&r, -3.1, 3.1), p = tu_uniform(&r, -1.5, 1.5);
        double ka = tu_uniform(&r, -3.1, 3.1);
        po_rotation_from_opk(o, p, ka, R);
        assert_int_equal(po_rotation_to_opk(R, a), PO_OK);
        assert_near(a[0], o, 1e-12);
        assert_near(a[1], p, 1e-12);
        assert_near(a[2], ka, 1e-12);
    }
    /* gimbal lock φ = ±π/2: κ = 0 by convention, and the angles still give R */
    for (t = 0; t < 20; t++) {
        double p = (t % 2 ? 1 : -1) * M_PI / 2;
        po_rotation_from_opk(tu_uniform(&r, -3, 3), p, tu_uniform(&r, -3, 3), R);
        assert_int_equal(po_rotation_to_opk(R, a), PO_OK);
        assert_near(a[2], 0, 0);
        assert_near(a[1], p, 1e-7);
        po_rotation_from_opk(a[0], a[1], a[2], R2);
        for (k = 0; k < 9; k++)
            assert_near(R2[k], R[k], 1e-12);
    }
}

static void quaternion_round_trip(void **state)
{
    tu_rng r;
    double q[4], q2[4], R[9], R2[9], Rr[9];
    int t, k;
    (void)state;
    tu_seed(&r, 23);
    for (t = 0; t < 200; t++) {
        double n = 0;
        for (k = 0; k < 4; k++) {
            q[k] = tu_gauss(&r);
            n += q[k] * q[k];
        }
        if (t < 4) { /* the four branches of Shepperd's method near 180° */
            for (k = 0; k < 4; k++)
                q[k] = k == t ? 1.0 : 1e-3 * q[k];
            n = 0;
            for (k = 0; k < 4; k++)
                n += q[k] * q[k];
        }
        n = sqrt(n);
        assert_int_equal(po_rotation_from_quaternion(q, R), PO_OK);
        assert_int_equal(po_rotation_to_quaternion(R, q2), PO_OK);
        assert_true(q2[0] >= 0);
        assert_up_to_scale(q2, q, 4, 1e-12);
        /* w first: the rotation about z by θ is q = (cos θ/2, 0, 0, sin θ/2) */
        tu_random_rotation(&r, Rr);
        assert_int_equal(po_rotation_to_quaternion(Rr, q2), PO_OK);
        assert_int_equal(po_rotation_from_quaternion(q2, R2), PO_OK);
        for (k = 0; k < 9; k++)
            assert_near(R2[k], Rr[k], 1e-12);
    }
    {
        double qz[4] = {cos(0.25), 0, 0, sin(0.25)}, Rz[9];
        elementary(2, 0.5, Rz);
        assert_int_equal(po_rotation_from_quaternion(qz, R), PO_OK);
        for (k = 0; k < 9; k++)
            assert_near(R[k], Rz[k], 1e-15);
    }
}

static void axis_angle_round_trip(void **state)
{
    tu_rng r;
    double v[3], v2[3], R[9], R2[9], E[9];
    int t, k;
    (void)state;
    tu_seed(&r, 24);
    for (t = 0; t < 300; t++) {
        double n = 0, theta;
        for (k = 0; k < 3; k++) {
            v[k] = tu_gauss(&r);
            n += v[k] * v[k];
        }
        n = sqrt(n);
        /* angles over the whole range, including tiny ones and ones close to π */
        theta = t < 50 ? pow(10.0, -1 - t / 5.0) : t < 100 ? M_PI - pow(10.0, -1 - (t - 50) / 6.0)
                                                          : tu_uniform(&r, 0, M_PI);
        for (k = 0; k < 3; k++)
            v[k] *= theta / n;
        po_rotation_from_axis_angle(v, R);
        assert_int_equal(po_rotation_to_axis_angle(R, v2), PO_OK);
        for (k = 0; k < 3; k++)
            assert_near(v2[k], v[k], 1e-9);
        po_rotation_from_axis_angle(v2, R2);
        for (k = 0; k < 9; k++)
            assert_near(R2[k], R[k], 1e-14);
    }
    /* Rodrigues against an elementary rotation: r = (0, 0.8, 0) is R_y(0.8) */
    v[0] = 0; v[1] = 0.8; v[2] = 0;
    po_rotation_from_axis_angle(v, R);
    elementary(1, 0.8, E);
    for (k = 0; k < 9; k++)
        assert_near(R[k], E[k], 1e-15);
    /* exactly π */
    v[0] = M_PI; v[1] = 0; v[2] = 0;
    po_rotation_from_axis_angle(v, R);
    assert_int_equal(po_rotation_to_axis_angle(R, v2), PO_OK);
    assert_near(fabs(v2[0]), M_PI, 1e-12);
    /* identity */
    v[0] = v[1] = v[2] = 0;
    po_rotation_from_axis_angle(v, R);
    assert_int_equal(po_rotation_to_axis_angle(R, v2), PO_OK);
    assert_near(fabs(v2[0]) + fabs(v2[1]) + fabs(v2[2]), 0, 0);
}

static void rotation_bad_input(void **state)
{
    double R[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1}, a[3] = {0}, q[4] = {0, 0, 0, 0};
    double M[9] = {1, 0, 0, 0, 1, 0, 0, 0, -1}, S[9] = {2, 0, 0, 0, 1, 0, 0, 0, 1};
    (void)state;
    assert_int_equal(po_rotation_to_opk(NULL, a), PO_EINVAL);
    assert_int_equal(po_rotation_to_opk(R, NULL), PO_EINVAL);
    assert_int_equal(po_rotation_to_opk(M, a), PO_EINVAL); /* det −1 */
    assert_int_equal(po_rotation_to_quaternion(S, q), PO_EINVAL); /* not orthonormal */
    assert_int_equal(po_rotation_to_axis_angle(M, a), PO_EINVAL);
    assert_int_equal(po_rotation_to_axis_angle(R, NULL), PO_EINVAL);
    assert_int_equal(po_rotation_to_quaternion(NULL, q), PO_EINVAL);
    assert_int_equal(po_rotation_from_quaternion(q, R), PO_EDEGENERATE);
    assert_int_equal(po_rotation_from_quaternion(NULL, R), PO_EINVAL);
    assert_int_equal(po_rotation_from_quaternion(q, NULL), PO_EINVAL);
    q[2] = NAN;
    assert_int_equal(po_rotation_from_quaternion(q, R), PO_ENONFINITE);
    R[4] = NAN;
    assert_int_equal(po_rotation_to_opk(R, a), PO_ENONFINITE);
    assert_int_equal(po_rotation_to_quaternion(R, q), PO_ENONFINITE);
    assert_int_equal(po_rotation_to_axis_angle(R, a), PO_ENONFINITE);
    assert_true(a[0] == 0 && a[1] == 0 && a[2] == 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(calibration_round_trip),
        cmocka_unit_test(calibration_bad_input),
        cmocka_unit_test(opk_sequence_and_direction),
        cmocka_unit_test(opk_round_trip_and_gimbal_lock),
        cmocka_unit_test(quaternion_round_trip),
        cmocka_unit_test(axis_angle_round_trip),
        cmocka_unit_test(rotation_bad_input),
    };
    return cmocka_run_group_tests_name("camera", tests, NULL, NULL);
}
