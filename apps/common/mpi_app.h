#pragma once
// Shared main() and command-line handling of the MPI apps (macro_*, fe2_biaxial):
// `app [file.prm] [--overwrite]`. Without a file, the app's default .prm is taken from the
// working directory if present, else from the app's source folder (COSMIC_APP_DIR).
#include "folder_lock.h"
#include "options.h"
#include "parameter_file.h"

#include <deal.II/base/mpi.h>
#include <exception>
#include <filesystem>
#include <iostream>
#include <memory>
#include <stdexcept>
#include <string>

namespace cosmic::apps {

/// `file` if given, else the app's default .prm from the working directory if present, else
/// from the source folder of the apps (COSMIC_APP_DIR).
inline std::string default_parameter_file(const std::string& file, const std::string& default_prm) {
  if (!file.empty())
    return file;
  return std::filesystem::exists(default_prm) ? default_prm
                                              : std::string(COSMIC_APP_DIR) + "/" + default_prm;
}

struct CommandLine {
  std::string parameter_file;
  bool overwrite = false;
  bool help = false;
};

/// `app [file.prm] [--overwrite] [--help]` (options.h).
inline CommandLine parse_command_line(int argc, char** argv, const std::string& default_prm) {
  CommandLine cl;
  Options o(argc > 0 ? std::filesystem::path(argv[0]).filename().string() : "app");
  o.positional("file.prm", &cl.parameter_file, "parameter file (default: " + default_prm + ")")
      .flag("--overwrite", &cl.overwrite, "write into a folder that holds results");
  cl.help = !o.parse(argc, argv);
  cl.parameter_file = default_parameter_file(cl.parameter_file, default_prm);
  return cl;
}

/// A relative path in a parameter file is relative to the parameter file's folder.
inline std::string relative_to(const std::string& prm_file, const std::string& path) {
  if (path.empty() || std::filesystem::path(path).is_absolute())
    return path;
  return (std::filesystem::path(prm_file).parent_path() / path).lexically_normal().string();
}

/// An error that every rank meets at once (after a collective agreement, e.g. a load path
/// that cannot go on): reported once, by rank 0, and every rank exits 1.
struct CollectiveError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Rank 0 takes the lock of the output folder (folder_lock.h) for the life of the returned
/// object; a refusal is thrown on every rank.
inline std::unique_ptr<FolderLock> lock_output_folder(const std::string& folder,
                                                      const std::string& app, MPI_Comm comm) {
  std::unique_ptr<FolderLock> lock;
  std::string error;
  if (dealii::Utilities::MPI::this_mpi_process(comm) == 0) {
    try {
      lock = std::make_unique<FolderLock>(folder, app);
    } catch (const std::exception& e) {
      error = e.what();
    }
  }
  error = dealii::Utilities::MPI::broadcast(comm, error, 0);
  if (!error.empty())
    throw std::runtime_error(error);
  return lock;
}

/// The apps' main(): MPI initialized and finalized around `run(argc, argv)`, one thread per
/// rank. An exception is reported as "<app>: error: <what>" with exit status 1. Bad input
/// (InputError, UsageError) is found alike on every rank: rank 0 reports it and all return.
/// Any other exception may be one rank's alone (a failed write, a fault): that rank reports
/// it and, with several ranks, aborts the job, so that no rank waits forever for it.
template <class Run>
int mpi_main(const char* app, int argc, char** argv, Run run) {
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  const unsigned int rank = dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD);
  const unsigned int size = dealii::Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD);
  const auto everyones = [&](const std::exception& e) { // met alike by every rank
    if (rank == 0)
      std::cerr << app << ": error: " << e.what() << std::endl;
    return 1;
  };
  try {
    return run(argc, argv);
  } catch (const InputError& e) {
    return everyones(e);
  } catch (const UsageError& e) {
    return everyones(e);
  } catch (const CollectiveError& e) {
    return everyones(e);
  } catch (const std::exception& e) {
    std::cerr << app << ": error" << (size > 1 ? " on rank " + std::to_string(rank) : "") << ": "
              << e.what() << std::endl;
    if (size > 1)
      MPI_Abort(MPI_COMM_WORLD, 1);
    return 1;
  }
}

} // namespace cosmic::apps
