/*
 * The convert command of the porient tool: cameras from one format into another (the
 * formats themselves are in cameras.c), on stdout or into files, or all of it in JSON.
 */
#define _POSIX_C_SOURCE 200809L /* strdup */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cmd.h"
#include "porient.h"
#include "porient_tool.h"

static int write_file(const char *cmd, const char *path, const char *buf, size_t n)
{
    FILE *f = fopen(path, "wb");
    int bad;
    if (!f) {
        fprintf(stderr, "porient %s: %s: cannot create\n", cmd, path);
        return EX_IOERR;
    }
    bad = fwrite(buf, 1, n, f) != n;
    bad |= fclose(f) != 0;
    if (bad) {
        fprintf(stderr, "porient %s: %s: write error\n", cmd, path);
        return EX_IOERR;
    }
    return EX_OK;
}

/* the text convert writes to stdout, collected so that --json can carry it instead */
typedef struct text_buf {
    char *s;
    size_t n, cap;
    int failed; /* out of memory */
} text_buf;

static void text_add(text_buf *t, const char *s, size_t n)
{
    if (t->failed)
        return;
    if (t->n + n + 1 > t->cap) {
        size_t cap = t->cap ? t->cap : 4096;
        char *ns;
        while (cap < t->n + n + 1)
            cap *= 2;
        ns = realloc(t->s, cap);
        if (!ns) {
            t->failed = 1;
            return;
        }
        t->s = ns;
        t->cap = cap;
    }
    memcpy(t->s + t->n, s, n);
    t->n += n;
    t->s[t->n] = '\0';
}

/* the files convert wrote, for --json */
typedef struct file_list {
    char *path[PT_MAXPOS + 3];
    size_t n;
} file_list;

static int write_listed(const char *cmd, file_list *fl, const char *path, const char *buf,
                        size_t n)
{
    int rc = write_file(cmd, path, buf, n);
    if (rc == EX_OK && fl->n < sizeof fl->path / sizeof fl->path[0])
        fl->path[fl->n++] = strdup(path);
    return rc;
}

/* the command line of convert */
typedef struct convert_args {
    const char *offset_in, *offset_out, *outdir;
    char *files[PT_MAXPOS];
    int from, to, nfiles, origin, yaxis, drop_skew, json;
    size_t width, height, grid_nx, grid_ny;
} convert_args;

/* what convert produced: the text for stdout, the files written, and the image convention
 * of the cameras as handed to the target format */
typedef struct convert_out {
    text_buf text;
    file_list written;
    int origin, yaxis;
} convert_out;

/* the options and files of convert into a (EX_OK or the usage error) */
static int convert_parse(const char *cmd, int argc, char **argv, convert_args *a)
{
    char *v[2];
    int i, err = 0, rc;
    memset(a, 0, sizeof *a);
    a->from = a->to = a->origin = a->yaxis = -1;
    for (i = 1; i < argc; i++) {
        if (pt_opt(argc, argv, &i, "--from", 1, v, &err)) {
            if (!err && (a->from = pt_word(v[0], pt_formats)) < 0)
                return pt_usage_error(cmd, "unknown format '%s'", v[0]);
        } else if (pt_opt(argc, argv, &i, "--to", 1, v, &err)) {
            if (!err && (a->to = pt_word(v[0], pt_formats)) < 0)
                return pt_usage_error(cmd, "unknown format '%s'", v[0]);
        } else if (pt_opt(argc, argv, &i, "--offset", 1, v, &err)) {
            a->offset_in = v[0];
        } else if (pt_opt(argc, argv, &i, "--offset-out", 1, v, &err)) {
            a->offset_out = v[0];
        } else if (pt_opt(argc, argv, &i, "--output-dir", 1, v, &err)) {
            a->outdir = v[0];
        } else if (pt_opt(argc, argv, &i, "--origin", 1, v, &err)) {
            if (!err && (a->origin = pt_word(v[0], pt_origins)) < 0)
                return pt_usage_error(cmd, "unknown --origin '%s'", v[0]);
        } else if (pt_opt(argc, argv, &i, "--yaxis", 1, v, &err)) {
            if (!err && (a->yaxis = pt_word(v[0], pt_yaxes)) < 0)
                return pt_usage_error(cmd, "unknown --yaxis '%s'", v[0]);
        } else if (pt_opt(argc, argv, &i, "--size", 2, v, &err)) {
            if (!err && (rc = pt_parse_size(cmd, v, &a->width, &a->height)))
                return rc;
        } else if (pt_opt(argc, argv, &i, "--grid", 2, v, &err)) {
            if (!err && ((rc = pt_parse_size(cmd, v, &a->grid_nx, &a->grid_ny)) ||
                         a->grid_nx < 2 || a->grid_ny < 2 || a->grid_nx > PO_GRID_MAX ||
                         a->grid_ny > PO_GRID_MAX))
                return rc ? rc : pt_usage_error(cmd, "--grid: 2 to 64 nodes each way%s", "");
        } else if (pt_flag(argv[i], "--drop-skew")) {
            a->drop_skew = 1;
        } else if ((rc = pt_files_arg(cmd, argv[i], &a->json, a->files, &a->nfiles))) {
            return rc;
        }
        if (err)
            return pt_usage_error(cmd, "option '%s' needs a value", argv[i]);
    }
    if (a->from < 0 || a->to < 0)
        return pt_usage_error(cmd, "--from and --to are required%s", "");
    if (a->to == PT_FMT_OPENCV || a->to == PT_FMT_BUNDLER)
        return pt_usage_error(cmd, "--to %s: opencv and bundler are input formats only",
                              pt_formats[a->to]);
    return EX_OK;
}

static int to_pcam(const char *cmd, const pt_camset *s, convert_out *out)
{
    char *buf = NULL;
    size_t need;
    int rc = pt_exchange_text(cmd, &s->h, s->n, s->cams, 0, &buf, &need);
    if (rc == EX_OK)
        text_add(&out->text, buf, need);
    free(buf);
    return rc;
}

static int to_vgg(const char *cmd, const convert_args *a, pt_camset *s, convert_out *out)
{
    char path[4096];
    size_t k, need;
    po_status st;
    int rc = EX_OK;
    pt_drop_offset(cmd, s, "vgg");
    pt_note_dropped(cmd, s, "vgg");
    if (s->n != 1 && !a->outdir)
        return pt_usage_error(cmd, "vgg output of several images needs --output-dir%s", "");
    for (k = 0; k < s->n && rc == EX_OK; k++) {
        char one[512];
        if ((st = po_vgg_write(s->cams[k].P, one, sizeof one, &need))) {
            rc = pt_library_error(cmd, s->cams[k].name, st);
        } else if (a->outdir) {
            snprintf(path, sizeof path, "%s/%s.P", a->outdir, s->cams[k].name);
            rc = write_listed(cmd, &out->written, path, one, need);
        } else {
            text_add(&out->text, one, need);
        }
    }
    return rc;
}

/* pmatrix.txt is in Pix4D's convention (corner, y down); the offset into its own file
 * (--offset-out) or folded into P */
static int to_pix4d(const char *cmd, const convert_args *a, pt_camset *s, convert_out *out)
{
    char *buf = NULL;
    size_t k, need;
    po_status st;
    int rc = EX_OK;
    for (k = 0; k < s->n && rc == EX_OK; k++)
        if ((st = pt_reconvention(&s->cams[k], s->h.origin, s->h.yaxis, PO_ORIGIN_CORNER,
                                  PO_YAXIS_DOWN)))
            rc = pt_library_error(cmd, s->cams[k].name, st);
    if (rc)
        return rc;
    out->origin = PO_ORIGIN_CORNER;
    out->yaxis = PO_YAXIS_DOWN;
    pt_note_dropped(cmd, s, "pmatrix.txt");
    if (s->h.has_offset && !a->offset_out) {
        pt_drop_offset(cmd, s, "pmatrix.txt without --offset-out");
    } else if (s->h.has_offset) {
        char ob[128];
        if ((st = po_pix4d_write_offset(s->h.offset, ob, sizeof ob, &need)) ||
            (rc = write_listed(cmd, &out->written, a->offset_out, ob, need)))
            rc = rc ? rc : pt_library_error(cmd, "offset", st);
        if (rc)
            return rc;
    }
    st = po_pix4d_write_pmatrix(s->n, s->cams, NULL, 0, &need);
    if (st == PO_EWORKSPACE && (buf = malloc(need + 1)) != NULL)
        st = po_pix4d_write_pmatrix(s->n, s->cams, buf, need + 1, &need);
    if (st)
        rc = pt_library_error(cmd, "pmatrix", st);
    else
        text_add(&out->text, buf, need);
    free(buf);
    return rc;
}

static int to_colmap(const char *cmd, const convert_args *a, pt_camset *s, convert_out *out)
{
    char path[4096], *buf = NULL, *buf2 = NULL;
    unsigned fl = a->drop_skew ? PO_COLMAP_DROP_SKEW : 0u;
    size_t need, need2;
    po_status st;
    int rc;
    if (!a->outdir)
        return pt_usage_error(cmd, "colmap output needs --output-dir%s", "");
    pt_drop_offset(cmd, s, "colmap");
    pt_note_dropped(cmd, s, "colmap (PINHOLE)");
    st = po_colmap_write(s->n, s->cams, s->h.origin, s->h.yaxis, fl, NULL, 0, &need, NULL, 0,
                         &need2);
    if (st == PO_EWORKSPACE) {
        buf = malloc(need + 1);
        buf2 = malloc(need2 + 1);
        st = buf && buf2 ? po_colmap_write(s->n, s->cams, s->h.origin, s->h.yaxis, fl, buf,
                                           need + 1, &need, buf2, need2 + 1, &need2)
                         : PO_ENOMEM;
    }
    if (st == PO_EUNSUPPORTED) {
        fprintf(stderr, "porient %s: a camera has skew, which COLMAP's PINHOLE cannot hold "
                        "(--drop-skew sets it to zero)\n", cmd);
        rc = EX_DATAERR;
    } else if (st == PO_EINVAL) {
        fprintf(stderr, "porient %s: COLMAP needs the image sizes (--size W H)\n", cmd);
        rc = EX_DATAERR;
    } else if (st) {
        rc = pt_library_error(cmd, "colmap", st);
    } else {
        snprintf(path, sizeof path, "%s/cameras.txt", a->outdir);
        rc = write_listed(cmd, &out->written, path, buf, need);
        snprintf(path, sizeof path, "%s/images.txt", a->outdir);
        if (rc == EX_OK)
            rc = write_listed(cmd, &out->written, path, buf2, need2);
    }
    free(buf);
    free(buf2);
    return rc;
}

/* everything --json reports: the cameras, the files written and the text otherwise printed */
static void convert_json(const convert_args *a, const pt_camset *s, const convert_out *out)
{
    size_t k;
    printf("{\"from\": \"%s\", \"to\": \"%s\", \"n\": %lu, ", pt_formats[a->from],
           pt_formats[a->to], (unsigned long)s->n);
    pt_json_cameras(s, out->origin, out->yaxis);
    printf(", \"files\": [");
    for (k = 0; k < out->written.n; k++) {
        printf("%s", k ? ", " : "");
        pt_json_string(stdout, out->written.path[k] ? out->written.path[k] : "");
    }
    printf("], ");
    pt_json_notes();
    printf(", \"output\": ");
    if (out->text.n)
        pt_json_string(stdout, out->text.s);
    else
        printf("null");
    printf("}\n");
}

/* parse, read, convert and write, then report */
int pt_cmd_convert(int argc, char **argv)
{
    const char *cmd = "convert";
    convert_args a;
    convert_out out;
    pt_camset s;
    size_t k;
    int rc;
    if ((rc = convert_parse(cmd, argc, argv, &a)))
        return rc;
    if (a.from == PT_FMT_COLMAP || a.from == PT_FMT_OPENCV || a.from == PT_FMT_BUNDLER) {
        /* the importers of every lens model (cmd_import.c) */
        pt_import_opts o;
        o.origin = a.origin, o.yaxis = a.yaxis;
        o.width = a.width, o.height = a.height;
        o.grid_nx = a.grid_nx, o.grid_ny = a.grid_ny;
        memset(&s, 0, sizeof s);
        po_exchange_header_init(&s.h);
        strcpy(s.h.units, "unitless");
        rc = a.from == PT_FMT_COLMAP   ? pt_read_colmap_model(cmd, a.files, a.nfiles, &o, &s)
             : a.from == PT_FMT_OPENCV ? pt_read_opencv(cmd, a.files, a.nfiles, &o, &s)
                                       : pt_read_bundler(cmd, a.files, a.nfiles, &o, &s);
        if (rc)
            return pt_camset_free(&s), rc;
    } else if ((rc = pt_read_cameras(cmd, a.from, a.files, a.nfiles, a.offset_in, a.origin,
                                     a.yaxis, a.width, a.height, &s))) {
        return rc;
    }
    memset(&out, 0, sizeof out);
    out.origin = s.h.origin;
    out.yaxis = s.h.yaxis;
    switch (a.to) {
    case PT_FMT_PCAM:
        rc = to_pcam(cmd, &s, &out);
        break;
    case PT_FMT_VGG:
        rc = to_vgg(cmd, &a, &s, &out);
        break;
    case PT_FMT_PIX4D:
        rc = to_pix4d(cmd, &a, &s, &out);
        break;
    case PT_FMT_COLMAP:
        rc = to_colmap(cmd, &a, &s, &out);
        break;
    }
    if (rc == EX_OK && out.text.failed) {
        fprintf(stderr, "porient %s: out of memory\n", cmd);
        rc = EX_SOFTWARE;
    }
    if (rc == EX_OK && a.json)
        convert_json(&a, &s, &out);
    else if (rc == EX_OK && out.text.n)
        fwrite(out.text.s, 1, out.text.n, stdout);
    for (k = 0; k < out.written.n; k++)
        free(out.written.path[k]);
    free(out.text.s);
    pt_camset_free(&s);
    return rc;
}
