// The ellipticity of an REV's own tangent (ellipticity.h, docs/method.md §4.5) along the
// homogeneous biaxial path the FE2 specimen asks of its points before a band: eps22 imposed,
// eps11 adjusted until <T>11 keeps its confined value, the rest zero. The confined REV is
// elastic and admits no band; the same REV near its peak does, as the DEM specimen forms one.
#include "rev_flow_states.h"

#include <cmath>
#include <cosmic/coupling/ellipticity.h>
#include <gtest/gtest.h>

using namespace cosmic;

TEST(RevEllipticity, ConfinedRevIsEllipticAndLosesItPastItsPeak) {
  const auto& p = test::relaxed_packing();
  const test::Rev5 r = test::central_rev5();
  coupling::RevMaterialPoint point(p.sample, r.basis, r.radius, test::periodic());
  coupling::CosseratKinematics k;
  const coupling::RevMaterialResponse& first = point.evaluate(k, true);
  ASSERT_TRUE(first.converged);
  const double t11 = first.average.stress(0, 0);
  const double confined = coupling::ellipticity(first.tangent.topLeftCorner<4, 4>()).indicator;
  EXPECT_GT(confined, 0.1);
  point.commit();
  double peak = -first.average.stress(1, 1), peak_strain = 0, lost_at = -1;
  for (int i = 1; i <= 60; ++i) {
    k.strain(1, 1) = -0.0005 * i;
    const coupling::RevMaterialResponse* a = nullptr;
    for (int it = 0; it < 8; ++it) {
      a = &point.evaluate(k, true);
      ASSERT_TRUE(a->converged) << "increment " << i;
      const double miss = a->average.stress(0, 0) - t11;
      if (std::abs(miss) < 1e-3 * std::abs(t11))
        break;
      ASSERT_GT(a->tangent(0, 0), 0);
      k.strain(0, 0) -= miss / a->tangent(0, 0);
    }
    if (-a->average.stress(1, 1) > peak) {
      peak = -a->average.stress(1, 1);
      peak_strain = -k.strain(1, 1);
    }
    if (lost_at < 0 && coupling::ellipticity(a->tangent.topLeftCorner<4, 4>()).indicator <= 0)
      lost_at = -k.strain(1, 1);
    point.commit();
  }
  // It peaks within the path, and its tangent admits a band within it (near the peak: about
  // 0.8 % against a peak at 1.7 % for this REV; the loss may come before the peak, as for a
  // non-associated plastic law).
  EXPECT_GT(peak_strain, 0.002);
  EXPECT_LT(peak_strain, 0.025);
  EXPECT_GT(lost_at, 0.002) << "the confined REV's first increments are elastic";
  EXPECT_LT(lost_at, 0.03) << "a softening REV's tangent admits a band (peak at " << peak_strain
                           << ")";
}
