/*
 * The one-image commands of the porient tool: dlt (resection from x y X Y Z rows) and
 * decompose (K, R, X0 and angles of cameras).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cmd.h"
#include "porient.h"
#include "porient_tool.h"

/* ---- dlt ------------------------------------------------------------------------------ */

/* the reprojection errors of the points used (all, or those mask flags) into res; returns
 * their count, with the sum and the largest of their squares */
static size_t reprojection_errors(const double P[12], size_t n, const double *x,
                                  const double *X, const unsigned char *mask, double *res,
                                  double *sum, double *emax)
{
    size_t k, used = 0;
    for (k = 0; k < n; k++) {
        const double *Xk = X + 4 * k;
        double u = P[0] * Xk[0] + P[1] * Xk[1] + P[2] * Xk[2] + P[3];
        double w = P[8] * Xk[0] + P[9] * Xk[1] + P[10] * Xk[2] + P[11];
        double vv = P[4] * Xk[0] + P[5] * Xk[1] + P[6] * Xk[2] + P[7];
        double e2 = (u / w - x[3 * k]) * (u / w - x[3 * k]) +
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

/* an image name as the exchange format takes it (DE §3.1.2 files, docs/exchange-format.md):
 * 1 to PO_NAME_MAX − 1 bytes, no white space, control character or '#'; a usage error
 * (exit 2) that says which rule it breaks, never cut or changed silently */
int pt_check_name(const char *cmd, const char *s)
{
    size_t n = strlen(s), k;
    if (n == 0)
        return pt_usage_error(cmd, "--name must not be empty%s", "");
    if (n >= PO_NAME_MAX)
        return pt_usage_error(cmd, "--name is longer than 255 bytes ('%.40s...')", s);
    for (k = 0; k < n; k++)
        if ((unsigned char)s[k] <= 0x20 || s[k] == 0x7f || s[k] == '#')
            return pt_usage_error(cmd, "--name '%s' has white space, a control character or "
                                  "'#'", s);
    return EX_OK;
}

int pt_cmd_dlt(int argc, char **argv)
{
    const char *cmd = "dlt", *file = NULL, *units = "unitless", *src, *svg = NULL;
    char *v[2], name[PO_NAME_MAX] = "";
    int i, err = 0, json = 0, derived = 1, rc;
    size_t width = 0, height = 0, k, used = 0, widths[1] = {5};
    po_exchange_header h;
    po_camera cam;
    pt_rows rows;
    double *x, *X, *res, sum = 0.0, emax = 0.0, rms, sigma = 1.0;
    po_status st;
    pt_estimate est;
    pt_uncertainty unc = {0};
    pt_estimate_init(&est, cmd);
    po_exchange_header_init(&h);
    for (i = 1; i < argc; i++) {
        if (pt_robust_arg(&est, argc, argv, &i, &rc)) {
            if (rc)
                return rc;
        } else if (pt_sigma_arg(cmd, argc, argv, &i, &sigma, &rc)) {
            if (rc)
                return rc;
        } else if (pt_opt(argc, argv, &i, "--name", 1, v, &err)) {
            if (!err && (rc = pt_check_name(cmd, v[0])))
                return rc;
            if (!err)
                snprintf(name, sizeof name, "%s", v[0]);
        } else if (pt_opt(argc, argv, &i, "--size", 2, v, &err)) {
            if (!err && (rc = pt_parse_size(cmd, v, &width, &height)))
                return rc;
        } else if (pt_opt(argc, argv, &i, "--origin", 1, v, &err)) {
            if (!err && (h.origin = pt_word(v[0], pt_origins)) < 0)
                return pt_usage_error(cmd, "unknown --origin '%s'", v[0]);
        } else if (pt_opt(argc, argv, &i, "--yaxis", 1, v, &err)) {
            if (!err && (h.yaxis = pt_word(v[0], pt_yaxes)) < 0)
                return pt_usage_error(cmd, "unknown --yaxis '%s'", v[0]);
        } else if (pt_opt(argc, argv, &i, "--units", 1, v, &err)) {
            if (!err)
                units = v[0];
        } else if (pt_flag(argv[i], "--no-derived")) {
            derived = 0;
        } else if (pt_opt(argc, argv, &i, "--svg", 1, v, &err)) {
            svg = err ? NULL : v[0]; /* the picture of the residual vectors: svg.c */
        } else if ((rc = pt_file_arg(cmd, argv[i], &json, &file))) {
            return rc;
        }
        if (err)
            return pt_usage_error(cmd, "option '%s' needs a value", argv[i]);
    }
    if ((rc = pt_robust_check(&est)))
        return rc;
    if (strlen(units) >= sizeof h.units || pt_word(units, pt_units) < 0)
        return pt_usage_error(cmd, "unknown --units '%s' (m, mm, cm, km, ft, us-ft, in, "
                              "unitless)", units);
    strcpy(h.units, units);
    if (!name[0])
        pt_basename_noext(file && strcmp(file, "-") ? file : "camera", name, sizeof name);
    if ((rc = pt_load_rows(cmd, file, widths, 1, 0, &rows, &src)))
        return rc;
    if (rows.n < 6) {
        fprintf(stderr, "porient %s: %s: %lu points, the DLT needs at least 6\n", cmd, src,
                (unsigned long)rows.n);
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
        st = o ? po_ransac_dlt(rows.n, x, X, o, cam.P, est.mask, &est.n_inliers) : PO_ENOMEM;
        if (o)
            pt_robust_end(&est, st);
    } else {
        st = po_dlt(rows.n, x, X, cam.P);
    }
    if (st == PO_OK && est.residuals) { /* every point's error, inlier or not */
        double s2 = 0.0, m2 = 0.0;
        reprojection_errors(cam.P, rows.n, x, X, NULL, res, &s2, &m2);
        rc = pt_write_residuals(&est, &rows, NULL, res, rows.n, "reprojection errors");
        if (rc) {
            free(x), free(X), free(res), pt_estimate_free(&est), pt_rows_free(&rows);
            return rc;
        }
    }
    if (st == PO_OK) {
        used = reprojection_errors(cam.P, rows.n, x, X, est.ransac ? est.mask : NULL, res,
                                   &sum, &emax);
        cam.has_krx = derived && po_decompose_krx(cam.P, cam.K, cam.R, cam.X0) == PO_OK;
        /* cov P (into the file), σ0, the parameters' standard deviations */
        pt_camera_uncertainty(rows.n, x, X, est.ransac ? est.mask : NULL, sigma, &cam, &unc);
    }
    if (st == PO_OK && svg) {
        rc = pt_svg_dlt(cmd, svg, src, cam.P, rows.n, x, X, est.ransac ? est.mask : NULL,
                        width, height, used ? sqrt(sum / (double)used) : 0.0);
        if (rc) {
            free(x), free(X), free(res), pt_estimate_free(&est), pt_rows_free(&rows);
            return rc;
        }
    }
    free(x), free(X);
    if (st) {
        fprintf(stderr, "porient %s: %s: DLT failed: %s\n", cmd, src, po_strerror(st));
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
        if (cam.has_krx)
            pt_json_krx(cam.K, cam.R, cam.X0);
        pt_uncertainty_json(&unc, "camera");
        pt_robust_json(&est);
        printf("}\n");
        rc = EX_OK;
    } else {
        rc = pt_print_exchange(cmd, &h, 1, &cam, 0);
        if (rc == EX_OK) {
            printf("# dlt: %lu points of %s, reprojection RMS %.3f px, max %.3f px%s\n",
                   (unsigned long)rows.n, src, rms, sqrt(emax),
                   est.ransac ? " (of the inliers)" : "");
            pt_camera_uncertainty_text(cmd, &unc);
            pt_robust_text(&est);
        }
    }
    pt_estimate_free(&est);
    pt_rows_free(&rows);
    return rc;
}

/* ---- decompose ------------------------------------------------------------------------ */

int pt_cmd_decompose(int argc, char **argv)
{
    const char *cmd = "decompose";
    char *v[1], *files[PT_MAXPOS];
    int i, err = 0, json = 0, radians = 0, fmt = PT_FMT_PCAM, nfiles = 0, rc;
    size_t k;
    pt_camset s;
    for (i = 1; i < argc; i++) {
        if (pt_opt(argc, argv, &i, "--from", 1, v, &err)) {
            if (!err && ((fmt = pt_word(v[0], pt_formats)) < 0 || fmt > PT_FMT_VGG))
                return pt_usage_error(cmd, "--from must be pcam or vgg, not '%s'", v[0]);
        } else if (pt_flag(argv[i], "--radians")) {
            radians = 1;
        } else if ((rc = pt_files_arg(cmd, argv[i], &json, files, &nfiles))) {
            return rc;
        }
        if (err)
            return pt_usage_error(cmd, "option '%s' needs a value", argv[i]);
    }
    if ((rc = pt_read_cameras(cmd, fmt, files, nfiles, NULL, -1, -1, 0, 0, &s)))
        return rc;
    if (json)
        printf("[");
    for (k = 0; k < s.n; k++) {
        double K[9], R[9], X0[3], opk[3], q[5], f = radians ? 1.0 : 45.0 / atan(1.0), sd[11];
        po_status st = po_decompose_krx(s.cams[k].P, K, R, X0);
        if (st == PO_OK)
            st = po_rotation_to_opk(R, opk);
        if (st == PO_OK)
            st = po_calibration_to_params(K, q);
        if (st) {
            fprintf(stderr, "porient %s: image '%s': %s\n", cmd, s.cams[k].name, po_strerror(st));
            pt_camset_free(&s);
            return pt_exit_code(st);
        }
        opk[0] *= f, opk[1] *= f, opk[2] *= f;
        if (json) {
            printf("%s{\"name\": ", k ? ", " : "");
            pt_json_string(stdout, s.cams[k].name);
            pt_json_krx(K, R, X0);
            printf(", ");
            pt_json_array(stdout, "omega_phi_kappa", opk, 3);
            printf(", \"angle_unit\": \"%s\", ", radians ? "rad" : "deg");
            pt_json_array(stdout, "c_s_m_xH_yH", q, 5);
            if (s.cams[k].has_cov && pt_params_std(s.cams[k].P, s.cams[k].cov, sd)) {
                sd[5] *= f, sd[6] *= f, sd[7] *= f; /* from the file's cov P */
                printf(", ");
                pt_json_array(stdout, "std_c_s_m_xH_yH", sd, 5);
                printf(", ");
                pt_json_array(stdout, "std_omega_phi_kappa", sd + 5, 3);
                printf(", ");
                pt_json_array(stdout, "std_X0", sd + 8, 3);
            }
            printf("}");
        } else {
            printf("image %s\n", s.cams[k].name);
            pt_print_row("K", K, 9);
            pt_print_row("R", R, 9);
            pt_print_row("X0", X0, 3);
            pt_print_row(radians ? "omega_phi_kappa_rad" : "omega_phi_kappa_deg", opk, 3);
            pt_print_row("c_s_m_xH_yH", q, 5);
            if (s.cams[k].has_cov && pt_params_std(s.cams[k].P, s.cams[k].cov, sd)) {
                sd[5] *= f, sd[6] *= f, sd[7] *= f; /* from the file's cov P */
                pt_print_row("std_c_s_m_xH_yH", sd, 5);
                pt_print_row(radians ? "std_omega_phi_kappa_rad" : "std_omega_phi_kappa_deg",
                             sd + 5, 3);
                pt_print_row("std_X0", sd + 8, 3);
            }
            printf("\n");
        }
    }
    if (json)
        printf("]\n");
    pt_camset_free(&s);
    return EX_OK;
}
