/*
 * Two images, EN §5.1–5.2: E from an orientation, its projection onto the essential
 * manifold, the linear estimate from n >= 8 points (src/two/essential.c).
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "porient.h"
#include "testutil.h"
#include "relative_fixtures.h"

static void essential_from_orientation_values(void **state)
{
    pair_scene s;
    double E[9], F[9], Ef[9], F2[9], T3[3];
    size_t i;
    int kind, k;
    (void)state;
    for (kind = GENERAL; kind <= SIDEWAYS; kind++) {
        make_scene(&s, kind, 11 + (unsigned)kind);
        for (k = 0; k < 3; k++)
            T3[k] = 3.0 * s.T[k];
        assert_int_equal(po_essential_from_orientation(s.R, T3, E), PO_OK);
        for (k = 0; k < 9; k++)
            assert_near(E[k], 3.0 * s.E[k], 1e-13);
        /* coplanarity n1^T E n2 = 0 for every point */
        for (i = 0; i < NPT; i++)
            assert_near(epi_residual(E, s.n1 + 3 * i, s.n2 + 3 * i), 0, 1e-13);
        /* E = K1^T F K2 with F from the pixel cameras by the determinant form (EN §5.1) */
        assert_int_equal(po_fundamental_from_projections(s.P1, s.P2, F), PO_OK);
        assert_int_equal(po_essential_from_fundamental(F, s.K1, s.K2, Ef), PO_OK);
        assert_up_to_scale(Ef, s.E, 9, 1e-10);
        assert_int_equal(po_fundamental_from_essential(s.E, s.K1, s.K2, F2), PO_OK);
        assert_up_to_scale(F2, F, 9, 1e-10);
        assert_near(sqrt(dot(F2, F2, 9)), 1.0, 1e-14);
    }
}

static void essential_from_orientation_bad_input(void **state)
{
    double R[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1}, T[3] = {1, 0, 0}, Z[3] = {0, 0, 0}, E[9];
    double K0[9] = {0}, E0[9] = {1, 2, 3, 4, 5, 6, 7, 8, 9}, keep[9];
    (void)state;
    memcpy(keep, E0, sizeof keep);
    assert_int_equal(po_essential_from_orientation(NULL, T, E), PO_EINVAL);
    assert_int_equal(po_essential_from_orientation(R, T, NULL), PO_EINVAL);
    assert_int_equal(po_essential_from_orientation(R, Z, E0), PO_EDEGENERATE);
    T[1] = NAN;
    assert_int_equal(po_essential_from_orientation(R, T, E0), PO_ENONFINITE);
    assert_vec_near(E0, keep, 9, 0);
    assert_int_equal(po_essential_from_fundamental(NULL, R, R, E), PO_EINVAL);
    assert_int_equal(po_fundamental_from_essential(E0, K0, R, E), PO_EDEGENERATE);
    R[4] = INFINITY;
    assert_int_equal(po_essential_from_fundamental(E0, R, R, E), PO_ENONFINITE);
    assert_int_equal(po_fundamental_from_essential(E0, R, R, E), PO_ENONFINITE);
}

/* E E^T E = E and det E = 0 hold exactly for singular values (1, 1, 0) */
static void assert_essential(const double E[9], double tol)
{
    double Et[9], A[9], B[9];
    int k;
    mat3t(E, Et);
    mat3mul(E, Et, A);
    mat3mul(A, E, B);
    for (k = 0; k < 9; k++)
        assert_near(B[k], E[k], tol);
    assert_near(E[0] * (E[4] * E[8] - E[5] * E[7]) - E[1] * (E[3] * E[8] - E[5] * E[6]) +
                    E[2] * (E[3] * E[7] - E[4] * E[6]),
                0, tol);
}

static void essential_project_values(void **state)
{
    pair_scene s;
    tu_rng r;
    double M[9], E[9], Er[9], rank1[9] = {1, 2, 3, 2, 4, 6, 3, 6, 9};
    int k, trial;
    (void)state;
    tu_seed(&r, 5);
    make_scene(&s, GENERAL, 3);
    /* an essential matrix of any scale and sign projects to itself (norm √2) */
    for (k = 0; k < 9; k++)
        M[k] = -7.5 * s.E[k];
    assert_int_equal(po_essential_project(M, E), PO_OK);
    assert_up_to_scale(E, s.E, 9, 1e-14);
    assert_near(sqrt(dot(E, E, 9)), sqrt(2.0), 1e-14);
    assert_essential(E, 1e-14);
    for (trial = 0; trial < 20; trial++) {
        double d0 = 0, d1;
        for (k = 0; k < 9; k++)
            M[k] = tu_uniform(&r, -1, 1);
        assert_int_equal(po_essential_project(M, E), PO_OK);
        assert_essential(E, 1e-14);
        /* nearest on the manifold: closer to M (scaled by its best factor) than a random
         * other essential matrix */
        po_essential_from_orientation(s.R, s.T, Er);
        {
            double a = dot(M, E, 9) / 2.0, b = dot(M, Er, 9) / 2.0;
            for (k = 0; k < 9; k++) {
                d0 += (M[k] - a * E[k]) * (M[k] - a * E[k]);
            }
            d1 = 0;
            for (k = 0; k < 9; k++)
                d1 += (M[k] - b * Er[k]) * (M[k] - b * Er[k]);
            assert_true(d0 <= d1 + 1e-15);
        }
        /* idempotent */
        assert_int_equal(po_essential_project(E, Er), PO_OK);
        assert_vec_near(Er, E, 9, 1e-14);
    }
    assert_int_equal(po_essential_project(rank1, E), PO_EDEGENERATE);
    assert_int_equal(po_essential_project(NULL, E), PO_EINVAL);
    M[3] = NAN;
    assert_int_equal(po_essential_project(M, E), PO_ENONFINITE);
}

static void essential_8pt_exact_and_noisy(void **state)
{
    int kind;
    (void)state;
    for (kind = GENERAL; kind <= SIDEWAYS; kind++) {
        pair_scene s;
        double E[9];
        make_scene(&s, kind, 200 + (unsigned)kind);
        assert_int_equal(po_essential_8pt(8, s.n1, s.n2, E), PO_OK);
        assert_up_to_scale(E, s.E, 9, 1e-9);
        assert_int_equal(po_essential_8pt(NPT, s.n1, s.n2, E), PO_OK);
        assert_up_to_scale(E, s.E, 9, 1e-9);
        assert_essential(E, 1e-14);
    }
    {
        /* noise of 0.5 px: E close, on the manifold */
        pair_scene s;
        tu_rng r;
        double E[9], x1[3 * NPT], x2[3 * NPT], m1[3 * NPT], m2[3 * NPT];
        size_t i;
        make_scene(&s, GENERAL, 300);
        tu_seed(&r, 301);
        tu_project(s.P1, NPT, s.X, 0.5, &r, x1);
        tu_project(s.P2, NPT, s.X, 0.5, &r, x2);
        /* K upper triangular, K33 = 1: invert by back substitution on each point */
        for (i = 0; i < NPT; i++) {
            const double *K[2] = {s.K1, s.K2};
            const double *x[2] = {x1 + 3 * i, x2 + 3 * i};
            double *m[2] = {m1 + 3 * i, m2 + 3 * i};
            int c;
            for (c = 0; c < 2; c++) {
                double v = (x[c][1] - K[c][5]) / K[c][4];
                m[c][0] = (x[c][0] - K[c][2] - K[c][1] * v) / K[c][0];
                m[c][1] = v;
                m[c][2] = 1;
            }
        }
        assert_int_equal(po_essential_8pt(NPT, m1, m2, E), PO_OK);
        assert_essential(E, 1e-14);
        assert_true(tu_scale_free_dist(E, s.E, 9) < 0.05);
    }
}

/*
 * Issue 12 §2: po_essential_8pt inherits the 8-point's normal equations. Exact data with one
 * correspondence 10…10⁴ times farther out than the rest (in image 1, in image 2): the
 * Sampson RMS at most 10 times (plus 1e-14 and 1e-15 of the largest coordinate: rounding)
 * that of the SVD of the same conditioned system (tu_svd_8pt), both projected by
 * po_essential_project.
 */
static void essential_8pt_far_point(void **state)
{
    int which, k;
    unsigned long long seed;
    (void)state;
    for (which = 1; which <= 2; which++)
        for (k = 1; k <= 4; k++)
            for (seed = 1; seed <= 4; seed++) {
                pair_scene s;
                double E[9], F[9], Er[9], est, ref, eps_floor;
                make_scene(&s, GENERAL, 500 + seed);
                tu_far_correspondence(NPT, s.n1, s.n2, s.E, pow(10.0, k), which,
                                      1.1 * (double)seed);
                assert_int_equal(po_essential_8pt(NPT, s.n1, s.n2, E), PO_OK);
                tu_svd_8pt(NPT, s.n1, s.n2, F);
                assert_int_equal(po_essential_project(F, Er), PO_OK);
                est = tu_sampson_rms(E, NPT, s.n1, s.n2);
                ref = tu_sampson_rms(Er, NPT, s.n1, s.n2);
                eps_floor = 1e-14 + 1e-15 * fmax(tu_absmax(s.n1, 3 * NPT), tu_absmax(s.n2, 3 * NPT));
                if (getenv("PORIENT_TEST_VERBOSE") || !(est <= 10.0 * ref + eps_floor))
                    print_message("far 1e%d in image %d, seed %llu: Sampson RMS %.3g, SVD %.3g\n",
                                  k, which, seed, est, ref);
                assert_true(est <= 10.0 * ref + eps_floor);
            }
}

static void essential_8pt_bad_input(void **state)
{
    pair_scene s;
    double E[9] = {0}, keep[9] = {0}, a[3 * NPT], X[4 * NPT], h[3] = {3, 3, 0};
    double c[3] = {0, 0, 10};
    tu_rng r;
    (void)state;
    make_scene(&s, GENERAL, 9);
    assert_int_equal(po_essential_8pt(NPT, NULL, s.n2, E), PO_EINVAL);
    assert_int_equal(po_essential_8pt(7, s.n1, s.n2, E), PO_ETOOFEW);
    memcpy(a, s.n1, sizeof a);
    a[5] = INFINITY;
    assert_int_equal(po_essential_8pt(NPT, a, s.n2, E), PO_ENONFINITE);
    memcpy(a, s.n1, sizeof a);
    a[5] = 0; /* a point at infinity */
    assert_int_equal(po_essential_8pt(NPT, a, s.n2, E), PO_EDEGENERATE);
    /* all object points on a plane: the system has rank 6 */
    tu_seed(&r, 10);
    tu_random_points(&r, NPT, c, h, X);
    {
        double P1[12] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0}, P2[12], C2[3] = {1, 0.2, 0.1};
        double I[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1}, Rr[9], y1[3 * NPT], y2[3 * NPT];
        tu_look_at(C2, c, 0.2, Rr);
        tu_compose(I, Rr, C2, P2);
        tu_project(P1, NPT, X, 0, NULL, y1);
        tu_project(P2, NPT, X, 0, NULL, y2);
        assert_int_equal(po_essential_8pt(NPT, y1, y2, E), PO_EDEGENERATE);
    }
    assert_vec_near(E, keep, 9, 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(essential_from_orientation_values),
        cmocka_unit_test(essential_from_orientation_bad_input),
        cmocka_unit_test(essential_project_values),
        cmocka_unit_test(essential_8pt_exact_and_noisy),
        cmocka_unit_test(essential_8pt_far_point),
        cmocka_unit_test(essential_8pt_bad_input),
    };
    return cmocka_run_group_tests_name("essential", tests, NULL, NULL);
}
