// Convergence order of the integrators on the harmonic oscillator x'' = -w^2 x.
#include <cmath>
#include <cosmic/micro/integrator.h>
#include <gtest/gtest.h>

using namespace cosmic::micro;

namespace {

/// Phase-space error sqrt(dx^2 + (dv/w)^2) at t_end with step dt, x(0) = 1, v(0) = 0.
double oscillator_error(IntegratorType type, double omega, double dt, double t_end) {
  DofState s;
  s.resize(1);
  s.r[0][0] = 1.0;
  // Exact higher derivatives at t = 0 so that the start does not limit the order.
  const double d[6] = {1.0, 0.0, -omega * omega, 0.0, std::pow(omega, 4), 0.0};
  double fact = 1.0, h = 1.0;
  for (int k = 0; k < 6; ++k) {
    if (k > 0) {
      fact *= k;
      h *= dt;
    }
    if (type == IntegratorType::gear5 || k <= 2)
      s.r[k][0] = d[k] * h / fact;
  }
  const long steps = std::lround(t_end / dt);
  for (long i = 0; i < steps; ++i) {
    predict(type, s);
    const double a = -omega * omega * s.r[0][0];
    correct(type, s, &a, dt);
  }
  const double t = steps * dt;
  const double dx = s.r[0][0] - std::cos(omega * t);
  const double dv = s.r[1][0] / dt + omega * std::sin(omega * t);
  return std::hypot(dx, dv / omega);
}

double observed_order(IntegratorType type, double dt) {
  const double omega = 2.0 * M_PI, t_end = 2.3; // not a whole number of periods
  const double e1 = oscillator_error(type, omega, dt, t_end);
  const double e2 = oscillator_error(type, omega, dt / 2, t_end);
  return std::log2(e1 / e2);
}

} // namespace

TEST(Integrator, VelocityVerletIsSecondOrder) {
  EXPECT_NEAR(observed_order(IntegratorType::verlet, 1e-2), 2.0, 0.1);
}

TEST(Integrator, GearIsHigherOrderThanVerlet) {
  const double dt = 1e-2;
  const double order = observed_order(IntegratorType::gear5, dt);
  // Predictor exact to 5th order, so the global error is O(dt^5) for the 6-value scheme.
  EXPECT_NEAR(order, 5.0, 0.3);
  // And far more accurate than Verlet at the same step.
  EXPECT_LT(oscillator_error(IntegratorType::gear5, 2 * M_PI, dt, 2.3),
            1e-3 * oscillator_error(IntegratorType::verlet, 2 * M_PI, dt, 2.3));
}
