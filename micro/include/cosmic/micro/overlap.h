#pragma once
/// @file overlap.h
/// Overlap of two convex polygons, and of a convex polygon with a wall half-plane: the kernel of
/// the area-overlap contact law (docs/method.md section 2).

#include <cosmic/micro/polygon.h>

namespace cosmic::micro {

/// Geometry of an overlap region.
struct Overlap {
  double area = 0.0;       ///< area A of the overlap polygon [m^2]
  Vec2 centroid{0, 0};     ///< its centroid x_c: the contact point
  Vec2 chord_a{0, 0};      ///< first boundary crossing point
  Vec2 chord_b{0, 0};      ///< second boundary crossing point
  Vec2 normal{0, 0};       ///< unit normal, perpendicular to the chord, pointing from P to Q
  double chord_length = 0; ///< |chord_b - chord_a| (dA/d(indentation) for a flat contact)
  int crossings = 0;       ///< number of boundary crossings found (2 in the regular case)
};

/// A convex polygon with what the overlap kernel can use precomputed: the unit outward normals of
/// its edges (normal[k] belongs to the edge v[k] -> v[k+1]) and a circle that contains it.
struct ConvexShape {
  const Vec2* v = nullptr;
  const Vec2* normal = nullptr;
  int n = 0;
  Vec2 centre{0, 0};
  double radius = 0; ///< every vertex lies within radius of centre
};

/// Overlap of convex polygons p and q (both counter-clockwise).
///
/// Returns false (and leaves `out` undefined) when they do not overlap with positive area.
/// `reference_direction` (typically centroid(q) - centroid(p)) orients the normal, and gives it
/// in the degenerate cases: no crossing (one polygon inside the other) uses it as the normal.
/// With more than two crossings the two farthest apart define the chord.
/// Exact up to round-off: clipping p by the edge lines of q that actually cut it.
bool convex_overlap(PolygonView p, PolygonView q, const Vec2& reference_direction, Overlap& out);

/// The same with precomputed edge normals and bounding circles: the form the force loop calls.
/// Most edge lines of q are then dismissed with one dot product against p's bounding circle.
bool convex_overlap(const ConvexShape& p, const ConvexShape& q, const Vec2& reference_direction,
                    Overlap& out);

/// Fills normal[k] with the unit outward normal of edge k of the counter-clockwise polygon p.
void edge_normals(PolygonView p, Vec2* normal);

/// Overlap of convex polygon p with the solid half-plane {x : (x - point) . inward_normal < 0},
/// the wall whose free side is where inward_normal points. The normal of the result is
/// -inward_normal (from the grain into the wall), the chord lies on the wall line.
bool halfplane_overlap(PolygonView p, const Vec2& point, const Vec2& inward_normal, Overlap& out);

/// The overlap polygon itself (vertices counter-clockwise) written to `out_vertices`, which must
/// hold p.n + q.n entries; returns the vertex count, 0 when convex_overlap would return false
/// (no overlap with positive area). Exactly repeated vertices (a vertex of one polygon on the
/// boundary of the other) are emitted once. For tests and output.
int convex_overlap_polygon(PolygonView p, PolygonView q, Vec2* out_vertices);

} // namespace cosmic::micro
