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
#include "poly_roots.h"
#include "two_images_internal.h"
#include "porient/relative.h"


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
        double na = poi_max_abs(a, 3), nb = poi_max_abs(b, 3); /* not fmax: a call at -O2 */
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
    poi_poly_mul(py[1], 3, p1[2], 4, t7);
    poi_poly_mul(p1[1], 4, py[2], 3, tmp);
    for (k = 0; k < 8; k++)
        t7[k] -= tmp[k];
    poi_poly_mul(px[0], 3, t7, 7, tmp);
    for (k = 0; k < 11; k++)
        a10[k] += tmp[k];
    poi_poly_mul(px[1], 3, p1[2], 4, t7);
    poi_poly_mul(p1[1], 4, px[2], 3, tmp);
    for (k = 0; k < 8; k++)
        t7[k] -= tmp[k];
    poi_poly_mul(py[0], 3, t7, 7, tmp);
    for (k = 0; k < 11; k++)
        a10[k] -= tmp[k];
    poi_poly_mul(px[1], 3, py[2], 3, t6);
    poi_poly_mul(py[1], 3, px[2], 3, tmp);
    for (k = 0; k < 7; k++)
        t6[k] -= tmp[k];
    poi_poly_mul(p1[0], 4, t6, 6, tmp);
    for (k = 0; k < 11; k++)
        a10[k] += tmp[k];
    poi_real_roots(a10, 10, roots, &nr);
    for (k = 0; k < nr; k++) {
        double z = roots[k], B[3][3], v[3], c[3][3], best = 0.0, x, y;
        int i, b = 0;
        for (r = 0; r < 3; r++) {
            B[r][0] = poi_peval(px[r], 3, z);
            B[r][1] = poi_peval(py[r], 3, z);
            B[r][2] = poi_peval(p1[r], 4, z);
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
