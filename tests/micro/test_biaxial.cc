// The biaxial test at small size: consolidation reaches rest and stays there, the side-wall servo
// holds the confining pressure during compression, and runs are reproducible.
#include "common/small_biaxial.h"

#include <algorithm>
#include <cmath>
#include <cosmic/micro/biaxial.h>
#include <cstdio>
#include <gtest/gtest.h>

using namespace cosmic::micro;
using cosmic::test::small_biaxial;

namespace {

void consolidate(BiaxialTest& t) {
  while (t.stage() == BiaxialTest::Stage::consolidation)
    t.advance();
}

} // namespace

TEST(Biaxial, ConsolidatedPackingStaysAtRest) {
  BiaxialTest t(small_biaxial());
  consolidate(t);
  const BiaxialParameters& p = t.parameters();
  const Sample& s = t.sample();
  // At the switch every wall carries p within the tolerance.
  for (int w = 0; w < 4; ++w)
    EXPECT_NEAR(s.walls().normal_force(w) / s.walls().loaded_length(w), p.pressure,
                p.consolidation_pressure_tolerance * p.pressure);
  // Hold the walls where they are and let it sit: the grains must not move.
  BiaxialTest rest = t;
  Sample& r = rest.sample();
  for (auto& w : r.walls().wall)
    w.control = WallControl::fixed;
  std::vector<Vec2> x0(r.size());
  for (int g = 0; g < r.size(); ++g)
    x0[g] = r.position(g);
  const double ke0 = r.kinetic_energy();
  r.run(5000);
  double max_move = 0;
  for (int g = 0; g < r.size(); ++g)
    max_move = std::max(max_move, (r.position(g) - x0[g]).norm());
  EXPECT_LT(max_move, 1e-3 * rest.mean_diameter());
  EXPECT_LE(r.kinetic_energy(), std::max(ke0, 1e-12));
  EXPECT_LT(r.diagnostics().unbalanced_force_ratio, p.consolidation_unbalanced_force);
}

TEST(Biaxial, SideWallsHoldTheConfiningPressure) {
  // Compression to 2 % at I = 1e-3: after the first 0.2 % the side-wall stress stays within
  // 10 % of p, and its mean within 2 %.
  BiaxialParameters p = small_biaxial(400);
  p.final_strain = 0.02;
  BiaxialTest t(p);
  consolidate(t);
  double sum = 0, worst = 0;
  int n = 0;
  while (t.stage() != BiaxialTest::Stage::done) {
    t.advance();
    if (t.sample().step_count() % 50)
      continue;
    const BiaxialResponse r = t.response();
    if (-r.eps22 < 0.002)
      continue;
    const double dev = (-r.T11 - p.pressure) / p.pressure;
    worst = std::max(worst, std::abs(dev));
    sum += dev;
    ++n;
  }
  ASSERT_GT(n, 20);
  std::printf("side-wall stress: worst deviation %.3f, mean %.4f of p\n", worst, sum / n);
  EXPECT_LT(worst, 0.10);
  EXPECT_LT(std::abs(sum / n), 0.02);
  // And the specimen really was compressed and resisted.
  EXPECT_LT(t.response().T22, -1.5 * p.pressure);
}

TEST(Biaxial, SameSeedSameResultOtherSeedOtherResult) {
  auto run = [](std::uint64_t seed, int threads) {
    BiaxialParameters p = small_biaxial();
    p.seed = seed;
    p.threads = threads;
    p.final_strain = 0.002;
    BiaxialTest t(p);
    while (t.stage() != BiaxialTest::Stage::done)
      t.advance();
    return t.response();
  };
  const BiaxialResponse a = run(3, 1), b = run(3, 2), c = run(4, 1);
  EXPECT_EQ(a.step, b.step);
  EXPECT_EQ(a.T22, b.T22); // bitwise, also across thread counts
  EXPECT_EQ(a.eps11, b.eps11);
  EXPECT_NE(a.T22, c.T22);
}
