// Member counts of REV_5 and REV_19 on the default packing (2500 grains; building it takes
// milliseconds, no DEM run needed), and the choice of basis particles.
#include <cosmic/coupling/basis_particles.h>
#include <cosmic/coupling/homogenization.h>
#include <cosmic/micro/biaxial.h>
#include <gtest/gtest.h>

using namespace cosmic;

TEST(RevMemberCounts, DefaultPackingRev5AndRev19) {
  micro::BiaxialParameters p;
  p.threads = 1;
  const micro::BiaxialTest t(p);
  const micro::ContactNetworkSnapshot s = t.sample().snapshot();
  const double d = coupling::mean_equal_area_diameter(s);
  EXPECT_NEAR(d, t.mean_diameter(), 1e-12 * d);
  const std::vector<int> basis =
      coupling::select_basis_particles(s.centre, s.wall_position, 1500, 2.0 * d);
  EXPECT_NEAR(static_cast<double>(basis.size()), 1500, 30);
  for (int g : basis) {
    EXPECT_GE(s.centre[g].x() - s.wall_position[0], 2.0 * d);
    EXPECT_GE(s.wall_position[3] - s.centre[g].y(), 2.0 * d);
  }
  coupling::RevSet revs;
  for (int n : {5, 19})
    for (int g : basis)
      revs.add(g, 0.5 * n * d, s.centre, n);
  double sum[2] = {0, 0};
  int count[2] = {0, 0};
  for (int r = 0; r < revs.size(); ++r) {
    const int k = revs.size_tag(r) == 5 ? 0 : 1;
    sum[k] += revs.member_count(r);
    ++count[k];
  }
  const double mean5 = sum[0] / count[0], mean19 = sum[1] / count[1];
  // The seed reports about 20 and 280. A space-filling packing holds about (n d / 2)^2 pi /
  // mean grain area ~ n^2 * d^2 / <d^2> grains: 25 and 361 for equal grains, less with the size
  // spread, and REV_19 near the walls (9.5 d reach) are cut by them.
  EXPECT_GT(mean5, 17);
  EXPECT_LT(mean5, 27);
  EXPECT_GT(mean19, 240);
  EXPECT_LT(mean19, 370);
  RecordProperty("mean_members_rev5", std::to_string(mean5));
  RecordProperty("mean_members_rev19", std::to_string(mean19));
  std::printf("mean members: REV_5 %.1f, REV_19 %.1f\n", mean5, mean19);
}
