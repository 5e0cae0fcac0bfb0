// CosseratProblem::update_supports: the active set of the unilateral supports (rigid walls
// that push but do not pull, Scenario::unilateral_supports; docs/macro.md).
#include "cosmic/macro/cosserat_problem.h"

#include <cmath>
#include <deal.II/base/mpi.h>

namespace cosmic::macro {

using namespace dealii;

double CosseratProblem::support_force(types::global_dof_index dof) const {
  // f_int - f_ext at the DoF, with the nodal loads taken back out of f_ext: what the support
  // adds to the loads (a wall's load acts on the DoF its supports are tied to, its faces carry
  // no traction, so for a wall's DoF this is the internal force).
  double f = unconstrained_residual_(dof);
  for (const auto& [at, load] : scenario_.nodal_loads(current_load_, released_))
    if (at == dof)
      f += load;
  return f;
}

unsigned int CosseratProblem::update_supports() {
  // The force of each owned held support, once (support_force reads the nodal loads).
  std::vector<double> force(supports_.size(), 0.0);
  // Tolerances: a tension below 1e-3 of the mean held force does not release a support (the
  // consistent nodal forces of a quadratic face change sign near the edge of a contact), and
  // a penetration below 1e-9 of the largest displacement of a support does not hold it again.
  double force_sum = 0, held = 0, largest = 0;
  for (std::size_t i = 0; i < supports_.size(); ++i) {
    const auto dof = supports_[i].dof;
    if (!owned_.is_element(dof))
      continue;
    largest = std::max(largest, std::abs(solution_ghosted_(dof)));
    if (!released_.count(dof)) {
      force[i] = support_force(dof);
      force_sum += std::abs(force[i]);
      held += 1;
    }
  }
  force_sum = Utilities::MPI::sum(force_sum, comm_);
  held = Utilities::MPI::sum(held, comm_);
  largest = Utilities::MPI::max(largest, comm_);
  const double force_tolerance = held > 0 ? 1e-3 * force_sum / held : 0.0;
  const double gap_tolerance = 1e-9 * largest;

  std::vector<types::global_dof_index> flips;
  for (std::size_t i = 0; i < supports_.size(); ++i) {
    const UnilateralSupport& s = supports_[i];
    if (!owned_.is_element(s.dof))
      continue;
    if (!released_.count(s.dof)) {
      if (s.direction * force[i] < -force_tolerance) // the wall would pull
        flips.push_back(s.dof);
    } else {
      const auto wall = scenario_.wall_dof(s.wall, released_);
      const double position = wall == numbers::invalid_dof_index ? 0.0 : solution_ghosted_(wall);
      if (s.direction * (solution_ghosted_(s.dof) - position) < -gap_tolerance) // through it
        flips.push_back(s.dof);
    }
  }
  unsigned int changes = 0;
  for (const auto& part : Utilities::MPI::all_gather(comm_, flips))
    for (const auto dof : part) {
      if (!released_.erase(dof))
        released_.insert(dof);
      ++changes;
    }
  return changes;
}

} // namespace cosmic::macro
