// The elastic Cosserat regularization (RegularizationParameters, docs/macro.md): what it adds
// is the linear Cosserat law's couple and bending terms, its tangent is exact, and a
// deformation whose micro-rotation follows the continuum rotation does not feel it.
#include "cosmic/macro/biaxial_scenario.h"
#include "cosmic/macro/cosserat_problem.h"
#include "cosmic/macro/linear_cosserat.h"
#include "small_specimen.h"

#include <algorithm>
#include <cmath>
#include <gtest/gtest.h>
#include <memory>
#include <vector>

using namespace cosmic::macro;

namespace {

struct RegularizedRun {
  BiaxialScenario scenario;
  LinearCosserat model;
  CosseratProblem problem;
  RegularizedRun(bool rough, const CosseratElasticConstants& law, const RegularizationParameters& r)
      : scenario(fixtures::small_specimen(rough)), model(law),
        problem(MPI_COMM_WORLD, scenario, model, FiniteElementParameters{2, 1}, newton(),
                LinearSolverParameters{}, 0, false) {
    problem.set_regularization(r);
    problem.setup();
  }
  static NewtonParameters newton() {
    NewtonParameters n;
    n.absolute_residual = 1e-12;
    return n;
  }
  NewtonResult step(double t) {
    NewtonResult res = problem.solve_step(t);
    EXPECT_TRUE(res.converged) << "t = " << t << ": " << res.failure;
    if (res.converged)
      problem.accept_step();
    return res;
  }
  double platen_force() const { return problem.boundary_reaction(BiaxialScenario::top, 1); }
};

double max_difference(const std::vector<std::array<double, 4>>& a,
                      const std::vector<std::array<double, 4>>& b) {
  EXPECT_EQ(a.size(), b.size());
  double d = 0;
  for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i)
    for (unsigned int k = 0; k < 4; ++k)
      d = std::max(d, std::abs(a[i][k] - b[i][k]));
  return d;
}

double max_magnitude(const std::vector<std::array<double, 4>>& a) {
  double m = 0;
  for (const auto& r : a)
    m = std::max(m, std::abs(r[3]));
  return m;
}
} // namespace

// Rough platens make the field non-homogeneous, with micro-rotations unequal to the continuum
// rotation and curvature. A linear law with couple modulus mu_c and bending modulus B plus the
// regularization (mu_r, B_r) is the linear law with mu_c + mu_r and B + B_r: the same solution,
// the same platen force, and (the tangent being exact) the same single Newton iteration.
TEST(MacroRegularization, AddsTheLinearLawsCoupleAndBendingTerms) {
  const CosseratElasticConstants base{2.0, 1.0, 0.05, 0.002};
  RegularizationParameters r;
  r.couple_modulus = 0.4;
  r.bending_modulus = 0.03;
  const CosseratElasticConstants combined{2.0, 1.0, base.mu_c + r.couple_modulus,
                                          base.B + r.bending_modulus};
  RegularizedRun regularized(true, base, r), reference(true, combined, RegularizationParameters{});
  RegularizedRun plain(true, base, RegularizationParameters{});
  for (const double t : {0.0, 0.5, 1.0}) {
    const NewtonResult a = regularized.step(t);
    const NewtonResult b = reference.step(t);
    plain.step(t);
    EXPECT_EQ(a.iterations, b.iterations) << "t = " << t;
    EXPECT_LE(a.iterations, 1u) << "t = " << t << ": the tangent misses the regularization";
    EXPECT_NEAR(regularized.platen_force(), reference.platen_force(),
                1e-9 * std::abs(reference.platen_force()));
    const auto ra = regularized.problem.owned_nodal_values();
    const auto rb = reference.problem.owned_nodal_values();
    EXPECT_LT(max_difference(ra, rb), 1e-10 * std::max(1e-3, max_magnitude(rb))) << "t = " << t;
  }
  // The regularization acts here: it changes the rotation field of the plain law, and its
  // skew stress is reported.
  const double change =
      max_difference(regularized.problem.owned_nodal_values(), plain.problem.owned_nodal_values());
  EXPECT_GT(change, 1e-3 * max_magnitude(plain.problem.owned_nodal_values()));
  EXPECT_GT(regularized.problem.regularization_rms(), 0.0);
  EXPECT_EQ(plain.problem.regularization_rms(), 0.0);
}

// Smooth platens and a side pressure deform the specimen homogeneously, with phi = omega = 0
// and no curvature: the regularization adds no stress, whatever its moduli.
TEST(MacroRegularization, AHomogeneousDeformationDoesNotFeelIt) {
  const CosseratElasticConstants law{2.0, 1.0, 0.3, 0.01};
  RegularizationParameters r;
  r.couple_modulus = 50.0;
  r.bending_modulus = 5.0;
  RegularizedRun regularized(false, law, r), plain(false, law, RegularizationParameters{});
  for (const double t : {0.0, 0.5, 1.0}) {
    regularized.step(t);
    plain.step(t);
    EXPECT_NEAR(regularized.platen_force(), plain.platen_force(),
                1e-10 * std::abs(plain.platen_force()))
        << "t = " << t;
    EXPECT_LT(regularized.problem.regularization_rms(), 1e-10 * 0.1) << "t = " << t;
  }
}
