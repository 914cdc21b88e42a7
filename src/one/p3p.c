/*
 * Spatial resection from three points (P3P) with a calibrated camera: the method of
 * Persson & Nordberg, "Lambda Twist: An Accurate Fast Robust Perspective Three Point (P3P)
 * Solver", ECCV 2018, written from the paper's description:
 *
 *   the depths λ of the three unit rays y_i satisfy λᵀ M_ij λ = a_ij (the squared distances
 *   of the object points), three quadrics; two homogeneous combinations D1, D2 vanish on
 *   every solution, and so does every member D1 + γ D2 of their pencil. The γ of a singular
 *   member (a root of the cubic det(D1 + γ D2) = 0) makes it a pair of planes through the
 *   origin (a degenerate conic: two lines in the projective plane of λ), found from the
 *   eigen decomposition of the 3×3 D0 with its known zero eigenvalue. On each plane one
 *   quadratic gives the ray of λ, the scale comes from the distances, and a Gauss–Newton
 *   step on the three original equations removes what the elimination lost. R and X0 follow
 *   from the two triangles (camera frame, object frame) in closed form.
 *
 * Where this departs from the paper's code, and why:
 *   - the cubic: all real roots by the trigonometric / Cardano form, each polished by
 *     Newton; among them the one whose D0 is most clearly indefinite (the product of its two
 *     nonzero eigenvalues the most negative relative to their squares), so that the split
 *     into two planes is best conditioned. Any real root gives the two planes when real
 *     solutions exist (the degenerate members of a pencil of conics with real intersections
 *     are real line pairs); the choice only matters for rounding;
 *   - the plane is parametrised by the common point of the two lines (D0's null vector) and
 *     an orthogonal direction, so no division by a component of an eigenvector is needed;
 *   - the scale is taken from the sum of the three equations, whose matrix is positive
 *     definite for distinct rays, so it never divides by a vanishing form.
 */
#include <math.h>
#include <string.h>

#include "internal.h"
#include "resection_internal.h"
#include "porient/resection.h"


/* v / ‖v‖ by the plain norm, ‖v‖ returned (0: v left): the hot path of a solver called
 * millions of times in RANSAC, where poi_scale_unit's overflow-safe norm (a division per
 * entry) costs a tenth of the time; the vectors here are differences of the caller's
 * points and rays, far from overflow (|v| < 1e150) */
static double unit3(double v[3])
{
    const double s = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    if (s > 0.0) {
        const double r = 1.0 / s;
        v[0] *= r;
        v[1] *= r;
        v[2] *= r;
    }
    return s;
}

/* the real roots of the monic t³ + a t² + b t + c (1 or 3), each polished by two Newton
 * steps of the cubic itself (the closed forms lose digits near a double root) */
static int cubic_roots(double a, double b, double c, double t[3])
{
    const double Q = (a * a - 3.0 * b) / 9.0, R = (2.0 * a * a * a - 9.0 * a * b + 27.0 * c) / 54.0;
    int n, k, it;
    if (R * R < Q * Q * Q) {
        /* cos((θ ± 2π)/3) from cos(θ/3), sin(θ/3): one acos, one cos, one sin */
        const double th = acos(R / sqrt(Q * Q * Q)) / 3.0, s = -2.0 * sqrt(Q);
        const double cs = cos(th), sn = sin(th), h = 0.86602540378443864676; /* √3/2 */
        t[0] = s * cs - a / 3.0;
        t[1] = s * (-0.5 * cs - h * sn) - a / 3.0;
        t[2] = s * (-0.5 * cs + h * sn) - a / 3.0;
        n = 3;
    } else {
        double A = -cbrt(fabs(R) + sqrt(R * R - Q * Q * Q));
        if (R < 0.0)
            A = -A;
        t[0] = A + (A != 0.0 ? Q / A : 0.0) - a / 3.0;
        n = 1;
    }
    for (k = 0; k < n; k++)
        for (it = 0; it < 2; it++) {
            const double x = t[k], f = ((x + a) * x + b) * x + c, d = (3.0 * x + 2.0 * a) * x + b;
            if (d != 0.0 && isfinite(f / d))
                t[k] = x - f / d;
        }
    return n;
}

/* the largest of the three cross products of pairs of rows of the symmetric A: its null
 * vector when A is singular (rank 2), unit length; 0 if all vanish */
static double null_vector3(const double A[9], double v[3])
{
    double c[3][3], best = -1.0;
    int k, m = 0;
    poi_cross3(A, A + 3, c[0]);
    poi_cross3(A, A + 6, c[1]);
    poi_cross3(A + 3, A + 6, c[2]);
    for (k = 0; k < 3; k++) {
        double q = poi_dot3(c[k], c[k]);
        if (q > best) {
            best = q;
            m = k;
        }
    }
    memcpy(v, c[m], sizeof(double) * 3);
    return unit3(v);
}

/* the sum of the principal 2×2 minors (the second invariant: σa σb for a singular A) */
static double minor_sum(const double A[9])
{
    return A[0] * A[4] - A[1] * A[3] + A[0] * A[8] - A[2] * A[6] + A[4] * A[8] - A[5] * A[7];
}

/* D1 + g D2 (or g D1 + D2 with swap) */
static void pencil(const double D1[9], const double D2[9], double g, int swap, double D0[9])
{
    int i;
    for (i = 0; i < 9; i++)
        D0[i] = swap ? g * D1[i] + D2[i] : D1[i] + g * D2[i];
}

/*
 * A singular member D0 of the pencil of D1 and D2 (a root of det(D1 + γ D2), a cubic with the
 * coefficients det D1, tr(adj(D1) D2), tr(D1 adj(D2)), det D2), the root whose D0 is the most
 * indefinite. The cubic is solved in γ or, when det D2 is the smaller end coefficient, in
 * μ = 1/γ (D0 = μ D1 + D2), so that a root at infinity never appears.
 */
static void singular_member(const double D1[9], const double D2[9], double D0[9])
{
    double A1[9], A2[9], c0, c1 = 0.0, c2 = 0.0, c3, t[3], best = HUGE_VAL;
    int i, j, n, swap;
    poi_adj3(D1, A1);
    poi_adj3(D2, A2);
    c0 = poi_det3(D1);
    c3 = poi_det3(D2);
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++) {
            c1 += A1[3 * i + j] * D2[3 * j + i];
            c2 += D1[3 * i + j] * A2[3 * j + i];
        }
    swap = fabs(c3) < fabs(c0);
    if (!swap && c3 != 0.0)
        n = cubic_roots(c2 / c3, c1 / c3, c0 / c3, t);
    else if (swap)
        n = cubic_roots(c1 / c0, c2 / c0, c3 / c0, t);
    else { /* both ends zero: D1 and D2 are singular themselves */
        t[0] = 0.0;
        n = 1;
    }
    for (i = 0; i < n; i++) {
        double C[9], m, tr, q;
        pencil(D1, D2, t[i], swap, C);
        m = minor_sum(C);
        tr = C[0] + C[4] + C[8];
        q = tr * tr - 2.0 * m; /* σa² + σb² */
        q = q > 0.0 ? m / q : 0.0;
        if (i == 0 || q < best) {
            best = q;
            memcpy(D0, C, sizeof C);
        }
    }
}

/* f_ij = λᵀ M_ij λ − a_ij, M_ij the quadric of the pair (i, j), written as
 * (λi − λj)² + s_ij λi λj − a_ij with s_ij = ‖y_i − y_j‖² = 2 (1 − y_i·y_j): for narrow
 * rays 1 − c_ij from the dot product keeps only the digits of the difference, which the
 * depths then inherit (measured: 1e-9 instead of 1e-14 on 1 in 1000 random scenes) */
static void residuals(const double l[3], const double s[3], const double a[3], double r[3])
{
    /* pairs (12, 13, 23): s = (s12, s13, s23), a = (a12, a13, a23) */
    r[0] = poi_sq(l[0] - l[1]) + s[0] * l[0] * l[1] - a[0];
    r[1] = poi_sq(l[0] - l[2]) + s[1] * l[0] * l[2] - a[1];
    r[2] = poi_sq(l[1] - l[2]) + s[2] * l[1] * l[2] - a[2];
}

/* Gauss–Newton on the three equations (the paper's refinement): each step is kept only if
 * it decreases Σ r², at most 5 */
static void refine_depths(double l[3], const double s[3], const double a[3])
{
    double r[3], e;
    int it;
    residuals(l, s, a, r);
    e = poi_dot3(r, r);
    for (it = 0; it < 5 && e > 0.0; it++) {
        double J[9], A[9], d[3], ln[3], rn[3], en, det, id;
        int k;
        J[0] = 2.0 * (l[0] - l[1]) + s[0] * l[1];
        J[1] = 2.0 * (l[1] - l[0]) + s[0] * l[0];
        J[2] = 0.0;
        J[3] = 2.0 * (l[0] - l[2]) + s[1] * l[2];
        J[4] = 0.0;
        J[5] = 2.0 * (l[2] - l[0]) + s[1] * l[0];
        J[6] = 0.0;
        J[7] = 2.0 * (l[1] - l[2]) + s[2] * l[2];
        J[8] = 2.0 * (l[2] - l[1]) + s[2] * l[1];
        /* d = J⁻¹ r by the adjugate */
        det = poi_det3(J);
        if (!(fabs(det) > 0.0))
            return;
        id = 1.0 / det;
        poi_adj3(J, A);
        poi_matvec3(A, r, d);
        for (k = 0; k < 3; k++)
            ln[k] = l[k] - id * d[k];
        residuals(ln, s, a, rn);
        en = poi_dot3(rn, rn);
        if (!(en <= e))
            return;
        memcpy(l, ln, sizeof ln);
        e = en;
    }
}

/*
 * The candidates λ on the plane through the null vector p of D0 and the unit v (⊥ p): the
 * restricted quadratic form of D (q11 α² + 2 q12 α β + q22 β² = 0 for λ ∝ α p + β v), both of
 * its roots as the vectors (t, q11) and (q22, t), t = −q12 − sgn(q12) √disc (cancellation-free
 * in either case |q11| ≷ |q22|); λ scaled by the summed equations and signed to positive
 * depths. Returns the number written into L (0–2).
 */
static int plane_candidates(const double D[9], const double S[9], double asum,
                            const double p[3], const double v[3], double L[6])
{
    double Dp[3], Dv[3], q11, q12, q22, disc, t, ab[2][2];
    int k, n = 0, i;
    poi_matvec3(D, p, Dp);
    poi_matvec3(D, v, Dv);
    q11 = poi_dot3(p, Dp);
    q12 = poi_dot3(p, Dv);
    q22 = poi_dot3(v, Dv);
    disc = q12 * q12 - q11 * q22;
    /* a double root (the danger cylinder) rounds either way: a slightly negative
     * discriminant is the double root, the refinement decides */
    if (disc < 0.0) {
        if (disc < -1e-10 * (q12 * q12 + fabs(q11 * q22)))
            return 0;
        disc = 0.0;
    }
    t = -q12 - (q12 < 0.0 ? -1.0 : 1.0) * sqrt(disc);
    ab[0][0] = t;
    ab[0][1] = q11;
    ab[1][0] = q22;
    ab[1][1] = t;
    for (k = 0; k < 2; k++) {
        double d[3], Sd[3], q, s;
        for (i = 0; i < 3; i++)
            d[i] = ab[k][0] * p[i] + ab[k][1] * v[i];
        if (unit3(d) == 0.0)
            continue;
        poi_matvec3(S, d, Sd);
        q = poi_dot3(d, Sd);
        if (!(q > 0.0))
            continue;
        s = sqrt(asum / q);
        if (d[0] + d[1] + d[2] < 0.0)
            s = -s;
        for (i = 0; i < 3; i++)
            L[3 * n + i] = s * d[i];
        n++;
    }
    return n;
}

/* the orthonormal frame (rows) of a triangle: e1 along P1 − P2, e3 normal to the plane,
 * e2 = e3 × e1 */
static void triangle_frame(const double P[9], double F[9])
{
    double d2[3];
    int i;
    for (i = 0; i < 3; i++) {
        F[i] = P[i] - P[3 + i];
        d2[i] = P[i] - P[6 + i];
    }
    poi_cross3(F, d2, F + 6);
    unit3(F);
    unit3(F + 6);
    poi_cross3(F + 6, F, F + 3);
}

/* R and X0 from the depths: the camera-frame points Y_i = λ_i y_i and the object points;
 * R = Fyᵀ Fx maps the object triangle's frame onto the camera triangle's (orthonormal to
 * rounding, exact for congruent triangles, where [Y12 Y13 Y12×Y13][X12 X13 X12×X13]⁻¹
 * loses orthogonality with the triangle's condition); X0 from the centroids,
 * X̄ = X0 + Rᵀ Ȳ */
static void pose_from_depths(const double y[9], const double Xe[9], const double Fx[9],
                             const double l[3], double R[9], double X0[3])
{
    double Y[9], Fy[9], Yc[3], RtY[3];
    int i, j;
    for (i = 0; i < 9; i++)
        Y[i] = l[i / 3] * y[i];
    for (i = 0; i < 3; i++)
        Yc[i] = (Y[i] + Y[3 + i] + Y[6 + i]) / 3.0;
    triangle_frame(Y, Fy);
    /* R = Fyᵀ Fx written out (the general poi_matmul's loops cost a tenth of the solver) */
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            R[3 * i + j] = Fy[i] * Fx[j] + Fy[3 + i] * Fx[3 + j] + Fy[6 + i] * Fx[6 + j];
    poi_matTvec3(R, Yc, RtY);
    for (i = 0; i < 3; i++)
        X0[i] = (Xe[i] + Xe[3 + i] + Xe[6 + i]) / 3.0 - RtY[i];
}

int poi_p3p(const double y[9], const double Xe[9], double R[36], double X0[12])
{
    double c[3], sq[3], a[3], d12[3], d13[3], d23[3], n13[3], Fx[9], D1[9], D2[9], D0[9],
        S[9], p[3], ea[3], eb[3], E[9], L[24], sol[12], tr, m, sa, sb, s, asum;
    int i, k, nc = 0, ns = 0, idx[4];
    for (i = 0; i < 3; i++) {
        d12[i] = Xe[i] - Xe[3 + i];
        d13[i] = Xe[i] - Xe[6 + i];
        d23[i] = Xe[3 + i] - Xe[6 + i];
    }
    a[0] = poi_dot3(d12, d12);
    a[1] = poi_dot3(d13, d13);
    a[2] = poi_dot3(d23, d23);
    poi_cross3(d12, d13, n13);
    /* collinear (or coincident) object points: the triangle has no orientation */
    if (!(poi_dot3(n13, n13) > 1e-20 * a[0] * a[1]))
        return -1;
    for (i = 0; i < 3; i++) {
        const int u = i == 2 ? 1 : 0, v = i == 0 ? 1 : 2; /* the pairs 12, 13, 23 */
        double d[3];
        for (k = 0; k < 3; k++)
            d[k] = y[3 * u + k] - y[3 * v + k];
        sq[i] = poi_dot3(d, d);
        c[i] = 1.0 - 0.5 * sq[i];
        if (!(sq[i] > 1e-30))
            return -1; /* two rays coincide */
    }
    triangle_frame(Xe, Fx);
    /* D1 = a23 M12 − a12 M23, D2 = a23 M13 − a13 M23 (Persson & Nordberg's pair) */
    memset(D1, 0, sizeof D1);
    memset(D2, 0, sizeof D2);
    D1[0] = a[2];
    D1[1] = D1[3] = -a[2] * c[0];
    D1[4] = a[2] - a[0];
    D1[5] = D1[7] = a[0] * c[2];
    D1[8] = -a[0];
    D2[0] = a[2];
    D2[2] = D2[6] = -a[2] * c[1];
    D2[4] = -a[1];
    D2[5] = D2[7] = a[1] * c[2];
    D2[8] = a[2] - a[1];
    /* S = M12 + M13 + M23, positive definite for distinct rays */
    S[0] = S[4] = S[8] = 2.0;
    S[1] = S[3] = -c[0];
    S[2] = S[6] = -c[1];
    S[5] = S[7] = -c[2];
    asum = a[0] + a[1] + a[2];
    singular_member(D1, D2, D0);
    /* D0 = σa ea eaᵀ + σb eb ebᵀ with the known zero eigenvalue (null vector p) */
    if (null_vector3(D0, p) == 0.0)
        return 0;
    tr = D0[0] + D0[4] + D0[8];
    m = minor_sum(D0);
    sa = 0.5 * (tr + (tr < 0.0 ? -1.0 : 1.0) * sqrt(fmax(tr * tr - 4.0 * m, 0.0)));
    sb = sa != 0.0 ? m / sa : 0.0;
    memcpy(E, D0, sizeof E);
    E[0] -= sa;
    E[4] -= sa;
    E[8] -= sa;
    if (sa == 0.0 || null_vector3(E, ea) == 0.0)
        return 0;
    poi_cross3(p, ea, eb);
    unit3(eb);
    /* λᵀ D0 λ = σa (eaᵀλ)² + σb (ebᵀλ)² = 0: eaᵀλ = ± s ebᵀλ, two planes through p, each
     * spanned by p and v± = s ea ± eb (normal ea ∓ s eb); semidefinite D0 (s = 0): one */
    s = -sb / sa > 0.0 ? sqrt(-sb / sa) : 0.0;
    {
        /* the restricted form of D1 or D2, whichever is larger on the planes */
        const double *D = D1;
        double n1 = 0.0, n2 = 0.0;
        for (i = 0; i < 9; i++) {
            n1 += D1[i] * D1[i];
            n2 += D2[i] * D2[i];
        }
        if (n2 > n1)
            D = D2;
        for (k = 0; k < (s > 0.0 ? 2 : 1); k++) {
            double v[3];
            for (i = 0; i < 3; i++)
                v[i] = s * ea[i] + (k ? -eb[i] : eb[i]);
            unit3(v);
            nc += plane_candidates(D, S, asum, p, v, L + 3 * nc);
        }
    }
    /* refine, keep positive depths that satisfy the equations, remove duplicates */
    for (k = 0; k < nc; k++) {
        double *l = L + 3 * k, r[3];
        int dup = 0;
        refine_depths(l, sq, a);
        residuals(l, sq, a, r);
        if (!(l[0] > 0.0 && l[1] > 0.0 && l[2] > 0.0) ||
            !(fabs(r[0]) + fabs(r[1]) + fabs(r[2]) <= 1e-8 * asum))
            continue;
        for (i = 0; i < ns && !dup; i++) {
            const double *q = sol + 3 * i;
            dup = fabs(q[0] - l[0]) + fabs(q[1] - l[1]) + fabs(q[2] - l[2]) <=
                  1e-9 * (l[0] + l[1] + l[2]);
        }
        if (!dup)
            memcpy(sol + 3 * ns++, l, sizeof(double) * 3);
    }
    /* the documented order: increasing λ1, then λ2 (insertion sort of ≤ 4) */
    for (i = 0; i < ns; i++)
        idx[i] = i;
    for (i = 1; i < ns; i++)
        for (k = i; k > 0; k--) {
            const double *u = sol + 3 * idx[k - 1], *w = sol + 3 * idx[k];
            if (u[0] > w[0] || (u[0] == w[0] && u[1] > w[1])) {
                int tmp = idx[k];
                idx[k] = idx[k - 1];
                idx[k - 1] = tmp;
            } else {
                break;
            }
        }
    for (i = 0; i < ns; i++)
        pose_from_depths(y, Xe, Fx, sol + 3 * idx[i], R + 9 * i, X0 + 3 * i);
    return ns;
}

/* the unit ray of a reduced image point, towards +z (the camera looks along +z) */
int poi_unit_ray(const double x[3], double y[3])
{
    double s = x[0] * x[0] + x[1] * x[1] + x[2] * x[2];
    int i;
    /* the plain norm and one division where the squares neither overflow nor underflow,
     * the scaled poi_norm otherwise (P3P calls this for every ray, in RANSAC millions of
     * times) */
    if (s > 1e-280 && s < 1e280)
        s = sqrt(s);
    else
        s = poi_norm(x, 3);
    if (!(s > 0.0))
        return 0;
    if (x[2] < 0.0)
        s = -s;
    s = 1.0 / s;
    for (i = 0; i < 3; i++)
        y[i] = x[i] * s;
    return 1;
}

po_status po_resection_p3p(const double x[9], const double X[12], double R[36], double X0[12],
                           int *nsol)
{
    double y[9], Xe[9], Rs[36], Xs[12];
    int i, k, n;
    if (!x || !X || !R || !X0 || !nsol)
        return PO_EINVAL;
    if (!poi_finite(x, 9) || !poi_finite(X, 12))
        return PO_ENONFINITE;
    for (i = 0; i < 3; i++) {
        if (!poi_unit_ray(x + 3 * i, y + 3 * i) || X[4 * i + 3] == 0.0)
            return PO_EDEGENERATE;
        for (k = 0; k < 3; k++) /* a division each: X4 may be tiny, its reciprocal Inf */
            Xe[3 * i + k] = X[4 * i + k] / X[4 * i + 3];
    }
    if (!poi_finite(Xe, 9))
        return PO_ENONFINITE;
    n = poi_p3p(y, Xe, Rs, Xs);
    if (n < 0)
        return PO_EDEGENERATE;
    memcpy(R, Rs, sizeof(double) * 9 * (size_t)n);
    memcpy(X0, Xs, sizeof(double) * 3 * (size_t)n);
    *nsol = n;
    return PO_OK;
}
