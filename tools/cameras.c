/*
 * Cameras of the porient tool in and out of the supported formats (the exchange format,
 * VGG .P files, Pix4D pmatrix.txt, COLMAP cameras.txt/images.txt): reading into one
 * pt_camset, changing the image convention, writing the exchange text and the JSON.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cmd.h"
#include "porient.h"
#include "porient_tool.h"

/* an exchange file into a malloc'ed text *out of *len bytes (NUL-terminated) */
int pt_exchange_text(const char *cmd, const po_exchange_header *h, size_t n,
                     const po_camera *c, unsigned flags, char **out, size_t *len)
{
    size_t need;
    char *buf;
    po_status st = po_exchange_write(h, n, c, flags, NULL, 0, &need);
    *out = NULL;
    if (st != PO_EWORKSPACE)
        return pt_library_error(cmd, "cannot write the exchange format", st);
    buf = malloc(need + 1);
    if (!buf) {
        fprintf(stderr, "porient %s: out of memory\n", cmd);
        return EX_SOFTWARE;
    }
    st = po_exchange_write(h, n, c, flags, buf, need + 1, &need);
    if (st) {
        free(buf);
        return pt_library_error(cmd, "cannot write the exchange format", st);
    }
    *out = buf;
    *len = need;
    return EX_OK;
}

/* writes an exchange file to stdout (write errors: main's final flush) */
int pt_print_exchange(const char *cmd, const po_exchange_header *h, size_t n,
                      const po_camera *c, unsigned flags)
{
    char *buf;
    size_t len;
    int rc = pt_exchange_text(cmd, h, n, c, flags, &buf, &len);
    if (rc == EX_OK)
        fwrite(buf, 1, len, stdout);
    free(buf);
    return rc;
}

const char *const pt_formats[] = {"pcam", "vgg", "pix4d", "colmap", "opencv", "bundler",
                                   NULL};

void pt_camset_free(pt_camset *s)
{
    free(s->cams);
    free(s->lens);
    s->cams = NULL;
    s->lens = NULL;
    s->n = 0;
}

static int parse_failed(const char *cmd, const char *file, const po_parse_error *e,
                        po_status st)
{
    if (st == PO_EPARSE)
        fprintf(stderr, "porient %s: %s:%lu: %s\n", cmd, file, (unsigned long)e->line,
                e->message);
    else
        fprintf(stderr, "porient %s: %s: %s\n", cmd, file, po_strerror(st));
    return pt_exit_code(st);
}

/* an exchange file (stdin without a file) */
static int read_pcam(const char *cmd, char **files, int nfiles, pt_camset *s)
{
    po_parse_error e;
    pt_input in;
    po_status st;
    int rc;
    /* caller buffers (not po_exchange_read_alloc: the tool works in no-malloc builds of
     * the library too) */
    size_t ng, n2, ng2;
    memset(&e, 0, sizeof e);
    if (nfiles > 1)
        return pt_usage_error(cmd, "one exchange file at a time ('%s')", files[1]);
    if ((rc = pt_load(cmd, nfiles ? files[0] : NULL, &in)))
        return rc;
    st = po_exchange_read(in.buf, in.len, NULL, NULL, 0, NULL, 0, &s->n, &ng, &e);
    if (st == PO_OK) {
        s->cams = malloc(s->n * sizeof *s->cams + ng * sizeof(double) + 1);
        st = !s->cams ? PO_ENOMEM
                      : po_exchange_read(in.buf, in.len, &s->h, s->cams, s->n,
                                         (double *)(void *)(s->cams + s->n), ng, &n2, &ng2,
                                         &e);
    }
    free(in.buf);
    if (st) {
        pt_camset_free(s);
        return parse_failed(cmd, in.name, &e, st);
    }
    return EX_OK;
}

/* one VGG .P file per image, named after the file ("stdin" for standard input: no file,
 * or "-", as every other input of the tool) */
static int read_vgg(const char *cmd, char **files, int nfiles, int origin, size_t width,
                    size_t height, pt_camset *s)
{
    static char dash[] = "-";
    static char *standard_input[] = {dash};
    po_parse_error e;
    pt_input in;
    po_status st;
    int rc, k;
    memset(&e, 0, sizeof e);
    s->h.origin = origin < 0 ? PO_ORIGIN_CENTRE : origin;
    if (nfiles == 0) {
        files = standard_input;
        nfiles = 1;
    }
    s->cams = calloc((size_t)nfiles, sizeof *s->cams);
    if (!s->cams)
        return EX_SOFTWARE;
    for (k = 0; k < nfiles; k++) {
        po_camera *c = &s->cams[k];
        size_t j;
        if ((rc = pt_load(cmd, files[k], &in)))
            return pt_camset_free(s), rc;
        st = po_vgg_read(in.buf, in.len, c->P, &e);
        free(in.buf);
        if (st)
            return pt_camset_free(s), parse_failed(cmd, in.name, &e, st);
        if (strcmp(files[k], "-") == 0)
            snprintf(c->name, sizeof c->name, "stdin");
        else
            pt_basename_noext(files[k], c->name, sizeof c->name);
        c->width = width;
        c->height = height;
        for (j = 0; j < (size_t)k; j++)
            if (strcmp(s->cams[j].name, c->name) == 0) {
                fprintf(stderr, "porient %s: %s: duplicate image name '%s'\n", cmd, files[k],
                        c->name);
                return pt_camset_free(s), EX_DATAERR;
            }
        s->n++;
    }
    return EX_OK;
}

/* Pix4D's pmatrix.txt, and its offset file if given */
static int read_pix4d(const char *cmd, char **files, int nfiles, const char *offset_file,
                      int origin, size_t width, size_t height, pt_camset *s)
{
    po_parse_error e;
    pt_input in;
    po_status st;
    size_t n, j;
    int rc;
    memset(&e, 0, sizeof e);
    s->h.origin = origin < 0 ? PO_ORIGIN_CORNER : origin;
    if (nfiles != 1)
        return pt_usage_error(cmd, "pix4d input: one pmatrix.txt (and --offset FILE)%s", "");
    if (offset_file) {
        if ((rc = pt_load(cmd, offset_file, &in)))
            return rc;
        st = po_pix4d_read_offset(in.buf, in.len, s->h.offset, &e);
        free(in.buf);
        if (st)
            return parse_failed(cmd, in.name, &e, st);
        s->h.has_offset = 1;
    }
    if ((rc = pt_load(cmd, files[0], &in)))
        return rc;
    st = po_pix4d_read_pmatrix(in.buf, in.len, NULL, 0, &n, &e);
    if (st == PO_OK) {
        s->cams = calloc(n ? n : 1, sizeof *s->cams);
        st = s->cams ? po_pix4d_read_pmatrix(in.buf, in.len, s->cams, n, &s->n, &e)
                     : PO_ENOMEM;
    }
    free(in.buf);
    if (st)
        return pt_camset_free(s), parse_failed(cmd, in.name, &e, st);
    for (j = 0; j < s->n; j++)
        s->cams[j].width = width, s->cams[j].height = height;
    return EX_OK;
}

/* COLMAP: cameras.txt images.txt */
static int read_colmap(const char *cmd, char **files, int nfiles, int origin, pt_camset *s)
{
    po_parse_error e;
    pt_input ci, in;
    po_status st;
    size_t n;
    int rc;
    memset(&e, 0, sizeof e);
    s->h.origin = origin < 0 ? PO_ORIGIN_CENTRE : origin;
    if (nfiles != 2)
        return pt_usage_error(cmd, "colmap input: cameras.txt images.txt%s", "");
    if ((rc = pt_load(cmd, files[0], &ci)))
        return rc;
    if ((rc = pt_load(cmd, files[1], &in)))
        return free(ci.buf), rc;
    st = po_colmap_read(ci.buf, ci.len, in.buf, in.len, s->h.origin, s->h.yaxis, NULL, 0, &n,
                        &e);
    if (st == PO_OK) {
        s->cams = calloc(n ? n : 1, sizeof *s->cams);
        st = s->cams ? po_colmap_read(ci.buf, ci.len, in.buf, in.len, s->h.origin, s->h.yaxis,
                                      s->cams, n, &s->n, &e)
                     : PO_ENOMEM;
    }
    free(ci.buf);
    free(in.buf);
    if (st) {
        const char *where = strncmp(e.message, "cameras.txt", 11) == 0 ? ci.name : in.name;
        return pt_camset_free(s), parse_failed(cmd, where, &e, st);
    }
    return EX_OK;
}

/* files[0 … nfiles) in format fmt into s; origin/yaxis < 0: the format's default */
int pt_read_cameras(const char *cmd, int fmt, char **files, int nfiles,
                    const char *offset_file, int origin, int yaxis, size_t width,
                    size_t height, pt_camset *s)
{
    memset(s, 0, sizeof *s);
    po_exchange_header_init(&s->h);
    strcpy(s->h.units, "unitless");
    s->h.yaxis = yaxis < 0 ? PO_YAXIS_DOWN : yaxis;
    if (fmt == PT_FMT_PCAM)
        return read_pcam(cmd, files, nfiles, s);
    if (fmt == PT_FMT_VGG)
        return read_vgg(cmd, files, nfiles, origin, width, height, s);
    if (fmt == PT_FMT_PIX4D)
        return read_pix4d(cmd, files, nfiles, offset_file, origin, width, height, s);
    return read_colmap(cmd, files, nfiles, origin, s);
}

/* P from convention (o1, y1) into (o2, y2): H2 · H1⁻¹ · P */
po_status pt_reconvention(po_camera *c, int o1, int y1, int o2, int y2)
{
    double H1[9], H2[9], A[9], Hi[9], P[12];
    int i, j, k;
    po_status st;
    if (o1 == o2 && y1 == y2)
        return PO_OK;
    if ((st = po_convention_matrix(o1, y1, c->width, c->height, H1)) ||
        (st = po_convention_matrix(o2, y2, c->width, c->height, H2)))
        return st;
    /* H1 is affine with unit or −1 diagonal: invert directly */
    Hi[0] = 1, Hi[1] = 0, Hi[2] = -H1[2];
    Hi[3] = 0, Hi[4] = H1[4], Hi[5] = -H1[5] * H1[4];
    Hi[6] = 0, Hi[7] = 0, Hi[8] = 1;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            for (A[3 * i + j] = 0, k = 0; k < 3; k++)
                A[3 * i + j] += H2[3 * i + k] * Hi[3 * k + j];
    for (i = 0; i < 3; i++)
        for (j = 0; j < 4; j++)
            for (P[4 * i + j] = 0, k = 0; k < 3; k++)
                P[4 * i + j] += A[3 * i + k] * c->P[4 * k + j];
    memcpy(c->P, P, sizeof P);
    return PO_OK;
}

int pt_drop_offset(const char *cmd, pt_camset *s, const char *to)
{
    size_t k;
    if (!s->h.has_offset)
        return EX_OK;
    pt_note(cmd, "%s has no offset: it is folded into P (digits may be lost)", to);
    for (k = 0; k < s->n; k++)
        po_camera_remove_offset(s->cams[k].P, s->h.offset, s->cams[k].P);
    s->h.has_offset = 0;
    return EX_OK;
}

/* the cameras as handed to the target format, for --json */
void pt_json_cameras(const pt_camset *s, int origin, int yaxis)
{
    size_t k;
    printf("\"units\": ");
    pt_json_string(stdout, s->h.units);
    printf(", \"origin\": \"%s\", \"yaxis\": \"%s\", ", pt_origins[origin], pt_yaxes[yaxis]);
    if (s->h.has_offset)
        pt_json_array(stdout, "offset", s->h.offset, 3);
    else
        printf("\"offset\": null");
    printf(", \"cameras\": [");
    for (k = 0; k < s->n; k++) {
        const po_camera *c = &s->cams[k];
        printf("%s{\"name\": ", k ? ", " : "");
        pt_json_string(stdout, c->name);
        printf(", \"size\": [%lu, %lu], ", (unsigned long)c->width, (unsigned long)c->height);
        pt_json_array(stdout, "P", c->P, 12);
        if (c->has_cov) {
            printf(", ");
            pt_json_array(stdout, "cov", c->cov, 144);
        }
        if (c->has_grid) {
            const po_grid *g = &c->grid;
            char b0[PT_NUM_MAX], b1[PT_NUM_MAX], b2[PT_NUM_MAX], b3[PT_NUM_MAX];
            printf(", \"grid\": {\"nx\": %lu, \"ny\": %lu, \"x0\": %s, \"y0\": %s, "
                   "\"dx\": %s, \"dy\": %s, \"d\": [",
                   (unsigned long)g->nx, (unsigned long)g->ny, pt_num(g->x0, b0),
                   pt_num(g->y0, b1), pt_num(g->dx, b2), pt_num(g->dy, b3));
            pt_print_doubles(stdout, g->d, 2 * g->nx * g->ny, ", ");
            printf("]}");
        }
        if (s->lens && s->lens[k].model != PO_DIST_NONE) {
            /* the lens the grid was made of (cmd_import.c), and the grid's residual */
            const pt_lens *l = &s->lens[k];
            printf(", \"lens\": {\"model\": \"%s\", ", pt_lens_name(l->model));
            pt_json_array(stdout, "params", l->p, l->np);
            printf(", ");
            pt_json_array(stdout, "grid_residual", l->residual, 2);
            printf("}");
        }
        printf("}");
    }
    printf("]");
}
