/*
 * One image, EN §3.1–3.3 / DE §3.1: the projection of points and lines, the projection
 * centre, rays and planes through image points and lines. Conventions in
 * include/porient/one_image.h.
 */
#include <math.h>
#include <string.h>

#include "internal.h"
#include "linalg.h"
#include "porient/one_image.h"
#include "porient/geometry.h"

/* ---- EN §3.1: points ---------------------------------------------------------------------- */

void po_compose_krx(const double K[9], const double R[9], const double X0[3], double P[12])
{
    double KR[9];
    int i;
    poi_matmul(3, 3, 3, K, R, KR);
    for (i = 0; i < 3; i++) {
        /* DE (7): P = K R (I | −X0) */
        P[4 * i + 0] = KR[3 * i + 0];
        P[4 * i + 1] = KR[3 * i + 1];
        P[4 * i + 2] = KR[3 * i + 2];
        P[4 * i + 3] = -poi_dot3(KR + 3 * i, X0);
    }
}

void po_project_points(const double P[12], size_t n, const double *X, double *x)
{
    size_t i;
    for (i = 0; i < n; i++) {
        const double *Xi = X + 4 * i;
        double u = poi_dot4(P, Xi), v = poi_dot4(P + 4, Xi), w = poi_dot4(P + 8, Xi);
        x[3 * i] = u;
        x[3 * i + 1] = v;
        x[3 * i + 2] = w;
    }
}

po_status po_projection_centre(const double P[12], double X0[4])
{
    double c[4], cols[4][3], n;
    int k, i;
    if (!P || !X0)
        return PO_EINVAL;
    if (!poi_finite(P, 12))
        return PO_ENONFINITE;
    for (k = 0; k < 4; k++)
        for (i = 0; i < 3; i++)
            cols[k][i] = P[4 * i + k];
    /* P X0 = 0: X0_k = (−1)^k det(P without column k) (Cramer / the 3×3 minors) */
    {
        double t[3];
        poi_cross3(cols[2], cols[3], t);
        c[0] = poi_dot3(cols[1], t);
        c[1] = -poi_dot3(cols[0], t);
        poi_cross3(cols[0], cols[1], t);
        c[2] = poi_dot3(cols[3], t);
        c[3] = -poi_dot3(cols[2], t);
    }
    n = poi_norm(c, 4);
    {
        double np = poi_norm(P, 12);
        if (!(n > POI_TOL_SINGULAR * np * np * np))
            return PO_EDEGENERATE;
    }
    if (c[3] < 0.0)
        n = -n;
    for (k = 0; k < 4; k++)
        X0[k] = c[k] / n;
    return PO_OK;
}

/* ---- EN §3.2–3.3: lines ------------------------------------------------------------------- */

void po_line_projection_matrix(const double P[12], double Pbar[18])
{
    /* DE (11): rows 2∧3, 3∧1, 1∧2 with the point-join formula of DE (1) */
    po_join_points3(P + 4, P + 8, Pbar);
    po_join_points3(P + 8, P, Pbar + 6);
    po_join_points3(P, P + 4, Pbar + 12);
}

void po_project_line(const double P[12], const double L[6], double l[3])
{
    double Pb[18];
    int i, k;
    po_line_projection_matrix(P, Pb);
    for (i = 0; i < 3; i++) {
        double s = 0.0;
        for (k = 0; k < 6; k++)
            s += Pb[6 * i + k] * L[k];
        l[i] = s;
    }
}

void po_projection_ray(const double P[12], const double x[3], double L[6])
{
    double Pb[18], Lbar[6];
    int k;
    po_line_projection_matrix(P, Pb);
    /* EN §3.3: L̄' = P̄ᵀ x' = u'·(2∧3) + v'·(3∧1) + w'·(1∧2), the ray in dual coordinates */
    for (k = 0; k < 6; k++)
        Lbar[k] = Pb[k] * x[0] + Pb[6 + k] * x[1] + Pb[12 + k] * x[2];
    po_line_dual(Lbar, L);
}

void po_projection_plane(const double P[12], const double l[3], double A[4])
{
    int k;
    /* EN §3.3: A' = Pᵀ l' = a'·1 + b'·2 + c'·3 */
    for (k = 0; k < 4; k++)
        A[k] = P[k] * l[0] + P[4 + k] * l[1] + P[8 + k] * l[2];
}

void po_coordinate_planes(const double P[12], const double x[3], double A[4], double B[4])
{
    int k;
    for (k = 0; k < 4; k++) {
        /* DE (10): A = u'·3 − w'·1, B = v'·3 − w'·2 */
        A[k] = x[0] * P[8 + k] - x[2] * P[k];
        B[k] = x[1] * P[8 + k] - x[2] * P[4 + k];
    }
}

void po_line_conditions(const double P[12], const double l[3], double Abar[6], double Bbar[6])
{
    double Pb[18];
    int k;
    po_line_projection_matrix(P, Pb);
    for (k = 0; k < 6; k++) {
        /* DE (12): Ā = a'·3̄ − c'·1̄, B̄ = b'·3̄ − c'·2̄ */
        Abar[k] = l[0] * Pb[12 + k] - l[2] * Pb[k];
        Bbar[k] = l[1] * Pb[12 + k] - l[2] * Pb[6 + k];
    }
}
