/* Benchmarks of EN §3–4 (one image): po_decompose_krx against OpenCV 4's
 * cv::decomposeProjectionMatrix, po_dlt at n = 6/100/1000 against a hand-written Eigen
 * DLT (AᵀA + 12×12 SelfAdjointEigenSolver), both from bench_one_image_peer.cpp when the
 * peers are built. The reprojection RMS of both DLTs is printed too (same accuracy). */
#include <math.h>
#include <stdio.h>

#include "bench.h"
#include "porient.h"

#define NMAX 1000

/* median ns per call of the peers; 0 (no ratio printed) when the peer was not built */
double bench_peer_decompose(const double *P);
double bench_peer_dlt_eigen(size_t n, const double *x, const double *X, double *P);
#if !defined(PORIENT_BENCH_OPENCV) && !defined(PORIENT_BENCH_EIGEN)
double bench_peer_decompose(const double *P)
{
    (void)P;
    return 0.0;
}
double bench_peer_dlt_eigen(size_t n, const double *x, const double *X, double *P)
{
    (void)n;
    (void)x;
    (void)X;
    (void)P;
    return 0.0;
}
#endif

static double gP[12], gx[3 * NMAX], gX[4 * NMAX];

static void run_decompose(void *arg)
{
    double K[9], R[9], X0[3];
    (void)arg;
    po_decompose_krx(gP, K, R, X0);
}

static void run_dlt(void *arg)
{
    double P[12];
    po_dlt(*(const size_t *)arg, gx, gX, P);
}

/* lines: object lines through consecutive point pairs, image lines through their images */
static double gL[6 * NMAX / 2], gl[3 * NMAX / 2];

static void make_lines(void)
{
    size_t i;
    for (i = 0; i < NMAX / 2; i++) {
        double u[6];
        po_join_points3(gX + 8 * i, gX + 8 * i + 4, gL + 6 * i);
        po_project_points(gP, 2, gX + 8 * i, u);
        po_join_points2(u, u + 3, gl + 3 * i);
    }
}

static void run_dlt_lines(void *arg)
{
    double P[12];
    po_dlt_lines(*(const size_t *)arg, gl, gL, P);
}

static double reproj_rms(const double P[12], size_t n)
{
    double ss = 0.0;
    size_t i;
    for (i = 0; i < n; i++) {
        const double *X = gX + 4 * i;
        double u = P[0] * X[0] + P[1] * X[1] + P[2] * X[2] + P[3] * X[3];
        double v = P[4] * X[0] + P[5] * X[1] + P[6] * X[2] + P[7] * X[3];
        double w = P[8] * X[0] + P[9] * X[1] + P[10] * X[2] + P[11] * X[3];
        ss += pow(u / w - gx[3 * i], 2) + pow(v / w - gx[3 * i + 1], 2);
    }
    return sqrt(ss / (double)n);
}

/* a camera at distance 6 looking at the unit box, 0.5 px Gaussian noise (Box-Muller) */
static void make_scene(void)
{
    unsigned long long s = 7;
    double K[9], R[9], X0[3] = {1.0, -2.0, -5.5}, q[4], n, w, x, y, z;
    size_t i;
    int k;
    po_calibration_from_params(800, 0.01, 0.02, 320, 240, K);
    for (k = 0, n = 0; k < 4; k++) {
        q[k] = bench_uniform(&s, -1, 1);
        n += q[k] * q[k];
    }
    n = sqrt(n);
    w = q[0] / n; x = q[1] / n; y = q[2] / n; z = q[3] / n;
    (void)w; (void)x; (void)y; (void)z;
    /* look roughly at the origin: R from the direction −X0 with a small random roll */
    {
        double d[3] = {-X0[0], -X0[1], -X0[2]}, up[3] = {0, 0, 1}, a[3], b[3], nd;
        nd = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
        for (k = 0; k < 3; k++)
            d[k] /= nd;
        po_join_points2(up, d, a); /* cross product */
        nd = sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
        for (k = 0; k < 3; k++)
            a[k] /= nd;
        po_join_points2(d, a, b);
        for (k = 0; k < 3; k++) {
            R[k] = a[k];
            R[3 + k] = b[k];
            R[6 + k] = d[k];
        }
    }
    po_compose_krx(K, R, X0, gP);
    for (i = 0; i < NMAX; i++) {
        double *Xi = gX + 4 * i, u[3], g1, g2, r1, r2;
        for (k = 0; k < 3; k++)
            Xi[k] = bench_uniform(&s, -1, 1);
        Xi[3] = 1.0;
        po_project_points(gP, 1, Xi, u);
        r1 = bench_uniform(&s, 1e-12, 1);
        r2 = bench_uniform(&s, 0, 6.283185307179586);
        g1 = sqrt(-2 * log(r1)) * cos(r2);
        g2 = sqrt(-2 * log(r1)) * sin(r2);
        gx[3 * i] = u[0] / u[2] + 0.5 * g1;
        gx[3 * i + 1] = u[1] / u[2] + 0.5 * g2;
        gx[3 * i + 2] = 1.0;
    }
    for (k = 0; k < 12; k++)
        gP[k] *= -0.37; /* a negative λ, as in real data */
}

void bench_one_image(void)
{
    static const size_t ns[] = {6, 100, 1000};
    size_t i;
    double peer;
    make_scene();
    peer = bench_peer_decompose(gP);
    bench_run("po_decompose_krx", run_decompose, NULL, 1, peer);
    if (peer > 0)
        printf("%-44s %12.1f ns\n", "  peer: cv::decomposeProjectionMatrix", peer);
    for (i = 0; i < sizeof ns / sizeof ns[0]; i++) {
        char name[64];
        double Pe[12], P[12];
        size_t n = ns[i];
        peer = bench_peer_dlt_eigen(n, gx, gX, Pe);
        snprintf(name, sizeof name, "po_dlt n=%zu", n);
        bench_run(name, run_dlt, &n, 1, peer);
        po_dlt(n, gx, gX, P);
        if (peer > 0)
            printf("%-44s %12.1f ns  RMS porient %.6f px, Eigen %.6f px\n",
                   "  peer: Eigen AᵀA + 12×12 eigen DLT", peer, reproj_rms(P, n),
                   reproj_rms(Pe, n));
        else
            printf("  RMS %.6f px\n", reproj_rms(P, n));
    }
    make_lines();
    for (i = 0; i < 2; i++) {
        static const size_t nl[] = {9, 100};
        char name[64];
        size_t n = nl[i];
        snprintf(name, sizeof name, "po_dlt_lines n=%zu (no peer)", n);
        bench_run(name, run_dlt_lines, &n, 1, 0);
    }
}
