/* Scenes and the small linear algebra shared by the tests of F (part two). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "porient.h"
#include "testutil.h"
#include "two_fixtures.h"

double nrm(const double *v, int n)
{
    double s = 0;
    int i;
    for (i = 0; i < n; i++)
        s += v[i] * v[i];
    return sqrt(s);
}

double dot3(const double *a, const double *b)
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

void skew(const double *v, double *S)
{
    S[0] = 0; S[1] = -v[2]; S[2] = v[1];
    S[3] = v[2]; S[4] = 0; S[5] = -v[0];
    S[6] = -v[1]; S[7] = v[0]; S[8] = 0;
}

/* centre of P: the null vector by the signed 3×3 minors of the columns */
void centre(const double *P, double C[4])
{
    int k, i, j;
    for (k = 0; k < 4; k++) {
        double M[9];
        for (i = 0; i < 3; i++) {
            int c = 0;
            for (j = 0; j < 4; j++)
                if (j != k)
                    M[3 * i + c++] = P[4 * i + j];
        }
        C[k] = ((k % 2) ? -1.0 : 1.0) * tu_det3(M);
    }
}

/* Hartley & Zisserman (9.1): F_hz = [e2]× P2 P1⁺, e2 = P2 C1, P1⁺ = P1ᵀ (P1 P1ᵀ)⁻¹ */
void hz_fundamental(const double *P1, const double *P2, double Fhz[9])
{
    double C1[4], e2[3], S[9], PPt[9], PPti[9], Pp[12], P2Pp[9];
    int i, j, k;
    centre(P1, C1);
    for (i = 0; i < 3; i++)
        e2[i] = P2[4 * i] * C1[0] + P2[4 * i + 1] * C1[1] + P2[4 * i + 2] * C1[2] +
                P2[4 * i + 3] * C1[3];
    skew(e2, S);
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++) {
            PPt[3 * i + j] = 0;
            for (k = 0; k < 4; k++)
                PPt[3 * i + j] += P1[4 * i + k] * P1[4 * j + k];
        }
    tu_inv3(PPt, PPti);
    for (i = 0; i < 4; i++) /* Pp (4×3) = P1ᵀ PPti */
        for (j = 0; j < 3; j++) {
            Pp[3 * i + j] = 0;
            for (k = 0; k < 3; k++)
                Pp[3 * i + j] += P1[4 * k + i] * PPti[3 * k + j];
        }
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++) {
            P2Pp[3 * i + j] = 0;
            for (k = 0; k < 4; k++)
                P2Pp[3 * i + j] += P2[4 * i + k] * Pp[3 * k + j];
        }
    tu_mat3_mul(S, P2Pp, Fhz);
}

pair g_pair; /* large: static, one scene at a time */

void make_pair(unsigned long long seed, enum motion mo, size_t n, double sigma,
                      int simple_K)
{
    tu_rng r;
    double c[3] = {0, 0, 0}, h[3] = {1, 1, 1}, t1[3] = {0, 0, 0}, t2[3] = {0, 0, 0};
    tu_seed(&r, seed);
    g_pair.n = n;
    tu_random_K(&r, g_pair.K1);
    tu_random_K(&r, g_pair.K2);
    if (simple_K) { /* zero skew, unit aspect: the model of Bougnoux's formula */
        g_pair.K1[1] = 0;
        g_pair.K1[4] = g_pair.K1[0];
        g_pair.K2[1] = 0;
        g_pair.K2[4] = g_pair.K2[0];
    }
    if (mo == GENERIC) {
        double a = tu_uniform(&r, 0, 6.283), b = a + tu_uniform(&r, 0.3, 0.9);
        g_pair.X01[0] = 6 * cos(a); g_pair.X01[1] = 6 * sin(a); g_pair.X01[2] = tu_uniform(&r, -1, 2);
        g_pair.X02[0] = 6 * cos(b); g_pair.X02[1] = 6 * sin(b); g_pair.X02[2] = tu_uniform(&r, -1, 2);
        t1[0] = tu_uniform(&r, -0.3, 0.3);
        t2[1] = tu_uniform(&r, -0.3, 0.3);
    } else if (mo == FORWARD) { /* camera 2 moved along camera 1's axis: epipoles central */
        g_pair.X01[0] = 0.05; g_pair.X01[1] = 0; g_pair.X01[2] = -6;
        g_pair.X02[0] = 0.05; g_pair.X02[1] = 0.02; g_pair.X02[2] = -4.5;
        t1[0] = t1[1] = 0.0;
        t2[0] = 0.1;
    } else { /* nearly pure sideways motion, nearly parallel axes: epipoles far away */
        g_pair.X01[0] = -0.4; g_pair.X01[1] = 0; g_pair.X01[2] = -6;
        g_pair.X02[0] = 0.4; g_pair.X02[1] = 0.01; g_pair.X02[2] = -6;
        t1[0] = -0.4;
        t2[0] = 0.4;
        t2[1] = 0.02;
        t2[2] = 0.0;
        t1[2] = 0.0;
    }
    tu_look_at(g_pair.X01, t1, tu_uniform(&r, -0.2, 0.2), g_pair.R1);
    tu_look_at(g_pair.X02, t2, tu_uniform(&r, -0.2, 0.2), g_pair.R2);
    tu_compose(g_pair.K1, g_pair.R1, g_pair.X01, g_pair.P1);
    tu_compose(g_pair.K2, g_pair.R2, g_pair.X02, g_pair.P2);
    tu_random_points(&r, n, c, h, g_pair.X);
    tu_project(g_pair.P1, n, g_pair.X, sigma, &r, g_pair.x1);
    tu_project(g_pair.P2, n, g_pair.X, sigma, &r, g_pair.x2);
}

void true_F(double F[9])
{
    double Fhz[9];
    hz_fundamental(g_pair.P1, g_pair.P2, Fhz);
    tu_mat3_transpose(Fhz, F);
}

/* largest symmetric epipolar distance over the scene's correspondences (pixels) */
double max_epi_dist(const double F[9], size_t n, const double *x1, const double *x2)
{
    double m = 0, d;
    size_t i;
    for (i = 0; i < n; i++) {
        assert_int_equal(po_symmetric_epipolar_distance(F, x1 + 3 * i, x2 + 3 * i, &d), PO_OK);
        if (d > m)
            m = d;
    }
    return m;
}
