#pragma once
/// @file integrator.h
/// Time integration of second-order ODEs x'' = a(x, x') for a set of scalar degrees of freedom.
///
/// The state stores scaled derivatives r_k = dt^k / k! * d^k x / dt^k, k = 0..5 (Nordsieck form),
/// so that the position is r_0 and the velocity r_1 / dt for both schemes:
/// - gear5: 5th-order Gear predictor–corrector (6 values), corrector coefficients
///   3/16, 251/360, 1, 11/18, 1/6, 1/60 (the set for velocity-dependent forces);
/// - verlet: velocity Verlet (uses r_0..r_2; forces see the half-step velocity).
/// One step is predict(); evaluate accelerations at the predicted state; correct().

#include <array>
#include <vector>

namespace cosmic::micro {

enum class IntegratorType { gear5, verlet };

struct DofState {
  std::array<std::vector<double>, 6> r; ///< r[k][d], k = derivative order, d = dof

  void resize(std::size_t n) {
    for (auto& v : r)
      v.assign(n, 0.0);
  }
  std::size_t size() const { return r[0].size(); }
};

/// Advances r to the predicted state at t + dt.
void predict(IntegratorType type, DofState& s);

/// Corrects the predicted state with the accelerations a (one per dof) evaluated there.
/// Dofs with skip[d] != 0 (kinematically controlled) are left as predicted.
void correct(IntegratorType type, DofState& s, const double* a, double dt,
             const unsigned char* skip = nullptr);

} // namespace cosmic::micro
