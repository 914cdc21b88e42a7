/* Scenes, the VGG loader and the no-malloc workspace shared by the tests of the robust engine
and its built-in models. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "porient.h"
#include "testutil.h"
#include "models_fixtures.h"

/*
 * Recall and precision of the marks. Recall: of the true inliers well inside the threshold
 * (residual under the TRUE model ≤ 0.8 t) at least 99% must be marked — near t the marks of
 * any estimate differ from the true model's by its own small error, and with σ = t/2 a 1-D
 * residual leaves 4.6%, a 2-D one 13.5% of the true inliers beyond t —, and of all true
 * inliers at least min_recall (about those expected fractions, less a margin). Precision:
 * an outlier that happens to fit the true model within t counts as correct (uniform
 * outliers fall into a 2 px epipolar band at a rate no estimator can lower).
 */
void check_marks(const unsigned char *mask, size_t n, size_t n_in,
                        const double *r2_true, double t, double min_recall,
                        double min_precision)
{
    size_t i, tp = 0, inside = 0, tp_inside = 0, marked = 0, wrong = 0;
    for (i = 0; i < n_in; i++) {
        tp += mask[i] != 0;
        if (r2_true[i] <= 0.64 * t * t) {
            inside++;
            tp_inside += mask[i] != 0;
        }
    }
    for (i = 0; i < n; i++) {
        if (!mask[i])
            continue;
        marked++;
        if (i >= n_in && !(r2_true[i] <= t * t))
            wrong++;
    }
    if ((double)tp_inside < 0.99 * (double)inside || (double)tp < min_recall * (double)n_in ||
        (double)(marked - wrong) < min_precision * (double)marked)
        fail_msg("recall %zu/%zu (inside 0.8t: %zu/%zu), precision %zu/%zu", tp, n_in,
                 tp_inside, inside, marked - wrong, marked);
}

/* inliers uniform in the box around (0, 0, 12) (the first n_plane of them on the plane
 * Z = 12), seen by up to three cameras with noise σ; the outliers (index ≥ n_in) uniform in
 * the bounding box of the inliers' image points, independently per view */
void make_scene(tu_rng *r, scene *s, size_t n, size_t n_in, size_t n_plane,
                       double sigma)
{
    static const double C[3][3] = {{-2, 0, 0}, {2, 0.5, 0.3}, {0.3, 2.2, -0.5}};
    const double c[3] = {0, 0, 12}, h[3] = {4, 3, 3}, hp[3] = {4, 3, 0};
    size_t v, i;
    s->n = n;
    s->n_in = n_in;
    tu_random_K(r, s->K);
    tu_random_points(r, n_plane, c, hp, s->X);
    tu_random_points(r, n - n_plane, c, h, s->X + 4 * n_plane);
    for (v = 0; v < 3; v++) {
        double lo[2] = {1e300, 1e300}, hi[2] = {-1e300, -1e300};
        memcpy(s->X0[v], C[v], sizeof C[v]);
        tu_look_at(s->X0[v], c, 0.1 * (double)v, s->R[v]);
        tu_compose(s->K, s->R[v], s->X0[v], s->P[v]);
        tu_project(s->P[v], n, s->X, sigma, r, s->x[v]);
        for (i = 0; i < n_in; i++) {
            int k;
            for (k = 0; k < 2; k++) {
                lo[k] = fmin(lo[k], s->x[v][3 * i + k]);
                hi[k] = fmax(hi[k], s->x[v][3 * i + k]);
            }
        }
        for (i = n_in; i < n; i++) {
            s->x[v][3 * i] = tu_uniform(r, lo[0], hi[0]);
            s->x[v][3 * i + 1] = tu_uniform(r, lo[1], hi[1]);
            s->x[v][3 * i + 2] = 1.0;
        }
    }
}

/* match qualities that favour the inliers (PROSAC): inlier 1 + U(0, 1.5), outlier U(0, 1.5) */
void make_quality(tu_rng *r, size_t n, size_t n_in, double *q)
{
    size_t i;
    for (i = 0; i < n; i++)
        q[i] = (i < n_in ? 1.0 : 0.0) + tu_uniform(r, 0, 1.5);
}

void sampson_r2(const double F[9], size_t n, const double *x1, const double *x2,
                       double *r2)
{
    size_t i;
    for (i = 0; i < n; i++) {
        double d = HUGE_VAL;
        po_sampson_distance(F, x1 + 3 * i, x2 + 3 * i, &d);
        r2[i] = d * d;
    }
}

void invK(const double K[9], double Ki[9])
{
    /* K upper triangular: back substitution */
    memset(Ki, 0, 9 * sizeof(double));
    Ki[0] = 1 / K[0];
    Ki[4] = 1 / K[4];
    Ki[8] = 1;
    Ki[1] = -K[1] / (K[0] * K[4]);
    Ki[5] = -K[5] / K[4];
    Ki[2] = -(Ki[0] * K[2] + Ki[1] * K[5]);
}

/* F = K⁻ᵀ E K⁻¹ */
void f_of_e(const double Ki[9], const double E[9], double F[9])
{
    double A[9];
    int i, j, k;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++) {
            A[3 * i + j] = 0;
            for (k = 0; k < 3; k++)
                A[3 * i + j] += E[3 * i + k] * Ki[3 * k + j];
        }
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++) {
            F[3 * i + j] = 0;
            for (k = 0; k < 3; k++)
                F[3 * i + j] += Ki[3 * k + i] * A[3 * k + j];
        }
}

double transfer_rms(const double T[27], size_t n, const double *x1, const double *x2,
                           const double *x3)
{
    double s = 0, y[3];
    size_t i;
    for (i = 0; i < n; i++) {
        assert_int_equal(po_trifocal_transfer(T, x1 + 3 * i, x2 + 3 * i, y), PO_OK);
        s += (y[0] / y[2] - x3[3 * i]) * (y[0] / y[2] - x3[3 * i]) +
             (y[1] / y[2] - x3[3 * i + 1]) * (y[1] / y[2] - x3[3 * i + 1]);
    }
    return sqrt(s / (double)n);
}
