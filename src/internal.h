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

/* Determinant of the 4×4 matrix whose rows (or columns) are a, b, c, d. */
double poi_det4(const double a[4], const double b[4], const double c[4], const double d[4]);

#endif /* PORIENT_INTERNAL_H */
