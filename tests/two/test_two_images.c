/*
 * EN §5.1–5.2: the fundamental matrix (x1ᵀ F x2 = 0, DE (17)). Values are checked another
 * way: F from P against Hartley & Zisserman's F = [e2]× P2 P1⁺ (transposed) computed here
 * independently, epipoles against the camera centres, estimates against the true F of exact
 * synthetic pairs, focal lengths against the K that made the scene.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "porient.h"
#include "testutil.h"

#define NMAX 2000

/* ---- small linear algebra of the test's own (independent of the library) ---- */

static double nrm(const double *v, int n)
{
    double s = 0;
    int i;
    for (i = 0; i < n; i++)
        s += v[i] * v[i];
    return sqrt(s);
}

static double dot3(const double *a, const double *b)
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

static void skew(const double *v, double *S)
{
    S[0] = 0; S[1] = -v[2]; S[2] = v[1];
    S[3] = v[2]; S[4] = 0; S[5] = -v[0];
    S[6] = -v[1]; S[7] = v[0]; S[8] = 0;
}

/* centre of P: the null vector by the signed 3×3 minors of the columns */
static void centre(const double *P, double C[4])
{
    int k, i, j;
    for (k = 0; k < 4; k++) {
        double M[9];
        for (i = 0; i < 3; i++) {
            int c = 0;
            for (j = 0; j < 4; j++)
                if (j != k)
                    M[3 * i + c++] = P[4 * i + j];
        }
        C[k] = ((k % 2) ? -1.0 : 1.0) * tu_det3(M);
    }
}

/* Hartley & Zisserman (9.1): F_hz = [e2]× P2 P1⁺, e2 = P2 C1, P1⁺ = P1ᵀ (P1 P1ᵀ)⁻¹ */
static void hz_fundamental(const double *P1, const double *P2, double Fhz[9])
{
    double C1[4], e2[3], S[9], PPt[9], PPti[9], Pp[12], P2Pp[9];
    int i, j, k;
    centre(P1, C1);
    for (i = 0; i < 3; i++)
        e2[i] = P2[4 * i] * C1[0] + P2[4 * i + 1] * C1[1] + P2[4 * i + 2] * C1[2] +
                P2[4 * i + 3] * C1[3];
    skew(e2, S);
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++) {
            PPt[3 * i + j] = 0;
            for (k = 0; k < 4; k++)
                PPt[3 * i + j] += P1[4 * i + k] * P1[4 * j + k];
        }
    tu_inv3(PPt, PPti);
    for (i = 0; i < 4; i++) /* Pp (4×3) = P1ᵀ PPti */
        for (j = 0; j < 3; j++) {
            Pp[3 * i + j] = 0;
            for (k = 0; k < 3; k++)
                Pp[3 * i + j] += P1[4 * k + i] * PPti[3 * k + j];
        }
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++) {
            P2Pp[3 * i + j] = 0;
            for (k = 0; k < 4; k++)
                P2Pp[3 * i + j] += P2[4 * i + k] * Pp[3 * k + j];
        }
    tu_mat3_mul(S, P2Pp, Fhz);
}

/* ---- scenes ---- */

typedef struct pair {
    double K1[9], R1[9], X01[3], K2[9], R2[9], X02[3], P1[12], P2[12];
    size_t n;
    double X[4 * NMAX], x1[3 * NMAX], x2[3 * NMAX];
} pair;

enum motion { GENERIC, FORWARD, SIDEWAYS };

static pair S; /* large: static, one scene at a time */

static void make_pair(unsigned long long seed, enum motion mo, size_t n, double sigma,
                      int simple_K)
{
    tu_rng r;
    double c[3] = {0, 0, 0}, h[3] = {1, 1, 1}, t1[3] = {0, 0, 0}, t2[3] = {0, 0, 0};
    tu_seed(&r, seed);
    S.n = n;
    tu_random_K(&r, S.K1);
    tu_random_K(&r, S.K2);
    if (simple_K) { /* zero skew, unit aspect: the model of Bougnoux's formula */
        S.K1[1] = 0;
        S.K1[4] = S.K1[0];
        S.K2[1] = 0;
        S.K2[4] = S.K2[0];
    }
    if (mo == GENERIC) {
        double a = tu_uniform(&r, 0, 6.283), b = a + tu_uniform(&r, 0.3, 0.9);
        S.X01[0] = 6 * cos(a); S.X01[1] = 6 * sin(a); S.X01[2] = tu_uniform(&r, -1, 2);
        S.X02[0] = 6 * cos(b); S.X02[1] = 6 * sin(b); S.X02[2] = tu_uniform(&r, -1, 2);
        t1[0] = tu_uniform(&r, -0.3, 0.3);
        t2[1] = tu_uniform(&r, -0.3, 0.3);
    } else if (mo == FORWARD) { /* camera 2 moved along camera 1's axis: epipoles central */
        S.X01[0] = 0.05; S.X01[1] = 0; S.X01[2] = -6;
        S.X02[0] = 0.05; S.X02[1] = 0.02; S.X02[2] = -4.5;
        t1[0] = t1[1] = 0.0;
        t2[0] = 0.1;
    } else { /* nearly pure sideways motion, nearly parallel axes: epipoles far away */
        S.X01[0] = -0.4; S.X01[1] = 0; S.X01[2] = -6;
        S.X02[0] = 0.4; S.X02[1] = 0.01; S.X02[2] = -6;
        t1[0] = -0.4;
        t2[0] = 0.4;
        t2[1] = 0.02;
        t2[2] = 0.0;
        t1[2] = 0.0;
    }
    tu_look_at(S.X01, t1, tu_uniform(&r, -0.2, 0.2), S.R1);
    tu_look_at(S.X02, t2, tu_uniform(&r, -0.2, 0.2), S.R2);
    tu_compose(S.K1, S.R1, S.X01, S.P1);
    tu_compose(S.K2, S.R2, S.X02, S.P2);
    tu_random_points(&r, n, c, h, S.X);
    tu_project(S.P1, n, S.X, sigma, &r, S.x1);
    tu_project(S.P2, n, S.X, sigma, &r, S.x2);
}

static void true_F(double F[9])
{
    double Fhz[9];
    hz_fundamental(S.P1, S.P2, Fhz);
    tu_mat3_transpose(Fhz, F);
}

/* largest symmetric epipolar distance over the scene's correspondences (pixels) */
static double max_epi_dist(const double F[9], size_t n, const double *x1, const double *x2)
{
    double m = 0, d;
    size_t i;
    for (i = 0; i < n; i++) {
        assert_int_equal(po_symmetric_epipolar_distance(F, x1 + 3 * i, x2 + 3 * i, &d), PO_OK);
        if (d > m)
            m = d;
    }
    return m;
}

/* ---- §5.1 ---- */

static void f_from_projections_is_hz_transposed(void **state)
{
    double F[9], Ft[9];
    int m;
    unsigned long long s;
    (void)state;
    for (m = 0; m < 3; m++)
        for (s = 1; s <= 20; s++) {
            make_pair(100 * (unsigned long long)m + s, (enum motion)m, 20, 0, 0);
            assert_int_equal(po_fundamental_from_projections(S.P1, S.P2, F), PO_OK);
            true_F(Ft);
            assert_up_to_scale(F, Ft, 9, 1e-12);
            assert_near(nrm(F, 9), 1.0, 1e-14);
            /* DE (17) on the projected points */
            assert_true(max_epi_dist(F, S.n, S.x1, S.x2) < 1e-9);
        }
}

static void f_from_orientation_matches_projections(void **state)
{
    double F[9], G[9], T[3];
    int m, i;
    unsigned long long s;
    (void)state;
    for (m = 0; m < 3; m++)
        for (s = 1; s <= 10; s++) {
            make_pair(200 * (unsigned long long)m + s, (enum motion)m, 8, 0, 0);
            /* EN (3) with P1 = K1 R1 [I | −X01]: only the base T = X02 − X01 matters */
            for (i = 0; i < 3; i++)
                T[i] = S.X02[i] - S.X01[i];
            assert_int_equal(po_fundamental_from_orientation(S.K1, S.R1, S.K2, S.R2, T, F),
                             PO_OK);
            assert_int_equal(po_fundamental_from_projections(S.P1, S.P2, G), PO_OK);
            assert_up_to_scale(F, G, 9, 1e-12);
        }
    {
        double Z[3] = {0, 0, 0}, Kbad[9] = {1, 0, 0, 0, 1, 0, 0, 0, 0};
        T[0] = 1; T[1] = 0; T[2] = 0;
        assert_int_equal(po_fundamental_from_orientation(S.K1, S.R1, S.K2, S.R2, Z, F),
                         PO_EDEGENERATE);
        assert_int_equal(po_fundamental_from_orientation(Kbad, S.R1, S.K2, S.R2, T, F),
                         PO_EDEGENERATE);
        assert_int_equal(po_fundamental_from_orientation(NULL, S.R1, S.K2, S.R2, T, F),
                         PO_EINVAL);
        assert_int_equal(po_fundamental_from_orientation(S.K1, S.R1, S.K2, S.R2, T, NULL),
                         PO_EINVAL);
        T[1] = NAN;
        assert_int_equal(po_fundamental_from_orientation(S.K1, S.R1, S.K2, S.R2, T, F),
                         PO_ENONFINITE);
    }
}

static void epipoles_and_lines(void **state)
{
    double F[9], e1[3], e2[3], p1[3], p2[3], l[3], C1[4], C2[4], Pe[3];
    int m, i;
    unsigned long long s;
    (void)state;
    for (m = 0; m < 3; m++)
        for (s = 1; s <= 10; s++) {
            make_pair(300 * (unsigned long long)m + s, (enum motion)m, 10, 0, 0);
            assert_int_equal(po_fundamental_from_projections(S.P1, S.P2, F), PO_OK);
            assert_int_equal(po_epipoles_from_fundamental(F, e1, e2), PO_OK);
            assert_int_equal(po_epipoles_from_projections(S.P1, S.P2, p1, p2), PO_OK);
            /* the images of the centres, computed here from the centres */
            centre(S.P1, C1);
            centre(S.P2, C2);
            for (i = 0; i < 3; i++)
                Pe[i] = S.P1[4 * i] * C2[0] + S.P1[4 * i + 1] * C2[1] +
                        S.P1[4 * i + 2] * C2[2] + S.P1[4 * i + 3] * C2[3];
            assert_up_to_scale(p1, Pe, 3, 1e-12);
            assert_up_to_scale(e1, Pe, 3, 1e-9);
            for (i = 0; i < 3; i++)
                Pe[i] = S.P2[4 * i] * C1[0] + S.P2[4 * i + 1] * C1[1] +
                        S.P2[4 * i + 2] * C1[2] + S.P2[4 * i + 3] * C1[3];
            assert_up_to_scale(p2, Pe, 3, 1e-12);
            assert_up_to_scale(e2, Pe, 3, 1e-9);
            assert_true(e1[2] >= 0 && e2[2] >= 0);
            /* every epipolar line passes through the epipole and the corresponding point */
            for (i = 0; i < 10; i++) {
                assert_int_equal(po_epipolar_line1(F, S.x2 + 3 * i, l), PO_OK);
                assert_near(dot3(l, e1) / nrm(l, 3), 0, 1e-10);
                assert_near(dot3(l, S.x1 + 3 * i) / nrm(l, 2), 0, 1e-8); /* pixels */
                assert_int_equal(po_epipolar_line2(F, S.x1 + 3 * i, l), PO_OK);
                assert_near(dot3(l, e2) / nrm(l, 3), 0, 1e-10);
                assert_near(dot3(l, S.x2 + 3 * i) / nrm(l, 2), 0, 1e-8);
            }
        }
    {
        double R1[9] = {1, 2, 0, 2, 4, 0, 0, 0, 0}, bad[9]; /* rank 1 */
        memcpy(bad, F, sizeof bad);
        assert_int_equal(po_epipoles_from_fundamental(R1, e1, e2), PO_EDEGENERATE);
        assert_int_equal(po_epipoles_from_fundamental(F, NULL, e2), PO_OK);
        assert_int_equal(po_epipoles_from_fundamental(NULL, e1, e2), PO_EINVAL);
        bad[4] = INFINITY;
        assert_int_equal(po_epipoles_from_fundamental(bad, e1, e2), PO_ENONFINITE);
        assert_int_equal(po_epipolar_line1(bad, S.x2, l), PO_ENONFINITE);
        assert_int_equal(po_epipolar_line2(bad, S.x1, l), PO_ENONFINITE);
        assert_int_equal(po_epipolar_line1(F, NULL, l), PO_EINVAL);
        assert_int_equal(po_epipolar_line2(F, S.x1, NULL), PO_EINVAL);
        /* equal centres */
        assert_int_equal(po_epipoles_from_projections(S.P1, S.P1, p1, p2), PO_EDEGENERATE);
        assert_int_equal(po_fundamental_from_projections(S.P1, S.P1, F), PO_EDEGENERATE);
        assert_int_equal(po_epipoles_from_projections(S.P1, NULL, p1, p2), PO_EINVAL);
        assert_int_equal(po_fundamental_from_projections(NULL, S.P2, F), PO_EINVAL);
        {
            double Pb[12];
            memcpy(Pb, S.P2, sizeof Pb);
            Pb[7] = NAN;
            assert_int_equal(po_fundamental_from_projections(S.P1, Pb, F), PO_ENONFINITE);
            assert_int_equal(po_epipoles_from_projections(Pb, S.P2, p1, p2), PO_ENONFINITE);
        }
    }
}

static void canonical_cameras(void **state)
{
    double F[9], P1[12], P2[12], G[9];
    int m;
    unsigned long long s;
    (void)state;
    for (m = 0; m < 3; m++)
        for (s = 1; s <= 10; s++) {
            make_pair(400 * (unsigned long long)m + s, (enum motion)m, 8, 0, 0);
            assert_int_equal(po_fundamental_from_projections(S.P1, S.P2, F), PO_OK);
            assert_int_equal(po_cameras_from_fundamental(F, P1, P2), PO_OK);
            assert_near(P1[0], 1, 0); assert_near(P1[5], 1, 0); assert_near(P1[10], 1, 0);
            assert_near(P1[3] + P1[7] + P1[11] + P1[1] + P1[4] + P1[8], 0, 0);
            assert_int_equal(po_fundamental_from_projections(P1, P2, G), PO_OK);
            assert_up_to_scale(G, F, 9, 1e-10);
        }
    {
        double R1[9] = {1, 0, 0, 0, 0, 0, 0, 0, 0};
        assert_int_equal(po_cameras_from_fundamental(R1, P1, P2), PO_EDEGENERATE);
        assert_int_equal(po_cameras_from_fundamental(NULL, P1, P2), PO_EINVAL);
        assert_int_equal(po_cameras_from_fundamental(F, NULL, P2), PO_OK);
        F[0] = NAN;
        assert_int_equal(po_cameras_from_fundamental(F, P1, P2), PO_ENONFINITE);
    }
}

static void residual_distances(void **state)
{
    /* F of a pure x-translation with K = I: x1ᵀ S(e_x) x2 = 0 ⇔ y1 = y2 (rectified pair).
     * The epipolar lines are horizontal: d1 = |y1 − y2| = d2, Sampson = |y1 − y2| / √2. */
    double F[9] = {0, 0, 0, 0, 0, -1, 0, 1, 0};
    double x1[3] = {10, 20, 1}, x2[3] = {-7, 23, 1}, d, x1h[3] = {20, 40, 2};
    double xinf[3] = {1, 2, 0};
    (void)state;
    assert_int_equal(po_symmetric_epipolar_distance(F, x1, x2, &d), PO_OK);
    assert_near(d, 3 * sqrt(2.0), 1e-12);
    assert_int_equal(po_sampson_distance(F, x1, x2, &d), PO_OK);
    assert_near(d, 3 / sqrt(2.0), 1e-12);
    /* homogeneous scale does not matter */
    assert_int_equal(po_sampson_distance(F, x1h, x2, &d), PO_OK);
    assert_near(d, 3 / sqrt(2.0), 1e-12);
    /* a general F (scene): Sampson ≤ symmetric distance, both ~0 on exact points */
    make_pair(7, GENERIC, 50, 0.5, 0);
    {
        double G[9], ds;
        size_t i;
        assert_int_equal(po_fundamental_from_projections(S.P1, S.P2, G), PO_OK);
        for (i = 0; i < S.n; i++) {
            assert_int_equal(po_sampson_distance(G, S.x1 + 3 * i, S.x2 + 3 * i, &d), PO_OK);
            assert_int_equal(
                po_symmetric_epipolar_distance(G, S.x1 + 3 * i, S.x2 + 3 * i, &ds), PO_OK);
            assert_true(d <= ds + 1e-12);
            assert_true(ds < 10);
        }
    }
    assert_int_equal(po_sampson_distance(F, xinf, x2, &d), PO_EDEGENERATE);
    assert_int_equal(po_symmetric_epipolar_distance(F, x1, xinf, &d), PO_EDEGENERATE);
    assert_int_equal(po_sampson_distance(NULL, x1, x2, &d), PO_EINVAL);
    assert_int_equal(po_symmetric_epipolar_distance(F, x1, x2, NULL), PO_EINVAL);
    {
        double Z[9] = {0};
        assert_int_equal(po_sampson_distance(Z, x1, x2, &d), PO_EDEGENERATE);
        assert_int_equal(po_symmetric_epipolar_distance(Z, x1, x2, &d), PO_EDEGENERATE);
    }
    x1[0] = NAN;
    assert_int_equal(po_sampson_distance(F, x1, x2, &d), PO_ENONFINITE);
    assert_int_equal(po_symmetric_epipolar_distance(F, x1, x2, &d), PO_ENONFINITE);
}

/* ---- §5.2 ---- */

static void eight_point_exact(void **state)
{
    static const size_t ns[4] = {8, 9, 100, 2000};
    double F[9], Ft[9];
    int m, k;
    unsigned long long s;
    (void)state;
    for (m = 0; m < 3; m++)
        for (k = 0; k < 4; k++)
            for (s = 1; s <= (k == 3 ? 2u : 10u); s++) {
                make_pair(500 * (unsigned long long)m + 10 * (unsigned long long)k + s,
                          (enum motion)m, ns[k], 0, 0);
                assert_int_equal(po_fundamental_8pt(S.n, S.x1, S.x2, F), PO_OK);
                true_F(Ft);
                assert_up_to_scale(F, Ft, 9, 1e-9);
                assert_near(nrm(F, 9), 1, 1e-14);
                assert_near(tu_det3(F), 0, 1e-15);
                assert_true(max_epi_dist(F, S.n, S.x1, S.x2) < 1e-6);
            }
    /* homogeneous input: any nonzero scale of each point (either sign) gives the same F */
    {
        double G[9];
        size_t i;
        make_pair(599, GENERIC, 50, 0.3, 0);
        assert_int_equal(po_fundamental_8pt(S.n, S.x1, S.x2, F), PO_OK);
        for (i = 0; i < S.n; i++) {
            double w1 = (i % 3 == 0) ? -2.5 : 0.01 * (double)(i + 1), w2 = 1.0 + (double)i;
            int c;
            for (c = 0; c < 3; c++) {
                S.x1[3 * i + c] *= w1;
                S.x2[3 * i + c] *= w2;
            }
        }
        assert_int_equal(po_fundamental_8pt(S.n, S.x1, S.x2, G), PO_OK);
        assert_vec_near(G, F, 9, 1e-12);
    }
}

static void eight_point_noisy(void **state)
{
    /* the estimate's residuals are of the order of the noise, and the true F's residual
     * RMS is not much lower than the estimate's (the estimate fits the noise a little) */
    double F[9], Ft[9], d, se = 0, st = 0;
    size_t i;
    (void)state;
    make_pair(31, GENERIC, 200, 1.0, 0);
    assert_int_equal(po_fundamental_8pt(S.n, S.x1, S.x2, F), PO_OK);
    true_F(Ft);
    for (i = 0; i < S.n; i++) {
        assert_int_equal(po_sampson_distance(F, S.x1 + 3 * i, S.x2 + 3 * i, &d), PO_OK);
        se += d * d;
        assert_int_equal(po_sampson_distance(Ft, S.x1 + 3 * i, S.x2 + 3 * i, &d), PO_OK);
        st += d * d;
    }
    se = sqrt(se / (double)S.n);
    st = sqrt(st / (double)S.n);
    assert_true(se < st);      /* least squares fits the data better than the truth */
    assert_true(se > 0.5 * st); /* … but not absurdly (7 parameters against 200 points) */
    assert_true(st > 0.7 && st < 1.3); /* σ = 1 px in all four coordinates */
}

static void eight_point_degenerate(void **state)
{
    double F[9] = {0}, keep[9], x1[3 * 16], x2[3 * 16];
    size_t i;
    (void)state;
    memcpy(keep, F, sizeof F);
    /* all points on a plane: the system has rank 6 */
    make_pair(41, GENERIC, 30, 0, 0);
    for (i = 0; i < S.n; i++)
        S.X[4 * i + 2] = 0.3 * S.X[4 * i] - 0.2 * S.X[4 * i + 1] + 0.1;
    tu_project(S.P1, S.n, S.X, 0, NULL, S.x1);
    tu_project(S.P2, S.n, S.X, 0, NULL, S.x2);
    assert_int_equal(po_fundamental_8pt(S.n, S.x1, S.x2, F), PO_EDEGENERATE);
    assert_memory_equal(F, keep, sizeof F);
    /* only four distinct correspondences, each repeated */
    make_pair(42, GENERIC, 16, 0, 0);
    for (i = 0; i < 16; i++) {
        memcpy(x1 + 3 * i, S.x1 + 3 * (i % 4), 3 * sizeof(double));
        memcpy(x2 + 3 * i, S.x2 + 3 * (i % 4), 3 * sizeof(double));
    }
    assert_int_equal(po_fundamental_8pt(16, x1, x2, F), PO_EDEGENERATE);
    /* collinear points in both images (points on a 3D line) */
    for (i = 0; i < 16; i++) {
        double t = (double)i / 15.0, X[4] = {-1 + 2 * t, 0.5 - t, 0.2 + 0.3 * t, 1};
        tu_project(S.P1, 1, X, 0, NULL, x1 + 3 * i);
        tu_project(S.P2, 1, X, 0, NULL, x2 + 3 * i);
    }
    assert_int_equal(po_fundamental_8pt(16, x1, x2, F), PO_EDEGENERATE);
    /* pure rotation (equal centres): x2 ≅ H x1, F is undetermined */
    make_pair(44, GENERIC, 30, 0, 0);
    memcpy(S.X02, S.X01, sizeof S.X01);
    tu_compose(S.K2, S.R2, S.X02, S.P2);
    tu_project(S.P2, S.n, S.X, 0, NULL, S.x2);
    assert_int_equal(po_fundamental_8pt(S.n, S.x1, S.x2, F), PO_EDEGENERATE);
    make_pair(42, GENERIC, 16, 0, 0);
    /* all points of an image coincide */
    for (i = 0; i < 16; i++)
        memcpy(x1 + 3 * i, S.x1, 3 * sizeof(double));
    assert_int_equal(po_fundamental_8pt(16, x1, S.x2, F), PO_EDEGENERATE);
    /* bad input */
    make_pair(43, GENERIC, 20, 0.1, 0);
    assert_int_equal(po_fundamental_8pt(7, S.x1, S.x2, F), PO_ETOOFEW);
    assert_int_equal(po_fundamental_8pt(0, S.x1, S.x2, F), PO_ETOOFEW);
    assert_int_equal(po_fundamental_8pt(20, NULL, S.x2, F), PO_EINVAL);
    assert_int_equal(po_fundamental_8pt(20, S.x1, NULL, F), PO_EINVAL);
    assert_int_equal(po_fundamental_8pt(20, S.x1, S.x2, NULL), PO_EINVAL);
    S.x2[3 * 5 + 1] = NAN;
    assert_int_equal(po_fundamental_8pt(20, S.x1, S.x2, F), PO_ENONFINITE);
    S.x2[3 * 5 + 1] = -INFINITY;
    assert_int_equal(po_fundamental_8pt(20, S.x1, S.x2, F), PO_ENONFINITE);
    S.x2[3 * 5 + 1] = 1;
    S.x2[3 * 5 + 2] = 0; /* a point at infinity */
    assert_int_equal(po_fundamental_8pt(20, S.x1, S.x2, F), PO_EDEGENERATE);
    assert_memory_equal(F, keep, sizeof F);
}

/* ---- one correspondence far from the others (issue 12 §2: normal equations) ---- */

/* RMS Sampson distance (pixels) of the correspondences under F (defined below) */

/* the scene's last correspondence replaced by one `far` times farther out (testutil) */
static void far_correspondence(double far, int which, double angle)
{
    double F[9];
    true_F(F);
    tu_far_correspondence(S.n, S.x1, S.x2, F, far, which, angle);
}

/*
 * Issue 12 §2: exact data with one correspondence 10…10⁴ times farther out than the rest,
 * in image 1 or in image 2. The normal equations square the condition number: before,
 * po_fundamental_8pt had a Sampson RMS up to 10⁷ times that of an SVD of the same
 * conditioned system here. Now at most 10 times (plus 1e-11 px, the rounding of F in
 * pixels). (Far in both images, where it returned PO_EDEGENERATE, is in test_two_images.py:
 * against this one-sided Jacobi, more accurate than a QR-based SVD on such graded rows, it
 * reaches 30 times; against LAPACK's SVD, once.)
 */
static void eight_point_far_point(void **state)
{
    double F[9], Fr[9];
    int which, k;
    unsigned long long seed;
    (void)state;
    for (which = 1; which <= 2; which++)
        for (k = 1; k <= 4; k++)
            for (seed = 1; seed <= 6; seed++) {
                double far = pow(10.0, k), est, ref, eps_floor;
                make_pair(900 + seed, GENERIC, 20, 0, 0);
                far_correspondence(far, which, 0.7 * (double)seed);
                assert_int_equal(po_fundamental_8pt(S.n, S.x1, S.x2, F), PO_OK);
                tu_svd_8pt(S.n, S.x1, S.x2, Fr);
                est = tu_sampson_rms(F, S.n, S.x1, S.x2);
                ref = tu_sampson_rms(Fr, S.n, S.x1, S.x2);
                eps_floor = 1e-11 + 1e-15 * fmax(tu_absmax(S.x1, 3 * S.n), tu_absmax(S.x2, 3 * S.n));
                if (getenv("PORIENT_TEST_VERBOSE") || !(est <= 10.0 * ref + eps_floor))
                    print_message("far %g in image(s) %d, seed %llu: Sampson RMS %.3g, SVD %.3g\n",
                                  far, which, seed, est, ref);
                assert_true(est <= 10.0 * ref + eps_floor);
            }
}

static void seven_point_exact(void **state)
{
    double F[27], Ft[9], keep[27];
    int m, nsol, k, found;
    unsigned long long s;
    (void)state;
    for (m = 0; m < 3; m++)
        for (s = 1; s <= 30; s++) {
            make_pair(600 * (unsigned long long)m + s, (enum motion)m, 7, 0, 0);
            nsol = -1;
            assert_int_equal(po_fundamental_7pt(S.x1, S.x2, F, &nsol), PO_OK);
            assert_true(nsol == 1 || nsol == 3);
            true_F(Ft);
            found = 0;
            for (k = 0; k < nsol; k++) {
                /* every root satisfies all seven constraints */
                assert_true(max_epi_dist(F + 9 * k, 7, S.x1, S.x2) < 1e-6);
                assert_near(nrm(F + 9 * k, 9), 1, 1e-14);
                assert_near(tu_det3(F + 9 * k), 0, 1e-12);
                if (tu_scale_free_dist(F + 9 * k, Ft, 9) < 1e-8)
                    found++;
            }
            assert_int_equal(found, 1);
        }
    /* bad input */
    memset(keep, 0, sizeof keep);
    memcpy(F, keep, sizeof F);
    assert_int_equal(po_fundamental_7pt(NULL, S.x2, F, &nsol), PO_EINVAL);
    assert_int_equal(po_fundamental_7pt(S.x1, S.x2, NULL, &nsol), PO_EINVAL);
    assert_int_equal(po_fundamental_7pt(S.x1, S.x2, F, NULL), PO_EINVAL);
    S.x1[4] = NAN;
    assert_int_equal(po_fundamental_7pt(S.x1, S.x2, F, &nsol), PO_ENONFINITE);
    /* repeated points: rank < 7 */
    memcpy(S.x1 + 3, S.x1, 3 * sizeof(double));
    memcpy(S.x2 + 3, S.x2, 3 * sizeof(double));
    assert_int_equal(po_fundamental_7pt(S.x1, S.x2, F, &nsol), PO_EDEGENERATE);
    /* coplanar scene points */
    make_pair(650, GENERIC, 7, 0, 0);
    for (k = 0; k < 7; k++)
        S.X[4 * k + 2] = 0.2 * S.X[4 * k] + 0.1 * S.X[4 * k + 1];
    tu_project(S.P1, 7, S.X, 0, NULL, S.x1);
    tu_project(S.P2, 7, S.X, 0, NULL, S.x2);
    assert_int_equal(po_fundamental_7pt(S.x1, S.x2, F, &nsol), PO_EDEGENERATE);
    assert_memory_equal(F, keep, sizeof F);
}

/* Chum, Werner & Matas' oriented epipolar constraint, written independently of the
 * library's: with e1ᵀ F = 0, (e1 × x1) · (F x2) has one sign for all n correspondences
 * (points dehomogenised to w = 1: the sign needs the cameras' positive depths) */
static int oriented(const double F[9], size_t n, const double *x1, const double *x2)
{
    double e1[3], e2[3];
    int sgn = 0;
    size_t i;
    assert_int_equal(po_epipoles_from_fundamental(F, e1, e2), PO_OK);
    for (i = 0; i < n; i++) {
        double a[3], b[3], l[3], m[3], d;
        int k;
        for (k = 0; k < 3; k++) {
            a[k] = x1[3 * i + k] / x1[3 * i + 2];
            b[k] = x2[3 * i + k] / x2[3 * i + 2];
        }
        l[0] = e1[1] * a[2] - e1[2] * a[1];
        l[1] = e1[2] * a[0] - e1[0] * a[2];
        l[2] = e1[0] * a[1] - e1[1] * a[0];
        for (k = 0; k < 3; k++)
            m[k] = dot3(F + 3 * k, b);
        d = dot3(l, m);
        if (sgn == 0)
            sgn = d > 0 ? 1 : -1;
        else if ((d > 0 ? 1 : -1) != sgn)
            return 0;
    }
    return 1;
}

/* The one 7-point core serves po_fundamental_7pt (every root, points conditioned over the
 * seven) and po_ransac_fundamental (conditioned over all points, roots violating the
 * oriented epipolar constraint pruned). On seven exact correspondences every root has all
 * seven as inliers, so the robust estimate must be one of po_fundamental_7pt's roots (both
 * paths agree), and, pruned, one satisfying the oriented constraint: the true F. */
static void seven_point_paths_agree(void **state)
{
    double F[27], Fr[9], Ft[9];
    po_robust_options opt;
    int m, nsol, k, pruned = 0;
    unsigned long long s;
    (void)state;
    po_robust_options_init(&opt);
#ifdef PORIENT_NO_MALLOC
    {
        /* without an allocator the robust run needs caller memory */
        static unsigned char ws[1 << 16];
        opt.workspace = ws;
        opt.workspace_size = sizeof ws;
        assert_true(po_robust_workspace_size(NULL, 7) <= sizeof ws);
    }
#endif
    for (m = 0; m < 3; m++)
        for (s = 1; s <= 30; s++) {
            int match = -1, good = 0;
            make_pair(900 * (unsigned long long)m + s, (enum motion)m, 7, 0, 0);
            assert_int_equal(po_fundamental_7pt(S.x1, S.x2, F, &nsol), PO_OK);
            true_F(Ft);
            for (k = 0; k < nsol; k++) {
                int o = oriented(F + 9 * k, 7, S.x1, S.x2);
                if (tu_scale_free_dist(F + 9 * k, Ft, 9) < 1e-8)
                    assert_true(o); /* the true F: the points are in front of both cameras */
                good += o;
            }
            pruned += nsol - good;
            assert_int_equal(po_ransac_fundamental(7, S.x1, S.x2, &opt, Fr, NULL, NULL), PO_OK);
            for (k = 0; k < nsol; k++)
                if (tu_scale_free_dist(F + 9 * k, Fr, 9) < 1e-8)
                    match = k;
            assert_true(match >= 0);
            assert_true(oriented(F + 9 * match, 7, S.x1, S.x2));
            if (good == 1) /* the only oriented root is the true one */
                assert_true(tu_scale_free_dist(Fr, Ft, 9) < 1e-8);
        }
    /* the pruning was exercised: roots violating the constraint occurred */
    assert_true(pruned > 10);
}

static void focal_lengths(void **state)
{
    double F[9], f1, f2, pp1[2], pp2[2];
    int m;
    unsigned long long s;
    (void)state;
    for (m = 0; m < 2; m++) /* generic and forward motion (the axes must not meet) */
        for (s = 1; s <= 20; s++) {
            make_pair(700 * (unsigned long long)m + s, (enum motion)m, 8, 0, 1);
            pp1[0] = S.K1[2]; pp1[1] = S.K1[5];
            pp2[0] = S.K2[2]; pp2[1] = S.K2[5];
            assert_int_equal(po_fundamental_from_projections(S.P1, S.P2, F), PO_OK);
            assert_int_equal(po_focal_lengths_from_fundamental(F, pp1, pp2, &f1, &f2), PO_OK);
            assert_rel(f1, S.K1[0], 1e-6);
            assert_rel(f2, S.K2[0], 1e-6);
        }
    /* critical: both optical axes through the same object point (coplanar with the base) */
    {
        double X01[3] = {5, 1, 0.5}, X02[3] = {1, 5, -0.5}, O[3] = {0, 0, 0};
        tu_look_at(X01, O, 0.1, S.R1);
        tu_look_at(X02, O, -0.1, S.R2);
        tu_compose(S.K1, S.R1, X01, S.P1);
        tu_compose(S.K2, S.R2, X02, S.P2);
        assert_int_equal(po_fundamental_from_projections(S.P1, S.P2, F), PO_OK);
        f1 = f2 = -1;
        assert_int_equal(po_focal_lengths_from_fundamental(F, pp1, pp2, &f1, &f2),
                         PO_EDEGENERATE);
        assert_true(f1 == -1 && f2 == -1);
    }
    /* critical: parallel optical axes (pure sideways motion, equal rotations) */
    {
        double X01[3] = {-0.5, 0, -6}, X02[3] = {0.5, 0.1, -6}, t1[3] = {-0.5, 0, 0};
        tu_look_at(X01, t1, 0.0, S.R1);
        tu_compose(S.K1, S.R1, X01, S.P1);
        tu_compose(S.K2, S.R1, X02, S.P2);
        assert_int_equal(po_fundamental_from_projections(S.P1, S.P2, F), PO_OK);
        assert_int_equal(po_focal_lengths_from_fundamental(F, pp1, pp2, &f1, &f2),
                         PO_EDEGENERATE);
    }
    assert_int_equal(po_focal_lengths_from_fundamental(NULL, pp1, pp2, &f1, &f2), PO_EINVAL);
    assert_int_equal(po_focal_lengths_from_fundamental(F, pp1, pp2, NULL, &f2), PO_EINVAL);
    pp2[1] = INFINITY;
    assert_int_equal(po_focal_lengths_from_fundamental(F, pp1, pp2, &f1, &f2), PO_ENONFINITE);
}

/* ---- real data: VGG Model House and Corridor ---- */


/* every pair of views i, i+1 and i, i+2: the 8-point F fits the measured corners about as
 * well as the F of the given (bundle-adjusted) cameras, measured by the Sampson RMS */
static void vgg_set(const char *dir, const char *prefix, int nviews, double *worst_ratio)
{
    char rel[128];
    double *track, *P[12], *C[12];
    long nt, nc[12];
    int v, i, j, ncol = nviews;
    size_t rows, r;
    snprintf(rel, sizeof rel, "vgg/%s/2D/%snview-corners", dir, prefix);
    nt = tu_read_doubles(tu_data_path(rel), &track);
    assert_true(nt > 0 && nt % ncol == 0);
    rows = (size_t)nt / (size_t)ncol;
    for (v = 0; v < nviews; v++) {
        long np;
        snprintf(rel, sizeof rel, "vgg/%s/3D/%s%03d.P", dir, prefix, v);
        np = tu_read_doubles(tu_data_path(rel), &P[v]);
        assert_int_equal(np, 12);
        snprintf(rel, sizeof rel, "vgg/%s/2D/%s%03d.corners", dir, prefix, v);
        nc[v] = tu_read_doubles(tu_data_path(rel), &C[v]);
        assert_true(nc[v] > 0 && nc[v] % 2 == 0);
    }
    for (i = 0; i + 1 < nviews; i++)
        for (j = i + 1; j <= i + 2 && j < nviews; j++) {
            double F[9], Fp[9], ours, given;
            size_t n = 0;
            for (r = 0; r < rows; r++) {
                long a = (long)track[r * (size_t)ncol + (size_t)i];
                long b = (long)track[r * (size_t)ncol + (size_t)j];
                if (a < 0 || b < 0)
                    continue;
                assert_true(2 * a < nc[i] && 2 * b < nc[j] && n < NMAX);
                S.x1[3 * n] = C[i][2 * a];
                S.x1[3 * n + 1] = C[i][2 * a + 1];
                S.x1[3 * n + 2] = 1;
                S.x2[3 * n] = C[j][2 * b];
                S.x2[3 * n + 1] = C[j][2 * b + 1];
                S.x2[3 * n + 2] = 1;
                n++;
            }
            if (n < 30)
                continue;
            assert_int_equal(po_fundamental_8pt(n, S.x1, S.x2, F), PO_OK);
            assert_int_equal(po_fundamental_from_projections(P[i], P[j], Fp), PO_OK);
            ours = tu_sampson_rms(F, n, S.x1, S.x2);
            given = tu_sampson_rms(Fp, n, S.x1, S.x2);
            assert_true(given < 0.7);
            assert_true(ours < 1.15 * given && ours > 0.85 * given);
            if (ours / given > *worst_ratio)
                *worst_ratio = ours / given;
        }
    for (v = 0; v < nviews; v++) {
        free(P[v]);
        free(C[v]);
    }
    free(track);
}

static void real_data_vgg(void **state)
{
    double worst = 0;
    (void)state;
    vgg_set("model_house", "house.", 10, &worst);
    vgg_set("corridor", "bt.", 11, &worst);
    assert_true(worst > 0.9); /* the pairs were actually compared */
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(f_from_projections_is_hz_transposed),
        cmocka_unit_test(f_from_orientation_matches_projections),
        cmocka_unit_test(epipoles_and_lines),
        cmocka_unit_test(canonical_cameras),
        cmocka_unit_test(residual_distances),
        cmocka_unit_test(eight_point_exact),
        cmocka_unit_test(eight_point_noisy),
        cmocka_unit_test(eight_point_degenerate),
        cmocka_unit_test(eight_point_far_point),
        cmocka_unit_test(seven_point_exact),
        cmocka_unit_test(seven_point_paths_agree),
        cmocka_unit_test(focal_lengths),
        cmocka_unit_test(real_data_vgg),
    };
    return cmocka_run_group_tests_name("two_images", tests, NULL, NULL);
}
