#pragma once
/// @file periodic_cell.h
/// A periodic cell of convex polygon grains (docs/method.md section 2.7): the grains of a
/// periodic tessellation (packing.h) in a cell whose shape follows a prescribed velocity
/// gradient, each grain touching the others and their periodic images. Without a boundary of
/// grains held or paired, its grains rearrange freely: it is the RVE of critical-state DEM
/// studies and of the FE²–DEM peers.
///
/// - Cell: the columns of h = F h0 are its periods, h0 = diag(W, H) from the tessellation, F the
///   deformation gradient of the cell, F' = L F with L the velocity gradient set by the caller.
///   gamma = F - I is the cell's total (small-strain, non-symmetric) strain in the convention of
///   cosmic::coupling (gamma_ij = du_i / dX_j).
/// - Grains: centres x in the cell (wrapped into it), rotations theta, and the fluctuating
///   velocities v~ = v - L x, omega. Grain j's image shifted by h n (n integer) meets grain i
///   where their polygons overlap. The candidate pairs are a Verlet list: every pair with the
///   image nearest in the cell's fractional coordinates and its eight neighbours, kept if their
///   bounding circles come within the skin, rebuilt before a pair left out could touch. The nine
///   images hold every one that can touch while the cell's width across each period is more
///   than (2 R_max + skin) / 1.5; a build refuses a thinner cell (std::runtime_error). Under a
///   simple shear gamma12 the width across the sheared period is W / sqrt(1 + gamma12^2).
/// - Equations of motion: m dv~/dt = f and I domega/dt = M: the terms -m L v~ and -m L' x of
///   the exact (SLLOD) equations are left out, of the order of the inertial number.
/// - Contact law: the specimen's (contact_law.h), normal forces only, with its dampers; the
///   relative velocity includes the affine part L (x_j + h n - x_i).
/// - Integration: velocity Verlet on (x, theta) with the fluctuating velocities; each step the
///   centres are also carried by the affine field, x += dt L x.
/// - Stress: Love–Weber over the contacts, T = (1/|det h|) sum_c f_on_i (x_j + h n - x_i)^T
///   (T_kl: k force direction, l normal; compression negative), the kinetic part left out.
/// - Rotation hold (optional): the grains' mean rotation sum_g I_g theta_g / sum_g I_g is kept,
///   by taking out the mean angular velocity after each half step (a Lagrange multiplier whose
///   torque on grain g is I_g times a common angular acceleration). The cell is then a Cosserat
///   material point in the frame that turns with its micro-rotation: a spin of the cell turns
///   its branches against grains that cannot follow on average, and the stress carries the
///   reaction in its skew part: (T21 - T12) |det h| is the sum of the contacts' torques, which
///   the constraint's torque balances at rest (docs/method.md section 2.7).
/// Units: SI per unit thickness.

#include <Eigen/Core>
#include <Eigen/LU>
#include <cosmic/micro/contact_law.h>
#include <cosmic/micro/packing.h>
#include <cstdint>
#include <istream>
#include <ostream>
#include <vector>

namespace cosmic::micro {

struct PeriodicCellParameters {
  ContactParameters contact; ///< normal law only: a tangential law is refused
  double density = 2650;     ///< grain density [kg/m^3], > 0
  /// dt [s]; 0: time_step_fraction times 0.1 pi sqrt(m_min / E), as the specimen's.
  double time_step = 0;
  double time_step_fraction = 0.25; ///< (0, 1]
  double max_overlap_ratio = 0.2;   ///< blow-up: overlap area over the smaller grain's above this
  /// Verlet-list skin in mean grain diameters, > 0: candidate pairs are those whose bounding
  /// circles come within it; the list is rebuilt before a pair outside it could touch.
  double skin = 0.2;
};

class PeriodicCell {
public:
  /// The grains of `packing` (a periodic tessellation: packing.period > 0), at rest, F = I.
  /// Throws std::invalid_argument for a box tessellation or bad parameters.
  PeriodicCell(const Packing& packing, const PeriodicCellParameters& parameters);

  /// Whether the grains' mean rotation is held (see the file comment); off by default. Turning
  /// it on takes the mean angular velocity out at once.
  void set_rotation_hold(bool hold);
  bool rotation_hold() const { return hold_rotation_; }
  /// sum_g I_g theta_g / sum_g I_g [rad].
  double mean_rotation() const;
  /// The cell's velocity gradient from the next step on [1/s].
  void set_velocity_gradient(const Eigen::Matrix2d& L) { L_ = L; }
  /// One step. Throws BlowUp (sample.h) for a non-finite state or an overlap past the limit,
  /// std::runtime_error for a cell too thin for the pair search.
  void step();

  int size() const { return static_cast<int>(mass_.size()); }
  const PeriodicCellParameters& parameters() const { return params_; }
  double time_step() const { return dt_; }
  std::int64_t steps() const { return steps_; }
  /// gamma = F - I.
  Eigen::Matrix2d strain() const { return F_ - Eigen::Matrix2d::Identity(); }
  /// The periods h = F h0 (columns).
  Eigen::Matrix2d periods() const { return F_ * h0_; }
  double area() const { return std::abs(periods().determinant()); }
  /// Love–Weber stress of the last step (or of the initial state) [Pa].
  const Eigen::Matrix2d& stress() const { return stress_; }
  /// d T_kk / d gamma_kk of the affine motion, k = 0, 1: (1/A) sum_c k_n (n_k l_k)^2 over the
  /// contacts of the last step [Pa]; the servo's stiffness.
  Eigen::Vector2d affine_stiffness() const { return stiffness_; }
  int contacts() const { return contacts_; }
  /// Builds of the Verlet list, and wraps of a centre across the period, so far.
  std::int64_t rebuilds() const { return rebuilds_; }
  std::int64_t wraps() const { return wrapped_; }
  double kinetic_energy() const; ///< of the fluctuating velocities [J/m]
  /// sum_g m_g v~_g, the momentum of the fluctuating velocities [kg m/s per m]: every contact
  /// acts and reacts, so the steps keep it.
  Vec2 momentum() const;
  /// d T_ij / d gamma_kl of the affine motion of the last step's contacts with the grains'
  /// rotations fixed, rows (T11, T12, T21, T22) and columns (gamma11, gamma12, gamma21,
  /// gamma22), gamma an increment relative to the current state [Pa]:
  ///   (1/A) sum_c (k_n n_i n_k l_l l_j + f_i l_l delta_jk) - T_ij delta_kl,
  /// the normal stiffness, the branch's stretch and the area's change; the turn of a contact's
  /// normal is left out. The stiff (Voigt) bound of the cell's response, the tangent the
  /// FE²–DEM peers use with a periodic cell.
  Eigen::Matrix4d affine_tangent() const;
  /// Maps the cell and its centres by A (F -> A F, x -> A x) at once, the velocities and the
  /// rotations kept, and evaluates the forces there (tests of affine_tangent; A near I).
  void deform_affinely(const Eigen::Matrix2d& A);
  /// The state that evolves (F, L, the grains' motion and wraps, the Verlet list, the counters,
  /// the hold) in native binary form; load() restores it into a cell of the same packing and
  /// parameters, after which it steps as the saved one would have, bit for bit. Throws
  /// std::runtime_error for a truncated state or one of another grain count.
  void save(std::ostream& os) const;
  void load(std::istream& is);
  /// Sets every fluctuating velocity and angular velocity to zero (tests).
  void stop();
  /// Adds dv to grain g's fluctuating velocity (initial conditions, tests).
  void add_velocity(int g, const Vec2& dv) { v_[g] += dv; }
  Vec2 position(int g) const { return x_[g]; }
  /// The centre without its wraps across the period, x + h w: continuous in time.
  Vec2 unwrapped_position(int g) const { return x_[g] + periods() * wraps_[g]; }
  double rotation(int g) const { return theta_[g]; }
  double mean_diameter() const;
  double mass(int g) const { return mass_[g]; }
  double inertia(int g) const { return inertia_[g]; }
  /// Grain g's vertices about its centroid in its body frame (counter-clockwise), its
  /// equal-area radius and its bounding radius about the centroid [m].
  const std::vector<Vec2>& body(int g) const { return body_[g]; }
  double radius(int g) const { return radius_[g]; }
  double bounding_radius(int g) const { return bound_[g]; }
  /// The periods of the undeformed cell, h0 = diag(W, H) (columns).
  const Eigen::Matrix2d& reference_periods() const { return h0_; }
  /// Places the grains at `centres` and `rotations` (one per grain, the centres anywhere: they
  /// are wrapped into the cell and their wraps counted), at rest, the cell's F kept, and
  /// evaluates the forces there: the state a static solver found (static_contacts.h). Throws
  /// std::invalid_argument for arrays of another size or a non-finite entry, BlowUp as step().
  void place(const std::vector<Vec2>& centres, const std::vector<double>& rotations);

private:
  void forces();           ///< contact forces, moments, stress and stiffness at the current state
  void remove_mean_spin(); ///< the rotation hold's projection of the angular velocities
  /// The candidate pairs (i, j, image n) whose bounding circles are within the skin, by testing
  /// every pair with the image nearest in fractional coordinates and its eight neighbours.
  void build_pairs();
  /// Whether a pair outside the list could touch now (the bound of the rebuild).
  bool pairs_stale() const;
  /// n in units of the periods, unwrapped: grain g's centre has been wrapped by wraps_[g].
  struct Pair {
    int i, j;
    Vec2 n; ///< j's image is x_j + h (n + wraps_j - wraps_i)
  };

  PeriodicCellParameters params_;
  Eigen::Matrix2d h0_, F_ = Eigen::Matrix2d::Identity(), L_ = Eigen::Matrix2d::Zero();
  std::vector<std::vector<Vec2>> body_;                 ///< vertices about the centroid, body frame
  std::vector<double> mass_, inertia_, radius_, bound_; ///< equal-area and bounding radii
  std::vector<Vec2> x_, v_, f_;                         ///< centres, fluctuating velocities, forces
  std::vector<double> theta_, omega_, torque_;
  std::vector<std::vector<Vec2>> world_, normal_; ///< world vertices and edge normals, per step
  std::vector<Vec2> wraps_;                       ///< periods each centre has been wrapped by
  std::vector<Pair> pairs_;
  std::vector<Vec2> built_x_; ///< unwrapped centres at the last build
  Eigen::Matrix2d built_F_ = Eigen::Matrix2d::Identity();
  double skin_ = 0, max_bound_ = 0;
  Eigen::Matrix2d stress_ = Eigen::Matrix2d::Zero();
  Eigen::Vector2d stiffness_ = Eigen::Vector2d::Zero();
  int contacts_ = 0;
  /// The last step's contacts: normal n (from i to j), branch l, force on i, stiffness k_n.
  struct ContactRecord {
    Vec2 normal, branch, force;
    double stiffness;
  };
  std::vector<ContactRecord> records_;
  bool hold_rotation_ = false;
  double dt_ = 0;
  std::int64_t steps_ = 0, rebuilds_ = 0, wrapped_ = 0;
};

} // namespace cosmic::micro
