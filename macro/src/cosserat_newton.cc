// CosseratProblem::solve_step: the Newton loop of one load step (docs/macro.md): the line
// search and its fallback, the stall bound and the return to the best iterate, the limit on
// corrections, and the early cutbacks (divergence, no progress).
#include "cosmic/macro/cosserat_problem.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <deal.II/base/mpi.h>
#include <deal.II/lac/petsc_vector.h>
#include <iomanip>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace cosmic::macro {

using namespace dealii;

namespace {
/// Changes of the unilateral supports one load step may make before it fails (and is cut
/// back): contact that has not settled by then cycles.
constexpr unsigned int max_support_rounds = 10;

/// Where a residual is largest: "largest |R_i| = v N/m (component c) at (x, y) m", the DoF's
/// support point, over all ranks. For a step's failure message: a stall that sits in one element
/// (a corner, say) names it.
std::string largest_residual(const DoFHandler<2>& dh, const Mapping<2>& mapping,
                             const PETScWrappers::MPI::Vector& r, MPI_Comm comm) {
  double value = -1;
  types::global_dof_index dof = 0;
  for (const auto i : r.locally_owned_elements())
    if (std::abs(r[i]) > value) {
      value = std::abs(r[i]);
      dof = i;
    }
  // The support point and the component of that DoF, from a locally owned cell that has it.
  const FiniteElement<2>& fe = dh.get_fe();
  const std::vector<Point<2>>& unit = fe.get_unit_support_points();
  std::vector<types::global_dof_index> indices(fe.n_dofs_per_cell());
  std::array<double, 4> local = {value, 0, 0, -1}; // |R_i|, x, y, component
  for (const auto& cell : dh.active_cell_iterators()) {
    if (!cell->is_locally_owned() || local[3] >= 0)
      continue;
    cell->get_dof_indices(indices);
    for (unsigned int j = 0; j < indices.size(); ++j)
      if (indices[j] == dof) {
        const Point<2> x = mapping.transform_unit_to_real_cell(cell, unit[j]);
        local = {value, x[0], x[1], double(fe.system_to_component_index(j).first)};
        break;
      }
  }
  std::array<double, 4> best = local;
  for (const auto& part : Utilities::MPI::all_gather(comm, local))
    if (part[0] > best[0])
      best = part;
  std::ostringstream s;
  s << "largest |R_i| = " << best[0] << " N/m";
  if (best[3] >= 0) {
    static const char* const names[] = {"u1", "u2", "phi"};
    s << " (" << names[std::min(2, int(best[3]))] << ") at (" << best[1] << ", " << best[2]
      << ") m";
  }
  return s.str();
}
} // namespace

NewtonResult CosseratProblem::solve_step(double t) {
  current_load_ = t;
  make_constraints(t); // with the supports released in the accepted state (reject_step)
  solution_ = converged_solution_;
  solution_ghosted_ = solution_;
  make_increment_constraints();
  // Rates of the viscous regularization are taken over this step's pseudo-time increment.
  const double dt = (t - converged_load_) * scenario_.strain_per_load_factor();
  viscous_modulus_ = newton_.viscosity > 0 && dt > 0 ? newton_.viscosity / dt : 0.0;
  interpolate_kinematics(committed_strain_, committed_curvature_);

  NewtonResult result;
  double r0 = 0, last_correction = 0, step_change = 0, first_correction = 0;
  PETScWrappers::MPI::Vector change(owned_, comm_), base(owned_, comm_), best(owned_, comm_);
  double best_residual = std::numeric_limits<double>::infinity();
  bool returned_to_best = false; // once per step (stall_to_best)
  bool assembled = false;        // by the line search, at the iterate it accepted
  // The model and the system at solution_ for Newton iteration k; false (and the failure
  // recorded) on a ConstitutiveFailure.
  const auto evaluate_and_assemble = [&](unsigned int k, const AffineConstraints<double>& c) {
    std::string failure;
    if (!evaluate_model(failure)) {
      result.failure =
          "constitutive failure in Newton iteration " + std::to_string(k) + ": " + failure;
      return false;
    }
    assemble_system(true, c);
    return true;
  };
  double predicted_norm = 0; // |the extrapolated start's change of the solution|
  // Newton goes on from a new iterate (a return to the best one, a change of the supports):
  // no correction yet, and the step's change of the solution measured again.
  const auto restart_from_iterate = [&]() {
    last_correction = 0;
    change = solution_;
    change -= converged_solution_;
    step_change = change.l2_norm();
  };
  // Unilateral supports: the iteration's budgets count from the last change of the supports.
  unsigned int k_supports = 0, support_rounds = 0;
  // Converged at iterate k (stalled: by the stall rule). True: the step ends, converged, or
  // failed with result.failure. False: the unilateral supports changed (update_supports), and
  // Newton goes on from the iterate under the new constraints, its system assembled.
  const auto step_ends = [&](unsigned int k, bool stalled) {
    const unsigned int changes = supports_.empty() ? 0 : update_supports();
    if (changes == 0) {
      result.converged = true;
      result.stalled = stalled;
      result.iterations = k;
      return true;
    }
    result.support_changes += changes;
    if (++support_rounds > max_support_rounds) {
      result.failure = "the unilateral wall supports did not settle in " +
                       std::to_string(max_support_rounds) + " updates (the last changed " +
                       std::to_string(changes) + ")";
      return true;
    }
    if (verbose_)
      pcout_ << "    wall contact: " << changes << " support(s) released or held again\n";
    try {
      make_constraints(t);
    } catch (const std::runtime_error& e) { // e.g. a wall with no support left
      result.failure = e.what();
      return true;
    }
    make_sparsity_pattern();
    constraints_.distribute(solution_); // a support held again goes back onto its wall
    solution_ghosted_ = solution_;
    if (!evaluate_and_assemble(k + 1, zero_constraints_))
      return true;
    k_supports = k + 1;
    best_residual = std::numeric_limits<double>::infinity();
    returned_to_best = false;
    restart_from_iterate();
    return false;
  };
  for (unsigned int k = 0;; ++k) {
    // Iteration 0 linearises about the converged state and carries the increment of the
    // boundary values in its constraints; r0 then measures the whole load increment.
    const AffineConstraints<double>* constraints =
        k == 0 ? &increment_constraints_ : &zero_constraints_;
    if (!assembled && !evaluate_and_assemble(k, *constraints))
      return result;
    assembled = false;
    double r = residual_.l2_norm();
    if (k == 0)
      r0 = result.initial_residual = r;
    if (k == 0 && newton_.extrapolate && previous_load_increment_ > 0 && t > converged_load_ &&
        std::isfinite(r) && r > newton_.absolute_residual) {
      if (try_extrapolated_start(t, r0, r, predicted_norm)) {
        result.extrapolated = true;
        constraints = &zero_constraints_;
      } else if (!evaluate_and_assemble(k, increment_constraints_)) {
        return result; // the constant start again, its REV states and its system
      }
    }
    result.final_residual = r;
    result.residuals.push_back(r);
    if (verbose_)
      pcout_ << "    Newton " << std::setw(2) << k << ": |R| = " << std::scientific
             << std::setprecision(3) << r << ", |du| = " << last_correction << std::defaultfloat
             << '\n';
    if (!std::isfinite(r)) {
      result.failure = "residual is not finite in Newton iteration " + std::to_string(k);
      return result;
    }
    const bool tiny = r <= newton_.absolute_residual;
    if (k == 0 && tiny) {
      result.converged = true;
      return result;
    }
    if (k > 0) {
      const bool linear = r <= newton_.linear_tolerance * r0;
      const bool residual_ok = r <= newton_.residual_tolerance * r0;
      const bool increment_ok = last_correction <= newton_.increment_tolerance * step_change;
      // Stalled: two iterations have not halved |R| (a cycle, or a crawl at a jump).
      const bool stalled = k >= k_supports + 3 && r > 0.5 * result.residuals[k - 2];
      if (tiny || linear || (residual_ok && increment_ok) ||
          (stalled && r <= newton_.stall_residual)) {
        if (step_ends(k, !(tiny || linear || (residual_ok && increment_ok))))
          return result;
        assembled = true;
        continue;
      }
      if (r < best_residual) {
        best_residual = r;
        best = solution_;
      }
      // Past a jump, or out of iterations: back to the best iterate if it was acceptable.
      if (newton_.stall_to_best && !returned_to_best && best_residual <= newton_.stall_residual &&
          (stalled || k - k_supports == newton_.max_iterations ||
           r > newton_.divergence_factor * r0)) {
        returned_to_best = true;
        solution_ = best;
        solution_ghosted_ = solution_;
        if (!evaluate_and_assemble(k + 1, zero_constraints_))
          return result;
        const double rb = residual_.l2_norm();
        if (verbose_)
          pcout_ << "    back to the best iterate of the step (|R| was " << std::scientific
                 << std::setprecision(3) << best_residual << ")" << std::defaultfloat << '\n';
        if (rb <= newton_.stall_residual) {
          if (step_ends(k + 1, true)) {
            result.residuals.push_back(rb);
            result.final_residual = rb;
            return result;
          }
          assembled = true;
          continue;
        }
        // The REVs answer otherwise there now: Newton goes on from it, if it has iterations left.
        if (k - k_supports < newton_.max_iterations) {
          assembled = true;
          restart_from_iterate();
          continue;
        }
      }
      if (newton_.progress_iterations > 0 && k - k_supports == newton_.progress_iterations &&
          best_residual > 0.5 * r0) {
        std::ostringstream s;
        s << "no progress: |R| above |R_0| / 2 after " << k << " iterations (best " << best_residual
          << ", |R_0| = " << r0 << ")";
        result.failure = s.str();
        return result;
      }
      if (r > newton_.divergence_factor * r0) {
        result.failure = "Newton diverged: |R| grew from " + std::to_string(r0) + " to " +
                         std::to_string(r) + " in " + std::to_string(k) + " iterations";
        return result;
      }
    }
    if (k - k_supports == newton_.max_iterations) {
      std::ostringstream s;
      s << "Newton did not converge in " << k << " iterations (|R| = " << r << ", |R_0| = " << r0
        << "; " << largest_residual(dof_handler_, mapping_, residual_, comm_) << ")";
      result.failure = s.str();
      return result;
    }
    try {
      result.linear_iterations += solve_linear_system(*constraints);
    } catch (const std::exception& e) {
      result.failure = std::string("linear solver failed: ") + e.what();
      return result;
    }
    // The trust region: no later correction larger than the first (times the ratio).
    const double norm = increment_.l2_norm();
    if (k == 0) {
      // From the extrapolated start, the step's whole change sets the scale.
      first_correction = std::max(norm, predicted_norm);
    } else if (newton_.max_correction_ratio > 0 &&
               norm > newton_.max_correction_ratio * first_correction && norm > 0) {
      increment_ *= newton_.max_correction_ratio * first_correction / norm;
      ++result.limited_corrections;
      if (verbose_)
        pcout_ << "    correction limited from " << std::scientific << std::setprecision(3) << norm
               << " to " << newton_.max_correction_ratio * first_correction << std::defaultfloat
               << '\n';
    }
    // Backtracking on |R| from the second iteration on (the first carries the boundary values
    // and is taken whole, unless it starts from the extrapolated predictor): halve the correction
    // while it does not lower the residual or the model fails at it.
    base = solution_;
    double alpha = 1;
    bool full_usable = false; // the model answered the whole correction with a finite |R|
    for (unsigned int cut = 0;; ++cut) {
      solution_ = base;
      solution_.add(alpha, increment_);
      solution_ghosted_ = solution_;
      if ((k == 0 && !result.extrapolated) || newton_.line_search_steps == 0)
        break;
      // A correction at which the model fails is halved like one that raises |R| (the macro
      // tangent can be poor where REVs rearrange); only the last cut fails the step.
      if (!evaluate_and_assemble(k + 1, zero_constraints_)) {
        if (cut == newton_.line_search_steps)
          return result;
        result.failure.clear();
        alpha *= 0.5;
        ++result.line_search_cuts;
        continue;
      }
      assembled = true;
      const double r_new = residual_.l2_norm();
      if (cut == 0)
        full_usable = std::isfinite(r_new);
      if (std::isfinite(r_new) && r_new < (1 - 1e-4 * alpha) * r)
        break;
      if (cut == newton_.line_search_steps) {
        // No halving lowers |R|. The smallest correction leaves the iterate almost where it
        // was, and the next iteration asks nearly the same correction again; with the full
        // fallback the whole correction is taken instead, to move past the REVs' jumps.
        if (newton_.line_search_full_fallback && full_usable && alpha < 1) {
          alpha = 1;
          solution_ = base;
          solution_.add(alpha, increment_);
          solution_ghosted_ = solution_;
          if (!evaluate_and_assemble(k + 1, zero_constraints_))
            return result;
        }
        break;
      }
      alpha *= 0.5;
      ++result.line_search_cuts;
    }
    last_correction = alpha * increment_.l2_norm();
    change = solution_;
    change -= converged_solution_;
    step_change = change.l2_norm();
  }
}

bool CosseratProblem::try_extrapolated_start(double t, double r0, double& r, double& change) {
  // The last step's increment scaled to this one. It satisfies the boundary values of t
  // (they are linear in t); distribute() makes them exact.
  const double ratio = (t - converged_load_) / previous_load_increment_;
  solution_.add(ratio, previous_increment_);
  constraints_.distribute(solution_);
  solution_ghosted_ = solution_;
  std::string failure;
  const bool answered = evaluate_model(failure);
  if (answered)
    assemble_system(true, zero_constraints_);
  const double rp = answered ? residual_.l2_norm() : std::numeric_limits<double>::infinity();
  if (std::isfinite(rp) && rp < r0) {
    if (verbose_)
      pcout_ << "    extrapolated start (the constant start's |R_0| = " << std::scientific
             << std::setprecision(3) << r0 << ")" << std::defaultfloat << '\n';
    r = rp;
    change = ratio * previous_increment_.l2_norm();
    return true;
  }
  if (verbose_)
    pcout_ << "    extrapolated start not taken ("
           << (answered ? "|R| = " + std::to_string(rp) : failure) << ")\n";
  model_.revert();
  solution_ = converged_solution_;
  solution_ghosted_ = solution_;
  return false;
}

} // namespace cosmic::macro
