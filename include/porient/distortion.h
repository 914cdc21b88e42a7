/*
 * porient — lens distortion models of the camera files in use (OpenCV, COLMAP, the
 * photogrammetric packages), with distortion and undistortion of points.
 *
 * Everything outside porient's projective core (DE §3.1.2: "where imaging is projective to
 * sufficient accuracy, exchange P") lives here: the position-dependent corrections that
 * make an observed image point projective. docs/camera-files.md gives each model's
 * formula, frame, sign and units with the file it comes from.
 *
 * Two directions, named the same for every model:
 *   distort     ideal (projective, x = P X) → observed (where the lens put the point)
 *   undistort   observed → ideal
 * For OpenCV and COLMAP models the formula is ideal → observed, so distortion is closed form
 * and undistortion iterative; for the photogrammetric model the formula is a correction
 * observed → ideal, so undistortion is closed form and distortion iterative. The iterative
 * direction is a safeguarded Newton iteration (the 2×2 Jacobian, backtracking on the
 * residual) that converges to ~1e-15 relative or says so (PO_ENOCONVERGE).
 *
 * Points are Euclidean image positions, n×2 row-major (u, v): a lens does not act on
 * homogeneous points. The frame of (u, v) is the frame of the camera file: see each model.
 */
#ifndef PORIENT_DISTORTION_H
#define PORIENT_DISTORTION_H

#include <stddef.h>

#include "common.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Most parameters of any model (room for models appended later: the array never shrinks). */
#define PO_DISTORTION_MAXP 16

/*
 * Distortion models; values stable and append-only. With x = (u − cx)/fx, y = (v − cy)/fy
 * (normalised ideal coordinates), r² = x² + y², the OpenCV and COLMAP models map
 *   x_d = x·a/b + 2 p1 x y + p2 (r² + 2x²),   y_d = y·a/b + p1 (r² + 2y²) + 2 p2 x y,
 *   a = 1 + k1 r² + k2 r⁴ + k3 r⁶,  b = 1 + k4 r² + k5 r⁴ + k6 r⁶,
 * and u_d = fx x_d + cx, v_d = fy y_d + cy (OpenCV's documentation of calibrateCamera;
 * COLMAP's src/colmap/sensor/models.h). Parameters p[] in the order of the file:
 */
typedef enum po_distortion_model {
    PO_DIST_NONE = 0,                /* no parameters: the identity */
    PO_DIST_OPENCV = 1,              /* k1 k2 p1 p2 k3 (OpenCV's 5 coefficients; k3 after p2) */
    PO_DIST_OPENCV_RATIONAL = 2,     /* k1 k2 p1 p2 k3 k4 k5 k6 (CALIB_RATIONAL_MODEL, 8) */
    PO_DIST_COLMAP_SIMPLE_RADIAL = 3, /* k (k1 = k, fx = fy = f) */
    PO_DIST_COLMAP_RADIAL = 4,       /* k1 k2 (fx = fy = f) */
    PO_DIST_COLMAP_OPENCV = 5,       /* k1 k2 p1 p2 (k3 = 0) */
    PO_DIST_COLMAP_FULL_OPENCV = 6,  /* k1 k2 p1 p2 k3 k4 k5 k6 (as OPENCV_RATIONAL) */
    /*
     * The photogrammetric form (Australis, PhotoModeler; the spec's Δx', Δy'): K1 K2 K3 P1
     * P2, a correction of the observed point in the image frame of the camera file (usually
     * millimetres, y up) with cx, cy = the principal point (xp, yp) in that frame and
     * x̄ = u − xp, ȳ = v − yp, r² = x̄² + ȳ² in the file's units (not normalised):
     *   u_ideal = u + x̄ (K1 r² + K2 r⁴ + K3 r⁶) + P1 (r² + 2x̄²) + 2 P2 x̄ ȳ
     *   v_ideal = v + ȳ (K1 r² + K2 r⁴ + K3 r⁶) + P2 (r² + 2ȳ²) + 2 P1 x̄ ȳ
     * K1 in units⁻², K2 units⁻⁴, K3 units⁻⁶, P1 P2 units⁻¹. fx = fy = the principal distance
     * c (carried, not used by the correction). Flipping the y axis of the frame negates P2.
     */
    PO_DIST_PHOTOGRAMMETRIC = 7
} po_distortion_model;

/*
 * A lens distortion. Starts with its size (ABI.md: structs that may grow): set it with
 * po_distortion_init; the library reads only the fields that size covers, and refuses a
 * size smaller than that of this first version (PO_EINVAL). Fields may be appended, never
 * removed or reordered; p[] is fixed at PO_DISTORTION_MAXP and unused entries are 0.
 */
typedef struct po_distortion {
    size_t size;                  /* sizeof(po_distortion), by po_distortion_init */
    int model;                    /* po_distortion_model */
    double fx, fy, cx, cy;        /* the frame of the points (see the model); fx, fy > 0 */
    double p[PO_DISTORTION_MAXP]; /* the model's parameters in the file's order */
} po_distortion;

/**
 * Sets d to the model with all parameters 0 (the identity), fx = fy = 1, cx = cy = 0, and
 * d->size = sizeof(po_distortion). returns PO_OK; PO_EINVAL (d NULL, unknown model).
 */
PO_API po_status po_distortion_init(po_distortion *d, int model);

/** The number of parameters of a model (0 for PO_DIST_NONE), −1 for an unknown model. */
PO_API int po_distortion_nparams(int model);

/**
 * Ideal → observed for n points (n×2, row-major; x and xd may alias).
 * OpenCV/COLMAP models: the formula (closed form). Photogrammetric: the inverse of the
 * correction by the safeguarded Newton iteration.
 * nfail  out: the number of points whose iteration did not converge (may be NULL); those
 *        points are set to NaN, the others are valid. In the closed-form direction only
 *        points where the rational denominator b is not positive fail.
 * returns PO_OK; PO_EINVAL (d, x or xd NULL with n > 0, size too small, unknown model,
 *         fx or fy not > 0); PO_ENONFINITE (NaN/Inf in d or x: nothing written);
 *         PO_ENOCONVERGE (some point has no inverse inside the region where the model is
 *         invertible, e.g. beyond the radius where a barrel distortion folds back; the
 *         other points are written). No allocation; reentrant.
 */
PO_API po_status po_distort_points(const po_distortion *d, size_t n, const double *x,
                                   double *xd, size_t *nfail);

/**
 * Observed → ideal for n points (n×2, row-major; xd and x may alias). OpenCV/COLMAP
 * models: Newton's method on the 2×2 Jacobian from x = xd, each step backtracked (halved)
 * until the residual decreases, stopped when the step is below 1e-15 (1 + ‖x‖) in
 * normalised coordinates, or once a step below 1e-9 (1 + ‖x‖) leaves an acceptable
 * residual (quadratic convergence: its error is below rounding), or after 50 steps; a
 * point is accepted only where the residual is
 * below 1e-13 (1 + ‖x_d‖), the Jacobian's determinant is positive and r² is below the
 * first radius where the radial part ρ(r) = r·a/b stops rising (found once per call by a
 * scan of r² in [1e-8, 1e8], ratio 1.05, and bisection): the one-to-one region around the
 * centre, the region of the calibration. Beyond it a barrel distortion folds back and the
 * equation has roots that are no image point (beyond the fold, or through the centre).
 * Photogrammetric: the correction (closed form). nfail and status as po_distort_points.
 */
PO_API po_status po_undistort_points(const po_distortion *d, size_t n, const double *xd,
                                     double *x, size_t *nfail);

#ifdef __cplusplus
}
#endif

#endif /* PORIENT_DISTORTION_H */
