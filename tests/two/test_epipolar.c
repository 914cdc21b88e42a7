/*
 * Two images, EN §5.1 / DE §4.1: F from projections and orientations, epipoles, epipolar
 * lines, canonical cameras, Sampson and symmetric distances (src/two/epipolar.c).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "porient.h"
#include "testutil.h"
#include "two_fixtures.h"

static void f_from_projections_is_hz_transposed(void **state)
{
    double F[9], Ft[9];
    int m;
    unsigned long long s;
    (void)state;
    for (m = 0; m < 3; m++)
        for (s = 1; s <= 20; s++) {
            make_pair(100 * (unsigned long long)m + s, (enum motion)m, 20, 0, 0);
            assert_int_equal(po_fundamental_from_projections(g_pair.P1, g_pair.P2, F), PO_OK);
            true_F(Ft);
            assert_up_to_scale(F, Ft, 9, 1e-12);
            assert_near(nrm(F, 9), 1.0, 1e-14);
            /* DE (17) on the projected points */
            assert_true(max_epi_dist(F, g_pair.n, g_pair.x1, g_pair.x2) < 1e-9);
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
                T[i] = g_pair.X02[i] - g_pair.X01[i];
            assert_int_equal(po_fundamental_from_orientation(g_pair.K1, g_pair.R1, g_pair.K2, g_pair.R2, T, F),
                             PO_OK);
            assert_int_equal(po_fundamental_from_projections(g_pair.P1, g_pair.P2, G), PO_OK);
            assert_up_to_scale(F, G, 9, 1e-12);
        }
    {
        double Z[3] = {0, 0, 0}, Kbad[9] = {1, 0, 0, 0, 1, 0, 0, 0, 0};
        T[0] = 1; T[1] = 0; T[2] = 0;
        assert_int_equal(po_fundamental_from_orientation(g_pair.K1, g_pair.R1, g_pair.K2, g_pair.R2, Z, F),
                         PO_EDEGENERATE);
        assert_int_equal(po_fundamental_from_orientation(Kbad, g_pair.R1, g_pair.K2, g_pair.R2, T, F),
                         PO_EDEGENERATE);
        assert_int_equal(po_fundamental_from_orientation(NULL, g_pair.R1, g_pair.K2, g_pair.R2, T, F),
                         PO_EINVAL);
        assert_int_equal(po_fundamental_from_orientation(g_pair.K1, g_pair.R1, g_pair.K2, g_pair.R2, T, NULL),
                         PO_EINVAL);
        T[1] = NAN;
        assert_int_equal(po_fundamental_from_orientation(g_pair.K1, g_pair.R1, g_pair.K2, g_pair.R2, T, F),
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
            assert_int_equal(po_fundamental_from_projections(g_pair.P1, g_pair.P2, F), PO_OK);
            assert_int_equal(po_epipoles_from_fundamental(F, e1, e2), PO_OK);
            assert_int_equal(po_epipoles_from_projections(g_pair.P1, g_pair.P2, p1, p2), PO_OK);
            /* the images of the centres, computed here from the centres */
            centre(g_pair.P1, C1);
            centre(g_pair.P2, C2);
            for (i = 0; i < 3; i++)
                Pe[i] = g_pair.P1[4 * i] * C2[0] + g_pair.P1[4 * i + 1] * C2[1] +
                        g_pair.P1[4 * i + 2] * C2[2] + g_pair.P1[4 * i + 3] * C2[3];
            assert_up_to_scale(p1, Pe, 3, 1e-12);
            assert_up_to_scale(e1, Pe, 3, 1e-9);
            for (i = 0; i < 3; i++)
                Pe[i] = g_pair.P2[4 * i] * C1[0] + g_pair.P2[4 * i + 1] * C1[1] +
                        g_pair.P2[4 * i + 2] * C1[2] + g_pair.P2[4 * i + 3] * C1[3];
            assert_up_to_scale(p2, Pe, 3, 1e-12);
            assert_up_to_scale(e2, Pe, 3, 1e-9);
            assert_true(e1[2] >= 0 && e2[2] >= 0);
            /* every epipolar line passes through the epipole and the corresponding point */
            for (i = 0; i < 10; i++) {
                assert_int_equal(po_epipolar_line1(F, g_pair.x2 + 3 * i, l), PO_OK);
                assert_near(dot3(l, e1) / nrm(l, 3), 0, 1e-10);
                assert_near(dot3(l, g_pair.x1 + 3 * i) / nrm(l, 2), 0, 1e-8); /* pixels */
                assert_int_equal(po_epipolar_line2(F, g_pair.x1 + 3 * i, l), PO_OK);
                assert_near(dot3(l, e2) / nrm(l, 3), 0, 1e-10);
                assert_near(dot3(l, g_pair.x2 + 3 * i) / nrm(l, 2), 0, 1e-8);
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
        assert_int_equal(po_epipolar_line1(bad, g_pair.x2, l), PO_ENONFINITE);
        assert_int_equal(po_epipolar_line2(bad, g_pair.x1, l), PO_ENONFINITE);
        assert_int_equal(po_epipolar_line1(F, NULL, l), PO_EINVAL);
        assert_int_equal(po_epipolar_line2(F, g_pair.x1, NULL), PO_EINVAL);
        /* equal centres */
        assert_int_equal(po_epipoles_from_projections(g_pair.P1, g_pair.P1, p1, p2), PO_EDEGENERATE);
        assert_int_equal(po_fundamental_from_projections(g_pair.P1, g_pair.P1, F), PO_EDEGENERATE);
        assert_int_equal(po_epipoles_from_projections(g_pair.P1, NULL, p1, p2), PO_EINVAL);
        assert_int_equal(po_fundamental_from_projections(NULL, g_pair.P2, F), PO_EINVAL);
        {
            double Pb[12];
            memcpy(Pb, g_pair.P2, sizeof Pb);
            Pb[7] = NAN;
            assert_int_equal(po_fundamental_from_projections(g_pair.P1, Pb, F), PO_ENONFINITE);
            assert_int_equal(po_epipoles_from_projections(Pb, g_pair.P2, p1, p2), PO_ENONFINITE);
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
            assert_int_equal(po_fundamental_from_projections(g_pair.P1, g_pair.P2, F), PO_OK);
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
        assert_int_equal(po_fundamental_from_projections(g_pair.P1, g_pair.P2, G), PO_OK);
        for (i = 0; i < g_pair.n; i++) {
            assert_int_equal(po_sampson_distance(G, g_pair.x1 + 3 * i, g_pair.x2 + 3 * i, &d), PO_OK);
            assert_int_equal(
                po_symmetric_epipolar_distance(G, g_pair.x1 + 3 * i, g_pair.x2 + 3 * i, &ds), PO_OK);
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

/* po_epipolar_lines1/2: each row equals the single-point function and the product written
 * out here; the lines pass through the corresponding points (DE (17)); a point on the
 * epipole gives a vanishing row and PO_OK; bad input leaves the output untouched. */
static void epipolar_lines_batch(void **state)
{
    enum { N = 12 };
    double F[9], e1[3], e2[3], x1[3 * N], x2[3 * N], l1[3 * N], l2[3 * N], l[3], w[3 * N];
    double sentinel[3 * N];
    size_t i, j, k, n = 10;
    (void)state;
    make_pair(901, (enum motion)0, n, 0, 0);
    assert_int_equal(po_fundamental_from_projections(g_pair.P1, g_pair.P2, F), PO_OK);
    assert_int_equal(po_epipoles_from_fundamental(F, e1, e2), PO_OK);
    memcpy(x1, g_pair.x1, 3 * n * sizeof(double));
    memcpy(x2, g_pair.x2, 3 * n * sizeof(double));
    /* two more rows: image 2's and image 1's epipole, scaled, in both batches */
    for (k = 0; k < 3; k++) {
        x2[3 * n + k] = 3.0 * e2[k];
        x1[3 * n + k] = 3.0 * e1[k];
        x2[3 * n + 3 + k] = -2.0 * e2[k];
        x1[3 * n + 3 + k] = -2.0 * e1[k];
    }
    n += 2;
    assert_int_equal(po_epipolar_lines1(F, n, x2, l1), PO_OK);
    assert_int_equal(po_epipolar_lines2(F, n, x1, l2), PO_OK);
    for (i = 0; i < n; i++) {
        double a[3] = {0, 0, 0}, b[3] = {0, 0, 0};
        for (j = 0; j < 3; j++)
            for (k = 0; k < 3; k++) {
                a[j] += F[3 * j + k] * x2[3 * i + k];
                b[j] += F[3 * k + j] * x1[3 * i + k];
            }
        assert_int_equal(po_epipolar_line1(F, x2 + 3 * i, l), PO_OK);
        assert_memory_equal(l, l1 + 3 * i, sizeof l);
        assert_int_equal(po_epipolar_line2(F, x1 + 3 * i, l), PO_OK);
        assert_memory_equal(l, l2 + 3 * i, sizeof l);
        for (j = 0; j < 3; j++) {
            assert_near(l1[3 * i + j], a[j], 1e-14 * (fabs(a[j]) + nrm(x2 + 3 * i, 3)));
            assert_near(l2[3 * i + j], b[j], 1e-14 * (fabs(b[j]) + nrm(x1 + 3 * i, 3)));
        }
        if (i < n - 2) { /* x1 on l1 and x2 on l2 */
            double d1 = 0, d2 = 0;
            for (j = 0; j < 3; j++) {
                d1 += x1[3 * i + j] * l1[3 * i + j];
                d2 += x2[3 * i + j] * l2[3 * i + j];
            }
            assert_true(fabs(d1) < 1e-9 * nrm(x1 + 3 * i, 3) * nrm(l1 + 3 * i, 3));
            assert_true(fabs(d2) < 1e-9 * nrm(x2 + 3 * i, 3) * nrm(l2 + 3 * i, 3));
        } else { /* on the epipole: the line vanishes to rounding, the batch succeeds */
            assert_true(nrm(l1 + 3 * i, 3) < 1e-12 * nrm(x2 + 3 * i, 3));
            assert_true(nrm(l2 + 3 * i, 3) < 1e-12 * nrm(x1 + 3 * i, 3));
        }
    }
    /* in place: x and l the same array */
    memcpy(w, x2, 3 * n * sizeof(double));
    assert_int_equal(po_epipolar_lines1(F, n, w, w), PO_OK);
    assert_memory_equal(w, l1, 3 * n * sizeof(double));
    memcpy(w, x1, 3 * n * sizeof(double));
    assert_int_equal(po_epipolar_lines2(F, n, w, w), PO_OK);
    assert_memory_equal(w, l2, 3 * n * sizeof(double));
    /* n = 0: an empty batch, nothing written */
    for (i = 0; i < 3 * N; i++)
        sentinel[i] = w[i] = 7.0;
    assert_int_equal(po_epipolar_lines1(F, 0, x2, w), PO_OK);
    assert_int_equal(po_epipolar_lines2(F, 0, x1, w), PO_OK);
    assert_memory_equal(w, sentinel, sizeof w);
    /* NULL, even for n = 0; a size whose 3n overflows */
    assert_int_equal(po_epipolar_lines1(NULL, n, x2, w), PO_EINVAL);
    assert_int_equal(po_epipolar_lines1(F, n, NULL, w), PO_EINVAL);
    assert_int_equal(po_epipolar_lines2(F, n, x1, NULL), PO_EINVAL);
    assert_int_equal(po_epipolar_lines2(F, 0, NULL, w), PO_EINVAL);
    assert_int_equal(po_epipolar_lines1(F, (size_t)-1 / 2, x2, w), PO_EINVAL);
    /* NaN/Inf in F or in any row: PO_ENONFINITE, nothing written */
    {
        double bad[9];
        memcpy(bad, F, sizeof bad);
        bad[4] = NAN;
        assert_int_equal(po_epipolar_lines1(bad, n, x2, w), PO_ENONFINITE);
        assert_int_equal(po_epipolar_lines2(bad, n, x1, w), PO_ENONFINITE);
        x2[3 * (n - 1) + 1] = INFINITY;
        x1[3 * 5 + 2] = NAN;
        assert_int_equal(po_epipolar_lines1(F, n, x2, w), PO_ENONFINITE);
        assert_int_equal(po_epipolar_lines2(F, n, x1, w), PO_ENONFINITE);
        assert_memory_equal(w, sentinel, sizeof w);
    }
    /* an overflowing product in row 2: rows 0 and 1 written, the rest untouched */
    {
        double big[9] = {1e300, 1e300, 0, 0, 1, 0, 0, 0, 1}, xs[9] = {1, 0, 1, 0, 1, 1, 1e10, 1e10, 1};
        assert_int_equal(po_epipolar_lines1(big, 3, xs, w), PO_ENONFINITE);
        assert_true(w[0] == 1e300 && w[3] == 1e300 && w[6] == 7.0 && w[8] == 7.0);
        for (i = 0; i < 3 * N; i++)
            w[i] = 7.0;
        assert_int_equal(po_epipolar_line1(big, xs + 6, w), PO_ENONFINITE);
        assert_memory_equal(w, sentinel, sizeof w);
    }
}

/* po_epipolar_lines1/2_dim: dim = 2 rows (u, v) give bit for bit the lines of the
 * homogenised rows (u, v, 1) by po_epipolar_lines1/2, and F (u, v, 1) written out here;
 * dim = 3 is po_epipolar_lines1/2 itself (also in place); a dim other than 2 or 3, NULL,
 * NaN/Inf and an overflowing size are refused with the output untouched. */
static void epipolar_lines_dim(void **state)
{
    enum { N = 10 };
    double F[9], u1[2 * N], u2[2 * N], h1[3 * N], h2[3 * N], l1[3 * N], l2[3 * N];
    double m1[3 * N], m2[3 * N], w[3 * N], sentinel[3 * N];
    size_t i, j, n = N;
    (void)state;
    make_pair(902, (enum motion)0, n, 0, 0);
    assert_int_equal(po_fundamental_from_projections(g_pair.P1, g_pair.P2, F), PO_OK);
    for (i = 0; i < n; i++)
        for (j = 0; j < 2; j++) { /* Euclidean rows and their homogenised copies */
            u1[2 * i + j] = g_pair.x1[3 * i + j] / g_pair.x1[3 * i + 2];
            u2[2 * i + j] = g_pair.x2[3 * i + j] / g_pair.x2[3 * i + 2];
            h1[3 * i + j] = u1[2 * i + j];
            h2[3 * i + j] = u2[2 * i + j];
            h1[3 * i + 2] = h2[3 * i + 2] = 1.0;
        }
    assert_int_equal(po_epipolar_lines1(F, n, h2, l1), PO_OK);
    assert_int_equal(po_epipolar_lines2(F, n, h1, l2), PO_OK);
    assert_int_equal(po_epipolar_lines1_dim(F, n, 2, u2, m1), PO_OK);
    assert_int_equal(po_epipolar_lines2_dim(F, n, 2, u1, m2), PO_OK);
    assert_memory_equal(m1, l1, sizeof m1);
    assert_memory_equal(m2, l2, sizeof m2);
    for (i = 0; i < n; i++)
        for (j = 0; j < 3; j++) { /* F x2 and Fᵀ x1 with x = (u, v, 1) */
            double a = F[3 * j] * u2[2 * i] + F[3 * j + 1] * u2[2 * i + 1] + F[3 * j + 2];
            double b = F[j] * u1[2 * i] + F[3 + j] * u1[2 * i + 1] + F[6 + j];
            assert_near(m1[3 * i + j], a, 1e-14 * (fabs(a) + nrm(h2 + 3 * i, 3)));
            assert_near(m2[3 * i + j], b, 1e-14 * (fabs(b) + nrm(h1 + 3 * i, 3)));
        }
    /* dim = 3: po_epipolar_lines1/2, in place too */
    assert_int_equal(po_epipolar_lines1_dim(F, n, 3, h2, m1), PO_OK);
    assert_memory_equal(m1, l1, sizeof m1);
    memcpy(w, h1, sizeof w);
    assert_int_equal(po_epipolar_lines2_dim(F, n, 3, w, w), PO_OK);
    assert_memory_equal(w, l2, sizeof w);
    /* bad input: nothing written */
    for (i = 0; i < 3 * N; i++)
        sentinel[i] = w[i] = 7.0;
    assert_int_equal(po_epipolar_lines1_dim(F, n, 1, u2, w), PO_EINVAL);
    assert_int_equal(po_epipolar_lines2_dim(F, n, 4, h1, w), PO_EINVAL);
    assert_int_equal(po_epipolar_lines1_dim(F, 0, 0, u2, w), PO_EINVAL);
    assert_int_equal(po_epipolar_lines1_dim(NULL, n, 2, u2, w), PO_EINVAL);
    assert_int_equal(po_epipolar_lines2_dim(F, n, 2, NULL, w), PO_EINVAL);
    assert_int_equal(po_epipolar_lines2_dim(F, 0, 2, u1, NULL), PO_EINVAL);
    assert_int_equal(po_epipolar_lines1_dim(F, (size_t)-1 / 2, 2, u2, w), PO_EINVAL);
    assert_int_equal(po_epipolar_lines1_dim(F, 0, 2, u2, w), PO_OK);
    assert_memory_equal(w, sentinel, sizeof w);
    u2[2 * 7 + 1] = NAN;
    assert_int_equal(po_epipolar_lines1_dim(F, n, 2, u2, w), PO_ENONFINITE);
    u1[2 * (n - 1)] = INFINITY;
    assert_int_equal(po_epipolar_lines2_dim(F, n, 2, u1, w), PO_ENONFINITE);
    F[2] = NAN;
    assert_int_equal(po_epipolar_lines2_dim(F, 1, 2, h1, w), PO_ENONFINITE);
    assert_memory_equal(w, sentinel, sizeof w);
    /* an overflowing product in row 1: row 0 written, the rest untouched */
    {
        double big[9] = {1e300, 1e300, 0, 0, 1, 0, 0, 0, 1}, xs[4] = {1, 0, 1e10, 1e10};
        assert_int_equal(po_epipolar_lines1_dim(big, 2, 2, xs, w), PO_ENONFINITE);
        assert_true(w[0] == 1e300 && w[3] == 7.0 && w[5] == 7.0);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(f_from_projections_is_hz_transposed),
        cmocka_unit_test(f_from_orientation_matches_projections),
        cmocka_unit_test(epipoles_and_lines),
        cmocka_unit_test(canonical_cameras),
        cmocka_unit_test(residual_distances),
        cmocka_unit_test(epipolar_lines_batch),
        cmocka_unit_test(epipolar_lines_dim),
    };
    return cmocka_run_group_tests_name("epipolar", tests, NULL, NULL);
}
