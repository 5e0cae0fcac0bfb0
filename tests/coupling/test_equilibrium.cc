// The operator on a packing relaxed to rest: boundary formula = Love-Weber form to within the
// remaining unbalanced force, moment balance (50), single-particle symmetry, invariance under
// translation, rotation and thread count, live state = snapshot.
#include "common/relaxed_packing.h"

#include <cmath>
#include <cosmic/coupling/homogenization.h>
#include <gtest/gtest.h>

using namespace cosmic;
using coupling::Homogenizer;
using coupling::RevResult;
using coupling::RevSet;
using coupling::RevStatus;
using micro::ContactNetworkSnapshot;
using micro::Vec2;

namespace {

/// REV_n around every grain at least n/2 + 1 diameters from the walls (and REV_n around some
/// grains next to them, which then hold wall contacts). `rim_width` < 0: the whole REV is rim.
RevSet revs_of(const ContactNetworkSnapshot& s, double d, std::initializer_list<double> sizes,
               double rim_width = -1) {
  RevSet revs;
  for (double n : sizes)
    for (int g = 0; g < static_cast<int>(s.grain_count()); g += 3)
      revs.add(g, 0.5 * n * d, s.centre, static_cast<int>(n), rim_width);
  return revs;
}

double norm(const Eigen::Matrix2d& m) {
  return m.norm();
}

ContactNetworkSnapshot transformed(const ContactNetworkSnapshot& s, const Eigen::Matrix2d& R,
                                   const Vec2& shift) {
  ContactNetworkSnapshot t = s;
  for (auto& x : t.centre)
    x = R * x + shift;
  for (auto& c : t.contacts) {
    c.point = R * c.point + shift;
    c.normal = R * c.normal;
    c.force = R * c.force;
  }
  return t;
}

} // namespace

TEST(HomogenizationAtRest, BoundaryFormEqualsLoveWeberWithinTheUnbalancedForce) {
  const auto& p = test::relaxed_packing();
  const RevSet revs = revs_of(p.snapshot, p.mean_diameter, {3, 5, 9});
  Homogenizer h(revs);
  std::vector<RevResult> out;
  h.evaluate(p.snapshot, out, {true, 1});
  int checked = 0;
  for (const RevResult& r : out) {
    if (r.status != RevStatus::ok)
      continue;
    const double diff = norm(r.stress - r.love_weber_stress);
    // The difference is (1/V) sum_p r_p (x_p - x_R) exactly; residual_bound bounds its norm.
    EXPECT_LE(diff, r.residual_bound * (1 + 1e-9) + 1e-9 * norm(r.stress));
    // At rest that residual is small against the stress itself.
    EXPECT_LT(r.residual_bound, 0.02 * norm(r.stress));
    ++checked;
  }
  EXPECT_GT(checked, 100);
}

TEST(HomogenizationAtRest, AsymmetryEqualsMinusBoundaryCouplesOverVolume) {
  const auto& p = test::relaxed_packing();
  const RevSet revs = revs_of(p.snapshot, p.mean_diameter, {3, 5, 9});
  Homogenizer h(revs);
  std::vector<RevResult> out;
  h.evaluate(p.snapshot, out);
  int checked = 0;
  double max_asym = 0;
  for (const RevResult& r : out) {
    if (r.status != RevStatus::ok)
      continue;
    const double lhs = r.stress(1, 0) - r.stress(0, 1);
    const double rhs = -r.boundary_moment_sum / r.volume;
    const double moment_scale = revs.radius(0) * r.boundary_force_sum / r.volume;
    // Exact identity: T21 - T12 = (moment imbalance - sum mbar) / V ...
    EXPECT_NEAR(lhs, rhs + r.moment_imbalance / r.volume, 1e-9 * moment_scale);
    // ... and at rest the moment imbalance is small against the boundary moments' scale.
    EXPECT_LT(std::abs(r.moment_imbalance / r.volume), 0.01 * moment_scale);
    EXPECT_LT(r.force_imbalance.norm(), 0.01 * r.boundary_force_sum);
    max_asym = std::max(max_asym, std::abs(lhs));
    ++checked;
  }
  EXPECT_GT(checked, 100);
  EXPECT_GT(max_asym, 0.0); // normal forces off the centres: the stress is not symmetric
}

TEST(HomogenizationAtRest, SingleParticleStressIsSymmetric) {
  const auto& p = test::relaxed_packing();
  const ContactNetworkSnapshot& s = p.snapshot;
  int checked = 0;
  for (int g = 0; g < static_cast<int>(s.grain_count()); ++g) {
    double a2 = 0, moment = 0, scale = 0;
    for (int k = s.vertex_offset[g]; k < s.vertex_offset[g + 1]; ++k)
      a2 += micro::cross(s.vertices[k],
                         s.vertices[k + 1 < s.vertex_offset[g + 1] ? k + 1 : s.vertex_offset[g]]);
    for (const auto& c : s.contacts)
      if (c.i == g || c.j == g) {
        const Vec2 f = c.i == g ? Vec2(-c.force) : c.force;
        moment += micro::cross(c.point - s.centre[g], f);
        scale += (c.point - s.centre[g]).norm() * f.norm();
      }
    if (scale == 0)
      continue;
    const double area = 0.5 * a2;
    const Eigen::Matrix2d T = coupling::particle_stress(g, s.centre[g], area, s.contacts);
    // T21 - T12 is the net contact moment over the area: zero at rest.
    EXPECT_NEAR(T(1, 0) - T(0, 1), moment / area, 1e-9 * scale / area);
    EXPECT_LT(std::abs(T(1, 0) - T(0, 1)), 0.01 * scale / area);
    ++checked;
  }
  EXPECT_GT(checked, 150);
}

TEST(HomogenizationAtRest, TranslationChangesNothingRotationRotatesTheStress) {
  const auto& p = test::relaxed_packing();
  const double angle = 0.7;
  Eigen::Matrix2d R;
  R << std::cos(angle), -std::sin(angle), std::sin(angle), std::cos(angle);
  const Vec2 shift(3.0, -2.0); // metres: large against the 0.011 m box
  const ContactNetworkSnapshot moved = transformed(p.snapshot, Eigen::Matrix2d::Identity(), shift);
  const ContactNetworkSnapshot turned = transformed(p.snapshot, R, Vec2(0, 0));
  const RevSet revs0 = revs_of(p.snapshot, p.mean_diameter, {3, 5});
  const RevSet revs1 = revs_of(moved, p.mean_diameter, {3, 5});
  const RevSet revs2 = revs_of(turned, p.mean_diameter, {3, 5});
  Homogenizer h0(revs0), h1(revs1), h2(revs2);
  std::vector<RevResult> r0, r1, r2;
  h0.evaluate(p.snapshot, r0);
  h1.evaluate(moved, r1);
  h2.evaluate(turned, r2);
  ASSERT_EQ(r0.size(), r1.size());
  int checked = 0;
  for (std::size_t k = 0; k < r0.size(); ++k) {
    ASSERT_EQ(r0[k].status, r1[k].status);
    ASSERT_EQ(r0[k].status, r2[k].status);
    ASSERT_EQ(r0[k].boundary_particles, r2[k].boundary_particles);
    if (r0[k].status != RevStatus::ok)
      continue;
    const double ts = norm(r0[k].stress), ms = r0[k].couple_stress_norm() + 1e-3 * ts * 1e-3;
    // Absolute coordinates of 3 m against a 1 mm REV cost ~3 decimal digits of the positions.
    EXPECT_LT(norm(r1[k].stress - r0[k].stress), 1e-7 * ts);
    EXPECT_LT((r1[k].couple_stress - r0[k].couple_stress).norm(), 1e-5 * ms);
    EXPECT_NEAR(r1[k].volume, r0[k].volume, 1e-8 * r0[k].volume);
    EXPECT_LT(norm(r2[k].stress - R * r0[k].stress * R.transpose()), 1e-10 * ts);
    EXPECT_NEAR(r2[k].couple_stress_norm(), r0[k].couple_stress_norm(), 1e-9 * ms);
    EXPECT_LT((r2[k].couple_stress - R * r0[k].couple_stress).norm(), 1e-9 * ms);
    EXPECT_NEAR(r2[k].volume, r0[k].volume, 1e-10 * r0[k].volume);
    ++checked;
  }
  EXPECT_GT(checked, 100);
}

TEST(HomogenizationAtRest, ResultsIndependentOfThreadsAndEqualForLiveState) {
  const auto& p = test::relaxed_packing();
  const RevSet revs = revs_of(p.snapshot, p.mean_diameter, {5, 9});
  // A thin rim: the fast path scans only the rim and must pick up the wall-touching members
  // deep inside the REVs next to the walls from its index.
  const RevSet thin_rim = revs_of(p.snapshot, p.mean_diameter, {5, 9}, 0.5 * p.mean_diameter);
  Homogenizer h(revs), h_thin(thin_rim);
  std::vector<RevResult> one, two, live, fast, fast_thin;
  h.evaluate(p.snapshot, one, {true, 1});
  // Without Love-Weber the evaluator skips members that cannot touch a non-member; the
  // boundary particles and the averages must be the same to the bit.
  h.evaluate(p.snapshot, fast, {false, 1});
  h_thin.evaluate(p.snapshot, fast_thin, {false, 1});
  h.evaluate(p.snapshot, two, {true, 2});
  h.evaluate(p.sample, live, {true, 1});
  ASSERT_EQ(one.size(), two.size());
  for (std::size_t k = 0; k < one.size(); ++k) {
    if (one[k].status != RevStatus::ok)
      continue;
    EXPECT_EQ(one[k].stress, two[k].stress) << k;
    EXPECT_EQ(one[k].couple_stress, two[k].couple_stress) << k;
    EXPECT_EQ(one[k].love_weber_stress, two[k].love_weber_stress) << k;
    EXPECT_EQ(one[k].stress, live[k].stress) << k;
    EXPECT_EQ(one[k].stress, fast[k].stress) << k;
    EXPECT_EQ(one[k].couple_stress, fast[k].couple_stress) << k;
    EXPECT_EQ(one[k].boundary_particles, fast[k].boundary_particles) << k;
    EXPECT_EQ(one[k].boundary_particles, live[k].boundary_particles) << k;
    // Another RevSet (other member order): the same to round-off (boundary_average.h).
    EXPECT_EQ(one[k].boundary_particles, fast_thin[k].boundary_particles) << k;
    EXPECT_LE((one[k].force_imbalance - fast_thin[k].force_imbalance).norm(),
              1e-12 * one[k].boundary_force_sum)
        << k;
    EXPECT_NEAR(one[k].volume, fast_thin[k].volume, 1e-12 * one[k].volume) << k;
    EXPECT_LE((one[k].stress - fast_thin[k].stress).norm(), 1e-12 * one[k].stress.norm()) << k;
    EXPECT_LE((one[k].couple_stress - fast_thin[k].couple_stress).norm(),
              1e-12 * one[k].stress.norm() * p.mean_diameter)
        << k;
  }
}

TEST(HomogenizationAtRest, SkippingInteriorMembersIsExactForFarContacts) {
  // Contacts between grains far apart in the reference state (as after large shear) defeat
  // the reach bound locally; the fast path must still find every boundary particle, from the
  // rim scan or, for members deeper than the rim, from the evaluator's index.
  const auto& p = test::relaxed_packing();
  const int n = static_cast<int>(p.snapshot.grain_count());
  for (int far : {40, 2}) {
    micro::ContactNetworkSnapshot s = p.snapshot;
    for (int k = 0; k < far; ++k) {
      micro::SnapshotContact c;
      c.i = (37 * k) % n;
      c.j = (101 * k + n / 2) % n;
      if (c.i == c.j)
        continue;
      c.point = 0.5 * (s.centre[c.i] + s.centre[c.j]);
      c.force = Vec2(std::sin(k), std::cos(3.0 * k));
      s.contacts.push_back(c);
    }
    const RevSet revs = revs_of(s, p.mean_diameter, {3, 5, 9});
    const RevSet thin_rim = revs_of(s, p.mean_diameter, {3, 5, 9}, 0.5 * p.mean_diameter);
    Homogenizer h(revs), h_thin(thin_rim);
    std::vector<RevResult> full, fast, fast_thin;
    h.evaluate(s, full, {true, 1});
    h.evaluate(s, fast, {false, 2});
    h_thin.evaluate(s, fast_thin, {false, 1});
    for (std::size_t k = 0; k < full.size(); ++k) {
      for (const auto* f : {&fast, &fast_thin}) {
        ASSERT_EQ(full[k].boundary_particles, (*f)[k].boundary_particles) << far << ' ' << k;
        ASSERT_EQ(full[k].status, (*f)[k].status);
        if (full[k].status != RevStatus::ok)
          continue;
        if (f == &fast) { // the same RevSet: to the bit
          EXPECT_EQ(full[k].stress, fast[k].stress) << k;
          EXPECT_EQ(full[k].couple_stress, fast[k].couple_stress) << k;
        } else { // another member order: to round-off (boundary_average.h)
          const double scale = full[k].stress.norm();
          EXPECT_LE((full[k].stress - fast_thin[k].stress).norm(), 1e-12 * scale) << k;
          EXPECT_LE((full[k].couple_stress - fast_thin[k].couple_stress).norm(),
                    1e-12 * scale * p.mean_diameter)
              << k;
        }
      }
    }
    // ... and the far contacts did make new boundary particles somewhere.
    std::vector<RevResult> before;
    h.evaluate(p.snapshot, before);
    int changed = 0;
    for (std::size_t k = 0; k < full.size(); ++k)
      changed += before[k].boundary_particles != full[k].boundary_particles;
    EXPECT_GT(changed, far == 40 ? 10 : 1) << far;
  }
}
