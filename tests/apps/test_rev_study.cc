// The REV study on a small synthetic run folder: it runs and writes its files; bad snapshots
// (truncated, another format version, another run) and an occupied output folder are refused
// with clear messages; band particles and stress drops are found.
#include "biaxial_run.h"
#include "common/expect_error.h"
#include "common/relaxed_packing.h"
#include "common/temp_dir.h"
#include "rev_study_driver.h"
#include "shear_band.h"

#include <cosmic/coupling/rev_output.h>
#include <cosmic/micro/atomic_file.h>
#include <cosmic/micro/snapshot_io.h>
#include <filesystem>
#include <fstream>
#include <sstream>

using namespace cosmic;
using test::read_all;
namespace fs = std::filesystem;

namespace {

/// A run folder with response.csv and three snapshots of the relaxed packing.
void make_run(const fs::path& dir) {
  fs::create_directories(dir / "snapshots");
  micro::ContactNetworkSnapshot s = test::relaxed_packing().snapshot;
  std::ostringstream csv;
  csv << apps::response_csv_header() << '\n'; // the columns of a dem_biaxial run
  for (int k = 0; k < 3; ++k) {
    s.step = 1000 + 100 * k;
    char name[64];
    std::snprintf(name, sizeof name, "snapshot_%04d.bin", k);
    micro::write_snapshot((dir / "snapshots" / name).string(), s);
    csv << s.step << ",0,0," << -0.001 * k << ",0,-1e5," << (k == 2 ? -5e4 : -1e5 - k)
        << ",0,4,0,0\n";
  }
  micro::write_file_atomically((dir / "response.csv").string(), csv.str());
}

apps::RevStudyOptions options(const test::TempDir& t) {
  apps::RevStudyOptions o;
  o.input_directory = t.file("run");
  o.output_directory = t.file("study");
  o.basis_count = 40;
  o.sizes = {3, 5};
  static std::ostringstream sink; // keeps the test output short
  o.log = &sink;
  return o;
}

} // namespace

TEST(RevStudy, RunsOnARunFolderAndRefusesToOverwrite) {
  test::TempDir t;
  make_run(t.path() / "run");
  const auto o = options(t);
  apps::run_rev_study(o);
  for (const char* f :
       {"basis_particles.csv", "rev_3.csv", "rev_5.csv", "rev_5.pvd", "macro_link.csv",
        "band_particles.csv", "band_measure.csv", "summary.txt", "vtu/rev_5_0002.vtu"})
    EXPECT_TRUE(fs::exists(t.path() / "study" / f)) << f;
  const std::string rev5 = read_all(t.path() / "study" / "rev_5.csv");
  EXPECT_EQ(rev5.rfind(coupling::rev_csv_header(), 0), 0u);
  EXPECT_NE(read_all(t.path() / "study" / "summary.txt").find("REV_5 mean_members"),
            std::string::npos);
  test::expect_runtime_error([&] { apps::run_rev_study(o); }, {"already holds files"});
  auto again = o;
  again.overwrite = true;
  EXPECT_NO_THROW(apps::run_rev_study(again));
}

TEST(RevStudy, RefusesTruncatedSnapshot) {
  test::TempDir t;
  make_run(t.path() / "run");
  const fs::path f = t.path() / "run" / "snapshots" / "snapshot_0001.bin";
  fs::resize_file(f, fs::file_size(f) - 100);
  test::expect_runtime_error([&] { apps::run_rev_study(options(t)); },
                             {"snapshot_0001.bin", "truncated"});
}

TEST(RevStudy, RefusesSnapshotOfAnotherFormatVersion) {
  test::TempDir t;
  make_run(t.path() / "run");
  const fs::path f = t.path() / "run" / "snapshots" / "snapshot_0002.bin";
  std::string bytes = read_all(f);
  bytes[8] = 2; // format version field (little-endian uint32 at offset 8)
  micro::write_file_atomically(f.string(), bytes);
  test::expect_runtime_error([&] { apps::run_rev_study(options(t)); },
                             {"snapshot_0002.bin", "version 2"});
}

TEST(RevStudy, RefusesSnapshotOfAnotherRun) {
  test::TempDir t;
  make_run(t.path() / "run");
  micro::ContactNetworkSnapshot s = test::relaxed_packing().snapshot;
  s.run_id = 12345;
  micro::write_snapshot((t.path() / "run" / "snapshots" / "snapshot_0001.bin").string(), s);
  test::expect_runtime_error([&] { apps::run_rev_study(options(t)); },
                             {"snapshot_0001.bin", "belongs to run"});
}

TEST(RevStudy, RefusesAMissingReferenceSnapshotAndAnUnparseableResponse) {
  test::TempDir t;
  make_run(t.path() / "run");
  fs::remove(t.path() / "run" / "snapshots" / "snapshot_0000.bin");
  test::expect_runtime_error([&] { apps::run_rev_study(options(t)); },
                             {"snapshot_0000.bin", "is missing", "snapshot_0001.bin"});
  test::TempDir u;
  make_run(u.path() / "run");
  std::string csv = read_all(u.path() / "run" / "response.csv");
  csv.replace(csv.find(",-1e5,"), 6, ",-1eX5,");
  micro::write_file_atomically((u.path() / "run" / "response.csv").string(), csv);
  test::expect_runtime_error([&] { apps::run_rev_study(options(u)); },
                             {"response.csv", "line 2", "field 6", "'-1eX5' is not a number"});
}

TEST(RevStudy, RefusesMissingInput) {
  test::TempDir t;
  auto o = options(t);
  test::expect_runtime_error([&] { apps::run_rev_study(o); }, {"response.csv"});
  make_run(t.path() / "run");
  fs::remove_all(t.path() / "run" / "snapshots");
  test::expect_runtime_error([&] { apps::run_rev_study(o); }, {"no snapshots"});
}

TEST(RevStudy, FirstStressDrop) {
  const std::vector<double> t22 = {-100, -200, -280, -279, -275, -200, -150, -160};
  const auto d = apps::first_stress_drop(t22, 0.15);
  EXPECT_EQ(d.peak, 2);
  EXPECT_EQ(d.drop, 5);
  EXPECT_EQ(apps::first_stress_drop({-1, -2, -3, -2.9}, 0.15).peak, -1);
}

TEST(RevStudy, BandParticlesFollowTheRotationAndCanBeOverridden) {
  // A row of grains; those near x = 5 rotate.
  std::vector<micro::Vec2> x;
  std::vector<double> from, to;
  for (int k = 0; k < 20; ++k) {
    x.emplace_back(k, 0);
    from.push_back(0.1);
    // the band at x = 5, and a little rotation at x = 12 (inside grain 10's wide neighbourhood)
    to.push_back(0.1 + (std::abs(k - 5) <= 1 ? 0.5 : 0.0) + (k == 12 ? 0.05 : 0.0));
  }
  const std::vector<int> basis = {1, 5, 10, 18};
  const auto b = apps::pick_band_particles(x, basis, from, to, 1.5, 3.0);
  EXPECT_EQ(basis[b.inside], 5);
  EXPECT_EQ(basis[b.outside], 18);
  const auto u = apps::pick_band_particles(x, basis, from, to, 1.5, 3.0, 10, 1);
  EXPECT_EQ(basis[u.inside], 10);
  EXPECT_EQ(basis[u.outside], 1);
  test::expect_runtime_error([&] { apps::pick_band_particles(x, basis, from, to, 1.5, 3.0, 7); },
                             {"not a basis particle"});
}
