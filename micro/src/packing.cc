// Voronoi packing of a box (packing.h). The only CGAL translation unit of the library.

#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>
#include <algorithm>
#include <cmath>
#include <cosmic/micro/packing.h>
#include <cosmic/micro/polygon.h>
#include <cstdio>
#include <random>
#include <stdexcept>
#include <string>
#include <utility>

namespace cosmic::micro {

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Vb = CGAL::Triangulation_vertex_base_with_info_2<int, K>; // info: seed index, -1 mirror
using Tds = CGAL::Triangulation_data_structure_2<Vb>;
using Delaunay = CGAL::Delaunay_triangulation_2<K, Tds>;
using Point = K::Point_2;

constexpr double sqrt3_half = 0.86602540378443864676;

/// Uniform double in [0, 1) from the top 53 bits: identical with every standard library.
double uniform01(std::mt19937_64& rng) {
  return static_cast<double>(rng() >> 11) * 0x1.0p-53;
}

void require(bool ok, const char* field, const std::string& what) {
  if (!ok)
    throw std::invalid_argument(std::string("voronoi_packing: PackingParameters::") + field + " " +
                                what);
}

std::string str(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}

void validate(const PackingParameters& p) {
  require(std::isfinite(p.width) && p.width > 0.0, "width",
          "must be positive and finite (got " + str(p.width) + ")");
  require(std::isfinite(p.height) && p.height > 0.0, "height",
          "must be positive and finite (got " + str(p.height) + ")");
  require(p.target_grains > 0, "target_grains",
          "must be positive (got " + std::to_string(p.target_grains) + ")");
  require(p.disorder >= 0.0 && p.disorder <= 1.0, "disorder",
          "must lie in [0, 1] (got " + str(p.disorder) + ")");
}

/// Removes, cyclically, vertices closer than `dup_tol` to their predecessor and vertices where
/// the boundary does not turn left by more than rel_tol * (longest edge)^2 (collinear or, from
/// round-off in cocircular configurations, slightly reflex). Repeats until nothing changes.
void clean_polygon(std::vector<Vec2>& v, double dup_tol, double rel_tol) {
  bool changed = true;
  while (changed && v.size() >= 3) {
    changed = false;
    // Near-duplicates.
    std::vector<Vec2> w;
    w.reserve(v.size());
    for (const Vec2& x : v)
      if (w.empty() || (x - w.back()).norm() > dup_tol)
        w.push_back(x);
    while (w.size() > 1 && (w.front() - w.back()).norm() <= dup_tol)
      w.pop_back();
    if (w.size() != v.size())
      changed = true;
    v.swap(w);
    if (v.size() < 3)
      break;
    // Non-strictly-convex vertices: drop the first one found, then rescan.
    double scale = 0.0;
    const std::size_t n = v.size();
    for (std::size_t i = 0; i < n; ++i)
      scale = std::max(scale, (v[(i + 1) % n] - v[i]).squaredNorm());
    for (std::size_t i = 0; i < n; ++i) {
      const Vec2& a = v[(i + n - 1) % n];
      const Vec2& b = v[i];
      const Vec2& c = v[(i + 1) % n];
      if (cross(b - a, c - b) <= rel_tol * scale) {
        v.erase(v.begin() + static_cast<std::ptrdiff_t>(i));
        changed = true;
        break;
      }
    }
  }
}

/// A point uniform in the unit disk: rejection sampling in the square [-1, 1]^2.
Vec2 unit_disk(std::mt19937_64& rng) {
  double u, v;
  do {
    u = 2.0 * uniform01(rng) - 1.0;
    v = 2.0 * uniform01(rng) - 1.0;
  } while (u * u + v * v > 1.0);
  return {u, v};
}

/// The Voronoi cells of seeds 0 .. n-1 among `points` (info: the seed index; -1 for a mirror or
/// an image), counter-clockwise, appended to `out`: each the circumcentres of the Delaunay
/// faces around its seed, each mapped by `vertex` (which may check and snap it), then cleaned
/// at the scale of the spacing `a`. `who` names the caller in the errors.
template <class Vertex>
void append_voronoi_cells(const std::vector<std::pair<Point, int>>& points, int n, double a,
                          const char* who, const Vertex& vertex, Packing& out) {
  const std::string name(who);
  Delaunay dt(points.begin(), points.end());
  std::vector<Delaunay::Vertex_handle> vertex_of(n);
  int found = 0;
  for (auto vh : dt.finite_vertex_handles())
    if (vh->info() >= 0) {
      vertex_of[vh->info()] = vh;
      ++found;
    }
  if (found != n)
    throw std::logic_error(name + ": coincident seeds");
  std::vector<Vec2> cell;
  out.vertices.reserve(out.vertices.size() + 7 * static_cast<std::size_t>(n));
  for (int g = 0; g < n; ++g) {
    cell.clear();
    Delaunay::Face_circulator fc = dt.incident_faces(vertex_of[g]), done = fc;
    do {
      if (dt.is_infinite(fc))
        throw std::logic_error(name + ": unbounded cell " + std::to_string(g));
      const Point c = dt.dual(fc);
      cell.push_back(vertex(g, Vec2(c.x(), c.y())));
    } while (++fc != done);
    clean_polygon(cell, 1e-12 * a, 1e-10);
    if (cell.size() < 3)
      throw std::logic_error(name + ": degenerate cell " + std::to_string(g));
    if (static_cast<int>(cell.size()) > max_polygon_vertices)
      throw std::runtime_error(name + ": cell " + std::to_string(g) + " has " +
                               std::to_string(cell.size()) + " vertices, more than " +
                               std::to_string(max_polygon_vertices));
    out.vertices.insert(out.vertices.end(), cell.begin(), cell.end());
    out.offset.push_back(static_cast<int>(out.vertices.size()));
  }
}

struct Lattice {
  int nx = 1, ny = 1;
  double a = 0.0;  // spacing within a row
  double h = 0.0;  // row spacing, a * sqrt(3) / 2
  double x0 = 0.0; // x of seed 0 of the even rows (odd rows are shifted by a / 2)
  double y0 = 0.0; // y of row 0
};

Lattice make_lattice(const PackingParameters& p) {
  // Each seed of a triangular lattice owns an a x (a sqrt(3)/2) rectangle. Pick (nx, ny) with
  // nx * ny close to the target and the two spacings that fill the box, W / nx and
  // H / (ny sqrt(3) / 2), close to each other (near-isotropic cells).
  const long n_target = p.target_grains;
  // Isotropic estimate of the row length; beyond 4x it the spacing ratio alone costs more than
  // any candidate near it, so the search can stop there.
  const double nx_iso = p.width / std::sqrt(p.width * p.height / (n_target * sqrt3_half));
  const long nx_max = std::min(n_target, static_cast<long>(4.0 * nx_iso) + 2);
  Lattice best;
  double best_cost = 1e300;
  for (long nx = 1; nx <= nx_max; ++nx) {
    for (long ny : {n_target / nx, n_target / nx + 1}) {
      if (ny < 1)
        continue;
      const double ax = p.width / static_cast<double>(nx);
      const double ay = p.height / (static_cast<double>(ny) * sqrt3_half);
      const double cost =
          std::abs(static_cast<double>(nx * ny - n_target)) / static_cast<double>(n_target) +
          std::abs(std::log(ax / ay));
      if (cost < best_cost) {
        best_cost = cost;
        best.nx = static_cast<int>(nx);
        best.ny = static_cast<int>(ny);
      }
    }
  }
  // The larger spacing would not fit: use the smaller one, keep the lattice exactly triangular
  // (regular hexagons at zero disorder) and centre it in the box.
  best.a = std::min(p.width / best.nx, p.height / (best.ny * sqrt3_half));
  best.h = best.a * sqrt3_half;
  const double x_extent = (best.nx - 1 + (best.ny > 1 ? 0.5 : 0.0)) * best.a;
  best.x0 = 0.5 * (p.width - x_extent);
  best.y0 = 0.5 * (p.height - (best.ny - 1) * best.h);
  return best;
}

} // namespace

void packing_lattice_size(const PackingParameters& parameters, int& nx, int& ny) {
  validate(parameters);
  const Lattice l = make_lattice(parameters);
  nx = l.nx;
  ny = l.ny;
}

Packing voronoi_packing(const PackingParameters& p) {
  validate(p);
  const Lattice lat = make_lattice(p);
  const double W = p.width, H = p.height, a = lat.a;
  const int n = lat.nx * lat.ny;

  // Seeds: lattice points displaced uniformly in a disk of radius disorder * a / 2 (rejection
  // sampling in the square), clamped to stay a margin inside the box.
  const double margin = 1e-3 * a;
  const double radius = p.disorder * 0.5 * a;
  std::mt19937_64 rng(p.seed);
  Packing out;
  out.spacing = a;
  out.seeds.reserve(n);
  for (int j = 0; j < lat.ny; ++j)
    for (int i = 0; i < lat.nx; ++i) {
      const Vec2 d = unit_disk(rng);
      const double x = lat.x0 + (i + 0.5 * (j & 1)) * a + radius * d.x();
      const double y = lat.y0 + j * lat.h + radius * d.y();
      out.seeds.emplace_back(std::clamp(x, margin, W - margin), std::clamp(y, margin, H - margin));
    }

  // Mirror trick. Only seeds whose cell can touch a side need their reflection across it: a
  // cell touching side k at w contains w, so the seed is no farther from the side than w is
  // from its nearest seed, which is at most r_touch (nearest row, first seed of the row, the
  // largest displacement and the clamp). Reflections of seeds farther away are not Voronoi
  // neighbours of any seed, so leaving them out changes no cell.
  const double r_touch =
      1.05 * std::hypot(lat.x0 + a, std::max(lat.y0, 0.5 * lat.h) + 0.5 * a) + 2.0 * margin;
  std::vector<std::pair<Point, int>> points;
  points.reserve(2 * n);
  for (int g = 0; g < n; ++g)
    points.emplace_back(Point(out.seeds[g].x(), out.seeds[g].y()), g);
  for (int g = 0; g < n; ++g) {
    const double x = out.seeds[g].x(), y = out.seeds[g].y();
    if (x < r_touch)
      points.emplace_back(Point(-x, y), -1);
    if (W - x < r_touch)
      points.emplace_back(Point(2.0 * W - x, y), -1);
    if (y < r_touch)
      points.emplace_back(Point(x, -y), -1);
    if (H - y < r_touch)
      points.emplace_back(Point(x, 2.0 * H - y), -1);
  }
  // Cells: circumcentres of the faces around each seed, counter-clockwise, inside the box,
  // those on the sides exactly on them.
  const double snap_tol = 1e-9 * a;
  const double outside_tol = 1e-6 * a;
  out.offset.assign(1, 0);
  out.offset.reserve(n + 1);
  append_voronoi_cells(
      points, n, a, "voronoi_packing",
      [&](int g, Vec2 c) {
        double x = c.x(), y = c.y();
        if (x < -outside_tol || x > W + outside_tol || y < -outside_tol || y > H + outside_tol)
          throw std::logic_error("voronoi_packing: cell " + std::to_string(g) +
                                 " leaves the box (internal error)");
        if (x < snap_tol)
          x = 0.0;
        else if (x > W - snap_tol)
          x = W;
        if (y < snap_tol)
          y = 0.0;
        else if (y > H - snap_tol)
          y = H;
        return Vec2(x, y);
      },
      out);
  return out;
}

Packing periodic_voronoi_packing(const PeriodicPackingParameters& p) {
  const auto need = [](bool ok, const char* field, const std::string& what) {
    if (!ok)
      throw std::invalid_argument(
          std::string("periodic_voronoi_packing: PeriodicPackingParameters::") + field + " " +
          what);
  };
  need(p.columns >= 3, "columns", "must be >= 3 (got " + std::to_string(p.columns) + ")");
  need(p.rows >= 4 && p.rows % 2 == 0, "rows",
       "must be even and >= 4 (got " + std::to_string(p.rows) + ")");
  need(std::isfinite(p.spacing) && p.spacing > 0.0, "spacing",
       "must be positive and finite (got " + str(p.spacing) + ")");
  need(p.disorder >= 0.0 && p.disorder <= 1.0, "disorder",
       "must lie in [0, 1] (got " + str(p.disorder) + ")");
  const double a = p.spacing, h = a * sqrt3_half;
  const double W = p.columns * a, H = p.rows * h;
  const int n = p.columns * p.rows;
  const double radius = p.disorder * 0.5 * a;
  std::mt19937_64 rng(p.seed);
  Packing out;
  out.spacing = a;
  out.period = Vec2(W, H);
  out.seeds.reserve(n);
  for (int j = 0; j < p.rows; ++j)
    for (int i = 0; i < p.columns; ++i) {
      const Vec2 d = unit_disk(rng);
      double x = (i + 0.5 * (j & 1) + 0.25) * a + radius * d.x();
      double y = (j + 0.5) * h + radius * d.y();
      x -= W * std::floor(x / W);
      y -= H * std::floor(y / H);
      out.seeds.emplace_back(x, y);
    }
  // The seeds and their eight images: a central seed's Voronoi cell among them is its cell on
  // the torus (the period is at least three spacings wide, more than a cell's reach).
  std::vector<std::pair<Point, int>> points;
  points.reserve(9 * n);
  for (int g = 0; g < n; ++g)
    for (int sx = -1; sx <= 1; ++sx)
      for (int sy = -1; sy <= 1; ++sy)
        points.emplace_back(Point(out.seeds[g].x() + sx * W, out.seeds[g].y() + sy * H),
                            sx == 0 && sy == 0 ? g : -1);
  append_voronoi_cells(
      points, n, a, "periodic_voronoi_packing", [](int, Vec2 c) { return c; }, out);
  return out;
}

} // namespace cosmic::micro
