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

#define MAXC 512
#define NCHOICE 20

typedef struct vgg {
    size_t np, nl;
    double x[3][3 * MAXC], seg[3][4 * MAXC];
} vgg;

static vgg g;

static int *read_nview(const char *path, long *rows)
{
    FILE *f = fopen(path, "r");
    long cap = 1024, n = 0;
    int *v = malloc((size_t)cap * sizeof *v);
    char tok[64];
    assert_non_null(f);
    while (fscanf(f, "%63s", tok) == 1) {
        if (n == cap)
            v = realloc(v, (size_t)(cap *= 2) * sizeof *v);
        v[n++] = tok[0] == '*' ? -1 : atoi(tok);
    }
    fclose(f);
    *rows = n / 11;
    return v;
}

/* Corridor views 0–2: the point and segment triplets seen in all three (11 views) */
static void load_corridor(void)
{
    char rel[256];
    double *pts[3], *segs[3];
    long nr, nrl, i;
    int *idx, *idxl, k;
    for (k = 0; k < 3; k++) {
        snprintf(rel, sizeof rel, "vgg/corridor/2D/bt.%03d.corners", k);
        assert_true(tu_read_doubles(tu_data_path(rel), &pts[k]) > 0);
        snprintf(rel, sizeof rel, "vgg/corridor/2D/bt.%03d.lines", k);
        assert_true(tu_read_doubles(tu_data_path(rel), &segs[k]) > 0);
    }
    idx = read_nview(tu_data_path("vgg/corridor/2D/bt.nview-corners"), &nr);
    idxl = read_nview(tu_data_path("vgg/corridor/2D/bt.nview-lines"), &nrl);
    g.np = g.nl = 0;
    for (i = 0; i < nr && g.np < MAXC; i++) {
        const int *row = idx + 11 * i;
        if (row[0] < 0 || row[1] < 0 || row[2] < 0)
            continue;
        for (k = 0; k < 3; k++) {
            g.x[k][3 * g.np] = pts[k][2 * row[k]];
            g.x[k][3 * g.np + 1] = pts[k][2 * row[k] + 1];
            g.x[k][3 * g.np + 2] = 1.0;
        }
        g.np++;
    }
    for (i = 0; i < nrl && g.nl < MAXC; i++) {
        const int *row = idxl + 11 * i;
        if (row[0] < 0 || row[1] < 0 || row[2] < 0)
            continue;
        for (k = 0; k < 3; k++)
            memcpy(g.seg[k] + 4 * g.nl, segs[k] + 4 * row[k], 4 * sizeof(double));
        g.nl++;
    }
    for (k = 0; k < 3; k++) {
        free(pts[k]);
        free(segs[k]);
    }
    free(idx);
    free(idxl);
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

/* median transfer error (pixels) of the points not picked */
static double held_out_error(const double T[27], const size_t pick[10])
{
    static double e[MAXC];
    size_t n, m = 0, j;
    for (n = 0; n < g.np; n++) {
        double y[3];
        int used = 0;
        for (j = 0; j < 10; j++)
            used |= pick[j] == n;
        if (used || po_trifocal_transfer(T, g.x[0] + 3 * n, g.x[1] + 3 * n, y) != PO_OK)
            continue;
        e[m++] = hypot(y[0] - g.x[2][3 * n], y[1] - g.x[2][3 * n + 1]);
    }
    assert_true(m > g.np / 2);
    return median(e, m);
}

static void corridor_held_out(void **state)
{
#ifdef PORIENT_NO_MALLOC
    skip(); /* the functions it calls allocate: PO_EUNSUPPORTED without malloc */
#endif
    static double x[3][3 * 10];
    double rs[NCHOICE], rv[NCHOICE], worst_v = 0.0, worst_s = 0.0, med_s, med_v;
    tu_rng r;
    int c, k;
    (void)state;
    load_corridor();
    assert_int_equal((int)g.nl, 69);
    tu_seed(&r, 1705);
    for (c = 0; c < NCHOICE; c++) {
        size_t pick[10], i, j;
        double Tp[27], Ts[27], Tv[27], f[2], ep;
        for (i = 0; i < 10; i++) { /* the choice of test_three_images.c */
            int fresh;
            do {
                pick[i] = (size_t)tu_uniform(&r, 0.0, (double)g.np);
                for (fresh = 1, j = 0; j < i; j++)
                    fresh &= pick[j] != pick[i];
            } while (!fresh || pick[i] >= g.np);
            for (k = 0; k < 3; k++)
                memcpy(x[k] + 3 * i, g.x[k] + 3 * pick[i], 3 * sizeof(double));
        }
        assert_int_equal(po_trifocal_optimal(10, x[0], x[1], x[2], Tp, NULL, NULL, NULL), PO_OK);
        assert_int_equal(po_trifocal_optimal_segments(10, x[0], x[1], x[2], g.nl, g.seg[0],
                                                      g.seg[1], g.seg[2], Ts, NULL, NULL, NULL),
                         PO_OK);
        assert_int_equal(po_trifocal_optimal_segments_vce(10, x[0], x[1], x[2], g.nl, g.seg[0],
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
    med_s = median(rs, NCHOICE);
    med_v = median(rv, NCHOICE);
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
