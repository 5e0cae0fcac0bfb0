// The cell-list neighbour search finds exactly the pairs an all-pairs loop finds, also for a
// grain far away from the others, and keeps contact history across rebuilds.
#include <cosmic/micro/neighbor_list.h>
#include <gtest/gtest.h>
#include <random>
#include <set>

using namespace cosmic::micro;

namespace {

std::set<std::pair<int, int>> brute_force(const std::vector<Vec2>& x, const std::vector<double>& r,
                                          double skin) {
  std::set<std::pair<int, int>> s;
  for (int i = 0; i < static_cast<int>(x.size()); ++i)
    for (int j = i + 1; j < static_cast<int>(x.size()); ++j) {
      const double range = r[i] + r[j] + skin;
      if ((x[j] - x[i]).squaredNorm() < range * range)
        s.insert({i, j});
    }
  return s;
}

} // namespace

TEST(NeighborList, EqualsAllPairsSearch) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    const int n = 50 + 40 * trial;
    std::vector<Vec2> x(n);
    std::vector<double> r(n);
    for (int g = 0; g < n; ++g) {
      x[g] = Vec2(u(rng), 2.0 * u(rng));
      r[g] = 0.01 + 0.03 * u(rng);
    }
    if (trial % 4 == 3)
      x[0] = Vec2(1e4, -3e3); // a runaway grain: the grid must not fold
    NeighborList list;
    list.skin = 0.01;
    list.build(x, r, nullptr);
    std::set<std::pair<int, int>> found;
    for (const ContactPair& p : list.pairs) {
      ASSERT_LT(p.i, p.j);
      found.insert({p.i, p.j});
    }
    EXPECT_EQ(found.size(), list.pairs.size()) << "duplicates";
    EXPECT_EQ(found, brute_force(x, r, list.skin)) << "trial " << trial;
  }
}

TEST(NeighborList, HistorySurvivesRebuildAndUpdateIsTriggeredBySkin) {
  std::vector<Vec2> x{{0, 0}, {0.1, 0}, {0.5, 0}};
  std::vector<double> r{0.05, 0.05, 0.05};
  NeighborList list;
  list.skin = 0.02;
  list.build(x, r, nullptr);
  ASSERT_EQ(list.pairs.size(), 1u);
  list.pairs[0].spring = 0.123;
  EXPECT_FALSE(list.needs_update(x, nullptr));
  x[2].x() -= 0.011; // more than half the skin
  EXPECT_TRUE(list.needs_update(x, nullptr));
  x[2].x() = 0.21;
  list.build(x, r, nullptr);
  ASSERT_EQ(list.pairs.size(), 2u);
  EXPECT_EQ(list.pairs[0].spring, 0.123); // (0, 1) kept its history
  EXPECT_EQ(list.pairs[1].spring, 0.0);   // (1, 2) is new
}
