// fe2_biaxial: the biaxial specimen as a Cosserat continuum whose material law at every
// quadrature point is an REV of the DEM specimen (FE2, docs/fe2.md).
//   mpirun -np N fe2_biaxial [file.prm] [--overwrite] [--restart [--change-controls]]
//                            [--max-steps N]
//
// Exit status: 0 finished, 1 bad input or error, 2 stopped with a checkpoint (--max-steps),
// 128 + signal when stopped by SIGINT, SIGTERM or SIGUSR1 (checkpoint written at the end of the
// current load step; under mpirun, SIGUSR1 always gives the ranks that time).
//
// The DEM subsection holds the entries of dem_biaxial (the same names and meanings): the
// consolidated specimen they describe is read from the dem_biaxial run in DEM/Output/Directory
// when it exists there (and belongs to these parameters), else consolidated here once and
// cached in <Output/Directory>/../fe2_source/. The macro specimen is the consolidated box;
// its confining pressure is DEM/Loading/Confining pressure and the platens travel to
// DEM/Loading/Final axial strain.
//
// Writes <Output/Directory>/response.csv (the dem_biaxial columns where they apply, plus the
// Newton iterations, cutbacks and the REVs' cost), newton.csv, fe2.pvd + .pvtu/.vtu fields,
// parameters.prm (as used) and checkpoint.bin (fe2_checkpoint.h; every Output/Checkpoint
// interval, at a stop and at the end), from which --restart continues on any rank count.
#include "../dem/biaxial_parameters.h"
#include "allocator.h"
#include "cosmic/macro/biaxial_scenario.h"
#include "cosmic/macro/constitutive_model.h"
#include "cosmic/macro/cosserat_problem.h"
#include "cosmic/macro/field_output.h"
#include "cosmic/macro/load_stepping.h"
#include "cosmic/macro/output_files.h"
#include "cosmic/macro/parameters.h"
#include "fe2_checkpoint.h"
#include "fe2_response.h"
#include "mpi_app.h"
#include "options.h"

#include <chrono>
#include <cosmic/fe2/dem_cell_model.h>
#include <cosmic/fe2/dem_rev_model.h>
#include <cosmic/fe2/source_specimen.h>
#include <csignal>
#include <deal.II/base/mpi.h>
#include <iomanip>
#include <iostream>
#include <sstream>

using namespace cosmic;
using namespace cosmic::macro;

namespace {

volatile std::sig_atomic_t stop_signal = 0;
extern "C" void on_signal(int sig) {
  stop_signal = sig;
}

/// Thrown after the checkpoint of a requested stop; `status` is the exit status.
struct Stopped {
  int status;
};

/// `subsection Mesh` of the FE2 app: the mesh of the consolidated box and the platens.
struct MeshParameters {
  unsigned int cells_x = 8, cells_y = 16, refinements = 0, corner_refinements = 0;
  bool rough_platens = false, fixed_platen_rotation = false, rigid_side_walls = true;
  bool unilateral_side_walls = false;

  static void declare(dealii::ParameterHandler& prm) {
    namespace P = dealii::Patterns;
    prm.enter_subsection("Mesh");
    prm.declare_entry("Cells in x", "8", P::Integer(1, 100000), "Coarse cells across the width.");
    prm.declare_entry("Cells in y", "16", P::Integer(1, 100000), "Coarse cells along the height.");
    prm.declare_entry("Global refinements", "0", P::Integer(0, 8), "Uniform refinements.");
    prm.declare_entry("Corner refinements", "0", P::Integer(0, 8),
                      "Refinements of the cells at the four corners after the uniform ones: "
                      "each halves the corner cell, with hanging nodes (docs/fe2.md).");
    prm.declare_entry("Platens", "smooth", P::Selection("rough|smooth"),
                      "smooth: u1 free on the platens, as the frictionless DEM platens; rough: "
                      "u1 = 0.");
    prm.declare_entry("Platen rotation", "free", P::Selection("free|fixed"),
                      "free: no condition on phi on the platens; fixed: phi = 0.");
    prm.declare_entry("Side walls", "rigid", P::Selection("rigid|membrane"),
                      "rigid: as the DEM's side plates, one uniform u1 per wall under the force "
                      "p H (needs smooth platens); membrane: the pressure on freely deforming "
                      "lateral faces.");
    prm.declare_entry("Side wall contact", "bonded", P::Selection("bonded|unilateral"),
                      "With rigid side walls: bonded, every u1 DoF of a lateral face stays on "
                      "its wall; unilateral, as the DEM's plates, which push the grains but do "
                      "not pull them: where a wall would pull, the face leaves it, free and "
                      "unloaded (docs/macro.md).");
    prm.leave_subsection();
  }
  void parse(dealii::ParameterHandler& prm) {
    prm.enter_subsection("Mesh");
    cells_x = prm.get_integer("Cells in x");
    cells_y = prm.get_integer("Cells in y");
    refinements = prm.get_integer("Global refinements");
    corner_refinements = prm.get_integer("Corner refinements");
    rough_platens = prm.get("Platens") == "rough";
    fixed_platen_rotation = prm.get("Platen rotation") == "fixed";
    rigid_side_walls = prm.get("Side walls") == "rigid";
    unilateral_side_walls = prm.get("Side wall contact") == "unilateral";
    prm.leave_subsection();
    if (rigid_side_walls && rough_platens)
      throw apps::InputError("Mesh/Side walls", "rigid side walls need Mesh/Platens = smooth");
  }
};

void declare(dealii::ParameterHandler& prm) {
  prm.enter_subsection("DEM");
  apps::declare_biaxial_parameters(prm);
  prm.leave_subsection();
  MeshParameters::declare(prm);
  FiniteElementParameters::declare_parameters(prm);
  NewtonParameters::declare_parameters(prm);
  RegularizationParameters::declare_parameters(prm);
  LinearSolverParameters::declare_parameters(prm);
  LoadSteppingParameters::declare_parameters(prm);
  OutputParameters::declare_parameters(prm);
  prm.enter_subsection("Output");
  prm.declare_entry("Checkpoint interval", "60", dealii::Patterns::Double(0),
                    "Wall-clock seconds between checkpoints (checkpoint.bin, after a converged "
                    "step); one is also written at a stop and at the end. 0: only then [s].");
  prm.leave_subsection();
  ModelFactory::declare_parameters(prm);
}

std::string hms(double s) {
  const long t = static_cast<long>(s + 0.5);
  std::ostringstream os;
  os << t / 3600 << ':' << std::setw(2) << std::setfill('0') << (t / 60) % 60 << ':' << std::setw(2)
     << t % 60;
  return os.str();
}

int run(int argc, char** argv) {
  const MPI_Comm comm = MPI_COMM_WORLD;
  const bool root = dealii::Utilities::MPI::this_mpi_process(comm) == 0;
  std::string file;
  bool overwrite = false, restart = false, change_controls = false, print = false;
  long max_steps = -1;
  apps::Options options("fe2_biaxial");
  options.positional("file.prm", &file, "parameter file (default: fe2_biaxial.prm)")
      .flag("--overwrite", &overwrite, "write into a folder that holds results")
      .flag("--restart", &restart, "continue from <Output/Directory>/checkpoint.bin")
      .flag("--change-controls", &change_controls,
            "with --restart: allow other solver controls (Newton, Load stepping, Linear solver, "
            "the REV solver's) than the checkpointed run's; they are listed")
      .integer("--max-steps", &max_steps, 1,
               "stop with a checkpoint after N load steps of this run (exit status 2)")
      .flag("--print-parameters", &print, "print the documented parameters and exit");
  if (!options.parse(argc, argv))
    return 0;
  if (change_controls && !restart)
    throw apps::UsageError("--change-controls is an option of --restart\n" + options.usage());
  dealii::ParameterHandler prm;
  declare(prm);
  if (print) {
    if (root)
      prm.print_parameters(std::cout, dealii::ParameterHandler::PRM);
    return 0;
  }
  apps::read_parameter_file(prm, apps::default_parameter_file(file, "fe2_biaxial.prm"));

  micro::BiaxialParameters dem;
  apps::BiaxialRunOptions dem_run;
  prm.enter_subsection("DEM");
  try {
    apps::parse_biaxial_parameters(prm, dem, dem_run);
  } catch (const apps::InputError& e) {
    throw apps::InputError("DEM/" + e.entry,
                           std::string(e.what()).substr(std::string(e.what()).find("': ") + 3));
  }
  prm.leave_subsection();
  MeshParameters mesh;
  FiniteElementParameters fe;
  NewtonParameters newton;
  RegularizationParameters regularization;
  LinearSolverParameters solver;
  LoadSteppingParameters steps;
  OutputParameters output;
  mesh.parse(prm);
  fe.parse_parameters(prm);
  newton.parse_parameters(prm);
  regularization.parse_parameters(prm);
  solver.parse_parameters(prm);
  steps.parse_parameters(prm);
  output.parse_parameters(prm);
  output.overwrite = output.overwrite || overwrite;
  prm.enter_subsection("Output");
  const double checkpoint_interval = prm.get_double("Checkpoint interval");
  prm.leave_subsection();
  auto model = ModelFactory::create(prm);

  // The consolidated specimen: every rank reads or builds the same one (deterministic).
  const std::filesystem::path out_dir(output.directory);
  const std::string cache =
      (out_dir.parent_path() / "fe2_source" /
       ("consolidated_" + std::to_string(micro::fnv1a64(dem.fingerprint())) + ".bin"))
          .string();
  if (root)
    std::cout << "Source specimen: " << dem.grains << " grains, p = " << dem.pressure << " Pa ..."
              << std::flush;
  const auto t_source = std::chrono::steady_clock::now();
  fe2::SourceSpecimen source;
  if (root) // one rank consolidates and caches; the others then read the cache
    source = fe2::consolidated_specimen(dem, dem_run.output_directory, cache);
  MPI_Barrier(comm);
  if (!root)
    source = fe2::consolidated_specimen(dem, dem_run.output_directory, cache);
  const double box_w = source.box[1] - source.box[0], box_h = source.box[3] - source.box[2];
  if (root)
    std::cout
        << " from " << fe2::to_string(source.origin) << " (" << source.path << ", "
        << hms(std::chrono::duration<double>(std::chrono::steady_clock::now() - t_source).count())
        << "), box " << box_w << " m x " << box_h << " m\n";

  BiaxialSpecimen specimen;
  specimen.width = box_w;
  specimen.height = box_h;
  specimen.cells_x = mesh.cells_x;
  specimen.cells_y = mesh.cells_y;
  specimen.global_refinements = mesh.refinements;
  specimen.corner_refinements = mesh.corner_refinements;
  specimen.rough_platens = mesh.rough_platens;
  specimen.fixed_platen_rotation = mesh.fixed_platen_rotation;
  specimen.rigid_side_walls = mesh.rigid_side_walls;
  specimen.unilateral_side_walls = mesh.unilateral_side_walls;
  specimen.confining_pressure = dem.pressure;
  specimen.platen_displacement = -dem.final_strain * box_h;

  // The DEM material points: REVs cut from the specimen (dem rev) or periodic cells of its
  // kind of grains (dem cell); both read the consolidated specimen.
  auto* rev_model = dynamic_cast<fe2::MicroscaleModel*>(model.get());
  auto* revs = dynamic_cast<fe2::DemRevModel*>(model.get());
  [[maybe_unused]] auto* cells = dynamic_cast<fe2::DemCellModel*>(model.get());
  if (rev_model)
    rev_model->set_communicator(comm);
  if (rev_model)
    rev_model->set_source(std::make_shared<const micro::Sample>(
                              micro::sample_from_snapshot(dem, source.snapshot, true)),
                          micro::Vec2(source.box[0], source.box[2]), dem);

  std::string error;
  bool collective = false; // the error was met by every rank at once
  {
    BiaxialScenario scenario(specimen);
    CosseratProblem problem(comm, scenario, *model, fe, newton, solver,
                            specimen.global_refinements);
    problem.set_regularization(regularization);
    try {
      // Mesh and REVs first (and checked), so bad input leaves the output folder alone.
      problem.setup();
      std::ostringstream short_prm;
      prm.print_parameters(short_prm, dealii::ParameterHandler::ShortPRM);
      const std::string checkpoint = (out_dir / "checkpoint.bin").string();
      const auto lock = apps::lock_output_folder(output.directory, "fe2_biaxial", comm);
      Fe2RunRecord resumed;
      if (restart)
        resumed =
            read_fe2_checkpoint(checkpoint, short_prm.str(), problem, rev_model, change_controls);
      else
        prepare_output_directory(output.directory, output.overwrite, comm,
                                 {"(response|newton)\\.csv", "parameters\\.prm", "checkpoint\\.bin",
                                  "fe2\\.pvd", "fe2_[0-9]+\\.pvtu", "fe2_[0-9]+\\.[0-9]+\\.vtu",
                                  "comparison\\.(png|md)"});
      if (root) {
        std::ostringstream used;
        prm.print_parameters(used, dealii::ParameterHandler::PRM);
        write_file_atomically(out_dir / "parameters.prm", used.str());
      }
      const auto n_points = dealii::Utilities::MPI::sum(problem.point_inputs().size(), comm);
      problem.pcout() << "Model '" << model->name() << "'"
                      << (rev_model ? ", " + rev_model->description() : "") << " at " << n_points
                      << " quadrature points, " << steps.n_steps
                      << " load steps to eps22 = " << -dem.final_strain << "\n";
      if (revs) {
        const auto near = dealii::Utilities::MPI::sum(revs->near_wall_points(), comm);
        if (near > 0)
          problem.pcout() << "  " << near << " of them are nearer a wall than the REV radius and "
                          << "take the REV of the nearest grain whose REV lies inside the walls\n";
        const auto held = dealii::Utilities::MPI::sum(revs->affine_fallback_points(), comm);
        if (held > 0)
          problem.pcout() << "  " << held << " of them have no equilibrium in their source state "
                          << "under that constraint and keep affine (D)\n";
      }
      FieldOutput fields(output.directory, "fe2");
      Fe2Response response(problem, scenario, rev_model, dem.pressure);
      if (restart) {
        response.restore(resumed.response_csv, resumed.newton_csv);
        fields.restore(resumed.pvd);
        problem.pcout() << "Restarted from " << checkpoint << " at step " << resumed.path.step
                        << " (load factor " << resumed.path.load_factor << ")\n";
        for (const std::string& change : resumed.changed_controls)
          problem.pcout() << "  changed solver control: " << change << '\n';
      }
      // SIGUSR1 too: mpirun forwards it to every rank without killing the job (on SIGINT and
      // SIGTERM it kills the ranks after odls_base_sigkill_timeout seconds, 1 by default).
      std::signal(SIGINT, on_signal);
      std::signal(SIGTERM, on_signal);
      std::signal(SIGUSR1, on_signal);
      const auto t0 = std::chrono::steady_clock::now();
      auto last_checkpoint = t0;
      long steps_this_run = 0;
      const auto save = [&](const LoadPathState& state) {
        write_fe2_checkpoint(checkpoint, problem, rev_model,
                             Fe2RunRecord{state,
                                          short_prm.str(),
                                          response.csv(),
                                          response.newton_csv(),
                                          fields.records(),
                                          {}});
        last_checkpoint = std::chrono::steady_clock::now();
      };
      const auto after_step = [&](const LoadStepInfo& info) {
        ++steps_this_run;
        // Agreed by all ranks: a signal on any of them stops all at this step.
        const int sig = dealii::Utilities::MPI::max(static_cast<int>(stop_signal), comm);
        const bool limit = max_steps > 0 && steps_this_run >= max_steps;
        const double since =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - last_checkpoint)
                .count();
        const bool due = dealii::Utilities::MPI::max(since, comm) >= checkpoint_interval &&
                         checkpoint_interval > 0;
        if (sig != 0 || limit || due || info.state.load_factor >= 1.0)
          save(info.state);
        if (sig != 0 || (limit && info.state.load_factor < 1.0)) {
          problem.print_timing_summary(); // every rank stops here: collective
          problem.pcout() << "Stopped at step " << info.step << "; checkpoint written to "
                          << checkpoint << "; continue with --restart\n";
          throw Stopped{sig != 0 ? 128 + sig : 2};
        }
      };
      run_load_path(
          problem, steps, true,
          [&](const LoadStepInfo& info) {
            const Fe2Row row = response.record(info);
            if (root) {
              write_file_atomically(out_dir / "response.csv", response.csv());
              write_file_atomically(out_dir / "newton.csv", response.newton_csv());
            }
            if (output.vtu_interval > 0 && info.step % output.vtu_interval == 0)
              fields.write(problem, info.step, info.load_factor,
                           rev_model ? rev_model->diagnostics() : std::vector<PointField>{});
            const double elapsed =
                std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
            // Extrapolated from this process' own progress (a restart starts at its load factor).
            const double done = info.load_factor - (restart ? resumed.path.load_factor : 0.0);
            const double left = done > 0 ? elapsed * (1 - info.load_factor) / done : 0;
            std::ostringstream line;
            line << "step " << std::setw(4) << info.step << "  eps22 " << std::fixed
                 << std::setprecision(3) << 100 * row.eps22 << " %  T22 " << std::setprecision(1)
                 << row.T22 / 1e3 << " kPa  eps_v " << std::setprecision(3) << 100 * row.eps_v
                 << " %  Newton " << info.newton.iterations << "  cutbacks " << info.cutbacks
                 << "  REV fallbacks " << row.rev_fallbacks << "  quasi-static "
                 << row.rev_quasi_static << "  flowing " << row.rev_flowing << "  elapsed "
                 << hms(elapsed) << "  left ~" << hms(left) << '\n';
            problem.pcout() << line.str();
            after_step(info);
          },
          restart ? &resumed.path : nullptr);
      problem.print_timing_summary();
      problem.pcout() << "Results in " << output.directory << "\n";
    } catch (const Stopped& stop) {
      return stop.status;
    } catch (const LoadPathFailure& e) {
      error = e.what();
      collective = true;
    } catch (const std::exception& e) {
      error = e.what();
    }
  }
  if (!error.empty() && collective)
    throw apps::CollectiveError(error);
  if (!error.empty())
    throw std::runtime_error(error);
  return 0;
}

} // namespace

int main(int argc, char** argv) {
  apps::keep_freed_memory();
  return apps::mpi_main("fe2_biaxial", argc, argv, run);
}
