#pragma once
/// @file source_specimen.h
/// The microstructure of FE²: the consolidated specimen of the pure-DEM biaxial test, from the
/// same parameters (generator, grain count, box, p, E/p, seed, disorder), so that FE² and
/// dem_biaxial start from the same grains.

#include <cosmic/micro/biaxial.h>
#include <cosmic/micro/snapshot.h>
#include <string>

namespace cosmic::fe2 {

/// Where the consolidated state came from.
enum class SourceOrigin { dem_run, cache, consolidated_here };

struct SourceSpecimen {
  micro::ContactNetworkSnapshot snapshot; ///< the consolidated state (walls at rest)
  SourceOrigin origin = SourceOrigin::consolidated_here;
  std::string path; ///< the file it was read from or written to
  /// The box [x_left, x_right] x [y_bottom, y_top] of the consolidated walls [m].
  double box[4] = {0, 0, 0, 0};
};

/// The consolidated state for the parameters `p`, taken, in this order, from
/// - `dem_directory`/snapshots/snapshot_0000.bin, a dem_biaxial output folder (if not empty);
///   a snapshot of another run (another run id, i.e. other parameters) is refused;
/// - the cache file `cache_path`, if it exists and holds this run's state;
/// - otherwise the consolidation is run here (stage 1 of micro::BiaxialTest) and written to
///   `cache_path` (atomically).
/// Throws std::runtime_error naming the file on a mismatch or a read error.
SourceSpecimen consolidated_specimen(const micro::BiaxialParameters& p,
                                     const std::string& dem_directory,
                                     const std::string& cache_path);

const char* to_string(SourceOrigin o);

} // namespace cosmic::fe2
