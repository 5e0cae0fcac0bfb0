#include "biaxial_run.h"

#include <chrono>
#include <cmath>
#include <cosmic/micro/atomic_file.h>
#include <cosmic/micro/binary_io.h>
#include <cosmic/micro/checked_file.h>
#include <cosmic/micro/snapshot_io.h>
#include <cosmic/micro/vtk_output.h>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

namespace cosmic::apps {

namespace fs = std::filesystem;
using namespace micro;

std::string response_csv_header() {
  return "step,time,eps11,eps22,eps_v,T11,T22,kinetic_energy,coordination,max_overlap_ratio,"
         "unbalanced_force";
}

namespace {

constexpr char run_magic[9] = "COSMRUN1";
constexpr std::uint32_t run_version = 2; // 2: size and CRC-32 (checked_file.h)

std::string format_duration(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0)
    return "?";
  const long s = std::lround(seconds);
  char buf[32];
  std::snprintf(buf, sizeof buf, "%ld:%02ld:%02ld", s / 3600, (s / 60) % 60, s % 60);
  return buf;
}

std::string csv(const std::vector<BiaxialResponse>& rows) {
  std::ostringstream os;
  os.precision(10);
  os << response_csv_header() << '\n';
  for (const BiaxialResponse& r : rows)
    os << r.step << ',' << r.time << ',' << r.eps11 << ',' << r.eps22 << ',' << r.eps_v << ','
       << r.T11 << ',' << r.T22 << ',' << r.kinetic_energy << ',' << r.coordination << ','
       << r.max_overlap_ratio << ',' << r.unbalanced_force << '\n';
  return os.str();
}

class Runner {
public:
  Runner(BiaxialTest& test, const BiaxialRunOptions& o)
      : test_(test), opt_(o), log_(o.log ? *o.log : std::cout), dir_(o.output_directory),
        run_id_(fnv1a64(test.parameters().fingerprint())) {}

  RunStatus run();

private:
  void prepare_folder();
  void load_checkpoint();
  void write_checkpoint();
  void write_tables() const;
  void write_snapshot(int index);
  void record_row();
  void progress(bool force);
  void report_consolidated();
  void summary();

  BiaxialTest& test_;
  const BiaxialRunOptions& opt_;
  std::ostream& log_;
  fs::path dir_;
  std::uint64_t run_id_;
  // run state, part of the checkpoint
  std::vector<BiaxialResponse> consolidation_rows_, compression_rows_;
  std::vector<double> snapshot_times_;
  std::int64_t last_checkpoint_step_ = -1;
  // this process only
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
  std::chrono::steady_clock::time_point last_progress_ = start_;
  std::int64_t steps_this_run_ = 0;
  std::int64_t steps_at_progress_ = 0;
  double rate_ = 0; ///< smoothed steps per second
};

void Runner::prepare_folder() {
  const char* results[] = {"response.csv", "consolidation.csv", "checkpoint.bin",
                           "grains.pvd",   "contacts.pvd",      "parameters.prm"};
  if (fs::exists(dir_)) {
    for (const char* r : results)
      if (fs::exists(dir_ / r)) {
        if (!opt_.overwrite)
          throw std::runtime_error(
              "output folder '" + dir_.string() + "' already holds results (" + r +
              "); choose another 'Output/Directory', continue it with --restart, or replace it "
              "with --overwrite");
      }
    if (opt_.overwrite) {
      // Only what a run writes: a user's own files, and folders, stay.
      remove_matching_files(dir_.string(), R"(((response|consolidation)\.csv|checkpoint\.bin|)"
                                           R"((grains|contacts)\.pvd|parameters\.prm))");
      remove_matching_files((dir_ / "vtu").string(), R"((grains|contacts)_[0-9]+\.vtu)");
      remove_matching_files((dir_ / "snapshots").string(), R"(snapshot_[0-9]+\.bin)");
    }
  }
  fs::create_directories(dir_ / "vtu");
  fs::create_directories(dir_ / "snapshots");
}

void Runner::write_checkpoint() {
  const std::string path = (dir_ / "checkpoint.bin").string();
  write_checked_file(path, run_magic, run_version, [&](std::ostream& os) {
    binary::put(os, run_id_);
    binary::put(os, opt_.response_interval);
    binary::put(os, opt_.snapshot_strain_interval);
    binary::put(os, consolidation_rows_);
    binary::put(os, compression_rows_);
    binary::put(os, snapshot_times_);
    test_.save(os);
  });
  last_checkpoint_step_ = test_.sample().step_count();
}

void Runner::load_checkpoint() {
  const fs::path path = dir_ / "checkpoint.bin";
  if (!fs::exists(path))
    throw std::runtime_error("--restart: no checkpoint '" + path.string() + "'");
  std::istringstream is(
      read_checked_file(path.string(), run_magic, run_version, "biaxial run checkpoint"),
      std::ios::binary);
  try {
    std::uint64_t id = 0;
    binary::get(is, id, "run id");
    if (id != run_id_)
      throw std::runtime_error("it belongs to a run with other parameters (run id " +
                               std::to_string(id) + ", these parameters give " +
                               std::to_string(run_id_) + ")");
    // The output spacing is part of the run: a restart with another one would mix two.
    std::int64_t response_interval = 0;
    double snapshot_interval = 0;
    binary::get(is, response_interval, "response interval");
    binary::get(is, snapshot_interval, "snapshot interval");
    if (response_interval != opt_.response_interval)
      throw std::runtime_error("'Output/Response interval' was " +
                               std::to_string(response_interval) + " in the run, is now " +
                               std::to_string(opt_.response_interval));
    if (snapshot_interval != opt_.snapshot_strain_interval)
      throw std::runtime_error("'Output/Snapshot strain interval' was " +
                               std::to_string(snapshot_interval) + " in the run, is now " +
                               std::to_string(opt_.snapshot_strain_interval));
    binary::get(is, consolidation_rows_, "response");
    binary::get(is, compression_rows_, "response");
    binary::get(is, snapshot_times_, "snapshot list");
    test_.load(is);
    if (is.peek() != std::char_traits<char>::eof())
      throw std::runtime_error("trailing bytes after the state");
  } catch (const std::exception& e) {
    throw std::runtime_error("cannot restart from '" + path.string() + "': " + e.what());
  }
  last_checkpoint_step_ = test_.sample().step_count();
  log_ << "restarted from " << path.string() << " at step " << last_checkpoint_step_ << '\n';
}

void Runner::write_tables() const {
  write_file_atomically((dir_ / "consolidation.csv").string(), csv(consolidation_rows_));
  if (test_.stage() != BiaxialTest::Stage::consolidation)
    write_file_atomically((dir_ / "response.csv").string(), csv(compression_rows_));
}

void Runner::write_snapshot(int index) {
  char name[32];
  std::snprintf(name, sizeof name, "%04d", index);
  const ContactNetworkSnapshot s = test_.sample().snapshot(run_id_);
  const std::string grains = std::string("vtu/grains_") + name + ".vtu";
  const std::string contacts = std::string("vtu/contacts_") + name + ".vtu";
  micro::write_snapshot((dir_ / "snapshots" / (std::string("snapshot_") + name + ".bin")).string(),
                        s);
  write_grains_vtu((dir_ / grains).string(), s);
  write_contacts_vtu((dir_ / contacts).string(), s);
  snapshot_times_.push_back(s.time);
  PvdCollection g, c;
  for (std::size_t k = 0; k < snapshot_times_.size(); ++k) {
    std::snprintf(name, sizeof name, "%04zu", k);
    g.add(snapshot_times_[k], std::string("vtu/grains_") + name + ".vtu");
    c.add(snapshot_times_[k], std::string("vtu/contacts_") + name + ".vtu");
  }
  g.write((dir_ / "grains.pvd").string());
  c.write((dir_ / "contacts.pvd").string());
}

void Runner::record_row() {
  auto& rows =
      test_.stage() == BiaxialTest::Stage::consolidation ? consolidation_rows_ : compression_rows_;
  const BiaxialResponse r = test_.response();
  if (rows.empty() || rows.back().step != r.step)
    rows.push_back(r);
}

void Runner::progress(bool force) {
  const auto now = std::chrono::steady_clock::now();
  const double since = std::chrono::duration<double>(now - last_progress_).count();
  if (!force && since < opt_.progress_interval)
    return;
  last_progress_ = now;
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const BiaxialResponse r = test_.response();
  // Speed over the last interval, smoothed: the estimate follows a machine whose load changes.
  const double interval_rate = (steps_this_run_ - steps_at_progress_) / std::max(since, 1e-9);
  steps_at_progress_ = steps_this_run_;
  rate_ = rate_ > 0 ? 0.7 * rate_ + 0.3 * interval_rate : interval_rate;
  const double rate = rate_;
  char line[256];
  if (test_.stage() == BiaxialTest::Stage::consolidation) {
    const BiaxialParameters& p = test_.parameters();
    std::snprintf(line, sizeof line,
                  "consolidation  step %9lld  p11 %7.1f kPa  p22 %7.1f kPa  unbalanced %.1e "
                  "(< %.0e)  %6.0f steps/s  elapsed %s",
                  static_cast<long long>(r.step), -r.T11 / 1e3, -r.T22 / 1e3, r.unbalanced_force,
                  p.consolidation_unbalanced_force, rate, format_duration(elapsed).c_str());
  } else {
    const double strain = -r.eps22;
    const double strain_per_step =
        test_.compression_strain_rate() * test_.sample().parameters().time_step;
    const double steps_left = (test_.parameters().final_strain - strain) / strain_per_step;
    const double left = std::max(steps_left, 0.0) / std::max(rate, 1e-9);
    std::snprintf(line, sizeof line,
                  "compression    step %9lld  eps22 %6.3f %%  T22 %8.1f kPa  T11 %7.1f kPa  "
                  "%6.0f steps/s  elapsed %s  left ~%s",
                  static_cast<long long>(r.step), 100 * r.eps22, r.T22 / 1e3, r.T11 / 1e3, rate,
                  format_duration(elapsed).c_str(), format_duration(left).c_str());
  }
  log_ << line << std::endl;
  write_tables();
}

void Runner::report_consolidated() {
  const BiaxialResponse r = test_.response();
  const Walls& w = test_.sample().walls();
  log_ << "consolidated after " << r.step << " steps: box " << w.width() << " m x " << w.height()
       << " m, T11 = " << r.T11 / 1e3 << " kPa, T22 = " << r.T22 / 1e3 << " kPa, coordination "
       << r.coordination << ", unbalanced force ratio " << r.unbalanced_force << '\n'
       << "compression: strain rate " << test_.compression_strain_rate()
       << " 1/s to |eps22| = " << test_.parameters().final_strain << '\n';
}

void Runner::summary() {
  double peak = 0, peak_strain = 0;
  for (const BiaxialResponse& r : compression_rows_)
    if (-r.T22 > peak) {
      peak = -r.T22;
      peak_strain = -r.eps22;
    }
  const BiaxialResponse r = test_.response();
  log_ << "finished at step " << r.step << ": eps22 = " << 100 * r.eps22
       << " %, T22 = " << r.T22 / 1e3 << " kPa; peak |T22| = " << peak / 1e3
       << " kPa at |eps22| = " << 100 * peak_strain << " %; results in " << dir_.string() << '\n';
}

RunStatus Runner::run() {
  test_.check();
  if (opt_.restart)
    load_checkpoint();
  else
    prepare_folder();
  if (!opt_.parameters_text.empty())
    write_file_atomically((dir_ / "parameters.prm").string(), opt_.parameters_text);
  const BiaxialParameters& p = test_.parameters();
  const Sample& s = test_.sample();
  log_ << "biaxial test: " << s.size() << " grains, mean diameter " << test_.mean_diameter()
       << " m, dt " << s.parameters().time_step << " s (bound " << s.time_step_bound()
       << " s), E/p = " << p.contact.normal.stiffness / p.pressure << ", " << s.parameters().threads
       << " thread(s)\n";
  if (!opt_.restart)
    record_row();
  const double interval = opt_.snapshot_strain_interval;
  try {
    while (test_.stage() != BiaxialTest::Stage::done) {
      if ((opt_.stop_flag && *opt_.stop_flag) ||
          (opt_.max_steps >= 0 && steps_this_run_ >= opt_.max_steps)) {
        write_checkpoint();
        write_tables();
        log_ << "stopped at step " << s.step_count() << "; checkpoint written to "
             << (dir_ / "checkpoint.bin").string() << "; continue with --restart\n";
        return RunStatus::stopped;
      }
      const BiaxialTest::Stage before = test_.stage();
      test_.advance();
      ++steps_this_run_;
      const std::int64_t step = s.step_count();
      if (before == BiaxialTest::Stage::consolidation &&
          test_.stage() == BiaxialTest::Stage::compression) {
        record_row();
        report_consolidated();
        compression_rows_.clear();
        record_row();
        write_snapshot(0);
      }
      if ((step - test_.stage_start_step()) % opt_.response_interval == 0)
        record_row();
      if (test_.stage() != BiaxialTest::Stage::consolidation && interval > 0) {
        const double eps = -test_.axial_strain();
        const int due = static_cast<int>(std::floor(eps / interval + 1e-9));
        if (due >= static_cast<int>(snapshot_times_.size()) &&
            test_.stage() != BiaxialTest::Stage::done)
          write_snapshot(static_cast<int>(snapshot_times_.size()));
      }
      if (opt_.checkpoint_interval > 0 && step % opt_.checkpoint_interval == 0)
        write_checkpoint();
      progress(false);
    }
  } catch (const BlowUp& e) {
    write_tables();
    log_
        << "BLOW-UP: " << e.what() << "\n  step " << e.step << ", grain " << e.grain
        << "; last checkpoint: "
        << (last_checkpoint_step_ >= 0 ? (dir_ / "checkpoint.bin").string() + " (step " +
                                             std::to_string(last_checkpoint_step_) + ")"
                                       : std::string("none"))
        << "\n  (reduce 'Numerics/Time step fraction', the loading rate, or raise the stiffness)\n";
    return RunStatus::blow_up;
  } catch (...) {
    write_tables();
    throw;
  }
  record_row();
  write_snapshot(static_cast<int>(snapshot_times_.size()));
  write_tables();
  progress(true);
  summary();
  return RunStatus::finished;
}

} // namespace

RunStatus run_biaxial(BiaxialTest& test, const BiaxialRunOptions& options) {
  Runner runner(test, options);
  return runner.run();
}

} // namespace cosmic::apps
