#include "boundary_average.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace cosmic::coupling::detail {

namespace {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();

/// A monotone function of the polar angle of v in [0, 4): orders like atan2, without it.
double pseudo_angle(const Vec2& v) {
  const double s = std::abs(v.x()) + std::abs(v.y());
  // p in [-1, 1], decreasing with the angle on the upper half; the zero vector gets angle 0.
  const double p = s > 0.0 ? v.x() / s : 1.0;
  return v.y() >= 0 ? 1.0 - p : 3.0 + p;
}

bool key_less(const SortKey& p, const SortKey& q) {
  return p.angle != q.angle ? p.angle < q.angle : p.distance < q.distance;
}

/// Stable; fast on nearly sorted keys.
void insertion_sort(SortKey* first, SortKey* last) {
  if (last - first < 2)
    return;
  for (SortKey* i = first + 1; i < last; ++i) {
    const SortKey key = *i;
    SortKey* j = i;
    for (; j > first && key_less(key, *(j - 1)); --j)
      *j = *(j - 1);
    *j = key;
  }
}

} // namespace

void set_nan(RevResult& r) {
  r.volume = 0;
  r.centroid = Vec2(nan, nan);
  r.stress.setConstant(nan);
  r.couple_stress = Vec2(nan, nan);
  r.stress_moment = Vec2(nan, nan);
  r.moment_imbalance = nan;
  r.love_weber_stress.setConstant(nan);
  r.residual_bound = nan;
}

bool average_boundary(const BoundaryEntry* entry, int nb, int n_rim, const Vec2& origin,
                      double radius, AverageScratch& scratch, RevResult& out, Vec2& xc_out) {
  out.boundary_particles = nb;
  if (nb == 0) {
    set_nan(out);
    out.status = RevStatus::too_few_boundary_particles;
    return false;
  }
  // Order by angle about the mean of the boundary centres: unlike the basis particle (which
  // may itself be a boundary particle, at angle "0" whatever the frame), this pole turns
  // with the packing, so the polygon does not depend on the frame.
  Vec2 pole(0, 0);
  for (int k = 0; k < nb; ++k)
    pole += entry[k].x;
  pole /= static_cast<double>(nb);
  // Sort (angle, distance, index) keys, not the entries; ties (equal directions) are broken
  // by distance so the order is deterministic. The rim entries [0, n_rim) arrive in
  // reference angular order: nearly sorted up to a cyclic shift, which a rotation to the
  // smallest key removes before an insertion sort. The deeper ones are sorted apart and
  // merged in.
  auto& keys = scratch.keys;
  for (int k = 0; k < nb; ++k) {
    const Vec2 v = entry[k].x - pole;
    keys[k] = {pseudo_angle(v), v.squaredNorm(), k};
  }
  SortKey* const rim_end = keys.data() + n_rim;
  if (n_rim > 1)
    std::rotate(keys.data(), std::min_element(keys.data(), rim_end, key_less), rim_end);
  insertion_sort(keys.data(), rim_end);
  insertion_sort(rim_end, keys.data() + nb);
  if (n_rim < nb) {
    std::merge(keys.data(), rim_end, rim_end, keys.data() + nb, scratch.merged.data(), key_less);
    keys.swap(scratch.merged);
  }
  BoundaryEntry* const b = scratch.sorted.data();
  for (int k = 0; k < nb; ++k)
    b[k] = entry[keys[k].index];
  // Every sum runs in polygon order: the results do not depend on the order in which the
  // members were visited (member lists, thread count, fast or Love-Weber path).
  for (int k = 0; k < nb; ++k) {
    out.force_imbalance += b[k].f;
    out.boundary_moment_sum += b[k].mbar;
    out.boundary_force_sum += b[k].f.norm();
  }
  if (nb < 3) {
    set_nan(out);
    out.status = RevStatus::too_few_boundary_particles;
    return false;
  }
  double a2 = 0;
  Vec2 c6(0, 0);
  for (int k = 0; k < nb; ++k) {
    const Vec2& p = b[k].x;
    const Vec2& q = b[k + 1 < nb ? k + 1 : 0].x;
    const double w = micro::cross(p, q);
    a2 += w;
    c6 += (p + q) * w;
  }
  const double area = 0.5 * a2;
  if (!(area > 1e-12 * radius * radius)) {
    set_nan(out);
    out.status = RevStatus::zero_area;
    return false;
  }
  const Vec2 xc = c6 / (3.0 * a2); // centroid relative to the origin
  out.volume = area;
  out.centroid = origin + xc;
  Eigen::Matrix2d T = Eigen::Matrix2d::Zero();
  Vec2 mc(0, 0), sm(0, 0);
  double mimb = 0;
  for (int k = 0; k < nb; ++k) {
    const BoundaryEntry& e = b[k];
    const Vec2 x = e.x - xc;
    T += e.f * x.transpose();
    mc += e.mbar * x;
    const double xf = micro::cross(x, e.f);
    sm += xf * x;
    mimb += xf + e.mbar;
  }
  out.stress = T / area;
  out.couple_stress = mc / area;
  out.stress_moment = sm / area;
  out.moment_imbalance = mimb;
  xc_out = xc;
  return true;
}

void average_boundary_derivative(const BoundaryEntry* entry, const BoundaryEntry* d_entry, int nb,
                                 const AverageScratch& scratch, const RevResult& r, const Vec2& xc,
                                 Eigen::Matrix2d& d_stress, Vec2& d_couple, double* d_volume) {
  using micro::cross;
  double a2 = 0, da2 = 0;
  Vec2 dc6(0, 0);
  for (int k = 0; k < nb; ++k) {
    const int i = scratch.keys[k].index, j = scratch.keys[k + 1 < nb ? k + 1 : 0].index;
    const Vec2 &p = entry[i].x, &q = entry[j].x, &dp = d_entry[i].x, &dq = d_entry[j].x;
    const double w = cross(p, q), dw = cross(dp, q) + cross(p, dq);
    a2 += w;
    da2 += dw;
    dc6 += (dp + dq) * w + (p + q) * dw;
  }
  const Vec2 dxc = dc6 / (3.0 * a2) - xc * (da2 / a2);
  Eigen::Matrix2d dT = Eigen::Matrix2d::Zero();
  Vec2 dm(0, 0);
  for (int k = 0; k < nb; ++k) {
    const BoundaryEntry& e = entry[k];
    const BoundaryEntry& d = d_entry[k];
    const Vec2 x = e.x - xc, dx = d.x - dxc;
    dT += d.f * x.transpose() + e.f * dx.transpose();
    dm += d.mbar * x + e.mbar * dx;
  }
  const double area = r.volume, rel = da2 / a2;
  d_stress = dT / area - r.stress * rel;
  d_couple = dm / area - r.couple_stress * rel;
  if (d_volume)
    *d_volume = 0.5 * da2;
}

} // namespace cosmic::coupling::detail
