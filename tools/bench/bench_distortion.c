/*
 * Lens distortion: po_undistort_points on 10⁶ points of a wide-angle lens (OpenCV's 5- and
 * 8-coefficient models), against cv::undistortPoints on the same points when OpenCV is
 * built (bench_distortion_cv.cpp). Accuracy is gated on the exact inverse: the points are
 * ideal points distorted by the closed form, so each method's largest distance from the
 * ideal point is printed beside its time. OpenCV runs with its EPS criterion (the
 * reprojection error in pixels) at 1e-10 px, the accuracy porient reaches or exceeds, and
 * with its default of 5 steps (fast and inaccurate) for reference.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "bench.h"
#include "porient.h"

#define N 1000000

double bench_peer_undistort_cv(size_t n, const double *xd, const double *K, const double *dist,
                               int ndist, int maxcount, double eps, double *out);
#ifndef PORIENT_BENCH_OPENCV
double bench_peer_undistort_cv(size_t n, const double *xd, const double *K, const double *dist,
                               int ndist, int maxcount, double eps, double *out)
{
    (void)n, (void)xd, (void)K, (void)dist, (void)ndist, (void)maxcount, (void)eps, (void)out;
    return 0.0;
}
#endif

typedef struct job {
    const po_distortion *d;
    const double *xd;
    double *x;
} job;

static void run_undistort(void *arg)
{
    job *j = arg;
    po_undistort_points(j->d, N, j->xd, j->x, NULL);
}

static double max_err(const double *a, const double *b)
{
    double e = 0.0;
    size_t i;
    for (i = 0; i < 2 * (size_t)N; i++)
        e = fabs(a[i] - b[i]) > e ? fabs(a[i] - b[i]) : e;
    return e;
}

static void one_model(const char *label, int model, const double *coef, int ncoef)
{
    static const double K[9] = {800, 0, 639.5, 0, 810, 479.5, 0, 0, 1};
    unsigned long long s = 15;
    double *x = malloc(sizeof(double) * 2 * N), *xd = malloc(sizeof(double) * 2 * N);
    double *out = malloc(sizeof(double) * 2 * N), *cv = malloc(sizeof(double) * 2 * N);
    double ours, peer, peer5;
    po_distortion d;
    job j;
    char name[96];
    int i;
    if (!x || !xd || !out || !cv)
        return;
    po_distortion_init(&d, model);
    d.fx = 800, d.fy = 810, d.cx = 639.5, d.cy = 479.5;
    for (i = 0; i < ncoef; i++)
        d.p[i] = coef[i];
    for (i = 0; i < N; i++) {
        x[2 * i] = bench_uniform(&s, 0, 1279);
        x[2 * i + 1] = bench_uniform(&s, 0, 959);
    }
    po_distort_points(&d, N, x, xd, NULL);
    j.d = &d, j.xd = xd, j.x = out;
    peer = bench_peer_undistort_cv(N, xd, K, coef, ncoef, 1000, 1e-10, cv);
    snprintf(name, sizeof name, "po_undistort_points %s n=1e6", label);
    ours = bench_run(name, run_undistort, &j, N, peer / N);
    printf("%-44s %12s    max error %.2g px\n", "", "", max_err(out, x));
    if (peer > 0) {
        printf("%-44s %12.1f ns    max error %.2g px\n",
               "  peer: cv::undistortPoints EPS 1e-10 px", peer / N, max_err(cv, x));
        peer5 = bench_peer_undistort_cv(N, xd, K, coef, ncoef, 0, 0, cv);
        printf("%-44s %12.1f ns    max error %.2g px  (%.2fx)\n",
               "  peer: cv::undistortPoints default (5 steps)", peer5 / N, max_err(cv, x),
               peer5 / N / ours);
    }
    free(x), free(xd), free(out), free(cv);
}

void bench_distortion(void)
{
    static const double c5[5] = {-0.28, 0.07, 1.2e-3, -8e-4, 0.01};
    static const double c8[8] = {-0.28, 0.07, 1.2e-3, -8e-4, 0.01, 0.02, -0.005, 0.002};
    one_model("OpenCV 5", PO_DIST_OPENCV, c5, 5);
    one_model("OpenCV 8", PO_DIST_OPENCV_RATIONAL, c8, 8);
}
