#pragma once
/**
 * @file
 * Parameter groups of the macro model, step-44 style: each a small struct with
 * declare_parameters / parse_parameters, declared inside its own subsection.
 * Units: SI (m, Pa, N/m for forces per unit thickness; plane strain, unit thickness).
 */
#include <deal.II/base/parameter_handler.h>
#include <string>

namespace cosmic::macro {

/// `subsection Finite element`: polynomial degrees of the FESystem(FE_Q(p)^2, FE_Q(q)).
struct FiniteElementParameters {
  unsigned int displacement_degree = 2;
  unsigned int rotation_degree = 1;
  static void declare_parameters(dealii::ParameterHandler& prm);
  void parse_parameters(dealii::ParameterHandler& prm);
};

/// `subsection Newton`: convergence of the Newton-Raphson iteration of one load step.
struct NewtonParameters {
  unsigned int max_iterations = 15;
  double residual_tolerance = 1e-8;   ///< |R_k| <= tol |R_0| ...
  double absolute_residual = 1e-14;   ///< ... or |R_k| <= this
  double increment_tolerance = 1e-6;  ///< and |du_k| <= tol |Delta u of the step|
  double linear_tolerance = 1e-9;     ///< |R_k| <= this |R_0| alone is enough ("linear step")
  double divergence_factor = 1e4;     ///< |R_k| > this |R_0| means divergence
  unsigned int line_search_steps = 6; ///< halvings of a correction that raises |R| (0: none)
  /// If no halving lowers |R|: take the whole correction (true) instead of the smallest.
  bool line_search_full_fallback = false;
  double stall_residual = 0; ///< a stalled iteration with |R_k| <= this is accepted
  /// A stalled iteration above stall_residual, or the last one, goes back (once per step) to
  /// the best iterate of the step if that was within stall_residual, and accepts it there if
  /// it still is (the REVs evaluated again at it).
  bool stall_to_best = false;
  /// A correction after the first of a step is scaled down to at most this times the first
  /// one's norm before the line search (a trust region); 0: never.
  double max_correction_ratio = 0;
  /// A step whose |R| has not fallen below |R_0| / 2 in this many iterations fails (and is cut
  /// back) at once; 0: only max_iterations ends it.
  unsigned int progress_iterations = 0;
  /// Viscous regularization of the step (docs/macro.md): T += eta dgamma/dt,
  /// m += eta l^2 dkappa/dt over the step, t = load factor times the scenario's strain scale.
  double viscosity = 0;      ///< eta [Pa]; 0: none
  double viscous_length = 0; ///< l [m]
  /// The first iterate of a step: the last accepted solution (false), or that plus the last
  /// accepted step's increment scaled to this step's (true; docs/macro.md).
  bool extrapolate = false;
  static void declare_parameters(dealii::ParameterHandler& prm);
  void parse_parameters(dealii::ParameterHandler& prm);
};

/// `subsection Regularization`: an elastic Cosserat coupling added to any model's response
/// (docs/macro.md, "The Cosserat regularization"): T += mu_r (gamma - gamma^T), m += B_r kappa.
/// It vanishes where the micro-rotation follows the continuum rotation and the curvature is
/// zero, so a homogeneous deformation does not feel it; in a band it spreads the rotation's
/// gradient over a length of the order of sqrt((B + B_r) / mu_r), B the model's own bending
/// modulus, where the mesh resolves that length (docs/fe2.md, "A Cosserat regularization").
struct RegularizationParameters {
  double couple_modulus = 0;  ///< mu_r [Pa]; 0: none
  double bending_modulus = 0; ///< B_r [N]; 0: none
  bool active() const { return couple_modulus > 0 || bending_modulus > 0; }
  static void declare_parameters(dealii::ParameterHandler& prm);
  void parse_parameters(dealii::ParameterHandler& prm);
};

/// `subsection Linear solver`.
struct LinearSolverParameters {
  /// direct (sequential MUMPS on every rank) | distributed direct (MUMPS over the ranks) | cg |
  /// gmres (both with BoomerAMG)
  std::string type = "direct";
  double relative_tolerance = 1e-11;
  unsigned int max_iterations = 5000;
  double amg_strong_threshold = 0.7;
  unsigned int amg_aggressive_levels = 1;
  bool symmetric = true; ///< the tangent is symmetric (MUMPS LDL^T, AMG symmetric smoother)
  static void declare_parameters(dealii::ParameterHandler& prm);
  void parse_parameters(dealii::ParameterHandler& prm);
};

/// `subsection Load stepping`.
struct LoadSteppingParameters {
  unsigned int n_steps = 10;
  unsigned int max_cutbacks = 8; ///< halvings of one step before the run is abandoned
  /// A stagnating load path stops the run: after max_small_steps accepted steps in a row
  /// whose increment is below small_increment times the nominal one (0: never).
  double small_increment = 0.05;
  unsigned int max_small_steps = 0;
  static void declare_parameters(dealii::ParameterHandler& prm);
  void parse_parameters(dealii::ParameterHandler& prm);
};

/// `subsection Output`.
struct OutputParameters {
  std::string directory = "output";
  bool overwrite = false;
  unsigned int vtu_interval = 1; ///< write ParaView files every this many steps (0: never)
  static void declare_parameters(dealii::ParameterHandler& prm);
  void parse_parameters(dealii::ParameterHandler& prm);
};

} // namespace cosmic::macro
