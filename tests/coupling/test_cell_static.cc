// The periodic cell's static solver as a material point (cell_material_point.h, CellSolver::
// static_equilibrium, docs/method.md section 6.7): consolidated it carries -p I; its answer is
// the dynamic drive's relaxed one; its condensed tangent is the derivative of its answers and
// predicts the next step; the mean rotation stays held; the answer depends only on the committed
// state; a rearranging cell falls back to the dynamics.
#include "cell_fixture.h"

#include <cmath>
#include <cosmic/coupling/cell_material_point.h>
#include <gtest/gtest.h>
#include <sstream>

using namespace cosmic;
using coupling::CellMaterialParameters;
using coupling::CellMaterialPoint;
using coupling::CellSolver;
using coupling::CosseratKinematics;

namespace {

const micro::PeriodicCell& consolidated() {
  return cell_fixture::consolidated_cell();
}

CellMaterialParameters parameters(CellSolver solver) {
  CellMaterialParameters p;
  p.pressure = micro::BiaxialParameters().pressure;
  p.solver = solver;
  return p;
}

using cell_fixture::strain;

Eigen::Vector4d flat(const Eigen::Matrix2d& T) {
  return {T(0, 0), T(0, 1), T(1, 0), T(1, 1)};
}

} // namespace

TEST(CellStatic, ConsolidatedItCarriesTheConfinementAtRest) {
  CellMaterialPoint point(consolidated(), parameters(CellSolver::static_equilibrium));
  const double p = parameters(CellSolver::static_equilibrium).pressure;
  const auto r = point.apply(CosseratKinematics{});
  EXPECT_EQ(r.fallback, 0);
  EXPECT_EQ(r.steps, 0); // no DEM step
  EXPECT_NEAR(r.stress(0, 0), -p, 0.03 * p);
  EXPECT_NEAR(r.stress(1, 1), -p, 0.03 * p);
  EXPECT_NEAR(r.stress(0, 1), 0, 0.03 * p);
  EXPECT_NEAR(r.stress(1, 0), 0, 0.03 * p);
  // At rest: no velocity, and the stress is the committed one exactly.
  EXPECT_EQ(point.trial_cell().kinetic_energy(), 0.0);
  EXPECT_LT((r.stress - point.committed_cell().stress()).cwiseAbs().maxCoeff(), 1e-9 * p);
}

TEST(CellStatic, ItsAnswerIsTheRelaxedDynamicOne) {
  // Compressed by 0.2 % and sheared by 0.1 %, before any rearrangement: the dynamic drive's
  // relaxed answer (its mean over the relaxation's second half) and the static equilibrium.
  const CosseratKinematics k = strain(0.5e-3, 1e-3, 0, -2e-3);
  CellMaterialPoint dynamic(consolidated(), parameters(CellSolver::dynamic));
  CellMaterialParameters slow = parameters(CellSolver::dynamic);
  slow.relaxation_steps = 2000;
  CellMaterialPoint relaxed(consolidated(), slow);
  CellMaterialPoint still(consolidated(), parameters(CellSolver::static_equilibrium));
  const auto rs = still.apply(k, false);
  const auto rr = relaxed.apply(k, false);
  EXPECT_EQ(rs.fallback, 0);
  const double p = parameters(CellSolver::static_equilibrium).pressure;
  const Eigen::Matrix2d change = rr.stress - dynamic.apply(CosseratKinematics{}, false).stress;
  const auto rd = dynamic.apply(k, false);
  // The stress change from rest is several p / 10. The two answers agree within 1e-4 p
  // (measured 1.3e-6 p; the default relaxation of 200 steps is 2e-4 p off).
  EXPECT_GT(change.norm(), 0.2 * p);
  EXPECT_LT((rs.stress - rr.stress).cwiseAbs().maxCoeff(), 1e-4 * p);
  EXPECT_LT((rs.stress - rd.stress).cwiseAbs().maxCoeff(), 1e-3 * p);
  // The grains' mean rotation is held, the cell ends on the trial F.
  EXPECT_NEAR(still.trial_cell().mean_rotation(), consolidated().mean_rotation(), 1e-12);
  const Eigen::Matrix2d F_c = Eigen::Matrix2d::Identity() + consolidated().strain();
  const Eigen::Matrix2d F = Eigen::Matrix2d::Identity() + still.trial_cell().strain();
  EXPECT_LT((F - (Eigen::Matrix2d::Identity() + k.strain) * F_c).cwiseAbs().maxCoeff(), 1e-14);
}

TEST(CellStatic, ItsTangentIsTheDerivativeOfItsAnswers) {
  // A point whose reference F_c is not symmetric (the consolidated cell sheared by 0.2 %), so
  // that the chain dF = dgamma F_c is told from F_c dgamma and from its transpose.
  micro::PeriodicCell sheared = consolidated();
  Eigen::Matrix2d A = Eigen::Matrix2d::Identity();
  A(0, 1) = 2e-3;
  sheared.deform_affinely(A);
  sheared.stop();
  const CosseratKinematics k = strain(0.5e-3, 1e-3, -0.5e-3, -2e-3);
  CellMaterialParameters prm = parameters(CellSolver::static_equilibrium);
  prm.static_tolerance = 1e-11;
  CellMaterialPoint point(sheared, prm);
  const auto r = point.apply(k);
  ASSERT_EQ(r.fallback, 0);
  const Eigen::Matrix4d C = r.tangent.topLeftCorner<4, 4>();
  const double h = 1e-7;
  for (int c = 0; c < 4; ++c) {
    CosseratKinematics kp = k, km = k;
    kp.strain(c / 2, c % 2) += h;
    km.strain(c / 2, c % 2) -= h;
    const Eigen::Vector4d fd =
        (flat(point.apply(kp, false).stress) - flat(point.apply(km, false).stress)) / (2 * h);
    // Each column to 1e-3 of its own size (the spin's columns are a tenth of the normal ones).
    EXPECT_LT((fd - C.col(c)).norm(), 1e-3 * C.col(c).norm())
        << "column " << c << ": " << fd.transpose() << " against " << C.col(c).transpose();
  }
  EXPECT_GT(C(3, 3), 0); // dT22/dgamma22 > 0: compression is resisted
  // The answer depends only on the committed state: again after other trials, bit for bit.
  point.apply(strain(-1e-3, 0, 0, 1e-3));
  const auto again = point.apply(k);
  EXPECT_EQ(again.stress, r.stress);
  EXPECT_EQ(again.tangent, r.tangent);
}

TEST(CellStatic, ItsTangentPredictsTheNextStep) {
  // Committed at a compression of 0.2 %, then a further 1e-4 along a mixed direction.
  CellMaterialPoint point(consolidated(), parameters(CellSolver::static_equilibrium));
  const CosseratKinematics k = strain(0.5e-3, 0, 0, -2e-3);
  const auto r0 = point.apply(k);
  point.commit();
  const Eigen::Vector4d d(0.3e-4, 0.5e-4, -0.2e-4, -1e-4);
  CosseratKinematics k1 = k;
  k1.strain += Eigen::Map<const Eigen::Matrix2d>(d.data()).transpose();
  const auto r1 = point.apply(k1, false);
  ASSERT_EQ(r1.fallback, 0);
  const Eigen::Vector4d predicted = r0.tangent.topLeftCorner<4, 4>() * d;
  const Eigen::Vector4d actual = flat(r1.stress) - flat(r0.stress);
  EXPECT_LT((predicted - actual).norm(), 0.05 * actual.norm())
      << predicted.transpose() << " against " << actual.transpose();
}

TEST(CellStatic, ASavedPointAnswersAsTheOriginal) {
  // The committed equilibrium and its derivative (the next solve's predictor) are saved: a
  // restarted point answers bit for bit as the original.
  CellMaterialPoint point(consolidated(), parameters(CellSolver::static_equilibrium));
  point.apply(strain(0, 3e-3, 0, -2e-3));
  point.commit();
  std::stringstream state;
  point.save(state);
  CellMaterialPoint copy(consolidated(), parameters(CellSolver::static_equilibrium));
  copy.load(state);
  const CosseratKinematics b = strain(5e-4, 3.5e-3, 0, -2.5e-3);
  const auto r = point.apply(b), rc = copy.apply(b);
  EXPECT_EQ(r.fallback, 0);
  EXPECT_EQ(rc.stress, r.stress);
  EXPECT_EQ(rc.tangent, r.tangent);
  EXPECT_EQ(rc.newton_iterations, r.newton_iterations);
}

TEST(CellStatic, ARearrangingCellFallsBackToTheDynamics) {
  // Sheared by 3 % in one step from rest, the cell rearranges: Newton from the affine map finds
  // no stable equilibrium, and the dynamic drive answers (settled by Newton where it can be).
  CellMaterialPoint point(consolidated(), parameters(CellSolver::static_equilibrium));
  const CosseratKinematics k = strain(0, 0.03, 0.03, 0);
  const auto r = point.apply(k);
  EXPECT_GE(r.fallback, 1);
  EXPECT_GT(r.steps, 0);
  EXPECT_TRUE(r.stress.allFinite());
  EXPECT_TRUE(r.tangent.allFinite());
  EXPECT_NEAR(point.trial_cell().mean_rotation(), consolidated().mean_rotation(), 1e-10);
  // Its answer is the dynamic point's where that cannot be settled, else the equilibrium at
  // the drive's end: within the drive's relaxation of it.
  CellMaterialPoint dynamic(consolidated(), parameters(CellSolver::dynamic));
  const auto rd = dynamic.apply(k, false);
  const double p = parameters(CellSolver::dynamic).pressure;
  EXPECT_LT((r.stress - rd.stress).cwiseAbs().maxCoeff(), 0.02 * p);
}
