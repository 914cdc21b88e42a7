/*
 * Private helpers shared by the source files. Nothing here is exported: internal
 * functions with external linkage carry the prefix poi_ (porient internal), so the
 * static library cannot clash with a caller's names.
 */
#ifndef PORIENT_INTERNAL_H
#define PORIENT_INTERNAL_H

#include <math.h>
#include <stddef.h>

#include "porient/common.h"

/*
 * Relative tolerances, one name per meaning (each compares a quantity with the magnitudes it
 * was computed from, so that it holds at any scale of the data). All are 1e-12: about 10⁴
 * ulps, above the rounding of the small products and decompositions they judge, far below
 * any quantity of a valid configuration.
 */
#define POI_TOL_RANK 1e-12     /* σ_k ≤ POI_TOL_RANK σ_1 (or λ): the rank is below k */
#define POI_TOL_INFINITY 1e-12 /* |w| ≤ POI_TOL_INFINITY |x|: a homogeneous point at infinity */
#define POI_TOL_SINGULAR 1e-12 /* |det M| ≤ POI_TOL_SINGULAR ‖M‖³ (3×3): M is singular */
#define POI_TOL_VANISH 1e-12   /* ≤ POI_TOL_VANISH × the sum of the magnitudes of its terms: the
                                * result of a cancellation is zero (a line through nothing) */

/*
 * Build configuration for embedded users (meson options set these macros):
 * PORIENT_NO_MALLOC compiles out every malloc/free (functions that need memory then take a
 * caller-provided workspace only and return PO_EUNSUPPORTED without one);
 * PORIENT_NO_STDIO compiles out the FILE*-based conveniences (parse from memory instead).
 * Use only poi_malloc/poi_free below, never malloc directly, so the no-malloc build holds.
 */
#ifdef PORIENT_NO_MALLOC
#define POI_HAVE_MALLOC 0
#define poi_malloc(n) ((void *)0)
#define poi_free(p) ((void)(p))
#else
#include <stdlib.h>
#define POI_HAVE_MALLOC 1
#define poi_malloc(n) malloc(n)
#define poi_free(p) free(p)
#endif
#ifdef PORIENT_NO_STDIO
#define POI_HAVE_STDIO 0
#else
#define POI_HAVE_STDIO 1
#endif

/*
 * 1 if n rows (of at most 8 doubles: points, lines, Plücker lines, point pairs) can be an
 * array in memory. A caller's count beyond is a bad size, refused with PO_EINVAL before any
 * size is computed from it, so that no 3·n or 8·n below wraps around.
 */
static inline int poi_count_ok(size_t n)
{
    return n <= (size_t)-1 / (8 * sizeof(double));
}

/* 1 if all n values are finite (no NaN, no Inf). */
static inline int poi_finite(const double *v, size_t n)
{
    size_t i;
    for (i = 0; i < n; i++)
        if (!isfinite(v[i]))
            return 0;
    return 1;
}

static inline double poi_dot3(const double a[3], const double b[3])
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

static inline double poi_dot4(const double a[4], const double b[4])
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3];
}

static inline void poi_cross3(const double a[3], const double b[3], double c[3])
{
    double c0 = a[1] * b[2] - a[2] * b[1];
    double c1 = a[2] * b[0] - a[0] * b[2];
    double c2 = a[0] * b[1] - a[1] * b[0];
    c[0] = c0;
    c[1] = c1;
    c[2] = c2;
}

static inline double poi_norm(const double *v, size_t n)
{
    /* scaled 2-norm: no overflow for large homogeneous vectors */
    double scale = 0.0, ssq = 1.0;
    size_t i;
    for (i = 0; i < n; i++) {
        double a = fabs(v[i]);
        if (!(a <= 0.0)) { /* not a > 0, which is false for NaN and dropped it: a NaN goes
                            * into ssq (scale < NaN is false), and so the norm is NaN */
            if (scale < a) {
                ssq = 1.0 + ssq * (scale / a) * (scale / a);
                scale = a;
            } else {
                ssq += (a / scale) * (a / scale);
            }
        }
    }
    return scale * sqrt(ssq);
}

/* C = A B for row-major A (m×k), B (k×n); C may not alias A or B. */
static inline void poi_matmul(size_t m, size_t k, size_t n, const double *A, const double *B,
                              double *C)
{
    size_t i, j, l;
    for (i = 0; i < m; i++)
        for (j = 0; j < n; j++) {
            double s = 0.0;
            for (l = 0; l < k; l++)
                s += A[i * k + l] * B[l * n + j];
            C[i * n + j] = s;
        }
}

static inline double poi_det3(const double M[9])
{
    return M[0] * (M[4] * M[8] - M[5] * M[7]) - M[1] * (M[3] * M[8] - M[5] * M[6]) +
           M[2] * (M[3] * M[7] - M[4] * M[6]);
}

/* Adjugate (transposed cofactor matrix) of a 3×3 matrix: adj(M) M = det(M) I. */
static inline void poi_adj3(const double M[9], double A[9])
{
    A[0] = M[4] * M[8] - M[5] * M[7];
    A[1] = M[2] * M[7] - M[1] * M[8];
    A[2] = M[1] * M[5] - M[2] * M[4];
    A[3] = M[5] * M[6] - M[3] * M[8];
    A[4] = M[0] * M[8] - M[2] * M[6];
    A[5] = M[2] * M[3] - M[0] * M[5];
    A[6] = M[3] * M[7] - M[4] * M[6];
    A[7] = M[1] * M[6] - M[0] * M[7];
    A[8] = M[0] * M[4] - M[1] * M[3];
}

/* ---- small fixed-size kernels: one copy each, shared by the estimators ---- */

static inline double poi_sq(double a)
{
    return a * a;
}

static inline void poi_transpose3(const double A[9], double At[9])
{
    int i, j;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            At[3 * j + i] = A[3 * i + j];
}

/* y = M x and y = Mᵀ x for a row-major 3×3 M; y may not alias x */
static inline void poi_matvec3(const double M[9], const double x[3], double y[3])
{
    y[0] = M[0] * x[0] + M[1] * x[1] + M[2] * x[2];
    y[1] = M[3] * x[0] + M[4] * x[1] + M[5] * x[2];
    y[2] = M[6] * x[0] + M[7] * x[1] + M[8] * x[2];
}

static inline void poi_matTvec3(const double M[9], const double x[3], double y[3])
{
    y[0] = M[0] * x[0] + M[3] * x[1] + M[6] * x[2];
    y[1] = M[1] * x[0] + M[4] * x[1] + M[7] * x[2];
    y[2] = M[2] * x[0] + M[5] * x[1] + M[8] * x[2];
}

/* aᵀ M b for a 3×3 M, summed as aᵀ (M b) */
static inline double poi_bilinear3(const double a[3], const double M[9], const double b[3])
{
    return a[0] * poi_dot3(M, b) + a[1] * poi_dot3(M + 3, b) + a[2] * poi_dot3(M + 6, b);
}

/* S(x) y = x × y (EN §5.1 S_T, DE §4.1 S_X); S may alias x */
static inline void poi_skew3(const double x[3], double S[9])
{
    double x0 = x[0], x1 = x[1], x2 = x[2];
    S[0] = 0;   S[1] = -x2; S[2] = x1;
    S[3] = x2;  S[4] = 0;   S[5] = -x0;
    S[6] = -x1; S[7] = x0;  S[8] = 0;
}

/*
 * Mi = M⁻¹ by the adjugate. Returns 0 (Mi undefined) when M is singular relative to its
 * size, |det M| ≤ rtol ‖M‖_F³ (Hadamard: |det M| ≤ ‖M‖_F³; rtol = 0 refuses only det = 0),
 * or when det M or an entry of Mi is not finite (NaN input, overflow).
 */
static inline int poi_inv3(const double M[9], double Mi[9], double rtol)
{
    double A[9], d = poi_det3(M), tol = 0.0;
    int i;
    if (rtol > 0.0)
        tol = rtol * pow(poi_norm(M, 9), 3.0);
    if (!(fabs(d) > tol) || !isfinite(d))
        return 0;
    poi_adj3(M, A);
    for (i = 0; i < 9; i++)
        Mi[i] = A[i] / d;
    return poi_finite(Mi, 9);
}

/*
 * The library's sign rule for a vector or matrix defined up to sign (F, E, epipoles):
 * −1.0 if the first entry of largest magnitude is negative, else 1.0 (also for v = 0).
 */
static inline double poi_sign_of_largest(const double *v, size_t n)
{
    size_t i, m = 0;
    for (i = 1; i < n; i++)
        if (fabs(v[i]) > fabs(v[m]))
            m = i;
    return v[m] < 0.0 ? -1.0 : 1.0;
}

/* v := v / ‖v‖ (the overflow-safe poi_norm); returns ‖v‖ and leaves v = 0 unchanged */
static inline double poi_scale_unit(double *v, size_t n)
{
    double s = poi_norm(v, n);
    size_t i;
    if (s > 0.0)
        for (i = 0; i < n; i++)
            v[i] /= s;
    return s;
}

/*
 * u0, u1: an orthonormal basis of the plane orthogonal to the unit 3-vector m (the null
 * space of mᵀ): u0 = m × e_k / ‖·‖ with e_k the axis of the smallest |m_k| (the first of
 * equal ones; the least parallel to m, so the cross product is far from 0), u1 = m × u0
 * (unit as m is). The one copy behind the tests of uncertain relations, the line DLT, the
 * algebraic trifocal estimate and the base basis of the relative orientation's covariance.
 */
static inline void poi_complement3(const double m[3], double u0[3], double u1[3])
{
    double e[3] = {0.0, 0.0, 0.0};
    int i, k = 0;
    for (i = 1; i < 3; i++)
        if (fabs(m[i]) < fabs(m[k]))
            k = i;
    e[k] = 1.0;
    poi_cross3(m, e, u0);
    poi_scale_unit(u0, 3);
    poi_cross3(m, u0, u1);
}

/*
 * R = exp(S(r)) = I + a S + b S², a = sin θ / θ, b = (1 − cos θ) / θ², θ = ‖r‖ (Rodrigues).
 * Below θ = 1e-4 both by their series to θ⁴ (truncation < 1e-28): (1 − cos θ) / θ² would
 * lose half its digits there. Behind po_rotation_from_axis_angle.
 */
static inline void poi_rotation_exp(const double r[3], double R[9])
{
    double t2 = r[0] * r[0] + r[1] * r[1] + r[2] * r[2], a, b, S[9], S2[9];
    int i;
    if (t2 < 1e-8) {
        /* series: sin θ/θ = 1 − θ²/6 + θ⁴/120, (1 − cos θ)/θ² = 1/2 − θ²/24 + θ⁴/720 */
        a = 1.0 - t2 / 6.0 + t2 * t2 / 120.0;
        b = 0.5 - t2 / 24.0 + t2 * t2 / 720.0;
    } else {
        double t = sqrt(t2);
        a = sin(t) / t;
        b = (1.0 - cos(t)) / t2;
    }
    poi_skew3(r, S);
    poi_matmul(3, 3, 3, S, S, S2);
    for (i = 0; i < 9; i++)
        R[i] = (i % 4 == 0 ? 1.0 : 0.0) + a * S[i] + b * S2[i];
}

/*
 * The weights w[0 .. n-1] of a weighted estimate (the robust refits' covariances): finite
 * (else PO_ENONFINITE) and ≥ 0 (else PO_EINVAL); their sum into *sum and the number of
 * positive ones into *npos.
 */
static inline po_status poi_weights_check(size_t n, const double *w, double *sum,
                                          size_t *npos)
{
    size_t i, k = 0;
    double sw = 0.0;
    if (!poi_finite(w, n))
        return PO_ENONFINITE;
    for (i = 0; i < n; i++) {
        if (w[i] < 0.0)
            return PO_EINVAL;
        sw += w[i];
        k += w[i] > 0.0;
    }
    *sum = sw;
    *npos = k;
    return PO_OK;
}

/* Determinant of the 4×4 matrix whose rows (or columns) are a, b, c, d. */
double poi_det4(const double a[4], const double b[4], const double c[4], const double d[4]);

#endif /* PORIENT_INTERNAL_H */
