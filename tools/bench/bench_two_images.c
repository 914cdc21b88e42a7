/* Benchmarks of EN §5.1–5.2: the 7- and 8-point fundamental matrix, against OpenCV 4's
 * cv::findFundamentalMat (FM_7POINT / FM_8POINT) when the OpenCV peer is built. */
#include <math.h>
#include <stdio.h>

#include "bench.h"
#include "porient.h"

#define NPTS 10000

/* median ns per call of cv::findFundamentalMat (method 7 or 8) on the first n points, from
 * bench_two_images_cv.cpp; 0 (no ratio printed) when OpenCV was not found */
double bench_peer_fundamental(int method, size_t n, const double *x1, const double *x2);
#ifndef PORIENT_BENCH_OPENCV
double bench_peer_fundamental(int method, size_t n, const double *a, const double *b)
{
    (void)method;
    (void)n;
    (void)a;
    (void)b;
    return 0.0;
}
#endif

static double x1[3 * NPTS], x2[3 * NPTS];

typedef struct job {
    size_t n;
} job;

static void run8(void *arg)
{
    const job *j = (const job *)arg;
    double F[9];
    po_fundamental_8pt(j->n, x1, x2, F);
}

static void run7(void *arg)
{
    double F[27];
    int ns;
    (void)arg;
    po_fundamental_7pt(x1, x2, F, &ns);
}

/* two cameras 6 units from a unit cloud of points, 0.5 px noise */
static void make_scene(void)
{
    unsigned long long s = 7;
    const double f = 1000, b = 1.2;
    size_t i;
    for (i = 0; i < NPTS; i++) {
        double X = bench_uniform(&s, -1, 1), Y = bench_uniform(&s, -1, 1);
        double Z = bench_uniform(&s, -1, 1) + 6;
        /* camera 1 at the origin looking along +z; camera 2 at (b, 0.1, 0.3), turned by
         * 0.2 rad about y towards the cloud */
        double c = cos(-0.2), sn = sin(-0.2), Xc = X - b, Yc = Y - 0.1, Zc = Z - 0.3;
        double X2 = c * Xc + sn * Zc, Z2 = -sn * Xc + c * Zc;
        x1[3 * i] = 320 + f * X / Z + bench_uniform(&s, -0.5, 0.5);
        x1[3 * i + 1] = 240 + f * Y / Z + bench_uniform(&s, -0.5, 0.5);
        x1[3 * i + 2] = 1;
        x2[3 * i] = 320 + f * X2 / Z2 + bench_uniform(&s, -0.5, 0.5);
        x2[3 * i + 1] = 240 + f * Yc / Z2 + bench_uniform(&s, -0.5, 0.5);
        x2[3 * i + 2] = 1;
    }
}

void bench_two_images(void)
{
    static const size_t ns[4] = {8, 100, 1000, NPTS};
    char name[64];
    int k;
    make_scene();
    bench_run("po_fundamental_7pt", run7, NULL, 1, bench_peer_fundamental(7, 7, x1, x2));
    for (k = 0; k < 4; k++) {
        job j;
        j.n = ns[k];
        snprintf(name, sizeof name, "po_fundamental_8pt (n=%zu)", ns[k]);
        bench_run(name, run8, &j, 1, bench_peer_fundamental(8, ns[k], x1, x2));
    }
}
