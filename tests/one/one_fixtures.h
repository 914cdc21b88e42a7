/* Scenes shared by the tests of part one (random cameras and points). */
#ifndef TEST_FIXTURES_ONE_FIXTURES_H
#define TEST_FIXTURES_ONE_FIXTURES_H

#include <stdlib.h>
#include <string.h>

#include "linalg.h"
#include "one_image_internal.h"
#include "porient.h"
#include "testutil.h"

#define MAXN 10000

extern double gX[4 * MAXN], gx[3 * MAXN];

/* a random camera looking at the unit box around the origin from distance 4..8 */
void random_camera(tu_rng *r, double K[9], double R[9], double X0[3], double P[12]);

void scene(tu_rng *r, size_t n, double P[12], double sigma);

#endif
