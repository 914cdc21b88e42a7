/*
 * One image, EN §4 / DE §3.2: the DLT from points, from lines and from both, and the
 * geometric refinement of P (reprojection error). Conventions in include/porient/one_image.h.
 * (Projection: projection.c; the decomposition P → K, R, X0: decompose.c.)
 */
#include <float.h>
#include <math.h>
#include <string.h>

#include "conditioning.h"
#include "internal.h"
#include "la/lm.h"
#include "linalg.h"
#include "one_image_internal.h"
#include "porient/one_image.h"
#include "porient/geometry.h"

/* singular-value ratio σ_min'/σ_max below which a system counts as degenerate */
#define DEGENERATE_RATIO 1e-6

/* ---- conditioning (conditioning.h: x̃ = s (x − c), RMS distance √2 and √3, streamed) ---- */

/* adds the Euclidean point of the homogeneous object point X if X is finite */
static void cond_add_finite3(poi_cond_acc *a3, const double X[4])
{
    double e[3];
    int k;
    if (poi_cond_at_infinity(X, 4))
        return;
    for (k = 0; k < 3; k++)
        e[k] = X[k] / X[3];
    poi_cond_acc_add(a3, 3, e);
}

/* adds the pair x ↔ X (X only if finite); 0 if the image point x lies at infinity */
static int cond_add_pair(poi_cond_acc *a2, poi_cond_acc *a3, const double x[3],
                         const double X[4])
{
    double e[2];
    if (poi_cond_at_infinity(x, 3))
        return 0;
    e[0] = x[0] / x[2];
    e[1] = x[1] / x[2];
    poi_cond_acc_add(a2, 2, e);
    cond_add_finite3(a3, X);
    return 1;
}

/* conditioned object point Xc = S X, with Xc4 = 1 for finite X and ‖Xc‖ = 2 (the RMS norm
 * of conditioned finite points) for a point at infinity */
static void condition_point3(const double X[4], const poi_cond3 *t3, double Xc[4])
{
    int k;
    if (!poi_cond_at_infinity(X, 4)) {
        poi_cond3_apply(t3, X, Xc);
    } else {
        double nr = poi_norm(X, 3);
        for (k = 0; k < 3; k++)
            Xc[k] = 2.0 * X[k] / nr;
        Xc[3] = 0.0;
    }
}

/* P = T⁻¹ Pc S (the image conditioning t2, the object conditioning t3), ‖P‖ = 1 */
static void uncondition_unit(const double Pc[12], const poi_cond2 *t2, const poi_cond3 *t3,
                             double P[12])
{
    poi_uncondition_P(t2, t3, Pc, P);
    poi_scale_unit(P, 12);
}

/* ---- small symmetric eigenproblems ------------------------------------------------------- */

#define LA_N 4
#include "small_tmpl.h"

/* Jacobi on the 4×4 Schur complement S(λ) of dlt_schur_solve: stop when the squared
 * off-diagonal is below 1e-33 of the squared diagonal, under the rounding of the diagonal
 * (S's entries carry ~1e-16 of it), so λ's Newton steps see S's exact smallest eigenvalue;
 * 30 sweeps (warm-started sweeps take one or two) */
#define JACOBI4_TOL 1e-33
#define JACOBI4_SWEEPS 30

/* Y = (L Lᵀ)⁻¹ C for 4×4 C, column by column, with the factor of poi_chol_4 */
static void chol4_solve_columns(const double LR[16], const double C[16], double Y[16])
{
    int col, i;
    for (col = 0; col < 4; col++) {
        double z[4];
        for (i = 0; i < 4; i++)
            z[i] = C[4 * i + col];
        poi_chol_solve_4(LR, z);
        for (i = 0; i < 4; i++)
            Y[4 * i + col] = z[i];
    }
}

/*
 * Smallest eigenvalue of a symmetric positive semidefinite 4×4 M (an estimate from above,
 * within a small factor: the Rayleigh quotient after four inverse iterations; exact
 * enough for a rank test and the safeguard below, and much cheaper than Jacobi).
 * 0 when M is not positive definite.
 */
static double lambda_min_spd4(const double M[16])
{
    double L[16], z[4] = {0.5, 0.5, 0.5, 0.5};
    memcpy(L, M, sizeof L);
    if (!poi_chol_4(L) || poi_inverse_iter_4(poi_chol_step_4, L, z, 4, 0.0) < 0)
        return 0.0;
    return poi_quad_4(M, z);
}

/* ---- DLT from points ---------------------------------------------------------------------- */

/*
 * The normal matrix N = Cᵀ C of the conditioned DLT system (rows (−Xᵀ, 0ᵀ, u Xᵀ) and
 * (0ᵀ, −Xᵀ, v Xᵀ) per point, EN §4.2) has the block structure
 *     N = ( M  0  −Cu ;  0  M  −Cv ;  −Cu  −Cv  D )
 * with the 4×4 moments M = Σ X Xᵀ, Cu = Σ u X Xᵀ, Cv = Σ v X Xᵀ, D = Σ (u² + v²) X Xᵀ.
 * Packed upper triangles, 10 entries each.
 */
typedef struct dlt_moments {
    double M[10], Cu[10], Cv[10], D[10];
} dlt_moments;

static void unpack4(const double p[10], double A[16])
{
    int i, j, k = 0;
    for (i = 0; i < 4; i++)
        for (j = i; j < 4; j++, k++)
            A[4 * i + j] = A[4 * j + i] = p[k];
}

/* N as a full 12×12 row-major matrix (for the fallback eigen solver) */
static void dlt_normal_matrix(const dlt_moments *mo, double N[144])
{
    double M[16], Cu[16], Cv[16], D[16];
    int i, j;
    unpack4(mo->M, M);
    unpack4(mo->Cu, Cu);
    unpack4(mo->Cv, Cv);
    unpack4(mo->D, D);
    memset(N, 0, sizeof(double) * 144);
    for (i = 0; i < 4; i++)
        for (j = 0; j < 4; j++) {
            N[12 * i + j] = M[4 * i + j];
            N[12 * (4 + i) + 4 + j] = M[4 * i + j];
            N[12 * i + 8 + j] = N[12 * (8 + j) + i] = -Cu[4 * i + j];
            N[12 * (4 + i) + 8 + j] = N[12 * (8 + j) + 4 + i] = -Cv[4 * i + j];
            N[12 * (8 + i) + 8 + j] = D[4 * i + j];
        }
}

/*
 * Smallest eigenpair of N via its Schur complement: for N u = λ u with u = (p1, p2, p3),
 * p1 = (M − λI)⁻¹ Cu p3, p2 = (M − λI)⁻¹ Cv p3 and S(λ) p3 = 0 with
 * S(λ) = D − λI − Cu (M − λI)⁻¹ Cu − Cv (M − λI)⁻¹ Cv. The smallest eigenvalue of N lies
 * below λmin(M) (interlacing), where S(λ) is well defined; the update
 * λ ← λ + μmin(S(λ)) / (1 + ‖p1‖² + ‖p2‖²) is the Rayleigh quotient of N at u (so it never
 * undershoots) and Newton's step on μmin(S(λ)) = 0: two or three steps suffice.
 * tol: the stop rule, |δλ|/gap ≤ tol. Returns 1 on success with u (unit) and
 * ratio2 = (second eigenvalue of S)/tr N, an estimate of (σ11/σ1)² of the system; 0 if the iteration does not apply (then use the full N).
 */
static int dlt_schur_solve(const dlt_moments *mo, double lmin_M, double trN, double tol,
                           double u[12], double *ratio2)
{
    double M[16], Cu[16], Cv[16], D[16], Yu[16], Yv[16], S[16], w[4], V[16];
    double lam = 0.0, p1[4], p2[4], p3[4];
    int it, i, j, k;
    unpack4(mo->M, M);
    unpack4(mo->Cu, Cu);
    unpack4(mo->Cv, Cv);
    unpack4(mo->D, D);
    for (it = 0; it < 20; it++) {
        double Ml[16], g, step;
        memcpy(Ml, M, sizeof M);
        for (i = 0; i < 4; i++)
            Ml[5 * i] -= lam;
        if (!poi_chol_4(Ml))
            return 0;
        chol4_solve_columns(Ml, Cu, Yu);
        chol4_solve_columns(Ml, Cv, Yv);
        for (i = 0; i < 4; i++)
            for (j = i; j < 4; j++) {
                double s = D[4 * i + j] - (i == j ? lam : 0.0);
                for (k = 0; k < 4; k++)
                    s -= Cu[4 * i + k] * Yu[4 * k + j] + Cv[4 * i + k] * Yv[4 * k + j];
                S[4 * i + j] = S[4 * j + i] = s;
            }
        poi_jacobi_4(S, it > 0 ? V : NULL, JACOBI4_TOL, JACOBI4_SWEEPS, w, V);
        memcpy(p3, V, sizeof p3);
        g = 1.0;
        for (i = 0; i < 4; i++) {
            p1[i] = p2[i] = 0.0;
            for (k = 0; k < 4; k++) {
                p1[i] += Yu[4 * i + k] * p3[k];
                p2[i] += Yv[4 * i + k] * p3[k];
            }
            g += p1[i] * p1[i] + p2[i] * p2[i];
        }
        step = w[0] / g;
        *ratio2 = w[1] / trN;
        /* the vector moves by about |δλ| / gap with gap ≈ w[1]: stop when that is tol
         * (exact data stop at the first step) */
        if (fabs(step) <= tol * fabs(w[1]) + 4.0 * DBL_EPSILON * trN)
            break;
        if (lam + step < 0.0)
            break; /* μmin(S(0)) < 0 by rounding only: exact data, λ = 0 */
        lam += step;
        if (!(lam < 0.5 * lmin_M))
            return 0;
    }
    if (it == 20)
        return 0;
    {
        double nu = 0.0;
        for (i = 0; i < 4; i++) {
            u[i] = p1[i];
            u[4 + i] = p2[i];
            u[8 + i] = p3[i];
        }
        for (i = 0; i < 12; i++)
            nu += u[i] * u[i];
        nu = sqrt(nu);
        for (i = 0; i < 12; i++)
            u[i] /= nu;
    }
    return 1;
}

/* Smallest eigenvector of the whole N by LAPACK (the safe path); ratio2 = λ11/λ1 */
static po_status dlt_full_solve(const dlt_moments *mo, double u[12], double *ratio2)
{
    double N[144], w[12], Z[144];
    po_status st;
    dlt_normal_matrix(mo, N);
    st = poi_eig_sym(12, N, w, Z);
    if (st != PO_OK)
        return st;
    memcpy(u, Z, sizeof(double) * 12);
    *ratio2 = w[11] > 0.0 ? w[1] / w[11] : 0.0;
    return PO_OK;
}

/* the conditioned point X̃ (as pass 2 of po_dlt) and image coordinates ũ, ṽ of x */
static void dlt_conditioned(const double x[3], const double X[4], const poi_cond2 *t2,
                            const poi_cond3 *t3, double *uu, double *vv,
                            double Xc[4])
{
    double f = t2->s / x[2];
    *uu = x[0] * f - t2->s * t2->c[0];
    *vv = x[1] * f - t2->s * t2->c[1];
    condition_point3(X, t3, Xc);
}

/* The stop rule of the Schur iteration (dlt_schur_solve), |δλ|/gap ≤ tol, by caller. po_dlt:
 * 1e-10, far below any statistical significance. The robust refit (poi_dlt_w): 1e-14, the
 * accuracy of the full eigendecomposition it used before (its vector is the final P of
 * po_ransac_dlt; at 1e-10 that P moved by up to 1.4e-9 on the VGG data); Newton converges
 * quadratically, so that is about one step more. */
#define DLT_SCHUR_TOL 1e-10
#define DLT_W_SCHUR_TOL 1e-14

/* the rows of po_dlt for dlt_by_qr */
typedef struct dlt_points {
    const double *x, *X;
    const poi_cond2 *t2;
    const poi_cond3 *t3;
} dlt_points;

static void dlt_point_row(const void *ctx, size_t i, double *uu, double *vv, double Xc[4])
{
    const dlt_points *d = (const dlt_points *)ctx;
    dlt_conditioned(d->x + 3 * i, d->X + 4 * i, d->t2, d->t3, uu, vv, Xc);
}

/*
 * The conditioned u from an SVD of the DLT system itself (see linalg.h: normal equations):
 * its rows (EN §4.2, conditioned by `row`, times √w_i; w NULL: 1, negative weights 0)
 * streamed again into a 12×12 QR factor, its null vector by poi_qr_null.
 * PO_EDEGENERATE when σ11 ≤ POI_RANK_TOL σ1.
 */
static po_status dlt_by_qr(size_t n, poi_dlt_row_fn row, const void *ctx, const double *w,
                           double u[12])
{
    double R[144], Vt[144], big = -1.0;
    size_t i, ibig = 0, j;
    int k;
    /* the largest rows first (as in the 8-point's f8_by_qr: Givens QR is then accurate row
     * by row, and a far point's rounding stays out of the other rows of R) */
    for (i = 0; i < n; i++) {
        double Xc[4], uu, vv, r2;
        row(ctx, i, &uu, &vv, Xc);
        r2 = (1.0 + uu * uu + vv * vv) * poi_dot4(Xc, Xc) * (w ? fmax(w[i], 0.0) : 1.0);
        if (r2 > big) {
            big = r2;
            ibig = i;
        }
    }
    memset(R, 0, sizeof R);
    for (j = 0; j < n; j++) {
        double Xc[4], r1[12], r2[12], uu, vv;
        i = j == 0 ? ibig : j <= ibig ? j - 1 : j;
        row(ctx, i, &uu, &vv, Xc);
        if (w) { /* √w on X̃: the rows are linear in it */
            double sw = sqrt(fmax(w[i], 0.0));
            for (k = 0; k < 4; k++)
                Xc[k] *= sw;
        }
        for (k = 0; k < 4; k++) {
            r1[k] = -Xc[k]; r1[4 + k] = 0.0;    r1[8 + k] = uu * Xc[k];
            r2[k] = 0.0;    r2[4 + k] = -Xc[k]; r2[8 + k] = vv * Xc[k];
        }
        poi_qr_update(12, R, r1);
        poi_qr_update(12, R, r2);
    }
    return poi_qr_null(12, R, Vt, u);
}

/* The solve of po_dlt on the moments mo: the rank test on Σ X̃ X̃ᵀ (coplanar or collinear
 * object points), N's vector by the Schur iteration (or the full N), kept when its
 * predicted error is small; else the rows again, by QR */
static po_status dlt_solve(const dlt_moments *mo, size_t n, poi_dlt_row_fn row,
                           const void *ctx, const double *w, double tol, double u[12])
{
    double Mf[16], trM, lminM, trN, ratio2 = 0.0;
    po_status st;
    /* object points coplanar or collinear: Σ X Xᵀ rank-deficient (σ ratio of the n×4
     * matrix of conditioned points below DEGENERATE_RATIO) */
    unpack4(mo->M, Mf);
    trM = mo->M[0] + mo->M[4] + mo->M[7] + mo->M[9];
    lminM = lambda_min_spd4(Mf);
    if (!(lminM > DEGENERATE_RATIO * DEGENERATE_RATIO * trM))
        return PO_EDEGENERATE;
    trN = 2.0 * trM + mo->D[0] + mo->D[4] + mo->D[7] + mo->D[9];
    if (!dlt_schur_solve(mo, lminM, trN, tol, u, &ratio2)) {
        st = dlt_full_solve(mo, u, &ratio2);
        if (st != PO_OK)
            return st;
    }
    /* the vector of N is kept when its predicted error ε/ratio2 is small; else (a point far
     * from the others; repeated points, or points and centre on a twisted cubic: a second
     * null vector) the SVD of the system, which tests the rank on σ */
    if (!poi_normal_accurate(ratio2 * trN, trN, POI_NORMAL_TOL) &&
        (st = dlt_by_qr(n, row, ctx, w, u)) != PO_OK)
        return st;
    if (!poi_finite(u, 12))
        return PO_EDEGENERATE;
    return PO_OK;
}

po_status poi_dlt_w(size_t n, poi_dlt_row_fn row, const void *ctx, const double *w,
                    double u[12])
{
    dlt_moments mo;
    size_t i;
    int k;
    memset(&mo, 0, sizeof mo);
    for (i = 0; i < n; i++) {
        double Xc[4], q[10], uu, vv, om = w ? w[i] : 1.0, r;
        row(ctx, i, &uu, &vv, Xc);
        q[0] = Xc[0] * Xc[0]; q[1] = Xc[0] * Xc[1]; q[2] = Xc[0] * Xc[2];
        q[3] = Xc[0] * Xc[3]; q[4] = Xc[1] * Xc[1]; q[5] = Xc[1] * Xc[2];
        q[6] = Xc[1] * Xc[3]; q[7] = Xc[2] * Xc[2]; q[8] = Xc[2] * Xc[3];
        q[9] = Xc[3] * Xc[3];
        r = uu * uu + vv * vv;
        for (k = 0; k < 10; k++) {
            double qw = om * q[k];
            mo.M[k] += qw;
            mo.Cu[k] += uu * qw;
            mo.Cv[k] += vv * qw;
            mo.D[k] += r * qw;
        }
    }
    return dlt_solve(&mo, n, row, ctx, w, DLT_W_SCHUR_TOL, u);
}

po_status po_dlt(size_t n, const double *x, const double *X, double P[12])
{
    dlt_moments mo;
    poi_cond2 t2;
    poi_cond3 t3;
    double u[12];
    size_t i;
    int k;
    po_status st;
    if (!x || !X || !P || !poi_count_ok(n))
        return PO_EINVAL;
    if (n < 6)
        return PO_ETOOFEW;
    /* pass 1: Hartley conditioning of both point sets, the same T, S as po_conditioning2/3,
     * in one fused pass: sums shifted by the first point (no cancellation in the variance),
     * and the finiteness check folded in (v·0 is 0 for finite v, NaN otherwise) */
    {
        poi_cond_acc a2, a3;
        double chk = 0.0;
        poi_cond_acc_init(&a2);
        poi_cond_acc_init(&a3);
        for (i = 0; i < n; i++) {
            const double *xi = x + 3 * i, *Xi = X + 4 * i;
            double iw, e[2];
            chk += xi[0] * 0.0 + xi[1] * 0.0 + xi[2] * 0.0 + Xi[0] * 0.0 + Xi[1] * 0.0 +
                   Xi[2] * 0.0 + Xi[3] * 0.0;
            if (!(fabs(xi[2]) > POI_TOL_INFINITY * (fabs(xi[0]) + fabs(xi[1]))))
                /* the two constraints need w' ≠ 0: an image point at infinity */
                return poi_finite(x, 3 * n) && poi_finite(X, 4 * n) ? PO_EDEGENERATE
                                                                    : PO_ENONFINITE;
            iw = 1.0 / xi[2];
            e[0] = xi[0] * iw;
            e[1] = xi[1] * iw;
            poi_cond_acc_add(&a2, 2, e);
            if (fabs(Xi[3]) > POI_TOL_INFINITY * (fabs(Xi[0]) + fabs(Xi[1]) + fabs(Xi[2]))) {
                double iW = 1.0 / Xi[3], E[3];
                for (k = 0; k < 3; k++)
                    E[k] = Xi[k] * iW;
                poi_cond_acc_add(&a3, 3, E);
            }
        }
        if (chk != 0.0)
            return PO_ENONFINITE;
        if (poi_cond_acc_finish2(&a2, &t2) != PO_OK || poi_cond_acc_finish3(&a3, &t3) != PO_OK)
            return PO_EDEGENERATE;
    }
    /* pass 2: the four moment matrices of the conditioned points (~50 flops a point) */
    memset(&mo, 0, sizeof mo);
    {
        double sc2[2], sc3[3];
        sc2[0] = t2.s * t2.c[0];
        sc2[1] = t2.s * t2.c[1];
        for (k = 0; k < 3; k++)
            sc3[k] = t3.s * t3.c[k];
        /* four points per round: the 40 sums are loaded and stored a quarter as often */
        for (i = 0; i < n; i += 4) {
            double pr[4][10], wu[4], wv[4], wr[4];
            int h;
            for (h = 0; h < 4; h++) {
                size_t ih = i + (size_t)h < n ? i + (size_t)h : i;
                const double *xi = x + 3 * ih, *Xi = X + 4 * ih;
                double Xc[4], f = t2.s / xi[2], uu, vv, *q = pr[h];
                uu = xi[0] * f - sc2[0];
                vv = xi[1] * f - sc2[1];
                if (fabs(Xi[3]) > POI_TOL_INFINITY * (fabs(Xi[0]) + fabs(Xi[1]) + fabs(Xi[2]))) {
                    double g = t3.s / Xi[3];
                    Xc[0] = Xi[0] * g - sc3[0];
                    Xc[1] = Xi[1] * g - sc3[1];
                    Xc[2] = Xi[2] * g - sc3[2];
                    Xc[3] = 1.0;
                } else {
                    condition_point3(Xi, &t3, Xc);
                }
                q[0] = Xc[0] * Xc[0]; q[1] = Xc[0] * Xc[1]; q[2] = Xc[0] * Xc[2];
                q[3] = Xc[0] * Xc[3]; q[4] = Xc[1] * Xc[1]; q[5] = Xc[1] * Xc[2];
                q[6] = Xc[1] * Xc[3]; q[7] = Xc[2] * Xc[2]; q[8] = Xc[2] * Xc[3];
                q[9] = Xc[3] * Xc[3];
                if (i + (size_t)h >= n) /* past the end: a duplicate that weighs 0 */
                    for (k = 0; k < 10; k++)
                        q[k] = 0.0;
                wu[h] = uu;
                wv[h] = vv;
                wr[h] = uu * uu + vv * vv;
            }
            for (k = 0; k < 10; k++) {
                mo.M[k] += (pr[0][k] + pr[1][k]) + (pr[2][k] + pr[3][k]);
                mo.Cu[k] += (wu[0] * pr[0][k] + wu[1] * pr[1][k]) +
                            (wu[2] * pr[2][k] + wu[3] * pr[3][k]);
                mo.Cv[k] += (wv[0] * pr[0][k] + wv[1] * pr[1][k]) +
                            (wv[2] * pr[2][k] + wv[3] * pr[3][k]);
                mo.D[k] += (wr[0] * pr[0][k] + wr[1] * pr[1][k]) +
                           (wr[2] * pr[2][k] + wr[3] * pr[3][k]);
            }
        }
    }
    {
        dlt_points dp;
        dp.x = x;
        dp.X = X;
        dp.t2 = &t2;
        dp.t3 = &t3;
        if ((st = dlt_solve(&mo, n, dlt_point_row, &dp, NULL, DLT_SCHUR_TOL, u)) != PO_OK)
            return st;
    }
    uncondition_unit(u, &t2, &t3, P);
    return PO_OK;
}

/* ---- DLT from lines ------------------------------------------------------------------------ */

/* the conditioned line, unit norm (the foot points condition the lines: conditioning.h) */
static void unit_line(double *v, size_t n)
{
    double nr = poi_norm(v, n);
    size_t k;
    for (k = 0; k < n; k++)
        v[k] /= nr;
}

/*
 * Plane through two rays given in dual coordinates (rows of P̄): the null vector of
 * (B(D1); B(D2)) (8×4), as B(L̄) A = 0 iff the plane A contains L (A ∩ L = −B(L̄) A, EN §2).
 * Returns 0 when the two rays do not span one plane (second singular value ≈ 0).
 */
static int plane_of_rays(const double D1[6], const double D2[6], double A[4])
{
    double B[32], sv[4];
    po_join_matrix_line(D1, B);
    po_join_matrix_line(D2, B + 16);
    if (poi_nullvec_4(8, B, sv, A, NULL) != PO_OK)
        return 0;
    return sv[2] > DEGENERATE_RATIO * sv[0];
}

/*
 * P from an estimated P̄ (end of EN §4.2): each row of P is the plane of two principal
 * rays, 1 = (3∩1) ∧ (1∩2), 2 = (1∩2) ∧ (2∩3), 3 = (2∩3) ∧ (3∩1); the planes come with
 * unknown scales α_k, fixed by P̄ = (2∧3, 3∧1, 1∧2): α2 α3 = μ σ1, α3 α1 = μ σ2,
 * α1 α2 = μ σ3 with σ_k the least-squares ratio of row k of P̄ to the join of the unit
 * planes, μ = ±1 chosen so that all αk² = μ σi σj / σk are positive.
 */
static int p_from_pbar(const double Pb[18], double P[12])
{
    double pl[3][4], J[6], sig[3], al[3], mu;
    int k, i;
    if (!plane_of_rays(Pb + 6, Pb + 12, pl[0]) || !plane_of_rays(Pb + 12, Pb, pl[1]) ||
        !plane_of_rays(Pb, Pb + 6, pl[2]))
        return 0;
    for (k = 0; k < 3; k++) {
        double nj;
        po_join_points3(pl[(k + 1) % 3], pl[(k + 2) % 3], J);
        nj = 0.0;
        sig[k] = 0.0;
        for (i = 0; i < 6; i++) {
            sig[k] += Pb[6 * k + i] * J[i];
            nj += J[i] * J[i];
        }
        if (!(nj > 0.0))
            return 0;
        sig[k] /= nj;
    }
    if (!(fabs(sig[0] * sig[1] * sig[2]) > 0.0))
        return 0;
    mu = sig[0] * sig[1] * sig[2] > 0.0 ? 1.0 : -1.0;
    al[0] = sqrt(mu * sig[1] * sig[2] / sig[0]);
    al[1] = copysign(sqrt(mu * sig[2] * sig[0] / sig[1]), mu * sig[2]); /* α1 α2 = μ σ3 */
    al[2] = copysign(sqrt(mu * sig[0] * sig[1] / sig[2]), mu * sig[1]); /* α3 α1 = μ σ2 */
    for (k = 0; k < 3; k++)
        for (i = 0; i < 4; i++)
            P[4 * k + i] = al[k] * pl[k][i];
    return 1;
}

po_status po_dlt_lines(size_t n, const double *l, const double *L, double P[12])
{
    poi_cond_acc a2, a3;
    poi_cond2 t2;
    poi_cond3 t3;
    poi_qr q;
    double Vt[18 * 18], sv[18], Pc[12];
    const double *pb = Vt + 17 * 18;
    size_t i;
    int k, j;
    po_status st;
    if (!l || !L || !P || !poi_count_ok(n))
        return PO_EINVAL;
    if (n < 9)
        return PO_ETOOFEW;
    if (!poi_finite(l, 3 * n) || !poi_finite(L, 6 * n))
        return PO_ENONFINITE;
    poi_cond_acc_init(&a2);
    poi_cond_acc_init(&a3);
    for (i = 0; i < n; i++) {
        double e2[2], e3[3];
        if (!poi_line_foot2(l + 3 * i, e2) || !poi_line_foot3(L + 6 * i, e3))
            return PO_EDEGENERATE; /* a line at infinity, or a zero vector */
        poi_cond_acc_add(&a2, 2, e2);
        poi_cond_acc_add(&a3, 3, e3);
    }
    if (poi_cond_acc_finish2(&a2, &t2) != PO_OK || poi_cond_acc_finish3(&a3, &t3) != PO_OK)
        return PO_EDEGENERATE;
    /* the constraints e_kᵀ P̄ L = 0, k = 1, 2, of the conditioned line pair */
    poi_qr_init(&q, 18);
    for (i = 0; i < n; i++) {
        double lc[3], Lc[6], e1[3], e2[3], r1[18], r2[18];
        poi_cond2_apply_line(&t2, l + 3 * i, lc);
        unit_line(lc, 3);
        poi_cond3_apply_line(&t3, L + 6 * i, Lc);
        unit_line(Lc, 6);
        poi_complement3(lc, e1, e2);
        for (k = 0; k < 3; k++)
            for (j = 0; j < 6; j++) {
                r1[6 * k + j] = e1[k] * Lc[j];
                r2[6 * k + j] = e2[k] * Lc[j];
            }
        poi_qr_add(&q, r1);
        poi_qr_add(&q, r2);
    }
    /* the null vector pb (last row of Vt) of the factor, which the SVD destroys: no copy of
     * it on the stack (the stack bound of embedded builds, tools/stack-usage.sh) */
    st = poi_svd_inplace(18, 18, q.R, sv, NULL, Vt);
    if (st != PO_OK)
        return st;
    /* rank on σ of the system itself (POI_RANK_TOL: a line far from the others is no rank
     * loss) */
    if (!(sv[16] > POI_RANK_TOL * sv[0]))
        return PO_EDEGENERATE;
    if (!p_from_pbar(pb, Pc))
        return PO_EDEGENERATE;
    uncondition_unit(Pc, &t2, &t3, P);
    return PO_OK;
}

/* ---- DLT from points and lines together ------------------------------------------------------ */

po_status po_dlt_points_lines(size_t np, const double *x, const double *X, size_t nl,
                              const double *l, const double *YZ, const double *w,
                              double P[12])
{
    poi_cond_acc a2, a3;
    poi_cond2 t2;
    poi_cond3 t3;
    poi_qr q;
    double Vt[12 * 12], sv[12];
    const double *u = Vt + 11 * 12;
    size_t i;
    int k;
    po_status st;
    if (!P || (np > 0 && (!x || !X)) || (nl > 0 && (!l || !YZ)) || !poi_count_ok(np) ||
        !poi_count_ok(nl))
        return PO_EINVAL;
    if (2 * np + 2 * nl < 11 || np + nl < 4)
        return PO_ETOOFEW;
    if ((np > 0 && (!poi_finite(x, 3 * np) || !poi_finite(X, 4 * np))) ||
        (nl > 0 && (!poi_finite(l, 3 * nl) || !poi_finite(YZ, 8 * nl))) ||
        (w && nl > 0 && !poi_finite(w, nl)))
        return PO_ENONFINITE;
    if (w)
        for (i = 0; i < nl; i++)
            if (!(w[i] > 0.0))
                return PO_EINVAL;
    for (i = 0; i < np + 2 * nl; i++) /* a zero object point is no point (NaN below) */
        if (!(poi_norm(i < np ? X + 4 * i : YZ + 4 * (i - np), 4) > 0.0))
            return PO_EDEGENERATE;
    /* conditioning from the image points and the foot points of the image lines, the
     * object points and the points of the object lines */
    poi_cond_acc_init(&a2);
    poi_cond_acc_init(&a3);
    for (i = 0; i < np; i++)
        if (!cond_add_pair(&a2, &a3, x + 3 * i, X + 4 * i))
            return PO_EDEGENERATE;
    for (i = 0; i < nl; i++) {
        double e[2];
        if (!poi_line_foot2(l + 3 * i, e))
            return PO_EDEGENERATE;
        poi_cond_acc_add(&a2, 2, e);
        cond_add_finite3(&a3, YZ + 8 * i);
        cond_add_finite3(&a3, YZ + 8 * i + 4);
    }
    if (poi_cond_acc_finish2(&a2, &t2) != PO_OK || poi_cond_acc_finish3(&a3, &t3) != PO_OK)
        return PO_EDEGENERATE;
    poi_qr_init(&q, 12);
    for (i = 0; i < np; i++) {
        const double *xi = x + 3 * i;
        double Xc[4], r1[12], r2[12], uu, vv;
        uu = t2.s * (xi[0] / xi[2] - t2.c[0]);
        vv = t2.s * (xi[1] / xi[2] - t2.c[1]);
        condition_point3(X + 4 * i, &t3, Xc);
        for (k = 0; k < 4; k++) {
            /* EN §4.2: (−Xᵀ, 0ᵀ, x' Xᵀ) and (0ᵀ, −Xᵀ, y' Xᵀ) */
            r1[k] = -Xc[k]; r1[4 + k] = 0.0;    r1[8 + k] = uu * Xc[k];
            r2[k] = 0.0;    r2[4 + k] = -Xc[k]; r2[8 + k] = vv * Xc[k];
        }
        poi_qr_add(&q, r1);
        poi_qr_add(&q, r2);
    }
    for (i = 0; i < nl; i++) {
        double lc[3], nab, wi = w ? w[i] : 1.0;
        int h;
        poi_cond2_apply_line(&t2, l + 3 * i, lc);
        /* scale: lᵀ x = signed distance for x = (x, y, 1), like one point coordinate */
        nab = hypot(lc[0], lc[1]);
        for (k = 0; k < 3; k++)
            lc[k] *= wi / nab;
        for (h = 0; h < 2; h++) {
            double Yc[4], r[12];
            condition_point3(YZ + 8 * i + 4 * h, &t3, Yc);
            for (k = 0; k < 4; k++) {
                /* lᵀ P Y = l1 (1·Y) + l2 (2·Y) + l3 (3·Y) */
                r[k] = lc[0] * Yc[k];
                r[4 + k] = lc[1] * Yc[k];
                r[8 + k] = lc[2] * Yc[k];
            }
            poi_qr_add(&q, r);
        }
    }
    if (!poi_finite(q.R, 144))
        return PO_EDEGENERATE; /* subnormal or huge coordinates: the conditioning overflowed */
    /* the null vector u (last row of Vt) of the factor, destroyed by the SVD (the stack
     * bound of embedded builds) */
    st = poi_svd_inplace(12, 12, q.R, sv, NULL, Vt);
    if (st != PO_OK)
        return st;
    /* rank on σ of the system itself (POI_RANK_TOL: a point far from the others shrinks σ11
     * with the square of its distance, and is no rank loss) */
    if (!(sv[10] > POI_RANK_TOL * sv[0]))
        return PO_EDEGENERATE;
    uncondition_unit(u, &t2, &t3, P);
    return PO_OK;
}

/* ---- geometric refinement (reprojection error) ------------------------------------------- */

/*
 * Gauss-Newton / Levenberg-Marquardt on the reprojection error, in conditioned
 * coordinates (a similarity of the image: the same minimiser as in pixels). The Jacobian
 * of (a/c, b/c), a, b, c = 1·X, 2·X, 3·X, has the same block structure as the DLT:
 * JᵀJ = (M/c², 0, −a M/c³; 0, M/c², −b M/c³; …, (a² + b²) M/c⁴) with M = X Xᵀ per point,
 * so it is streamed in O(n) without allocation. The gauge ‖P‖ = 1 is fixed by a penalty on
 * the step along P (poi_lm's gauge), and P is renormalised after each step.
 */
static double refine_cost(size_t n, const double *x, const double *X, const poi_cond2 *t2,
                          const poi_cond3 *t3, const double Pc[12],
                          double JtJ[144], double Jtr[12])
{
    double cost = 0.0;
    size_t i;
    int k, j;
    if (JtJ) {
        memset(JtJ, 0, sizeof(double) * 144);
        memset(Jtr, 0, sizeof(double) * 12);
    }
    for (i = 0; i < n; i++) {
        const double *xi = x + 3 * i;
        double Xc[4], a, b, c, u, v, rx, ry, ic;
        condition_point3(X + 4 * i, t3, Xc);
        u = t2->s * (xi[0] / xi[2] - t2->c[0]);
        v = t2->s * (xi[1] / xi[2] - t2->c[1]);
        a = poi_dot4(Pc, Xc);
        b = poi_dot4(Pc + 4, Xc);
        c = poi_dot4(Pc + 8, Xc);
        if (!(fabs(c) > 1e-300))
            return HUGE_VAL;
        ic = 1.0 / c;
        rx = a * ic - u;
        ry = b * ic - v;
        cost += rx * rx + ry * ry;
        if (JtJ) {
            /* rows of J: (X/c, 0, −a X/c²) and (0, X/c, −b X/c²) */
            double w11 = ic * ic, w13 = -a * ic * ic * ic, w23 = -b * ic * ic * ic;
            double w33 = (a * a + b * b) * ic * ic * ic * ic;
            for (k = 0; k < 4; k++) {
                for (j = 0; j < 4; j++) {
                    double m = Xc[k] * Xc[j];
                    JtJ[12 * k + j] += w11 * m;
                    JtJ[12 * (4 + k) + 4 + j] += w11 * m;
                    JtJ[12 * k + 8 + j] += w13 * m;
                    JtJ[12 * (4 + k) + 8 + j] += w23 * m;
                    JtJ[12 * (8 + k) + 8 + j] += w33 * m;
                }
                Jtr[k] += rx * ic * Xc[k];
                Jtr[4 + k] += ry * ic * Xc[k];
                Jtr[8 + k] -= (a * rx + b * ry) * ic * ic * Xc[k];
            }
        }
    }
    if (JtJ) /* the lower blocks by symmetry */
        for (k = 0; k < 12; k++)
            for (j = 0; j < k; j++)
                JtJ[12 * k + j] = JtJ[12 * j + k];
    return cost;
}

/* The refinement's damping: μ = 1e-4 × diag(JᵀJ) (near Gauss–Newton: the DLT's start is
 * close), ×10 per rejected step up to 1e8 (beyond, no step lowers the cost), ÷10 per
 * accepted one down to 1e-8; a step that keeps the cost is taken (and then ends the loop);
 * 50 linearisations, a relative decrease ≤ 1e-12 is the minimum to double precision. A
 * singular damped system is degenerate input (the gauge term makes it regular otherwise). */
static const poi_lm_policy REFINE_LM = {
    .lambda0 = 1e-4, .up = 10.0, .down = 10.0, .cap = 1e8, .floor = 1e-8, .floor_clamps = 1,
    .max_iter = 50, .accept_equal = 1, .rel_tol = POI_LM_REL_TOL, .singular = PO_EDEGENERATE};

po_status po_refine_projection(size_t n, const double *x, const double *X, double P[12])
{
    poi_cond2 t2;
    poi_cond3 t3;
    double Pc[12], Q[12], Pn[12], work[POI_LM_WORK(12)], cost;
    poi_lm lm;
    size_t i;
    int k, j, rq;
    if (!x || !X || !P || !poi_count_ok(n))
        return PO_EINVAL;
    if (n < 6)
        return PO_ETOOFEW;
    if (!poi_finite(x, 3 * n) || !poi_finite(X, 4 * n) || !poi_finite(P, 12))
        return PO_ENONFINITE;
    {
        poi_cond_acc a2, a3;
        poi_cond_acc_init(&a2);
        poi_cond_acc_init(&a3);
        for (i = 0; i < n; i++)
            if (!cond_add_pair(&a2, &a3, x + 3 * i, X + 4 * i))
                return PO_EDEGENERATE;
        if (poi_cond_acc_finish2(&a2, &t2) != PO_OK || poi_cond_acc_finish3(&a3, &t3) != PO_OK)
            return PO_EDEGENERATE;
    }
    /* Pc = T P S⁻¹, T = (s2 I, −s2 c2; 0 1), S⁻¹ = (I/s3, c3; 0 1) */
    for (k = 0; k < 4; k++) {
        Q[k] = t2.s * (P[k] - t2.c[0] * P[8 + k]);
        Q[4 + k] = t2.s * (P[4 + k] - t2.c[1] * P[8 + k]);
        Q[8 + k] = P[8 + k];
    }
    for (k = 0; k < 3; k++) {
        double *q = Q + 4 * k, t = 0.0;
        for (j = 0; j < 3; j++) {
            t += q[j] * t3.c[j];
            q[j] /= t3.s;
        }
        q[3] += t;
    }
    {
        double nq = poi_norm(Q, 12);
        for (k = 0; k < 12; k++)
            Pc[k] = Q[k] / nq;
    }
    cost = refine_cost(n, x, X, &t2, &t3, Pc, NULL, NULL);
    if (!isfinite(cost))
        return PO_EDEGENERATE; /* a point on the principal plane 3 of P */
    poi_lm_start(&lm, &REFINE_LM, 12, work, cost);
    lm.gauge = Pc; /* ‖P‖ = 1: no step along P itself */
    while ((rq = poi_lm_next(&lm)) != POI_LM_DONE) {
        if (rq == POI_LM_LINEARIZE) {
            refine_cost(n, x, X, &t2, &t3, Pc, lm.N, lm.g);
            for (k = 0; k < 12; k++)
                lm.g[k] = -lm.g[k];
        } else if (rq == POI_LM_TRIAL) {
            double nn;
            for (k = 0; k < 12; k++)
                Pn[k] = Pc[k] + lm.delta[k];
            nn = poi_norm(Pn, 12);
            for (k = 0; k < 12; k++)
                Pn[k] /= nn;
            lm.trial = refine_cost(n, x, X, &t2, &t3, Pn, NULL, NULL);
        } else {
            memcpy(Pc, Pn, sizeof Pc);
        }
    }
    if (lm.status != PO_OK)
        return lm.status;
    uncondition_unit(Pc, &t2, &t3, P);
    return PO_OK;
}
