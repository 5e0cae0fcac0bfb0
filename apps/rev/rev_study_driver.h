#pragma once
/// @file rev_study_driver.h
/// The study program of rev_study (library cosmic::rev_study_driver, no deal.II): the REV study
/// of the seed paper (section 6.3, Figs. 7-11) on the output folder of a biaxial run
/// (apps/dem/biaxial_run.h): REVs of several sizes around ~1500 basis particles, evaluated at
/// every snapshot; CSV and ParaView output; one basis particle inside the first shear band and
/// one outside; the macro link <T>_22 (REV average) against the platen T22.
///
/// Output folder (every file written atomically):
///   basis_particles.csv   index, grain, x, y (reference state = snapshot 0)
///   rev_<n>.csv           one row per snapshot and basis particle for REV_n (long format)
///   rev_<n>.pvd, vtu/rev_<n>_NNNN.vtu   point data on the basis particles
///   band_particles.csv    the basis particles picked inside / outside the first band
///   band_measure.csv      the rotation measure of every basis particle (shear_band.h)
///   macro_link.csv        per snapshot: platen T22, volume-weighted mean <T>_22 per size, ratio
///   summary.txt           mean member counts, band detection, timings

#include <iosfwd>
#include <string>
#include <vector>

namespace cosmic::apps {

struct RevStudyOptions {
  std::string input_directory;               ///< a biaxial output folder (response.csv, snapshots/)
  std::string output_directory;              ///< where the study goes
  bool overwrite = false;                    ///< allow writing into a folder that holds files
  std::vector<int> sizes{5, 19};             ///< REV diameters in mean grain diameters
  int basis_count = 1500;                    ///< target number of basis particles
  double wall_margin = 2.0;                  ///< basis particles this far from the walls [d]
  int inside_grain = -1, outside_grain = -1; ///< band particles; -1: pick automatically
  double stress_drop_fraction = 0.15; ///< first band: |T22| falls below (1 - this) of its peak
  double rotation_window = 0.01;      ///< |eps22| span after the peak over which rotation sums
  double smoothing_radius = 2.0;      ///< neighbourhood of the rotation measure [d]
  bool write_vtu = true;
  int threads = 1;
  std::ostream* log = nullptr; ///< progress (std::cout if null)
};

/// Runs the study. Throws std::runtime_error with a clear message for a missing or refused
/// folder, unreadable response.csv, no snapshots, and a snapshot that is truncated, of another
/// format version, corrupt, or of another run (run id or grain count differing from snapshot 0).
void run_rev_study(const RevStudyOptions& options);

} // namespace cosmic::apps
