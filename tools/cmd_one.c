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
    const char *cmd = "dlt", *file = NULL, *units = "unitless", *svg = NULL;
    char *v[2], name[PO_NAME_MAX] = "";
    int i, err = 0, json = 0, derived = 1, rc;
    size_t width = 0, height = 0, used = 0;
    po_exchange_header h;
    po_camera cam;
    pt_xX d;
    double sum = 0.0, emax = 0.0, rms, sigma = 1.0;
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
        } else if (pt_camera_arg(cmd, argc, argv, &i, name, &width, &height, &err, &rc)) {
            if (rc)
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
    if ((rc = pt_read_xX(cmd, file, 6, "the DLT", &d)))
        return rc;
    pt_xX_camera(&cam, name, width, height);
    if (est.ransac) {
        const po_robust_options *o = pt_robust_begin(&est, d.rows.n);
        st = o ? po_ransac_dlt(d.rows.n, d.x, d.X, o, cam.P, est.mask, &est.n_inliers)
               : PO_ENOMEM;
        if (o)
            pt_robust_end(&est, st);
    } else {
        st = po_dlt(d.rows.n, d.x, d.X, cam.P);
    }
    if (st == PO_OK && est.residuals) { /* every point's error, inlier or not */
        double s2 = 0.0, m2 = 0.0;
        pt_reprojection_errors(cam.P, d.rows.n, d.x, d.X, NULL, d.res, &s2, &m2);
        rc = pt_write_residuals(&est, &d.rows, NULL, d.res, d.rows.n, "reprojection errors");
        if (rc) {
            pt_xX_free(&d), pt_estimate_free(&est);
            return rc;
        }
    }
    if (st == PO_OK) {
        used = pt_reprojection_errors(cam.P, d.rows.n, d.x, d.X, est.ransac ? est.mask : NULL,
                                      d.res, &sum, &emax);
        cam.has_krx = derived && po_decompose_krx(cam.P, cam.K, cam.R, cam.X0) == PO_OK;
        /* cov P (into the file), σ0, the parameters' standard deviations */
        pt_camera_uncertainty(d.rows.n, d.x, d.X, est.ransac ? est.mask : NULL, sigma, &cam,
                              &unc);
    }
    if (st == PO_OK && svg) {
        rc = pt_svg_dlt(cmd, svg, d.src, cam.P, d.rows.n, d.x, d.X,
                        est.ransac ? est.mask : NULL, width, height,
                        used ? sqrt(sum / (double)used) : 0.0);
        if (rc) {
            pt_xX_free(&d), pt_estimate_free(&est);
            return rc;
        }
    }
    if (st) {
        fprintf(stderr, "porient %s: %s: DLT failed: %s\n", cmd, d.src, po_strerror(st));
        pt_xX_free(&d), pt_estimate_free(&est);
        return pt_exit_code(st);
    }
    rms = used ? sqrt(sum / (double)used) : 0.0;
    pt_outlier_hint(&est, d.res, used, "reprojection errors");
    if (json) {
        pt_xX_json_head(&cam, d.rows.n, rms);
        if (cam.has_krx)
            pt_json_krx(cam.K, cam.R, cam.X0);
        pt_uncertainty_json(&unc, "camera");
        pt_robust_json(&est);
        printf("}\n");
        rc = EX_OK;
    } else {
        rc = pt_xX_text(cmd, &h, &cam, d.rows.n, d.src, rms, emax, est.ransac);
        if (rc == EX_OK) {
            pt_camera_uncertainty_text(cmd, &unc);
            pt_robust_text(&est);
        }
    }
    pt_estimate_free(&est);
    pt_xX_free(&d);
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
