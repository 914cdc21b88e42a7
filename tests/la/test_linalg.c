/* The private linear algebra layer, tested on its own (linked statically). */
#include <string.h>

#include "internal.h"
#include "linalg.h"
#include "testutil.h"

static void rand_mat(tu_rng *r, double *A, int n)
{
    int i;
    for (i = 0; i < n; i++)
        A[i] = tu_uniform(r, -1, 1);
}

static void svd_reconstructs(void **state)
{
    tu_rng r;
    int dims[][2] = {{3, 3}, {9, 9}, {7, 9}, {12, 12}, {27, 27}, {20, 12}, {2, 5}};
    size_t t;
    (void)state;
    tu_seed(&r, 11);
    for (t = 0; t < sizeof dims / sizeof dims[0]; t++) {
        int m = dims[t][0], n = dims[t][1], mn = m < n ? m : n, i, j, k;
        double A[27 * 27], s[27], U[27 * 27], Vt[27 * 27];
        rand_mat(&r, A, m * n);
        assert_int_equal(poi_svd(m, n, A, s, U, Vt), PO_OK);
        for (k = 1; k < mn; k++)
            assert_true(s[k - 1] >= s[k]);
        for (i = 0; i < m; i++)
            for (j = 0; j < n; j++) {
                double a = 0;
                for (k = 0; k < mn; k++)
                    a += U[i * m + k] * s[k] * Vt[k * n + j];
                assert_near(a, A[i * n + j], 1e-13);
            }
        /* Vt orthogonal */
        for (i = 0; i < n; i++)
            for (j = 0; j < n; j++) {
                double d = 0;
                for (k = 0; k < n; k++)
                    d += Vt[i * n + k] * Vt[j * n + k];
                assert_near(d, i == j ? 1 : 0, 1e-13);
            }
    }
    assert_int_equal(poi_svd(28, 3, NULL, NULL, NULL, NULL), PO_EINVAL);
}

/* poi_svd_inplace: the singular values and vectors of poi_svd (tall, square and wide shapes:
 * the tall ones are transposed in place), the null space of a rank-deficient matrix */
static void svd_inplace_matches_svd(void **state)
{
    tu_rng r;
    int dims[][2] = {{3, 3}, {27, 27}, {27, 15}, {20, 12}, {8, 4}, {18, 18}, {7, 9}, {2, 5},
                     {27, 26}, {5, 27}};
    size_t t;
    (void)state;
    tu_seed(&r, 21);
    for (t = 0; t < sizeof dims / sizeof dims[0]; t++) {
        int m = dims[t][0], n = dims[t][1], mn = m < n ? m : n, i, j, k;
        double A[27 * 27], W[27 * 27], s[27], s2[27], Vt[27 * 27], V2[27 * 27], U[27 * 27];
        rand_mat(&r, A, m * n);
        if (m >= n) /* rank n − 1: the last column a combination of two others */
            for (i = 0; i < m; i++)
                A[i * n + n - 1] = 0.5 * A[i * n] - 2.0 * A[i * n + 1];
        assert_int_equal(poi_svd(m, n, A, s, NULL, Vt), PO_OK);
        memcpy(W, A, sizeof(double) * (size_t)(m * n));
        assert_int_equal(poi_svd_inplace(m, n, W, s2, NULL, V2), PO_OK);
        for (k = 0; k < mn; k++)
            assert_near(s2[k], s[k], 1e-13);
        /* the vectors of the nonzero singular values, up to sign; all rows orthonormal */
        for (k = 0; k < (m >= n ? n - 1 : m); k++)
            assert_up_to_scale(V2 + k * n, Vt + k * n, (size_t)n, 1e-11);
        for (i = 0; i < n; i++)
            for (j = 0; j < n; j++) {
                double d = 0;
                for (k = 0; k < n; k++)
                    d += V2[i * n + k] * V2[j * n + k];
                assert_near(d, i == j ? 1 : 0, 1e-13);
            }
        /* the last row spans the null space: A v = 0 */
        for (i = 0; i < m; i++) {
            double d = 0;
            for (j = 0; j < n; j++)
                d += A[i * n + j] * V2[(n - 1) * n + j];
            assert_near(d, 0, 1e-13);
        }
        /* without vectors: the same singular values */
        memcpy(W, A, sizeof(double) * (size_t)(m * n));
        assert_int_equal(poi_svd_inplace(m, n, W, s2, NULL, NULL), PO_OK);
        for (k = 0; k < mn; k++)
            assert_near(s2[k], s[k], 1e-13);
        /* with U and Vt: A = U diag(s) Vt */
        memcpy(W, A, sizeof(double) * (size_t)(m * n));
        assert_int_equal(poi_svd_inplace(m, n, W, s2, U, V2), PO_OK);
        for (i = 0; i < m; i++)
            for (j = 0; j < n; j++) {
                double a = 0;
                for (k = 0; k < mn; k++)
                    a += U[i * m + k] * s2[k] * V2[k * n + j];
                assert_near(a, A[i * n + j], 1e-13);
            }
    }
    {
        double A[4] = {1, 2, 3, 4}, s[2];
        assert_int_equal(poi_svd_inplace(28, 3, A, s, NULL, NULL), PO_EINVAL);
        assert_int_equal(poi_svd_inplace(2, 2, NULL, s, NULL, NULL), PO_EINVAL);
        assert_int_equal(poi_svd_inplace(2, 2, A, NULL, NULL, NULL), PO_EINVAL);
    }
}

/* NaN or Inf anywhere in A: PO_ENONFINITE before the kernel runs, from both back ends
 * (LAPACK's dgesvd can iterate forever on NaN), outputs untouched */
static void svd_refuses_nonfinite(void **state)
{
    static const int shape[][2] = {{3, 3}, {8, 4}, {4, 9}, {27, 27}};
    const double bad[3] = {NAN, INFINITY, -INFINITY};
    double A[27 * 27], W[27 * 27], s[27];
    tu_rng r;
    size_t k, b, i;
    (void)state;
    tu_seed(&r, 23);
    for (k = 0; k < sizeof shape / sizeof shape[0]; k++) {
        const int m = shape[k][0], n = shape[k][1];
        for (b = 0; b < 3; b++) {
            size_t at = (b * 7 + k) % (size_t)(m * n);
            rand_mat(&r, A, m * n);
            A[at] = bad[b];
            for (i = 0; i < 27; i++)
                s[i] = 42.0;
            assert_int_equal(poi_svd(m, n, A, s, NULL, NULL), PO_ENONFINITE);
            memcpy(W, A, sizeof(double) * (size_t)(m * n));
            assert_int_equal(poi_svd_inplace(m, n, W, s, NULL, NULL), PO_ENONFINITE);
            for (i = 0; i < 27; i++)
                assert_true(s[i] == 42.0);
            /* the finite matrix decomposes, so the refusal is the non-finite entry's */
            A[at] = 0.5;
            assert_int_equal(poi_svd(m, n, A, s, NULL, NULL), PO_OK);
        }
    }
}

static void eig_sym_decomposes(void **state)
{
    tu_rng r;
    double A[12 * 12], w[12], Z[12 * 12];
    int i, j, k, n = 12;
    (void)state;
    tu_seed(&r, 13);
    for (i = 0; i < n; i++)
        for (j = 0; j <= i; j++)
            A[i * n + j] = A[j * n + i] = tu_uniform(&r, -1, 1);
    assert_int_equal(poi_eig_sym(n, A, w, Z), PO_OK);
    for (k = 1; k < n; k++)
        assert_true(w[k - 1] <= w[k]);
    for (k = 0; k < n; k++)
        for (i = 0; i < n; i++) {
            double a = 0;
            for (j = 0; j < n; j++)
                a += A[i * n + j] * Z[k * n + j];
            assert_near(a, w[k] * Z[k * n + i], 1e-13);
        }
}

static void rq3_factors(void **state)
{
    tu_rng r;
    int t;
    (void)state;
    tu_seed(&r, 14);
    for (t = 0; t < 100; t++) {
        double M[9], K[9], Q[9], KQ[9], QQt[9], I[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
        int i, j, k;
        rand_mat(&r, M, 9);
        poi_rq3(M, K, Q);
        poi_matmul(3, 3, 3, K, Q, KQ);
        assert_vec_near(KQ, M, 9, 1e-14);
        assert_near(K[3], 0, 0); assert_near(K[6], 0, 0); assert_near(K[7], 0, 0);
        assert_true(K[0] >= 0 && K[4] >= 0);
        for (i = 0; i < 3; i++)
            for (j = 0; j < 3; j++) {
                QQt[3 * i + j] = 0;
                for (k = 0; k < 3; k++)
                    QQt[3 * i + j] += Q[3 * i + k] * Q[3 * j + k];
            }
        assert_vec_near(QQt, I, 9, 1e-14);
        assert_near(poi_det3(Q), 1, 1e-14);
        assert_true(K[8] * poi_det3(M) >= 0);
    }
}

static void solve_small(void **state)
{
    double A[9] = {2, 1, 0, 1, 3, 1, 0, 1, 4}, b[3] = {3, 5, 5};
    double S[9] = {1, 2, 3, 2, 4, 6, 0, 1, 1}, c[3] = {1, 2, 3};
    (void)state;
    assert_int_equal(poi_solve(3, A, b), PO_OK);
    assert_near(b[0], 1, 1e-15); assert_near(b[1], 1, 1e-15); assert_near(b[2], 1, 1e-15);
    assert_int_equal(poi_solve(3, S, c), PO_EDEGENERATE);
}

/* Cholesky: A = B Bᵀ + I (24×24, SPD), x = A⁻¹ b checked by the residual and against
 * poi_solve (LU); a singular and an indefinite matrix are refused */
static void cholesky_solves(void **state)
{
    enum { N = 24 };
    static double B[N * N], A[N * N], G[N * N], LU[N * N];
    double b[N], x[N], y[N], r = 0.0;
    tu_rng rng;
    int i, j, k;
    (void)state;
    tu_seed(&rng, 31);
    rand_mat(&rng, B, N * N);
    rand_mat(&rng, b, N);
    for (i = 0; i < N; i++)
        for (j = 0; j < N; j++) {
            double s = i == j ? 1.0 : 0.0;
            for (k = 0; k < N; k++)
                s += B[N * i + k] * B[N * j + k];
            A[N * i + j] = s;
        }
    memcpy(G, A, sizeof A);
    memcpy(LU, A, sizeof A);
    memcpy(x, b, sizeof b);
    memcpy(y, b, sizeof b);
    assert_int_equal(poi_cholesky(N, G), 1);
    for (i = 0; i < N; i++) /* the upper triangle is left as it was */
        for (j = i + 1; j < N; j++)
            assert_true(G[N * i + j] == A[N * i + j]);
    poi_cholesky_solve(N, G, x);
    for (i = 0; i < N; i++) {
        double s = -b[i];
        for (j = 0; j < N; j++)
            s += A[N * i + j] * x[j];
        r = fmax(r, fabs(s));
    }
    assert_true(r < 1e-10);
    assert_int_equal(poi_solve(N, LU, y), PO_OK);
    assert_vec_near(x, y, N, 1e-10);
    memset(G, 0, sizeof G); /* singular: zero */
    assert_int_equal(poi_cholesky(N, G), 0);
    memcpy(G, A, sizeof A);
    G[N * 3 + 3] = -1.0; /* indefinite */
    assert_int_equal(poi_cholesky(N, G), 0);
}

static void qr_accumulation_equals_svd(void **state)
{
    tu_rng r;
    poi_qr q;
    static double A[400 * 12];
    double v[12], w[12], sv[12], sw[12], Vt[144];
    int i;
    (void)state;
    tu_seed(&r, 15);
    rand_mat(&r, A, 400 * 12);
    /* scale one column down to give a small singular value */
    for (i = 0; i < 400; i++)
        A[12 * i + 5] = 1e-3 * A[12 * i + 5] + 1e-4 * A[12 * i + 2];
    poi_qr_init(&q, 12);
    for (i = 0; i < 400; i++)
        poi_qr_add(&q, A + 12 * i);
    assert_int_equal(poi_svd(12, 12, q.R, sv, NULL, Vt), PO_OK);
    memcpy(v, Vt + 11 * 12, sizeof v); /* the null vector of R, that of the rows */
    { /* poi_qr_add_inplace: the same factor, bit for bit, the row consumed */
        static poi_qr q2;
        double row[12];
        poi_qr_init(&q2, 12);
        for (i = 0; i < 400; i++) {
            memcpy(row, A + 12 * i, sizeof row);
            poi_qr_add_inplace(&q2, row);
        }
        assert_memory_equal(q2.R, q.R, sizeof(double) * 144);
        assert_int_equal(q2.rows, 400);
    }
    /* reference: the SVD of the normal matrix AᵀA, whose eigenvectors are the same */
    {
        double N[144], ev[12], Z[144];
        int j, k;
        memset(N, 0, sizeof N);
        for (i = 0; i < 400; i++)
            for (j = 0; j < 12; j++)
                for (k = 0; k < 12; k++)
                    N[12 * j + k] += A[12 * i + j] * A[12 * i + k];
        assert_int_equal(poi_eig_sym(12, N, ev, Z), PO_OK);
        memcpy(w, Z, sizeof w);
        for (k = 0; k < 12; k++)
            sw[k] = sqrt(fmax(ev[11 - k], 0));
    }
    assert_up_to_scale(v, w, 12, 1e-9);
    for (i = 0; i < 12; i++)
        assert_rel(sv[i], sw[i], 1e-9);
    assert_int_equal(q.rows, 400);
}

/*
 * The normal-equations helpers (issue 12 §2): poi_qr_update as poi_qr_add; poi_qr_null on
 * the streamed factor of exact rank n − 1 rows is the SVD's null vector and detects a rank
 * n − 2; poi_normal_lam2 bounds λ2 from above, close; poi_normal_accurate's threshold.
 */
static void qr_null_and_normal_helpers(void **state)
{
    static const int ns[] = {4, 9, 12, 27};
    tu_rng r;
    size_t t;
    (void)state;
    tu_seed(&r, 12);
    for (t = 0; t < sizeof ns / sizeof ns[0]; t++) {
        int n = ns[t], m = 2 * n + 3, i, j, k, rep;
        for (rep = 0; rep < 5; rep++) {
            double z[27], y[27], R[27 * 27], Vt[27 * 27], v[27], N[27 * 27], G[27 * 27];
            double w[27], Z[27 * 27], lam2, c = 0, zz = 0, yz = 0, yy = 0;
            poi_qr q;
            /* z: the exact null vector of rows drawn in its complement; y ⟂ z a second one */
            rand_mat(&r, z, n);
            rand_mat(&r, y, n);
            for (k = 0; k < n; k++) {
                zz += z[k] * z[k];
                yz += y[k] * z[k];
            }
            for (k = 0; k < n; k++)
                y[k] -= yz / zz * z[k];
            for (k = 0; k < n; k++)
                yy += y[k] * y[k];
            memset(R, 0, sizeof R);
            memset(N, 0, sizeof N);
            poi_qr_init(&q, n);
            for (i = 0; i < m; i++) {
                double a[27], b[27], d = 0;
                rand_mat(&r, a, n);
                for (k = 0; k < n; k++)
                    d += a[k] * z[k];
                for (k = 0; k < n; k++) /* one row 1e4 times the others */
                    a[k] = (a[k] - d / zz * z[k]) * (i == 0 ? 1e4 : 1.0);
                for (j = 0; j < n; j++)
                    for (k = 0; k < n; k++)
                        N[n * j + k] += a[j] * a[k];
                memcpy(b, a, sizeof b);
                poi_qr_update(n, R, b);
                poi_qr_add(&q, a);
            }
            assert_memory_equal(R, q.R, sizeof(double) * (size_t)(n * n));
            assert_int_equal(poi_qr_null(n, R, Vt, v), PO_OK);
            for (k = 0; k < n; k++)
                c += v[k] * z[k];
            assert_near(fabs(c) / sqrt(zz), 1.0, 1e-12);
            /* λ2 of N from above, against the eigenvalues */
            assert_int_equal(poi_eig_sym(n, N, w, Z), PO_OK);
            lam2 = poi_normal_lam2(n, N, Z, G);
            assert_true(lam2 >= w[1] * (1 - 1e-9) && lam2 <= w[n - 1] * (1 + 1e-9));
            /* … and to 1e-4 where λ3 ≥ 10 λ2: N = Z diag(0, 1, 10, 11, …) Zᵀ */
            for (j = 0; j < n; j++)
                for (k = 0; k < n; k++) {
                    double e = 0;
                    for (i = 1; i < n; i++)
                        e += (i == 1 ? 1.0 : 8.0 + i) * Z[n * i + j] * Z[n * i + k];
                    N[n * j + k] = e;
                }
            lam2 = poi_normal_lam2(n, N, Z, G);
            assert_near(lam2, 1.0, 1e-4);
            /* rows orthogonal to z and y: rank n − 2 */
            memset(R, 0, sizeof R);
            for (i = 0; i < m; i++) {
                double a[27], d = 0, e = 0;
                rand_mat(&r, a, n);
                for (k = 0; k < n; k++)
                    d += a[k] * z[k];
                for (k = 0; k < n; k++)
                    a[k] -= d / zz * z[k];
                for (k = 0; k < n; k++)
                    e += a[k] * y[k];
                for (k = 0; k < n; k++)
                    a[k] -= e / yy * y[k];
                poi_qr_update(n, R, a);
            }
            assert_int_equal(poi_qr_null(n, R, Vt, v), PO_EDEGENERATE);
        }
    }
    /* the threshold: tr/λ2 ≤ 1000 kept, beyond not; nonsense never */
    assert_true(poi_normal_accurate(1.0, 999.0, POI_NORMAL_TOL));
    assert_false(poi_normal_accurate(1.0, 1001.0, POI_NORMAL_TOL));
    assert_false(poi_normal_accurate(0.0, 1.0, POI_NORMAL_TOL));
    assert_false(poi_normal_accurate(1.0, NAN, POI_NORMAL_TOL));
    assert_false(poi_normal_accurate(NAN, 1.0, POI_NORMAL_TOL));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(svd_reconstructs),
        cmocka_unit_test(svd_inplace_matches_svd),
        cmocka_unit_test(svd_refuses_nonfinite),
        cmocka_unit_test(eig_sym_decomposes),
        cmocka_unit_test(cholesky_solves),
        cmocka_unit_test(rq3_factors),
        cmocka_unit_test(solve_small),
        cmocka_unit_test(qr_accumulation_equals_svd),
        cmocka_unit_test(qr_null_and_normal_helpers),
    };
    return cmocka_run_group_tests_name("linalg", tests, NULL, NULL);
}
