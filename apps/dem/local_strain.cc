#include "local_strain.h"

#include <Eigen/Dense>
#include <cmath>
#include <stdexcept>

namespace cosmic::apps {

double LocalStrain::shear() const {
  return 2 * std::hypot(0.5 * (H(0, 0) - H(1, 1)), 0.5 * (H(0, 1) + H(1, 0)));
}

std::vector<LocalStrain> local_strains(const micro::ContactNetworkSnapshot& reference,
                                       const micro::ContactNetworkSnapshot& current,
                                       double radius) {
  if (current.grain_count() != reference.grain_count())
    throw std::invalid_argument("local_strains: the snapshots have " +
                                std::to_string(reference.grain_count()) + " and " +
                                std::to_string(current.grain_count()) + " grains");
  if (!(radius > 0))
    throw std::invalid_argument("local_strains: the radius must be > 0");
  const auto& wall = reference.wall_position;
  const std::size_t n = reference.grain_count();
  std::vector<LocalStrain> out;
  for (std::size_t i = 0; i < n; ++i) {
    const micro::Vec2 X = reference.centre[i];
    if (X.x() - wall[0] < radius || wall[1] - X.x() < radius || X.y() - wall[2] < radius ||
        wall[3] - X.y() < radius)
      continue;
    // Normal equations of the least-squares fit: H A = B.
    Eigen::Matrix2d A = Eigen::Matrix2d::Zero(), B = Eigen::Matrix2d::Zero();
    LocalStrain s;
    for (std::size_t j = 0; j < n; ++j) {
      const Eigen::Vector2d dX = reference.centre[j] - X;
      if (j == i || dX.squaredNorm() > radius * radius)
        continue;
      const Eigen::Vector2d dx = current.centre[j] - current.centre[i];
      A += dX * dX.transpose();
      B += (dx - dX) * dX.transpose();
      ++s.neighbours;
    }
    // Neighbours on a line (or none) leave H undetermined.
    if (!(A.determinant() > 1e-12 * A.squaredNorm()))
      continue;
    s.grain = i;
    s.position = X;
    s.H = B * A.inverse();
    out.push_back(s);
  }
  return out;
}

} // namespace cosmic::apps
