/*
 * The internal interface of part three (src/LAYERS): what the files of the trifocal tensor
 * share. T(i,j,k) at 9i + 3j + k, T_i = r_i s4ᵀ − r4 s_iᵀ for P1 = [I | 0] (EN (5) / DE (22)).
 * Private: not installed.
 */
#ifndef PORIENT_THREE_INTERNAL_H
#define PORIENT_THREE_INTERNAL_H

#include <string.h>

#include "internal.h"
#include "porient/common.h"

#define N27 27 /* entries of the tensor */

static inline double poi_dot27(const double *a, const double *b)
{
    double s = 0.0;
    int i;
    for (i = 0; i < N27; i++)
        s += a[i] * b[i];
    return s;
}

/* G = Σ_i x_i T_i (3×3 row-major): the contraction of T with a point of image 1 */
static inline void poi_contract1(const double T[27], const double x[3], double G[9])
{
    int m;
    for (m = 0; m < 9; m++)
        G[m] = x[0] * T[m] + x[1] * T[9 + m] + x[2] * T[18 + m];
}

/* l1_i = aᵀ T_i b: line transfer, EN (6) / DE (23) */
static inline void poi_transfer_line(const double T[27], const double a[3], const double b[3],
                                     double l[3])
{
    int i;
    for (i = 0; i < 3; i++) {
        const double *Ti = T + 9 * i;
        l[i] = a[0] * poi_dot3(Ti, b) + a[1] * poi_dot3(Ti + 3, b) + a[2] * poi_dot3(Ti + 6, b);
    }
}

/* the two lines through x parallel to the image axes: rows 0 and 1 of [x]× */
static inline void poi_axis_lines(const double x[3], double a[2][3])
{
    a[0][0] = 0.0;   a[0][1] = -x[2]; a[0][2] = x[1];
    a[1][0] = x[2];  a[1][1] = 0.0;   a[1][2] = -x[0];
}

/* extraction.c: the epipoles e2, e3 of a unit tensor (left null vectors of the T_i and right
 * null vectors, then the common null vector; sign: largest entry positive), PO_EDEGENERATE */
po_status poi_tensor_epipoles(const double T[27], double e2[3], double e3[3]);
/* extraction.c: the columns T_i e (transposed = 0) or T_iᵀ e (1) as the columns of X */
void poi_tensor_columns(const double T[27], const double e[3], int transposed, double X[9]);
/* orientation.c: out_abc = Σ_ijk A_ia B_bj C_ck T_ijk (the tensor under image homographies) */
void poi_tensor_transform(const double T[27], const double A[9], const double B[9],
                          const double C[9], double out[27]);

/*
 * out := (I − t tᵀ) J / n, column by column, for J 27×m (row-major; out may be J): the
 * first-order map of the normalisation t = u / n, n = ‖u‖, applied to ∂u (the covariances
 * of the unit tensor, trifocal_covariance.c).
 */
static inline void poi_unit_jacobian27(const double t[27], double n, int m, const double *J,
                                       double *out)
{
    int a, b;
    for (b = 0; b < m; b++) {
        double tj = 0.0;
        for (a = 0; a < N27; a++)
            tj += t[a] * J[m * a + b];
        for (a = 0; a < N27; a++)
            out[m * a + b] = (J[m * a + b] - t[a] * tj) / n;
    }
}

/*
 * The tail of the tensor covariances (trifocal_covariance.c): S (27×27) from its upper
 * triangle, finite or PO_ENONFINITE, copied to cov_T; σ0 = √(Ω / r) when sigma0 is not
 * NULL, r the redundancy (3 npts − 18 for triplets, + 2 per segment triplet).
 */
static inline po_status poi_trifocal_cov_finish(double S[729], double r, double omega,
                                                double cov_T[729], double *sigma0)
{
    int a, b;
    for (a = 0; a < N27; a++)
        for (b = a + 1; b < N27; b++)
            S[N27 * b + a] = S[N27 * a + b];
    if (!poi_finite(S, 729))
        return PO_ENONFINITE;
    memcpy(cov_T, S, sizeof(double) * 729);
    if (sigma0)
        *sigma0 = sqrt(omega / r);
    return PO_OK;
}
/* three_images_optimal.c: the lines' part of the normal equations of the segments' bundle
 * at the pixel cameras P2, P3 (each line at its ML position given them), added to S
 * (24×24) and its squared residuals (units of sigma_s) to omega; 0 if not determined */
int poi_segments_normals(size_t m, const double *const s[3], double sigma_s,
                         const double P2[12], const double P3[12], double *S, double *omega);

#endif /* PORIENT_THREE_INTERNAL_H */
