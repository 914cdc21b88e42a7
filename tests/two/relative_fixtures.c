/* Calibrated scenes shared by the tests of E, relative orientation and triangulation (part two). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "porient.h"
#include "testutil.h"
#include "relative_fixtures.h"

void mat3mul(const double *A, const double *B, double *C)
{
    int i, j, k;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++) {
            C[3 * i + j] = 0;
            for (k = 0; k < 3; k++)
                C[3 * i + j] += A[3 * i + k] * B[3 * k + j];
        }
}

void mat3t(const double *A, double *At)
{
    int i, j;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            At[3 * j + i] = A[3 * i + j];
}

void mat3vec(const double *A, const double *x, double *y)
{
    int i;
    for (i = 0; i < 3; i++)
        y[i] = A[3 * i] * x[0] + A[3 * i + 1] * x[1] + A[3 * i + 2] * x[2];
}

double dot(const double *a, const double *b, int n)
{
    double d = 0;
    int i;
    for (i = 0; i < n; i++)
        d += a[i] * b[i];
    return d;
}

double norm3(const double *v) { return sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]); }

/* E = S(T) R^T written out independently of the library */
void essential_of(const double R[9], const double T[3], double E[9])
{
    double S[9] = {0, -T[2], T[1], T[2], 0, -T[0], -T[1], T[0], 0}, Rt[9];
    mat3t(R, Rt);
    mat3mul(S, Rt, E);
}

void make_scene(pair_scene *s, int kind, unsigned long long seed)
{
    tu_rng r;
    double target[3] = {0, 0, 10}, h[3] = {3, 3, 2}, t2[3], d[3], Rt[9];
    size_t i;
    int k;
    tu_seed(&r, seed);
    tu_random_K(&r, s->K1);
    tu_random_K(&r, s->K2);
    s->C1[0] = tu_uniform(&r, -0.3, 0.3);
    s->C1[1] = tu_uniform(&r, -0.3, 0.3);
    s->C1[2] = 0;
    if (kind == GENERAL) {
        s->C1[0] -= 2.5;
        s->C2[0] = 2.5; s->C2[1] = tu_uniform(&r, -1, 1); s->C2[2] = tu_uniform(&r, -1, 1);
        tu_look_at(s->C1, target, tu_uniform(&r, -0.3, 0.3), s->R1);
        tu_look_at(s->C2, target, tu_uniform(&r, -0.3, 0.3), s->R2);
    } else if (kind == FORWARD) {
        /* the second camera 2 units further along the common viewing direction */
        for (k = 0; k < 3; k++)
            s->C2[k] = s->C1[k];
        s->C2[2] += 2.0;
        target[2] = 14;
        for (k = 0; k < 3; k++)
            t2[k] = s->C1[k] + (k == 2 ? 14 : 0);
        tu_look_at(s->C1, t2, 0.1, s->R1);
        tu_look_at(s->C2, t2, 0.12, s->R2);
        h[2] = 3;
    } else {
        /* near-pure sideways motion, (almost) parallel axes */
        for (k = 0; k < 3; k++)
            s->C2[k] = s->C1[k];
        s->C2[0] += 1.0;
        s->C2[2] += 0.001;
        for (k = 0; k < 3; k++)
            t2[k] = s->C1[k] + (k == 2 ? 10 : 0);
        tu_look_at(s->C1, t2, 0.0, s->R1);
        t2[0] += 1.0;
        t2[1] += 0.002;
        tu_look_at(s->C2, t2, 0.001, s->R2);
    }
    tu_compose(s->K1, s->R1, s->C1, s->P1);
    tu_compose(s->K2, s->R2, s->C2, s->P2);
    tu_random_points(&r, NPT, target, h, s->X);
    tu_project(s->P1, NPT, s->X, 0, NULL, s->x1);
    tu_project(s->P2, NPT, s->X, 0, NULL, s->x2);
    /* relative orientation: R = R2 R1^T, T = R1 (C2 - C1), reduced n_k = R_k (X - C_k) */
    mat3t(s->R1, Rt);
    mat3mul(s->R2, Rt, s->R);
    for (k = 0; k < 3; k++)
        d[k] = s->C2[k] - s->C1[k];
    mat3vec(s->R1, d, s->T);
    {
        double nt = norm3(s->T);
        for (k = 0; k < 3; k++)
            s->T[k] /= nt;
    }
    essential_of(s->R, s->T, s->E);
    for (i = 0; i < NPT; i++) {
        double a[3], b[3];
        for (k = 0; k < 3; k++) {
            a[k] = s->X[4 * i + k] - s->C1[k];
            b[k] = s->X[4 * i + k] - s->C2[k];
        }
        mat3vec(s->R1, a, s->n1 + 3 * i);
        mat3vec(s->R2, b, s->n2 + 3 * i);
        assert_true(s->n1[3 * i + 2] > 0 && s->n2[3 * i + 2] > 0); /* in front of both */
        {
            double w1 = s->n1[3 * i + 2], w2 = s->n2[3 * i + 2];
            for (k = 0; k < 3; k++) {
                s->n1[3 * i + k] /= w1;
                s->n2[3 * i + k] /= w2;
            }
        }
    }
}

double epi_residual(const double E[9], const double *a, const double *b)
{
    double Eb[3];
    mat3vec(E, b, Eb);
    return (a[0] * Eb[0] + a[1] * Eb[1] + a[2] * Eb[2]) / (norm3(a) * norm3(b) * sqrt(2.0));
}

double best_root_distance(const double *Es, int nsol, const double *Etrue, int *which)
{
    double best = 10;
    int k;
    for (k = 0; k < nsol; k++) {
        double d = tu_scale_free_dist(Es + 9 * k, Etrue, 9);
        if (d < best) {
            best = d;
            if (which)
                *which = k;
        }
    }
    return best;
}
