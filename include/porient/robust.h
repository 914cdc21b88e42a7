/*
 * Robust estimation (EN §7, DE §1 and DE §3.2: the direct solutions exist
 * "because robust estimators need them"; RANSAC after Fischler & Bolles 1981, M-estimators
 * and LMedS after Rousseeuw & Leroy 1987).
 *
 * One generic engine, po_ransac, runs over a small model interface (po_robust_model): a
 * minimal solver, the squared residual of one observation, an optional non-minimal (weighted)
 * refit and optional degeneracy hooks. That interface is the library's plug-in point: the
 * built-in models (P by the DLT, F from 7 points, E from 5 points, the trifocal tensor from
 * 7 point triplets) are instances of it, and a caller may plug in a model of its own.
 *
 * The engine: uniform or PROSAC sampling from its own seeded PRNG (xoshiro256**, seeded by
 * splitmix64 from opt->seed: the same input and options give bit-identical output; no global
 * state, no threads), MSAC scoring (truncated quadratic) by default, RANSAC counting or LMedS
 * as alternatives, Wald's SPRT to reject bad hypotheses after a few observations, adaptive
 * termination k = log(1 − confidence) / log(1 − εᵐ (1 − 1/A)) from the best inlier ratio ε
 * (A the SPRT threshold; with PROSAC its own rule, see quality), trusted only once a later
 * sample drawn from the best model's inliers gave a model that explains a quarter of them
 * beyond its own sample (a false consensus, whose inlier ratio would stop the run early, is
 * not found again that way: PO_STOP_UNCONFIRMED), capped by max_iterations
 * (a hard bound on the samples drawn; by default sized by the confidence, see there),
 * LO-RANSAC on each new best model (least squares on the inliers iterated while the inlier
 * set grows, then an iteratively reweighted least-squares polish: the bound is taken from
 * its inlier count) and once more at the end with rounds of an inner RANSAC of non-minimal
 * samples from the inliers, repeated while they lower the cost (up to ten rounds, one inner
 * sample per 16 drawn: at high outlier rates the best may lie in a neighbouring basin of
 * the cost, which no polish leaves), then a final M-estimator refinement (Tukey by default;
 * Huber, Cauchy) over all observations (without an M-estimator or LO: least squares on the
 * inliers iterated to a stable inlier set).
 *
 * Memory: every entry point needs a workspace of po_robust_workspace_size(model, n) bytes.
 * The caller may pass one in the options; without, the function allocates it once and frees
 * it before returning (PO_ENOMEM if that fails; PO_EUNSUPPORTED in a build without malloc).
 */
#ifndef PORIENT_ROBUST_H
#define PORIENT_ROBUST_H

#include "porient/common.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---- the plug-in model interface ---- */

/**
 * A model for the robust engine. Every callback receives the caller's opaque `user` pointer;
 * observations are indices 0..n−1 into the caller's data. Fill all fields (zero the struct
 * first: a NULL optional callback is simply not used).
 *
 * size         sizeof(po_robust_model). The engine reads only the fields that size covers and
 *              takes the rest as NULL: a model compiled against an older header, which ends
 *              at improve, keeps working (without the residuals hook). Later versions may
 *              append more optional fields.
 * sample_size  m, the number of observations of a minimal sample (1 ≤ m ≤ 64).
 * model_dim    doubles per model (1..256).
 * max_models   the most models the minimal solver can return (1..64).
 * min_refit    the fewest observations the refit accepts (≥ m; 0 means m).
 * minimal      required: the models of the minimal sample idx[0..m−1], written one after
 *              the other into models (max_models·model_dim doubles); returns their count
 *              0..max_models (0 or a negative value: no model from this sample).
 * residual     required: squared residual of observation i under the model, in the units
 *              of threshold² (pixels² for the built-in models). NaN counts as an outlier.
 * refit        optional: the (weighted) non-minimal estimate from the k ≥ min_refit
 *              observations idx[0..k−1] with weights w (w NULL: all 1); on entry model holds
 *              the current estimate (a start for iterative refits), on success it is
 *              overwritten. Returns PO_OK (0) on success; any other value (a po_status saying
 *              why, PO_EDEGENERATE for instance) means no estimate, model untouched.
 *              Without refit, local optimisation and the M-estimator are skipped.
 * degenerate   optional: nonzero if the minimal sample idx[0..m−1] is degenerate (skipped).
 * improve      optional: called when the model from sample idx became the best so far; may
 *              replace it by a better one (DEGENSAC's plane-and-parallax for F) and returns
 *              nonzero if it did; the engine scores the replacement and keeps the better.
 *              threshold is the inlier threshold (residual ≤ threshold² is an inlier).
 * residuals    optional (appended; covered by size ≥ sizeof(po_robust_model)): the squared
 *              residuals of the `count` consecutive observations i0..i0+count−1 under the
 *              model into r2[0..count−1] (count ≤ 64), in one call — for a model whose
 *              residual is cheap against a call per observation, or that can compute several
 *              at once (the built-in F: its SSE2 Sampson pass). When set, the engine uses it
 *              for every pass over consecutive observations: the scoring of hypotheses, the
 *              inlier sets of local optimisation and refits, the IRLS weights
 *              (po_robust_refine too) and the final marks; residual stays required and is
 *              used where single observations are visited (Wald's SPRT walks them in a
 *              pseudo-random order). It must fill all count values with what residual
 *              gives, r2[j] = residual(user, model, i0 + j) (NaN alike): the engine mixes
 *              the two, so values that differ make the result depend on which it called.
 *
 * Return values, one rule for every hook: a hook returns what it computes — residual the
 * value, minimal how many models it wrote —; a hook that answers a question (degenerate: is
 * the sample degenerate; improve: was the model replaced) returns nonzero for yes and 0 for
 * no, as C's conditions do; a hook that performs a step which can fail (refit) returns a
 * po_status as every function of the library does, PO_OK = 0 for success (the engine treats
 * every other value alike: no estimate; po_robust_refine reports a failed first step as
 * PO_EDEGENERATE); a hook that cannot fail (residuals) returns nothing.
 */
typedef struct po_robust_model {
    size_t size;
    size_t sample_size;
    size_t model_dim;
    size_t max_models;
    size_t min_refit;
    int (*minimal)(void *user, const size_t *idx, double *models);
    double (*residual)(void *user, const double *model, size_t i);
    int (*refit)(void *user, size_t k, const size_t *idx, const double *w, double *model);
    int (*degenerate)(void *user, const size_t *idx);
    int (*improve)(void *user, const size_t *idx, double threshold, double *model);
    /* appended fields (ABI growth: read only when size covers them) */
    void (*residuals)(void *user, const double *model, size_t i0, size_t count, double *r2);
} po_robust_model;

/* ---- options and statistics ---- */

/** Scoring of a hypothesis (po_robust_options.scoring). */
enum po_robust_scoring {
    PO_SCORE_MSAC = 0,   /* Σ min(r², t²): truncated quadratic (default) */
    PO_SCORE_RANSAC = 1, /* number of residuals r² ≤ t² */
    PO_SCORE_LMEDS = 2   /* median of r² (needs < 50% outliers; inliers still r² ≤ t²) */
};

/** M-estimator of the refinement (po_robust_options.mestimator, po_robust_refine). */
enum po_mestimator {
    PO_MEST_NONE = 0,    /* no final M-estimation (least squares on the inliers only) */
    PO_MEST_HUBER = 1,   /* w = 1 for |r| ≤ c, c/|r| beyond */
    PO_MEST_CAUCHY = 2,  /* w = 1 / (1 + (r/c)²) (Lorentz) */
    PO_MEST_TUKEY = 3    /* w = (1 − (r/c)²)² for |r| ≤ c, 0 beyond (biweight) */
};

/** Why the sampling stopped (po_robust_info.stop_reason). */
enum po_robust_stop {
    PO_STOP_CONFIDENCE = 0,     /* the adaptive bound for the requested confidence was met */
    PO_STOP_MAX_ITERATIONS = 1, /* the cap (max_iterations, or the automatic cap: info->cap)
                                 * was reached before the adaptive bound: the requested
                                 * confidence was NOT reached (info->confidence says what
                                 * was) */
    PO_STOP_CANCELLED = 2,      /* the progress callback returned nonzero */
    PO_STOP_NO_MODEL = 3,       /* no sample gave a model (degenerate data); a run in
                                 * which the first 10⁴ samples gave none stops there */
    PO_STOP_UNCONFIRMED = 4     /* the cap was reached after the adaptive bound of the best
                                 * model, whose consensus no later sample confirmed (a model
                                 * from a sample of its inliers that explains half of them):
                                 * possibly a false consensus, whose inlier ratio the bound
                                 * does not trust */
};

/**
 * Statistics of a robust run. Set size = sizeof(po_robust_info) before the call; the library
 * writes only the fields that size covers. Written on success and on PO_ECANCELLED,
 * PO_EDEGENERATE from the sampling (untouched on argument errors).
 */
typedef struct po_robust_info {
    size_t size;
    size_t iterations;        /* minimal samples drawn (≤ cap) */
    size_t models;            /* hypotheses scored */
    size_t local_optimizations; /* LO runs */
    size_t n_inliers;         /* final inliers (residual ≤ threshold²) */
    double rms;               /* sqrt of the mean squared residual of the final inliers */
    double score;             /* final MSAC cost Σ min(r², t²) over all observations */
    int stop_reason;          /* enum po_robust_stop */
    /* appended fields (ABI growth: written only when size covers them) */
    size_t cap;               /* the cap on the samples that was in force (max_iterations,
                               * or the automatic one) */
    double confidence;        /* the confidence reached: 1 − (1 − P)^iterations with P the
                               * chance of an all-inlier sample that survives the SPRT, at
                               * the inlier ratio of the best model when the sampling ended
                               * (≥ the requested one after PO_STOP_CONFIDENCE, except by
                               * PROSAC's own rule; 0 without a model) */
} po_robust_info;

/**
 * Options of the robust estimators. Fill with po_robust_options_init, then change fields.
 * The first field is the struct's size: the library reads only the fields that size covers
 * (defaults for the rest), so the struct may grow in later versions without breaking callers.
 *
 * threshold     inlier threshold t in pixels (default 1): Sampson distance for F and E,
 *               reprojection error for P, point transfer error into image 3 for T.
 * confidence    probability of having drawn one all-inlier sample (default 0.999), in (0, 1).
 * max_iterations  hard upper bound on the minimal samples drawn (≥ 1), or 0 (the default):
 *               the automatic cap, sized by the confidence: max(10⁴, 2 k(0.2)) with
 *               k(ε) = log(1 − confidence) / log(1 − εᵐ) the adaptive bound at 80% outliers
 *               (doubled for the inliers that the threshold and the SPRT lose): 1.08·10⁶
 *               for F and T at the default confidence, 2.2·10⁵ for P, 4.3·10⁴ for E. Data
 *               with fewer than about 20% inliers reach it before the requested confidence
 *               (PO_STOP_MAX_ITERATIONS); the default used to be a fixed 10⁴, which at 80%
 *               outliers gives about 12% confidence for F.
 * seed          PRNG seed (default 0x5eed): equal seeds, equal results, bit for bit.
 * scoring       a value of enum po_robust_scoring, default PO_SCORE_MSAC.
 * local_optimization  nonzero (default): LO-RANSAC on each new best model.
 * mestimator    enum po_mestimator of the final refinement by IRLS over all observations
 *               (default Tukey: with the default scale it takes the tail of the inliers
 *               beyond t back in with small weights, which the hard inlier set cuts off —
 *               on test_robust's scenes the F from exact points improved by 10–25%);
 *               PO_MEST_NONE: least squares on the inliers only. Huber and Cauchy do not
 *               redescend: every outlier keeps some weight, use them on clean data only.
 * mestimator_scale  the constant c in pixels (0, the default: c = 3·threshold, the
 *               threshold multiplier of LO+). At very low inlier ratios the outliers
 *               within 3t pull the estimate (E at 80% outliers: error 2.3 times that of
 *               the estimate from the true inliers); set PO_MEST_NONE there.
 * degeneracy    nonzero (default): use the model's degeneracy hooks (DEGENSAC for F; the
 *               built-in models' checks for repeated points, see po_ransac_fundamental).
 * quality       optional n match qualities (larger is better): PROSAC (Chum & Matas 2005),
 *               NULL: uniform sampling. Sampling draws from the best matches first and
 *               grows to uniform sampling; it stops by PROSAC's own rule: for a termination
 *               length n* (≥ 2m) of the best matches on which the best model's support
 *               I_n* is non-random (I_n* ≥ I_min(n*): fewer than 5% of wrong models reach
 *               it, with a 5% chance that a match supports a wrong model; Chum & Matas
 *               2005, (7)–(8)) the bound
 *               k = log(1 − confidence) / log(1 − Π_{j<m} (I_n* − j)/(n* − j)) (maximality;
 *               the SPRT correction as above), met once k of the samples lie among the n*
 *               best (those drawn while the sampler's subset is at most n*); the smallest
 *               such k over n* and the standard bound on all n. Qualities that rank the
 *               inliers first thus stop it after a few samples (test_robust: 2–5 against
 *               1164–38649 uniform ones at 50–70% outliers); random ones draw about as
 *               many as uniform sampling.
 * progress      optional callback, called once per sample with the iteration count, the
 *               current bound on iterations and the best inlier count; returning nonzero
 *               cancels the run (PO_ECANCELLED, model outputs untouched).
 * progress_user passed to progress.
 * workspace, workspace_size  optional caller memory (≥ po_robust_workspace_size bytes,
 *               aligned for double); NULL: allocate once and free.
 * info          optional statistics output (its size field set by the caller).
 * sprt          nonzero (default): Wald's sequential probability ratio test (Chum & Matas
 *               2008) rejects a bad hypothesis after a few observations (ε the best
 *               model's inlier ratio, δ estimated from the rejected ones), and the
 *               adaptive bound accounts for the good models it rejects; MSAC/RANSAC only.
 */
typedef struct po_robust_options {
    size_t size;
    double threshold;
    double confidence;
    size_t max_iterations;
    unsigned long seed;
    int scoring;
    int local_optimization;
    int mestimator;
    double mestimator_scale;
    int degeneracy;
    const double *quality;
    int (*progress)(void *progress_user, size_t iteration, size_t bound, size_t inliers);
    void *progress_user;
    void *workspace;
    size_t workspace_size;
    po_robust_info *info;
    int sprt;
} po_robust_options;

/** Fill opt with the defaults (and opt->size = sizeof *opt). NULL is ignored. */
PO_API void po_robust_options_init(po_robust_options *opt);

/**
 * Bytes of workspace a robust run over n observations needs: for the caller's model, or,
 * with model NULL, enough for every built-in model (po_ransac_fundamental, _essential,
 * _dlt, _trifocal and po_robust_refine over them). Returns 0 for an invalid model, and for
 * an n whose workspace would not fit in size_t (the entry points then return PO_ENOMEM).
 */
PO_API size_t po_robust_workspace_size(const po_robust_model *model, size_t n);

/* ---- the generic engine ---- */

/**
 * Robust estimate of the caller's model over n observations (see the file comment).
 *
 * model_out   out: model_dim doubles, the best model after LO and the final refinement.
 * inliers     optional out: n flags, 1 for residual ≤ threshold², else 0.
 * n_inliers   optional out: their count.
 * returns PO_OK; PO_EINVAL (NULL model, user callbacks or out, bad model fields, bad
 * options: threshold ≤ 0 or not finite, confidence outside (0, 1), max_iterations 0,
 * unknown scoring or M-estimator), PO_ENONFINITE (a quality is NaN/Inf), PO_ETOOFEW
 * (n < sample_size), PO_EDEGENERATE (no sample gave a model), PO_ECANCELLED, PO_EWORKSPACE
 * (workspace_size too small), PO_ENOMEM (also when the workspace of n observations would
 * not fit in size_t), PO_EUNSUPPORTED (no workspace, no-malloc build).
 * Outputs are untouched on error.
 */
PO_API po_status po_ransac(const po_robust_model *model, void *user, size_t n,
                           const po_robust_options *opt, double *model_out,
                           unsigned char *inliers, size_t *n_inliers);

/**
 * M-estimator refinement by iteratively reweighted least squares over all n observations
 * (Rousseeuw & Leroy): weights from the residuals r_i = sqrt(residual) under the current
 * model, w_i = ψ(r_i)/r_i of the estimator with constant c (pixels), then model->refit,
 * `iterations` times (stops early when the weighted cost no longer decreases; a step that
 * increases it is undone). model holds the start on entry and the refinement on return.
 * workspace: NULL (allocates n·(sizeof(size_t) + sizeof(double)) once) or ≥ that many bytes.
 * returns PO_OK, PO_EINVAL (NULL, no refit callback, c ≤ 0, unknown estimator,
 * iterations < 1), PO_ETOOFEW (n < min_refit, or fewer than min_refit observations of
 * nonzero weight), PO_ENONFINITE (NaN/Inf in the start model), PO_EDEGENERATE (the refit
 * failed at the first step), PO_EWORKSPACE, PO_ENOMEM (also when n·(sizeof(size_t) +
 * sizeof(double)) does not fit in size_t), PO_EUNSUPPORTED. model is untouched on error.
 */
PO_API po_status po_robust_refine(const po_robust_model *model, void *user, size_t n,
                                  int mestimator, double c, int iterations, void *workspace,
                                  size_t workspace_size, double *model_inout);

/* ---- the built-in models ---- */

/**
 * Robust fundamental matrix (EN §5.2) from n ≥ 7 correspondences: the 7-point algorithm
 * of po_fundamental_7pt in the engine (on points conditioned once over all n, the roots
 * that violate the oriented epipolar constraint of Chum, Werner & Matas 2004 on their
 * sample dropped before scoring: they cannot come from seven inliers in front of both
 * cameras), residual the Sampson distance in pixels, refit a weighted 8-point estimate
 * (rank 2 by SVD), DEGENSAC's plane-and-parallax when a sample is dominated by a plane
 * (opt->degeneracy).
 *
 * Repeated points (opt->degeneracy; repeated texture, a matcher without a ratio test): an
 * F whose epipole lies on a point that many matches share explains all of them, whatever
 * their partners. A sample with two points within threshold of each other in either image
 * is degenerate (its 7-point F can have the epipole there), so is a DEGENSAC parallax pair
 * that shares a point. Such samples are found among those whose model became the best; if
 * one was, or three or more matches lie within threshold of an epipole of the result, the
 * estimate is done again (up to max_iterations samples more, the statistics are the second
 * run's) without the many-to-one matches — those whose point in one image is shared, to
 * the bit, by three or more — and with every such sample skipped. The marks are over all
 * matches.
 *
 * x1, x2     n×3 homogeneous image points (pixels), x1[i] ↔ x2[i]; points at infinity
 *            count as outliers
 * opt        options (NULL: defaults); opt->info receives the statistics
 * F          out: 3×3, x1ᵀ F x2 = 0 (DE (17); OpenCV's F is Fᵀ), unit Frobenius norm,
 *            entry of largest magnitude positive
 * inliers    optional out: n flags (Sampson distance ≤ threshold); n_inliers optional count
 * returns PO_OK, PO_EINVAL (NULL, bad options), PO_ETOOFEW (n < 7), PO_ENONFINITE (NaN/Inf
 * in the points or qualities), PO_EDEGENERATE (no sample gave an F), PO_ECANCELLED,
 * PO_EWORKSPACE, PO_ENOMEM, PO_EUNSUPPORTED. Allocates po_robust_workspace_size(NULL, n)
 * bytes once unless a workspace is given.
 */
PO_API po_status po_ransac_fundamental(size_t n, const double *x1, const double *x2,
                                       const po_robust_options *opt, double F[9],
                                       unsigned char *inliers, size_t *n_inliers);

/**
 * Robust essential matrix (EN §5.2, DE §4) from n ≥ 5 correspondences in pixels with
 * known calibrations: Nistér's 5-point solver (po_essential_5pt) on the reduced points
 * K⁻¹ x, residual the Sampson distance in PIXELS under F = K1⁻ᵀ E K2⁻¹ (so the threshold
 * keeps its meaning), refit a weighted linear estimate from ≥ 8 reduced points projected
 * to the nearest essential matrix (po_essential_project).
 *
 * x1, x2  n×3 homogeneous image points (pixels); K1, K2 the calibration matrices
 * E       out: n1ᵀ E n2 = 0 for n = K⁻¹ x, ‖E‖_F = √2, entry of largest magnitude positive
 * Repeated points (opt->degeneracy) as po_ransac_fundamental, but at once: the many-to-one
 * matches are set aside before the sampling, samples with two points within threshold in
 * either image are skipped.
 *
 * returns as po_ransac_fundamental (PO_ETOOFEW for n < 5) and PO_EDEGENERATE for a
 * singular K. Allocates as po_ransac_fundamental.
 */
PO_API po_status po_ransac_essential(size_t n, const double *x1, const double *x2,
                                     const double K1[9], const double K2[9],
                                     const po_robust_options *opt, double E[9],
                                     unsigned char *inliers, size_t *n_inliers);

/**
 * Robust projection matrix (EN §4.2, DE §3.2) from n ≥ 6 correspondences x ↔ X: the
 * DLT from 6 points (po_dlt), residual the reprojection error ‖x − P X‖ in pixels, refit a
 * weighted, conditioned DLT over ≥ 6 points.
 *
 * Repeated points (opt->degeneracy): a rank-1 P = x aᵀ projects any object points onto the
 * image point x. Correspondences whose image point or object point (to the bit) three or
 * more share are set aside before the sampling (the marks are over all), samples with two
 * image points within threshold or two equal object points (homogeneous 4-vectors parallel
 * to 1e-10) are skipped.
 *
 * x  n×3 homogeneous image points (pixels); X n×4 homogeneous object points
 * P  out: 3×4, ‖P‖_F = 1, sign arbitrary (as po_dlt's)
 * returns as po_ransac_fundamental (PO_ETOOFEW for n < 6). Allocates as there.
 */
PO_API po_status po_ransac_dlt(size_t n, const double *x, const double *X,
                               const po_robust_options *opt, double P[12],
                               unsigned char *inliers, size_t *n_inliers);

/**
 * Robust trifocal tensor (EN §6.2) from n ≥ 7 point triplets: the linear estimate from 7
 * triplets (po_trifocal_linear), residual the point transfer error into image 3 (EN (7),
 * po_trifocal_transfer) in pixels, refit po_trifocal_linear over the inliers. That estimate
 * takes no weights: in IRLS (LO polish, M-estimator) the triplets of weight ≥ 0.5 are used.
 *
 * Repeated points (opt->degeneracy): a T that transfers every pair onto one point of image 3
 * explains all the triplets there. Triplets whose point in one image (to the bit) three or
 * more share are set aside before the sampling (the marks are over all), samples with two
 * points within threshold in one image are skipped.
 *
 * x1, x2, x3  n×3 homogeneous image points (pixels), x1[i] ↔ x2[i] ↔ x3[i]
 * T           out: T(i,j,k) at 9i + 3j + k, unit norm (as po_trifocal_linear)
 * returns as po_ransac_fundamental (PO_ETOOFEW for n < 7). Allocates as there.
 */
PO_API po_status po_ransac_trifocal(size_t n, const double *x1, const double *x2,
                                    const double *x3, const po_robust_options *opt,
                                    double T[27], unsigned char *inliers, size_t *n_inliers);

/**
 * Robust homography (homography.h) from n ≥ 4 correspondences, x2 ≅ H x1: the
 * four-point form of po_homography in the engine (on points conditioned once over all n;
 * samples with three collinear points in an image, or whose four triples change their
 * orientation differently under H — no plane in front of both cameras gives them — are
 * dropped before scoring), residual the transfer error into image 2, ‖x2 − H x1‖ in pixels
 * (OpenCV's findHomography reprojection error: the same threshold means the same there),
 * refit the weighted normalised DLT over ≥ 4 points. No set-aside of many-to-one matches
 * (a homography of full rank maps no two points onto one).
 *
 * x1, x2   n×3 homogeneous image points (pixels); points at infinity count as outliers
 * H        out: 3×3, x2 ≅ H x1, ‖H‖_F = 1, det H > 0 (as po_homography)
 * returns as po_ransac_fundamental (PO_ETOOFEW for n < 4; PO_EDEGENERATE also when the
 * finite points of an image have no spread). Allocates as there: po_robust_workspace_size(
 * NULL, n) bytes suffice.
 */
PO_API po_status po_ransac_homography(size_t n, const double *x1, const double *x2,
                                      const po_robust_options *opt, double H[9],
                                      unsigned char *inliers, size_t *n_inliers);

/*
 * M-estimation of the built-in models over all n observations (IRLS as po_robust_refine,
 * with the model's residual and weighted refit as in the po_ransac_* functions above):
 * start in the last argument, refined in place. mestimator PO_MEST_*, c its constant in
 * pixels (> 0), iterations ≥ 1. Each allocates po_robust_workspace_size(NULL, n) bytes once.
 * returns PO_OK, PO_EINVAL (NULL, bad mestimator, c or iterations), PO_ETOOFEW (n below the
 * refit's minimum: 8 for F, 6 for E and P, 7 for T; or fewer of nonzero weight),
 * PO_ENONFINITE (NaN/Inf in the points or the start), PO_EDEGENERATE (the first refit
 * failed; singular K for E), PO_ENOMEM, PO_EUNSUPPORTED (no-malloc build). The model is
 * untouched on error.
 */
PO_API po_status po_refine_fundamental(size_t n, const double *x1, const double *x2,
                                       int mestimator, double c, int iterations, double F[9]);
PO_API po_status po_refine_essential(size_t n, const double *x1, const double *x2,
                                     const double K1[9], const double K2[9], int mestimator,
                                     double c, int iterations, double E[9]);
PO_API po_status po_refine_dlt(size_t n, const double *x, const double *X, int mestimator,
                               double c, int iterations, double P[12]);
PO_API po_status po_refine_trifocal(size_t n, const double *x1, const double *x2,
                                    const double *x3, int mestimator, double c, int iterations,
                                    double T[27]);

#ifdef __cplusplus
}
#endif

#endif /* PORIENT_ROBUST_H */
