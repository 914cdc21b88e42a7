/*
 * Issue 14, two images: po_fundamental_covariance, po_epipolar_line_covariance,
 * po_test_epipolar, po_essential_covariance, po_relative_orientation_covariance,
 * po_triangulate_covariance. Checked against numerical Jacobians of the estimators themselves
 * (central differences through po_fundamental_8pt, po_essential_8pt + po_relative_orientation,
 * po_triangulate_optimal) and by Monte Carlo at σ = 0.5 px (docs/uncertainty.md).
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "covtest.h"
#include "porient.h"
#include "testutil.h"

#define MAXPT 64
#define CHI2_1_95 3.841458820694124

typedef struct pair {
    size_t n;
    double K[9], Ki[9], P1[12], P2[12], R[9], T[3], F[9], E[9];
    double X[4 * MAXPT], x1[3 * MAXPT], x2[3 * MAXPT];
} pair;

static void project(const double P[12], const double X[4], double x[3])
{
    po_project_points(P, 1, X, x);
    x[0] /= x[2];
    x[1] /= x[2];
    x[2] = 1.0;
}

/* camera 1 at the origin (R1 = I), camera 2 at the base b with a small rotation; points
 * in [−2, 2]² × [6, 12] */
static void make_pair(pair *s, size_t n, const double b[3], uint64_t seed)
{
    double I[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1}, Z[3] = {0, 0, 0};
    ct_rng r;
    size_t i;
    ct_seed(&r, seed);
    s->n = n;
    po_calibration_from_params(800.0, 0.0, 0.0, 320.0, 240.0, s->K);
    tu_inv3(s->K, s->Ki);
    po_rotation_from_opk(0.05, -0.1, 0.08, s->R);
    po_compose_krx(s->K, I, Z, s->P1);
    po_compose_krx(s->K, s->R, b, s->P2);
    memcpy(s->T, b, sizeof s->T);
    {
        double nt = sqrt(b[0] * b[0] + b[1] * b[1] + b[2] * b[2]);
        for (i = 0; i < 3; i++)
            s->T[i] = b[i] / nt;
    }
    for (i = 0; i < n; i++) {
        double *X = s->X + 4 * i;
        X[0] = 4.0 * ct_uniform(&r) - 2.0;
        X[1] = 4.0 * ct_uniform(&r) - 2.0;
        X[2] = 6.0 + 6.0 * ct_uniform(&r);
        X[3] = 1.0;
        project(s->P1, X, s->x1 + 3 * i);
        project(s->P2, X, s->x2 + 3 * i);
    }
    assert_int_equal(po_fundamental_8pt(n, s->x1, s->x2, s->F), PO_OK);
    assert_int_equal(po_essential_from_orientation(s->R, s->T, s->E), PO_OK);
}

static void reduce(const pair *s, const double *x, double *nx)
{
    size_t i;
    for (i = 0; i < s->n; i++)
        tu_mat3_vec(s->Ki, x + 3 * i, nx + 3 * i);
}

static void align(double *p, const double *ref, int n)
{
    double d = 0.0;
    int k;
    for (k = 0; k < n; k++)
        d += p[k] * ref[k];
    if (d < 0.0)
        for (k = 0; k < n; k++)
            p[k] = -p[k];
}

/* ---- estimators as functions of the 4n image coordinates, for central differences ---- */

typedef void (*estimator)(const pair *s, const double *x1, const double *x2, double *q);

static void est_F(const pair *s, const double *x1, const double *x2, double *q)
{
    assert_int_equal(po_fundamental_8pt(s->n, x1, x2, q), PO_OK);
    align(q, s->F, 9);
}

static void est_E(const pair *s, const double *x1, const double *x2, double *q)
{
    assert_int_equal(po_essential_8pt(s->n, x1, x2, q), PO_OK);
    align(q, s->E, 9);
}

/* (θ, τ) of the relative orientation relative to the truth's, in its tangent basis */
static void est_RT(const pair *s, const double *x1, const double *x2, double *q)
{
    double E[9], R[9], T[3], D[9], Rt[9], B[6], C[25];
    int k;
    assert_int_equal(po_essential_8pt(s->n, x1, x2, E), PO_OK);
    assert_int_equal(po_relative_orientation(E, s->n, x1, x2, R, T), PO_OK);
    tu_mat3_transpose(s->R, Rt);
    tu_mat3_mul(Rt, R, D); /* R = R̂ exp(S θ) with R̂ the truth */
    assert_int_equal(po_rotation_to_axis_angle(D, q), PO_OK);
    assert_int_equal(po_relative_orientation_covariance(s->n, s->x1, s->x2, NULL, NULL, 1.0,
                                                        s->R, s->T, C, B, NULL),
                     PO_OK);
    for (k = 0; k < 2; k++)
        q[3 + k] = B[3 * k] * T[0] + B[3 * k + 1] * T[1] + B[3 * k + 2] * T[2];
}

/* Σ = Σᵢ Jᵢ Σᵢ Jᵢᵀ over the 4 coordinates of each correspondence (Σᵢ = σ² I in the units
 * of x1, x2 as given) */
static void numeric_cov(const pair *s, const double *x1, const double *x2, estimator f, int m,
                        double sig, double h, double *C)
{
    double a[3 * MAXPT], b[3 * MAXPT], qp[9], qm[9], J[9 * 4];
    size_t i;
    int k, u, v;
    memset(C, 0, sizeof(double) * (size_t)(m * m));
    memcpy(a, x1, sizeof a);
    memcpy(b, x2, sizeof b);
    for (i = 0; i < s->n; i++) {
        for (k = 0; k < 4; k++) {
            double *p = (k < 2 ? a : b) + 3 * i + (k % 2);
            double p0 = *p;
            *p = p0 + h;
            f(s, a, b, qp);
            *p = p0 - h;
            f(s, a, b, qm);
            *p = p0;
            for (u = 0; u < m; u++)
                J[4 * u + k] = (qp[u] - qm[u]) / (2.0 * h);
        }
        for (u = 0; u < m; u++)
            for (v = 0; v < m; v++)
                for (k = 0; k < 4; k++)
                    C[m * u + v] += sig * sig * J[4 * u + k] * J[4 * v + k];
    }
}

static void F_matches_numerical_jacobian(void **state)
{
    pair s;
    double b[3] = {1.0, 0.2, 0.1}, C[81], Cn[81], s0;
    (void)state;
    make_pair(&s, 20, b, 1);
    assert_int_equal(po_fundamental_covariance(s.n, s.x1, s.x2, NULL, NULL, 0.5, s.F, C, &s0),
                     PO_OK);
    numeric_cov(&s, s.x1, s.x2, est_F, 9, 0.5, 1e-3, Cn);
    printf("F: analytic vs numerical Jacobian %.2e\n", ct_rel_diff(C, Cn, 81));
    assert_true(ct_rel_diff(C, Cn, 81) < 1e-6);
    assert_true(s0 < 1e-6);
}

static void E_and_RT_match_numerical_jacobian(void **state)
{
    pair s;
    double b[3] = {1.0, 0.2, 0.1}, n1[3 * MAXPT], n2[3 * MAXPT], C[81], Cn[81], E[9], sg;
    (void)state;
    make_pair(&s, 20, b, 2);
    reduce(&s, s.x1, n1);
    reduce(&s, s.x2, n2);
    sg = 0.5 / 800.0;
    assert_int_equal(po_essential_8pt(s.n, n1, n2, E), PO_OK);
    align(E, s.E, 9);
    assert_int_equal(po_essential_covariance(s.n, n1, n2, NULL, NULL, sg, E, C, NULL), PO_OK);
    numeric_cov(&s, n1, n2, est_E, 9, sg, 1e-6, Cn);
    printf("E: analytic vs numerical Jacobian %.2e\n", ct_rel_diff(C, Cn, 81));
    assert_true(ct_rel_diff(C, Cn, 81) < 1e-6);
    {
        double Q[25], Qn[25];
        memcpy(s.x1, n1, sizeof n1); /* est_RT takes the reduced points from the scene */
        memcpy(s.x2, n2, sizeof n2);
        assert_int_equal(po_relative_orientation_covariance(s.n, n1, n2, NULL, NULL, sg, s.R,
                                                            s.T, Q, NULL, NULL),
                         PO_OK);
        numeric_cov(&s, n1, n2, est_RT, 5, sg, 1e-6, Qn);
        printf("R, T: analytic vs numerical Jacobian %.2e; σθ %.2e rad, στ %.2e\n",
               ct_rel_diff(Q, Qn, 25), sqrt(Q[0]), sqrt(Q[18]));
        assert_true(ct_rel_diff(Q, Qn, 25) < 1e-6);
    }
}

static void triangulate_matches_numerical_jacobian(void **state)
{
    pair s;
    double b[3] = {1.0, 0.2, 0.1}, X[3], C[9], Cn[9] = {0}, c1[4] = {0.3, 0.05, 0.05, 0.2},
                                                              c2[4] = {0.1, 0, 0, 0.4};
    double Xp[4], Xm[4], J[3][4], x[2][3];
    int k, u, v;
    (void)state;
    make_pair(&s, 8, b, 3);
    assert_int_equal(po_triangulate_covariance(s.P1, s.P2, s.x1, s.x2, c1, c2, 0.0, X, C),
                     PO_OK);
    assert_near(X[0], s.X[0], 1e-9);
    assert_near(X[2], s.X[2], 1e-9);
    for (k = 0; k < 4; k++) {
        double h = 1e-4;
        memcpy(x[0], s.x1, sizeof x[0]);
        memcpy(x[1], s.x2, sizeof x[1]);
        x[k / 2][k % 2] += h;
        assert_int_equal(po_triangulate_optimal(s.P1, s.P2, x[0], x[1], Xp, NULL, NULL), PO_OK);
        x[k / 2][k % 2] -= 2 * h;
        assert_int_equal(po_triangulate_optimal(s.P1, s.P2, x[0], x[1], Xm, NULL, NULL), PO_OK);
        for (u = 0; u < 3; u++)
            J[u][k] = (Xp[u] / Xp[3] - Xm[u] / Xm[3]) / (2 * h);
    }
    for (u = 0; u < 3; u++)
        for (v = 0; v < 3; v++)
            for (k = 0; k < 2; k++) {
                int l;
                for (l = 0; l < 2; l++)
                    Cn[3 * u + v] += J[u][k] * c1[2 * k + l] * J[v][l] +
                                     J[u][2 + k] * c2[2 * k + l] * J[v][2 + l];
            }
    printf("triangulate: analytic vs numerical Jacobian %.2e\n", ct_rel_diff(C, Cn, 9));
    assert_true(ct_rel_diff(C, Cn, 9) < 1e-6);
}

static void epipolar_line_and_test_values(void **state)
{
    pair s;
    double b[3] = {1.0, 0.2, 0.1}, C[81], l[3], Cl[9], Cn[9] = {0}, cx[9] = {0}, t, d, vd = 0;
    double G[9][3], g[9];
    int i, j, k;
    (void)state;
    make_pair(&s, 20, b, 4);
    assert_int_equal(po_fundamental_covariance(s.n, s.x1, s.x2, NULL, NULL, 0.5, s.F, C, NULL),
                     PO_OK);
    cx[0] = 0.25;
    cx[4] = 0.16;
    cx[1] = cx[3] = 0.02;
    assert_int_equal(po_epipolar_line_covariance(s.F, C, s.x1, cx, l, Cl), PO_OK);
    /* by hand: l = Fᵀ x1 is linear in F and in x1; the Jacobian by differences */
    for (k = 0; k < 12; k++) {
        double F[9], x[3], lp[3], lm[3], h = 1e-5;
        memcpy(F, s.F, sizeof F);
        memcpy(x, s.x1, sizeof x);
        if (k < 9)
            F[k] += h;
        else
            x[k - 9] += h;
        po_epipolar_line2(F, x, lp);
        if (k < 9)
            F[k] -= 2 * h;
        else
            x[k - 9] -= 2 * h;
        po_epipolar_line2(F, x, lm);
        for (i = 0; i < 3; i++) {
            double dd = (lp[i] - lm[i]) / (2 * h);
            if (k < 9)
                G[k][i] = dd;
            else
                g[3 * (k - 9) + i] = dd;
        }
    }
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++) {
            int a, c;
            for (a = 0; a < 9; a++)
                for (c = 0; c < 9; c++)
                    Cn[3 * i + j] += G[a][i] * C[9 * a + c] * G[c][j];
            for (a = 0; a < 3; a++)
                for (c = 0; c < 3; c++)
                    Cn[3 * i + j] += g[3 * a + i] * cx[3 * a + c] * g[3 * c + j];
        }
    assert_true(ct_rel_diff(Cl, Cn, 9) < 1e-6);
    {
        double l0[3];
        for (i = 0; i < 3; i++)
            l0[i] = s.F[i] * s.x1[0] + s.F[3 + i] * s.x1[1] + s.F[6 + i] * s.x1[2];
        assert_vec_near(l, l0, 3, 1e-15);
    }
    /* the test statistic against d² / σd² with σd² from the line's covariance: d = l2ᵀ x2,
     * σd² = x2ᵀ Σll x2 + l2ᵀ Σx2 l2 (the same first-order variance, derived another way) */
    {
        double x2[3] = {s.x2[0] + 0.7, s.x2[1] - 0.4, 1.0}, cx1[4] = {0.25, 0.02, 0.02, 0.16};
        double cx2[4] = {0.09, 0, 0, 0.09};
        d = l[0] * x2[0] + l[1] * x2[1] + l[2];
        for (i = 0; i < 3; i++)
            for (j = 0; j < 3; j++)
                vd += x2[i] * Cl[3 * i + j] * x2[j];
        vd += 0.09 * (l[0] * l[0] + l[1] * l[1]);
        assert_int_equal(po_test_epipolar(s.F, C, s.x1, x2, cx1, cx2, 0.0, &t), PO_OK);
        assert_rel(t, d * d / vd, 1e-9);
        assert_int_equal(po_test_epipolar(s.F, C, s.x1, x2, cx1, NULL, 0.3, &t), PO_OK);
        assert_rel(t, d * d / vd, 1e-9);
    }
}

/* ---- Monte Carlo ------------------------------------------------------------------- */

static void noisy(const pair *s, ct_rng *r, double sigma, double *x1, double *x2)
{
    size_t i;
    memcpy(x1, s->x1, sizeof(double) * 3 * s->n);
    memcpy(x2, s->x2, sizeof(double) * 3 * s->n);
    for (i = 0; i < s->n; i++) {
        x1[3 * i] += sigma * ct_gauss(r);
        x1[3 * i + 1] += sigma * ct_gauss(r);
        x2[3 * i] += sigma * ct_gauss(r);
        x2[3 * i + 1] += sigma * ct_gauss(r);
    }
}

/*
 * F: mean d²/7 (null space vec F, vec e1 e2ᵀ), mean σ0², and po_test_epipolar on `fresh`
 * new correspondences per trial: the rejection rate at α = 5 % under the hypothesis and,
 * with x2 moved by `shift` px across its true epipolar line, the power.
 */
static void mc_F(const char *name, size_t n, const double b[3], int trials, int strict)
{
    pair s;
    ct_rng r;
    double x1[3 * MAXPT], x2[3 * MAXPT], F[9], C[81], s0, sd = 0, ss = 0, shift = 1.5;
    long rej = 0, pow_ = 0, tests = 0;
    int t, k;
    make_pair(&s, n, b, 21 + n);
    ct_seed(&r, 99 + n);
    for (t = 0; t < trials; t++) {
        double B[18], e1[3], e2[3], d[9];
        noisy(&s, &r, 0.5, x1, x2);
        assert_int_equal(po_fundamental_8pt(n, x1, x2, F), PO_OK);
        assert_int_equal(po_fundamental_covariance(n, x1, x2, NULL, NULL, 0.5, F, C, &s0),
                         PO_OK);
        assert_int_equal(po_epipoles_from_fundamental(F, e1, e2), PO_OK);
        memcpy(B, F, sizeof F);
        for (k = 0; k < 9; k++)
            B[9 + k] = e1[k / 3] * e2[k % 3];
        {
            double F0[9];
            memcpy(F0, s.F, sizeof F0);
            align(F0, F, 9);
            for (k = 0; k < 9; k++)
                d[k] = F[k] - F0[k];
        }
        sd += ct_mahalanobis(9, C, 2, B, d);
        ss += s0 * s0;
        for (k = 0; k < 5; k++) { /* fresh correspondences, independent of F's points */
            double X[4], p[3], q[3], l[3], st, nl;
            X[0] = 4.0 * ct_uniform(&r) - 2.0;
            X[1] = 4.0 * ct_uniform(&r) - 2.0;
            X[2] = 6.0 + 6.0 * ct_uniform(&r);
            X[3] = 1.0;
            project(s.P1, X, p);
            project(s.P2, X, q);
            po_epipolar_line2(s.F, p, l);
            nl = sqrt(l[0] * l[0] + l[1] * l[1]);
            p[0] += 0.5 * ct_gauss(&r);
            p[1] += 0.5 * ct_gauss(&r);
            q[0] += 0.5 * ct_gauss(&r);
            q[1] += 0.5 * ct_gauss(&r);
            assert_int_equal(po_test_epipolar(F, C, p, q, NULL, NULL, 0.5, &st), PO_OK);
            rej += st > CHI2_1_95;
            q[0] += shift * l[0] / nl;
            q[1] += shift * l[1] / nl;
            assert_int_equal(po_test_epipolar(F, C, p, q, NULL, NULL, 0.5, &st), PO_OK);
            pow_ += st > CHI2_1_95;
            tests++;
        }
    }
    printf("MC F %-22s n=%2zu: mean d²/7 %.3f, mean σ0² %.3f, test: rejected %.2f %% "
           "(α 5 %%), power %.1f %% at %.1f px across the epipolar line (%ld tests)\n",
           name, n, sd / trials / 7.0, ss / trials, 100.0 * (double)rej / (double)tests,
           100.0 * (double)pow_ / (double)tests, shift, tests);
    if (strict) {
        assert_true(sd / trials / 7.0 >= 0.9 && sd / trials / 7.0 <= 1.1);
        assert_true((double)rej / (double)tests >= 0.04 && (double)rej / (double)tests <= 0.06);
        assert_true(fabs(ss / trials - 1.0) <= 0.07);
    }
}

static void mc_F_good(void **state)
{
    double b[3] = {1.0, 0.2, 0.1};
    (void)state;
    mc_F("well conditioned", 50, b, 1000, 1);
}

static void mc_F_weak(void **state)
{
    double b[3] = {0.3, 0.06, 0.0};
    (void)state;
    mc_F("short base, 12 pts", 12, b, 1000, 0);
}

/* the short base of mc_F_weak with the points at which first order holds (d²/7 1.02;
 * 12 points: 6.0, heavy-tailed, 20: 1.11, 30: 1.15: docs/uncertainty.md) */
static void mc_F_short_base(void **state)
{
    double b[3] = {0.3, 0.06, 0.0};
    (void)state;
    mc_F("short base, 50 pts", 50, b, 1000, 1);
}

/* E (d²/5 with the tangent of the essential manifold) and R, T (d²/5, full rank) */
static void mc_RT(const char *name, size_t n, const double b[3], int trials, int strict)
{
    pair s;
    ct_rng r;
    double x1[3 * MAXPT], x2[3 * MAXPT], n1[3 * MAXPT], n2[3 * MAXPT], sg = 0.5 / 800.0;
    double sE = 0, sRT = 0, ss = 0, sR = 0;
    int t, k, failed = 0, ok;
    make_pair(&s, n, b, 31 + n);
    ct_seed(&r, 77 + n);
    for (t = 0; t < trials; t++) {
        double E[9], C[81], R[9], T[3], Q[25], Bt[6], s0, d[9], D[9], Rt[9], q[5], E0[9], dE;
        noisy(&s, &r, 0.5, x1, x2);
        reduce(&s, x1, n1);
        reduce(&s, x2, n2);
        assert_int_equal(po_essential_8pt(n, n1, n2, E), PO_OK);
        assert_int_equal(po_essential_covariance(n, n1, n2, NULL, NULL, sg, E, C, &s0), PO_OK);
        memcpy(E0, s.E, sizeof E0);
        align(E0, E, 9);
        for (k = 0; k < 9; k++)
            d[k] = E[k] - E0[k];
        {
            /* null space of cov_E: its 4 normal directions, from C itself (eigenvectors of
             * the smallest eigenvalues would need an eigen solver: use the test's own rank
             * check instead, d² in the tangent via the pseudo-inverse of C + ε NNᵀ) */
            double U[9], sv[3], Vt[9], A[9 * 9], Bn[36];
            int a, c, m;
            (void)U;
            (void)sv;
            (void)Vt;
            (void)A;
            /* normals U Nk Vᵀ from an SVD of E by the test's own Jacobi */
            {
                double Et[9], sv2[3], V2[9], W[9], Ut[9];
                tu_svd(3, 3, E, sv2, V2); /* V2 rows: right singular vectors */
                for (a = 0; a < 3; a++) { /* u_k = E v_k / s_k, u3 = u1 × u2 */
                    for (c = 0; c < 3; c++)
                        Ut[3 * a + c] = 0;
                    if (a < 2) {
                        for (c = 0; c < 3; c++)
                            for (m = 0; m < 3; m++)
                                Ut[3 * a + c] += E[3 * c + m] * V2[3 * a + m] / sv2[a];
                    }
                }
                Ut[6] = Ut[1] * Ut[5] - Ut[2] * Ut[4];
                Ut[7] = Ut[2] * Ut[3] - Ut[0] * Ut[5];
                Ut[8] = Ut[0] * Ut[4] - Ut[1] * Ut[3];
                (void)Et;
                (void)W;
                for (a = 0; a < 3; a++)
                    for (c = 0; c < 3; c++) {
                        for (m = 0; m < 3; m++)
                            Bn[9 * m + 3 * a + c] = Ut[3 * m + a] * V2[3 * m + c];
                        Bn[27 + 3 * a + c] = (Ut[a] * V2[3 + c] + Ut[3 + a] * V2[c]) /
                                             sqrt(2.0);
                    }
            }
            dE = ct_mahalanobis(9, C, 4, Bn, d);
        }
        if (po_relative_orientation(E, n, n1, n2, R, T) != PO_OK) {
            assert_false(strict);
            failed++;
            continue;
        }
        assert_int_equal(po_relative_orientation_covariance(n, n1, n2, NULL, NULL, sg, R, T, Q,
                                                            Bt, NULL),
                         PO_OK);
        tu_mat3_transpose(R, Rt);
        tu_mat3_mul(Rt, s.R, D); /* R_true = R̂ exp(S θ) */
        assert_int_equal(po_rotation_to_axis_angle(D, q), PO_OK);
        for (k = 0; k < 2; k++)
            q[3 + k] = Bt[3 * k] * s.T[0] + Bt[3 * k + 1] * s.T[1] + Bt[3 * k + 2] * s.T[2];
        sE += dE;
        sRT += ct_mahalanobis(5, Q, 0, NULL, q);
        {
            double Qr[9] = {Q[0], Q[1], Q[2], Q[5], Q[6], Q[7], Q[10], Q[11], Q[12]};
            sR += ct_mahalanobis(3, Qr, 0, NULL, q);
        }
        ss += s0 * s0;
    }
    ok = trials - failed;
    printf("MC E, R|T %-20s n=%2zu: mean d²/5 E %.3f, (R, T) %.3f, R alone d²/3 %.3f, "
           "mean σ0² %.3f (the projected 8-point E; the true E gives ≈ 1), %d of %d trials "
           "refused by cheirality\n",
           name, n, sE / ok / 5.0, sRT / ok / 5.0, sR / ok / 3.0, ss / ok, failed, trials);
    if (strict) {
        assert_true(sE / ok / 5.0 >= 0.9 && sE / ok / 5.0 <= 1.1);
        assert_true(sRT / ok / 5.0 >= 0.9 && sRT / ok / 5.0 <= 1.1);
    }
}

static void mc_RT_good(void **state)
{
    double b[3] = {1.0, 0.2, 0.1};
    (void)state;
    mc_RT("well conditioned", 50, b, 1000, 1);
}

static void mc_RT_weak(void **state)
{
    double b[3] = {0.3, 0.06, 0.0};
    (void)state;
    mc_RT("short base, 12 pts", 12, b, 1000, 0);
}

static void mc_triangulate(void **state)
{
    double bs[2][3] = {{1.0, 0.2, 0.1}, {0.1, 0.02, 0.0}};
    int c;
    (void)state;
    for (c = 0; c < 2; c++) {
        pair s;
        ct_rng r;
        double sd = 0;
        int t, k;
        make_pair(&s, 8, bs[c], 41);
        ct_seed(&r, 43 + (uint64_t)c);
        for (t = 0; t < 2000; t++) {
            double p[3], q[3], X[3], C[9], d[3];
            size_t i = (size_t)t % s.n;
            memcpy(p, s.x1 + 3 * i, sizeof p);
            memcpy(q, s.x2 + 3 * i, sizeof q);
            p[0] += 0.5 * ct_gauss(&r);
            p[1] += 0.5 * ct_gauss(&r);
            q[0] += 0.5 * ct_gauss(&r);
            q[1] += 0.5 * ct_gauss(&r);
            assert_int_equal(po_triangulate_covariance(s.P1, s.P2, p, q, NULL, NULL, 0.5, X, C),
                             PO_OK);
            for (k = 0; k < 3; k++)
                d[k] = X[k] - s.X[4 * i + k];
            sd += ct_mahalanobis(3, C, 0, NULL, d);
        }
        printf("MC triangulate, base %.2f (depth 6–12): mean d²/3 %.3f\n", bs[c][0],
               sd / 2000 / 3.0);
        if (c == 0)
            assert_true(sd / 2000 / 3.0 >= 0.9 && sd / 2000 / 3.0 <= 1.1);
    }
}

/* ---- bad input ---------------------------------------------------------------------- */

/*
 * The weighted F of the robust refit: exact inliers and far outliers, one Tukey IRLS step
 * of po_refine_fundamental (the refit of po_ransac_fundamental) from a start F0 off the
 * truth, whose Sampson distances give the weights (0 for the outliers, beyond c); the
 * covariance with those weights equals the central differences of that step over the
 * inliers' coordinates (the weights' own motion multiplies the residuals of the refit:
 * second order). From the exact F as start the step is not smooth: the IRLS keeps the start
 * wherever the refit does not lower the M-estimator's cost. Bad input.
 */
static void weighted_matches_refine(void **state)
{
    pair s;
    double b[3] = {1.0, 0.2, 0.1}, x1[3 * MAXPT], x2[3 * MAXPT], w[MAXPT], C[81], Cn[81], s0;
    double F[9], F0[9], Fp[9], Fm[9], J[9 * 4 * MAXPT], Cs[81], c = 10.0;
    size_t n = 30, nin = 24, i;
    int k, u, v;
    ct_rng r;
    (void)state;
    make_pair(&s, n, b, 5);
    memcpy(x1, s.x1, sizeof x1);
    memcpy(x2, s.x2, sizeof x2);
    ct_seed(&r, 6);
    for (i = nin; i < n; i++) { /* outliers: 40–80 px off */
        x2[3 * i] += 40.0 + 40.0 * ct_uniform(&r);
        x2[3 * i + 1] -= 40.0 + 40.0 * ct_uniform(&r);
    }
    for (k = 0; k < 9; k++) /* a start off the truth by a few pixels */
        F0[k] = s.F[k] * (1.0 + 2e-3 * (ct_uniform(&r) - 0.5));
    for (i = 0; i < n; i++) {
        double d;
        assert_int_equal(po_sampson_distance(F0, x1 + 3 * i, x2 + 3 * i, &d), PO_OK);
        w[i] = fabs(d) < c ? pow(1.0 - d * d / (c * c), 2) : 0.0;
        if (i < nin)
            assert_true(w[i] > 0.5 && w[i] < 1.0);
        else
            assert_true(w[i] == 0.0);
    }
#ifndef PORIENT_NO_MALLOC
    memcpy(F, F0, sizeof F);
    assert_int_equal(po_refine_fundamental(n, x1, x2, PO_MEST_TUKEY, c, 1, F), PO_OK);
    assert_int_equal(po_fundamental_covariance_weighted(n, x1, x2, w, NULL, NULL, 0.5, F, C,
                                                        &s0), PO_OK);
    assert_true(s0 < 1e-6);
    memset(Cn, 0, sizeof Cn);
    for (i = 0; i < nin; i++)
        for (k = 0; k < 4; k++) {
            double *p = (k < 2 ? x1 : x2) + 3 * i + (k % 2), p0 = *p, h = 1e-4;
            *p = p0 + h;
            memcpy(Fp, F0, sizeof F);
            assert_int_equal(po_refine_fundamental(n, x1, x2, PO_MEST_TUKEY, c, 1, Fp), PO_OK);
            *p = p0 - h;
            memcpy(Fm, F0, sizeof F);
            assert_int_equal(po_refine_fundamental(n, x1, x2, PO_MEST_TUKEY, c, 1, Fm), PO_OK);
            *p = p0;
            align(Fp, F, 9);
            align(Fm, F, 9);
            for (u = 0; u < 9; u++)
                J[4 * MAXPT * u + 4 * i + (size_t)k] = (Fp[u] - Fm[u]) / (2.0 * h);
        }
    for (u = 0; u < 9; u++)
        for (v = 0; v < 9; v++)
            for (i = 0; i < 4 * nin; i++)
                Cn[9 * u + v] += 0.25 * J[4 * MAXPT * u + i] * J[4 * MAXPT * v + i];
    printf("weighted F vs central differences of po_refine_fundamental: %.2e\n",
           ct_rel_diff(C, Cn, 81));
    assert_true(ct_rel_diff(C, Cn, 81) < 1e-6);
#else
    memcpy(F, s.F, sizeof F); /* po_refine_fundamental allocates: PO_EUNSUPPORTED */
    (void)F0; (void)Fp; (void)Fm; (void)J; (void)Cn; (void)u; (void)v;
#endif
    /* bad input; outputs untouched */
    for (k = 0; k < 81; k++)
        Cs[k] = C[k] = 3.0;
    s0 = -1.0;
    assert_int_equal(po_fundamental_covariance_weighted(n, x1, x2, NULL, NULL, NULL, 0.5, F, C,
                                                        &s0), PO_EINVAL);
    w[3] = -1.0;
    assert_int_equal(po_fundamental_covariance_weighted(n, x1, x2, w, NULL, NULL, 0.5, F, C,
                                                        &s0), PO_EINVAL);
    w[3] = NAN;
    assert_int_equal(po_fundamental_covariance_weighted(n, x1, x2, w, NULL, NULL, 0.5, F, C,
                                                        &s0), PO_ENONFINITE);
    for (i = 0; i < n; i++)
        w[i] = i < 7 ? 1.0 : 0.0;
    assert_int_equal(po_fundamental_covariance_weighted(n, x1, x2, w, NULL, NULL, 0.5, F, C,
                                                        &s0), PO_ETOOFEW);
    for (i = 0; i < n; i++)
        w[i] = 1.0;
    assert_int_equal(po_fundamental_covariance_weighted(n, x1, x2, w, NULL, NULL, 0.0, F, C,
                                                        &s0), PO_EINVAL);
    {
        double cv[4 * MAXPT];
        for (i = 0; i < n; i++) {
            cv[4 * i] = cv[4 * i + 3] = 0.25;
            cv[4 * i + 1] = cv[4 * i + 2] = 0.0;
        }
        cv[1] = 0.1; /* not symmetric */
        assert_int_equal(po_fundamental_covariance_weighted(n, x1, x2, w, cv, NULL, 0.5, F, C,
                                                            &s0), PO_EINVAL);
        cv[1] = 0.0;
        cv[0] = NAN;
        assert_int_equal(po_fundamental_covariance_weighted(n, x1, x2, w, cv, NULL, 0.5, F, C,
                                                            &s0), PO_ENONFINITE);
    }
    x1[5] = 0.0; /* a point at infinity */
    assert_int_equal(po_fundamental_covariance_weighted(n, x1, x2, w, NULL, NULL, 0.5, F, C,
                                                        &s0), PO_EDEGENERATE);
    for (k = 0; k < 81; k++)
        assert_true(C[k] == Cs[k]);
    assert_true(s0 == -1.0);
}

static void bad_input(void **state)
{
    pair s;
    double b[3] = {1.0, 0.2, 0.1}, C[81], keep[81], cov[4 * MAXPT], s0 = 42, F[9], l[3] = {0},
                                                                        Cl[9] = {0}, t = 42;
    double X[3] = {0}, CX[9] = {0}, x1[3 * MAXPT], Q[25] = {0};
    size_t i;
    (void)state;
    make_pair(&s, 12, b, 5);
    memset(keep, 0x5a, sizeof keep);
    memcpy(C, keep, sizeof C);
    assert_int_equal(po_fundamental_covariance(s.n, NULL, s.x2, NULL, NULL, 1, s.F, C, &s0),
                     PO_EINVAL);
    assert_int_equal(po_fundamental_covariance(s.n, s.x1, s.x2, NULL, NULL, 1, s.F, NULL, &s0),
                     PO_EINVAL);
    assert_int_equal(po_fundamental_covariance(7, s.x1, s.x2, NULL, NULL, 1, s.F, C, &s0),
                     PO_ETOOFEW);
    assert_int_equal(po_fundamental_covariance(s.n, s.x1, s.x2, NULL, NULL, 0, s.F, C, &s0),
                     PO_EINVAL);
    assert_int_equal(po_fundamental_covariance(s.n, s.x1, s.x2, NULL, NULL, NAN, s.F, C, &s0),
                     PO_ENONFINITE);
    for (i = 0; i < s.n; i++) {
        cov[4 * i] = cov[4 * i + 3] = 0.25;
        cov[4 * i + 1] = cov[4 * i + 2] = 0.0;
    }
    cov[1] = 0.1; /* not symmetric */
    assert_int_equal(po_fundamental_covariance(s.n, s.x1, s.x2, cov, NULL, 1, s.F, C, &s0),
                     PO_EINVAL);
    cov[1] = cov[2] = 0.25; /* singular */
    assert_int_equal(po_fundamental_covariance(s.n, s.x1, s.x2, NULL, cov, 1, s.F, C, &s0),
                     PO_EINVAL);
    cov[1] = cov[2] = 0.0;
    cov[3] = -0.25; /* negative */
    assert_int_equal(po_fundamental_covariance(s.n, s.x1, s.x2, cov, NULL, 1, s.F, C, &s0),
                     PO_EINVAL);
    cov[3] = NAN;
    assert_int_equal(po_fundamental_covariance(s.n, s.x1, s.x2, cov, NULL, 1, s.F, C, &s0),
                     PO_ENONFINITE);
    memcpy(x1, s.x1, sizeof x1);
    x1[5] = 0.0; /* a point at infinity */
    assert_int_equal(po_fundamental_covariance(s.n, x1, s.x2, NULL, NULL, 1, s.F, C, &s0),
                     PO_EDEGENERATE);
    /* a planar scene with pure... all points on one line: F undetermined */
    memcpy(x1, s.x1, sizeof x1);
    for (i = 0; i < s.n; i++)
        x1[3 * i + 1] = 0.5 * x1[3 * i];
    {
        double x2[3 * MAXPT];
        memcpy(x2, s.x2, sizeof x2);
        for (i = 0; i < s.n; i++)
            x2[3 * i + 1] = 0.5 * x2[3 * i];
        assert_int_equal(po_fundamental_covariance(s.n, x1, x2, NULL, NULL, 1, s.F, C, &s0),
                         PO_EDEGENERATE);
    }
    memset(F, 0, sizeof F);
    F[0] = 1.0; /* rank 1 */
    assert_int_equal(po_fundamental_covariance(s.n, s.x1, s.x2, NULL, NULL, 1, F, C, &s0),
                     PO_EDEGENERATE);
    assert_memory_equal(C, keep, sizeof C);
    assert_true(s0 == 42);
    /* lines and tests */
    assert_int_equal(po_fundamental_covariance(s.n, s.x1, s.x2, NULL, NULL, 1, s.F, C, NULL),
                     PO_OK);
    assert_int_equal(po_epipolar_line_covariance(NULL, C, s.x1, NULL, l, Cl), PO_EINVAL);
    assert_int_equal(po_epipolar_line_covariance(s.F, C, s.x1, NULL, l, NULL), PO_EINVAL);
    memcpy(keep, C, sizeof C);
    C[1] += 1e-3;
    assert_int_equal(po_epipolar_line_covariance(s.F, C, s.x1, NULL, l, Cl), PO_EINVAL);
    assert_int_equal(po_test_epipolar(s.F, C, s.x1, s.x2, NULL, NULL, 1, &t), PO_EINVAL);
    memcpy(C, keep, sizeof C);
    C[0] = -1;
    assert_int_equal(po_epipolar_line_covariance(s.F, C, s.x1, NULL, l, Cl), PO_EINVAL);
    memcpy(C, keep, sizeof C);
    C[40] = NAN;
    assert_int_equal(po_epipolar_line_covariance(s.F, C, s.x1, NULL, l, Cl), PO_ENONFINITE);
    assert_int_equal(po_test_epipolar(s.F, C, s.x1, s.x2, NULL, NULL, 1, &t), PO_ENONFINITE);
    memcpy(C, keep, sizeof C);
    {
        double cxn[9] = {1, 0, 0, 0, -1, 0, 0, 0, 0};
        assert_int_equal(po_epipolar_line_covariance(s.F, C, s.x1, cxn, l, Cl), PO_EINVAL);
    }
    {
        double z9[9] = {0};
        assert_vec_near(Cl, z9, 9, 0.0);
    }
    assert_int_equal(po_test_epipolar(s.F, C, s.x1, s.x2, NULL, NULL, -1, &t), PO_EINVAL);
    assert_int_equal(po_test_epipolar(s.F, NULL, s.x1, s.x2, NULL, NULL, 1, NULL), PO_EINVAL);
    {
        double xi[3] = {1, 2, 0};
        assert_int_equal(po_test_epipolar(s.F, NULL, xi, s.x2, NULL, NULL, 1, &t),
                         PO_EDEGENERATE);
    }
    assert_true(t == 42);
    /* triangulation: a point on the base line (both images on their epipoles) */
    {
        double e1[3], e2[3];
        assert_int_equal(po_epipoles_from_fundamental(s.F, e1, e2), PO_OK);
        e1[0] /= e1[2];
        e1[1] /= e1[2];
        e1[2] = 1;
        e2[0] /= e2[2];
        e2[1] /= e2[2];
        e2[2] = 1;
        assert_int_equal(po_triangulate_covariance(s.P1, s.P2, e1, e2, NULL, NULL, 1, X, CX),
                         PO_EDEGENERATE);
    }
    assert_int_equal(po_triangulate_covariance(s.P1, s.P2, s.x1, s.x2, NULL, NULL, 0, X, CX),
                     PO_EINVAL);
    assert_int_equal(po_triangulate_covariance(NULL, s.P2, s.x1, s.x2, NULL, NULL, 1, X, CX),
                     PO_EINVAL);
    {
        double z3[3] = {0};
        assert_vec_near(X, z3, 3, 0.0);
    }
    /* relative orientation */
    assert_int_equal(po_relative_orientation_covariance(s.n, s.x1, s.x2, NULL, NULL, 1, s.R,
                                                        (double[3]){0, 0, 0}, Q, NULL, NULL),
                     PO_EDEGENERATE);
    assert_int_equal(po_relative_orientation_covariance(s.n, s.x1, s.x2, NULL, NULL, 1, NULL,
                                                        s.T, Q, NULL, NULL),
                     PO_EINVAL);
    assert_int_equal(po_essential_covariance(5, s.x1, s.x2, NULL, NULL, 1, s.E, C, NULL),
                     PO_ETOOFEW);
    memcpy(keep, C, sizeof C);
    assert_int_equal(po_essential_covariance(s.n, s.x1, s.x2, NULL, NULL, 1, s.E, NULL, NULL),
                     PO_EINVAL);
    assert_int_equal(po_essential_covariance(s.n, s.x1, s.x2, NULL, NULL, 1, F, C, NULL),
                     PO_EDEGENERATE); /* F: rank 1 here */
    {
        double En[9];
        memcpy(En, s.E, sizeof En);
        En[4] = NAN;
        assert_int_equal(po_essential_covariance(s.n, s.x1, s.x2, NULL, NULL, 1, En, C, NULL),
                         PO_ENONFINITE);
        assert_int_equal(po_relative_orientation_covariance(s.n, s.x1, s.x2, NULL, NULL, -1,
                                                            s.R, s.T, Q, NULL, NULL),
                         PO_EINVAL);
    }
    assert_memory_equal(C, keep, sizeof C);
    {
        double xn[3] = {NAN, 1, 1};
        assert_int_equal(po_triangulate_covariance(s.P1, s.P2, xn, s.x2, NULL, NULL, 1, X, CX),
                         PO_ENONFINITE);
        assert_int_equal(po_triangulate_covariance(s.P1, s.P1, s.x1, s.x1, NULL, NULL, 1, X,
                                                   CX),
                         PO_EDEGENERATE); /* equal centres */
    }
    {
        double z25[25] = {0};
        assert_vec_near(Q, z25, 25, 0.0);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(F_matches_numerical_jacobian),
        cmocka_unit_test(E_and_RT_match_numerical_jacobian),
        cmocka_unit_test(triangulate_matches_numerical_jacobian),
        cmocka_unit_test(epipolar_line_and_test_values),
        cmocka_unit_test(mc_F_good),
        cmocka_unit_test(mc_F_weak),
        cmocka_unit_test(mc_F_short_base),
        cmocka_unit_test(weighted_matches_refine),
        cmocka_unit_test(mc_RT_good),
        cmocka_unit_test(mc_RT_weak),
        cmocka_unit_test(mc_triangulate),
        cmocka_unit_test(bad_input),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
