#pragma once
/**
 * @file
 * Mesh-convergence study with the manufactured TrigonometricField on the unit square:
 * exact Dirichlet data on the whole boundary, the matching body force and couple, uniform
 * meshes of n, 2n, 4n, ... cells per side. Expected L2 rates for Q2 / Q1: u ~ 3, phi ~ 2.
 */
#include "cosmic/macro/linear_cosserat.h"
#include "cosmic/macro/parameters.h"

#include <deal.II/base/convergence_table.h>
#include <deal.II/base/types.h>
#include <mpi.h>
#include <vector>

namespace cosmic::macro {

struct ConvergenceSettings {
  CosseratElasticConstants law{1.0, 1.0, 0.5, 1.0};
  FiniteElementParameters fe;
  NewtonParameters newton;
  LinearSolverParameters solver;
  unsigned int coarse_cells = 2; ///< cells per side on the coarsest level
  unsigned int levels = 4;
};

struct ConvergenceLevel {
  unsigned int cells_per_side = 0;
  double h = 0;
  dealii::types::global_dof_index dofs = 0;
  double error_u = 0, error_phi = 0;       ///< L2 errors
  double relative_u = 0, relative_phi = 0; ///< divided by the L2 norm of the exact field
  unsigned int newton_iterations = 0;
};

std::vector<ConvergenceLevel>
run_convergence_study(MPI_Comm comm, const ConvergenceSettings& settings, bool verbose = false);

/// Observed order between levels k-1 and k: log(e_{k-1} / e_k) / log(h_{k-1} / h_k).
double observed_rate(const std::vector<ConvergenceLevel>& levels, std::size_t k, bool rotation);

/// Fills a deal.II ConvergenceTable (with reduction rates) from the levels.
void fill_convergence_table(const std::vector<ConvergenceLevel>& levels,
                            dealii::ConvergenceTable& table);

} // namespace cosmic::macro
