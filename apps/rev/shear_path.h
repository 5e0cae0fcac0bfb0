#pragma once
/// @file shear_path.h
/// One path of rev_shear_study: an REV or a periodic cell sheared at constant normal stress,
/// one entry per increment held.

#include <string>
#include <utility>
#include <vector>

namespace cosmic::apps {

/// Per increment the shear gamma = gamma12 + gamma21, the normal strains, the area change, tau /
/// p, the normal stresses held and the ellipticity indicator of the tangent (NaN without one).
struct ShearPath {
  std::vector<double> gamma, tau_ratio, ellipticity;
  /// J - 1 = det(I + gamma) - 1: the area change at finite strain. The trace gamma11 + gamma22
  /// (eps_v) exceeds it by gamma12 gamma21 - gamma11 gamma22 (g^2 / 4 - gamma11 gamma22 under a
  /// symmetric shear g).
  std::vector<double> area_change;
  std::vector<std::pair<double, double>> normal_ratio; ///< <T>11 / p, <T>22 / p as held
  std::vector<bool> flowing; ///< the answer was a flow (--flow, --dynamic), not an equilibrium
  std::vector<std::pair<double, double>> normal_strain; ///< gamma11, gamma22 as adjusted
  std::vector<bool> loose; ///< held within 5 tolerances only (the REV jumps between states)
  bool failed = false;
  std::string failure;
  std::string note; ///< what the drive adds (a periodic cell: where its shear went)
  double seconds = 0;
  long evaluations = 0; ///< REV evaluations, or DEM steps of a flow

  double eps_v(std::size_t i) const { return normal_strain[i].first + normal_strain[i].second; }
};

} // namespace cosmic::apps
