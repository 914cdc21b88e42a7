/*
 * porient-bench: times the public functions on seeded synthetic scenes and prints a table
 * (median and interquartile spread per call). Pin it to one core and one BLAS thread for
 * stable numbers, e.g.
 *     OPENBLAS_NUM_THREADS=1 taskset -c 1 build/tools/porient-bench
 * Speed is measured here, never in unit tests. Ratios against a peer library printed in the
 * same run mean more than absolute times on a shared machine.
 */
#define _POSIX_C_SOURCE 199309L
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "bench.h"
#include "porient.h"

#define REPS 31

static double now_ns(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec * 1e9 + (double)ts.tv_nsec;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

double bench_run(const char *name, void (*fn)(void *), void *arg, size_t batch, double ref_ns)
{
    double t[REPS], t0, total = 0;
    size_t inner = 1, i;
    int r;
    /* choose the repetition count so one sample takes about 2 ms */
    for (;;) {
        t0 = now_ns();
        for (i = 0; i < inner; i++)
            fn(arg);
        total = now_ns() - t0;
        if (total > 2e6 || inner > (1u << 24))
            break;
        inner *= 2;
    }
    for (r = 0; r < REPS; r++) {
        t0 = now_ns();
        for (i = 0; i < inner; i++)
            fn(arg);
        t[r] = (now_ns() - t0) / (double)inner / (double)batch;
    }
    qsort(t, REPS, sizeof t[0], cmp_double);
    printf("%-44s %12.1f ns  [%9.1f, %9.1f]", name, t[REPS / 2], t[REPS / 4], t[3 * REPS / 4]);
    if (ref_ns > 0)
        printf("  %6.2fx vs peer", ref_ns / t[REPS / 2]);
    printf("\n");
    return t[REPS / 2];
}

double bench_uniform(unsigned long long *state, double lo, double hi)
{
    unsigned long long z = (*state += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    z ^= z >> 31;
    return lo + (hi - lo) * ((double)(z >> 11) * (1.0 / 9007199254740992.0));
}

int main(int argc, char **argv)
{
    const char *only = argc > 1 ? argv[1] : NULL;
    printf("porient %s benchmark (median ns per operation, [quartiles])\n", po_version());
    if (!only || strcmp(only, "geometry") == 0)
        bench_geometry();
    if (!only || strcmp(only, "one_image") == 0)
        bench_one_image();
    if (!only || strcmp(only, "two_images") == 0)
        bench_two_images();
    if (!only || strcmp(only, "relative") == 0)
        bench_relative();
    if (!only || strcmp(only, "three_images") == 0)
        bench_three_images();
    if (!only || strcmp(only, "robust") == 0)
        bench_robust();
    if (!only || strcmp(only, "distortion") == 0)
        bench_distortion();
    if (!only || strcmp(only, "homography") == 0)
        bench_homography();
    if (!only || strcmp(only, "resection") == 0)
        bench_resection();
    else if (strncmp(only, "resection.", 10) == 0) /* one part: p3p, pnp or ransac */
        bench_resection_part(only + 10);
    return 0;
}
