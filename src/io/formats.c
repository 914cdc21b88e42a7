/*
 * Importers and exporters of camera files in use (shared/FORMATS.md): VGG .P, Pix4D
 * pmatrix.txt and offset.xyz, COLMAP text cameras.txt / images.txt for pinhole cameras.
 * All strict, from memory, with the exchange reader's line and number scanner.
 */
#include <stdio.h>
#include <string.h>

#include "exchange_internal.h"
#include "internal.h"
#include "porient/exchange.h"
#include "porient/one_image.h"

/* n numbers from tokens t[0 … n) */
static po_status scan_numbers(const poi_tok *t, size_t n, double *v, size_t line,
                              po_parse_error *err)
{
    size_t i;
    for (i = 0; i < n; i++) {
        const char *why = poi_scan_double(&t[i], &v[i]);
        if (why)
            return poi_parse_fail(err, line, "value %lu: %s", (unsigned long)(i + 1), why);
    }
    return PO_OK;
}

static int next_tokens(poi_lines *L, poi_tok *tok, size_t *ntok, po_parse_error *err)
{
    const char *s;
    size_t n;
    for (;;) {
        int r = poi_lines_next(L, &s, &n, err);
        if (r <= 0)
            return r;
        *ntok = poi_split(s, n, tok, POI_MAXTOK);
        if (*ntok > 0)
            return 1;
    }
}

/* ---- VGG .P ------------------------------------------------------------------------- */

po_status po_vgg_read(const char *buf, size_t len, double P[12], po_parse_error *err)
{
    poi_lines L;
    poi_tok tok[POI_MAXTOK];
    double v[12];
    size_t ntok, row;
    int r, rk;
    po_status st;
    if ((!buf && len) || !P)
        return PO_EINVAL;
    poi_lines_init(&L, buf ? buf : "", len);
    for (row = 0; row < 3; row++) {
        if ((r = next_tokens(&L, tok, &ntok, err)) < 0)
            return PO_EPARSE;
        if (r == 0)
            return poi_parse_fail(err, L.lineno + 1, "VGG P: expected 3 rows, found %lu",
                                  (unsigned long)row);
        if (ntok != 4)
            return poi_parse_fail(err, L.lineno, "VGG P: expected 4 numbers, found %lu",
                                  (unsigned long)ntok);
        if ((st = scan_numbers(tok, 4, v + 4 * row, L.lineno, err)))
            return st;
    }
    if ((r = next_tokens(&L, tok, &ntok, err)) != 0)
        return r < 0 ? PO_EPARSE : poi_parse_fail(err, L.lineno, "VGG P: more than 3 rows");
    rk = poi_check_P(v);
    if (rk)
        return poi_parse_fail(err, L.lineno, rk == 1 ? "P: singular left 3×3"
                                                     : "P: rank-deficient");
    memcpy(P, v, sizeof v);
    return PO_OK;
}

/* the n numbers of v separated by single spaces, then a newline */
static void out_row(poi_out *o, const double *v, int n)
{
    char tmp[32];
    int j;
    for (j = 0; j < n; j++) {
        if (j)
            poi_out_str(o, " ");
        poi_out_mem(o, tmp, poi_format_double(v[j], tmp));
    }
    poi_out_str(o, "\n");
}

static void vgg_text(poi_out *o, const void *P)
{
    int i;
    for (i = 0; i < 3; i++)
        out_row(o, (const double *)P + 4 * i, 4);
}

po_status po_vgg_write(const double P[12], char *buf, size_t cap, size_t *needed)
{
    if (!P || !needed || (!buf && cap))
        return PO_EINVAL;
    if (!poi_finite(P, 12))
        return PO_ENONFINITE;
    if (poi_check_P(P))
        return PO_EDEGENERATE; /* po_vgg_read refuses it */
    return poi_out_text(buf, cap, needed, vgg_text, P);
}

/* ---- Pix4D ---------------------------------------------------------------------------- */

po_status po_pix4d_read_offset(const char *buf, size_t len, double offset[3],
                               po_parse_error *err)
{
    poi_lines L;
    poi_tok tok[POI_MAXTOK];
    double v[3];
    size_t ntok;
    int r;
    po_status st;
    if ((!buf && len) || !offset)
        return PO_EINVAL;
    poi_lines_init(&L, buf ? buf : "", len);
    if ((r = next_tokens(&L, tok, &ntok, err)) < 0)
        return PO_EPARSE;
    if (r == 0 || ntok != 3)
        return poi_parse_fail(err, r == 0 ? 1 : L.lineno, "offset.xyz: expected 'X Y Z'");
    if ((st = scan_numbers(tok, 3, v, L.lineno, err)))
        return st;
    if ((r = next_tokens(&L, tok, &ntok, err)) != 0)
        return r < 0 ? PO_EPARSE : poi_parse_fail(err, L.lineno, "offset.xyz: extra line");
    memcpy(offset, v, sizeof v);
    return PO_OK;
}

/* one pass over pmatrix.txt; cams NULL: count and check only */
static po_status pix4d_pass(const char *buf, size_t len, po_camera *cams, size_t *n,
                            po_parse_error *err)
{
    poi_lines L;
    poi_tok tok[POI_MAXTOK];
    size_t ntok, k;
    int r;
    po_status st;
    *n = 0;
    poi_lines_init(&L, buf ? buf : "", len);
    while ((r = next_tokens(&L, tok, &ntok, err)) == 1) {
        po_camera tmp, *c = cams ? &cams[*n] : &tmp;
        int rk;
        if (ntok != 13)
            return poi_parse_fail(err, L.lineno, "pmatrix: expected a name and 12 numbers, "
                                  "found %lu fields", (unsigned long)ntok);
        if (!poi_name_ok(tok[0].s, tok[0].n))
            return poi_parse_fail(err, L.lineno, "pmatrix: bad image name");
        po_camera_init(c);
        memcpy(c->name, tok[0].s, tok[0].n);
        c->name[tok[0].n] = '\0';
        if ((st = scan_numbers(tok + 1, 12, c->P, L.lineno, err)))
            return st;
        if ((rk = poi_check_P(c->P)))
            return poi_parse_fail(err, L.lineno, rk == 1 ? "P: singular left 3×3"
                                                         : "P: rank-deficient");
        if (cams)
            for (k = 0; k < *n; k++)
                if (strcmp(cams[k].name, c->name) == 0)
                    return poi_parse_fail(err, L.lineno, "duplicate image name '%s'",
                                          c->name);
        (*n)++;
    }
    return r < 0 ? PO_EPARSE : PO_OK;
}

/* the name of the next line of a checked pmatrix.txt */
static size_t pix4d_name(poi_lines *L, poi_tok *name)
{
    const char *s;
    size_t n;
    while (poi_lines_next(L, &s, &n, NULL) == 1)
        if (poi_split(s, n, name, 1) > 0)
            return L->lineno;
    return 0;
}

po_status po_pix4d_read_pmatrix(const char *buf, size_t len, po_camera *cams, size_t cap,
                                size_t *ncams, po_parse_error *err)
{
    size_t n;
    po_status st;
    if ((!buf && len) || !ncams)
        return PO_EINVAL;
    if ((st = pix4d_pass(buf, len, NULL, &n, err)))
        return st;
    *ncams = n;
    if (!cams)
        return PO_OK;
    if (n > cap)
        return PO_EWORKSPACE;
    if ((st = poi_names_unique(buf, len, pix4d_name, n, err)))
        return st; /* before anything is written */
    return pix4d_pass(buf, len, cams, &n, err);
}

struct cams_arg {
    size_t n;
    const po_camera *cams;
};

static void pmatrix_text(poi_out *o, const void *arg)
{
    const struct cams_arg *a = arg;
    size_t i;
    for (i = 0; i < a->n; i++) {
        poi_out_str(o, a->cams[i].name);
        poi_out_doubles(o, a->cams[i].P, 12);
        poi_out_str(o, "\n");
    }
}

po_status po_pix4d_write_pmatrix(size_t n, const po_camera *cams, char *buf, size_t cap,
                                 size_t *needed)
{
    struct cams_arg a;
    size_t i, k;
    if ((!cams && n) || !needed || (!buf && cap))
        return PO_EINVAL;
    for (i = 0; i < n; i++) {
        if (!poi_name_ok(cams[i].name, poi_name_len(cams[i].name)))
            return PO_EINVAL;
        for (k = 0; k < i; k++) /* po_pix4d_read_pmatrix refuses duplicate names */
            if (strcmp(cams[k].name, cams[i].name) == 0)
                return PO_EINVAL;
        if (!poi_finite(cams[i].P, 12))
            return PO_ENONFINITE;
        if (poi_check_P(cams[i].P))
            return PO_EDEGENERATE; /* the reader refuses it */
    }
    a.n = n;
    a.cams = cams;
    return poi_out_text(buf, cap, needed, pmatrix_text, &a);
}

static void offset_text(poi_out *o, const void *offset)
{
    out_row(o, offset, 3);
}

po_status po_pix4d_write_offset(const double offset[3], char *buf, size_t cap, size_t *needed)
{
    if (!offset || !needed || (!buf && cap))
        return PO_EINVAL;
    if (!poi_finite(offset, 3))
        return PO_ENONFINITE;
    return poi_out_text(buf, cap, needed, offset_text, offset);
}

/* ---- COLMAP --------------------------------------------------------------------------- */

/* Rotation of a unit quaternion q = (w, x, y, z), w first (COLMAP's text order) */
static void quat_to_R(const double q[4], double R[9])
{
    double w = q[0], x = q[1], y = q[2], z = q[3];
    R[0] = 1 - 2 * (y * y + z * z), R[1] = 2 * (x * y - w * z), R[2] = 2 * (x * z + w * y);
    R[3] = 2 * (x * y + w * z), R[4] = 1 - 2 * (x * x + z * z), R[5] = 2 * (y * z - w * x);
    R[6] = 2 * (x * z - w * y), R[7] = 2 * (y * z + w * x), R[8] = 1 - 2 * (x * x + y * y);
}

/* Quaternion (w first, w ≥ 0) of a proper rotation, Shepperd's method */
static void R_to_quat(const double R[9], double q[4])
{
    double tr = R[0] + R[4] + R[8], s;
    int i;
    if (tr > 0) {
        s = 2.0 * sqrt(1.0 + tr);
        q[0] = 0.25 * s, q[1] = (R[7] - R[5]) / s, q[2] = (R[2] - R[6]) / s,
        q[3] = (R[3] - R[1]) / s;
    } else if (R[0] > R[4] && R[0] > R[8]) {
        s = 2.0 * sqrt(1.0 + R[0] - R[4] - R[8]);
        q[0] = (R[7] - R[5]) / s, q[1] = 0.25 * s, q[2] = (R[1] + R[3]) / s,
        q[3] = (R[2] + R[6]) / s;
    } else if (R[4] > R[8]) {
        s = 2.0 * sqrt(1.0 + R[4] - R[0] - R[8]);
        q[0] = (R[2] - R[6]) / s, q[1] = (R[1] + R[3]) / s, q[2] = 0.25 * s,
        q[3] = (R[5] + R[7]) / s;
    } else {
        s = 2.0 * sqrt(1.0 + R[8] - R[0] - R[4]);
        q[0] = (R[3] - R[1]) / s, q[1] = (R[2] + R[6]) / s, q[2] = (R[5] + R[7]) / s,
        q[3] = 0.25 * s;
    }
    if (q[0] < 0)
        for (i = 0; i < 4; i++)
            q[i] = -q[i];
}

typedef struct colmap_cam {
    size_t id, width, height;
    double K[9];
} colmap_cam;

/* finds camera id in cameras.txt (rescanned each time: no storage, cameras.txt is short) */
static po_status colmap_camera(const char *buf, size_t len, size_t id, colmap_cam *out,
                               int *found, po_parse_error *err)
{
    poi_lines L;
    poi_tok tok[POI_MAXTOK];
    size_t ntok;
    int r;
    *found = 0;
    poi_lines_init(&L, buf ? buf : "", len);
    while ((r = next_tokens(&L, tok, &ntok, err)) == 1) {
        colmap_cam c;
        double v[4];
        const char *why;
        size_t np, k;
        int simple;
        if (ntok < 4)
            return poi_parse_fail(err, L.lineno, "cameras.txt: expected 'ID MODEL W H PARAMS'");
        if ((why = poi_scan_size(&tok[0], &c.id)) || (why = poi_scan_size(&tok[2], &c.width)) ||
            (why = poi_scan_size(&tok[3], &c.height)))
            return poi_parse_fail(err, L.lineno, "cameras.txt: %s", why);
        simple = poi_tok_is(&tok[1], "SIMPLE_PINHOLE");
        if (!simple && !poi_tok_is(&tok[1], "PINHOLE"))
            return poi_parse_fail(err, L.lineno, "cameras.txt: model not PINHOLE or "
                                  "SIMPLE_PINHOLE (distortion cannot be taken without loss)");
        np = simple ? 3 : 4;
        if (ntok != 4 + np)
            return poi_parse_fail(err, L.lineno, "cameras.txt: expected %lu parameters",
                                  (unsigned long)np);
        for (k = 0; k < np; k++)
            if ((why = poi_scan_double(&tok[4 + k], &v[k])))
                return poi_parse_fail(err, L.lineno, "cameras.txt: value %lu: %s",
                                      (unsigned long)(k + 5), why);
        memset(c.K, 0, sizeof c.K);
        c.K[0] = v[0];
        c.K[4] = simple ? v[0] : v[1];
        c.K[2] = simple ? v[1] : v[2];
        c.K[5] = simple ? v[2] : v[3];
        c.K[8] = 1.0;
        if (!(c.K[0] > 0.0) || !(c.K[4] > 0.0))
            return poi_parse_fail(err, L.lineno, "cameras.txt: focal length must be > 0");
        if (c.id == id && !*found) {
            *out = c;
            *found = 1;
        }
    }
    if (r < 0 && err) {
        char msg[sizeof err->message];
        memcpy(msg, err->message, sizeof msg);
        return poi_parse_fail(err, L.lineno, "cameras.txt: %.100s", msg);
    }
    return r < 0 ? PO_EPARSE : PO_OK;
}

static po_status colmap_pass(const char *cb, size_t cl, const char *ib, size_t il,
                             const double H[9], int need_size, int origin, int yaxis,
                             po_camera *cams, size_t *n, po_parse_error *err)
{
    poi_lines L;
    poi_tok tok[POI_MAXTOK];
    size_t ntok, k;
    const char *s;
    size_t sn;
    int r;
    po_status st;
    *n = 0;
    poi_lines_init(&L, ib ? ib : "", il);
    for (;;) {
        po_camera tmp, *c = cams ? &cams[*n] : &tmp;
        double v[7], qn, R[9], KRt[12], Hc[9];
        size_t id, camid, i, j;
        colmap_cam cc;
        int found;
        const char *why;
        /* image line: skip blank and comment lines before it */
        if ((r = next_tokens(&L, tok, &ntok, err)) < 0)
            return PO_EPARSE;
        if (r == 0)
            return PO_OK;
        if (ntok != 10)
            return poi_parse_fail(err, L.lineno, "images.txt: expected 'IMAGE_ID QW QX QY QZ "
                                  "TX TY TZ CAMERA_ID NAME' (10 fields, no blanks in NAME)");
        if ((why = poi_scan_size(&tok[0], &id)) || (why = poi_scan_size(&tok[8], &camid)))
            return poi_parse_fail(err, L.lineno, "images.txt: %s", why);
        if ((st = scan_numbers(tok + 1, 7, v, L.lineno, err)))
            return st;
        if (!poi_name_ok(tok[9].s, tok[9].n))
            return poi_parse_fail(err, L.lineno, "images.txt: bad image name");
        qn = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2] + v[3] * v[3]);
        if (!(fabs(qn - 1.0) < 1e-6))
            return poi_parse_fail(err, L.lineno, "images.txt: quaternion not of unit length");
        for (i = 0; i < 4; i++)
            v[i] /= qn;
        {
            size_t line = L.lineno;
            if ((st = colmap_camera(cb, cl, camid, &cc, &found, err)))
                return st;
            if (!found)
                return poi_parse_fail(err, line, "images.txt: camera %lu not in cameras.txt",
                                      (unsigned long)camid);
        }
        po_camera_init(c);
        memcpy(c->name, tok[9].s, tok[9].n);
        c->name[tok[9].n] = '\0';
        c->width = cc.width;
        c->height = cc.height;
        /* P_corner = K [R | t], world → camera; then into the caller's convention */
        quat_to_R(v, R);
        for (i = 0; i < 3; i++)
            for (j = 0; j < 4; j++)
                KRt[4 * i + j] = cc.K[3 * i + 0] * (j < 3 ? R[j] : v[4]) +
                                 cc.K[3 * i + 1] * (j < 3 ? R[3 + j] : v[5]) +
                                 cc.K[3 * i + 2] * (j < 3 ? R[6 + j] : v[6]);
        if (need_size) {
            if (po_convention_matrix(origin, yaxis, cc.width, cc.height, Hc))
                return poi_parse_fail(err, L.lineno, "images.txt: image size 0 with an "
                                      "image-centre origin");
        } else {
            memcpy(Hc, H, sizeof Hc);
        }
        poi_matmul(3, 3, 4, Hc, KRt, c->P);
        if (cams)
            for (k = 0; k < *n; k++)
                if (strcmp(cams[k].name, c->name) == 0)
                    return poi_parse_fail(err, L.lineno, "duplicate image name '%s'",
                                          c->name);
        (*n)++;
        /* the 2D points line follows (may be empty); a file may end without it */
        r = poi_lines_next(&L, &s, &sn, err);
        if (r < 0)
            return PO_EPARSE;
        if (r == 0)
            return PO_OK;
    }
}

/* the name of the next image of a checked images.txt (its 10th field; the line of 2D
 * points after it skipped) */
static size_t colmap_name(poi_lines *L, poi_tok *name)
{
    const char *s;
    size_t n, line;
    poi_tok tok[10];
    while (poi_lines_next(L, &s, &n, NULL) == 1)
        if (poi_split(s, n, tok, 10) == 10) {
            *name = tok[9];
            line = L->lineno;
            poi_lines_next(L, &s, &n, NULL);
            return line;
        }
    return 0;
}

po_status po_colmap_read(const char *cameras_txt, size_t cameras_len, const char *images_txt,
                         size_t images_len, int origin, int yaxis, po_camera *cams, size_t cap,
                         size_t *ncams, po_parse_error *err)
{
    double H[9];
    size_t n;
    po_status st;
    int need_size = origin == PO_ORIGIN_IMAGE_CENTRE;
    if ((!cameras_txt && cameras_len) || (!images_txt && images_len) || !ncams)
        return PO_EINVAL;
    if (po_convention_matrix(origin, yaxis, 1, 1, H))
        return PO_EINVAL;
    if ((st = colmap_pass(cameras_txt, cameras_len, images_txt, images_len, H, need_size,
                          origin, yaxis, NULL, &n, err)))
        return st;
    *ncams = n;
    if (!cams)
        return PO_OK;
    if (n > cap)
        return PO_EWORKSPACE;
    if ((st = poi_names_unique(images_txt, images_len, colmap_name, n, err)))
        return st; /* before anything is written */
    return colmap_pass(cameras_txt, cameras_len, images_txt, images_len, H, need_size, origin,
                       yaxis, cams, &n, err);
}

/* the text of both files into oc, oi (which may only count); an invalid camera stops it */
static po_status colmap_text(size_t n, const po_camera *cams, int origin, int yaxis,
                             unsigned flags, poi_out *oc, poi_out *oi)
{
    size_t i, k;
    poi_out_str(oc, "# Camera list with one line of data per camera:\n"
                    "#   CAMERA_ID, MODEL, WIDTH, HEIGHT, PARAMS[]\n");
    poi_out_str(oi, "# Image list with two lines of data per image:\n"
                    "#   IMAGE_ID, QW, QX, QY, QZ, TX, TY, TZ, CAMERA_ID, NAME\n"
                    "#   POINTS2D[] as (X, Y, POINT3D_ID)\n");
    for (i = 0; i < n; i++) {
        const po_camera *c = &cams[i];
        double Hin[9], Hi[9], Pc[12], K[9], R[9], X0[3], t[3], q[4], par[4];
        po_status st;
        int j;
        if (!poi_name_ok(c->name, poi_name_len(c->name)) || c->width == 0 || c->height == 0)
            return PO_EINVAL;
        for (k = 0; k < i; k++) /* po_colmap_read refuses duplicate names */
            if (strcmp(cams[k].name, c->name) == 0)
                return PO_EINVAL;
        if (!poi_finite(c->P, 12))
            return PO_ENONFINITE;
        if (po_convention_matrix(origin, yaxis, c->width, c->height, Hin))
            return PO_EINVAL;
        /* back to COLMAP's corner origin, y down: P_corner = H⁻¹ P (H is affine) */
        poi_adj3(Hin, Hi);
        for (j = 0; j < 9; j++)
            Hi[j] /= poi_det3(Hin);
        poi_matmul(3, 3, 4, Hi, c->P, Pc);
        if ((st = po_decompose_krx(Pc, K, R, X0)))
            return st;
        if (K[1] != 0.0 && !(flags & PO_COLMAP_DROP_SKEW) &&
            fabs(K[1]) > POI_TOL_SINGULAR * K[0])
            return PO_EUNSUPPORTED;
        for (j = 0; j < 3; j++) /* t = −R X0 */
            t[j] = -(R[3 * j] * X0[0] + R[3 * j + 1] * X0[1] + R[3 * j + 2] * X0[2]);
        R_to_quat(R, q);
        poi_out_size(oc, i + 1);
        if (K[0] == K[4]) {
            par[0] = K[0], par[1] = K[2], par[2] = K[5];
            poi_out_str(oc, " SIMPLE_PINHOLE ");
        } else {
            par[0] = K[0], par[1] = K[4], par[2] = K[2], par[3] = K[5];
            poi_out_str(oc, " PINHOLE ");
        }
        poi_out_size(oc, c->width);
        poi_out_str(oc, " ");
        poi_out_size(oc, c->height);
        poi_out_doubles(oc, par, K[0] == K[4] ? 3 : 4);
        poi_out_str(oc, "\n");
        poi_out_size(oi, i + 1);
        poi_out_doubles(oi, q, 4);
        poi_out_doubles(oi, t, 3);
        poi_out_str(oi, " ");
        poi_out_size(oi, i + 1);
        poi_out_str(oi, " ");
        poi_out_str(oi, c->name);
        poi_out_str(oi, "\n\n");
    }
    return PO_OK;
}

po_status po_colmap_write(size_t n, const po_camera *cams, int origin, int yaxis,
                          unsigned flags, char *cameras_buf, size_t cameras_cap,
                          size_t *cameras_needed, char *images_buf, size_t images_cap,
                          size_t *images_needed)
{
    poi_out oc, oi;
    po_status s1, s2;
    double H[9];
    if ((!cams && n) || !cameras_needed || !images_needed || (!cameras_buf && cameras_cap) ||
        (!images_buf && images_cap) || (flags & ~PO_COLMAP_DROP_SKEW) ||
        po_convention_matrix(origin, yaxis, 1, 1, H))
        return PO_EINVAL;
    /* every camera checked (counting only) before a byte is written */
    poi_out_init(&oc, NULL, 0);
    poi_out_init(&oi, NULL, 0);
    if ((s1 = colmap_text(n, cams, origin, yaxis, flags, &oc, &oi)))
        return s1;
    if (oc.len >= cameras_cap || oi.len >= images_cap) { /* neither buffer is written */
        poi_out_finish(&oc, cameras_needed);
        poi_out_finish(&oi, images_needed);
        return PO_EWORKSPACE;
    }
    poi_out_init(&oc, cameras_buf, cameras_cap);
    poi_out_init(&oi, images_buf, images_cap);
    colmap_text(n, cams, origin, yaxis, flags, &oc, &oi);
    s1 = poi_out_finish(&oc, cameras_needed);
    s2 = poi_out_finish(&oi, images_needed);
    return s1 ? s1 : s2;
}
