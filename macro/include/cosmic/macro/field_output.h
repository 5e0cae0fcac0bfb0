#pragma once
/**
 * @file
 * ParaView output of a CosseratProblem: one .vtu per rank, a .pvtu per step and a .pvd
 * index, all written atomically (temp + rename).
 *
 * Point data: displacement (u1, u2) and rotation phi. Cell data (averages over the cell's
 * quadrature points, weighted by JxW, of the last constitutive evaluation): T_11, T_12,
 * T_21, T_22 (first index = force direction), |T_12 - T_21|, m_1, m_2, |m|, gamma_ij,
 * kappa_j, and the owning MPI rank; and any extra per-point fields of the caller (PointField,
 * e.g. the REV diagnostics of FE2), averaged the same way.
 */
#include "cosmic/macro/cosserat_problem.h"

#include <string>
#include <utility>
#include <vector>

namespace cosmic::macro {

/// A quantity per quadrature point of the rank, in the problem's point order (first_point(cell)
/// + q), written as its JxW-weighted cell average: a 0/1 flag becomes the cell's fraction.
struct PointField {
  std::string name;
  std::vector<double> values;
};

class FieldOutput {
public:
  FieldOutput(std::string directory, std::string basename)
      : directory_(std::move(directory)), basename_(std::move(basename)) {}

  /// Writes the fields of the current (converged) state as step @p step; @p time is the
  /// value shown by ParaView's time control (e.g. the load factor).
  /// Throws std::invalid_argument if an extra field has not one value per point of the rank.
  void write(const CosseratProblem& problem, unsigned int step, double time,
             const std::vector<PointField>& extra = {});

  /// The (time, .pvtu) entries of the .pvd index (rank 0), for checkpoints; restore() puts
  /// them back in a restarted run.
  const std::vector<std::pair<double, std::string>>& records() const { return records_; }
  void restore(std::vector<std::pair<double, std::string>> records) {
    records_ = std::move(records);
  }

private:
  std::string directory_, basename_;
  std::vector<std::pair<double, std::string>> records_;
};

} // namespace cosmic::macro
