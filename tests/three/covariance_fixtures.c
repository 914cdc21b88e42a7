/* The scenes and numerical helpers shared by the covariance tests of part three
 * (test_trifocal_covariance.c, test_segments_covariance.c). */
#include <stdlib.h>
#include <string.h>

#include "covariance_fixtures.h"
/* three cameras at distance ~10 from the box around (0, 0, 10); base: the spread of
 * their centres (2: well conditioned; small: a short base) */
void make_scene_k(tu_rng *r, double base, int pixels, scene *s)
{
    const double target[3] = {0.0, 0.0, 10.0};
    int k, i;
    for (k = 0; k < 3; k++) {
        double K[9], R[9], X0[3], tg[3];
        for (i = 0; i < 3; i++) {
            X0[i] = tu_uniform(r, -base, base);
            tg[i] = target[i] + tu_uniform(r, -0.5, 0.5);
        }
        tu_random_K(r, K);
        if (!pixels) { /* normalised image coordinates: T is then well scaled */
            memset(K, 0, sizeof K);
            K[0] = K[4] = K[8] = 1.0;
        }
        tu_look_at(X0, tg, tu_uniform(r, -0.3, 0.3), R);
        tu_compose(K, R, X0, s->P[k]);
    }
}

void make_scene(tu_rng *r, double base, scene *s)
{
    make_scene_k(r, base, 1, s);
}

/*
 * The tensor in Hartley-conditioned coordinates of the images (x̃_k = A_k x_k from the
 * points x_k, n×3, w = 1), T̃_ijk = Σ (A1⁻¹)_{i'i} A2_{jj'} A3_{kk'} T_{i'j'k'}, unit:
 * J (27×27) the Jacobian of T ↦ T̃/‖T̃‖ at T. In pixels the entries of T differ by orders
 * of magnitude and a rank-18 pseudo-inverse of its covariance is not computable; the
 * Mahalanobis distance of a d in the range of Σ is the same in either coordinates.
 */
void conditioning_jacobian(size_t n, const double *const x[3], const double T[27],
                           double J[729])
{
    double A[3][9], Ai1[9], M[729], Tc[27], nt;
    size_t i;
    int k, a, b;
    for (k = 0; k < 3; k++) {
        double cx = 0, cy = 0, d = 0, sc;
        for (i = 0; i < n; i++) {
            cx += x[k][3 * i] / (double)n;
            cy += x[k][3 * i + 1] / (double)n;
        }
        for (i = 0; i < n; i++)
            d += (pow(x[k][3 * i] - cx, 2) + pow(x[k][3 * i + 1] - cy, 2)) / (double)n;
        sc = sqrt(2.0 / d);
        memset(A[k], 0, sizeof A[k]);
        A[k][0] = A[k][4] = sc;
        A[k][2] = -sc * cx;
        A[k][5] = -sc * cy;
        A[k][8] = 1.0;
    }
    tu_inv3(A[0], Ai1);
    for (a = 0; a < 27; a++)
        for (b = 0; b < 27; b++) {
            int ii = a / 9, jj = (a / 3) % 3, kk = a % 3;
            int i2 = b / 9, j2 = (b / 3) % 3, k2 = b % 3;
            M[27 * a + b] = Ai1[3 * i2 + ii] * A[1][3 * jj + j2] * A[2][3 * kk + k2];
        }
    for (a = 0; a < 27; a++) {
        Tc[a] = 0.0;
        for (b = 0; b < 27; b++)
            Tc[a] += M[27 * a + b] * T[b];
    }
    nt = 0.0;
    for (a = 0; a < 27; a++)
        nt += Tc[a] * Tc[a];
    nt = sqrt(nt);
    for (a = 0; a < 27; a++)
        Tc[a] /= nt;
    for (b = 0; b < 27; b++) {
        double tj = 0.0;
        for (a = 0; a < 27; a++)
            tj += Tc[a] * M[27 * a + b];
        for (a = 0; a < 27; a++)
            J[27 * a + b] = (M[27 * a + b] - Tc[a] * tj) / nt;
    }
}

void points(tu_rng *r, size_t n, double *X)
{
    const double c[3] = {0.0, 0.0, 10.0}, h[3] = {3.0, 3.0, 2.0};
    tu_random_points(r, n, c, h, X);
}

void unit_aligned(double *T, const double *ref)
{
    double n = 0.0, d = 0.0;
    int i;
    for (i = 0; i < 27; i++) {
        n += T[i] * T[i];
        d += T[i] * ref[i];
    }
    n = sqrt(n) * (d < 0.0 ? -1.0 : 1.0);
    for (i = 0; i < 27; i++)
        T[i] /= n;
}

/* dᵀ Σ⁺ d with the pseudo-inverse of rank `rank` (the test's own SVD) */
double mahalanobis(int n, const double *C, const double *d, int rank)
{
    double s[27], Vt[27 * 27], m = 0.0;
    int k, i;
    tu_svd((size_t)n, n, C, s, Vt);
    for (k = 0; k < rank; k++) {
        double p = 0.0;
        for (i = 0; i < n; i++)
            p += Vt[n * k + i] * d[i];
        m += p * p / s[k];
    }
    return m;
}

double max_abs(const double *v, int n)
{
    double m = 0.0;
    int i;
    for (i = 0; i < n; i++)
        m = fmax(m, fabs(v[i]));
    return m;
}

/* C = J Σ Jᵀ (J m×n, n ≤ 60) */
void propagate(int m, int n, const double *J, const double *S, double *C)
{
    double *JS = malloc(sizeof(double) * (size_t)(m * n));
    int a, b, i;
    for (a = 0; a < m; a++)
        for (i = 0; i < n; i++) {
            double s = 0.0;
            for (b = 0; b < n; b++)
                s += J[n * a + b] * S[n * b + i];
            JS[n * a + i] = s;
        }
    for (a = 0; a < m; a++)
        for (b = 0; b < m; b++) {
            double s = 0.0;
            for (i = 0; i < n; i++)
                s += JS[n * a + i] * J[n * b + i];
            C[m * a + b] = s;
        }
    free(JS);
}
