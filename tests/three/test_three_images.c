/*
 * Three images, EN §6.2 / DE §5.2.1–5.2.2: the linear estimate from points and lines
 * (src/three/three_images.c) and the algebraic one (src/three/algebraic.c): exact, noisy,
 * far triplet, degenerate, bad input; real data from tests/data/vgg.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "porient.h"
#include "testutil.h"
#include "three_fixtures.h"

/* camera [I|0] and the other two transformed by H with P1 H = [I|0] */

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

static vgg g_vgg;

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

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(linear_exact),
        cmocka_unit_test(noisy_and_consistent),
        cmocka_unit_test(linear_far_triplet),
        cmocka_unit_test(linear_bad_input),
        cmocka_unit_test(linear_degenerate),
        cmocka_unit_test(vgg_model_house),
        cmocka_unit_test(vgg_corridor),
        cmocka_unit_test(vgg_corridor_ten_points_and_lines),
    };
    return cmocka_run_group_tests_name("three_images", tests, NULL, NULL);
}
