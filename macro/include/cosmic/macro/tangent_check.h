#pragma once
/**
 * @file
 * Finite-difference check of a constitutive model's tangent, usable with any model.
 *
 * For each sample point, every component of (gamma, kappa) is perturbed by +-h (central
 * differences) and the change in (T, m) is compared with the analytic tangent blocks. The
 * model's history is reverted after every probe, so the check leaves a stateful model as
 * it found it (the check itself relies on revert() being correct).
 */
#include "cosmic/macro/constitutive_model.h"

#include <string>

namespace cosmic::macro {

struct TangentCheckResult {
  /// max |analytic - FD| over all points and entries, divided by max(|analytic|, scale).
  double max_relative_error = 0.0;
  /// Where the worst entry was found, e.g. "point 3: dT/dgamma[0][1][1][0]".
  std::string worst_entry;
  bool passed = false;
};

/**
 * @param model      the model; initialize() must have been called with in.size() points.
 * @param in         the states (gamma, kappa) at which the tangent is checked.
 * @param step       FD step, relative to max(1, |gamma|, |kappa|) of each point.
 * @param tolerance  pass if max_relative_error <= tolerance.
 */
TangentCheckResult check_tangent(ConstitutiveModel& model, const ConstitutiveInputs& in,
                                 double step = 1e-6, double tolerance = 1e-6);

} // namespace cosmic::macro
