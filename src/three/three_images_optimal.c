/*
 * EN §6.2 (DE §5.2): the maximum-likelihood ("gold standard") trifocal tensor from
 * point triplets, Hartley & Zisserman Algorithm 16.2. The reprojection error
 * Σ_i Σ_k ‖x_ik − π(P_k X_i)‖² (pixels) is minimised over P2, P3 (P1 = [I | 0] fixed) and
 * the points X_i by Levenberg–Marquardt, the 3×3 point blocks eliminated by the Schur
 * complement (a 24×24 reduced camera system, streamed point by point), started from
 * po_trifocal_algebraic, in Hartley-conditioned image coordinates. One algorithm (the bundle
 * of the triplet and its point and line blocks), hence one file over 900 lines.
 * The conditioning scales each image by its own s_k; the residuals are divided by s_k
 * again, so that the minimum is that of the pixel cost (the maximum-likelihood one) and
 * conditioning only improves the numbers.
 * Memory: the current and the trial points, 6n doubles in one allocation. Everything else
 * is streamed point by point: the Schur complement needs only each point's 3×3 block and
 * its 24×3 coupling, which the back-substitution recomputes rather than stores.
 * po_trifocal_optimal_segments adds line-segment triplets to the same bundle: each 3D line
 * L = span{A, B} (4 parameters, see line_complement), its residuals the distances of the
 * measured end points from its images, its 4×4 block eliminated like the point blocks;
 * the state is then the n points followed by the m lines (3n + 8m doubles, twice).
 */
#include <math.h>
#include <string.h>

#include "conditioning.h"
#include "internal.h"
#include "la/lm.h"
#include "linalg.h"
#include "porient/three_images.h"
#include "three_internal.h"

#define LA_N 4
#include "small_tmpl.h"

/* a point's (or line's) block V gets V_SHIFT tr V on its diagonal before it is factored:
 * a point seen along one ray only still factors; 1e-12 changes no determined step */
#define V_SHIFT 1e-12

#define NC 24         /* camera parameters: the 12 + 12 entries of P2, P3 */
#define NG 6          /* gauge freedoms left by P1 = [I | 0] */
#define MAX_ITER 200  /* Levenberg–Marquardt iterations (accepted steps) */
#define MAX_LAMBDA 1e12

static const double I34[12] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0};

typedef struct ml_problem {
    size_t n, m;
    const double *x[3]; /* measured points, n×3, pixels */
    const double *s[3]; /* measured segments, m×4 (xa, ya, xb, yb), pixels */
    poi_cond2 c[3];      /* the conditioning of each image (conditioning.h) */
    double wl;           /* √ of the segments' weight relative to the points (variance
                          * components, three/segments_vce.c); 1: one σ for all */
} ml_problem;

#define NL 8 /* doubles per 3D line: two orthonormal 4-vectors A, B spanning it */

/* residuals (pixels) of one point triplet and their Jacobians */
typedef struct ml_lin {
    double r[3][2];      /* r_k = (π(P̃_k X) − x̃_k) / s_k, images 1, 2, 3 */
    double Jc[2][2][12]; /* ∂r_k / ∂P̃_k (row-major entries), images 2, 3 */
    double Jp[3][2][3];  /* ∂r_k / ∂(a, b, ρ) */
} ml_lin;

/* per point: its normal block V, gradient g_p, camera coupling W (24×3), damped */
typedef struct ml_block {
    double V[9], Vi[9], g[3], W[NC * 3];
} ml_block;

/* residuals (pixels) of one segment triplet, the distances of its two end points from
 * the projected line in each image, and their Jacobians */
typedef struct ml_llin {
    double E[2][4];      /* the line's update directions (complement of span{A, B}) */
    double r[3][2];      /* r_ke, images 1, 2, 3, end points a, b */
    double Jc[2][2][12]; /* ∂r_ke / ∂P̃_k, images 2, 3 */
    double Jl[3][2][4];  /* ∂r_ke / ∂(α1, α2, β1, β2) */
} ml_llin;

/* per line: the 4×4 block, its damped inverse, gradient, camera coupling W (24×4) */
typedef struct ml_lblock {
    double V[16], Vi[16], g[4], W[NC * 4];
} ml_lblock;

static void observed(const ml_problem *pb, int k, size_t i, double z[2])
{
    double y[3];
    poi_cond2_apply_affine(&pb->c[k], pb->x[k] + 3 * i, y);
    z[0] = y[0];
    z[1] = y[1];
}

/*
 * The point X_i = (a, b, 1, ρ): camera 1 = [I | 0] sees it at (a, b), ρ is its projective
 * inverse depth. Every point with a finite image in view 1 has this form, and the
 * remaining gauge transformations H = [I 0; vᵀ λ] only change ρ, so 3 parameters per point
 * describe all of them without a gauge of their own.
 */
static int linearise(const ml_problem *pb, const double P[NC], const double p[3], size_t i,
                     ml_lin *L)
{
    const double X[4] = {p[0], p[1], 1.0, p[2]};
    double z[2], inv = 1.0 / pb->c[0].s;
    int k, b, q;
    observed(pb, 0, i, z);
    L->r[0][0] = (p[0] - z[0]) * inv;
    L->r[0][1] = (p[1] - z[1]) * inv;
    memset(L->Jp[0], 0, sizeof L->Jp[0]);
    L->Jp[0][0][0] = inv;
    L->Jp[0][1][1] = inv;
    for (k = 1; k < 3; k++) {
        const double *Pk = P + 12 * (k - 1);
        double y[3], pi0, pi1, f, sk = pb->c[k].s;
        double(*Jc)[12] = L->Jc[k - 1];
        for (b = 0; b < 3; b++)
            y[b] = poi_dot4(Pk + 4 * b, X);
        if (!(fabs(y[2]) > 0.0))
            return 0;
        pi0 = y[0] / y[2];
        pi1 = y[1] / y[2];
        observed(pb, k, i, z);
        L->r[k][0] = (pi0 - z[0]) / sk;
        L->r[k][1] = (pi1 - z[1]) / sk;
        /* ∂π/∂y = (1/y3) [1 0 −π0; 0 1 −π1], ∂y/∂P_ab = δ_a X_b, ∂y/∂(a, b, ρ) = p1, p2, p4 */
        f = 1.0 / (y[2] * sk);
        for (b = 0; b < 4; b++) {
            Jc[0][b] = f * X[b];
            Jc[0][4 + b] = 0.0;
            Jc[0][8 + b] = -f * pi0 * X[b];
            Jc[1][b] = 0.0;
            Jc[1][4 + b] = f * X[b];
            Jc[1][8 + b] = -f * pi1 * X[b];
        }
        for (q = 0; q < 3; q++) {
            int col = q < 2 ? q : 3;
            L->Jp[k][0][q] = f * (Pk[col] - pi0 * Pk[8 + col]);
            L->Jp[k][1][q] = f * (Pk[4 + col] - pi1 * Pk[8 + col]);
        }
    }
    return isfinite(L->r[1][0] + L->r[1][1] + L->r[2][0] + L->r[2][1]);
}

/* squared reprojection error (pixels²) of one triplet, +∞ where it is not defined */
static double point_cost(const ml_problem *pb, const double P[NC], const double p[3], size_t i)
{
    ml_lin L;
    if (!linearise(pb, P, p, i, &L))
        return HUGE_VAL;
    return poi_sq(L.r[0][0]) + poi_sq(L.r[0][1]) + poi_sq(L.r[1][0]) + poi_sq(L.r[1][1]) +
           poi_sq(L.r[2][0]) + poi_sq(L.r[2][1]);
}

/* conditioned end point e (0: a, 1: b) of segment j in image k, homogeneous */
static void seg_end(const ml_problem *pb, int k, size_t j, int e, double z[3])
{
    poi_cond2_apply_euclid(&pb->c[k], pb->s[k] + 4 * j + 2 * e, z);
    z[2] = 1.0;
}

/*
 * The 3D line is span{A, B} (A, B orthonormal 4-vectors, L = [A | B]): any basis of the
 * span is the same line, so the update moves A and B only in the two directions E
 * orthogonal to the span, A + α1 e1 + α2 e2, B + β1 e1 + β2 e2 — 4 parameters, the
 * dimension of the lines of P³, a chart without singularity at the current line (the
 * local update of Bartoli & Sturm's orthonormal representation, in homogeneous form).
 * E: Gram–Schmidt of the standard basis vectors that keep most of their length.
 */
static void line_complement(const double L[NL], double E[2][4])
{
    const double *basis[4];
    int q, j, b, c, nb = 2, pass;
    basis[0] = L;
    basis[1] = L + 4;
    for (q = 0; q < 2; q++) {
        double best = -1.0, n;
        int jb = 0;
        for (j = 0; j < 4; j++) { /* length² of e_j after projecting out the basis */
            double t = 1.0;
            for (b = 0; b < nb; b++)
                t -= poi_sq(basis[b][j]);
            if (t > best) {
                best = t;
                jb = j;
            }
        }
        for (c = 0; c < 4; c++)
            E[q][c] = c == jb ? 1.0 : 0.0;
        for (pass = 0; pass < 2; pass++)
            for (b = 0; b < nb; b++) {
                double d = poi_dot4(E[q], basis[b]);
                for (c = 0; c < 4; c++)
                    E[q][c] -= d * basis[b][c];
            }
        n = poi_norm(E[q], 4);
        for (c = 0; c < 4; c++)
            E[q][c] /= n;
        basis[nb++] = E[q];
    }
}

/* A, B of L made orthonormal (the same line); 0 if they are dependent */
static int line_orthonormalise(double L[NL])
{
    double n = poi_norm(L, 4), d;
    int c, pass;
    if (!(n > 0.0))
        return 0;
    for (c = 0; c < 4; c++)
        L[c] /= n;
    n = poi_norm(L + 4, 4);
    for (pass = 0; pass < 2; pass++) {
        d = poi_dot4(L, L + 4);
        for (c = 0; c < 4; c++)
            L[4 + c] -= d * L[c];
    }
    d = poi_norm(L + 4, 4);
    if (!(d > 1e-9 * n))
        return 0;
    for (c = 0; c < 4; c++)
        L[4 + c] /= d;
    return 1;
}

/*
 * The segment's residuals: image k sees the line l_k = (P̃_k A) × (P̃_k B) (P̃_1 = [I | 0]),
 * the residual of end point z is its distance lᵀz / ‖(l1, l2)‖ (conditioned, then / s_k:
 * pixels), the maximum-likelihood error of a line measured by its end points (H&Z 16.4
 * / Bartoli & Sturm 2005). With u = ∂r/∂l and dl = da × b + a × db:
 * ∂r/∂a = b × u, ∂r/∂b = u × a (a = P̃A, b = P̃B), ∂a/∂P̃_ij = δ_i A_j, ∂a/∂α_q = P̃ e_q.
 */
static int line_linearise(const ml_problem *pb, const double P[NC], const double L[NL],
                          size_t j, ml_llin *Q)
{
    int k, e, a, b, q;
    line_complement(L, Q->E);
    for (k = 0; k < 3; k++) {
        const double *Pk = k ? P + 12 * (k - 1) : I34;
        double pa[3], pbv[3], l[3], PE[2][3], h, f;
        for (a = 0; a < 3; a++) {
            pa[a] = poi_dot4(Pk + 4 * a, L);
            pbv[a] = poi_dot4(Pk + 4 * a, L + 4);
            PE[0][a] = poi_dot4(Pk + 4 * a, Q->E[0]);
            PE[1][a] = poi_dot4(Pk + 4 * a, Q->E[1]);
        }
        poi_cross3(pa, pbv, l);
        h = hypot(l[0], l[1]);
        if (!(h > 0.0))
            return 0; /* the line through the centre of camera k */
        f = pb->wl / (h * pb->c[k].s);
        for (e = 0; e < 2; e++) {
            double z[3], d, u[3], ga[3], gb[3];
            seg_end(pb, k, j, e, z);
            d = poi_dot3(l, z);
            Q->r[k][e] = d * f;
            u[0] = (z[0] - d * l[0] / (h * h)) * f;
            u[1] = (z[1] - d * l[1] / (h * h)) * f;
            u[2] = z[2] * f;
            poi_cross3(pbv, u, ga);
            poi_cross3(u, pa, gb);
            if (k)
                for (a = 0; a < 3; a++)
                    for (b = 0; b < 4; b++)
                        Q->Jc[k - 1][e][4 * a + b] = ga[a] * L[b] + gb[a] * L[4 + b];
            for (q = 0; q < 2; q++) {
                Q->Jl[k][e][q] = poi_dot3(ga, PE[q]);
                Q->Jl[k][e][2 + q] = poi_dot3(gb, PE[q]);
            }
        }
    }
    return isfinite(Q->r[0][0] + Q->r[0][1] + Q->r[1][0] + Q->r[1][1] + Q->r[2][0] +
                    Q->r[2][1]);
}

/* squared end-point distances (pixels²) of one segment triplet, +∞ where not defined */
static double line_cost(const ml_problem *pb, const double P[NC], const double L[NL], size_t j)
{
    ml_llin Q;
    if (!line_linearise(pb, P, L, j, &Q))
        return HUGE_VAL;
    return poi_sq(Q.r[0][0]) + poi_sq(Q.r[0][1]) + poi_sq(Q.r[1][0]) + poi_sq(Q.r[1][1]) +
           poi_sq(Q.r[2][0]) + poi_sq(Q.r[2][1]);
}

/* the state Z: the n points (3 each), then the m lines (NL each) */
static double total_cost(const ml_problem *pb, const double P[NC], const double *Z)
{
    double c = 0.0;
    size_t i;
    for (i = 0; i < pb->n; i++)
        c += point_cost(pb, P, Z + 3 * i, i);
    for (i = 0; i < pb->m; i++)
        c += line_cost(pb, P, Z + 3 * pb->n + NL * i, i);
    return c;
}

/* inverse of a symmetric positive definite 3×3 (0 if it is not: Sylvester's criterion,
 * the leading minors M[0], adj(M)[8] and det M are positive) */
static int inv3_spd(const double M[9], double Mi[9])
{
    if (!(M[0] > 0.0) || !(M[0] * M[4] - M[1] * M[3] > 0.0) || !(poi_det3(M) > 0.0))
        return 0;
    return poi_inv3(M, Mi, 0.0);
}

/*
 * The point block of the normal equations: V = Σ Jpᵀ Jp, damped by Marquardt's
 * (1 + λ) on its diagonal (floored, so that a point without depth information, e.g. on
 * the baseline in both images, keeps a regular block), g = Σ Jpᵀ r, W = Σ Jcᵀ Jp.
 */
static int point_block(const ml_lin *L, double lambda, ml_block *B)
{
    int k, r, a, q;
    memset(B, 0, sizeof *B);
    for (k = 0; k < 3; k++)
        for (r = 0; r < 2; r++)
            for (a = 0; a < 3; a++) {
                B->g[a] += L->Jp[k][r][a] * L->r[k][r];
                for (q = 0; q < 3; q++)
                    B->V[3 * a + q] += L->Jp[k][r][a] * L->Jp[k][r][q];
            }
    for (k = 0; k < 2; k++)
        for (r = 0; r < 2; r++)
            for (a = 0; a < 12; a++) {
                double j = L->Jc[k][r][a];
                if (j != 0.0)
                    for (q = 0; q < 3; q++)
                        B->W[3 * (12 * k + a) + q] += j * L->Jp[k + 1][r][q];
            }
    {
        double D[9], eps = V_SHIFT * (B->V[0] + B->V[4] + B->V[8]);
        memcpy(D, B->V, sizeof D);
        for (a = 0; a < 3; a++)
            D[4 * a] = (D[4 * a] + eps) * (1.0 + lambda);
        return inv3_spd(D, B->Vi);
    }
}

/* Cholesky solution of A x = b (A n×n symmetric positive definite, destroyed); 0 if not PD */
static int chol_solve(int n, double *A, double *b)
{
    if (!poi_cholesky(n, A))
        return 0;
    poi_cholesky_solve(n, A, b);
    return 1;
}

/*
 * The line block, as point_block: V = Σ Jlᵀ Jl (4×4) damped (floored) on its diagonal,
 * g = Σ Jlᵀ r, W = Σ Jcᵀ Jl (24×4), V⁻¹ by Cholesky.
 */
static int line_block(const ml_llin *Q, double lambda, ml_lblock *B)
{
    double D[16], eps;
    int k, r, a, q;
    memset(B, 0, sizeof *B);
    for (k = 0; k < 3; k++)
        for (r = 0; r < 2; r++)
            for (a = 0; a < 4; a++) {
                B->g[a] += Q->Jl[k][r][a] * Q->r[k][r];
                for (q = 0; q < 4; q++)
                    B->V[4 * a + q] += Q->Jl[k][r][a] * Q->Jl[k][r][q];
            }
    for (k = 0; k < 2; k++)
        for (r = 0; r < 2; r++)
            for (a = 0; a < 12; a++)
                for (q = 0; q < 4; q++)
                    B->W[4 * (12 * k + a) + q] += Q->Jc[k][r][a] * Q->Jl[k + 1][r][q];
    memcpy(D, B->V, sizeof D);
    eps = V_SHIFT * (D[0] + D[5] + D[10] + D[15]);
    for (a = 0; a < 4; a++)
        D[5 * a] = (D[5 * a] + eps) * (1.0 + lambda);
    if (!poi_cholesky(4, D))
        return 0;
    for (q = 0; q < 4; q++) { /* the columns of V⁻¹ (symmetric: stored as rows) */
        double col[4] = {0.0, 0.0, 0.0, 0.0};
        col[q] = 1.0;
        poi_cholesky_solve(4, D, col);
        memcpy(B->Vi + 4 * q, col, sizeof col);
    }
    return 1;
}

/*
 * The lines' part of the reduced camera system (see camera_step): U += Σ Jcᵀ Jc,
 * g_c += Σ Jcᵀ r, S −= W V⁻¹ Wᵀ, rhs += W V⁻¹ g, the upper triangle of S.
 */
static int line_normals(const ml_problem *pb, const double P[NC], const double *Lz,
                        double lambda, double *S, double rhs[NC], double gc[NC],
                        double du[NC])
{
    size_t j;
    int a, b, k, r;
    for (j = 0; j < pb->m; j++) {
        ml_llin Q;
        ml_lblock B;
        double Y[NC * 4];
        if (!line_linearise(pb, P, Lz + NL * j, j, &Q) || !line_block(&Q, lambda, &B))
            return 0;
        for (k = 0; k < 2; k++)
            for (r = 0; r < 2; r++) {
                const double *J = Q.Jc[k][r];
                double *Sk = S + (NC + 1) * 12 * k;
                for (a = 0; a < 12; a++) {
                    gc[12 * k + a] += J[a] * Q.r[k + 1][r];
                    du[12 * k + a] += J[a] * J[a];
                    for (b = a; b < 12; b++)
                        Sk[NC * a + b] += J[a] * J[b];
                }
            }
        poi_matmul(NC, 4, 4, B.W, B.Vi, Y);
        for (a = 0; a < NC; a++) {
            rhs[a] += poi_dot4(Y + 4 * a, B.g);
            for (b = a; b < NC; b++)
                S[NC * a + b] -= poi_dot4(Y + 4 * a, B.W + 4 * b);
        }
    }
    return 1;
}

/*
 * Back-substitution of the lines, δ_j = V_j⁻¹ (−g_j − W_jᵀ δc), at the linearisation of
 * (P, L); writes the new lines to Ln and returns their cost at Pn.
 */
static double line_steps(const ml_problem *pb, const double P[NC], const double *Lz,
                         double lambda, const double dc[NC], const double Pn[NC], double *Ln)
{
    double c = 0.0;
    size_t j;
    for (j = 0; j < pb->m; j++) {
        ml_llin Q;
        ml_lblock B;
        double t[4], d[4], *L = Ln + NL * j;
        const double *L0 = Lz + NL * j;
        int a, q;
        if (!line_linearise(pb, P, L0, j, &Q) || !line_block(&Q, lambda, &B))
            return HUGE_VAL;
        for (q = 0; q < 4; q++) {
            t[q] = -B.g[q];
            for (a = 0; a < NC; a++)
                t[q] -= B.W[4 * a + q] * dc[a];
        }
        for (q = 0; q < 4; q++)
            d[q] = poi_dot4(B.Vi + 4 * q, t);
        for (a = 0; a < 4; a++) {
            L[a] = L0[a] + d[0] * Q.E[0][a] + d[1] * Q.E[1][a];
            L[4 + a] = L0[4 + a] + d[2] * Q.E[0][a] + d[3] * Q.E[1][a];
        }
        if (!line_orthonormalise(L))
            return HUGE_VAL;
        c += line_cost(pb, Pn, L, j);
    }
    return c;
}

/*
 * The gauge. P1 = [I | 0] is kept by H = [I 0; vᵀ λ] (4 dof), and the scales of P2 and P3
 * are free (2 more). Their tangents in the 24 camera entries: P2 (scale of P2), P3 (scale
 * of P3), and for each of the 4 entries m of (v, λ) the change p4 e_mᵀ of both cameras
 * (p4 the fourth column); the points follow (ρ only). These 6 directions span the null
 * space of the reduced camera system; Q is an orthonormal basis of them (modified
 * Gram–Schmidt, twice). Returns 0 if they are dependent (a camera centre of 2 or 3 at that
 * of camera 1, p4 = 0).
 */
static int gauge_basis(const double P[NC], double Q[NG][NC])
{
    int g, h, m, a, pass;
    memset(Q, 0, sizeof(double) * NG * NC);
    for (a = 0; a < 12; a++) {
        Q[0][a] = P[a];
        Q[1][12 + a] = P[12 + a];
    }
    for (m = 0; m < 4; m++)
        for (a = 0; a < 3; a++) {
            Q[2 + m][4 * a + m] = P[4 * a + 3];
            Q[2 + m][12 + 4 * a + m] = P[12 + 4 * a + 3];
        }
    for (g = 0; g < NG; g++) {
        double n0 = poi_norm(Q[g], NC), n;
        for (pass = 0; pass < 2; pass++)
            for (h = 0; h < g; h++) {
                double d = 0.0;
                for (a = 0; a < NC; a++)
                    d += Q[g][a] * Q[h][a];
                for (a = 0; a < NC; a++)
                    Q[g][a] -= d * Q[h][a];
            }
        n = poi_norm(Q[g], NC);
        if (!(n > 1e-9 * n0))
            return 0;
        for (a = 0; a < NC; a++)
            Q[g][a] /= n;
    }
    return 1;
}

/*
 * One damped Gauss–Newton step of the cameras: the reduced system
 * S δc = −g_c + Σ W_i V_i⁻¹ g_i, S = U − Σ W_i V_i⁻¹ W_iᵀ (U damped like V), accumulated
 * point by point (H&Z A6.3). The gauge directions are projected out: with Π = I − Q Qᵀ,
 * (Π S Π + α Q Qᵀ) δc = Π rhs has the unique solution with Qᵀ δc = 0 (α = tr S / 24 only
 * makes the matrix regular), the minimum-norm step in the camera entries.
 */
static int camera_step(const ml_problem *pb, const double P[NC], const double *X,
                       double lambda, double (*Q)[NC], double dc[NC])
{
    /* one 24×24 matrix on the stack (with Π S Π formed in place from S Qᵀ and Q S Qᵀ: the
     * explicit Π and products took four of them, 19 KB) */
    double S[NC * NC], SQ[NC][NG], G[NG][NG], rhs[NC], gc[NC], du[NC], qr[NG], dmax = 0.0,
        tr;
    size_t i;
    int a, b, g, h;
    memset(S, 0, sizeof S);
    memset(rhs, 0, sizeof rhs);
    memset(gc, 0, sizeof gc);
    memset(du, 0, sizeof du);
    for (i = 0; i < pb->n; i++) {
        ml_lin L;
        ml_block B;
        double Y[NC * 3];
        int k, r;
        if (!linearise(pb, P, X + 3 * i, i, &L) || !point_block(&L, lambda, &B))
            return 0;
        for (k = 0; k < 2; k++) /* U = Σ Jcᵀ Jc (two 12×12 blocks), g_c = Σ Jcᵀ r */
            for (r = 0; r < 2; r++) {
                const double *J = L.Jc[k][r];
                double *Sk = S + (NC + 1) * 12 * k;
                for (a = 0; a < 12; a++) {
                    if (J[a] == 0.0)
                        continue;
                    gc[12 * k + a] += J[a] * L.r[k + 1][r];
                    du[12 * k + a] += J[a] * J[a];
                    for (b = a; b < 12; b++)
                        Sk[NC * a + b] += J[a] * J[b];
                }
            }
        poi_matmul(NC, 3, 3, B.W, B.Vi, Y); /* Y = W V⁻¹; S = U − Σ Y Wᵀ */
        for (a = 0; a < NC; a++) {
            rhs[a] += Y[3 * a] * B.g[0] + Y[3 * a + 1] * B.g[1] + Y[3 * a + 2] * B.g[2];
            for (b = a; b < NC; b++)
                S[NC * a + b] -= Y[3 * a] * B.W[3 * b] + Y[3 * a + 1] * B.W[3 * b + 1] +
                                 Y[3 * a + 2] * B.W[3 * b + 2];
        }
    }
    if (pb->m && !line_normals(pb, P, X + 3 * pb->n, lambda, S, rhs, gc, du))
        return 0;
    for (a = 0; a < NC; a++)
        dmax = fmax(dmax, du[a]);
    for (a = 0; a < NC; a++) { /* damping by U's diagonal (floored), symmetric fill */
        S[(NC + 1) * a] += lambda * fmax(du[a], POI_LM_DAMP_FLAT * dmax);
        rhs[a] -= gc[a];
        for (b = 0; b < a; b++)
            S[NC * a + b] = S[NC * b + a];
    }
    /* Π S Π = S − Qᵀ(S Qᵀ)ᵀ − (S Qᵀ) Q + Qᵀ (Q S Qᵀ) Q, Π = I − Qᵀ Q (rows of Q orthonormal) */
    for (a = 0; a < NC; a++)
        for (g = 0; g < NG; g++) {
            double t = 0.0;
            for (b = 0; b < NC; b++)
                t += S[NC * a + b] * Q[g][b];
            SQ[a][g] = t;
        }
    for (g = 0; g < NG; g++)
        for (h = 0; h < NG; h++) {
            double t = 0.0;
            for (a = 0; a < NC; a++)
                t += Q[g][a] * SQ[a][h];
            G[g][h] = t;
        }
    for (a = 0; a < NC; a++)
        for (b = 0; b < NC; b++) {
            double t = S[NC * a + b];
            for (g = 0; g < NG; g++) {
                double qg = 0.0;
                for (h = 0; h < NG; h++)
                    qg += G[g][h] * Q[h][b];
                t += Q[g][a] * (qg - SQ[b][g]) - SQ[a][g] * Q[g][b];
            }
            S[NC * a + b] = t;
        }
    for (tr = 0.0, a = 0; a < NC; a++)
        tr += S[(NC + 1) * a];
    if (!(tr > 0.0))
        return 0;
    for (a = 0; a < NC; a++) /* + α Qᵀ Q, α = tr / 24: regular, Qᵀ δc = 0 */
        for (b = 0; b < NC; b++)
            for (g = 0; g < NG; g++)
                S[NC * a + b] += tr / NC * Q[g][a] * Q[g][b];
    for (g = 0; g < NG; g++) { /* Π rhs */
        qr[g] = 0.0;
        for (a = 0; a < NC; a++)
            qr[g] += Q[g][a] * rhs[a];
    }
    for (a = 0; a < NC; a++) {
        dc[a] = rhs[a];
        for (g = 0; g < NG; g++)
            dc[a] -= Q[g][a] * qr[g];
    }
    return chol_solve(NC, S, dc) && poi_finite(dc, NC);
}

/*
 * Back-substitution point by point, δp_i = V_i⁻¹ (−g_i − W_iᵀ δc), at the linearisation
 * of (P, X); writes the new points to Xn and returns the cost at (Pn, Xn).
 */
static double point_steps(const ml_problem *pb, const double P[NC], const double *X,
                          double lambda, const double dc[NC], const double Pn[NC],
                          double *Xn)
{
    double c = 0.0;
    size_t i;
    for (i = 0; i < pb->n; i++) {
        ml_lin L;
        ml_block B;
        double t[3];
        int a, q;
        if (!linearise(pb, P, X + 3 * i, i, &L) || !point_block(&L, lambda, &B))
            return HUGE_VAL;
        for (q = 0; q < 3; q++) {
            t[q] = -B.g[q];
            for (a = 0; a < NC; a++)
                t[q] -= B.W[3 * a + q] * dc[a];
        }
        for (q = 0; q < 3; q++)
            Xn[3 * i + q] = X[3 * i + q] + poi_dot3(B.Vi + 3 * q, t);
        c += point_cost(pb, Pn, Xn + 3 * i, i);
    }
    if (pb->m)
        c += line_steps(pb, P, X + 3 * pb->n, lambda, dc, Pn, Xn + 3 * pb->n);
    return c;
}

static void unit_cameras(double P[NC])
{
    int k, a;
    for (k = 0; k < 2; k++) {
        double n = poi_norm(P + 12 * k, 12);
        for (a = 0; a < 12; a++)
            P[12 * k + a] /= n;
    }
}

/*
 * Linear triangulation along the ray of x̃1: X = (ã1, b̃1, 1, ρ) with ρ the least-squares
 * solution of the four equations y_1 − ũ_k y_3 = 0, y_2 − ṽ_k y_3 = 0 of images 2, 3
 * (y = P̃_k X, linear in ρ). ρ = 0 where the ray gives no depth (the point on both
 * baselines); the bundle then fixes it.
 */
static void triangulate(const ml_problem *pb, const double P[NC], size_t i, double p[3])
{
    double z[2], scc = 0.0, scd = 0.0;
    int k, r;
    observed(pb, 0, i, p);
    for (k = 1; k < 3; k++) {
        const double *Pk = P + 12 * (k - 1);
        const double h[4] = {p[0], p[1], 1.0, 0.0};
        observed(pb, k, i, z);
        for (r = 0; r < 2; r++) {
            double c = Pk[4 * r + 3] - z[r] * Pk[11];
            double d = poi_dot4(Pk + 4 * r, h) - z[r] * poi_dot4(Pk + 8, h);
            scc += c * c;
            scd += c * d;
        }
    }
    p[2] = scc > 0.0 ? -scd / scc : 0.0;
}

/* P̃ = C_k P diag(C_1⁻¹, 1) (to conditioned coordinates, keeping P̃1 = [I | 0]); inverse */
static void condition_camera(const poi_cond2 *ck, const poi_cond2 *c1, const double P[12],
                             int inverse, double out[12])
{
    double Ck[9], C[9], C1[16] = {0}, M[12];
    int i, j;
    if (inverse) {
        poi_cond2_inverse(ck, Ck);
        poi_cond2_matrix(c1, C);
    } else {
        poi_cond2_matrix(ck, Ck);
        poi_cond2_inverse(c1, C);
    }
    for (i = 0; i < 3; i++) /* diag(C, 1) */
        for (j = 0; j < 3; j++)
            C1[4 * i + j] = C[3 * i + j];
    C1[15] = 1.0;
    poi_matmul(3, 3, 4, Ck, P, M);
    poi_matmul(3, 4, 4, M, C1, out);
}

static po_status check_input(size_t n, const double *x1, const double *x2, const double *x3,
                             const double *T)
{
    size_t i;
    if (!x1 || !x2 || !x3 || !T || !poi_count_ok(n))
        return PO_EINVAL;
    if (n < 7)
        return PO_ETOOFEW;
    if (!poi_finite(x1, 3 * n) || !poi_finite(x2, 3 * n) || !poi_finite(x3, 3 * n))
        return PO_ENONFINITE;
    for (i = 0; i < n; i++)
        if (x1[3 * i + 2] == 0.0 || x2[3 * i + 2] == 0.0 || x3[3 * i + 2] == 0.0)
            return PO_EDEGENERATE;
    return PO_OK;
}

/*
 * Levenberg–Marquardt over (P̃2, P̃3, X̃) from the start in P, X (conditioned); X and Xn
 * are two n×3 arrays, the result is left in *X (the pointers may be swapped). The damped
 * system is the bundle's own (camera_step, point_steps: the Schur complement streamed per
 * λ). The damping: λ from 1e-3, ×10 per rejected step up to 1e12, ÷10 per accepted one
 * down to 1e-12; a step must lower the cost; a relative decrease < 1e-12 is the minimum.
 */
static const poi_lm_policy BUNDLE_LM = {
    .lambda0 = 1e-3, .up = 10.0, .down = 10.0, .cap = MAX_LAMBDA, .floor = POI_LM_LAMBDA_FLOOR,
    .floor_clamps = 1, .max_iter = MAX_ITER, .rel_tol = POI_LM_REL_TOL, .singular = PO_OK};

static po_status bundle(const ml_problem *pb, double P[NC], double **X, double **Xn,
                        double *cost)
{
    double Q[NG][NC], dc[NC], Pn[NC], c = total_cost(pb, P, *X);
    poi_lm lm;
    int a, rq;
    if (!isfinite(c))
        return PO_EDEGENERATE;
    poi_lm_start(&lm, &BUNDLE_LM, NC, NULL, c);
    while ((rq = poi_lm_next(&lm)) != POI_LM_DONE) {
        if (rq == POI_LM_LINEARIZE) {
            if (!gauge_basis(P, Q))
                return PO_EDEGENERATE;
        } else if (rq == POI_LM_TRIAL) {
            if (camera_step(pb, P, *X, lm.lambda, Q, dc)) {
                for (a = 0; a < NC; a++)
                    Pn[a] = P[a] + dc[a];
                lm.trial = point_steps(pb, P, *X, lm.lambda, dc, Pn, *Xn);
            }
        } else {
            double *t = *X;
            *X = *Xn;
            *Xn = t;
            memcpy(P, Pn, sizeof Pn);
            unit_cameras(P); /* a gauge change: the points stay valid */
        }
    }
    *cost = lm.cost;
    return PO_OK;
}

/* Jacobi on the 4×4 Σ π πᵀ of line_start: the squared off-diagonal down to 1e-32 of the
 * squared diagonal (its rounding), at most 50 sweeps; the line's start needs no more */
#define JACOBI4_TOL 1e-32
#define JACOBI4_SWEEPS 50

/*
 * The start of a 3D line: the least-squares intersection of the back-projected planes
 * π_k = P̃_kᵀ l̃_k of the three images (l̃_k through the conditioned end points, each π_k of
 * unit norm), span{A, B} the two eigenvectors of Σ π_k π_kᵀ of the smallest eigenvalues
 * (exact data: its null space); rather than one pair of planes, whose intersection fails
 * where the line lies in the epipolar plane of that pair.
 */
static int line_start(const ml_problem *pb, const double P[NC], size_t j, double L[NL])
{
    double M[16], V[16], w[4];
    int k, a, b;
    memset(M, 0, sizeof M);
    for (k = 0; k < 3; k++) {
        const double *Pk = k ? P + 12 * (k - 1) : I34;
        double za[3], zb[3], l[3], pi[4], n;
        seg_end(pb, k, j, 0, za);
        seg_end(pb, k, j, 1, zb);
        poi_cross3(za, zb, l);
        for (b = 0; b < 4; b++)
            pi[b] = Pk[b] * l[0] + Pk[4 + b] * l[1] + Pk[8 + b] * l[2];
        n = poi_norm(pi, 4);
        if (!(n > 0.0) || !isfinite(n))
            return 0;
        for (a = 0; a < 4; a++)
            for (b = 0; b < 4; b++)
                M[4 * a + b] += pi[a] * pi[b] / (n * n);
    }
    /* span{A, B}: the eigenvectors of the two smallest eigenvalues, rows 0 and 1 of V */
    poi_jacobi_4(M, NULL, JACOBI4_TOL, JACOBI4_SWEEPS, w, V);
    memcpy(L, V, sizeof(double) * 8);
    return isfinite(poi_norm(L, NL)) && line_orthonormalise(L);
}

/*
 * From the algebraic tensor T0 (pixels) to the result, shared by both estimates: its
 * cameras conditioned, each point triangulated along its ray in image 1, each line from
 * its back-projected planes, the bundle, back to pixels. mem: 2 (3n + 8m) doubles, the
 * current and the trial state. Outputs written only on success; cost in pixels².
 */
static po_status optimal_from(const ml_problem *pb, const double T0[27], double *mem,
                              double T[27], double P2[12], double P3[12], double *cost_out,
                              double *cost_lines)
{
    double Q2[12], Q3[12], P[NC], Tn[27], cost, nt, dot;
    double *X = mem, *Xn = mem + 3 * pb->n + NL * pb->m;
    size_t i;
    int k;
    po_status st = po_trifocal_projections(T0, Q2, Q3);
    if (st != PO_OK)
        return st;
    condition_camera(&pb->c[1], &pb->c[0], Q2, 0, P);
    condition_camera(&pb->c[2], &pb->c[0], Q3, 0, P + 12);
    unit_cameras(P);
    if (!poi_finite(P, NC))
        return PO_EDEGENERATE;
    for (i = 0; i < pb->n; i++)
        triangulate(pb, P, i, X + 3 * i);
    for (i = 0; i < pb->m; i++)
        if (!line_start(pb, P, i, X + 3 * pb->n + NL * i))
            return PO_EDEGENERATE;
    st = bundle(pb, P, &X, &Xn, &cost);
    if (st != PO_OK)
        return st;
    if (cost_lines) /* the segments' share of the cost, unweighted (pixels²) */
        for (*cost_lines = 0.0, i = 0; i < pb->m; i++)
            *cost_lines += line_cost(pb, P, X + 3 * pb->n + NL * i, i) / (pb->wl * pb->wl);
    /* back to pixels: P_k = C_k⁻¹ P̃_k diag(C_1, 1), P1 = [I | 0] again */
    condition_camera(&pb->c[1], &pb->c[0], P, 1, Q2);
    condition_camera(&pb->c[2], &pb->c[0], P + 12, 1, Q3);
    memcpy(P, Q2, sizeof Q2);
    memcpy(P + 12, Q3, sizeof Q3);
    unit_cameras(P);
    if (po_trifocal_from_projections(I34, P, P + 12, Tn) != PO_OK)
        return PO_EDEGENERATE;
    nt = poi_norm(Tn, 27);
    for (dot = 0.0, k = 0; k < 27; k++)
        dot += Tn[k] * T0[k];
    if (!(nt > 0.0) || !isfinite(nt))
        return PO_EDEGENERATE;
    /* unit norm and the sign of the algebraic start; T is linear in P3, so −P3 (the same
     * camera) keeps T a positive multiple of the tensor of [I | 0], P2, P3 */
    if (dot < 0.0) {
        nt = -nt;
        for (k = 0; k < 12; k++)
            P[12 + k] = -P[12 + k];
    }
    for (k = 0; k < 27; k++)
        Tn[k] /= nt;
    memcpy(T, Tn, sizeof Tn);
    if (P2)
        memcpy(P2, P, sizeof Q2);
    if (P3)
        memcpy(P3, P + 12, sizeof Q3);
    *cost_out = cost;
    return PO_OK;
}

/*
 * RMS transfer error (pixels, in image b) of the least-squares homography xb ≅ H x1 of
 * the n points (conditioned DLT, the 9×9 normal matrix): the parallax between the images.
 * When the centre of camera b is that of camera 1 a homography explains them to the noise,
 * whatever the depths (HUGE_VAL if no homography could be fitted).
 */
static double homography_rms(size_t n, const double *x1, const double *xb)
{
    poi_cond2 c1, cb;
    double M[81], w[9], Z[81], err = 0.0;
    size_t i;
    int r, c;
    if (poi_cond2_points(n, x1, 0, &c1) != PO_OK || poi_cond2_points(n, xb, 0, &cb) != PO_OK)
        return HUGE_VAL;
    memset(M, 0, sizeof M);
    for (i = 0; i < n; i++) {
        double X[3], y[3], u, v, rows[2][9];
        poi_cond2_apply(&c1, x1 + 3 * i, X);
        poi_cond2_apply(&cb, xb + 3 * i, y);
        u = y[0];
        v = y[1];
        for (c = 0; c < 3; c++) { /* (0ᵀ, −Xᵀ, v Xᵀ) and (Xᵀ, 0ᵀ, −u Xᵀ) */
            rows[0][c] = 0.0, rows[0][3 + c] = -X[c], rows[0][6 + c] = v * X[c];
            rows[1][c] = X[c], rows[1][3 + c] = 0.0, rows[1][6 + c] = -u * X[c];
        }
        for (r = 0; r < 81; r++)
            M[r] += rows[0][r / 9] * rows[0][r % 9] + rows[1][r / 9] * rows[1][r % 9];
    }
    if (poi_eig_sym(9, M, w, Z) != PO_OK)
        return HUGE_VAL;
    for (i = 0; i < n; i++) { /* Z row 0: H̃ of the smallest eigenvalue */
        double X[3], y[3];
        poi_cond2_apply(&c1, x1 + 3 * i, X);
        for (r = 0; r < 3; r++)
            y[r] = Z[3 * r] * X[0] + Z[3 * r + 1] * X[1] + Z[3 * r + 2] * X[2];
        if (!(fabs(y[2]) > 0.0))
            return HUGE_VAL;
        y[0] = y[0] / y[2] / cb.s + cb.c[0] - xb[3 * i] / xb[3 * i + 2];
        y[1] = y[1] / y[2] / cb.s + cb.c[1] - xb[3 * i + 1] / xb[3 * i + 2];
        err += y[0] * y[0] + y[1] * y[1];
    }
    return sqrt(err / (2.0 * (double)n));
}

po_status po_trifocal_optimal(size_t npts, const double *x1, const double *x2,
                              const double *x3, double T[27], double P2[12], double P3[12],
                              double *rms)
{
    ml_problem pb;
    double T0[27], *mem, *Tr, *Q, cost, sigma;
    int k;
    po_status st = check_input(npts, x1, x2, x3, T);
    if (st != PO_OK)
        return st;
    if (!POI_HAVE_MALLOC)
        return PO_EUNSUPPORTED;
    pb.n = npts;
    pb.m = 0;
    pb.wl = 1.0;
    pb.x[0] = x1;
    pb.x[1] = x2;
    pb.x[2] = x3;
    pb.s[0] = pb.s[1] = pb.s[2] = NULL;
    for (k = 0; k < 3; k++)
        if (poi_cond2_points(npts, pb.x[k], 0, &pb.c[k]) != PO_OK)
            return PO_EDEGENERATE;
    /* start: the consistent algebraic tensor */
    st = po_trifocal_algebraic(npts, x1, x2, x3, 0, NULL, NULL, NULL, T0);
    if (st != PO_OK)
        return st;
    if (npts > ((size_t)-1) / (6 * sizeof(double)) - 51)
        return PO_ENOMEM;
    /* the state, then the result until it is accepted (off the stack: 16 KiB in all) */
    mem = (double *)poi_malloc((6 * npts + 51) * sizeof(double));
    if (!mem)
        return PO_ENOMEM;
    Tr = mem + 6 * npts;
    Q = Tr + 27;
    st = optimal_from(&pb, T0, mem, Tr, Q, Q + 12, &cost, NULL);
    if (st != PO_OK) {
        poi_free(mem);
        return st;
    }
    /* a camera centred at camera 1's (camera 2 or 3 only rotated about it): the points then
     * have no parallax in that image, its epipole is undefined and the algebraic start
     * arbitrary (12 triplets, 0.3 px: the bundle ends at 3.6 px RMS). Caught as a
     * homography from image 1 that carries the points better than 1.5 times the noise
     * the bundle leaves (σ̂² = cost / (3n − 18)); 2 px of parallax over the points
     * (0.3 px noise) passes. */
    sigma = sqrt(cost / (3.0 * (double)npts - 18.0));
    if (homography_rms(npts, x1, x2) <= 1.5 * sigma ||
        homography_rms(npts, x1, x3) <= 1.5 * sigma) {
        poi_free(mem);
        return PO_EDEGENERATE;
    }
    memcpy(T, Tr, 27 * sizeof(double));
    if (P2)
        memcpy(P2, Q, 12 * sizeof(double));
    if (P3)
        memcpy(P3, Q + 12, 12 * sizeof(double));
    poi_free(mem);
    if (rms)
        *rms = sqrt(cost / (6.0 * (double)npts));
    return PO_OK;
}

/* the checks of po_trifocal_optimal_segments, in the order of the documented codes */
static po_status check_segments(size_t n, const double *const x[3], size_t m,
                                const double *const s[3], const double *T)
{
    size_t i;
    int k;
    if (!T || !poi_count_ok(n) || !poi_count_ok(m))
        return PO_EINVAL;
    for (k = 0; k < 3; k++)
        if ((n && !x[k]) || (m && !s[k]))
            return PO_EINVAL;
    if (n < 7 && m < 13 && 4 * n + 2 * m < 26) /* 4 constraints a point, 2 a segment */
        return PO_ETOOFEW;
    for (k = 0; k < 3; k++)
        if ((n && !poi_finite(x[k], 3 * n)) || (m && !poi_finite(s[k], 4 * m)))
            return PO_ENONFINITE;
    for (k = 0; k < 3; k++) {
        for (i = 0; i < n; i++)
            if (x[k][3 * i + 2] == 0.0)
                return PO_EDEGENERATE; /* a point at infinity */
        for (i = 0; i < m; i++) {
            const double *sg = s[k] + 4 * i;
            if (sg[0] == sg[2] && sg[1] == sg[3])
                return PO_EDEGENERATE; /* a segment of zero length */
        }
    }
    return PO_OK;
}

/* the variance component iterations of po_trifocal_optimal_segments_vce: at most VCE_ITER
 * re-weighted minima, stopped when the weight changes by less than VCE_TOL relatively; the
 * weight bounded to [1/VCE_MAX, VCE_MAX] (a group whose residuals vanish, e.g. exact data,
 * must not take all the weight) */
#define VCE_ITER 10
#define VCE_TOL 1e-3
#define VCE_MAX 1e4

static po_status optimal_segments(size_t npts, const double *x1, const double *x2,
                                  const double *x3, size_t nseg, const double *s1,
                                  const double *s2, const double *s3, double T[27],
                                  double P2[12], double P3[12], double *rms, double factors[2])
{
    ml_problem pb, pp;
    double *mem, *l, *T0, *Ta, *Pa, *Tb, *Pb, *Tv, *Pv, ca = HUGE_VAL, cb = HUGE_VAL;
    size_t j, nz;
    int k;
    po_status st;
    pb.x[0] = x1;
    pb.x[1] = x2;
    pb.x[2] = x3;
    pb.s[0] = s1;
    pb.s[1] = s2;
    pb.s[2] = s3;
    st = check_segments(npts, pb.x, nseg, pb.s, T);
    if (st != PO_OK)
        return st;
    if (!POI_HAVE_MALLOC)
        return PO_EUNSUPPORTED;
    pb.n = npts;
    pb.m = nseg;
    pb.wl = 1.0;
    for (k = 0; k < 3; k++)
        if (poi_cond2_segments(npts, pb.x[k], nseg, pb.s[k], &pb.c[k]) != PO_OK)
            return PO_EDEGENERATE;
    /* the state (points, lines) twice, the homogeneous lines l_k = a_k × b_k of the start
     * (‖(l1, l2)‖ the segment's length, as po_trifocal_linear weighs them), and the tensors
     * and cameras of the two starts and of a variance component step (off the stack,
     * which po_trifocal_algebraic needs) */
    nz = 3 * npts + NL * nseg;
    if (npts > ((size_t)-1) / (64 * sizeof(double)) ||
        nseg > ((size_t)-1) / (64 * sizeof(double)))
        return PO_ENOMEM;
    mem = (double *)poi_malloc((2 * nz + 9 * nseg + 4 * 27 + 3 * NC) * sizeof(double));
    if (!mem)
        return PO_ENOMEM;
    l = mem + 2 * nz;
    T0 = l + 9 * nseg;
    Ta = T0 + 27;
    Pa = Ta + 27;
    Tb = Pa + NC;
    Pb = Tb + 27;
    Tv = Pb + NC;
    Pv = Tv + 27;
    for (k = 0; k < 3; k++)
        for (j = 0; j < nseg; j++) {
            const double *sg = pb.s[k] + 4 * j;
            const double a[3] = {sg[0], sg[1], 1.0}, b[3] = {sg[2], sg[3], 1.0};
            poi_cross3(a, b, l + 3 * (nseg * (size_t)k + j));
        }
    st = po_trifocal_algebraic(npts, x1, x2, x3, nseg, nseg ? l : NULL,
                               nseg ? l + 3 * nseg : NULL, nseg ? l + 6 * nseg : NULL, T0);
    if (st == PO_OK)
        st = optimal_from(&pb, T0, mem, Ta, Pa, Pa + 12, &ca, NULL);
    /*
     * A second start where the points allow one (npts ≥ 7): the ML tensor of the points
     * alone (exactly po_trifocal_optimal), then the bundle with the segments from it; the
     * lower of the two minima is kept. The cost has local minima a single start does not
     * escape: Corridor, ten points + 69 segments, the algebraic start of one choice of ten
     * ends at 3.42 px² (point transfer 0.92 px), the points' ML at 2.35 (0.35 px), the
     * minimum of a bundle started from the given cameras; in other choices the algebraic
     * start is the better one.
     */
    if (npts >= 7 && nseg > 0) {
        pp = pb;
        pp.m = 0;
        for (k = 0; k < 3; k++)
            if (poi_cond2_points(npts, pp.x[k], 0, &pp.c[k]) != PO_OK)
                break;
        if (k == 3 && po_trifocal_algebraic(npts, x1, x2, x3, 0, NULL, NULL, NULL, Tb) == PO_OK &&
            optimal_from(&pp, Tb, mem, Tb, NULL, NULL, &cb, NULL) == PO_OK &&
            optimal_from(&pb, Tb, mem, Tb, Pb, Pb + 12, &cb, NULL) == PO_OK && !(cb >= ca)) {
            double dot = 0.0;
            for (k = 0; k < 27; k++)
                dot += Tb[k] * T0[k];
            if (st == PO_OK && dot < 0.0) /* the sign of the algebraic tensor, as documented */
                for (k = 0; k < 27; k++) {
                    Tb[k] = -Tb[k];
                    if (k < 12)
                        Pb[12 + k] = -Pb[12 + k];
                }
            Ta = Tb;
            Pa = Pb;
            ca = cb;
            st = PO_OK;
        }
    }
    /* camera 2 or 3 rotated about camera 1's centre, as po_trifocal_optimal tells it from
     * the points (σ̂² = cost / (3 npts + 2 nseg − 18): 6 (npts + nseg) observations,
     * 3 npts + 4 nseg + 18 unknowns); without 8 points the segments alone do not show it */
    if (st == PO_OK && npts >= 8 && 3 * npts + 2 * nseg > 18) {
        double sigma = sqrt(ca / (3.0 * (double)npts + 2.0 * (double)nseg - 18.0));
        if (homography_rms(npts, x1, x2) <= 1.5 * sigma ||
            homography_rms(npts, x1, x3) <= 1.5 * sigma)
            st = PO_EDEGENERATE;
    }
    /*
     * Variance components (Förstner 1979; Koch 1999, §3.6): the variance factor of each
     * group, σ̂g² = Ωg / rg, its squared residuals over its share of the redundancy, and
     * the segments reweighted by σ̂p² / σ̂s² until the weight settles. The redundancy of a
     * group: its observations less its own unknowns (points 6 − 3, segments 6 − 4 each),
     * less its share of the 18 camera unknowns in proportion (Förstner's approximation of
     * the redundancy numbers, exact when the groups determine the cameras equally well).
     * Each step re-minimises from the current tensor (its cameras, points and lines anew).
     * After the test of a rotation-only camera above, which takes the one-σ minimum.
     */
    if (st == PO_OK && factors && npts > 0 && nseg > 0) {
        double raw_p = 3.0 * (double)npts, raw_s = 2.0 * (double)nseg, keep, rp, rs;
        double sp2 = 1.0, ss2 = 1.0, cv, cl;
        int it;
        keep = 1.0 - 18.0 / (raw_p + raw_s);
        rp = raw_p * keep;
        rs = raw_s * keep;
        for (it = 0; it < VCE_ITER && keep > 0.0; it++) {
            double w, wold = pb.wl * pb.wl;
            if (optimal_from(&pb, Ta, mem, Tv, Pv, Pv + 12, &cv, &cl) != PO_OK)
                break;
            memcpy(Ta, Tv, 27 * sizeof(double));
            memcpy(Pa, Pv, NC * sizeof(double));
            ca = cv;
            sp2 = fmax(cv - wold * cl, 0.0) / rp;
            ss2 = cl / rs;
            if (!(ss2 > 0.0) || !(sp2 > 0.0))
                break;
            w = fmin(fmax(sp2 / ss2, 1.0 / VCE_MAX), VCE_MAX);
            pb.wl = sqrt(w);
            if (fabs(w - wold) <= VCE_TOL * wold)
                break;
        }
        factors[0] = sp2;
        factors[1] = ss2;
    } else if (st == PO_OK && factors) {
        double r = 3.0 * (double)npts + 2.0 * (double)nseg - 18.0;
        factors[0] = factors[1] = r > 0.0 ? ca / r : 0.0;
    }
    if (st == PO_OK) {
        memcpy(T, Ta, 27 * sizeof(double));
        if (P2)
            memcpy(P2, Pa, 12 * sizeof(double));
        if (P3)
            memcpy(P3, Pa + 12, 12 * sizeof(double));
        if (rms)
            *rms = sqrt(ca / (6.0 * (double)(npts + nseg)));
    }
    poi_free(mem);
    return st;
}

po_status po_trifocal_optimal_segments(size_t npts, const double *x1, const double *x2,
                                       const double *x3, size_t nseg, const double *s1,
                                       const double *s2, const double *s3, double T[27],
                                       double P2[12], double P3[12], double *rms)
{
    return optimal_segments(npts, x1, x2, x3, nseg, s1, s2, s3, T, P2, P3, rms, NULL);
}

po_status po_trifocal_optimal_segments_vce(size_t npts, const double *x1, const double *x2,
                                           const double *x3, size_t nseg, const double *s1,
                                           const double *s2, const double *s3, double T[27],
                                           double P2[12], double P3[12], double *rms,
                                           double factors[2])
{
    double f[2];
    po_status st;
    if (!factors)
        return PO_EINVAL;
    st = optimal_segments(npts, x1, x2, x3, nseg, s1, s2, s3, T, P2, P3, rms, f);
    if (st == PO_OK)
        memcpy(factors, f, sizeof f);
    return st;
}

/*
 * For the covariance of po_trifocal_optimal_segments (trifocal_covariance.c): the lines'
 * part of the normal equations of its bundle at the cameras P = (P2, P3) in pixels
 * (P1 = [I | 0]), each line at its ML position given the cameras (as at the joint
 * minimum): the line of the back-projected planes of its three image lines (the two
 * smallest eigenvectors of Σ πk πkᵀ), then Gauss–Newton in the 4-parameter chart of
 * line_complement. S (24×24, both triangles) += Σ (Jcᵀ Jc − W V⁻¹ Wᵀ), omega += Σ r², the
 * residuals the end-point distances in units of sigma_s. 0 if a line is not determined
 * (through a camera centre, or its block singular).
 */
int poi_segments_normals(size_t m, const double *const s[3], double sigma_s,
                         const double P2[12], const double P3[12], double *S, double *omega)
{
    ml_problem pb;
    double P[NC];
    size_t j;
    int k, a, b, e, it;
    memset(&pb, 0, sizeof pb);
    pb.m = m;
    for (k = 0; k < 3; k++) {
        pb.s[k] = s[k];
        pb.c[k].s = 1.0; /* pixels: no conditioning */
    }
    pb.wl = 1.0 / sigma_s;
    memcpy(P, P2, 12 * sizeof(double));
    memcpy(P + 12, P3, 12 * sizeof(double));
    for (j = 0; j < m; j++) {
        double M[16] = {0}, w[4], Z[16], L[NL], Y[NC * 4];
        ml_llin Q;
        ml_lblock B;
        for (k = 0; k < 3; k++) { /* π_k = P_kᵀ l_k, l_k = a × b with ‖(l1, l2)‖ = 1 */
            const double *Pk = k ? P + 12 * (k - 1) : I34, *sg = s[k] + 4 * j;
            const double pa[3] = {sg[0], sg[1], 1.0}, pq[3] = {sg[2], sg[3], 1.0};
            double l[3], pl[4], h;
            poi_cross3(pa, pq, l);
            h = hypot(l[0], l[1]);
            if (!(h > 0.0))
                return 0;
            for (b = 0; b < 4; b++)
                pl[b] = (Pk[b] * l[0] + Pk[4 + b] * l[1] + Pk[8 + b] * l[2]) / h;
            for (a = 0; a < 4; a++)
                for (b = 0; b < 4; b++)
                    M[4 * a + b] += pl[a] * pl[b];
        }
        if (poi_eig_sym(4, M, w, Z) != PO_OK)
            return 0;
        memcpy(L, Z, sizeof L);
        if (!line_orthonormalise(L))
            return 0;
        for (it = 0; it < 50; it++) {
            double d[4], step;
            if (!line_linearise(&pb, P, L, j, &Q) || !line_block(&Q, 0.0, &B))
                return 0;
            for (a = 0; a < 4; a++)
                d[a] = -poi_dot4(B.Vi + 4 * a, B.g);
            for (b = 0; b < 4; b++) {
                L[b] += d[0] * Q.E[0][b] + d[1] * Q.E[1][b];
                L[4 + b] += d[2] * Q.E[0][b] + d[3] * Q.E[1][b];
            }
            if (!line_orthonormalise(L))
                return 0;
            step = fabs(d[0]) + fabs(d[1]) + fabs(d[2]) + fabs(d[3]);
            if (step < 1e-15)
                break;
        }
        /* the block at the minimum */
        if (!line_linearise(&pb, P, L, j, &Q) || !line_block(&Q, 0.0, &B))
            return 0;
        for (k = 0; k < 3; k++)
            for (e = 0; e < 2; e++)
                *omega += poi_sq(Q.r[k][e]);
        for (k = 0; k < 2; k++)
            for (e = 0; e < 2; e++) {
                const double *J = Q.Jc[k][e];
                double *Sk = S + (NC + 1) * 12 * k;
                for (a = 0; a < 12; a++)
                    for (b = 0; b < 12; b++)
                        Sk[NC * a + b] += J[a] * J[b];
            }
        poi_matmul(NC, 4, 4, B.W, B.Vi, Y);
        for (a = 0; a < NC; a++)
            for (b = 0; b < NC; b++)
                S[NC * a + b] -= poi_dot4(Y + 4 * a, B.W + 4 * b);
    }
    return 1;
}
