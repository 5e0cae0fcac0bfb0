// dem_biaxial: the pure-DEM biaxial test of Ehlers et al. (2003), section 6.2.
//
//   dem_biaxial [file.prm] [--restart] [--overwrite] [--threads N] [--max-steps N]
//   dem_biaxial --print-parameters      (the default .prm, documented)
//
// Without a file the declared defaults are used (they equal apps/dem/dem_biaxial.prm).
// Exit status: 0 finished, 1 bad input or error, 2 stopped with a checkpoint (--max-steps),
// 3 numerical blow-up, 130/143 interrupted by SIGINT/SIGTERM (checkpoint written).
#include "biaxial_parameters.h"
#include "cli.h"
#include "folder_lock.h"
#include "options.h"

#include <csignal>
#include <iostream>
#include <sstream>
#include <string>

namespace {

volatile std::sig_atomic_t stop_signal = 0;

extern "C" void on_signal(int sig) {
  stop_signal = sig;
}

} // namespace

int main(int argc, char** argv) {
  using namespace cosmic;
  try {
    std::string file;
    bool restart = false, overwrite = false, print = false;
    long threads = 0, max_steps = -1;
    apps::Options options("dem_biaxial");
    options.positional("file.prm", &file, "parameter file (default: the built-in defaults)")
        .flag("--restart", &restart, "continue from <Output/Directory>/checkpoint.bin")
        .flag("--overwrite", &overwrite, "replace the results in the output folder")
        .integer("--threads", &threads, 1, "OpenMP threads (overrides Numerics/Threads)")
        .integer("--max-steps", &max_steps, 0,
                 "stop with a checkpoint after N steps of this run (exit status 2)")
        .flag("--print-parameters", &print, "print the documented parameters and exit");
    if (!options.parse(argc, argv))
      return 0;

    dealii::ParameterHandler prm;
    apps::declare_biaxial_parameters(prm);
    if (print) {
      prm.print_parameters(std::cout, dealii::ParameterHandler::PRM);
      return 0;
    }
    if (!file.empty())
      apps::read_parameter_file(prm, file);
    micro::BiaxialParameters params;
    apps::BiaxialRunOptions run;
    apps::parse_biaxial_parameters(prm, params, run);
    if (threads > 0)
      params.threads = threads;
    run.restart = restart;
    run.overwrite = overwrite;
    run.max_steps = max_steps;
    run.stop_flag = &stop_signal;

    micro::BiaxialTest test(params);
    apps::check_biaxial_test(test);

    std::signal(SIGINT, on_signal);
    std::signal(SIGTERM, on_signal);
    std::ostringstream os;
    prm.print_parameters(os, dealii::ParameterHandler::PRM);
    run.parameters_text = os.str();
    const apps::FolderLock lock(run.output_directory, "dem_biaxial");
    const apps::RunStatus status = apps::run_biaxial(test, run);
    if (status == apps::RunStatus::stopped && stop_signal != 0)
      return 128 + stop_signal;
    return static_cast<int>(status);
  } catch (const cosmic::apps::InputError& e) {
    std::cerr << "error: " << e.what() << '\n';
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << '\n';
    return 1;
  }
}
