#pragma once
// The boundary constraints D, P and T of an REV (rev_material_point.h, docs/method.md section
// 5.3) as linear dof constraints for the static solver: sum a q = b with
// b = offsets + rates (gamma11, gamma12, gamma21, gamma22, kappa1, kappa2).
#include <Eigen/Core>
#include <cosmic/coupling/rev_material_point.h>
#include <cosmic/micro/dof_constraints.h>
#include <utility>
#include <vector>

namespace cosmic::coupling::detail {

struct RevConstraintSet {
  micro::DofConstraints constraints;      ///< closed
  Eigen::VectorXd offsets;                ///< b at zero drive
  Eigen::MatrixXd rates;                  ///< db / d(gamma, kappa), equations x 6
  std::vector<std::pair<int, int>> pairs; ///< P: the paired grains
};

/// `boundary` the grain ids (3 dofs each: x, y, theta) of the boundary particles, `X` their
/// reference centres relative to `origin`, `dofs` the dofs of the whole REV. Under P and T the
/// particles flagged `held` are held as in D.
RevConstraintSet rev_boundary_constraints(RevBoundary kind, int dofs,
                                          const std::vector<int>& boundary,
                                          const std::vector<Vec2>& X, const std::vector<char>& held,
                                          const Vec2& origin);

} // namespace cosmic::coupling::detail
