/*
 * The three-image commands of the porient tool: trifocal (T from point triplets, lines and
 * segments) and transfer (points into image 3 under T).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cmd.h"
#include "porient.h"
#include "porient_tool.h"

/* transfer errors (pixels) into image 3 of the np point triplets p (x1, x2, x3 blocks)
 * under T into r; returns their count (a point not transferred is left out) */
/* the transfer error into image 3 of each point triplet into r, NaN where it has none (a
 * transfer to infinity) */
static void transfer_residuals(const double T[27], size_t np, const double *p, double *r)
{
    size_t k;
    for (k = 0; k < np; k++) {
        const double *x1 = p + 3 * k, *x2 = p + 3 * (np + k), *x3 = p + 3 * (2 * np + k);
        double t[3];
        r[k] = (double)NAN;
        if (po_trifocal_transfer(T, x1, x2, t) == PO_OK && t[2] != 0.0)
            r[k] = hypot(t[0] / t[2] - x3[0], t[1] / t[2] - x3[1]);
    }
}

/* --residuals of trifocal: the point triplets' transfer errors (lines have none), each at
 * its input line; p0 the triplets as read (the estimate may have compacted p) */
static int write_point_residuals(const pt_estimate *e, const pt_rows *rows, const double T[27],
                                 size_t np, const double *p0, double *res)
{
    size_t *row_of = malloc(np * sizeof *row_of + 1), k, j = 0;
    int rc;
    if (!row_of)
        return EX_SOFTWARE;
    for (k = 0; k < rows->n; k++)
        if (rows->width[k] == 6)
            row_of[j++] = k;
    transfer_residuals(T, np, p0, res);
    rc = pt_write_residuals(e, rows, row_of, res, np, "point transfer errors into image 3");
    free(row_of);
    return rc;
}

/* the point triplets p (x1, x2, x3 blocks of np rows) with mask set, in place; returns
 * their count */
static size_t keep_flagged_triplets(double *p, size_t np, const unsigned char *mask)
{
    size_t j, m = 0;
    for (j = 0; j < 3; j++)
        m = pt_keep_flagged(p + 3 * j * np, np, mask);
    for (j = 1; j < 3; j++)
        memmove(p + 3 * j * m, p + 3 * j * np, 3 * m * sizeof *p);
    return m;
}

/* the rows of trifocal: p, x1, x2, x3 blocks of np rows; l, l1, l2, l3 blocks of nl rows
 * (the homogeneous lines, then those through the segments' end points); sg, s1, s2, s3
 * blocks of ns */
static void split_rows(const pt_rows *rows, double *p, double *l, double *sg, size_t *pnp,
                       size_t *pnl, size_t *pns)
{
    size_t k, np = 0, nl = 0, ns = 0, ip = 0, il = 0, is = 0, j, nh;
    for (k = 0; k < rows->n; k++) {
        np += rows->width[k] == 6;
        nl += rows->width[k] != 6;
        ns += rows->width[k] == 12;
    }
    nh = nl - ns;
    for (k = 0; k < rows->n; k++) {
        const double *v = rows->v + rows->stride * k;
        if (rows->width[k] == 6) {
            for (j = 0; j < 3; j++) {
                p[3 * (j * np + ip)] = v[2 * j];
                p[3 * (j * np + ip) + 1] = v[2 * j + 1];
                p[3 * (j * np + ip) + 2] = 1;
            }
            ip++;
        } else if (rows->width[k] == 9) {
            for (j = 0; j < 3; j++)
                memcpy(l + 3 * (j * nl + il), v + 3 * j, 3 * sizeof *v);
            il++;
        } else {
            for (j = 0; j < 3; j++) {
                const double *e = v + 4 * j, a[3] = {e[0], e[1], 1.0};
                const double b[3] = {e[2], e[3], 1.0};
                double *h = l + 3 * (j * nl + nh + is);
                memcpy(sg + 4 * (j * ns + is), e, 4 * sizeof *e);
                h[0] = a[1] * b[2] - a[2] * b[1];
                h[1] = a[2] * b[0] - a[0] * b[2];
                h[2] = a[0] * b[1] - a[1] * b[0];
            }
            is++;
        }
    }
    *pnp = np;
    *pnl = nl;
    *pns = ns;
}

/* the tensor of --method (0 algebraic, 1 linear, 2 optimal) from the rows split_rows gave;
 * with --ransac from RANSAC's inliers (*sampled: RANSAC succeeded; p is then compacted to
 * them); *rms for optimal */
static po_status estimate_tensor(pt_estimate *est, int method, double *p, size_t np,
                                 const double *l, size_t nl, const double *sg, size_t ns,
                                 double T[27], double *rms, int *sampled)
{
    po_status st;
    if (est->ransac) {
        /* the inliers by RANSAC (7-point linear tensor, transfer error into image 3); then
         * the tensor of --method from them (linear: RANSAC's own, refined over all) */
        const po_robust_options *o = pt_robust_begin(est, np);
        st = o ? po_ransac_trifocal(np, p, p + 3 * np, p + 6 * np, o, T, est->mask,
                                    &est->n_inliers)
               : PO_ENOMEM;
        if (o)
            pt_robust_end(est, st);
        *sampled = st == PO_OK;
        if (*sampled && method != 1) {
            size_t m = keep_flagged_triplets(p, np, est->mask);
            st = method == 2
                     ? po_trifocal_optimal(m, p, p + 3 * m, p + 6 * m, T, NULL, NULL, rms)
                     : po_trifocal_algebraic(m, p, p + 3 * m, p + 6 * m, 0, NULL, NULL, NULL, T);
        }
    } else if (method == 2 && ns == 0)
        st = po_trifocal_optimal(np, p, p + 3 * np, p + 6 * np, T, NULL, NULL, rms);
    else if (method == 2)
        st = po_trifocal_optimal_segments(np, np ? p : NULL, np ? p + 3 * np : NULL,
                                          np ? p + 6 * np : NULL, ns, sg, sg + 4 * ns,
                                          sg + 8 * ns, T, NULL, NULL, rms);
    else
        st = (method == 0 ? po_trifocal_algebraic : po_trifocal_linear)(
            np, np ? p : NULL, np ? p + 3 * np : NULL, np ? p + 6 * np : NULL, nl,
            nl ? l : NULL, nl ? l + 3 * nl : NULL, nl ? l + 6 * nl : NULL, T);
    return st;
}

/* --method optimal from points: σ0 (a-priori σ = 1 px) and the standard deviations
 * σ0 √diag Σ of the entries of T (po_trifocal_optimal_covariance at the cameras of T, any
 * frame with P1 = [I | 0]: the covariance of T does not depend on it); 0 if not available */
static int optimal_precision(size_t np, const double *p, const double T[27], double *sigma0,
                             double sd[27])
{
    double P2[12], P3[12], cov[729];
    int k;
    if (po_trifocal_projections(T, P2, P3) != PO_OK ||
        po_trifocal_optimal_covariance(np, p, p + 3 * np, p + 6 * np, NULL, NULL, NULL, 1.0, P2,
                                       P3, cov, sigma0) != PO_OK)
        return 0;
    for (k = 0; k < 27; k++)
        sd[k] = *sigma0 * sqrt(cov[28 * k] > 0.0 ? cov[28 * k] : 0.0);
    return 1;
}

int pt_cmd_trifocal(int argc, char **argv)
{
    static const char *const methods[] = {"algebraic", "linear", "optimal", NULL};
    const char *cmd = "trifocal", *file = NULL, *name;
    char *val[1];
    int i, json = 0, rc, err = 0, method = 0, sampled = 0;
    double T[27], *p, *l, *sg, *res, *p0 = NULL, rms = 0.0, sigma0 = 0.0, sd[27];
    int have_sd = 0;
    size_t widths[3] = {6, 9, 12}, k, np, nl, ns;
    pt_rows rows;
    po_status st;
    pt_estimate est;
    pt_estimate_init(&est, cmd);
    for (i = 1; i < argc; i++) {
        if (pt_robust_arg(&est, argc, argv, &i, &rc)) {
            if (rc)
                return rc;
        } else if (pt_opt(argc, argv, &i, "--method", 1, val, &err)) {
            if (!err && (method = pt_word(val[0], methods)) < 0)
                return pt_usage_error(cmd, "unknown --method '%s'", val[0]);
        } else if ((rc = pt_file_arg(cmd, argv[i], &json, &file))) {
            return rc;
        }
        if (err)
            return pt_usage_error(cmd, "option '%s' needs a value", argv[i]);
    }
    if ((rc = pt_robust_check(&est)))
        return rc;
    if ((rc = pt_load_rows(cmd, file, widths, 3, 0, &rows, &name)))
        return rc;
    p = malloc(rows.n * 9 * sizeof *p + 1);
    l = malloc(rows.n * 9 * sizeof *l + 1);
    sg = malloc(rows.n * 12 * sizeof *sg + 1);
    res = malloc(rows.n * sizeof *res + 1);
    if (!p || !l || !sg || !res) {
        free(p), free(l), free(sg), free(res), pt_rows_free(&rows);
        return EX_SOFTWARE;
    }
    split_rows(&rows, p, l, sg, &np, &nl, &ns);
    if (est.ransac && nl > 0) {
        free(p), free(l), free(sg), free(res);
        fprintf(stderr, "porient %s: %s: --ransac samples point triplets only, not lines "
                "(%lu given)\n", cmd, name, (unsigned long)nl);
        pt_rows_free(&rows);
        return EX_DATAERR;
    }
    if (method == 2 && nl > ns) {
        free(p), free(l), free(sg), free(res);
        fprintf(stderr, "porient %s: %s: --method optimal needs segments (12 numbers), not "
                "homogeneous lines (%lu given)\n", cmd, name, (unsigned long)(nl - ns));
        pt_rows_free(&rows);
        return EX_DATAERR;
    }
    if (est.residuals && !(p0 = malloc(9 * np * sizeof *p0 + 1))) {
        free(p), free(l), free(sg), free(res), pt_rows_free(&rows);
        return EX_SOFTWARE;
    }
    if (p0)
        memcpy(p0, p, 9 * np * sizeof *p0);
    st = estimate_tensor(&est, method, p, np, l, nl, sg, ns, T, &rms, &sampled);
    if (st == PO_OK && method == 2 && ns == 0 && !est.ransac)
        have_sd = optimal_precision(np, p, T, &sigma0, sd);
    rc = st == PO_OK && p0 ? write_point_residuals(&est, &rows, T, np, p0, res) : EX_OK;
    if (st == PO_OK && !est.ransac) {
        transfer_residuals(T, np, p, res);
        pt_outlier_hint(&est, res, pt_finite_only(res, np), "point transfer errors into image 3");
    }
    free(p), free(l), free(sg), free(res), free(p0);
    if (st == PO_OK && rc) {
        pt_estimate_free(&est), pt_rows_free(&rows);
        return rc;
    }
    if (st) {
        if (sampled)
            fprintf(stderr, "porient %s: %s: %s (%s from the %lu RANSAC inliers of %lu point "
                    "triplets)\n", cmd, name, po_strerror(st), methods[method],
                    (unsigned long)est.n_inliers, (unsigned long)np);
        else
            fprintf(stderr, "porient %s: %s: %s (%s, %lu points, %lu lines)\n", cmd, name,
                    po_strerror(st), methods[method], (unsigned long)np, (unsigned long)nl);
        pt_estimate_free(&est), pt_rows_free(&rows);
        return pt_exit_code(st);
    }
    if (json) {
        printf("{\"method\": \"%s\", \"points\": %lu, \"lines\": %lu, \"segments\": %lu, ",
               methods[method], (unsigned long)np, (unsigned long)nl, (unsigned long)ns);
        pt_json_array(stdout, "T", T, 27);
        if (method == 2) {
            printf(", \"rms\": ");
            pt_print_doubles(stdout, &rms, 1, "");
        }
        if (have_sd) {
            printf(", \"sigma0\": ");
            pt_print_doubles(stdout, &sigma0, 1, "");
            printf(", ");
            pt_json_array(stdout, "sd_T", sd, 27);
        }
        pt_robust_json(&est);
        printf("}\n");
    } else {
        printf("# trifocal tensor (%s), T(i,j,k) at 9i + 3j + k; %lu points, %lu lines (%lu "
               "of them segments)\n", methods[method], (unsigned long)np, (unsigned long)nl,
               (unsigned long)ns);
        if (method == 2)
            printf("# reprojection RMS %.4g px\n", rms);
        for (k = 0; k < 3; k++) {
            pt_print_doubles(stdout, T + 9 * k, 9, " ");
            printf("\n");
        }
        if (have_sd) {
            printf("# sigma0 %.4g px (a-priori 1 px); standard deviations of T (sigma0 "
                   "sqrt(diag cov)):\n", sigma0);
            for (k = 0; k < 3; k++) {
                printf("# ");
                pt_print_doubles(stdout, sd + 9 * k, 9, " ");
                printf("\n");
            }
        }
        pt_robust_text(&est);
    }
    pt_estimate_free(&est);
    pt_rows_free(&rows);
    return EX_OK;
}

int pt_cmd_transfer(int argc, char **argv)
{
    const char *cmd = "transfer", *file = NULL, *tensor = NULL, *name;
    char *v[1];
    int i, err = 0, json = 0, rc;
    double T[27];
    size_t widths[1] = {4}, tw[3] = {9, 27, 3}, k, nt = 0, nbad, ngood = 0;
    char b0[PT_NUM_MAX], b1[PT_NUM_MAX];
    pt_rows rows, trows;
    for (i = 1; i < argc; i++) {
        if (pt_opt(argc, argv, &i, "--tensor", 1, v, &err))
            tensor = v[0];
        else if ((rc = pt_file_arg(cmd, argv[i], &json, &file)))
            return rc;
        if (err)
            return pt_usage_error(cmd, "option '%s' needs a value", argv[i]);
    }
    if (!tensor)
        return pt_usage_error(cmd, "--tensor FILE is required%s", "");
    if ((rc = pt_load_rows(cmd, tensor, tw, 3, 0, &trows, NULL)))
        return rc;
    for (k = 0; k < trows.n; k++) {
        if (nt + trows.width[k] > 27)
            break;
        memcpy(T + nt, trows.v + trows.stride * k, trows.width[k] * sizeof(double));
        nt += trows.width[k];
    }
    if (k != trows.n || nt != 27) {
        fprintf(stderr, "porient %s: %s: expected 27 numbers of a trifocal tensor\n", cmd,
                tensor);
        pt_rows_free(&trows);
        return EX_DATAERR;
    }
    pt_rows_free(&trows);
    /* each line is transferred on its own: a malformed line or a point that cannot be
     * transferred is reported (FILE:LINE) and the others go on; 65 at the end */
    if ((rc = pt_load_rows(cmd, file, widths, 1, 1, &rows, &name)))
        return rc;
    nbad = rows.nbad;
    if (json)
        printf("[");
    for (k = 0; k < rows.n; k++) {
        const double *r = rows.v + rows.stride * k;
        double x1[3] = {r[0], r[1], 1}, x2[3] = {r[2], r[3], 1}, x3[3];
        po_status st = po_trifocal_transfer(T, x1, x2, x3);
        if (st == PO_OK && !(isfinite(x3[0] / x3[2]) && isfinite(x3[1] / x3[2]))) {
            /* no pixel to print */
            fprintf(stderr, "porient %s: %s:%lu: the transferred point lies at infinity in "
                            "image 3\n", cmd, name, (unsigned long)rows.line[k]);
            nbad++;
            continue;
        }
        if (st) {
            fprintf(stderr, "porient %s: %s:%lu: %s\n", cmd, name, (unsigned long)rows.line[k],
                    po_strerror(st));
            if (pt_exit_code(st) != EX_DATAERR) { /* not the line's fault: stop */
                pt_rows_free(&rows);
                return pt_exit_code(st);
            }
            nbad++;
            continue;
        }
        x3[0] /= x3[2];
        x3[1] /= x3[2];
        if (json)
            printf("%s[%s, %s]", ngood ? ", " : "", pt_num(x3[0], b0), pt_num(x3[1], b1));
        else
            printf("%s %s\n", pt_num(x3[0], b0), pt_num(x3[1], b1));
        ngood++;
    }
    if (json)
        printf("]\n");
    pt_rows_free(&rows);
    if (nbad)
        fprintf(stderr, "porient %s: %s: %lu of %lu lines not transferred\n", cmd, name,
                (unsigned long)nbad, (unsigned long)(nbad + ngood));
    return nbad ? EX_DATAERR : EX_OK;
}
