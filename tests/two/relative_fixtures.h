/* Calibrated scenes shared by the tests of E, relative orientation and triangulation (part two). */
#ifndef TEST_FIXTURES_RELATIVE_FIXTURES_H
#define TEST_FIXTURES_RELATIVE_FIXTURES_H

#include <stdlib.h>
#include <string.h>

#include "porient.h"
#include "testutil.h"

#define NPT 40

typedef struct pair_scene {
    double K1[9], K2[9], R1[9], R2[9], C1[3], C2[3];
    double P1[12], P2[12];     /* pixel cameras */
    double R[9], T[3], E[9];   /* relative orientation, unit T, E = S(T) R^T */
    double X[4 * NPT];         /* object points */
    double x1[3 * NPT], x2[3 * NPT];  /* pixels */
    double n1[3 * NPT], n2[3 * NPT];  /* reduced, third coordinate 1 */
} pair_scene;

enum { GENERAL, FORWARD, SIDEWAYS };

void mat3mul(const double *A, const double *B, double *C);

void mat3t(const double *A, double *At);

void mat3vec(const double *A, const double *x, double *y);

double dot(const double *a, const double *b, int n);

double norm3(const double *v);

/* E = S(T) R^T written out independently of the library */
void essential_of(const double R[9], const double T[3], double E[9]);

void make_scene(pair_scene *s, int kind, unsigned long long seed);

double epi_residual(const double E[9], const double *a, const double *b);

double best_root_distance(const double *Es, int nsol, const double *Etrue, int *which);

#endif
