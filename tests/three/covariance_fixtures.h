/* The scenes and numerical helpers shared by the covariance tests of part three. */
#ifndef TEST_THREE_COVARIANCE_FIXTURES_H
#define TEST_THREE_COVARIANCE_FIXTURES_H

#include <stddef.h>

#include "porient.h"
#include "testutil.h"

#define SIG 0.5

typedef struct scene {
    double P[3][12];
} scene;

void make_scene_k(tu_rng *r, double base, int pixels, scene *s);

void make_scene(tu_rng *r, double base, scene *s);

void conditioning_jacobian(size_t n, const double *const x[3], const double T[27],
                           double J[729]);

void points(tu_rng *r, size_t n, double *X);

void unit_aligned(double *T, const double *ref);

double mahalanobis(int n, const double *C, const double *d, int rank);

double max_abs(const double *v, int n);

void propagate(int m, int n, const double *J, const double *S, double *C);

#endif
