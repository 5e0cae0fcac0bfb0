// The biaxial test at small size: consolidation reaches rest and stays there, the side-wall servo
// holds the confining pressure during compression, runs are reproducible, and a run stopped at
// a checkpoint and restarted writes the same results as an uninterrupted one.
#include <cosmic/micro/biaxial.h>
#include <cosmic/micro/biaxial_run.h>
#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <sstream>

using namespace cosmic::micro;
namespace fs = std::filesystem;

namespace {

BiaxialParameters small(int grains = 200) {
  BiaxialParameters p;
  p.grains = grains;
  p.width = 0.04 * std::sqrt(grains / 2500.0); // same grain size as the default
  p.threads = 1;
  p.inertial_number = 1e-3;
  return p;
}

void consolidate(BiaxialTest& t) {
  while (t.stage() == BiaxialTest::Stage::consolidation)
    t.advance();
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("cosmic_test_" + name);
  fs::remove_all(d);
  return d;
}

} // namespace

TEST(Biaxial, ConsolidatedPackingStaysAtRest) {
  BiaxialTest t(small());
  consolidate(t);
  const BiaxialParameters& p = t.parameters();
  const Sample& s = t.sample();
  // At the switch every wall carries p within the tolerance.
  for (int w = 0; w < 4; ++w)
    EXPECT_NEAR(s.walls().normal_force(w) / s.walls().loaded_length(w), p.pressure,
                p.consolidation_pressure_tolerance * p.pressure);
  // Hold the walls where they are and let it sit: the grains must not move.
  BiaxialTest rest = t;
  Sample& r = rest.sample();
  for (auto& w : r.walls().wall)
    w.control = WallControl::fixed;
  std::vector<Vec2> x0(r.size());
  for (int g = 0; g < r.size(); ++g)
    x0[g] = r.position(g);
  const double ke0 = r.kinetic_energy();
  r.run(5000);
  double max_move = 0;
  for (int g = 0; g < r.size(); ++g)
    max_move = std::max(max_move, (r.position(g) - x0[g]).norm());
  EXPECT_LT(max_move, 1e-3 * rest.mean_diameter());
  EXPECT_LE(r.kinetic_energy(), std::max(ke0, 1e-12));
  EXPECT_LT(r.diagnostics().unbalanced_force_ratio, p.consolidation_unbalanced_force);
}

TEST(Biaxial, SideWallsHoldTheConfiningPressure) {
  // Compression to 2 % at I = 1e-3: after the first 0.2 % the side-wall stress stays within
  // 10 % of p, and its mean within 2 %.
  BiaxialParameters p = small(400);
  p.final_strain = 0.02;
  BiaxialTest t(p);
  consolidate(t);
  double sum = 0, worst = 0;
  int n = 0;
  while (t.stage() != BiaxialTest::Stage::done) {
    t.advance();
    if (t.sample().step_count() % 50)
      continue;
    const BiaxialResponse r = t.response();
    if (-r.eps22 < 0.002)
      continue;
    const double dev = (-r.T11 - p.pressure) / p.pressure;
    worst = std::max(worst, std::abs(dev));
    sum += dev;
    ++n;
  }
  ASSERT_GT(n, 20);
  std::printf("side-wall stress: worst deviation %.3f, mean %.4f of p\n", worst, sum / n);
  EXPECT_LT(worst, 0.10);
  EXPECT_LT(std::abs(sum / n), 0.02);
  // And the specimen really was compressed and resisted.
  EXPECT_LT(t.response().T22, -1.5 * p.pressure);
}

TEST(Biaxial, SameSeedSameResultOtherSeedOtherResult) {
  auto run = [](std::uint64_t seed, int threads) {
    BiaxialParameters p = small();
    p.seed = seed;
    p.threads = threads;
    p.final_strain = 0.002;
    BiaxialTest t(p);
    while (t.stage() != BiaxialTest::Stage::done)
      t.advance();
    return t.response();
  };
  const BiaxialResponse a = run(3, 1), b = run(3, 2), c = run(4, 1);
  EXPECT_EQ(a.step, b.step);
  EXPECT_EQ(a.T22, b.T22); // bitwise, also across thread counts
  EXPECT_EQ(a.eps11, b.eps11);
  EXPECT_NE(a.T22, c.T22);
}

TEST(BiaxialRun, RestartWritesTheSameResultsAsAnUninterruptedRun) {
  BiaxialParameters p = small(150);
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
    EXPECT_EQ(slurp(a / f), slurp(b / f)) << f << " differs after restart";
  }
}

// A corrupt checkpoint is refused, never used (before the checksum, most single-byte flips
// restarted silently with other results, some crashed); so is a restart with another output
// spacing, which would mix two in one folder.
TEST(BiaxialRun, CorruptCheckpointOrOtherOutputSpacingIsRefused) {
  BiaxialParameters p = small(100);
  BiaxialRunOptions o;
  std::ostringstream quiet;
  o.log = &quiet;
  o.progress_interval = 1e9;
  o.output_directory = fresh_dir("corrupt").string();
  o.max_steps = 20;
  {
    BiaxialTest t(p);
    ASSERT_EQ(run_biaxial(t, o), RunStatus::stopped);
  }
  const fs::path cp = fs::path(o.output_directory) / "checkpoint.bin";
  const std::string good = slurp(cp);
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
  BiaxialParameters p = small(100);
  BiaxialRunOptions o;
  std::ostringstream quiet;
  o.log = &quiet;
  o.output_directory = fresh_dir("refuse").string();
  o.max_steps = 10;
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
  BiaxialParameters p = small(100);
  BiaxialRunOptions o;
  std::ostringstream quiet;
  o.log = &quiet;
  o.output_directory = fresh_dir("own_files").string();
  o.max_steps = 10;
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
    EXPECT_EQ(slurp(dir / mine), "mine\n") << mine;
  EXPECT_FALSE(fs::exists(dir / "vtu/grains_0007.vtu"));
  EXPECT_FALSE(fs::exists(dir / "snapshots/snapshot_0009.bin"));
  EXPECT_NE(slurp(dir / "parameters.prm"), "# another run\n");
}

TEST(BiaxialRun, BlowUpIsReportedWithStepAndGrain) {
  BiaxialParameters p = small(100);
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
