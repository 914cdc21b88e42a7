/*
 * The subcommands of the porient tool: each parses its options, reads its input with the
 * helpers of porient.c, calls the library and prints text or JSON on stdout.
 */
#define _POSIX_C_SOURCE 200809L /* isatty, fileno */
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "porient.h"
#include "porient_tool.h"

#define MAXPOS 64 /* positional arguments */

/* the common option loop: returns 1 if argv[*i] is opt and takes nval values into val */
static int opt(int argc, char **argv, int *i, const char *name, int nval, char **val,
               int *err)
{
    int k;
    if (strcmp(argv[*i], name) != 0)
        return 0;
    if (*i + nval >= argc) {
        *err = 1;
        return 1;
    }
    for (k = 0; k < nval; k++)
        val[k] = argv[*i + 1 + k];
    *i += nval;
    return 1;
}

static int word(const char *s, const char *const *words)
{
    int i;
    for (i = 0; words[i]; i++)
        if (strcmp(s, words[i]) == 0)
            return i;
    return -1;
}

static const char *const origins[] = {"corner", "centre", "image-centre", NULL};
static const char *const yaxes[] = {"down", "up", NULL};

static int parse_size(const char *cmd, char **v, size_t *w, size_t *h)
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
static int parse_numbers(const char *s, double *v, size_t n)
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

static void basename_noext(const char *path, char *out, size_t cap)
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

static int library_error(const char *cmd, const char *what, po_status st)
{
    fprintf(stderr, "porient %s: %s: %s\n", cmd, what, po_strerror(st));
    return pt_exit_code(st);
}

/* the end of each option loop of a command with one input file: --json, an unknown option
 * or the file */
static int file_arg(const char *cmd, const char *arg, int *json, const char **file)
{
    if (strcmp(arg, "--json") == 0)
        *json = 1;
    else if (arg[0] == '-' && arg[1])
        return pt_usage_error(cmd, "unknown option '%s'", arg);
    else if (!*file)
        *file = arg;
    else
        return pt_usage_error(cmd, "more than one input file ('%s')", arg);
    return EX_OK;
}

/* the same for commands with up to MAXPOS input files */
static int files_arg(const char *cmd, char *arg, int *json, char **files, int *nfiles)
{
    if (strcmp(arg, "--json") == 0)
        *json = 1;
    else if (arg[0] == '-' && arg[1])
        return pt_usage_error(cmd, "unknown option '%s'", arg);
    else if (*nfiles < MAXPOS)
        files[(*nfiles)++] = arg;
    else
        return pt_usage_error(cmd, "too many files%s", "");
    return EX_OK;
}

/* the observation rows of the given widths in file (NULL or "-": stdin); *name (may be
 * NULL) for messages */
static int load_rows(const char *cmd, const char *file, const size_t *widths, size_t nw,
                     pt_rows *rows, const char **name)
{
    pt_input in;
    int rc = pt_load(cmd, file, &in);
    if (rc)
        return rc;
    rc = pt_read_rows(cmd, &in, widths, nw, rows);
    if (name)
        *name = in.name;
    free(in.buf);
    return rc;
}

/* a line 'label v0 v1 ...' */
static void print_row(const char *label, const double *v, size_t n)
{
    printf("%s ", label);
    pt_print_doubles(stdout, v, n, " ");
    printf("\n");
}

/* the members K, R, X0 of a JSON object, each after ", " */
static void json_krx(const double K[9], const double R[9], const double X0[3])
{
    printf(", ");
    pt_json_array(stdout, "K", K, 9);
    printf(", ");
    pt_json_array(stdout, "R", R, 9);
    printf(", ");
    pt_json_array(stdout, "X0", X0, 3);
}

/* an exchange file into a malloc'ed text *out of *len bytes (NUL-terminated) */
static int exchange_text(const char *cmd, const po_exchange_header *h, size_t n,
                         const po_camera *c, unsigned flags, char **out, size_t *len)
{
    size_t need;
    char *buf;
    po_status st = po_exchange_write(h, n, c, flags, NULL, 0, &need);
    *out = NULL;
    if (st != PO_EWORKSPACE)
        return library_error(cmd, "cannot write the exchange format", st);
    buf = malloc(need + 1);
    if (!buf) {
        fprintf(stderr, "porient %s: out of memory\n", cmd);
        return EX_SOFTWARE;
    }
    st = po_exchange_write(h, n, c, flags, buf, need + 1, &need);
    if (st) {
        free(buf);
        return library_error(cmd, "cannot write the exchange format", st);
    }
    *out = buf;
    *len = need;
    return EX_OK;
}

/* writes an exchange file to stdout (write errors: main's final flush) */
static int print_exchange(const char *cmd, const po_exchange_header *h, size_t n,
                          const po_camera *c, unsigned flags)
{
    char *buf;
    size_t len;
    int rc = exchange_text(cmd, h, n, c, flags, &buf, &len);
    if (rc == EX_OK)
        fwrite(buf, 1, len, stdout);
    free(buf);
    return rc;
}

/* ---- --ransac and its options, shared by dlt, fundamental, relori and trifocal ------- */

/* Progress of a robust run on stderr, only when stderr is a terminal (robust_options
 * checks): the first sample at once, then at most ten updates a second, on one line
 * ('\r'). */
typedef struct progress_state {
    const char *cmd;
    double last; /* seconds of the last update (CLOCK_MONOTONIC) */
    int shown;
} progress_state;

static double seconds(void)
{
    struct timespec t;
    if (clock_gettime(CLOCK_MONOTONIC, &t) != 0)
        return 0.0;
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static int progress(void *user, size_t iteration, size_t bound, size_t inliers)
{
    progress_state *p = (progress_state *)user;
    double now = seconds();
    if (p->shown && now - p->last < 0.1)
        return 0;
    p->shown = 1;
    p->last = now;
    fprintf(stderr, "\rporient %s: %lu samples drawn (bound %lu), best %lu inliers   ", p->cmd,
            (unsigned long)iteration, (unsigned long)bound, (unsigned long)inliers);
    fflush(stderr);
    return 0;
}

/* Why the sampling stopped (po_robust_info.stop_reason): a name for text and JSON, and
 * whether the run ended below the requested confidence. A stop code the library appends
 * gets a row here; one this table lacks prints as "unknown (N)" and warns. */
static const struct {
    int code;
    const char *name;
    int below_confidence;
} stop_reasons[] = {
    {PO_STOP_CONFIDENCE, "confidence", 0},
    {PO_STOP_MAX_ITERATIONS, "max-iterations", 1},
    {PO_STOP_CANCELLED, "cancelled", 1},
    {PO_STOP_NO_MODEL, "no-model", 1},
    {PO_STOP_UNCONFIRMED, "unconfirmed", 1},
};

/* the name of stop code c in buf (at least 32 bytes); *below: 1 if the run stopped below
 * its confidence (also for an unknown code: better a needless warning than none) */
static const char *stop_name(int c, char *buf, size_t cap, int *below)
{
    size_t i;
    for (i = 0; i < sizeof stop_reasons / sizeof stop_reasons[0]; i++)
        if (stop_reasons[i].code == c) {
            *below = stop_reasons[i].below_confidence;
            return stop_reasons[i].name;
        }
    *below = 1;
    snprintf(buf, cap, "unknown (%d)", c);
    return buf;
}

#define MAX_WARNINGS 4

/* The state of one estimating command: the --ransac options, the run's statistics and
 * inlier flags, and the warnings (printed on stderr when raised, listed again in --json). */
typedef struct estimate {
    const char *cmd;
    int ransac;
    const char *needs_ransac; /* a sampling option given (an error without --ransac) */
    po_robust_options o;
    po_robust_info info;
    progress_state ps;
    size_t n;             /* observations */
    unsigned char *mask;  /* n inlier flags (--ransac) */
    size_t n_inliers;
    int nwarn;
    char warn[MAX_WARNINGS][320];
} estimate;

static void estimate_init(estimate *e, const char *cmd)
{
    memset(e, 0, sizeof *e);
    e->cmd = cmd;
    po_robust_options_init(&e->o);
    e->info.size = sizeof e->info;
    e->ps.cmd = cmd;
}

static void estimate_free(estimate *e)
{
    free(e->mask);
    e->mask = NULL;
}

/* a warning: on stderr now, in the JSON's "warnings" later */
static void warning(estimate *e, const char *fmt, ...)
{
    char *w = e->warn[e->nwarn < MAX_WARNINGS ? e->nwarn : MAX_WARNINGS - 1];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(w, sizeof e->warn[0], fmt, ap);
    va_end(ap);
    fprintf(stderr, "porient %s: warning: %s\n", e->cmd, w);
    if (e->nwarn < MAX_WARNINGS)
        e->nwarn++;
}

/* an unsigned decimal integer, digits only, no overflow */
static int parse_count(const char *s, unsigned long *v)
{
    char *end;
    if (!(*s >= '0' && *s <= '9'))
        return 0;
    errno = 0;
    *v = strtoul(s, &end, 10);
    return !*end && errno == 0;
}

/* 1 if argv[*i] is --ransac, --threshold, --confidence, --max-iterations or --seed
 * (taken into e); *rc is then EX_OK or the usage error */
static int robust_arg(estimate *e, int argc, char **argv, int *i, int *rc)
{
    char *v[1];
    int err = 0;
    unsigned long u;
    *rc = EX_OK;
    if (strcmp(argv[*i], "--ransac") == 0) {
        e->ransac = 1;
        return 1;
    }
    if (opt(argc, argv, i, "--threshold", 1, v, &err)) {
        if (!err && !(pt_number(v[0], strlen(v[0]), &e->o.threshold) && e->o.threshold > 0))
            *rc = pt_usage_error(e->cmd, "bad --threshold '%s' (pixels, > 0)", v[0]);
    } else if (opt(argc, argv, i, "--confidence", 1, v, &err)) {
        if (!err && !(pt_number(v[0], strlen(v[0]), &e->o.confidence) &&
                      e->o.confidence > 0 && e->o.confidence < 1))
            *rc = pt_usage_error(e->cmd, "bad --confidence '%s' (between 0 and 1, e.g. 0.999)",
                                 v[0]);
        e->needs_ransac = "--confidence";
    } else if (opt(argc, argv, i, "--max-iterations", 1, v, &err)) {
        if (!err && !(parse_count(v[0], &u) && u >= 1))
            *rc = pt_usage_error(e->cmd, "bad --max-iterations '%s' (an integer >= 1)", v[0]);
        else if (!err)
            e->o.max_iterations = (size_t)u;
        e->needs_ransac = "--max-iterations";
    } else if (opt(argc, argv, i, "--seed", 1, v, &err)) {
        if (!err && !parse_count(v[0], &e->o.seed))
            *rc = pt_usage_error(e->cmd, "bad --seed '%s' (an unsigned integer)", v[0]);
        e->needs_ransac = "--seed";
    } else {
        return 0;
    }
    if (err)
        *rc = pt_usage_error(e->cmd, "option '%s' needs a value", argv[*i]);
    return 1;
}

/* after the option loop: the sampling options mean nothing without --ransac (--threshold
 * does: the scale of the outlier hint) */
static int robust_check(const estimate *e)
{
    if (e->needs_ransac && !e->ransac)
        return pt_usage_error(e->cmd, "%s needs --ransac", e->needs_ransac);
    return EX_OK;
}

/* the options for a po_ransac_* call over n observations (mask allocated); NULL if out of
 * memory (message printed) */
static const po_robust_options *robust_begin(estimate *e, size_t n)
{
    e->n = n;
    e->mask = malloc(n + 1);
    if (!e->mask) {
        fprintf(stderr, "porient %s: out of memory\n", e->cmd);
        return NULL;
    }
    e->o.info = &e->info;
    if (isatty(fileno(stderr))) {
        e->o.progress = progress;
        e->o.progress_user = &e->ps;
    }
    return &e->o;
}

/* after the po_ransac_* call: closes the progress line; on success the warning if the run
 * stopped below its confidence */
static void robust_end(estimate *e, po_status st)
{
    char buf[32];
    int below;
    const char *name = stop_name(e->info.stop_reason, buf, sizeof buf, &below);
    if (e->ps.shown)
        fprintf(stderr, "\rporient %s: %lu samples drawn, %lu inliers%30s\n", e->cmd,
                (unsigned long)e->info.iterations, (unsigned long)e->info.n_inliers, "");
    if (st == PO_EDEGENERATE && e->info.stop_reason == PO_STOP_NO_MODEL)
        fprintf(stderr,
                "porient %s: none of the %lu samples drawn gave a model (degenerate data, or "
                "too few samples for this outlier ratio: raise --max-iterations)\n",
                e->cmd, (unsigned long)e->info.iterations);
    if (st == PO_OK && below)
        warning(e,
                "RANSAC stopped after %lu of at most %lu samples (stop reason %s), below the "
                "requested confidence %g (%lu of %lu inliers): the estimate may be wrong; "
                "raise --max-iterations",
                (unsigned long)e->info.iterations, (unsigned long)e->info.cap, name,
                e->o.confidence, (unsigned long)e->n_inliers, (unsigned long)e->n);
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/*
 * "No silent wrong answer" without --ransac: the residuals r (n of them, pixels; sorted in
 * place) of a least-squares estimate hint at outliers when their RMS is above the inlier
 * threshold (exact data has tiny residuals of any spread) and either their median is too
 * (most observations do not fit: a fit pulled by many outliers) or the RMS is far above the
 * median (a heavy tail: about 1.2 times for Gaussian image errors, 1.5 for Sampson
 * distances). A hint on stderr, not an error.
 */
static void outlier_hint(estimate *e, double *r, size_t n, const char *what)
{
    double sum = 0.0, rms, med, t = e->o.threshold;
    size_t i;
    if (e->ransac || n < 8)
        return;
    qsort(r, n, sizeof *r, cmp_double);
    for (i = 0; i < n; i++)
        sum += r[i] * r[i];
    rms = sqrt(sum / (double)n);
    med = n % 2 ? r[n / 2] : 0.5 * (r[n / 2 - 1] + r[n / 2]);
    if (rms > t && (med > t || rms > 3.0 * med))
        warning(e,
                "the %s are large (RMS %.3g px, median %.3g px, max %.3g px; --threshold %g "
                "px): outliers? a least-squares estimate may be far off; try --ransac",
                what, rms, med, r[n - 1], t);
}

/* the text report of a robust run: comment lines (so that the output stays an exchange
 * file, a tensor file, ...): the summary, then the inlier flags in input order */
static void robust_text(const estimate *e)
{
    char buf[32];
    int below;
    size_t k;
    if (!e->ransac)
        return;
    printf("# ransac: %lu of %lu inliers (threshold %g px, inlier RMS %.3g px), %lu samples "
           "(max %lu, confidence %g, seed %lu), stop: %s\n",
           (unsigned long)e->n_inliers, (unsigned long)e->n, e->o.threshold, e->info.rms,
           (unsigned long)e->info.iterations, (unsigned long)e->info.cap,
           e->o.confidence, e->o.seed, stop_name(e->info.stop_reason, buf, sizeof buf, &below));
    for (k = 0; k < e->n; k++)
        printf("%s%d%s", k % 40 ? " " : "# mask ", e->mask[k] ? 1 : 0,
               k % 40 == 39 || k + 1 == e->n ? "\n" : "");
}

/* the JSON members of a robust run and the warnings, each after ", " */
static void robust_json(const estimate *e)
{
    char buf[32];
    int below, k;
    size_t i;
    if (e->ransac) {
        const char *name = stop_name(e->info.stop_reason, buf, sizeof buf, &below);
        printf(", \"inliers\": %lu, \"mask\": [", (unsigned long)e->n_inliers);
        for (i = 0; i < e->n; i++)
            printf("%s%d", i ? ", " : "", e->mask[i] ? 1 : 0);
        printf("], \"ransac\": {\"threshold\": %.17g, \"confidence\": %.17g, "
               "\"max_iterations\": %lu, \"seed\": %lu, \"samples\": %lu, \"models\": %lu, "
               "\"rms\": %.17g, \"confidence_reached\": %.17g, \"stop_reason\": ",
               e->o.threshold, e->o.confidence, (unsigned long)e->info.cap, e->o.seed,
               (unsigned long)e->info.iterations, (unsigned long)e->info.models, e->info.rms,
               e->info.confidence);
        pt_json_string(stdout, name);
        printf(", \"below_confidence\": %s}", below ? "true" : "false");
    }
    printf(", \"warnings\": [");
    for (k = 0; k < e->nwarn; k++) {
        printf("%s", k ? ", " : "");
        pt_json_string(stdout, e->warn[k]);
    }
    printf("]");
}

/* ---- dlt ------------------------------------------------------------------------------ */

int pt_cmd_dlt(int argc, char **argv)
{
    const char *cmd = "dlt", *file = NULL, *units = "unitless", *src;
    char *v[2], name[PO_NAME_MAX] = "";
    int i, err = 0, json = 0, derived = 1, rc;
    size_t width = 0, height = 0, k, used = 0, widths[1] = {5};
    po_exchange_header h;
    po_camera cam;
    pt_rows rows;
    double *x, *X, *res, sum = 0.0, emax = 0.0, rms;
    po_status st;
    estimate est;
    estimate_init(&est, cmd);
    po_exchange_header_init(&h);
    for (i = 1; i < argc; i++) {
        if (robust_arg(&est, argc, argv, &i, &rc)) {
            if (rc)
                return rc;
        } else if (opt(argc, argv, &i, "--name", 1, v, &err)) {
            if (!err)
                snprintf(name, sizeof name, "%s", v[0]);
        } else if (opt(argc, argv, &i, "--size", 2, v, &err)) {
            if (!err && (rc = parse_size(cmd, v, &width, &height)))
                return rc;
        } else if (opt(argc, argv, &i, "--origin", 1, v, &err)) {
            if (!err && (h.origin = word(v[0], origins)) < 0)
                return pt_usage_error(cmd, "unknown --origin '%s'", v[0]);
        } else if (opt(argc, argv, &i, "--yaxis", 1, v, &err)) {
            if (!err && (h.yaxis = word(v[0], yaxes)) < 0)
                return pt_usage_error(cmd, "unknown --yaxis '%s'", v[0]);
        } else if (opt(argc, argv, &i, "--units", 1, v, &err)) {
            if (!err)
                units = v[0];
        } else if (strcmp(argv[i], "--no-derived") == 0) {
            derived = 0;
        } else if ((rc = file_arg(cmd, argv[i], &json, &file))) {
            return rc;
        }
        if (err)
            return pt_usage_error(cmd, "option '%s' needs a value", argv[i]);
    }
    if ((rc = robust_check(&est)))
        return rc;
    if (strlen(units) >= sizeof h.units)
        return pt_usage_error(cmd, "unknown --units '%s'", units);
    strcpy(h.units, units);
    if (!name[0])
        basename_noext(file && strcmp(file, "-") ? file : "camera", name, sizeof name);
    if ((rc = load_rows(cmd, file, widths, 1, &rows, &src)))
        return rc;
    if (rows.n < 6) {
        fprintf(stderr, "porient %s: %s: %lu points, the DLT needs at least 6\n", cmd, src,
                (unsigned long)rows.n);
        pt_rows_free(&rows);
        return EX_DATAERR;
    }
    x = malloc(rows.n * 3 * sizeof *x);
    X = malloc(rows.n * 4 * sizeof *X);
    res = malloc(rows.n * sizeof *res);
    if (!x || !X || !res) {
        free(x), free(X), free(res), pt_rows_free(&rows);
        return EX_SOFTWARE;
    }
    for (k = 0; k < rows.n; k++) {
        const double *r = rows.v + rows.stride * k;
        x[3 * k] = r[0], x[3 * k + 1] = r[1], x[3 * k + 2] = 1.0;
        X[4 * k] = r[2], X[4 * k + 1] = r[3], X[4 * k + 2] = r[4], X[4 * k + 3] = 1.0;
    }
    po_camera_init(&cam);
    snprintf(cam.name, sizeof cam.name, "%s", name);
    cam.width = width;
    cam.height = height;
    if (est.ransac) {
        const po_robust_options *o = robust_begin(&est, rows.n);
        st = o ? po_ransac_dlt(rows.n, x, X, o, cam.P, est.mask, &est.n_inliers) : PO_ENOMEM;
        if (o)
            robust_end(&est, st);
    } else {
        st = po_dlt(rows.n, x, X, cam.P);
    }
    if (st == PO_OK) {
        /* the reprojection errors of the points used: all, or the inliers */
        for (k = 0; k < rows.n; k++) {
            const double *P = cam.P, *Xk = X + 4 * k;
            double u = P[0] * Xk[0] + P[1] * Xk[1] + P[2] * Xk[2] + P[3];
            double w = P[8] * Xk[0] + P[9] * Xk[1] + P[10] * Xk[2] + P[11];
            double vv = P[4] * Xk[0] + P[5] * Xk[1] + P[6] * Xk[2] + P[7];
            double e2 = (u / w - x[3 * k]) * (u / w - x[3 * k]) +
                        (vv / w - x[3 * k + 1]) * (vv / w - x[3 * k + 1]);
            if (est.ransac && !est.mask[k])
                continue;
            res[used++] = sqrt(e2);
            sum += e2;
            if (e2 > emax)
                emax = e2;
        }
        cam.has_krx = derived && po_decompose_krx(cam.P, cam.K, cam.R, cam.X0) == PO_OK;
    }
    free(x), free(X);
    if (st) {
        fprintf(stderr, "porient %s: %s: DLT failed: %s\n", cmd, src, po_strerror(st));
        free(res), estimate_free(&est), pt_rows_free(&rows);
        return pt_exit_code(st);
    }
    rms = used ? sqrt(sum / (double)used) : 0.0;
    outlier_hint(&est, res, used, "reprojection errors");
    free(res);
    if (json) {
        printf("{\"name\": ");
        pt_json_string(stdout, cam.name);
        printf(", \"n\": %lu, \"rms\": %.17g, ", (unsigned long)rows.n, rms);
        pt_json_array(stdout, "P", cam.P, 12);
        if (cam.has_krx)
            json_krx(cam.K, cam.R, cam.X0);
        robust_json(&est);
        printf("}\n");
        rc = EX_OK;
    } else {
        rc = print_exchange(cmd, &h, 1, &cam, 0);
        if (rc == EX_OK) {
            printf("# dlt: %lu points of %s, reprojection RMS %.3f px, max %.3f px%s\n",
                   (unsigned long)rows.n, src, rms, sqrt(emax),
                   est.ransac ? " (of the inliers)" : "");
            robust_text(&est);
        }
    }
    estimate_free(&est);
    pt_rows_free(&rows);
    return rc;
}

/* ---- reading cameras of any supported format ---------------------------------------- */

enum { F_PCAM, F_VGG, F_PIX4D, F_COLMAP };
static const char *const formats[] = {"pcam", "vgg", "pix4d", "colmap", NULL};

typedef struct camset {
    po_exchange_header h;
    po_camera *cams; /* one block: the cameras, then their grids */
    size_t n;
} camset;

static void camset_free(camset *s)
{
    free(s->cams);
    s->cams = NULL;
    s->n = 0;
}

static int parse_failed(const char *cmd, const char *file, const po_parse_error *e,
                        po_status st)
{
    if (st == PO_EPARSE)
        fprintf(stderr, "porient %s: %s:%lu: %s\n", cmd, file, (unsigned long)e->line,
                e->message);
    else
        fprintf(stderr, "porient %s: %s: %s\n", cmd, file, po_strerror(st));
    return pt_exit_code(st);
}

/* files[0 … nfiles) in format fmt into s; origin/yaxis < 0: the format's default */
static int read_cameras(const char *cmd, int fmt, char **files, int nfiles,
                        const char *offset_file, int origin, int yaxis, size_t width,
                        size_t height, camset *s)
{
    po_parse_error e;
    pt_input in;
    po_status st;
    int rc, k;
    memset(s, 0, sizeof *s);
    memset(&e, 0, sizeof e);
    po_exchange_header_init(&s->h);
    strcpy(s->h.units, "unitless");
    s->h.yaxis = yaxis < 0 ? PO_YAXIS_DOWN : yaxis;
    if (fmt == F_PCAM) {
        if (nfiles > 1)
            return pt_usage_error(cmd, "one exchange file at a time ('%s')", files[1]);
        if ((rc = pt_load(cmd, nfiles ? files[0] : NULL, &in)))
            return rc;
        {
            /* caller buffers (not po_exchange_read_alloc: the tool works in no-malloc
             * builds of the library too) */
            size_t ng, n2, ng2;
            st = po_exchange_read(in.buf, in.len, NULL, NULL, 0, NULL, 0, &s->n, &ng, &e);
            if (st == PO_OK) {
                s->cams = malloc(s->n * sizeof *s->cams + ng * sizeof(double) + 1);
                st = !s->cams ? PO_ENOMEM
                              : po_exchange_read(in.buf, in.len, &s->h, s->cams, s->n,
                                                 (double *)(void *)(s->cams + s->n), ng, &n2,
                                                 &ng2, &e);
            }
        }
        free(in.buf);
        if (st) {
            camset_free(s);
            return parse_failed(cmd, in.name, &e, st);
        }
        return EX_OK;
    }
    if (fmt == F_VGG) {
        s->h.origin = origin < 0 ? PO_ORIGIN_CENTRE : origin;
        if (nfiles == 0)
            return pt_usage_error(cmd, "vgg input needs .P files%s", "");
        s->cams = calloc((size_t)nfiles, sizeof *s->cams);
        if (!s->cams)
            return EX_SOFTWARE;
        for (k = 0; k < nfiles; k++) {
            po_camera *c = &s->cams[k];
            size_t j;
            if ((rc = pt_load(cmd, files[k], &in)))
                return camset_free(s), rc;
            st = po_vgg_read(in.buf, in.len, c->P, &e);
            free(in.buf);
            if (st)
                return camset_free(s), parse_failed(cmd, in.name, &e, st);
            basename_noext(files[k], c->name, sizeof c->name);
            c->width = width;
            c->height = height;
            for (j = 0; j < (size_t)k; j++)
                if (strcmp(s->cams[j].name, c->name) == 0) {
                    fprintf(stderr, "porient %s: %s: duplicate image name '%s'\n", cmd,
                            files[k], c->name);
                    return camset_free(s), EX_DATAERR;
                }
            s->n++;
        }
        return EX_OK;
    }
    if (fmt == F_PIX4D) {
        size_t n, j;
        s->h.origin = origin < 0 ? PO_ORIGIN_CORNER : origin;
        if (nfiles != 1)
            return pt_usage_error(cmd, "pix4d input: one pmatrix.txt (and --offset FILE)%s",
                                  "");
        if (offset_file) {
            if ((rc = pt_load(cmd, offset_file, &in)))
                return rc;
            st = po_pix4d_read_offset(in.buf, in.len, s->h.offset, &e);
            free(in.buf);
            if (st)
                return parse_failed(cmd, in.name, &e, st);
            s->h.has_offset = 1;
        }
        if ((rc = pt_load(cmd, files[0], &in)))
            return rc;
        st = po_pix4d_read_pmatrix(in.buf, in.len, NULL, 0, &n, &e);
        if (st == PO_OK) {
            s->cams = calloc(n ? n : 1, sizeof *s->cams);
            st = s->cams ? po_pix4d_read_pmatrix(in.buf, in.len, s->cams, n, &s->n, &e)
                         : PO_ENOMEM;
        }
        free(in.buf);
        if (st)
            return camset_free(s), parse_failed(cmd, in.name, &e, st);
        for (j = 0; j < s->n; j++)
            s->cams[j].width = width, s->cams[j].height = height;
        return EX_OK;
    }
    /* COLMAP: cameras.txt images.txt */
    {
        pt_input ci;
        size_t n;
        s->h.origin = origin < 0 ? PO_ORIGIN_CENTRE : origin;
        if (nfiles != 2)
            return pt_usage_error(cmd, "colmap input: cameras.txt images.txt%s", "");
        if ((rc = pt_load(cmd, files[0], &ci)))
            return rc;
        if ((rc = pt_load(cmd, files[1], &in)))
            return free(ci.buf), rc;
        st = po_colmap_read(ci.buf, ci.len, in.buf, in.len, s->h.origin, s->h.yaxis, NULL, 0,
                            &n, &e);
        if (st == PO_OK) {
            s->cams = calloc(n ? n : 1, sizeof *s->cams);
            st = s->cams ? po_colmap_read(ci.buf, ci.len, in.buf, in.len, s->h.origin,
                                          s->h.yaxis, s->cams, n, &s->n, &e)
                         : PO_ENOMEM;
        }
        free(ci.buf);
        free(in.buf);
        if (st) {
            const char *where = strncmp(e.message, "cameras.txt", 11) == 0 ? ci.name : in.name;
            return camset_free(s), parse_failed(cmd, where, &e, st);
        }
        return EX_OK;
    }
}

/* ---- decompose ------------------------------------------------------------------------ */

int pt_cmd_decompose(int argc, char **argv)
{
    const char *cmd = "decompose";
    char *v[1], *files[MAXPOS];
    int i, err = 0, json = 0, radians = 0, fmt = F_PCAM, nfiles = 0, rc;
    size_t k;
    camset s;
    for (i = 1; i < argc; i++) {
        if (opt(argc, argv, &i, "--from", 1, v, &err)) {
            if (!err && ((fmt = word(v[0], formats)) < 0 || fmt > F_VGG))
                return pt_usage_error(cmd, "--from must be pcam or vgg, not '%s'", v[0]);
        } else if (strcmp(argv[i], "--radians") == 0) {
            radians = 1;
        } else if ((rc = files_arg(cmd, argv[i], &json, files, &nfiles))) {
            return rc;
        }
        if (err)
            return pt_usage_error(cmd, "option '%s' needs a value", argv[i]);
    }
    if ((rc = read_cameras(cmd, fmt, files, nfiles, NULL, -1, -1, 0, 0, &s)))
        return rc;
    if (json)
        printf("[");
    for (k = 0; k < s.n; k++) {
        double K[9], R[9], X0[3], opk[3], q[5], f = radians ? 1.0 : 45.0 / atan(1.0);
        po_status st = po_decompose_krx(s.cams[k].P, K, R, X0);
        if (st == PO_OK)
            st = po_rotation_to_opk(R, opk);
        if (st == PO_OK)
            st = po_calibration_to_params(K, q);
        if (st) {
            fprintf(stderr, "porient %s: image '%s': %s\n", cmd, s.cams[k].name, po_strerror(st));
            camset_free(&s);
            return pt_exit_code(st);
        }
        opk[0] *= f, opk[1] *= f, opk[2] *= f;
        if (json) {
            printf("%s{\"name\": ", k ? ", " : "");
            pt_json_string(stdout, s.cams[k].name);
            json_krx(K, R, X0);
            printf(", ");
            pt_json_array(stdout, "omega_phi_kappa", opk, 3);
            printf(", \"angle_unit\": \"%s\", ", radians ? "rad" : "deg");
            pt_json_array(stdout, "c_s_m_xH_yH", q, 5);
            printf("}");
        } else {
            printf("image %s\n", s.cams[k].name);
            print_row("K", K, 9);
            print_row("R", R, 9);
            print_row("X0", X0, 3);
            print_row(radians ? "omega_phi_kappa_rad" : "omega_phi_kappa_deg", opk, 3);
            print_row("c_s_m_xH_yH", q, 5);
            printf("\n");
        }
    }
    if (json)
        printf("]\n");
    camset_free(&s);
    return EX_OK;
}

/* ---- convert -------------------------------------------------------------------------- */

/* P from convention (o1, y1) into (o2, y2): H2 · H1⁻¹ · P */
static po_status reconvention(po_camera *c, int o1, int y1, int o2, int y2)
{
    double H1[9], H2[9], A[9], Hi[9], P[12];
    int i, j, k;
    po_status st;
    if (o1 == o2 && y1 == y2)
        return PO_OK;
    if ((st = po_convention_matrix(o1, y1, c->width, c->height, H1)) ||
        (st = po_convention_matrix(o2, y2, c->width, c->height, H2)))
        return st;
    /* H1 is affine with unit or −1 diagonal: invert directly */
    Hi[0] = 1, Hi[1] = 0, Hi[2] = -H1[2];
    Hi[3] = 0, Hi[4] = H1[4], Hi[5] = -H1[5] * H1[4];
    Hi[6] = 0, Hi[7] = 0, Hi[8] = 1;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            for (A[3 * i + j] = 0, k = 0; k < 3; k++)
                A[3 * i + j] += H2[3 * i + k] * Hi[3 * k + j];
    for (i = 0; i < 3; i++)
        for (j = 0; j < 4; j++)
            for (P[4 * i + j] = 0, k = 0; k < 3; k++)
                P[4 * i + j] += A[3 * i + k] * c->P[4 * k + j];
    memcpy(c->P, P, sizeof P);
    return PO_OK;
}

static int write_file(const char *cmd, const char *path, const char *buf, size_t n)
{
    FILE *f = fopen(path, "wb");
    int bad;
    if (!f) {
        fprintf(stderr, "porient %s: %s: cannot create\n", cmd, path);
        return EX_IOERR;
    }
    bad = fwrite(buf, 1, n, f) != n;
    bad |= fclose(f) != 0;
    if (bad) {
        fprintf(stderr, "porient %s: %s: write error\n", cmd, path);
        return EX_IOERR;
    }
    return EX_OK;
}

static int drop_offset(const char *cmd, camset *s, const char *to)
{
    size_t k;
    if (!s->h.has_offset)
        return EX_OK;
    fprintf(stderr, "porient %s: %s has no offset: it is folded into P (digits may be lost)\n",
            cmd, to);
    for (k = 0; k < s->n; k++)
        po_camera_remove_offset(s->cams[k].P, s->h.offset, s->cams[k].P);
    s->h.has_offset = 0;
    return EX_OK;
}

/* the text convert writes to stdout, collected so that --json can carry it instead */
typedef struct text_buf {
    char *s;
    size_t n, cap;
    int failed; /* out of memory */
} text_buf;

static void text_add(text_buf *t, const char *s, size_t n)
{
    if (t->failed)
        return;
    if (t->n + n + 1 > t->cap) {
        size_t cap = t->cap ? t->cap : 4096;
        char *ns;
        while (cap < t->n + n + 1)
            cap *= 2;
        ns = realloc(t->s, cap);
        if (!ns) {
            t->failed = 1;
            return;
        }
        t->s = ns;
        t->cap = cap;
    }
    memcpy(t->s + t->n, s, n);
    t->n += n;
    t->s[t->n] = '\0';
}

/* the files convert wrote, for --json */
typedef struct file_list {
    char *path[MAXPOS + 3];
    size_t n;
} file_list;

static int write_listed(const char *cmd, file_list *fl, const char *path, const char *buf,
                        size_t n)
{
    int rc = write_file(cmd, path, buf, n);
    if (rc == EX_OK && fl->n < sizeof fl->path / sizeof fl->path[0])
        fl->path[fl->n++] = strdup(path);
    return rc;
}

/* the cameras as handed to the target format, for --json */
static void json_cameras(const camset *s, int origin, int yaxis)
{
    size_t k, j;
    printf("\"units\": ");
    pt_json_string(stdout, s->h.units);
    printf(", \"origin\": \"%s\", \"yaxis\": \"%s\", ", origins[origin], yaxes[yaxis]);
    if (s->h.has_offset)
        pt_json_array(stdout, "offset", s->h.offset, 3);
    else
        printf("\"offset\": null");
    printf(", \"cameras\": [");
    for (k = 0; k < s->n; k++) {
        const po_camera *c = &s->cams[k];
        printf("%s{\"name\": ", k ? ", " : "");
        pt_json_string(stdout, c->name);
        printf(", \"size\": [%lu, %lu], ", (unsigned long)c->width, (unsigned long)c->height);
        pt_json_array(stdout, "P", c->P, 12);
        if (c->has_cov) {
            printf(", ");
            pt_json_array(stdout, "cov", c->cov, 144);
        }
        if (c->has_grid) {
            const po_grid *g = &c->grid;
            printf(", \"grid\": {\"nx\": %lu, \"ny\": %lu, \"x0\": %.17g, \"y0\": %.17g, "
                   "\"dx\": %.17g, \"dy\": %.17g, \"d\": [",
                   (unsigned long)g->nx, (unsigned long)g->ny, g->x0, g->y0, g->dx, g->dy);
            for (j = 0; j < 2 * g->nx * g->ny; j++)
                printf("%s%.17g", j ? ", " : "", g->d[j]);
            printf("]}");
        }
        printf("}");
    }
    printf("]");
}

int pt_cmd_convert(int argc, char **argv)
{
    const char *cmd = "convert", *offset_in = NULL, *offset_out = NULL, *outdir = NULL;
    char *v[2], *files[MAXPOS], path[4096];
    int i, err = 0, from = -1, to = -1, nfiles = 0, origin = -1, yaxis = -1, drop_skew = 0;
    int json = 0, out_origin, out_yaxis, rc;
    size_t width = 0, height = 0, k, need, need2;
    camset s;
    char *buf = NULL, *buf2 = NULL;
    text_buf out;
    file_list written;
    po_status st;
    for (i = 1; i < argc; i++) {
        if (opt(argc, argv, &i, "--from", 1, v, &err)) {
            if (!err && (from = word(v[0], formats)) < 0)
                return pt_usage_error(cmd, "unknown format '%s'", v[0]);
        } else if (opt(argc, argv, &i, "--to", 1, v, &err)) {
            if (!err && (to = word(v[0], formats)) < 0)
                return pt_usage_error(cmd, "unknown format '%s'", v[0]);
        } else if (opt(argc, argv, &i, "--offset", 1, v, &err)) {
            offset_in = v[0];
        } else if (opt(argc, argv, &i, "--offset-out", 1, v, &err)) {
            offset_out = v[0];
        } else if (opt(argc, argv, &i, "--output-dir", 1, v, &err)) {
            outdir = v[0];
        } else if (opt(argc, argv, &i, "--origin", 1, v, &err)) {
            if (!err && (origin = word(v[0], origins)) < 0)
                return pt_usage_error(cmd, "unknown --origin '%s'", v[0]);
        } else if (opt(argc, argv, &i, "--yaxis", 1, v, &err)) {
            if (!err && (yaxis = word(v[0], yaxes)) < 0)
                return pt_usage_error(cmd, "unknown --yaxis '%s'", v[0]);
        } else if (opt(argc, argv, &i, "--size", 2, v, &err)) {
            if (!err && (rc = parse_size(cmd, v, &width, &height)))
                return rc;
        } else if (strcmp(argv[i], "--drop-skew") == 0) {
            drop_skew = 1;
        } else if ((rc = files_arg(cmd, argv[i], &json, files, &nfiles))) {
            return rc;
        }
        if (err)
            return pt_usage_error(cmd, "option '%s' needs a value", argv[i]);
    }
    if (from < 0 || to < 0)
        return pt_usage_error(cmd, "--from and --to are required%s", "");
    if ((rc = read_cameras(cmd, from, files, nfiles, offset_in, origin, yaxis, width, height,
                           &s)))
        return rc;
    rc = EX_OK;
    memset(&out, 0, sizeof out);
    memset(&written, 0, sizeof written);
    out_origin = s.h.origin;
    out_yaxis = s.h.yaxis;
    switch (to) {
    case F_PCAM:
        rc = exchange_text(cmd, &s.h, s.n, s.cams, 0, &buf, &need);
        if (rc == EX_OK)
            text_add(&out, buf, need);
        break;
    case F_VGG:
        drop_offset(cmd, &s, "vgg");
        if (s.n != 1 && !outdir) {
            rc = pt_usage_error(cmd, "vgg output of several images needs --output-dir%s", "");
            break;
        }
        for (k = 0; k < s.n && rc == EX_OK; k++) {
            char one[512];
            if ((st = po_vgg_write(s.cams[k].P, one, sizeof one, &need))) {
                rc = library_error(cmd, s.cams[k].name, st);
            } else if (outdir) {
                snprintf(path, sizeof path, "%s/%s.P", outdir, s.cams[k].name);
                rc = write_listed(cmd, &written, path, one, need);
            } else {
                text_add(&out, one, need);
            }
        }
        break;
    case F_PIX4D:
        for (k = 0; k < s.n && rc == EX_OK; k++)
            if ((st = reconvention(&s.cams[k], s.h.origin, s.h.yaxis, PO_ORIGIN_CORNER,
                                   PO_YAXIS_DOWN)))
                rc = library_error(cmd, s.cams[k].name, st);
        if (rc)
            break;
        out_origin = PO_ORIGIN_CORNER;
        out_yaxis = PO_YAXIS_DOWN;
        if (s.h.has_offset && !offset_out) {
            drop_offset(cmd, &s, "pmatrix.txt without --offset-out");
        } else if (s.h.has_offset) {
            char ob[128];
            if ((st = po_pix4d_write_offset(s.h.offset, ob, sizeof ob, &need)) ||
                (rc = write_listed(cmd, &written, offset_out, ob, need)))
                rc = rc ? rc : library_error(cmd, "offset", st);
            if (rc)
                break;
        }
        st = po_pix4d_write_pmatrix(s.n, s.cams, NULL, 0, &need);
        if (st == PO_EWORKSPACE && (buf = malloc(need + 1)) != NULL)
            st = po_pix4d_write_pmatrix(s.n, s.cams, buf, need + 1, &need);
        if (st)
            rc = library_error(cmd, "pmatrix", st);
        else
            text_add(&out, buf, need);
        break;
    case F_COLMAP: {
        unsigned fl = drop_skew ? PO_COLMAP_DROP_SKEW : 0u;
        if (!outdir) {
            rc = pt_usage_error(cmd, "colmap output needs --output-dir%s", "");
            break;
        }
        drop_offset(cmd, &s, "colmap");
        st = po_colmap_write(s.n, s.cams, s.h.origin, s.h.yaxis, fl, NULL, 0, &need, NULL, 0,
                             &need2);
        if (st == PO_EWORKSPACE) {
            buf = malloc(need + 1);
            buf2 = malloc(need2 + 1);
            st = buf && buf2 ? po_colmap_write(s.n, s.cams, s.h.origin, s.h.yaxis, fl, buf,
                                               need + 1, &need, buf2, need2 + 1, &need2)
                             : PO_ENOMEM;
        }
        if (st == PO_EUNSUPPORTED) {
            fprintf(stderr, "porient %s: a camera has skew, which COLMAP's PINHOLE cannot hold "
                            "(--drop-skew sets it to zero)\n", cmd);
            rc = EX_DATAERR;
        } else if (st == PO_EINVAL) {
            fprintf(stderr, "porient %s: COLMAP needs the image sizes (--size W H)\n", cmd);
            rc = EX_DATAERR;
        } else if (st) {
            rc = library_error(cmd, "colmap", st);
        } else {
            snprintf(path, sizeof path, "%s/cameras.txt", outdir);
            rc = write_listed(cmd, &written, path, buf, need);
            snprintf(path, sizeof path, "%s/images.txt", outdir);
            if (rc == EX_OK)
                rc = write_listed(cmd, &written, path, buf2, need2);
        }
        break;
    }
    }
    if (rc == EX_OK && out.failed) {
        fprintf(stderr, "porient %s: out of memory\n", cmd);
        rc = EX_SOFTWARE;
    }
    if (rc == EX_OK && json) {
        printf("{\"from\": \"%s\", \"to\": \"%s\", \"n\": %lu, ", formats[from], formats[to],
               (unsigned long)s.n);
        json_cameras(&s, out_origin, out_yaxis);
        printf(", \"files\": [");
        for (k = 0; k < written.n; k++) {
            printf("%s", k ? ", " : "");
            pt_json_string(stdout, written.path[k] ? written.path[k] : "");
        }
        printf("], \"output\": ");
        if (out.n)
            pt_json_string(stdout, out.s);
        else
            printf("null");
        printf("}\n");
    } else if (rc == EX_OK && out.n) {
        fwrite(out.s, 1, out.n, stdout);
    }
    for (k = 0; k < written.n; k++)
        free(written.path[k]);
    free(out.s);
    free(buf);
    free(buf2);
    camset_free(&s);
    return rc;
}

/* ---- two and three images --------------------------------------------------------------- */

/* rows 'x1 y1 x2 y2' as homogeneous x1, x2 (malloc'ed); 0 if out of memory */
static int split_pairs(const pt_rows *r, double **px1, double **px2)
{
    double *x1 = malloc(r->n * 3 * sizeof *x1 + 1), *x2 = malloc(r->n * 3 * sizeof *x2 + 1);
    size_t k;
    if (!x1 || !x2) {
        free(x1), free(x2);
        return 0;
    }
    for (k = 0; k < r->n; k++) {
        const double *v = r->v + r->stride * k;
        x1[3 * k] = v[0], x1[3 * k + 1] = v[1], x1[3 * k + 2] = 1;
        x2[3 * k] = v[2], x2[3 * k + 1] = v[3], x2[3 * k + 2] = 1;
    }
    *px1 = x1;
    *px2 = x2;
    return 1;
}

/* Sampson distances (pixels) of the correspondences under F (x1ᵀ F x2 = 0) into r;
 * returns their count (a point whose distance is undefined is left out) */
static size_t sampson_residuals(const double F[9], size_t n, const double *x1,
                                const double *x2, double *r)
{
    size_t k, m = 0;
    for (k = 0; k < n; k++)
        if (po_sampson_distance(F, x1 + 3 * k, x2 + 3 * k, &r[m]) == PO_OK)
            m++;
    return m;
}

int pt_cmd_fundamental(int argc, char **argv)
{
    const char *cmd = "fundamental", *file = NULL, *name;
    int i, json = 0, rc;
    double F[9], *x1, *x2, *res;
    size_t widths[1] = {4}, k;
    pt_rows rows;
    po_status st;
    estimate est;
    estimate_init(&est, cmd);
    for (i = 1; i < argc; i++) {
        if (robust_arg(&est, argc, argv, &i, &rc)) {
            if (rc)
                return rc;
        } else if ((rc = file_arg(cmd, argv[i], &json, &file))) {
            return rc;
        }
    }
    if ((rc = robust_check(&est)))
        return rc;
    if ((rc = load_rows(cmd, file, widths, 1, &rows, &name)))
        return rc;
    res = malloc(rows.n * sizeof *res + 1);
    if (!res || !split_pairs(&rows, &x1, &x2)) {
        free(res), pt_rows_free(&rows);
        return EX_SOFTWARE;
    }
    if (est.ransac) {
        const po_robust_options *o = robust_begin(&est, rows.n);
        st = o ? po_ransac_fundamental(rows.n, x1, x2, o, F, est.mask, &est.n_inliers) : PO_ENOMEM;
        if (o)
            robust_end(&est, st);
    } else {
        st = po_fundamental_8pt(rows.n, x1, x2, F);
    }
    if (st == PO_OK)
        outlier_hint(&est, res, sampson_residuals(F, rows.n, x1, x2, res),
                     "Sampson distances");
    free(x1), free(x2), free(res);
    if (st) {
        fprintf(stderr, "porient %s: %s: %s (%lu correspondences)\n", cmd, name,
                po_strerror(st), (unsigned long)rows.n);
        estimate_free(&est), pt_rows_free(&rows);
        return pt_exit_code(st);
    }
    if (json) {
        printf("{\"n\": %lu, ", (unsigned long)rows.n);
        pt_json_array(stdout, "F", F, 9);
        robust_json(&est);
        printf("}\n");
    } else {
        printf("# fundamental matrix, x1^T F x2 = 0, row-major (OpenCV's F is F^T)\n");
        for (k = 0; k < 3; k++) {
            pt_print_doubles(stdout, F + 3 * k, 3, " ");
            printf("\n");
        }
        robust_text(&est);
    }
    estimate_free(&est);
    pt_rows_free(&rows);
    return EX_OK;
}

/* reduced coordinates n = K⁻¹ x of (x, y, 1) */
static int reduce(const double K[9], double *x, size_t n)
{
    double a = K[0], b = K[1], c = K[2], d = K[4], e = K[5];
    size_t k;
    if (!(a != 0 && d != 0) || K[3] != 0 || K[6] != 0 || K[7] != 0 || K[8] != 1)
        return 0;
    for (k = 0; k < n; k++) {
        double y = (x[3 * k + 1] - e) / d;
        x[3 * k] = (x[3 * k] - c - b * y) / a;
        x[3 * k + 1] = y;
    }
    return 1;
}

/* rows k of x (n×3) with mask[k] set moved to the front; returns their count */
static size_t keep_flagged(double *x, size_t n, const unsigned char *mask)
{
    size_t k, m = 0;
    for (k = 0; k < n; k++)
        if (mask[k])
            memmove(x + 3 * m++, x + 3 * k, 3 * sizeof *x);
    return m;
}

int pt_cmd_relori(int argc, char **argv)
{
    const char *cmd = "relori", *file = NULL, *name;
    char *v[1];
    int i, err = 0, json = 0, haveK = 0, haveK2 = 0, rc;
    double K1[9], K2[9], E[9], F[9], R[9], T[3], *x1, *x2, *n1, *n2, *res;
    size_t widths[1] = {4}, nuse;
    pt_rows rows;
    po_status st;
    estimate est;
    estimate_init(&est, cmd);
    for (i = 1; i < argc; i++) {
        if (robust_arg(&est, argc, argv, &i, &rc)) {
            if (rc)
                return rc;
        } else if (opt(argc, argv, &i, "--K", 1, v, &err)) {
            if (!err && !(haveK = parse_numbers(v[0], K1, 9)))
                return pt_usage_error(cmd, "--K needs 9 numbers, not '%s'", v[0]);
        } else if (opt(argc, argv, &i, "--K2", 1, v, &err)) {
            if (!err && !(haveK2 = parse_numbers(v[0], K2, 9)))
                return pt_usage_error(cmd, "--K2 needs 9 numbers, not '%s'", v[0]);
        } else if ((rc = file_arg(cmd, argv[i], &json, &file))) {
            return rc;
        }
        if (err)
            return pt_usage_error(cmd, "option '%s' needs a value", argv[i]);
    }
    if (!haveK)
        return pt_usage_error(cmd, "--K is required%s", "");
    if ((rc = robust_check(&est)))
        return rc;
    if (!haveK2)
        memcpy(K2, K1, sizeof K1);
    if ((rc = load_rows(cmd, file, widths, 1, &rows, &name)))
        return rc;
    res = malloc(rows.n * sizeof *res + 1);
    if (!res || !split_pairs(&rows, &x1, &x2)) {
        free(res), pt_rows_free(&rows);
        return EX_SOFTWARE;
    }
    if (!split_pairs(&rows, &n1, &n2)) {
        free(res), free(x1), free(x2), pt_rows_free(&rows);
        return EX_SOFTWARE;
    }
    /* x1, x2 in pixels (the robust E and the residuals), n1, n2 reduced */
    if (!reduce(K1, n1, rows.n) || !reduce(K2, n2, rows.n)) {
        free(x1), free(x2), free(n1), free(n2), free(res), pt_rows_free(&rows);
        return pt_usage_error(cmd, "K must be upper triangular with K33 = 1%s", "");
    }
    nuse = rows.n;
    if (est.ransac) {
        /* the robust E (5-point RANSAC), then R and T by cheirality over its inliers */
        const po_robust_options *o = robust_begin(&est, rows.n);
        st = o ? po_ransac_essential(rows.n, x1, x2, K1, K2, o, E, est.mask, &est.n_inliers)
               : PO_ENOMEM;
        if (o)
            robust_end(&est, st);
        if (st == PO_OK) {
            nuse = keep_flagged(n1, rows.n, est.mask);
            keep_flagged(n2, rows.n, est.mask);
        }
    } else {
        st = po_essential_8pt(rows.n, n1, n2, E);
    }
    if (st == PO_OK)
        st = po_relative_orientation(E, nuse, n1, n2, R, T);
    /* the Sampson distances in pixels under F = K1⁻ᵀ E K2⁻¹ */
    if (st == PO_OK && po_fundamental_from_essential(E, K1, K2, F) == PO_OK)
        outlier_hint(&est, res, sampson_residuals(F, rows.n, x1, x2, res),
                     "Sampson distances");
    free(x1), free(x2), free(n1), free(n2), free(res);
    if (st) {
        if (est.ransac && nuse < rows.n)
            fprintf(stderr, "porient %s: %s: %s (the orientation from the %lu RANSAC inliers "
                    "of %lu correspondences)\n", cmd, name, po_strerror(st),
                    (unsigned long)nuse, (unsigned long)rows.n);
        else
            fprintf(stderr, "porient %s: %s: %s (%lu correspondences)\n", cmd, name,
                    po_strerror(st), (unsigned long)rows.n);
        estimate_free(&est), pt_rows_free(&rows);
        return pt_exit_code(st);
    }
    if (json) {
        printf("{\"n\": %lu, ", (unsigned long)rows.n);
        pt_json_array(stdout, "E", E, 9);
        printf(", ");
        pt_json_array(stdout, "R", R, 9);
        printf(", ");
        pt_json_array(stdout, "T", T, 3);
        robust_json(&est);
        printf("}\n");
    } else {
        printf("# relative orientation: P1 = [I | 0], P2 = R [I | -T], n1^T E n2 = 0\n");
        print_row("E", E, 9);
        print_row("R", R, 9);
        print_row("T", T, 3);
        robust_text(&est);
    }
    estimate_free(&est);
    pt_rows_free(&rows);
    return EX_OK;
}

/* transfer errors (pixels) into image 3 of the np point triplets p (x1, x2, x3 blocks)
 * under T into r; returns their count (a point not transferred is left out) */
static size_t transfer_residuals(const double T[27], size_t np, const double *p, double *r)
{
    size_t k, m = 0;
    for (k = 0; k < np; k++) {
        const double *x1 = p + 3 * k, *x2 = p + 3 * (np + k), *x3 = p + 3 * (2 * np + k);
        double t[3];
        if (po_trifocal_transfer(T, x1, x2, t) == PO_OK && t[2] != 0.0)
            r[m++] = hypot(t[0] / t[2] - x3[0], t[1] / t[2] - x3[1]);
    }
    return m;
}

/* the point triplets p (x1, x2, x3 blocks of np rows) with mask set, in place; returns
 * their count */
static size_t keep_flagged_triplets(double *p, size_t np, const unsigned char *mask)
{
    size_t j, m = 0;
    for (j = 0; j < 3; j++)
        m = keep_flagged(p + 3 * j * np, np, mask);
    for (j = 1; j < 3; j++)
        memmove(p + 3 * j * m, p + 3 * j * np, 3 * m * sizeof *p);
    return m;
}

int pt_cmd_trifocal(int argc, char **argv)
{
    static const char *const methods[] = {"algebraic", "linear", "optimal", NULL};
    const char *cmd = "trifocal", *file = NULL, *name;
    char *val[1];
    int i, json = 0, rc, err = 0, method = 0, sampled = 0;
    double T[27], *p, *l, *sg, *res, rms = 0.0;
    size_t widths[3] = {6, 9, 12}, k, np = 0, nl = 0, ns = 0;
    pt_rows rows;
    po_status st = PO_OK;
    estimate est;
    estimate_init(&est, cmd);
    for (i = 1; i < argc; i++) {
        if (robust_arg(&est, argc, argv, &i, &rc)) {
            if (rc)
                return rc;
        } else if (opt(argc, argv, &i, "--method", 1, val, &err)) {
            if (!err && (method = word(val[0], methods)) < 0)
                return pt_usage_error(cmd, "unknown --method '%s'", val[0]);
        } else if ((rc = file_arg(cmd, argv[i], &json, &file))) {
            return rc;
        }
        if (err)
            return pt_usage_error(cmd, "option '%s' needs a value", argv[i]);
    }
    if ((rc = robust_check(&est)))
        return rc;
    if ((rc = load_rows(cmd, file, widths, 3, &rows, &name)))
        return rc;
    p = malloc(rows.n * 9 * sizeof *p + 1);
    l = malloc(rows.n * 9 * sizeof *l + 1);
    sg = malloc(rows.n * 12 * sizeof *sg + 1);
    res = malloc(rows.n * sizeof *res + 1);
    if (!p || !l || !sg || !res) {
        free(p), free(l), free(sg), free(res), pt_rows_free(&rows);
        return EX_SOFTWARE;
    }
    /* p: x1, x2, x3 blocks of np rows; l: l1, l2, l3 blocks of nl rows (the homogeneous
     * lines, then those through the segments' end points); sg: s1, s2, s3 blocks of ns */
    for (k = 0; k < rows.n; k++) {
        np += rows.width[k] == 6;
        nl += rows.width[k] != 6;
        ns += rows.width[k] == 12;
    }
    {
        size_t ip = 0, il = 0, is = 0, j, nh = nl - ns;
        for (k = 0; k < rows.n; k++) {
            const double *v = rows.v + rows.stride * k;
            if (rows.width[k] == 6) {
                for (j = 0; j < 3; j++) {
                    p[3 * (j * np + ip)] = v[2 * j];
                    p[3 * (j * np + ip) + 1] = v[2 * j + 1];
                    p[3 * (j * np + ip) + 2] = 1;
                }
                ip++;
            } else if (rows.width[k] == 9) {
                for (j = 0; j < 3; j++)
                    memcpy(l + 3 * (j * nl + il), v + 3 * j, 3 * sizeof *v);
                il++;
            } else {
                for (j = 0; j < 3; j++) {
                    const double *e = v + 4 * j, a[3] = {e[0], e[1], 1.0};
                    const double b[3] = {e[2], e[3], 1.0};
                    double *h = l + 3 * (j * nl + nh + is);
                    memcpy(sg + 4 * (j * ns + is), e, 4 * sizeof *e);
                    h[0] = a[1] * b[2] - a[2] * b[1];
                    h[1] = a[2] * b[0] - a[0] * b[2];
                    h[2] = a[0] * b[1] - a[1] * b[0];
                }
                is++;
            }
        }
    }
    if (est.ransac && nl > 0) {
        free(p), free(l), free(sg), free(res);
        fprintf(stderr, "porient %s: %s: --ransac samples point triplets only, not lines "
                "(%lu given)\n", cmd, name, (unsigned long)nl);
        pt_rows_free(&rows);
        return EX_DATAERR;
    }
    if (method == 2 && nl > ns) {
        free(p), free(l), free(sg), free(res);
        fprintf(stderr, "porient %s: %s: --method optimal needs segments (12 numbers), not "
                "homogeneous lines (%lu given)\n", cmd, name, (unsigned long)(nl - ns));
        pt_rows_free(&rows);
        return EX_DATAERR;
    }
    if (est.ransac) {
        /* the inliers by RANSAC (7-point linear tensor, transfer error into image 3); then
         * the tensor of --method from them (linear: RANSAC's own, refined over all) */
        const po_robust_options *o = robust_begin(&est, np);
        st = o ? po_ransac_trifocal(np, p, p + 3 * np, p + 6 * np, o, T, est.mask, &est.n_inliers)
               : PO_ENOMEM;
        if (o)
            robust_end(&est, st);
        sampled = st == PO_OK;
        if (sampled && method != 1) {
            size_t m = keep_flagged_triplets(p, np, est.mask);
            st = method == 2
                     ? po_trifocal_optimal(m, p, p + 3 * m, p + 6 * m, T, NULL, NULL, &rms)
                     : po_trifocal_algebraic(m, p, p + 3 * m, p + 6 * m, 0, NULL, NULL, NULL, T);
        }
    } else if (method == 2 && ns == 0)
        st = po_trifocal_optimal(np, p, p + 3 * np, p + 6 * np, T, NULL, NULL, &rms);
    else if (method == 2)
        st = po_trifocal_optimal_segments(np, np ? p : NULL, np ? p + 3 * np : NULL,
                                          np ? p + 6 * np : NULL, ns, sg, sg + 4 * ns,
                                          sg + 8 * ns, T, NULL, NULL, &rms);
    else
        st = (method == 0 ? po_trifocal_algebraic : po_trifocal_linear)(
            np, np ? p : NULL, np ? p + 3 * np : NULL, np ? p + 6 * np : NULL, nl,
            nl ? l : NULL, nl ? l + 3 * nl : NULL, nl ? l + 6 * nl : NULL, T);
    if (st == PO_OK && !est.ransac)
        outlier_hint(&est, res, transfer_residuals(T, np, p, res),
                     "point transfer errors into image 3");
    free(p), free(l), free(sg), free(res);
    if (st) {
        if (sampled)
            fprintf(stderr, "porient %s: %s: %s (%s from the %lu RANSAC inliers of %lu point "
                    "triplets)\n", cmd, name, po_strerror(st), methods[method],
                    (unsigned long)est.n_inliers, (unsigned long)np);
        else
            fprintf(stderr, "porient %s: %s: %s (%s, %lu points, %lu lines)\n", cmd, name,
                    po_strerror(st), methods[method], (unsigned long)np, (unsigned long)nl);
        estimate_free(&est), pt_rows_free(&rows);
        return pt_exit_code(st);
    }
    if (json) {
        printf("{\"method\": \"%s\", \"points\": %lu, \"lines\": %lu, \"segments\": %lu, ",
               methods[method], (unsigned long)np, (unsigned long)nl, (unsigned long)ns);
        pt_json_array(stdout, "T", T, 27);
        if (method == 2) {
            printf(", \"rms\": ");
            pt_print_doubles(stdout, &rms, 1, "");
        }
        robust_json(&est);
        printf("}\n");
    } else {
        printf("# trifocal tensor (%s), T(i,j,k) at 9i + 3j + k; %lu points, %lu lines (%lu "
               "of them segments)\n", methods[method], (unsigned long)np, (unsigned long)nl,
               (unsigned long)ns);
        if (method == 2)
            printf("# reprojection RMS %.4g px\n", rms);
        for (k = 0; k < 3; k++) {
            pt_print_doubles(stdout, T + 9 * k, 9, " ");
            printf("\n");
        }
        robust_text(&est);
    }
    estimate_free(&est);
    pt_rows_free(&rows);
    return EX_OK;
}

int pt_cmd_transfer(int argc, char **argv)
{
    const char *cmd = "transfer", *file = NULL, *tensor = NULL, *name;
    char *v[1];
    int i, err = 0, json = 0, rc;
    double T[27];
    size_t widths[1] = {4}, tw[3] = {9, 27, 3}, k, nt = 0;
    pt_rows rows, trows;
    for (i = 1; i < argc; i++) {
        if (opt(argc, argv, &i, "--tensor", 1, v, &err))
            tensor = v[0];
        else if ((rc = file_arg(cmd, argv[i], &json, &file)))
            return rc;
        if (err)
            return pt_usage_error(cmd, "option '%s' needs a value", argv[i]);
    }
    if (!tensor)
        return pt_usage_error(cmd, "--tensor FILE is required%s", "");
    if ((rc = load_rows(cmd, tensor, tw, 3, &trows, NULL)))
        return rc;
    for (k = 0; k < trows.n; k++) {
        if (nt + trows.width[k] > 27)
            break;
        memcpy(T + nt, trows.v + trows.stride * k, trows.width[k] * sizeof(double));
        nt += trows.width[k];
    }
    if (k != trows.n || nt != 27) {
        fprintf(stderr, "porient %s: %s: expected 27 numbers of a trifocal tensor\n", cmd,
                tensor);
        pt_rows_free(&trows);
        return EX_DATAERR;
    }
    pt_rows_free(&trows);
    if ((rc = load_rows(cmd, file, widths, 1, &rows, &name)))
        return rc;
    if (json)
        printf("[");
    for (k = 0; k < rows.n; k++) {
        const double *r = rows.v + rows.stride * k;
        double x1[3] = {r[0], r[1], 1}, x2[3] = {r[2], r[3], 1}, x3[3];
        po_status st = po_trifocal_transfer(T, x1, x2, x3);
        if (st == PO_OK && !(isfinite(x3[0] / x3[2]) && isfinite(x3[1] / x3[2]))) {
            /* no pixel to print */
            fprintf(stderr, "porient %s: %s:%lu: the transferred point lies at infinity in "
                            "image 3\n", cmd, name, (unsigned long)rows.line[k]);
            pt_rows_free(&rows);
            return EX_DATAERR;
        }
        if (st) {
            fprintf(stderr, "porient %s: %s:%lu: %s\n", cmd, name, (unsigned long)rows.line[k],
                    po_strerror(st));
            pt_rows_free(&rows);
            return pt_exit_code(st);
        }
        if (json)
            printf("%s[%.17g, %.17g]", k ? ", " : "", x3[0] / x3[2], x3[1] / x3[2]);
        else
            printf("%.17g %.17g\n", x3[0] / x3[2], x3[1] / x3[2]);
    }
    if (json)
        printf("]\n");
    pt_rows_free(&rows);
    return EX_OK;
}
