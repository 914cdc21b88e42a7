/*
 * The small-kernel template src/la/small_tmpl.h, instantiated here as the library does
 * (N = 3, 4, 9, 27), its results checked another way: L Lᵀ = A and A x = b for the factors,
 * the eigen decompositions against poi_eig_sym and A v = λ v, the null vectors against
 * A v = 0 and poi_svd, and bad input (not positive definite, NaN, a wrong shape).
 */
#include <string.h>

#include "internal.h"
#include "linalg.h"
#include "testutil.h"

#define LA_N 3
#include "small_tmpl.h"
#define LA_N 4
#include "small_tmpl.h"
#define LA_N 9
#include "small_tmpl.h"
#define LA_N 27
#include "small_tmpl.h"

/* A = B Bᵀ + shift I, symmetric positive definite for shift > 0 */
static void spd(tu_rng *r, int n, double shift, double *A)
{
    double B[27 * 27];
    int i, j, k;
    for (i = 0; i < n * n; i++)
        B[i] = tu_uniform(r, -1, 1);
    for (i = 0; i < n; i++)
        for (j = 0; j < n; j++) {
            double s = i == j ? shift : 0.0;
            for (k = 0; k < n; k++)
                s += B[n * i + k] * B[n * j + k];
            A[n * i + j] = s;
        }
}

static void matvec(int n, const double *A, const double *x, double *y)
{
    int i, j;
    for (i = 0; i < n; i++) {
        y[i] = 0.0;
        for (j = 0; j < n; j++)
            y[i] += A[n * i + j] * x[j];
    }
}

static int chol_n(int n, double *A)
{
    return n == 4 ? poi_chol_4(A) : n == 9 ? poi_chol_9(A) : poi_chol_27(A);
}

static void chol_solve_n(int n, const double *G, double *x)
{
    if (n == 4)
        poi_chol_solve_4(G, x);
    else if (n == 9)
        poi_chol_solve_9(G, x);
    else
        poi_chol_solve_27(G, x);
}

/* L Lᵀ = A, the upper triangle holds Lᵀ, A x = b; the same factor as poi_cholesky */
static void chol_factors_and_solves(void **state)
{
    static const int ns[] = {4, 9, 27};
    tu_rng r;
    size_t t;
    (void)state;
    tu_seed(&r, 3);
    for (t = 0; t < 3; t++) {
        int n = ns[t], i, j, k;
        double A[27 * 27], G[27 * 27], H[27 * 27], b[27], x[27], y[27];
        spd(&r, n, 0.1, A);
        memcpy(G, A, sizeof(double) * (size_t)(n * n));
        memcpy(H, A, sizeof(double) * (size_t)(n * n));
        assert_true(chol_n(n, G));
        assert_true(poi_cholesky(n, H));
        for (i = 0; i < n; i++)
            for (j = 0; j <= i; j++) {
                double s = 0.0;
                for (k = 0; k <= j; k++)
                    s += G[n * i + k] * G[n * j + k];
                assert_rel(s, A[n * i + j], 1e-13 * n);
                assert_true(G[n * j + i] == G[n * i + j]); /* Lᵀ mirrored */
                assert_true(G[n * i + j] == H[n * i + j]); /* poi_cholesky's arithmetic */
            }
        for (i = 0; i < n; i++)
            b[i] = x[i] = tu_uniform(&r, -1, 1);
        chol_solve_n(n, G, x);
        matvec(n, A, x, y);
        assert_vec_near(y, b, (size_t)n, 1e-11);
    }
}

/* not positive definite (an indefinite matrix, a NaN, a zero): no factor */
static void chol_rejects_bad_input(void **state)
{
    double A[16], B[81];
    tu_rng r;
    (void)state;
    tu_seed(&r, 4);
    spd(&r, 4, 0.1, A);
    A[15] = -A[15]; /* a negative diagonal entry: indefinite */
    assert_false(poi_chol_4(A));
    spd(&r, 9, 0.0, B);
    B[40] = NAN;
    assert_false(poi_chol_9(B));
    memset(A, 0, sizeof A);
    assert_false(poi_chol_4(A));
}

/* P M Pᵀ = L D Lᵀ with |L_ij| ≤ 1 and pivots in descending order; M x = b; on a singular M
 * the floor keeps the solution finite */
static void ldl_factors_and_solves(void **state)
{
    double M[81], b[9], x[9], y[9];
    poi_ldl_9 f;
    tu_rng r;
    int i, j, k;
    (void)state;
    tu_seed(&r, 5);
    spd(&r, 9, 0.05, M);
    poi_ldl_factor_9(M, 0.0, &f);
    for (i = 0; i < 9; i++) {
        if (i > 0)
            assert_true(f.d[i] <= f.d[i - 1] * (1 + 1e-12));
        for (j = 0; j < 9; j++) {
            double s = 0.0;
            assert_true(fabs(f.L[9 * i + j]) <= 1.0 + 1e-15);
            for (k = 0; k < 9; k++)
                s += f.L[9 * i + k] * f.d[k] * f.L[9 * j + k];
            assert_near(s, M[9 * f.perm[i] + f.perm[j]], 1e-12);
        }
    }
    for (i = 0; i < 9; i++)
        b[i] = tu_uniform(&r, -1, 1);
    poi_ldl_solve_9(&f, b, x);
    matvec(9, M, x, y);
    assert_vec_near(y, b, 9, 1e-11);
    poi_ldl_solve_9(&f, b, b); /* in place */
    assert_vec_near(b, x, 9, 0.0);
    /* rank 8: an exactly singular M, pivots floored */
    {
        double B[81], v[9];
        for (i = 0; i < 81; i++)
            B[i] = tu_uniform(&r, -1, 1);
        for (i = 0; i < 9; i++)
            B[9 * 8 + i] = B[i] + B[9 + i]; /* row 8 = row 0 + row 1 */
        for (i = 0; i < 9; i++)
            for (j = 0; j < 9; j++) {
                M[9 * i + j] = 0.0;
                for (k = 0; k < 9; k++)
                    M[9 * i + j] += B[9 * k + i] * B[9 * k + j]; /* Bᵀ B, rank 8 */
            }
        poi_ldl_factor_9(M, 1e-14, &f);
        for (i = 0; i < 9; i++)
            v[i] = 1.0;
        poi_ldl_solve_9(&f, v, v);
        assert_true(poi_finite(v, 9));
    }
}

/* Jacobi against poi_eig_sym: the same eigenvalues (ascending), the same vectors up to sign,
 * A v = λ v; from a warm start (the answer, slightly rotated) the same result */
static void jacobi_matches_eig_sym(void **state)
{
    double A[81], w[9], V[81], we[9], Z[81], Av[9], W[81];
    tu_rng r;
    int i, n, pass;
    (void)state;
    tu_seed(&r, 6);
    for (pass = 0; pass < 2; pass++) {
        n = pass ? 9 : 4;
        spd(&r, n, 0.0, A);
        A[0] -= 1.0; /* indefinite is fine for Jacobi */
        assert_int_equal(poi_eig_sym(n, A, we, Z), PO_OK);
        if (n == 4)
            poi_jacobi_4(A, NULL, 1e-32, 50, w, V);
        else
            poi_jacobi_9(A, NULL, 1e-32, 50, w, V);
        for (i = 0; i < n; i++) {
            if (i > 0)
                assert_true(w[i - 1] <= w[i]);
            assert_rel(w[i], we[i], 1e-12);
            assert_up_to_scale(V + n * i, Z + n * i, (size_t)n, 1e-10);
            matvec(n, A, V + n * i, Av);
            {
                int j;
                for (j = 0; j < n; j++)
                    assert_near(Av[j], w[i] * V[n * i + j], 1e-12 * (1 + fabs(we[n - 1])));
            }
        }
    }
    /* 4×4 from a warm start: the eigenvectors of a nearby matrix */
    spd(&r, 4, 0.0, A);
    poi_jacobi_4(A, NULL, 1e-33, 30, w, V);
    memcpy(W, V, sizeof(double) * 16);
    A[1] += 1e-3;
    A[4] += 1e-3;
    assert_int_equal(poi_eig_sym(4, A, we, Z), PO_OK);
    poi_jacobi_4(A, W, 1e-33, 30, w, V);
    for (i = 0; i < 4; i++) {
        assert_rel(w[i], we[i], 1e-12);
        assert_up_to_scale(V + 4 * i, Z + 4 * i, 4, 1e-10);
    }
    poi_jacobi_4(A, V, 1e-33, 30, w, V); /* W may alias V */
    for (i = 0; i < 4; i++)
        assert_up_to_scale(V + 4 * i, Z + 4 * i, 4, 1e-10);
}

/* inverse iteration on either factor: the eigenvector of the smallest eigenvalue of
 * poi_eig_sym, λ2's estimate from above and close; failure and no convergence reported */
static void inverse_iteration_smallest(void **state)
{
    double M[27 * 27], G[27 * 27], we[27], Z[27 * 27], v[27], u[27], lam2;
    poi_ldl_9 f;
    tu_rng r;
    int i;
    (void)state;
    tu_seed(&r, 7);
    /* 27×27 Cholesky */
    spd(&r, 27, 1e-3, M);
    assert_int_equal(poi_eig_sym(27, M, we, Z), PO_OK);
    memcpy(G, M, sizeof G);
    assert_true(poi_chol_27(G));
    for (i = 0; i < 27; i++)
        v[i] = sin(1.0 + 0.7 * i);
    poi_scale_unit(v, 27);
    assert_int_equal(poi_inverse_iter_27(poi_chol_step_27, G, v, 500, 1e-28), 1);
    assert_up_to_scale(v, Z, 27, 1e-10);
    assert_rel(poi_quad_27(M, v), we[0], 1e-9);
    for (i = 0; i < 27; i++)
        u[i] = cos(0.3 + 1.3 * i);
    lam2 = poi_lam2_27(M, poi_chol_step_27, G, v, u, 30);
    assert_true(lam2 >= we[1] * (1 - 1e-12) && lam2 < 1.01 * we[1]);
    /* 9×9 pivoted LDLᵀ of M + δI, the start from the last pivot, as smallest_eigvec9 */
    spd(&r, 9, 1e-4, M);
    assert_int_equal(poi_eig_sym(9, M, we, Z), PO_OK);
    memcpy(G, M, sizeof(double) * 81);
    for (i = 0; i < 9; i++)
        G[10 * i] += 1e-15 * 9;
    poi_ldl_factor_9(G, 1e-17, &f);
    memset(v, 0, sizeof(double) * 9);
    v[f.perm[8]] = 1.0;
    assert_int_equal(poi_inverse_iter_9(poi_ldl_step_9, &f, v, 200, 1e-30), 1);
    assert_up_to_scale(v, Z, 9, 1e-12);
    memset(u, 0, sizeof(double) * 9);
    u[f.perm[7]] = 1.0;
    lam2 = poi_lam2_9(M, poi_ldl_step_9, &f, v, u, 20);
    assert_true(lam2 >= we[1] * (1 - 1e-12) && lam2 < 1.01 * we[1]);
    /* the fallback: the full eigensolver */
    {
        double l2 = 0.0, lmax = 0.0;
        assert_int_equal(poi_smallest_eig_9(M, u, &l2, &lmax), PO_OK);
        assert_up_to_scale(u, Z, 9, 1e-12);
        assert_rel(l2, we[1], 1e-12);
        assert_rel(lmax, we[8], 1e-12);
    }
    /* two equal smallest eigenvalues: no convergence in a few steps; tol2 = 0 runs them all */
    memset(M, 0, sizeof(double) * 16);
    M[0] = M[5] = 1.0;
    M[10] = 2.0;
    M[15] = 3.0;
    memcpy(G, M, sizeof(double) * 16);
    assert_true(poi_chol_4(G));
    for (i = 0; i < 4; i++)
        v[i] = 0.5;
    assert_int_equal(poi_inverse_iter_4(poi_chol_step_4, G, v, 3, 1e-26), 0);
    assert_int_equal(poi_inverse_iter_4(poi_chol_step_4, G, v, 3, 0.0), 0);
    /* a factor with a NaN: no vector */
    G[0] = NAN;
    assert_int_equal(poi_inverse_iter_4(poi_chol_step_4, G, v, 3, 1e-26), -1);
    for (i = 0; i < 4; i++)
        u[i] = 1.0;
    assert_true(isnan(poi_lam2_4(M, poi_chol_step_4, G, v, u, 2)));
}

/* null vectors: A v = 0, uᵀ A = 0 of a rank-deficient 3×3; an 8×4 of rank 3; the singular
 * values those of poi_svd; u only for a square matrix */
static void null_vectors(void **state)
{
    double A[9], C[9], s[3], sr[3], v[3] = {0}, u[3] = {0}, Av[3], uA[3];
    double B[32], D[32], sb[4] = {0}, sbr[4], x[4] = {0};
    tu_rng r;
    int i, j;
    (void)state;
    tu_seed(&r, 8);
    for (i = 0; i < 6; i++)
        A[i] = tu_uniform(&r, -1, 1);
    for (i = 0; i < 3; i++)
        A[6 + i] = 2.0 * A[i] - A[3 + i]; /* rank 2 */
    memcpy(C, A, sizeof A);
    assert_int_equal(poi_svd(3, 3, A, sr, NULL, NULL), PO_OK);
    assert_int_equal(poi_nullvec_3(3, C, s, v, u), PO_OK);
    tu_mat3_vec(A, v, Av);
    for (j = 0; j < 3; j++)
        uA[j] = u[0] * A[j] + u[1] * A[3 + j] + u[2] * A[6 + j];
    assert_vec_near(Av, ((double[3]){0, 0, 0}), 3, 1e-14);
    assert_vec_near(uA, ((double[3]){0, 0, 0}), 3, 1e-14);
    assert_near(poi_norm(v, 3), 1.0, 1e-14);
    assert_near(poi_norm(u, 3), 1.0, 1e-14);
    assert_vec_near(s, sr, 3, 1e-14);
    for (i = 0; i < 32; i++)
        B[i] = tu_uniform(&r, -1, 1);
    /* make column 3 = column 0 + column 1: a known null vector (1, 1, 0, −1)/√3 */
    for (i = 0; i < 8; i++)
        B[4 * i + 3] = B[4 * i] + B[4 * i + 1];
    memcpy(D, B, sizeof B);
    assert_int_equal(poi_svd(8, 4, B, sbr, NULL, NULL), PO_OK);
    assert_int_equal(poi_nullvec_4(8, D, sb, x, NULL), PO_OK);
    assert_up_to_scale(x, ((double[4]){1, 1, 0, -1}), 4, 1e-12);
    assert_vec_near(sb, sbr, 4, 1e-14);
    assert_int_equal(poi_nullvec_4(8, D, sb, x, u), PO_EINVAL); /* u needs m = N */
}

/* the adjugate: adj(A) A = det(A) I; the 4×4 null vector by it: A X = 0 for rank 3 (the
 * vector of poi_nullvec_4), none for rank 2 */
static void adjugate_null_vector(void **state)
{
    double A[16], J[16], B[16], X[4], Y[4], s[4], AX[4], det;
    tu_rng r;
    int i, j, k;
    (void)state;
    tu_seed(&r, 10);
    for (i = 0; i < 16; i++)
        A[i] = tu_uniform(&r, -1, 1);
    poi_adj_4(A, J);
    det = 0.0;
    for (j = 0; j < 4; j++)
        det += A[j] * J[4 * j]; /* row 0 of A times column 0 of adj(A) */
    for (i = 0; i < 4; i++)
        for (j = 0; j < 4; j++) {
            double t = 0.0;
            for (k = 0; k < 4; k++)
                t += J[4 * i + k] * A[4 * k + j];
            assert_near(t, i == j ? det : 0.0, 1e-13);
        }
    for (i = 0; i < 4; i++) /* column 3 = column 0 − 2 column 1: rank 3 */
        A[4 * i + 3] = A[4 * i] - 2.0 * A[4 * i + 1];
    assert_true(poi_nullvec_adj_4(A, X));
    matvec(4, A, X, AX);
    assert_vec_near(AX, ((double[4]){0, 0, 0, 0}), 4, 1e-13 * poi_norm(X, 4));
    memcpy(B, A, sizeof A);
    assert_int_equal(poi_nullvec_4(4, B, s, Y, NULL), PO_OK);
    assert_up_to_scale(X, Y, 4, 1e-12);
    for (i = 0; i < 4; i++) /* column 2 = column 0 + column 1 as well: rank 2 */
        A[4 * i + 2] = A[4 * i] + A[4 * i + 1];
    assert_false(poi_nullvec_adj_4(A, X));
}

/* vᵀ M v and aᵀ b against the written-out sums */
static void quadratic_form(void **state)
{
    double M[16], v[4] = {1, -2, 0.5, 3}, q = 0.0, Mv[4];
    tu_rng r;
    int i;
    (void)state;
    tu_seed(&r, 9);
    for (i = 0; i < 16; i++)
        M[i] = tu_uniform(&r, -1, 1);
    matvec(4, M, v, Mv);
    for (i = 0; i < 4; i++)
        q += v[i] * Mv[i];
    assert_rel(poi_quad_4(M, v), q, 1e-15);
    assert_rel(poi_dot_4(v, Mv), q, 1e-15);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(chol_factors_and_solves),
        cmocka_unit_test(chol_rejects_bad_input),
        cmocka_unit_test(ldl_factors_and_solves),
        cmocka_unit_test(jacobi_matches_eig_sym),
        cmocka_unit_test(inverse_iteration_smallest),
        cmocka_unit_test(null_vectors),
        cmocka_unit_test(adjugate_null_vector),
        cmocka_unit_test(quadratic_form),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
