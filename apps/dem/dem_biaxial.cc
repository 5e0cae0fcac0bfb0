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

#include <csignal>
#include <iostream>
#include <sstream>
#include <string>

namespace {

volatile std::sig_atomic_t stop_signal = 0;

extern "C" void on_signal(int sig) {
  stop_signal = sig;
}

int usage(const char* argv0) {
  std::cerr << "usage: " << argv0
            << " [file.prm] [--restart] [--overwrite] [--threads N] [--max-steps N]\n"
            << "       " << argv0 << " --print-parameters\n";
  return 1;
}

} // namespace

int main(int argc, char** argv) {
  using namespace cosmic;
  try {
    std::string file;
    bool restart = false, overwrite = false, print = false;
    int threads = 0;
    long max_steps = -1;
    for (int a = 1; a < argc; ++a) {
      const std::string arg = argv[a];
      if (arg == "--restart")
        restart = true;
      else if (arg == "--overwrite")
        overwrite = true;
      else if (arg == "--print-parameters")
        print = true;
      else if ((arg == "--threads" || arg == "--max-steps") && a + 1 < argc) {
        const auto n = apps::integer_option(arg, argv[++a], arg == "--threads" ? 1 : 0);
        if (!n)
          return 1;
        if (arg == "--threads")
          threads = static_cast<int>(*n);
        else
          max_steps = *n;
      } else if (!arg.empty() && arg[0] == '-')
        return usage(argv[0]);
      else if (file.empty())
        file = arg;
      else
        return usage(argv[0]);
    }

    dealii::ParameterHandler prm;
    apps::declare_biaxial_parameters(prm);
    if (print) {
      prm.print_parameters(std::cout, dealii::ParameterHandler::PRM);
      return 0;
    }
    if (!file.empty())
      apps::read_parameter_file(prm, file);
    micro::BiaxialParameters params;
    micro::BiaxialRunOptions run;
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
    const micro::RunStatus status = micro::run_biaxial(test, run);
    if (status == micro::RunStatus::stopped && stop_signal != 0)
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
