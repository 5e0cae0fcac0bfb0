// Whole-sample properties: checkpoint -> restart is bit-identical, the thread count does not
// change results, a free packing conserves momentum.
#include "shapes.h"

#include <algorithm>
#include <cmath>
#include <cosmic/micro/sample.h>
#include <gtest/gtest.h>
#include <random>
#include <sstream>

using namespace cosmic::micro;

namespace {

/// A jostling gas of random convex grains in a box whose walls are pressure controlled.
Sample make_gas(int threads, bool walls = true, bool tangential = true) {
  SampleParameters p;
  p.contact.normal.stiffness = 1e7;
  p.contact.normal.damping_ratio = 0.1;
  p.contact.tangential.enabled = tangential;
  p.time_step = 2e-5;
  p.skin = 0.02;
  p.threads = threads;
  p.walls = walls;
  Sample s(p);
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const int nx = 12, ny = 12;
  const double h = 0.1;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const int g =
          s.add_grain(test::random_convex(rng, Vec2((i + 0.5) * h, (j + 0.5) * h), 0.04), 2000.0);
      s.set_velocity(g, Vec2(0.5 * u(rng), 0.5 * u(rng)), 5.0 * u(rng));
    }
  Walls& w = s.walls();
  w.wall[Walls::left].coordinate = 0;
  w.wall[Walls::right].coordinate = nx * h;
  w.wall[Walls::bottom].coordinate = 0;
  w.wall[Walls::top].coordinate = ny * h;
  for (auto& wall : w.wall) {
    wall.control = WallControl::pressure;
    wall.pressure = 1e4;
  }
  w.servo.max_speed = 1.0;
  return s;
}

void expect_identical(const Sample& a, const Sample& b) {
  ASSERT_EQ(a.size(), b.size());
  ASSERT_EQ(a.step_count(), b.step_count());
  for (int g = 0; g < a.size(); ++g) {
    ASSERT_EQ(a.position(g).x(), b.position(g).x()) << "grain " << g;
    ASSERT_EQ(a.position(g).y(), b.position(g).y()) << "grain " << g;
    ASSERT_EQ(a.rotation(g), b.rotation(g)) << "grain " << g;
    ASSERT_EQ(a.velocity(g).x(), b.velocity(g).x()) << "grain " << g;
  }
  for (int w = 0; w < 4; ++w)
    ASSERT_EQ(a.walls().wall[w].coordinate, b.walls().wall[w].coordinate);
}

} // namespace

TEST(Sample, GasHasContactsAndMovingWalls) {
  Sample s = make_gas(1);
  s.run(5000);
  const Diagnostics d = s.diagnostics();
  EXPECT_GT(d.grain_contacts, 10);
  EXPECT_GT(d.wall_contacts, 0);
  EXPECT_GT(s.neighbor_list().builds, 1);
  EXPECT_LT(s.walls().width(), 1.2); // the servo walls have moved in
}

TEST(Sample, CheckpointRestartIsBitIdentical) {
  Sample uninterrupted = make_gas(1);
  Sample first = make_gas(1);
  uninterrupted.run(4000);
  first.run(1500);
  std::stringstream buffer;
  first.save(buffer);
  Sample restarted = Sample::load(buffer);
  restarted.run(2500);
  expect_identical(uninterrupted, restarted);
}

TEST(Sample, TwoThreadsGiveTheSameResultAsOne) {
  Sample one = make_gas(1), two = make_gas(2);
  one.run(3000);
  two.run(3000);
  expect_identical(one, two);
}

TEST(Sample, FreeGasConservesMomentum) {
  // No walls: contact forces are internal, so total momentum and angular momentum are conserved.
  Sample s = make_gas(1, false, true);
  auto momentum = [&] {
    Vec2 p(0, 0);
    double l = 0;
    for (int g = 0; g < s.size(); ++g) {
      p += s.mass(g) * s.velocity(g);
      l += s.mass(g) * cross(s.position(g), s.velocity(g)) + s.inertia(g) * s.angular_velocity(g);
    }
    return std::make_pair(p, l);
  };
  const auto [p0, l0] = momentum();
  int contacts = 0;
  for (int k = 0; k < 3000; ++k) {
    s.step();
    contacts += s.diagnostics().grain_contacts;
  }
  ASSERT_GT(contacts, 1000); // contact-steps: the grains did collide
  const auto [p1, l1] = momentum();
  double scale = 0;
  for (int g = 0; g < s.size(); ++g)
    scale += s.mass(g) * s.velocity(g).norm();
  EXPECT_LT((p1 - p0).norm(), 1e-9 * scale);
  EXPECT_LT(std::abs(l1 - l0), 1e-9 * scale * 1.2);
}

TEST(Sample, LoadRejectsGarbage) {
  std::stringstream junk("definitely not a checkpoint");
  EXPECT_THROW(Sample::load(junk), std::runtime_error);
  Sample s = make_gas(1);
  std::stringstream buffer;
  s.save(buffer);
  const std::string full = buffer.str();
  std::stringstream truncated(full.substr(0, full.size() / 2));
  EXPECT_THROW(Sample::load(truncated), std::runtime_error);
}

TEST(Sample, BackgroundDampingDecaysFreeMotionExponentially) {
  // Two grains far apart (no contacts): dv/dt = -c v, so v(t) = v0 exp(-c t), omega alike, to
  // first order in dt (the damping acts on the predicted velocities); a prescribed grain keeps
  // its motion.
  auto error_after_unit_decay = [](double dt) {
    SampleParameters p;
    p.contact.normal.stiffness = 1e7;
    p.time_step = dt;
    p.skin = 0.02;
    Sample s(p);
    std::mt19937_64 rng(7);
    const int a = s.add_grain(test::random_convex(rng, Vec2(0, 0), 0.04), 2000.0);
    const int b = s.add_grain(test::random_convex(rng, Vec2(1, 0), 0.04), 2000.0);
    s.set_velocity(a, Vec2(0.3, -0.2), 4.0);
    s.prescribe_motion(b, Vec2(0.1, 0.0), 1.0);
    EXPECT_THROW(s.set_background_damping(-1.0), std::invalid_argument);
    const double c = 50.0; // 1/s
    s.set_background_damping(c);
    s.run(static_cast<std::int64_t>(std::lround(1.0 / (c * dt)))); // c t = 1
    const double decay = std::exp(-1.0);
    EXPECT_DOUBLE_EQ(s.velocity(b).x(), 0.1);
    EXPECT_DOUBLE_EQ(s.angular_velocity(b), 1.0);
    return std::max({std::abs(s.velocity(a).x() / (0.3 * decay) - 1),
                     std::abs(s.velocity(a).y() / (-0.2 * decay) - 1),
                     std::abs(s.angular_velocity(a) / (4.0 * decay) - 1)});
  };
  const double e1 = error_after_unit_decay(1e-5), e2 = error_after_unit_decay(0.5e-5);
  EXPECT_LT(e1, 1e-3);
  EXPECT_NEAR(e1 / e2, 2.0, 0.3) << e1 << " " << e2; // first order
}
