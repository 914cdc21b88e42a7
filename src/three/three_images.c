/*
 * EN §6.2 (DE §5.2.1): the linear estimate of the trifocal tensor from points and lines,
 * and the conditioned solve the algebraic (algebraic.c) and Euclidean (euclidean.c) estimates
 * start from (three_estimate.h). T(i,j,k) at 9i + 3j + k, T_i = r_i s4ᵀ − r4 s_iᵀ for
 * P1 = [I | 0] (EN (5) / DE (22)). (Tensor, transfer, residuals: trifocal.c; extraction:
 * extraction.c; orientation: orientation.c; the maximum-likelihood estimate:
 * three_images_optimal.c.)
 */
#include <float.h>
#include <math.h>
#include <string.h>

#include "conditioning.h"
#include "internal.h"
#include "la/lm.h"
#include "linalg.h"
#include "three_estimate.h"
#include "three_internal.h"
#include "porient/three_images.h"
#include "porient/geometry.h"

#define LA_N 27
#define LA_SCALED_UNIT /* as smallest_eigvec normalised before (see small_tmpl.h) */
#include "small_tmpl.h"
#define LA_N 3
#include "small_tmpl.h"

/* ---- EN §6.2 / DE §5.2.1: linear estimation ---- */

/* l̃ = C⁻ᵀ l (conditioning.h), scaled so that its normal (l̃0, l̃1) is a unit vector */
static int cond_line(const poi_cond2 *c, const double l[3], double y[3])
{
    double n;
    poi_cond2_apply_line(c, l, y);
    n = sqrt(y[0] * y[0] + y[1] * y[1]);
    if (!(n > 0.0))
        return 0;
    y[0] /= n; y[1] /= n; y[2] /= n;
    return 1;
}

/*
 * Hartley conditioning of one image (RMS distance √2, conditioning.h) from its points (all
 * finite with w ≠ 0, checked before), or, with fewer than two points or no spread among
 * them, from the foot points of its lines.
 */
static po_status make_cond(size_t np, const double *x, size_t nl, const double *l,
                           poi_cond2 *c)
{
    po_status st = PO_ETOOFEW, sl;
    if (np >= 2) {
        if (poi_cond2_points(np, x, 0, c) == PO_OK)
            return PO_OK;
        st = PO_EDEGENERATE;
    }
    sl = poi_cond2_lines(nl, l, c);
    if (sl == PO_ETOOFEW)
        return np > 0 ? st : PO_EDEGENERATE;
    return sl;
}

/*
 * The normal matrix of rows p ⊗ q (p a 3-vector, q a 9-vector, the rank-one structure of
 * every trilinear constraint) is Σ (p pᵀ) ⊗ (q qᵀ): its distinct entries are the products
 * of the 6 distinct entries of a symmetric 3×3 A and the 45 of a symmetric 9×9 M, summed
 * in S (6×48, the 45 padded: one contiguous outer product per observation);
 * expand_compact builds N.
 */
#define NM 48 /* the 45 entries of M, padded so that the loops vectorise */
#define NS (6 * NM)

static void add_compact(double *S, const double A[6], const double M[NM])
{
    int a, m;
    for (a = 0; a < 6; a++) {
        double *row = S + NM * a;
        const double Aa = A[a];
        for (m = 0; m < NM; m++)
            row[m] += Aa * M[m];
    }
}

/*
 * When M = Ma ⊗ Mb itself factors (lines: q = l̃2 ⊗ l̃3; unweighted points: the sums over
 * the two lines through x̃2 and through x̃3), the distinct entries are A_a Ma_b Mb_c, summed
 * in S3 (6 × 36: one 36-vector A ⊗ Ma per entry of Mb) at a third of the cost.
 */
static void add_factored(double *S3, const double A[6], const double Ma[6], const double Mb[6])
{
    double AM[36];
    int a, b, c;
    for (a = 0; a < 6; a++)
        for (b = 0; b < 6; b++)
            AM[6 * a + b] = A[a] * Ma[b];
    for (c = 0; c < 6; c++) {
        double *row = S3 + 36 * c;
        const double m = Mb[c];
        for (a = 0; a < 36; a++)
            row[a] += m * AM[a];
    }
}

/* the 6 distinct entries (upper triangle, row by row) of v vᵀ + w·u uᵀ */
static void sym6(const double v[3], const double u[3], double w, double out[6])
{
    int i, j, m = 0;
    for (i = 0; i < 3; i++)
        for (j = i; j < 3; j++)
            out[m++] = v[i] * v[j] + w * u[i] * u[j];
}

static void expand_compact(const double *S, const double *S3, double *N)
{
    int idx3[3][3], idx9[9][9], i, ip, J, Jp, m;
    for (m = 0, i = 0; i < 3; i++)
        for (ip = i; ip < 3; ip++)
            idx3[i][ip] = idx3[ip][i] = m++;
    for (m = 0, J = 0; J < 9; J++)
        for (Jp = J; Jp < 9; Jp++)
            idx9[J][Jp] = idx9[Jp][J] = m++;
    for (i = 0; i < 3; i++)
        for (J = 0; J < 9; J++)
            for (ip = 0; ip < 3; ip++)
                for (Jp = 0; Jp < 9; Jp++) {
                    int a = idx3[i][ip], b = idx3[J / 3][Jp / 3], c = idx3[J % 3][Jp % 3];
                    N[(9 * i + J) * N27 + 9 * ip + Jp] =
                        S[NM * a + idx9[J][Jp]] + S3[36 * c + 6 * a + b];
                }
}

/*
 * Where the constraint rows go: the compact 27×27 normal matrix (fast, with the Kronecker
 * structure of the rows) or the streaming QR factor (accurate when the system is
 * ill-conditioned). Weighted residuals of the weighting tensor are summed per kind for the
 * variance components.
 */
typedef struct sink {
    double *S;         /* compact normal matrix (6×48, see add_compact), or NULL */
    double *S3;        /* its factored part (6×36, see add_factored) */
    poi_qr *qr;        /* streaming QR, or NULL */
    double fline;      /* variance factor of the lines relative to the points */
    double ssq[2];     /* Σ w r² of the points' and the lines' constraints */
    double cnt[2];     /* their numbers */
} sink;

/* No constraint may weigh more than (1/CAP_SIGMA)² times a nominal one of its row size:
 * near the epipoles the first-order variance vanishes while the weighting tensor is still
 * uncertain, and an unbounded weight would then let one observation decide. (0.1 let the
 * weights of a tensor from ten points spoil its own points: Corridor, ten random points,
 * up to 1.4 times the plain estimate; 0.3 keeps that within 1.07.) */
#define CAP_SIGMA 0.3

/*
 * The lines' variance factor relative to the points (an upper bound; less when their
 * residuals against the first estimate say so). Variance components from the residuals
 * find ≈ 0.5–1 on the VGG sets — the lines fit their first-order model — yet lines with
 * that weight make the point transfer worse: Corridor 0–2, 20 random choices of ten points
 * with the 69 lines, up to 3.2 times the points alone with the factor 1, 1.6 with 0.1;
 * with 0.03 at most 1.06 and 0.88 in the median (the test's choices: median 0.89, one of
 * 20 at 1.25). Even with the weights from the given cameras' tensor the factor 1 reached
 * 1.5 times and 0.1 about 1.0: the linear line constraints carry errors their residuals
 * do not show (the segment's position on its line is unknown, see LINE_SPREAD2; a
 * near-epipolar line's first-order variance hangs on the epipoles). The full sets are
 * insensitive to it between 0.01 and 0.1 (Model House 0–2, 1–3, 3–5, Corridor 0–2, 3–5,
 * 6–8, 0–2–4: point transfer within 2%).
 */
#define LINE_FACTOR 0.03

static double weight(double var, double sig, double rownorm)
{
    double floor_sd = CAP_SIGMA * sig * rownorm;
    return 1.0 / (var + floor_sd * floor_sd);
}

/* rows p_e ⊗ q_e (e < n) with weights w_e into the sink; for the (compact) normal
 * matrix either all p_e are equal (same_p) or all q_e are: then Σ w_e (p⊗q_e)(p⊗q_e)ᵀ =
 * (p pᵀ) ⊗ (Σ w_e q_e q_eᵀ) — or (Σ w_e p_e p_eᵀ) ⊗ (q qᵀ) — one Kronecker product */
static void sink_rows(sink *sk, int n, const double p[][3], const double q[][9],
                      const double *w, int same_p)
{
    int e, i, J;
    if (sk->S) {
        double A[6], M[NM];
        int m;
        memset(A, 0, sizeof A);
        memset(M, 0, sizeof M);
        for (e = 0; e < n; e++) {
            double wp = same_p ? (e == 0) : w[e], wq = same_p ? w[e] : (e == 0);
            for (m = 0, i = 0; i < 3; i++)
                for (J = i; J < 3; J++)
                    A[m++] += wp * p[e][i] * p[e][J];
            for (m = 0, i = 0; i < 9; i++) {
                double wqi = wq * q[e][i];
                for (J = i; J < 9; J++)
                    M[m++] += wqi * q[e][J];
            }
        }
        add_compact(sk->S, A, M);
        return;
    }
    for (e = 0; e < n; e++) {
        double row[N27], sw = sqrt(w[e]);
        for (i = 0; i < 3; i++)
            for (J = 0; J < 9; J++)
                row[9 * i + J] = sw * p[e][i] * q[e][J];
        poi_qr_add_inplace(sk->qr, row);
    }
}

static void kron33(const double a[3], const double b[3], double q[9])
{
    int J;
    for (J = 0; J < 9; J++)
        q[J] = a[J / 3] * b[J % 3];
}

/*
 * One point triplet: rows x̃1 ⊗ a_s ⊗ b_t (po_trifocal_residual_ppp). With T (the previous
 * estimate, conditioned) each row is weighted by 1/σ_r², σ_r² its first-order variance,
 * the points having σ_k (the conditioning scale of image k: 1 pixel).
 */
static void acc_point(sink *sk, const double y1[3], const double y2[3], const double y3[3],
                      const double *T, const double sig[3])
{
    double p[4][3], q[4][9], w[4], a[2][3], b[2][3], G[9];
    int s, t;
    if (T)
        poi_contract1(T, y1, G);
    poi_axis_lines(y2, a);
    poi_axis_lines(y3, b);
    for (s = 0; s < 2; s++)
        for (t = 0; t < 2; t++) {
            int e = 2 * s + t;
            memcpy(p[e], y1, sizeof p[e]);
            kron33(a[s], b[t], q[e]);
            w[e] = 1.0;
            if (T) {
                double g0 = poi_bilinear3(a[s], T, b[t]);       /* ∂r/∂u1 */
                double g1 = poi_bilinear3(a[s], T + 9, b[t]);   /* ∂r/∂v1 */
                double h = poi_dot3(G + 6, b[t]);          /* ∂r/∂(coordinate of x2) */
                double m = a[s][0] * G[2] + a[s][1] * G[5] + a[s][2] * G[8]; /* of x3 */
                double r = poi_bilinear3(a[s], G, b[t]);
                double v = sig[0] * sig[0] * (g0 * g0 + g1 * g1) + sig[1] * sig[1] * h * h +
                           sig[2] * sig[2] * m * m;
                w[e] = weight(v, sig[0], sqrt(poi_dot3(y1, y1) * (poi_dot3(a[s], a[s]) *
                                                                  poi_dot3(b[t], b[t]))));
                sk->ssq[0] += w[e] * r * r;
                sk->cnt[0] += 1.0;
            }
        }
    if (!T && sk->S) {
        /* unweighted: Σ_st (a_s ⊗ b_t)(a_s ⊗ b_t)ᵀ = (Σ a_s a_sᵀ) ⊗ (Σ b_t b_tᵀ) */
        double A6[6], Ma[6], Mb[6];
        sym6(y1, y1, 0.0, A6);
        sym6(a[0], a[1], 1.0, Ma);
        sym6(b[0], b[1], 1.0, Mb);
        add_factored(sk->S3, A6, Ma, Mb);
        return;
    }
    sink_rows(sk, 4, (const double(*)[3])p, (const double(*)[9])q, w, 1);
}

/*
 * Where on its line a segment lies is not known (a line l = xa × xb keeps only its length):
 * its centre is taken at the foot point, with a spread D (LINE_SPREAD², conditioned units:
 * about the half-extent of the image) along the line. Rotating the line by dθ about its
 * true centre moves it at the foot by D·dθ, which adds D²·σ²/(2h²) to the variance of its
 * offset there (σ²/2 for the offset at the centre, σ²/(2h²) for the direction, h the half
 * length): without it, short segments far from the foot point of their line would weigh as
 * if they were measured there (for the 25–50 px segments of the VGG sets D²/h² ≈ 100–400).
 */
#define LINE_SPREAD2 1.0

/* variance of the offset (at the foot point) and of the direction of a line whose segment
 * has half length h and end points with σ */
static void line_variances(double sig, double h, double *var_off, double *var_rot)
{
    *var_rot = 0.5 * sig * sig / (h * h);
    *var_off = 0.5 * sig * sig + LINE_SPREAD2 * *var_rot;
}

/* C += v·j jᵀ for the 2×2 symmetric C = (C00, C01, C11) */
static void add_cov2(double C[3], double j0, double j1, double v)
{
    C[0] += v * j0 * j0;
    C[1] += v * j0 * j1;
    C[2] += v * j1 * j1;
}

/*
 * One line triplet: rows p± ⊗ l̃2 ⊗ l̃3 with p± = f ± h d the points of l̃1 at the half
 * length h of its segment from its foot point f (d its direction): the transferred line
 * must contain them. With T (the previous estimate, conditioned) the pair is whitened by
 * its 2×2 first-order covariance (Sampson-type, both constraints share the noise of l̃2 and
 * l̃3 and are therefore correlated): each line l̃k varies by an offset and a rotation about
 * its foot point (line_variances), then times the lines' variance factor.
 */
static void acc_line(sink *sk, const double m1[3], const double m2[3], const double m3[3],
                     const double *T, const double sig[3], const double h[3])
{
    double p[2][3], q[2][9], pw[2][3], W[3] = {1.0, 0.0, 1.0}, w[2] = {1.0, 1.0};
    int i;
    for (i = 0; i < 3; i++) {
        const double f = i < 2 ? -m1[i] * m1[2] : 1.0;  /* foot point of l̃1 */
        const double d = i == 0 ? -m1[1] : i == 1 ? m1[0] : 0.0; /* its direction */
        p[0][i] = f + h[0] * d;
        p[1][i] = f - h[0] * d;
    }
    kron33(m2, m3, q[0]);
    memcpy(q[1], q[0], sizeof q[0]);
    if (T) {
        /* l̃2 moves by an offset (0,0,1) and a rotation about its foot (−b, a, 0); likewise
         * l̃3; l̃1's offset and rotation move p± along its normal by dρ ± h dθ */
        const double e3[3] = {0.0, 0.0, 1.0};
        const double r2[3] = {-m2[1], m2[0], 0.0}, r3[3] = {-m3[1], m3[0], 0.0};
        const double *dl[4], *base[4];
        double lam[3], t1[3], C[3] = {0.0, 0.0, 0.0}, vo, vr, nu, r[2], det, fl;
        int k;
        poi_transfer_line(T, m2, m3, lam);
        r[0] = poi_dot3(p[0], lam);
        r[1] = poi_dot3(p[1], lam);
        nu = m1[0] * lam[0] + m1[1] * lam[1];
        line_variances(sig[0], h[0], &vo, &vr);
        add_cov2(C, nu, nu, vo);
        add_cov2(C, nu * h[0], -nu * h[0], vr);
        dl[0] = e3; dl[1] = r2; dl[2] = e3; dl[3] = r3;
        base[0] = base[1] = m3; base[2] = base[3] = m2;
        for (k = 0; k < 4; k++) {
            int img = k < 2 ? 1 : 2;
            if (k < 2)
                poi_transfer_line(T, dl[k], base[k], t1);
            else
                poi_transfer_line(T, base[k], dl[k], t1);
            line_variances(sig[img], h[img], &vo, &vr);
            add_cov2(C, poi_dot3(p[0], t1), poi_dot3(p[1], t1), k % 2 ? vr : vo);
        }
        /* the bound on the weight (CAP_SIGMA), per constraint */
        fl = CAP_SIGMA * sig[0];
        C[0] += fl * fl * poi_dot3(p[0], p[0]);
        C[2] += fl * fl * poi_dot3(p[1], p[1]);
        det = C[0] * C[2] - C[1] * C[1];
        W[0] = C[2] / det; W[1] = -C[1] / det; W[2] = C[0] / det;
        sk->ssq[1] += W[0] * r[0] * r[0] + 2.0 * W[1] * r[0] * r[1] + W[2] * r[1] * r[1];
        sk->cnt[1] += 2.0;
        for (k = 0; k < 3; k++)
            W[k] *= sk->fline;
    }
    if (sk->S) {
        /* (P W Pᵀ) ⊗ (l̃2 l̃2ᵀ) ⊗ (l̃3 l̃3ᵀ), P = [p+ p−] */
        double A6[6], M2[6], M3[6];
        int m = 0, j;
        for (i = 0; i < 3; i++)
            for (j = i; j < 3; j++)
                A6[m++] = W[0] * p[0][i] * p[0][j] + W[1] * (p[0][i] * p[1][j] +
                          p[1][i] * p[0][j]) + W[2] * p[1][i] * p[1][j];
        sym6(m2, m2, 0.0, M2);
        sym6(m3, m3, 0.0, M3);
        add_factored(sk->S3, A6, M2, M3);
        return;
    }
    /* rows (P G)_e ⊗ q with G Gᵀ = W (Cholesky) */
    {
        double g00 = sqrt(W[0]), g10 = g00 > 0.0 ? W[1] / g00 : 0.0;
        double g11 = sqrt(fmax(W[2] - g10 * g10, 0.0));
        for (i = 0; i < 3; i++) {
            pw[0][i] = g00 * p[0][i] + g10 * p[1][i];
            pw[1][i] = g11 * p[1][i];
        }
    }
    sink_rows(sk, 2, (const double(*)[3])pw, (const double(*)[9])q, w, 0);
}

/* the points (pts) and/or lines into the sink, weighted with T (NULL: unweighted) */
static void accumulate(const tri_input *in, int pts, int lines, const double *T, sink *sk)
{
    double sig[3];
    size_t n;
    int k;
    for (k = 0; k < 3; k++)
        sig[k] = in->c[k].s;
    if (pts)
        for (n = 0; n < in->np; n++) {
            double y[3][3];
            for (k = 0; k < 3; k++)
                /* conditioned and Euclidean-normalised (w = 1): the constraint rows then
                 * measure coordinates, all points on one scale */
                poi_cond2_apply_affine(&in->c[k], in->x[k] + 3 * n, y[k]);
            acc_point(sk, y[0], y[1], y[2], T, sig);
        }
    if (lines)
        for (n = 0; n < in->nl; n++) {
            double m[3][3], h[3];
            int ok = 1;
            for (k = 0; k < 3; k++) {
                const double *lk = in->l[k] + 3 * n;
                ok &= cond_line(&in->c[k], lk, m[k]);
                /* half the segment length, conditioned: ‖(l1, l2)‖ of xa × xb is |xa xb| */
                h[k] = 0.5 * in->c[k].s * sqrt(lk[0] * lk[0] + lk[1] * lk[1]);
            }
            if (ok)
                acc_line(sk, m[0], m[1], m[2], T, sig, h);
        }
}

/* the inverse iteration of smallest_eigvec: at most 100 steps, converged when a step
 * moves the unit vector by less than 1e-13 (‖Δt‖² < 1e-26), far below the TRI_NORMAL_TOL
 * error the vector is kept with; 4 steps for the λ2 estimate (a rank test, not a value) */
#define TRI_ITER_MAX 100
#define TRI_ITER_TOL2 1e-26
#define TRI_LAM2_STEPS 4

/*
 * The smallest eigenvector t of the normal matrix N by inverse iteration with the Cholesky
 * factor of N + δI (δ = 1e-13 tr N keeps it positive definite and leaves the eigenvectors
 * unchanged), much cheaper than a full eigendecomposition; *lam2 gets the Rayleigh
 * quotient of the next eigenvector (deflated inverse iteration: an estimate of λ2 from
 * above), *tr the trace (≥ λmax). R = Lᵀ (upper triangular), so RᵀR = N + δI; it holds
 * both factors during the iteration. 0 if N is not usable.
 */
static int smallest_eigvec(const double *N, double t[27], double *lam2, double *tr,
                           double *R)
{
    double u[N27], delta = 0.0;
    int i, j;
    for (i = 0; i < N27; i++)
        delta += N[i * N27 + i];
    *tr = delta;
    if (!(delta > 0.0) || !isfinite(delta))
        return 0;
    delta *= 1e-13;
    memcpy(R, N, sizeof(double) * N27 * N27);
    for (i = 0; i < N27; i++)
        R[i * N27 + i] += delta;
    if (!poi_chol_27(R))
        return 0;
    for (i = 0; i < N27; i++)
        t[i] = sin(1.0 + 0.7 * i); /* a fixed start, in general position */
    poi_scale_unit(t, N27);
    /* not converged (λ1 ≈ λ2): the last vector, which the λ2 test then rejects */
    (void)poi_inverse_iter_27(poi_chol_step_27, R, t, TRI_ITER_MAX, TRI_ITER_TOL2);
    for (i = 0; i < N27; i++)
        u[i] = cos(0.3 + 1.3 * i);
    *lam2 = poi_lam2_27(N, poi_chol_step_27, R, t, u, TRI_LAM2_STEPS);
    for (i = 1; i < N27; i++) /* R = Lᵀ: clear L */
        for (j = 0; j < i; j++)
            R[i * N27 + j] = 0.0;
    return 1;
}

/*
 * The normal matrix's vector is kept while ε tr N/λ2 ≤ TRI_NORMAL_TOL (λ2 > 1e-5 tr N: the
 * eigenvector error ≈ ε λmax/λ2 stays below 1e-10). Looser than POI_NORMAL_TOL: 100 exact
 * triplets of an ordinary scene already have tr N/λ2 of 6e3–1e5 (the linear system has
 * directions the transfer hardly sees), and there the transfer error of N's vector is within
 * 0.1 times that of an SVD of the rows (plus 1e-11 px); one triplet 10 times farther out
 * than the rest takes tr N/λ2 beyond 2e5, to the QR path.
 */
#define TRI_NORMAL_TOL (1e5 * DBL_EPSILON)

/*
 * The unit null vector t of the (weighted) constraint rows and an upper triangular 27×27
 * factor w->R with RᵀR = their normal matrix up to a multiple of I (for the algebraic
 * minimisation, where ‖t‖ = 1 makes that irrelevant). The normal matrix (in w->u.qr.R)
 * is used when it is well conditioned (TRI_NORMAL_TOL); otherwise the rows are streamed
 * again into a QR factor, whose null vector is accurate to ε σmax/σ26. PO_EDEGENERATE when
 * σ26 ≤ POI_RANK_TOL σmax (not unique; on σ, so that one triplet far from the others is
 * no rank loss). Without want_R, w->R is left undefined on that path.
 */
static po_status solve_rows(const tri_input *in, int pts, int lines, const double *T,
                            double fline, int want_R, double t[27], tri_work *w,
                            double ssq[2], double cnt[2])
{
    double *S = w->R, *S3 = w->R + NS, *N = w->u.qr.R, lam2, tr;
    sink sk;
    po_status st;
    memset(&sk, 0, sizeof sk);
    memset(S, 0, sizeof(double) * (NS + 6 * 36));
    sk.S = S;
    sk.S3 = S3;
    sk.fline = fline;
    accumulate(in, pts, lines, T, &sk);
    expand_compact(S, S3, N);
    if (!smallest_eigvec(N, t, &lam2, &tr, w->R) ||
        !poi_normal_accurate(lam2, tr, TRI_NORMAL_TOL)) {
        double sv[N27];
        poi_qr_init(&w->u.qr, N27);
        memset(&sk, 0, sizeof sk);
        sk.qr = &w->u.qr;
        sk.fline = fline;
        accumulate(in, pts, lines, T, &sk);
        /* t: the last row of Vᵀ in the SVD of the QR factor, which it destroys (Vᵀ in R) */
        if ((st = poi_svd_inplace(N27, N27, w->u.qr.R, sv, NULL, w->R)) != PO_OK)
            return st;
        if (!(sv[N27 - 2] > POI_RANK_TOL * sv[0]))
            return PO_EDEGENERATE;
        memcpy(t, w->R + (N27 - 1) * N27, sizeof(double) * N27);
        if (want_R) {
            /* R: the QR factor, streamed once more (no third 27×27 matrix to keep it in) */
            poi_qr_init(&w->u.qr, N27);
            memset(&sk, 0, sizeof sk);
            sk.qr = &w->u.qr;
            sk.fline = fline;
            accumulate(in, pts, lines, T, &sk);
            memcpy(w->R, w->u.qr.R, sizeof(double) * N27 * N27);
        }
    }
    if (ssq) {
        ssq[0] = sk.ssq[0]; ssq[1] = sk.ssq[1];
        cnt[0] = sk.cnt[0]; cnt[1] = sk.cnt[1];
    }
    return PO_OK;
}

po_status poi_trifocal_check_input(size_t npts, const double *x1, const double *x2, const double *x3,
                             size_t nlines, const double *l1, const double *l2,
                             const double *l3, const double *T)
{
    size_t i;
    if (!T || (npts > 0 && (!x1 || !x2 || !x3)) || (nlines > 0 && (!l1 || !l2 || !l3)))
        return PO_EINVAL;
    if (npts > ((size_t)-1) / 64 || nlines > ((size_t)-1) / 64)
        return PO_EINVAL;
    if (4 * npts + 2 * nlines < 26)
        return PO_ETOOFEW;
    if (npts > 0 && (!poi_finite(x1, 3 * npts) || !poi_finite(x2, 3 * npts) ||
                     !poi_finite(x3, 3 * npts)))
        return PO_ENONFINITE;
    if (nlines > 0 && (!poi_finite(l1, 3 * nlines) || !poi_finite(l2, 3 * nlines) ||
                       !poi_finite(l3, 3 * nlines)))
        return PO_ENONFINITE;
    for (i = 0; i < npts; i++)
        if (x1[3 * i + 2] == 0.0 || x2[3 * i + 2] == 0.0 || x3[3 * i + 2] == 0.0)
            return PO_EDEGENERATE; /* a point at infinity has no pixel coordinates */
    return PO_OK;
}

/*
 * The conditioned linear estimate Tc and (want_R) the upper triangular factor w->R of its
 * weighted normal matrix, row-major (w is scratch otherwise). With
 * lines (alone or with points): weights from the previous estimate (first-order
 * variances; the plain linear estimate from points alone is kept as it is), and the
 * lines' variance factor relative to the points LINE_FACTOR, or less from the weighted
 * residuals of each kind (variance components, each sum divided by its share of the
 * redundancy).
 */
po_status poi_trifocal_linear_conditioned(tri_input *in, int want_R, tri_work *w, double Tc[27])
{
    double ssq[2], cnt[2], fline, Tn[27];
    po_status st;
    int k, it;
    for (k = 0; k < 3; k++) {
        st = make_cond(in->np, in->x[k], in->nl, in->l[k], &in->c[k]);
        if (st != PO_OK)
            return PO_EDEGENERATE;
    }
    /* points alone, or lines alone, or (neither suffices alone) the unweighted mix */
    if (in->np >= 7)
        st = solve_rows(in, 1, 0, NULL, 1.0, want_R, Tc, w, NULL, NULL);
    else if (in->nl >= 13)
        st = solve_rows(in, 0, 1, NULL, 1.0, want_R, Tc, w, NULL, NULL);
    else
        st = solve_rows(in, 1, 1, NULL, 1.0, want_R, Tc, w, NULL, NULL);
    if (st != PO_OK || in->nl == 0)
        return st;
    fline = LINE_FACTOR;
    for (it = 0; it < 3; it++) {
        double tot, vp, vl;
        if ((st = solve_rows(in, 1, 1, Tc, fline, want_R, Tn, w, ssq, cnt)) != PO_OK)
            return st;
        memcpy(Tc, Tn, sizeof Tn);
        tot = cnt[0] + cnt[1];
        vp = ssq[0] / fmax(cnt[0] - 26.0 * cnt[0] / tot, 1.0);
        vl = ssq[1] / fmax(cnt[1] - 26.0 * cnt[1] / tot, 1.0);
        /* lines inconsistent with the points (variance components from the residuals
         * against the first estimate, a prediction) get even less; not re-estimated from
         * fitted residuals, which would let lines that determine the tensor poorly (few
         * directions) pull it away */
        if (it == 0 && vp > 0.0 && vl > 0.0)
            fline = fmax(fmin(LINE_FACTOR, vp / vl), 1e-6);
    }
    return PO_OK;
}

/*
 * The weighted normal matrix N (27×27, row-major) of one group (points or lines) with the
 * weights from T (conditioned) at the lines' factor fline, built as solve_rows builds it
 * (the compact sums in w->R).
 */
static void group_normal(const tri_input *in, int pts, int lines, const double *T,
                         double fline, tri_work *w, double *N)
{
    sink sk;
    memset(&sk, 0, sizeof sk);
    memset(w->R, 0, sizeof(double) * (NS + 6 * 36));
    sk.S = w->R;
    sk.S3 = w->R + NS;
    sk.fline = fline;
    accumulate(in, pts, lines, T, &sk);
    expand_compact(sk.S, sk.S3, N);
}

/*
 * The redundancy share of the points in the estimate t of N = Np + f Nl (Förstner 1979:
 * r_g = n_g − tr(N⁺ N_g), N⁺ the inverse in the tangent space of ‖t‖ = 1): with
 * Y = N + tr(N) t tᵀ (positive definite, N⁺ = P Y⁻¹ P, P = I − t tᵀ) the trace is
 * tr(Y⁻¹ P Np P). Scratch: Y and B (27×27 each; N may be B: it is read into Y first).
 * −1 if Y is not positive definite.
 */
static double points_share(const double *N, const double *Np, const double t[27], double *Y,
                           double *B)
{
    double tr = 0.0, h = 0.0, Pt[N27], col[N27];
    int i, j;
    for (i = 0; i < N27; i++)
        tr += N[i * N27 + i];
    for (i = 0; i < N27; i++)
        for (j = 0; j < N27; j++)
            Y[i * N27 + j] = N[i * N27 + j] + tr * t[i] * t[j];
    if (!poi_chol_27(Y))
        return -1.0;
    /* B = P Np P = Np − t (Np t)ᵀ − (Np t) tᵀ + (tᵀ Np t) t tᵀ */
    for (i = 0; i < N27; i++) {
        Pt[i] = 0.0;
        for (j = 0; j < N27; j++)
            Pt[i] += Np[i * N27 + j] * t[j];
    }
    {
        double q = poi_dot_27(t, Pt);
        for (i = 0; i < N27; i++)
            for (j = 0; j < N27; j++)
                B[i * N27 + j] = Np[i * N27 + j] - t[i] * Pt[j] - Pt[i] * t[j] +
                                 q * t[i] * t[j];
    }
    for (j = 0; j < N27; j++) {
        for (i = 0; i < N27; i++)
            col[i] = B[i * N27 + j];
        poi_chol_solve_27(Y, col);
        h += col[j];
    }
    return h;
}

/*
 * Variance components of the mixed linear estimate (Förstner 1979; Koch 1999, §3.6): the
 * rows of each point and of each line weighted by the inverse of their first-order
 * covariance at the current estimate (as poi_trifocal_linear_conditioned: homoscedastic
 * within the group, variance σg² for an a-priori σ of one pixel), the variance factor of
 * each group σ̂g² = Ωg / rg from its weighted squared residuals Ωg = tᵀ Ng t at the new
 * estimate and its redundancy share rg = ng − tr(N⁺ Ng fg), the lines reweighted by
 * σ̂p² / σ̂l², until the ratio settles (VCE_TOL, at most VCE_ITER steps; the ratio
 * bounded to [1/VCE_MAX, VCE_MAX]). mem: 4 27×27 matrices. factors: σ̂p², σ̂l² (px²);
 * *iters the steps taken.
 */
#define VCE_ITER 20
#define VCE_TOL 1e-3
#define VCE_MAX 1e4

po_status poi_trifocal_linear_vce_conditioned(tri_input *in, tri_work *w, double *mem,
                                              double Tc[27], double factors[2], int *iters)
{
    double *Np = mem, *Nl = mem + N27 * N27, *Y = Nl + N27 * N27, *B = Y + N27 * N27;
    double fline = 1.0, Tn[27], sp2 = 1.0, sl2 = 1.0;
    double np4 = 4.0 * (double)in->np, nl2 = 2.0 * (double)in->nl;
    po_status st;
    int k, it;
    for (k = 0; k < 3; k++)
        if (make_cond(in->np, in->x[k], in->nl, in->l[k], &in->c[k]) != PO_OK)
            return PO_EDEGENERATE;
    if (in->np >= 7)
        st = solve_rows(in, 1, 0, NULL, 1.0, 0, Tc, w, NULL, NULL);
    else if (in->nl >= 13)
        st = solve_rows(in, 0, 1, NULL, 1.0, 0, Tc, w, NULL, NULL);
    else
        st = solve_rows(in, 1, 1, NULL, 1.0, 0, Tc, w, NULL, NULL);
    if (st != PO_OK)
        return st;
    *iters = 0;
    for (it = 0; it < VCE_ITER; it++) {
        double h, op, ol, rp, rl, fnew;
        int i;
        if ((st = solve_rows(in, 1, 1, Tc, fline, 0, Tn, w, NULL, NULL)) != PO_OK)
            return st;
        group_normal(in, 1, 0, Tc, 1.0, w, Np);
        group_normal(in, 0, 1, Tc, 1.0, w, Nl);
        memcpy(Tc, Tn, sizeof Tn);
        *iters = it + 1;
        op = poi_quad_27(Np, Tn);
        ol = poi_quad_27(Nl, Tn);
        for (i = 0; i < N27 * N27; i++)
            B[i] = Np[i] + fline * Nl[i]; /* N, in B: points_share reads it before B */
        h = points_share(B, Np, Tn, Y, B);
        if (h < 0.0)
            return PO_EDEGENERATE;
        rp = np4 - h;
        rl = nl2 - (26.0 - h);
        if (in->np == 0 || in->nl == 0 || !(rp > 0.0) || !(rl > 0.0)) {
            double r = np4 + nl2 - 26.0;
            sp2 = sl2 = r > 0.0 ? (op + fline * ol) / r : 0.0;
            break;
        }
        sp2 = op / rp;
        sl2 = ol / rl;
        if (!(sp2 > 0.0) || !(sl2 > 0.0))
            break;
        fnew = fmin(fmax(sp2 / sl2, 1.0 / VCE_MAX), VCE_MAX);
        if (fabs(fnew - fline) <= VCE_TOL * fline) {
            fline = fnew;
            break;
        }
        fline = fnew;
    }
    factors[0] = sp2;
    factors[1] = sl2;
    return PO_OK;
}

void poi_trifocal_set_input(tri_input *in, size_t npts, const double *x1, const double *x2,
                      const double *x3, size_t nlines, const double *l1, const double *l2,
                      const double *l3)
{
    in->np = npts;
    in->nl = nlines;
    in->x[0] = x1; in->x[1] = x2; in->x[2] = x3;
    in->l[0] = l1; in->l[1] = l2; in->l[2] = l3;
}

po_status po_trifocal_linear(size_t npts, const double *x1, const double *x2,
                             const double *x3, size_t nlines, const double *l1,
                             const double *l2, const double *l3, double T[27])
{
    tri_input in;
    tri_work w;
    double Tc[27];
    po_status st = poi_trifocal_check_input(npts, x1, x2, x3, nlines, l1, l2, l3, T);
    if (st != PO_OK)
        return st;
    poi_trifocal_set_input(&in, npts, x1, x2, x3, nlines, l1, l2, l3);
    st = poi_trifocal_linear_conditioned(&in, 0, &w, Tc);
    if (st != PO_OK)
        return st;
    poi_uncondition_T(in.c, Tc, T);
    poi_scale_unit(T, 27);
    return PO_OK;
}

