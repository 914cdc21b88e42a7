/* Camera files in use (src/io/formats.c): VGG .P, Pix4D, COLMAP text. */
#define _POSIX_C_SOURCE 200809L /* mkstemp, fdopen */
#include <float.h>
#include <locale.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "porient.h"
#include "testutil.h"


static void matvec34(const double P[12], const double X[4], double x[3])
{
    int i;
    for (i = 0; i < 3; i++)
        x[i] = P[4 * i] * X[0] + P[4 * i + 1] * X[1] + P[4 * i + 2] * X[2] + P[4 * i + 3] * X[3];
}

/* VGG .P: the Oxford files read to the same doubles, round trip through the writer. */
static void test_vgg(void **state)
{
    size_t len, need;
    char *text = tu_slurp(tu_data_path("vgg/model_house/3D/house.004.P"), &len), out[512];
    double P[12], P2[12], *ref;
    po_parse_error err;
    (void)state;
    assert_int_equal(po_vgg_read(text, len, P, &err), PO_OK);
    assert_int_equal(tu_read_doubles(tu_data_path("vgg/model_house/3D/house.004.P"), &ref), 12);
    assert_int_equal(memcmp(P, ref, sizeof P), 0);
    assert_int_equal(po_vgg_write(P, out, sizeof out, &need), PO_OK);
    assert_int_equal(po_vgg_read(out, need, P2, &err), PO_OK);
    assert_int_equal(memcmp(P, P2, sizeof P), 0);
    assert_int_equal(po_vgg_write(P, out, 10, &need), PO_EWORKSPACE);
    assert_int_equal(po_vgg_read("1 2 3 4\n5 6 7 8\n", 16, P2, &err), PO_EPARSE);
    assert_int_equal(err.line, 3);
    assert_int_equal(po_vgg_read("1 2 3 4\n5 6 7 8\n9 1 2\n", 22, P2, &err), PO_EPARSE);
    assert_int_equal(err.line, 3);
    assert_int_equal(po_vgg_read("1 0 0 0\n0 1 0 0\n0 0 0 1\n", 24, P2, &err), PO_EPARSE);
    assert_int_equal(po_vgg_read("1 0 0 0\n0 1 0 0\n0 0 1,5 1\n", 26, P2, &err), PO_EPARSE);
    assert_non_null(strstr(err.message, "comma"));
    assert_int_equal(po_vgg_read(NULL, 0, NULL, &err), PO_EINVAL);
    free(ref);
    free(text);
}

/* Pix4D: pmatrix.txt + offset.xyz read and written without change of any double. */
static void test_pix4d(void **state)
{
    const char pm[] = "# pix4d\nIMG_1.JPG 1000 0 2000 -3e6 0 1000 1500 2e5 0 0 1 -100\n"
                      "IMG_2.JPG 1000 1 2000 -3e6 0 1000 1500 2e5 0 0 1 -101\n";
    const char off[] = "452000.25 5382000.5 310\n";
    po_camera cams[2];
    double o[3];
    size_t n, need;
    char out[1024];
    po_parse_error err;
    (void)state;
    assert_int_equal(po_pix4d_read_pmatrix(pm, sizeof pm - 1, NULL, 0, &n, &err), PO_OK);
    assert_int_equal(n, 2);
    assert_int_equal(po_pix4d_read_pmatrix(pm, sizeof pm - 1, cams, 1, &n, &err), PO_EWORKSPACE);
    assert_int_equal(po_pix4d_read_pmatrix(pm, sizeof pm - 1, cams, 2, &n, &err), PO_OK);
    assert_string_equal(cams[1].name, "IMG_2.JPG");
    assert_true(cams[1].P[3] == -3e6 && cams[1].P[11] == -101);
    assert_int_equal(po_pix4d_read_offset(off, sizeof off - 1, o, &err), PO_OK);
    assert_true(o[0] == 452000.25 && o[2] == 310);
    assert_int_equal(po_pix4d_write_pmatrix(2, cams, out, sizeof out, &need), PO_OK);
    assert_int_equal(po_pix4d_read_pmatrix(out, need, cams, 2, &n, &err), PO_OK);
    assert_true(cams[1].P[1] == 1);
    assert_int_equal(po_pix4d_write_offset(o, out, sizeof out, &need), PO_OK);
    assert_string_equal(out, "452000.25 5382000.5 310\n");
    /* duplicate names, wrong count, line numbers */
    assert_int_equal(po_pix4d_read_pmatrix("a 1 0 0 0 0 1 0 0 0 0 1 0\n\n"
                                           "a 1 0 0 0 0 1 0 0 0 0 1 0\n",
                                           52, cams, 2, &n, &err), PO_EPARSE);
    assert_int_equal(err.line, 3);
    assert_int_equal(po_pix4d_read_pmatrix("a 1 0 0 0 0 1 0 0 0 0 1\n", 24, NULL, 0, &n, &err),
                     PO_EPARSE);
    assert_int_equal(err.line, 1);
    assert_int_equal(po_pix4d_read_offset("1 2\n", 4, o, &err), PO_EPARSE);
}

/* COLMAP: P from K, R(q) (w first), t, in corner and centre conventions, checked by
 * projecting a point the way COLMAP does; write → read gives P back up to scale. */
static void test_colmap(void **state)
{
    /* q = (cos θ/2, sin θ/2 · axis) for θ = 0.6 about (1, 2, 2)/3 */
    double th = 0.6, ax[3] = {1.0 / 3, 2.0 / 3, 2.0 / 3}, q[4], t[3] = {0.3, -0.2, 4.0};
    double X[3] = {0.5, -0.4, 1.5}, R[9], Xc[3], u, v, x[3];
    char cams_txt[256], imgs_txt[512], cout[1024], iout[1024];
    po_camera cams[2], back[2];
    size_t n, nc, ni, i;
    po_parse_error err;
    int len1, len2, c;
    (void)state;
    q[0] = cos(th / 2);
    for (i = 0; i < 3; i++)
        q[1 + i] = sin(th / 2) * ax[i];
    /* Rodrigues: R = I + sin θ S(a) + (1 − cos θ) S(a)² (independent of the quaternion) */
    {
        double S[9] = {0, -ax[2], ax[1], ax[2], 0, -ax[0], -ax[1], ax[0], 0}, S2[9];
        int a, b, k;
        for (a = 0; a < 3; a++)
            for (b = 0; b < 3; b++) {
                S2[3 * a + b] = 0;
                for (k = 0; k < 3; k++)
                    S2[3 * a + b] += S[3 * a + k] * S[3 * k + b];
                R[3 * a + b] = (a == b) + sin(th) * S[3 * a + b] + (1 - cos(th)) * S2[3 * a + b];
            }
    }
    for (i = 0; i < 3; i++)
        Xc[i] = R[3 * i] * X[0] + R[3 * i + 1] * X[1] + R[3 * i + 2] * X[2] + t[i];
    u = 800.0 * Xc[0] / Xc[2] + 320.5; /* PINHOLE fx fy cx cy, corner origin */
    v = 810.0 * Xc[1] / Xc[2] + 240.25;
    len1 = snprintf(cams_txt, sizeof cams_txt, "# cameras\n1 SIMPLE_PINHOLE 640 480 800 320 240\n"
                                               "2 PINHOLE 640 480 800 810 320.5 240.25\n");
    len2 = snprintf(imgs_txt, sizeof imgs_txt,
                    "# images\n7 %.17g %.17g %.17g %.17g 0.3 -0.2 4 2 a.png\n1 2 -1 3 4 5\n"
                    "9 1 0 0 0 0 0 1 1 b.png\n\n",
                    q[0], q[1], q[2], q[3]);
    for (c = 0; c < 2; c++) {
        int origin = c ? PO_ORIGIN_CENTRE : PO_ORIGIN_CORNER;
        double Xh[4] = {X[0], X[1], X[2], 1};
        assert_int_equal(po_colmap_read(cams_txt, (size_t)len1, imgs_txt, (size_t)len2, origin,
                                        PO_YAXIS_DOWN, cams, 2, &n, &err), PO_OK);
        assert_int_equal(n, 2);
        assert_string_equal(cams[0].name, "a.png");
        assert_int_equal(cams[0].width, 640);
        matvec34(cams[0].P, Xh, x);
        assert_near(x[0] / x[2], u - 0.5 * c, 1e-10);
        assert_near(x[1] / x[2], v - 0.5 * c, 1e-10);
        /* write and read back */
        assert_int_equal(po_colmap_write(2, cams, origin, PO_YAXIS_DOWN, 0, cout, sizeof cout,
                                         &nc, iout, sizeof iout, &ni), PO_OK);
        assert_non_null(strstr(cout, "2 SIMPLE_PINHOLE 640 480 800 320 240\n"));
        assert_int_equal(po_colmap_read(cout, nc, iout, ni, origin, PO_YAXIS_DOWN, back, 2, &n,
                                        &err), PO_OK);
        for (i = 0; i < 2; i++)
            assert_up_to_scale(back[i].P, cams[i].P, 12, 1e-13);
    }
    /* refusals: distortion model, unknown camera, skew, sizes */
    assert_int_equal(po_colmap_read("1 SIMPLE_RADIAL 640 480 800 320 240 0.1\n", 40, imgs_txt,
                                    (size_t)len2, 0, 0, cams, 2, &n, &err), PO_EPARSE);
    assert_non_null(strstr(err.message, "cameras.txt"));
    assert_int_equal(po_colmap_read(cams_txt, (size_t)len1, "1 1 0 0 0 0 0 1 3 c.png\n", 24, 0, 0,
                                    cams, 2, &n, &err), PO_EPARSE);
    assert_int_equal(err.line, 1);
    assert_int_equal(po_colmap_read(cams_txt, (size_t)len1, "\n1 2 0 0 0 0 0 1 1 c.png\n", 25, 0,
                                    0, cams, 2, &n, &err), PO_EPARSE);
    assert_int_equal(err.line, 2);
    cams[0].P[1] += 10.0; /* skew */
    assert_int_equal(po_colmap_write(1, cams, 0, 0, 0, cout, sizeof cout, &nc, iout, sizeof iout,
                                     &ni), PO_EUNSUPPORTED);
    assert_int_equal(po_colmap_write(1, cams, 0, 0, PO_COLMAP_DROP_SKEW, cout, sizeof cout, &nc,
                                     iout, sizeof iout, &ni), PO_OK);
    cams[0].width = 0;
    assert_int_equal(po_colmap_write(1, cams, 0, 0, 0, cout, sizeof cout, &nc, iout, sizeof iout,
                                     &ni), PO_EINVAL);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_vgg),
        cmocka_unit_test(test_pix4d),
        cmocka_unit_test(test_colmap),
    };
    return cmocka_run_group_tests_name("formats", tests, NULL, NULL);
}
