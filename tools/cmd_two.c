/*
 * The two-image commands of the porient tool: fundamental (F from x1 y1 x2 y2 rows) and
 * relori (E, R and T with known K).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cmd.h"
#include "porient.h"
#include "porient_tool.h"

/* rows 'x1 y1 x2 y2' as homogeneous x1, x2 (malloc'ed); 0 if out of memory */
static int split_pairs(const pt_rows *r, double **px1, double **px2)
{
    double *x1 = malloc(r->n * 3 * sizeof *x1 + 1), *x2 = malloc(r->n * 3 * sizeof *x2 + 1);
    size_t k;
    if (!x1 || !x2) {
        free(x1), free(x2);
        return 0;
    }
    for (k = 0; k < r->n; k++) {
        const double *v = r->v + r->stride * k;
        x1[3 * k] = v[0], x1[3 * k + 1] = v[1], x1[3 * k + 2] = 1;
        x2[3 * k] = v[2], x2[3 * k + 1] = v[3], x2[3 * k + 2] = 1;
    }
    *px1 = x1;
    *px2 = x2;
    return 1;
}

/* Sampson distances (pixels) of the correspondences under F (x1ᵀ F x2 = 0) into r;
 * returns their count (a point whose distance is undefined is left out) */
/* the Sampson distance of each correspondence into r, NaN where it has none (at an
 * epipole) */
static void sampson_residuals(const double F[9], size_t n, const double *x1,
                              const double *x2, double *r)
{
    size_t k;
    for (k = 0; k < n; k++)
        if (po_sampson_distance(F, x1 + 3 * k, x2 + 3 * k, &r[k]) != PO_OK)
            r[k] = (double)NAN;
}

int pt_cmd_fundamental(int argc, char **argv)
{
    const char *cmd = "fundamental", *file = NULL, *name, *svg = NULL;
    char *v[2];
    int i, json = 0, rc, err = 0;
    double F[9], *x1, *x2, *res;
    size_t widths[1] = {4}, k, width = 0, height = 0;
    pt_rows rows;
    po_status st;
    pt_estimate est;
    pt_estimate_init(&est, cmd);
    for (i = 1; i < argc; i++) {
        if (pt_robust_arg(&est, argc, argv, &i, &rc)) {
            if (rc)
                return rc;
        } else if (pt_opt(argc, argv, &i, "--svg", 1, v, &err)) {
            svg = err ? NULL : v[0]; /* the picture of the epipolar lines: svg.c */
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
    if ((rc = pt_load_rows(cmd, file, widths, 1, 0, &rows, &name)))
        return rc;
    res = malloc(rows.n * sizeof *res + 1);
    if (!res || !split_pairs(&rows, &x1, &x2)) {
        free(res), pt_rows_free(&rows);
        return EX_SOFTWARE;
    }
    if (est.ransac) {
        const po_robust_options *o = pt_robust_begin(&est, rows.n);
        st = o ? po_ransac_fundamental(rows.n, x1, x2, o, F, est.mask, &est.n_inliers) : PO_ENOMEM;
        if (o)
            pt_robust_end(&est, st);
    } else {
        st = po_fundamental_8pt(rows.n, x1, x2, F);
    }
    if (st == PO_OK) {
        sampson_residuals(F, rows.n, x1, x2, res);
        rc = pt_write_residuals(&est, &rows, NULL, res, rows.n, "Sampson distances");
        pt_outlier_hint(&est, res, pt_finite_only(res, rows.n), "Sampson distances");
    }
    if (st == PO_OK && !rc && svg)
        rc = pt_svg_fundamental(cmd, svg, name, F, rows.n, x1, x2,
                                est.ransac ? est.mask : NULL, width, height);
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
        pt_json_array(stdout, "F", F, 9);
        pt_robust_json(&est);
        printf("}\n");
    } else {
        printf("# fundamental matrix, x1^T F x2 = 0, row-major (OpenCV's F is F^T)\n");
        for (k = 0; k < 3; k++) {
            pt_print_doubles(stdout, F + 3 * k, 3, " ");
            printf("\n");
        }
        pt_robust_text(&est);
    }
    pt_estimate_free(&est);
    pt_rows_free(&rows);
    return EX_OK;
}

/* reduced coordinates n = K⁻¹ x of (x, y, 1) */
static int reduce(const double K[9], double *x, size_t n)
{
    double a = K[0], b = K[1], c = K[2], d = K[4], e = K[5];
    size_t k;
    if (!(a != 0 && d != 0) || K[3] != 0 || K[6] != 0 || K[7] != 0 || K[8] != 1)
        return 0;
    for (k = 0; k < n; k++) {
        double y = (x[3 * k + 1] - e) / d;
        x[3 * k] = (x[3 * k] - c - b * y) / a;
        x[3 * k + 1] = y;
    }
    return 1;
}


int pt_cmd_relori(int argc, char **argv)
{
    const char *cmd = "relori", *file = NULL, *name;
    char *v[1];
    int i, err = 0, json = 0, haveK = 0, haveK2 = 0, rc;
    double K1[9], K2[9], E[9], F[9], R[9], T[3], *x1, *x2, *n1, *n2, *res;
    size_t widths[1] = {4}, nuse;
    pt_rows rows;
    po_status st;
    pt_estimate est;
    pt_estimate_init(&est, cmd);
    for (i = 1; i < argc; i++) {
        if (pt_robust_arg(&est, argc, argv, &i, &rc)) {
            if (rc)
                return rc;
        } else if (pt_opt(argc, argv, &i, "--K", 1, v, &err)) {
            if (!err && !(haveK = pt_parse_numbers(v[0], K1, 9)))
                return pt_usage_error(cmd, "--K needs 9 numbers, not '%s'", v[0]);
        } else if (pt_opt(argc, argv, &i, "--K2", 1, v, &err)) {
            if (!err && !(haveK2 = pt_parse_numbers(v[0], K2, 9)))
                return pt_usage_error(cmd, "--K2 needs 9 numbers, not '%s'", v[0]);
        } else if ((rc = pt_file_arg(cmd, argv[i], &json, &file))) {
            return rc;
        }
        if (err)
            return pt_usage_error(cmd, "option '%s' needs a value", argv[i]);
    }
    if (!haveK)
        return pt_usage_error(cmd, "--K is required%s", "");
    if ((rc = pt_robust_check(&est)))
        return rc;
    if (!haveK2)
        memcpy(K2, K1, sizeof K1);
    if ((rc = pt_load_rows(cmd, file, widths, 1, 0, &rows, &name)))
        return rc;
    res = malloc(rows.n * sizeof *res + 1);
    if (!res || !split_pairs(&rows, &x1, &x2)) {
        free(res), pt_rows_free(&rows);
        return EX_SOFTWARE;
    }
    if (!split_pairs(&rows, &n1, &n2)) {
        free(res), free(x1), free(x2), pt_rows_free(&rows);
        return EX_SOFTWARE;
    }
    /* x1, x2 in pixels (the robust E and the residuals), n1, n2 reduced */
    if (!reduce(K1, n1, rows.n) || !reduce(K2, n2, rows.n)) {
        free(x1), free(x2), free(n1), free(n2), free(res), pt_rows_free(&rows);
        return pt_usage_error(cmd, "K must be upper triangular with K33 = 1%s", "");
    }
    nuse = rows.n;
    if (est.ransac) {
        /* the robust E (5-point RANSAC), then R and T by cheirality over its inliers */
        const po_robust_options *o = pt_robust_begin(&est, rows.n);
        st = o ? po_ransac_essential(rows.n, x1, x2, K1, K2, o, E, est.mask, &est.n_inliers)
               : PO_ENOMEM;
        if (o)
            pt_robust_end(&est, st);
        if (st == PO_OK) {
            nuse = pt_keep_flagged(n1, rows.n, est.mask);
            pt_keep_flagged(n2, rows.n, est.mask);
        }
    } else {
        st = po_essential_8pt(rows.n, n1, n2, E);
    }
    if (st == PO_OK)
        st = po_relative_orientation(E, nuse, n1, n2, R, T);
    /* the Sampson distances in pixels under F = K1⁻ᵀ E K2⁻¹ */
    rc = EX_OK;
    if (st == PO_OK && po_fundamental_from_essential(E, K1, K2, F) == PO_OK) {
        sampson_residuals(F, rows.n, x1, x2, res);
        rc = pt_write_residuals(&est, &rows, NULL, res, rows.n, "Sampson distances");
        pt_outlier_hint(&est, res, pt_finite_only(res, rows.n), "Sampson distances");
    }
    free(x1), free(x2), free(n1), free(n2), free(res);
    if (st == PO_OK && rc) {
        pt_estimate_free(&est), pt_rows_free(&rows);
        return rc;
    }
    if (st) {
        if (est.ransac && nuse < rows.n)
            fprintf(stderr, "porient %s: %s: %s (the orientation from the %lu RANSAC inliers "
                    "of %lu correspondences)\n", cmd, name, po_strerror(st),
                    (unsigned long)nuse, (unsigned long)rows.n);
        else
            fprintf(stderr, "porient %s: %s: %s (%lu correspondences)\n", cmd, name,
                    po_strerror(st), (unsigned long)rows.n);
        pt_estimate_free(&est), pt_rows_free(&rows);
        return pt_exit_code(st);
    }
    if (json) {
        printf("{\"n\": %lu, ", (unsigned long)rows.n);
        pt_json_array(stdout, "E", E, 9);
        printf(", ");
        pt_json_array(stdout, "R", R, 9);
        printf(", ");
        pt_json_array(stdout, "T", T, 3);
        pt_robust_json(&est);
        printf("}\n");
    } else {
        printf("# relative orientation: P1 = [I | 0], P2 = R [I | -T], n1^T E n2 = 0\n");
        pt_print_row("E", E, 9);
        pt_print_row("R", R, 9);
        pt_print_row("T", T, 3);
        pt_robust_text(&est);
    }
    pt_estimate_free(&est);
    pt_rows_free(&rows);
    return EX_OK;
}
