// The steady flow (steady_flow, docs/method.md 6.4): an REV that flows in an increment keeps
// flowing to its end, and answers by the flow from the predictor alone, a continuous and
// deterministic function of the kinematics; at a commit a flowing state acceptable as
// quasi-static becomes an equilibrium again. On the relaxed 200-grain packing's central REV_5
// under P, committed flowing at twice the mixed increment (rev_flow_states.h).
#include "rev_flow_states.h"

#include <algorithm>
#include <cosmic/coupling/rev_material_point.h>
#include <gtest/gtest.h>
#include <sstream>

using namespace cosmic;
using coupling::CosseratKinematics;
using coupling::RevMaterialPoint;
using coupling::RevMaterialResponse;
using test::mixed_increment;
using test::scaled;
using test::stress_difference;

namespace {

coupling::RevMaterialParameters steady(int flow_iterations) {
  coupling::RevMaterialParameters p = test::periodic();
  p.flow_iterations = flow_iterations;
  p.steady_flow = true;
  return p;
}

RevMaterialPoint loaded(const std::string& saved, const coupling::RevMaterialParameters& params) {
  const auto& p = test::relaxed_packing();
  const test::Rev5 r = test::central_rev5();
  RevMaterialPoint point(p.sample, r.basis, r.radius, params);
  std::stringstream in(saved);
  point.load(in);
  return point;
}

} // namespace

// Where Newton from the predictor finds an equilibrium, a committed flowing REV without the
// steady flow answers with it (its state jumps from the flow to an equilibrium); with it, the
// REV flows: the constraint held, the same answer whatever was asked before in the increment,
// and an answer that changes in proportion to a change of the kinematics (no jump, down to
// round-off), as its tangent (forward differences of the flow) predicts.
TEST(RevMaterialPointSteadyFlow, AFlowingRevAnswersByItsFlowAContinuousFunctionOfTheKinematics) {
  const auto& p = test::relaxed_packing();
  const CosseratKinematics k1 = mixed_increment(p.mean_diameter), k2 = scaled(k1, 2.0),
                           k3 = scaled(k1, 3.0);
  const test::FlowingState state = test::flowing_at(k1, k2);

  coupling::RevMaterialParameters jumping = steady(200);
  jumping.steady_flow = false;
  RevMaterialPoint unsteady = loaded(state.saved, jumping);
  const RevMaterialResponse equilibrium = unsteady.evaluate(k3, true);
  ASSERT_TRUE(equilibrium.converged);
  ASSERT_FALSE(equilibrium.flowing);

  RevMaterialPoint point = loaded(state.saved, steady(200));
  const RevMaterialResponse x = point.evaluate(k3, true);
  EXPECT_TRUE(x.flowing);
  EXPECT_FALSE(x.converged);
  EXPECT_EQ(x.path, coupling::RevSolvePath::flowing);
  EXPECT_LT(point.constraint_violation(), 1e-12);
  EXPECT_GT(stress_difference(x, equilibrium), 1e-6);
  // Another iterate first (a far one), then k3 again: the same answer to the bit.
  point.evaluate(scaled(k1, 6.0), true);
  EXPECT_EQ(point.evaluate(k3, true).average.stress, x.average.stress);

  // Continuity: the answer at k3 + h d changes in proportion to h.
  CosseratKinematics d;
  d.strain << 1.0, -0.3, 0.2, -0.5;
  d.curvature = micro::Vec2(0.4, 0.1) / p.mean_diameter;
  double last = 0;
  for (const double h : {1e-6, 1e-7, 1e-8}) {
    CosseratKinematics kh = k3;
    kh.strain += h * d.strain;
    kh.curvature += h * d.curvature;
    const RevMaterialResponse& y = point.evaluate(kh, true);
    const double change = stress_difference(y, x);
    EXPECT_GT(change, 0);
    // The flow's own tangent predicts the change, to 2 %.
    Eigen::Matrix<double, 6, 1> dk;
    dk << d.strain(0, 0), d.strain(0, 1), d.strain(1, 0), d.strain(1, 1), d.curvature(0),
        d.curvature(1);
    const Eigen::Matrix<double, 6, 1> predicted = x.tangent * (h * dk);
    const Eigen::Matrix<double, 6, 1> actual =
        RevMaterialPoint::components(y.average) - RevMaterialPoint::components(x.average);
    EXPECT_LT((actual.head<4>() - predicted.head<4>()).norm(), 0.02 * actual.head<4>().norm());
    if (last > 0) {
      EXPECT_LT(change, 0.2 * last);
      EXPECT_GT(change, 0.05 * last);
    }
    last = change;
  }
}

// The latch: an REV that flowed at one iterate of the increment flows at the later ones, also
// where it is in equilibrium otherwise; a revert (a cut-back step) or a commit forgets it, and
// it travels with the search memory (FE2's balance of ranks and its failed evaluations).
TEST(RevMaterialPointSteadyFlow, AnRevThatFlowedInTheIncrementFlowsToItsEnd) {
  const auto& p = test::relaxed_packing();
  const test::Rev5 r = test::central_rev5();
  const CosseratKinematics k1 = mixed_increment(p.mean_diameter), k2 = scaled(k1, 2.0);
  RevMaterialPoint point(p.sample, r.basis, r.radius, steady(200));
  const RevMaterialResponse at_k1 = point.evaluate(k1, true);
  ASSERT_TRUE(at_k1.converged);
  point.commit();
  const RevMaterialResponse static_answer = point.evaluate(k2, true);
  ASSERT_TRUE(static_answer.converged);
  EXPECT_FALSE(point.search_memory().flow_latched);

  RevMaterialPoint::SearchMemory latched = point.search_memory();
  latched.flow_latched = true;
  point.set_search_memory(latched);
  // Through the exchange of another rank: the latch is part of what an evaluation reads.
  std::stringstream input;
  point.save_evaluation_input(input);
  RevMaterialPoint remote(p.sample, r.basis, r.radius, steady(200));
  remote.load_evaluation_input(input);
  EXPECT_TRUE(remote.search_memory().flow_latched);
  const RevMaterialResponse flowed = remote.evaluate(k2, true);
  EXPECT_TRUE(flowed.flowing);
  EXPECT_TRUE(remote.search_memory().flow_latched);
  EXPECT_TRUE(flowed.tangent.allFinite());
  EXPECT_NE(flowed.tangent, at_k1.tangent); // the flow's own
  remote.revert();
  EXPECT_FALSE(remote.search_memory().flow_latched);
  EXPECT_TRUE(remote.evaluate(k2, true).converged);
  EXPECT_EQ(remote.response().average.stress, static_answer.average.stress);
  // Latched and flowing again, then committed: the next increment starts without the latch.
  remote.set_search_memory(latched);
  ASSERT_TRUE(remote.evaluate(k2, true).flowing);
  remote.commit();
  EXPECT_FALSE(remote.search_memory().flow_latched);
}

// At a commit a flowing state that has come to rest (a long flow, within the quasi-static
// tolerance and stable) is committed as a quasi-static equilibrium with its own condensed
// tangent, and answers the committed kinematics as such; a short flow, far from rest (its
// residual 3e-2 of the force scale against the tolerance of 1e-3), stays flowing. With the
// flow strain equal to the increment, both answer their committed state there.
TEST(RevMaterialPointSteadyFlow, AFlowThatComesToRestIsCommittedAsAnEquilibrium) {
  const auto& p = test::relaxed_packing();
  const CosseratKinematics k1 = mixed_increment(p.mean_diameter), k2 = scaled(k1, 2.0),
                           k3 = scaled(k1, 3.0);
  const test::FlowingState state = test::flowing_at(k1, k2);
  const double delta =
      std::max((k3.strain - k2.strain).cwiseAbs().maxCoeff(),
               (k3.curvature - k2.curvature).cwiseAbs().maxCoeff() * p.mean_diameter);
  for (const int n : {20, 2000}) {
    SCOPED_TRACE(n);
    coupling::RevMaterialParameters params = steady(n);
    params.quasi_static_tolerance = 1e-3;
    params.flow_strain = delta;
    RevMaterialPoint point = loaded(state.saved, params);
    const RevMaterialResponse x = point.evaluate(k3, true);
    ASSERT_TRUE(x.flowing);
    if (n == 2000) {
      EXPECT_LT(x.newton_residual, params.quasi_static_tolerance);
    } else {
      EXPECT_GT(x.newton_residual, params.quasi_static_tolerance);
    }
    point.commit();
    const RevMaterialResponse& again = point.evaluate(k3, true);
    EXPECT_EQ(again.average.stress, x.average.stress);
    if (n == 2000) {
      EXPECT_EQ(again.path, coupling::RevSolvePath::committed);
      EXPECT_TRUE(again.quasi_static);
      EXPECT_TRUE(again.condensed_tangent);
      EXPECT_NE(again.tangent, state.response.tangent);
    } else {
      EXPECT_TRUE(again.flowing);
      EXPECT_FALSE(again.condensed_tangent);
    }
  }
}
