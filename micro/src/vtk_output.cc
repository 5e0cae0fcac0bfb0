#include "vtu_builder.h"

#include <cosmic/micro/atomic_file.h>
#include <cosmic/micro/snapshot_io.h>
#include <cosmic/micro/vtk_output.h>
#include <cstring>
#include <stdexcept>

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
  *b.add_typed<double>("FieldData", "Float64", "TimeValue", 1, 1) = s.time;
  *b.add_typed<std::int64_t>("FieldData", "Int64", "Step", 1, 1) = s.step;
}

/// Copies 2D vectors into a 3-component array with z = 0.
void put_xyz(double* out, const Vec2& v) {
  out[0] = v.x();
  out[1] = v.y();
  out[2] = 0.0;
}

template <class F>
void add_vec3(detail::VtuBuilder& b, const char* section, const char* name, std::size_t n,
              F&& vec_of) {
  double* p = b.add_typed<double>(section, "Float64", name, 3, n);
  for (std::size_t k = 0; k < n; ++k)
    put_xyz(p + 3 * k, vec_of(k));
}

template <class F>
void add_scalar(detail::VtuBuilder& b, const char* name, std::size_t n, F&& value_of) {
  double* p = b.add_typed<double>("CellData", "Float64", name, 1, n);
  for (std::size_t k = 0; k < n; ++k)
    p[k] = value_of(k);
}

template <class F>
void add_int(detail::VtuBuilder& b, const char* name, std::size_t n, F&& value_of) {
  auto* p = b.add_typed<std::int32_t>("CellData", "Int32", name, 1, n);
  for (std::size_t k = 0; k < n; ++k)
    p[k] = static_cast<std::int32_t>(value_of(k));
}

} // namespace

std::string encode_grains_vtu(const ContactNetworkSnapshot& s) {
  check(s, "grains .vtu");
  const std::size_t n = s.grain_count(), v = s.vertices.size();
  detail::VtuBuilder b(v, n);
  add_time(b, s);
  add_int(b, "id", n, [](std::size_t g) { return g; });
  add_scalar(b, "rotation", n, [&](std::size_t g) { return s.rotation[g]; });
  add_vec3(b, "CellData", "velocity", n, [&](std::size_t g) { return s.velocity[g]; });
  add_scalar(b, "angular_velocity", n, [&](std::size_t g) { return s.angular_velocity[g]; });
  add_vec3(b, "Points", "Points", v, [&](std::size_t k) { return s.vertices[k]; });
  auto* conn = b.add_typed<std::int64_t>("Cells", "Int64", "connectivity", 1, v);
  for (std::size_t k = 0; k < v; ++k)
    conn[k] = static_cast<std::int64_t>(k);
  auto* off = b.add_typed<std::int64_t>("Cells", "Int64", "offsets", 1, n);
  for (std::size_t g = 0; g < n; ++g)
    off[g] = s.vertex_offset[g + 1];
  auto* types = b.add_typed<std::uint8_t>("Cells", "UInt8", "types", 1, n);
  std::memset(types, vtk_polygon, n);
  return b.finish();
}

std::string encode_contacts_vtu(const ContactNetworkSnapshot& s) {
  check(s, "contacts .vtu");
  const auto& c = s.contacts;
  const std::size_t n = c.size();
  detail::VtuBuilder b(2 * n, n);
  add_time(b, s);
  add_scalar(b, "force_magnitude", n, [&](std::size_t k) { return c[k].force.norm(); });
  add_vec3(b, "CellData", "normal_force", n,
           [&](std::size_t k) -> Vec2 { return c[k].force.dot(c[k].normal) * c[k].normal; });
  add_vec3(b, "CellData", "force", n, [&](std::size_t k) { return c[k].force; });
  add_scalar(b, "overlap_area", n, [&](std::size_t k) { return c[k].overlap_area; });
  add_int(b, "is_wall", n, [&](std::size_t k) { return c[k].is_wall() ? 1 : 0; });
  add_int(b, "i", n, [&](std::size_t k) { return c[k].i; });
  add_int(b, "j", n, [&](std::size_t k) { return c[k].j; });
  add_vec3(b, "Points", "Points", 2 * n, [&](std::size_t p) -> Vec2 {
    const auto& k = c[p / 2];
    if (p % 2 == 0)
      return s.centre[k.i];
    return k.is_wall() ? k.point : s.centre[k.j];
  });
  auto* conn = b.add_typed<std::int64_t>("Cells", "Int64", "connectivity", 1, 2 * n);
  for (std::size_t p = 0; p < 2 * n; ++p)
    conn[p] = static_cast<std::int64_t>(p);
  auto* off = b.add_typed<std::int64_t>("Cells", "Int64", "offsets", 1, n);
  for (std::size_t k = 0; k < n; ++k)
    off[k] = static_cast<std::int64_t>(2 * (k + 1));
  auto* types = b.add_typed<std::uint8_t>("Cells", "UInt8", "types", 1, n);
  std::memset(types, vtk_line, n);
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
