/* Lens models as correction grids and back (src/io/distortion_grid.c). */
#include <string.h>

#include "porient.h"
#include "testutil.h"

static void set(po_distortion *d, int model, double f, double cx, double cy, const double *p)
{
    int i;
    assert_int_equal(po_distortion_init(d, model), PO_OK);
    d->fx = d->fy = f, d->cx = cx, d->cy = cy;
    for (i = 0; i < po_distortion_nparams(model); i++)
        d->p[i] = p[i];
}

static void grid_of(po_grid *g, double *store, size_t nx, size_t ny)
{
    g->nx = nx, g->ny = ny, g->x0 = 0.0, g->y0 = 0.0;
    g->dx = 1279.0 / (double)(nx - 1), g->dy = 959.0 / (double)(ny - 1);
    g->d = store;
}

/* model → grid: nodes agree with the model's own undistortion; the residual is measured
 * and shrinks as h² (bilinear interpolation); grid → model returns the parameters. */
static void test_round_trip(void **state)
{
    static const double p5[5] = {-0.21, 0.05, 8e-4, -5e-4, -0.004};
    static double store[2 * 64 * 64];
    po_distortion d, fit;
    po_grid g;
    double res[2], res_fine[2], fres[2], xa[2], x[2];
    int i;
    (void)state;
    set(&d, PO_DIST_OPENCV, 900.0, 639.5, 479.5, p5);
    grid_of(&g, store, 9, 7);
    assert_int_equal(po_distortion_to_grid(&d, &g, res), PO_OK);
    /* node (3, 2): Δ = x_a − undistort(x_a) */
    xa[0] = 3 * g.dx, xa[1] = 2 * g.dy;
    assert_int_equal(po_undistort_points(&d, 1, xa, x, NULL), PO_OK);
    assert_near(store[2 * (9 * 2 + 3)], xa[0] - x[0], 1e-12);
    assert_near(store[2 * (9 * 2 + 3) + 1], xa[1] - x[1], 1e-12);
    assert_true(res[0] > 0.01 && res[1] <= res[0]); /* a coarse grid loses something */
    grid_of(&g, store, 64, 64);
    assert_int_equal(po_distortion_to_grid(&d, &g, res_fine), PO_OK);
    /* 63/8 ≈ 7.9 times finer: the error of bilinear interpolation falls as h² (≈ 62×) */
    assert_true(res_fine[0] < res[0] / 30.0);
    /* the grid's nodes are exact samples: the fit recovers the parameters */
    assert_int_equal(po_distortion_init(&fit, PO_DIST_OPENCV), PO_OK);
    fit.fx = fit.fy = 900.0, fit.cx = 639.5, fit.cy = 479.5;
    assert_int_equal(po_distortion_from_grid(&g, &fit, fres), PO_OK);
    for (i = 0; i < 5; i++)
        assert_near(fit.p[i], p5[i], 1e-9);
    assert_true(fres[0] < 1e-9);
    /* a rational model on the same grid: nonlinear fit, residual reported */
    {
        po_distortion rat;
        static const double p8[8] = {-0.21, 0.05, 8e-4, -5e-4, -0.004, 0.03, -0.01, 0.002};
        set(&rat, PO_DIST_OPENCV_RATIONAL, 900.0, 639.5, 479.5, p8);
        assert_int_equal(po_distortion_to_grid(&rat, &g, NULL), PO_OK);
        memset(rat.p, 0, sizeof rat.p);
        assert_int_equal(po_distortion_from_grid(&g, &rat, fres), PO_OK);
        assert_true(fres[0] < 1e-8);
    }
    /* a simpler model than the grid's: the loss is the residual */
    {
        po_distortion sr;
        assert_int_equal(po_distortion_init(&sr, PO_DIST_COLMAP_SIMPLE_RADIAL), PO_OK);
        sr.fx = sr.fy = 900.0, sr.cx = 639.5, sr.cy = 479.5;
        set(&d, PO_DIST_OPENCV, 900.0, 639.5, 479.5, p5);
        assert_int_equal(po_distortion_to_grid(&d, &g, NULL), PO_OK);
        assert_int_equal(po_distortion_from_grid(&g, &sr, fres), PO_OK);
        assert_true(fres[0] > 0.1 && fres[1] > 0.01);
        assert_true(sr.p[0] < 0.0);
    }
}

/* the photogrammetric model: exact nodes, Δ = −correction, fit exact */
static void test_photogrammetric(void **state)
{
    static const double p[5] = {-2.1e-4, 3.5e-7, -1.1e-10, 1.4e-5, -2.2e-5};
    double store[2 * 5 * 4], in[2], out[2];
    po_distortion d, fit;
    po_grid g;
    int i;
    (void)state;
    set(&d, PO_DIST_PHOTOGRAMMETRIC, 24.5, 0.01, -0.03, p);
    g.nx = 5, g.ny = 4, g.x0 = -18, g.y0 = -12, g.dx = 9, g.dy = 8, g.d = store;
    assert_int_equal(po_distortion_to_grid(&d, &g, NULL), PO_OK);
    in[0] = -18 + 9, in[1] = -12 + 16;
    assert_int_equal(po_undistort_points(&d, 1, in, out, NULL), PO_OK);
    assert_near(store[2 * (5 * 2 + 1)], in[0] - out[0], 1e-15);
    fit = d;
    memset(fit.p, 0, sizeof fit.p);
    assert_int_equal(po_distortion_from_grid(&g, &fit, NULL), PO_OK);
    for (i = 0; i < 5; i++)
        assert_rel(fit.p[i], p[i], 1e-7);
}

static void test_bad_input(void **state)
{
    double store[2 * 4], k = -0.3;
    po_distortion d;
    po_grid g;
    (void)state;
    set(&d, PO_DIST_COLMAP_SIMPLE_RADIAL, 100.0, 0.0, 0.0, &k);
    g.nx = 2, g.ny = 2, g.x0 = 0, g.y0 = 0, g.dx = 10, g.dy = 10, g.d = store;
    assert_int_equal(po_distortion_to_grid(NULL, &g, NULL), PO_EINVAL);
    assert_int_equal(po_distortion_to_grid(&d, NULL, NULL), PO_EINVAL);
    g.nx = 1;
    assert_int_equal(po_distortion_to_grid(&d, &g, NULL), PO_EINVAL);
    g.nx = 2, g.dx = 0;
    assert_int_equal(po_distortion_to_grid(&d, &g, NULL), PO_EINVAL);
    g.dx = 10, g.x0 = NAN;
    assert_int_equal(po_distortion_to_grid(&d, &g, NULL), PO_ENONFINITE);
    g.x0 = 0;
    /* a grid beyond the fold (r up to 1.4 normalised, the fold at 1.05) */
    g.dx = g.dy = 100;
    assert_int_equal(po_distortion_to_grid(&d, &g, NULL), PO_ENOCONVERGE);
    g.dx = g.dy = 10;
    assert_int_equal(po_distortion_to_grid(&d, &g, NULL), PO_OK);
    store[3] = INFINITY;
    assert_int_equal(po_distortion_from_grid(&g, &d, NULL), PO_ENONFINITE);
    memset(store, 0, sizeof store);
    assert_int_equal(po_distortion_from_grid(NULL, &d, NULL), PO_EINVAL);
    assert_int_equal(po_distortion_from_grid(&g, NULL, NULL), PO_EINVAL);
    d.model = PO_DIST_NONE;
    assert_int_equal(po_distortion_from_grid(&g, &d, NULL), PO_EINVAL);
    /* all four nodes at the centre's distance 0 … 14 px: k1 k2 k3 p1 p2 of OPENCV from a
     * 2×2 grid at one point: the origin node gives no equation (all derivatives 0) */
    d.model = PO_DIST_OPENCV;
    g.dx = g.dy = 1e-300;
    assert_int_equal(po_distortion_from_grid(&g, &d, NULL), PO_EDEGENERATE);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_round_trip),
        cmocka_unit_test(test_photogrammetric),
        cmocka_unit_test(test_bad_input),
    };
    return cmocka_run_group_tests_name("distortion_grid", tests, NULL, NULL);
}
