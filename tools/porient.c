/*
 * porient — the command-line tool. One binary with subcommands (PROJ cs2cs style): reads
 * files or stdin, writes stdout, '#' comments, one observation per line, errors on stderr
 * naming file and line; sysexits-style exit codes.
 *
 * The commands are in cmd_one.c (dlt, decompose), cmd_convert.c, cmd_two.c (fundamental,
 * relori) and cmd_three.c (trifocal, transfer), with the helpers they share in
 * cmd_common.c, cameras.c and cmd_robust.c (cmd.h); this file has main, the help texts and
 * the shared input/output helpers (porient_tool.h).
 */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "porient.h"
#include "porient_tool.h"

/* the robust options of dlt, fundamental, relori and trifocal (cmd_robust.c: pt_robust_arg) */
#define RANSAC_OPTIONS                                                                     \
    "  --ransac             robust estimate (RANSAC with local optimisation, see\n"         \
    "                       include/porient/robust.h)\n"                                     \
    "  --threshold T        inlier threshold in pixels (default 1); without --ransac the\n" \
    "                       scale of the outlier hint\n"                                     \
    "  --confidence C       requested confidence, 0 < C < 1 (default 0.999)\n"              \
    "  --max-iterations N   cap on the samples drawn (default: automatic, from the\n"     \
    "                       confidence at 20% inliers, about 1.6e6 for F)\n"             \
    "  --seed S             random seed, an unsigned integer (default 24301, the library's)\n" \
    "  --residuals FILE     one line per observation into FILE: input line, residual in\n" \
    "                       pixels ('-' if none), inlier 1/0 (trifocal: the point triplets)\n"

/* what --ransac reports, and the warnings */
#define RANSAC_REPORT                                                                     \
    "With --ransac the output ends in comment lines: '# ransac: I of N inliers (...), K\n" \
    "samples (...), stop: REASON' (confidence: reached; max-iterations or unconfirmed:\n"  \
    "at the cap) and '# mask' lines of the inlier flags (1/0) in input order; --json\n"    \
    "has inliers, mask, ransac (threshold, confidence, max_iterations (the cap in force),\n" \
    "seed, samples, models, rms, confidence_reached, stop_reason, below_confidence) and\n" \
    "warnings. A run that stops at its cap below the requested confidence warns on\n"      \
    "standard error (and in warnings); so does a least-squares estimate without\n"         \
    "--ransac whose residuals look like outliers. The exit status of a successful\n"       \
    "estimate stays 0. When standard error is a terminal, --ransac shows its progress\n"   \
    "there.\n"

static const char *const cmd_help[] = {
    "dlt",
    "usage: porient dlt [--name NAME] [--size W H] [--origin O] [--yaxis Y] [--units U]\n"
    "                   [--no-derived]\n"
    "                   [--sigma PX] [--ransac [--threshold T] [--confidence C]\n"
    "                   [--max-iterations N] [--seed S]] [--svg FILE] [--json] [FILE]\n"
    "\n"
    "Resect one camera by the DLT (EN §4.2) from lines 'x y X Y Z' (an image point in\n"
    "pixels and its object point); at least 6 points. Writes the camera in the exchange\n"
    "format (docs/exchange-format.md) with the derived K, R, X0 (unless --no-derived) and the\n"
    "reprojection RMS (of the inliers with --ransac) as a comment after the end marker.\n"
    "  --name NAME   image name (default: the file name without directory and extension)\n"
    "  --size W H    image size in pixels (default 0 0: unknown)\n"
    "  --origin O    the points' image origin: corner, centre (default), image-centre\n"
    "  --yaxis Y     down (default) or up\n"
    "  --units U     the object points' unit: m, mm, cm, km, ft, us-ft, in, unitless\n"
    "                (default)\n"
    "  --sigma PX    image noise, pixels (default 1): prints sigma0 and the standard\n"
    "                deviations of c, xH, yH, omega, phi, kappa, X0; cov P into the file\n"
    "  --json        a JSON object instead: name, n, rms, P, K, R, X0, sigma, sigma0,\n"
    "                std_..., warnings\n"
    "  --svg FILE    a picture (SVG) of the residual vectors x - P X over the image frame\n"
    "                (--size; the points' extent without it), scaled, with a scale bar;\n"
    "                outliers of --ransac in red\n"
    RANSAC_OPTIONS
    "--ransac: 6-point DLT samples, reprojection error.\n"
    RANSAC_REPORT,
    "resect",
    "usage: porient resect --K 'k11 ... k33' [--name NAME] [--size W H]\n"
    "                      [--ransac [--threshold T] [--confidence C] [--max-iterations N]\n"
    "                      [--seed S]] [--lines LINES] [--json] [FILE]\n"
    "\n"
    "Spatial resection with known calibration (EN §4.2, DE §3.3) from lines 'x y X Y Z'\n"
    "(an image point in pixels and its object point); at least 4 points, planar or not:\n"
    "R, X0 of least reprojection error with every point in front (P3P starts, then\n"
    "Levenberg-Marquardt). Writes the camera P = K R [I | -X0] in the exchange format with\n"
    "K, R, X0 and the reprojection RMS (of the inliers with --ransac) as a comment.\n"
    "  --K '9 numbers'  the calibration, row-major, upper triangular\n"
    "  --name NAME      image name (default: the file name without directory and extension)\n"
    "  --size W H       image size in pixels (default 0 0: unknown)\n"
    "  --json           a JSON object instead: name, n, rms, P, K, R, X0, warnings\n"
    "  --lines LINES    also straight lines 'a b c L1 .. L6' (image line in pixels, Plucker\n"
    "                   object line: direction, moment), FILE's points optional; lines and\n"
    "                   points together >= 3 (po_resection_lines); JSON: name, n_lines,\n"
    "                   n_points, rms_lines, rms_points, P, K, R, X0; no --ransac\n"
    RANSAC_OPTIONS
    "--ransac: P3P samples, reprojection error (a point behind the camera is an outlier).\n"
    RANSAC_REPORT,
    "decompose",
    "usage: porient decompose [--from pcam|vgg] [--radians] [--json] [FILE...]\n"
    "\n"
    "Decompose each camera P = lambda K R [I | -X0] (DE (13)-(16)): prints K, R (world to\n"
    "camera), X0, the angles omega, phi, kappa with R = (Rx(omega) Ry(phi) Rz(kappa))^T (the\n"
    "camera frame x right, y down, z viewing direction) and c, s, m, xH, yH of K.\n"
    "  --from F    input format: pcam (exchange format, default) or vgg (.P files)\n"
    "  --radians   angles in radians (default degrees)\n"
    "  --json      a JSON array of objects\n",
    "convert",
    "usage: porient convert --from F --to F [options] FILE...\n"
    "\n"
    "Convert camera files. Formats F: pcam (the exchange format), vgg (.P, one per image),\n"
    "pix4d (pmatrix.txt, with --offset offset.xyz), colmap (a model directory, binary or\n"
    "text, or cameras images [points3D] files, .bin or .txt; output cameras.txt images.txt,\n"
    "PINHOLE), and as input only opencv (calibration files, YAML or XML, one camera each)\n"
    "and bundler (bundle.out [list.txt], with --size). Writes stdout, except vgg with\n"
    "several images and colmap, which write files into --output-dir.\n"
    "A lens with distortion (COLMAP SIMPLE_RADIAL, RADIAL, OPENCV, FULL_OPENCV; OpenCV's\n"
    "4, 5 or 8 coefficients; Bundler's k1 k2) becomes P and the exchange format's\n"
    "correction grid (dK); the residual of the grid against the lens is printed on stderr\n"
    "per camera (and is in --json). What the target cannot carry is said on stderr.\n"
    "  --offset FILE       pix4d input: the offset.xyz of the project\n"
    "  --offset-out FILE   pix4d output: write the offset there\n"
    "  --origin O          image origin of the pcam output for vgg/pix4d/colmap/opencv/\n"
    "                      bundler input: corner, centre, image-centre (default: pix4d\n"
    "                      corner, the others centre)\n"
    "  --yaxis Y           down (default) or up\n"
    "  --size W H          image size for vgg/pix4d/bundler input, and opencv files\n"
    "                      without image_width/image_height (default 0 0: unknown)\n"
    "  --grid NX NY        nodes of the correction grids (2 to 64 each; default 64 along\n"
    "                      the longer side of the image, the other in proportion)\n"
    "  --drop-skew         colmap output: set a nonzero skew to zero (lossy)\n"
    "  --output-dir DIR    where vgg (NAME.P) and colmap (cameras.txt, images.txt) go\n"
    "  --json              a JSON object instead of the text on stdout: from, to, n,\n"
    "                      units, origin, yaxis, offset, cameras (name, size, P as handed\n"
    "                      to the target format, grid, lens: model, params, grid_residual\n"
    "                      [max, RMS] in pixels), files (those written), warnings (the\n"
    "                      losses said on stderr), output (the text or null)\n"
    "What each conversion loses is listed in docs/exchange-format.md and\n"
    "docs/camera-files.md.\n",
    "fundamental",
    "usage: porient fundamental [--sigma PX] [--ransac [--threshold T] [--confidence C]\n"
    "                           [--max-iterations N] [--seed S]] [--svg FILE [--size W H]]\n"
    "                           [--json] [FILE]\n"
    "\n"
    "Fundamental matrix (EN §5.2, x1^T F x2 = 0; OpenCV's F is its transpose) from lines\n"
    "'x1 y1 x2 y2': the 8-point method, or with --ransac the robust estimate. Prints F as\n"
    "three rows.\n"
    "  --sigma PX           image noise, pixels (default 1): sigma0, std of F's entries\n"
    "  --json               a JSON object: n, F, sigma, sigma0, std_F, warnings\n"
    "  --svg FILE           a picture (SVG) of image 2: its points and the epipolar lines\n"
    "                       F^T x1 (at most 100, spread over the points), clipped to the\n"
    "                       frame; outliers of --ransac in red, their lines dashed\n"
    "  --size W H           image 2's size in pixels for --svg (default: the points' extent)\n"
    RANSAC_OPTIONS
    "--ransac: 7-point samples, Sampson distance.\n"
    RANSAC_REPORT,
    "relori",
    "usage: porient relori --K 'k11 ... k33' [--K2 '...'] [--sigma PX]\n"
    "                      [--ransac [--threshold T] [--confidence C] [--max-iterations N]\n"
    "                      [--seed S]] [--json] [FILE]\n"
    "\n"
    "Relative orientation (EN §5.2) from lines 'x1 y1 x2 y2' in pixels and the calibration\n"
    "K (9 numbers, row-major; --K2 for a second camera): E by the linear 8-point method on\n"
    "reduced coordinates (with --ransac: the robust E, 5-point samples, Sampson distance in\n"
    "pixels), then R and the unit base T chosen by cheirality (over the inliers).\n"
    "P1 = [I | 0], P2 = R [I | -T].\n"
    "  --K '9 numbers'      calibration of camera 1 (and 2 without --K2), upper triangular\n"
    "  --K2 '9 numbers'     calibration of camera 2\n"
    "  --sigma PX           image noise, pixels (default 1): sigma0, std of R (deg), T\n"
    "  --json               a JSON object: n, E, R, T, sigma, sigma0, std_R_deg, std_T,\n"
    "                       warnings\n"
    RANSAC_OPTIONS
    RANSAC_REPORT,
    "homography",
    "usage: porient homography [--ransac [--threshold T] [--confidence C]\n"
    "                          [--max-iterations N] [--seed S]] [--json] [FILE]\n"
    "\n"
    "Plane homography x2 = H x1 (up to scale; OpenCV's findHomography orientation) from\n"
    "lines 'x1 y1 x2 y2': the normalised DLT, or with --ransac the robust estimate.\n"
    "Prints H as three rows, unit Frobenius norm, det H > 0.\n"
    "  --json               a JSON object: n, H, warnings\n"
    RANSAC_OPTIONS
    "--ransac: 4-point samples, transfer error |x2 - H x1| into image 2.\n"
    RANSAC_REPORT,
    "trifocal",
    "usage: porient trifocal [--method M] [--ransac [--threshold T] [--confidence C]\n"
    "                        [--max-iterations N] [--seed S]] [--json] [FILE]\n"
    "\n"
    "Trifocal tensor (EN §6) from point triplets 'x1 y1 x2 y2 x3 y3' (6 numbers), line\n"
    "triplets 'a1 b1 c1 a2 b2 c2 a3 b3 c3' (9 numbers, homogeneous lines) and segment\n"
    "triplets 'xa1 ya1 xb1 yb1 ... xb3 yb3' (12 numbers, two end points per image), mixed\n"
    "in one file. Prints T as 3 lines of 9 numbers, T(i,j,k) at 9i + 3j + k.\n"
    "  --method M   algebraic (default: Hartley's consistent tensor, the one to transfer\n"
    "               lines with), linear (the linear estimate, 26 dof), or optimal (the\n"
    "               maximum-likelihood tensor of the points and segments; homogeneous\n"
    "               lines are refused: the reprojection error needs end points)\n"
    "  --json       a JSON object: method, points, lines, segments, T (27 numbers),\n"
    "               warnings, and for optimal rms (pixels)\n"
    RANSAC_OPTIONS
    "--ransac: point triplets only (lines are refused); the inliers by 7-point linear\n"
    "samples and the transfer error into image 3, then --method's tensor from the inliers\n"
    "(linear: RANSAC's own, refined over all triplets).\n"
    RANSAC_REPORT,
    "transfer",
    "usage: porient transfer --tensor FILE [--json] [FILE]\n"
    "\n"
    "Point transfer into image 3 (EN (7)) with the tensor of FILE (27 numbers, as\n"
    "'porient trifocal' writes them, or on one line, or in lines of 3) of lines\n"
    "'x1 y1 x2 y2'; prints 'x3 y3' per line.\n"
    "  --tensor FILE   the trifocal tensor\n"
    "  --json          a JSON array of [x3, y3] pairs\n",
    NULL};

static void usage(FILE *f)
{
    fprintf(f,
            "usage: porient [--version] [--help] COMMAND [ARGS]\n"
            "\n"
            "Photogrammetric orientation from points and lines (Förstner's procedures).\n"
            "Reads files (or stdin without FILE, or '-'), writes stdout; '#' starts a comment;\n"
            "one observation per line.\n"
            "\n"
            "commands:\n"
            "  dlt          resect a camera from 'x y X Y Z' lines (exchange format out)\n"
            "  resect       resect a camera with known K from 'x y X Y Z' lines\n"
            "  decompose    camera file -> K, R, X0, omega-phi-kappa\n"
            "  convert      between the exchange format and VGG, Pix4D, COLMAP files;\n"
            "               from OpenCV calibrations and Bundler files (lenses as grids)\n"
            "  fundamental  fundamental matrix from 'x1 y1 x2 y2'\n"
            "  relori       relative orientation with known K\n"
            "  homography   plane homography x2 = H x1 from 'x1 y1 x2 y2'\n"
            "  trifocal     trifocal tensor from point and line triplets\n"
            "  transfer     point transfer into a third image\n"
            "\n"
            "options:\n"
            "  --version   print the library version and exit\n"
            "  --help      print this help and exit ('porient COMMAND --help' for a command)\n"
            "\n"
             "dlt, resect, fundamental, relori, homography and trifocal take --ransac (robust\n"
             "estimate) with --threshold, --confidence, --max-iterations and --seed.\n"
            "Options as GNU's: '--threshold 2' or '--threshold=2'; '--' ends the options.\n"
            "--format F (every command): numbers as the shortest text that reads back\n"
            "exactly (the default, 'shortest') or in the printf conversion F, e.g. %%.6f.\n"
            "An input is read whole, up to PORIENT_MAX_INPUT bytes (environment; k, M, G\n"
            "suffixes; default 1G; another value is a usage error).\n"
            "\n"
            "exit status: 0 success, 2 usage, 65 bad data, 66 missing input, 70 internal\n"
            "error, 74 input/output error. A warning on stderr (RANSAC stopped below its\n"
            "confidence, residuals that look like outliers) leaves a successful estimate 0.\n");
}

int pt_help(const char *cmd, FILE *f)
{
    size_t i;
    for (i = 0; cmd_help[i]; i += 2)
        if (strcmp(cmd_help[i], cmd) == 0) {
            fputs(cmd_help[i + 1], f);
            return 1;
        }
    return 0;
}

/*
 * --format F / --format=F of any command (before a "--"): set the number format and take
 * the option out of argv, so that the commands' own option loops never see it. Returns
 * the new argc, or −1 after a usage error.
 */
static int take_format(int argc, char **argv, const char *cmd)
{
    int i, j, n = argc;
    for (i = 2; i < n && strcmp(argv[i], "--") != 0;) {
        const char *v = NULL;
        int take = 0;
        if (strcmp(argv[i], "--format") == 0) {
            if (i + 1 >= n) {
                pt_usage_error(cmd, "option '%s' needs a value", argv[i]);
                return -1;
            }
            v = argv[i + 1], take = 2;
        } else if (strncmp(argv[i], "--format=", 9) == 0) {
            v = argv[i] + 9, take = 1;
        }
        if (!take) {
            i++;
            continue;
        }
        if (pt_set_number_format(v) != 0) {
            pt_usage_error(cmd, "bad --format '%s' (shortest, or %%[.P]C with C one of e E f "
                           "g G, P <= 40)", v);
            return -1;
        }
        for (j = i; j + take <= n; j++) /* argv[n] is the NULL */
            argv[j] = argv[j + take];
        n -= take;
    }
    return n;
}

int main(int argc, char **argv)
{
    static const struct {
        const char *name;
        int (*run)(int, char **);
    } cmds[] = {{"dlt", pt_cmd_dlt},
                {"decompose", pt_cmd_decompose},
                {"resect", pt_cmd_resect},
                {"convert", pt_cmd_convert},
                {"fundamental", pt_cmd_fundamental},
                {"relori", pt_cmd_relori},
                {"homography", pt_cmd_homography},
                {"trifocal", pt_cmd_trifocal},
                {"transfer", pt_cmd_transfer}};
    size_t i;
    int k;
    if (argc < 2) {
        usage(stderr);
        return EX_USAGE;
    }
    if (strcmp(argv[1], "--version") == 0) {
        printf("porient %s\n", po_version());
        return EX_OK;
    }
    if (strcmp(argv[1], "--help") == 0 || strcmp(argv[1], "-h") == 0) {
        usage(stdout);
        return EX_OK;
    }
    for (i = 0; i < sizeof cmds / sizeof cmds[0]; i++)
        if (strcmp(argv[1], cmds[i].name) == 0) {
            for (k = 2; k < argc && strcmp(argv[k], "--") != 0; k++)
                if (strcmp(argv[k], "--help") == 0 || strcmp(argv[k], "-h") == 0) {
                    pt_help(argv[1], stdout);
                    return EX_OK;
                }
            if ((k = take_format(argc, argv, argv[1])) < 0)
                return EX_USAGE;
            argc = k;
            {
                int rc = cmds[i].run(argc - 1, argv + 1);
                /* output is buffered: a full disk or closed pipe shows only here */
                if ((fflush(stdout) != 0 || ferror(stdout)) && rc == EX_OK) {
                    fprintf(stderr, "porient %s: error writing the output\n", argv[1]);
                    rc = EX_IOERR;
                }
                return rc;
            }
        }
    fprintf(stderr, "porient: unknown command '%s' (try 'porient --help')\n", argv[1]);
    return EX_USAGE;
}

/* ---- shared helpers --------------------------------------------------------------------- */

int pt_usage_error(const char *cmd, const char *fmt, const char *arg)
{
    fprintf(stderr, "porient %s: ", cmd);
    fprintf(stderr, fmt, arg);
    fprintf(stderr, " (try 'porient %s --help')\n", cmd);
    return EX_USAGE;
}

int pt_exit_code(po_status st)
{
    switch (st) {
    case PO_OK:
        return EX_OK;
    case PO_EIO:
        return EX_IOERR;
    case PO_EPARSE:
    case PO_ENONFINITE:
    case PO_ETOOFEW:
    case PO_EDEGENERATE:
    case PO_ECHEIRALITY:
    case PO_ENOCONVERGE:
    case PO_EUNSUPPORTED:
    case PO_EINVAL:
        return EX_DATAERR;
    default:
        return EX_SOFTWARE;
    }
}

/*
 * The most bytes one input may have: PORIENT_MAX_INPUT (bytes, with an optional k, M or G
 * suffix) or 1 GiB. An input is read whole (the parsers are strict, from memory), so
 * without a bound /dev/zero or a runaway pipe would exhaust the memory. A value that is not
 * such a size (negative, a fraction, an unknown suffix, zero, beyond a quarter of the
 * address space or overflowing with its suffix) gives 0: the caller refuses it as a usage
 * error rather than reading with another limit than the one asked for.
 */
static size_t max_input(void)
{
    const char *s = getenv("PORIENT_MAX_INPUT");
    char *end;
    unsigned long long v, top = (unsigned long long)((size_t)-1 / 4);
    unsigned shift = 0;
    if (!s || !*s) /* unset or empty: the default, as an empty variable usually means */
        return (size_t)1 << 30;
    if (!(*s >= '0' && *s <= '9'))
        return 0;
    errno = 0;
    v = strtoull(s, &end, 10);
    if (*end == 'k' || *end == 'K')
        shift = 10, end++;
    else if (*end == 'M')
        shift = 20, end++;
    else if (*end == 'G')
        shift = 30, end++;
    if (*end || errno || v == 0 || v > (top >> shift))
        return 0;
    return (size_t)(v << shift);
}

int pt_load(const char *cmd, const char *path, pt_input *in)
{
    FILE *f;
    size_t cap = 65536, limit = max_input();
    int is_stdin = !path || strcmp(path, "-") == 0;
    in->name = is_stdin ? "<stdin>" : path;
    in->len = 0;
    in->buf = NULL;
    if (limit == 0) {
        fprintf(stderr, "porient %s: bad PORIENT_MAX_INPUT '%s' (a positive number of bytes, "
                "optionally with a k, M or G suffix)\n", cmd, getenv("PORIENT_MAX_INPUT"));
        return EX_USAGE;
    }
    in->buf = malloc(cap);
    if (!in->buf) {
        fprintf(stderr, "porient %s: out of memory\n", cmd);
        return EX_SOFTWARE;
    }
    errno = 0;
    f = is_stdin ? stdin : fopen(path, "rb");
    if (!f) {
        fprintf(stderr, "porient %s: %s: cannot open: %s\n", cmd, path,
                errno ? strerror(errno) : "unknown reason");
        free(in->buf);
        in->buf = NULL;
        return EX_NOINPUT;
    }
    for (;;) {
        size_t got = fread(in->buf + in->len, 1, cap - in->len, f);
        in->len += got;
        if (in->len > limit) {
            fprintf(stderr, "porient %s: %s: more than %lu bytes (PORIENT_MAX_INPUT sets the "
                    "limit)\n", cmd, in->name, (unsigned long)limit);
            free(in->buf);
            in->buf = NULL;
            if (!is_stdin)
                fclose(f);
            return EX_DATAERR;
        }
        if (in->len == cap) {
            /* grow by doubling, but not beyond one byte over the limit */
            size_t ncap = cap > limit / 2 ? limit + 1 : 2 * cap;
            char *nb = realloc(in->buf, ncap);
            if (!nb) {
                fprintf(stderr, "porient %s: out of memory\n", cmd);
                free(in->buf);
                in->buf = NULL;
                if (!is_stdin)
                    fclose(f);
                return EX_SOFTWARE;
            }
            in->buf = nb;
            cap = ncap;
        } else if (got == 0 || feof(f) || ferror(f)) {
            break;
        }
    }
    if (ferror(f)) {
        fprintf(stderr, "porient %s: %s: read error: %s\n", cmd, in->name,
                errno ? strerror(errno) : "unknown reason");
        if (!is_stdin)
            fclose(f);
        free(in->buf);
        in->buf = NULL;
        return EX_IOERR;
    }
    if (!is_stdin)
        fclose(f);
    return EX_OK;
}

/* a strict decimal number (no hex, NaN, Inf, commas) in the C locale the tool runs in */
int pt_number(const char *s, size_t n, double *v)
{
    char tmp[80];
    char *end;
    size_t i;
    if (n == 0 || n >= sizeof tmp)
        return 0;
    for (i = 0; i < n; i++) {
        char c = s[i];
        if (!((c >= '0' && c <= '9') || c == '.' || c == '-' || c == '+' || c == 'e' ||
              c == 'E'))
            return 0;
    }
    memcpy(tmp, s, n);
    tmp[n] = '\0';
    *v = strtod(tmp, &end);
    return end == tmp + n && *v == *v && *v - *v == 0.0;
}

#define PT_REPORT_MAX 20

/* reports one malformed line (the first PT_REPORT_MAX of an input) */
static void bad_line(const char *cmd, const pt_input *in, size_t line, pt_rows *out,
                     const char *fmt, const char *a, int alen)
{
    if (++out->nbad > PT_REPORT_MAX)
        return;
    fprintf(stderr, "porient %s: %s:%lu: ", cmd, in->name, (unsigned long)line);
    fprintf(stderr, fmt, alen, a);
    fputc('\n', stderr);
}

int pt_read_rows(const char *cmd, const pt_input *in, const size_t *widths, size_t nwidths,
                 int keep_going, pt_rows *out)
{
    size_t pos = 0, line = 0, cap = 0, stride = 0, i;
    memset(out, 0, sizeof *out);
    for (i = 0; i < nwidths; i++)
        stride = widths[i] > stride ? widths[i] : stride;
    if (stride == 0 || stride > PT_ROW_MAX)
        return EX_SOFTWARE;
    out->stride = stride;
    while (pos < in->len) {
        const char *s = in->buf + pos;
        size_t n = 0, k = 0, w;
        double vals[PT_ROW_MAX + 1]; /* the last: numbers beyond the widest row */
        line++;
        while (pos + n < in->len && s[n] != '\n')
            n++;
        pos += n + 1;
        for (w = 0; w < n && s[w] != '#'; w++)
            ;
        n = w;
        for (w = 0; w < n;) {
            size_t e;
            while (w < n && (s[w] == ' ' || s[w] == '\t' || s[w] == '\r'))
                w++;
            if (w >= n)
                break;
            e = w;
            while (e < n && s[e] != ' ' && s[e] != '\t' && s[e] != '\r')
                e++;
            if (!pt_number(s + w, e - w, &vals[k < stride ? k : stride])) {
                /* pt_number takes decimal numbers only: no NaN, Inf, hex or commas */
                bad_line(cmd, in, line, out, "not a decimal number: '%.*s'", s + w,
                         (int)(e - w < 40 ? e - w : 40));
                k = 0;
                w = n + 1; /* the line is left out */
                break;
            }
            k++;
            w = e;
        }
        if (k == 0)
            continue;
        for (w = 0; w < nwidths && widths[w] != k; w++)
            ;
        if (w == nwidths) {
            char list[64];
            size_t used = 0;
            for (w = 0; w < nwidths && used < sizeof list; w++)
                used += (size_t)snprintf(list + used, sizeof list - used, "%s%lu",
                                         w == 0 ? "" : w + 1 == nwidths ? " or " : ", ",
                                         (unsigned long)widths[w]);
            snprintf(list + (used < sizeof list ? used : sizeof list - 1),
                     sizeof list - (used < sizeof list ? used : sizeof list - 1),
                     " numbers, found %lu", (unsigned long)k);
            bad_line(cmd, in, line, out, "expected %.*s", list, (int)sizeof list);
            continue;
        }
        if (out->n == cap) {
            size_t nc = cap ? 2 * cap : 256;
            double *nv = realloc(out->v, nc * stride * sizeof(double));
            size_t *nw = realloc(out->width, nc * sizeof(size_t));
            size_t *nl = realloc(out->line, nc * sizeof(size_t));
            if (nv)
                out->v = nv;
            if (nw)
                out->width = nw;
            if (nl)
                out->line = nl;
            if (!nv || !nw || !nl) {
                fprintf(stderr, "porient %s: out of memory\n", cmd);
                pt_rows_free(out);
                return EX_SOFTWARE;
            }
            cap = nc;
        }
        memcpy(out->v + stride * out->n, vals, k * sizeof(double));
        out->width[out->n] = k;
        out->line[out->n] = line;
        out->n++;
    }
    if (out->nbad > PT_REPORT_MAX)
        fprintf(stderr, "porient %s: %s: %lu malformed lines in all\n", cmd, in->name,
                (unsigned long)out->nbad);
    if (out->nbad && !keep_going) {
        pt_rows_free(out);
        return EX_DATAERR;
    }
    return EX_OK;
}

void pt_rows_free(pt_rows *r)
{
    free(r->v);
    free(r->width);
    free(r->line);
    memset(r, 0, sizeof *r);
}

/* --format: "" for the shortest text that reads back as the same double, else a checked
 * printf conversion "%[.P]C" with C one of e E f g G */
static char number_format[16] = "";

int pt_set_number_format(const char *s)
{
    size_t k = 1;
    unsigned long p = 0;
    if (strcmp(s, "shortest") == 0) {
        number_format[0] = '\0';
        return 0;
    }
    if (s[0] != '%')
        return -1;
    if (s[k] == '.') {
        if (!(s[++k] >= '0' && s[k] <= '9'))
            return -1;
        while (s[k] >= '0' && s[k] <= '9' && p <= 40)
            p = 10 * p + (unsigned long)(s[k++] - '0');
        if (p > 40)
            return -1;
    }
    if (!s[k] || !strchr("eEfgG", s[k]) || s[k + 1] || strlen(s) >= sizeof number_format)
        return -1;
    strcpy(number_format, s);
    return 0;
}

/*
 * %g writes an integer with fewer significant digits than its exponent in exponent form
 * (500 as 5e+02, 1200 as 1.2e+03); below 10¹⁶ it is written out as the integer it is, as
 * Python's repr and JavaScript do. Such a v is an integer below 2⁵³, so %.0f is exact.
 */
static const char *pt_num_integral(double v, char *buf)
{
    const char *e = strchr(buf, 'e');
    if (e && atoi(e + 1) >= 0 && atoi(e + 1) < 16)
        snprintf(buf, PT_NUM_MAX, "%.0f", v);
    return buf;
}

/*
 * v as the tool prints numbers: by default the shortest of %.1g … %.17g that strtod reads
 * back as v exactly (0.003835059289802767, not %.17g's 0.0038350592898027669: the same
 * double, the digits a reader expects), or in the --format conversion. buf: PT_NUM_MAX.
 */
const char *pt_num(double v, char *buf)
{
    int p;
    if (number_format[0]) {
        snprintf(buf, PT_NUM_MAX, number_format, v);
        return buf;
    }
    if (!isfinite(v)) {
        snprintf(buf, PT_NUM_MAX, "%.17g", v);
        return buf;
    }
    for (p = 1; p < 17; p++) {
        snprintf(buf, PT_NUM_MAX, "%.*g", p, v);
        if (strtod(buf, NULL) == v)
            return pt_num_integral(v, buf);
    }
    snprintf(buf, PT_NUM_MAX, "%.17g", v);
    return buf;
}

void pt_print_doubles(FILE *f, const double *v, size_t n, const char *sep)
{
    char buf[PT_NUM_MAX];
    size_t i;
    for (i = 0; i < n; i++)
        fprintf(f, "%s%s", i ? sep : "", pt_num(v[i], buf));
}

void pt_json_array(FILE *f, const char *key, const double *v, size_t n)
{
    fprintf(f, "\"%s\": [", key);
    pt_print_doubles(f, v, n, ", ");
    fprintf(f, "]");
}

/* bytes of the valid UTF-8 sequence at s (NUL-terminated), 0 if invalid */
static size_t utf8_seq(const unsigned char *s)
{
    unsigned long cp;
    size_t k, i;
    if (s[0] < 0x80)
        return 1;
    if (s[0] >= 0xC2 && s[0] <= 0xDF)
        k = 2, cp = s[0] & 0x1Fu;
    else if (s[0] >= 0xE0 && s[0] <= 0xEF)
        k = 3, cp = s[0] & 0x0Fu;
    else if (s[0] >= 0xF0 && s[0] <= 0xF4)
        k = 4, cp = s[0] & 0x07u;
    else
        return 0;
    for (i = 1; i < k; i++) {
        if ((s[i] & 0xC0) != 0x80) /* also stops at the NUL */
            return 0;
        cp = (cp << 6) | (s[i] & 0x3Fu);
    }
    if ((k == 3 && cp < 0x800) || (k == 4 && (cp < 0x10000 || cp > 0x10FFFF)) ||
        (cp >= 0xD800 && cp <= 0xDFFF))
        return 0;
    return k;
}

/* a JSON string: quotes, backslashes and control characters escaped, bytes that are not
 * UTF-8 (a file name may have any) replaced by U+FFFD so that the output stays JSON */
void pt_json_string(FILE *f, const char *s)
{
    const unsigned char *u = (const unsigned char *)s;
    fputc('"', f);
    while (*u) {
        size_t k = utf8_seq(u);
        if (k == 0) {
            fputs("\\ufffd", f);
            u++;
        } else if (*u == '"' || *u == '\\') {
            fprintf(f, "\\%c", *u++);
        } else if (*u < 0x20) {
            fprintf(f, "\\u%04x", *u++);
        } else {
            fwrite(u, 1, k, f);
            u += k;
        }
    }
    fputc('"', f);
}
