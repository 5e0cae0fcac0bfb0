#pragma once
/// @file rev_flow.h
/// The flowing REV (docs/method.md section 6.6): the grains of an REV material point as a DEM,
/// its boundary particles under the REV's own constraint (D, P or T) while the macro kinematics
/// change at a prescribed rate. Where the static solver follows a path of equilibria, which
/// dissipates nothing between its jumps, the flow rearranges at a finite rate and loses energy
/// in the contact dampers, as the specimen's DEM does.
///
/// - Dynamics in the constraints' master dofs z (q = Z z + N b, micro/dof_constraints.h):
///   M_z z'' = Z^T f(q, q') - c M_z z', M_z = Z^T M Z with M the grains' masses and moments of
///   inertia, f the contact resultants with the specimen's normal law and its dampers
///   (micro::Sample::evaluate_forces), c an optional background damping. The constraints'
///   right-hand sides b follow the kinematics; the inertia of their rate (N b'') is left out,
///   which holds for a constant rate and is of order (inertial number)^2 otherwise.
/// - Velocity Verlet, the dampers seeing the half-step velocity. A P pair moves as one body
///   with both masses; a held particle (D, or at a wall) moves with the affine field.
/// - The averages are the REV's own (RevMaterialPoint::average_of: its stress definition, the
///   reactions -f of the boundary particles); they leave out the boundary particles' inertia,
///   whose mean over a flow at a steady rate vanishes.
/// Conventions: cosmic/micro/conventions.h. Units: SI per unit thickness.

#include <Eigen/Core>
#include <Eigen/SparseCholesky>
#include <cosmic/coupling/rev_material_point.h>
#include <cosmic/micro/sample.h>
#include <cstdint>

namespace cosmic::coupling {

struct RevFlowParameters {
  /// dt [s]; 0: the source specimen's time step, or a quarter of the time-step bound of the
  /// REV's grains (micro::Sample::time_step_bound) if it has none. >= 0.
  double time_step = 0;
  /// Viscous damping c of the master dofs [1/s], >= 0; 0 (default): the specimen's DEM, whose
  /// only dissipation is the contact dampers.
  double background_damping = 0;
};

class RevFlow {
public:
  /// Starts from `point`'s committed state, at rest, at its committed kinematics. The point must
  /// use the static solver's constraints (solver newton) and the normal contact law alone;
  /// std::invalid_argument otherwise, or for a negative parameter.
  explicit RevFlow(const RevMaterialPoint& point, const RevFlowParameters& parameters = {});

  /// The rates of gamma [1/s] and kappa [1/(m s)] from the next step on.
  void set_rate(const Eigen::Matrix2d& strain_rate, const Vec2& curvature_rate = {0, 0});
  /// One DEM step: the kinematics advance by rate * dt. Throws micro::BlowUp for a non-finite
  /// state or an overlap past the sample's limit.
  void step();

  const CosseratKinematics& kinematics() const { return kinematics_; }
  /// <T>, <m> of the current state (RevMaterialPoint::average_of).
  RevResult average() const { return point_.average_of(state_); }
  /// The grains at the current step (positions, velocities, contact forces).
  const micro::Sample& state() const { return state_; }
  double time_step() const { return dt_; }
  double time() const { return time_; }
  std::int64_t steps() const { return steps_; }
  /// (1/2) z'^T M_z z': the kinetic energy of the fluctuations [J/m].
  double kinetic_energy() const;
  /// How well the current state satisfies the boundary constraints (DofConstraints::violation).
  double constraint_violation() const;
  /// The interior grains that have left the frame: their centres outside the polygon through
  /// the boundary particles' centres (ordered by their angle about the boundary's centroid).
  /// Under P and T nothing but contacts keeps an interior grain between the boundary particles,
  /// and a sheared REV can squeeze it out between two of them; the REV then no longer
  /// represents a material.
  int grains_outside_frame() const;

private:
  /// q, q' from z, z' and the kinematics; the sample's grains there, and their forces.
  void place();
  /// M_z^-1 (Z^T f - c M_z z') at the placed state.
  Eigen::VectorXd acceleration() const;

  const RevMaterialPoint& point_;
  RevFlowParameters params_;
  micro::Sample state_;
  CosseratKinematics kinematics_, rate_;
  Eigen::VectorXd z_, zdot_, zddot_, mass_; ///< master dofs, rates; the grains' M (diagonal)
  Eigen::VectorXd b_rate_;                  ///< db/dt of the constraints at the current rate
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> mz_; ///< M_z = Z^T M Z, factorized
  double dt_ = 0, time_ = 0;
  std::int64_t steps_ = 0;
};

} // namespace cosmic::coupling
