#pragma once
/// @file stress_servo.h
/// The servo of a body's normal stresses held at -p by its normal strain rates, the specimen's
/// side-wall servo (walls.h) applied to a cell's or an REV's velocity gradient: per normal k,
///   rate_k = gain e_k / (C_k dt) + i_k,   i_k += (gain e_k / (C_k dt)) / integral_steps,
///   e_k = -(T_kk + p),
/// C_k = dT_kk / dgamma_kk the body's normal stiffness; both parts bounded by v_max. With no
/// stiffness yet (no contact) the body closes in (or opens) at v_max, as a wall does.

#include <Eigen/Core>
#include <algorithm>

namespace cosmic::micro {

struct NormalStressServo {
  double gain = 0.02;          ///< as ServoParameters::gain
  double integral_steps = 200; ///< as ServoParameters::integral_steps (0: no integral part)
  Eigen::Vector2d integral = Eigen::Vector2d::Zero(); ///< the integral parts [1/s]

  /// The normal strain rates [1/s] for the stress T [Pa], the pressure p > 0 [Pa], the normal
  /// stiffnesses C [Pa], the time step dt [s] and the bound v_max [1/s].
  Eigen::Vector2d rates(const Eigen::Matrix2d& T, double p, const Eigen::Vector2d& C, double dt,
                        double v_max) {
    Eigen::Vector2d r;
    for (int k = 0; k < 2; ++k) {
      const double e = -(T(k, k) + p);
      const double v_p = C(k) > 0 ? gain * e / (C(k) * dt) : (e < 0 ? -v_max : v_max);
      if (integral_steps > 0)
        integral(k) = std::clamp(integral(k) + v_p / integral_steps, -v_max, v_max);
      r(k) = std::clamp(v_p + integral(k), -v_max, v_max);
    }
    return r;
  }
};

} // namespace cosmic::micro
