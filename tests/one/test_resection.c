/*
 * Tests of the calibrated resection (resection.h: p3p.c, resection.c, the robust model):
 * exact scenes to 1e-10, the planar and near-planar cases, the danger cylinder of P3P,
 * collinear points, cheirality, bad input; noisy scenes against a brute-force minimum (LM
 * from every P3P solution of every triple); the VGG views against their given cameras.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "testutil.h"
#include "porient.h"

/* a scene: K, R, X0 and n points in front (camera depth in [4, 10], inside the view);
 * planar: on the world plane Z = 0 (the camera looking at it) */
typedef struct scene {
    double K[9], R[9], X0[3], P[12];
    size_t n;
    double X[4 * 200], x[3 * 200];
} scene;

static void make_scene(tu_rng *r, size_t n, int planar, double offplane, double sigma, scene *s)
{
    size_t i;
    double target[3] = {0, 0, 0};
    tu_random_K(r, s->K);
    s->n = n;
    if (planar) {
        /* a camera above the plane Z = 0 looking down at it, obliquely */
        double th = tu_uniform(r, 0, 6.28), el = tu_uniform(r, 0.6, 1.4), d = tu_uniform(r, 5, 9);
        s->X0[0] = d * cos(el) * cos(th);
        s->X0[1] = d * cos(el) * sin(th);
        s->X0[2] = d * sin(el);
        target[0] = tu_uniform(r, -0.5, 0.5);
        target[1] = tu_uniform(r, -0.5, 0.5);
        tu_look_at(s->X0, target, tu_uniform(r, -3, 3), s->R);
        for (i = 0; i < n; i++) {
            s->X[4 * i] = tu_uniform(r, -2, 2);
            s->X[4 * i + 1] = tu_uniform(r, -2, 2);
            s->X[4 * i + 2] = offplane * tu_uniform(r, -1, 1);
            s->X[4 * i + 3] = 1.0;
        }
    } else {
        double Xc[3], Rt[9];
        tu_random_rotation(r, s->R);
        for (i = 0; i < 3; i++)
            s->X0[i] = tu_uniform(r, -5, 5);
        tu_mat3_transpose(s->R, Rt);
        for (i = 0; i < n; i++) {
            double z = tu_uniform(r, 4, 10), W[3];
            int k;
            Xc[0] = z * tu_uniform(r, -0.35, 0.35);
            Xc[1] = z * tu_uniform(r, -0.25, 0.25);
            Xc[2] = z;
            tu_mat3_vec(Rt, Xc, W);
            for (k = 0; k < 3; k++)
                s->X[4 * i + k] = W[k] + s->X0[k];
            s->X[4 * i + 3] = 1.0;
        }
    }
    tu_compose(s->K, s->R, s->X0, s->P);
    tu_project(s->P, n, s->X, sigma, r, s->x);
}

/* reduced image points K⁻¹ x of three points */
static void reduced(const double K[9], const double *x, double *y, size_t n)
{
    double Ki[9];
    size_t i;
    tu_inv3(K, Ki);
    for (i = 0; i < n; i++)
        tu_mat3_vec(Ki, x + 3 * i, y + 3 * i);
}

/* the camera depth of the homogeneous X */
static double depth(const double R[9], const double X0[3], const double *X)
{
    double d[3], c[3];
    int k;
    for (k = 0; k < 3; k++)
        d[k] = X[k] / X[3] - X0[k];
    tu_mat3_vec(R, d, c);
    return c[2];
}

static double rms_of(const double K[9], const double R[9], const double X0[3], size_t n,
                     const double *X, const double *x)
{
    double P[12];
    tu_compose(K, R, X0, P);
    return tu_reproj_rms(P, n, X, x);
}

/* ---- P3P ---- */

/* the condition number of the P3P instance: of the Jacobian of the three distance equations
 * λi² + λj² − 2 cij λi λj = aij at the true depths (singular on the danger cylinder) */
static double p3p_condition(const double *y, const double *X, const double X0[3])
{
    double l[3], c[3], J[9], sv[3], Y[9];
    int k;
    for (k = 0; k < 3; k++) {
        l[k] = tu_vec_dist(X + 4 * k, X0);
        memcpy(Y + 3 * k, y + 3 * k, sizeof(double) * 3);
        {
            double q = sqrt(Y[3 * k] * Y[3 * k] + Y[3 * k + 1] * Y[3 * k + 1] +
                            Y[3 * k + 2] * Y[3 * k + 2]);
            Y[3 * k] /= q;
            Y[3 * k + 1] /= q;
            Y[3 * k + 2] /= q;
        }
    }
    c[0] = Y[0] * Y[3] + Y[1] * Y[4] + Y[2] * Y[5];
    c[1] = Y[0] * Y[6] + Y[1] * Y[7] + Y[2] * Y[8];
    c[2] = Y[3] * Y[6] + Y[4] * Y[7] + Y[5] * Y[8];
    J[0] = l[0] - c[0] * l[1];
    J[1] = l[1] - c[0] * l[0];
    J[2] = 0;
    J[3] = l[0] - c[1] * l[2];
    J[4] = 0;
    J[5] = l[2] - c[1] * l[0];
    J[6] = 0;
    J[7] = l[1] - c[2] * l[2];
    J[8] = l[2] - c[2] * l[1];
    tu_svd(3, 3, J, sv, NULL);
    return sv[0] / sv[2];
}

/* the true pose is among the solutions (to tol in R, 10 tol in X0; the error of the best
 * solution returned), every solution is a rotation, sees the three points in front and
 * reprojects them exactly, in the documented order */
static void p3p_check(const scene *s, const size_t t[3], double tol)
{
    double x[9], X[12], y[9], R[36], X0[12], best = HUGE_VAL, bestc = HUGE_VAL;
    int k, nsol = -1, i;
    for (k = 0; k < 3; k++) {
        memcpy(x + 3 * k, s->x + 3 * t[k], sizeof(double) * 3);
        memcpy(X + 4 * k, s->X + 4 * t[k], sizeof(double) * 4);
    }
    reduced(s->K, x, y, 3);
    assert_int_equal(po_resection_p3p(y, X, R, X0, &nsol), PO_OK);
    assert_true(nsol >= 1 && nsol <= 4);
    for (i = 0; i < nsol; i++) {
        double RRt[9], Rt[9], P[12], I[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
        tu_mat3_transpose(R + 9 * i, Rt);
        tu_mat3_mul(R + 9 * i, Rt, RRt);
        assert_true(tu_rot_dist(RRt, I) < 1e-12);
        assert_near(tu_det3(R + 9 * i), 1.0, 1e-12);
        for (k = 0; k < 3; k++)
            assert_true(depth(R + 9 * i, X0 + 3 * i, X + 4 * k) > 0);
        tu_compose(s->K, R + 9 * i, X0 + 3 * i, P);
        assert_true(tu_reproj_rms(P, 3, X, x) < 1e-6);
        if (i > 0) /* increasing depth of the first point, λ1 = ‖X1 − X0‖ */
            assert_true(tu_vec_dist(X, X0 + 3 * i) >= tu_vec_dist(X, X0 + 3 * (i - 1)) - 1e-12);
        best = fmin(best, tu_rot_dist(R + 9 * i, s->R));
        bestc = fmin(bestc, tu_vec_dist(X0 + 3 * i, s->X0));
    }
    /* the accuracy the instance allows: 1e-10 up to a condition of 1e4 (the random
     * scenes, near which lie the rare ones with 1e4–1e6), then in proportion */
    tol *= fmax(1.0, p3p_condition(y, X, s->X0) / 1e4);
    if (getenv("PORIENT_TEST_VERBOSE") && !(best < tol && bestc < 10 * tol))
        printf("p3p: nsol %d rotation error %.3g centre error %.3g condition %.3g\n", nsol,
               best, bestc, p3p_condition(y, X, s->X0));
    assert_true(best < tol);
    assert_true(bestc < tol * 10);
}

static void test_p3p_exact(void **state)
{
    tu_rng r;
    scene s;
    int it;
    (void)state;
    tu_seed(&r, 15001);
    for (it = 0; it < 1000; it++) {
        const size_t t[3] = {0, 1, 2};
        make_scene(&r, 3, it % 3 == 0, 0.0, 0.0, &s);
        p3p_check(&s, t, 1e-10);
    }
}

/* scale and sign of the homogeneous inputs do not matter */
static void test_p3p_scale(void **state)
{
    tu_rng r;
    scene s;
    double y[9], X[12], R1[36], C1[12], R2[36], C2[12];
    int n1, n2, k;
    (void)state;
    tu_seed(&r, 15002);
    make_scene(&r, 3, 0, 0.0, 0.0, &s);
    reduced(s.K, s.x, y, 3);
    memcpy(X, s.X, sizeof X);
    assert_int_equal(po_resection_p3p(y, X, R1, C1, &n1), PO_OK);
    for (k = 0; k < 3; k++)
        y[k] *= -3.0;
    for (k = 4; k < 8; k++)
        X[k] *= -0.5;
    assert_int_equal(po_resection_p3p(y, X, R2, C2, &n2), PO_OK);
    assert_int_equal(n1, n2);
    assert_vec_near(R1, R2, 9 * (size_t)n1, 1e-9);
    assert_vec_near(C1, C2, 3 * (size_t)n1, 1e-9);
}

/*
 * The danger cylinder: the centre on the cylinder through the three points with its axis
 * normal to their plane, where two solutions merge (the Jacobian of the distance equations
 * is singular). Near it the true pose must still come out, to the accuracy the conditioning
 * allows (the error grows as 1/distance² to the cylinder: 1e-4 of the radius gives ~1e-6).
 */
static void test_p3p_danger_cylinder(void **state)
{
    tu_rng r;
    int it;
    (void)state;
    tu_seed(&r, 15003);
    for (it = 0; it < 50; it++) {
        scene s;
        const size_t t[3] = {0, 1, 2};
        const double eps = it < 25 ? 1e-3 : 1e-5;
        double ang[3], h = tu_uniform(&r, 3, 8), a0 = tu_uniform(&r, 0, 6.28), target[3] = {0, 0, 0};
        int k;
        memset(&s, 0, sizeof s);
        s.K[0] = 800;
        s.K[4] = 800;
        s.K[2] = 320;
        s.K[5] = 240;
        s.K[8] = 1;
        /* three points on the unit circle in Z = 0, the centre at radius 1 + eps, height h */
        ang[0] = 0.3;
        ang[1] = 2.4;
        ang[2] = 4.2;
        for (k = 0; k < 3; k++) {
            s.X[4 * k] = cos(ang[k]);
            s.X[4 * k + 1] = sin(ang[k]);
            s.X[4 * k + 2] = 0.0;
            s.X[4 * k + 3] = 1.0;
        }
        s.X0[0] = (1 + eps) * cos(a0);
        s.X0[1] = (1 + eps) * sin(a0);
        s.X0[2] = h;
        tu_look_at(s.X0, target, 0.1, s.R);
        s.n = 3;
        tu_compose(s.K, s.R, s.X0, s.P);
        tu_project(s.P, 3, s.X, 0.0, &r, s.x);
        p3p_check(&s, t, 1e-10);
    }
}

static void test_p3p_bad_input(void **state)
{
    double y[9] = {0, 0, 1, 0.1, 0, 1, 0, 0.1, 1}, X[12] = {0, 0, 5, 1, 1, 0, 5, 1, 2, 0, 5, 1};
    double R[36], X0[12], Y[12];
    int n = 7;
    (void)state;
    /* collinear object points */
    assert_int_equal(po_resection_p3p(y, X, R, X0, &n), PO_EDEGENERATE);
    assert_int_equal(n, 7);
    memcpy(Y, X, sizeof Y);
    Y[9] = 1.0;
    assert_int_equal(po_resection_p3p(y, Y, R, X0, &n), PO_OK);
    assert_int_equal(po_resection_p3p(NULL, Y, R, X0, &n), PO_EINVAL);
    assert_int_equal(po_resection_p3p(y, NULL, R, X0, &n), PO_EINVAL);
    assert_int_equal(po_resection_p3p(y, Y, NULL, X0, &n), PO_EINVAL);
    assert_int_equal(po_resection_p3p(y, Y, R, NULL, &n), PO_EINVAL);
    assert_int_equal(po_resection_p3p(y, Y, R, X0, NULL), PO_EINVAL);
    Y[3] = 0.0; /* a point at infinity */
    assert_int_equal(po_resection_p3p(y, Y, R, X0, &n), PO_EDEGENERATE);
    Y[3] = NAN;
    assert_int_equal(po_resection_p3p(y, Y, R, X0, &n), PO_ENONFINITE);
    Y[3] = 1.0;
    y[4] = INFINITY;
    assert_int_equal(po_resection_p3p(y, Y, R, X0, &n), PO_ENONFINITE);
    y[4] = 0.0;
    y[3] = y[4] = y[5] = 0.0; /* a zero image point */
    assert_int_equal(po_resection_p3p(y, Y, R, X0, &n), PO_EDEGENERATE);
    memcpy(y + 3, y, sizeof(double) * 3); /* two equal rays */
    assert_int_equal(po_resection_p3p(y, Y, R, X0, &n), PO_EDEGENERATE);
}

/* ---- PnP ---- */

static void check_exact(size_t n, int planar, double offplane, unsigned long long seed, int runs)
{
    tu_rng r;
    int it;
    tu_seed(&r, seed);
    for (it = 0; it < runs; it++) {
        scene s;
        double R[9], X0[3];
        make_scene(&r, n, planar, offplane, 0.0, &s);
        assert_int_equal(po_resection(n, s.x, s.X, s.K, R, X0), PO_OK);
        assert_true(tu_rot_dist(R, s.R) < 1e-10);
        assert_true(tu_vec_dist(X0, s.X0) < 1e-9);
    }
}

static void test_resection_exact(void **state)
{
    (void)state;
    check_exact(4, 0, 0.0, 15010, 100);
    check_exact(6, 0, 0.0, 15011, 100);
    check_exact(50, 0, 0.0, 15012, 50);
    check_exact(200, 0, 0.0, 15013, 10);
}

static void test_resection_planar(void **state)
{
    (void)state;
    check_exact(4, 1, 0.0, 15020, 100);
    check_exact(30, 1, 0.0, 15021, 50);
    /* near-planar: 1e-4 and 1e-2 of the extent off the plane */
    check_exact(30, 1, 1e-4, 15022, 50);
    check_exact(8, 1, 1e-2, 15023, 50);
}

/*
 * The brute-force least-squares minimum of a noisy scene: LM (po_refine_resection) from
 * every P3P solution of every triple of points, the lowest cost with all points in front.
 */
static double brute_force(const scene *s, double Rb[9], double Xb[3])
{
    double best = HUGE_VAL, Ki[9];
    size_t a, b, c;
    tu_inv3(s->K, Ki);
    for (a = 0; a < s->n; a++)
        for (b = a + 1; b < s->n; b++)
            for (c = b + 1; c < s->n; c++) {
                double y[9], X[12], R[36], X0[12];
                const size_t t[3] = {a, b, c};
                int k, ns = 0;
                for (k = 0; k < 3; k++) {
                    tu_mat3_vec(Ki, s->x + 3 * t[k], y + 3 * k);
                    memcpy(X + 4 * k, s->X + 4 * t[k], sizeof(double) * 4);
                }
                if (po_resection_p3p(y, X, R, X0, &ns) != PO_OK)
                    continue;
                for (k = 0; k < ns; k++) {
                    double K[9], rms;
                    memcpy(K, s->K, sizeof K);
                    if (po_refine_resection(s->n, s->x, s->X, 0, K, R + 9 * k, X0 + 3 * k,
                                            &rms) == PO_OK &&
                        rms < best) {
                        best = rms;
                        memcpy(Rb, R + 9 * k, sizeof(double) * 9);
                        memcpy(Xb, X0 + 3 * k, sizeof(double) * 3);
                    }
                }
            }
    return best;
}

static void test_resection_noisy_vs_brute_force(void **state)
{
    tu_rng r;
    int it;
    (void)state;
    tu_seed(&r, 15030);
    for (it = 0; it < 60; it++) {
        scene s;
        const size_t n = it % 4 == 0 ? 4 : it % 4 == 1 ? 6 : it % 4 == 2 ? 12 : 25;
        const double sigma = it % 3 == 0 ? 0.5 : it % 3 == 1 ? 2.0 : 5.0;
        double R[9], X0[3], Rb[9], Xb[3], rms, ref;
        make_scene(&r, n, it % 2, 0.0, sigma, &s);
        assert_int_equal(po_resection(n, s.x, s.X, s.K, R, X0), PO_OK);
        rms = rms_of(s.K, R, X0, n, s.X, s.x);
        ref = brute_force(&s, Rb, Xb);
        if (getenv("PORIENT_TEST_VERBOSE"))
            printf("n %zu sigma %g: rms %.12g brute force %.12g\n", n, sigma, rms, ref);
        assert_true(rms <= ref * (1 + 1e-9) + 1e-12);
    }
}

/*
 * Cheirality: the image of points BEHIND a camera fits that camera exactly (the DLT finds
 * it), yet no solution may have a point behind it; the points in front of a camera looking
 * away from the first give the same image reflected. Every returned pose has all points in
 * front, or the call says PO_EDEGENERATE.
 */
static void test_resection_cheirality(void **state)
{
    tu_rng r;
    int it, ok = 0;
    (void)state;
    tu_seed(&r, 15040);
    for (it = 0; it < 30; it++) {
        scene s;
        double Xb[4 * 20], R[9], X0[3];
        size_t i;
        po_status st;
        make_scene(&r, 20, 0, 0.0, 0.0, &s);
        /* reflect the points through the centre: same image, all behind the camera */
        for (i = 0; i < 20; i++) {
            int k;
            for (k = 0; k < 3; k++)
                Xb[4 * i + k] = 2 * s.X0[k] - s.X[4 * i + k];
            Xb[4 * i + 3] = 1.0;
        }
        st = po_resection(20, s.x, Xb, s.K, R, X0);
        assert_true(st == PO_OK || st == PO_EDEGENERATE);
        if (st == PO_OK) {
            for (i = 0; i < 20; i++)
                assert_true(depth(R, X0, Xb + 4 * i) > 0);
            /* not the camera behind which they are */
            assert_true(tu_rot_dist(R, s.R) > 1e-3 || tu_vec_dist(X0, s.X0) > 1e-3);
            ok++;
        }
        /* the true camera of points in front is found whatever way it looks */
        assert_int_equal(po_resection(20, s.x, s.X, s.K, R, X0), PO_OK);
        for (i = 0; i < 20; i++)
            assert_true(depth(R, X0, s.X + 4 * i) > 0);
    }
    (void)ok;
}

static void test_resection_bad_input(void **state)
{
    tu_rng r;
    scene s;
    double R[9] = {0}, X0[3] = {0}, x[3 * 6], X[4 * 6], K[9];
    (void)state;
    tu_seed(&r, 15050);
    make_scene(&r, 6, 0, 0.0, 0.0, &s);
    memcpy(x, s.x, sizeof x);
    memcpy(X, s.X, sizeof X);
    memcpy(K, s.K, sizeof K);
    assert_int_equal(po_resection(3, x, X, K, R, X0), PO_ETOOFEW);
    assert_int_equal(po_resection(0, x, X, K, R, X0), PO_ETOOFEW);
    assert_int_equal(po_resection(6, NULL, X, K, R, X0), PO_EINVAL);
    assert_int_equal(po_resection(6, x, NULL, K, R, X0), PO_EINVAL);
    assert_int_equal(po_resection(6, x, X, NULL, R, X0), PO_EINVAL);
    assert_int_equal(po_resection(6, x, X, K, NULL, X0), PO_EINVAL);
    assert_int_equal(po_resection(6, x, X, K, R, NULL), PO_EINVAL);
    x[4] = NAN;
    assert_int_equal(po_resection(6, x, X, K, R, X0), PO_ENONFINITE);
    x[4] = s.x[4];
    X[9] = INFINITY;
    assert_int_equal(po_resection(6, x, X, K, R, X0), PO_ENONFINITE);
    X[9] = s.X[9];
    K[3] = 1.0; /* not upper triangular */
    assert_int_equal(po_resection(6, x, X, K, R, X0), PO_EDEGENERATE);
    K[3] = 0.0;
    K[0] = 0.0;
    assert_int_equal(po_resection(6, x, X, K, R, X0), PO_EDEGENERATE);
    K[0] = s.K[0];
    x[5] = 0.0; /* an image point at infinity */
    assert_int_equal(po_resection(6, x, X, K, R, X0), PO_EDEGENERATE);
    x[5] = 1.0;
    X[7] = 0.0; /* an object point at infinity */
    assert_int_equal(po_resection(6, x, X, K, R, X0), PO_EDEGENERATE);
    X[7] = 1.0;
    {
        /* collinear object points */
        double L[4 * 6];
        size_t i;
        for (i = 0; i < 6; i++) {
            L[4 * i] = (double)i;
            L[4 * i + 1] = 2.0 * (double)i;
            L[4 * i + 2] = 5.0 + (double)i;
            L[4 * i + 3] = 1.0;
        }
        assert_int_equal(po_resection(6, x, L, K, R, X0), PO_EDEGENERATE);
    }
    assert_true(R[0] == 0.0 && X0[0] == 0.0); /* untouched on error */
    assert_int_equal(po_resection(6, x, X, K, R, X0), PO_OK);
}

/* ---- the maximum-likelihood refinement ---- */

static void test_refine_resection(void **state)
{
    tu_rng r;
    int it;
    (void)state;
    tu_seed(&r, 15060);
    for (it = 0; it < 40; it++) {
        scene s;
        const unsigned flags = (unsigned)(it % 4);
        double K[9], R[9], X0[3], dR[9], rv[3], rms = -1;
        int k;
        make_scene(&r, 30, 0, 0.0, 0.0, &s);
        /* the start: 0.02 rad, 0.1 units off, and 3% in c, 10 px in the principal point */
        for (k = 0; k < 3; k++)
            rv[k] = tu_uniform(&r, -0.02, 0.02);
        po_rotation_from_axis_angle(rv, dR);
        tu_mat3_mul(dR, s.R, R);
        for (k = 0; k < 3; k++)
            X0[k] = s.X0[k] + tu_uniform(&r, -0.1, 0.1);
        memcpy(K, s.K, sizeof K);
        if (flags & PO_RESECT_FOCAL) {
            K[0] *= 1.03;
            K[1] *= 1.03;
            K[4] *= 1.03;
        }
        if (flags & PO_RESECT_PRINCIPAL) {
            K[2] += 10.0;
            K[5] -= 10.0;
        }
        assert_int_equal(po_refine_resection(30, s.x, s.X, flags, K, R, X0, &rms), PO_OK);
        assert_true(rms >= 0 && rms < 1e-8);
        assert_true(tu_rot_dist(R, s.R) < 1e-10);
        assert_true(tu_vec_dist(X0, s.X0) < 1e-9);
        assert_vec_near(K, s.K, 9, 1e-7);
    }
}

static void test_refine_resection_bad_input(void **state)
{
    tu_rng r;
    scene s;
    double K[9], R[9], X0[3];
    (void)state;
    tu_seed(&r, 15061);
    make_scene(&r, 6, 0, 0.0, 0.0, &s);
    memcpy(K, s.K, sizeof K);
    memcpy(R, s.R, sizeof R);
    memcpy(X0, s.X0, sizeof X0);
    assert_int_equal(po_refine_resection(6, s.x, s.X, 4u, K, R, X0, NULL), PO_EINVAL);
    assert_int_equal(po_refine_resection(6, s.x, s.X, 256u, K, R, X0, NULL), PO_EINVAL);
    assert_int_equal(po_refine_resection(6, NULL, s.X, 0, K, R, X0, NULL), PO_EINVAL);
    assert_int_equal(po_refine_resection(3, s.x, s.X, 0, K, R, X0, NULL), PO_ETOOFEW);
    assert_int_equal(po_refine_resection(4, s.x, s.X, 3u, K, R, X0, NULL), PO_ETOOFEW);
    R[2] = NAN;
    assert_int_equal(po_refine_resection(6, s.x, s.X, 0, K, R, X0, NULL), PO_ENONFINITE);
    {
        /* a start camera looking away: rows 1 and 3 of R negated (still proper) */
        double Rb[9];
        int k;
        for (k = 0; k < 9; k++)
            Rb[k] = (k < 3 || k >= 6) ? -s.R[k] : s.R[k];
        assert_int_equal(po_refine_resection(6, s.x, s.X, 0, K, Rb, X0, NULL), PO_EDEGENERATE);
    }
}

/* ---- RANSAC ---- */

static void test_ransac_resection(void **state)
{
#ifdef PORIENT_NO_MALLOC
    skip(); /* the functions it calls allocate: PO_EUNSUPPORTED without malloc */
#endif
    tu_rng r;
    int it;
    (void)state;
    tu_seed(&r, 15070);
    for (it = 0; it < 6; it++) {
        scene s;
        const size_t n = 200;
        const double frac = it < 3 ? 0.5 : 0.8;
        unsigned char in[200], truth[200];
        size_t i, nin = 0, agree = 0;
        double R[9], X0[3];
        po_robust_options opt;
        make_scene(&r, n, it % 2, 0.0, 0.5, &s);
        for (i = 0; i < n; i++) {
            truth[i] = tu_uniform(&r, 0, 1) >= frac;
            if (!truth[i]) {
                s.x[3 * i] = tu_uniform(&r, 0, 640);
                s.x[3 * i + 1] = tu_uniform(&r, 0, 480);
            }
        }
        po_robust_options_init(&opt);
        opt.threshold = 2.0;
        opt.seed = 7u + (unsigned)it;
        assert_int_equal(po_ransac_resection(n, s.x, s.X, s.K, &opt, R, X0, in, &nin), PO_OK);
        assert_true(tu_rot_dist(R, s.R) < 5e-3);
        assert_true(tu_vec_dist(X0, s.X0) < 5e-2);
        for (i = 0; i < n; i++)
            agree += in[i] == truth[i];
        assert_true(agree >= n * 9 / 10);
    }
}

static void test_ransac_resection_bad_input(void **state)
{
#ifdef PORIENT_NO_MALLOC
    skip(); /* the functions it calls allocate: PO_EUNSUPPORTED without malloc */
#endif
    tu_rng r;
    scene s;
    double R[9], X0[3], K[9];
    size_t nin;
    (void)state;
    tu_seed(&r, 15071);
    make_scene(&r, 10, 0, 0.0, 0.0, &s);
    assert_int_equal(po_ransac_resection(3, s.x, s.X, s.K, NULL, R, X0, NULL, &nin), PO_ETOOFEW);
    assert_int_equal(po_ransac_resection(10, NULL, s.X, s.K, NULL, R, X0, NULL, NULL), PO_EINVAL);
    assert_int_equal(po_ransac_resection(10, s.x, s.X, NULL, NULL, R, X0, NULL, NULL), PO_EINVAL);
    assert_int_equal(po_ransac_resection(10, s.x, s.X, s.K, NULL, NULL, X0, NULL, NULL), PO_EINVAL);
    memcpy(K, s.K, sizeof K);
    K[8] = 0.0;
    assert_int_equal(po_ransac_resection(10, s.x, s.X, K, NULL, R, X0, NULL, NULL), PO_EDEGENERATE);
    K[8] = NAN;
    assert_int_equal(po_ransac_resection(10, s.x, s.X, K, NULL, R, X0, NULL, NULL), PO_ENONFINITE);
    assert_int_equal(po_ransac_resection(10, s.x, s.X, s.K, NULL, R, X0, NULL, &nin), PO_OK);
    assert_int_equal((int)nin, 10);
    assert_true(tu_rot_dist(R, s.R) < 1e-9);
}

/* ---- VGG: resection with the K of each given camera ---- */

static void vgg_set(const char *dir, const char *prefix, int views)
{
    char rel[256];
    double *p3 = NULL, *corners = NULL, *Pv = NULL;
    long np, nc;
    int v;
    FILE *f;
    snprintf(rel, sizeof rel, "vgg/%s/3D/%sp3d", dir, prefix);
    np = tu_read_doubles(tu_data_path(rel), &p3) / 3;
    assert_true(np > 0);
    snprintf(rel, sizeof rel, "vgg/%s/2D/%snview-corners", dir, prefix);
    f = fopen(tu_data_path(rel), "r");
    assert_non_null(f);
    {
        int *idx = (int *)malloc(sizeof(int) * (size_t)np * (size_t)views);
        long i;
        char tok[32];
        assert_non_null(idx);
        for (i = 0; i < np * views; i++) {
            assert_int_equal(fscanf(f, "%31s", tok), 1);
            idx[i] = (tok[0] == '*' || tok[0] == '-') ? -1 : atoi(tok);
        }
        fclose(f);
        for (v = 0; v < views; v++) {
            double P[12], Pm[12], K[9], Rg[9], Cg[3], R[9], X0[3], *x, *X, given, ours;
            size_t n = 0;
            long k;
            int c;
            snprintf(rel, sizeof rel, "vgg/%s/3D/%s%03d.P", dir, prefix, v);
            assert_int_equal(tu_read_doubles(tu_data_path(rel), &Pv), 12);
            memcpy(P, Pv, sizeof P);
            free(Pv);
            snprintf(rel, sizeof rel, "vgg/%s/2D/%s%03d.corners", dir, prefix, v);
            nc = tu_read_doubles(tu_data_path(rel), &corners) / 2;
            assert_true(nc > 0);
            x = (double *)malloc(sizeof(double) * 3 * (size_t)np);
            X = (double *)malloc(sizeof(double) * 4 * (size_t)np);
            assert_non_null(x);
            assert_non_null(X);
            /* the mirrored reconstruction (README): X → −X, P → P diag(−1, −1, −1, 1),
             * the same images, the points in front */
            for (k = 0; k < np; k++) {
                const int j = idx[k * views + v];
                if (j < 0 || j >= nc)
                    continue;
                x[3 * n] = corners[2 * j];
                x[3 * n + 1] = corners[2 * j + 1];
                x[3 * n + 2] = 1.0;
                for (c = 0; c < 3; c++)
                    X[4 * n + c] = -p3[3 * k + c];
                X[4 * n + 3] = 1.0;
                n++;
            }
            for (c = 0; c < 12; c++)
                Pm[c] = (c % 4 == 3) ? P[c] : -P[c];
            assert_int_equal(po_decompose_krx(Pm, K, Rg, Cg), PO_OK);
            given = tu_reproj_rms(Pm, n, X, x);
            assert_int_equal(po_resection(n, x, X, K, R, X0), PO_OK);
            ours = rms_of(K, R, X0, n, X, x);
            if (getenv("PORIENT_TEST_VERBOSE"))
                printf("%s view %d: n %zu given %.6f resection %.6f\n", dir, v, n, given, ours);
            assert_true(ours <= 1.02 * given);
            free(x);
            free(X);
            free(corners);
        }
        free(idx);
    }
    free(p3);
}

static void test_resection_vgg(void **state)
{
    (void)state;
    vgg_set("model_house", "house.", 10);
    vgg_set("corridor", "bt.", 11);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_p3p_exact),
        cmocka_unit_test(test_p3p_scale),
        cmocka_unit_test(test_p3p_danger_cylinder),
        cmocka_unit_test(test_p3p_bad_input),
        cmocka_unit_test(test_resection_exact),
        cmocka_unit_test(test_resection_planar),
        cmocka_unit_test(test_resection_noisy_vs_brute_force),
        cmocka_unit_test(test_resection_cheirality),
        cmocka_unit_test(test_resection_bad_input),
        cmocka_unit_test(test_refine_resection),
        cmocka_unit_test(test_refine_resection_bad_input),
        cmocka_unit_test(test_ransac_resection),
        cmocka_unit_test(test_ransac_resection_bad_input),
        cmocka_unit_test(test_resection_vgg),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
