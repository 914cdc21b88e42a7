/*
 * Regressions of the contract violations found by tests/fuzz/fuzz_api.c (issue 12 §6):
 * finite inputs whose products overflow gave Inf with PO_OK (now PO_ENONFINITE, outputs
 * untouched); po_trifocal_orientation looped in the SVD on the NaN of such an overflow;
 * the exchange writers wrote names that are not UTF-8, which the readers refuse, and wrote
 * the part of their text that fitted into a buffer too small (PO_EWORKSPACE: now
 * untouched). Each case also checks an ordinary input of the same function, which must
 * still give PO_OK.
 */
#include <float.h>
#include <string.h>

#include "porient.h"
#include "testutil.h"

#define BIG 1e300
#define SENT (-12345.0)

static void fill(double *v, size_t n)
{
    size_t i;
    for (i = 0; i < n; i++)
        v[i] = SENT;
}

static void assert_untouched(const double *v, size_t n)
{
    size_t i;
    for (i = 0; i < n; i++)
        assert_true(v[i] == SENT);
}

static void assert_finite(const double *v, size_t n)
{
    size_t i;
    for (i = 0; i < n; i++)
        assert_true(isfinite(v[i]));
}

static const double I3[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};

static void epipolar_lines_overflow(void **state)
{
    const double F[9] = {BIG, BIG, BIG, BIG, BIG, BIG, BIG, BIG, BIG};
    const double x[3] = {BIG, 1.0, 1.0}, y[3] = {1.0, 2.0, 1.0};
    double l[3];
    (void)state;
    fill(l, 3);
    assert_int_equal(po_epipolar_line1(F, x, l), PO_ENONFINITE);
    assert_untouched(l, 3);
    assert_int_equal(po_epipolar_line2(F, x, l), PO_ENONFINITE);
    assert_untouched(l, 3);
    assert_int_equal(po_epipolar_line1(I3, y, l), PO_OK);
    assert_vec_near(l, y, 3, 0.0);
    assert_int_equal(po_epipolar_line2(I3, y, l), PO_OK);
    assert_vec_near(l, y, 3, 0.0);
}

static void essential_overflow(void **state)
{
    const double R[9] = {BIG, 0, 0, 0, BIG, 0, 0, 0, BIG}, T[3] = {BIG, 0.0, 0.0};
    const double T1[3] = {1.0, 0.0, 0.0};
    double E[9];
    (void)state;
    fill(E, 9);
    assert_int_equal(po_essential_from_orientation(R, T, E), PO_ENONFINITE);
    assert_untouched(E, 9);
    assert_int_equal(po_essential_from_fundamental(R, R, I3, E), PO_ENONFINITE);
    assert_untouched(E, 9);
    assert_int_equal(po_essential_from_orientation(I3, T1, E), PO_OK);
    assert_near(E[5], -1.0, 0.0); /* S(T) for T = e1: E23 = −T1 */
    assert_int_equal(po_essential_from_fundamental(I3, I3, I3, E), PO_OK);
    assert_vec_near(E, I3, 9, 0.0);
}

static void calibration_overflow(void **state)
{
    double K[9];
    (void)state;
    fill(K, 9);
    assert_int_equal(po_calibration_from_params(BIG, BIG, 0.0, 0.0, 0.0, K), PO_ENONFINITE);
    assert_int_equal(po_calibration_from_params(BIG, 0.0, BIG, 0.0, 0.0, K), PO_ENONFINITE);
    assert_untouched(K, 9);
    assert_int_equal(po_calibration_from_params(BIG, 0.0, 0.0, 320.0, 240.0, K), PO_OK);
    assert_near(K[0], BIG, 0.0);
}

static void remove_offset_overflow(void **state)
{
    const double P[12] = {BIG, 0, 0, 0, 0, BIG, 0, 0, 0, 0, 1, 0};
    const double off[3] = {BIG, 0.0, 0.0}, off1[3] = {1.0, 2.0, 3.0};
    double Pw[12];
    (void)state;
    fill(Pw, 12);
    assert_int_equal(po_camera_remove_offset(P, off, Pw), PO_ENONFINITE);
    assert_untouched(Pw, 12);
    assert_int_equal(po_camera_remove_offset(P, off1, Pw), PO_OK);
    assert_near(Pw[3], -BIG, 0.0);
    assert_near(Pw[11], -3.0, 0.0);
}

static void correct_point_overflow(void **state)
{
    double d[8] = {-1e308, 0, -1e308, 0, -1e308, 0, -1e308, 0};
    po_grid g;
    const double xa[2] = {1e308, 0.0}, xb[2] = {1.0, 0.0};
    double x[2];
    (void)state;
    g.nx = g.ny = 2;
    g.x0 = g.y0 = 0.0;
    g.dx = g.dy = 10.0;
    g.d = d;
    fill(x, 2);
    assert_int_equal(po_correct_point(&g, xa, x), PO_ENONFINITE); /* 1e308 + 1e308 */
    assert_untouched(x, 2);
    assert_int_equal(po_correct_point(&g, xb, x), PO_OK);
    assert_near(x[0], 1.0 + 1e308, 0.0);
}

static void decompose_overflow(void **state)
{
    /* M = 1e-100 I passes the rank test (|det M| > 1e-12 ‖M‖³), X0 = −M⁻¹ p4 = −1e400 */
    const double P[12] = {1e-100, 0, 0, BIG, 0, 1e-100, 0, 0, 0, 0, 1e-100, 0};
    const double P1[12] = {1e-100, 0, 0, 1e-100, 0, 1e-100, 0, 0, 0, 0, 1e-100, 0};
    double K[9], R[9], X0[3], lam = SENT;
    (void)state;
    fill(K, 9);
    fill(R, 9);
    fill(X0, 3);
    assert_int_equal(po_decompose_krx(P, K, R, X0), PO_ENONFINITE);
    assert_int_equal(po_decompose_krx_ex(P, 0u, K, R, X0, &lam), PO_ENONFINITE);
    assert_untouched(K, 9);
    assert_untouched(R, 9);
    assert_untouched(X0, 3);
    assert_true(lam == SENT);
    assert_int_equal(po_decompose_krx(P1, K, R, X0), PO_OK);
    assert_near(X0[0], -1.0, 1e-15);
}

/* P1 = [I | 0], P2 = [I | −e1], P3 = [I | −e2]: the tensor is finite; scaled by 1e300,
 * its products r_i s4ᵀ overflow */
static void trifocal_from_projections_overflow(void **state)
{
    const double P1[12] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0};
    double P2[12] = {1, 0, 0, -1, 0, 1, 0, 0, 0, 0, 1, 0};
    double P3[12] = {1, 0, 0, 0, 0, 1, 0, -1, 0, 0, 1, 0};
    double T[27];
    int i;
    (void)state;
    assert_int_equal(po_trifocal_from_projections(P1, P2, P3, T), PO_OK);
    assert_finite(T, 27);
    for (i = 0; i < 12; i++) {
        P2[i] *= BIG;
        P3[i] *= BIG;
    }
    fill(T, 27);
    assert_int_equal(po_trifocal_from_projections(P1, P2, P3, T), PO_ENONFINITE);
    assert_untouched(T, 27);
}

static void trifocal_residuals_overflow(void **state)
{
    const double P1[12] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0};
    const double P2[12] = {1, 0, 0, -1, 0, 1, 0, 0, 0, 0, 1, 0};
    const double P3[12] = {1, 0, 0, 0, 0, 1, 0, -1, 0, 0, 1, 0};
    const double x[3] = {0.1, 0.2, 1.0}, xb[3] = {BIG, BIG, 1.0};
    const double la[3] = {BIG, 1.0, 1.0}, lb[3] = {1.0, BIG, 1.0}, lc[3] = {1.0, 1.0, BIG};
    double T[27], Tb[27], r[4];
    int i;
    (void)state;
    assert_int_equal(po_trifocal_from_projections(P1, P2, P3, T), PO_OK);
    for (i = 0; i < 27; i++)
        Tb[i] = T[i] * BIG;
    assert_int_equal(po_trifocal_residual_ppp(T, x, x, x, r), PO_OK);
    assert_finite(r, 4);
    fill(r, 4);
    assert_int_equal(po_trifocal_residual_ppp(Tb, xb, xb, xb, r), PO_ENONFINITE);
    assert_untouched(r, 4);
    assert_int_equal(po_trifocal_residual_pll(Tb, xb, xb, xb, r), PO_ENONFINITE);
    assert_untouched(r, 1);
    assert_int_equal(po_trifocal_residual_pll(T, x, x, x, r), PO_OK);
    assert_finite(r, 1);
    fill(r, 4);
    assert_int_equal(po_trifocal_residual_det_points(P1, P2, P3, la, lb, lc, r), PO_ENONFINITE);
    assert_untouched(r, 3);
    assert_int_equal(po_trifocal_residual_det_lines(P1, P2, P3, la, lb, lc, r), PO_ENONFINITE);
    assert_untouched(r, 3);
    assert_int_equal(po_trifocal_residual_det_points(P1, P2, P3, x, x, x, r), PO_OK);
    assert_finite(r, 3);
    assert_int_equal(po_trifocal_residual_det_lines(P1, P2, P3, x, x, x, r), PO_OK);
    assert_finite(r, 3);
    /* line transfer: l2ᵀ T_i l3 of 1e300-sized lines */
    fill(r, 4);
    assert_int_equal(po_trifocal_transfer_line(Tb, xb, xb, r), PO_ENONFINITE);
    assert_untouched(r, 3);
}

/* po_trifocal_orientation with a K whose normalised tensor overflows: its NaN went into the
 * SVD of the epipoles (LAPACK's dbdsqr looped forever on some, the fuzzer's hang) */
static void trifocal_orientation_overflow(void **state)
{
    const double P1[12] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0};
    const double P2[12] = {1, 0, 0, -1, 0, 1, 0, 0, 0, 0, 1, 0};
    const double P3[12] = {1, 0, 0, 0, 0, 1, 0, -1, 0, 0, 1, 0};
    const double Kb[9] = {1e100, 0, 0, 0, 1e100, 0, 0, 0, 1e100};
    const double x1[3] = {0.1, 0.2, 1.0}, x2[3] = {0.1, 0.2, 1.0};
    double T[27], R2[9], X2[3], R3[9], X3[3];
    int i;
    (void)state;
    assert_int_equal(po_trifocal_from_projections(P1, P2, P3, T), PO_OK);
    for (i = 0; i < 27; i++)
        T[i] *= 1e210; /* the normalised tensor, T times K1, overflows */
    fill(R2, 9);
    fill(X2, 3);
    fill(R3, 9);
    fill(X3, 3);
    assert_int_equal(po_trifocal_orientation(T, Kb, I3, I3, 1, x1, x2, R2, X2, R3, X3),
                     PO_ENONFINITE);
    assert_untouched(R2, 9);
    assert_untouched(X2, 3);
    assert_untouched(R3, 9);
    assert_untouched(X3, 3);
}

static void exchange_names_utf8(void **state)
{
    po_exchange_header h;
    po_camera c;
    char buf[4096];
    size_t need = 0, nc = 0, ng = 0;
    static const char *const bad[] = {"a\xff", "a\xc3", "\xc0\xaf", "\xed\xa0\x80x",
                                      "\xf4\x90\x80\x80"};
    size_t i;
    (void)state;
    po_exchange_header_init(&h);
    po_camera_init(&c);
    c.P[0] = c.P[5] = c.P[10] = 1.0;
    for (i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        strcpy(c.name, bad[i]);
        assert_int_equal(po_exchange_write(&h, 1, &c, 0, buf, sizeof buf, &need), PO_EINVAL);
        assert_int_equal(po_pix4d_write_pmatrix(1, &c, buf, sizeof buf, &need), PO_EINVAL);
    }
    strcpy(c.name, "Bild-\xc3\xa4\xe2\x82\xac\xf0\x9f\x93\xb7"); /* ä € 📷 */
    assert_int_equal(po_exchange_write(&h, 1, &c, 0, buf, sizeof buf, &need), PO_OK);
    assert_int_equal(po_exchange_read(buf, need, NULL, NULL, 0, NULL, 0, &nc, &ng, NULL), PO_OK);
    assert_int_equal(nc, 1);
}

/* every writer: a buffer one byte short (the text fits, its NUL does not) is untouched with
 * PO_EWORKSPACE and the right *needed; with that many bytes plus one the text is written */
static void assert_bytes(const char *b, size_t n, char c)
{
    size_t i;
    for (i = 0; i < n; i++)
        assert_true(b[i] == c);
}

static void writers_short_buffer(void **state)
{
    po_exchange_header h;
    po_camera c[2];
    const double off[3] = {1.5, -2.25, 1e6};
    char b1[4096], b2[4096];
    size_t need = 0, n1 = 0, n2 = 0, full;
    (void)state;
    po_exchange_header_init(&h);
    po_camera_init(&c[0]);
    po_camera_init(&c[1]);
    c[0].P[0] = c[0].P[5] = c[0].P[10] = 1.0;
    c[1] = c[0];
    c[1].P[3] = 2.0;
    strcpy(c[0].name, "a");
    strcpy(c[1].name, "b");
    c[0].width = c[1].width = 640;
    c[0].height = c[1].height = 480;

    assert_int_equal(po_exchange_write(&h, 2, c, 0, NULL, 0, &full), PO_EWORKSPACE);
    memset(b1, '#', sizeof b1);
    assert_int_equal(po_exchange_write(&h, 2, c, 0, b1, full, &need), PO_EWORKSPACE);
    assert_int_equal(need, full);
    assert_bytes(b1, sizeof b1, '#');
    assert_int_equal(po_exchange_write(&h, 2, c, 0, b1, full + 1, &need), PO_OK);
    assert_int_equal(strlen(b1), full);

    memset(b1, '#', sizeof b1);
    assert_int_equal(po_vgg_write(c[0].P, NULL, 0, &full), PO_EWORKSPACE);
    assert_int_equal(po_vgg_write(c[0].P, b1, full, &need), PO_EWORKSPACE);
    assert_int_equal(need, full);
    assert_bytes(b1, sizeof b1, '#');
    assert_int_equal(po_vgg_write(c[0].P, b1, full + 1, &need), PO_OK);
    assert_int_equal(strlen(b1), full);

    memset(b1, '#', sizeof b1);
    assert_int_equal(po_pix4d_write_pmatrix(2, c, NULL, 0, &full), PO_EWORKSPACE);
    assert_int_equal(po_pix4d_write_pmatrix(2, c, b1, full, &need), PO_EWORKSPACE);
    assert_int_equal(need, full);
    assert_bytes(b1, sizeof b1, '#');
    assert_int_equal(po_pix4d_write_pmatrix(2, c, b1, full + 1, &need), PO_OK);
    assert_int_equal(strlen(b1), full);

    memset(b1, '#', sizeof b1);
    assert_int_equal(po_pix4d_write_offset(off, NULL, 0, &full), PO_EWORKSPACE);
    assert_int_equal(po_pix4d_write_offset(off, b1, full, &need), PO_EWORKSPACE);
    assert_int_equal(need, full);
    assert_bytes(b1, sizeof b1, '#');
    assert_int_equal(po_pix4d_write_offset(off, b1, full + 1, &need), PO_OK);
    assert_int_equal(strlen(b1), full);

    /* COLMAP: one buffer large enough, the other one byte short: neither is written */
    memset(b1, '#', sizeof b1);
    memset(b2, '#', sizeof b2);
    assert_int_equal(po_colmap_write(2, c, PO_ORIGIN_CORNER, PO_YAXIS_DOWN, 0, NULL, 0, &n1,
                                     NULL, 0, &n2),
                     PO_EWORKSPACE);
    assert_int_equal(po_colmap_write(2, c, PO_ORIGIN_CORNER, PO_YAXIS_DOWN, 0, b1, sizeof b1,
                                     &need, b2, n2, &full),
                     PO_EWORKSPACE);
    assert_int_equal(need, n1);
    assert_int_equal(full, n2);
    assert_bytes(b1, sizeof b1, '#');
    assert_bytes(b2, sizeof b2, '#');
    assert_int_equal(po_colmap_write(2, c, PO_ORIGIN_CORNER, PO_YAXIS_DOWN, 0, b1, n1 + 1,
                                     &need, b2, n2 + 1, &full),
                     PO_OK);
    assert_int_equal(strlen(b1), n1);
    assert_int_equal(strlen(b2), n2);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(epipolar_lines_overflow),
        cmocka_unit_test(essential_overflow),
        cmocka_unit_test(calibration_overflow),
        cmocka_unit_test(remove_offset_overflow),
        cmocka_unit_test(correct_point_overflow),
        cmocka_unit_test(decompose_overflow),
        cmocka_unit_test(trifocal_from_projections_overflow),
        cmocka_unit_test(trifocal_residuals_overflow),
        cmocka_unit_test(trifocal_orientation_overflow),
        cmocka_unit_test(exchange_names_utf8),
        cmocka_unit_test(writers_short_buffer),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
