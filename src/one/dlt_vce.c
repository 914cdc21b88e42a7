/*
 * The DLT from points and lines (EN §4.2, po_dlt_points_lines) with the lines' weight
 * estimated from the data: variance components (Förstner 1979; Koch 1999, §3.6) of the
 * points' reprojection errors and the lines' point-to-line distances.
 */
#include <math.h>
#include <string.h>

#include "internal.h"
#include "porient/one_image.h"

#define LA_N 12
#include "small_tmpl.h"

/* the variance component iterations: at most DLT_VCE_ITER re-weighted estimates, stopped
 * when the weight changes by less than DLT_VCE_TOL relatively; the ratio of the factors
 * bounded to [1/DLT_VCE_MAX, DLT_VCE_MAX] (a group whose residuals vanish, e.g. exact
 * data, must not take all the weight) */
#define DLT_VCE_ITER 20
#define DLT_VCE_TOL 1e-3
#define DLT_VCE_MAX 1e4

/*
 * The squared residuals in pixels of each group at P: Σ of the points' reprojection errors
 * (2 a point) and of the distances of the projected Y_j, Z_j from l_j (2 a line); both
 * homoscedastic where the image coordinates are (the rows of po_dlt_points_lines are these
 * residuals times the conditioned depth, for points and lines alike). 0 if a point or
 * object point projects to infinity.
 */
static int group_squares(size_t np, const double *x, const double *X, size_t nl,
                         const double *l, const double *YZ, const double P[12], double om[2])
{
    size_t i;
    int h;
    om[0] = om[1] = 0.0;
    for (i = 0; i < np; i++) {
        double y[3];
        poi_matmul(3, 4, 1, P, X + 4 * i, y);
        if (!(fabs(y[2]) > 0.0) || x[3 * i + 2] == 0.0)
            return 0;
        y[0] = y[0] / y[2] - x[3 * i] / x[3 * i + 2];
        y[1] = y[1] / y[2] - x[3 * i + 1] / x[3 * i + 2];
        om[0] += y[0] * y[0] + y[1] * y[1];
    }
    for (i = 0; i < nl; i++) {
        const double *li = l + 3 * i;
        const double nab = hypot(li[0], li[1]);
        if (!(nab > 0.0))
            return 0;
        for (h = 0; h < 2; h++) {
            double y[3], d;
            poi_matmul(3, 4, 1, P, YZ + 8 * i + 4 * h, y);
            if (!(fabs(y[2]) > 0.0))
                return 0;
            d = poi_dot3(li, y) / (y[2] * nab);
            om[1] += d * d;
        }
    }
    return isfinite(om[0] + om[1]);
}

/* the Jacobian row (12) of u/w = (a·X)/(c·X) by vec P (row a of P at offset 4 ka) */
static void ratio_row(const double X[4], int ka, double u, double wz, double g[12])
{
    int k;
    memset(g, 0, 12 * sizeof(double));
    for (k = 0; k < 4; k++) {
        g[4 * ka + k] = X[k] / wz;
        g[8 + k] -= u * X[k] / wz;
    }
}

/*
 * The points' share of the redundancy at P (Förstner 1979: r_p = n_p − tr(N⁺ N_p)) in the
 * Gauss–Markov model of the pixel residuals with the weights 1/σ̂g², N = Σg N_g / σ̂g² in
 * the tangent of ‖P‖ = 1 (N + tr(N) P Pᵀ inverted, projected): the lines' share is the
 * rest of 2 np + 2 nl − 11. −1 if N is singular.
 */
static double points_share(size_t np, const double *X, size_t nl, const double *l,
                           const double *YZ, const double P[12], const double f[2])
{
    double N[144], Np[144], Y[144], g[12], tr = 0.0, h = 0.0;
    size_t i;
    int a, b, h2, c;
    memset(N, 0, sizeof N);
    memset(Np, 0, sizeof Np);
    for (i = 0; i < np + nl; i++)
        for (h2 = 0; h2 < 2; h2++) {
            const double *Xi = i < np ? X + 4 * i : YZ + 8 * (i - np) + 4 * h2;
            double y[3], wgt = 1.0 / f[i < np ? 0 : 1];
            poi_matmul(3, 4, 1, P, Xi, y);
            if (i < np)
                ratio_row(Xi, h2, y[h2] / y[2], y[2], g);
            else {
                const double *li = l + 3 * (i - np);
                const double nab = hypot(li[0], li[1]);
                double gk[12];
                memset(g, 0, sizeof g);
                for (c = 0; c < 2; c++) {
                    ratio_row(Xi, c, y[c] / y[2], y[2], gk);
                    for (a = 0; a < 12; a++)
                        g[a] += li[c] / nab * gk[a];
                }
            }
            for (a = 0; a < 12; a++)
                for (b = 0; b < 12; b++) {
                    N[12 * a + b] += wgt * g[a] * g[b];
                    if (i < np)
                        Np[12 * a + b] += wgt * g[a] * g[b];
                }
        }
    for (a = 0; a < 12; a++)
        tr += N[13 * a];
    for (a = 0; a < 12; a++)
        for (b = 0; b < 12; b++)
            Y[12 * a + b] = N[12 * a + b] + tr * P[a] * P[b];
    if (!poi_chol_12(Y))
        return -1.0;
    /* tr(Y⁻¹ Np): Np P = 0 (the residuals do not change with the scale of P) */
    for (b = 0; b < 12; b++) {
        double col[12];
        for (a = 0; a < 12; a++)
            col[a] = Np[12 * a + b];
        poi_chol_solve_12(Y, col);
        h += col[b];
    }
    return h;
}

po_status po_dlt_points_lines_vce(size_t np, const double *x, const double *X, size_t nl,
                                  const double *l, const double *YZ, double P[12],
                                  double factors[2])
{
    double *w, Pc[12], om[2], f[2], ratio = 1.0, keep;
    size_t i;
    int it;
    po_status st;
    if (!factors || !P)
        return PO_EINVAL;
    /* the checks of po_dlt_points_lines, before anything is allocated */
    st = po_dlt_points_lines(np, x, X, nl, l, YZ, NULL, Pc);
    if (st != PO_OK)
        return st;
    if (!group_squares(np, x, X, nl, l, YZ, Pc, om))
        return PO_EDEGENERATE;
    /* Förstner's approximation of the redundancy numbers: each group's share of the
     * redundancy 2 np + 2 nl − 11 in proportion to its observations */
    keep = 1.0 - 11.0 / (2.0 * (double)(np + nl));
    if (np == 0 || nl == 0 || !(keep > 0.0)) {
        f[0] = f[1] = keep > 0.0 ? (om[0] + om[1]) / (2.0 * (double)(np + nl) * keep) : 0.0;
        memcpy(P, Pc, sizeof Pc);
        memcpy(factors, f, sizeof f);
        return PO_OK;
    }
    if (!POI_HAVE_MALLOC)
        return PO_EUNSUPPORTED;
    w = (double *)poi_malloc(nl * sizeof(double));
    if (!w)
        return PO_ENOMEM;
    f[0] = om[0] / (2.0 * (double)np * keep);
    f[1] = om[1] / (2.0 * (double)nl * keep);
    for (it = 0; it < DLT_VCE_ITER; it++) {
        double rnew;
        if (!(f[0] > 0.0) || !(f[1] > 0.0))
            break;
        rnew = fmin(fmax(f[0] / f[1], 1.0 / DLT_VCE_MAX), DLT_VCE_MAX);
        if (it > 0 && fabs(rnew - ratio) <= DLT_VCE_TOL * ratio)
            break;
        ratio = rnew;
        /* w_j = σ_point / σ_line multiplies the line's rows: weight σ̂p² / σ̂l² */
        for (i = 0; i < nl; i++)
            w[i] = sqrt(ratio);
        if ((st = po_dlt_points_lines(np, x, X, nl, l, YZ, w, Pc)) != PO_OK)
            break;
        if (!group_squares(np, x, X, nl, l, YZ, Pc, om)) {
            st = PO_EDEGENERATE;
            break;
        }
        {
            /* the exact shares at the new estimate, with the current factors */
            double hp = points_share(np, X, nl, l, YZ, Pc, f), rp, rl;
            if (hp < 0.0) {
                st = PO_EDEGENERATE;
                break;
            }
            rp = 2.0 * (double)np - hp;
            rl = 2.0 * (double)nl - (11.0 - hp);
            f[0] = rp > 0.0 ? om[0] / rp : f[0];
            f[1] = rl > 0.0 ? om[1] / rl : f[1];
        }
    }
    poi_free(w);
    if (st != PO_OK)
        return st;
    memcpy(P, Pc, sizeof Pc);
    memcpy(factors, f, sizeof f);
    return PO_OK;
}
