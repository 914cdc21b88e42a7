/* Scenes, the VGG loader and the no-malloc workspace shared by the tests of the robust engine
and its built-in models. */
#ifndef TEST_FIXTURES_MODELS_FIXTURES_H
#define TEST_FIXTURES_MODELS_FIXTURES_H

#include <stdlib.h>
#include <string.h>

#include "porient.h"
#include "testutil.h"

#ifdef PORIENT_NO_MALLOC
/*
 * The no-malloc build has no allocator, so every run takes caller memory: here each run
 * gets a static workspace, as an embedded caller would give it. The conveniences
 * po_refine_*, which take no workspace, must then say PO_EUNSUPPORTED (tested below).
 */
static unsigned char static_ws[1 << 22];
static inline void options_init_with_workspace(po_robust_options *opt)
{
    po_robust_options_init(opt);
    opt->workspace = static_ws;
    opt->workspace_size = sizeof static_ws;
}
#define po_robust_options_init options_init_with_workspace
static inline void *ws_or_static(void *ws)
{
    return ws ? ws : (void *)static_ws;
}
static inline size_t ws_size_or_static(const void *ws, size_t size)
{
    return ws ? size : sizeof static_ws;
}
/* NULL options mean the defaults: here the defaults plus the static workspace */
static inline const po_robust_options *opt_or_default(const po_robust_options *opt)
{
    static po_robust_options def;
    if (opt)
        return opt;
    options_init_with_workspace(&def);
    return &def;
}
#define po_ransac_fundamental(n, x1, x2, opt, F, in, nin)                                      \
    (po_ransac_fundamental)(n, x1, x2, opt_or_default(opt), F, in, nin)
#define po_ransac_essential(n, x1, x2, K1, K2, opt, E, in, nin)                                \
    (po_ransac_essential)(n, x1, x2, K1, K2, opt_or_default(opt), E, in, nin)
#define po_ransac_dlt(n, x, X, opt, P, in, nin) (po_ransac_dlt)(n, x, X, opt_or_default(opt), P, in, nin)
#define po_ransac_trifocal(n, x1, x2, x3, opt, T, in, nin)                                     \
    (po_ransac_trifocal)(n, x1, x2, x3, opt_or_default(opt), T, in, nin)
#define po_ransac(m, d, n, opt, out, in, nin) (po_ransac)(m, d, n, opt_or_default(opt), out, in, nin)
#define po_robust_refine(m, d, n, me, c, it, ws, wss, l)                                        \
    (po_robust_refine)(m, d, n, me, c, it, ws_or_static(ws), ws_size_or_static(ws, wss), l)
#endif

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
                        double min_precision);

typedef struct scene {
    size_t n, n_in;
    double K[9], P[3][12], R[3][9], X0[3][3];
    double X[4 * 1200], x[3][3 * 1200];
} scene;

/* inliers uniform in the box around (0, 0, 12) (the first n_plane of them on the plane
 * Z = 12), seen by up to three cameras with noise σ; the outliers (index ≥ n_in) uniform in
 * the bounding box of the inliers' image points, independently per view */
void make_scene(tu_rng *r, scene *s, size_t n, size_t n_in, size_t n_plane,
                       double sigma);

/* match qualities that favour the inliers (PROSAC): inlier 1 + U(0, 1.5), outlier U(0, 1.5) */
void make_quality(tu_rng *r, size_t n, size_t n_in, double *q);

void sampson_r2(const double F[9], size_t n, const double *x1, const double *x2,
                       double *r2);

void invK(const double K[9], double Ki[9]);

/* F = K⁻ᵀ E K⁻¹ */
void f_of_e(const double Ki[9], const double E[9], double F[9]);

double transfer_rms(const double T[27], size_t n, const double *x1, const double *x2,
                           const double *x3);

#endif
