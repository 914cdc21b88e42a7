/*
 * The homography command of the porient tool: H with x2 ≅ H x1 from
 * 'x1 y1 x2 y2' rows, by the normalised DLT or, with --ransac, the robust estimate.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cmd.h"
#include "porient.h"
#include "porient_tool.h"

/* the transfer error ‖x2 − H x1‖ (pixels) of each correspondence into r, NaN where x1 maps
 * to infinity */
static void transfer_residuals(const double H[9], size_t n, const double *x1,
                               const double *x2, double *r)
{
    size_t k;
    for (k = 0; k < n; k++) {
        const double *p = x1 + 3 * k, *q = x2 + 3 * k;
        double w = H[6] * p[0] + H[7] * p[1] + H[8] * p[2];
        double dx = (H[0] * p[0] + H[1] * p[1] + H[2] * p[2]) / w - q[0] / q[2];
        double dy = (H[3] * p[0] + H[4] * p[1] + H[5] * p[2]) / w - q[1] / q[2];
        r[k] = w != 0.0 ? hypot(dx, dy) : (double)NAN;
    }
}

int pt_cmd_homography(int argc, char **argv)
{
    const char *cmd = "homography", *file = NULL, *name;
    int i, json = 0, rc;
    double H[9], *x1, *x2, *res;
    size_t widths[1] = {4}, k;
    pt_rows rows;
    po_status st;
    pt_estimate est;
    pt_estimate_init(&est, cmd);
    for (i = 1; i < argc; i++) {
        if (pt_robust_arg(&est, argc, argv, &i, &rc)) {
            if (rc)
                return rc;
        } else if ((rc = pt_file_arg(cmd, argv[i], &json, &file))) {
            return rc;
        }
    }
    if ((rc = pt_robust_check(&est)))
        return rc;
    if ((rc = pt_load_rows(cmd, file, widths, 1, 0, &rows, &name)))
        return rc;
    res = malloc(rows.n * sizeof *res + 1);
    x1 = malloc(rows.n * 3 * sizeof *x1 + 1);
    x2 = malloc(rows.n * 3 * sizeof *x2 + 1);
    if (!res || !x1 || !x2) {
        free(res), free(x1), free(x2), pt_rows_free(&rows);
        return EX_SOFTWARE;
    }
    for (k = 0; k < rows.n; k++) {
        const double *v = rows.v + rows.stride * k;
        x1[3 * k] = v[0], x1[3 * k + 1] = v[1], x1[3 * k + 2] = 1;
        x2[3 * k] = v[2], x2[3 * k + 1] = v[3], x2[3 * k + 2] = 1;
    }
    if (est.ransac) {
        const po_robust_options *o = pt_robust_begin(&est, rows.n);
        st = o ? po_ransac_homography(rows.n, x1, x2, o, H, est.mask, &est.n_inliers)
               : PO_ENOMEM;
        if (o)
            pt_robust_end(&est, st);
    } else {
        st = po_homography(rows.n, x1, x2, H);
    }
    if (st == PO_OK) {
        transfer_residuals(H, rows.n, x1, x2, res);
        rc = pt_write_residuals(&est, &rows, NULL, res, rows.n, "transfer errors");
        pt_outlier_hint(&est, res, pt_finite_only(res, rows.n), "transfer errors");
    }
    free(x1), free(x2), free(res);
    if (st == PO_OK && rc) {
        pt_estimate_free(&est), pt_rows_free(&rows);
        return rc;
    }
    if (st) {
        fprintf(stderr, "porient %s: %s: %s (%lu correspondences)\n", cmd, name,
                po_strerror(st), (unsigned long)rows.n);
        pt_estimate_free(&est), pt_rows_free(&rows);
        return pt_exit_code(st);
    }
    if (json) {
        printf("{\"n\": %lu, ", (unsigned long)rows.n);
        pt_json_array(stdout, "H", H, 9);
        pt_robust_json(&est);
        printf("}\n");
    } else {
        printf("# homography, x2 = H x1 up to scale, row-major, |H| = 1, det H > 0 "
               "(OpenCV's findHomography: H / H[2][2])\n");
        for (k = 0; k < 3; k++) {
            pt_print_doubles(stdout, H + 3 * k, 3, " ");
            printf("\n");
        }
        pt_robust_text(&est);
    }
    pt_estimate_free(&est);
    pt_rows_free(&rows);
    return EX_OK;
}
