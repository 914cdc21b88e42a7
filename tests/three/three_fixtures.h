/* Scenes, correspondences and the VGG loader shared by the tests of part three. */
#ifndef TEST_FIXTURES_THREE_FIXTURES_H
#define TEST_FIXTURES_THREE_FIXTURES_H

#include <stdlib.h>
#include <string.h>

#include "porient.h"
#include "testutil.h"

typedef struct scene {
    double P[3][12];  /* cameras, P1 general (not [I|0]) */
    double C[3][4];   /* their centres, homogeneous */
    double K[3][9], R[3][9]; /* P_k = K_k R_k [I | −X0_k] */
} scene;

/* three cameras looking at the box around (0, 0, 10); collinear: centres on one line
 * (a strip, spacing varied), else in general position */
void make_scene(tu_rng *r, int collinear, scene *s);

void random_points(tu_rng *r, size_t n, double *X);

void project(const double P[12], const double X[4], double x[3]);

double dot4(const double a[4], const double b[4]);

void cross(const double a[3], const double b[3], double c[3]);

void true_tensor(const scene *s, double T[27]);

#define MAXC 512

typedef struct corr {
    size_t np, nl;
    double x[3][3 * MAXC], l[3][3 * MAXC];
} corr;

/* np point and nl line triplets of the scene (lines through points of their own), pixel
 * noise sigma on the points and on the lines' end points */
void make_corr(tu_rng *r, const scene *s, size_t np, size_t nl, double sigma, corr *c);

po_status estimate(const corr *c, int algebraic, double T[27]);

/* median point transfer error (pixels) of T on the point triplets of c */
double transfer_error(const double T[27], const corr *c);

typedef struct vgg {
    double P[3][12];
    corr c;           /* all point and line triplets seen in the three views */
    double seg[3][4 * MAXC]; /* the line segments' end points */
} vgg;

/* ten distinct point triplets of c drawn with r (the held-out choice of the VGG tests):
 * their indices in pick, their points in x[k], 3 × 10 each */
void pick_ten(tu_rng *r, const corr *c, size_t pick[10], double x[3][3 * 10]);

/* count the text lines of a file */
long count_lines(const char *path);

/* the nview index table (rows × nviews; '*' and -1 mean "not seen"); malloc'ed */
int *read_nview(const char *path, int nviews, long *rows);

void load_vgg(const char *set, const char *prefix, int nviews, vgg *g);

/* median line transfer error (pixels): mean distance of the two end points of the segment
 * in image 1 from the line transferred from images 2 and 3 */
double line_transfer_error(const double T[27], const vgg *g);

/* P1 = [I | 0] */
extern const double I34[12];

#endif
