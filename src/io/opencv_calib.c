/*
 * OpenCV calibration files (cv::FileStorage YAML and XML): a tolerant reader of exactly
 * the subset that holds a camera matrix and distortion coefficients
 * (include/porient/opencv_calib.h). No allocation, no line length limit (a data list may
 * be long), numbers by porient's strict scanner.
 */
#include <string.h>

#include "exchange_internal.h"
#include "internal.h"
#include "porient/distortion.h"
#include "porient/opencv_calib.h"

#define fail poi_parse_fail

/* a text span */
typedef struct span {
    const char *s;
    size_t n;
} span;

static size_t line_of(const char *buf, const char *p)
{
    size_t line = 1;
    for (; buf < p; buf++)
        line += *buf == '\n';
    return line;
}

static int is_blank(char c)
{
    return c == ' ' || c == '\t' || c == '\r' || c == '\n';
}

/* one number token: OpenCV writes "800." for 800, which the strict scanner refuses */
static const char *scan_number(const char *s, size_t n, double *v)
{
    char tmp[64];
    poi_tok t;
    size_t i;
    if (n == 0 || n > sizeof tmp - 2)
        return "not a number";
    memcpy(tmp, s, n);
    /* "d." before the end or an exponent: insert a 0 after the dot */
    for (i = 0; i < n; i++)
        if (tmp[i] == '.' && i > 0 && tmp[i - 1] >= '0' && tmp[i - 1] <= '9' &&
            (i + 1 == n || tmp[i + 1] == 'e' || tmp[i + 1] == 'E')) {
            memmove(tmp + i + 2, tmp + i + 1, n - i - 1);
            tmp[i + 1] = '0';
            n++;
            break;
        }
    t.s = tmp, t.n = n;
    return poi_scan_double(&t, v);
}

/* The numbers of a list (separated by blanks and commas); count them all, store the first
 * cap (data may be NULL). NULL or the message of the first bad number (*bad at it). */
static const char *scan_list(span l, double *data, size_t cap, size_t *count, const char **bad)
{
    size_t i = 0;
    *count = 0;
    while (i < l.n) {
        size_t j;
        double v;
        const char *why;
        while (i < l.n && (is_blank(l.s[i]) || l.s[i] == ','))
            i++;
        if (i >= l.n)
            break;
        for (j = i; j < l.n && !is_blank(l.s[j]) && l.s[j] != ','; j++)
            ;
        if ((why = scan_number(l.s + i, j - i, &v))) {
            *bad = l.s + i;
            return why;
        }
        if (data && *count < cap)
            data[*count] = v;
        (*count)++;
        i = j;
    }
    return NULL;
}

static span trim(span a)
{
    while (a.n && is_blank(a.s[0]))
        a.s++, a.n--;
    while (a.n && is_blank(a.s[a.n - 1]))
        a.n--;
    return a;
}

static int span_is(span a, const char *w)
{
    return a.n == strlen(w) && memcmp(a.s, w, a.n) == 0;
}

/* the parts of a node: scalar value, or the matrix fields */
typedef struct node {
    int is_matrix;
    span value, rows, cols, dt, data;
    const char *at; /* where the node starts, for line numbers */
} node;

/* ---- YAML ---------------------------------------------------------------------------- */

static const char *next_line(const char *p, const char *end, span *line)
{
    const char *e = p;
    while (e < end && *e != '\n')
        e++;
    line->s = p, line->n = (size_t)(e - p);
    return e < end ? e + 1 : e;
}

/* 1 found, 0 absent, −1 twice (err set) */
static int yaml_node(const char *buf, size_t len, const char *name, node *nd,
                     po_parse_error *err)
{
    const char *p = buf, *end = buf + len, *found = NULL;
    size_t nl = strlen(name);
    span line;
    memset(nd, 0, sizeof *nd);
    while (p < end) {
        const char *here = p;
        p = next_line(p, end, &line);
        if (line.n > nl && memcmp(line.s, name, nl) == 0 && line.s[nl] == ':' &&
            (line.n == nl + 1 || is_blank(line.s[nl + 1]))) {
            if (found) {
                fail(err, line_of(buf, here), "'%s' twice", name);
                return -1;
            }
            found = here;
        }
    }
    if (!found)
        return 0;
    nd->at = found;
    p = next_line(found, end, &line);
    nd->value = trim((span){line.s + nl + 1, line.n - nl - 1});
    if (nd->value.n >= 1 && nd->value.s[0] == '!') {
        span tag = nd->value;
        const char *m = "opencv-matrix";
        size_t k, ml = strlen(m);
        for (k = 0; k + ml <= tag.n; k++)
            if (memcmp(tag.s + k, m, ml) == 0)
                nd->is_matrix = 1;
        if (!nd->is_matrix)
            return 1;
        /* the more-indented lines of the node */
        while (p < end) {
            const char *lp = p;
            span key, rest;
            size_t c;
            p = next_line(p, end, &line);
            if (line.n == 0 || trim(line).n == 0 || trim(line).s[0] == '#')
                continue;
            if (!is_blank(line.s[0]))
                break; /* the next top-level key */
            line = trim(line);
            for (c = 0; c < line.n && line.s[c] != ':'; c++)
                ;
            if (c == line.n)
                continue;
            key.s = line.s, key.n = c;
            rest = trim((span){line.s + c + 1, line.n - c - 1});
            if (span_is(key, "rows"))
                nd->rows = rest;
            else if (span_is(key, "cols"))
                nd->cols = rest;
            else if (span_is(key, "dt"))
                nd->dt = rest;
            else if (span_is(key, "data")) {
                /* from '[' to the matching ']', across lines */
                const char *a = memchr(lp, '[', (size_t)(end - lp)), *b;
                if (!a)
                    break;
                b = memchr(a, ']', (size_t)(end - a));
                if (!b) {
                    fail(err, line_of(buf, lp), "data: no closing ']'");
                    return -1;
                }
                nd->data.s = a + 1, nd->data.n = (size_t)(b - a - 1);
                p = b + 1;
                while (p < end && *p != '\n')
                    p++;
            }
        }
    }
    return 1;
}

/* ---- XML ----------------------------------------------------------------------------- */

static const char *find(const char *s, const char *end, const char *w)
{
    size_t n = strlen(w);
    for (; s + n <= end; s++)
        if (memcmp(s, w, n) == 0)
            return s;
    return NULL;
}

/* the content of <tag>…</tag> inside [s, end) */
static int xml_child(const char *s, const char *end, const char *tag, span *out)
{
    char open[40], close[40];
    const char *a, *b;
    size_t n = strlen(tag);
    if (n + 4 > sizeof open)
        return 0;
    open[0] = '<', memcpy(open + 1, tag, n), open[n + 1] = '>', open[n + 2] = '\0';
    close[0] = '<', close[1] = '/', memcpy(close + 2, tag, n), close[n + 2] = '>';
    close[n + 3] = '\0';
    if (!(a = find(s, end, open)) || !(b = find(a, end, close)))
        return 0;
    out->s = a + n + 2, out->n = (size_t)(b - a - (ptrdiff_t)n - 2);
    *out = trim(*out);
    return 1;
}

static int xml_node(const char *buf, size_t len, const char *name, node *nd,
                    po_parse_error *err)
{
    const char *end = buf + len, *p = buf, *found = NULL, *gt, *close;
    size_t nl = strlen(name);
    char ctag[80];
    memset(nd, 0, sizeof *nd);
    if (nl + 4 > sizeof ctag)
        return 0;
    while ((p = find(p, end, "<")) != NULL) {
        if ((size_t)(end - p) > nl + 1 && memcmp(p + 1, name, nl) == 0 &&
            (p[nl + 1] == '>' || p[nl + 1] == ' ' || p[nl + 1] == '\t')) {
            if (found) {
                fail(err, line_of(buf, p), "'%s' twice", name);
                return -1;
            }
            found = p;
        }
        p++;
    }
    if (!found)
        return 0;
    nd->at = found;
    if (!(gt = memchr(found, '>', (size_t)(end - found))))
        return 0;
    ctag[0] = '<', ctag[1] = '/', memcpy(ctag + 2, name, nl), ctag[nl + 2] = '>';
    ctag[nl + 3] = '\0';
    if (!(close = find(gt, end, ctag))) {
        fail(err, line_of(buf, found), "<%s> not closed", name);
        return -1;
    }
    nd->is_matrix = find(found, gt, "opencv-matrix") != NULL;
    nd->value = trim((span){gt + 1, (size_t)(close - gt - 1)});
    if (nd->is_matrix) {
        xml_child(gt, close, "rows", &nd->rows);
        xml_child(gt, close, "cols", &nd->cols);
        xml_child(gt, close, "dt", &nd->dt);
        xml_child(gt, close, "data", &nd->data);
    }
    return 1;
}

/* ---- the node, either form ----------------------------------------------------------- */

static int is_xml(const char *buf, size_t len)
{
    size_t i = 0;
    while (i < len && is_blank(buf[i]))
        i++;
    return i < len && buf[i] == '<';
}

static int get_node(const char *buf, size_t len, const char *name, node *nd, po_parse_error *err)
{
    return is_xml(buf, len) ? xml_node(buf, len, name, nd, err)
                            : yaml_node(buf, len, name, nd, err);
}

static po_status scan_int(const char *buf, const node *nd, span s, const char *what,
                          size_t *v, po_parse_error *err)
{
    poi_tok t;
    const char *why;
    t.s = s.s, t.n = s.n;
    if (!s.s)
        return fail(err, line_of(buf, nd->at), "%s missing", what);
    if ((why = poi_scan_size(&t, v)))
        return fail(err, line_of(buf, s.s), "%s: %s", what, why);
    return PO_OK;
}

po_status po_opencv_read_matrix(const char *buf, size_t len, const char *name, double *data,
                                size_t cap, size_t *rows, size_t *cols, po_parse_error *err)
{
    node nd;
    size_t r, c, count;
    const char *why, *bad = NULL;
    int k;
    po_status st;
    if ((!buf && len) || !name || !rows || !cols || (!data && cap))
        return PO_EINVAL;
    if (!buf)
        buf = "";
    k = get_node(buf, len, name, &nd, err);
    if (k < 0)
        return PO_EPARSE;
    if (k == 0)
        return fail(err, 0, "no node '%s'", name);
    if (!nd.is_matrix)
        return fail(err, line_of(buf, nd.at), "'%s' is not an opencv-matrix", name);
    if ((st = scan_int(buf, &nd, nd.rows, "rows", &r, err)) ||
        (st = scan_int(buf, &nd, nd.cols, "cols", &c, err)))
        return st;
    if (!nd.dt.s || !(span_is(nd.dt, "d") || span_is(nd.dt, "f") || span_is(nd.dt, "i")))
        return fail(err, line_of(buf, nd.at), "'%s': dt must be d, f or i", name);
    if (!nd.data.s)
        return fail(err, line_of(buf, nd.at), "'%s': data missing", name);
    if ((why = scan_list(nd.data, NULL, 0, &count, &bad)))
        return fail(err, line_of(buf, bad), "'%s': %s", name, why);
    if (r == 0 || c == 0 || count != r * c)
        return fail(err, line_of(buf, nd.data.s), "'%s': %lu values for %lu×%lu", name,
                    (unsigned long)count, (unsigned long)r, (unsigned long)c);
    *rows = r, *cols = c;
    if (cap < count)
        return PO_EWORKSPACE;
    scan_list(nd.data, data, cap, &count, &bad);
    return PO_OK;
}

/* the first of the names that is in the file; PO_EPARSE if none */
static po_status matrix_any(const char *buf, size_t len, const char *const *names, double *data,
                            size_t cap, size_t *r, size_t *c, po_parse_error *err)
{
    size_t i;
    for (i = 0; names[i]; i++) {
        node nd;
        int k = get_node(buf, len, names[i], &nd, err);
        if (k < 0)
            return PO_EPARSE;
        if (k > 0)
            return po_opencv_read_matrix(buf, len, names[i], data, cap, r, c, err);
    }
    return fail(err, 0, "no node '%s'", names[0]);
}

static po_status scalar(const char *buf, size_t len, const char *name, size_t *v,
                        po_parse_error *err)
{
    node nd;
    int k = get_node(buf, len, name, &nd, err);
    *v = 0;
    if (k < 0)
        return PO_EPARSE;
    if (k == 0)
        return PO_OK;
    return scan_int(buf, &nd, nd.value, name, v, err);
}

po_status po_opencv_read_calibration(const char *buf, size_t len, double K[9],
                                     po_distortion *d, size_t *width, size_t *height,
                                     po_parse_error *err)
{
    static const char *const knames[] = {"camera_matrix", "cameraMatrix", "K", NULL};
    static const char *const dnames[] = {"distortion_coefficients", "distCoeffs",
                                         "dist_coeffs", "D", NULL};
    double Km[9], c[14];
    size_t r, cc, n, w, h, i;
    po_distortion out;
    po_status st;
    if ((!buf && len) || !K || !d)
        return PO_EINVAL;
    if (!buf)
        buf = "";
    if ((st = matrix_any(buf, len, knames, Km, 9, &r, &cc, err)))
        return st == PO_EWORKSPACE ? fail(err, 0, "camera matrix not 3×3") : st;
    if (r != 3 || cc != 3)
        return fail(err, 0, "camera matrix not 3×3");
    if (Km[3] != 0.0 || Km[6] != 0.0 || Km[7] != 0.0 || Km[8] != 1.0 || !(Km[0] > 0.0) ||
        !(Km[4] > 0.0))
        return fail(err, 0, "camera matrix not [[fx, s, cx], [0, fy, cy], [0, 0, 1]]");
    if (Km[1] != 0.0) {
        fail(err, 0, "camera matrix has a skew %g: no porient lens model takes it", Km[1]);
        return PO_EUNSUPPORTED;
    }
    if ((st = matrix_any(buf, len, dnames, c, 14, &r, &cc, err)))
        return st == PO_EWORKSPACE ? fail(err, 0, "more than 14 distortion coefficients") : st;
    n = r * cc;
    if ((r != 1 && cc != 1) || (n != 4 && n != 5 && n != 8 && n != 12 && n != 14))
        return fail(err, 0, "%lu×%lu distortion coefficients (OpenCV has 4, 5, 8, 12, 14)",
                    (unsigned long)r, (unsigned long)cc);
    for (i = 8; i < n; i++)
        if (c[i] != 0.0) {
            fail(err, 0, "distortion coefficient %lu (%s) is not 0: not modelled",
                 (unsigned long)(i + 1), i < 12 ? "thin prism s1…s4" : "tilt τx, τy");
            return PO_EUNSUPPORTED;
        }
    if ((st = scalar(buf, len, "image_width", &w, err)) ||
        (st = scalar(buf, len, "image_height", &h, err)))
        return st;
    po_distortion_init(&out, n >= 8 ? PO_DIST_OPENCV_RATIONAL : PO_DIST_OPENCV);
    out.fx = Km[0], out.fy = Km[4], out.cx = Km[2], out.cy = Km[5];
    for (i = 0; i < (n >= 8 ? 8 : n); i++)
        out.p[i] = c[i];
    memcpy(K, Km, sizeof Km);
    *d = out;
    if (width)
        *width = w;
    if (height)
        *height = h;
    return PO_OK;
}
