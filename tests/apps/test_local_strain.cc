// The local strain of a neighbourhood of grains (apps/dem/local_strain.h): an affine motion is
// recovered exactly everywhere, a rigid rotation has no volume change to first order, and a
// slip band is seen only by the neighbourhoods that straddle it.
#include "common/synthetic_snapshot.h"
#include "local_strain.h"

#include <cmath>
#include <functional>
#include <gtest/gtest.h>

namespace {

using namespace cosmic;

micro::ContactNetworkSnapshot moved(const micro::ContactNetworkSnapshot& s,
                                    const std::function<micro::Vec2(const micro::Vec2&)>& map) {
  micro::ContactNetworkSnapshot t = s;
  for (auto& c : t.centre)
    c = map(c);
  return t;
}

TEST(LocalStrain, RecoversAnAffineMotionEverywhere) {
  const auto ref = test::grid_snapshot(20, 30);
  Eigen::Matrix2d H;
  H << 0.012, -0.03, 0.02, -0.025; // non-symmetric, dilatant and sheared
  const micro::Vec2 shift(3e-4, -2e-4);
  const auto cur = moved(ref, [&](const micro::Vec2& x) { return micro::Vec2(x + H * x + shift); });
  const double radius = 2.4e-3; // about REV_5 of these 1 mm grains
  const auto strains = apps::local_strains(ref, cur, radius);
  // Every grain at least a radius from the walls: of 20 x 30 grains of 1 mm, 16 x 26.
  EXPECT_EQ(strains.size(), 16u * 26u);
  for (const auto& s : strains) {
    EXPECT_LT((s.H - H).cwiseAbs().maxCoeff(), 1e-12) << "grain " << s.grain;
    EXPECT_NEAR(s.volumetric(), 0.012 - 0.025, 1e-12);
    // det(I + H) - 1 = 1.012 * 0.975 + 0.03 * 0.02 - 1: the trace less its second order.
    EXPECT_NEAR(s.area_change(), 1.012 * 0.975 + 0.03 * 0.02 - 1, 1e-12);
    EXPECT_NEAR(s.shear(), 2 * std::hypot(0.5 * (0.012 + 0.025), 0.5 * (-0.03 + 0.02)), 1e-12);
    EXPECT_GE(s.neighbours, 18); // 20 grid neighbours within 2.4 spacings
  }
}

TEST(LocalStrain, ARigidRotationHasNoVolumeChangeToFirstOrder) {
  const auto ref = test::grid_snapshot(20, 30);
  const double a = 1e-3, c = std::cos(a), s = std::sin(a);
  const auto cur = moved(ref, [&](const micro::Vec2& x) {
    return micro::Vec2(c * x.x() - s * x.y(), s * x.x() + c * x.y());
  });
  const auto strains = apps::local_strains(ref, cur, 2.4e-3);
  EXPECT_EQ(strains.size(), 16u * 26u);
  for (const auto& l : strains) {
    EXPECT_NEAR(l.volumetric(), 2 * (c - 1), 1e-12); // -a^2: second order
    EXPECT_NEAR(l.area_change(), 0, 1e-12);          // none at all in the area change
    EXPECT_NEAR(l.shear(), 0, 1e-12);
    EXPECT_NEAR(l.H(1, 0) - l.H(0, 1), 2 * s, 1e-12); // the skew part is the rotation
  }
}

TEST(LocalStrain, ASlipBandIsSeenOnlyWhereNeighbourhoodsStraddleIt) {
  const auto ref = test::grid_snapshot(20, 30);
  // The upper half slides by 0.4 mm to the right across y = 15 mm.
  const auto cur = moved(ref, [](const micro::Vec2& x) {
    return micro::Vec2(x.x() + (x.y() > 15e-3 ? 4e-4 : 0.0), x.y());
  });
  const double radius = 2.4e-3;
  int straddling = 0;
  for (const auto& l : apps::local_strains(ref, cur, radius)) {
    if (std::abs(l.position.y() - 15e-3) > radius) {
      EXPECT_LT(l.H.cwiseAbs().maxCoeff(), 1e-12) << "grain " << l.grain;
    } else {
      ++straddling;
      EXPECT_GT(l.shear(), 0.01) << "grain " << l.grain;
      EXPECT_NEAR(l.volumetric(), 0, 1e-12); // a slip parallel to the band changes no volume
    }
  }
  EXPECT_GT(straddling, 0);
}

TEST(LocalStrain, RefusesMismatchedSnapshotsAndAZeroRadius) {
  const auto ref = test::grid_snapshot(10, 10);
  const auto other = test::grid_snapshot(10, 11);
  EXPECT_THROW(apps::local_strains(ref, other, 2e-3), std::invalid_argument);
  EXPECT_THROW(apps::local_strains(ref, ref, 0.0), std::invalid_argument);
}

} // namespace
