#pragma once
/// The "direct" linear solver of the macro Newton: every rank gathers the whole (small)
/// tangent and factorizes its own copy with sequential MUMPS (PETSc's PCREDUNDANT). MUMPS
/// distributed over the ranks schedules its fronts by the ranks' load at run time, so the
/// round-off of a solve, and with the REVs' thresholds every later step, changed from one run
/// to the next (docs/macro.md, "Linear solvers"); the sequential factorization is the same in
/// every run and on every rank count's copy.
#include <deal.II/lac/petsc_sparse_matrix.h>
#include <deal.II/lac/petsc_vector.h>

namespace cosmic::macro {
/// Solves A x = b; LDL^T if @p symmetric, else LU. Throws std::runtime_error naming the PETSc
/// call or the solver's failure (a singular tangent).
void solve_redundant_direct(const dealii::PETScWrappers::MPI::SparseMatrix& A,
                            dealii::PETScWrappers::MPI::Vector& x,
                            const dealii::PETScWrappers::MPI::Vector& b, bool symmetric);
} // namespace cosmic::macro
