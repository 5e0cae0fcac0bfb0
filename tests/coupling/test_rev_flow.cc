// The bounded flow of an REV without an acceptable static state (flow_iterations, docs/method.md
// 6.5), under P on the relaxed 200-grain packing. Here every static solve is made to fail
// (Newton's results are "too far", the Newton tolerance is below round-off, the descent is
// short, no substeps and no quasi-static tolerance), so that the REV flows at a small mixed
// increment whose static states are known from unforced REVs. Asserted: the flow keeps the
// periodic constraint to round-off, its residual falls as its budget grows until it ends at
// the static state the relaxation finds, it is a deterministic function of the kinematics, it
// answers with the tangent of the last accepted equilibrium, and it continues bit-identically
// after a save and a load.
#include "rev_flow_states.h"

#include <cosmic/coupling/rev_material_point.h>
#include <gtest/gtest.h>
#include <sstream>

using namespace cosmic;
using coupling::CosseratKinematics;
using coupling::RevMaterialPoint;
using coupling::RevMaterialResponse;
using test::flowing_at;
using test::FlowingState;
using test::mixed_increment;
using test::periodic;
using test::scaled;
using test::stress_difference;
using test::without_static_state;

TEST(RevMaterialPointFlow, AnRevWithoutAStaticStateAnswersWithItsBoundedFlow) {
  const auto& p = test::relaxed_packing();
  const test::Rev5 r = test::central_rev5();
  const CosseratKinematics k1 = mixed_increment(p.mean_diameter), k2 = scaled(k1, 2.0);
  // The unforced REV: the equilibrium at k1 (committed, with its condensed tangent) and at k2.
  RevMaterialPoint exact(p.sample, r.basis, r.radius, periodic());
  const RevMaterialResponse at_k1 = exact.evaluate(k1, true);
  ASSERT_TRUE(at_k1.converged);
  ASSERT_TRUE(at_k1.condensed_tangent);
  exact.commit();
  std::stringstream committed;
  exact.save(committed);
  const RevMaterialResponse at_k2 = exact.evaluate(k2, true);
  ASSERT_TRUE(at_k2.converged);
  const auto forced = [&](int flow_iterations) {
    RevMaterialPoint point(p.sample, r.basis, r.radius, without_static_state(flow_iterations));
    std::stringstream in(committed.str());
    point.load(in);
    return point;
  };

  // Without a flow budget the point has no answer (the macro step is cut back).
  {
    RevMaterialPoint failing = forced(0);
    const RevMaterialResponse& x = failing.evaluate(k2, true);
    EXPECT_FALSE(x.converged);
    EXPECT_FALSE(x.flowing);
  }
  // With one it flows from the predictor: not an equilibrium, the constraint held, the tangent
  // that of the committed equilibrium. A longer flow is nearer an equilibrium; with enough
  // evaluations it ends at the static state the relaxation (the same descent, then Newton)
  // finds. (That is another equilibrium than Newton's from the predictor: the stress differs
  // from at_k2 by 0.36 %.)
  coupling::RevMaterialParameters relaxing = periodic();
  relaxing.max_grain_move = 1e-14;
  relaxing.max_substeps = 1;
  RevMaterialPoint relaxed_point(p.sample, r.basis, r.radius, relaxing);
  {
    std::stringstream in(committed.str());
    relaxed_point.load(in);
  }
  const RevMaterialResponse relaxed = relaxed_point.evaluate(k2, true);
  ASSERT_TRUE(relaxed.converged);
  ASSERT_EQ(relaxed.path, coupling::RevSolvePath::relaxed);
  double last_residual = 0;
  for (const int n : {20, 200, 2000}) {
    SCOPED_TRACE(n);
    RevMaterialPoint point = forced(n);
    const RevMaterialResponse x = point.evaluate(k2, true);
    EXPECT_TRUE(x.flowing);
    EXPECT_FALSE(x.converged);
    EXPECT_FALSE(x.quasi_static);
    EXPECT_EQ(x.path, coupling::RevSolvePath::flowing);
    EXPECT_EQ(x.average.status, coupling::RevStatus::ok);
    EXPECT_LT(point.constraint_violation(), 1e-12);
    EXPECT_EQ(x.tangent, at_k1.tangent);
    if (n > 20) {
      EXPECT_LT(x.newton_residual, 1e-2 * last_residual);
    }
    last_residual = x.newton_residual;
    if (n == 2000) {
      EXPECT_LT(stress_difference(x, relaxed), 1e-8);
    } else {
      EXPECT_GT(stress_difference(x, relaxed), 1e-5);
    }
    // A deterministic function of the kinematics: asked again, the same answer to the bit.
    point.revert();
    EXPECT_EQ(point.evaluate(k2, true).average.stress, x.average.stress);
  }

  // A committed flowing state keeps answering with the last equilibrium's tangent, and it
  // continues bit-identically from a save and a load (the tangent is part of the state).
  RevMaterialPoint point = forced(200);
  point.evaluate(k2, true);
  point.commit();
  std::stringstream saved;
  point.save(saved);
  RevMaterialPoint restored = forced(200);
  restored.load(saved);
  const CosseratKinematics k3 = scaled(k1, 3.0);
  const RevMaterialResponse a = point.evaluate(k3, true);
  const RevMaterialResponse& b = restored.evaluate(k3, true);
  EXPECT_TRUE(a.flowing);
  EXPECT_EQ(a.tangent, at_k1.tangent);
  EXPECT_EQ(b.tangent, a.tangent);
  EXPECT_EQ(b.average.stress, a.average.stress);
  EXPECT_EQ(b.average.couple_stress, a.average.couple_stress);

  coupling::RevMaterialParameters bad = without_static_state(-1);
  EXPECT_THROW(RevMaterialPoint(p.sample, r.basis, r.radius, bad), std::invalid_argument);
}

// Flowing from the source state, before any equilibrium was accepted: there is no tangent to
// answer with (NaN), and the point fails in FE2 (dem_rev_model.h).
TEST(RevMaterialPointFlow, FromTheSourceStateThereIsNoTangent) {
  const auto& p = test::relaxed_packing();
  const test::Rev5 r = test::central_rev5();
  RevMaterialPoint point(p.sample, r.basis, r.radius, without_static_state(200));
  const RevMaterialResponse& x = point.evaluate(mixed_increment(p.mean_diameter), true);
  EXPECT_TRUE(x.flowing);
  EXPECT_FALSE(x.tangent.allFinite());
}

// An REV whose committed state flows skips the static chain: Newton from the predictor, then
// the flow, then Newton from where the flow ends. Here Newton may move no grain by more than
// 1e-6 mean diameters, so that it fails from the predictor and succeeds only from a flow long
// enough to end next to the static state: the REV is back in equilibrium, with its own
// condensed tangent, after no more evaluations than the flow and two Newton solves, and
// without substeps (substeps = 1: the increment in one).
TEST(RevMaterialPointFlow, AFlowingRevReturnsToEquilibriumByNewtonFromTheEndOfItsFlow) {
  const auto& p = test::relaxed_packing();
  const test::Rev5 r = test::central_rev5();
  const CosseratKinematics k1 = mixed_increment(p.mean_diameter), k2 = scaled(k1, 2.0),
                           k3 = scaled(k1, 3.0);
  // Committed: the equilibrium at k1, then a flowing state at k2.
  std::stringstream flowing(flowing_at(k1, k2).saved);

  coupling::RevMaterialParameters near = periodic();
  near.max_grain_move = 1e-6;
  near.flow_iterations = 2000;
  RevMaterialPoint point(p.sample, r.basis, r.radius, near);
  point.load(flowing);
  const RevMaterialResponse x = point.evaluate(k3, true);
  EXPECT_TRUE(x.converged);
  EXPECT_FALSE(x.flowing);
  EXPECT_EQ(x.path, coupling::RevSolvePath::relaxed);
  EXPECT_EQ(x.substeps, 1);
  EXPECT_TRUE(x.condensed_tangent);
  EXPECT_LT(point.constraint_violation(), 1e-12);
  EXPECT_LE(x.newton_iterations, near.flow_iterations + 2 * near.newton.max_iterations);
  point.commit();
  // Committed in equilibrium again: the committed kinematics are answered by that state.
  const RevMaterialResponse& again = point.evaluate(k3, true);
  EXPECT_EQ(again.path, coupling::RevSolvePath::committed);
  EXPECT_EQ(again.average.stress, x.average.stress);
}

// With a flow strain the flow's budget is in proportion to the increment asked: at its
// committed kinematics a flowing REV answers its committed state (so that the first iteration
// of a macro step sees the residual the last step converged to), and asked a tenth of the
// flow strain it flows a tenth of the evaluations, the same state as a flow of that budget.
TEST(RevMaterialPointFlow, WithAFlowStrainTheFlowIsInProportionToTheIncrement) {
  const auto& p = test::relaxed_packing();
  const test::Rev5 r = test::central_rev5();
  const CosseratKinematics k1 = mixed_increment(p.mean_diameter), k2 = scaled(k1, 2.0),
                           k3 = scaled(k1, 3.0);
  const FlowingState state = flowing_at(k1, k2);
  const RevMaterialResponse& committed = state.response;
  const auto load = [&](int flow_iterations, double flow_strain) {
    coupling::RevMaterialParameters params = without_static_state(flow_iterations);
    params.flow_strain = flow_strain;
    RevMaterialPoint point(p.sample, r.basis, r.radius, params);
    std::stringstream in(state.saved);
    point.load(in);
    return point;
  };
  const double delta =
      std::max((k3.strain - k2.strain).cwiseAbs().maxCoeff(),
               (k3.curvature - k2.curvature).cwiseAbs().maxCoeff() * p.mean_diameter);
  ASSERT_GT(delta, 0);

  RevMaterialPoint point = load(200, 10 * delta);
  const RevMaterialResponse at_committed = point.evaluate(k2, true);
  EXPECT_TRUE(at_committed.flowing);
  EXPECT_EQ(at_committed.average.stress, committed.average.stress);
  EXPECT_EQ(at_committed.average.couple_stress, committed.average.couple_stress);
  EXPECT_EQ(at_committed.tangent, committed.tangent);
  point.revert();
  const RevMaterialResponse tenth = point.evaluate(k3, true);
  EXPECT_TRUE(tenth.flowing);
  RevMaterialPoint twenty = load(20, 0);
  const RevMaterialResponse& fixed = twenty.evaluate(k3, true);
  EXPECT_EQ(tenth.average.stress, fixed.average.stress);
  // Without the flow strain the same REV flows its whole budget there: another state.
  RevMaterialPoint whole = load(200, 0);
  EXPECT_GT(stress_difference(whole.evaluate(k3, true), tenth), 1e-6);
  EXPECT_GT(stress_difference(whole.evaluate(k2, true), committed), 1e-6);

  coupling::RevMaterialParameters bad = without_static_state(200);
  bad.flow_strain = -1;
  EXPECT_THROW(RevMaterialPoint(p.sample, r.basis, r.radius, bad), std::invalid_argument);
}
