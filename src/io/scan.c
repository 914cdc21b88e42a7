/*
 * The strict text layer under every reader and writer of exchange.h: lines, tokens,
 * numbers. Nothing here depends on the locale: numbers are scanned by hand and handed to
 * strtod only as "digits e exponent", which has no decimal point to be localised. No stdio
 * (print.c formats numbers and messages).
 */
#include <stdlib.h>
#include <string.h>

#include "exchange_internal.h"
#include "internal.h"
#include "porient/exchange.h"

void poi_lines_init(poi_lines *L, const char *buf, size_t len)
{
    L->buf = buf;
    L->len = len;
    L->pos = 0;
    L->lineno = 0;
}

/* Length of the UTF-8 sequence at s (n bytes left), 0 if invalid (overlong, surrogate,
 * beyond U+10FFFF, truncated). */
static size_t utf8_len(const unsigned char *s, size_t n)
{
    unsigned c = s[0];
    size_t k, i;
    unsigned long cp;
    if (c < 0x80)
        return 1;
    if (c >= 0xC2 && c <= 0xDF) {
        k = 2;
        cp = c & 0x1F;
    } else if (c >= 0xE0 && c <= 0xEF) {
        k = 3;
        cp = c & 0x0F;
    } else if (c >= 0xF0 && c <= 0xF4) {
        k = 4;
        cp = c & 0x07;
    } else {
        return 0;
    }
    if (n < k)
        return 0;
    for (i = 1; i < k; i++) {
        if ((s[i] & 0xC0) != 0x80)
            return 0;
        cp = (cp << 6) | (s[i] & 0x3F);
    }
    if ((k == 3 && cp < 0x800) || (k == 4 && (cp < 0x10000 || cp > 0x10FFFF)) ||
        (cp >= 0xD800 && cp <= 0xDFFF))
        return 0;
    return k;
}

int poi_lines_next(poi_lines *L, const char **s, size_t *n, po_parse_error *err)
{
    const unsigned char *b = (const unsigned char *)L->buf;
    size_t start = L->pos, i = L->pos, end;
    if (L->pos >= L->len)
        return 0;
    L->lineno++;
    if (start == 0 && L->len >= 3 && b[0] == 0xEF && b[1] == 0xBB && b[2] == 0xBF) {
        poi_parse_fail(err, L->lineno, "byte-order mark (the file must be plain UTF-8)");
        return -1;
    }
    while (i < L->len && b[i] != '\n') {
        size_t k;
        if (i - start >= PO_LINE_MAX) {
            poi_parse_fail(err, L->lineno, "line longer than %d bytes", PO_LINE_MAX);
            return -1;
        }
        if (b[i] == '\r' && i + 1 < L->len && b[i + 1] == '\n') {
            i++; /* CR LF: the CR is part of the line end */
            continue;
        }
        if ((b[i] < 0x20 && b[i] != '\t') || b[i] == 0x7F) {
            poi_parse_fail(err, L->lineno, "control character 0x%02X at column %lu", b[i],
                           (unsigned long)(i - start + 1));
            return -1;
        }
        k = utf8_len(b + i, L->len - i);
        if (k == 0) {
            poi_parse_fail(err, L->lineno, "invalid UTF-8 at column %lu",
                           (unsigned long)(i - start + 1));
            return -1;
        }
        if (k == 2 && b[i] == 0xC2 && b[i + 1] < 0xA0) {
            poi_parse_fail(err, L->lineno, "control character U+%04X at column %lu",
                           (unsigned)(b[i + 1]), (unsigned long)(i - start + 1));
            return -1;
        }
        i += k;
    }
    end = i;
    if (end > start && b[end - 1] == '\r' && end < L->len)
        end--;
    L->pos = i < L->len ? i + 1 : i;
    *s = L->buf + start;
    *n = end - start;
    return 1;
}

size_t poi_split(const char *s, size_t n, poi_tok *tok, size_t max)
{
    size_t i = 0, count = 0;
    while (i < n) {
        size_t j;
        while (i < n && (s[i] == ' ' || s[i] == '\t'))
            i++;
        if (i >= n || s[i] == '#')
            break;
        j = i;
        while (j < n && s[j] != ' ' && s[j] != '\t' && s[j] != '#')
            j++;
        if (count < max) {
            tok[count].s = s + i;
            tok[count].n = j - i;
        }
        count++;
        i = j;
    }
    return count;
}

int poi_tok_is(const poi_tok *t, const char *word)
{
    size_t n = strlen(word);
    return t->n == n && memcmp(t->s, word, n) == 0;
}

static int is_digit(char c)
{
    return c >= '0' && c <= '9';
}

static int has_ci(const poi_tok *t, const char *word)
{
    size_t n = strlen(word), i, j;
    for (i = 0; i + n <= t->n; i++) {
        for (j = 0; j < n; j++) {
            char c = t->s[i + j];
            if (c >= 'A' && c <= 'Z')
                c = (char)(c - 'A' + 'a');
            if (c != word[j])
                break;
        }
        if (j == n)
            return 1;
    }
    return 0;
}

#define POI_NUM_MAX 64 /* longest number token: %.17g needs 24 */

/* Why a token is not a number, for the user: the common mistakes by name. */
static const char *not_a_number(const poi_tok *t)
{
    if (has_ci(t, "nan") || has_ci(t, "inf"))
        return "NaN or Inf is not allowed";
    if (has_ci(t, "0x"))
        return "hexadecimal floats are not allowed";
    if (memchr(t->s, ',', t->n))
        return "decimal comma: use a point";
    return "not a number";
}

const char *poi_scan_double(const poi_tok *t, double *v)
{
    char digits[POI_NUM_MAX + 32];
    size_t i = 0, nd = 0, nint = 0, nfrac = 0;
    long exp10 = 0, e = 0;
    int neg = 0, eneg = 0, nonzero = 0;
    char *end;
    double x;
    if (t->n > POI_NUM_MAX)
        return "number longer than 64 characters";
    if (i < t->n && (t->s[i] == '-' || t->s[i] == '+'))
        neg = t->s[i++] == '-';
    digits[nd++] = neg ? '-' : '+';
    while (i < t->n && is_digit(t->s[i])) {
        nonzero |= t->s[i] != '0';
        digits[nd++] = t->s[i++];
        nint++;
    }
    if (nint == 0)
        return not_a_number(t);
    if (i < t->n && t->s[i] == '.') {
        i++;
        while (i < t->n && is_digit(t->s[i])) {
            nonzero |= t->s[i] != '0';
            digits[nd++] = t->s[i++];
            nfrac++;
        }
        if (nfrac == 0)
            return not_a_number(t);
    }
    if (i < t->n && (t->s[i] == 'e' || t->s[i] == 'E')) {
        size_t ne = 0;
        i++;
        if (i < t->n && (t->s[i] == '-' || t->s[i] == '+'))
            eneg = t->s[i++] == '-';
        while (i < t->n && is_digit(t->s[i])) {
            if (e < 100000) /* beyond this every value over- or underflows anyway */
                e = e * 10 + (t->s[i] - '0');
            i++;
            ne++;
        }
        if (ne == 0)
            return not_a_number(t);
    }
    if (i != t->n)
        return not_a_number(t);
    /* mantissa digits without a point, the point moved into the exponent */
    exp10 = (eneg ? -e : e) - (long)nfrac;
    digits[nd++] = 'e';
    if (exp10 < 0) {
        digits[nd++] = '-';
        exp10 = -exp10;
    }
    nd += poi_format_size((size_t)exp10, digits + nd);
    x = strtod(digits, &end);
    if (end != digits + nd)
        return "not a number";
    if (!isfinite(x) || (nonzero && x == 0.0))
        return "number out of the range of double";
    *v = x;
    return NULL;
}

const char *poi_scan_size(const poi_tok *t, size_t *v)
{
    size_t i, r = 0;
    if (t->n == 0 || t->n > 9)
        return t->n > 9 ? "integer too large" : "not an integer";
    for (i = 0; i < t->n; i++) {
        if (!is_digit(t->s[i]))
            return "not a non-negative integer";
        r = r * 10 + (size_t)(t->s[i] - '0');
    }
    *v = r;
    return NULL;
}

void poi_out_init(poi_out *o, char *buf, size_t cap)
{
    o->buf = buf;
    o->cap = buf ? cap : 0;
    o->len = 0;
}

void poi_out_mem(poi_out *o, const char *s, size_t n)
{
    if (o->len + n < o->cap)
        memcpy(o->buf + o->len, s, n);
    o->len += n;
}

void poi_out_str(poi_out *o, const char *s)
{
    poi_out_mem(o, s, strlen(s));
}

void poi_out_doubles(poi_out *o, const double *v, size_t n)
{
    char tmp[32];
    size_t i;
    for (i = 0; i < n; i++) {
        size_t k = poi_format_double(v[i], tmp);
        poi_out_mem(o, " ", 1);
        poi_out_mem(o, tmp, k);
    }
}

void poi_out_size(poi_out *o, size_t v)
{
    char tmp[24];
    poi_out_mem(o, tmp, poi_format_size(v, tmp));
}

po_status poi_out_finish(poi_out *o, size_t *needed)
{
    *needed = o->len;
    if (o->len < o->cap) {
        o->buf[o->len] = '\0';
        return PO_OK;
    }
    return PO_EWORKSPACE;
}

po_status poi_out_text(char *buf, size_t cap, size_t *needed,
                       void (*text)(poi_out *o, const void *arg), const void *arg)
{
    poi_out o;
    poi_out_init(&o, NULL, 0);
    text(&o, arg);
    if (o.len < cap) {
        poi_out_init(&o, buf, cap);
        text(&o, arg);
    }
    return poi_out_finish(&o, needed);
}

int poi_name_ok(const char *s, size_t n)
{
    /* what the readers take back: valid UTF-8 (checked here too, so that the writers
     * refuse what poi_lines_next would), no blank, '#' or control character (C0, DEL, C1),
     * and no leading U+FEFF, which at the start of a file reads as a byte-order mark */
    const unsigned char *b = (const unsigned char *)s;
    size_t i = 0;
    if (n == 0 || n >= PO_NAME_MAX)
        return 0;
    if (n >= 3 && b[0] == 0xEF && b[1] == 0xBB && b[2] == 0xBF)
        return 0;
    while (i < n) {
        size_t k = utf8_len(b + i, n - i);
        if (k == 0 || b[i] <= 0x20 || b[i] == '#' || b[i] == 0x7F ||
            (k == 2 && b[i] == 0xC2 && b[i + 1] < 0xA0))
            return 0;
        i += k;
    }
    return 1;
}

size_t poi_name_len(const char *name)
{
    const char *z = (const char *)memchr(name, '\0', PO_NAME_MAX);
    return z ? (size_t)(z - name) : PO_NAME_MAX;
}

/* hash of a name (FNV-1a, 64 bits) */
static unsigned long long name_hash(const char *s, size_t n)
{
    unsigned long long h = 14695981039346656037ull;
    size_t i;
    for (i = 0; i < n; i++)
        h = (h ^ (unsigned char)s[i]) * 1099511628211ull;
    return h;
}

#define NAMES_CHUNK 128

typedef struct name_ref {
    unsigned long long h;
    const char *s;
    size_t n;
} name_ref;

po_status poi_names_unique(const char *buf, size_t len, poi_next_name_fn next, size_t count,
                           po_parse_error *err)
{
    name_ref tab[NAMES_CHUNK];
    char dup[PO_NAME_MAX];
    size_t first, dup_line = 0;
    for (first = 0; first < count; first += NAMES_CHUNK) {
        poi_lines L;
        poi_tok t;
        size_t i = 0, m = 0, j, line;
        poi_lines_init(&L, buf ? buf : "", len);
        while ((line = next(&L, &t)) != 0) {
            unsigned long long h = name_hash(t.s, t.n);
            if (dup_line && line >= dup_line)
                break; /* an earlier repeat is known */
            if (i++ < first)
                continue; /* compared with all later names in an earlier pass */
            for (j = 0; j < m; j++)
                if (tab[j].h == h && tab[j].n == t.n && memcmp(tab[j].s, t.s, t.n) == 0) {
                    dup_line = line;
                    memcpy(dup, t.s, t.n < PO_NAME_MAX ? t.n : PO_NAME_MAX - 1);
                    dup[t.n < PO_NAME_MAX ? t.n : PO_NAME_MAX - 1] = '\0';
                    break;
                }
            if (j == m && m < NAMES_CHUNK) {
                tab[m].h = h;
                tab[m].s = t.s;
                tab[m].n = t.n;
                m++;
            }
        }
    }
    return dup_line ? poi_parse_fail(err, dup_line, "duplicate image name '%s'", dup) : PO_OK;
}

/* |det| of rows a, b, c restricted to columns i, j, k, over the product of their norms */
static double minor_ratio(const double P[12], int i, int j, int k)
{
    double M[9], nr = 1.0;
    int r;
    for (r = 0; r < 3; r++) {
        M[3 * r + 0] = P[4 * r + i];
        M[3 * r + 1] = P[4 * r + j];
        M[3 * r + 2] = P[4 * r + k];
        nr *= poi_norm(M + 3 * r, 3);
    }
    if (!(nr > 0.0))
        return 0.0;
    return fabs(poi_det3(M)) / nr;
}

#define POI_SINGULAR_RATIO 1e-10

int poi_check_P(const double P[12])
{
    if (minor_ratio(P, 0, 1, 2) > POI_SINGULAR_RATIO)
        return 0;
    if (minor_ratio(P, 0, 1, 3) > POI_SINGULAR_RATIO ||
        minor_ratio(P, 0, 2, 3) > POI_SINGULAR_RATIO ||
        minor_ratio(P, 1, 2, 3) > POI_SINGULAR_RATIO)
        return 1;
    return 2;
}
