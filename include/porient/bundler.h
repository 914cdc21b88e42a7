/*
 * porient — Bundler v0.3 bundle files (bundle.out): the cameras with their radial
 * distortion terms. docs/camera-files.md gives the conventions and the losses.
 *
 * Bundler's camera: x_c = R X + t (world → camera), the camera looking along −z; the
 * ideal point p = −x_c / z_c (normalised, x right, y up), the observed one
 * p' = f · ρ(p) · p with ρ(p) = 1 + k1 ‖p‖² + k2 ‖p‖⁴, in pixels from the image centre, y up
 * (Snavely's Bundler manual). So k1, k2 act on coordinates normalised by f, ideal → observed:
 * exactly COLMAP's RADIAL model with f, centred on the image centre (a radial model does
 * not see the flip of y). A camera Bundler did not reconstruct has f = 0 (all zeros).
 */
#ifndef PORIENT_BUNDLER_H
#define PORIENT_BUNDLER_H

#include <stddef.h>

#include "common.h"
#include "distortion.h"
#include "exchange.h"

#ifdef __cplusplus
extern "C" {
#endif

/** A camera of a bundle file, as stored. */
typedef struct po_bundler_camera {
    double f, k1, k2; /* focal length in pixels, radial terms on ‖p‖², ‖p‖⁴ */
    double R[9];      /* world → camera, row-major */
    double t[3];
} po_bundler_camera;

/**
 * Reads the cameras of a bundle file ("# Bundle file v0.3", "num_cameras num_points", per
 * camera "f k1 k2", three rows of R, "t"); the points that follow (position, colour, view
 * list each) are checked for their form and counts but not stored. Query with cams = NULL.
 * returns PO_OK (*ncams set); PO_EINVAL (ncams NULL, buf NULL with len > 0); PO_EPARSE
 * (no "# Bundle file v0.3" first line, wrong counts, a bad number, NaN/Inf, a view of a
 * camera beyond num_cameras, text after the last point; err->line); PO_EWORKSPACE
 * (cap < *ncams). No allocation; no line length limit (view lists are long).
 */
PO_API po_status po_bundler_read(const char *buf, size_t len, po_bundler_camera *cams,
                                 size_t cap, size_t *ncams, po_parse_error *err);

/**
 * The lens of a Bundler camera as a porient model: PO_DIST_COLMAP_RADIAL with fx = fy = f,
 * params k1, k2 and the principal point at the image centre in the convention origin
 * (PO_ORIGIN_CORNER: (w/2, h/2); PO_ORIGIN_CENTRE: (w/2 − ½, h/2 − ½); y down, the frame
 * of po_distort_points). Exact: no loss.
 * returns PO_OK; PO_EINVAL (NULL, a zero size, origin not CORNER or CENTRE);
 *         PO_EDEGENERATE (f ≤ 0: a camera Bundler did not reconstruct); PO_ENONFINITE.
 */
PO_API po_status po_bundler_distortion(const po_bundler_camera *cam, size_t width,
                                       size_t height, int origin, po_distortion *d);

#ifdef __cplusplus
}
#endif

#endif /* PORIENT_BUNDLER_H */
