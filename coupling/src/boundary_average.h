#pragma once
// The second half of an REV evaluation, shared by the Homogenizer and the REV material point:
// from the boundary particles' contributions to the boundary polygon, V_R and the averages
// (61), (67) of homogenization.h. Internal to the coupling library.
#include <cosmic/coupling/homogenization.h>
#include <vector>

namespace cosmic::coupling::detail {

/// What one boundary particle contributes, relative to the REV's provisional origin.
struct BoundaryEntry {
  Vec2 x;      ///< centre relative to the origin
  Vec2 f;      ///< f^(i), (49)
  double mbar; ///< mbar^(i), (51)
};

struct SortKey {
  double angle, distance;
  int index;
};

/// Work arrays of average_boundary; `reserve` once for the largest REV.
struct AverageScratch {
  std::vector<BoundaryEntry> sorted;
  std::vector<SortKey> keys, merged;
  void reserve(std::size_t n) {
    if (sorted.size() < n) {
      sorted.resize(n);
      keys.resize(n);
      merged.resize(n);
    }
  }
};

/// The averages of an REV from its nb boundary entries (positions relative to `origin`, the
/// REV's provisional origin in the current frame); `radius` [m] scales the zero-area test.
/// Entries [0, n_rim) should be nearly in angular order (fast path), the rest in any order.
/// Fills out.boundary_particles, status, volume, centroid, stress, couple_stress,
/// stress_moment and the imbalances (NaN averages unless ok) and, if ok, `xc`, the polygon
/// centroid relative to the origin. Returns whether the REV is ok. Every sum runs in polygon
/// order, so the result does not depend on the order of the entries, except through the pole
/// of the angular order (their mean, summed in the given order): a last-bit change of it can
/// swap two entries at equal angle to round-off and so change the last bits of the sums.
bool average_boundary(const BoundaryEntry* entry, int nb, int n_rim, const Vec2& origin,
                      double radius, AverageScratch& scratch, RevResult& out, Vec2& xc);

/// Sets the quantities that would divide by V_R to NaN.
void set_nan(RevResult& r);

} // namespace cosmic::coupling::detail
