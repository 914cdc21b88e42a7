/*
 * Correction grids (DE §3.1.2, P_a = dK · P with dK = [[1,0,Δx'],[0,1,Δy'],[0,0,1]]):
 * an observed point x_a and the projective point x = P X satisfy x_a = x + Δ(x_a), the
 * corrections being a function of the observed position, given at grid nodes and
 * interpolated bilinearly. Also the image-convention matrices and the object offset.
 */
#include <float.h>
#include <string.h>

#include "exchange_internal.h"
#include "internal.h"
#include "porient/exchange.h"

/* a cell's inversion: a cell coordinate within CELL_EPS outside [0, 1] is inside, a
 * coefficient CELL_EPS below the others is 0 (the bilinear form degenerates to linear) */
#define CELL_EPS 1e-12
/* Newton's inversion stops at GRID_TOL of the grid spacing: far below a pixel */
#define GRID_TOL 1e-12

static int grid_ok(const po_grid *g)
{
    return g && g->d && g->nx >= 2 && g->ny >= 2 && g->nx <= PO_GRID_MAX &&
           g->ny <= PO_GRID_MAX && g->dx > 0.0 && g->dy > 0.0 && isfinite(g->x0) &&
           isfinite(g->y0) && isfinite(g->dx) && isfinite(g->dy);
}

/* cell index and fraction of a coordinate along one axis, clamped; *inside = 0 when the
 * position was clamped (the correction is constant there, its derivative zero) */
static void locate(double x, double x0, double dx, size_t n, size_t *i, double *f,
                   int *inside)
{
    double u = (x - x0) / dx;
    *inside = 1;
    if (!(u > 0.0)) {
        u = 0.0;
        *inside = u == (x - x0) / dx;
    } else if (u > (double)(n - 1)) {
        u = (double)(n - 1);
        *inside = 0;
    }
    *i = (size_t)u;
    if (*i > n - 2)
        *i = n - 2;
    *f = u - (double)*i;
}

/* Δ at (x, y) and its Jacobian J = ∂Δ/∂(x, y) (row-major 2×2, may be NULL) */
static void eval(const po_grid *g, double x, double y, double d[2], double J[4])
{
    size_t i, j, k;
    double fu, fv;
    int inx, iny;
    locate(x, g->x0, g->dx, g->nx, &i, &fu, &inx);
    locate(y, g->y0, g->dy, g->ny, &j, &fv, &iny);
    for (k = 0; k < 2; k++) {
        const double *r0 = g->d + 2 * (g->nx * j + i) + k, *r1 = r0 + 2 * g->nx;
        double d00 = r0[0], d10 = r0[2], d01 = r1[0], d11 = r1[2];
        d[k] = (1 - fu) * (1 - fv) * d00 + fu * (1 - fv) * d10 + (1 - fu) * fv * d01 +
               fu * fv * d11;
        if (J) {
            J[2 * k + 0] = inx ? ((1 - fv) * (d10 - d00) + fv * (d11 - d01)) / g->dx : 0.0;
            J[2 * k + 1] = iny ? ((1 - fu) * (d01 - d00) + fu * (d11 - d10)) / g->dy : 0.0;
        }
    }
}

po_status po_grid_eval(const po_grid *grid, double x, double y, double d[2])
{
    double v[2];
    if (!grid_ok(grid) || !d)
        return PO_EINVAL;
    if (!isfinite(x) || !isfinite(y))
        return PO_ENONFINITE;
    eval(grid, x, y, v, NULL);
    if (!poi_finite(v, 2))
        return PO_ENONFINITE; /* NaN or Inf among the nodes used */
    d[0] = v[0];
    d[1] = v[1];
    return PO_OK;
}

po_status po_correct_point(const po_grid *grid, const double xa[2], double x[2])
{
    double d[2];
    if (!grid_ok(grid) || !xa || !x)
        return PO_EINVAL;
    if (!poi_finite(xa, 2))
        return PO_ENONFINITE;
    eval(grid, xa[0], xa[1], d, NULL);
    d[0] = xa[0] - d[0]; /* x = x_a − Δ(x_a) */
    d[1] = xa[1] - d[1];
    if (!poi_finite(d, 2))
        return PO_ENONFINITE; /* NaN or Inf among the nodes used */
    x[0] = d[0];
    x[1] = d[1];
    return PO_OK;
}

/* The tolerance for one coordinate: tol (1e-12 of the grid spacing), or the rounding of
 * x_a − Δ(x_a) − x where coordinates or corrections are so large (beyond some 10⁴ grid
 * spacings) that tol is below their last digit. */
static double tol_at(double tol, double a, double d, double x)
{
    return fmax(tol, 64.0 * DBL_EPSILON * (fabs(a) + fabs(d) + fabs(x)));
}

/* 1 if a solves x_a − Δ(x_a) = x to the residual tolerance (1e3 · tol_at) */
static int solves(const po_grid *g, const double x[2], const double a[2], double tol)
{
    double d[2];
    eval(g, a[0], a[1], d, NULL);
    return fabs(a[0] - d[0] - x[0]) <= 1e3 * tol_at(tol, a[0], d[0], x[0]) &&
           fabs(a[1] - d[1] - x[1]) <= 1e3 * tol_at(tol, a[1], d[1], x[1]);
}

/* Newton's method for x_a − Δ(x_a) = x from the start a (Jacobian I − ∂Δ/∂x_a, piecewise
 * bilinear); 1 with xa set when the step falls below the tolerance and the residual is tiny */
static int newton(const po_grid *g, const double x[2], const double start[2], int maxit,
                  double tol, double xa[2])
{
    double a[2], hmax = g->dx > g->dy ? g->dx : g->dy;
    int it;
    a[0] = start[0];
    a[1] = start[1];
    for (it = 0; it < maxit; it++) {
        double d[2], J[4], F[2], A[4], det, s0, s1, len;
        eval(g, a[0], a[1], d, J);
        F[0] = a[0] - d[0] - x[0];
        F[1] = a[1] - d[1] - x[1];
        A[0] = 1.0 - J[0], A[1] = -J[1], A[2] = -J[2], A[3] = 1.0 - J[3];
        det = A[0] * A[3] - A[1] * A[2];
        if (fabs(det) > 1e-9) {
            s0 = (A[3] * F[0] - A[1] * F[1]) / det;
            s1 = (A[0] * F[1] - A[2] * F[0]) / det;
        } else {
            /* a fold line: the plain fixed-point step x_a ← x + Δ(x_a) */
            s0 = F[0];
            s1 = F[1];
        }
        /* at most one grid spacing per step: the patch changes at the cell borders */
        len = fabs(s0) > fabs(s1) ? fabs(s0) : fabs(s1);
        if (len > hmax) {
            s0 *= hmax / len;
            s1 *= hmax / len;
        }
        a[0] -= s0;
        a[1] -= s1;
        if (fabs(s0) <= tol_at(tol, a[0], d[0], x[0]) &&
            fabs(s1) <= tol_at(tol, a[1], d[1], x[1])) {
            if (!solves(g, x, a, tol))
                return 0;
            xa[0] = a[0];
            xa[1] = a[1];
            return 1;
        }
    }
    return 0;
}

/* index range of the cells (−1 and n − 1: the constant regions outside) that meet [lo, hi] */
static void cell_range(double lo, double hi, double x0, double h, size_t n, long *i0, long *i1)
{
    double u0 = floor((lo - x0) / h), u1 = floor((hi - x0) / h);
    *i0 = u0 < -1.0 ? -1 : u0 > (double)(n - 1) ? (long)n - 1 : (long)u0;
    *i1 = u1 < -1.0 ? -1 : u1 > (double)(n - 1) ? (long)n - 1 : (long)u1;
}

/* node value k (0: Δx', 1: Δy') at node (i, j) */
static double node(const po_grid *g, size_t i, size_t j, int k)
{
    return g->d[2 * (g->nx * j + i) + (size_t)k];
}

/*
 * The solution of x_a − Δ(x_a) = x inside region (ci, cj), in closed form: ci, cj index the
 * cells, −1 and n − 1 the constant regions beyond the outer nodes. Inside a cell Δ is
 * bilinear in the local (u, v) ∈ [0, 1]², so the two equations are bilinear and eliminate
 * to a quadratic in u; beyond a border Δ no longer depends on that coordinate and the
 * equations become linear. 1 with xa set if a solution lies in the region.
 */
static int solve_region(const po_grid *g, const double x[2], long ci, long cj, double xa[2])
{
    int xout = ci < 0 || ci > (long)g->nx - 2, yout = cj < 0 || cj > (long)g->ny - 2;
    size_t i = ci < 0 ? 0 : xout ? g->nx - 2 : (size_t)ci;
    size_t j = cj < 0 ? 0 : yout ? g->ny - 2 : (size_t)cj;
    double X = g->x0 + (double)i * g->dx, Y = g->y0 + (double)j * g->dy;
    double a[2], b[2], c[2], e[2], u[2], v = 0.0, eps = CELL_EPS;
    int k, nu = 0, r;
    /* Δ = a + b u + c v + e u v on the cell (i, j) */
    for (k = 0; k < 2; k++) {
        double d00 = node(g, i, j, k), d10 = node(g, i + 1, j, k);
        double d01 = node(g, i, j + 1, k), d11 = node(g, i + 1, j + 1, k);
        a[k] = d00, b[k] = d10 - d00, c[k] = d01 - d00, e[k] = d11 - d10 - d01 + d00;
    }
    if (xout && yout) {
        double fu = ci < 0 ? 0.0 : 1.0, fv = cj < 0 ? 0.0 : 1.0;
        for (k = 0; k < 2; k++)
            xa[k] = x[k] + a[k] + b[k] * fu + c[k] * fv + e[k] * fu * fv;
        return (ci < 0 ? xa[0] <= g->x0 : xa[0] >= X + g->dx) &&
               (cj < 0 ? xa[1] <= g->y0 : xa[1] >= Y + g->dy);
    }
    if (xout || yout) {
        /* one coordinate (t) interpolated, the other (free) beyond a border at f = 0 or 1 */
        int t = xout ? 1 : 0, fr = 1 - t;
        double f = (xout ? ci : cj) < 0 ? 0.0 : 1.0, h = t ? g->dy : g->dx, O = t ? Y : X;
        double P[2], Q[2], w;
        for (k = 0; k < 2; k++) {
            P[k] = xout ? a[k] + b[k] * f : a[k] + c[k] * f;
            Q[k] = xout ? c[k] + e[k] * f : b[k] + e[k] * f;
        }
        /* O + w h − P_t − Q_t w = x_t */
        if (fabs(h - Q[t]) <= eps * h)
            return 0;
        w = (x[t] - O + P[t]) / (h - Q[t]);
        if (w < -eps || w > 1.0 + eps)
            return 0;
        xa[t] = O + w * h;
        xa[fr] = x[fr] + P[fr] + Q[fr] * w;
        if (xout)
            return ci < 0 ? xa[0] <= g->x0 : xa[0] >= X + g->dx;
        return cj < 0 ? xa[1] <= g->y0 : xa[1] >= Y + g->dy;
    }
    /* f_k = (X, Y)_k + (u dx, v dy)_k − Δ_k − x_k = α_k + β_k u + γ_k v + ε_k u v = 0 */
    {
        double al[2], be[2], ga[2], ep[2], A, B, C;
        al[0] = X - a[0] - x[0], be[0] = g->dx - b[0], ga[0] = -c[0], ep[0] = -e[0];
        al[1] = Y - a[1] - x[1], be[1] = -b[1], ga[1] = g->dy - c[1], ep[1] = -e[1];
        /* v = −(α0 + β0 u)/(γ0 + ε0 u) into f_1: a quadratic A u² + B u + C = 0 */
        A = be[1] * ep[0] - ep[1] * be[0];
        B = al[1] * ep[0] + be[1] * ga[0] - ga[1] * be[0] - ep[1] * al[0];
        C = al[1] * ga[0] - ga[1] * al[0];
        if (fabs(A) <= eps * (fabs(B) + fabs(C))) {
            if (B != 0.0)
                u[nu++] = -C / B;
        } else {
            double disc = B * B - 4.0 * A * C, q;
            if (disc >= 0.0) {
                q = -0.5 * (B + (B < 0 ? -1.0 : 1.0) * sqrt(disc)); /* no cancellation */
                u[nu++] = q / A;
                if (q != 0.0)
                    u[nu++] = C / q;
            }
        }
        for (r = 0; r < nu; r++) {
            double d0 = ga[0] + ep[0] * u[r], d1 = ga[1] + ep[1] * u[r];
            if (u[r] < -1e-9 || u[r] > 1.0 + 1e-9)
                continue;
            if (fabs(d0) >= fabs(d1) && d0 != 0.0)
                v = -(al[0] + be[0] * u[r]) / d0;
            else if (d1 != 0.0)
                v = -(al[1] + be[1] * u[r]) / d1;
            else
                continue;
            if (v < -1e-9 || v > 1.0 + 1e-9)
                continue;
            xa[0] = X + u[r] * g->dx;
            xa[1] = Y + v * g->dy;
            return 1;
        }
    }
    return 0;
}

po_status po_uncorrect_point(const po_grid *grid, const double x[2], double xa[2])
{
    double tol, D = 0.0, cand[2], polished[2];
    long i0, i1, j0, j1, i, j;
    size_t k;
    if (!grid_ok(grid) || !x || !xa)
        return PO_EINVAL;
    if (!poi_finite(x, 2) || !poi_finite(grid->d, 2 * grid->nx * grid->ny))
        return PO_ENONFINITE;
    tol = GRID_TOL * (grid->dx > grid->dy ? grid->dx : grid->dy);
    if (newton(grid, x, x, 50, tol, xa))
        return PO_OK;
    /*
     * Steep corrections fold the map and Newton from x may cycle. A solution exists (x_a − Δ
     * is onto: |Δ| ≤ D = max |node value|) and lies in the box x ± D: solve each region
     * meeting the box in closed form, then polish the first solution by Newton.
     */
    for (k = 0; k < 2 * grid->nx * grid->ny; k++)
        D = fmax(D, fabs(grid->d[k]));
    cell_range(x[0] - D, x[0] + D, grid->x0, grid->dx, grid->nx, &i0, &i1);
    cell_range(x[1] - D, x[1] + D, grid->y0, grid->dy, grid->ny, &j0, &j1);
    for (j = j0; j <= j1; j++)
        for (i = i0; i <= i1; i++)
            if (solve_region(grid, x, i, j, cand)) {
                if (newton(grid, x, cand, 10, tol, polished)) {
                    xa[0] = polished[0];
                    xa[1] = polished[1];
                    return PO_OK;
                }
                /* on a fold line Newton may stall: take the closed form if it solves */
                if (solves(grid, x, cand, tol)) {
                    xa[0] = cand[0];
                    xa[1] = cand[1];
                    return PO_OK;
                }
            }
    /* only for corrections of some 10⁷ grid spacings and more: the closed forms lose the
     * solution in the rounding of their coefficients (overflow beyond 10¹⁵⁴) */
    return PO_ENOCONVERGE;
}

po_status po_convention_matrix(int origin, int yaxis, size_t width, size_t height,
                               double H[9])
{
    double ox, oy, s;
    if (!H || yaxis < 0 || yaxis > 1)
        return PO_EINVAL;
    switch (origin) {
    case PO_ORIGIN_CORNER:
        ox = oy = 0.0;
        break;
    case PO_ORIGIN_CENTRE:
        ox = oy = 0.5; /* the centre of the top-left pixel is (0.5, 0.5) from its corner */
        break;
    case PO_ORIGIN_IMAGE_CENTRE:
        if (width == 0 || height == 0)
            return PO_EINVAL;
        ox = 0.5 * (double)width;
        oy = 0.5 * (double)height;
        break;
    default:
        return PO_EINVAL;
    }
    s = yaxis == PO_YAXIS_UP ? -1.0 : 1.0;
    /* x = u − ox, y = s (v − oy) */
    H[0] = 1.0, H[1] = 0.0, H[2] = -ox;
    H[3] = 0.0, H[4] = s, H[5] = -s * oy;
    H[6] = 0.0, H[7] = 0.0, H[8] = 1.0;
    return PO_OK;
}

po_status po_camera_remove_offset(const double P[12], const double offset[3], double Pw[12])
{
    double out[12];
    int i;
    if (!P || !offset || !Pw)
        return PO_EINVAL;
    if (!poi_finite(P, 12) || !poi_finite(offset, 3))
        return PO_ENONFINITE;
    /* P · [[I, −o], [0, 1]]: the fourth column becomes p4 − M o */
    for (i = 0; i < 3; i++) {
        const double *r = P + 4 * i;
        out[4 * i + 0] = r[0];
        out[4 * i + 1] = r[1];
        out[4 * i + 2] = r[2];
        out[4 * i + 3] = r[3] - (r[0] * offset[0] + r[1] * offset[1] + r[2] * offset[2]);
    }
    if (!poi_finite(out, 12)) /* finite input whose products overflow */
        return PO_ENONFINITE;
    memcpy(Pw, out, sizeof out);
    return PO_OK;
}
