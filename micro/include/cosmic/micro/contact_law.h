#pragma once
/// @file contact_law.h
/// Contact laws of the polygon DEM (docs/method.md section 2). Parameters (what a user sets) are
/// kept apart from the computation (what the force loop calls), MercuryDPM-style.
///
/// Normal law (Tillemans & Herrmann 1995): |f_n| = E A / l_c along the chord normal, at the
/// overlap centroid, plus a viscous part -c v_n; the total normal force is never attractive.
/// The damper is c = 2 zeta sqrt(m_eff k_n) with the current secant stiffness k_n = E L / l_c
/// (L the chord length, dA/d(indentation) of a flat contact), so zeta is the damping ratio of a
/// flat face-to-face contact: its coefficient of restitution is exp(-pi zeta / sqrt(1 - zeta^2)).
///
/// Tangential law (optional, off by default): incremental Cundall–Strack spring k_t = ratio * k_n
/// along t = e3 x n, with the Coulomb limit |f_t| <= mu |f_n|.

#include <cmath>
#include <cosmic/micro/conventions.h>

namespace cosmic::micro {

/// Definition of the characteristic length l_c in E A / l_c (sources differ by a factor ~2).
enum class CharacteristicLength {
  harmonic_diameter, ///< l_c = 4 r_i r_j / (r_i + r_j): 2r for equal grains (default)
  harmonic_radius    ///< l_c = 2 r_i r_j / (r_i + r_j): r for equal grains
};

struct NormalContactParameters {
  double stiffness = 1e8;   ///< E [Pa]
  double damping_ratio = 0; ///< zeta [-]
  CharacteristicLength length = CharacteristicLength::harmonic_diameter;
  /// l_c of a grain–wall contact relative to the grain's equal-area radius r: the limit of the
  /// grain–grain definition for r_j -> infinity (4 r for harmonic_diameter, 2 r for
  /// harmonic_radius).
  double characteristic_length(double ri, double rj) const {
    const double f = length == CharacteristicLength::harmonic_diameter ? 4.0 : 2.0;
    return f * ri * rj / (ri + rj);
  }
  double wall_characteristic_length(double ri) const {
    return (length == CharacteristicLength::harmonic_diameter ? 4.0 : 2.0) * ri;
  }
};

struct TangentialContactParameters {
  bool enabled = false;
  double stiffness_ratio = 2.0 / 7.0; ///< k_t / k_n [-]
  double friction = 0.5;              ///< Coulomb coefficient mu [-]
};

struct ContactParameters {
  NormalContactParameters normal;
  TangentialContactParameters tangential;
};

/// What the force loop knows about one overlapping contact.
struct ContactState {
  double area;            ///< overlap area A [m^2]
  double chord_length;    ///< L [m]
  double l_c;             ///< characteristic length [m]
  double m_eff;           ///< reduced mass [kg/m]
  Vec2 normal;            ///< unit normal from i to j
  Vec2 relative_velocity; ///< velocity of j relative to i at the contact point [m/s]
};

/// Total contact force on j (on i it is the negative). `spring` is the tangential spring
/// elongation [m], the contact's history: updated in place, kept across steps.
/// Also returns the normal stiffness k_n = E L / l_c (for servo control and time-step bounds).
inline Vec2 contact_force(const ContactParameters& p, const ContactState& c, double dt,
                          double& spring, double& normal_stiffness) {
  const double k_n = p.normal.stiffness * c.chord_length / c.l_c;
  normal_stiffness = k_n;
  const double v_n = c.relative_velocity.dot(c.normal); // < 0 while approaching
  double f_n = p.normal.stiffness * c.area / c.l_c;
  if (p.normal.damping_ratio > 0.0)
    f_n -= 2.0 * p.normal.damping_ratio * std::sqrt(c.m_eff * k_n) * v_n;
  if (f_n < 0.0)
    f_n = 0.0; // never attractive
  Vec2 f = f_n * c.normal;
  if (p.tangential.enabled) {
    const Vec2 t = perp(c.normal);
    spring += c.relative_velocity.dot(t) * dt;
    const double k_t = p.tangential.stiffness_ratio * k_n;
    double f_t = -k_t * spring;
    const double limit = p.tangential.friction * f_n;
    if (std::abs(f_t) > limit) { // sliding: the spring stays at the Coulomb limit
      f_t = f_t > 0 ? limit : -limit;
      spring = k_t > 0.0 ? -f_t / k_t : 0.0;
    }
    f += f_t * t;
  }
  return f;
}

} // namespace cosmic::micro
