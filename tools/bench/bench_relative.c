/*
 * Benchmarks of the calibrated pair (EN §5.1–5.2): the five-point solver, the linear
 * essential matrix, relative orientation, and triangulation of 1000 points, against OpenCV 4
 * (cv::findEssentialMat on five points, cv::triangulatePoints) and OpenGV
 * (fivept_stewenius, fivept_nister) when those peers are built. Accuracy is printed beside
 * the times: the median distance (scale-free) of the best root to the true E.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "bench.h"
#include "porient.h"

#define NSETS 64
#define NTRI 1000

/* Peers (bench_relative_cv.cpp, bench_relative_gv.cpp): median ns per call; 0 when the
 * peer library was not found. *acc (may be NULL) gets the median best-root distance. */
double bench_peer_essential_cv(int nsets, const double *n1, const double *n2,
                               const double *E, double *acc);
double bench_peer_fivept_gv(int method, int nsets, const double *n1, const double *n2,
                            const double *E, double *acc);
double bench_peer_triangulate_cv(size_t n, const double P1[12], const double P2[12],
                                 const double *x1, const double *x2, double *err);
#ifndef PORIENT_BENCH_OPENCV
double bench_peer_essential_cv(int nsets, const double *n1, const double *n2,
                               const double *E, double *acc)
{
    (void)nsets; (void)n1; (void)n2; (void)E; (void)acc;
    return 0.0;
}
double bench_peer_triangulate_cv(size_t n, const double P1[12], const double P2[12],
                                 const double *x1, const double *x2, double *err)
{
    (void)n; (void)P1; (void)P2; (void)x1; (void)x2; (void)err;
    return 0.0;
}
#endif
#ifndef PORIENT_BENCH_OPENGV
double bench_peer_fivept_gv(int method, int nsets, const double *n1, const double *n2,
                            const double *E, double *acc)
{
    (void)method; (void)nsets; (void)n1; (void)n2; (void)E; (void)acc;
    return 0.0;
}
#endif

static double n1[NSETS * 15], n2[NSETS * 15], Etrue[NSETS * 9];
static double P1[12], P2[12], X[4 * NTRI], x1[3 * NTRI], x2[3 * NTRI], Xout[4 * NTRI];
static double m1[3 * NTRI], m2[3 * NTRI], Eall[9];

static void rot(double ax, double ay, double az, double R[9])
{
    double cx = cos(ax), sx = sin(ax), cy = cos(ay), sy = sin(ay), cz = cos(az), sz = sin(az);
    /* R = Rz Ry Rx */
    R[0] = cz * cy; R[1] = cz * sy * sx - sz * cx; R[2] = cz * sy * cx + sz * sx;
    R[3] = sz * cy; R[4] = sz * sy * sx + cz * cx; R[5] = sz * sy * cx - cz * sx;
    R[6] = -sy;     R[7] = cy * sx;                R[8] = cy * cx;
}

/* a random relative orientation and points 4-8 units in front; reduced coordinates */
static void make_pair(unsigned long long *s, size_t n, double R[9], double T[3], double *a,
                      double *b, double *Xw)
{
    size_t i;
    int k;
    double nt;
    rot(bench_uniform(s, -0.3, 0.3), bench_uniform(s, -0.3, 0.3), bench_uniform(s, -0.3, 0.3), R);
    T[0] = bench_uniform(s, -1, 1);
    T[1] = bench_uniform(s, -0.3, 0.3);
    T[2] = bench_uniform(s, -0.3, 0.3);
    nt = sqrt(T[0] * T[0] + T[1] * T[1] + T[2] * T[2]);
    for (k = 0; k < 3; k++)
        T[k] /= nt;
    for (i = 0; i < n; i++) {
        double P[3] = {bench_uniform(s, -2, 2), bench_uniform(s, -2, 2), bench_uniform(s, 4, 8)};
        double d[3], q[3];
        for (k = 0; k < 3; k++)
            d[k] = P[k] - T[k];
        for (k = 0; k < 3; k++)
            q[k] = R[3 * k] * d[0] + R[3 * k + 1] * d[1] + R[3 * k + 2] * d[2];
        for (k = 0; k < 3; k++) {
            a[3 * i + k] = P[k] / P[2];
            b[3 * i + k] = q[k] / q[2];
        }
        if (Xw) {
            for (k = 0; k < 3; k++)
                Xw[4 * i + k] = P[k];
            Xw[4 * i + 3] = 1;
        }
    }
}

static double dist_scale_free(const double *a, const double *b)
{
    double na = 0, nb = 0, dp = 0, dm = 0;
    int i;
    for (i = 0; i < 9; i++) {
        na += a[i] * a[i];
        nb += b[i] * b[i];
    }
    na = sqrt(na);
    nb = sqrt(nb);
    for (i = 0; i < 9; i++) {
        double p = a[i] / na - b[i] / nb, m = a[i] / na + b[i] / nb;
        dp += p * p;
        dm += m * m;
    }
    return sqrt(dp < dm ? dp : dm);
}

static int set_index;

static void run5(void *arg)
{
    double E[90];
    int ns;
    (void)arg;
    po_essential_5pt(n1 + 15 * set_index, n2 + 15 * set_index, E, &ns);
    set_index = (set_index + 1) % NSETS;
}

static void run8(void *arg)
{
    double E[9];
    (void)arg;
    po_essential_8pt(100, m1, m2, E);
}

static void run_ro(void *arg)
{
    double R[9], T[3];
    (void)arg;
    po_relative_orientation(Eall, 100, m1, m2, R, T);
}

static void run_tri(void *arg)
{
    const int *optimal = (const int *)arg;
    po_triangulate_points(P1, P2, NTRI, x1, x2, *optimal, Xout, NULL);
}

static int cmp(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static double median(double *v, int n)
{
    int i, j;
    for (i = 1; i < n; i++) /* insertion sort, n is small */
        for (j = i; j > 0 && cmp(v + j - 1, v + j) > 0; j--) {
            double t = v[j];
            v[j] = v[j - 1];
            v[j - 1] = t;
        }
    return v[n / 2];
}

/* reprojection RMS (pixels) of the triangulated points in both images */
static double tri_error(const double *Xe)
{
    double ss = 0;
    size_t i;
    int c, r;
    for (i = 0; i < NTRI; i++)
        for (c = 0; c < 2; c++) {
            const double *P = c == 0 ? P1 : P2, *x = c == 0 ? x1 + 3 * i : x2 + 3 * i;
            double u[3], du, dv;
            for (r = 0; r < 3; r++)
                u[r] = P[4 * r] * Xe[4 * i] + P[4 * r + 1] * Xe[4 * i + 1] +
                       P[4 * r + 2] * Xe[4 * i + 2] + P[4 * r + 3] * Xe[4 * i + 3];
            du = u[0] / u[2] - x[0];
            dv = u[1] / u[2] - x[1];
            ss += du * du + dv * dv;
        }
    return sqrt(ss / (2.0 * NTRI));
}

void bench_relative(void)
{
    unsigned long long s = 2026;
    double R[9], T[3], acc[NSETS], a_po, a_cv = 0, a_st = 0, a_ni = 0, peer, err_cv = 0;
    double K[9] = {1000, 0, 320, 0, 1000, 240, 0, 0, 1};
    int k, i, opt;
    size_t j;
    for (k = 0; k < NSETS; k++) {
        make_pair(&s, 5, R, T, n1 + 15 * k, n2 + 15 * k, NULL);
        po_essential_from_orientation(R, T, Etrue + 9 * k);
    }
    for (k = 0; k < NSETS; k++) {
        double E[90], best = 1;
        int ns = 0;
        po_essential_5pt(n1 + 15 * k, n2 + 15 * k, E, &ns);
        for (i = 0; i < ns; i++) {
            double d = dist_scale_free(E + 9 * i, Etrue + 9 * k);
            best = d < best ? d : best;
        }
        acc[k] = best;
    }
    a_po = median(acc, NSETS);
    set_index = 0;
    peer = bench_peer_fivept_gv(0, NSETS, n1, n2, Etrue, &a_st);
    bench_run("po_essential_5pt vs OpenGV fivept_stewenius", run5, NULL, 1, peer);
    peer = bench_peer_fivept_gv(1, NSETS, n1, n2, Etrue, &a_ni);
    bench_run("po_essential_5pt vs OpenGV fivept_nister", run5, NULL, 1, peer);
    peer = bench_peer_essential_cv(NSETS, n1, n2, Etrue, &a_cv);
    bench_run("po_essential_5pt vs cv::findEssentialMat(5)", run5, NULL, 1, peer);
    printf("  median best-root distance to the true E: porient %.1e, stewenius %.1e, "
           "nister %.1e, OpenCV %.1e\n", a_po, a_st, a_ni, a_cv);

    make_pair(&s, 100, R, T, m1, m2, NULL);
    po_essential_from_orientation(R, T, Eall);
    bench_run("po_essential_8pt (n=100)", run8, NULL, 1, 0);
    bench_run("po_relative_orientation (n=100)", run_ro, NULL, 1, 0);

    /* triangulation: pixel cameras K [I | 0] and K R [I | -T], 0.5 px noise */
    make_pair(&s, NTRI, R, T, m1, m2, X);
    for (i = 0; i < 3; i++) {
        int c;
        for (k = 0; k < 3; k++) {
            P1[4 * i + k] = K[3 * i + k];
            P2[4 * i + k] = 0;
            for (c = 0; c < 3; c++)
                P2[4 * i + k] += K[3 * i + c] * R[3 * c + k];
        }
        P1[4 * i + 3] = 0;
        P2[4 * i + 3] = -(P2[4 * i] * T[0] + P2[4 * i + 1] * T[1] + P2[4 * i + 2] * T[2]);
    }
    for (j = 0; j < NTRI; j++)
        for (k = 0; k < 2; k++) {
            const double *m = k == 0 ? m1 + 3 * j : m2 + 3 * j;
            double *x = k == 0 ? x1 + 3 * j : x2 + 3 * j;
            x[0] = K[0] * m[0] + K[2] * m[2] + bench_uniform(&s, -0.5, 0.5);
            x[1] = K[4] * m[1] + K[5] * m[2] + bench_uniform(&s, -0.5, 0.5);
            x[2] = 1;
        }
    peer = bench_peer_triangulate_cv(NTRI, P1, P2, x1, x2, &err_cv);
    opt = 0;
    bench_run("po_triangulate_points linear (per 1000)", run_tri, &opt, 1, peer);
    printf("  reprojection RMS: porient linear %.4f px, OpenCV %.4f px\n", tri_error(Xout), err_cv);
    opt = 1;
    bench_run("po_triangulate_points optimal (per 1000)", run_tri, &opt, 1, peer);
    printf("  reprojection RMS: porient optimal %.4f px\n", tri_error(Xout));
    memset(Xout, 0, sizeof Xout);
}
