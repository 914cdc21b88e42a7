/*
 * The Levenberg–Marquardt loop of lm.h: a state machine, one request to the caller per
 * poi_lm_next. Per iteration: LINEARIZE once, then TRIAL steps of rising damping until one
 * is accepted (ACCEPT) or the damping gives up (no descent: the minimum within the
 * precision of the cost).
 */
#include <math.h>
#include <string.h>

#include "lm.h"
#include "linalg.h"

enum { S_START, S_ITER, S_TRY, S_JUDGE, S_ACCEPTED, S_DONE };

void poi_lm_start(poi_lm *lm, const poi_lm_policy *pol, int n, double *work, double cost)
{
    if (!lm)
        return;
    memset(lm, 0, sizeof *lm);
    lm->pol = pol;
    lm->n = n;
    if (work) {
        lm->N = work;
        lm->A = work + n * n;
        lm->g = work + 2 * n * n;
        lm->delta = work + 2 * n * n + n;
    }
    lm->lambda = pol ? pol->lambda0 : 0.0;
    lm->cost = cost;
    lm->state = S_START;
}

static int done(poi_lm *lm, int stop, po_status st)
{
    lm->stop = stop;
    lm->status = st;
    lm->state = S_DONE;
    return POI_LM_DONE;
}

static int policy_ok(const poi_lm_policy *p, int n, int dense)
{
    return p && p->up > 1.0 && p->down >= 1.0 && p->lambda0 > 0.0 && p->max_iter >= 0 &&
           p->max_tries >= 0 && (isfinite(p->cap) || p->max_tries > 0) && n >= 1 &&
           (!dense || n <= POI_MAXN);
}

/* the damped system (N + λ D + w x xᵀ) δ = g, row by row: the damping, then the gauge
 * term (in this order: bit for bit the loops it replaced); 0 if singular */
static int dense_step(poi_lm *lm)
{
    const poi_lm_policy *p = lm->pol;
    const int n = lm->n;
    /* restrict: the four arrays are disjoint parts of work (and the caller's gauge), which
     * lets the compiler keep the row loops in registers */
    double *restrict A = lm->A, *restrict d = lm->delta;
    const double *restrict N = lm->N, *restrict x = lm->gauge;
    double w = 0.0;
    int k, j;
    if (x)
        for (k = 0; k < n; k++)
            w += N[(n + 1) * k];
    memcpy(A, N, sizeof(double) * (size_t)(n * n));
    memcpy(d, lm->g, sizeof(double) * (size_t)n);
    for (k = 0; k < n; k++) {
        double nkk = N[(n + 1) * k];
        if (p->damp_mul)
            A[(n + 1) * k] *= 1.0 + lm->lambda;
        else
            A[(n + 1) * k] += lm->lambda * (nkk > 0.0 ? nkk + p->damp_add : p->damp_zero);
        if (x) { /* by four: half the instructions of the plain loop of unknown length */
            const double wx = w * x[k];
            double *a = A + n * k;
            for (j = 0; j + 3 < n; j += 4) {
                a[j] += wx * x[j];
                a[j + 1] += wx * x[j + 1];
                a[j + 2] += wx * x[j + 2];
                a[j + 3] += wx * x[j + 3];
            }
            for (; j < n; j++)
                a[j] += wx * x[j];
        }
    }
    return poi_solve(n, A, d) == PO_OK;
}

/* a rejected step: more damping, or the end */
static int reject(poi_lm *lm)
{
    const poi_lm_policy *p = lm->pol;
    lm->lambda *= p->up;
    lm->tries++;
    if (lm->lambda > p->cap || (p->max_tries && lm->tries >= p->max_tries))
        return 0;
    return 1;
}

int poi_lm_next(poi_lm *lm)
{
    const poi_lm_policy *p;
    if (!lm || lm->state == S_DONE)
        return POI_LM_DONE;
    p = lm->pol;
    for (;;)
        switch (lm->state) {
        case S_START:
            if (!policy_ok(p, lm->n, lm->N != NULL))
                return done(lm, POI_LM_FAILED, PO_EINVAL);
            if (!isfinite(lm->cost) || lm->cost < 0.0)
                return done(lm, POI_LM_FAILED, PO_ENONFINITE);
            lm->state = S_ITER;
            break;
        case S_ITER:
            if (lm->cost == 0.0)
                return done(lm, POI_LM_ZERO_COST, PO_OK);
            if (lm->iter >= p->max_iter)
                return done(lm, POI_LM_MAX_ITER, PO_OK);
            lm->tries = 0;
            lm->state = S_TRY;
            return POI_LM_LINEARIZE;
        case S_TRY:
            if (lm->N && !dense_step(lm)) {
                if (p->singular != PO_OK)
                    return done(lm, POI_LM_FAILED, p->singular);
                if (!reject(lm))
                    return done(lm, POI_LM_NO_DESCENT, PO_OK);
                break;
            }
            lm->trial = HUGE_VAL;
            lm->state = S_JUDGE;
            return POI_LM_TRIAL;
        case S_JUDGE:
            /* NaN compares false: a rejected step */
            if (p->accept_equal ? lm->trial <= lm->cost : lm->trial < lm->cost) {
                lm->state = S_ACCEPTED;
                return POI_LM_ACCEPT;
            }
            if (!reject(lm))
                return done(lm, POI_LM_NO_DESCENT, PO_OK);
            lm->state = S_TRY;
            break;
        case S_ACCEPTED: {
            double old = lm->cost;
            lm->iter++;
            lm->cost = lm->trial;
            if (p->floor_clamps)
                lm->lambda = fmax(lm->lambda / p->down, p->floor);
            else if (lm->lambda > p->floor)
                lm->lambda /= p->down;
            if (old - lm->cost <= p->rel_tol * old)
                return done(lm, POI_LM_CONVERGED, PO_OK);
            lm->state = S_ITER;
            break;
        }
        default:
            return done(lm, POI_LM_FAILED, PO_EINVAL);
        }
}
