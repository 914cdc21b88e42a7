/*
 * Real roots of a polynomial of degree <= 10 (poly_roots.c). Private: not installed.
 */
#ifndef PORIENT_LA_POLY_ROOTS_H
#define PORIENT_LA_POLY_ROOTS_H

#include <math.h>

/*
 * All real roots of p(x) = a[0] + a[1] x + ... + a[dn] x^dn (1 <= dn <= 10; leading zeros
 * allowed: the degree drops), ascending, into roots (dn entries) and their number into
 * *nroots: Sturm bisection and bracketed Newton, or the derivative cascade on [-1, 1) for
 * p and its reversal where the Sturm sequence is not generic (near-multiple roots).
 */
void poi_real_roots(const double *a, int dn, double *roots, int *nroots);

/*
 * p(x) by Horner's scheme split into the even and the odd coefficients (in x²): two
 * independent chains of half the length. The evaluations are the critical path of the
 * root finder (each Newton step waits for one), so their latency is what counts.
 */
static inline double poi_peval(const double *c, int d, double x)
{
    double x2 = x * x, e = 0.0, o = 0.0;
    int i;
    for (i = d & ~1; i >= 0; i -= 2)
        e = e * x2 + c[i];
    for (i = (d - 1) | 1; i >= 1; i -= 2)
        o = o * x2 + c[i];
    return e + x * o;
}

/* c = a b (coefficients ascending, degrees da and db: c has da + db + 1 entries) */
static inline void poi_poly_mul(const double *a, int da, const double *b, int db, double *c)
{
    int i, j;
    for (i = 0; i <= da + db; i++)
        c[i] = 0.0;
    for (i = 0; i <= da; i++)
        for (j = 0; j <= db; j++)
            c[i + j] += a[i] * b[j];
}

/* the largest magnitude of c[0 .. n-1] (not fmax: a call at -O2) */
static inline double poi_max_abs(const double *c, int n)
{
    double m = 0.0;
    int i;
    for (i = 0; i < n; i++)
        m = fabs(c[i]) > m ? fabs(c[i]) : m;
    return m;
}

#endif
