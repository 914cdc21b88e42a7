/* DE §3.1.2: the P-matrix exchange format (src/io/exchange.c): round trips, buffers,
 * the bad and good corpus, allocation and paths, locale, write errors, derived K, R, X0. */
#define _POSIX_C_SOURCE 200809L /* mkstemp, fdopen */
#include <float.h>
#include <locale.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "porient.h"
#include "testutil.h"


static char *write_all(const po_exchange_header *h, size_t n, const po_camera *c,
                       unsigned flags, size_t *len)
{
    size_t need = 0, need2 = 0;
    char *buf;
    assert_int_equal(po_exchange_write(h, n, c, flags, NULL, 0, &need), PO_EWORKSPACE);
    buf = malloc(need + 1);
    assert_non_null(buf);
    /* exactly need bytes leaves no room for the NUL: still too small */
    assert_int_equal(po_exchange_write(h, n, c, flags, buf, need, &need2), PO_EWORKSPACE);
    assert_int_equal(po_exchange_write(h, n, c, flags, buf, need + 1, &need2), PO_OK);
    assert_int_equal(need, need2);
    assert_int_equal(strlen(buf), need);
    *len = need;
    return buf;
}

/* po_exchange_read into arrays the test allocates (the caller-buffer path that every build,
 * also the no-malloc one, has): query, then fill. Free *cams (grids inside the block). */
static po_status read_all(const char *text, size_t len, po_exchange_header *h, po_camera **cams,
                          size_t *n, po_parse_error *err)
{
    size_t ng, n2, ng2;
    po_camera *block;
    po_status st = po_exchange_read(text, len, NULL, NULL, 0, NULL, 0, n, &ng, err);
    if (st)
        return st;
    block = malloc(*n * sizeof *block + ng * sizeof(double) + 1);
    assert_non_null(block);
    st = po_exchange_read(text, len, h, block, *n, (double *)(void *)(block + *n), ng, &n2, &ng2,
                          err);
    if (st) {
        free(block);
        return st;
    }
    *cams = block;
    return PO_OK;
}

static void random_camera(tu_rng *r, po_camera *c, int k, double *grid)
{
    double K[9], R[9], X0[3];
    int i, j;
    po_camera_init(c);
    snprintf(c->name, sizeof c->name, "img_%03d.jpg", k);
    c->width = 4000;
    c->height = 3000;
    tu_random_K(r, K);
    tu_random_rotation(r, R);
    for (i = 0; i < 3; i++)
        X0[i] = tu_uniform(r, -1e6, 1e6);
    tu_compose(K, R, X0, c->P);
    if (k % 2) {
        c->has_cov = 1;
        for (i = 0; i < 12; i++)
            for (j = 0; j <= i; j++)
                c->cov[12 * i + j] = c->cov[12 * j + i] =
                    i == j ? fabs(tu_random_double(r)) : tu_random_double(r);
    }
    if (k % 3 == 0) {
        c->has_grid = 1;
        c->grid.nx = 4;
        c->grid.ny = 3;
        c->grid.x0 = -0.5;
        c->grid.y0 = -0.5;
        c->grid.dx = 1333.3333333333333;
        c->grid.dy = 1500;
        c->grid.d = grid;
        for (i = 0; i < 24; i++)
            grid[i] = tu_random_double(r);
    }
    if (k % 4 == 1) {
        c->has_krx = 1;
        memcpy(c->K, K, sizeof K);
        memcpy(c->R, R, sizeof R);
        memcpy(c->X0, X0, sizeof X0);
    }
}

/* Round trip: every double comes back with the same bits, and writing again gives the same
 * text (the "bit-identical"). */
static void test_round_trip(void **state)
{
    enum { N = 12 };
    po_camera cams[N], *back;
    double grids[N][24];
    po_exchange_header h, h2;
    tu_rng r;
    char *text, *text2;
    size_t len, len2, n, i;
    po_parse_error err;
    (void)state;
    tu_seed(&r, 71);
    for (i = 0; i < N; i++)
        random_camera(&r, &cams[i], (int)i, grids[i]);
    cams[3].P[5] = -0.0;
    cams[3].P[6] = 4.9406564584124654e-324; /* smallest subnormal */
    cams[3].P[7] = 1.7976931348623157e308;
    po_exchange_header_init(&h);
    h.has_offset = 1;
    h.offset[0] = 4.5e5 + 0.1;
    h.offset[1] = 5.3e6 + 0.7;
    h.offset[2] = 123.456;
    h.origin = PO_ORIGIN_CORNER;
    h.yaxis = PO_YAXIS_UP;
    strcpy(h.units, "us-ft");
    text = write_all(&h, N, cams, 0, &len);
    assert_int_equal(read_all(text, len, &h2, &back, &n, &err), PO_OK);
    assert_int_equal(n, N);
    assert_int_equal(memcmp(h.offset, h2.offset, sizeof h.offset), 0);
    assert_int_equal(h2.origin, PO_ORIGIN_CORNER);
    assert_int_equal(h2.yaxis, PO_YAXIS_UP);
    assert_string_equal(h2.units, "us-ft");
    for (i = 0; i < N; i++) {
        assert_string_equal(back[i].name, cams[i].name);
        assert_int_equal(memcmp(back[i].P, cams[i].P, sizeof cams[i].P), 0);
        assert_int_equal(back[i].has_cov, cams[i].has_cov);
        if (cams[i].has_cov)
            assert_int_equal(memcmp(back[i].cov, cams[i].cov, sizeof cams[i].cov), 0);
        assert_int_equal(back[i].has_grid, cams[i].has_grid);
        if (cams[i].has_grid) {
            assert_int_equal(back[i].grid.nx, 4);
            assert_int_equal(memcmp(back[i].grid.d, grids[i], sizeof grids[i]), 0);
            assert_true(back[i].grid.dx == cams[i].grid.dx);
        }
        assert_int_equal(back[i].has_krx, cams[i].has_krx);
        if (cams[i].has_krx)
            assert_int_equal(memcmp(back[i].R, cams[i].R, sizeof cams[i].R), 0);
    }
    assert_true(signbit(back[3].P[5]));
    text2 = write_all(&h2, n, back, 0, &len2);
    assert_int_equal(len, len2);
    assert_memory_equal(text, text2, len);
    free(back);
    free(text);
    free(text2);
}

/* The caller-buffer reader: query, too small, exact fit; the good sample file. */
static void test_read_buffers(void **state)
{
    size_t len, n = 0, ng = 0, n2, ng2;
    char *text = tu_slurp(tu_data_path("exchange/good.pcam"), &len);
    po_camera cams[2];
    double grid[12], P0[12], *vgg;
    po_exchange_header h;
    po_parse_error err;
    (void)state;
    assert_int_equal(po_exchange_read(text, len, NULL, NULL, 0, NULL, 0, &n, &ng, &err), PO_OK);
    assert_int_equal(n, 2);
    assert_int_equal(ng, 12);
    assert_int_equal(po_exchange_read(text, len, &h, cams, 1, grid, 12, &n2, &ng2, &err),
                     PO_EWORKSPACE);
    assert_int_equal(po_exchange_read(text, len, &h, cams, 2, grid, 11, &n2, &ng2, &err),
                     PO_EWORKSPACE);
    assert_int_equal(po_exchange_read(text, len, &h, cams, 2, grid, 12, &n2, &ng2, &err), PO_OK);
    assert_string_equal(h.units, "unitless");
    assert_int_equal(h.origin, PO_ORIGIN_CENTRE);
    assert_string_equal(cams[1].name, "house.001");
    assert_int_equal(cams[0].width, 768);
    assert_int_equal(cams[0].has_grid, 0);
    assert_int_equal(cams[1].grid.nx, 3);
    assert_true(cams[1].grid.d == grid);
    assert_true(grid[11] == -2e-3);
    /* P read equals the VGG file's numbers as the C library reads them */
    assert_int_equal(tu_read_doubles(tu_data_path("vgg/model_house/3D/house.000.P"), &vgg), 12);
    memcpy(P0, vgg, sizeof P0);
    assert_int_equal(memcmp(cams[0].P, P0, sizeof P0), 0);
    free(vgg);
    /* bad arguments */
    assert_int_equal(po_exchange_read(NULL, 3, &h, cams, 2, grid, 12, &n2, &ng2, &err),
                     PO_EINVAL);
    assert_int_equal(po_exchange_read(text, len, &h, cams, 2, grid, 12, NULL, &ng2, &err),
                     PO_EINVAL);
    assert_int_equal(po_exchange_read(text, len, &h, cams, 2, NULL, 0, &n2, &ng2, &err),
                     PO_EWORKSPACE);
    free(text);
}

/* Every file of the bad corpus is refused with PO_EPARSE at its expected line, by the
 * querying and by the filling call. */
static void test_bad_corpus(void **state)
{
    size_t ilen, count = 0;
    char *index = tu_slurp(tu_data_path("exchange/bad/index.txt"), &ilen);
    char *line = strtok(index, "\n");
    (void)state;
    for (; line; line = strtok(NULL, "\n")) {
        char name[128], rel[192];
        const char *why;
        unsigned long want;
        int off = 0;
        size_t len, n = 7, ng = 7;
        char *text;
        po_parse_error err;
        po_camera cams[4], *alloc = NULL;
        double grid[64];
        if (line[0] == '#')
            continue;
        /* "file line message-substring" */
        assert_int_equal(sscanf(line, "%127s %lu %n", name, &want, &off), 2);
        assert_true(off > 0);
        why = line + off;
        assert_true(why[0] != '\0');
        snprintf(rel, sizeof rel, "exchange/bad/%s", name);
        text = tu_slurp(tu_data_path(rel), &len);
        memset(&err, 0, sizeof err);
        if (po_exchange_read(text, len, NULL, NULL, 0, NULL, 0, &n, &ng, &err) == PO_OK) {
            /* only uniqueness is left to the filling call */
            assert_int_equal(po_exchange_read(text, len, NULL, cams, 4, grid, 64, &n, &ng, &err),
                             PO_EPARSE);
        }
        if (err.line != want || !strstr(err.message, why))
            print_error("%s: line %lu (%s), expected %lu (%s)\n", name,
                        (unsigned long)err.line, err.message, want, why);
        assert_int_equal(err.line, want);
        assert_non_null(strstr(err.message, why)); /* refused for the right reason */
        assert_int_equal(read_all(text, len, NULL, &alloc, &n, &err), PO_EPARSE);
        assert_null(alloc);
        free(text);
        count++;
    }
    assert_true(count >= 88);
    free(index);
}

/* What the reader accepts at the edges of its rules: CR LF line ends, no newline after the
 * end marker, a line of exactly PO_LINE_MAX bytes, tabs and trailing comments, and unknown
 * keys in a file of a newer minor version; each gives the good file's cameras. */
static void test_good_variants(void **state)
{
    size_t len, n, ng, i, k;
    char *good = tu_slurp(tu_data_path("exchange/good.pcam"), &len);
    char *text = malloc(2 * len + 2 * PO_LINE_MAX);
    po_camera ref[2], cams[2];
    double gref[12], grid[12];
    po_parse_error err;
    (void)state;
    assert_non_null(text);
    assert_int_equal(po_exchange_read(good, len, NULL, ref, 2, gref, 12, &n, &ng, &err), PO_OK);
    for (k = 0; k < 5; k++) {
        size_t m = 0;
        const char *p = good, *nl;
        if (k == 3) { /* a newer minor version may add keys this reader skips */
            const char *v = "porient-cameras 1.7\ndatum WGS84 # new in 1.7\n";
            memcpy(text, v, strlen(v));
            m = strlen(v);
            p = strchr(good, '\n') + 1;
        }
        for (; (nl = memchr(p, '\n', len - (size_t)(p - good))) != NULL; p = nl + 1) {
            size_t l = (size_t)(nl - p);
            memcpy(text + m, p, l);
            m += l;
            if (k == 2 && l == 0) { /* blank lines become tabs and a trailing comment */
                memcpy(text + m, "\t \t# tab", 8);
                m += 8;
            }
            if (k == 3 && l > 0 && p[0] == 'P') {
                memcpy(text + m, "\nfocal 1000", 11);
                m += 11;
            }
            if (k == 0)
                text[m++] = '\r';
            text[m++] = '\n';
        }
        if (k == 1)
            m--; /* no newline after "end" */
        if (k == 4) { /* a comment line of exactly PO_LINE_MAX bytes */
            text[m] = '#';
            memset(text + m + 1, 'x', PO_LINE_MAX - 1);
            m += PO_LINE_MAX;
            text[m++] = '\n';
        }
        memset(cams, 0, sizeof cams);
        if (po_exchange_read(text, m, NULL, cams, 2, grid, 12, &n, &ng, &err) != PO_OK)
            print_error("variant %lu: line %lu: %s\n", (unsigned long)k,
                        (unsigned long)err.line, err.message);
        assert_int_equal(po_exchange_read(text, m, NULL, cams, 2, grid, 12, &n, &ng, &err),
                         PO_OK);
        assert_int_equal(n, 2);
        for (i = 0; i < 2; i++) {
            assert_string_equal(cams[i].name, ref[i].name);
            assert_int_equal(memcmp(cams[i].P, ref[i].P, sizeof ref[i].P), 0);
        }
        assert_int_equal(memcmp(grid, gref, sizeof grid), 0);
    }
    free(text);
    free(good);
}

/* The allocating and path conveniences, or PO_EUNSUPPORTED in builds without them. */
static void test_alloc_and_path(void **state)
{
    po_exchange_header h;
    po_camera *cams = NULL, *again = NULL;
    size_t n = 0, n2 = 0;
    po_parse_error err;
    const char *good = tu_data_path("exchange/good.pcam");
    (void)state;
#ifdef PORIENT_NO_MALLOC
    assert_int_equal(po_exchange_read_alloc("x", 1, &h, &cams, &n, &err), PO_EUNSUPPORTED);
    assert_int_equal(po_exchange_read_path(good, &h, &cams, &n, &err), PO_EUNSUPPORTED);
    (void)again, (void)n2;
#else
    {
        size_t len;
        char *text = tu_slurp(good, &len);
        assert_int_equal(po_exchange_read_alloc(text, len, &h, &cams, &n, &err), PO_OK);
        assert_int_equal(n, 2);
        assert_true(cams[1].grid.d[11] == -2e-3);
        free(text);
    }
    assert_int_equal(po_exchange_read_alloc(NULL, 0, &h, NULL, &n, &err), PO_EINVAL);
#ifdef PORIENT_NO_STDIO
    assert_int_equal(po_exchange_read_path(good, &h, &again, &n2, &err), PO_EUNSUPPORTED);
#else
    assert_int_equal(po_exchange_read_path(good, &h, &again, &n2, &err), PO_OK);
    assert_int_equal(n2, 2);
    assert_int_equal(memcmp(again[0].P, cams[0].P, sizeof cams[0].P), 0);
    po_exchange_free(again);
    assert_int_equal(po_exchange_read_path("/nonexistent/x.pcam", &h, &again, &n2, &err), PO_EIO);
    assert_int_equal(err.line, 0);
    {
        char tmpl[] = "/tmp/porient-exchange-XXXXXX";
        FILE *f;
        int fd = mkstemp(tmpl);
        assert_true(fd >= 0);
        f = fdopen(fd, "w");
        fclose(f);
        assert_int_equal(po_exchange_write_path(tmpl, &h, n, cams, PO_WRITE_DERIVED), PO_OK);
        assert_int_equal(po_exchange_read_path(tmpl, &h, &again, &n2, &err), PO_OK);
        assert_int_equal(again[1].has_krx, 1);
        assert_int_equal(memcmp(again[1].grid.d, cams[1].grid.d, 12 * sizeof(double)), 0);
        po_exchange_free(again);
        remove(tmpl);
    }
    assert_int_equal(po_exchange_write_path("/nonexistent/dir/x.pcam", &h, n, cams, 0), PO_EIO);
#endif
    po_exchange_free(cams);
    po_exchange_free(NULL);
#endif
}

/* A locale with a decimal comma changes neither what is written nor what is read. */
static void test_locale(void **state)
{
    po_exchange_header h;
    po_camera cam, back;
    char *text;
    size_t len, n, ng;
    const char *loc = setlocale(LC_NUMERIC, "de_DE.UTF-8");
    (void)state;
    if (!loc)
        loc = setlocale(LC_NUMERIC, "fr_FR.UTF-8");
    if (!loc)
        skip();
    po_exchange_header_init(&h);
    po_camera_init(&cam);
    strcpy(cam.name, "a");
    cam.P[0] = 0.5, cam.P[5] = 1.25, cam.P[10] = 3.1, cam.P[3] = -7.75e-3;
    text = write_all(&h, 1, &cam, 0, &len);
    assert_non_null(
        strstr(text, "P 0.5 0 0 -0.0077499999999999999 0 1.25 0 0 0 0 3.1000000000000001 0"));
    assert_null(strchr(text, ','));
    assert_int_equal(po_exchange_read(text, len, NULL, &back, 1, NULL, 0, &n, &ng, NULL), PO_OK);
    assert_int_equal(memcmp(back.P, cam.P, sizeof cam.P), 0);
    setlocale(LC_NUMERIC, "C");
    free(text);
}

/* The writer refuses what the reader would refuse. */
static void test_write_errors(void **state)
{
    po_exchange_header h;
    po_camera c[2];
    size_t need;
    char buf[4096];
    (void)state;
    po_exchange_header_init(&h);
    po_camera_init(&c[0]);
    strcpy(c[0].name, "a");
    c[0].P[0] = c[0].P[5] = c[0].P[10] = 1;
    c[1] = c[0];
    assert_int_equal(po_exchange_write(&h, 1, c, 0, buf, sizeof buf, &need), PO_OK);
    assert_int_equal(po_exchange_write(&h, 2, c, 0, buf, sizeof buf, &need), PO_EINVAL);
    assert_int_equal(po_exchange_write(NULL, 1, c, 0, buf, sizeof buf, &need), PO_EINVAL);
    assert_int_equal(po_exchange_write(&h, 1, c, 0, buf, sizeof buf, NULL), PO_EINVAL);
    assert_int_equal(po_exchange_write(&h, 1, c, 8, buf, sizeof buf, &need), PO_EINVAL);
    strcpy(c[1].name, "b c");
    assert_int_equal(po_exchange_write(&h, 2, c, 0, buf, sizeof buf, &need), PO_EINVAL);
    strcpy(c[1].name, "b");
    c[1].P[10] = 0;
    assert_int_equal(po_exchange_write(&h, 2, c, 0, buf, sizeof buf, &need), PO_EDEGENERATE);
    c[1].P[10] = NAN;
    assert_int_equal(po_exchange_write(&h, 2, c, 0, buf, sizeof buf, &need), PO_ENONFINITE);
    c[1].P[10] = 1;
    c[1].has_grid = 1;
    assert_int_equal(po_exchange_write(&h, 2, c, 0, buf, sizeof buf, &need), PO_EINVAL);
    c[1].has_grid = 0;
    h.origin = 7;
    assert_int_equal(po_exchange_write(&h, 2, c, 0, buf, sizeof buf, &need), PO_EINVAL);
    h.origin = 0;
    strcpy(h.units, "parsec");
    assert_int_equal(po_exchange_write(&h, 2, c, 0, buf, sizeof buf, &need), PO_EINVAL);
}

/* Derived K, R, X0: P = λ K R [I | −X0] is recomposed from the written lines. */
static void test_derived(void **state)
{
    po_exchange_header h;
    po_camera cam, back;
    double K[9], R[9], X0[3], P[12];
    tu_rng r;
    char *text;
    size_t len, n, ng;
    (void)state;
    tu_seed(&r, 9);
    tu_random_K(&r, K);
    tu_random_rotation(&r, R);
    X0[0] = 3, X0[1] = -2, X0[2] = 10;
    po_exchange_header_init(&h);
    po_camera_init(&cam);
    strcpy(cam.name, "d");
    tu_compose(K, R, X0, cam.P);
    for (n = 0; n < 12; n++)
        cam.P[n] *= -3.5; /* negative scale, as in the VGG files */
    text = write_all(&h, 1, &cam, PO_WRITE_DERIVED, &len);
    assert_int_equal(po_exchange_read(text, len, NULL, &back, 1, NULL, 0, &n, &ng, NULL), PO_OK);
    assert_int_equal(back.has_krx, 1);
    assert_vec_near(back.K, K, 9, 1e-9 * 1500);
    assert_vec_near(back.R, R, 9, 1e-12);
    assert_vec_near(back.X0, X0, 3, 1e-11);
    tu_compose(back.K, back.R, back.X0, P);
    assert_up_to_scale(P, cam.P, 12, 1e-13);
    free(text);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_round_trip),
        cmocka_unit_test(test_read_buffers),
        cmocka_unit_test(test_bad_corpus),
        cmocka_unit_test(test_good_variants),
        cmocka_unit_test(test_alloc_and_path),
        cmocka_unit_test(test_locale),
        cmocka_unit_test(test_write_errors),
        cmocka_unit_test(test_derived),
    };
    return cmocka_run_group_tests_name("exchange", tests, NULL, NULL);
}
