/*
 * The plane-induced homography x2 ≅ H x1 from n ≥ 4 correspondences (homography.h): the
 * normalised DLT (Hartley & Zisserman 2004, Alg. 4.2) on the library's one conditioning
 * (conditioning.h), its closed form for four points, and its weighted core for the robust
 * refit (homography_internal.h).
 */
#include <string.h>

#include "conditioning.h"
#include "homography_internal.h"
#include "internal.h"
#include "la/lm.h"
#include "linalg.h"
#include "porient/homography.h"

#define LA_N 9
#include "small_tmpl.h"

/* the inverse iteration of the smallest eigenvector (as the 8-point F's smallest_eigvec9):
 * at most 60 steps, converged when a step moves the unit vector by less than 3e-15 */
#define H_ITER_MAX 60
#define H_ITER_TOL2 1e-29

/* ---- the four-point form ---------------------------------------------------------- */

/* det(a, b, c) of three Euclidean points (x, y) with w = 1, and the product of their
 * homogeneous norms (the scale of the collinearity test) */
static double det_pts(const double *a, const double *b, const double *c, double *scale)
{
    double na = 1.0 + a[0] * a[0] + a[1] * a[1], nb = 1.0 + b[0] * b[0] + b[1] * b[1];
    double nc = 1.0 + c[0] * c[0] + c[1] * c[1];
    *scale = sqrt(na * nb * nc);
    /* expanded along w = (1, 1, 1): (b − a) × (c − a), exact translation invariance */
    return (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
}

/*
 * H̃ = B diag(μ/λ) A⁻¹ (homography_internal.h): A = [a0 a1 a2] maps the canonical basis onto
 * the first three points of image 1 and λ = A⁻¹ a3 (Cramer: λ_k = det A with column k
 * replaced by a3, over det A) fixes the scales that map (1, 1, 1) onto a3; B, μ alike. Then
 * H̃ a_k ≅ b_k for k < 3 and H̃ a3 = B μ ≅ b3. Up to scale H̃ ≅ B diag(μ'_k λ'_j λ'_l) adj A
 * (the primes: the Cramer numerators; {j, l} the other two), without a division. The four
 * determinants of each image are those of its four triples: one ≈ 0 is three collinear
 * points.
 */
int poi_homography_4pt(const double *const u[4], int oriented, double h[9])
{
    double da[4], db[4], A[9], B[9], adj[9], D[9], g[3];
    const double *p[4], *q[4];
    int k, i, j;
    static const int tri[4][3] = {{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 1, 2}};
    for (k = 0; k < 4; k++) {
        p[k] = u[k];
        q[k] = u[k] + 2;
    }
    /* da[k] = the determinant of the triple with point k replaced by point 3 (da[3]: det A;
     * da[0..2]: λ'_0..2), in both images */
    for (k = 0; k < 4; k++) {
        double sa, sb;
        da[k] = det_pts(p[tri[k][0]], p[tri[k][1]], p[tri[k][2]], &sa);
        db[k] = det_pts(q[tri[k][0]], q[tri[k][1]], q[tri[k][2]], &sb);
        if (!(fabs(da[k]) > POI_H_COLLINEAR * sa) || !(fabs(db[k]) > POI_H_COLLINEAR * sb))
            return 0;
    }
    if (oriented) {
        /* the ratios db/da of a homography with positive scales μ_k/λ_k share one sign */
        int s = (da[3] > 0.0) == (db[3] > 0.0);
        for (k = 0; k < 3; k++)
            if (((da[k] > 0.0) == (db[k] > 0.0)) != s)
                return 0;
    }
    for (k = 0; k < 3; k++) {
        A[k] = p[k][0];
        A[3 + k] = p[k][1];
        A[6 + k] = 1.0;
        B[k] = q[k][0];
        B[3 + k] = q[k][1];
        B[6 + k] = 1.0;
    }
    poi_adj3(A, adj);
    g[0] = db[0] * da[1] * da[2];
    g[1] = da[0] * db[1] * da[2];
    g[2] = da[0] * da[1] * db[2];
    for (i = 0; i < 3; i++) /* D = diag(g) adj A */
        for (j = 0; j < 3; j++)
            D[3 * i + j] = g[i] * adj[3 * i + j];
    poi_matmul(3, 3, 3, B, D, h);
    return poi_finite(h, 9);
}

/* ---- the normalised DLT ------------------------------------------------------------- */

/* the 24 moment sums of the normal matrix: a = (x1, y1, 1) of image 1, m = the six entries
 * of a aᵀ; s[0..5] = M = Σ w m, s[6..11] = Cu = Σ w u2 m, s[12..17] = Cv = Σ w v2 m,
 * s[18..23] = D = Σ w (u2² + v2²) m */
typedef struct h_moments {
    double s[24];
} h_moments;

static inline void moments_add(h_moments *mo, const double ab[4], double w)
{
    double x = ab[0], y = ab[1], u = ab[2], v = ab[3], m[6], f[4];
    int j, k;
    m[0] = w * x * x; m[1] = w * x * y; m[2] = w * x;
    m[3] = w * y * y; m[4] = w * y;     m[5] = w;
    f[0] = 1.0;
    f[1] = u;
    f[2] = v;
    f[3] = u * u + v * v;
    /* one flat loop of 24 products (vectorises) */
    for (j = 0; j < 4; j++)
        for (k = 0; k < 6; k++)
            mo->s[6 * j + k] += f[j] * m[k];
}

/*
 * N = AᵀA of the rows (aᵀ, 0, −u aᵀ), (0, aᵀ, −v aᵀ) for h = (row 1; row 2; row 3 of H̃):
 * [M 0 −Cu; 0 M −Cv; −Cu −Cv D] in 3×3 blocks, each symmetric (six sums a block)
 */
static void normal_matrix(const h_moments *mo, double N[81])
{
    static const int sym[9] = {0, 1, 2, 1, 3, 4, 2, 4, 5};
    int i, j;
    memset(N, 0, sizeof(double) * 81);
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++) {
            int s = sym[3 * i + j];
            N[9 * i + j] = N[9 * (3 + i) + 3 + j] = mo->s[s];
            N[9 * i + 6 + j] = N[9 * (6 + j) + i] = -mo->s[6 + s];
            N[9 * (3 + i) + 6 + j] = N[9 * (6 + j) + 3 + i] = -mo->s[12 + s];
            N[9 * (6 + i) + 6 + j] = mo->s[18 + s];
        }
}

/*
 * The smallest eigenvector of N and an estimate from above of λ8 (the second smallest): as
 * the 8-point F's (two_images.c, smallest_eigvec9), inverse iteration on the pivoted LDLᵀ
 * factor of N + 1e-15 tr I from the best-determined coordinate, λ8 by a few steps deflated
 * by v; the full eigensolver where the iteration stalls (λ9 ≈ λ8: a second null vector).
 */
static po_status smallest_eigvec(const double N[81], double tr, double v[9], double *lam2)
{
    double Ns[81], w[9];
    poi_ldl_9 fac;
    int i;
    memcpy(Ns, N, sizeof Ns);
    for (i = 0; i < 9; i++)
        Ns[10 * i] += 1e-15 * tr;
    poi_ldl_factor_9(Ns, 1e-17 * tr, &fac);
    memset(v, 0, 9 * sizeof(double));
    v[fac.perm[8]] = 1.0;
    poi_ldl_solve_9(&fac, v, v);
    poi_unit_9(v);
    if (poi_inverse_iter_9(poi_ldl_step_9, &fac, v, H_ITER_MAX, H_ITER_TOL2) != 1)
        return poi_smallest_eig_9(N, v, lam2, NULL);
    memset(w, 0, sizeof w);
    w[fac.perm[7]] = 1.0;
    *lam2 = poi_lam2_9(N, poi_ldl_step_9, &fac, v, w, 4);
    return PO_OK;
}

/* the two rows of observation i, times √w */
static void dlt_rows(const double ab[4], double sw, double r1[9], double r2[9])
{
    double a[3];
    int k;
    a[0] = sw * ab[0];
    a[1] = sw * ab[1];
    a[2] = sw;
    for (k = 0; k < 3; k++) {
        r1[k] = a[k];
        r1[3 + k] = 0.0;
        r1[6 + k] = -ab[2] * a[k];
        r2[k] = 0.0;
        r2[3 + k] = a[k];
        r2[6 + k] = -ab[3] * a[k];
    }
}

/*
 * h from an SVD of A itself (linalg.h: normal equations): the rows streamed into a 9×9 QR
 * factor, the largest first (as the 8-point's f8_by_qr: a far point's rounding then stays
 * out of R's other rows), its null vector by poi_qr_null; PO_EDEGENERATE when σ8 ≤
 * POI_RANK_TOL σ1.
 */
static po_status dlt_by_qr(size_t n, poi_h_row_fn row, const void *ctx, const double *w,
                           double h[9])
{
    double R[81], Vt[81], big = -1.0;
    size_t i, ibig = 0, j;
    for (i = 0; i < n; i++) {
        double ab[4], r2;
        row(ctx, i, ab);
        r2 = (w ? fmax(w[i], 0.0) : 1.0) * (1.0 + ab[0] * ab[0] + ab[1] * ab[1]) *
             (1.0 + ab[2] * ab[2] + ab[3] * ab[3]);
        if (r2 > big) {
            big = r2;
            ibig = i;
        }
    }
    memset(R, 0, sizeof R);
    for (j = 0; j < n; j++) {
        double ab[4], r1[9], r2[9];
        i = j == 0 ? ibig : j <= ibig ? j - 1 : j;
        row(ctx, i, ab);
        dlt_rows(ab, sqrt(w ? fmax(w[i], 0.0) : 1.0), r1, r2);
        poi_qr_update(9, R, r1);
        poi_qr_update(9, R, r2);
    }
    return poi_qr_null(9, R, Vt, h);
}

/* the solve of the moments mo (of the n observations of row, weights w): N's smallest
 * eigenvector, kept when its predicted error ε tr/λ8 is small; else (a far point, rank
 * below 8) the SVD of the rows, which also tests the rank on σ */
static po_status moments_solve(const h_moments *mo, size_t n, poi_h_row_fn row,
                               const void *ctx, const double *w, double h[9])
{
    double N[81], v[9], lam2 = 0.0, tr = 0.0;
    int k;
    po_status st;
    normal_matrix(mo, N);
    for (k = 0; k < 9; k++)
        tr += N[10 * k];
    if (!(tr > 0.0) || !isfinite(tr))
        return PO_EDEGENERATE;
    if ((st = smallest_eigvec(N, tr, v, &lam2)) != PO_OK)
        return st;
    if (!poi_normal_accurate(lam2, tr, POI_NORMAL_TOL) &&
        (st = dlt_by_qr(n, row, ctx, w, v)) != PO_OK)
        return st;
    if (!poi_finite(v, 9))
        return PO_EDEGENERATE;
    memcpy(h, v, sizeof v);
    return PO_OK;
}

po_status poi_homography_w(size_t n, poi_h_row_fn row, const void *ctx, const double *w,
                           double h[9])
{
    h_moments mo;
    size_t i;
    memset(&mo, 0, sizeof mo);
    for (i = 0; i < n; i++) {
        double ab[4];
        row(ctx, i, ab);
        moments_add(&mo, ab, w ? fmax(w[i], 0.0) : 1.0);
    }
    return moments_solve(&mo, n, row, ctx, w, h);
}

/* the rows idx[i] of cuv, for the QR path of poi_homography_cuv */
typedef struct cuv_rows {
    const double *cuv;
    const size_t *idx;
} cuv_rows;

static void cuv_row(const void *ctx, size_t i, double ab[4])
{
    const cuv_rows *c = (const cuv_rows *)ctx;
    memcpy(ab, c->cuv + 4 * (c->idx ? c->idx[i] : i), sizeof(double) * 4);
}

po_status poi_homography_cuv(size_t n, const double *cuv, const size_t *idx, const double *w,
                             double h[9])
{
    h_moments mo;
    cuv_rows c;
    size_t i;
    memset(&mo, 0, sizeof mo);
    /* the moments in the loop itself, not through a row callback: the refit's hot loop */
    for (i = 0; i < n; i++)
        moments_add(&mo, cuv + 4 * (idx ? idx[i] : i), w ? fmax(w[i], 0.0) : 1.0);
    c.cuv = cuv;
    c.idx = idx;
    return moments_solve(&mo, n, cuv_row, &c, w, h);
}

int poi_homography_finish(const poi_cond2 *c1, const poi_cond2 *c2, const double Hc[9],
                          double H[9])
{
    double G[9], nrm = poi_norm(Hc, 9), d;
    int k;
    if (!(nrm > 0.0) || !isfinite(nrm) ||
        !(fabs(poi_det3(Hc)) > POI_H_SINGULAR * nrm * nrm * nrm))
        return 0;
    /* x2 ≅ H x1: image 2 is conditioning.h's "image 1" of poi_uncondition_H */
    poi_uncondition_H(c2, c1, Hc, G);
    nrm = poi_norm(G, 9);
    if (!(nrm > 0.0) || !isfinite(nrm))
        return 0;
    /* the sign: det H > 0, continuous in H (the sign of the largest entry jumps between
     * two of equal size); det T > 0 for both conditionings, so det H and det H̃ agree */
    d = poi_det3(Hc);
    if (d < 0.0)
        nrm = -nrm;
    for (k = 0; k < 9; k++)
        G[k] /= nrm;
    if (!poi_finite(G, 9))
        return 0;
    memcpy(H, G, sizeof G);
    return 1;
}

/* ---- po_homography ------------------------------------------------------------------- */

typedef struct h_points {
    const double *x1, *x2;
    poi_cond2 c1, c2;
} h_points;

static void point_row(const void *ctx, size_t i, double ab[4])
{
    const h_points *d = (const h_points *)ctx;
    double p[3], q[3];
    poi_cond2_apply(&d->c1, d->x1 + 3 * i, p);
    poi_cond2_apply(&d->c2, d->x2 + 3 * i, q);
    ab[0] = p[0];
    ab[1] = p[1];
    ab[2] = q[0];
    ab[3] = q[1];
}

po_status po_homography(size_t n, const double *x1, const double *x2, double H[9])
{
    h_points d;
    double h[9];
    po_status st;
    if (!x1 || !x2 || !H || !poi_count_ok(n))
        return PO_EINVAL;
    if (n < 4)
        return PO_ETOOFEW;
    if (!poi_finite(x1, 3 * n) || !poi_finite(x2, 3 * n))
        return PO_ENONFINITE;
    /* Hartley conditioning, RMS distance √2 (H&Z Alg. 4.2); points at infinity and
     * coincident sets refused there */
    if ((st = poi_cond2_points(n, x1, 0, &d.c1)) != PO_OK ||
        (st = poi_cond2_points(n, x2, 0, &d.c2)) != PO_OK)
        return st == PO_ETOOFEW ? PO_EDEGENERATE : st;
    d.x1 = x1;
    d.x2 = x2;
    if (n == 4) {
        double ab[16];
        const double *u[4];
        size_t i;
        for (i = 0; i < 4; i++) {
            point_row(&d, i, ab + 4 * i);
            u[i] = ab + 4 * i;
        }
        if (!poi_homography_4pt(u, 0, h))
            return PO_EDEGENERATE;
    } else if ((st = poi_homography_w(n, point_row, &d, NULL, h)) != PO_OK) {
        return st;
    }
    if (!poi_homography_finish(&d.c1, &d.c2, h, H))
        return PO_EDEGENERATE;
    return PO_OK;
}

/* ---- po_refine_homography: the transfer error by Levenberg–Marquardt ----------------- */

/* the damping of la/lm.h: λ from 1e-3, ×10 / ÷10, six rejected steps end an iteration; at
 * most 30 linearisations (from the DLT it takes 3 to 6), converged when a step gains less
 * than 1e-12 of the cost */
static const poi_lm_policy H_REFINE_LM = {
    .lambda0 = 1e-3, .up = 10.0, .down = 10.0, .cap = HUGE_VAL, .floor = POI_LM_LAMBDA_FLOOR,
    .max_tries = 6, .max_iter = 30, .rel_tol = POI_LM_REL_TOL, .damp_add = POI_LM_DAMP_FLAT,
    .damp_zero = POI_LM_DAMP_FLAT,
    .singular = PO_EDEGENERATE};

/* Σ ‖x̃2 − π(H̃ x̃1)‖² over the conditioned points (conditioned image 2: the pixel cost
 * times s2², the same minimiser); with N and g (not NULL) also JᵀJ and −Jᵀr of the
 * residuals' Jacobian in h: ∂r_u/∂h1 = x̃1ᵀ/w, ∂r_u/∂h3 = −ũ' x̃1ᵀ/w, likewise v with h2.
 * HUGE_VAL when a point maps to or beyond infinity (w ≤ 0 with the start's sign of w). */
static double transfer_cost(const h_points *d, size_t n, const double h[9], double wsign,
                            double N[81], double g[9])
{
    double cost = 0.0;
    size_t i;
    int a, b;
    if (N) {
        memset(N, 0, sizeof(double) * 81);
        memset(g, 0, sizeof(double) * 9);
    }
    for (i = 0; i < n; i++) {
        double ab[4], x[3], p, q, w, iw, ru, rv, J[2][9];
        point_row(d, i, ab);
        x[0] = ab[0];
        x[1] = ab[1];
        x[2] = 1.0;
        p = poi_dot3(h, x);
        q = poi_dot3(h + 3, x);
        w = poi_dot3(h + 6, x) * wsign;
        if (!(w > 0.0))
            return HUGE_VAL;
        iw = wsign / w;
        ru = p * iw - ab[2];
        rv = q * iw - ab[3];
        cost += ru * ru + rv * rv;
        if (!N)
            continue;
        for (a = 0; a < 3; a++) {
            J[0][a] = x[a] * iw;
            J[0][3 + a] = 0.0;
            J[0][6 + a] = -p * iw * x[a] * iw;
            J[1][a] = 0.0;
            J[1][3 + a] = x[a] * iw;
            J[1][6 + a] = -q * iw * x[a] * iw;
        }
        for (a = 0; a < 9; a++) {
            g[a] -= J[0][a] * ru + J[1][a] * rv;
            for (b = 0; b <= a; b++)
                N[9 * a + b] += J[0][a] * J[0][b] + J[1][a] * J[1][b];
        }
    }
    if (N)
        for (a = 0; a < 9; a++)
            for (b = a + 1; b < 9; b++)
                N[9 * a + b] = N[9 * b + a];
    return isfinite(cost) ? cost : HUGE_VAL;
}

po_status po_refine_homography(size_t n, const double *x1, const double *x2, double H[9])
{
    h_points d;
    double h[9], ht[9], work[POI_LM_WORK(9)], wsign, c0;
    poi_lm lm;
    int rq, k;
    po_status st;
    if (!x1 || !x2 || !H || !poi_count_ok(n))
        return PO_EINVAL;
    if (n < 4)
        return PO_ETOOFEW;
    if (!poi_finite(x1, 3 * n) || !poi_finite(x2, 3 * n) || !poi_finite(H, 9))
        return PO_ENONFINITE;
    if ((st = poi_cond2_points(n, x1, 0, &d.c1)) != PO_OK ||
        (st = poi_cond2_points(n, x2, 0, &d.c2)) != PO_OK)
        return st == PO_ETOOFEW ? PO_EDEGENERATE : st;
    d.x1 = x1;
    d.x2 = x2;
    /* the start in conditioned coordinates, unit: the gauge of the 8 dof in 9 numbers */
    poi_condition_H(&d.c2, &d.c1, H, h);
    if (!(poi_scale_unit(h, 9) > 0.0) || !poi_finite(h, 9))
        return PO_EDEGENERATE;
    /* the side of infinity of the points: the sign of the start's w of the first point
     * (the trial steps must not carry a point across the line at infinity) */
    {
        double ab[4], x[3];
        point_row(&d, 0, ab);
        x[0] = ab[0];
        x[1] = ab[1];
        x[2] = 1.0;
        wsign = poi_dot3(h + 6, x) < 0.0 ? -1.0 : 1.0;
    }
    c0 = transfer_cost(&d, n, h, wsign, NULL, NULL);
    if (!(c0 < HUGE_VAL))
        return PO_EDEGENERATE; /* the start maps points to both sides of infinity */
    poi_lm_start(&lm, &H_REFINE_LM, 9, work, c0);
    lm.gauge = h;
    while ((rq = poi_lm_next(&lm)) != POI_LM_DONE) {
        if (rq == POI_LM_LINEARIZE) {
            double N[81], g[9];
            transfer_cost(&d, n, h, wsign, N, g);
            memcpy(lm.N, N, sizeof N);
            memcpy(lm.g, g, sizeof g);
        } else if (rq == POI_LM_TRIAL) {
            for (k = 0; k < 9; k++)
                ht[k] = h[k] + lm.delta[k];
            poi_scale_unit(ht, 9);
            lm.trial = transfer_cost(&d, n, ht, wsign, NULL, NULL);
        } else if (rq == POI_LM_ACCEPT) {
            memcpy(h, ht, sizeof h);
        }
    }
    if (lm.status != PO_OK)
        return lm.status;
    if (!poi_homography_finish(&d.c1, &d.c2, h, ht))
        return PO_EDEGENERATE;
    memcpy(H, ht, sizeof ht);
    return PO_OK;
}
