#pragma once
/**
 * @file
 * The distributed Cosserat finite-element model: FESystem(FE_Q(p)^2, FE_Q(q)) for
 * (u1, u2, phi) on a parallel::distributed::Triangulation, PETSc matrices and vectors,
 * residual and tangent from a ConstitutiveModel, Newton-Raphson for one load step.
 *
 * Weak form (docs/method.md §4):
 * R_i = int (T : dgamma_i + m . dkappa_i) - int (b . du_i + c dphi_i)
 *       - int_boundary (t . du_i + mbar dphi_i), with dgamma_i = grad du_i + eps dphi_i,
 * dkappa_i = grad dphi_i. The load stepping lives in load_stepping.h.
 */
#include "cosmic/macro/constitutive_model.h"
#include "cosmic/macro/parameters.h"
#include "cosmic/macro/scenario.h"

#include <array>
#include <deal.II/base/conditional_ostream.h>
#include <deal.II/base/function.h>
#include <deal.II/base/index_set.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/base/timer.h>
#include <deal.II/distributed/tria.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/fe/fe_system.h>
#include <deal.II/fe/mapping_q.h>
#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/petsc_sparse_matrix.h>
#include <deal.II/lac/petsc_vector.h>
#include <memory>
#include <string>
#include <vector>

namespace cosmic::macro {

/// Outcome of the Newton iteration of one load step.
struct NewtonResult {
  bool converged = false;
  unsigned int iterations = 0;        ///< number of tangent solves
  unsigned int linear_iterations = 0; ///< Krylov iterations summed over the step
  double initial_residual = 0;
  double final_residual = 0;
  unsigned int line_search_cuts = 0;    ///< halvings of corrections, summed over the step
  unsigned int limited_corrections = 0; ///< scaled down by NewtonParameters::max_correction_ratio
  bool extrapolated = false; ///< started from the extrapolated predictor (NewtonParameters)
  bool stalled = false;      ///< accepted by the stall rule (NewtonParameters::stall_residual)
  /// Unilateral supports released or held again in the step (Scenario::unilateral_supports).
  unsigned int support_changes = 0;
  std::vector<double> residuals; ///< |R_k| of every iteration k (the rate is visible)
  std::string failure;           ///< why it did not converge (empty if converged)
};

/// Wall-clock seconds (this rank) spent in each phase, summed over the life of the problem.
struct PhaseTimes {
  double setup = 0, constitutive = 0, assembly = 0, solve = 0;
};

class CosseratProblem {
public:
  CosseratProblem(MPI_Comm comm, const Scenario& scenario, ConstitutiveModel& model,
                  const FiniteElementParameters& fe, const NewtonParameters& newton,
                  const LinearSolverParameters& solver, unsigned int global_refinements = 0,
                  bool verbose = true);
  ~CosseratProblem();

  /// Mesh, DoFs, matrix, quadrature-point numbering; initialises the model's history.
  void setup();

  /// Newton iteration for load factor @p t, starting from the last accepted solution.
  /// Does not commit the model's history: call accept_step() or reject_step() after it.
  NewtonResult solve_step(double t);
  /// The last solve_step converged: commit the history, keep the solution.
  void accept_step();
  /// The last solve_step failed: revert the history and the solution.
  void reject_step();

  /// Sum of the nodal reaction forces (the unconstrained residual) over the DoFs of
  /// @p component on boundary @p id, i.e. the force the support exerts on the body [N/m].
  double boundary_reaction(dealii::types::boundary_id id, unsigned int component) const;

  /// L2 norms of the error against @p exact (3 components: u1, u2, phi), as
  /// {|u - u_exact|, |phi - phi_exact|}; also L2 norms of the exact field if requested.
  std::pair<double, double> l2_errors(const dealii::Function<2>& exact,
                                      std::pair<double, double>* exact_norms = nullptr) const;

  /// Assembles residual and tangent at the current solution without solving (benchmarks).
  /// Returns false on a constitutive failure.
  bool assemble(bool with_matrix);
  /// Solves the current linear system once (benchmarks); returns Krylov iterations.
  unsigned int solve_linear_system();

  /// The converged solution at the locally owned DoFs as {x, y, component, value} records
  /// (x, y: the DoF's support point): independent of the partition, for checkpoints.
  std::vector<std::array<double, 4>> owned_nodal_values() const;
  /// Makes `records` (of every DoF, written on any number of ranks) the converged solution, at
  /// load factor @p load_factor (the start of the next step's rates).
  /// Throws std::runtime_error naming the DoF if a locally owned one has no record.
  void set_nodal_values(const std::vector<std::array<double, 4>>& records, double load_factor);
  /// The last accepted step's increment of the solution, as records like owned_nodal_values(),
  /// and its increment of the load factor (0: none yet): what the extrapolated predictor
  /// (NewtonParameters::extrapolate) starts the next step from. For checkpoints.
  std::vector<std::array<double, 4>> owned_step_increment() const;
  double step_load_increment() const { return previous_load_increment_; }
  /// Restores both (after set_nodal_values(), which clears them).
  void set_step_increment(const std::vector<std::array<double, 4>>& records, double load_increment);

  /// The scenario's unilateral supports (Scenario::unilateral_supports).
  const std::vector<UnilateralSupport>& unilateral_supports() const { return supports_; }
  /// The force each support exerts on the body at the last assembly, for the locally owned
  /// DoFs: f_int - f_ext, plus the nodal loads (Scenario::nodal_loads) [N/m].
  double support_force(dealii::types::global_dof_index dof) const;
  /// The unilateral supports off their wall in the last accepted step, the same set on every
  /// rank.
  const ReleasedSupports& released_supports() const { return committed_released_; }
  /// The same as {x, y, component, 1} records of the locally owned DoFs, for checkpoints.
  std::vector<std::array<double, 4>> owned_released_records() const;
  /// Makes the DoFs of `records` (written on any number of ranks) the released supports of the
  /// accepted state; every other support is held. Collective.
  void set_released_records(const std::vector<std::array<double, 4>>& records);

  /// The viscous regularization's stress T_v (NewtonParameters::viscosity) at the last
  /// assembly: its volume average (fixed by the boundary's motion: -eta e2 x e2 for the platens'
  /// compression) and its root mean square sqrt(<|T_v|^2>), which grows where the deformation
  /// concentrates [Pa]; zero without it. Collective.
  struct ViscousStress {
    dealii::Tensor<2, 2> mean;
    double rms = 0;
  };
  ViscousStress viscous_stress() const;
  /// eta / dt of the step solved last [Pa]: the viscous regularization adds it times the identity
  /// to the tangent dT/dgamma (and eta l^2 / dt to dm/dkappa); zero without it.
  double viscous_modulus() const { return viscous_modulus_; }
  const RegularizationParameters& regularization() const { return regularization_; }

  /// Adds the elastic Cosserat regularization (RegularizationParameters) to the model's
  /// response from the next assembly on; before setup() or between steps.
  void set_regularization(const RegularizationParameters& r) { regularization_ = r; }
  /// RMS over the specimen of the regularization's skew stress mu_r (gamma - gamma^T) at the
  /// last assembly [Pa]; zero without it. Collective.
  double regularization_rms() const;

  const dealii::DoFHandler<2>& dof_handler() const { return dof_handler_; }
  const dealii::parallel::distributed::Triangulation<2>& triangulation() const { return tria_; }
  const dealii::FESystem<2>& fe() const { return fe_; }
  const dealii::Mapping<2>& mapping() const { return mapping_; }
  /// Current solution, with ghost entries (locally relevant).
  const dealii::PETScWrappers::MPI::Vector& solution() const { return solution_ghosted_; }
  MPI_Comm communicator() const { return comm_; }
  dealii::types::global_dof_index n_dofs() const { return dof_handler_.n_dofs(); }
  PhaseTimes phase_times() const;
  /// Prints the TimerOutput table (rank 0).
  void print_timing_summary() const { timer_.print_summary(); }
  dealii::ConditionalOStream& pcout() { return pcout_; }

  /// Quadrature data of the last evaluation, for output: index range of the points of a
  /// locally owned cell is [first_point(cell), first_point(cell) + n_q_points()).
  const ConstitutiveInputs& point_inputs() const { return inputs_; }
  const ConstitutiveOutputs& point_outputs() const { return outputs_; }
  std::size_t first_point(unsigned int active_cell_index) const {
    return first_point_[active_cell_index];
  }
  unsigned int n_q_points() const { return quadrature_.size(); }
  const dealii::Quadrature<2>& quadrature() const { return quadrature_; }

private:
  void make_constraints(double t);
  void make_sparsity_pattern();
  /// After a converged Newton iterate: releases the held unilateral supports whose wall pulls
  /// on the body and holds the released ones the body passes through (unilateral_supports.cc).
  /// Returns the number of changes, the same on every rank. Collective.
  unsigned int update_supports();
  void make_increment_constraints();
  /// gamma and kappa of solution_ghosted_ at every locally owned quadrature point.
  void interpolate_kinematics(std::vector<dealii::Tensor<2, 2>>& strain,
                              std::vector<dealii::Tensor<1, 2>>& curvature);
  bool evaluate_model(std::string& failure);
  void assemble_system(bool with_matrix, const dealii::AffineConstraints<double>& constraints);
  unsigned int solve_linear_system(const dealii::AffineConstraints<double>& constraints);
  /// After the constant start of the step to t has been evaluated (|R| = r0): moves to the
  /// extrapolated start (NewtonParameters::extrapolate) and keeps it, with its system
  /// assembled, |R| in r and the norm of its change of the solution in change, if the model
  /// answers it with |R| < r0. Otherwise reverts the model and the solution to the converged
  /// state and returns false: the constant start's system must be assembled again.
  bool try_extrapolated_start(double t, double r0, double& r, double& change);
  std::vector<std::array<double, 4>>
  owned_records(const dealii::PETScWrappers::MPI::Vector& v) const;
  void assign_records(const std::vector<std::array<double, 4>>& records,
                      dealii::PETScWrappers::MPI::Vector& v) const;

  MPI_Comm comm_;
  const Scenario& scenario_;
  ConstitutiveModel& model_;
  NewtonParameters newton_;
  LinearSolverParameters solver_;
  unsigned int global_refinements_;
  dealii::ConditionalOStream pcout_;
  bool verbose_;

  dealii::parallel::distributed::Triangulation<2> tria_;
  dealii::FESystem<2> fe_;
  dealii::MappingQ<2> mapping_;
  dealii::QGauss<2> quadrature_;
  dealii::QGauss<1> face_quadrature_;
  dealii::DoFHandler<2> dof_handler_;

  dealii::IndexSet owned_, relevant_;
  std::vector<UnilateralSupport> supports_;
  ReleasedSupports released_;                          ///< in the step being solved
  ReleasedSupports committed_released_;                ///< in the last accepted step
  dealii::AffineConstraints<double> constraints_;      ///< with the boundary values of t
  dealii::AffineConstraints<double> zero_constraints_; ///< same DoFs, homogeneous
  /// Same DoFs, inhomogeneity = boundary value of t minus the converged solution: the
  /// first Newton correction of a step spreads the new boundary values through the tangent.
  dealii::AffineConstraints<double> increment_constraints_;

  dealii::PETScWrappers::MPI::SparseMatrix tangent_;
  dealii::PETScWrappers::MPI::Vector residual_;               ///< -R, the Newton right-hand side
  dealii::PETScWrappers::MPI::Vector unconstrained_residual_; ///< f_int - f_ext, all DoFs
  dealii::PETScWrappers::MPI::Vector solution_;               ///< owned
  dealii::PETScWrappers::MPI::Vector solution_ghosted_;
  dealii::PETScWrappers::MPI::Vector converged_solution_; ///< owned, last accepted
  dealii::PETScWrappers::MPI::Vector increment_;          ///< owned
  /// The last accepted step's change of the solution (owned) and of the load factor (0: none).
  dealii::PETScWrappers::MPI::Vector previous_increment_;
  double previous_load_increment_ = 0;

  double current_load_ = 0;   ///< load factor of the step being solved
  double converged_load_ = 0; ///< load factor of the last accepted step
  /// Viscous regularization of the step being solved: stress eta/dt (gamma - gamma_n), couple
  /// stress eta l^2/dt (kappa - kappa_n), with the kinematics of the last accepted step.
  double viscous_modulus_ = 0; ///< eta / dt [Pa]
  std::vector<dealii::Tensor<2, 2>> committed_strain_;
  std::vector<dealii::Tensor<1, 2>> committed_curvature_;
  dealii::Tensor<2, 2> viscous_integral_; ///< of the last assembly, this rank [N]
  double viscous_square_integral_ = 0;    ///< of |T_v|^2, this rank
  RegularizationParameters regularization_;
  double regularization_square_integral_ = 0; ///< of |mu_r (gamma - gamma^T)|^2, this rank
  double assembled_area_ = 0;                 ///< this rank [m^2]
  std::vector<std::size_t> first_point_;      ///< by active cell index
  ConstitutiveInputs inputs_;
  ConstitutiveOutputs outputs_;
  mutable dealii::TimerOutput timer_;
};

} // namespace cosmic::macro
