#pragma once
/// @file static_contacts.h
/// The contact resultants of a grain assembly at rest as a function of its configuration, and
/// their exact Jacobian: the residual and stiffness of a static equilibrium solver
/// (docs/method.md section 6).
///
/// Configuration q: 3 dofs per grain, q(3g) = x, q(3g+1) = y of the centre, q(3g+2) = theta
/// (the rotation of Sample, counter-clockwise). Resultant r(q): on each grain the sum of its
/// contact forces (x, y) [N/m] and of their moments about its centre [N]: what Sample's force
/// loop computes at rest. Contact law: the elastic part of the normal law of contact_law.h,
/// f = (E A / l_c) n on j at the overlap centroid x_c, -f on i. Its Jacobian holds the
/// derivatives of A, x_c and n with respect to the rigid motions of both grains
/// (overlap_derivatives.h):
///   d f_j = (E / l_c) (n dA + A dn),   d M_j = (dx_c - dx_j) x f + (x_c - x_j) x df_j,
///   d f_i = -d f_j,                    d M_i = -(dx_c - dx_i) x f - (x_c - x_i) x df_j.
/// Contacts are found anew at every configuration: all pairs whose bounding circles overlap,
/// by a sweep along x.

#include <Eigen/Core>
#include <cosmic/micro/sample.h>
#include <vector>

namespace cosmic::micro {

/// One contact of a configuration and the derivative of the resultants of its two grains.
struct StaticContact {
  int i, j;                          ///< grains, i < j; f acts on j, -f on i
  Vec2 point, normal, force;         ///< x_c, n (from i to j), f on j [N/m]
  double area;                       ///< A [m^2]
  Eigen::Matrix<double, 6, 6> block; ///< d(r_i, r_j) / d(q_i, q_j), rows and columns x, y, theta
};

struct StaticContactState {
  Eigen::VectorXd resultant;           ///< r(q), 3 per grain
  std::vector<StaticContact> contacts; ///< those with positive overlap area
  double mean_contact_force = 0;       ///< mean |f| over the contacts [N/m]
  double max_overlap_ratio = 0;        ///< largest A / smaller grain area
  std::vector<int> contact_count;      ///< per grain
};

class StaticContacts {
public:
  StaticContacts() = default; ///< no grains
  /// Takes the shapes, radii and contact law of `s`. Throws std::invalid_argument if the
  /// sample has walls or the tangential law enabled (neither is a function of q alone).
  explicit StaticContacts(const Sample& s);

  int grains() const { return static_cast<int>(radius_.size()); }
  int dofs() const { return 3 * grains(); }
  /// The configuration of a sample with the same grains.
  Eigen::VectorXd configuration(const Sample& s) const;
  /// r(q) and the contacts; with `jacobian`, also their blocks.
  void evaluate(const Eigen::VectorXd& q, bool jacobian, StaticContactState& out) const;

private:
  std::vector<Vec2> body_;        ///< body-frame vertices (Sample::body_polygon), flat
  std::vector<Vec2> body_normal_; ///< their outward unit edge normals, as Sample's
  std::vector<int> offset_{0};    ///< grain g: body_[offset_[g] .. offset_[g+1])
  std::vector<double> radius_;    ///< equal-area radius
  std::vector<double> bounding_;  ///< bounding radius about the centre
  std::vector<double> area_;      ///< grain area
  NormalContactParameters law_;
  mutable std::vector<Vec2> world_;        ///< work: world vertices at q
  mutable std::vector<Vec2> world_normal_; ///< work: world edge normals at q
  mutable std::vector<int> order_;         ///< work: grains sorted by their leftmost extent
};

} // namespace cosmic::micro
