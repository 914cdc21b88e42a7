/* Scenes shared by the tests of part one (random cameras and points). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "linalg.h"
#include "one_image_internal.h"
#include "porient.h"
#include "testutil.h"
#include "one_fixtures.h"

double gX[4 * MAXN], gx[3 * MAXN];

/* a random camera looking at the unit box around the origin from distance 4..8 */
void random_camera(tu_rng *r, double K[9], double R[9], double X0[3], double P[12])
{
    double target[3] = {0, 0, 0}, dir[3], n = 0, dist = tu_uniform(r, 4, 8);
    int k;
    for (k = 0; k < 3; k++) {
        dir[k] = tu_gauss(r);
        n += dir[k] * dir[k];
    }
    n = sqrt(n);
    for (k = 0; k < 3; k++) {
        X0[k] = dist * dir[k] / n;
        target[k] = tu_uniform(r, -0.2, 0.2);
    }
    tu_random_K(r, K);
    tu_look_at(X0, target, tu_uniform(r, -3, 3), R);
    tu_compose(K, R, X0, P);
}

void scene(tu_rng *r, size_t n, double P[12], double sigma)
{
    double K[9], R[9], X0[3], c[3] = {0, 0, 0}, h[3] = {1, 1, 1};
    random_camera(r, K, R, X0, P);
    tu_random_points(r, n, c, h, gX);
    tu_project(P, n, gX, sigma, r, gx);
}
