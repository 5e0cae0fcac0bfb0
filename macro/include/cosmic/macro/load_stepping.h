#pragma once
/**
 * @file
 * Load stepping with cutbacks around CosseratProblem::solve_step.
 *
 * The load factor goes from 0 to 1 in equal increments. A step whose Newton iteration fails
 * (divergence, no convergence, linear-solver or constitutive failure) is rejected: the
 * model's history and the solution are reverted, the increment is halved and the step is
 * retried; the reason is logged. After a successful cut-back step the increment grows back
 * (doubling, up to the nominal one). An unconverged step is never accepted: after
 * `Max cutbacks` halvings in a row, or when the increment would fall below the nominal one
 * over 2^(Max cutbacks) (cutbacks recurring over several steps), the run stops with an
 * exception naming the cause, and
 * the steps converged so far have already been reported to the callback (and written).
 */
#include "cosmic/macro/cosserat_problem.h"
#include "cosmic/macro/parameters.h"

#include <functional>
#include <stdexcept>

namespace cosmic::macro {

/// Where a load path stands after an accepted step: enough to continue it (checkpoints).
struct LoadPathState {
  unsigned int step = 0;  ///< the last accepted step (0: the initial state)
  double load_factor = 0; ///< its load factor
  double increment = 0;   ///< the next step's increment (after growth); 0: the nominal one
  /// Accepted steps in a row below Small increment times the nominal one, to this step
  /// (LoadSteppingParameters::max_small_steps): a restart counts on from it.
  unsigned int small_steps = 0;
};

/// A load path that cannot go on (a step failed after its cutbacks, or the initial state).
/// Thrown on every rank at once: the Newton results it follows are agreed by all ranks.
struct LoadPathFailure : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct LoadStepInfo {
  unsigned int step = 0;     ///< 0 = initial state (load factor 0), then 1, 2, ...
  double load_factor = 0;    ///< t in [0, 1]
  NewtonResult newton;       ///< of the accepted attempt
  unsigned int cutbacks = 0; ///< rejected attempts before this step was accepted
  LoadPathState state;       ///< the path after this step
};

using StepCallback = std::function<void(const LoadStepInfo&)>;

/// @param solve_initial_state  solve t = 0 first (e.g. the confining pressure alone) and
///                             report it as step 0.
/// @param resume               continue a path from this state (the problem holds its
///                             converged solution and history); the initial state is then
///                             not solved again.
/// @throws LoadPathFailure     if a step still fails after the allowed cutbacks.
void run_load_path(CosseratProblem& problem, const LoadSteppingParameters& params,
                   bool solve_initial_state, const StepCallback& on_converged_step,
                   const LoadPathState* resume = nullptr);

} // namespace cosmic::macro
