#pragma once
// Shared states of the bounded-flow tests: the periodic REV with the descent, a version of it
// whose every static solve fails, and a committed flowing state.
#include "rev_tangent_expect.h"

#include <cosmic/coupling/rev_material_point.h>
#include <gtest/gtest.h>
#include <sstream>
#include <string>

namespace cosmic::test {

inline coupling::RevMaterialParameters periodic() {
  coupling::RevMaterialParameters p;
  p.boundary = coupling::RevBoundary::periodic;
  p.relaxation = coupling::RevRelaxation::descent;
  return p;
}

/// No static solve can succeed; flow_iterations decides between flowing and failing.
inline coupling::RevMaterialParameters without_static_state(int flow_iterations) {
  coupling::RevMaterialParameters p = periodic();
  p.max_grain_move = 1e-14;
  p.newton.tolerance = 1e-17;
  p.max_substeps = 1;
  p.max_descent_iterations = 5;
  p.flow_iterations = flow_iterations;
  return p;
}

inline coupling::CosseratKinematics scaled(const coupling::CosseratKinematics& k, double f) {
  coupling::CosseratKinematics s = k;
  s.strain *= f;
  s.curvature *= f;
  return s;
}

inline double stress_difference(const coupling::RevMaterialResponse& a,
                                const coupling::RevMaterialResponse& b) {
  return (a.average.stress - b.average.stress).norm() / b.average.stress.norm();
}

/// The committed state of a point that accepted the equilibrium at k1 and then flowed (200
/// evaluations, every static solve failing) at k2, as save() writes it, and that flow's answer.
struct FlowingState {
  std::string saved;
  coupling::RevMaterialResponse response;
};
inline FlowingState flowing_at(const coupling::CosseratKinematics& k1,
                               const coupling::CosseratKinematics& k2) {
  const auto& p = relaxed_packing();
  const Rev5 r = central_rev5();
  coupling::RevMaterialPoint source(p.sample, r.basis, r.radius, periodic());
  EXPECT_TRUE(source.evaluate(k1, true).converged);
  source.commit();
  std::stringstream at_k1;
  source.save(at_k1);
  coupling::RevMaterialPoint forced(p.sample, r.basis, r.radius, without_static_state(200));
  forced.load(at_k1);
  FlowingState f;
  f.response = forced.evaluate(k2, true);
  EXPECT_TRUE(f.response.flowing);
  forced.commit();
  std::stringstream out;
  forced.save(out);
  f.saved = out.str();
  return f;
}

} // namespace cosmic::test
