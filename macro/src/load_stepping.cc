#include "cosmic/macro/load_stepping.h"

#include <algorithm>
#include <cmath>
#include <deal.II/base/timer.h>
#include <iomanip>
#include <sstream>
#include <stdexcept>

namespace cosmic::macro {

void run_load_path(CosseratProblem& problem, const LoadSteppingParameters& params,
                   bool solve_initial_state, const StepCallback& on_converged_step,
                   const LoadPathState* resume) {
  auto& out = problem.pcout();
  dealii::Timer clock(problem.communicator(), true);
  const double nominal = 1.0 / params.n_steps;
  double t = resume ? resume->load_factor : 0;
  double dt = resume && resume->increment > 0 ? resume->increment : nominal;
  unsigned int step = resume ? resume->step : 0;
  const double t_start = t;

  auto attempt = [&](double t_try, unsigned int& cutbacks) {
    while (true) {
      NewtonResult r = problem.solve_step(t_try);
      if (r.converged)
        return r;
      problem.reject_step();
      // Abandoned after Max cutbacks halvings of this step, or once the increment would fall
      // below the nominal one over 2^(Max cutbacks) (repeated cutbacks over several steps:
      // no equilibrium path within reach, e.g. at a bifurcation).
      if (cutbacks == params.max_cutbacks || t_try - t <= 0 ||
          0.5 * dt < nominal * std::ldexp(1.0, -static_cast<int>(params.max_cutbacks))) {
        std::ostringstream s;
        s << "load step " << step << " (load factor " << t_try << ") failed after " << cutbacks
          << " cutbacks (increment " << t_try - t << ", nominal " << nominal << "): " << r.failure;
        throw LoadPathFailure(s.str());
      }
      ++cutbacks;
      dt *= 0.5;
      out << "  step " << step << " rejected (" << r.failure << "); cutting back to load factor "
          << t + dt << '\n';
      t_try = t + dt;
    }
  };

  unsigned int small_steps = resume ? resume->small_steps : 0;
  auto report = [&](double t_new, const NewtonResult& r, unsigned int cutbacks, double next) {
    problem.accept_step();
    const double used = clock.wall_time();
    const double left = t_new > t_start ? used * (1.0 - t_new) / (t_new - t_start) : 0.0;
    out << "Step " << std::setw(4) << step << "  t = " << std::setw(8) << t_new << "  Newton its "
        << r.iterations << " (linear " << r.linear_iterations << ")"
        << "  cutbacks " << cutbacks << "  |R| " << std::scientific << std::setprecision(2)
        << r.final_residual << (r.stalled ? " (stalled)" : "") << std::defaultfloat
        << std::setprecision(4) << "  time " << used << " s, left ~" << left << " s\n";
    on_converged_step(
        LoadStepInfo{step, t_new, r, cutbacks, LoadPathState{step, t_new, next, small_steps}});
  };

  if (solve_initial_state && !resume) {
    unsigned int cutbacks = 0;
    // At t = 0 there is nothing to cut back: a failure is reported at once.
    const NewtonResult r = problem.solve_step(0.0);
    if (!r.converged)
      throw LoadPathFailure("initial state (load factor 0) failed: " + r.failure);
    report(0.0, r, cutbacks, dt);
  }
  while (t < 1.0 - 1e-12) {
    ++step;
    unsigned int cutbacks = 0;
    dt = std::min(dt, 1.0 - t);
    const NewtonResult r = attempt(t + dt, cutbacks);
    const double taken = dt;
    t += dt;
    if (1.0 - t < 1e-12)
      t = 1.0;
    dt = std::min(2 * dt, nominal);
    small_steps = taken < params.small_increment * nominal && t < 1.0 ? small_steps + 1 : 0;
    report(t, r, cutbacks, dt);
    if (params.max_small_steps > 0 && small_steps >= params.max_small_steps) {
      std::ostringstream s;
      s << "the load path stagnates: steps " << step - small_steps + 1 << "-" << step
        << " (to load factor " << t << ") were each below " << params.small_increment
        << " of the nominal increment " << nominal
        << " ('Load stepping/Max small steps' = " << params.max_small_steps << ")";
      throw LoadPathFailure(s.str());
    }
  }
}

} // namespace cosmic::macro
