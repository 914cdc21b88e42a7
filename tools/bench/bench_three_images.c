/*
 * Benchmarks of EN §6: the trifocal tensor. Targets (issue 5): po_trifocal_linear with 100
 * point triplets at least 20× faster than a careful numpy linear estimate (≈ 660 µs on this
 * machine, the ratio is printed against that figure), point transfer ≤ 100 ns a point.
 */
#include <math.h>
#include <string.h>

#include "bench.h"
#include "porient.h"

#define NPT 100
#define NTR 1000
#define NUMPY_LINEAR_NS 660e3 /* the numpy reference for 100 triplets */

static double P[3][12], x[3][3 * NTR], l[3][3 * NPT], sg[3][4 * NPT], T[27], out[3 * NTR];

static void project(const double *Pk, const double X[4], double *y, double noise)
{
    int i;
    double w;
    for (i = 0; i < 3; i++)
        y[i] = Pk[4 * i] * X[0] + Pk[4 * i + 1] * X[1] + Pk[4 * i + 2] * X[2] + Pk[4 * i + 3];
    w = y[2];
    y[0] = y[0] / w + noise;
    y[1] = y[1] / w - noise;
    y[2] = 1.0;
}

static void make_scene(void)
{
    /* K = diag(800, 800, 1) with principal point (320, 240); cameras on a short strip */
    static const double base[3][3] = {{0, 0, 0}, {0.6, 0.05, 0.1}, {1.3, -0.05, 0.2}};
    unsigned long long s = 7;
    size_t n;
    int k;
    for (k = 0; k < 3; k++) {
        double c = cos(0.05 * k), sn = sin(0.05 * k);
        double R[9] = {c, 0, -sn, 0, 1, 0, sn, 0, c}, t[3];
        int i, j;
        for (i = 0; i < 3; i++)
            t[i] = -(R[3 * i] * base[k][0] + R[3 * i + 1] * base[k][1] + R[3 * i + 2] * base[k][2]);
        for (i = 0; i < 3; i++) {
            for (j = 0; j < 3; j++) {
                double kr = (i == 0 ? 800 * R[j] + 320 * R[6 + j]
                             : i == 1 ? 800 * R[3 + j] + 240 * R[6 + j] : R[6 + j]);
                P[k][4 * i + j] = kr;
            }
            P[k][4 * i + 3] = i == 0 ? 800 * t[0] + 320 * t[2]
                             : i == 1 ? 800 * t[1] + 240 * t[2] : t[2];
        }
    }
    for (n = 0; n < NTR; n++) {
        double X[4] = {bench_uniform(&s, -3, 3), bench_uniform(&s, -2, 2),
                       bench_uniform(&s, 8, 12), 1};
        for (k = 0; k < 3; k++)
            project(P[k], X, x[k] + 3 * n, bench_uniform(&s, -0.5, 0.5));
    }
    for (n = 0; n < NPT; n++) {
        double X[4] = {bench_uniform(&s, -3, 3), bench_uniform(&s, -2, 2),
                       bench_uniform(&s, 8, 12), 1};
        double Y[4] = {bench_uniform(&s, -3, 3), bench_uniform(&s, -2, 2),
                       bench_uniform(&s, 8, 12), 1};
        for (k = 0; k < 3; k++) {
            double a[3], b[3];
            project(P[k], X, a, bench_uniform(&s, -0.5, 0.5));
            project(P[k], Y, b, bench_uniform(&s, -0.5, 0.5));
            po_join_points2(a, b, l[k] + 3 * n);
            sg[k][4 * n] = a[0]; /* the same two points as a segment */
            sg[k][4 * n + 1] = a[1];
            sg[k][4 * n + 2] = b[0];
            sg[k][4 * n + 3] = b[1];
        }
    }
}

static void linear100(void *arg)
{
    (void)arg;
    po_trifocal_linear(NPT, x[0], x[1], x[2], 0, NULL, NULL, NULL, T);
}

static void mixed(void *arg)
{
    (void)arg;
    po_trifocal_linear(NPT / 2, x[0], x[1], x[2], NPT / 2, l[0], l[1], l[2], T);
}

static void algebraic100(void *arg)
{
    (void)arg;
    po_trifocal_algebraic(NPT, x[0], x[1], x[2], 0, NULL, NULL, NULL, T);
}

static void euclidean100(void *arg)
{
    static const double K[9] = {800, 0, 320, 0, 800, 240, 0, 0, 1};
    double R2[9], X02[3], R3[9], X03[3];
    (void)arg;
    po_trifocal_euclidean(NPT, x[0], x[1], x[2], 0, NULL, NULL, NULL, K, K, K, T, R2, X02, R3,
                          X03);
}

static void optimal100(void *arg)
{
    double rms;
    (void)arg;
    po_trifocal_optimal(NPT, x[0], x[1], x[2], T, NULL, NULL, &rms);
}

static void optimal_segments(void *arg)
{
    double rms;
    (void)arg;
    po_trifocal_optimal_segments(NPT / 2, x[0], x[1], x[2], NPT / 2, sg[0], sg[1], sg[2], T,
                                 NULL, NULL, &rms);
}

static void transfer(void *arg)
{
    size_t n;
    (void)arg;
    for (n = 0; n < NTR; n++)
        po_trifocal_transfer(T, x[0] + 3 * n, x[1] + 3 * n, out + 3 * n);
}

static void from_projections(void *arg)
{
    (void)arg;
    po_trifocal_from_projections(P[0], P[1], P[2], T);
}

void bench_three_images(void)
{
    make_scene();
    bench_run("po_trifocal_from_projections", from_projections, NULL, 1, 0);
    bench_run("po_trifocal_transfer (per point)", transfer, NULL, NTR, 0);
    bench_run("po_trifocal_linear (100 points) vs numpy", linear100, NULL, 1, NUMPY_LINEAR_NS);
    bench_run("po_trifocal_linear (50 points + 50 lines)", mixed, NULL, 1, 0);
    bench_run("po_trifocal_algebraic (100 points)", algebraic100, NULL, 1, 0);
    bench_run("po_trifocal_euclidean (100 points, known K)", euclidean100, NULL, 1, 0);
    bench_run("po_trifocal_optimal (100 points, ML bundle)", optimal100, NULL, 1, 0);
    bench_run("po_trifocal_optimal_segments (50 points + 50 segments)", optimal_segments, NULL,
              1, 0);
}
