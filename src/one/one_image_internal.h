/*
 * Internal interface of one_image.c for the other parts (the robust DLT refit). Private: not
 * installed.
 */
#ifndef PORIENT_ONE_IMAGE_INTERNAL_H
#define PORIENT_ONE_IMAGE_INTERNAL_H

#include <stddef.h>

#include "porient/common.h"

/* observation i of poi_dlt_w, conditioned: image coordinates ũ, ṽ (Euclidean) and the object
 * point X̃ (homogeneous 4-vector, X̃4 = 1 or 0 at infinity) */
typedef void (*poi_dlt_row_fn)(const void *ctx, size_t i, double *uu, double *vv,
                               double Xc[4]);

/*
 * The weighted DLT in the caller's conditioning (EN §4.2 with weights): u = vec P̃ (unit,
 * row-major 3×4, conditioned) minimising Σ w_i ‖rows_i u‖² over the n ≥ 6 observations that
 * `row` gives (w NULL: 1; negative weights count as 0 on the QR path), by the normal
 * equations and Schur solver of po_dlt, or the rows' QR where N's vector would lose accuracy.
 * PO_EDEGENERATE (object points coplanar or collinear, rank below 11), PO_ELAPACK.
 */
po_status poi_dlt_w(size_t n, poi_dlt_row_fn row, const void *ctx, const double *w,
                    double u[12]);

#endif /* PORIENT_ONE_IMAGE_INTERNAL_H */
