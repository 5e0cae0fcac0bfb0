#include <algorithm>
#include <cmath>
#include <cosmic/micro/overlap.h>
#include <cosmic/micro/sample.h>
#include <sstream>

namespace cosmic::micro {

int Sample::add_grain(const std::vector<Vec2>& world_vertices, double density) {
  const PolygonView p = view(world_vertices);
  if (p.n < 3 || p.n > max_polygon_vertices)
    throw std::invalid_argument("add_grain: a grain needs 3.." +
                                std::to_string(max_polygon_vertices) + " vertices, got " +
                                std::to_string(p.n));
  if (!is_convex_ccw(p, 0.0))
    throw std::invalid_argument("add_grain: polygon is not convex and counter-clockwise");
  if (!(density > 0))
    throw std::invalid_argument("add_grain: density must be positive");
  const Vec2 c = centroid(p);
  const double a = signed_area(p);
  const int g = size();
  for (const Vec2& v : world_vertices)
    body_.push_back(v - c);
  offset_.push_back(static_cast<std::int32_t>(body_.size()));
  body_normal_.resize(body_.size());
  edge_normals({body_.data() + offset_[g], p.n}, body_normal_.data() + offset_[g]);
  mass_.push_back(density * a);
  inertia_.push_back(density * polar_moment_about_centroid(p));
  area_.push_back(a);
  radius_.push_back(std::sqrt(a / M_PI));
  bounding_radius_.push_back(circumradius(p, c) * (1.0 + 1e-12)); // round-off margin
  for (auto& r : dofs_.r)
    r.resize(3 * (g + 1), 0.0);
  dofs_.r[0][3 * g] = c.x();
  dofs_.r[0][3 * g + 1] = c.y();
  prescribed_.resize(3 * (g + 1), 0);
  neighbors_.reference_position.clear(); // force a rebuild
  return g;
}

void Sample::set_velocity(int g, const Vec2& v, double omega) {
  const double dt = params_.time_step;
  dofs_.r[1][3 * g] = v.x() * dt;
  dofs_.r[1][3 * g + 1] = v.y() * dt;
  dofs_.r[1][3 * g + 2] = omega * dt;
}

void Sample::set_position(int g, const Vec2& x, double theta) {
  dofs_.r[0][3 * g] = x.x();
  dofs_.r[0][3 * g + 1] = x.y();
  dofs_.r[0][3 * g + 2] = theta;
}

void Sample::set_at_rest() {
  for (int order = 1; order < 6; ++order)
    std::fill(dofs_.r[order].begin(), dofs_.r[order].end(), 0.0);
}

Vec2 Sample::velocity(int g) const {
  const double dt = params_.time_step;
  return {dofs_.r[1][3 * g] / dt, dofs_.r[1][3 * g + 1] / dt};
}

double Sample::angular_velocity(int g) const {
  return dofs_.r[1][3 * g + 2] / params_.time_step;
}

void Sample::set_background_damping(double c) {
  if (!(c >= 0.0))
    throw std::invalid_argument("set_background_damping: the damping must be >= 0 [1/s]");
  background_damping_ = c;
}

void Sample::prescribe_motion(int g, const Vec2& v, double omega) {
  set_velocity(g, v, omega);
  for (int k = 0; k < 3; ++k) {
    prescribed_[3 * g + k] = 1;
    for (int order = 2; order < 6; ++order)
      dofs_.r[order][3 * g + k] = 0.0;
  }
}

void Sample::release(int g) {
  for (int k = 0; k < 3; ++k)
    prescribed_[3 * g + k] = 0;
}

void Sample::update_world_vertices() {
  const int n = size();
  world_.resize(body_.size());
  world_normal_.resize(body_.size());
  centre_.resize(n);
  velocity_.resize(n);
  omega_.resize(n);
  const double inv_dt = 1.0 / params_.time_step;
  const int nt = params_.threads;
#pragma omp parallel for num_threads(nt) schedule(static) if (nt > 1)
  for (int g = 0; g < n; ++g) {
    const Vec2 x(dofs_.r[0][3 * g], dofs_.r[0][3 * g + 1]);
    const double th = dofs_.r[0][3 * g + 2];
    const double c = std::cos(th), s = std::sin(th);
    centre_[g] = x;
    velocity_[g] = Vec2(dofs_.r[1][3 * g], dofs_.r[1][3 * g + 1]) * inv_dt;
    omega_[g] = dofs_.r[1][3 * g + 2] * inv_dt;
    for (int k = offset_[g]; k < offset_[g + 1]; ++k) {
      world_[k] = x + rotate(body_[k], c, s);
      world_normal_[k] = rotate(body_normal_[k], c, s);
    }
  }
}

void Sample::compute_body_normals() {
  body_normal_.resize(body_.size());
  for (int g = 0; g < size(); ++g)
    edge_normals({body_.data() + offset_[g], offset_[g + 1] - offset_[g]},
                 body_normal_.data() + offset_[g]);
}

void Sample::compute_forces(bool update_history) {
  const int n = size();
  neighbors_.skin = params_.skin;
  const double dt = params_.time_step;
  const ContactParameters& law = params_.contact;
  const Walls* walls = params_.walls ? &walls_ : nullptr;
  if (neighbors_.needs_update(centre_, walls))
    neighbors_.build(centre_, bounding_radius_, walls);
  std::vector<ContactPair>& pairs = neighbors_.pairs;
  const int np = static_cast<int>(pairs.size());
  results_.resize(np);

  // 1. Every pair on its own (parallel; each thread writes only its pairs' slots).
  const int nt = params_.threads;
#pragma omp parallel for num_threads(nt) schedule(static) if (nt > 1)
  for (int k = 0; k < np; ++k) {
    ContactPair& pair = pairs[k];
    PairResult& res = results_[k];
    res.area = 0.0;
    res.force = Vec2::Zero();
    res.normal_stiffness = 0.0;
    const int i = pair.i;
    const Vec2& xi = centre_[i];
    Overlap ov;
    bool touching;
    Vec2 v_rel;
    ContactState cs;
    if (pair.j >= 0) {
      const int j = pair.j;
      const Vec2& xj = centre_[j];
      const double rr = bounding_radius_[i] + bounding_radius_[j];
      touching =
          (xj - xi).squaredNorm() < rr * rr && convex_overlap(shape(i), shape(j), xj - xi, ov);
      if (touching) {
        const Vec2 vi = velocity_[i] + omega_[i] * perp(ov.centroid - xi);
        const Vec2 vj = velocity_[j] + omega_[j] * perp(ov.centroid - xj);
        v_rel = vj - vi;
        cs.l_c = law.normal.characteristic_length(radius_[i], radius_[j]);
        cs.m_eff = mass_[i] * mass_[j] / (mass_[i] + mass_[j]);
      }
    } else {
      const int w = -1 - pair.j;
      const Vec2 nin = Walls::inward_normal(w);
      touching = (xi - walls_.point(w)).dot(nin) < bounding_radius_[i] &&
                 halfplane_overlap(world_polygon(i), walls_.point(w), nin, ov);
      if (touching) {
        const Vec2 vi = velocity_[i] + omega_[i] * perp(ov.centroid - xi);
        v_rel = walls_.velocity_vector(w) - vi;
        cs.l_c = law.normal.wall_characteristic_length(radius_[i]);
        cs.m_eff = mass_[i];
      }
    }
    if (!touching) {
      if (update_history)
        pair.spring = 0.0; // contact lost: history reset
      continue;
    }
    cs.area = ov.area;
    cs.chord_length = ov.chord_length;
    cs.normal = ov.normal;
    cs.relative_velocity = v_rel;
    res.area = ov.area;
    res.point = ov.centroid;
    res.normal = ov.normal;
    double spring = pair.spring;
    res.force = micro::contact_force(law, cs, dt, spring, res.normal_stiffness);
    if (update_history)
      pair.spring = spring;
  }

  // 2. Resultants per grain and wall, serial in list order: deterministic for any thread count.
  force_.assign(n, Vec2::Zero());
  torque_.assign(n, 0.0);
  for (auto& w : walls_.wall) {
    w.force = Vec2::Zero();
    w.contact_stiffness = 0.0;
    w.contacts = 0;
  }
  max_overlap_ratio_ = 0.0;
  max_overlap_pair_ = -1;
  for (int k = 0; k < np; ++k) {
    const PairResult& res = results_[k];
    if (res.area <= 0.0)
      continue;
    const ContactPair& pair = pairs[k];
    const int i = pair.i;
    force_[i] -= res.force;
    torque_[i] -= cross(res.point - centre_[i], res.force);
    double ratio;
    if (pair.j >= 0) {
      const int j = pair.j;
      force_[j] += res.force;
      torque_[j] += cross(res.point - centre_[j], res.force);
      ratio = res.area / std::min(area_[i], area_[j]);
    } else {
      Wall& w = walls_.wall[-1 - pair.j];
      w.force += res.force;
      w.contact_stiffness += res.normal_stiffness;
      ++w.contacts;
      ratio = res.area / area_[i];
    }
    if (ratio > max_overlap_ratio_) {
      max_overlap_ratio_ = ratio;
      max_overlap_pair_ = k;
    }
  }
}

void Sample::evaluate_forces() {
  update_world_vertices();
  compute_forces(false);
}

void Sample::check_state() const {
  const int n = size();
  // One branch-free pass per step; the loops below name the culprit only if it finds one.
  bool suspect = false;
  for (int g = 0; g < n; ++g)
    suspect |= !std::isfinite(force_[g].x() + force_[g].y() + torque_[g] + centre_[g].x() +
                              centre_[g].y());
  if (params_.walls) {
    // (centre - point(w)) . inward_normal(w) < -r, written out per wall with the same rounding.
    const double xl = walls_.point(Walls::left).x(), xr = walls_.point(Walls::right).x();
    const double yb = walls_.point(Walls::bottom).y(), yt = walls_.point(Walls::top).y();
    for (int g = 0; g < n; ++g) {
      const double x = centre_[g].x(), y = centre_[g].y(), r = bounding_radius_[g];
      suspect |= (x - xl < -r) | (-(x - xr) < -r) | (y - yb < -r) | (-(y - yt) < -r);
    }
  }
  if (!suspect && !(max_overlap_ratio_ > params_.max_overlap_ratio))
    return;
  for (int g = 0; g < n; ++g) {
    if (!std::isfinite(force_[g].x()) || !std::isfinite(force_[g].y()) ||
        !std::isfinite(torque_[g]) || !std::isfinite(centre_[g].x()) ||
        !std::isfinite(centre_[g].y())) {
      std::ostringstream os;
      os << "non-finite force or position of grain " << g << " at step " << step_;
      throw BlowUp(os.str(), step_, g);
    }
  }
  if (max_overlap_ratio_ > params_.max_overlap_ratio) {
    const ContactPair& p = neighbors_.pairs[max_overlap_pair_];
    std::ostringstream os;
    os << "overlap of " << max_overlap_ratio_ * 100 << " % of a grain's area (limit "
       << params_.max_overlap_ratio * 100 << " %) between grain " << p.i << " and "
       << (p.j >= 0 ? "grain " + std::to_string(p.j) : "wall " + std::to_string(-1 - p.j))
       << " at step " << step_;
    throw BlowUp(os.str(), step_, p.i);
  }
  if (params_.walls) {
    for (int g = 0; g < n; ++g)
      for (int w = 0; w < 4; ++w)
        if ((centre_[g] - walls_.point(w)).dot(Walls::inward_normal(w)) < -bounding_radius_[g]) {
          std::ostringstream os;
          os << "grain " << g << " left the box through wall " << w << " at step " << step_;
          throw BlowUp(os.str(), step_, g);
        }
  }
}

void Sample::step() {
  const int n = size();
  const double dt = params_.time_step;
  predict(params_.integrator, dofs_);
  if (params_.walls)
    walls_.advance(dt);
  update_world_vertices();
  compute_forces(true);
  accel_.resize(3 * n);
  for (int g = 0; g < n; ++g) {
    accel_[3 * g] = force_[g].x() / mass_[g];
    accel_[3 * g + 1] = force_[g].y() / mass_[g];
    accel_[3 * g + 2] = torque_[g] / inertia_[g];
  }
  if (background_damping_ > 0.0) // on the predicted velocities; prescribed dofs ignore accel_
    for (int g = 0; g < n; ++g) {
      accel_[3 * g] -= background_damping_ * velocity_[g].x();
      accel_[3 * g + 1] -= background_damping_ * velocity_[g].y();
      accel_[3 * g + 2] -= background_damping_ * omega_[g];
    }
  correct(params_.integrator, dofs_, accel_.data(), dt, prescribed_.data());
  ++step_;
  time_ += dt;
  check_state();
}

void Sample::run(std::int64_t steps) {
  for (std::int64_t s = 0; s < steps; ++s)
    step();
}

double Sample::kinetic_energy() const {
  double e = 0.0;
  for (int g = 0; g < size(); ++g)
    e += 0.5 * (mass_[g] * velocity(g).squaredNorm() +
                inertia_[g] * angular_velocity(g) * angular_velocity(g));
  return e;
}

double Sample::elastic_energy() const {
  double e = 0.0;
  const auto& law = params_.contact.normal;
  for (std::size_t k = 0; k < results_.size(); ++k) {
    const PairResult& r = results_[k];
    if (!(r.area > 0.0) || !(r.normal_stiffness > 0.0))
      continue;
    const ContactPair& p = neighbors_.pairs[k];
    const double l_c = p.j >= 0 ? law.characteristic_length(radius_[p.i], radius_[p.j])
                                : law.wall_characteristic_length(radius_[p.i]);
    const double f = law.stiffness * r.area / l_c;
    e += f * f / (2.0 * r.normal_stiffness);
  }
  return e;
}

Diagnostics Sample::diagnostics() const {
  Diagnostics d;
  d.kinetic_energy = kinetic_energy();
  d.max_overlap_ratio = max_overlap_ratio_;
  double sum_contact = 0.0;
  for (std::size_t k = 0; k < results_.size(); ++k) {
    if (!(results_[k].area > 0.0))
      continue;
    sum_contact += results_[k].force.norm();
    if (neighbors_.pairs[k].j >= 0)
      ++d.grain_contacts;
    else
      ++d.wall_contacts;
  }
  double sum_net = 0.0;
  int free = 0;
  for (int g = 0; g < size(); ++g)
    if (!is_prescribed(g)) {
      sum_net += force_.empty() ? 0.0 : force_[g].norm();
      ++free;
    }
  const int contacts = d.grain_contacts + d.wall_contacts;
  d.mean_coordination = size() > 0 ? 2.0 * d.grain_contacts / size() : 0.0;
  d.unbalanced_force_ratio = (contacts > 0 && free > 0 && sum_contact > 0)
                                 ? (sum_net / free) / (sum_contact / contacts)
                                 : 0.0;
  return d;
}

double Sample::time_step_bound() const {
  const double m_min = *std::min_element(mass_.begin(), mass_.end());
  return 0.1 * M_PI * std::sqrt(m_min / params_.contact.normal.stiffness);
}

double Sample::mean_equal_area_diameter() const {
  double s = 0.0;
  for (double r : radius_)
    s += 2.0 * r;
  return size() > 0 ? s / size() : 0.0;
}

ContactNetworkSnapshot Sample::snapshot(std::uint64_t run_id) const {
  ContactNetworkSnapshot s;
  s.run_id = run_id;
  s.step = step_;
  s.time = time_;
  const int n = size();
  s.centre.resize(n);
  s.rotation.resize(n);
  s.velocity.resize(n);
  s.angular_velocity.resize(n);
  for (int g = 0; g < n; ++g) {
    s.centre[g] = position(g);
    s.rotation[g] = rotation(g);
    s.velocity[g] = velocity(g);
    s.angular_velocity[g] = angular_velocity(g);
  }
  s.vertex_offset.assign(offset_.begin(), offset_.end());
  // Vertices of the current (corrected) state; world_ holds those of the predicted state.
  s.vertices.resize(body_.size());
  for (int g = 0; g < n; ++g) {
    const double c = std::cos(rotation(g)), sn = std::sin(rotation(g));
    for (int k = offset_[g]; k < offset_[g + 1]; ++k)
      s.vertices[k] = s.centre[g] + rotate(body_[k], c, sn);
  }
  for (std::size_t k = 0; k < results_.size(); ++k) {
    const PairResult& r = results_[k];
    if (!(r.area > 0.0))
      continue;
    const ContactPair& p = neighbors_.pairs[k];
    s.contacts.push_back({p.i, p.j, r.point, r.normal, r.force, r.area});
  }
  for (int w = 0; w < 4; ++w)
    s.wall_position[w] = walls_.wall[w].coordinate;
  return s;
}

} // namespace cosmic::micro
