/*
 * EN §6 (DE §5): the trifocal tensor. Values are checked another way: Hartley &
 * Zisserman's determinant form of T, projection of 3D points and lines through the
 * cameras, Förstner's determinant constraints against the tensor forms, and the measured
 * VGG triplets in tests/data/vgg (Model House, and Corridor with nearly collinear centres).
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "porient.h"
#include "testutil.h"

/* ---- scenes ---- */

typedef struct scene {
    double P[3][12];  /* cameras, P1 general (not [I|0]) */
    double C[3][4];   /* their centres, homogeneous */
    double K[3][9], R[3][9]; /* P_k = K_k R_k [I | −X0_k] */
} scene;

/* three cameras looking at the box around (0, 0, 10); collinear: centres on one line
 * (a strip, spacing varied), else in general position */
static void make_scene(tu_rng *r, int collinear, scene *s)
{
    const double target[3] = {0.0, 0.0, 10.0};
    double dir[3] = {1.0, 0.15, 0.3};
    int k, i;
    for (k = 0; k < 3; k++) {
        double K[9], R[9], X0[3], tg[3];
        for (i = 0; i < 3; i++) {
            if (collinear)
                X0[i] = (k == 0 ? -1.0 : k == 1 ? 0.3 : 1.5) * dir[i];
            else
                X0[i] = tu_uniform(r, -2.0, 2.0);
            tg[i] = target[i] + tu_uniform(r, -0.5, 0.5);
        }
        tu_random_K(r, K);
        tu_look_at(X0, tg, tu_uniform(r, -0.3, 0.3), R);
        tu_compose(K, R, X0, s->P[k]);
        memcpy(s->K[k], K, sizeof K);
        memcpy(s->R[k], R, sizeof R);
        for (i = 0; i < 3; i++)
            s->C[k][i] = X0[i];
        s->C[k][3] = 1.0;
    }
}

static void random_points(tu_rng *r, size_t n, double *X)
{
    const double c[3] = {0.0, 0.0, 10.0}, h[3] = {3.0, 3.0, 2.0};
    tu_random_points(r, n, c, h, X);
}

static void project(const double P[12], const double X[4], double x[3])
{
    int i;
    double w;
    for (i = 0; i < 3; i++)
        x[i] = P[4 * i] * X[0] + P[4 * i + 1] * X[1] + P[4 * i + 2] * X[2] + P[4 * i + 3] * X[3];
    w = x[2];
    for (i = 0; i < 3; i++)
        x[i] /= w;
}

static double absmax(const double *v, int n)
{
    double m = 0.0;
    int i;
    for (i = 0; i < n; i++)
        if (fabs(v[i]) > m)
            m = fabs(v[i]);
    return m;
}

static double dot4(const double a[4], const double b[4])
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3];
}

static void cross(const double a[3], const double b[3], double c[3])
{
    c[0] = a[1] * b[2] - a[2] * b[1];
    c[1] = a[2] * b[0] - a[0] * b[2];
    c[2] = a[0] * b[1] - a[1] * b[0];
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

static void true_tensor(const scene *s, double T[27])
{
    assert_int_equal(po_trifocal_from_projections(s->P[0], s->P[1], s->P[2], T), PO_OK);
}

/* camera [I|0] and the other two transformed by H with P1 H = [I|0] */
static const double I34[12] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0};

/* ---- §6.1 tensor from projections ---- */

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

/* ---- §6.1 transfer ---- */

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

/* ---- §6.1 trilinear constraints ---- */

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

/* ---- §6.2 estimation ---- */

#define MAXC 512

typedef struct corr {
    size_t np, nl;
    double x[3][3 * MAXC], l[3][3 * MAXC];
} corr;

/* np point and nl line triplets of the scene (lines through points of their own), pixel
 * noise sigma on the points and on the lines' end points */
static void make_corr(tu_rng *r, const scene *s, size_t np, size_t nl, double sigma, corr *c)
{
    double X[4 * MAXC], Y[4 * MAXC], Z[4 * MAXC];
    size_t n;
    int k;
    c->np = np;
    c->nl = nl;
    random_points(r, np, X);
    random_points(r, nl, Y);
    random_points(r, nl, Z);
    for (k = 0; k < 3; k++) {
        for (n = 0; n < np; n++) {
            project(s->P[k], X + 4 * n, c->x[k] + 3 * n);
            c->x[k][3 * n] += sigma * tu_gauss(r);
            c->x[k][3 * n + 1] += sigma * tu_gauss(r);
        }
        for (n = 0; n < nl; n++) {
            double a[3], b[3];
            project(s->P[k], Y + 4 * n, a);
            project(s->P[k], Z + 4 * n, b);
            a[0] += sigma * tu_gauss(r); a[1] += sigma * tu_gauss(r);
            b[0] += sigma * tu_gauss(r); b[1] += sigma * tu_gauss(r);
            cross(a, b, c->l[k] + 3 * n); /* ‖(l1, l2)‖ = the segment's length */
        }
    }
}

static po_status estimate(const corr *c, int algebraic, double T[27])
{
    const double *x[3], *l[3];
    int k;
    for (k = 0; k < 3; k++) {
        x[k] = c->np ? c->x[k] : NULL;
        l[k] = c->nl ? c->l[k] : NULL;
    }
    return (algebraic ? po_trifocal_algebraic : po_trifocal_linear)(
        c->np, x[0], x[1], x[2], c->nl, l[0], l[1], l[2], T);
}

static corr g_corr; /* large: not on the stack */

static void linear_exact(void **state)
{
    static const size_t cases[][2] = {{7, 0}, {0, 13}, {4, 5}, {6, 1}, {2, 9}, {30, 20},
                                      {100, 0}};
    tu_rng r;
    int col, c;
    (void)state;
    tu_seed(&r, 541);
    for (col = 0; col < 2; col++)
        for (c = 0; c < (int)(sizeof cases / sizeof cases[0]); c++) {
            scene s;
            double T[27], Te[27];
            make_scene(&r, col, &s);
            true_tensor(&s, T);
            make_corr(&r, &s, cases[c][0], cases[c][1], 0.0, &g_corr);
            assert_int_equal(estimate(&g_corr, 0, Te), PO_OK);
            assert_up_to_scale(Te, T, 27, 1e-9);
            assert_int_equal(estimate(&g_corr, 1, Te), PO_OK);
            assert_up_to_scale(Te, T, 27, 1e-9);
        }
}

static double median(double *v, size_t n)
{
    size_t i, j;
    for (i = 1; i < n; i++)
        for (j = i; j > 0 && v[j - 1] > v[j]; j--) {
            double t = v[j];
            v[j] = v[j - 1];
            v[j - 1] = t;
        }
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

/* median point transfer error (pixels) of T on the point triplets of c */
static double transfer_error(const double T[27], const corr *c)
{
    double e[MAXC];
    size_t n, m = 0;
    for (n = 0; n < c->np; n++) {
        double y[3];
        if (po_trifocal_transfer(T, c->x[0] + 3 * n, c->x[1] + 3 * n, y) != PO_OK)
            continue;
        e[m++] = hypot(y[0] - c->x[2][3 * n], y[1] - c->x[2][3 * n + 1]);
    }
    assert_true(m > c->np / 2);
    return median(e, m);
}

static void noisy_and_consistent(void **state)
{
    tu_rng r;
    int col;
    (void)state;
    tu_seed(&r, 542);
    for (col = 0; col < 2; col++) {
        scene s;
        double T[27], Tl[27], Ta[27], P2[12], P3[12], Tp[27];
        corr test;
        double el, ea, eg;
        make_scene(&r, col, &s);
        true_tensor(&s, T);
        make_corr(&r, &s, 40, 0, 0.5, &g_corr);
        make_corr(&r, &s, 100, 0, 0.5, &test);
        assert_int_equal(estimate(&g_corr, 0, Tl), PO_OK);
        assert_int_equal(estimate(&g_corr, 1, Ta), PO_OK);
        el = transfer_error(Tl, &test);
        ea = transfer_error(Ta, &test);
        eg = transfer_error(T, &test);
        /* noise of 0.5 px: transfer errors of the order of a pixel, close to the truth's */
        assert_true(eg < 1.5 && el < 1.5 * eg + 0.3 && ea < 1.5 * eg + 0.3);
        /* the algebraic tensor is that of three cameras; the linear one is not */
        assert_int_equal(po_trifocal_projections(Ta, P2, P3), PO_OK);
        assert_int_equal(po_trifocal_from_projections(I34, P2, P3, Tp), PO_OK);
        assert_up_to_scale(Tp, Ta, 27, 1e-9);
        assert_int_equal(po_trifocal_projections(Tl, P2, P3), PO_OK);
        assert_int_equal(po_trifocal_from_projections(I34, P2, P3, Tp), PO_OK);
        assert_true(tu_scale_free_dist(Tp, Tl, 27) > 1e-6);
    }
}

/* ---- one triplet far from the others (issue 12 §2: normal equations) ---- */

/* Hartley's conditioning as po_trifocal_linear's (centroid, RMS distance √2): C (3×3) */
static void rms_conditioning(size_t n, const double *x, double C[9])
{
    double cx = 0, cy = 0, ss = 0, sc;
    size_t i;
    for (i = 0; i < n; i++) {
        cx += x[3 * i] / x[3 * i + 2] / (double)n;
        cy += x[3 * i + 1] / x[3 * i + 2] / (double)n;
    }
    for (i = 0; i < n; i++) {
        double du = x[3 * i] / x[3 * i + 2] - cx, dv = x[3 * i + 1] / x[3 * i + 2] - cy;
        ss += du * du + dv * dv;
    }
    sc = sqrt(2.0 * (double)n / ss);
    memset(C, 0, 9 * sizeof(double));
    C[0] = C[4] = sc;
    C[2] = -sc * cx;
    C[5] = -sc * cy;
    C[8] = 1.0;
}

/* The reference: the same conditioned rows x̃1 ⊗ a_s ⊗ b_t (a_s, b_t the lines through x̃2,
 * x̃3 parallel to the axes) solved by the SVD of A itself (tu_svd), deconditioned:
 * T_a = Σ_i C1_ia C2⁻¹ T̃_i C3⁻ᵀ. n ≤ 16. */
static void svd_trifocal(size_t n, const double *x1, const double *x2, const double *x3,
                         double T[27])
{
    double C[3][9], A[64 * 27], sv[27], Vt[27 * 27], Ci[2][9], U[27];
    size_t i;
    int k, a, j, q, p, r;
    assert_true(n <= 16);
    rms_conditioning(n, x1, C[0]);
    rms_conditioning(n, x2, C[1]);
    rms_conditioning(n, x3, C[2]);
    for (i = 0; i < n; i++) {
        double y[3][3], l2[2][3], l3[2][3];
        const double *x[3] = {x1 + 3 * i, x2 + 3 * i, x3 + 3 * i};
        for (k = 0; k < 3; k++) {
            double e[3] = {x[k][0] / x[k][2], x[k][1] / x[k][2], 1.0};
            tu_mat3_vec(C[k], e, y[k]);
        }
        l2[0][0] = 0; l2[0][1] = -1; l2[0][2] = y[1][1];
        l2[1][0] = 1; l2[1][1] = 0;  l2[1][2] = -y[1][0];
        l3[0][0] = 0; l3[0][1] = -1; l3[0][2] = y[2][1];
        l3[1][0] = 1; l3[1][1] = 0;  l3[1][2] = -y[2][0];
        for (p = 0; p < 2; p++)
            for (r = 0; r < 2; r++)
                for (a = 0; a < 3; a++)
                    for (j = 0; j < 3; j++)
                        for (q = 0; q < 3; q++)
                            A[(4 * i + 2 * (size_t)p + (size_t)r) * 27 + 9 * (size_t)a +
                              3 * (size_t)j + (size_t)q] = y[0][a] * l2[p][j] * l3[r][q];
    }
    tu_svd(4 * n, 27, A, sv, Vt);
    tu_inv3(C[1], Ci[0]);
    tu_inv3(C[2], Ci[1]);
    for (i = 0; i < 3; i++) /* U_i = C2⁻¹ T̃_i C3⁻ᵀ */
        for (j = 0; j < 3; j++)
            for (q = 0; q < 3; q++) {
                double t = 0;
                for (p = 0; p < 3; p++)
                    for (r = 0; r < 3; r++)
                        t += Ci[0][3 * j + p] * Vt[26 * 27 + 9 * i + 3 * (size_t)p + (size_t)r] *
                             Ci[1][3 * q + r];
                U[9 * i + 3 * (size_t)j + (size_t)q] = t;
            }
    for (a = 0; a < 3; a++)
        for (k = 0; k < 9; k++)
            T[9 * a + k] = C[0][a] * U[k] + C[0][3 + a] * U[9 + k] + C[0][6 + a] * U[18 + k];
}

/* RMS distance (pixels) of the points transferred into image 3 from their observations */
static double transfer_rms(const double T[27], size_t n, const double *x1, const double *x2,
                           const double *x3)
{
    double ss = 0;
    size_t i;
    for (i = 0; i < n; i++) {
        double y[3];
        assert_int_equal(po_trifocal_transfer(T, x1 + 3 * i, x2 + 3 * i, y), PO_OK);
        ss += pow(y[0] / y[2] - x3[3 * i], 2) + pow(y[1] / y[2] - x3[3 * i + 1], 2);
    }
    return sqrt(ss / (double)n);
}

/*
 * Issue 12 §2: exact data, one triplet 10…10⁴ times farther out than the rest (along the
 * image planes of cameras 1 and 2, in front of all three). po_trifocal_linear already left
 * its normal equations for a QR factor when they were ill-conditioned, but its rank test
 * (σ26 ≤ 1e-9 σ1) returned a false PO_EDEGENERATE at 10⁴; now POI_RANK_TOL. The transfer
 * RMS at most 10 times (plus 1e-11 px and 1e-15 of the largest coordinate: rounding) that
 * of the SVD of the same system.
 */
static void linear_far_triplet(void **state)
{
    tu_rng r;
    scene s;
    double X[4 * 12], x[3][3 * 12], T[27], Tr[27];
    int k, t, m;
    size_t i;
    (void)state;
    tu_seed(&r, 77);
    for (k = 1; k <= 4; k++)
        for (t = 0; t < 6; t++) {
            double d[3], nd, est, ref, eps_floor;
            make_scene(&r, 0, &s);
            random_points(&r, 12, X);
            cross(s.R[0] + 6, s.R[1] + 6, d);
            nd = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
            if (d[0] * s.R[2][6] + d[1] * s.R[2][7] + d[2] * s.R[2][8] < 0)
                nd = -nd;
            for (m = 0; m < 3; m++)
                X[44 + m] = 3.0 * pow(10.0, k) * d[m] / nd + X[44 + m];
            for (m = 0; m < 3; m++)
                for (i = 0; i < 12; i++)
                    project(s.P[m], X + 4 * i, x[m] + 3 * i);
            assert_int_equal(po_trifocal_linear(12, x[0], x[1], x[2], 0, NULL, NULL, NULL, T),
                             PO_OK);
            svd_trifocal(12, x[0], x[1], x[2], Tr);
            est = transfer_rms(T, 12, x[0], x[1], x[2]);
            ref = transfer_rms(Tr, 12, x[0], x[1], x[2]);
            eps_floor = 1e-11 + 1e-15 * tu_absmax(x[2], 36); /* rounding */
            if (getenv("PORIENT_TEST_VERBOSE") || !(est <= 10.0 * ref + eps_floor))
                print_message("far 1e%d in image 1, seed %d: transfer RMS %.3g, SVD %.3g\n",
                              k, t, est, ref);
            assert_true(est <= 10.0 * ref + eps_floor);
        }
}

static void linear_bad_input(void **state)
{
    tu_rng r;
    scene s;
    double T[27], keep[27];
    const double *x0, *x1, *x2, *l0, *l1, *l2;
    int k;
    (void)state;
    tu_seed(&r, 543);
    make_scene(&r, 0, &s);
    make_corr(&r, &s, 10, 13, 0.0, &g_corr);
    x0 = g_corr.x[0]; x1 = g_corr.x[1]; x2 = g_corr.x[2];
    l0 = g_corr.l[0]; l1 = g_corr.l[1]; l2 = g_corr.l[2];
    memset(keep, 0, sizeof keep);
    memcpy(T, keep, sizeof T);
    for (k = 0; k < 2; k++) {
        po_status (*f)(size_t, const double *, const double *, const double *, size_t,
                       const double *, const double *, const double *, double *) =
            k ? po_trifocal_algebraic : po_trifocal_linear;
        assert_int_equal(f(10, x0, x1, x2, 0, NULL, NULL, NULL, NULL), PO_EINVAL);
        assert_int_equal(f(10, NULL, x1, x2, 0, NULL, NULL, NULL, T), PO_EINVAL);
        assert_int_equal(f(10, x0, x1, x2, 13, l0, NULL, l2, T), PO_EINVAL);
        /* fewer than 26 constraints: 6 points = 24, 12 lines = 24, 5 points + 2 lines = 24 */
        assert_int_equal(f(6, x0, x1, x2, 0, NULL, NULL, NULL, T), PO_ETOOFEW);
        assert_int_equal(f(0, NULL, NULL, NULL, 12, l0, l1, l2, T), PO_ETOOFEW);
        assert_int_equal(f(5, x0, x1, x2, 2, l0, l1, l2, T), PO_ETOOFEW);
        assert_int_equal(f(0, NULL, NULL, NULL, 0, NULL, NULL, NULL, T), PO_ETOOFEW);
        assert_memory_equal(T, keep, sizeof T);
    }
    g_corr.x[1][7] = NAN;
    assert_int_equal(po_trifocal_linear(10, x0, x1, x2, 0, NULL, NULL, NULL, T), PO_ENONFINITE);
    g_corr.x[1][7] = 1.0;
    g_corr.l[2][4] = INFINITY;
    assert_int_equal(po_trifocal_linear(10, x0, x1, x2, 13, l0, l1, l2, T), PO_ENONFINITE);
    g_corr.l[2][4] = 1.0;
    /* a point at infinity has no pixel coordinates */
    g_corr.x[0][5] = 0.0;
    assert_int_equal(po_trifocal_linear(10, x0, x1, x2, 0, NULL, NULL, NULL, T), PO_EDEGENERATE);
    assert_memory_equal(T, keep, sizeof T);
}

static void linear_degenerate(void **state)
{
    tu_rng r;
    scene s;
    double T[27], keep[27] = {0}, X[4 * 20];
    size_t n;
    int k;
    (void)state;
    tu_seed(&r, 544);
    make_scene(&r, 0, &s);
    memcpy(T, keep, sizeof T);
    /* all points identical: the conditioning fails */
    random_points(&r, 1, X);
    for (n = 0; n < 10; n++)
        for (k = 0; k < 3; k++)
            project(s.P[k], X, g_corr.x[k] + 3 * n);
    assert_int_equal(po_trifocal_linear(10, g_corr.x[0], g_corr.x[1], g_corr.x[2], 0, NULL,
                                        NULL, NULL, T), PO_EDEGENERATE);
    /* ten points on one plane: the tensor is not determined (a homography family) */
    random_points(&r, 20, X);
    for (n = 0; n < 20; n++) {
        X[4 * n + 2] = 10.0 + 0.3 * X[4 * n] - 0.2 * X[4 * n + 1];
        for (k = 0; k < 3; k++)
            project(s.P[k], X + 4 * n, g_corr.x[k] + 3 * n);
    }
    assert_int_equal(po_trifocal_linear(20, g_corr.x[0], g_corr.x[1], g_corr.x[2], 0, NULL,
                                        NULL, NULL, T), PO_EDEGENERATE);
    assert_int_equal(po_trifocal_algebraic(20, g_corr.x[0], g_corr.x[1], g_corr.x[2], 0, NULL,
                                           NULL, NULL, T), PO_EDEGENERATE);
    assert_memory_equal(T, keep, sizeof T);
}

/* ---- extraction ---- */

static void extraction_exact(void **state)
{
    tu_rng r;
    int col, trial;
    (void)state;
    tu_seed(&r, 551);
    for (trial = 0; trial < 10; trial++) {
        scene s;
        double T[27], e2[3], e3[3], E2[3], E3[3], F12[9], F13[9], P2[12], P3[12], Tp[27];
        double X[4 * 20];
        int i, n;
        col = trial % 2;
        make_scene(&r, col, &s);
        true_tensor(&s, T);
        /* the epipoles: images of camera 1's centre */
        assert_int_equal(po_trifocal_epipoles(T, e2, e3), PO_OK);
        for (i = 0; i < 3; i++) {
            E2[i] = dot4(s.P[1] + 4 * i, s.C[0]);
            E3[i] = dot4(s.P[2] + 4 * i, s.C[0]);
        }
        assert_up_to_scale(e2, E2, 3, 1e-10);
        assert_up_to_scale(e3, E3, 3, 1e-10);
        /* F12, F13 in porient's orientation: x1ᵀ F12 x2 = 0, x1ᵀ F13 x3 = 0 */
        assert_int_equal(po_trifocal_fundamental(T, F12, F13), PO_OK);
        random_points(&r, 20, X);
        for (n = 0; n < 20; n++) {
            double x[3][3], Fx[3];
            for (i = 0; i < 3; i++) {
                project(s.P[i], X + 4 * n, x[i]);
                po_normalize(3, x[i]);
            }
            for (i = 0; i < 3; i++)
                Fx[i] = F12[3 * i] * x[1][0] + F12[3 * i + 1] * x[1][1] + F12[3 * i + 2] * x[1][2];
            assert_near(x[0][0] * Fx[0] + x[0][1] * Fx[1] + x[0][2] * Fx[2], 0.0, 1e-10);
            for (i = 0; i < 3; i++)
                Fx[i] = F13[3 * i] * x[2][0] + F13[3 * i + 1] * x[2][1] + F13[3 * i + 2] * x[2][2];
            assert_near(x[0][0] * Fx[0] + x[0][1] * Fx[1] + x[0][2] * Fx[2], 0.0, 1e-10);
        }
        /* cameras with P1 = [I|0] reproducing T */
        assert_int_equal(po_trifocal_projections(T, P2, P3), PO_OK);
        assert_int_equal(po_trifocal_from_projections(I34, P2, P3, Tp), PO_OK);
        assert_up_to_scale(Tp, T, 27, 1e-10);
    }
}

static void extraction_bad_input(void **state)
{
    double T[27] = {0}, e[3] = {4, 4, 4}, F[9], P[12], Q[12];
    (void)state;
    assert_int_equal(po_trifocal_epipoles(NULL, e, e), PO_EINVAL);
    assert_int_equal(po_trifocal_fundamental(NULL, F, F), PO_EINVAL);
    assert_int_equal(po_trifocal_projections(NULL, P, Q), PO_EINVAL);
    assert_int_equal(po_trifocal_projections(T, NULL, Q), PO_EINVAL);
    assert_int_equal(po_trifocal_epipoles(T, e, e), PO_EDEGENERATE);
    assert_int_equal(po_trifocal_fundamental(T, F, NULL), PO_EDEGENERATE);
    assert_int_equal(po_trifocal_projections(T, P, Q), PO_EDEGENERATE);
    T[4] = NAN;
    assert_int_equal(po_trifocal_epipoles(T, e, NULL), PO_ENONFINITE);
    assert_int_equal(po_trifocal_fundamental(T, NULL, F), PO_ENONFINITE);
    assert_int_equal(po_trifocal_projections(T, P, Q), PO_ENONFINITE);
    assert_near(e[0], 4, 0);
}

/* ---- relative orientation with known K ---- */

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

/* ---- §6.2 maximum-likelihood tensor (H&Z Alg. 16.2) ---- */

#ifdef PORIENT_NO_MALLOC
#define DEGENERATE_OR_UNSUPPORTED PO_EUNSUPPORTED /* checked before the data */
#else
#define DEGENERATE_OR_UNSUPPORTED PO_EDEGENERATE

static double sq_(double a)
{
    return a * a;
}

/* squared reprojection error (pixels²) of X in the three cameras */
static double reproj_cost(const double *const P[3], const double X[4], const double *const x[3])
{
    double c = 0.0, y[3];
    int k;
    for (k = 0; k < 3; k++) {
        project(P[k], X, y);
        c += sq_(y[0] - x[k][0] / x[k][2]) + sq_(y[1] - x[k][1] / x[k][2]);
    }
    return c;
}

/*
 * Optimal triangulation from three views, computed independently of the library's bundle:
 * po_triangulate from views 1 and 2, then Gauss–Newton on the homogeneous X (unit norm,
 * its largest coordinate held, central-difference Jacobian) with step halving, so that the
 * cost never increases. Returns the minimal squared reprojection error (pixels²).
 */
static double triangulate3(const double *const P[3], const double *const x[3])
{
    double X[4], c;
    int it, m = 0, j;
    assert_int_equal(po_triangulate(P[0], P[1], x[0], x[1], X), PO_OK);
    for (j = 1; j < 4; j++)
        if (fabs(X[j]) > fabs(X[m]))
            m = j;
    c = reproj_cost(P, X, x);
    for (it = 0; it < 50; it++) {
        double J[6][3], r0[6], N[9] = {0}, Ni[9], g[3] = {0}, d[3], Xt[4], ct = c, y[3];
        int k, q, a, b, col[3], halve;
        for (a = 0, q = 0; q < 4; q++)
            if (q != m)
                col[a++] = q;
        for (k = 0; k < 3; k++) {
            project(P[k], X, y);
            r0[2 * k] = y[0] - x[k][0] / x[k][2];
            r0[2 * k + 1] = y[1] - x[k][1] / x[k][2];
        }
        for (q = 0; q < 3; q++) {
            double Xp[4], Xm[4], yp[3], ym[3], h = 1e-6 * fabs(X[m]);
            memcpy(Xp, X, sizeof Xp);
            memcpy(Xm, X, sizeof Xm);
            Xp[col[q]] += h;
            Xm[col[q]] -= h;
            for (k = 0; k < 3; k++) {
                project(P[k], Xp, yp);
                project(P[k], Xm, ym);
                J[2 * k][q] = (yp[0] - ym[0]) / (2 * h);
                J[2 * k + 1][q] = (yp[1] - ym[1]) / (2 * h);
            }
        }
        for (a = 0; a < 3; a++) {
            for (b = 0; b < 3; b++)
                for (k = 0; k < 6; k++)
                    N[3 * a + b] += J[k][a] * J[k][b];
            for (k = 0; k < 6; k++)
                g[a] += J[k][a] * r0[k];
        }
        tu_inv3(N, Ni);
        tu_mat3_vec(Ni, g, d);
        for (halve = 0; halve < 20; halve++) {
            memcpy(Xt, X, sizeof Xt);
            for (q = 0; q < 3; q++)
                Xt[col[q]] -= d[q];
            ct = reproj_cost(P, Xt, x);
            if (ct <= c)
                break;
            for (q = 0; q < 3; q++)
                d[q] *= 0.5;
        }
        if (!(ct <= c))
            break;
        memcpy(X, Xt, sizeof X);
        if (c - ct <= 1e-14 * c) {
            c = ct;
            break;
        }
        c = ct;
    }
    return c;
}

/* RMS of the 6n coordinate residuals (pixels) of the cameras with every point of c
 * triangulated optimally */
static double rms_optimal_points(const double P1[12], const double P2[12],
                                 const double P3[12], const corr *c)
{
    const double *const P[3] = {P1, P2, P3};
    double s = 0.0;
    size_t n;
    for (n = 0; n < c->np; n++) {
        const double *const x[3] = {c->x[0] + 3 * n, c->x[1] + 3 * n, c->x[2] + 3 * n};
        s += triangulate3(P, x);
    }
    return sqrt(s / (6.0 * (double)c->np));
}

static double dot_n(const double *a, const double *b, int n)
{
    double s = 0.0;
    int i;
    for (i = 0; i < n; i++)
        s += a[i] * b[i];
    return s;
}
#endif

static po_status optimal(const corr *c, double T[27], double P2[12], double P3[12],
                         double *rms)
{
    return po_trifocal_optimal(c->np, c->x[0], c->x[1], c->x[2], T, P2, P3, rms);
}

#ifdef PORIENT_NO_MALLOC
/* the no-malloc build has no memory for the points: PO_EUNSUPPORTED (after the checks of
 * the arguments) */
static void optimal_exact(void **state)
{
    tu_rng r;
    scene s;
    double T[27];
    (void)state;
    tu_seed(&r, 581);
    make_scene(&r, 0, &s);
    make_corr(&r, &s, 20, 0, 0.0, &g_corr);
    assert_int_equal(optimal(&g_corr, T, NULL, NULL, NULL), PO_EUNSUPPORTED);
    assert_int_equal(po_trifocal_optimal(6, g_corr.x[0], g_corr.x[1], g_corr.x[2], T, NULL,
                                         NULL, NULL), PO_ETOOFEW);
}
#else
/* exact triplets (general and collinear centres, 7 to 300 points): the true tensor to
 * 1e-9 up to scale, RMS 0, and P2, P3 reproduce T */
static void optimal_exact(void **state)
{
    static const size_t ns[] = {7, 12, 50, 300};
    tu_rng r;
    int col, c;
    (void)state;
    tu_seed(&r, 581);
    for (col = 0; col < 2; col++)
        for (c = 0; c < 4; c++) {
            scene s;
            double T[27], Te[27], Tp[27], Ta[27], P2[12], P3[12], rms = -1.0;
            make_scene(&r, col, &s);
            true_tensor(&s, T);
            make_corr(&r, &s, ns[c], 0, 0.0, &g_corr);
            assert_int_equal(optimal(&g_corr, Te, P2, P3, &rms), PO_OK);
            assert_up_to_scale(Te, T, 27, 1e-9);
            assert_true(rms >= 0.0 && rms < 1e-9);
            assert_int_equal(po_trifocal_from_projections(I34, P2, P3, Tp), PO_OK);
            assert_up_to_scale(Tp, Te, 27, 1e-12);
            assert_true(dot_n(Tp, Te, 27) > 0.0); /* a positive multiple */
            assert_int_equal(estimate(&g_corr, 1, Ta), PO_OK);
            assert_true(dot_n(Ta, Te, 27) > 0.0); /* the algebraic tensor's sign */
            assert_near(sqrt(dot4(P2, P2) + dot4(P2 + 4, P2 + 4) + dot4(P2 + 8, P2 + 8)), 1.0,
                        1e-12);
            /* optional outputs */
            assert_int_equal(optimal(&g_corr, Tp, NULL, NULL, NULL), PO_OK);
            assert_vec_near(Tp, Te, 27, 0.0);
        }
}
#endif

/*
 * σ = 0.5 px, 50 and 300 points, general and collinear centres. Checked against quantities
 * computed another way: the cost is the minimum, so no lower than that of the algebraic
 * tensor's cameras or the TRUE cameras with the points triangulated optimally (the
 * independent Gauss–Newton triangulate3); the RMS is near its expectation
 * σ √((6n − (3n + 18)) / (6n)) (6n measurements; 3n + 33 unknowns less the 15 of the
 * projective gauge); the tensor transfers exact triplets better than the algebraic one.
 */
static void optimal_noisy(void **state)
{
#ifdef PORIENT_NO_MALLOC
    (void)state;
#else
    static const size_t ns[] = {50, 300};
    static corr test;
    tu_rng r;
    int col, c;
    (void)state;
    tu_seed(&r, 582);
    for (col = 0; col < 2; col++)
        for (c = 0; c < 2; c++) {
            const double sigma = 0.5;
            size_t n = ns[c];
            scene s;
            double T[27], Ta[27], Tm[27], P2[12], P3[12], Q2[12], Q3[12], Tp[27];
            double rms, ra, rt, expect, em, ea, eg, P1h[12], P2h[12], P3h[12], H[16], M[9];
            int i, j;
            make_scene(&r, col, &s);
            true_tensor(&s, T);
            make_corr(&r, &s, n, 0, sigma, &g_corr);
            make_corr(&r, &s, 200, 0, 0.0, &test);
            assert_int_equal(optimal(&g_corr, Tm, P2, P3, &rms), PO_OK);
            assert_int_equal(po_trifocal_from_projections(I34, P2, P3, Tp), PO_OK);
            assert_up_to_scale(Tp, Tm, 27, 1e-12);
            assert_int_equal(estimate(&g_corr, 1, Ta), PO_OK);
            assert_int_equal(po_trifocal_projections(Ta, Q2, Q3), PO_OK);
            ra = rms_optimal_points(I34, Q2, Q3, &g_corr);
            /* the true cameras, transformed so that P1 = [I | 0] (any frame will do) */
            memcpy(M, s.P[0], 3 * sizeof(double));
            memcpy(M + 3, s.P[0] + 4, 3 * sizeof(double));
            memcpy(M + 6, s.P[0] + 8, 3 * sizeof(double));
            {
                double Mi[9], p4[3] = {s.P[0][3], s.P[0][7], s.P[0][11]}, t[3];
                tu_inv3(M, Mi);
                tu_mat3_vec(Mi, p4, t);
                for (i = 0; i < 4; i++)
                    for (j = 0; j < 4; j++)
                        H[4 * i + j] = i < 3 ? (j < 3 ? Mi[3 * i + j] : -t[i])
                                             : (j < 3 ? 0.0 : 1.0);
            }
            for (i = 0; i < 3; i++)
                for (j = 0; j < 4; j++) {
                    int q;
                    P1h[4 * i + j] = P2h[4 * i + j] = P3h[4 * i + j] = 0.0;
                    for (q = 0; q < 4; q++) {
                        P1h[4 * i + j] += s.P[0][4 * i + q] * H[4 * q + j];
                        P2h[4 * i + j] += s.P[1][4 * i + q] * H[4 * q + j];
                        P3h[4 * i + j] += s.P[2][4 * i + q] * H[4 * q + j];
                    }
                }
            assert_vec_near(P1h, I34, 12, 1e-12);
            rt = rms_optimal_points(I34, P2h, P3h, &g_corr);
            expect = sigma * sqrt((double)(3 * n - 18) / (double)(6 * n));
            em = transfer_error(Tm, &test);
            ea = transfer_error(Ta, &test);
            eg = transfer_error(T, &test);
            print_message("ML, %zu points, σ = %.1f (%s centres): RMS %.4f px (expected %.4f; "
                          "algebraic cameras %.4f, true cameras %.4f); transfer of exact "
                          "triplets %.4f px (algebraic %.4f, true %.1e)\n", n, sigma,
                          col ? "collinear" : "general", rms, expect, ra, rt, em, ea, eg);
            /* the same cost evaluated independently */
            assert_true(rms <= ra);
            assert_true(rms <= rt);
            /* χ² with 3n − 18 dof: relative spread of the RMS ≈ 1/√(2(3n − 18)), 6 % and
             * 2.4 %; allow about three of them */
            assert_true(fabs(rms / expect - 1.0) < (n < 100 ? 0.2 : 0.08));
            /* a single sample may transfer worse than the algebraic tensor (measured
             * 0.237 against 0.209 px in the first case): see optimal_transfer */
            assert_true(em <= 1.35 * ea);
            assert_true(eg < 1e-6);
        }
#endif
}

/*
 * Point transfer of the ML tensor against the algebraic one, exact test triplets, σ = 0.5
 * px, 50 points, over NTRIAL scenes per kind of centres: the ML tensor is better on
 * average (it is the efficient estimate), not in every sample. Measured here: mean 0.382
 * against 0.457 px (general centres), 0.469 against 0.517 (collinear), better in 7 of the
 * 10 each, the worst ratios 1.17 and 1.14; in numpy runs of 20 similar scenes the median
 * ratio was 0.93–0.94, single samples up to 1.27.
 */
#define NTRIAL 10
static void optimal_transfer(void **state)
{
#ifdef PORIENT_NO_MALLOC
    (void)state;
#else
    static corr test;
    tu_rng r;
    int col, t;
    (void)state;
    tu_seed(&r, 584);
    for (col = 0; col < 2; col++) {
        double sm = 0.0, sa = 0.0, worst = 0.0;
        int better = 0;
        for (t = 0; t < NTRIAL; t++) {
            scene s;
            double Tm[27], Ta[27], em, ea;
            make_scene(&r, col, &s);
            make_corr(&r, &s, 50, 0, 0.5, &g_corr);
            make_corr(&r, &s, 200, 0, 0.0, &test);
            assert_int_equal(optimal(&g_corr, Tm, NULL, NULL, NULL), PO_OK);
            assert_int_equal(estimate(&g_corr, 1, Ta), PO_OK);
            em = transfer_error(Tm, &test);
            ea = transfer_error(Ta, &test);
            sm += em;
            sa += ea;
            better += em <= ea;
            worst = fmax(worst, em / ea);
        }
        print_message("ML, %d scenes of 50 points, σ = 0.5 (%s centres): mean transfer of "
                      "exact triplets %.4f px (algebraic %.4f), better in %d, worst ratio "
                      "%.3f\n", NTRIAL, col ? "collinear" : "general", sm / NTRIAL,
                      sa / NTRIAL, better, worst);
        assert_true(sm <= sa);
        assert_true(better >= NTRIAL / 2);
        assert_true(worst <= 1.35);
    }
#endif
}

static void optimal_bad_input(void **state)
{
    tu_rng r;
    scene s;
    double T[27], P2[12], P3[12], rms = 7.0, X[4 * 20], keep;
    size_t i;
    int k;
    (void)state;
    tu_seed(&r, 583);
    make_scene(&r, 0, &s);
    make_corr(&r, &s, 20, 0, 0.3, &g_corr);
    for (i = 0; i < 27; i++)
        T[i] = 9.0;
    P2[0] = P3[0] = 9.0;
    assert_int_equal(po_trifocal_optimal(20, NULL, g_corr.x[1], g_corr.x[2], T, P2, P3,
                                         &rms), PO_EINVAL);
    assert_int_equal(po_trifocal_optimal(20, g_corr.x[0], NULL, g_corr.x[2], T, P2, P3,
                                         &rms), PO_EINVAL);
    assert_int_equal(po_trifocal_optimal(20, g_corr.x[0], g_corr.x[1], NULL, T, P2, P3,
                                         &rms), PO_EINVAL);
    assert_int_equal(po_trifocal_optimal(20, g_corr.x[0], g_corr.x[1], g_corr.x[2], NULL, P2,
                                         P3, &rms), PO_EINVAL);
    assert_int_equal(po_trifocal_optimal(6, g_corr.x[0], g_corr.x[1], g_corr.x[2], T, P2, P3,
                                         &rms), PO_ETOOFEW);
    assert_int_equal(po_trifocal_optimal(0, NULL, NULL, NULL, T, P2, P3, &rms), PO_EINVAL);
    keep = g_corr.x[1][7];
    g_corr.x[1][7] = NAN;
    assert_int_equal(optimal(&g_corr, T, P2, P3, &rms), PO_ENONFINITE);
    g_corr.x[1][7] = INFINITY;
    assert_int_equal(optimal(&g_corr, T, P2, P3, &rms), PO_ENONFINITE);
    g_corr.x[1][7] = keep;
    keep = g_corr.x[2][3 * 5 + 2];
    g_corr.x[2][3 * 5 + 2] = 0.0; /* a point at infinity */
    assert_int_equal(optimal(&g_corr, T, P2, P3, &rms), PO_EDEGENERATE);
    g_corr.x[2][3 * 5 + 2] = keep;
    /* all points identical */
    for (k = 0; k < 3; k++)
        for (i = 1; i < 20; i++)
            memcpy(g_corr.x[k] + 3 * i, g_corr.x[k], 3 * sizeof(double));
    assert_int_equal(optimal(&g_corr, T, P2, P3, &rms), DEGENERATE_OR_UNSUPPORTED);
    /* all 3D points on one line (collinear images), and on one plane */
    for (i = 0; i < 20; i++) {
        double t = tu_uniform(&r, -2.0, 2.0);
        X[4 * i] = t;
        X[4 * i + 1] = 0.5 * t;
        X[4 * i + 2] = 10.0 + 0.3 * t;
        X[4 * i + 3] = 1.0;
    }
    for (k = 0; k < 3; k++)
        for (i = 0; i < 20; i++)
            project(s.P[k], X + 4 * i, g_corr.x[k] + 3 * i);
    assert_int_equal(optimal(&g_corr, T, P2, P3, &rms), DEGENERATE_OR_UNSUPPORTED);
    for (i = 0; i < 20; i++) {
        X[4 * i] = tu_uniform(&r, -2.0, 2.0);
        X[4 * i + 1] = tu_uniform(&r, -2.0, 2.0);
        X[4 * i + 2] = 10.0 + 0.2 * X[4 * i] - 0.1 * X[4 * i + 1];
    }
    for (k = 0; k < 3; k++)
        for (i = 0; i < 20; i++)
            project(s.P[k], X + 4 * i, g_corr.x[k] + 3 * i);
    assert_int_equal(optimal(&g_corr, T, P2, P3, &rms), DEGENERATE_OR_UNSUPPORTED);
    /* outputs untouched on error */
    for (i = 0; i < 27; i++)
        assert_near(T[i], 9.0, 0.0);
    assert_near(P2[0], 9.0, 0.0);
    assert_near(P3[0], 9.0, 0.0);
    assert_near(rms, 7.0, 0.0);
}

/* ---- real data: VGG Model House and Corridor, views 0, 1, 2 ---- */

typedef struct vgg {
    double P[3][12];
    corr c;           /* all point and line triplets seen in the three views */
    double seg[3][4 * MAXC]; /* the line segments' end points */
} vgg;

static vgg g_vgg;

/* count the text lines of a file */
static long count_lines(const char *path)
{
    FILE *f = fopen(path, "r");
    long n = 0;
    int ch, last = '\n';
    if (!f)
        return -1;
    while ((ch = fgetc(f)) != EOF) {
        if (ch == '\n')
            n++;
        last = ch;
    }
    if (last != '\n')
        n++;
    fclose(f);
    return n;
}

/* the nview index table (rows × nviews; '*' and -1 mean "not seen"); malloc'ed */
static int *read_nview(const char *path, int nviews, long *rows)
{
    FILE *f = fopen(path, "r");
    long cap = 1024, n = 0;
    int *v = malloc((size_t)cap * sizeof *v);
    char tok[64];
    assert_non_null(f);
    assert_non_null(v);
    while (fscanf(f, "%63s", tok) == 1) {
        if (n == cap) {
            cap *= 2;
            v = realloc(v, (size_t)cap * sizeof *v);
            assert_non_null(v);
        }
        v[n++] = (tok[0] == '*') ? -1 : atoi(tok);
    }
    fclose(f);
    assert_int_equal(n % nviews, 0);
    *rows = n / nviews;
    return v;
}

static void load_vgg(const char *set, const char *prefix, int nviews, vgg *g)
{
    char rel[256];
    double *pts[3], *segs[3];
    long npts[3], ncols[3], nr, nrl, i;
    int *idx, *idxl, k;
    for (k = 0; k < 3; k++) {
        double *P;
        long m, nl;
        snprintf(rel, sizeof rel, "vgg/%s/3D/%s.%03d.P", set, prefix, k);
        assert_int_equal(tu_read_doubles(tu_data_path(rel), &P), 12);
        memcpy(g->P[k], P, sizeof g->P[k]);
        free(P);
        snprintf(rel, sizeof rel, "vgg/%s/2D/%s.%03d.corners", set, prefix, k);
        npts[k] = tu_read_doubles(tu_data_path(rel), &pts[k]) / 2;
        assert_true(npts[k] > 0);
        snprintf(rel, sizeof rel, "vgg/%s/2D/%s.%03d.lines", set, prefix, k);
        m = tu_read_doubles(tu_data_path(rel), &segs[k]);
        nl = count_lines(tu_data_path(rel));
        assert_true(m > 0 && nl > 0 && m % nl == 0);
        ncols[k] = m / nl; /* 4, or 6 for the model house (two columns to ignore) */
    }
    snprintf(rel, sizeof rel, "vgg/%s/2D/%s.nview-corners", set, prefix);
    idx = read_nview(tu_data_path(rel), nviews, &nr);
    snprintf(rel, sizeof rel, "vgg/%s/2D/%s.nview-lines", set, prefix);
    idxl = read_nview(tu_data_path(rel), nviews, &nrl);
    g->c.np = g->c.nl = 0;
    for (i = 0; i < nr && g->c.np < MAXC; i++) {
        const int *row = idx + i * nviews;
        if (row[0] < 0 || row[1] < 0 || row[2] < 0)
            continue;
        for (k = 0; k < 3; k++) {
            double *x = g->c.x[k] + 3 * g->c.np;
            assert_true(row[k] < npts[k]);
            x[0] = pts[k][2 * row[k]];
            x[1] = pts[k][2 * row[k] + 1];
            x[2] = 1.0;
        }
        g->c.np++;
    }
    for (i = 0; i < nrl && g->c.nl < MAXC; i++) {
        const int *row = idxl + i * nviews;
        if (row[0] < 0 || row[1] < 0 || row[2] < 0)
            continue;
        for (k = 0; k < 3; k++) {
            const double *sg = segs[k] + ncols[k] * row[k];
            double a[3] = {sg[0], sg[1], 1.0}, b[3] = {sg[2], sg[3], 1.0};
            memcpy(g->seg[k] + 4 * g->c.nl, sg, 4 * sizeof(double));
            cross(a, b, g->c.l[k] + 3 * g->c.nl);
        }
        g->c.nl++;
    }
    for (k = 0; k < 3; k++) {
        free(pts[k]);
        free(segs[k]);
    }
    free(idx);
    free(idxl);
}

/* median line transfer error (pixels): mean distance of the two end points of the segment
 * in image 1 from the line transferred from images 2 and 3 */
static double line_transfer_error(const double T[27], const vgg *g)
{
    double e[MAXC];
    size_t n, m = 0;
    for (n = 0; n < g->c.nl; n++) {
        double l1[3], d0, d1, h;
        const double *sg = g->seg[0] + 4 * n;
        if (po_trifocal_transfer_line(T, g->c.l[1] + 3 * n, g->c.l[2] + 3 * n, l1) != PO_OK)
            continue;
        h = hypot(l1[0], l1[1]);
        d0 = fabs(l1[0] * sg[0] + l1[1] * sg[1] + l1[2]) / h;
        d1 = fabs(l1[0] * sg[2] + l1[1] * sg[3] + l1[2]) / h;
        e[m++] = 0.5 * (d0 + d1);
    }
    assert_true(m > g->c.nl / 2);
    return median(e, m);
}

/* the first n point triplets of g, and optionally all its lines */
static po_status estimate_subset(const vgg *g, size_t step, size_t n, int lines,
                                 double T[27])
{
    static double x[3][3 * MAXC];
    size_t i;
    int k;
    for (i = 0; i < n; i++)
        for (k = 0; k < 3; k++)
            memcpy(x[k] + 3 * i, g->c.x[k] + 3 * (i * step), 3 * sizeof(double));
    return po_trifocal_linear(n, x[0], x[1], x[2], lines ? g->c.nl : 0, g->c.l[0], g->c.l[1],
                              g->c.l[2], T);
}

static void vgg_triplet(const char *set, const char *prefix, int nviews, int lines_ok)
{
    double Tg[27], Tl[27], Ta[27], Tm[27], eg, el, ea, em, lg, ll, la, lm;
    size_t nl;
    load_vgg(set, prefix, nviews, &g_vgg);
    assert_true(g_vgg.c.np > 100 && g_vgg.c.nl >= 20);
    assert_int_equal(po_trifocal_from_projections(g_vgg.P[0], g_vgg.P[1], g_vgg.P[2], Tg),
                     PO_OK);
    nl = g_vgg.c.nl;
    g_vgg.c.nl = 0; /* points alone */
    assert_int_equal(estimate(&g_vgg.c, 0, Tl), PO_OK);
    assert_int_equal(estimate(&g_vgg.c, 1, Ta), PO_OK);
    g_vgg.c.nl = nl;
    eg = transfer_error(Tg, &g_vgg.c);
    el = transfer_error(Tl, &g_vgg.c);
    ea = transfer_error(Ta, &g_vgg.c);
    print_message("%s: median point transfer %.3f px (given cameras), %.3f (linear), "
                  "%.3f (algebraic)\n", set, eg, el, ea);
    assert_true(eg < 1.0);
    assert_true(el <= 1.1 * eg);
    assert_true(ea <= 1.1 * eg);
    /* points and lines in one estimate: lines never make the point transfer worse, and
     * (Corridor) the line transfer is that of the given cameras */
    assert_int_equal(estimate_subset(&g_vgg, 1, g_vgg.c.np, 1, Tm), PO_OK);
    em = transfer_error(Tm, &g_vgg.c);
    lg = line_transfer_error(Tg, &g_vgg);
    ll = line_transfer_error(Tl, &g_vgg);
    la = line_transfer_error(Ta, &g_vgg);
    lm = line_transfer_error(Tm, &g_vgg);
    print_message("%s: %zu points + %zu lines: point transfer %.3f px; line transfer %.3f px "
                  "(given), %.3f (points, linear), %.3f (points, algebraic), %.3f (points and "
                  "lines, linear)\n", set, g_vgg.c.np, g_vgg.c.nl, em, lg, ll, la, lm);
    assert_true(em <= el);
    /* the line bound, met on both sets by the consistent tensor of the points
     * (Model House 0.354 against 0.381, Corridor 0.178 against 0.195) */
    assert_true(la <= 1.1 * lg);
    if (lines_ok) {
        /* Corridor: the linear tensor too (0.194 against 0.195: tight), and with the lines
         * that of the given cameras (0.173 against 0.177) */
        assert_true(ll <= 1.1 * lg);
        assert_true(lm <= lg);
    } else {
        /* Model House 0–2: the linear tensor misses the bound, see vgg_model_house
         * (measured 0.423 = 1.22 lg from the points, 0.451 = 1.066 ll with the lines) */
        assert_true(ll <= 1.25 * lg);
        assert_true(lm <= 1.07 * ll);
    }
}

/*
 * Model House 0–2 (sideways motion, 298 points, 30 lines): the line bound
 * (1.1 × 0.346 = 0.381 px, the median line transfer of the given cameras) is met by every
 * geometrically consistent tensor of the three views' points — algebraic 0.354, Euclidean
 * (K from the given P) 0.374, and the maximum-likelihood one (a bundle adjustment of three
 * projective cameras over the 298 point triplets, numpy) 0.377; 0.358 with the segments
 * in the bundle too — but by no linear one: 0.423 from the points, 0.451 with the lines.
 * The linear tensor has 26 dof against 18: its 8 inconsistent directions, which the
 * point constraints fix poorly, enter l2ᵀ T_i l3 (e.g. three short, well-determined
 * segments: 0.14, 0.16, 0.17 px with the given cameras, 0.38, 0.41, 1.15 px linear). No
 * principled variant of the linear estimate closes it (numpy, points alone): iteratively
 * reweighted by the first-order variances of the four constraints 0.431; whitened by
 * their 4×4 covariance not convergent (it oscillates between 0.37 and 0.72 px, and
 * diverges with the pseudo-inverse of rank 3: one combination of the four is of second
 * order in the noise); all nine rows of [x2]× G [x3]× 0.605; with the lines, their
 * segments' end points known and each pair whitened 2×2, at the variance ratio of the
 * bundle (lines ≈ 0.74 σ² of the points) 0.423 — only weights about 10× that ratio reach
 * 0.366, by fitting the very lines the error is measured on.
 * The median of 30 values is also fragile: it is the mean of the 15th and 16th, in the
 * gap between the well-determined lines (≤ 0.26 px given) and the others (≥ 0.43), and
 * on the other Model House triplets even the ML tensor's ratio to the given cameras
 * ranges from 0.84 to 1.26 (1–3 … 4–6). Details: tests/data/vgg/README.md.
 */
static void vgg_model_house(void **state)
{
    (void)state;
    vgg_triplet("model_house", "house", 10, 0);
}

static void vgg_corridor(void **state)
{
    (void)state;
    vgg_triplet("corridor", "bt", 11, 1);
}

/*
 * The ML tensor of the VGG triplets (views 0–2, all point triplets) against a maximum-
 * likelihood bundle computed independently: numpy, three projective cameras (the first
 * fixed) and the points, dense Levenberg–Marquardt with central-difference Jacobians,
 * started from the GIVEN cameras and 3D points (not from an algebraic tensor). Its tensors
 * (unit norm) and median transfer errors: Model House point 0.482 px, line 0.377 px;
 * Corridor 0.334, 0.164. Same minimum: the tensors agree to ~2e-7 (scale-free), the medians
 * to 1e-6 relative. The bounds: within 10 % of the given cameras' (0.476 / 0.346,
 * 0.347 / 0.177).
 */
static const double T_ml_house[27] = {
    -5.118122408368e-02, -4.720917501239e-03, -2.023081980374e-05, 2.354230748023e-03,
    1.446543612390e-06,  -1.198906786272e-06, 2.982980830037e-05,  1.223302746475e-06,
    -3.295324601093e-09, 3.371185342912e-06,  6.310810245766e-02,  1.983653890216e-06,
    -1.116327279831e-01, -2.287924859772e-03, 1.252618707180e-05,  -1.778364489243e-06,
    -1.523109437444e-07, 1.959057632765e-10,  9.784329642475e-01,  4.903522013268e-02,
    7.468910544325e-02,  -2.456329479298e-02, -6.790894173140e-04, 2.702328986096e-03,
    -1.222816696905e-01, -5.001127035107e-03, 1.354833546071e-05};
static const double T_ml_corridor[27] = {
    -6.835046781311e-02, -1.121377459826e-01, -6.125855850424e-04, 6.037274807616e-02,
    -3.689662971254e-04, -4.018720238404e-06, 3.346529839219e-04,  1.367533938320e-06,
    -3.564271519654e-09, 1.741193761079e-04,  8.769687580392e-02,  1.827699622923e-06,
    -1.556506822017e-01, -5.107899345499e-02, -6.116019056620e-04, -8.858843642908e-07,
    3.357813861299e-04,  9.041614476524e-10,  6.226281121385e-01,  -1.757264134863e-01,
    8.675145990243e-02,  6.894767442223e-01,  5.872103618740e-02,  6.196706016875e-02,
    -1.522269239189e-01, -1.125596111162e-01, -2.750710045457e-04};

static po_status optimal_seg(const vgg *g, double T[27], double P2[12], double P3[12],
                             double *rms);

/* the ML tensor of a VGG triplet's points (segments = 0) or points and segments against
 * the numpy bundle's tensor Tref and its median point / line transfer e_ref, l_ref */
static void vgg_optimal(const char *set, const char *prefix, int nviews, int segments,
                        const double Tref[27], double e_ref, double l_ref)
{
    double Tg[27], Tm[27], P2[12], P3[12], rms, eg, lg, em, lm, dist;
    po_status st;
    load_vgg(set, prefix, nviews, &g_vgg);
    assert_int_equal(po_trifocal_from_projections(g_vgg.P[0], g_vgg.P[1], g_vgg.P[2], Tg),
                     PO_OK);
    st = segments ? optimal_seg(&g_vgg, Tm, P2, P3, &rms) : optimal(&g_vgg.c, Tm, P2, P3, &rms);
#ifdef PORIENT_NO_MALLOC
    assert_int_equal(st, PO_EUNSUPPORTED);
    (void)Tref; (void)e_ref; (void)l_ref; (void)eg; (void)lg; (void)em; (void)lm; (void)dist;
#else
    assert_int_equal(st, PO_OK);
    eg = transfer_error(Tg, &g_vgg.c);
    lg = line_transfer_error(Tg, &g_vgg);
    em = transfer_error(Tm, &g_vgg.c);
    lm = line_transfer_error(Tm, &g_vgg);
    dist = tu_scale_free_dist(Tm, Tref, 27);
    print_message("%s: ML tensor of %zu points + %zu segments: RMS %.4f px, median point "
                  "transfer %.4f px (given cameras %.4f, numpy bundle %.4f), line %.4f (given "
                  "%.4f, numpy %.4f); distance to the numpy tensor %.1e\n", set, g_vgg.c.np,
                  segments ? g_vgg.c.nl : 0, rms, em, eg, e_ref, lm, lg, l_ref, dist);
    assert_true(dist < 1e-5);
    assert_true(fabs(em / e_ref - 1.0) < 0.01);
    assert_true(fabs(lm / l_ref - 1.0) < 0.01);
    assert_true(em <= 1.1 * eg);
    assert_true(lm <= 1.1 * lg);
#endif
}

static void vgg_model_house_optimal(void **state)
{
    (void)state;
    vgg_optimal("model_house", "house", 10, 0, T_ml_house, 0.482, 0.377);
}

static void vgg_corridor_optimal(void **state)
{
    (void)state;
    vgg_optimal("corridor", "bt", 11, 0, T_ml_corridor, 0.334, 0.164);
}

/* DESIGN.md "Points and lines in one estimate": Corridor views 0–2, ten points (evenly
 * spread over the triplets) and all 69 lines: the lines must not make it worse */
static void vgg_corridor_ten_points_and_lines(void **state)
{
    double Tp[27], Tm[27], ep, em;
    size_t step;
    (void)state;
    load_vgg("corridor", "bt", 11, &g_vgg);
    assert_int_equal(g_vgg.c.nl, 69);
    step = g_vgg.c.np / 10;
    assert_int_equal(estimate_subset(&g_vgg, step, 10, 0, Tp), PO_OK);
    assert_int_equal(estimate_subset(&g_vgg, step, 10, 1, Tm), PO_OK);
    ep = transfer_error(Tp, &g_vgg.c);
    em = transfer_error(Tm, &g_vgg.c);
    print_message("corridor, 10 points: median transfer %.3f px; with the 69 lines %.3f px\n",
                  ep, em);
    assert_true(em <= 0.75 * ep); /* measured 0.726 / 1.027 */
}

/* the same over NCHOICE seeded random choices of ten points. Measured: median ratio 0.891 to
 * the points alone, 19 of the 20 better (≤ 0.98), one 1.25 times worse (there the weighted
 * points alone give 0.49: the ten leave a weak direction of the tensor, which any weight of
 * the lines decides). Before (lines' segment position ignored, weights capped at 0.1 σ,
 * factor from variance components) 20 other random choices ranged from 0.27 to 2.2.
 * The lines hold more than a linear estimate can use: a maximum-likelihood bundle (numpy,
 * the ten points and the 69 segments) is 0.30–0.89 times the bundle of the ten alone on
 * these 20 choices, median 0.63, and a linear estimate whitened with the segments' end
 * points known still ranges up to 1.2–1.9 (tests/data/vgg/README.md). */
#define NCHOICE 20
static void vgg_corridor_random_ten_points_and_lines(void **state)
{
    static double x[3][3 * 10];
    double ratio[NCHOICE], worst = 0.0, med;
    tu_rng r;
    int c, k, nworse = 0;
    (void)state;
    load_vgg("corridor", "bt", 11, &g_vgg);
    tu_seed(&r, 1705);
    for (c = 0; c < NCHOICE; c++) {
        size_t pick[10], i, j;
        double Tp[27], Tm[27];
        for (i = 0; i < 10; i++) { /* ten distinct triplets */
            int fresh;
            do {
                pick[i] = (size_t)tu_uniform(&r, 0.0, (double)g_vgg.c.np);
                for (fresh = 1, j = 0; j < i; j++)
                    fresh &= pick[j] != pick[i];
            } while (!fresh || pick[i] >= g_vgg.c.np);
            for (k = 0; k < 3; k++)
                memcpy(x[k] + 3 * i, g_vgg.c.x[k] + 3 * pick[i], 3 * sizeof(double));
        }
        assert_int_equal(po_trifocal_linear(10, x[0], x[1], x[2], 0, NULL, NULL, NULL, Tp),
                         PO_OK);
        assert_int_equal(po_trifocal_linear(10, x[0], x[1], x[2], g_vgg.c.nl, g_vgg.c.l[0],
                                            g_vgg.c.l[1], g_vgg.c.l[2], Tm), PO_OK);
        ratio[c] = transfer_error(Tm, &g_vgg.c) / transfer_error(Tp, &g_vgg.c);
        if (ratio[c] > worst)
            worst = ratio[c];
        nworse += ratio[c] > 1.0;
    }
    med = median(ratio, NCHOICE);
    print_message("corridor, 20 random choices of 10 points + 69 lines: transfer ratio to the "
                  "points alone median %.3f, worst %.3f\n", med, worst);
    assert_true(med <= 0.9);
    assert_true(nworse <= 1);
    assert_true(worst <= 1.3);
}

/* ---- §6.2 maximum likelihood with line segments ---- */

/* np points and nseg segments of the scene in g (g->P the true cameras): each segment's 3D
 * end points Y, Z, its end points in image k those of a different piece of the line
 * Y + t (Z − Y) (t ∈ [−0.2, 0.4] and [0.6, 1.2]), pixel noise sigma on the points and
 * the end points; returns the squared residuals (pixels²) at the TRUE cameras, points
 * and lines (the noise) */
static double make_segments(tu_rng *r, const scene *s, size_t np, size_t nseg, double sigma,
                            vgg *g)
{
    static double X[4 * MAXC], Y[4 * MAXC], Z[4 * MAXC];
    double cost = 0.0;
    size_t n;
    int k, e, q;
    memcpy(g->P, s->P, sizeof g->P);
    g->c.np = np;
    g->c.nl = nseg;
    random_points(r, np, X);
    random_points(r, nseg, Y);
    random_points(r, nseg, Z);
    for (k = 0; k < 3; k++) {
        for (n = 0; n < np; n++) {
            double *x = g->c.x[k] + 3 * n, dx = sigma * tu_gauss(r), dy = sigma * tu_gauss(r);
            project(s->P[k], X + 4 * n, x);
            x[0] += dx;
            x[1] += dy;
            cost += dx * dx + dy * dy;
        }
        for (n = 0; n < nseg; n++) {
            double ya[3], zb[3], lt[3], h, *sg = g->seg[k] + 4 * n;
            project(s->P[k], Y + 4 * n, ya);
            project(s->P[k], Z + 4 * n, zb);
            cross(ya, zb, lt);
            h = hypot(lt[0], lt[1]);
            for (e = 0; e < 2; e++) {
                double t = e ? tu_uniform(r, 0.6, 1.2) : tu_uniform(r, -0.2, 0.4), W[4], w[3], d;
                for (q = 0; q < 4; q++)
                    W[q] = Y[4 * n + q] + t * (Z[4 * n + q] - Y[4 * n + q]);
                project(s->P[k], W, w);
                sg[2 * e] = w[0] + sigma * tu_gauss(r);
                sg[2 * e + 1] = w[1] + sigma * tu_gauss(r);
                d = (lt[0] * sg[2 * e] + lt[1] * sg[2 * e + 1] + lt[2]) / h;
                cost += d * d;
            }
            {
                double a[3] = {sg[0], sg[1], 1.0}, b[3] = {sg[2], sg[3], 1.0};
                cross(a, b, g->c.l[k] + 3 * n);
            }
        }
    }
    return cost;
}

static po_status optimal_seg(const vgg *g, double T[27], double P2[12], double P3[12],
                             double *rms)
{
    const double *x[3], *sg[3];
    int k;
    for (k = 0; k < 3; k++) {
        x[k] = g->c.np ? g->c.x[k] : NULL;
        sg[k] = g->c.nl ? g->seg[k] : NULL;
    }
    return po_trifocal_optimal_segments(g->c.np, x[0], x[1], x[2], g->c.nl, sg[0], sg[1],
                                        sg[2], T, P2, P3, rms);
}

static vgg g_seg;

/* exact points and segments (general and collinear centres; segments alone; the minimal
 * counts 7 points, 13 segments, 4 + 5): the true tensor to 1e-9 up to scale, RMS 0, P2, P3
 * reproduce T; without segments the result of po_trifocal_optimal */
static void optimal_segments_exact(void **state)
{
    static const size_t cases[][2] = {{20, 10}, {7, 0}, {0, 13}, {4, 5}, {0, 40}, {50, 50}};
    tu_rng r;
    int col, c;
    (void)state;
    tu_seed(&r, 591);
    for (col = 0; col < 2; col++)
        for (c = 0; c < (int)(sizeof cases / sizeof cases[0]); c++) {
            scene s;
            double T[27], Te[27], Tp[27], P2[12], P3[12], rms = -1.0;
            make_scene(&r, col, &s);
            true_tensor(&s, T);
            make_segments(&r, &s, cases[c][0], cases[c][1], 0.0, &g_seg);
#ifdef PORIENT_NO_MALLOC
            assert_int_equal(optimal_seg(&g_seg, Te, P2, P3, &rms), PO_EUNSUPPORTED);
            (void)Tp;
#else
            assert_int_equal(optimal_seg(&g_seg, Te, P2, P3, &rms), PO_OK);
            assert_up_to_scale(Te, T, 27, 1e-9);
            assert_true(rms >= 0.0 && rms < 1e-9);
            assert_int_equal(po_trifocal_from_projections(I34, P2, P3, Tp), PO_OK);
            assert_up_to_scale(Tp, Te, 27, 1e-12);
            assert_true(dot_n(Tp, Te, 27) > 0.0);
            assert_int_equal(estimate(&g_seg.c, 1, Tp), PO_OK);
            assert_true(dot_n(Tp, Te, 27) > 0.0); /* the sign of the algebraic tensor */
            if (cases[c][1] == 0) {
                assert_int_equal(optimal(&g_seg.c, Tp, NULL, NULL, NULL), PO_OK);
                assert_vec_near(Tp, Te, 27, 0.0);
            }
            assert_int_equal(optimal_seg(&g_seg, Tp, NULL, NULL, NULL), PO_OK);
            assert_vec_near(Tp, Te, 27, 0.0);
#endif
        }
}

/*
 * σ = 0.5 px on points and end points, 10 points + 20 segments, NTRIAL scenes per kind of
 * centres. The cost is no higher than at the TRUE cameras, points and lines (the noise
 * itself), the RMS near its expectation σ √((3n + 2m − 18) / (6n + 6m)) (6n + 6m
 * observations, 3n + 4m + 18 essential unknowns), and the segments improve the point
 * transfer (exact test triplets) of the ML tensor of the ten points alone on average.
 * Measured: RMS / expected 1.021 (general centres), 0.964 (collinear) on average; mean
 * transfer 0.755 px against 1.446 for the points alone, better in 10 of 10, worst ratio
 * 0.734 (general); 1.195 against 2.655, better in 9, worst 1.034 (collinear).
 */
static void optimal_segments_noisy(void **state)
{
#ifdef PORIENT_NO_MALLOC
    (void)state;
#else
    static corr test;
    tu_rng r;
    int col, t;
    (void)state;
    tu_seed(&r, 592);
    for (col = 0; col < 2; col++) {
        double sm = 0.0, sp = 0.0, sr = 0.0, worst = 0.0;
        int better = 0;
        for (t = 0; t < NTRIAL; t++) {
            const size_t n = 10, m = 20;
            scene s;
            double Tm[27], Tp[27], rms, em, ep, truth, expect;
            make_scene(&r, col, &s);
            truth = make_segments(&r, &s, n, m, 0.5, &g_seg);
            make_corr(&r, &s, 200, 0, 0.0, &test);
            assert_int_equal(optimal_seg(&g_seg, Tm, NULL, NULL, &rms), PO_OK);
            assert_int_equal(optimal(&g_seg.c, Tp, NULL, NULL, NULL), PO_OK);
            assert_true(sq_(rms) * 6.0 * (double)(n + m) <= truth);
            expect = 0.5 * sqrt((double)(3 * n + 2 * m - 18) / (double)(6 * (n + m)));
            sr += rms / expect;
            em = transfer_error(Tm, &test);
            ep = transfer_error(Tp, &test);
            sm += em;
            sp += ep;
            better += em <= ep;
            worst = fmax(worst, em / ep);
        }
        print_message("ML with segments, %d scenes of 10 points + 20 segments, σ = 0.5 (%s "
                      "centres): mean RMS / expected %.3f; mean transfer of exact triplets "
                      "%.4f px (ML of the points alone %.4f), better in %d, worst ratio %.3f\n",
                      NTRIAL, col ? "collinear" : "general", sr / NTRIAL, sm / NTRIAL,
                      sp / NTRIAL, better, worst);
        /* 52 degrees of freedom: relative spread of one RMS ≈ 10 %, of the mean ≈ 3 % */
        assert_true(fabs(sr / NTRIAL - 1.0) < 0.12);
        assert_true(sm <= 0.7 * sp);
        assert_true(better >= NTRIAL - 2);
        assert_true(worst <= 1.2);
    }
#endif
}

static void optimal_segments_bad_input(void **state)
{
    tu_rng r;
    scene s;
    double T[27], P2[12], P3[12], rms = 7.0, keep, *x[3], *sg[3];
    size_t i;
    int k;
    (void)state;
    tu_seed(&r, 593);
    make_scene(&r, 0, &s);
    make_segments(&r, &s, 10, 10, 0.3, &g_seg);
    for (i = 0; i < 27; i++)
        T[i] = 9.0;
    P2[0] = P3[0] = 9.0;
    for (k = 0; k < 3; k++) {
        x[k] = g_seg.c.x[k];
        sg[k] = g_seg.seg[k];
    }
    /* NULL with a nonzero count (NULL with a zero count is fine, see the exact test) */
    for (k = 0; k < 3; k++) {
        double *keepx = x[k], *keeps = sg[k];
        x[k] = NULL;
        assert_int_equal(po_trifocal_optimal_segments(10, x[0], x[1], x[2], 10, sg[0], sg[1],
                                                      sg[2], T, P2, P3, &rms), PO_EINVAL);
        x[k] = keepx;
        sg[k] = NULL;
        assert_int_equal(po_trifocal_optimal_segments(10, x[0], x[1], x[2], 10, sg[0], sg[1],
                                                      sg[2], T, P2, P3, &rms), PO_EINVAL);
        sg[k] = keeps;
    }
    assert_int_equal(po_trifocal_optimal_segments(10, x[0], x[1], x[2], 10, sg[0], sg[1],
                                                  sg[2], NULL, P2, P3, &rms), PO_EINVAL);
    /* too few: 4·6 + 2·0, 4·0 + 2·12, 4·4 + 2·4 < 26 */
    assert_int_equal(po_trifocal_optimal_segments(6, x[0], x[1], x[2], 0, NULL, NULL, NULL, T,
                                                  P2, P3, &rms), PO_ETOOFEW);
    assert_int_equal(po_trifocal_optimal_segments(0, NULL, NULL, NULL, 12, sg[0], sg[1], sg[2],
                                                  T, P2, P3, &rms), PO_ETOOFEW);
    assert_int_equal(po_trifocal_optimal_segments(4, x[0], x[1], x[2], 4, sg[0], sg[1], sg[2],
                                                  T, P2, P3, &rms), PO_ETOOFEW);
    assert_int_equal(po_trifocal_optimal_segments(0, NULL, NULL, NULL, 0, NULL, NULL, NULL, T,
                                                  P2, P3, &rms), PO_ETOOFEW);
    /* NaN / Inf in a point and in an end point */
    keep = g_seg.c.x[1][4];
    g_seg.c.x[1][4] = NAN;
    assert_int_equal(optimal_seg(&g_seg, T, P2, P3, &rms), PO_ENONFINITE);
    g_seg.c.x[1][4] = keep;
    keep = g_seg.seg[2][4 * 3 + 1];
    g_seg.seg[2][4 * 3 + 1] = INFINITY;
    assert_int_equal(optimal_seg(&g_seg, T, P2, P3, &rms), PO_ENONFINITE);
    g_seg.seg[2][4 * 3 + 1] = NAN;
    assert_int_equal(optimal_seg(&g_seg, T, P2, P3, &rms), PO_ENONFINITE);
    g_seg.seg[2][4 * 3 + 1] = keep;
    /* a point at infinity, a segment of zero length */
    keep = g_seg.c.x[0][3 * 2 + 2];
    g_seg.c.x[0][3 * 2 + 2] = 0.0;
    assert_int_equal(optimal_seg(&g_seg, T, P2, P3, &rms), PO_EDEGENERATE);
    g_seg.c.x[0][3 * 2 + 2] = keep;
    {
        double ks[2];
        memcpy(ks, g_seg.seg[1] + 4 * 7 + 2, sizeof ks);
        memcpy(g_seg.seg[1] + 4 * 7 + 2, g_seg.seg[1] + 4 * 7, sizeof ks);
        assert_int_equal(optimal_seg(&g_seg, T, P2, P3, &rms), PO_EDEGENERATE);
        memcpy(g_seg.seg[1] + 4 * 7 + 2, ks, sizeof ks);
    }
    /* degenerate: every segment the same (one 3D line), no points: the algebraic start or
     * the conditioning fails */
    for (k = 0; k < 3; k++)
        for (i = 1; i < 13; i++)
            memcpy(g_seg.seg[k] + 4 * i, g_seg.seg[k], 4 * sizeof(double));
    assert_int_equal(po_trifocal_optimal_segments(0, NULL, NULL, NULL, 13, sg[0], sg[1], sg[2],
                                                  T, P2, P3, &rms), DEGENERATE_OR_UNSUPPORTED);
    /* all points and end points of an image identical: no conditioning */
    make_segments(&r, &s, 10, 10, 0.3, &g_seg);
    for (i = 0; i < 10; i++) {
        memcpy(g_seg.c.x[2] + 3 * i, g_seg.c.x[2], 3 * sizeof(double));
    }
    assert_int_equal(po_trifocal_optimal_segments(10, x[0], x[1], x[2], 0, NULL, NULL, NULL,
                                                  T, P2, P3, &rms), DEGENERATE_OR_UNSUPPORTED);
    /* outputs untouched on error */
    for (i = 0; i < 27; i++)
        assert_near(T[i], 9.0, 0.0);
    assert_near(P2[0], 9.0, 0.0);
    assert_near(P3[0], 9.0, 0.0);
    assert_near(rms, 7.0, 0.0);
}

/*
 * The VGG triplets (views 0–2) with all their point AND segment triplets against the
 * independent numpy bundle of tests/data/vgg/README.md (dense LM, numerical Jacobians,
 * each line two 3D points, started from the given cameras and 3D points and lines), its
 * tensors (unit norm) and median transfers: Model House point 0.4795 px, line 0.3583 px
 * (points alone 0.482, 0.377; given cameras 0.476, 0.346); Corridor 0.3319, 0.1621
 * (points alone 0.334, 0.164; given 0.347, 0.177). The same minimum: measured distance of
 * the tensors 1.8e-7 and 2.2e-8, the medians equal to 1e-6 relative.
 */
static const double T_mlseg_house[27] = {
    -5.146797209907e-02, -4.739616435137e-03, -2.037379914274e-05, 2.359911059374e-03,
    2.116852145929e-06,  -1.195859927994e-06, 3.008838453208e-05,  1.230154534152e-06,
    -3.338327363217e-09, -1.217973844022e-06, 6.359965104599e-02,  2.000045518791e-06,
    -1.124030792576e-01, -2.317247781808e-03, 1.263574225073e-05,  -1.800703725190e-06,
    -1.341976014917e-07, 1.993727557720e-10,  9.780314587955e-01,  4.739609716397e-02,
    7.526875595453e-02,  -3.136470251907e-02, -1.012451634838e-03, 2.692598915362e-03,
    -1.231409861097e-01, -5.024273944105e-03, 1.369270369300e-05};
static const double T_mlseg_corridor[27] = {
    -6.858992704530e-02, -1.123620508348e-01, -6.138320167970e-04, 6.040422521242e-02,
    -3.675560235400e-04, -4.011897142688e-06, 3.348995206671e-04,  1.371037039441e-06,
    -3.551750671672e-09, 1.919612342080e-04,  8.775636768851e-02,  1.900223300996e-06,
    -1.559114926284e-01, -5.125568812045e-02, -6.127413394104e-04, -8.587426290909e-07,
    3.360381402880e-04,  1.019470104366e-09,  6.229978237807e-01,  -1.752968164003e-01,
    8.680034510390e-02,  6.890198206413e-01,  5.856149352015e-02,  6.199463883720e-02,
    -1.524975495302e-01, -1.127715149021e-01, -2.760114149938e-04};

static void vgg_model_house_optimal_segments(void **state)
{
    (void)state;
    vgg_optimal("model_house", "house", 10, 1, T_mlseg_house, 0.4795, 0.3583);
}

static void vgg_corridor_optimal_segments(void **state)
{
    (void)state;
    vgg_optimal("corridor", "bt", 11, 1, T_mlseg_corridor, 0.3319, 0.1621);
}

/*
 * Corridor 0–2, the NCHOICE seeded choices of ten points of
 * vgg_corridor_random_ten_points_and_lines and all 69 segments: the ML tensor with the
 * segments against the ML tensor of the ten points alone (median point transfer over all
 * 409 triplets). Measured: ratio median 0.778, better in all 20, worst 0.970. From the
 * algebraic start alone it was median 0.785, 17 better, worst 1.216: choice 8 ended in a
 * local minimum, cost 3.42 px² (transfer 0.919 px), where a bundle started from the ML
 * tensor of the points (the second start) or (numpy) from the GIVEN cameras and 3D points
 * and lines reaches 2.35 (0.347 px). The numpy bundle from the given cameras has median
 * 0.63 on these choices, partly because its ML of ten points alone is another minimum
 * too: choice 12 ends here at a LOWER cost than numpy's (0.110 against 0.216 px²) but
 * transfers at 2.37 px (numpy 0.81) — ten points leave the minimum ill-defined.
 */
static void vgg_corridor_random_ten_points_optimal_segments(void **state)
{
#ifdef PORIENT_NO_MALLOC
    (void)state;
#else
    static double x[3][3 * 10];
    double ratio[NCHOICE], worst = 0.0, med;
    tu_rng r;
    int c, k, nbetter = 0;
    (void)state;
    load_vgg("corridor", "bt", 11, &g_vgg);
    tu_seed(&r, 1705);
    for (c = 0; c < NCHOICE; c++) {
        size_t pick[10], i, j;
        double Tp[27], Tm[27];
        for (i = 0; i < 10; i++) { /* the same ten as vgg_corridor_random_ten_points_... */
            int fresh;
            do {
                pick[i] = (size_t)tu_uniform(&r, 0.0, (double)g_vgg.c.np);
                for (fresh = 1, j = 0; j < i; j++)
                    fresh &= pick[j] != pick[i];
            } while (!fresh || pick[i] >= g_vgg.c.np);
            for (k = 0; k < 3; k++)
                memcpy(x[k] + 3 * i, g_vgg.c.x[k] + 3 * pick[i], 3 * sizeof(double));
        }
        assert_int_equal(po_trifocal_optimal(10, x[0], x[1], x[2], Tp, NULL, NULL, NULL),
                         PO_OK);
        assert_int_equal(po_trifocal_optimal_segments(10, x[0], x[1], x[2], g_vgg.c.nl,
                                                      g_vgg.seg[0], g_vgg.seg[1],
                                                      g_vgg.seg[2], Tm, NULL, NULL, NULL),
                         PO_OK);
        ratio[c] = transfer_error(Tm, &g_vgg.c) / transfer_error(Tp, &g_vgg.c);
        worst = fmax(worst, ratio[c]);
        nbetter += ratio[c] < 1.0;
    }
    med = median(ratio, NCHOICE);
    print_message("corridor, 20 random choices of 10 points + 69 segments, ML: transfer ratio "
                  "to the ML of the points alone median %.3f, better in %d, worst %.3f\n", med,
                  nbetter, worst);
    assert_true(med <= 0.85);
    assert_true(nbetter >= 18);
    assert_true(worst <= 1.1);
#endif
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
        cmocka_unit_test(linear_exact),
        cmocka_unit_test(noisy_and_consistent),
        cmocka_unit_test(linear_far_triplet),
        cmocka_unit_test(linear_bad_input),
        cmocka_unit_test(linear_degenerate),
        cmocka_unit_test(extraction_exact),
        cmocka_unit_test(extraction_bad_input),
        cmocka_unit_test(orientation_exact),
        cmocka_unit_test(orientation_bad_input),
        cmocka_unit_test(euclidean_estimate),
        cmocka_unit_test(optimal_exact),
        cmocka_unit_test(optimal_noisy),
        cmocka_unit_test(optimal_transfer),
        cmocka_unit_test(optimal_bad_input),
        cmocka_unit_test(vgg_model_house),
        cmocka_unit_test(vgg_corridor),
        cmocka_unit_test(vgg_model_house_optimal),
        cmocka_unit_test(vgg_corridor_optimal),
        cmocka_unit_test(vgg_corridor_ten_points_and_lines),
        cmocka_unit_test(vgg_corridor_random_ten_points_and_lines),
        cmocka_unit_test(optimal_segments_exact),
        cmocka_unit_test(optimal_segments_noisy),
        cmocka_unit_test(optimal_segments_bad_input),
        cmocka_unit_test(vgg_model_house_optimal_segments),
        cmocka_unit_test(vgg_corridor_optimal_segments),
        cmocka_unit_test(vgg_corridor_random_ten_points_optimal_segments),
    };
    return cmocka_run_group_tests_name("three_images", tests, NULL, NULL);
}
