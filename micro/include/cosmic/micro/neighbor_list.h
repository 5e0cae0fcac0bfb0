#pragma once
/// @file neighbor_list.h
/// Verlet list with a skin, built in O(N) with a cell list: all grain pairs whose bounding
/// circles are closer than `skin`, and all grain–wall pairs closer than `skin`. Rebuilt only when
/// some grain (or wall) has moved far enough that a pair outside the list could touch. The list
/// is sorted by (i, j), so it does not depend on the build history, and each pair carries its
/// contact history (the tangential spring), merged across rebuilds.

#include <cosmic/micro/walls.h>
#include <cstdint>
#include <vector>

namespace cosmic::micro {

struct ContactPair {
  std::int32_t i; ///< grain
  std::int32_t j; ///< grain (> i), or -1 - w for wall w
  double spring;  ///< tangential spring elongation: contact history [m]
};

class NeighborList {
public:
  double skin = 0; ///< [m]
  std::vector<ContactPair> pairs;
  std::vector<Vec2> reference_position;   ///< centres at the last build
  std::array<double, 4> reference_wall{}; ///< wall coordinates at the last build
  std::int64_t builds = 0;

  /// True if a pair outside the list could have come into contact since the last build.
  bool needs_update(const std::vector<Vec2>& x, const Walls* walls) const;

  /// Rebuilds the list; `bounding_radius[g]` is the circumradius of grain g about its centre.
  void build(const std::vector<Vec2>& x, const std::vector<double>& bounding_radius,
             const Walls* walls);

private:
  std::vector<std::int32_t> cell_head_, next_;
  std::vector<ContactPair> previous_;
};

} // namespace cosmic::micro
