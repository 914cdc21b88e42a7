/*
 * EN §5.1–5.2 ("Two images"), DE §4, the calibrated half: the essential
 * matrix, its estimation from 5 and from >= 8 correspondences, the relative orientation
 * (R and the base T), and the triangulation of points from two cameras.
 *
 * Convention (EN (3), README.md "Conventions"): the cameras are P1 = [I | 0] and P2 = R [I | -T] in
 * reduced (normalised) image coordinates n = K^-1 x, R rotates camera 1's frame into
 * camera 2's, T is the centre of camera 2 in camera 1's frame, and
 *     E = S(T) R^T,   n1^T E n2 = 0,   E = K1^T F K2   (F as in DE (17), x1^T F x2 = 0).
 * This E is the TRANSPOSE of OpenCV's and Hartley & Zisserman's essential matrix, which
 * satisfies n2^T E_cv n1 = 0 with E_cv = [t]x R and x2 = R x1 + t: with t = -R T,
 * E_cv = E^T exactly (same sign), and OpenCV's recoverPose returns the same R and
 * t = -R T (up to the positive scale of t).
 *
 * Matrices are row-major (R, E, F, K 3×3; P 3×4); point sets are n rows of 3 (image,
 * homogeneous) or 4 (object, homogeneous) doubles. Image points are unoriented: a ray is
 * taken in the direction of its point with third coordinate >= 0 (any sign or scale of the
 * homogeneous vector gives the same result). On error every output is left untouched.
 * None of these functions allocates; all are reentrant.
 */
#ifndef PORIENT_RELATIVE_H
#define PORIENT_RELATIVE_H

#include "porient/common.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---- EN §5.1: the essential matrix ---- */

/**
 * Essential matrix of the relative orientation (R, T), EN (3): E = S(T) R^T, so that
 * n1^T E n2 = 0 for P1 = [I | 0], P2 = R [I | -T]. OpenCV's E is the transpose.
 *
 * R   3×3 rotation (camera 1 frame to camera 2 frame); used as given (not re-orthogonalised)
 * T   base, the centre of camera 2 in camera 1's frame (any nonzero length; E scales with it)
 * E   out: 3×3
 * returns PO_OK, PO_EINVAL (NULL), PO_ENONFINITE (NaN/Inf in the input, or E overflows),
 * PO_EDEGENERATE (T = 0).
 */
PO_API po_status po_essential_from_orientation(const double R[9], const double T[3],
                                               double E[9]);

/**
 * Essential matrix from a fundamental matrix and the two calibration matrices:
 * E = K1^T F K2 (from x1^T F x2 = 0 and n = K^-1 x). No projection onto the essential
 * manifold is done (use po_essential_project for that).
 *
 * returns PO_OK, PO_EINVAL (NULL), PO_ENONFINITE (NaN/Inf in the input, or E overflows).
 */
PO_API po_status po_essential_from_fundamental(const double F[9], const double K1[9],
                                               const double K2[9], double E[9]);

/**
 * Fundamental matrix from an essential matrix and the calibration matrices:
 * F = K1^-T E K2^-1 (the inverse of po_essential_from_fundamental), scaled to unit
 * Frobenius norm.
 *
 * returns PO_OK, PO_EINVAL (NULL), PO_ENONFINITE, PO_EDEGENERATE (a K singular, or E = 0).
 */
PO_API po_status po_fundamental_from_essential(const double E[9], const double K1[9],
                                               const double K2[9], double F[9]);

/**
 * Nearest essential matrix (Frobenius norm) to a 3×3 matrix M: with M = U diag(s) V^T,
 * E = U diag(1, 1, 0) V^T — two equal singular values, the third zero — so that
 * ||E||_F = sqrt(2) and E = S(T) R^T with a unit base T. Sign: the entry of largest
 * magnitude is positive. E may alias M.
 *
 * returns PO_OK, PO_EINVAL (NULL), PO_ENONFINITE, PO_EDEGENERATE (rank M < 2: the second
 *         singular value is below 1e-12 of the first), PO_ELAPACK.
 */
PO_API po_status po_essential_project(const double M[9], double E[9]);

/* ---- EN §5.2: estimation ---- */

/**
 * Essential matrices from exactly five calibrated correspondences (Nistér's five-point
 * solver, 2004): the 4-dimensional null space of the five constraints n1^T E n2 = 0
 * (Householder QR), the ten cubic constraints det E = 0 and 2 E E^T E - tr(E E^T) E = 0,
 * Gauss-Jordan elimination of the 10×20 coefficient matrix, the real roots z of the
 * degree-10 polynomial det B(z) (isolated by a Sturm sequence and bisection, refined by
 * bracketed Newton steps; the roots of the derivatives isolate them where the sequence is
 * irregular), x and y from the null vector of B(z), and one Gauss-Newton step
 * on the ten cubics when a root is not exact to rounding (forward motion loses digits).
 *
 * x1, x2  5×3 reduced (K^-1 x) homogeneous image points each, x1[i] <-> x2[i]
 * E       out: E[9k ... 9k+8] for k < *nsol: each with ||E||_F = sqrt(2) (the scale of
 *         S(T) R^T for a unit T; not re-projected, so exact roots keep their constraints),
 *         sign: the entry of largest magnitude positive; ordered by ascending root z (an
 *         internal parameter: the order means nothing beyond being deterministic)
 * nsol    out: number of real solutions, 0 ... 10 (0 is possible and not an error)
 * returns PO_OK, PO_EINVAL (NULL), PO_ENONFINITE, PO_EDEGENERATE (the five constraints
 *         have rank < 5 — repeated points — or the elimination template is singular).
 * Allocates nothing.
 */
PO_API po_status po_essential_5pt(const double x1[15], const double x2[15], double E[90],
                                  int *nsol);

/**
 * Essential matrix from n >= 8 calibrated correspondences: the linear estimate of
 * EN §5.2 (po_fundamental_8pt on the reduced points: Hartley-conditioned, O(n), no
 * allocation), projected onto the essential manifold as po_essential_project does
 * (singular values 1, 1, 0; the same E as projecting the estimate before its rank-2 step).
 *
 * n       number of correspondences, >= 8
 * x1, x2  n×3 reduced homogeneous image points each (third coordinate nonzero)
 * E       out: 3×3, singular values (1, 1, 0), entry of largest magnitude positive
 * returns PO_OK, PO_EINVAL (NULL), PO_ETOOFEW (n < 8), PO_ENONFINITE, PO_EDEGENERATE
 *         (a point at infinity, all points of an image coincide, or the system has rank
 *         < 8 — e.g. all points on a plane or repeated points), PO_ELAPACK.
 */
PO_API po_status po_essential_8pt(size_t n, const double *x1, const double *x2, double E[9]);

/**
 * Relative orientation from an essential matrix, EN §5.2 (DE (20) solved for R), three steps:
 *   1. T^T E = 0: T the unit left null vector of E (smallest left singular vector);
 *   2. E^T S(T) = U L V^T (SVD);  3. R = U V^T (Arun et al. 1987), with the singular vector
 *      of the zero singular value flipped if needed so that det R = +1;
 * then the four-fold ambiguity (+-T, and R or its "twisted" partner U diag(-1,-1,1) V^T)
 * resolved by cheirality over the n correspondences.
 *
 * Majority rule: for each of the four candidates, a correspondence counts when the two rays
 * (directions n1 and R^T n2, each point taken with third coordinate >= 0) meet in front of
 * both cameras (both depths > 0) with a parallax angle above 1e-8 rad. The candidate with
 * the largest count is returned if that count is more than two thirds of n; otherwise
 * PO_ECHEIRALITY — no silent guess. On exact data each point is in front for exactly one
 * candidate, so the rule fails only for data that no orientation explains: points split
 * between in front of and behind the cameras, or pure rotation (no parallax). With noisy
 * data of a near-pure rotation the depth signs are random and the rule may still pass.
 *
 * Note on mirrored reconstructions (like the VGG data sets, whose P have det M < 0 and
 * all points behind the cameras): image correspondences carry no mirror information, so
 * the points are in front for the base -T of the mirrored pair; this function returns
 * that base (R unchanged), it cannot return the mirrored one.
 *
 * E       3×3 essential matrix (any scale and sign; need not be exactly essential)
 * n       number of correspondences (>= 1)
 * x1, x2  n×3 reduced homogeneous image points each
 * R       out: 3×3 rotation, P2 = R [I | -T]
 * T       out: unit base, centre of camera 2 in camera 1's frame (OpenCV: t = -R T)
 * returns PO_OK, PO_EINVAL (NULL), PO_ETOOFEW (n = 0), PO_ENONFINITE, PO_EDEGENERATE
 *         (rank E < 2), PO_ECHEIRALITY (no clear majority in front), PO_ELAPACK.
 */
PO_API po_status po_relative_orientation(const double E[9], size_t n, const double *x1,
                                         const double *x2, double R[9], double T[3]);

/* ---- triangulation ---- */

/**
 * Linear (homogeneous) triangulation of one point from two cameras: X is the least-squares
 * null vector of the 4×4 system of two independent rows of S(x1) P1 and of S(x2) P2. For a
 * finite image point (|x3| > 1e-6 ‖x‖₁) these are the usual DLT rows (v p3 - p2, p1 - u p3)
 * of the Euclidean point, divided by ‖m3‖ (the third row of P's left 3×3), so that each
 * residual is the image error times the depth whatever the scale of P or x (for cameras
 * with ‖m3‖ = 1, e.g. K R [I | -X0] with K33 = 1, these are exactly the rows of OpenCV's
 * cv::triangulatePoints, and so is the result). For a point at infinity in the image, the
 * row of S(x) of its largest coordinate is the dropped one.
 * Computed without an SVD: for finite image points from the 3×3 Schur complement of AᵀA
 * (the solution with X4 = 1, corrected by Rayleigh-quotient steps), otherwise (image
 * points at infinity, points near infinity, rays that nearly miss) by the adjugate plus two
 * steps of inverse iteration. Object points at infinity are allowed.
 *
 * P1, P2  3×4 projection matrices (any scale and sign)
 * x1, x2  homogeneous image points
 * X       out: homogeneous 3D point, ||X|| = 1, sign: X4 >= 0 (for X4 = 0 to rounding, the
 *         direction in front of camera 1)
 * returns PO_OK, PO_EINVAL (NULL), PO_ENONFINITE, PO_EDEGENERATE (x1 or x2 = 0, or the
 *         rays do not determine a point: rank of the system < 3, e.g. x on the epipole).
 */
PO_API po_status po_triangulate(const double P1[12], const double P2[12], const double x1[3],
                                const double x2[3], double X[4]);

/**
 * Optimal triangulation (minimal sum of squared image distances, Gaussian noise in pixels):
 * the image points are corrected onto the epipolar geometry by Lindstrom's niter2 (2010),
 * using F = the fundamental matrix of P1, P2 (EN §5.1, x1^T F x2 = 0), then triangulated
 * linearly as po_triangulate. niter2 is two steps of an iteration that converges to the
 * Hartley-Sturm optimum: the corrected points satisfy x1c^T F x2c = 0 to rounding, and on
 * the tests' data (synthetic, 1 px noise, and VGG) the cost is never above that of the
 * linear point or of the true point. Points at infinity in an image (third coordinate 0)
 * are passed to the linear method uncorrected.
 *
 * x1c, x2c  out (each may be NULL): the corrected image points, scaled to third coordinate 1
 * returns as po_triangulate, plus PO_EDEGENERATE when F = 0 (equal centres) or when both
 * points lie on their epipoles to rounding (the rays are then the base line).
 */
PO_API po_status po_triangulate_optimal(const double P1[12], const double P2[12],
                                        const double x1[3], const double x2[3], double X[4],
                                        double x1c[3], double x2c[3]);

/**
 * Triangulation of n points per call: as po_triangulate (optimal = 0) or
 * po_triangulate_optimal (optimal != 0) for each row; F (for the optimal method) is
 * computed once. O(n), no allocation.
 *
 * x1, x2       n×3 homogeneous image points each
 * X            out: n×4, each row as po_triangulate; a row whose point is degenerate (see
 *              po_triangulate, or with optimal both on their epipoles) is set to 0 and
 *              counted, the others are still computed
 * ndegenerate  out (may be NULL): number of such rows
 * returns PO_OK, PO_EINVAL (NULL), PO_ETOOFEW (n = 0), PO_ENONFINITE (checked before
 *         anything is written), PO_EDEGENERATE (optimal only: F = 0, equal centres).
 */
PO_API po_status po_triangulate_points(const double P1[12], const double P2[12], size_t n,
                                       const double *x1, const double *x2, int optimal,
                                       double *X, size_t *ndegenerate);

/* ---- Uncertainty (conventions in docs/uncertainty.md) ---- */

/*
 * Observation precision as in two_images.h: cov1, cov2 n×4 (2×2 each) or NULL and sigma,
 * here in the units of the REDUCED coordinates n = K^-1 x the estimators take (for
 * K = diag(c, c, 1) and pixel noise σ, sigma = σ / c; in general the 2×2 covariance of n is
 * A Σxx A^T with A the upper left 2×2 of K^-1).
 */

/**
 * First-order covariance of the linear essential matrix (po_essential_8pt: the 8-point
 * estimate on reduced points projected onto the essential manifold): the covariance of the
 * unit linear estimate (as po_fundamental_covariance, without its rank-2 step) projected
 * onto the 5-dimensional tangent of the essential manifold at E and scaled by ||E||.
 * Rank 5; for vec E (row-major) as given.
 *
 * sigma0  out (may be NULL): √(Ω / (n − 5)), Ω the Sampson sum of po_fundamental_covariance
 * returns as po_fundamental_covariance (n ≥ 8; PO_EDEGENERATE also for rank E < 2).
 */
PO_API po_status po_essential_covariance(size_t n, const double *x1, const double *x2,
                                         const double *cov1, const double *cov2, double sigma,
                                         const double E[9], double cov_E[81], double *sigma0);

/**
 * Covariance of the relative orientation (R, T) that po_relative_orientation takes from
 * po_essential_8pt's E, in the 5-dof tangent basis
 *     R = R̂ exp(S(θ)),  θ ∈ R³ (radians, a rotation vector in camera 1's frame),
 *     T = T̂ + b1 τ1 + b2 τ2  (unit base; b1 = e_k × T̂ / ||·|| with k the axis of the smallest
 *                             |T̂_k|, b2 = T̂ × b1),
 * parameters in the order (θ1, θ2, θ3, τ1, τ2): with E = S(T) R^T (EN (3)),
 * Σ = J⁺ Σ_EE J⁺ᵀ, J the 9×5 Jacobian of E in (θ, τ). The covariance of T itself is
 * B^T Σττ B with B the 2×3 rows b1, b2.
 *
 * R, T     the estimate (T of any nonzero length; taken as unit)
 * cov_RT   out: 5×5 row-major
 * basis_T  out (may be NULL): b1, b2 (6 doubles)
 * sigma0   out (may be NULL): as po_essential_covariance
 * returns as po_essential_covariance; PO_EDEGENERATE also for T = 0.
 */
PO_API po_status po_relative_orientation_covariance(size_t n, const double *x1,
                                                    const double *x2, const double *cov1,
                                                    const double *cov2, double sigma,
                                                    const double R[9], const double T[3],
                                                    double cov_RT[25], double basis_T[6],
                                                    double *sigma0);

/**
 * The Euclidean point of the optimal triangulation (po_triangulate_optimal) and its 3×3
 * covariance, the cameras taken as certain: the point minimises the unweighted reprojection
 * error, so to first order Σ = N^-1 (Σc Jcᵀ Σc Jc) N^-1 with N = Σc Jcᵀ Jc and Jc = ∂π(Pc X)/∂X
 * — (Σc Jcᵀ Σc^-1 Jc)^-1, the maximum-likelihood bound, when both images have σ² I.
 *
 * cov_x1, cov_x2  2×2 covariance of each image point (pixels²) or NULL (sigma)
 * X               out: the Euclidean point;  cov_X  out: 3×3 row-major
 * returns PO_OK, PO_EINVAL (NULL, a bad covariance or sigma), PO_ENONFINITE, PO_EDEGENERATE
 * (as po_triangulate_optimal; a point at infinity or on a principal plane; rays that do not
 * fix the depth: an eigenvalue of N below 1e-12 of the largest). Outputs untouched on error.
 */
PO_API po_status po_triangulate_covariance(const double P1[12], const double P2[12],
                                           const double x1[3], const double x2[3],
                                           const double cov_x1[4], const double cov_x2[4],
                                           double sigma, double X[3], double cov_X[9]);

#ifdef __cplusplus
}
#endif

#endif /* PORIENT_RELATIVE_H */
