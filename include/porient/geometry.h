/*
 * EN §2 ("Basics"), DE §2: homogeneous points, lines and planes,
 * Plücker lines, join and meet, the matrices A(X) and B(L), conditioning.
 *
 * Plücker line of two points, DE (1): L = X ∧ Y = (X4·Y − Y4·X ; X × Y), the first
 * half (L1, L2, L3) the direction, the second (L4, L5, L6) the moment (normal of the plane
 * through the line and the origin). Dual line L̄ = (L4, L5, L6, L1, L2, L3). Two lines L, M
 * intersect iff Lᵀ M̄ = 0. None of these functions allocates or fails; they accept any
 * finite input (a zero result tells that the operands were not in general position).
 */
#ifndef PORIENT_GEOMETRY_H
#define PORIENT_GEOMETRY_H

#include "porient/common.h"

#ifdef __cplusplus
extern "C" {
#endif

/** 2D join: line l = x ∧ y = x × y through the points x and y. */
PO_API void po_join_points2(const double x[3], const double y[3], double l[3]);

/** 2D meet: point x = l ∩ m = l × m of the lines l and m. */
PO_API void po_meet_lines2(const double l[3], const double m[3], double x[3]);

/** 3D join, DE (1): Plücker line L = X ∧ Y = (X4·Y − Y4·X ; X × Y) = A(X) Y. */
PO_API void po_join_points3(const double X[4], const double Y[4], double L[6]);

/**
 * 3D meet of two planes: L = A ∩ B, defined by its dual L̄ = A ∧ B (the point join
 * formula applied to the plane vectors), EN §2.
 */
PO_API void po_meet_planes(const double A[4], const double B[4], double L[6]);

/** Plane through the point X and the line L: A = X ∧ L = Aᵀ(X) L̄ = −B(L) X (EN §2). */
PO_API void po_join_point_line(const double X[4], const double L[6], double A[4]);

/** Point where the line L meets the plane A: X = A ∩ L = Aᵀ(A) L = −B(L̄) A (EN §2). */
PO_API void po_meet_line_plane(const double L[6], const double A[4], double X[4]);

/** Dual line L̄ = (L4, L5, L6, L1, L2, L3). Lbar may not alias L. */
PO_API void po_line_dual(const double L[6], double Lbar[6]);

/** Plücker condition L1·L4 + L2·L5 + L3·L6 = ½ Lᵀ L̄; zero for every valid line. */
PO_API double po_line_plucker(const double L[6]);

/** A(X), 6×4 row-major, the Jacobian of the join: X ∧ Y = A(X) Y, A(X) X = 0, rank 3. */
PO_API void po_join_matrix_point(const double X[4], double A[24]);

/**
 * B(L), 4×4 row-major as printed in EN §2: X ∧ L = −B(L) X and A ∩ L = −B(L̄) A;
 * B(L̄) B(L) = 0, rank 2 for a valid line.
 */
PO_API void po_join_matrix_line(const double L[6], double B[16]);

/** Skew-symmetric matrix S(x), 3×3 row-major, with S(x) y = x × y. */
PO_API void po_skew(const double x[3], double S[9]);

/**
 * Spherical normalisation of a homogeneous vector of dimension dim (1..64): v := v/‖v‖.
 * returns PO_OK, PO_EINVAL (NULL, dim out of range), PO_ENONFINITE (NaN/Inf),
 * PO_EDEGENERATE (v = 0, left unchanged).
 */
PO_API po_status po_normalize(size_t dim, double *v);

/**
 * Euclidean normalisation: v := v / v[dim−1], so that the last coordinate is 1.
 * returns PO_OK, PO_EINVAL, PO_ENONFINITE, PO_EDEGENERATE (element at infinity,
 * |v[dim−1]| ≤ 1e-15·‖v‖; v left unchanged).
 */
PO_API po_status po_normalize_euclidean(size_t dim, double *v);

/*
 * Incidence tests with a tolerance. Each test compares a scale-free algebraic residual
 * (the incidence product of the spherically normalised vectors, in [0, 1]) with tol:
 * it returns 1 if the residual is ≤ tol, else 0 (also 0 for a zero or non-finite vector).
 */

/** Residual |xᵀ l| / (‖x‖ ‖l‖) of a 2D point on a 2D line; returns 1 if ≤ tol. */
PO_API int po_incident_point_line2(const double x[3], const double l[3], double tol);

/** Residual |Xᵀ A| / (‖X‖ ‖A‖) of a 3D point on a plane; returns 1 if ≤ tol. */
PO_API int po_incident_point_plane(const double X[4], const double A[4], double tol);

/** Residual ‖X ∧ L‖ / (‖X‖ ‖L‖) of a 3D point on a 3D line; returns 1 if ≤ tol. */
PO_API int po_incident_point_line3(const double X[4], const double L[6], double tol);

/** Residual |Lᵀ M̄| / (‖L‖ ‖M‖) of two 3D lines (they intersect or are parallel); 1 if ≤ tol. */
PO_API int po_lines_intersect(const double L[6], const double M[6], double tol);

/**
 * Hartley conditioning of n homogeneous 2D points (n×3): the 3×3 transform T (row-major)
 * that moves the centroid of the finite points to the origin and scales their RMS distance
 * from it to √2. Points at infinity (|w| tiny) are ignored; the conditioned points are T x,
 * conditioned lines T⁻ᵀ l. Allocates nothing, O(n).
 * returns PO_OK, PO_EINVAL (NULL, n too large for an array), PO_ETOOFEW (n = 0 or no finite
 * point), PO_ENONFINITE, PO_EDEGENERATE (all finite points coincide: their RMS distance from
 * the centroid ≤ 1e-12 of their largest coordinate).
 */
PO_API po_status po_conditioning2(size_t n, const double *x, double T[9]);

/**
 * Hartley conditioning of n homogeneous 3D points (n×4): the 4×4 transform T (row-major),
 * centroid to the origin, RMS distance √3. Same rules and codes as po_conditioning2.
 */
PO_API po_status po_conditioning3(size_t n, const double *X, double T[16]);

/* ---- tests of relations between uncertain entities (Förstner 2000b, cited in DE §1) ---- */

/*
 * Each test takes two homogeneous entities with their covariances (row-major, of the
 * vectors exactly as passed, in any scale: the statistic does not depend on it; NULL: the
 * entity is certain) and writes the test statistic T = dᵀ Σdd⁻¹ d of the relation's
 * independent constraints d, propagated to first order (Σdd = Ja Σaa Jaᵀ + Jb Σbb Jbᵀ).
 * Under the hypothesis T is χ²-distributed with the degrees of freedom each function
 * names; reject at significance α when T exceeds the χ² quantile 1 − α (α = 5%: 3.841 for
 * 1 dof, 5.991 for 2). The covariances may be singular (a Euclidean point (u, v, 1) with
 * its 2×2 covariance has diag(Σuv, 0), rank 2; a line l = a × b of two such points
 * S(b)Σa S(b)ᵀ + S(a)Σb S(a)ᵀ), but not the reduced Σdd. Allocate nothing.
 * returns PO_OK, PO_EINVAL (NULL entity or statistic; a covariance not symmetric to 1e-10
 * relatively or with a negative eigenvalue below −1e-10 λmax; Σdd singular, its smallest
 * eigenvalue ≤ 1e-12 of the bound ‖J‖²‖Σ‖ of what the covariances could give, e.g. both
 * entities certain; a 3D line off the Plücker condition by more than 1e-8 ‖L‖²),
 * PO_ENONFINITE (NaN/Inf in an entity or a covariance), PO_EDEGENERATE (a zero entity; the
 * relation has no first-order test: the same 3D line twice). The statistic is untouched
 * on error.
 */

/** Point x on line l in the plane: d = xᵀl, σd² = lᵀΣxx l + xᵀΣll x; χ², 1 dof. */
PO_API po_status po_test_point_line2(const double x[3], const double cov_x[9], const double l[3],
                                     const double cov_l[9], double *statistic);

/** 3D point X on plane A: d = XᵀA, σd² = AᵀΣXX A + XᵀΣAA X; χ², 1 dof. */
PO_API po_status po_test_point_plane(const double X[4], const double cov_X[16],
                                     const double A[4], const double cov_A[16],
                                     double *statistic);

/**
 * 3D point X on the Plücker line L (6×6 ΣLL): the plane d = X ∧ L = −B(L) X = Aᵀ(X) L̄
 * (EN §2) vanishes. d has 4 entries but always lies in the pencil of planes through L (the
 * column space of B(L)): its 2 coordinates in that pencil are tested; χ², 2 dof.
 * The Plücker condition makes ΣLL of a valid line singular (rank ≤ 5; 4 for a unit line):
 * the component of ΣLL along L̄, the normal of the Plücker quadric, moves L off the set of
 * lines and is projected out (J := J (I − L̄L̄ᵀ/‖L‖²)), so ΣLL of rank 4, 5 or 6 gives the
 * same test. L must satisfy the Plücker condition (|L1L4 + L2L5 + L3L6| ≤ 1e-8 ‖L‖²).
 */
PO_API po_status po_test_point_line3(const double X[4], const double cov_X[16],
                                     const double L[6], const double cov_L[36],
                                     double *statistic);

/**
 * Two Plücker lines L, M intersect (are coplanar): d = Lᵀ M̄ (EN §2), ∂d/∂L = M̄ᵀ,
 * ∂d/∂M = L̄ᵀ, both projected onto the tangent spaces of the Plücker quadric as in
 * po_test_point_line3; χ², 1 dof. Parallel lines intersect at infinity and pass.
 * PO_EDEGENERATE for M ≅ L (the gradients vanish: no first-order test).
 */
PO_API po_status po_test_lines_intersect(const double L[6], const double cov_L[36],
                                         const double M[6], const double cov_M[36],
                                         double *statistic);

/**
 * Two 2D points identical: d = x × y (3 entries orthogonal to x and y), its 2 coordinates
 * in the plane orthogonal to their mean direction x̂ ± ŷ; χ², 2 dof. For Euclidean points
 * (u, 1), (v, 1) with 2×2 covariances this is (u − v)ᵀ(Σu + Σv)⁻¹(u − v) to first order.
 */
PO_API po_status po_test_points_equal2(const double x[3], const double cov_x[9],
                                       const double y[3], const double cov_y[9],
                                       double *statistic);

#ifdef __cplusplus
}
#endif

#endif /* PORIENT_GEOMETRY_H */
