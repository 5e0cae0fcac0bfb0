// choose_basis_grains: the nearest grain to each point, among all grains or among those whose
// REV lies inside the walls (basis_grains.h).
#include "basis_grains.h"

#include <algorithm>
#include <cosmic/coupling/basis_particles.h>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>

namespace cosmic::fe2 {

BasisChoice choose_basis_grains(const micro::Sample& s, const std::vector<micro::Vec2>& x,
                                double radius, bool inside, int rev_size) {
  std::vector<micro::Vec2> centre(s.size());
  for (int g = 0; g < s.size(); ++g)
    centre[g] = s.position(g);
  double box[4] = {0, 0, 0, 0};
  std::vector<int> candidates;
  if (inside) {
    if (s.parameters().walls) {
      for (int w = 0; w < 4; ++w)
        box[w] = s.walls().wall[w].coordinate;
    } else {
      const double inf = std::numeric_limits<double>::infinity();
      box[0] = box[2] = inf;
      box[1] = box[3] = -inf;
      for (const micro::Vec2& c : centre) {
        box[0] = std::min(box[0], c.x());
        box[1] = std::max(box[1], c.x());
        box[2] = std::min(box[2], c.y());
        box[3] = std::max(box[3], c.y());
      }
    }
    candidates = coupling::grains_inside(centre, box, radius);
    if (candidates.empty())
      throw std::invalid_argument(
          "Material model/Dem rev/Basis grains = inside: no grain of the source specimen has "
          "its REV_" +
          std::to_string(rev_size) + " (radius " + std::to_string(radius) +
          " m) inside its walls; choose a smaller REV size or Basis grains = nearest");
  } else {
    candidates.resize(s.size());
    std::iota(candidates.begin(), candidates.end(), 0);
  }
  BasisChoice out;
  out.grain.assign(x.size(), -1);
  for (std::size_t q = 0; q < x.size(); ++q) {
    if (inside && std::min({x[q].x() - box[0], box[1] - x[q].x(), x[q].y() - box[2],
                            box[3] - x[q].y()}) < radius)
      ++out.near_wall;
    double best = std::numeric_limits<double>::infinity();
    for (const int g : candidates) {
      const double d2 = (centre[g] - x[q]).squaredNorm();
      if (d2 < best) {
        best = d2;
        out.grain[q] = g;
      }
    }
  }
  return out;
}

} // namespace cosmic::fe2
