#include <algorithm>
#include <cmath>
#include <cosmic/coupling/basis_particles.h>
#include <stdexcept>

namespace cosmic::coupling {

namespace {

/// Grains nearest to the nodes of a grid of spacing h (centred in the inner box).
std::vector<int> picks(const std::vector<micro::Vec2>& x, const std::vector<int>& inner,
                       const double box[4], double h) {
  const double w = box[1] - box[0], H = box[3] - box[2];
  const int nx = std::max(1, static_cast<int>(std::floor(w / h)) + 1);
  const int ny = std::max(1, static_cast<int>(std::floor(H / h)) + 1);
  const double x0 = box[0] + 0.5 * (w - (nx - 1) * h), y0 = box[2] + 0.5 * (H - (ny - 1) * h);
  std::vector<int> out;
  out.reserve(static_cast<std::size_t>(nx) * ny);
  for (int a = 0; a < nx; ++a)
    for (int b = 0; b < ny; ++b) {
      const micro::Vec2 node(x0 + a * h, y0 + b * h);
      int best = -1;
      double best_d = INFINITY;
      for (int g : inner) {
        const double d = (x[g] - node).squaredNorm();
        if (d < best_d) {
          best_d = d;
          best = g;
        }
      }
      out.push_back(best);
    }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

} // namespace

std::vector<int> grains_inside(const std::vector<micro::Vec2>& centre,
                               const double wall_position[4], double margin) {
  if (!(margin >= 0))
    throw std::invalid_argument("grains_inside: margin must be >= 0");
  std::vector<int> inner;
  for (int g = 0; g < static_cast<int>(centre.size()); ++g)
    if (centre[g].x() - wall_position[0] >= margin && wall_position[1] - centre[g].x() >= margin &&
        centre[g].y() - wall_position[2] >= margin && wall_position[3] - centre[g].y() >= margin)
      inner.push_back(g);
  return inner;
}

std::vector<int> select_basis_particles(const std::vector<micro::Vec2>& centre,
                                        const double wall_position[4], int count, double margin) {
  if (count < 1)
    throw std::invalid_argument("select_basis_particles: count must be >= 1");
  if (!(margin >= 0))
    throw std::invalid_argument("select_basis_particles: margin must be >= 0");
  const double box[4] = {wall_position[0] + margin, wall_position[1] - margin,
                         wall_position[2] + margin, wall_position[3] - margin};
  if (!(box[1] > box[0] && box[3] > box[2]))
    throw std::invalid_argument("select_basis_particles: the wall margin leaves no inner box");
  const std::vector<int> inner = grains_inside(centre, wall_position, margin);
  if (static_cast<int>(inner.size()) <= count)
    return inner;
  // Bisection on the spacing: the number of distinct picks decreases (roughly) with h.
  const double area = (box[1] - box[0]) * (box[3] - box[2]);
  double lo = 0.2 * std::sqrt(area / count), hi = 5.0 * std::sqrt(area / count);
  std::vector<int> best;
  for (int it = 0; it < 30; ++it) {
    const double h = 0.5 * (lo + hi);
    std::vector<int> p = picks(centre, inner, box, h);
    if (best.empty() || std::abs(static_cast<int>(p.size()) - count) <
                            std::abs(static_cast<int>(best.size()) - count))
      best = p;
    if (static_cast<int>(p.size()) == count)
      break;
    if (static_cast<int>(p.size()) > count)
      lo = h;
    else
      hi = h;
  }
  return best;
}

} // namespace cosmic::coupling
