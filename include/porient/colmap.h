/*
 * porient — COLMAP sparse models, text (cameras.txt, images.txt, points3D.txt) and binary
 * (cameras.bin, images.bin, points3D.bin), with every camera model that porient's lens
 * models (distortion.h) cover. docs/camera-files.md lists what is kept and what is lost.
 *
 * COLMAP's conventions, kept as they are (no conversion happens here): pixels with the
 * origin at the corner of the top-left pixel (its centre is (0.5, 0.5)), y down; the pose
 * world → camera, x_cam = R(q) X + t, q = (w, x, y, z) w first; +z forward. For a camera
 * with a distortion model, P = K [R | t] holds for the *undistorted* pixels: undistort the
 * observations with the camera's `dist` first. Multi-camera rigs (rigs.bin/frames.bin of
 * COLMAP ≥ 3.12, pycolmap 4) are not read: each image keeps its own pose as images.bin
 * has it, which is all a single-camera model needs.
 *
 * The readers parse from memory, strictly: a truncated binary, a count that the data do
 * not hold, bytes after the last record, an unknown model id, NaN/Inf, a name without its
 * NUL or of PO_NAME_MAX bytes or more, a duplicate id, an image whose camera is missing, a
 * 2D point's or track's reference out of range: PO_EPARSE with err (err->line: the line of
 * a text file, 0 for a binary one; the message names the file and, for a binary one, the
 * byte offset). They allocate (PO_ENOMEM; PO_EUNSUPPORTED in builds without malloc).
 */
#ifndef PORIENT_COLMAP_H
#define PORIENT_COLMAP_H

#include <stddef.h>

#include "common.h"
#include "distortion.h"
#include "exchange.h"

#ifdef __cplusplus
extern "C" {
#endif

#define PO_COLMAP_MAXPARAMS 16        /* most parameters of a COLMAP camera model */
#define PO_COLMAP_NO_POINT ((size_t)-1) /* a 2D point without a 3D point (COLMAP's −1) */

/* flags of the readers */
#define PO_COLMAP_KEEP_UNSUPPORTED 1u /* keep cameras of models porient cannot model (the
                                         fisheye models, FOV, THIN_PRISM_FISHEYE) with
                                         dist_ok = 0 instead of refusing the file */

/** A camera of cameras.txt / cameras.bin. */
typedef struct po_colmap_camera {
    size_t camera_id;
    int model_id;                         /* COLMAP's id: 0 SIMPLE_PINHOLE, 1 PINHOLE,
                                             2 SIMPLE_RADIAL, 3 RADIAL, 4 OPENCV,
                                             5 OPENCV_FISHEYE, 6 FULL_OPENCV, 7 FOV,
                                             8 SIMPLE_RADIAL_FISHEYE, 9 RADIAL_FISHEYE,
                                             10 THIN_PRISM_FISHEYE */
    size_t width, height;
    size_t nparams;
    double params[PO_COLMAP_MAXPARAMS];   /* as in the file (the model's order) */
    double K[9];                          /* from the focal lengths and principal point,
                                             COLMAP's pixel frame (corner origin) */
    int dist_ok;                          /* 1: dist is the camera's model exactly;
                                             0: an unsupported model (params only) */
    po_distortion dist;                   /* PO_DIST_NONE for the pinhole models; the
                                             PO_DIST_COLMAP_* model otherwise, fx fy cx cy
                                             as in K (COLMAP's frame) */
} po_colmap_camera;

/** An image of images.txt / images.bin; its 2D points are points2d[first_point2d …
 *  first_point2d + npoints2d) of the model. */
typedef struct po_colmap_image {
    size_t image_id, camera_id;
    double q[4];                          /* w x y z, world → camera, as stored */
    double t[3];
    char name[PO_NAME_MAX];               /* as stored (may contain blanks in a binary) */
    size_t first_point2d, npoints2d;
} po_colmap_image;

/** A 2D point: its position (COLMAP's pixels) and the id of its 3D point or
 *  PO_COLMAP_NO_POINT. */
typedef struct po_colmap_point2d {
    double xy[2];
    size_t point3d_id;
} po_colmap_point2d;

/** A 3D point; its track is tracks[first_track … first_track + track_length). */
typedef struct po_colmap_point3d {
    size_t point3d_id;
    double X[3];
    unsigned char rgb[3];
    double error;
    size_t first_track, track_length;
} po_colmap_point3d;

/** One observation of a 3D point: the image and the index of the 2D point in it. */
typedef struct po_colmap_track {
    size_t image_id, point2d_idx;
} po_colmap_track;

/** A model as read, in file order; free it with po_colmap_model_free. */
typedef struct po_colmap_model {
    size_t ncameras, nimages, npoints2d, npoints3d, ntracks;
    po_colmap_camera *cameras;
    po_colmap_image *images;
    po_colmap_point2d *points2d;
    po_colmap_point3d *points3d;
    po_colmap_track *tracks;
} po_colmap_model;

/**
 * Reads a binary model (little endian, as COLMAP writes on every platform).
 * cameras, images  the bytes of cameras.bin and images.bin (required)
 * points3d         the bytes of points3D.bin, or NULL with length 0 (no 3D points)
 * flags            0 or PO_COLMAP_KEEP_UNSUPPORTED
 * model            out: the model (*model untouched on error)
 * returns PO_OK; PO_EINVAL (model NULL, a buffer NULL with a length > 0, unknown flags);
 *         PO_EPARSE (see the file's comment); PO_EUNSUPPORTED (a camera model porient has
 *         no lens model for, without PO_COLMAP_KEEP_UNSUPPORTED, err naming it; an id
 *         larger than size_t holds; no malloc); PO_ENOMEM. Allocates.
 */
PO_API po_status po_colmap_model_read_bin(const unsigned char *cameras, size_t cameras_len,
                                          const unsigned char *images, size_t images_len,
                                          const unsigned char *points3d, size_t points3d_len,
                                          unsigned flags, po_colmap_model **model,
                                          po_parse_error *err);

/**
 * Reads a text model: cameras.txt ("CAMERA_ID MODEL WIDTH HEIGHT PARAMS…", MODEL by name),
 * images.txt (per image "IMAGE_ID QW QX QY QZ TX TY TZ CAMERA_ID NAME" and a line of
 * "X Y POINT3D_ID" triples, −1 for none; the line may be empty), points3D.txt
 * ("POINT3D_ID X Y Z R G B ERROR" and pairs "IMAGE_ID POINT2D_IDX"). '#' lines and blank
 * lines (except the 2D points line) are skipped; lines have no length limit here (a 2D
 * points line is long), numbers are read by porient's strict scanner. Arguments and
 * returns as po_colmap_model_read_bin (err->line the line in the named file).
 */
PO_API po_status po_colmap_model_read_txt(const char *cameras, size_t cameras_len,
                                          const char *images, size_t images_len,
                                          const char *points3d, size_t points3d_len,
                                          unsigned flags, po_colmap_model **model,
                                          po_parse_error *err);

/** Frees a model of the readers (NULL is fine). */
PO_API void po_colmap_model_free(po_colmap_model *model);

#ifdef __cplusplus
}
#endif

#endif /* PORIENT_COLMAP_H */
