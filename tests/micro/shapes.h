#pragma once
// Small shape factories shared by the micro tests.
#include <cmath>
#include <cosmic/micro/conventions.h>
#include <random>
#include <vector>

namespace cosmic::micro::test {

/// Regular n-gon of circumradius r about c, first vertex at angle a0, counter-clockwise.
inline std::vector<Vec2> regular_polygon(int n, double r, const Vec2& c, double a0 = 0.0) {
  std::vector<Vec2> v;
  for (int k = 0; k < n; ++k) {
    const double a = a0 + 2.0 * M_PI * k / n;
    v.push_back(c + r * Vec2(std::cos(a), std::sin(a)));
  }
  return v;
}

/// Axis-aligned rectangle [x0, x1] x [y0, y1], counter-clockwise.
inline std::vector<Vec2> rectangle(double x0, double y0, double x1, double y1) {
  return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
}

/// A random convex polygon: sorted random angles on an ellipse, rotated, about c.
inline std::vector<Vec2> random_convex(std::mt19937_64& rng, const Vec2& c, double size) {
  std::uniform_int_distribution<int> nv(3, 10);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const int n = nv(rng);
  std::vector<double> ang(n);
  for (auto& a : ang)
    a = 2.0 * M_PI * u(rng);
  std::sort(ang.begin(), ang.end());
  const double ax = size * (0.6 + 0.8 * u(rng)), ay = size * (0.6 + 0.8 * u(rng));
  const double rot = 2.0 * M_PI * u(rng);
  std::vector<Vec2> v;
  for (int k = 0; k < n; ++k) {
    if (k > 0 && ang[k] - ang[k - 1] < 1e-3)
      continue;
    const Vec2 p(ax * std::cos(ang[k]), ay * std::sin(ang[k]));
    v.push_back(c + rotate(p, std::cos(rot), std::sin(rot)));
  }
  if (v.size() < 3)
    return regular_polygon(5, size, c, rot);
  return v;
}

} // namespace cosmic::micro::test
