/*
 * Lens distortion (include/porient/distortion.h): one kernel, OpenCV's rational
 * Brown–Conrady form, for every model; the direction that has no closed form is solved by
 * a safeguarded Newton iteration. Not in the spec, which leaves non-projective effects to
 * the position-dependent corrections of DE §3.1.2 (Δx', Δy'); this is where they come from.
 */
#include <math.h>
#include <string.h>

#include "distortion_internal.h"
#include "internal.h"

/* parameter i of each model → internal slot (−1: past the model's count) */
static const signed char slots[8][8] = {
    {-1, -1, -1, -1, -1, -1, -1, -1},                                    /* NONE */
    {POI_K1, POI_K2, POI_P1, POI_P2, POI_K3, -1, -1, -1},                /* OPENCV */
    {POI_K1, POI_K2, POI_P1, POI_P2, POI_K3, POI_K4, POI_K5, POI_K6},    /* RATIONAL */
    {POI_K1, -1, -1, -1, -1, -1, -1, -1},                                /* SIMPLE_RADIAL */
    {POI_K1, POI_K2, -1, -1, -1, -1, -1, -1},                            /* RADIAL */
    {POI_K1, POI_K2, POI_P1, POI_P2, -1, -1, -1, -1},                    /* COLMAP OPENCV */
    {POI_K1, POI_K2, POI_P1, POI_P2, POI_K3, POI_K4, POI_K5, POI_K6},    /* FULL_OPENCV */
    /* K1 K2 K3 P1 P2: P1 multiplies (r² + 2x̄²) as OpenCV's p2 does, P2 as p1 */
    {POI_K1, POI_K2, POI_K3, POI_P2, POI_P1, -1, -1, -1},                /* PHOTOGRAMMETRIC */
};
static const int nparams[8] = {0, 5, 8, 1, 2, 4, 8, 5};

int po_distortion_nparams(int model)
{
    return model >= 0 && model <= PO_DIST_PHOTOGRAMMETRIC ? nparams[model] : -1;
}

int poi_lens_slot(int model, int i)
{
    return slots[model][i];
}

po_status po_distortion_init(po_distortion *d, int model)
{
    if (!d || po_distortion_nparams(model) < 0)
        return PO_EINVAL;
    memset(d, 0, sizeof *d);
    d->size = sizeof *d;
    d->model = model;
    d->fx = d->fy = 1.0;
    return PO_OK;
}

#define SCAN_LO 1e-8   /* the scan of the one-to-one radius: r² from here … */
#define SCAN_HI 1e8    /* … to here (normalised: 89.99°; photogrammetric: 10 m on the film) */
#define SCAN_STEP 1.05 /* ratio of successive samples */

/*
 * The radius up to which the radial part ρ(r) = r a(r²)/b(r²) rises (dρ/dr = g + 2r² g' > 0,
 * b > 0): the region where the lens is one-to-one and a calibration means anything. A
 * barrel distortion folds back beyond it, and there the equation F(x) = t has roots that
 * are no image point (beyond the fold, or through the centre on the other side, where the
 * Jacobian is regular again). Found once per call by a geometric scan of r² and bisection
 * of the first sign change; a dip narrower than one scan step (5 % in r²) would be missed.
 */
static double one_to_one_r2(const poi_lens *L)
{
    double s = SCAN_LO, prev = 0.0;
    while (s <= SCAN_HI) {
        double x = sqrt(s), f[2], J[4];
        poi_lens rad = *L;
        rad.c[POI_P1] = rad.c[POI_P2] = 0.0; /* the radial part, along the x axis */
        /* along the x axis J[0] = g + 2x² g' = dρ/dr */
        if (!poi_lens_eval(&rad, x, 0.0, f, J, NULL) || !(J[0] > 0.0) || !(f[0] > 0.0)) {
            double lo = prev, hi = s;
            int i;
            for (i = 0; i < 60; i++) {
                double m = 0.5 * (lo + hi), xm = sqrt(m);
                if (poi_lens_eval(&rad, xm, 0.0, f, J, NULL) && J[0] > 0.0 && f[0] > 0.0)
                    lo = m;
                else
                    hi = m;
            }
            return lo;
        }
        prev = s;
        s *= SCAN_STEP;
    }
    return (double)INFINITY;
}

po_status poi_lens_set(const po_distortion *d, poi_lens *L)
{
    int np, i;
    if (!d || d->size < sizeof(po_distortion))
        return PO_EINVAL;
    np = po_distortion_nparams(d->model);
    if (np < 0)
        return PO_EINVAL;
    if (!poi_finite(&d->fx, 4) || !poi_finite(d->p, (size_t)np))
        return PO_ENONFINITE;
    if (!(d->fx > 0.0) || !(d->fy > 0.0))
        return PO_EINVAL;
    memset(L, 0, sizeof *L);
    L->cx = d->cx, L->cy = d->cy;
    L->forward_distorts = d->model != PO_DIST_PHOTOGRAMMETRIC;
    /* the photogrammetric correction is in the file's units: no normalisation */
    L->fx = L->forward_distorts ? d->fx : 1.0;
    L->fy = L->forward_distorts ? d->fy : 1.0;
    for (i = 0; i < np; i++)
        L->c[slots[d->model][i]] = d->p[i];
    L->rational = d->model == PO_DIST_OPENCV_RATIONAL || d->model == PO_DIST_COLMAP_FULL_OPENCV;
    L->r2max = one_to_one_r2(L);
    return PO_OK;
}

/* the kernel, inlined into the Newton loop (the hot path of undistorting 10⁶ points) */
static inline int lens_eval(const poi_lens *L, double x, double y, double f[2], double J[4],
                            double D[2 * POI_NSLOT])
{
    const double *c = L->c;
    double x2 = x * x, y2 = y * y, xy = x * y, r2 = x2 + y2;
    double a = 1.0 + r2 * (c[POI_K1] + r2 * (c[POI_K2] + r2 * c[POI_K3]));
    double b = 1.0, g, ib = 1.0;
    if (L->rational) { /* no division for the polynomial models */
        b = 1.0 + r2 * (c[POI_K4] + r2 * (c[POI_K5] + r2 * c[POI_K6]));
        if (!(b > 0.0))
            return 0;
        ib = 1.0 / b;
    }
    g = a * ib;
    f[0] = x * g + 2.0 * c[POI_P1] * xy + c[POI_P2] * (r2 + 2.0 * x2);
    f[1] = y * g + c[POI_P1] * (r2 + 2.0 * y2) + 2.0 * c[POI_P2] * xy;
    if (J) {
        /* g' = dg/d(r²) = (a' b − a b') / b² */
        double da = c[POI_K1] + r2 * (2.0 * c[POI_K2] + 3.0 * r2 * c[POI_K3]);
        double db = c[POI_K4] + r2 * (2.0 * c[POI_K5] + 3.0 * r2 * c[POI_K6]);
        double gp = (da - g * db) * ib, off = 2.0 * (xy * gp + c[POI_P1] * x + c[POI_P2] * y);
        J[0] = g + 2.0 * x2 * gp + 2.0 * c[POI_P1] * y + 6.0 * c[POI_P2] * x;
        J[1] = off;
        J[2] = off;
        J[3] = g + 2.0 * y2 * gp + 6.0 * c[POI_P1] * y + 2.0 * c[POI_P2] * x;
    }
    if (D) {
        double r4 = r2 * r2, r6 = r4 * r2, gx = x * ib, gy = y * ib, h = -g * ib;
        D[POI_K1] = gx * r2, D[POI_K2] = gx * r4, D[POI_K3] = gx * r6;
        D[POI_K4] = h * x * r2, D[POI_K5] = h * x * r4, D[POI_K6] = h * x * r6;
        D[POI_P1] = 2.0 * xy, D[POI_P2] = r2 + 2.0 * x2;
        D[POI_NSLOT + POI_K1] = gy * r2, D[POI_NSLOT + POI_K2] = gy * r4;
        D[POI_NSLOT + POI_K3] = gy * r6;
        D[POI_NSLOT + POI_K4] = h * y * r2, D[POI_NSLOT + POI_K5] = h * y * r4;
        D[POI_NSLOT + POI_K6] = h * y * r6;
        D[POI_NSLOT + POI_P1] = r2 + 2.0 * y2, D[POI_NSLOT + POI_P2] = 2.0 * xy;
    }
    return 1;
}

int poi_lens_eval(const poi_lens *L, double x, double y, double f[2], double J[4],
                  double D[2 * POI_NSLOT])
{
    return lens_eval(L, x, y, f, J, D);
}

#define NEWTON_MAXIT 50    /* steps; a smooth lens needs 3 to 6 */
#define NEWTON_HALVINGS 40 /* backtracking halvings of one step before it is a stall */
#define NEWTON_STEP 1e-15  /* stop when the step is below this, relative to 1 + ‖x‖ */
#define NEWTON_LAST 1e-9   /* a step below this (relative) is the last: see below */
#define NEWTON_ACCEPT 1e-13 /* accept when the residual is below this, relative to 1 + ‖t‖ */

/*
 * F(x) = t by Newton's method with the 2×2 Jacobian, each step halved until the residual
 * decreases (a plain Newton step can overshoot across the fold of a strong barrel
 * distortion and converge to the wrong branch, or diverge). Started at x = t: the identity
 * is the model without distortion, and calibrated lenses are close to it.
 * Once a full step is below NEWTON_LAST, Newton is in its quadratic regime and the step
 * leaves an error of the order of its square, below rounding: the new point is taken after
 * a check of its residual alone, without the Jacobian there (the one at the previous point,
 * 1e-9 away, gives the determinant's sign). Should the residual not be small enough (near
 * the fold, where convergence is only linear), the iteration goes on as before.
 */
int poi_lens_solve(const poi_lens *L, const double t[2], double x[2])
{
    double u = t[0], v = t[1], f[2], J[4], res, tn = 1.0 + fabs(t[0]) + fabs(t[1]);
    int it;
    if (!lens_eval(L, u, v, f, J, NULL))
        return 0;
    res = fabs(f[0] - t[0]) + fabs(f[1] - t[1]);
    for (it = 0; it < NEWTON_MAXIT; it++) {
        double r0 = f[0] - t[0], r1 = f[1] - t[1], det = J[0] * J[3] - J[1] * J[2];
        double du, dv, lam = 1.0, scale;
        int h;
        if (res == 0.0)
            break;
        if (!(det != 0.0) || !isfinite(det))
            return 0;
        du = -(J[3] * r0 - J[1] * r1) / det;
        dv = -(J[0] * r1 - J[2] * r0) / det;
        scale = 1.0 + fabs(u) + fabs(v);
        if (fabs(du) + fabs(dv) <= NEWTON_LAST * scale && det > 0.0) {
            double fn[2], rn;
            if (lens_eval(L, u + du, v + dv, fn, NULL, NULL)) {
                rn = fabs(fn[0] - t[0]) + fabs(fn[1] - t[1]);
                if (rn <= NEWTON_ACCEPT * tn) {
                    u += du, v += dv, res = rn;
                    break; /* J is that of the previous point: det > 0 there */
                }
            }
        }
        for (h = 0; h < NEWTON_HALVINGS; h++, lam *= 0.5) {
            double un = u + lam * du, vn = v + lam * dv, fn[2], Jn[4], rn;
            if (!lens_eval(L, un, vn, fn, Jn, NULL))
                continue;
            rn = fabs(fn[0] - t[0]) + fabs(fn[1] - t[1]);
            if (rn < res || (rn == res && lam == 1.0)) {
                u = un, v = vn, res = rn;
                f[0] = fn[0], f[1] = fn[1];
                J[0] = Jn[0], J[1] = Jn[1], J[2] = Jn[2], J[3] = Jn[3];
                break;
            }
        }
        if (h == NEWTON_HALVINGS)
            break; /* no decrease along the Newton direction: at the minimum of the residual */
        if (fabs(lam * du) + fabs(lam * dv) <= NEWTON_STEP * scale)
            break;
    }
    /* accepted only at a true root inside the one-to-one region */
    if (!(res <= NEWTON_ACCEPT * tn) || !(J[0] * J[3] - J[1] * J[2] > 0.0) ||
        !(u * u + v * v < L->r2max))
        return 0;
    x[0] = u, x[1] = v;
    return 1;
}

/* forward = 1: apply the formula; 0: invert it */
static po_status lens_points(const po_distortion *d, size_t n, const double *in, double *out,
                             size_t *nfail, int forward)
{
    poi_lens L;
    size_t i, fails = 0;
    double ifx, ify;
    po_status st;
    if (!d || (n && (!in || !out)) || !poi_count_ok(n))
        return PO_EINVAL;
    if ((st = poi_lens_set(d, &L)))
        return st;
    if (!poi_finite(in, 2 * n))
        return PO_ENONFINITE;
    ifx = 1.0 / L.fx, ify = 1.0 / L.fy;
    for (i = 0; i < n; i++) {
        double t[2], y[2];
        t[0] = (in[2 * i] - L.cx) * ifx;
        t[1] = (in[2 * i + 1] - L.cy) * ify;
        if (forward ? poi_lens_eval(&L, t[0], t[1], y, NULL, NULL) : poi_lens_solve(&L, t, y)) {
            out[2 * i] = L.fx * y[0] + L.cx;
            out[2 * i + 1] = L.fy * y[1] + L.cy;
        } else {
            out[2 * i] = out[2 * i + 1] = (double)NAN;
            fails++;
        }
    }
    if (nfail)
        *nfail = fails;
    return fails ? PO_ENOCONVERGE : PO_OK;
}

po_status po_distort_points(const po_distortion *d, size_t n, const double *x, double *xd,
                            size_t *nfail)
{
    int fw = d && d->size >= sizeof(po_distortion) && d->model != PO_DIST_PHOTOGRAMMETRIC;
    return lens_points(d, n, x, xd, nfail, fw);
}

po_status po_undistort_points(const po_distortion *d, size_t n, const double *xd, double *x,
                              size_t *nfail)
{
    int fw = d && d->size >= sizeof(po_distortion) && d->model == PO_DIST_PHOTOGRAMMETRIC;
    return lens_points(d, n, xd, x, nfail, fw);
}
