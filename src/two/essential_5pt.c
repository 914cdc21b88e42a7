/*
 * Two images, EN §5.2: the five-point solver of the essential matrix (Nistér 2004): the
 * four-dimensional null space, the ten cubic constraints, the degree-10 polynomial and its
 * real roots by Sturm sequences, with Newton polishing. One algorithm.
 * Conventions in include/porient/relative.h (E = S(T) Rᵀ, n1ᵀ E n2 = 0).
 */
#include <float.h>
#include <math.h>
#include <string.h>

#include "internal.h"
#include "linalg.h"
#include "two_images_internal.h"
#include "porient/relative.h"

/* the largest magnitude of c[0 .. n-1] */
static double max_abs(const double *c, int n)
{
    double m = 0.0;
    int i;
    for (i = 0; i < n; i++)
        m = fabs(c[i]) > m ? fabs(c[i]) : m;
    return m;
}

/* ---- EN §5.2: five-point solver (Nistér 2004) --------------------------------------- */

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
        double na = max_abs(a, 3), nb = max_abs(b, 3); /* not fmax: a call at -O2 */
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
    /* rows 0..8: (2 E E^T E - tr(E E^T) E)_ij = 2 ((E E^T - tr/2 I) E)_ij: the trace
     * folded into the diagonal saves a quarter of the products */
    for (i = 0; i < 3; i++)
        for (k = 0; k < 10; k++)
            EEt[i][i][k] -= 0.5 * tr[k];
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++) {
            double *row = M[3 * i + j];
            for (k = 0; k < 3; k++)
                mul21(EEt[i][k], e[3 * k + j], 2.0, row);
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

/*
 * p(x) by Horner's scheme split into the even and the odd coefficients (in x²): two
 * independent chains of half the length. The evaluations are the critical path of the
 * root finder (each Newton step waits for one), so their latency is what counts.
 */
static double peval(const double *c, int d, double x)
{
    double x2 = x * x, e = 0.0, o = 0.0;
    int i;
    for (i = d & ~1; i >= 0; i -= 2)
        e = e * x2 + c[i];
    for (i = (d - 1) | 1; i >= 1; i -= 2)
        o = o * x2 + c[i];
    return e + x * o;
}

/* p(x) and p'(x), each split as peval: four independent chains */
static double peval_d(const double *c, int d, double x, double *dp)
{
    double x2 = x * x, e = 0.0, o = 0.0, ge = 0.0, go = 0.0;
    int i;
    for (i = d & ~1; i >= 0; i -= 2)
        e = e * x2 + c[i];
    for (i = (d - 1) | 1; i >= 1; i -= 2)
        o = o * x2 + c[i];
    /* p' = sum_i i c_i x^(i-1): its even powers come from the odd i, and conversely */
    for (i = (d - 1) | 1; i >= 1; i -= 2)
        ge = ge * x2 + (double)i * c[i];
    for (i = d & ~1; i >= 2; i -= 2)
        go = go * x2 + (double)i * c[i];
    *dp = ge + x * go;
    return e + x * o;
}

/* sum |c_i| x^i for x >= 0: the scale of the rounding error of peval at ±x */
static double peval_abs(const double *c, int d, double x)
{
    double s = fabs(c[d]);
    int i;
    for (i = d - 1; i >= 0; i--)
        s = s * x + fabs(c[i]);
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
        /* f at the level of its rounding error (a bound on it: eps d sum |c_i| |x|^i):
         * the root to working precision; further steps would only follow the noise */
        if (fabs(f) <= 2.0 * DBL_EPSILON * (double)d * peval_abs(p, d, fabs(x)))
            return g != 0.0 && fabs(f / g) < b - a ? x - f / g : x;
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

/*
 * Sturm sequence of p (degree d): S0 = p, S1 = p', S(k+1) = -rem(S(k-1), S(k)) / c(k+1)
 * with c > 0 (a scale, which keeps the signs), stored as the recurrence
 *     S(k-1)(x) = (al[k] x + be[k]) S(k)(x) - c[k+1] S(k+1)(x),
 * so that the number of sign changes V(x) of the sequence costs 4 flops per member
 * (Nistér 2004 counts the roots this way). Returns 0 when the sequence is not the
 * generic one — a remainder whose degree drops by more than one or that vanishes to
 * rounding (near-multiple roots): the caller then uses the derivative cascade.
 */
typedef struct sturm_seq {
    int d;
    double al[ROOT_MAXD + 1], be[ROOT_MAXD + 1], c[ROOT_MAXD + 2];
    double last0, last1[2]; /* S(d) (a constant) and S(d-1) (linear, ascending) */
    double lead[ROOT_MAXD + 1]; /* the leading coefficient of each S(k) */
} sturm_seq;

static int sturm_build(const double *p, int d, sturm_seq *S)
{
    double prev[ROOT_MAXD + 1], cur[ROOT_MAXD + 1], rem[ROOT_MAXD + 1], m;
    int i, k, n;
    m = max_abs(p, d + 1);
    for (i = 0; i <= d; i++)
        prev[i] = p[i] / m;
    for (i = 1; i <= d; i++)
        cur[i - 1] = (double)i * p[i];
    m = max_abs(cur, d);
    for (i = 0; i < d; i++)
        cur[i] /= m;
    S->d = d;
    S->lead[0] = prev[d];
    S->lead[1] = cur[d - 1];
    /* k: S(k) = cur has degree n = d - k; divide S(k-1) = prev (degree n + 1) by it */
    for (k = 1; k < d; k++) {
        double al, be, mr;
        n = d - k;
        al = prev[n + 1] / cur[n];
        be = (prev[n] - al * cur[n - 1]) / cur[n];
        for (i = 0; i < n; i++)
            rem[i] = prev[i] - be * cur[i] - (i > 0 ? al * cur[i - 1] : 0.0);
        mr = max_abs(rem, n);
        /* the remainder must be of degree n - 1 and well above the rounding of prev */
        if (!(mr > 1e-13) || !(fabs(rem[n - 1]) > 1e-9 * mr) || !(fabs(al) < 1e12))
            return 0;
        S->al[k] = al;
        S->be[k] = be;
        S->c[k + 1] = mr;
        memcpy(prev, cur, sizeof(double) * (size_t)(n + 1));
        for (i = 0; i < n; i++)
            cur[i] = -rem[i] / mr;
        S->lead[k + 1] = cur[n - 1];
    }
    /* now prev = S(d-1) (linear) and cur = S(d) (constant) */
    S->last1[0] = prev[0];
    S->last1[1] = prev[1];
    S->last0 = cur[0];
    return 1;
}

/* number of sign changes of S(0)(x) ... S(d)(x), zeros skipped */
static int sturm_changes(const sturm_seq *S, double x)
{
    double s2 = S->last0, s1 = S->last1[1] * x + S->last1[0];
    int k, v = 0, sg = s2 > 0.0 ? 1 : -1;
    if (s1 != 0.0) {
        v += (s1 > 0.0 ? 1 : -1) != sg;
        sg = s1 > 0.0 ? 1 : -1;
    }
    for (k = S->d - 1; k >= 1; k--) {
        double s0 = (S->al[k] * x + S->be[k]) * s1 - S->c[k + 1] * s2;
        if (s0 != 0.0) {
            int t = s0 > 0.0 ? 1 : -1;
            v += t != sg;
            sg = t;
        }
        s2 = s1;
        s1 = s0;
    }
    return v;
}

/*
 * All real roots of p (degree d >= 2) by the Sturm sequence: the interval (-B, B] of the
 * Cauchy bound B is bisected until each piece holds at most one root (V(a) - V(b) roots
 * in (a, b]), whose root is then found by bracket_newton on p. Returns the number of
 * roots, ascending, or -1 when this does not apply (non-generic sequence, a huge bound, a
 * cluster of roots closer than the bisection resolves, a root without a sign change) —
 * the caller falls back to the derivative cascade then.
 */
static int sturm_roots(const double *p, int d, double *out)
{
    sturm_seq S;
    double B = 0.0, lo[ROOT_MAXD + 2], hi[ROOT_MAXD + 2];
    int vlo[ROOT_MAXD + 2], vhi[ROOT_MAXD + 2], top = 0, nr = 0, i, vinf, vminf, total;
    for (i = 0; i < d; i++)
        B = fabs(p[i]) > B ? fabs(p[i]) : B;
    B = 1.0 + B / fabs(p[d]);
    if (!(B < 1e8) || !sturm_build(p, d, &S))
        return -1;
    /* V(+inf) and V(-inf) from the leading coefficients */
    vinf = vminf = 0;
    {
        int sp = S.lead[0] > 0.0 ? 1 : -1, sm = (d & 1) ? -sp : sp;
        for (i = 1; i <= d; i++) {
            int tp = S.lead[i] > 0.0 ? 1 : -1, tm = ((d - i) & 1) ? -tp : tp;
            vinf += tp != sp;
            vminf += tm != sm;
            sp = tp;
            sm = tm;
        }
    }
    total = vminf - vinf;
    if (total <= 0)
        return total == 0 ? 0 : -1;
    lo[0] = -B;
    hi[0] = B;
    vlo[0] = sturm_changes(&S, -B);
    vhi[0] = sturm_changes(&S, B);
    if (vlo[0] - vhi[0] != total)
        return -1;
    top = 1;
    while (top > 0) { /* depth first, left half first: the roots come out ascending */
        double a, b, m;
        int va, vb, vm, cnt;
        top--;
        a = lo[top];
        b = hi[top];
        va = vlo[top];
        vb = vhi[top];
        cnt = va - vb;
        m = 0.5 * (a + b);
        /* one root: Newton on p, once the piece is short (in a long one it wanders) */
        if (cnt == 1 && b - a <= 0.0625 * (fabs(m) > 1.0 ? fabs(m) : 1.0)) {
            double fa = peval(p, d, a), fb = peval(p, d, b);
            if (fb == 0.0)
                out[nr++] = b;
            else if ((fa > 0.0) != (fb > 0.0) && fa != 0.0)
                out[nr++] = bracket_newton(p, d, a, b, fa, fb, 1e-14);
            else
                return -1; /* a root of even multiplicity */
            continue;
        }
        if (cnt < 1)
            continue;
        if (!(b - a > 1e-10 * (fabs(m) > 1.0 ? fabs(m) : 1.0)))
            return -1;
        vm = sturm_changes(&S, m);
        if (vm > va || vm < vb)
            return -1; /* V must decrease: rounding broke the sequence */
        /* push the right half first so that the left one is processed next; only pieces
         * with roots, so that at most `total` are pending (the stack cannot overflow) */
        if (vm > vb) {
            lo[top] = m;
            hi[top] = b;
            vlo[top] = vm;
            vhi[top] = vb;
            top++;
        }
        if (va > vm) {
            lo[top] = a;
            hi[top] = m;
            vlo[top] = va;
            vhi[top] = vm;
            top++;
        }
    }
    return nr == total ? nr : -1;
}

/*
 * All real roots of the degree-10 polynomial a (ascending), sorted ascending: by the Sturm
 * sequence (sturm_roots), or, where that does not apply, by the derivative cascade above
 * (roots_in on [-1, 1) for a and for its reversal).
 */
static void real_roots10(const double a[11], double *roots, int *nroots)
{
    double rev[11], r[10], w[10];
    int d = 10, i, n, nw, k = 0, dr = 10;
    while (d > 0 && a[d] == 0.0)
        d--;
    if (d >= 2) { /* the common case: Sturm bisection, far fewer evaluations */
        n = sturm_roots(a, d, roots);
        if (n >= 0) {
            *nroots = n;
            return;
        }
    }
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
 * The derivatives of the monomials: d(m_i)/dv_k = e * m_j for the ten monomials i with a
 * nonzero exponent e of v_k, j the monomial with that exponent lowered (in NIS_EXP).
 */
static const unsigned char DMONO[3][10][3] = {
    {{0, 3, 5}, {2, 2, 9}, {3, 1, 7}, {4, 2, 11}, {5, 2, 12},
     {8, 1, 14}, {9, 1, 15}, {10, 1, 17}, {11, 1, 18}, {12, 1, 19}},
    {{1, 3, 7}, {2, 1, 5}, {3, 2, 9}, {6, 2, 14}, {7, 2, 15},
     {8, 1, 11}, {9, 1, 12}, {13, 1, 17}, {14, 1, 18}, {15, 1, 19}},
    {{4, 1, 5}, {6, 1, 7}, {8, 1, 9}, {10, 2, 11}, {11, 1, 12},
     {13, 2, 14}, {14, 1, 15}, {16, 3, 17}, {17, 2, 18}, {18, 1, 19}}};

/*
 * One Gauss-Newton step on the ten cubic constraints M0 m(x, y, z) = 0 (the coefficient
 * matrix before elimination): the elimination and the degree-10 polynomial lose a few
 * digits in ill-conditioned cases such as forward motion; the step restores them.
 */
static void refine_xyz(double M0[10][20], double *x, double *y, double *z)
{
    double pw[3][4], v[3] = {*x, *y, *z}, mono[20], dm[3][10], r[10];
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
            double t = M0[q][i] * mono[i];
            rq += t;
            sq += fabs(t);
        }
        r[q] = rq;
        rmax = fabs(rq) > rmax ? fabs(rq) : rmax;
        scale = sq > scale ? sq : scale;
    }
    if (!(rmax > 1e-15 * scale))
        return; /* exact to a few ulps already: the common case, skip the step */
    for (k = 0; k < 3; k++)
        for (i = 0; i < 10; i++)
            dm[k][i] = (double)DMONO[k][i][1] * mono[DMONO[k][i][2]];
    for (q = 0; q < 10; q++) {
        double Jq[3];
        for (k = 0; k < 3; k++) {
            double jk = 0.0;
            for (i = 0; i < 10; i++)
                jk += M0[q][DMONO[k][i][0]] * dm[k][i];
            Jq[k] = jk;
        }
        for (k = 0; k < 3; k++) {
            g[k] += Jq[k] * r[q];
            for (c = 0; c < 3; c++)
                N[3 * k + c] += Jq[k] * Jq[c];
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
        poi_essential_scale(out + 9 * ns);
        ns++;
    }
    memcpy(E, out, sizeof(double) * 9 * (size_t)ns);
    *nsol = ns;
    return PO_OK;
}
