/*
 * The plane-induced homography (EN §1 names planar objects and the calibrated
 * case among the motivations): its estimation from n ≥ 4 point correspondences, the
 * resection of a calibrated camera from a plane, and the decomposition of a calibrated
 * homography into its motions and plane normals.
 *
 * Convention: x2 ≅ H x1 — H maps the points of image 1 (or of the object plane) onto those
 * of image 2, the orientation of Hartley & Zisserman and of OpenCV (cv::findHomography(src =
 * x1, dst = x2)); OpenCV's H is this H up to scale (it fixes H33 = 1, this library
 * ‖H‖_F = 1 and det H > 0). Matrices row-major 3×3, image points n rows of 3 homogeneous
 * coordinates, as po_fundamental_8pt's. For the calibrated functions, the relative
 * orientation is that of relative.h: P1 = K1 [I | 0], P2 = K2 R [I | −T], R rotating camera
 * 1's frame into camera 2's, T the centre of camera 2 in camera 1's frame; the plane
 * nᵀ X = d (X in camera 1's frame, n unit, d > 0 its distance from centre 1); then
 * H ≅ K2 R (I − T nᵀ / d) K1⁻¹. In OpenCV's form H ≅ K (R_cv + t_cv nᵀ / d) K⁻¹
 * (cv::decomposeHomographyMat) R_cv = R, t_cv = −R T.
 *
 * On error every output is left untouched. None of these functions allocates; all are
 * reentrant.
 */
#ifndef PORIENT_HOMOGRAPHY_H
#define PORIENT_HOMOGRAPHY_H

#include "porient/common.h"

#ifdef __cplusplus
extern "C" {
#endif

/**
 * Homography from n ≥ 4 correspondences by the normalised DLT (Hartley & Zisserman 2004,
 * Alg. 4.2): both point sets Hartley-conditioned (centroid 0, RMS distance √2), h = vec H̃
 * the unit vector minimising ‖A h‖ over the rows (x̃1ᵀ, 0ᵀ, −ũ2 x̃1ᵀ), (0ᵀ, x̃1ᵀ, −ṽ2 x̃1ᵀ)
 * of x̃2 × H̃ x̃1 = 0 — the smallest eigenvector of AᵀA, streamed into 24 moment sums in one
 * pass over the points (O(n), no memory), or, where that vector would lose accuracy (tr/λ8 >
 * 1000: a point far from the others), the rows streamed into a QR factor of A and its null
 * vector, as accurate as an SVD of A —, then the conditioning undone. n = 4 has the closed
 * form H̃ = B diag(μ/λ) A⁻¹ of the two projective bases (A = [x̃1 of points 1..3], λ = A⁻¹
 * x̃1 of point 4; B, μ alike in image 2): the DLT's unique null vector, at a tenth of the
 * cost. No geometric refinement: H minimises the algebraic error of the conditioned points
 * (OpenCV's findHomography polishes its DLT by Levenberg–Marquardt on the transfer error
 * into image 2: on noisy points the two differ at the noise level; po_refine_homography
 * below is that polish).
 *
 * n       number of correspondences, ≥ 4
 * x1, x2  n×3 homogeneous image points each, x2[i] ≅ H x1[i], finite, not at infinity
 * H       out: 3×3, x2 ≅ H x1, ‖H‖_F = 1, det H > 0 (−H is the same homography)
 * returns PO_OK, PO_EINVAL (NULL), PO_ETOOFEW (n < 4), PO_ENONFINITE (NaN/Inf),
 *         PO_EDEGENERATE (a point at infinity; all points of an image coincide; n = 4 with
 *         three points collinear in either image, or two coincident; n > 4 with the system
 *         of rank < 8, σ8 ≤ 1e-11 σ1 of the conditioned A: all points collinear, all but one
 *         on a line, too few distinct points; or H singular, |det H̃| ≤ 1e-10 ‖H̃‖³ in
 *         conditioned coordinates: the points of one image collinear, not those of the
 *         other), PO_ELAPACK.
 */
PO_API po_status po_homography(size_t n, const double *x1, const double *x2, double H[9]);

/**
 * Maximum-likelihood refinement of H for points exact in image 1 (a target's known plane
 * coordinates; Hartley & Zisserman 2004, (4.6), the transfer error): H minimising
 * Σ ‖x2 − π(H x1)‖² by Levenberg–Marquardt (src/la/lm.h; H in conditioned coordinates,
 * its 9 entries with the unit norm as gauge, the analytic Jacobian), from the caller's H.
 * The cost of OpenCV's findHomography refinement (its LM stops after 10 iterations; this
 * one at convergence, a relative gain below 1e-12), and the residual of po_ransac_homography.
 *
 * n       number of correspondences, ≥ 4
 * x1, x2  n×3 homogeneous image points each, finite, not at infinity
 * H       in: the start (e.g. po_homography's), any scale and sign; out: refined, ‖H‖_F = 1,
 *         det H > 0
 * returns PO_OK, PO_EINVAL (NULL), PO_ETOOFEW (n < 4), PO_ENONFINITE (NaN/Inf),
 *         PO_EDEGENERATE (a point at infinity; an image's points coincide; the start zero or
 *         mapping points to both sides of the line at infinity; the result singular), H
 *         untouched on error.
 */
PO_API po_status po_refine_homography(size_t n, const double *x1, const double *x2,
                                      double H[9]);

/**
 * Resection of a calibrated camera from a plane: the object plane is Z = 0 of the object
 * frame, H maps its points (X, Y, 1) onto the image, x ≅ H (X, Y, 1)ᵀ (so H is
 * po_homography(n, XY1, x, H) with XY1 the n×3 rows (X, Y, 1)), and the camera is
 * P = K R [I | −X0] (one_image.h): K⁻¹ H ≅ [r1 r2 t] with t = −R X0. The scale of K⁻¹ H is
 * the mean of its first two columns' norms, its sign the one that puts the object origin in
 * front of the camera (t3 > 0: take the origin within the target), R the rotation nearest
 * (Frobenius, by an SVD) to [r1 r2 r1 × r2], X0 = −Rᵀ t. Exact for exact H; the same as
 * OpenCV's solvePnP(SOLVEPNP_IPPE) on exact points.
 *
 * H    3×3 homography plane → image, any scale and sign
 * K    3×3 calibration (invertible)
 * R    out: rotation object → camera (det +1)
 * X0   out: the projection centre in object coordinates
 * returns PO_OK, PO_EINVAL (NULL), PO_ENONFINITE, PO_EDEGENERATE (K singular, H of rank
 *         < 2 in its first two columns, or the object origin on the camera's principal
 *         plane, t3 = 0 to rounding), PO_ELAPACK.
 */
PO_API po_status po_homography_to_pose(const double H[9], const double K[9], double R[9],
                                       double X0[3]);

/**
 * Decomposition of a calibrated homography (Faugeras & Lustman 1988; the closed form of Ma,
 * Soatto, Košecká & Sastry 2004, §5.3.3): H̄ = K2⁻¹ H K1 scaled to σ2(H̄) = 1 and
 * det H̄ > 0 (both centres on the same side of the plane: so it is for any plane seen in
 * both images), then H̄ = R (I − T nᵀ / d) (file comment) has the four solutions
 * (R, T/d, n) in two pairs (R, T/d, n) and (R, −T/d, −n). T is returned in units of the
 * plane's distance d (the scale is not observable). Points on the plane in front of camera
 * 1 need nᵀ m1 > 0 (m1 = K1⁻¹ x1 with positive third coordinate); with points given, the
 * solutions that put every one of them in front of both cameras are kept (usually one or
 * two; the rest is the caller's: more points, a second plane, or the expected normal).
 *
 * Order (deterministic, independent of the LAPACK's signs): by the normal's third
 * coordinate, descending (the planes in front of camera 1 first), ties (to 1e-12) by its
 * first, then its second coordinate, descending. Pure rotation (σ1 − σ3 ≤ 1e-9: T = 0, or
 * a plane at infinity): one solution R = H̄, T = 0, n = 0. Where σ1 = σ2 or σ2 = σ3 to 1e-9
 * (T along the plane's normal) the two pairs coincide: two solutions.
 *
 * H       3×3 homography, x2 ≅ H x1, any scale and sign
 * K1, K2  3×3 calibrations of camera 1 and 2 (invertible)
 * n, x1   optional (n = 0 or x1 NULL: all solutions): n×3 homogeneous points of image 1,
 *         pixels, on the plane; their images x2 ≅ H x1 are checked too
 * R       out: R[9k … 9k+8], the rotations camera 1 → camera 2
 * T       out: T[3k … 3k+2], the base in camera 1's frame divided by d
 * N       out: N[3k … 3k+2], the unit plane normals in camera 1's frame (0 for a rotation)
 * nsol    out: the number of solutions, 1 … 4 (0 with points, when none fits: then
 *         PO_ECHEIRALITY and the outputs untouched)
 * returns PO_OK, PO_EINVAL (NULL), PO_ENONFINITE, PO_EDEGENERATE (K singular, H singular),
 *         PO_ECHEIRALITY (points given and no solution puts all in front), PO_ELAPACK.
 */
PO_API po_status po_homography_decompose(const double H[9], const double K1[9],
                                         const double K2[9], size_t n, const double *x1,
                                         double R[36], double T[12], double N[12], int *nsol);

#ifdef __cplusplus
}
#endif

#endif /* PORIENT_HOMOGRAPHY_H */
