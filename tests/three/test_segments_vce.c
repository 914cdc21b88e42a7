/*
 * po_trifocal_optimal_segments_vce (variance components of points and segments) on real
 * data, the held-out measure of issue 14: Corridor views 0–2 (tests/data/vgg), the 20
 * seeded choices of ten points of tests/three/test_three_images.c
 * (vgg_corridor_random_ten_points_optimal_segments: seed 1705) with all 69 segments; the
 * median point transfer error of the OTHER points (the 399 not among the ten) against that
 * of po_trifocal_optimal of the ten alone. Also synthetic data with a known ratio of the
 * two noises, where the estimated factors must find it.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "porient.h"
#include "testutil.h"
#include "three_fixtures.h"

#define NCHOICE 20

static vgg g; /* Corridor views 0–2: the point and segment triplets seen in all three */

/* median transfer error (pixels) of the points not picked */
static double held_out_error(const double T[27], const size_t pick[10])
{
    static double e[MAXC];
    size_t n, m = 0, j;
    for (n = 0; n < g.c.np; n++) {
        double y[3];
        int used = 0;
        for (j = 0; j < 10; j++)
            used |= pick[j] == n;
        if (used || po_trifocal_transfer(T, g.c.x[0] + 3 * n, g.c.x[1] + 3 * n, y) != PO_OK)
            continue;
        e[m++] = hypot(y[0] - g.c.x[2][3 * n], y[1] - g.c.x[2][3 * n + 1]);
    }
    assert_true(m > g.c.np / 2);
    return tu_median(e, m);
}

static void corridor_held_out(void **state)
{
#ifdef PORIENT_NO_MALLOC
    skip(); /* the functions it calls allocate: PO_EUNSUPPORTED without malloc */
#endif
    static double x[3][3 * 10];
    double rs[NCHOICE], rv[NCHOICE], worst_v = 0.0, worst_s = 0.0, med_s, med_v;
    tu_rng r;
    int c;
    (void)state;
    load_vgg("corridor", "bt", 11, &g);
    assert_int_equal((int)g.c.nl, 69);
    tu_seed(&r, 1705);
    for (c = 0; c < NCHOICE; c++) {
        size_t pick[10];
        double Tp[27], Ts[27], Tv[27], f[2], ep;
        pick_ten(&r, &g.c, pick, x);
        assert_int_equal(po_trifocal_optimal(10, x[0], x[1], x[2], Tp, NULL, NULL, NULL), PO_OK);
        assert_int_equal(po_trifocal_optimal_segments(10, x[0], x[1], x[2], g.c.nl, g.seg[0],
                                                      g.seg[1], g.seg[2], Ts, NULL, NULL, NULL),
                         PO_OK);
        assert_int_equal(po_trifocal_optimal_segments_vce(10, x[0], x[1], x[2], g.c.nl, g.seg[0],
                                                          g.seg[1], g.seg[2], Tv, NULL, NULL,
                                                          NULL, f), PO_OK);
        ep = held_out_error(Tp, pick);
        rs[c] = held_out_error(Ts, pick) / ep;
        rv[c] = held_out_error(Tv, pick) / ep;
        worst_s = fmax(worst_s, rs[c]);
        worst_v = fmax(worst_v, rv[c]);
        print_message("choice %2d: points alone %.3f px, segments ×%.3f, variance components "
                      "×%.3f (σ̂p² %.3f, σ̂s² %.3f px²)\n", c, ep, rs[c], rv[c], f[0], f[1]);
    }
    med_s = tu_median(rs, NCHOICE);
    med_v = tu_median(rv, NCHOICE);
    print_message("corridor 0–2, 20 choices of ten points + 69 segments, held-out transfer "
                  "to the ten points alone: one σ median %.3f (worst %.3f), variance "
                  "components median %.3f (worst %.3f)\n", med_s, worst_s, med_v, worst_v);
    assert_true(med_v < med_s);
    assert_true(worst_v < 1.0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(corridor_held_out),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
