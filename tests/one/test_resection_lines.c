/*
 * Tests of the resection from lines and points (resection.h: po_resection_p3l,
 * po_resection_lines; src/one/resection_lines.c): exact scenes to 1e-10 (three lines, 4 and
 * 10 lines, the mixed minimal and overdetermined cases), noisy scenes against an
 * independent Gauss–Newton from the true pose (numeric derivatives, the documented cost
 * written out here), the degenerate configurations and bad input.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "testutil.h"
#include "porient.h"

#define MAXL 64

typedef struct pscene {
    double K[9], R[9], X0[3], P[12];
    size_t nl, nx;
    double L[6 * MAXL], l[3 * MAXL], X[4 * MAXL], x[3 * MAXL];
} pscene;

/* a camera point in view at depth 4..10, in world coordinates */
static void view_point(tu_rng *r, const pscene *s, double W[3])
{
    double Xc[3], Rt[9], z = tu_uniform(r, 4, 10);
    int k;
    Xc[0] = z * tu_uniform(r, -0.35, 0.35);
    Xc[1] = z * tu_uniform(r, -0.25, 0.25);
    Xc[2] = z;
    tu_mat3_transpose(s->R, Rt);
    tu_mat3_vec(Rt, Xc, W);
    for (k = 0; k < 3; k++)
        W[k] += s->X0[k];
}

static void project(const double P[12], const double *X, double *x)
{
    int i;
    for (i = 0; i < 3; i++)
        x[i] = P[4 * i] * X[0] + P[4 * i + 1] * X[1] + P[4 * i + 2] * X[2] + P[4 * i + 3] * X[3];
}

static void cross(const double a[3], const double b[3], double c[3])
{
    c[0] = a[1] * b[2] - a[2] * b[1];
    c[1] = a[2] * b[0] - a[0] * b[2];
    c[2] = a[0] * b[1] - a[1] * b[0];
}

/* nl lines (two points in view each; the image line through their images, each image
 * point moved by sigma pixels) and nx points (sigma pixels) */
static void make_scene(tu_rng *r, size_t nl, size_t nx, double sigma, pscene *s)
{
    size_t i;
    int k;
    tu_random_K(r, s->K);
    tu_random_rotation(r, s->R);
    for (k = 0; k < 3; k++)
        s->X0[k] = tu_uniform(r, -5, 5);
    tu_compose(s->K, s->R, s->X0, s->P);
    s->nl = nl;
    s->nx = nx;
    for (i = 0; i < nl; i++) {
        double Y[4], Z[4], y[3], z[3];
        view_point(r, s, Y);
        view_point(r, s, Z);
        Y[3] = Z[3] = 1.0;
        /* L = Y ∧ Z = (Z − Y ; Y × Z), DESIGN.md */
        for (k = 0; k < 3; k++)
            s->L[6 * i + k] = Z[k] - Y[k];
        cross(Y, Z, s->L + 6 * i + 3);
        project(s->P, Y, y);
        project(s->P, Z, z);
        for (k = 0; k < 2; k++) {
            y[k] = y[k] / y[2] + sigma * tu_gauss(r);
            z[k] = z[k] / z[2] + sigma * tu_gauss(r);
        }
        y[2] = z[2] = 1.0;
        cross(y, z, s->l + 3 * i);
    }
    for (i = 0; i < nx; i++) {
        double *X = s->X + 4 * i, *x = s->x + 3 * i;
        view_point(r, s, X);
        X[3] = 1.0;
        project(s->P, X, x);
        x[0] = x[0] / x[2] + sigma * tu_gauss(r);
        x[1] = x[1] / x[2] + sigma * tu_gauss(r);
        x[2] = 1.0;
    }
}

/* the error of the pose relative to the truth: max |ΔR|, |ΔX0| / |X0 − scene| ~ 1 */
static double pose_err(const pscene *s, const double R[9], const double X0[3])
{
    return fmax(tu_rot_dist(R, s->R), tu_vec_dist(X0, s->X0) / 7.0);
}

/* ---- the documented cost, written out independently ---- */

static double cost_of(const pscene *s, const double R[9], const double X0[3])
{
    double c = 0.0, P[12], f = sqrt(s->K[0] * s->K[4] / (s->K[8] * s->K[8]));
    size_t i;
    int k;
    tu_compose(s->K, R, X0, P);
    for (i = 0; i < s->nx; i++) {
        double u[3];
        project(P, s->X + 4 * i, u);
        c += pow(u[0] / u[2] - s->x[3 * i] / s->x[3 * i + 2], 2) +
             pow(u[1] / u[2] - s->x[3 * i + 1] / s->x[3 * i + 2], 2);
    }
    for (i = 0; i < s->nl; i++) {
        /* the plane through X0 and L: normal (Y − X0) × (Z − X0) for two points of L; the
         * observed plane Pᵀ l, its normal Rᵀ Kᵀ l in the world */
        const double *L = s->L + 6 * i, *l = s->l + 3 * i;
        double Y[3], Z[3], a[3], b[3], nA[3], nB[3], Kt[9], t[3], Rt[9], h, cr[3], dd[3];
        /* a point of L: d × m / |d|² */
        cross(L, L + 3, Y);
        h = L[0] * L[0] + L[1] * L[1] + L[2] * L[2];
        for (k = 0; k < 3; k++) {
            Y[k] /= h;
            Z[k] = Y[k] + L[k];
            a[k] = Y[k] - X0[k];
            b[k] = Z[k] - X0[k];
        }
        cross(a, b, nA);
        tu_mat3_transpose(s->K, Kt);
        tu_mat3_vec(Kt, l, t);
        tu_mat3_transpose(R, Rt);
        tu_mat3_vec(Rt, t, nB);
        cross(nA, nB, cr);
        for (k = 0; k < 3; k++)
            dd[k] = cr[k];
        h = (dd[0] * dd[0] + dd[1] * dd[1] + dd[2] * dd[2]) /
            ((nA[0] * nA[0] + nA[1] * nA[1] + nA[2] * nA[2]) *
             (nB[0] * nB[0] + nB[1] * nB[1] + nB[2] * nB[2]));
        c += f * f * h; /* c² sin² θ */
    }
    return c;
}

/* R ← exp(S(w)) R by Rodrigues (written here, not the library's) */
static void rot_update(const double w[3], const double R[9], double Rn[9])
{
    double t = sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]), S[9] = {0, -w[2], w[1], w[2], 0,
                                                                         -w[0], -w[1], w[0], 0},
           S2[9], E[9], a, b;
    int k;
    a = t > 1e-12 ? sin(t) / t : 1.0;
    b = t > 1e-12 ? (1 - cos(t)) / (t * t) : 0.5;
    tu_mat3_mul(S, S, S2);
    for (k = 0; k < 9; k++)
        E[k] = (k % 4 == 0 ? 1.0 : 0.0) + a * S[k] + b * S2[k];
    tu_mat3_mul(E, R, Rn);
}

/* the residual vector of cost_of, for the numeric Jacobian: points (2 each), lines (1) */
static size_t residuals(const pscene *s, const double R[9], const double X0[3], double *r)
{
    size_t i, m = 0;
    double P[12];
    tu_compose(s->K, R, X0, P);
    for (i = 0; i < s->nx; i++) {
        double u[3];
        project(P, s->X + 4 * i, u);
        r[m++] = u[0] / u[2] - s->x[3 * i] / s->x[3 * i + 2];
        r[m++] = u[1] / u[2] - s->x[3 * i + 1] / s->x[3 * i + 2];
    }
    for (i = 0; i < s->nl; i++) {
        pscene one = *s;
        one.nx = 0;
        one.nl = 1;
        memcpy(one.L, s->L + 6 * i, sizeof(double) * 6);
        memcpy(one.l, s->l + 3 * i, sizeof(double) * 3);
        r[m++] = sqrt(cost_of(&one, R, X0));
    }
    return m;
}

/* Gauss–Newton with Levenberg damping and central differences from (R, X0), in place */
static void brute_refine(const pscene *s, double R[9], double X0[3])
{
    double r0[2 * MAXL + MAXL], J[6][3 * MAXL], c = cost_of(s, R, X0), lam = 1e-3;
    int it, a, b;
    for (it = 0; it < 60; it++) {
        double N[36] = {0}, g[6] = {0}, Rn[9], Xn[3], dlt[6], A[36];
        size_t m = residuals(s, R, X0, r0), i;
        for (a = 0; a < 6; a++) {
            double w[3] = {0, 0, 0}, Rp[9], Xp[3], rp[3 * MAXL], rm[3 * MAXL], h = 1e-6;
            memcpy(Xp, X0, sizeof Xp);
            if (a < 3)
                w[a] = h;
            else
                Xp[a - 3] += h;
            rot_update(w, R, Rp);
            residuals(s, Rp, Xp, rp);
            memcpy(Xp, X0, sizeof Xp);
            if (a < 3)
                w[a] = -h;
            else
                Xp[a - 3] -= h;
            rot_update(w, R, Rp);
            residuals(s, Rp, Xp, rm);
            for (i = 0; i < m; i++)
                J[a][i] = (rp[i] - rm[i]) / (2 * h);
        }
        for (a = 0; a < 6; a++)
            for (i = 0; i < m; i++) {
                g[a] -= J[a][i] * r0[i];
                for (b = 0; b < 6; b++)
                    N[6 * a + b] += J[a][i] * J[b][i];
            }
        for (;;) {
            double Ab[42];
            int k, p;
            memcpy(A, N, sizeof A);
            for (a = 0; a < 6; a++)
                A[7 * a] *= 1 + lam;
            for (a = 0; a < 6; a++) {
                for (b = 0; b < 6; b++)
                    Ab[7 * a + b] = A[6 * a + b];
                Ab[7 * a + 6] = g[a];
            }
            for (k = 0; k < 6; k++) { /* Gaussian elimination with partial pivoting */
                int piv = k;
                for (p = k + 1; p < 6; p++)
                    if (fabs(Ab[7 * p + k]) > fabs(Ab[7 * piv + k]))
                        piv = p;
                for (b = 0; b < 7; b++) {
                    double t = Ab[7 * k + b];
                    Ab[7 * k + b] = Ab[7 * piv + b];
                    Ab[7 * piv + b] = t;
                }
                for (p = k + 1; p < 6; p++) {
                    double f = Ab[7 * p + k] / Ab[7 * k + k];
                    for (b = k; b < 7; b++)
                        Ab[7 * p + b] -= f * Ab[7 * k + b];
                }
            }
            for (k = 5; k >= 0; k--) {
                double t = Ab[7 * k + 6];
                for (b = k + 1; b < 6; b++)
                    t -= Ab[7 * k + b] * dlt[b];
                dlt[k] = t / Ab[7 * k + k];
            }
            rot_update(dlt, R, Rn);
            for (a = 0; a < 3; a++)
                Xn[a] = X0[a] + dlt[3 + a];
            if (cost_of(s, Rn, Xn) < c) {
                c = cost_of(s, Rn, Xn);
                memcpy(R, Rn, sizeof Rn);
                memcpy(X0, Xn, sizeof Xn);
                lam = fmax(lam / 10, 1e-12);
                break;
            }
            lam *= 10;
            if (lam > 1e8)
                return;
        }
    }
}

/* ---- P3L ---- */

/* the reduced lines Kᵀ l */
static void reduced_lines(const double K[9], const double *l, double *n, size_t m)
{
    double Kt[9];
    size_t i;
    tu_mat3_transpose(K, Kt);
    for (i = 0; i < m; i++)
        tu_mat3_vec(Kt, l + 3 * i, n + 3 * i);
}

static void test_p3l_exact(void **state)
{
    tu_rng r;
    int t, worst_found = 1;
    double worst = 0.0, errs[300];
    (void)state;
    tu_seed(&r, 151);
    for (t = 0; t < 300; t++) {
        pscene s;
        double n[9], R[72], X0[24], best = HUGE_VAL;
        int nsol = -1, k, i;
        make_scene(&r, 3, 0, 0.0, &s);
        reduced_lines(s.K, s.l, n, 3);
        assert_int_equal(po_resection_p3l(n, s.L, R, X0, &nsol), PO_OK);
        assert_true(nsol >= 1 && nsol <= 8);
        for (k = 0; k < nsol; k++) {
            /* every solution is exact: the direction and plane constraints vanish */
            for (i = 0; i < 3; i++) {
                double Rd[3], q[3], Rq[3], p[3], h;
                const double *L = s.L + 6 * i;
                int j;
                tu_mat3_vec(R + 9 * k, L, Rd);
                cross(L, L + 3, p);
                h = L[0] * L[0] + L[1] * L[1] + L[2] * L[2];
                for (j = 0; j < 3; j++)
                    q[j] = p[j] / h - X0[3 * k + j];
                tu_mat3_vec(R + 9 * k, q, Rq);
                h = sqrt(n[3 * i] * n[3 * i] + n[3 * i + 1] * n[3 * i + 1] +
                         n[3 * i + 2] * n[3 * i + 2]);
                assert_true(fabs(n[3 * i] * Rd[0] + n[3 * i + 1] * Rd[1] + n[3 * i + 2] * Rd[2]) /
                                (h * sqrt(L[0] * L[0] + L[1] * L[1] + L[2] * L[2])) <
                            1e-8);
                assert_true(fabs(n[3 * i] * Rq[0] + n[3 * i + 1] * Rq[1] + n[3 * i + 2] * Rq[2]) /
                                (h * tu_vec_dist(q, (double[3]){0, 0, 0}) + 1e-300) <
                            1e-8);
            }
            best = fmin(best, pose_err(&s, R + 9 * k, X0 + 3 * k));
        }
        errs[t] = best;
        worst = fmax(worst, best);
        if (!(best < 1e-6))
            worst_found = 0;
    }
    {
        int a, b;
        for (a = 1; a < 300; a++) /* median */
            for (b = a; b > 0 && errs[b - 1] > errs[b]; b--) {
                double tmp = errs[b];
                errs[b] = errs[b - 1];
                errs[b - 1] = tmp;
            }
        printf("p3l: median error of the true solution %.2e, worst %.2e (300 scenes)\n",
               errs[150], worst);
        assert_true(errs[150] < 1e-10);
        assert_true(errs[285] < 1e-8);
    }
    assert_true(worst_found);
}

static void test_p3l_bad_input(void **state)
{
    tu_rng r;
    pscene s;
    double n[9], L[18], R[72], X0[24], R0[72];
    int nsol = 77;
    (void)state;
    tu_seed(&r, 152);
    make_scene(&r, 3, 0, 0.0, &s);
    reduced_lines(s.K, s.l, n, 3);
    for (int k = 0; k < 72; k++)
        R0[k] = R[k] = 5.0;
    assert_int_equal(po_resection_p3l(NULL, s.L, R, X0, &nsol), PO_EINVAL);
    assert_int_equal(po_resection_p3l(n, NULL, R, X0, &nsol), PO_EINVAL);
    assert_int_equal(po_resection_p3l(n, s.L, NULL, X0, &nsol), PO_EINVAL);
    assert_int_equal(po_resection_p3l(n, s.L, R, NULL, &nsol), PO_EINVAL);
    assert_int_equal(po_resection_p3l(n, s.L, R, X0, NULL), PO_EINVAL);
    memcpy(L, s.L, sizeof L);
    L[4] = NAN;
    assert_int_equal(po_resection_p3l(n, L, R, X0, &nsol), PO_ENONFINITE);
    n[2] = INFINITY;
    assert_int_equal(po_resection_p3l(n, s.L, R, X0, &nsol), PO_ENONFINITE);
    reduced_lines(s.K, s.l, n, 3);
    /* a line at infinity, a line off the Plücker condition */
    memcpy(L, s.L, sizeof L);
    L[6] = L[7] = L[8] = 0.0;
    assert_int_equal(po_resection_p3l(n, L, R, X0, &nsol), PO_EDEGENERATE);
    memcpy(L, s.L, sizeof L);
    L[3] += 0.5;
    assert_int_equal(po_resection_p3l(n, L, R, X0, &nsol), PO_EDEGENERATE);
    /* three parallel lines: the directions all alike */
    {
        pscene q = s;
        double P[12];
        int i, k;
        tu_compose(q.K, q.R, q.X0, P);
        for (i = 1; i < 3; i++) {
            double Y[4], Z[4], y[3], z[3];
            cross(q.L, q.L + 3, Y);
            for (k = 0; k < 3; k++)
                Y[k] = Y[k] / (q.L[0] * q.L[0] + q.L[1] * q.L[1] + q.L[2] * q.L[2]) +
                       (i == 1 ? 0.7 : -0.4) * (k == 0 ? 1 : 0.3);
            for (k = 0; k < 3; k++)
                Z[k] = Y[k] + q.L[k];
            Y[3] = Z[3] = 1;
            for (k = 0; k < 3; k++)
                q.L[6 * i + k] = q.L[k];
            cross(Y, Z, q.L + 6 * i + 3);
            project(P, Y, y);
            project(P, Z, z);
            cross(y, z, q.l + 3 * i);
        }
        reduced_lines(q.K, q.l, n, 3);
        assert_int_equal(po_resection_p3l(n, q.L, R, X0, &nsol), PO_EDEGENERATE);
    }
    /* three lines through one point: X0 is free along its ray */
    {
        pscene q = s;
        double P[12], Q[4], qq[3];
        int i, k;
        tu_compose(q.K, q.R, q.X0, P);
        view_point(&r, &q, Q);
        Q[3] = 1;
        project(P, Q, qq);
        for (i = 0; i < 3; i++) {
            double Z[4], z[3];
            view_point(&r, &q, Z);
            Z[3] = 1;
            for (k = 0; k < 3; k++)
                q.L[6 * i + k] = Z[k] - Q[k];
            cross(Q, Z, q.L + 6 * i + 3);
            project(P, Z, z);
            cross(qq, z, q.l + 3 * i);
        }
        reduced_lines(q.K, q.l, n, 3);
        assert_int_equal(po_resection_p3l(n, q.L, R, X0, &nsol), PO_EDEGENERATE);
    }
    assert_int_equal(nsol, 77);
    assert_memory_equal(R, R0, sizeof R);
}

/* ---- PnL ---- */

static void check_exact(size_t nl, size_t nx, int unique, double *worst)
{
    tu_rng r;
    int t;
    tu_seed(&r, 1000 + 10 * nl + nx);
    for (t = 0; t < 40; t++) {
        pscene s;
        double R[9], X0[3];
        make_scene(&r, nl, nx, 0.0, &s);
        assert_int_equal(po_resection_lines(nl, s.l, s.L, nx, nx ? s.x : NULL, nx ? s.X : NULL,
                                            s.K, R, X0),
                         PO_OK);
        /* the cost at the result is zero to rounding (pixels²) */
        assert_true(cost_of(&s, R, X0) < 1e-14);
        if (unique) {
            *worst = fmax(*worst, pose_err(&s, R, X0));
        }
    }
}

static void test_lines_exact(void **state)
{
    double w4 = 0, w10 = 0, wm = 0, w3 = 0;
    (void)state;
    check_exact(3, 0, 0, &w3);
    check_exact(4, 0, 1, &w4);
    check_exact(10, 0, 1, &w10);
    check_exact(2, 2, 1, &wm);
    check_exact(5, 5, 1, &wm);
    check_exact(1, 3, 1, &wm);
    check_exact(3, 1, 1, &wm);
    /* the minimal mixed cases: an exact solution, not necessarily the true one */
    check_exact(2, 1, 0, &w3);
    check_exact(1, 2, 0, &w3);
    check_exact(0, 3, 0, &w3);
    printf("pnl exact: worst pose error 4 lines %.2e, 10 lines %.2e, mixed %.2e\n", w4, w10, wm);
    assert_true(w4 < 1e-10);
    assert_true(w10 < 1e-10);
    assert_true(wm < 1e-10);
}

static void test_lines_noisy(void **state)
{
    static const size_t cfg[][2] = {{4, 0}, {10, 0}, {30, 0}, {2, 2}, {5, 5}, {10, 10}, {3, 1}};
    tu_rng r;
    size_t c;
    (void)state;
    tu_seed(&r, 153);
    for (c = 0; c < sizeof cfg / sizeof cfg[0]; c++) {
        double err = 0.0, worst_ratio = 0.0;
        int t;
        for (t = 0; t < 20; t++) {
            pscene s;
            double R[9], X0[3], Rb[9], Xb[3], cf, cb;
            make_scene(&r, cfg[c][0], cfg[c][1], 0.5, &s);
            assert_int_equal(po_resection_lines(s.nl, s.l, s.L, s.nx, s.x, s.X, s.K, R, X0),
                             PO_OK);
            memcpy(Rb, s.R, sizeof Rb);
            memcpy(Xb, s.X0, sizeof Xb);
            brute_refine(&s, Rb, Xb);
            cf = cost_of(&s, R, X0);
            cb = cost_of(&s, Rb, Xb);
            /* never above the minimum reached from the truth */
            assert_true(cf <= cb * (1 + 1e-6) + 1e-12);
            worst_ratio = fmax(worst_ratio, cf / cb);
            err += pose_err(&s, R, X0) / 20.0;
        }
        printf("pnl noisy 0.5 px: %zu lines + %zu points: mean pose error %.2e, worst cost / "
               "cost from the truth %.9f\n",
               cfg[c][0], cfg[c][1], err, worst_ratio);
    }
}

static void test_lines_degenerate(void **state)
{
    tu_rng r;
    pscene s;
    double R[9] = {7}, X0[3] = {7, 7, 7}, P[12];
    size_t i;
    int k;
    (void)state;
    tu_seed(&r, 154);
    /* six lines through one point Q (in view): the distance to Q is free */
    make_scene(&r, 6, 0, 0.0, &s);
    tu_compose(s.K, s.R, s.X0, P);
    {
        double Q[4], q[3];
        view_point(&r, &s, Q);
        Q[3] = 1;
        project(P, Q, q);
        for (i = 0; i < 6; i++) {
            double Z[4], z[3];
            view_point(&r, &s, Z);
            Z[3] = 1;
            for (k = 0; k < 3; k++)
                s.L[6 * i + k] = Z[k] - Q[k];
            cross(Q, Z, s.L + 6 * i + 3);
            project(P, Z, z);
            cross(q, z, s.l + 3 * i);
        }
        assert_int_equal(po_resection_lines(6, s.l, s.L, 0, NULL, NULL, s.K, R, X0),
                         PO_EDEGENERATE);
    }
    /* six parallel lines */
    make_scene(&r, 6, 0, 0.0, &s);
    tu_compose(s.K, s.R, s.X0, P);
    for (i = 1; i < 6; i++) {
        double Y[4], Z[4], y[3], z[3];
        view_point(&r, &s, Y);
        Y[3] = Z[3] = 1;
        for (k = 0; k < 3; k++) {
            Z[k] = Y[k] + s.L[k];
            s.L[6 * i + k] = s.L[k];
        }
        cross(Y, Z, s.L + 6 * i + 3);
        project(P, Y, y);
        project(P, Z, z);
        cross(y, z, s.l + 3 * i);
    }
    assert_int_equal(po_resection_lines(6, s.l, s.L, 0, NULL, NULL, s.K, R, X0), PO_EDEGENERATE);
    assert_true(R[0] == 7 && X0[0] == 7 && X0[2] == 7);
}

static void test_lines_bad_input(void **state)
{
    tu_rng r;
    pscene s;
    double R[9] = {7}, X0[3] = {7, 7, 7}, L[6 * 4], l[12], K[9];
    (void)state;
    tu_seed(&r, 155);
    make_scene(&r, 4, 2, 0.0, &s);
    assert_int_equal(po_resection_lines(4, NULL, s.L, 0, NULL, NULL, s.K, R, X0), PO_EINVAL);
    assert_int_equal(po_resection_lines(4, s.l, NULL, 0, NULL, NULL, s.K, R, X0), PO_EINVAL);
    assert_int_equal(po_resection_lines(4, s.l, s.L, 0, NULL, NULL, NULL, R, X0), PO_EINVAL);
    assert_int_equal(po_resection_lines(4, s.l, s.L, 0, NULL, NULL, s.K, NULL, X0), PO_EINVAL);
    assert_int_equal(po_resection_lines(4, s.l, s.L, 0, NULL, NULL, s.K, R, NULL), PO_EINVAL);
    assert_int_equal(po_resection_lines(4, s.l, s.L, 2, NULL, s.X, s.K, R, X0), PO_EINVAL);
    assert_int_equal(po_resection_lines(4, s.l, s.L, 2, s.x, NULL, s.K, R, X0), PO_EINVAL);
    assert_int_equal(po_resection_lines(2, s.l, s.L, 0, NULL, NULL, s.K, R, X0), PO_ETOOFEW);
    assert_int_equal(po_resection_lines(1, s.l, s.L, 1, s.x, s.X, s.K, R, X0), PO_ETOOFEW);
    assert_int_equal(po_resection_lines(0, s.l, s.L, 2, s.x, s.X, s.K, R, X0), PO_ETOOFEW);
    memcpy(L, s.L, sizeof L);
    L[10] = NAN;
    assert_int_equal(po_resection_lines(4, s.l, L, 0, NULL, NULL, s.K, R, X0), PO_ENONFINITE);
    memcpy(l, s.l, sizeof l);
    l[4] = INFINITY;
    assert_int_equal(po_resection_lines(4, l, s.L, 0, NULL, NULL, s.K, R, X0), PO_ENONFINITE);
    {
        double x[6];
        memcpy(x, s.x, sizeof x);
        x[1] = NAN;
        assert_int_equal(po_resection_lines(4, s.l, s.L, 2, x, s.X, s.K, R, X0), PO_ENONFINITE);
        memcpy(x, s.x, sizeof x);
        x[2] = 0.0; /* an image point at infinity */
        assert_int_equal(po_resection_lines(4, s.l, s.L, 2, x, s.X, s.K, R, X0), PO_EDEGENERATE);
    }
    memcpy(K, s.K, sizeof K);
    K[8] = NAN;
    assert_int_equal(po_resection_lines(4, s.l, s.L, 0, NULL, NULL, K, R, X0), PO_ENONFINITE);
    K[8] = 0.0;
    assert_int_equal(po_resection_lines(4, s.l, s.L, 0, NULL, NULL, K, R, X0), PO_EDEGENERATE);
    memcpy(L, s.L, sizeof L);
    L[6] = L[7] = L[8] = 0.0; /* a line at infinity */
    assert_int_equal(po_resection_lines(4, s.l, L, 0, NULL, NULL, s.K, R, X0), PO_EDEGENERATE);
    memcpy(L, s.L, sizeof L);
    L[9] += 1.0; /* off the Plücker condition */
    assert_int_equal(po_resection_lines(4, s.l, L, 0, NULL, NULL, s.K, R, X0), PO_EDEGENERATE);
    memcpy(l, s.l, sizeof l);
    l[0] = l[1] = 0.0; /* the image line at infinity */
    assert_int_equal(po_resection_lines(4, l, s.L, 0, NULL, NULL, s.K, R, X0), PO_EDEGENERATE);
    assert_true(R[0] == 7 && X0[0] == 7 && X0[1] == 7 && X0[2] == 7);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_p3l_exact),
        cmocka_unit_test(test_p3l_bad_input),
        cmocka_unit_test(test_lines_exact),
        cmocka_unit_test(test_lines_noisy),
        cmocka_unit_test(test_lines_degenerate),
        cmocka_unit_test(test_lines_bad_input),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
