/*
 * Tests of uncertain relations (geom/uncertain_tests.c): values against closed forms
 * (distances over σ), invariances (scale, the Plücker normal of ΣLL), bad input, and
 * Monte Carlo: 4000 trials under the hypothesis must reject 4–6% at α = 5%, with the
 * power at a stated alternative printed.
 */
#include <string.h>

#include "porient.h"
#include "testutil.h"

#define CHI2_1 3.841458820694124 /* χ² quantiles 0.95 */
#define CHI2_2 5.991464547107979
#define N_MC 4000
#define SIG 0.5

/* homogeneous covariance diag(s² I_{n−1}, 0) of a Euclidean point, n×n */
static void cov_euclid(int n, double s, double *C)
{
    int i;
    memset(C, 0, sizeof(double) * (size_t)(n * n));
    for (i = 0; i < n - 1; i++)
        C[(n + 1) * i] = s * s;
}

/* S += J C Jᵀ, J m×n */
static void sandwich(int m, int n, const double *J, const double *C, double *S)
{
    int a, b, i, j;
    for (a = 0; a < m; a++)
        for (b = 0; b < m; b++)
            for (i = 0; i < n; i++)
                for (j = 0; j < n; j++)
                    S[m * a + b] += J[n * a + i] * C[n * i + j] * J[n * b + j];
}

/* l = a × b with Σll = S(b)Σa S(b)ᵀ + S(a)Σb S(a)ᵀ (UNCERTAINTY.md, first order) */
static void line_of(const double a[3], const double Ca[9], const double b[3], const double Cb[9],
                    double l[3], double Cl[9])
{
    double Sa[9], Sb[9];
    po_join_points2(a, b, l);
    po_skew(a, Sa);
    po_skew(b, Sb);
    memset(Cl, 0, 9 * sizeof(double));
    sandwich(3, 3, Sb, Ca, Cl);
    sandwich(3, 3, Sa, Cb, Cl);
}

/* L = P ∧ Q = A(P) Q = −A(Q) P with ΣLL = A(P)ΣQ A(P)ᵀ + A(Q)ΣP A(Q)ᵀ */
static void line3_of(const double P[4], const double CP[16], const double Q[4],
                     const double CQ[16], double L[6], double CL[36])
{
    double AP[24], AQ[24];
    po_join_points3(P, Q, L);
    po_join_matrix_point(P, AP);
    po_join_matrix_point(Q, AQ);
    memset(CL, 0, 36 * sizeof(double));
    sandwich(6, 4, AP, CQ, CL);
    sandwich(6, 4, AQ, CP, CL);
}

/* x + N(0, s² I) in the first n−1 coordinates (w = 1) */
static void noisy(tu_rng *r, int n, const double *x, double s, double *y)
{
    int i;
    for (i = 0; i < n - 1; i++)
        y[i] = x[i] + s * tu_gauss(r);
    y[n - 1] = x[n - 1];
}

static void report(const char *what, double rate, const char *alt, double power)
{
    print_message("%s: rejection rate under H0 %.4f; power %.4f at %s\n", what, rate, power,
                  alt);
}

/* ---- values computed another way ---- */

static void point_line2_value(void **state)
{
    /* certain line y = 2.5, point (1, 2) with σ: d = −0.5 px, T = 0.25/σ² */
    double x[3] = {1, 2, 1}, l[3] = {0, 1, -2.5}, Cx[9], T, x3[3], Cx3[9], l3[3];
    int i;
    (void)state;
    cov_euclid(3, SIG, Cx);
    assert_int_equal(po_test_point_line2(x, Cx, l, NULL, &T), PO_OK);
    assert_rel(T, 0.25 / (SIG * SIG), 1e-14);
    /* the scale of either vector (with its covariance) does not matter */
    for (i = 0; i < 3; i++) {
        x3[i] = -3.0 * x[i];
        l3[i] = 7.0 * l[i];
    }
    for (i = 0; i < 9; i++)
        Cx3[i] = 9.0 * Cx[i];
    assert_int_equal(po_test_point_line2(x3, Cx3, l3, NULL, &T), PO_OK);
    assert_rel(T, 0.25 / (SIG * SIG), 1e-14);
    /* symmetric in the roles: an uncertain line through two points, a certain point */
    {
        double a[3] = {0, 2.5, 1}, b[3] = {400, 2.5, 1}, Ca[9], Cl[9], p[3] = {200, 2, 1}, T2;
        cov_euclid(3, SIG, Ca);
        line_of(a, Ca, b, Ca, l3, Cl);
        assert_int_equal(po_test_point_line2(p, NULL, l3, Cl, &T2), PO_OK);
        /* the line's height at its midpoint has variance σ²/2 (to first order in the
         * offset: d = xᵀl also varies with the segment's length, by 0.5/400 relatively) */
        assert_rel(T2, 0.25 / (0.5 * SIG * SIG), 1e-4);
    }
}

static void point_plane_value(void **state)
{
    /* plane z = 1 (certain), point (0.3, −2, 1.4) with σ: T = 0.16/σ² */
    double X[4] = {0.3, -2, 1.4, 1}, A[4] = {0, 0, 2, -2}, CX[16], T;
    (void)state;
    cov_euclid(4, SIG, CX);
    assert_int_equal(po_test_point_plane(X, CX, A, NULL, &T), PO_OK);
    assert_rel(T, 0.16 / (SIG * SIG), 1e-14);
    assert_int_equal(po_test_point_plane(A, NULL, X, CX, &T), PO_OK); /* roles swapped */
    assert_rel(T, 0.16 / (SIG * SIG), 1e-14);
}

static void point_line3_value(void **state)
{
    /* certain line through (1, 0, 0) along (1, 2, 2)/3; point at distance 0.8 off it
     * along (0, 1, −1)/√2 and 2 along the line: T = 0.64/σ² exactly (d is linear in X) */
    double P[4] = {1, 0, 0, 1}, Q[4] = {2, 2, 2, 1}, L[6], X[4], CX[16], T, CL[36], T2;
    const double s2 = sqrt(0.5);
    int i;
    (void)state;
    po_join_points3(P, Q, L);
    for (i = 0; i < 3; i++)
        X[i] = P[i] + 2.0 * (Q[i] - P[i]) / 3.0;
    X[1] += 0.8 * s2;
    X[2] -= 0.8 * s2;
    X[3] = 1.0;
    cov_euclid(4, SIG, CX);
    assert_int_equal(po_test_point_line3(X, CX, L, NULL, &T), PO_OK);
    assert_rel(T, 0.64 / (SIG * SIG), 1e-12);
    /* the Plücker normal L̄ in ΣLL does not change the test (projected out) */
    {
        double Lb[6], CP[16], T3;
        cov_euclid(4, SIG, CP);
        line3_of(P, CP, Q, CP, L, CL);
        assert_int_equal(po_test_point_line3(X, CX, L, CL, &T2), PO_OK);
        assert_true(T2 < T);
        po_line_dual(L, Lb);
        for (i = 0; i < 36; i++)
            CL[i] += 5.0 * Lb[i / 6] * Lb[i % 6];
        assert_int_equal(po_test_point_line3(X, CX, L, CL, &T3), PO_OK);
        assert_rel(T3, T2, 1e-10);
    }
}

static void lines_intersect_value(void **state)
{
    /* M certain (the x axis), L = P ∧ Q with Q certain and P uncertain (σ): d = Lᵀ M̄ is
     * linear in P (the plane through Q and M), so T = dist(P, plane(Q, M))²/σ² exactly.
     * Q = (0, 3, 1): the plane through the x axis and Q has the normal (0, 1, −3)/√10. */
    double M[6], Mx0[4] = {0, 0, 0, 1}, Mx1[4] = {1, 0, 0, 1}, Q[4] = {0, 3, 1, 1};
    double P[4] = {2, 1, 0.5, 1}, CP[16], CQ[16], L[6], CL[36], T, dist, Lb[6], T2;
    int i;
    (void)state;
    po_join_points3(Mx0, Mx1, M);
    cov_euclid(4, SIG, CP);
    memset(CQ, 0, sizeof CQ);
    line3_of(P, CP, Q, CQ, L, CL);
    assert_int_equal(po_test_lines_intersect(L, CL, M, NULL, &T), PO_OK);
    dist = (P[1] - 3.0 * P[2]) / sqrt(10.0);
    assert_rel(T, dist * dist / (SIG * SIG), 1e-12);
    assert_int_equal(po_test_lines_intersect(M, NULL, L, CL, &T2), PO_OK); /* symmetric */
    assert_rel(T2, T, 1e-12);
    po_line_dual(L, Lb);
    for (i = 0; i < 36; i++)
        CL[i] += 3.0 * Lb[i / 6] * Lb[i % 6];
    assert_int_equal(po_test_lines_intersect(L, CL, M, NULL, &T2), PO_OK);
    assert_rel(T2, T, 1e-10);
}

static void points_equal2_value(void **state)
{
    /* Euclidean points close together: (u − v)ᵀ(Σu + Σv)⁻¹(u − v) to first order */
    double x[3] = {100.0, 50.0, 1}, y[3] = {100.4, 49.7, 1}, Cx[9] = {0}, Cy[9] = {0}, T;
    double S[4], du = x[0] - y[0], dv = x[1] - y[1], det, ref;
    (void)state;
    Cx[0] = 0.3; Cx[1] = Cx[3] = 0.1; Cx[4] = 0.2;
    Cy[0] = 0.25; Cy[4] = 0.25;
    S[0] = Cx[0] + Cy[0]; S[1] = S[2] = Cx[1] + Cy[1]; S[3] = Cx[4] + Cy[4];
    det = S[0] * S[3] - S[1] * S[2];
    ref = (S[3] * du * du - 2.0 * S[1] * du * dv + S[0] * dv * dv) / det;
    assert_int_equal(po_test_points_equal2(x, Cx, y, Cy, &T), PO_OK);
    assert_rel(T, ref, 1e-2);
    /* a sign flip of y and any scale change nothing */
    {
        double y2[3] = {-2 * y[0], -2 * y[1], -2 * y[2]}, Cy2[9], T2;
        int i;
        for (i = 0; i < 9; i++)
            Cy2[i] = 4 * Cy[i];
        assert_int_equal(po_test_points_equal2(x, Cx, y2, Cy2, &T2), PO_OK);
        assert_rel(T2, T, 1e-12);
    }
}

/* ---- Monte Carlo: the rejection rate at α = 5% under the hypothesis ---- */

/* point on a line through two measured points; off = the point's offset normal to the
 * line (0: H0); returns the rejection rate */
static double mc_point_line2(double off, double len)
{
    tu_rng r;
    double a[3] = {100, 200, 1}, b[3], x[3], C[9], Cx[9] = {0}, rej = 0;
    int k;
    tu_seed(&r, 1401);
    b[0] = a[0] + 0.8 * len; b[1] = a[1] + 0.6 * len; b[2] = 1;
    /* the point beyond b, 1.5 segment lengths from a, offset along the normal (−0.6, 0.8) */
    x[0] = a[0] + 1.2 * len - 0.6 * off; x[1] = a[1] + 0.9 * len + 0.8 * off; x[2] = 1;
    cov_euclid(3, SIG, C);
    Cx[0] = 0.3; Cx[1] = Cx[3] = 0.1; Cx[4] = 0.2;
    for (k = 0; k < N_MC; k++) {
        double an[3], bn[3], xn[3], l[3], Cl[9], T, g[2];
        noisy(&r, 3, a, SIG, an);
        noisy(&r, 3, b, SIG, bn);
        /* x with Σx: x + G z, G the Cholesky factor of the 2×2 Σx */
        g[0] = tu_gauss(&r);
        g[1] = tu_gauss(&r);
        xn[0] = x[0] + sqrt(0.3) * g[0];
        xn[1] = x[1] + 0.1 / sqrt(0.3) * g[0] + sqrt(0.2 - 0.01 / 0.3) * g[1];
        xn[2] = 1;
        line_of(an, C, bn, C, l, Cl);
        assert_int_equal(po_test_point_line2(xn, Cx, l, Cl, &T), PO_OK);
        rej += T > CHI2_1;
    }
    return rej / N_MC;
}

static void mc_point_line2_rate(void **state)
{
    double rate = mc_point_line2(0.0, 100.0), weak = mc_point_line2(0.0, 3.0);
    (void)state;
    report("point_line2 (100 px segment, point 50 px beyond)", rate,
           "a 2 px normal offset", mc_point_line2(2.0, 100.0));
    /* weak: first order is reported, not required (measured 3.8%: the line's direction
     * from a 3 px segment at σ = 0.5 is far from linear) */
    report("point_line2 weak (3 px segment, point 1.5 px beyond)", weak, "a 2 px offset",
           mc_point_line2(2.0, 3.0));
    assert_true(rate >= 0.04 && rate <= 0.06);
    assert_true(weak >= 0.02 && weak <= 0.08);
}

/* a random 4×4 covariance G Gᵀ of rank 3 (G 4×3), entries of G ~ N(0, s²) */
static void random_cov4(tu_rng *r, double s, double G[12], double C[16])
{
    int i, j, k;
    for (i = 0; i < 12; i++)
        G[i] = s * tu_gauss(r);
    for (i = 0; i < 4; i++)
        for (j = 0; j < 4; j++) {
            C[4 * i + j] = 0;
            for (k = 0; k < 3; k++)
                C[4 * i + j] += G[3 * i + k] * G[3 * j + k];
        }
}

static double mc_point_plane(double off)
{
    tu_rng r;
    double A[4] = {0.36, 0.48, 0.8, -10}, X[4] = {1, 2, 0, 1}, G[12], CA[16], CX[16], rej = 0;
    int k, i;
    tu_seed(&r, 1402);
    X[2] = (10 - 0.36 * X[0] - 0.48 * X[1]) / 0.8 + off / 0.8;
    random_cov4(&r, 0.01, G, CA);
    cov_euclid(4, 0.05, CX);
    for (k = 0; k < N_MC; k++) {
        double An[4], Xn[4], z[3], T;
        for (i = 0; i < 3; i++)
            z[i] = tu_gauss(&r);
        for (i = 0; i < 4; i++)
            An[i] = A[i] + G[3 * i] * z[0] + G[3 * i + 1] * z[1] + G[3 * i + 2] * z[2];
        noisy(&r, 4, X, 0.05, Xn);
        assert_int_equal(po_test_point_plane(Xn, CX, An, CA, &T), PO_OK);
        rej += T > CHI2_1;
    }
    return rej / N_MC;
}

static void mc_point_plane_rate(void **state)
{
    double rate = mc_point_plane(0.0);
    (void)state;
    report("point_plane", rate, "a 0.2 offset from the plane", mc_point_plane(0.2));
    assert_true(rate >= 0.04 && rate <= 0.06);
}

/* a 3D point on a line through two measured points P, Q (σ each, ΣLL of the join) */
static double mc_point_line3(double off)
{
    tu_rng r;
    double P[4] = {0, 0, 5, 1}, Q[4] = {2, 1, 7, 1}, X[4], C[16], rej = 0;
    int k;
    tu_seed(&r, 1403);
    X[0] = 3; X[1] = 1.5 + off; X[2] = 8; X[3] = 1; /* P + 1.5 (Q − P), then off along y */
    cov_euclid(4, 0.05, C);
    for (k = 0; k < N_MC; k++) {
        double Pn[4], Qn[4], Xn[4], L[6], CL[36], T;
        noisy(&r, 4, P, 0.05, Pn);
        noisy(&r, 4, Q, 0.05, Qn);
        noisy(&r, 4, X, 0.05, Xn);
        line3_of(Pn, C, Qn, C, L, CL);
        assert_int_equal(po_test_point_line3(Xn, C, L, CL, &T), PO_OK);
        rej += T > CHI2_2;
    }
    return rej / N_MC;
}

static void mc_point_line3_rate(void **state)
{
    double rate = mc_point_line3(0.0);
    (void)state;
    report("point_line3", rate, "a 0.3 offset (6 σ of a point)", mc_point_line3(0.3));
    assert_true(rate >= 0.04 && rate <= 0.06);
}

/* two lines through a common point Z, each the join of two measured points */
static double mc_lines_intersect(double off)
{
    tu_rng r;
    double P[4] = {1, 0, 4, 1}, Q[4] = {-1, 0, 6, 1}, R[4] = {0, 1, 5, 1}, S[4] = {0, -1, 5, 1};
    double C[16], rej = 0;
    int k;
    tu_seed(&r, 1404);
    R[0] += off; S[0] += off; /* both lines meet at (0, 0, 5) when off = 0 */
    cov_euclid(4, 0.03, C);
    for (k = 0; k < N_MC; k++) {
        double Pn[4], Qn[4], Rn[4], Sn[4], L[6], CL[36], M[6], CM[36], T;
        noisy(&r, 4, P, 0.03, Pn);
        noisy(&r, 4, Q, 0.03, Qn);
        noisy(&r, 4, R, 0.03, Rn);
        noisy(&r, 4, S, 0.03, Sn);
        line3_of(Pn, C, Qn, C, L, CL);
        line3_of(Rn, C, Sn, C, M, CM);
        assert_int_equal(po_test_lines_intersect(L, CL, M, CM, &T), PO_OK);
        rej += T > CHI2_1;
    }
    return rej / N_MC;
}

static void mc_lines_intersect_rate(void **state)
{
    double rate = mc_lines_intersect(0.0);
    (void)state;
    report("lines_intersect", rate, "lines 0.06 apart (2 σ of a point)",
           mc_lines_intersect(0.06));
    assert_true(rate >= 0.04 && rate <= 0.06);
}

static double mc_points_equal2(double off)
{
    tu_rng r;
    double x[3] = {320, 240, 1}, Cx[9], Cy[9] = {0}, rej = 0;
    int k;
    tu_seed(&r, 1405);
    cov_euclid(3, SIG, Cx);
    Cy[0] = 0.3; Cy[1] = Cy[3] = 0.1; Cy[4] = 0.2;
    for (k = 0; k < N_MC; k++) {
        double xn[3], yn[3], g0, g1, T;
        noisy(&r, 3, x, SIG, xn);
        g0 = tu_gauss(&r);
        g1 = tu_gauss(&r);
        yn[0] = x[0] + off + sqrt(0.3) * g0;
        yn[1] = x[1] + 0.1 / sqrt(0.3) * g0 + sqrt(0.2 - 0.01 / 0.3) * g1;
        yn[2] = 1;
        assert_int_equal(po_test_points_equal2(xn, Cx, yn, Cy, &T), PO_OK);
        rej += T > CHI2_2;
    }
    return rej / N_MC;
}

static void mc_points_equal2_rate(void **state)
{
    double rate = mc_points_equal2(0.0);
    (void)state;
    report("points_equal2", rate, "points 2 px apart in x", mc_points_equal2(2.0));
    assert_true(rate >= 0.04 && rate <= 0.06);
}

/* ---- bad input ---- */

static void bad_input(void **state)
{
    double x[3] = {1, 2, 1}, l[3] = {0, 1, -2.5}, C[9], T = 42.0, Cbad[9], X[4] = {0, 0, 1, 1};
    double A[4] = {0, 0, 1, -2}, L[6], M[6], P[4] = {0, 0, 0, 1}, Q[4] = {1, 0, 0, 1};
    double Z[3] = {0, 0, 0}, CL[36], C4[16];
    (void)state;
    cov_euclid(3, SIG, C);
    cov_euclid(4, SIG, C4);
    po_join_points3(P, Q, L);
    assert_int_equal(po_test_point_line2(NULL, C, l, NULL, &T), PO_EINVAL);
    assert_int_equal(po_test_point_line2(x, C, NULL, NULL, &T), PO_EINVAL);
    assert_int_equal(po_test_point_line2(x, C, l, NULL, NULL), PO_EINVAL);
    /* both certain: Σdd = 0, singular */
    assert_int_equal(po_test_point_line2(x, NULL, l, NULL, &T), PO_EINVAL);
    /* a covariance singular along the gradient: σd² = lᵀΣl = 0 */
    memset(Cbad, 0, sizeof Cbad);
    Cbad[0] = 1.0;
    assert_int_equal(po_test_point_line2(x, Cbad, l, NULL, &T), PO_EINVAL);
    /* non-symmetric */
    memcpy(Cbad, C, sizeof C);
    Cbad[1] = 0.1;
    assert_int_equal(po_test_point_line2(x, Cbad, l, NULL, &T), PO_EINVAL);
    /* indefinite and negative definite */
    memcpy(Cbad, C, sizeof C);
    Cbad[4] = -0.1;
    assert_int_equal(po_test_point_line2(x, Cbad, l, NULL, &T), PO_EINVAL);
    memset(Cbad, 0, sizeof Cbad);
    Cbad[0] = Cbad[4] = Cbad[8] = -1.0;
    assert_int_equal(po_test_point_line2(x, Cbad, l, NULL, &T), PO_EINVAL);
    /* NaN */
    memcpy(Cbad, C, sizeof C);
    Cbad[4] = NAN;
    assert_int_equal(po_test_point_line2(x, Cbad, l, NULL, &T), PO_ENONFINITE);
    x[0] = INFINITY;
    assert_int_equal(po_test_point_line2(x, C, l, NULL, &T), PO_ENONFINITE);
    x[0] = 1.0;
    /* zero entities */
    assert_int_equal(po_test_point_line2(Z, C, l, NULL, &T), PO_EDEGENERATE);
    assert_int_equal(po_test_points_equal2(x, C, Z, C, &T), PO_EDEGENERATE);
    assert_int_equal(po_test_points_equal2(x, NULL, x, NULL, &T), PO_EINVAL);
    assert_int_equal(po_test_point_plane(X, NULL, A, NULL, &T), PO_EINVAL);
    C4[1] = 0.5;
    assert_int_equal(po_test_point_plane(X, C4, A, NULL, &T), PO_EINVAL);
    cov_euclid(4, SIG, C4);
    /* a 6-vector off the Plücker condition is not a line */
    memcpy(M, L, sizeof M);
    M[3] = 1.0;
    assert_int_equal(po_test_point_line3(X, C4, M, NULL, &T), PO_EINVAL);
    assert_int_equal(po_test_lines_intersect(L, NULL, M, NULL, &T), PO_EINVAL);
    /* the same line twice */
    line3_of(P, C4, Q, C4, L, CL);
    assert_int_equal(po_test_lines_intersect(L, CL, L, CL, &T), PO_EDEGENERATE);
    CL[7] = NAN;
    assert_int_equal(po_test_point_line3(X, C4, L, CL, &T), PO_ENONFINITE);
    assert_true(T == 42.0); /* untouched on error */
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(point_line2_value),
        cmocka_unit_test(point_plane_value),
        cmocka_unit_test(point_line3_value),
        cmocka_unit_test(lines_intersect_value),
        cmocka_unit_test(points_equal2_value),
        cmocka_unit_test(mc_point_line2_rate),
        cmocka_unit_test(mc_point_plane_rate),
        cmocka_unit_test(mc_point_line3_rate),
        cmocka_unit_test(mc_lines_intersect_rate),
        cmocka_unit_test(mc_points_equal2_rate),
        cmocka_unit_test(bad_input),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
