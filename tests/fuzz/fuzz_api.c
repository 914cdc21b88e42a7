/*
 * Contract fuzzer of the whole public API (issue 12 §6): every PO_API function of the
 * headers in include/porient/ is fed random sizes (0, the minimal counts, a few more, and huge
 * counts with NULL arrays), values from a palette (ordinary numbers, ±0, ±1e300, ±1e-310
 * denormals, NaN, ±Inf, DBL_MAX, raw bytes) and degenerate configurations (repeated,
 * collinear, coplanar points, points at infinity, equal centres, planar scenes), mostly as
 * perturbed synthetic scenes so that the estimators get past their checks. Asserted, with
 * abort() and a message naming the function, the status and the input:
 *   - the status is one the function's header comment lists (table `contract` below);
 *   - on an error every output is untouched (output buffers are filled with a sentinel
 *     before the call and compared after it; in/out arguments keep their input);
 *   - on PO_OK every double output is finite, and a required NULL pointer never gives
 *     PO_OK;
 *   - ASan + UBSan: no out-of-bounds access (inputs live in exact-size heap blocks), no
 *     undefined behaviour.
 * Robust estimators run with small n and max_iterations ≤ 40 so that an input takes
 * milliseconds.
 *
 * Not checked beyond ASan/UBSan: the void functions (geometry.h joins and meets, the
 * projections of one_image.h, po_rotation_from_opk/_axis_angle: "NaN in, NaN out", no
 * status), the model values of po_ransac/po_robust_refine (the caller's callbacks make
 * them), the text of the writers. The contract table notes where a header is not explicit.
 *
 * libFuzzer (clang, -Dfuzz=true):
 *   CC=clang meson setup build-fuzz -Dfuzz=true -Db_sanitize=address,undefined -Db_lundef=false
 *   ninja -C build-fuzz tests/fuzz/fuzz_api
 *   build-fuzz/tests/fuzz/fuzz_api -max_total_time=60 -max_len=1024 -len_control=0 \
 *       scratch-dir tests/fuzz/corpus_api   (new inputs go to the first directory)
 * Without libFuzzer (-DPO_FUZZ_DRIVER, the meson test fuzz-api-replay): the files named on
 * the command line (directories: every file in them), then N inputs from a fixed PRNG
 * (PO_FUZZ_RUNS, default 500).
 */
#define _POSIX_C_SOURCE 200809L /* dirent.h of the replay driver */
#include <float.h>
#include <stddef.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "porient.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

/* ---- the contract: documented status codes of every function ------------------------ */

#define B(c) (1u << (c))
#define OK B(PO_OK)
#define INV B(PO_EINVAL)
#define NONF B(PO_ENONFINITE)
#define FEW B(PO_ETOOFEW)
#define DEG B(PO_EDEGENERATE)
#define NOCONV B(PO_ENOCONVERGE)
#define NOMEM B(PO_ENOMEM)
#define LAPK B(PO_ELAPACK)
#define PARSE B(PO_EPARSE)
#define EIO_ B(PO_EIO)
#define CHEIR B(PO_ECHEIRALITY)
#define CANC B(PO_ECANCELLED)
#define WS B(PO_EWORKSPACE)
#define UNSUP B(PO_EUNSUPPORTED)

/* Taken from the header comments. Where a header is not explicit the note says so. */
static const struct contract {
    const char *name;
    unsigned codes;
} contract[] = {
    /* geometry.h */
    {"po_normalize", OK | INV | NONF | DEG},
    {"po_normalize_euclidean", OK | INV | NONF | DEG},
    {"po_conditioning2", OK | INV | FEW | NONF | DEG},
    {"po_conditioning3", OK | INV | FEW | NONF | DEG},
    /* camera.h */
    {"po_calibration_from_params", OK | INV | NONF | DEG},
    {"po_calibration_to_params", OK | INV | NONF | DEG},
    {"po_rotation_to_opk", OK | INV | NONF},
    {"po_rotation_from_quaternion", OK | INV | NONF | DEG},
    {"po_rotation_to_quaternion", OK | INV | NONF},
    {"po_rotation_to_axis_angle", OK | INV | NONF},
    /* one_image.h */
    {"po_projection_centre", OK | INV | NONF | DEG},
    {"po_dlt", OK | INV | FEW | NONF | DEG | LAPK},
    {"po_dlt_lines", OK | INV | FEW | NONF | DEG | LAPK},
    {"po_dlt_points_lines", OK | INV | FEW | NONF | DEG | LAPK},
    {"po_refine_projection", OK | INV | FEW | NONF | DEG},
    {"po_decompose_krx", OK | INV | NONF | DEG},
    {"po_decompose_krx_ex", OK | INV | NONF | DEG},
    /* two_images.h */
    {"po_fundamental_from_projections", OK | INV | NONF | DEG},
    {"po_fundamental_from_orientation", OK | INV | NONF | DEG},
    {"po_epipoles_from_fundamental", OK | INV | NONF | DEG | LAPK},
    {"po_epipoles_from_projections", OK | INV | NONF | DEG},
    {"po_epipolar_line1", OK | INV | NONF},
    {"po_epipolar_line2", OK | INV | NONF},
    {"po_cameras_from_fundamental", OK | INV | NONF | DEG | LAPK},
    {"po_sampson_distance", OK | INV | NONF | DEG},
    {"po_symmetric_epipolar_distance", OK | INV | NONF | DEG},
    {"po_fundamental_8pt", OK | INV | FEW | NONF | DEG | LAPK},
    {"po_fundamental_7pt", OK | INV | NONF | DEG},
    {"po_focal_lengths_from_fundamental", OK | INV | NONF | DEG | LAPK},
    /* relative.h */
    {"po_essential_from_orientation", OK | INV | NONF | DEG},
    {"po_essential_from_fundamental", OK | INV | NONF},
    {"po_fundamental_from_essential", OK | INV | NONF | DEG},
    {"po_essential_project", OK | INV | NONF | DEG | LAPK},
    {"po_essential_5pt", OK | INV | NONF | DEG},
    {"po_essential_8pt", OK | INV | FEW | NONF | DEG | LAPK},
    {"po_relative_orientation", OK | INV | FEW | NONF | DEG | CHEIR | LAPK},
    {"po_triangulate", OK | INV | NONF | DEG},
    {"po_triangulate_optimal", OK | INV | NONF | DEG},
    {"po_triangulate_points", OK | INV | FEW | NONF | DEG},
    /* three_images.h */
    {"po_trifocal_from_projections", OK | INV | NONF | DEG},
    {"po_trifocal_transfer", OK | INV | NONF | DEG},
    {"po_trifocal_transfer_line", OK | INV | NONF | DEG},
    {"po_trifocal_residual_ppp", OK | INV | NONF},
    {"po_trifocal_residual_pll", OK | INV | NONF},
    {"po_trifocal_residual_lll", OK | INV | NONF},
    {"po_trifocal_residual_det_points", OK | INV | NONF},
    {"po_trifocal_residual_det_lines", OK | INV | NONF},
    {"po_trifocal_linear", OK | INV | NONF | FEW | DEG | LAPK},
    {"po_trifocal_algebraic", OK | INV | NONF | FEW | DEG | LAPK},
    {"po_trifocal_optimal", OK | INV | FEW | NONF | DEG | LAPK | NOMEM | UNSUP},
    {"po_trifocal_optimal_segments", OK | INV | FEW | NONF | DEG | LAPK | NOMEM | UNSUP},
    {"po_trifocal_epipoles", OK | INV | NONF | DEG | LAPK},
    {"po_trifocal_fundamental", OK | INV | NONF | DEG | LAPK},
    {"po_trifocal_projections", OK | INV | NONF | DEG | LAPK},
    {"po_trifocal_orientation", OK | INV | FEW | NONF | DEG | CHEIR | LAPK},
    /* "the codes of po_trifocal_linear and po_trifocal_orientation" */
    {"po_trifocal_euclidean", OK | INV | FEW | NONF | DEG | CHEIR | LAPK},
    /* robust.h */
    {"po_ransac", OK | INV | NONF | FEW | DEG | CANC | WS | NOMEM | UNSUP},
    {"po_robust_refine", OK | INV | FEW | NONF | DEG | WS | NOMEM | UNSUP},
    {"po_ransac_fundamental", OK | INV | FEW | NONF | DEG | CANC | WS | NOMEM | UNSUP},
    /* "as po_ransac_fundamental" */
    {"po_ransac_essential", OK | INV | FEW | NONF | DEG | CANC | WS | NOMEM | UNSUP},
    {"po_ransac_dlt", OK | INV | FEW | NONF | DEG | CANC | WS | NOMEM | UNSUP},
    {"po_ransac_trifocal", OK | INV | FEW | NONF | DEG | CANC | WS | NOMEM | UNSUP},
    {"po_refine_fundamental", OK | INV | FEW | NONF | DEG | NOMEM | UNSUP},
    {"po_refine_essential", OK | INV | FEW | NONF | DEG | NOMEM | UNSUP},
    {"po_refine_dlt", OK | INV | FEW | NONF | DEG | NOMEM | UNSUP},
    {"po_refine_trifocal", OK | INV | FEW | NONF | DEG | NOMEM | UNSUP},
    /* exchange.h */
    {"po_exchange_read", OK | INV | PARSE | WS},
    {"po_exchange_read_alloc", OK | INV | PARSE | NOMEM | UNSUP},
    {"po_exchange_read_path", OK | INV | PARSE | NOMEM | UNSUP | EIO_},
    {"po_exchange_write", OK | INV | NONF | DEG | WS},
    /* not listed in its comment beyond "PO_EIO on failure": the codes of
     * po_exchange_write, and (file comment) PO_EUNSUPPORTED without stdio; it allocates,
     * so PO_ENOMEM */
    {"po_exchange_write_path", OK | INV | NONF | DEG | WS | EIO_ | NOMEM | UNSUP},
    {"po_grid_eval", OK | INV | NONF},
    {"po_correct_point", OK | INV | NONF},
    {"po_uncorrect_point", OK | INV | NONF | NOCONV},
    {"po_convention_matrix", OK | INV},
    {"po_camera_remove_offset", OK | INV | NONF},
    {"po_vgg_read", OK | INV | PARSE},
    {"po_vgg_write", OK | INV | NONF | DEG | WS},
    {"po_pix4d_read_offset", OK | INV | PARSE},
    {"po_pix4d_read_pmatrix", OK | INV | PARSE | WS},
    {"po_pix4d_write_pmatrix", OK | INV | NONF | DEG | WS},
    {"po_pix4d_write_offset", OK | INV | NONF | WS},
    {"po_colmap_read", OK | INV | PARSE | WS},
    {"po_colmap_write", OK | INV | NONF | DEG | UNSUP | WS},
};

/* ---- the input ------------------------------------------------------------------------ */

static const uint8_t *in_data;
static size_t in_size, in_pos;

static unsigned u8(void)
{
    return in_pos < in_size ? in_data[in_pos++] : 0u;
}

static unsigned u16(void)
{
    unsigned a = u8();
    return a | u8() << 8;
}

static uint64_t u64(void)
{
    uint64_t v = 0;
    int i;
    for (i = 0; i < 8; i++)
        v = v << 8 | u8();
    return v;
}

/* one in `k` */
static int chance(unsigned k)
{
    return u8() % k == k - 1; /* an exhausted input (zeros) takes the common branch */
}

/* a double from the palette */
static double val(void)
{
    unsigned b = u8();
    double v;
    if (b < 128)
        return ((double)(int16_t)u16()) / 64.0;
    switch (b % 20) {
    case 0: return 0.0;
    case 1: return -0.0;
    case 2: return 1.0;
    case 3: return -1.0;
    case 4: return 1e300;
    case 5: return -1e300;
    case 6: return 1e-310;
    case 7: return -1e-310;
    case 8: return NAN;
    case 9: return INFINITY;
    case 10: return -INFINITY;
    case 11: return DBL_MAX;
    case 12: return 1e-300;
    case 13: return 1e8 * (double)(int16_t)u16();
    case 14: return 1e-8 * (double)(int16_t)u16();
    case 15: return 1e150;
    case 16: return DBL_MIN;
    default: {
        uint64_t r = u64();
        memcpy(&v, &r, sizeof v);
        return v;
    }
    }
}

/* deterministic scene PRNG (splitmix64), seeded from the input */
static uint64_t rng_state;

static double urand(void) /* in [-1, 1) */
{
    uint64_t z = (rng_state += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    z ^= z >> 31;
    return (double)(z >> 11) / 4503599627370496.0 - 1.0;
}

/* ---- exact-size heap blocks (ASan sees any access beyond them), freed per input ------- */

#define MAXBLK 256
static void *blocks[MAXBLK];
static size_t nblocks;

static void *block(size_t bytes)
{
    void *p;
    if (nblocks == MAXBLK)
        abort();
    p = malloc(bytes ? bytes : 1);
    if (!p)
        abort();
    blocks[nblocks++] = p;
    return p;
}

static void free_blocks(void)
{
    while (nblocks)
        free(blocks[--nblocks]);
}

/* ---- violation report ------------------------------------------------------------------- */

static const char *cur_fn;
static char cur_desc[512];

static void describe(const char *fmt, size_t a, size_t b)
{
    snprintf(cur_desc, sizeof cur_desc, fmt, a, b);
}

static int keep_going; /* driver: PO_FUZZ_KEEP_GOING=1 lists violations instead of aborting */

static void violation(const char *what, po_status st)
{
    size_t i;
    if (keep_going) {
        printf("VIOLATION %s: %s (%s) [%s]\n", cur_fn, what, po_strerror(st), cur_desc);
        return;
    }
    fprintf(stderr, "fuzz_api: CONTRACT VIOLATION in %s: %s (status %d %s) [%s]\ninput:",
            cur_fn, what, (int)st, po_strerror(st), cur_desc);
    for (i = 0; i < in_size && i < 4096; i++)
        fprintf(stderr, "%s%02x", i % 32 ? "" : "\n  ", in_data[i]);
    fprintf(stderr, "\n");
    abort();
}

/* ---- output tracking -------------------------------------------------------------------- */

#define MAXOUT 12
#define SENTINEL 0xA5

static struct out {
    void *p;
    size_t bytes;
    size_t ndbl; /* doubles at p that must be finite on PO_OK */
    unsigned char *snap;
    int allow_on_error; /* documented to be written on error (ncams, needed, err...) */
} outs[MAXOUT];
static size_t nouts;
static int null_required; /* a required pointer was passed as NULL */

static void begin(const char *fn)
{
    cur_fn = fn;
    nouts = 0;
    null_required = 0;
    cur_desc[0] = '\0';
}

/* a pure output: filled with the sentinel */
static void out_(void *p, size_t bytes, size_t ndbl)
{
    struct out *o;
    if (!p)
        return;
    if (nouts == MAXOUT)
        abort();
    o = &outs[nouts++];
    memset(p, SENTINEL, bytes);
    o->p = p;
    o->bytes = bytes;
    o->ndbl = ndbl;
    o->snap = block(bytes);
    memcpy(o->snap, p, bytes);
    o->allow_on_error = 0;
}

/* an in/out argument: its input must survive an error */
static void inout_(void *p, size_t bytes, size_t ndbl)
{
    struct out *o;
    if (!p)
        return;
    if (nouts == MAXOUT)
        abort();
    o = &outs[nouts++];
    o->p = p;
    o->bytes = bytes;
    o->ndbl = ndbl;
    o->snap = block(bytes);
    memcpy(o->snap, p, bytes);
    o->allow_on_error = 0;
}

#define OUTD(p, n) out_((p), (n) * sizeof(double), (n))
#define OUTB(p, bytes) out_((p), (bytes), 0)
#define INOUTD(p, n) inout_((p), (n) * sizeof(double), (n))

/* the last added output may be written on error (documented) */
static void allow_last(void)
{
    if (nouts)
        outs[nouts - 1].allow_on_error = 1;
}

static const struct contract *find_contract(const char *fn)
{
    size_t i;
    for (i = 0; i < sizeof contract / sizeof contract[0]; i++)
        if (strcmp(contract[i].name, fn) == 0)
            return &contract[i];
    fprintf(stderr, "fuzz_api: no contract for %s\n", fn);
    abort();
}

static int all_finite(const double *v, size_t n)
{
    size_t i;
    for (i = 0; i < n; i++)
        if (!isfinite(v[i]))
            return 0;
    return 1;
}

/* Checks the contract after a call; returns st. finite: check the doubles on PO_OK. */
static po_status end_(po_status st, int finite)
{
    const struct contract *c = find_contract(cur_fn);
    size_t i;
    if ((unsigned)st > 31u || !(c->codes & B(st)))
        violation("status not in the documented list", st);
    if (st == PO_OK && null_required)
        violation("PO_OK with a required pointer NULL", st);
    for (i = 0; i < nouts; i++) {
        struct out *o = &outs[i];
        if (st != PO_OK && !o->allow_on_error && memcmp(o->p, o->snap, o->bytes) != 0) {
            char m[64];
            snprintf(m, sizeof m, "output %zu written on error", i);
            violation(m, st);
        }
        if (st == PO_OK && finite && !all_finite(o->p, o->ndbl)) {
            char m[64];
            snprintf(m, sizeof m, "output %zu not finite on PO_OK", i);
            violation(m, st);
        }
    }
    return st;
}

/* NULL for a required pointer argument, now and then */
static void *req_(void *p)
{
    if (chance(40)) {
        null_required = 1;
        return NULL;
    }
    return p;
}
#define REQ(p) req_(p)

/* NULL for an optional pointer argument */
static void *opt_(void *p)
{
    return chance(4) ? NULL : p;
}
#define OPT(p) opt_(p)

/* ---- the synthetic scene ------------------------------------------------------------ */

#define NMAX 24

static struct scene {
    double K[3][9], R[3][9], C[3][3], P[3][12];
    double X[NMAX][4];       /* object points */
    double x[3][NMAX][3];    /* their images */
    double YZ[NMAX][8];      /* two object points of each 3D line */
    double L[NMAX][6];       /* the 3D lines */
    double l[3][NMAX][3];    /* their images, l = xa × xb with xa[2] = xb[2] = 1 */
    double s[3][NMAX][4];    /* the segments (xa, ya, xb, yb) */
    double F12[9], E12[9], T[27];
} S;

static void project(const double P[12], const double X[4], double x[3])
{
    int r;
    for (r = 0; r < 3; r++)
        x[r] = P[4 * r] * X[0] + P[4 * r + 1] * X[1] + P[4 * r + 2] * X[2] + P[4 * r + 3] * X[3];
}

static void scale_w(double x[3])
{
    if (x[2] != 0.0) {
        x[0] /= x[2];
        x[1] /= x[2];
        x[2] = 1.0;
    }
}

static void make_scene(void)
{
    unsigned mode = u8();
    int planar = mode % 8 == 1, pure_rot = mode % 8 == 2, collinear_c = mode % 8 == 3,
        line_pts = mode % 8 == 4, repeated = mode % 8 == 5;
    double noise = (mode >> 3) % 4 == 0 ? 0.5 : 0.0;
    int k, i;
    rng_state = u64();
    for (k = 0; k < 3; k++) {
        double r[3], f = 500.0 + 400.0 * urand();
        for (i = 0; i < 3; i++)
            r[i] = 0.2 * urand();
        po_calibration_from_params(f, 0.0, 0.0, 320.0 + 20.0 * urand(), 240.0 + 20 * urand(),
                                   S.K[k]);
        po_rotation_from_axis_angle(r, S.R[k]);
        S.C[k][0] = pure_rot ? 0.0 : collinear_c ? 0.7 * k : 0.7 * k + 0.2 * urand();
        S.C[k][1] = pure_rot || collinear_c ? 0.0 : 0.5 * urand();
        S.C[k][2] = pure_rot || collinear_c ? 0.0 : 0.3 * urand();
        po_compose_krx(S.K[k], S.R[k], S.C[k], S.P[k]);
    }
    for (i = 0; i < NMAX; i++) {
        double t = urand();
        S.X[i][0] = line_pts ? t : 2.0 * urand();
        S.X[i][1] = line_pts ? 0.5 * t : 2.0 * urand();
        S.X[i][2] = planar ? 6.0 : line_pts ? 6.0 + t : 6.0 + 2.0 * urand();
        S.X[i][3] = 1.0;
        if (repeated && i > 0 && i % 3 == 0)
            memcpy(S.X[i], S.X[i - 1], sizeof S.X[i]);
        memcpy(S.YZ[i], S.X[i], 4 * sizeof(double));
        S.YZ[i][4] = S.X[i][0] + urand();
        S.YZ[i][5] = S.X[i][1] + urand();
        S.YZ[i][6] = planar ? S.X[i][2] : S.X[i][2] + urand();
        S.YZ[i][7] = 1.0;
        po_join_points3(S.YZ[i], S.YZ[i] + 4, S.L[i]);
        for (k = 0; k < 3; k++) {
            double a[3], b[3];
            project(S.P[k], S.X[i], S.x[k][i]);
            scale_w(S.x[k][i]);
            S.x[k][i][0] += noise * urand();
            S.x[k][i][1] += noise * urand();
            project(S.P[k], S.YZ[i], a);
            project(S.P[k], S.YZ[i] + 4, b);
            scale_w(a);
            scale_w(b);
            po_join_points2(a, b, S.l[k][i]);
            S.s[k][i][0] = a[0];
            S.s[k][i][1] = a[1];
            S.s[k][i][2] = b[0];
            S.s[k][i][3] = b[1];
        }
    }
    if (po_fundamental_from_projections(S.P[0], S.P[1], S.F12) != PO_OK)
        memset(S.F12, 0, sizeof S.F12);
    {
        double Rrel[9], T[3];
        int a, b, c;
        /* relative R = R2 R1ᵀ, base T = R1 (C2 − C1) */
        for (a = 0; a < 3; a++)
            for (b = 0; b < 3; b++) {
                Rrel[3 * a + b] = 0.0;
                for (c = 0; c < 3; c++)
                    Rrel[3 * a + b] += S.R[1][3 * a + c] * S.R[0][3 * b + c];
            }
        for (a = 0; a < 3; a++) {
            T[a] = 0.0;
            for (c = 0; c < 3; c++)
                T[a] += S.R[0][3 * a + c] * (S.C[1][c] - S.C[0][c]);
        }
        if (po_essential_from_orientation(Rrel, T, S.E12) != PO_OK)
            memset(S.E12, 0, sizeof S.E12);
    }
    if (po_trifocal_from_projections(S.P[0], S.P[1], S.P[2], S.T) != PO_OK)
        memset(S.T, 0, sizeof S.T);
}

/* ---- argument generators -------------------------------------------------------------- */

/* small counts around the minimum: 0, m − 1, m, m + a few, up to NMAX */
static size_t count(size_t m)
{
    unsigned b = u8() % 16;
    size_t n;
    if (b == 15)
        return 0;
    if (b == 14)
        return m > 0 ? m - 1 : 0;
    if (b < 4)
        return m;
    n = m + (size_t)(b - 4) * 2;
    return n > NMAX ? NMAX : n;
}

/* huge counts, only ever passed with NULL arrays */
static size_t huge(void)
{
    switch (u8() % 4) {
    case 0: return SIZE_MAX;
    case 1: return SIZE_MAX / 8 + 1;
    case 2: return SIZE_MAX / 64 + 1; /* just past the documented PO_EINVAL bound */
    default: return SIZE_MAX / 2;
    }
}

/* corrupts a few entries of v (n doubles) with palette values, or rows with structure */
static void corrupt(double *v, size_t n, size_t dim)
{
    unsigned b = u8();
    size_t rows = dim ? n / dim : 0, i, j;
    if (n == 0 || b < 140)
        return;
    switch (b % 6) {
    case 0: case 1: case 2: /* a few palette values */
        for (i = 0, j = 1 + b % 3; i < j; i++)
            v[u16() % n] = val();
        break;
    case 3: /* a point at infinity */
        if (rows)
            v[(u8() % rows) * dim + dim - 1] = 0.0;
        break;
    case 4: /* a repeated row */
        if (rows > 1) {
            size_t a = u8() % rows, c = u8() % rows;
            memcpy(v + a * dim, v + c * dim, dim * sizeof *v);
        }
        break;
    default: /* all rows equal */
        for (i = 1; i < rows; i++)
            memcpy(v + i * dim, v, dim * sizeof *v);
        break;
    }
}

/* n rows of dim doubles: from the scene source (stride dim, NMAX rows) or from the palette */
static double *rows(const double *src, size_t n, size_t dim)
{
    double *v = block(n * dim * sizeof *v);
    size_t i;
    if (src && !chance(8)) {
        memcpy(v, src, n * dim * sizeof *v);
    } else {
        for (i = 0; i < n * dim; i++)
            v[i] = val();
    }
    corrupt(v, n * dim, dim);
    return v;
}

static double *pts(int img, size_t n) { return rows(&S.x[img][0][0], n, 3); }
static double *lns(int img, size_t n) { return rows(&S.l[img][0][0], n, 3); }
static double *segs(int img, size_t n) { return rows(&S.s[img][0][0], n, 4); }
static double *objp(size_t n) { return rows(&S.X[0][0], n, 4); }
static double *cam(int k) { return rows(S.P[k], 1, 12); }
static double *cal(int k) { return rows(S.K[k], 1, 9); }
static double *rot(int k) { return rows(S.R[k], 1, 9); }
static double *fmat(void) { return rows(S.F12, 1, 9); }
static double *emat(void) { return rows(S.E12, 1, 9); }
static double *tens(void) { return rows(S.T, 1, 27); }
static double *vec(size_t n) { return rows(NULL, 1, n); }

/* an image point: of the scene, or one of the two epipoles, or the palette */
static double *ipt(int img)
{
    unsigned b = u8() % 8;
    if (b == 0) { /* an epipole of the pair (1, 2) */
        double e[6];
        if (po_epipoles_from_projections(S.P[0], S.P[1], e, e + 3) == PO_OK)
            return rows(img ? e + 3 : e, 1, 3);
    }
    return rows(S.x[img][u8() % NMAX], 1, 3);
}

static double *iln(int img)
{
    return rows(S.l[img][u8() % NMAX], 1, 3);
}

/* ---- the calls ------------------------------------------------------------------------ */

#define BEGIN(fn) begin(fn)
#define END(st) end_((st), 1)
#define END_NOFINITE(st) end_((st), 0)

static void call_geometry(unsigned which)
{
    double o[24], o2[24];
    double *a = vec(6), *b = vec(6), t = val();
    po_status st;
    size_t n, dim;
    switch (which % 23) {
    case 0: po_join_points2(a, b, o); break;
    case 1: po_meet_lines2(a, b, o); break;
    case 2: po_join_points3(a, b, o); break;
    case 3: po_meet_planes(a, b, o); break;
    case 4: po_join_point_line(a, b, o); break;
    case 5: po_meet_line_plane(a, b, o); break;
    case 6: po_line_dual(a, o); break;
    case 7: (void)po_line_plucker(a); break;
    case 8: po_join_matrix_point(a, o); break;
    case 9: po_join_matrix_line(a, o); break;
    case 10: po_skew(a, o); break;
    case 11: (void)po_incident_point_line2(a, b, t); break;
    case 12: (void)po_incident_point_plane(a, b, t); break;
    case 13: case 14: {
        /* incident_point_line3 and lines_intersect: 0 for a zero or non-finite vector */
        int r = which % 23 == 13 ? po_incident_point_line3(a, b, t) : po_lines_intersect(a, b, t);
        cur_fn = which % 23 == 13 ? "po_incident_point_line3" : "po_lines_intersect";
        describe("tol", 0, 0);
        if (r != 0 && r != 1)
            violation("result not 0 or 1", PO_OK);
        if (r == 1 && !(all_finite(a, which % 23 == 13 ? 4 : 6) && all_finite(b, 6))) {
            violation("1 for a non-finite vector", PO_OK);
        }
        break;
    }
    case 15: case 16: {
        double *v;
        dim = u8() % 70;
        if (chance(16)) {
            BEGIN(which % 23 == 15 ? "po_normalize" : "po_normalize_euclidean");
            describe("dim %zu NULL", dim, 0);
            st = which % 23 == 15 ? po_normalize(dim, NULL) : po_normalize_euclidean(dim, NULL);
            null_required = 1;
            END(st);
            break;
        }
        v = rows(NULL, 1, dim);
        BEGIN(which % 23 == 15 ? "po_normalize" : "po_normalize_euclidean");
        describe("dim %zu", dim, 0);
        INOUTD(v, dim);
        st = which % 23 == 15 ? po_normalize(dim, v) : po_normalize_euclidean(dim, v);
        END(st);
        break;
    }
    case 17: case 18: {
        int three = which % 23 == 18;
        size_t d = three ? 4 : 3;
        double *x;
        n = count(2);
        if (chance(16)) {
            BEGIN(three ? "po_conditioning3" : "po_conditioning2");
            n = huge();
            describe("n %zu x NULL", n, 0);
            OUTD(o, d * d);
            null_required = 1;
            st = three ? po_conditioning3(n, NULL, o) : po_conditioning2(n, NULL, o);
            END(st);
            break;
        }
        x = three ? objp(n) : pts(0, n);
        BEGIN(three ? "po_conditioning3" : "po_conditioning2");
        describe("n %zu", n, 0);
        OUTD(o, d * d);
        st = three ? po_conditioning3(n, REQ(x), REQ(o)) : po_conditioning2(n, REQ(x), REQ(o));
        END(st);
        break;
    }
    case 19: {
        double *K = cal(0);
        BEGIN("po_calibration_to_params");
        OUTD(o, 5);
        END(po_calibration_to_params(REQ(K), REQ(o)));
        break;
    }
    case 20: {
        double c = val(), s = val(), m = val(), xh = val(), yh = val();
        if (chance(2)) {
            c = 500.0 + c;
            s = s / 1000.0;
            m = m / 1000.0;
        }
        BEGIN("po_calibration_from_params");
        OUTD(o, 9);
        END(po_calibration_from_params(c, s, m, xh, yh, REQ(o)));
        break;
    }
    case 21: {
        double *R = rot(u8() % 3);
        unsigned k = u8() % 4;
        static const char *const fn[4] = {"po_rotation_to_opk", "po_rotation_to_quaternion",
                                          "po_rotation_to_axis_angle",
                                          "po_rotation_from_quaternion"};
        BEGIN(fn[k]);
        switch (k) {
        case 0: OUTD(o, 3); st = po_rotation_to_opk(REQ(R), REQ(o)); break;
        case 1: OUTD(o, 4); st = po_rotation_to_quaternion(REQ(R), REQ(o)); break;
        case 2: OUTD(o, 3); st = po_rotation_to_axis_angle(REQ(R), REQ(o)); break;
        default: {
            double *q = vec(4);
            OUTD(o, 9);
            st = po_rotation_from_quaternion(REQ(q), REQ(o));
            break;
        }
        }
        END(st);
        break;
    }
    default: {
        double *r = vec(3);
        po_rotation_from_opk(r[0], r[1], r[2], o);
        po_rotation_from_axis_angle(r, o2);
        break;
    }
    }
}

static void call_one_image(unsigned which)
{
    double o[24], K[9], R[9], X0[3], lam;
    po_status st;
    size_t n, nl;
    double *P = cam(0);
    switch (which % 12) {
    case 0: {
        double *a = vec(9), *b = vec(9), *c = vec(3);
        po_compose_krx(a, b, c, o);
        break;
    }
    case 1: {
        size_t k = count(3);
        double *X = objp(k), *x = block(3 * k * sizeof(double) + 1);
        po_project_points(P, k, X, x);
        po_line_projection_matrix(P, o);
        po_project_line(P, vec(6), o);
        po_projection_ray(P, vec(3), o);
        po_projection_plane(P, vec(3), o);
        po_coordinate_planes(P, vec(3), o, o + 4);
        po_line_conditions(P, vec(3), o, o + 6);
        break;
    }
    case 2:
        BEGIN("po_projection_centre");
        OUTD(o, 4);
        END(po_projection_centre(REQ(P), REQ(o)));
        break;
    case 3: {
        double *x, *X;
        n = count(6);
        if (chance(20)) {
            n = huge();
            BEGIN("po_dlt");
            describe("n %zu NULL points", n, 0);
            OUTD(o, 12);
            null_required = 1;
            END(po_dlt(n, NULL, NULL, o));
            break;
        }
        x = pts(0, n);
        X = objp(n);
        BEGIN("po_dlt");
        describe("n %zu", n, 0);
        OUTD(o, 12);
        END(po_dlt(n, REQ(x), REQ(X), REQ(o)));
        break;
    }
    case 4: {
        double *l, *L;
        n = count(9);
        l = lns(0, n);
        L = rows(&S.L[0][0], n, 6);
        BEGIN("po_dlt_lines");
        describe("n %zu", n, 0);
        OUTD(o, 12);
        END(po_dlt_lines(n, REQ(l), REQ(L), REQ(o)));
        break;
    }
    case 5: {
        double *x, *X, *l, *YZ, *w;
        size_t i;
        n = count(3);
        nl = count(3);
        x = pts(0, n);
        X = objp(n);
        l = lns(0, nl);
        YZ = rows(&S.YZ[0][0], nl, 8);
        w = block(nl * sizeof *w + 1);
        for (i = 0; i < nl; i++)
            w[i] = chance(8) ? val() : 1.0 + (double)(u8() % 4);
        BEGIN("po_dlt_points_lines");
        describe("np %zu nl %zu", n, nl);
        OUTD(o, 12);
        if (n == 0 && chance(2))
            x = X = NULL; /* allowed with np = 0 */
        if (nl == 0 && chance(2))
            l = YZ = NULL;
        st = po_dlt_points_lines(n, n ? REQ(x) : x, n ? REQ(X) : X, nl, nl ? REQ(l) : l,
                                 nl ? REQ(YZ) : YZ, OPT(w), REQ(o));
        END(st);
        break;
    }
    case 6: {
        double *x, *X;
        n = count(6);
        x = pts(0, n);
        X = objp(n);
        BEGIN("po_refine_projection");
        describe("n %zu", n, 0);
        INOUTD(P, 12);
        END(po_refine_projection(n, REQ(x), REQ(X), REQ(P)));
        break;
    }
    case 7:
        BEGIN("po_decompose_krx");
        OUTD(K, 9);
        OUTD(R, 9);
        OUTD(X0, 3);
        END(po_decompose_krx(REQ(P), REQ(K), REQ(R), REQ(X0)));
        break;
    default: {
        unsigned flags = chance(4) ? u8() : (unsigned)(u8() % 2);
        double *pK = OPT(K), *pR = OPT(R), *pX = OPT(X0), *pl = OPT(&lam);
        BEGIN("po_decompose_krx_ex");
        describe("flags %zu", flags, 0);
        OUTD(pK, 9);
        OUTD(pR, 9);
        OUTD(pX, 3);
        OUTD(pl, 1);
        END(po_decompose_krx_ex(REQ(P), flags, pK, pR, pX, pl));
        break;
    }
    }
}

static void call_two_images(unsigned which)
{
    double o[27], o2[12], d, d2;
    int nsol;
    po_status st;
    size_t n;
    switch (which % 12) {
    case 0: {
        double *P1 = cam(0), *P2 = chance(8) ? P1 : cam(1);
        BEGIN("po_fundamental_from_projections");
        OUTD(o, 9);
        END(po_fundamental_from_projections(REQ(P1), REQ(P2), REQ(o)));
        break;
    }
    case 1: {
        double *K1 = cal(0), *R1 = rot(0), *K2 = cal(1), *R2 = rot(1), *T = rows(S.C[1], 1, 3);
        BEGIN("po_fundamental_from_orientation");
        OUTD(o, 9);
        st = po_fundamental_from_orientation(REQ(K1), REQ(R1), REQ(K2), REQ(R2), REQ(T), REQ(o));
        END(st);
        break;
    }
    case 2: {
        double *F = fmat(), *e1 = OPT(o), *e2 = OPT(o2);
        BEGIN("po_epipoles_from_fundamental");
        OUTD(e1, 3);
        OUTD(e2, 3);
        END(po_epipoles_from_fundamental(REQ(F), e1, e2));
        break;
    }
    case 3: {
        double *P1 = cam(0), *P2 = cam(1), *e1 = OPT(o), *e2 = OPT(o2);
        BEGIN("po_epipoles_from_projections");
        OUTD(e1, 3);
        OUTD(e2, 3);
        END(po_epipoles_from_projections(REQ(P1), REQ(P2), e1, e2));
        break;
    }
    case 4: case 5: {
        double *F = fmat(), *x = ipt(which % 12 == 4);
        BEGIN(which % 12 == 4 ? "po_epipolar_line1" : "po_epipolar_line2");
        OUTD(o, 3);
        st = which % 12 == 4 ? po_epipolar_line1(REQ(F), REQ(x), REQ(o))
                             : po_epipolar_line2(REQ(F), REQ(x), REQ(o));
        END(st);
        break;
    }
    case 6: {
        double *F = fmat(), *P1 = OPT(o), *P2 = OPT(o2);
        BEGIN("po_cameras_from_fundamental");
        OUTD(P1, 12);
        OUTD(P2, 12);
        END(po_cameras_from_fundamental(REQ(F), P1, P2));
        break;
    }
    case 7: case 8: {
        double *F = fmat();
        int i = (int)(u8() % NMAX), e = chance(6);
        double *x1 = e ? ipt(0) : rows(S.x[0][i], 1, 3), *x2 = e ? ipt(1) : rows(S.x[1][i], 1, 3);
        BEGIN(which % 12 == 7 ? "po_sampson_distance" : "po_symmetric_epipolar_distance");
        OUTD(&d, 1);
        st = which % 12 == 7 ? po_sampson_distance(REQ(F), REQ(x1), REQ(x2), REQ(&d))
                             : po_symmetric_epipolar_distance(REQ(F), REQ(x1), REQ(x2), REQ(&d));
        END(st);
        break;
    }
    case 9: {
        double *x1, *x2;
        n = count(8);
        if (chance(20)) {
            n = huge();
            BEGIN("po_fundamental_8pt");
            describe("n %zu NULL", n, 0);
            OUTD(o, 9);
            null_required = 1;
            END(po_fundamental_8pt(n, NULL, NULL, o));
            break;
        }
        x1 = pts(0, n);
        x2 = pts(1, n);
        BEGIN("po_fundamental_8pt");
        describe("n %zu", n, 0);
        OUTD(o, 9);
        END(po_fundamental_8pt(n, REQ(x1), REQ(x2), REQ(o)));
        break;
    }
    case 10: {
        double *x1 = pts(0, 7), *x2 = pts(1, 7);
        BEGIN("po_fundamental_7pt");
        OUTD(o, 27);
        OUTB(&nsol, sizeof nsol);
        st = po_fundamental_7pt(REQ(x1), REQ(x2), REQ(o), REQ(&nsol));
        END_NOFINITE(st);
        if (st == PO_OK && (nsol < 1 || nsol > 3 || !all_finite(o, 9 * (size_t)nsol)))
            violation("nsol outside 1..3 or F not finite", st);
        break;
    }
    default: {
        double *F = fmat(), *p1 = rows(S.K[0] + 2, 1, 2), *p2 = rows(S.K[1] + 2, 1, 2);
        p1[1] = S.K[0][5];
        p2[1] = S.K[1][5];
        BEGIN("po_focal_lengths_from_fundamental");
        OUTD(&d, 1);
        OUTD(&d2, 1);
        END(po_focal_lengths_from_fundamental(REQ(F), REQ(p1), REQ(p2), REQ(&d), REQ(&d2)));
        break;
    }
    }
}

static void call_relative(unsigned which)
{
    double o[90], T[3], X[4], c1[3], c2[3];
    int nsol;
    po_status st;
    size_t n, ndeg;
    switch (which % 11) {
    case 0: {
        double *R = rot(1), *t = rows(S.C[1], 1, 3);
        BEGIN("po_essential_from_orientation");
        OUTD(o, 9);
        END(po_essential_from_orientation(REQ(R), REQ(t), REQ(o)));
        break;
    }
    case 1: {
        double *F = fmat(), *K1 = cal(0), *K2 = cal(1);
        BEGIN("po_essential_from_fundamental");
        OUTD(o, 9);
        END(po_essential_from_fundamental(REQ(F), REQ(K1), REQ(K2), REQ(o)));
        break;
    }
    case 2: {
        double *E = emat(), *K1 = cal(0), *K2 = cal(1);
        BEGIN("po_fundamental_from_essential");
        OUTD(o, 9);
        END(po_fundamental_from_essential(REQ(E), REQ(K1), REQ(K2), REQ(o)));
        break;
    }
    case 3: {
        double *M = emat();
        BEGIN("po_essential_project");
        if (chance(2)) { /* E aliasing M */
            INOUTD(M, 9);
            END(po_essential_project(M, M));
        } else {
            OUTD(o, 9);
            END(po_essential_project(REQ(M), REQ(o)));
        }
        break;
    }
    case 4: {
        double *x1 = pts(0, 5), *x2 = pts(1, 5);
        size_t i;
        if (chance(2)) /* reduced coordinates */
            for (i = 0; i < 5; i++) {
                x1[3 * i] = (x1[3 * i] - 320.0) / 500.0;
                x1[3 * i + 1] = (x1[3 * i + 1] - 240.0) / 500.0;
                x2[3 * i] = (x2[3 * i] - 320.0) / 500.0;
                x2[3 * i + 1] = (x2[3 * i + 1] - 240.0) / 500.0;
            }
        BEGIN("po_essential_5pt");
        OUTD(o, 90);
        OUTB(&nsol, sizeof nsol);
        st = po_essential_5pt(REQ(x1), REQ(x2), REQ(o), REQ(&nsol));
        END_NOFINITE(st);
        if (st == PO_OK && (nsol < 0 || nsol > 10 || !all_finite(o, 9 * (size_t)nsol)))
            violation("nsol outside 0..10 or E not finite", st);
        break;
    }
    case 5: {
        double *x1, *x2;
        n = count(8);
        x1 = pts(0, n);
        x2 = pts(1, n);
        BEGIN("po_essential_8pt");
        describe("n %zu", n, 0);
        OUTD(o, 9);
        END(po_essential_8pt(n, REQ(x1), REQ(x2), REQ(o)));
        break;
    }
    case 6: {
        double *E = emat(), *x1, *x2;
        n = count(1);
        if (chance(20)) {
            n = huge();
            BEGIN("po_relative_orientation");
            describe("n %zu NULL", n, 0);
            OUTD(o, 9);
            OUTD(T, 3);
            null_required = 1;
            END(po_relative_orientation(E, n, NULL, NULL, o, T));
            break;
        }
        x1 = pts(0, n);
        x2 = pts(1, n);
        BEGIN("po_relative_orientation");
        describe("n %zu", n, 0);
        OUTD(o, 9);
        OUTD(T, 3);
        END(po_relative_orientation(REQ(E), n, REQ(x1), REQ(x2), REQ(o), REQ(T)));
        break;
    }
    case 7: case 8: {
        double *P1 = cam(0), *P2 = chance(10) ? P1 : cam(1);
        int i = (int)(u8() % NMAX), e = chance(6);
        double *x1 = e ? ipt(0) : rows(S.x[0][i], 1, 3), *x2 = e ? ipt(1) : rows(S.x[1][i], 1, 3);
        if (which % 11 == 7) {
            BEGIN("po_triangulate");
            OUTD(X, 4);
            END(po_triangulate(REQ(P1), REQ(P2), REQ(x1), REQ(x2), REQ(X)));
        } else {
            double *p1 = OPT(c1), *p2 = OPT(c2);
            BEGIN("po_triangulate_optimal");
            OUTD(X, 4);
            OUTD(p1, 3);
            OUTD(p2, 3);
            st = po_triangulate_optimal(REQ(P1), REQ(P2), REQ(x1), REQ(x2), REQ(X), p1, p2);
            END(st);
        }
        break;
    }
    default: {
        double *P1 = cam(0), *P2 = cam(1), *x1, *x2, *X4;
        size_t *pnd = OPT(&ndeg);
        int optimal = (int)(u8() % 3) - 1;
        n = count(1);
        if (chance(20)) {
            n = huge();
            BEGIN("po_triangulate_points");
            describe("n %zu NULL", n, 0);
            null_required = 1;
            END(po_triangulate_points(P1, P2, n, NULL, NULL, optimal, NULL, pnd));
            break;
        }
        x1 = pts(0, n);
        x2 = pts(1, n);
        X4 = block(4 * n * sizeof(double) + 1);
        BEGIN("po_triangulate_points");
        describe("n %zu optimal %zu", n, (size_t)(optimal + 1));
        OUTD(X4, 4 * n);
        OUTB(pnd, sizeof *pnd);
        st = po_triangulate_points(REQ(P1), REQ(P2), n, REQ(x1), REQ(x2), optimal, REQ(X4), pnd);
        END(st);
        if (st == PO_OK && pnd && ndeg > n)
            violation("ndegenerate > n", st);
        break;
    }
    }
}

static void call_three_images(unsigned which)
{
    double o[27], o2[12], o3[12], r[4], e[3], rms, R2[9], X2[3], R3[9], X3[3];
    po_status st;
    size_t np, nl;
    which %= 18;
    if ((which == 11 || which == 12) && !chance(6))
        which = 8 + u8() % 3; /* the bundles take ~100 ms instrumented: run them less often */
    switch (which) {
    case 0: {
        double *P1 = cam(0), *P2 = cam(1), *P3 = cam(2);
        BEGIN("po_trifocal_from_projections");
        OUTD(o, 27);
        END(po_trifocal_from_projections(REQ(P1), REQ(P2), REQ(P3), REQ(o)));
        break;
    }
    case 1: {
        double *T = tens(), *x1 = ipt(0), *x2 = ipt(1);
        BEGIN("po_trifocal_transfer");
        OUTD(o, 3);
        END(po_trifocal_transfer(REQ(T), REQ(x1), REQ(x2), REQ(o)));
        break;
    }
    case 2: {
        double *T = tens(), *l2 = iln(1), *l3 = iln(2);
        BEGIN("po_trifocal_transfer_line");
        OUTD(o, 3);
        END(po_trifocal_transfer_line(REQ(T), REQ(l2), REQ(l3), REQ(o)));
        break;
    }
    case 3: {
        double *T = tens(), *x1 = ipt(0), *x2 = ipt(1), *x3 = rows(S.x[2][0], 1, 3);
        BEGIN("po_trifocal_residual_ppp");
        OUTD(r, 4);
        END(po_trifocal_residual_ppp(REQ(T), REQ(x1), REQ(x2), REQ(x3), REQ(r)));
        break;
    }
    case 4: {
        double *T = tens(), *x1 = ipt(0), *l2 = iln(1), *l3 = iln(2);
        BEGIN("po_trifocal_residual_pll");
        OUTD(r, 1);
        END(po_trifocal_residual_pll(REQ(T), REQ(x1), REQ(l2), REQ(l3), REQ(r)));
        break;
    }
    case 5: {
        double *T = tens(), *l1 = iln(0), *l2 = iln(1), *l3 = iln(2);
        BEGIN("po_trifocal_residual_lll");
        OUTD(r, 3);
        st = po_trifocal_residual_lll(REQ(T), REQ(l1), REQ(l2), REQ(l3), REQ(r));
        END(st);
        break;
    }
    case 6: case 7: {
        double *P1 = cam(0), *P2 = cam(1), *P3 = cam(2);
        double *a = which == 6 ? ipt(0) : iln(0), *b = which == 6 ? ipt(1) : iln(1),
               *c = which == 6 ? ipt(1) : iln(2);
        BEGIN(which == 6 ? "po_trifocal_residual_det_points" : "po_trifocal_residual_det_lines");
        OUTD(r, 3);
        st = which == 6
                 ? po_trifocal_residual_det_points(REQ(P1), REQ(P2), REQ(P3), REQ(a), REQ(b),
                                                   REQ(c), REQ(r))
                 : po_trifocal_residual_det_lines(REQ(P1), REQ(P2), REQ(P3), REQ(a), REQ(b),
                                                  REQ(c), REQ(r));
        END(st);
        break;
    }
    case 8: case 9: case 10: {
        double *x1, *x2, *x3, *l1, *l2, *l3;
        static const char *const fn[3] = {"po_trifocal_linear", "po_trifocal_algebraic",
                                          "po_trifocal_euclidean"};
        unsigned k = which - 8;
        np = count(7);
        nl = chance(3) ? count(4) : 0;
        if (chance(24)) {
            BEGIN(fn[k]);
            np = huge();
            describe("np %zu NULL", np, 0);
            OUTD(o, 27);
            null_required = 1;
            st = k == 0 ? po_trifocal_linear(np, NULL, NULL, NULL, 0, NULL, NULL, NULL, o)
                        : po_trifocal_algebraic(np, NULL, NULL, NULL, 0, NULL, NULL, NULL, o);
            cur_fn = fn[k == 2 ? 1 : k];
            END(st);
            break;
        }
        x1 = pts(0, np);
        x2 = pts(1, np);
        x3 = pts(2, np);
        l1 = lns(0, nl);
        l2 = lns(1, nl);
        l3 = lns(2, nl);
        if (np == 0 && chance(2))
            x1 = x2 = x3 = NULL;
        if (nl == 0 && chance(2))
            l1 = l2 = l3 = NULL;
        BEGIN(fn[k]);
        describe("np %zu nl %zu", np, nl);
        OUTD(o, 27);
        if (k == 0) {
            st = po_trifocal_linear(np, x1, x2, x3, nl, l1, l2, l3, REQ(o));
        } else if (k == 1) {
            st = po_trifocal_algebraic(np, x1, x2, x3, nl, l1, l2, l3, REQ(o));
        } else {
            double *K1 = cal(0), *K2 = cal(1), *K3 = cal(2);
            OUTD(R2, 9);
            OUTD(X2, 3);
            OUTD(R3, 9);
            OUTD(X3, 3);
            st = po_trifocal_euclidean(np, x1, x2, x3, nl, l1, l2, l3, REQ(K1), REQ(K2),
                                       REQ(K3), REQ(o), REQ(R2), REQ(X2), REQ(R3), REQ(X3));
        }
        END(st);
        break;
    }
    case 11: {
        double *x1, *x2, *x3, *prms = OPT(&rms), *p2 = OPT(o2), *p3 = OPT(o3);
        np = count(7);
        x1 = pts(0, np);
        x2 = pts(1, np);
        x3 = pts(2, np);
        BEGIN("po_trifocal_optimal");
        describe("np %zu", np, 0);
        OUTD(o, 27);
        OUTD(p2, 12);
        OUTD(p3, 12);
        OUTD(prms, 1);
        st = po_trifocal_optimal(np, REQ(x1), REQ(x2), REQ(x3), REQ(o), p2, p3, prms);
        END(st);
        break;
    }
    case 12: {
        double *x1, *x2, *x3, *s1, *s2, *s3, *prms = OPT(&rms), *p2 = OPT(o2), *p3 = OPT(o3);
        np = count(4);
        nl = count(5);
        x1 = pts(0, np);
        x2 = pts(1, np);
        x3 = pts(2, np);
        s1 = segs(0, nl);
        s2 = segs(1, nl);
        s3 = segs(2, nl);
        BEGIN("po_trifocal_optimal_segments");
        describe("np %zu nseg %zu", np, nl);
        OUTD(o, 27);
        OUTD(p2, 12);
        OUTD(p3, 12);
        OUTD(prms, 1);
        st = po_trifocal_optimal_segments(np, np ? REQ(x1) : NULL, np ? x2 : NULL,
                                          np ? x3 : NULL, nl, nl ? REQ(s1) : NULL,
                                          nl ? s2 : NULL, nl ? s3 : NULL, REQ(o), p2, p3, prms);
        END(st);
        break;
    }
    case 13: {
        double *T = tens(), *e2 = OPT(e), *e3 = OPT(o2);
        BEGIN("po_trifocal_epipoles");
        OUTD(e2, 3);
        OUTD(e3, 3);
        END(po_trifocal_epipoles(REQ(T), e2, e3));
        break;
    }
    case 14: {
        double *T = tens(), *F12 = OPT(o), *F13 = OPT(o2);
        BEGIN("po_trifocal_fundamental");
        OUTD(F12, 9);
        OUTD(F13, 9);
        END(po_trifocal_fundamental(REQ(T), F12, F13));
        break;
    }
    case 15: {
        double *T = tens();
        BEGIN("po_trifocal_projections");
        OUTD(o2, 12);
        OUTD(o3, 12);
        END(po_trifocal_projections(REQ(T), REQ(o2), REQ(o3)));
        break;
    }
    default: {
        double *T = tens(), *K1 = cal(0), *K2 = cal(1), *K3 = cal(2), *x1, *x2;
        np = count(1);
        x1 = pts(0, np);
        x2 = pts(1, np);
        BEGIN("po_trifocal_orientation");
        describe("n %zu", np, 0);
        OUTD(R2, 9);
        OUTD(X2, 3);
        OUTD(R3, 9);
        OUTD(X3, 3);
        END(po_trifocal_orientation(REQ(T), REQ(K1), REQ(K2), REQ(K3), np, REQ(x1), REQ(x2),
                                    REQ(R2), REQ(X2), REQ(R3), REQ(X3)));
        break;
    }
    }
}

/* ---- robust estimation ---------------------------------------------------------------- */

/* the caller's model of the engine: a weighted mean of 1-D values (model_dim copies) */
struct user1d {
    const double *y;
    size_t n, dim;
    int degenerate_every, minimal_fail, refit_fail;
};

static int u_minimal(void *user, const size_t *idx, double *models)
{
    struct user1d *u = user;
    size_t k;
    if (u->minimal_fail && idx[0] % (size_t)u->minimal_fail == 0)
        return 0;
    for (k = 0; k < u->dim; k++)
        models[k] = u->y[idx[0]];
    return 1;
}

static double u_residual(void *user, const double *model, size_t i)
{
    struct user1d *u = user;
    double r = u->y[i] - model[0];
    return r * r;
}

static int u_refit(void *user, size_t k, const size_t *idx, const double *w, double *model)
{
    struct user1d *u = user;
    double s = 0.0, sw = 0.0;
    size_t i;
    if (u->refit_fail && k % (size_t)u->refit_fail == 0)
        return 1;
    for (i = 0; i < k; i++) {
        double wi = w ? w[i] : 1.0;
        s += wi * u->y[idx[i]];
        sw += wi;
    }
    if (!(sw > 0.0))
        return 1;
    for (i = 0; i < u->dim; i++)
        model[i] = s / sw;
    return 0;
}

static int u_degenerate(void *user, const size_t *idx)
{
    struct user1d *u = user;
    return u->degenerate_every && idx[0] % (size_t)u->degenerate_every == 0;
}

static size_t cancel_at;

static int progress_cb(void *user, size_t iteration, size_t bound, size_t inliers)
{
    (void)user;
    (void)bound;
    (void)inliers;
    return cancel_at && iteration >= cancel_at;
}

static po_robust_info info_out;

/* options: mostly valid, small max_iterations, sometimes invalid values, a workspace */
static po_robust_options *options(size_t n, size_t ws_need)
{
    po_robust_options *o = block(sizeof *o);
    unsigned b = u8();
    po_robust_options_init(o);
    o->max_iterations = 1 + u8() % 40;
    o->threshold = chance(10) ? val() : 0.5 + (double)(u8() % 8);
    if (chance(10))
        o->confidence = val();
    o->seed = u8();
    o->scoring = chance(10) ? (int)(u8() % 5) - 1 : (int)(u8() % 3);
    o->local_optimization = (int)(u8() % 2);
    o->mestimator = chance(10) ? (int)(u8() % 6) - 1 : (int)(u8() % 4);
    o->mestimator_scale = chance(10) ? val() : (double)(u8() % 4);
    o->degeneracy = (int)(u8() % 2);
    o->sprt = (int)(u8() % 2);
    if (b & 1) {
        size_t i;
        double *q = block(n * sizeof *q + 1);
        for (i = 0; i < n; i++)
            q[i] = chance(30) ? val() : (double)(u8() % 16);
        o->quality = q;
    }
    if (b & 2) {
        cancel_at = u8() % 8;
        o->progress = progress_cb;
    }
    if (b & 4) {
        size_t sz = chance(4) ? ws_need / 2 : ws_need;
        o->workspace = block(sz + 8);
        o->workspace_size = sz;
        if (chance(8))
            o->workspace = NULL;
    }
    if (b & 8) {
        memset(&info_out, 0, sizeof info_out);
        info_out.size = chance(4) ? u8() % (sizeof info_out + 8) : sizeof info_out;
        o->info = &info_out;
    }
    if (b & 16) { /* an older caller's struct: the size ends at a field (or is too small) */
        static const size_t ends[] = {
            /* (not before seed: the default max_iterations, 10000, is too slow for fuzzing) */
            0, 4, offsetof(po_robust_options, seed),
            offsetof(po_robust_options, scoring), offsetof(po_robust_options, quality),
            offsetof(po_robust_options, progress), offsetof(po_robust_options, workspace),
            offsetof(po_robust_options, info), offsetof(po_robust_options, sprt)};
        o->size = ends[u8() % (sizeof ends / sizeof ends[0])];
    }
    return o;
}

static void call_robust(unsigned which)
{
    double o[27];
    size_t nin, n;
    po_status st;
    po_robust_options *opt;
    switch (which % 11) {
    case 0: case 1: { /* po_ransac / po_robust_refine with the caller's model */
        po_robust_model m;
        struct user1d u;
        double *y, model[4];
        size_t i;
        memset(&m, 0, sizeof m);
        m.size = chance(16) ? sizeof m - 1 : sizeof m;
        m.sample_size = chance(16) ? u8() % 70 : 1;
        m.model_dim = chance(16) ? u8() % 300 : 1 + u8() % 4;
        m.max_models = chance(16) ? u8() % 70 : 1;
        m.min_refit = chance(4) ? u8() % 4 : 0;
        m.minimal = chance(40) ? NULL : u_minimal;
        m.residual = chance(40) ? NULL : u_residual;
        m.refit = chance(3) ? NULL : u_refit;
        m.degenerate = chance(3) ? u_degenerate : NULL;
        n = count(4);
        y = block(n * sizeof *y + 1);
        for (i = 0; i < n; i++)
            y[i] = chance(4) ? val() : (double)(u8() % 8);
        u.y = y;
        u.n = n;
        u.dim = m.model_dim < 4 ? m.model_dim : 4;
        u.degenerate_every = (int)(u8() % 4);
        u.minimal_fail = (int)(u8() % 4);
        u.refit_fail = (int)(u8() % 4);
        if (m.model_dim > 4)
            m.model_dim = 4 + (m.model_dim % 2) * 300; /* valid only up to 4 (our buffer) */
        if (which % 11 == 0) {
            size_t need = po_robust_workspace_size(&m, n);
            unsigned char *pin = OPT(block(n + 1));
            size_t *pn = OPT(&nin);
            opt = OPT(options(n, need));
            BEGIN("po_ransac");
            describe("n %zu dim %zu", n, m.model_dim);
            OUTD(model, u.dim);
            OUTB(pin, n);
            OUTB(pn, sizeof nin);
            st = po_ransac(REQ(&m), &u, n, opt, REQ(model), pin, pn);
            END_NOFINITE(st); /* the model's values are the caller's callbacks' */
        } else {
            int est = chance(10) ? (int)(u8() % 6) - 1 : (int)(u8() % 4);
            double c = chance(10) ? val() : 1.0 + u8() % 4;
            int it = chance(10) ? (int)(u8() % 4) - 1 : 1 + (int)(u8() % 5);
            size_t need = n * (sizeof(size_t) + sizeof(double));
            size_t wsz = chance(4) ? need / 2 : need;
            void *ws = chance(2) ? block(wsz + 1) : NULL;
            for (i = 0; i < 4; i++)
                model[i] = chance(8) ? val() : 1.0;
            BEGIN("po_robust_refine");
            describe("n %zu dim %zu", n, m.model_dim);
            INOUTD(model, u.dim);
            st = po_robust_refine(REQ(&m), &u, n, est, c, it, ws, ws ? wsz : 0, REQ(model));
            END_NOFINITE(st);
        }
        break;
    }
    case 2: {
        const size_t per = sizeof(size_t) + sizeof(double);
        size_t wsz;
        n = chance(16) ? huge() : count(1);
        BEGIN("po_robust_workspace_size");
        describe("n %zu", n, 0);
        wsz = po_robust_workspace_size(NULL, n);
        /* 0 when the workspace would not fit in size_t; else at least po_robust_refine's
         * n·(sizeof(size_t) + sizeof(double)) */
        if (n > SIZE_MAX / per ? wsz != 0 : wsz != 0 && wsz < n * per)
            violation("workspace size overflows", PO_OK);
        po_robust_options_init(chance(2) ? NULL : block(sizeof(po_robust_options)));
        break;
    }
    default: {
        unsigned k = which % 11 - 3;
        double *x1, *x2, *x3, *K1, *K2, *X;
        size_t m = k % 4 == 0 ? 7 : k % 4 == 1 ? 5 : k % 4 == 2 ? 6 : 7;
        size_t dim = k % 4 == 2 ? 12 : k % 4 == 3 ? 27 : 9;
        unsigned char *pin;
        size_t *pn;
        n = count(m + 2);
        if (n > 16)
            n = 16;
        x1 = pts(0, n);
        x2 = pts(1, n);
        x3 = pts(2, n);
        X = objp(n);
        K1 = cal(0);
        K2 = cal(1);
        if (k < 4) {
            static const char *const fn[4] = {"po_ransac_fundamental", "po_ransac_essential",
                                              "po_ransac_dlt", "po_ransac_trifocal"};
            opt = options(n, po_robust_workspace_size(NULL, n));
            if (n < m && chance(4))
                opt = NULL; /* the defaults, only where they stop at once (PO_ETOOFEW): their
                             * automatic cap draws 10⁴ to 10⁶ samples, one po_ransac_dlt of
                             * 16 points took 3 s uninstrumented, over 60 s with ASan */
            pin = OPT(block(n + 1));
            pn = OPT(&nin);
            BEGIN(fn[k]);
            describe("n %zu", n, 0);
            OUTD(o, dim);
            OUTB(pin, n);
            OUTB(pn, sizeof nin);
            switch (k) {
            case 0: st = po_ransac_fundamental(n, REQ(x1), REQ(x2), opt, REQ(o), pin, pn); break;
            case 1:
                st = po_ransac_essential(n, REQ(x1), REQ(x2), REQ(K1), REQ(K2), opt, REQ(o), pin,
                                         pn);
                break;
            case 2: st = po_ransac_dlt(n, REQ(x1), REQ(X), opt, REQ(o), pin, pn); break;
            default:
                st = po_ransac_trifocal(n, REQ(x1), REQ(x2), REQ(x3), opt, REQ(o), pin, pn);
                break;
            }
            END(st);
        } else {
            static const char *const fn[4] = {"po_refine_fundamental", "po_refine_essential",
                                              "po_refine_dlt", "po_refine_trifocal"};
            int est = chance(10) ? (int)(u8() % 6) - 1 : (int)(u8() % 4);
            double c = chance(10) ? val() : 1.0 + u8() % 4;
            int it = chance(10) ? (int)(u8() % 4) - 1 : 1 + (int)(u8() % 3);
            double *start = k == 4 ? fmat() : k == 5 ? emat() : k == 6 ? cam(0) : tens();
            BEGIN(fn[k - 4]);
            describe("n %zu", n, 0);
            INOUTD(start, dim);
            switch (k - 4) {
            case 0: st = po_refine_fundamental(n, REQ(x1), REQ(x2), est, c, it, REQ(start)); break;
            case 1:
                st = po_refine_essential(n, REQ(x1), REQ(x2), REQ(K1), REQ(K2), est, c, it,
                                         REQ(start));
                break;
            case 2: st = po_refine_dlt(n, REQ(x1), REQ(X), est, c, it, REQ(start)); break;
            default:
                st = po_refine_trifocal(n, REQ(x1), REQ(x2), REQ(x3), est, c, it, REQ(start));
                break;
            }
            END(st);
        }
        break;
    }
    }
}

/* ---- exchange and file formats -------------------------------------------------------- */

static void make_camera(po_camera *c, int k, double *grid, size_t *gused)
{
    size_t i, nn;
    po_camera_init(c);
    if (chance(8)) {
        for (i = 0; i < 8; i++)
            c->name[i] = (char)u8();
        c->name[8] = '\0';
    } else {
        snprintf(c->name, sizeof c->name, "img%u", u8() % 4);
    }
    c->width = chance(4) ? u16() : 640;
    c->height = chance(4) ? u16() : 480;
    memcpy(c->P, S.P[k % 3], sizeof c->P);
    corrupt(c->P, 12, 12);
    if (chance(4)) {
        c->has_cov = 1;
        for (i = 0; i < 144; i++)
            c->cov[i] = i % 13 == 0 ? 1.0 : 0.0;
        corrupt(c->cov, 144, 144);
    }
    if (chance(4)) {
        c->has_grid = 1;
        c->grid.nx = chance(8) ? u8() % 70 : 2 + u8() % 3;
        c->grid.ny = chance(8) ? u8() % 70 : 2 + u8() % 3;
        c->grid.x0 = val();
        c->grid.y0 = val();
        c->grid.dx = chance(2) ? 100.0 : val();
        c->grid.dy = chance(2) ? 100.0 : val();
        nn = 2 * c->grid.nx * c->grid.ny;
        if (*gused + nn <= 2 * 70 * 70 * 2) {
            c->grid.d = grid + *gused;
            for (i = 0; i < nn; i++)
                c->grid.d[i] = chance(16) ? val() : 0.01 * (double)(int)(u8() % 64 - 32);
            *gused += nn;
        } else {
            c->grid.nx = c->grid.ny = 2;
            c->grid.d = grid;
        }
    }
    if (chance(4)) {
        c->has_krx = 1;
        memcpy(c->K, S.K[k % 3], sizeof c->K);
        memcpy(c->R, S.R[k % 3], sizeof c->R);
        memcpy(c->X0, S.C[k % 3], sizeof c->X0);
    }
}

static void call_exchange(unsigned which)
{
    static po_camera cams[4], back[4];
    static double grid[2 * 70 * 70 * 2], gback[2 * 70 * 70 * 2];
    po_exchange_header h, h2;
    po_parse_error err;
    size_t gused = 0, nc, ng, need, need2, i, ncam = u8() % 4;
    char *buf;
    po_status st;
    double o[12];
    for (i = 0; i < ncam; i++)
        make_camera(&cams[i], (int)i, grid, &gused);
    po_exchange_header_init(&h);
    if (chance(4)) {
        h.has_offset = 1;
        h.offset[0] = val();
        h.offset[1] = val();
        h.offset[2] = val();
    }
    if (chance(8))
        h.origin = (int)(u8() % 5) - 1;
    if (chance(8))
        h.yaxis = (int)(u8() % 4) - 1;
    if (chance(16))
        h.units[0] = (char)u8();
    switch (which % 9) {
    case 0: case 1: { /* write, then read back from memory */
        unsigned flags = u8() % 3;
        BEGIN("po_exchange_write");
        describe("ncams %zu", ncam, 0);
        OUTB(&need, sizeof need);
        allow_last();
        st = po_exchange_write(REQ(&h), ncam, REQ(cams), flags, NULL, 0, REQ(&need));
        END_NOFINITE(st);
        if (st != PO_EWORKSPACE)
            break;
        need2 = chance(4) ? need : need + 1;
        buf = block(need2);
        BEGIN("po_exchange_write");
        OUTB(buf, need2);
        OUTB(&need, sizeof need);
        allow_last();
        st = po_exchange_write(&h, ncam, cams, flags, buf, need2, &need);
        END_NOFINITE(st);
        if (st != PO_OK)
            break;
        BEGIN("po_exchange_read");
        OUTB(&h2, sizeof h2);
        OUTB(&err, sizeof err);
        allow_last();
        st = po_exchange_read(buf, need, &h2, NULL, 0, NULL, 0, &nc, &ng, &err);
        END_NOFINITE(st);
        if (st != PO_OK || nc != ncam) {
            snprintf(cur_desc, sizeof cur_desc, "line %zu: %.100s\n%.*s", err.line, err.message,
                     (int)(need < 300 ? need : 300), buf);
            violation("a written file does not read back", st);
        }
        BEGIN("po_exchange_read");
        OUTB(&h2, sizeof h2);
        OUTB(back, sizeof back);
        OUTB(gback, sizeof gback);
        st = po_exchange_read(buf, need, &h2, back, chance(4) ? nc / 2 : nc, gback,
                              chance(4) ? ng / 2 : ng, &nc, &ng, &err);
        if (st != PO_OK && st != PO_EWORKSPACE) {
            snprintf(cur_desc, sizeof cur_desc, "line %zu: %.100s\n%.*s", err.line, err.message,
                     (int)(need < 300 ? need : 300), buf);
            violation("a written file does not read back", st);
        }
        END_NOFINITE(st);
        break;
    }
    case 2: { /* the readers on raw bytes */
        size_t len = u8() % 200, j;
        char *t = block(len + 1);
        for (j = 0; j < len; j++)
            t[j] = (char)u8();
        BEGIN("po_exchange_read");
        describe("len %zu", len, 0);
        OUTB(&h2, sizeof h2);
        OUTB(&err, sizeof err);
        allow_last();
        st = po_exchange_read(chance(8) ? NULL : t, len, &h2, NULL, 0, NULL, 0, &nc, &ng, &err);
        END_NOFINITE(st);
        BEGIN("po_vgg_read");
        OUTD(o, 12);
        OUTB(&err, sizeof err);
        allow_last();
        st = po_vgg_read(t, len, REQ(o), &err);
        END(st);
        BEGIN("po_pix4d_read_offset");
        OUTD(o, 3);
        OUTB(&err, sizeof err);
        allow_last();
        st = po_pix4d_read_offset(t, len, REQ(o), &err);
        END(st);
        break;
    }
    case 3: {
        double *P = cam(0);
        size_t cap = chance(2) ? 0 : u16() % 400;
        char *b = block(cap + 1);
        BEGIN("po_vgg_write");
        OUTB(cap ? b : NULL, cap);
        OUTB(&need, sizeof need);
        allow_last();
        st = po_vgg_write(REQ(P), cap ? b : NULL, cap, REQ(&need));
        END_NOFINITE(st);
        if (st == PO_OK) {
            BEGIN("po_vgg_read");
                OUTD(o, 12);
            err.message[0] = '\0';
            st = po_vgg_read(b, need, o, &err);
            snprintf(cur_desc, sizeof cur_desc, "%.100s\n%.300s", err.message, b);
            END(st);
            if (st != PO_OK) /* the writer refuses what the reader refuses */
                violation("a written P does not read back", st);
        }
        break;
    }
    case 4: {
        double *off = vec(3);
        size_t cap = u16() % 120;
        char *b = block(cap + 1);
        BEGIN("po_pix4d_write_offset");
        OUTB(cap ? b : NULL, cap);
        OUTB(&need, sizeof need);
        allow_last();
        st = po_pix4d_write_offset(REQ(off), cap ? b : NULL, cap, REQ(&need));
        END_NOFINITE(st);
        if (st == PO_OK) {
            BEGIN("po_pix4d_read_offset");
                OUTD(o, 3);
            st = po_pix4d_read_offset(b, need, o, NULL);
            END(st);
            if (st != PO_OK)
                violation("a written offset does not read back", st);
        }
        break;
    }
    case 5: {
        size_t cap = u16() % 1200, cap2;
        char *b = block(cap + 1);
        BEGIN("po_pix4d_write_pmatrix");
        OUTB(cap ? b : NULL, cap);
        OUTB(&need, sizeof need);
        allow_last();
        st = po_pix4d_write_pmatrix(ncam, ncam ? REQ(cams) : NULL, cap ? b : NULL, cap, REQ(&need));
        END_NOFINITE(st);
        if (st != PO_OK)
            break;
        cap2 = u8() % 5;
        BEGIN("po_pix4d_read_pmatrix");
        OUTB(back, sizeof back);
        OUTB(&nc, sizeof nc);
        allow_last();
        st = po_pix4d_read_pmatrix(b, need, chance(3) ? NULL : back, cap2, &nc, NULL);
        END_NOFINITE(st);
        break;
    }
    case 6: {
        int origin = (int)(u8() % 5) - 1, yaxis = (int)(u8() % 4) - 1;
        unsigned flags = u8() % 3;
        size_t c1 = u16() % 600, c2 = u16() % 900, n1, n2, cap2;
        char *b1 = block(c1 + 1), *b2 = block(c2 + 1);
        BEGIN("po_colmap_write");
        OUTB(c1 ? b1 : NULL, c1);
        OUTB(c2 ? b2 : NULL, c2);
        OUTB(&n1, sizeof n1);
        allow_last();
        OUTB(&n2, sizeof n2);
        allow_last();
        st = po_colmap_write(ncam, ncam ? REQ(cams) : NULL, origin, yaxis, flags, c1 ? b1 : NULL,
                             c1, REQ(&n1), c2 ? b2 : NULL, c2, REQ(&n2));
        END_NOFINITE(st);
        if (st != PO_OK)
            break;
        cap2 = u8() % 5;
        BEGIN("po_colmap_read");
        OUTB(back, sizeof back);
        OUTB(&nc, sizeof nc);
        allow_last();
        OUTB(&err, sizeof err);
        allow_last();
        st = po_colmap_read(b1, n1, b2, n2, origin, yaxis, chance(3) ? NULL : back, cap2, &nc,
                            &err);
        END_NOFINITE(st);
        break;
    }
    case 7: { /* grids */
        po_grid g;
        size_t nn;
        double xa[2], d[2];
        double *pt = vec(2);
        memset(&g, 0, sizeof g);
        g.nx = chance(8) ? u8() % 70 : 2 + u8() % 3;
        g.ny = chance(8) ? u8() % 70 : 2 + u8() % 3;
        g.x0 = chance(2) ? 0.0 : val();
        g.y0 = chance(2) ? 0.0 : val();
        g.dx = chance(2) ? 100.0 : val();
        g.dy = chance(2) ? 100.0 : val();
        nn = 2 * g.nx * g.ny;
        g.d = chance(16) ? NULL : block(nn * sizeof(double) + 1);
        for (i = 0; g.d && i < nn; i++)
            g.d[i] = chance(16) ? val() : (double)(int)(u8() % 64 - 32) * (chance(8) ? 1e3 : 0.1);
        BEGIN("po_grid_eval");
        OUTD(d, 2);
        st = po_grid_eval(REQ(&g), pt[0], pt[1], REQ(d));
        END(st);
        BEGIN("po_correct_point");
        OUTD(xa, 2);
        END(po_correct_point(REQ(&g), REQ(pt), REQ(xa)));
        BEGIN("po_uncorrect_point");
        OUTD(xa, 2);
        END(po_uncorrect_point(REQ(&g), REQ(pt), REQ(xa)));
        BEGIN("po_correct_point"); /* xa and x may alias */
        INOUTD(pt, 2);
        END(po_correct_point(&g, pt, pt));
        break;
    }
    default: {
        int origin = (int)(u8() % 5) - 1, yaxis = (int)(u8() % 4) - 1;
        size_t w = chance(4) ? 0 : u16(), hh = chance(4) ? 0 : u16();
        double *P = cam(0), *off = vec(3);
        BEGIN("po_convention_matrix");
        OUTD(o, 9);
        END(po_convention_matrix(origin, yaxis, w, hh, REQ(o)));
        BEGIN("po_camera_remove_offset");
        if (chance(2)) {
            INOUTD(P, 12);
            END(po_camera_remove_offset(P, off, P));
        } else {
            OUTD(o, 12);
            END(po_camera_remove_offset(REQ(P), REQ(off), REQ(o)));
        }
        if (chance(8)) {
            po_camera *pc = NULL;
            BEGIN("po_exchange_read_path");
                OUTB(&nc, sizeof nc);
            allow_last();
            st = po_exchange_read_path(chance(2) ? "/nonexistent/porient-fuzz" : "/dev/null",
                                       &h2, &pc, &nc, &err);
            END_NOFINITE(st);
            po_exchange_free(pc);
            BEGIN("po_exchange_write_path");
            END_NOFINITE(po_exchange_write_path(chance(2) ? "/nonexistent/x" : "/dev/null", &h,
                                                ncam, cams, 0));
            BEGIN("po_exchange_read_alloc");
                OUTB(&nc, sizeof nc);
            allow_last();
            st = po_exchange_read_alloc("porient-cameras 1.0\n", 20, &h2, &pc, &nc, &err);
            END_NOFINITE(st);
            po_exchange_free(pc);
        }
        break;
    }
    }
}

static void call_misc(void)
{
    int s = (int)(u8() % 20) - 3;
    if (!po_strerror((po_status)s) || !po_version()) {
        cur_fn = "po_strerror";
        violation("NULL string", PO_OK);
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    int calls;
    in_data = data;
    in_size = size;
    in_pos = 0;
    make_scene();
    for (calls = 0; calls < 4 && in_pos < in_size; calls++) {
        unsigned part = u8(), which = u8();
        switch (part % 8) {
        case 0: call_geometry(which); break;
        case 1: call_one_image(which); break;
        case 2: call_two_images(which); break;
        case 3: call_relative(which); break;
        case 4: call_three_images(which); break;
        case 5: call_robust(which); break;
        case 6: call_exchange(which); break;
        default: call_misc(); break;
        }
        free_blocks();
    }
    free_blocks();
    return 0;
}

#ifdef PO_FUZZ_DRIVER
/* Replay of files and directories, then PO_FUZZ_RUNS inputs of a fixed PRNG. */
#include <dirent.h>

static void run_file(const char *path)
{
    FILE *f = fopen(path, "rb");
    uint8_t *buf;
    long len;
    if (!f)
        return;
    fseek(f, 0, SEEK_END);
    len = ftell(f);
    fseek(f, 0, SEEK_SET);
    buf = malloc(len > 0 ? (size_t)len : 1);
    if (buf && fread(buf, 1, (size_t)len, f) == (size_t)len)
        LLVMFuzzerTestOneInput(buf, (size_t)len);
    free(buf);
    fclose(f);
}

int main(int argc, char **argv)
{
    int i;
    long runs = getenv("PO_FUZZ_RUNS") ? atol(getenv("PO_FUZZ_RUNS")) : 500, r;
    uint64_t state = 12345;
    uint8_t buf[512];
    keep_going = getenv("PO_FUZZ_KEEP_GOING") != NULL;
    setvbuf(stdout, NULL, _IOLBF, 0);
    for (i = 1; i < argc; i++) {
        DIR *d = opendir(argv[i]);
        if (d) {
            struct dirent *e;
            char p[4096];
            while ((e = readdir(d)) != NULL) {
                if (e->d_name[0] == '.')
                    continue;
                snprintf(p, sizeof p, "%s/%s", argv[i], e->d_name);
                run_file(p);
            }
            closedir(d);
        } else {
            run_file(argv[i]);
        }
    }
    for (r = 0; r < runs; r++) {
        size_t j, len = 16 + (size_t)(state % 400);
        for (j = 0; j < len; j++) {
            state = state * 6364136223846793005ull + 1442695040888963407ull;
            buf[j] = (uint8_t)(state >> 56);
        }
        LLVMFuzzerTestOneInput(buf, len);
    }
    printf("fuzz_api: %ld generated inputs, no contract violation\n", runs);
    return 0;
}
#endif
