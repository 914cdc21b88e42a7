/*
 * Spatial resection with a calibrated camera (the calibrated case of EN §4.2,
 * DE §3.3, and the "spatial resection of the third camera" of DE §5.3): the exterior orientation R, X0
 * from known object points and their images, K known.
 *
 * Conventions as one_image.h: P = K R [I | −X0], R world → camera (det R = +1), the camera
 * looking along +z; K upper triangular (any scale, K33 ≠ 0: it is used as K / K33). A
 * reduced image point is K⁻¹ x; its ray points to +z (the sign of a homogeneous point is
 * taken so that its third coordinate is ≥ 0). Cheirality: every object point is in front
 * of the camera (positive depth (R (X − X0))3) in each returned solution.
 */
#ifndef PORIENT_RESECTION_H
#define PORIENT_RESECTION_H

#include "porient/common.h"

/* robust.h's options (part robust, which part one may not include: src/LAYERS); the same
 * type as po_robust_options */
struct po_robust_options;

#ifdef __cplusplus
extern "C" {
#endif

/**
 * P3P: the spatial resection from three points, all its real solutions (≤ 4), by Lambda
 * Twist (Persson & Nordberg 2018: the pencil of the two homogeneous distance conics, its
 * singular member from a root of a cubic polished by Newton, the two planes of that member
 * by a 3×3 eigen decomposition with its known zero eigenvalue, Gauss–Newton on the three
 * distance equations; src/one/p3p.c).
 *
 * x    3×3 reduced homogeneous image points (K⁻¹ x, any scale and sign, not zero)
 * X    3×4 homogeneous object points (finite: X4 ≠ 0)
 * R    out: nsol rotations, row-major 3×3 each (R[9k..9k+8])
 * X0   out: nsol centres (X0[3k..3k+2]), P_k = K R_k [I | −X0_k]
 * nsol out: 0–4 (0: no real solution with all three points in front)
 * Order: by increasing depth λ1 of the first point, then λ2 (deterministic for given input).
 * returns PO_OK, PO_EINVAL (NULL), PO_ENONFINITE, PO_EDEGENERATE (collinear or coincident
 * object points, two equal rays, a zero image point or a point at infinity). Outputs
 * untouched on error; only the first nsol entries written.
 */
PO_API po_status po_resection_p3p(const double x[9], const double X[12], double R[36],
                                  double X0[12], int *nsol);

/**
 * PnP: the least-squares resection from n ≥ 4 points with known K: R, X0 minimising the
 * reprojection error Σ ‖x_i − π(K R (X_i − X0))‖² (pixels) over the cameras that see every
 * point in front, for planar and non-planar object points alike.
 *
 * Method (src/one/resection.c): P3P on up to four well-spread triples of the points (the
 * farthest pair, the point farthest from its line, the point farthest from that triangle's
 * plane — or from its corners when the points are planar), every solution scored on up to
 * 32 spread points, and the best few refined by Levenberg–Marquardt (poi_lm, rotation by
 * Rodrigues) on all points; the lowest cost is returned. Coverage: on noise-free data the
 * true pose is one of the P3P solutions of every triple; with noise, the P3P poses of
 * spread triples lie in the basin of the global minimum unless the noise is a sizeable part
 * of the triangle's image; the tests compare with a brute-force global minimum on noisy
 * scenes, n = 4–50, planar and not.
 *
 * x   n×3 homogeneous image points (pixels, w ≠ 0);  X  n×4 object points (X4 ≠ 0)
 * K   3×3 calibration;  R, X0  out
 * returns PO_OK, PO_EINVAL (NULL), PO_ETOOFEW (n < 4), PO_ENONFINITE, PO_EDEGENERATE (K
 * singular or not upper triangular, an image point at infinity, an object point at
 * infinity, collinear object points, or no camera with every point in front). Outputs
 * untouched on error. O(n), no allocation.
 */
PO_API po_status po_resection(size_t n, const double *x, const double *X, const double K[9],
                              double R[9], double X0[3]);

/**
 * P3L: the spatial resection from three straight lines, all its real solutions (≤ 8): the
 * direction constraints nᵀ R d = 0 of the three lines reduced to a polynomial of degree 8 in
 * tan(γ/2), R = Cᵀ Rz(γ) Rx(β) W in frames that turn the first line's n to e_z and d to e_x
 * (the parametrisation of Xu et al. 2017), its real roots by Sturm bisection, each polished
 * by Newton on (γ, β); X0 then linear from the three plane constraints nᵀ R (p − X0) = 0
 * (src/one/resection_lines.c).
 *
 * l    3×3 reduced homogeneous image lines (Kᵀ l of the lines l in pixels; any scale and
 *      sign, not the line at infinity)
 * L    3×6 Plücker object lines (direction L1..L3 ≠ 0, moment L4..L6; geometry.h)
 * R    out: nsol rotations, row-major 3×3 each (R[9k..9k+8])
 * X0   out: nsol centres (X0[3k..3k+2]), P_k = K R_k [I | −X0_k]
 * nsol out: 0–8. Order: by increasing γ (deterministic for given input). No cheirality
 *      test: an infinite line is seen by a camera in any orientation.
 * returns PO_OK, PO_EINVAL (NULL), PO_ENONFINITE, PO_EDEGENERATE (a line at infinity or off
 * the Plücker condition by more than 1e-8 ‖d‖ ‖m‖, an image line at infinity, parallel
 * lines (the rotation about their direction is free), image lines through one point
 * (object lines through one point or the centre: X0 is free)). Outputs untouched on error;
 * only the first nsol entries written. No allocation.
 */
PO_API po_status po_resection_p3l(const double l[9], const double L[18], double R[72],
                                  double X0[24], int *nsol);

/**
 * PnL: the least-squares resection with known K from n_l straight lines, alone or with n_x
 * points (n_l + n_x ≥ 3; n_x may be 0, then x, X may be NULL): R, X0 minimising
 *
 *     Σ_points ‖x_i − π(K R (X_i − X0))‖²  +  Σ_lines c² sin² θ_j,
 *
 * θ_j the angle between the observed projection plane (normal Kᵀ l_j) and the plane through
 * the centre and L_j, c = √(K11 K22). Both planes pass through the centre, so the error
 * needs no end points (what an infinite image line measures): c sin θ is about the pixel
 * distance of the two image lines near the principal point, so points and lines are weighed
 * alike. Every point must be in front of the camera (cheirality); lines have no side.
 *
 * Method: the minimal solver of po_resection_p3l on samples of three lines, two lines and a
 * point, one line and two points (the same elimination of X0) and Lambda Twist on three
 * points, a few spread samples of each type that the data allow; every pose scored on all
 * data, the best four refined by Levenberg–Marquardt over R (Rodrigues increments) and X0;
 * the lowest cost returned. With exactly minimal data (three lines; two lines and a point;
 * ...) the result is one of the ≤ 8 exact solutions: po_resection_p3l gives all.
 *
 * l   n_l×3 homogeneous image lines (pixels);  L  n_l×6 Plücker object lines
 * x   n_x×3 homogeneous image points (pixels, w ≠ 0);  X  n_x×4 object points (X4 ≠ 0)
 * K   3×3 calibration;  R, X0  out (P = K R [I | −X0])
 * returns PO_OK, PO_EINVAL (NULL), PO_ETOOFEW (n_l + n_x < 3), PO_ENONFINITE,
 * PO_EDEGENERATE (K singular or not upper triangular, a line at infinity or off the
 * Plücker condition, an image line at infinity, a point at infinity, no start, or a pose
 * the data do not fix: the normal matrix at the result with λmin / λmax ≤ 1e-10 (X0 in
 * units of the distance to the scene) — parallel lines alone, lines through one point
 * alone, lines through the centre). Outputs untouched on error. O(n), no allocation.
 */
PO_API po_status po_resection_lines(size_t n_l, const double *l, const double *L, size_t n_x,
                                    const double *x, const double *X, const double K[9],
                                    double R[9], double X0[3]);

/* flags of po_refine_resection: the interior parameters estimated with R, X0 */
#define PO_RESECT_FOCAL 1u     /* c (K11 and K22 scaled together; skew and aspect kept) */
#define PO_RESECT_PRINCIPAL 2u /* xH, yH (K13, K23) */
/* bits 8–15 are reserved for the lens distortion parameters (a later issue-15 part);
 * a call with any of them, or any other unknown bit, returns PO_EINVAL today */

/**
 * Maximum-likelihood (self-calibrating) resection: Levenberg–Marquardt from the start R,
 * X0 (and K) on Σ ‖x_i − π(K R (X_i − X0))‖² (pixels, i.i.d. Gaussian image noise), over R
 * (Rodrigues increments), X0 and, by flags, c and xH, yH. The covariance of the estimate
 * is to come with the uncertainty issue (UNCERTAINTY.md); the distortion parameters with
 * the lens model (flag bits 8–15).
 *
 * x, X   as po_resection (n ≥ 4, and 2n > the parameters: n ≥ 5 with both flags)
 * flags  0, PO_RESECT_FOCAL, PO_RESECT_PRINCIPAL or both
 * K      in: calibration; out: refined if flags ask (K / K33 otherwise untouched)
 * R, X0  in: start; out: refined
 * rms    out, may be NULL: √(Σ‖r‖² / n) in pixels at the result
 * returns PO_OK, PO_EINVAL (NULL, unknown flags), PO_ETOOFEW, PO_ENONFINITE (also for the
 * start), PO_EDEGENERATE (K singular, a point at infinity, a point behind the start camera,
 * a singular normal matrix). Outputs untouched on error. No allocation.
 */
PO_API po_status po_refine_resection(size_t n, const double *x, const double *X,
                                     unsigned flags, double K[9], double R[9], double X0[3],
                                     double *rms);

/**
 * RANSAC resection (EN §7 with the robust engine of robust.h): P3P samples (up to 4
 * models each), the reprojection error in pixels with cheirality (a point behind the camera
 * is an outlier) against opt->threshold, local optimisation by the weighted refit (the
 * Levenberg–Marquardt of po_refine_resection on the inliers), the final model refitted on
 * its inliers. opt NULL: po_robust_options_init's defaults.
 *
 * x n×3 pixels, X n×4 object points (finite), K the calibration; R, X0 out; inliers (n
 * bytes, may be NULL) and n_inliers (may be NULL) out.
 * returns PO_OK, PO_EINVAL (NULL, bad options), PO_ETOOFEW (n < 4: the sample and one to
 * check it), PO_ENONFINITE, PO_EDEGENERATE (K singular, no model found), PO_ENOMEM.
 */
PO_API po_status po_ransac_resection(size_t n, const double *x, const double *X,
                                     const double K[9], const struct po_robust_options *opt,
                                     double R[9], double X0[3], unsigned char *inliers,
                                     size_t *n_inliers);

#ifdef __cplusplus
}
#endif

#endif /* PORIENT_RESECTION_H */
