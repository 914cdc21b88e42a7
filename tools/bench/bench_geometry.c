/* Benchmarks of EN §2 primitives. */
#include "bench.h"
#include "porient.h"

#define NB 1000

static double pts[NB * 4], lines[NB * 6], out[NB * 6];

static void join3(void *arg)
{
    size_t i;
    (void)arg;
    for (i = 0; i + 1 < NB; i++)
        po_join_points3(pts + 4 * i, pts + 4 * (i + 1), lines + 6 * i);
}

static void meet_line_plane(void *arg)
{
    size_t i;
    (void)arg;
    for (i = 0; i + 1 < NB; i++)
        po_meet_line_plane(lines + 6 * i, pts + 4 * (i + 1), out + 4 * i);
}

static void conditioning(void *arg)
{
    double T[16];
    (void)arg;
    po_conditioning3(NB, pts, T);
}

void bench_geometry(void)
{
    unsigned long long s = 42;
    size_t i;
    for (i = 0; i < NB * 4; i++)
        pts[i] = bench_uniform(&s, -1, 1);
    bench_run("po_join_points3", join3, NULL, NB - 1, 0);
    bench_run("po_meet_line_plane", meet_line_plane, NULL, NB - 1, 0);
    bench_run("po_conditioning3 (per point, n=1000)", conditioning, NULL, NB, 0);
}
