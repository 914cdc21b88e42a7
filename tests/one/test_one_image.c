/*
 * One image, EN §4 / DE §3.2: the DLT from points, lines and both, the refinement of P
 * (src/one/one_image.c); real data from tests/data/vgg. The full-SVD reference DLT is computed
 * here with poi_svd (this test links the static library and sees src/).
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "linalg.h"
#include "one_image_internal.h"
#include "porient.h"
#include "testutil.h"
#include "one_fixtures.h"

/* poi_dlt_w's rows: image coordinates scaled by 1/1000 (so P̃ = diag(1e-3, 1e-3, 1) P), object
 * points as they are */
static void scaled_row(const void *ctx, size_t i, double *uu, double *vv, double Xc[4])
{
    const double *x = (const double *)ctx + 3 * i;
    *uu = 1e-3 * x[0] / x[2];
    *vv = 1e-3 * x[1] / x[2];
    memcpy(Xc, gX + 4 * i, sizeof(double) * 4);
}

/* the weighted DLT of the robust refit: exact data give P̃; zero weights drop observations
 * (five gross outliers then change nothing, weights 1 do); coplanar object points are
 * degenerate */
static void dlt_weighted(void **state)
{
    tu_rng r;
    double P[12], Pt[12], u[12], w[50], xs[3 * 50];
    size_t j;
    int k;
    (void)state;
    tu_seed(&r, 21);
    scene(&r, 50, P, 0);
    for (k = 0; k < 12; k++)
        Pt[k] = k < 8 ? 1e-3 * P[k] : P[k];
    assert_int_equal(poi_dlt_w(50, scaled_row, gx, NULL, u), PO_OK);
    assert_up_to_scale(u, Pt, 12, 1e-10);
    memcpy(xs, gx, sizeof xs);
    for (j = 0; j < 50; j++)
        w[j] = j < 5 ? 0.0 : tu_uniform(&r, 0.5, 2.0);
    for (j = 0; j < 5; j++) { /* gross outliers */
        xs[3 * j] += 300.0;
        xs[3 * j + 1] -= 200.0;
    }
    assert_int_equal(poi_dlt_w(50, scaled_row, xs, w, u), PO_OK);
    assert_up_to_scale(u, Pt, 12, 1e-10);
    assert_int_equal(poi_dlt_w(50, scaled_row, xs, NULL, u), PO_OK);
    assert_true(tu_scale_free_dist(u, Pt, 12) > 1e-3);
    for (j = 0; j < 50; j++)
        gX[4 * j + 2] = 0.0; /* all on the plane Z = 0 */
    assert_int_equal(poi_dlt_w(50, scaled_row, gx, NULL, u), PO_EDEGENERATE);
}

static void dlt_exact(void **state)
{
    static const size_t ns[] = {6, 7, 10, 100, 1000, 10000};
    tu_rng r;
    double P[12], Q[12];
    size_t i;
    int t;
    (void)state;
    tu_seed(&r, 8);
    for (i = 0; i < sizeof ns / sizeof ns[0]; i++)
        for (t = 0; t < (ns[i] > 1000 ? 2 : 20); t++) {
            scene(&r, ns[i], P, 0);
            assert_int_equal(po_dlt(ns[i], gx, gX, Q), PO_OK);
            assert_up_to_scale(Q, P, 12, 1e-10);
        }
    /* homogeneous input of any scale, and object points at infinity (directions) */
    for (t = 0; t < 20; t++) {
        size_t j;
        scene(&r, 12, P, 0);
        for (j = 0; j < 3; j++)
            gX[4 * j + 3] = 0.0;
        tu_project(P, 12, gX, 0, &r, gx);
        for (j = 0; j < 12; j++) {
            double f = tu_uniform(&r, 0.1, 10) * (j % 2 ? -1 : 1);
            int k;
            for (k = 0; k < 3; k++)
                gx[3 * j + k] *= f;
            for (k = 0; k < 4; k++)
                gX[4 * j + k] *= -f;
        }
        assert_int_equal(po_dlt(12, gx, gX, Q), PO_OK);
        assert_up_to_scale(Q, P, 12, 1e-10);
    }
}

/* Reference: the full SVD of the conditioned 2n×12 matrix (po_conditioning2/3), n ≤ 13. */
static void dlt_full_svd(size_t n, const double *x, const double *X, double P[12])
{
    double T[9], S[16], A[26 * 12], s[12], Vt[144], Pc[12], Ti[9], tmp[12];
    size_t i;
    int k, j;
    assert_true(n <= 13);
    assert_int_equal(po_conditioning2(n, x, T), PO_OK);
    assert_int_equal(po_conditioning3(n, X, S), PO_OK);
    for (i = 0; i < n; i++) {
        double xc[3], Xc[4];
        for (k = 0; k < 3; k++)
            xc[k] = T[3 * k] * x[3 * i] + T[3 * k + 1] * x[3 * i + 1] + T[3 * k + 2] * x[3 * i + 2];
        for (k = 0; k < 4; k++) {
            Xc[k] = 0;
            for (j = 0; j < 4; j++)
                Xc[k] += S[4 * k + j] * X[4 * i + j];
        }
        for (k = 0; k < 4; k++) {
            double *r1 = A + 24 * i, *r2 = r1 + 12;
            r1[k] = -xc[2] * Xc[k]; r1[4 + k] = 0;              r1[8 + k] = xc[0] * Xc[k];
            r2[k] = 0;              r2[4 + k] = -xc[2] * Xc[k]; r2[8 + k] = xc[1] * Xc[k];
        }
    }
    assert_int_equal(poi_svd((int)(2 * n), 12, A, s, NULL, Vt), PO_OK);
    memcpy(Pc, Vt + 11 * 12, sizeof Pc);
    /* P = T⁻¹ Pc S */
    Ti[0] = 1 / T[0]; Ti[1] = 0; Ti[2] = -T[2] / T[0];
    Ti[3] = 0; Ti[4] = 1 / T[4]; Ti[5] = -T[5] / T[4];
    Ti[6] = 0; Ti[7] = 0; Ti[8] = 1;
    for (k = 0; k < 3; k++)
        for (j = 0; j < 4; j++)
            tmp[4 * k + j] = Ti[3 * k] * Pc[j] + Ti[3 * k + 1] * Pc[4 + j] + Ti[3 * k + 2] * Pc[8 + j];
    for (k = 0; k < 3; k++)
        for (j = 0; j < 4; j++) {
            P[4 * k + j] = 0;
            for (i = 0; i < 4; i++)
                P[4 * k + j] += tmp[4 * k + i] * S[4 * i + j];
        }
}

static void dlt_noisy_matches_full_svd(void **state)
{
    static const size_t ns[] = {6, 7, 9, 13};
    tu_rng r;
    double P[12], Q[12], Ref[12];
    size_t i;
    int t;
    (void)state;
    tu_seed(&r, 9);
    for (i = 0; i < sizeof ns / sizeof ns[0]; i++)
        for (t = 0; t < 50; t++) {
            double rq, rr;
            scene(&r, ns[i], P, 0.5);
            assert_int_equal(po_dlt(ns[i], gx, gX, Q), PO_OK);
            dlt_full_svd(ns[i], gx, gX, Ref);
            rq = tu_reproj_rms(Q, ns[i], gX, gx);
            rr = tu_reproj_rms(Ref, ns[i], gX, gx);
            /* the same estimate: reprojection RMS equal to 0.1 %, P itself to ~1e-8 */
            assert_true(fabs(rq - rr) <= 1e-3 * rr + 1e-12);
            assert_up_to_scale(Q, Ref, 12, 1e-7);
        }
}

/* image points unrelated to the object points (pure noise): the smallest eigenvalue of the
 * normal matrix is then not small against Σ X Xᵀ, the Schur iteration does not apply and the
 * full 12×12 eigen solver takes over; still the SVD's answer */
static void dlt_garbage_matches_full_svd(void **state)
{
    tu_rng r;
    double Q[12], Ref[12], c[3] = {0, 0, 0}, h[3] = {1, 1, 1};
    size_t i;
    int t;
    (void)state;
    tu_seed(&r, 16);
    for (t = 0; t < 20; t++) {
        tu_random_points(&r, 13, c, h, gX);
        for (i = 0; i < 13; i++) {
            gx[3 * i] = tu_uniform(&r, 0, 640);
            gx[3 * i + 1] = tu_uniform(&r, 0, 480);
            gx[3 * i + 2] = 1;
        }
        assert_int_equal(po_dlt(13, gx, gX, Q), PO_OK);
        dlt_full_svd(13, gx, gX, Ref);
        assert_up_to_scale(Q, Ref, 12, 1e-8);
    }
}

/*
 * An object point `far` times farther from the others (a unit box) along the image plane of
 * camera R, X0: it stays in front (its depth is that of the box's centre) and images near
 * the border of a wide-angle view, ever farther out (a point near the principal plane).
 */
static void far_lateral(const double R[9], const double X0[3], double far, double angle,
                        double X[4])
{
    int k;
    for (k = 0; k < 3; k++)
        X[k] = X0[k] + (-X0[0] * R[6] - X0[1] * R[7] - X0[2] * R[8]) * R[6 + k] +
               far * (cos(angle) * R[k] + sin(angle) * R[3 + k]);
    X[3] = 1.0;
}

/*
 * Issue 12 §2: exact data, one object point 10…10⁴ times farther out than the rest. The
 * normal equations square the condition number: before, po_dlt returned PO_EDEGENERATE at
 * 10⁴ and a reprojection RMS up to 3·10⁵ times that of the SVD of the same conditioned
 * system (dlt_full_svd) at 10²–10³. Now at most 10 times (plus 1e-11 px and 1e-15 of the
 * largest image coordinate: rounding).
 */
static void dlt_far_point(void **state)
{
    tu_rng r;
    double K[9], R[9], X0[3], P[12], Q[12], Ref[12], c[3] = {0, 0, 0}, h[3] = {1, 1, 1};
    int k, t;
    (void)state;
    tu_seed(&r, 31);
    for (k = 1; k <= 4; k++)
        for (t = 0; t < 10; t++) {
            double est, ref, eps_floor;
            random_camera(&r, K, R, X0, P);
            tu_random_points(&r, 13, c, h, gX);
            far_lateral(R, X0, pow(10.0, k), tu_uniform(&r, 0, 6.283), gX + 48);
            tu_project(P, 13, gX, 0, &r, gx);
            assert_int_equal(po_dlt(13, gx, gX, Q), PO_OK);
            dlt_full_svd(13, gx, gX, Ref);
            est = tu_reproj_rms(Q, 13, gX, gx);
            ref = tu_reproj_rms(Ref, 13, gX, gx);
            eps_floor = 1e-11 + 1e-15 * tu_absmax(gx, 3 * 13); /* rounding */
            if (getenv("PORIENT_TEST_VERBOSE") || !(est <= 10.0 * ref + eps_floor))
                print_message("far 1e%d in image 1, seed %d: reprojection RMS %.3g, SVD %.3g\n",
                              k, t, est, ref);
            assert_true(est <= 10.0 * ref + eps_floor);
        }
}

static void dlt_bad_input(void **state)
{
    tu_rng r;
    double P[12], Q[12], Q0[12];
    size_t i;
    (void)state;
    tu_seed(&r, 10);
    scene(&r, 20, P, 0);
    memset(Q, 0, sizeof Q);
    memcpy(Q0, Q, sizeof Q);
    assert_int_equal(po_dlt(20, NULL, gX, Q), PO_EINVAL);
    assert_int_equal(po_dlt(20, gx, NULL, Q), PO_EINVAL);
    assert_int_equal(po_dlt(20, gx, gX, NULL), PO_EINVAL);
    assert_int_equal(po_dlt(5, gx, gX, Q), PO_ETOOFEW);
    assert_int_equal(po_dlt(0, gx, gX, Q), PO_ETOOFEW);
    gx[7] = NAN;
    assert_int_equal(po_dlt(20, gx, gX, Q), PO_ENONFINITE);
    gx[7] = 1;
    gX[9] = INFINITY;
    assert_int_equal(po_dlt(20, gx, gX, Q), PO_ENONFINITE);
    scene(&r, 20, P, 0);
    gx[3 * 4 + 2] = 0.0; /* an image point at infinity */
    assert_int_equal(po_dlt(20, gx, gX, Q), PO_EDEGENERATE);
    /* coplanar object points (a tilted plane) */
    scene(&r, 20, P, 0);
    for (i = 0; i < 20; i++)
        gX[4 * i + 2] = 0.3 * gX[4 * i] - 0.2 * gX[4 * i + 1] + 0.1;
    tu_project(P, 20, gX, 0.5, &r, gx);
    assert_int_equal(po_dlt(20, gx, gX, Q), PO_EDEGENERATE);
    /* collinear object points */
    for (i = 0; i < 20; i++) {
        double t = tu_uniform(&r, -1, 1);
        gX[4 * i] = 0.1 + t; gX[4 * i + 1] = -0.2 + 2 * t; gX[4 * i + 2] = 0.3 - t;
        gX[4 * i + 3] = 1;
    }
    tu_project(P, 20, gX, 0, &r, gx);
    assert_int_equal(po_dlt(20, gx, gX, Q), PO_EDEGENERATE);
    /* repeated points: 12 observations of only 5 distinct points */
    scene(&r, 5, P, 0);
    for (i = 5; i < 12; i++) {
        memcpy(gX + 4 * i, gX + 4 * (i % 5), 4 * sizeof(double));
        memcpy(gx + 3 * i, gx + 3 * (i % 5), 3 * sizeof(double));
    }
    assert_int_equal(po_dlt(12, gx, gX, Q), PO_EDEGENERATE);
    assert_memory_equal(Q, Q0, sizeof Q);
}

static void dlt_twisted_cubic(void **state)
{
    /* points and the projection centre on one twisted cubic X(t) = H (1, t, t², t³):
     * the DLT system has a second null vector (Faugeras 1993, DE §3.2) */
    tu_rng r;
    double K[9], R[9], X0[3], P[12], Q[12], H[16];
    size_t i;
    int j, k, t;
    (void)state;
    tu_seed(&r, 11);
    for (t = 0; t < 5; t++) {
        random_camera(&r, K, R, X0, P);
        for (k = 0; k < 16; k++)
            H[k] = tu_uniform(&r, -0.5, 0.5);
        for (k = 0; k < 3; k++) /* column 0 = X(0) = the centre */
            H[4 * k] = X0[k];
        H[12] = 1.0;
        H[13] = H[14] = H[15] = 0.1 * tu_uniform(&r, -1, 1);
        for (i = 0; i < 12; i++) {
            double tt = -1.0 + 2.0 * ((double)i + 0.5) / 12.0, m[4] = {1, tt, tt * tt, tt * tt * tt};
            for (k = 0; k < 4; k++) {
                gX[4 * i + k] = 0;
                for (j = 0; j < 4; j++)
                    gX[4 * i + k] += H[4 * k + j] * m[j];
            }
        }
        tu_project(P, 12, gX, 0, &r, gx);
        assert_int_equal(po_dlt(12, gx, gX, Q), PO_EDEGENERATE);
    }
}

static void make_lines(tu_rng *r, const double P[12], size_t n, double *L, double *l,
                       double *YZ, double sigma)
{
    double c[3] = {0, 0, 0}, h[3] = {1, 1, 1}, E[8], e[6];
    size_t i;
    for (i = 0; i < n; i++) {
        tu_random_points(r, 2, c, h, E);
        po_join_points3(E, E + 4, L + 6 * i);
        tu_project(P, 2, E, sigma, r, e);
        po_join_points2(e, e + 3, l + 3 * i);
        if (YZ) {
            /* two other points of the same 3D line */
            double a = tu_uniform(r, -0.3, 0.3), b = tu_uniform(r, 0.7, 1.3);
            int k;
            for (k = 0; k < 4; k++) {
                YZ[8 * i + k] = (1 - a) * E[k] + a * E[4 + k];
                YZ[8 * i + 4 + k] = (1 - b) * E[k] + b * E[4 + k];
            }
        }
    }
}

static double gL[6 * 2000], gl[3 * 2000], gYZ[8 * 2000];

static void dlt_lines_exact(void **state)
{
    static const size_t ns[] = {9, 10, 20, 2000};
    tu_rng r;
    double P[12], Q[12];
    size_t i;
    int t;
    (void)state;
    tu_seed(&r, 12);
    for (i = 0; i < sizeof ns / sizeof ns[0]; i++)
        for (t = 0; t < 20; t++) {
            scene(&r, 0, P, 0);
            make_lines(&r, P, ns[i], gL, gl, NULL, 0);
            assert_int_equal(po_dlt_lines(ns[i], gl, gL, Q), PO_OK);
            assert_up_to_scale(Q, P, 12, 1e-9);
        }
}

static void dlt_lines_noisy_and_bad(void **state)
{
    tu_rng r;
    double P[12], Q[12], Q0[12];
    size_t i;
    (void)state;
    tu_seed(&r, 13);
    /* noisy: the estimate reprojects independent points to about the noise level */
    scene(&r, 200, P, 0);
    make_lines(&r, P, 100, gL, gl, NULL, 0.5);
    assert_int_equal(po_dlt_lines(100, gl, gL, Q), PO_OK);
    assert_true(tu_reproj_rms(Q, 200, gX, gx) < 3.0);
    memset(Q, 0, sizeof Q);
    memcpy(Q0, Q, sizeof Q);
    assert_int_equal(po_dlt_lines(9, NULL, gL, Q), PO_EINVAL);
    assert_int_equal(po_dlt_lines(9, gl, gL, NULL), PO_EINVAL);
    assert_int_equal(po_dlt_lines(8, gl, gL, Q), PO_ETOOFEW);
    gl[4] = NAN;
    assert_int_equal(po_dlt_lines(20, gl, gL, Q), PO_ENONFINITE);
    /* all lines through one point */
    scene(&r, 0, P, 0);
    for (i = 0; i < 20; i++) {
        double E[8] = {0.1, 0.2, 0.3, 1, 0, 0, 0, 1}, e[6];
        E[4] = tu_uniform(&r, -1, 1); E[5] = tu_uniform(&r, -1, 1); E[6] = tu_uniform(&r, -1, 1);
        po_join_points3(E, E + 4, gL + 6 * i);
        tu_project(P, 2, E, 0, &r, e);
        po_join_points2(e, e + 3, gl + 3 * i);
    }
    assert_int_equal(po_dlt_lines(20, gl, gL, Q), PO_EDEGENERATE);
    /* a zero line */
    make_lines(&r, P, 20, gL, gl, NULL, 0);
    memset(gl + 6, 0, 3 * sizeof(double));
    assert_int_equal(po_dlt_lines(20, gl, gL, Q), PO_EDEGENERATE);
    assert_memory_equal(Q, Q0, sizeof Q);
}

static void dlt_points_lines(void **state)
{
    tu_rng r;
    double P[12], Q[12], w[50];
    size_t i;
    int t;
    (void)state;
    tu_seed(&r, 14);
    for (t = 0; t < 20; t++) {
        /* exact: 3 points + 4 lines (14 constraints), and lines alone (6 lines) */
        scene(&r, 3, P, 0);
        make_lines(&r, P, 6, gL, gl, gYZ, 0);
        assert_int_equal(po_dlt_points_lines(3, gx, gX, 4, gl, gYZ, NULL, Q), PO_OK);
        assert_up_to_scale(Q, P, 12, 1e-10);
        assert_int_equal(po_dlt_points_lines(0, NULL, NULL, 6, gl, gYZ, NULL, Q), PO_OK);
        assert_up_to_scale(Q, P, 12, 1e-10);
        /* points only: the same as po_dlt */
        scene(&r, 8, P, 0.5);
        {
            double Pd[12];
            assert_int_equal(po_dlt(8, gx, gX, Pd), PO_OK);
            assert_int_equal(po_dlt_points_lines(8, gx, gX, 0, NULL, NULL, NULL, Q), PO_OK);
            assert_up_to_scale(Q, Pd, 12, 1e-8);
        }
    }
    /* noisy: adding 30 lines to 8 points does not hurt (checked on 200 other points) */
    {
        double Pp[12], rp, rpl;
        int better = 0;
        for (t = 0; t < 20; t++) {
            scene(&r, 208, P, 0);
            tu_project(P, 8, gX, 0.5, &r, gx);
            make_lines(&r, P, 30, gL, gl, gYZ, 0.5);
            assert_int_equal(po_dlt(8, gx, gX, Pp), PO_OK);
            assert_int_equal(po_dlt_points_lines(8, gx, gX, 30, gl, gYZ, NULL, Q), PO_OK);
            rp = tu_reproj_rms(Pp, 200, gX + 32, gx + 24);
            rpl = tu_reproj_rms(Q, 200, gX + 32, gx + 24);
            better += rpl < rp;
        }
        assert_true(better >= 15);
    }
    for (i = 0; i < 4; i++)
        w[i] = 1.0;
    assert_int_equal(po_dlt_points_lines(3, gx, gX, 4, gl, gYZ, w, NULL), PO_EINVAL);
    assert_int_equal(po_dlt_points_lines(3, NULL, gX, 4, gl, gYZ, w, Q), PO_EINVAL);
    assert_int_equal(po_dlt_points_lines(3, gx, gX, 4, NULL, gYZ, w, Q), PO_EINVAL);
    w[2] = 0.0;
    assert_int_equal(po_dlt_points_lines(3, gx, gX, 4, gl, gYZ, w, Q), PO_EINVAL);
    w[2] = NAN;
    assert_int_equal(po_dlt_points_lines(3, gx, gX, 4, gl, gYZ, w, Q), PO_ENONFINITE);
    assert_int_equal(po_dlt_points_lines(3, gx, gX, 2, gl, gYZ, NULL, Q), PO_ETOOFEW);
    gYZ[3] = NAN;
    assert_int_equal(po_dlt_points_lines(3, gx, gX, 4, gl, gYZ, NULL, Q), PO_ENONFINITE);
    /* coplanar object points and lines */
    scene(&r, 10, P, 0);
    for (i = 0; i < 10; i++)
        gX[4 * i + 2] = 0.5;
    tu_project(P, 10, gX, 0, &r, gx);
    assert_int_equal(po_dlt_points_lines(10, gx, gX, 0, gl, gYZ, NULL, Q), PO_EDEGENERATE);
}

/*
 * The same with points and lines (po_dlt_points_lines) and lines alone (po_dlt_lines), which
 * factor their rows by QR already: one point, or one line, far out is no rank loss (before,
 * the rank test on σ11 < 1e-6 σ1 rejected a point 10³ or 10⁴ times farther out), and the
 * estimate reprojects to rounding relative to the image coordinates.
 */
static void dlt_lines_far(void **state)
{
    tu_rng r;
    double K[9], R[9], X0[3], P[12], Q[12], c[3] = {0, 0, 0}, h[3] = {1, 1, 1};
    int k, t, i;
    (void)state;
    tu_seed(&r, 32);
    for (k = 1; k <= 4; k++)
        for (t = 0; t < 5; t++) {
            double far = pow(10.0, k), xmax = 0, e[6];
            random_camera(&r, K, R, X0, P);
            /* 6 points, the last far; 4 lines; then 12 lines, the last through two far points */
            tu_random_points(&r, 6, c, h, gX);
            far_lateral(R, X0, far, tu_uniform(&r, 0, 6.283), gX + 20);
            tu_project(P, 6, gX, 0, &r, gx);
            make_lines(&r, P, 12, gL, gl, gYZ, 0);
            for (i = 0; i < 18; i++)
                xmax = fmax(xmax, fmax(fabs(gx[3 * (i % 6)]), fabs(gx[3 * (i % 6) + 1])));
            assert_int_equal(po_dlt_points_lines(6, gx, gX, 4, gl, gYZ, NULL, Q), PO_OK);
            assert_true(tu_reproj_rms(Q, 6, gX, gx) <= 1e-12 * xmax);
            far_lateral(R, X0, far, 0.3 * t, gYZ + 8 * 11);
            far_lateral(R, X0, far, 0.3 * t + 0.01, gYZ + 8 * 11 + 4);
            po_join_points3(gYZ + 8 * 11, gYZ + 8 * 11 + 4, gL + 6 * 11);
            tu_project(P, 2, gYZ + 8 * 11, 0, &r, e);
            po_join_points2(e, e + 3, gl + 3 * 11);
            assert_int_equal(po_dlt_lines(12, gl, gL, Q), PO_OK);
            assert_up_to_scale(Q, P, 12, 1e-8);
        }
}

static void refine_projection(void **state)
{
    tu_rng r;
    double P[12], Q[12], Q0[12], Pt[12];
    int t, better = 0;
    (void)state;
    tu_seed(&r, 15);
    for (t = 0; t < 20; t++) {
        double rd, rr, rt;
        /* exact data: the refinement keeps the exact camera */
        scene(&r, 20, P, 0);
        assert_int_equal(po_dlt(20, gx, gX, Q), PO_OK);
        assert_int_equal(po_refine_projection(20, gx, gX, Q), PO_OK);
        assert_up_to_scale(Q, P, 12, 1e-10);
        /* noisy data (2 px): a lower reprojection RMS than the DLT on the fitted points, and
         * no higher than the true camera's (it is the least-squares optimum) */
        scene(&r, 30, P, 2.0);
        assert_int_equal(po_dlt(30, gx, gX, Q), PO_OK);
        rd = tu_reproj_rms(Q, 30, gX, gx);
        assert_int_equal(po_refine_projection(30, gx, gX, Q), PO_OK);
        rr = tu_reproj_rms(Q, 30, gX, gx);
        rt = tu_reproj_rms(P, 30, gX, gx);
        assert_true(rr <= rd * (1 + 1e-12));
        assert_true(rr <= rt * (1 + 1e-9));
        better += rr < rd * (1 - 1e-4);
        /* from a perturbed start far from the DLT it reaches the same optimum */
        memcpy(Pt, P, sizeof Pt);
        Pt[0] *= 1.01;
        Pt[7] += 0.02 * fabs(Pt[7]);
        assert_int_equal(po_refine_projection(30, gx, gX, Pt), PO_OK);
        assert_near(tu_reproj_rms(Pt, 30, gX, gx), rr, 1e-6 * rr);
    }
    assert_true(better >= 15);
    memset(Q, 0, sizeof Q);
    memcpy(Q0, Q, sizeof Q);
    assert_int_equal(po_refine_projection(30, NULL, gX, Q), PO_EINVAL);
    assert_int_equal(po_refine_projection(5, gx, gX, Q), PO_ETOOFEW);
    Q[3] = NAN;
    assert_int_equal(po_refine_projection(30, gx, gX, Q), PO_ENONFINITE);
    Q[3] = 0;
    /* P = 0: every point on the principal plane */
    assert_int_equal(po_refine_projection(30, gx, gX, Q), PO_EDEGENERATE);
    assert_memory_equal(Q, Q0, sizeof Q);
}

static void vgg_set(const char *dir, const char *prefix, int nviews)
{
    static int idx[800 * 11];
    char path[256];
    double *p3d, *corners, K[9], R[9], X0[3], lam, Pd[12];
    long np, nc, rows, i;
    int v, k;
    snprintf(path, sizeof path, "vgg/%s/3D/%sp3d", dir, prefix);
    p3d = tu_read_data(path, &np);
    np /= 3;
    snprintf(path, sizeof path, "vgg/%s/2D/%snview-corners", dir, prefix);
    rows = tu_read_nview(path, nviews, idx, np);
    assert_int_equal(rows, np);
    for (v = 0; v < nviews; v++) {
        double *Pv, rms_given, rms_dlt, rms_ref;
        long n12;
        size_t m = 0;
        snprintf(path, sizeof path, "vgg/%s/3D/%s%03d.P", dir, prefix, v);
        Pv = tu_read_data(path, &n12);
        assert_int_equal(n12, 12);
        snprintf(path, sizeof path, "vgg/%s/2D/%s%03d.corners", dir, prefix, v);
        corners = tu_read_data(path, &nc);
        for (i = 0; i < np; i++) {
            int c = idx[i * nviews + v];
            if (c < 0 || 2 * c + 1 >= nc)
                continue;
            for (k = 0; k < 3; k++)
                gX[4 * m + k] = p3d[3 * i + k];
            gX[4 * m + 3] = 1;
            gx[3 * m] = corners[2 * c];
            gx[3 * m + 1] = corners[2 * c + 1];
            gx[3 * m + 2] = 1;
            m++;
        }
        assert_true(m >= 6);
        rms_given = tu_reproj_rms(Pv, m, gX, gx);
        assert_int_equal(po_dlt(m, gx, gX, Pd), PO_OK);
        rms_dlt = tu_reproj_rms(Pd, m, gX, gx);
        /* The linear DLT minimises an algebraic error: on Corridor it is 1–13 % above the
         * given (bundle-adjusted) cameras, as a numpy full-SVD DLT is too (the Python test
         * checks po_dlt against that one on these data). Its geometric refinement
         * reproduces the given camera's reprojection RMS within 1 %. */
        assert_true(rms_dlt >= rms_given * (1 - 1e-3) && rms_dlt <= 1.15 * rms_given);
        assert_int_equal(po_refine_projection(m, gx, gX, Pd), PO_OK);
        rms_ref = tu_reproj_rms(Pd, m, gX, gx);
        if (!(fabs(rms_ref - rms_given) <= 0.01 * rms_given))
            print_message("%s view %d: n = %zu, RMS given %.4f, DLT %.4f, refined %.4f\n", dir,
                          v, m, rms_given, rms_dlt, rms_ref);
        assert_true(fabs(rms_ref - rms_given) <= 0.01 * rms_given);
        assert_true(rms_ref <= rms_dlt);
        /* the given P decompose into a proper rotation with λ < 0 (mirrored scene) */
        assert_int_equal(po_decompose_krx_ex(Pv, 0, K, R, X0, &lam), PO_OK);
        assert_true(lam < 0);
        assert_near(tu_det3(R), 1.0, 1e-12);
        assert_true(K[0] > 0 && K[4] > 0);
        {
            double Q[12];
            po_compose_krx(K, R, X0, Q);
            for (k = 0; k < 12; k++)
                assert_near(lam * Q[k], Pv[k], 1e-9 * 1e3);
        }
        free(Pv);
        free(corners);
    }
    free(p3d);
}

/* DESIGN.md: lines must help, or at least never hurt. Per Corridor view, ten points alone
 * against the same ten points plus all the view's lines (each 3D line by its two end points,
 * the image line through the segment's end points): the reprojection RMS over all points. */
static void vgg_corridor_lines_help(void **state)
{
    int v, k, t;
    (void)state;
    for (v = 0; v < 11; v++) {
        size_t m = 0, ml = 0;
        tu_rng r;
        int wins = 0;
        tu_corridor_view(v, MAXN, 2000, gx, gX, gl, gYZ, &m, &ml);
        assert_true(ml >= 30);
        tu_seed(&r, 100 + (unsigned long long)v);
        for (t = 0; t < 11; t++) {
            double xs[30], Xs[40], Pp[12], Pl[12];
            for (k = 0; k < 10; k++) {
                size_t j = (size_t)tu_uniform(&r, 0, (double)m);
                memcpy(xs + 3 * k, gx + 3 * j, 3 * sizeof(double));
                memcpy(Xs + 4 * k, gX + 4 * j, 4 * sizeof(double));
            }
            if (po_dlt(10, xs, Xs, Pp) != PO_OK)
                continue; /* a rare degenerate draw: counts as a loss */
            assert_int_equal(po_dlt_points_lines(10, xs, Xs, ml, gl, gYZ, NULL, Pl), PO_OK);
            wins += tu_reproj_rms(Pl, m, gX, gx) < tu_reproj_rms(Pp, m, gX, gx);
        }
        assert_true(wins >= 8); /* lines help in most draws of every view */
        {
            double Pp[12], Pl[12];
            assert_int_equal(po_dlt(m, gx, gX, Pp), PO_OK);
            assert_int_equal(po_dlt_points_lines(m, gx, gX, ml, gl, gYZ, NULL, Pl), PO_OK);
            /* with all points, the lines do not hurt */
            assert_true(tu_reproj_rms(Pl, m, gX, gx) <= 1.02 * tu_reproj_rms(Pp, m, gX, gx));
        }
    }
}

static void vgg_model_house(void **state)
{
    (void)state;
    vgg_set("model_house", "house.", 10);
}

static void vgg_corridor(void **state)
{
    (void)state;
    vgg_set("corridor", "bt.", 11);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(dlt_exact),
        cmocka_unit_test(dlt_noisy_matches_full_svd),
        cmocka_unit_test(dlt_garbage_matches_full_svd),
        cmocka_unit_test(dlt_far_point),
        cmocka_unit_test(dlt_bad_input),
        cmocka_unit_test(dlt_twisted_cubic),
        cmocka_unit_test(dlt_lines_exact),
        cmocka_unit_test(dlt_lines_noisy_and_bad),
        cmocka_unit_test(dlt_points_lines),
        cmocka_unit_test(dlt_lines_far),
        cmocka_unit_test(refine_projection),
        cmocka_unit_test(dlt_weighted),
        cmocka_unit_test(vgg_model_house),
        cmocka_unit_test(vgg_corridor),
        cmocka_unit_test(vgg_corridor_lines_help),
    };
    return cmocka_run_group_tests_name("one_image", tests, NULL, NULL);
}
