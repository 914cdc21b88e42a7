/*
 * Two images, EN §5.2: the 7-point F (src/two/fundamental_7pt.c).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "porient.h"
#include "testutil.h"
#include "two_fixtures.h"

static void seven_point_exact(void **state)
{
    double F[27], Ft[9], keep[27];
    int m, nsol, k, found;
    unsigned long long s;
    (void)state;
    for (m = 0; m < 3; m++)
        for (s = 1; s <= 30; s++) {
            make_pair(600 * (unsigned long long)m + s, (enum motion)m, 7, 0, 0);
            nsol = -1;
            assert_int_equal(po_fundamental_7pt(g_pair.x1, g_pair.x2, F, &nsol), PO_OK);
            assert_true(nsol == 1 || nsol == 3);
            true_F(Ft);
            found = 0;
            for (k = 0; k < nsol; k++) {
                /* every root satisfies all seven constraints */
                assert_true(max_epi_dist(F + 9 * k, 7, g_pair.x1, g_pair.x2) < 1e-6);
                assert_near(nrm(F + 9 * k, 9), 1, 1e-14);
                assert_near(tu_det3(F + 9 * k), 0, 1e-12);
                if (tu_scale_free_dist(F + 9 * k, Ft, 9) < 1e-8)
                    found++;
            }
            assert_int_equal(found, 1);
        }
    /* bad input */
    memset(keep, 0, sizeof keep);
    memcpy(F, keep, sizeof F);
    assert_int_equal(po_fundamental_7pt(NULL, g_pair.x2, F, &nsol), PO_EINVAL);
    assert_int_equal(po_fundamental_7pt(g_pair.x1, g_pair.x2, NULL, &nsol), PO_EINVAL);
    assert_int_equal(po_fundamental_7pt(g_pair.x1, g_pair.x2, F, NULL), PO_EINVAL);
    g_pair.x1[4] = NAN;
    assert_int_equal(po_fundamental_7pt(g_pair.x1, g_pair.x2, F, &nsol), PO_ENONFINITE);
    /* repeated points: rank < 7 */
    memcpy(g_pair.x1 + 3, g_pair.x1, 3 * sizeof(double));
    memcpy(g_pair.x2 + 3, g_pair.x2, 3 * sizeof(double));
    assert_int_equal(po_fundamental_7pt(g_pair.x1, g_pair.x2, F, &nsol), PO_EDEGENERATE);
    /* coplanar scene points */
    make_pair(650, GENERIC, 7, 0, 0);
    for (k = 0; k < 7; k++)
        g_pair.X[4 * k + 2] = 0.2 * g_pair.X[4 * k] + 0.1 * g_pair.X[4 * k + 1];
    tu_project(g_pair.P1, 7, g_pair.X, 0, NULL, g_pair.x1);
    tu_project(g_pair.P2, 7, g_pair.X, 0, NULL, g_pair.x2);
    assert_int_equal(po_fundamental_7pt(g_pair.x1, g_pair.x2, F, &nsol), PO_EDEGENERATE);
    assert_memory_equal(F, keep, sizeof F);
}

/* Chum, Werner & Matas' oriented epipolar constraint, written independently of the
 * library's: with e1ᵀ F = 0, (e1 × x1) · (F x2) has one sign for all n correspondences
 * (points dehomogenised to w = 1: the sign needs the cameras' positive depths) */
static int oriented(const double F[9], size_t n, const double *x1, const double *x2)
{
    double e1[3], e2[3];
    int sgn = 0;
    size_t i;
    assert_int_equal(po_epipoles_from_fundamental(F, e1, e2), PO_OK);
    for (i = 0; i < n; i++) {
        double a[3], b[3], l[3], m[3], d;
        int k;
        for (k = 0; k < 3; k++) {
            a[k] = x1[3 * i + k] / x1[3 * i + 2];
            b[k] = x2[3 * i + k] / x2[3 * i + 2];
        }
        l[0] = e1[1] * a[2] - e1[2] * a[1];
        l[1] = e1[2] * a[0] - e1[0] * a[2];
        l[2] = e1[0] * a[1] - e1[1] * a[0];
        for (k = 0; k < 3; k++)
            m[k] = dot3(F + 3 * k, b);
        d = dot3(l, m);
        if (sgn == 0)
            sgn = d > 0 ? 1 : -1;
        else if ((d > 0 ? 1 : -1) != sgn)
            return 0;
    }
    return 1;
}

/* The one 7-point core serves po_fundamental_7pt (every root, points conditioned over the
 * seven) and po_ransac_fundamental (conditioned over all points, roots violating the
 * oriented epipolar constraint pruned). On seven exact correspondences every root has all
 * seven as inliers, so the robust estimate must be one of po_fundamental_7pt's roots (both
 * paths agree), and, pruned, one satisfying the oriented constraint: the true F. */
static void seven_point_paths_agree(void **state)
{
    double F[27], Fr[9], Ft[9];
    po_robust_options opt;
    int m, nsol, k, pruned = 0;
    unsigned long long s;
    (void)state;
    po_robust_options_init(&opt);
#ifdef PORIENT_NO_MALLOC
    {
        /* without an allocator the robust run needs caller memory */
        static unsigned char ws[1 << 16];
        opt.workspace = ws;
        opt.workspace_size = sizeof ws;
        assert_true(po_robust_workspace_size(NULL, 7) <= sizeof ws);
    }
#endif
    for (m = 0; m < 3; m++)
        for (s = 1; s <= 30; s++) {
            int match = -1, good = 0;
            make_pair(900 * (unsigned long long)m + s, (enum motion)m, 7, 0, 0);
            assert_int_equal(po_fundamental_7pt(g_pair.x1, g_pair.x2, F, &nsol), PO_OK);
            true_F(Ft);
            for (k = 0; k < nsol; k++) {
                int o = oriented(F + 9 * k, 7, g_pair.x1, g_pair.x2);
                if (tu_scale_free_dist(F + 9 * k, Ft, 9) < 1e-8)
                    assert_true(o); /* the true F: the points are in front of both cameras */
                good += o;
            }
            pruned += nsol - good;
            assert_int_equal(po_ransac_fundamental(7, g_pair.x1, g_pair.x2, &opt, Fr, NULL, NULL), PO_OK);
            for (k = 0; k < nsol; k++)
                if (tu_scale_free_dist(F + 9 * k, Fr, 9) < 1e-8)
                    match = k;
            assert_true(match >= 0);
            assert_true(oriented(F + 9 * match, 7, g_pair.x1, g_pair.x2));
            if (good == 1) /* the only oriented root is the true one */
                assert_true(tu_scale_free_dist(Fr, Ft, 9) < 1e-8);
        }
    /* the pruning was exercised: roots violating the constraint occurred */
    assert_true(pruned > 10);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(seven_point_exact),
        cmocka_unit_test(seven_point_paths_agree),
    };
    return cmocka_run_group_tests_name("fundamental_7pt", tests, NULL, NULL);
}
