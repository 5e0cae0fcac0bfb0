// The FE model against closed-form solutions of docs/method.md §4: simple shear of a layer, pure
// bending (to round-off), homogeneous biaxial states (reactions, confining pressure), and the
// one-iteration convergence of Newton with the linear law.
#include "cosmic/macro/biaxial_scenario.h"
#include "cosmic/macro/cosserat_problem.h"
#include "cosmic/macro/exact_solution_scenario.h"
#include "cosmic/macro/exact_solutions.h"
#include "cosmic/macro/linear_cosserat.h"

#include <cmath>
#include <gtest/gtest.h>
#include <iostream>
#include <memory>
#include <vector>

using namespace cosmic::macro;

namespace {
FiniteElementParameters q2q1() {
  return FiniteElementParameters{2, 1};
}

/// Solves one load step at t = 1 and accepts it; asserts Newton converged.
NewtonResult solve_once(CosseratProblem& problem) {
  problem.setup();
  const NewtonResult r = problem.solve_step(1.0);
  EXPECT_TRUE(r.converged) << r.failure;
  problem.accept_step();
  return r;
}
} // namespace

TEST(MacroExact, ShearLayerStressFormula) {
  // The reference number quoted in docs/method.md.
  const ShearLayerField field({1.0, 1.0, 0.5, 0.02}, 1.0, 0.01);
  EXPECT_NEAR(field.shear_stress(), 0.0108885, 5e-8);
  // The closed form satisfies its own boundary conditions.
  EXPECT_NEAR(field.value(Point<2>(0, 1.0), 0), 0.01, 1e-15);
  EXPECT_NEAR(field.value(Point<2>(0, 0.0), 0), 0.0, 1e-15);
  EXPECT_NEAR(field.value(Point<2>(0, 1.0), 2), 0.0, 1e-15);
  // ... and is an equilibrium state without body load (b = 0, c = 0 from its derivatives).
  Tensor<1, 2> b;
  double c = 0;
  for (double y : {0.1, 0.5, 0.93}) {
    field.body_load({1.0, 1.0, 0.5, 0.02}, Point<2>(0.2, y), b, c);
    EXPECT_LT(b.norm(), 1e-15);
    EXPECT_LT(std::abs(c), 1e-15);
  }
}

TEST(MacroExact, ShearLayerFiniteElementSolution) {
  // mu = 1, mu_c = 0.5, B = 0.02, h = 1, U = 0.01 (docs/method.md); lambda = 1 plays no role.
  // The exact u, phi are imposed on all four sides of a 0.25 x 1 strip. The boundary layer
  // of phi has width 1/w = 0.12. On 2 x 16 and 2 x 32 Q2/Q1 cells: the errors fall at the
  // expected rate (>= 1.9 in L2 for both fields), and on the finer mesh the relative L2 errors
  // of u and phi are below 2e-5 and 3e-3, and T_12 = tau at every quadrature point to 3e-3.
  const CosseratElasticConstants law{1.0, 1.0, 0.5, 0.02};
  auto field = std::make_shared<const ShearLayerField>(law, 1.0, 0.01);
  const double tau = field->shear_stress();
  std::vector<double> eu, ephi, worst;
  for (const unsigned int ny : {16u, 32u}) {
    ExactSolutionScenario scenario(field, law, Point<2>(0, 0), Point<2>(0.25, 1.0), 2, ny);
    LinearCosserat model(law);
    CosseratProblem problem(MPI_COMM_WORLD, scenario, model, q2q1(), {}, {}, 0, false);
    const NewtonResult r = solve_once(problem);
    EXPECT_EQ(r.iterations, 1u); // linear law: one Newton iteration
    std::pair<double, double> norms;
    const auto errors = problem.l2_errors(ExactFunction(field), &norms);
    eu.push_back(errors.first / norms.first);
    ephi.push_back(errors.second / norms.second);
    double w = 0;
    for (const auto& T : problem.point_outputs().stress)
      w = std::max(w, std::abs(T[0][1] - tau) / tau);
    worst.push_back(dealii::Utilities::MPI::max(w, MPI_COMM_WORLD));
    std::cout << "shear layer 2 x " << ny << ": rel L2 error u " << eu.back() << ", phi "
              << ephi.back() << ", max |T12 - tau| / tau " << worst.back() << "\n";
  }
  EXPECT_GT(std::log2(eu[0] / eu[1]), 1.9);
  EXPECT_GT(std::log2(ephi[0] / ephi[1]), 1.9);
  EXPECT_LT(eu[1], 2e-5);
  EXPECT_LT(ephi[1], 3e-3);
  EXPECT_LT(worst[1], 3e-3);
}

TEST(MacroExact, PureBendingToRoundOff) {
  // Exactly representable by Q2 displacements and Q1 rotation, for any mu_c, on a
  // distorted-free but off-centre rectangle.
  for (const double mu_c : {0.0, 0.7}) {
    const CosseratElasticConstants law{1.5, 1.0, mu_c, 0.03};
    const double kappa = 0.02;
    auto field = std::make_shared<const PureBendingField>(law, kappa);
    ExactSolutionScenario scenario(field, law, Point<2>(0.3, -0.4), Point<2>(2.1, 0.7), 3, 2);
    LinearCosserat model(law);
    CosseratProblem problem(MPI_COMM_WORLD, scenario, model, q2q1(), {}, {}, 0, false);
    const NewtonResult r = solve_once(problem);
    EXPECT_EQ(r.iterations, 1u);

    std::pair<double, double> norms;
    const auto [eu, ephi] = problem.l2_errors(ExactFunction(field), &norms);
    EXPECT_LT(eu / norms.first, 1e-11) << "mu_c = " << mu_c;
    EXPECT_LT(ephi / norms.second, 1e-11) << "mu_c = " << mu_c;

    // T11 = E' kappa y, all other T = 0, m_1 = -B kappa, m_2 = 0.
    const double nu = law.lambda / (2 * (law.lambda + law.mu));
    const double E_prime = 2 * law.mu / (1 - nu); // E / (1 - nu^2) with E = 2 mu (1 + nu)
    const double scale = E_prime * kappa * 0.7;
    const auto& in = problem.point_inputs();
    const auto& out = problem.point_outputs();
    for (std::size_t q = 0; q < out.stress.size(); ++q) {
      const double y = in.position[q][1];
      ASSERT_NEAR(out.stress[q][0][0], E_prime * kappa * y, 1e-10 * scale);
      ASSERT_NEAR(out.stress[q][0][1], 0.0, 1e-10 * scale);
      ASSERT_NEAR(out.stress[q][1][0], 0.0, 1e-10 * scale);
      ASSERT_NEAR(out.stress[q][1][1], 0.0, 1e-10 * scale);
      ASSERT_NEAR(out.couple_stress[q][0], -law.B * kappa, 1e-10 * law.B * kappa);
      ASSERT_NEAR(out.couple_stress[q][1], 0.0, 1e-10 * law.B * kappa);
    }
  }
}

namespace {
/// Runs the biaxial specimen with the linear law in @p steps steps; returns T22 from the top
/// and bottom platen reactions at the end.
std::pair<double, double> biaxial_T22(const BiaxialSpecimen& bp,
                                      const CosseratElasticConstants& law, unsigned int steps,
                                      unsigned int* max_iterations = nullptr) {
  BiaxialScenario scenario(bp);
  LinearCosserat model(law);
  CosseratProblem problem(MPI_COMM_WORLD, scenario, model, q2q1(), {}, {}, 0, false);
  problem.setup();
  for (unsigned int s = 0; s <= steps; ++s) {
    const NewtonResult r = problem.solve_step(double(s) / steps);
    EXPECT_TRUE(r.converged) << r.failure;
    if (max_iterations)
      *max_iterations = std::max(*max_iterations, r.iterations);
    problem.accept_step();
  }
  return {problem.boundary_reaction(BiaxialScenario::top, 1) / scenario.width(),
          -problem.boundary_reaction(BiaxialScenario::bottom, 1) / scenario.width()};
}
} // namespace

TEST(MacroExact, BiaxialSmoothPlatensUniaxialStrainModulus) {
  // Smooth platens, no confinement: a homogeneous plane-strain uniaxial-stress state,
  // T22 = E' eps22 with E' = 4 mu (lambda + mu) / (lambda + 2 mu); compression negative.
  const CosseratElasticConstants law{2.0, 1.0, 0.3, 0.01};
  BiaxialSpecimen bp;
  bp.width = 1.0;
  bp.height = 2.0;
  bp.cells_x = 2;
  bp.cells_y = 4;
  bp.rough_platens = false;
  bp.platen_displacement = -0.02;
  unsigned int its = 0;
  const auto [top, bottom] = biaxial_T22(bp, law, 2, &its);
  const double E_prime = 4 * law.mu * (law.lambda + law.mu) / (law.lambda + 2 * law.mu);
  const double expected = E_prime * (-0.02 / 2.0);
  EXPECT_LT(expected, 0.0);
  EXPECT_NEAR(top, expected, 1e-10 * std::abs(expected));
  EXPECT_NEAR(bottom, expected, 1e-10 * std::abs(expected));
  EXPECT_EQ(its, 1u);
}

TEST(MacroExact, BiaxialConfiningPressureOnly) {
  // Platens held (zero displacement), smooth, lateral pressure p: uniaxial strain in x,
  // T11 = -p, T22 = -p lambda / (lambda + 2 mu).
  const CosseratElasticConstants law{2.0, 1.0, 0.3, 0.01};
  BiaxialSpecimen bp;
  bp.cells_x = 3;
  bp.cells_y = 3;
  bp.rough_platens = false;
  bp.platen_displacement = 0.0;
  bp.confining_pressure = 0.1;
  const auto [top, bottom] = biaxial_T22(bp, law, 1);
  const double expected = -0.1 * law.lambda / (law.lambda + 2 * law.mu);
  EXPECT_NEAR(top, expected, 1e-10 * std::abs(expected));
  EXPECT_NEAR(bottom, expected, 1e-10 * std::abs(expected));
}

TEST(MacroExact, BiaxialRigidSideWallsEqualTheMembraneForAHomogeneousState) {
  // Smooth platens, lateral pressure, compression: the solution is homogeneous, so rigid side
  // walls (u1 = 0 on the left, one u1 on the right) change nothing. The left wall's support
  // then adds nothing to the pressure (its reaction vanishes) and the right face stays flat.
  const CosseratElasticConstants law{2.0, 1.0, 0.3, 0.01};
  BiaxialSpecimen bp;
  bp.cells_x = 3;
  bp.cells_y = 5;
  bp.rough_platens = false;
  bp.platen_displacement = -0.02;
  bp.confining_pressure = 0.1;
  const auto [membrane, membrane_bottom] = biaxial_T22(bp, law, 1);
  bp.rigid_side_walls = true;
  BiaxialScenario scenario(bp);
  LinearCosserat model(law);
  CosseratProblem problem(MPI_COMM_WORLD, scenario, model, q2q1(), {}, {}, 0, false);
  problem.setup();
  for (double t : {0.0, 1.0}) {
    ASSERT_TRUE(problem.solve_step(t).converged);
    problem.accept_step();
  }
  const double rigid = problem.boundary_reaction(BiaxialScenario::top, 1) / scenario.width();
  EXPECT_NEAR(rigid, membrane, 1e-9 * std::abs(membrane));
  const double pH = 0.1 * scenario.height();
  EXPECT_LT(std::abs(problem.boundary_reaction(BiaxialScenario::left, 0)), 1e-9 * pH);
  (void)membrane_bottom;
  // Refused with rough platens, which would hold the wall.
  BiaxialSpecimen rough = bp;
  rough.rough_platens = true;
  BiaxialScenario bad(rough);
  LinearCosserat m2(law);
  CosseratProblem p2(MPI_COMM_WORLD, bad, m2, q2q1(), {}, {}, 0, false);
  EXPECT_THROW(p2.setup(), std::invalid_argument);
}

TEST(MacroExact, BiaxialRoughPlatensAreStifferAndBalanced) {
  // Rough platens restrain the lateral expansion: the specimen is stiffer than with smooth
  // ones but softer than in uniaxial strain (lambda + 2 mu); top and bottom reactions balance.
  const CosseratElasticConstants law{2.0, 1.0, 0.3, 0.01};
  BiaxialSpecimen bp;
  bp.cells_x = 4;
  bp.cells_y = 8;
  bp.rough_platens = true;
  bp.fixed_platen_rotation = true;
  bp.platen_displacement = -0.02;
  const auto [top, bottom] = biaxial_T22(bp, law, 1);
  const double eps = -0.02 / 2.0;
  const double E_prime = 4 * law.mu * (law.lambda + law.mu) / (law.lambda + 2 * law.mu);
  EXPECT_LT(top, E_prime * eps);                   // more compressive than smooth
  EXPECT_GT(top, (law.lambda + 2 * law.mu) * eps); // less than fully confined
  EXPECT_NEAR(top, bottom, 1e-9 * std::abs(top));  // global vertical equilibrium
}
