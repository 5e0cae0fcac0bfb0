#pragma once
/// @file snapshot.h
/// The contact network of one instant: what the homogenization (coupling/) and the output
/// writers read. Plain data, independent of the DEM's internal layout.

#include <cosmic/micro/conventions.h>
#include <cstdint>
#include <string>
#include <vector>

namespace cosmic::micro {

/// One grain–grain or grain–wall contact.
struct SnapshotContact {
  std::int32_t i = 0; ///< first grain id
  std::int32_t j = 0; ///< second grain id, or -1 - w for wall w (0 left, 1 right, 2 bottom, 3 top)
  Vec2 point{0, 0};   ///< contact point x^c (centroid of the overlap area)
  Vec2 normal{0, 0};  ///< unit normal from i towards j (for a wall: from the grain into it)
  Vec2 force{0, 0};   ///< total contact force acting on j (the force on i is -force) [N/m]
  double overlap_area = 0; ///< overlap area A [m^2]
  bool is_wall() const { return j < 0; }
  int wall() const { return -1 - j; }
};

/// Grains, walls and contacts at one instant.
struct ContactNetworkSnapshot {
  std::uint64_t run_id = 0; ///< identifies the run (hash of its input and seed)
  std::int64_t step = 0;
  double time = 0;                      ///< [s]
  std::vector<Vec2> centre;             ///< mass centres x_M [m]
  std::vector<double> rotation;         ///< accumulated rotation theta since the start [rad], CCW
  std::vector<Vec2> velocity;           ///< [m/s]
  std::vector<double> angular_velocity; ///< [rad/s]
  std::vector<std::int32_t> vertex_offset; ///< grain g has vertices [offset[g], offset[g+1])
  std::vector<Vec2> vertices;              ///< world-frame polygon vertices, counter-clockwise [m]
  std::vector<SnapshotContact> contacts;
  double wall_position[4] = {0, 0, 0, 0}; ///< x of left/right walls, y of bottom/top walls [m]

  std::size_t grain_count() const { return centre.size(); }
};

} // namespace cosmic::micro
