/* Scenes and the small linear algebra shared by the tests of F (part two). */
#ifndef TEST_FIXTURES_TWO_FIXTURES_H
#define TEST_FIXTURES_TWO_FIXTURES_H

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "porient.h"
#include "testutil.h"

#define NMAX 2000

double nrm(const double *v, int n);

double dot3(const double *a, const double *b);

void skew(const double *v, double *S);

/* centre of P: the null vector by the signed 3×3 minors of the columns */
void centre(const double *P, double C[4]);

/* Hartley & Zisserman (9.1): F_hz = [e2]× P2 P1⁺, e2 = P2 C1, P1⁺ = P1ᵀ (P1 P1ᵀ)⁻¹ */
void hz_fundamental(const double *P1, const double *P2, double Fhz[9]);

typedef struct pair {
    double K1[9], R1[9], X01[3], K2[9], R2[9], X02[3], P1[12], P2[12];
    size_t n;
    double X[4 * NMAX], x1[3 * NMAX], x2[3 * NMAX];
} pair;

enum motion { GENERIC, FORWARD, SIDEWAYS };

extern pair g_pair; /* large: static, one scene at a time */

void make_pair(unsigned long long seed, enum motion mo, size_t n, double sigma,
                      int simple_K);

void true_F(double F[9]);

/* largest symmetric epipolar distance over the scene's correspondences (pixels) */
double max_epi_dist(const double F[9], size_t n, const double *x1, const double *x2);

#endif
