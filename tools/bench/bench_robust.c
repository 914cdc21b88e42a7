/*
 * porient-bench robust: po_ransac_fundamental on n = 1000 and 5000 synthetic matches at 30%
 * and 60% outliers (0.5 px noise, 1 px threshold), against OpenCV 4.6's
 * findFundamentalMat(USAC_MAGSAC, 1 px, 0.999, 10000) when built with it: the same-run time
 * ratio, the true-inlier Sampson RMS of both and the share of true inliers marked
 * (issue 6: goal ≥ 2× faster, RMS within 2%, ≥ 90% marked).
 *
 * On these four scenes OpenCV's USAC_MAGSAC draws 138, 5030, 101 and 5731 samples (counted
 * by interposing cv::solveCubic, which its 7-point solver calls once per sample): uniform
 * sampling, SPRT at 2.5 px, the oriented epipolar constraint on every root and the
 * SPRT-corrected standard bound, so about as many as porient (printed below). The speed
 * difference is the cost per sample and the fixed cost of LO and the final refinement.
 *
 * Then 80% and 90% outliers (issue 12 §4), 20 scenes each, with wrong-of-20 counts and the
 * CPU-time ratio against USAC_MAGSAC with 10⁶ iterations (bench_robust_high).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "bench.h"
#include "porient.h"

#ifdef PORIENT_BENCH_OPENCV
double bench_peer_magsac(size_t n, const double *x1, const double *x2, double F[9],
                         unsigned char *mask);
void bench_peer_magsac_iters(size_t n, const double *x1, const double *x2, int max_iters,
                             double F[9], unsigned char *mask);
#endif

typedef struct rb_arg {
    size_t n;
    const double *x1, *x2;
} rb_arg;

static void run_f(void *p)
{
    const rb_arg *a = (const rb_arg *)p;
    double F[9];
    po_ransac_fundamental(a->n, a->x1, a->x2, NULL, F, NULL, NULL);
}

/* camera looking from C at (0, 0, 12): P = K R [I | −C] */
static void camera(const double C[3], double P[12])
{
    const double K[9] = {800, 0, 320, 0, 800, 240, 0, 0, 1};
    double z[3] = {-C[0], -C[1], 12 - C[2]}, x[3], y[3], R[9], q;
    int i, j;
    q = sqrt(z[0] * z[0] + z[1] * z[1] + z[2] * z[2]);
    for (i = 0; i < 3; i++)
        z[i] /= q;
    x[0] = z[2];
    x[1] = 0;
    x[2] = -z[0];
    q = sqrt(x[0] * x[0] + x[2] * x[2]);
    x[0] /= q;
    x[2] /= q;
    y[0] = z[1] * x[2] - z[2] * x[1];
    y[1] = z[2] * x[0] - z[0] * x[2];
    y[2] = z[0] * x[1] - z[1] * x[0];
    for (j = 0; j < 3; j++) {
        R[j] = x[j];
        R[3 + j] = y[j];
        R[6 + j] = z[j];
    }
    for (i = 0; i < 3; i++) {
        for (j = 0; j < 3; j++)
            P[4 * i + j] = K[3 * i] * R[j] + K[3 * i + 1] * R[3 + j] + K[3 * i + 2] * R[6 + j];
        P[4 * i + 3] = -(P[4 * i] * C[0] + P[4 * i + 1] * C[1] + P[4 * i + 2] * C[2]);
    }
}

static double gauss(unsigned long long *s)
{
    double u = bench_uniform(s, 1e-12, 1), v = bench_uniform(s, 0, 1);
    return sqrt(-2 * log(u)) * cos(6.283185307179586 * v);
}

static void make(unsigned long long *s, size_t n, size_t n_in, double *x1, double *x2)
{
    const double C1[3] = {-2, 0, 0}, C2[3] = {2, 0.5, 0.3};
    double P1[12], P2[12];
    size_t i;
    int k;
    camera(C1, P1);
    camera(C2, P2);
    for (i = 0; i < n; i++) {
        double X[4] = {bench_uniform(s, -4, 4), bench_uniform(s, -3, 3), bench_uniform(s, 9, 15), 1};
        const double *P[2] = {P1, P2};
        double *x[2] = {x1 + 3 * i, x2 + 3 * i};
        for (k = 0; k < 2; k++) {
            double y[3];
            int r;
            for (r = 0; r < 3; r++)
                y[r] = P[k][4 * r] * X[0] + P[k][4 * r + 1] * X[1] + P[k][4 * r + 2] * X[2] +
                       P[k][4 * r + 3];
            if (i < n_in) {
                x[k][0] = y[0] / y[2] + 0.5 * gauss(s);
                x[k][1] = y[1] / y[2] + 0.5 * gauss(s);
            } else {
                x[k][0] = bench_uniform(s, 0, 640);
                x[k][1] = bench_uniform(s, 0, 480);
            }
            x[k][2] = 1;
        }
    }
}

static void quality(const double F[9], size_t n_in, const double *x1, const double *x2,
                    const unsigned char *mask, double *rms, double *marked)
{
    double s = 0;
    size_t i, m = 0;
    for (i = 0; i < n_in; i++) {
        double d = 0;
        po_sampson_distance(F, x1 + 3 * i, x2 + 3 * i, &d);
        s += d * d;
        m += mask[i] != 0;
    }
    *rms = sqrt(s / (double)n_in);
    *marked = (double)m / (double)n_in;
}

/*
 * High outlier rates (issue 12 §4): n = 1000, 80% and 90% uniform outliers, 0.5 px noise,
 * 20 seeded scenes each, po_ransac_fundamental with its default options. A result is wrong
 * when its true-inlier Sampson RMS exceeds 1.1 times that of the fit to the true inliers
 * alone (po_ransac_fundamental on them: no outliers to find). Against OpenCV's USAC_MAGSAC
 * with 10⁶ iterations on the same scenes: wrong counts and the ratio of the total CPU times
 * (clock(): one call per scene, these take up to a second each).
 */
static void bench_robust_high(void)
{
    static const double outl[2] = {0.8, 0.9};
    const size_t n = 1000;
    int b, sd;
    for (b = 0; b < 2; b++) {
        size_t n_in = (size_t)((1 - outl[b]) * (double)n + 0.5);
        double *x1 = malloc(sizeof(double) * 3 * n), *x2 = malloc(sizeof(double) * 3 * n);
        unsigned char *mask = malloc(n);
        double t_po = 0, t_cv = 0, worst = 0, worst_cv = 0, conf_min = 1;
        int wrong = 0, wrong_cv = 0, capped = 0;
        size_t it_sum = 0;
        if (!x1 || !x2 || !mask)
            return;
        for (sd = 0; sd < 20; sd++) {
            unsigned long long seed = 9000 + 97ULL * (unsigned long long)sd + (unsigned long long)b;
            double F[9], Fref[9], rms, rms_ref, marked;
            po_robust_info info;
            po_robust_options opt;
            clock_t c0;
            make(&seed, n, n_in, x1, x2);
            po_ransac_fundamental(n_in, x1, x2, NULL, Fref, mask, NULL);
            quality(Fref, n_in, x1, x2, mask, &rms_ref, &marked);
            po_robust_options_init(&opt);
            info.size = sizeof info;
            opt.info = &info;
            c0 = clock();
            po_ransac_fundamental(n, x1, x2, &opt, F, mask, NULL);
            t_po += (double)(clock() - c0) / CLOCKS_PER_SEC;
            quality(F, n_in, x1, x2, mask, &rms, &marked);
            wrong += rms > 1.1 * rms_ref;
            worst = rms / rms_ref > worst ? rms / rms_ref : worst;
            capped += info.stop_reason == PO_STOP_MAX_ITERATIONS;
            conf_min = info.confidence < conf_min ? info.confidence : conf_min;
            it_sum += info.iterations;
#ifdef PORIENT_BENCH_OPENCV
            c0 = clock();
            bench_peer_magsac_iters(n, x1, x2, 1000000, F, mask);
            t_cv += (double)(clock() - c0) / CLOCKS_PER_SEC;
            quality(F, n_in, x1, x2, mask, &rms, &marked);
            wrong_cv += rms > 1.1 * rms_ref;
            worst_cv = rms / rms_ref > worst_cv ? rms / rms_ref : worst_cv;
#endif
        }
        printf("  porient n=%zu %2.0f%% outliers, 20 scenes, defaults: wrong %d of 20 (worst "
               "RMS %.2fx the all-inlier fit), %d stopped at the cap, lowest confidence %.4f, "
               "mean %zu iterations, %.3f s per scene\n",
               n, 100 * outl[b], wrong, worst, capped, conf_min, it_sum / 20, t_po / 20);
#ifdef PORIENT_BENCH_OPENCV
        printf("  OpenCV USAC_MAGSAC 10^6 iterations, same scenes: wrong %d of 20 (worst "
               "%.2fx), %.3f s per scene; porient %.2fx faster\n",
               wrong_cv, worst_cv, t_cv / 20, t_cv / t_po);
#else
        (void)t_cv;
        (void)wrong_cv;
        (void)worst_cv;
#endif
        free(x1);
        free(x2);
        free(mask);
    }
}

void bench_robust(void)
{
    static const size_t ns[2] = {1000, 5000};
    static const double outl[2] = {0.3, 0.6};
    int a, b;
    for (a = 0; a < 2; a++)
        for (b = 0; b < 2; b++) {
            size_t n = ns[a], n_in = (size_t)((1 - outl[b]) * (double)n + 0.5);
            double *x1 = malloc(sizeof(double) * 3 * n), *x2 = malloc(sizeof(double) * 3 * n);
            unsigned char *mask = malloc(n);
            unsigned long long seed = 1234 + (unsigned long long)(10 * a + b);
            double F[9], rms, marked, peer = 0;
            po_robust_info info;
            po_robust_options opt;
            char name[96];
            rb_arg arg;
            if (!x1 || !x2 || !mask)
                return;
            make(&seed, n, n_in, x1, x2);
            po_robust_options_init(&opt);
            info.size = sizeof info;
            opt.info = &info;
            po_ransac_fundamental(n, x1, x2, &opt, F, mask, NULL);
            quality(F, n_in, x1, x2, mask, &rms, &marked);
#ifdef PORIENT_BENCH_OPENCV
            {
                double Fcv[9], rms_cv, marked_cv;
                unsigned char *mcv = malloc(n);
                if (mcv) {
                    peer = bench_peer_magsac(n, x1, x2, Fcv, mcv);
                    quality(Fcv, n_in, x1, x2, mcv, &rms_cv, &marked_cv);
                    printf("  OpenCV USAC_MAGSAC n=%zu %2.0f%% outliers: %.3f ms, true-inlier "
                           "Sampson RMS %.4f px, %.1f%% of true inliers marked\n",
                           n, 100 * outl[b], peer * 1e-6, rms_cv, 100 * marked_cv);
                    free(mcv);
                }
            }
#endif
            printf("  porient n=%zu %2.0f%% outliers: %zu iterations, %zu LO, true-inlier "
                   "Sampson RMS %.4f px, %.1f%% of true inliers marked\n",
                   n, 100 * outl[b], info.iterations, info.local_optimizations, rms,
                   100 * marked);
            arg.n = n;
            arg.x1 = x1;
            arg.x2 = x2;
            snprintf(name, sizeof name, "ransac_fundamental n=%zu %.0f%% out", n, 100 * outl[b]);
            bench_run(name, run_f, &arg, 1, peer);
            free(x1);
            free(x2);
            free(mask);
        }
    bench_robust_high();
}
