// macro_benchmark: assembly and solve time per DoF of the Cosserat model (not a test).
//   mpirun -np N macro_benchmark [cells_per_side=150] [solver=cg|gmres|direct|distributed]
//   [repeats=3]
//                                [amg_strong_threshold=0.7] [amg_aggressive_levels=1]
// A unit square specimen (rough platens, confining pressure, compression) with Q2/Q1;
// 150 cells per side give 204,003 DoFs. Prints one line of figures per run.
#include "cosmic/macro/biaxial_scenario.h"
#include "cosmic/macro/cosserat_problem.h"
#include "cosmic/macro/linear_cosserat.h"
#include "mpi_app.h"

#include <algorithm>
#include <deal.II/base/mpi.h>
#include <deal.II/base/timer.h>
#include <iostream>
#include <string>

using namespace cosmic::macro;

namespace {
int run(int argc, char** argv) {
  const MPI_Comm comm = MPI_COMM_WORLD;
  const unsigned int n = argc > 1 ? std::stoul(argv[1]) : 150;
  LinearSolverParameters solver;
  solver.type = argc > 2 ? argv[2] : "cg";
  solver.relative_tolerance = 1e-10;
  if (solver.type == "distributed")
    solver.type = "distributed direct";
  if (solver.type != "cg" && solver.type != "gmres" && solver.type != "direct" &&
      solver.type != "distributed direct")
    throw std::invalid_argument("solver must be cg, gmres, direct or distributed");
  const unsigned int repeats = argc > 3 ? std::stoul(argv[3]) : 3;
  if (argc > 4)
    solver.amg_strong_threshold = std::stod(argv[4]);
  if (argc > 5)
    solver.amg_aggressive_levels = std::stoul(argv[5]);

  BiaxialSpecimen bp;
  bp.width = bp.height = 1.0;
  bp.cells_x = bp.cells_y = n;
  bp.confining_pressure = 0.05;
  bp.platen_displacement = -0.01;
  BiaxialScenario scenario(bp);
  LinearCosserat model(CosseratElasticConstants{2.0, 1.0, 0.3, 0.01});
  NewtonParameters newton;
  newton.linear_tolerance = 1e-8;
  CosseratProblem problem(comm, scenario, model, {2, 1}, newton, solver, 0, false);
  dealii::Timer timer(comm, true);
  problem.setup();
  const double setup = timer.wall_time();

  double assembly = 1e300;
  for (unsigned int r = 0; r < repeats; ++r) {
    timer.restart();
    problem.assemble(true);
    assembly = std::min(assembly, timer.wall_time());
  }
  const PhaseTimes before = problem.phase_times();
  timer.restart();
  const NewtonResult result = problem.solve_step(1.0);
  const double newton_time = timer.wall_time();
  const PhaseTimes after = problem.phase_times();
  if (!result.converged)
    throw std::runtime_error("benchmark solve failed: " + result.failure);
  const double solve = dealii::Utilities::MPI::max(after.solve - before.solve, comm);
  const double ndofs = problem.n_dofs();
  if (dealii::Utilities::MPI::this_mpi_process(comm) == 0)
    std::cout << "ranks " << dealii::Utilities::MPI::n_mpi_processes(comm) << "  cells " << n * n
              << "  DoFs " << problem.n_dofs() << "  solver " << solver.type << "\n  setup "
              << setup << " s\n  assembly (residual + tangent, best of " << repeats << ") "
              << assembly << " s = " << 1e6 * assembly / ndofs << " us/DoF\n  linear solve "
              << solve << " s = " << 1e6 * solve / ndofs << " us/DoF (" << result.linear_iterations
              << " Krylov iterations, " << result.iterations << " Newton)\n  Newton step total "
              << newton_time << " s\n";
  return 0;
}
} // namespace

int main(int argc, char** argv) {
  return cosmic::apps::mpi_main("macro_benchmark", argc, argv, run);
}
