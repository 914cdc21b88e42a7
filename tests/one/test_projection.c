/*
 * One image, EN §3.1–3.3: projection identities of points and lines, rays and planes
 * (src/one/projection.c).
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "linalg.h"
#include "one_image_internal.h"
#include "porient.h"
#include "testutil.h"
#include "one_fixtures.h"

static void centre_is_null_space(void **state)
{
    tu_rng r;
    double K[9], R[9], X0[3], P[12], C[4], PC[3];
    double Pr[12] = {1, 2, 3, 4, 2, 4, 6, 8, 0, 0, 1, 1};
    int t;
    (void)state;
    tu_seed(&r, 4);
    for (t = 0; t < 20; t++) {
        random_camera(&r, K, R, X0, P);
        assert_int_equal(po_projection_centre(P, C), PO_OK);
        po_project_points(P, 1, C, PC);
        assert_near(fabs(PC[0]) + fabs(PC[1]) + fabs(PC[2]), 0, 1e-11 * 1e4);
        assert_near(C[0] / C[3], X0[0], 1e-10 * 8);
        assert_near(C[1] / C[3], X0[1], 1e-10 * 8);
        assert_near(C[2] / C[3], X0[2], 1e-10 * 8);
    }
    assert_int_equal(po_projection_centre(Pr, C), PO_EDEGENERATE); /* rank 2 */
    assert_int_equal(po_projection_centre(NULL, C), PO_EINVAL);
    Pr[0] = NAN;
    assert_int_equal(po_projection_centre(Pr, C), PO_ENONFINITE);
}

static void line_projection_identities(void **state)
{
    tu_rng r;
    double P[12], Pb[18], X[4], Y[4], L[6], l[3], x[3], y[3], xy[3], C[4];
    int t, k;
    (void)state;
    tu_seed(&r, 5);
    for (t = 0; t < 50; t++) {
        scene(&r, 2, P, 0);
        memcpy(X, gX, sizeof X);
        memcpy(Y, gX + 4, sizeof Y);
        X[3] = tu_uniform(&r, 0.5, 2); /* not only X4 = 1 */
        po_join_points3(X, Y, L);
        po_line_projection_matrix(P, Pb);
        po_project_line(P, L, l);
        po_project_points(P, 1, X, x);
        po_project_points(P, 1, Y, y);
        po_join_points2(x, y, xy);
        /* DESIGN: P̄ (X ∧ Y) = (P X) × (P Y), exactly (not only up to scale) */
        for (k = 0; k < 3; k++)
            assert_near(l[k], xy[k], 1e-10 * fmax(1.0, fabs(xy[k])));
        /* the rows of P̄ are the principal rays: each passes through the centre */
        assert_int_equal(po_projection_centre(P, C), PO_OK);
        for (k = 0; k < 3; k++) {
            double Lr[6];
            po_line_dual(Pb + 6 * k, Lr);
            assert_true(po_incident_point_line3(C, Lr, 1e-12));
        }
    }
}

static void rays_and_planes(void **state)
{
    tu_rng r;
    double P[12], Pb[18], C[4], x[3], Lr[6], A[4], l[3], y[3];
    int t, i, j;
    (void)state;
    tu_seed(&r, 6);
    for (t = 0; t < 50; t++) {
        scene(&r, 3, P, 0);
        assert_int_equal(po_projection_centre(P, C), PO_OK);
        po_project_points(P, 1, gX, x);
        po_projection_ray(P, x, Lr);
        /* the ray L' = P̄ᵀ x' (dual) contains the centre and the object point */
        assert_true(po_incident_point_line3(C, Lr, 1e-12));
        assert_true(po_incident_point_line3(gX, Lr, 1e-12));
        /* the projection plane of an image line holds the centre and both object points */
        po_project_points(P, 1, gX + 4, y);
        po_join_points2(x, y, l);
        po_projection_plane(P, l, A);
        assert_true(po_incident_point_plane(C, A, 1e-12));
        assert_true(po_incident_point_plane(gX, A, 1e-12));
        assert_true(po_incident_point_plane(gX + 4, A, 1e-12));
        assert_false(po_incident_point_plane(gX + 8, A, 1e-6));
        /* §3.3: P̄ᵀ P = A(X0) (as a map X ↦ X0 ∧ X, the ray of the image of X), up to one
         * scale for the whole 6×4 matrix: compare dual(P̄ᵀ P) with A(X0) */
        {
            double PtP[24], D[24], AX[24], col[6], dcol[6];
            po_line_projection_matrix(P, Pb);
            for (i = 0; i < 6; i++)
                for (j = 0; j < 4; j++)
                    PtP[4 * i + j] = Pb[i] * P[j] + Pb[6 + i] * P[4 + j] + Pb[12 + i] * P[8 + j];
            for (j = 0; j < 4; j++) {
                for (i = 0; i < 6; i++)
                    col[i] = PtP[4 * i + j];
                po_line_dual(col, dcol);
                for (i = 0; i < 6; i++)
                    D[4 * i + j] = dcol[i];
            }
            po_join_matrix_point(C, AX);
            assert_up_to_scale(D, AX, 24, 1e-10);
        }
    }
}

static void coordinate_planes_and_line_conditions(void **state)
{
    tu_rng r;
    double P[12], C[4], x[3], A[4], B[4], L[6], Lr[6], AB[6], l[3], y[3], Ab[6], Bb[6];
    int t;
    (void)state;
    tu_seed(&r, 7);
    for (t = 0; t < 50; t++) {
        scene(&r, 3, P, 0);
        assert_int_equal(po_projection_centre(P, C), PO_OK);
        po_project_points(P, 1, gX, x);
        x[0] *= 3.0; x[1] *= 3.0; x[2] *= 3.0; /* homogeneous scale is irrelevant */
        po_coordinate_planes(P, x, A, B);
        /* DE (10): Aᵀ X = 0 and Bᵀ X = 0; both planes hold the centre */
        assert_true(po_incident_point_plane(gX, A, 1e-12));
        assert_true(po_incident_point_plane(gX, B, 1e-12));
        assert_true(po_incident_point_plane(C, A, 1e-12));
        assert_true(po_incident_point_plane(C, B, 1e-12));
        assert_false(po_incident_point_plane(gX + 4, A, 1e-6));
        /* A ∩ B is the projection ray */
        po_meet_planes(A, B, AB);
        po_projection_ray(P, x, Lr);
        assert_up_to_scale(AB, Lr, 6, 1e-10);
        /* DE (12): Āᵀ L = 0, B̄ᵀ L = 0 for the image line of L */
        po_join_points3(gX, gX + 4, L);
        po_project_points(P, 1, gX + 4, y);
        po_join_points2(x, y, l);
        po_line_conditions(P, l, Ab, Bb);
        {
            double na = sqrt(Ab[0] * Ab[0] + Ab[1] * Ab[1] + Ab[2] * Ab[2] + Ab[3] * Ab[3] +
                             Ab[4] * Ab[4] + Ab[5] * Ab[5]);
            double nl = sqrt(L[0] * L[0] + L[1] * L[1] + L[2] * L[2] + L[3] * L[3] +
                             L[4] * L[4] + L[5] * L[5]);
            double ra = 0, rb = 0, M[6];
            int k;
            for (k = 0; k < 6; k++) {
                ra += Ab[k] * L[k];
                rb += Bb[k] * L[k];
            }
            assert_near(ra / (na * nl), 0, 1e-12);
            assert_true(fabs(rb) <= 1e-11 * na * nl * 10);
            /* …and not for another line */
            po_join_points3(gX, gX + 8, M);
            ra = 0;
            for (k = 0; k < 6; k++)
                ra += Ab[k] * M[k];
            rb = 0;
            for (k = 0; k < 6; k++)
                rb += Bb[k] * M[k];
            assert_true(fabs(ra) + fabs(rb) > 1e-6 * na * nl);
        }
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(centre_is_null_space),
        cmocka_unit_test(line_projection_identities),
        cmocka_unit_test(rays_and_planes),
        cmocka_unit_test(coordinate_planes_and_line_conditions),
    };
    return cmocka_run_group_tests_name("projection", tests, NULL, NULL);
}
