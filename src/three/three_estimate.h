/*
 * The internal interface of the trifocal estimates (three_images.c: the linear estimate;
 * algebraic.c; euclidean.c): their input, their one scratch and the linear estimate's
 * conditioned solve that the other two start from. Private: not installed.
 */
#ifndef PORIENT_THREE_ESTIMATE_H
#define PORIENT_THREE_ESTIMATE_H

#include <stddef.h>

#include "conditioning.h"
#include "la/lm.h"
#include "linalg.h"
#include "three_internal.h"

typedef struct tri_input {
    size_t np, nl;
    const double *x[3], *l[3];
    poi_cond2 c[3];
} tri_input;

/* the Euclidean state: cameras K1[I|0], K2 R2 [I | −X02], K3 R3 [I | −X03], ‖X02‖ = 1 */
typedef struct euclid {
    double R2[9], X02[3], R3[9], X03[3];
} euclid;

/*
 * The big scratch of the estimators, one per public call, passed down (embedded stack bounds:
 * no 27×27 matrix copied down the calls). R is the factor of the normal matrix (the
 * linear estimate's result, kept for the algebraic and Euclidean ones; before that it
 * holds the compact sums S, S3). It is upper triangular, and packed (pack_upper) for
 * those two: the rest of R (R + NPACK) is then free for the algebraic minimisation's
 * Jacobian and its poi_lm work, and then for the Euclidean one's and the algebraic tensor.
 * The union is used by one stage at a time:
 * the linear estimate's normal matrix N (in qr.R) or, for an ill-conditioned system, its
 * streaming QR factor; then the algebraic minimisation's R U' and its SVD; then the
 * Euclidean one's normal equations.
 */
typedef struct tri_work {
    double R[N27 * N27 + 1]; /* + 1: the union starts 16-byte aligned (vector loads) */
    union {
        poi_qr qr;
        struct {
            double RU[N27 * 15], Vt[15 * 15];
        } alg;
        struct {
            double work[POI_LM_WORK(11)], r[27], rn[27], rj[27], Ta[27], K[27];
            double pj[11], B[6];
            euclid e, en;
        } lm;
    } u;
} tri_work;

#define NPACK (N27 * (N27 + 1) / 2) /* entries of a packed upper triangular 27×27 matrix */

/* the Euclidean estimate's Jacobian and tensor fit behind the packed R (a compile-time check) */
typedef char poi_tri_tail_fits[NPACK + N27 * 11 + N27 <= N27 * N27 ? 1 : -1];

/* where row k of a packed upper triangular matrix starts (its entries from the diagonal) */
static inline int packed_row(int k)
{
    return k * N27 - k * (k - 1) / 2;
}

/* the upper triangle of the row-major 27×27 R packed row by row into R[0..NPACK) (in
 * place: no entry is overwritten before it is read) */
static inline void pack_upper(double *R)
{
    int k, j, o = 0;
    for (k = 0; k < N27; k++)
        for (j = k; j < N27; j++)
            R[o++] = R[k * N27 + j];
}

/* r = R t for the packed upper triangular R (the zeros below the diagonal skipped) */
static inline void packed_mul(const double *Rp, const double t[27], double r[27])
{
    int i, j;
    for (i = 0; i < N27; i++) {
        const double *row = Rp + packed_row(i) - i; /* row[j], j ≥ i */
        double v = 0.0;
        for (j = i; j < N27; j++)
            v += row[j] * t[j];
        r[i] = v;
    }
}

/* three_images.c: the arguments of the estimates checked (PO_EINVAL, PO_ETOOFEW,
 * PO_ENONFINITE); the input set; the linear estimate in the conditioned coordinates
 * (want_R: its factor kept, packed, in w->R for the algebraic and Euclidean ones) */
po_status poi_trifocal_check_input(size_t npts, const double *x1, const double *x2, const double *x3,
                             size_t nlines, const double *l1, const double *l2,
                             const double *l3, const double *T);
void poi_trifocal_set_input(tri_input *in, size_t npts, const double *x1, const double *x2,
                      const double *x3, size_t nlines, const double *l1, const double *l2,
                      const double *l3);
po_status poi_trifocal_linear_conditioned(tri_input *in, int want_R, tri_work *w, double Tc[27]);
/* three_images.c: the linear estimate with the variance components of points and lines
 * (mem: 4 27×27 matrices; factors σ̂p², σ̂l² in px²; *iters the reweighting steps) */
po_status poi_trifocal_linear_vce_conditioned(tri_input *in, tri_work *w, double *mem,
                                              double Tc[27], double factors[2], int *iters);

/* algebraic.c: the normal equations of the LM steps; the algebraic minimisation in the
 * conditioned coordinates from the linear Tc (the Euclidean estimate's start) */
void poi_trifocal_normal_equations(const double *J, const double r[27], int np, double *N,
                             double *g);
po_status poi_trifocal_algebraic_conditioned(tri_work *w, const double Tc[27], double t[27]);

#endif /* PORIENT_THREE_ESTIMATE_H */
