// Tests of the polygon-wall overlap (halfplane_overlap, overlap.h) against an exact one-line
// clip with CGAL's exact kernel and closed-form cases; tolerances as in test_overlap.cc.
#include "overlap_reference.h"

using namespace cosmic::test::overlap;

// ---------------------------------------------------------------------------------------------
// Polygon - wall

TEST(HalfplaneOverlap, MatchesTheExactClip) {
  Rng rng(41);
  int tested = 0;
  for (int t = 0; t < 2000; ++t) {
    const double scale = std::pow(10.0, rng.uniform(-3.0, 3.0));
    const Poly p = random_convex(rng, scale * Vec2(rng.uniform(-5, 5), rng.uniform(-5, 5)), scale);
    const double size = diameter(p);
    const double a = signed_area(view(p));
    // Inward normal (towards the free side), not necessarily of unit length.
    const Vec2 dir = rng.unit();
    const Vec2 inward = (t % 3 == 0 ? 3.7 : 1.0) * dir;
    // Wall line: the deepest point of p lies at depth `depth` in the solid.
    const double depth =
        size * (t % 2 == 0 ? std::pow(10.0, rng.uniform(-9.0, -3.0)) : rng.uniform(-0.2, 1.2));
    const Vec2 point = (-support(p, -dir) + depth) * dir + rng.uniform(-1, 1) * size * perp(dir);
    const std::vector<EPoint> ex = exact_halfplane_clip(p, point, inward);
    const ExactMass m = ex.size() >= 3 ? exact_mass(ex) : ExactMass{};
    Overlap o;
    const bool hit = halfplane_overlap(view(p), point, inward, o);
    SCOPED_TRACE(testing::Message() << "case " << t << " depth/size " << depth / size);
    if (m.area <= 1e-12 * a) {
      if (hit)
        EXPECT_NEAR(o.area, m.area, 1e-12 * a);
      continue;
    }
    ++tested;
    ASSERT_TRUE(hit);
    EXPECT_NEAR(o.area, m.area, 1e-12 * a);
    EXPECT_LE((o.centroid - m.centroid).norm(), (m.area > 1e-8 * a ? 1e-10 : 1e-6) * std::sqrt(a));
    EXPECT_LE((o.normal + dir).norm(), 1e-15);
    if (depth < size && m.area < a * (1 - 1e-12)) {
      EXPECT_EQ(o.crossings, 2);
      for (const Vec2& x : {o.chord_a, o.chord_b}) {
        EXPECT_LE(std::abs((x - point).dot(dir)), 1e-12 * size); // on the wall line
        EXPECT_LE(distance_to_boundary(x, p), 1e-12 * size);     // on the grain boundary
      }
    }
  }
  EXPECT_GT(tested, 1000);
}

TEST(HalfplaneOverlap, RotatedSquarePenetratingFlat) {
  // A square of side s with one side parallel to the wall, penetrating by delta:
  // area s delta, centroid delta / 2 inside the solid, under the square's centre.
  Rng rng(43);
  for (int t = 0; t < 200; ++t) {
    const double s = std::pow(10.0, rng.uniform(-3, 3));
    const Vec2 c = s * Vec2(rng.uniform(-10, 10), rng.uniform(-10, 10));
    const Vec2 n = rng.unit(); // inward normal of the wall
    const Vec2 tng = perp(n);
    Poly sq;
    // (n, tng) is a right-handed basis: counter-clockwise corners.
    for (const Vec2& corner : {Vec2(-1, -1), Vec2(1, -1), Vec2(1, 1), Vec2(-1, 1)})
      sq.push_back(c + 0.5 * s * (corner.x() * n + corner.y() * tng));
    ASSERT_TRUE(is_convex_ccw(view(sq)));
    const double delta = s * std::pow(10.0, rng.uniform(-9.0, -0.1));
    const Vec2 point = c + (delta - 0.5 * s) * n; // the bottom side lies delta below the wall
    // The corners carry a rounding of ~1e-16 |c|: absolute tolerances in units of e.
    const double e = 1e-14 * (c.norm() + s);
    Overlap o;
    ASSERT_TRUE(halfplane_overlap(view(sq), point, n, o)) << "case " << t;
    EXPECT_NEAR(o.area, s * delta, 1e-12 * s * delta + e * s) << "case " << t;
    const Vec2 expect_c = point - 0.5 * delta * n + (c - point).dot(tng) * tng;
    // Along the wall the centroid of a thin strip is ill-conditioned: a tilt of the rounded
    // side by e / s moves it by up to s e / (6 delta).
    EXPECT_LE((o.centroid - expect_c).dot(n), e) << "case " << t;
    EXPECT_LE((o.centroid - expect_c).norm(), e * (1.0 + s / delta)) << "case " << t;
    EXPECT_LE((o.normal + n).norm(), 1e-15);
    EXPECT_NEAR(o.chord_length, s, e);
    EXPECT_EQ(o.crossings, 2);
    for (const Vec2& x : {o.chord_a, o.chord_b})
      EXPECT_LE(std::abs((x - point).dot(n)), e);
  }
}

TEST(HalfplaneOverlap, RegularPolygonVertexFirst) {
  // A regular m-gon with a vertex pointing into the wall by delta (less than the depth of its
  // neighbours): the overlap is a triangle with apex angle alpha = pi (m - 2) / m,
  // area delta^2 tan(alpha / 2), centroid 2 delta / 3 from the apex on the axis,
  // chord length 2 delta tan(alpha / 2).
  Rng rng(47);
  for (int t = 0; t < 300; ++t) {
    const int m = rng.integer(3, 12);
    const double r = std::pow(10.0, rng.uniform(-3, 3));
    const Vec2 c = r * Vec2(rng.uniform(-10, 10), rng.uniform(-10, 10));
    const Vec2 n = rng.unit(); // inward wall normal; the apex points along -n
    Poly p;
    for (int i = 0; i < m; ++i) {
      const double phi = 2.0 * M_PI * i / m;
      p.push_back(c + r * (-std::cos(phi) * n + std::sin(phi) * perp(n)));
    }
    // Vertex 0 is the apex at c - r n; CCW order because -n x perp(n) = -1 ... check it:
    if (signed_area(view(p)) < 0)
      std::reverse(p.begin(), p.end());
    const double alpha = M_PI * (m - 2) / m;
    const double neighbour_depth = r * (1.0 - std::cos(2.0 * M_PI / m));
    const double delta = neighbour_depth * std::pow(10.0, rng.uniform(-8.0, -0.05));
    const Vec2 apex = c - r * n;
    const Vec2 point = apex + delta * n;
    // The vertices carry a rounding of ~1e-16 (|c| + r): absolute tolerances in units of e.
    const double e = 1e-14 * (c.norm() + r);
    const double chord = 2.0 * delta * std::tan(0.5 * alpha);
    Overlap o;
    ASSERT_TRUE(halfplane_overlap(view(p), point, n, o)) << "case " << t;
    const double area = delta * delta * std::tan(0.5 * alpha);
    EXPECT_NEAR(o.area, area, 1e-12 * area + e * (chord + delta)) << "case " << t << " m " << m;
    EXPECT_LE((o.centroid - (apex + (2.0 / 3.0) * delta * n)).norm(), e) << "case " << t;
    EXPECT_NEAR(o.chord_length, chord, e);
    EXPECT_LE((o.normal + n).norm(), 1e-15);
    EXPECT_EQ(o.crossings, 2);
    for (const Vec2& x : {o.chord_a, o.chord_b})
      EXPECT_LE(std::abs((x - point).dot(n)), e);
  }
}

TEST(HalfplaneOverlap, NoContactOnTheFreeSide) {
  Rng rng(53);
  for (int t = 0; t < 500; ++t) {
    const Poly p = random_convex(rng, Vec2(0, 0), 1.0);
    const Vec2 n = rng.unit();
    const double gap = std::pow(10.0, rng.uniform(-12.0, 0.0));
    const Vec2 point = (-support(p, -n) - gap) * n; // wall line below the lowest point
    Overlap o;
    EXPECT_FALSE(halfplane_overlap(view(p), point, n, o)) << "case " << t;
  }
}
