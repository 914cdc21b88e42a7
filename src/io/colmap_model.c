/*
 * COLMAP sparse models, binary and text, with every camera model (include/porient/colmap.h).
 * The file layouts are those of COLMAP's src/colmap/scene/reconstruction_io.cc as
 * docs/camera-files.md summarises them; each reader makes two passes, one to count and
 * check the sizes (so that a count the data cannot hold allocates nothing), one to fill.
 */
#include <limits.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "exchange_internal.h"
#include "internal.h"
#include "longtext.h"
#include "porient/colmap.h"
#include "porient/distortion.h"

/* COLMAP's camera models by id: name, parameter count, 1 if fx fy (else f), porient's
 * lens model (−1: none covers it) */
static const struct {
    const char *name;
    int np, two_f, lens;
} models[] = {
    {"SIMPLE_PINHOLE", 3, 0, PO_DIST_NONE},
    {"PINHOLE", 4, 1, PO_DIST_NONE},
    {"SIMPLE_RADIAL", 4, 0, PO_DIST_COLMAP_SIMPLE_RADIAL},
    {"RADIAL", 5, 0, PO_DIST_COLMAP_RADIAL},
    {"OPENCV", 8, 1, PO_DIST_COLMAP_OPENCV},
    {"OPENCV_FISHEYE", 8, 1, -1},
    {"FULL_OPENCV", 12, 1, PO_DIST_COLMAP_FULL_OPENCV},
    {"FOV", 5, 1, -1},
    {"SIMPLE_RADIAL_FISHEYE", 4, 0, -1},
    {"RADIAL_FISHEYE", 5, 0, -1},
    {"THIN_PRISM_FISHEYE", 12, 1, -1},
    {"RAD_TAN_THIN_PRISM_FISHEYE", 16, 1, -1},
    {"SIMPLE_DIVISION", 4, 0, -1},
    {"DIVISION", 5, 1, -1},
    {"SIMPLE_FISHEYE", 3, 0, -1},
    {"FISHEYE", 4, 1, -1},
    {"EUCM", 6, 1, -1},
    {"EQUIRECTANGULAR", 2, -1, -1}, /* no focal length: K stays zero */
};
#define NMODELS ((int)(sizeof models / sizeof models[0]))

#define fail poi_parse_fail

/* K and the lens of a camera whose model_id, nparams and params are set; PO_EUNSUPPORTED
 * for a model porient has no lens for unless kept */
static po_status camera_finish(po_colmap_camera *c, unsigned flags, size_t line,
                               const char *file, po_parse_error *err)
{
    const double *p = c->params;
    int m = c->model_id, lens = models[m].lens, i, nf;
    memset(c->K, 0, sizeof c->K);
    if (models[m].two_f >= 0) {
        nf = models[m].two_f ? 4 : 3;
        c->K[0] = p[0];
        c->K[4] = models[m].two_f ? p[1] : p[0];
        c->K[2] = p[nf - 2];
        c->K[5] = p[nf - 1];
        c->K[8] = 1.0;
    } else {
        nf = 0;
    }
    po_distortion_init(&c->dist, PO_DIST_NONE);
    if (lens < 0) {
        if (!(flags & PO_COLMAP_KEEP_UNSUPPORTED)) {
            fail(err, line, "%s: camera %lu: model %s has no porient lens model", file,
                 (unsigned long)c->camera_id, models[m].name);
            return PO_EUNSUPPORTED;
        }
        c->dist_ok = 0;
        return PO_OK;
    }
    c->dist_ok = 1;
    po_distortion_init(&c->dist, lens);
    c->dist.fx = c->K[0], c->dist.fy = c->K[4], c->dist.cx = c->K[2], c->dist.cy = c->K[5];
    for (i = 0; i < po_distortion_nparams(lens); i++)
        c->dist.p[i] = p[nf + i];
    if (!(c->K[0] > 0.0) || !(c->K[4] > 0.0))
        return fail(err, line, "%s: camera %lu: focal length not > 0", file,
                    (unsigned long)c->camera_id);
    return PO_OK;
}

/* ---- the checks common to both forms, on the filled model -------------------------- */

typedef struct id_index {
    size_t id, index;
} id_index;

static int cmp_id(const void *a, const void *b)
{
    size_t x = ((const id_index *)a)->id, y = ((const id_index *)b)->id;
    return x < y ? -1 : x > y;
}

/* the ids sorted (NULL on no memory); *dup the first repeated id, if any (else 0 ok) */
static id_index *sorted_ids(size_t n, const void *base, size_t stride, size_t offset,
                            int *dup, size_t *dup_id)
{
    id_index *s = poi_malloc((n ? n : 1) * sizeof *s);
    size_t i;
    *dup = 0;
    if (!s)
        return NULL;
    for (i = 0; i < n; i++) {
        memcpy(&s[i].id, (const char *)base + i * stride + offset, sizeof(size_t));
        s[i].index = i;
    }
    qsort(s, n, sizeof *s, cmp_id);
    for (i = 1; i < n; i++)
        if (s[i].id == s[i - 1].id) {
            *dup = 1, *dup_id = s[i].id;
            break;
        }
    return s;
}

static const id_index *find_id(const id_index *s, size_t n, size_t id)
{
    id_index key;
    key.id = id;
    return bsearch(&key, s, n, sizeof *s, cmp_id);
}

static po_status check_model(const po_colmap_model *m, int have_points, po_parse_error *err)
{
    id_index *cams, *imgs = NULL, *pts = NULL;
    size_t i, dup_id = 0;
    int dup;
    po_status st = PO_OK;
    cams = sorted_ids(m->ncameras, m->cameras, sizeof *m->cameras,
                      offsetof(po_colmap_camera, camera_id), &dup, &dup_id);
    if (!cams)
        return PO_ENOMEM;
    if (dup) {
        st = fail(err, 0, "cameras: camera id %lu twice", (unsigned long)dup_id);
        goto out;
    }
    if (!(imgs = sorted_ids(m->nimages, m->images, sizeof *m->images,
                            offsetof(po_colmap_image, image_id), &dup, &dup_id))) {
        st = PO_ENOMEM;
        goto out;
    }
    if (dup) {
        st = fail(err, 0, "images: image id %lu twice", (unsigned long)dup_id);
        goto out;
    }
    for (i = 0; i < m->nimages; i++)
        if (!find_id(cams, m->ncameras, m->images[i].camera_id)) {
            st = fail(err, 0, "images: image %lu: camera %lu not in cameras",
                      (unsigned long)m->images[i].image_id,
                      (unsigned long)m->images[i].camera_id);
            goto out;
        }
    if (!(pts = sorted_ids(m->npoints3d, m->points3d, sizeof *m->points3d,
                           offsetof(po_colmap_point3d, point3d_id), &dup, &dup_id))) {
        st = PO_ENOMEM;
        goto out;
    }
    if (dup) {
        st = fail(err, 0, "points3D: point id %lu twice", (unsigned long)dup_id);
        goto out;
    }
    for (i = 0; have_points && i < m->npoints2d; i++) {
        size_t id = m->points2d[i].point3d_id;
        if (id != PO_COLMAP_NO_POINT && !find_id(pts, m->npoints3d, id)) {
            st = fail(err, 0, "images: a 2D point refers to 3D point %lu, not in points3D",
                      (unsigned long)id);
            goto out;
        }
    }
    for (i = 0; i < m->ntracks; i++) {
        const id_index *im = find_id(imgs, m->nimages, m->tracks[i].image_id);
        if (!im || m->tracks[i].point2d_idx >= m->images[im->index].npoints2d) {
            st = fail(err, 0, "points3D: a track refers to image %lu point %lu, not in images",
                      (unsigned long)m->tracks[i].image_id,
                      (unsigned long)m->tracks[i].point2d_idx);
            goto out;
        }
    }
out:
    poi_free(cams);
    poi_free(imgs);
    poi_free(pts);
    return st;
}

void po_colmap_model_free(po_colmap_model *m)
{
    if (!m)
        return;
    poi_free(m->cameras);
    poi_free(m->images);
    poi_free(m->points2d);
    poi_free(m->points3d);
    poi_free(m->tracks);
    poi_free(m);
}

/* the arrays of a model whose counts are set; PO_ENOMEM with everything freed */
static po_status model_alloc(po_colmap_model *m)
{
    m->cameras = poi_malloc((m->ncameras ? m->ncameras : 1) * sizeof *m->cameras);
    m->images = poi_malloc((m->nimages ? m->nimages : 1) * sizeof *m->images);
    m->points2d = poi_malloc((m->npoints2d ? m->npoints2d : 1) * sizeof *m->points2d);
    m->points3d = poi_malloc((m->npoints3d ? m->npoints3d : 1) * sizeof *m->points3d);
    m->tracks = poi_malloc((m->ntracks ? m->ntracks : 1) * sizeof *m->tracks);
    if (!m->cameras || !m->images || !m->points2d || !m->points3d || !m->tracks) {
        poi_free(m->cameras);
        poi_free(m->images);
        poi_free(m->points2d);
        poi_free(m->points3d);
        poi_free(m->tracks);
        return PO_ENOMEM;
    }
    return PO_OK;
}

/* ---- binary --------------------------------------------------------------------------- */

typedef struct bin {
    const unsigned char *b;
    size_t len, pos;
    const char *file;
    int bad; /* 1: truncated (at pos), 2: a value out of range, 3: NaN/Inf */
} bin;

static int need(bin *r, size_t n)
{
    if (r->bad)
        return 0;
    if (r->len - r->pos < n) {
        r->bad = 1;
        return 0;
    }
    return 1;
}

static uint64_t get_u(bin *r, int bytes)
{
    uint64_t v = 0;
    int i;
    if (!need(r, (size_t)bytes))
        return 0;
    for (i = bytes - 1; i >= 0; i--)
        v = (v << 8) | r->b[r->pos + (size_t)i];
    r->pos += (size_t)bytes;
    return v;
}

static size_t get_size(bin *r, int bytes)
{
    uint64_t v = get_u(r, bytes);
    if (v > (uint64_t)SIZE_MAX) {
        if (!r->bad)
            r->bad = 2;
        return 0;
    }
    return (size_t)v;
}

static double get_f(bin *r)
{
    uint64_t u = get_u(r, 8);
    double v;
    memcpy(&v, &u, sizeof v); /* IEEE 754 binary64, as COLMAP writes it */
    if (!r->bad && !isfinite(v))
        r->bad = 3;
    return v;
}

static po_status bin_fail(const bin *r, po_parse_error *err)
{
    if (r->bad == 2) {
        fail(err, 0, "%s: an id at byte %lu exceeds size_t", r->file, (unsigned long)r->pos);
        return PO_EUNSUPPORTED;
    }
    return fail(err, 0, r->bad == 3 ? "%s: NaN or Inf before byte %lu"
                                    : "%s: truncated at byte %lu",
                r->file, (unsigned long)r->pos);
}

/* a count whose records of at least rec bytes must fit in what is left */
static size_t get_count(bin *r, size_t rec)
{
    size_t n = get_size(r, 8);
    if (!r->bad && n > (r->len - r->pos) / rec)
        r->bad = 1, r->pos = r->len;
    return n;
}

static po_status bin_cameras(bin *r, po_colmap_model *m, int fill, unsigned flags,
                             po_parse_error *err)
{
    size_t n = get_count(r, 24), i;
    po_status st;
    for (i = 0; i < n && !r->bad; i++) {
        po_colmap_camera c;
        uint64_t mid;
        int k;
        memset(&c, 0, sizeof c);
        c.camera_id = get_size(r, 4);
        mid = get_u(r, 4);
        c.width = get_size(r, 8);
        c.height = get_size(r, 8);
        if (r->bad)
            break;
        if (mid >= (uint64_t)NMODELS) /* int32 −1 reads as 2³² − 1 */
            return fail(err, 0, "%s: camera %lu: unknown model id %ld at byte %lu", r->file,
                        (unsigned long)c.camera_id, (long)(int32_t)(uint32_t)mid,
                        (unsigned long)(r->pos - 20));
        c.model_id = (int)mid;
        c.nparams = (size_t)models[mid].np;
        for (k = 0; k < models[mid].np; k++)
            c.params[k] = get_f(r);
        if (r->bad)
            break;
        if ((st = camera_finish(&c, flags, 0, r->file, err)))
            return st;
        if (fill)
            m->cameras[i] = c;
    }
    if (r->bad)
        return bin_fail(r, err);
    m->ncameras = n;
    return PO_OK;
}

static po_status bin_images(bin *r, po_colmap_model *m, int fill, po_parse_error *err)
{
    size_t n = get_count(r, 4 + 7 * 8 + 4 + 1 + 8), i, np = 0;
    for (i = 0; i < n && !r->bad; i++) {
        po_colmap_image im;
        size_t k, len, j;
        const unsigned char *name;
        memset(&im, 0, sizeof im);
        im.image_id = get_size(r, 4);
        for (k = 0; k < 4; k++)
            im.q[k] = get_f(r);
        for (k = 0; k < 3; k++)
            im.t[k] = get_f(r);
        im.camera_id = get_size(r, 4);
        if (r->bad)
            break;
        name = r->b + r->pos;
        for (len = 0; r->pos + len < r->len && name[len]; len++)
            if (len + 1 >= PO_NAME_MAX)
                return fail(err, 0, "%s: image %lu: name of %d bytes or more", r->file,
                            (unsigned long)im.image_id, PO_NAME_MAX);
        if (r->pos + len == r->len) {
            r->bad = 1, r->pos = r->len;
            break;
        }
        if (len == 0)
            return fail(err, 0, "%s: image %lu: empty name", r->file,
                        (unsigned long)im.image_id);
        memcpy(im.name, name, len);
        r->pos += len + 1;
        im.npoints2d = get_count(r, 24);
        im.first_point2d = np;
        for (j = 0; j < im.npoints2d && !r->bad; j++) {
            po_colmap_point2d p;
            uint64_t id;
            p.xy[0] = get_f(r);
            p.xy[1] = get_f(r);
            id = get_u(r, 8);
            p.point3d_id = id == UINT64_MAX ? PO_COLMAP_NO_POINT : (size_t)id;
            if (id != UINT64_MAX && (id > (uint64_t)SIZE_MAX || (size_t)id == PO_COLMAP_NO_POINT))
                r->bad = r->bad ? r->bad : 2;
            if (fill && !r->bad)
                m->points2d[np + j] = p;
        }
        np += im.npoints2d;
        if (fill && !r->bad)
            m->images[i] = im;
    }
    if (r->bad)
        return bin_fail(r, err);
    m->nimages = n;
    m->npoints2d = np;
    return PO_OK;
}

static po_status bin_points(bin *r, po_colmap_model *m, int fill, po_parse_error *err)
{
    size_t n = get_count(r, 8 + 24 + 3 + 8 + 8), i, nt = 0;
    for (i = 0; i < n && !r->bad; i++) {
        po_colmap_point3d p;
        size_t k;
        p.point3d_id = get_size(r, 8);
        for (k = 0; k < 3; k++)
            p.X[k] = get_f(r);
        for (k = 0; k < 3; k++)
            p.rgb[k] = (unsigned char)get_u(r, 1);
        p.error = get_f(r);
        p.track_length = get_count(r, 8);
        p.first_track = nt;
        for (k = 0; k < p.track_length && !r->bad; k++) {
            po_colmap_track t;
            t.image_id = get_size(r, 4);
            t.point2d_idx = get_size(r, 4);
            if (fill && !r->bad)
                m->tracks[nt + k] = t;
        }
        nt += p.track_length;
        if (fill && !r->bad)
            m->points3d[i] = p;
    }
    if (r->bad)
        return bin_fail(r, err);
    m->npoints3d = n;
    m->ntracks = nt;
    return PO_OK;
}

static po_status bin_pass(const unsigned char *cb, size_t cl, const unsigned char *ib,
                          size_t il, const unsigned char *pb, size_t pl, unsigned flags,
                          po_colmap_model *m, int fill, po_parse_error *err)
{
    bin r;
    po_status st;
    memset(&r, 0, sizeof r);
    r.b = cb, r.len = cl, r.file = "cameras.bin";
    if ((st = bin_cameras(&r, m, fill, flags, err)))
        return st;
    if (r.pos != r.len)
        return fail(err, 0, "cameras.bin: %lu bytes after the last camera",
                    (unsigned long)(r.len - r.pos));
    memset(&r, 0, sizeof r);
    r.b = ib, r.len = il, r.file = "images.bin";
    if ((st = bin_images(&r, m, fill, err)))
        return st;
    if (r.pos != r.len)
        return fail(err, 0, "images.bin: %lu bytes after the last image",
                    (unsigned long)(r.len - r.pos));
    m->npoints3d = m->ntracks = 0;
    if (!pb)
        return PO_OK;
    memset(&r, 0, sizeof r);
    r.b = pb, r.len = pl, r.file = "points3D.bin";
    if ((st = bin_points(&r, m, fill, err)))
        return st;
    if (r.pos != r.len)
        return fail(err, 0, "points3D.bin: %lu bytes after the last point",
                    (unsigned long)(r.len - r.pos));
    return PO_OK;
}

/* ---- text ----------------------------------------------------------------------------- */

static po_status txt_cameras(poi_txt *t, po_colmap_model *m, int fill, unsigned flags,
                             po_parse_error *err)
{
    size_t n = 0;
    int r;
    po_status st;
    while ((r = poi_txt_record(t)) == 1) {
        po_colmap_camera c;
        poi_tok k;
        int mid, i;
        memset(&c, 0, sizeof c);
        if ((st = poi_txt_int(t, &c.camera_id, 0, err)))
            return st;
        if (!poi_txt_tok(t, &k))
            return fail(err, t->line, "%s: model missing", t->file);
        for (mid = 0; mid < NMODELS; mid++)
            if (poi_tok_is(&k, models[mid].name))
                break;
        if (mid == NMODELS)
            return fail(err, t->line, "%s: unknown model '%.*s'", t->file, (int)k.n, k.s);
        c.model_id = mid;
        c.nparams = (size_t)models[mid].np;
        if ((st = poi_txt_int(t, &c.width, 0, err)) || (st = poi_txt_int(t, &c.height, 0, err)))
            return st;
        if (poi_txt_ntok(t) != 4 + c.nparams)
            return fail(err, t->line, "%s: %s has %d parameters", t->file, models[mid].name,
                        models[mid].np);
        for (i = 0; i < models[mid].np; i++)
            if ((st = poi_txt_double(t, &c.params[i], err)))
                return st;
        if ((st = camera_finish(&c, flags, t->line, t->file, err)))
            return st;
        if (fill)
            m->cameras[n] = c;
        n++;
    }
    if (r < 0)
        return poi_txt_bad(t, err);
    m->ncameras = n;
    return PO_OK;
}

static po_status txt_images(poi_txt *t, po_colmap_model *m, int fill, po_parse_error *err)
{
    size_t n = 0, np = 0;
    int r;
    po_status st;
    while ((r = poi_txt_record(t)) == 1) {
        po_colmap_image im;
        poi_tok k;
        size_t i, ntok;
        memset(&im, 0, sizeof im);
        if (poi_txt_ntok(t) != 10)
            return fail(err, t->line, "%s: expected 'IMAGE_ID QW QX QY QZ TX TY TZ CAMERA_ID "
                        "NAME' (10 fields)", t->file);
        if ((st = poi_txt_int(t, &im.image_id, 0, err)))
            return st;
        for (i = 0; i < 7; i++)
            if ((st = poi_txt_double(t, i < 4 ? &im.q[i] : &im.t[i - 4], err)))
                return st;
        if ((st = poi_txt_int(t, &im.camera_id, 0, err)))
            return st;
        poi_txt_tok(t, &k);
        if (k.n >= PO_NAME_MAX)
            return fail(err, t->line, "%s: name of %d bytes or more", t->file, PO_NAME_MAX);
        memcpy(im.name, k.s, k.n);
        /* the 2D points line, which may be empty but must be there */
        if ((r = poi_txt_line(t)) < 0)
            return poi_txt_bad(t, err);
        if (r == 0)
            return fail(err, t->line + 1, "%s: image %lu: the 2D points line is missing",
                        t->file, (unsigned long)im.image_id);
        ntok = poi_txt_ntok(t);
        if (ntok % 3)
            return fail(err, t->line, "%s: 2D points come as X Y POINT3D_ID triples", t->file);
        im.first_point2d = np;
        im.npoints2d = ntok / 3;
        for (i = 0; i < im.npoints2d; i++) {
            po_colmap_point2d p;
            if ((st = poi_txt_double(t, &p.xy[0], err)) ||
                (st = poi_txt_double(t, &p.xy[1], err)) ||
                (st = poi_txt_int(t, &p.point3d_id, 1, err)))
                return st;
            if (fill)
                m->points2d[np + i] = p;
        }
        np += im.npoints2d;
        if (fill)
            m->images[n] = im;
        n++;
    }
    if (r < 0)
        return poi_txt_bad(t, err);
    m->nimages = n;
    m->npoints2d = np;
    return PO_OK;
}

static po_status txt_points(poi_txt *t, po_colmap_model *m, int fill, po_parse_error *err)
{
    size_t n = 0, nt = 0;
    int r;
    po_status st;
    while ((r = poi_txt_record(t)) == 1) {
        po_colmap_point3d p;
        size_t i, ntok = poi_txt_ntok(t), rgb;
        if (ntok < 8 || (ntok - 8) % 2)
            return fail(err, t->line, "%s: expected 'POINT3D_ID X Y Z R G B ERROR' and "
                        "IMAGE_ID POINT2D_IDX pairs", t->file);
        if ((st = poi_txt_int(t, &p.point3d_id, 0, err)))
            return st;
        for (i = 0; i < 3; i++)
            if ((st = poi_txt_double(t, &p.X[i], err)))
                return st;
        for (i = 0; i < 3; i++) {
            if ((st = poi_txt_int(t, &rgb, 0, err)))
                return st;
            if (rgb > 255)
                return fail(err, t->line, "%s: colour above 255", t->file);
            p.rgb[i] = (unsigned char)rgb;
        }
        if ((st = poi_txt_double(t, &p.error, err)))
            return st;
        p.first_track = nt;
        p.track_length = (ntok - 8) / 2;
        for (i = 0; i < p.track_length; i++) {
            po_colmap_track tr;
            if ((st = poi_txt_int(t, &tr.image_id, 0, err)) ||
                (st = poi_txt_int(t, &tr.point2d_idx, 0, err)))
                return st;
            if (fill)
                m->tracks[nt + i] = tr;
        }
        if ((st = poi_txt_end(t, err)))
            return st;
        nt += p.track_length;
        if (fill)
            m->points3d[n] = p;
        n++;
    }
    if (r < 0)
        return poi_txt_bad(t, err);
    m->npoints3d = n;
    m->ntracks = nt;
    return PO_OK;
}

static po_status txt_pass(const char *cb, size_t cl, const char *ib, size_t il,
                          const char *pb, size_t pl, unsigned flags, po_colmap_model *m,
                          int fill, po_parse_error *err)
{
    poi_txt t;
    po_status st;
    memset(&t, 0, sizeof t);
    t.b = cb ? cb : "", t.len = cl, t.file = "cameras.txt";
    if ((st = txt_cameras(&t, m, fill, flags, err)))
        return st;
    memset(&t, 0, sizeof t);
    t.b = ib ? ib : "", t.len = il, t.file = "images.txt";
    if ((st = txt_images(&t, m, fill, err)))
        return st;
    m->npoints3d = m->ntracks = 0;
    if (!pb)
        return PO_OK;
    memset(&t, 0, sizeof t);
    t.b = pb, t.len = pl, t.file = "points3D.txt";
    return txt_points(&t, m, fill, err);
}

/* ---- the two readers: count, allocate, fill, check --------------------------------- */

typedef po_status (*pass_fn)(const void *cb, size_t cl, const void *ib, size_t il,
                             const void *pb, size_t pl, unsigned flags, po_colmap_model *m,
                             int fill, po_parse_error *err);

static po_status pass_bin(const void *cb, size_t cl, const void *ib, size_t il,
                          const void *pb, size_t pl, unsigned flags, po_colmap_model *m,
                          int fill, po_parse_error *err)
{
    return bin_pass(cb, cl, ib, il, pb, pl, flags, m, fill, err);
}

static po_status pass_txt(const void *cb, size_t cl, const void *ib, size_t il,
                          const void *pb, size_t pl, unsigned flags, po_colmap_model *m,
                          int fill, po_parse_error *err)
{
    return txt_pass(cb, cl, ib, il, pb, pl, flags, m, fill, err);
}

static po_status read_model(pass_fn pass, const void *cb, size_t cl, const void *ib,
                            size_t il, const void *pb, size_t pl, unsigned flags,
                            po_colmap_model **model, po_parse_error *err)
{
    po_colmap_model counts, *m;
    po_status st;
    if (!model || (!cb && cl) || (!ib && il) || (!pb && pl) ||
        (flags & ~PO_COLMAP_KEEP_UNSUPPORTED))
        return PO_EINVAL;
    if (!POI_HAVE_MALLOC)
        return PO_EUNSUPPORTED;
    memset(&counts, 0, sizeof counts);
    if ((st = pass(cb, cl, ib, il, pb, pl, flags, &counts, 0, err)))
        return st;
    m = poi_malloc(sizeof *m);
    if (!m)
        return PO_ENOMEM;
    *m = counts;
    if ((st = model_alloc(m))) {
        poi_free(m);
        return st;
    }
    if ((st = pass(cb, cl, ib, il, pb, pl, flags, m, 1, err)) ||
        (st = check_model(m, pb != NULL, err))) {
        po_colmap_model_free(m);
        return st;
    }
    *model = m;
    return PO_OK;
}

po_status po_colmap_model_read_bin(const unsigned char *cameras, size_t cameras_len,
                                   const unsigned char *images, size_t images_len,
                                   const unsigned char *points3d, size_t points3d_len,
                                   unsigned flags, po_colmap_model **model, po_parse_error *err)
{
    return read_model(pass_bin, cameras, cameras_len, images, images_len, points3d,
                      points3d_len, flags, model, err);
}

po_status po_colmap_model_read_txt(const char *cameras, size_t cameras_len, const char *images,
                                   size_t images_len, const char *points3d, size_t points3d_len,
                                   unsigned flags, po_colmap_model **model, po_parse_error *err)
{
    return read_model(pass_txt, cameras, cameras_len, images, images_len, points3d,
                      points3d_len, flags, model, err);
}
