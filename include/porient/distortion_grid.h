/*
 * porient — a lens distortion model (distortion.h) as the exchange format's
 * position-dependent corrections (the dK grids of DE §3.1.2, po_grid in exchange.h), and
 * back: a least-squares fit of a model's parameters to a grid. Both report the measured
 * residual of the conversion, since neither direction is exact in general (a grid is
 * bilinear between its nodes, a model is a few parameters).
 *
 * Frame: the grid's positions are those of the model, (u, v) of distortion.h. For an
 * OpenCV model that is OpenCV's pixel frame (origin at the centre of the top-left pixel,
 * y down: the exchange file's `origin centre`, `yaxis down`); for a COLMAP model COLMAP's
 * (corner, down); shift cx, cy by ±½ first to change between them. For the photogrammetric
 * model, the file's image units and frame.
 *
 * Direction: a grid holds Δ = x_a − x at the observed position x_a, with x the ideal
 * (projective) point, x = x_a − Δ(x_a) (exchange.h, P_a = dK · P). For the photogrammetric
 * model Δ is minus its correction, so its grid nodes are exact samples; for OpenCV and
 * COLMAP models each node needs the iterative undistortion.
 */
#ifndef PORIENT_DISTORTION_GRID_H
#define PORIENT_DISTORTION_GRID_H

#include <stddef.h>

#include "common.h"
#include "distortion.h"
#include "exchange.h"

#ifdef __cplusplus
extern "C" {
#endif

/**
 * Samples the model at the nodes of a grid: Δ(x_a) = x_a − undistort(x_a).
 * grid   in: nx, ny (2 … PO_GRID_MAX), x0, y0, dx, dy (> 0) and d (2·nx·ny doubles);
 *        out: d filled
 * residual  out (may be NULL): [0] the largest and [1] the RMS distance, in the grid's
 *        units, between the grid's bilinear interpolation and the model's Δ at the cell
 *        centres and edge midpoints (the points farthest from the nodes): what the
 *        conversion loses. Refine the grid until it is small enough.
 * returns PO_OK; PO_EINVAL (NULL, bad grid or model); PO_ENONFINITE (NaN/Inf in the model
 *         or the grid's geometry); PO_ENOCONVERGE (a node or test point outside the model's
 *         one-to-one region: d may be partly written). No allocation.
 */
PO_API po_status po_distortion_to_grid(const po_distortion *d, po_grid *grid,
                                       double residual[2]);

/**
 * Fits the parameters of a model to a grid by least squares (Levenberg–Marquardt, the
 * library's one driver, on the column-scaled normal equations, from zero): the residual at each
 * node is the model's closed-form direction evaluated at the grid's pair (x_a, x), in the
 * grid's units, so the fit is linear (one step) for every model but the rational ones.
 * d      in: size, model, and the frame fx, fy, cx, cy, which are held fixed (the grid
 *        cannot separate a principal point or focal length from the distortion);
 *        out: p[] fitted (the rest of p zero), on success only
 * residual  out (may be NULL): [0] the largest and [1] the RMS distance, in the grid's
 *        units, between the fitted model's Δ and the grid's at the nodes.
 * returns PO_OK; PO_EINVAL (NULL, bad grid or model, PO_DIST_NONE); PO_ENONFINITE (NaN/Inf
 *         in the grid); PO_ETOOFEW (fewer node equations than parameters);
 *         PO_EDEGENERATE (the parameters are not determined by the nodes, e.g. every node
 *         on the centre: the unit-diagonal normal matrix has a Cholesky pivot² ≤ 1e-14);
 *         PO_ENOCONVERGE (no convergence in 200 steps, or the fitted model does not invert
 *         at a node). No allocation.
 */
PO_API po_status po_distortion_from_grid(const po_grid *grid, po_distortion *d,
                                         double residual[2]);

#ifdef __cplusplus
}
#endif

#endif /* PORIENT_DISTORTION_GRID_H */
