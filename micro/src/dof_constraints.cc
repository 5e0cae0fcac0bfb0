#include <cmath>
#include <cosmic/micro/dof_constraints.h>
#include <stdexcept>
#include <string>

namespace cosmic::micro {

int DofConstraints::add(const std::vector<std::pair<int, double>>& terms) {
  const std::string name = "DofConstraints: equation " + std::to_string(rows_.size());
  if (closed_)
    throw std::invalid_argument(name + " added after close()");
  bool nonzero = false;
  for (const auto& [dof, a] : terms) {
    if (dof < 0 || dof >= dofs_)
      throw std::invalid_argument(name + ": dof " + std::to_string(dof) + " out of range [0, " +
                                  std::to_string(dofs_) + ")");
    if (!std::isfinite(a))
      throw std::invalid_argument(name + ": non-finite coefficient");
    nonzero |= a != 0.0;
  }
  if (!nonzero)
    throw std::invalid_argument(name + " has no non-zero coefficient");
  rows_.push_back(terms);
  return static_cast<int>(rows_.size()) - 1;
}

void DofConstraints::close() {
  if (closed_)
    return;
  const int n = dofs_, m = equations();
  // Dense Gauss-Jordan on [A | I]: after it, each pivot dof s of row r reads
  // q_s + sum_{masters} A(r, k) q_k = (E b)_r.
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(m, n), E = Eigen::MatrixXd::Identity(m, m);
  for (int r = 0; r < m; ++r)
    for (const auto& [dof, a] : rows_[r])
      A(r, dof) += a;
  std::vector<int> pivot(m, -1);
  std::vector<char> is_slave(n, 0);
  for (int r = 0; r < m; ++r) {
    Eigen::Index s;
    const double amax = A.row(r).cwiseAbs().maxCoeff(&s);
    const double scale = E.row(r).cwiseAbs().sum();
    // After elimination a dependent row is zero up to round-off of the rows it was reduced by.
    double ref = 0;
    for (const auto& [dof, a] : rows_[r])
      ref = std::max(ref, std::abs(a));
    if (!(amax > 1e-12 * ref * std::max(1.0, scale)))
      throw std::invalid_argument("DofConstraints: equation " + std::to_string(r) +
                                  " depends on the equations before it");
    const double inv = 1.0 / A(r, s);
    A.row(r) *= inv;
    E.row(r) *= inv;
    for (int o = 0; o < m; ++o)
      if (o != r && A(o, s) != 0.0) {
        const double f = A(o, s);
        A.row(o) -= f * A.row(r);
        E.row(o) -= f * E.row(r);
        A(o, s) = 0.0;
      }
    pivot[r] = static_cast<int>(s);
    is_slave[s] = 1;
  }
  masters_.clear();
  std::vector<int> master_index(n, -1);
  for (int k = 0; k < n; ++k)
    if (!is_slave[k]) {
      master_index[k] = static_cast<int>(masters_.size());
      masters_.push_back(k);
    }
  std::vector<Eigen::Triplet<double>> tz, tn;
  for (int k : masters_)
    tz.emplace_back(k, master_index[k], 1.0);
  for (int r = 0; r < m; ++r) {
    const int s = pivot[r];
    for (int k : masters_)
      if (A(r, k) != 0.0)
        tz.emplace_back(s, master_index[k], -A(r, k));
    for (int c = 0; c < m; ++c)
      if (E(r, c) != 0.0)
        tn.emplace_back(s, c, E(r, c));
  }
  Z_.resize(n, static_cast<Eigen::Index>(masters_.size()));
  Z_.setFromTriplets(tz.begin(), tz.end());
  N_.resize(n, m);
  N_.setFromTriplets(tn.begin(), tn.end());
  closed_ = true;
}

Eigen::VectorXd DofConstraints::expand(const Eigen::VectorXd& z, const Eigen::VectorXd& b) const {
  Eigen::VectorXd q = Z_ * z;
  if (N_.cols() > 0)
    q += N_ * b;
  return q;
}

Eigen::VectorXd DofConstraints::masters_of(const Eigen::VectorXd& q) const {
  Eigen::VectorXd z(masters_.size());
  for (std::size_t k = 0; k < masters_.size(); ++k)
    z(static_cast<Eigen::Index>(k)) = q(masters_[k]);
  return z;
}

double DofConstraints::violation(const Eigen::VectorXd& q, const Eigen::VectorXd& b) const {
  double worst = 0;
  for (int r = 0; r < equations(); ++r) {
    double s = -b(r);
    for (const auto& [dof, a] : rows_[r])
      s += a * q(dof);
    worst = std::max(worst, std::abs(s) / std::max(1.0, std::abs(b(r))));
  }
  return worst;
}

} // namespace cosmic::micro
