// The boundary constraints D (affine), P (periodic) and T (minimal) of the REV material point
// (docs/method.md section 5.3) on the central REV_5 of the relaxed packing: each holds to
// round-off at the Newton equilibrium, whose interior is balanced; the reactions have the form
// each constraint implies (P: opposite on paired particles, T: affine in X); the condensed
// tangent equals central differences; at the shared source state, P and T are softer than D.
#include "common/relaxed_packing.h"
#include "rev_tangent_expect.h"

#include <Eigen/Dense>
#include <cosmic/coupling/rev_material_point.h>
#include <cstdio>
#include <gtest/gtest.h>

using namespace cosmic;
using coupling::CosseratKinematics;
using coupling::RevBoundary;
using coupling::RevMaterialPoint;
using micro::Vec2;

namespace {

class RevBoundaryConstraint : public ::testing::TestWithParam<RevBoundary> {};

} // namespace

TEST_P(RevBoundaryConstraint, HoldsToRoundOffAndTheInteriorIsBalanced) {
  const auto& p = test::relaxed_packing();
  const test::Rev5 r = test::central_rev5();
  RevMaterialPoint point(p.sample, r.basis, r.radius, test::with_boundary(GetParam()));
  for (int i = 1; i <= 3; ++i) {
    CosseratKinematics k = test::mixed_increment(p.mean_diameter);
    k.strain *= 10.0 * i;
    k.curvature *= 10.0 * i;
    const auto& res = point.evaluate(k, true);
    ASSERT_TRUE(res.converged) << to_string(GetParam()) << " increment " << i;
    EXPECT_EQ(res.path, coupling::RevSolvePath::newton);
    EXPECT_LT(point.constraint_violation(), 1e-13);
    EXPECT_LT(res.newton_residual, 1e-9);
    // Sample's own force loop: no net force or moment on a free grain.
    EXPECT_LT(res.unbalanced_force_ratio, 1e-8);
    point.commit();
  }
}

TEST_P(RevBoundaryConstraint, CondensedTangentEqualsCentralDifferences) {
  // P leaves this REV soft modes (frictionless grains freed at the boundary slide along flat
  // faces at no cost): its equilibrium after a committed increment depends on the path by
  // 0.3 % in T22, so differences there measure the predictor as well. From the source state
  // the equilibrium is unique to round-off and the tangent is checked there.
  test::expect_condensed_tangent_equals_differences(test::with_boundary(GetParam()),
                                                    GetParam() == RevBoundary::periodic);
}

INSTANTIATE_TEST_SUITE_P(All, RevBoundaryConstraint,
                         ::testing::Values(RevBoundary::affine, RevBoundary::periodic,
                                           RevBoundary::minimal),
                         [](const auto& info) { return std::string(to_string(info.param)); });

TEST(RevBoundaryReactions, PeriodicPairsCarryOppositeForcesAndMinimalOnesAreAffineInX) {
  const auto& p = test::relaxed_packing();
  const test::Rev5 r = test::central_rev5();
  CosseratKinematics k = test::mixed_increment(p.mean_diameter);
  k.strain *= 20.0;
  k.curvature *= 20.0;

  RevMaterialPoint periodic(p.sample, r.basis, r.radius,
                            test::with_boundary(RevBoundary::periodic));
  ASSERT_TRUE(periodic.evaluate(k).converged);
  ASSERT_FALSE(periodic.periodic_pairs().empty());
  const micro::Sample& sp = periodic.trial_state();
  double scale = 0;
  for (int g = 0; g < sp.size(); ++g)
    scale = std::max(scale, sp.reaction_force(g).norm());
  // A pair shares its fluctuation: one multiplier per pair and dof, with opposite signs on
  // its two particles. If no particle is held, one more multiplier per dof is common to all
  // boundary particles: the force balance of the REV sets the force ones to zero, not the
  // moment one.
  const bool held =
      periodic.boundary_particles() != 2 * static_cast<int>(periodic.periodic_pairs().size());
  for (const auto& [a, b] : periodic.periodic_pairs()) {
    EXPECT_LT((sp.reaction_force(a) + sp.reaction_force(b)).norm(), 1e-9 * scale);
    if (held) {
      EXPECT_LT(std::abs(sp.reaction_moment(a) + sp.reaction_moment(b)),
                1e-9 * scale * p.mean_diameter);
    }
    EXPECT_GT(sp.reaction_force(a).norm(), 1e-3 * scale); // the pairs do carry load
  }

  RevMaterialPoint minimal(p.sample, r.basis, r.radius, test::with_boundary(RevBoundary::minimal));
  ASSERT_TRUE(minimal.evaluate(k).converged);
  const micro::Sample& sm = minimal.trial_state();
  // Reactions f^p = lambda + Lambda (X^p - Xbar): fit by least squares, no remainder.
  std::vector<int> boundary;
  for (int g = 0; g < sm.size(); ++g)
    if (sm.is_prescribed(g))
      boundary.push_back(g);
  ASSERT_EQ(static_cast<int>(boundary.size()), minimal.boundary_particles());
  Eigen::MatrixXd A(boundary.size(), 3);
  Eigen::MatrixXd F(boundary.size(), 3);
  for (std::size_t i = 0; i < boundary.size(); ++i) {
    const int g = boundary[i];
    const Vec2 X = minimal.committed_state().position(g);
    A.row(i) << 1.0, X.x(), X.y();
    F.row(i) << sm.reaction_force(g).x(), sm.reaction_force(g).y(),
        sm.reaction_moment(g) / p.mean_diameter;
  }
  const Eigen::MatrixXd coef = A.colPivHouseholderQr().solve(F);
  EXPECT_LT((A * coef - F).norm(), 1e-8 * F.norm()) << "reactions\n" << F;
}

TEST(RevBoundaryOrdering, PeriodicAndMinimalAreSofterThanAffineAtTheSourceState) {
  const auto& p = test::relaxed_packing();
  const test::Rev5 r = test::central_rev5();
  // The tangent at zero drive: the source state is the equilibrium of all three.
  auto tangent = [&](RevBoundary b) {
    RevMaterialPoint point(p.sample, r.basis, r.radius, test::with_boundary(b));
    const auto& res = point.evaluate(CosseratKinematics{}, true);
    EXPECT_TRUE(res.condensed_tangent) << to_string(b);
    return Eigen::Matrix<double, 6, 6>(res.tangent);
  };
  const auto D = tangent(RevBoundary::affine), P = tangent(RevBoundary::periodic),
             T = tangent(RevBoundary::minimal);
  // Compression along 2, along 1, and the volumetric mode.
  for (const Eigen::Matrix<double, 4, 1>& e :
       {Eigen::Matrix<double, 4, 1>(0, 0, 0, 1), Eigen::Matrix<double, 4, 1>(1, 0, 0, 0),
        Eigen::Matrix<double, 4, 1>(1, 0, 0, 1)}) {
    const double d = e.dot(D.topLeftCorner<4, 4>() * e), pp = e.dot(P.topLeftCorner<4, 4>() * e),
                 t = e.dot(T.topLeftCorner<4, 4>() * e);
    // D satisfies the constraints of P and of T, so both are softer than D. P does not imply
    // the discrete T (its pairs are not exactly opposite), so T <= P is not a theorem: on this
    // REV it holds along 2 and volumetrically, and T exceeds P by 1.5 % along 1.
    EXPECT_GT(t, 0) << e.transpose();
    EXPECT_GT(pp, 0) << e.transpose();
    EXPECT_LE(t, d) << e.transpose() << ": T " << t << ", P " << pp << ", D " << d;
    EXPECT_LE(pp, d) << e.transpose() << ": T " << t << ", P " << pp << ", D " << d;
    std::printf("stiffness along (%g %g %g %g): T %.4g, P %.4g, D %.4g Pa\n", e(0), e(1), e(2),
                e(3), t, pp, d);
  }
}

TEST(RevBoundaryConstraint, PeriodicAndMinimalNeedTheNewtonSolver) {
  const auto& p = test::relaxed_packing();
  const test::Rev5 r = test::central_rev5();
  auto params = test::with_boundary(RevBoundary::minimal);
  params.solver = coupling::RevSolver::dynamic;
  EXPECT_THROW(RevMaterialPoint(p.sample, r.basis, r.radius, params), std::invalid_argument);
  params.boundary = RevBoundary::affine;
  EXPECT_NO_THROW(RevMaterialPoint(p.sample, r.basis, r.radius, params));
}
