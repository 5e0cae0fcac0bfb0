// The extrapolated predictor of a load step (NewtonParameters::extrapolate, docs/macro.md):
// exact on a linear proportional path, carrying the viscous stress into the step, left for the
// constant start where the model cannot answer it, and restored with the last step's increment.
#include "cosmic/macro/biaxial_scenario.h"
#include "cosmic/macro/cosserat_problem.h"
#include "cosmic/macro/linear_cosserat.h"
#include "small_specimen.h"

#include <cmath>
#include <gtest/gtest.h>
#include <memory>
#include <vector>

using namespace cosmic::macro;

namespace {
const CosseratElasticConstants law{2.0, 1.0, 0.3, 0.01};

/// Rough platens, side faces under a pressure: a non-homogeneous field, affine in the
/// load factor for a linear law (the pressure acts at every t, the platen moves with t).
BiaxialSpecimen confined_specimen() {
  return fixtures::small_specimen(true);
}

struct PathRun {
  BiaxialScenario scenario{confined_specimen()};
  std::unique_ptr<LinearCosserat> model;
  std::unique_ptr<CosseratProblem> problem;
  PathRun(const NewtonParameters& newton, std::unique_ptr<LinearCosserat> m) : model(std::move(m)) {
    problem = std::make_unique<CosseratProblem>(MPI_COMM_WORLD, scenario, *model,
                                                FiniteElementParameters{2, 1}, newton,
                                                LinearSolverParameters{}, 0, false);
    problem->setup();
  }
  NewtonResult step(double t) {
    NewtonResult r = problem->solve_step(t);
    EXPECT_TRUE(r.converged) << "t = " << t << ": " << r.failure;
    if (r.converged)
      problem->accept_step();
    return r;
  }
  double platen_force() const { return problem->boundary_reaction(BiaxialScenario::top, 1); }
};

NewtonParameters with_predictor(bool extrapolate) {
  NewtonParameters newton;
  newton.absolute_residual = 1e-11;
  newton.extrapolate = extrapolate;
  return newton;
}

/// Linear law that, once armed, fails its next evaluation at a strain other than the
/// committed one: an REV that cannot answer a state far from its last equilibrium.
class FailsOnceModel : public LinearCosserat {
public:
  using LinearCosserat::LinearCosserat;
  void initialize(std::size_t n) override { committed_.assign(n, Tensor<2, 2>()); }
  void evaluate(const ConstitutiveInputs& in, ConstitutiveOutputs& out) override {
    bool moved = false;
    for (std::size_t q = 0; q < in.size(); ++q)
      moved = moved || (in.strain[q] - committed_[q]).norm() > 1e-12;
    if (moved && armed) {
      armed = false;
      ++failures;
      throw ConstitutiveFailure("armed");
    }
    trial_ = in.strain;
    LinearCosserat::evaluate(in, out);
  }
  void commit() override { committed_ = trial_; }
  void revert() override { trial_ = committed_; }
  bool armed = false;
  unsigned int failures = 0;

private:
  std::vector<Tensor<2, 2>> committed_, trial_;
};
} // namespace

// For a linear law under the constant pressure and the platen's proportional motion, u(t) is
// affine in t: from the third step on (the first has no increment before it, the second the
// pressure's) the extrapolated start is the solution, and the step converges without a
// tangent solve, at the constant-predictor run's state.
TEST(MacroPredictor, ExtrapolationIsExactOnALinearProportionalPath) {
  PathRun constant(with_predictor(false), std::make_unique<LinearCosserat>(law));
  PathRun extrapolated(with_predictor(true), std::make_unique<LinearCosserat>(law));
  const std::vector<double> loads{0.0, 0.25, 0.5, 0.625, 1.0}; // unequal steps
  for (std::size_t i = 0; i < loads.size(); ++i) {
    const NewtonResult c = constant.step(loads[i]);
    const NewtonResult e = extrapolated.step(loads[i]);
    EXPECT_FALSE(c.extrapolated);
    EXPECT_EQ(e.extrapolated, i >= 2) << "t = " << loads[i];
    if (i >= 2) {
      EXPECT_EQ(e.iterations, 0u) << "t = " << loads[i];
      EXPECT_GE(c.iterations, 1u);
      EXPECT_LT(e.residuals.front(), 1e-9 * e.initial_residual);
    }
    EXPECT_NEAR(extrapolated.platen_force(), constant.platen_force(),
                1e-9 * std::abs(constant.platen_force()))
        << "t = " << loads[i];
  }
}

// With the viscous regularization the constant start has no viscous stress (gamma = gamma_n),
// the extrapolated one has the last step's: its |R| is a fraction of |R_0|, and the converged
// states agree to the Newton tolerance.
TEST(MacroPredictor, TheExtrapolatedStartCarriesTheViscousStress) {
  NewtonParameters c = with_predictor(false), e = with_predictor(true);
  c.viscosity = e.viscosity = 0.05;
  c.viscous_length = e.viscous_length = 0.1;
  PathRun constant(c, std::make_unique<LinearCosserat>(law));
  PathRun extrapolated(e, std::make_unique<LinearCosserat>(law));
  for (const double t : {0.0, 0.1, 0.2, 0.3, 0.4}) {
    const NewtonResult rc = constant.step(t);
    const NewtonResult re = extrapolated.step(t);
    if (t >= 0.2) {
      ASSERT_TRUE(re.extrapolated);
      EXPECT_NEAR(re.initial_residual, rc.initial_residual, 1e-9 * rc.initial_residual);
      EXPECT_LT(re.residuals.front(), 0.05 * re.initial_residual) << "t = " << t;
      EXPECT_LE(re.iterations, rc.iterations);
    }
    EXPECT_NEAR(extrapolated.platen_force(), constant.platen_force(),
                1e-8 * std::abs(constant.platen_force()));
  }
}

// A model that cannot answer the extrapolated start fails nothing: the step goes back to the
// constant start (its committed state and the boundary increment in the first correction) and
// converges there. Without the predictor the same failure is the first iterate's and fails
// the step.
TEST(MacroPredictor, AnExtrapolationTheModelCannotAnswerFallsBackToTheConstantStart) {
  for (const bool extrapolate : {true, false}) {
    auto owned = std::make_unique<FailsOnceModel>(law);
    FailsOnceModel& model = *owned;
    PathRun run(with_predictor(extrapolate), std::move(owned));
    run.step(0.0);
    run.step(0.5);
    model.armed = true;
    const NewtonResult r = run.problem->solve_step(1.0);
    EXPECT_EQ(model.failures, 1u);
    EXPECT_FALSE(r.extrapolated);
    if (!extrapolate) {
      EXPECT_FALSE(r.converged);
      continue;
    }
    ASSERT_TRUE(r.converged) << r.failure;
    run.problem->accept_step();
    EXPECT_GE(r.iterations, 1u);
    PathRun reference(with_predictor(false), std::make_unique<LinearCosserat>(law));
    for (const double t : {0.0, 0.5, 1.0})
      reference.step(t);
    EXPECT_NEAR(run.platen_force(), reference.platen_force(),
                1e-9 * std::abs(reference.platen_force()));
  }
}

// A problem given the solution and the last step's increment of an accepted step (as a
// checkpoint holds them) starts its next step from the same extrapolation, with the same
// residual history; given the solution alone, it starts from the constant one.
TEST(MacroPredictor, TheStepIncrementRestoresTheExtrapolatedStart) {
  NewtonParameters newton = with_predictor(true);
  newton.viscosity = 0.05;
  PathRun run(newton, std::make_unique<LinearCosserat>(law));
  for (const double t : {0.0, 0.2, 0.4})
    run.step(t);
  const auto solution = run.problem->owned_nodal_values();
  const auto increment = run.problem->owned_step_increment();
  const double load_increment = run.problem->step_load_increment();
  EXPECT_NEAR(load_increment, 0.2, 1e-15);
  const NewtonResult uninterrupted = run.step(0.6);

  PathRun restored(newton, std::make_unique<LinearCosserat>(law));
  restored.problem->set_nodal_values(solution, 0.4);
  restored.problem->set_step_increment(increment, load_increment);
  const NewtonResult again = restored.step(0.6);
  EXPECT_TRUE(again.extrapolated);
  ASSERT_EQ(again.residuals.size(), uninterrupted.residuals.size());
  for (std::size_t k = 0; k < again.residuals.size(); ++k)
    EXPECT_NEAR(again.residuals[k], uninterrupted.residuals[k], 1e-12 * uninterrupted.residuals[0])
        << k;

  PathRun solution_only(newton, std::make_unique<LinearCosserat>(law));
  solution_only.problem->set_nodal_values(solution, 0.4);
  EXPECT_FALSE(solution_only.step(0.6).extrapolated);
}
