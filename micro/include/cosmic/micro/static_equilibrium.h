#pragma once
/// @file static_equilibrium.h
/// Static equilibrium of a grain assembly under linear dof constraints, by Newton–Raphson with
/// the exact contact Jacobian, and the sensitivities of the equilibrium to the constraints'
/// right-hand sides: the condensed stiffness (docs/method.md section 6).
///
/// With q = Z z + N b (dof_constraints.h), r(q) the contact resultants (static_contacts.h) and
/// K = -dr/dq the stiffness, equilibrium is Z^T r(q) = 0: no net generalized force on the
/// masters. The constraint forces are then R = -r(q) (on a held grain: the force and moment that
/// hold it). Newton: (S Z^T K Z S + mu) S^-1 dz = S Z^T r, a backtracking line search on |S Z^T r|.
///
/// Scaling: rotations enter as work-conjugate lengths, l theta against M / l, with l the
/// `length` given (the mean grain diameter): the convergence test is on the largest of |F| and
/// |M| / l over the masters, relative to the mean contact force. mu = regularization times the
/// mean scaled diagonal of Z^T K Z: it gives grains without contacts (rattlers) and other zero
/// stiffness modes a defined step without moving the equilibrium, which the residual alone
/// decides; dofs whose scaled diagonal is below 1e-12 of the mean are counted as zero modes.
///
/// Stability: the symmetric part of S Z^T K Z S + mu I must be positive definite.
///
/// Sensitivities at the converged state: dq/db = N - Z (Z^T K Z)^-1 Z^T K N, dR/db = K dq/db.

#include <Eigen/Core>
#include <Eigen/LU>
#include <Eigen/SparseCore>
#include <Eigen/SparseLU>
#include <cosmic/micro/dof_constraints.h>
#include <cosmic/micro/static_contacts.h>

namespace cosmic::micro {

struct StaticSolverParameters {
  double tolerance = 1e-9; ///< max(|F|, |M|/l) over masters / mean contact force, > 0
  /// ... and the next Newton correction max(|dx|, l |dtheta|) below this times l, > 0: small
  /// forces alone leave a soft mode (a pair of periodic particles, a grain with two contacts)
  /// undetermined, and with it the response and its tangent.
  double step_tolerance = 1e-8;
  int max_iterations = 25;       ///< Newton iterations, >= 1
  int max_halvings = 12;         ///< line-search halvings per iteration, >= 0
  double regularization = 1e-10; ///< mu relative to the mean scaled diagonal, >= 0
  /// Refuse (not converged) a state whose largest overlap exceeds this fraction of the smaller
  /// grain's area, as Sample's blow-up check does.
  double max_overlap_ratio = 0.2;
  /// The reduced stiffness is held and factorized densely up to this many masters, sparsely
  /// above, >= 0.
  int dense_limit = 240;
};

struct StaticSolverReport {
  bool converged = false;
  bool stable = false;        ///< symmetric part of the reduced stiffness positive definite
  int iterations = 0;         ///< Newton iterations (Jacobian evaluations - 1)
  int halvings = 0;           ///< line-search halvings, all iterations
  int zero_modes = 0;         ///< master dofs with no stiffness of their own (rattlers)
  double residual_ratio = 0;  ///< the convergence measure at the end
  double min_pivot_ratio = 0; ///< smallest / largest pivot of the symmetric part's LDL^T
};

class StaticEquilibrium {
public:
  /// `contacts` and `constraints` (closed) must outlive the solver; `length` > 0 [m].
  StaticEquilibrium(const StaticContacts& contacts, const DofConstraints& constraints,
                    double length, const StaticSolverParameters& parameters = {});

  /// Newton from the predictor q (projected on the constraints first) for right-hand sides b;
  /// q is the last iterate on return. Afterwards state() is the contact state at q.
  StaticSolverReport solve(Eigen::VectorXd& q, const Eigen::VectorXd& b);

  /// Pseudo-transient continuation from q towards an equilibrium for b: damped steps
  /// (K + tau I) dz = r with tau adapted to the progress, each at most 0.05 length in every
  /// dof, until the forces are within the tolerance or `max_iterations`. It follows an
  /// unstable state down to a stable one, as the damped dynamics do; solve() then verifies and
  /// polishes. Returns the iterations taken; q is the last iterate.
  int relax(Eigen::VectorXd& q, const Eigen::VectorXd& b, int max_iterations);

  /// Damped inertial descent (FIRE, Bitzek et al. 2006, PRL 97:170201) from q towards an
  /// equilibrium for b: the masters move as unit masses in coordinates scaled by the square root
  /// of their stiffness (each dof then has about the same frequency), with the velocity turned
  /// towards the force and stopped whenever it points against it. It needs forces only and
  /// follows a collapsing REV through its rearrangement as the damped dynamics do. Stops when
  /// the largest free force is within `tolerance` of max(mean contact force, `reference_force`)
  /// (with reference_force = 0: the measure of solve()) or after `max_iterations` force
  /// evaluations; returns the evaluations taken; q is the last iterate, and state() its
  /// contacts without their Jacobian blocks (solve() or linearize() from q evaluate them).
  int descend(Eigen::VectorXd& q, const Eigen::VectorXd& b, int max_iterations, double tolerance,
              double reference_force = 0.0);

  /// The stiffness at q (projected on the constraints for b) without iterating: the report's
  /// residual_ratio, stable and min_pivot_ratio are those of q, `converged` stays false, and
  /// sensitivities() then hold at q (if the stiffness could be factorized: min_pivot_ratio
  /// != 0 or stable). For a state that the descent left within a tolerance Newton cannot
  /// polish.
  StaticSolverReport linearize(Eigen::VectorXd& q, const Eigen::VectorXd& b);

  /// Whether a residual `measure` (the measure of solve(), relative to the last state's mean
  /// contact force) is within `tolerance` of max(that mean, `reference_force`).
  bool within(double measure, double tolerance, double reference_force) const;

  /// After solve() or linearize(): the smallest real part over the largest modulus of the
  /// eigenvalues of the scaled reduced stiffness at the last state. The contact law is not
  /// conservative (its Jacobian is not symmetric), so the symmetric part's pivots (the report's
  /// min_pivot_ratio) are a sufficient test of stability, not a necessary one: a state whose
  /// symmetric part is indefinite but whose eigenvalues all have positive real parts is one the
  /// descent returns to. Costs a dense eigenvalue decomposition.
  double spectral_stability() const;

  /// Off a saddle: moves the masters of q (projected on the constraints for b) by `step` [m;
  /// a rotation counts as l theta] along the eigenvector of the most negative eigenvalue of the
  /// symmetric part of the scaled reduced stiffness at q, the direction in which the state is
  /// unstable, so that a descent from there leaves the saddle. Returns false (q projected,
  /// not moved) if that stiffness has no negative eigenvalue.
  bool leave_saddle(Eigen::VectorXd& q, const Eigen::VectorXd& b, double step);

  /// After a converged solve: for p columns of db/dparameters (m x p), dq (n x p) and the
  /// constraint forces' dR (n x p), from the factorization of the last state.
  void sensitivities(const Eigen::MatrixXd& db, Eigen::MatrixXd& dq, Eigen::MatrixXd& dR) const;

  const StaticContactState& state() const { return state_; }
  /// The constraint forces R = -r(q) at the last state.
  Eigen::VectorXd constraint_forces() const { return -state_.resultant; }

private:
  double measure(const Eigen::VectorXd& rz) const;
  /// Projects q on the constraints for b; z its masters, rz = Z^T r, returns measure(rz).
  double start(Eigen::VectorXd& q, const Eigen::VectorXd& b, Eigen::VectorXd& z,
               Eigen::VectorXd& rz);
  /// The correction dz of the masters from the factorization of Kr_ for the forces rz.
  Eigen::VectorXd correction(const Eigen::VectorXd& rz) const;
  /// max(|dx|, l |dtheta|) over the masters.
  double largest_move(const Eigen::VectorXd& dz) const;
  /// Evaluates the masters zt: qt, rt = Z^T r; state_ becomes their contact state (the
  /// previous one goes to `previous`, swap back to reject). Returns measure(rt), infinite if an
  /// overlap exceeds the limit or the measure is not finite.
  double try_masters(const Eigen::VectorXd& zt, const Eigen::VectorXd& b, Eigen::VectorXd& qt,
                     Eigen::VectorXd& rt, StaticContactState& previous, bool jacobian = true);
  /// zero_modes, min_pivot_ratio and stable of the factorized state into `rep`.
  void assess(StaticSolverReport& rep) const;
  void assemble(double regularization); ///< K, Kr (regularized by mu), from state_
  bool factorize();                     ///< LU of Kr; false if singular

  const StaticContacts& contacts_;
  const DofConstraints& constraints_;
  double length_;
  StaticSolverParameters params_;
  Eigen::VectorXd scale_; ///< per master: 1 (translation) or 1 / length (rotation)
  StaticContactState state_;
  Eigen::SparseMatrix<double> K_; ///< K = -dr/dq when sparse_
  Eigen::MatrixXd K_dense_;       ///< the same otherwise
  /// The scaled reduced stiffness S Z^T K Z S + mu I: dense up to the parameters' dense_limit
  /// masters, else sparse.
  bool sparse_ = false;
  Eigen::MatrixXd Kr_;
  Eigen::SparseMatrix<double> Kr_sparse_;
  Eigen::PartialPivLU<Eigen::MatrixXd> lu_;
  Eigen::SparseLU<Eigen::SparseMatrix<double>> sparse_lu_;
  int zero_modes_ = 0;
};

} // namespace cosmic::micro
