#include "cosmic/macro/tangent_check.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace cosmic::macro {

namespace {
/// The 6 kinematic components in a flat list: gamma_00, gamma_01, gamma_10, gamma_11,
/// kappa_0, kappa_1; and the 6 response components T_00 .. T_11, m_0, m_1.
double& kin(ConstitutiveInputs& in, std::size_t q, unsigned int a) {
  return a < 4 ? in.strain[q][a / 2][a % 2] : in.curvature[q][a - 4];
}
double response(const ConstitutiveOutputs& out, std::size_t q, unsigned int r) {
  return r < 4 ? out.stress[q][r / 2][r % 2] : out.couple_stress[q][r - 4];
}
double tangent(const ConstitutiveOutputs& out, std::size_t q, unsigned int r, unsigned int a) {
  if (r < 4 && a < 4)
    return out.dstress_dstrain[q][r / 2][r % 2][a / 2][a % 2];
  if (r < 4)
    return out.dstress_dcurvature[q][r / 2][r % 2][a - 4];
  if (a < 4)
    return out.dcouple_dstrain[q][r - 4][a / 2][a % 2];
  return out.dcouple_dcurvature[q][r - 4][a - 4];
}
std::string entry_name(unsigned int r, unsigned int a) {
  std::ostringstream s;
  if (r < 4 && a < 4)
    s << "dT/dgamma[" << r / 2 << "][" << r % 2 << "][" << a / 2 << "][" << a % 2 << "]";
  else if (r < 4)
    s << "dT/dkappa[" << r / 2 << "][" << r % 2 << "][" << a - 4 << "]";
  else if (a < 4)
    s << "dm/dgamma[" << r - 4 << "][" << a / 2 << "][" << a % 2 << "]";
  else
    s << "dm/dkappa[" << r - 4 << "][" << a - 4 << "]";
  return s.str();
}
} // namespace

TangentCheckResult check_tangent(ConstitutiveModel& model, const ConstitutiveInputs& in,
                                 double step, double tolerance) {
  const std::size_t n = in.size();
  ConstitutiveOutputs analytic, plus, minus;
  analytic.resize(n);
  plus.resize(n);
  minus.resize(n);
  model.evaluate(in, analytic);
  model.revert();

  // Scale of each response/tangent block so that relative errors are meaningful even for
  // entries that are zero analytically.
  double scale = 0.0;
  for (std::size_t q = 0; q < n; ++q)
    for (unsigned int r = 0; r < 6; ++r)
      for (unsigned int a = 0; a < 6; ++a)
        scale = std::max(scale, std::abs(tangent(analytic, q, r, a)));
  scale = std::max(scale, 1e-300);

  TangentCheckResult result;
  ConstitutiveInputs probe = in;
  for (unsigned int a = 0; a < 6; ++a) {
    // All points are perturbed in the same component at once: one batched call per probe,
    // as the solver would do, which is what an expensive model is designed for.
    std::vector<double> h(n);
    for (std::size_t q = 0; q < n; ++q) {
      double size = 1.0;
      for (unsigned int b = 0; b < 6; ++b)
        size = std::max(size, std::abs(kin(probe, q, b)));
      h[q] = step * size;
      kin(probe, q, a) += h[q];
    }
    model.evaluate(probe, plus);
    model.revert();
    for (std::size_t q = 0; q < n; ++q)
      kin(probe, q, a) -= 2 * h[q];
    model.evaluate(probe, minus);
    model.revert();
    for (std::size_t q = 0; q < n; ++q) {
      kin(probe, q, a) += h[q];
      for (unsigned int r = 0; r < 6; ++r) {
        const double fd = (response(plus, q, r) - response(minus, q, r)) / (2 * h[q]);
        const double err = std::abs(fd - tangent(analytic, q, r, a)) / scale;
        if (err > result.max_relative_error || result.worst_entry.empty()) {
          result.max_relative_error = std::max(err, result.max_relative_error);
          std::ostringstream s;
          s << "point " << q << ": " << entry_name(r, a) << " analytic "
            << tangent(analytic, q, r, a) << " vs FD " << fd;
          if (err >= result.max_relative_error)
            result.worst_entry = s.str();
        }
      }
    }
  }
  result.passed = result.max_relative_error <= tolerance;
  return result;
}

} // namespace cosmic::macro
