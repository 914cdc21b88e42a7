/*
 * Three images, EN §6.1 / DE §5.1: the tensor from projections, the transfer of points and
 * lines, the trilinear residuals (src/three/trifocal.c).
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "porient.h"
#include "testutil.h"
#include "three_fixtures.h"

static double absmax(const double *v, int n)
{
    double m = 0.0;
    int i;
    for (i = 0; i < n; i++)
        if (fabs(v[i]) > m)
            m = fabs(v[i]);
    return m;
}

static double det4(const double *a, const double *b, const double *c, const double *d)
{
    /* Laplace expansion along the rows of the 4×4 matrix with rows a, b, c, d */
    double M[16];
    int i;
    double s = 0.0;
    for (i = 0; i < 4; i++) {
        M[i] = a[i]; M[4 + i] = b[i]; M[8 + i] = c[i]; M[12 + i] = d[i];
    }
    for (i = 0; i < 4; i++) {
        double m[9];
        int r, cc, k = 0;
        for (r = 1; r < 4; r++)
            for (cc = 0; cc < 4; cc++)
                if (cc != i)
                    m[k++] = M[4 * r + cc];
        s += (i % 2 ? -1.0 : 1.0) * M[i] *
             (m[0] * (m[4] * m[8] - m[5] * m[7]) - m[1] * (m[3] * m[8] - m[5] * m[6]) +
              m[2] * (m[3] * m[7] - m[4] * m[6]));
    }
    return s;
}

/* Hartley & Zisserman (17.12): T_i^{qr} = (−1)^{i+1} det[~a^i; b^q; c^r], ~a^i = P1 without
 * row i; the rows (i+1, i+2) in cyclic order absorb the sign */
static void hz_tensor(const double P1[12], const double P2[12], const double P3[12],
                      double T[27])
{
    int i, q, r;
    for (i = 0; i < 3; i++)
        for (q = 0; q < 3; q++)
            for (r = 0; r < 3; r++)
                T[9 * i + 3 * q + r] = det4(P1 + 4 * ((i + 1) % 3), P1 + 4 * ((i + 2) % 3),
                                            P2 + 4 * q, P3 + 4 * r);
}

/* camera [I|0] and the other two transformed by H with P1 H = [I|0] */

static void from_projections_equals_hz(void **state)
{
    tu_rng r;
    int trial;
    (void)state;
    tu_seed(&r, 501);
    for (trial = 0; trial < 20; trial++) {
        scene s;
        double T[27], H[27];
        make_scene(&r, trial % 2, &s);
        true_tensor(&s, T);
        hz_tensor(s.P[0], s.P[1], s.P[2], H);
        assert_up_to_scale(T, H, 27, 1e-12);
    }
}

static void canonical_is_eq5_with_sign(void **state)
{
    tu_rng r;
    scene s;
    double T[27], H[27], E[27];
    int i, j, k;
    (void)state;
    tu_seed(&r, 502);
    make_scene(&r, 0, &s);
    assert_int_equal(po_trifocal_from_projections(I34, s.P[1], s.P[2], T), PO_OK);
    hz_tensor(I34, s.P[1], s.P[2], H);
    /* EN (5) literally: T_ijk = r_ji s_k4 − r_j4 s_ki, unscaled, and H&Z's form equal to it
     * with sign (same tensor, not just up to scale) */
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            for (k = 0; k < 3; k++)
                E[9 * i + 3 * j + k] = s.P[1][4 * j + i] * s.P[2][4 * k + 3] -
                                       s.P[1][4 * j + 3] * s.P[2][4 * k + i];
    for (i = 0; i < 27; i++) {
        assert_near(T[i], E[i], 1e-14 * absmax(E, 27));
        assert_near(H[i], E[i], 1e-12 * absmax(E, 27));
    }
}

static void from_projections_bad_input(void **state)
{
    tu_rng r;
    scene s;
    double T[27], keep[27], P[12];
    (void)state;
    tu_seed(&r, 503);
    make_scene(&r, 0, &s);
    memset(keep, 0, sizeof keep);
    memcpy(T, keep, sizeof T);
    assert_int_equal(po_trifocal_from_projections(NULL, s.P[1], s.P[2], T), PO_EINVAL);
    assert_int_equal(po_trifocal_from_projections(s.P[0], NULL, s.P[2], T), PO_EINVAL);
    assert_int_equal(po_trifocal_from_projections(s.P[0], s.P[1], NULL, T), PO_EINVAL);
    assert_int_equal(po_trifocal_from_projections(s.P[0], s.P[1], s.P[2], NULL), PO_EINVAL);
    memcpy(P, s.P[2], sizeof P);
    P[5] = NAN;
    assert_int_equal(po_trifocal_from_projections(s.P[0], s.P[1], P, T), PO_ENONFINITE);
    /* an affine-at-infinity P1 (singular left 3×3) is not a finite camera */
    memcpy(P, s.P[0], sizeof P);
    P[8] = P[0] + P[4]; P[9] = P[1] + P[5]; P[10] = P[2] + P[6];
    assert_int_equal(po_trifocal_from_projections(P, s.P[1], s.P[2], T), PO_EDEGENERATE);
    assert_memory_equal(T, keep, sizeof T);
}

static void point_transfer_exact(void **state)
{
    tu_rng r;
    int col;
    (void)state;
    tu_seed(&r, 511);
    for (col = 0; col < 2; col++) {
        scene s;
        double T[27], X[4 * 60];
        size_t n;
        make_scene(&r, col, &s);
        true_tensor(&s, T);
        random_points(&r, 60, X);
        if (!col) {
            /* points in the trifocal plane, where intersecting epipolar lines fails */
            double e1[3], e2[3];
            int i;
            for (i = 0; i < 3; i++) {
                e1[i] = s.C[1][i] - s.C[0][i];
                e2[i] = s.C[2][i] - s.C[0][i];
            }
            for (n = 0; n < 10; n++) {
                double a = tu_uniform(&r, 2.0, 4.0), b = tu_uniform(&r, 2.0, 4.0);
                for (i = 0; i < 3; i++)
                    X[4 * n + i] = s.C[0][i] + a * e1[i] + b * e2[i];
            }
        }
        for (n = 0; n < 60; n++) {
            double x1[3], x2[3], x3[3], y[3];
            project(s.P[0], X + 4 * n, x1);
            project(s.P[1], X + 4 * n, x2);
            project(s.P[2], X + 4 * n, x3);
            assert_int_equal(po_trifocal_transfer(T, x1, x2, y), PO_OK);
            assert_near(y[2], 1.0, 0.0);
            assert_near(y[0], x3[0], 1e-8);
            assert_near(y[1], x3[1], 1e-8);
        }
    }
}

static void point_transfer_bad_input(void **state)
{
    tu_rng r;
    scene s;
    double T[27], X[4], x1[3], x2[3], y[3] = {7, 7, 7}, Z[27] = {0}, e[4];
    int i;
    (void)state;
    tu_seed(&r, 512);
    make_scene(&r, 0, &s);
    true_tensor(&s, T);
    random_points(&r, 1, X);
    project(s.P[0], X, x1);
    project(s.P[1], X, x2);
    assert_int_equal(po_trifocal_transfer(NULL, x1, x2, y), PO_EINVAL);
    assert_int_equal(po_trifocal_transfer(T, NULL, x2, y), PO_EINVAL);
    assert_int_equal(po_trifocal_transfer(T, x1, NULL, y), PO_EINVAL);
    assert_int_equal(po_trifocal_transfer(T, x1, x2, NULL), PO_EINVAL);
    x2[1] = INFINITY;
    assert_int_equal(po_trifocal_transfer(T, x1, x2, y), PO_ENONFINITE);
    project(s.P[1], X, x2);
    assert_int_equal(po_trifocal_transfer(Z, x1, x2, y), PO_EDEGENERATE);
    /* x1 at the epipole of image 1 (image of camera 2's centre): no epipolar line */
    for (i = 0; i < 3; i++)
        e[i] = s.P[0][4 * i] * s.C[1][0] + s.P[0][4 * i + 1] * s.C[1][1] +
               s.P[0][4 * i + 2] * s.C[1][2] + s.P[0][4 * i + 3];
    assert_int_equal(po_trifocal_transfer(T, e, x2, y), PO_EDEGENERATE);
    assert_near(y[0], 7, 0);
    assert_near(y[2], 7, 0);
}

static void project_line(const double P[12], const double X[4], const double Y[4], double l[3])
{
    double x[3], y[3];
    project(P, X, x);
    project(P, Y, y);
    cross(x, y, l);
}

static void line_transfer_exact_and_exceptions(void **state)
{
    tu_rng r;
    int col;
    (void)state;
    tu_seed(&r, 521);
    for (col = 0; col < 2; col++) {
        scene s;
        double T[27], X[8], l[3][3], l1[3] = {5, 5, 5}, Y[4];
        int n, i;
        make_scene(&r, col, &s);
        true_tensor(&s, T);
        for (n = 0; n < 40; n++) {
            random_points(&r, 2, X);
            for (i = 0; i < 3; i++)
                project_line(s.P[i], X, X + 4, l[i]);
            assert_int_equal(po_trifocal_transfer_line(T, l[1], l[2], l1), PO_OK);
            assert_up_to_scale(l1, l[0], 3, 1e-12);
        }
        /* the 3D line through O' (camera 1's centre): l2, l3 pass through the epipoles */
        for (i = 0; i < 3; i++)
            project_line(s.P[i], X, s.C[0], l[i]);
        memcpy(Y, l1, sizeof l1);
        assert_int_equal(po_trifocal_transfer_line(T, l[1], l[2], l1), PO_EDEGENERATE);
        assert_memory_equal(Y, l1, sizeof l1);
        /* a line in an epipolar plane of cameras 2 and 3: parallel to their base */
        for (i = 0; i < 3; i++)
            Y[i] = X[i] + 2.0 * (s.C[2][i] - s.C[1][i]);
        Y[3] = 1.0;
        for (i = 0; i < 3; i++)
            project_line(s.P[i], X, Y, l[i]);
        assert_int_equal(po_trifocal_transfer_line(T, l[1], l[2], l1), PO_EDEGENERATE);
        /* bad input */
        assert_int_equal(po_trifocal_transfer_line(NULL, l[1], l[2], l1), PO_EINVAL);
        assert_int_equal(po_trifocal_transfer_line(T, NULL, l[2], l1), PO_EINVAL);
        assert_int_equal(po_trifocal_transfer_line(T, l[1], NULL, l1), PO_EINVAL);
        assert_int_equal(po_trifocal_transfer_line(T, l[1], l[2], NULL), PO_EINVAL);
        l[2][0] = NAN;
        assert_int_equal(po_trifocal_transfer_line(T, l[1], l[2], l1), PO_ENONFINITE);
    }
}

static void residuals_vanish_and_match_determinants(void **state)
{
    tu_rng r;
    scene s;
    double T[27], X[8], ratio_p = 0.0, ratio_l = 0.0;
    int n, i;
    (void)state;
    tu_seed(&r, 531);
    make_scene(&r, 0, &s);
    /* P1 = [I|0] so that the tensor forms and the determinant forms share one scale */
    memcpy(s.P[0], I34, sizeof I34);
    true_tensor(&s, T);
    for (n = 0; n < 20; n++) {
        double x[3][3], y[3][3], l[3][3], rp[4], rd[3], rl[3], rdl[3], rpl;
        double ep[4], ed[3], el[3], edl[3], epl;
        random_points(&r, 2, X);
        for (i = 0; i < 3; i++) {
            project(s.P[i], X, x[i]);
            project(s.P[i], X + 4, y[i]);
            cross(x[i], y[i], l[i]);
        }
        /* exact homologous features */
        assert_int_equal(po_trifocal_residual_ppp(T, x[0], x[1], x[2], ep), PO_OK);
        assert_int_equal(po_trifocal_residual_pll(T, x[0], l[1], l[2], &epl), PO_OK);
        assert_int_equal(po_trifocal_residual_lll(T, l[0], l[1], l[2], el), PO_OK);
        assert_int_equal(po_trifocal_residual_det_points(s.P[0], s.P[1], s.P[2], x[0], x[1],
                                                         x[2], ed), PO_OK);
        assert_int_equal(po_trifocal_residual_det_lines(s.P[0], s.P[1], s.P[2], l[0], l[1],
                                                        l[2], edl), PO_OK);
        /* perturbed by pixels (not homologous) */
        x[2][0] += tu_uniform(&r, 1.0, 3.0);
        x[2][1] -= tu_uniform(&r, 1.0, 3.0);
        x[1][1] += tu_uniform(&r, 1.0, 3.0);
        l[0][2] += tu_uniform(&r, 1.0, 3.0) * sqrt(l[0][0] * l[0][0] + l[0][1] * l[0][1]);
        assert_int_equal(po_trifocal_residual_ppp(T, x[0], x[1], x[2], rp), PO_OK);
        assert_int_equal(po_trifocal_residual_det_points(s.P[0], s.P[1], s.P[2], x[0], x[1],
                                                         x[2], rd), PO_OK);
        assert_int_equal(po_trifocal_residual_lll(T, l[0], l[1], l[2], rl), PO_OK);
        assert_int_equal(po_trifocal_residual_det_lines(s.P[0], s.P[1], s.P[2], l[0], l[1],
                                                        l[2], rdl), PO_OK);
        assert_int_equal(po_trifocal_residual_pll(T, x[2], l[1], l[2], &rpl), PO_OK);
        /* the exact residuals are rounding noise against the perturbed ones */
        assert_true(absmax(ep, 4) <= 1e-9 * absmax(rp, 4));
        assert_true(absmax(ed, 3) <= 1e-9 * absmax(rd, 3));
        assert_true(absmax(el, 3) <= 1e-9 * absmax(rl, 3));
        assert_true(absmax(edl, 3) <= 1e-9 * absmax(rdl, 3));
        assert_true(fabs(epl) <= 1e-9 * fabs(rpl));
        /* the determinant forms equal the tensor forms up to one constant factor:
         * |A1,B1,A2,A3| ∝ ppp r[3], |A1,B1,A2,B3| ∝ −ppp r[2], |i,P1ᵀl1,..| ∝ l1 × l1(l2,l3) */
        if (n == 0) {
            ratio_p = rd[1] / rp[3];
            ratio_l = rdl[0] / rl[0];
        }
        assert_rel(rd[1] / rp[3], ratio_p, 1e-9);
        assert_rel(-rd[2] / rp[2], ratio_p, 1e-9);
        for (i = 0; i < 3; i++)
            assert_near(rdl[i], ratio_l * rl[i], 1e-9 * absmax(rdl, 3));
    }
}

static void residuals_bad_input(void **state)
{
    double T[27] = {0}, x[3] = {1, 2, 1}, r[4] = {9, 9, 9, 9}, bad[3] = {1, NAN, 1};
    double P[12] = {0};
    (void)state;
    T[0] = 1.0;
    P[0] = P[5] = P[10] = 1.0;
    assert_int_equal(po_trifocal_residual_ppp(NULL, x, x, x, r), PO_EINVAL);
    assert_int_equal(po_trifocal_residual_ppp(T, x, x, x, NULL), PO_EINVAL);
    assert_int_equal(po_trifocal_residual_ppp(T, x, bad, x, r), PO_ENONFINITE);
    assert_int_equal(po_trifocal_residual_pll(T, NULL, x, x, r), PO_EINVAL);
    assert_int_equal(po_trifocal_residual_pll(T, x, x, bad, r), PO_ENONFINITE);
    assert_int_equal(po_trifocal_residual_lll(T, x, NULL, x, r), PO_EINVAL);
    assert_int_equal(po_trifocal_residual_lll(T, bad, x, x, r), PO_ENONFINITE);
    assert_int_equal(po_trifocal_residual_det_points(P, P, NULL, x, x, x, r), PO_EINVAL);
    assert_int_equal(po_trifocal_residual_det_points(P, P, P, x, x, bad, r), PO_ENONFINITE);
    assert_int_equal(po_trifocal_residual_det_lines(P, P, P, x, x, NULL, r), PO_EINVAL);
    assert_int_equal(po_trifocal_residual_det_lines(P, P, P, bad, x, x, r), PO_ENONFINITE);
    T[3] = INFINITY;
    assert_int_equal(po_trifocal_residual_ppp(T, x, x, x, r), PO_ENONFINITE);
    assert_near(r[0], 9, 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(from_projections_equals_hz),
        cmocka_unit_test(canonical_is_eq5_with_sign),
        cmocka_unit_test(from_projections_bad_input),
        cmocka_unit_test(point_transfer_exact),
        cmocka_unit_test(point_transfer_bad_input),
        cmocka_unit_test(line_transfer_exact_and_exceptions),
        cmocka_unit_test(residuals_vanish_and_match_determinants),
        cmocka_unit_test(residuals_bad_input),
    };
    return cmocka_run_group_tests_name("trifocal", tests, NULL, NULL);
}
