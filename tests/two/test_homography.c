/*
 * The plane homography (homography.h, issue 15). Values checked another way: estimates
 * against the H that made exact data, the noisy estimate against the test's own normalised
 * DLT (its conditioning, the rows of Hartley & Zisserman Alg. 4.2, the one-sided Jacobi SVD
 * tu_svd of the whole 2n×9 system), the pose and the motions against the camera and plane
 * that made H.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "porient.h"
#include "testutil.h"

#define NMAX 1000

/* y ≅ H x, normalised to w = 1 */
static void apply(const double H[9], const double x[3], double y[3])
{
    tu_mat3_vec(H, x, y);
    y[0] /= y[2];
    y[1] /= y[2];
    y[2] = 1.0;
}

/* a random homography of a plausible image pair: x2 ≅ H x1, pixels */
static void random_H(tu_rng *r, double H[9])
{
    double K1[9], K2[9], R[9], A[9], B[9], K1i[9], T[3], nn[3], d = 5.0;
    int k;
    tu_random_K(r, K1);
    tu_random_K(r, K2);
    tu_random_rotation(r, R);
    /* a rotation near identity: rotations of up to ~0.3 rad */
    {
        double a = tu_uniform(r, -0.3, 0.3), b = tu_uniform(r, -0.3, 0.3);
        double c = tu_uniform(r, -0.3, 0.3), Rx[9], Ry[9], Rz[9], M[9];
        double Rx0[9] = {1, 0, 0, 0, cos(a), -sin(a), 0, sin(a), cos(a)};
        double Ry0[9] = {cos(b), 0, sin(b), 0, 1, 0, -sin(b), 0, cos(b)};
        double Rz0[9] = {cos(c), -sin(c), 0, sin(c), cos(c), 0, 0, 0, 1};
        memcpy(Rx, Rx0, sizeof Rx);
        memcpy(Ry, Ry0, sizeof Ry);
        memcpy(Rz, Rz0, sizeof Rz);
        tu_mat3_mul(Rx, Ry, M);
        tu_mat3_mul(M, Rz, R);
    }
    for (k = 0; k < 3; k++)
        T[k] = tu_uniform(r, -1.0, 1.0);
    nn[0] = tu_uniform(r, -0.3, 0.3);
    nn[1] = tu_uniform(r, -0.3, 0.3);
    nn[2] = 1.0;
    /* H = K2 R (I − T nᵀ/d) K1⁻¹ */
    for (k = 0; k < 9; k++)
        A[k] = (k % 4 == 0 ? 1.0 : 0.0) - T[k / 3] * nn[k % 3] / d;
    tu_mat3_mul(R, A, B);
    tu_mat3_mul(K2, B, A);
    tu_inv3(K1, K1i);
    tu_mat3_mul(A, K1i, H);
}

/* n points of image 1 in [0, 640) × [0, 480) and their exact images */
static void scene(tu_rng *r, const double H[9], size_t n, double *x1, double *x2)
{
    size_t i;
    for (i = 0; i < n; i++) {
        x1[3 * i] = tu_uniform(r, 0.0, 640.0);
        x1[3 * i + 1] = tu_uniform(r, 0.0, 480.0);
        x1[3 * i + 2] = 1.0;
        apply(H, x1 + 3 * i, x2 + 3 * i);
    }
}

static void check_normalised(const double H[9])
{
    double s = 0.0;
    int k;
    for (k = 0; k < 9; k++)
        s += H[k] * H[k];
    assert_near(sqrt(s), 1.0, 1e-14);
    assert_true(tu_det3(H) > 0.0);
}

static void test_exact(void **state)
{
    static double x1[3 * NMAX], x2[3 * NMAX];
    static const size_t ns[] = {4, 5, 10, 100, 1000};
    tu_rng r;
    size_t t;
    int trial;
    (void)state;
    tu_seed(&r, 15);
    for (trial = 0; trial < 20; trial++)
        for (t = 0; t < sizeof ns / sizeof ns[0]; t++) {
            double H0[9], H[9];
            random_H(&r, H0);
            scene(&r, H0, ns[t], x1, x2);
            assert_int_equal(po_homography(ns[t], x1, x2, H), PO_OK);
            assert_up_to_scale(H, H0, 9, 1e-10);
            check_normalised(H);
        }
}

/* the same H whatever the scale and sign of the homogeneous points */
static void test_homogeneous_scale(void **state)
{
    double x1[30], x2[30], y1[30], y2[30], H0[9], H[9], G[9];
    tu_rng r;
    int i, k;
    (void)state;
    tu_seed(&r, 2);
    random_H(&r, H0);
    scene(&r, H0, 10, x1, x2);
    for (i = 0; i < 10; i++) {
        double a = tu_uniform(&r, 0.5, 2.0) * (i % 2 ? -1.0 : 1.0), b = tu_uniform(&r, 0.5, 2.0);
        for (k = 0; k < 3; k++) {
            y1[3 * i + k] = a * x1[3 * i + k];
            y2[3 * i + k] = b * x2[3 * i + k];
        }
    }
    assert_int_equal(po_homography(10, x1, x2, H), PO_OK);
    assert_int_equal(po_homography(10, y1, y2, G), PO_OK);
    assert_vec_near(H, G, 9, 1e-12);
}

/* the test's own normalised DLT: RMS conditioning √2, the 2n×9 rows, tu_svd */
static void reference_dlt(size_t n, const double *x1, const double *x2, double H[9])
{
    double c1[2] = {0, 0}, c2[2] = {0, 0}, s1 = 0, s2 = 0, s[9], Vt[81], Hc[9];
    double T1[9], T2i[9], A9[9];
    double *A = malloc(sizeof(double) * 18 * n);
    size_t i;
    int k;
    assert_non_null(A);
    for (i = 0; i < n; i++)
        for (k = 0; k < 2; k++) {
            c1[k] += x1[3 * i + k] / x1[3 * i + 2] / (double)n;
            c2[k] += x2[3 * i + k] / x2[3 * i + 2] / (double)n;
        }
    for (i = 0; i < n; i++)
        for (k = 0; k < 2; k++) {
            s1 += pow(x1[3 * i + k] / x1[3 * i + 2] - c1[k], 2);
            s2 += pow(x2[3 * i + k] / x2[3 * i + 2] - c2[k], 2);
        }
    s1 = sqrt(2.0 * (double)n / s1);
    s2 = sqrt(2.0 * (double)n / s2);
    for (i = 0; i < n; i++) {
        double a[3], u, v, *r1 = A + 18 * i, *r2 = r1 + 9;
        a[0] = s1 * (x1[3 * i] / x1[3 * i + 2] - c1[0]);
        a[1] = s1 * (x1[3 * i + 1] / x1[3 * i + 2] - c1[1]);
        a[2] = 1.0;
        u = s2 * (x2[3 * i] / x2[3 * i + 2] - c2[0]);
        v = s2 * (x2[3 * i + 1] / x2[3 * i + 2] - c2[1]);
        for (k = 0; k < 3; k++) {
            r1[k] = a[k]; r1[3 + k] = 0; r1[6 + k] = -u * a[k];
            r2[k] = 0; r2[3 + k] = a[k]; r2[6 + k] = -v * a[k];
        }
    }
    tu_svd(2 * n, 9, A, s, Vt);
    memcpy(Hc, Vt + 72, sizeof Hc);
    free(A);
    /* H = T2⁻¹ H̃ T1 */
    {
        double T10[9] = {s1, 0, -s1 * c1[0], 0, s1, -s1 * c1[1], 0, 0, 1};
        double T2i0[9] = {1 / s2, 0, c2[0], 0, 1 / s2, c2[1], 0, 0, 1};
        memcpy(T1, T10, sizeof T1);
        memcpy(T2i, T2i0, sizeof T2i);
    }
    tu_mat3_mul(Hc, T1, A9);
    tu_mat3_mul(T2i, A9, H);
}

static void test_noisy_vs_reference(void **state)
{
    static double x1[3 * NMAX], x2[3 * NMAX];
    static const size_t ns[] = {5, 8, 30, 300};
    tu_rng r;
    size_t t, i;
    (void)state;
    tu_seed(&r, 77);
    for (t = 0; t < sizeof ns / sizeof ns[0]; t++) {
        double H0[9], H[9], G[9];
        random_H(&r, H0);
        scene(&r, H0, ns[t], x1, x2);
        for (i = 0; i < ns[t]; i++) {
            x1[3 * i] += 0.5 * tu_gauss(&r);
            x2[3 * i + 1] += 0.5 * tu_gauss(&r);
        }
        assert_int_equal(po_homography(ns[t], x1, x2, H), PO_OK);
        reference_dlt(ns[t], x1, x2, G);
        assert_up_to_scale(H, G, 9, 1e-10);
        assert_up_to_scale(H, H0, 9, 1e-2); /* and near the truth */
    }
}

/* one point 10⁴ times farther out: the QR path of the DLT, still exact */
static void test_far_point(void **state)
{
    double x1[60], x2[60], H0[9], H[9], G[9];
    tu_rng r;
    (void)state;
    tu_seed(&r, 5);
    random_H(&r, H0);
    scene(&r, H0, 20, x1, x2);
    x1[57] = 3e6;
    x1[58] = -2e6;
    apply(H0, x1 + 57, x2 + 57);
    assert_int_equal(po_homography(20, x1, x2, H), PO_OK);
    assert_up_to_scale(H, H0, 9, 1e-9);
    /* and noisy: the reference DLT */
    x2[3] += 0.7;
    x1[10] -= 0.4;
    assert_int_equal(po_homography(20, x1, x2, H), PO_OK);
    reference_dlt(20, x1, x2, G);
    assert_up_to_scale(H, G, 9, 1e-9);
}

static void test_minimal_pixels(void **state)
{
    /* a unit square onto a quadrilateral far from the origin: H by hand */
    double x1[12] = {0, 0, 1, 1, 0, 1, 1, 1, 1, 0, 1, 1};
    double x2[12] = {1000, 2000, 1, 1100, 2000, 1, 1150, 2120, 1, 990, 2100, 1};
    double H[9], y[3];
    int i;
    (void)state;
    assert_int_equal(po_homography(4, x1, x2, H), PO_OK);
    for (i = 0; i < 4; i++) {
        apply(H, x1 + 3 * i, y);
        assert_near(y[0], x2[3 * i], 1e-10);
        assert_near(y[1], x2[3 * i + 1], 1e-10);
    }
    check_normalised(H);
}

static void test_degenerate(void **state)
{
    double a[12] = {0, 0, 1, 1, 1, 1, 2, 2, 1, 0, 5, 1};    /* three collinear */
    double b[12] = {0, 0, 1, 10, 0, 1, 10, 10, 1, 0, 10, 1}; /* general */
    double c[12] = {0, 0, 1, 0, 0, 1, 10, 10, 1, 0, 10, 1}; /* two coincide */
    double l1[30], l2[30], p1[15], p2[15], H[9], H0[9], x1[30], x2[30];
    tu_rng r;
    int i;
    (void)state;
    memset(H, 0, sizeof H);
    assert_int_equal(po_homography(4, a, b, H), PO_EDEGENERATE);
    assert_int_equal(po_homography(4, b, a, H), PO_EDEGENERATE);
    assert_int_equal(po_homography(4, a, a, H), PO_EDEGENERATE); /* both: still no H */
    assert_int_equal(po_homography(4, c, b, H), PO_EDEGENERATE);
    assert_int_equal(po_homography(4, b, c, H), PO_EDEGENERATE);
    /* all points collinear (n = 10) in both images */
    for (i = 0; i < 10; i++) {
        l1[3 * i] = i;
        l1[3 * i + 1] = 2.0 * i + 1.0;
        l1[3 * i + 2] = 1.0;
        l2[3 * i] = 3.0 * i * i / (1.0 + i);
        l2[3 * i + 1] = 5.0;
        l2[3 * i + 2] = 1.0;
    }
    assert_int_equal(po_homography(10, l1, l2, H), PO_EDEGENERATE);
    /* collinear in one image only: H would be singular */
    tu_seed(&r, 9);
    random_H(&r, H0);
    scene(&r, H0, 10, x1, x2);
    assert_int_equal(po_homography(10, x1, l2, H), PO_EDEGENERATE);
    assert_int_equal(po_homography(10, l1, x2, H), PO_EDEGENERATE);
    /* four of five collinear (n = 5: rank 7) */
    memcpy(p1, l1, sizeof(double) * 12);
    p1[12] = 3.0;
    p1[13] = -4.0;
    p1[14] = 1.0;
    for (i = 0; i < 5; i++)
        apply(H0, p1 + 3 * i, p2 + 3 * i);
    assert_int_equal(po_homography(5, p1, p2, H), PO_EDEGENERATE);
    /* every point the same */
    for (i = 0; i < 10; i++) {
        l1[3 * i] = 7.0;
        l1[3 * i + 1] = 8.0;
        l1[3 * i + 2] = 1.0;
    }
    assert_int_equal(po_homography(10, l1, x2, H), PO_EDEGENERATE);
    /* a point at infinity */
    x1[5] = 0.0;
    assert_int_equal(po_homography(10, x1, x2, H), PO_EDEGENERATE);
    for (i = 0; i < 9; i++)
        assert_true(H[i] == 0.0); /* untouched */
}

static void test_bad_input(void **state)
{
    double x1[15] = {0, 0, 1, 10, 0, 1, 10, 10, 1, 0, 10, 1, 3, 4, 1}, x2[15], H[9];
    (void)state;
    memcpy(x2, x1, sizeof x2);
    assert_int_equal(po_homography(5, NULL, x2, H), PO_EINVAL);
    assert_int_equal(po_homography(5, x1, NULL, H), PO_EINVAL);
    assert_int_equal(po_homography(5, x1, x2, NULL), PO_EINVAL);
    assert_int_equal(po_homography((size_t)-1, x1, x2, H), PO_EINVAL);
    assert_int_equal(po_homography(3, x1, x2, H), PO_ETOOFEW);
    assert_int_equal(po_homography(0, x1, x2, H), PO_ETOOFEW);
    x1[4] = NAN;
    assert_int_equal(po_homography(5, x1, x2, H), PO_ENONFINITE);
    x1[4] = 0;
    x2[14] = INFINITY;
    assert_int_equal(po_homography(5, x1, x2, H), PO_ENONFINITE);
    x2[14] = 1;
    assert_int_equal(po_homography(5, x1, x2, H), PO_OK);
    assert_near(H[0] / H[8], 1.0, 1e-12);
}

/* ---- the refinement ---- */

/* Σ ‖x2 − π(H x1)‖², pixels */
static double transfer_cost(const double H[9], size_t n, const double *x1, const double *x2)
{
    double c = 0.0, y[3];
    size_t i;
    for (i = 0; i < n; i++) {
        apply(H, x1 + 3 * i, y);
        c += pow(y[0] - x2[3 * i], 2) + pow(y[1] - x2[3 * i + 1], 2);
    }
    return c;
}

static void test_refine(void **state)
{
    static double x1[3 * 200], x2[3 * 200];
    tu_rng r;
    int trial;
    (void)state;
    tu_seed(&r, 44);
    for (trial = 0; trial < 5; trial++) {
        size_t n = trial == 0 ? 4 : 60, i;
        double H0[9], H[9], G[9], c, cd;
        int k;
        random_H(&r, H0);
        scene(&r, H0, n, x1, x2);
        /* exact data: stays exact */
        memcpy(H, H0, sizeof H);
        for (k = 0; k < 9; k++)
            H[k] *= -2.0;
        assert_int_equal(po_refine_homography(n, x1, x2, H), PO_OK);
        assert_up_to_scale(H, H0, 9, 1e-10);
        check_normalised(H);
        if (n == 4)
            continue;
        for (i = 0; i < n; i++) {
            x2[3 * i] += 0.8 * tu_gauss(&r);
            x2[3 * i + 1] += 0.8 * tu_gauss(&r);
        }
        assert_int_equal(po_homography(n, x1, x2, G), PO_OK);
        memcpy(H, G, sizeof H);
        assert_int_equal(po_refine_homography(n, x1, x2, H), PO_OK);
        c = transfer_cost(H, n, x1, x2);
        cd = transfer_cost(G, n, x1, x2);
        assert_true(c <= cd);
        /* a minimum: no perturbation along any entry (relative 1e-6, either side) lowers
         * the cost beyond rounding */
        for (k = 0; k < 9; k++) {
            double P[9];
            int sgn;
            for (sgn = -1; sgn <= 1; sgn += 2) {
                memcpy(P, H, sizeof P);
                P[k] += sgn * 1e-6 * (fabs(H[k]) + 1e-6);
                assert_true(transfer_cost(P, n, x1, x2) >= c * (1.0 - 1e-12));
            }
        }
    }
}

static void test_refine_bad(void **state)
{
    double x1[15] = {0, 0, 1, 10, 0, 1, 10, 10, 1, 0, 10, 1, 3, 4, 1}, x2[15], H[9] = {1, 0, 0, 0,
                                                                                    1, 0, 0, 0, 1};
    double Z[9] = {0};
    (void)state;
    memcpy(x2, x1, sizeof x2);
    assert_int_equal(po_refine_homography(5, NULL, x2, H), PO_EINVAL);
    assert_int_equal(po_refine_homography(5, x1, x2, NULL), PO_EINVAL);
    assert_int_equal(po_refine_homography(3, x1, x2, H), PO_ETOOFEW);
    assert_int_equal(po_refine_homography(5, x1, x2, Z), PO_EDEGENERATE);
    H[4] = NAN;
    assert_int_equal(po_refine_homography(5, x1, x2, H), PO_ENONFINITE);
    H[4] = 1.0;
    H[6] = -0.2; /* the line at infinity through the points: w < 0 for some */
    assert_int_equal(po_refine_homography(5, x1, x2, H), PO_EDEGENERATE);
    assert_near(H[6], -0.2, 0.0);
    H[6] = 0.0;
    assert_int_equal(po_refine_homography(5, x1, x2, H), PO_OK);
    assert_near(H[0] / H[8], 1.0, 1e-12);
}

/* ---- pose from a plane ---- */

static void test_pose(void **state)
{
    tu_rng r;
    int trial;
    (void)state;
    tu_seed(&r, 31);
    for (trial = 0; trial < 20; trial++) {
        double K[9], R0[9], X0[3], target[3] = {0, 0, 0}, P[12], H[9], Hs[9], R[9], C[3];
        double XY[60], X[80], x[60];
        int i, k;
        tu_random_K(&r, K);
        X0[0] = tu_uniform(&r, -3, 3);
        X0[1] = tu_uniform(&r, -3, 3);
        X0[2] = tu_uniform(&r, 4, 8) * (trial % 2 ? -1.0 : 1.0); /* either side of the plane */
        target[0] = tu_uniform(&r, -0.5, 0.5);
        tu_look_at(X0, target, tu_uniform(&r, -3, 3), R0);
        tu_compose(K, R0, X0, P);
        /* H = P's columns 1, 2, 4 */
        for (k = 0; k < 3; k++) {
            H[3 * k] = P[4 * k];
            H[3 * k + 1] = P[4 * k + 1];
            H[3 * k + 2] = P[4 * k + 3];
        }
        for (k = 0; k < 9; k++)
            Hs[k] = -0.01 * H[k];
        assert_int_equal(po_homography_to_pose(Hs, K, R, C), PO_OK);
        assert_vec_near(R, R0, 9, 1e-10);
        assert_vec_near(C, X0, 3, 1e-9);
        /* and through po_homography of exact points */
        for (i = 0; i < 20; i++) {
            XY[3 * i] = X[4 * i] = tu_uniform(&r, -1, 1);
            XY[3 * i + 1] = X[4 * i + 1] = tu_uniform(&r, -1, 1);
            XY[3 * i + 2] = X[4 * i + 3] = 1.0;
            X[4 * i + 2] = 0.0;
        }
        tu_project(P, 20, X, 0.0, &r, x);
        assert_int_equal(po_homography(20, XY, x, H), PO_OK);
        assert_int_equal(po_homography_to_pose(H, K, R, C), PO_OK);
        assert_vec_near(R, R0, 9, 1e-9);
        assert_vec_near(C, X0, 3, 1e-8);
    }
}

static void test_pose_bad(void **state)
{
    double K[9] = {800, 0, 320, 0, 800, 240, 0, 0, 1}, H[9] = {800, 0, 320, 0, 800, 240, 0, 0, 1};
    double R[9], C[3], Z[9] = {0};
    (void)state;
    H[2] = 320 * 5;
    H[5] = 240 * 5;
    H[8] = 5; /* the camera 5 units above the plane, looking down */
    assert_int_equal(po_homography_to_pose(H, K, R, C), PO_OK);
    assert_near(C[2], -5.0, 1e-12);
    assert_int_equal(po_homography_to_pose(NULL, K, R, C), PO_EINVAL);
    assert_int_equal(po_homography_to_pose(H, NULL, R, C), PO_EINVAL);
    assert_int_equal(po_homography_to_pose(H, K, NULL, C), PO_EINVAL);
    assert_int_equal(po_homography_to_pose(H, K, R, NULL), PO_EINVAL);
    assert_int_equal(po_homography_to_pose(H, Z, R, C), PO_EDEGENERATE);
    assert_int_equal(po_homography_to_pose(Z, K, R, C), PO_EDEGENERATE);
    H[0] = NAN;
    assert_int_equal(po_homography_to_pose(H, K, R, C), PO_ENONFINITE);
}

/* ---- decomposition ---- */

/* the motion (R, T/d, n) of a random pair, its H = K2 R (I − T nᵀ/d) K1⁻¹ times a random
 * scale of either sign, and points of the plane in front of both cameras */
static void motion_scene(tu_rng *r, double K1[9], double K2[9], double R[9], double Td[3],
                         double nn[3], double H[9], size_t np, double *x1)
{
    double A[9], B[9], K1i[9], d, s, q;
    size_t i;
    int k;
    tu_random_K(r, K1);
    tu_random_K(r, K2);
    {
        double ax[3], t = tu_uniform(r, 0.05, 0.4), S[9], S2[9], an;
        for (k = 0; k < 3; k++)
            ax[k] = tu_gauss(r);
        an = sqrt(ax[0] * ax[0] + ax[1] * ax[1] + ax[2] * ax[2]);
        for (k = 0; k < 3; k++)
            ax[k] /= an;
        S[0] = 0; S[1] = -ax[2]; S[2] = ax[1];
        S[3] = ax[2]; S[4] = 0; S[5] = -ax[0];
        S[6] = -ax[1]; S[7] = ax[0]; S[8] = 0;
        tu_mat3_mul(S, S, S2);
        for (k = 0; k < 9; k++)
            R[k] = (k % 4 == 0) + sin(t) * S[k] + (1 - cos(t)) * S2[k];
    }
    nn[0] = tu_uniform(r, -0.4, 0.4);
    nn[1] = tu_uniform(r, -0.4, 0.4);
    nn[2] = 1.0;
    q = sqrt(nn[0] * nn[0] + nn[1] * nn[1] + 1.0);
    for (k = 0; k < 3; k++)
        nn[k] /= q;
    d = tu_uniform(r, 3.0, 6.0);
    for (k = 0; k < 3; k++)
        Td[k] = tu_uniform(r, -1.0, 1.0) / d;
    for (k = 0; k < 9; k++)
        A[k] = (k % 4 == 0 ? 1.0 : 0.0) - Td[k / 3] * nn[k % 3];
    tu_mat3_mul(R, A, B);
    tu_mat3_mul(K2, B, A);
    tu_inv3(K1, K1i);
    tu_mat3_mul(A, K1i, H);
    s = tu_uniform(r, 0.1, 10.0) * (tu_uniform(r, 0, 1) < 0.5 ? -1.0 : 1.0);
    for (k = 0; k < 9; k++)
        H[k] *= s;
    /* points of the plane near the optical axis of camera 1 (both cameras see them) */
    for (i = 0; i < np; i++) {
        double m[3], X[3], lam;
        m[0] = tu_uniform(r, -0.2, 0.2);
        m[1] = tu_uniform(r, -0.2, 0.2);
        m[2] = 1.0;
        lam = d / (nn[0] * m[0] + nn[1] * m[1] + nn[2]);
        for (k = 0; k < 3; k++)
            X[k] = lam * m[k];
        tu_mat3_vec(K1, X, x1 + 3 * i);
    }
}

static int same_motion(const double *R, const double *T, const double *N, const double R0[9],
                       const double T0[3], const double n0[3], double tol)
{
    int k;
    for (k = 0; k < 9; k++)
        if (fabs(R[k] - R0[k]) > tol)
            return 0;
    for (k = 0; k < 3; k++)
        if (fabs(T[k] - T0[k]) > tol || fabs(N[k] - n0[k]) > tol)
            return 0;
    return 1;
}

static void test_decompose(void **state)
{
    tu_rng r;
    int trial;
    (void)state;
    tu_seed(&r, 1515);
    for (trial = 0; trial < 50; trial++) {
        double K1[9], K2[9], R0[9], T0[3], n0[3], H[9], x1[30], R[36], T[12], N[12];
        int ns, k, found = 0;
        motion_scene(&r, K1, K2, R0, T0, n0, H, 10, x1);
        assert_int_equal(po_homography_decompose(H, K1, K2, 0, NULL, R, T, N, &ns), PO_OK);
        assert_int_equal(ns, 4);
        for (k = 0; k < ns; k++) {
            double nrmR[9];
            found += same_motion(R + 9 * k, T + 3 * k, N + 3 * k, R0, T0, n0, 1e-10);
            tu_mat3_transpose(R + 9 * k, nrmR);
            assert_near(tu_det3(R + 9 * k), 1.0, 1e-12);
            /* each reproduces H̄ up to scale: K2 R (I − T nᵀ) K1⁻¹ ≅ H */
            {
                double A[9], B[9], C[9], K1i[9];
                int j;
                for (j = 0; j < 9; j++)
                    A[j] = (j % 4 == 0) - T[3 * k + j / 3] * N[3 * k + j % 3];
                tu_mat3_mul(R + 9 * k, A, B);
                tu_mat3_mul(K2, B, C);
                tu_inv3(K1, K1i);
                tu_mat3_mul(C, K1i, A);
                assert_up_to_scale(A, H, 9, 1e-10);
            }
            if (k > 0)
                assert_true(N[3 * k + 2] <= N[3 * k - 1] + 1e-12); /* the documented order */
        }
        assert_int_equal(found, 1);
        /* with the points: the true one kept, at most two left */
        assert_int_equal(po_homography_decompose(H, K1, K2, 10, x1, R, T, N, &ns), PO_OK);
        assert_true(ns >= 1 && ns <= 2);
        for (found = 0, k = 0; k < ns; k++)
            found += same_motion(R + 9 * k, T + 3 * k, N + 3 * k, R0, T0, n0, 1e-10);
        assert_int_equal(found, 1);
    }
}

static void test_decompose_special(void **state)
{
    double K[9] = {800, 0, 320, 0, 810, 240, 0, 0, 1}, Ki[9], R0[9], H[9], A[9];
    double R[36], T[12], N[12], x1[3] = {320, 240, 1}, xb[3] = {0, 0, 0};
    double Rc[36];
    tu_rng r;
    int ns, k;
    (void)state;
    tu_seed(&r, 3);
    tu_random_rotation(&r, R0);
    tu_inv3(K, Ki);
    tu_mat3_mul(K, R0, A);
    tu_mat3_mul(A, Ki, H); /* a pure rotation */
    assert_int_equal(po_homography_decompose(H, K, K, 0, NULL, R, T, N, &ns), PO_OK);
    assert_int_equal(ns, 1);
    assert_vec_near(R, R0, 9, 1e-10);
    for (k = 0; k < 3; k++)
        assert_true(T[k] == 0.0 && N[k] == 0.0);
    /* a translation along the normal: σ1 = σ2, two solutions */
    {
        double Hb[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1 - 0.3}; /* T/d = (0, 0, 0.3), n = e3 */
        double e3[3] = {0, 0, 1}, Td[3] = {0, 0, 0.3}, I[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
        int found = 0;
        tu_mat3_mul(K, Hb, A);
        tu_mat3_mul(A, Ki, H);
        assert_int_equal(po_homography_decompose(H, K, K, 0, NULL, R, T, N, &ns), PO_OK);
        assert_int_equal(ns, 2);
        for (k = 0; k < ns; k++)
            found += same_motion(R + 9 * k, T + 3 * k, N + 3 * k, I, Td, e3, 1e-10);
        assert_int_equal(found, 1);
    }
    /* errors; the outputs untouched */
    memcpy(Rc, R, sizeof Rc);
    assert_int_equal(po_homography_decompose(NULL, K, K, 0, NULL, R, T, N, &ns), PO_EINVAL);
    assert_int_equal(po_homography_decompose(H, NULL, K, 0, NULL, R, T, N, &ns), PO_EINVAL);
    assert_int_equal(po_homography_decompose(H, K, K, 0, NULL, R, T, N, NULL), PO_EINVAL);
    assert_int_equal(po_homography_decompose(H, K, K, 1, xb, R, T, N, &ns), PO_ECHEIRALITY);
    {
        double Z[9] = {0}, S[9] = {1, 0, 0, 0, 1, 0, 0, 0, 0};
        assert_int_equal(po_homography_decompose(H, Z, K, 0, NULL, R, T, N, &ns),
                         PO_EDEGENERATE);
        assert_int_equal(po_homography_decompose(S, K, K, 0, NULL, R, T, N, &ns),
                         PO_EDEGENERATE);
    }
    H[4] = INFINITY;
    assert_int_equal(po_homography_decompose(H, K, K, 0, NULL, R, T, N, &ns), PO_ENONFINITE);
    H[4] = 1.0;
    x1[0] = NAN;
    assert_int_equal(po_homography_decompose(H, K, K, 1, x1, R, T, N, &ns), PO_ENONFINITE);
    assert_memory_equal(R, Rc, sizeof Rc);
}

/* ---- the robust estimate ---- */

/* n correspondences of H0, σ-noisy, the first nout of them replaced by random pairs */
static void outlier_scene(tu_rng *r, double H0[9], size_t n, size_t nout, double sigma,
                          double *x1, double *x2)
{
    size_t i;
    random_H(r, H0);
    scene(r, H0, n, x1, x2);
    for (i = 0; i < n; i++) {
        x2[3 * i] += sigma * tu_gauss(r);
        x2[3 * i + 1] += sigma * tu_gauss(r);
        if (i < nout) {
            x2[3 * i] = tu_uniform(r, 0, 640);
            x2[3 * i + 1] = tu_uniform(r, 0, 480);
        }
    }
}

static void test_ransac(void **state)
{
#ifdef PORIENT_NO_MALLOC
    skip(); /* the functions it calls allocate: PO_EUNSUPPORTED without malloc */
#endif
    static double x1[3 * 400], x2[3 * 400], y[3];
    static unsigned char in[400], in2[400];
    tu_rng r;
    int trial;
    (void)state;
    tu_seed(&r, 404);
    for (trial = 0; trial < 4; trial++) {
        size_t n = 400, nout = trial < 2 ? 160 : 280, i, ni, ni2, wrong = 0;
        double H0[9], H[9], H2[9], G[9], err = 0.0;
        po_robust_options o;
        po_robust_info info;
        outlier_scene(&r, H0, n, nout, 0.5, x1, x2);
        po_robust_options_init(&o);
        o.threshold = 2.0;
        info.size = sizeof info;
        o.info = &info;
        assert_int_equal(po_ransac_homography(n, x1, x2, &o, H, in, &ni), PO_OK);
        check_normalised(H);
        /* the true inliers found (a random outlier may fall within the threshold) */
        for (i = 0; i < n; i++)
            wrong += (size_t)(in[i] != (i >= nout));
        assert_true(wrong <= 4);
        assert_int_equal(info.n_inliers, ni);
        /* the image of the image centre within 0.3 px of the truth */
        {
            double c[3] = {320, 240, 1}, y0[3];
            apply(H0, c, y0);
            apply(H, c, y);
            err = hypot(y[0] - y0[0], y[1] - y0[1]);
            assert_true(err < 0.3);
        }
        /* near the DLT of the true inliers */
        assert_int_equal(po_homography(n - nout, x1 + 3 * nout, x2 + 3 * nout, G), PO_OK);
        assert_up_to_scale(H, G, 9, 1e-3);
        /* bit-identical for the same seed, in the caller's workspace of the documented size */
        {
            size_t sz = po_robust_workspace_size(NULL, n);
            void *ws = malloc(sz);
            assert_non_null(ws);
            o.workspace = ws;
            o.workspace_size = sz;
            assert_int_equal(po_ransac_homography(n, x1, x2, &o, H2, in2, &ni2), PO_OK);
            assert_memory_equal(H, H2, sizeof H);
            assert_memory_equal(in, in2, n);
            o.workspace_size = sz / 4;
            assert_int_equal(po_ransac_homography(n, x1, x2, &o, H2, in2, &ni2),
                             PO_EWORKSPACE);
            free(ws);
        }
    }
}

static void test_ransac_bad(void **state)
{
#ifdef PORIENT_NO_MALLOC
    skip(); /* the functions it calls allocate: PO_EUNSUPPORTED without malloc */
#endif
    double x1[30], x2[30], H0[9], H[9];
    po_robust_options o;
    unsigned char in[10];
    size_t ni = 99;
    tu_rng r;
    (void)state;
    tu_seed(&r, 8);
    random_H(&r, H0);
    scene(&r, H0, 10, x1, x2);
    memset(H, 0, sizeof H);
    assert_int_equal(po_ransac_homography(10, NULL, x2, NULL, H, NULL, NULL), PO_EINVAL);
    assert_int_equal(po_ransac_homography(10, x1, NULL, NULL, H, NULL, NULL), PO_EINVAL);
    assert_int_equal(po_ransac_homography(10, x1, x2, NULL, NULL, NULL, NULL), PO_EINVAL);
    assert_int_equal(po_ransac_homography(3, x1, x2, NULL, H, NULL, NULL), PO_ETOOFEW);
    po_robust_options_init(&o);
    o.threshold = -1;
    assert_int_equal(po_ransac_homography(10, x1, x2, &o, H, NULL, NULL), PO_EINVAL);
    x1[4] = NAN;
    assert_int_equal(po_ransac_homography(10, x1, x2, NULL, H, NULL, NULL), PO_ENONFINITE);
    x1[4] = 100;
    {
        double s[30];
        int i;
        for (i = 0; i < 30; i++)
            s[i] = i % 3 == 2 ? 1.0 : 5.0;
        assert_int_equal(po_ransac_homography(10, s, x2, NULL, H, NULL, NULL), PO_EDEGENERATE);
    }
    assert_vec_near(H, (double[9]){0}, 9, 0.0);
    /* a point at infinity is an outlier; exact data otherwise */
    apply(H0, x1 + 3, x2 + 3);
    x1[29] = 0.0;
    assert_int_equal(po_ransac_homography(10, x1, x2, NULL, H, in, &ni), PO_OK);
    assert_int_equal(ni, 9);
    assert_int_equal(in[9], 0);
    assert_up_to_scale(H, H0, 9, 1e-9);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_exact),
        cmocka_unit_test(test_homogeneous_scale),
        cmocka_unit_test(test_noisy_vs_reference),
        cmocka_unit_test(test_far_point),
        cmocka_unit_test(test_minimal_pixels),
        cmocka_unit_test(test_degenerate),
        cmocka_unit_test(test_bad_input),
        cmocka_unit_test(test_refine),
        cmocka_unit_test(test_refine_bad),
        cmocka_unit_test(test_pose),
        cmocka_unit_test(test_pose_bad),
        cmocka_unit_test(test_decompose),
        cmocka_unit_test(test_decompose_special),
        cmocka_unit_test(test_ransac),
        cmocka_unit_test(test_ransac_bad),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
