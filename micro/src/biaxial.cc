#include <cmath>
#include <cosmic/micro/biaxial.h>
#include <cosmic/micro/binary_io.h>
#include <cosmic/micro/packing.h>
#include <sstream>
#include <stdexcept>

namespace cosmic::micro {

std::uint64_t fnv1a64(const std::string& text) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

std::string BiaxialParameters::fingerprint() const {
  std::ostringstream os;
  os.precision(17);
  os << "width=" << width << " h/w=" << height_to_width << " grains=" << grains
     << " disorder=" << disorder << " seed=" << seed << " density=" << density
     << " E=" << contact.normal.stiffness << " zeta=" << contact.normal.damping_ratio
     << " lc=" << static_cast<int>(contact.normal.length)
     << " tangential=" << contact.tangential.enabled << " kt=" << contact.tangential.stiffness_ratio
     << " mu=" << contact.tangential.friction << " p=" << pressure << " I=" << inertial_number
     << " final=" << final_strain << " Ic=" << consolidation_inertial_number
     << " cu=" << consolidation_unbalanced_force << " ck=" << consolidation_kinetic_energy
     << " cp=" << consolidation_pressure_tolerance << " cmax=" << consolidation_max_steps
     << " integrator=" << static_cast<int>(integrator) << " dt=" << time_step
     << " dtf=" << time_step_fraction << " skin=" << skin << " gain=" << servo_gain
     << " integral=" << servo_integral_steps << " maxov=" << max_overlap_ratio;
  return os.str();
}

BiaxialTest::BiaxialTest(const BiaxialParameters& p) : params_(p) {
  PackingParameters pp;
  pp.width = p.width;
  pp.height = p.width * p.height_to_width;
  pp.target_grains = p.grains;
  pp.disorder = p.disorder;
  pp.seed = p.seed;
  const Packing packing = voronoi_packing(pp);

  SampleParameters sp;
  sp.contact = p.contact;
  sp.integrator = p.integrator;
  sp.threads = p.threads;
  sp.walls = true;
  sp.max_overlap_ratio = p.max_overlap_ratio;
  sample_ = Sample(sp);
  const int n = static_cast<int>(packing.offset.size()) - 1;
  std::vector<Vec2> cell;
  for (int g = 0; g < n; ++g) {
    cell.assign(packing.vertices.begin() + packing.offset[g],
                packing.vertices.begin() + packing.offset[g + 1]);
    sample_.add_grain(cell, p.density);
  }
  d_mean_ = sample_.mean_equal_area_diameter();

  const double bound = sample_.time_step_bound();
  const double dt = p.time_step > 0 ? p.time_step : p.time_step_fraction * bound;
  sample_.parameters().time_step = dt;
  sample_.parameters().skin = p.skin * d_mean_;
  Walls& walls = sample_.walls();
  walls.wall[Walls::left].coordinate = 0.0;
  walls.wall[Walls::right].coordinate = pp.width;
  walls.wall[Walls::bottom].coordinate = 0.0;
  walls.wall[Walls::top].coordinate = pp.height;
  for (auto& w : walls.wall) {
    w.control = WallControl::pressure;
    w.pressure = p.pressure;
  }
  walls.servo.gain = p.servo_gain;
  walls.servo.integral_steps = p.servo_integral_steps;
  const double rate =
      p.consolidation_inertial_number / (d_mean_ * std::sqrt(p.density / p.pressure));
  walls.servo.max_speed = rate * pp.height;
  W0_ = walls.width();
  H0_ = walls.height();
  sample_.evaluate_forces();
}

void BiaxialTest::check() const {
  const double dt = sample_.parameters().time_step, bound = sample_.time_step_bound();
  if (dt > bound) {
    std::ostringstream os;
    os << "time step " << dt << " s is above the stability bound 0.1*pi*sqrt(m_min/E) = " << bound
       << " s";
    throw std::invalid_argument(os.str());
  }
}

double BiaxialTest::compression_strain_rate() const {
  return params_.inertial_number / (d_mean_ * std::sqrt(params_.density / params_.pressure));
}

bool BiaxialTest::consolidated() const {
  const Diagnostics d = sample_.diagnostics();
  const Walls& w = sample_.walls();
  if (d.unbalanced_force_ratio > params_.consolidation_unbalanced_force)
    return false;
  if (d.kinetic_energy >
      params_.consolidation_kinetic_energy * params_.pressure * w.width() * w.height())
    return false;
  for (int k = 0; k < 4; ++k) {
    const double p = w.normal_force(k) / w.loaded_length(k);
    if (std::abs(p - params_.pressure) >
        params_.consolidation_pressure_tolerance * params_.pressure)
      return false;
  }
  return true;
}

void BiaxialTest::start_compression() {
  Walls& w = sample_.walls();
  stage_ = Stage::compression;
  W0_ = w.width();
  H0_ = w.height();
  t0_ = sample_.time();
  stage_start_step_ = sample_.step_count();
  const double v = compression_strain_rate() * H0_;
  w.wall[Walls::bottom].control = WallControl::velocity;
  w.wall[Walls::bottom].velocity = 0.5 * v;
  w.wall[Walls::top].control = WallControl::velocity;
  w.wall[Walls::top].velocity = -0.5 * v;
  // Side walls keep the pressure; their servo may move as fast as the platens, times a margin.
  w.servo.max_speed = std::max(w.servo.max_speed, 10.0 * v);
}

void BiaxialTest::advance() {
  if (stage_ == Stage::done)
    return;
  sample_.step();
  if (stage_ == Stage::consolidation) {
    // The criteria cost a pass over all contacts: check them every 50 steps.
    if ((sample_.step_count() - stage_start_step_) % 50 == 0 && consolidated())
      start_compression();
    else if (sample_.step_count() - stage_start_step_ >= params_.consolidation_max_steps) {
      const Diagnostics d = sample_.diagnostics();
      std::ostringstream os;
      os << "consolidation did not converge in " << params_.consolidation_max_steps
         << " steps (unbalanced force ratio " << d.unbalanced_force_ratio << ", kinetic energy "
         << d.kinetic_energy
         << " J/m); raise 'Consolidation/Maximum steps' or relax its tolerances";
      throw std::runtime_error(os.str());
    }
  } else if (stage_ == Stage::compression) {
    if (-axial_strain() >= params_.final_strain)
      stage_ = Stage::done;
  }
}

BiaxialResponse BiaxialTest::response() const {
  const Walls& w = sample_.walls();
  const Diagnostics d = sample_.diagnostics();
  BiaxialResponse r;
  r.step = sample_.step_count();
  r.time = sample_.time() - t0_;
  const double W = w.width(), H = w.height();
  r.eps11 = (W - W0_) / W0_;
  r.eps22 = (H - H0_) / H0_;
  r.eps_v = (W * H - W0_ * H0_) / (W0_ * H0_);
  r.T11 = -(w.normal_force(Walls::left) + w.normal_force(Walls::right)) / (2.0 * H);
  r.T22 = -(w.normal_force(Walls::bottom) + w.normal_force(Walls::top)) / (2.0 * W);
  r.kinetic_energy = d.kinetic_energy;
  r.coordination = d.mean_coordination;
  r.max_overlap_ratio = d.max_overlap_ratio;
  r.unbalanced_force = d.unbalanced_force_ratio;
  return r;
}

namespace {
constexpr char magic[9] = "COSMBIAX";
constexpr std::uint32_t version = 1;
} // namespace

void BiaxialTest::save(std::ostream& os) const {
  using binary::put;
  binary::put_header(os, magic, version);
  const std::string fp = params_.fingerprint();
  put(os, std::vector<char>(fp.begin(), fp.end()));
  put(os, stage_);
  put(os, d_mean_);
  put(os, W0_);
  put(os, H0_);
  put(os, t0_);
  put(os, stage_start_step_);
  sample_.save(os);
}

void BiaxialTest::load(std::istream& is) {
  using binary::get;
  binary::check_header(is, magic, version, "cosmic biaxial checkpoint");
  std::vector<char> fp;
  get(is, fp, "parameters");
  if (std::string(fp.begin(), fp.end()) != params_.fingerprint())
    throw std::runtime_error(
        "the checkpoint was written with different parameters:\n  checkpoint: " +
        std::string(fp.begin(), fp.end()) + "\n  this input: " + params_.fingerprint());
  get(is, stage_, "stage");
  get(is, d_mean_, "mean diameter");
  get(is, W0_, "reference box");
  get(is, H0_, "reference box");
  get(is, t0_, "stage start");
  get(is, stage_start_step_, "stage start");
  const int threads = params_.threads;
  sample_ = Sample::load(is);
  sample_.parameters().threads = threads; // thread count is a run option, not state
}

Sample relaxed_specimen(const BiaxialParameters& p, int hold_steps) {
  BiaxialTest t(p);
  while (t.stage() == BiaxialTest::Stage::consolidation)
    t.advance();
  Sample s = t.sample();
  for (auto& w : s.walls().wall)
    w.control = WallControl::fixed;
  s.run(hold_steps);
  return s;
}

Sample sample_from_snapshot(const BiaxialParameters& p, const ContactNetworkSnapshot& snap,
                            bool walls) {
  SampleParameters sp;
  sp.contact = p.contact;
  sp.integrator = p.integrator;
  sp.threads = p.threads;
  sp.walls = walls;
  sp.max_overlap_ratio = p.max_overlap_ratio;
  Sample s(sp);
  const int n = static_cast<int>(snap.vertex_offset.size()) - 1;
  for (int g = 0; g < n; ++g)
    s.add_grain(std::vector<Vec2>(snap.vertices.begin() + snap.vertex_offset[g],
                                  snap.vertices.begin() + snap.vertex_offset[g + 1]),
                p.density);
  const double bound = s.time_step_bound();
  s.parameters().time_step = p.time_step > 0 ? p.time_step : p.time_step_fraction * bound;
  s.parameters().skin = p.skin * s.mean_equal_area_diameter();
  for (int w = 0; w < 4; ++w) {
    s.walls().wall[w].coordinate = snap.wall_position[w];
    s.walls().wall[w].control = WallControl::fixed;
  }
  s.evaluate_forces();
  return s;
}

int central_grain(const Sample& s) {
  if (s.size() == 0)
    throw std::invalid_argument("central_grain: the sample has no grains");
  Vec2 mid(0, 0);
  for (int g = 0; g < s.size(); ++g)
    mid += s.position(g);
  mid /= s.size();
  int best = 0;
  for (int g = 1; g < s.size(); ++g)
    if ((s.position(g) - mid).squaredNorm() < (s.position(best) - mid).squaredNorm())
      best = g;
  return best;
}

} // namespace cosmic::micro
