#pragma once
/// @file biaxial_run.h
/// The run driver of dem_biaxial (library cosmic::dem_run, no deal.II): runs a BiaxialTest to the
/// end with everything a long run needs: an output folder, the response time series, ParaView and
/// binary contact-network snapshots, progress on the terminal, checkpoints (periodic and on a stop
/// request), restart, and blow-up reports.
///
/// Output folder layout:
///   response.csv         compression stage, one row every `response_interval` steps
///   consolidation.csv    the same columns for the consolidation stage (strains from the start)
///   grains.pvd, contacts.pvd   ParaView collections of vtu/grains_NNNN.vtu, vtu/contacts_NNNN.vtu
///   snapshots/snapshot_NNNN.bin   binary contact networks (docs/snapshot-format.md)
///   checkpoint.bin       the whole state, for --restart
///   parameters.prm       the input of the run
/// Snapshot NNNN is taken at |eps22| = NNNN * snapshot_strain_interval (0000: consolidated).
/// Every file is written atomically (temp + rename): a crash never leaves a truncated file.

#include <cosmic/micro/biaxial.h>
#include <csignal>
#include <cstdint>
#include <iosfwd>
#include <string>

namespace cosmic::apps {

struct BiaxialRunOptions {
  std::string output_directory = "output/dem_biaxial";
  std::int64_t response_interval = 200;      ///< steps between response rows
  double snapshot_strain_interval = 0.0025;  ///< |eps22| between snapshots
  std::int64_t checkpoint_interval = 100000; ///< steps between checkpoints (0: only on stop)
  double progress_interval = 2.0;            ///< wall-clock seconds between progress lines
  bool restart = false;                      ///< continue from output_directory/checkpoint.bin
  bool overwrite = false;                    ///< allow writing into a folder that holds results
  std::int64_t max_steps = -1; ///< stop (with a checkpoint) after this many steps of this run
  /// Polled every step; when it becomes non-zero, a checkpoint is written and the run returns.
  const volatile std::sig_atomic_t* stop_flag = nullptr;
  std::ostream* log = nullptr; ///< progress and messages (std::cout if null)
  std::string parameters_text; ///< written to parameters.prm in the folder (if not empty)
};

/// Exit status of run_biaxial.
enum class RunStatus : int { finished = 0, stopped = 2, blow_up = 3 };

/// Runs (or, with options.restart, continues) the test. Throws std::runtime_error for I/O
/// problems and refused folders; returns blow_up after reporting the step, grain and the last
/// checkpoint.
RunStatus run_biaxial(micro::BiaxialTest& test, const BiaxialRunOptions& options);

/// The CSV header of response.csv / consolidation.csv.
std::string response_csv_header();

} // namespace cosmic::apps
