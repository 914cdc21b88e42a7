#include "testutil.h"
#include "porient.h"

#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void tu_assert_near(double a, double b, double tol, const char *sa, const char *sb,
                    const char *file, int line)
{
    if (!(fabs(a - b) <= tol)) {
        print_error("%s = %.17g\n%s = %.17g\n|diff| = %.3g > %.3g\n", sa, a, sb, b,
                    fabs(a - b), tol);
        _fail(file, line);
    }
}

void tu_assert_rel(double a, double b, double tol, const char *sa, const char *sb,
                   const char *file, int line)
{
    double m = fmax(fmax(fabs(a), fabs(b)), 1e-300);
    if (!(fabs(a - b) <= tol * m)) {
        print_error("%s = %.17g\n%s = %.17g\nrel diff = %.3g > %.3g\n", sa, a, sb, b,
                    fabs(a - b) / m, tol);
        _fail(file, line);
    }
}

void tu_assert_vec_near(const double *a, const double *b, size_t n, double tol, const char *sa,
                        const char *sb, const char *file, int line)
{
    size_t i;
    for (i = 0; i < n; i++)
        if (!(fabs(a[i] - b[i]) <= tol)) {
            print_error("%s[%zu] = %.17g\n%s[%zu] = %.17g\n|diff| = %.3g > %.3g\n", sa, i, a[i],
                        sb, i, b[i], fabs(a[i] - b[i]), tol);
            _fail(file, line);
        }
}

double tu_scale_free_dist(const double *a, const double *b, size_t n)
{
    double na = 0, nb = 0, dp = 0, dm = 0;
    size_t i;
    for (i = 0; i < n; i++) {
        na += a[i] * a[i];
        nb += b[i] * b[i];
    }
    na = sqrt(na);
    nb = sqrt(nb);
    if (!(na > 0) || !(nb > 0))
        return 2.0;
    for (i = 0; i < n; i++) {
        double p = a[i] / na - b[i] / nb, m = a[i] / na + b[i] / nb;
        dp += p * p;
        dm += m * m;
    }
    return sqrt(fmin(dp, dm));
}

void tu_assert_up_to_scale(const double *a, const double *b, size_t n, double tol,
                           const char *sa, const char *sb, const char *file, int line)
{
    double d = tu_scale_free_dist(a, b, n);
    if (!(d <= tol)) {
        size_t i;
        print_error("%s and %s differ beyond scale: distance %.3g > %.3g\n", sa, sb, d, tol);
        for (i = 0; i < n; i++)
            print_error("  [%zu] %.17g  %.17g\n", i, a[i], b[i]);
        _fail(file, line);
    }
}

/* ---- 3×3 ---- */

void tu_mat3_mul(const double A[9], const double B[9], double C[9])
{
    double T[9];
    int i, j, k;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++) {
            T[3 * i + j] = 0;
            for (k = 0; k < 3; k++)
                T[3 * i + j] += A[3 * i + k] * B[3 * k + j];
        }
    memcpy(C, T, sizeof T);
}

void tu_mat3_transpose(const double A[9], double At[9])
{
    double T[9];
    int i, j;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            T[3 * j + i] = A[3 * i + j];
    memcpy(At, T, sizeof T);
}

void tu_mat3_vec(const double A[9], const double x[3], double y[3])
{
    double t[3];
    int i;
    for (i = 0; i < 3; i++)
        t[i] = A[3 * i] * x[0] + A[3 * i + 1] * x[1] + A[3 * i + 2] * x[2];
    memcpy(y, t, sizeof t);
}

double tu_det3(const double M[9])
{
    return M[0] * (M[4] * M[8] - M[5] * M[7]) - M[1] * (M[3] * M[8] - M[5] * M[6]) +
           M[2] * (M[3] * M[7] - M[4] * M[6]);
}

void tu_inv3(const double M[9], double Mi[9])
{
    double d = tu_det3(M), T[9];
    T[0] = (M[4] * M[8] - M[5] * M[7]) / d;
    T[1] = (M[2] * M[7] - M[1] * M[8]) / d;
    T[2] = (M[1] * M[5] - M[2] * M[4]) / d;
    T[3] = (M[5] * M[6] - M[3] * M[8]) / d;
    T[4] = (M[0] * M[8] - M[2] * M[6]) / d;
    T[5] = (M[2] * M[3] - M[0] * M[5]) / d;
    T[6] = (M[3] * M[7] - M[4] * M[6]) / d;
    T[7] = (M[1] * M[6] - M[0] * M[7]) / d;
    T[8] = (M[0] * M[4] - M[1] * M[3]) / d;
    memcpy(Mi, T, sizeof T);
}

/* ---- scenes ---- */

void tu_seed(tu_rng *r, unsigned long long seed)
{
    r->s = seed * 0x9E3779B97F4A7C15ULL + 0x632BE59BD9B4E019ULL;
}

static unsigned long long next(tu_rng *r)
{
    /* splitmix64 */
    unsigned long long z = (r->s += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
}

double tu_uniform(tu_rng *r, double lo, double hi)
{
    return lo + (hi - lo) * ((double)(next(r) >> 11) * (1.0 / 9007199254740992.0));
}

double tu_gauss(tu_rng *r)
{
    double u = tu_uniform(r, 1e-300, 1.0), v = tu_uniform(r, 0.0, 1.0);
    return sqrt(-2.0 * log(u)) * cos(6.283185307179586 * v);
}

void tu_random_rotation(tu_rng *r, double R[9])
{
    /* unit quaternion from four normals */
    double q[4], n = 0, w, x, y, z;
    int i;
    for (i = 0; i < 4; i++) {
        q[i] = tu_gauss(r);
        n += q[i] * q[i];
    }
    n = sqrt(n);
    w = q[0] / n; x = q[1] / n; y = q[2] / n; z = q[3] / n;
    R[0] = 1 - 2 * (y * y + z * z); R[1] = 2 * (x * y - w * z);     R[2] = 2 * (x * z + w * y);
    R[3] = 2 * (x * y + w * z);     R[4] = 1 - 2 * (x * x + z * z); R[5] = 2 * (y * z - w * x);
    R[6] = 2 * (x * z - w * y);     R[7] = 2 * (y * z + w * x);     R[8] = 1 - 2 * (x * x + y * y);
}

void tu_random_K(tu_rng *r, double K[9])
{
    double c = tu_uniform(r, 500, 1500), s = tu_uniform(r, -0.02, 0.02);
    double m = tu_uniform(r, -0.05, 0.05);
    K[0] = c; K[1] = c * s; K[2] = 320 + tu_uniform(r, -20, 20);
    K[3] = 0; K[4] = c * (1 + m); K[5] = 240 + tu_uniform(r, -20, 20);
    K[6] = 0; K[7] = 0; K[8] = 1;
}

void tu_compose(const double K[9], const double R[9], const double X0[3], double P[12])
{
    double KR[9];
    int i, j, k;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++) {
            KR[3 * i + j] = 0;
            for (k = 0; k < 3; k++)
                KR[3 * i + j] += K[3 * i + k] * R[3 * k + j];
        }
    for (i = 0; i < 3; i++) {
        for (j = 0; j < 3; j++)
            P[4 * i + j] = KR[3 * i + j];
        P[4 * i + 3] = -(KR[3 * i] * X0[0] + KR[3 * i + 1] * X0[1] + KR[3 * i + 2] * X0[2]);
    }
}

void tu_look_at(const double X0[3], const double target[3], double roll, double R[9])
{
    double z[3], x[3], y[3], up[3] = {0, 0, 1}, n;
    int i;
    for (i = 0; i < 3; i++)
        z[i] = target[i] - X0[i];
    n = sqrt(z[0] * z[0] + z[1] * z[1] + z[2] * z[2]);
    for (i = 0; i < 3; i++)
        z[i] /= n;
    if (fabs(z[2]) > 0.9) {
        up[0] = 1;
        up[2] = 0;
    }
    /* x = up × z normalised, y = z × x */
    x[0] = up[1] * z[2] - up[2] * z[1];
    x[1] = up[2] * z[0] - up[0] * z[2];
    x[2] = up[0] * z[1] - up[1] * z[0];
    n = sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]);
    for (i = 0; i < 3; i++)
        x[i] /= n;
    y[0] = z[1] * x[2] - z[2] * x[1];
    y[1] = z[2] * x[0] - z[0] * x[2];
    y[2] = z[0] * x[1] - z[1] * x[0];
    for (i = 0; i < 3; i++) {
        double xr = cos(roll) * x[i] + sin(roll) * y[i];
        double yr = -sin(roll) * x[i] + cos(roll) * y[i];
        R[i] = xr;
        R[3 + i] = yr;
        R[6 + i] = z[i];
    }
}

void tu_random_points(tu_rng *r, size_t n, const double c[3], const double h[3], double *X)
{
    size_t i;
    int k;
    for (i = 0; i < n; i++) {
        for (k = 0; k < 3; k++)
            X[4 * i + k] = c[k] + tu_uniform(r, -h[k], h[k]);
        X[4 * i + 3] = 1.0;
    }
}

void tu_project(const double P[12], size_t n, const double *X, double sigma, tu_rng *r,
                double *x)
{
    size_t i;
    int k;
    for (i = 0; i < n; i++) {
        double u[3];
        for (k = 0; k < 3; k++)
            u[k] = P[4 * k] * X[4 * i] + P[4 * k + 1] * X[4 * i + 1] +
                   P[4 * k + 2] * X[4 * i + 2] + P[4 * k + 3] * X[4 * i + 3];
        x[3 * i] = u[0] / u[2];
        x[3 * i + 1] = u[1] / u[2];
        x[3 * i + 2] = 1.0;
        if (sigma > 0 && r) {
            x[3 * i] += sigma * tu_gauss(r);
            x[3 * i + 1] += sigma * tu_gauss(r);
        }
    }
}

double tu_reproj_rms(const double P[12], size_t n, const double *X, const double *x)
{
    double ss = 0;
    size_t i;
    int k;
    for (i = 0; i < n; i++) {
        double u[3];
        for (k = 0; k < 3; k++)
            u[k] = P[4 * k] * X[4 * i] + P[4 * k + 1] * X[4 * i + 1] +
                   P[4 * k + 2] * X[4 * i + 2] + P[4 * k + 3] * X[4 * i + 3];
        ss += pow(u[0] / u[2] - x[3 * i] / x[3 * i + 2], 2) +
              pow(u[1] / u[2] - x[3 * i + 1] / x[3 * i + 2], 2);
    }
    return sqrt(ss / (double)n);
}

const char *tu_data_path(const char *rel)
{
    static char buf[4096];
    const char *d = getenv("PORIENT_TEST_DATA");
    snprintf(buf, sizeof buf, "%s/%s", d ? d : "tests/data", rel);
    return buf;
}

long tu_read_doubles(const char *path, double **out)
{
    FILE *f = fopen(path, "r");
    size_t cap = 1024, n = 0;
    double *v, t;
    if (!f)
        return -1;
    v = malloc(cap * sizeof *v);
    if (!v) {
        fclose(f);
        return -1;
    }
    while (fscanf(f, "%lf", &t) == 1) {
        if (n == cap) {
            double *w = realloc(v, 2 * cap * sizeof *v);
            if (!w) {
                free(v);
                fclose(f);
                return -1;
            }
            v = w;
            cap *= 2;
        }
        v[n++] = t;
    }
    fclose(f);
    *out = v;
    return (long)n;
}

void tu_svd(size_t m, int n, const double *A, double *s, double *Vt)
{
    double *G = malloc(sizeof(double) * m * (size_t)n), V[TU_SVD_MAXN * TU_SVD_MAXN];
    int p, q, sweep, order[TU_SVD_MAXN], i, j;
    size_t k;
    assert_non_null(G);
    assert_true(n >= 1 && n <= TU_SVD_MAXN);
    memcpy(G, A, sizeof(double) * m * (size_t)n);
    for (i = 0; i < n * n; i++)
        V[i] = 0.0;
    for (i = 0; i < n; i++)
        V[i * n + i] = 1.0;
    for (sweep = 0; sweep < 80; sweep++) {
        int rotated = 0;
        for (p = 0; p < n - 1; p++)
            for (q = p + 1; q < n; q++) {
                double a = 0, b = 0, g = 0, zeta, t, c, sn;
                for (k = 0; k < m; k++) {
                    a += G[k * (size_t)n + (size_t)p] * G[k * (size_t)n + (size_t)p];
                    b += G[k * (size_t)n + (size_t)q] * G[k * (size_t)n + (size_t)q];
                    g += G[k * (size_t)n + (size_t)p] * G[k * (size_t)n + (size_t)q];
                }
                if (g == 0.0 || fabs(g) <= 1e-15 * sqrt(a * b))
                    continue;
                rotated = 1;
                zeta = (b - a) / (2.0 * g);
                t = (zeta >= 0 ? 1.0 : -1.0) / (fabs(zeta) + sqrt(1.0 + zeta * zeta));
                c = 1.0 / sqrt(1.0 + t * t);
                sn = c * t;
                for (k = 0; k < m; k++) {
                    double *gp = G + k * (size_t)n + p, *gq = G + k * (size_t)n + q;
                    double x = *gp, y = *gq;
                    *gp = c * x - sn * y;
                    *gq = sn * x + c * y;
                }
                for (i = 0; i < n; i++) {
                    double x = V[i * n + p], y = V[i * n + q];
                    V[i * n + p] = c * x - sn * y;
                    V[i * n + q] = sn * x + c * y;
                }
            }
        if (!rotated)
            break;
    }
    assert_true(sweep < 80);
    for (j = 0; j < n; j++) {
        double ss = 0;
        for (k = 0; k < m; k++)
            ss += G[k * (size_t)n + (size_t)j] * G[k * (size_t)n + (size_t)j];
        s[j] = sqrt(ss);
        order[j] = j;
    }
    for (i = 1; i < n; i++) /* descending */
        for (j = i; j > 0 && s[order[j - 1]] < s[order[j]]; j--) {
            int t = order[j];
            order[j] = order[j - 1];
            order[j - 1] = t;
        }
    {
        double sv[TU_SVD_MAXN];
        for (i = 0; i < n; i++)
            sv[i] = s[order[i]];
        for (i = 0; i < n; i++) {
            s[i] = sv[i];
            if (Vt)
                for (j = 0; j < n; j++)
                    Vt[i * n + j] = V[j * n + order[i]];
        }
    }
    free(G);
}

/* Hartley's conditioning of the 8-point (centroid, MEAN distance √2): T (3×3) */
static void mean_conditioning(size_t n, const double *x, double T[9])
{
    double cx = 0, cy = 0, sd = 0, s;
    size_t i;
    for (i = 0; i < n; i++) {
        cx += x[3 * i] / x[3 * i + 2];
        cy += x[3 * i + 1] / x[3 * i + 2];
    }
    cx /= (double)n;
    cy /= (double)n;
    for (i = 0; i < n; i++)
        sd += hypot(x[3 * i] / x[3 * i + 2] - cx, x[3 * i + 1] / x[3 * i + 2] - cy);
    s = sqrt(2.0) * (double)n / sd;
    memset(T, 0, 9 * sizeof(double));
    T[0] = T[4] = s;
    T[2] = -s * cx;
    T[5] = -s * cy;
    T[8] = 1.0;
}

void tu_svd_8pt(size_t n, const double *x1, const double *x2, double F[9])
{
    double T1[9], T2[9], T1t[9], Fc[9], Vt[81], s[9], V3[9], s3[3], G[9];
    double *A = malloc(sizeof(double) * 9 * n);
    size_t i;
    int a, b;
    assert_non_null(A);
    mean_conditioning(n, x1, T1);
    mean_conditioning(n, x2, T2);
    for (i = 0; i < n; i++) {
        double p[3], q[3], u[3], v[3];
        for (a = 0; a < 3; a++) {
            u[a] = x1[3 * i + a] / x1[3 * i + 2];
            v[a] = x2[3 * i + a] / x2[3 * i + 2];
        }
        tu_mat3_vec(T1, u, p);
        tu_mat3_vec(T2, v, q);
        for (a = 0; a < 3; a++)
            for (b = 0; b < 3; b++)
                A[9 * i + 3 * (size_t)a + (size_t)b] = p[a] * q[b];
    }
    tu_svd(n, 9, A, s, Vt);
    free(A);
    memcpy(Fc, Vt + 72, sizeof Fc);
    tu_svd(3, 3, Fc, s3, V3); /* F̃ − σ3 u3 v3ᵀ = F̃ (I − v3 v3ᵀ) */
    for (a = 0; a < 3; a++) {
        double fv = (Fc[3 * a] * V3[6] + Fc[3 * a + 1] * V3[7] + Fc[3 * a + 2] * V3[8]);
        for (b = 0; b < 3; b++)
            Fc[3 * a + b] -= fv * V3[6 + b];
    }
    tu_mat3_transpose(T1, T1t);
    tu_mat3_mul(T1t, Fc, G);
    tu_mat3_mul(G, T2, F);
}

void tu_far_correspondence(size_t n, double *x1, double *x2, const double F[9], double far,
                           int which, double angle)
{
    double c1[2] = {0, 0}, c2[2] = {0, 0}, d1 = 0, d2 = 0, l2[3], nl, t, r1;
    size_t i, L = n - 1;
    for (i = 0; i < n; i++) {
        c1[0] += x1[3 * i] / (double)n; c1[1] += x1[3 * i + 1] / (double)n;
        c2[0] += x2[3 * i] / (double)n; c2[1] += x2[3 * i + 1] / (double)n;
    }
    for (i = 0; i < n; i++) {
        d1 += hypot(x1[3 * i] - c1[0], x1[3 * i + 1] - c1[1]) / (double)n;
        d2 += hypot(x2[3 * i] - c2[0], x2[3 * i + 1] - c2[1]) / (double)n;
    }
    r1 = (which & 1) ? far * d1 : 0.3 * d1;
    x1[3 * L] = c1[0] + r1 * cos(angle);
    x1[3 * L + 1] = c1[1] + r1 * sin(angle);
    x1[3 * L + 2] = 1.0;
    for (i = 0; i < 3; i++)
        l2[i] = F[i] * x1[3 * L] + F[3 + i] * x1[3 * L + 1] + F[6 + i];
    nl = hypot(l2[0], l2[1]);
    t = (l2[0] * c2[0] + l2[1] * c2[1] + l2[2]) / nl;
    x2[3 * L] = c2[0] - t * l2[0] / nl;
    x2[3 * L + 1] = c2[1] - t * l2[1] / nl;
    if (which & 2) {
        x2[3 * L] += far * d2 * -l2[1] / nl;
        x2[3 * L + 1] += far * d2 * l2[0] / nl;
    }
    x2[3 * L + 2] = 1.0;
}

double tu_absmax(const double *v, size_t n)
{
    double m = 0;
    size_t i;
    for (i = 0; i < n; i++)
        m = fmax(m, fabs(v[i]));
    return m;
}

double tu_sampson_rms(const double F[9], size_t n, const double *x1, const double *x2)
{
    double ss = 0.0, d;
    size_t i;
    for (i = 0; i < n; i++) {
        assert_int_equal(po_sampson_distance(F, x1 + 3 * i, x2 + 3 * i, &d), PO_OK);
        ss += d * d;
    }
    return sqrt(ss / (double)n);
}

char *tu_slurp(const char *path, size_t *len)
{
    FILE *f = fopen(path, "rb");
    char *b;
    long n;
    assert_non_null(f);
    fseek(f, 0, SEEK_END);
    n = ftell(f);
    fseek(f, 0, SEEK_SET);
    b = malloc((size_t)n + 1);
    assert_non_null(b);
    assert_int_equal(fread(b, 1, (size_t)n, f), (size_t)n);
    fclose(f);
    b[n] = '\0';
    *len = (size_t)n;
    return b;
}

double tu_random_double(tu_rng *r)
{
    uint64_t u;
    double d;
    do {
        u = ((uint64_t)(tu_uniform(r, 0, 4294967296.0)) << 32) |
            (uint64_t)tu_uniform(r, 0, 4294967296.0);
        memcpy(&d, &u, sizeof d);
    } while (!isfinite(d));
    return d;
}

double *tu_read_data(const char *rel, long *n)
{
    double *v = NULL;
    *n = tu_read_doubles(tu_data_path(rel), &v);
    assert_true(*n > 0);
    return v;
}

long tu_read_nview(const char *rel, int nviews, int *idx, long maxrows)
{
    FILE *f = fopen(tu_data_path(rel), "r");
    long row = 0;
    char tok[64];
    int col = 0;
    assert_non_null(f);
    while (fscanf(f, "%63s", tok) == 1) {
        idx[row * nviews + col] = (tok[0] == '*') ? -1 : atoi(tok);
        if (++col == nviews) {
            col = 0;
            if (++row == maxrows)
                break;
        }
    }
    fclose(f);
    return row;
}

double tu_median(double *v, size_t n)
{
    size_t i, j;
    for (i = 1; i < n; i++)
        for (j = i; j > 0 && v[j - 1] > v[j]; j--) {
            double t = v[j];
            v[j] = v[j - 1];
            v[j - 1] = t;
        }
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

double tu_rot_dist(const double A[9], const double B[9])
{
    double d = 0;
    int k;
    for (k = 0; k < 9; k++)
        d = fmax(d, fabs(A[k] - B[k]));
    return d;
}

double tu_vec_dist(const double *a, const double *b)
{
    return sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
                (a[2] - b[2]) * (a[2] - b[2]));
}

void tu_corridor_view(int v, size_t maxp, size_t maxl, double *x, double *X, double *l,
                      double *YZ, size_t *m, size_t *ml)
{
    static int idx[800 * 11], lidx[128 * 11];
    double *p3d, *l3d, *corners, *segs;
    long np, nl3, nc, ns, i;
    char path[128];
    int k;
    p3d = tu_read_data("vgg/corridor/3D/bt.p3d", &np);
    np /= 3;
    l3d = tu_read_data("vgg/corridor/3D/bt.l3d", &nl3);
    nl3 /= 6;
    assert_true(np <= 800 && nl3 <= 128);
    assert_int_equal(tu_read_nview("vgg/corridor/2D/bt.nview-corners", 11, idx, np), np);
    assert_int_equal(tu_read_nview("vgg/corridor/2D/bt.nview-lines", 11, lidx, nl3), nl3);
    snprintf(path, sizeof path, "vgg/corridor/2D/bt.%03d.corners", v);
    corners = tu_read_data(path, &nc);
    snprintf(path, sizeof path, "vgg/corridor/2D/bt.%03d.lines", v);
    segs = tu_read_data(path, &ns);
    *m = *ml = 0;
    for (i = 0; i < np && *m < maxp; i++) {
        int c = idx[i * 11 + v];
        if (c < 0 || 2 * c + 1 >= nc)
            continue;
        for (k = 0; k < 3; k++)
            X[4 * *m + k] = p3d[3 * i + k];
        X[4 * *m + 3] = 1;
        x[3 * *m] = corners[2 * c];
        x[3 * *m + 1] = corners[2 * c + 1];
        x[3 * *m + 2] = 1;
        (*m)++;
    }
    for (i = 0; i < nl3 && *ml < maxl; i++) {
        int c = lidx[i * 11 + v];
        double a[3], b[3];
        if (c < 0 || 4 * c + 3 >= ns)
            continue;
        a[0] = segs[4 * c]; a[1] = segs[4 * c + 1]; a[2] = 1;
        b[0] = segs[4 * c + 2]; b[1] = segs[4 * c + 3]; b[2] = 1;
        po_join_points2(a, b, l + 3 * *ml);
        for (k = 0; k < 3; k++) {
            YZ[8 * *ml + k] = l3d[6 * i + k];
            YZ[8 * *ml + 4 + k] = l3d[6 * i + 3 + k];
        }
        YZ[8 * *ml + 3] = YZ[8 * *ml + 7] = 1;
        (*ml)++;
    }
    free(corners);
    free(segs);
    free(p3d);
    free(l3d);
}
