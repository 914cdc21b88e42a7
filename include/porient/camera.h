/*
 * EN §3 ("Projection"), DE §3.1.1, EN (2) / DE (6): the calibration matrix K from
 * and to the five parameters of the interior orientation, and the rotation R of the
 * exterior orientation from and to angles, quaternions and axis-angle vectors.
 *
 * Conventions (README.md, "Conventions"): P = λ K R [I | −X0]. R is a proper rotation that maps world
 * (object) coordinates into the camera frame, Xc = R (X − X0); the camera looks along +z of
 * its frame. K is upper triangular, EN (2):
 *
 *         ( c   c·s       xH )      c   principal distance (Kamerakonstante), K11 = c
 *     K = ( 0   c·(1+m)   yH )      s   shear of the axes (Scherung), K12 = c·s
 *         ( 0   0         1  )      m   scale difference of y' against x'
 *                                       (Maßstabsunterschied), K22 = c·(1+m)
 *                                   xH, yH  principal point (Hauptpunkt), K13, K23
 *
 * None of these functions allocates; all are reentrant.
 */
#ifndef PORIENT_CAMERA_H
#define PORIENT_CAMERA_H

#include "porient/common.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---- interior orientation: K of EN (2) ------------------------------------------ */

/**
 * Calibration matrix K (3×3 row-major) of EN (2) from the principal distance c, the shear
 * s, the scale difference m and the principal point (xH, yH); see the table above.
 * returns PO_OK, PO_EINVAL (K NULL), PO_ENONFINITE (a parameter NaN/Inf, or c·s or
 * c·(1 + m) overflows),
 * PO_EDEGENERATE (c = 0 or 1 + m = 0: K singular). K untouched on error.
 */
PO_API po_status po_calibration_from_params(double c, double s, double m, double xH, double yH,
                                            double K[9]);

/**
 * The five parameters q = (c, s, m, xH, yH) of an upper triangular K of any scale:
 * K is first divided by K33, then c = K11, s = K12/K11, m = K22/K11 − 1, xH = K13,
 * yH = K23 (inverse of po_calibration_from_params). A K with c < 0 (the photogrammetric
 * sign choice of po_decompose_krx_ex) gives c < 0 and the same s, m, xH, yH.
 * returns PO_OK, PO_EINVAL (NULL), PO_ENONFINITE, PO_EDEGENERATE (K33 = 0, K11 = 0, or
 * K not upper triangular: |K21|, |K31|, |K32| > 1e-12·‖K‖). q untouched on error.
 */
PO_API po_status po_calibration_to_params(const double K[9], double q[5]);

/* ---- rotations ------------------------------------------------------------------- */

/*
 * ω-φ-κ (omega, phi, kappa; radians), the sequence of photogrammetry packages: the rotation
 * from the camera frame to the world frame is R_x(ω) R_y(φ) R_z(κ), with the active
 * (counter-clockwise, right-handed) elementary rotations
 *     R_x(ω) = (1 0 0; 0 cos ω −sin ω; 0 sin ω cos ω),   R_y, R_z likewise;
 * the R used in P (world → camera) is its transpose: R = (R_x(ω) R_y(φ) R_z(κ))ᵀ.
 */

/** R = (R_x(ω) R_y(φ) R_z(κ))ᵀ, world → camera (see above). NaN in, NaN out. */
PO_API void po_rotation_from_opk(double omega, double phi, double kappa, double R[9]);

/**
 * Angles opk = (ω, φ, κ) of a world → camera rotation R (inverse of po_rotation_from_opk),
 * with φ ∈ [−π/2, π/2], ω, κ ∈ (−π, π]. Gimbal lock (|cos φ| < 1e-12, i.e. φ = ±π/2): only
 * ω ± κ is determined; the function then sets κ = 0 and puts the whole angle in ω, so that
 * po_rotation_from_opk(opk) still reproduces R.
 * returns PO_OK, PO_EINVAL (NULL, or R not a proper rotation: ‖RᵀR − I‖max > 1e-6 or
 * det R < 0), PO_ENONFINITE. opk untouched on error.
 */
PO_API po_status po_rotation_to_opk(const double R[9], double opk[3]);

/**
 * Rotation matrix of the quaternion q = (w, x, y, z) — scalar part FIRST — normalised
 * internally: R = I + 2w S(v) + 2 S(v)² with v = (x, y, z) (the active rotation by q; q and
 * −q give the same R). R is taken as given, i.e. as the world → camera R of P.
 * returns PO_OK, PO_EINVAL (NULL), PO_ENONFINITE, PO_EDEGENERATE (q = 0).
 */
PO_API po_status po_rotation_from_quaternion(const double q[4], double R[9]);

/**
 * Unit quaternion q = (w, x, y, z), w first and w ≥ 0, of a proper rotation R (Shepperd's
 * method: the largest of w², x², y², z² is taken from the trace, no cancellation).
 * returns PO_OK, PO_EINVAL (NULL or R not a rotation, as po_rotation_to_opk),
 * PO_ENONFINITE.
 */
PO_API po_status po_rotation_to_quaternion(const double R[9], double q[4]);

/**
 * Rodrigues: R = exp(S(r)) = I + sin θ/θ · S(r) + (1 − cos θ)/θ² · S(r)², θ = ‖r‖, for the
 * axis-angle vector r (axis times angle in radians, right-handed). Series near θ = 0.
 * NaN in, NaN out.
 */
PO_API void po_rotation_from_axis_angle(const double r[3], double R[9]);

/**
 * Axis-angle vector r (θ = ‖r‖ ∈ [0, π]) of a proper rotation R, inverse of
 * po_rotation_from_axis_angle. Stable near θ = 0 (series) and near θ = π (axis from the
 * symmetric part R + Rᵀ, sign from the skew part).
 * returns PO_OK, PO_EINVAL (NULL or R not a rotation), PO_ENONFINITE.
 */
PO_API po_status po_rotation_to_axis_angle(const double R[9], double r[3]);

#ifdef __cplusplus
}
#endif

#endif /* PORIENT_CAMERA_H */
