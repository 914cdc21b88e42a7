/* Shared helpers of the porient tool (porient.c) and its commands (cmd_*.c, cmd.h). */
#ifndef PORIENT_TOOL_H
#define PORIENT_TOOL_H

#include <stddef.h>
#include <stdio.h>

#include "porient.h"

/* sysexits.h values */
#define EX_OK 0
#define EX_USAGE 2 /* command line usage error (as most tools, not sysexits' 64) */
#define EX_DATAERR 65
#define EX_NOINPUT 66
#define EX_SOFTWARE 70
#define EX_IOERR 74

typedef struct pt_input {
    const char *name; /* file name for messages ("<stdin>") */
    char *buf;
    size_t len;
} pt_input;

#define PT_ROW_MAX 27 /* most numbers on an observation line (a trifocal tensor) */

/* rows of numbers: row i has width[i] values at v[stride i], from line[i] of the input;
 * stride is the largest width allowed */
typedef struct pt_rows {
    size_t n, stride;
    size_t nbad; /* malformed lines, each reported on stderr and left out */
    double *v;
    size_t *width;
    size_t *line;
} pt_rows;

int pt_help(const char *cmd, FILE *f);
int pt_usage_error(const char *cmd, const char *fmt, const char *arg);
int pt_exit_code(po_status st);
/* reads path ("-" or NULL: stdin); EX_OK, EX_NOINPUT, EX_IOERR, EX_SOFTWARE (message
 * printed) */
int pt_load(const char *cmd, const char *path, pt_input *in);
int pt_number(const char *s, size_t n, double *v);
/* observation lines with one of the allowed widths. Every malformed line is reported
 * (FILE:LINE: why; the first PT_REPORT_MAX, then their count) and left out; then EX_DATAERR
 * unless keep_going, where out keeps the good rows and out->nbad counts the bad ones (for
 * the commands whose lines are independent: transfer). EX_OK, EX_DATAERR, EX_SOFTWARE. */
int pt_read_rows(const char *cmd, const pt_input *in, const size_t *widths, size_t nwidths,
                 int keep_going, pt_rows *out);
void pt_rows_free(pt_rows *r);
/* numbers as printed (pt_num; --format sets the conversion, pt_set_number_format: 0 or −1
 * for a value that is not "shortest" or "%[.P]C", C one of e E f g G) */
#define PT_NUM_MAX 96
int pt_set_number_format(const char *s);
const char *pt_num(double v, char *buf);
void pt_print_doubles(FILE *f, const double *v, size_t n, const char *sep);
void pt_json_array(FILE *f, const char *key, const double *v, size_t n);
void pt_json_string(FILE *f, const char *s);

int pt_cmd_dlt(int argc, char **argv);
int pt_cmd_decompose(int argc, char **argv);
int pt_cmd_resect(int argc, char **argv);
int pt_cmd_convert(int argc, char **argv);
int pt_cmd_fundamental(int argc, char **argv);
int pt_cmd_relori(int argc, char **argv);
int pt_cmd_homography(int argc, char **argv); /* cmd_homography.c */
int pt_cmd_trifocal(int argc, char **argv);
int pt_cmd_transfer(int argc, char **argv);

#endif
