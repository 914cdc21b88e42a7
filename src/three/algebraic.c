/*
 * Three images, EN §6.2 / DE §5.2.2: the consistent trifocal tensor by Hartley's algebraic
 * minimisation over the epipoles e2, e3 (the tensor linear in them), from the linear estimate.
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

#define LA_N 3
#include "small_tmpl.h"

/* ---- consistent tensor: Hartley's algebraic minimisation ---- */

/*
 * For fixed unit epipoles e2, e3: the tensor T_i = a_i e3ᵀ − e2 b_iᵀ (a, b the 18 camera
 * entries) minimising ‖R t‖ subject to ‖t‖ = 1 (H&Z Alg. 16.2, steps (ii)–(iii)). The
 * tensors of that form span, per T_i, the 5 orthonormal matrices e2 e3ᵀ, f1 e3ᵀ, f2 e3ᵀ,
 * e2 g1ᵀ, e2 g2ᵀ (f, g completing e2, e3 to orthonormal bases; a_i + λ e2, b_i + λ e3 give
 * the same T_i): the orthonormal basis U' (27×15) of H&Z's range of E, built directly
 * (block diagonal: the blocks B are all of it that is stored); then t = U' y with y the
 * unit null vector of R U'. t's sign follows ref (may be NULL). wk: R, and the scratch
 * for R U'.
 */
static po_status algebraic_fixed_epipoles(tri_work *wk, const double e2[3],
                                          const double e3[3], const double *ref, double t[27])
{
    const double *R = wk->R;
    double *RU = wk->u.alg.RU, *Vt = wk->u.alg.Vt, sv[15], u[3][3], v[3][3], B[5][9];
    const double *y = Vt + 14 * 15;
    int i, j, k, m;
    po_status st;
    memcpy(u[0], e2, sizeof u[0]);
    memcpy(v[0], e3, sizeof v[0]);
    poi_complement3(e2, u[1], u[2]);
    poi_complement3(e3, v[1], v[2]);
    for (j = 0; j < 3; j++)
        for (k = 0; k < 3; k++) {
            B[0][3 * j + k] = u[0][j] * v[0][k];
            B[1][3 * j + k] = u[1][j] * v[0][k];
            B[2][3 * j + k] = u[2][j] * v[0][k];
            B[3][3 * j + k] = u[0][j] * v[1][k];
            B[4][3 * j + k] = u[0][j] * v[2][k];
        }
    /* min ‖R U' y‖ subject to ‖y‖ = 1 (then ‖t‖ = ‖U' y‖ = 1); U' is block diagonal, R
     * packed upper triangular: row k of R from column k on */
    for (k = 0; k < N27; k++)
        for (i = 0; i < 3; i++)
            for (m = 0; m < 5; m++) {
                const double *Rk = R + packed_row(k) - k + 9 * i; /* Rk[j], 9i + j ≥ k */
                double w = 0.0;
                for (j = k > 9 * i ? k - 9 * i : 0; j < 9; j++)
                    w += Rk[j] * B[m][j];
                RU[k * 15 + 5 * i + m] = w;
            }
    if ((st = poi_svd_inplace(N27, 15, RU, sv, NULL, Vt)) != PO_OK) /* RU no longer needed */
        return st;
    if (!(sv[13] > 1e-9 * sv[0]))
        return PO_EDEGENERATE;
    for (i = 0; i < 3; i++) /* t = U' y, block by block */
        for (j = 0; j < 9; j++) {
            double w = 0;
            for (m = 0; m < 5; m++)
                w += B[m][j] * y[5 * i + m];
            t[9 * i + j] = w;
        }
    if (ref && poi_dot27(t, ref) < 0.0)
        for (m = 0; m < N27; m++)
            t[m] = -t[m];
    return PO_OK;
}

/* the residual vector R t of the best tensor for the epipoles (e2, e3) = e[0..5] */
static po_status epipole_residual(tri_work *w, const double e[6], const double *ref,
                                  double t[27], double res[27])
{
    double a[3], b[3];
    int i;
    po_status st;
    for (i = 0; i < 3; i++) {
        a[i] = e[i];
        b[i] = e[3 + i];
    }
    if (!(poi_norm(a, 3) > 0.0) || !(poi_norm(b, 3) > 0.0))
        return PO_EDEGENERATE;
    poi_scale_unit(a, 3);
    poi_scale_unit(b, 3);
    if ((st = algebraic_fixed_epipoles(w, a, b, ref, t)) != PO_OK)
        return st;
    packed_mul(w->R, t, res);
    return PO_OK;
}

/* the Gauss–Newton normal equations N = JᵀJ, g = −Jᵀr of the 27 residuals r with the
 * 27×np Jacobian J (row-major) */
void poi_trifocal_normal_equations(const double *J, const double r[27], int np, double *N,
                             double *g)
{
    int i, j, k;
    for (i = 0; i < np; i++) {
        g[i] = 0.0;
        for (k = 0; k < N27; k++)
            g[i] -= J[k * np + i] * r[k];
        for (j = 0; j < np; j++) {
            double v = 0.0;
            for (k = 0; k < N27; k++)
                v += J[k * np + i] * J[k * np + j];
            N[np * i + j] = v;
        }
    }
}

/* the damping of the algebraic minimisation: λ from 1e-3 (the start is the linear
 * tensor's epipoles, close), ×10 per rejected step up to 1e8, ÷10 while above 1e-6; a step
 * must lower the error; 30 linearisations (each costs 7 SVDs of 27×15), a relative
 * decrease ≤ 1e-12 is the minimum. D = diag(N), 1 where a column of J is 0. A singular
 * damped system: more damping. */
static const poi_lm_policy EPI_LM = {
    .lambda0 = 1e-3, .up = 10.0, .down = 10.0, .cap = 1e8, .floor = 1e-6, .max_iter = 30,
    .rel_tol = POI_LM_REL_TOL, .damp_zero = 1.0, .singular = PO_OK};

/*
 * The algebraic minimisation on the conditioned problem (H&Z Alg. 16.2 with its final
 * iteration): Tc (linear) and the factor R in, the consistent conditioned tensor t out.
 * Starting from the epipoles of Tc, Levenberg–Marquardt over the 6 entries of e2, e3
 * (each normalised to unit length inside the residual, so the scale directions are left
 * to the damping; numerical Jacobian) minimises ‖R t(e2, e3)‖, t(e2, e3) from
 * algebraic_fixed_epipoles. Never worse than the first pass: steps are taken only when
 * they lower the error. R is w->R; the rest of w is scratch.
 */
po_status poi_trifocal_algebraic_conditioned(tri_work *w, const double Tc[27], double t[27])
{
    double e[6], res[27], tt[27], en[6], rn[27];
    /* R packed: after it the Jacobian and the driver's work, off the stack (the chain of
     * po_trifocal_euclidean is within 1 KiB of tools/stack-usage.sh's 16 KiB) */
    double *J = w->R + NPACK, *work = J + N27 * 6;
    poi_lm lm;
    int i, j, rq;
    po_status st;
    if ((st = poi_tensor_epipoles(Tc, e, e + 3)) != PO_OK)
        return st;
    if ((st = epipole_residual(w, e, Tc, t, res)) != PO_OK)
        return st;
    poi_lm_start(&lm, &EPI_LM, 6, work, poi_dot27(res, res));
    while ((rq = poi_lm_next(&lm)) != POI_LM_DONE) {
        if (rq == POI_LM_LINEARIZE) {
            const double h = 1e-7;
            for (j = 0; j < 6; j++) {
                double ej[6], rj[27];
                memcpy(ej, e, sizeof ej);
                ej[j] += h;
                if ((st = epipole_residual(w, ej, t, tt, rj)) != PO_OK)
                    return st;
                for (i = 0; i < N27; i++)
                    J[i * 6 + j] = (rj[i] - res[i]) / h;
            }
            poi_trifocal_normal_equations(J, res, 6, lm.N, lm.g);
        } else if (rq == POI_LM_TRIAL) {
            for (i = 0; i < 6; i++)
                en[i] = e[i] + lm.delta[i];
            if (epipole_residual(w, en, t, tt, rn) == PO_OK)
                lm.trial = poi_dot27(rn, rn);
        } else {
            memcpy(e, en, sizeof e);
            poi_scale_unit(e, 3);
            poi_scale_unit(e + 3, 3);
            memcpy(t, tt, sizeof tt);
            memcpy(res, rn, sizeof res);
        }
    }
    return PO_OK;
}

po_status po_trifocal_algebraic(size_t npts, const double *x1, const double *x2,
                                const double *x3, size_t nlines, const double *l1,
                                const double *l2, const double *l3, double T[27])
{
    tri_input in;
    tri_work w;
    double Tc[27], t[27];
    po_status st = poi_trifocal_check_input(npts, x1, x2, x3, nlines, l1, l2, l3, T);
    if (st != PO_OK)
        return st;
    poi_trifocal_set_input(&in, npts, x1, x2, x3, nlines, l1, l2, l3);
    if ((st = poi_trifocal_linear_conditioned(&in, 1, &w, Tc)) != PO_OK)
        return st;
    pack_upper(w.R);
    if ((st = poi_trifocal_algebraic_conditioned(&w, Tc, t)) != PO_OK)
        return st;
    poi_uncondition_T(in.c, t, T);
    poi_scale_unit(T, 27);
    return PO_OK;
}
