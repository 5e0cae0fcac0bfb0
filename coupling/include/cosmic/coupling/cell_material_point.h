#pragma once
/// @file cell_material_point.h
/// A periodic cell of the specimen's grains as a Cosserat material point (docs/method.md
/// section 6.7): the FE² material law where the REVs cut from the specimen cannot follow the
/// band's flow (docs/fe2.md, "A periodic cell reaches the critical state").
///
/// - The cell (micro::PeriodicCell) holds grains of the specimen's kind (cell_of_specimen_kind)
///   consolidated to -p I (consolidate_cell). Its strains count from there: the cell's
///   deformation gradient is (I + gamma) F_c, F_c that of the consolidated cell.
/// - Kinematics: gamma (non-symmetric, gamma_ij = u_i,j + eps_ij3 phi) is the deformation seen
///   from the frame that turns with the micro-rotation phi, and the grains' mean rotation is
///   held in that frame (PeriodicCell::set_rotation_hold): the skew part of gamma turns the
///   cell against its grains and the stress's skew part answers. A periodic cell carries no
///   curvature: the couple stress is m = B kappa with the bending modulus B of the parameters
///   (by default that of the specimen's REV_5 at rest, docs/homogenization.md).
/// - An evaluation drives the committed cell to the trial gamma as a DEM at the rate set by the
///   inertial number: every step aims the rest of the way in the steps left, so the cell ends
///   at the trial gamma exactly. It is then held there for `relaxation_steps`; the stress is the
///   mean over their last `averaged_fraction` (of the drive's steps without relaxation). The
///   trial state is the cell at the end; commit() keeps it, revert() drops it.
///   The answer depends only on the committed state and the trial kinematics.
/// - Static solver (CellSolver::static_equilibrium, the default): instead of the drive, Newton
///   to the static equilibrium at the trial F from the committed state mapped affinely
///   (micro::StaticEquilibrium over the cell's images; F, grain 0's centre and the grains' mean
///   rotation held), the answer its Love–Weber stress, which is the limit of the drive's
///   relaxation, and the tangent the condensed one. Where Newton finds no stable equilibrium
///   there (the cell rearranges), the drive, and Newton from its end.
/// - Tangent of the drive: by default forward differences of the answer itself (the same drive to
///   gamma + h E_kl from the committed state: the map is smooth at h = 1e-5, docs/fe2.md), or
///   the affine (Voigt) contact tangent of the cell at the end of the drive
///   (PeriodicCell::affine_tangent), the FE²–DEM peers' choice, which is ten times too stiff
///   against a spin of the cell; dm/dkappa = B I.
/// Units: SI per unit thickness.

#include <Eigen/Core>
#include <cosmic/coupling/rev_material_point.h>
#include <cosmic/micro/biaxial.h>
#include <cosmic/micro/dof_constraints.h>
#include <cosmic/micro/periodic_cell.h>
#include <cosmic/micro/static_contacts.h>
#include <cosmic/micro/static_equilibrium.h>
#include <cosmic/micro/stress_servo.h>
#include <cstdint>
#include <istream>
#include <limits>
#include <ostream>
#include <string>

namespace cosmic::coupling {

/// The rows of grains of a cell `columns` wide: even, at least 4, about as tall as wide.
int cell_rows(int columns);

/// A periodic cell `columns` grains wide and cell_rows(columns) tall, of the kind of grains of the
/// specimen `specimen` describes: its lattice spacing (its box over its grain count), disorder,
/// density, contact law, time step and blow-up limit; the tessellation's own seed `seed`. At
/// rest and unloaded, F = I. Throws std::invalid_argument for bad parameters.
micro::PeriodicCell cell_of_specimen_kind(const micro::BiaxialParameters& specimen, int columns,
                                          std::uint64_t seed);

/// How a cell is consolidated to -p I: the specimen's side-wall servo on both normals at a
/// rate bounded by the specimen's consolidation inertial number, until, over a window of
/// `window` steps, both mean normal stresses are within `tolerance` p of -p, the shear stress
/// within it too, and the kinetic energy is below the specimen's consolidation bound.
struct CellConsolidation {
  double pressure = 1e5;         ///< p > 0 [Pa]
  double inertial_number = 1e-3; ///< bounds the servo's strain rate
  double tolerance = 1e-2;
  double kinetic_energy = 1e-7; ///< of the fluctuations over p |det h|
  long window = 500;
  std::int64_t max_steps = 2000000;
  micro::NormalStressServo servo;
};

/// Consolidates `cell` as `control` says; returns the steps taken. Throws std::runtime_error
/// naming the miss if it is not consolidated within max_steps.
std::int64_t consolidate_cell(micro::PeriodicCell& cell, const CellConsolidation& control);

/// How a cell finds its answer at the trial strain.
enum class CellSolver {
  /// The drive as a DEM at the inertial number, then the relaxation (the file comment).
  dynamic,
  /// Newton to the static equilibrium at the trial F (micro::StaticEquilibrium over the cell's
  /// images, F and the mean rotation held), from the committed state mapped affinely; its
  /// tangent the condensed one (exact for the equilibrium's branch). Where Newton does not
  /// reach a stable equilibrium (the cell rearranges), the dynamic drive, and Newton from its
  /// end; where that fails too, the dynamic answer with the `tangent` chosen.
  static_equilibrium,
};

/// The tangent dT/dγ a cell answers with.
enum class CellTangent {
  /// PeriodicCell::affine_tangent at the end of the drive: free, the FE²–DEM peers' choice,
  /// but the stiff bound (ten times the cell's skew stiffness: Newton then converges linearly).
  affine,
  /// Forward differences of the answer itself (four more drives from the committed state).
  finite_differences,
};

struct CellMaterialParameters {
  double pressure = 1e5;           ///< the confinement the cell was consolidated to [Pa]
  double inertial_number = 2.5e-3; ///< the drive's largest strain rate times d sqrt(rho/p)
  long min_steps = 20;             ///< DEM steps of an evaluation, at least
  /// An evaluation that would need more DEM steps fails (std::runtime_error) instead.
  long max_steps = 2000000;
  /// Steps held at the trial strain after the drive (the velocity gradient zero), >= 0: about
  /// 110 steps are one crossing of an 8-wide cell by the contact law's elastic wave, which a
  /// short drive needs to answer with its equilibrium rather than its inertia.
  long relaxation_steps = 200;
  /// Of the relaxation's steps (or of the drive's, without relaxation) whose mean stress is the
  /// answer, (0, 1].
  double averaged_fraction = 0.5;
  double bending_modulus = 8.0; ///< B of m = B kappa [N]
  CellTangent tangent = CellTangent::finite_differences;
  double tangent_strain = 1e-5; ///< h of the finite differences, in (0, 0.01)
  CellSolver solver = CellSolver::static_equilibrium;
  /// Static solver: its forces' tolerance (relative to the mean contact force, > 0) and
  /// Newton iterations (>= 1).
  double static_tolerance = 1e-8;
  int static_iterations = 25;
  /// Throws std::invalid_argument naming the offending field.
  void check() const;
};

/// What an evaluation gives.
struct CellMaterialResponse {
  Eigen::Matrix2d stress = Eigen::Matrix2d::Zero(); ///< <T> [Pa]
  Vec2 couple_stress{0, 0};                         ///< <m> [N/m]
  /// d(T11, T12, T21, T22, m1, m2) / d(gamma11, gamma12, gamma21, gamma22, kappa1, kappa2).
  Eigen::Matrix<double, 6, 6> tangent = Eigen::Matrix<double, 6, 6>::Zero();
  std::int64_t steps = 0;    ///< DEM steps of the drive and the relaxation
  int contacts = 0;          ///< at its end
  double area_change = 0;    ///< det(I + gamma) - 1 of the trial state
  int newton_iterations = 0; ///< of the static solver (both attempts)
  /// Static solver: 0 its equilibrium from the predictor, 1 from the dynamic drive's end,
  /// 2 neither (the dynamic answer, with the condensed tangent of its end), 3 neither and no
  /// condensed tangent (the dynamic answer with its own `tangent`, or none).
  int fallback = 0;
};

class CellMaterialPoint {
public:
  /// The material point of a consolidated cell (its current state is gamma = 0). Turns the
  /// cell's rotation hold on. Throws std::invalid_argument for bad parameters.
  CellMaterialPoint(micro::PeriodicCell consolidated, const CellMaterialParameters& parameters);

  /// The trial state for the total kinematics `k` from the committed one. Throws
  /// micro::BlowUp for a blow-up of the cell, std::runtime_error for a drive past max_steps
  /// or a cell sheared too thin; the trial state is then the committed one.
  /// Without `tangent` the tangent's dT/dγ block is NaN (a residual-only evaluation).
  CellMaterialResponse apply(const CosseratKinematics& k, bool tangent = true);
  void commit();
  void revert();

  const CosseratKinematics& committed_kinematics() const { return committed_kinematics_; }
  const micro::PeriodicCell& committed_cell() const { return committed_; }
  const micro::PeriodicCell& trial_cell() const { return trial_; }
  const CellMaterialParameters& parameters() const { return params_; }
  /// The DEM steps the drive to `k` takes from the committed state.
  long drive_steps(const CosseratKinematics& k) const;

  /// The committed state (kinematics and cell) in native binary form; load() restores it into
  /// a point built from the same consolidated cell and drops any trial state.
  void save(std::ostream& os) const;
  void load(std::istream& is);

private:
  /// apply() without its clean-up on failure.
  CellMaterialResponse trial(const CosseratKinematics& k, bool tangent);
  /// Newton to the equilibrium of `cell` at its F from the configuration `start` (that of
  /// `cell` if empty; its F must be the cell's), the centre of grain 0 and the mean rotation
  /// held; true if it converged to a stable state, which `cell` then holds (placed), with the
  /// equilibria's derivative dq/dF (columns F11, F12, F21, F22) in `dq`. With `tangent`,
  /// dT/dgamma of that equilibrium into r.tangent.
  bool equilibrate(micro::PeriodicCell& cell, const Eigen::VectorXd& start, CellMaterialResponse& r,
                   bool tangent, Eigen::MatrixXd& dq) const;
  /// The static path of trial(); `dq` as equilibrate's, empty for a dynamic answer.
  Eigen::Matrix2d solve_static(micro::PeriodicCell& cell, const CosseratKinematics& k, long n,
                               bool tangent, CellMaterialResponse& r, Eigen::MatrixXd& dq) const;
  /// Drives `cell` (the committed one, copied) to the deformation gradient `target` in n steps
  /// and relaxes it there: the answer's stress.
  Eigen::Matrix2d drive(micro::PeriodicCell& cell, const Eigen::Matrix2d& target, long n) const;
  /// dq/dF and dR/dF (columns F11, F12, F21, F22) from the factorization of `solver`.
  static void sensitivities(const micro::StaticEquilibrium& solver, Eigen::MatrixXd& dq,
                            Eigen::MatrixXd& dR);
  /// dT/dgamma into r.tangent from dR/dF of `solver` at q, the configuration of `cell`
  /// (docs/method.md section 6.7).
  void condensed_tangent(const micro::StaticEquilibrium& solver, const Eigen::MatrixXd& dR,
                         const Eigen::VectorXd& q, const micro::PeriodicCell& cell,
                         CellMaterialResponse& r) const;
  /// The condensed tangent of `cell` as it is (no equilibrium); false if its stiffness cannot be
  /// factorized.
  bool linearized_tangent(const micro::PeriodicCell& cell, CellMaterialResponse& r) const;
  micro::StaticSolverParameters solver_parameters(const micro::PeriodicCell& cell) const;
  /// The right-hand sides of constraints_ for a configuration q: its F, its grain 0's centre,
  /// the held mean rotation.
  Eigen::VectorXd constraint_values(const Eigen::VectorXd& q) const;
  /// Throws std::runtime_error if a drive of n steps exceeds max_steps.
  void refuse_long_drive(long n) const;
  /// The cell's deformation gradient at the kinematics k.
  Eigen::Matrix2d cell_F(const CosseratKinematics& k) const;
  CellMaterialParameters params_;
  Eigen::Matrix2d consolidated_F_ = Eigen::Matrix2d::Identity();
  double strain_rate_ = 0; ///< the drive's largest strain rate [1/s]
  micro::PeriodicCell committed_, trial_;
  micro::StaticContacts contacts_;    ///< static solver: the cell's grains (with F)
  micro::DofConstraints constraints_; ///< F, grain 0's centre, the mean rotation
  double held_rotation_ = 0;          ///< the mean rotation the hold keeps
  /// Static solver: dq/dF at the committed and the trial equilibrium (empty where the answer
  /// was the dynamic one). The predictor of the next solve: q_c + dq/dF (F - F_c).
  Eigen::MatrixXd committed_dq_, trial_dq_;
  CosseratKinematics committed_kinematics_, trial_kinematics_;
};

} // namespace cosmic::coupling
