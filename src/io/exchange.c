/*
 * The P-matrix exchange format of DE §3.1.2 (docs/exchange-format.md): a strict
 * reader from memory and a writer into a caller's buffer. The reader runs twice over the
 * text: once to check everything but name uniqueness and to count, once to fill the
 * caller's arrays, so nothing is written unless the file is good and fits.
 */
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "exchange_internal.h"
#include "internal.h"
#include "porient/exchange.h"
#include "porient/one_image.h"

static const char magic[] = "porient-cameras";

void po_exchange_header_init(po_exchange_header *hdr)
{
    if (!hdr)
        return;
    memset(hdr, 0, sizeof *hdr);
    hdr->version_major = PO_EXCHANGE_MAJOR;
    hdr->version_minor = PO_EXCHANGE_MINOR;
    strcpy(hdr->units, "m");
    hdr->origin = PO_ORIGIN_CENTRE;
    hdr->yaxis = PO_YAXIS_DOWN;
}

void po_camera_init(po_camera *cam)
{
    if (cam)
        memset(cam, 0, sizeof *cam);
}

static const char *const units_known[] = {"m", "mm", "cm", "km", "ft", "us-ft", "in",
                                          "unitless", NULL};
static const char *const origin_names[] = {"corner", "centre", "image-centre", NULL};
static const char *const yaxis_names[] = {"down", "up", NULL};

static int word_index(const poi_tok *t, const char *const *words)
{
    int i;
    for (i = 0; words[i]; i++)
        if (poi_tok_is(t, words[i]))
            return i;
    return -1;
}

/* keys of an image block, one bit each */
enum { K_SIZE = 1, K_P = 2, K_COV = 4, K_GRID = 8, K_K = 16, K_R = 32, K_X0 = 64 };

typedef struct parser {
    poi_lines L;
    po_parse_error *err;
    poi_tok tok[POI_MAXTOK];
    size_t ntok;
    int minor;
    /* output (fill pass) */
    po_camera *cams;
    double *grid;
    size_t ncams, ngrid;
} parser;

/* next line with tokens (skips blank and comment lines); 1, 0 at the end, -1 error */
static int next_tokens(parser *p)
{
    const char *s;
    size_t n;
    for (;;) {
        int r = poi_lines_next(&p->L, &s, &n, p->err);
        if (r <= 0)
            return r;
        p->ntok = poi_split(s, n, p->tok, POI_MAXTOK);
        if (p->ntok > 0)
            return 1;
    }
}

static po_status fail(parser *p, const char *fmt, const char *a)
{
    return poi_parse_fail(p->err, p->L.lineno, fmt, a);
}

/* the numbers after the keyword: exactly n of them */
static po_status numbers(parser *p, double *v, size_t n)
{
    char key[32];
    size_t i;
    size_t kn = p->tok[0].n < sizeof key - 1 ? p->tok[0].n : sizeof key - 1;
    memcpy(key, p->tok[0].s, kn);
    key[kn] = '\0';
    if (p->ntok != n + 1)
        return poi_parse_fail(p->err, p->L.lineno, "%s: expected %lu numbers, found %lu", key,
                              (unsigned long)n, (unsigned long)(p->ntok - 1));
    for (i = 0; i < n; i++) {
        const char *why = poi_scan_double(&p->tok[i + 1], &v[i]);
        if (why)
            return poi_parse_fail(p->err, p->L.lineno, "%s, value %lu: %s", key,
                                  (unsigned long)(i + 1), why);
    }
    return PO_OK;
}

static po_status parse_magic(parser *p)
{
    const poi_tok *v;
    size_t i, dot = 0, major = 0, minor = 0;
    int r = next_tokens(p);
    if (r < 0)
        return PO_EPARSE;
    if (r == 0 || p->L.lineno != 1 || !poi_tok_is(&p->tok[0], magic))
        return poi_parse_fail(p->err, 1, "first line must be '%s MAJOR.MINOR'", magic);
    if (p->ntok != 2)
        return fail(p, "first line must be '%s MAJOR.MINOR'", magic);
    v = &p->tok[1];
    for (i = 0; i < v->n; i++) {
        char c = v->s[i];
        if (c == '.' && !dot && i > 0)
            dot = i;
        else if (c < '0' || c > '9' || i > 6)
            return fail(p, "bad version%s: expected MAJOR.MINOR, digits only", "");
        else if (dot)
            minor = minor * 10 + (size_t)(c - '0');
        else
            major = major * 10 + (size_t)(c - '0');
    }
    if (!dot || dot + 1 == v->n)
        return fail(p, "bad version%s: expected MAJOR.MINOR, digits only", "");
    if (major != PO_EXCHANGE_MAJOR)
        return poi_parse_fail(p->err, 1, "unknown major version %lu (this reader reads %d)",
                              (unsigned long)major, PO_EXCHANGE_MAJOR);
    p->minor = (int)minor;
    return PO_OK;
}

/* an unknown key is an error, except in a file of a newer minor version (ignored then) */
static po_status unknown_key(parser *p)
{
    char key[40];
    size_t kn = p->tok[0].n < sizeof key - 1 ? p->tok[0].n : sizeof key - 1;
    if (p->minor > PO_EXCHANGE_MINOR)
        return PO_OK;
    memcpy(key, p->tok[0].s, kn);
    key[kn] = '\0';
    return fail(p, "unknown key '%s'", key);
}

static po_status parse_header(parser *p, po_exchange_header *h, int *r)
{
    unsigned seen = 0;
    size_t firstline;
    po_exchange_header_init(h);
    h->version_minor = p->minor;
    for (;;) {
        po_status st = PO_OK;
        unsigned bit = 0;
        *r = next_tokens(p);
        if (*r < 0)
            return PO_EPARSE;
        if (*r == 0 || poi_tok_is(&p->tok[0], "image") || poi_tok_is(&p->tok[0], "end"))
            break;
        if (poi_tok_is(&p->tok[0], "units")) {
            bit = 1;
            if (p->ntok != 2 || word_index(&p->tok[1], units_known) < 0)
                st = fail(p, "units: one of m, mm, cm, km, ft, us-ft, in, unitless%s", "");
            else
                memcpy(h->units, p->tok[1].s, p->tok[1].n), h->units[p->tok[1].n] = '\0';
        } else if (poi_tok_is(&p->tok[0], "offset")) {
            bit = 2;
            st = numbers(p, h->offset, 3);
            h->has_offset = 1;
        } else if (poi_tok_is(&p->tok[0], "origin")) {
            bit = 4;
            if (p->ntok != 2 || (h->origin = word_index(&p->tok[1], origin_names)) < 0)
                st = fail(p, "origin: one of corner, centre, image-centre%s", "");
        } else if (poi_tok_is(&p->tok[0], "yaxis")) {
            bit = 8;
            if (p->ntok != 2 || (h->yaxis = word_index(&p->tok[1], yaxis_names)) < 0)
                st = fail(p, "yaxis: down or up%s", "");
        } else {
            st = unknown_key(p);
        }
        if (st)
            return st;
        if (seen & bit)
            return fail(p, "duplicate key '%s'", bit == 1 ? "units" : bit == 2 ? "offset"
                                                  : bit == 4 ? "origin" : "yaxis");
        seen |= bit;
    }
    firstline = *r == 0 ? p->L.lineno + 1 : p->L.lineno;
    if (!(seen & 1))
        return poi_parse_fail(p->err, firstline, "missing header key 'units'");
    if (!(seen & 4))
        return poi_parse_fail(p->err, firstline, "missing header key 'origin'");
    if (!(seen & 8))
        return poi_parse_fail(p->err, firstline, "missing header key 'yaxis'");
    return PO_OK;
}

static po_status parse_grid(parser *p, po_camera *c, double *store)
{
    double g[4], row[2 * PO_GRID_MAX];
    size_t nx, ny, j;
    const char *why;
    po_status st;
    if (p->ntok != 7)
        return fail(p, "grid: expected 'grid nx ny x0 y0 dx dy'%s", "");
    if ((why = poi_scan_size(&p->tok[1], &nx)) || (why = poi_scan_size(&p->tok[2], &ny)))
        return fail(p, "grid: %s", why);
    if (nx < 2 || ny < 2 || nx > PO_GRID_MAX || ny > PO_GRID_MAX)
        return poi_parse_fail(p->err, p->L.lineno, "grid: nx and ny must be 2 … %d",
                              PO_GRID_MAX);
    {
        poi_tok keep = p->tok[0];
        memmove(p->tok + 1, p->tok + 3, 4 * sizeof p->tok[0]);
        p->ntok = 5;
        st = numbers(p, g, 4);
        p->tok[0] = keep;
        if (st)
            return st;
    }
    if (!(g[2] > 0.0) || !(g[3] > 0.0))
        return fail(p, "grid: dx and dy must be positive%s", "");
    for (j = 0; j < ny; j++) {
        int r = next_tokens(p);
        if (r < 0)
            return PO_EPARSE;
        if (r == 0 || !poi_tok_is(&p->tok[0], "grid_row"))
            return poi_parse_fail(p->err, r == 0 ? p->L.lineno + 1 : p->L.lineno,
                                  "grid: expected grid_row %lu of %lu", (unsigned long)(j + 1),
                                  (unsigned long)ny);
        if ((st = numbers(p, row, 2 * nx)))
            return st;
        if (store)
            memcpy(store + 2 * nx * j, row, 2 * nx * sizeof row[0]);
    }
    if (c) {
        c->has_grid = 1;
        c->grid.nx = nx;
        c->grid.ny = ny;
        c->grid.x0 = g[0];
        c->grid.y0 = g[1];
        c->grid.dx = g[2];
        c->grid.dy = g[3];
        c->grid.d = store;
    }
    p->ngrid += 2 * nx * ny;
    return PO_OK;
}

static int is_symmetric(const double C[144])
{
    int i, j;
    for (i = 0; i < 12; i++) {
        if (C[13 * i] < 0.0)
            return 0;
        for (j = 0; j < i; j++)
            if (C[12 * i + j] != C[12 * j + i])
                return 0;
    }
    return 1;
}

/* one image block; on return p->tok holds the line after it (image/end) or *r == 0 */
static po_status parse_image(parser *p, int *r)
{
    po_camera tmp, *c = p->cams ? &p->cams[p->ncams] : &tmp;
    size_t line0 = p->L.lineno, k;
    unsigned seen = 0;
    po_status st;
    if (p->ntok != 2 || !poi_name_ok(p->tok[1].s, p->tok[1].n))
        return fail(p, "image: expected 'image NAME' (no blanks or '#', < 256 bytes)%s", "");
    po_camera_init(c);
    memcpy(c->name, p->tok[1].s, p->tok[1].n);
    c->name[p->tok[1].n] = '\0';
    if (p->cams)
        for (k = 0; k < p->ncams; k++)
            if (strcmp(p->cams[k].name, c->name) == 0)
                return fail(p, "duplicate image name '%s'", c->name);
    for (;;) {
        const poi_tok *t;
        unsigned bit = 0;
        *r = next_tokens(p);
        if (*r < 0)
            return PO_EPARSE;
        if (*r == 0)
            break;
        t = &p->tok[0];
        if (poi_tok_is(t, "image") || poi_tok_is(t, "end"))
            break;
        if (poi_tok_is(t, "size")) {
            const char *why;
            bit = K_SIZE;
            if (p->ntok != 3)
                return fail(p, "size: expected 'size WIDTH HEIGHT'%s", "");
            if ((why = poi_scan_size(&p->tok[1], &c->width)) ||
                (why = poi_scan_size(&p->tok[2], &c->height)))
                return fail(p, "size: %s", why);
            if ((c->width == 0) != (c->height == 0))
                return fail(p, "size: both or neither zero%s", "");
            st = PO_OK;
        } else if (poi_tok_is(t, "P")) {
            bit = K_P;
            if ((st = numbers(p, c->P, 12)) == PO_OK) {
                int rk = poi_check_P(c->P);
                if (rk == 1)
                    st = fail(p, "P: singular left 3×3 (camera at infinity)%s", "");
                else if (rk == 2)
                    st = fail(p, "P: rank-deficient%s", "");
            }
        } else if (poi_tok_is(t, "cov")) {
            bit = K_COV;
            if ((st = numbers(p, c->cov, 144)) == PO_OK && !is_symmetric(c->cov))
                st = fail(p, "cov: not symmetric with a non-negative diagonal%s", "");
            c->has_cov = 1;
        } else if (poi_tok_is(t, "grid")) {
            bit = K_GRID;
            if (seen & bit)
                return fail(p, "duplicate key '%s'", "grid");
            st = parse_grid(p, p->cams ? c : NULL, p->grid ? p->grid + p->ngrid : NULL);
        } else if (poi_tok_is(t, "grid_row")) {
            return fail(p, "grid_row without grid, or too many rows%s", "");
        } else if (poi_tok_is(t, "K")) {
            bit = K_K;
            st = numbers(p, c->K, 9);
        } else if (poi_tok_is(t, "R")) {
            bit = K_R;
            st = numbers(p, c->R, 9);
        } else if (poi_tok_is(t, "X0")) {
            bit = K_X0;
            st = numbers(p, c->X0, 3);
        } else {
            st = unknown_key(p);
        }
        if (st)
            return st;
        if (seen & bit) {
            char key[16];
            memcpy(key, t->s, t->n < 15 ? t->n : 15);
            key[t->n < 15 ? t->n : 15] = '\0';
            return fail(p, "duplicate key '%s'", key);
        }
        seen |= bit;
    }
    if (!(seen & K_SIZE))
        return poi_parse_fail(p->err, line0, "image '%s': missing key 'size'", c->name);
    if (!(seen & K_P))
        return poi_parse_fail(p->err, line0, "image '%s': missing key 'P'", c->name);
    k = (seen & K_K ? 1u : 0u) + (seen & K_R ? 1u : 0u) + (seen & K_X0 ? 1u : 0u);
    if (k != 0 && k != 3)
        return poi_parse_fail(p->err, line0, "image '%s': K, R and X0 go together",
                              c->name);
    c->has_krx = k == 3;
    p->ncams++;
    return PO_OK;
}

/* the name of the next 'image NAME' line (poi_names_unique over a checked file) */
static size_t image_name(poi_lines *L, poi_tok *name)
{
    const char *s;
    size_t n;
    poi_tok tok[2];
    while (poi_lines_next(L, &s, &n, NULL) == 1)
        if (poi_split(s, n, tok, 2) == 2 && poi_tok_is(&tok[0], "image")) {
            *name = tok[1];
            return L->lineno;
        }
    return 0;
}

static po_status parse(parser *p, po_exchange_header *h)
{
    po_status st;
    int r;
    if ((st = parse_magic(p)) || (st = parse_header(p, h, &r)))
        return st;
    while (r == 1 && poi_tok_is(&p->tok[0], "image"))
        if ((st = parse_image(p, &r)))
            return st;
    if (r == 0)
        return poi_parse_fail(p->err, p->L.lineno + 1, "missing end marker 'end'");
    if (p->ntok != 1)
        return fail(p, "end: nothing may follow it on its line%s", "");
    r = next_tokens(p);
    if (r < 0)
        return PO_EPARSE;
    if (r > 0)
        return fail(p, "text after the end marker%s", "");
    return PO_OK;
}

po_status po_exchange_read(const char *buf, size_t len, po_exchange_header *hdr,
                           po_camera *cams, size_t cap_cams, double *grid, size_t cap_grid,
                           size_t *ncams, size_t *ngrid, po_parse_error *err)
{
    parser p;
    po_exchange_header h;
    po_status st;
    if ((!buf && len) || !ncams || !ngrid)
        return PO_EINVAL;
    memset(&p, 0, sizeof p);
    poi_lines_init(&p.L, buf ? buf : "", len);
    p.err = err;
    if ((st = parse(&p, &h)))
        return st;
    *ncams = p.ncams;
    *ngrid = p.ngrid;
    if (!cams) {
        if (hdr)
            *hdr = h;
        return PO_OK;
    }
    if (p.ncams > cap_cams || p.ngrid > cap_grid || (p.ngrid && !grid))
        return PO_EWORKSPACE;
    /* names unique before anything is written; then the second pass fills */
    if ((st = poi_names_unique(buf, len, image_name, p.ncams, err)))
        return st;
    memset(&p, 0, sizeof p);
    poi_lines_init(&p.L, buf ? buf : "", len);
    p.err = err;
    p.cams = cams;
    p.grid = grid;
    if ((st = parse(&p, &h)))
        return st;
    if (hdr)
        *hdr = h;
    return PO_OK;
}

po_status po_exchange_read_alloc(const char *buf, size_t len, po_exchange_header *hdr,
                                 po_camera **cams, size_t *ncams, po_parse_error *err)
{
#if POI_HAVE_MALLOC
    size_t n, ng, n2, ng2;
    po_camera *block;
    po_status st;
    if (!cams || !ncams)
        return PO_EINVAL;
    if ((st = po_exchange_read(buf, len, NULL, NULL, 0, NULL, 0, &n, &ng, err)))
        return st;
    /* po_camera holds doubles, so the grid values after the cameras are aligned; n and ng
     * are bounded by len, but their bytes need not fit in size_t on a 32-bit system */
    if (n > (SIZE_MAX - 1) / 2 / sizeof(po_camera) || ng > (SIZE_MAX - 1) / 2 / sizeof(double))
        return PO_ENOMEM;
    block = (po_camera *)poi_malloc(n * sizeof(po_camera) + ng * sizeof(double) + 1);
    if (!block)
        return PO_ENOMEM;
    st = po_exchange_read(buf, len, hdr, block, n, (double *)(void *)(block + n), ng, &n2,
                          &ng2, err);
    if (st) {
        poi_free(block);
        return st;
    }
    *cams = block;
    *ncams = n;
    return PO_OK;
#else
    (void)buf, (void)len, (void)hdr, (void)cams, (void)ncams, (void)err;
    return PO_EUNSUPPORTED;
#endif
}

void po_exchange_free(po_camera *cams)
{
    poi_free(cams);
}

po_status po_exchange_read_path(const char *path, po_exchange_header *hdr, po_camera **cams,
                                size_t *ncams, po_parse_error *err)
{
#if POI_HAVE_STDIO && POI_HAVE_MALLOC
    FILE *f;
    char *buf = NULL;
    size_t len = 0, cap = 0;
    po_status st;
    if (!path || !cams || !ncams)
        return PO_EINVAL;
    f = fopen(path, "rb");
    if (!f) {
        poi_parse_fail(err, 0, "cannot open '%.100s'", path);
        return PO_EIO;
    }
    for (;;) {
        size_t got;
        if (len == cap) {
            char *nb;
            cap = cap ? 2 * cap : 65536;
            nb = (char *)poi_malloc(cap);
            if (!nb) {
                poi_free(buf);
                fclose(f);
                return PO_ENOMEM;
            }
            if (len)
                memcpy(nb, buf, len);
            poi_free(buf);
            buf = nb;
        }
        got = fread(buf + len, 1, cap - len, f);
        len += got;
        if (got == 0)
            break;
    }
    if (ferror(f)) {
        fclose(f);
        poi_free(buf);
        poi_parse_fail(err, 0, "cannot read '%.100s'", path);
        return PO_EIO;
    }
    fclose(f);
    st = po_exchange_read_alloc(buf, len, hdr, cams, ncams, err);
    poi_free(buf);
    return st;
#else
    (void)path, (void)hdr, (void)cams, (void)ncams, (void)err;
    return PO_EUNSUPPORTED;
#endif
}

/* ---- writing ------------------------------------------------------------------------- */

static int header_ok(const po_exchange_header *h)
{
    size_t i;
    int known = 0;
    for (i = 0; units_known[i]; i++)
        known |= strcmp(h->units, units_known[i]) == 0;
    return known && h->origin >= 0 && h->origin <= 2 && h->yaxis >= 0 && h->yaxis <= 1;
}

static po_status camera_ok(const po_camera *c)
{
    size_t n = poi_name_len(c->name);
    if (n >= PO_NAME_MAX || !poi_name_ok(c->name, n) || (c->width == 0) != (c->height == 0) ||
        c->width > 999999999 || c->height > 999999999)
        return PO_EINVAL;
    if (!poi_finite(c->P, 12) || (c->has_cov && !poi_finite(c->cov, 144)) ||
        (c->has_krx && (!poi_finite(c->K, 9) || !poi_finite(c->R, 9) || !poi_finite(c->X0, 3))))
        return PO_ENONFINITE;
    if (c->has_cov && !is_symmetric(c->cov))
        return PO_EINVAL;
    if (c->has_grid) {
        const po_grid *g = &c->grid;
        double v[4];
        if (!g->d || g->nx < 2 || g->ny < 2 || g->nx > PO_GRID_MAX || g->ny > PO_GRID_MAX)
            return PO_EINVAL;
        v[0] = g->x0, v[1] = g->y0, v[2] = g->dx, v[3] = g->dy;
        if (!poi_finite(v, 4) || !poi_finite(g->d, 2 * g->nx * g->ny))
            return PO_ENONFINITE;
        if (!(g->dx > 0.0) || !(g->dy > 0.0))
            return PO_EINVAL;
    }
    return poi_check_P(c->P) == 0 ? PO_OK : PO_EDEGENERATE;
}

static void write_camera(poi_out *o, const po_camera *c, unsigned flags)
{
    double K[9], R[9], X0[3];
    size_t j;
    poi_out_str(o, "\nimage ");
    poi_out_str(o, c->name);
    poi_out_str(o, "\nsize ");
    poi_out_size(o, c->width);
    poi_out_str(o, " ");
    poi_out_size(o, c->height);
    poi_out_str(o, "\nP");
    poi_out_doubles(o, c->P, 12);
    if (c->has_cov) {
        poi_out_str(o, "\ncov");
        poi_out_doubles(o, c->cov, 144);
    }
    if (c->has_grid) {
        const po_grid *g = &c->grid;
        double v[4];
        v[0] = g->x0, v[1] = g->y0, v[2] = g->dx, v[3] = g->dy;
        poi_out_str(o, "\ngrid ");
        poi_out_size(o, g->nx);
        poi_out_str(o, " ");
        poi_out_size(o, g->ny);
        poi_out_doubles(o, v, 4);
        for (j = 0; j < g->ny; j++) {
            poi_out_str(o, "\ngrid_row");
            poi_out_doubles(o, g->d + 2 * g->nx * j, 2 * g->nx);
        }
    }
    if (c->has_krx) {
        memcpy(K, c->K, sizeof K);
        memcpy(R, c->R, sizeof R);
        memcpy(X0, c->X0, sizeof X0);
    }
    if (c->has_krx || ((flags & PO_WRITE_DERIVED) && po_decompose_krx(c->P, K, R, X0) == 0)) {
        poi_out_str(o, "\n# derived, for humans only: P = lambda K R [I | -X0]\nK");
        poi_out_doubles(o, K, 9);
        poi_out_str(o, "\nR");
        poi_out_doubles(o, R, 9);
        poi_out_str(o, "\nX0");
        poi_out_doubles(o, X0, 3);
    }
    poi_out_str(o, "\n");
}

struct text_arg {
    const po_exchange_header *hdr;
    size_t n;
    const po_camera *cams;
    unsigned flags;
};

static void exchange_text(poi_out *o, const void *arg)
{
    const struct text_arg *a = arg;
    size_t i;
    char ver[32];
    poi_out_str(o, magic);
    poi_out_str(o, " ");
    poi_out_mem(o, ver, poi_format_size(PO_EXCHANGE_MAJOR, ver));
    poi_out_str(o, ".");
    poi_out_mem(o, ver, poi_format_size(PO_EXCHANGE_MINOR, ver));
    poi_out_str(o, "\n");
    poi_out_str(o, "units ");
    poi_out_str(o, a->hdr->units);
    if (a->hdr->has_offset) {
        poi_out_str(o, "\noffset");
        poi_out_doubles(o, a->hdr->offset, 3);
    }
    poi_out_str(o, "\norigin ");
    poi_out_str(o, origin_names[a->hdr->origin]);
    poi_out_str(o, "\nyaxis ");
    poi_out_str(o, yaxis_names[a->hdr->yaxis]);
    poi_out_str(o, "\n");
    for (i = 0; i < a->n; i++)
        write_camera(o, &a->cams[i], a->flags);
    poi_out_str(o, "\nend\n");
}

po_status po_exchange_write(const po_exchange_header *hdr, size_t n, const po_camera *cams,
                            unsigned flags, char *buf, size_t cap, size_t *needed)
{
    struct text_arg a;
    size_t i, k;
    if (!hdr || (!cams && n) || !needed || (!buf && cap) || (flags & ~PO_WRITE_DERIVED))
        return PO_EINVAL;
    if (!header_ok(hdr))
        return PO_EINVAL;
    if (hdr->has_offset && !poi_finite(hdr->offset, 3))
        return PO_ENONFINITE;
    for (i = 0; i < n; i++) {
        po_status st = camera_ok(&cams[i]);
        if (st)
            return st;
        for (k = 0; k < i; k++)
            if (strcmp(cams[k].name, cams[i].name) == 0)
                return PO_EINVAL;
    }
    a.hdr = hdr;
    a.n = n;
    a.cams = cams;
    a.flags = flags;
    return poi_out_text(buf, cap, needed, exchange_text, &a);
}

po_status po_exchange_write_path(const char *path, const po_exchange_header *hdr, size_t n,
                                 const po_camera *cams, unsigned flags)
{
#if POI_HAVE_STDIO && POI_HAVE_MALLOC
    size_t need;
    char *buf;
    FILE *f;
    int bad;
    po_status st;
    if (!path)
        return PO_EINVAL;
    st = po_exchange_write(hdr, n, cams, flags, NULL, 0, &need);
    if (st != PO_EWORKSPACE)
        return st;
    buf = (char *)poi_malloc(need + 1);
    if (!buf)
        return PO_ENOMEM;
    st = po_exchange_write(hdr, n, cams, flags, buf, need + 1, &need);
    if (st) {
        poi_free(buf);
        return st;
    }
    f = strcmp(path, "-") == 0 ? stdout : fopen(path, "wb");
    if (!f) {
        poi_free(buf);
        return PO_EIO;
    }
    bad = fwrite(buf, 1, need, f) != need;
    bad |= f == stdout ? fflush(f) != 0 : fclose(f) != 0;
    poi_free(buf);
    return bad ? PO_EIO : PO_OK;
#else
    (void)path, (void)hdr, (void)n, (void)cams, (void)flags;
    return PO_EUNSUPPORTED;
#endif
}
