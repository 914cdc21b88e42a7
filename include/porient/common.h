/*
 * porient — photogrammetric orientation procedures (Förstner, "New Orientation
 * Procedures"). Common definitions: export macro, status codes, version.
 *
 * Conventions used by every part (see README.md and DESIGN notes):
 *  - matrices are double arrays in row-major order: P[12] is 3×4, K, R, F, E are 3×3,
 *    the trifocal tensor T[27] holds T(i,j,k) at 9i + 3j + k;
 *  - point sets are a count n followed by n rows: image points n×3 and object
 *    points n×4 (homogeneous), image lines n×3, 3D lines n×6 (Plücker);
 *  - functions that can fail return po_status; on error the outputs are left untouched;
 *  - a count n of rows larger than any array can hold (n > SIZE_MAX / 64) is PO_EINVAL
 *    wherever a function takes one: no size computed from n ever wraps around;
 *  - no global state, no locale dependence, no printing, reentrant and thread-safe.
 */
#ifndef PORIENT_COMMON_H
#define PORIENT_COMMON_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

#if defined(_WIN32) && defined(PORIENT_BUILDING_DLL)
#define PO_API __declspec(dllexport)
#elif defined(__GNUC__) && __GNUC__ >= 4
#define PO_API __attribute__((visibility("default")))
#else
#define PO_API
#endif

/* Version of this header; po_version() gives that of the library linked. */
#define PO_VERSION_MAJOR 0
#define PO_VERSION_MINOR 1
#define PO_VERSION_PATCH 0

/**
 * Status codes. The values are stable and append-only: a code once released never
 * changes its number or meaning. PO_OK is 0, every error is positive.
 */
typedef enum po_status {
    PO_OK = 0,              /* success */
    PO_EINVAL = 1,          /* invalid argument: NULL pointer, bad size or option */
    PO_ENONFINITE = 2,      /* NaN or Inf in the input, or a result that would overflow */
    PO_ETOOFEW = 3,         /* fewer observations than the method needs */
    PO_EDEGENERATE = 4,     /* degenerate or critical configuration */
    PO_ENOCONVERGE = 5,     /* an iteration did not converge */
    PO_ENOMEM = 6,          /* out of memory */
    PO_ELAPACK = 7,         /* LAPACK (or the built-in kernel) failed */
    PO_EPARSE = 8,          /* malformed input text */
    PO_EIO = 9,             /* input/output error */
    PO_ECHEIRALITY = 10,    /* no solution puts a clear majority of points in front */
    PO_ECANCELLED = 11,     /* stopped by the caller's callback */
    PO_EWORKSPACE = 12,     /* caller-provided workspace too small */
    PO_EUNSUPPORTED = 13    /* feature not available in this build */
} po_status;

/**
 * A short English description of a status code. Never returns NULL: an unknown
 * code gives "unknown status code". The string is static; do not free it.
 */
PO_API const char *po_strerror(po_status status);

/** The library's version as "MAJOR.MINOR.PATCH" (a static string). */
PO_API const char *po_version(void);

#ifdef __cplusplus
}
#endif

#endif /* PORIENT_COMMON_H */
