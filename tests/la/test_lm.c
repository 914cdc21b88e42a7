/*
 * Tests of the Levenberg–Marquardt driver src/la/lm.c (internal: links the static library
 * and includes src/). Problems with known answers: Rosenbrock's valley, a linear least
 * squares problem (one undamped step is the exact solution), arctan (the Gauss–Newton step
 * overshoots: the damping must rise), the unit null vector of a matrix (the gauge); the
 * policy knobs (floor styles, max_tries, accept_equal, singular); bad input.
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <string.h>

#include <cmocka.h>

#include "la/lm.h"
#include "linalg.h"

#define MAXR 8
#define MAXP 4

/* a small least-squares problem: m residuals r(x) and their Jacobian (m×n, row-major) */
typedef struct problem {
    int n, m;
    void (*res)(const struct problem *pb, const double *x, double *r, double *J);
    const double *A, *b; /* the linear problem */
} problem;

static double cost_of(const problem *pb, const double *x)
{
    double r[MAXR], c = 0.0;
    int i;
    pb->res(pb, x, r, NULL);
    for (i = 0; i < pb->m; i++)
        c += r[i] * r[i];
    return c;
}

/* the counts of one run */
typedef struct run {
    int lin, trials, accepts, rejects, max_lambda_rises;
    double lambda_max;
} run;

/* the caller's side of the loop in dense mode, with x renormalised after a step if gauge */
static void solve(const problem *pb, const poi_lm_policy *pol, double *x, int gauge,
                  poi_lm *lm, run *rn)
{
    double work[POI_LM_WORK(MAXP)], xt[MAXP];
    int rq, i, j, k;
    memset(rn, 0, sizeof *rn);
    poi_lm_start(lm, pol, pb->n, work, cost_of(pb, x));
    if (gauge)
        lm->gauge = x;
    rn->lambda_max = lm->lambda;
    while ((rq = poi_lm_next(lm)) != POI_LM_DONE) {
        if (rq == POI_LM_LINEARIZE) {
            double r[MAXR], J[MAXR * MAXP];
            rn->lin++;
            pb->res(pb, x, r, J);
            for (i = 0; i < pb->n; i++) {
                lm->g[i] = 0.0;
                for (k = 0; k < pb->m; k++)
                    lm->g[i] -= J[k * pb->n + i] * r[k];
                for (j = 0; j < pb->n; j++) {
                    double v = 0.0;
                    for (k = 0; k < pb->m; k++)
                        v += J[k * pb->n + i] * J[k * pb->n + j];
                    lm->N[pb->n * i + j] = v;
                }
            }
        } else if (rq == POI_LM_TRIAL) {
            rn->trials++;
            if (lm->lambda > rn->lambda_max)
                rn->lambda_max = lm->lambda;
            for (i = 0; i < pb->n; i++)
                xt[i] = x[i] + lm->delta[i];
            if (gauge) {
                double s = 0.0;
                for (i = 0; i < pb->n; i++)
                    s += xt[i] * xt[i];
                for (i = 0; i < pb->n; i++)
                    xt[i] /= sqrt(s);
            }
            lm->trial = cost_of(pb, xt);
        } else {
            rn->accepts++;
            memcpy(x, xt, sizeof(double) * (size_t)pb->n);
        }
    }
    rn->rejects = rn->trials - rn->accepts;
}

static const poi_lm_policy BASIC = {
    .lambda0 = 1e-3, .up = 10.0, .down = 10.0, .cap = 1e12, .floor = 1e-12,
    .floor_clamps = 1, .max_iter = 200, .rel_tol = 1e-15, .singular = PO_OK};

/* Rosenbrock: r = (1 − x, 10 (y − x²)), minimum 0 at (1, 1) */
static void rosen(const problem *pb, const double *x, double *r, double *J)
{
    (void)pb;
    r[0] = 1.0 - x[0];
    r[1] = 10.0 * (x[1] - x[0] * x[0]);
    if (J) {
        J[0] = -1.0; J[1] = 0.0;
        J[2] = -20.0 * x[0]; J[3] = 10.0;
    }
}

static void test_rosenbrock(void **state)
{
    problem pb = {2, 2, rosen, NULL, NULL};
    double x[2] = {-1.2, 1.0};
    poi_lm lm;
    run rn;
    (void)state;
    solve(&pb, &BASIC, x, 0, &lm, &rn);
    assert_int_equal(lm.status, PO_OK);
    assert_true(fabs(x[0] - 1.0) < 1e-10);
    assert_true(fabs(x[1] - 1.0) < 1e-10);
    assert_true(lm.cost < 1e-20);
    assert_true(lm.iter > 5 && lm.iter < 200); /* the valley takes a few dozen steps */
    assert_true(lm.stop == POI_LM_ZERO_COST || lm.stop == POI_LM_CONVERGED ||
                lm.stop == POI_LM_NO_DESCENT);
    assert_int_equal(rn.accepts, lm.iter);
}

/* r = A x − b, 4 residuals, 3 parameters */
static void linear(const problem *pb, const double *x, double *r, double *J)
{
    int i, j;
    for (i = 0; i < pb->m; i++) {
        r[i] = -pb->b[i];
        for (j = 0; j < pb->n; j++) {
            r[i] += pb->A[pb->n * i + j] * x[j];
            if (J)
                J[pb->n * i + j] = pb->A[pb->n * i + j];
        }
    }
}

static void test_linear_one_step(void **state)
{
    /* A = [1 0 0; 0 2 0; 0 0 3; 1 1 1], b = (1, 4, 9, 7): AᵀA x = Aᵀb gives x = (1, 2, 3)
     * up to the residual of the 4th row, solved here by poi_solve on the normal equations */
    static const double A[12] = {1, 0, 0, 0, 2, 0, 0, 0, 3, 1, 1, 1};
    static const double b[4] = {1, 4, 9, 7.5};
    problem pb = {3, 4, linear, A, b};
    poi_lm_policy pol = BASIC;
    double x[3] = {10, -10, 5}, N[9], g[3];
    poi_lm lm;
    run rn;
    int i, j, k;
    (void)state;
    for (i = 0; i < 3; i++) { /* the exact answer */
        g[i] = 0.0;
        for (k = 0; k < 4; k++)
            g[i] += A[3 * k + i] * b[k];
        for (j = 0; j < 3; j++) {
            N[3 * i + j] = 0.0;
            for (k = 0; k < 4; k++)
                N[3 * i + j] += A[3 * k + i] * A[3 * k + j];
        }
    }
    assert_int_equal(poi_solve(3, N, g), PO_OK);
    pol.lambda0 = 1e-300; /* no damping to speak of: one Gauss–Newton step */
    pol.floor = 1e-300;
    pol.max_iter = 1;
    solve(&pb, &pol, x, 0, &lm, &rn);
    assert_int_equal(lm.status, PO_OK);
    assert_int_equal(lm.iter, 1);
    assert_int_equal(rn.lin, 1);
    assert_int_equal(rn.trials, 1);
    assert_int_equal(lm.stop, POI_LM_MAX_ITER);
    for (i = 0; i < 3; i++)
        assert_true(fabs(x[i] - g[i]) < 1e-12 * fabs(g[i]));
    /* a second iteration cannot decrease the cost any more: converged */
    pol.max_iter = 10;
    solve(&pb, &pol, x, 0, &lm, &rn);
    assert_true(lm.stop == POI_LM_CONVERGED || lm.stop == POI_LM_NO_DESCENT);
    assert_true(lm.iter <= 1);
}

/* r = atan(x): Gauss–Newton from |x| > 1.39 overshoots and diverges */
static void arctan(const problem *pb, const double *x, double *r, double *J)
{
    (void)pb;
    r[0] = atan(x[0]);
    if (J)
        J[0] = 1.0 / (1.0 + x[0] * x[0]);
}

static void test_damping_rises(void **state)
{
    problem pb = {1, 1, arctan, NULL, NULL};
    poi_lm_policy pol = BASIC;
    double x[1] = {3.0};
    poi_lm lm;
    run rn;
    (void)state;
    pol.lambda0 = 1e-6;
    solve(&pb, &pol, x, 0, &lm, &rn);
    assert_int_equal(lm.status, PO_OK);
    assert_true(rn.rejects > 0);
    assert_true(rn.lambda_max >= 10.0 * pol.lambda0);
    assert_true(fabs(x[0]) < 1e-8);
}

/* r = M x / ‖x‖: its minimum on the sphere is the eigenvector of MᵀM of the smallest
 * eigenvalue; the cost does not change along x, the gauge */
static void rayleigh(const problem *pb, const double *x, double *r, double *J)
{
    double s = sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]);
    int i, j, k;
    for (i = 0; i < pb->m; i++) {
        r[i] = 0.0;
        for (j = 0; j < 3; j++)
            r[i] += pb->A[3 * i + j] * x[j] / s;
    }
    if (J) /* J = M (I − u uᵀ) / s, u = x / s */
        for (i = 0; i < pb->m; i++)
            for (j = 0; j < 3; j++) {
                double v = pb->A[3 * i + j];
                for (k = 0; k < 3; k++)
                    v -= pb->A[3 * i + k] * x[k] * x[j] / (s * s);
                J[3 * i + j] = v / s;
            }
}

static void test_gauge(void **state)
{
    static const double M[9] = {3, 0, 0, 0, 2, 0, 0, 0, 0.5};
    problem pb = {3, 3, rayleigh, M, NULL};
    double x[3] = {0.5, 0.5, 0.7071067811865476};
    poi_lm lm;
    run rn;
    (void)state;
    solve(&pb, &BASIC, x, 1, &lm, &rn);
    assert_int_equal(lm.status, PO_OK);
    assert_true(fabs(fabs(x[2]) - 1.0) < 1e-8);
    assert_true(fabs(lm.cost - 0.25) < 1e-12);
}

/* own mode: the caller solves (here 1D Newton on (x − 2)², damped by hand) */
static void test_own_mode(void **state)
{
    poi_lm lm;
    double x = 10.0, xt = 0.0;
    int rq, lin = 0;
    (void)state;
    poi_lm_start(&lm, &BASIC, 1, NULL, (x - 2) * (x - 2));
    assert_null(lm.N);
    while ((rq = poi_lm_next(&lm)) != POI_LM_DONE) {
        if (rq == POI_LM_LINEARIZE)
            lin++;
        else if (rq == POI_LM_TRIAL) {
            xt = x - (x - 2) / (1.0 + lm.lambda);
            lm.trial = (xt - 2) * (xt - 2);
        } else
            x = xt;
    }
    assert_int_equal(lm.status, PO_OK);
    assert_true(fabs(x - 2.0) < 1e-10);
    assert_true(lin >= 1);
}

/* a trial cost that never decreases: the loop ends by cap or by max_tries */
static void test_no_descent(void **state)
{
    poi_lm_policy pol = BASIC;
    poi_lm lm;
    int rq, trials = 0;
    (void)state;
    pol.cap = HUGE_VAL;
    pol.max_tries = 6;
    poi_lm_start(&lm, &pol, 1, NULL, 1.0);
    while ((rq = poi_lm_next(&lm)) != POI_LM_DONE)
        if (rq == POI_LM_TRIAL) {
            trials++;
            lm.trial = 2.0;
        }
    assert_int_equal(trials, 6);
    assert_int_equal(lm.stop, POI_LM_NO_DESCENT);
    assert_int_equal(lm.status, PO_OK);
    /* by cap: λ = 1e-3 … 1e12 tried, 16 trials */
    pol.cap = 1e12;
    pol.max_tries = 0;
    trials = 0;
    poi_lm_start(&lm, &pol, 1, NULL, 1.0);
    while ((rq = poi_lm_next(&lm)) != POI_LM_DONE)
        if (rq == POI_LM_TRIAL) {
            trials++;
            lm.trial = NAN; /* NaN: a rejected step, never a loop */
        }
    assert_int_equal(trials, 16);
    assert_int_equal(lm.stop, POI_LM_NO_DESCENT);
    assert_int_equal(lm.iter, 0);
}

/* accept_equal, the floor styles, rel_tol */
static void test_policy(void **state)
{
    poi_lm_policy pol = BASIC;
    poi_lm lm;
    int rq, k;
    (void)state;
    /* an equal cost: rejected by default, taken with accept_equal (then converged) */
    for (k = 0; k < 2; k++) {
        int accepts = 0;
        pol.accept_equal = k;
        pol.max_tries = 3;
        pol.cap = HUGE_VAL;
        poi_lm_start(&lm, &pol, 1, NULL, 1.0);
        while ((rq = poi_lm_next(&lm)) != POI_LM_DONE) {
            if (rq == POI_LM_TRIAL)
                lm.trial = 1.0;
            else if (rq == POI_LM_ACCEPT)
                accepts++;
        }
        assert_int_equal(accepts, k);
        assert_int_equal(lm.stop, k ? POI_LM_CONVERGED : POI_LM_NO_DESCENT);
    }
    /* the floors: a cost halving every step, λ0 = 1e-3, floor 1.5e-5 */
    for (k = 0; k < 2; k++) {
        double c = 1.0;
        pol = BASIC;
        pol.floor = 1.5e-5;
        pol.floor_clamps = k;
        pol.max_iter = 5;
        poi_lm_start(&lm, &pol, 1, NULL, c);
        while ((rq = poi_lm_next(&lm)) != POI_LM_DONE)
            if (rq == POI_LM_TRIAL)
                lm.trial = c / 2;
            else if (rq == POI_LM_ACCEPT)
                c /= 2;
        assert_int_equal(lm.iter, 5);
        assert_int_equal(lm.stop, POI_LM_MAX_ITER);
        /* clamp: 1e-4, 1.5e-5, 1.5e-5, …; skip: 1e-4, 1e-5 (one step below), 1e-5, … */
        if (k)
            assert_true(lm.lambda == 1.5e-5);
        else
            assert_true(fabs(lm.lambda - 1e-5) < 1e-18);
    }
    /* rel_tol: a decrease of 1 % stops a loop with rel_tol 0.05 after one step */
    pol = BASIC;
    pol.rel_tol = 0.05;
    poi_lm_start(&lm, &pol, 1, NULL, 1.0);
    while ((rq = poi_lm_next(&lm)) != POI_LM_DONE)
        if (rq == POI_LM_TRIAL)
            lm.trial = 0.99;
    assert_int_equal(lm.iter, 1);
    assert_int_equal(lm.stop, POI_LM_CONVERGED);
    assert_true(lm.cost == 0.99);
}

/* a singular damped system (N = 0, damp_zero = 0): the policy's status, or more damping */
static void test_singular(void **state)
{
    poi_lm_policy pol = BASIC;
    double work[POI_LM_WORK(2)];
    poi_lm lm;
    int rq, trials = 0, k;
    (void)state;
    for (k = 0; k < 2; k++) {
        pol.singular = k ? PO_OK : PO_EDEGENERATE;
        poi_lm_start(&lm, &pol, 2, work, 1.0);
        while ((rq = poi_lm_next(&lm)) != POI_LM_DONE)
            if (rq == POI_LM_LINEARIZE) {
                memset(lm.N, 0, sizeof(double) * 4);
                lm.g[0] = lm.g[1] = 1.0;
            } else if (rq == POI_LM_TRIAL)
                trials++;
        assert_int_equal(trials, 0);
        if (k) {
            assert_int_equal(lm.status, PO_OK);
            assert_int_equal(lm.stop, POI_LM_NO_DESCENT);
            assert_true(lm.lambda > pol.cap);
        } else {
            assert_int_equal(lm.status, PO_EDEGENERATE);
            assert_int_equal(lm.stop, POI_LM_FAILED);
        }
    }
}

static int requests(poi_lm *lm)
{
    int n = 0;
    while (poi_lm_next(lm) != POI_LM_DONE)
        n++;
    return n;
}

static void test_bad_input(void **state)
{
    poi_lm_policy pol = BASIC;
    double work[POI_LM_WORK(POI_MAXN + 1)];
    poi_lm lm;
    (void)state;
    poi_lm_start(NULL, &pol, 1, NULL, 1.0); /* nothing happens */
    assert_int_equal(poi_lm_next(NULL), POI_LM_DONE);
    poi_lm_start(&lm, NULL, 1, NULL, 1.0);
    assert_int_equal(requests(&lm), 0);
    assert_int_equal(lm.status, PO_EINVAL);
    assert_int_equal(poi_lm_next(&lm), POI_LM_DONE); /* DONE again */
    poi_lm_start(&lm, &pol, 0, NULL, 1.0);
    assert_int_equal(requests(&lm), 0);
    assert_int_equal(lm.status, PO_EINVAL);
    poi_lm_start(&lm, &pol, POI_MAXN + 1, work, 1.0);
    assert_int_equal(requests(&lm), 0);
    assert_int_equal(lm.status, PO_EINVAL);
    pol.up = 1.0;
    poi_lm_start(&lm, &pol, 1, NULL, 1.0);
    assert_int_equal(requests(&lm), 0);
    assert_int_equal(lm.status, PO_EINVAL);
    pol = BASIC;
    pol.cap = HUGE_VAL; /* and no max_tries: could raise λ for ever */
    poi_lm_start(&lm, &pol, 1, NULL, 1.0);
    assert_int_equal(requests(&lm), 0);
    assert_int_equal(lm.status, PO_EINVAL);
    pol = BASIC;
    pol.max_iter = -1;
    poi_lm_start(&lm, &pol, 1, NULL, 1.0);
    assert_int_equal(requests(&lm), 0);
    assert_int_equal(lm.status, PO_EINVAL);
    /* zero iterations: done at once, the start kept */
    pol.max_iter = 0;
    poi_lm_start(&lm, &pol, 1, NULL, 1.0);
    assert_int_equal(requests(&lm), 0);
    assert_int_equal(lm.status, PO_OK);
    assert_int_equal(lm.stop, POI_LM_MAX_ITER);
    /* a start that is not finite, or negative */
    poi_lm_start(&lm, &BASIC, 1, NULL, NAN);
    assert_int_equal(requests(&lm), 0);
    assert_int_equal(lm.status, PO_ENONFINITE);
    poi_lm_start(&lm, &BASIC, 1, NULL, HUGE_VAL);
    assert_int_equal(requests(&lm), 0);
    assert_int_equal(lm.status, PO_ENONFINITE);
    poi_lm_start(&lm, &BASIC, 1, NULL, -1.0);
    assert_int_equal(requests(&lm), 0);
    assert_int_equal(lm.status, PO_ENONFINITE);
    /* a zero cost: nothing to do */
    poi_lm_start(&lm, &BASIC, 1, NULL, 0.0);
    assert_int_equal(requests(&lm), 0);
    assert_int_equal(lm.status, PO_OK);
    assert_int_equal(lm.stop, POI_LM_ZERO_COST);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_rosenbrock),   cmocka_unit_test(test_linear_one_step),
        cmocka_unit_test(test_damping_rises), cmocka_unit_test(test_gauge),
        cmocka_unit_test(test_own_mode),      cmocka_unit_test(test_no_descent),
        cmocka_unit_test(test_policy),        cmocka_unit_test(test_singular),
        cmocka_unit_test(test_bad_input),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
