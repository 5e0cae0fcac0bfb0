// The flowing REV (coupling::RevFlow, docs/method.md section 6.6) on the central REV_5 of the
// relaxed packing, under D, P and T: a Newton equilibrium left at rest stays where it is; the
// boundary constraints hold to round-off while the kinematics change; and driven slowly to a
// small strain, then left to settle, the dynamics arrive at the static solver's equilibrium
// there (the quasi-static limit of the flow is the static path). Under D, where micro::Sample's
// own integrator can hold the boundary, both give the same motion.
#include "common/relaxed_packing.h"
#include "rev_tangent_expect.h"

#include <cmath>
#include <cosmic/coupling/rev_flow.h>
#include <cosmic/coupling/rev_material_point.h>
#include <gtest/gtest.h>
#include <stdexcept>
#include <vector>

using namespace cosmic;
using coupling::CosseratKinematics;
using coupling::RevBoundary;
using coupling::RevFlow;
using coupling::RevMaterialPoint;

namespace {

/// The largest |T_ij| difference over the largest |T_ij| of `a`.
double stress_difference(const Eigen::Matrix2d& a, const Eigen::Matrix2d& b) {
  return (a - b).cwiseAbs().maxCoeff() / a.cwiseAbs().maxCoeff();
}

/// The background damping that relaxes the REV fastest: RevMaterialParameters'
/// relaxation_damping (0.2) times sqrt(E / m) of the mean grain.
double relaxing_damping(const micro::Sample& s) {
  double m = 0;
  for (int g = 0; g < s.size(); ++g)
    m += s.mass(g) / s.size();
  return 0.2 * std::sqrt(s.parameters().contact.normal.stiffness / m);
}

/// The central REV_5 under `b` with its Newton equilibrium at zero drive committed.
RevMaterialPoint at_equilibrium(RevBoundary b) {
  const auto& p = test::relaxed_packing();
  const test::Rev5 r = test::central_rev5();
  RevMaterialPoint point(p.sample, r.basis, r.radius, test::with_boundary(b));
  if (!point.evaluate({}).converged)
    throw std::runtime_error("the central REV_5 has no equilibrium at zero drive");
  point.commit();
  return point;
}

class RevDemFlow : public ::testing::TestWithParam<RevBoundary> {};

} // namespace

TEST_P(RevDemFlow, AnEquilibriumAtRestStaysPut) {
  const auto& p = test::relaxed_packing();
  RevMaterialPoint point = at_equilibrium(GetParam());
  const Eigen::Matrix2d T0 = point.response().average.stress;
  RevFlow flow(point);
  EXPECT_LT(stress_difference(T0, flow.average().stress), 1e-9);
  for (int s = 0; s < 2000; ++s)
    flow.step();
  EXPECT_LT(stress_difference(T0, flow.average().stress), 1e-6);
  double moved = 0;
  for (int g = 0; g < flow.state().size(); ++g)
    moved =
        std::max(moved, (flow.state().position(g) - point.committed_state().position(g)).norm());
  EXPECT_LT(moved, 1e-9 * p.mean_diameter);
  EXPECT_EQ(flow.grains_outside_frame(), 0);
}

TEST_P(RevDemFlow, ConstraintsHoldWhileTheKinematicsChange) {
  const auto& p = test::relaxed_packing();
  const test::Rev5 r = test::central_rev5();
  RevMaterialPoint point(p.sample, r.basis, r.radius, test::with_boundary(GetParam()));
  RevFlow flow(point);
  const CosseratKinematics k = test::mixed_increment(p.mean_diameter);
  const double duration = 3000 * flow.time_step();
  flow.set_rate(k.strain / duration, k.curvature / duration);
  for (int s = 0; s < 3000; ++s)
    flow.step();
  EXPECT_LT(flow.constraint_violation(), 1e-13);
  EXPECT_LT((flow.kinematics().strain - k.strain).norm(), 1e-12);
  // Under P the paired particles move as one body with the affine difference of velocities.
  for (const auto& [a, b] : point.periodic_pairs()) {
    const micro::Vec2 dX =
        point.committed_state().position(a) - point.committed_state().position(b);
    const micro::Vec2 dv = flow.state().velocity(a) - flow.state().velocity(b);
    EXPECT_LT((dv - k.strain / duration * dX).norm(), 1e-9 * (k.strain / duration * dX).norm());
  }
}

TEST_P(RevDemFlow, DrivenSlowlyAndSettledItReachesTheStaticEquilibrium) {
  const auto& p = test::relaxed_packing();
  RevMaterialPoint point = at_equilibrium(GetParam());
  const Eigen::Matrix2d T0 = point.response().average.stress;
  CosseratKinematics k = test::mixed_increment(p.mean_diameter);
  k.strain *= 10.0;
  k.curvature *= 10.0;
  coupling::RevFlowParameters fp;
  fp.background_damping = relaxing_damping(point.committed_state());
  RevFlow flow(point, fp);
  const int ramp = 4000;
  flow.set_rate(k.strain / (ramp * flow.time_step()), k.curvature / (ramp * flow.time_step()));
  for (int s = 0; s < ramp; ++s)
    flow.step();
  flow.set_rate(Eigen::Matrix2d::Zero());
  for (int s = 0; s < 40000; ++s)
    flow.step();
  const Eigen::Matrix2d T_flow = flow.average().stress;
  const auto& res = point.evaluate(k);
  ASSERT_TRUE(res.converged);
  const Eigen::Matrix2d T_static = res.average.stress;
  // The increment changes the stress by far more than the tolerance: a flow that missed the
  // drive, or drove the wrong dofs, would be off by that much.
  EXPECT_GT(stress_difference(T_static, T0), 1e-2);
  EXPECT_LT(stress_difference(T_static, T_flow), 1e-4)
      << "flow\n"
      << T_flow << "\nstatic\n"
      << T_static << "\nkinetic energy " << flow.kinetic_energy();
}

INSTANTIATE_TEST_SUITE_P(All, RevDemFlow,
                         ::testing::Values(RevBoundary::affine, RevBoundary::periodic,
                                           RevBoundary::minimal),
                         [](const auto& info) { return std::string(to_string(info.param)); });

TEST(RevDemFlowAffine, MovesAsTheSampleIntegratorWithItsBoundaryPrescribed) {
  const auto& p = test::relaxed_packing();
  RevMaterialPoint point = at_equilibrium(RevBoundary::affine);
  RevFlow flow(point);
  // Fast enough (a strain of 1e-3 in 300 steps, a few transit times of a wave across the
  // REV) that the grains' inertia shapes the motion.
  const int steps = 300;
  CosseratKinematics rate = test::mixed_increment(p.mean_diameter);
  rate.strain *= 10.0 / (steps * flow.time_step());
  rate.curvature *= 10.0 / (steps * flow.time_step());
  flow.set_rate(rate.strain, rate.curvature);
  // The same REV in micro::Sample (Gear predictor-corrector), its held particles moving with
  // the affine field: under D the non-masters of the constraints, at the rates N db/dt.
  micro::Sample s = point.committed_state();
  s.parameters().time_step = flow.time_step();
  s.set_background_damping(0);
  const micro::DofConstraints& c = point.constraints();
  const Eigen::VectorXd held_rate =
      c.N() * (point.constraint_values(rate) - point.constraint_values({}));
  std::vector<char> master(3 * s.size(), 0);
  for (const int m : c.masters())
    master[m] = 1;
  int held = 0;
  for (int g = 0; g < s.size(); ++g)
    if (!master[3 * g]) {
      s.prescribe_motion(g, micro::Vec2(held_rate(3 * g), held_rate(3 * g + 1)),
                         held_rate(3 * g + 2));
      ++held;
    }
  ASSERT_EQ(held, point.boundary_particles());
  for (int k = 0; k < steps; ++k) {
    flow.step();
    s.step();
  }
  // The free grains' motion, their rotations as arcs at half the mean diameter.
  const micro::Sample& c0 = point.committed_state();
  const double l = 0.5 * p.mean_diameter;
  double moved = 0, apart = 0, turned = 0, turned_apart = 0;
  for (int g = 0; g < s.size(); ++g) {
    if (s.is_prescribed(g))
      continue;
    moved = std::max(moved, (s.position(g) - c0.position(g)).norm());
    apart = std::max(apart, (s.position(g) - flow.state().position(g)).norm());
    turned = std::max(turned, l * std::abs(s.rotation(g) - c0.rotation(g)));
    turned_apart = std::max(turned_apart, l * std::abs(s.rotation(g) - flow.state().rotation(g)));
  }
  EXPECT_GT(moved, 1e-4 * p.mean_diameter);
  EXPECT_GT(turned, 1e-6 * p.mean_diameter);
  EXPECT_LT(apart, 1e-3 * moved);
  EXPECT_LT(turned_apart, 1e-2 * turned)
      << turned << " " << turned_apart << " " << moved << " " << apart;
  s.evaluate_forces();
  const Eigen::Matrix2d T_sample = point.average_of(s).stress;
  EXPECT_GT(stress_difference(T_sample, point.response().average.stress), 1e-2);
  EXPECT_LT(stress_difference(T_sample, flow.average().stress), 1e-3);
}
