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
///
/// Periodic cell (the constructor from a PeriodicCell): four more dofs at the end of q, the
/// cell's deformation gradient F, q(3n + 2a + b) = F_ab, and the periods h = F h0. Grain j's
/// image x_j + F s, s = h0 n (n integer), meets grain i as j would there; the contact records
/// s (`image`, zero within the cell). The resultant's last four entries are the generalized
/// force on F, r_F = sum_c f_c s_c^T (f on j), and the Jacobian holds its derivatives and those
/// of the grains' resultants with respect to F (through the images' positions). At an
/// equilibrium of the grains the Love–Weber stress is T = -r_F F^T / |det h| (docs/method.md
/// section 2.7). F must be held by the solver's constraints (static_equilibrium.h): a
/// strain-driven cell.

#include <Eigen/Core>
#include <cosmic/micro/sample.h>
#include <vector>

namespace cosmic::micro {

/// One contact of a configuration and the derivative of the resultants of its two grains.
struct StaticContact {
  int i, j;                          ///< grains, i < j; f acts on j, -f on i
  Vec2 point, normal, force;         ///< x_c, n (from i to j), f on j [N/m]
  double area;                       ///< A [m^2]
  Vec2 image{0, 0};                  ///< periodic: j's image is x_j + F image (image = h0 n)
  Eigen::Matrix<double, 6, 6> block; ///< d(r_i, r_j) / d(q_i, q_j), rows and columns x, y, theta
};

struct StaticContactState {
  Eigen::VectorXd resultant;           ///< r(q), 3 per grain
  std::vector<StaticContact> contacts; ///< those with positive overlap area
  double mean_contact_force = 0;       ///< mean |f| over the contacts [N/m]
  double max_overlap_ratio = 0;        ///< largest A / smaller grain area
  std::vector<int> contact_count;      ///< per grain
};

class PeriodicCell;

class StaticContacts {
public:
  StaticContacts() = default; ///< no grains
  /// Takes the shapes, radii and contact law of `s`. Throws std::invalid_argument if the
  /// sample has walls or the tangential law enabled (neither is a function of q alone).
  explicit StaticContacts(const Sample& s);
  /// The grains of a periodic cell, with F as four more dofs (see the file comment). Throws
  /// std::invalid_argument if its contact law has a tangential part.
  explicit StaticContacts(const PeriodicCell& cell);

  int grains() const { return static_cast<int>(radius_.size()); }
  bool periodic() const { return periodic_; }
  /// 3 per grain, and F's four for a periodic cell.
  int dofs() const { return 3 * grains() + (periodic_ ? 4 : 0); }
  /// The configuration of a sample with the same grains.
  Eigen::VectorXd configuration(const Sample& s) const;
  /// The configuration of a cell with the same grains: its centres (in the cell), rotations
  /// and F.
  Eigen::VectorXd configuration(const PeriodicCell& cell) const;
  /// r(q) and the contacts; with `jacobian`, also their blocks.
  void evaluate(const Eigen::VectorXd& q, bool jacobian, StaticContactState& out) const;

  /// Calls add(row, column, value) for every entry of d r / d q that contact `c` contributes
  /// (its block, and for a periodic image the terms through F).
  template <class Add>
  void scatter(const StaticContact& c, Add&& add) const {
    const int base[2] = {3 * c.i, 3 * c.j};
    const auto dof = [&](int a) { return base[a / 3] + a % 3; };
    for (int a = 0; a < 6; ++a)
      for (int b = 0; b < 6; ++b)
        add(dof(a), dof(b), c.block(a, b));
    if (!periodic_ || (c.image.x() == 0 && c.image.y() == 0))
      return;
    const int f0 = 3 * grains(); // F_ab at f0 + 2 a + b; d x_j(image) / d F_ab = e_a image_b
    for (int a = 0; a < 6; ++a)
      for (int e = 0; e < 2; ++e)
        for (int g = 0; g < 2; ++g)
          add(dof(a), f0 + 2 * e + g, c.block(a, 3 + e) * c.image(g));
    // r_F(e, g) = sum f_e image_g, and d f = the j rows' translational part.
    for (int e = 0; e < 2; ++e)
      for (int g = 0; g < 2; ++g) {
        for (int b = 0; b < 6; ++b)
          add(f0 + 2 * e + g, dof(b), c.image(g) * c.block(3 + e, b));
        for (int a = 0; a < 2; ++a)
          for (int d = 0; d < 2; ++d)
            add(f0 + 2 * e + g, f0 + 2 * a + d, c.image(g) * c.block(3 + e, 3 + a) * c.image(d));
      }
  }

private:
  /// Appends a grain: its body-frame vertices, equal-area and bounding radii, area.
  void add_grain(PolygonView body, double radius, double bounding, double area);
  void evaluate_pair(const Eigen::VectorXd& q, int i, int j, const Vec2& image,
                     const Eigen::Matrix2d& F, bool jacobian, StaticContactState& out,
                     double& sum_force) const;
  std::vector<Vec2> body_;        ///< body-frame vertices (Sample::body_polygon), flat
  std::vector<Vec2> body_normal_; ///< their outward unit edge normals, as Sample's
  std::vector<int> offset_{0};    ///< grain g: body_[offset_[g] .. offset_[g+1])
  std::vector<double> radius_;    ///< equal-area radius
  std::vector<double> bounding_;  ///< bounding radius about the centre
  std::vector<double> area_;      ///< grain area
  NormalContactParameters law_;
  bool periodic_ = false;
  Eigen::Matrix2d h0_ = Eigen::Matrix2d::Identity(); ///< periodic: the reference periods
  mutable std::vector<Vec2> image_world_;            ///< work: an image's vertices
  mutable std::vector<Vec2> world_;                  ///< work: world vertices at q
  mutable std::vector<Vec2> world_normal_;           ///< work: world edge normals at q
  mutable std::vector<int> order_; ///< work: grains sorted by their leftmost extent
};

} // namespace cosmic::micro
