/*
 * Two images: the focal lengths from F (Bougnoux; src/two/focal.c).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "porient.h"
#include "testutil.h"
#include "two_fixtures.h"

static void focal_lengths(void **state)
{
    double F[9], f1, f2, pp1[2], pp2[2];
    int m;
    unsigned long long s;
    (void)state;
    for (m = 0; m < 2; m++) /* generic and forward motion (the axes must not meet) */
        for (s = 1; s <= 20; s++) {
            make_pair(700 * (unsigned long long)m + s, (enum motion)m, 8, 0, 1);
            pp1[0] = g_pair.K1[2]; pp1[1] = g_pair.K1[5];
            pp2[0] = g_pair.K2[2]; pp2[1] = g_pair.K2[5];
            assert_int_equal(po_fundamental_from_projections(g_pair.P1, g_pair.P2, F), PO_OK);
            assert_int_equal(po_focal_lengths_from_fundamental(F, pp1, pp2, &f1, &f2), PO_OK);
            assert_rel(f1, g_pair.K1[0], 1e-6);
            assert_rel(f2, g_pair.K2[0], 1e-6);
        }
    /* critical: both optical axes through the same object point (coplanar with the base) */
    {
        double X01[3] = {5, 1, 0.5}, X02[3] = {1, 5, -0.5}, O[3] = {0, 0, 0};
        tu_look_at(X01, O, 0.1, g_pair.R1);
        tu_look_at(X02, O, -0.1, g_pair.R2);
        tu_compose(g_pair.K1, g_pair.R1, X01, g_pair.P1);
        tu_compose(g_pair.K2, g_pair.R2, X02, g_pair.P2);
        assert_int_equal(po_fundamental_from_projections(g_pair.P1, g_pair.P2, F), PO_OK);
        f1 = f2 = -1;
        assert_int_equal(po_focal_lengths_from_fundamental(F, pp1, pp2, &f1, &f2),
                         PO_EDEGENERATE);
        assert_true(f1 == -1 && f2 == -1);
    }
    /* critical: parallel optical axes (pure sideways motion, equal rotations) */
    {
        double X01[3] = {-0.5, 0, -6}, X02[3] = {0.5, 0.1, -6}, t1[3] = {-0.5, 0, 0};
        tu_look_at(X01, t1, 0.0, g_pair.R1);
        tu_compose(g_pair.K1, g_pair.R1, X01, g_pair.P1);
        tu_compose(g_pair.K2, g_pair.R1, X02, g_pair.P2);
        assert_int_equal(po_fundamental_from_projections(g_pair.P1, g_pair.P2, F), PO_OK);
        assert_int_equal(po_focal_lengths_from_fundamental(F, pp1, pp2, &f1, &f2),
                         PO_EDEGENERATE);
    }
    assert_int_equal(po_focal_lengths_from_fundamental(NULL, pp1, pp2, &f1, &f2), PO_EINVAL);
    assert_int_equal(po_focal_lengths_from_fundamental(F, pp1, pp2, NULL, &f2), PO_EINVAL);
    pp2[1] = INFINITY;
    assert_int_equal(po_focal_lengths_from_fundamental(F, pp1, pp2, &f1, &f2), PO_ENONFINITE);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(focal_lengths),
    };
    return cmocka_run_group_tests_name("focal", tests, NULL, NULL);
}
