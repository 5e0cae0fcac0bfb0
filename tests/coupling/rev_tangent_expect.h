#pragma once
// Shared checks of the REV material point: the central REV_5 of the relaxed packing, the mixed
// increment, and the condensed tangent against central differences.
#include "common/relaxed_packing.h"

#include <cosmic/coupling/rev_material_point.h>
#include <cosmic/micro/biaxial.h>
#include <gtest/gtest.h>

namespace cosmic::test {

struct Rev5 {
  int basis;
  double radius;
};

/// The REV parameters of the constraint tests: constraint `b`, the rim-half average.
inline coupling::RevMaterialParameters with_boundary(coupling::RevBoundary b) {
  coupling::RevMaterialParameters p;
  p.boundary = b;
  p.stress = coupling::RevStressDefinition::rim_half;
  return p;
}

/// REV_5 around the central grain of the relaxed packing.
inline Rev5 central_rev5() {
  const auto& p = relaxed_packing();
  return {micro::central_grain(p.sample), 2.5 * p.mean_diameter};
}

/// A small increment with every component of gamma and kappa.
inline coupling::CosseratKinematics mixed_increment(double d) {
  coupling::CosseratKinematics k;
  k.strain << 0.5e-4, 0.2e-4, -0.1e-4, -1e-4;
  k.curvature = micro::Vec2(1e-4, -2e-4) / d;
  return k;
}

/// Compares the condensed tangent with central differences (steps 1e-7, 1e-7 / d): per column,
/// the stress rows and the couple rows each to 1 % of the column's own size. At twice the mixed
/// increment after committing it once, or (`from_source`) at the mixed increment from the
/// source state.
inline void
expect_condensed_tangent_equals_differences(const coupling::RevMaterialParameters& params,
                                            bool from_source = false) {
  const auto components = coupling::RevMaterialPoint::components;
  const auto& p = relaxed_packing();
  const Rev5 r = central_rev5();
  coupling::RevMaterialPoint point(p.sample, r.basis, r.radius, params);
  const coupling::CosseratKinematics k = mixed_increment(p.mean_diameter);
  coupling::CosseratKinematics k2 = k;
  if (!from_source) {
    point.evaluate(k);
    point.commit();
    k2.strain *= 2;
    k2.curvature *= 2;
  }
  const auto res = point.evaluate(k2, true);
  ASSERT_TRUE(res.condensed_tangent);
  const Eigen::Matrix<double, 6, 6> C = res.tangent;
  for (int c = 0; c < 6; ++c) {
    const double h = c < 4 ? 1e-7 : 1e-7 / p.mean_diameter;
    coupling::CosseratKinematics kp = k2, km = k2;
    if (c < 4) {
      kp.strain(c / 2, c % 2) += h;
      km.strain(c / 2, c % 2) -= h;
    } else {
      kp.curvature(c - 4) += h;
      km.curvature(c - 4) -= h;
    }
    const auto rp = point.evaluate(kp);
    ASSERT_EQ(rp.path, coupling::RevSolvePath::newton);
    const Eigen::Matrix<double, 6, 1> fp = components(rp.average);
    const Eigen::Matrix<double, 6, 1> fm = components(point.evaluate(km).average);
    const Eigen::Matrix<double, 6, 1> fd = (fp - fm) / (2 * h);
    EXPECT_LT((C.col(c).head<4>() - fd.head<4>()).norm(), 1e-2 * fd.head<4>().norm())
        << "column " << c << "\ncondensed " << C.col(c).transpose() << "\ndifferences "
        << fd.transpose();
    EXPECT_LT((C.col(c).tail<2>() - fd.tail<2>()).norm(),
              1e-2 * fd.tail<2>().norm() + 1e-6 * fd.head<4>().norm() * p.mean_diameter)
        << "column " << c << "\ncondensed " << C.col(c).transpose() << "\ndifferences "
        << fd.transpose();
  }
}

} // namespace cosmic::test
