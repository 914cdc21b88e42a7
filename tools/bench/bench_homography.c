/*
 * Benchmark of the plane homography (issue 15): po_homography at n = 4 (exact), 100 and 1000
 * (0.5 px noise) against cv::findHomography(method 0), and po_ransac_homography at n = 100
 * and 1000 with 30% and 50% outliers against findHomography(RANSAC) and (USAC_MAGSAC), each
 * with the RMS transfer error of the true inliers under the estimate beside its time (a
 * faster estimate must not be a worse one). The OpenCV peers are in bench_homography_cv.cpp.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "bench.h"
#include "porient.h"

#ifdef PORIENT_BENCH_OPENCV
double bench_peer_homography(int method, size_t n, const double *x1, const double *x2,
                             double threshold, double H[9]);
#endif

#define THRESHOLD 2.0

typedef struct hb_arg {
    size_t n;
    const double *x1, *x2;
    po_robust_options o;
    double H[9];
} hb_arg;

static void run_dlt(void *p)
{
    hb_arg *a = (hb_arg *)p;
    po_homography(a->n, a->x1, a->x2, a->H);
}

/* the DLT and its polish by the transfer error: what findHomography(0) computes */
static void run_dlt_refined(void *p)
{
    hb_arg *a = (hb_arg *)p;
    if (po_homography(a->n, a->x1, a->x2, a->H) == PO_OK)
        po_refine_homography(a->n, a->x1, a->x2, a->H);
}

static void run_ransac(void *p)
{
    hb_arg *a = (hb_arg *)p;
    po_ransac_homography(a->n, a->x1, a->x2, &a->o, a->H, NULL, NULL);
}

/* a homography of a pair 0.3 rad apart, n points in 640 × 480, σ noise in image 2, the
 * first nout of them outliers */
static void make_scene(unsigned long long *s, size_t n, size_t nout, double sigma,
                       double *x1, double *x2, double H[9])
{
    static const double H0[9] = {0.92, 0.21, 35.0, -0.18, 1.03, 12.0, 2.1e-4, -1.4e-4, 1.0};
    size_t i;
    int k;
    for (k = 0; k < 9; k++)
        H[k] = H0[k];
    for (i = 0; i < n; i++) {
        double u = bench_uniform(s, 0, 640), v = bench_uniform(s, 0, 480), w;
        x1[3 * i] = u;
        x1[3 * i + 1] = v;
        x1[3 * i + 2] = 1.0;
        w = H[6] * u + H[7] * v + H[8];
        /* uniform noise of the same σ (√3 σ half-width): no Gaussian generator here */
        x2[3 * i] = (H[0] * u + H[1] * v + H[2]) / w + sigma * bench_uniform(s, -1.732, 1.732);
        x2[3 * i + 1] =
            (H[3] * u + H[4] * v + H[5]) / w + sigma * bench_uniform(s, -1.732, 1.732);
        x2[3 * i + 2] = 1.0;
        if (i < nout) {
            x2[3 * i] = bench_uniform(s, 0, 640);
            x2[3 * i + 1] = bench_uniform(s, 0, 480);
        }
    }
}

/* RMS of ‖x2 − H x1‖ over the true inliers i ≥ nout */
static double inlier_rms(const double H[9], size_t n, size_t nout, const double *x1,
                         const double *x2)
{
    double ss = 0.0;
    size_t i;
    for (i = nout; i < n; i++) {
        const double *p = x1 + 3 * i, *q = x2 + 3 * i;
        double w = H[6] * p[0] + H[7] * p[1] + H[8];
        double dx = (H[0] * p[0] + H[1] * p[1] + H[2]) / w - q[0];
        double dy = (H[3] * p[0] + H[4] * p[1] + H[5]) / w - q[1];
        ss += dx * dx + dy * dy;
    }
    return sqrt(ss / (double)(n - nout));
}

void bench_homography(void)
{
    static const size_t ns[3] = {4, 100, 1000};
    static const size_t rn[2] = {100, 1000};
    static const double outl[2] = {0.3, 0.5};
    unsigned long long s = 15;
    double *x1 = malloc(sizeof(double) * 3 * 1000), *x2 = malloc(sizeof(double) * 3 * 1000);
    double H0[9];
    hb_arg a;
    char name[96];
    int t, b, m;
    if (!x1 || !x2) {
        free(x1), free(x2);
        return;
    }
    printf("-- homography (issue 15): vs cv::findHomography --\n");
    for (t = 0; t < 3; t++) {
        double peer = 0.0, mine;
        make_scene(&s, ns[t], 0, ns[t] == 4 ? 0.0 : 0.5, x1, x2, H0);
        a.n = ns[t];
        a.x1 = x1;
        a.x2 = x2;
#ifdef PORIENT_BENCH_OPENCV
        {
            double Hcv[9];
            peer = bench_peer_homography(0, ns[t], x1, x2, THRESHOLD, Hcv);
            snprintf(name, sizeof name, "cv::findHomography(0) n=%zu", ns[t]);
            printf("%-44s %12.1f ns  (transfer RMS %.4f px)\n", name, peer,
                   inlier_rms(Hcv, ns[t], 0, x1, x2));
        }
#endif
        snprintf(name, sizeof name, "po_homography n=%zu", ns[t]);
        mine = bench_run(name, run_dlt, &a, 1, peer);
        (void)mine;
        printf("%-44s (transfer RMS %.4f px: the algebraic DLT, OpenCV's is refined)\n", "",
               inlier_rms(a.H, ns[t], 0, x1, x2));
        if (ns[t] > 4) { /* like with like: DLT + LM against findHomography(0) */
            snprintf(name, sizeof name, "po_homography+po_refine_homography n=%zu", ns[t]);
            bench_run(name, run_dlt_refined, &a, 1, peer);
            printf("%-44s (transfer RMS %.4f px)\n", "", inlier_rms(a.H, ns[t], 0, x1, x2));
        }
    }
    for (t = 0; t < 2; t++)
        for (b = 0; b < 2; b++) {
            size_t n = rn[t], nout = (size_t)(outl[b] * (double)n);
            double peer[2] = {0.0, 0.0};
            make_scene(&s, n, nout, 0.5, x1, x2, H0);
            a.n = n;
            a.x1 = x1;
            a.x2 = x2;
            po_robust_options_init(&a.o);
            a.o.threshold = THRESHOLD;
#ifdef PORIENT_BENCH_OPENCV
            for (m = 1; m <= 2; m++) {
                double Hcv[9];
                peer[m - 1] = bench_peer_homography(m, n, x1, x2, THRESHOLD, Hcv);
                snprintf(name, sizeof name, "cv::findHomography(%s) n=%zu %2.0f%%",
                         m == 1 ? "RANSAC" : "USAC_MAGSAC", n, 100 * outl[b]);
                printf("%-44s %12.1f ns  (true-inlier RMS %.4f px)\n", name, peer[m - 1],
                       inlier_rms(Hcv, n, nout, x1, x2));
            }
#endif
            for (m = 0; m < 2; m++) {
                snprintf(name, sizeof name, "po_ransac_homography n=%zu %2.0f%% vs %s", n,
                         100 * outl[b], m == 0 ? "RANSAC" : "MAGSAC");
                bench_run(name, run_ransac, &a, 1, peer[m]);
            }
            printf("%-44s (true-inlier RMS %.4f px, threshold %.0f px)\n", "",
                   inlier_rms(a.H, n, nout, x1, x2), THRESHOLD);
        }
    free(x1);
    free(x2);
}
