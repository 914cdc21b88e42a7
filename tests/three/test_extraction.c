/*
 * Three images, DE §5.3: epipoles, F and P from the tensor (src/three/extraction.c).
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "porient.h"
#include "testutil.h"
#include "three_fixtures.h"

/* camera [I|0] and the other two transformed by H with P1 H = [I|0] */

static void extraction_exact(void **state)
{
    tu_rng r;
    int col, trial;
    (void)state;
    tu_seed(&r, 551);
    for (trial = 0; trial < 10; trial++) {
        scene s;
        double T[27], e2[3], e3[3], E2[3], E3[3], F12[9], F13[9], P2[12], P3[12], Tp[27];
        double X[4 * 20];
        int i, n;
        col = trial % 2;
        make_scene(&r, col, &s);
        true_tensor(&s, T);
        /* the epipoles: images of camera 1's centre */
        assert_int_equal(po_trifocal_epipoles(T, e2, e3), PO_OK);
        for (i = 0; i < 3; i++) {
            E2[i] = dot4(s.P[1] + 4 * i, s.C[0]);
            E3[i] = dot4(s.P[2] + 4 * i, s.C[0]);
        }
        assert_up_to_scale(e2, E2, 3, 1e-10);
        assert_up_to_scale(e3, E3, 3, 1e-10);
        /* F12, F13 in porient's orientation: x1ᵀ F12 x2 = 0, x1ᵀ F13 x3 = 0 */
        assert_int_equal(po_trifocal_fundamental(T, F12, F13), PO_OK);
        random_points(&r, 20, X);
        for (n = 0; n < 20; n++) {
            double x[3][3], Fx[3];
            for (i = 0; i < 3; i++) {
                project(s.P[i], X + 4 * n, x[i]);
                po_normalize(3, x[i]);
            }
            for (i = 0; i < 3; i++)
                Fx[i] = F12[3 * i] * x[1][0] + F12[3 * i + 1] * x[1][1] + F12[3 * i + 2] * x[1][2];
            assert_near(x[0][0] * Fx[0] + x[0][1] * Fx[1] + x[0][2] * Fx[2], 0.0, 1e-10);
            for (i = 0; i < 3; i++)
                Fx[i] = F13[3 * i] * x[2][0] + F13[3 * i + 1] * x[2][1] + F13[3 * i + 2] * x[2][2];
            assert_near(x[0][0] * Fx[0] + x[0][1] * Fx[1] + x[0][2] * Fx[2], 0.0, 1e-10);
        }
        /* cameras with P1 = [I|0] reproducing T */
        assert_int_equal(po_trifocal_projections(T, P2, P3), PO_OK);
        assert_int_equal(po_trifocal_from_projections(I34, P2, P3, Tp), PO_OK);
        assert_up_to_scale(Tp, T, 27, 1e-10);
    }
}

static void extraction_bad_input(void **state)
{
    double T[27] = {0}, e[3] = {4, 4, 4}, F[9], P[12], Q[12];
    (void)state;
    assert_int_equal(po_trifocal_epipoles(NULL, e, e), PO_EINVAL);
    assert_int_equal(po_trifocal_fundamental(NULL, F, F), PO_EINVAL);
    assert_int_equal(po_trifocal_projections(NULL, P, Q), PO_EINVAL);
    assert_int_equal(po_trifocal_projections(T, NULL, Q), PO_EINVAL);
    assert_int_equal(po_trifocal_epipoles(T, e, e), PO_EDEGENERATE);
    assert_int_equal(po_trifocal_fundamental(T, F, NULL), PO_EDEGENERATE);
    assert_int_equal(po_trifocal_projections(T, P, Q), PO_EDEGENERATE);
    T[4] = NAN;
    assert_int_equal(po_trifocal_epipoles(T, e, NULL), PO_ENONFINITE);
    assert_int_equal(po_trifocal_fundamental(T, NULL, F), PO_ENONFINITE);
    assert_int_equal(po_trifocal_projections(T, P, Q), PO_ENONFINITE);
    assert_near(e[0], 4, 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(extraction_exact),
        cmocka_unit_test(extraction_bad_input),
    };
    return cmocka_run_group_tests_name("extraction", tests, NULL, NULL);
}
