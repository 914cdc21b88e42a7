/*
 * EN §5.2 (DE §4), calibrated: the relative orientation from E by the three steps of EN §5.2
 * plus cheirality, and the triangulation of points (linear and optimal). E itself:
 * essential.c, essential_5pt.c. Conventions: include/porient/relative.h (E = S(T) Rᵀ,
 * n1ᵀ E n2 = 0).
 */
#include <float.h>
#include <math.h>
#include <string.h>

#include "internal.h"
#include "linalg.h"
#include "porient/relative.h"
#include "porient/two_images.h"
#include "porient/geometry.h"

#define LA_N 4
#include "small_tmpl.h"

/* ---- EN §5.2: relative orientation ------------------------------------------------- */

/* Ray direction of an unoriented image point: the sign with third coordinate >= 0. */
static void ray(const double *x, double d[3])
{
    double s = x[2] < 0.0 ? -1.0 : 1.0;
    d[0] = s * x[0];
    d[1] = s * x[1];
    d[2] = s * x[2];
}

/*
 * For R = Ra and R = Rb, the number of correspondences in front of both cameras with the
 * base +T (cnt[0], cnt[2]) and -T (cnt[1], cnt[3]). The rays λ1 n1 and T + λ2 R^T n2 meet
 * (in the least-squares sense) at depths with the signs of (n1 × m)·(T × m) and
 * (n1 × m)·(T × n1), m = R^T n2; flipping T flips both. A parallax below 1e-8 rad never
 * counts (compared squared: no square roots per point).
 */
static void count_in_front(const double Ra[9], const double Rb[9], const double T[3],
                           size_t n, const double *x1, const double *x2, size_t cnt[4])
{
    size_t i;
    int c;
    cnt[0] = cnt[1] = cnt[2] = cnt[3] = 0;
    for (i = 0; i < n; i++) {
        double n1[3], n2[3], tn[3], n11;
        ray(x1 + 3 * i, n1);
        ray(x2 + 3 * i, n2);
        n11 = poi_dot3(n1, n1);
        poi_cross3(T, n1, tn);
        for (c = 0; c < 2; c++) {
            const double *R = c == 0 ? Ra : Rb;
            double m[3], q[3], tm[3], d1, d2;
            m[0] = R[0] * n2[0] + R[3] * n2[1] + R[6] * n2[2];
            m[1] = R[1] * n2[0] + R[4] * n2[1] + R[7] * n2[2];
            m[2] = R[2] * n2[0] + R[5] * n2[1] + R[8] * n2[2];
            poi_cross3(n1, m, q);
            if (!(poi_dot3(q, q) > 1e-16 * n11 * poi_dot3(m, m)))
                continue;
            poi_cross3(T, m, tm);
            d1 = poi_dot3(q, tm);
            d2 = poi_dot3(q, tn);
            if (d1 > 0.0 && d2 > 0.0)
                cnt[2 * c]++;
            else if (d1 < 0.0 && d2 < 0.0)
                cnt[2 * c + 1]++;
        }
    }
}

po_status po_relative_orientation(const double E[9], size_t n, const double *x1,
                                  const double *x2, double R[9], double T[3])
{
    double s[3], U[9], Vt[9], t[3], S[9], Et[9], M[9], Ra[9], Rb[9], d;
    double cand_R[4][9], cand_T[4][3];
    size_t cnt[4], best_cnt = 0;
    int i, j, best = 0;
    po_status st;
    if (!E || !x1 || !x2 || !R || !T || !poi_count_ok(n))
        return PO_EINVAL;
    if (n == 0)
        return PO_ETOOFEW;
    if (!poi_finite(E, 9) || !poi_finite(x1, 3 * n) || !poi_finite(x2, 3 * n))
        return PO_ENONFINITE;
    /* step 1: T^T E = 0, the left singular vector of the smallest singular value */
    st = poi_svd(3, 3, E, s, U, NULL);
    if (st != PO_OK)
        return st;
    if (!(s[1] > POI_TOL_RANK * s[0]))
        return PO_EDEGENERATE;
    for (i = 0; i < 3; i++)
        t[i] = U[3 * i + 2];
    /* step 2: E^T S_T = U Λ V^T */
    po_skew(t, S);
    poi_transpose3(E, Et);
    poi_matmul(3, 3, 3, Et, S, M);
    st = poi_svd(3, 3, M, s, U, Vt);
    if (st != PO_OK)
        return st;
    /* step 3: R = U V^T (Arun et al.); the third singular value of E^T S_T is zero, so its
     * singular vector's sign is free: choose it to make det R = +1. The twisted partner
     * U diag(-1, -1, d) V^T fits -E; together with ±T these are the four candidates. */
    d = poi_det3(U) * poi_det3(Vt) > 0.0 ? 1.0 : -1.0;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++) {
            double uv0 = U[3 * i] * Vt[j], uv1 = U[3 * i + 1] * Vt[3 + j];
            double uv2 = U[3 * i + 2] * Vt[6 + j];
            Ra[3 * i + j] = uv0 + uv1 + d * uv2;
            Rb[3 * i + j] = -uv0 - uv1 + d * uv2;
        }
    count_in_front(Ra, Rb, t, n, x1, x2, cnt);
    for (i = 0; i < 4; i++) {
        double sg = (i & 1) ? -1.0 : 1.0;
        memcpy(cand_R[i], i < 2 ? Ra : Rb, sizeof Ra);
        for (j = 0; j < 3; j++)
            cand_T[i][j] = sg * t[j];
        if (cnt[i] > best_cnt) {
            best_cnt = cnt[i];
            best = i;
        }
    }
    /* majority rule: more than two thirds of all n points in front of both cameras */
    if (best_cnt == 0 || !(3 * best_cnt > 2 * n))
        return PO_ECHEIRALITY;
    memcpy(R, cand_R[best], sizeof Ra);
    memcpy(T, cand_T[best], sizeof t);
    return PO_OK;
}

/* ---- triangulation -------------------------------------------------------------------- */

/*
 * poi_finite for long arrays: v * 0 is 0 for finite v and NaN for NaN and ±Inf, so four
 * independent sums of them tell without a branch per element.
 */
static int all_finite(const double *v, size_t n)
{
    double s0 = 0.0, s1 = 0.0, s2 = 0.0, s3 = 0.0;
    size_t i;
    for (i = 0; i + 4 <= n; i += 4) {
        s0 += v[i] * 0.0;
        s1 += v[i + 1] * 0.0;
        s2 += v[i + 2] * 0.0;
        s3 += v[i + 3] * 0.0;
    }
    for (; i < n; i++)
        s0 += v[i] * 0.0;
    return s0 + s1 + s2 + s3 == 0.0;
}

/*
 * A camera prepared for triangulation: its rows divided by ‖m3‖ (the depth scale: hoisted
 * out of the per-point loop), and sign(det M).
 */
typedef struct tri_cam {
    const double *P;
    double q[12]; /* P / ‖m3‖, row-major */
    double sdet;
} tri_cam;

static void tri_cam_init(const double P[12], tri_cam *c)
{
    double M[9], n3 = sqrt(P[8] * P[8] + P[9] * P[9] + P[10] * P[10]), s;
    int k;
    for (k = 0; k < 3; k++) {
        M[3 * k] = P[4 * k];
        M[3 * k + 1] = P[4 * k + 1];
        M[3 * k + 2] = P[4 * k + 2];
    }
    if (!(n3 > 0.0)) /* an affine camera: its third row is (0, 0, 0, p34) */
        n3 = fabs(P[11]);
    s = n3 > 0.0 ? 1.0 / n3 : 1.0;
    for (k = 0; k < 12; k++)
        c->q[k] = P[k] * s;
    c->P = P;
    c->sdet = poi_det3(M) < 0.0 ? -1.0 : 1.0;
}

/*
 * Two independent rows of S(x) P (x × (P X) = 0). For a finite image point these are the
 * rows v p3 - w p2 and w p1 - u p3 divided by w ‖m3‖, i.e. (v/w) q3 - q2 and q1 - (u/w) q3
 * with q = P / ‖m3‖: their residuals are then the image error times the depth, so both
 * images weigh alike whatever the scale of P or x (as the usual DLT rows of OpenCV and
 * Hartley & Zisserman for points with w = 1). For a point at (or near) infinity in the
 * image, the row of S(x) of its largest coordinate is dropped instead (sum_k x_k row_k = 0
 * makes it the dependent one). Row k, element j goes to A[(4 k + j) st]. Returns 2 for a
 * finite point, 1 for one at infinity, 0 for x = 0.
 */
static inline int ray_rows(const tri_cam *c, const double x[3], double *A, int st)
{
    const double *q = c->q;
    double u = x[0], v = x[1], w = x[2], nx = fabs(u) + fabs(v) + fabs(w), f;
    int k, drop = 2;
    if (!(nx > 0.0))
        return 0;
    if (!(fabs(w) > 1e-6 * nx))
        drop = fabs(u) >= fabs(v) ? 0 : 1;
    f = 1.0 / x[drop];
    if (drop == 2) { /* the common case: rows 0 and 1 */
        double ub = u * f, vb = v * f;
        for (k = 0; k < 4; k++) {
            A[k * st] = vb * q[8 + k] - q[4 + k];
            A[(4 + k) * st] = q[k] - ub * q[8 + k];
        }
        return 2;
    }
    for (k = 0; k < 4; k++) {
        double r0 = (v * q[8 + k] - w * q[4 + k]) * f;
        double r1 = (w * q[k] - u * q[8 + k]) * f;
        double r2 = (u * q[4 + k] - v * q[k]) * f;
        A[k * st] = drop == 0 ? r1 : r0;
        A[(4 + k) * st] = r2;
    }
    return 1;
}

/*
 * Normalise X to unit length with the sign X4 > 0, or for a point at infinity (X4 = 0 to
 * rounding) the direction in front of camera 1. Returns 0 if X is zero or not finite.
 */
static inline int normalise_sign(const tri_cam *c1, double X[4])
{
    const double *P1 = c1->P;
    double nx = poi_dot4(X, X), r, s;
    if (!(nx > 0.0) || !(nx < HUGE_VAL))
        return 0;
    r = 1.0 / sqrt(nx);
    s = X[3] * r;
    if (!(fabs(s) > 1e-15))
        s = c1->sdet * (P1[8] * X[0] + P1[9] * X[1] + P1[10] * X[2]);
    if (s < 0.0)
        r = -r;
    X[0] *= r;
    X[1] *= r;
    X[2] *= r;
    X[3] *= r;
    return 1;
}

/* The linear solution, unnormalised (see poi_nullvec_adj_4); 0 if degenerate. */
/*
 * The same least-squares null vector for points that are clearly finite, by the Schur
 * complement of N = A^T A = [N11 n; n^T n44] (N11 3×3): fewer operations than the
 * adjugate of A, and for TRI_LANES points at once in one loop without branches, which the
 * compiler turns into vector instructions (a point alone is a chain of dependent
 * operations: its latency, not the operation count, is its cost). X = (x, 1) is the
 * eigenvector of the smallest eigenvalue λ of N:
 *     (N11 - λ I) x = -n,   λ = n44 + n^T x.
 * With x0 = -N11^-1 n (the inhomogeneous solution, λ = 0) and y_k = N11^-k x0,
 *     x(λ) = x0 + λ y1 + λ² y2 + λ³ y3 + O((λ/μ)⁴)     (μ the smallest eigenvalue of N11),
 * and λ is the Rayleigh quotient of (x, 1), twice: λ1 of x0, λ2 of x1 = x0 + λ1 y1 (the
 * quotient squares the error of its vector). So X deviates from the least-squares vector by
 * O((λ/μ)⁴) = O((σ4/σ3)^8): below 1e-12 where it is used (λ1 <= 1e-3 μ), and below the
 * adjugate's O((σ4/σ3)^5). All is computed scaled by d = det N11 (x' = d x, so that no
 * division waits for d):
 *     x0' = -adj(N11) n,  λ1 = d (n^T x0' + n44 d) / (d² + |x0'|²),  x1' = x0' + λ1 y1',
 *     y(k+1)' = adj(N11) yk' / d  (y0' = x0'),
 *     λ2 = (λ1 x1'^T x0' + d n^T x1' + n44 d²) / (d² + |x1'|²),
 *     X = (x0' + λ2 y1' + λ2² y2' + λ2³ y3', d),
 * the division of λ2 replaced by its second-order expansion around 1 / (d² + |x0'|²)
 * (relative change e = O(λ/μ): an error O(e³) in λ2, O((λ/μ)⁴) in X).
 * ok[p] = 0 — the caller then takes the adjugate — when the expansion does not apply:
 * N11 ill-conditioned (a point far away: μ below 4e-10 of tr N11; μ >= 4 d / tr², as the
 * other two eigenvalues have a product <= (tr/2)²) or λ1 > 1e-3 · 4 d / tr² (the rays far
 * from meeting). X is left unnormalised (X4 = d > 0).
 */
#define TRI_LANES 8

/* schur_lanes for TRI_LANES points at once, schur_one for a single point: one template */
#define SCHUR_NAME schur_lanes
#define SCHUR_NL TRI_LANES
#include "relative_schur.h"
#define SCHUR_NAME schur_one
#define SCHUR_NL 1
#include "relative_schur.h"

/*
 * The linear solution, unnormalised (normalise_sign scales and signs it); 0 if degenerate.
 * Both image points finite: the Schur complement (schur_one: the same arithmetic as
 * schur_lanes in po_triangulate_points), else — or when that does not
 * apply — the adjugate (poi_nullvec_adj_4, src/la/small_tmpl.h), which also decides degeneracy.
 */
static int triangulate_raw(const tri_cam *c1, const tri_cam *c2, const double x1[3],
                           const double x2[3], double X[4])
{
    double A[16], XL[4][1];
    int k1 = ray_rows(c1, x1, A, 1), k2 = ray_rows(c2, x2, A + 8, 1), ok, k;
    if (!k1 || !k2)
        return 0;
    if (k1 == 2 && k2 == 2) {
        schur_one((double(*)[1])A, XL, &ok);
        if (ok) {
            for (k = 0; k < 4; k++)
                X[k] = XL[k][0];
            return 1;
        }
    }
    return poi_nullvec_adj_4(A, X);
}

static int triangulate_linear(const tri_cam *c1, const tri_cam *c2, const double x1[3],
                              const double x2[3], double X[4])
{
    return triangulate_raw(c1, c2, x1, x2, X) && normalise_sign(c1, X);
}

/*
 * TRI_LANES points at once (as triangulate_raw for each); a group with an image point at
 * infinity goes through triangulate_raw point by point. bad[p] = 1 for a degenerate point.
 */
static void triangulate_raw_lanes(const tri_cam *c1, const tri_cam *c2, const double *x1[],
                                  const double *x2[], double *X[], int bad[])
{
    double A[16], AL[16][TRI_LANES], XL[4][TRI_LANES];
    int ok[TRI_LANES], k, p, fin = 1;
    for (p = 0; p < TRI_LANES; p++) /* the rows straight into the lanes */
        fin &= ray_rows(c1, x1[p], &AL[0][p], TRI_LANES) == 2 &&
               ray_rows(c2, x2[p], &AL[8][p], TRI_LANES) == 2;
    if (!fin) {
        for (p = 0; p < TRI_LANES; p++)
            bad[p] = !triangulate_raw(c1, c2, x1[p], x2[p], X[p]);
        return;
    }
    schur_lanes(AL, XL, ok);
    for (p = 0; p < TRI_LANES; p++) {
        if (ok[p]) {
            for (k = 0; k < 4; k++)
                X[p][k] = XL[k][p];
            bad[p] = 0;
        } else {
            for (k = 0; k < 16; k++)
                A[k] = AL[k][p];
            bad[p] = !poi_nullvec_adj_4(A, X[p]);
        }
    }
}

po_status po_triangulate(const double P1[12], const double P2[12], const double x1[3],
                         const double x2[3], double X[4])
{
    double Y[4];
    tri_cam c1, c2;
    if (!P1 || !P2 || !x1 || !x2 || !X)
        return PO_EINVAL;
    if (!poi_finite(P1, 12) || !poi_finite(P2, 12) || !poi_finite(x1, 3) || !poi_finite(x2, 3))
        return PO_ENONFINITE;
    tri_cam_init(P1, &c1);
    tri_cam_init(P2, &c2);
    if (!triangulate_linear(&c1, &c2, x1, x2, Y))
        return PO_EDEGENERATE;
    memcpy(X, Y, sizeof Y);
    return PO_OK;
}

/*
 * Lindstrom's niter2 ("Triangulation made easy", CVPR 2010), written for x1^T F x2 = 0:
 * corrections Δ1, Δ2 (image coordinates) minimising |Δ1|² + |Δ2|² subject to
 * (x1 - Δ1)^T F (x2 - Δ2) = 0, by two iterations of the exact update for the bilinear
 * constraint. With n1 = S F x2, n2 = S F^T x1 (S = the first two rows of I) and
 * F̃ = S F S^T, the constraint along Δ = λ n is c - 2 b λ + a λ² = 0.
 */
/* 1 if n = S F u (S Fᵀ u when transposed, S the first two rows of I) is 0 to rounding,
 * |n| ≤ 1e-12 of the sum of the magnitudes of its products: u on its epipole */
static int gradient_vanishes(const double F[9], const double u[3], int transposed)
{
    double n[2] = {0.0, 0.0}, s = 0.0;
    int i, j;
    for (i = 0; i < 2; i++)
        for (j = 0; j < 3; j++) {
            double t = (transposed ? F[3 * j + i] : F[3 * i + j]) * u[j];
            n[i] += t;
            s += fabs(t);
        }
    return !(sqrt(n[0] * n[0] + n[1] * n[1]) > POI_TOL_VANISH * s);
}

/* both image points (finite) on their epipoles, the rare case niter2 flags as tiny */
static int on_epipoles(const double F[9], const double x1[3], const double x2[3])
{
    double u1[3], u2[3];
    u1[0] = x1[0] / x1[2], u1[1] = x1[1] / x1[2], u1[2] = 1.0;
    u2[0] = x2[0] / x2[2], u2[1] = x2[1] / x2[2], u2[2] = 1.0;
    return gradient_vanishes(F, u2, 0) && gradient_vanishes(F, u1, 1);
}

static void niter2(const double F[9], const double x1[3], const double x2[3], double y1[3],
                   double y2[3], int *tiny)
{
    double u1[3] = {x1[0] / x1[2], x1[1] / x1[2], 1.0}, u2[3] = {x2[0] / x2[2], x2[1] / x2[2], 1.0};
    double n1[2], n2[2], Ft[4] = {F[0], F[1], F[3], F[4]}, a, b, c, d, lam, d1[2], d2[2];
    n1[0] = F[0] * u2[0] + F[1] * u2[1] + F[2];
    n1[1] = F[3] * u2[0] + F[4] * u2[1] + F[5];
    n2[0] = F[0] * u1[0] + F[3] * u1[1] + F[6];
    n2[1] = F[1] * u1[0] + F[4] * u1[1] + F[7];
    c = u1[0] * n1[0] + u1[1] * n1[1] + (F[6] * u2[0] + F[7] * u2[1] + F[8]);
    a = n1[0] * (Ft[0] * n2[0] + Ft[1] * n2[1]) + n1[1] * (Ft[2] * n2[0] + Ft[3] * n2[1]);
    b = 0.5 * (n1[0] * n1[0] + n1[1] * n1[1] + n2[0] * n2[0] + n2[1] * n2[1]);
    /* both points on their epipoles: the rays are the base line, and the correction moves
     * the points along rounding noise (the linear method then meets the rays anywhere on
     * it). For |F_ij| ≤ 1 (F of unit norm) the test of both gradients can only pass when
     * b ≤ 6e-24 (‖u1‖² + ‖u2‖²): flagged here without a branch, tested by the caller. */
    *tiny = b <= 6e-24 * (poi_dot3(u1, u1) + poi_dot3(u2, u2));
    d = sqrt(fmax(b * b - a * c, 0.0));
    lam = (b + d) != 0.0 ? c / (b + d) : 0.0;
    d1[0] = lam * n1[0]; d1[1] = lam * n1[1];
    d2[0] = lam * n2[0]; d2[1] = lam * n2[1];
    /* the gradients at the corrected points */
    n1[0] -= Ft[0] * d2[0] + Ft[1] * d2[1];
    n1[1] -= Ft[2] * d2[0] + Ft[3] * d2[1];
    n2[0] -= Ft[0] * d1[0] + Ft[2] * d1[1];
    n2[1] -= Ft[1] * d1[0] + Ft[3] * d1[1];
    {
        double nn = n1[0] * n1[0] + n1[1] * n1[1] + n2[0] * n2[0] + n2[1] * n2[1];
        lam = nn > 0.0 ? lam * 2.0 * d / nn : 0.0;
    }
    y1[0] = u1[0] - lam * n1[0]; y1[1] = u1[1] - lam * n1[1]; y1[2] = 1.0;
    y2[0] = u2[0] - lam * n2[0]; y2[1] = u2[1] - lam * n2[1]; y2[2] = 1.0;
}

/* The image points corrected by niter2 (points at infinity in an image: as given); 0 when
 * both are on their epipoles, and y1 = y2 = 0 then (no point: the linear method refuses). */
static int correct_points(const double F[9], const double x1[3], const double x2[3],
                          double y1[3], double y2[3])
{
    if (fabs(x1[2]) > POI_TOL_INFINITY * poi_norm(x1, 3) &&
        fabs(x2[2]) > POI_TOL_INFINITY * poi_norm(x2, 3)) {
        int tiny;
        niter2(F, x1, x2, y1, y2, &tiny);
        if (tiny && on_epipoles(F, x1, x2)) {
            y1[0] = y1[1] = y1[2] = y2[0] = y2[1] = y2[2] = 0.0;
            return 0;
        }
    } else {
        /* a point at infinity in an image: no distance to minimise, take it as given */
        memcpy(y1, x1, 3 * sizeof(double));
        memcpy(y2, x2, 3 * sizeof(double));
    }
    return 1;
}

static int triangulate_optimal(const tri_cam *c1, const tri_cam *c2, const double F[9],
                               const double x1[3], const double x2[3], double X[4],
                               double y1[3], double y2[3])
{
    return correct_points(F, x1, x2, y1, y2) && triangulate_linear(c1, c2, y1, y2, X);
}

po_status po_triangulate_optimal(const double P1[12], const double P2[12], const double x1[3],
                                 const double x2[3], double X[4], double x1c[3],
                                 double x2c[3])
{
    double F[9], Y[4], y1[3], y2[3];
    tri_cam c1, c2;
    po_status st;
    if (!P1 || !P2 || !x1 || !x2 || !X)
        return PO_EINVAL;
    if (!poi_finite(P1, 12) || !poi_finite(P2, 12) || !poi_finite(x1, 3) || !poi_finite(x2, 3))
        return PO_ENONFINITE;
    st = po_fundamental_from_projections(P1, P2, F);
    if (st != PO_OK)
        return st;
    tri_cam_init(P1, &c1);
    tri_cam_init(P2, &c2);
    if (!triangulate_optimal(&c1, &c2, F, x1, x2, Y, y1, y2))
        return PO_EDEGENERATE;
    memcpy(X, Y, sizeof Y);
    if (x1c)
        memcpy(x1c, y1, sizeof y1);
    if (x2c)
        memcpy(x2c, y2, sizeof y2);
    return PO_OK;
}

po_status po_triangulate_points(const double P1[12], const double P2[12], size_t n,
                                const double *x1, const double *x2, int optimal, double *X,
                                size_t *ndegenerate)
{
    double F[9], y1[TRI_LANES][3], y2[TRI_LANES][3];
    tri_cam c1, c2;
    size_t i, bad = 0;
    po_status st;
    if (!P1 || !P2 || !x1 || !x2 || !X || !poi_count_ok(n))
        return PO_EINVAL;
    if (n == 0)
        return PO_ETOOFEW;
    if (!poi_finite(P1, 12) || !poi_finite(P2, 12) || !all_finite(x1, 3 * n) ||
        !all_finite(x2, 3 * n))
        return PO_ENONFINITE;
    if (optimal) {
        st = po_fundamental_from_projections(P1, P2, F);
        if (st != PO_OK)
            return st;
    }
    tri_cam_init(P1, &c1);
    tri_cam_init(P2, &c2);
    /* Two passes: the unnormalised solutions first (a degenerate row marked by NaN), then
     * the scale and sign of each: the square root and division of the normalisation are
     * then off the chain of dependent operations that a point is, and overlap each other
     * (about an eighth of the time). */
    for (i = 0; i < n; i += TRI_LANES) {
        const double *a[TRI_LANES], *b[TRI_LANES];
        double *Xp[TRI_LANES], Xd[TRI_LANES][4];
        int p, bad_p[TRI_LANES], m = n - i < TRI_LANES ? (int)(n - i) : TRI_LANES;
        for (p = 0; p < TRI_LANES; p++) {
            size_t j = i + (size_t)(p < m ? p : 0); /* a short last group repeats a point */
            a[p] = x1 + 3 * j;
            b[p] = x2 + 3 * j;
            Xp[p] = p < m ? X + 4 * j : Xd[p];
            if (optimal) {
                correct_points(F, a[p], b[p], y1[p], y2[p]); /* 0 at the epipoles: bad */
                a[p] = y1[p];
                b[p] = y2[p];
            }
        }
        triangulate_raw_lanes(&c1, &c2, a, b, Xp, bad_p);
        for (p = 0; p < m; p++)
            if (bad_p[p])
                Xp[p][0] = Xp[p][1] = Xp[p][2] = Xp[p][3] = (double)NAN;
    }
    for (i = 0; i < n; i++)
        if (!normalise_sign(&c1, X + 4 * i)) { /* NaN, 0 or overflow: degenerate */
            X[4 * i] = X[4 * i + 1] = X[4 * i + 2] = X[4 * i + 3] = 0.0;
            bad++;
        }
    if (ndegenerate)
        *ndegenerate = bad;
    return PO_OK;
}
