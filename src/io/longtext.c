/* Text without a line length limit (src/io/longtext.h). */
#include <stdint.h>
#include <string.h>

#include "exchange_internal.h"
#include "longtext.h"
#include "porient/colmap.h"

#define fail poi_parse_fail

/* the next line (CR stripped); 0 at the end; -1 on a control character or NUL */
int poi_txt_line(poi_txt *t)
{
    size_t e = t->pos, i;
    if (t->pos >= t->len)
        return 0;
    while (e < t->len && t->b[e] != '\n')
        e++;
    t->s = t->b + t->pos, t->n = e - t->pos, t->at = 0;
    t->pos = e < t->len ? e + 1 : e;
    t->line++;
    if (t->n && t->s[t->n - 1] == '\r')
        t->n--;
    for (i = 0; i < t->n; i++) {
        unsigned char ch = (unsigned char)t->s[i];
        if ((ch < 0x20 && ch != '\t') || ch == 0x7f)
            return -1;
    }
    return 1;
}

/* the next non-blank, non-comment line: 1, 0 at the end, -1 bad */
int poi_txt_record(poi_txt *t)
{
    int r;
    while ((r = poi_txt_line(t)) == 1) {
        size_t i = 0;
        while (i < t->n && (t->s[i] == ' ' || t->s[i] == '\t'))
            i++;
        if (i < t->n && t->s[i] != '#')
            return 1;
    }
    return r;
}

int poi_txt_tok(poi_txt *t, poi_tok *tok)
{
    while (t->at < t->n && (t->s[t->at] == ' ' || t->s[t->at] == '\t'))
        t->at++;
    if (t->at >= t->n)
        return 0;
    tok->s = t->s + t->at;
    while (t->at < t->n && t->s[t->at] != ' ' && t->s[t->at] != '\t')
        t->at++;
    tok->n = (size_t)(t->s + t->at - tok->s);
    return 1;
}

size_t poi_txt_ntok(const poi_txt *t)
{
    poi_txt c = *t;
    poi_tok k;
    size_t n = 0;
    c.at = 0;
    while (poi_txt_tok(&c, &k))
        n++;
    return n;
}

po_status poi_txt_double(poi_txt *t, double *v, po_parse_error *err)
{
    poi_tok k;
    const char *why;
    if (!poi_txt_tok(t, &k))
        return fail(err, t->line, "%s: a number missing", t->file);
    if ((why = poi_scan_double(&k, v)))
        return fail(err, t->line, "%s: %s", t->file, why);
    return PO_OK;
}

/* a decimal integer, −1 allowed when minus1 (then *v = PO_COLMAP_NO_POINT) */
po_status poi_txt_int(poi_txt *t, size_t *v, int minus1, po_parse_error *err)
{
    poi_tok k;
    size_t i, x = 0;
    if (!poi_txt_tok(t, &k))
        return fail(err, t->line, "%s: an integer missing", t->file);
    if (minus1 && k.n == 2 && k.s[0] == '-' && k.s[1] == '1') {
        *v = PO_COLMAP_NO_POINT;
        return PO_OK;
    }
    if (k.n == 0 || k.n > 19)
        return fail(err, t->line, "%s: bad integer", t->file);
    for (i = 0; i < k.n; i++) {
        if (k.s[i] < '0' || k.s[i] > '9')
            return fail(err, t->line, "%s: bad integer '%.*s'", t->file, (int)k.n, k.s);
        if (x > (SIZE_MAX - 9) / 10) {
            fail(err, t->line, "%s: integer exceeds size_t", t->file);
            return PO_EUNSUPPORTED;
        }
        x = 10 * x + (size_t)(k.s[i] - '0');
    }
    *v = x;
    return PO_OK;
}

po_status poi_txt_bad(const poi_txt *t, po_parse_error *err)
{
    return fail(err, t->line, "%s: control character", t->file);
}

po_status poi_txt_end(poi_txt *t, po_parse_error *err)
{
    poi_tok k;
    if (poi_txt_tok(t, &k))
        return fail(err, t->line, "%s: more values than expected", t->file);
    return PO_OK;
}

