#include "boundary_average.h"

#include <cmath>
#include <cosmic/coupling/rev_material_point.h>
#include <limits>
#include <stdexcept>
#include <string>

namespace cosmic::coupling {

namespace {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();

void check(bool ok, const std::string& what) {
  if (!ok)
    throw std::invalid_argument("RevMaterialPoint: " + what);
}

} // namespace

RevMaterialPoint::RevMaterialPoint(const micro::Sample& source, int basis, double radius,
                                   const RevMaterialParameters& parameters)
    : params_(parameters), radius_(radius) {
  check(basis >= 0 && basis < source.size(), "basis grain " + std::to_string(basis) +
                                                 " out of range [0, " +
                                                 std::to_string(source.size()) + ")");
  check(radius > 0.0, "the radius must be > 0");
  check(params_.ramp_steps >= 1, "ramp_steps must be >= 1");
  check(params_.unbalanced_tolerance > 0.0, "unbalanced_tolerance must be > 0");
  check(params_.check_interval >= 1, "check_interval must be >= 1");
  check(params_.max_relaxation_steps > params_.ramp_steps,
        "max_relaxation_steps must exceed ramp_steps (it counts the ramp)");
  check(params_.strain_step > 0.0, "strain_step must be > 0");
  check(params_.relaxation_damping >= 0.0, "relaxation_damping must be >= 0");

  // Members by the same test as a RevSet (rev_set.h), on the source's current centres.
  origin_ = source.position(basis);
  const double r2 = radius * radius;
  std::vector<int> id(source.size(), -1); // source grain -> REV grain
  micro::SampleParameters p = source.parameters();
  p.walls = false;
  p.threads = 1;
  committed_ = micro::Sample(p);
  for (int g = 0; g < source.size(); ++g) {
    if (g != basis && !inside_rev(source.position(g), origin_, r2))
      continue;
    const micro::PolygonView v = source.world_polygon(g);
    id[g] =
        committed_.add_grain(std::vector<Vec2>(v.v, v.v + v.n), source.mass(g) / source.area(g));
  }
  // Boundary particles: members touching a non-member or a wall in the source state.
  std::vector<char> is_boundary(source.size(), 0);
  const auto& pairs = source.pairs();
  const auto& results = source.pair_results();
  for (std::size_t k = 0; k < pairs.size() && k < results.size(); ++k) {
    if (!(results[k].area > 0.0))
      continue;
    const int i = pairs[k].i, j = pairs[k].j;
    const bool i_in = id[i] >= 0, j_in = j >= 0 && id[j] >= 0;
    if (i_in && !j_in)
      is_boundary[i] = 1;
    if (j_in && !i_in)
      is_boundary[j] = 1;
  }
  for (int g = 0; g < source.size(); ++g)
    if (is_boundary[g]) {
      boundary_.push_back(id[g]);
      boundary_ref_.push_back(source.position(g) - origin_);
      committed_.prescribe_motion(id[g], Vec2(0, 0), 0.0);
    }
  check(boundary_.size() >= 3, "the REV of radius " + std::to_string(radius) + " m around grain " +
                                   std::to_string(basis) + " has " +
                                   std::to_string(boundary_.size()) +
                                   " boundary particles; at least 3 are needed");
  double mass = 0;
  for (int g = 0; g < committed_.size(); ++g)
    mass += committed_.mass(g) / committed_.size();
  committed_.set_background_damping(params_.relaxation_damping *
                                    std::sqrt(p.contact.normal.stiffness / mass));
  committed_.evaluate_forces();
  mean_diameter_ = committed_.mean_equal_area_diameter();
  trial_ = committed_;
  response_.tangent.setConstant(nan);
}

std::int64_t RevMaterialPoint::drive(micro::Sample& s, const CosseratKinematics& from,
                                     const CosseratKinematics& to, double& unbalanced,
                                     bool& converged) const {
  const double ramp_time = params_.ramp_steps * s.parameters().time_step;
  const Eigen::Matrix2d dg = to.strain - from.strain;
  const Vec2 dk = to.curvature - from.curvature;
  // The increment at constant speed over the ramp, then the exact targets, held at rest.
  for (std::size_t b = 0; b < boundary_.size(); ++b) {
    const Vec2& X = boundary_ref_[b];
    s.prescribe_motion(boundary_[b], Vec2(dg * X) / ramp_time, dk.dot(X) / ramp_time);
  }
  s.run(params_.ramp_steps);
  for (std::size_t b = 0; b < boundary_.size(); ++b) {
    const Vec2& X = boundary_ref_[b];
    s.set_position(boundary_[b], origin_ + X + to.strain * X, to.curvature.dot(X));
    s.prescribe_motion(boundary_[b], Vec2(0, 0), 0.0);
  }
  std::int64_t steps = params_.ramp_steps;
  converged = false;
  unbalanced = std::numeric_limits<double>::infinity();
  while (steps < params_.max_relaxation_steps) {
    s.run(params_.check_interval);
    steps += params_.check_interval;
    unbalanced = s.diagnostics().unbalanced_force_ratio;
    if (unbalanced < params_.unbalanced_tolerance) {
      converged = true;
      break;
    }
  }
  // Reactions of the final state, not of the last predictor stage.
  s.evaluate_forces();
  return steps;
}

RevResult RevMaterialPoint::average(const micro::Sample& s) const {
  const int nb = static_cast<int>(boundary_.size());
  std::vector<detail::BoundaryEntry> entry(nb);
  for (int b = 0; b < nb; ++b) {
    const int g = boundary_[b];
    entry[b] = {s.position(g) - origin_, s.reaction_force(g), s.reaction_moment(g)};
  }
  RevResult out;
  out.members = s.size();
  detail::AverageScratch scratch;
  scratch.reserve(nb);
  Vec2 xc;
  detail::average_boundary(entry.data(), nb, 0, origin_, radius_, scratch, out, xc);
  out.love_weber_stress.setConstant(nan);
  out.residual_bound = nan;
  return out;
}

Eigen::Matrix<double, 6, 1> RevMaterialPoint::components(const RevResult& r) {
  Eigen::Matrix<double, 6, 1> c;
  c << r.stress(0, 0), r.stress(0, 1), r.stress(1, 0), r.stress(1, 1), r.couple_stress.x(),
      r.couple_stress.y();
  return c;
}

const RevMaterialResponse& RevMaterialPoint::evaluate(const CosseratKinematics& k, bool tangent) {
  // A blow-up leaves no trial state behind: commit() then refuses, the committed state is intact.
  has_trial_ = false;
  trial_ = committed_;
  response_ = RevMaterialResponse{};
  try {
    response_.steps = drive(trial_, committed_kinematics_, k, response_.unbalanced_force_ratio,
                            response_.converged);
  } catch (...) {
    trial_ = committed_;
    throw;
  }
  trial_kinematics_ = k;
  has_trial_ = true;
  response_.average = average(trial_);
  if (tangent) {
    const Eigen::Matrix<double, 6, 1> base = components(response_.average);
    for (int c = 0; c < 6; ++c) {
      CosseratKinematics perturbed = k;
      const double h = c < 4 ? params_.strain_step : params_.strain_step / mean_diameter_;
      if (c < 4)
        perturbed.strain(c / 2, c % 2) += h;
      else
        perturbed.curvature(c - 4) += h;
      micro::Sample s = trial_;
      double unbalanced;
      bool converged;
      response_.steps += drive(s, k, perturbed, unbalanced, converged);
      response_.tangent.col(c) = (components(average(s)) - base) / h;
    }
  }
  return response_;
}

void RevMaterialPoint::commit() {
  if (!has_trial_)
    throw std::logic_error("RevMaterialPoint::commit: no trial state (call evaluate first)");
  committed_ = trial_;
  committed_kinematics_ = trial_kinematics_;
  has_trial_ = false;
}

void RevMaterialPoint::revert() {
  has_trial_ = false;
  trial_ = committed_;
  trial_kinematics_ = committed_kinematics_;
}

} // namespace cosmic::coupling
