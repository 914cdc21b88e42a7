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

int pt_cmd_convert(int argc, char **argv)
{
    const char *cmd = "convert", *offset_in = NULL, *offset_out = NULL, *outdir = NULL;
    char *v[2], *files[PT_MAXPOS], path[4096];
    int i, err = 0, from = -1, to = -1, nfiles = 0, origin = -1, yaxis = -1, drop_skew = 0;
    int json = 0, out_origin, out_yaxis, rc;
    size_t width = 0, height = 0, k, need, need2;
    pt_camset s;
    char *buf = NULL, *buf2 = NULL;
    text_buf out;
    file_list written;
    po_status st;
    for (i = 1; i < argc; i++) {
        if (pt_opt(argc, argv, &i, "--from", 1, v, &err)) {
            if (!err && (from = pt_word(v[0], pt_formats)) < 0)
                return pt_usage_error(cmd, "unknown format '%s'", v[0]);
        } else if (pt_opt(argc, argv, &i, "--to", 1, v, &err)) {
            if (!err && (to = pt_word(v[0], pt_formats)) < 0)
                return pt_usage_error(cmd, "unknown format '%s'", v[0]);
        } else if (pt_opt(argc, argv, &i, "--offset", 1, v, &err)) {
            offset_in = v[0];
        } else if (pt_opt(argc, argv, &i, "--offset-out", 1, v, &err)) {
            offset_out = v[0];
        } else if (pt_opt(argc, argv, &i, "--output-dir", 1, v, &err)) {
            outdir = v[0];
        } else if (pt_opt(argc, argv, &i, "--origin", 1, v, &err)) {
            if (!err && (origin = pt_word(v[0], pt_origins)) < 0)
                return pt_usage_error(cmd, "unknown --origin '%s'", v[0]);
        } else if (pt_opt(argc, argv, &i, "--yaxis", 1, v, &err)) {
            if (!err && (yaxis = pt_word(v[0], pt_yaxes)) < 0)
                return pt_usage_error(cmd, "unknown --yaxis '%s'", v[0]);
        } else if (pt_opt(argc, argv, &i, "--size", 2, v, &err)) {
            if (!err && (rc = pt_parse_size(cmd, v, &width, &height)))
                return rc;
        } else if (strcmp(argv[i], "--drop-skew") == 0) {
            drop_skew = 1;
        } else if ((rc = pt_files_arg(cmd, argv[i], &json, files, &nfiles))) {
            return rc;
        }
        if (err)
            return pt_usage_error(cmd, "option '%s' needs a value", argv[i]);
    }
    if (from < 0 || to < 0)
        return pt_usage_error(cmd, "--from and --to are required%s", "");
    if ((rc = pt_read_cameras(cmd, from, files, nfiles, offset_in, origin, yaxis, width, height,
                              &s)))
        return rc;
    rc = EX_OK;
    memset(&out, 0, sizeof out);
    memset(&written, 0, sizeof written);
    out_origin = s.h.origin;
    out_yaxis = s.h.yaxis;
    switch (to) {
    case PT_FMT_PCAM:
        rc = pt_exchange_text(cmd, &s.h, s.n, s.cams, 0, &buf, &need);
        if (rc == EX_OK)
            text_add(&out, buf, need);
        break;
    case PT_FMT_VGG:
        pt_drop_offset(cmd, &s, "vgg");
        if (s.n != 1 && !outdir) {
            rc = pt_usage_error(cmd, "vgg output of several images needs --output-dir%s", "");
            break;
        }
        for (k = 0; k < s.n && rc == EX_OK; k++) {
            char one[512];
            if ((st = po_vgg_write(s.cams[k].P, one, sizeof one, &need))) {
                rc = pt_library_error(cmd, s.cams[k].name, st);
            } else if (outdir) {
                snprintf(path, sizeof path, "%s/%s.P", outdir, s.cams[k].name);
                rc = write_listed(cmd, &written, path, one, need);
            } else {
                text_add(&out, one, need);
            }
        }
        break;
    case PT_FMT_PIX4D:
        for (k = 0; k < s.n && rc == EX_OK; k++)
            if ((st = pt_reconvention(&s.cams[k], s.h.origin, s.h.yaxis, PO_ORIGIN_CORNER,
                                      PO_YAXIS_DOWN)))
                rc = pt_library_error(cmd, s.cams[k].name, st);
        if (rc)
            break;
        out_origin = PO_ORIGIN_CORNER;
        out_yaxis = PO_YAXIS_DOWN;
        if (s.h.has_offset && !offset_out) {
            pt_drop_offset(cmd, &s, "pmatrix.txt without --offset-out");
        } else if (s.h.has_offset) {
            char ob[128];
            if ((st = po_pix4d_write_offset(s.h.offset, ob, sizeof ob, &need)) ||
                (rc = write_listed(cmd, &written, offset_out, ob, need)))
                rc = rc ? rc : pt_library_error(cmd, "offset", st);
            if (rc)
                break;
        }
        st = po_pix4d_write_pmatrix(s.n, s.cams, NULL, 0, &need);
        if (st == PO_EWORKSPACE && (buf = malloc(need + 1)) != NULL)
            st = po_pix4d_write_pmatrix(s.n, s.cams, buf, need + 1, &need);
        if (st)
            rc = pt_library_error(cmd, "pmatrix", st);
        else
            text_add(&out, buf, need);
        break;
    case PT_FMT_COLMAP: {
        unsigned fl = drop_skew ? PO_COLMAP_DROP_SKEW : 0u;
        if (!outdir) {
            rc = pt_usage_error(cmd, "colmap output needs --output-dir%s", "");
            break;
        }
        pt_drop_offset(cmd, &s, "colmap");
        st = po_colmap_write(s.n, s.cams, s.h.origin, s.h.yaxis, fl, NULL, 0, &need, NULL, 0,
                             &need2);
        if (st == PO_EWORKSPACE) {
            buf = malloc(need + 1);
            buf2 = malloc(need2 + 1);
            st = buf && buf2 ? po_colmap_write(s.n, s.cams, s.h.origin, s.h.yaxis, fl, buf,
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
            snprintf(path, sizeof path, "%s/cameras.txt", outdir);
            rc = write_listed(cmd, &written, path, buf, need);
            snprintf(path, sizeof path, "%s/images.txt", outdir);
            if (rc == EX_OK)
                rc = write_listed(cmd, &written, path, buf2, need2);
        }
        break;
    }
    }
    if (rc == EX_OK && out.failed) {
        fprintf(stderr, "porient %s: out of memory\n", cmd);
        rc = EX_SOFTWARE;
    }
    if (rc == EX_OK && json) {
        printf("{\"from\": \"%s\", \"to\": \"%s\", \"n\": %lu, ", pt_formats[from], pt_formats[to],
               (unsigned long)s.n);
        pt_json_cameras(&s, out_origin, out_yaxis);
        printf(", \"files\": [");
        for (k = 0; k < written.n; k++) {
            printf("%s", k ? ", " : "");
            pt_json_string(stdout, written.path[k] ? written.path[k] : "");
        }
        printf("], \"output\": ");
        if (out.n)
            pt_json_string(stdout, out.s);
        else
            printf("null");
        printf("}\n");
    } else if (rc == EX_OK && out.n) {
        fwrite(out.s, 1, out.n, stdout);
    }
    for (k = 0; k < written.n; k++)
        free(written.path[k]);
    free(out.s);
    free(buf);
    free(buf2);
    pt_camset_free(&s);
    return rc;
}
