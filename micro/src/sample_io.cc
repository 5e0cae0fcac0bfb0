// Checkpoint of a Sample: every member that influences later steps, in native binary form.
// World vertices are recomputed; the results of the last force evaluation are kept, because
// the servo of the next step and the diagnostics read them.
#include <cosmic/micro/binary_io.h>
#include <cosmic/micro/sample.h>

namespace cosmic::micro {

namespace {
constexpr char magic[9] = "COSMSMPL";
constexpr std::uint32_t version = 1;
} // namespace

void Sample::save(std::ostream& os) const {
  using binary::put;
  binary::put_header(os, magic, version);
  put(os, params_);
  put(os, walls_);
  put(os, body_);
  put(os, offset_);
  put(os, mass_);
  put(os, inertia_);
  put(os, area_);
  put(os, radius_);
  put(os, bounding_radius_);
  for (const auto& r : dofs_.r)
    put(os, r);
  put(os, prescribed_);
  put(os, step_);
  put(os, time_);
  put(os, neighbors_.skin);
  put(os, neighbors_.pairs);
  put(os, neighbors_.reference_position);
  put(os, neighbors_.reference_wall);
  put(os, neighbors_.builds);
  put(os, force_);
  put(os, torque_);
  put(os, results_);
  put(os, max_overlap_ratio_);
  put(os, max_overlap_pair_);
  if (!os)
    throw std::runtime_error("writing the sample checkpoint failed");
}

Sample Sample::load(std::istream& is) {
  using binary::get;
  binary::check_header(is, magic, version, "cosmic sample checkpoint");
  Sample s;
  get(is, s.params_, "parameters");
  get(is, s.walls_, "walls");
  get(is, s.body_, "grain shapes");
  get(is, s.offset_, "grain offsets");
  get(is, s.mass_, "masses");
  get(is, s.inertia_, "inertias");
  get(is, s.area_, "areas");
  get(is, s.radius_, "radii");
  get(is, s.bounding_radius_, "bounding radii");
  for (auto& r : s.dofs_.r)
    get(is, r, "state");
  get(is, s.prescribed_, "kinematic control");
  get(is, s.step_, "step");
  get(is, s.time_, "time");
  get(is, s.neighbors_.skin, "skin");
  get(is, s.neighbors_.pairs, "neighbour list");
  get(is, s.neighbors_.reference_position, "neighbour list");
  get(is, s.neighbors_.reference_wall, "neighbour list");
  get(is, s.neighbors_.builds, "neighbour list");
  get(is, s.force_, "forces");
  get(is, s.torque_, "moments");
  get(is, s.results_, "contacts");
  get(is, s.max_overlap_ratio_, "contacts");
  get(is, s.max_overlap_pair_, "contacts");
  const std::size_t n = s.mass_.size();
  if (s.offset_.size() != n + 1 || s.dofs_.size() != 3 * n || s.prescribed_.size() != 3 * n ||
      static_cast<std::size_t>(s.offset_.back()) != s.body_.size() ||
      s.results_.size() != s.neighbors_.pairs.size())
    throw std::runtime_error("sample checkpoint is inconsistent (array sizes do not match)");
  s.compute_body_normals();
  s.update_world_vertices();
  return s;
}

} // namespace cosmic::micro
