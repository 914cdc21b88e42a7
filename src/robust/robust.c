/*
 * The robust engine (EN §7, DE §1, DE §3.2): RANSAC / MSAC / LMedS over the
 * plug-in model interface of robust.h, with SPRT, PROSAC sampling and LO-RANSAC: one
 * algorithm, kept in one file because its parts share the engine's state and its inner
 * loops. Its pieces that stand alone: rng.c (the PRNG), options.c (options, the model
 * check, workspace sizes), mestimator.c (ρ, the IRLS weights, IRLS). The built-in models
 * (F, E, P, T) live in src/models/.
 */
#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include "internal.h"
#include "robust_internal.h"
#include "porient/robust.h"

#define LO_REPS 8          /* least inner RANSAC samples of the final local optimisation */
#define LO_FINAL_REPS 32   /* most inner samples per round of the final local optimisation */
#define LO_FINAL_ROUNDS 10 /* most rounds of the final local optimisation */
#define LO_FINAL_SHARE 16  /* its inner samples: at most one per this many samples drawn */
#define LO_POLISH 2        /* IRLS steps after each inner refit */
#define LO_ITER 10         /* most least-squares refits of the inliers per lo_iterate */
#define PROSAC_BETA 0.05   /* PROSAC: chance that a random match supports a wrong model */
#define PROSAC_PSI 0.05    /* PROSAC: admitted chance that the support is random */
#define PROSAC_EXACT 128   /* PROSAC: exact binomial tail up to this many points */
#define PROSAC_TN 10000    /* PROSAC: T_N under the automatic cap (the former default cap) */
#define CAP_EPS 0.2        /* the automatic cap: the bound at this inlier ratio, */
#define CAP_FACTOR 3.0     /* times this, */
#define CAP_MIN 10000.0    /* at least this (the former fixed default), */
#define CAP_MAX 1e7        /* at most this (models of large samples) */
#define CONFIRM_FRAC 0.25  /* a confirming model explains this share of the best's inliers */
#define RESCUE_SHARE 0.7   /* a runner-up with this share of the best's inliers is refitted */
#define PREV_MARGIN 0.02   /* a dethroned best this close in cost gets the final LO too */
#define NO_MODEL_SAMPLES 10000 /* samples without any model before a run gives up (PO_STOP_NO_MODEL) */

/* ---- the engine ---- */

typedef struct engine {
    const po_robust_model *m; /* &model */
    po_robust_model model;    /* the caller's, read by poi_model_read */
    void *user;
    size_t n, dim, min_refit;
    size_t cap;       /* the samples drawn at most: max_iterations or auto_cap */
    size_t prosac_tn; /* PROSAC's T_N */
    double kbound;    /* the adaptive bound of the best model, unclamped (HUGE_VAL: none) */
    double bound_pm;  /* the chance of a good sample that kbound was computed from */
    po_robust_options o;
    double t, t2;
    poi_rng rng;
    double *w, *res, *cand, *best, *tmp, *lo;
    size_t *perm, *inl, *idx;
    size_t *order; /* PROSAC: the observations by quality, best first (never shuffled) */
    unsigned char *isin; /* the inlier flags of the best model (for the confirmation) */
    int confirmed;       /* a later sample confirmed the best's consensus (see run) */
    size_t sampled_count; /* the best's inliers when the sampling ended (info->confidence) */
    unsigned short imin[PROSAC_EXACT + 1]; /* I_min of n ≤ PROSAC_EXACT: Chum & Matas 2005, (8) */
    double best_cost;
    size_t best_count;
    int have_best;
    double *prev;         /* the best that the last sampled new best dethroned (final_lo) */
    double prev_cost;     /* its cost (HUGE_VAL: none) */
    size_t models, los;
    size_t accepts;  /* new bests so far */
    size_t lo_stamp; /* accepts when lo_iterate last finished: its result is still the best */
    /* SPRT (Chum & Matas 2008): ε the inlier ratio of a good model, δ that of a bad one,
     * A the decision threshold; δ estimated from the rejected models */
    int sprt;
    double eps, delta, A, delta_sum, rej_frac;
    size_t delta_n;
} engine;

/* the residuals of observations i0..i0+cnt−1 under the model into r2 (poi_model_residuals) */
static void residuals(const engine *e, const double *model, size_t i0, size_t cnt, double *r2)
{
    poi_model_residuals(e->m, e->user, model, i0, cnt, r2);
}

/* the k-th smallest of a[0..n−1] (k < n; a is reordered): Hoare's FIND, in Wirth's form */
double poi_kth_smallest(double *a, size_t n, size_t k)
{
    long l = 0, m = (long)n - 1, kk = (long)k;
    while (l < m) {
        double x = a[kk];
        long i = l, j = m;
        do {
            while (a[i] < x)
                i++;
            while (x < a[j])
                j--;
            if (i <= j) {
                double t = a[i];
                a[i] = a[j];
                a[j] = t;
                i++;
                j--;
            }
        } while (i <= j);
        if (j < kk)
            l = i;
        if (kk < i)
            m = j;
    }
    return a[kk];
}

/*
 * Cost of a model (lower is better) and its inlier count. MSAC: Σ min(r², t²) (truncated
 * quadratic); RANSAC: the number of outliers; LMedS: the median r². MSAC and RANSAC stop
 * early once the cost exceeds bail (the count is then meaningless, the cost > bail).
 */
static double score(engine *e, const double *model, double bail, size_t *count)
{
    double cost = 0.0, t2 = e->t2, r[CHUNK];
    size_t i0, j, c = 0, n = e->n;
    int done = 0;
    for (i0 = 0; i0 < n && !done; i0 += CHUNK) {
        size_t cnt = n - i0 < CHUNK ? n - i0 : CHUNK;
        residuals(e, model, i0, cnt, r);
        switch (e->o.scoring) {
        case PO_SCORE_RANSAC:
            for (j = 0; j < cnt; j++) {
                if (r[j] <= t2)
                    c++;
                else if ((cost += 1.0) > bail) {
                    done = 1;
                    break;
                }
            }
            break;
        case PO_SCORE_LMEDS:
            for (j = 0; j < cnt; j++) {
                if (r[j] <= t2)
                    c++;
                e->res[i0 + j] = isfinite(r[j]) ? r[j] : HUGE_VAL;
            }
            break;
        default:
            for (j = 0; j < cnt; j++) {
                if (r[j] <= t2) {
                    c++;
                    cost += r[j];
                } else {
                    cost += t2;
                }
                if (cost > bail) {
                    done = 1;
                    break;
                }
            }
            break;
        }
    }
    if (e->o.scoring == PO_SCORE_LMEDS)
        cost = poi_kth_smallest(e->res, n, n / 2);
    *count = c;
    return cost;
}

/*
 * The SPRT decision threshold: A = K + 1 + log A (fixed point) with K = t_M C / m_S, C the
 * Kullback–Leibler divergence of the two Bernoulli laws, t_M = 500 residuals per minimal
 * solve (the 7-point solver costs about that many Sampson distances), m_S = 2 models per
 * sample (Chum & Matas 2008, (9)–(11)).
 */
static void sprt_threshold(engine *e)
{
    double eps = e->eps, del = e->delta, C, K, A;
    int i;
    if (!(eps > 2.0 * del)) {
        /* bad models that explain half as much as the best (a dominant plane, a weakly
         * determined pair): the test would reject good models too often, score fully */
        e->A = HUGE_VAL;
        return;
    }
    C = (1.0 - del) * log((1.0 - del) / (1.0 - eps)) + del * log(del / eps);
    K = 500.0 * C / 2.0;
    A = K + 1.0;
    for (i = 0; i < 10; i++)
        A = K + 1.0 + log(A);
    e->A = A;
}

/* the step of the evaluation walk: a prime that does not divide n, so i ↦ i + step mod n
 * visits every observation once in an order unrelated to the caller's */
static size_t walk_step(size_t n)
{
    static const size_t primes[4] = {7919, 104729, 1299709, 15485863};
    int k;
    for (k = 0; k < 4; k++)
        if (n % primes[k] != 0)
            return primes[k] % n;
    return 1;
}

/*
 * Wald's sequential test of a hypothesis: the likelihood ratio λ of "bad model" to "good"
 * over the observations in a pseudo-random walk, rejected as soon as λ > A. Returns 0 if
 * rejected (a rejected model updates the estimate of δ); 1 if the model passed, evaluated
 * on all n (the walk visits each once), with its cost and inlier count as score computes
 * them, summed in the walk's order (*cost, *count: the scoring pass of the model is then
 * saved); 2 if the test is off (nothing evaluated).
 */
static int sprt_pass(engine *e, const double *model, double *cost, size_t *count)
{
    const po_robust_model *m = e->m;
    double lambda = 1.0, lr[2], t2 = e->t2, s = 0.0;
    size_t n = e->n, step = walk_step(n), i = poi_rng_below(&e->rng, n), k, c = 0;
    int msac = e->o.scoring == PO_SCORE_MSAC;
    if (!isfinite(e->A))
        return 2;
    lr[0] = (1.0 - e->delta) / (1.0 - e->eps); /* λ's factor for an outlier */
    lr[1] = e->delta / e->eps;                 /* and for an inlier */
    /* without a branch on the residual (inlier or not is a coin flip for each observation
     * of a hypothesis: mispredicted half the time); the same sums as an if/else */
    for (k = 0; k < n; k++) {
        double r2 = m->residual(e->user, model, i);
        int in = r2 <= t2;
        c += (size_t)in;
        s += msac ? (r2 < t2 ? r2 : t2) : (double)!in; /* min(r², t²), NaN: t² */
        lambda *= lr[in];
        if (lambda > e->A) {
            double frac = (double)c / (double)(k + 1);
            if (!e->have_best && frac > e->rej_frac) {
                /* kept in case every hypothesis of a short run is rejected */
                e->rej_frac = frac;
                memcpy(e->lo, model, sizeof(double) * e->dim);
            }
            e->delta_sum += frac;
            e->delta_n++;
            if (e->delta_n % 16 == 0) { /* re-estimate δ and A now and then */
                double d = e->delta_sum / (double)e->delta_n;
                e->delta = d < 1e-3 ? 1e-3 : d > 0.5 ? 0.5 : d;
                sprt_threshold(e);
            }
            return 0;
        }
        i += step;
        if (i >= n)
            i -= n;
    }
    *cost = s;
    *count = c;
    return 1;
}

static size_t collect(engine *e, const double *model, double t2, size_t *idx)
{
    double r[CHUNK];
    size_t i0, j, k = 0;
    for (i0 = 0; i0 < e->n; i0 += CHUNK) {
        size_t cnt = e->n - i0 < CHUNK ? e->n - i0 : CHUNK;
        residuals(e, model, i0, cnt, r);
        for (j = 0; j < cnt; j++)
            if (r[j] <= t2)
                idx[k++] = i0 + j;
    }
    return k;
}

/* the inlier flags of the best model into e->isin */
static void flag_inliers(engine *e)
{
    double r[CHUNK];
    size_t i0, j;
    for (i0 = 0; i0 < e->n; i0 += CHUNK) {
        size_t cnt = e->n - i0 < CHUNK ? e->n - i0 : CHUNK;
        residuals(e, e->best, i0, cnt, r);
        for (j = 0; j < cnt; j++)
            e->isin[i0 + j] = (unsigned char)(r[j] <= e->t2);
    }
}

/*
 * Whether the minimal sample lies inside the best model's inliers. The adaptive bound
 * trusts the best model's inlier ratio; a false consensus (a contaminated sample whose
 * model, locally optimised, gathers outliers that happen to agree, or a structure of
 * real mismatches) inflates it and stops the run early. A true consensus is found again:
 * within its bound k = log(1 − p) / log(1 − εᵐ) it yields log(1/(1 − p)) ≈ 6.9 all-inlier
 * samples on average (p = 0.999), so a second one, whose model explains at least
 * CONFIRM_FRAC of its inliers beyond the sample's own, costs little; a sample from the
 * inliers of a false consensus gives a model that explains only its own seven. The run therefore
 * ends by the bound only once such a sample confirmed the best (else at the cap:
 * PO_STOP_UNCONFIRMED). Returns how many of the sample's observations are inliers.
 */
static size_t sample_inside(const engine *e, const size_t *smp)
{
    size_t j, c = 0;
    for (j = 0; j < e->m->sample_size; j++)
        c += e->isin[smp[j]];
    return c;
}

/* keep a scored candidate as the best if it is better (or equal, with or_equal) */
static int accept_scored(engine *e, const double *model, double cost, size_t count,
                         int or_equal)
{
    e->models++;
    if (!isfinite(cost))
        return 0;
    if (!e->have_best || cost < e->best_cost || (or_equal && cost <= e->best_cost)) {
        memcpy(e->best, model, sizeof(double) * e->dim);
        e->best_cost = cost;
        e->best_count = count;
        e->have_best = 1;
        e->accepts++;
        return 1;
    }
    return 0;
}

/* score a candidate; keep it as the best if it is better (or equal, with or_equal) */
static int try_accept(engine *e, const double *model, int or_equal)
{
    size_t count;
    double cost = score(e, model, e->have_best ? e->best_cost : HUGE_VAL, &count);
    return accept_scored(e, model, cost, count, or_equal);
}

/* try_accept without the early bail, collecting the model's inliers into idx (*k) in the
 * same pass (the idx scratch is overwritten also when the model loses) */
static int try_accept_collect(engine *e, const double *model, size_t *idx, size_t *k)
{
    double cost = 0.0, t2 = e->t2, r[CHUNK];
    size_t i0, c = 0;
    if (e->o.scoring == PO_SCORE_LMEDS) { /* the median needs the residual array */
        int won = try_accept(e, model, 0);
        *k = won ? collect(e, model, t2, idx) : 0;
        return won;
    }
    e->models++;
    for (i0 = 0; i0 < e->n; i0 += CHUNK) {
        size_t cnt = e->n - i0 < CHUNK ? e->n - i0 : CHUNK, j;
        residuals(e, model, i0, cnt, r);
        for (j = 0; j < cnt; j++) {
            if (r[j] <= t2) {
                idx[c++] = i0 + j;
                cost += e->o.scoring == PO_SCORE_MSAC ? r[j] : 0.0;
            } else {
                cost += e->o.scoring == PO_SCORE_MSAC ? t2 : 1.0;
            }
        }
    }
    *k = c;
    if (!isfinite(cost) || !(cost < e->best_cost))
        return 0;
    memcpy(e->best, model, sizeof(double) * e->dim);
    e->best_cost = cost;
    e->best_count = c;
    e->have_best = 1;
    e->accepts++;
    return 1;
}

/* IRLS polish of model in place: Tukey weights with c = 3t (the threshold multiplier of
 * Lebeda et al.'s LO+; c = 2t overfits a tight core of the inliers at σ = t/2) */
static void polish(engine *e, double *model)
{
    int it;
    for (it = 0; it < LO_POLISH; it++) {
        size_t i0, j, k = 0;
        double r[CHUNK];
        for (i0 = 0; i0 < e->n; i0 += CHUNK) {
            size_t cnt = e->n - i0 < CHUNK ? e->n - i0 : CHUNK;
            residuals(e, model, i0, cnt, r);
            for (j = 0; j < cnt; j++)
                if (r[j] < 9.0 * e->t2) {
                    e->idx[k] = i0 + j;
                    e->w[k++] = poi_m_weight(PO_MEST_TUKEY, r[j], 3.0 * e->t);
                }
        }
        if (k < e->min_refit || e->m->refit(e->user, k, e->idx, e->w, model) != PO_OK)
            return;
    }
}

/*
 * Least squares on the inliers of the best model, iterated while the inlier set grows (up
 * to LO_ITER refits) and the MSAC cost falls, then polished by IRLS. The adaptive bound is
 * taken from the result: a single refit from a 7-point F's inliers typically leaves
 * 10–20% of the final inliers outside (measured on bench_robust's scenes), and the bound
 * then asks for up to twice the samples at 60% outliers.
 */
static void lo_iterate(engine *e, int full)
{
    size_t k = collect(e, e->best, e->t2, e->inl), it;
    for (it = 0; it < LO_ITER && k >= e->min_refit; it++) {
        size_t knew, *t;
        memcpy(e->lo, e->best, sizeof(double) * e->dim);
        if (e->m->refit(e->user, k, e->inl, NULL, e->lo) != PO_OK ||
            !try_accept_collect(e, e->lo, e->idx, &knew))
            break;
        t = e->inl; /* the new best's inliers are in idx: swap the two scratch arrays */
        e->inl = e->idx;
        e->idx = t;
        if (knew <= k)
            break;
        /* in the sampling loop, not on for a gain below 2%: a best from a partly
         * contaminated sample grows slowly over all LO_ITER refits and is soon replaced
         * (bench_robust n = 5000, 60%: 787 → 1076 inliers in ten refits, then the next best
         * 1608 → 1923 in three); the adaptive bound is set by bests that grow fast */
        if (!full && (double)knew < 1.02 * (double)k) {
            k = knew;
            break;
        }
        k = knew;
    }
    memcpy(e->lo, e->best, sizeof(double) * e->dim);
    polish(e, e->lo);
    try_accept(e, e->lo, 0);
    e->lo_stamp = e->accepts;
}

/*
 * One round of the inner RANSAC of local_optimize: `reps` non-minimal samples from the
 * inliers of the best, each refitted and scored; the winner, if any, iterated by
 * lo_iterate (LO+: each inner model polished cost five times as much for the same result
 * on test_robust's scenes). Returns nonzero if the best improved.
 */
static int lo_inner(engine *e, size_t reps)
{
    size_t k = collect(e, e->best, e->t2, e->inl), s, rep, j;
    double before = e->best_cost;
    /* inner samples of size min(k/2, 12m), at least min_refit */
    s = k / 2 < 12 * e->m->sample_size ? k / 2 : 12 * e->m->sample_size;
    if (s < e->min_refit || s >= k)
        return 0;
    for (rep = 0; rep < reps; rep++) {
        for (j = 0; j < s; j++) { /* partial Fisher-Yates inside the inlier set */
            size_t r = j + poi_rng_below(&e->rng, k - j), t = e->inl[j];
            e->inl[j] = e->inl[r];
            e->inl[r] = t;
        }
        memcpy(e->lo, e->best, sizeof(double) * e->dim);
        if (e->m->refit(e->user, s, e->inl, NULL, e->lo) == PO_OK)
            try_accept(e, e->lo, 0);
    }
    if (!(e->best_cost < before))
        return 0;
    lo_iterate(e, 1);
    return 1;
}

/*
 * LO-RANSAC (Chum, Matas & Kittler 2003; Lebeda et al. 2012): the iterated least squares
 * of lo_iterate; with `full`, then rounds of an inner RANSAC (lo_inner) while they improve
 * the best. Every result is scored; the best is kept. The sampling loop runs the short
 * form on each new best (it sets the adaptive bound; the inner samples, scored over all
 * observations, were half the cost of a run at 30% outliers), the full one runs once on
 * the final best, in rounds of up to LO_FINAL_REPS samples, at most LO_FINAL_ROUNDS of
 * them and one sample per LO_FINAL_SHARE drawn (at least LO_REPS: a run at 30% outliers,
 * about a hundred samples, costs what it did with one round of LO_REPS), because
 * at 90% outliers the best of the sampling loop often lies in a neighbouring basin of
 * the MSAC cost (the motorcycle pair of test_robust_outliers, 1419 raw matches, 142 true:
 * a cost of 1188 against USAC_MAGSAC's 1182, and every M-estimator refinement from either
 * stays in its own basin); one round of eight samples rarely leaves it, the repeated
 * rounds reach the lower one in most cases (18 of 20 within 5% of USAC_MAGSAC's
 * true-match error, 15 before) for a few hundred scoring passes, once per run.
 */
static void local_optimize(engine *e, int full, size_t drawn)
{
    size_t round, budget = drawn / LO_FINAL_SHARE;
    if (!e->m->refit)
        return;
    e->los++;
    /* not again on a best that lo_iterate left as it was: its least squares and polish
     * would start from their own result (skipping them saves about a tenth of the scoring
     * passes of a run at 30% outliers, with the same accuracy on test_robust's and
     * bench_robust's scenes) */
    if (!(full && e->accepts == e->lo_stamp))
        lo_iterate(e, full);
    if (!full)
        return;
    if (budget < LO_REPS)
        budget = LO_REPS;
    for (round = 0; round < LO_FINAL_ROUNDS && budget > 0; round++) {
        size_t reps = budget < LO_FINAL_REPS ? budget : LO_FINAL_REPS;
        budget -= reps;
        if (!lo_inner(e, reps))
            break;
    }
}

/*
 * A runner-up of the sampling loop refitted: a candidate that lost to the best but explains
 * at least RESCUE_SHARE of its inliers gets the least squares of its own inliers once, as a
 * new best gets lo_iterate. A minimal model from an all-inlier sample at σ = t/2 explains
 * only 40–80% of the inliers (a 7-point F: 34 to 66 of 80), and its MSAC cost can lie
 * above that of a false consensus locally optimised before it (80% outliers, a planar
 * cluster under a second motion: 65 inliers, 45 of them on the plane); local optimisation
 * of new bests alone then never reaches the true consensus: the run ended at the cap with
 * 25 times the error of the true-inlier fit (test_robust_outliers). Measured: 80%
 * structured outliers, 30 scenes of that file's kinds, all within 11% of the true-inlier
 * fit (one wrong before); at 90% real outliers 3 of 60 thinnings beyond 5% of USAC_MAGSAC's
 * true-match error (6 before); bench_robust's times unchanged (the 80% scenes 20% faster:
 * the true consensus is found sooner). Three refits, or a share of 0.5, cost 10% more
 * time at 60% outliers for no gain. Returns nonzero if the refit became the best.
 */
static int rescue(engine *e, const double *model, size_t count)
{
    size_t k;
    if (!e->o.local_optimization || !e->m->refit || !e->have_best ||
        (double)count < RESCUE_SHARE * (double)e->best_count)
        return 0;
    memcpy(e->tmp, model, sizeof(double) * e->dim);
    k = collect(e, e->tmp, e->t2, e->inl);
    if (k < e->min_refit || e->m->refit(e->user, k, e->inl, NULL, e->tmp) != PO_OK)
        return 0;
    return try_accept(e, e->tmp, 0);
}

/* the chance that one sample is all-inlier and its model survives the SPRT, for `count`
 * inliers: εᵐ (1 − 1/A) */
static double good_sample_chance(const engine *e, size_t count)
{
    double pm = pow((double)count / (double)e->n, (double)e->m->sample_size);
    if (e->sprt && isfinite(e->A))
        pm *= 1.0 - 1.0 / e->A; /* a good sample's model survives the SPRT with 1 − 1/A */
    return pm;
}

/* the adaptive bound k = log(1 − confidence) / log(1 − εᵐ), clamped to the cap; the
 * unclamped value into e->kbound (for the stop reason) */
static size_t iteration_bound(engine *e)
{
    double pm = good_sample_chance(e, e->best_count), k;
    e->bound_pm = pm;
    if (pm >= 1.0) {
        e->kbound = 1.0;
        return 1;
    }
    k = pm <= 0.0 ? HUGE_VAL : log(1.0 - e->o.confidence) / log1p(-pm);
    e->kbound = k < 1.0 ? 1.0 : ceil(k);
    if (!(k < (double)e->cap))
        return e->cap;
    return k < 1.0 ? 1 : (size_t)ceil(k);
}

/* the confidence reached after `it` samples at the chance P of a good sample (that of the
 * last bound): 1 − (1 − P)^it */
static double reached_confidence(size_t it, double pm)
{
    if (pm >= 1.0)
        return 1.0;
    return -expm1((double)it * log1p(-pm));
}

/*
 * The automatic cap (max_iterations 0): CAP_FACTOR times the adaptive bound at an inlier
 * ratio of CAP_EPS, within [CAP_MIN, CAP_MAX]. A fixed cap is a confidence only for one
 * sample size and inlier ratio: 10⁴ samples find an all-inlier 7-point sample at 80%
 * outliers with 12% probability (bench_robust: a wrong F in 11 of 20 scenes, 0 of 20 with
 * this cap). The factor covers a best model a little short of the full inlier set (190 of
 * 200 inliers: 1.4 times the bound) and the SPRT's loss of good models.
 */
static size_t auto_cap(size_t m, double confidence)
{
    double k = CAP_FACTOR * log(1.0 - confidence) / log1p(-pow(CAP_EPS, (double)m));
    if (!(k > CAP_MIN))
        k = CAP_MIN;
    if (!(k < CAP_MAX))
        k = CAP_MAX;
    return (size_t)ceil(k);
}

/* PROSAC order: indices by quality descending, ties by index (heap sort: deterministic) */
static int sorts_before(const double *q, size_t a, size_t b)
{
    return q[a] > q[b] || (q[a] == q[b] && a < b);
}

static void sift(const double *q, size_t *p, size_t root, size_t n)
{
    for (;;) {
        size_t c = 2 * root + 1, t;
        if (c >= n)
            return;
        if (c + 1 < n && sorts_before(q, p[c], p[c + 1]))
            c++;
        if (!sorts_before(q, p[root], p[c]))
            return;
        t = p[root];
        p[root] = p[c];
        p[c] = t;
        root = c;
    }
}

static void sort_by_quality(const double *q, size_t *p, size_t n)
{
    size_t i;
    if (n < 2)
        return;
    for (i = n / 2; i-- > 0;)
        sift(q, p, i, n);
    for (i = n - 1; i > 0; i--) {
        size_t t = p[0];
        p[0] = p[i];
        p[i] = t;
        sift(q, p, 0, i);
    }
}

/* draw s distinct indices from perm[0..len−1] by a partial Fisher-Yates shuffle */
static void draw(engine *e, size_t len, size_t s, size_t *smp)
{
    size_t j;
    for (j = 0; j < s; j++) {
        size_t r = j + poi_rng_below(&e->rng, len - j), t = e->perm[j];
        e->perm[j] = e->perm[r];
        e->perm[r] = t;
        smp[j] = e->perm[j];
    }
}

typedef struct prosac {
    size_t nprime;  /* size of the current subset of best matches */
    double Tn;      /* T_n of Chum & Matas (2005) */
    double Tprime;  /* T'_n */
} prosac;

static void prosac_init(prosac *p, size_t m, size_t N, size_t T_N)
{
    size_t i;
    p->nprime = m;
    p->Tn = (double)T_N;
    for (i = 0; i < m; i++)
        p->Tn *= (double)(m - i) / (double)(N - i);
    p->Tprime = 1.0;
}

/* n' → n' + 1: T_{n'+1} = T_n' (n' + 1)/(n' + 1 − m), T'_{n'+1} = T'_n' + ⌈T_{n'+1} − T_n'⌉ */
static void prosac_grow(prosac *p, size_t m)
{
    double Tnew = p->Tn * (double)(p->nprime + 1) / (double)(p->nprime + 1 - m);
    p->nprime++;
    p->Tprime += ceil(Tnew - p->Tn);
    p->Tn = Tnew;
}

/* the PROSAC sample of iteration t (1-based): m−1 from the n'−1 best plus the n'-th */
static void prosac_draw(engine *e, prosac *p, size_t t, size_t *smp)
{
    size_t m = e->m->sample_size;
    if ((double)t > p->Tprime && p->nprime < e->n)
        prosac_grow(p, m);
    if (p->nprime >= e->n || p->Tprime < (double)t) {
        draw(e, p->nprime, m, smp);
    } else {
        draw(e, p->nprime - 1, m - 1, smp);
        smp[m - 1] = e->perm[p->nprime - 1];
    }
}

/*
 * PROSAC's non-randomness bound (Chum & Matas 2005, (7)–(8)): the support of a wrong model
 * among the n best matches is m (its sample) plus Binomial(n − m, β) random matches;
 * I_min(n) is the smallest j with P(support ≥ j) < ψ. Exact for n ≤ PROSAC_EXACT (into
 * e->imin once per run), beyond by the normal approximation with continuity correction
 * (there (n − m) β (1 − β) ≥ 5).
 */
static void prosac_imin_table(engine *e)
{
    size_t m = e->m->sample_size, n;
    double b = PROSAC_BETA, pmf[PROSAC_EXACT + 1];
    for (n = 0; n <= PROSAC_EXACT; n++) {
        size_t r, j, jmin;
        double acc = 0.0;
        if (n < m) {
            e->imin[n] = (unsigned short)(n + 1);
            continue;
        }
        r = n - m;
        pmf[0] = pow(1.0 - b, (double)r); /* P(X = j), X ~ Binomial(r, β) */
        for (j = 0; j < r; j++)
            pmf[j + 1] = pmf[j] * b / (1.0 - b) * (double)(r - j) / (double)(j + 1);
        jmin = r + 1;
        for (j = r + 1; j-- > 0;) {
            acc += pmf[j];
            if (!(acc < PROSAC_PSI))
                break;
            jmin = j;
        }
        e->imin[n] = (unsigned short)(m + jmin);
    }
}

static double prosac_imin(const engine *e, size_t n)
{
    double r, mu, sd;
    if (n <= PROSAC_EXACT)
        return (double)e->imin[n];
    r = (double)(n - e->m->sample_size);
    mu = r * PROSAC_BETA;
    sd = sqrt(r * PROSAC_BETA * (1.0 - PROSAC_BETA));
    return (double)e->m->sample_size + floor(mu + 0.5 + 1.6448536269514722 * sd) + 1.0;
}

/*
 * PROSAC's own stopping rule (Chum & Matas 2005, §2.2): among the termination lengths n
 * whose support I_n (the best model's inliers among the n best matches) is non-random
 * (I_n ≥ I_min(n)), the bound k_n = log(1 − confidence) / log(1 − P_n) with P_n =
 * Π_{j<m} (I_n − j)/(n − j), the chance that a sample from the n best is all-inlier
 * (maximality: a model with more support in U_n is missed with at most 1 − confidence),
 * counting only the samples that lie in U_n: those drawn while n' ≤ n, the first T'_n (the
 * sampler's schedule, replayed here), so a k_n > T'_n gives no stop. Returns the smallest
 * k_n over n ≥ 2m (fewer matches say too little) and the standard bound (n = N); only
 * where I_n grows can k_n fall, so only those n are tried.
 */
static size_t prosac_bound(engine *e, size_t bound)
{
    size_t m = e->m->sample_size, n = e->n, i0, k, I = 0;
    double logc = log(1.0 - e->o.confidence), surv = 1.0;
    prosac ps;
    if (e->sprt && isfinite(e->A))
        surv = 1.0 - 1.0 / e->A; /* as in iteration_bound */
    for (i0 = 0; i0 < n; i0 += CHUNK)
        residuals(e, e->best, i0, n - i0 < CHUNK ? n - i0 : CHUNK, e->res + i0);
    prosac_init(&ps, m, n, e->prosac_tn);
    for (k = 1; k < n; k++) {
        double pm = surv, kn;
        size_t j;
        if (k > ps.nprime)
            prosac_grow(&ps, m); /* now ps.Tprime = T'_k */
        if (!(e->res[e->order[k - 1]] <= e->t2))
            continue;
        I++;
        if (k < 2 * m || (double)I < prosac_imin(e, k))
            continue;
        for (j = 0; j < m; j++)
            pm *= (double)(I - j) / (double)(k - j);
        kn = pm >= 1.0 ? 1.0 : ceil(logc / log1p(-pm));
        if (kn < 1.0)
            kn = 1.0;
        if (kn <= ps.Tprime && kn < (double)bound)
            bound = (size_t)kn;
    }
    return bound;
}

static void fill_info(const engine *e, po_robust_info *info, size_t iterations, int stop,
                      size_t n_in, double rms, double msac)
{
    po_robust_info r;
    size_t s;
    if (!info || info->size < sizeof(size_t))
        return;
    memset(&r, 0, sizeof r);
    r.size = info->size;
    r.iterations = iterations;
    r.models = e->models;
    r.local_optimizations = e->los;
    r.n_inliers = n_in;
    r.rms = rms;
    r.score = msac;
    r.stop_reason = stop;
    r.cap = e->cap;
    r.confidence = e->sampled_count ? reached_confidence(iterations, e->bound_pm) : 0.0;
    s = info->size < sizeof r ? info->size : sizeof r;
    memcpy(info, &r, s);
}

/* carve the engine's arrays out of the workspace */
static void engine_layout(engine *e, void *ws)
{
    unsigned char *p = (unsigned char *)ws;
    size_t off = (size_t)((uintptr_t)p % ALIGN);
    double *d;
    if (off)
        p += ALIGN - off;
    d = (double *)(void *)p;
    e->w = d;
    e->res = d + e->n;
    e->cand = d + 2 * e->n;
    e->best = e->cand + e->m->max_models * e->dim;
    e->tmp = e->best + e->dim;
    e->lo = e->tmp + e->dim;
    e->prev = e->lo + e->dim;
    p += poi_round_up(sizeof(double) * (2 * e->n + (e->m->max_models + 5) * e->dim));
    e->perm = (size_t *)(void *)p;
    e->inl = e->perm + e->n;
    e->idx = e->inl + e->n;
    e->order = e->idx + e->n;
    e->isin = (unsigned char *)(void *)(e->order + e->n);
}

/* the state of a run before its first sample: the identity order (PROSAC: by quality), the
 * seeded PRNG, the SPRT's starting ε and δ, no best model */
static void run_init(engine *e, void *ws, prosac *ps)
{
    size_t i, n = e->n;
    engine_layout(e, ws);
    e->confirmed = 0;
    for (i = 0; i < n; i++)
        e->perm[i] = i;
    if (e->o.quality) {
        sort_by_quality(e->o.quality, e->perm, n);
        memcpy(e->order, e->perm, sizeof(size_t) * n);
        prosac_init(ps, e->m->sample_size, n, e->prosac_tn);
        prosac_imin_table(e);
    }
    poi_rng_seed(&e->rng, e->o.seed);
    e->sprt = e->o.sprt && e->o.scoring != PO_SCORE_LMEDS;
    e->eps = 0.1;
    e->delta = 0.01;
    e->delta_sum = 0.0;
    e->delta_n = 0;
    e->rej_frac = -1.0;
    sprt_threshold(e);
    e->have_best = 0;
    e->best_cost = HUGE_VAL;
    e->best_count = 0;
    e->prev_cost = HUGE_VAL;
}

/*
 * One hypothesis c from the sample smp (inside of whose observations are inliers of the
 * best, which had count_before inliers): the SPRT or a full score, the confirmation of the
 * best's consensus, and if it becomes the best (or a runner-up is rescued) DEGENSAC's
 * improve, LO and the SPRT's new ε. Returns 1 if the best changed hands (the bound is then
 * recomputed), else 0.
 */
static int hypothesis(engine *e, const double *c, const size_t *smp, size_t inside,
                      size_t count_before)
{
    const po_robust_model *m = e->m;
    double cost, old_cost;
    size_t count;
    int sp = e->sprt ? sprt_pass(e, c, &cost, &count) : 2;
    if (sp == 0) {
        e->models++;
        return 0;
    }
    if (sp == 2) /* count is short of the truth if the score bailed: no confirmation */
        cost = score(e, c, e->have_best ? e->best_cost : HUGE_VAL, &count);
    if (inside == m->sample_size && !e->confirmed &&
        (count_before <= m->sample_size || /* nothing beyond a sample (n = m) */
         (count > m->sample_size &&
          (double)(count - m->sample_size) >=
              CONFIRM_FRAC * (double)(count_before - m->sample_size))))
        e->confirmed = 2; /* confirms the best of this sample's draw */
    /* the best kept in e->lo (free here) if this hypothesis may dethrone it: by its cost or
     * as a runner-up to rescue (not on every hypothesis: most lose) */
    old_cost = e->have_best && ((isfinite(cost) && cost < e->best_cost) ||
                                (double)count >= RESCUE_SHARE * (double)e->best_count)
                   ? e->best_cost : HUGE_VAL;
    if (isfinite(old_cost))
        memcpy(e->lo, e->best, sizeof(double) * e->dim);
    if (!accept_scored(e, c, cost, count, 0) && !rescue(e, c, count))
        return 0;
    if (isfinite(old_cost)) {
        memcpy(e->prev, e->lo, sizeof(double) * e->dim);
        e->prev_cost = old_cost;
    }
    if (e->o.degeneracy && m->improve) {
        memcpy(e->tmp, e->best, sizeof(double) * e->dim);
        if (m->improve(e->user, smp, e->t, e->tmp))
            try_accept(e, e->tmp, 0);
    }
    if (e->o.local_optimization)
        local_optimize(e, 0, 0);
    if (e->sprt) { /* ε of the test: the inlier ratio of the best model (after LO) */
        double eps = (double)e->best_count / (double)e->n;
        e->eps = eps > 0.01 ? (eps < 0.99 ? eps : 0.99) : 0.01;
        sprt_threshold(e);
    }
    return 1;
}

/* sample it + 1 (0-based it): drawn, checked, solved, each of its models a hypothesis;
 * *bound follows a new best, *produced counts the finite models so far */
static void sample(engine *e, prosac *ps, size_t it, size_t *bound, size_t *produced)
{
    const po_robust_model *m = e->m;
    size_t smp[MAX_SAMPLE], inside;
    size_t count_before = e->best_count, accepts_before = e->accepts;
    int nm, j;
    if (e->o.quality)
        prosac_draw(e, ps, it + 1, smp);
    else
        draw(e, e->n, m->sample_size, smp);
    if (e->o.degeneracy && m->degenerate && m->degenerate(e->user, smp))
        return;
    inside = e->have_best ? sample_inside(e, smp) : 0;
    nm = m->minimal(e->user, smp, e->cand);
    if (nm > (int)m->max_models)
        nm = (int)m->max_models;
    for (j = 0; j < nm; j++) {
        const double *c = e->cand + (size_t)j * e->dim;
        if (!poi_finite(c, e->dim))
            continue;
        (*produced)++;
        if (hypothesis(e, c, smp, inside, count_before)) {
            *bound = iteration_bound(e);
            if (e->o.quality)
                *bound = prosac_bound(e, *bound);
        }
    }
    if (e->accepts != accepts_before) {
        /* a new best: its consensus needs a confirmation of its own, unless it refines
         * one that was confirmed (a model from a sample of its inliers, which
         * explains half of them or more; one observation of the sample may lie
         * beyond the threshold, as 28% of the all-inlier 7-point samples do at
         * σ = t/2) */
        e->confirmed = e->confirmed && inside + 1 >= m->sample_size ? 1 : 0;
        flag_inliers(e);
    } else if (e->confirmed == 2) {
        e->confirmed = 1;
    }
}

/* the sampling loop: samples until the adaptive bound (on a confirmed consensus, see
 * sample_inside) or the cap; *iterations the samples drawn. PO_ECANCELLED (info filled)
 * if the progress callback asked for it */
static po_status sample_loop(engine *e, prosac *ps, size_t *iterations)
{
    size_t it, bound = e->cap, produced = 0;
    for (it = 0; it < bound || (!e->confirmed && it < e->cap); it++) {
        /* degenerate data (every sample rejected, or no solution from any): give up after
         * NO_MODEL_SAMPLES rather than draw to the automatic cap (10⁶ samples, seconds);
         * a random sample of data in general position gives a model, inliers or not */
        if (!produced && it >= NO_MODEL_SAMPLES)
            break;
        if (e->o.progress && e->o.progress(e->o.progress_user, it, bound, e->best_count)) {
            fill_info(e, e->o.info, it, PO_STOP_CANCELLED, e->best_count, 0.0, e->best_cost);
            return PO_ECANCELLED;
        }
        sample(e, ps, it, &bound, &produced);
    }
    *iterations = it;
    return PO_OK;
}

/* why the sampling stopped after it samples */
static int stop_reason(const engine *e, size_t it)
{
    /* the cap, not the bound, ended the run: the requested confidence was not reached */
    if (it >= e->cap && !(e->kbound <= (double)e->cap))
        return PO_STOP_MAX_ITERATIONS;
    if (it >= e->cap && !e->confirmed)
        return PO_STOP_UNCONFIRMED;
    return PO_STOP_CONFIDENCE;
}

/*
 * Final least squares on the inliers, iterated while the inlier set changes (up to four
 * refits, each from the previous model: the Sampson reweighting of the built-in refits
 * converges this way). Accepted like every RANSAC's final fit, without a score test: the
 * truncated MSAC cost is a poor judge between nearly equal models; reverted only if it
 * loses more than 10% of the inliers (a refit that broke down). Skipped after a local
 * optimisation when an M-estimator follows: lo_iterate has just done the same, and the
 * M-estimator starts from its result (the same accuracy on test_robust's and
 * bench_robust's scenes, four refits fewer).
 */
static void final_refit(engine *e)
{
    const po_robust_model *m = e->m;
    size_t k0 = collect(e, e->best, e->t2, e->inl), pass, k = k0;
    int ok = 0;
    memcpy(e->tmp, e->best, sizeof(double) * e->dim);
    for (pass = 0; pass < 4 && k >= e->min_refit; pass++) {
        size_t knew;
        if (m->refit(e->user, k, e->inl, NULL, e->tmp) != PO_OK ||
            !poi_finite(e->tmp, e->dim))
            break;
        memcpy(e->lo, e->tmp, sizeof(double) * e->dim);
        ok = 1;
        knew = collect(e, e->tmp, e->t2, e->inl);
        if (knew == k)
            break;
        k = knew;
    }
    if (ok && (double)collect(e, e->lo, e->t2, e->idx) >= 0.9 * (double)k0)
        memcpy(e->best, e->lo, sizeof(double) * e->dim);
}

/* the final M-estimator refinement over all observations (kept if it stays finite) */
static void final_mestimate(engine *e)
{
    double c = e->o.mestimator_scale > 0.0 ? e->o.mestimator_scale : 3.0 * e->t;
    memcpy(e->tmp, e->best, sizeof(double) * e->dim);
    if (poi_irls_read(e->m, e->user, e->n, e->o.mestimator, c, 5, e->idx, e->w, e->tmp) == PO_OK &&
        poi_finite(e->tmp, e->dim))
        memcpy(e->best, e->tmp, sizeof(double) * e->dim);
}

/* the outputs of the final model: its inliers, RMS and MSAC cost (and the statistics) */
static void final_marks(engine *e, size_t it, int stop, double *model_out,
                        unsigned char *inliers, size_t *n_inliers)
{
    size_t i, n = e->n, n_in = 0;
    double ss = 0.0, msac = 0.0;
    for (i = 0; i < n; i++) {
        double r2;
        int in;
        if (i % CHUNK == 0)
            residuals(e, e->best, i, n - i < CHUNK ? n - i : CHUNK, e->res + i);
        r2 = e->res[i];
        in = r2 <= e->t2;
        if (in) {
            n_in++;
            ss += r2;
        }
        msac += in ? r2 : e->t2;
        if (inliers)
            inliers[i] = (unsigned char)in;
    }
    memcpy(model_out, e->best, sizeof(double) * e->dim);
    if (n_inliers)
        *n_inliers = n_in;
    fill_info(e, e->o.info, it, stop, n_in, n_in ? sqrt(ss / (double)n_in) : 0.0, msac);
}

/*
 * The full local optimisation of the final best, and of the best it dethroned when that
 * came within PREV_MARGIN of its cost; the lower cost wins. At 90% real outliers the MSAC
 * cost has neighbouring basins a few tenths of a percent apart: a best in the lower one,
 * lightly optimised in the sampling loop, can lose to a sample from the other (raw SIFT
 * matches of the motorcycle pair, seed 2 of test_robust_outliers: 1190.5 against 1182.2
 * when dethroned, 1178.7 against 1180.6 after the full LO, 0.99 against 1.28 times
 * USAC_MAGSAC's true-match error).
 */
static void final_lo(engine *e, size_t it)
{
    double prev_cost = e->prev_cost;
    int cand = isfinite(prev_cost) && prev_cost <= (1.0 + PREV_MARGIN) * e->best_cost &&
               e->m->refit != NULL;
    local_optimize(e, 1, it);
    if (cand) {
        double kept_cost = e->best_cost;
        size_t kept_count = e->best_count;
        memcpy(e->tmp, e->best, sizeof(double) * e->dim);
        memcpy(e->best, e->prev, sizeof(double) * e->dim);
        e->best_cost = prev_cost;
        e->lo_stamp = e->accepts + 1; /* lo_iterate runs on it */
        local_optimize(e, 1, it);
        if (!(e->best_cost < kept_cost)) {
            memcpy(e->best, e->tmp, sizeof(double) * e->dim);
            e->best_cost = kept_cost;
            e->best_count = kept_count;
        }
    }
}

/* after it samples: the final local optimisation, refit and M-estimation, the outputs */
static po_status finish(engine *e, size_t it, double *model_out, unsigned char *inliers,
                        size_t *n_inliers)
{
    int stop;
    e->sampled_count = e->best_count;
    stop = stop_reason(e, it);
    /* every hypothesis fell to the SPRT (a short run): the one that looked best */
    if (!e->have_best && e->rej_frac >= 0.0) {
        memcpy(e->tmp, e->lo, sizeof(double) * e->dim);
        try_accept(e, e->tmp, 0);
    }
    /* the full local optimisation of the final best (the SPRT makes new bests, and so LO
     * runs, rarer; the best may have come straight from a minimal sample; and on weakly
     * determined pairs the inner samples still gain: VGG 0-3 of test_robust) */
    if (e->have_best && e->o.local_optimization)
        final_lo(e, it);
    if (!e->have_best) {
        fill_info(e, e->o.info, it, PO_STOP_NO_MODEL, 0, 0.0, 0.0);
        return PO_EDEGENERATE;
    }
    if (e->m->refit && !(e->o.local_optimization && e->o.mestimator != PO_MEST_NONE))
        final_refit(e);
    if (e->m->refit && e->o.mestimator != PO_MEST_NONE)
        final_mestimate(e);
    final_marks(e, it, stop, model_out, inliers, n_inliers);
    return PO_OK;
}

/* a run: init, the sampling loop, finish; ws is big enough */
static po_status run(engine *e, void *ws, double *model_out, unsigned char *inliers,
                     size_t *n_inliers)
{
    prosac ps = {0, 0.0, 0.0};
    size_t it;
    po_status st;
    run_init(e, ws, &ps);
    st = sample_loop(e, &ps, &it);
    if (st != PO_OK)
        return st;
    return finish(e, it, model_out, inliers, n_inliers);
}

po_status poi_workspace_get(const po_robust_options *o, size_t need, void **ws, void **mem)
{
    *mem = NULL;
    *ws = o->workspace;
    if (need == 0)
        return PO_ENOMEM; /* the size does not fit in size_t (poi_engine_workspace) */
    if (*ws)
        return o->workspace_size < need ? PO_EWORKSPACE : PO_OK;
    if (!POI_HAVE_MALLOC)
        return PO_EUNSUPPORTED;
    *mem = poi_malloc(need);
    if (!*mem)
        return PO_ENOMEM;
    *ws = *mem;
    return PO_OK;
}

void *poi_ws_after_engine(void *ws, size_t dim, size_t max_models, size_t n)
{
    unsigned char *p = (unsigned char *)ws;
    if ((uintptr_t)p % ALIGN)
        p += ALIGN - (uintptr_t)p % ALIGN;
    return p + poi_engine_workspace(dim, max_models, n) - ALIGN;
}

po_status poi_ransac_run(const po_robust_model *model, void *user, size_t n,
                         const po_robust_options *o, void *ws, double *model_out,
                         unsigned char *inliers, size_t *n_inliers)
{
    engine e;
    memset(&e, 0, sizeof e);
    poi_model_read(model, &e.model);
    e.m = &e.model;
    e.user = user;
    e.n = n;
    e.dim = model->model_dim;
    e.min_refit = model->min_refit ? model->min_refit : model->sample_size;
    e.cap = o->max_iterations ? o->max_iterations : auto_cap(model->sample_size, o->confidence);
    e.prosac_tn = o->max_iterations ? o->max_iterations : PROSAC_TN;
    e.kbound = HUGE_VAL;
    e.o = *o;
    e.t = o->threshold;
    e.t2 = o->threshold * o->threshold;
    return run(&e, ws, model_out, inliers, n_inliers);
}

po_status po_ransac(const po_robust_model *model, void *user, size_t n,
                    const po_robust_options *opt, double *model_out, unsigned char *inliers,
                    size_t *n_inliers)
{
    po_robust_options o;
    void *ws, *mem;
    size_t need;
    po_status st;
    if (!poi_model_valid(model) || !model_out)
        return PO_EINVAL;
    st = poi_robust_resolve(opt, &o);
    if (st != PO_OK)
        return st;
    if (n < model->sample_size)
        return PO_ETOOFEW;
    need = poi_engine_workspace(model->model_dim, model->max_models, n);
    if (need == 0)
        return PO_ENOMEM; /* n observations need more bytes than size_t counts */
    if (o.quality && !poi_finite(o.quality, n))
        return PO_ENONFINITE;
    st = poi_workspace_get(&o, need, &ws, &mem);
    if (st != PO_OK)
        return st;
    st = poi_ransac_run(model, user, n, &o, ws, model_out, inliers, n_inliers);
    poi_free(mem);
    return st;
}

po_status po_robust_refine(const po_robust_model *model, void *user, size_t n, int mestimator,
                           double c, int iterations, void *workspace, size_t workspace_size,
                           double *model_inout)
{
    const size_t per = sizeof(size_t) + sizeof(double);
    size_t need = n <= (SIZE_MAX - ALIGN) / per ? n * per + ALIGN : 0;
    void *mem = NULL;
    unsigned char *p;
    double *w, tmp[MAX_DIM];
    po_status st;
    if (!poi_model_valid(model) || !model->refit || !model_inout || !(c > 0.0) || !isfinite(c) ||
        mestimator < PO_MEST_NONE || mestimator > PO_MEST_TUKEY || iterations < 1)
        return PO_EINVAL;
    if (n < (model->min_refit ? model->min_refit : model->sample_size))
        return PO_ETOOFEW;
    if (need == 0)
        return PO_ENOMEM; /* n weights and indices need more bytes than size_t counts */
    if (!poi_finite(model_inout, model->model_dim))
        return PO_ENONFINITE;
    if (workspace) {
        if (workspace_size < need)
            return PO_EWORKSPACE;
        p = (unsigned char *)workspace;
    } else {
        if (!POI_HAVE_MALLOC)
            return PO_EUNSUPPORTED;
        mem = poi_malloc(need);
        if (!mem)
            return PO_ENOMEM;
        p = (unsigned char *)mem;
    }
    if ((uintptr_t)p % ALIGN)
        p += ALIGN - (uintptr_t)p % ALIGN;
    w = (double *)(void *)p;
    memcpy(tmp, model_inout, sizeof(double) * model->model_dim);
    st = poi_irls(model, user, n, mestimator, c, iterations, (size_t *)(void *)(w + n), w, tmp);
    if (st == PO_OK)
        memcpy(model_inout, tmp, sizeof(double) * model->model_dim);
    poi_free(mem);
    return st;
}
