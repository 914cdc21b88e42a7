/*
 * What the command files of the porient tool share (cmd_*.c, cameras.c); porient_tool.h
 * has what porient.c gives them. The comments on each function are at its definition.
 */
#ifndef PORIENT_CMD_H
#define PORIENT_CMD_H

#include <stddef.h>

#include "porient.h"
#include "porient_tool.h"

#define PT_MAXPOS 64 /* positional arguments */

/* ---- cmd_common.c: options, input, printing ------------------------------------------- */

extern const char *const pt_origins[]; /* --origin words, indexed by PO_ORIGIN_* */
extern const char *const pt_yaxes[];   /* --yaxis words, indexed by PO_YAXIS_* */
extern const char *const pt_units[];   /* --units words: the exchange format's units */

int pt_opt(int argc, char **argv, int *i, const char *name, int nval, char **val, int *err);
int pt_flag(const char *arg, const char *name);
int pt_word(const char *s, const char *const *words);
int pt_parse_size(const char *cmd, char **v, size_t *w, size_t *h);
int pt_parse_numbers(const char *s, double *v, size_t n);
void pt_basename_noext(const char *path, char *out, size_t cap);
int pt_library_error(const char *cmd, const char *what, po_status st);
int pt_file_arg(const char *cmd, const char *arg, int *json, const char **file);
int pt_files_arg(const char *cmd, char *arg, int *json, char **files, int *nfiles);
int pt_load_rows(const char *cmd, const char *file, const size_t *widths, size_t nw,
                 int keep_going, pt_rows *rows, const char **name);
void pt_print_row(const char *label, const double *v, size_t n);
void pt_json_krx(const double K[9], const double R[9], const double X0[3]);
/* cmd_resect_lines.c: resect --lines FILE [points FILE] (po_resection_lines) */
int pt_resect_lines(const char *cmd, const char *lines_file, const char *points_file,
                    const double K[9], const char *name, size_t width, size_t height, int json);

/* ---- cameras.c: cameras in and out of the supported formats ---------------------------- */

enum { PT_FMT_PCAM, PT_FMT_VGG, PT_FMT_PIX4D, PT_FMT_COLMAP, PT_FMT_OPENCV, PT_FMT_BUNDLER };
extern const char *const pt_formats[]; /* --from/--to words, indexed by PT_FMT_* */

/* the lens a camera came with (cmd_import.c), for the report and --json */
typedef struct pt_lens {
    int model;            /* po_distortion_model; PO_DIST_NONE: no lens, no grid */
    size_t np;            /* parameters in p */
    double p[PO_DISTORTION_MAXP];
    double residual[2];   /* the grid against the lens: largest, RMS (pixels) */
} pt_lens;

typedef struct pt_camset {
    po_exchange_header h;
    po_camera *cams; /* one block: the cameras, then their grids */
    size_t n;
    pt_lens *lens;   /* NULL, or one per camera (cmd_import.c) */
} pt_camset;

/* ---- cmd_import.c: COLMAP models (text, binary), OpenCV calibrations, Bundler files ---- */

/* the --grid NX NY of convert (0 0: the default, 64 nodes along the longer side) */
typedef struct pt_import_opts {
    int origin, yaxis;    /* of the output; < 0: the format's default */
    size_t width, height; /* --size, 0 0: none */
    size_t grid_nx, grid_ny;
} pt_import_opts;

int pt_read_colmap_model(const char *cmd, char **files, int nfiles, const pt_import_opts *o,
                         pt_camset *s);
int pt_read_opencv(const char *cmd, char **files, int nfiles, const pt_import_opts *o,
                   pt_camset *s);
int pt_read_bundler(const char *cmd, char **files, int nfiles, const pt_import_opts *o,
                    pt_camset *s);
void pt_note_dropped(const char *cmd, const pt_camset *s, const char *to);
void pt_json_notes(void); /* "warnings": the losses said on stderr by convert */
/* a loss of convert on stderr ("porient CMD: ..."), kept for pt_json_notes */
void pt_note(const char *cmd, const char *fmt, ...);
const char *pt_lens_name(int model);

void pt_camset_free(pt_camset *s);
int pt_read_cameras(const char *cmd, int fmt, char **files, int nfiles,
                    const char *offset_file, int origin, int yaxis, size_t width,
                    size_t height, pt_camset *s);
int pt_exchange_text(const char *cmd, const po_exchange_header *h, size_t n,
                     const po_camera *c, unsigned flags, char **out, size_t *len);
int pt_print_exchange(const char *cmd, const po_exchange_header *h, size_t n,
                      const po_camera *c, unsigned flags);
po_status pt_reconvention(po_camera *c, int o1, int y1, int o2, int y2);
int pt_drop_offset(const char *cmd, pt_camset *s, const char *to);
void pt_json_cameras(const pt_camset *s, int origin, int yaxis);

/* ---- cmd_robust.c: --ransac and its options, shared by dlt, fundamental, relori and
 * trifocal ------------------------------------------------------------------------------ */

/* the progress line of a robust run (cmd_robust.c: progress) */
typedef struct pt_progress_state {
    const char *cmd;
    double last; /* seconds of the last update (CLOCK_MONOTONIC) */
    int shown;
} pt_progress_state;

#define PT_MAX_WARNINGS 4

/* The state of one estimating command: the --ransac options, the run's statistics and
 * inlier flags, and the warnings (printed on stderr when raised, listed again in --json). */
typedef struct pt_estimate {
    const char *cmd;
    int ransac;
    const char *needs_ransac; /* a sampling option given (an error without --ransac) */
    po_robust_options o;
    po_robust_info info;
    pt_progress_state ps;
    size_t n;             /* observations */
    unsigned char *mask;  /* n inlier flags (--ransac) */
    size_t n_inliers;
    int nwarn;
    char warn[PT_MAX_WARNINGS][320];
    const char *residuals; /* --residuals FILE: one line per observation, or NULL */
} pt_estimate;

void pt_estimate_init(pt_estimate *e, const char *cmd);
void pt_estimate_free(pt_estimate *e);
int pt_robust_arg(pt_estimate *e, int argc, char **argv, int *i, int *rc);
int pt_robust_check(const pt_estimate *e);
const po_robust_options *pt_robust_begin(pt_estimate *e, size_t n);
void pt_robust_end(pt_estimate *e, po_status st);
void pt_outlier_hint(pt_estimate *e, double *r, size_t n, const char *what);
int pt_write_residuals(const pt_estimate *e, const pt_rows *rows, const size_t *row_of,
                       const double *r, size_t n, const char *what);
size_t pt_finite_only(double *r, size_t n);
void pt_robust_text(const pt_estimate *e);
void pt_robust_json(const pt_estimate *e);
size_t pt_keep_flagged(double *x, size_t n, const unsigned char *mask);

/* cmd_one.c: an image name as the exchange format takes it (1 to PO_NAME_MAX − 1 bytes, no
 * white space, control character or '#'); a usage error (2) saying which rule it breaks */
int pt_check_name(const char *cmd, const char *s);

/* ---- cmd_points.c: the 'x y X Y Z' point files of dlt and resect ---------------------- */

typedef struct pt_xX {
    pt_rows rows;
    const char *src; /* the input's name, for messages */
    double *x;       /* n×3 image points, w = 1 */
    double *X;       /* n×4 object points, W = 1 */
    double *res;     /* n reprojection errors */
} pt_xX;

int pt_read_xX(const char *cmd, const char *file, size_t min, const char *what, pt_xX *d);
void pt_xX_free(pt_xX *d);
int pt_camera_arg(const char *cmd, int argc, char **argv, int *i, char name[PO_NAME_MAX],
                  size_t *width, size_t *height, int *err, int *rc);
void pt_xX_camera(po_camera *cam, const char *name, size_t width, size_t height);
size_t pt_reprojection_errors(const double P[12], size_t n, const double *x, const double *X,
                              const unsigned char *mask, double *res, double *sum,
                              double *emax);
void pt_xX_json_head(const po_camera *cam, size_t n, double rms);
int pt_xX_text(const char *cmd, const po_exchange_header *h, const po_camera *cam, size_t n,
               const char *src, double rms, double emax, int ransac);

/* ---- svg.c: the pictures of --svg FILE (dlt, fundamental) ------------------------------ */

int pt_svg_dlt(const char *cmd, const char *path, const char *input, const double P[12],
               size_t n, const double *x, const double *X, const unsigned char *mask,
               size_t width, size_t height, double rms);
int pt_svg_fundamental(const char *cmd, const char *path, const char *input,
                       const double F[9], size_t n, const double *x1, const double *x2,
                       const unsigned char *mask, size_t width, size_t height);
/* ---- the precision of an estimate (cmd_uncertainty.c) ---- */
typedef struct pt_uncertainty {
    int ok;             /* a covariance could be computed */
    double sigma;       /* --sigma, pixels */
    double sigma0;      /* the variance factor's square root */
    int nstd;
    double std[11];     /* a posteriori: camera c s m xH yH omega phi kappa (rad) X0;
                         * F its 9 entries; pair R (3 angles, deg) T (3) */
} pt_uncertainty;

/* --sigma PX: 1 if argv[*i] is it (*rc: a usage error's exit code, or 0) */
int pt_sigma_arg(const char *cmd, int argc, char **argv, int *i, double *sigma, int *rc);
/* the standard deviations of the 11 parameters of P from its covariance; 0 if refused */
int pt_params_std(const double P[12], const double cov[144], double std[11]);
/* the covariance of the DLT's P over the points mask flags (NULL: all), a posteriori, into
 * cam->cov (cam->has_cov), σ0 and the parameters' standard deviations into u */
void pt_camera_uncertainty(size_t n, const double *x, const double *X,
                           const unsigned char *mask, double sigma, po_camera *cam,
                           pt_uncertainty *u);
void pt_camera_uncertainty_text(const char *cmd, const pt_uncertainty *u);
/* σ0 and the standard deviations of F's entries (8-point covariance over the inliers) */
void pt_fundamental_uncertainty(size_t n, const double *x1, const double *x2,
                                const unsigned char *mask, double sigma, const double F[9],
                                pt_uncertainty *u);
/* σ0 and the standard deviations of R (3 angles of the tangent rotation, deg) and T from
 * the reduced points n1, n2 (those used), pixel sigma through K1, K2 */
void pt_pair_uncertainty(size_t n, const double *n1, const double *n2, const double K1[9],
                         const double K2[9], double sigma, const double R[9], const double T[3],
                         pt_uncertainty *u);
/* the JSON members ", sigma, sigma0, std_..." of what: "camera", "F" or "pair" */
void pt_uncertainty_json(const pt_uncertainty *u, const char *what);

#endif
