#pragma once
/// @file rev_material_point.h
/// The REV as the material law of a macro material point (method.md section 5): a small
/// particle ensemble cut from a relaxed packing, driven through its boundary particles by the
/// Cosserat strain and curvature, answering with <T> (61), <m> (67)_2 and a tangent.
///
/// - Members: the grains whose centres lie within `radius` of the basis grain's centre in the
///   source state (REV_n: radius = n d / 2). Boundary particles: the members that touch a
///   non-member or a wall in the source state. They are held kinematically; the interior
///   members are free.
/// - Kinematics (total, from the source state): boundary particle p at X^p (its source centre
///   relative to the basis grain's) gets the displacement u^p = gamma X^p and the rotation
///   theta^p = kappa . X^p. gamma_ij = u_i,j + eps_ij3 phi is the non-symmetric strain, kappa_j
///   = phi,j the curvature (method.md section 4). A rigid rotation changes neither, so driving
///   with gamma and kappa alone is enough.
/// - Response: the reactions that hold the boundary particles are f^(i) (49) and mbar^(i) (51);
///   <T>, <m> and V_R as the Homogenizer computes them (homogenization.h), after the interior
///   relaxed to equilibrium. At zero drive the REV returns the source state's averages (the
///   prestress of the packing).
/// - History: evaluate() works on a trial copy of the committed state; commit() keeps it,
///   revert() drops it (a macro load step that converged / was cut back).
/// - Tangent: forward differences of the six response components, each from the relaxed trial
///   state: d(T11, T12, T21, T22, m1, m2) / d(gamma11, gamma12, gamma21, gamma22, kappa1,
///   kappa2); the curvature step is the strain step over the mean grain diameter.
/// Conventions: cosmic/micro/conventions.h (T_kl: k force direction, l normal; compression
/// negative; CCW positive). Units: SI per unit thickness.

#include <Eigen/Core>
#include <cosmic/coupling/homogenization.h>
#include <cosmic/micro/sample.h>
#include <cstdint>
#include <limits>
#include <vector>

namespace cosmic::coupling {

/// Macro kinematics at a material point.
struct CosseratKinematics {
  Eigen::Matrix2d strain = Eigen::Matrix2d::Zero(); ///< gamma(i, j) = gamma_ij [-]
  Vec2 curvature{0, 0};                             ///< kappa_j = phi,j [1/m]
};

struct RevMaterialParameters {
  int ramp_steps = 200;               ///< steps over which a kinematic increment is applied, >= 1
  double unbalanced_tolerance = 1e-6; ///< relaxed: unbalanced force ratio below this, > 0
  int check_interval = 50;            ///< steps between equilibrium checks, >= 1
  /// Per drive, ramp included, > ramp_steps; checked every check_interval steps, so a drive
  /// may run up to check_interval - 1 steps past it.
  std::int64_t max_relaxation_steps = 200000;
  double strain_step = 1e-5; ///< finite-difference step of the tangent, > 0
  /// Viscous damping of the free grains while they relax (micro::Sample::
  /// set_background_damping), as a fraction of sqrt(E / m) with E the contact stiffness and m
  /// the mean grain mass; it leaves the equilibrium unchanged. >= 0. On the test packing 0.2
  /// needs 3.4x fewer steps than 0 for the same answer; 0.5 works, 1 no longer relaxes.
  double relaxation_damping = 0.2;
};

struct RevMaterialResponse {
  RevResult average; ///< <T>, <m>, V_R, boundary counts and imbalances (homogenization.h)
  /// d(T11, T12, T21, T22, m1, m2) / d(gamma11, gamma12, gamma21, gamma22, kappa1, kappa2)
  /// [Pa, Pa m, N/m, N]; NaN unless requested.
  Eigen::Matrix<double, 6, 6> tangent =
      Eigen::Matrix<double, 6, 6>::Constant(std::numeric_limits<double>::quiet_NaN());
  std::int64_t steps = 0;            ///< DEM steps of this evaluation (tangent included)
  double unbalanced_force_ratio = 0; ///< at the end of the relaxation of the trial state
  bool converged = false;            ///< the trial state relaxed below the tolerance
};

class RevMaterialPoint {
public:
  /// Cuts the REV of radius `radius` [m] around grain `basis` out of `source` (its current
  /// state, normally relaxed under the confining pressure). Throws std::invalid_argument for a
  /// basis out of range, a non-positive radius, or fewer than 3 boundary particles.
  RevMaterialPoint(const micro::Sample& source, int basis, double radius,
                   const RevMaterialParameters& parameters = {});

  /// The trial state for the total kinematics `k`: drives the boundary particles from the
  /// committed state to it, relaxes the interior, and averages. With `tangent`, also the
  /// finite-difference tangent at the trial state. Throws micro::BlowUp if the DEM blows up
  /// (then there is no trial state: commit() throws, the committed state is unchanged).
  const RevMaterialResponse& evaluate(const CosseratKinematics& k, bool tangent = false);
  /// The trial state becomes the committed one.
  void commit();
  /// The trial state is dropped; the next evaluation starts from the committed state again.
  void revert();

  int members() const { return committed_.size(); }
  int boundary_particles() const { return static_cast<int>(boundary_.size()); }
  double mean_diameter() const { return mean_diameter_; }
  const CosseratKinematics& committed_kinematics() const { return committed_kinematics_; }
  const micro::Sample& committed_state() const { return committed_; }
  const micro::Sample& trial_state() const { return trial_; }

private:
  /// Drives `s` (at kinematics `from`) to `to` and relaxes it; returns the steps taken.
  std::int64_t drive(micro::Sample& s, const CosseratKinematics& from, const CosseratKinematics& to,
                     double& unbalanced, bool& converged) const;
  RevResult average(const micro::Sample& s) const;
  static Eigen::Matrix<double, 6, 1> components(const RevResult& r);

  RevMaterialParameters params_;
  micro::Sample committed_, trial_;
  CosseratKinematics committed_kinematics_, trial_kinematics_;
  bool has_trial_ = false;
  std::vector<int> boundary_;      ///< REV-sample ids of the boundary particles
  std::vector<Vec2> boundary_ref_; ///< their X^p: source centre relative to the basis grain
  Vec2 origin_{0, 0};              ///< the basis grain's source centre (REV frame origin)
  double radius_ = 0;
  double mean_diameter_ = 0;
  RevMaterialResponse response_;
};

} // namespace cosmic::coupling
