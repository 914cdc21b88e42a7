/*
 * resect --lines FILE (cmd_resect.c): the spatial resection with known K from straight
 * lines 'a b c L1 L2 L3 L4 L5 L6' (the homogeneous image line in pixels and its Plücker
 * object line, direction then moment), with the points 'x y X Y Z' of the positional file
 * if one is given (po_resection_lines); the camera written in the exchange format as
 * resect writes it, with the RMS of the points (pixels) and of the lines (c sin θ, the
 * error po_resection_lines minimises: about pixels near the principal point).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cmd.h"
#include "porient.h"
#include "porient_tool.h"

/* Σ ‖x − π(P X)‖² of the points and Σ c² sin² θ of the lines at K, R, X0 */
static void sums(size_t nl, const double *l, const double *L, size_t nx, const double *x,
                 const double *X, const double K[9], const double R[9], const double X0[3],
                 const double P[12], double *sp, double *sl)
{
    const double c = sqrt(fabs(K[0] * K[4])) / fabs(K[8]);
    size_t k;
    int a;
    *sp = *sl = 0.0;
    for (k = 0; k < nx; k++) {
        const double *Xk = X + 4 * k;
        double u[3];
        for (a = 0; a < 3; a++)
            u[a] = P[4 * a] * Xk[0] + P[4 * a + 1] * Xk[1] + P[4 * a + 2] * Xk[2] + P[4 * a + 3];
        *sp += pow(u[0] / u[2] - x[3 * k], 2) + pow(u[1] / u[2] - x[3 * k + 1], 2);
    }
    for (k = 0; k < nl; k++) {
        const double *d = L + 6 * k, *m = d + 3, *lk = l + 3 * k;
        /* camera normal of the plane through X0 and L: R (m + d × X0); observed: Kᵀ l */
        double w[3], q[3], n[3], cr[3], nq, nn;
        w[0] = m[0] + d[1] * X0[2] - d[2] * X0[1];
        w[1] = m[1] + d[2] * X0[0] - d[0] * X0[2];
        w[2] = m[2] + d[0] * X0[1] - d[1] * X0[0];
        for (a = 0; a < 3; a++) {
            q[a] = R[3 * a] * w[0] + R[3 * a + 1] * w[1] + R[3 * a + 2] * w[2];
            n[a] = K[a] * lk[0] + K[3 + a] * lk[1] + K[6 + a] * lk[2];
        }
        cr[0] = n[1] * q[2] - n[2] * q[1];
        cr[1] = n[2] * q[0] - n[0] * q[2];
        cr[2] = n[0] * q[1] - n[1] * q[0];
        nq = q[0] * q[0] + q[1] * q[1] + q[2] * q[2];
        nn = n[0] * n[0] + n[1] * n[1] + n[2] * n[2];
        *sl += c * c * (cr[0] * cr[0] + cr[1] * cr[1] + cr[2] * cr[2]) / (nq * nn);
    }
}

int pt_resect_lines(const char *cmd, const char *lines_file, const char *points_file,
                    const double K[9], const char *name, size_t width, size_t height, int json)
{
    const size_t wl[1] = {9}, wp[1] = {5};
    const char *srcl, *srcp = NULL;
    pt_rows lr, pr;
    po_exchange_header h;
    po_camera cam;
    double *l, *L, *x = NULL, *X = NULL, R[9], X0[3], Kn[9], sp, sl, rp, rl;
    size_t k, nx = 0;
    po_status st;
    int rc;
    if ((rc = pt_load_rows(cmd, lines_file, wl, 1, 0, &lr, &srcl)))
        return rc;
    memset(&pr, 0, sizeof pr);
    if (points_file && (rc = pt_load_rows(cmd, points_file, wp, 1, 0, &pr, &srcp))) {
        pt_rows_free(&lr);
        return rc;
    }
    if (points_file)
        nx = pr.n;
    if (lr.n + nx < 3) {
        fprintf(stderr, "porient %s: %s: %lu lines and %lu points, the resection needs at "
                "least 3 together\n", cmd, srcl, (unsigned long)lr.n, (unsigned long)nx);
        pt_rows_free(&lr);
        if (points_file)
            pt_rows_free(&pr);
        return EX_DATAERR;
    }
    l = malloc((lr.n * 3 + 1) * sizeof *l);
    L = malloc((lr.n * 6 + 1) * sizeof *L);
    if (nx) {
        x = malloc(nx * 3 * sizeof *x);
        X = malloc(nx * 4 * sizeof *X);
    }
    if (!l || !L || (nx && (!x || !X))) {
        free(l), free(L), free(x), free(X), pt_rows_free(&lr);
        if (points_file)
            pt_rows_free(&pr);
        return EX_SOFTWARE;
    }
    for (k = 0; k < lr.n; k++) {
        const double *r = lr.v + lr.stride * k;
        memcpy(l + 3 * k, r, 3 * sizeof *l);
        memcpy(L + 6 * k, r + 3, 6 * sizeof *L);
    }
    for (k = 0; k < nx; k++) {
        const double *r = pr.v + pr.stride * k;
        x[3 * k] = r[0], x[3 * k + 1] = r[1], x[3 * k + 2] = 1.0;
        X[4 * k] = r[2], X[4 * k + 1] = r[3], X[4 * k + 2] = r[4], X[4 * k + 3] = 1.0;
    }
    st = po_resection_lines(lr.n, l, L, nx, x, X, K, R, X0);
    if (st) {
        fprintf(stderr, "porient %s: %s: resection failed: %s\n", cmd, srcl, po_strerror(st));
        free(l), free(L), free(x), free(X), pt_rows_free(&lr);
        if (points_file)
            pt_rows_free(&pr);
        return pt_exit_code(st);
    }
    for (k = 0; k < 9; k++)
        Kn[k] = K[k] / K[8];
    po_exchange_header_init(&h);
    po_camera_init(&cam);
    snprintf(cam.name, sizeof cam.name, "%s", name);
    cam.width = width;
    cam.height = height;
    po_compose_krx(Kn, R, X0, cam.P);
    memcpy(cam.K, Kn, sizeof Kn);
    memcpy(cam.R, R, sizeof cam.R);
    memcpy(cam.X0, X0, sizeof cam.X0);
    cam.has_krx = 1;
    sums(lr.n, l, L, nx, x, X, Kn, R, X0, cam.P, &sp, &sl);
    rp = nx ? sqrt(sp / (double)nx) : 0.0;
    rl = lr.n ? sqrt(sl / (double)lr.n) : 0.0;
    free(l), free(L), free(x), free(X);
    if (json) {
        char b0[PT_NUM_MAX], b1[PT_NUM_MAX];
        printf("{\"name\": ");
        pt_json_string(stdout, cam.name);
        printf(", \"n_lines\": %lu, \"n_points\": %lu, \"rms_lines\": %s, \"rms_points\": %s, ",
               (unsigned long)lr.n, (unsigned long)nx, pt_num(rl, b0), pt_num(rp, b1));
        pt_json_array(stdout, "P", cam.P, 12);
        pt_json_krx(cam.K, cam.R, cam.X0);
        printf("}\n");
        rc = EX_OK;
    } else {
        rc = pt_print_exchange(cmd, &h, 1, &cam, 0);
        if (rc == EX_OK)
            printf("# resect: %lu lines of %s, line RMS %.3f px (c sin of the plane angle); "
                   "%lu points%s%s, reprojection RMS %.3f px\n",
                   (unsigned long)lr.n, srcl, rl, (unsigned long)nx, srcp ? " of " : "",
                   srcp ? srcp : "", rp);
    }
    pt_rows_free(&lr);
    if (points_file)
        pt_rows_free(&pr);
    return rc;
}
