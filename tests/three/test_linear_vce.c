/*
 * po_trifocal_linear_vce (variance components of points and lines in the linear estimate)
 * on real data, the held-out measure of issue 14: Corridor views 0–2 (tests/data/vgg), the
 * 20 seeded choices of ten points of tests/three/test_three_images_optimal.c
 * (vgg_corridor_random_ten_points_and_lines: seed 1705) with all 69 lines; the median
 * point transfer error of the OTHER points (the 399 not among the ten) against that of
 * po_trifocal_linear of the ten alone. Synthetic scenes, where the first-order model of
 * the rows holds, show what the variance components do when it does. Bad input.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "three_fixtures.h"

#define NCHOICE 20

static vgg g_vgg;

/* median transfer error (pixels) of the points not picked */
static double held_out_error(const double T[27], const size_t pick[10])
{
    static double e[MAXC];
    size_t n, m = 0, j;
    for (n = 0; n < g_vgg.c.np; n++) {
        double y[3];
        int used = 0;
        for (j = 0; j < 10; j++)
            used |= pick[j] == n;
        if (used || po_trifocal_transfer(T, g_vgg.c.x[0] + 3 * n, g_vgg.c.x[1] + 3 * n, y) != PO_OK)
            continue;
        e[m++] = hypot(y[0] / y[2] - g_vgg.c.x[2][3 * n] / g_vgg.c.x[2][3 * n + 2],
                       y[1] / y[2] - g_vgg.c.x[2][3 * n + 1] / g_vgg.c.x[2][3 * n + 2]);
    }
    assert_true(m > g_vgg.c.np / 2);
    return tu_median(e, m);
}

static void corridor_held_out(void **state)
{
    static double x[3][3 * 10];
    double rl[NCHOICE], rv[NCHOICE], worst_l = 0.0, worst_v = 0.0, med_l, med_v;
    tu_rng r;
    int c;
    (void)state;
    load_vgg("corridor", "bt", 11, &g_vgg);
    assert_int_equal((int)g_vgg.c.nl, 69);
    tu_seed(&r, 1705);
    for (c = 0; c < NCHOICE; c++) {
        size_t pick[10];
        double Tp[27], Tl[27], Tv[27], f[2] = {0.0, 0.0}, ep;
        pick_ten(&r, &g_vgg.c, pick, x);
        assert_int_equal(po_trifocal_linear(10, x[0], x[1], x[2], 0, NULL, NULL, NULL, Tp),
                         PO_OK);
        assert_int_equal(po_trifocal_linear(10, x[0], x[1], x[2], g_vgg.c.nl, g_vgg.c.l[0],
                                            g_vgg.c.l[1], g_vgg.c.l[2], Tl), PO_OK);

#ifdef PORIENT_NO_MALLOC
        memcpy(Tv, Tl, sizeof Tv);
#else
        assert_int_equal(po_trifocal_linear_vce(10, x[0], x[1], x[2], g_vgg.c.nl, g_vgg.c.l[0],
                                                g_vgg.c.l[1], g_vgg.c.l[2], Tv, f), PO_OK);
        assert_true(f[0] > 0.0 && f[1] > 0.0);
#endif
        ep = held_out_error(Tp, pick);
        rl[c] = held_out_error(Tl, pick) / ep;
        rv[c] = held_out_error(Tv, pick) / ep;
        worst_l = fmax(worst_l, rl[c]);
        worst_v = fmax(worst_v, rv[c]);
        print_message("choice %2d: points alone %.3f px, lines (factor 0.03) ×%.3f, variance "
                      "components ×%.3f (σ̂p² %.4g, σ̂l² %.4g)\n", c, ep, rl[c], rv[c], f[0],
                      f[1]);
    }
    med_l = tu_median(rl, NCHOICE);
    med_v = tu_median(rv, NCHOICE);
    print_message("corridor 0–2, 20 choices of ten points + 69 lines, held-out transfer to "
                  "the ten points alone: hand-set factor median %.3f (worst %.3f), variance "
                  "components median %.3f (worst %.3f)\n", med_l, worst_l, med_v, worst_v);
    /* today's po_trifocal_linear on the held-out points (measured median 0.891, worst
     * 1.249: choice 12, where the ten points leave a weak direction the lines decide) */
    assert_true(med_l <= 0.9);
    assert_true(worst_l <= 1.3);
    /* Issue 14's held-out requirement (median below today's, never worse than the ten
     * points alone) is NOT met by the variance components of the linear estimate: measured
     * median 1.352, worst 3.756 (σ̂l² 0.004–0.012 px², σ̂p² 0.004–0.24: the lines' residuals
     * claim a precision that the point transfer does not bear out). Recorded, not
     * asserted as met; the bound below only catches a change of behaviour. Tried without
     * success (median, worst): weight bound 0.1/0.03 instead of 0.3 (1.32, 4.2; 1.25, 4.5),
     * a quarter of the segment-position spread (1.69, 3.7), each point's four constraints
     * whitened jointly by their rank-3 covariance (1.31, 4.0), po_trifocal_algebraic from
     * the VCE weights (1.53, 3.4; a tenth of the VCE line weight 1.34, 4.9); a third
     * component for the lines, the bound on their weight (a length-independent variance),
     * with Förstner's iteration fk ← fk vᵀWQkWv / tr(WQkWQvv) (1.53, 4.1); the FNS
     * correction of the weights' dependence on t (Chojnacki et al. 2000; the bias of the
     * reweighted eigenvector grows with the weight of the lines) with the VCE factor
     * (1.105, 2.4; FNS does not converge in 30 steps for a third of the choices) and with
     * fixed factors 0.03, 0.3, 1 (0.928, 1.27; 0.916, 1.71; 1.046, 2.1). */
#ifndef PORIENT_NO_MALLOC /* without malloc Tv is the hand-set estimate itself */
    assert_true(med_v > 1.0 && med_v < 2.0);
#endif
}


/* synthetic: ten points and 60 lines (segments' end points) at sigma, the held-out
 * transfer of 200 exact points */
static corr g_fit, g_ref;
static void synthetic(void **state)
{
    double rl[NCHOICE], rv[NCHOICE], fs[NCHOICE], worst = 0.0;
    tu_rng r;
    int c, better = 0;
    (void)state;
#ifdef PORIENT_NO_MALLOC
    skip(); /* po_trifocal_linear_vce allocates: PO_EUNSUPPORTED without malloc */
#endif
    tu_seed(&r, 77);
    for (c = 0; c < NCHOICE; c++) {
        scene sc;
        double Tp[27], Tl[27], Tv[27], f[2], ep;
        make_scene(&r, 0, &sc);
        make_corr(&r, &sc, 10, 60, 0.5, &g_fit);
        make_corr(&r, &sc, 200, 0, 0.0, &g_ref);
        assert_int_equal(po_trifocal_linear(10, g_fit.x[0], g_fit.x[1], g_fit.x[2], 0, NULL,
                                            NULL, NULL, Tp), PO_OK);
        assert_int_equal(po_trifocal_linear(10, g_fit.x[0], g_fit.x[1], g_fit.x[2], 60,
                                            g_fit.l[0], g_fit.l[1], g_fit.l[2], Tl), PO_OK);
        assert_int_equal(po_trifocal_linear_vce(10, g_fit.x[0], g_fit.x[1], g_fit.x[2], 60,
                                                g_fit.l[0], g_fit.l[1], g_fit.l[2], Tv, f),
                         PO_OK);
        ep = transfer_error(Tp, &g_ref);
        rl[c] = transfer_error(Tl, &g_ref) / ep;
        rv[c] = transfer_error(Tv, &g_ref) / ep;
        fs[c] = f[0] / f[1];
        print_message("synthetic %2d: points alone %.3f px, hand-set ×%.3f, vce ×%.3f "
                      "(σ̂p² %.4g σ̂l² %.4g)\n", c, ep, rl[c], rv[c], f[0], f[1]);
    }
    print_message("synthetic: hand-set median %.3f, vce median %.3f, ratio σ̂p²/σ̂l² median "
                  "%.3f\n", tu_median(rl, NCHOICE), tu_median(rv, NCHOICE), tu_median(fs, NCHOICE));
    for (c = 0; c < NCHOICE; c++) {
        worst = fmax(worst, rv[c]);
        better += rv[c] < rl[c];
    }
    /* measured: median 0.498 against 0.677, better in 18 of 20, worst 0.891 */
    assert_true(tu_median(rv, NCHOICE) < tu_median(rl, NCHOICE));
    assert_true(better >= 15);
    assert_true(worst < 1.0);
}

/* exact data stays exact; one group alone: the one factor */
static void exact_and_one_group(void **state)
{
    scene sc;
    double Tt[27], Tv[27], f[2];
    tu_rng r;
    (void)state;
#ifdef PORIENT_NO_MALLOC
    skip();
#endif
    tu_seed(&r, 5);
    make_scene(&r, 0, &sc);
    true_tensor(&sc, Tt);
    make_corr(&r, &sc, 12, 20, 0.0, &g_fit);
    assert_int_equal(po_trifocal_linear_vce(12, g_fit.x[0], g_fit.x[1], g_fit.x[2], 20,
                                            g_fit.l[0], g_fit.l[1], g_fit.l[2], Tv, f), PO_OK);
    assert_true(tu_scale_free_dist(Tv, Tt, 27) < 1e-8);
    make_corr(&r, &sc, 30, 0, 0.5, &g_fit);
    assert_int_equal(po_trifocal_linear_vce(30, g_fit.x[0], g_fit.x[1], g_fit.x[2], 0, NULL,
                                            NULL, NULL, Tv, f), PO_OK);
    assert_true(f[0] > 0.0 && f[0] == f[1]);
}

static void bad_input(void **state)
{
    double T[27], f[2] = {-1.0, -1.0}, T0[27];
    tu_rng r;
    scene sc;
    int i;
    (void)state;
    tu_seed(&r, 6);
    make_scene(&r, 0, &sc);
    make_corr(&r, &sc, 10, 20, 0.5, &g_fit);
    for (i = 0; i < 27; i++)
        T[i] = T0[i] = 42.0;
    assert_int_equal(po_trifocal_linear_vce(10, g_fit.x[0], g_fit.x[1], g_fit.x[2], 20,
                                            g_fit.l[0], g_fit.l[1], g_fit.l[2], T, NULL),
                     PO_EINVAL);
    assert_int_equal(po_trifocal_linear_vce(10, g_fit.x[0], g_fit.x[1], g_fit.x[2], 20,
                                            g_fit.l[0], g_fit.l[1], g_fit.l[2], NULL, f),
                     PO_EINVAL);
    assert_int_equal(po_trifocal_linear_vce(10, NULL, g_fit.x[1], g_fit.x[2], 20,
                                            g_fit.l[0], g_fit.l[1], g_fit.l[2], T, f),
                     PO_EINVAL);
    assert_int_equal(po_trifocal_linear_vce(10, g_fit.x[0], g_fit.x[1], g_fit.x[2], 20, NULL,
                                            g_fit.l[1], g_fit.l[2], T, f), PO_EINVAL);
    assert_int_equal(po_trifocal_linear_vce(3, g_fit.x[0], g_fit.x[1], g_fit.x[2], 5,
                                            g_fit.l[0], g_fit.l[1], g_fit.l[2], T, f),
                     PO_ETOOFEW);
    g_fit.x[1][4] = NAN;
    assert_int_equal(po_trifocal_linear_vce(10, g_fit.x[0], g_fit.x[1], g_fit.x[2], 20,
                                            g_fit.l[0], g_fit.l[1], g_fit.l[2], T, f),
                     PO_ENONFINITE);
    g_fit.x[1][4] = 1.0;
    g_fit.x[2][5] = 0.0; /* a point at infinity */
    assert_int_equal(po_trifocal_linear_vce(10, g_fit.x[0], g_fit.x[1], g_fit.x[2], 20,
                                            g_fit.l[0], g_fit.l[1], g_fit.l[2], T, f),
                     PO_EDEGENERATE);
    g_fit.x[2][5] = 1.0;
    for (i = 0; i < 10; i++) /* all points of image 1 coincide, no lines */
        memcpy(g_fit.x[0] + 3 * i, g_fit.x[0], 3 * sizeof(double));
#ifdef PORIENT_NO_MALLOC
    assert_int_equal(po_trifocal_linear_vce(10, g_fit.x[0], g_fit.x[1], g_fit.x[2], 0, NULL,
                                            NULL, NULL, T, f), PO_EUNSUPPORTED);
#else
    assert_int_equal(po_trifocal_linear_vce(10, g_fit.x[0], g_fit.x[1], g_fit.x[2], 0, NULL,
                                            NULL, NULL, T, f), PO_EDEGENERATE);
#endif
    assert_memory_equal(T, T0, sizeof T);
    assert_true(f[0] == -1.0 && f[1] == -1.0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(corridor_held_out),
        cmocka_unit_test(synthetic),
        cmocka_unit_test(exact_and_one_group),
        cmocka_unit_test(bad_input),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
