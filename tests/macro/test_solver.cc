// Solver behaviour: convergence rates of the manufactured solution, and load-step cutbacks
// with a stateful model whose history must survive rejected attempts.
#include "cosmic/macro/convergence_study.h"
#include "solver_fixtures.h"

#include <cmath>
#include <gtest/gtest.h>
#include <vector>

using namespace cosmic::macro;
using namespace cosmic::macro::test_models;
namespace {
/// L2 rates of u and phi between 8 and 16 cells per side of the manufactured solution.
std::pair<double, double> manufactured_rates(unsigned int p, unsigned int q, double mu_c) {
  ConvergenceSettings settings;
  settings.law = CosseratElasticConstants{1.0, 1.0, mu_c, 1.0};
  settings.fe = FiniteElementParameters{p, q};
  settings.coarse_cells = 8;
  settings.levels = 2;
  const auto levels = run_convergence_study(MPI_COMM_WORLD, settings);
  for (const auto& l : levels)
    EXPECT_EQ(l.newton_iterations, 1u);
  EXPECT_LT(levels.back().relative_u, 1e-3);
  return {observed_rate(levels, 1, false), observed_rate(levels, 1, true)};
}
} // namespace

// Expected L2 rates (docs/macro.md): Q2/Q1 gives phi ~ 2 and u ~ 3 when u and phi are
// decoupled (mu_c = 0); with mu_c > 0 the O(h^2) error of the Q1 rotation feeds the
// displacement through the couple term 2 mu_c eps_ij phi_,j, so u drops to ~ 2; Q2/Q2 restores
// u ~ 3, phi ~ 3. All three are asserted: a wrong body couple or tangent breaks them.
TEST(MacroSolver, ManufacturedRatesQ2Q1Decoupled) {
  const auto [u, phi] = manufactured_rates(2, 1, 0.0);
  EXPECT_NEAR(u, 3.0, 0.15);
  EXPECT_NEAR(phi, 2.0, 0.15);
}

TEST(MacroSolver, ManufacturedRatesQ2Q1Coupled) {
  const auto [u, phi] = manufactured_rates(2, 1, 0.5);
  EXPECT_GT(u, 1.9);
  EXPECT_LT(u, 2.4);
  EXPECT_NEAR(phi, 2.0, 0.15);
}

TEST(MacroSolver, ManufacturedRatesQ2Q2Coupled) {
  const auto [u, phi] = manufactured_rates(2, 2, 0.5);
  EXPECT_NEAR(u, 3.0, 0.15);
  EXPECT_NEAR(phi, 3.0, 0.15);
}

TEST(MacroSolver, CutbackRecoversAndHistorySurvivesRejectedSteps) {
  CutBackRun run;
  const auto& law = run.law;
  const auto& scenario = run.scenario;
  auto& model = run.model;
  auto& problem = run.problem;
  auto& steps = run.steps;
  unsigned int total_cutbacks = 0, accepted = 0;
  double last_t = -1;
  run_load_path(problem, steps, false, [&](const LoadStepInfo& info) {
    EXPECT_TRUE(info.newton.converged);
    EXPECT_GT(info.load_factor, last_t);
    last_t = info.load_factor;
    total_cutbacks += info.cutbacks;
    ++accepted;
  });
  EXPECT_DOUBLE_EQ(last_t, 1.0);
  EXPECT_GT(total_cutbacks, 0u);
  EXPECT_GE(accepted, 4u);
  // Every committed state is an accepted one: its increment respects the limit, which it
  // would not if a rejected trial had leaked into the history.
  ASSERT_EQ(model.committed_increments.size(), accepted);
  for (const double inc : model.committed_increments)
    EXPECT_LE(inc, 0.003 + 1e-12);
  // The end state is the linear-elastic one: T22 = E' eps22.
  const double E_prime = 4 * law.mu * (law.lambda + law.mu) / (law.lambda + 2 * law.mu);
  EXPECT_NEAR(problem.boundary_reaction(BiaxialScenario::top, 1) / scenario.width(),
              E_prime * -0.01, 1e-9);
}

TEST(MacroSolver, RunStopsWhenCutbacksAreExhausted) {
  const CosseratElasticConstants law{2.0, 1.0, 0.3, 0.01};
  BiaxialScenario scenario(smooth_specimen());
  IncrementLimitedModel model(law, 0.003);
  CosseratProblem problem(MPI_COMM_WORLD, scenario, model, {2, 1}, {}, {}, 0, false);
  problem.setup();
  LoadSteppingParameters steps;
  steps.n_steps = 1;
  steps.max_cutbacks = 1; // 1/2 of the step is still too large
  unsigned int accepted = 0;
  try {
    run_load_path(problem, steps, false, [&](const LoadStepInfo&) { ++accepted; });
    FAIL() << "expected the run to stop";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("strain increment too large"), std::string::npos)
        << e.what();
  }
  EXPECT_EQ(accepted, 0u);
  EXPECT_TRUE(model.committed_increments.empty()); // nothing unconverged was committed
}
