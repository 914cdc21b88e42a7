/*
 * Two images, EN §5.2: the fundamental matrix from seven correspondences (the two-dimensional
 * null space of the 7 × 9 system and the cubic det(α F1 + (1 − α) F2) = 0), with its
 * orientation test; x1ᵀ F x2 = 0 as DE (17), EN (3). One algorithm.
 */
#include <math.h>
#include <string.h>

#include "conditioning.h"
#include "internal.h"
#include "linalg.h"
#include "two_images_internal.h"
#include "porient/two_images.h"

/* ---- the 7-point algorithm ---------------------------------------------------------- */

/* the row (x1 ⊗ x2)ᵀ of x1ᵀ F x2 = 0 for vec F (row-major F), x1 = (u[0], u[1], 1),
 * x2 = (u[2], u[3], 1), EN §5.2, without its last entry 1·1 */
static void f7_row(const double u[4], double r[8])
{
    r[0] = u[0] * u[2];
    r[1] = u[0] * u[3];
    r[2] = u[0];
    r[3] = u[1] * u[2];
    r[4] = u[1] * u[3];
    r[5] = u[1];
    r[6] = u[2];
    r[7] = u[3];
}

/* complete unrolling of the fixed-length loops of the 7-point elimination (GCC and Clang;
 * -O2 alone keeps them as loops: measured 230 → 180 ns a null space) */
#if defined(__GNUC__) && !defined(__INTEL_COMPILER)
#define F7_UNROLL _Pragma("GCC unroll 8")
#else
#define F7_UNROLL
#endif

/* Column k of D is spent (below 1e-10 in every row from k on): the largest entry of the
 * columns after it is swapped into column k (with r0 and the unknowns' order col). Returns
 * its magnitude, its row in *pi. */
static double f7_column_pivot(double D[6][8], double r0[8], int col[8], int k, int *pi)
{
    double amax = 0.0, a;
    int i, j, pj = k, t;
    for (j = k + 1; j < 8; j++)
        for (i = k; i < 6; i++)
            if (fabs(D[i][j]) > amax) {
                amax = fabs(D[i][j]);
                *pi = i;
                pj = j;
            }
    t = col[k];
    col[k] = col[pj];
    col[pj] = t;
    for (i = 0; i < 6; i++) {
        a = D[i][k];
        D[i][k] = D[i][pj];
        D[i][pj] = a;
    }
    a = r0[k];
    r0[k] = r0[pj];
    r0[pj] = a;
    return amax;
}

/* Step k of the elimination of f7_null2, called with constant k: inlined, its loops have
 * fixed lengths and unroll, and the update touches only the columns after k. 0 when the
 * pivot falls below 1e-10.
 *
 * With `threshold`, threshold pivoting (as sparse LU codes do): row k stays the pivot row
 * unless its entry is below 1e-3 of the column's largest (measured on conditioned samples
 * of bench_robust's scene: 2.6% of the samples swap at all). The multipliers stay below
 * 10³; the null vectors' residuals were ≤ 1e-13 relative in 99.5% of 20000 samples, at
 * most 7e-12 (partial pivoting: at most 3e-12). The swap decided by data, and the pivot
 * row known only after the search, made partial pivoting two fifths of the solver's time:
 * the sampling loop, whose hypotheses are judged at the pixel level, takes this. */
static inline int f7_eliminate(double D[6][8], double r0[8], int col[8], double dinv[6],
                               int k, int threshold)
{
    double amax = 0.0, inv;
    int i, j, pi = k;
    if (threshold) {
        F7_UNROLL
        for (i = k + 1; i < 6; i++) {
            double a = fabs(D[i][k]);
            amax = a > amax ? a : amax;
        }
        if (fabs(D[k][k]) >= 1e-3 * amax && fabs(D[k][k]) > 1e-10)
            amax = 0.0; /* no swap: the pivot is row k */
        else
            threshold = 0; /* rare: partial pivoting for this step */
    }
    if (!threshold) {
        amax = 0.0;
        F7_UNROLL
        for (i = k; i < 6; i++) { /* branch-free: the winner is data-dependent */
            double a = fabs(D[i][k]);
            int better = a > amax;
            pi = better ? i : pi;
            amax = better ? a : amax;
        }
        if (!(amax > 1e-10) && !(f7_column_pivot(D, r0, col, k, &pi) > 1e-10))
            return 0;
    }
    F7_UNROLL
    for (j = k; j < 8; j++) { /* rows k and pi swapped (a no-op when equal: no branch) */
        double a = D[pi][j];
        D[pi][j] = D[k][j];
        D[k][j] = a;
    }
    inv = 1.0 / D[k][k];
    dinv[k] = inv;
    F7_UNROLL
    for (i = k + 1; i < 6; i++) {
        double m = D[i][k] * inv;
        F7_UNROLL
        for (j = k + 1; j < 8; j++)
            D[i][j] -= m * D[k][j];
    }
    return 1;
}

/*
 * An orthonormal basis f1, f2 of the null space of the 7×9 system of the rows (x1 ⊗ x2)ᵀ:
 * Gaussian elimination with partial pivoting. The last column is all ones, so any row is a
 * pivot of it: row 0 is taken and subtracted from the others (no multiplier), leaving a 6×8
 * system D. Its columns 0…5 are pivoted by rows, multiplied by the pivot's reciprocal (one
 * division a step); a column swap only when a whole column is spent. The back substitution
 * runs for both free unknowns (columns 6, 7) at once, then f8 from row 0. 0 when a pivot
 * falls below 1e-10 of the first pivot, the 1 of the ones column (rank < 7: repeated points,
 * a planar scene…; the points are conditioned, so the scale is one).
 */
static int f7_null2(const double *const u[7], int threshold, double f1[9], double f2[9])
{
    double D[6][8], r0[8], dinv[6], y[9], z[9], qy = 1.0, qz, c;
    int col[8], i, j, k;
    f7_row(u[0], r0);
    F7_UNROLL
    for (i = 0; i < 6; i++) {
        double r[8];
        f7_row(u[i + 1], r);
        F7_UNROLL
        for (j = 0; j < 8; j++)
            D[i][j] = r[j] - r0[j];
    }
    F7_UNROLL
    for (j = 0; j < 8; j++)
        col[j] = j;
    if (!f7_eliminate(D, r0, col, dinv, 0, threshold) ||
        !f7_eliminate(D, r0, col, dinv, 1, threshold) ||
        !f7_eliminate(D, r0, col, dinv, 2, threshold) ||
        !f7_eliminate(D, r0, col, dinv, 3, threshold) ||
        !f7_eliminate(D, r0, col, dinv, 4, threshold) ||
        !f7_eliminate(D, r0, col, dinv, 5, threshold))
        return 0;
    /* both null vectors at once: y6 = 1, y7 = 0 and y6 = 0, y7 = 1 */
    y[6] = z[7] = 1.0;
    y[7] = z[6] = 0.0;
    F7_UNROLL
    for (k = 5; k >= 0; k--) {
        const double *a = D[k];
        double sy = a[6], sz = a[7];
        F7_UNROLL
        for (j = k + 1; j < 6; j++) {
            sy += a[j] * y[j];
            sz += a[j] * z[j];
        }
        y[k] = -sy * dinv[k];
        z[k] = -sz * dinv[k];
        qy += y[k] * y[k];
    }
    y[8] = z[8] = 0.0; /* row 0: r0 · f[0…7] + f8 = 0 */
    F7_UNROLL
    for (j = 0; j < 8; j++) {
        y[8] -= r0[j] * y[j];
        z[8] -= r0[j] * z[j];
    }
    /* orthonormal: Gram–Schmidt of z against y. The free unknowns' basis can be far from
     * orthogonal, and det(F1 + s F2) of two nearly parallel F1, F2 cancels (measured: det F
     * up to 1e-12 instead of 1e-16) */
    qy = 1.0 / sqrt(qy + y[8] * y[8]);
    c = 0.0;
    F7_UNROLL
    for (j = 0; j < 9; j++) {
        y[j] *= qy;
        c += y[j] * z[j];
    }
    qz = 0.0;
    F7_UNROLL
    for (j = 0; j < 9; j++) {
        z[j] -= c * y[j];
        qz += z[j] * z[j];
    }
    qz = 1.0 / sqrt(qz);
    F7_UNROLL
    for (j = 0; j < 8; j++) {
        f1[col[j]] = y[j];
        f2[col[j]] = z[j] * qz;
    }
    f1[8] = y[8];
    f2[8] = z[8] * qz;
    return 1;
}

/* one Newton step on c0 s³ + c1 s² + c2 s + c3 (kept only if it lowers the residual) */
static double f7_newton(const double c[4], double x)
{
    double p = ((c[0] * x + c[1]) * x + c[2]) * x + c[3];
    double dp = (3.0 * c[0] * x + 2.0 * c[1]) * x + c[2], xn, pn;
    if (!(dp != 0.0))
        return x;
    xn = x - p / dp;
    pn = ((c[0] * xn + c[1]) * xn + c[2]) * xn + c[3];
    return fabs(pn) < fabs(p) ? xn : x;
}

/*
 * Real roots of c0 s³ + c1 s² + c2 s + c3 in ascending order: the closed form (Cardano or
 * the trigonometric form) with one Newton step instead of a polishing loop (the 7-point
 * roots need no more: measured residuals at rounding level).
 * Returns 0…3 roots; a vanishing c0 (relative 1e-14) leaves the quadratic.
 */
static int f7_cubic_roots(const double c[4], double r[3])
{
    double cmax = fmax(fmax(fabs(c[0]), fabs(c[1])), fmax(fabs(c[2]), fabs(c[3])));
    double B, C, D, sh, p, q, disc, t;
    int i, k, n;
    if (!(cmax > 0.0) || !isfinite(cmax))
        return 0;
    if (fabs(c[0]) < 1e-14 * cmax) { /* b s² + c s + d */
        double a2 = c[1], b2 = c[2], c2 = c[3], dq, qq;
        if (fabs(a2) < 1e-14 * cmax) {
            if (b2 == 0.0)
                return 0;
            r[0] = -c2 / b2;
            return 1;
        }
        dq = b2 * b2 - 4.0 * a2 * c2;
        if (dq < 0.0)
            return 0;
        qq = -0.5 * (b2 + copysign(sqrt(dq), b2));
        if (qq == 0.0) {
            r[0] = 0.0;
            return 1;
        }
        r[0] = qq / a2;
        r[1] = c2 / qq;
        n = 2;
    } else {
        B = c[1] / c[0];
        C = c[2] / c[0];
        D = c[3] / c[0];
        sh = B / 3.0;
        p = C - B * sh;
        q = 2.0 * sh * sh * sh - sh * C + D;
        disc = 0.25 * q * q + p * p * p / 27.0;
        if (disc >= 0.0) {
            double sq = sqrt(disc), w = cbrt(-0.5 * q + (q <= 0.0 ? sq : -sq));
            r[0] = (w != 0.0 ? w - p / (3.0 * w) : 0.0) - sh;
            n = 1;
        } else { /* three real roots: t = 2ρ cos((φ − 2πk)/3) by one cosine and a sine */
            double rho = sqrt(-p / 3.0), phi, cs, sn;
            phi = acos(fmax(-1.0, fmin(1.0, -q / (2.0 * rho * rho * rho))));
            cs = cos(phi / 3.0);
            sn = sqrt(fmax(0.0, 1.0 - cs * cs));
            r[0] = 2.0 * rho * cs - sh;
            r[1] = rho * (-cs + 1.7320508075688772 * sn) - sh;
            r[2] = rho * (-cs - 1.7320508075688772 * sn) - sh;
            n = 3;
        }
        for (k = 0; k < n; k++)
            r[k] = f7_newton(c, r[k]);
    }
    for (k = n - 1; k > 0; k--) /* ascending: a bubble sort of at most three */
        for (i = 0; i < k; i++)
            if (r[i] > r[i + 1]) {
                t = r[i];
                r[i] = r[i + 1];
                r[i + 1] = t;
            }
    return n;
}

/*
 * The oriented epipolar constraint (Chum, Werner & Matas 2004) of the sample, x1ᵀ F x2 = 0:
 * with the epipole e1 of image 1 (Fᵀ e1 = 0), e1 × x1 and the epipolar line F x2 of a
 * correspondence seen in front of both cameras are equal up to a scale of one sign for all
 * of them. The seven points satisfy x1ᵀ F x2 = 0 exactly, so the two lines are parallel and
 * the sign is well defined (also in conditioned coordinates).
 */
static int f7_oriented(const double F[9], const double *const u[7])
{
    double c0[3], c1[3], c2[3], e[3], a[3], M[9], q0, q1, q2, dmin = 0.0, dmax = 0.0;
    int k;
    for (k = 0; k < 3; k++) {
        c0[k] = F[3 * k];
        c1[k] = F[3 * k + 1];
        c2[k] = F[3 * k + 2];
    }
    /* e1: the largest of the three cross products of the columns of F */
    poi_cross3(c0, c1, e);
    poi_cross3(c0, c2, a);
    q0 = poi_dot3(e, e);
    q1 = poi_dot3(a, a);
    if (q1 > q0) {
        memcpy(e, a, sizeof a);
        q0 = q1;
    }
    poi_cross3(c1, c2, a);
    q2 = poi_dot3(a, a);
    if (q2 > q0)
        memcpy(e, a, sizeof a);
    /* (e × x1) · (F x2) = x1ᵀ M x2 with M = −[e]× F, x1 = (p0, p1, 1), x2 = (p2, p3, 1); the
     * seven signs without a branch (an early exit on the first disagreeing sign mispredicts
     * for nearly every root of a contaminated sample: 50 ns a sample more, 8% of a run at
     * 60% outliers, measured) */
    for (k = 0; k < 3; k++) {
        M[k] = e[2] * F[3 + k] - e[1] * F[6 + k];
        M[3 + k] = e[0] * F[6 + k] - e[2] * F[k];
        M[6 + k] = e[1] * F[k] - e[0] * F[3 + k];
    }
    F7_UNROLL
    for (k = 0; k < 7; k++) {
        const double *p = u[k];
        double d = (M[0] * p[2] + M[1] * p[3] + M[2]) * p[0] +
                   (M[3] * p[2] + M[4] * p[3] + M[5]) * p[1] + (M[6] * p[2] + M[7] * p[3] + M[8]);
        dmin = d < dmin ? d : dmin;
        dmax = d > dmax ? d : dmax;
    }
    return !(dmin < 0.0 && dmax > 0.0); /* zeros (a point at the epipole) decide nothing */
}

int poi_fundamental_7pt_core(const double *const u[7], int flags, double Fc[27])
{
    double f1[9], f2[9], adj1[9], adj2[9], c[4], s[3], t1 = 0.0, t2 = 0.0, cmax;
    int i, j, k, nr, ns = 0;
    if (!f7_null2(u, (flags & POI_F7_THRESHOLD) != 0, f1, f2))
        return 0;
    /* det(F1 + s F2) = det F1 + s tr(adj(F1) F2) + s² tr(adj(F2) F1) + s³ det F2 */
    poi_adj3(f1, adj1);
    poi_adj3(f2, adj2);
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++) {
            t1 += adj1[3 * i + j] * f2[3 * j + i];
            t2 += adj2[3 * i + j] * f1[3 * j + i];
        }
    c[0] = poi_det3(f2);
    c[1] = t2;
    c[2] = t1;
    c[3] = poi_det3(f1);
    if (!isfinite(c[0] + c[1] + c[2] + c[3])) /* NaN input passes the pivot tests */
        return 0;
    nr = f7_cubic_roots(c, s);
    /* the degree drops when det F2 ≈ 0: s = ∞, F = F2 is a solution */
    cmax = fmax(fmax(fabs(c[0]), fabs(c[1])), fmax(fabs(c[2]), fabs(c[3])));
    if (nr < 3 && fabs(c[0]) < 1e-14 * cmax)
        s[nr++] = HUGE_VAL;
    for (k = 0; k < nr; k++) {
        double *F = Fc + 9 * ns, a = 1.0, b = s[k];
        if (fabs(b) > 1.0) { /* F1 + s F2, scaled by 1/s */
            a = isfinite(b) ? 1.0 / b : 0.0;
            b = 1.0;
        }
        for (i = 0; i < 9; i++)
            F[i] = a * f1[i] + b * f2[i];
        if ((flags & POI_F7_ORIENTED) && !f7_oriented(F, u))
            continue;
        ns++;
    }
    return ns;
}

po_status po_fundamental_7pt(const double x1[21], const double x2[21], double F[27], int *nsol)
{
    double uc[7][4], Fc[27], out[27];
    const double *u[7];
    poi_cond2 c1, c2;
    int k, nr, ns = 0;
    po_status st;
    if (!x1 || !x2 || !F || !nsol)
        return PO_EINVAL;
    if ((st = poi_fundamental_condition(7, x1, x2, &c1, &c2)) != PO_OK)
        return st;
    for (k = 0; k < 7; k++) { /* conditioned over these seven points (Hartley) */
        double a[3], b[3];
        poi_cond2_apply(&c1, x1 + 3 * k, a);
        poi_cond2_apply(&c2, x2 + 3 * k, b);
        uc[k][0] = a[0];
        uc[k][1] = a[1];
        uc[k][2] = b[0];
        uc[k][3] = b[1];
        u[k] = uc[k];
    }
    nr = poi_fundamental_7pt_core(u, 0, Fc);
    for (k = 0; k < nr; k++) {
        poi_uncondition_F(&c1, &c2, Fc + 9 * k, out + 9 * ns);
        if (poi_normalize_signed(out + 9 * ns, 9))
            ns++;
    }
    if (ns == 0)
        return PO_EDEGENERATE;
    memcpy(F, out, sizeof(double) * 9 * (size_t)ns);
    *nsol = ns;
    return PO_OK;
}
