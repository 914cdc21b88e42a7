#include <stdio.h>
#include <porient.h>

int main(void)
{
    /* a camera: c = 800, principal point (320, 240), at X0 = (0, 0, -10) looking along +z */
    const double K[9] = {800, 0, 320, 0, 800, 240, 0, 0, 1}, R[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
    const double C[3] = {0, 0, -10};
    double P[12], X[8 * 4], x[8 * 3], Pe[12], Ke[9], Re[9], X0e[3];
    int i;
    po_compose_krx(K, R, C, P);
    for (i = 0; i < 8; i++) { /* eight object points, not coplanar */
        X[4 * i] = i % 2; X[4 * i + 1] = (i / 2) % 2; X[4 * i + 2] = i / 4 + 0.3 * i; X[4 * i + 3] = 1;
    }
    po_project_points(P, 8, X, x);
    if (po_dlt(8, x, X, Pe) != PO_OK || po_decompose_krx(Pe, Ke, Re, X0e) != PO_OK)
        return 1;
    printf("c = %.6f, X0 = (%.6f, %.6f, %.6f)\n", Ke[0], X0e[0], X0e[1], X0e[2]);
    return 0;
}
