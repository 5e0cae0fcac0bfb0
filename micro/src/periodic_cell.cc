// PeriodicCell: grains of a periodic tessellation in a deformable cell (periodic_cell.h).
#include <algorithm>
#include <cmath>
#include <cosmic/micro/binary_io.h>
#include <cosmic/micro/overlap.h>
#include <cosmic/micro/periodic_cell.h>
#include <cosmic/micro/polygon.h>
#include <cosmic/micro/sample.h>
#include <stdexcept>
#include <string>

namespace cosmic::micro {

namespace {

void need(bool ok, const std::string& what) {
  if (!ok)
    throw std::invalid_argument("PeriodicCell: " + what);
}

} // namespace

PeriodicCell::PeriodicCell(const Packing& packing, const PeriodicCellParameters& parameters)
    : params_(parameters) {
  need(packing.period.x() > 0 && packing.period.y() > 0,
       "the packing is not periodic (periodic_voronoi_packing makes one)");
  need(!params_.contact.tangential.enabled, "the tangential contact law is not supported");
  need(params_.density > 0, "density must be > 0");
  need(params_.time_step >= 0, "time_step must be >= 0");
  need(params_.time_step_fraction > 0 && params_.time_step_fraction <= 1,
       "time_step_fraction must lie in (0, 1]");
  need(params_.max_overlap_ratio > 0, "max_overlap_ratio must be > 0");
  need(params_.skin > 0, "skin must be > 0");
  need(params_.contact.normal.stiffness > 0, "the normal stiffness must be > 0");
  h0_ = Eigen::Vector2d(packing.period.x(), packing.period.y()).asDiagonal();
  const int n = packing.size();
  double m_min = 1e300;
  for (int g = 0; g < n; ++g) {
    const PolygonView p{packing.cell(g), packing.cell_size(g)};
    const Vec2 c = centroid(p);
    const double a = signed_area(p);
    std::vector<Vec2> body;
    for (int k = 0; k < p.n; ++k)
      body.push_back(p.v[k] - c);
    body_.push_back(body);
    mass_.push_back(params_.density * a);
    inertia_.push_back(params_.density * polar_moment_about_centroid(p));
    radius_.push_back(std::sqrt(a / M_PI));
    bound_.push_back(circumradius(p, c) * (1.0 + 1e-12));
    // The centre wrapped into the cell.
    const Vec2 s = h0_.inverse() * c;
    x_.push_back(h0_ * Vec2(s.x() - std::floor(s.x()), s.y() - std::floor(s.y())));
    m_min = std::min(m_min, mass_.back());
  }
  v_.assign(n, Vec2::Zero());
  f_.assign(n, Vec2::Zero());
  theta_.assign(n, 0.0);
  omega_.assign(n, 0.0);
  torque_.assign(n, 0.0);
  wraps_.assign(n, Vec2::Zero());
  max_bound_ = *std::max_element(bound_.begin(), bound_.end());
  skin_ = params_.skin * mean_diameter();
  world_.resize(n);
  normal_.resize(n);
  dt_ = params_.time_step > 0 ? params_.time_step
                              : params_.time_step_fraction * 0.1 * M_PI *
                                    std::sqrt(m_min / params_.contact.normal.stiffness);
  build_pairs();
  forces();
}

double PeriodicCell::mean_diameter() const {
  double s = 0;
  for (const double r : radius_)
    s += 2 * r;
  return s / size();
}

double PeriodicCell::kinetic_energy() const {
  double e = 0;
  for (int g = 0; g < size(); ++g)
    e += 0.5 * (mass_[g] * v_[g].squaredNorm() + inertia_[g] * omega_[g] * omega_[g]);
  return e;
}

Vec2 PeriodicCell::momentum() const {
  Vec2 p(0, 0);
  for (int g = 0; g < size(); ++g)
    p += mass_[g] * v_[g];
  return p;
}

void PeriodicCell::build_pairs() {
  const int n = size();
  const Eigen::Matrix2d h = periods(), h_inv = h.inverse();
  // The nine images searched hold every image within 2 R_max + skin while the cell is at least
  // that wide over 1.5 along each period (its width across period k: area / |other period|);
  // an image outside them is at least 1.5 widths away.
  const double area = std::abs(h.determinant());
  const double width = std::min(area / h.col(1).norm(), area / h.col(0).norm());
  if (!(1.5 * width > 2 * max_bound_ + skin_))
    throw std::runtime_error("PeriodicCell: the cell has become too thin for its pair search (" +
                             std::to_string(width) + " m across, the grains need " +
                             std::to_string((2 * max_bound_ + skin_) / 1.5) + " m)");
  ++rebuilds_;
  pairs_.clear();
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) {
      const Vec2 d = x_[j] - x_[i];
      const Vec2 s = h_inv * d;
      const Vec2 n0(-std::round(s.x()), -std::round(s.y()));
      for (int a = -1; a <= 1; ++a)
        for (int b = -1; b <= 1; ++b) {
          const Vec2 m = n0 + Vec2(a, b);
          if ((d + h * m).norm() < bound_[i] + bound_[j] + skin_)
            pairs_.push_back({i, j, m - wraps_[j] + wraps_[i]});
        }
    }
  built_x_.resize(n);
  for (int g = 0; g < n; ++g)
    built_x_[g] = x_[g] + h * wraps_[g];
  built_F_ = F_;
}

bool PeriodicCell::pairs_stale() const {
  // A pair's branch vector l changes by (A - I) l_built + delta_j - delta_i, A = F F_built^-1
  // and delta the non-affine motion of the unwrapped centres since the build; a pair left out
  // had |l_built| >= R_i + R_j + skin, so none can touch while
  // 2 max |delta| + |A - I| (2 R_max + skin) < skin.
  const Eigen::Matrix2d A = F_ * built_F_.inverse();
  const Eigen::Matrix2d h = periods();
  double delta = 0;
  for (int g = 0; g < size(); ++g)
    delta = std::max(delta, (x_[g] + h * wraps_[g] - A * built_x_[g]).norm());
  const double affine = (A - Eigen::Matrix2d::Identity()).norm(); // Frobenius >= spectral
  return 2 * delta + affine * (2 * max_bound_ + skin_) >= skin_;
}

void PeriodicCell::forces() {
  const int n = size();
  const Eigen::Matrix2d h = periods();
  for (int g = 0; g < n; ++g) {
    const double c = std::cos(theta_[g]), s = std::sin(theta_[g]);
    world_[g].resize(body_[g].size());
    for (std::size_t k = 0; k < body_[g].size(); ++k)
      world_[g][k] = x_[g] + rotate(body_[g][k], c, s);
    normal_[g].resize(world_[g].size());
    edge_normals({world_[g].data(), static_cast<int>(world_[g].size())}, normal_[g].data());
  }
  std::fill(f_.begin(), f_.end(), Vec2::Zero());
  std::fill(torque_.begin(), torque_.end(), 0.0);
  Eigen::Matrix2d lw = Eigen::Matrix2d::Zero();
  Eigen::Vector2d stiff = Eigen::Vector2d::Zero();
  int count = 0;
  records_.clear();
  std::vector<Vec2> pj;
  double worst = 0;
  int worst_grain = -1;
  const NormalContactParameters& law = params_.contact.normal;
  for (const Pair& pair : pairs_) {
    const int i = pair.i, j = pair.j;
    const Vec2 shift = h * (pair.n + wraps_[j] - wraps_[i]);
    const Vec2 l = x_[j] + shift - x_[i]; // from i to j's image
    if (l.norm() >= bound_[i] + bound_[j])
      continue;
    pj.resize(world_[j].size());
    for (std::size_t k = 0; k < pj.size(); ++k)
      pj[k] = world_[j][k] + shift;
    const ConvexShape si{world_[i].data(), normal_[i].data(), static_cast<int>(world_[i].size()),
                         x_[i], bound_[i]};
    const ConvexShape sj{pj.data(), normal_[j].data(), static_cast<int>(pj.size()), x_[j] + shift,
                         bound_[j]};
    Overlap ov;
    if (!convex_overlap(si, sj, l, ov))
      continue;
    // Velocities at the contact point, the affine field included.
    const Vec2 ri = ov.centroid - x_[i], rj = ov.centroid - (x_[j] + shift);
    const Vec2 vi = v_[i] + L_ * x_[i] + omega_[i] * perp(ri);
    const Vec2 vj = v_[j] + L_ * (x_[j] + shift) + omega_[j] * perp(rj);
    ContactState c;
    c.area = ov.area;
    c.chord_length = ov.chord_length;
    c.l_c = law.characteristic_length(radius_[i], radius_[j]);
    c.m_eff = mass_[i] * mass_[j] / (mass_[i] + mass_[j]);
    c.normal = ov.normal;
    c.relative_velocity = vj - vi;
    double spring = 0, k_n = 0;
    const Vec2 fj = contact_force(params_.contact, c, dt_, spring, k_n);
    f_[j] += fj;
    f_[i] -= fj;
    torque_[j] += cross(rj, fj);
    torque_[i] -= cross(ri, fj);
    lw += (-fj) * l.transpose(); // f_on_i (x_j' - x_i)
    for (int k = 0; k < 2; ++k)
      stiff(k) += k_n * std::pow(ov.normal(k) * l(k), 2);
    records_.push_back({ov.normal, l, -fj, k_n});
    ++count;
    const double ratio = ov.area / (M_PI * std::pow(std::min(radius_[i], radius_[j]), 2));
    if (ratio > worst) {
      worst = ratio;
      worst_grain = i;
    }
  }
  const double area = std::abs(h.determinant());
  stress_ = lw / area;
  stiffness_ = stiff / area;
  contacts_ = count;
  if (worst > params_.max_overlap_ratio)
    throw BlowUp("PeriodicCell: an overlap of " + std::to_string(worst) + " of a grain's area",
                 steps_, worst_grain);
}

void PeriodicCell::step() {
  const int n = size();
  for (int g = 0; g < n; ++g) {
    v_[g] += 0.5 * dt_ * f_[g] / mass_[g];
    omega_[g] += 0.5 * dt_ * torque_[g] / inertia_[g];
  }
  if (hold_rotation_)
    remove_mean_spin();
  for (int g = 0; g < n; ++g) {
    x_[g] += dt_ * (v_[g] + L_ * x_[g]);
    theta_[g] += dt_ * omega_[g];
  }
  F_ += dt_ * L_ * F_;
  // Wrap the centres into the cell (fractional coordinates in [0, 1)).
  const Eigen::Matrix2d h = periods(), h_inv = h.inverse();
  for (int g = 0; g < n; ++g) {
    const Vec2 s = h_inv * x_[g];
    const Vec2 w(std::floor(s.x()), std::floor(s.y()));
    x_[g] = h * (s - w);
    wraps_[g] += w;
    wrapped_ += static_cast<std::int64_t>(std::abs(w.x()) + std::abs(w.y()));
  }
  if (pairs_stale())
    build_pairs();
  forces();
  for (int g = 0; g < n; ++g) {
    v_[g] += 0.5 * dt_ * f_[g] / mass_[g];
    omega_[g] += 0.5 * dt_ * torque_[g] / inertia_[g];
  }
  if (hold_rotation_)
    remove_mean_spin();
  for (int g = 0; g < n; ++g) {
    if (!std::isfinite(x_[g].x() + x_[g].y() + v_[g].x() + v_[g].y() + omega_[g]))
      throw BlowUp("PeriodicCell: a non-finite state", steps_, g);
  }
  ++steps_;
}

void PeriodicCell::set_rotation_hold(bool hold) {
  hold_rotation_ = hold;
  if (hold)
    remove_mean_spin();
}

void PeriodicCell::place(const std::vector<Vec2>& centres, const std::vector<double>& rotations) {
  const int n = size();
  need(static_cast<int>(centres.size()) == n && static_cast<int>(rotations.size()) == n,
       "place: one centre and one rotation per grain");
  const Eigen::Matrix2d h = periods(), h_inv = h.inverse();
  for (int g = 0; g < n; ++g) {
    need(std::isfinite(centres[g].x() + centres[g].y() + rotations[g]),
         "place: a non-finite centre or rotation");
    const Vec2 s = h_inv * centres[g];
    const Vec2 w(std::floor(s.x()), std::floor(s.y()));
    x_[g] = h * (s - w);
    wraps_[g] += w;
    wrapped_ += static_cast<std::int64_t>(std::abs(w.x()) + std::abs(w.y()));
    theta_[g] = rotations[g];
  }
  std::fill(v_.begin(), v_.end(), Vec2::Zero());
  std::fill(omega_.begin(), omega_.end(), 0.0);
  if (pairs_stale())
    build_pairs();
  forces();
}

void PeriodicCell::stop() {
  std::fill(v_.begin(), v_.end(), Vec2::Zero());
  std::fill(omega_.begin(), omega_.end(), 0.0);
  forces();
}

double PeriodicCell::mean_rotation() const {
  double s = 0, i = 0;
  for (int g = 0; g < size(); ++g) {
    s += inertia_[g] * theta_[g];
    i += inertia_[g];
  }
  return s / i;
}

void PeriodicCell::remove_mean_spin() {
  double s = 0, i = 0;
  for (int g = 0; g < size(); ++g) {
    s += inertia_[g] * omega_[g];
    i += inertia_[g];
  }
  const double mean = s / i;
  for (double& w : omega_)
    w -= mean;
}

Eigen::Matrix4d PeriodicCell::affine_tangent() const {
  // Rows and columns: the pair (i, j) of T_ij or gamma_ij at 2 i + j.
  Eigen::Matrix4d C = Eigen::Matrix4d::Zero();
  for (const ContactRecord& c : records_)
    for (int i = 0; i < 2; ++i)
      for (int j = 0; j < 2; ++j)
        for (int k = 0; k < 2; ++k)
          for (int l = 0; l < 2; ++l) {
            double d = c.stiffness * c.normal(i) * c.normal(k) * c.branch(l) * c.branch(j);
            if (j == k)
              d += c.force(i) * c.branch(l);
            C(2 * i + j, 2 * k + l) += d;
          }
  C /= area();
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j)
      for (int k = 0; k < 2; ++k)
        C(2 * i + j, 2 * k + k) -= stress_(i, j);
  return C;
}

void PeriodicCell::deform_affinely(const Eigen::Matrix2d& A) {
  for (Vec2& x : x_)
    x = A * x;
  F_ = A * F_;
  if (pairs_stale())
    build_pairs();
  forces();
}

namespace {
constexpr char cell_magic[9] = "COSMCEL1";
constexpr std::uint32_t cell_version = 2; // 2: field by field
} // namespace

void PeriodicCell::save(std::ostream& os) const {
  binary::put_header(os, cell_magic, cell_version);
  binary::put(os, static_cast<std::int32_t>(size()));
  binary::put(os, F_);
  binary::put(os, L_);
  binary::put(os, x_);
  binary::put(os, v_);
  binary::put(os, theta_);
  binary::put(os, omega_);
  binary::put(os, wraps_);
  // Field by field: the structs' padding is not written.
  std::vector<std::int32_t> pair_ij;
  std::vector<double> pair_n;
  for (const Pair& p : pairs_) {
    pair_ij.insert(pair_ij.end(), {p.i, p.j});
    pair_n.insert(pair_n.end(), {p.n.x(), p.n.y()});
  }
  binary::put(os, pair_ij);
  binary::put(os, pair_n);
  binary::put(os, built_x_);
  binary::put(os, built_F_);
  binary::put(os, steps_);
  binary::put(os, rebuilds_);
  binary::put(os, wrapped_);
  binary::put(os, static_cast<std::uint8_t>(hold_rotation_));
  // The forces of the last step, which its dampers took at the half step's velocities.
  binary::put(os, f_);
  binary::put(os, torque_);
  std::vector<double> records;
  for (const ContactRecord& c : records_)
    records.insert(records.end(), {c.normal.x(), c.normal.y(), c.branch.x(), c.branch.y(),
                                   c.force.x(), c.force.y(), c.stiffness});
  binary::put(os, records);
  binary::put(os, stress_);
  binary::put(os, stiffness_);
  binary::put(os, static_cast<std::int32_t>(contacts_));
}

void PeriodicCell::load(std::istream& is) {
  binary::check_header(is, cell_magic, cell_version, "periodic cell state");
  std::int32_t n = 0;
  binary::get(is, n, "cell size");
  if (n != size())
    throw std::runtime_error("periodic cell state of " + std::to_string(n) +
                             " grains for a cell of " + std::to_string(size()));
  PeriodicCell c = *this;
  binary::get(is, c.F_, "cell F");
  binary::get(is, c.L_, "cell L");
  binary::get(is, c.x_, "cell centres");
  binary::get(is, c.v_, "cell velocities");
  binary::get(is, c.theta_, "cell rotations");
  binary::get(is, c.omega_, "cell angular velocities");
  binary::get(is, c.wraps_, "cell wraps");
  std::vector<std::int32_t> pair_ij;
  std::vector<double> pair_n;
  binary::get(is, pair_ij, "cell pairs");
  binary::get(is, pair_n, "cell pair images");
  if (pair_ij.size() != pair_n.size())
    throw std::runtime_error("periodic cell state: pairs and images of different counts");
  c.pairs_.clear();
  for (std::size_t k = 0; k + 1 < pair_ij.size(); k += 2)
    c.pairs_.push_back({pair_ij[k], pair_ij[k + 1], Vec2(pair_n[k], pair_n[k + 1])});
  binary::get(is, c.built_x_, "cell list centres");
  binary::get(is, c.built_F_, "cell list F");
  binary::get(is, c.steps_, "cell steps");
  binary::get(is, c.rebuilds_, "cell rebuilds");
  binary::get(is, c.wrapped_, "cell wraps count");
  std::uint8_t hold = 0;
  binary::get(is, hold, "cell rotation hold");
  c.hold_rotation_ = hold != 0;
  binary::get(is, c.f_, "cell forces");
  binary::get(is, c.torque_, "cell torques");
  std::vector<double> records;
  binary::get(is, records, "cell contacts");
  if (records.size() % 7 != 0)
    throw std::runtime_error("periodic cell state: a truncated contact record");
  c.records_.clear();
  for (std::size_t k = 0; k < records.size(); k += 7)
    c.records_.push_back({Vec2(records[k], records[k + 1]), Vec2(records[k + 2], records[k + 3]),
                          Vec2(records[k + 4], records[k + 5]), records[k + 6]});
  binary::get(is, c.stress_, "cell stress");
  binary::get(is, c.stiffness_, "cell stiffness");
  std::int32_t contacts = 0;
  binary::get(is, contacts, "cell contact count");
  c.contacts_ = contacts;
  const auto sized = [n](std::size_t m) { return m == static_cast<std::size_t>(n); };
  if (!sized(c.x_.size()) || !sized(c.v_.size()) || !sized(c.theta_.size()) ||
      !sized(c.omega_.size()) || !sized(c.wraps_.size()) || !sized(c.built_x_.size()) ||
      !sized(c.f_.size()) || !sized(c.torque_.size()))
    throw std::runtime_error("periodic cell state: arrays of the wrong size");
  for (const Pair& p : c.pairs_)
    if (p.i < 0 || p.j < 0 || p.i >= n || p.j >= n)
      throw std::runtime_error("periodic cell state: a pair of grains out of range");
  *this = std::move(c);
}

} // namespace cosmic::micro
