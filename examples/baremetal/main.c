/*
 * Bare-metal example (issue 8): the fundamental matrix of two known cameras, once from
 * the cameras (EN §5.1) and once from eight projected points (8-point algorithm),
 * on the library built with -Dlapack=disabled -Dmalloc=disabled -Dstdio=disabled.
 *
 * Freestanding-friendly: no stdio, no heap, no libm in this file; the result is left in
 * `porient_example_result` (for a debugger) and returned from main (0: F agrees to 1e-9).
 * tools/cross-test.sh links it for Cortex-M7 and M4 twice: with newlib's default start-up
 * (to show it links), and with startup_mps2.c + mps2.ld to run it under qemu-system-arm.
 */
#include <porient.h>

volatile int porient_example_result = -1;

static double absd(double a) { return a < 0 ? -a : a; }

/* x = P X for a homogeneous 3-D point, normalized to x[2] = 1 */
static void project(const double P[12], const double X[4], double x[3])
{
    int i;
    for (i = 0; i < 3; i++)
        x[i] = P[4 * i] * X[0] + P[4 * i + 1] * X[1] + P[4 * i + 2] * X[2] + P[4 * i + 3] * X[3];
    x[0] /= x[2];
    x[1] /= x[2];
    x[2] = 1.0;
}

/* distance of two unit-norm 3×3 matrices up to sign */
static double dist_up_to_sign(const double A[9], const double B[9])
{
    double dp = 0, dm = 0;
    int i;
    for (i = 0; i < 9; i++) {
        dp = absd(A[i] - B[i]) > dp ? absd(A[i] - B[i]) : dp;
        dm = absd(A[i] + B[i]) > dm ? absd(A[i] + B[i]) : dm;
    }
    return dp < dm ? dp : dm;
}

static int run(void)
{
    /* P1 = K [I | 0], P2 = K [R | t] with R a rotation of about 10° about y, c = 800 px */
    static const double P1[12] = {800, 0, 320, 0, 0, 800, 240, 0, 0, 0, 1, 0};
    static const double c = 0.98480775301220802, s = 0.17364817766693033;
    double P2[12], F[9], Fx[9], x1[8 * 3], x2[8 * 3];
    static const double X[8][4] = {{-1, -1, 5, 1}, {1, -1, 6, 1}, {1, 1, 5.5, 1},
                                   {-1, 1, 7, 1}, {0, 0.3, 4.5, 1}, {0.5, -0.7, 8, 1},
                                   {-0.6, 0.2, 6.5, 1}, {0.2, 0.9, 5.2, 1}};
    const double Rt[12] = {c, 0, s, -1.0, 0, 1, 0, 0.1, -s, 0, c, 0.2};
    int i, j, k;
    /* P2 = K [R | t] */
    for (i = 0; i < 3; i++)
        for (j = 0; j < 4; j++) {
            double a = 0;
            for (k = 0; k < 3; k++)
                a += P1[4 * i + k] * Rt[4 * k + j];
            P2[4 * i + j] = a;
        }
    for (i = 0; i < 8; i++) {
        project(P1, X[i], x1 + 3 * i);
        project(P2, X[i], x2 + 3 * i);
    }
    if (po_fundamental_from_projections(P1, P2, F) != PO_OK)
        return 1;
    po_normalize(9, F);
    if (po_fundamental_8pt(8, x1, x2, Fx) != PO_OK)
        return 2;
    return dist_up_to_sign(F, Fx) < 1e-9 ? 0 : 3;
}

int main(void)
{
    porient_example_result = run();
    return porient_example_result;
}
