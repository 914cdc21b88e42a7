/*
 * Spec §5.1-5.2, calibrated half: essential matrix, five-point and linear estimation,
 * relative orientation by the spec's three steps plus cheirality, triangulation.
 * Conventions: include/porient/relative.h (E = S(T) R^T, n1^T E n2 = 0).
 */
#include <float.h>
#include <math.h>
#include <string.h>

#include "internal.h"
#include "linalg.h"
#include "porient/relative.h"
#include "porient/two_images.h"

/* ---- small helpers ------------------------------------------------------------------ */

static void transpose3(const double A[9], double At[9])
{
    int i, j;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            At[3 * j + i] = A[3 * i + j];
}

/* Scale M to Frobenius norm `norm`, sign such that the entry of largest magnitude is > 0. */
static void scale_sign(double *M, int len, double norm)
{
    double nrm = 0.0, big = 0.0;
    int i;
    for (i = 0; i < len; i++)
        nrm += M[i] * M[i];
    nrm = nrm > 0.0 && nrm < HUGE_VAL ? sqrt(nrm) : poi_norm(M, (size_t)len);
    for (i = 0; i < len; i++)
        if (fabs(M[i]) > fabs(big))
            big = M[i];
    if (big < 0.0)
        norm = -norm;
    for (i = 0; i < len; i++)
        M[i] *= norm / nrm;
}

/* Inverse of a 3×3 matrix; 0 if singular or the result is not finite. */
static int inv3(const double M[9], double Mi[9])
{
    double A[9], d = poi_det3(M);
    int i;
    if (!(fabs(d) > 0.0))
        return 0;
    poi_adj3(M, A);
    for (i = 0; i < 9; i++)
        Mi[i] = A[i] / d;
    return poi_finite(Mi, 9);
}

/* ---- spec §5.1: the essential matrix ------------------------------------------------ */

po_status po_essential_from_orientation(const double R[9], const double T[3], double E[9])
{
    double S[9], Rt[9], G[9];
    if (!R || !T || !E)
        return PO_EINVAL;
    if (!poi_finite(R, 9) || !poi_finite(T, 3))
        return PO_ENONFINITE;
    if (!(poi_norm(T, 3) > 0.0))
        return PO_EDEGENERATE;
    /* eq. (3): E = S_T R^-1 = S(T) R^T */
    po_skew(T, S);
    transpose3(R, Rt);
    poi_matmul(3, 3, 3, S, Rt, G);
    memcpy(E, G, sizeof G);
    return PO_OK;
}

po_status po_essential_from_fundamental(const double F[9], const double K1[9],
                                        const double K2[9], double E[9])
{
    double K1t[9], A[9], G[9];
    if (!F || !K1 || !K2 || !E)
        return PO_EINVAL;
    if (!poi_finite(F, 9) || !poi_finite(K1, 9) || !poi_finite(K2, 9))
        return PO_ENONFINITE;
    /* x1^T F x2 = n1^T (K1^T F K2) n2 with x = K n */
    transpose3(K1, K1t);
    poi_matmul(3, 3, 3, K1t, F, A);
    poi_matmul(3, 3, 3, A, K2, G);
    memcpy(E, G, sizeof G);
    return PO_OK;
}

po_status po_fundamental_from_essential(const double E[9], const double K1[9],
                                        const double K2[9], double F[9])
{
    double K1i[9], K2i[9], K1it[9], A[9], G[9];
    if (!E || !K1 || !K2 || !F)
        return PO_EINVAL;
    if (!poi_finite(E, 9) || !poi_finite(K1, 9) || !poi_finite(K2, 9))
        return PO_ENONFINITE;
    if (!inv3(K1, K1i) || !inv3(K2, K2i))
        return PO_EDEGENERATE;
    transpose3(K1i, K1it);
    poi_matmul(3, 3, 3, K1it, E, A);
    poi_matmul(3, 3, 3, A, K2i, G);
    if (!(poi_norm(G, 9) > 0.0) || !poi_finite(G, 9))
        return PO_EDEGENERATE;
    {
        /* unit Frobenius norm; the sign of the formula is kept (E -> F -> E round trips) */
        double nrm = poi_norm(G, 9);
        int i;
        for (i = 0; i < 9; i++)
            G[i] /= nrm;
    }
    memcpy(F, G, sizeof G);
    return PO_OK;
}

po_status po_essential_project(const double M[9], double E[9])
{
    double s[3], U[9], Vt[9], G[9];
    int i, j;
    po_status st;
    if (!M || !E)
        return PO_EINVAL;
    if (!poi_finite(M, 9))
        return PO_ENONFINITE;
    st = poi_svd(3, 3, M, s, U, Vt);
    if (st != PO_OK)
        return st;
    if (!(s[1] > 1e-12 * s[0]))
        return PO_EDEGENERATE;
    /* E = U diag(1, 1, 0) V^T: the nearest matrix with singular values (σ, σ, 0) */
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            G[3 * i + j] = U[3 * i] * Vt[j] + U[3 * i + 1] * Vt[3 + j];
    scale_sign(G, 9, sqrt(2.0));
    memcpy(E, G, sizeof G);
    return PO_OK;
}

/* ---- spec §5.2: five-point solver (Nistér 2004) --------------------------------------- */

/*
 * Null space of the five constraints (n1 (x) n2)^T e = 0 (e = vec E, row-major): Householder
 * QR of the 9×5 matrix whose columns are the constraint vectors; the last four columns of
 * the orthogonal factor span the null space (orthonormal, which keeps the polynomial system
 * well scaled). Returns 0 if the constraints have rank < 5.
 */
static int nullspace5(const double x1[15], const double x2[15], double N[4][9])
{
    double A[5][9], v[5][9], beta[5], rmax = 0.0;
    int r, i, j, k;
    for (r = 0; r < 5; r++) {
        const double *a = x1 + 3 * r, *b = x2 + 3 * r;
        /* any positive scale will do: the largest magnitude (no square root) */
        double na = fmax(fabs(a[0]), fmax(fabs(a[1]), fabs(a[2])));
        double nb = fmax(fabs(b[0]), fmax(fabs(b[1]), fabs(b[2])));
        if (!(na > 0.0) || !(nb > 0.0))
            return 0;
        for (i = 0; i < 3; i++)
            for (j = 0; j < 3; j++)
                A[r][3 * i + j] = (a[i] / na) * (b[j] / nb);
    }
    for (k = 0; k < 5; k++) {
        /* reflector H_k = I - beta v v^T mapping column k (rows k..8) onto -sign·alpha e_k */
        double alpha = 0.0, vtv;
        for (i = 0; i < 9; i++)
            v[k][i] = i < k ? 0.0 : A[k][i];
        for (i = k; i < 9; i++)
            alpha += v[k][i] * v[k][i];
        alpha = sqrt(alpha);
        if (k == 0)
            rmax = alpha;
        if (!(alpha > 1e-10 * rmax))
            return 0; /* a dependent constraint: repeated or degenerate points */
        v[k][k] += copysign(alpha, v[k][k]);
        vtv = 0.0;
        for (i = k; i < 9; i++)
            vtv += v[k][i] * v[k][i];
        beta[k] = 2.0 / vtv;
        for (r = k + 1; r < 5; r++) {
            double d = 0.0;
            for (i = k; i < 9; i++)
                d += v[k][i] * A[r][i];
            d *= beta[k];
            for (i = k; i < 9; i++)
                A[r][i] -= d * v[k][i];
        }
    }
    /* N_j = H_0 H_1 … H_4 e_(5+j) */
    for (j = 0; j < 4; j++) {
        double *q = N[j];
        for (i = 0; i < 9; i++)
            q[i] = i == 5 + j ? 1.0 : 0.0;
        for (k = 4; k >= 0; k--) {
            double d = 0.0;
            for (i = k; i < 9; i++)
                d += v[k][i] * q[i];
            d *= beta[k];
            for (i = k; i < 9; i++)
                q[i] -= d * v[k][i];
        }
    }
    return 1;
}

/*
 * Polynomials in the unknowns (x, y, z) of E = x X + y Y + z Z + W. Linear ones: 4
 * coefficients of (x, y, z, 1). Quadratic: 10 coefficients, one per pair (a <= b) of those
 * four. Cubic: 20 coefficients in Nistér's monomial order, chosen so that after Gauss-Jordan
 * elimination of the first ten columns the remaining ten are x·{z², z, 1}, y·{z², z, 1},
 * {z³, z², z, 1}:
 *   x³ y³ x²y xy² x²z x² y²z y² xyz xy | xz² xz x yz² yz y z³ z² z 1
 */
static const int NIS_EXP[20][3] = {
    {3, 0, 0}, {0, 3, 0}, {2, 1, 0}, {1, 2, 0}, {2, 0, 1}, {2, 0, 0}, {0, 2, 1},
    {0, 2, 0}, {1, 1, 1}, {1, 1, 0}, {1, 0, 2}, {1, 0, 1}, {1, 0, 0}, {0, 1, 2},
    {0, 1, 1}, {0, 1, 0}, {0, 0, 3}, {0, 0, 2}, {0, 0, 1}, {0, 0, 0}};

/*
 * Product index tables derived from NIS_EXP: PAIR[a][b] is the quadratic monomial v_a v_b
 * (pairs a <= b of (x, y, z, 1) numbered row by row), CUBIC[p][c] the cubic monomial
 * (quadratic p)·v_c in Nistér's order.
 */
static const int PAIR[4][4] = {{0, 1, 2, 3}, {1, 4, 5, 6}, {2, 5, 7, 8}, {3, 6, 8, 9}};
static const int CUBIC[10][4] = {{0, 2, 4, 5},     {2, 3, 8, 9},     {4, 8, 10, 11},
                                 {5, 9, 11, 12},   {3, 1, 6, 7},     {8, 6, 13, 14},
                                 {9, 7, 14, 15},   {10, 13, 16, 17}, {11, 14, 17, 18},
                                 {12, 15, 18, 19}};

/* q += s · a b (linear × linear) */
static void mul11(const double a[4], const double b[4], double s, double q[10])
{
    int i, j;
    for (i = 0; i < 4; i++) {
        double sa = s * a[i];
        for (j = 0; j < 4; j++)
            q[PAIR[i][j]] += sa * b[j];
    }
}

/* c += s · q a (quadratic × linear) */
static void mul21(const double q[10], const double a[4], double s, double c[20])
{
    int p, k;
    for (p = 0; p < 10; p++) {
        double sq = s * q[p];
        for (k = 0; k < 4; k++)
            c[CUBIC[p][k]] += sq * a[k];
    }
}

/* The 10×20 coefficient matrix of det E = 0 and 2 E E^T E - tr(E E^T) E = 0. */
static void constraints5(double N[4][9], double M[10][20])
{
    double e[9][4], EEt[3][3][10], tr[10], cof[3][10];
    int i, j, k, b;
    for (k = 0; k < 9; k++)
        for (b = 0; b < 4; b++)
            e[k][b] = N[b][k]; /* coefficient of x, y, z, 1 */
    memset(M, 0, sizeof(double) * 200);
    memset(EEt, 0, sizeof EEt);
    memset(tr, 0, sizeof tr);
    memset(cof, 0, sizeof cof);
    for (i = 0; i < 3; i++)
        for (j = i; j < 3; j++) {
            for (k = 0; k < 3; k++)
                mul11(e[3 * i + k], e[3 * j + k], 1.0, EEt[i][j]);
            if (j > i)
                memcpy(EEt[j][i], EEt[i][j], sizeof EEt[i][j]);
        }
    for (i = 0; i < 3; i++)
        for (k = 0; k < 10; k++)
            tr[k] += EEt[i][i][k];
    /* rows 0..8: (2 E E^T E - tr(E E^T) E)_ij */
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++) {
            double *row = M[3 * i + j];
            for (k = 0; k < 3; k++)
                mul21(EEt[i][k], e[3 * k + j], 2.0, row);
            mul21(tr, e[3 * i + j], -1.0, row);
        }
    /* row 9: det E by the cofactors of the first row */
    mul11(e[4], e[8], 1.0, cof[0]);
    mul11(e[5], e[7], -1.0, cof[0]);
    mul11(e[5], e[6], 1.0, cof[1]);
    mul11(e[3], e[8], -1.0, cof[1]);
    mul11(e[3], e[7], 1.0, cof[2]);
    mul11(e[4], e[6], -1.0, cof[2]);
    for (j = 0; j < 3; j++)
        mul21(cof[j], e[j], 1.0, M[9]);
}

/*
 * Elimination of the first ten columns, M := [I | B], by partial pivoting — but only the
 * rows 4..9 are reduced fully: forward elimination to an upper triangle, then back
 * substitution for the rows e … j that Nistér's B(z) needs (rows 0..3 are left as they are).
 */
static int gauss_jordan(double M[10][20])
{
    double big = 0.0;
    int r, c, i, k;
    for (r = 0; r < 10; r++)
        for (c = 0; c < 20; c++)
            if (fabs(M[r][c]) > big)
                big = fabs(M[r][c]);
    if (!(big > 0.0))
        return 0;
    for (c = 0; c < 10; c++) {
        int p = c;
        double piv;
        for (r = c + 1; r < 10; r++)
            if (fabs(M[r][c]) > fabs(M[p][c]))
                p = r;
        if (!(fabs(M[p][c]) > 1e-14 * big))
            return 0;
        if (p != c)
            for (k = c; k < 20; k++) {
                double tmp = M[c][k];
                M[c][k] = M[p][k];
                M[p][k] = tmp;
            }
        piv = 1.0 / M[c][c];
        for (k = c; k < 20; k++)
            M[c][k] *= piv;
        for (i = c + 1; i < 10; i++)
            if (M[i][c] != 0.0) {
                double f = M[i][c];
                for (k = c; k < 20; k++)
                    M[i][k] -= f * M[c][k];
            }
    }
    for (r = 8; r >= 4; r--) /* row 9 is reduced already */
        for (c = r + 1; c < 10; c++) {
            double f = M[r][c];
            if (f == 0.0)
                continue;
            for (k = 10; k < 20; k++)
                M[r][k] -= f * M[c][k];
            M[r][c] = 0.0;
        }
    return 1;
}

/* c = a b for polynomials in z, coefficients ascending (c has da + db + 1 entries). */
static void zmul(const double *a, int da, const double *b, int db, double *c)
{
    int i, j;
    for (i = 0; i <= da + db; i++)
        c[i] = 0.0;
    for (i = 0; i <= da; i++)
        for (j = 0; j <= db; j++)
            c[i + j] += a[i] * b[j];
}

/*
 * Rows of B(z), Nistér's 3×3 polynomial matrix: <k> = <e> - z<f>, <l> = <g> - z<h>,
 * <m> = <i> - z<j>, each a·x + b·y + c with deg a = deg b = 3 and deg c = 4, ascending.
 */
static void bz_row(const double *be, const double *bf, double px[4], double py[4],
                   double p1[5])
{
    px[0] = be[2]; px[1] = be[1] - bf[2]; px[2] = be[0] - bf[1]; px[3] = -bf[0];
    py[0] = be[5]; py[1] = be[4] - bf[5]; py[2] = be[3] - bf[4]; py[3] = -bf[3];
    p1[0] = be[9]; p1[1] = be[8] - bf[9]; p1[2] = be[7] - bf[8]; p1[3] = be[6] - bf[7];
    p1[4] = -bf[6];
}

/*
 * Real roots of a polynomial of degree <= 10 in an interval [lo, hi) by derivative
 * isolation: the roots of p^(j) separate the intervals where p^(j-1) is monotone, so
 * starting from the linear (d-1)-th derivative each level's roots are found by one
 * bracketed Newton iteration per monotone interval with a sign change. Only evaluations,
 * no division by leading coefficients (Sturm sequences lose their sign counts when a
 * remainder's leading coefficient is tiny). Roots in [-1, 1) come from p itself, those
 * outside from the reversed polynomial w^d p(1/w) on (-1, 1), so every interval is bounded
 * whatever the coefficients. Much faster than the companion matrix's eigenvalues here.
 */
#define ROOT_MAXD 10

static double peval(const double *c, int d, double x)
{
    double s = c[d];
    int i;
    for (i = d - 1; i >= 0; i--)
        s = s * x + c[i];
    return s;
}

/* p(x) and p'(x) by Horner's scheme */
static double peval_d(const double *c, int d, double x, double *dp)
{
    double s = c[d], g = 0.0;
    int i;
    for (i = d - 1; i >= 0; i--) {
        g = g * x + s;
        s = s * x + c[i];
    }
    *dp = g;
    return s;
}

/* the root of p in [a, b], f(a) and f(b) of opposite signs: Newton kept in the bracket */
static double bracket_newton(const double *p, int d, double a, double b, double fa, double fb,
                             double tol)
{
    /* start at the secant point of the bracket: much closer than its middle for the
     * monotone pieces here, so Newton rarely needs the bisection fallback */
    double x = a - fa * (b - a) / (fb - fa);
    int it;
    if (!(x > a && x < b))
        x = 0.5 * (a + b);
    for (it = 0; it < 200; it++) {
        double g, f = peval_d(p, d, x, &g), xn;
        if (f == 0.0)
            return x;
        if ((f > 0.0) == (fa > 0.0))
            a = x;
        else
            b = x;
        xn = g != 0.0 ? x - f / g : 0.5 * (a + b);
        if (!(xn > a && xn < b))
            xn = 0.5 * (a + b); /* Newton left the bracket: bisect */
        if (fabs(xn - x) <= tol * (fabs(xn) > 1e-3 ? fabs(xn) : 1e-3) ||
            !(b - a > 2.0 * DBL_EPSILON * fabs(x)))
            return xn;
        x = xn;
    }
    return x;
}

/* roots of p (ascending coefficients, degree 1 <= d <= 10) in [lo, hi), ascending */
static int roots_in(const double *p, int d, double lo, double hi, double *out)
{
    double D[ROOT_MAXD + 1][ROOT_MAXD + 1], crit[ROOT_MAXD + 2], r[ROOT_MAXD];
    int j, i, k, nc = 0;
    memcpy(D[0], p, sizeof(double) * (size_t)(d + 1));
    for (j = 1; j < d; j++) {
        double big = 0.0;
        for (i = 1; i <= d - j + 1; i++)
            D[j][i - 1] = (double)i * D[j - 1][i];
        for (i = 0; i <= d - j; i++)
            if (fabs(D[j][i]) > big)
                big = fabs(D[j][i]);
        if (big > 0.0) /* a positive scale keeps the signs and avoids overflow */
            for (i = 0; i <= d - j; i++)
                D[j][i] /= big;
    }
    /* level d-1: a linear polynomial */
    if (D[d - 1][1] != 0.0) {
        double x = -D[d - 1][0] / D[d - 1][1];
        if (x >= lo && x < hi)
            crit[nc++] = x;
    }
    for (j = d - 2; j >= 0; j--) {
        int dj = d - j, nr = 0;
        double a = lo, fa = peval(D[j], dj, lo);
        for (k = 0; k <= nc; k++) {
            double b = k < nc ? crit[k] : hi, fb = peval(D[j], dj, b);
            if (fa == 0.0) {
                if (nr == 0 || r[nr - 1] != a)
                    r[nr++] = a;
            } else if (fb != 0.0 && (fa > 0.0) != (fb > 0.0)) {
                /* Newton converges quadratically: a last step below 1e-6 leaves an error
                 * near 1e-12, enough to separate the next level's roots unless two of
                 * them are that close (a near-double root: a degenerate configuration) */
                r[nr++] = bracket_newton(D[j], dj, a, b, fa, fb, j > 0 ? 1e-6 : 1e-14);
            }
            a = b;
            fa = fb;
        }
        memcpy(crit, r, sizeof(double) * (size_t)nr);
        nc = nr;
    }
    memcpy(out, crit, sizeof(double) * (size_t)nc);
    return nc;
}

/* All real roots of the degree-10 polynomial a (ascending), sorted ascending. */
static void real_roots10(const double a[11], double *roots, int *nroots)
{
    double rev[11], r[10], w[10];
    int d = 10, i, n, nw, k = 0, dr = 10;
    while (d > 0 && a[d] == 0.0)
        d--;
    for (i = 0; i <= 10; i++)
        rev[i] = a[10 - i];
    while (dr > 0 && rev[dr] == 0.0)
        dr--;
    n = d > 0 ? roots_in(a, d, -1.0, 1.0, r) : 0;
    nw = dr > 0 ? roots_in(rev, dr, -1.0, 1.0, w) : 0;
    for (i = 0; i < n; i++)
        roots[k++] = r[i];
    /* w in (-1, 1), w != 0: z = 1/w outside [-1, 1]; w = -1 is z = -1, already found */
    for (i = nw - 1; i >= 0 && k < 10; i--)
        if (w[i] < 0.0 && w[i] > -1.0)
            roots[k++] = 1.0 / w[i];
    for (i = nw - 1; i >= 0 && k < 10; i--)
        if (w[i] > 0.0)
            roots[k++] = 1.0 / w[i];
    for (i = 1; i < k; i++) { /* insertion sort */
        double t = roots[i];
        int j;
        for (j = i; j > 0 && roots[j - 1] > t; j--)
            roots[j] = roots[j - 1];
        roots[j] = t;
    }
    *nroots = k;
}

/*
 * One Gauss-Newton step on the ten cubic constraints M0 m(x, y, z) = 0 (the coefficient
 * matrix before elimination): the elimination and the degree-10 polynomial lose a few
 * digits in ill-conditioned cases such as forward motion; the step restores them.
 */
static void refine_xyz(double M0[10][20], double *x, double *y, double *z)
{
    double pw[3][4], v[3] = {*x, *y, *z}, mono[20], dmono[20][3], r[10], J[10][3];
    double N[9] = {0}, g[3] = {0}, rmax = 0.0, scale = 0.0;
    int i, k, c, q;
    for (k = 0; k < 3; k++) {
        pw[k][0] = 1.0;
        for (i = 1; i < 4; i++)
            pw[k][i] = pw[k][i - 1] * v[k];
    }
    for (i = 0; i < 20; i++) {
        const int *e = NIS_EXP[i];
        mono[i] = pw[0][e[0]] * pw[1][e[1]] * pw[2][e[2]];
    }
    for (q = 0; q < 10; q++) {
        double rq = 0.0, sq = 0.0;
        for (i = 0; i < 20; i++) {
            rq += M0[q][i] * mono[i];
            sq += fabs(M0[q][i] * mono[i]);
        }
        r[q] = rq;
        rmax = fmax(rmax, fabs(rq));
        scale = fmax(scale, sq);
    }
    if (!(rmax > 1e-15 * scale))
        return; /* exact to a few ulps already: the common case, skip the step */
    for (i = 0; i < 20; i++) {
        const int *e = NIS_EXP[i];
        for (k = 0; k < 3; k++) {
            int ek[3] = {e[0], e[1], e[2]};
            if (ek[k] == 0) {
                dmono[i][k] = 0.0;
                continue;
            }
            ek[k]--;
            dmono[i][k] = (double)e[k] * pw[0][ek[0]] * pw[1][ek[1]] * pw[2][ek[2]];
        }
    }
    for (q = 0; q < 10; q++) {
        double j0 = 0.0, j1 = 0.0, j2 = 0.0;
        for (i = 0; i < 20; i++) {
            j0 += M0[q][i] * dmono[i][0];
            j1 += M0[q][i] * dmono[i][1];
            j2 += M0[q][i] * dmono[i][2];
        }
        J[q][0] = j0;
        J[q][1] = j1;
        J[q][2] = j2;
        for (k = 0; k < 3; k++) {
            g[k] += J[q][k] * r[q];
            for (c = 0; c < 3; c++)
                N[3 * k + c] += J[q][k] * J[q][c];
        }
    }
    {
        double Ni[9], d = poi_det3(N), dv[3];
        if (!(fabs(d) > 0.0))
            return;
        poi_adj3(N, Ni);
        for (k = 0; k < 3; k++)
            dv[k] = -(Ni[3 * k] * g[0] + Ni[3 * k + 1] * g[1] + Ni[3 * k + 2] * g[2]) / d;
        if (!poi_finite(dv, 3))
            return;
        *x += dv[0];
        *y += dv[1];
        *z += dv[2];
    }
}

po_status po_essential_5pt(const double x1[15], const double x2[15], double E[90], int *nsol)
{
    double N[4][9], M[10][20], M0[10][20], px[3][4], py[3][4], p1[3][5];
    double t7[8], t6[7], a10[11], tmp[11], roots[10], out[90];
    int r, k, nr = 0, ns = 0;
    if (!x1 || !x2 || !E || !nsol)
        return PO_EINVAL;
    if (!poi_finite(x1, 15) || !poi_finite(x2, 15))
        return PO_ENONFINITE;
    if (!nullspace5(x1, x2, N))
        return PO_EDEGENERATE;
    constraints5(N, M);
    memcpy(M0, M, sizeof M);
    if (!gauss_jordan(M))
        return PO_EDEGENERATE;
    /* rows e, f, g, h, i, j = leading x²z, x², y²z, y², xyz, xy (indices 4..9) */
    for (r = 0; r < 3; r++)
        bz_row(M[4 + 2 * r] + 10, M[5 + 2 * r] + 10, px[r], py[r], p1[r]);
    /* det B(z), degree 10, by the first row's cofactors */
    memset(a10, 0, sizeof a10);
    zmul(py[1], 3, p1[2], 4, t7);
    zmul(p1[1], 4, py[2], 3, tmp);
    for (k = 0; k < 8; k++)
        t7[k] -= tmp[k];
    zmul(px[0], 3, t7, 7, tmp);
    for (k = 0; k < 11; k++)
        a10[k] += tmp[k];
    zmul(px[1], 3, p1[2], 4, t7);
    zmul(p1[1], 4, px[2], 3, tmp);
    for (k = 0; k < 8; k++)
        t7[k] -= tmp[k];
    zmul(py[0], 3, t7, 7, tmp);
    for (k = 0; k < 11; k++)
        a10[k] -= tmp[k];
    zmul(px[1], 3, py[2], 3, t6);
    zmul(py[1], 3, px[2], 3, tmp);
    for (k = 0; k < 7; k++)
        t6[k] -= tmp[k];
    zmul(p1[0], 4, t6, 6, tmp);
    for (k = 0; k < 11; k++)
        a10[k] += tmp[k];
    real_roots10(a10, roots, &nr);
    for (k = 0; k < nr; k++) {
        double z = roots[k], B[3][3], v[3], c[3][3], best = 0.0, x, y;
        int i, b = 0;
        for (r = 0; r < 3; r++) {
            B[r][0] = peval(px[r], 3, z);
            B[r][1] = peval(py[r], 3, z);
            B[r][2] = peval(p1[r], 4, z);
        }
        /* (x, y, 1) is the null vector of B(z): the largest cross product of two rows */
        poi_cross3(B[0], B[1], c[0]);
        poi_cross3(B[0], B[2], c[1]);
        poi_cross3(B[1], B[2], c[2]);
        for (i = 0; i < 3; i++) {
            double nn = poi_dot3(c[i], c[i]);
            if (nn > best) {
                best = nn;
                b = i;
            }
        }
        memcpy(v, c[b], sizeof v);
        if (!(fabs(v[2]) > 1e-14 * sqrt(best)))
            continue; /* a solution with the W coefficient 0: outside this parametrisation */
        x = v[0] / v[2];
        y = v[1] / v[2];
        refine_xyz(M0, &x, &y, &z);
        for (i = 0; i < 9; i++)
            out[9 * ns + i] = x * N[0][i] + y * N[1][i] + z * N[2][i] + N[3][i];
        if (!poi_finite(out + 9 * ns, 9) || !(poi_norm(out + 9 * ns, 9) > 0.0))
            continue;
        scale_sign(out + 9 * ns, 9, sqrt(2.0));
        ns++;
    }
    memcpy(E, out, sizeof(double) * 9 * (size_t)ns);
    *nsol = ns;
    return PO_OK;
}

/* ---- spec §5.2: linear estimate from n >= 8 points ----------------------------------- */

po_status po_essential_8pt(size_t n, const double *x1, const double *x2, double E[9])
{
    double T1[9], T2[9], T1t[9], f[9], sv[9], A[9], G[9];
    poi_qr q;
    size_t i;
    int a, b;
    po_status st;
    if (!x1 || !x2 || !E)
        return PO_EINVAL;
    if (n < 8)
        return PO_ETOOFEW;
    if (!poi_finite(x1, 3 * n) || !poi_finite(x2, 3 * n))
        return PO_ENONFINITE;
    for (i = 0; i < n; i++)
        if (!(fabs(x1[3 * i + 2]) > 1e-12 * poi_norm(x1 + 3 * i, 3)) ||
            !(fabs(x2[3 * i + 2]) > 1e-12 * poi_norm(x2 + 3 * i, 3)))
            return PO_EDEGENERATE;
    /* Hartley conditioning of both sets: u = T n */
    st = po_conditioning2(n, x1, T1);
    if (st == PO_OK)
        st = po_conditioning2(n, x2, T2);
    if (st != PO_OK)
        return st == PO_ETOOFEW ? PO_EDEGENERATE : st;
    poi_qr_init(&q, 9);
    for (i = 0; i < n; i++) {
        double u1[3], u2[3], row[9];
        poi_matmul(3, 3, 1, T1, x1 + 3 * i, u1);
        poi_matmul(3, 3, 1, T2, x2 + 3 * i, u2);
        /* (u1 (x) u2)^T vec F' = 0, spec §5.2, each row with w1 = w2 = 1 */
        for (a = 0; a < 3; a++)
            for (b = 0; b < 3; b++)
                row[3 * a + b] = (u1[a] / u1[2]) * (u2[b] / u2[2]);
        poi_qr_add(&q, row);
    }
    st = poi_qr_nullvec(&q, f, sv, NULL);
    if (st != PO_OK)
        return st;
    if (!(sv[7] > 1e-10 * sv[0]))
        return PO_EDEGENERATE; /* rank < 8: planar scene, repeated points, … */
    /* undo the conditioning: n1^T (T1^T F' T2) n2 = u1^T F' u2 */
    transpose3(T1, T1t);
    poi_matmul(3, 3, 3, T1t, f, A);
    poi_matmul(3, 3, 3, A, T2, G);
    return po_essential_project(G, E);
}

/* ---- spec §5.2: relative orientation ------------------------------------------------- */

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
    if (!E || !x1 || !x2 || !R || !T)
        return PO_EINVAL;
    if (n == 0)
        return PO_ETOOFEW;
    if (!poi_finite(E, 9) || !poi_finite(x1, 3 * n) || !poi_finite(x2, 3 * n))
        return PO_ENONFINITE;
    /* step 1: T^T E = 0, the left singular vector of the smallest singular value */
    st = poi_svd(3, 3, E, s, U, NULL);
    if (st != PO_OK)
        return st;
    if (!(s[1] > 1e-12 * s[0]))
        return PO_EDEGENERATE;
    for (i = 0; i < 3; i++)
        t[i] = U[3 * i + 2];
    /* step 2: E^T S_T = U Λ V^T */
    po_skew(t, S);
    transpose3(E, Et);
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
 * makes it the dependent one).
 */
static int ray_rows(const tri_cam *c, const double x[3], double A[8])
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
        A[0] = vb * q[8] - q[4];
        A[1] = vb * q[9] - q[5];
        A[2] = vb * q[10] - q[6];
        A[3] = vb * q[11] - q[7];
        A[4] = q[0] - ub * q[8];
        A[5] = q[1] - ub * q[9];
        A[6] = q[2] - ub * q[10];
        A[7] = q[3] - ub * q[11];
        return 1;
    }
    for (k = 0; k < 4; k++) {
        double r0 = (v * q[8 + k] - w * q[4 + k]) * f;
        double r1 = (w * q[k] - u * q[8 + k]) * f;
        double r2 = (u * q[4 + k] - v * q[k]) * f;
        A[k] = drop == 0 ? r1 : r0;
        A[4 + k] = r2;
    }
    return 1;
}

/* Adjugate of a 4×4 matrix (row-major): adj(A) A = det(A) I. */
static void adj4(const double *m, double *a)
{
    /* 2×2 minors of rows 0,1 (s) and rows 2,3 (c) */
    double s0 = m[0] * m[5] - m[4] * m[1], s1 = m[0] * m[6] - m[4] * m[2];
    double s2 = m[0] * m[7] - m[4] * m[3], s3 = m[1] * m[6] - m[5] * m[2];
    double s4 = m[1] * m[7] - m[5] * m[3], s5 = m[2] * m[7] - m[6] * m[3];
    double c5 = m[10] * m[15] - m[14] * m[11], c4 = m[9] * m[15] - m[13] * m[11];
    double c3 = m[9] * m[14] - m[13] * m[10], c2 = m[8] * m[15] - m[12] * m[11];
    double c1 = m[8] * m[14] - m[12] * m[10], c0 = m[8] * m[13] - m[12] * m[9];
    a[0] = m[5] * c5 - m[6] * c4 + m[7] * c3;
    a[1] = -m[1] * c5 + m[2] * c4 - m[3] * c3;
    a[2] = m[13] * s5 - m[14] * s4 + m[15] * s3;
    a[3] = -m[9] * s5 + m[10] * s4 - m[11] * s3;
    a[4] = -m[4] * c5 + m[6] * c2 - m[7] * c1;
    a[5] = m[0] * c5 - m[2] * c2 + m[3] * c1;
    a[6] = -m[12] * s5 + m[14] * s2 - m[15] * s1;
    a[7] = m[8] * s5 - m[10] * s2 + m[11] * s1;
    a[8] = m[4] * c4 - m[5] * c2 + m[7] * c0;
    a[9] = -m[0] * c4 + m[1] * c2 - m[3] * c0;
    a[10] = m[12] * s4 - m[13] * s2 + m[15] * s0;
    a[11] = -m[8] * s4 + m[9] * s2 - m[11] * s0;
    a[12] = -m[4] * c3 + m[5] * c1 - m[6] * c0;
    a[13] = m[0] * c3 - m[1] * c1 + m[2] * c0;
    a[14] = -m[12] * s3 + m[13] * s1 - m[14] * s0;
    a[15] = m[8] * s3 - m[9] * s1 + m[10] * s0;
}

/* y = J^T x and y = J x for a 4×4 J (unrolled: these run once per point and step) */
static void mul4t(const double J[16], const double x[4], double y[4])
{
    y[0] = J[0] * x[0] + J[4] * x[1] + J[8] * x[2] + J[12] * x[3];
    y[1] = J[1] * x[0] + J[5] * x[1] + J[9] * x[2] + J[13] * x[3];
    y[2] = J[2] * x[0] + J[6] * x[1] + J[10] * x[2] + J[14] * x[3];
    y[3] = J[3] * x[0] + J[7] * x[1] + J[11] * x[2] + J[15] * x[3];
}

static void mul4s(const double J[16], const double x[4], double s, double y[4])
{
    y[0] = (J[0] * x[0] + J[1] * x[1] + J[2] * x[2] + J[3] * x[3]) * s;
    y[1] = (J[4] * x[0] + J[5] * x[1] + J[6] * x[2] + J[7] * x[3]) * s;
    y[2] = (J[8] * x[0] + J[9] * x[1] + J[10] * x[2] + J[11] * x[3]) * s;
    y[3] = (J[12] * x[0] + J[13] * x[1] + J[14] * x[2] + J[15] * x[3]) * s;
}

/*
 * Least-squares null vector of the 4×4 system A X = 0. adj(A) = Σ_j (Π_k σ_k / σ_j) v_j u_j^T
 * is dominated by the smallest right singular vector v_4: its largest column has an error
 * O(σ4/σ3); two steps of inverse iteration X := A^-1 A^-T X = adj(A) adj(A)^T X (up to
 * scale) reduce it to O((σ4/σ3)^5): the least-squares vector for any realistic noise.
 * The scale 1/‖column‖² is applied after the first product (not to the start) so that
 * its division runs beside it. X is left unnormalised (the caller scales and signs it).
 * Returns 0 if rank A < 3 (adj(A) vanishes: the rays do not fix a point).
 */
static int nullvec4(const double A[16], double X[4])
{
    double J[16], y[4], z[4], col[4], best, amax, inv;
    int b = 0, c;
    amax = fmax(fmax(poi_dot4(A, A), poi_dot4(A + 4, A + 4)),
                fmax(poi_dot4(A + 8, A + 8), poi_dot4(A + 12, A + 12)));
    adj4(A, J);
    for (c = 0; c < 4; c++)
        col[c] = J[c] * J[c] + J[4 + c] * J[4 + c] + J[8 + c] * J[8 + c] + J[12 + c] * J[12 + c];
    best = col[0];
    for (c = 1; c < 4; c++)
        if (col[c] > best) {
            best = col[c];
            b = c;
        }
    /* |cofactor| ≤ product of three row norms ≤ amax^(3/2): rank < 3 below rounding */
    if (!(best > 1e-26 * amax * amax * amax))
        return 0;
    inv = 1.0 / best; /* each step scaled by 1/‖col‖²: the iterates stay O(‖adj‖) */
    z[0] = J[b];
    z[1] = J[4 + b];
    z[2] = J[8 + b];
    z[3] = J[12 + b];
    mul4t(J, z, y);      /* step 1: y = adj(A)^T X */
    mul4s(J, y, inv, z); /*         X = adj(A) y */
    mul4t(J, z, y);      /* step 2 */
    mul4s(J, y, inv, X);
    return 1;
}

/*
 * Normalise X to unit length with the sign X4 > 0, or for a point at infinity (X4 = 0 to
 * rounding) the direction in front of camera 1. Returns 0 if X is zero or not finite.
 */
static int normalise_sign(const tri_cam *c1, double X[4])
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

static int triangulate_linear(const tri_cam *c1, const tri_cam *c2, const double x1[3],
                              const double x2[3], double X[4])
{
    double A[16];
    if (!ray_rows(c1, x1, A) || !ray_rows(c2, x2, A + 8) || !nullvec4(A, X))
        return 0;
    return normalise_sign(c1, X);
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
static void niter2(const double F[9], const double x1[3], const double x2[3], double y1[3],
                   double y2[3])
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

static int triangulate_optimal(const tri_cam *c1, const tri_cam *c2, const double F[9],
                               const double x1[3], const double x2[3], double X[4],
                               double y1[3], double y2[3])
{
    if (fabs(x1[2]) > 1e-12 * poi_norm(x1, 3) && fabs(x2[2]) > 1e-12 * poi_norm(x2, 3)) {
        niter2(F, x1, x2, y1, y2);
    } else {
        /* a point at infinity in an image: no distance to minimise, take it as given */
        memcpy(y1, x1, 3 * sizeof(double));
        memcpy(y2, x2, 3 * sizeof(double));
    }
    return triangulate_linear(c1, c2, y1, y2, X);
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
    double F[9], y1[3], y2[3];
    tri_cam c1, c2;
    size_t i, bad = 0;
    po_status st;
    if (!P1 || !P2 || !x1 || !x2 || !X)
        return PO_EINVAL;
    if (n == 0)
        return PO_ETOOFEW;
    if (!poi_finite(P1, 12) || !poi_finite(P2, 12) || !poi_finite(x1, 3 * n) ||
        !poi_finite(x2, 3 * n))
        return PO_ENONFINITE;
    if (optimal) {
        st = po_fundamental_from_projections(P1, P2, F);
        if (st != PO_OK)
            return st;
    }
    tri_cam_init(P1, &c1);
    tri_cam_init(P2, &c2);
    for (i = 0; i < n; i++) {
        int ok = optimal ? triangulate_optimal(&c1, &c2, F, x1 + 3 * i, x2 + 3 * i, X + 4 * i, y1,
                                               y2)
                         : triangulate_linear(&c1, &c2, x1 + 3 * i, x2 + 3 * i, X + 4 * i);
        if (!ok) {
            X[4 * i] = X[4 * i + 1] = X[4 * i + 2] = X[4 * i + 3] = 0.0;
            bad++;
        }
    }
    if (ndegenerate)
        *ndegenerate = bad;
    return PO_OK;
}
