/* Scenes, correspondences and the VGG loader shared by the tests of part three. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "porient.h"
#include "testutil.h"
#include "three_fixtures.h"

const double I34[12] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0};

/* three cameras looking at the box around (0, 0, 10); collinear: centres on one line
 * (a strip, spacing varied), else in general position */
void make_scene(tu_rng *r, int collinear, scene *s)
{
    const double target[3] = {0.0, 0.0, 10.0};
    double dir[3] = {1.0, 0.15, 0.3};
    int k, i;
    for (k = 0; k < 3; k++) {
        double K[9], R[9], X0[3], tg[3];
        for (i = 0; i < 3; i++) {
            if (collinear)
                X0[i] = (k == 0 ? -1.0 : k == 1 ? 0.3 : 1.5) * dir[i];
            else
                X0[i] = tu_uniform(r, -2.0, 2.0);
            tg[i] = target[i] + tu_uniform(r, -0.5, 0.5);
        }
        tu_random_K(r, K);
        tu_look_at(X0, tg, tu_uniform(r, -0.3, 0.3), R);
        tu_compose(K, R, X0, s->P[k]);
        memcpy(s->K[k], K, sizeof K);
        memcpy(s->R[k], R, sizeof R);
        for (i = 0; i < 3; i++)
            s->C[k][i] = X0[i];
        s->C[k][3] = 1.0;
    }
}

void random_points(tu_rng *r, size_t n, double *X)
{
    const double c[3] = {0.0, 0.0, 10.0}, h[3] = {3.0, 3.0, 2.0};
    tu_random_points(r, n, c, h, X);
}

void project(const double P[12], const double X[4], double x[3])
{
    int i;
    double w;
    for (i = 0; i < 3; i++)
        x[i] = P[4 * i] * X[0] + P[4 * i + 1] * X[1] + P[4 * i + 2] * X[2] + P[4 * i + 3] * X[3];
    w = x[2];
    for (i = 0; i < 3; i++)
        x[i] /= w;
}

double dot4(const double a[4], const double b[4])
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3];
}

void cross(const double a[3], const double b[3], double c[3])
{
    c[0] = a[1] * b[2] - a[2] * b[1];
    c[1] = a[2] * b[0] - a[0] * b[2];
    c[2] = a[0] * b[1] - a[1] * b[0];
}

void true_tensor(const scene *s, double T[27])
{
    assert_int_equal(po_trifocal_from_projections(s->P[0], s->P[1], s->P[2], T), PO_OK);
}

/* np point and nl line triplets of the scene (lines through points of their own), pixel
 * noise sigma on the points and on the lines' end points */
void make_corr(tu_rng *r, const scene *s, size_t np, size_t nl, double sigma, corr *c)
{
    double X[4 * MAXC], Y[4 * MAXC], Z[4 * MAXC];
    size_t n;
    int k;
    c->np = np;
    c->nl = nl;
    random_points(r, np, X);
    random_points(r, nl, Y);
    random_points(r, nl, Z);
    for (k = 0; k < 3; k++) {
        for (n = 0; n < np; n++) {
            project(s->P[k], X + 4 * n, c->x[k] + 3 * n);
            c->x[k][3 * n] += sigma * tu_gauss(r);
            c->x[k][3 * n + 1] += sigma * tu_gauss(r);
        }
        for (n = 0; n < nl; n++) {
            double a[3], b[3];
            project(s->P[k], Y + 4 * n, a);
            project(s->P[k], Z + 4 * n, b);
            a[0] += sigma * tu_gauss(r); a[1] += sigma * tu_gauss(r);
            b[0] += sigma * tu_gauss(r); b[1] += sigma * tu_gauss(r);
            cross(a, b, c->l[k] + 3 * n); /* ‖(l1, l2)‖ = the segment's length */
        }
    }
}

po_status estimate(const corr *c, int algebraic, double T[27])
{
    const double *x[3], *l[3];
    int k;
    for (k = 0; k < 3; k++) {
        x[k] = c->np ? c->x[k] : NULL;
        l[k] = c->nl ? c->l[k] : NULL;
    }
    return (algebraic ? po_trifocal_algebraic : po_trifocal_linear)(
        c->np, x[0], x[1], x[2], c->nl, l[0], l[1], l[2], T);
}

/* median point transfer error (pixels) of T on the point triplets of c */
double transfer_error(const double T[27], const corr *c)
{
    double e[MAXC];
    size_t n, m = 0;
    for (n = 0; n < c->np; n++) {
        double y[3];
        if (po_trifocal_transfer(T, c->x[0] + 3 * n, c->x[1] + 3 * n, y) != PO_OK)
            continue;
        e[m++] = hypot(y[0] - c->x[2][3 * n], y[1] - c->x[2][3 * n + 1]);
    }
    assert_true(m > c->np / 2);
    return tu_median(e, m);
}

/* count the text lines of a file */
long count_lines(const char *path)
{
    FILE *f = fopen(path, "r");
    long n = 0;
    int ch, last = '\n';
    if (!f)
        return -1;
    while ((ch = fgetc(f)) != EOF) {
        if (ch == '\n')
            n++;
        last = ch;
    }
    if (last != '\n')
        n++;
    fclose(f);
    return n;
}

/* the nview index table (rows × nviews; '*' and -1 mean "not seen"); malloc'ed */
int *read_nview(const char *path, int nviews, long *rows)
{
    FILE *f = fopen(path, "r");
    long cap = 1024, n = 0;
    int *v = malloc((size_t)cap * sizeof *v);
    char tok[64];
    assert_non_null(f);
    assert_non_null(v);
    while (fscanf(f, "%63s", tok) == 1) {
        if (n == cap) {
            cap *= 2;
            v = realloc(v, (size_t)cap * sizeof *v);
            assert_non_null(v);
        }
        v[n++] = (tok[0] == '*') ? -1 : atoi(tok);
    }
    fclose(f);
    assert_int_equal(n % nviews, 0);
    *rows = n / nviews;
    return v;
}

void load_vgg(const char *set, const char *prefix, int nviews, vgg *g)
{
    char rel[256];
    double *pts[3], *segs[3];
    long npts[3], ncols[3], nr, nrl, i;
    int *idx, *idxl, k;
    for (k = 0; k < 3; k++) {
        double *P;
        long m, nl;
        snprintf(rel, sizeof rel, "vgg/%s/3D/%s.%03d.P", set, prefix, k);
        assert_int_equal(tu_read_doubles(tu_data_path(rel), &P), 12);
        memcpy(g->P[k], P, sizeof g->P[k]);
        free(P);
        snprintf(rel, sizeof rel, "vgg/%s/2D/%s.%03d.corners", set, prefix, k);
        npts[k] = tu_read_doubles(tu_data_path(rel), &pts[k]) / 2;
        assert_true(npts[k] > 0);
        snprintf(rel, sizeof rel, "vgg/%s/2D/%s.%03d.lines", set, prefix, k);
        m = tu_read_doubles(tu_data_path(rel), &segs[k]);
        nl = count_lines(tu_data_path(rel));
        assert_true(m > 0 && nl > 0 && m % nl == 0);
        ncols[k] = m / nl; /* 4, or 6 for the model house (two columns to ignore) */
    }
    snprintf(rel, sizeof rel, "vgg/%s/2D/%s.nview-corners", set, prefix);
    idx = read_nview(tu_data_path(rel), nviews, &nr);
    snprintf(rel, sizeof rel, "vgg/%s/2D/%s.nview-lines", set, prefix);
    idxl = read_nview(tu_data_path(rel), nviews, &nrl);
    g->c.np = g->c.nl = 0;
    for (i = 0; i < nr && g->c.np < MAXC; i++) {
        const int *row = idx + i * nviews;
        if (row[0] < 0 || row[1] < 0 || row[2] < 0)
            continue;
        for (k = 0; k < 3; k++) {
            double *x = g->c.x[k] + 3 * g->c.np;
            assert_true(row[k] < npts[k]);
            x[0] = pts[k][2 * row[k]];
            x[1] = pts[k][2 * row[k] + 1];
            x[2] = 1.0;
        }
        g->c.np++;
    }
    for (i = 0; i < nrl && g->c.nl < MAXC; i++) {
        const int *row = idxl + i * nviews;
        if (row[0] < 0 || row[1] < 0 || row[2] < 0)
            continue;
        for (k = 0; k < 3; k++) {
            const double *sg = segs[k] + ncols[k] * row[k];
            double a[3] = {sg[0], sg[1], 1.0}, b[3] = {sg[2], sg[3], 1.0};
            memcpy(g->seg[k] + 4 * g->c.nl, sg, 4 * sizeof(double));
            cross(a, b, g->c.l[k] + 3 * g->c.nl);
        }
        g->c.nl++;
    }
    for (k = 0; k < 3; k++) {
        free(pts[k]);
        free(segs[k]);
    }
    free(idx);
    free(idxl);
}

/* median line transfer error (pixels): mean distance of the two end points of the segment
 * in image 1 from the line transferred from images 2 and 3 */
double line_transfer_error(const double T[27], const vgg *g)
{
    double e[MAXC];
    size_t n, m = 0;
    for (n = 0; n < g->c.nl; n++) {
        double l1[3], d0, d1, h;
        const double *sg = g->seg[0] + 4 * n;
        if (po_trifocal_transfer_line(T, g->c.l[1] + 3 * n, g->c.l[2] + 3 * n, l1) != PO_OK)
            continue;
        h = hypot(l1[0], l1[1]);
        d0 = fabs(l1[0] * sg[0] + l1[1] * sg[1] + l1[2]) / h;
        d1 = fabs(l1[0] * sg[2] + l1[1] * sg[3] + l1[2]) / h;
        e[m++] = 0.5 * (d0 + d1);
    }
    assert_true(m > g->c.nl / 2);
    return tu_median(e, m);
}

void pick_ten(tu_rng *r, const corr *c, size_t pick[10], double x[3][3 * 10])
{
    size_t i, j;
    int k;
    for (i = 0; i < 10; i++) {
        int fresh;
        do {
            pick[i] = (size_t)tu_uniform(r, 0.0, (double)c->np);
            for (fresh = 1, j = 0; j < i; j++)
                fresh &= pick[j] != pick[i];
        } while (!fresh || pick[i] >= c->np);
        for (k = 0; k < 3; k++)
            memcpy(x[k] + 3 * i, c->x[k] + 3 * pick[i], 3 * sizeof(double));
    }
}
