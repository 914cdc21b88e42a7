/*
 * Two images, EN §5.2: the 8-point F (src/two/two_images.c): exact, noisy, degenerate, one
 * correspondence far from the others; real data from tests/data/vgg.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "porient.h"
#include "testutil.h"
#include "two_fixtures.h"

static void eight_point_exact(void **state)
{
    static const size_t ns[4] = {8, 9, 100, 2000};
    double F[9], Ft[9];
    int m, k;
    unsigned long long s;
    (void)state;
    for (m = 0; m < 3; m++)
        for (k = 0; k < 4; k++)
            for (s = 1; s <= (k == 3 ? 2u : 10u); s++) {
                make_pair(500 * (unsigned long long)m + 10 * (unsigned long long)k + s,
                          (enum motion)m, ns[k], 0, 0);
                assert_int_equal(po_fundamental_8pt(g_pair.n, g_pair.x1, g_pair.x2, F), PO_OK);
                true_F(Ft);
                assert_up_to_scale(F, Ft, 9, 1e-9);
                assert_near(nrm(F, 9), 1, 1e-14);
                assert_near(tu_det3(F), 0, 1e-15);
                assert_true(max_epi_dist(F, g_pair.n, g_pair.x1, g_pair.x2) < 1e-6);
            }
    /* homogeneous input: any nonzero scale of each point (either sign) gives the same F */
    {
        double G[9];
        size_t i;
        make_pair(599, GENERIC, 50, 0.3, 0);
        assert_int_equal(po_fundamental_8pt(g_pair.n, g_pair.x1, g_pair.x2, F), PO_OK);
        for (i = 0; i < g_pair.n; i++) {
            double w1 = (i % 3 == 0) ? -2.5 : 0.01 * (double)(i + 1), w2 = 1.0 + (double)i;
            int c;
            for (c = 0; c < 3; c++) {
                g_pair.x1[3 * i + c] *= w1;
                g_pair.x2[3 * i + c] *= w2;
            }
        }
        assert_int_equal(po_fundamental_8pt(g_pair.n, g_pair.x1, g_pair.x2, G), PO_OK);
        assert_vec_near(G, F, 9, 1e-12);
    }
}

static void eight_point_noisy(void **state)
{
    /* the estimate's residuals are of the order of the noise, and the true F's residual
     * RMS is not much lower than the estimate's (the estimate fits the noise a little) */
    double F[9], Ft[9], d, se = 0, st = 0;
    size_t i;
    (void)state;
    make_pair(31, GENERIC, 200, 1.0, 0);
    assert_int_equal(po_fundamental_8pt(g_pair.n, g_pair.x1, g_pair.x2, F), PO_OK);
    true_F(Ft);
    for (i = 0; i < g_pair.n; i++) {
        assert_int_equal(po_sampson_distance(F, g_pair.x1 + 3 * i, g_pair.x2 + 3 * i, &d), PO_OK);
        se += d * d;
        assert_int_equal(po_sampson_distance(Ft, g_pair.x1 + 3 * i, g_pair.x2 + 3 * i, &d), PO_OK);
        st += d * d;
    }
    se = sqrt(se / (double)g_pair.n);
    st = sqrt(st / (double)g_pair.n);
    assert_true(se < st);      /* least squares fits the data better than the truth */
    assert_true(se > 0.5 * st); /* … but not absurdly (7 parameters against 200 points) */
    assert_true(st > 0.7 && st < 1.3); /* σ = 1 px in all four coordinates */
}

static void eight_point_degenerate(void **state)
{
    double F[9] = {0}, keep[9], x1[3 * 16], x2[3 * 16];
    size_t i;
    (void)state;
    memcpy(keep, F, sizeof F);
    /* all points on a plane: the system has rank 6 */
    make_pair(41, GENERIC, 30, 0, 0);
    for (i = 0; i < g_pair.n; i++)
        g_pair.X[4 * i + 2] = 0.3 * g_pair.X[4 * i] - 0.2 * g_pair.X[4 * i + 1] + 0.1;
    tu_project(g_pair.P1, g_pair.n, g_pair.X, 0, NULL, g_pair.x1);
    tu_project(g_pair.P2, g_pair.n, g_pair.X, 0, NULL, g_pair.x2);
    assert_int_equal(po_fundamental_8pt(g_pair.n, g_pair.x1, g_pair.x2, F), PO_EDEGENERATE);
    assert_memory_equal(F, keep, sizeof F);
    /* only four distinct correspondences, each repeated */
    make_pair(42, GENERIC, 16, 0, 0);
    for (i = 0; i < 16; i++) {
        memcpy(x1 + 3 * i, g_pair.x1 + 3 * (i % 4), 3 * sizeof(double));
        memcpy(x2 + 3 * i, g_pair.x2 + 3 * (i % 4), 3 * sizeof(double));
    }
    assert_int_equal(po_fundamental_8pt(16, x1, x2, F), PO_EDEGENERATE);
    /* collinear points in both images (points on a 3D line) */
    for (i = 0; i < 16; i++) {
        double t = (double)i / 15.0, X[4] = {-1 + 2 * t, 0.5 - t, 0.2 + 0.3 * t, 1};
        tu_project(g_pair.P1, 1, X, 0, NULL, x1 + 3 * i);
        tu_project(g_pair.P2, 1, X, 0, NULL, x2 + 3 * i);
    }
    assert_int_equal(po_fundamental_8pt(16, x1, x2, F), PO_EDEGENERATE);
    /* pure rotation (equal centres): x2 ≅ H x1, F is undetermined */
    make_pair(44, GENERIC, 30, 0, 0);
    memcpy(g_pair.X02, g_pair.X01, sizeof g_pair.X01);
    tu_compose(g_pair.K2, g_pair.R2, g_pair.X02, g_pair.P2);
    tu_project(g_pair.P2, g_pair.n, g_pair.X, 0, NULL, g_pair.x2);
    assert_int_equal(po_fundamental_8pt(g_pair.n, g_pair.x1, g_pair.x2, F), PO_EDEGENERATE);
    make_pair(42, GENERIC, 16, 0, 0);
    /* all points of an image coincide */
    for (i = 0; i < 16; i++)
        memcpy(x1 + 3 * i, g_pair.x1, 3 * sizeof(double));
    assert_int_equal(po_fundamental_8pt(16, x1, g_pair.x2, F), PO_EDEGENERATE);
    /* bad input */
    make_pair(43, GENERIC, 20, 0.1, 0);
    assert_int_equal(po_fundamental_8pt(7, g_pair.x1, g_pair.x2, F), PO_ETOOFEW);
    assert_int_equal(po_fundamental_8pt(0, g_pair.x1, g_pair.x2, F), PO_ETOOFEW);
    assert_int_equal(po_fundamental_8pt(20, NULL, g_pair.x2, F), PO_EINVAL);
    assert_int_equal(po_fundamental_8pt(20, g_pair.x1, NULL, F), PO_EINVAL);
    assert_int_equal(po_fundamental_8pt(20, g_pair.x1, g_pair.x2, NULL), PO_EINVAL);
    g_pair.x2[3 * 5 + 1] = NAN;
    assert_int_equal(po_fundamental_8pt(20, g_pair.x1, g_pair.x2, F), PO_ENONFINITE);
    g_pair.x2[3 * 5 + 1] = -INFINITY;
    assert_int_equal(po_fundamental_8pt(20, g_pair.x1, g_pair.x2, F), PO_ENONFINITE);
    g_pair.x2[3 * 5 + 1] = 1;
    g_pair.x2[3 * 5 + 2] = 0; /* a point at infinity */
    assert_int_equal(po_fundamental_8pt(20, g_pair.x1, g_pair.x2, F), PO_EDEGENERATE);
    assert_memory_equal(F, keep, sizeof F);
}

/* the scene's last correspondence replaced by one `far` times farther out (testutil) */
static void far_correspondence(double far, int which, double angle)
{
    double F[9];
    true_F(F);
    tu_far_correspondence(g_pair.n, g_pair.x1, g_pair.x2, F, far, which, angle);
}

/*
 * Issue 12 §2: exact data with one correspondence 10…10⁴ times farther out than the rest,
 * in image 1 or in image 2. The normal equations square the condition number: before,
 * po_fundamental_8pt had a Sampson RMS up to 10⁷ times that of an SVD of the same
 * conditioned system here. Now at most 10 times (plus 1e-11 px, the rounding of F in
 * pixels). (Far in both images, where it returned PO_EDEGENERATE, is in test_two_images.py:
 * against this one-sided Jacobi, more accurate than a QR-based SVD on such graded rows, it
 * reaches 30 times; against LAPACK's SVD, once.)
 */
static void eight_point_far_point(void **state)
{
    double F[9], Fr[9];
    int which, k;
    unsigned long long seed;
    (void)state;
    for (which = 1; which <= 2; which++)
        for (k = 1; k <= 4; k++)
            for (seed = 1; seed <= 6; seed++) {
                double far = pow(10.0, k), est, ref, eps_floor;
                make_pair(900 + seed, GENERIC, 20, 0, 0);
                far_correspondence(far, which, 0.7 * (double)seed);
                assert_int_equal(po_fundamental_8pt(g_pair.n, g_pair.x1, g_pair.x2, F), PO_OK);
                tu_svd_8pt(g_pair.n, g_pair.x1, g_pair.x2, Fr);
                est = tu_sampson_rms(F, g_pair.n, g_pair.x1, g_pair.x2);
                ref = tu_sampson_rms(Fr, g_pair.n, g_pair.x1, g_pair.x2);
                eps_floor = 1e-11 + 1e-15 * fmax(tu_absmax(g_pair.x1, 3 * g_pair.n), tu_absmax(g_pair.x2, 3 * g_pair.n));
                if (getenv("PORIENT_TEST_VERBOSE") || !(est <= 10.0 * ref + eps_floor))
                    print_message("far %g in image(s) %d, seed %llu: Sampson RMS %.3g, SVD %.3g\n",
                                  far, which, seed, est, ref);
                assert_true(est <= 10.0 * ref + eps_floor);
            }
}

/* every pair of views i, i+1 and i, i+2: the 8-point F fits the measured corners about as
 * well as the F of the given (bundle-adjusted) cameras, measured by the Sampson RMS */
static void vgg_set(const char *dir, const char *prefix, int nviews, double *worst_ratio)
{
    char rel[128];
    double *track, *P[12], *C[12];
    long nt, nc[12];
    int v, i, j, ncol = nviews;
    size_t rows, r;
    snprintf(rel, sizeof rel, "vgg/%s/2D/%snview-corners", dir, prefix);
    nt = tu_read_doubles(tu_data_path(rel), &track);
    assert_true(nt > 0 && nt % ncol == 0);
    rows = (size_t)nt / (size_t)ncol;
    for (v = 0; v < nviews; v++) {
        long np;
        snprintf(rel, sizeof rel, "vgg/%s/3D/%s%03d.P", dir, prefix, v);
        np = tu_read_doubles(tu_data_path(rel), &P[v]);
        assert_int_equal(np, 12);
        snprintf(rel, sizeof rel, "vgg/%s/2D/%s%03d.corners", dir, prefix, v);
        nc[v] = tu_read_doubles(tu_data_path(rel), &C[v]);
        assert_true(nc[v] > 0 && nc[v] % 2 == 0);
    }
    for (i = 0; i + 1 < nviews; i++)
        for (j = i + 1; j <= i + 2 && j < nviews; j++) {
            double F[9], Fp[9], ours, given;
            size_t n = 0;
            for (r = 0; r < rows; r++) {
                long a = (long)track[r * (size_t)ncol + (size_t)i];
                long b = (long)track[r * (size_t)ncol + (size_t)j];
                if (a < 0 || b < 0)
                    continue;
                assert_true(2 * a < nc[i] && 2 * b < nc[j] && n < NMAX);
                g_pair.x1[3 * n] = C[i][2 * a];
                g_pair.x1[3 * n + 1] = C[i][2 * a + 1];
                g_pair.x1[3 * n + 2] = 1;
                g_pair.x2[3 * n] = C[j][2 * b];
                g_pair.x2[3 * n + 1] = C[j][2 * b + 1];
                g_pair.x2[3 * n + 2] = 1;
                n++;
            }
            if (n < 30)
                continue;
            assert_int_equal(po_fundamental_8pt(n, g_pair.x1, g_pair.x2, F), PO_OK);
            assert_int_equal(po_fundamental_from_projections(P[i], P[j], Fp), PO_OK);
            ours = tu_sampson_rms(F, n, g_pair.x1, g_pair.x2);
            given = tu_sampson_rms(Fp, n, g_pair.x1, g_pair.x2);
            assert_true(given < 0.7);
            assert_true(ours < 1.15 * given && ours > 0.85 * given);
            if (ours / given > *worst_ratio)
                *worst_ratio = ours / given;
        }
    for (v = 0; v < nviews; v++) {
        free(P[v]);
        free(C[v]);
    }
    free(track);
}

static void real_data_vgg(void **state)
{
    double worst = 0;
    (void)state;
    vgg_set("model_house", "house.", 10, &worst);
    vgg_set("corridor", "bt.", 11, &worst);
    assert_true(worst > 0.9); /* the pairs were actually compared */
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(eight_point_exact),
        cmocka_unit_test(eight_point_noisy),
        cmocka_unit_test(eight_point_degenerate),
        cmocka_unit_test(eight_point_far_point),
        cmocka_unit_test(real_data_vgg),
    };
    return cmocka_run_group_tests_name("two_images", tests, NULL, NULL);
}
