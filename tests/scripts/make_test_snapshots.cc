/// @file make_test_snapshots.cc
/// Writes synthetic snapshots for the Python script tests (tests/scripts/test_scripts.py):
///   <dir>/small.bin  the hand-made 3-grain snapshot of synthetic_snapshot.h
///   <dir>/grid0.bin  a 35 x 72 grid of hexagons (2520 grains), no rotation
///   <dir>/grid.bin   the same grid later, with a rotated diagonal band

#include "common/synthetic_snapshot.h"

#include <cmath>
#include <cosmic/micro/snapshot_io.h>
#include <exception>
#include <filesystem>
#include <iostream>
#include <string>

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: make_test_snapshots <folder>\n";
    return 2;
  }
  const std::string dir = argv[1];
  try {
    std::filesystem::create_directories(dir);
    cosmic::micro::write_snapshot(dir + "/small.bin", cosmic::test::small_snapshot());
    auto grid = cosmic::test::grid_snapshot(35, 72);
    auto grid0 = grid;
    grid0.step = 0;
    grid0.time = 0;
    for (std::size_t g = 0; g < grid.grain_count(); ++g) {
      grid0.rotation[g] = 0.01 * std::sin(static_cast<double>(g));
      // A band of grains along y = 2 x rotates clockwise by about 20 degrees.
      const auto& c = grid.centre[g];
      const double dist = std::abs(c.y() - 2 * c.x() - 0.0) / std::sqrt(5.0);
      grid.rotation[g] = grid0.rotation[g] - 0.35 * std::exp(-std::pow(dist / 2e-3, 2));
    }
    cosmic::micro::write_snapshot(dir + "/grid0.bin", grid0);
    cosmic::micro::write_snapshot(dir + "/grid.bin", grid);
  } catch (const std::exception& e) {
    std::cerr << "make_test_snapshots: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
