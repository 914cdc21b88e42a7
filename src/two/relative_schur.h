/*
 * Template of schur_lanes (relative.c), included there once per lane count: define
 * SCHUR_NAME (the function's name) and SCHUR_NL (the number of lanes) before including.
 * The lanes run the same operations in the same order whatever their number, so a point
 * gets the same result alone (po_triangulate: one lane) as in a group of
 * po_triangulate_points (TRI_LANES lanes, vector instructions). See schur_lanes in
 * relative.c for the mathematics. Private: not installed, no include guard by design.
 */

/* one statement for every lane: short loops of the lane count, each one vector operation */
#define LANES for (p = 0; p < SCHUR_NL; p++)

static void SCHUR_NAME(double A[16][SCHUR_NL], double X[4][SCHUR_NL], int ok[SCHUR_NL])
{
    double n00[SCHUR_NL], n01[SCHUR_NL], n02[SCHUR_NL], n11[SCHUR_NL], n12[SCHUR_NL];
    double n22[SCHUR_NL], m0[SCHUR_NL], m1[SCHUR_NL], m2[SCHUR_NL], n33[SCHUR_NL];
    double b00[SCHUR_NL], b01[SCHUR_NL], b02[SCHUR_NL], b11[SCHUR_NL], b12[SCHUR_NL];
    double b22[SCHUR_NL], d[SCHUR_NL], tr[SCHUR_NL], id[SCHUR_NL], D0i[SCHUR_NL];
    double x0[3][SCHUR_NL], y1[3][SCHUR_NL], y2[3][SCHUR_NL], y3[3][SCHUR_NL];
    double x1[3][SCHUR_NL];
    double l1[SCHUR_NL], l2[SCHUR_NL], e[SCHUR_NL];
    int p, k;
    /* N = A^T A: N11, n = (m0, m1, m2), n44 = n33 */
    LANES n00[p] = A[0][p] * A[0][p] + A[4][p] * A[4][p] + A[8][p] * A[8][p] + A[12][p] * A[12][p];
    LANES n01[p] = A[0][p] * A[1][p] + A[4][p] * A[5][p] + A[8][p] * A[9][p] + A[12][p] * A[13][p];
    LANES n02[p] = A[0][p] * A[2][p] + A[4][p] * A[6][p] + A[8][p] * A[10][p] + A[12][p] * A[14][p];
    LANES n11[p] = A[1][p] * A[1][p] + A[5][p] * A[5][p] + A[9][p] * A[9][p] + A[13][p] * A[13][p];
    LANES n12[p] = A[1][p] * A[2][p] + A[5][p] * A[6][p] + A[9][p] * A[10][p] + A[13][p] * A[14][p];
    LANES n22[p] = A[2][p] * A[2][p] + A[6][p] * A[6][p] + A[10][p] * A[10][p] +
                   A[14][p] * A[14][p];
    LANES m0[p] = A[0][p] * A[3][p] + A[4][p] * A[7][p] + A[8][p] * A[11][p] + A[12][p] * A[15][p];
    LANES m1[p] = A[1][p] * A[3][p] + A[5][p] * A[7][p] + A[9][p] * A[11][p] + A[13][p] * A[15][p];
    LANES m2[p] = A[2][p] * A[3][p] + A[6][p] * A[7][p] + A[10][p] * A[11][p] + A[14][p] * A[15][p];
    LANES n33[p] = A[3][p] * A[3][p] + A[7][p] * A[7][p] + A[11][p] * A[11][p] +
                   A[15][p] * A[15][p];
    /* adj(N11), symmetric, and d = det N11 */
    LANES b00[p] = n11[p] * n22[p] - n12[p] * n12[p];
    LANES b01[p] = n02[p] * n12[p] - n01[p] * n22[p];
    LANES b02[p] = n01[p] * n12[p] - n02[p] * n11[p];
    LANES b11[p] = n00[p] * n22[p] - n02[p] * n02[p];
    LANES b12[p] = n01[p] * n02[p] - n00[p] * n12[p];
    LANES b22[p] = n00[p] * n11[p] - n01[p] * n01[p];
    LANES d[p] = n00[p] * b00[p] + n01[p] * b01[p] + n02[p] * b02[p];
    LANES tr[p] = n00[p] + n11[p] + n22[p];
    LANES id[p] = 1.0 / d[p]; /* needed only from y1' on: runs beside the next steps */
    /* x0' = -adj(N11) n and λ1 */
    LANES x0[0][p] = -(b00[p] * m0[p] + b01[p] * m1[p] + b02[p] * m2[p]);
    LANES x0[1][p] = -(b01[p] * m0[p] + b11[p] * m1[p] + b12[p] * m2[p]);
    LANES x0[2][p] = -(b02[p] * m0[p] + b12[p] * m1[p] + b22[p] * m2[p]);
    LANES D0i[p] = 1.0 / (d[p] * d[p] + x0[0][p] * x0[0][p] + x0[1][p] * x0[1][p] +
                          x0[2][p] * x0[2][p]);
    LANES l1[p] = d[p] * (m0[p] * x0[0][p] + m1[p] * x0[1][p] + m2[p] * x0[2][p] +
                          n33[p] * d[p]) * D0i[p];
    /* y1' = adj(N11) x0' / d, y2' = adj(N11) y1' / d, x1' = x0' + λ1 y1' */
    LANES y1[0][p] = (b00[p] * x0[0][p] + b01[p] * x0[1][p] + b02[p] * x0[2][p]) * id[p];
    LANES y1[1][p] = (b01[p] * x0[0][p] + b11[p] * x0[1][p] + b12[p] * x0[2][p]) * id[p];
    LANES y1[2][p] = (b02[p] * x0[0][p] + b12[p] * x0[1][p] + b22[p] * x0[2][p]) * id[p];
    LANES y2[0][p] = (b00[p] * y1[0][p] + b01[p] * y1[1][p] + b02[p] * y1[2][p]) * id[p];
    LANES y2[1][p] = (b01[p] * y1[0][p] + b11[p] * y1[1][p] + b12[p] * y1[2][p]) * id[p];
    LANES y2[2][p] = (b02[p] * y1[0][p] + b12[p] * y1[1][p] + b22[p] * y1[2][p]) * id[p];
    LANES y3[0][p] = (b00[p] * y2[0][p] + b01[p] * y2[1][p] + b02[p] * y2[2][p]) * id[p];
    LANES y3[1][p] = (b01[p] * y2[0][p] + b11[p] * y2[1][p] + b12[p] * y2[2][p]) * id[p];
    LANES y3[2][p] = (b02[p] * y2[0][p] + b12[p] * y2[1][p] + b22[p] * y2[2][p]) * id[p];
    for (k = 0; k < 3; k++)
        LANES x1[k][p] = x0[k][p] + l1[p] * y1[k][p];
    /* λ2, with 1 / (d² + |x1'|²) = D0i (1 - e + e²) + O(e³), e = (|x1'|² - |x0'|²) D0i */
    LANES e[p] = (x1[0][p] * x1[0][p] + x1[1][p] * x1[1][p] + x1[2][p] * x1[2][p] -
                  x0[0][p] * x0[0][p] - x0[1][p] * x0[1][p] - x0[2][p] * x0[2][p]) * D0i[p];
    LANES l2[p] = (l1[p] * (x1[0][p] * x0[0][p] + x1[1][p] * x0[1][p] + x1[2][p] * x0[2][p]) +
                   d[p] * (m0[p] * x1[0][p] + m1[p] * x1[1][p] + m2[p] * x1[2][p] +
                           n33[p] * d[p])) * D0i[p] * (1.0 - e[p] * (1.0 - e[p]));
    for (k = 0; k < 3; k++)
        LANES X[k][p] = x0[k][p] + l2[p] * (y1[k][p] + l2[p] * (y2[k][p] + l2[p] * y3[k][p]));
    LANES X[3][p] = d[p];
    LANES ok[p] = d[p] > 1e-10 * tr[p] * tr[p] * tr[p] && l1[p] * tr[p] * tr[p] < 4e-3 * d[p];
}

#undef LANES
#undef SCHUR_NAME
#undef SCHUR_NL
