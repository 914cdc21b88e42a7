/*
 * Two images, EN §5.2: the five-point solver (src/two/essential_5pt.c).
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "porient.h"
#include "testutil.h"
#include "relative_fixtures.h"

static void essential_5pt_exact(void **state)
{
    double worst = 0;
    int kind, seed;
    (void)state;
    for (kind = GENERAL; kind <= SIDEWAYS; kind++)
        for (seed = 0; seed < 20; seed++) {
            pair_scene s;
            double Es[90], d;
            int nsol = -1, k, i, first = (seed * 7) % (NPT - 5);
            make_scene(&s, kind, 100 + (unsigned)(31 * seed + kind));
            assert_int_equal(po_essential_5pt(s.n1 + 3 * first, s.n2 + 3 * first, Es, &nsol),
                             PO_OK);
            assert_true(nsol >= 1 && nsol <= 10);
            assert_true(nsol % 2 == 0); /* complex roots come in pairs: 10 - 2k real */
            d = best_root_distance(Es, nsol, s.E, NULL);
            assert_true(d <= 1e-8);
            if (d > worst)
                worst = d;
            /* every root: norm √2, on the essential manifold, fits the five points */
            for (k = 0; k < nsol; k++) {
                const double *E = Es + 9 * k;
                double big = 0;
                assert_near(sqrt(dot(E, E, 9)), sqrt(2.0), 1e-12);
                for (i = 0; i < 9; i++)
                    if (fabs(E[i]) > fabs(big))
                        big = E[i];
                assert_true(big > 0);
                for (i = 0; i < 5; i++)
                    assert_near(epi_residual(E, s.n1 + 3 * (first + i), s.n2 + 3 * (first + i)),
                                0, 1e-9);
            }
        }
    print_message("5-point: worst distance of the best root to the true E: %.2e\n", worst);
}

/*
 * Many five-point sets (300, every kind of motion): the real roots of the degree-10
 * polynomial are found by Sturm bisection, or — for a non-generic Sturm sequence or a huge
 * root bound — by the derivative cascade. Either way: the true E among the roots, an even
 * count (complex roots come in pairs, so a lost real root shows), the true root on the
 * essential manifold (2 E E^T E - tr(E E^T) E = 0 and det E = 0, checked here directly)
 * and the roots distinct (no root found twice).
 */
static void essential_5pt_many_sets(void **state)
{
    double worst = 0, worst_c = 0;
    int kind, seed;
    (void)state;
    for (kind = GENERAL; kind <= SIDEWAYS; kind++)
        for (seed = 0; seed < 100; seed++) {
            pair_scene s;
            double Es[90], d;
            int nsol = -1, k, j, b = 0, first = (seed * 3) % (NPT - 5);
            make_scene(&s, kind, 5000 + (unsigned)(17 * seed + kind));
            assert_int_equal(po_essential_5pt(s.n1 + 3 * first, s.n2 + 3 * first, Es, &nsol),
                             PO_OK);
            assert_true(nsol >= 1 && nsol <= 10 && nsol % 2 == 0);
            d = best_root_distance(Es, nsol, s.E, &b);
            assert_true(d <= 1e-8);
            worst = fmax(worst, d);
            {
                /* the true root: on the essential manifold to rounding (the others may be
                 * ill-conditioned, e.g. in forward motion; their fit is tested above) */
                const double *E = Es + 9 * b;
                double Et[9], EEt[9], EEtE[9], tr, c = 0, det;
                mat3t(E, Et);
                mat3mul(E, Et, EEt);
                mat3mul(EEt, E, EEtE);
                tr = EEt[0] + EEt[4] + EEt[8];
                for (j = 0; j < 9; j++)
                    c = fmax(c, fabs(2 * EEtE[j] - tr * E[j]));
                det = E[0] * (E[4] * E[8] - E[5] * E[7]) - E[1] * (E[3] * E[8] - E[5] * E[6]) +
                      E[2] * (E[3] * E[7] - E[4] * E[6]);
                assert_true(c < 1e-9 && fabs(det) < 1e-9);
                worst_c = fmax(worst_c, fmax(c, fabs(det)));
            }
            for (k = 0; k < nsol; k++)
                for (j = 0; j < k; j++) /* distinct roots */
                    assert_true(best_root_distance(Es + 9 * j, 1, Es + 9 * k, NULL) > 1e-6);
        }
    print_message("5-point, 300 sets: worst best-root distance %.1e, worst constraint %.1e\n",
                  worst, worst_c);
}

static void essential_5pt_scale_and_sign_invariant(void **state)
{
    pair_scene s;
    double a[15], b[15], Es[90], Eb[90];
    int i, n1, n2;
    (void)state;
    make_scene(&s, GENERAL, 77);
    for (i = 0; i < 15; i++) {
        a[i] = s.n1[i] * (i / 3 % 2 ? -3.0 : 0.5);
        b[i] = s.n2[i] * 1e3;
    }
    assert_int_equal(po_essential_5pt(s.n1, s.n2, Es, &n1), PO_OK);
    assert_int_equal(po_essential_5pt(a, b, Eb, &n2), PO_OK);
    assert_int_equal(n1, n2);
    assert_true(best_root_distance(Eb, n2, s.E, NULL) <= 1e-8);
}

static void essential_5pt_bad_input(void **state)
{
    pair_scene s;
    double a[15], Es[90], keep[90];
    int nsol = 42;
    (void)state;
    make_scene(&s, GENERAL, 8);
    memset(Es, 0, sizeof Es);
    memcpy(keep, Es, sizeof Es);
    assert_int_equal(po_essential_5pt(NULL, s.n2, Es, &nsol), PO_EINVAL);
    assert_int_equal(po_essential_5pt(s.n1, s.n2, NULL, &nsol), PO_EINVAL);
    assert_int_equal(po_essential_5pt(s.n1, s.n2, Es, NULL), PO_EINVAL);
    memcpy(a, s.n1, sizeof a);
    a[7] = NAN;
    assert_int_equal(po_essential_5pt(a, s.n2, Es, &nsol), PO_ENONFINITE);
    /* a repeated correspondence: only four independent constraints */
    memcpy(a, s.n1, sizeof a);
    {
        double b[15];
        memcpy(b, s.n2, sizeof b);
        memcpy(a + 12, a + 3, 3 * sizeof(double));
        memcpy(b + 12, b + 3, 3 * sizeof(double));
        assert_int_equal(po_essential_5pt(a, b, Es, &nsol), PO_EDEGENERATE);
    }
    memset(a, 0, sizeof a);
    assert_int_equal(po_essential_5pt(a, s.n2, Es, &nsol), PO_EDEGENERATE);
    assert_int_equal(nsol, 42);
    assert_vec_near(Es, keep, 90, 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(essential_5pt_exact),
        cmocka_unit_test(essential_5pt_many_sets),
        cmocka_unit_test(essential_5pt_scale_and_sign_invariant),
        cmocka_unit_test(essential_5pt_bad_input),
    };
    return cmocka_run_group_tests_name("essential_5pt", tests, NULL, NULL);
}
