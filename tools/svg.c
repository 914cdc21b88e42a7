/*
 * --svg FILE of the porient tool: standalone SVG pictures of an estimate and its
 * observations, the two of porient.plot a command line can draw without a plotting library:
 * the residual vectors of a resection over the image frame (dlt) and the epipolar lines in
 * image 2 (fundamental), inliers and outliers of --ransac in two colours.
 *
 * The picture's user units are the image's pixels (x right, y down in both), so the
 * elements carry the image coordinates themselves: an arrow from P X to P X + s (x − P X), a
 * line segment of F^T x1 clipped to the frame. Each kind of element is one <g> with an id
 * (inliers, outliers, epipolar-inliers, ..., scale-bar, title) for a script to find.
 */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cmd.h"
#include "porient.h"
#include "porient_tool.h"

#define INLIER_COLOUR "#1f77b4"  /* the colours of porient.plot (matplotlib's tab:blue, */
#define OUTLIER_COLOUR "#d62728" /* tab:red) */
#define SVG_MAX_LINES 100        /* epipolar lines drawn at most, spread over the points */

/* the part of the image drawn: the frame (0, 0)-(w, h), or the points' extent */
typedef struct frame {
    double x0, y0, x1, y1;
    int is_image;
} frame;

/* the largest of 1, 2, 5 times a power of ten that is <= v (v > 0): round numbers for the
 * vector scale and the scale bar (porient.plot's rule) */
static double nice(double v)
{
    double e = pow(10.0, floor(log10(v)));
    if (5.0 * e <= v * (1 + 1e-12))
        return 5.0 * e;
    if (2.0 * e <= v * (1 + 1e-12))
        return 2.0 * e;
    return e;
}

static int cmp_double(const void *a, const void *b)
{
    double u = *(const double *)a, v = *(const double *)b;
    return (u > v) - (u < v);
}

/* the frame of a w x h image, or (w = 0) the bounding box of the finite points xy (stride 2)
 * with a 2% margin */
static frame make_frame(size_t w, size_t h, size_t n, const double *xy)
{
    frame f = {0.0, 0.0, (double)w, (double)h, 1};
    size_t k;
    double pad;
    if (w > 0 && h > 0)
        return f;
    f.is_image = 0;
    f.x0 = f.y0 = HUGE_VAL;
    f.x1 = f.y1 = -HUGE_VAL;
    for (k = 0; k < n; k++) {
        if (!isfinite(xy[2 * k]) || !isfinite(xy[2 * k + 1]))
            continue;
        f.x0 = fmin(f.x0, xy[2 * k]), f.x1 = fmax(f.x1, xy[2 * k]);
        f.y0 = fmin(f.y0, xy[2 * k + 1]), f.y1 = fmax(f.y1, xy[2 * k + 1]);
    }
    if (!(f.x0 <= f.x1)) /* no finite point */
        f.x0 = f.y0 = 0.0, f.x1 = f.y1 = 1.0;
    pad = 0.02 * fmax(f.x1 - f.x0, f.y1 - f.y0);
    if (pad == 0.0)
        pad = 1.0;
    f.x0 -= pad, f.y0 -= pad, f.x1 += pad, f.y1 += pad;
    return f;
}

/* s with the five XML special characters as entities */
static void xml_text(FILE *f, const char *s)
{
    for (; *s; s++) {
        switch (*s) {
        case '&': fputs("&amp;", f); break;
        case '<': fputs("&lt;", f); break;
        case '>': fputs("&gt;", f); break;
        case '"': fputs("&quot;", f); break;
        case '\'': fputs("&apos;", f); break;
        default:
            if ((unsigned char)*s >= 0x20 || *s == '\t')
                fputc(*s, f);
        }
    }
}

/* the document up to the frame: a view box of the frame with a margin, a title line above
 * it and a line below it for the legend and the scale bar; u is the unit of the strokes
 * and the text (a 900th of the frame's diagonal) */
static double begin(FILE *f, const frame *fr, const char *cmd, const char *input,
                    const char *title)
{
    double w = fr->x1 - fr->x0, h = fr->y1 - fr->y0, u = hypot(w, h) / 900.0;
    double m = 0.03 * fmax(w, h), top = 30.0 * u, bottom = 30.0 * u;
    double vw = w + 2 * m, vh = h + 2 * m + top + bottom;
    fprintf(f, "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    fprintf(f, "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" width=\"%.0f\" "
            "height=\"%.0f\" viewBox=\"%.3f %.3f %.3f %.3f\">\n", 900.0,
            900.0 * vh / vw, fr->x0 - m, fr->y0 - m - top, vw, vh);
    fprintf(f, "<title>porient %s: ", cmd);
    xml_text(f, title);
    fprintf(f, "</title>\n<desc>input: ");
    xml_text(f, input);
    fprintf(f, "; image coordinates in pixels, x right, y down</desc>\n");
    /* the frame and its margin: what an arrow of a gross outlier may cover */
    fprintf(f, "<clipPath id=\"view\"><rect x=\"%.3f\" y=\"%.3f\" width=\"%.3f\" "
            "height=\"%.3f\"/></clipPath>\n", fr->x0 - m, fr->y0 - m, w + 2 * m, h + 2 * m);
    fprintf(f, "<rect id=\"background\" x=\"%.3f\" y=\"%.3f\" width=\"%.3f\" height=\"%.3f\" "
            "fill=\"white\"/>\n", fr->x0 - m, fr->y0 - m - top, vw, vh);
    fprintf(f, "<rect id=\"frame\" class=\"%s\" x=\"%.3f\" y=\"%.3f\" width=\"%.3f\" "
            "height=\"%.3f\" fill=\"none\" stroke=\"#444\" stroke-width=\"%.3f\"%s/>\n",
            fr->is_image ? "image" : "extent", fr->x0, fr->y0, w, h, 1.5 * u,
            fr->is_image ? "" : " stroke-dasharray=\"4 4\"");
    fprintf(f, "<text id=\"title\" x=\"%.3f\" y=\"%.3f\" font-family=\"sans-serif\" "
            "font-size=\"%.3f\" text-anchor=\"middle\">", 0.5 * (fr->x0 + fr->x1),
            fr->y0 - m - 8.0 * u, 17.0 * u);
    xml_text(f, title);
    fprintf(f, "</text>\n");
    return u;
}

/* the legend's entries below the frame, at the left: "inliers (N)", "outliers (M)" */
static void legend(FILE *f, const frame *fr, double u, size_t nin, size_t nout, int ransac)
{
    double y = fr->y1 + 0.03 * fmax(fr->x1 - fr->x0, fr->y1 - fr->y0) + 22.0 * u;
    fprintf(f, "<g id=\"legend\" font-family=\"sans-serif\" font-size=\"%.3f\">\n", 14.0 * u);
    if (!ransac) {
        fprintf(f, "<text x=\"%.3f\" y=\"%.3f\" fill=\"%s\">all %lu observations</text>\n",
                fr->x0, y, INLIER_COLOUR, (unsigned long)nin);
    } else {
        fprintf(f, "<text x=\"%.3f\" y=\"%.3f\" fill=\"%s\">inliers (%lu)</text>\n", fr->x0,
                y, INLIER_COLOUR, (unsigned long)nin);
        fprintf(f, "<text x=\"%.3f\" y=\"%.3f\" fill=\"%s\">outliers (%lu)</text>\n",
                fr->x0 + 140.0 * u, y, OUTLIER_COLOUR, (unsigned long)nout);
    }
    fprintf(f, "</g>\n");
}

/* the file written, or EX_IOERR with the reason */
static int finish(FILE *f, const char *cmd, const char *path)
{
    fprintf(f, "</svg>\n");
    if (ferror(f) | (fclose(f) != 0)) {
        fprintf(stderr, "porient %s: %s: write error\n", cmd, path);
        return EX_IOERR;
    }
    return EX_OK;
}

static FILE *open_svg(const char *cmd, const char *path)
{
    FILE *f;
    errno = 0;
    f = fopen(path, "w");
    if (!f)
        fprintf(stderr, "porient %s: %s: cannot write: %s\n", cmd, path,
                errno ? strerror(errno) : "unknown reason");
    return f;
}

/* the arrows of the points whose flag is want: from at to at + s r */
static size_t arrows(FILE *f, size_t n, const double *at, const double *r,
                     const unsigned char *mask, int want, double s, double u, const char *id,
                     const char *colour)
{
    size_t k, drawn = 0;
    fprintf(f, "<g id=\"%s\" class=\"residuals\" stroke=\"%s\" stroke-width=\"%.3f\" "
            "fill=\"none\" clip-path=\"url(#view)\">\n", id, colour, 1.3 * u);
    for (k = 0; k < n; k++) {
        double x = at[2 * k], y = at[2 * k + 1], dx = s * r[2 * k], dy = s * r[2 * k + 1];
        if ((mask ? mask[k] != 0 : 1) != want || !isfinite(x + y + dx + dy))
            continue;
        fprintf(f, "<line x1=\"%.3f\" y1=\"%.3f\" x2=\"%.3f\" y2=\"%.3f\" "
                "marker-end=\"url(#head-%s)\"/>\n", x, y, x + dx, y + dy, id);
        drawn++;
    }
    fprintf(f, "</g>\n");
    return drawn;
}

/*
 * The residual vectors r (n, stride 2) drawn at the points at (the projections P X), scaled
 * so that the longer inlier vectors (95th percentile) are about 6% of the frame's diagonal,
 * with a scale bar of a round length below the frame; the points whose mask flag is 0 (with
 * --ransac) in red. EX_OK, EX_IOERR, EX_SOFTWARE (out of memory).
 */
static int residual_vectors(const char *cmd, const char *path, const char *input,
                            const frame *fr, size_t n, const double *at, const double *r,
                            const unsigned char *mask, const char *what, double rms)
{
    double *len = malloc(n * sizeof *len + 1), ref = 0.0, s = 1.0, bar = 1.0, u;
    double diag = hypot(fr->x1 - fr->x0, fr->y1 - fr->y0), y;
    size_t k, m = 0, nin, nout;
    char title[400];
    FILE *f;
    if (!len)
        return EX_SOFTWARE;
    for (k = 0; k < n; k++)
        if ((!mask || mask[k]) && isfinite(r[2 * k]) && isfinite(r[2 * k + 1]))
            len[m++] = hypot(r[2 * k], r[2 * k + 1]);
    if (m) {
        qsort(len, m, sizeof *len, cmp_double);
        ref = len[(size_t)ceil(0.95 * (double)m) - 1];
    }
    free(len);
    if (ref > 0.0) {
        s = nice(0.06 * diag / ref);
        bar = nice(ref);
    }
    snprintf(title, sizeof title, "%s: %lu points, RMS %.3g px%s, vectors x%g", what,
             (unsigned long)n, rms, mask ? " (inliers)" : "", s);
    if (!(f = open_svg(cmd, path)))
        return EX_IOERR;
    u = begin(f, fr, cmd, input, title);
    fprintf(f, "<defs>\n");
    fprintf(f, "<marker id=\"head-inliers\" viewBox=\"0 0 10 10\" refX=\"10\" refY=\"5\" "
            "markerWidth=\"3.5\" markerHeight=\"3.5\" orient=\"auto\"><path d=\"M0,0 L10,5 "
            "L0,10 z\" fill=\"%s\"/></marker>\n", INLIER_COLOUR);
    fprintf(f, "<marker id=\"head-outliers\" viewBox=\"0 0 10 10\" refX=\"10\" refY=\"5\" "
            "markerWidth=\"3.5\" markerHeight=\"3.5\" orient=\"auto\"><path d=\"M0,0 L10,5 "
            "L0,10 z\" fill=\"%s\"/></marker>\n</defs>\n", OUTLIER_COLOUR);
    fprintf(f, "<g id=\"points\" fill=\"#404040\">\n"); /* where each vector starts */
    for (k = 0; k < n; k++)
        if (isfinite(at[2 * k] + at[2 * k + 1]))
            fprintf(f, "<circle cx=\"%.3f\" cy=\"%.3f\" r=\"%.3f\"/>\n", at[2 * k],
                    at[2 * k + 1], 1.2 * u);
    fprintf(f, "</g>\n");
    nin = arrows(f, n, at, r, mask, 1, s, u, "inliers", INLIER_COLOUR);
    nout = mask ? arrows(f, n, at, r, mask, 0, s, u, "outliers", OUTLIER_COLOUR) : 0;
    legend(f, fr, u, nin, nout, mask != NULL);
    /* the scale bar: bar px of residual, drawn bar s long, at the right below the frame */
    y = fr->y1 + 0.03 * fmax(fr->x1 - fr->x0, fr->y1 - fr->y0) + 16.0 * u;
    fprintf(f, "<g id=\"scale-bar\" font-family=\"sans-serif\" font-size=\"%.3f\">\n"
            "<line x1=\"%.3f\" y1=\"%.3f\" x2=\"%.3f\" y2=\"%.3f\" stroke=\"black\" "
            "stroke-width=\"%.3f\"/>\n<text x=\"%.3f\" y=\"%.3f\" text-anchor=\"end\">%g px"
            "</text>\n</g>\n", 14.0 * u, fr->x1 - bar * s, y, fr->x1, y, 4.0 * u,
            fr->x1 - bar * s - 8.0 * u, y + 5.0 * u, bar);
    return finish(f, cmd, path);
}

/*
 * dlt --svg FILE: the residual vectors x − x̂ of the n points, x̂ = P X (DE (8)) by the
 * library's po_project_points, drawn at x̂ over the image frame (width x height, 0 0: the
 * points' extent); x (n x 3) homogeneous with x[3k + 2] = 1, X (n x 4); mask the inlier
 * flags of --ransac or NULL; rms the RMS the command prints. EX_OK, EX_IOERR, EX_SOFTWARE.
 */
int pt_svg_dlt(const char *cmd, const char *path, const char *input, const double P[12],
               size_t n, const double *x, const double *X, const unsigned char *mask,
               size_t width, size_t height, double rms)
{
    double *h = malloc(n * 3 * sizeof *h + 1), *at = malloc(n * 2 * sizeof *at + 1);
    double *r = malloc(n * 2 * sizeof *r + 1);
    size_t k;
    int rc;
    frame fr;
    if (!h || !at || !r) {
        free(h), free(at), free(r);
        return EX_SOFTWARE;
    }
    po_project_points(P, n, X, h);
    for (k = 0; k < n; k++) {
        at[2 * k] = h[3 * k] / h[3 * k + 2];
        at[2 * k + 1] = h[3 * k + 1] / h[3 * k + 2];
        r[2 * k] = x[3 * k] - at[2 * k];
        r[2 * k + 1] = x[3 * k + 1] - at[2 * k + 1];
    }
    fr = make_frame(width, height, n, at);
    rc = residual_vectors(cmd, path, input, &fr, n, at, r, mask, "resection", rms);
    free(h), free(at), free(r);
    return rc;
}

/* the segment of the line l (a x + b y + c = 0) inside the frame into s (x1 y1 x2 y2); 0 if
 * the line misses it */
static int clip_line(const double l[3], const frame *fr, double s[4])
{
    double hit[4][2], best = -1.0;
    int m = 0, i, j;
    if (fabs(l[1]) > 0) /* the vertical edges */
        for (i = 0; i < 2; i++) {
            double x = i ? fr->x1 : fr->x0, y = -(l[0] * x + l[2]) / l[1];
            if (y >= fr->y0 && y <= fr->y1)
                hit[m][0] = x, hit[m][1] = y, m++;
        }
    if (fabs(l[0]) > 0) /* the horizontal ones */
        for (i = 0; i < 2; i++) {
            double y = i ? fr->y1 : fr->y0, x = -(l[1] * y + l[2]) / l[0];
            if (x >= fr->x0 && x <= fr->x1)
                hit[m][0] = x, hit[m][1] = y, m++;
        }
    for (i = 0; i < m; i++) /* the two crossings farthest apart (a corner counts twice) */
        for (j = i + 1; j < m; j++) {
            double d = hypot(hit[i][0] - hit[j][0], hit[i][1] - hit[j][1]);
            if (d > best)
                best = d, s[0] = hit[i][0], s[1] = hit[i][1], s[2] = hit[j][0],
                s[3] = hit[j][1];
        }
    return best > 0.0;
}

/* the epipolar lines l2 (stride 3) of the correspondences drawn (every one up to
 * SVG_MAX_LINES, else that many spread evenly) whose flag is want */
static size_t epipolar_group(FILE *f, size_t n, const double *l2, const unsigned char *mask,
                             int want, const frame *fr, double u, const char *id,
                             const char *colour)
{
    size_t k, m = n < SVG_MAX_LINES ? n : SVG_MAX_LINES, drawn = 0;
    fprintf(f, "<g id=\"%s\" class=\"epipolar-lines\" stroke=\"%s\" stroke-width=\"%.3f\" "
            "stroke-opacity=\"0.8\"%s>\n", id, colour, 1.0 * u,
            want ? "" : " stroke-dasharray=\"6 4\"");
    for (k = 0; k < m; k++) {
        /* round(k (n − 1) / (m − 1)): the first and the last, evenly between */
        size_t i = m > 1 ? (size_t)floor((double)k * (double)(n - 1) / (double)(m - 1) + 0.5)
                         : 0;
        double s[4];
        if ((mask ? mask[i] != 0 : 1) != want || !isfinite(l2[3 * i] + l2[3 * i + 1] +
                                                            l2[3 * i + 2]))
            continue;
        if (!clip_line(l2 + 3 * i, fr, s))
            continue;
        fprintf(f, "<line x1=\"%.3f\" y1=\"%.3f\" x2=\"%.3f\" y2=\"%.3f\"/>\n", s[0], s[1],
                s[2], s[3]);
        drawn++;
    }
    fprintf(f, "</g>\n");
    return drawn;
}

/* the points x2 whose flag is want: dots (inliers) or crosses (outliers) */
static size_t point_group(FILE *f, size_t n, const double *x2, const unsigned char *mask,
                          int want, double u, const char *id, const char *colour)
{
    size_t k, drawn = 0;
    double a = 3.0 * u;
    fprintf(f, "<g id=\"%s\" class=\"points\" %s=\"%s\" stroke-width=\"%.3f\">\n", id,
            want ? "fill" : "stroke", colour, 1.2 * u);
    for (k = 0; k < n; k++) {
        double x = x2[3 * k] / x2[3 * k + 2], y = x2[3 * k + 1] / x2[3 * k + 2];
        if ((mask ? mask[k] != 0 : 1) != want || !isfinite(x + y))
            continue;
        if (want)
            fprintf(f, "<circle cx=\"%.3f\" cy=\"%.3f\" r=\"%.3f\"/>\n", x, y, a);
        else
            fprintf(f, "<path d=\"M%.3f,%.3f L%.3f,%.3f M%.3f,%.3f L%.3f,%.3f\"/>\n", x - a,
                    y - a, x + a, y + a, x - a, y + a, x + a, y - a);
        drawn++;
    }
    fprintf(f, "</g>\n");
    return drawn;
}

/*
 * fundamental --svg FILE: image 2 with its points x2 and the epipolar lines l2 = F^T x1
 * (EN §5.1, x1^T F x2 = 0; po_epipolar_line2) of the points of image 1, clipped to the
 * frame (width x height, 0 0: the extent of x2); at most SVG_MAX_LINES lines, spread
 * evenly over the correspondences, every point; inliers blue, outliers red and dashed.
 * x1, x2 n x 3 homogeneous; mask the inlier flags of --ransac or NULL. EX_OK, EX_IOERR,
 * EX_SOFTWARE.
 */
int pt_svg_fundamental(const char *cmd, const char *path, const char *input,
                       const double F[9], size_t n, const double *x1, const double *x2,
                       const unsigned char *mask, size_t width, size_t height)
{
    double *l2 = malloc(n * 3 * sizeof *l2 + 1), *xy = malloc(n * 2 * sizeof *xy + 1), u;
    size_t k, nlines = n < SVG_MAX_LINES ? n : SVG_MAX_LINES, nin = 0, nout = 0;
    char title[400];
    frame fr;
    FILE *f;
    if (!l2 || !xy) {
        free(l2), free(xy);
        return EX_SOFTWARE;
    }
    for (k = 0; k < n; k++) {
        if (po_epipolar_line2(F, x1 + 3 * k, l2 + 3 * k) != PO_OK)
            l2[3 * k] = l2[3 * k + 1] = l2[3 * k + 2] = (double)NAN; /* not drawn */
        xy[2 * k] = x2[3 * k] / x2[3 * k + 2];
        xy[2 * k + 1] = x2[3 * k + 1] / x2[3 * k + 2];
        if (!mask || mask[k])
            nin++;
    }
    fr = make_frame(width, height, n, xy);
    free(xy);
    snprintf(title, sizeof title, "image 2: epipolar lines F^T x1 (%lu of %lu)%s",
             (unsigned long)nlines, (unsigned long)n, mask ? ", --ransac" : "");
    if (!(f = open_svg(cmd, path))) {
        free(l2);
        return EX_IOERR;
    }
    u = begin(f, &fr, cmd, input, title);
    epipolar_group(f, n, l2, mask, 1, &fr, u, "epipolar-inliers", INLIER_COLOUR);
    if (mask)
        epipolar_group(f, n, l2, mask, 0, &fr, u, "epipolar-outliers", OUTLIER_COLOUR);
    point_group(f, n, x2, mask, 1, u, "points-inliers", INLIER_COLOUR);
    if (mask)
        nout = point_group(f, n, x2, mask, 0, u, "points-outliers", OUTLIER_COLOUR);
    legend(f, &fr, u, nin, nout, mask != NULL);
    free(l2);
    return finish(f, cmd, path);
}
