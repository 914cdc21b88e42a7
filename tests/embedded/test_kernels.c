/*
 * The built-in kernels of linalg_builtin.c (the no-LAPACK back end), checked against
 * their defining identities and against the configured back end of linalg.h: LAPACK in
 * the default build, so the two back ends are compared directly there; in the no-LAPACK
 * build the identity checks still hold the kernels to LAPACK's accuracy. With LAPACK the
 * library leaves the kernels out (nothing in it calls them): tests/meson.build compiles
 * linalg_builtin.c into this program.
 */
#include <float.h>
#include <string.h>

#include "internal.h"
#include "linalg.h"
#include "linalg_builtin.h"
#include "testutil.h"

#define NMAX POI_MAXN

static void rand_mat(tu_rng *r, double *A, int count)
{
    int i;
    for (i = 0; i < count; i++)
        A[i] = tu_uniform(r, -1, 1);
}

/* Q (n×n) orthogonal to tol: Q Qᵀ = I */
static void assert_orthogonal(const double *Q, int n, double tol)
{
    int i, j, k;
    for (i = 0; i < n; i++)
        for (j = 0; j < n; j++) {
            double d = 0;
            for (k = 0; k < n; k++)
                d += Q[i * n + k] * Q[j * n + k];
            assert_near(d, i == j ? 1 : 0, tol);
        }
}

/* A random m×n matrix U diag(sv) Vᵀ with the given singular values (r = min(m, n)). */
static void make_with_singular_values(tu_rng *r, int m, int n, const double *sv, double *A)
{
    double X[NMAX * NMAX], Y[NMAX * NMAX], s[NMAX], U[NMAX * NMAX], Vt[NMAX * NMAX];
    int i, j, k, mn = m < n ? m : n;
    /* orthogonal factors from the SVD of random square matrices */
    rand_mat(r, X, m * m);
    rand_mat(r, Y, n * n);
    assert_int_equal(poi_jacobi_svd(m, m, X, s, U, NULL), PO_OK);
    assert_int_equal(poi_jacobi_svd(n, n, Y, s, NULL, Vt), PO_OK);
    for (i = 0; i < m; i++)
        for (j = 0; j < n; j++) {
            double a = 0;
            for (k = 0; k < mn; k++)
                a += U[i * m + k] * sv[k] * Vt[k * n + j];
            A[i * n + j] = a;
        }
}

/*
 * The full check of one SVD: ordering, A = U S Vt, orthogonality, and agreement with the
 * configured poi_svd: singular values to 1e-13·s₀, singular vectors of well separated
 * singular values up to sign (their sensitivity is ε s₀ / gap).
 */
static void check_svd(int m, int n, const double *A)
{
    double s[NMAX], U[NMAX * NMAX], Vt[NMAX * NMAX];
    double sr[NMAX], Ur[NMAX * NMAX], Vtr[NMAX * NMAX], s1[NMAX];
    int i, j, k, mn = m < n ? m : n;
    double s0;
    assert_int_equal(poi_jacobi_svd(m, n, A, s, U, Vt), PO_OK);
    s0 = s[0];
    for (k = 0; k < mn; k++) {
        assert_true(s[k] >= 0);
        if (k > 0)
            assert_true(s[k - 1] >= s[k]);
    }
    for (i = 0; i < m; i++)
        for (j = 0; j < n; j++) {
            double a = 0;
            for (k = 0; k < mn; k++)
                a += U[i * m + k] * s[k] * Vt[k * n + j];
            assert_near(a, A[i * n + j], 1e-14 * (s0 > 0 ? s0 : 1) * (double)mn);
        }
    assert_orthogonal(U, m, 1e-14);
    assert_orthogonal(Vt, n, 1e-14);
    /* without the vectors: the same singular values */
    assert_int_equal(poi_jacobi_svd(m, n, A, s1, NULL, NULL), PO_OK);
    for (k = 0; k < mn; k++)
        assert_near(s1[k], s[k], 1e-14 * s0);
    /* against the configured back end */
    assert_int_equal(poi_svd(m, n, A, sr, Ur, Vtr), PO_OK);
    for (k = 0; k < mn; k++)
        assert_near(s[k], sr[k], 1e-13 * s0);
    for (k = 0; k < mn; k++) {
        double gap = HUGE_VAL, du = 0, dv = 0;
        if (k > 0)
            gap = fmin(gap, s[k - 1] - s[k]);
        if (k + 1 < mn)
            gap = fmin(gap, s[k] - s[k + 1]);
        if (m != n && k == mn - 1)
            gap = fmin(gap, s[k]); /* the next singular value is a virtual zero */
        if (!(gap > 1e-4 * s0))
            continue;
        for (i = 0; i < m; i++)
            du += U[i * m + k] * Ur[i * m + k];
        for (j = 0; j < n; j++)
            dv += Vt[k * n + j] * Vtr[k * n + j];
        assert_near(fabs(du), 1, 1e-10);
        assert_near(fabs(dv), 1, 1e-10);
        if (s[k] > 1e-8 * s0) /* the signs pair up (not for a zero singular value) */
            assert_near(du * dv, fabs(du * dv), 1e-10);
    }
}

static void svd_random_shapes(void **state)
{
    static const int dims[][2] = {{1, 1}, {1, 9}, {9, 1}, {2, 2}, {3, 3}, {2, 5}, {5, 2},
                                  {8, 9}, {9, 8}, {9, 9}, {12, 9}, {7, 27}, {27, 7},
                                  {26, 27}, {27, 26}, {27, 27}};
    tu_rng r;
    size_t t;
    (void)state;
    tu_seed(&r, 801);
    for (t = 0; t < sizeof dims / sizeof dims[0]; t++) {
        double A[NMAX * NMAX];
        rand_mat(&r, A, dims[t][0] * dims[t][1]);
        check_svd(dims[t][0], dims[t][1], A);
    }
}

/* poi_jacobi_svd_inplace does the arithmetic of poi_jacobi_svd on the caller's matrix (the
 * tall ones transposed in place): the same bits, for every shape and with or without U, Vt */
static void svd_inplace_is_svd(void **state)
{
    static const int dims[][2] = {{1, 1}, {1, 9}, {9, 1}, {2, 5}, {5, 2}, {3, 3}, {8, 4},
                                  {12, 12}, {18, 18}, {27, 15}, {20, 12}, {7, 27}, {27, 26},
                                  {27, 27}};
    tu_rng r;
    size_t t;
    int with;
    (void)state;
    tu_seed(&r, 809);
    for (t = 0; t < sizeof dims / sizeof dims[0]; t++)
        for (with = 0; with < 4; with++) {
            const int m = dims[t][0], n = dims[t][1], mn = m < n ? m : n;
            double A[NMAX * NMAX], W[NMAX * NMAX], s[NMAX], s2[NMAX];
            double U[NMAX * NMAX], U2[NMAX * NMAX], Vt[NMAX * NMAX], V2[NMAX * NMAX];
            double *u = with & 1 ? U : NULL, *v = with & 2 ? Vt : NULL;
            rand_mat(&r, A, m * n);
            if (t % 2 == 0 && m > 1)
                A[n] = 1e-3 * A[0]; /* some entries of very different size */
            memcpy(W, A, sizeof(double) * (size_t)(m * n));
            assert_int_equal(poi_jacobi_svd(m, n, A, s, u, v), PO_OK);
            assert_int_equal(poi_jacobi_svd_inplace(m, n, W, s2, u ? U2 : NULL, v ? V2 : NULL),
                             PO_OK);
            assert_memory_equal(s, s2, sizeof(double) * (size_t)mn);
            if (u)
                assert_memory_equal(U, U2, sizeof(double) * (size_t)(m * m));
            if (v)
                assert_memory_equal(Vt, V2, sizeof(double) * (size_t)(n * n));
        }
    {
        double A[4] = {1, 2, 3, HUGE_VAL}, s[2];
        assert_int_equal(poi_jacobi_svd_inplace(2, 2, A, s, NULL, NULL), PO_ENONFINITE);
        assert_int_equal(poi_jacobi_svd_inplace(0, 2, A, s, NULL, NULL), PO_EINVAL);
        assert_int_equal(poi_jacobi_svd_inplace(2, 2, NULL, s, NULL, NULL), PO_EINVAL);
    }
}

static void svd_rank_deficient_and_repeated(void **state)
{
    tu_rng r;
    double A[NMAX * NMAX], sv[NMAX], s[NMAX];
    int k;
    (void)state;
    tu_seed(&r, 802);
    /* rank 5 of 12×9 */
    for (k = 0; k < 9; k++)
        sv[k] = k < 5 ? 5.0 - k : 0.0;
    make_with_singular_values(&r, 12, 9, sv, A);
    check_svd(12, 9, A);
    assert_int_equal(poi_jacobi_svd(12, 9, A, s, NULL, NULL), PO_OK);
    for (k = 0; k < 9; k++)
        assert_near(s[k], sv[k], 1e-14 * 9);
    /* rank 3 of 7×20 (m < n) */
    for (k = 0; k < 7; k++)
        sv[k] = k < 3 ? 1.0 / (k + 1) : 0.0;
    make_with_singular_values(&r, 7, 20, sv, A);
    check_svd(7, 20, A);
    /* repeated singular values: 3, 3, 3, 1, 1, 0 */
    {
        double rep[6] = {3, 3, 3, 1, 1, 0};
        make_with_singular_values(&r, 6, 6, rep, A);
        check_svd(6, 6, A);
        assert_int_equal(poi_jacobi_svd(6, 6, A, s, NULL, NULL), PO_OK);
        for (k = 0; k < 6; k++)
            assert_near(s[k], rep[k], 1e-14 * 6);
    }
    /* an essential-like matrix: singular values σ, σ, 0 */
    {
        double ess[3] = {7.5, 7.5, 0};
        for (k = 0; k < 20; k++) {
            make_with_singular_values(&r, 3, 3, ess, A);
            check_svd(3, 3, A);
        }
    }
    /* the triangular factor of 8 streamed rows of 9 (8-point systems): its last row is
     * zero, and the rounding noise of the null direction must not make Jacobi cycle */
    for (k = 0; k < 50; k++) {
        poi_qr q;
        double row[9], x1[3], x2[3], v[9];
        int i, a, b;
        poi_qr_init(&q, 9);
        for (i = 0; i < 8; i++) {
            x1[0] = tu_uniform(&r, -1, 1); x1[1] = tu_uniform(&r, -1, 1); x1[2] = 1;
            x2[0] = tu_uniform(&r, -1, 1); x2[1] = tu_uniform(&r, -1, 1); x2[2] = 1;
            for (a = 0; a < 3; a++)
                for (b = 0; b < 3; b++)
                    row[3 * a + b] = x1[a] * x2[b];
            poi_qr_add(&q, row);
            memcpy(A + 9 * i, row, sizeof row);
        }
        check_svd(9, 9, q.R);
        {
            double Vt[81];
            assert_int_equal(poi_jacobi_svd(9, 9, q.R, s, NULL, Vt), PO_OK);
            memcpy(v, Vt + 72, sizeof v);
        }
        for (i = 0; i < 8; i++) /* the null vector of the original rows */
            assert_near(A[9 * i] * v[0] + A[9 * i + 1] * v[1] + A[9 * i + 2] * v[2] +
                        A[9 * i + 3] * v[3] + A[9 * i + 4] * v[4] + A[9 * i + 5] * v[5] +
                        A[9 * i + 6] * v[6] + A[9 * i + 7] * v[7] + A[9 * i + 8] * v[8],
                        0, 1e-14);
    }
    /* an orthogonal matrix: all singular values 1 */
    {
        double Q[NMAX * NMAX], tmp[NMAX];
        rand_mat(&r, A, 27 * 27);
        assert_int_equal(poi_jacobi_svd(27, 27, A, tmp, Q, NULL), PO_OK);
        check_svd(27, 27, Q);
    }
    /* zero matrix, and a zero column */
    memset(A, 0, sizeof A);
    check_svd(4, 3, A);
    check_svd(3, 4, A);
    rand_mat(&r, A, 5 * 4);
    for (k = 0; k < 5; k++)
        A[k * 4 + 2] = 0;
    check_svd(5, 4, A);
    /* graded: singular values 1 .. 1e-12, all found to relative accuracy */
    for (k = 0; k < 9; k++)
        sv[k] = pow(10.0, -1.5 * k);
    make_with_singular_values(&r, 9, 9, sv, A);
    check_svd(9, 9, A);
}

static void svd_extreme_scaling(void **state)
{
    tu_rng r;
    double A[12 * 9], B[12 * 9], s[9], sb[9], U[144], Vt[81];
    static const double scales[] = {1e-300, 1e-150, 1e150, 1e300};
    size_t t;
    int k;
    (void)state;
    tu_seed(&r, 803);
    rand_mat(&r, A, 12 * 9);
    assert_int_equal(poi_jacobi_svd(12, 9, A, s, NULL, NULL), PO_OK);
    for (t = 0; t < sizeof scales / sizeof scales[0]; t++) {
        for (k = 0; k < 12 * 9; k++)
            B[k] = A[k] * scales[t];
        assert_int_equal(poi_jacobi_svd(12, 9, B, sb, U, Vt), PO_OK);
        for (k = 0; k < 9; k++)
            assert_rel(sb[k], s[k] * scales[t], 1e-13);
        assert_orthogonal(U, 12, 1e-14);
        assert_orthogonal(Vt, 9, 1e-14);
    }
}

static void svd_bad_input(void **state)
{
    double A[9] = {1, 2, 3, 4, 5, 6, 7, 8, 9}, s[3];
    (void)state;
    assert_int_equal(poi_jacobi_svd(0, 3, A, s, NULL, NULL), PO_EINVAL);
    assert_int_equal(poi_jacobi_svd(3, NMAX + 1, A, s, NULL, NULL), PO_EINVAL);
    assert_int_equal(poi_jacobi_svd(3, 3, NULL, s, NULL, NULL), PO_EINVAL);
    assert_int_equal(poi_jacobi_svd(3, 3, A, NULL, NULL, NULL), PO_EINVAL);
    A[4] = NAN;
    assert_int_equal(poi_jacobi_svd(3, 3, A, s, NULL, NULL), PO_ENONFINITE);
    A[4] = INFINITY;
    assert_int_equal(poi_jacobi_svd(3, 3, A, s, NULL, NULL), PO_ENONFINITE);
}

/* symmetric: eigen identities and agreement with poi_eig_sym */
static void check_eig_sym(int n, const double *A)
{
    double w[NMAX], Z[NMAX * NMAX], wr[NMAX], Zr[NMAX * NMAX], amax = 0;
    int i, j, k;
    for (k = 0; k < n * n; k++)
        amax = fmax(amax, fabs(A[k]));
    assert_int_equal(poi_jacobi_eig_sym(n, A, w, Z), PO_OK);
    for (k = 1; k < n; k++)
        assert_true(w[k - 1] <= w[k]);
    for (k = 0; k < n; k++)
        for (i = 0; i < n; i++) {
            double a = 0;
            for (j = 0; j < n; j++)
                a += A[i * n + j] * Z[k * n + j];
            assert_near(a, w[k] * Z[k * n + i], 1e-14 * n * (amax > 0 ? amax : 1));
        }
    assert_orthogonal(Z, n, 1e-14);
    assert_int_equal(poi_eig_sym(n, A, wr, Zr), PO_OK);
    for (k = 0; k < n; k++)
        assert_near(w[k], wr[k], 1e-14 * n * amax);
    for (k = 0; k < n; k++) {
        double gap = HUGE_VAL, d = 0;
        if (k > 0)
            gap = fmin(gap, w[k] - w[k - 1]);
        if (k + 1 < n)
            gap = fmin(gap, w[k + 1] - w[k]);
        if (!(gap > 1e-4 * amax))
            continue;
        for (j = 0; j < n; j++)
            d += Z[k * n + j] * Zr[k * n + j];
        assert_near(fabs(d), 1, 1e-10);
    }
}

static void eig_sym_cases(void **state)
{
    tu_rng r;
    double A[NMAX * NMAX], B[NMAX * NMAX];
    int n, i, j, k;
    (void)state;
    tu_seed(&r, 804);
    for (n = 1; n <= NMAX; n += 3) {
        for (i = 0; i < n; i++)
            for (j = 0; j <= i; j++)
                A[i * n + j] = A[j * n + i] = tu_uniform(&r, -1, 1);
        check_eig_sym(n, A);
    }
    /* a normal matrix AᵀA of an exact 8×9 system: PSD with a zero eigenvalue */
    rand_mat(&r, B, 8 * 9);
    for (i = 0; i < 9; i++)
        for (j = 0; j < 9; j++) {
            double s = 0;
            for (k = 0; k < 8; k++)
                s += B[k * 9 + i] * B[k * 9 + j];
            A[i * 9 + j] = s;
        }
    check_eig_sym(9, A);
    /* repeated eigenvalues: I + 2 u uᵀ (eigenvalues 1 ×8 and 3) */
    {
        double u[9], nu;
        for (k = 0; k < 9; k++)
            u[k] = tu_uniform(&r, -1, 1);
        nu = poi_norm(u, 9);
        for (i = 0; i < 9; i++)
            for (j = 0; j < 9; j++)
                A[i * 9 + j] = (i == j) + 2 * u[i] * u[j] / (nu * nu);
        check_eig_sym(9, A);
    }
    /* diagonal, zero, and extreme scales */
    memset(A, 0, sizeof A);
    check_eig_sym(5, A);
    for (k = 0; k < 5; k++)
        A[k * 5 + k] = 3 - k;
    check_eig_sym(5, A);
    {
        double w1[6], w2[6];
        static const double scales[] = {1e-300, 1e300};
        size_t t;
        for (i = 0; i < 6; i++)
            for (j = 0; j <= i; j++)
                A[i * 6 + j] = A[j * 6 + i] = tu_uniform(&r, -1, 1);
        assert_int_equal(poi_jacobi_eig_sym(6, A, w1, NULL), PO_OK);
        for (t = 0; t < 2; t++) {
            for (k = 0; k < 36; k++)
                B[k] = A[k] * scales[t];
            assert_int_equal(poi_jacobi_eig_sym(6, B, w2, NULL), PO_OK);
            for (k = 0; k < 6; k++)
                assert_near(w2[k] / scales[t], w1[k], 1e-14 * 6);
        }
    }
    /* only the upper triangle is read (as LAPACK's dsyev reads the row-major matrix) */
    {
        double w1[7], w2[7], Z1[49], Z2[49], wl[7];
        for (i = 0; i < 7; i++)
            for (j = 0; j <= i; j++)
                A[i * 7 + j] = A[j * 7 + i] = tu_uniform(&r, -1, 1);
        memcpy(B, A, sizeof(double) * 49);
        for (i = 1; i < 7; i++)
            for (j = 0; j < i; j++)
                B[i * 7 + j] = 100 + i + j;
        assert_int_equal(poi_jacobi_eig_sym(7, A, w1, Z1), PO_OK);
        assert_int_equal(poi_jacobi_eig_sym(7, B, w2, Z2), PO_OK);
        assert_int_equal(poi_eig_sym(7, B, wl, NULL), PO_OK);
        assert_vec_near(w1, w2, 7, 0);
        assert_vec_near(Z1, Z2, 49, 0);
        assert_vec_near(w1, wl, 7, 1e-13);
    }
    assert_int_equal(poi_jacobi_eig_sym(0, A, B, NULL), PO_EINVAL);
    assert_int_equal(poi_jacobi_eig_sym(3, NULL, B, NULL), PO_EINVAL);
    A[1] = NAN;
    assert_int_equal(poi_jacobi_eig_sym(3, A, B, NULL), PO_ENONFINITE);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(svd_random_shapes),
        cmocka_unit_test(svd_inplace_is_svd),
        cmocka_unit_test(svd_rank_deficient_and_repeated),
        cmocka_unit_test(svd_extreme_scaling),
        cmocka_unit_test(svd_bad_input),
        cmocka_unit_test(eig_sym_cases),
    };
    return cmocka_run_group_tests_name("kernels", tests, NULL, NULL);
}
