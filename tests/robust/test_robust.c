/*
 * Robust estimation (EN §7): the engine through the public plug-in interface with
 * a toy model (a 2D line), and the built-in models on seeded synthetic scenes with 0–80%
 * outliers, real VGG data with injected outliers, reproducibility and bad input.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "porient.h"
#include "testutil.h"

#ifdef PORIENT_NO_MALLOC
/*
 * The no-malloc build has no allocator, so every run takes caller memory: here each run
 * gets a static workspace, as an embedded caller would give it. The conveniences
 * po_refine_*, which take no workspace, must then say PO_EUNSUPPORTED (tested below).
 */
static unsigned char static_ws[1 << 22];
static void options_init_with_workspace(po_robust_options *opt)
{
    po_robust_options_init(opt);
    opt->workspace = static_ws;
    opt->workspace_size = sizeof static_ws;
}
#define po_robust_options_init options_init_with_workspace
static void *ws_or_static(void *ws)
{
    return ws ? ws : (void *)static_ws;
}
static size_t ws_size_or_static(const void *ws, size_t size)
{
    return ws ? size : sizeof static_ws;
}
/* NULL options mean the defaults: here the defaults plus the static workspace */
static const po_robust_options *opt_or_default(const po_robust_options *opt)
{
    static po_robust_options def;
    if (opt)
        return opt;
    options_init_with_workspace(&def);
    return &def;
}
#define po_ransac_fundamental(n, x1, x2, opt, F, in, nin)                                      \
    (po_ransac_fundamental)(n, x1, x2, opt_or_default(opt), F, in, nin)
#define po_ransac_essential(n, x1, x2, K1, K2, opt, E, in, nin)                                \
    (po_ransac_essential)(n, x1, x2, K1, K2, opt_or_default(opt), E, in, nin)
#define po_ransac_dlt(n, x, X, opt, P, in, nin) (po_ransac_dlt)(n, x, X, opt_or_default(opt), P, in, nin)
#define po_ransac_trifocal(n, x1, x2, x3, opt, T, in, nin)                                     \
    (po_ransac_trifocal)(n, x1, x2, x3, opt_or_default(opt), T, in, nin)
#define po_ransac(m, d, n, opt, out, in, nin) (po_ransac)(m, d, n, opt_or_default(opt), out, in, nin)
#define po_robust_refine(m, d, n, me, c, it, ws, wss, l)                                        \
    (po_robust_refine)(m, d, n, me, c, it, ws_or_static(ws), ws_size_or_static(ws, wss), l)
#endif

/* ---- the toy plug-in model: a 2D line l (l0 x + l1 y + l2 = 0, l0² + l1² = 1) ---- */

typedef struct line_data {
    const double *p; /* n×2 points */
    int calls;       /* minimal-solver calls */
} line_data;

static int line_minimal(void *user, const size_t *idx, double *models)
{
    line_data *d = (line_data *)user;
    const double *a = d->p + 2 * idx[0], *b = d->p + 2 * idx[1];
    double l0 = a[1] - b[1], l1 = b[0] - a[0], s = hypot(l0, l1);
    d->calls++;
    if (!(s > 0.0))
        return 0;
    models[0] = l0 / s;
    models[1] = l1 / s;
    models[2] = (a[0] * b[1] - a[1] * b[0]) / s;
    return 1;
}

static double line_residual(void *user, const double *l, size_t i)
{
    const double *p = ((line_data *)user)->p + 2 * i;
    double r = l[0] * p[0] + l[1] * p[1] + l[2];
    return r * r;
}

/* weighted total least squares: normal = eigenvector of the smallest eigenvalue of the
 * weighted scatter about the weighted centroid */
static int line_refit(void *user, size_t k, const size_t *idx, const double *w, double *l)
{
    const double *p = ((line_data *)user)->p;
    double sw = 0, cx = 0, cy = 0, sxx = 0, sxy = 0, syy = 0, th, s;
    size_t j;
    for (j = 0; j < k; j++) {
        double wj = w ? w[j] : 1.0;
        sw += wj;
        cx += wj * p[2 * idx[j]];
        cy += wj * p[2 * idx[j] + 1];
    }
    if (!(sw > 0))
        return 1;
    cx /= sw;
    cy /= sw;
    for (j = 0; j < k; j++) {
        double wj = w ? w[j] : 1.0, dx = p[2 * idx[j]] - cx, dy = p[2 * idx[j] + 1] - cy;
        sxx += wj * dx * dx;
        sxy += wj * dx * dy;
        syy += wj * dy * dy;
    }
    /* direction angle θ of the largest eigenvector; the normal is perpendicular */
    th = 0.5 * atan2(2 * sxy, sxx - syy);
    s = -sin(th) * l[0] + cos(th) * l[1] < 0 ? -1.0 : 1.0; /* keep the sign of the start */
    l[0] = -s * sin(th);
    l[1] = s * cos(th);
    l[2] = -(l[0] * cx + l[1] * cy);
    return 0;
}

static int line_degenerate(void *user, const size_t *idx)
{
    const double *p = ((line_data *)user)->p;
    return p[2 * idx[0]] == p[2 * idx[1]] && p[2 * idx[0] + 1] == p[2 * idx[1] + 1];
}

static void line_model(po_robust_model *m)
{
    memset(m, 0, sizeof *m);
    m->size = sizeof *m;
    m->sample_size = 2;
    m->model_dim = 3;
    m->max_models = 1;
    m->min_refit = 2;
    m->minimal = line_minimal;
    m->residual = line_residual;
    m->refit = line_refit;
    m->degenerate = line_degenerate;
}

/* n points, the first n_in on y = 0.5 x + 3 (noise σ across the line), the rest uniform in
 * the box [−100, 100]² */
static void line_scene(tu_rng *r, size_t n, size_t n_in, double sigma, double *p)
{
    const double l[3] = {0.5 / sqrt(1.25), -1 / sqrt(1.25), 3 / sqrt(1.25)};
    size_t i;
    for (i = 0; i < n; i++) {
        if (i < n_in) {
            double t = tu_uniform(r, -100, 100), e = sigma * tu_gauss(r);
            p[2 * i] = t + e * l[0];
            p[2 * i + 1] = 0.5 * t + 3 + e * l[1];
        } else {
            p[2 * i] = tu_uniform(r, -100, 100);
            p[2 * i + 1] = tu_uniform(r, -100, 100);
        }
    }
}

/*
 * Recall and precision of the marks. Recall: of the true inliers well inside the threshold
 * (residual under the TRUE model ≤ 0.8 t) at least 99% must be marked — near t the marks of
 * any estimate differ from the true model's by its own small error, and with σ = t/2 a 1-D
 * residual leaves 4.6%, a 2-D one 13.5% of the true inliers beyond t —, and of all true
 * inliers at least min_recall (about those expected fractions, less a margin). Precision:
 * an outlier that happens to fit the true model within t counts as correct (uniform
 * outliers fall into a 2 px epipolar band at a rate no estimator can lower).
 */
static void check_marks(const unsigned char *mask, size_t n, size_t n_in,
                        const double *r2_true, double t, double min_recall,
                        double min_precision)
{
    size_t i, tp = 0, inside = 0, tp_inside = 0, marked = 0, wrong = 0;
    for (i = 0; i < n_in; i++) {
        tp += mask[i] != 0;
        if (r2_true[i] <= 0.64 * t * t) {
            inside++;
            tp_inside += mask[i] != 0;
        }
    }
    for (i = 0; i < n; i++) {
        if (!mask[i])
            continue;
        marked++;
        if (i >= n_in && !(r2_true[i] <= t * t))
            wrong++;
    }
    if ((double)tp_inside < 0.99 * (double)inside || (double)tp < min_recall * (double)n_in ||
        (double)(marked - wrong) < min_precision * (double)marked)
        fail_msg("recall %zu/%zu (inside 0.8t: %zu/%zu), precision %zu/%zu", tp, n_in,
                 tp_inside, inside, marked - wrong, marked);
}

static void line_outlier_levels(void **state)
{
    static const double outl[] = {0.0, 0.3, 0.6, 0.8};
    const double ltrue[3] = {0.5 / sqrt(1.25), -1 / sqrt(1.25), 3 / sqrt(1.25)};
    size_t k, n = 500;
    (void)state;
    for (k = 0; k < 4; k++) {
        double p[1000], l[3], lall[3], r2[500];
        unsigned char mask[500];
        size_t n_in = (size_t)((1.0 - outl[k]) * (double)n + 0.5), cnt, i, idx[500];
        line_data d = {p, 0};
        po_robust_model m;
        po_robust_options opt;
        po_robust_info info;
        tu_rng r;
        tu_seed(&r, 100 + k);
        line_scene(&r, n, n_in, 0.5, p);
        line_model(&m);
        po_robust_options_init(&opt);
        info.size = sizeof info;
        opt.info = &info;
        assert_int_equal(po_ransac(&m, &d, n, &opt, l, mask, &cnt), PO_OK);
        for (i = 0; i < n; i++)
            r2[i] = line_residual(&d, ltrue, i);
        check_marks(mask, n, n_in, r2, 1.0, 0.93, 0.99);
        assert_int_equal(info.n_inliers, cnt);
        assert_true(info.iterations <= info.cap);
        assert_int_equal(info.cap, 10000); /* automatic: CAP_MIN for samples of 2 */
        assert_int_equal(info.stop_reason, PO_STOP_CONFIDENCE);
        assert_true(info.confidence >= opt.confidence && info.confidence <= 1.0);
        /* as accurate as the least-squares line through the true inliers */
        for (i = 0; i < n_in; i++)
            idx[i] = i;
        memcpy(lall, l, sizeof l);
        line_refit(&d, n_in, idx, NULL, lall);
        if (lall[0] * l[0] + lall[1] * l[1] < 0) {
            lall[0] = -lall[0];
            lall[1] = -lall[1];
            lall[2] = -lall[2];
        }
        assert_near(atan2(l[1], l[0]), atan2(lall[1], lall[0]), 2e-3);
        assert_near(l[2], lall[2], 0.1);
        assert_true(info.rms > 0.3 && info.rms < 0.6);
    }
}

static void line_scorings_and_mestimators(void **state)
{
    static const int scoring[] = {PO_SCORE_MSAC, PO_SCORE_RANSAC, PO_SCORE_LMEDS};
    static const int mest[] = {PO_MEST_NONE, PO_MEST_HUBER, PO_MEST_CAUCHY, PO_MEST_TUKEY};
    const double ltrue[3] = {0.5 / sqrt(1.25), -1 / sqrt(1.25), 3 / sqrt(1.25)};
    double p[800], l[3], r2[400];
    unsigned char mask[400];
    size_t n = 400, n_in = 280, i, s, j;
    line_data d = {p, 0};
    po_robust_model m;
    tu_rng r;
    (void)state;
    tu_seed(&r, 7);
    line_scene(&r, n, n_in, 0.5, p);
    line_model(&m);
    for (i = 0; i < n; i++)
        r2[i] = line_residual(&d, ltrue, i);
    for (s = 0; s < 3; s++)
        for (j = 0; j < 4; j++) {
            po_robust_options opt;
            size_t cnt;
            po_robust_options_init(&opt);
            opt.scoring = scoring[s];
            opt.mestimator = mest[j];
            opt.local_optimization = (int)(j % 2);
            assert_int_equal(po_ransac(&m, &d, n, &opt, l, mask, &cnt), PO_OK);
            check_marks(mask, n, n_in, r2, 1.0, 0.93, 0.99);
            assert_near(fabs(l[0] * ltrue[0] + l[1] * ltrue[1]), 1.0, 1e-5);
        }
}

static void line_prosac_and_reproducible(void **state)
{
    double p[1200], q[600], l1[3], l2[3], l3[3];
    unsigned char m1[600], m2[600];
    size_t n = 600, n_in = 180, i, c1, c2;
    line_data d = {p, 0};
    po_robust_model m;
    po_robust_options opt;
    po_robust_info i1, i2;
    tu_rng r;
    (void)state;
    tu_seed(&r, 11);
    line_scene(&r, n, n_in, 0.5, p);
    /* quality: higher for the true inliers, with overlap */
    for (i = 0; i < n; i++)
        q[i] = (i < n_in ? 1.0 : 0.0) + tu_uniform(&r, 0, 1.5);
    line_model(&m);
    po_robust_options_init(&opt);
    i1.size = i2.size = sizeof i1;
    opt.info = &i1;
    assert_int_equal(po_ransac(&m, &d, n, &opt, l1, m1, &c1), PO_OK);
    opt.info = &i2;
    assert_int_equal(po_ransac(&m, &d, n, &opt, l2, m2, &c2), PO_OK);
    /* same seed: bit-identical */
    assert_memory_equal(l1, l2, sizeof l1);
    assert_memory_equal(m1, m2, n);
    assert_int_equal(i1.iterations, i2.iterations);
    /* PROSAC: the same line, found after fewer samples (its own stopping rule: the best
     * matches are mostly inliers) */
    opt.quality = q;
    opt.info = &i2;
    assert_int_equal(po_ransac(&m, &d, n, &opt, l3, m2, &c2), PO_OK);
    assert_int_equal(i2.stop_reason, PO_STOP_CONFIDENCE);
    assert_true(i2.iterations < i1.iterations);
    assert_near(fabs(l3[0] * l1[0] + l3[1] * l1[1]), 1.0, 1e-6);
    /* another seed: a valid result too */
    opt.quality = NULL;
    opt.seed = 12345;
    assert_int_equal(po_ransac(&m, &d, n, &opt, l3, m2, &c2), PO_OK);
    assert_near(fabs(l3[0] * l1[0] + l3[1] * l1[1]), 1.0, 1e-6);
}

static int cancel_after(void *u, size_t it, size_t bound, size_t inl)
{
    (void)bound;
    (void)inl;
    return it >= *(size_t *)u;
}

static void line_bounds_cancel_workspace(void **state)
{
    double p[400], l[3] = {9, 9, 9}, lref[3];
    unsigned char mask[200];
    size_t n = 200, cnt = 77, stopat = 5, need;
    line_data d = {p, 0};
    po_robust_model m;
    po_robust_options opt;
    po_robust_info info;
    tu_rng r;
    void *ws;
    (void)state;
    tu_seed(&r, 3);
    line_scene(&r, n, 20, 0.5, p); /* 90% outliers: the adaptive bound exceeds the cap */
    line_model(&m);
    po_robust_options_init(&opt);
    info.size = sizeof info;
    opt.info = &info;
    opt.max_iterations = 50;
    assert_int_equal(po_ransac(&m, &d, n, &opt, l, mask, &cnt), PO_OK);
    assert_true(info.iterations <= 50);
    assert_true(d.calls <= 50);
    /* cancellation: status, outputs untouched */
    memcpy(lref, l, sizeof l);
    opt.max_iterations = 1000;
    opt.progress = cancel_after;
    opt.progress_user = &stopat;
    cnt = 77;
    assert_int_equal(po_ransac(&m, &d, n, &opt, l, mask, &cnt), PO_ECANCELLED);
    assert_memory_equal(l, lref, sizeof l);
    assert_int_equal(cnt, 77);
    assert_int_equal(info.stop_reason, PO_STOP_CANCELLED);
    assert_int_equal(info.iterations, 5);
    /* workspace given: same result as allocated; too small: PO_EWORKSPACE */
    opt.progress = NULL;
    need = po_robust_workspace_size(&m, n);
    assert_true(need > 0);
    ws = malloc(need);
    assert_non_null(ws);
    assert_int_equal(po_ransac(&m, &d, n, &opt, lref, NULL, NULL), PO_OK);
    opt.workspace = ws;
    opt.workspace_size = need;
    assert_int_equal(po_ransac(&m, &d, n, &opt, l, NULL, NULL), PO_OK);
    assert_memory_equal(l, lref, sizeof l);
    opt.workspace_size = need - 1;
    assert_int_equal(po_ransac(&m, &d, n, &opt, l, NULL, NULL), PO_EWORKSPACE);
    free(ws);
    assert_true(po_robust_workspace_size(NULL, n) > 0);
}

/*
 * A false consensus (issue 12 §4): a 1D location model (m = 1, model {location, flag}) on
 * 40 points near 0 (the true consensus) and 60 spread over [10, 1000]. Its improve hook
 * replaces the first best by a planted model (flag 1) whose "inliers" are the 60 spread
 * points: 60% support, so the adaptive bound asks for about 8 samples. A sample from them
 * gives a location model that explains only itself: the consensus is never confirmed and
 * the run must not stop on its bound (PO_STOP_UNCONFIRMED at the cap, the confidence it
 * would have claimed still reported). Without the planted model the true one is found,
 * confirmed and ends the run by the bound (PO_STOP_CONFIDENCE well below the cap).
 */
typedef struct loc_data {
    double x[100];
    int plant;
} loc_data;

static int loc_minimal(void *user, const size_t *idx, double *model)
{
    model[0] = ((loc_data *)user)->x[idx[0]];
    model[1] = 0.0;
    return 1;
}

static double loc_residual(void *user, const double *model, size_t i)
{
    double d = ((loc_data *)user)->x[i] - model[0];
    if (model[1] != 0.0)
        return i >= 40 ? 0.0 : 1e6; /* the planted false consensus */
    return d * d;
}

static int loc_improve(void *user, const size_t *idx, double threshold, double *model)
{
    loc_data *d = (loc_data *)user;
    (void)idx;
    (void)threshold;
    if (!d->plant)
        return 0;
    d->plant = 0; /* once */
    model[1] = 1.0;
    return 1;
}

static void false_consensus_unconfirmed(void **state)
{
    loc_data d;
    po_robust_model m;
    po_robust_options opt;
    po_robust_info info;
    double l[2];
    size_t i, cnt;
    tu_rng r;
    (void)state;
    tu_seed(&r, 4242);
    for (i = 0; i < 100; i++)
        d.x[i] = i < 40 ? 0.3 * tu_gauss(&r) : tu_uniform(&r, 10.0, 1000.0);
    memset(&m, 0, sizeof m);
    m.size = sizeof m;
    m.sample_size = 1;
    m.model_dim = 2;
    m.max_models = 1;
    m.minimal = loc_minimal;
    m.residual = loc_residual;
    m.improve = loc_improve;
    po_robust_options_init(&opt);
    info.size = sizeof info;
    opt.info = &info;
    opt.mestimator = PO_MEST_NONE;
    opt.max_iterations = 3000;
    d.plant = 1;
    assert_int_equal(po_ransac(&m, &d, 100, &opt, l, NULL, &cnt), PO_OK);
    assert_true(l[1] != 0.0 && cnt == 60); /* the planted model has the lowest cost */
    assert_int_equal(info.iterations, 3000);
    assert_int_equal(info.stop_reason, PO_STOP_UNCONFIRMED);
    assert_true(info.confidence > opt.confidence); /* what the bound alone would claim */
    /* the true consensus: confirmed, ended by its bound log(0.001) / log(1 − 0.4) ≈ 14
     * (with the SPRT's factor), far below the cap */
    d.plant = 0;
    assert_int_equal(po_ransac(&m, &d, 100, &opt, l, NULL, &cnt), PO_OK);
    assert_true(l[1] == 0.0 && fabs(l[0]) < 0.5 && cnt >= 38);
    assert_int_equal(info.stop_reason, PO_STOP_CONFIDENCE);
    assert_true(info.iterations < 100);
    assert_true(info.confidence >= opt.confidence && info.cap == 3000);
}

static void line_bad_input(void **state)
{
    double p[40], l[3], q[20];
    size_t i;
    line_data d = {p, 0};
    po_robust_model m;
    po_robust_options opt;
    po_robust_info info;
    (void)state;
    for (i = 0; i < 40; i++)
        p[i] = 1.0; /* all duplicates */
    line_model(&m);
    po_robust_options_init(&opt);
    info.size = sizeof info;
    opt.info = &info;
    assert_int_equal(po_ransac(&m, &d, 20, &opt, l, NULL, NULL), PO_EDEGENERATE);
    assert_int_equal(info.stop_reason, PO_STOP_NO_MODEL);
    assert_int_equal(po_ransac(&m, &d, 1, &opt, l, NULL, NULL), PO_ETOOFEW);
    assert_int_equal(po_ransac(NULL, &d, 20, &opt, l, NULL, NULL), PO_EINVAL);
    assert_int_equal(po_ransac(&m, &d, 20, &opt, NULL, NULL, NULL), PO_EINVAL);
    m.residual = NULL;
    assert_int_equal(po_ransac(&m, &d, 20, &opt, l, NULL, NULL), PO_EINVAL);
    line_model(&m);
    m.size = 8;
    assert_int_equal(po_ransac(&m, &d, 20, &opt, l, NULL, NULL), PO_EINVAL);
    line_model(&m);
    opt.threshold = -1;
    assert_int_equal(po_ransac(&m, &d, 20, &opt, l, NULL, NULL), PO_EINVAL);
    opt.threshold = NAN;
    assert_int_equal(po_ransac(&m, &d, 20, &opt, l, NULL, NULL), PO_EINVAL);
    po_robust_options_init(&opt);
    opt.confidence = 1.0;
    assert_int_equal(po_ransac(&m, &d, 20, &opt, l, NULL, NULL), PO_EINVAL);
    po_robust_options_init(&opt);
    opt.scoring = 9;
    assert_int_equal(po_ransac(&m, &d, 20, &opt, l, NULL, NULL), PO_EINVAL);
    po_robust_options_init(&opt);
    opt.size = 0;
    assert_int_equal(po_ransac(&m, &d, 20, &opt, l, NULL, NULL), PO_EINVAL);
    /* an old, shorter options struct: the fields beyond its size take the defaults */
    po_robust_options_init(&opt);
    opt.size = offsetof(po_robust_options, max_iterations);
    opt.scoring = 9; /* not covered by size: ignored */
    for (i = 0; i < 20; i++) {
        p[2 * i] = (double)i;
        p[2 * i + 1] = 2.0 * (double)i;
    }
#ifdef PORIENT_NO_MALLOC
    /* without an allocator, a struct too short to carry a workspace is refused */
    assert_int_equal(po_ransac(&m, &d, 20, &opt, l, NULL, NULL), PO_EUNSUPPORTED);
    po_robust_options_init(&opt);
#endif
    assert_int_equal(po_ransac(&m, &d, 20, &opt, l, NULL, NULL), PO_OK);
    assert_near(l[0] + 2 * l[1], 0, 1e-12);
    /* NaN data: those observations are outliers, never a crash */
    p[0] = NAN;
    p[7] = INFINITY;
    po_robust_options_init(&opt);
    assert_int_equal(po_ransac(&m, &d, 20, &opt, l, NULL, &i), PO_OK);
    assert_int_equal(i, 18);
    /* NaN quality */
    for (i = 0; i < 20; i++)
        q[i] = 1;
    q[3] = NAN;
    opt.quality = q;
    assert_int_equal(po_ransac(&m, &d, 20, &opt, l, NULL, NULL), PO_ENONFINITE);
    /* NULL options: the defaults */
    assert_int_equal(po_ransac(&m, &d, 20, NULL, l, NULL, NULL), PO_OK);
}

static void line_refine(void **state)
{
    const double ltrue[3] = {0.5 / sqrt(1.25), -1 / sqrt(1.25), 3 / sqrt(1.25)};
    double p[600], l[3], l0[3], ws[1000];
    size_t n = 300, i, j;
    line_data d = {p, 0};
    po_robust_model m;
    tu_rng r;
    (void)state;
    tu_seed(&r, 5);
    line_scene(&r, n, 240, 0.5, p);
    line_model(&m);
    /* a start 2 px off: Tukey with c = 2 px pulls it onto the line despite 20% outliers;
     * plain least squares (NONE) is dragged away by the outliers */
    for (j = 1; j <= 3; j++) {
        memcpy(l, ltrue, sizeof l);
        l[2] += 2.0;
        assert_int_equal(po_robust_refine(&m, &d, n, (int)j, 2.0, 20, NULL, 0, l), PO_OK);
        assert_near(fabs(l[0] * ltrue[0] + l[1] * ltrue[1]), 1.0, j == 1 ? 1e-3 : 1e-5);
        if (j != PO_MEST_HUBER)
            assert_near(l[2], ltrue[2], 0.2);
    }
    memcpy(l0, ltrue, sizeof l0);
    assert_int_equal(po_robust_refine(&m, &d, n, PO_MEST_NONE, 2.0, 1, NULL, 0, l0), PO_OK);
    assert_true(fabs(l0[2] - ltrue[2]) > fabs(l[2] - ltrue[2]));
    /* caller workspace, errors */
    memcpy(l0, ltrue, sizeof l0);
    assert_int_equal(po_robust_refine(&m, &d, n, PO_MEST_TUKEY, 2.0, 20, ws, 100, l0),
                     PO_EWORKSPACE);
    memcpy(l0, ltrue, sizeof l0);
    l0[2] += 2.0;
    assert_int_equal(po_robust_refine(&m, &d, 50, PO_MEST_TUKEY, 2.0, 20, ws, sizeof ws, l0),
                     PO_OK);
    assert_int_equal(po_robust_refine(&m, &d, n, 7, 2.0, 20, NULL, 0, l0), PO_EINVAL);
    assert_int_equal(po_robust_refine(&m, &d, n, PO_MEST_TUKEY, 0.0, 20, NULL, 0, l0),
                     PO_EINVAL);
    assert_int_equal(po_robust_refine(&m, &d, 1, PO_MEST_TUKEY, 1.0, 20, NULL, 0, l0),
                     PO_ETOOFEW);
    l0[0] = NAN;
    assert_int_equal(po_robust_refine(&m, &d, n, PO_MEST_TUKEY, 1.0, 20, NULL, 0, l0),
                     PO_ENONFINITE);
    m.refit = NULL;
    assert_int_equal(po_robust_refine(&m, &d, n, PO_MEST_TUKEY, 1.0, 20, NULL, 0, l),
                     PO_EINVAL);
    for (i = 0; i < 3; i++)
        assert_true(isfinite(l[i]));
}

/* ---- the batch-residual hook (po_robust_model.residuals) and the old struct size ---- */

/* the line model's data with a count of the batch hook's calls (line_data first: the line
 * callbacks take the same user pointer) */
typedef struct batch_data {
    line_data line;
    size_t batch_calls, batch_obs;
} batch_data;

/* line_residual over observations i0..i0+count−1: the same values, one call */
static void line_residuals(void *user, const double *l, size_t i0, size_t count, double *r2)
{
    batch_data *b = (batch_data *)user;
    size_t j;
    assert_true(count >= 1 && count <= 64);
    b->batch_calls++;
    b->batch_obs += count;
    for (j = 0; j < count; j++)
        r2[j] = line_residual(user, l, i0 + j);
}

/* po_robust_model as the header declared it before the residuals hook: what a caller
 * compiled against that header passes */
typedef struct old_model {
    size_t size, sample_size, model_dim, max_models, min_refit;
    int (*minimal)(void *user, const size_t *idx, double *models);
    double (*residual)(void *user, const double *model, size_t i);
    int (*refit)(void *user, size_t k, const size_t *idx, const double *w, double *model);
    int (*degenerate)(void *user, const size_t *idx);
    int (*improve)(void *user, const size_t *idx, double threshold, double *model);
} old_model;

/* one run and one refinement of the line model: model, marks, statistics */
typedef struct line_result {
    po_status st, st_refine;
    double l[3], lr[3];
    unsigned char mask[300];
    size_t cnt;
    po_robust_info info;
} line_result;

static void line_run(const po_robust_model *m, batch_data *b, size_t n, line_result *res)
{
    po_robust_options opt;
    const double start[3] = {0.5 / sqrt(1.25), -1 / sqrt(1.25), 5 / sqrt(1.25)};
    memset(res, 0, sizeof *res);
    po_robust_options_init(&opt);
    opt.seed = 17;
    res->info.size = sizeof res->info;
    opt.info = &res->info;
    res->st = po_ransac(m, b, n, &opt, res->l, res->mask, &res->cnt);
    memcpy(res->lr, start, sizeof start);
    res->st_refine = po_robust_refine(m, b, n, PO_MEST_TUKEY, 2.0, 10, NULL, 0, res->lr);
}

static void assert_same_run(const line_result *a, const line_result *b, size_t n)
{
    assert_int_equal(a->st, PO_OK);
    assert_int_equal(b->st, PO_OK);
    assert_int_equal(a->st_refine, PO_OK);
    assert_int_equal(b->st_refine, PO_OK);
    assert_memory_equal(a->l, b->l, sizeof a->l);
    assert_memory_equal(a->lr, b->lr, sizeof a->lr);
    assert_memory_equal(a->mask, b->mask, n);
    assert_int_equal(a->cnt, b->cnt);
    assert_int_equal(a->info.iterations, b->info.iterations);
    assert_int_equal(a->info.models, b->info.models);
    assert_int_equal(a->info.local_optimizations, b->info.local_optimizations);
    assert_int_equal(a->info.stop_reason, b->info.stop_reason);
    assert_memory_equal(&a->info.rms, &b->info.rms, sizeof a->info.rms);
    assert_memory_equal(&a->info.score, &b->info.score, sizeof a->info.score);
}

/* the same seed gives the same run with the hook as without it (the hook gives the same
 * values), and the engine calls it: for the scoring passes, the refits and IRLS */
static void line_batch_hook(void **state)
{
    double p[600];
    size_t n = 300, calls;
    batch_data b;
    po_robust_model m;
    line_result plain, hooked;
    tu_rng r;
    (void)state;
    tu_seed(&r, 23);
    line_scene(&r, n, 150, 0.5, p);
    memset(&b, 0, sizeof b);
    b.line.p = p;
    line_model(&m);
    line_run(&m, &b, n, &plain);
    assert_int_equal(b.batch_calls, 0);
    m.residuals = line_residuals;
    line_run(&m, &b, n, &hooked);
    assert_same_run(&plain, &hooked, n);
    /* every call but the last of a pass covers 64 observations: the passes over all 300
     * give 4 of 64 and one of 44 */
    assert_true(b.batch_calls >= 5 && b.batch_obs >= n);
    /* po_robust_refine alone uses it too */
    calls = b.batch_calls;
    hooked.lr[2] += 1.0;
    assert_int_equal(po_robust_refine(&m, &b, n, PO_MEST_HUBER, 2.0, 3, NULL, 0, hooked.lr),
                     PO_OK);
    assert_true(b.batch_calls > calls);
    assert_true(po_robust_workspace_size(&m, n) > 0);
}

/* a struct of the old size, which ends at improve: accepted, and nothing beyond it is
 * read (a residuals pointer behind it, as garbage in an old caller's memory, is not
 * called); a size between the two is an old one; a size shorter than the old struct is
 * refused */
static void line_old_model_size(void **state)
{
    double p[600];
    size_t n = 300;
    batch_data b;
    po_robust_model m, cur;
    struct {
        old_model old;
        void (*beyond)(void *user, const double *model, size_t i0, size_t count, double *r2);
    } mem;
    line_result plain, old;
    tu_rng r;
    (void)state;
    tu_seed(&r, 23);
    line_scene(&r, n, 150, 0.5, p);
    memset(&b, 0, sizeof b);
    b.line.p = p;
    line_model(&m);
    line_run(&m, &b, n, &plain);
    memset(&mem, 0, sizeof mem);
    mem.old.size = sizeof mem.old;
    mem.old.sample_size = m.sample_size;
    mem.old.model_dim = m.model_dim;
    mem.old.max_models = m.max_models;
    mem.old.min_refit = m.min_refit;
    mem.old.minimal = m.minimal;
    mem.old.residual = m.residual;
    mem.old.refit = m.refit;
    mem.old.degenerate = m.degenerate;
    mem.beyond = line_residuals;
    assert_int_equal(sizeof mem.old, offsetof(po_robust_model, residuals));
    line_run((const po_robust_model *)(const void *)&mem.old, &b, n, &old);
    assert_same_run(&plain, &old, n);
    assert_int_equal(b.batch_calls, 0);
    assert_int_equal(po_robust_workspace_size((const po_robust_model *)(const void *)&mem.old, n),
                     po_robust_workspace_size(&m, n));
    /* the new struct with an old size: residuals not read */
    cur = m;
    cur.residuals = line_residuals;
    cur.size = offsetof(po_robust_model, residuals) + 1;
    line_run(&cur, &b, n, &old);
    assert_same_run(&plain, &old, n);
    assert_int_equal(b.batch_calls, 0);
    cur.size = offsetof(po_robust_model, residuals) - 1;
    assert_int_equal(po_ransac(&cur, &b, n, NULL, old.l, NULL, NULL), PO_EINVAL);
    assert_int_equal(po_robust_workspace_size(&cur, n), 0);
}

/* ---- scenes of two and three views ---- */

typedef struct scene {
    size_t n, n_in;
    double K[9], P[3][12], R[3][9], X0[3][3];
    double X[4 * 1200], x[3][3 * 1200];
} scene;

/* inliers uniform in the box around (0, 0, 12) (the first n_plane of them on the plane
 * Z = 12), seen by up to three cameras with noise σ; the outliers (index ≥ n_in) uniform in
 * the bounding box of the inliers' image points, independently per view */
static void make_scene(tu_rng *r, scene *s, size_t n, size_t n_in, size_t n_plane,
                       double sigma)
{
    static const double C[3][3] = {{-2, 0, 0}, {2, 0.5, 0.3}, {0.3, 2.2, -0.5}};
    const double c[3] = {0, 0, 12}, h[3] = {4, 3, 3}, hp[3] = {4, 3, 0};
    size_t v, i;
    s->n = n;
    s->n_in = n_in;
    tu_random_K(r, s->K);
    tu_random_points(r, n_plane, c, hp, s->X);
    tu_random_points(r, n - n_plane, c, h, s->X + 4 * n_plane);
    for (v = 0; v < 3; v++) {
        double lo[2] = {1e300, 1e300}, hi[2] = {-1e300, -1e300};
        memcpy(s->X0[v], C[v], sizeof C[v]);
        tu_look_at(s->X0[v], c, 0.1 * (double)v, s->R[v]);
        tu_compose(s->K, s->R[v], s->X0[v], s->P[v]);
        tu_project(s->P[v], n, s->X, sigma, r, s->x[v]);
        for (i = 0; i < n_in; i++) {
            int k;
            for (k = 0; k < 2; k++) {
                lo[k] = fmin(lo[k], s->x[v][3 * i + k]);
                hi[k] = fmax(hi[k], s->x[v][3 * i + k]);
            }
        }
        for (i = n_in; i < n; i++) {
            s->x[v][3 * i] = tu_uniform(r, lo[0], hi[0]);
            s->x[v][3 * i + 1] = tu_uniform(r, lo[1], hi[1]);
            s->x[v][3 * i + 2] = 1.0;
        }
    }
}

/* match qualities that favour the inliers (PROSAC): inlier 1 + U(0, 1.5), outlier U(0, 1.5) */
static void make_quality(tu_rng *r, size_t n, size_t n_in, double *q)
{
    size_t i;
    for (i = 0; i < n; i++)
        q[i] = (i < n_in ? 1.0 : 0.0) + tu_uniform(r, 0, 1.5);
}

static double norm9(const double *v)
{
    return sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2] + v[3] * v[3] + v[4] * v[4] +
                v[5] * v[5] + v[6] * v[6] + v[7] * v[7] + v[8] * v[8]);
}


static void sampson_r2(const double F[9], size_t n, const double *x1, const double *x2,
                       double *r2)
{
    size_t i;
    for (i = 0; i < n; i++) {
        double d = HUGE_VAL;
        po_sampson_distance(F, x1 + 3 * i, x2 + 3 * i, &d);
        r2[i] = d * d;
    }
}

static size_t count_true(const unsigned char *mask, size_t n_in)
{
    size_t i, k = 0;
    for (i = 0; i < n_in; i++)
        k += mask[i] != 0;
    return k;
}

/* ---- F ---- */

static void fundamental_outlier_levels(void **state)
{
    static const double outl[] = {0.0, 0.3, 0.6, 0.7, 0.8};
    /* precision: at 70–80% outliers, 3–4 uniform outliers per inlier fall into the band
     * of ± t around an epipolar line estimated to ± 0.1–0.2 px (measured 97.9% at 70%) */
    static const double min_prec[] = {0.99, 0.99, 0.99, 0.97, 0.96};
    static scene s;
    size_t k, n = 500;
    (void)state;
    for (k = 0; k < 5; k++) {
        double F[9], Ft[9], Fall[9], r2[1200], q[1200], rms_all, rms;
        unsigned char mask[1200];
        size_t n_in = (size_t)((1.0 - outl[k]) * (double)n + 0.5), cnt;
        po_robust_options opt;
        po_robust_info info;
        tu_rng r;
        tu_seed(&r, 200 + k);
        make_scene(&r, &s, n, n_in, 0, 0.5);
        assert_int_equal(po_fundamental_from_projections(s.P[0], s.P[1], Ft), PO_OK);
        po_robust_options_init(&opt);
        info.size = sizeof info;
        opt.info = &info;
        if (outl[k] > 0.65) { /* 7-point samples at ≥ 70% outliers: PROSAC with qualities */
            make_quality(&r, n, n_in, q);
            opt.quality = q;
        }
        assert_int_equal(po_ransac_fundamental(n, s.x[0], s.x[1], &opt, F, mask, &cnt), PO_OK);
        sampson_r2(Ft, n, s.x[0], s.x[1], r2);
        check_marks(mask, n, n_in, r2, 1.0, 0.93, min_prec[k]);
        assert_true(info.iterations <= info.cap);
        assert_int_equal(info.n_inliers, cnt);
        /* as accurate as the all-inlier estimate */
        assert_int_equal(po_fundamental_8pt(n_in, s.x[0], s.x[1], Fall), PO_OK);
        rms_all = tu_sampson_rms(Fall, n_in, s.x[0], s.x[1]);
        rms = tu_sampson_rms(F, n_in, s.x[0], s.x[1]);
        if (rms > 1.02 * rms_all)
            fail_msg("outliers %.0f%%: true-inlier Sampson RMS %.4f vs all-inlier 8-point %.4f",
                     100 * outl[k], rms, rms_all);
        /* the model itself: Sampson RMS of the noise-free image points under F (the error of
         * F), within 25% of the all-inlier 8-point estimate's (an oracle that knows the
         * inliers; measured ratios 1.03, 0.79, 1.17, 1.05 from 0% to 70%), 50% at 80%
         * (100 inliers: the ratio moved between 1.0 and 1.41 with the sampling path) */
        {
            static double y1[3 * 1200], y2[3 * 1200];
            double e, e_all;
            tu_project(s.P[0], n_in, s.X, 0, NULL, y1);
            tu_project(s.P[1], n_in, s.X, 0, NULL, y2);
            e = tu_sampson_rms(F, n_in, y1, y2);
            e_all = tu_sampson_rms(Fall, n_in, y1, y2);
            if (e > (outl[k] > 0.75 ? 1.5 : 1.25) * e_all)
                fail_msg("outliers %.0f%%: F error %.4f px vs all-inlier 8-point %.4f px",
                         100 * outl[k], e, e_all);
        }
        assert_true(info.rms > 0.25 && info.rms < 0.6);
    }
}

/*
 * PROSAC's stopping rule (non-randomness and maximality on the best matches): with qualities
 * that rank the inliers first (overlapping: make_quality), PROSAC stops after far fewer
 * samples than uniform sampling at the same outlier rate, with the same accuracy (both
 * within 2% of the all-inlier 8-point estimate's true-inlier Sampson RMS, the same marks
 * within 1%),
 * and the same seed gives the same result bit for bit. Uniform sampling gets the samples its
 * bound asks for (tens of thousands at 70% outliers: max_iterations raised), so that both
 * stop by confidence.
 */
static void fundamental_prosac_stops_early(void **state)
{
    static const double outl[] = {0.5, 0.6, 0.7};
    static scene s;
    size_t k, n = 1000;
    (void)state;
    for (k = 0; k < 3; k++) {
        double F[2][9], F2[9], Ft[9], Fall[9], r2[1000], q[1000], rms_all, rms[2];
        unsigned char mask[2][1000], mask2[1000];
        size_t n_in = (size_t)((1.0 - outl[k]) * (double)n + 0.5), it[2], v;
        po_robust_options opt;
        po_robust_info info;
        tu_rng r;
        tu_seed(&r, 700 + k);
        make_scene(&r, &s, n, n_in, 0, 0.5);
        make_quality(&r, n, n_in, q);
        assert_int_equal(po_fundamental_from_projections(s.P[0], s.P[1], Ft), PO_OK);
        sampson_r2(Ft, n, s.x[0], s.x[1], r2);
        assert_int_equal(po_fundamental_8pt(n_in, s.x[0], s.x[1], Fall), PO_OK);
        rms_all = tu_sampson_rms(Fall, n_in, s.x[0], s.x[1]);
        for (v = 0; v < 2; v++) { /* 0: uniform, 1: PROSAC */
            po_robust_options_init(&opt);
            info.size = sizeof info;
            opt.info = &info;
            opt.quality = v ? q : NULL;
            opt.max_iterations = 200000;
            assert_int_equal(po_ransac_fundamental(n, s.x[0], s.x[1], &opt, F[v], mask[v], NULL),
                             PO_OK);
            it[v] = info.iterations;
            assert_int_equal(info.stop_reason, PO_STOP_CONFIDENCE);
            rms[v] = tu_sampson_rms(F[v], n_in, s.x[0], s.x[1]);
            if (v == 0)
                check_marks(mask[v], n, n_in, r2, 1.0, 0.93, outl[k] > 0.65 ? 0.97 : 0.99);
            if (rms[v] > 1.02 * rms_all)
                fail_msg("outliers %.0f%%, %s: true-inlier Sampson RMS %.4f vs all-inlier "
                         "8-point %.4f", 100 * outl[k], v ? "PROSAC" : "uniform", rms[v], rms_all);
        }
        /* PROSAC's result as good as uniform sampling's: the true-inlier Sampson RMS within
         * 1% (both within 2% of the oracle above; measured differences 0.1–0.6%), the true
         * inliers marked within 1% of n_in, the precision of check_marks */
        {
            size_t tp0 = count_true(mask[0], n_in), tp1 = count_true(mask[1], n_in), i,
                   wrong = 0;
            for (i = n_in; i < n; i++)
                wrong += mask[1][i] && !(r2[i] <= 1.0);
            if (rms[1] > 1.01 * rms[0] || tp1 + n_in / 100 < tp0 ||
                (double)wrong > (outl[k] > 0.65 ? 0.03 : 0.01) * (double)(tp1 + wrong))
                fail_msg("outliers %.0f%%: PROSAC RMS %.4f, %zu true inliers, %zu wrong; "
                         "uniform RMS %.4f, %zu true inliers", 100 * outl[k], rms[1], tp1,
                         wrong, rms[0], tp0);
        }
        /* PROSAC stopped by its own rule, after a tenth of the uniform samples or fewer */
        if (10 * it[1] > it[0])
            fail_msg("outliers %.0f%%: PROSAC %zu samples, uniform %zu", 100 * outl[k], it[1],
                     it[0]);
        /* same seed, same qualities: bit-identical */
        assert_int_equal(po_ransac_fundamental(n, s.x[0], s.x[1], &opt, F2, mask2, NULL), PO_OK);
        assert_memory_equal(F2, F[1], sizeof F2);
        assert_memory_equal(mask2, mask[1], n);
        assert_int_equal(info.iterations, it[1]);
        printf("PROSAC %.0f%% outliers: %zu samples, uniform %zu\n", 100 * outl[k], it[1], it[0]);
    }
}

static void fundamental_reproducible(void **state)
{
    static scene s;
    double F1[9], F2[9];
    unsigned char m1[400], m2[400];
    size_t n = 400, c1, c2, need;
    po_robust_options opt;
    void *ws;
    tu_rng r;
    (void)state;
    tu_seed(&r, 31);
    make_scene(&r, &s, n, 200, 0, 0.5);
    po_robust_options_init(&opt);
    opt.seed = 99;
    assert_int_equal(po_ransac_fundamental(n, s.x[0], s.x[1], &opt, F1, m1, &c1), PO_OK);
    need = po_robust_workspace_size(NULL, n);
    ws = malloc(need);
    assert_non_null(ws);
    opt.workspace = ws;
    opt.workspace_size = need;
    assert_int_equal(po_ransac_fundamental(n, s.x[0], s.x[1], &opt, F2, m2, &c2), PO_OK);
    assert_memory_equal(F1, F2, sizeof F1);
    assert_memory_equal(m1, m2, n);
    assert_int_equal(c1, c2);
    opt.workspace_size = need - 1;
    assert_int_equal(po_ransac_fundamental(n, s.x[0], s.x[1], &opt, F2, m2, &c2),
                     PO_EWORKSPACE);
    free(ws);
}

/* the same seed gives bit-identical results at 60% outliers too (a run of thousands of
 * samples, SPRT and LO), statistics included; another seed takes another path */
static void fundamental_reproducible_long(void **state)
{
    static scene s;
    double F1[9], F2[9];
    unsigned char m1[500], m2[500];
    size_t n = 500, c1, c2;
    po_robust_options opt;
    po_robust_info i1, i2;
    tu_rng r;
    (void)state;
    tu_seed(&r, 33);
    make_scene(&r, &s, n, 200, 0, 0.5);
    po_robust_options_init(&opt);
    i1.size = i2.size = sizeof i1;
    opt.info = &i1;
    assert_int_equal(po_ransac_fundamental(n, s.x[0], s.x[1], &opt, F1, m1, &c1), PO_OK);
    opt.info = &i2;
    assert_int_equal(po_ransac_fundamental(n, s.x[0], s.x[1], &opt, F2, m2, &c2), PO_OK);
    assert_memory_equal(F1, F2, sizeof F1);
    assert_memory_equal(m1, m2, n);
    assert_int_equal(c1, c2);
    assert_int_equal(i1.iterations, i2.iterations);
    assert_int_equal(i1.models, i2.models);
    assert_int_equal(i1.local_optimizations, i2.local_optimizations);
    assert_memory_equal(&i1.rms, &i2.rms, sizeof i1.rms);
    assert_memory_equal(&i1.score, &i2.score, sizeof i1.score);
    assert_true(i1.iterations > 1000); /* a long run: 0.4⁷ of the samples are clean */
    opt.seed = 12345;
    assert_int_equal(po_ransac_fundamental(n, s.x[0], s.x[1], &opt, F2, m2, &c2), PO_OK);
    assert_true(i2.iterations != i1.iterations || memcmp(F1, F2, sizeof F1) != 0);
}

/*
 * The adaptive bound follows the final inlier count: the local optimisation iterates its
 * least squares until the inlier set stops growing, so the bound it sets is within a few
 * percent of k = log(1 − p) / log(1 − εᵐ) of the FINAL inlier ratio ε (one refit from a
 * 7-point F's inliers left 10–20% outside: 331 samples instead of 108 on bench_robust's
 * scene at 30% outliers; at most four refits still drew 575 against a bound of 101 on this
 * test's 30% scene). Checked against 1.4 k (the SPRT's factor 1 − 1/A and a bound set
 * before the last LO gains add a little; and the run waits past the bound for a sample
 * that confirms the best consensus: 133 samples here where the bound is 101, the SPRT at
 * the LO's ε = 0.67 rejecting the models of three of the four all-inlier samples first).
 */
static void fundamental_bound_follows_lo(void **state)
{
    static const double outl[] = {0.0, 0.3, 0.5};
    static scene s;
    size_t k, n = 500;
    (void)state;
    for (k = 0; k < 3; k++) {
        double F[9], eps, kb;
        size_t n_in = (size_t)((1.0 - outl[k]) * (double)n + 0.5), cnt;
        po_robust_options opt;
        po_robust_info info;
        tu_rng r;
        tu_seed(&r, 300 + k);
        make_scene(&r, &s, n, n_in, 0, 0.5);
        po_robust_options_init(&opt);
        info.size = sizeof info;
        opt.info = &info;
        assert_int_equal(po_ransac_fundamental(n, s.x[0], s.x[1], &opt, F, NULL, &cnt), PO_OK);
        eps = (double)cnt / (double)n;
        kb = log(1.0 - opt.confidence) / log(1.0 - pow(eps, 7.0));
        assert_int_equal(info.stop_reason, PO_STOP_CONFIDENCE);
        if (!((double)info.iterations <= 1.4 * kb + 2.0))
            fail_msg("outliers %.0f%%: %zu samples drawn, bound from the final %zu inliers %.1f",
                     100 * outl[k], info.iterations, cnt, kb);
    }
}

/* a dominant plane: 150 of 180 inliers on Z = 12, 40% outliers; DEGENSAC keeps the 30 off
 * the plane */
static void fundamental_dominant_plane(void **state)
{
    static scene s;
    double F[9], Ft[9], r2[300];
    unsigned char mask[300];
    size_t n = 300, n_in = 180, cnt, i, off = 0;
    po_robust_options opt;
    tu_rng r;
    (void)state;
    tu_seed(&r, 41);
    make_scene(&r, &s, n, n_in, 150, 0.5);
    assert_int_equal(po_fundamental_from_projections(s.P[0], s.P[1], Ft), PO_OK);
    po_robust_options_init(&opt);
    assert_int_equal(po_ransac_fundamental(n, s.x[0], s.x[1], &opt, F, mask, &cnt), PO_OK);
    sampson_r2(Ft, n, s.x[0], s.x[1], r2);
    check_marks(mask, n, n_in, r2, 1.0, 0.93, 0.99);
    for (i = 150; i < n_in; i++)
        off += mask[i] != 0;
    assert_true(off >= 27);
    /* the epipolar geometry, not just the plane: the true F explains the estimate's inliers */
    assert_true(tu_sampson_rms(F, 30, s.x[0] + 450, s.x[1] + 450) < 0.8);
}

static void fundamental_degenerate_input(void **state)
{
    static scene s;
    double F[9] = {0}, Fref[9], q[100];
    unsigned char mask[100];
    size_t n = 100, cnt = 5, i;
    po_robust_options opt;
    po_robust_info info;
    tu_rng r;
    (void)state;
    tu_seed(&r, 51);
    /* all points on a plane: F is not determined */
    make_scene(&r, &s, n, 70, 70, 0.5);
    po_robust_options_init(&opt);
    info.size = sizeof info;
    opt.info = &info;
    memcpy(Fref, F, sizeof F);
    assert_int_equal(po_ransac_fundamental(n, s.x[0], s.x[1], &opt, F, mask, &cnt),
                     PO_EDEGENERATE);
    assert_memory_equal(F, Fref, sizeof F);
    assert_int_equal(cnt, 5);
    /* duplicates: every sample degenerate */
    for (i = 0; i < n; i++) {
        memcpy(s.x[0] + 3 * i, s.x[0], 3 * sizeof(double));
        memcpy(s.x[1] + 3 * i, s.x[1], 3 * sizeof(double));
    }
    assert_int_equal(po_ransac_fundamental(n, s.x[0], s.x[1], &opt, F, mask, &cnt),
                     PO_EDEGENERATE);
    assert_true(info.iterations <= info.cap);
    /* no sample gave a model: the run gave up after 10⁴ samples, not at the cap */
    assert_int_equal(info.stop_reason, PO_STOP_NO_MODEL);
    assert_true(info.iterations <= 10000);
    /* the automatic cap of 7-point samples at the default confidence 0.999:
     * 3 log(0.001) / log(1 − 0.2⁷) = 1618994.8 (the bound at 80% outliers, tripled) */
    assert_int_equal(info.cap, 1618995);
    /* the iteration bound holds at 90% outliers, and the stop says the cap ended the run
     * below the requested confidence: 1 − (1 − 0.1⁷)²⁰ at most */
    make_scene(&r, &s, n, 10, 0, 0.5);
    opt.max_iterations = 20;
    assert_int_equal(po_ransac_fundamental(n, s.x[0], s.x[1], &opt, F, mask, &cnt), PO_OK);
    assert_int_equal(info.iterations, 20);
    assert_int_equal(info.cap, 20);
    assert_int_equal(info.stop_reason, PO_STOP_MAX_ITERATIONS);
    assert_true(info.confidence < 1e-3);
    /* too few, NULL, NaN, bad options */
    po_robust_options_init(&opt);
    assert_int_equal(po_ransac_fundamental(6, s.x[0], s.x[1], &opt, F, mask, &cnt),
                     PO_ETOOFEW);
    assert_int_equal(po_ransac_fundamental(n, NULL, s.x[1], &opt, F, mask, &cnt), PO_EINVAL);
    assert_int_equal(po_ransac_fundamental(n, s.x[0], s.x[1], &opt, NULL, mask, &cnt),
                     PO_EINVAL);
    opt.threshold = 0;
    assert_int_equal(po_ransac_fundamental(n, s.x[0], s.x[1], &opt, F, mask, &cnt),
                     PO_EINVAL);
    po_robust_options_init(&opt);
    for (i = 0; i < n; i++)
        q[i] = 1.0;
    q[5] = INFINITY;
    opt.quality = q;
    assert_int_equal(po_ransac_fundamental(n, s.x[0], s.x[1], &opt, F, mask, &cnt),
                     PO_ENONFINITE);
    s.x[1][7] = NAN;
    assert_int_equal(po_ransac_fundamental(n, s.x[0], s.x[1], NULL, F, mask, &cnt),
                     PO_ENONFINITE);
    /* a point at infinity is an outlier, not an error */
    s.x[1][7] = 1.0;
    s.x[1][8] = 0.0;
    assert_int_equal(po_ransac_fundamental(n, s.x[0], s.x[1], NULL, F, mask, &cnt), PO_OK);
    assert_int_equal(mask[2], 0);
}

/* ---- real data: VGG model house, corner correspondences with injected outliers ---- */

/* correspondences of the views va, vb (pixels, homogeneous); returns their count */
static size_t vgg_pairs(int va, int vb, int vc, double *xa, double *xb, double *xc,
                        size_t cap)
{
    char rel[128];
    double *ca = NULL, *cb = NULL, *cc = NULL;
    long na, nb, nc;
    FILE *f;
    char line[512];
    size_t k = 0;
    snprintf(rel, sizeof rel, "vgg/model_house/2D/house.%03d.corners", va);
    na = tu_read_doubles(tu_data_path(rel), &ca);
    snprintf(rel, sizeof rel, "vgg/model_house/2D/house.%03d.corners", vb);
    nb = tu_read_doubles(tu_data_path(rel), &cb);
    snprintf(rel, sizeof rel, "vgg/model_house/2D/house.%03d.corners", vc);
    nc = tu_read_doubles(tu_data_path(rel), &cc);
    f = fopen(tu_data_path("vgg/model_house/2D/house.nview-corners"), "r");
    assert_true(na > 0 && nb > 0 && nc > 0 && f != NULL);
    while (k < cap && fgets(line, sizeof line, f)) {
        long id[10];
        int v = 0;
        char *p = line, *end;
        while (v < 10) {
            while (*p == ' ' || *p == '\t')
                p++;
            if (*p == '*') {
                id[v++] = -1;
                p++;
                continue;
            }
            id[v] = strtol(p, &end, 10);
            if (end == p)
                break;
            p = end;
            v++;
        }
        if (v < 10 || id[va] < 0 || id[vb] < 0 || id[vc] < 0)
            continue;
        xa[3 * k] = ca[2 * id[va]];
        xa[3 * k + 1] = ca[2 * id[va] + 1];
        xb[3 * k] = cb[2 * id[vb]];
        xb[3 * k + 1] = cb[2 * id[vb] + 1];
        xc[3 * k] = cc[2 * id[vc]];
        xc[3 * k + 1] = cc[2 * id[vc] + 1];
        xa[3 * k + 2] = xb[3 * k + 2] = xc[3 * k + 2] = 1.0;
        k++;
    }
    fclose(f);
    free(ca);
    free(cb);
    free(cc);
    return k;
}

/* replace the correspondences from n_in on by random points in the images' extent */
static void inject_outliers(tu_rng *r, size_t n_in, size_t n, double *x)
{
    size_t i;
    for (i = n_in; i < n; i++) {
        x[3 * i] = tu_uniform(r, 0, 768);
        x[3 * i + 1] = tu_uniform(r, 0, 576);
        x[3 * i + 2] = 1.0;
    }
}

static void read_P(const char *rel, double P[12])
{
    double *v = NULL;
    long k = tu_read_doubles(tu_data_path(rel), &v);
    assert_int_equal(k, 12);
    memcpy(P, v, sizeof(double) * 12);
    free(v);
}

/* keep the correspondences within 1 px (Sampson) of the F of the given cameras: the
 * "true inliers" of the real data (a few VGG corners are mismatched by several pixels) */
static size_t keep_consistent(const double F[9], size_t n, double *x1, double *x2, double *x3)
{
    size_t i, k = 0;
    for (i = 0; i < n; i++) {
        double d;
        if (po_sampson_distance(F, x1 + 3 * i, x2 + 3 * i, &d) != PO_OK || !(d <= 1.0))
            continue;
        memmove(x1 + 3 * k, x1 + 3 * i, 3 * sizeof(double));
        memmove(x2 + 3 * k, x2 + 3 * i, 3 * sizeof(double));
        memmove(x3 + 3 * k, x3 + 3 * i, 3 * sizeof(double));
        k++;
    }
    return k;
}

/*
 * Real data, five VGG model house pairs with ≥ 150 correspondences consistent with the
 * given cameras, as many random outliers injected (50%): ≥ 95% of the true correspondences
 * marked, few false marks, and the true-inlier Sampson RMS within 10% of the 8-point
 * estimate from exactly the true correspondences (an oracle; measured ratios 0.99–1.04: on
 * these weakly determined pairs a couple of outliers inside the 1 px bands move F).
 */
static void fundamental_vgg(void **state)
{
    static const int pairs[5][2] = {{0, 1}, {0, 3}, {2, 3}, {2, 5}, {4, 5}};
    static double x1[3 * 1200], x2[3 * 1200], x3[3 * 1200];
    int p;
    (void)state;
    for (p = 0; p < 5; p++) {
        double F[9], Fall[9], Fgt[9], P1[12], P2[12], rms, rms_all;
        unsigned char mask[1200];
        char ra[64], rb[64];
        size_t n_in, n, cnt, tp;
        tu_rng r;
        n_in = vgg_pairs(pairs[p][0], pairs[p][1], pairs[p][1], x1, x2, x3, 600);
        snprintf(ra, sizeof ra, "vgg/model_house/3D/house.%03d.P", pairs[p][0]);
        snprintf(rb, sizeof rb, "vgg/model_house/3D/house.%03d.P", pairs[p][1]);
        read_P(ra, P1);
        read_P(rb, P2);
        assert_int_equal(po_fundamental_from_projections(P1, P2, Fgt), PO_OK);
        n_in = keep_consistent(Fgt, n_in, x1, x2, x3);
        assert_true(n_in >= 150);
        n = 2 * n_in;
        tu_seed(&r, 61);
        inject_outliers(&r, n_in, n, x1);
        inject_outliers(&r, n_in, n, x2);
        assert_int_equal(po_ransac_fundamental(n, x1, x2, NULL, F, mask, &cnt), PO_OK);
        assert_int_equal(po_fundamental_8pt(n_in, x1, x2, Fall), PO_OK);
        rms_all = tu_sampson_rms(Fall, n_in, x1, x2);
        rms = tu_sampson_rms(F, n_in, x1, x2);
        tp = count_true(mask, n_in);
        if (!((double)tp >= 0.95 * (double)n_in) || rms > 1.10 * rms_all || cnt - tp > n_in / 50)
            fail_msg("VGG %d-%d: %zu of %zu true marked (%zu in all), Sampson RMS %.3f vs %.3f",
                     pairs[p][0], pairs[p][1], tp, n_in, cnt, rms, rms_all);
    }
}

/*
 * The built-in F gives the models it gave before its SSE2 Sampson pass went through the
 * public residuals hook (po_robust_model.residuals; the engine used a private batch entry
 * before): on two VGG pairs with 50% injected outliers, the F, the inlier count and the
 * statistics of po_ransac_fundamental, and the F of po_refine_fundamental from it (IRLS,
 * which now takes the hook too), as the library of the previous interface gave them.
 * Pinned to 1e-9 relative (the LAPACK and the built-in kernels' builds agree to that).
 */
static void fundamental_batch_hook_same_models(void **state)
{
    static const int pairs[2][2] = {{0, 1}, {2, 5}};
    static const double pinned[2][2][9] = {
        {{2.0104237559209185e-08, 7.3379961482723018e-05, -0.00094529509831296451,
          3.2153242010125456e-05, -1.8225288947211655e-06, 0.38304717184569709,
          -0.00050493779690050588, -0.42338649151622254, 0.82098574163978222},
         {-3.5516354997896354e-07, 7.6396562610948665e-05, -0.0023421644648598879,
          2.9453301447175714e-05, -1.9223954721382431e-06, 0.38425993606038478,
          0.001039270409899082, -0.4246555866897963, 0.81975933157658865}},
        {{5.9772546723115144e-06, -0.00015094457437428159, 0.0065674150193572867,
          -9.1010975607473156e-05, 6.640575900570075e-06, -0.32151210250376339,
          -0.010958831004701778, 0.41014161065969446, 0.85337598342405219},
         {5.9772546723115144e-06, -0.00015094457437428159, 0.0065674150193572867,
          -9.1010975607473156e-05, 6.640575900570075e-06, -0.32151210250376339,
          -0.010958831004701778, 0.41014161065969446, 0.85337598342405219}}};
    static const size_t pinned_in[2] = {299, 173};
    static double x1[3 * 1200], x2[3 * 1200], x3[3 * 1200];
    int p;
    (void)state;
    for (p = 0; p < 2; p++) {
        double F[9], Fr[9], Fgt[9], P1[12], P2[12], big = 0.0;
        char ra[64], rb[64];
        size_t n_in, n, cnt, i;
        po_robust_options opt;
        po_robust_info info;
        tu_rng r;
        n_in = vgg_pairs(pairs[p][0], pairs[p][1], pairs[p][1], x1, x2, x3, 600);
        snprintf(ra, sizeof ra, "vgg/model_house/3D/house.%03d.P", pairs[p][0]);
        snprintf(rb, sizeof rb, "vgg/model_house/3D/house.%03d.P", pairs[p][1]);
        read_P(ra, P1);
        read_P(rb, P2);
        assert_int_equal(po_fundamental_from_projections(P1, P2, Fgt), PO_OK);
        n_in = keep_consistent(Fgt, n_in, x1, x2, x3);
        n = 2 * n_in;
        tu_seed(&r, 61);
        inject_outliers(&r, n_in, n, x1);
        inject_outliers(&r, n_in, n, x2);
        po_robust_options_init(&opt);
        info.size = sizeof info;
        opt.info = &info;
        assert_int_equal(po_ransac_fundamental(n, x1, x2, &opt, F, NULL, &cnt), PO_OK);
        memcpy(Fr, pinned[p][1], sizeof Fr);
#ifndef PORIENT_NO_MALLOC /* po_refine_* allocate (they say PO_EUNSUPPORTED without) */
        memcpy(Fr, F, sizeof F);
        assert_int_equal(po_refine_fundamental(n, x1, x2, PO_MEST_TUKEY, 2.0, 5, Fr), PO_OK);
#endif
        for (i = 0; i < 9; i++)
            big = fmax(big, fabs(pinned[p][0][i]));
        for (i = 0; i < 9; i++) {
            assert_near(F[i], pinned[p][0][i], 1e-9 * big);
            assert_near(Fr[i], pinned[p][1][i], 1e-9 * big);
        }
        assert_int_equal(cnt, pinned_in[p]);
        assert_int_equal(info.n_inliers, cnt);
    }
}

/* ---- E, P, T on the same scenes ---- */

static void invK(const double K[9], double Ki[9])
{
    /* K upper triangular: back substitution */
    memset(Ki, 0, 9 * sizeof(double));
    Ki[0] = 1 / K[0];
    Ki[4] = 1 / K[4];
    Ki[8] = 1;
    Ki[1] = -K[1] / (K[0] * K[4]);
    Ki[5] = -K[5] / K[4];
    Ki[2] = -(Ki[0] * K[2] + Ki[1] * K[5]);
}

/* F = K⁻ᵀ E K⁻¹ */
static void f_of_e(const double Ki[9], const double E[9], double F[9])
{
    double A[9];
    int i, j, k;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++) {
            A[3 * i + j] = 0;
            for (k = 0; k < 3; k++)
                A[3 * i + j] += E[3 * i + k] * Ki[3 * k + j];
        }
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++) {
            F[3 * i + j] = 0;
            for (k = 0; k < 3; k++)
                F[3 * i + j] += Ki[3 * k + i] * A[3 * k + j];
        }
}

static const double levels[] = {0.0, 0.3, 0.6, 0.8};

static void essential_outlier_levels(void **state)
{
    static scene s;
    static double y1[3 * 1200], y2[3 * 1200];
    size_t k, n = 400;
    (void)state;
    for (k = 0; k < 4; k++) {
        double E[9], Eall[9], F[9], Fall[9], Ft[9], Ki[9], r2[1200], q[1200], e, e_all;
        unsigned char mask[1200];
        size_t n_in = (size_t)((1.0 - levels[k]) * (double)n + 0.5), cnt;
        po_robust_options opt;
        tu_rng r;
        tu_seed(&r, 300 + k);
        make_scene(&r, &s, n, n_in, 0, 0.5);
        invK(s.K, Ki);
        po_robust_options_init(&opt);
        if (levels[k] > 0.65) {
            make_quality(&r, n, n_in, q);
            opt.quality = q;
        }
        assert_int_equal(po_ransac_essential(n, s.x[0], s.x[1], s.K, s.K, &opt, E, mask, &cnt),
                         PO_OK);
        assert_near(norm9(E), sqrt(2.0), 1e-9);
        assert_int_equal(po_fundamental_from_projections(s.P[0], s.P[1], Ft), PO_OK);
        sampson_r2(Ft, n, s.x[0], s.x[1], r2);
        check_marks(mask, n, n_in, r2, 1.0, 0.93, levels[k] > 0.65 ? 0.96 : 0.99);
        /* accuracy against the same estimator on exactly the true inliers (the linear
         * po_essential_8pt is no yardstick here: its F errs by 0.5–1 px on these scenes,
         * this refit by 0.07–0.15 px) */
        assert_int_equal(po_ransac_essential(n_in, s.x[0], s.x[1], s.K, s.K, NULL, Eall, NULL,
                                             NULL), PO_OK);
        f_of_e(Ki, E, F);
        f_of_e(Ki, Eall, Fall);
        /* at 80% (80 inliers, 320 outliers) four outliers lie within the bands of the true
         * geometry and pull E: measured 1.03 there */
        if (tu_sampson_rms(F, n_in, s.x[0], s.x[1]) >
            (levels[k] > 0.65 ? 1.04 : 1.02) * tu_sampson_rms(Fall, n_in, s.x[0], s.x[1]))
            fail_msg("E at %.0f%%: true-inlier Sampson RMS %.4f vs %.4f", 100 * levels[k],
                     tu_sampson_rms(F, n_in, s.x[0], s.x[1]),
                     tu_sampson_rms(Fall, n_in, s.x[0], s.x[1]));
        tu_project(s.P[0], n_in, s.X, 0, NULL, y1);
        tu_project(s.P[1], n_in, s.X, 0, NULL, y2);
        e = tu_sampson_rms(F, n_in, y1, y2);
        e_all = tu_sampson_rms(Fall, n_in, y1, y2);
        /* at 80% outliers the final Tukey step (c = 3t) takes in the outliers within 3 px:
         * measured 2.3 (0.15 px; 1.45 without the M-estimator) */
        if (e > (levels[k] > 0.65 ? 2.5 : 1.25) * e_all || e > 0.2)
            fail_msg("E at %.0f%%: error %.4f px vs all-inlier %.4f px", 100 * levels[k], e, e_all);
    }
}

/*
 * The precision bound (≥ 99% of the marks true inliers at 0–80% outliers) for F and
 * E on gross outliers: each outlier of make_scene redrawn in image 2 until its Sampson
 * distance to the TRUE geometry exceeds 4t. A uniform outlier within t of the true
 * epipolar line is an inlier of the true model, and one just beyond is marked by an
 * estimate that is off by its own error there: at 70–80% uniform outliers that is 2–4% of
 * the marks (fundamental_outlier_levels), a rate set by the geometry, not the estimator
 * (with a 2t margin, outliers at 2.0–3.0 px from the true geometry were still marked at
 * 70–80%: the Sampson distance of a point far from the model varies with F more than an
 * inlier's). Outliers that violate the geometry by more than 4t are not marked.
 */
static void make_gross(tu_rng *r, scene *s, const double Ft[9], double margin)
{
    double lo[2] = {1e300, 1e300}, hi[2] = {-1e300, -1e300};
    size_t i;
    int k;
    for (i = 0; i < s->n_in; i++)
        for (k = 0; k < 2; k++) {
            lo[k] = fmin(lo[k], s->x[1][3 * i + k]);
            hi[k] = fmax(hi[k], s->x[1][3 * i + k]);
        }
    for (i = s->n_in; i < s->n; i++) {
        double d = 0.0;
        while (po_sampson_distance(Ft, s->x[0] + 3 * i, s->x[1] + 3 * i, &d) == PO_OK &&
               d <= margin) {
            s->x[1][3 * i] = tu_uniform(r, lo[0], hi[0]);
            s->x[1][3 * i + 1] = tu_uniform(r, lo[1], hi[1]);
        }
    }
}

static void fundamental_essential_gross_outliers(void **state)
{
    static const double outl[] = {0.0, 0.3, 0.6, 0.7, 0.8};
    static scene s;
    size_t k, n = 500, wrong_max = 0;
    (void)state;
    for (k = 0; k < 5; k++) {
        double F[9], E[9], Ft[9], r2[1200], q[1200];
        unsigned char mask[1200];
        size_t n_in = (size_t)((1.0 - outl[k]) * (double)n + 0.5), v, i, wrong, tt, tp;
        po_robust_options opt;
        tu_rng r;
        tu_seed(&r, 1300 + k);
        make_scene(&r, &s, n, n_in, 0, 0.5);
        assert_int_equal(po_fundamental_from_projections(s.P[0], s.P[1], Ft), PO_OK);
        make_gross(&r, &s, Ft, 4.0);
        make_quality(&r, n, n_in, q);
        sampson_r2(Ft, n, s.x[0], s.x[1], r2);
        for (v = 0; v < 2; v++) { /* 0: F, 1: E */
            po_robust_options_init(&opt);
            if (outl[k] > 0.65) /* as in fundamental_outlier_levels */
                opt.quality = q;
            if (v == 0)
                assert_int_equal(po_ransac_fundamental(n, s.x[0], s.x[1], &opt, F, mask, NULL),
                                 PO_OK);
            else
                assert_int_equal(po_ransac_essential(n, s.x[0], s.x[1], s.K, s.K, &opt, E,
                                                     mask, NULL), PO_OK);
            /* recall: as many true inliers as the true geometry marks but 3% of n_in (this
             * seed's noise leaves only 93.1% of them within t at 30%; an estimate off by
             * δ ≈ 0.15 px moves the band's edge over the 1-D residuals' density 0.11/px at
             * 2σ: ±3%; measured −1.5% to +1.3%) */
            for (i = 0, tt = 0, tp = 0; i < n_in; i++) {
                tt += r2[i] <= 1.0;
                tp += mask[i] != 0;
            }
            if (tp + 3 * n_in / 100 < tt)
                fail_msg("%s at %.0f%% gross outliers: %zu true inliers marked, the true "
                         "geometry %zu", v ? "E" : "F", 100 * outl[k], tp, tt);
            check_marks(mask, n, n_in, r2, 1.0, 0.90, 0.99);
            for (i = n_in, wrong = 0; i < n; i++)
                wrong += mask[i] != 0;
            if (wrong > wrong_max)
                wrong_max = wrong;
        }
    }
    print_message("gross outliers, F and E at 0-80%%: at most %zu outliers marked\n", wrong_max);
    assert_int_equal(wrong_max, 0); /* measured: none at any level */
}

/*
 * Many-to-one matches (issue 12, §3): 60 true correspondences (σ = 0.5 px), 100 points of
 * one image all matched to ONE point of the other (the point of the true match 0, as a
 * matcher without a ratio test does on repeated texture) and 40 uniform outliers. An F whose
 * epipole is that point explains all 100 trivially (x1ᵀ F q = 0 for F q = 0), more than the
 * 60 true matches; the estimators must return the geometry of the true ones: true-inlier
 * Sampson RMS (transfer RMS for T) below twice the all-inlier estimate's, and the epipoles
 * (for T: the transfers) away from the repeated point. `view` is the image of the repeated
 * point (0 or 1; 2 for the third view of T).
 */
static void make_many_to_one(tu_rng *r, scene *s, size_t view)
{
    size_t i;
    make_scene(r, s, 200, 60, 0, 0.5);
    for (i = 60; i < 160; i++)
        memcpy(s->x[view] + 3 * i, s->x[view], 3 * sizeof(double));
}

/* how many of the 100 repeated matches a mask marks */
static size_t many_to_one_marked(const unsigned char *mask)
{
    size_t i, k = 0;
    for (i = 60; i < 160; i++)
        k += mask[i] != 0;
    return k;
}

/* distance in pixels of the homogeneous point e from the Euclidean point of x (∞ for an
 * e at infinity) */
static double dist_h(const double e[3], const double x[3])
{
    double dx, dy;
    if (e[2] == 0.0)
        return HUGE_VAL;
    dx = e[0] / e[2] - x[0] / x[2];
    dy = e[1] / e[2] - x[1] / x[2];
    return sqrt(dx * dx + dy * dy);
}

/* kind 0: F, 1: E; returns the number of scenes (of 10) with a wrong result */
static size_t many_to_one_two_views(int kind, size_t view)
{
    static scene s;
    size_t seed, wrong = 0;
    for (seed = 0; seed < 10; seed++) {
        double F[9], Fall[9], E[9], Ki[9], e[2][3], rms, rms_all, de, q[200];
        unsigned char mask[200];
        size_t marked, cnt, i, k = 0;
        po_robust_options opt;
        po_robust_info info;
        tu_rng r;
        tu_seed(&r, 1700 + 10 * view + seed);
        make_many_to_one(&r, &s, view);
        po_robust_options_init(&opt);
        if (seed % 2) { /* PROSAC on half of the scenes: the qualities of the kept matches */
            make_quality(&r, 200, 60, q);
            opt.quality = q;
        }
        info.size = sizeof info;
        opt.info = &info;
        if (kind == 0) {
            assert_int_equal(po_ransac_fundamental(200, s.x[0], s.x[1], &opt, F, mask, &cnt),
                             PO_OK);
            assert_int_equal(po_fundamental_8pt(60, s.x[0], s.x[1], Fall), PO_OK);
        } else {
            invK(s.K, Ki);
            assert_int_equal(po_ransac_essential(200, s.x[0], s.x[1], s.K, s.K, &opt, E, mask,
                                                 &cnt), PO_OK);
            f_of_e(Ki, E, F);
            assert_int_equal(po_ransac_essential(60, s.x[0], s.x[1], s.K, s.K, NULL, E, NULL,
                                                 NULL), PO_OK);
            f_of_e(Ki, E, Fall);
        }
        for (i = 0; i < 200; i++) /* the marks over all matches, the statistics with them */
            k += mask[i] != 0;
        assert_int_equal(k, cnt);
        assert_int_equal(info.n_inliers, cnt);
        rms = tu_sampson_rms(F, 60, s.x[0], s.x[1]);
        rms_all = tu_sampson_rms(Fall, 60, s.x[0], s.x[1]);
        assert_int_equal(po_epipoles_from_fundamental(F, e[0], e[1]), PO_OK);
        de = dist_h(e[view], s.x[view]);
        marked = many_to_one_marked(mask);
        if (!(rms < 2.0 * rms_all) || !(de > 50.0) || marked >= 10) {
            print_message("%s, repeated point in image %zu, scene %zu: true-inlier Sampson "
                          "RMS %.3f px (all-inlier %.3f), epipole %.1f px from it, %zu of the "
                          "repeated matches marked\n",
                          kind ? "E" : "F", view + 1, seed, rms, rms_all, de, marked);
            wrong++;
        }
    }
    return wrong;
}

/* object point 1 moved next to object point 0, so that its image in `view` lies `dist`
 * pixels from point 0's there; all views reprojected (exact) */
static void place_near(scene *s, size_t view, double dist)
{
    double dir[3] = {0.3, -0.5, 0.8}, step = 0.01;
    size_t v, it, i;
    for (it = 0; it < 8; it++) { /* secant on the (nearly linear) image distance */
        double d;
        for (i = 0; i < 3; i++)
            s->X[4 + i] = s->X[i] + step * dir[i];
        s->X[7] = 1.0;
        for (v = 0; v < 3; v++)
            tu_project(s->P[v], 2, s->X, 0.0, NULL, s->x[v]);
        d = dist_h(s->x[view] + 3, s->x[view]);
        step *= dist / d;
    }
}

/*
 * The sample check itself: a scene of exactly one minimal sample (7 matches for F and T, 5
 * for E, 6 for P) of exact correspondences, two of them distinct points whose images lie
 * 0.5 t apart in one image: the robust estimators must skip that sample (PO_EDEGENERATE, no
 * hypothesis scored); 3 t apart, it is taken. Why a repeated point is degenerate for F: one
 * root of po_fundamental_7pt has its epipole in image 2 on the shared point (F x2 = 0).
 */
static void repeated_point_samples(void **state)
{
    static scene s;
    double F[27], E[9], T[27], P[12], e2[3];
    int nsol, k, best = 0;
    size_t v, view;
    const double dist[2] = {0.5, 3.0};
    po_robust_options opt;
    po_robust_info info;
    tu_rng r;
    (void)state;
    tu_seed(&r, 1900);
    make_scene(&r, &s, 7, 7, 0, 0.0);
    memcpy(s.x[1] + 3, s.x[1], 3 * sizeof(double)); /* match 1 → the point of match 0 */
    assert_int_equal(po_fundamental_7pt(s.x[0], s.x[1], F, &nsol), PO_OK);
    for (k = 0; k < nsol; k++) {
        assert_int_equal(po_epipoles_from_fundamental(F + 9 * k, NULL, e2), PO_OK);
        best += dist_h(e2, s.x[1]) < 1e-6;
    }
    assert_int_equal(best, 1);
    for (v = 0; v < 2; v++) { /* 0: within t (rejected), 1: 3 t apart (taken) */
        po_status want = v ? PO_OK : PO_EDEGENERATE;
        for (k = 0; k < 4; k++) /* F, E, T, P */
            for (view = 0; view < (k == 2 ? 3u : k == 3 ? 1u : 2u); view++) {
                size_t m = k == 1 ? 5 : k == 3 ? 6 : 7;
                tu_seed(&r, 1901 + 10 * (size_t)k + view);
                make_scene(&r, &s, m, m, 0, 0.0);
                place_near(&s, view, dist[v]);
                po_robust_options_init(&opt);
                info.size = sizeof info;
                opt.info = &info;
                if (k == 0)
                    assert_int_equal(po_ransac_fundamental(m, s.x[0], s.x[1], &opt, F, NULL,
                                                           NULL), want);
                else if (k == 1)
                    assert_int_equal(po_ransac_essential(m, s.x[0], s.x[1], s.K, s.K, &opt, E,
                                                         NULL, NULL), want);
                else if (k == 2)
                    assert_int_equal(po_ransac_trifocal(m, s.x[0], s.x[1], s.x[2], &opt, T,
                                                        NULL, NULL), want);
                else
                    assert_int_equal(po_ransac_dlt(m, s.x[0], s.X, &opt, P, NULL, NULL), want);
                if (!v)
                    assert_int_equal(info.models, 0);
            }
    }
    /* P: a repeated object point (homogeneous scale 2; its image point another's) */
    tu_seed(&r, 1950);
    make_scene(&r, &s, 6, 6, 0, 0.0);
    for (k = 0; k < 4; k++)
        s.X[4 + k] = 2.0 * s.X[k];
    po_robust_options_init(&opt);
    info.size = sizeof info;
    opt.info = &info;
    assert_int_equal(po_ransac_dlt(6, s.x[0], s.X, &opt, P, NULL, NULL), PO_EDEGENERATE);
    assert_int_equal(info.models, 0);
    opt.degeneracy = 0; /* without the degeneracy tests the sample is taken */
    opt.max_iterations = 1000; /* its model is never confirmed: a run to the cap, kept short */
    assert_int_equal(po_ransac_dlt(6, s.x[0], s.X, &opt, P, NULL, NULL), PO_OK);
    assert_int_not_equal(info.models, 0);
}

static void many_to_one_fundamental_essential(void **state)
{
    size_t kind, view, wrong[2][2];
    (void)state;
    for (kind = 0; kind < 2; kind++)
        for (view = 0; view < 2; view++)
            wrong[kind][view] = many_to_one_two_views((int)kind, view);
    print_message("many-to-one, wrong of 10 scenes: F %zu, %zu; E %zu, %zu (repeated point in "
                  "image 1, 2)\n", wrong[0][0], wrong[0][1], wrong[1][0], wrong[1][1]);
    for (kind = 0; kind < 2; kind++)
        for (view = 0; view < 2; view++)
            assert_int_equal(wrong[kind][view], 0);
}

static void essential_bad_input(void **state)
{
    static scene s;
    double E[9], K0[9] = {0};
    size_t cnt;
    tu_rng r;
    (void)state;
    tu_seed(&r, 310);
    make_scene(&r, &s, 60, 40, 0, 0.5);
    assert_int_equal(po_ransac_essential(4, s.x[0], s.x[1], s.K, s.K, NULL, E, NULL, &cnt),
                     PO_ETOOFEW);
    assert_int_equal(po_ransac_essential(60, s.x[0], s.x[1], NULL, s.K, NULL, E, NULL, &cnt),
                     PO_EINVAL);
    assert_int_equal(po_ransac_essential(60, s.x[0], s.x[1], s.K, K0, NULL, E, NULL, &cnt),
                     PO_EDEGENERATE);
    s.x[0][4] = NAN;
    assert_int_equal(po_ransac_essential(60, s.x[0], s.x[1], s.K, s.K, NULL, E, NULL, &cnt),
                     PO_ENONFINITE);
}

static double reproj_r2(const double P[12], const double *X, const double *x)
{
    double y[3];
    int i;
    for (i = 0; i < 3; i++)
        y[i] = P[4 * i] * X[0] + P[4 * i + 1] * X[1] + P[4 * i + 2] * X[2] + P[4 * i + 3] * X[3];
    return (y[0] / y[2] - x[0]) * (y[0] / y[2] - x[0]) + (y[1] / y[2] - x[1]) * (y[1] / y[2] - x[1]);
}

static void dlt_outlier_levels(void **state)
{
    static scene s;
    static double y[3 * 1200];
    size_t k, n = 400;
    (void)state;
    for (k = 0; k < 4; k++) {
        double P[12], Pall[12], r2[1200], q[1200], e, e_all;
        unsigned char mask[1200];
        size_t n_in = (size_t)((1.0 - levels[k]) * (double)n + 0.5), cnt, i;
        po_robust_options opt;
        tu_rng r;
        tu_seed(&r, 400 + k);
        make_scene(&r, &s, n, n_in, 0, 0.5);
        /* outliers: wrong image points for the object points */
        po_robust_options_init(&opt);
        if (levels[k] > 0.65) {
            make_quality(&r, n, n_in, q);
            opt.quality = q;
        }
        assert_int_equal(po_ransac_dlt(n, s.x[0], s.X, &opt, P, mask, &cnt), PO_OK);
        for (i = 0; i < n; i++)
            r2[i] = reproj_r2(s.P[0], s.X + 4 * i, s.x[0] + 3 * i);
        check_marks(mask, n, n_in, r2, 1.0, 0.84, 0.99);
        assert_int_equal(po_dlt(n_in, s.x[0], s.X, Pall), PO_OK);
        if (tu_reproj_rms(P, n_in, s.X, s.x[0]) > 1.02 * tu_reproj_rms(Pall, n_in, s.X, s.x[0]))
            fail_msg("P at %.0f%%: true-inlier reprojection RMS %.4f vs %.4f", 100 * levels[k],
                     tu_reproj_rms(P, n_in, s.X, s.x[0]), tu_reproj_rms(Pall, n_in, s.X, s.x[0]));
        tu_project(s.P[0], n_in, s.X, 0, NULL, y);
        e = tu_reproj_rms(P, n_in, s.X, y);
        e_all = tu_reproj_rms(Pall, n_in, s.X, y);
        if (e > 1.25 * e_all)
            fail_msg("P at %.0f%%: error %.4f px vs all-inlier %.4f px", 100 * levels[k], e, e_all);
    }
}

static void dlt_bad_input(void **state)
{
    static scene s;
    double P[12];
    size_t cnt, i;
    tu_rng r;
    (void)state;
    tu_seed(&r, 410);
    make_scene(&r, &s, 60, 60, 60, 0.5); /* coplanar object points: the DLT is degenerate */
    assert_int_equal(po_ransac_dlt(60, s.x[0], s.X, NULL, P, NULL, &cnt), PO_EDEGENERATE);
    assert_int_equal(po_ransac_dlt(5, s.x[0], s.X, NULL, P, NULL, &cnt), PO_ETOOFEW);
    assert_int_equal(po_ransac_dlt(60, s.x[0], NULL, NULL, P, NULL, &cnt), PO_EINVAL);
    s.X[9] = INFINITY;
    assert_int_equal(po_ransac_dlt(60, s.x[0], s.X, NULL, P, NULL, &cnt), PO_ENONFINITE);
    for (i = 0; i < 60; i++) { /* duplicates */
        memcpy(s.X + 4 * i, s.X, 4 * sizeof(double));
        memcpy(s.x[0] + 3 * i, s.x[0], 3 * sizeof(double));
    }
    assert_int_equal(po_ransac_dlt(60, s.x[0], s.X, NULL, P, NULL, &cnt), PO_EDEGENERATE);
}

static double transfer_rms(const double T[27], size_t n, const double *x1, const double *x2,
                           const double *x3)
{
    double s = 0, y[3];
    size_t i;
    for (i = 0; i < n; i++) {
        assert_int_equal(po_trifocal_transfer(T, x1 + 3 * i, x2 + 3 * i, y), PO_OK);
        s += (y[0] / y[2] - x3[3 * i]) * (y[0] / y[2] - x3[3 * i]) +
             (y[1] / y[2] - x3[3 * i + 1]) * (y[1] / y[2] - x3[3 * i + 1]);
    }
    return sqrt(s / (double)n);
}

/* the trifocal tensor: transfer error with noise in three images (σ = 0.5 px each) is about
 * 1 px RMS, so the threshold is 2 px here (t = 1 px would keep under half the inliers) */
static void trifocal_outlier_levels(void **state)
{
    static scene s;
    static double y1[3 * 1200], y2[3 * 1200], y3[3 * 1200];
    size_t k, n = 400;
    (void)state;
    for (k = 0; k < 4; k++) {
        double T[27], Tall[27], Tt[27], r2[1200], q[1200], e, e_all, y[3];
        unsigned char mask[1200];
        size_t n_in = (size_t)((1.0 - levels[k]) * (double)n + 0.5), cnt, i;
        po_robust_options opt;
        tu_rng r;
        tu_seed(&r, 500 + k);
        make_scene(&r, &s, n, n_in, 0, 0.5);
        assert_int_equal(po_trifocal_from_projections(s.P[0], s.P[1], s.P[2], Tt), PO_OK);
        po_robust_options_init(&opt);
        opt.threshold = 2.0;
        if (levels[k] > 0.65) {
            make_quality(&r, n, n_in, q);
            opt.quality = q;
        }
        assert_int_equal(po_ransac_trifocal(n, s.x[0], s.x[1], s.x[2], &opt, T, mask, &cnt),
                         PO_OK);
        for (i = 0; i < n; i++) {
            r2[i] = HUGE_VAL;
            if (po_trifocal_transfer(Tt, s.x[0] + 3 * i, s.x[1] + 3 * i, y) == PO_OK)
                r2[i] = (y[0] / y[2] - s.x[2][3 * i]) * (y[0] / y[2] - s.x[2][3 * i]) +
                        (y[1] / y[2] - s.x[2][3 * i + 1]) * (y[1] / y[2] - s.x[2][3 * i + 1]);
        }
        check_marks(mask, n, n_in, r2, 2.0, 0.84, 0.99);
        assert_int_equal(po_trifocal_linear(n_in, s.x[0], s.x[1], s.x[2], 0, NULL, NULL, NULL,
                                            Tall), PO_OK);
        if (transfer_rms(T, n_in, s.x[0], s.x[1], s.x[2]) >
            1.02 * transfer_rms(Tall, n_in, s.x[0], s.x[1], s.x[2]))
            fail_msg("T at %.0f%%: true-inlier transfer RMS %.4f vs %.4f", 100 * levels[k],
                     transfer_rms(T, n_in, s.x[0], s.x[1], s.x[2]),
                     transfer_rms(Tall, n_in, s.x[0], s.x[1], s.x[2]));
        tu_project(s.P[0], n_in, s.X, 0, NULL, y1);
        tu_project(s.P[1], n_in, s.X, 0, NULL, y2);
        tu_project(s.P[2], n_in, s.X, 0, NULL, y3);
        e = transfer_rms(T, n_in, y1, y2, y3);
        e_all = transfer_rms(Tall, n_in, y1, y2, y3);
        if (e > 1.25 * e_all)
            fail_msg("T at %.0f%%: error %.4f px vs all-inlier %.4f px", 100 * levels[k], e, e_all);
    }
}

static void trifocal_bad_input(void **state)
{
    static scene s;
    double T[27];
    size_t cnt, i;
    tu_rng r;
    (void)state;
    tu_seed(&r, 510);
    make_scene(&r, &s, 60, 40, 0, 0.5);
    assert_int_equal(po_ransac_trifocal(6, s.x[0], s.x[1], s.x[2], NULL, T, NULL, &cnt),
                     PO_ETOOFEW);
    assert_int_equal(po_ransac_trifocal(60, s.x[0], NULL, s.x[2], NULL, T, NULL, &cnt),
                     PO_EINVAL);
    for (i = 0; i < 60; i++) {
        memcpy(s.x[0] + 3 * i, s.x[0], 3 * sizeof(double));
        memcpy(s.x[1] + 3 * i, s.x[1], 3 * sizeof(double));
        memcpy(s.x[2] + 3 * i, s.x[2], 3 * sizeof(double));
    }
    assert_int_equal(po_ransac_trifocal(60, s.x[0], s.x[1], s.x[2], NULL, T, NULL, &cnt),
                     PO_EDEGENERATE);
    s.x[2][0] = NAN;
    assert_int_equal(po_ransac_trifocal(60, s.x[0], s.x[1], s.x[2], NULL, T, NULL, &cnt),
                     PO_ENONFINITE);
}

/* the M-estimators of the built-in models: from a start contaminated by outliers (least
 * squares over the inliers and 4 outliers: F off by 10 px), Cauchy IRLS (c = 1 px) over all
 * 400 points comes back to the accuracy of the estimate from the true inliers alone (Tukey
 * with c = 3 px does not from there: its weights vanish beyond c, a start that far off
 * needs the non-redescending Cauchy or a small c) */
/*
 * Many-to-one triplets and DLT correspondences (see make_many_to_one): for T the repeated
 * point in view 1, 2 or 3 (a tensor that transfers every pair to the repeated point of view
 * 3 explains its 100 triplets), for P 100 object points matched to one image point (a rank-1
 * P = q aᵀ projects them all there) or one object point matched to 100 image points. The
 * true-inlier transfer (reprojection) RMS below twice the all-inlier linear estimate's,
 * fewer than 10 of the 100 repeated matches marked.
 */
static void many_to_one_trifocal_dlt(void **state)
{
    static scene s;
    size_t view, seed, wrong[5] = {0, 0, 0, 0, 0};
    (void)state;
    for (view = 0; view < 5; view++)
        for (seed = 0; seed < 10; seed++) {
            double T[27], Tall[27], P[12], Pall[12], rms, rms_all, y[3];
            unsigned char mask[200];
            size_t i, marked;
            po_robust_options opt;
            tu_rng r;
            tu_seed(&r, 1800 + 10 * view + seed);
            po_robust_options_init(&opt);
            if (view < 3) {
                make_many_to_one(&r, &s, view);
                opt.threshold = 2.0; /* as trifocal_outlier_levels */
                assert_int_equal(po_ransac_trifocal(200, s.x[0], s.x[1], s.x[2], &opt, T, mask,
                                                    NULL), PO_OK);
                assert_int_equal(po_trifocal_linear(60, s.x[0], s.x[1], s.x[2], 0, NULL, NULL,
                                                    NULL, Tall), PO_OK);
                rms = HUGE_VAL; /* a tensor that fails to transfer a true inlier is wrong */
                for (i = 0; i < 60; i++)
                    if (po_trifocal_transfer(T, s.x[0] + 3 * i, s.x[1] + 3 * i, y) != PO_OK)
                        break;
                if (i == 60)
                    rms = transfer_rms(T, 60, s.x[0], s.x[1], s.x[2]);
                rms_all = transfer_rms(Tall, 60, s.x[0], s.x[1], s.x[2]);
            } else { /* 3: many object points to one image point; 4: the mirror */
                make_scene(&r, &s, 200, 60, 0, 0.5);
                for (i = 60; i < 160; i++) {
                    if (view == 3)
                        memcpy(s.x[0] + 3 * i, s.x[0], 3 * sizeof(double));
                    else
                        memcpy(s.X + 4 * i, s.X, 4 * sizeof(double));
                }
                assert_int_equal(po_ransac_dlt(200, s.x[0], s.X, &opt, P, mask, NULL), PO_OK);
                assert_int_equal(po_dlt(60, s.x[0], s.X, Pall), PO_OK);
                rms = tu_reproj_rms(P, 60, s.X, s.x[0]);
                rms_all = tu_reproj_rms(Pall, 60, s.X, s.x[0]);
            }
            marked = many_to_one_marked(mask);
            if (!(rms < 2.0 * rms_all) || marked >= 10) {
                print_message("%s, case %zu, scene %zu: true-inlier RMS %.3f px (all-inlier "
                              "%.3f), %zu of the repeated matches marked\n",
                              view < 3 ? "T" : "P", view, seed, rms, rms_all, marked);
                wrong[view]++;
            }
        }
    print_message("many-to-one, wrong of 10 scenes: T %zu, %zu, %zu (repeated point in view "
                  "1, 2, 3); P %zu, %zu (one image point, one object point)\n", wrong[0],
                  wrong[1], wrong[2], wrong[3], wrong[4]);
    for (view = 0; view < 5; view++)
        assert_int_equal(wrong[view], 0);
}

static void refine_builtin_models(void **state)
{
    static scene s;
    double F[9], Fall[9], P[12], Pall[12], T[27], Tall[27], E[9], Eall[9], Ki[9], FE[9],
        FEall[9];
    size_t n = 400, n_in = 280, m = 284;
    tu_rng r;
    (void)state;
    tu_seed(&r, 600);
    make_scene(&r, &s, n, n_in, 0, 0.5);
#ifdef PORIENT_NO_MALLOC
    /* without an allocator the workspace-less conveniences refuse, outputs untouched */
    assert_int_equal(po_fundamental_8pt(m, s.x[0], s.x[1], F), PO_OK);
    memcpy(Fall, F, sizeof F);
    assert_int_equal(po_refine_fundamental(n, s.x[0], s.x[1], PO_MEST_CAUCHY, 1.0, 30, F),
                     PO_EUNSUPPORTED);
    assert_int_equal(po_refine_dlt(n, s.x[0], s.X, PO_MEST_CAUCHY, 1.0, 30, P), PO_EUNSUPPORTED);
    assert_int_equal(po_refine_trifocal(n, s.x[0], s.x[1], s.x[2], PO_MEST_CAUCHY, 2.0, 30, T),
                     PO_EUNSUPPORTED);
    assert_int_equal(po_refine_essential(n, s.x[0], s.x[1], s.K, s.K, PO_MEST_CAUCHY, 1.0, 30,
                                         E), PO_EUNSUPPORTED);
    assert_memory_equal(Fall, F, sizeof F);
    (void)Pall; (void)Tall; (void)Eall; (void)Ki; (void)FE; (void)FEall;
    skip();
#endif
    /* F */
    assert_int_equal(po_fundamental_8pt(m, s.x[0], s.x[1], F), PO_OK);
    assert_int_equal(po_fundamental_8pt(n_in, s.x[0], s.x[1], Fall), PO_OK);
    assert_true(tu_sampson_rms(F, n_in, s.x[0], s.x[1]) > 1.5 * tu_sampson_rms(Fall, n_in, s.x[0], s.x[1]));
    assert_int_equal(po_refine_fundamental(n, s.x[0], s.x[1], PO_MEST_CAUCHY, 1.0, 30, F), PO_OK);
    assert_true(tu_sampson_rms(F, n_in, s.x[0], s.x[1]) <= 1.02 * tu_sampson_rms(Fall, n_in, s.x[0], s.x[1]));
    /* P */
    assert_int_equal(po_dlt(m, s.x[0], s.X, P), PO_OK);
    assert_int_equal(po_dlt(n_in, s.x[0], s.X, Pall), PO_OK);
    assert_true(tu_reproj_rms(P, n_in, s.X, s.x[0]) > 1.5 * tu_reproj_rms(Pall, n_in, s.X, s.x[0]));
    assert_int_equal(po_refine_dlt(n, s.x[0], s.X, PO_MEST_CAUCHY, 1.0, 30, P), PO_OK);
    assert_true(tu_reproj_rms(P, n_in, s.X, s.x[0]) <= 1.02 * tu_reproj_rms(Pall, n_in, s.X, s.x[0]));
    /* T (its refit takes the triplets of weight ≥ 0.5: iterated least squares, which needs
     * a start near the solution: the robust estimate without M-estimation here) */
    {
        po_robust_options opt;
        po_robust_options_init(&opt);
        opt.mestimator = PO_MEST_NONE;
        opt.threshold = 2.0;
        assert_int_equal(po_ransac_trifocal(n, s.x[0], s.x[1], s.x[2], &opt, T, NULL, NULL),
                         PO_OK);
    }
    assert_int_equal(po_trifocal_linear(n_in, s.x[0], s.x[1], s.x[2], 0, NULL, NULL, NULL, Tall),
                     PO_OK);
    assert_int_equal(po_refine_trifocal(n, s.x[0], s.x[1], s.x[2], PO_MEST_CAUCHY, 2.0, 30, T),
                     PO_OK);
    assert_true(transfer_rms(T, n_in, s.x[0], s.x[1], s.x[2]) <=
                1.05 * transfer_rms(Tall, n_in, s.x[0], s.x[1], s.x[2]));
    /* E: from the robust estimate without M-estimation, compared with the robust E of the
     * true inliers alone */
    {
        po_robust_options opt;
        po_robust_options_init(&opt);
        opt.mestimator = PO_MEST_NONE;
        invK(s.K, Ki);
        assert_int_equal(po_ransac_essential(n, s.x[0], s.x[1], s.K, s.K, &opt, E, NULL, NULL),
                         PO_OK);
        assert_int_equal(po_ransac_essential(n_in, s.x[0], s.x[1], s.K, s.K, NULL, Eall, NULL,
                                             NULL), PO_OK);
        assert_int_equal(po_refine_essential(n, s.x[0], s.x[1], s.K, s.K, PO_MEST_CAUCHY, 1.0,
                                             10, E), PO_OK);
        f_of_e(Ki, E, FE);
        f_of_e(Ki, Eall, FEall);
        assert_true(tu_sampson_rms(FE, n_in, s.x[0], s.x[1]) <=
                    1.02 * tu_sampson_rms(FEall, n_in, s.x[0], s.x[1]));
    }
    /* bad input: outputs untouched */
    memcpy(Fall, F, sizeof F);
    assert_int_equal(po_refine_fundamental(n, s.x[0], s.x[1], 9, 3.0, 20, F), PO_EINVAL);
    assert_int_equal(po_refine_fundamental(n, s.x[0], s.x[1], PO_MEST_HUBER, 0.0, 20, F),
                     PO_EINVAL);
    assert_int_equal(po_refine_fundamental(n, s.x[0], s.x[1], PO_MEST_HUBER, 1.0, 0, F),
                     PO_EINVAL);
    assert_int_equal(po_refine_fundamental(7, s.x[0], s.x[1], PO_MEST_HUBER, 1.0, 5, F),
                     PO_ETOOFEW);
    assert_int_equal(po_refine_dlt(n, s.x[0], NULL, PO_MEST_HUBER, 1.0, 5, P), PO_EINVAL);
    assert_int_equal(po_refine_trifocal(6, s.x[0], s.x[1], s.x[2], PO_MEST_HUBER, 1.0, 5, T),
                     PO_ETOOFEW);
    assert_int_equal(po_refine_essential(n, s.x[0], s.x[1], s.K, NULL, PO_MEST_HUBER, 1.0, 5, E),
                     PO_EINVAL);
    F[3] = NAN;
    assert_int_equal(po_refine_fundamental(n, s.x[0], s.x[1], PO_MEST_HUBER, 1.0, 5, F),
                     PO_ENONFINITE);
    assert_true(isnan(F[3]));
    F[3] = Fall[3];
    assert_memory_equal(F, Fall, sizeof F);
}

/* ---- refits with one observation far from the others (issue 12 §2) ---- */

/* The DLT reference: RMS conditioning (√2, √3), the rows (−X̃ᵀ, 0ᵀ, ũ X̃ᵀ), (0ᵀ, −X̃ᵀ, ṽ X̃ᵀ)
 * solved by the SVD of A itself (tu_svd), P = T⁻¹ P̃ S. */
static void svd_dlt(size_t n, const double *x, const double *X, double P[12])
{
    double c2[2] = {0, 0}, c3[3] = {0, 0, 0}, s2 = 0, s3 = 0, A[2 * 16 * 12], sv[12], Vt[144];
    size_t i;
    int k;
    assert_true(n <= 16);
    for (i = 0; i < n; i++) {
        for (k = 0; k < 2; k++)
            c2[k] += x[3 * i + k] / x[3 * i + 2] / (double)n;
        for (k = 0; k < 3; k++)
            c3[k] += X[4 * i + k] / X[4 * i + 3] / (double)n;
    }
    for (i = 0; i < n; i++) {
        for (k = 0; k < 2; k++)
            s2 += pow(x[3 * i + k] / x[3 * i + 2] - c2[k], 2);
        for (k = 0; k < 3; k++)
            s3 += pow(X[4 * i + k] / X[4 * i + 3] - c3[k], 2);
    }
    s2 = sqrt(2.0 * (double)n / s2);
    s3 = sqrt(3.0 * (double)n / s3);
    for (i = 0; i < n; i++) {
        double u = s2 * (x[3 * i] / x[3 * i + 2] - c2[0]), v = s2 * (x[3 * i + 1] / x[3 * i + 2] - c2[1]);
        double Xc[4], *r1 = A + 24 * i, *r2 = r1 + 12;
        for (k = 0; k < 3; k++)
            Xc[k] = s3 * (X[4 * i + k] / X[4 * i + 3] - c3[k]);
        Xc[3] = 1.0;
        for (k = 0; k < 4; k++) {
            r1[k] = -Xc[k]; r1[4 + k] = 0;      r1[8 + k] = u * Xc[k];
            r2[k] = 0;      r2[4 + k] = -Xc[k]; r2[8 + k] = v * Xc[k];
        }
    }
    tu_svd(2 * n, 12, A, sv, Vt);
    for (k = 0; k < 4; k++) { /* T⁻¹ P̃ (T⁻¹ = [1/s 0 cx; 0 1/s cy; 0 0 1]), then · S */
        double p8 = Vt[132 + 8 + k];
        P[k] = Vt[132 + k] / s2 + c2[0] * p8;
        P[4 + k] = Vt[132 + 4 + k] / s2 + c2[1] * p8;
        P[8 + k] = p8;
    }
    for (i = 0; i < 3; i++) {
        double t = 0;
        for (k = 0; k < 3; k++) {
            t += P[4 * i + k] * c3[k];
            P[4 * i + k] *= s3;
        }
        P[4 * i + 3] -= s3 * t;
    }
}

/*
 * Exact data with one observation 10…10⁴ times farther out than the rest, the start a little
 * off: the refits of po_refine_fundamental (f_refit) and po_refine_dlt (p_refit) summed
 * normal equations, whose rank tests on λ rejected the far cases (the refit failed and the
 * start came back) and whose vectors were off by the square of the condition number. Now the
 * Sampson RMS (reprojection RMS) at most 10 times that of an SVD of the conditioned system
 * (plus 1e-11 px and 1e-15 of the largest coordinate: rounding).
 */
static void refine_far_point(void **state)
{
    static scene s;
    tu_rng r;
    int k, t, i;
    (void)state;
#ifdef PORIENT_NO_MALLOC
    skip(); /* po_refine_* need an allocator (PO_EUNSUPPORTED: refine_builtin_models) */
#endif
    tu_seed(&r, 620);
    for (k = 1; k <= 4; k++)
        for (t = 0; t < 4; t++) {
            double Ft[9], F[9], Fr[9], P[12], Pr[12], est, ref, eps_floor, far = pow(10.0, k);
            double a = tu_uniform(&r, 0, 6.283);
            make_scene(&r, &s, 16, 16, 0, 0.0);
            /* F: the last correspondence far out in image 1 */
            assert_int_equal(po_fundamental_from_projections(s.P[0], s.P[1], Ft), PO_OK);
            tu_far_correspondence(16, s.x[0], s.x[1], Ft, far, 1, a);
            for (i = 0; i < 9; i++)
                F[i] = Ft[i] * (1.0 + 1e-4 * tu_uniform(&r, -1, 1));
            assert_int_equal(po_refine_fundamental(16, s.x[0], s.x[1], PO_MEST_CAUCHY, 1.0, 5, F),
                             PO_OK);
            tu_svd_8pt(16, s.x[0], s.x[1], Fr);
            est = tu_sampson_rms(F, 16, s.x[0], s.x[1]);
            ref = tu_sampson_rms(Fr, 16, s.x[0], s.x[1]);
            eps_floor = 1e-11 + 1e-15 * fmax(tu_absmax(s.x[0], 48), tu_absmax(s.x[1], 48));
            if (getenv("PORIENT_TEST_VERBOSE") || !(est <= 10.0 * ref + eps_floor))
                print_message("far 1e%d in image 1, seed %d: F Sampson RMS %.3g, SVD %.3g\n",
                              k, t, est, ref);
            assert_true(est <= 10.0 * ref + eps_floor);
            /* P: the last object point far out along camera 1's image plane */
            for (i = 0; i < 3; i++)
                s.X[60 + i] = s.X0[0][i] + 12.0 * s.R[0][6 + i] +
                              far * (cos(a) * s.R[0][i] + sin(a) * s.R[0][3 + i]);
            tu_project(s.P[0], 16, s.X, 0, NULL, s.x[0]);
            for (i = 0; i < 12; i++)
                P[i] = s.P[0][i] * (1.0 + 1e-4 * tu_uniform(&r, -1, 1));
            assert_int_equal(po_refine_dlt(16, s.x[0], s.X, PO_MEST_CAUCHY, 1.0, 5, P), PO_OK);
            svd_dlt(16, s.x[0], s.X, Pr);
            est = tu_reproj_rms(P, 16, s.X, s.x[0]);
            ref = tu_reproj_rms(Pr, 16, s.X, s.x[0]);
            eps_floor = 1e-11 + 1e-15 * tu_absmax(s.x[0], 48);
            if (getenv("PORIENT_TEST_VERBOSE") || !(est <= 10.0 * ref + eps_floor))
                print_message("far 1e%d in image 1, seed %d: P reprojection RMS %.3g, SVD %.3g\n",
                              k, t, est, ref);
            assert_true(est <= 10.0 * ref + eps_floor);
        }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(line_outlier_levels),
        cmocka_unit_test(line_scorings_and_mestimators),
        cmocka_unit_test(line_prosac_and_reproducible),
        cmocka_unit_test(line_bounds_cancel_workspace),
        cmocka_unit_test(line_bad_input),
        cmocka_unit_test(false_consensus_unconfirmed),
        cmocka_unit_test(line_refine),
        cmocka_unit_test(line_batch_hook),
        cmocka_unit_test(line_old_model_size),
        cmocka_unit_test(fundamental_outlier_levels),
        cmocka_unit_test(fundamental_prosac_stops_early),
        cmocka_unit_test(fundamental_reproducible),
        cmocka_unit_test(fundamental_reproducible_long),
        cmocka_unit_test(fundamental_bound_follows_lo),
        cmocka_unit_test(fundamental_dominant_plane),
        cmocka_unit_test(fundamental_degenerate_input),
        cmocka_unit_test(fundamental_vgg),
        cmocka_unit_test(fundamental_batch_hook_same_models),
        cmocka_unit_test(essential_outlier_levels),
        cmocka_unit_test(fundamental_essential_gross_outliers),
        cmocka_unit_test(essential_bad_input),
        cmocka_unit_test(repeated_point_samples),
        cmocka_unit_test(many_to_one_fundamental_essential),
        cmocka_unit_test(dlt_outlier_levels),
        cmocka_unit_test(dlt_bad_input),
        cmocka_unit_test(trifocal_outlier_levels),
        cmocka_unit_test(trifocal_bad_input),
        cmocka_unit_test(many_to_one_trifocal_dlt),
        cmocka_unit_test(refine_builtin_models),
        cmocka_unit_test(refine_far_point),
    };
    return cmocka_run_group_tests_name("robust", tests, NULL, NULL);
}
