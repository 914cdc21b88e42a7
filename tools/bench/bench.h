/* The benchmark program: median and spread of repeated timings per call. */
#ifndef PORIENT_BENCH_H
#define PORIENT_BENCH_H

#include <stddef.h>

/* Time fn(arg) (one call = `batch` operations), print one table row:
 * name, median ns per operation, interquartile spread, and a ratio to `ref_ns` when > 0.
 * Returns the median ns per operation. */
double bench_run(const char *name, void (*fn)(void *), void *arg, size_t batch, double ref_ns);

/* seeded uniform random numbers for the scenes */
double bench_uniform(unsigned long long *state, double lo, double hi);

/* one function per part of the library, registered in bench.c */
void bench_geometry(void);
void bench_one_image(void);
void bench_two_images(void);
void bench_relative(void);
void bench_three_images(void);
void bench_robust(void);
void bench_distortion(void);
void bench_homography(void); /* bench_homography.c */
void bench_resection(void);
void bench_resection_part(const char *part); /* "p3p", "pnp" or "ransac" alone */

#endif
