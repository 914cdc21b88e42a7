/*
 * Prints the results of the main estimators on the VGG Model House (views 0, 1, 2), each
 * scaled to unit norm with its largest entry positive, one line per result. Run against
 * the LAPACK and the built-in back end (tools/compare-backends.sh), the lines must agree
 * to 1e-10 (issue 8). Usage: backend_dump DATADIR (tests/data).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <porient.h>

#define MAXP 700

static double X[MAXP][4], c[3][MAXP][2];
static int idx[MAXP][10], npts;

static int read_rows(const char *path, int cols, double *out, int max)
{
    FILE *f = fopen(path, "r");
    int n = 0, k;
    if (!f)
        return -1;
    for (; n < max; n++) {
        for (k = 0; k < cols; k++)
            if (fscanf(f, "%lf", &out[n * cols + k]) != 1)
                break;
        if (k < cols)
            break;
    }
    fclose(f);
    return n;
}

static int load(const char *dir)
{
    char path[1024], tok[32];
    double P3[MAXP * 3], C[MAXP * 2];
    FILE *f;
    int i, v, k;
    snprintf(path, sizeof path, "%s/vgg/model_house/3D/house.p3d", dir);
    npts = read_rows(path, 3, P3, MAXP);
    if (npts <= 0)
        return -1;
    for (i = 0; i < npts; i++) {
        for (k = 0; k < 3; k++)
            X[i][k] = P3[3 * i + k];
        X[i][3] = 1;
    }
    for (v = 0; v < 3; v++) {
        int n;
        snprintf(path, sizeof path, "%s/vgg/model_house/2D/house.%03d.corners", dir, v);
        n = read_rows(path, 2, C, MAXP);
        if (n <= 0)
            return -1;
        memcpy(c[v], C, sizeof(double) * 2 * (size_t)n);
    }
    snprintf(path, sizeof path, "%s/vgg/model_house/2D/house.nview-corners", dir);
    f = fopen(path, "r");
    if (!f)
        return -1;
    for (i = 0; i < npts; i++)
        for (v = 0; v < 10; v++) {
            if (fscanf(f, "%31s", tok) != 1) {
                fclose(f);
                return -1;
            }
            idx[i][v] = tok[0] == '*' ? -1 : atoi(tok);
        }
    fclose(f);
    return 0;
}

static void print(const char *name, po_status st, const double *v, int n)
{
    double nrm = 0, big = 0;
    int k;
    printf("%s %d", name, (int)st);
    if (st == PO_OK) {
        for (k = 0; k < n; k++) {
            nrm += v[k] * v[k];
            if (fabs(v[k]) > fabs(big))
                big = v[k];
        }
        nrm = sqrt(nrm) * (big < 0 ? -1 : 1);
        for (k = 0; k < n; k++)
            printf(" %.17g", v[k] / nrm);
    }
    printf("\n");
}

int main(int argc, char **argv)
{
    static double x[3][MAXP][3], Xs[MAXP][4];
    double P[12], K[9], R[9], X0[3], F[9], E[9], T[27], RT[12];
    int i, v, n = 0;
    if (argc < 2 || load(argv[1]) != 0) {
        fprintf(stderr, "usage: %s DATADIR (with vgg/model_house)\n", argv[0]);
        return 2;
    }
    /* the points seen in views 0, 1 and 2 */
    for (i = 0; i < npts; i++) {
        if (idx[i][0] < 0 || idx[i][1] < 0 || idx[i][2] < 0)
            continue;
        for (v = 0; v < 3; v++) {
            x[v][n][0] = c[v][idx[i][v]][0];
            x[v][n][1] = c[v][idx[i][v]][1];
            x[v][n][2] = 1;
        }
        memcpy(Xs[n], X[i], sizeof X[i]);
        n++;
    }
    printf("points %d\n", n);
    print("dlt", po_dlt((size_t)n, x[0][0], Xs[0], P), P, 12);
    {
        po_status st = po_decompose_krx(P, K, R, X0);
        print("krx.K", st, K, 9);
        print("krx.R", st, R, 9);
        print("krx.X0", st, X0, 3);
    }
    print("fundamental_8pt", po_fundamental_8pt((size_t)n, x[0][0], x[1][0], F), F, 9);
    {
        /* calibrated with the K of view 0 (approximately shared): n = K⁻¹ x */
        static double n1[MAXP][3], n2[MAXP][3];
        double Ki[9], d = K[0] * K[4];
        po_status st;
        Ki[0] = 1 / K[0]; Ki[1] = -K[1] / d; Ki[2] = (K[1] * K[5] - K[2] * K[4]) / d;
        Ki[3] = 0; Ki[4] = 1 / K[4]; Ki[5] = -K[5] / K[4];
        Ki[6] = 0; Ki[7] = 0; Ki[8] = 1;
        for (i = 0; i < n; i++)
            for (v = 0; v < 3; v++) {
                n1[i][v] = Ki[3 * v] * x[0][i][0] + Ki[3 * v + 1] * x[0][i][1] + Ki[3 * v + 2];
                n2[i][v] = Ki[3 * v] * x[1][i][0] + Ki[3 * v + 1] * x[1][i][1] + Ki[3 * v + 2];
            }
        st = po_essential_8pt((size_t)n, n1[0], n2[0], E);
        print("essential_8pt", st, E, 9);
        if (st == PO_OK) {
            st = po_relative_orientation(E, (size_t)n, n1[0], n2[0], R, X0);
            memcpy(RT, R, sizeof R);
            memcpy(RT + 9, X0, sizeof X0);
            print("relative_orientation", st, RT, 12);
        }
    }
    print("trifocal_linear", po_trifocal_linear((size_t)n, x[0][0], x[1][0], x[2][0], 0, NULL,
                                                NULL, NULL, T), T, 27);
    print("trifocal_algebraic", po_trifocal_algebraic((size_t)n, x[0][0], x[1][0], x[2][0], 0,
                                                      NULL, NULL, NULL, T), T, 27);
    return 0;
}
