// macro_biaxial: the biaxial specimen as a Cosserat continuum (docs/macro.md).
//   mpirun -np N macro_biaxial [file.prm] [--overwrite]
// Writes <Output/Directory>/stress_strain.csv (T22 from the platen reactions against eps22,
// compression negative), biaxial.pvd + .pvtu/.vtu fields, and parameters.prm (as used).
#include "cosmic/macro/biaxial_scenario.h"
#include "cosmic/macro/constitutive_model.h"
#include "cosmic/macro/cosserat_problem.h"
#include "cosmic/macro/field_output.h"
#include "cosmic/macro/load_stepping.h"
#include "cosmic/macro/output_files.h"
#include "cosmic/macro/parameters.h"
#include "mpi_app.h"
#include "parameter_file.h"

#include <deal.II/base/mpi.h>
#include <iomanip>
#include <iostream>
#include <sstream>

using namespace cosmic::macro;

namespace {
void declare(dealii::ParameterHandler& prm) {
  BiaxialSpecimen::declare_parameters(prm);
  FiniteElementParameters::declare_parameters(prm);
  NewtonParameters::declare_parameters(prm);
  RegularizationParameters::declare_parameters(prm);
  LinearSolverParameters::declare_parameters(prm);
  LoadSteppingParameters::declare_parameters(prm);
  OutputParameters::declare_parameters(prm);
  ModelFactory::declare_parameters(prm);
}

int run(int argc, char** argv) {
  const MPI_Comm comm = MPI_COMM_WORLD;
  const bool root = dealii::Utilities::MPI::this_mpi_process(comm) == 0;
  const auto cl = cosmic::apps::parse_command_line(argc, argv, "macro_biaxial.prm");
  dealii::ParameterHandler prm;
  declare(prm);
  if (cl.help) {
    if (root)
      prm.print_parameters(std::cout, dealii::ParameterHandler::Text);
    return 0;
  }
  cosmic::apps::read_parameter_file(prm, cl.parameter_file);

  BiaxialSpecimen specimen;
  FiniteElementParameters fe;
  NewtonParameters newton;
  RegularizationParameters regularization;
  LinearSolverParameters solver;
  LoadSteppingParameters steps;
  OutputParameters output;
  specimen.parse_parameters(prm);
  specimen.mesh_file = cosmic::apps::relative_to(cl.parameter_file, specimen.mesh_file);
  fe.parse_parameters(prm);
  newton.parse_parameters(prm);
  regularization.parse_parameters(prm);
  solver.parse_parameters(prm);
  steps.parse_parameters(prm);
  output.parse_parameters(prm);
  output.overwrite = output.overwrite || cl.overwrite;
  auto model = ModelFactory::create(prm);

  // The solver objects are destroyed before an error is reported, so that their destructors
  // (TimerOutput's in particular) do not run during stack unwinding and the error message
  // stays the last thing printed.
  std::string error;
  bool collective = false; // the error was met by every rank at once
  {
    BiaxialScenario scenario(specimen);
    CosseratProblem problem(comm, scenario, *model, fe, newton, solver,
                            specimen.global_refinements);
    problem.set_regularization(regularization);
    try {
      // Build (and check) the mesh before touching the output folder, so bad input leaves the
      // file system alone.
      problem.setup();
      const auto lock = cosmic::apps::lock_output_folder(output.directory, "macro_biaxial", comm);
      prepare_output_directory(output.directory, output.overwrite, comm,
                               {"stress_strain\\.csv", "parameters\\.prm", "biaxial\\.pvd",
                                "biaxial_[0-9]+\\.pvtu", "biaxial_[0-9]+\\.[0-9]+\\.vtu"});
      const std::filesystem::path dir(output.directory);
      if (root) {
        std::ostringstream used;
        prm.print_parameters(used, dealii::ParameterHandler::PRM);
        write_file_atomically(dir / "parameters.prm", used.str());
      }

      problem.pcout() << "Specimen " << scenario.width() << " m x " << scenario.height()
                      << " m, model '" << model->name() << "', " << steps.n_steps
                      << " load steps, solver " << solver.type << "\n";
      FieldOutput fields(output.directory, "biaxial");
      std::string csv = "step,load_factor,eps22,T22,T22_bottom,newton_iterations,cutbacks\n";
      run_load_path(problem, steps, true, [&](const LoadStepInfo& info) {
        // T22 = platen force / platen length (per unit thickness); compression negative.
        const double T22 = problem.boundary_reaction(BiaxialScenario::top, 1) / scenario.width();
        const double T22_bottom =
            -problem.boundary_reaction(BiaxialScenario::bottom, 1) / scenario.width();
        const double eps22 = info.load_factor * specimen.platen_displacement / scenario.height();
        std::ostringstream row;
        row << std::setprecision(12) << info.step << ',' << info.load_factor << ',' << eps22 << ','
            << T22 << ',' << T22_bottom << ',' << info.newton.iterations << ',' << info.cutbacks
            << '\n';
        csv += row.str();
        if (root)
          write_file_atomically(dir / "stress_strain.csv", csv);
        if (output.vtu_interval > 0 && info.step % output.vtu_interval == 0)
          fields.write(problem, info.step, info.load_factor);
        problem.pcout() << "         eps22 = " << eps22 << "  T22 = " << T22 << '\n';
      });
      problem.print_timing_summary();
      problem.pcout() << "Results in " << output.directory << "\n";
    } catch (const LoadPathFailure& e) {
      error = e.what();
      collective = true;
    } catch (const std::exception& e) {
      error = e.what();
    }
  }
  if (!error.empty() && collective)
    throw cosmic::apps::CollectiveError(error);
  if (!error.empty())
    throw std::runtime_error(error);
  return 0;
}
} // namespace

int main(int argc, char** argv) {
  return cosmic::apps::mpi_main("macro_biaxial", argc, argv, run);
}
