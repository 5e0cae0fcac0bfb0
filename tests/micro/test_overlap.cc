// Tests of the overlap kernel (overlap.h) against CGAL's exact kernel.
//
// The reference is the exact intersection of the same double-precision polygons, computed with
// CGAL::Exact_predicates_exact_constructions_kernel: the regularized Boolean intersection of
// two Polygon_2 (Boolean_set_operations_2) for polygon pairs, an exact one-line
// Sutherland-Hodgman clip for walls, plus closed-form cases. Areas and centroids of the
// references are evaluated exactly and rounded once.
//
// Tolerances (L = sqrt of the smaller polygon area, A_min = the smaller polygon area):
//   area      |A - A_exact| <= 1e-12 A_min          (the brief asks for ~1e-10; round-off is
//   ~1e-16) centroid  |c - c_exact| <= 1e-10 L               (only when A_exact > 1e-8 A_min: the
//   centroid of a
//                                                     sliver is ill-conditioned along the sliver;
//                                                     for smaller overlaps 1e-6 L)
//   chord     crossing points within 1e-10 L of the exact crossings, and at distance
//             <= 1e-12 size of both boundaries; |normal| = 1 within 1e-14; normal . chord
//             <= 1e-12 |chord|.

#include "overlap_reference.h"

using namespace cosmic::test::overlap;

// ---------------------------------------------------------------------------------------------
// Polygon - polygon

TEST(Overlap, RandomPairsMatchTheExactIntersection) {
  Rng rng(2024);
  Worst worst;
  int overlapping = 0;
  for (int t = 0; t < 3000; ++t) {
    const double scale = std::pow(10.0, rng.uniform(-3.0, 3.0)); // scale invariance
    const Vec2 origin = scale * Vec2(rng.uniform(-50, 50), rng.uniform(-50, 50));
    const double r1 = scale * rng.uniform(0.5, 2.0), r2 = scale * rng.uniform(0.5, 2.0);
    const Poly p = random_convex(rng, origin, r1);
    const Poly q = random_convex(rng, origin + rng.uniform(0.0, 1.1) * (r1 + r2) * rng.unit(), r2);
    check_pair(p, q, worst, "random", t);
    Overlap o;
    overlapping += convex_overlap(view(p), view(q), Vec2(1, 0), o);
  }
  EXPECT_GT(overlapping, 1500); // most pairs really overlap
  worst.print("random pairs");
}

TEST(Overlap, NearTouchingPairsMatchTheExactIntersection) {
  // q is pushed into p along a direction n by a depth 1e-9 .. 1e-3 of the size: a thin sliver.
  Rng rng(77);
  Worst worst;
  int edge_cases = 0;
  for (int t = 0; t < 2000; ++t) {
    const double r = rng.uniform(0.5, 2.0);
    const Poly p = random_convex(rng, Vec2(0, 0), 1.0);
    Poly q = random_convex(rng, Vec2(0, 0), r);
    const double size = std::max(diameter(p), diameter(q));
    const double depth = size * std::pow(10.0, rng.uniform(-9.0, -3.0));
    // Half the cases: along the outward normal of an edge of p (a vertex of q indents that edge).
    const bool along_edge = t % 2 == 0;
    int k = 0;
    Vec2 n;
    if (along_edge) {
      k = rng.integer(0, static_cast<int>(p.size()) - 1);
      const Vec2 e = p[(k + 1) % p.size()] - p[k];
      n = Vec2(e.y(), -e.x()).normalized();
    } else {
      n = rng.unit();
    }
    // Place q beyond p along n with min_q x.n = max_p x.n - depth.
    q = translated(q, (support(p, n) + support(q, -n) - depth) * n);
    if (along_edge) {
      // Centre q's deepest point laterally on the edge k, so that it indents that edge.
      std::size_t deepest = 0;
      for (std::size_t i = 1; i < q.size(); ++i)
        if (q[i].dot(n) < q[deepest].dot(n))
          deepest = i;
      const Vec2 mid = 0.5 * (p[k] + p[(k + 1) % p.size()]);
      const Vec2 tangent = perp(n);
      q = translated(q, (mid - q[deepest]).dot(tangent) * tangent);
    }
    check_pair(p, q, worst, "near-touching", t);
    Overlap o;
    const Vec2 ref = centroid(view(q)) - centroid(view(p));
    if (along_edge && convex_overlap(view(p), view(q), ref, o) && o.crossings == 2) {
      // Both crossings on edge k of p: the chord lies along that edge, so the normal is its
      // outward normal (independent of the kernel's chord construction).
      const Vec2& a = p[k];
      const Vec2& b = p[(k + 1) % p.size()];
      if (distance_to_segment(o.chord_a, a, b) < 1e-12 * size &&
          distance_to_segment(o.chord_b, a, b) < 1e-12 * size) {
        ++edge_cases;
        EXPECT_LE((o.normal - n).norm(), 1e-12 * size / o.chord_length + 1e-14) << "case " << t;
      }
    }
  }
  EXPECT_GT(edge_cases, 500);
  worst.print("near-touching pairs");
}

TEST(Overlap, NestedPolygons) {
  Rng rng(5);
  int tested = 0;
  for (int t = 0; t < 500; ++t) {
    const Poly outer = random_convex(rng, Vec2(rng.uniform(-5, 5), rng.uniform(-5, 5)), 1.0);
    // A shrunken, rotated random polygon placed inside: nesting checked exactly.
    const Vec2 c = centroid(view(outer));
    const Poly inner = random_convex(rng, c + 0.05 * rng.unit(), rng.uniform(0.05, 0.3));
    const EPolygon eo = exact(outer);
    bool nested = true;
    for (const Vec2& x : inner)
      nested &= eo.bounded_side(exact(x)) == CGAL::ON_BOUNDED_SIDE;
    if (!nested)
      continue;
    ++tested;
    const ExactMass m = exact_mass(inner);
    for (int order = 0; order < 2; ++order) {
      const Poly& p = order == 0 ? outer : inner;
      const Poly& q = order == 0 ? inner : outer;
      const Vec2 ref = rng.unit();
      Overlap o;
      ASSERT_TRUE(convex_overlap(view(p), view(q), ref, o)) << "case " << t;
      EXPECT_NEAR(o.area, m.area, 1e-12 * m.area);
      EXPECT_LE((o.centroid - m.centroid).norm(), 1e-10 * std::sqrt(m.area));
      EXPECT_EQ(o.crossings, 0);
      EXPECT_LE((o.normal - ref).norm(), 1e-15); // no chord: the reference direction
    }
  }
  EXPECT_GT(tested, 400);
}

TEST(Overlap, IdenticalPolygons) {
  Rng rng(9);
  for (int t = 0; t < 500; ++t) {
    const Poly p = random_convex(rng, Vec2(rng.uniform(-5, 5), rng.uniform(-5, 5)),
                                 std::pow(10.0, rng.uniform(-3, 3)));
    const ExactMass m = exact_mass(p);
    Overlap o;
    ASSERT_TRUE(convex_overlap(view(p), view(p), Vec2(0, 1), o)) << "case " << t;
    EXPECT_NEAR(o.area, m.area, 1e-12 * m.area);
    EXPECT_LE((o.centroid - m.centroid).norm(), 1e-10 * std::sqrt(m.area));
    EXPECT_NEAR(o.normal.norm(), 1.0, 1e-14);
  }
}

TEST(Overlap, DisjointPairsDoNotOverlap) {
  Rng rng(13);
  for (int t = 0; t < 1000; ++t) {
    const Poly p = random_convex(rng, Vec2(0, 0), 1.0);
    Poly q = random_convex(rng, Vec2(0, 0), rng.uniform(0.2, 2.0));
    const Vec2 n = rng.unit();
    const double gap = std::pow(10.0, rng.uniform(-9.0, 0.0));
    q = translated(q, (support(p, n) + support(q, -n) + gap) * n);
    ASSERT_FALSE(CGAL::do_intersect(exact(p), exact(q))) << "case " << t; // really disjoint
    Overlap o;
    EXPECT_FALSE(convex_overlap(view(p), view(q), n, o)) << "case " << t;
    EXPECT_FALSE(convex_overlap(view(q), view(p), -n, o)) << "case " << t;
    std::vector<Vec2> buf(p.size() + q.size());
    EXPECT_EQ(convex_overlap_polygon(view(p), view(q), buf.data()), 0);
  }
}

TEST(Overlap, SharedEdgeTouching) {
  // Split a convex polygon along a diagonal: the two halves share that edge exactly.
  Rng rng(17);
  int tested = 0;
  for (int t = 0; t < 1000; ++t) {
    const Poly whole = random_convex(rng, Vec2(rng.uniform(-5, 5), rng.uniform(-5, 5)), 1.0);
    const int n = static_cast<int>(whole.size());
    if (n < 4)
      continue;
    const int i = rng.integer(0, n - 1);
    const int j = (i + rng.integer(2, n - 2)) % n;
    Poly p, q;
    for (int k = i;; k = (k + 1) % n) {
      p.push_back(whole[k]);
      if (k == j)
        break;
    }
    for (int k = j;; k = (k + 1) % n) {
      q.push_back(whole[k]);
      if (k == i)
        break;
    }
    if (!is_convex_ccw(view(p)) || !is_convex_ccw(view(q)))
      continue;
    ++tested;
    const double a = signed_area(view(whole));
    Overlap o;
    for (int order = 0; order < 2; ++order) {
      const bool hit = order == 0 ? convex_overlap(view(p), view(q), Vec2(1, 0), o)
                                  : convex_overlap(view(q), view(p), Vec2(1, 0), o);
      if (hit)
        EXPECT_LE(o.area, 1e-14 * a) << "case " << t;
    }
  }
  EXPECT_GT(tested, 500);
}

TEST(Overlap, OverlapPolygonIsTheExactIntersection) {
  Rng rng(31);
  int tested = 0;
  for (int t = 0; t < 1000; ++t) {
    const Poly p = random_convex(rng, Vec2(0, 0), 1.0);
    const Poly q = random_convex(rng, rng.uniform(0.0, 1.5) * rng.unit(), rng.uniform(0.3, 1.5));
    const ExactIntersection ex = exact_intersection(p, q);
    const double a_min = std::min(signed_area(view(p)), signed_area(view(q)));
    std::vector<Vec2> buf(p.size() + q.size());
    const int n = convex_overlap_polygon(view(p), view(q), buf.data());
    if (ex.mass.area < 1e-6 * a_min) // generic cases only; slivers are covered above
      continue;
    ++tested;
    ASSERT_GE(n, 3) << "case " << t;
    buf.resize(n);
    EXPECT_TRUE(is_convex_ccw(view(buf))) << "case " << t;
    EXPECT_NEAR(signed_area(view(buf)), ex.mass.area, 1e-12 * a_min);
    // Same vertices, both ways.
    const double tol = 1e-10 * std::sqrt(a_min);
    EXPECT_EQ(n, static_cast<int>(ex.vertices.size())) << "case " << t;
    for (const EPoint& e : ex.vertices) {
      double d = 1e300;
      for (const Vec2& x : buf)
        d = std::min(d, (x - to_vec(e)).norm());
      EXPECT_LE(d, tol) << "case " << t;
    }
    for (const Vec2& x : buf) {
      double d = 1e300;
      for (const EPoint& e : ex.vertices)
        d = std::min(d, (x - to_vec(e)).norm());
      EXPECT_LE(d, tol) << "case " << t;
    }
  }
  EXPECT_GT(tested, 500);
}

// ---------------------------------------------------------------------------------------------
// Exact degeneracies: polygons with vertices on a small integer grid share edge lines, have
// vertices on each other's edges and common vertices. All arithmetic of the inputs is exact.

TEST(Overlap, DegenerateGridPairsMatchTheExactIntersection) {
  Rng rng(61);
  auto grid_polygon = [&rng]() {
    for (;;) {
      Poly pts;
      const int n = rng.integer(3, 8);
      for (int i = 0; i < n; ++i)
        pts.emplace_back(rng.integer(0, 4), rng.integer(0, 4));
      Poly h = hull(pts);
      if (h.size() >= 3 && is_convex_ccw(view(h)))
        return h;
    }
  };
  int touching = 0, overlapping = 0;
  for (int t = 0; t < 3000; ++t) {
    const Poly p = grid_polygon();
    const Poly q = translated(grid_polygon(), Vec2(rng.integer(-3, 3), rng.integer(-3, 3)));
    const ExactIntersection ex = exact_intersection(p, q);
    SCOPED_TRACE(testing::Message() << "grid case " << t << ", exact area " << ex.mass.area);
    Overlap o;
    const Vec2 ref = centroid(view(q)) - centroid(view(p)) + Vec2(1e-3, 2e-3); // never zero
    const bool hit = convex_overlap(view(p), view(q), ref, o);
    std::vector<Vec2> buf(p.size() + q.size());
    const int n = convex_overlap_polygon(view(p), view(q), buf.data());
    const double a_min = std::min(signed_area(view(p)), signed_area(view(q)));
    if (ex.mass.area == 0.0) {
      // Disjoint, or touching along an edge or at a vertex: no overlap (up to round-off).
      const EPolygon ep = exact(p), eq = exact(q);
      bool touch = false;
      for (const Vec2& x : p)
        touch |= eq.bounded_side(exact(x)) == CGAL::ON_BOUNDARY;
      for (const Vec2& x : q)
        touch |= ep.bounded_side(exact(x)) == CGAL::ON_BOUNDARY;
      touching += touch;
      if (hit)
        EXPECT_LE(o.area, 1e-14 * a_min);
      else
        EXPECT_EQ(n, 0);
      continue;
    }
    ++overlapping;
    ASSERT_TRUE(hit);
    EXPECT_NEAR(o.area, ex.mass.area, 1e-14 * a_min);
    EXPECT_LE((o.centroid - ex.mass.centroid).norm(), 1e-14 * std::sqrt(a_min));
    EXPECT_NEAR(o.normal.norm(), 1.0, 1e-14);
    if (!ex.crossings.empty()) // boundaries cross somewhere away from the vertices
      EXPECT_GE(o.crossings, 2);
    // The overlap polygon: convex, counter-clockwise, the exact vertices (it may keep vertices
    // that are exactly collinear, e.g. where the two boundaries run along the same line).
    ASSERT_GE(n, 3);
    buf.resize(n);
    std::vector<EPoint> ebuf;
    for (const Vec2& x : buf)
      ebuf.push_back(exact(x));
    const std::vector<EPoint> stripped = strip_collinear(ebuf);
    EXPECT_EQ(stripped.size(), ex.vertices.size());
    for (const EPoint& e : ex.vertices) {
      double d = 1e300;
      for (const Vec2& x : buf)
        d = std::min(d, (x - to_vec(e)).norm());
      EXPECT_LE(d, 1e-14 * std::sqrt(a_min));
    }
    EXPECT_GT(signed_area(view(buf)), 0.0);
    for (int i = 0; i < n; ++i) // convex: no right turn (collinear allowed here)
      EXPECT_GE(cross(buf[(i + 1) % n] - buf[i], buf[(i + 2) % n] - buf[(i + 1) % n]),
                -1e-14 * a_min);
  }
  EXPECT_GT(touching, 100);
  EXPECT_GT(overlapping, 1000);
}
