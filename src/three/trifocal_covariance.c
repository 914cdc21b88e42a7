/*
 * The precision of three-image results (conventions: docs/uncertainty.md): the
 * covariance of a transferred point (EN (7) / DE (25)) by the Jacobian of
 * po_trifocal_transfer itself, and the covariance of the maximum-likelihood tensor of
 * po_trifocal_optimal from the normal equations of its bundle (H&Z 2004, 5.2; Förstner &
 * Wrobel 4.2), the 3×3 point blocks eliminated (Schur complement) and the 6 gauge freedoms
 * of P1 = [I | 0] removed by an inner constraint, then propagated to the unit tensor.
 */
#include <math.h>
#include <string.h>

#include "conditioning.h"
#include "internal.h"
#include "linalg.h"
#include "porient/three_images.h"
#include "three_internal.h"
#include "uncertain.h"
#define LA_N 4
#include "small_tmpl.h"

#define NC 24 /* camera parameters of the bundle: P2, P3 (P1 = [I | 0]) */
#define NG 6  /* gauge freedoms: H = [I 0; vᵀ λ] (4) and the scales of P2, P3 (2) */
#define NR (NC - NG)

/* ---- transfer ---- */

/* G = Σ_i x_i T_i */
static void contract(const double T[27], const double x[3], double G[9])
{
    int m;
    for (m = 0; m < 9; m++)
        G[m] = x[0] * T[m] + x[1] * T[9 + m] + x[2] * T[18 + m];
}

/* the pair of columns of G po_trifocal_transfer crosses for the epipolar line (the
 * largest cross product, the first on ties) */
static int epipolar_pair(const double G[9])
{
    double best = -1.0;
    int a, pick = 0;
    for (a = 0; a < 3; a++) {
        int b = (a + 1) % 3;
        const double ca[3] = {G[a], G[3 + a], G[6 + a]}, cb[3] = {G[b], G[3 + b], G[6 + b]};
        double c[3], nrm;
        poi_cross3(ca, cb, c);
        nrm = poi_dot3(c, c);
        if (nrm > best) {
            best = nrm;
            pick = a;
        }
    }
    return pick;
}

/*
 * y = Gᵀ l2 of po_trifocal_transfer (x3 ≅ y) and its derivative dy in the direction
 * (dT, dx1, dx2): G = Σ x1_i T_i, le = the cross product of columns a, a+1 of G (the
 * epipolar line of x1), l2 = the line through x2 perpendicular to le. The product rule
 * through each step; the pair a is held fixed (it is locally constant).
 */
static void transfer_dir(const double T[27], const double x1[3], const double x2[3], int a,
                         const double dT[27], const double dx1[3], const double dx2[3],
                         double y[3], double dy[3])
{
    double G[9], dG[9], ca[3], cb[3], dca[3], dcb[3], le[3], dle[3], t[3], l2[3], dl2[3];
    int b = (a + 1) % 3, i, k;
    contract(T, x1, G);
    contract(T, dx1, dG);
    for (i = 0; i < 9; i++)
        dG[i] += x1[0] * dT[i] + x1[1] * dT[9 + i] + x1[2] * dT[18 + i];
    for (i = 0; i < 3; i++) {
        ca[i] = G[3 * i + a];
        cb[i] = G[3 * i + b];
        dca[i] = dG[3 * i + a];
        dcb[i] = dG[3 * i + b];
    }
    poi_cross3(ca, cb, le);
    poi_cross3(dca, cb, dle);
    poi_cross3(ca, dcb, t);
    for (i = 0; i < 3; i++)
        dle[i] += t[i];
    l2[0] = le[1] * x2[2];
    l2[1] = -le[0] * x2[2];
    l2[2] = le[0] * x2[1] - le[1] * x2[0];
    dl2[0] = dle[1] * x2[2] + le[1] * dx2[2];
    dl2[1] = -dle[0] * x2[2] - le[0] * dx2[2];
    dl2[2] = dle[0] * x2[1] + le[0] * dx2[1] - dle[1] * x2[0] - le[1] * dx2[0];
    for (k = 0; k < 3; k++) {
        y[k] = l2[0] * G[k] + l2[1] * G[3 + k] + l2[2] * G[6 + k];
        dy[k] = dl2[0] * G[k] + dl2[1] * G[3 + k] + dl2[2] * G[6 + k] + l2[0] * dG[k] +
                l2[1] * dG[3 + k] + l2[2] * dG[6 + k];
    }
}

/* S (2×2) += J C Jᵀ for J 2×n (rows j0, j1 of stride n), C n×n */
static void add_cov(int n, const double *J, const double *C, double S[4])
{
    int a, b, i, j;
    for (a = 0; a < 2; a++)
        for (b = 0; b < 2; b++) {
            double s = 0.0;
            for (i = 0; i < n; i++) {
                double ci = 0.0;
                for (j = 0; j < n; j++)
                    ci += C[n * i + j] * J[n * b + j];
                s += J[n * a + i] * ci;
            }
            S[2 * a + b] += s;
        }
}

po_status po_trifocal_transfer_covariance(const double T[27], const double cov_T[729],
                                          const double x1[3], const double cov_x1[4],
                                          const double x2[3], const double cov_x2[4],
                                          double x3[2], double cov_x3[4])
{
    double u1[3], u2[3], y3[3], JT[2 * 27], J1[4], J2[4], S[4] = {0.0, 0.0, 0.0, 0.0};
    double zero27[27], zero3[3] = {0.0, 0.0, 0.0}, G[9], y[3], dy[3];
    po_status st;
    int a, m, i;
    if (!T || !x1 || !x2 || !x3 || !cov_x3)
        return PO_EINVAL;
    if ((st = poi_check_cov(27, cov_T)) != PO_OK || (st = poi_check_cov(2, cov_x1)) != PO_OK ||
        (st = poi_check_cov(2, cov_x2)) != PO_OK)
        return st;
    /* the value and its codes are po_trifocal_transfer's */
    if ((st = po_trifocal_transfer(T, x1, x2, y3)) != PO_OK)
        return st;
    if (x1[2] == 0.0 || x2[2] == 0.0 || y3[2] != 1.0)
        return PO_EDEGENERATE; /* at infinity: no pixel coordinates, no 2×2 covariance */
    for (i = 0; i < 3; i++) {
        u1[i] = x1[i] / x1[2];
        u2[i] = x2[i] / x2[2];
    }
    contract(T, u1, G);
    a = epipolar_pair(G);
    memset(zero27, 0, sizeof zero27);
    /* x3 = (y0/y2, y1/y2): dx3_c = (dy_c − x3_c dy2) / y2 */
    for (m = 0; m < 27 + 4; m++) {
        double dT[27], d1[3] = {0.0, 0.0, 0.0}, d2[3] = {0.0, 0.0, 0.0}, *col0, *col1;
        const double *pT = zero27, *p1 = zero3, *p2 = zero3;
        if (m < 27) {
            memset(dT, 0, sizeof dT);
            dT[m] = 1.0;
            pT = dT;
            col0 = JT + m;
            col1 = JT + 27 + m;
        } else if (m < 29) {
            d1[m - 27] = 1.0;
            p1 = d1;
            col0 = J1 + (m - 27);
            col1 = J1 + 2 + (m - 27);
        } else {
            d2[m - 29] = 1.0;
            p2 = d2;
            col0 = J2 + (m - 29);
            col1 = J2 + 2 + (m - 29);
        }
        transfer_dir(T, u1, u2, a, pT, p1, p2, y, dy);
        *col0 = (dy[0] - y[0] / y[2] * dy[2]) / y[2];
        *col1 = (dy[1] - y[1] / y[2] * dy[2]) / y[2];
    }
    if (cov_T)
        add_cov(27, JT, cov_T, S);
    if (cov_x1)
        add_cov(2, J1, cov_x1, S);
    if (cov_x2)
        add_cov(2, J2, cov_x2, S);
    if (!poi_finite(S, 4))
        return PO_ENONFINITE;
    x3[0] = y3[0];
    x3[1] = y3[1];
    cov_x3[0] = S[0];
    cov_x3[1] = cov_x3[2] = 0.5 * (S[1] + S[2]);
    cov_x3[3] = S[3];
    return PO_OK;
}

/* ---- the maximum-likelihood tensor ---- */

/* the 2×2 weight (inverse covariance) of point i of an image: cov (n×4) or σ² I */
static int point_weight(const double *cov, size_t i, double sigma, double W[4])
{
    double C[4], det;
    if (!cov) {
        W[0] = W[3] = 1.0 / (sigma * sigma);
        W[1] = W[2] = 0.0;
        return 1;
    }
    memcpy(C, cov + 4 * i, sizeof C);
    det = C[0] * C[3] - C[1] * C[2];
    if (!(det > 0.0) || !(C[0] > 0.0))
        return 0;
    W[0] = C[3] / det;
    W[1] = W[2] = -0.5 * (C[1] + C[2]) / det;
    W[3] = C[0] / det;
    return 1;
}

/* residual r = π(P X) − x and its Jacobians for X = (a, b, 1, ρ): Jp (2×3, by a, b, ρ) and
 * Jc (2×12, by the entries of P); 0 if the point projects to infinity */
static int project_lin(const double P[12], const double X[4], const double x[3], double r[2],
                       double Jp[6], double Jc[24])
{
    double z[3], D[6];
    int i, c;
    for (i = 0; i < 3; i++)
        z[i] = poi_dot4(P + 4 * i, X);
    if (!(fabs(z[2]) > 0.0))
        return 0;
    r[0] = z[0] / z[2] - x[0] / x[2];
    r[1] = z[1] / z[2] - x[1] / x[2];
    /* ∂π/∂z */
    D[0] = 1.0 / z[2]; D[1] = 0.0;        D[2] = -z[0] / (z[2] * z[2]);
    D[3] = 0.0;        D[4] = 1.0 / z[2]; D[5] = -z[1] / (z[2] * z[2]);
    for (i = 0; i < 2; i++) {
        const int col[3] = {0, 1, 3};
        for (c = 0; c < 3; c++)
            Jp[3 * i + c] = D[3 * i] * P[col[c]] + D[3 * i + 1] * P[4 + col[c]] +
                            D[3 * i + 2] * P[8 + col[c]];
        if (Jc)
            for (c = 0; c < 12; c++)
                Jc[12 * i + c] = D[3 * i + c / 4] * X[c % 4];
    }
    return 1;
}

/* the ML point X = (a, b, 1, ρ) of one triplet given the cameras: Gauss–Newton from the
 * point of image 1 at the depth fitting images 2, 3 linearly; 0 if it fails */
static int ml_point(const double *P[3], const double *x[3], const double W[3][4], double X[4])
{
    double num = 0.0, den = 0.0;
    int k, it, i;
    X[0] = x[0][0] / x[0][2];
    X[1] = x[0][1] / x[0][2];
    X[2] = 1.0;
    X[3] = 0.0;
    /* (row_c − u_c row_3)·X = 0 in images 2, 3, linear in ρ */
    for (k = 1; k < 3; k++)
        for (i = 0; i < 2; i++) {
            const double *Pk = P[k], u = x[k][i] / x[k][2];
            double c = 0.0, d = Pk[4 * i + 3] - u * Pk[11];
            int j;
            for (j = 0; j < 3; j++)
                c += (Pk[4 * i + j] - u * Pk[8 + j]) * X[j];
            num += c * d;
            den += d * d;
        }
    if (!(den > 0.0))
        return 0;
    X[3] = -num / den;
    for (it = 0; it < 30; it++) {
        double N[9] = {0}, g[3] = {0}, step = 0.0;
        for (k = 0; k < 3; k++) {
            double r[2], Jp[6];
            int p, q;
            if (!project_lin(P[k], X, x[k], r, Jp, NULL))
                return 0;
            for (p = 0; p < 3; p++) {
                double wr0 = W[k][0] * Jp[p] + W[k][2] * Jp[3 + p];
                double wr1 = W[k][1] * Jp[p] + W[k][3] * Jp[3 + p];
                g[p] += wr0 * r[0] + wr1 * r[1];
                for (q = 0; q < 3; q++)
                    N[3 * p + q] += wr0 * Jp[q] + wr1 * Jp[3 + q];
            }
        }
        if (poi_solve(3, N, g) != PO_OK)
            return 0;
        X[0] -= g[0];
        X[1] -= g[1];
        X[3] -= g[2];
        step = fabs(g[0]) + fabs(g[1]) + fabs(g[2]) * (1.0 + fabs(X[3]));
        if (step < 1e-14 * (1.0 + fabs(X[0]) + fabs(X[1])))
            break;
    }
    return poi_finite(X, 4);
}

/* the six gauge directions of the camera parameters (rows of Q): P_k → P_k H for
 * H = I + [0 0; vᵀ μ] (P_k's last column into its first three, and into itself), the same
 * for both cameras, and the scale of each camera */
static void gauge_directions(const double P2[12], const double P3[12], double Q[NG][NC])
{
    const double *P[2];
    int g, k, r;
    P[0] = P2;
    P[1] = P3;
    memset(Q, 0, sizeof(double) * NG * NC);
    for (k = 0; k < 2; k++)
        for (r = 0; r < 3; r++) {
            for (g = 0; g < 4; g++)
                Q[g][12 * k + 4 * r + g] = P[k][4 * r + 3];
            for (g = 0; g < 4; g++)
                Q[4 + k][12 * k + 4 * r + g] = P[k][4 * r + g];
        }
}

/* ∂T/∂(P2, P3) (27×24) of T_ijk = r_ji s_k4 − r_j4 s_ki (EN (5)), r = P2, s = P3 */
static void tensor_jacobian(const double R[12], const double S[12], double J[27 * NC])
{
    int i, j, k;
    memset(J, 0, sizeof(double) * 27 * NC);
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            for (k = 0; k < 3; k++) {
                double *row = J + NC * (9 * i + 3 * j + k);
                row[4 * j + i] += S[4 * k + 3];
                row[4 * j + 3] -= S[4 * k + i];
                row[12 + 4 * k + 3] += R[4 * j + i];
                row[12 + 4 * k + i] -= R[4 * j + 3];
            }
}

/*
 * The covariance of the cameras in an inner gauge: the camera parameters are first scaled
 * to a unit diagonal of S (δ = D δ̃, D = diag(S)^−½: the entries of P in pixels differ by
 * orders of magnitude), then Σ̃ = Z (Zᵀ S̃ Z)⁻¹ Zᵀ with Z (24×18) an orthonormal basis of
 * the complement of the scaled gauge directions D⁻¹q (eigenvectors of eigenvalue 0 of
 * their Gram matrix), Σcc = D Σ̃ D. For a gauge-invariant quantity (T up to its scale) any
 * complement gives the same covariance; this one is the best conditioned. 0 if Zᵀ S̃ Z is
 * not positive definite, or a pivot (squared) of its Cholesky factor is ≤ PIVOT_TOL: the
 * tensor is not determined.
 */
#define PIVOT_TOL 1e-14

static int gauge_free_inverse(const double *S, const double Q[NG][NC], double *Scc,
                              double *work)
{
    double *QQ = work, *Z = work + NC * NC, *M = Z + NC * NC, w[NC], d[NC], *Minv = M + NR * NR;
    double e[NR];
    int i, j, g;
    for (i = 0; i < NC; i++) {
        if (!(S[NC * i + i] > 0.0))
            return 0;
        d[i] = 1.0 / sqrt(S[NC * i + i]);
    }
    for (i = 0; i < NC; i++)
        for (j = 0; j < NC; j++) {
            double s = 0.0;
            for (g = 0; g < NG; g++)
                s += Q[g][i] * Q[g][j];
            QQ[NC * i + j] = s / (d[i] * d[j]);
        }
    if (poi_eig_sym(NC, QQ, w, Z) != PO_OK)
        return 0;
    if (!(w[NR - 1] <= 1e-10 * w[NC - 1]) || !(w[NR] > 1e-10 * w[NC - 1]))
        return 0; /* the gauge directions are not 6 independent ones */
    /* M = Zᵀ S̃ Z with Z's first 18 rows (eigenvalue 0), S̃ = D S D */
    for (i = 0; i < NR; i++)
        for (j = 0; j < NR; j++) {
            double s = 0.0;
            int p, q;
            for (p = 0; p < NC; p++) {
                double sp = 0.0;
                for (q = 0; q < NC; q++)
                    sp += S[NC * p + q] * d[q] * Z[NC * j + q];
                s += Z[NC * i + p] * d[p] * sp;
            }
            M[NR * i + j] = s;
        }
    if (!poi_cholesky(NR, M))
        return 0;
    for (i = 0; i < NR; i++) /* relative to the unit diagonal of S̃ */
        if (!(M[NR * i + i] * M[NR * i + i] > PIVOT_TOL))
            return 0;
    for (j = 0; j < NR; j++) { /* column j of M⁻¹ */
        memset(e, 0, sizeof e);
        e[j] = 1.0;
        poi_cholesky_solve(NR, M, e);
        for (i = 0; i < NR; i++)
            Minv[NR * i + j] = e[i];
    }
    for (i = 0; i < NC; i++)
        for (j = 0; j < NC; j++) {
            double s = 0.0;
            int p, q;
            for (p = 0; p < NR; p++) {
                double sq = 0.0;
                for (q = 0; q < NR; q++)
                    sq += Minv[NR * p + q] * Z[NC * q + j];
                s += Z[NC * p + i] * sq;
            }
            Scc[NC * i + j] = d[i] * s * d[j];
        }
    return 1;
}

/* the checks of po_trifocal_optimal_covariance, in the order of the documented codes */
static po_status check_ml(size_t n, const double *const x[3], const double *const cov[3],
                          double sigma, const double *P2, const double *P3, const double *out)
{
    size_t i;
    int k;
    if (!x[0] || !x[1] || !x[2] || !P2 || !P3 || !out || !poi_count_ok(n))
        return PO_EINVAL;
    if (n < 7)
        return PO_ETOOFEW;
    if (!poi_finite(P2, 12) || !poi_finite(P3, 12))
        return PO_ENONFINITE;
    for (k = 0; k < 3; k++) {
        if (!poi_finite(x[k], 3 * n))
            return PO_ENONFINITE;
        if (!cov[k] && !(sigma > 0.0 && isfinite(sigma)))
            return isnan(sigma) ? PO_ENONFINITE : PO_EINVAL;
        for (i = 0; cov[k] && i < n; i++) {
            po_status st = poi_check_cov(2, cov[k] + 4 * i);
            if (st != PO_OK)
                return st;
        }
    }
    for (k = 0; k < 3; k++)
        for (i = 0; i < n; i++)
            if (x[k][3 * i + 2] == 0.0)
                return PO_EDEGENERATE;
    return PO_OK;
}

/* the doubles of ml_covariance's heap block: S, Scc, JT, the work of gauge_free_inverse,
 * the result (off the stack: 34 KiB) */
#define ML_MEM (2 * NC * NC + 27 * NC + 2 * NC * NC + 2 * NR * NR + 729)

/* po_trifocal_optimal_covariance after its checks; mem: ML_MEM doubles */
static po_status ml_covariance(size_t npts, const double *const x[3],
                               const double *const cov[3], double sigma, size_t nseg,
                               const double *const seg[3], double sigma_seg,
                               const double P2[12], const double P3[12], double cov_T[729],
                               double *sigma0, double *mem)
{
    static const double I34[12] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0};
    const double *P[3];
    double *S = mem, *Scc = S + NC * NC, *JT = Scc + NC * NC, *work = JT + 27 * NC;
    double *out = work + 2 * NC * NC + 2 * NR * NR, Q[NG][NC], T[27], nT, omega = 0.0;
    size_t i;
    int k, a, b, c;
    po_status st;
    P[0] = I34; P[1] = P2; P[2] = P3;
    memset(S, 0, sizeof(double) * NC * NC);
    /* the reduced camera system, point by point: S = Σ (Ncc − Wc V⁻¹ Wcᵀ) */
    for (i = 0; i < npts; i++) {
        const double *xi[3];
        double W[3][4], X[4], V[9] = {0}, Vi[9], Wc[NC * 3];
        memset(Wc, 0, sizeof Wc);
        for (k = 0; k < 3; k++) {
            xi[k] = x[k] + 3 * i;
            if (!point_weight(cov[k], i, sigma, W[k]))
                return PO_EINVAL; /* a singular 2×2 point covariance */
        }
        if (!ml_point(P, xi, (const double(*)[4])W, X))
            return PO_EDEGENERATE;
        for (k = 0; k < 3; k++) {
            double r[2], Jp[6], Jc[24], WJp[6], WJc[24];
            if (!project_lin(P[k], X, xi[k], r, Jp, Jc))
                return PO_EDEGENERATE;
            for (c = 0; c < 3; c++) {
                WJp[c] = W[k][0] * Jp[c] + W[k][1] * Jp[3 + c];
                WJp[3 + c] = W[k][2] * Jp[c] + W[k][3] * Jp[3 + c];
            }
            omega += r[0] * (W[k][0] * r[0] + W[k][1] * r[1]) +
                     r[1] * (W[k][2] * r[0] + W[k][3] * r[1]);
            for (a = 0; a < 3; a++)
                for (b = 0; b < 3; b++)
                    V[3 * a + b] += Jp[a] * WJp[b] + Jp[3 + a] * WJp[3 + b];
            if (k == 0)
                continue;
            for (c = 0; c < 12; c++) {
                WJc[c] = W[k][0] * Jc[c] + W[k][1] * Jc[12 + c];
                WJc[12 + c] = W[k][2] * Jc[c] + W[k][3] * Jc[12 + c];
            }
            for (a = 0; a < 12; a++) {
                int ga = 12 * (k - 1) + a;
                for (b = 0; b < 12; b++)
                    S[NC * ga + 12 * (k - 1) + b] += Jc[a] * WJc[b] + Jc[12 + a] * WJc[12 + b];
                for (b = 0; b < 3; b++)
                    Wc[3 * ga + b] += Jc[a] * WJp[b] + Jc[12 + a] * WJp[3 + b];
            }
        }
        if (!poi_inv3(V, Vi, 1e-14))
            return PO_EDEGENERATE;
        for (a = 0; a < NC; a++)
            for (b = 0; b < NC; b++) {
                double s = 0.0;
                int p, q;
                for (p = 0; p < 3; p++)
                    for (q = 0; q < 3; q++)
                        s += Wc[3 * a + p] * Vi[3 * p + q] * Wc[3 * b + q];
                S[NC * a + b] -= s;
            }
    }
    /* the segments of po_trifocal_optimal_segments: their 4×4 line blocks likewise */
    if (nseg && !poi_segments_normals(nseg, seg, sigma_seg, P2, P3, S, &omega))
        return PO_EDEGENERATE;
    gauge_directions(P2, P3, Q);
    if (!gauge_free_inverse(S, (const double(*)[NC])Q, Scc, work))
        return PO_EDEGENERATE;
    /* T = +normalise(T(I|0, P2, P3)) and its Jacobian (I − t tᵀ)/‖T‖ · ∂T/∂P */
    if ((st = po_trifocal_from_projections(I34, P2, P3, T)) != PO_OK)
        return st;
    nT = poi_norm(T, 27);
    if (!(nT > 0.0))
        return PO_EDEGENERATE;
    for (a = 0; a < 27; a++)
        T[a] /= nT;
    tensor_jacobian(P2, P3, JT);
    poi_unit_jacobian27(T, nT, NC, JT, JT);
    for (a = 0; a < 27; a++)
        for (b = a; b < 27; b++) {
            double s = 0.0;
            int p, q;
            for (p = 0; p < NC; p++) {
                double sp = 0.0;
                for (q = 0; q < NC; q++)
                    sp += Scc[NC * p + q] * JT[NC * b + q];
                s += JT[NC * a + p] * sp;
            }
            out[27 * a + b] = s;
        }
    return poi_trifocal_cov_finish(out, 3.0 * (double)npts + 2.0 * (double)nseg - 18.0, omega,
                                   cov_T, sigma0);
}

po_status po_trifocal_optimal_covariance(size_t npts, const double *x1, const double *x2,
                                         const double *x3, const double *cov1,
                                         const double *cov2, const double *cov3, double sigma,
                                         const double P2[12], const double P3[12],
                                         double cov_T[729], double *sigma0)
{
    const double *x[3], *cov[3];
    double *mem;
    po_status st;
    x[0] = x1; x[1] = x2; x[2] = x3;
    cov[0] = cov1; cov[1] = cov2; cov[2] = cov3;
    if ((st = check_ml(npts, x, cov, sigma, P2, P3, cov_T)) != PO_OK)
        return st;
    if (!POI_HAVE_MALLOC)
        return PO_EUNSUPPORTED;
    mem = (double *)poi_malloc(ML_MEM * sizeof(double));
    if (!mem)
        return PO_ENOMEM;
    st = ml_covariance(npts, x, cov, sigma, 0, NULL, 1.0, P2, P3, cov_T, sigma0, mem);
    poi_free(mem);
    return st;
}

/* the checks of po_trifocal_optimal_segments_covariance, in the order of the documented
 * codes (those of the points as check_ml's) */
static po_status check_segments_ml(size_t n, const double *const x[3],
                                   const double *const cov[3], double sigma, size_t m,
                                   const double *const s[3], double sigma_seg,
                                   const double *P2, const double *P3, const double *out)
{
    size_t i;
    int k;
    if (!P2 || !P3 || !out || !poi_count_ok(n) || !poi_count_ok(m))
        return PO_EINVAL;
    for (k = 0; k < 3; k++)
        if ((n && !x[k]) || (m && !s[k]))
            return PO_EINVAL;
    if (4 * n + 2 * m < 26 || 3 * n + 2 * m <= 18) /* determined, and redundant */
        return PO_ETOOFEW;
    if (!poi_finite(P2, 12) || !poi_finite(P3, 12))
        return PO_ENONFINITE;
    if (m && !(sigma_seg > 0.0 && isfinite(sigma_seg)))
        return isnan(sigma_seg) ? PO_ENONFINITE : PO_EINVAL;
    for (k = 0; k < 3; k++) {
        if ((n && !poi_finite(x[k], 3 * n)) || (m && !poi_finite(s[k], 4 * m)))
            return PO_ENONFINITE;
        if (n && !cov[k] && !(sigma > 0.0 && isfinite(sigma)))
            return isnan(sigma) ? PO_ENONFINITE : PO_EINVAL;
        for (i = 0; cov[k] && i < n; i++) {
            const double *c = cov[k] + 4 * i;
            po_status st = poi_check_cov(2, c);
            if (st != PO_OK)
                return st;
            if (!(c[0] * c[3] - c[1] * c[2] > 0.0)) /* singular: no weight (point_weight) */
                return PO_EINVAL;
        }
    }
    for (k = 0; k < 3; k++) {
        for (i = 0; i < n; i++)
            if (x[k][3 * i + 2] == 0.0)
                return PO_EDEGENERATE;
        for (i = 0; i < m; i++) {
            const double *sg = s[k] + 4 * i;
            if (sg[0] == sg[2] && sg[1] == sg[3])
                return PO_EDEGENERATE; /* a segment of zero length */
        }
    }
    return PO_OK;
}

po_status po_trifocal_optimal_segments_covariance(
    size_t npts, const double *x1, const double *x2, const double *x3, const double *cov1,
    const double *cov2, const double *cov3, double sigma, size_t nseg, const double *s1,
    const double *s2, const double *s3, double sigma_seg, const double P2[12],
    const double P3[12], double cov_T[729], double *sigma0)
{
    const double *x[3], *cov[3], *s[3];
    double *mem;
    po_status st;
    x[0] = x1; x[1] = x2; x[2] = x3;
    cov[0] = cov1; cov[1] = cov2; cov[2] = cov3;
    s[0] = s1; s[1] = s2; s[2] = s3;
    st = check_segments_ml(npts, x, cov, sigma, nseg, s, sigma_seg, P2, P3, cov_T);
    if (st != PO_OK)
        return st;
    if (!POI_HAVE_MALLOC)
        return PO_EUNSUPPORTED;
    mem = (double *)poi_malloc(ML_MEM * sizeof(double));
    if (!mem)
        return PO_ENOMEM;
    st = ml_covariance(npts, x, cov, sigma, nseg, s, sigma_seg, P2, P3, cov_T, sigma0, mem);
    poi_free(mem);
    return st;
}

/* ---- the linear tensor ---- */

/*
 * One point triplet (conditioned, w = 1) with the conditioned tensor t: the rows
 * A (4×27) = x̃1 ⊗ a_s ⊗ b_t of po_trifocal_residual_ppp (a_s, b_t the lines through x̃2,
 * x̃3 parallel to the axes), the residuals r = A t and their Jacobian J (4×6) by
 * (u1, v1, u2, v2, u3, v3).
 */
static void ppp_rows(const double t[27], const double y[3][3], double A[4 * 27], double r[4],
                     double J[4 * 6])
{
    double a[2][3], b[2][3], G[9];
    int s, q, e, i, j, k;
    a[0][0] = 0.0;      a[0][1] = -y[1][2]; a[0][2] = y[1][1];
    a[1][0] = y[1][2];  a[1][1] = 0.0;      a[1][2] = -y[1][0];
    b[0][0] = 0.0;      b[0][1] = -y[2][2]; b[0][2] = y[2][1];
    b[1][0] = y[2][2];  b[1][1] = 0.0;      b[1][2] = -y[2][0];
    contract(t, y[0], G);
    for (s = 0; s < 2; s++)
        for (q = 0; q < 2; q++) {
            double col2 = a[s][0] * G[2] + a[s][1] * G[5] + a[s][2] * G[8]; /* aᵀ G e3 */
            double row2 = G[6] * b[q][0] + G[7] * b[q][1] + G[8] * b[q][2]; /* e3ᵀ G b */
            e = 2 * s + q;
            for (i = 0; i < 3; i++)
                for (j = 0; j < 3; j++)
                    for (k = 0; k < 3; k++)
                        A[27 * e + 9 * i + 3 * j + k] = y[0][i] * a[s][j] * b[q][k];
            r[e] = poi_bilinear3(a[s], G, b[q]);
            J[6 * e + 0] = poi_bilinear3(a[s], t, b[q]);
            J[6 * e + 1] = poi_bilinear3(a[s], t + 9, b[q]);
            /* a_0 = (0, −w, v), a_1 = (w, 0, −u): ∂a_0/∂v = e3, ∂a_1/∂u = −e3 */
            J[6 * e + 2] = s == 1 ? -row2 : 0.0;
            J[6 * e + 3] = s == 0 ? row2 : 0.0;
            J[6 * e + 4] = q == 1 ? -col2 : 0.0;
            J[6 * e + 5] = q == 0 ? col2 : 0.0;
        }
}

/* ∂a_e/∂(u1, v1, u2, v2, u3, v3) of the row a_e = x̃1 ⊗ a_s ⊗ b_q (e = 2s + q) */
static void row_derivatives(const double y[3][3], int e, double da[6][27])
{
    double a[2][3], b[2][3], dl[2][2][3]; /* dl[s][coordinate]: ∂a_s/∂(u, v) */
    const double *p[3];
    double e1[3] = {1, 0, 0}, e2[3] = {0, 1, 0};
    int s = e / 2, q = e % 2, o, i, j, k;
    a[0][0] = 0.0;      a[0][1] = -y[1][2]; a[0][2] = y[1][1];
    a[1][0] = y[1][2];  a[1][1] = 0.0;      a[1][2] = -y[1][0];
    b[0][0] = 0.0;      b[0][1] = -y[2][2]; b[0][2] = y[2][1];
    b[1][0] = y[2][2];  b[1][1] = 0.0;      b[1][2] = -y[2][0];
    memset(dl, 0, sizeof dl);
    dl[0][1][2] = 1.0;  /* a_0 = (0, −w, v) */
    dl[1][0][2] = -1.0; /* a_1 = (w, 0, −u) */
    for (o = 0; o < 6; o++) {
        p[0] = y[0];
        p[1] = a[s];
        p[2] = b[q];
        if (o < 2)
            p[0] = o == 0 ? e1 : e2;
        else if (o < 4)
            p[1] = dl[s][o - 2];
        else
            p[2] = dl[q][o - 4];
        for (i = 0; i < 3; i++)
            for (j = 0; j < 3; j++)
                for (k = 0; k < 3; k++)
                    da[o][9 * i + 3 * j + k] = p[0][i] * p[1][j] * p[2][k];
    }
}

/* po_trifocal_linear_covariance after its checks; mem: 7 · 729 doubles (N, B, V, U, Np,
 * Jn, the result: off the stack, 40 KiB) */
static po_status linear_covariance(size_t npts, const double *const x[3],
                                   const double *const cov[3], double sigma,
                                   const double T[27], double cov_T[729], double *sigma0,
                                   double *mem)
{
    poi_cond2 c[3];
    double *N = mem, *B = N + 729, *V = B + 729, *U = V + 729, *Np = U + 729, *Jn = Np + 729;
    double *out = Jn + 729, w[27], t[27], Tu[27], nt, dot, omega = 0.0;
    size_t i;
    int k, a, b, e;
    po_status st;
    for (k = 0; k < 3; k++)
        if (poi_cond2_points(npts, x[k], 0, &c[k]) != PO_OK)
            return PO_EDEGENERATE;
    /* the normal matrix of the algebraic estimate and its smallest eigenvector: the
     * conditioned linear tensor of po_trifocal_linear (points alone: unweighted) */
    memset(N, 0, sizeof(double) * 729);
    for (i = 0; i < npts; i++) {
        double y[3][3], A[4 * 27], r[4], J[24];
        for (k = 0; k < 3; k++)
            poi_cond2_apply_affine(&c[k], x[k] + 3 * i, y[k]);
        memset(t, 0, sizeof t);
        ppp_rows(t, (const double(*)[3])y, A, r, J);
        for (e = 0; e < 4; e++)
            for (a = 0; a < 27; a++)
                for (b = 0; b < 27; b++)
                    N[27 * a + b] += A[27 * e + a] * A[27 * e + b];
    }
    if ((st = poi_eig_sym(27, N, w, V)) != PO_OK)
        return st;
    if (!(w[1] - w[0] > 1e-11 * w[26]))
        return PO_EDEGENERATE; /* the null vector is not unique */
    memcpy(t, V, sizeof t);
    /* N⁺ on t⊥ for the perturbation of the eigenvector: δt = −(N − λ1 I)⁺ Aᵀ δr */
    memset(Np, 0, sizeof(double) * 729);
    for (k = 1; k < 27; k++)
        for (a = 0; a < 27; a++)
            for (b = 0; b < 27; b++)
                Np[27 * a + b] += V[27 * k + a] * V[27 * k + b] / (w[k] - w[0]);
    /* B = Σ Aᵢᵀ Σrr,i Aᵢ, Σrr,i = Jᵢ Σobs,i Jᵢᵀ (conditioned: σ̃ = s σ); Ω = Σ rᵀ Σrr⁻¹ r */
    memset(B, 0, sizeof(double) * 729);
    for (i = 0; i < npts; i++) {
        double y[3][3], A[4 * 27], r[4], J[24], Srr[16], L[4], z4[16];
        for (k = 0; k < 3; k++)
            poi_cond2_apply_affine(&c[k], x[k] + 3 * i, y[k]);
        ppp_rows(t, (const double(*)[3])y, A, r, J);
        for (a = 0; a < 4; a++)
            for (b = 0; b < 4; b++) {
                double s = 0.0;
                for (k = 0; k < 3; k++) {
                    double C[4], s2 = c[k].s * c[k].s;
                    if (cov[k])
                        memcpy(C, cov[k] + 4 * i, sizeof C);
                    else {
                        C[0] = C[3] = sigma * sigma;
                        C[1] = C[2] = 0.0;
                    }
                    s += s2 * (J[6 * a + 2 * k] * (C[0] * J[6 * b + 2 * k] +
                                                   C[1] * J[6 * b + 2 * k + 1]) +
                               J[6 * a + 2 * k + 1] * (C[2] * J[6 * b + 2 * k] +
                                                       C[3] * J[6 * b + 2 * k + 1]));
                }
                Srr[4 * a + b] = s;
            }
        /* K (27×6) = Σ_e (r_e ∂a_e/∂obs + a_e J_e): the first-order change of N t with the
         * point's six coordinates (the rows move too, by r_e, nonzero with noise) */
        {
            double K[27 * 6], Ky[27 * 6], da[6][27];
            int o;
            for (e = 0; e < 4; e++) {
                row_derivatives((const double(*)[3])y, e, da);
                for (a = 0; a < 27; a++)
                    for (o = 0; o < 6; o++)
                        K[6 * a + o] = (e ? K[6 * a + o] : 0.0) + r[e] * da[o][a] +
                                       A[27 * e + a] * J[6 * e + o];
            }
            /* B += K Σobs Kᵀ, Σobs = diag of the three conditioned 2×2 covariances */
            for (a = 0; a < 27; a++)
                for (k = 0; k < 3; k++) {
                    double C[4], s2 = c[k].s * c[k].s;
                    if (cov[k])
                        memcpy(C, cov[k] + 4 * i, sizeof C);
                    else {
                        C[0] = C[3] = sigma * sigma;
                        C[1] = C[2] = 0.0;
                    }
                    Ky[6 * a + 2 * k] = s2 * (K[6 * a + 2 * k] * C[0] + K[6 * a + 2 * k + 1] * C[2]);
                    Ky[6 * a + 2 * k + 1] = s2 * (K[6 * a + 2 * k] * C[1] +
                                                  K[6 * a + 2 * k + 1] * C[3]);
                }
            for (a = 0; a < 27; a++)
                for (b = 0; b < 27; b++) {
                    double q = 0.0;
                    for (o = 0; o < 6; o++)
                        q += Ky[6 * a + o] * K[6 * b + o];
                    B[27 * a + b] += q;
                }
        }
        /* the four constraints of a point triplet carry three conditions of its data (six
         * coordinates, three dof of the point): Σrr has rank 3, Ω uses its pseudo-inverse */
        poi_jacobi_4(Srr, NULL, 1e-32, 30, L, z4);
        if (!(L[1] > 1e-10 * L[3]))
            return PO_EDEGENERATE; /* fewer than three conditions: a point at an epipole */
        for (k = 1; k < 4; k++) {
            double p = z4[4 * k] * r[0] + z4[4 * k + 1] * r[1] + z4[4 * k + 2] * r[2] +
                       z4[4 * k + 3] * r[3];
            omega += p * p / L[k];
        }
    }
    /* back to pixels: T = U t / ‖U t‖ with the sign of the given T; U by its columns */
    for (b = 0; b < 27; b++) {
        double eb[27], col[27];
        memset(eb, 0, sizeof eb);
        eb[b] = 1.0;
        poi_uncondition_T(c, eb, col);
        for (a = 0; a < 27; a++)
            U[27 * a + b] = col[a];
    }
    for (a = 0; a < 27; a++) {
        Tu[a] = 0.0;
        for (b = 0; b < 27; b++)
            Tu[a] += U[27 * a + b] * t[b];
    }
    nt = poi_norm(Tu, 27);
    for (dot = 0.0, a = 0; a < 27; a++)
        dot += Tu[a] * T[a];
    if (!(nt > 0.0))
        return PO_EDEGENERATE;
    if (dot < 0.0)
        nt = -nt;
    for (a = 0; a < 27; a++)
        Tu[a] /= nt;
    /* Jn = (I − T Tᵀ) U / ‖U t‖ · Np (the whole first-order map from Aᵀδr to δT) */
    poi_unit_jacobian27(Tu, nt, 27, U, V);
    poi_matmul(27, 27, 27, V, Np, Jn);
    /* cov_T = Jn B Jnᵀ */
    poi_matmul(27, 27, 27, Jn, B, N);
    for (a = 0; a < 27; a++)
        for (b = a; b < 27; b++) {
            double s = 0.0;
            for (k = 0; k < 27; k++)
                s += N[27 * a + k] * Jn[27 * b + k];
            out[27 * a + b] = s;
        }
    return poi_trifocal_cov_finish(out, 3.0 * (double)npts - 18.0, omega, cov_T, sigma0);
}

po_status po_trifocal_linear_covariance(size_t npts, const double *x1, const double *x2,
                                        const double *x3, const double *cov1,
                                        const double *cov2, const double *cov3, double sigma,
                                        const double T[27], double cov_T[729], double *sigma0)
{
    const double *x[3], *cov[3];
    double *mem;
    po_status st;
    x[0] = x1; x[1] = x2; x[2] = x3;
    cov[0] = cov1; cov[1] = cov2; cov[2] = cov3;
    if (!T)
        return PO_EINVAL;
    if ((st = check_ml(npts, x, cov, sigma, T, T, cov_T)) != PO_OK) /* n ≥ 7: 4n ≥ 26 */
        return st;
    if (!poi_finite(T, 27))
        return PO_ENONFINITE;
    if (!POI_HAVE_MALLOC)
        return PO_EUNSUPPORTED;
    mem = (double *)poi_malloc(7 * 729 * sizeof(double));
    if (!mem)
        return PO_ENOMEM;
    st = linear_covariance(npts, x, cov, sigma, T, cov_T, sigma0, mem);
    poi_free(mem);
    return st;
}
