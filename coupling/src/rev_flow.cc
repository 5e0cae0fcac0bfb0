// RevFlow: the REV's grains as a DEM under the REV's boundary constraints (rev_flow.h).
#include <algorithm>
#include <cmath>
#include <cosmic/coupling/rev_flow.h>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace cosmic::coupling {

namespace {

void check(bool ok, const std::string& what) {
  if (!ok)
    throw std::invalid_argument("RevFlow: " + what);
}

} // namespace

RevFlow::RevFlow(const RevMaterialPoint& point, const RevFlowParameters& parameters)
    : point_(point), params_(parameters), state_(point.committed_state()),
      kinematics_(point.committed_kinematics()) {
  check(point.parameters().solver == RevSolver::newton,
        "the REV needs solver newton (its boundary constraints are the static solver's)");
  check(!state_.parameters().contact.tangential.enabled,
        "the tangential contact law is not supported (the REV's grains are frictionless)");
  check(params_.time_step >= 0, "time_step must be >= 0");
  check(params_.background_damping >= 0, "background_damping must be >= 0");
  const micro::DofConstraints& c = point.constraints();
  check(c.closed() && c.dofs() == 3 * state_.size(), "the REV's constraints are not built");
  dt_ = params_.time_step > 0               ? params_.time_step
        : state_.parameters().time_step > 0 ? state_.parameters().time_step
                                            : 0.25 * state_.time_step_bound();
  state_.parameters().time_step = dt_;
  const int n = state_.size();
  mass_.resize(3 * n);
  Eigen::VectorXd q(3 * n);
  for (int g = 0; g < n; ++g) {
    mass_.segment<3>(3 * g) << state_.mass(g), state_.mass(g), state_.inertia(g);
    q.segment<3>(3 * g) << state_.position(g).x(), state_.position(g).y(), state_.rotation(g);
  }
  const Eigen::SparseMatrix<double>& Z = c.Z();
  const Eigen::SparseMatrix<double> mz = Z.transpose() * mass_.asDiagonal() * Z;
  mz_.compute(mz);
  check(mz_.info() == Eigen::Success, "the masters' mass matrix is singular");
  z_ = c.masters_of(q);
  zdot_ = Eigen::VectorXd::Zero(z_.size());
  b_rate_ = Eigen::VectorXd::Zero(c.equations());
  place();
  zddot_ = acceleration();
}

void RevFlow::set_rate(const Eigen::Matrix2d& strain_rate, const Vec2& curvature_rate) {
  rate_.strain = strain_rate;
  rate_.curvature = curvature_rate;
  // b is affine in the kinematics: its rate is the change of b over one unit of the rate.
  b_rate_ = point_.constraint_values(rate_) - point_.constraint_values(CosseratKinematics{});
}

void RevFlow::place() {
  const micro::DofConstraints& c = point_.constraints();
  const Eigen::VectorXd q = c.expand(z_, point_.constraint_values(kinematics_));
  // q' = Z z' + N b', b' the rates of the right-hand sides.
  const Eigen::VectorXd qdot = c.Z() * zdot_ + c.N() * b_rate_;
  for (int g = 0; g < state_.size(); ++g) {
    state_.set_position(g, Vec2(q(3 * g), q(3 * g + 1)), q(3 * g + 2));
    state_.set_velocity(g, Vec2(qdot(3 * g), qdot(3 * g + 1)), qdot(3 * g + 2));
  }
  state_.evaluate_forces();
  const double overlap = state_.max_overlap_ratio();
  if (!(overlap <= state_.parameters().max_overlap_ratio))
    throw micro::BlowUp("RevFlow: an overlap of " + std::to_string(overlap) + " of a grain's area",
                        steps_, -1);
}

Eigen::VectorXd RevFlow::acceleration() const {
  const int n = state_.size();
  Eigen::VectorXd f(3 * n);
  for (int g = 0; g < n; ++g)
    f.segment<3>(3 * g) << state_.contact_force(g).x(), state_.contact_force(g).y(),
        state_.contact_moment(g);
  Eigen::VectorXd fz = point_.constraints().Z().transpose() * f;
  Eigen::VectorXd a = mz_.solve(fz);
  if (params_.background_damping > 0)
    a -= params_.background_damping * zdot_;
  if (!a.allFinite())
    throw micro::BlowUp("RevFlow: a non-finite acceleration", steps_, -1);
  return a;
}

void RevFlow::step() {
  zdot_ += 0.5 * dt_ * zddot_;
  z_ += dt_ * zdot_;
  kinematics_.strain += dt_ * rate_.strain;
  kinematics_.curvature += dt_ * rate_.curvature;
  place(); // the dampers see the half-step velocity
  zddot_ = acceleration();
  zdot_ += 0.5 * dt_ * zddot_;
  time_ += dt_;
  ++steps_;
}

double RevFlow::kinetic_energy() const {
  const Eigen::VectorXd p = point_.constraints().Z() * zdot_;
  return 0.5 * p.dot(mass_.asDiagonal() * p);
}

double RevFlow::constraint_violation() const {
  const int n = state_.size();
  Eigen::VectorXd q(3 * n);
  for (int g = 0; g < n; ++g)
    q.segment<3>(3 * g) << state_.position(g).x(), state_.position(g).y(), state_.rotation(g);
  return point_.constraints().violation(q, point_.constraint_values(kinematics_));
}

int RevFlow::grains_outside_frame() const {
  const std::vector<int>& boundary = point_.boundary_ids();
  const int nb = static_cast<int>(boundary.size());
  Vec2 c(0, 0);
  for (const int g : boundary)
    c += state_.position(g) / nb;
  std::vector<std::pair<double, Vec2>> ring;
  for (const int g : boundary) {
    const Vec2 d = state_.position(g) - c;
    ring.emplace_back(std::atan2(d.y(), d.x()), state_.position(g));
  }
  std::sort(ring.begin(), ring.end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<char> on_boundary(state_.size(), 0);
  for (const int g : boundary)
    on_boundary[g] = 1;
  int outside = 0;
  for (int g = 0; g < state_.size(); ++g) {
    if (on_boundary[g])
      continue;
    // Winding number of the polygon about x (crossings of the ray towards +x).
    const Vec2 x = state_.position(g);
    int winding = 0;
    for (int k = 0; k < nb; ++k) {
      const Vec2& a = ring[k].second;
      const Vec2& b = ring[(k + 1) % nb].second;
      const double side = (b.x() - a.x()) * (x.y() - a.y()) - (x.x() - a.x()) * (b.y() - a.y());
      if (a.y() <= x.y() && b.y() > x.y() && side > 0)
        ++winding;
      else if (a.y() > x.y() && b.y() <= x.y() && side < 0)
        --winding;
    }
    outside += winding == 0;
  }
  return outside;
}

} // namespace cosmic::coupling
