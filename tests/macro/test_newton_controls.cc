// Newton's controls on one load step (docs/macro.md): the stall rule, the progress rule, the
// viscous regularization, the line search and its full-correction fallback, the return to the
// best iterate, the limit on corrections, and the stop of a stagnating load path.
#include "solver_fixtures.h"

#include <array>
#include <cmath>
#include <gtest/gtest.h>
#include <memory>
#include <string>
#include <vector>

using namespace cosmic::macro;
using namespace cosmic::macro::test_models;

namespace {
/// Linear law whose stress jumps by +-jump I between consecutive evaluations: a response
/// with a floor of the residual (as an REV that switches between two equilibria), which
/// Newton cannot go below at any step size.
class JumpingModel : public LinearCosserat {
public:
  JumpingModel(const CosseratElasticConstants& c, double jump) : LinearCosserat(c), jump_(jump) {}
  void evaluate(const ConstitutiveInputs& in, ConstitutiveOutputs& out) override {
    LinearCosserat::evaluate(in, out);
    sign_ = -sign_;
    for (std::size_t q = 0; q < in.size(); ++q)
      for (unsigned int i = 0; i < 2; ++i)
        out.stress[q][i][i] += sign_ * jump_;
  }

private:
  double jump_, sign_ = 1;
};

NewtonResult jumping_step(double stall_residual, double jump = 1e-6,
                          unsigned int progress_iterations = 0) {
  const CosseratElasticConstants law{2.0, 1.0, 0.3, 0.01};
  BiaxialScenario scenario(smooth_specimen());
  JumpingModel model(law, jump);
  NewtonParameters newton;
  newton.stall_residual = stall_residual;
  newton.progress_iterations = progress_iterations;
  newton.line_search_steps = 0;
  CosseratProblem problem(MPI_COMM_WORLD, scenario, model, {2, 1}, newton, {}, 0, false);
  problem.setup();
  return problem.solve_step(1.0);
}
} // namespace

// The stall rule accepts a step only when the iteration has stopped reducing |R| and |R| is
// below the stated bound; it is off by default, and the step is then rejected.
TEST(MacroSolver, StalledStepIsAcceptedOnlyBelowTheStallResidual) {
  const NewtonResult strict = jumping_step(0.0);
  EXPECT_FALSE(strict.converged);
  ASSERT_GE(strict.residuals.size(), 4u);
  const double floor = strict.residuals.back();
  EXPECT_GT(floor, 1e-7); // the jump keeps |R| up: the default rule cannot converge

  const NewtonResult below = jumping_step(0.5 * floor);
  EXPECT_FALSE(below.converged);

  const NewtonResult stalled = jumping_step(4 * floor);
  EXPECT_TRUE(stalled.converged);
  EXPECT_TRUE(stalled.stalled);
  EXPECT_GE(stalled.iterations, 3u);
  EXPECT_LE(stalled.final_residual, 4 * floor);
  EXPECT_GT(stalled.final_residual, 0.5 * stalled.residuals[stalled.iterations - 2]);
}

// A step whose |R| does not fall below |R_0| / 2 within `Progress iterations` fails there (and
// would be cut back) instead of running to Max iterations: here a jump of the stress as large
// as the step's load. The rule leaves a step that converges alone.
TEST(MacroSolver, ProgressIterationsEndAStepThatDoesNotHalveItsResidual) {
  const NewtonParameters defaults;
  const NewtonResult slow = jumping_step(0.0, 1.0, 0);
  ASSERT_FALSE(slow.converged);
  ASSERT_EQ(slow.residuals.size(), defaults.max_iterations + 1);
  for (std::size_t k = 1; k < slow.residuals.size(); ++k)
    ASSERT_GT(slow.residuals[k], 0.5 * slow.residuals[0]) << k; // the jump keeps |R| up
  // The failure names where the residual is largest: an entry of the final |R|, no larger than
  // it, and a support point of the DoF.
  const std::string tag = "largest |R_i| = ";
  const std::size_t at = slow.failure.find(tag);
  ASSERT_NE(at, std::string::npos) << slow.failure;
  const double largest = std::stod(slow.failure.substr(at + tag.size()));
  EXPECT_GT(largest, 0);
  EXPECT_LE(largest, slow.final_residual * (1 + 1e-6));
  EXPECT_NE(slow.failure.find(") at ("), std::string::npos) << slow.failure;
  const NewtonResult quick = jumping_step(0.0, 1.0, 3);
  EXPECT_FALSE(quick.converged);
  EXPECT_EQ(quick.residuals.size(), 4u);
  EXPECT_NE(quick.failure.find("no progress"), std::string::npos) << quick.failure;
  const NewtonResult fine = jumping_step(0.0, 0.0, 3);
  EXPECT_TRUE(fine.converged) << fine.failure;
}

// The viscous regularization adds eta (gamma - gamma_n) / dt to the stress, dt the step's
// increment of the load factor times the final platen strain. Homogeneous compression without
// confinement then obeys, in each step, T11 = (lambda + 2 mu) g11 + lambda g22 + c (g11 - g11_n)
// = 0 and T22 = lambda g11 + (lambda + 2 mu) g22 + c (g22 - g22_n), c = eta / dt; at the
// platens' rate the viscous T22 is -eta whatever the step. A problem restarted from the nodal
// values and load factor of an accepted step continues the same path.
TEST(MacroSolver, ViscousRegularizationAddsTheRateStressOfEachStep) {
  const CosseratElasticConstants law{2.0, 1.0, 0.3, 0.01};
  const double eta = 0.05, eps_f = 0.01; // smooth_specimen: platen strain 0.02 / 2
  NewtonParameters newton;
  newton.viscosity = eta;
  newton.viscous_length = 0.1;
  const auto make = [&](BiaxialScenario& scenario, LinearCosserat& model) {
    auto p = std::make_unique<CosseratProblem>(MPI_COMM_WORLD, scenario, model,
                                               FiniteElementParameters{2, 1}, newton,
                                               LinearSolverParameters{}, 0, false);
    p->setup();
    return p;
  };
  BiaxialScenario scenario(smooth_specimen());
  LinearCosserat model(law);
  auto problem = make(scenario, model);
  const double a = law.lambda + 2 * law.mu;
  double g11 = 0, g22 = 0, t_n = 0;
  std::vector<std::array<double, 4>> halfway;
  for (const double t : {0.25, 0.5, 0.625, 1.0}) { // unequal steps
    const NewtonResult r = problem->solve_step(t);
    ASSERT_TRUE(r.converged) << r.failure;
    problem->accept_step();
    const double c = eta / ((t - t_n) * eps_f);
    const double g22_new = -eps_f * t;
    const double g11_new = (c * g11 - law.lambda * g22_new) / (a + c);
    const double T22 = law.lambda * g11_new + a * g22_new + c * (g22_new - g22);
    EXPECT_NEAR(problem->boundary_reaction(BiaxialScenario::top, 1) / scenario.width(), T22,
                1e-9 * std::abs(T22))
        << "t = " << t;
    const auto viscous = problem->viscous_stress();
    EXPECT_NEAR(viscous.mean[1][1], -eta, 1e-9 * eta);
    EXPECT_NEAR(viscous.mean[0][0], c * (g11_new - g11), 1e-9 * eta);
    EXPECT_LT(std::abs(viscous.mean[0][1]) + std::abs(viscous.mean[1][0]), 1e-9 * eta);
    EXPECT_NEAR(viscous.rms, viscous.mean.norm(), 1e-9 * eta); // homogeneous
    g11 = g11_new;
    g22 = g22_new;
    t_n = t;
    if (t == 0.5)
      halfway = problem->owned_nodal_values();
  }
  const double uninterrupted = problem->boundary_reaction(BiaxialScenario::top, 1);

  BiaxialScenario scenario2(smooth_specimen());
  LinearCosserat model2(law);
  auto restarted = make(scenario2, model2);
  restarted->set_nodal_values(halfway, 0.5);
  for (const double t : {0.625, 1.0}) {
    ASSERT_TRUE(restarted->solve_step(t).converged);
    restarted->accept_step();
  }
  EXPECT_NEAR(restarted->boundary_reaction(BiaxialScenario::top, 1), uninterrupted,
              1e-9 * std::abs(uninterrupted));

  // Without viscosity the same steps give the elastic state, T22 = E' eps22.
  BiaxialScenario scenario3(smooth_specimen());
  LinearCosserat model3(law);
  newton.viscosity = 0;
  auto elastic = make(scenario3, model3);
  for (const double t : {0.25, 1.0}) {
    ASSERT_TRUE(elastic->solve_step(t).converged);
    elastic->accept_step();
  }
  const double E_prime = 4 * law.mu * (law.lambda + law.mu) / (law.lambda + 2 * law.mu);
  EXPECT_NEAR(elastic->boundary_reaction(BiaxialScenario::top, 1) / scenario3.width(),
              -E_prime * eps_f, 1e-9 * E_prime * eps_f);
  EXPECT_EQ(elastic->viscous_stress().rms, 0.0);
}

namespace {
/// Linear law that reports a third of its stiffness as its tangent (every Newton correction is
/// three times too long) and fails where a point is stretched laterally (gamma11 > 0), as a
/// grain skeleton that cannot take tension.
class SoftTangentNoTensionModel : public LinearCosserat {
public:
  using LinearCosserat::LinearCosserat;
  void evaluate(const ConstitutiveInputs& in, ConstitutiveOutputs& out) override {
    for (std::size_t q = 0; q < in.size(); ++q)
      if (in.strain[q][0][0] > 1e-9) {
        ++failures;
        throw ConstitutiveFailure("stretched");
      }
    LinearCosserat::evaluate(in, out);
    for (std::size_t q = 0; q < in.size(); ++q) {
      out.dstress_dstrain[q] /= 3;
      out.dstress_dcurvature[q] /= 3;
      out.dcouple_dstrain[q] /= 3;
      out.dcouple_dcurvature[q] /= 3;
    }
  }
  unsigned int failures = 0;
};
} // namespace

namespace {
/// One load step of a 2 x 2 specimen with smooth held platens under the confining pressure p
/// alone (the exact state is homogeneous): its Newton result, and T22 from the platen reaction.
NewtonResult solve_confined(ConstitutiveModel& model, const NewtonParameters& newton, double p,
                            double* T22) {
  BiaxialSpecimen bp;
  bp.cells_x = 2;
  bp.cells_y = 2;
  bp.rough_platens = false;
  bp.platen_displacement = 0.0;
  bp.confining_pressure = p;
  BiaxialScenario scenario(bp);
  CosseratProblem problem(MPI_COMM_WORLD, scenario, model, {2, 1}, newton, {}, 0, false);
  problem.setup();
  const NewtonResult r = problem.solve_step(0.0);
  *T22 = problem.boundary_reaction(BiaxialScenario::top, 1) / scenario.width();
  return r;
}

/// solve_confined with the SoftTangentNoTensionModel at p = 0.1; `failures` its failures.
NewtonResult solve_soft_tangent(const CosseratElasticConstants& law, const NewtonParameters& newton,
                                double* T22, unsigned int* failures) {
  SoftTangentNoTensionModel model(law);
  const NewtonResult r = solve_confined(model, newton, 0.1, T22);
  *failures = model.failures;
  return r;
}
} // namespace

// Under the confining pressure alone (platens held), the first correction through a tangent
// three times too soft compresses the specimen three times too much, and the full second one
// stretches it: the model fails there. The line search halves that correction like one that
// raises |R|, and Newton reaches the elastic state T22 = -p lambda / (lambda + 2 mu); without
// the line search the step fails at that correction.
TEST(MacroSolver, LineSearchHalvesACorrectionAtWhichTheModelFails) {
  const CosseratElasticConstants law{2.0, 1.0, 0.3, 0.01};
  const auto solve = [&](unsigned int line_search_steps, double* T22, unsigned int* failures) {
    NewtonParameters newton;
    newton.max_iterations = 60;
    newton.line_search_steps = line_search_steps;
    return solve_soft_tangent(law, newton, T22, failures);
  };
  double T22 = 0;
  unsigned int failures = 0;
  const NewtonResult searched = solve(6, &T22, &failures);
  ASSERT_TRUE(searched.converged) << searched.failure;
  EXPECT_GE(failures, 1u);
  EXPECT_GE(searched.line_search_cuts, failures);
  const double expected = -0.1 * law.lambda / (law.lambda + 2 * law.mu);
  EXPECT_NEAR(T22, expected, 1e-6 * std::abs(expected));

  const NewtonResult full = solve(0, &T22, &failures);
  EXPECT_FALSE(full.converged);
  EXPECT_EQ(failures, 1u);
  EXPECT_NE(full.failure.find("constitutive failure in Newton iteration 2: stretched"),
            std::string::npos)
      << full.failure;
}

namespace {
/// Linear, with a tangent 1.5 times too stiff (Newton converges linearly, by 1/3 per
/// iteration, without overshooting: x = gamma11 / gamma11_star goes 2/3, 8/9, 26/27, ...
/// towards 1), and ridges of stress: T11 gains height * p for x in (from, to).
struct Ridge {
  double from, to, height;
};
class StiffTangentRidgeModel : public LinearCosserat {
public:
  StiffTangentRidgeModel(const CosseratElasticConstants& c, double gamma_star, double p,
                         std::vector<Ridge> ridges)
      : LinearCosserat(c), gamma_star_(gamma_star), p_(p), ridges_(std::move(ridges)) {}
  void evaluate(const ConstitutiveInputs& in, ConstitutiveOutputs& out) override {
    LinearCosserat::evaluate(in, out);
    for (std::size_t q = 0; q < in.size(); ++q) {
      const double x = in.strain[q][0][0] / gamma_star_;
      for (const Ridge& r : ridges_)
        if (x > r.from && x < r.to) {
          out.stress[q][0][0] += r.height * p_;
          break;
        }
      out.dstress_dstrain[q] *= 1.5;
      out.dstress_dcurvature[q] *= 1.5;
      out.dcouple_dstrain[q] *= 1.5;
      out.dcouple_dcurvature[q] *= 1.5;
    }
  }

private:
  double gamma_star_, p_;
  std::vector<Ridge> ridges_;
};
} // namespace

// Under the confining pressure alone (platens held) the exact state is homogeneous, gamma11* =
// -p / (lambda + 2 mu). Newton's second correction is one along which no halving lowers |R|
// (the model above). The smallest halving leaves the iterate on the high ridge, whose stress
// throws the next iterate far from the solution; the full fallback takes the whole
// correction, from which Newton reaches the solution in fewer iterations. Both end at the
// exact state, off the ridges.
TEST(MacroSolver, LineSearchFullFallbackTakesTheWholeCorrectionWhereNoHalvingHelps) {
  const CosseratElasticConstants law{2.0, 1.0, 0.3, 0.01};
  const double p = 0.1;
  const double gamma_star = -p / (law.lambda + 2 * law.mu);
  const auto solve = [&](bool full, double* T22) {
    // The first correction ends at x = 2/3; every halving of the second lands on the high
    // ridge, its whole correction (x = 8/9) on the low one, where |R| is 0.61 p against 0.33 p
    // before: no halving lowers |R|.
    StiffTangentRidgeModel model(law, gamma_star, p, {{0.668, 0.85, 10}, {0.88, 0.9, 0.5}});
    NewtonParameters newton;
    newton.max_iterations = 60;
    newton.line_search_full_fallback = full;
    return solve_confined(model, newton, p, T22);
  };
  const double expected = -p * law.lambda / (law.lambda + 2 * law.mu);
  double T22 = 0;
  const NewtonResult full = solve(true, &T22);
  ASSERT_TRUE(full.converged) << full.failure;
  EXPECT_NEAR(T22, expected, 1e-6 * std::abs(expected));
  EXPECT_EQ(full.line_search_cuts, NewtonParameters{}.line_search_steps);
  const NewtonResult smallest = solve(false, &T22);
  ASSERT_TRUE(smallest.converged) << smallest.failure;
  EXPECT_NEAR(T22, expected, 1e-6 * std::abs(expected));
  EXPECT_EQ(smallest.line_search_cuts, full.line_search_cuts);
  EXPECT_GT(smallest.iterations, full.iterations);
}

// Under the confining pressure alone, the iterate before the ridge is within the stall
// residual, the next one lands on the ridge and stalls above it. Without stall_to_best the
// iteration goes on from the ridge; with it, the step goes back to that iterate and accepts it
// (stalled), at its residual, within the residual's bound of the exact T22. A stall residual
// below that iterate's |R| does not accept it.
TEST(MacroSolver, StallToBestIterateAcceptsTheIterateBeforeAJump) {
  const CosseratElasticConstants law{2.0, 1.0, 0.3, 0.01};
  const double p = 0.1;
  const double gamma_star = -p / (law.lambda + 2 * law.mu);
  const auto solve = [&](bool to_best, double stall, double* T22) {
    // A ridge just short of the solution, on which the fifth iterate lands, as an REV that
    // jumps to another state close to the converged strain.
    StiffTangentRidgeModel model(law, gamma_star, p, {{0.99, 0.999, 10}});
    NewtonParameters newton;
    newton.max_iterations = 12;
    newton.line_search_steps = 0;
    newton.stall_residual = stall;
    newton.stall_to_best = to_best;
    return solve_confined(model, newton, p, T22);
  };
  double T22 = 0;
  const NewtonResult plain = solve(false, 0, &T22);
  ASSERT_GE(plain.residuals.size(), 6u);
  // The jump: the fifth iterate's |R| is far above the fourth's.
  const double before = plain.residuals[4], on_ridge = plain.residuals[5];
  ASSERT_GT(on_ridge, 10 * before);
  const double stall = 2 * before;
  const NewtonResult without = solve(false, stall, &T22);
  EXPECT_TRUE(!without.converged || without.iterations > 6) << without.iterations;
  const NewtonResult with = solve(true, stall, &T22);
  ASSERT_TRUE(with.converged) << with.failure;
  EXPECT_TRUE(with.stalled);
  EXPECT_EQ(with.final_residual, before);
  EXPECT_LE(with.iterations, 7u);
  const double expected = -p * law.lambda / (law.lambda + 2 * law.mu);
  EXPECT_NEAR(T22, expected, 0.05 * std::abs(expected));
  EXPECT_GT(std::abs(T22 - expected), 1e-9 * std::abs(expected)); // not the exact state
  const NewtonResult strict = solve(true, 0.5 * before, &T22);
  EXPECT_FALSE(strict.converged && strict.stalled && strict.final_residual == before);
}

// A correction after the first is limited to the first one's norm (Max correction ratio 1).
// Through the tangent three times too soft, the second correction is twice as long as the
// first and stretches the specimen, where the model fails (the line search then halves it).
// Limited, it ends at zero strain: the model is never asked the stretched state, and Newton
// with the line search still reaches the elastic state.
TEST(MacroSolver, MaxCorrectionRatioKeepsLaterCorrectionsWithinTheFirst) {
  const CosseratElasticConstants law{2.0, 1.0, 0.3, 0.01};
  const auto solve = [&](double ratio, double* T22, unsigned int* failures) {
    NewtonParameters newton;
    newton.max_iterations = 80;
    newton.max_correction_ratio = ratio;
    return solve_soft_tangent(law, newton, T22, failures);
  };
  const double expected = -0.1 * law.lambda / (law.lambda + 2 * law.mu);
  double T22 = 0;
  unsigned int failures = 0;
  const NewtonResult free = solve(0, &T22, &failures);
  ASSERT_TRUE(free.converged) << free.failure;
  EXPECT_GE(failures, 1u);
  EXPECT_EQ(free.limited_corrections, 0u);
  const NewtonResult limited = solve(1, &T22, &failures);
  ASSERT_TRUE(limited.converged) << limited.failure;
  EXPECT_EQ(failures, 0u);
  EXPECT_GE(limited.limited_corrections, 1u);
  EXPECT_NEAR(T22, expected, 1e-6 * std::abs(expected));
}

// A load path whose every step must be cut back to a quarter of the nominal increment: with
// a quarter counted as small, the run stops after Max small steps of them in a row, naming
// the rule, with those steps accepted; without the rule it runs through
// (CutbackRecoversAndHistorySurvivesRejectedSteps).
TEST(MacroSolver, MaxSmallStepsStopsAStagnatingLoadPath) {
  CutBackRun run;
  auto& model = run.model;
  auto& problem = run.problem;
  auto& steps = run.steps;
  steps.small_increment = 0.3;
  steps.max_small_steps = 2;
  unsigned int accepted = 0;
  double last_t = 0;
  try {
    run_load_path(problem, steps, false, [&](const LoadStepInfo& info) {
      ++accepted;
      last_t = info.load_factor;
    });
    FAIL() << "expected the run to stop";
  } catch (const LoadPathFailure& e) {
    EXPECT_NE(std::string(e.what()).find("Max small steps"), std::string::npos) << e.what();
  }
  EXPECT_EQ(accepted, 2u);
  EXPECT_LT(last_t, 1.0);
  EXPECT_EQ(model.committed_increments.size(), accepted);
}

// The count of small steps is part of the path's state: each accepted step reports it, and the
// path stopped after its first small step and resumed from the state it reported (the problem
// and the model as they were then, as a checkpoint restores them) stops one small step later,
// as the uninterrupted path does after two.
TEST(MacroSolver, MaxSmallStepsCountsOnAcrossARestart) {
  struct Stop {};
  CutBackRun run;
  run.steps.small_increment = 0.3;
  run.steps.max_small_steps = 2;
  LoadPathState after_first;
  try {
    run_load_path(run.problem, run.steps, false, [&](const LoadStepInfo& info) {
      after_first = info.state;
      throw Stop{};
    });
  } catch (const Stop&) {
  }
  EXPECT_EQ(after_first.step, 1u);
  EXPECT_EQ(after_first.small_steps, 1u);
  unsigned int accepted = 0;
  LoadPathState last;
  try {
    run_load_path(
        run.problem, run.steps, false,
        [&](const LoadStepInfo& info) {
          ++accepted;
          last = info.state;
        },
        &after_first);
    FAIL() << "expected the resumed run to stop";
  } catch (const LoadPathFailure& e) {
    EXPECT_NE(std::string(e.what()).find("Max small steps"), std::string::npos) << e.what();
  }
  EXPECT_EQ(accepted, 1u);
  EXPECT_EQ(last.small_steps, 2u);
}
