/*
 * Three images, EN §6.1 / DE §5.1: the two-view geometry from the trifocal tensor: the
 * epipoles, F12 and F13, and the projections P2, P3 for P1 = [I | 0].
 */
#include <float.h>
#include <math.h>
#include <string.h>

#include "internal.h"
#include "linalg.h"
#include "three_internal.h"
#include "porient/three_images.h"
#include "porient/geometry.h"

#define LA_N 3
#include "small_tmpl.h"

/* ---- extraction ---- */

po_status poi_tensor_epipoles(const double T[27], double e2[3], double e3[3])
{
    double U[9], V[9], Ti[9], TiT[9], sv[3], s2, s3;
    po_status st;
    int i, j, k;
    for (i = 0; i < 3; i++) {
        for (j = 0; j < 3; j++)
            for (k = 0; k < 3; k++) {
                Ti[3 * j + k] = T[9 * i + 3 * j + k];
                TiT[3 * k + j] = T[9 * i + 3 * j + k];
            }
        if ((st = poi_nullvec_3(3, TiT, sv, U + 3 * i, NULL)) != PO_OK) /* uᵀ T_i = 0 */
            return st;
        if ((st = poi_nullvec_3(3, Ti, sv, V + 3 * i, NULL)) != PO_OK) /* T_i v = 0 */
            return st;
    }
    if ((st = poi_nullvec_3(3, U, sv, e2, NULL)) != PO_OK)
        return st;
    if ((st = poi_nullvec_3(3, V, sv, e3, NULL)) != PO_OK)
        return st;
    s2 = poi_sign_of_largest(e2, 3);
    s3 = poi_sign_of_largest(e3, 3);
    for (i = 0; i < 3; i++) {
        e2[i] *= s2;
        e3[i] *= s3;
    }
    return PO_OK;
}

static po_status check_tensor(const double *T)
{
    if (!T)
        return PO_EINVAL;
    if (!poi_finite(T, 27))
        return PO_ENONFINITE;
    if (!(poi_norm(T, 27) > 0.0))
        return PO_EDEGENERATE;
    return PO_OK;
}

po_status po_trifocal_epipoles(const double T[27], double e2[3], double e3[3])
{
    double a[3], b[3], Tn[27];
    po_status st = check_tensor(T);
    if (st != PO_OK)
        return st;
    memcpy(Tn, T, sizeof Tn);
    poi_scale_unit(Tn, 27);
    if ((st = poi_tensor_epipoles(Tn, a, b)) != PO_OK)
        return st;
    if (e2)
        memcpy(e2, a, sizeof a);
    if (e3)
        memcpy(e3, b, sizeof b);
    return PO_OK;
}

/* columns T_i e3 (c = 0) or T_iᵀ e2 (c = 1) as a 3×3 matrix X (column i) */
void poi_tensor_columns(const double T[27], const double e[3], int transposed, double X[9])
{
    int i, j;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            X[3 * j + i] = transposed ? T[9 * i + j] * e[0] + T[9 * i + 3 + j] * e[1] +
                                            T[9 * i + 6 + j] * e[2]
                                      : poi_dot3(T + 9 * i + 3 * j, e);
}

po_status po_trifocal_fundamental(const double T[27], double F12[9], double F13[9])
{
    double e2[3], e3[3], X[9], S[9], F[9], A[9], B[9], Tn[27];
    int i, j;
    po_status st = check_tensor(T);
    if (st != PO_OK)
        return st;
    memcpy(Tn, T, sizeof Tn);
    poi_scale_unit(Tn, 27);
    if ((st = poi_tensor_epipoles(Tn, e2, e3)) != PO_OK)
        return st;
    /* H&Z: F21 = [e2]× [T_1 e3, T_2 e3, T_3 e3]; porient's F12 = F21ᵀ */
    poi_tensor_columns(Tn, e3, 0, X);
    po_skew(e2, S);
    poi_matmul(3, 3, 3, S, X, F);
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            A[3 * i + j] = F[3 * j + i];
    poi_tensor_columns(Tn, e2, 1, X);
    po_skew(e3, S);
    poi_matmul(3, 3, 3, S, X, F);
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            B[3 * i + j] = F[3 * j + i];
    if (!(poi_norm(A, 9) > 0.0) || !(poi_norm(B, 9) > 0.0))
        return PO_EDEGENERATE;
    poi_scale_unit(A, 9);
    poi_scale_unit(B, 9);
    if (F12)
        memcpy(F12, A, sizeof A);
    if (F13)
        memcpy(F13, B, sizeof B);
    return PO_OK;
}

po_status po_trifocal_projections(const double T[27], double P2[12], double P3[12])
{
    double e2[3], e3[3], X[9], Y[9], Q2[12], Q3[12], Tn[27];
    int i, j;
    po_status st;
    if (!P2 || !P3)
        return PO_EINVAL;
    if ((st = check_tensor(T)) != PO_OK)
        return st;
    memcpy(Tn, T, sizeof Tn);
    poi_scale_unit(Tn, 27);
    if ((st = poi_tensor_epipoles(Tn, e2, e3)) != PO_OK)
        return st;
    /* H&Z 15.1.4: P2 = [[T_i e3] | e2], P3 = [(e3 e3ᵀ − I)[T_iᵀ e2] | e3] */
    poi_tensor_columns(Tn, e3, 0, X);
    poi_tensor_columns(Tn, e2, 1, Y);
    for (i = 0; i < 3; i++) {
        for (j = 0; j < 3; j++) {
            double y = e3[i] * (e3[0] * Y[j] + e3[1] * Y[3 + j] + e3[2] * Y[6 + j]) -
                       Y[3 * i + j];
            Q2[4 * i + j] = X[3 * i + j];
            Q3[4 * i + j] = y;
        }
        Q2[4 * i + 3] = e2[i];
        Q3[4 * i + 3] = e3[i];
    }
    memcpy(P2, Q2, sizeof Q2);
    memcpy(P3, Q3, sizeof Q3);
    return PO_OK;
}
