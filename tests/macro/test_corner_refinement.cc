// The corner refinements of the biaxial specimen (BiaxialSpecimen::corner_refinements,
// BiaxialScenario::refine_mesh): which cells are refined, and a homogeneous state that the
// mesh with hanging nodes reproduces exactly.
#include "cosmic/macro/biaxial_scenario.h"
#include "cosmic/macro/cosserat_problem.h"
#include "cosmic/macro/linear_cosserat.h"
#include "small_specimen.h"

#include <cmath>
#include <deal.II/base/mpi.h>
#include <gtest/gtest.h>
#include <memory>

using namespace cosmic::macro;

namespace {

/// The small specimen (1 x 2 m on 2 x 4 cells) between rigid walls, smooth platens: a
/// homogeneous state under a linear law.
BiaxialSpecimen specimen(unsigned int corner_refinements) {
  BiaxialSpecimen bp = fixtures::small_specimen(false, 1e-3);
  bp.rigid_side_walls = true;
  bp.corner_refinements = corner_refinements;
  return bp;
}

struct CornerRun {
  BiaxialScenario scenario;
  LinearCosserat law{CosseratElasticConstants{2.0, 1.0, 0.3, 0.01}};
  CosseratProblem problem;
  explicit CornerRun(unsigned int corner_refinements)
      : scenario(specimen(corner_refinements)),
        problem(MPI_COMM_WORLD, scenario, law, FiniteElementParameters{2, 1}, NewtonParameters{},
                LinearSolverParameters{}, 0, false) {
    problem.setup();
  }
};

bool at_corner(const dealii::Point<2>& v) {
  const auto on = [](double x, double a, double b) {
    return std::abs(x - a) < 1e-12 || std::abs(x - b) < 1e-12;
  };
  return on(v[0], 0.0, 1.0) && on(v[1], 0.0, 2.0);
}

} // namespace

// Two refinements: each of the four corner cells (0.5 x 0.5 m) becomes three of 0.25 m and
// four of 0.125 m; the other four cells stay as they were.
TEST(MacroCornerRefinement, RefinesTheCornerCellsOnly) {
  CornerRun run(2);
  const auto& tria = run.problem.triangulation();
  EXPECT_EQ(tria.n_global_active_cells(), 4u + 4u * (3u + 4u));
  unsigned int of_size[3] = {0, 0, 0}; // cells of 0.125, 0.25 and 0.5 m
  for (const auto& cell : tria.active_cell_iterators()) {
    if (!cell->is_locally_owned())
      continue;
    bool corner = false;
    for (const unsigned int v : cell->vertex_indices())
      corner = corner || at_corner(cell->vertex(v));
    const double h = std::sqrt(cell->measure());
    if (corner)
      EXPECT_NEAR(h, 0.125, 1e-12) << "corner cell at " << cell->center();
    for (unsigned int k = 0; k < 3; ++k)
      of_size[k] += std::abs(h - 0.125 * (1 << k)) < 1e-12;
  }
  unsigned int sizes[3];
  for (unsigned int k = 0; k < 3; ++k)
    sizes[k] = dealii::Utilities::MPI::sum(of_size[k], MPI_COMM_WORLD);
  EXPECT_EQ(sizes[0], 16u);
  EXPECT_EQ(sizes[1], 12u);
  EXPECT_EQ(sizes[2], 4u);
  CornerRun uniform(0);
  EXPECT_EQ(uniform.problem.triangulation().n_global_active_cells(), 8u);
}

// A homogeneous state lies in the space of the mesh with hanging nodes: the refined mesh gives
// the uniform mesh's platen force and wall displacement to round-off, and the same strain at
// every quadrature point. Hanging nodes left free would make the space non-conforming and
// break both.
TEST(MacroCornerRefinement, HomogeneousStateIsExactOnTheRefinedMesh) {
  CornerRun uniform(0), refined(2);
  for (const double t : {0.0, 0.5, 1.0}) {
    for (CornerRun* r : {&uniform, &refined}) {
      const NewtonResult result = r->problem.solve_step(t);
      ASSERT_TRUE(result.converged) << result.failure;
      r->problem.accept_step();
    }
    const double T22 = uniform.problem.boundary_reaction(BiaxialScenario::top, 1);
    EXPECT_NEAR(refined.problem.boundary_reaction(BiaxialScenario::top, 1), T22,
                1e-9 * std::abs(T22))
        << "t = " << t;
    const double w0 =
        uniform.problem.solution()(uniform.scenario.wall_dof(BiaxialScenario::right, {}));
    const double w =
        refined.problem.solution()(refined.scenario.wall_dof(BiaxialScenario::right, {}));
    EXPECT_NEAR(w, w0, 1e-12 + 1e-9 * std::abs(w0)) << "t = " << t;
  }
  // The strain of the uniform mesh's first point, which every point of both meshes has.
  const auto& reference = uniform.problem.point_inputs().strain;
  ASSERT_FALSE(reference.empty());
  const dealii::Tensor<2, 2> gamma = reference[0];
  ASSERT_GT(gamma.norm(), 1e-6);
  for (const CornerRun* r : {&uniform, &refined})
    for (std::size_t q = 0; q < r->problem.point_inputs().size(); ++q)
      EXPECT_LT((r->problem.point_inputs().strain[q] - gamma).norm(), 1e-9 * gamma.norm())
          << "point at " << r->problem.point_inputs().position[q];
}
