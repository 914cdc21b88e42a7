/* DE §3.1.2: correction grids P_a = dK · P and the image conventions (src/io/grid.c). */
#define _POSIX_C_SOURCE 200809L /* mkstemp, fdopen */
#include <float.h>
#include <locale.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "porient.h"
#include "testutil.h"


/* Bilinear grid: exact for an affine field, clamped outside, and correct ∘ uncorrect = id. */
static void test_grid(void **state)
{
    double d[2 * 5 * 4], v[2], xa[2], x[2], back[2];
    po_grid g;
    tu_rng r;
    size_t i, j;
    (void)state;
    g.nx = 5, g.ny = 4, g.x0 = -0.5, g.y0 = -0.5, g.dx = 160, g.dy = 192, g.d = d;
    /* Δ(x, y) = (a + b x + c y, e − f x + h y): bilinear interpolation reproduces it */
    for (j = 0; j < g.ny; j++)
        for (i = 0; i < g.nx; i++) {
            double X = g.x0 + (double)i * g.dx, Y = g.y0 + (double)j * g.dy;
            d[2 * (g.nx * j + i)] = 0.3 + 1e-3 * X - 2e-3 * Y;
            d[2 * (g.nx * j + i) + 1] = -0.2 - 3e-3 * X + 1e-3 * Y;
        }
    assert_int_equal(po_grid_eval(&g, 100.25, 300.5, v), PO_OK);
    assert_near(v[0], 0.3 + 1e-3 * 100.25 - 2e-3 * 300.5, 1e-14);
    assert_near(v[1], -0.2 - 3e-3 * 100.25 + 1e-3 * 300.5, 1e-14);
    /* beyond the last node: the value at the border */
    assert_int_equal(po_grid_eval(&g, 1e4, -50, v), PO_OK);
    assert_near(v[0], 0.3 + 1e-3 * 639.5 - 2e-3 * -0.5, 1e-14);
    /* a non-affine field: random node values, Newton inversion */
    tu_seed(&r, 3);
    for (i = 0; i < 40; i++)
        d[i] = tu_uniform(&r, -3, 3);
    for (i = 0; i < 1000; i++) {
        xa[0] = tu_uniform(&r, -100, 740);
        xa[1] = tu_uniform(&r, -100, 676);
        assert_int_equal(po_correct_point(&g, xa, x), PO_OK);
        assert_int_equal(po_grid_eval(&g, xa[0], xa[1], v), PO_OK);
        assert_near(x[0], xa[0] - v[0], 1e-12);
        assert_int_equal(po_uncorrect_point(&g, x, back), PO_OK);
        assert_near(back[0], xa[0], 1e-9);
        assert_near(back[1], xa[1], 1e-9);
    }
    /* bad input */
    assert_int_equal(po_grid_eval(NULL, 0, 0, v), PO_EINVAL);
    assert_int_equal(po_grid_eval(&g, NAN, 0, v), PO_ENONFINITE);
    x[0] = INFINITY;
    assert_int_equal(po_uncorrect_point(&g, x, back), PO_ENONFINITE);
    assert_int_equal(po_correct_point(&g, x, NULL), PO_EINVAL);
    g.nx = 1;
    assert_int_equal(po_correct_point(&g, xa, x), PO_EINVAL);
    /* steep random corrections (up to 8 grid spacings: the map folds, Newton from x alone
     * cycles for some points): the closed-form search always finds a solution */
    for (i = 0; i < 3000; i++) {
        size_t n = 2 + i % 3, k;
        g.nx = g.ny = n, g.dx = g.dy = 1, g.x0 = g.y0 = 0;
        for (k = 0; k < 2 * n * n; k++)
            d[k] = tu_uniform(&r, -2, 2) * (double)(1 + i % 4);
        x[0] = tu_uniform(&r, -4, 5 + (double)n);
        x[1] = tu_uniform(&r, -4, 5 + (double)n);
        assert_int_equal(po_uncorrect_point(&g, x, back), PO_OK);
        assert_int_equal(po_correct_point(&g, back, v), PO_OK);
        assert_near(v[0], x[0], 1e-9);
        assert_near(v[1], x[1], 1e-9);
    }
    /* corrections of up to 10⁶ grid spacings (and points as far): solved to the rounding of
     * the coordinates, where 1e-12 of a spacing is below their last digit */
    for (i = 0; i < 5000; i++) {
        size_t n = 2 + i % 3, k;
        double s = i % 2 ? 1e6 : 1.0;
        g.nx = g.ny = n, g.dx = g.dy = 1, g.x0 = g.y0 = 0;
        for (k = 0; k < 2 * n * n; k++)
            d[k] = tu_uniform(&r, -1e6, 1e6);
        x[0] = tu_uniform(&r, -4, 5 + (double)n) * s;
        x[1] = tu_uniform(&r, -4, 5 + (double)n) * s;
        assert_int_equal(po_uncorrect_point(&g, x, back), PO_OK);
        assert_int_equal(po_correct_point(&g, back, v), PO_OK);
        /* the residual bound of po_uncorrect_point: 1e3 · 64 ε · (|x_a| + |Δ| + |x|) */
        assert_near(v[0], x[0], 1e3 * 64 * DBL_EPSILON * 2e7);
        assert_near(v[1], x[1], 1e3 * 64 * DBL_EPSILON * 2e7);
    }
    /* PO_ENOCONVERGE: corrections that change by 10¹² … 10³⁰⁰ grid spacings from node to
     * node fold the map so steeply that no double resolves the solution inside a cell */
    {
        static const double steep[8] = {0.05, -0.83, -0.62, 0.33, 0.78, -0.30, -0.87, -0.96};
        static const double scale[3] = {1e12, 1e100, 1e300};
        g.nx = g.ny = 2, g.dx = g.dy = 1, g.x0 = g.y0 = 0;
        for (j = 0; j < 3; j++) {
            for (i = 0; i < 8; i++)
                d[i] = steep[i] * scale[j];
            x[0] = 1.03, x[1] = -3.31, back[0] = back[1] = 42;
            assert_int_equal(po_uncorrect_point(&g, x, back), PO_ENOCONVERGE);
            assert_true(back[0] == 42 && back[1] == 42); /* untouched */
        }
    }
    /* a fold (g(a) = a − Δ(a) not monotone, three solutions): whatever is returned solves it */
    g.nx = 2, g.ny = 2, g.dx = 1, g.dy = 1, g.x0 = 0, g.y0 = 0;
    d[0] = 0, d[1] = 0, d[2] = 5, d[3] = 0, d[4] = 0, d[5] = 0, d[6] = 5, d[7] = 0;
    for (i = 0; i < 50; i++) {
        x[0] = tu_uniform(&r, -8, 4), x[1] = 0.5;
        assert_int_equal(po_uncorrect_point(&g, x, back), PO_OK);
        assert_int_equal(po_correct_point(&g, back, v), PO_OK);
        assert_near(v[0], x[0], 1e-9);
    }
}

/* Conventions: corner → centre is the half-pixel shift of FORMATS.md. */
static void test_convention(void **state)
{
    double H[9], Pw[12], P[12], X[4] = {10, 20, 30, 1}, o[3] = {1e6, 2e6, 300}, Xo[4], a[3],
                                         b[3];
    const double want[9] = {1, 0, -0.5, 0, 1, -0.5, 0, 0, 1};
    const double up[9] = {1, 0, -384, 0, -1, 288, 0, 0, 1};
    int i, j;
    (void)state;
    assert_int_equal(po_convention_matrix(PO_ORIGIN_CENTRE, PO_YAXIS_DOWN, 0, 0, H), PO_OK);
    assert_vec_near(H, want, 9, 0);
    assert_int_equal(po_convention_matrix(PO_ORIGIN_IMAGE_CENTRE, PO_YAXIS_UP, 768, 576, H),
                     PO_OK);
    assert_vec_near(H, up, 9, 0);
    assert_int_equal(po_convention_matrix(PO_ORIGIN_IMAGE_CENTRE, PO_YAXIS_UP, 0, 576, H),
                     PO_EINVAL);
    assert_int_equal(po_convention_matrix(3, 0, 1, 1, H), PO_EINVAL);
    assert_int_equal(po_convention_matrix(0, 2, 1, 1, H), PO_EINVAL);
    /* offset: P_offset (X − o) = P_world X */
    for (i = 0; i < 12; i++)
        P[i] = (double)((i * 7) % 5) - 1.5 + (i % 4 == i / 4 ? 3 : 0);
    assert_int_equal(po_camera_remove_offset(P, o, Pw), PO_OK);
    for (i = 0; i < 3; i++)
        Xo[i] = X[i] + o[i];
    Xo[3] = 1;
    for (i = 0; i < 3; i++) {
        a[i] = b[i] = 0;
        for (j = 0; j < 4; j++) {
            a[i] += P[4 * i + j] * X[j];
            b[i] += Pw[4 * i + j] * Xo[j];
        }
    }
    assert_vec_near(a, b, 3, 1e-6);
    assert_int_equal(po_camera_remove_offset(P, NULL, Pw), PO_EINVAL);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_grid),
        cmocka_unit_test(test_convention),
    };
    return cmocka_run_group_tests_name("grid", tests, NULL, NULL);
}
