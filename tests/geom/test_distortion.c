/* Lens distortion models (src/geom/distortion.c): values, round trips, the fold, bad input. */
#include <float.h>
#include <stdint.h>
#include <string.h>

#include "porient.h"
#include "testutil.h"

/* The test's own OpenCV formula, written as COLMAP writes it (du added to u). */
static void ref_opencv(const double k[8], double fx, double fy, double cx, double cy,
                       const double in[2], double out[2])
{
    double u = (in[0] - cx) / fx, v = (in[1] - cy) / fy;
    double u2 = u * u, uv = u * v, v2 = v * v, r2 = u2 + v2, r4 = r2 * r2, r6 = r4 * r2;
    double radial = (1 + k[0] * r2 + k[1] * r4 + k[4] * r6) / (1 + k[5] * r2 + k[6] * r4 +
                                                               k[7] * r6);
    double du = u * radial + 2 * k[2] * uv + k[3] * (r2 + 2 * u2) - u;
    double dv = v * radial + 2 * k[3] * uv + k[2] * (r2 + 2 * v2) - v;
    out[0] = fx * (u + du) + cx;
    out[1] = fy * (v + dv) + cy;
}

static void set(po_distortion *d, int model, double fx, double fy, double cx, double cy,
                const double *p)
{
    int i;
    assert_int_equal(po_distortion_init(d, model), PO_OK);
    d->fx = fx, d->fy = fy, d->cx = cx, d->cy = cy;
    for (i = 0; i < po_distortion_nparams(model); i++)
        d->p[i] = p[i];
}

/* every OpenCV/COLMAP model against the reference formula, and undistort ∘ distort = id */
static void test_models(void **state)
{
    /* k1 k2 p1 p2 k3 k4 k5 k6 (OpenCV order) of a real wide-angle calibration */
    static const double k8[8] = {-0.28, 0.07, 1.2e-3, -8e-4, 0.01, 0.02, -0.005, 0.002};
    struct {
        int model;
        double k[8]; /* the reference's full set */
        double p[8]; /* the model's own order */
    } cases[6];
    tu_rng r;
    size_t c, i;
    (void)state;
    memset(cases, 0, sizeof cases);
    cases[0].model = PO_DIST_OPENCV;
    memcpy(cases[0].k, k8, 5 * sizeof(double));
    memcpy(cases[0].p, k8, 5 * sizeof(double));
    cases[1].model = PO_DIST_OPENCV_RATIONAL;
    memcpy(cases[1].k, k8, sizeof k8);
    memcpy(cases[1].p, k8, sizeof k8);
    cases[2].model = PO_DIST_COLMAP_SIMPLE_RADIAL;
    cases[2].k[0] = cases[2].p[0] = -0.12;
    cases[3].model = PO_DIST_COLMAP_RADIAL;
    cases[3].k[0] = cases[3].p[0] = -0.12, cases[3].k[1] = cases[3].p[1] = 0.03;
    cases[4].model = PO_DIST_COLMAP_OPENCV;
    memcpy(cases[4].k, k8, 4 * sizeof(double));
    memcpy(cases[4].p, k8, 4 * sizeof(double));
    cases[5].model = PO_DIST_COLMAP_FULL_OPENCV;
    memcpy(cases[5].k, k8, sizeof k8);
    memcpy(cases[5].p, k8, sizeof k8);
    tu_seed(&r, 15);
    for (c = 0; c < 6; c++) {
        po_distortion d;
        double x[2 * 200], xd[2 * 200], back[2 * 200];
        size_t nfail = 99;
        set(&d, cases[c].model, 800.0, 810.0, 639.5, 479.5, cases[c].p);
        for (i = 0; i < 200; i++) {
            /* ideal points inside the image (|x| ≤ 0.8 normalised, well inside the fold) */
            x[2 * i] = tu_uniform(&r, 0.0, 1279.0);
            x[2 * i + 1] = tu_uniform(&r, 0.0, 959.0);
        }
        assert_int_equal(po_distort_points(&d, 200, x, xd, &nfail), PO_OK);
        assert_int_equal(nfail, 0);
        for (i = 0; i < 200; i++) {
            double ref[2];
            ref_opencv(cases[c].k, 800.0, 810.0, 639.5, 479.5, x + 2 * i, ref);
            assert_near(xd[2 * i], ref[0], 1e-9);
            assert_near(xd[2 * i + 1], ref[1], 1e-9);
        }
        assert_int_equal(po_undistort_points(&d, 200, xd, back, &nfail), PO_OK);
        assert_int_equal(nfail, 0);
        assert_vec_near(back, x, 400, 1e-10);
        /* in place */
        assert_int_equal(po_undistort_points(&d, 200, xd, xd, NULL), PO_OK);
        assert_vec_near(xd, x, 400, 1e-10);
    }
}

/* A barrel distortion folds back beyond r = 1/√(−3 k1): points distorted beyond the largest
 * distorted radius have no inverse, and undistortion says so (the others are written). */
static void test_fold(void **state)
{
    po_distortion d;
    double k = -0.3, rmax = 1.0 / sqrt(-3.0 * k), rdmax = rmax * (1.0 + k * rmax * rmax);
    double xd[6], x[6];
    size_t nfail = 0;
    (void)state;
    set(&d, PO_DIST_COLMAP_SIMPLE_RADIAL, 1000.0, 1000.0, 500.0, 400.0, &k);
    xd[0] = 500.0 + 1000.0 * 0.5 * rdmax, xd[1] = 400.0;           /* inside */
    xd[2] = 500.0 + 1000.0 * 1.05 * rdmax / sqrt(2.0), xd[3] = 400.0 + 1000.0 * 1.05 *
                                                                       rdmax / sqrt(2.0);
    xd[4] = 500.0 + 1000.0 * 0.999 * rdmax, xd[5] = 400.0;         /* just inside */
    assert_int_equal(po_undistort_points(&d, 3, xd, x, &nfail), PO_ENOCONVERGE);
    assert_int_equal(nfail, 1);
    assert_true(isnan(x[2]) && isnan(x[3]));
    {
        double back[2];
        assert_int_equal(po_distort_points(&d, 1, x, back, NULL), PO_OK);
        assert_near(back[0], xd[0], 1e-10);
        assert_int_equal(po_distort_points(&d, 1, x + 4, back, NULL), PO_OK);
        assert_near(back[0], xd[4], 1e-9);
        /* and the root found is the inner one (r < rmax), not the one beyond the fold */
        assert_true((x[4] - 500.0) / 1000.0 < rmax);
    }
    /* far beyond: 100× the largest radius, every direction */
    {
        int a;
        for (a = 0; a < 16; a++) {
            double p[2], q[2];
            p[0] = 500.0 + 1e5 * rdmax * cos(a * 0.39), p[1] = 400.0 + 1e5 * rdmax * sin(a * 0.39);
            assert_int_equal(po_undistort_points(&d, 1, p, q, NULL), PO_ENOCONVERGE);
        }
    }
}

/* The photogrammetric correction: closed form observed → ideal in the file's units (mm) */
static void test_photogrammetric(void **state)
{
    /* Australis-style values for a 24 mm lens, image coordinates in mm, y up */
    static const double p[5] = {-2.1e-4, 3.5e-7, -1.1e-10, 1.4e-5, -2.2e-5};
    po_distortion d;
    double xa[2 * 100], x[2 * 100], back[2 * 100];
    double xp = 0.012, yp = -0.034;
    tu_rng r;
    size_t i, nfail = 7;
    (void)state;
    set(&d, PO_DIST_PHOTOGRAMMETRIC, 24.5, 24.5, xp, yp, p);
    tu_seed(&r, 151);
    for (i = 0; i < 100; i++) {
        xa[2 * i] = tu_uniform(&r, -18.0, 18.0);
        xa[2 * i + 1] = tu_uniform(&r, -12.0, 12.0);
    }
    assert_int_equal(po_undistort_points(&d, 100, xa, x, &nfail), PO_OK);
    assert_int_equal(nfail, 0);
    for (i = 0; i < 100; i++) {
        double xb = xa[2 * i] - xp, yb = xa[2 * i + 1] - yp, r2 = xb * xb + yb * yb;
        double rad = p[0] * r2 + p[1] * r2 * r2 + p[2] * r2 * r2 * r2;
        double dx = xb * rad + p[3] * (r2 + 2 * xb * xb) + 2 * p[4] * xb * yb;
        double dy = yb * rad + p[4] * (r2 + 2 * yb * yb) + 2 * p[3] * xb * yb;
        assert_near(x[2 * i], xa[2 * i] + dx, 1e-13);
        assert_near(x[2 * i + 1], xa[2 * i + 1] + dy, 1e-13);
    }
    assert_int_equal(po_distort_points(&d, 100, x, back, &nfail), PO_OK);
    assert_int_equal(nfail, 0);
    assert_vec_near(back, xa, 200, 1e-12);
}

static void test_bad_input(void **state)
{
    po_distortion d;
    double x[4] = {1, 2, 3, 4}, y[4];
    double k = 0.1;
    size_t nfail;
    (void)state;
    assert_int_equal(po_distortion_init(NULL, PO_DIST_OPENCV), PO_EINVAL);
    assert_int_equal(po_distortion_init(&d, 8), PO_EINVAL);
    assert_int_equal(po_distortion_init(&d, -1), PO_EINVAL);
    assert_int_equal(po_distortion_nparams(8), -1);
    assert_int_equal(po_distortion_nparams(PO_DIST_NONE), 0);
    assert_int_equal(po_distortion_nparams(PO_DIST_OPENCV_RATIONAL), 8);
    set(&d, PO_DIST_COLMAP_SIMPLE_RADIAL, 100, 100, 0, 0, &k);
    assert_int_equal(po_distort_points(NULL, 2, x, y, NULL), PO_EINVAL);
    assert_int_equal(po_distort_points(&d, 2, NULL, y, NULL), PO_EINVAL);
    assert_int_equal(po_undistort_points(&d, 2, x, NULL, NULL), PO_EINVAL);
    assert_int_equal(po_undistort_points(&d, SIZE_MAX, x, y, NULL), PO_EINVAL);
    assert_int_equal(po_distort_points(&d, 0, NULL, NULL, NULL), PO_OK);
    d.size = sizeof d - 1;
    assert_int_equal(po_distort_points(&d, 2, x, y, NULL), PO_EINVAL);
    assert_int_equal(po_undistort_points(&d, 2, x, y, NULL), PO_EINVAL);
    d.size = sizeof d;
    d.model = 42;
    assert_int_equal(po_undistort_points(&d, 2, x, y, NULL), PO_EINVAL);
    d.model = PO_DIST_COLMAP_SIMPLE_RADIAL;
    d.fx = 0.0;
    assert_int_equal(po_undistort_points(&d, 2, x, y, NULL), PO_EINVAL);
    d.fx = -1.0;
    assert_int_equal(po_distort_points(&d, 2, x, y, NULL), PO_EINVAL);
    d.fx = 100.0;
    d.p[0] = NAN;
    assert_int_equal(po_distort_points(&d, 2, x, y, NULL), PO_ENONFINITE);
    d.p[0] = 0.1;
    d.cy = INFINITY;
    assert_int_equal(po_undistort_points(&d, 2, x, y, NULL), PO_ENONFINITE);
    d.cy = 0.0;
    /* NaN/Inf in a point: nothing written */
    x[3] = NAN;
    y[0] = 77.0;
    assert_int_equal(po_undistort_points(&d, 2, x, y, &nfail), PO_ENONFINITE);
    assert_int_equal(po_distort_points(&d, 2, x, y, &nfail), PO_ENONFINITE);
    assert_near(y[0], 77.0, 0);
    x[3] = -INFINITY;
    assert_int_equal(po_distort_points(&d, 2, x, y, NULL), PO_ENONFINITE);
    /* a rational denominator that vanishes inside the image: outside the model's domain */
    {
        po_distortion q;
        double p8[8] = {0, 0, 0, 0, 0, -1.0, 0, 0}, a[2] = {150.0, 0.0}, b[2];
        set(&q, PO_DIST_OPENCV_RATIONAL, 100, 100, 0, 0, p8);
        assert_int_equal(po_distort_points(&q, 1, a, b, &nfail), PO_ENOCONVERGE);
        assert_int_equal(nfail, 1);
    }
    /* the identity */
    {
        po_distortion id;
        double a[2] = {3.5, -2.25}, b[2];
        assert_int_equal(po_distortion_init(&id, PO_DIST_NONE), PO_OK);
        assert_int_equal(po_undistort_points(&id, 1, a, b, NULL), PO_OK);
        assert_vec_near(a, b, 2, 0);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_models),
        cmocka_unit_test(test_fold),
        cmocka_unit_test(test_photogrammetric),
        cmocka_unit_test(test_bad_input),
    };
    return cmocka_run_group_tests_name("distortion", tests, NULL, NULL);
}
