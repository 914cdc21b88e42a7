/* EN §2: the identities of join, meet, A(X), B(L), incidence and conditioning. */
#include <string.h>

#include "porient.h"
#include "testutil.h"

#define N_RANDOM 200

static void rand_vec(tu_rng *r, double *v, int n)
{
    int i;
    for (i = 0; i < n; i++)
        v[i] = tu_uniform(r, -2, 2);
}

static void matvec(const double *M, int m, int n, const double *x, double *y)
{
    int i, j;
    for (i = 0; i < m; i++) {
        y[i] = 0;
        for (j = 0; j < n; j++)
            y[i] += M[i * n + j] * x[j];
    }
}

/* numerical rank of a small row-major matrix by Gaussian elimination with pivoting */
static int rank_of(const double *Min, int m, int n, double tol)
{
    double M[64];
    int r = 0, c, i, j;
    memcpy(M, Min, sizeof(double) * (size_t)(m * n));
    for (c = 0; c < n && r < m; c++) {
        int p = r;
        for (i = r + 1; i < m; i++)
            if (fabs(M[i * n + c]) > fabs(M[p * n + c]))
                p = i;
        if (fabs(M[p * n + c]) <= tol)
            continue;
        for (j = 0; j < n; j++) {
            double t = M[r * n + j];
            M[r * n + j] = M[p * n + j];
            M[p * n + j] = t;
        }
        for (i = r + 1; i < m; i++) {
            double f = M[i * n + c] / M[r * n + c];
            for (j = 0; j < n; j++)
                M[i * n + j] -= f * M[r * n + j];
        }
        r++;
    }
    return r;
}

static void join2_meet2_cross(void **state)
{
    double x[3] = {1, 2, 1}, y[3] = {3, -1, 1}, l[3], m[3] = {0, 1, -0.5}, p[3];
    (void)state;
    po_join_points2(x, y, l);
    /* the line through both points: incidence xᵀ l = 0 */
    assert_near(l[0] * x[0] + l[1] * x[1] + l[2] * x[2], 0, 1e-15);
    assert_near(l[0] * y[0] + l[1] * y[1] + l[2] * y[2], 0, 1e-15);
    assert_true(po_incident_point_line2(x, l, 1e-14));
    po_meet_lines2(l, m, p);
    assert_true(po_incident_point_line2(p, l, 1e-14));
    assert_true(po_incident_point_line2(p, m, 1e-14));
    /* the meet of y = 0.5 (m) and l: Euclidean check */
    assert_int_equal(po_normalize_euclidean(3, p), PO_OK);
    assert_near(p[1], 0.5, 1e-14);
    /* two parallel lines meet at infinity */
    {
        double a[3] = {1, 2, 3}, b[3] = {2, 4, -1}, q[3];
        po_meet_lines2(a, b, q);
        assert_near(q[2], 0, 1e-15);
        assert_int_equal(po_normalize_euclidean(3, q), PO_EDEGENERATE);
    }
}

static void join3_euclidean_meaning(void **state)
{
    /* §2: for X4 = Y4 = 1, (L1..L3) = Y − X and (L4..L6) = X × Y */
    double X[4] = {1, 2, 3, 1}, Y[4] = {-2, 0.5, 4, 1}, L[6];
    (void)state;
    po_join_points3(X, Y, L);
    assert_near(L[0], -3, 0); assert_near(L[1], -1.5, 0); assert_near(L[2], 1, 0);
    assert_near(L[3], 2 * 4 - 3 * 0.5, 1e-15);
    assert_near(L[4], 3 * -2 - 1 * 4, 1e-15);
    assert_near(L[5], 1 * 0.5 - 2 * -2, 1e-15);
    assert_near(po_line_plucker(L), 0, 1e-14);
}

static void join_matrix_point_identities(void **state)
{
    tu_rng r;
    int t;
    (void)state;
    tu_seed(&r, 1);
    for (t = 0; t < N_RANDOM; t++) {
        double X[4], Y[4], A[24], AX[6], L[6], L2[6], Lm[6], AY[24], zero[6] = {0};
        int i;
        rand_vec(&r, X, 4);
        rand_vec(&r, Y, 4);
        if (t % 10 == 0)
            X[3] = 0; /* point at infinity */
        po_join_matrix_point(X, A);
        matvec(A, 6, 4, X, AX);
        assert_vec_near(AX, zero, 6, 1e-15); /* A(X) X = 0 */
        assert_int_equal(rank_of(A, 6, 4, 1e-12), 3);
        po_join_points3(X, Y, L);
        matvec(A, 6, 4, Y, L2);
        assert_vec_near(L, L2, 6, 1e-14); /* X ∧ Y = A(X) Y */
        po_join_matrix_point(Y, AY);
        matvec(AY, 6, 4, X, Lm);
        for (i = 0; i < 6; i++)
            Lm[i] = -Lm[i];
        assert_vec_near(L, Lm, 6, 1e-14); /* = −A(Y) X */
        assert_near(po_line_plucker(L), 0, 1e-13);
    }
}

static void join_matrix_line_identities(void **state)
{
    tu_rng r;
    int t;
    (void)state;
    tu_seed(&r, 2);
    for (t = 0; t < N_RANDOM; t++) {
        double X[4], Y[4], Z[4], L[6], Lb[6], B[16], Bb[16], BB[16], zero[16] = {0};
        double A1[4], A2[4], BX[4];
        int i, j, k;
        rand_vec(&r, X, 4);
        rand_vec(&r, Y, 4);
        rand_vec(&r, Z, 4);
        if (t % 7 == 0)
            X[0] = X[1] = X[2] = 0; /* a line through the origin */
        po_join_points3(X, Y, L);
        po_line_dual(L, Lb);
        po_join_matrix_line(L, B);
        po_join_matrix_line(Lb, Bb);
        for (i = 0; i < 4; i++)
            for (j = 0; j < 4; j++) {
                BB[4 * i + j] = 0;
                for (k = 0; k < 4; k++)
                    BB[4 * i + j] += Bb[4 * i + k] * B[4 * k + j];
            }
        assert_vec_near(BB, zero, 16, 1e-13); /* B(L̄) B(L) = 0 */
        assert_int_equal(rank_of(B, 4, 4, 1e-10), 2);
        /* X ∧ L = −B(L) X = Aᵀ(X) L̄ (plane through a third point and the line) */
        po_join_point_line(Z, L, A1);
        matvec(B, 4, 4, Z, BX);
        for (i = 0; i < 4; i++)
            A2[i] = -BX[i];
        assert_vec_near(A1, A2, 4, 1e-13);
        {
            double AZ[24];
            po_join_matrix_point(Z, AZ);
            for (i = 0; i < 4; i++) {
                A2[i] = 0;
                for (k = 0; k < 6; k++)
                    A2[i] += AZ[6 * 0 + k * 4 + i] * Lb[k];
            }
            assert_vec_near(A1, A2, 4, 1e-13);
        }
        /* the plane contains Z, X and Y */
        assert_true(po_incident_point_plane(Z, A1, 1e-13));
        assert_true(po_incident_point_plane(X, A1, 1e-13));
        assert_true(po_incident_point_plane(Y, A1, 1e-13));
        /* the points lie on the line, Z (generic) does not */
        assert_true(po_incident_point_line3(X, L, 1e-13));
        assert_true(po_incident_point_line3(Y, L, 1e-13));
        assert_false(po_incident_point_line3(Z, L, 1e-6));
    }
}

static void meet_line_plane_and_duality(void **state)
{
    tu_rng r;
    int t;
    (void)state;
    tu_seed(&r, 3);
    for (t = 0; t < N_RANDOM; t++) {
        double A[4], Bp[4], C[4], L[6], X[4], X2[4], Lb[6], Bm[16], Ap[24];
        int i, k;
        rand_vec(&r, A, 4);
        rand_vec(&r, Bp, 4);
        rand_vec(&r, C, 4);
        po_meet_planes(A, Bp, L);
        assert_near(po_line_plucker(L), 0, 1e-13);
        po_meet_line_plane(L, C, X);
        /* the point lies on all three planes: duality of join and meet */
        assert_true(po_incident_point_plane(X, A, 1e-13));
        assert_true(po_incident_point_plane(X, Bp, 1e-13));
        assert_true(po_incident_point_plane(X, C, 1e-13));
        assert_true(po_incident_point_line3(X, L, 1e-13));
        /* X = Aᵀ(C) L = −B(L̄) C */
        po_line_dual(L, Lb);
        po_join_matrix_line(Lb, Bm);
        for (i = 0; i < 4; i++) {
            X2[i] = 0;
            for (k = 0; k < 4; k++)
                X2[i] -= Bm[4 * i + k] * C[k];
        }
        assert_vec_near(X, X2, 4, 1e-13);
        po_join_matrix_point(C, Ap);
        for (i = 0; i < 4; i++) {
            X2[i] = 0;
            for (k = 0; k < 6; k++)
                X2[i] += Ap[4 * k + i] * L[k];
        }
        assert_vec_near(X, X2, 4, 1e-13);
        /* B(L) = A Bᵀ − B Aᵀ for L = A ∩ B (§2) */
        {
            double BL[16], M[16];
            int j;
            po_join_matrix_line(L, BL);
            for (i = 0; i < 4; i++)
                for (j = 0; j < 4; j++)
                    M[4 * i + j] = A[i] * Bp[j] - Bp[i] * A[j];
            assert_vec_near(BL, M, 16, 1e-13);
        }
    }
}

/* The line intersection condition (1) in its three forms, for meeting and skew lines. */
static void line_intersection_three_forms(void **state)
{
    tu_rng r;
    int t;
    (void)state;
    tu_seed(&r, 4);
    for (t = 0; t < N_RANDOM; t++) {
        double X1[4], X2[4], X3[4], X4[4], L[6], M[6], Lb[6], A[4], Bp[4];
        double lm = 0, d, bil = 0;
        int i, j, meet = t % 2 == 0;
        rand_vec(&r, X1, 4);
        rand_vec(&r, X2, 4);
        rand_vec(&r, X3, 4);
        rand_vec(&r, X4, 4);
        if (meet) /* X4 on the line X1 X2 + X3: put it in the plane of X1, X2, X3 */
            for (i = 0; i < 4; i++)
                X4[i] = 0.3 * X1[i] - 1.7 * X2[i] + 0.9 * X3[i];
        po_join_points3(X1, X2, L);
        po_join_points3(X3, X4, M);
        /* form 0: ⟨L, M⟩ = Lᵀ M̄ */
        po_line_dual(M, Lb);
        for (i = 0; i < 6; i++)
            lm += L[i] * Lb[i];
        /* form 1: |X1, X2, X3, X4| = 0, by the 2×2 minors (Laplace) */
        {
            double a[16];
            double s1, s2;
            memcpy(a, X1, 32); memcpy(a + 4, X2, 32); memcpy(a + 8, X3, 32); memcpy(a + 12, X4, 32);
            s1 = (a[0] * a[5] - a[1] * a[4]) * (a[10] * a[15] - a[11] * a[14]) -
                 (a[0] * a[6] - a[2] * a[4]) * (a[9] * a[15] - a[11] * a[13]) +
                 (a[0] * a[7] - a[3] * a[4]) * (a[9] * a[14] - a[10] * a[13]);
            s2 = (a[1] * a[6] - a[2] * a[5]) * (a[8] * a[15] - a[11] * a[12]) -
                 (a[1] * a[7] - a[3] * a[5]) * (a[8] * a[14] - a[10] * a[12]) +
                 (a[2] * a[7] - a[3] * a[6]) * (a[8] * a[13] - a[9] * a[12]);
            d = s1 + s2;
        }
        /* form 2: M as the meet of two planes through it, Xᵀ (A Bᵀ − B Aᵀ) Y */
        {
            double P1[4], P2[4], Q[4] = {0.3, -1, 2, 0.7}, Q2[4] = {-1, 0.2, 0.5, 1.1};
            po_join_point_line(Q, M, P1);
            po_join_point_line(Q2, M, P2);
            memcpy(A, P1, sizeof A);
            memcpy(Bp, P2, sizeof Bp);
            for (i = 0; i < 4; i++)
                for (j = 0; j < 4; j++)
                    bil += X1[i] * (A[i] * Bp[j] - Bp[i] * A[j]) * X2[j];
        }
        if (meet) {
            assert_near(lm, 0, 1e-12);
            assert_near(d, 0, 1e-12);
            assert_near(bil, 0, 1e-11);
            assert_true(po_lines_intersect(L, M, 1e-12));
        } else {
            /* all three forms are proportional: −Lᵀ M̄ = |X1 X2 X3 X4| */
            assert_rel(-lm, d, 1e-10);
            assert_true(fabs(bil) > 1e-9);
            assert_false(po_lines_intersect(L, M, 1e-9));
        }
    }
}

static void skew_is_cross(void **state)
{
    double x[3] = {0.3, -2, 1.5}, y[3] = {4, 1, -1}, S[9], a[3], b[3];
    (void)state;
    po_skew(x, S);
    matvec(S, 3, 3, y, a);
    po_join_points2(x, y, b);
    assert_vec_near(a, b, 3, 1e-15);
    assert_near(S[0] + S[4] + S[8], 0, 0);
    assert_near(S[1], -S[3], 0);
}

static void normalize_codes(void **state)
{
    double v[4] = {3, 0, 4, 0}, z[3] = {0, 0, 0}, bad[2] = {1, NAN};
    (void)state;
    assert_int_equal(po_normalize(4, v), PO_OK);
    assert_near(v[0], 0.6, 1e-16);
    assert_near(v[2], 0.8, 1e-16);
    assert_int_equal(po_normalize(3, z), PO_EDEGENERATE);
    assert_int_equal(po_normalize(2, bad), PO_ENONFINITE);
    assert_int_equal(po_normalize(0, v), PO_EINVAL);
    assert_int_equal(po_normalize(4, NULL), PO_EINVAL);
    {
        double h[4] = {2, 4, 6, 2};
        assert_int_equal(po_normalize_euclidean(4, h), PO_OK);
        assert_near(h[0], 1, 0); assert_near(h[1], 2, 0); assert_near(h[2], 3, 0);
        assert_near(h[3], 1, 0);
        h[3] = 0;
        assert_int_equal(po_normalize_euclidean(4, h), PO_EDEGENERATE);
        assert_int_equal(po_normalize_euclidean(4, NULL), PO_EINVAL);
        h[0] = INFINITY;
        assert_int_equal(po_normalize_euclidean(4, h), PO_ENONFINITE);
    }
    /* huge homogeneous coordinates do not overflow */
    {
        double h[3] = {1e200, 1e200, 1e200};
        assert_int_equal(po_normalize(3, h), PO_OK);
        assert_near(h[0], 1 / sqrt(3.0), 1e-15);
    }
}

static void incidence_tolerance_and_bad_vectors(void **state)
{
    double x[3] = {1, 1, 1}, l[3] = {1, -1, 1e-9}, zero[3] = {0, 0, 0}, nan3[3] = {NAN, 0, 1};
    (void)state;
    assert_true(po_incident_point_line2(x, l, 1e-8));
    assert_false(po_incident_point_line2(x, l, 1e-11));
    assert_false(po_incident_point_line2(zero, l, 1));
    assert_false(po_incident_point_line2(nan3, l, 1));
    /* scale invariance */
    {
        double xs[3] = {1e9, 1e9, 1e9};
        assert_true(po_incident_point_line2(xs, l, 1e-8));
    }
}

static void conditioning_moves_and_scales(void **state)
{
    tu_rng r;
    double x[3 * 50], X[4 * 50], T[9], T3[16];
    double cx = 0, cy = 0, ss = 0, c3[3] = {0}, ss3 = 0;
    int i, k;
    (void)state;
    tu_seed(&r, 5);
    for (i = 0; i < 50; i++) {
        double w = tu_uniform(&r, 0.5, 2);
        x[3 * i] = w * tu_uniform(&r, 0, 768);
        x[3 * i + 1] = w * tu_uniform(&r, 0, 576);
        x[3 * i + 2] = w;
        for (k = 0; k < 3; k++)
            X[4 * i + k] = -w * tu_uniform(&r, 100, 200);
        X[4 * i + 3] = -w;
    }
    x[3 * 7 + 2] = 0; /* a point at infinity is ignored */
    assert_int_equal(po_conditioning2(50, x, T), PO_OK);
    for (i = 0; i < 50; i++) {
        double u[3];
        if (i == 7)
            continue;
        matvec(T, 3, 3, x + 3 * i, u);
        cx += u[0] / u[2];
        cy += u[1] / u[2];
        ss += (u[0] * u[0] + u[1] * u[1]) / (u[2] * u[2]);
    }
    assert_near(cx / 49, 0, 1e-12);
    assert_near(cy / 49, 0, 1e-12);
    assert_near(sqrt(ss / 49), sqrt(2.0), 1e-12);
    assert_int_equal(po_conditioning3(50, X, T3), PO_OK);
    for (i = 0; i < 50; i++) {
        double u[4];
        matvec(T3, 4, 4, X + 4 * i, u);
        for (k = 0; k < 3; k++) {
            c3[k] += u[k] / u[3];
            ss3 += u[k] * u[k] / (u[3] * u[3]);
        }
    }
    for (k = 0; k < 3; k++)
        assert_near(c3[k] / 50, 0, 1e-12);
    assert_near(sqrt(ss3 / 50), sqrt(3.0), 1e-12);
}

static void conditioning_bad_input(void **state)
{
    double x[6] = {1, 2, 1, 1, 2, 1}, T[9], inf[6] = {0, 0, 0, 1, 0, 0};
    (void)state;
    assert_int_equal(po_conditioning2(2, x, T), PO_EDEGENERATE); /* coincident points */
    assert_int_equal(po_conditioning2(0, x, T), PO_ETOOFEW);
    assert_int_equal(po_conditioning2(2, NULL, T), PO_EINVAL);
    assert_int_equal(po_conditioning2(2, x, NULL), PO_EINVAL);
    assert_int_equal(po_conditioning2(2, inf, T), PO_ETOOFEW); /* all at infinity */
    x[4] = NAN;
    assert_int_equal(po_conditioning2(2, x, T), PO_ENONFINITE);
    {
        double X[4] = {1, 2, 3, 1}, T3[16];
        assert_int_equal(po_conditioning3(1, X, T3), PO_EDEGENERATE);
        assert_int_equal(po_conditioning3(1, NULL, T3), PO_EINVAL);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(join2_meet2_cross),
        cmocka_unit_test(join3_euclidean_meaning),
        cmocka_unit_test(join_matrix_point_identities),
        cmocka_unit_test(join_matrix_line_identities),
        cmocka_unit_test(meet_line_plane_and_duality),
        cmocka_unit_test(line_intersection_three_forms),
        cmocka_unit_test(skew_is_cross),
        cmocka_unit_test(normalize_codes),
        cmocka_unit_test(incidence_tolerance_and_bad_vectors),
        cmocka_unit_test(conditioning_moves_and_scales),
        cmocka_unit_test(conditioning_bad_input),
    };
    return cmocka_run_group_tests_name("geometry", tests, NULL, NULL);
}
