// RevMaterialPoint::evaluate: the chain of solvers that finds the trial state of an increment
// (docs/method.md section 6.4): Newton from the predictor, from the increment's relaxed state,
// in substeps, the relaxation (continuation or descent), the damped dynamics (D), and the
// bounded flow of an REV that has no static state (P and T).
#include "rev_evaluate.h"

#include <algorithm>
#include <cmath>
#include <cosmic/coupling/rev_material_point.h>
#include <limits>
#include <optional>

namespace cosmic::coupling {

using detail::stability_round_off;

template <typename Solve>
void RevMaterialPoint::forward_differences(const CosseratKinematics& k, const Solve& solve) {
  const Eigen::Matrix<double, 6, 1> base = components(response_.average);
  for (int c = 0; c < 6; ++c) {
    CosseratKinematics perturbed = k;
    const double h = c < 4 ? params_.strain_step : params_.strain_step / mean_diameter_;
    if (c < 4)
      perturbed.strain(c / 2, c % 2) += h;
    else
      perturbed.curvature(c - 4) += h;
    micro::Sample s = trial_;
    solve(perturbed, s);
    response_.tangent.col(c) = (components(average(s)) - base) / h;
  }
}

const RevMaterialResponse& RevMaterialPoint::evaluate(const CosseratKinematics& k, bool tangent) {
  // A blow-up leaves no trial state behind: commit() then refuses, the committed state is intact.
  has_trial_ = false;
  trial_ = committed_;
  response_ = RevMaterialResponse{};
  bool at_newton_equilibrium = false;
  std::optional<micro::StaticEquilibrium> solver;
  if (params_.solver == RevSolver::newton)
    solver.emplace(contacts_, constraints_, mean_diameter_, params_.newton);
  // The descent's stopping test (both descents below): 1e-3 of the quasi-static tolerance
  // against the larger of the mean and the consolidated contact force, or Newton's tolerance.
  const double quasi = params_.quasi_static_tolerance;
  const double descent_tolerance = quasi > 0 ? 1e-3 * quasi : params_.newton.tolerance;
  const double descent_reference = quasi > 0 ? reference_force_ : 0.0;
  // The last static solve's report, as the response gives it.
  const auto record = [&](const micro::StaticSolverReport& rep) {
    response_.newton_residual = rep.residual_ratio;
    response_.zero_modes = rep.zero_modes;
    response_.newton_converged = rep.converged;
    response_.min_pivot_ratio = rep.min_pivot_ratio;
  };
  // Newton from q; on success the trial state takes its solution and `path`.
  const auto try_newton = [&](Eigen::VectorXd& q, RevSolvePath path) {
    micro::StaticSolverReport rep;
    at_newton_equilibrium = newton(q, k, *solver, rep);
    response_.newton_iterations += rep.iterations;
    record(rep);
    if (at_newton_equilibrium) {
      apply(trial_, q);
      response_.path = path;
      response_.converged = true;
    }
  };
  // The relaxation from q, then Newton without the move limit; a relaxed state within the
  // quasi-static tolerance is kept if Newton cannot polish it.
  const auto try_relaxed = [&](Eigen::VectorXd& q) {
    const Eigen::VectorXd b = constraint_values(k);
    // The symmetric part's pivots are a sufficient test (the contact law is not conservative):
    // a state the descent rests at is stable if the stiffness' eigenvalues are.
    const auto spectrally_stable = [&] {
      return params_.relaxation == RevRelaxation::descent &&
             solver->spectral_stability() >= -stability_round_off;
    };
    // A linearized relaxed state that may be taken as quasi-static: within the tolerance,
    // factorized (a pivot ratio of exactly 0 is a singular stiffness: no tangent), and stable
    // to round-off (a saddle's tangent has negative stiffness, and the macro Newton's next
    // correction through it asks strains of order 1 of the point and its neighbours). Against
    // the larger of the current and the consolidated mean contact force: an REV that loosens
    // (its contact forces fall) is held to the forces it carried.
    const auto acceptable = [&](const micro::StaticSolverReport& at) {
      return solver->within(at.residual_ratio, quasi, reference_force_) &&
             at.min_pivot_ratio != 0.0 &&
             (at.min_pivot_ratio >= -stability_round_off || spectrally_stable());
    };
    // The descent stopped creeping at a state Newton has just failed to polish (below).
    bool stalled = false;
    if (params_.relaxation == RevRelaxation::descent) {
      // In chunks, each followed by an attempt of Newton from where the descent is: near a
      // stable state Newton converges in a few iterations where the descent creeps along a
      // soft valley; a saddle it may converge to is refused (unstable) and the descent goes on.
      // A descent that comes to rest on a saddle (forces within the tolerance, the stiffness
      // unstable) is moved off it along its unstable mode and goes on, up to twice.
      for (int escape = 0;; ++escape) {
        bool stable = false;
        double last_residual = std::numeric_limits<double>::infinity();
        for (int left = params_.max_descent_iterations; left > 0;) {
          const int chunk = std::min(left, params_.descent_newton_interval);
          const int taken = solver->descend(q, b, chunk, descent_tolerance, descent_reference);
          response_.newton_iterations += taken;
          left -= taken;
          if (taken < chunk || left == 0)
            break;
          Eigen::VectorXd polished = q;
          const micro::StaticSolverReport attempt = solver->solve(polished, b);
          response_.newton_iterations += attempt.iterations;
          if (attempt.converged && attempt.stable) {
            q = polished;
            stable = true;
            break;
          }
          // Creeping along a soft valley at a state already acceptable as quasi-static: the
          // rest of the budget would only lower a residual that is within the tolerance.
          if (quasi > 0 && params_.descent_stall_ratio > 0) {
            Eigen::VectorXd at = q;
            const micro::StaticSolverReport rest = solver->linearize(at, b);
            if (rest.residual_ratio > params_.descent_stall_ratio * last_residual &&
                acceptable(rest)) {
              stalled = true;
              break;
            }
            last_residual = rest.residual_ratio;
          }
        }
        if (stable || stalled || escape == params_.max_saddle_escapes)
          break;
        Eigen::VectorXd at = q;
        const micro::StaticSolverReport rest = solver->linearize(at, b);
        const bool at_rest = rest.residual_ratio <= std::max(quasi, params_.newton.tolerance);
        if (!at_rest || rest.min_pivot_ratio >= -stability_round_off ||
            solver->spectral_stability() >= -stability_round_off ||
            !solver->leave_saddle(q, b, 1e-3 * mean_diameter_))
          break;
        ++response_.saddle_escapes;
      }
    } else {
      response_.newton_iterations += solver->relax(q, b, params_.max_relaxation_iterations);
    }
    const Eigen::VectorXd relaxed = q;
    // A stalled descent's state is one Newton was tried from and failed at: not again.
    micro::StaticSolverReport rep;
    if (!stalled)
      rep = solver->solve(q, b);
    if (rep.converged && !rep.stable && spectrally_stable())
      rep.stable = true;
    bool quasi_static = false;
    if (!(rep.converged && rep.stable) && quasi > 0) {
      q = relaxed;
      const int iterations = rep.iterations;
      rep = solver->linearize(q, b);
      rep.iterations = iterations;
      quasi_static = acceptable(rep);
    }
    response_.newton_iterations += rep.iterations;
    record(rep);
    if ((rep.converged && rep.stable) || quasi_static) {
      at_newton_equilibrium = true;
      response_.quasi_static = quasi_static;
      apply(trial_, q);
      response_.path = RevSolvePath::relaxed;
      response_.converged = true;
    }
  };
  // The bounded flow is on (item 4 of docs/method.md 6.4), and the committed state flows.
  const bool flow = params_.boundary != RevBoundary::affine &&
                    params_.relaxation == RevRelaxation::descent && params_.flow_iterations > 0;
  const bool flows_on = flow && committed_flowing_;
  // steady_flow: an REV whose committed state flows, or that flowed or was accepted
  // quasi-static at an earlier trial of the increment (the latch), answers by the flow alone, a
  // continuous function of k.
  const bool steady = flow && params_.steady_flow && (committed_flowing_ || flow_latched_);
  // The flow: `budget` descent evaluations from the predictor of kk.
  int flow_budget = 0;
  const auto flow_from_predictor = [&](const CosseratKinematics& kk, int budget) {
    Eigen::VectorXd q = contacts_.configuration(committed_);
    predict(q, committed_kinematics_, kk);
    if (budget > 0)
      response_.newton_iterations +=
          solver->descend(q, constraint_values(kk), budget, descent_tolerance, descent_reference);
    return q;
  };
  try {
    if (params_.solver == RevSolver::newton && committed_equilibrium_ &&
        k.strain == committed_kinematics_.strain &&
        k.curvature == committed_kinematics_.curvature) {
      // The committed kinematics (the first iteration of every macro step asks them): the
      // committed equilibrium answers them, as a second search could end at another state of
      // a rearranging REV and fail where the last step succeeded.
      Eigen::VectorXd q = contacts_.configuration(committed_);
      const micro::StaticSolverReport rep = solver->linearize(q, constraint_values(k));
      record(rep);
      response_.quasi_static = committed_quasi_static_;
      response_.path = RevSolvePath::committed;
      response_.converged = true;
      at_newton_equilibrium = true;
    } else if (params_.solver == RevSolver::newton && steady) {
      // The flow below, from the predictor, and nothing else.
    } else if (params_.solver == RevSolver::newton && flows_on) {
      // The committed state flows: the static chain has just found no state near it, so
      // Newton from the predictor only, then the flow below.
      Eigen::VectorXd q = contacts_.configuration(committed_);
      predict(q, committed_kinematics_, k);
      try_newton(q, RevSolvePath::newton);
      response_.fallback = !at_newton_equilibrium;
    } else if (params_.solver == RevSolver::newton) {
      // The last trial equilibrium of the increment moved to k (warm_start): a later macro
      // iterate differs from the one it answered by a small correction.
      Eigen::VectorXd q;
      if (warm_valid_) { // set only with warm_start
        q = warm_q_;
        predict(q, warm_kinematics_, k);
        try_newton(q, RevSolvePath::newton);
        response_.warm_started = at_newton_equilibrium;
      }
      // Predictor: the committed state moved by the affine motion of the increment.
      if (!at_newton_equilibrium) {
        q = contacts_.configuration(committed_);
        predict(q, committed_kinematics_, k);
        try_newton(q, RevSolvePath::newton);
      }
      // A relaxed state of this increment (an earlier iteration of the macro Newton) moved to
      // k: the REV has rearranged already, Newton follows it from there.
      if (!at_newton_equilibrium && relaxed_valid_) {
        q = relaxed_q_;
        predict(q, relaxed_kinematics_, k);
        try_newton(q, RevSolvePath::relaxed);
        response_.reused_relaxed = at_newton_equilibrium;
      }
      // P and T have no dynamics to fall back on: the increment in 2, 4, ... substeps.
      for (int n = 2; !at_newton_equilibrium && params_.boundary != RevBoundary::affine &&
                      n <= params_.max_substeps;
           n *= 2) {
        q = contacts_.configuration(committed_);
        CosseratKinematics at = committed_kinematics_;
        for (int i = 1; i <= n; ++i) {
          CosseratKinematics next;
          next.strain = committed_kinematics_.strain +
                        (k.strain - committed_kinematics_.strain) * (double(i) / n);
          next.curvature = committed_kinematics_.curvature +
                           (k.curvature - committed_kinematics_.curvature) * (double(i) / n);
          predict(q, at, next);
          at = next;
          if (i < n) {
            micro::StaticSolverReport rep;
            const bool ok = newton(q, next, *solver, rep);
            response_.newton_iterations += rep.iterations;
            if (!ok)
              break;
          } else {
            try_newton(q, RevSolvePath::newton);
          }
        }
        response_.substeps = n;
      }
      response_.fallback = response_.reused_relaxed || !at_newton_equilibrium;
      // steady_flow: an REV that Newton cannot take flows at once (below), without the
      // relaxation, whose end (where its descent stops, which state it accepts) jumps from
      // one iterate to the next.
      if (!at_newton_equilibrium && !(flow && params_.steady_flow) &&
          (params_.boundary != RevBoundary::affine || params_.relaxed_fallback)) {
        // Pseudo-transient continuation from the predictor: it follows the REV to a stable
        // state as the damped dynamics would, without the move limit, at a fraction of their
        // cost. P and T have nothing else; D keeps the dynamics as the last resort.
        if (params_.boundary != RevBoundary::affine)
          response_.path = RevSolvePath::relaxed;
        // An REV that relaxed in an earlier iteration of this increment has rearranged
        // already: with descend_from_relaxed its descent starts from that state moved to k,
        // and from the predictor only if that fails.
        if (relaxed_valid_ && params_.descend_from_relaxed) {
          q = relaxed_q_;
          predict(q, relaxed_kinematics_, k);
          try_relaxed(q);
        }
        if (!at_newton_equilibrium) {
          q = contacts_.configuration(committed_);
          predict(q, committed_kinematics_, k);
          try_relaxed(q);
        }
      }
    }
    if (!at_newton_equilibrium && flow) {
      // No acceptable static state: the REV flows. Its state after a number of descent
      // evaluations from the predictor answers (fixed, or with flow_strain in proportion to
      // the increment: a deterministic function of k, as the macro Newton needs), with the
      // tangent of the last accepted equilibrium (docs/method.md 6.4).
      // An equilibrium committed without its tangent (none was asked, or a version 2 load).
      if (tangent && !committed_tangent_.allFinite() && committed_equilibrium_) {
        Eigen::VectorXd qc = contacts_.configuration(committed_);
        solver->linearize(qc, constraint_values(committed_kinematics_));
        committed_tangent_ = condensed_tangent(*solver, committed_);
      }
      const Eigen::VectorXd b = constraint_values(k);
      flow_budget = params_.flow_iterations;
      if (params_.flow_strain > 0)
        flow_budget = static_cast<int>(
            std::lround(flow_budget * std::min(1.0, strain_increment(k) / params_.flow_strain)));
      const int budget = flow_budget;
      Eigen::VectorXd q = flow_from_predictor(k, budget);
      // An REV that flowed before: Newton from where the flow ends, as the full chain's
      // descents are polished; a stable equilibrium there ends the flow.
      if (flows_on && budget > 0 && !steady) {
        Eigen::VectorXd polished = q;
        micro::StaticSolverReport rep;
        at_newton_equilibrium = newton(polished, k, *solver, rep);
        response_.newton_iterations += rep.iterations;
        if (at_newton_equilibrium) {
          record(rep);
          apply(trial_, polished);
          response_.path = RevSolvePath::relaxed;
          response_.converged = true;
        }
      }
      if (!at_newton_equilibrium) {
        Eigen::VectorXd at = q;
        const micro::StaticSolverReport rep = solver->linearize(at, b);
        record(rep);
        response_.quasi_static = false;
        response_.flowing = true;
        response_.path = RevSolvePath::flowing;
        apply(trial_, q);
      }
    }
    if (!at_newton_equilibrium && params_.boundary == RevBoundary::affine) {
      response_.steps = drive(trial_, committed_kinematics_, k, response_.unbalanced_force_ratio,
                              response_.converged);
      response_.path = RevSolvePath::dynamic;
      if (params_.solver == RevSolver::newton) {
        // Polish the end state of the dynamics with Newton; keep it if that works.
        Eigen::VectorXd q = contacts_.configuration(trial_);
        try_newton(q, RevSolvePath::dynamic_polished);
        if (!at_newton_equilibrium && params_.relaxed_fallback) { // e.g. a grain moved too far
          q = contacts_.configuration(trial_);
          try_relaxed(q);
        }
      }
    }
  } catch (...) {
    trial_ = committed_;
    throw;
  }
  if (at_newton_equilibrium || response_.flowing)
    response_.unbalanced_force_ratio = trial_.diagnostics().unbalanced_force_ratio;
  if (at_newton_equilibrium && response_.path == RevSolvePath::relaxed && params_.reuse_relaxed &&
      params_.relaxation == RevRelaxation::descent) {
    relaxed_q_ = contacts_.configuration(trial_);
    relaxed_kinematics_ = k;
    relaxed_valid_ = true;
  }
  // Warm starts come from Newton equilibria only (not quasi-static or flowing states, and not
  // the committed state, from which the chain starts anyway).
  warm_valid_ = params_.warm_start && at_newton_equilibrium && !response_.quasi_static &&
                response_.path != RevSolvePath::committed;
  if (warm_valid_) {
    warm_q_ = contacts_.configuration(trial_);
    warm_kinematics_ = k;
  }
  // steady_flow: a trial that is not a Newton equilibrium (a flow, or a descent's state accepted
  // as quasi-static, whose end depends on where the descent stops) latches the flow.
  if (params_.steady_flow &&
      (response_.flowing || (response_.quasi_static && response_.path != RevSolvePath::committed)))
    flow_latched_ = true;
  trial_kinematics_ = k;
  has_trial_ = true;
  trial_equilibrium_ = at_newton_equilibrium;
  trial_quasi_static_ = response_.quasi_static;
  trial_flowing_ = response_.flowing;
  response_.average = average(trial_);
  trial_tangent_.setConstant(std::numeric_limits<double>::quiet_NaN());
  if (tangent && at_newton_equilibrium) {
    response_.tangent = condensed_tangent(*solver, trial_);
    response_.condensed_tangent = true;
    trial_tangent_ = response_.tangent;
  } else if (response_.flowing) {
    trial_tangent_ = committed_tangent_;
    if (tangent && params_.steady_flow) {
      // The flow is a continuous function of k: its own tangent, by forward differences of
      // flows of the same budget (the softening of a flowing REV, which the last
      // equilibrium's tangent does not have).
      forward_differences(k, [&](const CosseratKinematics& perturbed, micro::Sample& s) {
        apply(s, flow_from_predictor(perturbed, flow_budget));
      });
    } else if (tangent) {
      response_.tangent = committed_tangent_;
    }
  } else if (tangent && params_.boundary == RevBoundary::affine) {
    forward_differences(k, [&](const CosseratKinematics& perturbed, micro::Sample& s) {
      double unbalanced;
      bool converged;
      response_.steps += drive(s, k, perturbed, unbalanced, converged);
    });
  }
  return response_;
}

void RevMaterialPoint::settle_flow() {
  micro::StaticEquilibrium solver(contacts_, constraints_, mean_diameter_, params_.newton);
  Eigen::VectorXd q = contacts_.configuration(trial_);
  const micro::StaticSolverReport rep = solver.linearize(q, constraint_values(trial_kinematics_));
  // As a relaxed state is accepted as quasi-static (evaluate): within the tolerance,
  // factorized, and stable to round-off.
  const bool stable = rep.min_pivot_ratio >= -stability_round_off ||
                      solver.spectral_stability() >= -stability_round_off;
  if (!solver.within(rep.residual_ratio, params_.quasi_static_tolerance, reference_force_) ||
      rep.min_pivot_ratio == 0.0 || !stable)
    return;
  trial_flowing_ = false;
  trial_equilibrium_ = true;
  trial_quasi_static_ = true;
  trial_tangent_ = condensed_tangent(solver, trial_);
}

} // namespace cosmic::coupling
