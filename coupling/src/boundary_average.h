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

/// The derivatives of <T> (61) and <m> (67)_2 along one direction of change of the entries:
/// d_entry[k] is the derivative of entry[k] (the same order as `entry`). The polygon order is
/// that of the average_boundary call that produced `r` and `xc` from the same entries with the
/// same `scratch`, and r must be ok. Exact: the linearization of the shoelace area and centroid
/// and of the sums, at fixed polygon order. `d_volume`, if given, receives dV_R.
void average_boundary_derivative(const BoundaryEntry* entry, const BoundaryEntry* d_entry, int nb,
                                 const AverageScratch& scratch, const RevResult& r, const Vec2& xc,
                                 Eigen::Matrix2d& d_stress, Vec2& d_couple,
                                 double* d_volume = nullptr);

/// Sets the quantities that would divide by V_R to NaN.
void set_nan(RevResult& r);

} // namespace cosmic::coupling::detail
