/*
 * A lens model as the exchange format's correction grid (DE §3.1.2: P_a = dK · P with the
 * position-dependent Δx', Δy'), and a model fitted to a grid, each with the residual of the
 * conversion measured (include/porient/distortion_grid.h).
 */
#include <math.h>
#include <string.h>

#include "distortion_internal.h"
#include "internal.h"
#include "linalg.h"
#include "lm.h"
#include "porient/distortion_grid.h"
#include "porient/exchange.h"

static int grid_shape_ok(const po_grid *g)
{
    return g && g->d && g->nx >= 2 && g->ny >= 2 && g->nx <= PO_GRID_MAX &&
           g->ny <= PO_GRID_MAX && g->dx > 0.0 && g->dy > 0.0;
}

/* the model's Δ = x_a − x at the observed position xa (pixels or the file's units) */
static int model_delta(const poi_lens *L, const double xa[2], double delta[2])
{
    double t[2], y[2];
    t[0] = (xa[0] - L->cx) / L->fx;
    t[1] = (xa[1] - L->cy) / L->fy;
    if (L->forward_distorts) {
        if (!poi_lens_solve(L, t, y))
            return 0;
    } else if (!poi_lens_eval(L, t[0], t[1], y, NULL, NULL)) {
        return 0;
    }
    delta[0] = xa[0] - (L->fx * y[0] + L->cx);
    delta[1] = xa[1] - (L->fy * y[1] + L->cy);
    return 1;
}

po_status po_distortion_to_grid(const po_distortion *d, po_grid *grid, double residual[2])
{
    poi_lens L;
    size_t i, j, nt = 0;
    double emax = 0.0, esum = 0.0;
    po_status st;
    if (!d || !grid_shape_ok(grid))
        return PO_EINVAL;
    if (!isfinite(grid->x0) || !isfinite(grid->y0) || !isfinite(grid->dx) ||
        !isfinite(grid->dy))
        return PO_ENONFINITE;
    if ((st = poi_lens_set(d, &L)))
        return st;
    for (j = 0; j < grid->ny; j++)
        for (i = 0; i < grid->nx; i++) {
            double xa[2];
            xa[0] = grid->x0 + (double)i * grid->dx;
            xa[1] = grid->y0 + (double)j * grid->dy;
            if (!model_delta(&L, xa, grid->d + 2 * (grid->nx * j + i)))
                return PO_ENOCONVERGE;
        }
    /* the residual at the half-way points of the doubled lattice that are not nodes */
    for (j = 0; j + 1 < 2 * grid->ny; j++)
        for (i = 0; i + 1 < 2 * grid->nx; i++) {
            double xa[2], dm[2], dg[2], e;
            if (i % 2 == 0 && j % 2 == 0)
                continue;
            xa[0] = grid->x0 + 0.5 * (double)i * grid->dx;
            xa[1] = grid->y0 + 0.5 * (double)j * grid->dy;
            if (!model_delta(&L, xa, dm))
                return PO_ENOCONVERGE;
            if ((st = po_grid_eval(grid, xa[0], xa[1], dg)))
                return st;
            e = hypot(dm[0] - dg[0], dm[1] - dg[1]);
            emax = e > emax ? e : emax;
            esum += e * e;
            nt++;
        }
    if (residual) {
        residual[0] = emax;
        residual[1] = sqrt(esum / (double)nt);
    }
    return PO_OK;
}

/*
 * The pair of node k: the model's closed-form direction maps `in` to `target`, both
 * normalised. OpenCV/COLMAP: ideal x = x_a − Δ → observed x_a; photogrammetric: observed
 * x_a → ideal x_a − Δ.
 */
static void node_pair(const po_grid *g, const poi_lens *L, size_t k, double in[2],
                      double target[2])
{
    double xa = g->x0 + (double)(k % g->nx) * g->dx, ya = g->y0 + (double)(k / g->nx) * g->dy;
    double x = xa - g->d[2 * k], y = ya - g->d[2 * k + 1];
    double a0 = L->forward_distorts ? x : xa, a1 = L->forward_distorts ? y : ya;
    double b0 = L->forward_distorts ? xa : x, b1 = L->forward_distorts ? ya : y;
    in[0] = (a0 - L->cx) / L->fx, in[1] = (a1 - L->cy) / L->fy;
    target[0] = (b0 - L->cx) / L->fx, target[1] = (b1 - L->cy) / L->fy;
}

/*
 * The cost Σ r² of the node residuals in the grid's units and, with N and g not NULL, the
 * normal equations N = JᵀJ, g = −Jᵀr of the np parameters, each column scaled by s (the
 * r⁶ column of a model in millimetres is 10⁹ times the P1 column: scaled, the damping and
 * the solve see columns of one size). HUGE_VAL where the model has no value (b ≤ 0).
 */
static double fit_cost(const po_grid *g, const poi_lens *L, int model, int np,
                       const double *s, double *N, double *gr)
{
    size_t k, nn = g->nx * g->ny;
    double cost = 0.0;
    int i, j;
    if (N) {
        memset(N, 0, sizeof(double) * (size_t)(np * np));
        memset(gr, 0, sizeof(double) * (size_t)np);
    }
    for (k = 0; k < nn; k++) {
        double in[2], t[2], f[2], D[2 * POI_NSLOT], w[2];
        int row;
        node_pair(g, L, k, in, t);
        if (!poi_lens_eval(L, in[0], in[1], f, NULL, D))
            return (double)HUGE_VAL;
        w[0] = L->fx, w[1] = L->fy; /* residuals in the grid's units */
        for (row = 0; row < 2; row++) {
            double jr[8], r = w[row] * (f[row] - t[row]);
            cost += r * r;
            if (!N)
                continue;
            for (i = 0; i < np; i++)
                jr[i] = w[row] * D[POI_NSLOT * row + poi_lens_slot(model, i)] * s[i];
            for (i = 0; i < np; i++) {
                gr[i] -= jr[i] * r;
                for (j = 0; j < np; j++)
                    N[np * i + j] += jr[i] * jr[j];
            }
        }
    }
    return cost;
}

/* the fit's Levenberg–Marquardt constants: linear models converge in the first steps
 * (λ falls by 10 per step from 1e-6), the rational ones need damping: near the identity
 * k1 and k4 act alike (x r² and −x r²) */
static const poi_lm_policy FIT_LM = {
    1e-6,         /* lambda0 */
    10.0, 10.0,   /* up, down */
    1e12, 1e-14,  /* cap, floor */
    1, 0,         /* floor_clamps, max_tries */
    200, 0,       /* max_iter, accept_equal */
    1e-15,        /* rel_tol */
    0.0, 1.0, 0,  /* damp_add, damp_zero, damp_mul */
    PO_OK         /* a singular damped system: raise λ */
};

/* LM on the parameters of the model in L (from zero); PO_OK with L->c fitted */
static po_status fit_lm(const po_grid *g, poi_lens *L, int model, int np)
{
    double work[POI_LM_WORK(8)], s[8], trialc[POI_NSLOT], N0[64], g0[8];
    poi_lm lm;
    int i;
    for (i = 0; i < np; i++)
        s[i] = 1.0;
    if (!(fit_cost(g, L, model, np, s, N0, g0) < (double)HUGE_VAL))
        return PO_ENOCONVERGE;
    for (i = 0; i < np; i++) {
        if (!(N0[np * i + i] > 0.0))
            return PO_EDEGENERATE; /* a parameter no node sees */
        s[i] = 1.0 / sqrt(N0[np * i + i]);
    }
    poi_lm_start(&lm, &FIT_LM, np, work, fit_cost(g, L, model, np, s, NULL, NULL));
    for (;;) {
        int rq = poi_lm_next(&lm);
        if (rq == POI_LM_LINEARIZE) {
            fit_cost(g, L, model, np, s, lm.N, lm.g);
        } else if (rq == POI_LM_TRIAL) {
            poi_lens T = *L;
            for (i = 0; i < np; i++)
                T.c[poi_lens_slot(model, i)] += s[i] * lm.delta[i];
            memcpy(trialc, T.c, sizeof trialc);
            lm.trial = fit_cost(g, &T, model, np, s, NULL, NULL);
        } else if (rq == POI_LM_ACCEPT) {
            memcpy(L->c, trialc, sizeof trialc);
        } else {
            break;
        }
    }
    if (lm.status != PO_OK)
        return lm.status == PO_ENONFINITE ? PO_ENOCONVERGE : lm.status;
    return lm.stop == POI_LM_MAX_ITER ? PO_ENOCONVERGE : PO_OK;
}

#define FIT_RANK 1e-14 /* smallest pivot² of the unit-diagonal normal matrix: full rank */

/* 1 if the normal matrix at the fit is singular to working precision (a parameter that a
 * combination of the others reproduces at every node: no value of it is the grid's) */
static int fit_degenerate(const po_grid *g, const poi_lens *L, int model, int np)
{
    double N[64], gr[8], s[8];
    int i, j;
    for (i = 0; i < np; i++)
        s[i] = 1.0;
    fit_cost(g, L, model, np, s, N, gr);
    for (i = 0; i < np; i++)
        if (!(N[np * i + i] > 0.0))
            return 1;
    for (i = 0; i < np; i++)
        s[i] = 1.0 / sqrt(N[np * i + i]);
    for (i = 0; i < np; i++)
        for (j = 0; j < np; j++)
            N[np * i + j] *= s[i] * s[j];
    if (!poi_cholesky(np, N))
        return 1;
    for (i = 0; i < np; i++)
        if (!(N[np * i + i] * N[np * i + i] > FIT_RANK))
            return 1;
    return 0;
}

po_status po_distortion_from_grid(const po_grid *grid, po_distortion *d, double residual[2])
{
    poi_lens L;
    po_distortion out;
    size_t k, nn;
    double emax = 0.0, esum = 0.0;
    int np, i;
    po_status st;
    if (!d || !grid_shape_ok(grid) || d->size < sizeof(po_distortion))
        return PO_EINVAL;
    nn = grid->nx * grid->ny;
    if (!isfinite(grid->x0) || !isfinite(grid->y0) || !isfinite(grid->dx) ||
        !isfinite(grid->dy) || !poi_finite(grid->d, 2 * nn))
        return PO_ENONFINITE;
    np = po_distortion_nparams(d->model);
    if (np <= 0)
        return PO_EINVAL;
    out = *d;
    memset(out.p, 0, sizeof out.p);
    if ((st = poi_lens_set(&out, &L)))
        return st;
    if (2 * nn < (size_t)np)
        return PO_ETOOFEW;

    if ((st = fit_lm(grid, &L, d->model, np)))
        return st;
    /* a fit of a model that no node determines (a parameter's column ∝ another's) */
    if (fit_degenerate(grid, &L, d->model, np))
        return PO_EDEGENERATE;
    for (i = 0; i < np; i++)
        out.p[i] = L.c[poi_lens_slot(d->model, i)];
    if (!poi_finite(out.p, (size_t)np))
        return PO_ENOCONVERGE;
    /* the residual of the conversion: the fitted model's Δ against the grid's, at the nodes */
    if ((st = poi_lens_set(&out, &L)))
        return st;
    for (k = 0; k < nn; k++) {
        double xa[2], dm[2], e;
        xa[0] = grid->x0 + (double)(k % grid->nx) * grid->dx;
        xa[1] = grid->y0 + (double)(k / grid->nx) * grid->dy;
        if (!model_delta(&L, xa, dm))
            return PO_ENOCONVERGE;
        e = hypot(dm[0] - grid->d[2 * k], dm[1] - grid->d[2 * k + 1]);
        emax = e > emax ? e : emax;
        esum += e * e;
    }
    if (residual) {
        residual[0] = emax;
        residual[1] = sqrt(esum / (double)nn);
    }
    *d = out;
    return PO_OK;
}
