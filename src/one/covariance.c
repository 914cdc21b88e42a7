/*
 * The shared pieces of the uncertainty layer : covariance checks, the tangent-space
 * pseudo-inverse, propagation. Declared in covariance_internal.h.
 */
#include <math.h>
#include <string.h>

#include "covariance_internal.h"
#include "internal.h"
#include "linalg.h"

/* a 2×2 covariance is symmetric when |C12 − C21| ≤ COV_SYM_TOL max(C11, C22): the
 * rounding of one written in decimal or computed as J Σ Jᵀ, far below an asymmetry
 * made by mistake */
#define COV_SYM_TOL 1e-12

po_status poi_cov2_check(size_t n, const double *cov, double sigma)
{
    size_t i;
    if (!cov) {
        if (isnan(sigma))
            return PO_ENONFINITE;
        return sigma > 0.0 && isfinite(sigma) ? PO_OK : PO_EINVAL;
    }
    if (!poi_finite(cov, 4 * n))
        return PO_ENONFINITE;
    for (i = 0; i < n; i++) {
        const double *C = cov + 4 * i;
        double d = fmax(fabs(C[0]), fabs(C[3]));
        if (!(C[0] > 0.0) || !(C[3] > 0.0) || fabs(C[1] - C[2]) > COV_SYM_TOL * d)
            return PO_EINVAL;
        /* positive definite: det > 0 with margin for rounding (a singular 2×2 is refused) */
        if (!(C[0] * C[3] - C[1] * C[2] > 1e-14 * d * d))
            return PO_EINVAL;
    }
    return PO_OK;
}

void poi_cov2_get(const double *cov, double sigma, size_t i, double C[4])
{
    if (cov) {
        const double *c = cov + 4 * i;
        C[0] = c[0];
        C[1] = C[2] = 0.5 * (c[1] + c[2]);
        C[3] = c[3];
    } else {
        C[0] = C[3] = sigma * sigma;
        C[1] = C[2] = 0.0;
    }
}

void poi_cov2_inverse(const double C[4], double W[4])
{
    double d = C[0] * C[3] - C[1] * C[2];
    W[0] = C[3] / d;
    W[1] = -C[1] / d;
    W[2] = -C[2] / d;
    W[3] = C[0] / d;
}

po_status poi_cov_check_psd(int n, const double *C)
{
    double w[POI_COV_MAXN], m = 0.0, S[POI_COV_MAXN * POI_COV_MAXN];
    int i, j;
    po_status st;
    if (!poi_finite(C, (size_t)n * (size_t)n))
        return PO_ENONFINITE;
    for (i = 0; i < n * n; i++)
        m = fmax(m, fabs(C[i]));
    for (i = 0; i < n; i++)
        for (j = 0; j < i; j++)
            if (fabs(C[n * i + j] - C[n * j + i]) > 1e-9 * m)
                return PO_EINVAL;
    if (m == 0.0)
        return PO_OK; /* a certain quantity */
    for (i = 0; i < n; i++)
        for (j = 0; j < n; j++)
            S[n * i + j] = 0.5 * (C[n * i + j] + C[n * j + i]) / m;
    if ((st = poi_eig_sym(n, S, w, NULL)) != PO_OK)
        return st == PO_ENONFINITE ? PO_ENONFINITE : PO_ELAPACK;
    return w[0] >= -1e-9 * fmax(w[n - 1], 0.0) && w[n - 1] > 0.0 ? PO_OK : PO_EINVAL;
}

po_status poi_tangent_pinv(int n, const double *N, int k, const double *B, double *Ninv)
{
    double Pi[POI_COV_MAXN * POI_COV_MAXN], A[POI_COV_MAXN * POI_COV_MAXN];
    double T[POI_COV_MAXN * POI_COV_MAXN];
    double Z[POI_COV_MAXN * POI_COV_MAXN], w[POI_COV_MAXN], tau = 0.0, wmax;
    int i, j, a, nt = 0;
    po_status st;
    if (n < 1 || n > POI_COV_MAXN || k < 0 || k >= n)
        return PO_EINVAL;
    memset(A, 0, sizeof A);
    for (i = 0; i < n; i++)
        tau += N[(n + 1) * i];
    tau /= n;
    if (!(tau > 0.0) || !isfinite(tau))
        return PO_EDEGENERATE;
    for (i = 0; i < n; i++)
        for (j = 0; j < n; j++) {
            double bb = 0.0;
            for (a = 0; a < k; a++)
                bb += B[n * a + i] * B[n * a + j];
            Pi[n * i + j] = (i == j ? 1.0 : 0.0) - bb;
            T[n * i + j] = tau * bb;
        }
    poi_matmul((size_t)n, (size_t)n, (size_t)n, Pi, N, A);
    poi_matmul((size_t)n, (size_t)n, (size_t)n, A, Pi, Z);
    for (i = 0; i < n * n; i++)
        A[i] = Z[i] + T[i];
    for (i = 0; i < n; i++) /* symmetric to rounding */
        for (j = 0; j < i; j++)
            A[n * i + j] = A[n * j + i] = 0.5 * (A[n * i + j] + A[n * j + i]);
    if ((st = poi_eig_sym(n, A, w, Z)) != PO_OK)
        return st == PO_ENONFINITE ? PO_ENONFINITE : PO_ELAPACK;
    wmax = w[n - 1];
    memset(A, 0, sizeof(double) * (size_t)(n * n));
    for (a = 0; a < n; a++) {
        const double *z = Z + n * a;
        double along = 0.0; /* the part of z in B's span: those are the τ eigenvectors */
        int b;
        for (b = 0; b < k; b++) {
            double d = 0.0;
            for (i = 0; i < n; i++)
                d += B[n * b + i] * z[i];
            along += d * d;
        }
        if (along > 0.5)
            continue;
        nt++;
        if (!(w[a] > POI_TOL_RANK * wmax))
            return PO_EDEGENERATE;
        for (i = 0; i < n; i++)
            for (j = 0; j < n; j++)
                A[n * i + j] += z[i] * z[j] / w[a];
    }
    if (nt != n - k)
        return PO_EDEGENERATE;
    poi_matmul((size_t)n, (size_t)n, (size_t)n, Pi, A, T);
    poi_matmul((size_t)n, (size_t)n, (size_t)n, T, Pi, A);
    for (i = 0; i < n; i++)
        for (j = 0; j < n; j++)
            Ninv[n * i + j] = 0.5 * (A[n * i + j] + A[n * j + i]);
    return PO_OK;
}

void poi_propagate(int m, int n, const double *J, const double *X, double *Y)
{
    double JX[POI_COV_MAXN * POI_COV_MAXN];
    int i, j, a;
    poi_matmul((size_t)m, (size_t)n, (size_t)n, J, X, JX);
    for (i = 0; i < m; i++)
        for (j = 0; j <= i; j++) {
            double s = 0.0;
            for (a = 0; a < n; a++)
                s += JX[n * i + a] * J[n * j + a];
            Y[m * i + j] = Y[m * j + i] = s;
        }
}
