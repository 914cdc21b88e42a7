/*
 * The shared pieces of the uncertainty layer (docs/uncertainty.md): checks
 * of the callers' covariances, the pseudo-inverse of a normal matrix in the tangent space of
 * a normalised estimate, and first-order propagation Σyy = J Σxx Jᵀ. Used by the one- and
 * two-image covariances (src/one/dlt_covariance.c, src/two/fundamental_covariance.c,
 * src/two/relative_covariance.c).
 */
#ifndef PORIENT_COVARIANCE_INTERNAL_H
#define PORIENT_COVARIANCE_INTERNAL_H

#include <stddef.h>

#include "porient/common.h"

/* the largest order these kernels take (P: 12; work arrays on the stack, 1.2 KiB each) */
#define POI_COV_MAXN 12

/*
 * The image-point precision of the uncertainty functions: cov (n×4, row-major 2×2 per point,
 * pixels²) or, when cov is NULL, σ² I with sigma > 0. Each 2×2 must be finite
 * (PO_ENONFINITE), symmetric to 1e-12 of its diagonal and positive definite (PO_EINVAL); a
 * NaN sigma is PO_ENONFINITE, a sigma ≤ 0 or infinite PO_EINVAL.
 */
po_status poi_cov2_check(size_t n, const double *cov, double sigma);

/* the 2×2 covariance of point i (cov + 4 i or σ² I) */
void poi_cov2_get(const double *cov, double sigma, size_t i, double C[4]);

/* the inverse of a positive definite 2×2 */
void poi_cov2_inverse(const double C[4], double W[4]);

/*
 * A caller's covariance of an estimate (n×n, n ≤ POI_COV_MAXN): finite (PO_ENONFINITE),
 * symmetric to 1e-9 of its largest entry and positive semi-definite, its smallest eigenvalue ≥ −1e-9 of
 * its largest (PO_EINVAL). Singular is allowed: homogeneous entities have singular
 * covariances (UNCERTAINTY.md). PO_ELAPACK when the eigen kernel fails.
 */
po_status poi_cov_check_psd(int n, const double *C);

/*
 * The pseudo-inverse of the symmetric positive semi-definite normal matrix N (n×n,
 * n ≤ POI_COV_MAXN) in the tangent space orthogonal to the k orthonormal rows of B (k×n; the normalisation ‖p‖ = 1
 * and constraints such as det F = 0): with Π = I − BᵀB, Ninv = (Π N Π)⁺ on the complement of
 * B, from the symmetric eigen decomposition of Π N Π + τ BᵀB (τ = tr N / n, so that B's
 * directions are eigenvectors that Π then removes). PO_EDEGENERATE when an eigenvalue of the
 * tangent part is at most 1e-12 of the largest (the configuration leaves a direction
 * undetermined: no finite-looking covariance for it), PO_ELAPACK.
 */
po_status poi_tangent_pinv(int n, const double *N, int k, const double *B, double *Ninv);

/* Y = J X Jᵀ for J m×n, X n×n (symmetric result, symmetrised), m, n ≤ POI_COV_MAXN; Y may not
 * alias */
void poi_propagate(int m, int n, const double *J, const double *X, double *Y);

#endif /* PORIENT_COVARIANCE_INTERNAL_H */
