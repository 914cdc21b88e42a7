/* Private interface of part two: the pieces of the F estimators that the files of the part
 * and the robust engine share (the 7-point core, the rank-2 step, the sign convention, the
 * conditioning). */
#ifndef PORIENT_TWO_IMAGES_INTERNAL_H
#define PORIENT_TWO_IMAGES_INTERNAL_H

#include <stddef.h>

#include "conditioning.h"

/* Scale n values to unit norm with the entry of largest magnitude positive (the library's
 * sign of F and E). Returns 0, leaving M unchanged, when M = 0 or not finite. */
int poi_normalize_signed(double *M, size_t n);

/* Unit null vectors of a 3×3 F: e1ᵀ F = 0, F e2 = 0 (epipolar.c, signs not fixed);
 * PO_EDEGENERATE if rank F < 2. */
po_status poi_null_vectors_F(const double F[9], double e1[3], double e2[3]);

/* E scaled to ‖E‖ = √2 with the entry of largest magnitude positive (essential.c): the
 * library's normalisation of E (include/porient/relative.h). */
void poi_essential_scale(double E[9]);

/* EN §5.2 steps 1–3: F := the nearest rank-2 matrix (Frobenius), in place; the smallest
 * singular triple by a 3×3 one-sided Jacobi SVD. */
void poi_enforce_rank2(double F[9]);

/*
 * The null vector f (unit) of a symmetric 9×9 normal matrix M (rank ≥ 8 required: λ2 >
 * 1e-12 λmax) by the full eigensolver; 1 on success, 0 otherwise.
 */
int poi_normal9_null(const double M[81], double f[9]);

/*
 * poi_normal9_null by inverse iteration from the warm start f0 (a model close to the
 * answer, as in a refit; any scale), several times faster; anything doubtful (no Cholesky
 * factor, no convergence, a small λ2) goes to poi_normal9_null. 1 on success.
 */
int poi_normal9_null_warm(const double M[81], const double f0[9], double f[9]);

/*
 * The Hartley conditioning of the 8-point algorithm for both images of n correspondences
 * (centroid to the origin, mean distance √2, two_images.c), as conditioning.h's poi_cond2.
 * PO_EDEGENERATE (points at infinity, all points coincident), PO_ENONFINITE.
 */
po_status poi_fundamental_condition(size_t n, const double *x1, const double *x2, poi_cond2 *c1,
                                    poi_cond2 *c2);

/*
 * The weighted 8-point of the robust F refit: f (unit, conditioned, rank not enforced) the
 * null vector of the rows √w_i (x̃1 ⊗ x̃2)ᵀ of k correspondences, row idx[i] (idx NULL: i) of
 * cuv (x̃1, ỹ1, x̃2, ỹ2: conditioned Euclidean coordinates, 4 a row), weights w (NULL: 1;
 * negative ones count as 0 on the QR path), from the warm start f0 (the current F,
 * conditioned; required). PO_OK, or the PO_EDEGENERATE of poi_qr_null (rank below 8).
 */
po_status poi_fundamental_8pt_w(size_t k, const double *cuv, const size_t *idx,
                                const double *w, const double f0[9], double f[9]);

/* poi_fundamental_7pt_core flag: drop roots violating the oriented epipolar constraint */
#define POI_F7_ORIENTED 1
/* poi_fundamental_7pt_core flag: threshold pivoting (see f7_eliminate), for the sampler */
#define POI_F7_THRESHOLD 2

/*
 * The 7-point algorithm (EN §5.2) on already conditioned Euclidean points: u[k] =
 * (u1, v1, u2, v2) of correspondence k, image 1 then image 2, each image conditioned so that
 * its coordinates are of order one (Hartley; the caller's transform, undone by the caller).
 * F1, F2, an orthonormal basis of the null space of the 7×9 system x1ᵀ F x2 = 0 (Gaussian
 * elimination with partial pivoting), give the cubic det(F1 + s F2) = 0, solved in closed
 * form (one Newton step per root); a vanishing s³ coefficient adds the root s = ∞ (F = F2).
 * With POI_F7_ORIENTED a root is dropped when the seven points violate the oriented epipolar
 * constraint (Chum, Werner & Matas 2004), which holds for every all-inlier sample of points
 * in front of both cameras (the conditioning keeps it: it does not flip signs). With
 * POI_F7_THRESHOLD the elimination pivots only when the natural pivot is below 1e-3 of its
 * column's largest entry (threshold pivoting: faster, residuals ≤ 1e-11 relative instead
 * of ≤ 3e-12): for the robust sampler, not for po_fundamental_7pt.
 *
 * Fc   out: Fc[9k … 9k+8] for k < the return value, conditioned, x1ᵀ Fc x2 = 0; the larger
 *      of the two coefficients of F1, F2 is 1 (no norm or sign fixed); ordered by ascending
 *      s, s = ∞ last
 * returns the number of solutions 0 … 3: 0 when the system has rank < 7 (a pivot below
 * 1e-10 of the first: repeated points, a planar scene…), the input is not finite, or no
 * real root survives. Allocates nothing.
 */
int poi_fundamental_7pt_core(const double *const u[7], int flags, double Fc[27]);

#endif /* PORIENT_TWO_IMAGES_INTERNAL_H */
