// dem_local_strain: the strain a neighbourhood of grains of a dem_biaxial run has undergone,
// as an REV at its centre would be asked it (docs/fe2.md, "How far an REV dilates").
//
//   dem_local_strain [--input DIR] [--snapshot K] [--size N] [--output FILE]
//
// DIR (default output/dem_biaxial) holds snapshots/snapshot_0000.bin (the consolidated state,
// the reference) and snapshot_K.bin (default: the last one). Around every grain whose
// neighbourhood of radius N d / 2 (N default 5: the REV_5 radius, d the mean equal-area
// diameter) lies inside the walls, the displacement gradient H that best maps the reference
// offsets of the neighbours' centres to their current ones (least squares, x_j - x_i = (I + H)
// (X_j - X_i)) gives the strain an REV there would be asked: gamma = H (small strain, as the
// REV's boundary motion u = gamma X), eps_v = H11 + H22, and the shear
// g = 2 sqrt(((H11 - H22) / 2)^2 + ((H12 + H21) / 2)^2). Writes FILE (default
// DIR/local_strain_K.csv: x, y, eps_v, shear, H and the area change J - 1 per grain) and prints, in
// bins of the shear, the neighbourhoods' count and their mean and largest eps_v: the DEM's own
// dilatancy, which the REVs' and cells' paths at constant p (rev_shear_study) can be set beside.
#include "cli.h"
#include "local_strain.h"
#include "options.h"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cosmic/coupling/rev_set.h>
#include <cosmic/micro/snapshot_io.h>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

namespace {

using namespace cosmic;

std::string snapshot_name(const std::string& dir, long k) {
  std::ostringstream s;
  s << dir << "/snapshots/snapshot_" << std::setw(4) << std::setfill('0') << k << ".bin";
  return s.str();
}

} // namespace

int main(int argc, char** argv) {
  std::string input = "output/dem_biaxial", output;
  long snapshot = -1, size = 5;
  apps::Options options("dem_local_strain");
  options.text("--input", &input, "the dem_biaxial output folder", "DIR")
      .integer("--snapshot", &snapshot, 1,
               "the snapshot to compare with snapshot 0 (default: last)")
      .integer("--size", &size, 1, "neighbourhood diameter in mean grain diameters (REV_N)")
      .text("--output", &output, "the table (default: DIR/local_strain_K.csv)", "FILE");
  try {
    if (!options.parse(argc, argv))
      return 0;
  } catch (const apps::UsageError& e) {
    std::cerr << "error: " << e.what() << '\n';
    return 1;
  }
  try {
    if (snapshot < 0) {
      for (long k = 1; std::filesystem::exists(snapshot_name(input, k)); ++k)
        snapshot = k;
      if (snapshot < 0)
        throw std::runtime_error("no snapshot after snapshot_0000.bin in " + input + "/snapshots");
    }
    const auto ref = micro::read_snapshot(snapshot_name(input, 0));
    const auto cur = micro::read_snapshot(snapshot_name(input, snapshot), ref.run_id);
    if (cur.grain_count() != ref.grain_count())
      throw std::runtime_error("the snapshots have different grain counts");
    const double d = coupling::mean_equal_area_diameter(ref),
                 radius = 0.5 * static_cast<double>(size) * d;
    const double h0 = ref.wall_position[3] - ref.wall_position[2];
    const double w0 = ref.wall_position[1] - ref.wall_position[0];
    const double eps22 = (cur.wall_position[3] - cur.wall_position[2]) / h0 - 1;
    const double eps11 = (cur.wall_position[1] - cur.wall_position[0]) / w0 - 1;
    if (output.empty())
      output = input + "/local_strain_" + std::to_string(snapshot) + ".csv";
    std::ofstream csv(output);
    if (!csv)
      throw std::runtime_error("cannot write " + output);
    csv << "grain,x,y,eps_v,shear,H11,H12,H21,H22,area_change\n";
    // Bins of the shear, 0.05 wide, to 1.
    constexpr int bins = 20;
    std::vector<long> count(bins + 1, 0);
    std::vector<double> sum(bins + 1, 0), largest(bins + 1, -1e300);
    Eigen::Matrix2d mean = Eigen::Matrix2d::Zero();
    const auto strains = apps::local_strains(ref, cur, radius);
    for (const auto& s : strains) {
      const double ev = s.volumetric(), shear = s.shear();
      csv << s.grain << ',' << s.position.x() << ',' << s.position.y() << ',' << ev << ',' << shear
          << ',' << s.H(0, 0) << ',' << s.H(0, 1) << ',' << s.H(1, 0) << ',' << s.H(1, 1) << ','
          << s.area_change() << '\n';
      const int b = std::min(bins, static_cast<int>(shear / 0.05));
      ++count[b];
      sum[b] += ev;
      largest[b] = std::max(largest[b], ev);
      mean += s.H;
    }
    const long neighbourhoods = static_cast<long>(strains.size());
    if (neighbourhoods == 0)
      throw std::runtime_error("no neighbourhood of radius " + std::to_string(radius) +
                               " m lies inside the walls");
    mean /= static_cast<double>(neighbourhoods);
    std::printf("snapshot %ld: eps22 %.3f %%, eps11 %.3f %% (walls); %ld neighbourhoods of "
                "radius %.2f mm (REV_%ld, d = %.3f mm)\n",
                snapshot, 100 * eps22, 100 * eps11, neighbourhoods, 1e3 * radius, size, 1e3 * d);
    std::printf("mean over them: H11 %.3f %%, H22 %.3f %%, H12 %.3f %%, H21 %.3f %%\n",
                100 * mean(0, 0), 100 * mean(1, 1), 100 * mean(0, 1), 100 * mean(1, 0));
    std::printf("%-12s %8s %10s %10s\n", "shear", "count", "eps_v mean", "eps_v max");
    for (int b = 0; b <= bins; ++b)
      if (count[b] > 0) {
        char label[32];
        if (b < bins)
          std::snprintf(label, sizeof label, "%.2f-%.2f", 0.05 * b, 0.05 * (b + 1));
        else
          std::snprintf(label, sizeof label, ">= %.2f", 0.05 * bins);
        std::printf("%-12s %8ld %9.2f%% %9.2f%%\n", label, count[b],
                    100 * sum[b] / static_cast<double>(count[b]), 100 * largest[b]);
      }
    std::printf("Written: %s\n", output.c_str());
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << '\n';
    return 1;
  }
}
