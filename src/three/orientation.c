/*
 * Three images, DE §5.2.3: the relative orientation of the triplet with known calibrations
 * from the tensor (R2, R3, the bases, by the nearest rotations and cheirality).
 */
#include <float.h>
#include <math.h>
#include <string.h>

#include "internal.h"
#include "linalg.h"
#include "three_internal.h"
#include "porient/three_images.h"
#include "porient/geometry.h"

#define LA_N 3
#include "small_tmpl.h"

/* ---- relative orientation of the triplet with known calibrations ---- */

/* out_abc = Σ_ijk A_ia B_bj C_ck T_ijk */
void poi_tensor_transform(const double T[27], const double A[9], const double B[9],
                             const double C[9], double out[27])
{
    double U[27];
    int i, j, k, a, b, c;
    for (i = 0; i < 3; i++) /* U_i = B T_i Cᵀ */
        for (b = 0; b < 3; b++)
            for (c = 0; c < 3; c++) {
                double v = 0.0;
                for (j = 0; j < 3; j++)
                    for (k = 0; k < 3; k++)
                        v += B[3 * b + j] * T[9 * i + 3 * j + k] * C[3 * c + k];
                U[9 * i + 3 * b + c] = v;
            }
    for (a = 0; a < 3; a++)
        for (b = 0; b < 9; b++)
            out[9 * a + b] = A[a] * U[b] + A[3 + a] * U[9 + b] + A[6 + a] * U[18 + b];
}

/* the proper rotation nearest to ±M and the signed scale: M ≈ mu R */
static po_status nearest_rotation(const double M[9], double R[9], double *mu)
{
    double s[3], U[9], Vt[9], A[9], sg = poi_det3(M) < 0.0 ? -1.0 : 1.0;
    po_status st;
    memcpy(A, M, sizeof A);
    st = poi_svd_inplace(3, 3, A, s, U, Vt); /* not poi_svd: no 27×27 copy on the stack */
    if (st != PO_OK)
        return st;
    poi_matmul(3, 3, 3, U, Vt, R);
    if (poi_det3(R) < 0.0) { /* then det M < 0: −M is the scaled rotation */
        int i;
        for (i = 0; i < 9; i++)
            R[i] = -R[i];
    }
    *mu = sg * (s[0] + s[1] + s[2]) / 3.0;
    return PO_OK;
}

/* least squares Q + e vᵀ = mu R for (v, mu); returns the relative residual */
static double fit_upgrade(const double Q[9], const double e[3], const double R[9], double v[3],
                          double *mu)
{
    double A[36], b[9], N[16], r[4], res = 0.0;
    int j, k, a, c;
    for (j = 0; j < 3; j++)
        for (k = 0; k < 3; k++) {
            double *row = A + 4 * (3 * j + k);
            row[0] = row[1] = row[2] = 0.0;
            row[k] = e[j];
            row[3] = -R[3 * j + k];
            b[3 * j + k] = -Q[3 * j + k];
        }
    for (a = 0; a < 4; a++) {
        r[a] = 0.0;
        for (c = 0; c < 4; c++) {
            N[4 * a + c] = 0.0;
            for (j = 0; j < 9; j++)
                N[4 * a + c] += A[4 * j + a] * A[4 * j + c];
        }
        for (j = 0; j < 9; j++)
            r[a] += A[4 * j + a] * b[j];
    }
    if (poi_solve(4, N, r) != PO_OK)
        return HUGE_VAL;
    for (j = 0; j < 9; j++) {
        double d = A[4 * j] * r[0] + A[4 * j + 1] * r[1] + A[4 * j + 2] * r[2] +
                   A[4 * j + 3] * r[3] - b[j];
        res += d * d;
    }
    v[0] = r[0]; v[1] = r[1]; v[2] = r[2];
    *mu = r[3];
    return sqrt(res) / poi_norm(Q, 9);
}

/* how many of the n point pairs triangulate in front of both cameras [I|0], [R|t]
 * (normalised coordinates): *front with the base t, *back with −t (all depths flip) */
static void cheirality(size_t n, const double *x1, const double *x2, const double K1i[9],
                       const double K2i[9], const double R[9], const double t[3],
                       size_t *nfront, size_t *nback)
{
    size_t i, front = 0, back = 0;
    for (i = 0; i < n; i++) {
        double a[3], b[3], u[3], Ru[3], N11, N12, N22, r1, r2, d, l1, l2;
        int k;
        for (k = 0; k < 3; k++) {
            a[k] = x1[3 * i + k] / x1[3 * i + 2];
            b[k] = x2[3 * i + k] / x2[3 * i + 2];
        }
        for (k = 0; k < 3; k++) {
            u[k] = poi_dot3(K1i + 3 * k, a);
            Ru[k] = poi_dot3(K2i + 3 * k, b); /* n2, stored temporarily */
        }
        memcpy(b, Ru, sizeof b);
        for (k = 0; k < 3; k++)
            Ru[k] = poi_dot3(R + 3 * k, u);
        /* l1 R n1 − l2 n2 = −t in least squares */
        N11 = poi_dot3(Ru, Ru); N12 = -poi_dot3(Ru, b); N22 = poi_dot3(b, b);
        r1 = -poi_dot3(Ru, t); r2 = poi_dot3(b, t);
        d = N11 * N22 - N12 * N12;
        if (!(fabs(d) > 1e-14 * N11 * N22))
            continue; /* on the base line: no depth */
        l1 = (N22 * r1 - N12 * r2) / d;
        l2 = (N11 * r2 - N12 * r1) / d;
        if (l1 * u[2] > 0.0 && l2 * b[2] > 0.0)
            front++;
        else if (l1 * u[2] < 0.0 && l2 * b[2] < 0.0)
            back++;
    }
    *nfront = front;
    *nback = back;
}

po_status po_trifocal_orientation(const double T[27], const double K1[9], const double K2[9],
                                  const double K3[9], size_t n, const double *x1,
                                  const double *x2, double R2[9], double X02[3], double R3[9],
                                  double X03[3])
{
    /* the temporaries in blocks, whose stack slots the compiler can share (the
     * stack bound of embedded builds) */
    double K1i[9], K2i[9], Tn[27], e2[3], e3[3], Q2[9], Q3[9], Rc[2][9];
    double v[3] = {0, 0, 0}, vb[3], mu2 = 1.0, mub, mu3, Ra[9], Rb[9], t2[3], t3[3];
    size_t best;
    int i, j, c, sign = 0, fitted = 0;
    po_status st;
    if (!T || !K1 || !K2 || !K3 || !R2 || !X02 || !R3 || !X03 || (n > 0 && (!x1 || !x2)) ||
        !poi_count_ok(n))
        return PO_EINVAL;
    if (n == 0)
        return PO_ETOOFEW;
    if (!poi_finite(T, 27) || !poi_finite(K1, 9) || !poi_finite(K2, 9) ||
        !poi_finite(K3, 9) || !poi_finite(x1, 3 * n) || !poi_finite(x2, 3 * n))
        return PO_ENONFINITE;
    if (!poi_inv3(K1, K1i, 1e-14) || !poi_inv3(K2, K2i, 1e-14))
        return PO_EDEGENERATE;
    { /* the tensor of the normalised coordinates n_k = K_k⁻¹ x_k */
        double K3i[9];
        if (!poi_inv3(K3, K3i, 1e-14))
            return PO_EDEGENERATE;
        poi_tensor_transform(T, K1, K2i, K3i, Tn);
    }
    if (!poi_finite(Tn, 27)) /* overflow: NaN would reach the SVD (LAPACK loops on it) */
        return PO_ENONFINITE;
    if (!(poi_norm(Tn, 27) > 0.0))
        return PO_EDEGENERATE;
    poi_scale_unit(Tn, 27);
    if ((st = poi_tensor_epipoles(Tn, e2, e3)) != PO_OK)
        return st;
    /* projective cameras [I|0], [Q2 | e2], [Q3 | e3] (H&Z 15.1.4); the metric ones are
     * [Q2 + e2 vᵀ | k e2] = [mu2 R2 | t2-part] for one v and k (P1 = [I|0] fixed) */
    poi_tensor_columns(Tn, e3, 0, Q2);
    {
        double Y[9];
        poi_tensor_columns(Tn, e2, 1, Y);
        for (i = 0; i < 3; i++)
            for (j = 0; j < 3; j++)
                Q3[3 * i + j] = e3[i] * (e3[0] * Y[j] + e3[1] * Y[3 + j] + e3[2] * Y[6 + j]) -
                                Y[3 * i + j];
    }
    { /* the two rotations of E = [e2]× Q2 (x2ᵀ E x1 = 0): U W Vᵀ and U Wᵀ Vᵀ */
        const double W[9] = {0, -1, 0, 1, 0, 0, 0, 0, 1};
        double S[9], E[9], s[3], U[9], Vt[9], UW[9], Y[9];
        po_skew(e2, S);
        poi_matmul(3, 3, 3, S, Q2, E);
        if ((st = poi_svd_inplace(3, 3, E, s, U, Vt)) != PO_OK) /* E not needed any more */
            return st;
        if (!(s[1] > 1e-8 * s[0]))
            return PO_EDEGENERATE;
        for (c = 0; c < 2; c++) {
            if (c == 1)
                for (i = 0; i < 3; i++) /* Wᵀ */
                    for (j = 0; j < 3; j++)
                        UW[3 * i + j] = W[3 * j + i];
            else
                memcpy(UW, W, sizeof W);
            poi_matmul(3, 3, 3, U, UW, Y);
            poi_matmul(3, 3, 3, Y, Vt, Rc[c]);
            if (poi_det3(Rc[c]) < 0.0)
                for (i = 0; i < 9; i++)
                    Rc[c][i] = -Rc[c][i];
        }
    }
    /* of the four solutions (two rotations, two signs of the base) the one with the points
     * in front of cameras 1 and 2, as for an image pair; Q2 + e2 vᵀ = mu2 R2 fits both
     * rotations (the twisted pair differs by −R + e2 wᵀ), so the tensor cannot choose */
    best = 0;
    for (c = 0; c < 2; c++) {
        size_t nf, nb;
        double res = fit_upgrade(Q2, e2, Rc[c], vb, &mub);
        if (!(res < 0.3) || !(fabs(mub) > 0.0))
            continue;
        fitted = 1;
        for (i = 0; i < 3; i++)
            t2[i] = e2[i] * fabs(mub) / mub;
        cheirality(n, x1, x2, K1i, K2i, Rc[c], t2, &nf, &nb);
        if (nf > best || nb > best) {
            best = nf > nb ? nf : nb;
            sign = nf > nb ? 1 : -1;
            memcpy(Ra, Rc[c], sizeof Ra);
            memcpy(v, vb, sizeof v);
            mu2 = mub;
        }
    }
    if (2 * best <= n)
        return fitted ? PO_ECHEIRALITY : PO_EDEGENERATE;
    for (i = 0; i < 3; i++) /* Q3 + e3 vᵀ = mu3 R3 */
        for (j = 0; j < 3; j++)
            Q3[3 * i + j] += e3[i] * v[j];
    if ((st = nearest_rotation(Q3, Rb, &mu3)) != PO_OK)
        return st;
    if (!(fabs(mu3) > 0.0))
        return PO_EDEGENERATE;
    /* k = |mu2|·sign: ‖t2‖ = 1, t3 on the same scale */
    for (i = 0; i < 3; i++) {
        t2[i] = sign * e2[i] * fabs(mu2) / mu2;
        t3[i] = sign * e3[i] * fabs(mu2) / mu3;
    }
    /* X0 = −Rᵀ t */
    for (i = 0; i < 3; i++) {
        X02[i] = -(Ra[i] * t2[0] + Ra[3 + i] * t2[1] + Ra[6 + i] * t2[2]);
        X03[i] = -(Rb[i] * t3[0] + Rb[3 + i] * t3[1] + Rb[6 + i] * t3[2]);
    }
    memcpy(R2, Ra, sizeof Ra);
    memcpy(R3, Rb, sizeof Rb);
    return PO_OK;
}
