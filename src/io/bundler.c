/* Bundler v0.3 bundle files: the cameras and their radial terms (include/porient/bundler.h). */
#include <string.h>

#include "exchange_internal.h"
#include "internal.h"
#include "longtext.h"
#include "porient/bundler.h"
#include "porient/distortion.h"

#define fail poi_parse_fail

/* the next record line with exactly n numbers into v */
static po_status numbers(poi_txt *t, size_t n, double *v, const char *what, po_parse_error *err)
{
    size_t i;
    int r = poi_txt_record(t);
    po_status st;
    if (r < 0)
        return poi_txt_bad(t, err);
    if (r == 0)
        return fail(err, t->line + 1, "bundle: %s missing", what);
    if (poi_txt_ntok(t) != n)
        return fail(err, t->line, "bundle: %s: expected %lu numbers", what, (unsigned long)n);
    for (i = 0; i < n; i++)
        if ((st = poi_txt_double(t, &v[i], err)))
            return st;
    return PO_OK;
}

po_status po_bundler_read(const char *buf, size_t len, po_bundler_camera *cams, size_t cap,
                          size_t *ncams, po_parse_error *err)
{
    poi_txt t;
    size_t nc, np, i, j;
    int r;
    po_status st;
    if (!ncams || (!buf && len))
        return PO_EINVAL;
    memset(&t, 0, sizeof t);
    t.b = buf ? buf : "", t.len = len, t.file = "bundle";
    if ((r = poi_txt_line(&t)) < 0)
        return poi_txt_bad(&t, err);
    if (r == 0 || t.n < 18 || memcmp(t.s, "# Bundle file v0.3", 18) != 0)
        return fail(err, 1, "bundle: the first line is not '# Bundle file v0.3'");
    if ((r = poi_txt_record(&t)) <= 0)
        return r < 0 ? poi_txt_bad(&t, err) : fail(err, t.line + 1, "bundle: counts missing");
    if ((st = poi_txt_int(&t, &nc, 0, err)) || (st = poi_txt_int(&t, &np, 0, err)) ||
        (st = poi_txt_end(&t, err)))
        return st;
    if (cams && cap < nc) {
        *ncams = nc;
        return PO_EWORKSPACE;
    }
    for (i = 0; i < nc; i++) {
        po_bundler_camera c;
        double fk[3];
        if ((st = numbers(&t, 3, fk, "f k1 k2", err)))
            return st;
        c.f = fk[0], c.k1 = fk[1], c.k2 = fk[2];
        for (j = 0; j < 3; j++)
            if ((st = numbers(&t, 3, c.R + 3 * j, "a row of R", err)))
                return st;
        if ((st = numbers(&t, 3, c.t, "t", err)))
            return st;
        if (cams)
            cams[i] = c;
    }
    for (i = 0; i < np; i++) {
        double v[3];
        size_t nv, rgb[3];
        if ((st = numbers(&t, 3, v, "a point's position", err)))
            return st;
        if ((r = poi_txt_record(&t)) <= 0)
            return r < 0 ? poi_txt_bad(&t, err) : fail(err, t.line + 1, "bundle: colour missing");
        for (j = 0; j < 3; j++)
            if ((st = poi_txt_int(&t, &rgb[j], 0, err)))
                return st;
        if ((st = poi_txt_end(&t, err)))
            return st;
        if ((r = poi_txt_record(&t)) <= 0)
            return r < 0 ? poi_txt_bad(&t, err)
                         : fail(err, t.line + 1, "bundle: view list missing");
        if ((st = poi_txt_int(&t, &nv, 0, err)))
            return st;
        if (poi_txt_ntok(&t) != 1 + 4 * nv)
            return fail(err, t.line, "bundle: view list: %lu views need %lu numbers",
                        (unsigned long)nv, (unsigned long)(1 + 4 * nv));
        for (j = 0; j < nv; j++) {
            size_t cam, key;
            double xy[2];
            if ((st = poi_txt_int(&t, &cam, 0, err)) || (st = poi_txt_int(&t, &key, 0, err)) ||
                (st = poi_txt_double(&t, &xy[0], err)) || (st = poi_txt_double(&t, &xy[1], err)))
                return st;
            if (cam >= nc)
                return fail(err, t.line, "bundle: a view of camera %lu of %lu",
                            (unsigned long)cam, (unsigned long)nc);
        }
    }
    if ((r = poi_txt_record(&t)) != 0)
        return r < 0 ? poi_txt_bad(&t, err)
                     : fail(err, t.line, "bundle: text after the last point");
    *ncams = nc;
    return PO_OK;
}

po_status po_bundler_distortion(const po_bundler_camera *cam, size_t width, size_t height,
                                int origin, po_distortion *d)
{
    po_distortion out;
    double shift;
    if (!cam || !d || !width || !height ||
        (origin != PO_ORIGIN_CORNER && origin != PO_ORIGIN_CENTRE))
        return PO_EINVAL;
    if (!poi_finite(&cam->f, 3))
        return PO_ENONFINITE;
    if (!(cam->f > 0.0))
        return PO_EDEGENERATE;
    /* the image centre: (w/2, h/2) from the corner of the top-left pixel */
    shift = origin == PO_ORIGIN_CENTRE ? 0.5 : 0.0;
    po_distortion_init(&out, PO_DIST_COLMAP_RADIAL);
    out.fx = out.fy = cam->f;
    out.cx = 0.5 * (double)width - shift;
    out.cy = 0.5 * (double)height - shift;
    out.p[0] = cam->k1, out.p[1] = cam->k2;
    *d = out;
    return PO_OK;
}
