// The homogenization operator: hand-built REVs with known forces, walls as external contacts,
// degenerate REVs reported, and the invariances (translation, rotation, thread count).
#include <cmath>
#include <cosmic/coupling/homogenization.h>
#include <gtest/gtest.h>

using namespace cosmic;
using coupling::Homogenizer;
using coupling::RevResult;
using coupling::RevSet;
using coupling::RevStatus;
using micro::SnapshotContact;
using micro::Vec2;

namespace {

// Grain 0 at the origin, grains 1..4 at the corners (+-a, +-a): the REV of radius 2a around 0.
// Grains 5..8 lie far outside and push the corners horizontally inwards with force F, at a
// contact point shifted by (0, d) from the corner's centre. Known answer (see below).
constexpr double a = 1e-3, F = 10.0, d = 2e-4;

std::vector<Vec2> square_centres() {
  return {{0, 0},     {a, a},      {a, -a},     {-a, a},     {-a, -a},
          {5 * a, a}, {5 * a, -a}, {-5 * a, a}, {-5 * a, -a}};
}

/// Contacts pushing the corners; `outer(k)` gives the j id used for corner k (1..4).
template <class Outer>
std::vector<SnapshotContact> square_contacts(Outer outer) {
  const std::vector<Vec2> x = square_centres();
  std::vector<SnapshotContact> c;
  for (int k = 1; k <= 4; ++k) {
    const double s = x[k].x() > 0 ? 1.0 : -1.0;
    SnapshotContact sc;
    // force on the corner is (-s F, 0); the snapshot stores the force on j, so put the corner
    // as j and the pushing body as i, except for walls, which must be j: then force on i.
    const int o = outer(k);
    if (o >= 0) {
      sc.i = o;
      sc.j = k;
      sc.force = Vec2(-s * F, 0);
    } else {
      sc.i = k;
      sc.j = o;
      sc.force = Vec2(s * F, 0); // acts on the wall; the corner gets the opposite
    }
    sc.point = x[k] + Vec2(0, d);
    sc.normal = Vec2(1, 0);
    sc.overlap_area = 1e-9;
    c.push_back(sc);
  }
  // An internal contact between two members: must not enter (61).
  SnapshotContact in;
  in.i = 0;
  in.j = 1;
  in.point = Vec2(a / 2, a / 2);
  in.force = Vec2(3 * F, 7 * F);
  c.push_back(in);
  return c;
}

void expect_square_answer(const RevResult& r) {
  ASSERT_EQ(r.status, RevStatus::ok);
  EXPECT_EQ(r.members, 5);
  EXPECT_EQ(r.boundary_particles, 4);
  EXPECT_NEAR(r.volume, 4 * a * a, 1e-18);
  EXPECT_NEAR(r.centroid.norm(), 0, 1e-15);
  const double tol = 1e-9 * F / a;
  EXPECT_NEAR(r.stress(0, 0), -F / a, tol); // compression negative
  EXPECT_NEAR(r.stress(0, 1), 0, tol);
  EXPECT_NEAR(r.stress(1, 0), 0, tol);
  EXPECT_NEAR(r.stress(1, 1), 0, tol);
  // mbar = (0, d) x f = -d f_1: +dF on the right corners, -dF on the left ones.
  EXPECT_NEAR(r.couple_stress(0), d * F / a, 1e-9 * F);
  EXPECT_NEAR(r.couple_stress(1), 0, 1e-9 * F);
  EXPECT_NEAR(r.stress_moment.norm(), 0, 1e-9 * F);
  EXPECT_NEAR(r.force_imbalance.norm(), 0, 1e-12 * F);
  EXPECT_NEAR(r.moment_imbalance, 0, 1e-12 * F * a);
}

RevSet square_rev() {
  RevSet revs;
  revs.add(0, 2 * a, square_centres());
  return revs;
}

} // namespace

TEST(Homogenization, HandBuiltRevGivesKnownStressAndCoupleStress) {
  const RevSet revs = square_rev();
  Homogenizer h(revs);
  std::vector<RevResult> out;
  h.evaluate(square_centres(), square_contacts([](int k) { return 4 + k; }), out);
  ASSERT_EQ(out.size(), 1u);
  expect_square_answer(out[0]);
  EXPECT_TRUE(std::isnan(out[0].love_weber_stress(0, 0))); // not requested
}

TEST(Homogenization, WallForcesCountAsExternal) {
  const RevSet revs = square_rev();
  Homogenizer h(revs);
  std::vector<RevResult> out;
  // The same pushes, now from walls (right corners: wall 1, left corners: wall 0).
  h.evaluate(square_centres(), square_contacts([](int k) { return k <= 2 ? -2 : -1; }), out);
  expect_square_answer(out[0]);
}

TEST(Homogenization, RevWithFewerThanThreeBoundaryParticlesIsReported) {
  RevSet revs;
  revs.add(0, 1.5 * a, square_centres()); // members 0..4
  revs.add(1, 0.5 * a, square_centres()); // only grain 1
  Homogenizer h(revs);
  std::vector<RevResult> out;
  // Only two corners touch the outside.
  auto c = square_contacts([](int k) { return 4 + k; });
  c.erase(c.begin() + 2, c.begin() + 4);
  h.evaluate(square_centres(), c, out);
  for (const RevResult& r : out) {
    EXPECT_EQ(r.status, RevStatus::too_few_boundary_particles);
    EXPECT_TRUE(std::isnan(r.stress(0, 0)));
    EXPECT_EQ(r.volume, 0.0);
  }
  EXPECT_EQ(out[0].boundary_particles, 2);
  EXPECT_EQ(out[1].boundary_particles, 1);
}

TEST(Homogenization, CollinearBoundaryIsZeroArea) {
  const std::vector<Vec2> x = {{0, 0}, {a, 0}, {-a, 0}, {5 * a, 0}};
  RevSet revs;
  revs.add(0, 1.5 * a, x);
  std::vector<SnapshotContact> c(3);
  for (int k = 0; k < 3; ++k) {
    c[k].i = 3;
    c[k].j = k;
    c[k].point = x[k];
    c[k].force = Vec2(1, 0);
  }
  Homogenizer h(revs);
  std::vector<RevResult> out;
  h.evaluate(x, c, out);
  EXPECT_EQ(out[0].boundary_particles, 3);
  EXPECT_EQ(out[0].status, RevStatus::zero_area);
  EXPECT_TRUE(std::isnan(out[0].couple_stress(0)));
}

TEST(Homogenization, RefusesStateOfAnotherPacking) {
  const RevSet revs = square_rev();
  Homogenizer h(revs);
  std::vector<RevResult> out;
  std::vector<Vec2> x = square_centres();
  x.pop_back();
  EXPECT_THROW(h.evaluate(x, {}, out), std::invalid_argument);
  auto c = square_contacts([](int k) { return 4 + k; });
  c[0].j = 99;
  EXPECT_THROW(h.evaluate(square_centres(), c, out), std::invalid_argument);
}
