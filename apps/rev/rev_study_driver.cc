#include "rev_study_driver.h"

#include "shear_band.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cosmic/coupling/basis_particles.h>
#include <cosmic/coupling/homogenization.h>
#include <cosmic/coupling/rev_output.h>
#include <cosmic/micro/atomic_file.h>
#include <cosmic/micro/snapshot_io.h>
#include <cosmic/micro/vtk_output.h>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <stdexcept>

namespace cosmic::apps {

namespace fs = std::filesystem;
using namespace coupling;

namespace {

struct Response {
  std::vector<double> step, eps22, t22;
  /// Linear interpolation of column `v` at `s` (clamped).
  double at(const std::vector<double>& v, double s) const {
    if (step.empty())
      return NAN;
    if (s <= step.front())
      return v.front();
    if (s >= step.back())
      return v.back();
    const auto it = std::upper_bound(step.begin(), step.end(), s);
    const std::size_t k = static_cast<std::size_t>(it - step.begin());
    const double w = (s - step[k - 1]) / (step[k] - step[k - 1]);
    return (1 - w) * v[k - 1] + w * v[k];
  }
};

Response read_response(const fs::path& file) {
  std::ifstream in(file);
  if (!in)
    throw std::runtime_error("cannot open '" + file.string() +
                             "': is the input folder a biaxial output folder?");
  std::string line;
  std::getline(in, line);
  std::vector<std::string> cols;
  {
    std::stringstream ss(line);
    std::string c;
    while (std::getline(ss, c, ','))
      cols.push_back(c);
  }
  auto col = [&](const std::string& name) {
    const auto it = std::find(cols.begin(), cols.end(), name);
    if (it == cols.end())
      throw std::runtime_error("'" + file.string() + "' has no column '" + name + "'");
    return static_cast<std::size_t>(it - cols.begin());
  };
  const std::size_t cs = col("step"), ce = col("eps22"), ct = col("T22");
  Response r;
  int row = 1;
  while (std::getline(in, line)) {
    ++row;
    if (line.empty())
      continue;
    std::vector<double> v;
    std::stringstream ss(line);
    std::string c;
    while (std::getline(ss, c, ',')) {
      char* end = nullptr;
      const double x = std::strtod(c.c_str(), &end);
      if (c.empty() || end != c.c_str() + c.size())
        throw std::runtime_error("'" + file.string() + "' line " + std::to_string(row) +
                                 ", field " + std::to_string(v.size() + 1) + ": '" + c +
                                 "' is not a number");
      v.push_back(x);
    }
    if (v.size() != cols.size())
      throw std::runtime_error("'" + file.string() + "' line " + std::to_string(row) + " has " +
                               std::to_string(v.size()) + " fields, expected " +
                               std::to_string(cols.size()));
    r.step.push_back(v[cs]);
    r.eps22.push_back(v[ce]);
    r.t22.push_back(v[ct]);
  }
  if (r.step.size() < 2)
    throw std::runtime_error("'" + file.string() + "' holds fewer than two rows");
  return r;
}

std::vector<fs::path> list_snapshots(const fs::path& dir) {
  std::vector<fs::path> out;
  if (fs::is_directory(dir))
    for (const auto& e : fs::directory_iterator(dir)) {
      const std::string name = e.path().filename().string();
      if (name.rfind("snapshot_", 0) == 0 && e.path().extension() == ".bin")
        out.push_back(e.path());
    }
  std::sort(out.begin(), out.end());
  if (out.empty())
    throw std::runtime_error("no snapshots/snapshot_NNNN.bin in '" + dir.parent_path().string() +
                             "'");
  return out;
}

void prepare_output(const RevStudyOptions& o) {
  const fs::path out(o.output_directory);
  bool holds = false; // anything but the run's lock (apps/common/folder_lock.h)
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(out, ec))
    holds = holds || e.path().filename() != ".cosmic-lock";
  if (holds && !o.overwrite)
    throw std::runtime_error("output folder '" + out.string() +
                             "' already holds files; choose another or allow overwriting "
                             "(--overwrite / Output/Overwrite = true)");
  // --overwrite: the study's own files go first (those of other REV sizes too), so that no
  // result of an earlier study stays beside the new ones; a user's other files stay.
  if (fs::exists(out)) {
    micro::remove_matching_files(
        out.string(), R"(rev_[0-9]+\.(csv|pvd)|basis_particles\.csv|macro_link\.csv|)"
                      R"(band_(measure|particles)\.csv|summary\.txt|fig[0-9]+[a-z]*_.*\.png)");
    micro::remove_matching_files((out / "vtu").string(), R"(rev_[0-9]+_[0-9]+\.vtu)");
  }
  fs::create_directories(out / "vtu");
}

} // namespace

void run_rev_study(const RevStudyOptions& o) {
  std::ostream& log = o.log ? *o.log : std::cout;
  const auto t_start = std::chrono::steady_clock::now();
  if (o.sizes.empty())
    throw std::runtime_error("no REV sizes given");
  const fs::path in(o.input_directory);
  const Response response = read_response(in / "response.csv");
  const std::vector<fs::path> files = list_snapshots(in / "snapshots");

  // Reference state: snapshot 0 fixes the run, the basis particles and the memberships.
  if (files.front().filename() != "snapshot_0000.bin")
    throw std::runtime_error(
        "the reference state '" + (in / "snapshots" / "snapshot_0000.bin").string() +
        "' is missing (the first snapshot there is '" + files.front().filename().string() + "')");
  const micro::ContactNetworkSnapshot ref = micro::read_snapshot(files.front().string());
  const double d = mean_equal_area_diameter(ref);
  // An REV must fit in the specimen: its diameter n d below the longer side of the box.
  const double box = std::max(ref.wall_position[1] - ref.wall_position[0],
                              ref.wall_position[3] - ref.wall_position[2]);
  for (int n : o.sizes)
    if (n * d >= box)
      throw std::runtime_error("'REV/Sizes': REV_" + std::to_string(n) + " (diameter " +
                               std::to_string(n * d) + " m) does not fit in the specimen (" +
                               std::to_string(box) + " m along its longer side)");
  prepare_output(o);
  const fs::path out(o.output_directory);
  const std::vector<int> basis =
      select_basis_particles(ref.centre, ref.wall_position, o.basis_count, o.wall_margin * d);
  RevSet revs;
  for (int n : o.sizes) {
    if (n < 1)
      throw std::runtime_error("REV size " + std::to_string(n) + " must be >= 1");
    for (int g : basis)
      revs.add(g, 0.5 * n * d, ref.centre, n, 2.5 * d);
  }
  const std::size_t nb = basis.size(), ns = o.sizes.size(), nt = files.size();
  log << "REV study: " << ref.grain_count() << " grains, d = " << d << " m, " << nb
      << " basis particles, " << ns << " sizes, " << nt << " snapshots\n";

  {
    std::ostringstream os;
    os << std::setprecision(10) << "index,grain,x,y\n";
    for (std::size_t b = 0; b < nb; ++b)
      os << b << ',' << basis[b] << ',' << ref.centre[basis[b]].x() << ','
         << ref.centre[basis[b]].y() << '\n';
    micro::write_file_atomically((out / "basis_particles.csv").string(), os.str());
  }

  Homogenizer h(revs);
  std::vector<std::vector<RevResult>> results(nt);
  std::vector<std::vector<double>> rotation(nt);
  std::vector<std::int64_t> steps(nt);
  std::vector<double> eps(nt), t22(nt);
  std::vector<micro::PvdCollection> pvd(ns);
  double eval_seconds = 0;
  for (std::size_t k = 0; k < nt; ++k) {
    const micro::ContactNetworkSnapshot s =
        k == 0 ? ref : micro::read_snapshot(files[k].string(), ref.run_id);
    if (s.grain_count() != ref.grain_count())
      throw std::runtime_error("'" + files[k].string() + "' has " +
                               std::to_string(s.grain_count()) + " grains, snapshot 0 has " +
                               std::to_string(ref.grain_count()) + ": not the same run");
    const auto t0 = std::chrono::steady_clock::now();
    h.evaluate(s, results[k], {false, o.threads});
    eval_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    rotation[k] = s.rotation;
    steps[k] = s.step;
    eps[k] = response.at(response.eps22, static_cast<double>(s.step));
    t22[k] = response.at(response.t22, static_cast<double>(s.step));
    if (o.write_vtu)
      for (std::size_t z = 0; z < ns; ++z) {
        char name[64];
        std::snprintf(name, sizeof name, "vtu/rev_%d_%04zu.vtu", o.sizes[z], k);
        write_rev_vtu((out / name).string(), s, basis, results[k].data() + z * nb, s.time, s.step);
        pvd[z].add_and_write(s.time, name,
                             (out / ("rev_" + std::to_string(o.sizes[z]) + ".pvd")).string());
      }
    log << "  snapshot " << k << "/" << nt - 1 << "  eps22 = " << eps[k] << '\n' << std::flush;
  }

  // Per-size CSV (long format) and mean member counts.
  std::vector<double> mean_members(ns, 0), mean_boundary(ns, 0);
  for (std::size_t z = 0; z < ns; ++z) {
    std::ostringstream os;
    os << std::setprecision(9);
    os << rev_csv_header() << '\n';
    for (std::size_t k = 0; k < nt; ++k)
      for (std::size_t b = 0; b < nb; ++b) {
        const RevResult& r = results[k][z * nb + b];
        write_rev_csv_row(os, static_cast<int>(k), steps[k], eps[k], static_cast<int>(b), basis[b],
                          ref.centre[basis[b]], r);
        if (k == 0) {
          mean_members[z] += r.members / static_cast<double>(nb);
          mean_boundary[z] += r.boundary_particles / static_cast<double>(nb);
        }
      }
    micro::write_file_atomically((out / ("rev_" + std::to_string(o.sizes[z]) + ".csv")).string(),
                                 os.str());
  }

  // Macro link: volume-weighted mean of <T>_22 over the REVs of each size.
  {
    std::ostringstream os;
    os << std::setprecision(9) << "snapshot,step,eps22,T22_platen";
    for (int n : o.sizes)
      os << ",T22_rev" << n << ",ratio_rev" << n;
    os << '\n';
    for (std::size_t k = 0; k < nt; ++k) {
      os << k << ',' << steps[k] << ',' << eps[k] << ',' << t22[k];
      for (std::size_t z = 0; z < ns; ++z) {
        double sv = 0, st = 0;
        for (std::size_t b = 0; b < nb; ++b) {
          const RevResult& r = results[k][z * nb + b];
          if (r.status == RevStatus::ok) {
            sv += r.volume;
            st += r.volume * r.stress(1, 1);
          }
        }
        const double mean = sv > 0 ? st / sv : NAN;
        os << ',' << mean << ',' << mean / t22[k];
      }
      os << '\n';
    }
    micro::write_file_atomically((out / "macro_link.csv").string(), os.str());
  }

  // Band particles: largest / smallest accumulated rotation over the window after the peak.
  const StressDrop drop = first_stress_drop(response.t22, o.stress_drop_fraction);
  std::size_t before = 0, after = nt - 1;
  if (drop.peak >= 0) {
    const double peak_step = response.step[drop.peak];
    for (std::size_t k = 0; k < nt; ++k)
      if (steps[k] <= peak_step)
        before = k;
    for (std::size_t k = nt; k-- > before;)
      if (std::abs(eps[k]) >= std::abs(eps[before]) + o.rotation_window)
        after = k;
  }
  const BandParticles band = pick_band_particles(
      ref.centre, basis, rotation[before], rotation[after], o.smoothing_radius * d,
      0.5 * *std::max_element(o.sizes.begin(), o.sizes.end()) * d, o.inside_grain, o.outside_grain);
  {
    // The rotation measure of every basis particle: lets scripts split band and rest.
    std::ostringstream os;
    os << std::setprecision(8) << "index,grain,rotation_measure\n";
    for (std::size_t b = 0; b < nb; ++b)
      os << b << ',' << basis[b] << ',' << band.measure[b] << '\n';
    micro::write_file_atomically((out / "band_measure.csv").string(), os.str());
  }
  {
    std::ostringstream os;
    os << std::setprecision(10) << "role,index,grain,x,y,rotation_measure,snapshot_from,"
       << "snapshot_to,eps22_from,eps22_to,chosen_by\n";
    const char* role[2] = {"inside", "outside"};
    const int idx[2] = {band.inside, band.outside};
    const bool user[2] = {o.inside_grain >= 0, o.outside_grain >= 0};
    for (int q = 0; q < 2; ++q)
      os << role[q] << ',' << idx[q] << ',' << basis[idx[q]] << ',' << ref.centre[basis[idx[q]]].x()
         << ',' << ref.centre[basis[idx[q]]].y() << ',' << band.measure[idx[q]] << ',' << before
         << ',' << after << ',' << eps[before] << ',' << eps[after] << ','
         << (user[q] ? "user" : "rotation") << '\n';
    micro::write_file_atomically((out / "band_particles.csv").string(), os.str());
  }

  std::ostringstream sum;
  sum << std::setprecision(6);
  sum << "grains " << ref.grain_count() << "\nmean_equal_area_diameter_m " << d
      << "\nbasis_particles " << nb << "\nsnapshots " << nt << '\n';
  for (std::size_t z = 0; z < ns; ++z)
    sum << "REV_" << o.sizes[z] << " mean_members " << mean_members[z] << " mean_boundary "
        << mean_boundary[z] << '\n';
  if (drop.peak >= 0)
    sum << "first_stress_drop peak_eps22 " << response.eps22[drop.peak] << " peak_T22 "
        << response.t22[drop.peak] << " drop_eps22 " << response.eps22[drop.drop] << '\n';
  else
    sum << "first_stress_drop none (|T22| never fell by " << o.stress_drop_fraction << ")\n";
  sum << "band_rotation_window snapshots " << before << " " << after << '\n';
  sum << "inside grain " << basis[band.inside] << " outside grain " << basis[band.outside] << '\n';
  sum << "evaluation_seconds_total " << eval_seconds << " per_snapshot " << eval_seconds / nt
      << " threads " << o.threads << '\n';
  sum << "wall_seconds "
      << std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count() << '\n';
  micro::write_file_atomically((out / "summary.txt").string(), sum.str());
  log << sum.str();
}

} // namespace cosmic::apps
