/*
 * Contracts of the public functions under bad input (issue 12, section 6): every status a
 * header lists is reachable and each one is tested here or in the part's own test file;
 * outputs are untouched on error; no NaN with PO_OK; sizes from a caller's n that do not
 * fit in size_t are refused instead of wrapping around. Each case is a minimal call.
 */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "porient.h"
#include "testutil.h"

#ifdef PORIENT_NO_MALLOC
#define HAVE_MALLOC 0 /* the build without an allocator: runs take caller memory */
#else
#define HAVE_MALLOC 1
#endif

/* a workspace for the robust runs below (the no-malloc build needs one) */
static double run_ws[1 << 13];

/* ---- workspace sizes from a huge n ------------------------------------------------- */

static int dummy_minimal(void *user, const size_t *idx, double *models)
{
    (void)user, (void)idx;
    models[0] = models[1] = 0.0;
    return 1;
}

static double dummy_residual(void *user, const double *model, size_t i)
{
    (void)user, (void)model, (void)i;
    return 0.0;
}

static int dummy_refit(void *user, size_t k, const size_t *idx, const double *w,
                       double *model)
{
    (void)user, (void)k, (void)idx, (void)w, (void)model;
    return 0;
}

static void two_dof_model(po_robust_model *m)
{
    memset(m, 0, sizeof *m);
    m->size = sizeof *m;
    m->sample_size = 2;
    m->model_dim = 2;
    m->max_models = 1;
    m->minimal = dummy_minimal;
    m->residual = dummy_residual;
    m->refit = dummy_refit;
}

static void workspace_size_never_wraps(void **state)
{
    po_robust_model m;
    size_t n;
    (void)state;
    two_dof_model(&m);
    /* the issue's values: 48 and 2920 bytes before */
    assert_int_equal(po_robust_workspace_size(&m, SIZE_MAX / 16), 0);
    assert_int_equal(po_robust_workspace_size(NULL, SIZE_MAX / 2), 0);
    assert_int_equal(po_robust_workspace_size(NULL, SIZE_MAX), 0);
    /* wherever a size is given, it holds at least 2 doubles an observation for the engine,
     * 12 for the built-ins (no wrap-around below them) */
    for (n = 1; n != 0 && n < SIZE_MAX / 2; n = 2 * n + 1) {
        size_t a = po_robust_workspace_size(&m, n), b = po_robust_workspace_size(NULL, n);
        if (a)
            assert_true(a / 16 >= n);
        if (b)
            assert_true(b / 96 >= n);
    }
    assert_true(po_robust_workspace_size(&m, 1000) > 0);
    assert_true(po_robust_workspace_size(NULL, 1000) > 0);
}

static void ransac_huge_n_is_refused(void **state)
{
    po_robust_model m;
    po_robust_options o;
    double model[2] = {7.0, 7.0}, ws[64];
    (void)state;
    two_dof_model(&m);
    assert_int_equal(po_ransac(&m, NULL, SIZE_MAX / 16, NULL, model, NULL, NULL), PO_ENOMEM);
    assert_int_equal(po_ransac(&m, NULL, SIZE_MAX, NULL, model, NULL, NULL), PO_ENOMEM);
    po_robust_options_init(&o);
    o.workspace = ws;
    o.workspace_size = sizeof ws;
    assert_int_equal(po_ransac(&m, NULL, SIZE_MAX / 16, &o, model, NULL, NULL), PO_ENOMEM);
    /* n (sizeof(size_t) + sizeof(double)) bytes: beyond size_t for SIZE_MAX / 8 anywhere, for
     * the issue's SIZE_MAX / 16 where size_t has 64 bits */
    assert_int_equal(po_robust_refine(&m, NULL, SIZE_MAX / 8, PO_MEST_TUKEY, 1.0, 3, NULL, 0,
                                      model),
                     PO_ENOMEM);
    assert_int_equal(po_robust_refine(&m, NULL, SIZE_MAX / 8, PO_MEST_TUKEY, 1.0, 3, ws,
                                      sizeof ws, model),
                     PO_ENOMEM);
    if (sizeof(size_t) == 8)
        assert_int_equal(po_robust_refine(&m, NULL, SIZE_MAX / 16, PO_MEST_TUKEY, 1.0, 3, ws,
                                          sizeof ws, model),
                         PO_ENOMEM);
    assert_true(model[0] == 7.0 && model[1] == 7.0);
}

static void builtin_huge_n_is_refused(void **state)
{
    double x[24] = {0}, X[32] = {0}, F[9] = {0}, K[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1}, T[27];
    size_t huge[] = {SIZE_MAX, SIZE_MAX / 2, SIZE_MAX / 16};
    size_t i;
    (void)state;
    for (i = 0; i < 3; i++) {
        size_t n = huge[i];
        assert_int_equal(po_ransac_fundamental(n, x, x, NULL, F, NULL, NULL), PO_EINVAL);
        assert_int_equal(po_ransac_essential(n, x, x, K, K, NULL, F, NULL, NULL), PO_EINVAL);
        assert_int_equal(po_ransac_dlt(n, x, X, NULL, T, NULL, NULL), PO_EINVAL);
        assert_int_equal(po_ransac_trifocal(n, x, x, x, NULL, T, NULL, NULL), PO_EINVAL);
        assert_int_equal(po_refine_fundamental(n, x, x, PO_MEST_TUKEY, 1, 1, F), PO_EINVAL);
        assert_int_equal(po_refine_essential(n, x, x, K, K, PO_MEST_TUKEY, 1, 1, F), PO_EINVAL);
        assert_int_equal(po_refine_dlt(n, x, X, PO_MEST_TUKEY, 1, 1, T), PO_EINVAL);
        assert_int_equal(po_refine_trifocal(n, x, x, x, PO_MEST_TUKEY, 1, 1, T), PO_EINVAL);
        assert_int_equal(po_fundamental_8pt(n, x, x, F), PO_EINVAL);
        assert_int_equal(po_essential_8pt(n, x, x, F), PO_EINVAL);
        assert_int_equal(po_dlt(n, x, X, T), PO_EINVAL);
        assert_int_equal(po_dlt_lines(n, x, X, T), PO_EINVAL);
        assert_int_equal(po_dlt_points_lines(n, x, X, 0, NULL, NULL, NULL, T), PO_EINVAL);
        assert_int_equal(po_dlt_points_lines(0, NULL, NULL, n, x, X, NULL, T), PO_EINVAL);
        assert_int_equal(po_refine_projection(n, x, X, T), PO_EINVAL);
        assert_int_equal(po_conditioning2(n, x, F), PO_EINVAL);
        assert_int_equal(po_conditioning3(n, X, T), PO_EINVAL);
        assert_int_equal(po_relative_orientation(K, n, x, x, F, T), PO_EINVAL);
        assert_int_equal(po_triangulate_points(T, T, n, x, x, 0, X, NULL), PO_EINVAL);
        assert_int_equal(po_trifocal_linear(n, x, x, x, 0, NULL, NULL, NULL, T), PO_EINVAL);
        assert_int_equal(po_trifocal_linear(0, NULL, NULL, NULL, n, x, x, x, T), PO_EINVAL);
        assert_int_equal(po_trifocal_algebraic(n, x, x, x, 0, NULL, NULL, NULL, T), PO_EINVAL);
        assert_int_equal(po_trifocal_optimal(n, x, x, x, T, NULL, NULL, NULL), PO_EINVAL);
        assert_int_equal(po_trifocal_optimal_segments(n, x, x, x, 0, NULL, NULL, NULL, T, NULL,
                                                      NULL, NULL),
                         PO_EINVAL);
        assert_int_equal(po_trifocal_optimal_segments(0, NULL, NULL, NULL, n, x, x, x, T, NULL,
                                                      NULL, NULL),
                         PO_EINVAL);
        assert_int_equal(po_trifocal_orientation(T, K, K, K, n, x, x, F, X, F, X), PO_EINVAL);
        assert_int_equal(po_trifocal_euclidean(n, x, x, x, 0, NULL, NULL, NULL, K, K, K, T, F,
                                               X, F, X),
                         PO_EINVAL);
    }
}

/* ---- outputs untouched on error ------------------------------------------------------ */

static const char exchange_dup[] =
    "porient-cameras 1.0\nunits m\norigin centre\nyaxis down\n"
    "image a\nsize 0 0\nP 1 0 0 0 0 1 0 0 0 0 1 0\n"
    "image b\nsize 0 0\nP 1 0 0 1 0 1 0 0 0 0 1 0\n"
    "image a\nsize 0 0\nP 1 0 0 2 0 1 0 0 0 0 1 0\n"
    "end\n";

static void fill_cams(po_camera *c, size_t n)
{
    memset(c, 0x5a, n * sizeof *c);
}

static int cams_untouched(const po_camera *c, size_t n)
{
    const unsigned char *b = (const unsigned char *)c;
    size_t i;
    for (i = 0; i < n * sizeof *c; i++)
        if (b[i] != 0x5a)
            return 0;
    return 1;
}

static void exchange_read_duplicate_writes_nothing(void **state)
{
    po_camera cams[3];
    po_exchange_header h;
    po_parse_error err;
    size_t n = 99, ng = 99;
    (void)state;
    /* the query does not compare names */
    assert_int_equal(po_exchange_read(exchange_dup, sizeof exchange_dup - 1, NULL, NULL, 0,
                                      NULL, 0, &n, &ng, NULL),
                     PO_OK);
    assert_int_equal(n, 3);
    fill_cams(cams, 3);
    memset(&h, 0x5a, sizeof h);
    assert_int_equal(po_exchange_read(exchange_dup, sizeof exchange_dup - 1, &h, cams, 3, NULL,
                                      0, &n, &ng, &err),
                     PO_EPARSE);
    assert_int_equal(err.line, 11);
    assert_non_null(strstr(err.message, "duplicate image name 'a'"));
    assert_true(cams_untouched(cams, 3));
    assert_true(((unsigned char *)&h)[0] == 0x5a);
}

static void exchange_read_many_names(void **state)
{
    /* more names than one chunk of the uniqueness check: a repeat across chunks is found,
     * at the line of the later one, and distinct names pass */
    const size_t N = 300;
    size_t cap = 64 * N + 64, len = 0, i, n, ng;
    char *buf = malloc(cap);
    po_camera *cams = malloc(N * sizeof *cams);
    po_parse_error err;
    (void)state;
    assert_non_null(buf);
    assert_non_null(cams);
    len += (size_t)sprintf(buf + len, "porient-cameras 1.0\nunits m\norigin centre\nyaxis down\n");
    for (i = 0; i < N; i++)
        len += (size_t)sprintf(buf + len, "image img%zu\nsize 0 0\nP 1 0 0 %zu 0 1 0 0 0 0 1 0\n",
                               i, i);
    len += (size_t)sprintf(buf + len, "end\n");
    assert_int_equal(po_exchange_read(buf, len, NULL, cams, N, NULL, 0, &n, &ng, &err), PO_OK);
    assert_int_equal(n, N);
    assert_string_equal(cams[N - 1].name, "img299");
    /* image 290 renamed to img200 (both beyond the first chunk of 128 names): the repeat
     * is at its line, 4 + 3·290 + 1 */
    {
        char *p = strstr(buf, "image img290\n");
        assert_non_null(p);
        memcpy(p, "image img200\n", 13);
    }
    fill_cams(cams, N);
    assert_int_equal(po_exchange_read(buf, len, NULL, cams, N, NULL, 0, &n, &ng, &err),
                     PO_EPARSE);
    assert_int_equal(err.line, 5 + 3 * 290);
    assert_true(cams_untouched(cams, N));
    free(buf);
    free(cams);
}

static void pix4d_read_duplicate_writes_nothing(void **state)
{
    static const char pm[] = "a 1 0 0 0 0 1 0 0 0 0 1 0\n"
                             "b 1 0 0 1 0 1 0 0 0 0 1 0\n"
                             "a 1 0 0 2 0 1 0 0 0 0 1 0\n";
    po_camera cams[3];
    po_parse_error err;
    size_t n;
    (void)state;
    fill_cams(cams, 3);
    assert_int_equal(po_pix4d_read_pmatrix(pm, sizeof pm - 1, cams, 3, &n, &err), PO_EPARSE);
    assert_int_equal(err.line, 3);
    assert_true(cams_untouched(cams, 3));
}

static void colmap_read_duplicate_writes_nothing(void **state)
{
    static const char ct[] = "1 PINHOLE 100 80 50 50 50 40\n";
    static const char it[] = "1 1 0 0 0 0 0 0 1 a\n\n"
                             "2 1 0 0 0 1 0 0 1 b\n\n"
                             "3 1 0 0 0 2 0 0 1 a\n\n";
    po_camera cams[3];
    po_parse_error err;
    size_t n;
    (void)state;
    fill_cams(cams, 3);
    assert_int_equal(po_colmap_read(ct, sizeof ct - 1, it, sizeof it - 1, PO_ORIGIN_CORNER,
                                    PO_YAXIS_DOWN, cams, 3, &n, &err),
                     PO_EPARSE);
    assert_int_equal(err.line, 5);
    assert_true(cams_untouched(cams, 3));
}

static void camera_at(po_camera *c, const char *name, double tx)
{
    static const double P[12] = {100, 0, 50, 0, 0, 100, 40, 0, 0, 0, 1, 0};
    po_camera_init(c);
    strcpy(c->name, name);
    memcpy(c->P, P, sizeof P);
    c->P[3] = 100 * tx;
    c->width = 100;
    c->height = 80;
}

static void colmap_write_error_writes_nothing(void **state)
{
    po_camera cams[2];
    char cb[4096], ib[4096];
    size_t cn = 0, in = 0;
    (void)state;
    camera_at(&cams[0], "a", 0);
    camera_at(&cams[1], "b", 1);
    cams[1].width = cams[1].height = 0; /* the issue's camera of size 0 × 0 */
    memset(cb, 'x', sizeof cb);
    memset(ib, 'x', sizeof ib);
    assert_int_equal(po_colmap_write(2, cams, PO_ORIGIN_CORNER, PO_YAXIS_DOWN, 0, cb, sizeof cb,
                                     &cn, ib, sizeof ib, &in),
                     PO_EINVAL);
    assert_true(cb[0] == 'x' && ib[0] == 'x');
    /* a name twice, which po_colmap_read refuses */
    cams[1].width = 100;
    cams[1].height = 80;
    strcpy(cams[1].name, "a");
    assert_int_equal(po_colmap_write(2, cams, PO_ORIGIN_CORNER, PO_YAXIS_DOWN, 0, cb, sizeof cb,
                                     &cn, ib, sizeof ib, &in),
                     PO_EINVAL);
    assert_true(cb[0] == 'x' && ib[0] == 'x');
    strcpy(cams[1].name, "b");
    assert_int_equal(po_colmap_write(2, cams, PO_ORIGIN_CORNER, PO_YAXIS_DOWN, 0, cb, sizeof cb,
                                     &cn, ib, sizeof ib, &in),
                     PO_OK);
    assert_int_equal(strlen(cb), cn);
    assert_int_equal(strlen(ib), in);
}

/* ---- writers refuse what their readers refuse ---------------------------------------- */

static void writers_refuse_unreadable_names(void **state)
{
    static const char *const bad[] = {"a\xff", "\xc3", "a\xc2\x85", "\xef\xbb\xbf" "a",
                                      "\xed\xa0\x80", "a b", "a#", NULL};
    po_exchange_header h;
    po_camera cams[2];
    char buf[8192], cb[4096];
    size_t need, cn, k;
    po_parse_error err;
    (void)state;
    po_exchange_header_init(&h);
    camera_at(&cams[0], "ok", 0);
    camera_at(&cams[1], "b", 1);
    for (k = 0; bad[k]; k++) {
        strcpy(cams[1].name, bad[k]);
        assert_int_equal(po_exchange_write(&h, 2, cams, 0, buf, sizeof buf, &need), PO_EINVAL);
        assert_int_equal(po_pix4d_write_pmatrix(2, cams, buf, sizeof buf, &need), PO_EINVAL);
        assert_int_equal(po_colmap_write(2, cams, PO_ORIGIN_CORNER, PO_YAXIS_DOWN, 0, cb,
                                         sizeof cb, &cn, buf, sizeof buf, &need),
                         PO_EINVAL);
    }
    /* a name without its NUL is not read past the array */
    memset(cams[1].name, 'z', sizeof cams[1].name);
    assert_int_equal(po_exchange_write(&h, 2, cams, 0, buf, sizeof buf, &need), PO_EINVAL);
    assert_int_equal(po_pix4d_write_pmatrix(2, cams, buf, sizeof buf, &need), PO_EINVAL);
    /* two cameras of one name: pix4d's reader refuses them, so does its writer */
    strcpy(cams[1].name, "ok");
    assert_int_equal(po_pix4d_write_pmatrix(2, cams, buf, sizeof buf, &need), PO_EINVAL);
    assert_int_equal(po_exchange_write(&h, 2, cams, 0, buf, sizeof buf, &need), PO_EINVAL);
    /* and a non-ASCII UTF-8 name goes through both ways */
    strcpy(cams[1].name, "caf\xc3\xa9");
    assert_int_equal(po_pix4d_write_pmatrix(2, cams, buf, sizeof buf, &need), PO_OK);
    {
        po_camera back[2];
        size_t n;
        assert_int_equal(po_pix4d_read_pmatrix(buf, need, back, 2, &n, &err), PO_OK);
        assert_string_equal(back[1].name, cams[1].name);
    }
    assert_int_equal(po_exchange_write(&h, 2, cams, 0, buf, sizeof buf, &need), PO_OK);
    {
        po_camera back[2];
        size_t n, ng;
        assert_int_equal(po_exchange_read(buf, need, NULL, back, 2, NULL, 0, &n, &ng, &err),
                         PO_OK);
        assert_string_equal(back[1].name, cams[1].name);
    }
}

static void writers_refuse_unreadable_P(void **state)
{
    po_camera cams[1];
    char buf[4096];
    size_t need;
    (void)state;
    camera_at(&cams[0], "a", 0);
    cams[0].P[8] = cams[0].P[9] = cams[0].P[10] = 0.0; /* left 3×3 singular */
    assert_int_equal(po_pix4d_write_pmatrix(1, cams, buf, sizeof buf, &need), PO_EDEGENERATE);
    assert_int_equal(po_vgg_write(cams[0].P, buf, sizeof buf, &need), PO_EDEGENERATE);
}

static void exchange_read_null_buffer(void **state)
{
    size_t n, ng;
    (void)state;
    assert_int_equal(po_exchange_read(NULL, 0, NULL, NULL, 0, NULL, 0, &n, &ng, NULL),
                     PO_EPARSE); /* an empty text, as documented */
    assert_int_equal(po_exchange_read(NULL, 1, NULL, NULL, 0, NULL, 0, &n, &ng, NULL),
                     PO_EINVAL);
    assert_int_equal(po_exchange_read("", 0, NULL, NULL, 0, NULL, 0, NULL, &ng, NULL),
                     PO_EINVAL);
    /* the importers likewise: an empty text is text, NULL with a length is not */
    {
        double P[12], o[3];
        po_camera c[1];
        assert_int_equal(po_vgg_read(NULL, 0, P, NULL), PO_EPARSE);
        assert_int_equal(po_vgg_read(NULL, 4, P, NULL), PO_EINVAL);
        assert_int_equal(po_pix4d_read_offset(NULL, 0, o, NULL), PO_EPARSE);
        n = 9;
        assert_int_equal(po_pix4d_read_pmatrix(NULL, 0, c, 1, &n, NULL), PO_OK);
        assert_int_equal(n, 0);
        assert_int_equal(po_pix4d_read_pmatrix(NULL, 2, c, 1, &n, NULL), PO_EINVAL);
        n = 9;
        assert_int_equal(po_colmap_read(NULL, 0, NULL, 0, PO_ORIGIN_CORNER, PO_YAXIS_DOWN, c, 1,
                                        &n, NULL),
                         PO_OK);
        assert_int_equal(n, 0);
        assert_int_equal(po_colmap_read(NULL, 0, NULL, 3, PO_ORIGIN_CORNER, PO_YAXIS_DOWN, c, 1,
                                        &n, NULL),
                         PO_EINVAL);
    }
}


/* ---- no NaN with PO_OK ---------------------------------------------------------------- */

static int all_finite(const double *v, size_t n)
{
    size_t i;
    for (i = 0; i < n; i++)
        if (!isfinite(v[i]))
            return 0;
    return 1;
}

static void fundamental_from_orientation_huge_entry(void **state)
{
    double K[9] = {800, 0, 320, 0, 800, 240, 0, 0, 1}, I[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
    double R[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1}, T[3] = {1, 0.2, 0.1}, F[9], G[9];
    (void)state;
    R[4] = 1e300; /* the issue's input: not a rotation, but finite */
    assert_int_equal(po_fundamental_from_orientation(K, I, K, R, T, F), PO_OK);
    assert_true(all_finite(F, 9));
    /* the same F as from R scaled down (F is defined up to a positive scale) */
    R[4] = 1e300 / 1e290, T[0] *= 1e10, T[1] *= 1e10, T[2] *= 1e10;
    {
        int i;
        for (i = 0; i < 9; i++)
            if (i != 4)
                R[i] /= 1e290;
    }
    assert_int_equal(po_fundamental_from_orientation(K, I, K, R, T, G), PO_OK);
    assert_vec_near(F, G, 9, 1e-12);
}

static void grid_with_nan_node(void **state)
{
    double d[8] = {0.5, 0.5, 0.5, 0.5, 0.5, 0.5, 0.5, 0.5}, out[2] = {7, 7}, xa[2] = {1, 1};
    po_grid g;
    (void)state;
    g.nx = g.ny = 2;
    g.x0 = g.y0 = 0.0;
    g.dx = g.dy = 10.0;
    g.d = d;
    assert_int_equal(po_grid_eval(&g, 1, 1, out), PO_OK);
    assert_near(out[0], 0.5, 1e-15);
    out[0] = out[1] = 7;
    d[6] = NAN; /* the node (1, 1) */
    assert_int_equal(po_grid_eval(&g, 1, 1, out), PO_ENONFINITE);
    assert_int_equal(po_correct_point(&g, xa, out), PO_ENONFINITE);
    assert_int_equal(po_uncorrect_point(&g, xa, out), PO_ENONFINITE);
    assert_true(out[0] == 7 && out[1] == 7);
    d[6] = HUGE_VAL;
    assert_int_equal(po_grid_eval(&g, 1, 1, out), PO_ENONFINITE);
}

static void camera_triplet(double P1[12], double P2[12], double P3[12])
{
    static const double A[12] = {800, 0, 320, 0, 0, 800, 240, 0, 0, 0, 1, 0};
    static const double B[12] = {780, 30, 330, -800, -20, 810, 250, 40, 0.02, 0.01, 1, 0.1};
    static const double C[12] = {820, -20, 300, 300, 10, 790, 230, -900, -0.01, 0.03, 1, 0.2};
    memcpy(P1, A, sizeof A);
    memcpy(P2, B, sizeof B);
    memcpy(P3, C, sizeof C);
}

static void trilinear_residuals_overflow(void **state)
{
    double P1[12], P2[12], P3[12], T[27], x1[3] = {300, 200, 1}, x2[3] = {310, 190, 1};
    double x3[3] = {290, 210, 1}, l[3] = {1, 2, -700}, r[4] = {7, 7, 7, 7}, r1 = 7;
    int i;
    (void)state;
    camera_triplet(P1, P2, P3);
    assert_int_equal(po_trifocal_from_projections(P1, P2, P3, T), PO_OK);
    assert_int_equal(po_trifocal_residual_lll(T, l, l, l, r), PO_OK);
    assert_true(all_finite(r, 3));
    for (i = 0; i < 27; i++)
        T[i] *= 1e303; /* as the issue's tensor scaled by 1e300: T finite, the residual not */
    for (i = 0; i < 4; i++)
        r[i] = 7;
    assert_true(all_finite(T, 27));
    assert_int_equal(po_trifocal_residual_lll(T, l, l, l, r), PO_ENONFINITE);
    assert_int_equal(po_trifocal_residual_ppp(T, x1, x2, x3, r), PO_ENONFINITE);
    assert_int_equal(po_trifocal_residual_pll(T, x1, l, l, &r1), PO_ENONFINITE);
    assert_true(r[0] == 7 && r[3] == 7 && r1 == 7);
    for (i = 0; i < 12; i++)
        P2[i] *= 1e300, P3[i] *= 1e300;
    /* with cameras scaled by 1e300: PO_OK only with finite values, else r untouched */
    {
        po_status st = po_trifocal_residual_det_points(P1, P2, P3, x1, x2, x3, r);
        assert_true(st == PO_OK ? all_finite(r, 3) : st == PO_ENONFINITE && r[0] == 7);
        st = po_trifocal_residual_det_lines(P1, P2, P3, l, l, l, r);
        assert_true(st == PO_OK ? all_finite(r, 3) : st == PO_ENONFINITE);
    }
}

/* ---- a NaN is never incident ---------------------------------------------------------- */

static void nan_is_not_incident(void **state)
{
    double X[4] = {0.3, -0.2, 0.5, 1}, Y[4] = {1, 0.4, -0.3, 1}, L[6], A[4], x[3] = {1, 2, 1};
    double l[3] = {1, 1, -3}, Z[4] = {0, 0, 0, 1};
    (void)state;
    po_join_points3(X, Y, L);
    po_join_point_line(Z, L, A); /* the plane through L and Z: X and Y lie on it */
    assert_int_equal(po_incident_point_line3(X, L, 1e-12), 1);
    X[0] = NAN; /* the issue's X = (NaN, −0.2, 0.5, 1) */
    assert_int_equal(po_incident_point_line3(X, L, 1e-12), 0);
    assert_int_equal(po_incident_point_plane(X, A, 1e-12), 0);
    assert_int_equal(po_incident_point_plane(Y, A, 1e-12), 1);
    assert_int_equal(po_incident_point_line2(x, l, 1e-12), 1);
    x[1] = NAN;
    assert_int_equal(po_incident_point_line2(x, l, 1e-12), 0);
    assert_int_equal(po_lines_intersect(L, L, 1e-12), 1);
    L[5] = NAN;
    assert_int_equal(po_lines_intersect(L, L, 1e-12), 0);
    assert_true(isnan(po_line_plucker(L)));
    {
        double v[3] = {NAN, 1, 1};
        assert_int_equal(po_normalize(3, v), PO_ENONFINITE);
    }
}

/* ---- degeneracies by tolerance ------------------------------------------------------- */

static void conditioning_of_copies(void **state)
{
    double x[60], X[80], T[16];
    int i;
    (void)state;
    for (i = 0; i < 20; i++) {
        x[3 * i] = 0.1, x[3 * i + 1] = 0.7, x[3 * i + 2] = 1.0; /* 20 · 0.1 / 20 ≠ 0.1 */
        X[4 * i] = 0.1, X[4 * i + 1] = 0.7, X[4 * i + 2] = 1.3, X[4 * i + 3] = 1.0;
    }
    assert_int_equal(po_conditioning2(20, x, T), PO_EDEGENERATE);
    assert_int_equal(po_conditioning3(20, X, T), PO_EDEGENERATE);
    for (i = 0; i < 20; i++)
        x[3 * i] = 3, x[3 * i + 1] = 4; /* an exact mean (the issue: already degenerate) */
    assert_int_equal(po_conditioning2(20, x, T), PO_EDEGENERATE);
    x[0] = 3 + 1e-9; /* a genuine, if small, spread */
    assert_int_equal(po_conditioning2(20, x, T), PO_OK);
}

/* the epipoles as Euclidean points */
static void epipole_points(const double P1[12], const double P2[12], double x1[3],
                           double x2[3])
{
    int i;
    assert_int_equal(po_epipoles_from_projections(P1, P2, x1, x2), PO_OK);
    for (i = 0; i < 2; i++) {
        x1[i] /= x1[2];
        x2[i] /= x2[2];
    }
    x1[2] = x2[2] = 1.0;
}

static void distances_at_the_epipoles(void **state)
{
    double P1[12], P2[12], P3[12], F[9], e1[3], e2[3], d = 7;
    (void)state;
    camera_triplet(P1, P2, P3);
    assert_int_equal(po_fundamental_from_projections(P1, P2, F), PO_OK);
    epipole_points(P1, P2, e1, e2);
    assert_int_equal(po_sampson_distance(F, e1, e2, &d), PO_EDEGENERATE);
    assert_int_equal(po_symmetric_epipolar_distance(F, e1, e2, &d), PO_EDEGENERATE);
    assert_true(d == 7);
    /* one pixel off the epipoles: defined */
    e1[0] += 1, e2[1] += 1;
    assert_int_equal(po_sampson_distance(F, e1, e2, &d), PO_OK);
    assert_true(isfinite(d));
    assert_int_equal(po_symmetric_epipolar_distance(F, e1, e2, &d), PO_OK);
}

static void triangulate_optimal_at_the_epipoles(void **state)
{
    double P1[12], P2[12], P3[12], e1[3], e2[3], X[8] = {7, 7, 7, 7}, c1[3] = {7}, c2[3];
    double x1[6], x2[6];
    size_t nd = 0;
    (void)state;
    camera_triplet(P1, P2, P3);
    epipole_points(P1, P2, e1, e2);
    assert_int_equal(po_triangulate(P1, P2, e1, e2, X), PO_EDEGENERATE);
    assert_int_equal(po_triangulate_optimal(P1, P2, e1, e2, X, c1, c2), PO_EDEGENERATE);
    assert_true(X[0] == 7 && c1[0] == 7);
    memcpy(x1, e1, sizeof e1);
    memcpy(x2, e2, sizeof e2);
    x1[3] = 300, x1[4] = 200, x1[5] = 1, x2[3] = 310, x2[4] = 190, x2[5] = 1;
    assert_int_equal(po_triangulate_points(P1, P2, 2, x1, x2, 1, X, &nd), PO_OK);
    assert_int_equal(nd, 1);
    assert_true(X[0] == 0 && X[1] == 0 && X[2] == 0 && X[3] == 0);
    assert_true(X[7] != 0);
}

static void trifocal_optimal_rotation_about_centre1(void **state)
{
    double bases[2] = {0.0, 1.0};
    int k;
    (void)state;
    for (k = 0; k < 2; k++) {
        tu_rng r;
        double K[9], R1[9], R2[9], R3[9], P1[12], P2[12], P3[12], X[48], x1[36], x2[36], x3[36];
        double c[3] = {0, 0, 10}, h[3] = {3, 3, 3}, C1[3] = {0, 0, 0}, C3[3] = {2, 0.3, 0};
        double C2[3] = {0, 0, 0}, t2[3] = {1, 0.5, 10}, T[27] = {7}, Q2[12] = {7}, rms = 7;
        C2[0] = bases[k];
        tu_seed(&r, 5);
        tu_random_K(&r, K);
        tu_look_at(C1, c, 0, R1);
        tu_look_at(C2, t2, 0.2, R2); /* k = 0: camera 2 rotated about camera 1's centre */
        tu_look_at(C3, c, -0.1, R3);
        tu_compose(K, R1, C1, P1);
        tu_compose(K, R2, C2, P2);
        tu_compose(K, R3, C3, P3);
        tu_random_points(&r, 12, c, h, X);
        tu_project(P1, 12, X, 0.3, &r, x1);
        tu_project(P2, 12, X, 0.3, &r, x2);
        tu_project(P3, 12, X, 0.3, &r, x3);
        if (!HAVE_MALLOC) {
            assert_int_equal(po_trifocal_optimal(12, x1, x2, x3, T, Q2, NULL, &rms),
                             PO_EUNSUPPORTED);
        } else if (k == 0) {
            assert_int_equal(po_trifocal_optimal(12, x1, x2, x3, T, Q2, NULL, &rms),
                             PO_EDEGENERATE);
            assert_int_equal(po_trifocal_optimal_segments(12, x1, x2, x3, 0, NULL, NULL, NULL, T,
                                                          Q2, NULL, &rms),
                             PO_EDEGENERATE);
            assert_true(T[0] == 7 && Q2[0] == 7 && rms == 7);
        } else {
            assert_int_equal(po_trifocal_optimal(12, x1, x2, x3, T, Q2, NULL, &rms), PO_OK);
            assert_true(rms < 0.3);
            assert_int_equal(po_trifocal_optimal_segments(12, x1, x2, x3, 0, NULL, NULL, NULL, T,
                                                          Q2, NULL, &rms),
                             PO_OK);
        }
    }
}


/* ---- PO_OK only with finite outputs, over huge, tiny and subnormal inputs ------------- */

/* each call: PO_OK implies finite outputs, and no kernel failure on finite input */
#define SWEEP(call, out, n)                                                                   \
    do {                                                                                      \
        po_status st_;                                                                        \
        memset(o, 0, sizeof o);                                                               \
        st_ = call;                                                                           \
        if ((st_ == PO_OK && !all_finite(out, n)) || st_ == PO_ELAPACK)                       \
            fail_msg("%s with inputs of scale %g: status %d", #call, v, (int)st_);            \
    } while (0)

static void extreme_scales_give_finite_or_error(void **state)
{
    int i, k;
    (void)state;
    static const double vals[] = {1e300, 1.7e308, 1e-300, 4.9e-324, 1e154, 1e-160};
    for (k = 0; k < 6; k++) {
        double v = vals[k], A[64], B[64], C[64], D[64], o[256];
        int ns;
        for (i = 0; i < 64; i++) { /* arbitrary patterns of one scale; D of scale 1 */
            A[i] = v * ((i * 7 % 13) - 6.0 + 0.5);
            B[i] = v * ((i * 5 % 11) - 5.0 + 0.25);
            C[i] = v * ((i * 3 % 7) - 3.0 + 0.125);
            D[i] = (i * 11 % 17) - 8.0 + 0.3;
        }
        A[8] = v;
        SWEEP(po_fundamental_from_projections(A, B, o), o, 9);
        SWEEP(po_fundamental_from_orientation(A, B, C, D, A, o), o, 9);
        SWEEP(po_fundamental_from_orientation(D, A, D, B, C, o), o, 9);
        SWEEP(po_epipoles_from_fundamental(A, o, o + 3), o, 6);
        SWEEP(po_epipoles_from_projections(A, B, o, o + 3), o, 6);
        SWEEP(po_epipolar_line1(A, B, o), o, 3);
        SWEEP(po_epipolar_line1(D, A, o), o, 3);
        SWEEP(po_cameras_from_fundamental(A, o, o + 12), o, 24);
        SWEEP(po_sampson_distance(A, B, C, o), o, 1);
        SWEEP(po_sampson_distance(D, B, C, o), o, 1);
        SWEEP(po_symmetric_epipolar_distance(A, B, C, o), o, 1);
        SWEEP(po_symmetric_epipolar_distance(D, B, C, o), o, 1);
        SWEEP(po_fundamental_7pt(A, B, o, &ns), o, 9);
        SWEEP(po_focal_lengths_from_fundamental(A, B, C, o, o + 1), o, 2);
        SWEEP(po_focal_lengths_from_fundamental(D, B, C, o, o + 1), o, 2);
        SWEEP(po_essential_from_orientation(A, B, o), o, 9);
        SWEEP(po_essential_from_orientation(D, B, o), o, 9);
        SWEEP(po_essential_from_fundamental(A, B, C, o), o, 9);
        SWEEP(po_essential_from_fundamental(D, B, D, o), o, 9);
        SWEEP(po_fundamental_from_essential(A, B, C, o), o, 9);
        SWEEP(po_fundamental_from_essential(D, A, D, o), o, 9);
        SWEEP(po_essential_project(A, o), o, 9);
        SWEEP(po_essential_5pt(A, B, o, &ns), o, 9);
        SWEEP(po_relative_orientation(A, 8, B, C, o, o + 9), o, 12);
        SWEEP(po_relative_orientation(D, 8, B, C, o, o + 9), o, 12);
        SWEEP(po_triangulate(A, B, C, D, o), o, 4);
        SWEEP(po_triangulate(D, D+12, A, B, o), o, 4);
        SWEEP(po_triangulate_optimal(A, B, C, D, o, o + 4, o + 7), o, 10);
        SWEEP(po_triangulate_optimal(D, D+12, A, B, o, o + 4, o + 7), o, 10);
        SWEEP(po_projection_centre(A, o), o, 4);
        SWEEP(po_decompose_krx(A, o, o + 9, o + 18), o, 21);
        SWEEP(po_decompose_krx_ex(A, 0, o, o + 9, o + 18, o + 21), o, 22);
        SWEEP(po_dlt(8, B, A, o), o, 12);
        SWEEP(po_dlt(8, A, B, o), o, 12);
        SWEEP(po_dlt_lines(10, A, B, o), o, 12);
        SWEEP(po_dlt_lines(10, D, A, o), o, 12);
        SWEEP(po_dlt_points_lines(4, A, B, 4, C, D, NULL, o), o, 12);
        SWEEP(po_dlt_points_lines(4, D, A, 4, D, A, NULL, o), o, 12);
        memcpy(o + 100, A, 96);
        {
            po_status st = po_refine_projection(8, B, C, o + 100);
            assert_true(st != PO_OK || all_finite(o + 100, 12));
        }
        SWEEP(po_fundamental_8pt(8, A, B, o), o, 9);
        SWEEP(po_fundamental_8pt(8, D, A, o), o, 9);
        SWEEP(po_essential_8pt(8, A, B, o), o, 9);
        SWEEP(po_trifocal_from_projections(A, B, C, o), o, 27);
        SWEEP(po_trifocal_from_projections(D, A, B, o), o, 27);
        SWEEP(po_trifocal_transfer(A, B, C, o), o, 3);
        SWEEP(po_trifocal_transfer(D, B, C, o), o, 3);
        SWEEP(po_trifocal_transfer_line(A, B, C, o), o, 3);
        SWEEP(po_trifocal_transfer_line(D, B, C, o), o, 3);
        SWEEP(po_trifocal_residual_det_points(A, B, C, D, A, B, o), o, 3);
        SWEEP(po_trifocal_residual_det_lines(A, B, C, D, A, B, o), o, 3);
        SWEEP(po_trifocal_linear(7, A, B, C, 0, NULL, NULL, NULL, o), o, 27);
        SWEEP(po_trifocal_algebraic(7, A, B, C, 0, NULL, NULL, NULL, o), o, 27);
        SWEEP(po_trifocal_epipoles(A, o, o + 3), o, 6);
        SWEEP(po_trifocal_fundamental(A, o, o + 9), o, 18);
        SWEEP(po_trifocal_projections(A, o, o + 12), o, 24);
        SWEEP(po_trifocal_orientation(A, D, D + 9, D + 18, 3, B, C, o, o + 9, o + 12, o + 21), o, 24);
        SWEEP(po_calibration_to_params(A, o), o, 5);
        SWEEP(po_calibration_from_params(v, v, 0.1, v, v, o), o, 9);
        SWEEP(po_rotation_from_quaternion(A, o), o, 9);
        SWEEP(po_normalize(4, A), A, 4);
        SWEEP(po_normalize_euclidean(4, B), B, 4);
        SWEEP(po_conditioning2(8, A, o), o, 9);
        SWEEP(po_conditioning3(8, A, o), o, 16);
        SWEEP(po_camera_remove_offset(A, B, o), o, 12);
    }
}


/* ---- every listed code reached: the ones no part's own test file calls -------------- */

static int cancel_now(void *user, size_t it, size_t bound, size_t inliers)
{
    (void)user, (void)it, (void)bound, (void)inliers;
    return 1;
}

/* n points of a box seen by the triplet (pixels, w = 1) */
static void triplet_scene(size_t n, double *x1, double *x2, double *x3, double *X)
{
    double P1[12], P2[12], P3[12], c[3] = {0, 0, 10}, h[3] = {3, 3, 3};
    tu_rng r;
    tu_seed(&r, 99);
    camera_triplet(P1, P2, P3);
    P2[3] = 300, P3[7] = -200; /* distinct centres, as in camera_triplet */
    tu_random_points(&r, n, c, h, X);
    tu_project(P1, n, X, 0.0, &r, x1);
    tu_project(P2, n, X, 0.0, &r, x2);
    tu_project(P3, n, X, 0.0, &r, x3);
}

static void robust_cancel_and_workspace(void **state)
{
    double x1[60], x2[60], x3[60], X[80], K[9] = {800, 0, 320, 0, 800, 240, 0, 0, 1};
    double out[27] = {7}, ws[8];
    po_robust_options o;
    (void)state;
    triplet_scene(20, x1, x2, x3, X);
    po_robust_options_init(&o);
    o.workspace = run_ws;
    o.workspace_size = sizeof run_ws;
    assert_true(po_robust_workspace_size(NULL, 20) <= sizeof run_ws);
    o.progress = cancel_now;
    assert_int_equal(po_ransac_fundamental(20, x1, x2, &o, out, NULL, NULL), PO_ECANCELLED);
    assert_int_equal(po_ransac_essential(20, x1, x2, K, K, &o, out, NULL, NULL), PO_ECANCELLED);
    assert_int_equal(po_ransac_dlt(20, x1, X, &o, out, NULL, NULL), PO_ECANCELLED);
    assert_int_equal(po_ransac_trifocal(20, x1, x2, x3, &o, out, NULL, NULL), PO_ECANCELLED);
    assert_true(out[0] == 7);
    po_robust_options_init(&o);
    o.workspace = ws;
    o.workspace_size = sizeof ws;
    assert_int_equal(po_ransac_fundamental(20, x1, x2, &o, out, NULL, NULL), PO_EWORKSPACE);
    assert_int_equal(po_ransac_essential(20, x1, x2, K, K, &o, out, NULL, NULL), PO_EWORKSPACE);
    assert_int_equal(po_ransac_dlt(20, x1, X, &o, out, NULL, NULL), PO_EWORKSPACE);
    assert_int_equal(po_ransac_trifocal(20, x1, x2, x3, &o, out, NULL, NULL), PO_EWORKSPACE);
    assert_true(out[0] == 7);
}

static int failing_refit(void *user, size_t k, const size_t *idx, const double *w,
                         double *model)
{
    (void)user, (void)k, (void)idx, (void)w, (void)model;
    return 1;
}

static void refine_codes(void **state)
{
    double x1[60], x2[60], x3[60], X[80], K[9] = {800, 0, 320, 0, 800, 240, 0, 0, 1};
    double Ks[9] = {0}, F[9] = {0, 0, 0, 0, 0, -1, 0, 1, 0}, m2[2] = {1, 2};
    double same[60];
    po_robust_model m;
    int i;
    (void)state;
    triplet_scene(20, x1, x2, x3, X);
    assert_int_equal(po_refine_essential(20, x1, x2, Ks, K, PO_MEST_TUKEY, 1, 3, F),
                     PO_EDEGENERATE); /* a singular K */
    assert_int_equal(po_refine_essential(5, x1, x2, K, K, PO_MEST_TUKEY, 1, 3, F), PO_ETOOFEW);
    F[0] = NAN;
    assert_int_equal(po_refine_essential(20, x1, x2, K, K, PO_MEST_TUKEY, 1, 3, F),
                     PO_ENONFINITE);
    F[0] = 0;
    for (i = 0; i < 60; i++) /* one point twenty times: no 8-point refit */
        same[i] = x1[i % 3];
    assert_int_equal(po_refine_fundamental(20, same, same, PO_MEST_TUKEY, 1, 3, F),
                     HAVE_MALLOC ? PO_EDEGENERATE : PO_EUNSUPPORTED);
    two_dof_model(&m);
    m.refit = failing_refit;
    assert_int_equal(po_robust_refine(&m, NULL, 10, PO_MEST_HUBER, 1, 2, run_ws, sizeof run_ws,
                                      m2),
                     PO_EDEGENERATE);
    assert_true(m2[0] == 1 && m2[1] == 2);
}

static void three_image_codes(void **state)
{
    double x1[60], x2[60], x3[60], X[80], T[27] = {7}, seg[40], K[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
    double R2[9], X02[3], R3[9], X03[3];
    int i;
    (void)state;
    triplet_scene(20, x1, x2, x3, X);
    assert_int_equal(po_trifocal_linear(6, x1, x2, x3, 0, NULL, NULL, NULL, T), PO_ETOOFEW);
    assert_int_equal(po_trifocal_algebraic(6, x1, x2, x3, 0, NULL, NULL, NULL, T), PO_ETOOFEW);
    x2[4] = NAN;
    assert_int_equal(po_trifocal_algebraic(20, x1, x2, x3, 0, NULL, NULL, NULL, T),
                     PO_ENONFINITE);
    assert_int_equal(po_trifocal_optimal(20, x1, x2, x3, T, NULL, NULL, NULL), PO_ENONFINITE);
    assert_int_equal(po_trifocal_optimal_segments(20, x1, x2, x3, 0, NULL, NULL, NULL, T, NULL,
                                                  NULL, NULL),
                     PO_ENONFINITE);
    x2[4] = 1;
    for (i = 0; i < 40; i++)
        seg[i] = 100 + i;
    seg[2] = seg[0], seg[3] = seg[1]; /* a segment of zero length */
    assert_int_equal(po_trifocal_optimal_segments(7, x1, x2, x3, 10, seg, seg, seg, T, NULL,
                                                  NULL, NULL),
                     PO_EDEGENERATE);
    for (i = 0; i < 20; i++) /* all points on one image ray: coplanar with the centre */
        x1[3 * i] = x1[0], x1[3 * i + 1] = x1[1];
    assert_int_equal(po_trifocal_euclidean(20, x1, x2, x3, 0, NULL, NULL, NULL, K, K, K, T, R2,
                                           X02, R3, X03),
                     PO_EDEGENERATE);
    assert_true(T[0] == 7);
}

static void two_image_codes(void **state)
{
    double P1[12], P2[12], P3[12], x[6] = {300, 200, 1, 310, 190, 1}, X[8] = {7};
    double E[9] = {0, 0, 0, 0, 0, -1, 0, 1, 0}, K[9] = {800, 0, 320, 0, 800, 240, 0, 0, 1};
    double F[9];
    size_t nd;
    (void)state;
    camera_triplet(P1, P2, P3);
    /* equal centres: F = 0 for the optimal method */
    assert_int_equal(po_triangulate_points(P1, P1, 2, x, x, 1, X, &nd), PO_EDEGENERATE);
    assert_true(X[0] == 7);
    assert_int_equal(po_fundamental_from_essential(NULL, K, K, F), PO_EINVAL);
    assert_int_equal(po_fundamental_from_essential(E, K, NULL, F), PO_EINVAL);
    {
        double Pd[12] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0, 1}, Kd[9], Rd[9], Xd[3], lam;
        assert_int_equal(po_decompose_krx_ex(Pd, 0, Kd, Rd, Xd, &lam), PO_EDEGENERATE);
        assert_int_equal(po_decompose_krx_ex(P1, 2u, Kd, Rd, Xd, &lam), PO_EINVAL);
    }
}

static void geometry_codes(void **state)
{
    double X[8] = {1, 2, 3, 1, 2, 3, 4, 1}, T[16], Xi[8] = {1, 2, 3, 0, 2, 1, 0, 0};
    (void)state;
    assert_int_equal(po_conditioning3(0, X, T), PO_ETOOFEW);
    assert_int_equal(po_conditioning3(2, Xi, T), PO_ETOOFEW); /* no finite point */
    X[5] = NAN;
    assert_int_equal(po_conditioning3(2, X, T), PO_ENONFINITE);
    assert_int_equal(po_conditioning3(2, NULL, T), PO_EINVAL);
}

static void exchange_codes(void **state)
{
    static const char ct[] = "1 PINHOLE 100 80 50 50 50 40\n";
    static const char it[] = "1 1 0 0 0 0 0 0 1 a\n\n2 1 0 0 0 1 0 0 1 b\n\n";
    double P[12] = {100, 0, 50, 0, 0, 100, 40, 0, 0, 0, 1, 0}, off[3] = {1, 2, 3}, v[12];
    po_camera cams[2], one[1];
    po_grid g;
    char buf[4096], small[4], cb[4096];
    size_t n, need, cn;
    po_parse_error err;
    (void)state;
    /* po_camera_remove_offset */
    off[1] = NAN;
    assert_int_equal(po_camera_remove_offset(P, off, v), PO_ENONFINITE);
    off[1] = 2;
    /* COLMAP */
    assert_int_equal(po_colmap_read(ct, sizeof ct - 1, it, sizeof it - 1, 7, PO_YAXIS_DOWN,
                                    cams, 2, &n, &err),
                     PO_EINVAL);
    assert_int_equal(po_colmap_read(ct, sizeof ct - 1, it, sizeof it - 1, PO_ORIGIN_CORNER,
                                    PO_YAXIS_DOWN, one, 1, &n, &err),
                     PO_EWORKSPACE);
    assert_int_equal(n, 2);
    assert_int_equal(po_colmap_read(ct, sizeof ct - 1, it, sizeof it - 1, PO_ORIGIN_CORNER,
                                    PO_YAXIS_DOWN, cams, 2, &n, &err),
                     PO_OK);
    assert_int_equal(po_colmap_write(2, cams, PO_ORIGIN_CORNER, PO_YAXIS_DOWN, 0, small,
                                     sizeof small, &cn, buf, sizeof buf, &need),
                     PO_EWORKSPACE);
    cams[1].P[0] = NAN;
    assert_int_equal(po_colmap_write(2, cams, PO_ORIGIN_CORNER, PO_YAXIS_DOWN, 0, cb,
                                     sizeof cb, &cn, buf, sizeof buf, &need),
                     PO_ENONFINITE);
    memset(cams[1].P + 8, 0, 3 * sizeof(double));
    cams[1].P[0] = 100;
    assert_int_equal(po_colmap_write(2, cams, PO_ORIGIN_CORNER, PO_YAXIS_DOWN, 0, cb,
                                     sizeof cb, &cn, buf, sizeof buf, &need),
                     PO_EDEGENERATE);
    /* Pix4D */
    assert_int_equal(po_pix4d_read_offset(NULL, 3, off, &err), PO_EINVAL);
    assert_int_equal(po_pix4d_read_offset("1 2 3\n", 6, NULL, &err), PO_EINVAL);
    assert_int_equal(po_pix4d_read_pmatrix(NULL, 3, cams, 2, &n, &err), PO_EINVAL);
    assert_int_equal(po_pix4d_read_pmatrix("", 0, cams, 2, NULL, &err), PO_EINVAL);
    assert_int_equal(po_pix4d_write_offset(NULL, buf, sizeof buf, &need), PO_EINVAL);
    assert_int_equal(po_pix4d_write_offset(off, small, sizeof small, &need), PO_EWORKSPACE);
    off[0] = HUGE_VAL;
    assert_int_equal(po_pix4d_write_offset(off, buf, sizeof buf, &need), PO_ENONFINITE);
    camera_at(&cams[0], "a", 0);
    assert_int_equal(po_pix4d_write_pmatrix(1, cams, small, sizeof small, &need),
                     PO_EWORKSPACE);
    cams[0].P[5] = NAN;
    assert_int_equal(po_pix4d_write_pmatrix(1, cams, buf, sizeof buf, &need), PO_ENONFINITE);
    /* VGG */
    assert_int_equal(po_vgg_write(NULL, buf, sizeof buf, &need), PO_EINVAL);
    assert_int_equal(po_vgg_write(P, NULL, 5, &need), PO_EINVAL);
    P[2] = NAN;
    assert_int_equal(po_vgg_write(P, buf, sizeof buf, &need), PO_ENONFINITE);
    /* grids */
    g.nx = g.ny = 2, g.x0 = g.y0 = 0, g.dx = g.dy = 1, g.d = v;
    assert_int_equal(po_uncorrect_point(&g, NULL, v), PO_EINVAL);
    g.dx = 0;
    assert_int_equal(po_uncorrect_point(&g, off, v + 8), PO_EINVAL);
    /* the reader that allocates never runs out of room */
    {
        po_camera *c = NULL;
        assert_int_equal(po_exchange_read_alloc(exchange_dup, sizeof exchange_dup - 1, NULL, &c,
                                                &n, &err),
                         HAVE_MALLOC ? PO_EPARSE : PO_EUNSUPPORTED);
        assert_null(c);
    }
}

/* CONTRACT_TESTS_MORE */

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(workspace_size_never_wraps),
        cmocka_unit_test(ransac_huge_n_is_refused),
        cmocka_unit_test(builtin_huge_n_is_refused),
        cmocka_unit_test(exchange_read_duplicate_writes_nothing),
        cmocka_unit_test(exchange_read_many_names),
        cmocka_unit_test(pix4d_read_duplicate_writes_nothing),
        cmocka_unit_test(colmap_read_duplicate_writes_nothing),
        cmocka_unit_test(colmap_write_error_writes_nothing),
        cmocka_unit_test(writers_refuse_unreadable_names),
        cmocka_unit_test(writers_refuse_unreadable_P),
        cmocka_unit_test(exchange_read_null_buffer),
        cmocka_unit_test(fundamental_from_orientation_huge_entry),
        cmocka_unit_test(grid_with_nan_node),
        cmocka_unit_test(trilinear_residuals_overflow),
        cmocka_unit_test(nan_is_not_incident),
        cmocka_unit_test(conditioning_of_copies),
        cmocka_unit_test(distances_at_the_epipoles),
        cmocka_unit_test(triangulate_optimal_at_the_epipoles),
        cmocka_unit_test(trifocal_optimal_rotation_about_centre1),
        cmocka_unit_test(extreme_scales_give_finite_or_error),
        cmocka_unit_test(robust_cancel_and_workspace),
        cmocka_unit_test(refine_codes),
        cmocka_unit_test(three_image_codes),
        cmocka_unit_test(two_image_codes),
        cmocka_unit_test(geometry_codes),
        cmocka_unit_test(exchange_codes),
        /* CONTRACT_TESTS_LIST */
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
