// rev_tangent_check: the condensed tangent of the REV material point against central finite
// differences of its converged (Newton) response, on REVs cut from a snapshot of a dem_biaxial
// run: one inside the first shear band, one outside (the rotation measure of rev_study), and
// `--count` more spread over the specimen.
//
//   rev_tangent_check [--input DIR] [--snapshot N] [--size n] [--count K]
//
// DIR (default output/dem_biaxial) holds parameters.prm and snapshots/snapshot_NNNN.bin; N
// (default 12, eps22 = -3 % of the default run) is the sheared state, snapshot_0000.bin the
// reference. Each REV is first equilibrated at zero drive and committed, then evaluated with the
// tangent for one increment (gamma11 = 0.4e-4, gamma12 = 0.1e-4, gamma22 = -1e-4,
// kappa = (1, -1) 1e-5 / d); the differences use steps of 1e-7 (1e-7 / d for kappa) about that
// state. Prints one row per REV: the path, the largest relative column error of the stress
// rows and of the couple rows, the asymmetry of the stress block. Exit status 1 if a column
// error exceeds 1 % or the input is bad.
#include "../dem/biaxial_parameters.h"
#include "cli.h"
#include "options.h"
#include "shear_band.h"

#include <algorithm>
#include <cosmic/coupling/basis_particles.h>
#include <cosmic/coupling/rev_material_point.h>
#include <cosmic/micro/snapshot_io.h>
#include <cstdio>
#include <filesystem>
#include <iostream>

namespace {

using namespace cosmic;
using Vector6 = Eigen::Matrix<double, 6, 1>;

const auto components = coupling::RevMaterialPoint::components;

struct Check {
  std::string path;
  double stress_error = 0, couple_error = 0, asymmetry = 0;
  int members = 0;
  bool all_newton = true;
};

Check check_rev(const micro::Sample& source, int basis, double radius, double d) {
  coupling::RevMaterialPoint point(source, basis, radius);
  Check out;
  out.members = point.members();
  const auto& r0 = point.evaluate(coupling::CosseratKinematics{});
  out.path = coupling::to_string(r0.path);
  point.commit();
  coupling::CosseratKinematics k;
  k.strain << 0.4e-4, 0.1e-4, 0, -1e-4;
  k.curvature = micro::Vec2(1e-5, -1e-5) / d;
  const auto res = point.evaluate(k, true);
  out.path += std::string("/") + coupling::to_string(res.path);
  const Eigen::Matrix<double, 6, 6> C = res.tangent;
  for (int c = 0; c < 6; ++c) {
    const double h = c < 4 ? 1e-7 : 1e-7 / d;
    coupling::CosseratKinematics kp = k, km = k;
    if (c < 4) {
      kp.strain(c / 2, c % 2) += h;
      km.strain(c / 2, c % 2) -= h;
    } else {
      kp.curvature(c - 4) += h;
      km.curvature(c - 4) -= h;
    }
    const auto& rp = point.evaluate(kp);
    out.all_newton &= rp.path == coupling::RevSolvePath::newton;
    const Vector6 fp = components(rp.average);
    const auto& rm = point.evaluate(km);
    out.all_newton &= rm.path == coupling::RevSolvePath::newton;
    const Vector6 fd = (fp - components(rm.average)) / (2 * h);
    out.stress_error = std::max(out.stress_error,
                                (C.col(c).head<4>() - fd.head<4>()).norm() / fd.head<4>().norm());
    out.couple_error = std::max(out.couple_error,
                                (C.col(c).tail<2>() - fd.tail<2>()).norm() / fd.tail<2>().norm());
  }
  const Eigen::Matrix4d S = C.topLeftCorner<4, 4>();
  out.asymmetry = (S - S.transpose()).norm() / S.norm();
  return out;
}

} // namespace

int main(int argc, char** argv) {
  std::string input = "output/dem_biaxial";
  long snapshot = 12, size = 5, count = 6;
  apps::Options options("rev_tangent_check");
  options.text("--input", &input, "the dem_biaxial output folder", "DIR")
      .integer("--snapshot", &snapshot, 1, "the sheared snapshot to check")
      .integer("--size", &size, 3, "REV size n")
      .integer("--count", &count, 0, "REVs spread over the specimen besides the band ones");
  try {
    if (!options.parse(argc, argv))
      return 0;
  } catch (const apps::UsageError& e) {
    std::cerr << "error: " << e.what();
    return 1;
  }
  try {
    const micro::BiaxialParameters bp = apps::read_biaxial_run(input);
    char name[64];
    std::snprintf(name, sizeof name, "/snapshots/snapshot_%04ld.bin", snapshot);
    const auto snap = micro::read_snapshot(input + name);
    const auto ref = micro::read_snapshot(input + "/snapshots/snapshot_0000.bin", snap.run_id);
    const micro::Sample source = micro::sample_from_snapshot(bp, snap, true);
    const double d = source.mean_equal_area_diameter();
    const double radius = 0.5 * static_cast<double>(size) * d;
    const auto basis =
        coupling::select_basis_particles(ref.centre, ref.wall_position, 400, radius + 0.5 * d);
    const auto band =
        apps::pick_band_particles(ref.centre, basis, ref.rotation, snap.rotation, 2 * d, radius);
    if (basis.empty())
      throw std::runtime_error("no grain lies " + std::to_string(radius + 0.5 * d) +
                               " m or more from every wall: the specimen is too small for REV_" +
                               std::to_string(size));
    std::vector<std::pair<std::string, int>> picks = {{"inside band", basis[band.inside]},
                                                      {"outside band", basis[band.outside]}};
    for (long i = 0; i < count; ++i)
      picks.emplace_back("spread", basis[(i * basis.size()) / std::max(1L, count)]);
    std::printf("REV_%ld of %s, snapshot %ld (eps22 step %lld), mean diameter %.4g m\n", size,
                input.c_str(), snapshot, static_cast<long long>(snap.step), d);
    std::printf("%-13s %6s %7s  %-30s %12s %12s %10s\n", "where", "grain", "members",
                "path (zero drive / increment)", "err stress", "err couple", "asym C_TT");
    bool ok = true;
    for (const auto& [where, g] : picks) {
      const Check c = check_rev(source, g, radius, d);
      std::printf("%-13s %6d %7d  %-30s %12.2e %12.2e %10.2e%s\n", where.c_str(), g, c.members,
                  c.path.c_str(), c.stress_error, c.couple_error, c.asymmetry,
                  c.all_newton ? "" : "  (a difference left the Newton path)");
      ok &= c.stress_error < 1e-2 && c.couple_error < 1e-2;
    }
    return ok ? 0 : 1;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  }
}
