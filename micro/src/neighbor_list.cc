#include <algorithm>
#include <cmath>
#include <cosmic/micro/neighbor_list.h>

namespace cosmic::micro {

bool NeighborList::needs_update(const std::vector<Vec2>& x, const Walls* walls) const {
  if (reference_position.size() != x.size())
    return true;
  double max_d2 = 0.0;
  for (std::size_t g = 0; g < x.size(); ++g)
    max_d2 = std::max(max_d2, (x[g] - reference_position[g]).squaredNorm());
  const double max_d = std::sqrt(max_d2);
  if (2.0 * max_d > skin) // two grains approaching each other
    return true;
  if (walls) {
    double max_w = 0.0;
    for (int w = 0; w < 4; ++w)
      max_w = std::max(max_w, std::abs(walls->wall[w].coordinate - reference_wall[w]));
    if (max_d + max_w > skin)
      return true;
  }
  return false;
}

void NeighborList::build(const std::vector<Vec2>& x, const std::vector<double>& bounding_radius,
                         const Walls* walls) {
  const int n = static_cast<int>(x.size());
  previous_.swap(pairs);
  pairs.clear();
  if (n > 0) {
    // Cell list over the bounding box of the centres; a cell is at least one interaction range
    // wide, so every candidate of a grain is in its own or the 8 surrounding cells.
    double r_max = 0.0;
    Vec2 lo = x[0], hi = x[0];
    for (int g = 0; g < n; ++g) {
      r_max = std::max(r_max, bounding_radius[g]);
      lo = lo.cwiseMin(x[g]);
      hi = hi.cwiseMax(x[g]);
    }
    // Cells at least one interaction range wide, and no more cells than a few per grain (a
    // grain far away from the rest must not blow the grid up).
    const double range = 2.0 * r_max + skin;
    const double ex = hi.x() - lo.x(), ey = hi.y() - lo.y();
    const double max_cells = 4.0 * n + 16.0;
    double h = range;
    if ((ex / h + 1.0) * (ey / h + 1.0) > max_cells)
      h = std::max(h, std::sqrt(ex * ey / max_cells) * 2.0 + (ex + ey) / max_cells);
    const double hx = h, hy = h;
    const int nx = static_cast<int>(ex / hx) + 1;
    const int ny = static_cast<int>(ey / hy) + 1;
    cell_head_.assign(static_cast<std::size_t>(nx) * ny, -1);
    next_.assign(n, -1);
    auto cell_of = [&](const Vec2& p, int& cx, int& cy) {
      cx = std::clamp(static_cast<int>((p.x() - lo.x()) / hx), 0, nx - 1);
      cy = std::clamp(static_cast<int>((p.y() - lo.y()) / hy), 0, ny - 1);
    };
    // Insert in reverse so each cell's chain runs in increasing grain order.
    for (int g = n - 1; g >= 0; --g) {
      int cx, cy;
      cell_of(x[g], cx, cy);
      const std::size_t c = static_cast<std::size_t>(cy) * nx + cx;
      next_[g] = cell_head_[c];
      cell_head_[c] = g;
    }
    for (int i = 0; i < n; ++i) {
      int cx, cy;
      cell_of(x[i], cx, cy);
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const int ox = cx + dx, oy = cy + dy;
          if (ox < 0 || oy < 0 || ox >= nx || oy >= ny)
            continue;
          for (int j = cell_head_[static_cast<std::size_t>(oy) * nx + ox]; j >= 0; j = next_[j]) {
            if (j <= i)
              continue;
            const double range = bounding_radius[i] + bounding_radius[j] + skin;
            if ((x[j] - x[i]).squaredNorm() < range * range)
              pairs.push_back({i, j, 0.0});
          }
        }
      if (walls)
        for (int w = 0; w < 4; ++w) {
          const double s = (x[i] - walls->point(w)).dot(Walls::inward_normal(w));
          if (s < bounding_radius[i] + skin)
            pairs.push_back({i, -1 - w, 0.0});
        }
    }
  }
  auto less = [](const ContactPair& a, const ContactPair& b) {
    return a.i != b.i ? a.i < b.i : a.j < b.j;
  };
  std::sort(pairs.begin(), pairs.end(), less);
  // Carry the contact history over to the pairs that persist.
  std::size_t k = 0;
  for (ContactPair& p : pairs) {
    while (k < previous_.size() && less(previous_[k], p))
      ++k;
    if (k < previous_.size() && previous_[k].i == p.i && previous_[k].j == p.j)
      p.spring = previous_[k].spring;
  }
  reference_position = x;
  if (walls)
    for (int w = 0; w < 4; ++w)
      reference_wall[w] = walls->wall[w].coordinate;
  ++builds;
}

} // namespace cosmic::micro
