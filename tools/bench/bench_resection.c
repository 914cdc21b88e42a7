/*
 * Benchmarks of the calibrated resection (issue 15, resection.h): P3P on 10⁴ random
 * instances against OpenGV p3p_kneip and p3p_gao and OpenCV solveP3P (AP3P), with the share
 * of instances where each misses the true pose; PnP n = 10, 100, 1000 (1 px noise) against
 * cv::solvePnP SQPNP and EPNP and OpenGV epnp, with each one's reprojection RMS; RANSAC,
 * n = 1000 at 50% and 80% outliers, against cv::solvePnPRansac and its USAC variant, with
 * the RMS over the true inliers and the share of correct poses over seeded scenes.
 * Every ratio is of the same run (bench_run: peer ns / porient ns).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bench.h"
#include "porient.h"

#define NP3P 10000
#define NMAX 1000
#define NSCENES 50

/* Peers (bench_resection_cv.cpp, bench_resection_gv.cpp): median ns per call, 0 when the
 * peer is not built; *fail the share of instances whose true pose none of the solutions
 * is (rotation or centre off by more than 1e-6), *rms the reprojection RMS of the result */
double bench_peer_p3p_gv(int method, int n, const double *y, const double *X,
                         const double *R, const double *C, double *fail);
double bench_peer_p3p_cv(int n, const double *y, const double *X, const double *R,
                         const double *C, double *fail);
double bench_peer_pnp_cv(int method, size_t n, const double *x, const double *X,
                         const double K[9], double *rms);
double bench_peer_pnp_gv(size_t n, const double *x, const double *X, const double K[9],
                         double *rms);
double bench_peer_ransac_cv(int usac, size_t n, const double *x, const double *X,
                            const double K[9], double threshold, int timed,
                            double Rout[9], double Cout[3]);
#ifndef PORIENT_BENCH_OPENCV
double bench_peer_p3p_cv(int n, const double *y, const double *X, const double *R,
                         const double *C, double *fail)
{
    (void)n; (void)y; (void)X; (void)R; (void)C; (void)fail;
    return 0.0;
}
double bench_peer_pnp_cv(int method, size_t n, const double *x, const double *X,
                         const double K[9], double *rms)
{
    (void)method; (void)n; (void)x; (void)X; (void)K; (void)rms;
    return 0.0;
}
double bench_peer_ransac_cv(int usac, size_t n, const double *x, const double *X,
                            const double K[9], double threshold, int timed,
                            double Rout[9], double Cout[3])
{
    (void)usac; (void)n; (void)x; (void)X; (void)K; (void)threshold; (void)timed;
    (void)Rout; (void)Cout;
    return 0.0;
}
#endif
#ifndef PORIENT_BENCH_OPENGV
double bench_peer_p3p_gv(int method, int n, const double *y, const double *X,
                         const double *R, const double *C, double *fail)
{
    (void)method; (void)n; (void)y; (void)X; (void)R; (void)C; (void)fail;
    return 0.0;
}
double bench_peer_pnp_gv(size_t n, const double *x, const double *X, const double K[9],
                         double *rms)
{
    (void)n; (void)x; (void)X; (void)K; (void)rms;
    return 0.0;
}
#endif

/* P3P instances: unit rays (3×3 each), object points (3×3), the true R and centre */
static double py[9 * NP3P], pX[9 * NP3P], pR[9 * NP3P], pC[3 * NP3P], pXh[12 * NP3P];
/* a PnP scene: pixels (n×2, and n×3 homogeneous), object points (n×3, n×4) */
static double sx[2 * NMAX], sxh[3 * NMAX], sX[3 * NMAX], sXh[4 * NMAX], sR[9], sC[3];
static unsigned char truth[NMAX], mask[NMAX];
static const double Kb[9] = {800, 0, 320, 0, 800, 240, 0, 0, 1};

static void rotation(unsigned long long *s, double R[9])
{
    double r[3];
    int k;
    for (k = 0; k < 3; k++)
        r[k] = bench_uniform(s, -3.14159, 3.14159) / sqrt(3.0);
    po_rotation_from_axis_angle(r, R);
}

/* n points in front of a random camera (depth 2–10, within ±0.6 of the axis per unit
 * depth): object points Xw (n×3), the rays in the camera frame yc (unit, n×3) */
static void camera_points(unsigned long long *s, size_t n, double R[9], double C[3],
                          double *Xw, double *yc)
{
    size_t i;
    int k;
    rotation(s, R);
    for (k = 0; k < 3; k++)
        C[k] = bench_uniform(s, -5, 5);
    for (i = 0; i < n; i++) {
        double z = bench_uniform(s, 2, 10), q[3], nq;
        q[0] = z * bench_uniform(s, -0.6, 0.6);
        q[1] = z * bench_uniform(s, -0.6, 0.6);
        q[2] = z;
        nq = sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2]);
        for (k = 0; k < 3; k++) { /* X = Rᵀ q + C */
            Xw[3 * i + k] = R[k] * q[0] + R[3 + k] * q[1] + R[6 + k] * q[2] + C[k];
            if (yc)
                yc[3 * i + k] = q[k] / nq;
        }
    }
}

static int close_pose(const double *R, const double *C, const double *Rt, const double *Ct)
{
    double d = 0;
    int k;
    for (k = 0; k < 9; k++)
        d = fmax(d, fabs(R[k] - Rt[k]));
    for (k = 0; k < 3; k++)
        d = fmax(d, fabs(C[k] - Ct[k]) / 10.0);
    return d < 1e-6;
}

static int p3p_index;

static void run_p3p(void *arg)
{
    double R[36], C[12];
    int ns;
    (void)arg;
    po_resection_p3p(py + 9 * p3p_index, pXh + 12 * p3p_index, R, C, &ns);
    p3p_index = (p3p_index + 1) % NP3P;
}

/* the PnP scene: n points, noise σ px, a share of outliers (uniform in the image) */
static void pnp_scene(unsigned long long *s, size_t n, double sigma, double outliers)
{
    size_t i;
    int k;
    camera_points(s, n, sR, sC, sX, NULL);
    for (i = 0; i < n; i++) {
        double d[3], q[3];
        for (k = 0; k < 3; k++)
            d[k] = sX[3 * i + k] - sC[k];
        for (k = 0; k < 3; k++)
            q[k] = sR[3 * k] * d[0] + sR[3 * k + 1] * d[1] + sR[3 * k + 2] * d[2];
        /* Gaussian noise by Box–Muller */
        {
            double u1 = bench_uniform(s, 1e-12, 1), u2 = bench_uniform(s, 0, 6.283185307179586);
            double g = sqrt(-2 * log(u1));
            sx[2 * i] = Kb[0] * q[0] / q[2] + Kb[2] + sigma * g * cos(u2);
            sx[2 * i + 1] = Kb[4] * q[1] / q[2] + Kb[5] + sigma * g * sin(u2);
        }
        truth[i] = bench_uniform(s, 0, 1) >= outliers;
        if (!truth[i]) {
            sx[2 * i] = bench_uniform(s, -160, 800);
            sx[2 * i + 1] = bench_uniform(s, -240, 720);
        }
        sxh[3 * i] = sx[2 * i];
        sxh[3 * i + 1] = sx[2 * i + 1];
        sxh[3 * i + 2] = 1;
        for (k = 0; k < 3; k++)
            sXh[4 * i + k] = sX[3 * i + k];
        sXh[4 * i + 3] = 1;
    }
}

/* reprojection RMS of (R, C) over the points (those truth flags if only_true) */
static double rms_of(const double R[9], const double C[3], size_t n, int only_true)
{
    double ss = 0;
    size_t i, m = 0;
    int k;
    for (i = 0; i < n; i++) {
        double d[3], q[3], du, dv;
        if (only_true && !truth[i])
            continue;
        for (k = 0; k < 3; k++)
            d[k] = sX[3 * i + k] - C[k];
        for (k = 0; k < 3; k++)
            q[k] = R[3 * k] * d[0] + R[3 * k + 1] * d[1] + R[3 * k + 2] * d[2];
        du = Kb[0] * q[0] / q[2] + Kb[1] * q[1] / q[2] + Kb[2] - sx[2 * i];
        dv = Kb[4] * q[1] / q[2] + Kb[5] - sx[2 * i + 1];
        ss += du * du + dv * dv;
        m++;
    }
    return sqrt(ss / (double)m);
}

static size_t pnp_n;

static void run_pnp(void *arg)
{
    double R[9], C[3];
    (void)arg;
    po_resection(pnp_n, sxh, sXh, Kb, R, C);
}

static po_robust_options ropt;

static void run_ransac(void *arg)
{
    double R[9], C[3];
    size_t nin;
    (void)arg;
    po_ransac_resection(NMAX, sxh, sXh, Kb, &ropt, R, C, mask, &nin);
}

static int pose_correct(const double R[9], const double C[3])
{
    double d = 0, dc = 0;
    int k;
    for (k = 0; k < 9; k++)
        d = fmax(d, fabs(R[k] - sR[k]));
    for (k = 0; k < 3; k++)
        dc = fmax(dc, fabs(C[k] - sC[k]));
    return d < 1e-2 && dc < 0.1;
}

static void bench_p3p(void)
{
    unsigned long long s = 15;
    int i, miss = 0;
    double peer, f_kneip = 0, f_gao = 0, f_cv = 0;
    for (i = 0; i < NP3P; i++) {
        int k;
        camera_points(&s, 3, pR + 9 * i, pC + 3 * i, pX + 9 * i, py + 9 * i);
        for (k = 0; k < 3; k++) {
            memcpy(pXh + 12 * i + 4 * k, pX + 9 * i + 3 * k, sizeof(double) * 3);
            pXh[12 * i + 4 * k + 3] = 1;
        }
    }
    for (i = 0; i < NP3P; i++) {
        double R[36], C[12];
        int ns = 0, k, hit = 0;
        if (po_resection_p3p(py + 9 * i, pXh + 12 * i, R, C, &ns) == PO_OK)
            for (k = 0; k < ns; k++)
                hit |= close_pose(R + 9 * k, C + 3 * k, pR + 9 * i, pC + 3 * i);
        miss += !hit;
    }
    peer = bench_peer_p3p_gv(0, NP3P, py, pX, pR, pC, &f_kneip);
    p3p_index = 0;
    bench_run("po_resection_p3p vs OpenGV p3p_kneip", run_p3p, NULL, 1, peer);
    peer = bench_peer_p3p_gv(1, NP3P, py, pX, pR, pC, &f_gao);
    bench_run("po_resection_p3p vs OpenGV p3p_gao", run_p3p, NULL, 1, peer);
    peer = bench_peer_p3p_cv(NP3P, py, pX, pR, pC, &f_cv);
    bench_run("po_resection_p3p vs cv::solveP3P AP3P", run_p3p, NULL, 1, peer);
    printf("  true pose missed (of %d instances): porient %.2f%%, kneip %.2f%%, gao %.2f%%, "
           "AP3P %.2f%%\n", NP3P, 100.0 * miss / NP3P, 100.0 * f_kneip, 100.0 * f_gao,
           100.0 * f_cv);
}

static void bench_pnp(void)
{
    static const size_t ns[3] = {10, 100, 1000};
    unsigned long long s = 1515;
    int t;
    for (t = 0; t < 3; t++) {
        char name[96];
        double R[9], C[3], r_po, r_sq = 0, r_ep = 0, r_gv = 0, peer;
        pnp_n = ns[t];
        pnp_scene(&s, pnp_n, 1.0, 0.0);
        po_resection(pnp_n, sxh, sXh, Kb, R, C);
        r_po = rms_of(R, C, pnp_n, 0);
        peer = bench_peer_pnp_cv(0, pnp_n, sx, sX, Kb, &r_sq);
        snprintf(name, sizeof name, "po_resection (n=%lu) vs cv::solvePnP SQPNP",
                 (unsigned long)pnp_n);
        bench_run(name, run_pnp, NULL, 1, peer);
        peer = bench_peer_pnp_cv(1, pnp_n, sx, sX, Kb, &r_ep);
        snprintf(name, sizeof name, "po_resection (n=%lu) vs cv::solvePnP EPNP",
                 (unsigned long)pnp_n);
        bench_run(name, run_pnp, NULL, 1, peer);
        peer = bench_peer_pnp_gv(pnp_n, sx, sX, Kb, &r_gv);
        snprintf(name, sizeof name, "po_resection (n=%lu) vs OpenGV epnp",
                 (unsigned long)pnp_n);
        bench_run(name, run_pnp, NULL, 1, peer);
        printf("  reprojection RMS: porient %.6f px, SQPNP %.6f, EPNP %.6f, OpenGV epnp "
               "%.6f\n", r_po, r_sq, r_ep, r_gv);
    }
}

static void bench_ransac(void)
{
    static const double frac[2] = {0.5, 0.8};
    int t;
    for (t = 0; t < 2; t++) {
        unsigned long long s = 777 + (unsigned long long)t;
        char name[96];
        double R[9], C[3], peer, r_po, r_cv = 0, r_us = 0;
        int sc, ok_po = 0, ok_cv = 0, ok_us = 0;
        size_t nin;
        po_robust_options_init(&ropt);
        ropt.threshold = 2.0;
        pnp_scene(&s, NMAX, 0.5, frac[t]);
        po_ransac_resection(NMAX, sxh, sXh, Kb, &ropt, R, C, mask, &nin);
        r_po = rms_of(R, C, NMAX, 1);
        peer = bench_peer_ransac_cv(0, NMAX, sx, sX, Kb, 2.0, 1, R, C);
        r_cv = peer > 0 ? rms_of(R, C, NMAX, 1) : 0;
        snprintf(name, sizeof name, "po_ransac_resection (n=1000, %d%%) vs solvePnPRansac",
                 (int)(100 * frac[t]));
        bench_run(name, run_ransac, NULL, 1, peer);
        peer = bench_peer_ransac_cv(1, NMAX, sx, sX, Kb, 2.0, 1, R, C);
        r_us = peer > 0 ? rms_of(R, C, NMAX, 1) : 0;
        snprintf(name, sizeof name, "po_ransac_resection (n=1000, %d%%) vs its USAC",
                 (int)(100 * frac[t]));
        bench_run(name, run_ransac, NULL, 1, peer);
        printf("  RMS over the true inliers: porient %.4f px, solvePnPRansac %.4f, USAC "
               "%.4f\n", r_po, r_cv, r_us);
        for (sc = 0; sc < NSCENES; sc++) { /* correct poses over seeded scenes */
            pnp_scene(&s, NMAX, 0.5, frac[t]);
            ropt.seed = 100u + (unsigned long)sc;
            if (po_ransac_resection(NMAX, sxh, sXh, Kb, &ropt, R, C, mask, &nin) == PO_OK)
                ok_po += pose_correct(R, C);
            if (bench_peer_ransac_cv(0, NMAX, sx, sX, Kb, 2.0, 0, R, C) > 0)
                ok_cv += pose_correct(R, C);
            if (bench_peer_ransac_cv(1, NMAX, sx, sX, Kb, 2.0, 0, R, C) > 0)
                ok_us += pose_correct(R, C);
        }
        printf("  correct in %d seeded scenes: porient %d, solvePnPRansac %d, USAC %d\n",
               NSCENES, ok_po, ok_cv, ok_us);
    }
}

void bench_resection(void)
{
    bench_p3p();
    bench_pnp();
    bench_ransac();
}

/* one part alone (porient-bench resection.pnp): the RANSAC part with its peers' 80% runs
 * takes minutes, too long to repeat for an A/B of P3P or PnP */
void bench_resection_part(const char *part)
{
    if (strcmp(part, "p3p") == 0)
        bench_p3p();
    else if (strcmp(part, "pnp") == 0)
        bench_pnp();
    else if (strcmp(part, "ransac") == 0)
        bench_ransac();
    else
        printf("unknown part resection.%s: p3p, pnp or ransac\n", part);
}
