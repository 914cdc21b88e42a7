/*
 * Private helpers of the exchange format and the importers/exporters: a strict line
 * iterator (UTF-8, control characters, line length), a tokenizer, porient's own decimal
 * number scanner, a locale-independent %.17g formatter and an appending output buffer.
 */
#ifndef PORIENT_EXCHANGE_INTERNAL_H
#define PORIENT_EXCHANGE_INTERNAL_H

#include <stddef.h>

#include "porient/exchange.h"

/* Lines of a buffer; blank and comment-only lines are returned too (ntok 0). */
typedef struct poi_lines {
    const char *buf;
    size_t len, pos;
    size_t lineno; /* of the line last returned */
} poi_lines;

typedef struct poi_tok {
    const char *s;
    size_t n;
} poi_tok;

#define POI_MAXTOK 160 /* tokens stored per line: 1 + 144 covariance values and room */

void poi_lines_init(poi_lines *L, const char *buf, size_t len);

/*
 * The next line: 1 with its content [*s, *s + *n) (newline and a CR before it stripped),
 * 0 at the end of the buffer, -1 on a bad line (BOM, invalid UTF-8, control character,
 * longer than PO_LINE_MAX) with err filled.
 */
int poi_lines_next(poi_lines *L, const char **s, size_t *n, po_parse_error *err);

/* Splits a line at blanks and tabs, up to '#'. Stores up to max tokens, returns the count
 * of all tokens (which may exceed max). */
size_t poi_split(const char *s, size_t n, poi_tok *tok, size_t max);

/* 1 if the token equals the NUL-terminated word. */
int poi_tok_is(const poi_tok *t, const char *word);

/*
 * Strict decimal number: [-+]digits[.digits][(e|E)[-+]digits], converted exactly
 * (correct rounding of the C library's strtod on a decimal-point-free rewrite, so the
 * locale never matters). Returns NULL and sets *v, or a message naming what is wrong
 * (NaN/Inf, hex float, decimal comma, out of range, too long, not a number).
 */
const char *poi_scan_double(const poi_tok *t, double *v);

/* Unsigned decimal integer of at most 9 digits; NULL or a message. */
const char *poi_scan_size(const poi_tok *t, size_t *v);

/* The name token of the next line of a checked text that carries one: the number of that
 * line, or 0 at the end. */
typedef size_t (*poi_next_name_fn)(poi_lines *L, poi_tok *name);

/*
 * PO_OK if the count names of a checked text (those that next finds) are unique, else
 * PO_EPARSE at the line of the first name that repeats an earlier one. No storage but a
 * fixed table: the names are compared chunk by chunk, one pass over the text for each
 * chunk of 128, so that a reader can refuse duplicates before it writes an output.
 */
po_status poi_names_unique(const char *buf, size_t len, poi_next_name_fn next, size_t count,
                           po_parse_error *err);

/* Sets err (if not NULL) to line and a formatted message; returns PO_EPARSE. */
po_status poi_parse_fail(po_parse_error *err, size_t line, const char *fmt, ...);

/* Output text: appends as long as it fits, counts all. */
typedef struct poi_out {
    char *buf;
    size_t cap, len;
} poi_out;

void poi_out_init(poi_out *o, char *buf, size_t cap);
void poi_out_str(poi_out *o, const char *s);
void poi_out_mem(poi_out *o, const char *s, size_t n);
/* " %.17g" of each value (a leading blank before each), locale-independent. */
void poi_out_doubles(poi_out *o, const double *v, size_t n);
void poi_out_size(poi_out *o, size_t v);
/* Terminates the text: PO_OK with *needed = length if it fit with a NUL, else PO_EWORKSPACE. */
po_status poi_out_finish(poi_out *o, size_t *needed);
/* A writer's text: text(o, arg) counted first and written into buf only if it fits with
 * its NUL, so that on PO_EWORKSPACE buf is untouched (outputs never half-written);
 * returns as poi_out_finish. */
po_status poi_out_text(char *buf, size_t cap, size_t *needed,
                       void (*text)(poi_out *o, const void *arg), const void *arg);

/* %.17g of v (finite) into out, exactly as C's printf in the "C" locale, without stdio
 * (print.c); returns the length. */
size_t poi_format_double(double v, char out[32]);
/* decimal digits of v into out; returns the length */
size_t poi_format_size(size_t v, char out[24]);

/* 1 if name is a valid image name: 1 … PO_NAME_MAX − 1 bytes, no byte ≤ 0x20, no '#'
 * (UTF-8 validity is the line iterator's business). */
int poi_name_ok(const char *s, size_t n);

/* Length of a po_camera's name, PO_NAME_MAX if it has no NUL (never reads past the array). */
size_t poi_name_len(const char *name);

/*
 * Checks P: 0 if the left 3×3 is regular, 1 if it is singular but P has rank 3 (a camera
 * at infinity), 2 if P is rank-deficient. Each 3×3 minor relative to the product of its
 * own row norms (so large offsets in the fourth column do not matter).
 */
int poi_check_P(const double P[12]);

#endif /* PORIENT_EXCHANGE_INTERNAL_H */
