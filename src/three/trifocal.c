/*
 * Three images, EN §6.1 / DE §5.1: the trifocal tensor from three projections, the transfer of
 * points and lines, and the trilinear residuals (points and lines, and the determinant forms
 * from the cameras). T(i,j,k) at 9i + 3j + k, Hartley & Zisserman's T_i^{jk}.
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

/* ---- EN §6.1 / DE §5.1 ---- */

po_status po_trifocal_from_projections(const double P1[12], const double P2[12],
                                       const double P3[12], double T[27])
{
    double M[9], Ai[9], det, Minv[9], c[3], R[12], S[12], out[27];
    const double *Pk[2];
    double *Qk[2];
    int i, j, k, n;
    if (!P1 || !P2 || !P3 || !T)
        return PO_EINVAL;
    if (!poi_finite(P1, 12) || !poi_finite(P2, 12) || !poi_finite(P3, 12))
        return PO_ENONFINITE;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            M[3 * i + j] = P1[4 * i + j];
    det = poi_det3(M);
    if (!(fabs(det) > 1e-14 * pow(poi_norm(M, 9), 3.0)))
        return PO_EDEGENERATE;
    /* H = [M⁻¹, −M⁻¹p4; 0ᵀ, 1] maps P1 to [I | 0]; P2 H, P3 H give r and s */
    poi_adj3(M, Ai);
    for (i = 0; i < 9; i++)
        Minv[i] = Ai[i] / det;
    for (i = 0; i < 3; i++)
        c[i] = -(Minv[3 * i] * P1[3] + Minv[3 * i + 1] * P1[7] + Minv[3 * i + 2] * P1[11]);
    Pk[0] = P2; Pk[1] = P3; Qk[0] = R; Qk[1] = S;
    for (n = 0; n < 2; n++)
        for (i = 0; i < 3; i++) {
            const double *p = Pk[n] + 4 * i;
            for (j = 0; j < 3; j++)
                Qk[n][4 * i + j] = p[0] * Minv[j] + p[1] * Minv[3 + j] + p[2] * Minv[6 + j];
            Qk[n][4 * i + 3] = p[0] * c[0] + p[1] * c[1] + p[2] * c[2] + p[3];
        }
    /* EN (5) / DE (22): T_ijk = r_ji s_k4 − r_j4 s_ki (r_i the i-th column of R) */
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            for (k = 0; k < 3; k++)
                out[9 * i + 3 * j + k] = R[4 * j + i] * S[4 * k + 3] - R[4 * j + 3] * S[4 * k + i];
    if (!poi_finite(out, 27))
        return PO_ENONFINITE; /* the products overflow (T is not scaled) */
    memcpy(T, out, sizeof out);
    return PO_OK;
}

po_status po_trifocal_transfer(const double T[27], const double x1[3], const double x2[3],
                               double x3[3])
{
    double G[9], le[3] = {0.0, 0.0, 0.0}, l2[3], y[3], best = -1.0, cmax = 0.0, ny, out[3];
    int a, k;
    if (!T || !x1 || !x2 || !x3)
        return PO_EINVAL;
    if (!poi_finite(T, 27) || !poi_finite(x1, 3) || !poi_finite(x2, 3))
        return PO_ENONFINITE;
    poi_contract1(T, x1, G);
    /* epipolar line of x1 in image 2: the left null vector of G, the largest cross product
     * of two of its columns (G has rank 2 for a consistent T) */
    for (a = 0; a < 3; a++) {
        int b = (a + 1) % 3;
        const double ca[3] = {G[a], G[3 + a], G[6 + a]};
        const double cb[3] = {G[b], G[3 + b], G[6 + b]};
        double c[3], nc = poi_dot3(ca, ca), nrm;
        poi_cross3(ca, cb, c);
        nrm = poi_dot3(c, c);
        if (nc > cmax)
            cmax = nc;
        if (nrm > best) {
            best = nrm;
            le[0] = c[0]; le[1] = c[1]; le[2] = c[2];
        }
    }
    if (!(best > 1e-24 * cmax * cmax) || !(fabs(le[0]) + fabs(le[1]) > 0.0))
        return PO_EDEGENERATE;
    /* the line through x2 perpendicular to le = (a, b, c): (b·w, −a·w, a·v − b·u) */
    l2[0] = le[1] * x2[2];
    l2[1] = -le[0] * x2[2];
    l2[2] = le[0] * x2[1] - le[1] * x2[0];
    /* EN (7) / DE (25), l2 a line through x2: x3_k = Σ_ij x1_i l2_j T_ijk = (Gᵀ l2)_k */
    for (k = 0; k < 3; k++)
        y[k] = l2[0] * G[k] + l2[1] * G[3 + k] + l2[2] * G[6 + k];
    ny = poi_norm(y, 3);
    if (!(ny > 1e-14 * poi_norm(l2, 3) * sqrt(cmax)))
        return PO_EDEGENERATE;
    if (fabs(y[2]) > 1e-15 * ny) {
        out[0] = y[0] / y[2]; out[1] = y[1] / y[2]; out[2] = 1.0;
    } else {
        out[0] = y[0] / ny; out[1] = y[1] / ny; out[2] = y[2] / ny;
    }
    if (!poi_finite(out, 3)) /* finite input whose products overflow */
        return PO_ENONFINITE;
    memcpy(x3, out, sizeof out);
    return PO_OK;
}

po_status po_trifocal_transfer_line(const double T[27], const double l2[3], const double l3[3],
                                    double l1[3])
{
    double l[3], n;
    if (!T || !l2 || !l3 || !l1)
        return PO_EINVAL;
    if (!poi_finite(T, 27) || !poi_finite(l2, 3) || !poi_finite(l3, 3))
        return PO_ENONFINITE;
    poi_transfer_line(T, l2, l3, l); /* EN (6) */
    if (!poi_finite(l, 3)) /* finite input whose products overflow */
        return PO_ENONFINITE;
    n = poi_norm(l, 3);
    if (!(n > 1e-11 * poi_norm(T, 27) * poi_norm(l2, 3) * poi_norm(l3, 3)))
        return PO_EDEGENERATE;
    l1[0] = l[0] / n; l1[1] = l[1] / n; l1[2] = l[2] / n;
    return PO_OK;
}

po_status po_trifocal_residual_ppp(const double T[27], const double x1[3], const double x2[3],
                                   const double x3[3], double r[4])
{
    double G[9], a[2][3], b[2][3], v[4];
    int s, t;
    if (!T || !x1 || !x2 || !x3 || !r)
        return PO_EINVAL;
    if (!poi_finite(T, 27) || !poi_finite(x1, 3) || !poi_finite(x2, 3) || !poi_finite(x3, 3))
        return PO_ENONFINITE;
    poi_contract1(T, x1, G);
    poi_axis_lines(x2, a);
    poi_axis_lines(x3, b);
    for (s = 0; s < 2; s++)
        for (t = 0; t < 2; t++)
            v[2 * s + t] = poi_bilinear3(a[s], G, b[t]);
    if (!poi_finite(v, 4))
        return PO_ENONFINITE; /* the residual overflows (inputs near DBL_MAX) */
    memcpy(r, v, sizeof v);
    return PO_OK;
}

po_status po_trifocal_residual_pll(const double T[27], const double x1[3], const double l2[3],
                                   const double l3[3], double *r)
{
    double G[9], v;
    if (!T || !x1 || !l2 || !l3 || !r)
        return PO_EINVAL;
    if (!poi_finite(T, 27) || !poi_finite(x1, 3) || !poi_finite(l2, 3) || !poi_finite(l3, 3))
        return PO_ENONFINITE;
    poi_contract1(T, x1, G);
    v = poi_bilinear3(l2, G, l3);
    if (!isfinite(v))
        return PO_ENONFINITE; /* the residual overflows */
    *r = v;
    return PO_OK;
}

po_status po_trifocal_residual_lll(const double T[27], const double l1[3], const double l2[3],
                                   const double l3[3], double r[3])
{
    double l[3], v[3];
    if (!T || !l1 || !l2 || !l3 || !r)
        return PO_EINVAL;
    if (!poi_finite(T, 27) || !poi_finite(l1, 3) || !poi_finite(l2, 3) || !poi_finite(l3, 3))
        return PO_ENONFINITE;
    poi_transfer_line(T, l2, l3, l);
    poi_cross3(l1, l, v); /* EN (4) / DE (21) expanded: b'·l''ᵀT3l''' − c'·l''ᵀT2l''' etc. */
    if (!poi_finite(v, 3))
        return PO_ENONFINITE; /* the residual overflows (a tensor scaled by 1e300) */
    memcpy(r, v, sizeof v);
    return PO_OK;
}

/* the plane Pᵀ l back-projecting the image line l */
static void back_project_line(const double P[12], const double l[3], double A[4])
{
    int j;
    for (j = 0; j < 4; j++)
        A[j] = P[j] * l[0] + P[4 + j] * l[1] + P[8 + j] * l[2];
}

/* DE (10): x-coordinate plane A = u·3 − w·1, y-coordinate plane B = v·3 − w·2 */
static void coordinate_planes(const double P[12], const double x[3], double A[4], double B[4])
{
    const double la[3] = {-x[2], 0.0, x[0]}, lb[3] = {0.0, -x[2], x[1]};
    back_project_line(P, la, A);
    back_project_line(P, lb, B);
}

static int finite_cams(const double *P1, const double *P2, const double *P3)
{
    return poi_finite(P1, 12) && poi_finite(P2, 12) && poi_finite(P3, 12);
}

po_status po_trifocal_residual_det_points(const double P1[12], const double P2[12],
                                          const double P3[12], const double x1[3],
                                          const double x2[3], const double x3[3], double r[3])
{
    double A1[4], B1[4], A2[4], B2[4], A3[4], B3[4], L[6], X[4], v[3];
    if (!P1 || !P2 || !P3 || !x1 || !x2 || !x3 || !r)
        return PO_EINVAL;
    if (!finite_cams(P1, P2, P3) || !poi_finite(x1, 3) || !poi_finite(x2, 3) ||
        !poi_finite(x3, 3))
        return PO_ENONFINITE;
    coordinate_planes(P1, x1, A1, B1);
    coordinate_planes(P2, x2, A2, B2);
    coordinate_planes(P3, x3, A3, B3);
    /* DE (24): the ray A1 ∩ B1 meets A2 in the point X; X must lie on B2, A3 and B3 */
    po_meet_planes(A1, B1, L);
    po_meet_line_plane(L, A2, X);
    v[0] = poi_dot4(B2, X);
    v[1] = poi_dot4(A3, X);
    v[2] = poi_dot4(B3, X);
    if (!poi_finite(v, 3))
        return PO_ENONFINITE; /* the determinants overflow */
    memcpy(r, v, sizeof v);
    return PO_OK;
}

po_status po_trifocal_residual_det_lines(const double P1[12], const double P2[12],
                                         const double P3[12], const double l1[3],
                                         const double l2[3], const double l3[3], double r[3])
{
    double E1[4], E2[4], E3[4], L[6], X[4], v[3];
    int i;
    if (!P1 || !P2 || !P3 || !l1 || !l2 || !l3 || !r)
        return PO_EINVAL;
    if (!finite_cams(P1, P2, P3) || !poi_finite(l1, 3) || !poi_finite(l2, 3) ||
        !poi_finite(l3, 3))
        return PO_ENONFINITE;
    back_project_line(P1, l1, E1);
    back_project_line(P2, l2, E2);
    back_project_line(P3, l3, E3);
    /* DE (21), EN (4): the planes i (rows of P1), E1, E2, E3 meet in a point: X = E1 ∩ (E2 ∩ E3) */
    po_meet_planes(E2, E3, L);
    po_meet_line_plane(L, E1, X);
    for (i = 0; i < 3; i++)
        v[i] = poi_dot4(P1 + 4 * i, X);
    if (!poi_finite(v, 3))
        return PO_ENONFINITE; /* the determinants overflow */
    memcpy(r, v, sizeof v);
    return PO_OK;
}
