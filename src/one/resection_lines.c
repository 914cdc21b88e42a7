/*
 * Spatial resection with known calibration from straight lines, alone or with points
 * (resection.h: po_resection_p3l, po_resection_lines): the calibrated case of the
 * orientation from lines (DE §3.1.4, end of EN §4.2), whose uncalibrated DLT is
 * po_dlt_lines.
 *
 * Every observation gives constraints linear in R and t = −R X0 (camera frame Xc = R X + t):
 *   a line L = (d ; m) seen as l: its projection plane has the reduced normal n = Kᵀ l, so
 *     nᵀ R d = 0 (the direction lies in the plane: free of t) and nᵀ (R p + t) = 0 for a
 *     point p of the line (EN §3.3: the plane Pᵀ l contains L);
 *   a point X seen on the unit ray y: eᵀ (R X + t) = 0 for two unit e ⊥ y (EN §4.1, the
 *     two planes of the collinearity equations).
 * A minimal problem has six; the rows with t are eliminated by the left null space of their
 * t-coefficients, leaving three equations ⟨M_k, R⟩ = 0 of which the first is a line's
 * rank-one nᵀ R d. Rotating both frames so that n → e_z and d → e_x makes it R'31 = 0, i.e.
 * R' = Rz(γ) Rx(β); the other two are u + v cos β + w sin β = 0 with u, v, w affine in
 * cos γ, sin γ, and eliminating β (cos² + sin² = 1) gives a trigonometric polynomial of
 * degree 4 in γ, degree 8 in tan(γ/2): the ≤ 8 solutions of P3L (Chen 1990; the
 * parametrisation is the one of Xu et al., "Pose estimation from line correspondences: a
 * complete analysis and a series of solutions", PAMI 2017, derived here from these
 * equations). Its real roots by poi_real_roots (la/poly_roots.c), each polished by Newton
 * on (γ, β); t by least squares on the t rows.
 *
 * The same solver takes three lines (P3L), two lines and a point, or one line and two
 * points; three points go to Lambda Twist (poi_p3p). po_resection_lines scores the poses of
 * a few such samples on all data and refines the best by Levenberg–Marquardt (la/lm.h).
 */
#include <math.h>
#include <string.h>

#include "internal.h"
#include "la/lm.h"
#include "la/poly_roots.h"
#include "linalg.h"
#include "resection_internal.h"
#include "porient/resection.h"

#define P3L_MAXSOL 8

/* a constraint aᵀ R b + cᵀ t = 0 */
typedef struct pl_row {
    double a[3], b[3], c[3];
} pl_row;

/* an orthonormal right-handed frame Q (rows) whose row k (0 or 2) is the unit u */
static void frame_with(const double u[3], int k, double Q[9])
{
    double e[3] = {0.0, 0.0, 0.0}, p[3], q[3];
    int i, m = 0;
    for (i = 1; i < 3; i++)
        if (fabs(u[i]) < fabs(u[m]))
            m = i;
    e[m] = 1.0;
    poi_cross3(u, e, p);
    poi_scale_unit(p, 3);
    poi_cross3(u, p, q); /* (u, p, q) and (p, q, u) are right-handed */
    if (k == 0) {
        memcpy(Q, u, sizeof(double) * 3);
        memcpy(Q + 3, p, sizeof(double) * 3);
        memcpy(Q + 6, q, sizeof(double) * 3);
    } else {
        memcpy(Q, p, sizeof(double) * 3);
        memcpy(Q + 3, q, sizeof(double) * 3);
        memcpy(Q + 6, u, sizeof(double) * 3);
    }
}

/* the affine form f = (f_cos, f_sin, f_1) of γ, its value and its derivative */
static double aff(const double f[3], double cg, double sg)
{
    return f[0] * cg + f[1] * sg + f[2];
}

static double aff_d(const double f[3], double cg, double sg)
{
    return -f[0] * sg + f[1] * cg;
}

/*
 * u, v, w of ⟨M', Rz(γ) Rx(β)⟩ = u + v cos β + w sin β: with Rz Rx = [[cγ, −sγ cβ, sγ sβ],
 * [sγ, cγ cβ, −cγ sβ], [0, sβ, cβ]]
 */
static void uvw_of(const double Mp[9], double u[3], double v[3], double w[3])
{
    u[0] = Mp[0];
    u[1] = Mp[3];
    u[2] = 0.0;
    v[0] = Mp[4];
    v[1] = -Mp[1];
    v[2] = Mp[8];
    w[0] = -Mp[5];
    w[1] = Mp[2];
    w[2] = Mp[7];
}

/* (1 + t²) f(γ(t)), t = tan(γ/2): cos γ = (1 − t²)/(1 + t²), sin γ = 2t/(1 + t²) */
static void aff_quad(const double f[3], double q[3])
{
    q[0] = f[2] + f[0];
    q[1] = 2.0 * f[1];
    q[2] = f[2] - f[0];
}

/* p q − r s of four quadratics (degree 4) */
static void cross_quad(const double p[3], const double q[3], const double r[3],
                       const double s[3], double out[5])
{
    double t[5];
    int i;
    poi_poly_mul(p, 2, q, 2, out);
    poi_poly_mul(r, 2, s, 2, t);
    for (i = 0; i < 5; i++)
        out[i] -= t[i];
}

/* R = Cᵀ Rz(γ) Rx(β) W */
static void rotation_of(const double C[9], const double W[9], double g, double b, double R[9])
{
    const double cg = cos(g), sg = sin(g), cb = cos(b), sb = sin(b);
    const double Rp[9] = {cg, -sg * cb, sg * sb, sg, cg * cb, -cg * sb, 0.0, sb, cb};
    double T[9], Ct[9];
    poi_transpose3(C, Ct);
    poi_matmul(3, 3, 3, Ct, Rp, T);
    poi_matmul(3, 3, 3, T, W, R);
}

/*
 * β from γ by the two equations (linear in cos β, sin β) and Newton on (γ, β) for f2 = f3 =
 * 0; 0 when the two equations do not fix β (D = 0) or Newton does not reach them
 */
static int polish(double u[2][3], double v[2][3], double w[2][3], double *g, double *b)
{
    double cg = cos(*g), sg = sin(*g), U[2], V[2], Wv[2], D, cb, sb, h, scale = 0.0;
    int k, it;
    for (k = 0; k < 2; k++) {
        U[k] = aff(u[k], cg, sg);
        V[k] = aff(v[k], cg, sg);
        Wv[k] = aff(w[k], cg, sg);
        scale += poi_norm(u[k], 3) + poi_norm(v[k], 3) + poi_norm(w[k], 3);
    }
    D = V[0] * Wv[1] - V[1] * Wv[0];
    if (!(fabs(D) > 1e-10 * scale * scale))
        return 0;
    cb = (U[1] * Wv[0] - U[0] * Wv[1]) / D;
    sb = (U[0] * V[1] - U[1] * V[0]) / D;
    h = hypot(cb, sb);
    if (!(h > 0.5 && h < 2.0)) /* far from the unit circle: a root the rounding made */
        return 0;
    *b = atan2(sb, cb);
    for (it = 0; it < 4; it++) {
        double f[2], J[4], det, dg, db;
        cg = cos(*g);
        sg = sin(*g);
        cb = cos(*b);
        sb = sin(*b);
        for (k = 0; k < 2; k++) {
            f[k] = aff(u[k], cg, sg) + aff(v[k], cg, sg) * cb + aff(w[k], cg, sg) * sb;
            J[2 * k] = aff_d(u[k], cg, sg) + aff_d(v[k], cg, sg) * cb + aff_d(w[k], cg, sg) * sb;
            J[2 * k + 1] = -aff(v[k], cg, sg) * sb + aff(w[k], cg, sg) * cb;
        }
        det = J[0] * J[3] - J[1] * J[2];
        if (!(fabs(det) > 0.0))
            break;
        dg = (J[3] * f[0] - J[1] * f[1]) / det;
        db = (J[0] * f[1] - J[2] * f[0]) / det;
        *g -= dg;
        *b -= db;
        if (fabs(dg) + fabs(db) < 1e-15)
            break;
    }
    cg = cos(*g);
    sg = sin(*g);
    cb = cos(*b);
    sb = sin(*b);
    for (k = 0; k < 2; k++)
        if (!(fabs(aff(u[k], cg, sg) + aff(v[k], cg, sg) * cb + aff(w[k], cg, sg) * sb) <=
              1e-8 * scale))
            return 0;
    return 1;
}

/*
 * The rotations with a1ᵀ R b1 = 0 (a1, b1 unit), ⟨M2, R⟩ = 0, ⟨M3, R⟩ = 0 (≤ 8, ordered by
 * γ); −1 when the equations leave the rotation free (the eliminant vanishes: parallel lines)
 */
static int rotations(const double a1[3], const double b1[3], const double M2[9],
                     const double M3[9], double *Rs)
{
    double C[9], W[9], Wt[9], T[9], Mp[2][9], u[2][3], v[2][3], w[2][3], q[2][3][3], A[5],
        B[5], D[5], P[9], t1[9], t2[9], roots[8], big = 0.0, scale;
    int k, i, nr, ns = 0;
    frame_with(a1, 2, C);
    frame_with(b1, 0, W);
    poi_transpose3(W, Wt);
    for (k = 0; k < 2; k++) { /* M' = C M Wᵀ */
        poi_matmul(3, 3, 3, C, k ? M3 : M2, T);
        poi_matmul(3, 3, 3, T, Wt, Mp[k]);
        poi_scale_unit(Mp[k], 9);
        uvw_of(Mp[k], u[k], v[k], w[k]);
        aff_quad(u[k], q[k][0]);
        aff_quad(v[k], q[k][1]);
        aff_quad(w[k], q[k][2]);
    }
    /* cos β = A / D, sin β = B / D with A = u3 w2 − u2 w3, B = u2 v3 − u3 v2,
     * D = v2 w3 − v3 w2 (k = 0, 1 for 2, 3); A² + B² − D² = 0 */
    cross_quad(q[1][0], q[0][2], q[0][0], q[1][2], A);
    cross_quad(q[0][0], q[1][1], q[1][0], q[0][1], B);
    cross_quad(q[0][1], q[1][2], q[1][1], q[0][2], D);
    poi_poly_mul(A, 4, A, 4, P);
    poi_poly_mul(B, 4, B, 4, t1);
    poi_poly_mul(D, 4, D, 4, t2);
    for (i = 0; i < 9; i++) {
        P[i] += t1[i] - t2[i];
        big = fabs(P[i]) > big ? fabs(P[i]) : big;
    }
    /* the terms are products of four unit-scaled entries: P ≡ 0 to rounding means every γ */
    if (!(big > 1e-12))
        return -1;
    scale = big;
    for (i = 0; i < 9; i++)
        P[i] /= scale;
    poi_real_roots(P, 8, roots, &nr);
    /* γ = π (t = ∞) is a root when the leading coefficient vanishes */
    if (fabs(P[8]) <= 1e-10 && nr < 8)
        roots[nr++] = HUGE_VAL;
    for (i = 0; i < nr; i++) {
        double g = isfinite(roots[i]) ? 2.0 * atan(roots[i]) : 3.14159265358979323846, b = 0.0;
        int j, dup = 0;
        if (!polish(u, v, w, &g, &b))
            continue;
        rotation_of(C, W, g, b, Rs + 9 * ns);
        for (j = 0; j < ns && !dup; j++) { /* a double root found twice */
            double dr = 0.0;
            int l;
            for (l = 0; l < 9; l++)
                dr += fabs(Rs[9 * j + l] - Rs[9 * ns + l]);
            dup = dr < 1e-9;
        }
        if (!dup)
            ns++;
    }
    return ns;
}

/* ⟨M, R⟩ = Σ a_ij M_ij: a bᵀ accumulated with weight z */
static void add_outer(double z, const double a[3], const double b[3], double M[9])
{
    int i, j;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            M[3 * i + j] += z * a[i] * b[j];
}

/*
 * The left null space of the k×3 matrix C of the t-coefficients c_i (3 < k ≤ 5): the last
 * k − 3 left singular vectors of C (rows of Z, k entries each, unit); 0 if the c_i do not
 * span R³ (third singular value below 1e-9 of the first)
 */
static int left_null(int k, const pl_row *T, double Z[2][5])
{
    double C[15], s[3], U[25];
    int i, j;
    for (i = 0; i < k; i++)
        for (j = 0; j < 3; j++)
            C[3 * i + j] = T[i].c[j];
    if (poi_svd(k, 3, C, s, U, NULL) != PO_OK || !(s[2] > 1e-9 * s[0]))
        return 0;
    for (j = 3; j < k; j++)
        for (i = 0; i < k; i++)
            Z[j - 3][i] = U[k * i + j];
    return 1;
}

/* t from the rows T (least squares: 3 ≤ k rows), X0 = −Rᵀ t; 0 if they do not fix t */
static int centre_of(int k, const pl_row *T, const double R[9], double X0[3])
{
    double N[9] = {0}, Ni[9], r[3] = {0, 0, 0}, t[3], Rb[3];
    int i, a, b;
    for (i = 0; i < k; i++) {
        double e;
        poi_matvec3(R, T[i].b, Rb);
        e = -poi_dot3(T[i].a, Rb);
        for (a = 0; a < 3; a++) {
            r[a] += T[i].c[a] * e;
            for (b = 0; b < 3; b++)
                N[3 * a + b] += T[i].c[a] * T[i].c[b];
        }
    }
    if (!poi_inv3(N, Ni, 1e-10))
        return 0;
    poi_matvec3(Ni, r, t);
    poi_matTvec3(R, t, X0);
    X0[0] = -X0[0];
    X0[1] = -X0[1];
    X0[2] = -X0[2];
    return 1;
}

/*
 * The minimal poses from nf ≥ 1 t-free rows F (c = 0, the first one's a, b unit) and nt
 * rows T with t, nf + nt − 3 = 3: into Rs, X0s (≤ 8 each); their number, −1 if degenerate
 */
static int minimal_poses(int nf, const pl_row *F, int nt, const pl_row *T, double *Rs,
                         double *X0s)
{
    double M[2][9], Z[2][5], Rt[P3L_MAXSOL * 9];
    int nm = 0, i, k, n, ns = 0;
    memset(M, 0, sizeof M);
    for (i = 1; i < nf; i++)
        add_outer(1.0, F[i].a, F[i].b, M[nm++]);
    if (nt > 3) {
        if (!left_null(nt, T, Z))
            return -1;
        for (k = 0; k < nt - 3; k++, nm++)
            for (i = 0; i < nt; i++)
                add_outer(Z[k][i], T[i].a, T[i].b, M[nm]);
    }
    n = rotations(F[0].a, F[0].b, M[0], M[1], Rt);
    if (n < 0)
        return -1;
    for (i = 0; i < n; i++)
        if (centre_of(nt, T, Rt + 9 * i, X0s + 3 * ns)) {
            memcpy(Rs + 9 * ns, Rt + 9 * i, sizeof(double) * 9);
            ns++;
        } else if (i == 0) {
            return -1; /* t unfixed for one rotation: for every one (the c_i do not span) */
        }
    return ns;
}

/* ---- the observations ---- */

static double dist_sq(const double a[3], const double b[3])
{
    return poi_sq(a[0] - b[0]) + poi_sq(a[1] - b[1]) + poi_sq(a[2] - b[2]);
}

/* the line's unit direction d, its moment m (scaled with d) and the point p of the line
 * nearest o; 0 for a line at infinity (d = 0) or off the Plücker condition */
static int line_parts(const double L[6], const double o[3], double d[3], double m[3],
                      double p[3])
{
    double s = poi_norm(L, 3), dm[3], q[3];
    int k;
    if (!(s > 0.0))
        return 0;
    if (!(fabs(poi_dot3(L, L + 3)) <= 1e-8 * s * poi_norm(L + 3, 3)))
        return 0;
    for (k = 0; k < 3; k++) {
        d[k] = L[k] / s;
        m[k] = L[k + 3] / s;
    }
    /* the point nearest the origin is d × m; then the one nearest o */
    poi_cross3(d, m, dm);
    for (k = 0; k < 3; k++)
        q[k] = o[k] - dm[k];
    {
        const double h = poi_dot3(q, d);
        for (k = 0; k < 3; k++)
            p[k] = dm[k] + h * d[k];
    }
    return 1;
}

/* the unit reduced normal n = Kᵀ l / ‖Kᵀ l‖; 0 for l = 0 or the line at infinity */
static int line_normal(const double Kn[9], const double l[3], double n[3])
{
    n[0] = Kn[0] * l[0];
    n[1] = Kn[1] * l[0] + Kn[4] * l[1];
    n[2] = Kn[2] * l[0] + Kn[5] * l[1] + l[2];
    if (!(fabs(l[0]) + fabs(l[1]) > 1e-12 * fabs(l[2])))
        return 0;
    return poi_scale_unit(n, 3) > 0.0;
}

/* the two rows of a line: nᵀ R d = 0 into F, nᵀ (R p + t) = 0 into T */
static void line_rows(const double n[3], const double d[3], const double p[3], pl_row *F,
                      pl_row *T)
{
    memcpy(F->a, n, sizeof F->a);
    memcpy(F->b, d, sizeof F->b);
    F->c[0] = F->c[1] = F->c[2] = 0.0;
    memcpy(T->a, n, sizeof T->a);
    memcpy(T->b, p, sizeof T->b);
    memcpy(T->c, n, sizeof T->c);
}

/* the two rows eᵀ (R X + t) = 0 of a point on the unit ray y */
static void point_rows(const double y[3], const double X[3], pl_row *T)
{
    double Q[9];
    int k;
    frame_with(y, 2, Q);
    for (k = 0; k < 2; k++) {
        memcpy(T[k].a, Q + 3 * k, sizeof T[k].a);
        memcpy(T[k].b, X, sizeof T[k].b);
        memcpy(T[k].c, Q + 3 * k, sizeof T[k].c);
    }
}

/* ---- P3L ---- */

po_status po_resection_p3l(const double l[9], const double L[18], double R[72], double X0[24],
                           int *nsol)
{
    const double I3[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
    double o[3] = {0, 0, 0}, d[3], m[3], p[3], n[3], s = 0.0, Rs[72], Xs[24];
    pl_row F[3], T[3];
    int i, k, ns;
    if (!l || !L || !R || !X0 || !nsol)
        return PO_EINVAL;
    if (!poi_finite(l, 9) || !poi_finite(L, 18))
        return PO_ENONFINITE;
    /* the origin of the solver's frame: the centroid of the points of the lines nearest
     * the world origin, and its scale: their spread (the solution does not depend on it,
     * its rounding does) */
    for (i = 0; i < 3; i++) {
        if (!line_parts(L + 6 * i, o, d, m, p))
            return PO_EDEGENERATE;
    }
    {
        double c[3] = {0, 0, 0};
        for (i = 0; i < 3; i++) {
            line_parts(L + 6 * i, o, d, m, p);
            for (k = 0; k < 3; k++)
                c[k] += p[k] / 3.0;
        }
        memcpy(o, c, sizeof o);
    }
    for (i = 0; i < 3; i++) {
        line_parts(L + 6 * i, o, d, m, p);
        s += dist_sq(p, o);
    }
    s = sqrt(s / 3.0);
    if (!(s > 0.0))
        s = 1.0;
    for (i = 0; i < 3; i++) {
        line_parts(L + 6 * i, o, d, m, p);
        for (k = 0; k < 3; k++)
            p[k] = (p[k] - o[k]) / s;
        if (!line_normal(I3, l + 3 * i, n))
            return PO_EDEGENERATE;
        line_rows(n, d, p, F + i, T + i);
    }
    ns = minimal_poses(3, F, 3, T, Rs, Xs);
    if (ns < 0)
        return PO_EDEGENERATE;
    for (i = 0; i < ns; i++)
        for (k = 0; k < 3; k++)
            Xs[3 * i + k] = o[k] + s * Xs[3 * i + k];
    if (!poi_finite(Rs, 9 * (size_t)ns) || !poi_finite(Xs, 3 * (size_t)ns))
        return PO_EDEGENERATE;
    memcpy(R, Rs, sizeof(double) * 9 * (size_t)ns);
    memcpy(X0, Xs, sizeof(double) * 3 * (size_t)ns);
    *nsol = ns;
    return PO_OK;
}

/* ---- PnL: lines and points, minimal starts and Levenberg–Marquardt ---- */

typedef struct pl_problem {
    size_t nl, nx;
    const double *l, *L;
    poi_resect_obs pts; /* the points as po_resection's (pixels, homogeneous) */
    double Kn[9], Ki[9], c;
    double o[3], s; /* the frame of the minimal solvers: X' = (X − o) / s */
} pl_problem;

/*
 * The error of a line: the observed projection plane (unit reduced normal n = Kᵀ l) and the
 * plane through the centre and L (normal R (m + d × X0), the moment of L about X0 in the
 * camera frame) differ by the angle θ; r = c n × u (u the unit normal of the second) has
 * ‖r‖ = c sin θ, c = √(K11 K22). Both are planes through the centre, so this needs no end
 * points: it is what an infinite image line measures. For a line near the principal point
 * a shift by δ pixels tilts the plane by δ / c, so ‖r‖ ≈ δ, in pixels as the points' error
 * (a turn of the line by α about its foot gives ‖r‖ ≈ c α · (its distance from the principal
 * point) / c, and far from the principal point the pixel distance of a line grows as
 * 1 / cos² of the ray's angle: the error weights the lines as the rays, not the pixels).
 * Returns 0 when L passes through the centre (the plane is undefined).
 */
static int line_residual(const pl_problem *p, size_t i, const double R[9], const double X0[3],
                         double r[3], double mc[3], double n[3], double d[3], double *h)
{
    const double zero[3] = {0, 0, 0};
    double m[3], q[3], mw[3], dx[3];
    int k;
    line_parts(p->L + 6 * i, zero, d, m, q);
    line_normal(p->Kn, p->l + 3 * i, n);
    poi_cross3(d, X0, dx);
    for (k = 0; k < 3; k++)
        mw[k] = m[k] + dx[k];
    poi_matvec3(R, mw, mc);
    *h = poi_norm(mc, 3);
    /* the distance of X0 from L is *h: zero (to rounding) on the line */
    if (!(*h > 1e-12 * (poi_norm(m, 3) + poi_norm(X0, 3))))
        return 0;
    for (k = 0; k < 3; k++)
        q[k] = mc[k] / *h;
    poi_cross3(n, q, r);
    for (k = 0; k < 3; k++)
        r[k] *= p->c;
    return 1;
}

/* the cost Σ‖x − π(.)‖² + Σ c² sin² θ; a value > bail once the sum exceeds it; HUGE_VAL for
 * a point behind the camera or a line through the centre */
static double pl_cost(const pl_problem *p, const double R[9], const double X0[3], double bail)
{
    double c = 0.0;
    size_t i;
    if (p->nx > 0) {
        c = poi_resection_points_cost(&p->pts, p->Kn, R, X0, bail);
        if (c == HUGE_VAL)
            return HUGE_VAL;
    }
    for (i = 0; i < p->nl && c <= bail; i++) {
        double r[3], mc[3], n[3], d[3], h;
        if (!line_residual(p, i, R, X0, r, mc, n, d, &h))
            return HUGE_VAL;
        c += poi_dot3(r, r);
    }
    return isfinite(c) ? c : HUGE_VAL;
}

/* N = JᵀJ and g = −Jᵀr over (δω, δX0): the points' (resection.c) plus the lines' */
static void pl_normal(const pl_problem *p, const double R[9], const double X0[3], double N[36],
                      double g[6])
{
    size_t i;
    int a, b, k;
    if (p->nx > 0) {
        poi_resection_points_normal(&p->pts, p->Kn, R, X0, N, g);
    } else {
        memset(N, 0, sizeof(double) * 36);
        memset(g, 0, sizeof(double) * 6);
    }
    for (i = 0; i < p->nl; i++) {
        double r[3], mc[3], n[3], d[3], h, u[3], G[9], Sn[9], A[9], S[9], J[18], T[9];
        if (!line_residual(p, i, R, X0, r, mc, n, d, &h))
            continue;
        for (k = 0; k < 3; k++)
            u[k] = mc[k] / h;
        /* ∂u/∂mc = (I − u uᵀ) / h; δmc = δω × mc = −S(mc) δω, ∂mc/∂X0 = R S(d) */
        for (a = 0; a < 3; a++)
            for (b = 0; b < 3; b++)
                G[3 * a + b] = ((a == b ? 1.0 : 0.0) - u[a] * u[b]) / h;
        poi_skew3(n, Sn);
        poi_matmul(3, 3, 3, Sn, G, A);
        for (k = 0; k < 9; k++)
            A[k] *= p->c;
        poi_skew3(mc, S);
        poi_matmul(3, 3, 3, A, S, T);
        for (a = 0; a < 3; a++)
            for (b = 0; b < 3; b++)
                J[6 * a + b] = -T[3 * a + b];
        poi_skew3(d, S);
        poi_matmul(3, 3, 3, R, S, G);
        poi_matmul(3, 3, 3, A, G, T);
        for (a = 0; a < 3; a++)
            for (b = 0; b < 3; b++)
                J[6 * a + 3 + b] = T[3 * a + b];
        for (a = 0; a < 6; a++) {
            for (k = 0; k < 3; k++)
                g[a] -= J[6 * k + a] * r[k];
            for (b = 0; b < 6; b++) {
                double sum = 0.0;
                for (k = 0; k < 3; k++)
                    sum += J[6 * k + a] * J[6 * k + b];
                N[6 * a + b] += sum;
            }
        }
    }
}

/* the damping of po_resection's LM (resection.c), for the same reasons */
static const poi_lm_policy PNL_LM = {
    .lambda0 = 1e-3, .up = 10.0, .down = 10.0, .cap = 1e10, .floor = 1e-12, .floor_clamps = 1,
    .max_tries = 3, .max_iter = 100, .accept_equal = 0, .rel_tol = 1e-10, .damp_add = 0.0,
    .damp_zero = 1.0,
    .singular = PO_OK};

/* LM from R, X0 in place; the final cost, HUGE_VAL on failure (R, X0 then as they were) */
static double pl_refine(const pl_problem *p, double R[9], double X0[3])
{
    double work[POI_LM_WORK(6)], Rc[9], Xc[3], Rt[9], Xt[3], dR[9];
    poi_lm lm;
    int rq;
    memcpy(Rc, R, sizeof Rc);
    memcpy(Xc, X0, sizeof Xc);
    memcpy(Rt, R, sizeof Rt);
    memcpy(Xt, X0, sizeof Xt);
    poi_lm_start(&lm, &PNL_LM, 6, work, pl_cost(p, Rc, Xc, HUGE_VAL));
    if (!isfinite(lm.cost))
        return HUGE_VAL;
    while ((rq = poi_lm_next(&lm)) != POI_LM_DONE) {
        if (rq == POI_LM_LINEARIZE) {
            pl_normal(p, Rc, Xc, lm.N, lm.g);
        } else if (rq == POI_LM_TRIAL) {
            poi_rotation_exp(lm.delta, dR);
            poi_matmul(3, 3, 3, dR, Rc, Rt);
            Xt[0] = Xc[0] + lm.delta[3];
            Xt[1] = Xc[1] + lm.delta[4];
            Xt[2] = Xc[2] + lm.delta[5];
            lm.trial = pl_cost(p, Rt, Xt, HUGE_VAL);
        } else {
            memcpy(Rc, Rt, sizeof Rc);
            memcpy(Xc, Xt, sizeof Xc);
        }
    }
    if (lm.status != PO_OK || !poi_finite(Rc, 9) || !poi_finite(Xc, 3))
        return HUGE_VAL;
    memcpy(R, Rc, sizeof Rc);
    memcpy(X0, Xc, sizeof Xc);
    return lm.cost;
}

/* the rows of line i and of point j in the solvers' frame */
static void sample_line(const pl_problem *p, size_t i, pl_row *F, pl_row *T)
{
    double d[3], m[3], q[3], n[3];
    int k;
    line_parts(p->L + 6 * i, p->o, d, m, q);
    for (k = 0; k < 3; k++)
        q[k] = (q[k] - p->o[k]) / p->s;
    line_normal(p->Kn, p->l + 3 * i, n);
    line_rows(n, d, q, F, T);
}

/* the unit ray of point j and its object point in the solvers' frame; 0 for a zero ray */
static int sample_point(const pl_problem *p, size_t j, double y[3], double Xs[3])
{
    const double *X = p->pts.X + 4 * j;
    double r[3];
    int k;
    poi_matvec3(p->Ki, p->pts.x + 3 * j, r);
    for (k = 0; k < 3; k++)
        Xs[k] = (X[k] / X[3] - p->o[k]) / p->s;
    return poi_unit_ray(r, y);
}

/* the poses of sample s of type ty (0: 3 lines, 1: 2 lines + 1 point, 2: 1 line + 2
 * points, 3: 3 points), world frame; their number (0 if degenerate or not applicable) */
static int sample_poses(const pl_problem *p, int ty, int s, double *Rs, double *X0s)
{
    const int nl = 3 - ty, np = ty;
    pl_row F[3], T[7];
    double y[9], Xe[9];
    size_t li[3], pj[3];
    int i, k, nt = 0, n;
    if ((size_t)nl > p->nl || (size_t)np > p->nx)
        return 0;
    for (i = 0; i < nl; i++)
        li[i] = ((size_t)s + (size_t)i * p->nl / (size_t)nl) % p->nl;
    for (i = 0; i < np; i++)
        pj[i] = ((size_t)s + (size_t)i * p->nx / (size_t)np) % p->nx;
    for (i = 0; i < nl; i++)
        for (k = 0; k < i; k++)
            if (li[i] == li[k])
                return 0;
    for (i = 0; i < np; i++)
        for (k = 0; k < i; k++)
            if (pj[i] == pj[k])
                return 0;
    for (i = 0; i < nl; i++)
        sample_line(p, li[i], F + i, T + nt++);
    for (i = 0; i < np; i++) {
        if (!sample_point(p, pj[i], y + 3 * i, Xe + 3 * i))
            return 0;
        if (ty < 3) {
            point_rows(y + 3 * i, Xe + 3 * i, T + nt);
            nt += 2;
        }
    }
    n = ty < 3 ? minimal_poses(nl, F, nt, T, Rs, X0s) : poi_p3p(y, Xe, Rs, X0s);
    if (n <= 0)
        return 0;
    for (i = 0; i < n; i++)
        for (k = 0; k < 3; k++)
            X0s[3 * i + k] = p->o[k] + p->s * X0s[3 * i + k];
    return n;
}

/*
 * The smallest eigenvalue of N over its largest, with X0 in units of the distance sd from
 * the centre to the scene (an image shift by a turn δω and by a move δX0 are then alike):
 * near zero when the data leave the pose free (parallel lines alone, lines through one
 * point, lines through the centre)
 */
static double pl_condition(const pl_problem *p, const double R[9], const double X0[3])
{
    double N[36], g[6], w[6], sd = 0.0;
    size_t i;
    int a, b;
    for (i = 0; i < p->nl; i++) {
        double d[3], m[3], q[3];
        line_parts(p->L + 6 * i, X0, d, m, q);
        sd += dist_sq(q, X0);
    }
    for (i = 0; i < p->nx; i++) {
        const double *X = p->pts.X + 4 * i;
        const double e[3] = {X[0] / X[3], X[1] / X[3], X[2] / X[3]};
        sd += dist_sq(e, X0);
    }
    sd = sqrt(sd / (double)(p->nl + p->nx));
    pl_normal(p, R, X0, N, g);
    for (a = 0; a < 6; a++)
        for (b = 0; b < 6; b++)
            N[6 * a + b] *= (a >= 3 ? sd : 1.0) * (b >= 3 ? sd : 1.0);
    if (poi_eig_sym(6, N, w, NULL) != PO_OK || !(w[5] > 0.0))
        return 0.0;
    return w[0] / w[5];
}

/* the starts kept and refined, the samples of each type, the condition of a determined pose */
#define PNL_KEEP 4
#define PNL_SAMPLES 4
#define PNL_COND 1e-10

po_status po_resection_lines(size_t n_l, const double *l, const double *L, size_t n_x,
                             const double *x, const double *X, const double K[9], double R[9],
                             double X0[3])
{
    pl_problem p;
    double kr[PNL_KEEP * 9], kx[PNL_KEEP * 3], ks[PNL_KEEP], Rb[9], Xb[3], cb = HUGE_VAL;
    size_t i;
    int nk = 0, ty, s, k;
    if (!L || !l || !K || !R || !X0 || (n_x > 0 && (!x || !X)) || !poi_count_ok(n_l) ||
        !poi_count_ok(n_x))
        return PO_EINVAL;
    if (n_l + n_x < 3)
        return PO_ETOOFEW;
    if (!poi_finite(l, 3 * n_l) || !poi_finite(L, 6 * n_l) || !poi_finite(K, 9) ||
        (n_x > 0 && (!poi_finite(x, 3 * n_x) || !poi_finite(X, 4 * n_x))))
        return PO_ENONFINITE;
    memset(&p, 0, sizeof p);
    p.nl = n_l;
    p.nx = n_x;
    p.l = l;
    p.L = L;
    p.pts.x = x;
    p.pts.X = X;
    p.pts.k = n_x;
    if (!poi_resection_calibration(K, p.Kn, p.Ki))
        return PO_EDEGENERATE;
    p.c = sqrt(fabs(p.Kn[0] * p.Kn[4]));
    /* the solvers' frame: the centroid and spread of the points and the lines' points */
    for (i = 0; i < n_l; i++) {
        double d[3], m[3], q[3], n[3];
        const double zero[3] = {0, 0, 0};
        if (!line_parts(L + 6 * i, zero, d, m, q) || !line_normal(p.Kn, l + 3 * i, n))
            return PO_EDEGENERATE;
        for (k = 0; k < 3; k++)
            p.o[k] += q[k] / (double)(n_l + n_x);
    }
    for (i = 0; i < n_x; i++) {
        if (x[3 * i + 2] == 0.0 || X[4 * i + 3] == 0.0)
            return PO_EDEGENERATE;
        for (k = 0; k < 3; k++)
            p.o[k] += X[4 * i + k] / X[4 * i + 3] / (double)(n_l + n_x);
    }
    for (i = 0; i < n_l; i++) {
        double d[3], m[3], q[3];
        line_parts(L + 6 * i, p.o, d, m, q);
        p.s += dist_sq(q, p.o);
    }
    for (i = 0; i < n_x; i++) {
        const double *Xi = X + 4 * i;
        const double e[3] = {Xi[0] / Xi[3], Xi[1] / Xi[3], Xi[2] / Xi[3]};
        p.s += dist_sq(e, p.o);
    }
    p.s = sqrt(p.s / (double)(n_l + n_x));
    if (!(p.s > 0.0) || !isfinite(p.s))
        return PO_EDEGENERATE;
    /* the minimal samples of every applicable type, each pose scored on all data; the
     * PNL_KEEP best kept in order (branch and bound past the worst kept) */
    for (ty = 0; ty < 4; ty++)
        for (s = 0; s < PNL_SAMPLES; s++) {
            double Rs[P3L_MAXSOL * 9], Xs[P3L_MAXSOL * 3];
            const int n = sample_poses(&p, ty, s, Rs, Xs);
            for (k = 0; k < n; k++) {
                const double bail = nk < PNL_KEEP ? HUGE_VAL : ks[nk - 1];
                const double c = pl_cost(&p, Rs + 9 * k, Xs + 3 * k, bail);
                int j;
                if (!(c < bail))
                    continue;
                j = nk < PNL_KEEP ? nk++ : nk - 1;
                for (; j > 0 && ks[j - 1] > c; j--) {
                    ks[j] = ks[j - 1];
                    memcpy(kr + 9 * j, kr + 9 * (j - 1), sizeof(double) * 9);
                    memcpy(kx + 3 * j, kx + 3 * (j - 1), sizeof(double) * 3);
                }
                ks[j] = c;
                memcpy(kr + 9 * j, Rs + 9 * k, sizeof(double) * 9);
                memcpy(kx + 3 * j, Xs + 3 * k, sizeof(double) * 3);
            }
        }
    for (k = 0; k < nk; k++) {
        const double c = pl_refine(&p, kr + 9 * k, kx + 3 * k);
        if (c < cb) {
            cb = c;
            memcpy(Rb, kr + 9 * k, sizeof Rb);
            memcpy(Xb, kx + 3 * k, sizeof Xb);
        }
    }
    if (!isfinite(cb) || !(pl_condition(&p, Rb, Xb) > PNL_COND))
        return PO_EDEGENERATE;
    memcpy(R, Rb, sizeof Rb);
    memcpy(X0, Xb, sizeof Xb);
    return PO_OK;
}
