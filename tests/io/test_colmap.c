/* COLMAP models (src/io/colmap_model.c): a hand-built binary and text model, every lens
 * model, truncations, wrong counts, bad references, NULL. */
#include <stdint.h>
#include <string.h>

#include "porient.h"
#include "testutil.h"

typedef struct buf {
    unsigned char b[4096];
    size_t n;
} buf;

static void put(buf *o, uint64_t v, int bytes)
{
    int i;
    for (i = 0; i < bytes; i++)
        o->b[o->n++] = (unsigned char)(v >> (8 * i));
}

static void put_f(buf *o, double v)
{
    uint64_t u;
    memcpy(&u, &v, sizeof u);
    put(o, u, 8);
}

/* cameras: 3 SIMPLE_RADIAL, 6 FULL_OPENCV; 2 images of 2 and 1 points; 1 point3D */
static void build(buf *c, buf *im, buf *p)
{
    static const double full[12] = {510, 505, 319.5, 241.25, -0.1, 0.02, 1e-3, -5e-4,
                                    0.003, 0.01, -0.002, 1e-4};
    int k;
    c->n = im->n = p->n = 0;
    put(c, 2, 8);
    put(c, 3, 4), put(c, 2, 4), put(c, 640, 8), put(c, 480, 8);
    put_f(c, 500), put_f(c, 320), put_f(c, 240), put_f(c, -0.05);
    put(c, 6, 4), put(c, 6, 4), put(c, 800, 8), put(c, 600, 8);
    for (k = 0; k < 12; k++)
        put_f(c, full[k]);
    put(im, 2, 8);
    put(im, 1, 4);
    put_f(im, 1), put_f(im, 0), put_f(im, 0), put_f(im, 0);
    put_f(im, 0.5), put_f(im, -1), put_f(im, 2);
    put(im, 3, 4);
    memcpy(im->b + im->n, "a b.jpg", 8), im->n += 8; /* a blank in a binary name is kept */
    put(im, 2, 8);
    put_f(im, 10.5), put_f(im, 20.25), put(im, 7, 8);
    put_f(im, 30), put_f(im, 40), put(im, UINT64_MAX, 8);
    put(im, 2, 4);
    put_f(im, 0), put_f(im, 1), put_f(im, 0), put_f(im, 0);
    put_f(im, 1), put_f(im, 2), put_f(im, 3);
    put(im, 6, 4);
    memcpy(im->b + im->n, "c.jpg", 6), im->n += 6;
    put(im, 1, 8);
    put_f(im, 1.0), put_f(im, 2.0), put(im, 7, 8);
    put(p, 1, 8);
    put(p, 7, 8), put_f(p, 1.5), put_f(p, -2), put_f(p, 3);
    put(p, 10, 1), put(p, 20, 1), put(p, 30, 1);
    put_f(p, 0.25), put(p, 2, 8);
    put(p, 1, 4), put(p, 0, 4), put(p, 2, 4), put(p, 0, 4);
}

static void test_binary(void **state)
{
#ifdef PORIENT_NO_MALLOC
    skip(); /* the functions it calls allocate: PO_EUNSUPPORTED without malloc */
#endif
    buf c, im, p;
    po_colmap_model *m = NULL;
    po_parse_error err;
    (void)state;
    build(&c, &im, &p);
    assert_int_equal(po_colmap_model_read_bin(c.b, c.n, im.b, im.n, p.b, p.n, 0, &m, &err),
                     PO_OK);
    assert_int_equal(m->ncameras, 2);
    assert_int_equal(m->cameras[0].model_id, 2);
    assert_int_equal(m->cameras[0].dist.model, PO_DIST_COLMAP_SIMPLE_RADIAL);
    assert_near(m->cameras[0].dist.p[0], -0.05, 0);
    assert_near(m->cameras[0].K[0], 500, 0);
    assert_near(m->cameras[0].K[4], 500, 0);
    assert_near(m->cameras[0].K[5], 240, 0);
    assert_int_equal(m->cameras[1].dist.model, PO_DIST_COLMAP_FULL_OPENCV);
    assert_near(m->cameras[1].dist.fy, 505, 0);
    assert_near(m->cameras[1].dist.p[7], 1e-4, 0);
    assert_int_equal(m->cameras[1].nparams, 12);
    assert_int_equal(m->nimages, 2);
    assert_string_equal(m->images[0].name, "a b.jpg");
    assert_near(m->images[0].t[1], -1, 0);
    assert_int_equal(m->images[0].npoints2d, 2);
    assert_int_equal(m->images[1].first_point2d, 2);
    assert_int_equal(m->points2d[1].point3d_id, PO_COLMAP_NO_POINT);
    assert_int_equal(m->points2d[2].point3d_id, 7);
    assert_near(m->points2d[0].xy[1], 20.25, 0);
    assert_int_equal(m->npoints3d, 1);
    assert_int_equal(m->points3d[0].rgb[2], 30);
    assert_near(m->points3d[0].error, 0.25, 0);
    assert_int_equal(m->ntracks, 2);
    assert_int_equal(m->tracks[1].image_id, 2);
    po_colmap_model_free(m);
    /* without points3D: no cross check of the 2D points' ids */
    m = NULL;
    assert_int_equal(po_colmap_model_read_bin(c.b, c.n, im.b, im.n, NULL, 0, 0, &m, &err),
                     PO_OK);
    assert_int_equal(m->npoints3d, 0);
    po_colmap_model_free(m);
    po_colmap_model_free(NULL);
}

static void test_binary_bad(void **state)
{
#ifdef PORIENT_NO_MALLOC
    skip(); /* the functions it calls allocate: PO_EUNSUPPORTED without malloc */
#endif
    buf c, im, p, b;
    po_colmap_model *m = NULL;
    po_parse_error err;
    size_t cut;
    (void)state;
    build(&c, &im, &p);
    /* every truncation of every file */
    for (cut = 0; cut < c.n; cut++)
        assert_int_equal(po_colmap_model_read_bin(c.b, cut, im.b, im.n, p.b, p.n, 0, &m, &err),
                         PO_EPARSE);
    for (cut = 0; cut < im.n; cut++)
        assert_int_equal(po_colmap_model_read_bin(c.b, c.n, im.b, cut, p.b, p.n, 0, &m, &err),
                         PO_EPARSE);
    for (cut = 0; cut < p.n; cut++)
        assert_int_equal(po_colmap_model_read_bin(c.b, c.n, im.b, im.n, p.b, cut, 0, &m, &err),
                         PO_EPARSE);
    assert_null(m);
    /* a count of 3 cameras with 2 in the file, and a huge count */
    b = c;
    b.b[0] = 3;
    assert_int_equal(po_colmap_model_read_bin(b.b, b.n, im.b, im.n, p.b, p.n, 0, &m, &err),
                     PO_EPARSE);
    b.b[0] = 0, b.b[6] = 0xff;
    assert_int_equal(po_colmap_model_read_bin(b.b, b.n, im.b, im.n, p.b, p.n, 0, &m, &err),
                     PO_EPARSE);
    /* an unsupported model (OPENCV_FISHEYE, id 5, 8 parameters like FULL_OPENCV's first 8
     * would not be: make camera 6 a FOV (5 parameters) by truncating its parameters) */
    b.n = 0;
    put(&b, 1, 8);
    put(&b, 3, 4), put(&b, 7, 4), put(&b, 640, 8), put(&b, 480, 8);
    put_f(&b, 500), put_f(&b, 501), put_f(&b, 320), put_f(&b, 240), put_f(&b, 0.9);
    {
        buf i1;
        i1.n = 0;
        put(&i1, 0, 8);
        assert_int_equal(po_colmap_model_read_bin(b.b, b.n, i1.b, i1.n, NULL, 0, 0, &m, &err),
                         PO_EUNSUPPORTED);
        assert_non_null(strstr(err.message, "FOV"));
        assert_int_equal(po_colmap_model_read_bin(b.b, b.n, i1.b, i1.n, NULL, 0,
                                                  PO_COLMAP_KEEP_UNSUPPORTED, &m, &err),
                         PO_OK);
        assert_int_equal(m->cameras[0].dist_ok, 0);
        assert_int_equal(m->cameras[0].nparams, 5);
        po_colmap_model_free(m);
        m = NULL;
    }
    /* an image of a missing camera, a track of a missing image, a duplicate camera id */
    b = im;
    b.b[8 + 4 + 56] = 9;
    assert_int_equal(po_colmap_model_read_bin(c.b, c.n, b.b, b.n, p.b, p.n, 0, &m, &err),
                     PO_EPARSE);
    assert_non_null(strstr(err.message, "camera 9"));
    b = p;
    b.b[8 + 8 + 24 + 3 + 8 + 8] = 5;
    assert_int_equal(po_colmap_model_read_bin(c.b, c.n, im.b, im.n, b.b, b.n, 0, &m, &err),
                     PO_EPARSE);
    b = c;
    b.b[8 + 24 + 32] = 3;
    assert_int_equal(po_colmap_model_read_bin(b.b, b.n, im.b, im.n, p.b, p.n, 0, &m, &err),
                     PO_EPARSE);
    assert_non_null(strstr(err.message, "twice"));
    /* NULL and bad arguments */
    assert_int_equal(po_colmap_model_read_bin(c.b, c.n, im.b, im.n, p.b, p.n, 0, NULL, &err),
                     PO_EINVAL);
    assert_int_equal(po_colmap_model_read_bin(NULL, 5, im.b, im.n, p.b, p.n, 0, &m, &err),
                     PO_EINVAL);
    assert_int_equal(po_colmap_model_read_bin(c.b, c.n, im.b, im.n, NULL, 3, 0, &m, &err),
                     PO_EINVAL);
    assert_int_equal(po_colmap_model_read_bin(c.b, c.n, im.b, im.n, p.b, p.n, 4u, &m, &err),
                     PO_EINVAL);
    assert_null(m);
}

static void test_text(void **state)
{
#ifdef PORIENT_NO_MALLOC
    skip(); /* the functions it calls allocate: PO_EUNSUPPORTED without malloc */
#endif
    static const char cams[] = "# comment\n"
                               "1 RADIAL 640 480 500 320 240 -0.05 0.01\n"
                               "2 OPENCV 640 480 510 505 319.5 241.25 -0.1 0.02 1e-3 -5e-4\r\n";
    static const char imgs[] = "# IMAGE_ID ...\n"
                               "1 1 0 0 0 0.5 -1 2 1 a.jpg\n"
                               "10.5 20.25 4 30 40 -1\n"
                               "2 0 1 0 0 1 2 3 2 b.jpg\n"
                               "\n";
    static const char pts[] = "4 1 2 3 255 0 7 0.5 1 0\n";
    po_colmap_model *m = NULL;
    po_parse_error err;
    (void)state;
    assert_int_equal(po_colmap_model_read_txt(cams, strlen(cams), imgs, strlen(imgs), pts,
                                              strlen(pts), 0, &m, &err),
                     PO_OK);
    assert_int_equal(m->ncameras, 2);
    assert_int_equal(m->cameras[0].dist.model, PO_DIST_COLMAP_RADIAL);
    assert_near(m->cameras[0].dist.p[1], 0.01, 0);
    assert_int_equal(m->cameras[1].dist.model, PO_DIST_COLMAP_OPENCV);
    assert_near(m->cameras[1].dist.p[3], -5e-4, 0);
    assert_int_equal(m->nimages, 2);
    assert_int_equal(m->images[1].npoints2d, 0);
    assert_int_equal(m->points2d[0].point3d_id, 4);
    assert_int_equal(m->points2d[1].point3d_id, PO_COLMAP_NO_POINT);
    assert_int_equal(m->points3d[0].rgb[0], 255);
    po_colmap_model_free(m);
    m = NULL;
    /* bad texts, each with its line */
    {
        static const char *bad_cams[] = {
            "1 RADIAL 640 480 500 320 240 -0.05\n",        /* a parameter short */
            "1 RADIAL 640 480 500 320 240 -0.05 nan\n",    /* NaN */
            "1 RADIAL 640 480 500 320 240 -0.05 0x1p3\n",  /* hex */
            "1 RADIAL 640 480 500 320 240 -0.05 0,5\n",    /* decimal comma */
            "1 WEIRD 640 480 500\n",                       /* unknown model */
            "1 RADIAL 640 480 0 320 240 -0.05 0.01\n",     /* f = 0 */
            "1 RADIAL 640 480 500 320 240 -0.05 0.01\n\x01\n", /* control character */
        };
        size_t i;
        for (i = 0; i < sizeof bad_cams / sizeof *bad_cams; i++)
            assert_int_equal(po_colmap_model_read_txt(bad_cams[i], strlen(bad_cams[i]), imgs,
                                                      strlen(imgs), NULL, 0, 0, &m, &err),
                             PO_EPARSE);
    }
    {
        static const char img_missing[] = "1 1 0 0 0 0.5 -1 2 1 a.jpg\n";
        static const char img_bad3[] = "1 1 0 0 0 0.5 -1 2 1 a.jpg\n1 2 3 4\n";
        assert_int_equal(po_colmap_model_read_txt(cams, strlen(cams), img_missing,
                                                  strlen(img_missing), NULL, 0, 0, &m, &err),
                         PO_EPARSE);
        assert_int_equal(err.line, 2);
        assert_int_equal(po_colmap_model_read_txt(cams, strlen(cams), img_bad3,
                                                  strlen(img_bad3), NULL, 0, 0, &m, &err),
                         PO_EPARSE);
        assert_int_equal(err.line, 2);
    }
    {
        static const char pts_bad[] = "4 1 2 3 256 0 7 0.5 1 0\n";
        static const char pts_ref[] = "4 1 2 3 25 0 7 0.5 1 5\n"; /* image 1 has 2 points */
        assert_int_equal(po_colmap_model_read_txt(cams, strlen(cams), imgs, strlen(imgs),
                                                  pts_bad, strlen(pts_bad), 0, &m, &err),
                         PO_EPARSE);
        assert_int_equal(po_colmap_model_read_txt(cams, strlen(cams), imgs, strlen(imgs),
                                                  pts_ref, strlen(pts_ref), 0, &m, &err),
                         PO_EPARSE);
    }
    {
        static const char fish[] = "1 OPENCV_FISHEYE 640 480 500 500 320 240 0.1 0 0 0\n";
        static const char im1[] = "1 1 0 0 0 0 0 0 1 a.jpg\n\n";
        assert_int_equal(po_colmap_model_read_txt(fish, strlen(fish), im1, strlen(im1), NULL,
                                                  0, 0, &m, &err),
                         PO_EUNSUPPORTED);
        assert_int_equal(err.line, 1);
    }
    assert_null(m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_binary),
        cmocka_unit_test(test_binary_bad),
        cmocka_unit_test(test_text),
    };
    return cmocka_run_group_tests_name("colmap", tests, NULL, NULL);
}
