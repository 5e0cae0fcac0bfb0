#pragma once
// The exact reference of the overlap tests: random convex polygons, CGAL's exact intersection
// (Exact_predicates_exact_constructions_kernel), and the comparison of convex_overlap with it.
// Included by test_overlap.cc (polygon pairs) and test_overlap_walls.cc (walls).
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

namespace cosmic::test::overlap {

using namespace cosmic::micro;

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
inline Poly hull(const Poly& pts) {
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
inline Poly random_convex(Rng& rng, const Vec2& c, double r) {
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

inline double diameter(const Poly& p) {
  double d = 0.0;
  for (const Vec2& a : p)
    for (const Vec2& b : p)
      d = std::max(d, (a - b).norm());
  return d;
}

/// max over p of x . n
inline double support(const Poly& p, const Vec2& n) {
  double s = -1e300;
  for (const Vec2& x : p)
    s = std::max(s, x.dot(n));
  return s;
}

inline Poly translated(const Poly& p, const Vec2& t) {
  Poly q = p;
  for (Vec2& x : q)
    x += t;
  return q;
}

inline double distance_to_segment(const Vec2& x, const Vec2& a, const Vec2& b) {
  const Vec2 e = b - a;
  const double t = std::clamp((x - a).dot(e) / e.squaredNorm(), 0.0, 1.0);
  return (x - (a + t * e)).norm();
}

inline double distance_to_boundary(const Vec2& x, const Poly& p) {
  double d = 1e300;
  for (std::size_t i = 0; i < p.size(); ++i)
    d = std::min(d, distance_to_segment(x, p[i], p[(i + 1) % p.size()]));
  return d;
}

// ---------------------------------------------------------------------------------------------
// Exact reference

inline EPoint exact(const Vec2& x) {
  return EPoint(x.x(), x.y());
}

/// Rounds an exact number to double. (CGAL::to_double on a lazy number alone would round its
/// interval approximation, which can be far less accurate.)
inline double rounded(const FT& x) {
  return CGAL::to_double(CGAL::exact(x));
}

inline EPolygon exact(const Poly& p) {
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

inline ExactMass exact_mass(const std::vector<EPoint>& v) {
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
inline std::vector<EPoint> strip_collinear(std::vector<EPoint> v) {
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

inline ExactIntersection exact_intersection(const Poly& p, const Poly& q) {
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

inline Vec2 to_vec(const EPoint& e) {
  return Vec2(rounded(e.x()), rounded(e.y()));
}

inline ExactMass exact_mass(const Poly& p) {
  std::vector<EPoint> v;
  for (const Vec2& x : p)
    v.push_back(exact(x));
  return exact_mass(v);
}

/// Exact clip of p by the solid half-plane {(x - point) . n < 0}.
inline std::vector<EPoint> exact_halfplane_clip(const Poly& p, const Vec2& point, const Vec2& n) {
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
inline void check_pair(const Poly& p, const Poly& q, Worst& worst, const char* label, int index) {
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

} // namespace cosmic::test::overlap
