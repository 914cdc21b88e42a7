/*
 * One Levenberg–Marquardt loop for the refinements of the library (po_refine_projection,
 * the robust E refit, the algebraic and Euclidean trifocal estimates, the trifocal bundle):
 * the damping λ (start, up and down factors, cap, floor), the acceptance test and the
 * stopping rule live here once; each caller states its own constants in a poi_lm_policy.
 *
 * Reverse communication (as MINPACK's and ARPACK's drivers): the caller runs
 *
 *     poi_lm lm;
 *     poi_lm_start(&lm, &POLICY, n, work, cost);
 *     for (;;) {
 *         int rq = poi_lm_next(&lm);
 *         if (rq == POI_LM_LINEARIZE) ...     at the current state: lm.N, lm.g (dense)
 *         else if (rq == POI_LM_TRIAL) ...    the state moved by lm.delta: lm.trial = cost
 *         else if (rq == POI_LM_ACCEPT) ...   the trial state becomes the current one
 *         else break;                         POI_LM_DONE: lm.status, lm.stop, lm.iter
 *     }
 *
 * rather than passing callbacks: the problem's code stays in the caller's frame with its
 * locals, a failure of the problem is a plain return, and tools/stack-usage.sh, which
 * cannot follow a call through a pointer, still sees every frame of the chain.
 *
 * Dense mode (work ≠ NULL): at LINEARIZE the caller writes the normal equations
 * N = JᵀJ (n×n, row-major) and g = −Jᵀr; the driver solves (N + λ D + w x xᵀ) δ = g by
 * poi_solve, D = diag(N) (policy damp_add, damp_zero, damp_mul), the last term only with
 * a gauge (lm.gauge = x, a unit parameter vector of fixed norm along which the cost does
 * not change: w = tr N keeps the system regular and penalises a step along x; the caller
 * renormalises the trial state). Own mode (work = NULL): the caller solves the damped
 * system itself at TRIAL with lm.lambda (the bundle's Schur complement) and reports a
 * failed solve as lm.trial = HUGE_VAL.
 *
 * A trial cost that is not finite is a rejected step (λ rises); the loop is bounded by
 * max_iter linearisations and, per iteration, by cap or max_tries.
 */
#ifndef PORIENT_LA_LM_H
#define PORIENT_LA_LM_H

#include "porient/common.h"

/* the relative decrease of the cost below which a step counts as none: the minimum to
 * double precision (the rel_tol of the policies that iterate to convergence) */
#define POI_LM_REL_TOL 1e-12
/* the lowest λ of the policies that decrease it to a floor: λ D_kk then changes a step
 * by about 1e-12, below what the cost can show (its rounding is ~1e-16 relative) */
#define POI_LM_LAMBDA_FLOOR 1e-12
/* damp_add / damp_zero of the dense policies: a flat direction (N_kk = 0) still gets a
 * regular damped system, a 1e-12 shift of N_kk changes no step that the data determine */
#define POI_LM_DAMP_FLAT 1e-12

typedef struct poi_lm_policy {
    double lambda0;   /* first damping */
    double up;        /* λ ← λ up after a rejected step (> 1) */
    double down;      /* λ ← λ / down after an accepted one (≥ 1) */
    double cap;       /* stop (no descent) once λ > cap; HUGE_VAL: only max_tries */
    double floor;     /* lowest λ reached by decreasing, see floor_clamps */
    int floor_clamps; /* 1: λ ← max(λ / down, floor); 0: λ ← λ / down while λ > floor */
    int max_tries;    /* rejected steps per iteration before stopping, 0: only cap */
    int max_iter;     /* linearisations (each ends accepted or stops the loop) */
    int accept_equal; /* 1: a step keeping the cost equal is taken; 0: it must decrease */
    double rel_tol;   /* stop after a step decreasing the cost by ≤ rel_tol · cost */
    double damp_add;  /* dense: D_kk = N_kk + damp_add where N_kk > 0, */
    double damp_zero; /*        damp_zero where N_kk ≤ 0 */
    int damp_mul;     /* dense: 1: N_kk (1 + λ) instead (Marquardt's form; it rounds
                       * differently from N_kk + λ N_kk, and results follow the rounding) */
    po_status singular; /* dense: poi_solve failed: PO_OK raise λ, else stop with this */
} poi_lm_policy;

enum { POI_LM_LINEARIZE = 1, POI_LM_TRIAL, POI_LM_ACCEPT, POI_LM_DONE };

/* why the loop stopped (lm.stop) */
enum {
    POI_LM_CONVERGED = 1, /* an accepted step decreased the cost by ≤ rel_tol · cost */
    POI_LM_NO_DESCENT,    /* λ above cap or max_tries rejected: at the minimum */
    POI_LM_MAX_ITER,      /* max_iter linearisations */
    POI_LM_ZERO_COST,     /* the cost is 0 */
    POI_LM_FAILED         /* status ≠ PO_OK: bad input, a non-finite start, singular */
};

typedef struct poi_lm {
    const poi_lm_policy *pol;
    int n;
    double *N, *g, *A, *delta; /* dense: n×n, n, n×n scratch, n (in work); own: NULL */
    const double *gauge;       /* dense, optional: the unit vector x of the gauge */
    double lambda;             /* the damping of the step asked for at TRIAL */
    double cost;               /* the cost of the current state */
    double trial;              /* set by the caller at TRIAL: the cost of the trial state */
    int iter;                  /* accepted steps */
    int tries;                 /* rejected steps in this iteration */
    int stop;                  /* POI_LM_CONVERGED, ... once DONE */
    int state;
    po_status status;          /* once DONE: PO_OK, PO_EINVAL, PO_ENONFINITE, singular */
} poi_lm;

/* doubles of work for n parameters in dense mode: N, g, A, delta */
#define POI_LM_WORK(n) (2 * (n) * (n) + 2 * (n))

/*
 * Starts the loop from a state of cost `cost` (≥ 0, finite, else DONE with
 * PO_ENONFINITE), n parameters (1 ≤ n ≤ POI_MAXN in dense mode), work POI_LM_WORK(n)
 * doubles or NULL (own mode). A NULL lm does nothing; a NULL or unusable policy (up ≤ 1,
 * down < 1, λ0 ≤ 0, max_iter < 0, neither a finite cap nor max_tries) makes the first
 * poi_lm_next return DONE with PO_EINVAL.
 */
void poi_lm_start(poi_lm *lm, const poi_lm_policy *pol, int n, double *work, double cost);

/* the next request to the caller (POI_LM_LINEARIZE, _TRIAL, _ACCEPT, _DONE); DONE again
 * after DONE, and for a NULL lm */
int poi_lm_next(poi_lm *lm);

#endif
