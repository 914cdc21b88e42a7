/*
 * The resect command of the porient tool: the spatial resection with known K
 * (resection.h) from 'x y X Y Z' rows, least squares (po_resection) or robust
 * (po_ransac_resection), the camera written in the exchange format as dlt writes it.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cmd.h"
#include "porient.h"
#include "porient_tool.h"

/* the reprojection errors through P of the points used (all, or those mask flags) into
 * res; their count, with the sum and the largest of their squares. A point behind the
 * camera counts by its projection as any other (the estimate has none of its inliers so) */
static size_t errors(const double P[12], size_t n, const double *x, const double *X,
                     const unsigned char *mask, double *res, double *sum, double *emax)
{
    size_t k, used = 0;
    for (k = 0; k < n; k++) {
        const double *Xk = X + 4 * k;
        const double u = P[0] * Xk[0] + P[1] * Xk[1] + P[2] * Xk[2] + P[3];
        const double vv = P[4] * Xk[0] + P[5] * Xk[1] + P[6] * Xk[2] + P[7];
        const double w = P[8] * Xk[0] + P[9] * Xk[1] + P[10] * Xk[2] + P[11];
        const double e2 = (u / w - x[3 * k]) * (u / w - x[3 * k]) +
                          (vv / w - x[3 * k + 1]) * (vv / w - x[3 * k + 1]);
        if (mask && !mask[k])
            continue;
        res[used++] = sqrt(e2);
        *sum += e2;
        if (e2 > *emax)
            *emax = e2;
    }
    return used;
}

int pt_cmd_resect(int argc, char **argv)
{
    const char *cmd = "resect", *file = NULL, *src, *lines = NULL;
    char *v[2], name[PO_NAME_MAX] = "";
    int i, err = 0, json = 0, haveK = 0, rc;
    size_t width = 0, height = 0, k, used = 0, widths[1] = {5};
    po_exchange_header h;
    po_camera cam;
    pt_rows rows;
    double K[9], R[9], X0[3], *x, *X, *res, sum = 0.0, emax = 0.0, rms;
    po_status st;
    pt_estimate est;
    pt_estimate_init(&est, cmd);
    po_exchange_header_init(&h);
    for (i = 1; i < argc; i++) {
        if (pt_robust_arg(&est, argc, argv, &i, &rc)) {
            if (rc)
                return rc;
        } else if (pt_opt(argc, argv, &i, "--K", 1, v, &err)) {
            if (!err && !(haveK = pt_parse_numbers(v[0], K, 9)))
                return pt_usage_error(cmd, "--K needs 9 numbers, not '%s'", v[0]);
        } else if (pt_opt(argc, argv, &i, "--name", 1, v, &err)) {
            if (!err && (rc = pt_check_name(cmd, v[0]))) /* as dlt: never cut or changed */
                return rc;
            if (!err)
                snprintf(name, sizeof name, "%s", v[0]);
        } else if (pt_opt(argc, argv, &i, "--lines", 1, v, &err)) {
            if (!err)
                lines = v[0]; /* cmd_resect_lines.c */
        } else if (pt_opt(argc, argv, &i, "--size", 2, v, &err)) {
            if (!err && (rc = pt_parse_size(cmd, v, &width, &height)))
                return rc;
        } else if ((rc = pt_file_arg(cmd, argv[i], &json, &file))) {
            return rc;
        }
        if (err)
            return pt_usage_error(cmd, "option '%s' needs a value", argv[i]);
    }
    if ((rc = pt_robust_check(&est)))
        return rc;
    if (!haveK)
        return pt_usage_error(cmd, "--K is required%s", "");
    if (!name[0])
        pt_basename_noext(file && strcmp(file, "-") ? file : "camera", name, sizeof name);
    if (lines) {
        if (est.ransac || est.residuals)
            return pt_usage_error(cmd, "--lines takes neither --ransac nor --residuals%s", "");
        rc = pt_resect_lines(cmd, lines, file, K, name, width, height, json);
        pt_estimate_free(&est);
        return rc;
    }
    if ((rc = pt_load_rows(cmd, file, widths, 1, 0, &rows, &src)))
        return rc;
    if (rows.n < 4) {
        fprintf(stderr, "porient %s: %s: %lu points, the resection needs at least 4\n", cmd,
                src, (unsigned long)rows.n);
        pt_rows_free(&rows);
        return EX_DATAERR;
    }
    x = malloc(rows.n * 3 * sizeof *x);
    X = malloc(rows.n * 4 * sizeof *X);
    res = malloc(rows.n * sizeof *res);
    if (!x || !X || !res) {
        free(x), free(X), free(res), pt_rows_free(&rows);
        return EX_SOFTWARE;
    }
    for (k = 0; k < rows.n; k++) {
        const double *r = rows.v + rows.stride * k;
        x[3 * k] = r[0], x[3 * k + 1] = r[1], x[3 * k + 2] = 1.0;
        X[4 * k] = r[2], X[4 * k + 1] = r[3], X[4 * k + 2] = r[4], X[4 * k + 3] = 1.0;
    }
    po_camera_init(&cam);
    snprintf(cam.name, sizeof cam.name, "%s", name);
    cam.width = width;
    cam.height = height;
    if (est.ransac) {
        const po_robust_options *o = pt_robust_begin(&est, rows.n);
        st = o ? po_ransac_resection(rows.n, x, X, K, o, R, X0, est.mask, &est.n_inliers)
               : PO_ENOMEM;
        if (o)
            pt_robust_end(&est, st);
    } else {
        st = po_resection(rows.n, x, X, K, R, X0);
    }
    if (st == PO_OK) {
        double Kn[9];
        for (k = 0; k < 9; k++)
            Kn[k] = K[k] / K[8];
        po_compose_krx(Kn, R, X0, cam.P);
        memcpy(cam.K, Kn, sizeof Kn);
        memcpy(cam.R, R, sizeof cam.R);
        memcpy(cam.X0, X0, sizeof cam.X0);
        cam.has_krx = 1;
        if (est.residuals) { /* every point's error, inlier or not */
            double s2 = 0.0, m2 = 0.0;
            errors(cam.P, rows.n, x, X, NULL, res, &s2, &m2);
            rc = pt_write_residuals(&est, &rows, NULL, res, rows.n, "reprojection errors");
            if (rc) {
                free(x), free(X), free(res), pt_estimate_free(&est), pt_rows_free(&rows);
                return rc;
            }
        }
        used = errors(cam.P, rows.n, x, X, est.ransac ? est.mask : NULL, res, &sum, &emax);
    }
    free(x), free(X);
    if (st) {
        fprintf(stderr, "porient %s: %s: resection failed: %s\n", cmd, src, po_strerror(st));
        free(res), pt_estimate_free(&est), pt_rows_free(&rows);
        return pt_exit_code(st);
    }
    rms = used ? sqrt(sum / (double)used) : 0.0;
    pt_outlier_hint(&est, res, used, "reprojection errors");
    free(res);
    if (json) {
        char b0[PT_NUM_MAX];
        printf("{\"name\": ");
        pt_json_string(stdout, cam.name);
        printf(", \"n\": %lu, \"rms\": %s, ", (unsigned long)rows.n, pt_num(rms, b0));
        pt_json_array(stdout, "P", cam.P, 12);
        pt_json_krx(cam.K, cam.R, cam.X0);
        pt_robust_json(&est);
        printf("}\n");
        rc = EX_OK;
    } else {
        rc = pt_print_exchange(cmd, &h, 1, &cam, 0);
        if (rc == EX_OK) {
            printf("# resect: %lu points of %s, reprojection RMS %.3f px, max %.3f px%s\n",
                   (unsigned long)rows.n, src, rms, sqrt(emax),
                   est.ransac ? " (of the inliers)" : "");
            pt_robust_text(&est);
        }
    }
    pt_estimate_free(&est);
    pt_rows_free(&rows);
    return rc;
}
