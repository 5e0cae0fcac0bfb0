// macro_convergence: mesh-convergence study with a manufactured solution (docs/macro.md).
//   mpirun -np N macro_convergence [file.prm] [--overwrite]
// Prints and writes <Output/Directory>/convergence.txt (deal.II ConvergenceTable). If the
// minimum rates are > 0, exits non-zero when the observed rates on the finest pair of meshes
// fall below them.
#include "cosmic/macro/convergence_study.h"
#include "cosmic/macro/linear_cosserat.h"
#include "cosmic/macro/output_files.h"
#include "cosmic/macro/parameters.h"
#include "mpi_app.h"
#include "parameter_file.h"

#include <deal.II/base/mpi.h>
#include <iostream>
#include <sstream>

using namespace cosmic::macro;

namespace {
int run(int argc, char** argv) {
  const MPI_Comm comm = MPI_COMM_WORLD;
  const bool root = dealii::Utilities::MPI::this_mpi_process(comm) == 0;
  const auto cl = cosmic::apps::parse_command_line(argc, argv, "macro_convergence.prm");
  dealii::ParameterHandler prm;
  FiniteElementParameters::declare_parameters(prm);
  LinearSolverParameters::declare_parameters(prm);
  OutputParameters::declare_parameters(prm);
  prm.enter_subsection("Linear cosserat");
  LinearCosserat::declare_parameters(prm);
  prm.leave_subsection();
  prm.enter_subsection("Convergence study");
  prm.declare_entry("Coarse cells", "2", dealii::Patterns::Integer(1, 1000),
                    "Cells per side of the unit square on the coarsest mesh [-].");
  prm.declare_entry("Levels", "5", dealii::Patterns::Integer(2, 12),
                    "Number of meshes, each with twice the cells per side [-].");
  prm.declare_entry("Minimum rate u", "0", dealii::Patterns::Double(0, 10),
                    "Fail if the L2 rate of u on the finest pair is below this (0: no check).");
  prm.declare_entry("Minimum rate phi", "0", dealii::Patterns::Double(0, 10),
                    "Fail if the L2 rate of phi on the finest pair is below this (0: no check).");
  prm.leave_subsection();
  if (cl.help) {
    if (root)
      prm.print_parameters(std::cout, dealii::ParameterHandler::Text);
    return 0;
  }
  cosmic::apps::read_parameter_file(prm, cl.parameter_file);

  ConvergenceSettings s;
  s.fe.parse_parameters(prm);
  s.solver.parse_parameters(prm);
  OutputParameters output;
  output.parse_parameters(prm);
  output.overwrite = output.overwrite || cl.overwrite;
  LinearCosserat law;
  prm.enter_subsection("Linear cosserat");
  law.parse_parameters(prm);
  prm.leave_subsection();
  s.law = law.constants();
  prm.enter_subsection("Convergence study");
  s.coarse_cells = prm.get_integer("Coarse cells");
  s.levels = prm.get_integer("Levels");
  const double min_u = prm.get_double("Minimum rate u");
  const double min_phi = prm.get_double("Minimum rate phi");
  prm.leave_subsection();

  const auto lock = cosmic::apps::lock_output_folder(output.directory, "macro_convergence", comm);
  prepare_output_directory(output.directory, output.overwrite, comm, {"convergence\\.txt"});
  const auto levels = run_convergence_study(comm, s, false);
  dealii::ConvergenceTable table;
  fill_convergence_table(levels, table);
  std::ostringstream text;
  text << "# Manufactured solution on the unit square, Q" << s.fe.displacement_degree << "/Q"
       << s.fe.rotation_degree << ", lambda " << s.law.lambda << ", mu " << s.law.mu << ", mu_c "
       << s.law.mu_c << ", B " << s.law.B << "\n";
  table.write_text(text);
  const double rate_u = observed_rate(levels, levels.size() - 1, false);
  const double rate_phi = observed_rate(levels, levels.size() - 1, true);
  text << "observed rates on the finest pair: u " << rate_u << ", phi " << rate_phi << "\n";
  if (root) {
    std::cout << text.str();
    write_file_atomically(std::filesystem::path(output.directory) / "convergence.txt", text.str());
  }
  if ((min_u > 0 && !(rate_u >= min_u)) || (min_phi > 0 && !(rate_phi >= min_phi)))
    throw std::runtime_error("convergence rates below the required minimum (u " +
                             std::to_string(min_u) + ", phi " + std::to_string(min_phi) + ")");
  return 0;
}
} // namespace

int main(int argc, char** argv) {
  return cosmic::apps::mpi_main("macro_convergence", argc, argv, run);
}
