/*
 * Internal interface of the calibrated resection (p3p.c, resection.c) for the other parts
 * (the robust resection model). Private: not installed.
 */
#ifndef PORIENT_RESECTION_INTERNAL_H
#define PORIENT_RESECTION_INTERNAL_H

#include <stddef.h>

#include "porient/common.h"

/*
 * Lambda Twist on unit rays y (3×3, rows) and Euclidean object points Xe (3×3, rows):
 * the solutions with positive depths into R (≤ 4 × 9) and X0 (≤ 4 × 3), in the order of
 * po_resection_p3p; their number, or −1 for collinear points or two equal rays.
 */
int poi_p3p(const double y[9], const double Xe[9], double R[36], double X0[12]);

/* the unit ray of a reduced image point towards +z; 0 for x = 0 */
int poi_unit_ray(const double x[3], double y[3]);

/* observations of a resection: homogeneous pixels x (n×3) and object points X (n×4) or,
 * with euclid set, Euclidean pixels x (n×2) and object points X (n×3) (the robust model's
 * copies); the subset idx (k entries; NULL: 0..k−1) with weights w (NULL: 1) */
typedef struct poi_resect_obs {
    const double *x, *X;
    const size_t *idx;
    const double *w;
    size_t k;
    int euclid;
} poi_resect_obs;

/*
 * Levenberg–Marquardt on that cost (po_refine_resection) from R, X0 (K / K33 with K33 = 1
 * expected), over R, X0 and, by flags (PO_RESECT_FOCAL, PO_RESECT_PRINCIPAL), c and
 * xH, yH in K. In place on success; cost (may be NULL) the final cost. PO_EDEGENERATE for a
 * start with a point behind the camera, a singular normal matrix at the start.
 */
po_status poi_resection_lm(const poi_resect_obs *o, unsigned flags, double K[9], double R[9],
                           double X0[3], double *cost);

/* for resection_lines.c: the checks and the point terms of po_resection (resection.c) */
/* K / K33 into Kn and its inverse Ki; 0 unless upper triangular and regular */
int poi_resection_calibration(const double K[9], double Kn[9], double Ki[9]);
/* Σ w ‖x − π(K R (X − X0))‖², a value > bail once the partial sum exceeds it, HUGE_VAL for
 * a point behind the camera (Kn of poi_resection_calibration) */
double poi_resection_points_cost(const poi_resect_obs *o, const double K[9], const double R[9],
                                 const double X0[3], double bail);
/* N = JᵀJ (6×6, row-major) and g = −Jᵀr of that cost over (δω, δX0), R ← exp(S(δω)) R */
void poi_resection_points_normal(const poi_resect_obs *o, const double K[9], const double R[9],
                                 const double X0[3], double N[36], double g[6]);

#endif /* PORIENT_RESECTION_INTERNAL_H */
