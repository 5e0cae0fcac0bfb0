#pragma once
// Shared main() and command-line handling of the macro apps: `app [file.prm] [--overwrite]`.
// Without a file, the app's default .prm is taken from the working directory if present,
// else from the source folder of the apps (COSMIC_MACRO_APP_DIR).
#include <deal.II/base/mpi.h>
#include <exception>
#include <filesystem>
#include <iostream>
#include <stdexcept>
#include <string>

namespace cosmic::apps {

struct CommandLine {
  std::string parameter_file;
  bool overwrite = false;
  bool help = false;
};

inline CommandLine parse_command_line(int argc, char** argv, const std::string& default_prm) {
  CommandLine cl;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--overwrite")
      cl.overwrite = true;
    else if (a == "--help" || a == "-h")
      cl.help = true;
    else if (!a.empty() && a[0] == '-')
      throw std::invalid_argument("unknown option '" + a + "' (try --help)");
    else if (cl.parameter_file.empty())
      cl.parameter_file = a;
    else
      throw std::invalid_argument("more than one parameter file given ('" + cl.parameter_file +
                                  "', '" + a + "')");
  }
  if (cl.parameter_file.empty())
    cl.parameter_file = std::filesystem::exists(default_prm)
                            ? default_prm
                            : std::string(COSMIC_MACRO_APP_DIR) + "/" + default_prm;
  return cl;
}

/// A relative path in a parameter file is relative to the parameter file's folder.
inline std::string relative_to(const std::string& prm_file, const std::string& path) {
  if (path.empty() || std::filesystem::path(path).is_absolute())
    return path;
  return (std::filesystem::path(prm_file).parent_path() / path).lexically_normal().string();
}

/// The apps' main(): MPI initialized and finalized around `run(argc, argv)`, one thread per
/// rank; an exception is reported as "<app>: error: <what>" with exit status 1.
template <class Run>
int mpi_main(const char* app, int argc, char** argv, Run run) {
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << app << ": error: " << e.what() << std::endl;
    return 1;
  }
}

} // namespace cosmic::apps
