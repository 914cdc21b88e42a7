/*
 * The 'x y X Y Z' point files of the one-image commands dlt and resect (cmd_one.c,
 * cmd_resect.c): the rows read into image points (w = 1) and object points (W = 1), the
 * camera they estimate set up, its reprojection errors and the lines that report them.
 * One copy, so that both commands read and report alike.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cmd.h"
#include "porient.h"
#include "porient_tool.h"

/* the rows of file (NULL or "-": stdin) as n ≥ min correspondences into d (x n×3, X n×4,
 * res n, all allocated; d->src the input's name); fewer is a data error that says what needs
 * at least min ("the DLT"). 0 or the exit code, with nothing left to free */
int pt_read_xX(const char *cmd, const char *file, size_t min, const char *what, pt_xX *d)
{
    size_t k, widths[1] = {5};
    int rc;
    memset(d, 0, sizeof *d);
    if ((rc = pt_load_rows(cmd, file, widths, 1, 0, &d->rows, &d->src)))
        return rc;
    if (d->rows.n < min) {
        fprintf(stderr, "porient %s: %s: %lu points, %s needs at least %lu\n", cmd, d->src,
                (unsigned long)d->rows.n, what, (unsigned long)min);
        pt_rows_free(&d->rows);
        return EX_DATAERR;
    }
    d->x = malloc(d->rows.n * 3 * sizeof *d->x);
    d->X = malloc(d->rows.n * 4 * sizeof *d->X);
    d->res = malloc(d->rows.n * sizeof *d->res);
    if (!d->x || !d->X || !d->res) {
        pt_xX_free(d);
        return EX_SOFTWARE;
    }
    for (k = 0; k < d->rows.n; k++) {
        const double *r = d->rows.v + d->rows.stride * k;
        double *x = d->x + 3 * k, *X = d->X + 4 * k;
        x[0] = r[0], x[1] = r[1], x[2] = 1.0;
        X[0] = r[2], X[1] = r[3], X[2] = r[4], X[3] = 1.0;
    }
    return EX_OK;
}

void pt_xX_free(pt_xX *d)
{
    free(d->x), free(d->X), free(d->res);
    d->x = d->X = d->res = NULL;
    pt_rows_free(&d->rows);
}

/* --name NAME (pt_check_name: never cut or changed) and --size W H of the camera written:
 * 1 if argv[*i] is one of them (*err = 1 when its values are missing; *rc a usage error's
 * exit code, or 0), else 0 */
int pt_camera_arg(const char *cmd, int argc, char **argv, int *i, char name[PO_NAME_MAX],
                  size_t *width, size_t *height, int *err, int *rc)
{
    char *v[2];
    *rc = 0;
    if (pt_opt(argc, argv, i, "--name", 1, v, err)) {
        if (!*err && !(*rc = pt_check_name(cmd, v[0])))
            snprintf(name, PO_NAME_MAX, "%s", v[0]);
        return 1;
    }
    if (pt_opt(argc, argv, i, "--size", 2, v, err)) {
        if (!*err)
            *rc = pt_parse_size(cmd, v, width, height);
        return 1;
    }
    return 0;
}

/* the camera of the exchange file before the estimate: name and image size */
void pt_xX_camera(po_camera *cam, const char *name, size_t width, size_t height)
{
    po_camera_init(cam);
    snprintf(cam->name, sizeof cam->name, "%s", name);
    cam->width = width;
    cam->height = height;
}

/* the reprojection errors through P of the points used (all, or those mask flags) into res;
 * their count, with the sum and the largest of their squares. A point behind the camera
 * counts by its projection as any other */
size_t pt_reprojection_errors(const double P[12], size_t n, const double *x, const double *X,
                              const unsigned char *mask, double *res, double *sum,
                              double *emax)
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

/* --json: the opening members of the camera's object, '{"name": ..., "n": ..., "rms": ...,
 * "P": [...]' (the caller adds its members and the closing brace) */
void pt_xX_json_head(const po_camera *cam, size_t n, double rms)
{
    char b0[PT_NUM_MAX];
    printf("{\"name\": ");
    pt_json_string(stdout, cam->name);
    printf(", \"n\": %lu, \"rms\": %s, ", (unsigned long)n, pt_num(rms, b0));
    pt_json_array(stdout, "P", cam->P, 12);
}

/* the text output: the camera in the exchange format, then the line of its reprojection
 * errors (RMS and largest, of the inliers with --ransac); the exit code */
int pt_xX_text(const char *cmd, const po_exchange_header *h, const po_camera *cam, size_t n,
               const char *src, double rms, double emax, int ransac)
{
    int rc = pt_print_exchange(cmd, h, 1, cam, 0);
    if (rc == EX_OK)
        printf("# %s: %lu points of %s, reprojection RMS %.3f px, max %.3f px%s\n", cmd,
               (unsigned long)n, src, rms, sqrt(emax), ransac ? " (of the inliers)" : "");
    return rc;
}
