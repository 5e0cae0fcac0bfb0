#include "cosmic/macro/cosserat_problem.h"

#include "redundant_direct_solver.h"

#include <cmath>
#include <deal.II/base/mpi.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/petsc_precondition.h>
#include <deal.II/lac/petsc_solver.h>
#include <deal.II/lac/solver_control.h>
#include <deal.II/lac/sparsity_tools.h>
#include <deal.II/lac/vector.h>
#include <deal.II/numerics/vector_tools.h>

namespace cosmic::macro {

using namespace dealii;

namespace {
const FEValuesExtractors::Vector displacement(0);
const FEValuesExtractors::Scalar rotation(2);

/// gamma = grad u + eps phi (eps_12 = 1, eps_21 = -1): the Cosserat strain of docs/method.md §4.
Tensor<2, 2> cosserat_strain(const Tensor<2, 2>& grad_u, double phi) {
  Tensor<2, 2> gamma = grad_u;
  gamma[0][1] += phi;
  gamma[1][0] -= phi;
  return gamma;
}
} // namespace

CosseratProblem::CosseratProblem(MPI_Comm comm, const Scenario& scenario, ConstitutiveModel& model,
                                 const FiniteElementParameters& fe, const NewtonParameters& newton,
                                 const LinearSolverParameters& solver,
                                 unsigned int global_refinements, bool verbose)
    : comm_(comm), scenario_(scenario), model_(model), newton_(newton), solver_(solver),
      global_refinements_(global_refinements),
      pcout_(std::cout, Utilities::MPI::this_mpi_process(comm) == 0 && verbose), verbose_(verbose),
      tria_(comm), fe_(FE_Q<2>(fe.displacement_degree), 2, FE_Q<2>(fe.rotation_degree), 1),
      mapping_(1), quadrature_(std::max(fe.displacement_degree, fe.rotation_degree) + 1),
      face_quadrature_(std::max(fe.displacement_degree, fe.rotation_degree) + 1),
      dof_handler_(tria_), timer_(comm, pcout_, TimerOutput::never, TimerOutput::wall_times) {}

CosseratProblem::~CosseratProblem() {
  dof_handler_.clear();
}

PhaseTimes CosseratProblem::phase_times() const {
  const auto t = timer_.get_summary_data(TimerOutput::total_wall_time);
  auto get = [&](const char* name) { return t.count(name) ? t.at(name) : 0.0; };
  return {get("setup"), get("constitutive model"), get("assembly"), get("linear solve")};
}

void CosseratProblem::setup() {
  TimerOutput::Scope scope(timer_, "setup");
  {
    // The scenario builds and checks a serial coarse mesh; every rank holds the coarse mesh,
    // p4est partitions the refined one.
    Triangulation<2> coarse;
    scenario_.create_mesh(coarse);
    tria_.copy_triangulation(coarse);
  }
  tria_.refine_global(global_refinements_);
  scenario_.refine_mesh(tria_);
  dof_handler_.distribute_dofs(fe_);
  owned_ = dof_handler_.locally_owned_dofs();
  relevant_ = DoFTools::extract_locally_relevant_dofs(dof_handler_);
  scenario_.add_relevant_dofs(dof_handler_, relevant_);
  supports_ = scenario_.unilateral_supports(dof_handler_);
  released_.clear();
  committed_released_.clear();

  make_constraints(0.0);
  make_sparsity_pattern();

  residual_.reinit(owned_, comm_);
  unconstrained_residual_.reinit(owned_, comm_);
  solution_.reinit(owned_, comm_);
  converged_solution_.reinit(owned_, comm_);
  increment_.reinit(owned_, comm_);
  previous_increment_.reinit(owned_, comm_);
  solution_ghosted_.reinit(owned_, relevant_, comm_);

  // Number the quadrature points of the locally owned cells once; the mesh never changes
  // during a run, so the model's history can be stored by this index.
  first_point_.assign(tria_.n_active_cells(), numbers::invalid_unsigned_int);
  std::size_t n_points = 0;
  for (const auto& cell : dof_handler_.active_cell_iterators())
    if (cell->is_locally_owned()) {
      first_point_[cell->active_cell_index()] = n_points;
      n_points += quadrature_.size();
    }
  inputs_.resize(n_points);
  outputs_.resize(n_points);
  committed_strain_.assign(n_points, Tensor<2, 2>());
  committed_curvature_.assign(n_points, Tensor<1, 2>());
  FEValues<2> fe_values(mapping_, fe_, quadrature_, update_quadrature_points);
  for (const auto& cell : dof_handler_.active_cell_iterators())
    if (cell->is_locally_owned()) {
      fe_values.reinit(cell);
      for (unsigned int q = 0; q < quadrature_.size(); ++q)
        inputs_.position[first_point_[cell->active_cell_index()] + q] =
            fe_values.quadrature_point(q);
    }
  model_.initialize(inputs_.position);

  pcout_ << "Mesh: " << tria_.n_global_active_cells() << " cells, " << dof_handler_.n_dofs()
         << " DoFs (Q" << fe_.base_element(0).degree << "^2 / Q" << fe_.base_element(1).degree
         << "), " << Utilities::MPI::n_mpi_processes(comm_) << " MPI rank(s)\n";
}

void CosseratProblem::make_sparsity_pattern() {
  DynamicSparsityPattern dsp(relevant_);
  DoFTools::make_sparsity_pattern(dof_handler_, dsp, zero_constraints_, false);
  SparsityTools::distribute_sparsity_pattern(dsp, owned_, comm_, relevant_);
  tangent_.reinit(owned_, owned_, dsp, comm_);
}

void CosseratProblem::make_constraints(double t) {
  constraints_.clear();
  constraints_.reinit(relevant_);
  DoFTools::make_hanging_node_constraints(dof_handler_, constraints_);
  scenario_.add_dirichlet_constraints(dof_handler_, t, constraints_, released_);
  constraints_.close();

  // Newton corrections keep the boundary values: the same constraints, homogeneous.
  zero_constraints_.clear();
  zero_constraints_.reinit(relevant_);
  for (const auto& line : constraints_.get_lines()) {
    zero_constraints_.add_line(line.index);
    zero_constraints_.add_entries(line.index, line.entries);
  }
  zero_constraints_.close();
}

void CosseratProblem::make_increment_constraints() {
  // For a line u_i = sum_j a_ij u_j + b_i(t), the correction from the converged state
  // u_old obeys du_i = sum_j a_ij du_j + b_i(t) - (u_old_i - sum_j a_ij u_old_j).
  increment_constraints_.clear();
  increment_constraints_.reinit(relevant_);
  for (const auto& line : constraints_.get_lines()) {
    double b = line.inhomogeneity - solution_ghosted_(line.index);
    for (const auto& [j, a] : line.entries)
      b += a * solution_ghosted_(j);
    increment_constraints_.add_line(line.index);
    increment_constraints_.add_entries(line.index, line.entries);
    increment_constraints_.set_inhomogeneity(line.index, b);
  }
  increment_constraints_.close();
}

void CosseratProblem::interpolate_kinematics(std::vector<Tensor<2, 2>>& strain,
                                             std::vector<Tensor<1, 2>>& curvature) {
  TimerOutput::Scope scope(timer_, "assembly");
  FEValues<2> fe_values(mapping_, fe_, quadrature_, update_gradients | update_values);
  std::vector<Tensor<2, 2>> grad_u(quadrature_.size());
  std::vector<Tensor<1, 2>> grad_phi(quadrature_.size());
  std::vector<double> phi(quadrature_.size());
  strain.resize(inputs_.size());
  curvature.resize(inputs_.size());
  for (const auto& cell : dof_handler_.active_cell_iterators())
    if (cell->is_locally_owned()) {
      fe_values.reinit(cell);
      fe_values[displacement].get_function_gradients(solution_ghosted_, grad_u);
      fe_values[rotation].get_function_values(solution_ghosted_, phi);
      fe_values[rotation].get_function_gradients(solution_ghosted_, grad_phi);
      const std::size_t p0 = first_point_[cell->active_cell_index()];
      for (unsigned int q = 0; q < quadrature_.size(); ++q) {
        strain[p0 + q] = cosserat_strain(grad_u[q], phi[q]);
        curvature[p0 + q] = grad_phi[q];
      }
    }
}

bool CosseratProblem::evaluate_model(std::string& failure) {
  interpolate_kinematics(inputs_.strain, inputs_.curvature);
  TimerOutput::Scope scope(timer_, "constitutive model");
  int local_failure = 0;
  try {
    model_.evaluate(inputs_, outputs_);
  } catch (const ConstitutiveFailure& e) {
    local_failure = 1;
    failure = e.what();
  }
  // Every rank must take the same decision, so a failure anywhere is a failure everywhere; the
  // lowest failing rank's message, which names the point, reaches every rank.
  const unsigned int n_ranks = Utilities::MPI::n_mpi_processes(comm_);
  const unsigned int first =
      Utilities::MPI::min(local_failure ? Utilities::MPI::this_mpi_process(comm_) : n_ranks, comm_);
  if (first == n_ranks)
    return true;
  if (n_ranks > 1)
    failure =
        "rank " + std::to_string(first) + ": " + Utilities::MPI::broadcast(comm_, failure, first);
  return false;
}

void CosseratProblem::assemble_system(bool with_matrix,
                                      const AffineConstraints<double>& constraints) {
  TimerOutput::Scope scope(timer_, "assembly");
  if (with_matrix)
    tangent_ = 0;
  residual_ = 0;
  unconstrained_residual_ = 0;
  viscous_integral_ = 0;
  viscous_square_integral_ = 0;
  regularization_square_integral_ = 0;
  assembled_area_ = 0;
  const double eta = viscous_modulus_;
  const double eta_l2 = eta * newton_.viscous_length * newton_.viscous_length;
  const double mu_r = regularization_.couple_modulus;
  const double B_r = regularization_.bending_modulus;

  FEValues<2> fe_values(mapping_, fe_, quadrature_,
                        update_values | update_gradients | update_JxW_values |
                            update_quadrature_points);
  FEFaceValues<2> fe_face_values(mapping_, fe_, face_quadrature_,
                                 update_values | update_quadrature_points | update_normal_vectors |
                                     update_JxW_values);
  const unsigned int n_dofs = fe_.n_dofs_per_cell();
  FullMatrix<double> cell_matrix(n_dofs, n_dofs);
  Vector<double> cell_residual(n_dofs);
  std::vector<types::global_dof_index> dof_indices(n_dofs);

  // Virtual strains of each shape function: dgamma_i = grad du_i + eps dphi_i,
  // dkappa_i = grad dphi_i; S_j, M_j = tangent applied to shape function j.
  std::vector<unsigned int> component(n_dofs);
  for (unsigned int i = 0; i < n_dofs; ++i)
    component[i] = fe_.system_to_component_index(i).first;
  std::vector<Tensor<2, 2>> dgamma(n_dofs), S(n_dofs);
  std::vector<Tensor<1, 2>> dkappa(n_dofs), M(n_dofs);
  std::vector<double> shape(n_dofs);

  const auto loaded = scenario_.loaded_boundaries();
  const bool body = scenario_.has_body_load();
  const double t_load = current_load_;

  for (const auto& cell : dof_handler_.active_cell_iterators()) {
    if (!cell->is_locally_owned())
      continue;
    fe_values.reinit(cell);
    cell_matrix = 0;
    cell_residual = 0;
    const std::size_t p0 = first_point_[cell->active_cell_index()];
    for (unsigned int q = 0; q < quadrature_.size(); ++q) {
      const double JxW = fe_values.JxW(q);
      for (unsigned int i = 0; i < n_dofs; ++i) {
        const Tensor<1, 2> grad = fe_values.shape_grad(i, q);
        shape[i] = fe_values.shape_value(i, q);
        dgamma[i] = 0;
        dkappa[i] = 0;
        if (component[i] < 2) {
          dgamma[i][component[i]] = grad;
        } else {
          dgamma[i][0][1] = shape[i];
          dgamma[i][1][0] = -shape[i];
          dkappa[i] = grad;
        }
      }
      // The model's stresses plus the viscous regularization of the step and the elastic
      // Cosserat regularization (both zero without them).
      const Tensor<2, 2>& gamma = inputs_.strain[p0 + q];
      const Tensor<2, 2> T_viscous = eta * (gamma - committed_strain_[p0 + q]);
      const Tensor<2, 2> T_coupling = mu_r * (gamma - transpose(gamma));
      const Tensor<2, 2> T = outputs_.stress[p0 + q] + T_viscous + T_coupling;
      const Tensor<1, 2> m = outputs_.couple_stress[p0 + q] +
                             eta_l2 * (inputs_.curvature[p0 + q] - committed_curvature_[p0 + q]) +
                             B_r * inputs_.curvature[p0 + q];
      viscous_integral_ += T_viscous * JxW;
      viscous_square_integral_ += T_viscous.norm_square() * JxW;
      regularization_square_integral_ += T_coupling.norm_square() * JxW;
      assembled_area_ += JxW;
      Tensor<1, 2> b;
      double c = 0;
      if (body)
        scenario_.body_load(fe_values.quadrature_point(q), t_load, b, c);
      for (unsigned int i = 0; i < n_dofs; ++i) {
        const double external = component[i] < 2 ? b[component[i]] * shape[i] : c * shape[i];
        cell_residual(i) += (scalar_product(T, dgamma[i]) + m * dkappa[i] - external) * JxW;
      }
      if (!with_matrix)
        continue;
      const Tensor<4, 2>& dT_dg = outputs_.dstress_dstrain[p0 + q];
      const Tensor<3, 2>& dT_dk = outputs_.dstress_dcurvature[p0 + q];
      const Tensor<3, 2>& dm_dg = outputs_.dcouple_dstrain[p0 + q];
      const Tensor<2, 2>& dm_dk = outputs_.dcouple_dcurvature[p0 + q];
      for (unsigned int j = 0; j < n_dofs; ++j) {
        for (unsigned int a = 0; a < 2; ++a)
          for (unsigned int bb = 0; bb < 2; ++bb) {
            double s = dT_dk[a][bb][0] * dkappa[j][0] + dT_dk[a][bb][1] * dkappa[j][1];
            for (unsigned int k = 0; k < 2; ++k)
              for (unsigned int l = 0; l < 2; ++l)
                s += dT_dg[a][bb][k][l] * dgamma[j][k][l];
            S[j][a][bb] = s;
          }
        for (unsigned int a = 0; a < 2; ++a)
          M[j][a] = scalar_product(dm_dg[a], dgamma[j]) + dm_dk[a] * dkappa[j];
      }
      if (eta > 0 || regularization_.active())
        for (unsigned int j = 0; j < n_dofs; ++j) {
          S[j] += eta * dgamma[j] + mu_r * (dgamma[j] - transpose(dgamma[j]));
          M[j] += (eta_l2 + B_r) * dkappa[j];
        }
      for (unsigned int i = 0; i < n_dofs; ++i)
        for (unsigned int j = 0; j < n_dofs; ++j)
          cell_matrix(i, j) += (scalar_product(dgamma[i], S[j]) + dkappa[i] * M[j]) * JxW;
    }

    if (!loaded.empty())
      for (const unsigned int f : cell->face_indices()) {
        if (!cell->face(f)->at_boundary() || !loaded.count(cell->face(f)->boundary_id()))
          continue;
        fe_face_values.reinit(cell, f);
        for (unsigned int q = 0; q < face_quadrature_.size(); ++q) {
          Tensor<1, 2> traction;
          double couple = 0;
          scenario_.boundary_load(cell->face(f)->boundary_id(), fe_face_values.quadrature_point(q),
                                  fe_face_values.normal_vector(q), t_load, traction, couple);
          for (unsigned int i = 0; i < n_dofs; ++i) {
            const double phi_i = fe_face_values.shape_value(i, q);
            const double load = component[i] < 2 ? traction[component[i]] : couple;
            cell_residual(i) -= load * phi_i * fe_face_values.JxW(q);
          }
        }
      }

    cell->get_dof_indices(dof_indices);
    unconstrained_residual_.add(dof_indices, cell_residual);
    // The Newton right-hand side is -R: with inhomogeneous constraints, condensation then
    // gives K_ff du_f = -R_f - K_fc du_c, the correct sign for the prescribed increment du_c.
    cell_residual *= -1.0;
    if (with_matrix)
      constraints.distribute_local_to_global(cell_matrix, cell_residual, dof_indices, tangent_,
                                             residual_);
    else
      constraints.distribute_local_to_global(cell_residual, dof_indices, residual_);
  }
  // Point forces (a unilateral wall's load on the DoF its held supports are tied to), on the
  // rank that owns the DoF; the DoF is never constrained.
  for (const auto& [dof, force] : scenario_.nodal_loads(t_load, released_))
    if (owned_.is_element(dof)) {
      const std::vector<PETScWrappers::MPI::Vector::size_type> index{dof};
      unconstrained_residual_.add(index, std::vector<double>{-force});
      residual_.add(index, std::vector<double>{force});
    }
  if (with_matrix)
    tangent_.compress(VectorOperation::add);
  residual_.compress(VectorOperation::add);
  unconstrained_residual_.compress(VectorOperation::add);
}

bool CosseratProblem::assemble(bool with_matrix) {
  std::string failure;
  if (!evaluate_model(failure))
    return false;
  assemble_system(with_matrix, zero_constraints_);
  return true;
}

unsigned int CosseratProblem::solve_linear_system() {
  return solve_linear_system(zero_constraints_);
}

unsigned int CosseratProblem::solve_linear_system(const AffineConstraints<double>& constraints) {
  TimerOutput::Scope scope(timer_, "linear solve");
  SolverControl control(solver_.max_iterations, solver_.relative_tolerance * residual_.l2_norm());
  increment_ = 0;
  if (solver_.type == "direct") {
    solve_redundant_direct(tangent_, increment_, residual_, solver_.symmetric);
    constraints.distribute(increment_);
    return 1; // one factorization and solve
  }
  if (solver_.type == "distributed direct") {
    PETScWrappers::SparseDirectMUMPS solver(control, comm_);
    solver.set_symmetric_mode(solver_.symmetric);
    solver.solve(tangent_, increment_, residual_);
    constraints.distribute(increment_);
    return 1;
  }
  PETScWrappers::PreconditionBoomerAMG::AdditionalData data;
  data.symmetric_operator = solver_.symmetric;
  data.strong_threshold = solver_.amg_strong_threshold;
  data.aggressive_coarsening_num_levels = solver_.amg_aggressive_levels;
  PETScWrappers::PreconditionBoomerAMG amg(tangent_, data);
  if (solver_.type == "cg") {
    PETScWrappers::SolverCG solver(control, comm_);
    solver.solve(tangent_, increment_, residual_, amg);
  } else {
    PETScWrappers::SolverGMRES solver(control, comm_);
    solver.solve(tangent_, increment_, residual_, amg);
  }
  constraints.distribute(increment_);
  return control.last_step();
}

void CosseratProblem::accept_step() {
  model_.commit();
  committed_released_ = released_;
  previous_increment_ = solution_;
  previous_increment_ -= converged_solution_;
  previous_load_increment_ = current_load_ - converged_load_;
  converged_solution_ = solution_;
  converged_load_ = current_load_;
}

CosseratProblem::ViscousStress CosseratProblem::viscous_stress() const {
  const double area = Utilities::MPI::sum(assembled_area_, comm_);
  ViscousStress v;
  if (!(area > 0))
    return v;
  for (unsigned int i = 0; i < 2; ++i)
    for (unsigned int j = 0; j < 2; ++j)
      v.mean[i][j] = Utilities::MPI::sum(viscous_integral_[i][j], comm_) / area;
  v.rms = std::sqrt(Utilities::MPI::sum(viscous_square_integral_, comm_) / area);
  return v;
}

double CosseratProblem::regularization_rms() const {
  const double area = Utilities::MPI::sum(assembled_area_, comm_);
  return area > 0 ? std::sqrt(Utilities::MPI::sum(regularization_square_integral_, comm_) / area)
                  : 0.0;
}

void CosseratProblem::reject_step() {
  model_.revert();
  if (released_ != committed_released_) {
    released_ = committed_released_;
    make_constraints(current_load_);
    make_sparsity_pattern();
  }
  solution_ = converged_solution_;
  solution_ghosted_ = solution_;
}

double CosseratProblem::boundary_reaction(types::boundary_id id, unsigned int component) const {
  ComponentMask mask(3, false);
  mask.set(component, true);
  const IndexSet dofs = DoFTools::extract_boundary_dofs(dof_handler_, mask, {id});
  double sum = 0;
  for (const auto i : dofs)
    if (owned_.is_element(i))
      sum += unconstrained_residual_(i);
  return Utilities::MPI::sum(sum, comm_);
}

std::pair<double, double> CosseratProblem::l2_errors(const Function<2>& exact,
                                                     std::pair<double, double>* exact_norms) const {
  const QGauss<2> quadrature(fe_.degree + 2);
  const ComponentSelectFunction<2> u_mask(std::make_pair(0u, 2u), 3);
  const ComponentSelectFunction<2> phi_mask(2, 3);
  auto norm = [&](const PETScWrappers::MPI::Vector& v, const ComponentSelectFunction<2>& mask) {
    Vector<float> cellwise(tria_.n_active_cells());
    VectorTools::integrate_difference(mapping_, dof_handler_, v, exact, cellwise, quadrature,
                                      VectorTools::L2_norm, &mask);
    return VectorTools::compute_global_error(tria_, cellwise, VectorTools::L2_norm);
  };
  if (exact_norms) {
    PETScWrappers::MPI::Vector zero(owned_, relevant_, comm_);
    *exact_norms = {norm(zero, u_mask), norm(zero, phi_mask)};
  }
  return {norm(solution_ghosted_, u_mask), norm(solution_ghosted_, phi_mask)};
}

} // namespace cosmic::macro
