/*
 * The precision the commands print under their estimates (docs/uncertainty.md):
 * --sigma PX, the variance factor σ0 and the standard deviations of the derived parameters
 * (c, xH, yH, ω, φ, κ, X0 of a camera; R and T of a pair; the entries of F), a posteriori
 * (σ0 times the a-priori values of --sigma), and the covariance of P the exchange writer puts
 * into the file. Shared by cmd_one.c and cmd_two.c (declared in cmd.h).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cmd.h"
#include "porient.h"
#include "porient_tool.h"

#define DEG (45.0 / atan(1.0))

int pt_sigma_arg(const char *cmd, int argc, char **argv, int *i, double *sigma, int *rc)
{
    char *v[1], *end;
    int err = 0;
    *rc = 0;
    if (!pt_opt(argc, argv, i, "--sigma", 1, v, &err))
        return 0;
    if (err) {
        *rc = pt_usage_error(cmd, "option '%s' needs a value", "--sigma");
        return 1;
    }
    *sigma = strtod(v[0], &end);
    if (end == v[0] || *end || !(*sigma > 0.0) || !isfinite(*sigma))
        *rc = pt_usage_error(cmd, "--sigma must be a positive number of pixels, not '%s'", v[0]);
    return 1;
}

/* the rows of x (3 per row) and X (4 per row, may be NULL) that mask flags (all: NULL) */
static size_t gather(size_t n, const double *x, const double *X, const unsigned char *mask,
                     double *xo, double *Xo)
{
    size_t k, m = 0;
    for (k = 0; k < n; k++) {
        if (mask && !mask[k])
            continue;
        memcpy(xo + 3 * m, x + 3 * k, 3 * sizeof *x);
        if (X)
            memcpy(Xo + 4 * m, X + 4 * k, 4 * sizeof *X);
        m++;
    }
    return m;
}

static void sqrt_diag(const double *C, int n, double scale, double *s)
{
    int k;
    for (k = 0; k < n; k++)
        s[k] = scale * sqrt(fmax(C[(n + 1) * k], 0.0));
}

int pt_params_std(const double P[12], const double cov[144], double std[11])
{
    double Q[121];
    if (po_decompose_krx_covariance(P, cov, Q) != PO_OK)
        return 0;
    sqrt_diag(Q, 11, 1.0, std);
    return 1;
}

void pt_camera_uncertainty(size_t n, const double *x, const double *X,
                           const unsigned char *mask, double sigma, po_camera *cam,
                           pt_uncertainty *u)
{
    double *xs = malloc(n * 3 * sizeof *xs + 1), *Xs = malloc(n * 4 * sizeof *Xs + 1), C[144];
    size_t m, k;
    u->ok = 0;
    u->sigma = sigma;
    u->nstd = 0;
    if (!xs || !Xs) {
        free(xs), free(Xs);
        return;
    }
    m = gather(n, x, X, mask, xs, Xs);
    if (po_dlt_covariance(m, xs, Xs, NULL, sigma, cam->P, C, &u->sigma0) == PO_OK) {
        /* a posteriori: σ0² times the covariance for the a-priori sigma */
        for (k = 0; k < 144; k++)
            cam->cov[k] = u->sigma0 * u->sigma0 * C[k];
        cam->has_cov = 1;
        u->ok = 1;
        u->nstd = pt_params_std(cam->P, cam->cov, u->std) ? 11 : 0;
    }
    free(xs), free(Xs);
}

void pt_camera_uncertainty_text(const char *cmd, const pt_uncertainty *u)
{
    if (!u->ok) {
        printf("# %s: no covariance (the points do not determine it)\n", cmd);
        return;
    }
    printf("# %s: sigma0 %.3f (a priori sigma %g px); standard deviations a posteriori:\n", cmd,
           u->sigma0, u->sigma);
    if (u->nstd)
        printf("#   c %.3g px, xH %.3g px, yH %.3g px, omega %.3g deg, phi %.3g deg, "
               "kappa %.3g deg, X0 %.3g %.3g %.3g\n",
               u->std[0], u->std[3], u->std[4], u->std[5] * DEG, u->std[6] * DEG,
               u->std[7] * DEG, u->std[8], u->std[9], u->std[10]);
}

void pt_uncertainty_json(const pt_uncertainty *u, const char *what)
{
    char b0[PT_NUM_MAX], b1[PT_NUM_MAX];
    printf(", \"sigma\": %s, \"sigma0\": ", pt_num(u->sigma, b0));
    if (!u->ok) {
        printf("null");
        return;
    }
    printf("%s", pt_num(u->sigma0, b1));
    if (!strcmp(what, "camera") && u->nstd) {
        double a[3];
        int k;
        printf(", ");
        pt_json_array(stdout, "std_c_s_m_xH_yH", u->std, 5);
        for (k = 0; k < 3; k++)
            a[k] = u->std[5 + k] * DEG;
        printf(", ");
        pt_json_array(stdout, "std_omega_phi_kappa_deg", a, 3);
        printf(", ");
        pt_json_array(stdout, "std_X0", u->std + 8, 3);
    } else if (!strcmp(what, "F")) {
        printf(", ");
        pt_json_array(stdout, "std_F", u->std, 9);
    } else if (!strcmp(what, "pair")) {
        printf(", ");
        pt_json_array(stdout, "std_R_deg", u->std, 3);
        printf(", ");
        pt_json_array(stdout, "std_T", u->std + 3, 3);
    }
}

void pt_fundamental_uncertainty(size_t n, const double *x1, const double *x2,
                                const unsigned char *mask, double sigma, const double F[9],
                                pt_uncertainty *u)
{
    double *a = malloc(n * 3 * sizeof *a + 1), *b = malloc(n * 3 * sizeof *b + 1), C[81];
    size_t m;
    u->ok = 0;
    u->sigma = sigma;
    u->nstd = 0;
    if (a && b) {
        m = gather(n, x1, NULL, mask, a, NULL);
        gather(n, x2, NULL, mask, b, NULL);
        if (po_fundamental_covariance(m, a, b, NULL, NULL, sigma, F, C, &u->sigma0) == PO_OK) {
            sqrt_diag(C, 9, u->sigma0, u->std);
            u->ok = 1;
            u->nstd = 9;
        }
    }
    free(a), free(b);
}

/* the 2×2 covariance of a reduced point n = K⁻¹ x for pixel noise σ² I: A Aᵀ σ² with A the
 * upper left 2×2 of K⁻¹ (K upper triangular, K33 = 1) */
static void reduced_cov(const double K[9], double sigma, double c[4])
{
    double a = 1.0 / K[0], b = -K[1] / (K[0] * K[4]), d = 1.0 / K[4];
    c[0] = sigma * sigma * (a * a + b * b);
    c[1] = c[2] = sigma * sigma * b * d;
    c[3] = sigma * sigma * d * d;
}

void pt_pair_uncertainty(size_t n, const double *n1, const double *n2, const double K1[9],
                         const double K2[9], double sigma, const double R[9], const double T[3],
                         pt_uncertainty *u)
{
    double *c1 = malloc(n * 4 * sizeof *c1 + 1), *c2 = malloc(n * 4 * sizeof *c2 + 1), C[25],
           B[6], r[4], s[4];
    size_t k;
    int i, j;
    u->ok = 0;
    u->sigma = sigma;
    u->nstd = 0;
    if (c1 && c2) {
        reduced_cov(K1, sigma, r);
        reduced_cov(K2, sigma, s);
        for (k = 0; k < n; k++) {
            memcpy(c1 + 4 * k, r, sizeof r);
            memcpy(c2 + 4 * k, s, sizeof s);
        }
        if (po_relative_orientation_covariance(n, n1, n2, c1, c2, 0.0, R, T, C, B,
                                               &u->sigma0) == PO_OK) {
            double s0 = u->sigma0;
            for (i = 0; i < 3; i++) /* θ: the rotation vector of R̂ᵀ R, degrees */
                u->std[i] = s0 * sqrt(fmax(C[6 * i], 0.0)) * DEG;
            for (i = 0; i < 3; i++) { /* T = T̂ + B τ: cov T = Bᵀ Σττ B */
                double v = 0.0;
                for (j = 0; j < 2; j++) {
                    int l;
                    for (l = 0; l < 2; l++)
                        v += B[3 * j + i] * C[5 * (3 + j) + 3 + l] * B[3 * l + i];
                }
                u->std[3 + i] = s0 * sqrt(fmax(v, 0.0));
            }
            u->ok = 1;
            u->nstd = 6;
        }
    }
    free(c1), free(c2);
}
