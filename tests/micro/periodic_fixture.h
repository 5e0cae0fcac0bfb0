#pragma once
// An 8 x 8 periodic cell compressed and settled, for the periodic cell's tests.
#include <Eigen/Core>
#include <cosmic/micro/packing.h>
#include <cosmic/micro/periodic_cell.h>
#include <cstdint>

namespace cosmic::micro::periodic_fixture {

/// The tessellation of `seed` (8 x 8 grains of 1 mm, disorder 0.6; normal stiffness 1e8, damping
/// ratio 0.3), compressed isotropically by `strain` in 1 000 steps and settled for
/// `settle_steps`.
inline PeriodicCell compressed_cell(double strain, int settle_steps, std::uint64_t seed = 5) {
  PeriodicPackingParameters p;
  p.columns = 8;
  p.rows = 8;
  p.spacing = 1e-3;
  p.disorder = 0.6;
  p.seed = seed;
  PeriodicCellParameters c;
  c.contact.normal.stiffness = 1e8;
  c.contact.normal.damping_ratio = 0.3;
  PeriodicCell cell(periodic_voronoi_packing(p), c);
  const int steps = 1000;
  cell.set_velocity_gradient(-strain / (steps * cell.time_step()) * Eigen::Matrix2d::Identity());
  for (int s = 0; s < steps; ++s)
    cell.step();
  cell.set_velocity_gradient(Eigen::Matrix2d::Zero());
  for (int s = 0; s < settle_steps; ++s)
    cell.step();
  return cell;
}

} // namespace cosmic::micro::periodic_fixture
