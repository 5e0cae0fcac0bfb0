// The periodic cell as a Cosserat material point (cell_material_point.h, docs/method.md section
// 6.7): consolidated, it carries -p I; an evaluation ends at the trial strain exactly and
// depends only on the committed state; compressed, it stiffens within the affine bound; the
// couple stress is B kappa; commit moves the reference; a saved point answers as the original.
#include "cell_fixture.h"

#include <cmath>
#include <cosmic/coupling/cell_material_point.h>
#include <gtest/gtest.h>
#include <iostream>
#include <sstream>
#include <stdexcept>

using namespace cosmic;
using coupling::CellMaterialParameters;
using coupling::CellMaterialPoint;
using coupling::CosseratKinematics;

namespace {

const micro::PeriodicCell& consolidated() {
  return cell_fixture::consolidated_cell();
}

/// The dynamic drive (the static solver's tests are test_cell_static.cc).
CellMaterialParameters parameters() {
  CellMaterialParameters p;
  p.pressure = micro::BiaxialParameters().pressure;
  p.solver = coupling::CellSolver::dynamic;
  return p;
}

using cell_fixture::strain;

} // namespace

TEST(CellMaterialPoint, ConsolidatedItCarriesTheConfinement) {
  const micro::PeriodicCell& cell = consolidated();
  const double p = parameters().pressure;
  const Eigen::Matrix2d& T = cell.stress();
  EXPECT_NEAR(T(0, 0), -p, 0.05 * p); // one step's stress; the window's mean is within 1 %
  EXPECT_NEAR(T(1, 1), -p, 0.05 * p);
  CellMaterialPoint point(cell, parameters());
  const auto r = point.apply(CosseratKinematics{});
  EXPECT_EQ(r.steps, 5 * (parameters().min_steps + parameters().relaxation_steps));
  EXPECT_NEAR(r.stress(0, 0), -p, 0.03 * p);
  EXPECT_NEAR(r.stress(1, 1), -p, 0.03 * p);
  EXPECT_NEAR(r.stress(0, 1), 0, 0.03 * p);
  EXPECT_NEAR(r.stress(1, 0), 0, 0.03 * p);
}

TEST(CellMaterialPoint, EndsAtTheTrialStrainAndDependsOnlyOnTheCommittedState) {
  CellMaterialPoint point(consolidated(), parameters());
  const CosseratKinematics a = strain(1e-3, 2e-3, -1e-3, -3e-3), b = strain(-2e-3, 0, 0, 1e-3);
  const auto ra = point.apply(a);
  const Eigen::Matrix2d F_c = Eigen::Matrix2d::Identity() + consolidated().strain();
  const Eigen::Matrix2d F = Eigen::Matrix2d::Identity() + point.trial_cell().strain();
  EXPECT_LT((F - (Eigen::Matrix2d::Identity() + a.strain) * F_c).cwiseAbs().maxCoeff(), 1e-14);
  EXPECT_GT(point.drive_steps(a), parameters().min_steps);
  EXPECT_EQ(ra.steps, 5 * (point.drive_steps(a) + parameters().relaxation_steps)); // 4 probes
  point.apply(b);
  const auto again = point.apply(a);
  EXPECT_EQ(again.stress, ra.stress);
  EXPECT_EQ(again.tangent, ra.tangent);
  point.revert();
  EXPECT_EQ(point.apply(a).stress, ra.stress);
  // The grains' mean rotation is held: the micro-rotation is the frame's.
  EXPECT_NEAR(point.trial_cell().mean_rotation(), consolidated().mean_rotation(), 1e-12);
}

TEST(CellMaterialPoint, CompressedItStiffensWithinTheAffineBound) {
  // Steps of -0.05 % in gamma22 with gamma11 held: T22 grows more negative, each step by less
  // than the affine tangent of its start asks, and by more than nothing.
  CellMaterialParameters affine = parameters();
  affine.tangent = coupling::CellTangent::affine;
  CellMaterialPoint point(consolidated(), affine);
  Eigen::Matrix4d C = consolidated().affine_tangent();
  double T22 = point.apply(CosseratKinematics{}).stress(1, 1);
  point.commit();
  for (int s = 1; s <= 4; ++s) {
    const auto r = point.apply(strain(0, 0, 0, -5e-4 * s));
    const double dT = r.stress(1, 1) - T22, affine = -5e-4 * C(3, 3);
    EXPECT_LT(dT, 0) << "step " << s;
    EXPECT_GT(dT, 1.05 * affine) << "step " << s; // the stiff bound, within the noise
    T22 = r.stress(1, 1);
    C = r.tangent.topLeftCorner<4, 4>();
    point.commit();
  }
  EXPECT_LT(T22, -1.2 * parameters().pressure);
}

TEST(CellMaterialPoint, ItsTangentPredictsItsAnswerAndTheAffineOneIsTooStiffInSpin) {
  // From a committed state compressed by 0.3 %, the answers to a step of 2e-4 in a mixed
  // direction and to 2e-5 more, against the first one's tangent's prediction. A spin of the cell
  // against its held grains is resisted by about p (the stress's own term), the affine tangent says
  // ten times more.
  CellMaterialPoint point(consolidated(), parameters());
  const CosseratKinematics base = strain(1e-3, 0, 0, -3e-3);
  point.apply(base);
  point.commit();
  const CosseratKinematics mid = strain(1.2e-3, 1e-4, -0.5e-4, -3.2e-3),
                           next = strain(1.22e-3, 1.1e-4, -0.55e-4, -3.22e-3);
  const auto r0 = point.apply(mid), r1 = point.apply(next);
  const Eigen::Matrix4d C = r0.tangent.topLeftCorner<4, 4>();
  const Eigen::Matrix2d d = next.strain - mid.strain;
  const Eigen::Vector4d predicted = C * Eigen::Vector4d(d(0, 0), d(0, 1), d(1, 0), d(1, 1));
  const Eigen::Matrix2d change = r1.stress - r0.stress;
  const Eigen::Vector4d actual(change(0, 0), change(0, 1), change(1, 0), change(1, 1));
  EXPECT_LT((actual - predicted).norm(), 0.05 * actual.norm())
      << "actual " << actual.transpose() << ", predicted " << predicted.transpose();
  // Spin: gamma12 = -gamma21 = w, the skew stiffness (T12 - T21) / (2 w).
  const auto skew = [](const Eigen::Matrix4d& c) {
    return 0.5 * (c(1, 1) - c(1, 2) - c(2, 1) + c(2, 2));
  };
  const Eigen::Matrix4d A = point.trial_cell().affine_tangent();
  const double p = parameters().pressure;
  EXPECT_GT(skew(C), 0.2 * p);
  EXPECT_LT(skew(C), 5 * p);
  EXPECT_GT(skew(A), 5 * skew(C));
}

TEST(CellMaterialPoint, CoupleStressIsTheBendingModulusTimesTheCurvature) {
  CellMaterialPoint point(consolidated(), parameters());
  CosseratKinematics k;
  k.curvature = micro::Vec2(3.0, -2.0);
  const auto r = point.apply(k);
  const double B = parameters().bending_modulus;
  EXPECT_DOUBLE_EQ(r.couple_stress.x(), 3.0 * B);
  EXPECT_DOUBLE_EQ(r.couple_stress.y(), -2.0 * B);
  EXPECT_DOUBLE_EQ(r.tangent(4, 4), B);
  EXPECT_DOUBLE_EQ(r.tangent(5, 5), B);
  EXPECT_EQ(r.tangent(4, 0), 0.0);
  EXPECT_EQ(r.tangent(0, 4), 0.0);
  EXPECT_EQ(r.steps, 5 * (parameters().min_steps + parameters().relaxation_steps)); // no strain
}

TEST(CellMaterialPoint, CommitMovesTheReferenceAndASavedPointAnswersAsTheOriginal) {
  CellMaterialPoint point(consolidated(), parameters());
  const CosseratKinematics a = strain(0, 3e-3, 0, -2e-3), b = strain(5e-4, 5e-3, 0, -3e-3);
  point.apply(a);
  point.commit();
  EXPECT_EQ(point.drive_steps(a), parameters().min_steps);
  EXPECT_GT(point.drive_steps(b), parameters().min_steps);
  std::stringstream state;
  point.save(state);
  CellMaterialPoint copy(consolidated(), parameters());
  copy.load(state);
  EXPECT_EQ(copy.committed_kinematics().strain, a.strain);
  const auto r = point.apply(b), rc = copy.apply(b);
  EXPECT_EQ(rc.stress, r.stress);
  EXPECT_EQ(rc.steps, r.steps);
  std::stringstream junk("COSMCMP1");
  EXPECT_THROW(copy.load(junk), std::runtime_error);
}

TEST(CellMaterialPoint, RefusesBadParametersAndDrivesTooLong) {
  CellMaterialParameters p = parameters();
  p.averaged_fraction = 0;
  EXPECT_THROW(CellMaterialPoint(consolidated(), p), std::invalid_argument);
  p = parameters();
  p.inertial_number = -1;
  EXPECT_THROW(CellMaterialPoint(consolidated(), p), std::invalid_argument);
  EXPECT_THROW(coupling::cell_of_specimen_kind(micro::BiaxialParameters(), 2, 1),
               std::invalid_argument);
  p = parameters();
  p.max_steps = 100;
  CellMaterialPoint point(consolidated(), p);
  EXPECT_THROW(point.apply(strain(0, 0, 0, -0.05)), std::runtime_error);
  EXPECT_EQ(point.trial_cell().strain(), consolidated().strain()); // left as committed
}
