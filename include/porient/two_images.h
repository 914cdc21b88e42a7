/*
 * EN §5 ("Two images"), DE §4: the fundamental matrix of an image pair —
 * from the projection matrices, from the orientation parameters, from 7 or ≥ 8 point
 * correspondences — its epipoles and epipolar lines, canonical cameras, residuals of a
 * correspondence, and the two principal distances from F (Bougnoux).
 *
 * Convention (DE (17), EN (3)): x1ᵀ F x2 = 0 for corresponding points x1 in
 * image 1 and x2 in image 2; the epipolar line of x2 in image 1 is l1 = F x2, that of x1 in
 * image 2 is l2 = Fᵀ x1. This F is the TRANSPOSE of the one of Hartley & Zisserman and of
 * OpenCV (x2ᵀ F_cv x1 = 0): F_cv = Fᵀ.
 *
 * Matrices are row-major (P[12] 3×4, F[9] 3×3), image points homogeneous 3-vectors or n×3
 * rows. None of these functions allocates; all are reentrant. On error every output is
 * left untouched.
 */
#ifndef PORIENT_TWO_IMAGES_H
#define PORIENT_TWO_IMAGES_H

#include "porient/common.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---- EN §5.1: geometry of the image pair ---- */

/**
 * Fundamental matrix of two cameras by the determinant form of EN §5.1 (DE (19)): with the rows
 * 1, 2, 3 of P1 and 4, 5, 6 of P2, F_ij = |two rows of P1 ; two rows of P2| (4×4
 * determinants), the rows of P1 being (2,3), (3,1), (1,2) for i = 1, 2, 3 and those of P2
 * (5,6), (6,4), (4,5) for j = 1, 2, 3. Valid for any two cameras with distinct centres
 * (finite or not); x1ᵀ F x2 = 0. F is the transpose of Hartley & Zisserman's / OpenCV's.
 *
 * P1, P2  3×4 projection matrices
 * F       out: 3×3, scaled to unit Frobenius norm (sign as given by the determinants)
 * returns PO_OK, PO_EINVAL (NULL), PO_ENONFINITE, PO_EDEGENERATE (F = 0: equal centres or
 *         a camera of rank < 3).
 */
PO_API po_status po_fundamental_from_projections(const double P1[12], const double P2[12],
                                                 double F[9]);

/**
 * Fundamental matrix from the orientation parameters, EN (3) / DE §4.1:
 * F = K1⁻ᵀ R1 S(T) R2ᵀ K2⁻¹ for the cameras P1 = K1 R1 [I | 0] and P2 = K2 R2 [I | −T]
 * (R world→camera, T the base: the centre of camera 2 minus that of camera 1, in object
 * coordinates). x1ᵀ F x2 = 0; OpenCV's F is the transpose.
 *
 * K1, K2  3×3 calibration matrices (invertible, not necessarily upper triangular)
 * R1, R2  3×3 rotations
 * T       base vector (any nonzero length)
 * F       out: 3×3, unit Frobenius norm, sign as the formula gives
 * returns PO_OK, PO_EINVAL (NULL), PO_ENONFINITE, PO_EDEGENERATE (K singular or T = 0).
 */
PO_API po_status po_fundamental_from_orientation(const double K1[9], const double R1[9],
                                                 const double K2[9], const double R2[9],
                                                 const double T[3], double F[9]);

/**
 * Epipoles of F as its null vectors: e1 in image 1 with e1ᵀ F = 0 (all epipolar lines
 * l1 = F x2 pass through it; the image of the second centre, EN §5.1's e'_2) and e2 in image 2
 * with F e2 = 0 (EN §5.1's e''_1). (EN §5.1 prints "F e'_2 = 0, Fᵀ e''_1 = 0", which
 * contradicts l1 = F x2; we follow DE (17).) In OpenCV's transposed convention e1 is the
 * right and e2 the left null vector.
 *
 * F       3×3 of rank 2 (a full-rank F is treated as its nearest rank-2 matrix)
 * e1, e2  out: unit 3-vectors (either may be NULL), sign: last coordinate ≥ 0
 * returns PO_OK, PO_EINVAL (NULL F), PO_ENONFINITE, PO_EDEGENERATE (rank of F < 2), PO_ELAPACK.
 */
PO_API po_status po_epipoles_from_fundamental(const double F[9], double e1[3], double e2[3]);

/**
 * Epipoles as the images of the projection centres, EN §5.1: with X01 = 1∩2∩3 and
 * X02 = 4∩5∩6 (the centres as 4×4 cofactors of the rows), e1 = P1 X02 =
 * (|1,4,5,6|, |2,4,5,6|, |3,4,5,6|)ᵀ in image 1 and e2 = P2 X01 = (|4,1,2,3|, |5,1,2,3|,
 * |6,1,2,3|)ᵀ in image 2. (EN §5.1 prints these two determinant lists under each other's
 * names; the definitions e'_2 = P1 X02, e''_1 = P2 X01 decide.) e1ᵀ F = 0 and F e2 = 0
 * for F of po_fundamental_from_projections.
 *
 * e1, e2  out: 3-vectors, unit norm (either may be NULL)
 * returns PO_OK, PO_EINVAL (NULL P), PO_ENONFINITE, PO_EDEGENERATE (an epipole is 0: equal
 *         centres or a rank-deficient camera).
 */
PO_API po_status po_epipoles_from_projections(const double P1[12], const double P2[12],
                                              double e1[3], double e2[3]);

/**
 * Epipolar line in image 1 of the point x2 of image 2: l1 = F x2 (EN §5.1).
 * returns PO_OK, PO_EINVAL (NULL), PO_ENONFINITE (NaN/Inf in the input, or F x2 overflows).
 */
PO_API po_status po_epipolar_line1(const double F[9], const double x2[3], double l1[3]);

/**
 * Epipolar line in image 2 of the point x1 of image 1: l2 = Fᵀ x1 (EN §5.1, DE (18); with OpenCV's
 * F_cv this is F_cv x1).
 * returns PO_OK, PO_EINVAL (NULL), PO_ENONFINITE (NaN/Inf in the input, or Fᵀ x1 overflows).
 */
PO_API po_status po_epipolar_line2(const double F[9], const double x1[3], double l2[3]);

/**
 * Epipolar lines in image 1 of n points of image 2: row i of l1 is F x2_i, exactly what
 * po_epipolar_line1 gives for the row (no normalisation, EN §5.1). A point on the epipole e2
 * (F e2 = 0) gets its line F x2_i ≈ 0 (rounding noise, not necessarily exact zeros) and the
 * call still returns PO_OK, as po_epipolar_line1 does for it: a vanishing line is a property
 * of the row, not an error of the batch; test |l1_i| against |F| |x2_i| to find such rows.
 *
 * F   3×3, x1ᵀ F x2 = 0, any scale
 * n   number of points; n = 0 is an empty batch (PO_OK, nothing written)
 * x2  n×3 homogeneous points, row-major
 * l1  out: n×3 lines, row-major; may be the same array as x2 (in place)
 * returns PO_OK, PO_EINVAL (NULL F, x2 or l1, even for n = 0; 3n overflows size_t),
 * PO_ENONFINITE (NaN/Inf in F or x2: l1 untouched; or a product F x2_i overflows: the rows
 * before the first such i written, the others untouched). Allocates nothing, O(n).
 */
PO_API po_status po_epipolar_lines1(const double F[9], size_t n, const double *x2, double *l1);

/**
 * Epipolar lines in image 2 of n points of image 1: row i of l2 is Fᵀ x1_i (DE (18); with
 * OpenCV's F_cv, F_cv x1_i, cv2.computeCorrespondEpilines(x1, 1, F_cv) before its
 * normalisation), exactly what po_epipolar_line2 gives for the row. A point on the epipole
 * e1 (e1ᵀ F = 0) gets its line ≈ 0 and PO_OK, as for po_epipolar_lines1.
 *
 * n, x1, l2 as n, x2, l1 of po_epipolar_lines1 (l2 may be x1)
 * returns PO_OK, PO_EINVAL, PO_ENONFINITE as po_epipolar_lines1.
 */
PO_API po_status po_epipolar_lines2(const double F[9], size_t n, const double *x1, double *l2);

/**
 * Epipolar lines in image 1 of n points of image 2 given as rows of dim coordinates:
 * dim = 3 homogeneous (exactly po_epipolar_lines1), dim = 2 Euclidean, the row (u, v)
 * standing for the point (u, v, 1) — row i of l1 is then F (u_i, v_i, 1), bit for bit what
 * po_epipolar_lines1 gives for the homogenised row, without the caller's homogenised copy
 * (OpenCV's (n,2) point arrays as they are).
 *
 * F    3×3, x1ᵀ F x2 = 0, any scale
 * n    number of points; n = 0 is an empty batch (PO_OK, nothing written)
 * dim  2 or 3: the coordinates per row of x2
 * x2   n×dim points, row-major
 * l1   out: n×3 lines, row-major; may be the same array as x2 when dim = 3, must not
 *      overlap x2 when dim = 2
 * returns PO_OK, PO_EINVAL (NULL F, x2 or l1, even for n = 0; dim not 2 or 3; 3n overflows
 * size_t), PO_ENONFINITE as po_epipolar_lines1. Allocates nothing, O(n).
 */
PO_API po_status po_epipolar_lines1_dim(const double F[9], size_t n, size_t dim,
                                        const double *x2, double *l1);

/**
 * Epipolar lines in image 2 of n points of image 1 given as rows of dim coordinates: row i
 * of l2 is Fᵀ x1_i (DE (18)), x1_i = (u_i, v_i, 1) for dim = 2; dim = 3 is exactly
 * po_epipolar_lines2.
 *
 * n, dim, x1, l2 as n, dim, x2, l1 of po_epipolar_lines1_dim
 * returns PO_OK, PO_EINVAL, PO_ENONFINITE as po_epipolar_lines1_dim.
 */
PO_API po_status po_epipolar_lines2_dim(const double F[9], size_t n, size_t dim,
                                        const double *x1, double *l2);

/**
 * Canonical cameras of F: P1 = [I | 0], P2 = [S(e2) Fᵀ | e2] with e2 the epipole of image 2
 * (F e2 = 0). This is Hartley & Zisserman's P' = [[e']× F_hz | e'] written for F_hz = Fᵀ;
 * the pair reproduces F: po_fundamental_from_projections(P1, P2) ≅ F (up to scale).
 *
 * P1, P2  out: 3×4 (either may be NULL)
 * returns PO_OK, PO_EINVAL (NULL F), PO_ENONFINITE, PO_EDEGENERATE (rank F < 2), PO_ELAPACK.
 */
PO_API po_status po_cameras_from_fundamental(const double F[9], double P1[12], double P2[12]);

/**
 * Sampson distance of a correspondence (pixels): the first-order approximation of the
 * distance of (x1, x2) to the nearest pair satisfying x1ᵀ F x2 = 0,
 * d = |x1ᵀ F x2| / √((F x2)_1² + (F x2)_2² + (Fᵀ x1)_1² + (Fᵀ x1)_2²) with x1, x2 scaled to
 * last coordinate 1. d² is Hartley & Zisserman's "Sampson error" and OpenCV's
 * cv::sampsonDistance (with its F transposed).
 *
 * returns PO_OK, PO_EINVAL (NULL), PO_ENONFINITE (NaN/Inf in the input, or coordinates so
 *         large that d overflows), PO_EDEGENERATE (a point at infinity, F = 0, or both
 *         epipolar lines at infinity or undefined to rounding, (F x2)_1,2 and (Fᵀ x1)_1,2
 *         ≤ 1e-12 of the products they sum: both points on their epipoles).
 */
PO_API po_status po_sampson_distance(const double F[9], const double x1[3],
                                     const double x2[3], double *d);

/**
 * Symmetric epipolar distance of a correspondence (pixels): d = √(d1² + d2²) with d1 the
 * distance of x1 from its epipolar line l1 = F x2 and d2 that of x2 from l2 = Fᵀ x1
 * (x1, x2 scaled to last coordinate 1). d² is Hartley & Zisserman's symmetric epipolar error.
 *
 * returns PO_OK, PO_EINVAL (NULL), PO_ENONFINITE (NaN/Inf in the input, or coordinates so
 *         large that d overflows), PO_EDEGENERATE (a point at infinity, F = 0, or an epipolar
 *         line undefined or at infinity to rounding, as for po_sampson_distance).
 */
PO_API po_status po_symmetric_epipolar_distance(const double F[9], const double x1[3],
                                                const double x2[3], double *d);

/* ---- EN §5.2: estimation from correspondences ---- */

/**
 * Fundamental matrix from n ≥ 8 correspondences (the "8-point algorithm", EN §5.2): both
 * point sets Hartley-conditioned (centroid 0, mean distance √2, as Hartley 1997 and
 * OpenCV), f = vec F as the eigenvector of the smallest eigenvalue of AᵀA with the rows
 * (x1 ⊗ x2)ᵀ — streamed into a 9×9 accumulator in two passes over the points, O(n) time —
 * then rank 2 enforced by the three SVD steps of EN §5.2 (F̂ → U diag(λ1, λ2, 0) V) and the
 * conditioning undone. AᵀA squares the condition number: where its eigenvector would lose
 * accuracy (tr AᵀA/λ8 > 1000, e.g. one point far from the others), a third pass streams the
 * rows into a QR factor of A and takes its null vector, as accurate as an SVD of A. x1ᵀ F x2 = 0; OpenCV's FM_8POINT returns Fᵀ (on the same points the
 * two agree to ~1e-12, measured).
 *
 * n       number of correspondences, ≥ 8
 * x1, x2  n×3 homogeneous image points each, x1[i] ↔ x2[i], all finite (last coordinate
 *         nonzero)
 * F       out: 3×3, unit Frobenius norm, rank 2; sign: the entry of largest magnitude > 0
 * returns PO_OK, PO_EINVAL (NULL), PO_ETOOFEW (n < 8), PO_ENONFINITE (NaN/Inf),
 *         PO_EDEGENERATE (a point at infinity, all points of an image coincide, or the
 *         system has rank < 8, σ8 ≤ 1e-11 σ1 of the conditioned A: repeated, collinear, or
 *         coplanar points with a camera motion that leaves F undetermined), PO_ELAPACK (an
 *         eigen or SVD kernel failed).
 * Allocates nothing.
 */
PO_API po_status po_fundamental_8pt(size_t n, const double *x1, const double *x2,
                                    double F[9]);

/**
 * Fundamental matrix from exactly 7 correspondences (EN §5.2): F1, F2 an orthonormal basis
 * of the null space of the 7×9 system of the conditioned points (Gaussian elimination with
 * partial pivoting, then orthonormalised), and the cubic det(F1 + s F2) = 0 — EN §5.2's
 * det(s F1 + (1 − s) F2) = 0 in another parameter — (closed form, one Newton step per root)
 * gives 1 or 3 real solutions; a root at s = ∞ (F2 singular) is included. No solution is
 * pruned: the oriented epipolar constraint is NOT applied here (the test needs correctly
 * signed homogeneous points, which callers often do not keep; the robust estimator applies
 * it to its samples). x1ᵀ F x2 = 0; OpenCV's FM_7POINT returns the transposes.
 *
 * x1, x2  7×3 homogeneous image points each, finite
 * F       out: F[9k … 9k+8] for k < *nsol, each unit Frobenius norm with its entry of largest
 *         magnitude > 0, ordered by ascending s of F1 + s F2 (s = ∞ last)
 * nsol    out: number of solutions, 1 … 3
 * returns PO_OK, PO_EINVAL (NULL), PO_ENONFINITE, PO_EDEGENERATE (a point at infinity, or
 *         the 7×9 system has rank < 7, or no real root).
 * Allocates nothing.
 */
PO_API po_status po_fundamental_7pt(const double x1[21], const double x2[21], double F[27],
                                    int *nsol);

/**
 * The two principal distances (focal lengths, pixels) from F, Bougnoux's closed form, for
 * cameras with zero skew, unit aspect ratio and the given principal points. Written for
 * x1ᵀ F x2 = 0 (F is transposed internally to the Hartley–Zisserman form the formula is
 * usually printed in).
 *
 * F          3×3 of rank 2
 * pp1, pp2   principal points (x, y) of image 1 and image 2, pixels
 * f1, f2     out: the principal distances of camera 1 and 2 (> 0)
 * returns PO_OK, PO_EINVAL (NULL), PO_ENONFINITE, PO_EDEGENERATE (a critical
 *         configuration: the optical axes coplanar with the base — e.g. parallel axes or
 *         axes meeting in a point — makes the formula 0/0; or f² ≤ 0 from noise or from a
 *         camera that violates the model), PO_ELAPACK.
 */
PO_API po_status po_focal_lengths_from_fundamental(const double F[9], const double pp1[2],
                                                   const double pp2[2], double *f1,
                                                   double *f2);

/* ---- Uncertainty (conventions in docs/uncertainty.md) ---------------------- */

/*
 * Observation precision: cov1, cov2 give the 2×2 covariance of each image point (n×4,
 * row-major, pixels², symmetric positive definite) or are NULL, and then sigma (pixels,
 * > 0) applies to both coordinates of every point of that image. Covariances of F are for
 * the 9-vector vec F (row-major) exactly as given (unit norm, its sign), for the a-priori
 * sigma; the empirical covariance is σ0² times it.
 */

/**
 * First-order covariance of the 8-point F (po_fundamental_8pt: unit norm, rank 2) from these
 * correspondences: the image noise propagated through the eigenvector of the conditioned,
 * unweighted rows x1 ⊗ x2 (Σ = N⁺ (Σ σgᵢ² aᵢaᵢᵀ) N⁺ in the tangent of ‖f‖ = 1, σgᵢ² the
 * variance of x1ᵀ F x2) and through the rank-2 step (the projection onto the tangent of
 * det F = 0, taken in the conditioned coordinates where po_fundamental_8pt takes it), then
 * through the unconditioning. Rank 7: the null space is spanned by vec F and vec(e1 e2ᵀ)
 * (the epipoles, e1ᵀ F = 0, F e2 = 0). Zhang (1998), Csurka et al. (1997).
 *
 * x1, x2   n×3 finite image points each, n ≥ 8
 * F        the estimate, unit norm (the covariance is that of F/‖F‖)
 * cov_F    out: 9×9 row-major
 * sigma0   out (may be NULL): √(Ω / (n − 7)), Ω = Σ dᵢ² / σdᵢ², dᵢ = x1ᵢᵀ F x2ᵢ and σdᵢ its
 *          standard deviation from the image noise (Ω the sum of the squared Sampson
 *          distances in units of σ)
 * returns PO_OK, PO_EINVAL (NULL, sigma ≤ 0 or Inf, a cov not symmetric or not positive
 * definite), PO_ETOOFEW (n < 8), PO_ENONFINITE, PO_EDEGENERATE (a point at infinity, F of
 * rank < 2, a correspondence on both epipoles, or a configuration that leaves F undetermined:
 * an eigenvalue of the tangent normal matrix below 1e-12 of the largest), PO_ELAPACK.
 * Outputs untouched on error. Allocates nothing, O(n).
 */
PO_API po_status po_fundamental_covariance(size_t n, const double *x1, const double *x2,
                                           const double *cov1, const double *cov2,
                                           double sigma, const double F[9], double cov_F[81],
                                           double *sigma0);

/**
 * Covariance of the weighted 8-point F of the robust refits (po_ransac_fundamental's final
 * refit and IRLS, po_refine_fundamental: the rows √wᵢ (x̃1ᵢ ⊗ x̃2ᵢ)ᵀ, then the rank-2
 * step), to first order with the weights held fixed (their dependence on the data moves F
 * at second order only: it multiplies the residuals): Σ = N⁺ (Σ wᵢ² σdᵢ² aᵢaᵢᵀ) N⁺,
 * N = Σ wᵢ aᵢaᵢᵀ, through the rank-2 step and the unconditioning as po_fundamental_covariance,
 * in the refit's conditioning (centroid and RMS distance √2 over all n observations, the
 * outliers too). For w ≡ 1 the same estimator as po_fundamental_8pt up to that conditioning.
 * w: n weights ≥ 0 (0: an outlier, out of the sums); the M-estimator's weights of the
 * returned F (e.g. Tukey (1 − (d/c)²)², d the Sampson distance), or 1 for the inliers of a
 * refit without M-estimation. Other arguments as po_fundamental_covariance.
 * sigma0 out (may be NULL): √(Ω / (Σ wᵢ − 7)), Ω = Σ wᵢ dᵢ² / σdᵢ².
 * returns the codes of po_fundamental_covariance; PO_EINVAL also for w NULL or a negative
 * weight, PO_ENONFINITE for a NaN weight, PO_ETOOFEW for fewer than 8 positive weights or
 * Σ wᵢ ≤ 7. Outputs untouched on error. Allocates nothing, O(n).
 */
PO_API po_status po_fundamental_covariance_weighted(size_t n, const double *x1,
                                                    const double *x2, const double *w,
                                                    const double *cov1, const double *cov2,
                                                    double sigma, const double F[9],
                                                    double cov_F[81], double *sigma0);

/**
 * The epipolar line l2 = Fᵀ x1 in image 2 of the point x1 of image 1 (x1ᵀ F x2 = 0, DE (18))
 * and its 3×3 covariance Σll = J Σff Jᵀ + Fᵀ Σx1x1 F (J = ∂l2/∂f: ∂l2_j/∂F_ij = x1_i).
 *
 * cov_F   9×9 covariance of vec F (row-major) or NULL (F certain)
 * x1      homogeneous point as given (not rescaled)
 * cov_x1  its 3×3 covariance (homogeneous: diag(Σxx, 0) for a point with x1[2] = 1) or NULL
 * returns PO_OK, PO_EINVAL (NULL F, x1, l2, cov_l2; a covariance not symmetric or with a
 * negative eigenvalue), PO_ENONFINITE. Outputs untouched on error.
 */
PO_API po_status po_epipolar_line_covariance(const double F[9], const double cov_F[81],
                                             const double x1[3], const double cov_x1[9],
                                             double l2[3], double cov_l2[9]);

/**
 * Test of one correspondence against an uncertain F (Förstner 2000b): the residual
 * d = x1ᵀ F x2 of the Euclidean points (x/x[2]), its variance
 * σd² = l1ᵀ Σ1 l1 + l2ᵀ Σ2 l2 + (x1 ⊗ x2)ᵀ Σff (x1 ⊗ x2) (l1 = F x2, l2 = Fᵀ x1, first two
 * coordinates), and statistic = d² / σd², χ²-distributed with 1 degree of freedom under the
 * hypothesis that the points correspond (reject at α = 5 % when statistic > 3.841).
 * The correspondence must be independent of the points F was estimated from.
 *
 * cov_F           9×9 covariance of vec F or NULL (F certain)
 * cov_x1, cov_x2  2×2 covariance of each point (pixels²) or NULL (sigma)
 * returns PO_OK, PO_EINVAL (NULL F, x1, x2, statistic; a bad covariance or sigma),
 * PO_ENONFINITE, PO_EDEGENERATE (a point at infinity, σd = 0: both points on their epipoles
 * with F certain).
 */
PO_API po_status po_test_epipolar(const double F[9], const double cov_F[81], const double x1[3],
                                  const double x2[3], const double cov_x1[4],
                                  const double cov_x2[4], double sigma, double *statistic);

#ifdef __cplusplus
}
#endif

#endif /* PORIENT_TWO_IMAGES_H */
