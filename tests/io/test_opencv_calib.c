/* OpenCV calibration files (src/io/opencv_calib.c): YAML and XML as cv::FileStorage writes
 * them (the texts below are its output, see tests/python/test_opencv_calib.py for the
 * files cv2 writes in the test itself), variants, refusals, NULL. */
#include <string.h>

#include "porient.h"
#include "testutil.h"

static const char yml[] =
    "%YAML:1.0\n---\nimage_width: 1280\nimage_height: 960\n"
    "camera_matrix: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n"
    "   data: [ 800., 0., 639.5, 0., 810., 479.5, 0., 0., 1. ]\n"
    "distortion_coefficients: !!opencv-matrix\n   rows: 1\n   cols: 5\n   dt: d\n"
    "   data: [ -0.28000000000000003, 0.070000000000000007,\n"
    "       0.0011999999999999999, -8.0000000000000004e-04, 1.e-02 ]\n";

static const char xml[] =
    "<?xml version=\"1.0\"?>\n<opencv_storage>\n<image_width>1280</image_width>\n"
    "<camera_matrix type_id=\"opencv-matrix\">\n  <rows>3</rows>\n  <cols>3</cols>\n"
    "  <dt>d</dt>\n  <data>\n    800. 0. 639.5 0. 810. 479.5 0. 0. 1.</data></camera_matrix>\n"
    "<distortion_coefficients type_id=\"opencv-matrix\">\n  <rows>8</rows>\n  <cols>1</cols>\n"
    "  <dt>d</dt>\n  <data>\n    -0.28 0.07 0.0012 -0.0008 0.01 0.02 -0.005 0.002</data>"
    "</distortion_coefficients>\n</opencv_storage>\n";

static void test_read(void **state)
{
    double K[9], data[9];
    po_distortion d;
    size_t w = 7, h = 7, r, c;
    po_parse_error err;
    (void)state;
    assert_int_equal(po_opencv_read_calibration(yml, strlen(yml), K, &d, &w, &h, &err), PO_OK);
    assert_near(K[0], 800, 0);
    assert_near(K[5], 479.5, 0);
    assert_int_equal(d.model, PO_DIST_OPENCV);
    assert_near(d.p[0], -0.28, 0);
    assert_near(d.p[3], -8e-4, 0);
    assert_near(d.p[4], 0.01, 0);
    assert_near(d.fy, 810, 0);
    assert_int_equal(w, 1280);
    assert_int_equal(h, 960);
    assert_int_equal(po_opencv_read_calibration(xml, strlen(xml), K, &d, &w, &h, &err), PO_OK);
    assert_int_equal(d.model, PO_DIST_OPENCV_RATIONAL);
    assert_near(d.p[7], 0.002, 0);
    assert_near(K[2], 639.5, 0);
    assert_int_equal(w, 1280);
    assert_int_equal(h, 0); /* not in the file */
    /* a matrix: query the size, then read */
    assert_int_equal(po_opencv_read_matrix(yml, strlen(yml), "camera_matrix", NULL, 0, &r, &c,
                                           &err),
                     PO_EWORKSPACE);
    assert_int_equal(r * c, 9);
    assert_int_equal(po_opencv_read_matrix(yml, strlen(yml), "camera_matrix", data, 9, &r, &c,
                                           &err),
                     PO_OK);
    assert_near(data[4], 810, 0);
}

static void test_bad(void **state)
{
    char t[2048];
    double K[9], data[9];
    po_distortion d;
    size_t r, c;
    po_parse_error err;
    (void)state;
    assert_int_equal(po_opencv_read_calibration(NULL, 3, K, &d, NULL, NULL, &err), PO_EINVAL);
    assert_int_equal(po_opencv_read_calibration(yml, strlen(yml), NULL, &d, NULL, NULL, &err),
                     PO_EINVAL);
    assert_int_equal(po_opencv_read_calibration(yml, strlen(yml), K, NULL, NULL, NULL, &err),
                     PO_EINVAL);
    assert_int_equal(po_opencv_read_matrix(yml, strlen(yml), NULL, data, 9, &r, &c, &err),
                     PO_EINVAL);
    assert_int_equal(po_opencv_read_matrix(yml, strlen(yml), "camera_matrix", NULL, 9, &r, &c,
                                           &err),
                     PO_EINVAL);
    assert_int_equal(po_opencv_read_calibration(NULL, 0, K, &d, NULL, NULL, &err), PO_EPARSE);
    assert_int_equal(po_opencv_read_matrix(yml, strlen(yml), "image_width", data, 9, &r, &c,
                                           &err),
                     PO_EPARSE);
    /* each edit of the YAML text is refused */
    {
        static const char *from[] = {"639.5", "639.5", "rows: 3", "dt: d", " ]\ndistortion",
                                     "810.", "0., 0., 1.", "cols: 5"};
        static const char *to[] = {"639,5", "0x1p3", "rows: 2", "dt: u", "\ndistortion",
                                   "-810.", "0., 2., 1.", "cols: 4"};
        size_t i;
        for (i = 0; i < sizeof from / sizeof *from; i++) {
            const char *at = strstr(yml, from[i]);
            size_t pre = (size_t)(at - yml);
            assert_non_null(at);
            memcpy(t, yml, pre);
            strcpy(t + pre, to[i]);
            strcat(t, at + strlen(from[i]));
            assert_int_equal(po_opencv_read_calibration(t, strlen(t), K, &d, NULL, NULL, &err),
                             PO_EPARSE);
        }
    }
    /* a skew: refused, not dropped */
    {
        const char *at = strstr(yml, "800., 0.,");
        size_t pre = (size_t)(at - yml);
        memcpy(t, yml, pre);
        strcpy(t + pre, "800., 0.5,");
        strcat(t, at + strlen("800., 0.,"));
        K[0] = -1;
        assert_int_equal(po_opencv_read_calibration(t, strlen(t), K, &d, NULL, NULL, &err),
                         PO_EUNSUPPORTED);
        assert_near(K[0], -1, 0); /* untouched */
    }
    /* XML: a missing close tag */
    {
        size_t n = strlen(xml);
        const char *cut = strstr(xml, "</camera_matrix>");
        memcpy(t, xml, (size_t)(cut - xml));
        t[cut - xml] = '\0';
        strcat(t, strstr(xml, "\n<distortion"));
        (void)n;
        assert_int_equal(po_opencv_read_calibration(t, strlen(t), K, &d, NULL, NULL, &err),
                         PO_EPARSE);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_read),
        cmocka_unit_test(test_bad),
    };
    return cmocka_run_group_tests_name("opencv_calib", tests, NULL, NULL);
}
