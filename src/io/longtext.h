/*
 * Text without a line length limit, for the files whose lines are long by nature (COLMAP's
 * 2D points lines, Bundler's view lists): lines, blank-separated tokens, porient's strict
 * numbers (src/io/longtext.c). The exchange format's own iterator (exchange_internal.h)
 * keeps its PO_LINE_MAX.
 */
#ifndef PORIENT_LONGTEXT_H
#define PORIENT_LONGTEXT_H

#include <stddef.h>

#include "exchange_internal.h"

typedef struct poi_txt {
    const char *b;
    size_t len, pos, line;
    const char *file;
    const char *s; /* the current line [s, s + n) */
    size_t n, at;  /* and the position of the next token in it */
} poi_txt;

/* the next line (CR stripped): 1, 0 at the end, -1 on a control character */
int poi_txt_line(poi_txt *t);
/* the next line that is neither blank nor a '#' comment: 1, 0 at the end, -1 bad */
int poi_txt_record(poi_txt *t);
/* the next token of the current line: 1, or 0 at its end */
int poi_txt_tok(poi_txt *t, poi_tok *tok);
/* the number of tokens of the current line */
size_t poi_txt_ntok(const poi_txt *t);
/* the next token as a strict decimal number / integer (−1 allowed with minus1: then
 * PO_COLMAP_NO_POINT); PO_EPARSE (PO_EUNSUPPORTED beyond size_t) with err */
po_status poi_txt_double(poi_txt *t, double *v, po_parse_error *err);
po_status poi_txt_int(poi_txt *t, size_t *v, int minus1, po_parse_error *err);
/* PO_EPARSE for a control character at the current line */
po_status poi_txt_bad(const poi_txt *t, po_parse_error *err);
/* PO_OK if the current line has no token left */
po_status poi_txt_end(poi_txt *t, po_parse_error *err);

#endif /* PORIENT_LONGTEXT_H */
