#pragma once
/// @file small_biaxial.h
/// The default biaxial test at a small grain count (the default grain size, one thread,
/// compression at I = 1e-3): a specimen that runs in seconds.

#include <cmath>
#include <cosmic/micro/biaxial.h>

namespace cosmic::test {

inline micro::BiaxialParameters small_biaxial(int grains = 200) {
  micro::BiaxialParameters p;
  p.grains = grains;
  p.width = 0.04 * std::sqrt(grains / 2500.0); // same grain size as the default
  p.threads = 1;
  p.inertial_number = 1e-3;
  return p;
}

} // namespace cosmic::test
