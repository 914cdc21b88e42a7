/*
 * Same-process A/B of two libporient builds for a loaded machine (docs/bench-ab-issue13.md):
 * dlopen both, time short batches of calls alternately, keep the fastest batch of each (a
 * batch of a few µs that ran undisturbed is the machine's speed; the other sessions' load
 * drops out). Not built by meson: a measuring aid beside tools/bench-ab.py.
 *
 *   cc -O2 tools/bench-ab-min.c -o /tmp/ab -ldl
 *   OPENBLAS_NUM_THREADS=1 taskset -c 0 /tmp/ab BASE.so NEW.so ROUNDS CASE...
 *   CASE: dlt6 dlt100 dlt1000 tfp transfer join3 f8 f1000 krx mlp cond3 f7 e5 e8 tri trio tlin
 */
#define _POSIX_C_SOURCE 200809L
#include <dlfcn.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#define NMAX 1000
typedef int (*dlt_t)(size_t, const double *, const double *, double *);
typedef int (*tfp_t)(const double *, const double *, const double *, double *);
typedef int (*tr_t)(const double *, const double *, const double *, double *);
typedef void (*j3_t)(const double *, const double *, double *);
typedef int (*f8_t)(size_t, const double *, const double *, double *);
typedef int (*pp_t)(const double *, size_t, const double *, double *);
typedef int (*dk_t)(const double *, double *, double *, double *);
typedef void (*mlp_t)(const double *, const double *, double *);
typedef int (*c3_t)(size_t, const double *, double *);
typedef int (*s7_t)(const double *, const double *, double *, int *);
typedef int (*tp_t)(const double *, const double *, size_t, const double *, const double *, int,
                    double *, size_t *);
typedef int (*tl_t)(size_t, const double *, const double *, const double *, size_t,
                    const double *, const double *, const double *, double *);
static double P1[12] = {800,0,320,10, 0,800,240,-5, 0,0,1,2};
static double P2[12] = {790,30,330,-400, -20,805,250,30, 0.03,0.01,1,2.1};
static double P3[12] = {810,-25,300,300, 15,795,230,-40, -0.02,0.02,1,1.9};
static double X[4*NMAX], x1[3*NMAX], x2[3*NMAX], T[27];
static unsigned long s = 12345;
static double rnd(void) { s = s * 6364136223846793005UL + 1442695040888963407UL; return (double)(s >> 11) / 9007199254740992.0; }
static double now(void) { struct timespec t; clock_gettime(CLOCK_MONOTONIC, &t); return t.tv_sec * 1e9 + t.tv_nsec; }
struct lib { dlt_t dlt; tfp_t tfp; tr_t tr; j3_t j3; f8_t f8; dk_t dk; mlp_t mlp; c3_t c3;
             s7_t f7, e5; f8_t e8; tp_t tp; tl_t tl; };
static double x3[3 * NMAX], Xt[4 * NMAX], xt1[3 * NMAX], xt2[3 * NMAX];
static double runcase(struct lib *L, const char *c, int reps)
{
    double P[90], y[3], Ln[6], t0; /* Ln: a line, or a point of meet_line_plane */ int k, ns; size_t i, nd;
    t0 = now();
    for (k = 0; k < reps; k++) {
        if (!strcmp(c, "dlt6")) L->dlt(6, x1, X, P);
        else if (!strcmp(c, "dlt100")) L->dlt(100, x1, X, P);
        else if (!strcmp(c, "dlt1000")) L->dlt(1000, x1, X, P);
        else if (!strcmp(c, "tfp")) L->tfp(P1, P2, P3, P);
        else if (!strcmp(c, "transfer")) for (i = 0; i < 10; i++) L->tr(T, x1 + 3*i, x2 + 3*i, y);
        else if (!strcmp(c, "join3")) for (i = 0; i < 100; i++) L->j3(X + 4*i, X + 4*i + 4, Ln);
        else if (!strcmp(c, "f8")) L->f8(8, x1, x2, P);
        else if (!strcmp(c, "f1000")) L->f8(1000, x1, x2, P);
        else if (!strcmp(c, "krx")) L->dk(P2, P, P + 9, P + 18);
        else if (!strcmp(c, "mlp")) for (i = 0; i < 100; i++) L->mlp(T, X + 4 * i, Ln);
        else if (!strcmp(c, "cond3")) L->c3(1000, X, P);
        else if (!strcmp(c, "f7")) L->f7(x1, x2, P, &ns);
        else if (!strcmp(c, "e5")) L->e5(xt1, xt2, P, &ns);
        else if (!strcmp(c, "e8")) L->e8(100, xt1, xt2, P);
        else if (!strcmp(c, "tri")) L->tp(P1, P2, 100, x1, x2, 0, Xt, &nd);
        else if (!strcmp(c, "trio")) L->tp(P1, P2, 100, x1, x2, 1, Xt, &nd);
        else if (!strcmp(c, "tlin")) L->tl(100, x1, x2, x3, 0, NULL, NULL, NULL, P);
    }
    return (now() - t0) / reps;
}
int main(int argc, char **argv)
{
    struct lib L[2]; int a, r, R = atoi(argv[3]); size_t i;
    for (a = 0; a < 2; a++) {
        void *h = dlopen(argv[1 + a], RTLD_NOW | RTLD_LOCAL);
        if (!h) { fprintf(stderr, "%s\n", dlerror()); return 1; }
        L[a].dlt = (dlt_t)dlsym(h, "po_dlt"); L[a].tfp = (tfp_t)dlsym(h, "po_trifocal_from_projections");
        L[a].tr = (tr_t)dlsym(h, "po_trifocal_transfer"); L[a].j3 = (j3_t)dlsym(h, "po_join_points3");
        L[a].f8 = (f8_t)dlsym(h, "po_fundamental_8pt");
        L[a].dk = (dk_t)dlsym(h, "po_decompose_krx"); L[a].mlp = (mlp_t)dlsym(h, "po_meet_line_plane");
        L[a].c3 = (c3_t)dlsym(h, "po_conditioning3"); L[a].f7 = (s7_t)dlsym(h, "po_fundamental_7pt");
        L[a].e5 = (s7_t)dlsym(h, "po_essential_5pt"); L[a].e8 = (f8_t)dlsym(h, "po_essential_8pt");
        L[a].tp = (tp_t)dlsym(h, "po_triangulate_points"); L[a].tl = (tl_t)dlsym(h, "po_trifocal_linear");
        fprintf(stderr, "%s: po_dlt at %p\n", argv[1 + a], (void *)L[a].dlt);
        if (a == 0) { pp_t pp = (pp_t)dlsym(h, "po_project_points");
            for (i = 0; i < NMAX; i++) { X[4*i] = rnd()*4-2; X[4*i+1] = rnd()*4-2; X[4*i+2] = rnd()*4+6; X[4*i+3] = 1; }
            pp(P1, NMAX, X, x1); pp(P2, NMAX, X, x2); pp(P3, NMAX, X, x3); L[0].tfp(P1, P2, P3, T);
            for (i = 0; i < NMAX; i++) { /* calibrated: K⁻¹ x with K = (800, 320, 240) */
                xt1[3*i] = (x1[3*i] / x1[3*i+2] - 320) / 800; xt1[3*i+1] = (x1[3*i+1] / x1[3*i+2] - 240) / 800; xt1[3*i+2] = 1;
                xt2[3*i] = (x2[3*i] / x2[3*i+2] - 330) / 790; xt2[3*i+1] = (x2[3*i+1] / x2[3*i+2] - 250) / 805; xt2[3*i+2] = 1; } }
    }
    for (a = 4; a < argc; a++) {
        const char *c = argv[a]; double best[2] = {1e300, 1e300};
        int reps = !strcmp(c, "dlt1000") || !strcmp(c, "f1000") || !strcmp(c, "trio") || !strcmp(c, "tlin") ? 2 : 20;
        for (r = 0; r < R; r++) {
            int o = r & 1, b;
            for (b = 0; b < 2; b++) { double t = runcase(&L[o ^ b], c, reps); if (t < best[o ^ b]) best[o ^ b] = t; }
        }
        printf("%-10s A %10.1f ns  B %10.1f ns  B/A %.3f\n", c, best[0], best[1], best[1] / best[0]);
    }
    return 0;
}
