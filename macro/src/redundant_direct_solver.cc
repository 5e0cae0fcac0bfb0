#include "redundant_direct_solver.h"

#include <petscksp.h>
#include <stdexcept>
#include <string>

namespace cosmic::macro {
namespace {
void check(PetscErrorCode ierr, const char* call) {
  if (ierr != 0)
    throw std::runtime_error(std::string("PETSc ") + call + " failed with error code " +
                             std::to_string(static_cast<int>(ierr)));
}

/// Destroys the KSP however the solve ends.
struct KspHandle {
  KSP ksp = nullptr;
  ~KspHandle() {
    if (ksp)
      KSPDestroy(&ksp);
  }
};
} // namespace

void solve_redundant_direct(const dealii::PETScWrappers::MPI::SparseMatrix& A,
                            dealii::PETScWrappers::MPI::Vector& x,
                            const dealii::PETScWrappers::MPI::Vector& b, bool symmetric) {
  KspHandle h;
  const Mat mat = A;
  check(KSPCreate(A.get_mpi_communicator(), &h.ksp), "KSPCreate");
  check(KSPSetOperators(h.ksp, mat, mat), "KSPSetOperators");
  check(KSPSetType(h.ksp, KSPPREONLY), "KSPSetType");
  PC pc;
  check(KSPGetPC(h.ksp, &pc), "KSPGetPC");
  check(PCSetType(pc, PCREDUNDANT), "PCSetType(redundant)");
  // One copy per rank: each rank's subcommunicator is itself.
  int n_ranks = 1;
  MPI_Comm_size(A.get_mpi_communicator(), &n_ranks);
  check(PCRedundantSetNumber(pc, n_ranks), "PCRedundantSetNumber");
  // The inner solver is chosen before the set-up, which factorizes.
  KSP inner;
  check(PCRedundantGetKSP(pc, &inner), "PCRedundantGetKSP");
  check(KSPSetType(inner, KSPPREONLY), "KSPSetType(inner)");
  PC inner_pc;
  check(KSPGetPC(inner, &inner_pc), "KSPGetPC(inner)");
  check(PCSetType(inner_pc, symmetric ? PCCHOLESKY : PCLU), "PCSetType(factor)");
  check(PCFactorSetMatSolverType(inner_pc, MATSOLVERMUMPS), "PCFactorSetMatSolverType");
  check(KSPSetUp(h.ksp), "KSPSetUp");
  const Vec rhs = b;
  const Vec sol = x;
  check(KSPSolve(h.ksp, rhs, sol), "KSPSolve");
  KSPConvergedReason reason;
  check(KSPGetConvergedReason(h.ksp, &reason), "KSPGetConvergedReason");
  if (reason < 0)
    throw std::runtime_error("the direct solve failed (KSPConvergedReason " +
                             std::to_string(static_cast<int>(reason)) +
                             "): the tangent is singular or the factorization ran out of memory");
}
} // namespace cosmic::macro
