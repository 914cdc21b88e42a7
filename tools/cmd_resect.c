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

int pt_cmd_resect(int argc, char **argv)
{
    const char *cmd = "resect", *file = NULL, *lines = NULL;
    char *v[2], name[PO_NAME_MAX] = "";
    int i, err = 0, json = 0, haveK = 0, rc;
    size_t width = 0, height = 0, k, used = 0;
    po_exchange_header h;
    po_camera cam;
    pt_xX d;
    double K[9], R[9], X0[3], sum = 0.0, emax = 0.0, rms;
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
        } else if (pt_opt(argc, argv, &i, "--lines", 1, v, &err)) {
            if (!err)
                lines = v[0]; /* cmd_resect_lines.c */
        } else if (pt_camera_arg(cmd, argc, argv, &i, name, &width, &height, &err, &rc)) {
            if (rc)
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
    if ((rc = pt_read_xX(cmd, file, 4, "the resection", &d)))
        return rc;
    pt_xX_camera(&cam, name, width, height);
    if (est.ransac) {
        const po_robust_options *o = pt_robust_begin(&est, d.rows.n);
        st = o ? po_ransac_resection(d.rows.n, d.x, d.X, K, o, R, X0, est.mask,
                                     &est.n_inliers)
               : PO_ENOMEM;
        if (o)
            pt_robust_end(&est, st);
    } else {
        st = po_resection(d.rows.n, d.x, d.X, K, R, X0);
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
            pt_reprojection_errors(cam.P, d.rows.n, d.x, d.X, NULL, d.res, &s2, &m2);
            rc = pt_write_residuals(&est, &d.rows, NULL, d.res, d.rows.n,
                                    "reprojection errors");
            if (rc) {
                pt_xX_free(&d), pt_estimate_free(&est);
                return rc;
            }
        }
        used = pt_reprojection_errors(cam.P, d.rows.n, d.x, d.X, est.ransac ? est.mask : NULL,
                                      d.res, &sum, &emax);
    }
    if (st) {
        fprintf(stderr, "porient %s: %s: resection failed: %s\n", cmd, d.src,
                po_strerror(st));
        pt_xX_free(&d), pt_estimate_free(&est);
        return pt_exit_code(st);
    }
    rms = used ? sqrt(sum / (double)used) : 0.0;
    pt_outlier_hint(&est, d.res, used, "reprojection errors");
    if (json) {
        pt_xX_json_head(&cam, d.rows.n, rms);
        pt_json_krx(cam.K, cam.R, cam.X0);
        pt_robust_json(&est);
        printf("}\n");
        rc = EX_OK;
    } else {
        rc = pt_xX_text(cmd, &h, &cam, d.rows.n, d.src, rms, emax, est.ransac);
        if (rc == EX_OK)
            pt_robust_text(&est);
    }
    pt_estimate_free(&est);
    pt_xX_free(&d);
    return rc;
}
