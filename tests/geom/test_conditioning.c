/*
 * Hartley conditioning (src/geom/conditioning.h): a conditioned set has its centroid at the
 * origin and RMS (or mean) distance √e; the two-pass, subset, line-foot, segment and
 * streaming forms agree; unconditioning inverts conditioning for P (P X reprojects the same),
 * F (x1ᵀ F x2 unchanged), H and T (the trilinear form, hence the transfer, unchanged); and
 * degenerate input is refused: coincident points, points at infinity, NaN.
 */
#include <math.h>
#include <string.h>

#include "conditioning.h"
#include "porient.h"
#include "testutil.h"

#define N 60

static double sq_(double v)
{
    return v * v;
}

/* C = A B, A m×k, B k×n, row-major */
static void matmul_(int m, int k, int n, const double *A, const double *B, double *C)
{
    int i, j, l;
    for (i = 0; i < m; i++)
        for (j = 0; j < n; j++) {
            double s = 0;
            for (l = 0; l < k; l++)
                s += A[k * i + l] * B[n * l + j];
            C[n * i + j] = s;
        }
}

static void cross_(const double a[3], const double b[3], double c[3])
{
    c[0] = a[1] * b[2] - a[2] * b[1];
    c[1] = a[2] * b[0] - a[0] * b[2];
    c[2] = a[0] * b[1] - a[1] * b[0];
}

/* aᵀ M b */
static double bilinear_(const double a[3], const double M[9], const double b[3])
{
    double s = 0;
    int i, j;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            s += a[i] * M[3 * i + j] * b[j];
    return s;
}

/* n homogeneous image points (n×3), w = 1 or a random w, far from the origin */
static void image_points(tu_rng *r, size_t n, double off, int random_w, double *x)
{
    size_t i;
    for (i = 0; i < n; i++) {
        double w = random_w ? tu_uniform(r, 0.5, 2.0) : 1.0;
        x[3 * i] = w * (off + tu_uniform(r, -300, 300));
        x[3 * i + 1] = w * (0.5 * off + tu_uniform(r, -200, 200));
        x[3 * i + 2] = w;
    }
}

/* centroid and RMS and mean distance of the conditioned Euclidean points y (n×2) */
static void spread2(size_t n, const double *y, double c[2], double *rms, double *mean)
{
    double ss = 0, sd = 0;
    size_t i;
    c[0] = c[1] = 0;
    for (i = 0; i < n; i++) {
        c[0] += y[2 * i] / (double)n;
        c[1] += y[2 * i + 1] / (double)n;
    }
    for (i = 0; i < n; i++) {
        double d2 = sq_(y[2 * i] - c[0]) + sq_(y[2 * i + 1] - c[1]);
        ss += d2;
        sd += sqrt(d2);
    }
    *rms = sqrt(ss / (double)n);
    *mean = sd / (double)n;
}

static void points_rms_and_mean(void **state)
{
    tu_rng r;
    double x[3 * N], y[2 * N], q[3], c[2], rms, mean, T[9], Tm[9];
    poi_cond2 cr, cm;
    size_t i;
    int k;
    (void)state;
    tu_seed(&r, 1);
    image_points(&r, N, 2000.0, 1, x);
    assert_int_equal(poi_cond2_points(N, x, 0, &cr), PO_OK);
    assert_int_equal(poi_cond2_points(N, x, POI_COND_MEAN, &cm), PO_OK);
    for (i = 0; i < N; i++) {
        poi_cond2_apply(&cr, x + 3 * i, q);
        assert_true(q[2] == 1.0);
        y[2 * i] = q[0];
        y[2 * i + 1] = q[1];
    }
    spread2(N, y, c, &rms, &mean);
    assert_true(fabs(c[0]) < 1e-13 && fabs(c[1]) < 1e-13);
    assert_true(fabs(rms - sqrt(2.0)) < 1e-13);
    for (i = 0; i < N; i++) {
        poi_cond2_apply(&cm, x + 3 * i, q);
        y[2 * i] = q[0];
        y[2 * i + 1] = q[1];
    }
    spread2(N, y, c, &rms, &mean);
    assert_true(fabs(c[0]) < 1e-13 && fabs(c[1]) < 1e-13);
    assert_true(fabs(mean - sqrt(2.0)) < 1e-13);
    /* the public transform is the same similarity, and T⁻¹ its inverse */
    assert_int_equal(po_conditioning2(N, x, T), PO_OK);
    poi_cond2_matrix(&cr, Tm);
    for (k = 0; k < 9; k++)
        assert_true(fabs(T[k] - Tm[k]) <= 1e-15 * (1.0 + fabs(T[k])));
    {
        double Ti[9], I[9];
        poi_cond2_inverse(&cr, Ti);
        matmul_(3, 3, 3, Tm, Ti, I);
        for (k = 0; k < 9; k++)
            assert_true(fabs(I[k] - (k % 4 == 0)) < 1e-12);
    }
}

static void points3_rms(void **state)
{
    tu_rng r;
    double X[4 * N], Y[4], c[3] = {0, 0, 0}, ss = 0, h[3] = {2, 3, 1}, ctr[3] = {50, -20, 9};
    poi_cond3 S;
    size_t i;
    int k;
    (void)state;
    tu_seed(&r, 2);
    tu_random_points(&r, N, ctr, h, X);
    X[4 * 7 + 3] = 0.0; /* a point at infinity: left out with POI_COND_SKIP_INF */
    assert_int_equal(poi_cond3_points(N, X, NULL, 0, &S), PO_EDEGENERATE);
    assert_int_equal(poi_cond3_points(N, X, NULL, POI_COND_SKIP_INF, &S), PO_OK);
    for (i = 0; i < N; i++) {
        if (i == 7)
            continue;
        poi_cond3_apply(&S, X + 4 * i, Y);
        for (k = 0; k < 3; k++) {
            c[k] += Y[k];
            ss += Y[k] * Y[k];
        }
    }
    for (k = 0; k < 3; k++)
        assert_true(fabs(c[k]) < 1e-12);
    assert_true(fabs(sqrt(ss / (N - 1)) - sqrt(3.0)) < 1e-13);
}

/* the subset and strided forms, the segments and the streaming sums give the same */
static void forms_agree(void **state)
{
    tu_rng r;
    double x[3 * N], uv[4 * N], seg[4 * 10], xs[3 * (N + 20)];
    size_t idx[N / 2], i;
    poi_cond2 a, b;
    poi_cond_acc acc;
    (void)state;
    tu_seed(&r, 3);
    image_points(&r, N, 500.0, 0, x);
    for (i = 0; i < N; i++) {
        uv[4 * i] = -7.0;
        uv[4 * i + 1] = -7.0;
        uv[4 * i + 2] = x[3 * i];
        uv[4 * i + 3] = x[3 * i + 1];
    }
    for (i = 0; i < N / 2; i++)
        idx[i] = 2 * i + 1;
    assert_int_equal(poi_cond2_euclid(N / 2, uv + 2, 4, idx, 0, &a), PO_OK);
    {
        double xo[3 * (N / 2)];
        for (i = 0; i < N / 2; i++)
            memcpy(xo + 3 * i, x + 3 * idx[i], 3 * sizeof(double));
        assert_int_equal(poi_cond2_points(N / 2, xo, 0, &b), PO_OK);
    }
    assert_true(fabs(a.s - b.s) <= 1e-15 * b.s && a.c[0] == b.c[0] && a.c[1] == b.c[1]);
    /* points and segment end points: the same as all of them as points */
    for (i = 0; i < 10; i++) {
        int k;
        for (k = 0; k < 4; k++)
            seg[4 * i + k] = (k % 2 ? 700.0 : 300.0) + tu_uniform(&r, -100, 100);
    }
    memcpy(xs, x, sizeof x);
    for (i = 0; i < 20; i++) {
        xs[3 * (N + i)] = seg[2 * i];
        xs[3 * (N + i) + 1] = seg[2 * i + 1];
        xs[3 * (N + i) + 2] = 1.0;
    }
    assert_int_equal(poi_cond2_segments(N, x, 10, seg, &a), PO_OK);
    assert_int_equal(poi_cond2_points(N + 20, xs, 0, &b), PO_OK);
    assert_true(fabs(a.s - b.s) <= 1e-14 * b.s);
    assert_true(fabs(a.c[0] - b.c[0]) <= 1e-13 * fabs(b.c[0]));
    assert_true(fabs(a.c[1] - b.c[1]) <= 1e-13 * fabs(b.c[1]));
    /* one pass, shifted sums */
    poi_cond_acc_init(&acc);
    for (i = 0; i < N; i++)
        poi_cond_acc_add(&acc, 2, uv + 4 * i + 2);
    assert_int_equal(poi_cond_acc_finish2(&acc, &a), PO_OK);
    assert_int_equal(poi_cond2_points(N, x, 0, &b), PO_OK);
    assert_true(fabs(a.s - b.s) <= 1e-13 * b.s);
    assert_true(fabs(a.c[0] - b.c[0]) <= 1e-13 * fabs(b.c[0]));
}

/* lines: their feet conditioned to RMS √2; a point on l stays on l̃ = T⁻ᵀ l */
static void lines_feet(void **state)
{
    tu_rng r;
    double l[3 * N], f[2 * N], x[3], y[3], lc[3], c[2], rms, mean;
    poi_cond2 t;
    size_t i;
    (void)state;
    tu_seed(&r, 4);
    for (i = 0; i < N; i++) {
        double a = tu_uniform(&r, 0, 6.28), p[2];
        p[0] = 400 + tu_uniform(&r, -300, 300);
        p[1] = 300 + tu_uniform(&r, -200, 200);
        l[3 * i] = cos(a);
        l[3 * i + 1] = sin(a);
        l[3 * i + 2] = -(cos(a) * p[0] + sin(a) * p[1]);
    }
    assert_int_equal(poi_cond2_lines(N, l, &t), PO_OK);
    for (i = 0; i < N; i++) {
        double e[2] = {0, 0};
        int ok = poi_line_foot2(l + 3 * i, e);
        assert_true(ok);
        poi_cond2_apply_euclid(&t, e, f + 2 * i);
    }
    spread2(N, f, c, &rms, &mean);
    assert_true(fabs(c[0]) < 1e-13 && fabs(c[1]) < 1e-13);
    assert_true(fabs(rms - sqrt(2.0)) < 1e-13);
    for (i = 0; i < N; i++) { /* x on l: the foot plus a step along l */
        double e[2] = {0, 0};
        assert_true(poi_line_foot2(l + 3 * i, e) == 1);
        x[0] = e[0] - 50.0 * l[3 * i + 1];
        x[1] = e[1] + 50.0 * l[3 * i];
        x[2] = 1.0;
        poi_cond2_apply(&t, x, y);
        poi_cond2_apply_line(&t, l + 3 * i, lc);
        assert_true(fabs(lc[0] * y[0] + lc[1] * y[1] + lc[2]) <
                    1e-12 * (fabs(lc[0]) + fabs(lc[1]) + fabs(lc[2])));
    }
    /* an object line L = (d; m), m = p × d: the conditioned line contains S p */
    {
        poi_cond3 S = {0.01, {40, -20, 10}};
        double p[4] = {41, -18, 13, 1}, d[3] = {0.3, -0.5, 0.8}, L[6], Lc[6], ps[4], m[3];
        int k;
        memcpy(L, d, sizeof d);
        cross_(p, d, L + 3);
        poi_cond3_apply_line(&S, L, Lc);
        poi_cond3_apply(&S, p, ps);
        cross_(ps, Lc, m); /* m = p̃ × d */
        for (k = 0; k < 3; k++)
            assert_true(fabs(m[k] - Lc[3 + k]) < 1e-14);
        assert_true(poi_line_foot3(L, m));
    }
}

/* random conditionings of three images, far from the origin */
static void random_conds(tu_rng *r, poi_cond2 c[3])
{
    int k;
    for (k = 0; k < 3; k++) {
        c[k].s = tu_uniform(r, 1e-3, 1e-2);
        c[k].c[0] = tu_uniform(r, -3000, 3000);
        c[k].c[1] = tu_uniform(r, -3000, 3000);
    }
}

static void homog(const poi_cond2 *c, const double x[3], double y[3])
{
    double T[9];
    poi_cond2_matrix(c, T);
    matmul_(3, 3, 1, T, x, y);
}

static void uncondition_P_F_H(void **state)
{
    tu_rng r;
    poi_cond2 c[3];
    poi_cond3 S;
    double Pc[12], P[12], Fc[9], F[9], F2[9], Hc[9], H[9], H2[9];
    int t, k;
    (void)state;
    tu_seed(&r, 5);
    for (t = 0; t < 20; t++) {
        double X[4], Xc[4], x[3], xc[3], xt[3], x1[3], x2[3], y1[3], y2[3], a, b, nF = 0;
        random_conds(&r, c);
        S.s = tu_uniform(&r, 0.1, 10);
        for (k = 0; k < 3; k++)
            S.c[k] = tu_uniform(&r, -100, 100);
        for (k = 0; k < 12; k++)
            Pc[k] = tu_gauss(&r);
        for (k = 0; k < 9; k++) {
            Fc[k] = tu_gauss(&r);
            Hc[k] = tu_gauss(&r);
        }
        /* P X ≅ T⁻¹ P̃ X̃ */
        for (k = 0; k < 3; k++)
            X[k] = S.c[k] + tu_uniform(&r, -1, 1) / S.s;
        X[3] = 1.0;
        poi_cond3_apply(&S, X, Xc);
        poi_uncondition_P(c, &S, Pc, P);
        matmul_(3, 4, 1, P, X, x);
        matmul_(3, 4, 1, Pc, Xc, xc);
        homog(c, x, xt); /* T (P X) must be P̃ X̃ up to the scale 1 */
        for (k = 0; k < 3; k++)
            assert_true(fabs(xt[k] - xc[k]) < 1e-9 * (fabs(xc[0]) + fabs(xc[1]) + fabs(xc[2])));
        /* x1ᵀ F x2 = x̃1ᵀ F̃ x̃2 */
        for (k = 0; k < 2; k++) {
            x1[k] = c[0].c[k] + tu_uniform(&r, -1, 1) / c[0].s;
            x2[k] = c[1].c[k] + tu_uniform(&r, -1, 1) / c[1].s;
        }
        x1[2] = x2[2] = 1.0;
        poi_uncondition_F(c, c + 1, Fc, F);
        homog(c, x1, y1);
        homog(c + 1, x2, y2);
        a = bilinear_(x1, F, x2);
        b = bilinear_(y1, Fc, y2);
        for (k = 0; k < 9; k++)
            nF += fabs(Fc[k]);
        assert_true(fabs(a - b) < 1e-11 * nF);
        poi_condition_F(c, c + 1, F, F2);
        for (k = 0; k < 9; k++)
            assert_true(fabs(F2[k] - Fc[k]) < 1e-12 * nF);
        /* x̃1 ≅ H̃ x̃2 ⇔ x1 ≅ H x2, and condition ∘ uncondition = identity */
        poi_uncondition_H(c, c + 1, Hc, H);
        poi_condition_H(c, c + 1, H, H2);
        for (k = 0; k < 9; k++)
            assert_true(fabs(H2[k] - Hc[k]) < 1e-10 * (1.0 + fabs(Hc[k])));
        {
            double hx[3], hy[3], back[3];
            matmul_(3, 3, 1, H, x2, hx);
            matmul_(3, 3, 1, Hc, y2, hy);
            homog(c, hx, back);
            for (k = 0; k < 2; k++)
                assert_true(fabs(back[k] / back[2] - hy[k] / hy[2]) <
                            1e-9 * (1.0 + fabs(hy[k] / hy[2])));
        }
    }
}

/* Σ x1^i l2_j l3_k T_i^{jk} */
static double trilinear(const double T[27], const double x[3], const double l2[3],
                        const double l3[3])
{
    double s = 0;
    int i, j, k;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            for (k = 0; k < 3; k++)
                s += x[i] * l2[j] * l3[k] * T[9 * i + 3 * j + k];
    return s;
}

static void uncondition_T_transfer(void **state)
{
    tu_rng r;
    poi_cond2 c[3];
    double Tc[27], T[27];
    int t, k;
    (void)state;
    tu_seed(&r, 6);
    for (t = 0; t < 20; t++) {
        double x1[3], l2[3], l3[3], y1[3], m2[3], m3[3], a, b, nT = 0;
        random_conds(&r, c);
        for (k = 0; k < 27; k++) {
            Tc[k] = tu_gauss(&r);
            nT += fabs(Tc[k]);
        }
        poi_uncondition_T(c, Tc, T);
        x1[0] = c[0].c[0] + tu_uniform(&r, -1, 1) / c[0].s;
        x1[1] = c[0].c[1] + tu_uniform(&r, -1, 1) / c[0].s;
        x1[2] = 1.0;
        for (k = 0; k < 3; k++) {
            l2[k] = tu_gauss(&r);
            l3[k] = tu_gauss(&r);
        }
        homog(c, x1, y1);
        poi_cond2_apply_line(c + 1, l2, m2);
        poi_cond2_apply_line(c + 2, l3, m3);
        a = trilinear(T, x1, l2, l3);
        b = trilinear(Tc, y1, m2, m3);
        assert_true(fabs(a - b) < 1e-11 * nT * tu_absmax(m2, 3) * tu_absmax(m3, 3));
    }
}

static void degenerate_input(void **state)
{
    double x[3 * 5], e[2], nanx[6] = {1, 2, 1, NAN, 2, 1};
    double inf[6] = {1, 2, 0, 3, 4, 0}, l[6] = {0, 0, 1, 0, 0, 1}, uv[4] = {1, NAN, 3, 4};
    poi_cond2 c = {7, {8, 9}};
    struct { double s, c[9]; } u;
    poi_cond_acc acc;
    int i;
    (void)state;
    for (i = 0; i < 5; i++) { /* copies of one point: rounding, no spread */
        x[3 * i] = 0.1;
        x[3 * i + 1] = 0.7;
        x[3 * i + 2] = 1.0;
    }
    assert_int_equal(poi_cond2_points(5, x, 0, &c), PO_EDEGENERATE);
    assert_int_equal(poi_cond2_points(5, x, POI_COND_MEAN, &c), PO_EDEGENERATE);
    assert_true(c.s == 7 && c.c[0] == 8 && c.c[1] == 9); /* untouched on error */
    assert_int_equal(poi_cond2_points(2, inf, 0, &c), PO_EDEGENERATE);
    assert_int_equal(poi_cond2_points(2, inf, POI_COND_SKIP_INF, &c), PO_ETOOFEW);
    /* NaN: a point without Euclidean coordinates (the callers refuse it before, with
     * PO_ENONFINITE: po_conditioning2 here) */
    assert_int_equal(poi_cond2_points(2, nanx, 0, &c), PO_EDEGENERATE);
    assert_int_equal(po_conditioning2(2, nanx, u.c), PO_ENONFINITE);
    assert_int_equal(poi_cond2_points(0, x, 0, &c), PO_ETOOFEW);
    assert_int_equal(poi_cond2_lines(2, l, &c), PO_ETOOFEW); /* lines at infinity */
    assert_false(poi_line_foot2(l, e));
    assert_int_equal(poi_cond2_euclid(2, uv, 2, NULL, 0, &c), PO_EDEGENERATE);
    assert_int_equal(poi_cond2_euclid(2, uv, 2, NULL, POI_COND_SKIP_INF, &c), PO_EDEGENERATE);
    assert_true(c.s == 7);
    assert_int_equal(poi_cond_scale(2, 0, 5, 0.0, c.c, &u.s), PO_EDEGENERATE);
    assert_int_equal(poi_cond_scale(2, 0, 5, NAN, c.c, &u.s), PO_EDEGENERATE);
    poi_cond_acc_init(&acc);
    assert_int_equal(poi_cond_acc_finish2(&acc, &c), PO_EDEGENERATE); /* empty */
    for (i = 0; i < 5; i++) {
        double p[2] = {x[0], x[1]};
        poi_cond_acc_add(&acc, 2, p);
    }
    assert_int_equal(poi_cond_acc_finish2(&acc, &c), PO_EDEGENERATE);
    assert_true(poi_cond_at_infinity(inf, 3));
    assert_true(poi_cond_at_infinity(nanx + 3, 3) == 1 || !isfinite(nanx[3]));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(points_rms_and_mean),
        cmocka_unit_test(points3_rms),
        cmocka_unit_test(forms_agree),
        cmocka_unit_test(lines_feet),
        cmocka_unit_test(uncondition_P_F_H),
        cmocka_unit_test(uncondition_T_transfer),
        cmocka_unit_test(degenerate_input),
    };
    return cmocka_run_group_tests_name("conditioning", tests, NULL, NULL);
}
