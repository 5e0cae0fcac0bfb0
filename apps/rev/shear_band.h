#pragma once
/// @file shear_band.h
/// The first shear band of a biaxial run, as the REV study finds it: the first drop of the
/// platen stress, and the basis particles inside and outside the band by the grain rotations
/// accumulated after it.

#include <cosmic/micro/conventions.h>
#include <vector>

namespace cosmic::apps {

/// Index of the peak of |T22| before the first drop below (1 - fraction) of the running peak,
/// and the index where the drop is first seen; {-1, -1} if |T22| never drops that much.
/// `t22` is in compression-negative convention.
struct StressDrop {
  int peak = -1, drop = -1;
};
StressDrop first_stress_drop(const std::vector<double>& t22, double fraction, int start = 0);

/// The basis particles inside and outside the first shear band (indices into the basis list),
/// and the rotation measure used: at each basis particle the mean |theta_to - theta_from| of the
/// grains whose reference centres lie within `radius` of it.
struct BandParticles {
  int inside = -1, outside = -1;
  std::vector<double> measure; ///< per basis particle [rad]
};

/// Inside = largest measure. Outside = smallest mean |rotation change| over the larger
/// `outside_radius` (e.g. that of the largest REV), so that the outside particle's REVs stay
/// clear of the band. A grain id >= 0 in `inside_grain` /
/// `outside_grain` overrides the choice (it must be a basis particle; std::runtime_error
/// otherwise).
BandParticles pick_band_particles(const std::vector<micro::Vec2>& reference_centre,
                                  const std::vector<int>& basis,
                                  const std::vector<double>& rotation_from,
                                  const std::vector<double>& rotation_to, double radius,
                                  double outside_radius, int inside_grain = -1,
                                  int outside_grain = -1);

} // namespace cosmic::apps
