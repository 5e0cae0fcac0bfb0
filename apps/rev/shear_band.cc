#include "shear_band.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace cosmic::apps {

StressDrop first_stress_drop(const std::vector<double>& t22, double fraction, int start) {
  StressDrop d;
  int peak = -1;
  for (int k = std::max(0, start); k < static_cast<int>(t22.size()); ++k) {
    if (peak < 0 || std::abs(t22[k]) > std::abs(t22[peak]))
      peak = k;
    if (std::abs(t22[k]) < (1 - fraction) * std::abs(t22[peak])) {
      d.peak = peak;
      d.drop = k;
      return d;
    }
  }
  return d;
}

BandParticles pick_band_particles(const std::vector<micro::Vec2>& x, const std::vector<int>& basis,
                                  const std::vector<double>& from, const std::vector<double>& to,
                                  double radius, double outside_radius, int inside_grain,
                                  int outside_grain) {
  if (basis.empty())
    throw std::runtime_error("pick_band_particles: no basis particles");
  if (from.size() != x.size() || to.size() != x.size())
    throw std::runtime_error("pick_band_particles: rotations of another packing");
  BandParticles b;
  auto smoothed = [&](double rad) {
    std::vector<double> m(basis.size(), 0.0);
    const double r2 = rad * rad;
    for (std::size_t k = 0; k < basis.size(); ++k) {
      double sum = 0;
      int n = 0;
      for (std::size_t g = 0; g < x.size(); ++g)
        if ((x[g] - x[basis[k]]).squaredNorm() <= r2) {
          sum += std::abs(to[g] - from[g]);
          ++n;
        }
      m[k] = n > 0 ? sum / n : 0.0;
    }
    return m;
  };
  b.measure = smoothed(radius);
  const std::vector<double> wide = smoothed(std::max(radius, outside_radius));
  b.inside =
      static_cast<int>(std::max_element(b.measure.begin(), b.measure.end()) - b.measure.begin());
  b.outside = static_cast<int>(std::min_element(wide.begin(), wide.end()) - wide.begin());
  auto find = [&](int grain, const char* what) {
    const auto it = std::find(basis.begin(), basis.end(), grain);
    if (it == basis.end())
      throw std::runtime_error(std::string("the ") + what + " grain " + std::to_string(grain) +
                               " is not a basis particle (see basis_particles.csv)");
    return static_cast<int>(it - basis.begin());
  };
  if (inside_grain >= 0)
    b.inside = find(inside_grain, "inside");
  if (outside_grain >= 0)
    b.outside = find(outside_grain, "outside");
  return b;
}

} // namespace cosmic::apps
