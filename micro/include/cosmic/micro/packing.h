#pragma once
/// @file packing.h
/// Initial grain geometry: a Voronoi tessellation of a rectangular box (a "particle composite",
/// docs/method.md section 2). The cells tile the box; each cell is one grain.
///
/// Seeds: a triangular (hexagonal) lattice with spacing a that fills the box with about
/// `target_grains` points, every seed displaced uniformly in a disk of radius
/// disorder * a / 2 and clamped strictly inside the box. Cells: the Voronoi cells of the seeds,
/// bounded by the box exactly (mirror trick: the cell of a seed among the seeds and their
/// reflections across the four box sides is its Voronoi cell intersected with the box).
///
/// Reproducible: the random numbers come from std::mt19937_64 with a fixed integer-to-double
/// conversion and rejection sampling in the disk (no std distributions, no transcendental
/// functions), so the same parameters give a bitwise identical packing with any standard
/// library.

#include <cosmic/micro/conventions.h>
#include <cstdint>
#include <vector>

namespace cosmic::micro {

/// Parameters of voronoi_packing. Lengths in m.
struct PackingParameters {
  double width = 1.0;      ///< box [0, width] x [0, height]; > 0
  double height = 1.0;     ///< > 0
  int target_grains = 100; ///< wanted number of cells (the result is within a few percent); > 0
  double disorder = 0.5;   ///< in [0, 1]: 0 gives regular hexagons, 1 the widest size spread
  std::uint64_t seed = 1;  ///< random seed of the seed displacements
};

/// A tessellation of the box into convex polygons.
///
/// Data layout (flat, for cheap copy and serialization): cell g has the vertices
/// `vertices[offset[g]] ... vertices[offset[g + 1] - 1]`, counter-clockwise, strictly convex,
/// in the world frame, at most max_polygon_vertices (polygon.h) of them. offset has
/// size() + 1 entries, offset[0] = 0. Vertices on the box sides lie exactly on them.
/// seeds[g] is the Voronoi seed of cell g (inside the cell; not its centroid).
struct Packing {
  std::vector<Vec2> vertices;
  std::vector<int> offset{0};
  std::vector<Vec2> seeds;
  double spacing = 0.0; ///< lattice spacing a (distance between neighbouring unperturbed seeds)
  /// A periodic tessellation's period (width, height); (0, 0) for a tessellation of a box.
  Vec2 period{0, 0};

  /// Number of cells.
  int size() const { return static_cast<int>(offset.size()) - 1; }
  /// Vertex count of cell g.
  int cell_size(int g) const { return offset[g + 1] - offset[g]; }
  /// First vertex of cell g.
  const Vec2* cell(int g) const { return vertices.data() + offset[g]; }
};

/// Voronoi packing of the box. Throws std::invalid_argument naming the offending field for
/// width <= 0, height <= 0, target_grains <= 0, disorder outside [0, 1] (or non-finite values),
/// and std::runtime_error if a cell would exceed max_polygon_vertices vertices.
Packing voronoi_packing(const PackingParameters& parameters);

/// Parameters of periodic_voronoi_packing. Lengths in m.
struct PeriodicPackingParameters {
  int columns = 10;       ///< seeds per row, >= 3
  int rows = 10;          ///< rows of seeds, even (the triangular lattice is then periodic), >= 4
  double spacing = 1.0;   ///< lattice spacing a, > 0
  double disorder = 0.5;  ///< in [0, 1], as PackingParameters::disorder
  std::uint64_t seed = 1; ///< random seed of the seed displacements
};

/// A tessellation of the torus of period W = columns a by H = rows a sqrt(3) / 2: the seeds of
/// a triangular lattice, each displaced uniformly in a disk of radius disorder a / 2 and wrapped
/// into [0, W) x [0, H); cell g is the Voronoi cell of seed g among all seeds and their
/// periodic images, around the seed (it may cross the period's sides). The cells' areas sum
/// to W H. `period` is (W, H). Throws std::invalid_argument naming the offending field.
Packing periodic_voronoi_packing(const PeriodicPackingParameters& parameters);

/// Lattice chosen for `parameters`: nx seeds per row, ny rows (nx * ny seeds in total).
/// Exposed for tests.
void packing_lattice_size(const PackingParameters& parameters, int& nx, int& ny);

} // namespace cosmic::micro
