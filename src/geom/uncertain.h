/*
 * Private: the checks of caller-given covariances shared by the uncertainty functions of
 * every part (geom/uncertain_tests.c; three/trifocal_covariance.c).
 */
#ifndef PORIENT_GEOM_UNCERTAIN_H
#define PORIENT_GEOM_UNCERTAIN_H

#include "porient/common.h"

/*
 * PO_OK when C (n×n row-major, 1 ≤ n ≤ POI_MAXN) is NULL (certain) or finite, symmetric
 * (|C_ij − C_ji| ≤ 1e-10 max|C|) and positive semi-definite (λmin ≥ −1e-10 λmax);
 * PO_ENONFINITE for NaN/Inf, else PO_EINVAL.
 */
po_status poi_check_cov(int n, const double *C);

#endif /* PORIENT_GEOM_UNCERTAIN_H */
