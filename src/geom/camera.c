/*
 * EN §3.1, DE §3.1.1: the calibration matrix K of EN (2) / DE (6) and the rotation R of the
 * exterior orientation (ω-φ-κ, unit quaternion, axis-angle). Conventions in camera.h.
 */
#include <math.h>
#include <string.h>

#include "internal.h"
#include "porient/camera.h"

/* |cos φ| up to this: gimbal lock, ω and κ not separately determined (cos φ of a
 * rotation rounds at ~1e-16); then κ = 0 and ω takes the whole turn */
#define GIMBAL_TOL 1e-12

po_status po_calibration_from_params(double c, double s, double m, double xH, double yH,
                                     double K[9])
{
    double q[5];
    q[0] = c; q[1] = s; q[2] = m; q[3] = xH; q[4] = yH;
    if (!K)
        return PO_EINVAL;
    if (!poi_finite(q, 5))
        return PO_ENONFINITE;
    if (c == 0.0 || 1.0 + m == 0.0)
        return PO_EDEGENERATE;
    if (!isfinite(c * s) || !isfinite(c * (1.0 + m)))
        return PO_ENONFINITE; /* K12 or K22 overflows */
    /* EN (2): K = (1 s xH; 0 1+m yH; 0 0 1) · Diag(c, c, 1) */
    K[0] = c;   K[1] = c * s;         K[2] = xH;
    K[3] = 0.0; K[4] = c * (1.0 + m); K[5] = yH;
    K[6] = 0.0; K[7] = 0.0;           K[8] = 1.0;
    return PO_OK;
}

po_status po_calibration_to_params(const double K[9], double q[5])
{
    double nk, k11, k33;
    if (!K || !q)
        return PO_EINVAL;
    if (!poi_finite(K, 9))
        return PO_ENONFINITE;
    nk = poi_norm(K, 9);
    k33 = K[8];
    if (!(fabs(k33) > POI_TOL_SINGULAR * nk))
        return PO_EDEGENERATE;
    if (fabs(K[3]) > POI_TOL_SINGULAR * nk || fabs(K[6]) > POI_TOL_SINGULAR * nk ||
        fabs(K[7]) > POI_TOL_SINGULAR * nk)
        return PO_EDEGENERATE;
    k11 = K[0] / k33;
    if (!(fabs(k11) > POI_TOL_SINGULAR * nk / fabs(k33)))
        return PO_EDEGENERATE;
    q[0] = k11;
    q[1] = (K[1] / k33) / k11;
    q[2] = (K[4] / k33) / k11 - 1.0;
    q[3] = K[2] / k33;
    q[4] = K[5] / k33;
    return PO_OK;
}

/* ---- rotations ----------------------------------------------------------------------- */

/* PO_OK if R is a finite proper rotation (orthonormal to 1e-6, det > 0). */
static po_status check_rotation(const double R[9])
{
    int i, j;
    if (!poi_finite(R, 9))
        return PO_ENONFINITE;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++) {
            double d = R[i] * R[j] + R[3 + i] * R[3 + j] + R[6 + i] * R[6 + j];
            if (fabs(d - (i == j ? 1.0 : 0.0)) > 1e-6)
                return PO_EINVAL;
        }
    if (!(poi_det3(R) > 0.0))
        return PO_EINVAL;
    return PO_OK;
}

void po_rotation_from_opk(double omega, double phi, double kappa, double R[9])
{
    /* camera → world Rcw = R_x(ω) R_y(φ) R_z(κ), multiplied out; R = Rcwᵀ */
    double so = sin(omega), co = cos(omega), sp = sin(phi), cp = cos(phi);
    double sk = sin(kappa), ck = cos(kappa);
    double Rcw[9];
    Rcw[0] = cp * ck;
    Rcw[1] = -cp * sk;
    Rcw[2] = sp;
    Rcw[3] = co * sk + so * sp * ck;
    Rcw[4] = co * ck - so * sp * sk;
    Rcw[5] = -so * cp;
    Rcw[6] = so * sk - co * sp * ck;
    Rcw[7] = so * ck + co * sp * sk;
    Rcw[8] = co * cp;
    R[0] = Rcw[0]; R[1] = Rcw[3]; R[2] = Rcw[6];
    R[3] = Rcw[1]; R[4] = Rcw[4]; R[5] = Rcw[7];
    R[6] = Rcw[2]; R[7] = Rcw[5]; R[8] = Rcw[8];
}

po_status po_rotation_to_opk(const double R[9], double opk[3])
{
    /* Rcw = Rᵀ: Rcw13 = sin φ, Rcw23 = −sin ω cos φ, Rcw33 = cos ω cos φ,
     * Rcw12 = −cos φ sin κ, Rcw11 = cos φ cos κ */
    double r13, cp, omega, phi, kappa;
    po_status st;
    if (!R || !opk)
        return PO_EINVAL;
    st = check_rotation(R);
    if (st != PO_OK)
        return st;
    r13 = R[6];                                 /* Rcw[0][2] */
    cp = hypot(R[7], R[8]);                     /* |cos φ| from Rcw23, Rcw33 */
    phi = atan2(r13, cp);
    if (cp > GIMBAL_TOL) {
        omega = atan2(-R[7], R[8]);             /* −Rcw23, Rcw33 */
        kappa = atan2(-R[3], R[0]);             /* −Rcw12, Rcw11 */
    } else {
        /* gimbal lock, φ = ±π/2: only ω ± κ is determined. Set κ = 0; then
         * Rcw32 = sin ω and Rcw22 = cos ω for either sign of φ */
        kappa = 0.0;
        omega = atan2(R[5], R[4]);              /* Rcw32 = R23, Rcw22 = R22 */
    }
    opk[0] = omega;
    opk[1] = phi;
    opk[2] = kappa;
    return PO_OK;
}

po_status po_rotation_from_quaternion(const double q[4], double R[9])
{
    double n, w, x, y, z;
    if (!q || !R)
        return PO_EINVAL;
    if (!poi_finite(q, 4))
        return PO_ENONFINITE;
    n = poi_norm(q, 4);
    if (!(n > 0.0))
        return PO_EDEGENERATE;
    w = q[0] / n; x = q[1] / n; y = q[2] / n; z = q[3] / n;
    R[0] = 1 - 2 * (y * y + z * z); R[1] = 2 * (x * y - w * z);     R[2] = 2 * (x * z + w * y);
    R[3] = 2 * (x * y + w * z);     R[4] = 1 - 2 * (x * x + z * z); R[5] = 2 * (y * z - w * x);
    R[6] = 2 * (x * z - w * y);     R[7] = 2 * (y * z + w * x);     R[8] = 1 - 2 * (x * x + y * y);
    return PO_OK;
}

po_status po_rotation_to_quaternion(const double R[9], double q[4])
{
    double t = R ? R[0] + R[4] + R[8] : 0.0, v[4], s;
    int k;
    po_status st;
    if (!R || !q)
        return PO_EINVAL;
    st = check_rotation(R);
    if (st != PO_OK)
        return st;
    /* Shepperd: pick the largest of 4w², 4x², 4y², 4z² (= 1 + t, 1 + 2R11 − t, …) */
    if (t >= R[0] && t >= R[4] && t >= R[8]) {
        s = 2.0 * sqrt(1.0 + t);
        v[0] = s / 4.0;
        v[1] = (R[7] - R[5]) / s;
        v[2] = (R[2] - R[6]) / s;
        v[3] = (R[3] - R[1]) / s;
    } else if (R[0] >= R[4] && R[0] >= R[8]) {
        s = 2.0 * sqrt(1.0 + 2.0 * R[0] - t);
        v[0] = (R[7] - R[5]) / s;
        v[1] = s / 4.0;
        v[2] = (R[1] + R[3]) / s;
        v[3] = (R[2] + R[6]) / s;
    } else if (R[4] >= R[8]) {
        s = 2.0 * sqrt(1.0 + 2.0 * R[4] - t);
        v[0] = (R[2] - R[6]) / s;
        v[1] = (R[1] + R[3]) / s;
        v[2] = s / 4.0;
        v[3] = (R[5] + R[7]) / s;
    } else {
        s = 2.0 * sqrt(1.0 + 2.0 * R[8] - t);
        v[0] = (R[3] - R[1]) / s;
        v[1] = (R[2] + R[6]) / s;
        v[2] = (R[5] + R[7]) / s;
        v[3] = s / 4.0;
    }
    s = poi_norm(v, 4);
    if (v[0] < 0.0)
        s = -s; /* w ≥ 0: of q and −q return the one with a nonnegative scalar part */
    for (k = 0; k < 4; k++)
        q[k] = v[k] / s;
    return PO_OK;
}

void po_rotation_from_axis_angle(const double r[3], double R[9])
{
    poi_rotation_exp(r, R);
}

po_status po_rotation_to_axis_angle(const double R[9], double r[3])
{
    double w[3], sn, cs, theta, f;
    int k;
    po_status st;
    if (!R || !r)
        return PO_EINVAL;
    st = check_rotation(R);
    if (st != PO_OK)
        return st;
    /* skew part: (R − Rᵀ)/2 = sin θ · S(axis) */
    w[0] = 0.5 * (R[7] - R[5]);
    w[1] = 0.5 * (R[2] - R[6]);
    w[2] = 0.5 * (R[3] - R[1]);
    sn = sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
    cs = 0.5 * (R[0] + R[4] + R[8] - 1.0);
    theta = atan2(sn, cs);
    if (cs > 0.0) {
        /* θ < π/2: r = θ/sin θ · w, the series below 1e-4 */
        f = sn < 1e-4 ? 1.0 + sn * sn / 6.0 : theta / sn;
        for (k = 0; k < 3; k++)
            r[k] = f * w[k];
        return PO_OK;
    }
    /* θ near π: sin θ loses the axis; take it from the symmetric part
     * (R + Rᵀ)/2 = cos θ I + (1 − cos θ) a aᵀ, the largest diagonal entry first */
    {
        double a[3], d[3];
        int i = 0;
        for (k = 0; k < 3; k++)
            d[k] = (R[4 * k] - cs) / (1.0 - cs);
        if (d[1] > d[i])
            i = 1;
        if (d[2] > d[i])
            i = 2;
        a[i] = sqrt(fmax(d[i], 0.0));
        for (k = 0; k < 3; k++)
            if (k != i)
                a[k] = 0.5 * (R[3 * i + k] + R[3 * k + i]) / (1.0 - cs) / a[i];
        /* sign: the axis points along the skew part (when it is not zero) */
        if (a[0] * w[0] + a[1] * w[1] + a[2] * w[2] < 0.0)
            for (k = 0; k < 3; k++)
                a[k] = -a[k];
        f = poi_norm(a, 3);
        for (k = 0; k < 3; k++)
            r[k] = theta * a[k] / f;
    }
    return PO_OK;
}
