/*
 * Helpers of the uncertainty tests (docs/uncertainty.md "How to validate a
 * covariance"): a seeded Gaussian generator, the Mahalanobis distance of an error under a
 * singular covariance, symmetric PSD checks. Independent of the library's kernels.
 */
#ifndef PORIENT_COVTEST_H
#define PORIENT_COVTEST_H

#include <math.h>
#include <stdint.h>
#include <string.h>

/* xorshift64* and Box–Muller: reproducible on every platform */
typedef struct ct_rng {
    uint64_t s;
    int have;
    double spare;
} ct_rng;

static inline void ct_seed(ct_rng *r, uint64_t seed)
{
    r->s = seed * 2685821657736338717ull + 1;
    r->have = 0;
}

static inline double ct_uniform(ct_rng *r) /* (0, 1) */
{
    r->s ^= r->s >> 12;
    r->s ^= r->s << 25;
    r->s ^= r->s >> 27;
    return ((double)((r->s * 2685821657736338717ull) >> 11) + 0.5) / 9007199254740992.0;
}

static inline double ct_gauss(ct_rng *r)
{
    double u, v;
    if (r->have) {
        r->have = 0;
        return r->spare;
    }
    u = ct_uniform(r);
    v = ct_uniform(r);
    r->spare = sqrt(-2.0 * log(u)) * sin(6.283185307179586 * v);
    r->have = 1;
    return sqrt(-2.0 * log(u)) * cos(6.283185307179586 * v);
}

/* solve the n×n SPD system A y = b by Cholesky (A destroyed); 0 if not positive definite */
static inline int ct_chol_solve(int n, double *A, double *b)
{
    int i, j, k;
    for (j = 0; j < n; j++) {
        double d = A[n * j + j];
        for (k = 0; k < j; k++)
            d -= A[n * j + k] * A[n * j + k];
        if (!(d > 0.0))
            return 0;
        A[n * j + j] = sqrt(d);
        for (i = j + 1; i < n; i++) {
            double s = A[n * i + j];
            for (k = 0; k < j; k++)
                s -= A[n * i + k] * A[n * j + k];
            A[n * i + j] = s / A[n * j + j];
        }
    }
    for (i = 0; i < n; i++) {
        double s = b[i];
        for (k = 0; k < i; k++)
            s -= A[n * i + k] * b[k];
        b[i] = s / A[n * i + i];
    }
    for (i = n - 1; i >= 0; i--) {
        double s = b[i];
        for (k = i + 1; k < n; k++)
            s -= A[n * k + i] * b[k];
        b[i] = s / A[n * i + i];
    }
    return 1;
}

/*
 * d² = δᵀ Σ⁺ δ for a covariance Σ (n×n, n ≤ 27) whose null space is spanned by the k
 * orthonormal rows of B (k×n): δ is projected onto the complement of B, and
 * Σ⁺ = (Σ + ε BᵀB)⁻¹ there (ε = tr Σ / (n − k), so that the system is well scaled).
 * Returns −1 when Σ + ε BᵀB is not positive definite.
 */
static inline double ct_mahalanobis(int n, const double *S, int k, const double *B,
                                    const double *delta)
{
    double A[27 * 27], d[27], y[27], eps = 0.0, r = 0.0;
    int i, j, a;
    for (i = 0; i < n; i++)
        eps += S[(n + 1) * i];
    eps /= n - k;
    memcpy(d, delta, sizeof(double) * (size_t)n);
    for (a = 0; a < k; a++) {
        double t = 0.0;
        for (i = 0; i < n; i++)
            t += B[n * a + i] * d[i];
        for (i = 0; i < n; i++)
            d[i] -= t * B[n * a + i];
    }
    for (i = 0; i < n; i++)
        for (j = 0; j < n; j++) {
            double bb = 0.0;
            for (a = 0; a < k; a++)
                bb += B[n * a + i] * B[n * a + j];
            A[n * i + j] = 0.5 * (S[n * i + j] + S[n * j + i]) + eps * bb;
        }
    memcpy(y, d, sizeof(double) * (size_t)n);
    if (!ct_chol_solve(n, A, y))
        return -1.0;
    for (i = 0; i < n; i++)
        r += d[i] * y[i];
    return r;
}

/* max |A − B| / max |B| */
static inline double ct_rel_diff(const double *A, const double *B, int n)
{
    double m = 0.0, d = 0.0;
    int i;
    for (i = 0; i < n; i++) {
        m = fmax(m, fabs(B[i]));
        d = fmax(d, fabs(A[i] - B[i]));
    }
    return d / m;
}

#endif /* PORIENT_COVTEST_H */
