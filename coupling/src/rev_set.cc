#include <algorithm>
#include <cmath>
#include <cosmic/coupling/rev_set.h>
#include <stdexcept>
#include <string>

namespace cosmic::coupling {

double mean_equal_area_diameter(const micro::ContactNetworkSnapshot& s) {
  const std::size_t n = s.grain_count();
  if (n == 0 || s.vertex_offset.size() != n + 1)
    return 0.0;
  double sum = 0.0;
  for (std::size_t g = 0; g < n; ++g) {
    double a2 = 0.0; // twice the signed area (CCW positive)
    const int b = s.vertex_offset[g], e = s.vertex_offset[g + 1];
    for (int k = b; k < e; ++k)
      a2 += micro::cross(s.vertices[k], s.vertices[k + 1 < e ? k + 1 : b]);
    sum += 2.0 * std::sqrt(std::abs(0.5 * a2) / M_PI);
  }
  return sum / static_cast<double>(n);
}

int RevSet::add(int basis, double radius, const std::vector<Vec2>& reference_centre, int size_tag,
                double rim_width) {
  if (!(rim_width >= 0))
    rim_width = radius;
  const int n = static_cast<int>(reference_centre.size());
  if (basis < 0 || basis >= n)
    throw std::invalid_argument("RevSet::add: basis grain " + std::to_string(basis) +
                                " out of range [0, " + std::to_string(n) + ")");
  if (!(radius > 0.0))
    throw std::invalid_argument("RevSet::add: the REV radius must be > 0");
  // Comparing the whole state per REV would cost more than finding the members: the data
  // pointer or (for copies) the first and last centres must match.
  if (size() > 0 && (reference_centre.size() != reference_.size() ||
                     (reference_centre.data() != reference_.data() && n > 0 &&
                      (reference_centre.front() != reference_.front() ||
                       reference_centre.back() != reference_.back()))))
    throw std::invalid_argument("RevSet::add: all REVs must be made on the same reference state");
  if (size() == 0)
    reference_ = reference_centre;
  grain_count_ = n;
  const Vec2 c = reference_centre[basis];
  const double r2 = radius * radius;
  struct Member {
    double distance, angle; ///< reference distance and angle in [0, 2 pi) about the basis
    int grain;
  };
  std::vector<Member> m;
  for (int g = 0; g < n; ++g) {
    if (g == basis || inside_rev(reference_centre[g], c, r2)) {
      const Vec2 v = reference_centre[g] - c;
      // Angles start on the +x axis, like the evaluator's pseudo-angle.
      const double t = std::atan2(v.y(), v.x());
      m.push_back({v.norm(), t < 0 ? t + 2 * M_PI : t, g});
    }
  }
  std::sort(m.begin(), m.end(), [](const Member& a, const Member& b) {
    return a.distance != b.distance ? a.distance > b.distance : a.grain < b.grain;
  });
  // The rim (a prefix now) in angular order: the evaluator then meets the boundary particles
  // nearly in polygon order and its insertion sort costs little.
  const auto rim_end = std::find_if(
      m.begin(), m.end(), [&](const Member& e) { return e.distance < radius - rim_width; });
  std::stable_sort(m.begin(), rim_end,
                   [](const Member& a, const Member& b) { return a.angle < b.angle; });
  tail_begin_.push_back(static_cast<std::int32_t>(rim_end - m.begin()));
  for (const Member& e : m) {
    members_.push_back(e.grain);
    member_distance_.push_back(e.distance);
  }
  member_offset_.push_back(static_cast<std::int64_t>(members_.size()));
  basis_.push_back(basis);
  radius_.push_back(radius);
  tag_.push_back(size_tag);
  return size() - 1;
}

} // namespace cosmic::coupling
