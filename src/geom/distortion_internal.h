/*
 * The one lens kernel behind every distortion model (src/geom/distortion.c): OpenCV's
 * rational Brown–Conrady form in normalised coordinates, which the COLMAP models are
 * subsets of and the photogrammetric correction is a relabelling of (P1 ↔ p2, P2 ↔ p1,
 * unit scale). Shared with the grid conversion of part io (src/io/distortion_grid.c).
 */
#ifndef PORIENT_DISTORTION_INTERNAL_H
#define PORIENT_DISTORTION_INTERNAL_H

#include "porient/distortion.h"

/* the internal parameter slots */
enum { POI_K1, POI_K2, POI_K3, POI_K4, POI_K5, POI_K6, POI_P1, POI_P2, POI_NSLOT };

typedef struct poi_lens {
    double fx, fy, cx, cy;  /* normalised x = (u − cx)/fx (fx = fy = 1: photogrammetric) */
    double c[POI_NSLOT];    /* k1 … k6, p1, p2 in OpenCV's meaning */
    int forward_distorts;   /* 1: the formula is ideal → observed (OpenCV, COLMAP) */
    double r2max;           /* the radial part is one-to-one for r² < r2max (may be +Inf) */
    int rational;           /* k4, k5 or k6 nonzero: the denominator b is not 1 */
} poi_lens;

/* PO_OK and L from a checked d; PO_EINVAL / PO_ENONFINITE as the public functions */
po_status poi_lens_set(const po_distortion *d, poi_lens *L);

/* the slot of parameter i of a model (i < po_distortion_nparams(model)) */
int poi_lens_slot(int model, int i);

/*
 * The formula at normalised (x, y): f = F(x, y), J = ∂F/∂(x, y) row-major (J may be NULL),
 * D = ∂F/∂c (2×POI_NSLOT row-major, may be NULL). 0 if the rational denominator b is not
 * positive (outside any calibrated region), else 1.
 */
int poi_lens_eval(const poi_lens *L, double x, double y, double f[2], double J[4],
                  double D[2 * POI_NSLOT]);

/* Solves F(x) = t by the safeguarded Newton iteration from x = t; 1 on success. */
int poi_lens_solve(const poi_lens *L, const double t[2], double x[2]);

#endif /* PORIENT_DISTORTION_INTERNAL_H */
