/*
 * --ransac and its options, shared by dlt, fundamental, relori and trifocal: parsing, the
 * progress line, the stop reasons, the warnings (also the outlier hint without --ransac)
 * and the text and JSON reports of a robust run.
 */
#define _POSIX_C_SOURCE 200809L /* isatty, fileno, clock_gettime */
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "cmd.h"
#include "porient.h"
#include "porient_tool.h"

/* Progress of a robust run on stderr, only when stderr is a terminal (pt_robust_begin
 * checks): the first sample at once, then at most ten updates a second, on one line
 * ('\r'). */
static double seconds(void)
{
    struct timespec t;
    if (clock_gettime(CLOCK_MONOTONIC, &t) != 0)
        return 0.0;
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static int progress(void *user, size_t iteration, size_t bound, size_t inliers)
{
    pt_progress_state *p = (pt_progress_state *)user;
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

void pt_estimate_init(pt_estimate *e, const char *cmd)
{
    memset(e, 0, sizeof *e);
    e->cmd = cmd;
    po_robust_options_init(&e->o);
    e->info.size = sizeof e->info;
    e->ps.cmd = cmd;
}

void pt_estimate_free(pt_estimate *e)
{
    free(e->mask);
    e->mask = NULL;
}

/* a warning: on stderr now, in the JSON's "warnings" later */
static void warning(pt_estimate *e, const char *fmt, ...)
{
    char *w = e->warn[e->nwarn < PT_MAX_WARNINGS ? e->nwarn : PT_MAX_WARNINGS - 1];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(w, sizeof e->warn[0], fmt, ap);
    va_end(ap);
    fprintf(stderr, "porient %s: warning: %s\n", e->cmd, w);
    if (e->nwarn < PT_MAX_WARNINGS)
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
int pt_robust_arg(pt_estimate *e, int argc, char **argv, int *i, int *rc)
{
    char *v[1];
    int err = 0;
    unsigned long u;
    *rc = EX_OK;
    if (pt_flag(argv[*i], "--ransac")) {
        e->ransac = 1;
        return 1;
    }
    if (pt_opt(argc, argv, i, "--threshold", 1, v, &err)) {
        if (!err && !(pt_number(v[0], strlen(v[0]), &e->o.threshold) && e->o.threshold > 0))
            *rc = pt_usage_error(e->cmd, "bad --threshold '%s' (pixels, > 0)", v[0]);
    } else if (pt_opt(argc, argv, i, "--confidence", 1, v, &err)) {
        if (!err && !(pt_number(v[0], strlen(v[0]), &e->o.confidence) &&
                      e->o.confidence > 0 && e->o.confidence < 1))
            *rc = pt_usage_error(e->cmd, "bad --confidence '%s' (between 0 and 1, e.g. 0.999)",
                                 v[0]);
        e->needs_ransac = "--confidence";
    } else if (pt_opt(argc, argv, i, "--max-iterations", 1, v, &err)) {
        if (!err && !(parse_count(v[0], &u) && u >= 1))
            *rc = pt_usage_error(e->cmd, "bad --max-iterations '%s' (an integer >= 1)", v[0]);
        else if (!err)
            e->o.max_iterations = (size_t)u;
        e->needs_ransac = "--max-iterations";
    } else if (pt_opt(argc, argv, i, "--residuals", 1, v, &err)) {
        if (!err && (!*v[0] || strcmp(v[0], "-") == 0))
            *rc = pt_usage_error(e->cmd, "--residuals needs a file name ('%s': the estimate "
                                 "goes to standard output)", v[0]);
        else if (!err)
            e->residuals = v[0];
    } else if (pt_opt(argc, argv, i, "--seed", 1, v, &err)) {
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

/*
 * --residuals FILE: one line per observation, "LINE RESIDUAL INLIER": the input line it came
 * from (rows->line, through row_of when the residuals cover only some rows, NULL for all of
 * them in order), its residual in pixels ("-" where it has none: a point at infinity), and
 * 1 or 0 for an inlier of --ransac (1 for every observation of a plain estimate). A comment
 * line first says what the residuals are. EX_OK, or EX_IOERR with a message.
 */
int pt_write_residuals(const pt_estimate *e, const pt_rows *rows, const size_t *row_of,
                       const double *r, size_t n, const char *what)
{
    char buf[PT_NUM_MAX];
    FILE *f;
    size_t k;
    if (!e->residuals)
        return EX_OK;
    errno = 0;
    f = fopen(e->residuals, "w");
    if (!f) {
        fprintf(stderr, "porient %s: %s: cannot write: %s\n", e->cmd, e->residuals,
                errno ? strerror(errno) : "unknown reason");
        return EX_IOERR;
    }
    fprintf(f, "# porient %s: %s per observation: input line, residual (pixels), inlier\n",
            e->cmd, what);
    for (k = 0; k < n; k++)
        fprintf(f, "%lu %s %d\n", (unsigned long)rows->line[row_of ? row_of[k] : k],
                isfinite(r[k]) ? pt_num(r[k], buf) : "-",
                e->ransac ? (e->mask[k] ? 1 : 0) : 1);
    if (fclose(f) != 0) {
        fprintf(stderr, "porient %s: %s: write error\n", e->cmd, e->residuals);
        return EX_IOERR;
    }
    return EX_OK;
}

/* r without its non-finite entries (residuals an observation does not have), in place;
 * returns their count */
size_t pt_finite_only(double *r, size_t n)
{
    size_t k, m = 0;
    for (k = 0; k < n; k++)
        if (isfinite(r[k]))
            r[m++] = r[k];
    return m;
}

/* after the option loop: the sampling options mean nothing without --ransac (--threshold
 * does: the scale of the outlier hint) */
int pt_robust_check(const pt_estimate *e)
{
    if (e->needs_ransac && !e->ransac)
        return pt_usage_error(e->cmd, "%s needs --ransac", e->needs_ransac);
    return EX_OK;
}

/* the options for a po_ransac_* call over n observations (mask allocated); NULL if out of
 * memory (message printed) */
const po_robust_options *pt_robust_begin(pt_estimate *e, size_t n)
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
void pt_robust_end(pt_estimate *e, po_status st)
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
void pt_outlier_hint(pt_estimate *e, double *r, size_t n, const char *what)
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
void pt_robust_text(const pt_estimate *e)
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
void pt_robust_json(const pt_estimate *e)
{
    char buf[32], b0[PT_NUM_MAX], b1[PT_NUM_MAX], b2[PT_NUM_MAX], b3[PT_NUM_MAX];
    int below, k;
    size_t i;
    if (e->ransac) {
        const char *name = stop_name(e->info.stop_reason, buf, sizeof buf, &below);
        printf(", \"inliers\": %lu, \"mask\": [", (unsigned long)e->n_inliers);
        for (i = 0; i < e->n; i++)
            printf("%s%d", i ? ", " : "", e->mask[i] ? 1 : 0);
        printf("], \"ransac\": {\"threshold\": %s, \"confidence\": %s, "
               "\"max_iterations\": %lu, \"seed\": %lu, \"samples\": %lu, \"models\": %lu, "
               "\"rms\": %s, \"confidence_reached\": %s, \"stop_reason\": ",
               pt_num(e->o.threshold, b0), pt_num(e->o.confidence, b1),
               (unsigned long)e->info.cap, e->o.seed, (unsigned long)e->info.iterations,
               (unsigned long)e->info.models, pt_num(e->info.rms, b2),
               pt_num(e->info.confidence, b3));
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

/* rows k of x (n×3) with mask[k] set moved to the front; returns their count */
size_t pt_keep_flagged(double *x, size_t n, const unsigned char *mask)
{
    size_t k, m = 0;
    for (k = 0; k < n; k++)
        if (mask[k])
            memmove(x + 3 * m++, x + 3 * k, 3 * sizeof *x);
    return m;
}
