/* Private interface of homography.c for the robust model (src/models/homography_model.c):
 * the 4-point and the weighted DLT cores on conditioned points, and the normalisation of
 * an estimate. */
#ifndef PORIENT_HOMOGRAPHY_INTERNAL_H
#define PORIENT_HOMOGRAPHY_INTERNAL_H

#include <stddef.h>

#include "conditioning.h"
#include "porient/common.h"

/* |det| of a triple of conditioned points at most POI_H_COLLINEAR times the product of
 * their norms: collinear (the 4-point form's and the robust sample's test) */
#define POI_H_COLLINEAR 1e-10

/* observation i of poi_homography_w, conditioned Euclidean coordinates: ab[0], ab[1] of
 * image 1, ab[2], ab[3] of image 2 */
typedef void (*poi_h_row_fn)(const void *ctx, size_t i, double ab[4]);

/*
 * The four-point homography on conditioned Euclidean points (u[k] = (x1, y1, x2, y2) of
 * point k): h = vec H̃ (row-major, x̃2 ≅ H̃ x̃1, not normalised) from the two projective
 * bases. 0 (h untouched) when three of the four points are collinear in either image (or
 * two coincide), POI_H_COLLINEAR; with oriented nonzero, also when the four triples do
 * not keep their orientation under H̃ (the sign of det(x̃2_i, x̃2_j, x̃2_k) / det(x̃1_i,
 * x̃1_j, x̃1_k) not the same for all four: no homography maps the points with positive
 * scales, so not all of them are images of one plane in front of both cameras).
 */
int poi_homography_4pt(const double *const u[4], int oriented, double h[9]);

/*
 * The weighted normalised DLT in the caller's conditioning: h = vec H̃ (unit, no sign fixed)
 * minimising Σ w_i ‖A_i h‖² over the n ≥ 4 observations that `row` gives (w NULL: 1;
 * negative weights count as 0), by the 24 moment sums of po_homography and the smallest
 * eigenvector of their 9×9 normal matrix, or the rows' QR where that vector would lose
 * accuracy. PO_EDEGENERATE (rank below 8), PO_ELAPACK.
 */
po_status poi_homography_w(size_t n, poi_h_row_fn row, const void *ctx, const double *w,
                           double h[9]);

/* poi_homography_w over the rows idx[i] (idx NULL: i) of cuv, n×4 conditioned (x1, y1, x2,
 * y2), without a call per row (the robust refit) */
po_status poi_homography_cuv(size_t n, const double *cuv, const size_t *idx, const double *w,
                             double h[9]);

/*
 * H = T2⁻¹ H̃ T1 (x2 ≅ H x1 for x̃2 ≅ H̃ x̃1, image 1 conditioned by c1, image 2 by c2),
 * ‖H‖_F = 1, det H > 0. 0 (H untouched) when H̃ is singular, |det H̃| ≤ POI_H_SINGULAR
 * ‖H̃‖_F³ — tested on H̃: the conditioning's own condition number (~1e5 in pixels) would
 * make the test on H meaningless —, or H not finite. H may alias Hc.
 */
#define POI_H_SINGULAR 1e-10
int poi_homography_finish(const poi_cond2 *c1, const poi_cond2 *c2, const double Hc[9],
                          double H[9]);

#endif /* PORIENT_HOMOGRAPHY_INTERNAL_H */
