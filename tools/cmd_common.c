/*
 * The helpers every command of the porient tool uses: the option loop, words and numbers
 * of option values, the input file arguments, the observation rows and the printing of
 * rows and K, R, X0.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cmd.h"
#include "porient.h"
#include "porient_tool.h"

/* "--": every argument after it is an input file, even one that starts with '-' (set by
 * pt_file_arg / pt_files_arg, read by pt_opt and pt_flag; the tool runs one command) */
static int end_of_options;

/*
 * The common option loop: returns 1 if argv[*i] is the option name and takes its nval
 * values into val, from the following arguments or, GNU style, the first one from
 * "--name=value" (getopt_long's two spellings); *err = 1 when values are missing.
 */
int pt_opt(int argc, char **argv, int *i, const char *name, int nval, char **val,
           int *err)
{
    size_t n = strlen(name);
    int k, first = 0;
    if (end_of_options || strncmp(argv[*i], name, n) != 0)
        return 0;
    if (argv[*i][n] == '=' && nval > 0) {
        val[0] = argv[*i] + n + 1;
        first = 1;
    } else if (argv[*i][n] != '\0') {
        return 0; /* another option that starts with the same letters */
    }
    if (*i + nval - first >= argc) {
        *err = 1;
        return 1;
    }
    for (k = first; k < nval; k++)
        val[k] = argv[*i + 1 + k - first];
    *i += nval - first;
    return 1;
}

/* 1 if arg is the flag (an option without a value) name, before a "--" */
int pt_flag(const char *arg, const char *name)
{
    return !end_of_options && strcmp(arg, name) == 0;
}

int pt_word(const char *s, const char *const *words)
{
    int i;
    for (i = 0; words[i]; i++)
        if (strcmp(s, words[i]) == 0)
            return i;
    return -1;
}

const char *const pt_origins[] = {"corner", "centre", "image-centre", NULL};
const char *const pt_yaxes[] = {"down", "up", NULL};
/* the units line of the exchange format (docs/exchange-format.md): checked here, so that a
 * bad --units is a usage error (2), not the writer's "invalid argument" (65) */
const char *const pt_units[] = {"m", "mm", "cm", "km", "ft", "us-ft", "in", "unitless", NULL};

int pt_parse_size(const char *cmd, char **v, size_t *w, size_t *h)
{
    char *e1, *e2;
    unsigned long a = strtoul(v[0], &e1, 10), b = strtoul(v[1], &e2, 10);
    if (*e1 || *e2 || !*v[0] || !*v[1] || (a == 0) != (b == 0) || a > 999999999 ||
        b > 999999999)
        return pt_usage_error(cmd, "bad --size '%s' (two integers W H)", v[0]);
    *w = a;
    *h = b;
    return EX_OK;
}

/* n numbers from one argument string ("k11 k12 ... k33") */
int pt_parse_numbers(const char *s, double *v, size_t n)
{
    size_t k = 0;
    while (*s && k <= n) {
        size_t len;
        while (*s == ' ' || *s == '\t' || *s == ',')
            s++;
        if (!*s)
            break;
        len = strcspn(s, " \t,");
        if (k == n || !pt_number(s, len, &v[k]))
            return 0;
        k++;
        s += len;
    }
    return k == n;
}

void pt_basename_noext(const char *path, char *out, size_t cap)
{
    const char *b = strrchr(path, '/');
    size_t n;
    const char *dot;
    b = b ? b + 1 : path;
    dot = strrchr(b, '.');
    n = dot && dot != b ? (size_t)(dot - b) : strlen(b);
    if (n >= cap)
        n = cap - 1;
    memcpy(out, b, n);
    out[n] = '\0';
    for (dot = out; *dot; dot++)
        if ((unsigned char)*dot <= 0x20 || *dot == '#')
            out[dot - out] = '_';
    if (!out[0])
        snprintf(out, cap, "camera");
}

int pt_library_error(const char *cmd, const char *what, po_status st)
{
    fprintf(stderr, "porient %s: %s: %s\n", cmd, what, po_strerror(st));
    return pt_exit_code(st);
}

/* "--json", "--" or an option the command does not know (a usage error: "--json=1" too),
 * before a "--"; 1 if arg was taken as such, with *rc its result */
static int option_word(const char *cmd, const char *arg, int *json, int *rc)
{
    *rc = EX_OK;
    if (end_of_options || arg[0] != '-' || !arg[1])
        return 0; /* a file, or "-" for standard input */
    if (strcmp(arg, "--") == 0)
        end_of_options = 1;
    else if (strcmp(arg, "--json") == 0)
        *json = 1;
    else
        *rc = pt_usage_error(cmd, "unknown option '%s'", arg);
    return 1;
}

/* the end of each option loop of a command with one input file: --json, "--", an unknown
 * option or the file */
int pt_file_arg(const char *cmd, const char *arg, int *json, const char **file)
{
    int rc;
    if (option_word(cmd, arg, json, &rc))
        return rc;
    if (*file)
        return pt_usage_error(cmd, "more than one input file ('%s')", arg);
    *file = arg;
    return EX_OK;
}

/* the same for commands with up to PT_MAXPOS input files */
int pt_files_arg(const char *cmd, char *arg, int *json, char **files, int *nfiles)
{
    int rc;
    if (option_word(cmd, arg, json, &rc))
        return rc;
    if (*nfiles >= PT_MAXPOS)
        return pt_usage_error(cmd, "too many files%s", "");
    files[(*nfiles)++] = arg;
    return EX_OK;
}

/* the observation rows of the given widths in file (NULL or "-": stdin); *name (may be
 * NULL) for messages */
int pt_load_rows(const char *cmd, const char *file, const size_t *widths, size_t nw,
                 int keep_going, pt_rows *rows, const char **name)
{
    pt_input in;
    int rc = pt_load(cmd, file, &in);
    if (rc)
        return rc;
    rc = pt_read_rows(cmd, &in, widths, nw, keep_going, rows);
    if (name)
        *name = in.name;
    free(in.buf);
    return rc;
}

/* a line 'label v0 v1 ...' */
void pt_print_row(const char *label, const double *v, size_t n)
{
    printf("%s ", label);
    pt_print_doubles(stdout, v, n, " ");
    printf("\n");
}

/* the members K, R, X0 of a JSON object, each after ", " */
void pt_json_krx(const double K[9], const double R[9], const double X0[3])
{
    printf(", ");
    pt_json_array(stdout, "K", K, 9);
    printf(", ");
    pt_json_array(stdout, "R", R, 9);
    printf(", ");
    pt_json_array(stdout, "X0", X0, 3);
}
