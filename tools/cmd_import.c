/*
 * The importers of `porient convert`: COLMAP models (text or binary, every camera model
 * porient has a lens for), OpenCV calibration files (YAML/XML) and Bundler files, into the
 * exchange format's cameras: P for the projective part and, for a lens with distortion, the
 * position-dependent corrections dK as a correction grid (DE §3.1.2: "where imaging is
 * projective to sufficient accuracy, exchange P", the rest as dK; docs/exchange-format.md).
 *
 * A grid is bilinear between its nodes and the lens is not, so the conversion has a
 * residual: po_distortion_to_grid measures it (the largest and RMS distance at the cell
 * centres and edge midpoints), and it is printed for every camera and carried in --json.
 * What the exchange format cannot carry (a COLMAP model's points, the missing pose of an
 * OpenCV calibration, a Bundler camera that was not reconstructed) is said on stderr.
 */
#define _POSIX_C_SOURCE 200809L /* stat */
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "cmd.h"
#include "porient.h"
#include "porient_tool.h"

/* the losses said on stderr, kept for --json's "warnings" (without the "porient convert: "
 * prefix); the list lives as long as the process, which converts once */
#define PT_MAX_NOTES 64
static char *notes[PT_MAX_NOTES];
static size_t nnotes;

void pt_note(const char *cmd, const char *fmt, ...)
{
    char buf[1024];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(buf, sizeof buf, fmt, ap);
    va_end(ap);
    fprintf(stderr, "porient %s: %s\n", cmd, buf);
    if (nnotes < PT_MAX_NOTES && (notes[nnotes] = malloc(strlen(buf) + 1)) != NULL)
        strcpy(notes[nnotes++], buf);
}

void pt_json_notes(void)
{
    size_t k;
    printf("\"warnings\": [");
    for (k = 0; k < nnotes; k++) {
        printf("%s", k ? ", " : "");
        pt_json_string(stdout, notes[k]);
        free(notes[k]);
    }
    printf("]");
    nnotes = 0;
}

const char *pt_lens_name(int model)
{
    static const char *const names[] = {"none", "opencv", "opencv_rational",
                                        "colmap_simple_radial", "colmap_radial",
                                        "colmap_opencv", "colmap_full_opencv",
                                        "photogrammetric"};
    return model >= 0 && model <= PO_DIST_PHOTOGRAMMETRIC ? names[model] : "unknown";
}

/* one camera while importing: its exchange camera, lens and native image convention */
typedef struct import_cam {
    po_camera cam;
    po_distortion dist; /* PO_DIST_NONE: pinhole */
    int origin;         /* the frame of P and dist: COLMAP corner, OpenCV centre; y down */
} import_cam;

static int import_error(const char *cmd, const char *file, const po_parse_error *e,
                        po_status st)
{
    if ((st == PO_EPARSE || st == PO_EUNSUPPORTED) && e->message[0]) {
        if (e->line)
            fprintf(stderr, "porient %s: %s:%lu: %s\n", cmd, file, (unsigned long)e->line,
                    e->message);
        else
            fprintf(stderr, "porient %s: %s: %s\n", cmd, file, e->message);
    } else {
        fprintf(stderr, "porient %s: %s: %s\n", cmd, file, po_strerror(st));
    }
    return pt_exit_code(st);
}

/* the default grid: 64 nodes (PO_GRID_MAX) along the longer side, the other in proportion,
 * so that the cells are about square; the residual falls as the square of the spacing */
static void grid_size(const pt_import_opts *o, size_t w, size_t h, size_t *nx, size_t *ny)
{
    if (o->grid_nx) {
        *nx = o->grid_nx, *ny = o->grid_ny;
    } else if (w >= h) {
        *nx = PO_GRID_MAX;
        *ny = (size_t)floor((double)(PO_GRID_MAX - 1) * (double)h / (double)w + 0.5) + 1;
    } else {
        *ny = PO_GRID_MAX;
        *nx = (size_t)floor((double)(PO_GRID_MAX - 1) * (double)w / (double)h + 0.5) + 1;
    }
    if (*nx < 2)
        *nx = 2;
    if (*ny < 2)
        *ny = 2;
}

/*
 * The grid of the convention change A = H2 · H1⁻¹ (affine, unit x scale, y scale ±1): the
 * node positions move with the frame, Δx is unchanged, and a flipped y axis reverses the
 * rows and negates Δy. The corrections themselves are differences of positions, so no
 * value changes: the change is exact.
 */
static void grid_reconvention(po_grid *g, const double A[9])
{
    size_t i, j;
    g->x0 += A[2];
    if (A[4] > 0) {
        g->y0 += A[5];
        return;
    }
    g->y0 = A[5] - (g->y0 + (double)(g->ny - 1) * g->dy);
    for (j = 0; j < g->ny / 2; j++)
        for (i = 0; i < 2 * g->nx; i++) {
            double *a = g->d + 2 * g->nx * j + i, *b = g->d + 2 * g->nx * (g->ny - 1 - j) + i;
            double t = *a;
            *a = *b, *b = t;
        }
    for (j = 0; j < g->nx * g->ny; j++)
        g->d[2 * j + 1] = -g->d[2 * j + 1];
}

/* A = H(o2, y2) · H(o1, down)⁻¹ (po_convention_matrix is affine with a ±1 diagonal) */
static po_status convention_change(const po_camera *c, int o1, int o2, int y2, double A[9])
{
    double H1[9], H2[9];
    po_status st;
    if ((st = po_convention_matrix(o1, PO_YAXIS_DOWN, c->width, c->height, H1)) ||
        (st = po_convention_matrix(o2, y2, c->width, c->height, H2)))
        return st;
    /* H1 = [[1, 0, a], [0, 1, b], [0, 0, 1]] (y down): H1⁻¹ shifts back */
    memcpy(A, H2, sizeof H2);
    A[2] = H2[2] - H2[0] * H1[2];
    A[5] = H2[5] - H2[4] * H1[5];
    return PO_OK;
}

/* the lens as a grid over the whole image in its own frame, with the measured residual */
static int lens_to_grid(const char *cmd, const pt_import_opts *o, import_cam *ic,
                        double *store, pt_lens *lens)
{
    po_grid *g = &ic->cam.grid;
    po_status st;
    /* the image covers [0, w] × [0, h] in the corner frame, half a pixel less in the
     * centre frame: the outer nodes on its border, so no observed point is clamped */
    double edge = ic->origin == PO_ORIGIN_CORNER ? 0.0 : -0.5;
    grid_size(o, ic->cam.width, ic->cam.height, &g->nx, &g->ny);
    g->x0 = edge, g->y0 = edge;
    g->dx = (double)ic->cam.width / (double)(g->nx - 1);
    g->dy = (double)ic->cam.height / (double)(g->ny - 1);
    g->d = store;
    lens->model = ic->dist.model;
    lens->np = (size_t)po_distortion_nparams(ic->dist.model);
    memcpy(lens->p, ic->dist.p, sizeof lens->p);
    st = po_distortion_to_grid(&ic->dist, g, lens->residual);
    if (st == PO_ENOCONVERGE) {
        fprintf(stderr, "porient %s: %s: the %s lens does not invert over the whole image "
                "(it folds back before the corners): no correction grid can hold it\n", cmd,
                ic->cam.name, pt_lens_name(ic->dist.model));
        return EX_DATAERR;
    }
    if (st)
        return pt_library_error(cmd, ic->cam.name, st);
    ic->cam.has_grid = 1;
    fprintf(stderr, "porient %s: %s: %s lens as a %lu x %lu correction grid; residual of the "
            "grid against the lens: max %.3g px, RMS %.3g px\n", cmd, ic->cam.name,
            pt_lens_name(ic->dist.model), (unsigned long)g->nx, (unsigned long)g->ny,
            lens->residual[0], lens->residual[1]);
    return EX_OK;
}

/*
 * The imported cameras into s: one block of cameras and grids, each camera's P and grid
 * moved from its native frame into the requested convention (default: origin centre,
 * y down, the exchange format's default).
 */
static int finish(const char *cmd, const pt_import_opts *o, import_cam *ic, size_t n,
                  pt_camset *s)
{
    size_t k, ngrid = 0, used = 0;
    double *store;
    int rc = EX_OK;
    s->h.origin = o->origin < 0 ? PO_ORIGIN_CENTRE : o->origin;
    s->h.yaxis = o->yaxis < 0 ? PO_YAXIS_DOWN : o->yaxis;
    for (k = 0; k < n; k++)
        if (ic[k].dist.model != PO_DIST_NONE) {
            size_t nx, ny;
            grid_size(o, ic[k].cam.width, ic[k].cam.height, &nx, &ny);
            ngrid += 2 * nx * ny;
        }
    s->cams = malloc(n * sizeof *s->cams + ngrid * sizeof(double) + 1);
    s->lens = calloc(n ? n : 1, sizeof *s->lens);
    if (!s->cams || !s->lens) {
        fprintf(stderr, "porient %s: out of memory\n", cmd);
        return EX_SOFTWARE;
    }
    store = (double *)(void *)(s->cams + n);
    for (k = 0; k < n && rc == EX_OK; k++) {
        import_cam *c = &ic[k];
        double A[9];
        po_status st;
        if (c->dist.model != PO_DIST_NONE) {
            rc = lens_to_grid(cmd, o, c, store + used, &s->lens[k]);
            used += 2 * c->cam.grid.nx * c->cam.grid.ny;
            if (rc)
                break;
        }
        if ((st = convention_change(&c->cam, c->origin, s->h.origin, s->h.yaxis, A)) ||
            (st = pt_reconvention(&c->cam, c->origin, PO_YAXIS_DOWN, s->h.origin,
                                  s->h.yaxis))) {
            rc = pt_library_error(cmd, c->cam.name, st);
            break;
        }
        if (c->cam.has_grid)
            grid_reconvention(&c->cam.grid, A);
        s->cams[k] = c->cam;
        s->n++;
    }
    return rc;
}

/* the exchange name of an image: as stored, refused (not changed) if the format cannot
 * carry it */
static int take_name(const char *cmd, const char *file, const char *name, po_camera *c)
{
    size_t k, n = strlen(name);
    if (n == 0 || n >= sizeof c->name) {
        fprintf(stderr, "porient %s: %s: image name '%.40s' empty or too long for the "
                "exchange format\n", cmd, file, name);
        return EX_DATAERR;
    }
    for (k = 0; k < n; k++)
        if ((unsigned char)name[k] <= 0x20 || name[k] == 0x7f || name[k] == '#') {
            fprintf(stderr, "porient %s: %s: image name '%s' has white space, a control "
                    "character or '#', which the exchange format cannot carry\n", cmd, file,
                    name);
            return EX_DATAERR;
        }
    memcpy(c->name, name, n + 1);
    return EX_OK;
}

/* ---- COLMAP ----------------------------------------------------------------------------- */

static int ends_with(const char *s, const char *suffix)
{
    size_t n = strlen(s), m = strlen(suffix);
    return n >= m && strcmp(s + n - m, suffix) == 0;
}

static int is_dir(const char *path)
{
    struct stat st;
    return stat(path, &st) == 0 && S_ISDIR(st.st_mode);
}

static int file_exists(const char *path)
{
    struct stat st;
    return stat(path, &st) == 0;
}

/* the files of a model: a directory (binary preferred, as COLMAP writes by default), or
 * cameras images [points3D] named on the command line */
static int colmap_paths(const char *cmd, char **files, int nfiles, char paths[3][4096],
                        int *npaths, int *binary)
{
    if (nfiles == 1 && is_dir(files[0])) {
        const char *ext = ".bin";
        snprintf(paths[0], sizeof paths[0], "%s/cameras.bin", files[0]);
        if (!file_exists(paths[0]))
            ext = ".txt";
        snprintf(paths[0], sizeof paths[0], "%s/cameras%s", files[0], ext);
        snprintf(paths[1], sizeof paths[1], "%s/images%s", files[0], ext);
        snprintf(paths[2], sizeof paths[2], "%s/points3D%s", files[0], ext);
        *npaths = file_exists(paths[2]) ? 3 : 2;
        *binary = ext[1] == 'b';
        return EX_OK;
    }
    if (nfiles == 1 && !file_exists(files[0])) {
        fprintf(stderr, "porient %s: %s: cannot open: %s\n", cmd, files[0], strerror(errno));
        return EX_NOINPUT;
    }
    if (nfiles != 2 && nfiles != 3)
        return pt_usage_error(cmd, "colmap input: a model directory, or cameras images "
                              "[points3D] (.txt or .bin)%s", "");
    for (*npaths = 0; *npaths < nfiles; (*npaths)++)
        snprintf(paths[*npaths], sizeof paths[0], "%s", files[*npaths]);
    *binary = ends_with(files[0], ".bin");
    return EX_OK;
}

static int colmap_cameras(const char *cmd, const char *file, const po_colmap_model *m,
                          const pt_import_opts *o, pt_camset *s)
{
    import_cam *ic = calloc(m->nimages ? m->nimages : 1, sizeof *ic);
    size_t k, j;
    int rc = EX_OK;
    if (!ic)
        return EX_SOFTWARE;
    for (k = 0; k < m->nimages && rc == EX_OK; k++) {
        const po_colmap_image *im = &m->images[k];
        const po_colmap_camera *c = NULL;
        double R[9];
        po_status st;
        for (j = 0; j < m->ncameras; j++)
            if (m->cameras[j].camera_id == im->camera_id)
                c = &m->cameras[j];
        if (!c) { /* the readers refuse an image of a missing camera: never here */
            rc = EX_SOFTWARE;
            break;
        }
        po_camera_init(&ic[k].cam);
        if ((rc = take_name(cmd, file, im->name, &ic[k].cam)))
            break;
        ic[k].cam.width = c->width;
        ic[k].cam.height = c->height;
        ic[k].origin = PO_ORIGIN_CORNER;
        ic[k].dist = c->dist;
        if ((st = po_rotation_from_quaternion(im->q, R))) {
            rc = pt_library_error(cmd, im->name, st);
            break;
        }
        /* P = K [R | t] in COLMAP's pixels (corner, y down), of the undistorted points */
        for (j = 0; j < 3; j++) {
            size_t i, l;
            for (l = 0; l < 4; l++) {
                double v = 0.0;
                for (i = 0; i < 3; i++)
                    v += c->K[3 * j + i] * (l < 3 ? R[3 * i + l] : im->t[i]);
                ic[k].cam.P[4 * j + l] = v;
            }
        }
    }
    if (rc == EX_OK)
        rc = finish(cmd, o, ic, m->nimages, s);
    free(ic);
    return rc;
}

int pt_read_colmap_model(const char *cmd, char **files, int nfiles, const pt_import_opts *o,
                         pt_camset *s)
{
    char paths[3][4096];
    pt_input in[3];
    po_colmap_model *m = NULL;
    po_parse_error e;
    po_status st;
    int np = 0, binary = 0, k, rc;
    memset(&e, 0, sizeof e);
    memset(in, 0, sizeof in);
    if ((rc = colmap_paths(cmd, files, nfiles, paths, &np, &binary)))
        return rc;
    for (k = 0; k < np; k++)
        if ((rc = pt_load(cmd, paths[k], &in[k]))) {
            while (k-- > 0)
                free(in[k].buf);
            return rc;
        }
    if (binary)
        st = po_colmap_model_read_bin((const unsigned char *)in[0].buf, in[0].len,
                                      (const unsigned char *)in[1].buf, in[1].len,
                                      np > 2 ? (const unsigned char *)in[2].buf : NULL,
                                      np > 2 ? in[2].len : 0, 0u, &m, &e);
    else
        st = po_colmap_model_read_txt(in[0].buf, in[0].len, in[1].buf, in[1].len,
                                      np > 2 ? in[2].buf : NULL, np > 2 ? in[2].len : 0, 0u,
                                      &m, &e);
    for (k = 0; k < np; k++)
        free(in[k].buf);
    if (st) {
        /* the message names the file (cameras, images, points3D); report it with the first */
        const char *where = paths[0];
        for (k = 0; k < np; k++) {
            const char *base = strrchr(paths[k], '/');
            base = base ? base + 1 : paths[k];
            if (strncmp(e.message, base, strcspn(base, ".")) == 0)
                where = paths[k];
        }
        return import_error(cmd, where, &e, st);
    }
    if (m->npoints2d || m->npoints3d)
        pt_note(cmd, "%s: the model's %lu 3D points and %lu 2D points are not converted (the "
             "exchange format holds cameras only)", paths[1],
                (unsigned long)m->npoints3d, (unsigned long)m->npoints2d);
    rc = colmap_cameras(cmd, paths[1], m, o, s);
    po_colmap_model_free(m);
    return rc;
}

/* ---- OpenCV calibration files ----------------------------------------------------------- */

int pt_read_opencv(const char *cmd, char **files, int nfiles, const pt_import_opts *o,
                   pt_camset *s)
{
    static char dash[] = "-";
    static char *standard_input[] = {dash};
    import_cam *ic;
    int k, rc = EX_OK;
    if (nfiles == 0) {
        files = standard_input;
        nfiles = 1;
    }
    ic = calloc((size_t)nfiles, sizeof *ic);
    if (!ic)
        return EX_SOFTWARE;
    for (k = 0; k < nfiles && rc == EX_OK; k++) {
        po_parse_error e;
        pt_input in;
        double K[9];
        size_t w = 0, h = 0, j;
        po_status st;
        memset(&e, 0, sizeof e);
        if ((rc = pt_load(cmd, files[k], &in)))
            break;
        st = po_opencv_read_calibration(in.buf, in.len, K, &ic[k].dist, &w, &h, &e);
        free(in.buf);
        if (st) {
            rc = import_error(cmd, in.name, &e, st);
            break;
        }
        po_camera_init(&ic[k].cam);
        if (strcmp(files[k], "-") == 0)
            snprintf(ic[k].cam.name, sizeof ic[k].cam.name, "stdin");
        else
            pt_basename_noext(files[k], ic[k].cam.name, sizeof ic[k].cam.name);
        if (o->width && w && (o->width != w || o->height != h)) {
            fprintf(stderr, "porient %s: %s: the file's image size %lu x %lu is not --size "
                    "%lu %lu\n", cmd, in.name, (unsigned long)w, (unsigned long)h,
                    (unsigned long)o->width, (unsigned long)o->height);
            rc = EX_DATAERR;
            break;
        }
        ic[k].cam.width = w ? w : o->width;
        ic[k].cam.height = h ? h : o->height;
        if (!ic[k].cam.width && ic[k].dist.model != PO_DIST_NONE) {
            fprintf(stderr, "porient %s: %s: no image_width/image_height in the file: the "
                    "correction grid needs the image size (--size W H)\n", cmd, in.name);
            rc = EX_DATAERR;
            break;
        }
        for (j = 0; j < (size_t)k; j++)
            if (strcmp(ic[j].cam.name, ic[k].cam.name) == 0) {
                fprintf(stderr, "porient %s: %s: duplicate image name '%s'\n", cmd, in.name,
                        ic[k].cam.name);
                rc = EX_DATAERR;
            }
        if (rc)
            break;
        /* a calibration has no pose: the camera at the origin, looking along +z */
        memset(ic[k].cam.P, 0, sizeof ic[k].cam.P);
        for (j = 0; j < 3; j++)
            memcpy(ic[k].cam.P + 4 * j, K + 3 * j, 3 * sizeof(double));
        ic[k].origin = PO_ORIGIN_CENTRE;
        pt_note(cmd, "%s: a calibration file has no pose: P = K [I | 0]", in.name);
    }
    if (rc == EX_OK)
        rc = finish(cmd, o, ic, (size_t)nfiles, s);
    free(ic);
    return rc;
}

/* ---- Bundler ---------------------------------------------------------------------------- */

/* the image names of a list.txt (the first word of each line, without directory and
 * extension), or camera0000, camera0001, … */
static int bundler_names(const char *cmd, const char *list, size_t n, import_cam *ic)
{
    pt_input in;
    size_t k = 0, i = 0;
    char name[PO_NAME_MAX];
    int rc;
    if (!list) {
        for (k = 0; k < n; k++)
            snprintf(ic[k].cam.name, sizeof ic[k].cam.name, "camera%04lu", (unsigned long)k);
        return EX_OK;
    }
    if ((rc = pt_load(cmd, list, &in)))
        return rc;
    while (i < in.len && k < n) {
        size_t b = i, e;
        char word[4096];
        while (i < in.len && in.buf[i] != '\n')
            i++;
        for (e = b; e < i && in.buf[e] != ' ' && in.buf[e] != '\t' && in.buf[e] != '\r'; e++)
            ;
        i++;
        if (e == b || e - b >= sizeof word)
            continue;
        memcpy(word, in.buf + b, e - b);
        word[e - b] = '\0';
        pt_basename_noext(word, name, sizeof name);
        if ((rc = take_name(cmd, in.name, name, &ic[k].cam))) {
            free(in.buf);
            return rc;
        }
        k++;
    }
    free(in.buf);
    if (k != n) {
        fprintf(stderr, "porient %s: %s: %lu image names for %lu cameras\n", cmd, in.name,
                (unsigned long)k, (unsigned long)n);
        return EX_DATAERR;
    }
    return EX_OK;
}

int pt_read_bundler(const char *cmd, char **files, int nfiles, const pt_import_opts *o,
                    pt_camset *s)
{
    po_bundler_camera *bc = NULL;
    import_cam *ic = NULL;
    po_parse_error e;
    pt_input in;
    size_t n = 0, k, kept = 0;
    po_status st;
    int rc;
    memset(&e, 0, sizeof e);
    if (nfiles > 2)
        return pt_usage_error(cmd, "bundler input: bundle.out [list.txt]%s", "");
    if (!o->width)
        return pt_usage_error(cmd, "bundler input needs the image size (--size W H): a "
                              "bundle file has none%s", "");
    if ((rc = pt_load(cmd, nfiles ? files[0] : NULL, &in)))
        return rc;
    st = po_bundler_read(in.buf, in.len, NULL, 0, &n, &e);
    if (st == PO_OK) {
        bc = calloc(n ? n : 1, sizeof *bc);
        ic = calloc(n ? n : 1, sizeof *ic);
        st = bc && ic ? po_bundler_read(in.buf, in.len, bc, n, &n, &e) : PO_ENOMEM;
    }
    free(in.buf);
    if (st) {
        free(bc), free(ic);
        return import_error(cmd, in.name, &e, st);
    }
    for (k = 0; k < n; k++)
        po_camera_init(&ic[k].cam);
    if ((rc = bundler_names(cmd, nfiles > 1 ? files[1] : NULL, n, ic))) {
        free(bc), free(ic);
        return rc;
    }
    for (k = 0; k < n && rc == EX_OK; k++) {
        const po_bundler_camera *b = &bc[k];
        double w = (double)o->width, h = (double)o->height;
        /* Kb: pixels from the corner, y down, of p = −x_c/z_c scaled by f from the image
         * centre, y up; homogeneous scale −z_c > 0 in front (the camera looks along −z) */
        double Kb[9] = {0};
        size_t i, j, l;
        import_cam c = ic[k];
        if (b->f <= 0.0) {
            pt_note(cmd, "%s: camera %lu (%s) was not reconstructed (f = 0): left out", in.name,
                 (unsigned long)k, c.cam.name);
            continue;
        }
        Kb[0] = b->f, Kb[2] = -w / 2;
        Kb[4] = -b->f, Kb[5] = -h / 2;
        Kb[8] = -1.0;
        for (j = 0; j < 3; j++)
            for (l = 0; l < 4; l++) {
                double v = 0.0;
                for (i = 0; i < 3; i++)
                    v += Kb[3 * j + i] * (l < 3 ? b->R[3 * i + l] : b->t[i]);
                c.cam.P[4 * j + l] = v;
            }
        c.cam.width = o->width;
        c.cam.height = o->height;
        c.origin = PO_ORIGIN_CORNER;
        st = po_bundler_distortion(b, o->width, o->height, PO_ORIGIN_CORNER, &c.dist);
        if (st)
            rc = pt_library_error(cmd, c.cam.name, st);
        else if (c.dist.p[0] == 0.0 && c.dist.p[1] == 0.0)
            c.dist.model = PO_DIST_NONE; /* k1 = k2 = 0: a pinhole, no grid needed */
        ic[kept++] = c;
    }
    if (rc == EX_OK)
        rc = finish(cmd, o, ic, kept, s);
    free(bc);
    free(ic);
    return rc;
}

/* ---- output ----------------------------------------------------------------------------- */

/* what a target format without grids or covariances loses, said once per kind */
void pt_note_dropped(const char *cmd, const pt_camset *s, const char *to)
{
    size_t k, ngrid = 0, ncov = 0;
    for (k = 0; k < s->n; k++) {
        ngrid += s->cams[k].has_grid != 0;
        ncov += s->cams[k].has_cov != 0;
    }
    if (ngrid)
        pt_note(cmd, "%s cannot carry correction grids: the lens distortion of %lu camera(s) is "
             "dropped (P alone is the pinhole part)", to, (unsigned long)ngrid);
    if (ncov)
        pt_note(cmd, "%s cannot carry covariances: those of %lu camera(s) are dropped", to,
             (unsigned long)ncov);
}
