/*
 * EN §5.1–5.2, calibrated pair: essential matrix (EN (3)), five-point and linear
 * estimation, relative orientation with cheirality, triangulation. Values are checked
 * against the scene they were generated from, against F computed independently from the
 * projection matrices, and on the VGG data (cameras decomposed here by a QR of M^-1).
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "porient.h"
#include "testutil.h"

#define NPT 40
#define PI 3.14159265358979323846

/* ---- scenes ---- */

typedef struct pair_scene {
    double K1[9], K2[9], R1[9], R2[9], C1[3], C2[3];
    double P1[12], P2[12];     /* pixel cameras */
    double R[9], T[3], E[9];   /* relative orientation, unit T, E = S(T) R^T */
    double X[4 * NPT];         /* object points */
    double x1[3 * NPT], x2[3 * NPT];  /* pixels */
    double n1[3 * NPT], n2[3 * NPT];  /* reduced, third coordinate 1 */
} pair_scene;

enum { GENERAL, FORWARD, SIDEWAYS };

static void mat3mul(const double *A, const double *B, double *C)
{
    int i, j, k;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++) {
            C[3 * i + j] = 0;
            for (k = 0; k < 3; k++)
                C[3 * i + j] += A[3 * i + k] * B[3 * k + j];
        }
}

static void mat3t(const double *A, double *At)
{
    int i, j;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            At[3 * j + i] = A[3 * i + j];
}

static void mat3vec(const double *A, const double *x, double *y)
{
    int i;
    for (i = 0; i < 3; i++)
        y[i] = A[3 * i] * x[0] + A[3 * i + 1] * x[1] + A[3 * i + 2] * x[2];
}

static double dot(const double *a, const double *b, int n)
{
    double d = 0;
    int i;
    for (i = 0; i < n; i++)
        d += a[i] * b[i];
    return d;
}

static double norm3(const double *v) { return sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]); }

/* E = S(T) R^T written out independently of the library */
static void essential_of(const double R[9], const double T[3], double E[9])
{
    double S[9] = {0, -T[2], T[1], T[2], 0, -T[0], -T[1], T[0], 0}, Rt[9];
    mat3t(R, Rt);
    mat3mul(S, Rt, E);
}

static void make_scene(pair_scene *s, int kind, unsigned long long seed)
{
    tu_rng r;
    double target[3] = {0, 0, 10}, h[3] = {3, 3, 2}, t2[3], d[3], Rt[9];
    size_t i;
    int k;
    tu_seed(&r, seed);
    tu_random_K(&r, s->K1);
    tu_random_K(&r, s->K2);
    s->C1[0] = tu_uniform(&r, -0.3, 0.3);
    s->C1[1] = tu_uniform(&r, -0.3, 0.3);
    s->C1[2] = 0;
    if (kind == GENERAL) {
        s->C1[0] -= 2.5;
        s->C2[0] = 2.5; s->C2[1] = tu_uniform(&r, -1, 1); s->C2[2] = tu_uniform(&r, -1, 1);
        tu_look_at(s->C1, target, tu_uniform(&r, -0.3, 0.3), s->R1);
        tu_look_at(s->C2, target, tu_uniform(&r, -0.3, 0.3), s->R2);
    } else if (kind == FORWARD) {
        /* the second camera 2 units further along the common viewing direction */
        for (k = 0; k < 3; k++)
            s->C2[k] = s->C1[k];
        s->C2[2] += 2.0;
        target[2] = 14;
        for (k = 0; k < 3; k++)
            t2[k] = s->C1[k] + (k == 2 ? 14 : 0);
        tu_look_at(s->C1, t2, 0.1, s->R1);
        tu_look_at(s->C2, t2, 0.12, s->R2);
        h[2] = 3;
    } else {
        /* near-pure sideways motion, (almost) parallel axes */
        for (k = 0; k < 3; k++)
            s->C2[k] = s->C1[k];
        s->C2[0] += 1.0;
        s->C2[2] += 0.001;
        for (k = 0; k < 3; k++)
            t2[k] = s->C1[k] + (k == 2 ? 10 : 0);
        tu_look_at(s->C1, t2, 0.0, s->R1);
        t2[0] += 1.0;
        t2[1] += 0.002;
        tu_look_at(s->C2, t2, 0.001, s->R2);
    }
    tu_compose(s->K1, s->R1, s->C1, s->P1);
    tu_compose(s->K2, s->R2, s->C2, s->P2);
    tu_random_points(&r, NPT, target, h, s->X);
    tu_project(s->P1, NPT, s->X, 0, NULL, s->x1);
    tu_project(s->P2, NPT, s->X, 0, NULL, s->x2);
    /* relative orientation: R = R2 R1^T, T = R1 (C2 - C1), reduced n_k = R_k (X - C_k) */
    mat3t(s->R1, Rt);
    mat3mul(s->R2, Rt, s->R);
    for (k = 0; k < 3; k++)
        d[k] = s->C2[k] - s->C1[k];
    mat3vec(s->R1, d, s->T);
    {
        double nt = norm3(s->T);
        for (k = 0; k < 3; k++)
            s->T[k] /= nt;
    }
    essential_of(s->R, s->T, s->E);
    for (i = 0; i < NPT; i++) {
        double a[3], b[3];
        for (k = 0; k < 3; k++) {
            a[k] = s->X[4 * i + k] - s->C1[k];
            b[k] = s->X[4 * i + k] - s->C2[k];
        }
        mat3vec(s->R1, a, s->n1 + 3 * i);
        mat3vec(s->R2, b, s->n2 + 3 * i);
        assert_true(s->n1[3 * i + 2] > 0 && s->n2[3 * i + 2] > 0); /* in front of both */
        {
            double w1 = s->n1[3 * i + 2], w2 = s->n2[3 * i + 2];
            for (k = 0; k < 3; k++) {
                s->n1[3 * i + k] /= w1;
                s->n2[3 * i + k] /= w2;
            }
        }
    }
}

static double epi_residual(const double E[9], const double *a, const double *b)
{
    double Eb[3];
    mat3vec(E, b, Eb);
    return (a[0] * Eb[0] + a[1] * Eb[1] + a[2] * Eb[2]) / (norm3(a) * norm3(b) * sqrt(2.0));
}

static double rot_angle_between(const double *Ra, const double *Rb)
{
    double Rt[9], D[9], c;
    mat3t(Rb, Rt);
    mat3mul(Ra, Rt, D);
    c = fmax(-1.0, fmin(1.0, 0.5 * (D[0] + D[4] + D[8] - 1.0)));
    return acos(c);
}

/* ---- §5.1: essential matrix ---- */

static void essential_from_orientation_values(void **state)
{
    pair_scene s;
    double E[9], F[9], Ef[9], F2[9], T3[3];
    size_t i;
    int kind, k;
    (void)state;
    for (kind = GENERAL; kind <= SIDEWAYS; kind++) {
        make_scene(&s, kind, 11 + (unsigned)kind);
        for (k = 0; k < 3; k++)
            T3[k] = 3.0 * s.T[k];
        assert_int_equal(po_essential_from_orientation(s.R, T3, E), PO_OK);
        for (k = 0; k < 9; k++)
            assert_near(E[k], 3.0 * s.E[k], 1e-13);
        /* coplanarity n1^T E n2 = 0 for every point */
        for (i = 0; i < NPT; i++)
            assert_near(epi_residual(E, s.n1 + 3 * i, s.n2 + 3 * i), 0, 1e-13);
        /* E = K1^T F K2 with F from the pixel cameras by the determinant form (EN §5.1) */
        assert_int_equal(po_fundamental_from_projections(s.P1, s.P2, F), PO_OK);
        assert_int_equal(po_essential_from_fundamental(F, s.K1, s.K2, Ef), PO_OK);
        assert_up_to_scale(Ef, s.E, 9, 1e-10);
        assert_int_equal(po_fundamental_from_essential(s.E, s.K1, s.K2, F2), PO_OK);
        assert_up_to_scale(F2, F, 9, 1e-10);
        assert_near(sqrt(dot(F2, F2, 9)), 1.0, 1e-14);
    }
}

static void essential_from_orientation_bad_input(void **state)
{
    double R[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1}, T[3] = {1, 0, 0}, Z[3] = {0, 0, 0}, E[9];
    double K0[9] = {0}, E0[9] = {1, 2, 3, 4, 5, 6, 7, 8, 9}, keep[9];
    (void)state;
    memcpy(keep, E0, sizeof keep);
    assert_int_equal(po_essential_from_orientation(NULL, T, E), PO_EINVAL);
    assert_int_equal(po_essential_from_orientation(R, T, NULL), PO_EINVAL);
    assert_int_equal(po_essential_from_orientation(R, Z, E0), PO_EDEGENERATE);
    T[1] = NAN;
    assert_int_equal(po_essential_from_orientation(R, T, E0), PO_ENONFINITE);
    assert_vec_near(E0, keep, 9, 0);
    assert_int_equal(po_essential_from_fundamental(NULL, R, R, E), PO_EINVAL);
    assert_int_equal(po_fundamental_from_essential(E0, K0, R, E), PO_EDEGENERATE);
    R[4] = INFINITY;
    assert_int_equal(po_essential_from_fundamental(E0, R, R, E), PO_ENONFINITE);
    assert_int_equal(po_fundamental_from_essential(E0, R, R, E), PO_ENONFINITE);
}

/* E E^T E = E and det E = 0 hold exactly for singular values (1, 1, 0) */
static void assert_essential(const double E[9], double tol)
{
    double Et[9], A[9], B[9];
    int k;
    mat3t(E, Et);
    mat3mul(E, Et, A);
    mat3mul(A, E, B);
    for (k = 0; k < 9; k++)
        assert_near(B[k], E[k], tol);
    assert_near(E[0] * (E[4] * E[8] - E[5] * E[7]) - E[1] * (E[3] * E[8] - E[5] * E[6]) +
                    E[2] * (E[3] * E[7] - E[4] * E[6]),
                0, tol);
}

static void essential_project_values(void **state)
{
    pair_scene s;
    tu_rng r;
    double M[9], E[9], Er[9], rank1[9] = {1, 2, 3, 2, 4, 6, 3, 6, 9};
    int k, trial;
    (void)state;
    tu_seed(&r, 5);
    make_scene(&s, GENERAL, 3);
    /* an essential matrix of any scale and sign projects to itself (norm √2) */
    for (k = 0; k < 9; k++)
        M[k] = -7.5 * s.E[k];
    assert_int_equal(po_essential_project(M, E), PO_OK);
    assert_up_to_scale(E, s.E, 9, 1e-14);
    assert_near(sqrt(dot(E, E, 9)), sqrt(2.0), 1e-14);
    assert_essential(E, 1e-14);
    for (trial = 0; trial < 20; trial++) {
        double d0 = 0, d1;
        for (k = 0; k < 9; k++)
            M[k] = tu_uniform(&r, -1, 1);
        assert_int_equal(po_essential_project(M, E), PO_OK);
        assert_essential(E, 1e-14);
        /* nearest on the manifold: closer to M (scaled by its best factor) than a random
         * other essential matrix */
        po_essential_from_orientation(s.R, s.T, Er);
        {
            double a = dot(M, E, 9) / 2.0, b = dot(M, Er, 9) / 2.0;
            for (k = 0; k < 9; k++) {
                d0 += (M[k] - a * E[k]) * (M[k] - a * E[k]);
            }
            d1 = 0;
            for (k = 0; k < 9; k++)
                d1 += (M[k] - b * Er[k]) * (M[k] - b * Er[k]);
            assert_true(d0 <= d1 + 1e-15);
        }
        /* idempotent */
        assert_int_equal(po_essential_project(E, Er), PO_OK);
        assert_vec_near(Er, E, 9, 1e-14);
    }
    assert_int_equal(po_essential_project(rank1, E), PO_EDEGENERATE);
    assert_int_equal(po_essential_project(NULL, E), PO_EINVAL);
    M[3] = NAN;
    assert_int_equal(po_essential_project(M, E), PO_ENONFINITE);
}

/* ---- §5.2: five-point solver ---- */

static double best_root_distance(const double *Es, int nsol, const double *Etrue, int *which)
{
    double best = 10;
    int k;
    for (k = 0; k < nsol; k++) {
        double d = tu_scale_free_dist(Es + 9 * k, Etrue, 9);
        if (d < best) {
            best = d;
            if (which)
                *which = k;
        }
    }
    return best;
}

static void essential_5pt_exact(void **state)
{
    double worst = 0;
    int kind, seed;
    (void)state;
    for (kind = GENERAL; kind <= SIDEWAYS; kind++)
        for (seed = 0; seed < 20; seed++) {
            pair_scene s;
            double Es[90], d;
            int nsol = -1, k, i, first = (seed * 7) % (NPT - 5);
            make_scene(&s, kind, 100 + (unsigned)(31 * seed + kind));
            assert_int_equal(po_essential_5pt(s.n1 + 3 * first, s.n2 + 3 * first, Es, &nsol),
                             PO_OK);
            assert_true(nsol >= 1 && nsol <= 10);
            assert_true(nsol % 2 == 0); /* complex roots come in pairs: 10 - 2k real */
            d = best_root_distance(Es, nsol, s.E, NULL);
            assert_true(d <= 1e-8);
            if (d > worst)
                worst = d;
            /* every root: norm √2, on the essential manifold, fits the five points */
            for (k = 0; k < nsol; k++) {
                const double *E = Es + 9 * k;
                double big = 0;
                assert_near(sqrt(dot(E, E, 9)), sqrt(2.0), 1e-12);
                for (i = 0; i < 9; i++)
                    if (fabs(E[i]) > fabs(big))
                        big = E[i];
                assert_true(big > 0);
                for (i = 0; i < 5; i++)
                    assert_near(epi_residual(E, s.n1 + 3 * (first + i), s.n2 + 3 * (first + i)),
                                0, 1e-9);
            }
        }
    print_message("5-point: worst distance of the best root to the true E: %.2e\n", worst);
}

/*
 * Many five-point sets (300, every kind of motion): the real roots of the degree-10
 * polynomial are found by Sturm bisection, or — for a non-generic Sturm sequence or a huge
 * root bound — by the derivative cascade. Either way: the true E among the roots, an even
 * count (complex roots come in pairs, so a lost real root shows), the true root on the
 * essential manifold (2 E E^T E - tr(E E^T) E = 0 and det E = 0, checked here directly)
 * and the roots distinct (no root found twice).
 */
static void essential_5pt_many_sets(void **state)
{
    double worst = 0, worst_c = 0;
    int kind, seed;
    (void)state;
    for (kind = GENERAL; kind <= SIDEWAYS; kind++)
        for (seed = 0; seed < 100; seed++) {
            pair_scene s;
            double Es[90], d;
            int nsol = -1, k, j, b = 0, first = (seed * 3) % (NPT - 5);
            make_scene(&s, kind, 5000 + (unsigned)(17 * seed + kind));
            assert_int_equal(po_essential_5pt(s.n1 + 3 * first, s.n2 + 3 * first, Es, &nsol),
                             PO_OK);
            assert_true(nsol >= 1 && nsol <= 10 && nsol % 2 == 0);
            d = best_root_distance(Es, nsol, s.E, &b);
            assert_true(d <= 1e-8);
            worst = fmax(worst, d);
            {
                /* the true root: on the essential manifold to rounding (the others may be
                 * ill-conditioned, e.g. in forward motion; their fit is tested above) */
                const double *E = Es + 9 * b;
                double Et[9], EEt[9], EEtE[9], tr, c = 0, det;
                mat3t(E, Et);
                mat3mul(E, Et, EEt);
                mat3mul(EEt, E, EEtE);
                tr = EEt[0] + EEt[4] + EEt[8];
                for (j = 0; j < 9; j++)
                    c = fmax(c, fabs(2 * EEtE[j] - tr * E[j]));
                det = E[0] * (E[4] * E[8] - E[5] * E[7]) - E[1] * (E[3] * E[8] - E[5] * E[6]) +
                      E[2] * (E[3] * E[7] - E[4] * E[6]);
                assert_true(c < 1e-9 && fabs(det) < 1e-9);
                worst_c = fmax(worst_c, fmax(c, fabs(det)));
            }
            for (k = 0; k < nsol; k++)
                for (j = 0; j < k; j++) /* distinct roots */
                    assert_true(best_root_distance(Es + 9 * j, 1, Es + 9 * k, NULL) > 1e-6);
        }
    print_message("5-point, 300 sets: worst best-root distance %.1e, worst constraint %.1e\n",
                  worst, worst_c);
}

static void essential_5pt_scale_and_sign_invariant(void **state)
{
    pair_scene s;
    double a[15], b[15], Es[90], Eb[90];
    int i, n1, n2;
    (void)state;
    make_scene(&s, GENERAL, 77);
    for (i = 0; i < 15; i++) {
        a[i] = s.n1[i] * (i / 3 % 2 ? -3.0 : 0.5);
        b[i] = s.n2[i] * 1e3;
    }
    assert_int_equal(po_essential_5pt(s.n1, s.n2, Es, &n1), PO_OK);
    assert_int_equal(po_essential_5pt(a, b, Eb, &n2), PO_OK);
    assert_int_equal(n1, n2);
    assert_true(best_root_distance(Eb, n2, s.E, NULL) <= 1e-8);
}

static void essential_5pt_bad_input(void **state)
{
    pair_scene s;
    double a[15], Es[90], keep[90];
    int nsol = 42;
    (void)state;
    make_scene(&s, GENERAL, 8);
    memset(Es, 0, sizeof Es);
    memcpy(keep, Es, sizeof Es);
    assert_int_equal(po_essential_5pt(NULL, s.n2, Es, &nsol), PO_EINVAL);
    assert_int_equal(po_essential_5pt(s.n1, s.n2, NULL, &nsol), PO_EINVAL);
    assert_int_equal(po_essential_5pt(s.n1, s.n2, Es, NULL), PO_EINVAL);
    memcpy(a, s.n1, sizeof a);
    a[7] = NAN;
    assert_int_equal(po_essential_5pt(a, s.n2, Es, &nsol), PO_ENONFINITE);
    /* a repeated correspondence: only four independent constraints */
    memcpy(a, s.n1, sizeof a);
    {
        double b[15];
        memcpy(b, s.n2, sizeof b);
        memcpy(a + 12, a + 3, 3 * sizeof(double));
        memcpy(b + 12, b + 3, 3 * sizeof(double));
        assert_int_equal(po_essential_5pt(a, b, Es, &nsol), PO_EDEGENERATE);
    }
    memset(a, 0, sizeof a);
    assert_int_equal(po_essential_5pt(a, s.n2, Es, &nsol), PO_EDEGENERATE);
    assert_int_equal(nsol, 42);
    assert_vec_near(Es, keep, 90, 0);
}

/* ---- §5.2: linear estimate from n >= 8 ---- */

static void essential_8pt_exact_and_noisy(void **state)
{
    int kind;
    (void)state;
    for (kind = GENERAL; kind <= SIDEWAYS; kind++) {
        pair_scene s;
        double E[9];
        make_scene(&s, kind, 200 + (unsigned)kind);
        assert_int_equal(po_essential_8pt(8, s.n1, s.n2, E), PO_OK);
        assert_up_to_scale(E, s.E, 9, 1e-9);
        assert_int_equal(po_essential_8pt(NPT, s.n1, s.n2, E), PO_OK);
        assert_up_to_scale(E, s.E, 9, 1e-9);
        assert_essential(E, 1e-14);
    }
    {
        /* noise of 0.5 px: E close, on the manifold */
        pair_scene s;
        tu_rng r;
        double E[9], x1[3 * NPT], x2[3 * NPT], m1[3 * NPT], m2[3 * NPT];
        size_t i;
        make_scene(&s, GENERAL, 300);
        tu_seed(&r, 301);
        tu_project(s.P1, NPT, s.X, 0.5, &r, x1);
        tu_project(s.P2, NPT, s.X, 0.5, &r, x2);
        /* K upper triangular, K33 = 1: invert by back substitution on each point */
        for (i = 0; i < NPT; i++) {
            const double *K[2] = {s.K1, s.K2};
            const double *x[2] = {x1 + 3 * i, x2 + 3 * i};
            double *m[2] = {m1 + 3 * i, m2 + 3 * i};
            int c;
            for (c = 0; c < 2; c++) {
                double v = (x[c][1] - K[c][5]) / K[c][4];
                m[c][0] = (x[c][0] - K[c][2] - K[c][1] * v) / K[c][0];
                m[c][1] = v;
                m[c][2] = 1;
            }
        }
        assert_int_equal(po_essential_8pt(NPT, m1, m2, E), PO_OK);
        assert_essential(E, 1e-14);
        assert_true(tu_scale_free_dist(E, s.E, 9) < 0.05);
    }
}


/*
 * Issue 12 §2: po_essential_8pt inherits the 8-point's normal equations. Exact data with one
 * correspondence 10…10⁴ times farther out than the rest (in image 1, in image 2): the
 * Sampson RMS at most 10 times (plus 1e-14 and 1e-15 of the largest coordinate: rounding)
 * that of the SVD of the same conditioned system (tu_svd_8pt), both projected by
 * po_essential_project.
 */
static void essential_8pt_far_point(void **state)
{
    int which, k;
    unsigned long long seed;
    (void)state;
    for (which = 1; which <= 2; which++)
        for (k = 1; k <= 4; k++)
            for (seed = 1; seed <= 4; seed++) {
                pair_scene s;
                double E[9], F[9], Er[9], est, ref, eps_floor;
                make_scene(&s, GENERAL, 500 + seed);
                tu_far_correspondence(NPT, s.n1, s.n2, s.E, pow(10.0, k), which,
                                      1.1 * (double)seed);
                assert_int_equal(po_essential_8pt(NPT, s.n1, s.n2, E), PO_OK);
                tu_svd_8pt(NPT, s.n1, s.n2, F);
                assert_int_equal(po_essential_project(F, Er), PO_OK);
                est = tu_sampson_rms(E, NPT, s.n1, s.n2);
                ref = tu_sampson_rms(Er, NPT, s.n1, s.n2);
                eps_floor = 1e-14 + 1e-15 * fmax(tu_absmax(s.n1, 3 * NPT), tu_absmax(s.n2, 3 * NPT));
                if (getenv("PORIENT_TEST_VERBOSE") || !(est <= 10.0 * ref + eps_floor))
                    print_message("far 1e%d in image %d, seed %llu: Sampson RMS %.3g, SVD %.3g\n",
                                  k, which, seed, est, ref);
                assert_true(est <= 10.0 * ref + eps_floor);
            }
}

static void essential_8pt_bad_input(void **state)
{
    pair_scene s;
    double E[9] = {0}, keep[9] = {0}, a[3 * NPT], X[4 * NPT], h[3] = {3, 3, 0};
    double c[3] = {0, 0, 10};
    tu_rng r;
    (void)state;
    make_scene(&s, GENERAL, 9);
    assert_int_equal(po_essential_8pt(NPT, NULL, s.n2, E), PO_EINVAL);
    assert_int_equal(po_essential_8pt(7, s.n1, s.n2, E), PO_ETOOFEW);
    memcpy(a, s.n1, sizeof a);
    a[5] = INFINITY;
    assert_int_equal(po_essential_8pt(NPT, a, s.n2, E), PO_ENONFINITE);
    memcpy(a, s.n1, sizeof a);
    a[5] = 0; /* a point at infinity */
    assert_int_equal(po_essential_8pt(NPT, a, s.n2, E), PO_EDEGENERATE);
    /* all object points on a plane: the system has rank 6 */
    tu_seed(&r, 10);
    tu_random_points(&r, NPT, c, h, X);
    {
        double P1[12] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0}, P2[12], C2[3] = {1, 0.2, 0.1};
        double I[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1}, Rr[9], y1[3 * NPT], y2[3 * NPT];
        tu_look_at(C2, c, 0.2, Rr);
        tu_compose(I, Rr, C2, P2);
        tu_project(P1, NPT, X, 0, NULL, y1);
        tu_project(P2, NPT, X, 0, NULL, y2);
        assert_int_equal(po_essential_8pt(NPT, y1, y2, E), PO_EDEGENERATE);
    }
    assert_vec_near(E, keep, 9, 0);
}

/* ---- §5.2: relative orientation ---- */

static void relative_orientation_exact(void **state)
{
    int kind, seed;
    double worstR = 0, worstT = 0;
    (void)state;
    for (kind = GENERAL; kind <= SIDEWAYS; kind++)
        for (seed = 0; seed < 10; seed++) {
            pair_scene s;
            double R[9], T[3], Es[90], E8[9], M[9];
            int nsol, k, which = 0;
            make_scene(&s, kind, 400 + (unsigned)(13 * seed + kind));
            /* from the true E with any scale and sign */
            for (k = 0; k < 9; k++)
                M[k] = (seed % 2 ? -2.5 : 0.3) * s.E[k];
            assert_int_equal(po_relative_orientation(M, NPT, s.n1, s.n2, R, T), PO_OK);
            assert_vec_near(R, s.R, 9, 1e-9);
            assert_vec_near(T, s.T, 3, 1e-9);
            /* from the linear estimate and from the five-point root */
            assert_int_equal(po_essential_8pt(NPT, s.n1, s.n2, E8), PO_OK);
            assert_int_equal(po_relative_orientation(E8, NPT, s.n1, s.n2, R, T), PO_OK);
            assert_vec_near(R, s.R, 9, 1e-9);
            assert_vec_near(T, s.T, 3, 1e-9);
            assert_int_equal(po_essential_5pt(s.n1, s.n2, Es, &nsol), PO_OK);
            best_root_distance(Es, nsol, s.E, &which);
            assert_int_equal(po_relative_orientation(Es + 9 * which, NPT, s.n1, s.n2, R, T),
                             PO_OK);
            for (k = 0; k < 9; k++)
                worstR = fmax(worstR, fabs(R[k] - s.R[k]));
            for (k = 0; k < 3; k++)
                worstT = fmax(worstT, fabs(T[k] - s.T[k]));
            assert_vec_near(R, s.R, 9, 1e-9);
            assert_vec_near(T, s.T, 3, 1e-9);
            /* the sign of homogeneous image points does not matter */
            for (k = 0; k < 3 * NPT; k++)
                s.n2[k] = -s.n2[k];
            assert_int_equal(po_relative_orientation(s.E, NPT, s.n1, s.n2, R, T), PO_OK);
            assert_vec_near(T, s.T, 3, 1e-9);
        }
    print_message("relative orientation from 5-point roots: max |dR| %.2e, |dT| %.2e\n",
                  worstR, worstT);
}

/* Reflect object point i through the first centre: behind both cameras, same E. */
static void put_behind(pair_scene *s, size_t i)
{
    double Xb[3], a[3], b[3];
    int k;
    for (k = 0; k < 3; k++)
        Xb[k] = 2 * s->C1[k] - s->X[4 * i + k];
    /* the mirrored point, seen by camera 2 only when it is also behind camera 2 */
    for (k = 0; k < 3; k++) {
        a[k] = Xb[k] - s->C1[k];
        b[k] = Xb[k] - s->C2[k];
    }
    mat3vec(s->R1, a, s->n1 + 3 * i);
    mat3vec(s->R2, b, s->n2 + 3 * i);
    assert_true(s->n1[3 * i + 2] < 0 && s->n2[3 * i + 2] < 0);
}

static void relative_orientation_cheirality(void **state)
{
    pair_scene s;
    double R[9] = {0}, T[3] = {0}, keepR[9] = {0}, keepT[3] = {0}, Tm[3];
    size_t i;
    int k;
    (void)state;
    /* every point behind both cameras: the same images as the base -T, all in front */
    make_scene(&s, GENERAL, 500);
    for (i = 0; i < NPT; i++)
        put_behind(&s, i);
    assert_int_equal(po_relative_orientation(s.E, NPT, s.n1, s.n2, R, T), PO_OK);
    for (k = 0; k < 3; k++)
        Tm[k] = -s.T[k];
    assert_vec_near(T, Tm, 3, 1e-9);
    assert_vec_near(R, s.R, 9, 1e-9);
    /* half in front, half behind: no orientation explains the data */
    memset(R, 0, sizeof R);
    memset(T, 0, sizeof T);
    make_scene(&s, GENERAL, 501);
    for (i = 0; i < NPT; i += 2)
        put_behind(&s, i);
    assert_int_equal(po_relative_orientation(s.E, NPT, s.n1, s.n2, R, T), PO_ECHEIRALITY);
    /* a third behind: still no clear (two-thirds) majority */
    make_scene(&s, GENERAL, 502);
    for (i = 0; i < NPT; i += 3)
        put_behind(&s, i);
    assert_int_equal(po_relative_orientation(s.E, NPT, s.n1, s.n2, R, T), PO_ECHEIRALITY);
    /* a quarter behind: the majority wins */
    make_scene(&s, GENERAL, 503);
    for (i = 0; i < NPT; i += 4)
        put_behind(&s, i);
    assert_int_equal(po_relative_orientation(s.E, NPT, s.n1, s.n2, R, T), PO_OK);
    assert_vec_near(T, s.T, 3, 1e-9);
    memset(R, 0, sizeof R);
    memset(T, 0, sizeof T);
    /* pure rotation: no parallax, every E = S(t) R^T fits; none may be guessed */
    make_scene(&s, GENERAL, 504);
    for (i = 0; i < NPT; i++) {
        double b[3];
        for (k = 0; k < 3; k++)
            b[k] = s.X[4 * i + k] - s.C1[k];
        mat3vec(s.R2, b, s.n2 + 3 * i);
    }
    {
        double t[3] = {0.3, -0.5, 0.81}, E[9];
        essential_of(s.R, t, E);
        assert_int_equal(po_relative_orientation(E, NPT, s.n1, s.n2, R, T), PO_ECHEIRALITY);
    }
    assert_vec_near(R, keepR, 9, 0);
    assert_vec_near(T, keepT, 3, 0);
}

static void relative_orientation_bad_input(void **state)
{
    pair_scene s;
    double R[9], T[3], E1[9] = {1, 0, 0, 0, 0, 0, 0, 0, 0}, a[3 * NPT];
    (void)state;
    make_scene(&s, GENERAL, 600);
    assert_int_equal(po_relative_orientation(NULL, NPT, s.n1, s.n2, R, T), PO_EINVAL);
    assert_int_equal(po_relative_orientation(s.E, NPT, s.n1, NULL, R, T), PO_EINVAL);
    assert_int_equal(po_relative_orientation(s.E, NPT, s.n1, s.n2, R, NULL), PO_EINVAL);
    assert_int_equal(po_relative_orientation(s.E, 0, s.n1, s.n2, R, T), PO_ETOOFEW);
    assert_int_equal(po_relative_orientation(E1, NPT, s.n1, s.n2, R, T), PO_EDEGENERATE);
    memcpy(a, s.n1, sizeof a);
    a[10] = NAN;
    assert_int_equal(po_relative_orientation(s.E, NPT, a, s.n2, R, T), PO_ENONFINITE);
}

/* ---- triangulation ---- */

static void project(const double P[12], const double X[4], double x[3])
{
    int k;
    for (k = 0; k < 3; k++)
        x[k] = P[4 * k] * X[0] + P[4 * k + 1] * X[1] + P[4 * k + 2] * X[2] + P[4 * k + 3] * X[3];
}

static double sq_image_dist(const double P[12], const double X[4], const double x[3])
{
    double y[3], du, dv;
    project(P, X, y);
    du = y[0] / y[2] - x[0] / x[2];
    dv = y[1] / y[2] - x[1] / x[2];
    return du * du + dv * dv;
}

static void triangulate_exact(void **state)
{
    int kind;
    double worst = 0;
    (void)state;
    for (kind = GENERAL; kind <= SIDEWAYS; kind++) {
        pair_scene s;
        double Xn[4 * NPT], Xo[4 * NPT], y1[3], y2[3];
        size_t i, nd = 99;
        int k;
        make_scene(&s, kind, 700 + (unsigned)kind);
        assert_int_equal(po_triangulate_points(s.P1, s.P2, NPT, s.x1, s.x2, 0, Xn, &nd), PO_OK);
        assert_int_equal(nd, 0);
        assert_int_equal(po_triangulate_points(s.P1, s.P2, NPT, s.x1, s.x2, 1, Xo, NULL), PO_OK);
        for (i = 0; i < NPT; i++) {
            double X[4], hx[3];
            /* homogeneous scale of the input does not matter */
            for (k = 0; k < 3; k++)
                hx[k] = -4.0 * s.x2[3 * i + k];
            assert_int_equal(po_triangulate(s.P1, s.P2, s.x1 + 3 * i, hx, X), PO_OK);
            assert_near(sqrt(dot(X, X, 4)), 1.0, 1e-14);
            assert_true(X[3] > 0);
            assert_vec_near(X, Xn + 4 * i, 4, 1e-15);
            for (k = 0; k < 3; k++) {
                double e = fabs(X[k] / X[3] - s.X[4 * i + k]) / norm3(s.X + 4 * i);
                double eo = fabs(Xo[4 * i + k] / Xo[4 * i + 3] - s.X[4 * i + k]) /
                            norm3(s.X + 4 * i);
                assert_true(e <= 1e-9 && eo <= 1e-9);
                worst = fmax(worst, fmax(e, eo));
            }
            assert_int_equal(po_triangulate_optimal(s.P1, s.P2, s.x1 + 3 * i, s.x2 + 3 * i, X,
                                                    y1, y2),
                             PO_OK);
            assert_vec_near(y1, s.x1 + 3 * i, 3, 1e-8);
            assert_vec_near(y2, s.x2 + 3 * i, 3, 1e-8);
        }
    }
    print_message("triangulation, exact data: worst relative error %.2e\n", worst);
}

static void triangulate_point_at_infinity(void **state)
{
    pair_scene s;
    double D[4] = {0.1, -0.2, 1.0, 0.0}, X[4], x1[3], x2[3], n;
    int k;
    (void)state;
    make_scene(&s, GENERAL, 710);
    /* a direction the cameras look into: the same vanishing point from both centres */
    n = sqrt(dot(D, D, 4));
    for (k = 0; k < 3; k++)
        D[k] = (s.R1[6 + k] + s.R2[6 + k]) / n;
    n = sqrt(dot(D, D, 4));
    for (k = 0; k < 3; k++)
        D[k] /= n;
    project(s.P1, D, x1);
    project(s.P2, D, x2);
    assert_int_equal(po_triangulate(s.P1, s.P2, x1, x2, X), PO_OK);
    assert_near(X[3], 0, 1e-12);
    /* in front of camera 1: the direction itself, not its opposite */
    assert_vec_near(X, D, 4, 1e-10);
    assert_int_equal(po_triangulate_optimal(s.P1, s.P2, x1, x2, X, NULL, NULL), PO_OK);
    assert_vec_near(X, D, 4, 1e-10);
}

static void triangulate_optimal_noisy(void **state)
{
    pair_scene s;
    tu_rng r;
    double x1[3 * NPT], x2[3 * NPT], F[9];
    size_t i;
    (void)state;
    make_scene(&s, GENERAL, 720);
    tu_seed(&r, 721);
    tu_project(s.P1, NPT, s.X, 1.0, &r, x1);
    tu_project(s.P2, NPT, s.X, 1.0, &r, x2);
    assert_int_equal(po_fundamental_from_projections(s.P1, s.P2, F), PO_OK);
    for (i = 0; i < NPT; i++) {
        double Xl[4], Xo[4], y1[3], y2[3], cl, co, ct, Fy[3];
        assert_int_equal(po_triangulate(s.P1, s.P2, x1 + 3 * i, x2 + 3 * i, Xl), PO_OK);
        assert_int_equal(po_triangulate_optimal(s.P1, s.P2, x1 + 3 * i, x2 + 3 * i, Xo, y1, y2),
                         PO_OK);
        /* the corrected points satisfy the epipolar constraint, and X reprojects onto them */
        mat3vec(F, y2, Fy);
        assert_near((y1[0] * Fy[0] + y1[1] * Fy[1] + y1[2] * Fy[2]) / (norm3(y1) * norm3(Fy)),
                    0, 1e-12);
        assert_near(sq_image_dist(s.P1, Xo, y1), 0, 1e-14);
        assert_near(sq_image_dist(s.P2, Xo, y2), 0, 1e-14);
        /* optimal: no worse than the linear point nor the true point */
        co = sq_image_dist(s.P1, Xo, x1 + 3 * i) + sq_image_dist(s.P2, Xo, x2 + 3 * i);
        cl = sq_image_dist(s.P1, Xl, x1 + 3 * i) + sq_image_dist(s.P2, Xl, x2 + 3 * i);
        ct = sq_image_dist(s.P1, s.X + 4 * i, x1 + 3 * i) +
             sq_image_dist(s.P2, s.X + 4 * i, x2 + 3 * i);
        assert_true(co <= cl * (1 + 1e-9) + 1e-18);
        assert_true(co <= ct * (1 + 1e-9) + 1e-18);
    }
}

/*
 * Reference for the linear triangulation, computed another way: the rows documented in
 * relative.h (for w != 0: (v p3 - w p2) / (w |m3|), (w p1 - u p3) / (w |m3|)), N = A^T A,
 * and its smallest eigenvector by 60 steps of inverse iteration with a Gauss-eliminated
 * (N + tiny I) — no adjugate, no Schur complement. Unit length, sign X4 >= 0.
 */
static void ref_rows(const double P[12], const double x[3], double A[8])
{
    double n3 = sqrt(P[8] * P[8] + P[9] * P[9] + P[10] * P[10]), f = 1.0 / (x[2] * n3);
    int k;
    for (k = 0; k < 4; k++) {
        A[k] = (x[1] * P[8 + k] - x[2] * P[4 + k]) * f;
        A[4 + k] = (x[2] * P[k] - x[0] * P[8 + k]) * f;
    }
}

static void solve4(const double M[16], const double b[4], double y[4])
{
    double a[4][5];
    int i, j, k;
    for (i = 0; i < 4; i++) {
        for (j = 0; j < 4; j++)
            a[i][j] = M[4 * i + j];
        a[i][4] = b[i];
    }
    for (k = 0; k < 4; k++) {
        int piv = k;
        for (i = k + 1; i < 4; i++)
            if (fabs(a[i][k]) > fabs(a[piv][k]))
                piv = i;
        for (j = 0; j < 5; j++) {
            double t = a[k][j];
            a[k][j] = a[piv][j];
            a[piv][j] = t;
        }
        for (i = k + 1; i < 4; i++) {
            double f = a[i][k] / a[k][k];
            for (j = k; j < 5; j++)
                a[i][j] -= f * a[k][j];
        }
    }
    for (i = 3; i >= 0; i--) {
        double t = a[i][4];
        for (j = i + 1; j < 4; j++)
            t -= a[i][j] * y[j];
        y[i] = t / a[i][i];
    }
}

static void ref_triangulate(const double P1[12], const double P2[12], const double x1[3],
                            const double x2[3], double X[4], double *ratio)
{
    double A[16], N[16], y[4] = {0.3, -0.2, 0.5, 0.8}, y3[4] = {0.5, 0.1, -0.4, 0.2}, tr = 0;
    double Ny[4], l4, l3;
    int i, j, r, it;
    ref_rows(P1, x1, A);
    ref_rows(P2, x2, A + 8);
    for (i = 0; i < 4; i++)
        for (j = 0; j < 4; j++) {
            N[4 * i + j] = 0;
            for (r = 0; r < 4; r++)
                N[4 * i + j] += A[4 * r + i] * A[4 * r + j];
        }
    for (i = 0; i < 4; i++)
        tr += N[5 * i];
    for (i = 0; i < 4; i++)
        N[5 * i] += 1e-15 * tr; /* keeps the exact-data case solvable; shifts no vector */
    for (it = 0; it < 60; it++) {
        double z[4], nz;
        solve4(N, y, z);
        nz = sqrt(dot(z, z, 4));
        for (i = 0; i < 4; i++)
            y[i] = z[i] / nz;
    }
    /* the next eigenvector: inverse iteration kept orthogonal to y */
    for (it = 0; it < 60; it++) {
        double z[4], nz, c = dot(y3, y, 4);
        for (i = 0; i < 4; i++)
            y3[i] -= c * y[i];
        solve4(N, y3, z);
        c = dot(z, y, 4);
        for (i = 0; i < 4; i++)
            z[i] -= c * y[i];
        nz = sqrt(dot(z, z, 4));
        for (i = 0; i < 4; i++)
            y3[i] = z[i] / nz;
    }
    for (i = 0; i < 4; i++)
        Ny[i] = dot(N + 4 * i, y, 4);
    l4 = dot(y, Ny, 4);
    for (i = 0; i < 4; i++)
        Ny[i] = dot(N + 4 * i, y3, 4);
    l3 = dot(y3, Ny, 4);
    *ratio = sqrt(fmax(l4, 0) / l3); /* σ4 / σ3 of the system */
    if (y[3] < 0)
        for (i = 0; i < 4; i++)
            y[i] = -y[i];
    memcpy(X, y, sizeof y);
}

/* |X - Y| for unit vectors, up to sign */
static double unit_dist(const double X[4], const double Y[4])
{
    double dp = 0, dm = 0;
    int k;
    for (k = 0; k < 4; k++) {
        dp += (X[k] - Y[k]) * (X[k] - Y[k]);
        dm += (X[k] + Y[k]) * (X[k] + Y[k]);
    }
    return sqrt(dp < dm ? dp : dm);
}

/*
 * The least-squares vector on noisy data, through both paths of the implementation: the
 * Schur complement (ordinary points, 1 px noise) and the adjugate, which takes over for
 * points far away (N11 ill-conditioned: depth 1e6 units), for rays far from meeting (a
 * correspondence off by 300 px) and for groups with an image point at infinity.
 * po_triangulate_points (four points per group, a short last group) equals po_triangulate.
 */
static void triangulate_least_squares_paths(void **state)
{
    pair_scene s;
    tu_rng r;
    enum { M = 23 };
    double Xw[4 * M], x1[3 * M], x2[3 * M], Xs[4 * M], X[4], Y[4], worst = 0, q;
    double dir[3];
    size_t i, nd = 9;
    int k;
    (void)state;
    make_scene(&s, GENERAL, 740);
    tu_seed(&r, 741);
    for (i = 0; i < M; i++)
        for (k = 0; k < 4; k++)
            Xw[4 * i + k] = s.X[4 * i + k];
    /* far points along camera 1's viewing direction */
    for (k = 0; k < 3; k++)
        dir[k] = s.R1[6 + k];
    for (i = 8; i < 12; i++) {
        double depth = 1e6 * (1.0 + 0.1 * (double)i);
        for (k = 0; k < 3; k++)
            Xw[4 * i + k] = s.C1[k] + depth * dir[k] + tu_uniform(&r, -1e4, 1e4);
    }
    tu_project(s.P1, M, Xw, 1.0, &r, x1);
    tu_project(s.P2, M, Xw, 1.0, &r, x2);
    /* rays far from meeting */
    x2[3 * 14] += 300.0;
    x2[3 * 15] -= 300.0;
    /* an object point at infinity, the direction dir: finite image points (the vanishing
     * points), X4 = 0 (N11 singular: the adjugate), and an image point at infinity */
    for (k = 0; k < 3; k++) {
        x1[3 * 17 + k] = s.P1[4 * k] * dir[0] + s.P1[4 * k + 1] * dir[1] +
                         s.P1[4 * k + 2] * dir[2];
        x2[3 * 17 + k] = s.P2[4 * k] * dir[0] + s.P2[4 * k + 1] * dir[1] +
                         s.P2[4 * k + 2] * dir[2];
    }
    x2[3 * 18 + 2] = 0.0;
    assert_int_equal(po_triangulate_points(s.P1, s.P2, M, x1, x2, 0, Xs, &nd), PO_OK);
    assert_int_equal(nd, 0);
    for (i = 0; i < M; i++) {
        double e;
        assert_int_equal(po_triangulate(s.P1, s.P2, x1 + 3 * i, x2 + 3 * i, X), PO_OK);
        assert_vec_near(X, Xs + 4 * i, 4, 1e-15);
        assert_near(sqrt(dot(X, X, 4)), 1.0, 1e-14);
        assert_true(X[3] >= 0 || fabs(X[3]) <= 1e-15); /* X4 = 0: in front of camera 1 */
        if (i == 18)
            continue; /* w2 = 0: no reference rows (checked below) */
        ref_triangulate(s.P1, s.P2, x1 + 3 * i, x2 + 3 * i, Y, &q);
        e = unit_dist(X, Y);
        /* the documented accuracy: O((σ4/σ3)^5) at worst (the adjugate, two steps) */
        assert_true(e < 1e-10 + 10.0 * pow(q, 5.0));
        if (i == 14 || i == 15)
            assert_true(q > 0.05); /* the far-off rays: the Schur expansion does not apply */
        else
            assert_true(e < 1e-10);
        if (i == 17)
            assert_true(fabs(X[3]) < 1e-12 && fabs(dot(X, dir, 3)) > 1 - 1e-12);
        worst = fmax(worst, e);
    }
    /* the point with w2 = 0: the rows of S(x2) P2 without its third row, least squares */
    {
        double A[16], N[16], v[4], Nv[4], lam, res = 0;
        int a, b, c2;
        ref_rows(s.P1, x1 + 3 * 18, A);
        for (k = 0; k < 4; k++) { /* rows 0 and 1 of S(x) P for x = (u, v, 0), / |m3| */
            double n3 = norm3(s.P2 + 8), u = x2[3 * 18], w = x2[3 * 18 + 1];
            double big = fabs(u) >= fabs(w) ? u : w;
            double r0 = (w * s.P2[8 + k]) / (big * n3), r1 = (-u * s.P2[8 + k]) / (big * n3);
            double r2 = (u * s.P2[4 + k] - w * s.P2[k]) / (big * n3);
            A[8 + k] = fabs(u) >= fabs(w) ? r1 : r0;
            A[12 + k] = r2;
        }
        for (a = 0; a < 4; a++)
            for (b = 0; b < 4; b++) {
                N[4 * a + b] = 0;
                for (c2 = 0; c2 < 4; c2++)
                    N[4 * a + b] += A[4 * c2 + a] * A[4 * c2 + b];
            }
        /* Xs row 18 is an eigenvector of N: N X = (X^T N X) X */
        memcpy(v, Xs + 4 * 18, sizeof v);
        for (a = 0; a < 4; a++)
            Nv[a] = dot(N + 4 * a, v, 4);
        lam = dot(v, Nv, 4);
        for (a = 0; a < 4; a++)
            res = fmax(res, fabs(Nv[a] - lam * v[a]));
        assert_true(res < 1e-9 * (N[0] + N[5] + N[10] + N[15]));
    }
    print_message("linear triangulation vs inverse iteration: worst %.1e (rays off by 300 px)\n",
                  worst);
}

static void triangulate_bad_input(void **state)
{
    pair_scene s;
    double X[4] = {0}, keep[4] = {0}, z[3] = {0, 0, 0}, e1[3], e2[3], C1[4], C2[4];
    double Xs[8], xs1[6], xs2[6];
    size_t nd = 0;
    int k;
    (void)state;
    make_scene(&s, GENERAL, 730);
    assert_int_equal(po_triangulate(NULL, s.P2, s.x1, s.x2, X), PO_EINVAL);
    assert_int_equal(po_triangulate(s.P1, s.P2, s.x1, s.x2, NULL), PO_EINVAL);
    assert_int_equal(po_triangulate_optimal(s.P1, s.P2, NULL, s.x2, X, NULL, NULL), PO_EINVAL);
    assert_int_equal(po_triangulate(s.P1, s.P2, z, s.x2, X), PO_EDEGENERATE);
    /* the epipoles: both rays are the base line, no point is fixed */
    for (k = 0; k < 3; k++) {
        C1[k] = s.C1[k];
        C2[k] = s.C2[k];
    }
    C1[3] = C2[3] = 1;
    project(s.P1, C2, e1);
    project(s.P2, C1, e2);
    assert_int_equal(po_triangulate(s.P1, s.P2, e1, e2, X), PO_EDEGENERATE);
    assert_vec_near(X, keep, 4, 0);
    {
        double bad[3] = {1, NAN, 1};
        assert_int_equal(po_triangulate(s.P1, s.P2, bad, s.x2, X), PO_ENONFINITE);
        assert_int_equal(po_triangulate_optimal(s.P1, s.P2, s.x1, bad, X, NULL, NULL),
                         PO_ENONFINITE);
    }
    assert_int_equal(po_triangulate_optimal(s.P1, s.P1, s.x1, s.x1, X, NULL, NULL),
                     PO_EDEGENERATE); /* equal centres: F = 0 */
    /* many points: a degenerate row is zeroed and counted, the others computed */
    memcpy(xs1, s.x1, 3 * sizeof(double));
    memcpy(xs2, s.x2, 3 * sizeof(double));
    memcpy(xs1 + 3, e1, sizeof e1);
    memcpy(xs2 + 3, e2, sizeof e2);
    assert_int_equal(po_triangulate_points(s.P1, s.P2, 2, xs1, xs2, 0, Xs, &nd), PO_OK);
    assert_int_equal(nd, 1);
    assert_vec_near(Xs + 4, keep, 4, 0);
    assert_int_equal(po_triangulate(s.P1, s.P2, s.x1, s.x2, X), PO_OK);
    assert_vec_near(Xs, X, 4, 1e-15);
    assert_int_equal(po_triangulate_points(s.P1, s.P2, 0, xs1, xs2, 0, Xs, &nd), PO_ETOOFEW);
    assert_int_equal(po_triangulate_points(s.P1, s.P2, 2, xs1, NULL, 0, Xs, &nd), PO_EINVAL);
    xs2[4] = INFINITY;
    assert_int_equal(po_triangulate_points(s.P1, s.P2, 2, xs1, xs2, 1, Xs, &nd), PO_ENONFINITE);
}

/* ---- real data: VGG Model House and Corridor ---- */

static void inv3_test(const double M[9], double Mi[9])
{
    double d;
    int i;
    Mi[0] = M[4] * M[8] - M[5] * M[7]; Mi[1] = M[2] * M[7] - M[1] * M[8];
    Mi[2] = M[1] * M[5] - M[2] * M[4]; Mi[3] = M[5] * M[6] - M[3] * M[8];
    Mi[4] = M[0] * M[8] - M[2] * M[6]; Mi[5] = M[2] * M[3] - M[0] * M[5];
    Mi[6] = M[3] * M[7] - M[4] * M[6]; Mi[7] = M[1] * M[6] - M[0] * M[7];
    Mi[8] = M[0] * M[4] - M[1] * M[3];
    d = M[0] * Mi[0] + M[1] * Mi[3] + M[2] * Mi[6];
    for (i = 0; i < 9; i++)
        Mi[i] /= d;
}

/*
 * P = λ K R [I | -C] with det R = +1 and K positive on the diagonal, K33 = 1: an RQ
 * decomposition of M, done here as the QR decomposition M^-1 = R^T K^-1 (Gram-Schmidt on
 * the columns of M^-1), independent of the library. Returns the sign of λ.
 */
static int decompose(const double P[12], double K[9], double R[9], double C[3])
{
    double M[9], Mi[9], Q[9], U[9] = {0}, p4[3], Ki[9];
    int i, j, k, sg = 1;
    for (i = 0; i < 3; i++) {
        for (j = 0; j < 3; j++)
            M[3 * i + j] = P[4 * i + j];
        p4[i] = P[4 * i + 3];
    }
    if (M[0] * (M[4] * M[8] - M[5] * M[7]) - M[1] * (M[3] * M[8] - M[5] * M[6]) +
            M[2] * (M[3] * M[7] - M[4] * M[6]) < 0) {
        sg = -1;
        for (i = 0; i < 9; i++)
            M[i] = -M[i];
        for (i = 0; i < 3; i++)
            p4[i] = -p4[i];
    }
    inv3_test(M, Mi);
    mat3vec(Mi, p4, C);
    for (i = 0; i < 3; i++)
        C[i] = -C[i];
    for (j = 0; j < 3; j++) {
        double v[3], nv;
        for (i = 0; i < 3; i++)
            v[i] = Mi[3 * i + j];
        for (k = 0; k < j; k++) {
            double d = 0;
            for (i = 0; i < 3; i++)
                d += Q[3 * i + k] * Mi[3 * i + j];
            U[3 * k + j] = d;
            for (i = 0; i < 3; i++)
                v[i] -= d * Q[3 * i + k];
        }
        nv = norm3(v);
        U[3 * j + j] = nv;
        for (i = 0; i < 3; i++)
            Q[3 * i + j] = v[i] / nv;
    }
    mat3t(Q, R);
    inv3_test(U, Ki);
    for (i = 0; i < 9; i++)
        K[i] = Ki[i] / Ki[8];
    return sg;
}

static double *read_file(const char *rel, long *n)
{
    double *v = NULL;
    *n = tu_read_doubles(tu_data_path(rel), &v);
    assert_true(*n > 0);
    return v;
}

static void vgg_pair(const char *set, const char *prefix, int va, int vb, int nviews,
                     double maxdeg_R, double maxdeg_T)
{
    char path[256];
    double *Pa, *Pb, *ca, *cb, *nv;
    double Ka[9], Kb[9], Ra[9], Rb[9], Ca[3], Cb[3], Rr[9], Tr[3], E[9], Rt[9], d[3];
    double *n1, *n2, *y1, *y2, R[9], T[3], Tm[3], E8[9], R8[9], T8[3];
    long np, nca, ncb, nn, i, m = 0;
    int k, sa, sb;
    snprintf(path, sizeof path, "vgg/%s/3D/%s.%03d.P", set, prefix, va);
    Pa = read_file(path, &np);
    assert_int_equal(np, 12);
    snprintf(path, sizeof path, "vgg/%s/3D/%s.%03d.P", set, prefix, vb);
    Pb = read_file(path, &np);
    snprintf(path, sizeof path, "vgg/%s/2D/%s.%03d.corners", set, prefix, va);
    ca = read_file(path, &nca);
    snprintf(path, sizeof path, "vgg/%s/2D/%s.%03d.corners", set, prefix, vb);
    cb = read_file(path, &ncb);
    snprintf(path, sizeof path, "vgg/%s/2D/%s.nview-corners", set, prefix);
    nv = read_file(path, &nn);
    assert_int_equal(nn % nviews, 0);
    sa = decompose(Pa, Ka, Ra, Ca);
    sb = decompose(Pb, Kb, Rb, Cb);
    assert_true(sa < 0 && sb < 0); /* the VGG reconstructions are mirrored (README) */
    mat3t(Ra, Rt);
    mat3mul(Rb, Rt, Rr);
    for (k = 0; k < 3; k++)
        d[k] = Cb[k] - Ca[k];
    mat3vec(Ra, d, Tr);
    {
        double nt = norm3(Tr);
        for (k = 0; k < 3; k++) {
            Tr[k] /= nt;
            Tm[k] = -Tr[k];
        }
    }
    essential_of(Rr, Tr, E);
    n1 = malloc(sizeof(double) * 3 * (size_t)(nn / nviews));
    n2 = malloc(sizeof(double) * 3 * (size_t)(nn / nviews));
    y1 = malloc(sizeof(double) * 3 * (size_t)(nn / nviews));
    y2 = malloc(sizeof(double) * 3 * (size_t)(nn / nviews));
    assert_true(n1 && n2 && y1 && y2);
    for (i = 0; i < nn / nviews; i++) {
        long ia = (long)nv[i * nviews + va], ib = (long)nv[i * nviews + vb];
        double Kai[9], Kbi[9], xa[3], xb[3];
        if (ia < 0 || ib < 0)
            continue;
        assert_true(2 * ia + 1 < nca && 2 * ib + 1 < ncb);
        xa[0] = ca[2 * ia]; xa[1] = ca[2 * ia + 1]; xa[2] = 1;
        xb[0] = cb[2 * ib]; xb[1] = cb[2 * ib + 1]; xb[2] = 1;
        memcpy(y1 + 3 * m, xa, sizeof xa);
        memcpy(y2 + 3 * m, xb, sizeof xb);
        inv3_test(Ka, Kai);
        inv3_test(Kb, Kbi);
        mat3vec(Kai, xa, n1 + 3 * m);
        mat3vec(Kbi, xb, n2 + 3 * m);
        m++;
    }
    assert_true(m >= 8);
    /* E of the given cameras: the points are behind both mirrored cameras, so relative
     * orientation returns the same R and the opposite base (the unmirrored scene) */
    assert_int_equal(po_relative_orientation(E, (size_t)m, n1, n2, R, T), PO_OK);
    assert_vec_near(R, Rr, 9, 1e-9);
    assert_vec_near(T, Tm, 3, 1e-9);
    /* the linear estimate from the measured points agrees with the given cameras */
    assert_int_equal(po_essential_8pt((size_t)m, n1, n2, E8), PO_OK);
    assert_int_equal(po_relative_orientation(E8, (size_t)m, n1, n2, R8, T8), PO_OK);
    {
        double aR = rot_angle_between(R8, Rr) * 180 / PI;
        double aT = acos(fmin(1.0, dot(T8, Tm, 3))) * 180 / PI;
        print_message("%s %d-%d: %ld points, 8-point + relative orientation: R off by %.3f deg,"
                      " T by %.3f deg\n", set, va, vb, m, aR, aT);
        assert_true(aR <= maxdeg_R);
        assert_true(aT <= maxdeg_T);
    }
    /* triangulation with the given (mirrored) cameras: reprojection at the noise level,
     * optimal no worse than linear, and every point behind both cameras */
    {
        double *X = malloc(sizeof(double) * 4 * (size_t)m);
        double *Xo = malloc(sizeof(double) * 4 * (size_t)m);
        double sl = 0, so = 0, ua;
        size_t nd = 1;
        long behind = 0;
        assert_true(X && Xo);
        assert_int_equal(po_triangulate_points(Pa, Pb, (size_t)m, y1, y2, 0, X, &nd), PO_OK);
        assert_int_equal(nd, 0);
        assert_int_equal(po_triangulate_points(Pa, Pb, (size_t)m, y1, y2, 1, Xo, &nd), PO_OK);
        for (i = 0; i < m; i++) {
            double u[3];
            sl += sq_image_dist(Pa, X + 4 * i, y1 + 3 * i) +
                  sq_image_dist(Pb, X + 4 * i, y2 + 3 * i);
            so += sq_image_dist(Pa, Xo + 4 * i, y1 + 3 * i) +
                  sq_image_dist(Pb, Xo + 4 * i, y2 + 3 * i);
            project(Pa, X + 4 * i, u);
            ua = sa * u[2] * X[4 * i + 3];
            project(Pb, X + 4 * i, u);
            if (ua < 0 && sb * u[2] * X[4 * i + 3] < 0)
                behind++;
        }
        /* (a few points near the epipole of a forward motion may flip with the noise) */
        print_message("  %ld of %ld triangulated points behind both mirrored cameras\n", behind, m);
        assert_true(behind >= m - m / 50);
        sl = sqrt(sl / (2.0 * (double)m));
        so = sqrt(so / (2.0 * (double)m));
        print_message("  triangulation RMS: linear %.4f px, optimal %.4f px\n", sl, so);
        assert_true(so <= sl * (1 + 1e-12));
        assert_true(sl < 1.0);
        free(X);
        free(Xo);
    }
    free(Pa); free(Pb); free(ca); free(cb); free(nv);
    free(n1); free(n2); free(y1); free(y2);
}

static void vgg_real_data(void **state)
{
    (void)state;
    vgg_pair("model_house", "house", 0, 2, 10, 1.0, 5.0);
    vgg_pair("model_house", "house", 2, 5, 10, 1.0, 5.0);
    vgg_pair("corridor", "bt", 0, 4, 11, 1.0, 5.0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(essential_from_orientation_values),
        cmocka_unit_test(essential_from_orientation_bad_input),
        cmocka_unit_test(essential_project_values),
        cmocka_unit_test(essential_5pt_exact),
        cmocka_unit_test(essential_5pt_many_sets),
        cmocka_unit_test(essential_5pt_scale_and_sign_invariant),
        cmocka_unit_test(essential_5pt_bad_input),
        cmocka_unit_test(essential_8pt_exact_and_noisy),
        cmocka_unit_test(essential_8pt_far_point),
        cmocka_unit_test(essential_8pt_bad_input),
        cmocka_unit_test(relative_orientation_exact),
        cmocka_unit_test(relative_orientation_cheirality),
        cmocka_unit_test(relative_orientation_bad_input),
        cmocka_unit_test(triangulate_exact),
        cmocka_unit_test(triangulate_point_at_infinity),
        cmocka_unit_test(triangulate_optimal_noisy),
        cmocka_unit_test(triangulate_least_squares_paths),
        cmocka_unit_test(triangulate_bad_input),
        cmocka_unit_test(vgg_real_data),
    };
    return cmocka_run_group_tests_name("relative", tests, NULL, NULL);
}
