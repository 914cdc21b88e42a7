/* Bundler bundle files (src/io/bundler.c): cameras, the radial terms against Bundler's own
 * projection formula, refusals. */
#include <string.h>

#include "porient.h"
#include "testutil.h"

static const char bundle[] =
    "# Bundle file v0.3\n"
    "2 2\n"
    "700 -0.12 0.03\n"
    "1 0 0\n0 1 0\n0 0 1\n"
    "0.1 -0.2 -5\n"
    "0 0 0\n0 0 0\n0 0 0\n0 0 0\n0 0 0\n"
    "0.5 0.25 -1\n10 20 30\n2 0 5 12.5 -3.25 1 7 0 0\n"
    "-0.5 0.5 -2\n255 0 0\n1 0 1 -10 10\n";

static void test_read(void **state)
{
    po_bundler_camera cams[2];
    po_distortion d;
    po_parse_error err;
    size_t n = 0;
    double X[3] = {0.4, -0.3, 1.0}, xc[3], p[2], rho, ideal[2], obs[2];
    int i;
    (void)state;
    assert_int_equal(po_bundler_read(bundle, strlen(bundle), NULL, 0, &n, &err), PO_OK);
    assert_int_equal(n, 2);
    assert_int_equal(po_bundler_read(bundle, strlen(bundle), cams, 1, &n, &err), PO_EWORKSPACE);
    assert_int_equal(po_bundler_read(bundle, strlen(bundle), cams, 2, &n, &err), PO_OK);
    assert_near(cams[0].f, 700, 0);
    assert_near(cams[0].k1, -0.12, 0);
    assert_near(cams[0].t[2], -5, 0);
    assert_near(cams[1].f, 0, 0);
    /* Bundler's projection of X (Snavely): P = R X + t, p = −P/P_z, p' = f ρ(p) p, in pixels
     * from the image centre, y up; in corner-origin, y-down pixels u = w/2 + p'_x,
     * v = h/2 − p'_y. The ideal pixel is the same without ρ. */
    for (i = 0; i < 3; i++)
        xc[i] = X[i] + cams[0].t[i];
    p[0] = -xc[0] / xc[2], p[1] = -xc[1] / xc[2];
    rho = 1 + cams[0].k1 * (p[0] * p[0] + p[1] * p[1]) +
          cams[0].k2 * (p[0] * p[0] + p[1] * p[1]) * (p[0] * p[0] + p[1] * p[1]);
    ideal[0] = 320 + 700 * p[0], ideal[1] = 240 - 700 * p[1];
    assert_int_equal(po_bundler_distortion(&cams[0], 640, 480, PO_ORIGIN_CORNER, &d), PO_OK);
    assert_int_equal(po_distort_points(&d, 1, ideal, obs, NULL), PO_OK);
    assert_near(obs[0], 320 + 700 * rho * p[0], 1e-10);
    assert_near(obs[1], 240 - 700 * rho * p[1], 1e-10);
    assert_int_equal(po_bundler_distortion(&cams[0], 640, 480, PO_ORIGIN_CENTRE, &d), PO_OK);
    assert_near(d.cx, 319.5, 0);
    assert_int_equal(po_bundler_distortion(&cams[1], 640, 480, PO_ORIGIN_CORNER, &d),
                     PO_EDEGENERATE);
    assert_int_equal(po_bundler_distortion(&cams[0], 0, 480, PO_ORIGIN_CORNER, &d), PO_EINVAL);
    assert_int_equal(po_bundler_distortion(&cams[0], 640, 480, PO_ORIGIN_IMAGE_CENTRE, &d),
                     PO_EINVAL);
    assert_int_equal(po_bundler_distortion(NULL, 640, 480, PO_ORIGIN_CORNER, &d), PO_EINVAL);
}

static void test_bad(void **state)
{
    char t[1024];
    size_t n;
    po_parse_error err;
    static const char *from[] = {"v0.3", "2 2\n", "700 -0.12 0.03", "0 1 0\n", "2 0 5 12.5",
                                 "1 0 1 -10 10", "255 0 0", "0.1 -0.2 -5"};
    static const char *to[] = {"v0.2", "3 2\n", "700 -0.12", "0 1 nan\n", "2 2 5 12.5",
                               "1 0 1 -10", "255 0", "0.1 -0.2 -5 1"};
    size_t i;
    (void)state;
    for (i = 0; i < sizeof from / sizeof *from; i++) {
        const char *at = strstr(bundle, from[i]);
        size_t pre = (size_t)(at - bundle);
        assert_non_null(at);
        memcpy(t, bundle, pre);
        strcpy(t + pre, to[i]);
        strcat(t, at + strlen(from[i]));
        assert_int_equal(po_bundler_read(t, strlen(t), NULL, 0, &n, &err), PO_EPARSE);
    }
    strcpy(t, bundle);
    strcat(t, "1 2 3\n");
    assert_int_equal(po_bundler_read(t, strlen(t), NULL, 0, &n, &err), PO_EPARSE);
    assert_int_equal(po_bundler_read(bundle, strlen(bundle) - 5, NULL, 0, &n, &err),
                     PO_EPARSE);
    assert_int_equal(po_bundler_read(NULL, 0, NULL, 0, &n, &err), PO_EPARSE);
    assert_int_equal(po_bundler_read(NULL, 4, NULL, 0, &n, &err), PO_EINVAL);
    assert_int_equal(po_bundler_read(bundle, strlen(bundle), NULL, 0, NULL, &err), PO_EINVAL);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_read),
        cmocka_unit_test(test_bad),
    };
    return cmocka_run_group_tests_name("bundler", tests, NULL, NULL);
}
