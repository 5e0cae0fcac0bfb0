#pragma once
/// @file rev_set.h
/// Representative elementary volumes (REVs) of the seed paper (section 6.3): a circle of radius
/// r_R around a basis particle; its members are the grains whose mass centres lie inside the
/// circle in a reference state. Membership is fixed when the REV is made (as in the seed); the
/// boundary particles are re-derived from the current contacts at every evaluation
/// (homogenization.h).
///
/// REV_n has diameter n mean equal-area grain diameters: r_R = n d / 2.
/// Conventions: see cosmic/micro/conventions.h.

#include <cosmic/micro/conventions.h>
#include <cosmic/micro/snapshot.h>
#include <cstdint>
#include <vector>

namespace cosmic::coupling {

using micro::Vec2;

/// The membership test of an REV around reference centre `centre` with squared radius `r2`,
/// applied to a reference centre `x`. The one definition used to make the member lists and, by
/// the evaluator, to classify contact partners, so that both agree to the bit.
/// The coupling library is compiled with -ffp-contract=off, so that the expression rounds the
/// same wherever it is inlined.
inline bool inside_rev(double x, double y, double cx, double cy, double r2) {
  const double dx = x - cx, dy = y - cy;
  return dx * dx + dy * dy < r2;
}
inline bool inside_rev(const Vec2& x, const Vec2& centre, double r2) {
  return inside_rev(x.x(), x.y(), centre.x(), centre.y(), r2);
}
/// The complement of inside_rev for every number, and false for a NaN coordinate.
inline bool outside_rev(double x, double y, double cx, double cy, double r2) {
  const double dx = x - cx, dy = y - cy;
  return dx * dx + dy * dy >= r2;
}

/// Mean equal-area diameter d = mean of 2 sqrt(A_g / pi) over the grains of a snapshot, with the
/// polygon areas A_g computed from the snapshot's vertices [m]. 0 for an empty snapshot.
double mean_equal_area_diameter(const micro::ContactNetworkSnapshot& s);

/// Many REVs over one packing, stored flat: what the evaluator needs, built once.
class RevSet {
public:
  /// Adds an REV around grain `basis` with radius `radius` [m]; members are the grains g with
  /// |reference_centre[g] - reference_centre[basis]| < radius (the basis grain always belongs).
  /// `size_tag` is a free label (e.g. the n of REV_n). `rim_width` [m] only affects speed:
  /// members within it of the circle are stored in angular order, so that the boundary
  /// particles come out nearly sorted (about 2.5 d is right; the default, the radius, stores
  /// all members so). Returns the REV's index.
  int add(int basis, double radius, const std::vector<Vec2>& reference_centre, int size_tag = 0,
          double rim_width = -1);

  int size() const { return static_cast<int>(basis_.size()); }
  int grain_count() const { return grain_count_; }
  int basis(int r) const { return basis_[r]; }
  double radius(int r) const { return radius_[r]; }
  int size_tag(int r) const { return tag_[r]; }
  int member_count(int r) const { return member_offset_[r + 1] - member_offset_[r]; }
  /// Members of REV r: first those with reference distance >= radius - rim_width from the
  /// basis particle, in order of their reference angle about it; then the others by decreasing
  /// reference distance (ties by grain id).
  const std::int32_t* members_begin(int r) const { return members_.data() + member_offset_[r]; }
  const std::int32_t* members_end(int r) const { return members_.data() + member_offset_[r + 1]; }
  /// Index (into the member list of REV r) of the first member after the rim, i.e. of the
  /// decreasing-distance part.
  int tail_begin(int r) const { return tail_begin_[r]; }
  /// Reference distance of each member from the basis particle, parallel to the members [m].
  const double* member_distance_begin(int r) const {
    return member_distance_.data() + member_offset_[r];
  }
  /// The reference centres the memberships were computed from.
  const std::vector<Vec2>& reference_centre() const { return reference_; }
  /// Total number of (REV, member) pairs.
  std::size_t total_members() const { return members_.size(); }

private:
  int grain_count_ = 0;
  std::vector<std::int32_t> basis_, tag_, tail_begin_;
  std::vector<double> radius_;
  std::vector<std::int64_t> member_offset_{0};
  std::vector<std::int32_t> members_;
  std::vector<double> member_distance_;
  std::vector<Vec2> reference_;
};

} // namespace cosmic::coupling
