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

#include <CGAL/Boolean_set_operations_2.h>
#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_2.h>
#include <CGAL/Polygon_with_holes_2.h>
#include <CGAL/convex_hull_2.h>
#include <algorithm>
#include <cmath>
#include <cosmic/micro/overlap.h>
#include <cosmic/micro/polygon.h>
#include <cstdio>
#include <gtest/gtest.h>
#include <iterator>
#include <random>
#include <vector>

using namespace cosmic::micro;

namespace {

using EK = CGAL::Exact_predicates_exact_constructions_kernel;
using IK = CGAL::Exact_predicates_inexact_constructions_kernel;
using EPoint = EK::Point_2;
using EPolygon = CGAL::Polygon_2<EK>;
using EPolygonWithHoles = CGAL::Polygon_with_holes_2<EK>;
using FT = EK::FT;

using Poly = std::vector<Vec2>;

// ---------------------------------------------------------------------------------------------
// Random numbers and random convex polygons

struct Rng {
  std::mt19937_64 g;
  explicit Rng(std::uint64_t seed) : g(seed) {}
  double u01() { return static_cast<double>(g() >> 11) * 0x1.0p-53; }
  double uniform(double a, double b) { return a + (b - a) * u01(); }
  int integer(int a, int b) { return a + static_cast<int>(u01() * (b - a + 1)); } // [a, b]
  Vec2 unit() {
    const double t = uniform(0.0, 2.0 * M_PI);
    return Vec2(std::cos(t), std::sin(t));
  }
};

/// Convex hull (exact predicates: strictly convex, counter-clockwise) of points.
Poly hull(const Poly& pts) {
  std::vector<IK::Point_2> in, out;
  for (const Vec2& x : pts)
    in.emplace_back(x.x(), x.y());
  CGAL::convex_hull_2(in.begin(), in.end(), std::back_inserter(out));
  Poly h;
  for (const auto& x : out)
    h.emplace_back(x.x(), x.y());
  return h;
}

/// A random convex polygon with 3..12 vertices, "radius" about r, centred near c: the hull of
/// points at random angles on a randomly stretched and rotated, slightly rough ellipse.
Poly random_convex(Rng& rng, const Vec2& c, double r) {
  for (;;) {
    const int n = rng.integer(3, 12);
    const double stretch = rng.uniform(0.4, 1.0);
    const Vec2 axis = rng.unit();
    Poly pts;
    for (int i = 0; i < n; ++i) {
      const double t = rng.uniform(0.0, 2.0 * M_PI);
      const double rho = r * rng.uniform(0.8, 1.0);
      const Vec2 local(rho * std::cos(t), stretch * rho * std::sin(t));
      pts.push_back(c + rotate(local, axis.x(), axis.y()));
    }
    Poly h = hull(pts);
    if (h.size() >= 3 && is_convex_ccw(view(h)) && signed_area(view(h)) > 0.02 * r * r)
      return h;
  }
}

double diameter(const Poly& p) {
  double d = 0.0;
  for (const Vec2& a : p)
    for (const Vec2& b : p)
      d = std::max(d, (a - b).norm());
  return d;
}

/// max over p of x . n
double support(const Poly& p, const Vec2& n) {
  double s = -1e300;
  for (const Vec2& x : p)
    s = std::max(s, x.dot(n));
  return s;
}

Poly translated(const Poly& p, const Vec2& t) {
  Poly q = p;
  for (Vec2& x : q)
    x += t;
  return q;
}

double distance_to_segment(const Vec2& x, const Vec2& a, const Vec2& b) {
  const Vec2 e = b - a;
  const double t = std::clamp((x - a).dot(e) / e.squaredNorm(), 0.0, 1.0);
  return (x - (a + t * e)).norm();
}

double distance_to_boundary(const Vec2& x, const Poly& p) {
  double d = 1e300;
  for (std::size_t i = 0; i < p.size(); ++i)
    d = std::min(d, distance_to_segment(x, p[i], p[(i + 1) % p.size()]));
  return d;
}

// ---------------------------------------------------------------------------------------------
// Exact reference

EPoint exact(const Vec2& x) {
  return EPoint(x.x(), x.y());
}

/// Rounds an exact number to double. (CGAL::to_double on a lazy number alone would round its
/// interval approximation, which can be far less accurate.)
double rounded(const FT& x) {
  return CGAL::to_double(CGAL::exact(x));
}

EPolygon exact(const Poly& p) {
  EPolygon e;
  for (const Vec2& x : p)
    e.push_back(exact(x));
  return e;
}

/// Exact area and centroid of a simple CCW polygon given by exact points, rounded once.
struct ExactMass {
  double area = 0.0;
  Vec2 centroid{0, 0};
};

ExactMass exact_mass(const std::vector<EPoint>& v) {
  FT a2 = 0, sx = 0, sy = 0;
  for (std::size_t i = 0; i < v.size(); ++i) {
    const EPoint& a = v[i];
    const EPoint& b = v[(i + 1) % v.size()];
    const FT w = a.x() * b.y() - a.y() * b.x();
    a2 += w;
    sx += w * (a.x() + b.x());
    sy += w * (a.y() + b.y());
  }
  ExactMass m;
  m.area = rounded(a2 / 2);
  if (a2 != 0)
    m.centroid = Vec2(rounded(sx / (3 * a2)), rounded(sy / (3 * a2)));
  return m;
}

/// Removes exactly collinear vertices (the Boolean operations may keep some).
std::vector<EPoint> strip_collinear(std::vector<EPoint> v) {
  bool changed = true;
  while (changed && v.size() >= 3) {
    changed = false;
    for (std::size_t i = 0; i < v.size(); ++i) {
      const EPoint& a = v[(i + v.size() - 1) % v.size()];
      const EPoint& c = v[(i + 1) % v.size()];
      if (v[i] == c || CGAL::collinear(a, v[i], c)) {
        v.erase(v.begin() + static_cast<std::ptrdiff_t>(i));
        changed = true;
        break;
      }
    }
  }
  return v;
}

/// The exact intersection of two convex polygons: its vertices (CCW, no collinear ones; empty
/// if the intersection has no interior), and the vertices that are boundary crossings (neither
/// a vertex of p nor of q).
struct ExactIntersection {
  std::vector<EPoint> vertices;
  std::vector<EPoint> crossings;
  ExactMass mass;
};

ExactIntersection exact_intersection(const Poly& p, const Poly& q) {
  const EPolygon ep = exact(p), eq = exact(q);
  std::vector<EPolygonWithHoles> result;
  CGAL::intersection(ep, eq, std::back_inserter(result));
  ExactIntersection x;
  EXPECT_LE(result.size(), 1u); // convex polygons meet in one convex piece
  if (result.empty())
    return x;
  EXPECT_EQ(result[0].number_of_holes(), 0u);
  const EPolygon& outer = result[0].outer_boundary();
  std::vector<EPoint> v(outer.vertices_begin(), outer.vertices_end());
  if (outer.orientation() == CGAL::CLOCKWISE)
    std::reverse(v.begin(), v.end());
  x.vertices = strip_collinear(v);
  for (const EPoint& e : x.vertices) {
    const bool of_p = std::find(ep.vertices_begin(), ep.vertices_end(), e) != ep.vertices_end();
    const bool of_q = std::find(eq.vertices_begin(), eq.vertices_end(), e) != eq.vertices_end();
    if (!of_p && !of_q)
      x.crossings.push_back(e);
  }
  x.mass = exact_mass(x.vertices);
  return x;
}

Vec2 to_vec(const EPoint& e) {
  return Vec2(rounded(e.x()), rounded(e.y()));
}

ExactMass exact_mass(const Poly& p) {
  std::vector<EPoint> v;
  for (const Vec2& x : p)
    v.push_back(exact(x));
  return exact_mass(v);
}

/// Exact clip of p by the solid half-plane {(x - point) . n < 0}.
std::vector<EPoint> exact_halfplane_clip(const Poly& p, const Vec2& point, const Vec2& n) {
  const EK::Vector_2 en(n.x(), n.y());
  const EPoint ep = exact(point);
  std::vector<EPoint> in, out;
  std::vector<FT> s;
  for (const Vec2& x : p) {
    in.push_back(exact(x));
    s.push_back((in.back() - ep) * en);
  }
  for (std::size_t i = 0; i < in.size(); ++i) {
    const std::size_t j = (i + 1) % in.size();
    if (s[i] <= 0)
      out.push_back(in[i]);
    if ((s[i] < 0 && s[j] > 0) || (s[i] > 0 && s[j] < 0)) {
      const FT t = s[i] / (s[i] - s[j]);
      out.push_back(in[i] + t * (in[j] - in[i]));
    }
  }
  return strip_collinear(out);
}

// ---------------------------------------------------------------------------------------------
// Checks shared by several tests

/// Worst errors seen, printed at the end of a test for the record.
struct Worst {
  double area = 0, centroid = 0, chord = 0;
  void print(const char* what) const {
    std::printf("[ errors   ] %s: area %.1e A_min, centroid %.1e L, chord %.1e L\n", what, area,
                centroid, chord);
  }
};

/// Compares convex_overlap(p, q) with the exact intersection. Returns the overlap (if any).
void check_pair(const Poly& p, const Poly& q, Worst& worst, const char* label, int index) {
  const double ap = signed_area(view(p)), aq = signed_area(view(q));
  const double a_min = std::min(ap, aq);
  const double L = std::sqrt(a_min);
  const double size = std::max(diameter(p), diameter(q));
  const Vec2 cp = centroid(view(p)), cq = centroid(view(q));
  const ExactIntersection ex = exact_intersection(p, q);
  Overlap o;
  const bool hit = convex_overlap(view(p), view(q), cq - cp, o);
  SCOPED_TRACE(testing::Message() << label << " case " << index << ", exact area " << ex.mass.area
                                  << ", A_min " << a_min);
  const double area_tol = 1e-12 * a_min;
  if (ex.vertices.empty()) {
    // No interior: no contact, or a round-off sliver.
    if (hit)
      EXPECT_LE(o.area, area_tol);
    return;
  }
  if (ex.mass.area <= area_tol) {
    if (hit)
      EXPECT_NEAR(o.area, ex.mass.area, area_tol);
    return;
  }
  ASSERT_TRUE(hit);
  EXPECT_NEAR(o.area, ex.mass.area, area_tol);
  worst.area = std::max(worst.area, std::abs(o.area - ex.mass.area) / a_min);
  const double c_err = (o.centroid - ex.mass.centroid).norm() / L;
  EXPECT_LE(c_err, ex.mass.area > 1e-8 * a_min ? 1e-10 : 1e-6);
  worst.centroid = std::max(worst.centroid, c_err);
  // Normal: unit in every case.
  EXPECT_NEAR(o.normal.norm(), 1.0, 1e-14);
  if (ex.crossings.empty()) {
    // Nested (or identical): no chord.
    EXPECT_EQ(o.crossings, 0);
    return;
  }
  if (ex.crossings.size() != 2)
    return;
  // The regular case: exactly two boundary crossings.
  EXPECT_EQ(o.crossings, 2);
  const Vec2 x0 = to_vec(ex.crossings[0]), x1 = to_vec(ex.crossings[1]);
  const double e = std::min(std::max((o.chord_a - x0).norm(), (o.chord_b - x1).norm()),
                            std::max((o.chord_a - x1).norm(), (o.chord_b - x0).norm())) /
                   L;
  EXPECT_LE(e, 1e-10);
  worst.chord = std::max(worst.chord, e);
  for (const Vec2& x : {o.chord_a, o.chord_b}) {
    EXPECT_LE(distance_to_boundary(x, p), 1e-12 * size);
    EXPECT_LE(distance_to_boundary(x, q), 1e-12 * size);
  }
  const Vec2 chord = o.chord_b - o.chord_a;
  EXPECT_NEAR(o.chord_length, chord.norm(), 1e-14 * size);
  if (o.chord_length > 1e-6 * size)
    EXPECT_LE(std::abs(o.normal.dot(chord)), 1e-12 * o.chord_length);
  EXPECT_GT(o.normal.dot(cq - cp), 0.0);
}

} // namespace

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
