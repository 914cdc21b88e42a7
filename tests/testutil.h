/*
 * Test helpers: double and up-to-scale assertions that print both values (Debian's
 * CMocka 1.1.5 has only a float-casting assert_float_equal).
 */
#ifndef PORIENT_TESTUTIL_H
#define PORIENT_TESTUTIL_H

#include <math.h>
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>

#include <cmocka.h>

/* |a − b| ≤ tol */
#define assert_near(a, b, tol) tu_assert_near((a), (b), (tol), #a, #b, __FILE__, __LINE__)
/* |a − b| ≤ tol · max(|a|, |b|, tiny) */
#define assert_rel(a, b, tol) tu_assert_rel((a), (b), (tol), #a, #b, __FILE__, __LINE__)
/* elementwise |a_i − b_i| ≤ tol */
#define assert_vec_near(a, b, n, tol) tu_assert_vec_near((a), (b), (n), (tol), #a, #b, __FILE__, __LINE__)
/* a ≅ b up to a nonzero scale (either sign): ‖â ∓ b̂‖ ≤ tol with unit-normalised â, b̂ */
#define assert_up_to_scale(a, b, n, tol) tu_assert_up_to_scale((a), (b), (n), (tol), #a, #b, __FILE__, __LINE__)

void tu_assert_near(double a, double b, double tol, const char *sa, const char *sb,
                    const char *file, int line);
void tu_assert_rel(double a, double b, double tol, const char *sa, const char *sb,
                   const char *file, int line);
void tu_assert_vec_near(const double *a, const double *b, size_t n, double tol, const char *sa,
                        const char *sb, const char *file, int line);
void tu_assert_up_to_scale(const double *a, const double *b, size_t n, double tol,
                           const char *sa, const char *sb, const char *file, int line);
/* the scale-free distance used by assert_up_to_scale (in [0, √2]) */
double tu_scale_free_dist(const double *a, const double *b, size_t n);

/* ---- small 3×3 linear algebra of the tests' own (independent of the library) ---- */

void tu_mat3_mul(const double A[9], const double B[9], double C[9]); /* C = A B */
void tu_mat3_transpose(const double A[9], double At[9]);
void tu_mat3_vec(const double A[9], const double x[3], double y[3]); /* y = A x */
double tu_det3(const double M[9]);
void tu_inv3(const double M[9], double Mi[9]); /* by the adjugate; M must be regular */

/*
 * The test's own SVD reference (independent of the library and its LAPACK): one-sided
 * (Hestenes) Jacobi on the columns of the row-major m×n A (n ≤ TU_SVD_MAXN, any m ≥ 1), the
 * accuracy of a backward-stable SVD of A itself. s: n singular values, descending; Vt (n×n,
 * may be NULL): row k the unit right singular vector of s[k]. Allocates m×n doubles.
 */
#define TU_SVD_MAXN 27
void tu_svd(size_t m, int n, const double *A, double *s, double *Vt);

/* The 8-point reference (issue 12 §2): Hartley's conditioning of po_fundamental_8pt (centroid,
 * MEAN distance √2), the rows (x̃1 ⊗ x̃2)ᵀ solved by tu_svd (the SVD of A itself), rank 2
 * by the nearest singular matrix, F = T1ᵀ F̃ T2 (x1ᵀ F x2 = 0). n ≥ 8, any n. */
void tu_svd_8pt(size_t n, const double *x1, const double *x2, double F[9]);

/*
 * Replace the last of n correspondences (n×3, w = 1) by an exact one `far` times farther from
 * the centroid than the mean distance, in image 1 (which & 1), image 2 (which & 2) or both:
 * x1 on a ray at `angle` from the centroid (0.3 times the mean distance when not far), x2 on
 * its epipolar line Fᵀ x1 at the foot from the centroid, then along the line when far.
 */
/* the largest |v_i|; for a rounding floor of errors measured in pixels: ε of the coordinates */
double tu_absmax(const double *v, size_t n);

void tu_far_correspondence(size_t n, double *x1, double *x2, const double F[9], double far,
                           int which, double angle);

/* RMS of po_sampson_distance over n correspondences (n×3 each), x1ᵀ F x2 = 0; fails the test
 * when a distance is refused */
double tu_sampson_rms(const double F[9], size_t n, const double *x1, const double *x2);

/* ---- seeded synthetic scenes (shared by all test files) ---- */

typedef struct tu_rng {
    unsigned long long s;
} tu_rng;

void tu_seed(tu_rng *r, unsigned long long seed);
double tu_uniform(tu_rng *r, double lo, double hi); /* uniform in [lo, hi) */
double tu_gauss(tu_rng *r);                         /* standard normal */
void tu_random_rotation(tu_rng *r, double R[9]);    /* uniform proper rotation */
/* K with c in [500, 1500], skew s, aspect m and principal point near (320, 240) */
void tu_random_K(tu_rng *r, double K[9]);
/* P = K R [I | −X0], computed directly (independent of the library's composer) */
void tu_compose(const double K[9], const double R[9], const double X0[3], double P[12]);
/* A camera at X0 looking at the point target (R world→camera, +z forward). */
void tu_look_at(const double X0[3], const double target[3], double roll, double R[9]);
/* n homogeneous points (n×4, last coordinate 1) uniform in the box c ± h */
void tu_random_points(tu_rng *r, size_t n, const double c[3], const double h[3], double *X);
/* x = P X (n×3, homogeneous, normalised to w = 1); noise σ (pixels) added if sigma > 0 */
void tu_project(const double P[12], size_t n, const double *X, double sigma, tu_rng *r,
                double *x);
/* reprojection RMS (pixels) of n points through P against observed x (n×3) */
double tu_reproj_rms(const double P[12], size_t n, const double *X, const double *x);

/* ---- data files ---- */

/* path of a file below tests/data (PORIENT_TEST_DATA, set by meson); static buffer */
const char *tu_data_path(const char *rel);
/* read whitespace-separated doubles of a text file; returns count, −1 on error; *out
 * malloc'ed (free it) */
long tu_read_doubles(const char *path, double **out);
/* the whole file into a malloc'ed, NUL-terminated buffer (free it); *len its length
 * without the NUL; fails the test if the file cannot be read */
char *tu_slurp(const char *path, size_t *len);
/* a double from random bits, finite (any exponent, subnormals, ±0 included) */
double tu_random_double(tu_rng *r);

/* ---- shared by the tests of several parts (each copied them before) ---- */

/* the doubles of tests/data/REL (tu_read_doubles), failing the test if there are none;
 * malloc'ed (free it), *n their count */
double *tu_read_data(const char *rel, long *n);
/* a VGG nview file below tests/data ('*' for "not seen": -1): up to maxrows rows of
 * nviews indices into idx (row-major); returns the rows read */
long tu_read_nview(const char *rel, int nviews, int *idx, long maxrows);
/* the median of v[0..n) (n ≥ 1), sorting v in place */
double tu_median(double *v, size_t n);
/* max |A_k − B_k| of two rotations (3×3) */
double tu_rot_dist(const double A[9], const double B[9]);
/* the Euclidean distance of two 3-vectors */
double tu_vec_dist(const double *a, const double *b);
/* view v (0..10) of VGG Corridor: its corners seen with their 3D points as x (m×3) and X
 * (m×4), at most maxp; its segments as lines l (ml×3, the join of the end points) with two
 * 3D points of their line as YZ (ml×8: Y then Z), at most maxl */
void tu_corridor_view(int v, size_t maxp, size_t maxl, double *x, double *X, double *l,
                      double *YZ, size_t *m, size_t *ml);

#endif
