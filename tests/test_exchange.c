/* German §3.1.2: the P-matrix exchange format, correction grids, camera-file converters. */
#define _POSIX_C_SOURCE 200809L /* mkstemp, fdopen */
#include <float.h>
#include <locale.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "porient.h"
#include "testutil.h"

/* whole file into a malloc'ed buffer (tests only) */
static char *slurp(const char *path, size_t *len)
{
    FILE *f = fopen(path, "rb");
    char *b;
    long n;
    assert_non_null(f);
    fseek(f, 0, SEEK_END);
    n = ftell(f);
    fseek(f, 0, SEEK_SET);
    b = malloc((size_t)n + 1);
    assert_non_null(b);
    assert_int_equal(fread(b, 1, (size_t)n, f), (size_t)n);
    fclose(f);
    b[n] = '\0';
    *len = (size_t)n;
    return b;
}

static void matvec34(const double P[12], const double X[4], double x[3])
{
    int i;
    for (i = 0; i < 3; i++)
        x[i] = P[4 * i] * X[0] + P[4 * i + 1] * X[1] + P[4 * i + 2] * X[2] + P[4 * i + 3] * X[3];
}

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

/* a double from random bits, finite (any exponent, subnormals, ±0 included) */
static double random_double(tu_rng *r)
{
    uint64_t u;
    double d;
    do {
        u = ((uint64_t)(tu_uniform(r, 0, 4294967296.0)) << 32) |
            (uint64_t)tu_uniform(r, 0, 4294967296.0);
        memcpy(&d, &u, sizeof d);
    } while (!isfinite(d));
    return d;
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
                    i == j ? fabs(random_double(r)) : random_double(r);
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
            grid[i] = random_double(r);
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
    char *text = slurp(tu_data_path("exchange/good.pcam"), &len);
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
    char *index = slurp(tu_data_path("exchange/bad/index.txt"), &ilen);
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
        text = slurp(tu_data_path(rel), &len);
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
    char *good = slurp(tu_data_path("exchange/good.pcam"), &len);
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
        char *text = slurp(good, &len);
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

/* Numbers: the scanner takes exactly [-+]d[.d][e[-+]d] and converts as strtod does in the
 * C locale (compared on %.17g strings of random doubles and on decimal edge cases). */
static void test_numbers(void **state)
{
    static const char *const ok[] = {"0", "-0", "+1", "0.1", "1e-320", "2.2250738585072014e-308",
                                     "1.7976931348623157e308", "123456789012345678901234567890",
                                     "0.30000000000000004", "9007199254740993", "1E+5", NULL};
    const char head[] = "porient-cameras 1.0\nunits m\norigin centre\nyaxis down\nimage a\n"
                        "size 0 0\nP 1 0 0 ";
    const char tail[] = " 0 1 0 0 0 0 1 0\nend\n";
    char text[512];
    po_camera cam;
    size_t n, ng, i;
    tu_rng r;
    (void)state;
    for (i = 0; ok[i]; i++) {
        int len = snprintf(text, sizeof text, "%s%s%s", head, ok[i], tail);
        assert_int_equal(po_exchange_read(text, (size_t)len, NULL, &cam, 1, NULL, 0, &n, &ng,
                                          NULL), PO_OK);
        assert_true(cam.P[3] == strtod(ok[i], NULL));
        assert_true(signbit(cam.P[3]) == signbit(strtod(ok[i], NULL)));
    }
    tu_seed(&r, 5);
    for (i = 0; i < 2000; i++) {
        double v = random_double(&r), back;
        char num[40];
        int len;
        snprintf(num, sizeof num, "%.17g", v);
        len = snprintf(text, sizeof text, "%s%s%s", head, num, tail);
        assert_int_equal(po_exchange_read(text, (size_t)len, NULL, &cam, 1, NULL, 0, &n, &ng,
                                          NULL), PO_OK);
        back = cam.P[3];
        assert_int_equal(memcmp(&back, &v, sizeof v), 0);
    }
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

/* The library's own %.17g (no stdio in the library) against the C library's printf, on
 * random bit patterns, subnormals, powers of ten and halfway cases of the rounding. */
static void test_format_g(void **state)
{
    static const double special[] = {0.1, 0.5, 1.0, 1e16, 1e17, 9.9999999999999995e16,
                                     1e-4, 1e-5, 0.00012345, 123456789012345678.0, 5e-324,
                                     2.2250738585072009e-308, 1.7976931348623157e308,
                                     0.30000000000000004, 100, 1e21, 1e22, 4.35, 2.5e-5};
    tu_rng r;
    size_t i, k, need;
    char out[1024], want[1024];
    double P[12];
    (void)state;
    tu_seed(&r, 17);
    for (i = 0; i < 4000; i++) {
        size_t len = 0;
        for (k = 0; k < 12; k++) {
            if (i == 0)
                P[k] = -special[k];
            else if (i == 1)
                P[k] = special[7 + k];
            else if (i % 3 == 0)
                P[k] = random_double(&r);
            else if (i % 3 == 1)
                P[k] = ldexp(tu_uniform(&r, -1, 1), (int)tu_uniform(&r, -1074, 1024));
            else
                P[k] = floor(tu_uniform(&r, -1e6, 1e6)) / 8.0; /* short exact decimals */
            len += (size_t)snprintf(want + len, sizeof want - len, "%.17g%s", P[k],
                                    k % 3 == 2 ? "\n" : " ");
        }
        /* three numbers a line (po_vgg_write refuses a P that is not a camera) */
        for (k = 0, len = 0; k < 4; k++) {
            assert_int_equal(po_pix4d_write_offset(P + 3 * k, out + len, sizeof out - len,
                                                   &need),
                             PO_OK);
            len += need;
        }
        assert_string_equal(out, want);
    }
}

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

/* VGG .P: the Oxford files read to the same doubles, round trip through the writer. */
static void test_vgg(void **state)
{
    size_t len, need;
    char *text = slurp(tu_data_path("vgg/model_house/3D/house.004.P"), &len), out[512];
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
        cmocka_unit_test(test_round_trip),   cmocka_unit_test(test_read_buffers),
        cmocka_unit_test(test_bad_corpus),   cmocka_unit_test(test_good_variants),
        cmocka_unit_test(test_numbers),
        cmocka_unit_test(test_locale),       cmocka_unit_test(test_write_errors),
        cmocka_unit_test(test_derived),      cmocka_unit_test(test_grid),
        cmocka_unit_test(test_format_g),     cmocka_unit_test(test_alloc_and_path),
        cmocka_unit_test(test_convention),   cmocka_unit_test(test_vgg),
        cmocka_unit_test(test_pix4d),        cmocka_unit_test(test_colmap),
    };
    return cmocka_run_group_tests_name("exchange", tests, NULL, NULL);
}
