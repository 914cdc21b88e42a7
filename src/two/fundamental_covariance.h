/*
 * Shared between the two-image covariances (fundamental_covariance.c, relative_covariance.c).
 */
#ifndef PORIENT_FUNDAMENTAL_COVARIANCE_H
#define PORIENT_FUNDAMENTAL_COVARIANCE_H

#include <stddef.h>

#include "porient/common.h"

/* the argument checks of the epipolar covariances: NULL, n < nmin, NaN/Inf in the points or
 * M, image points at infinity, the covariances (poi_cov2_check) */
po_status poi_epipolar_args(size_t n, size_t nmin, const double *x1, const double *x2,
                            const double *cov1, const double *cov2, double sigma,
                            const double M[9]);

/*
 * The first-order covariance (9×9, of M/‖M‖ with M's sign) of the linear estimate of
 * x1ᵀ M x2 = 0 from n correspondences (EN §5.2): rank2 = 1 with the 8-point F's rank-2
 * step (rank 7), rank2 = 0 without (rank 8); *omega the Sampson sum Σ gᵢ²/σgᵢ².
 * PO_EDEGENERATE when the configuration leaves M undetermined. cov is also the scratch
 * of the intermediate Σ: it may be written when the status is not PO_OK.
 */
po_status poi_linear_epipolar_covariance(size_t n, const double *x1, const double *x2,
                                         const double *cov1, const double *cov2, double sigma,
                                         const double M[9], int rank2, double cov[81],
                                         double *omega);

/* the same for the weighted linear estimate (rows √wᵢ aᵢ, w NULL: 1; wᵢ = 0 leaves point
 * i out of the sums but not out of the conditioning), conditioned with cond_flags
 * (POI_COND_MEAN: the 8-point F's; 0: RMS, the robust refit's); *omega Σ wᵢ gᵢ²/σgᵢ² */
po_status poi_linear_epipolar_covariance_w(size_t n, const double *x1, const double *x2,
                                           const double *w, int cond_flags,
                                           const double *cov1, const double *cov2,
                                           double sigma, const double M[9], int rank2,
                                           double cov[81], double *omega);

/* the basis (b1, b2) of the directions orthogonal to the unit base T: b1 = e_k × T / ‖·‖
 * with k the axis of the smallest |T_k|, b2 = T × b1 (po_relative_orientation_covariance) */
void poi_base_basis(const double T[3], double B[6]);

#endif /* PORIENT_FUNDAMENTAL_COVARIANCE_H */
