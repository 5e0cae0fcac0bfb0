// The run driver of dem_biaxial on a small specimen: a run stopped at a checkpoint and
// restarted writes the same results as an uninterrupted one; corrupt checkpoints, other output
// spacings and folders holding results are refused; --overwrite removes only the run's own
// files; a blow-up is reported.
#include "biaxial_run.h"
#include "common/small_biaxial.h"
#include "common/temp_dir.h"

#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <sstream>

using namespace cosmic::micro;
using cosmic::apps::BiaxialRunOptions;
using cosmic::apps::run_biaxial;
using cosmic::apps::RunStatus;
using cosmic::test::read_all;
using cosmic::test::small_biaxial;
namespace fs = std::filesystem;

namespace {

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("cosmic_test_" + name);
  fs::remove_all(d);
  return d;
}

/// Options of a run into the fresh folder `name`, its progress into a sink nobody reads.
BiaxialRunOptions quiet_options(const std::string& name, std::int64_t max_steps = -1) {
  static std::ostringstream sink;
  BiaxialRunOptions o;
  o.log = &sink;
  o.output_directory = fresh_dir(name).string();
  o.max_steps = max_steps;
  return o;
}

} // namespace

TEST(BiaxialRun, RestartWritesTheSameResultsAsAnUninterruptedRun) {
  BiaxialParameters p = small_biaxial(150);
  p.final_strain = 0.004;
  BiaxialRunOptions o;
  o.response_interval = 100;
  o.snapshot_strain_interval = 0.001;
  o.checkpoint_interval = 0;
  o.progress_interval = 1e9;
  std::ostringstream quiet;
  o.log = &quiet;

  o.output_directory = fresh_dir("whole").string();
  std::int64_t consolidation_steps = 0, total_steps = 0;
  {
    BiaxialTest t(p);
    ASSERT_EQ(run_biaxial(t, o), RunStatus::finished);
    consolidation_steps = t.stage_start_step();
    total_steps = t.sample().step_count();
  }
  ASSERT_GT(total_steps - consolidation_steps, 100);
  BiaxialRunOptions o2 = o;
  o2.output_directory = fresh_dir("pieces").string();
  // Stop once in consolidation and once in compression, then finish.
  const std::int64_t first = consolidation_steps / 2;
  const std::int64_t second = (consolidation_steps + total_steps) / 2 - first;
  bool restart = false;
  for (std::int64_t chunk : {first, second}) {
    BiaxialTest t(p);
    o2.max_steps = chunk;
    o2.restart = restart;
    ASSERT_EQ(run_biaxial(t, o2), RunStatus::stopped);
    restart = true;
  }
  {
    BiaxialTest t(p);
    o2.max_steps = -1;
    o2.restart = true;
    ASSERT_EQ(run_biaxial(t, o2), RunStatus::finished);
  }
  const fs::path a = o.output_directory, b = o2.output_directory;
  for (const char* f :
       {"response.csv", "consolidation.csv", "grains.pvd", "snapshots/snapshot_0000.bin",
        "snapshots/snapshot_0003.bin", "vtu/grains_0002.vtu"}) {
    ASSERT_TRUE(fs::exists(a / f)) << f;
    EXPECT_EQ(read_all(a / f), read_all(b / f)) << f << " differs after restart";
  }
}

// A corrupt checkpoint is refused, never used (before the checksum, most single-byte flips
// restarted silently with other results, some crashed); so is a restart with another output
// spacing, which would mix two in one folder.
TEST(BiaxialRun, CorruptCheckpointOrOtherOutputSpacingIsRefused) {
  BiaxialParameters p = small_biaxial(100);
  BiaxialRunOptions o = quiet_options("corrupt", 20);
  o.progress_interval = 1e9;
  {
    BiaxialTest t(p);
    ASSERT_EQ(run_biaxial(t, o), RunStatus::stopped);
  }
  const fs::path cp = fs::path(o.output_directory) / "checkpoint.bin";
  const std::string good = read_all(cp);
  ASSERT_GT(good.size(), 1000u);
  o.restart = true;
  const auto restart_error = [&](const BiaxialRunOptions& opt) -> std::string {
    BiaxialTest t(p);
    try {
      run_biaxial(t, opt);
    } catch (const std::runtime_error& e) {
      return e.what();
    }
    return "";
  };
  for (int i = 0; i < 20; ++i) {
    std::string bad = good;
    const std::size_t at = (i * 7919 + 13) % bad.size();
    bad[at] = static_cast<char>(bad[at] ^ 0x5a);
    std::ofstream(cp, std::ios::binary | std::ios::trunc) << bad;
    const std::string e = restart_error(o);
    EXPECT_NE(e, "") << "a flip of byte " << at << " was accepted";
    EXPECT_NE(e.find("checkpoint.bin"), std::string::npos) << e;
  }
  std::ofstream(cp, std::ios::binary | std::ios::trunc) << good;
  BiaxialRunOptions other = o;
  other.snapshot_strain_interval *= 2;
  EXPECT_NE(restart_error(other).find("Output/Snapshot strain interval"), std::string::npos)
      << restart_error(other);
  EXPECT_EQ(restart_error(o), ""); // the intact checkpoint restarts
}

TEST(BiaxialRun, RefusesToOverwriteResults) {
  BiaxialParameters p = small_biaxial(100);
  BiaxialRunOptions o = quiet_options("refuse", 10);
  {
    BiaxialTest t(p);
    run_biaxial(t, o);
  }
  BiaxialTest t(p);
  try {
    run_biaxial(t, o);
    FAIL() << "a folder with results was overwritten";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("already holds results"), std::string::npos);
  }
  o.overwrite = true;
  EXPECT_EQ(run_biaxial(t, o), RunStatus::stopped);
}

// --overwrite removes only what a run writes: a user's files beside them, and in vtu/ and
// snapshots/, stay (before, vtu/ and snapshots/ were removed whole); a folder with only a
// parameters.prm of another run counts as holding results.
TEST(BiaxialRun, OverwriteRemovesOnlyTheRunsOwnFiles) {
  BiaxialParameters p = small_biaxial(100);
  BiaxialRunOptions o = quiet_options("own_files", 10);
  const fs::path dir = o.output_directory;
  fs::create_directories(dir / "vtu");
  fs::create_directories(dir / "snapshots");
  std::ofstream(dir / "parameters.prm") << "# another run\n";
  {
    BiaxialTest t(p);
    EXPECT_THROW(run_biaxial(t, o), std::runtime_error);
  }
  for (const char* mine : {"notes.txt", "vtu/my_mesh.vtu", "snapshots/keep.bin"})
    std::ofstream(dir / mine) << "mine\n";
  std::ofstream(dir / "vtu/grains_0007.vtu") << "stale\n";
  std::ofstream(dir / "snapshots/snapshot_0009.bin") << "stale\n";
  o.overwrite = true;
  BiaxialTest t(p);
  EXPECT_EQ(run_biaxial(t, o), RunStatus::stopped);
  for (const char* mine : {"notes.txt", "vtu/my_mesh.vtu", "snapshots/keep.bin"})
    EXPECT_EQ(read_all(dir / mine), "mine\n") << mine;
  EXPECT_FALSE(fs::exists(dir / "vtu/grains_0007.vtu"));
  EXPECT_FALSE(fs::exists(dir / "snapshots/snapshot_0009.bin"));
  EXPECT_NE(read_all(dir / "parameters.prm"), "# another run\n");
}

TEST(BiaxialRun, BlowUpIsReportedWithStepAndGrain) {
  BiaxialParameters p = small_biaxial(100);
  p.max_overlap_ratio = 1e-4; // any real contact exceeds it
  BiaxialRunOptions o;
  std::ostringstream log;
  o.log = &log;
  o.output_directory = fresh_dir("blowup").string();
  BiaxialTest t(p);
  EXPECT_EQ(run_biaxial(t, o), RunStatus::blow_up);
  EXPECT_NE(log.str().find("BLOW-UP"), std::string::npos);
  EXPECT_NE(log.str().find("grain"), std::string::npos);
  EXPECT_NE(log.str().find("last checkpoint"), std::string::npos);
}
