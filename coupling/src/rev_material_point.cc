#include "boundary_average.h"
#include "rev_boundary_constraints.h"
#include "rev_evaluate.h"

#include <algorithm>
#include <cmath>
#include <cosmic/coupling/rev_material_point.h>
#include <limits>
#include <optional>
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

const char* to_string(RevSolvePath p) {
  switch (p) {
  case RevSolvePath::newton:
    return "newton";
  case RevSolvePath::dynamic:
    return "dynamic";
  case RevSolvePath::dynamic_polished:
    return "dynamic+newton";
  case RevSolvePath::relaxed:
    return "relaxed+newton";
  case RevSolvePath::committed:
    return "committed";
  case RevSolvePath::flowing:
    return "flowing";
  }
  return "?";
}

const char* to_string(RevBoundary b) {
  switch (b) {
  case RevBoundary::affine:
    return "affine";
  case RevBoundary::periodic:
    return "periodic";
  case RevBoundary::minimal:
    return "minimal";
  }
  return "?";
}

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
  check(params_.max_grain_move > 0.0, "max_grain_move must be > 0");
  check(params_.max_substeps >= 1, "max_substeps must be >= 1");
  check(params_.max_relaxation_iterations >= 1, "max_relaxation_iterations must be >= 1");
  check(params_.max_descent_iterations >= 1, "max_descent_iterations must be >= 1");
  check(params_.descent_newton_interval >= 1, "descent_newton_interval must be >= 1");
  check(params_.max_saddle_escapes >= 0, "max_saddle_escapes must be >= 0");
  check(params_.flow_iterations >= 0, "flow_iterations must be >= 0");
  check(params_.flow_strain >= 0, "flow_strain must be >= 0");
  check(params_.quasi_static_tolerance >= 0.0, "quasi_static_tolerance must be >= 0");
  check(params_.descent_stall_ratio >= 0.0 && params_.descent_stall_ratio < 1.0,
        "descent_stall_ratio must be in [0, 1)");
  check(params_.boundary == RevBoundary::affine || params_.solver == RevSolver::newton,
        std::string("boundary ") + to_string(params_.boundary) +
            " needs solver newton (the dynamics hold the boundary particles, as affine does)");
  check(params_.newton.tolerance > 0.0, "newton.tolerance must be > 0");
  check(params_.newton.max_iterations >= 1, "newton.max_iterations must be >= 1");
  check(params_.newton.max_halvings >= 0, "newton.max_halvings must be >= 0");
  check(params_.newton.regularization >= 0.0, "newton.regularization must be >= 0");
  check(params_.newton.max_overlap_ratio > 0.0, "newton.max_overlap_ratio must be > 0");
  check(params_.solver == RevSolver::dynamic || !source.parameters().contact.tangential.enabled,
        "solver newton needs the normal contact law alone (the tangential law has a history); "
        "use solver dynamic");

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
      is_boundary[i] = j < 0 ? 2 : std::max<char>(is_boundary[i], 1); // 2: touches a wall
    if (j_in && !i_in)
      is_boundary[j] = 1;
  }
  on_boundary_.assign(committed_.size(), 0);
  for (int g = 0; g < source.size(); ++g)
    if (is_boundary[g]) {
      on_boundary_[id[g]] = 1;
      boundary_.push_back(id[g]);
      boundary_ref_.push_back(source.position(g) - origin_);
      at_wall_.push_back(is_boundary[g] == 2);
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
  if (params_.solver != RevSolver::newton)
    return;
  build_constraints();
}

void RevMaterialPoint::build_constraints() {
  contacts_ = micro::StaticContacts(committed_);
  detail::RevConstraintSet set = detail::rev_boundary_constraints(
      params_.boundary, contacts_.dofs(), boundary_, boundary_ref_, at_wall_, origin_);
  constraints_ = std::move(set.constraints);
  constraint_offsets_ = std::move(set.offsets);
  constraint_rates_ = std::move(set.rates);
  pairs_ = std::move(set.pairs);
  micro::StaticContactState consolidated;
  contacts_.evaluate(contacts_.configuration(committed_), false, consolidated);
  reference_force_ = consolidated.mean_contact_force;
}

Eigen::VectorXd RevMaterialPoint::constraint_values(const CosseratKinematics& k) const {
  Eigen::Matrix<double, 6, 1> v;
  v << k.strain(0, 0), k.strain(0, 1), k.strain(1, 0), k.strain(1, 1), k.curvature.x(),
      k.curvature.y();
  return constraint_offsets_ + constraint_rates_ * v;
}

double RevMaterialPoint::constraint_violation() const {
  if (params_.solver != RevSolver::newton)
    return nan;
  return constraints_.violation(contacts_.configuration(trial_),
                                constraint_values(trial_kinematics_));
}

void RevMaterialPoint::predict(Eigen::VectorXd& q, const CosseratKinematics& from,
                               const CosseratKinematics& to) const {
  const Eigen::Matrix2d dg = to.strain - from.strain;
  const Vec2 dk = to.curvature - from.curvature;
  for (int g = 0; g < contacts_.grains(); ++g) {
    const Vec2 X = Vec2(q(3 * g), q(3 * g + 1)) - origin_;
    q.segment<2>(3 * g) += dg * X;
    q(3 * g + 2) += dk.dot(X);
  }
}

void RevMaterialPoint::apply(micro::Sample& s, const Eigen::VectorXd& q) const {
  for (int g = 0; g < s.size(); ++g)
    s.set_position(g, Vec2(q(3 * g), q(3 * g + 1)), q(3 * g + 2));
  s.set_at_rest();
  s.evaluate_forces();
}

bool RevMaterialPoint::newton(Eigen::VectorXd& q, const CosseratKinematics& to,
                              micro::StaticEquilibrium& solver,
                              micro::StaticSolverReport& report) const {
  const Eigen::VectorXd predictor = q;
  report = solver.solve(q, constraint_values(to));
  if (!report.converged || !report.stable)
    return false;
  double move = 0;
  for (int g = 0; g < contacts_.grains(); ++g) {
    const double dx = (q.segment<2>(3 * g) - predictor.segment<2>(3 * g)).norm();
    const double arc = std::abs(q(3 * g + 2) - predictor(3 * g + 2)) * committed_.radius(g);
    move = std::max(move, std::max(dx, arc));
  }
  return move <= params_.max_grain_move * mean_diameter_;
}

Eigen::Matrix<double, 6, 6>
RevMaterialPoint::condensed_tangent(const micro::StaticEquilibrium& solver,
                                    const micro::Sample& s) const {
  Eigen::MatrixXd dq, dR;
  solver.sensitivities(constraint_rates_, dq, dR);
  const int nb = static_cast<int>(boundary_.size());
  std::vector<detail::BoundaryEntry> entry(nb), d_entry(nb);
  for (int b = 0; b < nb; ++b) {
    const int g = boundary_[b];
    entry[b] = {s.position(g) - origin_, -Vec2(s.contact_force(g)), -s.contact_moment(g)};
  }
  detail::AverageScratch scratch;
  scratch.reserve(nb);
  RevResult r;
  Vec2 xc;
  Eigen::Matrix<double, 6, 6> C = Eigen::Matrix<double, 6, 6>::Constant(nan);
  if (!detail::average_boundary(entry.data(), nb, 0, origin_, radius_, scratch, r, xc))
    return C;
  for (int c = 0; c < 6; ++c) {
    for (int b = 0; b < nb; ++b) {
      const int g = boundary_[b];
      d_entry[b] = {Vec2(dq(3 * g, c), dq(3 * g + 1, c)), Vec2(dR(3 * g, c), dR(3 * g + 1, c)),
                    dR(3 * g + 2, c)};
    }
    Eigen::Matrix2d dT;
    Vec2 dm;
    double dV;
    detail::average_boundary_derivative(entry.data(), d_entry.data(), nb, scratch, r, xc, dT, dm,
                                        &dV);
    if (params_.stress == RevStressDefinition::rim_half) {
      // d of -(1/2V) sum f_on_i (x_j - x_i) over the contacts between boundary particles.
      const Eigen::Matrix2d corr = rim_correction(s, r.volume);
      Eigen::Matrix2d d = Eigen::Matrix2d::Zero();
      for (const micro::StaticContact& ct : solver.state().contacts) {
        if (!on_boundary_[ct.i] || !on_boundary_[ct.j])
          continue;
        Eigen::Matrix<double, 6, 1> dqij;
        dqij << dq.block<3, 1>(3 * ct.i, c), dq.block<3, 1>(3 * ct.j, c);
        const Vec2 df_j = ct.block.block<2, 6>(3, 0) * dqij; // d(force on j)
        const Vec2 l = s.position(ct.j) - s.position(ct.i);
        const Vec2 dl(dqij(3) - dqij(0), dqij(4) - dqij(1));
        d += (-df_j) * l.transpose() + (-ct.force) * dl.transpose();
      }
      dT += -d / (2.0 * r.volume) - corr * (dV / r.volume);
    }
    C.col(c) << dT(0, 0), dT(0, 1), dT(1, 0), dT(1, 1), dm.x(), dm.y();
  }
  return C;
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
  if (detail::average_boundary(entry.data(), nb, 0, origin_, radius_, scratch, out, xc) &&
      params_.stress == RevStressDefinition::rim_half)
    out.stress += rim_correction(s, out.volume);
  out.love_weber_stress.setConstant(nan);
  out.residual_bound = nan;
  return out;
}

Eigen::Matrix2d RevMaterialPoint::rim_correction(const micro::Sample& s, double volume) const {
  Eigen::Matrix2d sum = Eigen::Matrix2d::Zero();
  const auto& pairs = s.pairs();
  const auto& res = s.pair_results();
  for (std::size_t k = 0; k < pairs.size() && k < res.size(); ++k) {
    const int i = pairs[k].i, j = pairs[k].j;
    if (!(res[k].area > 0.0) || j < 0 || !on_boundary_[i] || !on_boundary_[j])
      continue;
    sum += (-res[k].force) * (s.position(j) - s.position(i)).transpose(); // f_on_i (x_j - x_i)
  }
  return -sum / (2.0 * volume);
}

Eigen::Matrix<double, 6, 1> RevMaterialPoint::components(const RevResult& r) {
  Eigen::Matrix<double, 6, 1> c;
  c << r.stress(0, 0), r.stress(0, 1), r.stress(1, 0), r.stress(1, 1), r.couple_stress.x(),
      r.couple_stress.y();
  return c;
}

double RevMaterialPoint::strain_increment(const CosseratKinematics& k) const {
  return std::max((k.strain - committed_kinematics_.strain).cwiseAbs().maxCoeff(),
                  (k.curvature - committed_kinematics_.curvature).cwiseAbs().maxCoeff() *
                      mean_diameter_);
}

void RevMaterialPoint::commit() {
  if (!has_trial_)
    throw std::logic_error("RevMaterialPoint::commit: no trial state (call evaluate first)");
  if (trial_flowing_ && params_.steady_flow && params_.quasi_static_tolerance > 0)
    settle_flow();
  committed_ = trial_;
  committed_kinematics_ = trial_kinematics_;
  committed_equilibrium_ = trial_equilibrium_;
  committed_quasi_static_ = trial_quasi_static_;
  committed_flowing_ = trial_flowing_;
  committed_tangent_ = trial_tangent_;
  has_trial_ = false;
  relaxed_valid_ = false;
  warm_valid_ = false;
  flow_latched_ = false;
}

void RevMaterialPoint::revert() {
  has_trial_ = false;
  relaxed_valid_ = false;
  warm_valid_ = false;
  flow_latched_ = false;
  trial_ = committed_;
  trial_kinematics_ = committed_kinematics_;
  trial_equilibrium_ = committed_equilibrium_;
  trial_quasi_static_ = committed_quasi_static_;
  trial_flowing_ = committed_flowing_;
  trial_tangent_ = committed_tangent_;
}

} // namespace cosmic::coupling
