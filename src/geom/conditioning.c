/*
 * Hartley conditioning (conditioning.h): the two-pass conditionings of points, line feet
 * and segment end points, the end of the streaming one, and the unconditioning of P, F
 * and T.
 */
#include "conditioning.h"

#include "internal.h"

/* where the Euclidean points of a conditioning come from */
enum { SRC_HOMOG, SRC_EUCLID, SRC_FOOT };

typedef struct source {
    int kind;
    size_t n, stride;     /* SRC_EUCLID: point j at p + stride·j */
    const double *p;
    const size_t *idx;    /* SRC_EUCLID: j = idx[i], or i when NULL */
} source;

/* point i of the source (dimension e): 1, or 0 when it has no Euclidean point (at infinity,
 * or, for SRC_EUCLID, not finite) */
static int source_point(const source *s, int e, size_t i, double u[3])
{
    int k;
    if (s->kind == SRC_HOMOG) {
        const double *p = s->p + (size_t)(e + 1) * i;
        if (poi_cond_at_infinity(p, e + 1))
            return 0;
        for (k = 0; k < e; k++)
            u[k] = p[k] / p[e];
        return 1;
    }
    if (s->kind == SRC_FOOT)
        return poi_line_foot2(s->p + 3 * i, u);
    {
        const double *p = s->p + s->stride * (s->idx ? s->idx[i] : i);
        for (k = 0; k < e; k++)
            u[k] = p[k];
        return poi_finite(u, (size_t)e);
    }
}

po_status poi_cond_scale(int e, int flags, size_t n, double sum, const double *c, double *s)
{
    double big = 0.0, nn = (double)n, spread;
    int k;
    for (k = 0; k < e; k++)
        if (fabs(c[k]) > big)
            big = fabs(c[k]);
    spread = flags & POI_COND_MEAN ? sum / nn : sqrt(sum / nn);
    if (!(spread > POI_COND_TOL * big) || !(sum > 0.0) || !isfinite(sum))
        return PO_EDEGENERATE;
    *s = flags & POI_COND_MEAN ? sqrt((double)e) * nn / sum : sqrt((double)e * nn / sum);
    return PO_OK;
}

/*
 * The two passes over the sources: the centroid c of their points, then the spread about
 * it. PO_EDEGENERATE for a point left out without POI_COND_SKIP_INF, PO_ETOOFEW for none.
 */
static po_status two_pass(const source *src, int ns, int e, int flags, double c[3], double *s)
{
    double u[3], sum = 0.0;
    size_t i, nf = 0;
    int j, k;
    for (k = 0; k < e; k++)
        c[k] = 0.0;
    for (j = 0; j < ns; j++)
        for (i = 0; i < src[j].n; i++) {
            if (!source_point(src + j, e, i, u)) {
                if (flags & POI_COND_SKIP_INF)
                    continue; /* at infinity: no place in a centroid */
                return PO_EDEGENERATE;
            }
            for (k = 0; k < e; k++)
                c[k] += u[k];
            nf++;
        }
    if (nf == 0)
        return PO_ETOOFEW;
    for (k = 0; k < e; k++)
        c[k] /= (double)nf;
    for (j = 0; j < ns; j++)
        for (i = 0; i < src[j].n; i++) {
            double d2 = 0.0;
            if (!source_point(src + j, e, i, u))
                continue;
            for (k = 0; k < e; k++)
                d2 += (u[k] - c[k]) * (u[k] - c[k]);
            sum += flags & POI_COND_MEAN ? sqrt(d2) : d2;
        }
    return poi_cond_scale(e, flags, nf, sum, c, s);
}

/* the Euclidean point u of point j (homogeneous: dimension e + 1, else e); with check, 0
 * when it has none (at infinity; Euclidean: not finite) */
static inline int point_at(const double *x, size_t stride, size_t j, int e, int homog,
                           int check, double u[3])
{
    const double *p = x + stride * j;
    int k;
    if (homog) {
        if (check && poi_cond_at_infinity(p, e + 1))
            return 0;
        for (k = 0; k < e; k++)
            u[k] = p[k] / p[e];
        return 1;
    }
    for (k = 0; k < e; k++)
        u[k] = p[k];
    return !check || (e == 2 ? isfinite(u[0]) && isfinite(u[1]) : poi_finite(u, (size_t)e));
}

/*
 * two_pass for one array of points (point j at x + stride·j, j = idx[i] or i), the common
 * case, without the per-point dispatch over sources; inline, so that each caller gets its
 * own copy for its constant e and kind, the loops over k unrolled (po_conditioning2/3, the
 * estimators' image points, the robust models' subsets).
 */
static inline po_status points_two_pass(size_t n, const double *x, size_t stride,
                                        const size_t *idx, int e, int homog, int flags,
                                        double c[3], double *s)
{
    double u[3], sum = 0.0;
    size_t i, nf = 0;
    int k;
    for (k = 0; k < e; k++)
        c[k] = 0.0;
    for (i = 0; i < n; i++) {
        if (!point_at(x, stride, idx ? idx[i] : i, e, homog, 1, u)) {
            if (flags & POI_COND_SKIP_INF)
                continue; /* at infinity: no place in a centroid */
            return PO_EDEGENERATE;
        }
        for (k = 0; k < e; k++)
            c[k] += u[k];
        nf++;
    }
    if (nf == 0)
        return PO_ETOOFEW;
    for (k = 0; k < e; k++)
        c[k] /= (double)nf;
    for (i = 0; i < n; i++) {
        double d2 = 0.0;
        /* (without POI_COND_SKIP_INF pass 1 has seen every point finite) */
        if (!point_at(x, stride, idx ? idx[i] : i, e, homog, flags & POI_COND_SKIP_INF, u))
            continue;
        for (k = 0; k < e; k++)
            d2 += (u[k] - c[k]) * (u[k] - c[k]);
        sum += flags & POI_COND_MEAN ? sqrt(d2) : d2;
    }
    return poi_cond_scale(e, flags, nf, sum, c, s);
}

static po_status cond2_from(const source *src, int ns, int flags, poi_cond2 *c)
{
    double m[3], s;
    po_status st = two_pass(src, ns, 2, flags, m, &s);
    if (st != PO_OK)
        return st;
    c->s = s;
    c->c[0] = m[0];
    c->c[1] = m[1];
    return PO_OK;
}

po_status poi_cond2_points(size_t n, const double *x, int flags, poi_cond2 *c)
{
    double m[3], s;
    po_status st;
    if ((st = points_two_pass(n, x, 3, NULL, 2, 1, flags, m, &s)) != PO_OK)
        return st;
    c->s = s;
    c->c[0] = m[0];
    c->c[1] = m[1];
    return PO_OK;
}

po_status poi_cond3_points(size_t n, const double *X, const size_t *idx, int flags,
                           poi_cond3 *c)
{
    double m[3], s;
    po_status st;
    int k;
    if ((st = points_two_pass(n, X, 4, idx, 3, 1, flags, m, &s)) != PO_OK)
        return st;
    c->s = s;
    for (k = 0; k < 3; k++)
        c->c[k] = m[k];
    return PO_OK;
}

po_status poi_cond2_euclid(size_t n, const double *u, size_t stride, const size_t *idx,
                           int flags, poi_cond2 *c)
{
    double m[3], s;
    po_status st;
    if ((st = points_two_pass(n, u, stride, idx, 2, 0, flags, m, &s)) != PO_OK)
        return st;
    c->s = s;
    c->c[0] = m[0];
    c->c[1] = m[1];
    return PO_OK;
}

po_status poi_cond2_lines(size_t n, const double *l, poi_cond2 *c)
{
    source src = {SRC_FOOT, 0, 0, NULL, NULL};
    double e[2];
    size_t i, m = 0;
    for (i = 0; i < n && m < 2; i++)
        m += (size_t)poi_line_foot2(l + 3 * i, e);
    if (m < 2)
        return PO_ETOOFEW;
    src.n = n;
    src.p = l;
    return cond2_from(&src, 1, POI_COND_SKIP_INF, c);
}

po_status poi_cond2_segments(size_t np, const double *x, size_t m, const double *seg,
                             poi_cond2 *c)
{
    source src[2] = {{SRC_HOMOG, 0, 0, NULL, NULL}, {SRC_EUCLID, 0, 2, NULL, NULL}};
    src[0].n = np;
    src[0].p = x;
    src[1].n = 2 * m;
    src[1].p = seg;
    return cond2_from(src, 2, 0, c);
}

/* the streaming sums: centroid o + m/n, variance Σ|d|² − n|m/n|² */
static po_status acc_finish(const poi_cond_acc *a, int e, double c[3], double *s)
{
    double var = a->ss, nn = (double)a->n;
    int k;
    if (a->n == 0)
        return PO_EDEGENERATE;
    for (k = 0; k < e; k++) {
        double m = a->m[k] / nn;
        c[k] = a->o[k] + m;
        var -= nn * m * m;
    }
    if (!(var > 1e-24 * a->ss) || !(var > 0.0))
        return PO_EDEGENERATE;
    *s = sqrt((double)e * nn / var);
    return PO_OK;
}

po_status poi_cond_acc_finish2(const poi_cond_acc *a, poi_cond2 *c)
{
    double m[3], s;
    po_status st = acc_finish(a, 2, m, &s);
    if (st != PO_OK)
        return st;
    c->s = s;
    c->c[0] = m[0];
    c->c[1] = m[1];
    return PO_OK;
}

po_status poi_cond_acc_finish3(const poi_cond_acc *a, poi_cond3 *c)
{
    double m[3], s;
    po_status st = acc_finish(a, 3, m, &s);
    int k;
    if (st != PO_OK)
        return st;
    c->s = s;
    for (k = 0; k < 3; k++)
        c->c[k] = m[k];
    return PO_OK;
}

void poi_cond2_matrix(const poi_cond2 *c, double T[9])
{
    T[0] = c->s; T[1] = 0.0;  T[2] = -c->s * c->c[0];
    T[3] = 0.0;  T[4] = c->s; T[5] = -c->s * c->c[1];
    T[6] = 0.0;  T[7] = 0.0;  T[8] = 1.0;
}

void poi_cond2_inverse(const poi_cond2 *c, double Ti[9])
{
    Ti[0] = 1.0 / c->s; Ti[1] = 0.0;        Ti[2] = c->c[0];
    Ti[3] = 0.0;        Ti[4] = 1.0 / c->s; Ti[5] = c->c[1];
    Ti[6] = 0.0;        Ti[7] = 0.0;        Ti[8] = 1.0;
}

void poi_uncondition_P(const poi_cond2 *t, const poi_cond3 *S, const double Pc[12],
                       double P[12])
{
    double Q[12];
    int i, k;
    /* T⁻¹ = (1/s 0 c1; 0 1/s c2; 0 0 1) */
    for (k = 0; k < 4; k++) {
        Q[k] = Pc[k] / t->s + t->c[0] * Pc[8 + k];
        Q[4 + k] = Pc[4 + k] / t->s + t->c[1] * Pc[8 + k];
        Q[8 + k] = Pc[8 + k];
    }
    /* S = (s I  −s c; 0ᵀ 1) */
    for (i = 0; i < 3; i++) {
        double *q = Q + 4 * i, d = 0.0;
        for (k = 0; k < 3; k++) {
            d += q[k] * S->c[k];
            q[k] *= S->s;
        }
        q[3] -= S->s * d;
    }
    for (k = 0; k < 12; k++)
        P[k] = Q[k];
}

void poi_condition_F(const poi_cond2 *c1, const poi_cond2 *c2, const double F[9],
                     double Fc[9])
{
    double G[9];
    int i;
    for (i = 0; i < 3; i++) { /* G = F T2⁻¹, T⁻¹ = [1/s 0 c1; 0 1/s c2; 0 0 1] */
        G[3 * i] = F[3 * i] / c2->s;
        G[3 * i + 1] = F[3 * i + 1] / c2->s;
        G[3 * i + 2] = F[3 * i] * c2->c[0] + F[3 * i + 1] * c2->c[1] + F[3 * i + 2];
    }
    for (i = 0; i < 3; i++) { /* F̃ = T1⁻ᵀ G */
        Fc[i] = G[i] / c1->s;
        Fc[3 + i] = G[3 + i] / c1->s;
        Fc[6 + i] = c1->c[0] * G[i] + c1->c[1] * G[3 + i] + G[6 + i];
    }
}

void poi_uncondition_H(const poi_cond2 *c1, const poi_cond2 *c2, const double Hc[9],
                       double H[9])
{
    double T1i[9], T2[9], A[9];
    poi_cond2_inverse(c1, T1i);
    poi_cond2_matrix(c2, T2);
    poi_matmul(3, 3, 3, Hc, T2, A);
    poi_matmul(3, 3, 3, T1i, A, H);
}

void poi_condition_H(const poi_cond2 *c1, const poi_cond2 *c2, const double H[9],
                     double Hc[9])
{
    double T1[9], T2i[9], A[9];
    poi_cond2_matrix(c1, T1);
    poi_cond2_inverse(c2, T2i);
    poi_matmul(3, 3, 3, H, T2i, A);
    poi_matmul(3, 3, 3, T1, A, Hc);
}

void poi_uncondition_T(const poi_cond2 c[3], const double Tc[27], double T[27])
{
    double U[27], C2i[9], C3i[9], t0 = -c[0].s * c[0].c[0], t1 = -c[0].s * c[0].c[1];
    int i, j, k, a;
    poi_cond2_inverse(c + 1, C2i);
    poi_cond2_inverse(c + 2, C3i);
    /* U_i = C2⁻¹ T̃_i C3⁻ᵀ */
    for (i = 0; i < 3; i++) {
        double X[9];
        for (j = 0; j < 3; j++)
            for (k = 0; k < 3; k++)
                X[3 * j + k] = C2i[3 * j] * Tc[9 * i + k] + C2i[3 * j + 1] * Tc[9 * i + 3 + k] +
                               C2i[3 * j + 2] * Tc[9 * i + 6 + k];
        for (j = 0; j < 3; j++)
            for (k = 0; k < 3; k++)
                U[9 * i + 3 * j + k] = poi_dot3(X + 3 * j, C3i + 3 * k);
    }
    /* C1 = [s 0 t0; 0 s t1; 0 0 1]: T_0 = s U_0, T_1 = s U_1, T_2 = t0 U_0 + t1 U_1 + U_2 */
    for (a = 0; a < 9; a++) {
        double u0 = U[a], u1 = U[9 + a], u2 = U[18 + a];
        T[a] = c[0].s * u0;
        T[9 + a] = c[0].s * u1;
        T[18 + a] = t0 * u0 + t1 * u1 + u2;
    }
}
