/*
 * One image (EN §3–4, DE §3): projection of points and lines, projection rays
 * and planes, the coordinate planes of an image point, the DLT from points, from lines and
 * from both, and the decomposition of P into K, R and X0.
 *
 * Conventions (README.md, "Conventions"): P (3×4 row-major) has the rows 1ᵀ, 2ᵀ, 3ᵀ (planes),
 * P = λ K R [I | −X0], K upper triangular with K33 = 1, K11 > 0, K22 > 0, R world → camera
 * with det R = +1, the camera looking along +z. A point X is in front of the camera iff
 * sign(det M)·(P X)3·X4 > 0, M the left 3×3 of P. Plücker lines L = X ∧ Y =
 * (X4·Y − Y4·X ; X × Y) as in geometry.h.
 *
 * None of these functions allocates (fixed-size work arrays on the stack, at most a few KiB)
 * and all are reentrant; the estimators are O(n) in the number of observations.
 */
#ifndef PORIENT_ONE_IMAGE_H
#define PORIENT_ONE_IMAGE_H

#include "porient/common.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---- EN §3.1: projection of points ---------------------------------------------------- */

/** P = K R [I | −X0] (DE (7)); K, R 3×3, X0 the Euclidean projection centre. No checks. */
PO_API void po_compose_krx(const double K[9], const double R[9], const double X0[3],
                           double P[12]);

/** x_i = P X_i (DE (8)) for n homogeneous object points X (n×4) into x (n×3), unnormalised. */
PO_API void po_project_points(const double P[12], size_t n, const double *X, double *x);

/**
 * Projection centre: the homogeneous null vector X0 of P (P X0 = 0, EN §3.1), from the
 * 3×3 minors of P (exact for exact P), scaled to unit norm with X0[3] ≥ 0. X0[3] = 0 for a
 * camera at infinity.
 * returns PO_OK, PO_EINVAL (NULL), PO_ENONFINITE, PO_EDEGENERATE (rank P < 3).
 */
PO_API po_status po_projection_centre(const double P[12], double X0[4]);

/* ---- EN §3.2–3.3: lines, rays and planes ------------------------------------------------ */

/**
 * The 3×6 line projection matrix P̄ (row-major) with the rows 2 ∧ 3, 3 ∧ 1, 1 ∧ 2 (the rows
 * of P joined pairwise with the point-join formula of DE (1)), DE (11), so that
 * P̄ (X ∧ Y) = (P X) × (P Y). Each row is the dual L̄ of a principal ray of the camera.
 */
PO_API void po_line_projection_matrix(const double P[12], double Pbar[18]);

/** Image l = P̄ L (DE (11)) of the 3D Plücker line L; l = (PX) × (PY) for L = X ∧ Y. */
PO_API void po_project_line(const double P[12], const double L[6], double l[3]);

/**
 * Projection ray of the image point x (EN §3.3): EN's L' = P̄ᵀ x is the ray in dual
 * coordinates; this returns the ray L itself (L = dual of P̄ᵀ x), which equals X0 ∧ X up
 * to scale for any X on the ray, so that po_incident_point_line3 and po_join_points3 apply.
 */
PO_API void po_projection_ray(const double P[12], const double x[3], double L[6]);

/** Projection plane A = Pᵀ l (EN §3.3) through the image line l and the centre. */
PO_API void po_projection_plane(const double P[12], const double l[3], double A[4]);

/* ---- EN §4.1 / DE (10), DE (12): coordinate planes and line conditions ----------- */

/**
 * The x- and y-coordinate planes of the image point x = (u', v', w'), DE (10):
 * A = u'·3 − w'·1 and B = v'·3 − w'·2. Both pass through the projection centre and the
 * image point; the object point X of x satisfies Aᵀ X = 0 and Bᵀ X = 0, and A ∩ B is the
 * projection ray.
 */
PO_API void po_coordinate_planes(const double P[12], const double x[3], double A[4],
                                 double B[4]);

/**
 * The two condition vectors of the image line l = (a', b', c'), DE (12), with the
 * rows 1̄, 2̄, 3̄ of P̄: Ā = a'·3̄ − c'·1̄ and B̄ = b'·3̄ − c'·2̄ (6-vectors). The 3D line L
 * of l satisfies Āᵀ L = 0 and B̄ᵀ L = 0.
 */
PO_API void po_line_conditions(const double P[12], const double l[3], double Abar[6],
                               double Bbar[6]);

/* ---- EN §4.2 / DE §3.2: the DLT ----------------------------------------------------- */

/**
 * DLT (EN §4.2, DE §3.2) from n ≥ 6 correspondences x_i ↔ X_i: Hartley conditioning
 * of both point sets, the two constraints x'(3·X) − (1·X), y'(3·X) − (2·X) per point, P the
 * null vector of the conditioned 2n×12 system (its right singular vector of the smallest
 * singular value), transformed back, scaled to ‖P‖ = 1 (Frobenius).
 *
 * x  n×3 homogeneous image points (must be finite: w ≠ 0)
 * X  n×4 homogeneous object points (points at infinity, X4 = 0, are allowed)
 * P  out: 3×4 row-major
 *
 * The observations are streamed twice (conditioning, then four 4×4 moment matrices
 * Σ X Xᵀ weighted by 1, x, y, x² + y²: the block structure of the normal matrix), so the
 * cost is O(n) with no allocation; the 12×12 eigenproblem is reduced to 4×4 by the Schur
 * complement and solved with the same accuracy as the SVD of the 2n×12 matrix (checked
 * against the full SVD: reprojection RMS equal to 0.1 %, P to ~1e-8 on 0.5 px noise). Data
 * that fit no camera (the residual comparable to the spread of the points) take the full
 * 12×12 symmetric eigen solver instead, with the same result. Where the normal matrix would
 * lose accuracy (tr N/λ11 > 1000, e.g. one point far from the others) a third pass streams
 * the rows into a QR factor and takes its null vector, as accurate as an SVD of the system.
 * returns PO_OK, PO_EINVAL (NULL), PO_ETOOFEW (n < 6), PO_ENONFINITE,
 * PO_EDEGENERATE (an image point at infinity; coplanar or collinear object points;
 * repeated points or points and centre on a twisted cubic: a second singular value of the
 * conditioned system below 1e-11 of the largest), PO_ELAPACK (an SVD kernel of the
 * fallback failed). P untouched on error.
 */
PO_API po_status po_dlt(size_t n, const double *x, const double *X, double P[12]);

/**
 * DLT from n ≥ 9 line correspondences l_i ↔ L_i (DE §3.1.4, end of EN §4.2):
 * conditioning of image and object lines, P̄ (3×6) estimated linearly from the two
 * constraints e_kᵀ P̄ L = 0 per line (e_1, e_2 an orthonormal basis of the directions
 * orthogonal to l, i.e. l × P̄ L = 0 with equal weights), then the rows of P recovered by
 * joining the principal rays, 1 = (3∩1) ∧ (1∩2) etc., as the null vectors of the stacked
 * B(·) of the two rays, and their relative scales from P̄ = rows (2∧3, 3∧1, 1∧2).
 *
 * l  n×3 homogeneous image lines;  L  n×6 Plücker object lines (finite lines)
 * P  out: 3×4, ‖P‖ = 1.  Exact on noise-free data. Allocates nothing, O(n).
 * returns PO_OK, PO_EINVAL (NULL), PO_ETOOFEW (n < 9), PO_ENONFINITE,
 * PO_EDEGENERATE (a zero line, lines through one point or in one plane, a second
 * singular value of the conditioned 2n×18 system below 1e-11 of the largest, or a P̄ whose
 * rays do not meet in a centre), PO_ELAPACK (the 18×18 SVD failed).
 */
PO_API po_status po_dlt_lines(size_t n, const double *l, const double *L, double P[12]);

/**
 * DLT from points and lines in one estimate: np point correspondences x ↔ X as po_dlt and
 * nl image lines l_j, each with two object points Y_j, Z_j of its 3D line, giving the
 * constraints lᵀ P Y = 0 and lᵀ P Z = 0, linear in P like the point constraints.
 *
 * After conditioning, every line is scaled so that each constraint is the distance (in
 * conditioned image units) of the projected object point from the image line, i.e. has
 * the same unit as one coordinate residual of a point; w_j (may be NULL = all 1) weights
 * the line's two constraints further, w_j = σ_point / σ_line (the line's precision, e.g.
 * from its segment length and end-point precision). Requires 2·np + 2·nl ≥ 11 constraints
 * and np + nl ≥ 4 in general; degeneracies as po_dlt.
 *
 * x   np×3 image points, X np×4 object points (np may be 0, then x, X may be NULL)
 * l   nl×3 image lines, YZ nl×8 two homogeneous object points per line (Y_j, Z_j)
 * w   nl weights > 0 or NULL
 * returns PO_OK, PO_EINVAL (NULL, a weight ≤ 0), PO_ETOOFEW (fewer than 11 constraints
 * or np + nl < 4), PO_ENONFINITE, PO_EDEGENERATE (as po_dlt; a zero object point X, Y or
 * Z; an image line with l_1 = l_2 = 0), PO_ELAPACK (an SVD kernel failed).
 * Allocates nothing, O(np + nl).
 */
PO_API po_status po_dlt_points_lines(size_t np, const double *x, const double *X, size_t nl,
                                     const double *l, const double *YZ, const double *w,
                                     double P[12]);

/**
 * po_dlt_points_lines with the lines' weight estimated from the data (variance components,
 * Förstner 1979 / Koch 1999 §3.6) instead of given: starting from w = 1, the variance
 * factor of each group σ̂g² = Ωg / rg from its squared residuals in pixels (the points'
 * reprojection errors, 2 a point; the distances of the projected Y_j, Z_j from l_j, 2 a
 * line; the rows of po_dlt_points_lines are both times the same conditioned depth) over
 * its share of the redundancy (rg = ng (1 − 11 / (2 np + 2 nl)), Förstner's approximation
 * of the redundancy numbers), and the estimate repeated with w_j = σ̂p / σ̂l for every line
 * (the ratio bounded to [1e-4, 1e4]) until the weight changes by less than 0.1% (at most
 * 20 estimates). Lines should be l = xa × xb of their segments' end points.
 * Input as po_dlt_points_lines (without w); P out: ‖P‖ = 1. factors out: σ̂p², σ̂l²
 * (pixels²); with np = 0 or nl = 0 both the one factor Ω / (2 np + 2 nl − 11).
 * Measured (tests/one/test_dlt_vce.c), median reprojection error of the other points
 * against po_dlt of ten points alone, 20 seeded choices of ten with all the view's lines:
 * Corridor view 0 (69 lines) w = 1 0.775, variance components 0.805; view 5 0.633, 0.627;
 * view 10 0.519, 0.512 (the lines' distances and the points' errors have similar variances
 * there: equal weights are already close); synthetic, end points three times noisier than
 * the points: 0.530 → 0.442 px (σ̂l²/σ̂p² ≈ 12), equal noise: unchanged (ratio ≈ 1.1).
 * Allocates nl doubles (the weights) when both kinds are given; in a build without malloc
 * (-Dmalloc=disabled) it returns PO_EUNSUPPORTED then.
 * returns the codes of po_dlt_points_lines; PO_EINVAL also for factors NULL;
 * PO_EDEGENERATE also for a point that projects to infinity; PO_ENOMEM, PO_EUNSUPPORTED.
 * Outputs untouched on error.
 */
PO_API po_status po_dlt_points_lines_vce(size_t np, const double *x, const double *X,
                                         size_t nl, const double *l, const double *YZ,
                                         double P[12], double factors[2]);

/**
 * Geometric refinement of P: minimises the reprojection error Σ ‖x_i − π(P X_i)‖² (pixels)
 * from the start P (e.g. po_dlt's) by Levenberg–Marquardt over the 12 entries with the
 * gauge ‖P‖ = 1, in Hartley-conditioned coordinates (the same minimiser). The linear DLT
 * minimises an algebraic error; this gives the maximum-likelihood resection under i.i.d.
 * Gaussian image noise. At most 50 iterations; O(n) each, no allocation.
 *
 * x  n×3 finite image points;  X  n×4 object points;  P  in: start, out: refined, ‖P‖ = 1
 * returns PO_OK, PO_EINVAL (NULL), PO_ETOOFEW (n < 6), PO_ENONFINITE (also for P),
 * PO_EDEGENERATE (an image point at infinity, no spread of the points, an object point on
 * the principal plane 3 of P, or a singular normal matrix). P untouched on error.
 */
PO_API po_status po_refine_projection(size_t n, const double *x, const double *X, double P[12]);

/* ---- EN §4.2 / DE (13)–(16): decomposition ------------------------------------ */

/**
 * Decomposition of P = λ K R [I | −X0] (any λ ≠ 0 of either sign) into the unique K
 * (upper triangular, K33 = 1, K11 > 0, K22 > 0), R (det R = +1, world → camera) and the
 * Euclidean centre X0 (DE (13)). RQ decomposition of the left 3×3 by Givens rotations in
 * place of the Cholesky route of DE (14)–(15) (same K and R, without squaring M Mᵀ).
 * returns PO_OK, PO_EINVAL (NULL), PO_ENONFINITE (NaN/Inf, or K, R or X0 overflows),
 * PO_EDEGENERATE (left 3×3 singular, |det M| ≤ 1e-12·‖M‖³: a camera at infinity or a
 * rank-deficient P). Outputs untouched on error. Allocates nothing.
 */
PO_API po_status po_decompose_krx(const double P[12], double K[9], double R[9], double X0[3]);

/** Flag for po_decompose_krx_ex: the photogrammetric sign choice (see there). */
#define PO_KRX_PHOTOGRAMMETRIC 1u

/**
 * po_decompose_krx with the scale λ (P = λ K R [I | −X0]; sign λ = sign det M) and an
 * option. flags = 0: as po_decompose_krx. flags = PO_KRX_PHOTOGRAMMETRIC: the sign choice
 * of photogrammetry, K11 = c < 0 and K22 = c(1+m) < 0 (same s, m, xH, yH, K33 = 1),
 * R' = diag(−1, −1, 1) R (still proper), same λ and X0: the camera then looks along −z of
 * its frame, a point being in front iff its camera z = (R'(X − X0))3 < 0 — which under
 * this reading holds for the other half-space than the default rule (README.md,
 * "Conventions"), so mirrored reconstructions like the VGG sets, all points "behind" by
 * the default rule, have them in front here. K, R, X0, lambda may each be NULL.
 * returns as po_decompose_krx, and PO_EINVAL for an unknown flag.
 */
PO_API po_status po_decompose_krx_ex(const double P[12], unsigned flags, double K[9],
                                     double R[9], double X0[3], double *lambda);

/* ---- Uncertainty (conventions in docs/uncertainty.md) ---------------------- */

/*
 * Observation precision of these functions: cov_x gives the 2×2 covariance of each image
 * point (n×4, row-major, pixels², symmetric positive definite) or is NULL, and then sigma
 * (pixels, > 0) applies to both coordinates of every point. Object points are certain.
 * Covariances of homogeneous estimates are for the vector as returned (‖P‖ = 1 with its
 * sign), singular (rank 11: the tangent space of ‖P‖ = 1), for the given (a-priori) sigma;
 * the empirical covariance is σ0² times it.
 */

/**
 * First-order covariance of the DLT's P (po_dlt, ‖P‖ = 1) from these observations: the
 * propagation of the image noise through the eigenvector solution of the (conditioned,
 * unweighted) constraints x'(3·X) − (1·X), y'(3·X) − (2·X) of EN §4.2,
 * Σpp = N⁺ (Σ Aᵢᵀ Σeᵢ Aᵢ) N⁺ with N = AᵀA taken in the tangent space of ‖p‖ = 1 (H&Z 5.2;
 * the "sandwich": the DLT does not weight its rows). Rank 11; vec P row-major.
 *
 * x, X     n×3 finite image points, n×4 object points, as for po_dlt
 * cov_x    n×4 or NULL (sigma)
 * P        3×4 estimate (any nonzero scale; the covariance is that of P/‖P‖ with P's sign)
 * cov_P    out: 12×12 row-major
 * sigma0   out (may be NULL): √(Ω / (2n − 11)), Ω = Σ rᵢᵀ Σxxᵢ⁻¹ rᵢ with rᵢ the
 *          reprojection residual x − π(P X) (pixels); ≈ 1 when sigma is the true noise
 * returns PO_OK, PO_EINVAL (NULL; sigma ≤ 0 or Inf; a cov_x not symmetric or not
 * positive definite), PO_ETOOFEW (n < 6), PO_ENONFINITE (NaN/Inf), PO_EDEGENERATE (an
 * image point at infinity, an object point on the principal plane of P, or a configuration
 * that leaves P undetermined: an eigenvalue of the tangent normal matrix below 1e-12 of the
 * largest, e.g. coplanar object points), PO_ELAPACK. Outputs untouched on error.
 * Allocates nothing, O(n).
 */
PO_API po_status po_dlt_covariance(size_t n, const double *x, const double *X,
                                   const double *cov_x, double sigma, const double P[12],
                                   double cov_P[144], double *sigma0);

/**
 * Covariance of the weighted DLT of the robust refits (po_ransac_dlt's final refit and IRLS,
 * po_refine_dlt: the DLT's rows times √wᵢ), to first order with the weights held fixed:
 * the sandwich of po_dlt_covariance with N = Σ wᵢ Ãᵢᵀ Ãᵢ and Σ wᵢ² Ãᵢᵀ Σeᵢ Ãᵢ. The refit
 * conditions over the observations of positive weight: pass those (w > 0) for the same
 * conditioning (to first order P's covariance does not depend on it).
 * w: n weights ≥ 0 (the M-estimator's weights of the returned P, or 1 for the inliers of a
 * refit without M-estimation). Other arguments as po_dlt_covariance.
 * sigma0 out (may be NULL): √(Ω / (2 Σ wᵢ − 11)), Ω = Σ wᵢ rᵢᵀ Σxxᵢ⁻¹ rᵢ.
 * returns the codes of po_dlt_covariance; PO_EINVAL also for w NULL or a negative weight,
 * PO_ENONFINITE for a NaN weight, PO_ETOOFEW for fewer than 6 positive weights or
 * 2 Σ wᵢ ≤ 11. Outputs untouched on error. Allocates nothing, O(n).
 */
PO_API po_status po_dlt_covariance_weighted(size_t n, const double *x, const double *X,
                                            const double *w, const double *cov_x,
                                            double sigma, const double P[12],
                                            double cov_P[144], double *sigma0);

/**
 * Covariance of the maximum-likelihood P of po_refine_projection: the inverse of the
 * Gauss–Newton normal matrix Σ Jᵢᵀ Σxxᵢ⁻¹ Jᵢ of the reprojection π(P X) at P, in the tangent
 * space of ‖P‖ = 1 (the Cramér–Rao bound of the resection). Arguments, sigma0 and status
 * codes as po_dlt_covariance (redundancy 2n − 11).
 */
PO_API po_status po_refine_projection_covariance(size_t n, const double *x, const double *X,
                                                 const double *cov_x, double sigma,
                                                 const double P[12], double cov_P[144],
                                                 double *sigma0);

/**
 * Covariance of the 11 parameters of the decomposition P = λ K R [I | −X0] that
 * po_decompose_krx returns, in this order: (c, s, m, xH, yH) as po_calibration_to_params,
 * (ω, φ, κ) in radians as po_rotation_to_opk, (X0x, X0y, X0z); by the analytic Jacobian of
 * the decomposition (Σ = J cov_P Jᵀ, J 11×12).
 *
 * P      3×4 (any scale and sign); cov_P its 12×12 covariance (for P as given: a P scaled
 *        by μ has μ² cov_P), symmetric positive semi-definite
 * cov    out: 11×11 row-major
 * returns PO_OK, PO_EINVAL (NULL; cov_P not symmetric or with a negative eigenvalue),
 * PO_ENONFINITE, PO_EDEGENERATE (as po_decompose_krx; gimbal lock |cos φ| < 1e-12, where
 * ω and κ are not separately determined). Outputs untouched on error. Allocates nothing.
 */
PO_API po_status po_decompose_krx_covariance(const double P[12], const double cov_P[144],
                                             double cov[121]);

#ifdef __cplusplus
}
#endif

#endif /* PORIENT_ONE_IMAGE_H */
