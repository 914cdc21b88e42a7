/*
 * The calibrated homography (homography.h): the resection of a camera from a plane
 * (po_homography_to_pose) and the decomposition of H into its motions and plane normals
 * (po_homography_decompose).
 */
#include <string.h>

#include "internal.h"
#include "linalg.h"
#include "porient/homography.h"

/* K singular: |det K| ≤ 1e-12 ‖K‖³ (poi_inv3) */
#define K_RTOL POI_TOL_SINGULAR
/* H̄ singular: σ3 ≤ 1e-10 σ1 (a plane through a projection centre) */
#define H_RANK_TOL 1e-10
/* σ1 − σ3 ≤ ROT_TOL (σ2 = 1): a rotation; σ1 − 1 or 1 − σ3 ≤ ROT_TOL: two solutions */
#define ROT_TOL 1e-9
/* normals that agree to SORT_TIE in a coordinate are ordered by the next */
#define SORT_TIE 1e-12

/* column j of the row-major 3×3 M */
static void column(const double M[9], int j, double c[3])
{
    c[0] = M[j];
    c[1] = M[3 + j];
    c[2] = M[6 + j];
}

/* the rotation nearest to M (Frobenius): U Vᵀ of M's SVD, det +1 (the last singular pair
 * flipped if det U Vᵀ = −1) */
static po_status nearest_rotation(const double M[9], double R[9])
{
    double s[3], U[9], Vt[9], Q[9];
    int k;
    po_status st = poi_svd(3, 3, M, s, U, Vt);
    if (st != PO_OK)
        return st;
    poi_matmul(3, 3, 3, U, Vt, Q);
    if (poi_det3(Q) < 0.0) {
        for (k = 0; k < 3; k++)
            U[3 * k + 2] = -U[3 * k + 2];
        poi_matmul(3, 3, 3, U, Vt, Q);
    }
    memcpy(R, Q, sizeof Q);
    return PO_OK;
}

po_status po_homography_to_pose(const double H[9], const double K[9], double R[9],
                                double X0[3])
{
    double Ki[9], A[9], a1[3], a2[3], t[3], M[9], Rn[9], r3[3], n1, n2, lam;
    int k;
    po_status st;
    if (!H || !K || !R || !X0)
        return PO_EINVAL;
    if (!poi_finite(H, 9) || !poi_finite(K, 9))
        return PO_ENONFINITE;
    if (!poi_inv3(K, Ki, K_RTOL))
        return PO_EDEGENERATE;
    poi_matmul(3, 3, 3, Ki, H, A); /* A ≅ [r1 r2 t] */
    column(A, 0, a1);
    column(A, 1, a2);
    column(A, 2, t);
    n1 = poi_norm(a1, 3);
    n2 = poi_norm(a2, 3);
    /* r1, r2 are unit: the scale from both (their mean norm), zero for a plane seen edge-on
     * or a rank-deficient H */
    if (!(n1 > 1e-10 * poi_norm(A, 9)) || !(n2 > 1e-10 * poi_norm(A, 9)))
        return PO_EDEGENERATE;
    lam = 2.0 / (n1 + n2);
    /* the sign: the object origin in front, t3 > 0 */
    if (!(fabs(t[2]) > POI_TOL_INFINITY * poi_norm(t, 3))) /* the origin's image at infinity */
        return PO_EDEGENERATE;
    if (t[2] < 0.0)
        lam = -lam;
    for (k = 0; k < 3; k++) {
        a1[k] *= lam;
        a2[k] *= lam;
        t[k] *= lam;
    }
    poi_cross3(a1, a2, r3);
    for (k = 0; k < 3; k++) {
        M[3 * k] = a1[k];
        M[3 * k + 1] = a2[k];
        M[3 * k + 2] = r3[k];
    }
    if ((st = nearest_rotation(M, Rn)) != PO_OK)
        return st;
    /* X0 = −Rᵀ t (P = K R [I | −X0], t = −R X0) */
    poi_matTvec3(Rn, t, r3);
    for (k = 0; k < 3; k++)
        X0[k] = -r3[k];
    memcpy(R, Rn, sizeof Rn);
    return PO_OK;
}

/* one motion of the decomposition, in the library's form (homography.h) */
typedef struct motion {
    double R[9], T[3], N[3];
} motion;

/* (R, T/d, n) from OpenCV's / Ma et al.'s (R, t/d, n): T = −Rᵀ t */
static void motion_from(const double R[9], const double t[3], const double N[3], double sgn,
                        motion *m)
{
    double Tt[3];
    int k;
    memcpy(m->R, R, sizeof m->R);
    poi_matTvec3(R, t, Tt);
    for (k = 0; k < 3; k++) {
        m->T[k] = -sgn * Tt[k];
        m->N[k] = sgn * N[k];
    }
}

/*
 * The pair of solutions of one u (Ma et al. 2004, §5.3.3): U = [v2, u, v2 × u],
 * W = [H̄ v2, H̄ u, H̄ v2 × H̄ u], R = W Uᵀ, n = v2 × u, t/d = (H̄ − R) n, and (R, −t/d, −n).
 * ‖H̄ u‖ = 1 by the choice of u, so W is a rotation as U is.
 */
static void motion_pair(const double Hb[9], const double v2[3], const double u[3],
                        motion *m)
{
    double n[3], Hv[3], Hu[3], w3[3], U[9], W[9], R[9], D[9], t[3];
    int k;
    poi_cross3(v2, u, n);
    poi_matvec3(Hb, v2, Hv);
    poi_matvec3(Hb, u, Hu);
    poi_cross3(Hv, Hu, w3);
    for (k = 0; k < 3; k++) {
        U[3 * k] = v2[k];
        U[3 * k + 1] = u[k];
        U[3 * k + 2] = n[k];
        W[3 * k] = Hv[k];
        W[3 * k + 1] = Hu[k];
        W[3 * k + 2] = w3[k];
    }
    for (k = 0; k < 9; k++) { /* R = W Uᵀ */
        int i = k / 3, j = k % 3;
        R[k] = W[3 * i] * U[3 * j] + W[3 * i + 1] * U[3 * j + 1] + W[3 * i + 2] * U[3 * j + 2];
    }
    for (k = 0; k < 9; k++)
        D[k] = Hb[k] - R[k];
    poi_matvec3(D, n, t);
    motion_from(R, t, n, 1.0, m);
    motion_from(R, t, n, -1.0, m + 1);
}

/* 1 if every point m1 (reduced, third coordinate > 0) lies in front of both cameras:
 * on the plane X1 = m1 d / nᵀm1 with d > 0, so nᵀm1 > 0, and X2/d = R (X1/d − T/d) with
 * third coordinate > 0; for a rotation (n = 0), (R m1)_3 > 0 */
static int in_front(const motion *m, size_t n, const double *x1, const double K1i[9])
{
    size_t i;
    int k;
    for (i = 0; i < n; i++) {
        double p[3], q[3], X[3], c;
        poi_matvec3(K1i, x1 + 3 * i, p);
        if (p[2] < 0.0)
            for (k = 0; k < 3; k++)
                p[k] = -p[k];
        if (!(p[2] > 0.0))
            return 0; /* a point at infinity: no depth */
        if (m->N[0] == 0.0 && m->N[1] == 0.0 && m->N[2] == 0.0) {
            poi_matvec3(m->R, p, q);
        } else {
            c = poi_dot3(m->N, p);
            if (!(c > 0.0))
                return 0;
            for (k = 0; k < 3; k++)
                X[k] = p[k] / c - m->T[k];
            poi_matvec3(m->R, X, q);
        }
        if (!(q[2] > 0.0))
            return 0;
    }
    return 1;
}

/* a before b in the documented order: N3, then N1, then N2, descending */
static int before(const motion *a, const motion *b)
{
    static const int order[3] = {2, 0, 1};
    int k;
    for (k = 0; k < 3; k++) {
        double da = a->N[order[k]], db = b->N[order[k]];
        if (fabs(da - db) > SORT_TIE)
            return da > db;
    }
    return 0;
}

po_status po_homography_decompose(const double H[9], const double K1[9], const double K2[9],
                                  size_t n, const double *x1, double R[36], double T[12],
                                  double N[12], int *nsol)
{
    double K2i[9], K1i[9], A[9], Hb[9], s[3], U[9], Vt[9], v1[3], v2[3], v3[3];
    motion m[4], keep[4];
    int ns = 0, nk = 0, i, j, k;
    po_status st;
    if (!H || !K1 || !K2 || !R || !T || !N || !nsol || (n > 0 && x1 && !poi_count_ok(n)))
        return PO_EINVAL;
    if (!x1)
        n = 0;
    if (!poi_finite(H, 9) || !poi_finite(K1, 9) || !poi_finite(K2, 9) ||
        (n > 0 && !poi_finite(x1, 3 * n)))
        return PO_ENONFINITE;
    if (!poi_inv3(K2, K2i, K_RTOL) || !poi_inv3(K1, K1i, K_RTOL))
        return PO_EDEGENERATE;
    poi_matmul(3, 3, 3, H, K1, A);
    poi_matmul(3, 3, 3, K2i, A, Hb); /* H̄ = K2⁻¹ H K1 */
    if ((st = poi_svd(3, 3, Hb, s, U, Vt)) != PO_OK)
        return st;
    if (!(s[2] > H_RANK_TOL * s[0]))
        return PO_EDEGENERATE;
    {
        /* σ2 = 1 and det H̄ > 0 (the centres on one side of the plane) */
        double f = poi_det3(Hb) < 0.0 ? -1.0 / s[1] : 1.0 / s[1];
        for (k = 0; k < 9; k++)
            Hb[k] *= f;
        s[0] /= s[1];
        s[2] /= s[1];
        s[1] = 1.0;
    }
    for (k = 0; k < 3; k++) {
        v1[k] = Vt[k];
        v2[k] = Vt[3 + k];
        v3[k] = Vt[6 + k];
    }
    if (s[0] - s[2] <= ROT_TOL) {
        /* a rotation: H̄ itself, made orthogonal (its singular values are 1 to ROT_TOL) */
        poi_matmul(3, 3, 3, U, Vt, m[0].R);
        if (poi_det3(m[0].R) < 0.0)
            for (k = 0; k < 9; k++)
                m[0].R[k] = -m[0].R[k];
        memset(m[0].T, 0, sizeof m[0].T);
        memset(m[0].N, 0, sizeof m[0].N);
        ns = 1;
    } else {
        double s1 = s[0] * s[0], s3 = s[2] * s[2];
        double a = sqrt(fmax(0.0, 1.0 - s3)), b = sqrt(fmax(0.0, s1 - 1.0));
        double c = sqrt(s1 - s3), u1[3], u2[3];
        for (k = 0; k < 3; k++) {
            u1[k] = (a * v1[k] + b * v3[k]) / c;
            u2[k] = (a * v1[k] - b * v3[k]) / c;
        }
        motion_pair(Hb, v2, u1, m);
        ns = 2;
        if (s[0] - 1.0 > ROT_TOL && 1.0 - s[2] > ROT_TOL) {
            motion_pair(Hb, v2, u2, m + 2);
            ns = 4;
        }
    }
    for (i = 0; i < ns; i++) {
        if (!poi_finite(m[i].R, 9) || !poi_finite(m[i].T, 3) || !poi_finite(m[i].N, 3))
            return PO_EDEGENERATE;
        if (n > 0 && !in_front(m + i, n, x1, K1i))
            continue;
        /* insertion into the documented order */
        for (j = nk; j > 0 && before(m + i, keep + j - 1); j--)
            keep[j] = keep[j - 1];
        keep[j] = m[i];
        nk++;
    }
    if (nk == 0)
        return PO_ECHEIRALITY;
    for (i = 0; i < nk; i++) {
        memcpy(R + 9 * i, keep[i].R, sizeof keep[i].R);
        memcpy(T + 3 * i, keep[i].T, sizeof keep[i].T);
        memcpy(N + 3 * i, keep[i].N, sizeof keep[i].N);
    }
    *nsol = nk;
    return PO_OK;
}
