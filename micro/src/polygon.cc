#include <algorithm>
#include <cmath>
#include <cosmic/micro/polygon.h>

namespace cosmic::micro {

double signed_area(PolygonView p) {
  // Shoelace formula about the first vertex, which keeps round-off relative to the polygon size.
  double a2 = 0.0;
  const Vec2 o = p.v[0];
  for (int i = 1; i + 1 < p.n; ++i)
    a2 += cross(p.v[i] - o, p.v[i + 1] - o);
  return 0.5 * a2;
}

Vec2 centroid(PolygonView p) {
  const Vec2 o = p.v[0];
  double a2 = 0.0;
  Vec2 s(0, 0);
  for (int i = 1; i + 1 < p.n; ++i) {
    const Vec2 a = p.v[i] - o, b = p.v[i + 1] - o;
    const double w = cross(a, b);
    a2 += w;
    s += w * (a + b);
  }
  return o + s / (3.0 * a2);
}

double polar_moment_about_centroid(PolygonView p) {
  const Vec2 o = p.v[0];
  double a2 = 0.0, j12 = 0.0;
  Vec2 s(0, 0);
  for (int i = 0; i < p.n; ++i) {
    const Vec2 a = p.v[i] - o, b = p.v[(i + 1) % p.n] - o;
    const double w = cross(a, b);
    a2 += w;
    s += w * (a + b);
    j12 += w * (a.squaredNorm() + a.dot(b) + b.squaredNorm());
  }
  const double area = 0.5 * a2;
  const Vec2 c = s / (3.0 * a2); // relative to o
  return j12 / 12.0 - area * c.squaredNorm();
}

double equal_area_radius(PolygonView p) {
  return std::sqrt(std::abs(signed_area(p)) / M_PI);
}

double circumradius(PolygonView p, const Vec2& c) {
  double r2 = 0.0;
  for (int i = 0; i < p.n; ++i)
    r2 = std::max(r2, (p.v[i] - c).squaredNorm());
  return std::sqrt(r2);
}

bool is_convex_ccw(PolygonView p, double rel_tol) {
  if (p.n < 3)
    return false;
  double scale = 0.0;
  for (int i = 0; i < p.n; ++i)
    scale = std::max(scale, (p.v[(i + 1) % p.n] - p.v[i]).squaredNorm());
  for (int i = 0; i < p.n; ++i) {
    const Vec2& a = p.v[i];
    const Vec2& b = p.v[(i + 1) % p.n];
    const Vec2& c = p.v[(i + 2) % p.n];
    if (cross(b - a, c - b) <= rel_tol * scale)
      return false;
  }
  return true;
}

} // namespace cosmic::micro
