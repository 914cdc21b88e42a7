/*
 * Hartley conditioning, once for the library (Hartley 1997; H&Z §4.4.4): the similarity
 * that moves a point set's centroid to the origin and scales its spread to √e (e = 2 for
 * an image, 3 for object space), how points, lines and segments are conditioned by it, and
 * how an estimate in conditioned coordinates is taken back (P, F, T).
 *
 * One parametrisation everywhere: x̃ = s (x − c), centroid c, scale s, as the matrix
 * T = [s I, −s c; 0ᵀ, 1]. The centroid is subtracted before scaling: for pixel coordinates
 * far from the origin x − c is exact to rounding (Sterbenz), where s x + t would cancel.
 *
 * The spread is the RMS distance (po_conditioning2/3, the DLT, the trifocal estimates, the
 * robust models) or, with POI_COND_MEAN, the mean distance (the 8- and 7-point F, kept on
 * purpose: see two_images.c). A set is degenerate when its spread is at most
 * POI_COND_TOL of its centroid's largest coordinate (coincident points: copies of one point
 * deviate from their computed mean by the rounding of that mean, not by exactly 0).
 */
#ifndef PORIENT_CONDITIONING_H
#define PORIENT_CONDITIONING_H

#include <math.h>
#include <stddef.h>

#include "internal.h"
#include "porient/common.h"

/* x̃ = s (x − c) of an image (2D) and of object space (3D) */
typedef struct poi_cond2 {
    double s, c[2];
} poi_cond2;

typedef struct poi_cond3 {
    double s, c[3];
} poi_cond3;

#define POI_COND_MEAN 1     /* spread = mean distance √e instead of RMS distance √e */
#define POI_COND_SKIP_INF 2 /* leave out points at infinity (else PO_EDEGENERATE) */
#define POI_COND_TOL 1e-12  /* spread ≤ POI_COND_TOL · max|c_k|: degenerate */

/*
 * Two-pass conditioning (centroid, then the spread about it: no cancellation) of
 * homogeneous points, n×3 (2D) or n×4 (3D). A point is at infinity when its last
 * coordinate is at most 1e-12 of its largest other one. The values must be finite (the
 * callers check them once, before: a NaN makes its point one at infinity, an infinity
 * leaves no spread). Returns PO_EDEGENERATE (a point at infinity without
 * POI_COND_SKIP_INF; no spread), PO_ETOOFEW (no finite point); c untouched on error.
 * Allocates nothing. With idx (not NULL) the 3D points are X + 4·idx[i], i < n: a subset.
 */
po_status poi_cond2_points(size_t n, const double *x, int flags, poi_cond2 *c);
po_status poi_cond3_points(size_t n, const double *X, const size_t *idx, int flags,
                           poi_cond3 *c);

/*
 * The same for Euclidean image points (u, v) at u + stride·j, j = idx[i] (or i when idx is
 * NULL), i < n; with POI_COND_SKIP_INF a point that is not finite is left out (the robust
 * models store points at infinity as NaN), else it gives PO_EDEGENERATE.
 */
po_status poi_cond2_euclid(size_t n, const double *u, size_t stride, const size_t *idx,
                           int flags, poi_cond2 *c);

/*
 * The scale of n points (dimension e) about their centroid c from their summed spread,
 * Σ|x − c|² (RMS) or, with POI_COND_MEAN, Σ|x − c|: s = √(e n / Σ|x − c|²) or √e n / Σ|x − c|,
 * for a caller that sums the spread in a pass of its own (the 8-point F); PO_EDEGENERATE
 * when the spread is at most POI_COND_TOL of c's largest coordinate.
 */
po_status poi_cond_scale(int e, int flags, size_t n, double sum, const double *c, double *s);

/* RMS conditioning of the foot points of n image lines (the point of l nearest the origin);
 * lines at infinity are left out; PO_ETOOFEW with fewer than two feet */
po_status poi_cond2_lines(size_t n, const double *l, poi_cond2 *c);

/* RMS conditioning of np homogeneous points (w ≠ 0) together with the 2m end points of m
 * segments (xa, ya, xb, yb: m×4, Euclidean) */
po_status poi_cond2_segments(size_t np, const double *x, size_t m, const double *seg,
                             poi_cond2 *c);

/*
 * Streaming RMS conditioning, one pass, for the callers that fuse it into a pass of their
 * own (the DLTs): sums shifted by the first point, so that the variance Σ|d|² − n|d̄|² does
 * not cancel. Degenerate when that variance is below 1e-24 of Σ|d|² (no spread the sums
 * can resolve). Add Euclidean points of dimension e (the same e for every point).
 */
typedef struct poi_cond_acc {
    size_t n;
    double o[3], m[3], ss;
} poi_cond_acc;

static inline void poi_cond_acc_init(poi_cond_acc *a)
{
    int k;
    a->n = 0;
    a->ss = 0.0;
    for (k = 0; k < 3; k++)
        a->o[k] = a->m[k] = 0.0;
}

static inline void poi_cond_acc_add(poi_cond_acc *a, int e, const double *p)
{
    double q = 0.0;
    int k;
    if (a->n == 0)
        for (k = 0; k < e; k++)
            a->o[k] = p[k];
    for (k = 0; k < e; k++) {
        double d = p[k] - a->o[k];
        a->m[k] += d;
        q += d * d;
    }
    /* |d|² first, then one addition to the sum: the rounding of the DLTs' own sums before
     * they shared this accumulator (their scales bit for bit as before), and one step of
     * the loop-carried chain per point instead of e */
    a->ss += q;
    a->n++;
}

/* the conditioning of the points added; PO_EDEGENERATE if none or no spread */
po_status poi_cond_acc_finish2(const poi_cond_acc *a, poi_cond2 *c);
po_status poi_cond_acc_finish3(const poi_cond_acc *a, poi_cond3 *c);

/* 1 if the homogeneous p of dimension dim (3 or 4) lies at infinity: its last coordinate is
 * at most 1e-12 of its largest other one (or not a number) */
static inline int poi_cond_at_infinity(const double *p, int dim)
{
    double w = fabs(p[dim - 1]);
    int k;
    if (!(w > 0.0))
        return 1;
    for (k = 0; k + 1 < dim; k++) /* |w| > 1e-12 max|p_k|, without a call to fmax */
        if (!(w > POI_TOL_INFINITY * fabs(p[k])))
            return 1;
    return 0;
}

/* foot point of the image line l on the normal through the origin; 0 for the line at
 * infinity (normal below 1e-12 of l3) */
static inline int poi_line_foot2(const double l[3], double e[2])
{
    double n2 = l[0] * l[0] + l[1] * l[1];
    if (!(n2 > 1e-24 * l[2] * l[2]) || !(n2 > 0.0))
        return 0;
    e[0] = -l[0] * l[2] / n2;
    e[1] = -l[1] * l[2] / n2;
    return 1;
}

/* the point of the object line L = (d; m) nearest the origin, d × m / ‖d‖²; 0 for a line at
 * infinity (‖d‖ below 1e-12 of ‖m‖) */
static inline int poi_line_foot3(const double L[6], double e[3])
{
    double d2 = L[0] * L[0] + L[1] * L[1] + L[2] * L[2], t[3];
    double m2 = L[3] * L[3] + L[4] * L[4] + L[5] * L[5];
    int k;
    if (!(d2 > 1e-24 * m2) || !(d2 > 0.0))
        return 0;
    t[0] = L[1] * L[5] - L[2] * L[4];
    t[1] = L[2] * L[3] - L[0] * L[5];
    t[2] = L[0] * L[4] - L[1] * L[3];
    for (k = 0; k < 3; k++)
        e[k] = t[k] / d2;
    return 1;
}

/* x̃ = T x of a finite homogeneous image point, Euclidean (w̃ = 1); w = 1 needs no division,
 * and any other w one (the hot loops of the 8-point F and the trifocal rows) */
static inline void poi_cond2_apply(const poi_cond2 *c, const double x[3], double y[3])
{
    double u, v;
    if (x[2] == 1.0) {
        u = x[0];
        v = x[1];
    } else {
        double iw = 1.0 / x[2];
        u = x[0] * iw;
        v = x[1] * iw;
    }
    y[0] = c->s * (u - c->c[0]);
    y[1] = c->s * (v - c->c[1]);
    y[2] = 1.0;
}

/*
 * The same as s x/w − s c (the matrix T applied as it stands), for the trifocal estimates:
 * their Levenberg–Marquardt iterations stop after a number of steps that depends on the last
 * bit of the conditioned points (measured on the bench scene: 42 instead of 29 steps, 1.4×
 * the time, with s (x/w − c)), so they keep the rounding they were tuned with.
 */
static inline void poi_cond2_apply_affine(const poi_cond2 *c, const double x[3], double y[3])
{
    double t0 = -c->s * c->c[0], t1 = -c->s * c->c[1];
    y[0] = c->s * x[0] / x[2] + t0;
    y[1] = c->s * x[1] / x[2] + t1;
    y[2] = 1.0;
}

/* ũ = s (u − c) of a Euclidean image point */
static inline void poi_cond2_apply_euclid(const poi_cond2 *c, const double u[2], double y[2])
{
    double y0 = c->s * (u[0] - c->c[0]), y1 = c->s * (u[1] - c->c[1]);
    y[0] = y0;
    y[1] = y1;
}

/* l̃ = T⁻ᵀ l = (l1/s, l2/s, l3 + c1 l1 + c2 l2), not normalised: l̃ᵀ x̃ = lᵀ x */
static inline void poi_cond2_apply_line(const poi_cond2 *c, const double l[3], double y[3])
{
    double y2 = c->c[0] * l[0] + c->c[1] * l[1] + l[2];
    y[0] = l[0] / c->s;
    y[1] = l[1] / c->s;
    y[2] = y2;
}

/* X̃ = s (X/w − c), w̃ = 1, of a finite homogeneous object point */
static inline void poi_cond3_apply(const poi_cond3 *c, const double X[4], double Y[4])
{
    double iw = 1.0 / X[3];
    int k;
    for (k = 0; k < 3; k++)
        Y[k] = c->s * (X[k] * iw - c->c[k]);
    Y[3] = 1.0;
}

/* the object line L = (d; m) (Plücker) under X ↦ s (X − c): (d; s (m − c × d)), not
 * normalised */
static inline void poi_cond3_apply_line(const poi_cond3 *c, const double L[6], double Y[6])
{
    double t[3];
    int k;
    t[0] = c->c[1] * L[2] - c->c[2] * L[1];
    t[1] = c->c[2] * L[0] - c->c[0] * L[2];
    t[2] = c->c[0] * L[1] - c->c[1] * L[0];
    for (k = 0; k < 3; k++) {
        Y[k] = L[k];
        Y[3 + k] = c->s * (L[3 + k] - t[k]);
    }
}

/* the matrix T = [s 0 −s c1; 0 s −s c2; 0 0 1] and its inverse [1/s 0 c1; 0 1/s c2; 0 0 1],
 * row-major */
void poi_cond2_matrix(const poi_cond2 *c, double T[9]);
void poi_cond2_inverse(const poi_cond2 *c, double Ti[9]);

/* P = T⁻¹ P̃ S for the image conditioning T and the object conditioning S, so that
 * P X ≅ T⁻¹ P̃ X̃; not normalised; P may alias Pc */
void poi_uncondition_P(const poi_cond2 *t, const poi_cond3 *S, const double Pc[12],
                       double P[12]);

/*
 * F = T1ᵀ F̃ T2: undoes the conditioning of image 1 (c1) and image 2 (c2), so that
 * x1ᵀ F x2 = x̃1ᵀ F̃ x̃2; the sparse product (T has five nonzero entries), not two 3×3
 * matmuls, inline for the robust sampler (three roots a sample); F may alias Fc.
 */
static inline void poi_uncondition_F(const poi_cond2 *c1, const poi_cond2 *c2,
                                     const double Fc[9], double F[9])
{
    double G[9];
    int i;
    for (i = 0; i < 3; i++) { /* G = F̃ T2 */
        G[3 * i] = c2->s * Fc[3 * i];
        G[3 * i + 1] = c2->s * Fc[3 * i + 1];
        G[3 * i + 2] = Fc[3 * i + 2] - c2->c[0] * G[3 * i] - c2->c[1] * G[3 * i + 1];
    }
    for (i = 0; i < 3; i++) { /* F = T1ᵀ G */
        F[i] = c1->s * G[i];
        F[3 + i] = c1->s * G[3 + i];
        F[6 + i] = G[6 + i] - c1->c[0] * F[i] - c1->c[1] * F[3 + i];
    }
}

/* F̃ = T1⁻ᵀ F T2⁻¹, the inverse of poi_uncondition_F (F in conditioned coordinates) */
void poi_condition_F(const poi_cond2 *c1, const poi_cond2 *c2, const double F[9],
                     double Fc[9]);

/* H = T1⁻¹ H̃ T2 for x1 ≅ H x2 (image 1 conditioned by c1, image 2 by c2), so that
 * x̃1 ≅ H̃ x̃2; and its inverse H̃ = T1 H T2⁻¹ */
void poi_uncondition_H(const poi_cond2 *c1, const poi_cond2 *c2, const double Hc[9],
                       double H[9]);
void poi_condition_H(const poi_cond2 *c1, const poi_cond2 *c2, const double H[9],
                     double Hc[9]);

/* T = T̃ ×1 C1ᵀ ×2 C2⁻¹ ×3 C3⁻¹ (EN §6.2: the conditioning of the three images undone),
 * not normalised; T must not alias Tc */
void poi_uncondition_T(const poi_cond2 c[3], const double Tc[27], double T[27]);

#endif /* PORIENT_CONDITIONING_H */
