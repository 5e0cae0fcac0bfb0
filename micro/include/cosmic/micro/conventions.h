#pragma once
/// @file conventions.h
/// Conventions obeyed everywhere in cosmic (stated in prose in docs/method.md section 1).
///
/// - Plane problems, out-of-plane axis e3. The scalar 2D cross product is a x b = a1 b2 - a2 b1.
///   Rotations theta, phi, angular velocities and moments are scalars (their e3 component),
///   counter-clockwise positive.
/// - Force stress T: traction t = T n, t_i = T_ij n_j. The FIRST index is the force direction,
///   the SECOND the normal. T is not symmetric in general. Compression is negative.
/// - Couple stress m_j (the seed's M_3j); couple traction m = m_j n_j.
/// - Units: SI. Everything is per unit thickness in the third direction: a "mass" is kg/m,
///   a "force" N/m, a "moment" N, an "area" m^2, a modulus or a pressure Pa, a density kg/m^3.
/// - Polygons are convex with vertices in counter-clockwise order.
/// - A contact force f acts on grain j from grain i along the unit normal n that points from
///   i towards j: f_on_j = +F n, f_on_i = -F n, F >= 0 for the normal part (never attractive).

#include <Eigen/Core>

namespace cosmic::micro {

using Vec2 = Eigen::Vector2d;

/// Scalar (e3) component of the cross product a x b.
inline double cross(const Vec2& a, const Vec2& b) {
  return a.x() * b.y() - a.y() * b.x();
}

/// e3 x a: the vector a turned by +90 degrees.
inline Vec2 perp(const Vec2& a) {
  return Vec2(-a.y(), a.x());
}

/// Rotation of a by the angle whose cosine and sine are c, s.
inline Vec2 rotate(const Vec2& a, double c, double s) {
  return Vec2(c * a.x() - s * a.y(), s * a.x() + c * a.y());
}

} // namespace cosmic::micro
