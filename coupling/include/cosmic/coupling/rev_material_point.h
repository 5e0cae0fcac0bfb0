#pragma once
/// @file rev_material_point.h
/// The REV as the material law of a macro material point (docs/method.md sections 5 and 6): a
/// small particle ensemble cut from a relaxed packing, driven through its boundary particles by
/// the Cosserat strain and curvature, answering with <T> (61), <m> (67)_2 and a tangent.
///
/// - Members: the grains whose centres lie within `radius` of the basis grain's centre in the
///   source state (REV_n: radius = n d / 2). Boundary particles: the members that touch a
///   non-member or a wall in the source state. They follow the macro kinematics through the
///   boundary constraint (RevBoundary: D, P or T); the interior members are free.
/// - Kinematics (total, from the source state): under D, boundary particle p at X^p (its source
///   centre relative to the basis grain's) gets the displacement u^p = gamma X^p and the
///   rotation theta^p = kappa . X^p; P and T constrain only the fluctuations about it. gamma_ij =
///   u_i,j + eps_ij3 phi is the non-symmetric strain, kappa_j = phi,j the curvature (docs/method.md
///   section 4). A rigid rotation changes neither, so driving with gamma and kappa alone is enough.
/// - Response: the reactions that hold the boundary particles are f^(i) (49) and mbar^(i) (51);
///   <T>, <m> and V_R as the Homogenizer computes them (homogenization.h), once the interior is
///   in equilibrium. At zero drive the REV returns the source state's averages (the prestress
///   of the packing).
/// - Solvers of the interior equilibrium:
///   - `newton` (default): static equilibrium by Newton with the exact contact stiffness
///     (micro/static_equilibrium.h), from the committed state moved by the affine motion of the
///     increment. Its result is used if Newton converges, the equilibrium is stable (the
///     symmetric part of the free-grain stiffness is positive definite) and no grain moved more
///     than `max_grain_move` mean diameters from the predictor. Otherwise a pseudo-transient
///     continuation and Newton without the move limit try (path `relaxed`), then the damped
///     dynamics below, whose end state Newton polishes. P and T, which the dynamics cannot
///     hold, take substeps and then the continuation instead.
///   - `dynamic`: the boundary particles move at constant speed over `ramp_steps` DEM steps,
///     then the interior relaxes (viscous background damping) until the unbalanced force ratio
///     is below `unbalanced_tolerance`.
///   The response records the path taken.
/// - History: evaluate() works on a trial copy of the committed state; commit() keeps it,
///   revert() drops it (a macro load step that converged / was cut back).
/// - Tangent d(T11, T12, T21, T22, m1, m2) / d(gamma11, gamma12, gamma21, gamma22, kappa1,
///   kappa2): at a Newton equilibrium, the consistent tangent by static condensation of the
///   stiffness on the boundary kinematics, including the change of the boundary positions and
///   of V_R (docs/method.md section 6); otherwise forward differences of the six components,
///   each from a relaxed trial state (the curvature step is the strain step over the mean grain
///   diameter).
/// Conventions: cosmic/micro/conventions.h (T_kl: k force direction, l normal; compression
/// negative; CCW positive). Units: SI per unit thickness.

#include <Eigen/Core>
#include <cosmic/coupling/homogenization.h>
#include <cosmic/micro/dof_constraints.h>
#include <cosmic/micro/sample.h>
#include <cosmic/micro/static_contacts.h>
#include <cosmic/micro/static_equilibrium.h>
#include <cstdint>
#include <iosfwd>
#include <limits>
#include <utility>
#include <vector>

namespace cosmic::coupling {

/// Macro kinematics at a material point.
struct CosseratKinematics {
  Eigen::Matrix2d strain = Eigen::Matrix2d::Zero(); ///< gamma(i, j) = gamma_ij [-]
  Vec2 curvature{0, 0};                             ///< kappa_j = phi,j [1/m]
};

/// How the interior equilibrium is found (see the file comment).
enum class RevSolver { newton, dynamic };

/// How an REV that Newton (and, under P and T, its substeps) could not take is relaxed before
/// Newton polishes it (docs/method.md section 6).
enum class RevRelaxation {
  /// Pseudo-transient continuation (micro::StaticEquilibrium::relax): damped Newton steps.
  continuation,
  /// Inertial descent (micro::StaticEquilibrium::descend, FIRE): forces only; it follows an
  /// REV that collapses through its rearrangement as the damped dynamics do.
  descent,
};

/// Which path an evaluation took.
enum class RevSolvePath {
  newton,           ///< static Newton from the predictor
  dynamic,          ///< damped dynamics (solver `dynamic`, or a fallback Newton could not polish)
  dynamic_polished, ///< fallback: damped dynamics, then Newton from their end state
  relaxed,          ///< fallback: pseudo-transient continuation, then Newton (no move limit)
  committed,        ///< the committed equilibrium, asked at its own kinematics
  flowing, ///< P and T without an acceptable static state: the bounded flow (flow_iterations)
};

const char* to_string(RevSolvePath p);

/// How the boundary particles follow the macro kinematics (docs/method.md section 5.3). With
/// w^p = x^p - (x_R + X^p + gamma X^p) the fluctuation of boundary particle p and
/// omega^p = theta^p - kappa . X^p that of its rotation:
enum class RevBoundary {
  /// D, the seed's drive: w^p = 0 and omega^p = 0 for every boundary particle (the stiff bound).
  affine,
  /// Under P and T, boundary particles that touched a wall of the source are held as in D: the
  /// wall is a kinematic boundary of the specimen, not a cut through it.
  /// P: opposite boundary particles are paired (by their angle about the boundary's centroid,
  /// greedily, mismatch below 45 degrees) and share their fluctuations, w^p = w^q and omega^p =
  /// omega^q; the unpaired ones are held as in D, and if none is, the mean of w and of omega
  /// over the boundary is zero.
  periodic,
  /// T, minimal kinematic conditions (the soft bound): the boundary particles are free but for
  /// sum_p w^p = 0, sum_p w^p (X^p - Xbar)^T = 0, sum_p omega^p = 0 and sum_p omega^p (X^p -
  /// Xbar) = 0: the least-squares fit of their displacements is gamma, that of their rotations
  /// kappa. The reactions are then affine in X^p (uniform tractions, to first order).
  minimal,
};

const char* to_string(RevBoundary b);

/// Which volume average <T> is (docs/method.md section 5.2).
enum class RevStressDefinition {
  /// (61): (1/V_R) sum_B f^(i) (x^(i) - x_R), V_R the polygon through the boundary centres.
  boundary,
  /// The same minus half the Love-Weber terms of the contacts between two boundary
  /// particles, whose branch vectors run along the polygon and so lie half outside V_R: at
  /// equilibrium, the internal form with those contacts counted half. Consistent with the
  /// confining stress of the specimen (no V_R bias); the default of FE2.
  rim_half,
};

struct RevMaterialParameters {
  RevSolver solver = RevSolver::newton;
  micro::StaticSolverParameters newton; ///< Newton: tolerance, iterations, regularization
  /// Newton: fall back to the dynamics if a grain moves farther than this from the predictor
  /// [mean grain diameters; a rotation counts as its arc at the grain's equal-area radius], > 0
  double max_grain_move = 0.25;
  RevStressDefinition stress = RevStressDefinition::boundary;
  /// D, P or T; P and T need the newton solver (the dynamics can only hold the boundary).
  RevBoundary boundary = RevBoundary::affine;
  /// P and T, which have no dynamic fallback: an increment Newton cannot take is split into 2,
  /// 4, ... up to this many equal substeps, each from the last, before the REV gives up, >= 1.
  int max_substeps = 16;
  /// P and T when the substeps fail too, and D before its dynamics (relaxed_fallback): the
  /// relaxation from the predictor, then Newton without the move limit; the point fails if that
  /// ends unconverged or unstable (but see quasi_static_tolerance).
  RevRelaxation relaxation = RevRelaxation::continuation;
  /// Iterations of the continuation, >= 1.
  int max_relaxation_iterations = 3000;
  /// Force evaluations of the descent, >= 1; it stops early at 1e-3 of quasi_static_tolerance
  /// (or at the Newton tolerance if that is 0).
  int max_descent_iterations = 20000;
  /// The descent tries Newton from where it is after every this many force evaluations (a
  /// stable state ends it), >= 1; >= max_descent_iterations: only at its end.
  int descent_newton_interval = 2000;
  /// Relaxation = descent with a quasi-static tolerance: after a chunk of
  /// descent_newton_interval evaluations that Newton cannot end, the descent stops if its
  /// residual is above this fraction of the residual after the previous chunk (it creeps along
  /// a soft valley) and its state is acceptable as quasi-static (within the tolerance and
  /// stable, as below); that state is then taken. In [0, 1); 0: never (the descent runs to 1e-3
  /// of the tolerance or to max_descent_iterations).
  double descent_stall_ratio = 0.9;
  /// Relaxation = descent: where Newton from the committed state fails, first try Newton from the
  /// last relaxed trial state since the last commit or revert, moved affinely to the new kinematics
  /// (the REV has already rearranged in an earlier macro iteration of the increment), before
  /// the substeps and the relaxation. Deterministic: the macro iterations are.
  bool reuse_relaxed = true;
  /// With reuse_relaxed: where that Newton, and under P and T the substeps, fail too, the
  /// descent starts from the last relaxed state moved to the new kinematics, and from the
  /// predictor only if it ends without an acceptable state.
  bool descend_from_relaxed = false;
  /// Newton is tried first from the last trial state of the increment if that was a
  /// Newton-converged, stable equilibrium (an earlier iteration of the macro Newton, not the
  /// committed state), moved affinely to the new kinematics: the macro Newton's later iterates
  /// differ by small corrections, and from there Newton needs fewer iterations than from the
  /// committed state. Where it fails, the chain goes on from the committed state as without it.
  /// Deterministic: the macro iterations are; a commit or revert forgets the state.
  bool warm_start = false;
  /// P and T with relaxation = descent: an REV for which the whole chain finds no acceptable
  /// static state (it flows: an REV_5 sheared by a third under P) answers with its state after
  /// exactly this many descent evaluations from the predictor, not in equilibrium, and with the
  /// tangent of its last accepted equilibrium (response.flowing; docs/method.md 6.4), as the
  /// peers' REVs answer after a fixed number of DEM steps. An REV that flows before it has
  /// accepted any equilibrium (from the source state) has no such tangent: NaN, the point
  /// fails. >= 0; 0: the point fails instead of flowing. An REV whose committed state flows
  /// tries Newton from the predictor only, then flows, and Newton from where the flow ends
  /// takes it back to equilibrium if it converges to a stable state.
  int flow_iterations = 0;
  /// The flow's budget scales with the increment asked: an REV asked a strain increment from
  /// its committed state whose largest component (|dgamma_ij|, |dkappa_j| times the mean
  /// diameter) is delta flows round(flow_iterations min(1, delta / flow_strain)) evaluations,
  /// so that at its committed kinematics it answers its committed state, and a smaller step
  /// flows less (a flow per unit of strain, as a viscous REV's). >= 0; 0: always
  /// flow_iterations.
  double flow_strain = 0;
  /// With flow_iterations (P and T, descent): every REV that is not a Newton equilibrium is a
  /// continuous, deterministic function of the kinematics for the rest of the increment, so
  /// that the macro Newton does not see it jump between states from one iterate to the next
  /// (docs/method.md 6.4):
  /// - an REV that Newton (warm start, predictor, relaxed state, substeps) cannot take flows at
  ///   once, without the relaxation (no quasi-static states are searched);
  /// - once it has flowed or been accepted quasi-static in the increment (the latch of the
  ///   search memory), or if its committed state flows, every later evaluation of the
  ///   increment is the flow from the predictor alone: each REV changes branch at most once
  ///   per increment;
  /// - a flowing REV's tangent is the flow's own, by forward differences (strain_step) of
  ///   flows of the same budget;
  /// - at a commit, a flowing state acceptable as quasi-static (quasi_static_tolerance,
  ///   stable) is committed as a quasi-static equilibrium with its condensed tangent.
  bool steady_flow = false;
  /// Relaxation = descent: a descent that comes to rest on a saddle (forces within the
  /// quasi-static or Newton tolerance, smallest pivot ratio < -1e-5) is moved off it by 1e-3
  /// mean diameters along its unstable mode (micro::StaticEquilibrium::leave_saddle) and
  /// descends again, at most this many times, >= 0.
  int max_saddle_escapes = 2;
  /// A relaxed state whose residual (largest |F|, |M|/l over the free dofs) is at most this
  /// fraction of the larger of its mean contact force and the consolidated state's, which is
  /// stable to round-off (smallest pivot ratio >= -1e-5), and which Newton cannot polish, is
  /// accepted as it is, with the condensed tangent of that state. Its
  /// stress then differs from an exact equilibrium's by about this fraction of the stress the
  /// REV carried when it was cut (docs/method.md 6.4). 0: never.
  double quasi_static_tolerance = 0;
  /// D: when Newton fails, try the continuation (and Newton without the move limit) before the
  /// dynamics, and again on the dynamics' end state if Newton cannot polish it.
  bool relaxed_fallback = true;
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
  std::int64_t steps = 0;                    ///< DEM steps of this evaluation (tangent included)
  double unbalanced_force_ratio = 0;         ///< at the end of the relaxation of the trial state
  bool converged = false;                    ///< the trial state relaxed below the tolerance
  RevSolvePath path = RevSolvePath::dynamic; ///< how the equilibrium was found
  bool fallback = false;      ///< the first Newton failed and another path took over (or none did)
  int newton_iterations = 0;  ///< all Newton iterations of this evaluation (polish included)
  int zero_modes = 0;         ///< regularized zero-stiffness dofs (rattlers) at the equilibrium
  double newton_residual = 0; ///< Newton's residual ratio at its end (docs/method.md section 6)
  bool condensed_tangent = false; ///< the tangent is the condensed one (else finite differences)
  int substeps = 1;               ///< P and T: the substeps Newton needed
  bool reused_relaxed = false;    ///< Newton from the last relaxed state took it (reuse_relaxed)
  bool warm_started = false;      ///< Newton from the last trial equilibrium took it (warm_start)
  int saddle_escapes = 0;         ///< descents moved off a saddle (max_saddle_escapes)
  /// The last static solve: converged, and the smallest / largest pivot of the symmetric part
  /// of its reduced stiffness (negative: unstable).
  bool newton_converged = false;
  /// The equilibrium is a relaxed state within quasi_static_tolerance that Newton could not
  /// polish (newton_residual is its residual).
  bool quasi_static = false;
  /// The REV flows (flow_iterations): the state is not an equilibrium, converged is false, and
  /// the tangent is that of the last accepted equilibrium.
  bool flowing = false;
  double min_pivot_ratio = 0;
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

  /// The committed state (grains and kinematics), for checkpoints. What the constructor
  /// derives from the source (membership, boundary, constraints) is not written: load() goes
  /// into an REV constructed from the same source, basis and parameters.
  void save(std::ostream& os) const;
  /// Restores what save() wrote and drops any trial state. Throws std::runtime_error if the
  /// state does not fit this REV (another grain count).
  void load(std::istream& is);

  /// For evaluating this point in another process, in an REV constructed from the same
  /// source, basis and parameters (FE2's balance of ranks): what evaluate() reads (the committed
  /// state and the search memory) and what it leaves (the trial state, its response and the
  /// search memory). load_evaluation_input() there, evaluate(), save_evaluation_output(), and
  /// load_evaluation_output() here leave this point as evaluate() here would, bit for bit.
  /// Throws std::runtime_error on data that do not fit this REV.
  void save_evaluation_input(std::ostream& os) const;
  void load_evaluation_input(std::istream& is);
  void save_evaluation_output(std::ostream& os) const;
  void load_evaluation_output(std::istream& is);

  /// What evaluate() remembers of the increment beside the trial state, and starts from: the
  /// last relaxed state (reuse_relaxed) and the last Newton equilibrium (warm_start). FE2
  /// restores it where an evaluation failed, so that a failed evaluation leaves no trace
  /// whichever points it reached.
  struct SearchMemory {
    Eigen::VectorXd relaxed_q, warm_q;
    CosseratKinematics relaxed_kinematics, warm_kinematics;
    bool relaxed_valid = false, warm_valid = false;
    bool flow_latched = false; ///< steady_flow: the REV has flowed in this increment
  };
  SearchMemory search_memory() const {
    return {relaxed_q_,     warm_q_,     relaxed_kinematics_, warm_kinematics_,
            relaxed_valid_, warm_valid_, flow_latched_};
  }
  void set_search_memory(const SearchMemory& m);
  /// The response of the last evaluate().
  const RevMaterialResponse& response() const { return response_; }

  /// (T11, T12, T21, T22, m1, m2) of an average: the rows of the tangent.
  static Eigen::Matrix<double, 6, 1> components(const RevResult& r);

  int members() const { return committed_.size(); }
  RevBoundary boundary() const { return params_.boundary; }
  /// P: the pairs of boundary particles that share their fluctuations (REV grain ids).
  const std::vector<std::pair<int, int>>& periodic_pairs() const { return pairs_; }
  /// How well the trial state (after evaluate) satisfies its boundary constraints: the largest
  /// |sum a q - b| / max(1, |b|) (micro::DofConstraints::violation) [m, rad].
  double constraint_violation() const;
  int boundary_particles() const { return static_cast<int>(boundary_.size()); }
  /// The REV grain ids of the boundary particles.
  const std::vector<int>& boundary_ids() const { return boundary_; }
  double mean_diameter() const { return mean_diameter_; }
  /// The largest component of the increment from the committed kinematics to k: |dgamma_ij|
  /// and |dkappa_j| times the mean diameter (flow_strain, and FE2's Max strain increment).
  double strain_increment(const CosseratKinematics& k) const;
  const CosseratKinematics& committed_kinematics() const { return committed_kinematics_; }
  const micro::Sample& committed_state() const { return committed_; }
  const micro::Sample& trial_state() const { return trial_; }
  const RevMaterialParameters& parameters() const { return params_; }

  /// For a dynamics of this REV's grains (rev_flow.h), with solver newton: its boundary
  /// constraints (closed; dofs x, y, theta per REV grain), their right-hand sides for the
  /// kinematics k, and the averages of any state `s` of its grains (its stress definition,
  /// from the reactions -f of the boundary particles).
  const micro::DofConstraints& constraints() const { return constraints_; }
  Eigen::VectorXd constraint_values(const CosseratKinematics& k) const;
  RevResult average_of(const micro::Sample& s) const { return average(s); }

private:
  /// Drives `s` (at kinematics `from`) to `to` and relaxes it; returns the steps taken.
  std::int64_t drive(micro::Sample& s, const CosseratKinematics& from, const CosseratKinematics& to,
                     double& unbalanced, bool& converged) const;
  /// Newton for the kinematics `to` from the configuration q (in: predictor, out: iterate);
  /// true if the result is usable (converged, stable, within max_grain_move).
  bool newton(Eigen::VectorXd& q, const CosseratKinematics& to, micro::StaticEquilibrium& solver,
              micro::StaticSolverReport& report) const;
  /// Builds constraints_, constraint_offsets_ and constraint_rates_ for params_.boundary.
  void build_constraints();
  /// Moves q by the affine motion of the increment from `from` to `to`.
  void predict(Eigen::VectorXd& q, const CosseratKinematics& from,
               const CosseratKinematics& to) const;
  void apply(micro::Sample& s, const Eigen::VectorXd& q) const;
  RevResult average(const micro::Sample& s) const;
  /// rim_half: the correction of <T> for the contacts between boundary particles, -(1/2V_R)
  /// sum f_on_i (x_j - x_i).
  Eigen::Matrix2d rim_correction(const micro::Sample& s, double volume) const;
  /// steady_flow, at a commit: a flowing trial state acceptable as quasi-static becomes a
  /// quasi-static equilibrium with its condensed tangent.
  void settle_flow();
  /// The tangent of the response by forward differences (strain_step; the curvature's over
  /// the mean diameter) about the trial state at k: solve(perturbed, s) takes s, a copy of the
  /// trial state, to the state at the perturbed kinematics.
  template <typename Solve>
  void forward_differences(const CosseratKinematics& k, const Solve& solve);
  /// The condensed tangent at the converged (or linearized) state of `solver`, which is `s`.
  Eigen::Matrix<double, 6, 6> condensed_tangent(const micro::StaticEquilibrium& solver,
                                                const micro::Sample& s) const;

  RevMaterialParameters params_;
  micro::Sample committed_, trial_;
  CosseratKinematics committed_kinematics_, trial_kinematics_;
  bool has_trial_ = false;
  /// The trial (committed) state is an equilibrium the static solver accepted (Newton-converged
  /// and stable, or quasi-static), and which: evaluate() at the committed kinematics returns
  /// the committed state itself (saved with it).
  bool trial_equilibrium_ = false, committed_equilibrium_ = false;
  bool trial_quasi_static_ = false, committed_quasi_static_ = false;
  /// The trial (committed) state flows (response.flowing): its next increment skips the static
  /// chain but Newton from the predictor (docs/method.md 6.4, item 4). Saved with the state.
  bool trial_flowing_ = false, committed_flowing_ = false;
  /// The condensed tangent of the trial (committed) state if it is an accepted equilibrium, the
  /// tangent it answered with if it flows (that of the last equilibrium); NaN if none was
  /// computed (a flowing REV then condenses the committed equilibrium's, and has none if it has
  /// accepted no equilibrium yet: it fails). Saved with the state.
  Eigen::Matrix<double, 6, 6> trial_tangent_ =
      Eigen::Matrix<double, 6, 6>::Constant(std::numeric_limits<double>::quiet_NaN());
  Eigen::Matrix<double, 6, 6> committed_tangent_ = trial_tangent_;
  /// The last relaxed trial state since the last commit or revert, and its kinematics
  /// (reuse_relaxed).
  Eigen::VectorXd relaxed_q_;
  CosseratKinematics relaxed_kinematics_;
  bool relaxed_valid_ = false;
  /// The last trial state of the increment if it is a Newton equilibrium, and its kinematics
  /// (warm_start).
  Eigen::VectorXd warm_q_;
  CosseratKinematics warm_kinematics_;
  bool warm_valid_ = false;
  /// steady_flow: the REV has flowed in this increment and flows to its end.
  bool flow_latched_ = false;
  std::vector<int> boundary_;      ///< REV-sample ids of the boundary particles
  std::vector<char> on_boundary_;  ///< per REV grain: is a boundary particle
  std::vector<Vec2> boundary_ref_; ///< their X^p: source centre relative to the basis grain
  std::vector<char> at_wall_;      ///< per boundary particle: it touched a wall of the source
  Vec2 origin_{0, 0};              ///< the basis grain's source centre (REV frame origin)
  double radius_ = 0;
  double mean_diameter_ = 0;
  double reference_force_ = 0; ///< the mean contact force of the state the REV was cut in [N/m]
  RevMaterialResponse response_;
  // The static solver's view of the REV: contact law at rest, boundary constraints and their
  // derivatives d b / d(gamma11, gamma12, gamma21, gamma22, kappa1, kappa2): b = offsets +
  // rates (gamma11, gamma12, gamma21, gamma22, kappa1, kappa2).
  micro::StaticContacts contacts_;
  micro::DofConstraints constraints_;
  Eigen::VectorXd constraint_offsets_;
  Eigen::MatrixXd constraint_rates_;
  std::vector<std::pair<int, int>> pairs_; ///< P: paired boundary particles (REV grain ids)
};

} // namespace cosmic::coupling
