/*
 * po_dlt_points_lines_vce (variance components of points and lines in the DLT): the
 * held-out measure of issue 14 for the DLT on Corridor (tests/data/vgg: 3D points and
 * lines, each view's corners and segments), 20 seeded choices of ten points with all the
 * view's lines: the median reprojection error of the OTHER points against po_dlt of the
 * ten alone, for po_dlt_points_lines with equal weights (w = NULL) and with the variance
 * components; synthetic scenes with a known ratio of the two noises; bad input.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "porient.h"
#include "testutil.h"

#define NCHOICE 20
#define MAXP 800
#define MAXL 128

static double gx[3 * MAXP], gX[4 * MAXP], gl[3 * MAXL], gYZ[8 * MAXL];

/* view v of Corridor: its points (m) and lines (ml) with their 3D points and lines */
static void load_view(int v, size_t *m, size_t *ml)
{
    tu_corridor_view(v, MAXP, MAXL, gx, gX, gl, gYZ, m, ml);
}

/* median reprojection error (pixels) of the m points not picked */
static double held_out(const double P[12], size_t m, const size_t pick[10])
{
    static double e[MAXP];
    size_t n, k = 0, j;
    for (n = 0; n < m; n++) {
        double y[3];
        int used = 0, i;
        for (j = 0; j < 10; j++)
            used |= pick[j] == n;
        if (used)
            continue;
        for (i = 0; i < 3; i++)
            y[i] = P[4 * i] * gX[4 * n] + P[4 * i + 1] * gX[4 * n + 1] +
                   P[4 * i + 2] * gX[4 * n + 2] + P[4 * i + 3] * gX[4 * n + 3];
        e[k++] = hypot(y[0] / y[2] - gx[3 * n], y[1] / y[2] - gx[3 * n + 1]);
    }
    return tu_median(e, k);
}

static void corridor_held_out(void **state)
{
#ifdef PORIENT_NO_MALLOC
    skip(); /* po_dlt_points_lines_vce allocates its weights */
#endif
    int views[3] = {0, 5, 10}, vi;
    (void)state;
    for (vi = 0; vi < 3; vi++) {
        double re[NCHOICE], rv[NCHOICE], we = 0.0, wv = 0.0, me, mv;
        size_t m, ml;
        tu_rng r;
        int c, k;
        load_view(views[vi], &m, &ml);
        assert_true(m > 100 && ml >= 30);
        tu_seed(&r, 1705);
        for (c = 0; c < NCHOICE; c++) {
            double xs[30], Xs[40], Pp[12], Pe[12], Pv[12], f[2], ep;
            size_t pick[10], i, j;
            for (i = 0; i < 10; i++) {
                int fresh;
                do {
                    pick[i] = (size_t)tu_uniform(&r, 0.0, (double)m);
                    for (fresh = 1, j = 0; j < i; j++)
                        fresh &= pick[j] != pick[i];
                } while (!fresh || pick[i] >= m);
                memcpy(xs + 3 * i, gx + 3 * pick[i], 3 * sizeof(double));
                memcpy(Xs + 4 * i, gX + 4 * pick[i], 4 * sizeof(double));
            }
            assert_int_equal(po_dlt(10, xs, Xs, Pp), PO_OK);
            assert_int_equal(po_dlt_points_lines(10, xs, Xs, ml, gl, gYZ, NULL, Pe), PO_OK);
            assert_int_equal(po_dlt_points_lines_vce(10, xs, Xs, ml, gl, gYZ, Pv, f), PO_OK);
            ep = held_out(Pp, m, pick);
            re[c] = held_out(Pe, m, pick) / ep;
            rv[c] = held_out(Pv, m, pick) / ep;
            we = fmax(we, re[c]);
            wv = fmax(wv, rv[c]);
            (void)k;
            if (c < 3)
                print_message("view %d choice %d: ten points %.3f px, lines (w = 1) ×%.3f, "
                              "variance components ×%.3f (σ̂p² %.3g, σ̂l² %.3g px²)\n",
                              views[vi], c, ep, re[c], rv[c], f[0], f[1]);
        }
        me = tu_median(re, NCHOICE);
        mv = tu_median(rv, NCHOICE);
        print_message("corridor view %d (%zu points, %zu lines), 20 choices of ten points: "
                      "held-out reprojection to the ten alone: w = 1 median %.3f (worst %.3f), "
                      "variance components median %.3f (worst %.3f)\n", views[vi], m, ml, me,
                      we, mv, wv);
        /* measured (median, worst): view 0 w = 1 0.775, 1.240, VCE 0.805, 1.252; view 5
         * 0.633, 1.016 and 0.627, 0.998; view 10 0.519, 0.818 and 0.512, 0.825: the
         * Corridor lines' distances and the points' reprojection errors have similar
         * variances (σ̂l² ≈ 0.05–0.5 px², σ̂p² 0.04–1 from ten points), so equal weights are
         * already close to those the data support; the VCE is within 4% of them either way,
         * and neither meets "never worse than the ten points alone" on view 0 */
        assert_true(mv <= 1.06 * me);
        assert_true(wv <= 1.3);
    }
}


/* a camera at distance 10 looking at the box [−2, 2]² × [−1, 1] (turned a little), n
 * points with noise sp, nl lines through Y_j, Z_j with noise sl on the end points */
static void synthetic_scene(tu_rng *r, size_t n, size_t nl, double sp, double sl,
                            double P[12], size_t *m)
{
    const double K[9] = {800, 0, 320, 0, 810, 240, 0, 0, 1}, X0[3] = {1.0, -0.5, -10.0};
    const double c = cos(0.1), s = sin(0.1);
    const double R[9] = {c, 0, -s, 0, 1, 0, s, 0, c};
    size_t i;
    int k, h;
    tu_compose(K, R, X0, P);
    for (i = 0; i < n + 2 * nl; i++) {
        double *X = i < n ? gX + 4 * i : gYZ + 4 * (i - n);
        double y[3];
        X[0] = tu_uniform(r, -2, 2);
        X[1] = tu_uniform(r, -2, 2);
        X[2] = tu_uniform(r, -1, 1);
        X[3] = 1;
        for (k = 0; k < 3; k++)
            y[k] = P[4 * k] * X[0] + P[4 * k + 1] * X[1] + P[4 * k + 2] * X[2] + P[4 * k + 3];
        if (i < n) {
            gx[3 * i] = y[0] / y[2] + sp * tu_gauss(r);
            gx[3 * i + 1] = y[1] / y[2] + sp * tu_gauss(r);
            gx[3 * i + 2] = 1;
        }
    }
    for (i = 0; i < nl; i++) {
        double e[2][3];
        for (h = 0; h < 2; h++) {
            const double *X = gYZ + 8 * i + 4 * h;
            double y[3];
            for (k = 0; k < 3; k++)
                y[k] = P[4 * k] * X[0] + P[4 * k + 1] * X[1] + P[4 * k + 2] * X[2] +
                       P[4 * k + 3];
            e[h][0] = y[0] / y[2] + sl * tu_gauss(r);
            e[h][1] = y[1] / y[2] + sl * tu_gauss(r);
            e[h][2] = 1;
        }
        po_join_points2(e[0], e[1], gl + 3 * i);
    }
    *m = n;
}

/* lines three times noisier than the points: the variance components find it and weigh
 * them down; equal noise: as good as equal weights */
static void synthetic(void **state)
{
#ifdef PORIENT_NO_MALLOC
    skip();
#endif
    double q[2][NCHOICE], rt[NCHOICE];
    int c, pass;
    (void)state;
    for (pass = 0; pass < 2; pass++) {
        tu_rng r;
        tu_seed(&r, 31 + (unsigned long long)pass);
        for (c = 0; c < NCHOICE; c++) {
            double P[12], Pe[12], Pv[12], f[2];
            size_t m, pick[10], i;
            synthetic_scene(&r, 210, 40, 0.3, pass ? 0.3 : 1.0, P, &m);
            for (i = 0; i < 10; i++)
                pick[i] = i;
            assert_int_equal(po_dlt_points_lines(10, gx, gX, 40, gl, gYZ, NULL, Pe), PO_OK);
            assert_int_equal(po_dlt_points_lines_vce(10, gx, gX, 40, gl, gYZ, Pv, f), PO_OK);
            /* the held-out error of the noisy points: the noise floor 0.3·1.18 px plus the
             * estimate's error */
            q[0][c] = held_out(Pe, m, pick);
            q[1][c] = held_out(Pv, m, pick);
            rt[c] = f[1] / f[0];
        }
        print_message("synthetic, lines' noise %s the points': w = 1 median %.4f px, variance "
                      "components %.4f px, σ̂l²/σ̂p² median %.3f\n", pass ? "=" : "3 ×",
                      tu_median(q[0], NCHOICE), tu_median(q[1], NCHOICE), tu_median(rt, NCHOICE));
        if (pass == 0) {
            assert_true(tu_median(q[1], NCHOICE) < tu_median(q[0], NCHOICE));
            assert_true(tu_median(rt, NCHOICE) > 3.0);
        } else {
            assert_true(tu_median(q[1], NCHOICE) < 1.01 * tu_median(q[0], NCHOICE));
            assert_true(tu_median(rt, NCHOICE) < 2.0);
        }
    }
}

static void exact_one_group_and_bad_input(void **state)
{
    double P[12], Pv[12], f[2] = {-1, -1}, P0[12];
    size_t m;
    tu_rng r;
    int i;
    (void)state;
    tu_seed(&r, 8);
    synthetic_scene(&r, 20, 10, 0.0, 0.0, P, &m);
    for (i = 0; i < 12; i++)
        Pv[i] = P0[i] = 42.0;
    assert_int_equal(po_dlt_points_lines_vce(8, gx, gX, 10, gl, gYZ, Pv, NULL), PO_EINVAL);
    assert_int_equal(po_dlt_points_lines_vce(8, gx, gX, 10, gl, gYZ, NULL, f), PO_EINVAL);
    assert_int_equal(po_dlt_points_lines_vce(8, NULL, gX, 10, gl, gYZ, Pv, f), PO_EINVAL);
    assert_int_equal(po_dlt_points_lines_vce(8, gx, gX, 10, gl, NULL, Pv, f), PO_EINVAL);
    assert_int_equal(po_dlt_points_lines_vce(2, gx, gX, 3, gl, gYZ, Pv, f), PO_ETOOFEW);
    gx[4] = NAN;
    assert_int_equal(po_dlt_points_lines_vce(8, gx, gX, 10, gl, gYZ, Pv, f), PO_ENONFINITE);
    gx[4] = 1.0;
    gl[0] = gl[1] = 0.0; /* a line at infinity */
    assert_int_equal(po_dlt_points_lines_vce(8, gx, gX, 10, gl, gYZ, Pv, f), PO_EDEGENERATE);
    assert_memory_equal(Pv, P0, sizeof Pv);
    assert_true(f[0] == -1.0 && f[1] == -1.0);
    synthetic_scene(&r, 20, 10, 0.0, 0.0, P, &m);
#ifndef PORIENT_NO_MALLOC
    assert_int_equal(po_dlt_points_lines_vce(8, gx, gX, 10, gl, gYZ, Pv, f), PO_OK);
    assert_true(tu_scale_free_dist(Pv, P, 12) < 1e-9);
#endif
    /* one group: the one factor, the estimate po_dlt_points_lines's */
    synthetic_scene(&r, 20, 0, 0.5, 0.0, P, &m);
    assert_int_equal(po_dlt_points_lines_vce(20, gx, gX, 0, NULL, NULL, Pv, f), PO_OK);
    assert_true(f[0] > 0.0 && f[0] == f[1]);
    assert_int_equal(po_dlt_points_lines(20, gx, gX, 0, NULL, NULL, NULL, P), PO_OK);
    assert_memory_equal(Pv, P, sizeof P);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(corridor_held_out),
        cmocka_unit_test(synthetic),
        cmocka_unit_test(exact_one_group_and_bad_input),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
