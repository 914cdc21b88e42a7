/*
 * libFuzzer harness for the strict readers of exchange.h: any byte string must give PO_OK
 * or PO_EPARSE (with a line inside the input and a message), never a crash, a read out of
 * bounds (ASan) or undefined behaviour (UBSan). A file that reads must write back to text
 * that reads to the identical doubles and writes to the identical text.
 *
 *   CC=clang meson setup build-fuzz -Dfuzz=true -Db_sanitize=address,undefined
 *   ninja -C build-fuzz tests/fuzz/fuzz_exchange
 *   build-fuzz/tests/fuzz/fuzz_exchange -runs=1000000 tests/data/exchange
 */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "porient.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static size_t count_lines(const char *s, size_t n)
{
    size_t i, k = 1;
    for (i = 0; i < n; i++)
        k += s[i] == '\n';
    return k;
}

static void check_parse_error(po_status st, const po_parse_error *e, const char *s, size_t n)
{
    if (st == PO_EPARSE && (e->line == 0 || e->line > count_lines(s, n) + 1 ||
                            e->message[0] == '\0' || !memchr(e->message, 0, sizeof e->message)))
        abort();
    if (st != PO_OK && st != PO_EPARSE)
        abort();
}

static void round_trip(const char *s, size_t n)
{
    po_exchange_header h;
    po_camera *c = NULL, *c2 = NULL;
    size_t nc = 0, nc2 = 0, need, need2, i;
    po_parse_error e;
    char *t1, *t2;
    po_status st = po_exchange_read_alloc(s, n, &h, &c, &nc, &e);
    check_parse_error(st, &e, s, n);
    if (st != PO_OK)
        return;
    if (po_exchange_write(&h, nc, c, 0, NULL, 0, &need) != PO_EWORKSPACE)
        abort();
    t1 = malloc(need + 1);
    if (po_exchange_write(&h, nc, c, 0, t1, need + 1, &need) != PO_OK)
        abort();
    if (po_exchange_read_alloc(t1, need, &h, &c2, &nc2, &e) != PO_OK || nc2 != nc)
        abort();
    for (i = 0; i < nc; i++) {
        if (memcmp(c[i].P, c2[i].P, sizeof c[i].P) != 0 || strcmp(c[i].name, c2[i].name) != 0)
            abort();
        if (c[i].has_grid) { /* the grid maps: inverse of the inverse, on finite values */
            double x[2], xa[2], y[2];
            const po_grid *g = &c[i].grid;
            x[0] = g->x0 + 0.37 * (double)(g->nx - 1) * g->dx;
            x[1] = g->y0 + 0.61 * (double)(g->ny - 1) * g->dy;
            st = po_uncorrect_point(g, x, xa);
            if (st == PO_OK && po_correct_point(g, xa, y) != PO_OK)
                abort();
            if (st != PO_OK && st != PO_ENOCONVERGE && st != PO_ENONFINITE)
                abort();
        }
    }
    if (po_exchange_write(&h, nc2, c2, 0, NULL, 0, &need2) != PO_EWORKSPACE || need2 != need)
        abort();
    t2 = malloc(need2 + 1);
    if (po_exchange_write(&h, nc2, c2, 0, t2, need2 + 1, &need2) != PO_OK ||
        memcmp(t1, t2, need) != 0)
        abort();
    free(t1);
    free(t2);
    po_exchange_free(c);
    po_exchange_free(c2);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    const char *s = (const char *)data;
    po_parse_error e;
    po_camera cams[8];
    double P[12], off[3];
    size_t n = 0, half = size / 2;
    po_status st;
    round_trip(s, size);
    /* the importers over the same bytes (COLMAP: the two halves as the two files) */
    st = po_vgg_read(s, size, P, &e);
    check_parse_error(st, &e, s, size);
    st = po_pix4d_read_offset(s, size, off, &e);
    check_parse_error(st, &e, s, size);
    st = po_pix4d_read_pmatrix(s, size, cams, 8, &n, &e);
    if (st != PO_EWORKSPACE)
        check_parse_error(st, &e, s, size);
    st = po_colmap_read(s, half, s + half, size - half, PO_ORIGIN_CENTRE, PO_YAXIS_DOWN, cams,
                        8, &n, &e);
    if (st != PO_EWORKSPACE && st != PO_OK && st != PO_EPARSE)
        abort();
    return 0;
}
