/*
 * EN §6 ("Three images"), DE §5: the trifocal tensor of an image triplet —
 * from the projection matrices, point and line transfer, the trilinear constraints as
 * residuals, linear estimation from points and lines, a geometrically consistent tensor
 * (Hartley's algebraic minimisation), the extraction of epipoles, fundamental matrices and
 * projection matrices, and the relative orientation of the triplet when K is known.
 *
 * Convention (EN (5) / DE (22)): with P1 = [I | 0], P2 = (r1 r2 r3 r4) and
 * P3 = (s1 s2 s3 s4) (columns), T_i = r_i s4ᵀ − r4 s_iᵀ, stored as T(i,j,k) = (T_i)_jk at
 * index 9i + 3j + k. This is the tensor T_i^{jk} of Hartley & Zisserman (2nd ed., ch. 15).
 * Line transfer (EN (6) / DE (23)): l1_i = Σ_jk l2_j l3_k T_ijk = l2ᵀ T_i l3. Point transfer
 * (EN (7) / DE (25)): x3_k = Σ_ij x1_i l2_j T_ijk for any line l2 through x2.
 *
 * Fundamental matrices follow porient's convention (DE (17)): x1ᵀ F12 x2 = 0 and
 * x1ᵀ F13 x3 = 0, the TRANSPOSE of Hartley & Zisserman's F21 and F31 (x2ᵀ F21 x1 = 0).
 *
 * Image points and lines are homogeneous 3-vectors (n×3 rows for sets), matrices
 * row-major. Nothing here allocates except po_trifocal_optimal and
 * po_trifocal_optimal_segments (one block of O(n), freed before they return); every
 * function is reentrant and leaves its outputs untouched on error.
 */
#ifndef PORIENT_THREE_IMAGES_H
#define PORIENT_THREE_IMAGES_H

#include "porient/common.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---- EN §6.1 / DE §5.1: the tensor, prediction (transfer) and constraints ---- */

/**
 * Trifocal tensor of three cameras. P1 need not be [I | 0]: the space is first transformed
 * by H = [M⁻¹, −M⁻¹p4; 0ᵀ, 1] (P1 = [M | p4]) so that P1 H = [I | 0], and T follows from
 * P2 H, P3 H by EN (5). For P1 = [I | 0] exactly, T_i = r_i s4ᵀ − r4 s_iᵀ unscaled;
 * otherwise T equals Hartley & Zisserman's determinant form up to scale.
 * returns PO_OK, PO_EINVAL (NULL), PO_ENONFINITE (NaN/Inf in the input, or T overflows),
 * PO_EDEGENERATE (P1 not a finite camera: its left 3×3 M is singular).
 */
PO_API po_status po_trifocal_from_projections(const double P1[12], const double P2[12],
                                              const double P3[12], double T[27]);

/**
 * Point transfer into image 3, EN (7) / DE (25): x3 = (Σ_i x1_i T_i)ᵀ l2 for the line l2 through x2
 * PERPENDICULAR to the epipolar line of x1 in image 2 (Hartley & Zisserman 15.2.1). The
 * epipolar line is the left null vector of G = Σ_i x1_i T_i, taken directly from the
 * tensor (the best conditioned cross product of two columns of G), so no fundamental
 * matrix is needed. This choice replaces the free indices i, j of EN (7) robustly: l2
 * crosses the epipolar line at a right angle, so the plane back-projected from l2 cuts the
 * ray of x1 transversally (the epipolar line itself would contain it). It works for
 * collinear projection centres (a strip, a video sequence), where intersecting epipolar
 * lines fails, and for points in the trifocal plane. x2 must be finite (x2[2] ≠ 0). x3 is
 * scaled to x3[2] = 1, or to unit norm if it is at infinity. About 55 ns a point.
 * returns PO_OK, PO_EINVAL, PO_ENONFINITE (NaN/Inf, or a result that overflows),
 * PO_EDEGENERATE (x1 at the epipole of image 1 or
 * T zero: no epipolar line; or the transferred point vanishes).
 */
PO_API po_status po_trifocal_transfer(const double T[27], const double x1[3],
                                      const double x2[3], double x3[3]);

/**
 * Line transfer into image 1, EN (6) / DE (23): l1_i = l2ᵀ T_i l3, unit-normalised.
 * returns PO_OK, PO_EINVAL, PO_ENONFINITE (NaN/Inf, or a result that overflows),
 * PO_EDEGENERATE (the exceptions of EN §6, when
 * ‖l1‖ ≤ 1e-11·‖T‖‖l2‖‖l3‖: the 3D line lies in an epipolar plane of cameras 2 and 3, so
 * that the planes P2ᵀl2 and P3ᵀl3 coincide; or it passes through O', the centre of camera
 * 1, so that l2 and l3 pass through the epipoles e2 and e3).
 */
PO_API po_status po_trifocal_transfer_line(const double T[27], const double l2[3],
                                           const double l3[3], double l1[3]);

/*
 * Trilinear constraints as residuals (algebraic values, zero for exact homologous
 * features; not normalised: scale the inputs as you need).
 */

/**
 * Point–point–point: the four independent of the nine entries of
 * [x2]× (Σ_i x1_i T_i) [x3]× = 0, r[2s + t] = a_sᵀ (Σ_i x1_i T_i) b_t with a_0 = (0, −w2, v2)
 * and a_1 = (w2, 0, −u2) the lines through x2 = (u2, v2, w2) parallel to the x and y axes
 * (Förstner's y- and x-coordinate planes, DE (10)), b_t likewise through x3.
 * Points should be finite (w ≠ 0), else the four are not independent.
 * returns PO_OK, PO_EINVAL, PO_ENONFINITE (NaN/Inf in the input, or a residual that
 * overflows: they are not normalised).
 */
PO_API po_status po_trifocal_residual_ppp(const double T[27], const double x1[3],
                                          const double x2[3], const double x3[3],
                                          double r[4]);

/**
 * Point–line–line: r = l2ᵀ (Σ_i x1_i T_i) l3 = x1ᵀ l1(l2, l3), zero when x1 lies on the
 * line transferred from l2, l3 (one constraint).
 * returns PO_OK, PO_EINVAL, PO_ENONFINITE (NaN/Inf in the input, or a residual that
 * overflows: they are not normalised).
 */
PO_API po_status po_trifocal_residual_pll(const double T[27], const double x1[3],
                                          const double l2[3], const double l3[3], double *r);

/**
 * Line–line–line (EN (4) / DE (21) expanded with the tensor): r = l1 × (l2ᵀ T_i l3)_i; the three
 * entries are the three determinants |e_i, P1ᵀl1, P2ᵀl2, P3ᵀl3| for P1 = [I | 0], two of
 * them independent.
 * returns PO_OK, PO_EINVAL, PO_ENONFINITE (NaN/Inf in the input, or a residual that
 * overflows: they are not normalised).
 */
PO_API po_status po_trifocal_residual_lll(const double T[27], const double l1[3],
                                          const double l2[3], const double l3[3],
                                          double r[3]);

/**
 * Förstner's determinant form for points (DE (24), EN §6.1) from the cameras:
 * r = (|A1,B1,A2,B2|, |A1,B1,A2,A3|, |A1,B1,A2,B3|) with the x- and y-coordinate planes
 * A = u·3 − w·1, B = v·3 − w·2 of each image point (DE (10); 1, 2, 3 the rows of P).
 * Evaluated with the EN §2 primitives: the ray L = A1 ∩ B1, its point X = L ∩ A2, then
 * r = (B2ᵀX, A3ᵀX, B3ᵀX) — the same 4×4 determinants up to one common sign. The first is
 * the epipolar constraint of images 1, 2. Points should be finite.
 * returns PO_OK, PO_EINVAL, PO_ENONFINITE (NaN/Inf in the input, or a residual that
 * overflows: they are not normalised).
 */
PO_API po_status po_trifocal_residual_det_points(const double P1[12], const double P2[12],
                                                 const double P3[12], const double x1[3],
                                                 const double x2[3], const double x3[3],
                                                 double r[3]);

/**
 * The line constraints of EN (4) / DE (21) from the cameras: r_i = |i, P1ᵀl1, P2ᵀl2, P3ᵀl3|
 * with i the rows of P1, evaluated as X = (P1ᵀl1) ∩ ((P2ᵀl2) ∩ (P3ᵀl3)) and r_i = (P1 X)_i,
 * equal to the determinants up to one common sign (two of the three independent).
 * returns PO_OK, PO_EINVAL, PO_ENONFINITE (NaN/Inf in the input, or a residual that
 * overflows: they are not normalised).
 */
PO_API po_status po_trifocal_residual_det_lines(const double P1[12], const double P2[12],
                                                const double P3[12], const double l1[3],
                                                const double l2[3], const double l3[3],
                                                double r[3]);

/* ---- EN §6.2 / DE §5.2: estimation ---- */

/**
 * Linear estimate of the trifocal tensor from npts point triplets (x1, x2, x3: npts×3) and
 * nlines line triplets (l1, l2, l3: nlines×3), mixed freely; pass NULL where a count is 0.
 * Each point gives the 4 constraints of po_trifocal_residual_ppp, each line 2 of
 * po_trifocal_residual_lll (the transferred line must contain two points of l1); at least
 * 26 are needed (7 points, 13 lines, or e.g. 4 points + 5 lines — lines through points
 * already used count less: a line through a used point adds only one constraint).
 * Conditioning: per image, points by Hartley's T_k (centroid to 0, RMS distance √2, as
 * po_conditioning2; for an image with fewer than 2 points, from the foot points of its
 * lines), lines by T_k⁻ᵀ; the tensor is de-conditioned at the end and unit-normalised.
 * Solution: the rows are streamed into a compact 27×27 normal matrix (exploiting their
 * Kronecker structure), whose smallest eigenvector is found by inverse iteration; when that
 * matrix is ill-conditioned (λ2 ≤ 1e-5 tr N, e.g. minimal sets), the rows are streamed
 * again into a QR factor instead, so that exact data is reproduced to ~1e-12 either way.
 * About 22–27 µs for 100 points (the benchmark), O(npts + nlines), no allocation.
 * Weighting (points and lines in one estimate): when lines are given (with or without
 * points), the tensor is first estimated from the kind with enough constraints alone
 * (points first; points alone are not reweighted); then each point's four constraints are
 * weighted by the inverse of their first-order variances and each line's two are whitened
 * by their 2×2 first-order covariance under the observation noise (Sampson-type, weights
 * bounded at (1/0.3)² times nominal), all image points having one isotropic σ and each
 * line being a segment whose two end points have that σ: THE LENGTH OF A SEGMENT IS TAKEN
 * FROM THE NORM OF ITS LINE, ‖(l_1, l_2)‖, which is the length in pixels for l = xa × xb
 * of its end points with xa[2] = xb[2] = 1 (pass lines so; a unit-normalised line counts
 * as a 1-pixel segment, its direction as imprecise; a line with l_1 = l_2 = 0 is ignored).
 * Where on its line the segment lies is not known from l: its centre is taken at the
 * line's foot point (nearest the centroid of the image's points) with an uncertain
 * position along the line (spread ≈ the half-extent of the points), which makes short
 * segments weigh less. The lines' variance factor relative to the points is 0.03, or less
 * when their residuals against the first estimate show them inconsistent with the points
 * (variance components): with the factor the residuals suggest (≈ 0.5–1 on the VGG sets)
 * lines made the point transfer worse. The weighted system is solved three times (mixed
 * input is therefore slower: about 115 µs for 50 points + 50 lines, more when the
 * weighted system is ill-conditioned and takes the QR path). Exact data stays exact.
 * Measured on the VGG sets (median transfer errors, points alone → points and lines):
 * Model House 0–2 (298 points, 30 lines) point 0.500 → 0.487 px, line 0.423 → 0.451 px
 * (given cameras: 0.476, 0.346); Corridor 0–2 (409, 69) point 0.350 → 0.319 px, line
 * 0.194 → 0.173 px (given: 0.347, 0.177). For line transfer prefer a consistent tensor:
 * the linear one has 26 dof, 8 of them inconsistent and poorly fixed by points, and they
 * enter l2ᵀ T_i l3 (Model House 0–2 from the points: po_trifocal_algebraic 0.354 px, a
 * maximum-likelihood bundle 0.377; no convergent reweighting of the linear estimate's
 * point constraints came below 0.42; see tests/data/vgg/README.md). Corridor 0–2 with ten
 * points and its 69 lines: ten evenly spread points 1.027 → 0.726 px; over 20 random
 * choices of ten the ratio to the points alone has median 0.89, 19 choices below 0.98 and
 * one at 1.25.
 * returns PO_OK, PO_EINVAL (NULL with a nonzero count), PO_ENONFINITE, PO_ETOOFEW (fewer
 * than 26 constraints), PO_EDEGENERATE (a point at infinity; conditioning impossible, e.g.
 * all points coincide; or the solution is not unique, σ26 ≤ 1e-11 σ1 of the conditioned
 * system, e.g. all points on one plane), PO_ELAPACK.
 */
PO_API po_status po_trifocal_linear(size_t npts, const double *x1, const double *x2,
                                    const double *x3, size_t nlines, const double *l1,
                                    const double *l2, const double *l3, double T[27]);

/**
 * Geometrically consistent tensor by Hartley's algebraic minimisation (Hartley & Zisserman
 * Alg. 16.2 with its iteration over the epipoles): the linear estimate of
 * po_trifocal_linear (same input, conditioning and weights), its epipoles e2, e3, then
 * T_i = a_i e3ᵀ − e2 b_iᵀ with the 18 camera entries a, b minimising the same algebraic
 * error subject to ‖T‖ = 1; then Levenberg–Marquardt over the 6 entries of e2, e3
 * (numerical Jacobian, at most 30 iterations) minimises that error further, each step
 * solving for a, b again. The result is the tensor of three cameras (18 dof); its
 * algebraic error is never above that of the single pass. About 0.8 ms for 100 points.
 * returns the codes of po_trifocal_linear.
 */
PO_API po_status po_trifocal_algebraic(size_t npts, const double *x1, const double *x2,
                                       const double *x3, size_t nlines, const double *l1,
                                       const double *l2, const double *l3, double T[27]);

/**
 * Maximum-likelihood ("gold standard") trifocal tensor from npts ≥ 7 point triplets
 * (x1, x2, x3: npts×3, homogeneous, finite), Hartley & Zisserman Algorithm 16.2: minimises
 * the reprojection error Σ_i Σ_k ‖x_ik − π(P_k X_i)‖² in pixels over P2, P3 (P1 = [I | 0])
 * and the npts points X_i, the optimum under i.i.d. isotropic Gaussian image noise. The
 * start is po_trifocal_algebraic of the points, its cameras po_trifocal_projections, each
 * X_i triangulated linearly along the ray of x1; then Levenberg–Marquardt in Hartley-
 * conditioned coordinates (residuals rescaled to pixels), X_i = (a, b, 1, ρ) (3 parameters,
 * camera 1 sees it at (a, b)), the 3×3 point blocks eliminated by the Schur complement
 * (a 24×24 reduced camera system accumulated point by point, H&Z A6.3). Gauge: P1 = [I | 0]
 * leaves H = [I 0; vᵀ λ] and the scales of P2, P3 free (6 dof); every camera step is
 * orthogonal to these 6 directions (projected out of the reduced system) and P2, P3 are
 * rescaled to unit norm after each step, leaving the 18 + 3·npts essential parameters.
 * Stops when the cost decreases by less than 1e-12 relatively, or after 200 iterations
 * (measured, 1 px noise: 4–11 for 100 points, 5–12 for 20, up to 28 for 10; with 7 or 8
 * points and a poor algebraic start the valley can be long: 6 of 60 such scenes reached
 * the limit before the minimum, the result then improving on the start, not optimal).
 * About 2 ms for 300 points on one core (0.7 ms of it the algebraic start), O(npts) an
 * iteration. On the VGG
 * triplets 0–2 it reaches the minimum of an independent bundle adjustment (median transfer
 * Model House 0.482 px points, 0.377 px lines; Corridor 0.334, 0.164).
 *
 * T    out: unit norm, its sign that of po_trifocal_algebraic's, a positive multiple of
 *      po_trifocal_from_projections of [I | 0], P2, P3
 * P2, P3  out (each may be NULL): the cameras in pixels (P1 = [I | 0]), unit Frobenius norm
 * rms  out (may be NULL): √(cost / (6 npts)), the RMS of the 6 npts coordinate residuals in
 *      pixels; for noise σ per coordinate about σ √((3 npts − 18) / (6 npts)) (6 npts
 *      observations, 3 npts + 18 unknowns: 3 npts + 33 less the 15 of the projective gauge)
 * Allocates 6·npts + 51 doubles once (malloc, freed before returning); in a build without
 * malloc (-Dmalloc=disabled) it returns PO_EUNSUPPORTED after the checks of NULL, npts,
 * NaN/Inf and points at infinity.
 * returns PO_OK, PO_EINVAL (x1, x2, x3 or T NULL), PO_ETOOFEW (npts < 7), PO_ENONFINITE,
 * PO_EDEGENERATE (a point at infinity, w = 0; all points of an image coincide; the codes
 * of po_trifocal_algebraic for degenerate data, e.g. collinear or coplanar points; a camera
 * centre at that of camera 1: camera 2 or 3 only rotated about it, its image then a
 * homography of image 1 to within 1.5 times the noise the bundle leaves), PO_ELAPACK,
 * PO_ENOMEM, PO_EUNSUPPORTED. Outputs untouched on error.
 */
PO_API po_status po_trifocal_optimal(size_t npts, const double *x1, const double *x2,
                                     const double *x3, double T[27], double P2[12],
                                     double P3[12], double *rms);

/**
 * Maximum-likelihood trifocal tensor from npts point triplets and nseg line-segment
 * triplets: po_trifocal_optimal with the segments in the bundle. s1, s2, s3: nseg×4 rows
 * (xa, ya, xb, yb), the two end points in pixels of the segment of one 3D line measured in
 * images 1, 2, 3 (the end points need not correspond between the images; NULL where nseg
 * is 0). x1, x2, x3: npts×3 homogeneous, finite (NULL where npts is 0). At least 26
 * constraints counted as po_trifocal_linear counts them, 4 a point and 2 a segment
 * (7 points, 13 segments, or e.g. 4 points + 5 segments).
 * Minimises, in pixels, Σ_i Σ_k ‖x_ik − π(P_k X_i)‖² + Σ_j Σ_k (d(a_jk, l_jk)² +
 * d(b_jk, l_jk)²), l_jk the image in camera k of the 3D line L_j and d the distance of the
 * measured end points a_jk, b_jk from it (the maximum-likelihood error of a line measured
 * by its end points, i.i.d. isotropic noise of one σ on points and end points; Hartley &
 * Zisserman 16.4, Bartoli & Sturm 2005), over P2, P3 (P1 = [I | 0]), the points and the
 * lines. Each L_j is span{A, B} (two orthonormal homogeneous 4-vectors) updated in the 4
 * directions moving A and B orthogonally to the span (a minimal local parametrisation);
 * its 4×4 block is eliminated in the Schur complement like the 3×3 point blocks. Start:
 * po_trifocal_algebraic of the points and the lines l_k = (xa, ya, 1) × (xb, yb, 1), its
 * cameras, the points triangulated along their rays in image 1, each line the least-squares
 * intersection of its three back-projected planes P_kᵀ l_k. With npts ≥ 7 a second start,
 * the cameras of po_trifocal_optimal of the points alone, and the lower of the two minima
 * is returned (the cost has local minima: Corridor 0–2 with ten points and its 69
 * segments, one of 20 random choices of ten ends at 3.42 px² from the first start, 2.35
 * from the second; others the other way round). Conditioning (over points and end points),
 * gauge, stopping rule as po_trifocal_optimal; with nseg = 0 its result.
 * Measured on the VGG triplets 0–2 with all points and segments: the minimum of an
 * independent numpy bundle started from the given cameras (tensors within 2e-7); median
 * transfer Model House (298 points, 30 segments) point 0.480 px, line 0.358 px (points
 * alone 0.482, 0.377; given cameras 0.476, 0.346), Corridor (409, 69) 0.332, 0.162 (points
 * alone 0.334, 0.164). Corridor with ten points: over 20 random choices of ten the
 * segments make the point transfer 0.46–0.97 times that of po_trifocal_optimal of the ten
 * (median 0.78). About 13 ms (Model House) and 25 ms (Corridor) on one core, of which the
 * two algebraic starts take 5.6 and 15 ms (po_trifocal_algebraic with the 69 lines 12 ms).
 *
 * T, P2, P3  out as po_trifocal_optimal (P2, P3 may be NULL)
 * rms  out (may be NULL): √(cost / (6 (npts + nseg))), the RMS in pixels of the 6 npts
 *      point coordinate residuals and the 6 nseg end-point distances
 * Allocates 6·npts + 25·nseg + 129 doubles once (malloc, freed before returning); in a
 * build without malloc it returns PO_EUNSUPPORTED after the checks of the arguments.
 * returns PO_OK, PO_EINVAL (T NULL, or x or s NULL with a nonzero count), PO_ETOOFEW
 * (4 npts + 2 nseg < 26), PO_ENONFINITE, PO_EDEGENERATE (a point at infinity; a segment
 * of zero length; all points and end points of an image coincide; the codes of
 * po_trifocal_algebraic for degenerate data; a camera centre at that of camera 1, told
 * from the points as po_trifocal_optimal does when npts ≥ 8; a start line through a camera
 * centre), PO_ELAPACK, PO_ENOMEM, PO_EUNSUPPORTED. Outputs untouched
 * on error.
 */
PO_API po_status po_trifocal_optimal_segments(size_t npts, const double *x1,
                                              const double *x2, const double *x3,
                                              size_t nseg, const double *s1,
                                              const double *s2, const double *s3,
                                              double T[27], double P2[12], double P3[12],
                                              double *rms);

/* ---- EN §6.2 "Determining the orientation parameters", DE §5.3: extraction ---- */

/**
 * Epipoles e2 (image of the centre O' of camera 1 in image 2) and e3 (in image 3), unit
 * vectors: e2 ⟂ the left null vectors of T_1, T_2, T_3, e3 ⟂ their right null vectors
 * (Hartley & Zisserman 15.1.3). For P1 = [I | 0]: e2 ≅ r4, e3 ≅ s4. Either output may be
 * NULL. Sign: the largest entry in absolute value is positive.
 * returns PO_OK, PO_EINVAL (T NULL), PO_ENONFINITE, PO_EDEGENERATE (T zero), PO_ELAPACK.
 */
PO_API po_status po_trifocal_epipoles(const double T[27], double e2[3], double e3[3]);

/**
 * Fundamental matrices of the pairs (1, 2) and (1, 3) in porient's orientation:
 * x1ᵀ F12 x2 = 0 and x1ᵀ F13 x3 = 0, i.e. F12 = ([e2]× [T_1 e3, T_2 e3, T_3 e3])ᵀ and
 * F13 = ([e3]× [T_1ᵀe2, T_2ᵀe2, T_3ᵀe2])ᵀ — the transposes of H&Z's F21, F31 (and of
 * OpenCV's). Unit Frobenius norm. Either output may be NULL.
 * returns the codes of po_trifocal_epipoles.
 */
PO_API po_status po_trifocal_fundamental(const double T[27], double F12[9], double F13[9]);

/**
 * Projection matrices with P1 = [I | 0] whose tensor equals T up to scale (H&Z 15.1.4):
 * P2 = [[T_1 e3, T_2 e3, T_3 e3] | e2], P3 = [(e3 e3ᵀ − I)[T_1ᵀe2, T_2ᵀe2, T_3ᵀe2] | e3].
 * For an exact (consistent) T, po_trifocal_from_projections(I|0, P2, P3) ≅ T; for a linear
 * estimate, pass it through po_trifocal_algebraic first.
 * returns the codes of po_trifocal_epipoles.
 */
PO_API po_status po_trifocal_projections(const double T[27], double P2[12], double P3[12]);

/**
 * Relative orientation of the triplet when the calibrations K1, K2, K3 are known
 * (EN §6.2, Euclidean case): camera 1 is K1 [I | 0]; R2, R3 are the rotations of cameras 2, 3
 * (camera 1's frame to theirs, proper) and X02, X03 their centres in camera 1's frame,
 * scaled so that ‖X02‖ = 1 (the triplet's 5 + 6 = 11 parameters). From a consistent T
 * (exact, or po_trifocal_algebraic): the tensor of the normalised coordinates K⁻¹x gives
 * the projective cameras [I|0], [Q2|e2], [Q3|e3]; the rotation of camera 2 is one of the
 * two of E = [e2]× Q2, the one for which Q2 + e2 vᵀ is a scaled rotation (the tensor tells
 * the twisted pair apart); the same v upgrades camera 3, whose base then has the scale of
 * camera 2's. The sign of the bases follows from n ≥ 1 point pairs x1, x2 (n×3, pixels):
 * most must triangulate in front of cameras 1 and 2.
 * returns PO_OK, PO_EINVAL (NULL), PO_ETOOFEW (n = 0), PO_ENONFINITE (NaN/Inf, or the
 * tensor of the normalised coordinates overflows), PO_EDEGENERATE (a K singular, T zero,
 * E not of rank 2, or no rotation fits), PO_ECHEIRALITY (neither sign puts a majority of
 * the points in front: e.g. a mirrored reconstruction, as the VGG sets), PO_ELAPACK.
 * Allocates nothing.
 */
PO_API po_status po_trifocal_orientation(const double T[27], const double K1[9],
                                         const double K2[9], const double K3[9], size_t n,
                                         const double *x1, const double *x2, double R2[9],
                                         double X02[3], double R3[9], double X03[3]);

/**
 * Euclidean (metric) trifocal tensor with the 11 orientation parameters when K1, K2, K3 are
 * known (EN §6.2, DE §5.2.3): 5 for the relative orientation of images 1, 2 (R2 and
 * the unit base X02) and 6 for image 3 (R3, X03), as in po_trifocal_orientation. Input as
 * po_trifocal_linear (with npts ≥ 1: the points fix the sign of the base). The approximate
 * values come from po_trifocal_algebraic and po_trifocal_orientation; then Levenberg–
 * Marquardt (numerical Jacobian, at most 50 iterations) minimises the same conditioned,
 * weighted algebraic error over the 11 parameters. T (unit norm) is the tensor of K1[I|0],
 * K2 R2[I|−X02], K3 R3[I|−X03].
 * returns the codes of po_trifocal_linear and po_trifocal_orientation; PO_EINVAL also for
 * a NULL K or output, PO_ETOOFEW also for npts = 0.
 */
PO_API po_status po_trifocal_euclidean(size_t npts, const double *x1, const double *x2,
                                       const double *x3, size_t nlines, const double *l1,
                                       const double *l2, const double *l3, const double K1[9],
                                       const double K2[9], const double K3[9], double T[27],
                                       double R2[9], double X02[3], double R3[9],
                                       double X03[3]);

/* ---- precision (conventions: docs/uncertainty.md) ---- */

/**
 * Point transfer into image 3 (po_trifocal_transfer, EN (7) / DE (25)) with the 2×2
 * covariance of the transferred point in pixels, to first order: Σx3 = J_T ΣTT J_Tᵀ +
 * J_1 Σ11 J_1ᵀ + J_2 Σ22 J_2ᵀ with the exact Jacobians of po_trifocal_transfer (through
 * the epipolar line of x1 and the line through x2 perpendicular to it).
 * T, x1, x2 as po_trifocal_transfer (x1, x2 finite); cov_T: the 27×27 covariance of T as
 * passed (scale and sign: a λ T has λ² ΣTT), e.g. from po_trifocal_optimal_covariance, or
 * NULL (T certain); cov_x1, cov_x2: the 2×2 covariances of the pixel coordinates of x1,
 * x2 (row-major), or NULL (certain). x3 out: the Euclidean pixel coordinates of the
 * transferred point; cov_x3 out: its 2×2 covariance. Allocates nothing.
 * returns PO_OK, PO_EINVAL (NULL T, x1, x2 or outputs; a covariance not symmetric or not
 * positive semi-definite), PO_ENONFINITE, PO_EDEGENERATE (the codes of
 * po_trifocal_transfer; x1, x2 or the transferred point at infinity). Outputs untouched
 * on error.
 */
PO_API po_status po_trifocal_transfer_covariance(const double T[27], const double cov_T[729],
                                                 const double x1[3], const double cov_x1[4],
                                                 const double x2[3], const double cov_x2[4],
                                                 double x3[2], double cov_x3[4]);

/**
 * Covariance of the maximum-likelihood tensor of po_trifocal_optimal from the normal
 * equations of its bundle at P2, P3 (the cameras po_trifocal_optimal returns): each point
 * X_i is re-estimated given the cameras (its ML position, as at the joint minimum), its
 * 3×3 block eliminated (Schur complement), the 6 gauge freedoms of P1 = [I | 0]
 * (H = [I 0; vᵀ λ], the scales of P2, P3) removed by the inner constraint (the inverse on
 * their orthogonal complement), and the 24×24 camera covariance propagated to
 * T = +T(I|0, P2, P3)/‖T‖, the tensor po_trifocal_optimal returns. cov_T (27×27) has rank
 * 18 (the 18 dof of a consistent tensor; T itself and the 8 directions off the consistent
 * tensors are in its null space), for the a-priori observation covariances: the empirical
 * one is σ0² cov_T.
 * x1, x2, x3: npts ≥ 7 triplets (npts×3, finite); cov1, cov2, cov3: the 2×2 covariances
 * of the points of each image (npts×4, row-major), or NULL, and then sigma (pixels, > 0)
 * applies to both coordinates of every point of that image.
 * sigma0 out (may be NULL): √(Ω / (3 npts − 18)), Ω the weighted sum of the squared
 * residuals (6 npts observations, 3 npts + 18 unknowns).
 * Allocates one block of about 34 KiB (the 24×24 and 27×24 matrices, off the stack); in a
 * build without malloc (-Dmalloc=disabled) it returns PO_EUNSUPPORTED after the checks of
 * the arguments. O(npts).
 * returns PO_OK, PO_EINVAL (NULL; sigma ≤ 0 where a covariance is NULL; a point
 * covariance not symmetric, not positive definite), PO_ETOOFEW (npts < 7), PO_ENONFINITE,
 * PO_EDEGENERATE (a point at infinity or projecting to infinity; the normal equations
 * singular outside the gauge: the tensor is not determined by these points, e.g. too few
 * or all on a plane with camera 1), PO_ENOMEM, PO_EUNSUPPORTED. Outputs untouched on
 * error.
 */
PO_API po_status po_trifocal_optimal_covariance(size_t npts, const double *x1,
                                                const double *x2, const double *x3,
                                                const double *cov1, const double *cov2,
                                                const double *cov3, double sigma,
                                                const double P2[12], const double P3[12],
                                                double cov_T[729], double *sigma0);

/**
 * Covariance of the maximum-likelihood tensor of po_trifocal_optimal_segments (and of
 * po_trifocal_optimal_segments_vce) from the normal equations of its bundle at P2, P3 (the
 * cameras it returns), as po_trifocal_optimal_covariance: each point and each 3D line is
 * re-estimated given the cameras (its ML position, as at the joint minimum), its 3×3 point
 * or 4×4 line block (the chart of the line's two orthonormal 4-vectors) eliminated (Schur
 * complement), the 6 gauge freedoms of P1 = [I | 0] removed by the inner constraint, the
 * 24×24 camera covariance propagated to T = +T(I|0, P2, P3)/‖T‖. cov_T (27×27) has rank
 * 18, for the a-priori precisions: the empirical covariance is σ0² cov_T.
 * x1, x2, x3, cov1, cov2, cov3, sigma: the npts point triplets and their precision as in
 * po_trifocal_optimal_covariance (sigma unused when npts = 0); s1, s2, s3: the nseg
 * segment triplets (nseg×4, xa, ya, xb, yb, pixels) as po_trifocal_optimal_segments;
 * sigma_seg (pixels, > 0): the standard deviation of each end point's distance from its
 * line (= that of its coordinates for isotropic noise); the weights of
 * po_trifocal_optimal_segments are sigma_seg = sigma, those of the _vce variant
 * sigma_seg = sigma · √(σ̂s² / σ̂p²) of its factors.
 * sigma0 out (may be NULL): √(Ω / (3 npts + 2 nseg − 18)), Ω the weighted squared residuals
 * (6 npts + 6 nseg observations, 3 npts + 4 nseg + 18 unknowns).
 * Allocates one block of about 34 KiB; in a build without malloc it returns
 * PO_EUNSUPPORTED after the checks of the arguments. O(npts + nseg).
 * returns PO_OK, PO_EINVAL (NULL P2, P3, cov_T, or x or s NULL with a nonzero count;
 * sigma ≤ 0 where a point covariance is NULL; sigma_seg ≤ 0 with segments; a point
 * covariance not symmetric or not positive definite), PO_ETOOFEW (4 npts + 2 nseg < 26
 * or 3 npts + 2 nseg ≤ 18), PO_ENONFINITE, PO_EDEGENERATE (a point at infinity or
 * projecting to infinity; a segment of zero length; a 3D line through a camera centre;
 * the normal equations singular outside the gauge), PO_ENOMEM, PO_EUNSUPPORTED. Outputs
 * untouched on error.
 */
PO_API po_status po_trifocal_optimal_segments_covariance(
    size_t npts, const double *x1, const double *x2, const double *x3, const double *cov1,
    const double *cov2, const double *cov3, double sigma, size_t nseg, const double *s1,
    const double *s2, const double *s3, double sigma_seg, const double P2[12],
    const double P3[12], double cov_T[729], double *sigma0);

/**
 * po_trifocal_optimal_segments with the weights of points and segments estimated from the
 * data (variance components, Förstner 1979 / Koch): after the minimum with one σ, the
 * variance factor of each group is σ̂g² = Ωg / rg (its squared residuals in pixels² over
 * its share of the redundancy: 3 a point, 2 a segment, less the 18 camera unknowns in
 * proportion), the segments' residuals are weighted by σ̂p² / σ̂s² (bounded to
 * [1e-4, 1e4]) and the bundle minimised again from the current tensor, until the weight
 * changes by less than 0.1% (at most 10 times). The minimum is then the maximum-likelihood
 * one for a σ of the points and another of the segments' end points.
 * factors out: σ̂p², σ̂s² (pixels², the variance factors of an a-priori σ of 1 px); with
 * npts = 0 or nseg = 0 both are the one factor cost / (3 npts + 2 nseg − 18).
 * rms out (may be NULL): as po_trifocal_optimal_segments, of the weighted residuals.
 * Measured on Corridor 0–2 with the 20 seeded choices of ten points of the tests and all
 * 69 segments (tests/three/test_segments_vce.c), the median transfer error of the 399
 * other points against po_trifocal_optimal of the ten alone: one σ (po_trifocal_optimal_
 * segments) median 0.763, worst 0.971; with the variance components median 0.740, worst
 * 0.996, better than one σ in 11 of the 20 (σ̂s² ≈ 0.016 px² throughout, σ̂p² 0.011–0.11
 * from the ten points' residuals). Slower than po_trifocal_optimal_segments by one bundle
 * (from the current tensor) an iteration.
 * Allocation and codes as po_trifocal_optimal_segments; PO_EINVAL also for factors NULL.
 */
PO_API po_status po_trifocal_optimal_segments_vce(size_t npts, const double *x1,
                                                  const double *x2, const double *x3,
                                                  size_t nseg, const double *s1,
                                                  const double *s2, const double *s3,
                                                  double T[27], double P2[12], double P3[12],
                                                  double *rms, double factors[2]);

/**
 * po_trifocal_linear with the weights of points and lines estimated from the data
 * (variance components, Förstner 1979 / Koch 1999 §3.6) instead of the hand-set factor.
 * The rows of each point and each line are weighted by the inverse of their first-order
 * variances at the current estimate exactly as po_trifocal_linear weighs them (same
 * input, conditioning, start from the points alone), so that each group's rows have one
 * variance σg² for an a-priori σ of 1 px; then σ̂g² = Ωg / rg with Ωg = tᵀ Ng t the
 * group's weighted squared residuals at the new estimate t and rg = ng − tr(N⁺ Ng fg)
 * its redundancy share (ng: 4 rows a point, 2 a line; N⁺ in the tangent space of ‖t‖ = 1;
 * the shares sum to ng,p + ng,l − 26), the lines reweighted by fl = σ̂p² / σ̂l² (bounded to
 * [1e-4, 1e4]) and the system solved again with the weights of the new estimate, until fl
 * changes by less than 0.1% (at most 20 times).
 * factors out: σ̂p², σ̂l² (pixels², the variance factors of the points' and the lines'
 * rows); with npts = 0 or nlines = 0 both are the one factor Ω / (4 npts + 2 nlines − 26).
 * The factors are relative to po_trifocal_linear's first-order model, whose bound on the
 * weights and uncertain segment position inflate the a-priori variances: on synthetic
 * scenes with one σ of 0.5 px σ̂p² ≈ 0.03–0.12, σ̂l² ≈ 0.05–0.2 px².
 * Measured (tests/three/test_linear_vce.c), median transfer error of the other points
 * against po_trifocal_linear of the ten points alone: synthetic scenes, ten points + 60
 * segments at 0.5 px, 20 seeds: median 0.50 (po_trifocal_linear with the lines 0.68),
 * worst 0.89; Corridor 0–2, the 20 seeded choices of ten points with its 69 lines: median
 * 1.35, worst 3.8 (po_trifocal_linear 0.891, worst 1.25): the residuals give the lines
 * σ̂l² ≈ 0.005–0.012 against σ̂p² ≈ 0.004–0.24, weights under which the linear (and the
 * algebraic) tensor fits the lines at the cost of the point transfer. The VGG lines'
 * errors are not those of the first-order model; prefer po_trifocal_linear there, or
 * po_trifocal_optimal_segments_vce, whose variance components do improve the transfer.
 * Allocates one block of 4 27×27 matrices (23 KiB, off the stack); in a build without
 * malloc (-Dmalloc=disabled) it returns PO_EUNSUPPORTED after the checks of the
 * arguments. Slower than po_trifocal_linear: three accumulations of the rows a step.
 * returns the codes of po_trifocal_linear; PO_EINVAL also for factors NULL; PO_ENOMEM,
 * PO_EUNSUPPORTED. Outputs untouched on error.
 */
PO_API po_status po_trifocal_linear_vce(size_t npts, const double *x1, const double *x2,
                                        const double *x3, size_t nlines, const double *l1,
                                        const double *l2, const double *l3, double T[27],
                                        double factors[2]);

/**
 * Covariance of the linear tensor of po_trifocal_linear from npts ≥ 7 point triplets alone
 * (its unweighted algebraic estimate in Hartley-conditioned coordinates), to first order:
 * the eigenvector solution t of N = Σ Aᵢᵀ Aᵢ perturbed by the observation noise,
 * δt = −(N − λ1 I)⁺ Σ Aᵢᵀ δrᵢ, so Σtt = N⁺ (Σ Aᵢᵀ Σrr,i Aᵢ) N⁺ with Σrr,i = Jᵢ Σobs,i Jᵢᵀ the
 * covariance of the four constraints of point i (H&Z 2004, 5.2; Förstner & Wrobel 4.9),
 * then propagated through the de-conditioning to the unit tensor with the sign of T.
 * The rows move with the data too (N t changes by Σ (r_e ∂a_e + a_e ∂r_e), r_e the
 * residuals): the exact first-order derivative at the data, equal to central differences
 * of po_trifocal_linear (the data-dependent conditioning aside, a second-order effect).
 * cov_T (27×27) has rank 26 (T itself in its null space; the linear tensor is not
 * consistent), its smallest singular values orders below the largest (the directions off
 * the consistent tensors are weakly excited by the noise at first order) and optimistic:
 * Monte Carlo, 30 points at 0.5 px, mean Mahalanobis² / 26 = 1.14, over the 18 largest
 * directions / 18 = 0.99 (tests/three/test_trifocal_covariance.c). Inputs as po_trifocal_optimal_covariance; T the tensor
 * po_trifocal_linear returned for these points (its sign is used).
 * sigma0 out (may be NULL): √(Ω / (3 npts − 18)), Ω = Σ rᵢᵀ Σrr,i⁺ rᵢ the squared
 * residuals of the constraints weighted by the pseudo-inverse of their covariance (the
 * four constraints of a triplet carry three conditions of its six coordinates: Σrr,i has
 * rank 3), 3 npts − 18 the redundancy of the triplets; a direct estimate's residuals
 * exceed an optimal estimate's, so σ0² is above 1 by a few percent (measured 1.02).
 * Allocates one block of 7 27×27 matrices (40 KiB, off the stack); in a build without
 * malloc (-Dmalloc=disabled) it returns PO_EUNSUPPORTED after the checks of the
 * arguments. O(npts).
 * returns PO_OK, PO_EINVAL, PO_ETOOFEW (npts < 7), PO_ENONFINITE, PO_EDEGENERATE (a point
 * at infinity; all points of an image coincide; the null vector of N not unique; a point
 * whose constraints carry fewer than three conditions), PO_ENOMEM, PO_EUNSUPPORTED.
 * Outputs untouched on error.
 */
PO_API po_status po_trifocal_linear_covariance(size_t npts, const double *x1,
                                               const double *x2, const double *x3,
                                               const double *cov1, const double *cov2,
                                               const double *cov3, double sigma,
                                               const double T[27], double cov_T[729],
                                               double *sigma0);

#ifdef __cplusplus
}
#endif

#endif /* PORIENT_THREE_IMAGES_H */
