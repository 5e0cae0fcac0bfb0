#pragma once
/// @file dof_constraints.h
/// Linear equality constraints between the dofs q of a grain assembly (docs/method.md section 6):
///   sum_k a_rk q_k = b_r,  r = 0 .. m-1,
/// with coefficients a fixed when the constraints are built and right-hand sides b supplied at
/// every solve (they carry the drive). Held grains (q_k = b_r), periodic pairs
/// (q_p - q_q = b_r) and mean-value conditions (sum_k w_k q_k = b_r) are all of this form.
///
/// close() eliminates them by Gauss–Jordan elimination, the pivot of each equation being its
/// largest remaining coefficient, into the master–slave form
///   q = Z z + N b,
/// z the master dofs (the dofs that are no pivot). Z is the identity on the masters, N is zero
/// there. A dependent (or contradictory) equation is refused.

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <utility>
#include <vector>

namespace cosmic::micro {

class DofConstraints {
public:
  explicit DofConstraints(int dofs = 0) : dofs_(dofs) {}

  /// Adds sum_k coefficient_k q_dof_k = b_r; returns r. Throws std::invalid_argument for a dof
  /// out of range, an empty or all-zero equation, or after close().
  int add(const std::vector<std::pair<int, double>>& terms);
  /// q_dof = b_r.
  int fix(int dof) { return add({{dof, 1.0}}); }
  /// Eliminates. Throws std::invalid_argument naming the equation if it depends on the others.
  void close();

  int dofs() const { return dofs_; }
  int equations() const { return static_cast<int>(rows_.size()); }
  bool closed() const { return closed_; }
  /// After close(): the master dofs in increasing order, and Z, N of q = Z z + N b.
  const std::vector<int>& masters() const { return masters_; }
  const Eigen::SparseMatrix<double>& Z() const { return Z_; }
  const Eigen::SparseMatrix<double>& N() const { return N_; }
  /// q = Z z + N b.
  Eigen::VectorXd expand(const Eigen::VectorXd& z, const Eigen::VectorXd& b) const;
  /// The master part of q.
  Eigen::VectorXd masters_of(const Eigen::VectorXd& q) const;
  /// max_r |sum_k a_rk q_k - b_r| / max(1, |b_r|): how well q satisfies the equations.
  double violation(const Eigen::VectorXd& q, const Eigen::VectorXd& b) const;

private:
  int dofs_;
  std::vector<std::vector<std::pair<int, double>>> rows_;
  bool closed_ = false;
  std::vector<int> masters_;
  Eigen::SparseMatrix<double> Z_, N_;
};

} // namespace cosmic::micro
