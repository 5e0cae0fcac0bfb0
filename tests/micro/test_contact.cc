// Physics of the contact forces: action = reaction, moment balance, energy of a collision with
// and without damping, kinematic control.
#include "shapes.h"

#include <cosmic/micro/sample.h>
#include <gtest/gtest.h>
#include <random>

using namespace cosmic::micro;
using cosmic::micro::test::random_convex;
using cosmic::micro::test::rectangle;

namespace {

SampleParameters free_parameters(double E, double zeta, double dt) {
  SampleParameters p;
  p.contact.normal.stiffness = E;
  p.contact.normal.damping_ratio = zeta;
  p.time_step = dt;
  p.skin = 0.05;
  p.walls = false;
  p.max_overlap_ratio = 2.0; // random pairs may nest
  return p;
}

} // namespace

TEST(Contact, ActionReactionAndMomentBalanceOfRandomPairs) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int touching = 0;
  for (int trial = 0; trial < 500; ++trial) {
    SampleParameters p = free_parameters(1e6, 0.3, 1e-4);
    p.contact.tangential.enabled = trial % 2 == 1; // with and without the tangential spring
    Sample s(p);
    s.add_grain(random_convex(rng, Vec2(0, 0), 1.0), 1000.0);
    s.add_grain(random_convex(rng, Vec2(1.2 + 0.3 * u(rng), 0.3 * u(rng)), 1.0), 1000.0);
    s.set_velocity(0, Vec2(u(rng), u(rng)), u(rng));
    s.set_velocity(1, Vec2(u(rng), u(rng)), u(rng));
    s.step(); // one step, so that the tangential spring is loaded too
    const Vec2 f0 = s.contact_force(0), f1 = s.contact_force(1);
    if (f0.norm() == 0.0)
      continue;
    ++touching;
    const double scale = f0.norm();
    EXPECT_LT((f0 + f1).norm(), 1e-12 * scale);
    // Total moment about an arbitrary point O vanishes: sum (x_g - O) x F_g + M_g = 0.
    const Vec2 o(3.0 * u(rng), 3.0 * u(rng));
    const double total = cross(s.position(0) - o, f0) + s.contact_moment(0) +
                         cross(s.position(1) - o, f1) + s.contact_moment(1);
    EXPECT_LT(std::abs(total), 1e-11 * scale * 4.0);
  }
  EXPECT_GT(touching, 100); // the set-up must actually produce contacts
}

TEST(Contact, NormalForceIsRepulsiveAndFollowsTheAreaLaw) {
  // Flat face-to-face overlap delta of two rectangles: A = L delta, chord L, normal e1.
  const double E = 2e6, L = 1.0, delta = 1e-3;
  Sample s(free_parameters(E, 0.0, 1e-4));
  s.add_grain(rectangle(0, 0, 1, L), 1000);
  s.add_grain(rectangle(1 - delta, -0.5, 2 - delta, L + 0.5), 1000);
  s.evaluate_forces();
  const double r0 = s.radius(0), r1 = s.radius(1);
  const double lc = 4 * r0 * r1 / (r0 + r1);
  EXPECT_NEAR(s.contact_force(1).x(), E * L * delta / lc, 1e-9 * E * L * delta / lc);
  EXPECT_NEAR(s.contact_force(1).y(), 0.0, 1e-12);
  EXPECT_GT(s.contact_force(1).x(), 0.0); // pushes the right grain to the right
}

namespace {

/// Two rectangles approach face to face with relative speed v0; returns the relative speed
/// after separation and the largest relative energy drift while in contact.
struct CollisionResult {
  double restitution;
  double max_energy_drift;
};

CollisionResult collide(IntegratorType type, double zeta, double dt) {
  const double E = 1e6, rho = 1000.0, v0 = 0.1;
  SampleParameters p = free_parameters(E, zeta, dt);
  p.integrator = type;
  Sample s(p);
  s.add_grain(rectangle(0, 0, 1, 1), rho);
  s.add_grain(rectangle(1.0 + 1e-3, -0.5, 2.0 + 1e-3, 1.5), rho);
  s.set_velocity(0, Vec2(0.5 * v0, 0), 0);
  s.set_velocity(1, Vec2(-0.5 * v0, 0), 0);
  const double e0 = s.kinetic_energy();
  double drift = 0.0;
  bool touched = false;
  for (int k = 0; k < 2000000; ++k) {
    s.step();
    const bool in_contact = s.contact_force(0).norm() > 0.0;
    touched |= in_contact;
    if (zeta == 0.0)
      drift = std::max(drift, std::abs(s.kinetic_energy() + s.elastic_energy() - e0) / e0);
    if (touched && !in_contact)
      break;
  }
  const double v_rel = s.velocity(1).x() - s.velocity(0).x();
  return {v_rel / v0, drift};
}

/// Restitution of the same linear spring–dashpot with no-tension cut-off, integrated
/// independently (RK4 with a tiny step) in the indentation delta.
double reference_restitution(double zeta) {
  // m_eff delta'' = -(k delta + c delta') while the bracket is positive; units where
  // k / m_eff = 1, so c / m_eff = 2 zeta.
  double d = 0.0, v = 1.0;
  const double h = 1e-5;
  auto acc = [&](double dd, double vv) {
    const double f = dd + 2.0 * zeta * vv;
    return f > 0.0 ? -f : 0.0;
  };
  for (int k = 0; k < 10000000; ++k) {
    const double k1x = v, k1v = acc(d, v);
    const double k2x = v + 0.5 * h * k1v, k2v = acc(d + 0.5 * h * k1x, v + 0.5 * h * k1v);
    const double k3x = v + 0.5 * h * k2v, k3v = acc(d + 0.5 * h * k2x, v + 0.5 * h * k2v);
    const double k4x = v + h * k3v, k4v = acc(d + h * k3x, v + h * k3v);
    d += h / 6 * (k1x + 2 * k2x + 2 * k3x + k4x);
    v += h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
    if (d <= 0.0 && k > 10)
      break;
    if (d + 2.0 * zeta * v <= 0.0 && v < 0.0 && d > 0.0) {
      // Force released: the grains separate with the current speed.
      return -v;
    }
  }
  return -v;
}

} // namespace

TEST(Contact, UndampedCollisionConservesEnergy) {
  // Contact period 2 pi sqrt(m_eff / k): m_eff = 500 (half of 1000 kg/m), k = E L / l_c.
  const double dt = 2e-4;
  for (IntegratorType type : {IntegratorType::gear5, IntegratorType::verlet}) {
    const CollisionResult r = collide(type, 0.0, dt);
    EXPECT_NEAR(r.restitution, 1.0, 1e-4);
    EXPECT_LT(r.max_energy_drift, 1e-3);
    // Halving the step reduces the drift by the integrator's order (>= 2).
    const CollisionResult r2 = collide(type, 0.0, dt / 2);
    std::printf("drift %.3e -> %.3e, restitution %.8f\n", r.max_energy_drift, r2.max_energy_drift,
                r.restitution);
    EXPECT_LT(r2.max_energy_drift, r.max_energy_drift / 3.5);
  }
}

TEST(Contact, DampedCollisionLosesEnergyAsTheDamperSays) {
  for (double zeta : {0.05, 0.2, 0.5}) {
    const CollisionResult r = collide(IntegratorType::gear5, zeta, 5e-5);
    const double expected = reference_restitution(zeta);
    std::printf("zeta %.2f restitution %.6f reference %.6f\n", zeta, r.restitution, expected);
    EXPECT_NEAR(r.restitution, expected, 1e-3) << "zeta = " << zeta;
    EXPECT_LT(r.restitution, 1.0);
  }
}

TEST(Contact, KinematicControlReportsTheReaction) {
  // A prescribed grain pushes a free one; the prescribed grain follows its velocity exactly and
  // its reaction balances the contact force.
  const double dt = 1e-4;
  Sample s(free_parameters(1e6, 0.1, dt));
  s.add_grain(rectangle(0, 0, 1, 1), 1000);
  s.add_grain(rectangle(1.0005, -0.5, 2.0005, 1.5), 1000);
  s.prescribe_motion(0, Vec2(0.05, 0.0), 0.0);
  const Vec2 x0 = s.position(0);
  s.run(500);
  EXPECT_NEAR((s.position(0) - x0 - Vec2(0.05 * 500 * dt, 0)).norm(), 0.0, 1e-12);
  EXPECT_NEAR(s.rotation(0), 0.0, 1e-15);
  ASSERT_GT(s.contact_force(1).x(), 0.0);
  EXPECT_NEAR((s.reaction_force(0) - s.contact_force(1)).norm(), 0.0,
              1e-9 * s.contact_force(1).norm());
  s.release(0);
  EXPECT_FALSE(s.is_prescribed(0));
}
