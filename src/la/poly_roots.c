/*
 * Real roots of a polynomial of degree <= 10 (the five-point solver's degree-10 polynomial,
 * the P3L solver's degree-8 one): Sturm bisection with bracketed Newton, the derivative
 * cascade where the Sturm sequence is not generic. Moved from two/essential_5pt.c unchanged
 * (generalised from degree 10 to dn <= 10) so that part one can use it too.
 */
#include <float.h>
#include <math.h>
#include <string.h>

#include "poly_roots.h"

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
        double a = lo, fa = poi_peval(D[j], dj, lo);
        for (k = 0; k <= nc; k++) {
            double b = k < nc ? crit[k] : hi, fb = poi_peval(D[j], dj, b);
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
    m = poi_max_abs(p, d + 1);
    for (i = 0; i <= d; i++)
        prev[i] = p[i] / m;
    for (i = 1; i <= d; i++)
        cur[i - 1] = (double)i * p[i];
    m = poi_max_abs(cur, d);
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
        mr = poi_max_abs(rem, n);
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
            double fa = poi_peval(p, d, a), fb = poi_peval(p, d, b);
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
 * All real roots of the polynomial a of degree ≤ dn ≤ 10 (ascending), sorted ascending: by the Sturm
 * sequence (sturm_roots), or, where that does not apply, by the derivative cascade above
 * (roots_in on [-1, 1) for a and for its reversal).
 */
void poi_real_roots(const double *a, int dn, double *roots, int *nroots)
{
    double rev[ROOT_MAXD + 1], r[ROOT_MAXD], w[ROOT_MAXD];
    int d = dn, i, n, nw, k = 0, dr = dn;
    while (d > 0 && a[d] == 0.0)
        d--;
    if (d >= 2) { /* the common case: Sturm bisection, far fewer evaluations */
        n = sturm_roots(a, d, roots);
        if (n >= 0) {
            *nroots = n;
            return;
        }
    }
    for (i = 0; i <= dn; i++)
        rev[i] = a[dn - i];
    while (dr > 0 && rev[dr] == 0.0)
        dr--;
    n = d > 0 ? roots_in(a, d, -1.0, 1.0, r) : 0;
    nw = dr > 0 ? roots_in(rev, dr, -1.0, 1.0, w) : 0;
    for (i = 0; i < n; i++)
        roots[k++] = r[i];
    /* w in (-1, 1), w != 0: z = 1/w outside [-1, 1]; w = -1 is z = -1, already found */
    for (i = nw - 1; i >= 0 && k < dn; i--)
        if (w[i] < 0.0 && w[i] > -1.0)
            roots[k++] = 1.0 / w[i];
    for (i = nw - 1; i >= 0 && k < dn; i--)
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
