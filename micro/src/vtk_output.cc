#include "vtu_builder.h"

#include <cosmic/micro/atomic_file.h>
#include <cosmic/micro/snapshot_io.h>
#include <cosmic/micro/vtk_output.h>
#include <cstring>
#include <stdexcept>
#include <utility>
#include <vector>

namespace cosmic::micro {
namespace {

constexpr std::uint8_t vtk_line = 3;
constexpr std::uint8_t vtk_polygon = 7;

void check(const ContactNetworkSnapshot& s, const char* what) {
  if (const auto err = snapshot_consistency_error(s); !err.empty())
    throw std::runtime_error(std::string(what) + ": snapshot of step " + std::to_string(s.step) +
                             ": " + err);
}

void add_time(detail::VtuBuilder& b, const ContactNetworkSnapshot& s) {
  b.add("FieldData", "TimeValue", 1, std::vector<double>{s.time});
  b.add("FieldData", "Step", 1, std::vector<std::int64_t>{s.step});
}

/// Adds n 2D vectors as a 3-component array with z = 0.
template <class F>
void add_vec3(detail::VtuBuilder& b, const char* section, const char* name, std::size_t n,
              F&& vec_of) {
  std::vector<double> v(3 * n);
  for (std::size_t k = 0; k < n; ++k) {
    const Vec2 x = vec_of(k);
    v[3 * k] = x.x();
    v[3 * k + 1] = x.y();
    v[3 * k + 2] = 0.0;
  }
  b.add(section, name, 3, std::move(v));
}

/// Adds a scalar cell array of type T with values value_of(k), k < n.
template <class T, class F>
void add_cell_scalar(detail::VtuBuilder& b, const char* name, std::size_t n, F&& value_of) {
  std::vector<T> v(n);
  for (std::size_t k = 0; k < n; ++k)
    v[k] = static_cast<T>(value_of(k));
  b.add("CellData", name, 1, std::move(v));
}

/// Adds the Cells section: connectivity 0..points-1 (every cell's points are consecutive), the
/// end offset of every cell, and one VTK type for all cells.
template <class F>
void add_cells(detail::VtuBuilder& b, std::size_t points, std::size_t cells, F&& end_of,
               std::uint8_t type) {
  std::vector<std::int64_t> conn(points), off(cells);
  for (std::size_t p = 0; p < points; ++p)
    conn[p] = static_cast<std::int64_t>(p);
  for (std::size_t c = 0; c < cells; ++c)
    off[c] = static_cast<std::int64_t>(end_of(c));
  b.add("Cells", "connectivity", 1, std::move(conn));
  b.add("Cells", "offsets", 1, std::move(off));
  b.add("Cells", "types", 1, std::vector<std::uint8_t>(cells, type));
}

} // namespace

std::string encode_grains_vtu(const ContactNetworkSnapshot& s) {
  check(s, "grains .vtu");
  const std::size_t n = s.grain_count(), v = s.vertices.size();
  detail::VtuBuilder b(v, n);
  add_time(b, s);
  add_cell_scalar<std::int32_t>(b, "id", n, [](std::size_t g) { return g; });
  add_cell_scalar<double>(b, "rotation", n, [&](std::size_t g) { return s.rotation[g]; });
  add_vec3(b, "CellData", "velocity", n, [&](std::size_t g) { return s.velocity[g]; });
  add_cell_scalar<double>(b, "angular_velocity", n,
                          [&](std::size_t g) { return s.angular_velocity[g]; });
  add_vec3(b, "Points", "Points", v, [&](std::size_t k) { return s.vertices[k]; });
  add_cells(
      b, v, n, [&](std::size_t g) { return s.vertex_offset[g + 1]; }, vtk_polygon);
  return b.finish();
}

std::string encode_contacts_vtu(const ContactNetworkSnapshot& s) {
  check(s, "contacts .vtu");
  const auto& c = s.contacts;
  const std::size_t n = c.size();
  detail::VtuBuilder b(2 * n, n);
  add_time(b, s);
  add_cell_scalar<double>(b, "force_magnitude", n,
                          [&](std::size_t k) { return c[k].force.norm(); });
  add_vec3(b, "CellData", "normal_force", n,
           [&](std::size_t k) -> Vec2 { return c[k].force.dot(c[k].normal) * c[k].normal; });
  add_vec3(b, "CellData", "force", n, [&](std::size_t k) { return c[k].force; });
  add_cell_scalar<double>(b, "overlap_area", n, [&](std::size_t k) { return c[k].overlap_area; });
  add_cell_scalar<std::int32_t>(b, "is_wall", n, [&](std::size_t k) { return c[k].is_wall(); });
  add_cell_scalar<std::int32_t>(b, "i", n, [&](std::size_t k) { return c[k].i; });
  add_cell_scalar<std::int32_t>(b, "j", n, [&](std::size_t k) { return c[k].j; });
  add_vec3(b, "Points", "Points", 2 * n, [&](std::size_t p) -> Vec2 {
    const auto& k = c[p / 2];
    if (p % 2 == 0)
      return s.centre[k.i];
    return k.is_wall() ? k.point : s.centre[k.j];
  });
  add_cells(
      b, 2 * n, n, [](std::size_t k) { return 2 * (k + 1); }, vtk_line);
  return b.finish();
}

void write_grains_vtu(const std::string& path, const ContactNetworkSnapshot& s) {
  std::string xml;
  try {
    xml = encode_grains_vtu(s);
  } catch (const std::runtime_error& e) {
    throw std::runtime_error("cannot write '" + path + "': " + e.what());
  }
  write_file_atomically(path, xml);
}

void write_contacts_vtu(const std::string& path, const ContactNetworkSnapshot& s) {
  std::string xml;
  try {
    xml = encode_contacts_vtu(s);
  } catch (const std::runtime_error& e) {
    throw std::runtime_error("cannot write '" + path + "': " + e.what());
  }
  write_file_atomically(path, xml);
}

} // namespace cosmic::micro
