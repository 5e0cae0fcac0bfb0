// The REV material point (docs/method.md section 5) on the relaxed 200-grain packing: zero drive
// gives the source's averages, the relaxed REV is in force and moment balance, compression
// raises the pressure, trial/commit/revert keep the history, the finite-difference tangent
// predicts the response to a further increment, bad input is refused.
#include "common/relaxed_packing.h"
#include "rev_tangent_expect.h"

#include <cmath>
#include <cosmic/coupling/homogenization.h>
#include <cosmic/coupling/rev_material_point.h>
#include <cosmic/micro/biaxial.h>
#include <gtest/gtest.h>
#include <sstream>

using namespace cosmic;
using coupling::CosseratKinematics;
using coupling::RevMaterialPoint;
using coupling::RevStatus;
using micro::Vec2;

namespace {

using test::Rev5;
Rev5 rev5() {
  return test::central_rev5();
}

} // namespace

TEST(RevMaterialPoint, ZeroDriveGivesTheSourceAverages) {
  const auto& p = test::relaxed_packing();
  const Rev5 r = rev5();
  RevMaterialPoint point(p.sample, r.basis, r.radius);
  const auto& res = point.evaluate(CosseratKinematics{});
  ASSERT_TRUE(res.converged) << res.unbalanced_force_ratio;
  ASSERT_EQ(res.average.status, RevStatus::ok);

  coupling::RevSet revs;
  revs.add(r.basis, r.radius, p.snapshot.centre);
  coupling::Homogenizer h(revs);
  std::vector<coupling::RevResult> src;
  h.evaluate(p.snapshot, src);
  ASSERT_EQ(src[0].status, RevStatus::ok);
  EXPECT_EQ(point.members(), src[0].members);
  EXPECT_EQ(point.boundary_particles(), src[0].boundary_particles);
  // The source is relaxed but not exactly at rest: the interior settles a little when the
  // outside is replaced by the constraint.
  const double scale = src[0].stress.norm();
  EXPECT_GT(scale, 1e4); // confined at about 100 kPa
  EXPECT_LT((res.average.stress - src[0].stress).norm(), 0.02 * scale)
      << res.average.stress << "\nvs\n"
      << src[0].stress;
  EXPECT_NEAR(res.average.volume, src[0].volume, 1e-9 * src[0].volume);
}

TEST(RevMaterialPoint, RelaxedRevIsInForceAndMomentBalance) {
  const auto& p = test::relaxed_packing();
  const Rev5 r = rev5();
  RevMaterialPoint point(p.sample, r.basis, r.radius);
  CosseratKinematics k;
  k.strain << -2e-4, 1e-4, -0.5e-4, 1e-4;
  k.curvature = Vec2(0.02, -0.01) / p.mean_diameter;
  const auto& res = point.evaluate(k);
  ASSERT_TRUE(res.converged) << res.unbalanced_force_ratio;
  const auto& a = res.average;
  EXPECT_LT(a.force_imbalance.norm(), 1e-4 * a.boundary_force_sum);
  // Moment balance (50): <T>21 - <T>12 = -(1/V_R) sum mbar at equilibrium.
  const double asym = a.stress(1, 0) - a.stress(0, 1);
  EXPECT_NEAR(asym, -a.boundary_moment_sum / a.volume, 1e-3 * a.stress.norm());
}

TEST(RevMaterialPoint, CompressionRaisesAndExtensionLowersThePressure) {
  const auto& p = test::relaxed_packing();
  const Rev5 r = rev5();
  RevMaterialPoint point(p.sample, r.basis, r.radius);
  const double p0 = -point.evaluate(CosseratKinematics{}).average.stress.trace() / 2;
  CosseratKinematics k;
  k.strain = -1e-4 * Eigen::Matrix2d::Identity();
  const double pc = -point.evaluate(k).average.stress.trace() / 2;
  k.strain = 1e-4 * Eigen::Matrix2d::Identity();
  const double pe = -point.evaluate(k).average.stress.trace() / 2;
  EXPECT_GT(p0, 0.0);
  EXPECT_GT(pc, p0 * 1.05);
  EXPECT_LT(pe, p0 * 0.95);
}

TEST(RevMaterialPoint, RevertRepeatsTheTrialAndCommitKeepsIt) {
  const auto& p = test::relaxed_packing();
  const Rev5 r = rev5();
  RevMaterialPoint point(p.sample, r.basis, r.radius);
  CosseratKinematics k;
  k.strain << -1e-4, 2e-4, 0, 0.5e-4;
  const Eigen::Matrix2d first = point.evaluate(k).average.stress;
  point.revert();
  const Eigen::Matrix2d again = point.evaluate(k).average.stress;
  EXPECT_EQ(first, again); // the same trial from the same committed state, bit for bit
  point.commit();
  EXPECT_EQ(point.committed_kinematics().strain, k.strain);
  // No further increment: the committed state answers the same (it is already relaxed).
  const Eigen::Matrix2d held = point.evaluate(k).average.stress;
  EXPECT_LT((held - first).norm(), 1e-3 * first.norm());
  EXPECT_THROW(
      {
        RevMaterialPoint fresh(p.sample, r.basis, r.radius);
        fresh.commit();
      },
      std::logic_error);
}

// A saved committed state, loaded into an REV built from the same source, answers the next
// increment bit for bit as the original does (the checkpoint of FE2 runs); a state of
// another REV is refused.
TEST(RevMaterialPoint, SavedStateContinuesBitIdentically) {
  const auto& p = test::relaxed_packing();
  const Rev5 r = rev5();
  coupling::RevMaterialParameters params;
  params.solver = coupling::RevSolver::newton;
  RevMaterialPoint point(p.sample, r.basis, r.radius, params);
  CosseratKinematics k;
  k.strain << -2e-4, 1e-4, -0.5e-4, 1e-4;
  k.curvature = Vec2(3, -2);
  ASSERT_TRUE(point.evaluate(k).converged);
  point.commit();
  std::stringstream state(std::ios::in | std::ios::out | std::ios::binary);
  point.save(state);

  RevMaterialPoint copy(p.sample, r.basis, r.radius, params);
  copy.load(state);
  EXPECT_EQ(copy.committed_kinematics().strain, k.strain);
  // The damping of the dynamics fallback is the constructor's, not written with the grains.
  ASSERT_GT(point.committed_state().background_damping(), 0.0);
  EXPECT_EQ(copy.committed_state().background_damping(),
            point.committed_state().background_damping());
  CosseratKinematics next = k;
  next.strain(1, 1) -= 2e-4;
  const auto& a = point.evaluate(next, true);
  const auto& b = copy.evaluate(next, true);
  EXPECT_EQ(a.average.stress, b.average.stress);
  EXPECT_EQ(a.average.couple_stress, b.average.couple_stress);
  EXPECT_EQ(a.tangent, b.tangent);

  // An REV of another size (of the same basis grain) has another grain count.
  RevMaterialPoint other(p.sample, r.basis, 1.6 * r.radius, params);
  ASSERT_NE(other.members(), point.members());
  state.clear();
  state.seekg(0);
  EXPECT_THROW(other.load(state), std::runtime_error);
  std::stringstream garbage("not a state");
  EXPECT_THROW(copy.load(garbage), std::runtime_error);
}

TEST(RevMaterialPoint, TangentPredictsAFurtherIncrement) {
  const auto& p = test::relaxed_packing();
  const Rev5 r = rev5();
  RevMaterialPoint point(p.sample, r.basis, r.radius);
  CosseratKinematics k;
  k.strain << -1e-4, 0, 0, -1e-4;
  const auto& res = point.evaluate(k, true);
  ASSERT_TRUE(res.converged);
  const Eigen::Matrix<double, 6, 6> C = res.tangent;
  ASSERT_TRUE(C.allFinite());
  const Eigen::Matrix2d T0 = res.average.stress;
  point.commit();
  // A further increment of 2 strain steps in gamma22 and gamma12.
  CosseratKinematics k2 = k;
  const double d = 2e-5;
  k2.strain(1, 1) += d;
  k2.strain(0, 1) += d;
  const Eigen::Matrix2d T1 = point.evaluate(k2).average.stress;
  Eigen::Matrix<double, 6, 1> dgamma = Eigen::Matrix<double, 6, 1>::Zero();
  dgamma(3) = d;
  dgamma(1) = d;
  const Eigen::Matrix<double, 6, 1> predicted = C * dgamma;
  const Eigen::Matrix2d dT = T1 - T0;
  const Eigen::Vector4d actual(dT(0, 0), dT(0, 1), dT(1, 0), dT(1, 1));
  EXPECT_GT(actual.norm(), 0.0);
  EXPECT_LT((predicted.head<4>() - actual).norm(), 0.2 * actual.norm())
      << "predicted " << predicted.head<4>().transpose() << "\nactual    " << actual.transpose();
  // Positive direct moduli (extension along 2 lowers the compression along 2; bending).
  EXPECT_GT(C(0, 0), 0.0);
  EXPECT_GT(C(3, 3), 0.0);
  EXPECT_GT(C(4, 4), 0.0);
  EXPECT_GT(C(5, 5), 0.0);
  // Frictionless elastic contacts store energy: the tangent is symmetric (up to the
  // finite differences and the relaxation tolerance), blockwise with consistent units.
  const double s_tt = (C.topLeftCorner<4, 4>() - C.topLeftCorner<4, 4>().transpose()).norm() /
                      C.topLeftCorner<4, 4>().norm();
  const double s_mm =
      (C.bottomRightCorner<2, 2>() - C.bottomRightCorner<2, 2>().transpose()).norm() /
      C.bottomRightCorner<2, 2>().norm();
  const double s_tm = (C.topRightCorner<4, 2>() - C.bottomLeftCorner<2, 4>().transpose()).norm() /
                      (C.topRightCorner<4, 2>().norm() + 1e-30);
  EXPECT_LT(s_tt, 0.02) << C;
  EXPECT_LT(s_mm, 0.05) << C;
  EXPECT_LT(s_tm, 0.3) << C;
}

TEST(RevMaterialPoint, RefusesBadInput) {
  const auto& p = test::relaxed_packing();
  const Rev5 r = rev5();
  EXPECT_THROW(RevMaterialPoint(p.sample, -1, r.radius), std::invalid_argument);
  EXPECT_THROW(RevMaterialPoint(p.sample, p.sample.size(), r.radius), std::invalid_argument);
  EXPECT_THROW(RevMaterialPoint(p.sample, r.basis, 0.0), std::invalid_argument);
  // A radius that holds one grain: fewer than three boundary particles.
  try {
    RevMaterialPoint(p.sample, r.basis, 0.1 * p.mean_diameter);
    FAIL() << "accepted an REV of one grain";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("boundary particles"), std::string::npos) << e.what();
  }
  coupling::RevMaterialParameters bad;
  bad.ramp_steps = 0;
  try {
    RevMaterialPoint(p.sample, r.basis, r.radius, bad);
    FAIL() << "accepted ramp_steps = 0";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("ramp_steps"), std::string::npos) << e.what();
  }
}

TEST(RevMaterialPoint, BlowUpLeavesNoTrialState) {
  const auto& p = test::relaxed_packing();
  const Rev5 r = rev5();
  RevMaterialPoint point(p.sample, r.basis, r.radius);
  CosseratKinematics crush;
  crush.strain = -0.4 * Eigen::Matrix2d::Identity(); // overlaps far past the blow-up limit
  EXPECT_THROW(point.evaluate(crush), micro::BlowUp);
  EXPECT_THROW(point.commit(), std::logic_error);
  // The committed state is intact and still answers.
  EXPECT_TRUE(point.evaluate(CosseratKinematics{}).converged);
}
