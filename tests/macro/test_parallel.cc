// Run under `mpirun -np 2`: the biaxial specimen solved on 2 ranks (MPI_COMM_WORLD) and on one
// rank (MPI_COMM_SELF of rank 0) must agree to 1e-10 relative, DoF by DoF, matched through
// the DoFs' support points (the DoF numbering differs between the two partitions).
#include "cosmic/macro/biaxial_scenario.h"
#include "cosmic/macro/cosserat_problem.h"
#include "cosmic/macro/linear_cosserat.h"
#include "two_layers.h"

#include <array>
#include <cmath>
#include <deal.II/base/mpi.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/mapping_q.h>
#include <gtest/gtest.h>
#include <map>
#include <memory>

using namespace cosmic::macro;

namespace {
using Key = std::array<long long, 3>; // (x, y) rounded to 1e-9, component

struct Solution {
  std::map<Key, double> values; ///< gathered on rank 0 of the communicator
  double T22 = 0;
  std::size_t released = 0; ///< unilateral wall supports off their walls
};

/// walls: smooth platens, unilateral rigid side walls and the two-layer law, whose upper
/// layer leaves the walls; otherwise rough platens and a linear law.
Solution solve(MPI_Comm comm, const std::string& solver_type, bool walls = false) {
  BiaxialSpecimen bp;
  bp.cells_x = 4;
  bp.cells_y = 8;
  bp.global_refinements = 1;
  bp.rough_platens = !walls;
  bp.rigid_side_walls = bp.unilateral_side_walls = walls;
  bp.fixed_platen_rotation = false;
  bp.confining_pressure = walls ? 1e-3 : 0.05;
  bp.platen_displacement = -0.02;
  const CosseratElasticConstants law{2.0, 1.0, 0.3, 0.01};
  BiaxialScenario scenario(bp);
  std::unique_ptr<ConstitutiveModel> model;
  if (walls)
    model = std::make_unique<cosmic::macro::test_models::TwoLayers>();
  else
    model = std::make_unique<LinearCosserat>(law);
  LinearSolverParameters solver;
  solver.type = solver_type;
  solver.relative_tolerance = 1e-13;
  NewtonParameters newton;
  newton.linear_tolerance = 1e-9;
  CosseratProblem problem(comm, scenario, *model, {2, 1}, newton, solver, bp.global_refinements,
                          false);
  problem.setup();
  for (const double t : {0.0, 0.5, 1.0}) {
    const NewtonResult r = problem.solve_step(t);
    EXPECT_TRUE(r.converged) << r.failure;
    problem.accept_step();
  }
  Solution run;
  run.T22 = problem.boundary_reaction(BiaxialScenario::top, 1) / scenario.width();
  run.released = problem.released_supports().size();

  std::map<dealii::types::global_dof_index, dealii::Point<2>> points;
  dealii::DoFTools::map_dofs_to_support_points(problem.mapping(), problem.dof_handler(), points);
  const auto owned = problem.dof_handler().locally_owned_dofs();
  // The component of each DoF, from the cells that own it.
  std::map<dealii::types::global_dof_index, unsigned int> component;
  std::vector<dealii::types::global_dof_index> dofs(problem.fe().n_dofs_per_cell());
  for (const auto& cell : problem.dof_handler().active_cell_iterators())
    if (cell->is_locally_owned()) {
      cell->get_dof_indices(dofs);
      for (unsigned int i = 0; i < dofs.size(); ++i)
        component[dofs[i]] = problem.fe().system_to_component_index(i).first;
    }
  std::vector<std::pair<Key, double>> local;
  for (const auto& [dof, p] : points)
    if (owned.is_element(dof))
      local.push_back({Key{std::llround(p[0] * 1e9), std::llround(p[1] * 1e9),
                           static_cast<long long>(component.at(dof))},
                       problem.solution()(dof)});
  const auto all = dealii::Utilities::MPI::gather(comm, local, 0);
  for (const auto& part : all)
    for (const auto& [key, value] : part)
      run.values[key] = value;
  return run;
}

double max_relative_difference(const Solution& a, const Solution& b) {
  EXPECT_EQ(a.values.size(), b.values.size());
  double scale[3] = {0, 0, 0};
  for (const auto& [key, value] : a.values)
    scale[key[2]] = std::max(scale[key[2]], std::abs(value));
  double worst = 0;
  for (const auto& [key, value] : a.values) {
    const auto it = b.values.find(key);
    EXPECT_TRUE(it != b.values.end());
    if (it != b.values.end())
      worst = std::max(worst, std::abs(value - it->second) / scale[key[2]]);
  }
  return worst;
}
} // namespace

TEST(MacroParallel, OneRankEqualsTwoRanks) {
  const unsigned int n_ranks = dealii::Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD);
  ASSERT_EQ(n_ranks, 2u) << "run this test with mpirun -np 2";
  const Solution distributed = solve(MPI_COMM_WORLD, "direct");
  const bool root = dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0;
  if (root) {
    const Solution serial = solve(MPI_COMM_SELF, "direct");
    EXPECT_LT(max_relative_difference(serial, distributed), 1e-10);
    EXPECT_NEAR(serial.T22, distributed.T22, 1e-10 * std::abs(serial.T22));
    EXPECT_LT(serial.T22, 0.0); // compression
  }
  MPI_Barrier(MPI_COMM_WORLD);
}

TEST(MacroParallel, IterativeSolverMatchesDirect) {
  // CG + BoomerAMG and MUMPS over the ranks against the redundant direct solve, all on 2
  // ranks: the Krylov solvers to their tolerance, the two factorizations to round-off.
  const Solution direct = solve(MPI_COMM_WORLD, "direct");
  const Solution distributed = solve(MPI_COMM_WORLD, "distributed direct");
  const Solution cg = solve(MPI_COMM_WORLD, "cg");
  const Solution gmres = solve(MPI_COMM_WORLD, "gmres");
  if (dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0) {
    EXPECT_LT(max_relative_difference(direct, distributed), 1e-10);
    EXPECT_LT(max_relative_difference(direct, cg), 1e-8);
    EXPECT_LT(max_relative_difference(direct, gmres), 1e-8);
  }
}

TEST(MacroParallel, UnilateralWallsOnTwoRanksEqualOneRank) {
  // The two-layer specimen between unilateral walls: the same supports leave the walls, and
  // the same solution, on 2 ranks as on 1.
  const Solution distributed = solve(MPI_COMM_WORLD, "direct", true);
  if (dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0) {
    const Solution serial = solve(MPI_COMM_SELF, "direct", true);
    EXPECT_GT(serial.released, 0u);
    EXPECT_EQ(serial.released, distributed.released);
    EXPECT_LT(max_relative_difference(serial, distributed), 1e-10);
    EXPECT_NEAR(serial.T22, distributed.T22, 1e-10 * std::abs(serial.T22));
  }
  MPI_Barrier(MPI_COMM_WORLD);
}
