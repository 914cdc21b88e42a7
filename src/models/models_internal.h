/*
 * The internal interface of part models (src/LAYERS): the built-in models of the robust
 * engine, one file per model (model_f.c, model_e.c, model_p.c, model_t.c), and the skeleton
 * that runs them (robust_models.c: the set-aside of many-to-one matches, the marks, the
 * eight po_ransac_* / po_refine_* entry points over one table entry per model). Private:
 * not installed.
 */
#ifndef PORIENT_MODELS_INTERNAL_H
#define PORIENT_MODELS_INTERNAL_H

#include <math.h>
#include <stddef.h>

#include "conditioning.h"
#include "internal.h"
#include "robust_internal.h"
#include "porient/robust.h"

/* the largest model of a built-in (T: 27 doubles) and the most models of one sample */
#define BUILTIN_DIM 27
#define BUILTIN_MODELS 10

/*
 * Many-to-one matches set aside: a matcher without a ratio test, or repeated
 * texture, maps many points of one image to ONE keypoint of the other. At most one of those
 * matches is right, yet an F (E) with its epipole on the shared point explains them all —
 * a point there lies on every epipolar line —, a T transferring every pair onto it, a rank-1
 * P projecting every object point onto it. Rejecting the samples that hold two of them
 * (repeated_point) is not enough: an F from a clean sample with its epipole near the point
 * gains part of them, and the refits pull it onto the point (measured: the F of the wrong
 * geometry in 10 of 20 scenes of test_robust's many_to_one scenes with the sample check
 * alone), and at 100 of 200 matches on one point 94% of the samples are rejected and burn
 * the iteration budget. So the matches whose point in some image is shared by three or more
 * matches are set aside (the same coordinates bit for bit: a keypoint's; near-coincident
 * points are left to the sample check, and two matches of one point to it and to the
 * scoring) — for E, T and P before the sampling, for F when a first run shows the signs
 * (f_many_to_one) —: the model is estimated from the rest, and its marks are given over all
 * observations. Open addressing over the points' coordinates: O(n).
 */
typedef struct aside {
    double *qual;       /* n: the kept observations' qualities (PROSAC) */
    size_t *tab, ntab;  /* ntab ≤ 4n slots: observation + 1, 0 empty */
    size_t *rep, *cnt;  /* n each: the first observation of each point, its count */
    size_t *keep;       /* n: the kept observations, in order */
    unsigned char *out; /* n: 1 set aside */
} aside;


void poi_aside_compact(const aside *a, size_t k, size_t w, double *v);

/* the caller's arrays of a built-in model: the observations (F, E: x1, x2; P: x, X; T: x1,
 * x2, x3; rows of homogeneous coordinates) and E's calibrations K1, K2 */
typedef struct builtin_in {
    const double *a[3];
    const double *K[2];
} builtin_in;

struct builtin;

/* a robust run of a built-in model: the model's data d over the n observations in, with the
 * resolved options o, the workspace ws and its scratch tail (builtin_begin) */
typedef struct builtin_run {
    const struct builtin *b;
    void *d;
    const builtin_in *in;
    size_t n;
    po_robust_options o;
    void *ws;
    double *scratch;
} builtin_run;

/*
 * A built-in model, described once for its po_ransac_* and po_refine_* entry points (one
 * skeleton for the eight: builtin_ransac, builtin_refine). The fewest observations come
 * from the model: its sample_size for a robust run, its min_refit for a refinement (and for
 * the observations kept after a set-aside).
 */
typedef struct builtin {
    const po_robust_model *model;
    size_t arrays;  /* observation arrays in builtin_in.a */
    size_t cols[3]; /* doubles per observation of each (homogeneous: a point of cols − 1) */
    size_t calib;   /* 3×3 calibrations in builtin_in.K */
    size_t out;     /* doubles of the public model: the first out of the model's */
    /* optional: what the arrays must also satisfy (E: invertible K, into d), checked before
     * any memory is taken; its status ends the call */
    po_status (*prepare)(void *d, const builtin_in *in);
    /* the model's data d over the n observations; scratch the 12n doubles of the model */
    void (*setup)(void *d, const builtin_in *in, size_t n, double *scratch,
                  const po_robust_options *o);
    /* the k kept observations of a set-aside (aside) in front of the data */
    void (*keep)(void *d, const aside *a, size_t k, double *scratch);
    /* the robust estimate: nonzero for F's own run (f_run: the set-aside only after a
     * degenerate run, DEGENSAC's planar check), 0 for aside_run. A flag, not a function
     * pointer: builtin_ransac calls either directly, so that tools/stack-usage.sh sees
     * their depth (it does not follow indirect calls) */
    int degensac;
    /* optional: a refinement's start model from the caller's (E: its F); NULL: the copy */
    void (*start)(const void *d, const double *out, double *model);
} builtin;


void poi_marks_all(const po_robust_model *m, void *d, size_t n, double t2,
                      const double *model, unsigned char *inliers, size_t *n_inliers,
                      po_robust_info *info);
size_t poi_set_aside(builtin_run *r, aside *a);

/* the data of each built-in model over the caller's arrays (the files of the models) */
typedef struct fdata {
    size_t n;
    const double *x1, *x2; /* n×3 homogeneous */
    double *uv;            /* scratch n×4: u1 v1 u2 v2 (Euclidean) */
    double *cuv;           /* scratch n×4: the same conditioned over all points (7-point) */
    poi_cond2 c1, c2;      /* that conditioning of image 1 and image 2 */
    size_t *idx;           /* scratch n: off-plane candidates of DEGENSAC */
    double *err;           /* scratch n: homography errors of the planarity test */
    size_t *idx2;          /* scratch n: the planarity test's trimmed subset */
    poi_rng rng;           /* DEGENSAC's own stream (seeded from the options) */
    double t2;             /* inlier threshold² (for DEGENSAC's scoring) */
    double dup1, dup2;     /* t² in the conditioned coordinates of image 1, 2 (cuv) */
    int tainted;           /* a best model came from a sample with a repeated point */
} fdata;

typedef struct edata {
    size_t n;
    double *uv;      /* n×4 pixels: u1 v1 u2 v2 */
    double *nn;      /* n×6 reduced: n1 = K1⁻¹ x1, n2 = K2⁻¹ x2 (homogeneous, w = 1 before) */
    double K1i[9], K2i[9];
    double t2;       /* threshold²: the sample check's tolerance (pixels) */
} edata;

typedef struct pdata {
    size_t n;
    const double *x, *X; /* n×3, n×4 */
    double *uv;          /* n×2 pixels */
    double t2;           /* threshold²: the sample check's tolerance (pixels) */
} pdata;

typedef struct tdata {
    size_t n;
    const double *x1, *x2, *x3; /* n×3 each */
    double *uv3;                /* n×2 pixels of image 3 */
    double *g;                  /* gather buffer 9n: the refit's subset of x1, x2, x3 */
    const size_t *map;          /* observation → triplet (the kept ones, aside); NULL: same */
    double t2;                  /* threshold²: the sample check's tolerance (pixels) */
} tdata;

typedef struct rdata {
    size_t n;
    double *uv;      /* n×2 pixels */
    double *Xe;      /* n×3 Euclidean object points (NaN at infinity: an outlier) */
    double K[9], Ki[9]; /* K / K33 and its inverse */
    double t2;       /* threshold²: the sample check's tolerance (pixels) */
} rdata;

/* the data of any built-in model */
typedef union builtin_data {
    fdata f;
    edata e;
    pdata p;
    tdata t;
    rdata r;
} builtin_data;


/* the table entries (model_*.c) and F's own robust run with DEGENSAC (model_f.c) */
extern const builtin poi_builtin_f, poi_builtin_e, poi_builtin_p, poi_builtin_t, poi_builtin_r;
po_status poi_f_run(builtin_run *r, double *G, unsigned char *inliers, size_t *n_inliers);

/* small pieces the models share, inline: they run per observation */
/* x Euclidean from a homogeneous row; NaN for a point at infinity (an outlier then) */
static inline void poi_euclid2(const double *x, double *u)
{
    if (x[2] != 0.0) {
        u[0] = x[0] / x[2];
        u[1] = x[1] / x[2];
    } else {
        u[0] = u[1] = (double)NAN;
    }
}

/*
 * Sampson distance², EN §5.1 / Hartley & Zisserman 2004, (11.9) in the convention x1ᵀ F x2 = 0:
 * e = x1ᵀ F x2, l1 = F x2, l2 = Fᵀ x1, d² = e² / (l1₁² + l1₂² + l2₁² + l2₂²), x Euclidean.
 */
static inline double poi_sampson2(const double F[9], const double *p)
{
    double u1 = p[0], v1 = p[1], u2 = p[2], v2 = p[3];
    double l10 = F[0] * u2 + F[1] * v2 + F[2];
    double l11 = F[3] * u2 + F[4] * v2 + F[5];
    double l12 = F[6] * u2 + F[7] * v2 + F[8];
    double l20 = F[0] * u1 + F[3] * v1 + F[6];
    double l21 = F[1] * u1 + F[4] * v1 + F[7];
    double e = u1 * l10 + v1 * l11 + l12;
    double g = l10 * l10 + l11 * l11 + l20 * l20 + l21 * l21;
    return e * e / g;
}

/* Hartley conditioning of the k points idx of the subset (Euclidean u, v at
 * uv[stride·i + off]): conditioning.h, RMS distance √2; 0 if it has none */
static inline int poi_subset_cond(const double *uv, size_t stride, size_t off, size_t k,
                       const size_t *idx, poi_cond2 *c)
{
    return poi_cond2_euclid(k, uv + off, stride, idx, 0, c) == PO_OK;
}

/*
 * A repeated point in a sample (many-to-one matches: repeated texture, a matcher without a
 * ratio test): nonzero if two of the k points idx (Euclidean u, v at uv[stride·i + off]) lie
 * within √tol2 of each other, or one is not finite (a point at infinity: no model either).
 * Two matches that share a point constrain the model only through their other points: the
 * 7-point F through a shared x2 has a root with its epipole there (F x2 = 0 when x1a, x1b
 * and the sample fix F x2 ∝ x1a × x1b), which then explains every match of that point,
 * whatever its partner (a point within t of the epipole lies within t of every epipolar
 * line: t, in pixels, is the tolerance); E, T and P alike. Such a sample is degenerate.
 */
static inline int poi_repeated_point(const double *uv, size_t stride, size_t off, size_t k,
                          const size_t *idx, double tol2)
{
    size_t a, b;
    for (a = 0; a < k; a++) {
        const double *p = uv + stride * idx[a] + off;
        if (!isfinite(p[0]) || !isfinite(p[1]))
            return 1;
        for (b = 0; b < a; b++) {
            const double *q = uv + stride * idx[b] + off;
            double dx = p[0] - q[0], dy = p[1] - q[1];
            if (dx * dx + dy * dy <= tol2)
                return 1;
        }
    }
    return 0;
}

#endif /* PORIENT_MODELS_INTERNAL_H */
