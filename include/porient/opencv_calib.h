/*
 * porient — OpenCV calibration files (cv::FileStorage, YAML or XML): the camera matrix and
 * the distortion coefficients that calibrateCamera's users save, read by a small tolerant
 * reader of exactly that subset (docs/camera-files.md):
 *
 *   YAML  a top-level key at column 0, `name: !!opencv-matrix` (or `!<tag:yaml.org,2002:
 *         opencv-matrix>`), followed by more-indented `rows: R`, `cols: C`, `dt: d|f`,
 *         `data: [ v, v, … ]` (the list may span lines); `name: N` for a scalar. The
 *         `%YAML` line, `---`, comments and every other key (nested or not) are skipped.
 *   XML   `<name type_id="opencv-matrix"><rows>R</rows><cols>C</cols><dt>d</dt><data> v v
 *         … </data></name>`, `<name>N</name>` for a scalar, anywhere in the file.
 *
 * Numbers are read by porient's strict scanner (OpenCV's "800." is taken as 800; NaN,
 * Inf — YAML's .nan, .inf — hex and decimal commas are refused). The frame is OpenCV's:
 * pixels with the centre of the top-left pixel at (0, 0), y down.
 */
#ifndef PORIENT_OPENCV_CALIB_H
#define PORIENT_OPENCV_CALIB_H

#include <stddef.h>

#include "common.h"
#include "distortion.h"
#include "exchange.h"

#ifdef __cplusplus
extern "C" {
#endif

/**
 * One opencv-matrix node of a FileStorage text (YAML or XML, told by its first line).
 * name       the node's key (NUL-terminated)
 * data       out: rows·cols values, row-major, if cap is large enough
 * rows, cols out: the node's size (not NULL)
 * returns PO_OK; PO_EINVAL (NULL, buf NULL with len > 0); PO_EPARSE (no such node, the
 *         name twice, not an opencv-matrix, a dt other than d, f, i, a count of values
 *         other than rows·cols, a bad number; err->line the line); PO_EWORKSPACE (cap <
 *         rows·cols: *rows, *cols set, data untouched). No allocation.
 */
PO_API po_status po_opencv_read_matrix(const char *buf, size_t len, const char *name,
                                       double *data, size_t cap, size_t *rows, size_t *cols,
                                       po_parse_error *err);

/**
 * A calibration: `camera_matrix` (3×3; also accepted: `cameraMatrix`, `K`) and
 * `distortion_coefficients` (1×n or n×1; also `distCoeffs`, `dist_coeffs`, `D`), and the
 * optional scalars `image_width`, `image_height`.
 * K          out: the camera matrix; its skew must be 0 and its last row (0, 0, 1)
 * d          out: PO_DIST_OPENCV for 4 or 5 coefficients (k3 = 0 for 4), or
 *            PO_DIST_OPENCV_RATIONAL for 8; 12 or 14 only with s1…s4, τx, τy all zero
 *            (porient has no thin-prism or tilt model); fx fy cx cy from K
 * width, height  out: the image size, 0 when the file has none (may be NULL)
 * returns PO_OK; PO_EINVAL (NULL); PO_EPARSE (a node missing or malformed, K not of the
 *         form [[fx, s, cx], [0, fy, cy], [0, 0, 1]] with fx, fy > 0, a coefficient count
 *         other than 4, 5, 8, 12, 14); PO_EUNSUPPORTED (a nonzero skew, thin-prism or tilt
 *         term: refused rather than dropped, err says which). Outputs untouched on error.
 *         No allocation.
 */
PO_API po_status po_opencv_read_calibration(const char *buf, size_t len, double K[9],
                                            po_distortion *d, size_t *width, size_t *height,
                                            po_parse_error *err);

#ifdef __cplusplus
}
#endif

#endif /* PORIENT_OPENCV_CALIB_H */
