/*
 * porient — the P-matrix exchange format (DE §3.1.2) and importers/exporters of
 * camera files in use (VGG .P, Pix4D pmatrix.txt + offset.xyz, COLMAP cameras.txt and
 * images.txt for pinhole cameras). The format is specified in docs/exchange-format.md.
 *
 * The proposal of DE §3.1.2: where imaging is projective to sufficient accuracy, exchange the
 * 3×4 matrix P of each image, nothing else; otherwise add the position-dependent
 * corrections (Δx', Δy') of P_a = dK · P, dK = [[1, 0, Δx'], [0, 1, Δy'], [0, 0, 1]].
 *
 * Every reader parses from memory (buf, len: no NUL terminator needed) and is strict: it
 * refuses anything it cannot read back exactly, with PO_EPARSE and the offending line in a
 * po_parse_error. Numbers are read by porient's own scanner, locale-independent, never hex,
 * NaN or Inf. Writers write into a caller's buffer and always report the size needed.
 * Only the functions marked "allocates" call malloc; those marked "path" use stdio and
 * return PO_EUNSUPPORTED in builds without it.
 */
#ifndef PORIENT_EXCHANGE_H
#define PORIENT_EXCHANGE_H

#include <stddef.h>

#include "common.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Version of the format this library reads and writes: "porient-cameras 1.0". */
#define PO_EXCHANGE_MAJOR 1
#define PO_EXCHANGE_MINOR 0

#define PO_NAME_MAX 256      /* bytes of an image name including its NUL */
#define PO_UNITS_MAX 16      /* bytes of the units token including its NUL */
#define PO_LINE_MAX 4096     /* longest line accepted, in bytes, without its newline */
#define PO_GRID_MAX 64       /* most grid nodes along either axis */

/* Image coordinate convention: where (0, 0) is, and which way y points. */
#define PO_ORIGIN_CORNER 0       /* corner of the top-left pixel (COLMAP, Metashape) */
#define PO_ORIGIN_CENTRE 1       /* centre of the top-left pixel (OpenCV, VGG data) */
#define PO_ORIGIN_IMAGE_CENTRE 2 /* centre of the image (photogrammetric image coordinates) */
#define PO_YAXIS_DOWN 0          /* y grows with the pixel row */
#define PO_YAXIS_UP 1            /* y grows upwards */

/** Where a reader stopped: 1-based line number (0: not tied to a line) and a message. */
typedef struct po_parse_error {
    size_t line;
    char message[128];
} po_parse_error;

/** File-wide settings of an exchange file. */
typedef struct po_exchange_header {
    int version_major, version_minor; /* as read; the writer writes the library's */
    char units[PO_UNITS_MAX];         /* object units: m, mm, cm, km, ft, us-ft, in, unitless */
    int has_offset;                   /* 1: P holds for object coordinates minus offset */
    double offset[3];
    int origin;                       /* PO_ORIGIN_* */
    int yaxis;                        /* PO_YAXIS_* */
} po_exchange_header;

/**
 * A correction grid (Δx', Δy') at nx × ny nodes, node (i, j) at image position
 * (x0 + i·dx, y0 + j·dy) in the file's image convention, interpolated bilinearly and held
 * constant beyond the outer nodes. d holds 2·nx·ny values, row j after row j − 1, each node
 * as the pair (Δx', Δy'). The grid is indexed by the observed position: an observed point
 * x_a and its projective point x = P X are related by x_a = x + Δ(x_a) (P_a = dK · P).
 */
typedef struct po_grid {
    size_t nx, ny;          /* 2 … PO_GRID_MAX each */
    double x0, y0, dx, dy;  /* dx, dy > 0 */
    double *d;              /* 2·nx·ny values, owned by the caller (or the _alloc reader) */
} po_grid;

/** One image of an exchange file. */
typedef struct po_camera {
    char name[PO_NAME_MAX];     /* unique, UTF-8, no white space or '#' */
    size_t width, height;       /* image size in pixels; 0 0 = unknown */
    double P[12];               /* 3×4 row-major, the authoritative orientation */
    int has_cov;
    double cov[144];            /* 12×12 covariance of the row-major elements of P */
    int has_grid;
    po_grid grid;
    int has_krx;                /* derived K, R, X0 for humans: never authoritative */
    double K[9], R[9], X0[3];
} po_camera;

/* ---------------------------------------------------------------------------------------
 * The exchange format: reading and writing
 * ------------------------------------------------------------------------------------- */

/** Defaults of a header: units "m", no offset, origin PO_ORIGIN_CENTRE, y down. */
PO_API void po_exchange_header_init(po_exchange_header *hdr);

/** A camera with all optional parts absent, the name empty, P zero, size 0 0. */
PO_API void po_camera_init(po_camera *cam);

/**
 * Reads an exchange file from memory without allocating. Call it first with cams = NULL
 * (and grid = NULL) to learn the sizes: it then parses and checks every line except the
 * uniqueness of names and returns PO_OK with hdr, *ncams and *ngrid (doubles of all grids)
 * set. Then call it with arrays of that size: it fills hdr, cams[0 … *ncams) (grids
 * pointing into grid[]) and checks everything.
 *
 * buf, len   the file's bytes (need not be NUL-terminated)
 * hdr        out: file-wide settings (may be NULL)
 * cams       out: up to cap_cams cameras, or NULL to query the sizes
 * grid       out: storage for up to cap_grid doubles of correction grids (may be NULL
 *            when the file has none)
 * ncams, ngrid  out: the number of cameras and of grid doubles in the file (not NULL)
 * err        out: line and message on PO_EPARSE (may be NULL)
 * returns PO_OK; PO_EINVAL (ncams or ngrid NULL, buf NULL with len > 0: NULL with len 0
 *         is an empty text, PO_EPARSE); PO_EPARSE (see docs/exchange-format.md
 *         for every rule: bad magic, unknown major version, BOM, invalid UTF-8, control
 *         characters, lines over PO_LINE_MAX, NaN/Inf/hex/decimal commas, wrong counts,
 *         missing or duplicate keys, duplicate names, rank-deficient P or singular left 3×3,
 *         missing end marker); PO_EWORKSPACE (cap_cams or cap_grid too small: *ncams and
 *         *ngrid give the sizes needed). Outputs other than ncams/ngrid untouched on error.
 * Reentrant; allocates nothing.
 */
PO_API po_status po_exchange_read(const char *buf, size_t len, po_exchange_header *hdr,
                                  po_camera *cams, size_t cap_cams, double *grid,
                                  size_t cap_grid, size_t *ncams, size_t *ngrid,
                                  po_parse_error *err);

/**
 * As po_exchange_read, allocating one block for the cameras and their grids.
 * *cams receives the block (free it with po_exchange_free), *ncams the count.
 * returns as po_exchange_read (except PO_EWORKSPACE: the block always fits), PO_ENOMEM, or
 * PO_EUNSUPPORTED in builds without malloc.
 * Allocates.
 */
PO_API po_status po_exchange_read_alloc(const char *buf, size_t len, po_exchange_header *hdr,
                                        po_camera **cams, size_t *ncams, po_parse_error *err);

/** Frees a block of po_exchange_read_alloc / po_exchange_read_path (NULL is fine). */
PO_API void po_exchange_free(po_camera *cams);

/**
 * Reads an exchange file by path (path "-" is not special). As po_exchange_read_alloc; a
 * file that cannot be opened or read gives PO_EIO (err->line 0). Path; allocates.
 */
PO_API po_status po_exchange_read_path(const char *path, po_exchange_header *hdr,
                                       po_camera **cams, size_t *ncams, po_parse_error *err);

/* flags of po_exchange_write */
#define PO_WRITE_DERIVED 1u  /* write K, R, X0 lines for cameras without has_krx,
                                computed with po_decompose_krx (one_image.h) */

/**
 * Writes an exchange file: magic line, header, one block per camera, end marker. Every
 * number as C's %.17g in the "C" locale, by porient's own exact formatter (no stdio, no
 * locale), so po_exchange_read gives identical doubles.
 *
 * hdr        file-wide settings (version fields ignored: the library's are written)
 * n, cams    the cameras; names must be valid and unique, P rank 3 with regular left 3×3
 * flags      0 or PO_WRITE_DERIVED
 * buf, cap   out: the text and a NUL, if cap is large enough (buf may be NULL when cap 0)
 * needed     out: bytes of the text without the NUL (not NULL)
 * returns PO_OK; PO_EINVAL (NULL, invalid or duplicate name, bad header value or grid);
 *         PO_ENONFINITE (NaN/Inf in any number); PO_EDEGENERATE (singular left 3×3 of P);
 *         PO_EWORKSPACE (cap ≤ *needed; buf untouched). Reentrant; no allocation.
 */
PO_API po_status po_exchange_write(const po_exchange_header *hdr, size_t n,
                                   const po_camera *cams, unsigned flags, char *buf,
                                   size_t cap, size_t *needed);

/** po_exchange_write to a file by path ("-" writes to stdout). PO_EIO on failure. Path;
 *  allocates the text buffer. */
PO_API po_status po_exchange_write_path(const char *path, const po_exchange_header *hdr,
                                        size_t n, const po_camera *cams, unsigned flags);

/* ---------------------------------------------------------------------------------------
 * Correction grids and image conventions
 * ------------------------------------------------------------------------------------- */

/**
 * The correction (Δx', Δy') of a grid at the image position (x, y): bilinear between the
 * four surrounding nodes, the position clamped to the grid's extent.
 * returns PO_OK; PO_EINVAL (NULL, bad grid); PO_ENONFINITE (x or y, or a NaN/Inf node
 * among the four used, or a correction that overflows). No allocation.
 */
PO_API po_status po_grid_eval(const po_grid *grid, double x, double y, double d[2]);

/**
 * Observed → projective: x = x_a − Δ(x_a) (DE §3.1.2, P_a = dK · P), so that x = P X
 * holds for the corrected point. xa, x are Euclidean (x', y') in the file's convention;
 * they may alias. returns as po_grid_eval, and PO_ENONFINITE when x overflows. No
 * allocation.
 */
PO_API po_status po_correct_point(const po_grid *grid, const double xa[2], double x[2]);

/**
 * Projective → observed: solves x_a = x + Δ(x_a) by Newton's method on the bilinear patch,
 * to 1e-12 of the grid spacing (or to the rounding of the coordinates where they, or the
 * corrections, exceed some 10⁴ grid spacings). Where steep corrections fold the map and
 * Newton from x does not converge, every grid cell within max|Δ| of x is solved in closed
 * form (a quadratic); of several solutions (a fold) the first found is returned. xa is
 * untouched on error. No allocation.
 * returns as po_grid_eval (PO_ENONFINITE for a NaN/Inf anywhere in the grid), or
 *         PO_ENOCONVERGE for corrections of some 10⁷ grid spacings
 *         and more (tested without a failure up to 10⁶), so steep that double precision
 *         cannot place the solution inside a cell; no lens or sensor does this.
 */
PO_API po_status po_uncorrect_point(const po_grid *grid, const double x[2], double xa[2]);

/**
 * H (3×3 row-major) with x_conv = H · x_corner_down: maps homogeneous pixels with origin at
 * the corner of the top-left pixel and y down into the convention (origin, yaxis); width
 * and height are needed only for PO_ORIGIN_IMAGE_CENTRE. P in a convention is H · P.
 * returns PO_OK; PO_EINVAL (NULL, unknown origin or yaxis, image centre with a zero size).
 */
PO_API po_status po_convention_matrix(int origin, int yaxis, size_t width, size_t height,
                                      double H[9]);

/**
 * P with the offset removed: P_world = P · [[I, −offset], [0, 1]], valid for coordinates
 * that are not offset. Loses digits when the offset is large (why Pix4D keeps it).
 * returns PO_OK; PO_EINVAL (NULL); PO_ENONFINITE (NaN/Inf, or a result that overflows).
 * P and Pw may alias.
 */
PO_API po_status po_camera_remove_offset(const double P[12], const double offset[3],
                                         double Pw[12]);

/* ---------------------------------------------------------------------------------------
 * Importers and exporters. Each says what it loses. All parse from memory, strictly, with
 * the exchange reader's number scanner and line checks; no allocation.
 * ------------------------------------------------------------------------------------- */

/**
 * VGG .P: three lines of four numbers (P, arbitrary scale and sign). Blank and '#' lines
 * are skipped. The file carries no name, size, convention, covariance or grid: the caller
 * supplies those (the Oxford data use PO_ORIGIN_CENTRE, y down).
 * returns PO_OK; PO_EINVAL (P NULL, or buf NULL with len > 0); PO_EPARSE (with err; also for
 * an empty text, buf NULL with len 0).
 */
PO_API po_status po_vgg_read(const char *buf, size_t len, double P[12], po_parse_error *err);

/**
 * Writes P as a VGG .P file (three lines of four %.17g numbers). Loses everything but P,
 * including the offset (remove it first with po_camera_remove_offset if there is one).
 * returns PO_OK; PO_EINVAL; PO_ENONFINITE; PO_EDEGENERATE (P rank-deficient or its left
 * 3×3 singular, which po_vgg_read refuses); PO_EWORKSPACE (cap ≤ *needed).
 */
PO_API po_status po_vgg_write(const double P[12], char *buf, size_t cap, size_t *needed);

/**
 * Pix4D offset.xyz: one line "X Y Z" (the project offset). returns PO_OK, PO_EINVAL
 * (offset NULL, or buf NULL with len > 0), PO_EPARSE (also for an empty text).
 */
PO_API po_status po_pix4d_read_offset(const char *buf, size_t len, double offset[3],
                                      po_parse_error *err);

/**
 * Pix4D *_pmatrix.txt: lines "name p11 p12 … p34". P maps object coordinates minus the
 * project offset to pixels of the undistorted image: keep the offset in the header.
 * Lost on import: nothing of the file, but the file has no image size (0 0) and no
 * convention; Pix4D's pixels are taken as PO_ORIGIN_CORNER, y down (set the header so).
 * Query with cams = NULL as po_exchange_read; duplicate names are refused.
 * returns PO_OK; PO_EINVAL (ncams NULL, or buf NULL with len > 0); PO_EPARSE; PO_EWORKSPACE
 * (*ncams tells the size). An empty text has no cameras (PO_OK, *ncams = 0).
 */
PO_API po_status po_pix4d_read_pmatrix(const char *buf, size_t len, po_camera *cams,
                                       size_t cap, size_t *ncams, po_parse_error *err);

/**
 * Writes a Pix4D pmatrix.txt of the cameras (P as stored, i.e. relative to the header's
 * offset, which goes to offset.xyz with po_pix4d_write_offset). Loses: sizes, convention,
 * covariance, grids, K/R/X0. Refuses what po_pix4d_read_pmatrix refuses.
 * returns PO_OK, PO_EINVAL (NULL, an invalid name or a name twice), PO_ENONFINITE,
 * PO_EDEGENERATE (a P rank-deficient or with a singular left 3×3), PO_EWORKSPACE.
 */
PO_API po_status po_pix4d_write_pmatrix(size_t n, const po_camera *cams, char *buf,
                                        size_t cap, size_t *needed);

/** Writes offset.xyz ("X Y Z\n"). returns PO_OK, PO_EINVAL, PO_ENONFINITE, PO_EWORKSPACE. */
PO_API po_status po_pix4d_write_offset(const double offset[3], char *buf, size_t cap,
                                       size_t *needed);

/**
 * COLMAP text model, pinhole cameras: cameras.txt ("CAMERA_ID MODEL WIDTH HEIGHT PARAMS",
 * MODEL PINHOLE "fx fy cx cy" or SIMPLE_PINHOLE "f cx cy") and images.txt (per image a line
 * "IMAGE_ID QW QX QY QZ TX TY TZ CAMERA_ID NAME", the quaternion w first, world → camera,
 * then one line of 2D points, which is skipped). P = H · K [R(q) | t], where COLMAP's pixels
 * have the origin at the corner of the top-left pixel, y down, and H (po_convention_matrix)
 * maps them into (origin, yaxis): for PO_ORIGIN_CENTRE the half-pixel shift
 * P_centre = [[1,0,−½],[0,1,−½],[0,0,1]] · P_corner. Lossless for these models; other
 * models (with distortion) are refused with PO_EPARSE, as are names with white space.
 * Query with cams = NULL; returns PO_OK, PO_EINVAL (ncams NULL, a text NULL with a length
 * > 0, a bad convention), PO_EPARSE (err->line is in images.txt
 * unless the message starts with "cameras.txt"), PO_EWORKSPACE.
 */
PO_API po_status po_colmap_read(const char *cameras_txt, size_t cameras_len,
                                const char *images_txt, size_t images_len, int origin,
                                int yaxis, po_camera *cams, size_t cap, size_t *ncams,
                                po_parse_error *err);

/**
 * Writes COLMAP cameras.txt and images.txt (one camera per image, ids 1 … n, an empty 2D
 * points line). Each P (in the convention origin, yaxis) is taken back to COLMAP's corner
 * origin and decomposed into K, R, t (po_decompose_krx); K must have zero skew (|K12| ≤
 * 1e-12·K11; SIMPLE_PINHOLE when fx = fy exactly, PINHOLE otherwise) unless
 * PO_COLMAP_DROP_SKEW is given, which sets it to zero.
 * The scale of P is lost (as in any decomposition); so are the offset (remove it first),
 * covariance and grids. Image sizes must be known (nonzero).
 * returns PO_OK; PO_EINVAL (NULL, bad convention, unknown size, an invalid name or a name
 *         twice); PO_ENONFINITE;
 *         PO_EDEGENERATE (singular left 3×3); PO_EUNSUPPORTED (skew ≠ 0, not dropped);
 *         PO_EWORKSPACE (either buffer too small; both needs are set). Every camera is
 *         checked and both texts are counted before anything is written: on any error
 *         both buffers are untouched.
 */
#define PO_COLMAP_DROP_SKEW 1u
PO_API po_status po_colmap_write(size_t n, const po_camera *cams, int origin, int yaxis,
                                 unsigned flags, char *cameras_buf, size_t cameras_cap,
                                 size_t *cameras_needed, char *images_buf, size_t images_cap,
                                 size_t *images_needed);

#ifdef __cplusplus
}
#endif

#endif /* PORIENT_EXCHANGE_H */
