#pragma once
/// @file local_strain.h
/// The strain a neighbourhood of grains has undergone between two snapshots of a run: the
/// displacement gradient that best maps the neighbours' reference offsets to their current
/// ones. It is what an REV at the neighbourhood's centre would be asked (its boundary moves
/// by u = gamma X), so the DEM's local dilatancy can be set beside the REVs' (docs/fe2.md).

#include <Eigen/Core>
#include <Eigen/LU>
#include <cosmic/micro/snapshot.h>
#include <vector>

namespace cosmic::apps {

struct LocalStrain {
  std::size_t grain = 0; ///< the centre grain
  micro::Vec2 position;  ///< its reference centre [m]
  /// H minimizing sum_j |(x_j - x_i) - (I + H)(X_j - X_i)|^2 over the neighbours j of grain i
  /// (reference centres X within `radius` of X_i; x: current centres) [-].
  Eigen::Matrix2d H = Eigen::Matrix2d::Zero();
  int neighbours = 0;

  double volumetric() const { return H.trace(); } ///< eps_v = H11 + H22 (small strain)
  /// J - 1 = det(I + H) - 1, the area change at finite strain (rotation-free).
  double area_change() const { return (Eigen::Matrix2d::Identity() + H).determinant() - 1; }
  /// The engineering shear of the symmetric part: 2 sqrt(((H11 - H22) / 2)^2 + e12^2).
  double shear() const;
};

/// Every grain of `reference` whose neighbourhood of `radius` lies inside the reference walls
/// (and has a non-degenerate spread of neighbours), matched by index with `current`. Throws
/// std::invalid_argument if the grain counts differ or radius <= 0.
std::vector<LocalStrain> local_strains(const micro::ContactNetworkSnapshot& reference,
                                       const micro::ContactNetworkSnapshot& current, double radius);

} // namespace cosmic::apps
