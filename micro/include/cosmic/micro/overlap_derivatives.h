#pragma once
/// @file overlap_derivatives.h
/// The overlap of two convex polygons together with its derivatives with respect to the rigid
/// motions of both: what the exact Jacobian of the area-overlap contact law needs (docs/method.md
/// section 6). The plain kernel of overlap.h stays the one the time integration calls.
///
/// Motion parameters, in this order: w = (dx_p, dy_p, dtheta_p, dx_q, dy_q, dtheta_q). A
/// translation moves a polygon's vertices by (dx, dy); a rotation dtheta turns them about the
/// polygon's centre c (its mass centre), so that d(vertex)/d(theta) = e3 x (vertex - c).
///
/// How: the same clipping of p by the edge lines of q as overlap.h, carried out in forward-mode
/// dual numbers with six derivative components. Every vertex of the overlap polygon is then
/// differentiated along with its position: a vertex of p or of q moves with its polygon, a
/// crossing of an edge of p with an edge line of q moves as the intersection of two lines.
/// The area and centroid follow from the shoelace sums, the normal from the chord between the
/// two crossings that are farthest apart (as in overlap.h). The cut decisions are taken on the
/// values; the derivatives are those of the overlap topology of the current configuration
/// (one-sided where a vertex lies exactly on an edge line).

#include <Eigen/Core>
#include <cosmic/micro/overlap.h>

namespace cosmic::micro {

/// An overlap and its derivatives with respect to w (see the file comment).
struct OverlapDerivatives {
  Overlap value; ///< as convex_overlap returns it
  Eigen::Matrix<double, 1, 6> area = Eigen::Matrix<double, 1, 6>::Zero();     ///< dA/dw [m]
  Eigen::Matrix<double, 2, 6> centroid = Eigen::Matrix<double, 2, 6>::Zero(); ///< dx_c/dw
  Eigen::Matrix<double, 2, 6> normal = Eigen::Matrix<double, 2, 6>::Zero();   ///< dn/dw [1/m]
};

/// Overlap of the counter-clockwise convex polygons p (centre cp) and q (centre cq) and its
/// derivatives. The normal points from p to q; the reference direction of the degenerate cases
/// is cq - cp, as in the force loop of Sample. Returns false when there is no overlap of
/// positive area (then `out` is undefined).
bool convex_overlap_derivatives(PolygonView p, const Vec2& cp, PolygonView q, const Vec2& cq,
                                OverlapDerivatives& out);

} // namespace cosmic::micro
