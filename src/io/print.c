/*
 * Text output of the exchange layer without stdio (the no-stdio embedded build keeps the
 * readers' messages and the writers): an exact %.17g of a double, by big-integer decimal
 * expansion of m·2^e, and a small message formatter. Independent of the locale by
 * construction: '.' is always the decimal point.
 */
#include <stdarg.h>
#include <stdint.h>
#include <string.h>

#include "exchange_internal.h"
#include "internal.h"
#include "porient/exchange.h"

/* ---- big unsigned integers in base 10⁹, least significant limb first ------------------ */

#define BIG_LIMBS 90 /* m·5^1074 < 10^768: 86 limbs */
#define BIG_BASE 1000000000u

typedef struct big {
    uint32_t d[BIG_LIMBS];
    int n;
} big;

static void big_set(big *b, uint64_t v)
{
    b->n = 0;
    while (v) {
        b->d[b->n++] = (uint32_t)(v % BIG_BASE);
        v /= BIG_BASE;
    }
}

static void big_mul(big *b, uint32_t f)
{
    uint64_t carry = 0;
    int i;
    for (i = 0; i < b->n; i++) {
        uint64_t t = (uint64_t)b->d[i] * f + carry;
        b->d[i] = (uint32_t)(t % BIG_BASE);
        carry = t / BIG_BASE;
    }
    while (carry && b->n < BIG_LIMBS) {
        b->d[b->n++] = (uint32_t)(carry % BIG_BASE);
        carry /= BIG_BASE;
    }
}

/* decimal digits of b (nonzero) into s; returns their count */
static int big_digits(const big *b, char *s)
{
    int i, k, n = 0;
    uint32_t top = b->d[b->n - 1];
    char tmp[10];
    for (k = 0; top; top /= 10)
        tmp[k++] = (char)('0' + top % 10);
    while (k)
        s[n++] = tmp[--k];
    for (i = b->n - 2; i >= 0; i--) {
        uint32_t v = b->d[i];
        for (k = 8; k >= 0; k--, v /= 10)
            s[n + k] = (char)('0' + v % 10);
        n += 9;
    }
    return n;
}

/* ---- %.17g ------------------------------------------------------------------------------ */

#define SIG 17

size_t poi_format_double(double v, char out[32])
{
    char digits[BIG_LIMBS * 9 + 16];
    big b;
    int k2, e, L, X, i, n = 0, neg = signbit(v) != 0;
    uint64_t m;
    double f;
    if (neg)
        out[n++] = '-';
    if (v == 0.0) {
        out[n++] = '0';
        out[n] = '\0';
        return (size_t)n;
    }
    /* |v| = m · 2^e exactly, m < 2^53 */
    f = frexp(fabs(v), &k2);
    m = (uint64_t)ldexp(f, 53);
    e = k2 - 53;
    while (!(m & 1u) && e < 0) { /* fewer factors of 5 to multiply in */
        m >>= 1;
        e++;
    }
    big_set(&b, m);
    if (e >= 0) {
        for (i = e; i >= 29; i -= 29)
            big_mul(&b, 1u << 29);
        big_mul(&b, 1u << i);
    } else {
        /* m · 2^e = m · 5^−e / 10^−e */
        for (i = -e; i >= 13; i -= 13)
            big_mul(&b, 1220703125u); /* 5^13 */
        for (; i > 0; i--)
            big_mul(&b, 5u);
    }
    L = big_digits(&b, digits);
    X = L - 1 + (e < 0 ? e : 0); /* decimal exponent of the first digit */
    if (L > SIG) {
        /* round half to even on the exact expansion (as printf in the default mode) */
        int up = digits[SIG] > '5', j;
        if (digits[SIG] == '5') {
            for (j = SIG + 1; j < L && digits[j] == '0'; j++)
                ;
            up = j < L || ((digits[SIG - 1] - '0') & 1);
        }
        L = SIG;
        if (up) {
            for (j = SIG - 1; j >= 0 && digits[j] == '9'; j--)
                digits[j] = '0';
            if (j >= 0) {
                digits[j]++;
            } else {
                memmove(digits + 1, digits, SIG - 1);
                digits[0] = '1';
                X++;
            }
        }
    }
    while (L > 1 && digits[L - 1] == '0') /* %g strips trailing zeros */
        L--;
    if (X < -4 || X >= SIG) {
        int ax = X < 0 ? -X : X;
        out[n++] = digits[0];
        if (L > 1) {
            out[n++] = '.';
            memcpy(out + n, digits + 1, (size_t)(L - 1));
            n += L - 1;
        }
        out[n++] = 'e';
        out[n++] = X < 0 ? '-' : '+';
        if (ax >= 100)
            out[n++] = (char)('0' + ax / 100);
        out[n++] = (char)('0' + ax / 10 % 10);
        out[n++] = (char)('0' + ax % 10);
    } else if (X >= 0) {
        for (i = 0; i <= X; i++)
            out[n++] = i < L ? digits[i] : '0';
        if (L > X + 1) {
            out[n++] = '.';
            memcpy(out + n, digits + X + 1, (size_t)(L - X - 1));
            n += L - X - 1;
        }
    } else {
        out[n++] = '0';
        out[n++] = '.';
        for (i = 0; i < -X - 1; i++)
            out[n++] = '0';
        memcpy(out + n, digits, (size_t)L);
        n += L;
    }
    out[n] = '\0';
    return (size_t)n;
}

size_t poi_format_size(size_t v, char out[24])
{
    char tmp[24];
    size_t k = 0, n = 0;
    do {
        tmp[k++] = (char)('0' + v % 10);
        v /= 10;
    } while (v);
    while (k)
        out[n++] = tmp[--k];
    out[n] = '\0';
    return n;
}

/* ---- messages ------------------------------------------------------------------------- */

/* appends s[0 … n) to out (capacity cap, NUL kept) */
static void put(char *out, size_t cap, size_t *len, const char *s, size_t n)
{
    while (n-- && *len + 1 < cap)
        out[(*len)++] = *s++;
    out[*len] = '\0';
}

/*
 * The printf subset the messages use: %s and %.Ns, %d, %u, %lu, %ld, and %0NX for a byte
 * in hex; %% for a percent sign.
 */
static void vformat(char *out, size_t cap, const char *fmt, va_list ap)
{
    size_t len = 0;
    out[0] = '\0';
    while (*fmt) {
        const char *p = strchr(fmt, '%');
        size_t prec = (size_t)-1, width = 0;
        int lng = 0;
        char num[32];
        if (!p) {
            put(out, cap, &len, fmt, strlen(fmt));
            return;
        }
        put(out, cap, &len, fmt, (size_t)(p - fmt));
        p++;
        while (*p >= '0' && *p <= '9')
            width = width * 10 + (size_t)(*p++ - '0');
        if (*p == '.') {
            prec = 0;
            for (p++; *p >= '0' && *p <= '9'; p++)
                prec = prec * 10 + (size_t)(*p - '0');
        }
        if (*p == 'l')
            lng = 1, p++;
        switch (*p) {
        case 's': {
            const char *s = va_arg(ap, const char *);
            size_t n = strlen(s);
            put(out, cap, &len, s, n < prec ? n : prec);
            break;
        }
        case 'd': {
            long v = lng ? va_arg(ap, long) : (long)va_arg(ap, int);
            unsigned long a = v < 0 ? 0ul - (unsigned long)v : (unsigned long)v;
            if (v < 0)
                put(out, cap, &len, "-", 1);
            put(out, cap, &len, num, poi_format_size((size_t)a, num));
            break;
        }
        case 'u': {
            unsigned long v = lng ? va_arg(ap, unsigned long) : va_arg(ap, unsigned);
            put(out, cap, &len, num, poi_format_size((size_t)v, num));
            break;
        }
        case 'X': {
            unsigned v = va_arg(ap, unsigned);
            size_t k = 0, i;
            char hex[16];
            do {
                hex[k++] = "0123456789ABCDEF"[v & 15u];
                v >>= 4;
            } while (v && k < sizeof hex);
            while (k < width && k < sizeof hex)
                hex[k++] = '0';
            for (i = 0; i < k; i++)
                num[i] = hex[k - 1 - i];
            put(out, cap, &len, num, k);
            break;
        }
        case '%':
            put(out, cap, &len, "%", 1);
            break;
        default: /* not used by the library's messages */
            put(out, cap, &len, "?", 1);
            if (!*p)
                return;
            break;
        }
        fmt = p + 1;
    }
}

po_status poi_parse_fail(po_parse_error *err, size_t line, const char *fmt, ...)
{
    if (err) {
        va_list ap;
        err->line = line;
        va_start(ap, fmt);
        vformat(err->message, sizeof err->message, fmt, ap);
        va_end(ap);
    }
    return PO_EPARSE;
}
