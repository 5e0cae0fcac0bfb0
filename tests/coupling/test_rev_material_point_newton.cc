// The REV material point's static solver (solver newton, the default; docs/method.md section 6)
// on the relaxed 200-grain packing: it equals the damped dynamics, its condensed tangent equals
// central differences, the rim-half stress removes the volume bias, and its fallbacks (the
// descent, quasi-static states, the relaxed state of the increment, the warm start) reach
// equilibrium and revert bit for bit; rattlers are regularized without changing the averages.
#include "common/relaxed_packing.h"
#include "rev_tangent_expect.h"

#include <cmath>
#include <cosmic/coupling/homogenization.h>
#include <cosmic/coupling/rev_material_point.h>
#include <cosmic/micro/biaxial.h>
#include <gtest/gtest.h>

using namespace cosmic;
using coupling::CosseratKinematics;
using coupling::RevMaterialPoint;
using coupling::RevStatus;
using micro::Vec2;
using test::Rev5;

namespace {

coupling::RevMaterialParameters dynamic_parameters() {
  coupling::RevMaterialParameters p;
  p.solver = coupling::RevSolver::dynamic;
  p.unbalanced_tolerance = 1e-8; // tight, so that the comparison measures the solvers
  return p;
}

const auto components = RevMaterialPoint::components;

/// |difference| relative to the norm of <T> (stress rows) and of <m> scaled by d (couple rows).
double relative_difference(const coupling::RevResult& a, const coupling::RevResult& b, double d) {
  const double st = (a.stress - b.stress).norm() / a.stress.norm();
  const double sm = (a.couple_stress - b.couple_stress).norm() / (a.stress.norm() * d);
  return std::max(st, sm);
}

using test::mixed_increment;

} // namespace

TEST(RevMaterialPointNewton, EqualsTheDampedDynamics) {
  const auto& p = test::relaxed_packing();
  const Rev5 r = test::central_rev5();
  RevMaterialPoint newton(p.sample, r.basis, r.radius);
  RevMaterialPoint dynamic(p.sample, r.basis, r.radius, dynamic_parameters());
  for (const CosseratKinematics& k : {CosseratKinematics{}, mixed_increment(p.mean_diameter)}) {
    const auto a = newton.evaluate(k);
    const auto b = dynamic.evaluate(k);
    ASSERT_EQ(a.path, coupling::RevSolvePath::newton);
    ASSERT_TRUE(b.converged) << b.unbalanced_force_ratio;
    EXPECT_FALSE(a.fallback);
    EXPECT_LT(a.newton_residual, 1e-9);
    EXPECT_LT(a.unbalanced_force_ratio, 1e-8); // Sample's own forces balance at the solution
    EXPECT_LT(relative_difference(a.average, b.average, p.mean_diameter), 1e-4)
        << a.average.stress << "\nvs\n"
        << b.average.stress;
    // The same grains in the same places.
    double move = 0;
    for (int g = 0; g < newton.members(); ++g)
      move = std::max(
          move, (newton.trial_state().position(g) - dynamic.trial_state().position(g)).norm());
    EXPECT_LT(move, 1e-6 * p.mean_diameter);
  }
}

TEST(RevMaterialPointNewton, CondensedTangentEqualsCentralDifferences) {
  coupling::RevMaterialParameters params;
  params.stress = coupling::RevStressDefinition::boundary;
  test::expect_condensed_tangent_equals_differences(params);
}

TEST(RevMaterialPointNewton, CondensedTangentOfTheRimHalfStressEqualsCentralDifferences) {
  coupling::RevMaterialParameters params;
  params.stress = coupling::RevStressDefinition::rim_half;
  test::expect_condensed_tangent_equals_differences(params);
}

TEST(RevMaterialPointNewton, RimHalfStressRemovesTheVolumeBias) {
  // The rim contacts counted half: the pressure of the REV moves from above the wall pressure
  // towards it, and only <T> changes.
  const auto& p = test::relaxed_packing();
  const Rev5 r = test::central_rev5();
  coupling::RevMaterialParameters rim;
  rim.stress = coupling::RevStressDefinition::rim_half;
  RevMaterialPoint seed(p.sample, r.basis, r.radius), half(p.sample, r.basis, r.radius, rim);
  const auto a = seed.evaluate(CosseratKinematics{});
  const auto b = half.evaluate(CosseratKinematics{});
  const double pa = -a.average.stress.trace() / 2, pb = -b.average.stress.trace() / 2;
  EXPECT_LT(pb, pa);
  EXPECT_GT(pb, 0.5 * pa);
  EXPECT_EQ(a.average.couple_stress, b.average.couple_stress);
  EXPECT_EQ(a.average.volume, b.average.volume);
  std::printf(
      "REV_5 pressure at zero drive: boundary formula %.1f kPa, rim contacts half %.1f kPa\n",
      pa / 1e3, pb / 1e3);
}

TEST(RevMaterialPointNewton, FallbackReachesEquilibriumAndRevertsBitIdentically) {
  const auto& p = test::relaxed_packing();
  const Rev5 r = test::central_rev5();
  // Any grain motion counts as "too far": Newton's result is refused; the continuation, which
  // has no move limit, reaches the equilibrium with a condensed tangent.
  coupling::RevMaterialParameters forced;
  forced.max_grain_move = 1e-14;
  forced.unbalanced_tolerance = 1e-8;
  const CosseratKinematics k = mixed_increment(p.mean_diameter);
  {
    RevMaterialPoint relaxed(p.sample, r.basis, r.radius, forced);
    const auto& x = relaxed.evaluate(k, true);
    EXPECT_TRUE(x.fallback);
    EXPECT_EQ(x.path, coupling::RevSolvePath::relaxed);
    EXPECT_TRUE(x.condensed_tangent);
    EXPECT_LT(x.newton_residual, 1e-9);
    EXPECT_LT(x.unbalanced_force_ratio, 1e-8);
  }
  // Without the continuation: the dynamics, whose end state cannot be polished either (the
  // move limit), and the finite-difference tangent.
  forced.relaxed_fallback = false;
  RevMaterialPoint point(p.sample, r.basis, r.radius, forced);
  const auto a = point.evaluate(k, true);
  EXPECT_TRUE(a.fallback);
  EXPECT_EQ(a.path, coupling::RevSolvePath::dynamic);
  EXPECT_TRUE(a.converged);
  EXPECT_LT(a.unbalanced_force_ratio, 1e-8);
  EXPECT_FALSE(a.condensed_tangent);
  EXPECT_GT(a.steps, 0);
  EXPECT_TRUE(a.tangent.allFinite());
  point.revert();
  const auto b = point.evaluate(k, true);
  EXPECT_EQ(a.average.stress, b.average.stress);
  EXPECT_EQ(a.average.couple_stress, b.average.couple_stress);
  EXPECT_EQ(a.tangent, b.tangent);
  // One Newton iteration is not enough from the predictor, but polishes the dynamics' state.
  coupling::RevMaterialParameters short_newton;
  short_newton.newton.max_iterations = 1;
  short_newton.relaxed_fallback = false;
  RevMaterialPoint polished(p.sample, r.basis, r.radius, short_newton);
  CosseratKinematics big = k;
  big.strain *= 20;
  const auto c = polished.evaluate(big, true);
  EXPECT_TRUE(c.fallback);
  EXPECT_EQ(c.path, coupling::RevSolvePath::dynamic_polished);
  EXPECT_LT(c.newton_residual, 1e-9);
  EXPECT_TRUE(c.condensed_tangent);
  polished.revert();
  EXPECT_EQ(polished.evaluate(big, true).average.stress, c.average.stress);
}

TEST(RevMaterialPointNewton, DescentFallbackAndQuasiStaticStates) {
  const auto& p = test::relaxed_packing();
  const Rev5 r = test::central_rev5();
  const CosseratKinematics k = mixed_increment(p.mean_diameter);
  RevMaterialPoint exact(p.sample, r.basis, r.radius);
  const coupling::RevResult ref = exact.evaluate(k, true).average;
  // Newton's result refused (any grain motion is "too far"): the descent reaches the same
  // equilibrium, and Newton polishes it; Newton tried from the descent every 20 evaluations
  // (it has no move limit there) ends it sooner at the same equilibrium.
  coupling::RevMaterialParameters forced;
  forced.max_grain_move = 1e-14;
  forced.relaxation = coupling::RevRelaxation::descent;
  int iterations[2] = {0, 0};
  for (const int interval : {forced.max_descent_iterations, 20}) {
    SCOPED_TRACE(interval);
    forced.descent_newton_interval = interval;
    RevMaterialPoint point(p.sample, r.basis, r.radius, forced);
    const auto& x = point.evaluate(k, true);
    EXPECT_EQ(x.path, coupling::RevSolvePath::relaxed);
    EXPECT_FALSE(x.quasi_static);
    EXPECT_TRUE(x.condensed_tangent);
    EXPECT_LT(x.newton_residual, 1e-9);
    EXPECT_LT(relative_difference(x.average, ref, p.mean_diameter), 1e-8);
    iterations[interval == 20] = x.newton_iterations;
  }
  EXPECT_LT(iterations[1], iterations[0]);
  forced.descent_newton_interval = forced.max_descent_iterations; // the descent alone below
  // A Newton tolerance below round-off cannot be reached: Newton cannot polish the descent's
  // state. Without the quasi-static tolerance the REV has no equilibrium; with it, the
  // descent's state is taken (it stops at 1e-3 of the tolerance), with the condensed tangent of
  // that state. Its averages are those of the equilibrium to about the tolerance.
  forced.newton.tolerance = 1e-17;
  forced.max_descent_iterations = 5000;
  forced.relaxed_fallback = true;
  forced.max_relaxation_steps = forced.ramp_steps + 1; // no dynamics to fall back on
  forced.unbalanced_tolerance = 1e-14;
  {
    RevMaterialPoint point(p.sample, r.basis, r.radius, forced);
    EXPECT_FALSE(point.evaluate(k, true).newton_converged);
  }
  for (const double tolerance : {1e-3, 1e-5}) {
    forced.quasi_static_tolerance = tolerance;
    RevMaterialPoint point(p.sample, r.basis, r.radius, forced);
    const coupling::RevMaterialResponse x = point.evaluate(k, true);
    ASSERT_TRUE(x.converged) << tolerance;
    EXPECT_TRUE(x.quasi_static);
    EXPECT_EQ(x.path, coupling::RevSolvePath::relaxed);
    EXPECT_LE(x.newton_residual, 1e-3 * tolerance);
    EXPECT_TRUE(x.condensed_tangent);
    EXPECT_TRUE(x.tangent.allFinite());
    EXPECT_LT(relative_difference(x.average, ref, p.mean_diameter), 10 * tolerance);
    point.commit();
    // Asked again at its committed kinematics (the first iteration of every macro step), the
    // REV answers with the committed state and its tangent, with no second search (which, for
    // a rearranging REV, can end elsewhere or fail), also after a save and a load.
    std::stringstream saved;
    point.save(saved);
    RevMaterialPoint restored(p.sample, r.basis, r.radius, forced);
    restored.load(saved);
    for (RevMaterialPoint* q : {&point, &restored}) {
      const auto& y = q->evaluate(k, true);
      ASSERT_TRUE(y.converged);
      EXPECT_EQ(y.path, coupling::RevSolvePath::committed);
      EXPECT_TRUE(y.quasi_static);
      EXPECT_FALSE(y.fallback);
      EXPECT_EQ(y.newton_iterations, 0);
      EXPECT_EQ(y.average.stress, x.average.stress);
      EXPECT_EQ(y.average.couple_stress, x.average.couple_stress);
      EXPECT_LE((y.tangent - x.tangent).norm(), 1e-9 * x.tangent.norm());
      q->commit();
    }
  }
  // A descent that creeps (here its residual falls by about 4.4 % per chunk of 10 evaluations,
  // less than the stall ratio's 5 %) at a state within the quasi-static tolerance stops there:
  // fewer force evaluations, a residual within the tolerance but above the 1e-3 of it the full
  // descent reaches, the averages still within the tolerance's bound. Ratio 0 is the full descent.
  {
    coupling::RevMaterialParameters creeping = forced;
    creeping.quasi_static_tolerance = 1e-3;
    creeping.descent_newton_interval = 10;
    coupling::RevMaterialResponse full, stalled;
    for (const double ratio : {0.0, 0.95}) {
      creeping.descent_stall_ratio = ratio;
      RevMaterialPoint point(p.sample, r.basis, r.radius, creeping);
      (ratio == 0 ? full : stalled) = point.evaluate(k, true);
    }
    ASSERT_TRUE(full.quasi_static);
    ASSERT_TRUE(stalled.quasi_static);
    EXPECT_LE(full.newton_residual, 1e-6);
    EXPECT_GT(stalled.newton_residual, full.newton_residual);
    EXPECT_LE(stalled.newton_residual, creeping.quasi_static_tolerance);
    EXPECT_LT(stalled.newton_iterations, full.newton_iterations);
    EXPECT_TRUE(stalled.tangent.allFinite());
    EXPECT_LT(relative_difference(stalled.average, ref, p.mean_diameter),
              10 * creeping.quasi_static_tolerance);
    creeping.descent_stall_ratio = 1.0;
    EXPECT_THROW(RevMaterialPoint(p.sample, r.basis, r.radius, creeping), std::invalid_argument);
  }
  forced.quasi_static_tolerance = -1;
  EXPECT_THROW(RevMaterialPoint(p.sample, r.basis, r.radius, forced), std::invalid_argument);
  forced.quasi_static_tolerance = 0;
  forced.descent_newton_interval = 0;
  EXPECT_THROW(RevMaterialPoint(p.sample, r.basis, r.radius, forced), std::invalid_argument);
}

// With descend_from_relaxed, an REV that relaxed in an earlier macro iteration of the
// increment and that Newton cannot take (here: any grain motion is "too far") descends from
// that relaxed state moved to the new kinematics: the same equilibrium as the descent from the
// predictor, in fewer force evaluations. A revert forgets the relaxed state.
TEST(RevMaterialPointNewton, DescentFromTheRelaxedStateOfTheIncrement) {
  const auto& p = test::relaxed_packing();
  const Rev5 r = test::central_rev5();
  const CosseratKinematics k = mixed_increment(p.mean_diameter);
  CosseratKinematics k2 = k;
  k2.strain *= 1.2;
  k2.curvature *= 1.2;
  coupling::RevMaterialParameters forced;
  forced.max_grain_move = 1e-14;
  forced.relaxation = coupling::RevRelaxation::descent;
  forced.descent_newton_interval = forced.max_descent_iterations; // the descent alone
  coupling::RevMaterialResponse from[2];
  for (const bool reuse : {false, true}) {
    forced.descend_from_relaxed = reuse;
    RevMaterialPoint point(p.sample, r.basis, r.radius, forced);
    ASSERT_EQ(point.evaluate(k, true).path, coupling::RevSolvePath::relaxed);
    from[reuse] = point.evaluate(k2, true);
    ASSERT_TRUE(from[reuse].converged) << reuse;
    EXPECT_EQ(from[reuse].path, coupling::RevSolvePath::relaxed);
    EXPECT_LT(from[reuse].newton_residual, 1e-9);
    if (reuse) { // after a revert the descent starts from the predictor again
      point.revert();
      const coupling::RevMaterialResponse again = point.evaluate(k2, true);
      EXPECT_GT(again.newton_iterations, from[1].newton_iterations);
      EXPECT_LT(relative_difference(again.average, from[0].average, p.mean_diameter), 1e-8);
    }
  }
  EXPECT_LT(relative_difference(from[1].average, from[0].average, p.mean_diameter), 1e-8);
  EXPECT_LT(from[1].newton_iterations, from[0].newton_iterations);
}

// With warm_start, a later iteration of the macro Newton (kinematics a small correction away
// from the last ones) starts Newton from the last trial equilibrium: the same equilibrium to
// round-off in fewer iterations. The committed state's path is not a warm start, and a revert
// forgets the trial state.
TEST(RevMaterialPointNewton, WarmStartFromTheLastTrialEquilibrium) {
  const auto& p = test::relaxed_packing();
  const Rev5 r = test::central_rev5();
  CosseratKinematics k = mixed_increment(p.mean_diameter); // a load step's strain, 1e-3
  k.strain *= 10;
  k.curvature *= 10;
  CosseratKinematics k2 = k;
  k2.strain *= 1.01;
  k2.curvature *= 1.01;
  coupling::RevMaterialResponse cold, warm;
  for (const bool on : {false, true}) {
    coupling::RevMaterialParameters par;
    par.warm_start = on;
    RevMaterialPoint point(p.sample, r.basis, r.radius, par);
    const coupling::RevMaterialResponse first = point.evaluate(k, true);
    ASSERT_TRUE(first.converged);
    EXPECT_FALSE(first.warm_started); // nothing of this increment yet
    (on ? warm : cold) = point.evaluate(k2, true);
    ASSERT_TRUE((on ? warm : cold).converged) << on;
    EXPECT_EQ((on ? warm : cold).warm_started, on);
    if (on) { // after a revert the REV starts from its committed state again
      point.revert();
      const coupling::RevMaterialResponse again = point.evaluate(k2, true);
      EXPECT_FALSE(again.warm_started);
      EXPECT_EQ(again.average.stress, cold.average.stress);
      EXPECT_EQ(again.newton_iterations, cold.newton_iterations);
    }
  }
  EXPECT_LT(relative_difference(warm.average, cold.average, p.mean_diameter), 1e-9);
  EXPECT_LE((warm.tangent - cold.tangent).norm(), 1e-6 * cold.tangent.norm());
  EXPECT_LT(warm.newton_iterations, cold.newton_iterations);
}

TEST(RevMaterialPointNewton, RattlersAreRegularizedWithoutChangingTheAverages) {
  // The source with the basis grain shrunk to 95 % about its centre: it touches nothing.
  const auto& p = test::relaxed_packing();
  const Rev5 r = test::central_rev5();
  micro::Sample src(p.sample.parameters());
  for (int g = 0; g < p.sample.size(); ++g) {
    const micro::PolygonView v = p.sample.world_polygon(g);
    std::vector<Vec2> poly(v.v, v.v + v.n);
    if (g == r.basis)
      for (Vec2& x : poly)
        x = p.sample.position(g) + 0.95 * (x - p.sample.position(g));
    src.add_grain(poly, p.sample.mass(g) / p.sample.area(g));
  }
  for (int g = 0; g < src.size(); ++g)
    src.set_position(g, p.sample.position(g), 0.0);
  src.walls() = p.sample.walls();
  src.evaluate_forces();
  coupling::RevMaterialParameters weak, strong;
  weak.newton.regularization = 1e-11;
  strong.newton.regularization = 1e-6;
  // Converged to round-off, so that what remains is the regularization's own effect.
  weak.newton.tolerance = strong.newton.tolerance = 5e-12;
  RevMaterialPoint a(src, r.basis, r.radius, weak), b(src, r.basis, r.radius, strong);
  const CosseratKinematics k = mixed_increment(p.mean_diameter);
  const auto ra = a.evaluate(k, true);
  const auto rb = b.evaluate(k, true);
  ASSERT_EQ(ra.path, coupling::RevSolvePath::newton)
      << ra.newton_iterations << " iterations, residual " << ra.newton_residual << ", zero modes "
      << ra.zero_modes;
  ASSERT_EQ(rb.path, coupling::RevSolvePath::newton);
  EXPECT_GE(ra.zero_modes, 3); // the rattler's x, y, theta
  EXPECT_LT(relative_difference(ra.average, rb.average, p.mean_diameter), 1e-12);
  // The tangent changes only by the regularization's order.
  EXPECT_LT((ra.tangent - rb.tangent).norm(), 1e-4 * ra.tangent.norm());
}

TEST(RevMaterialPointNewton, RefusesBadNewtonParameters) {
  const auto& p = test::relaxed_packing();
  const Rev5 r = test::central_rev5();
  const auto refused = [&](coupling::RevMaterialParameters bad, const std::string& entry) {
    try {
      RevMaterialPoint(p.sample, r.basis, r.radius, bad);
      ADD_FAILURE() << "accepted a bad " << entry;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(entry), std::string::npos) << e.what();
    }
  };
  coupling::RevMaterialParameters bad;
  bad.newton.tolerance = 0;
  refused(bad, "newton.tolerance");
  bad = {};
  bad.newton.max_iterations = 0;
  refused(bad, "newton.max_iterations");
  bad = {};
  bad.newton.regularization = -1;
  refused(bad, "newton.regularization");
  bad = {};
  bad.max_grain_move = 0;
  refused(bad, "max_grain_move");
}
