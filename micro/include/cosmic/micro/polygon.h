#pragma once
/// @file polygon.h
/// Geometry of one convex polygon: area, centroid, second moment, equal-area radius.

#include <cosmic/micro/conventions.h>
#include <vector>

namespace cosmic::micro {

/// Largest vertex count of a grain. Keeps the overlap kernel free of allocation.
inline constexpr int max_polygon_vertices = 32;

/// A non-owning view of a convex polygon: n vertices in counter-clockwise order.
struct PolygonView {
  const Vec2* v = nullptr;
  int n = 0;
};

inline PolygonView view(const std::vector<Vec2>& vertices) {
  return {vertices.data(), static_cast<int>(vertices.size())};
}

/// Signed area (positive for counter-clockwise order).
double signed_area(PolygonView p);

/// Area centroid. Requires a non-zero area.
Vec2 centroid(PolygonView p);

/// Polar second moment of area about the centroid, J = integral |x - c|^2 dA  [m^4].
/// The moment of inertia of a grain of density rho is rho * J (per unit thickness).
double polar_moment_about_centroid(PolygonView p);

/// Radius of the circle of equal area, sqrt(A / pi).
double equal_area_radius(PolygonView p);

/// Largest distance from point c to a vertex.
double circumradius(PolygonView p, const Vec2& c);

/// True if the polygon is strictly convex and counter-clockwise (within a relative tolerance).
bool is_convex_ccw(PolygonView p, double rel_tol = 1e-12);

} // namespace cosmic::micro
