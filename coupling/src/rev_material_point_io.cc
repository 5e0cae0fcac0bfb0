// RevMaterialPoint's committed state in binary, for the checkpoints of FE2 runs.
#include "cosmic/coupling/rev_material_point.h"

#include <cosmic/micro/binary_io.h>
#include <istream>
#include <ostream>
#include <stdexcept>

namespace cosmic::coupling {

namespace {
constexpr char magic[9] = "COSMREV1";
constexpr std::uint32_t version = 1;
} // namespace

void RevMaterialPoint::save(std::ostream& os) const {
  micro::binary::put_header(os, magic, version);
  micro::binary::put(os, committed_kinematics_.strain);
  micro::binary::put(os, committed_kinematics_.curvature);
  committed_.save(os);
}

void RevMaterialPoint::load(std::istream& is) {
  micro::binary::check_header(is, magic, version, "REV state");
  CosseratKinematics k;
  micro::binary::get(is, k.strain, "REV strain");
  micro::binary::get(is, k.curvature, "REV curvature");
  micro::Sample s = micro::Sample::load(is);
  if (s.size() != committed_.size())
    throw std::runtime_error("REV state of " + std::to_string(s.size()) + " grains for an REV of " +
                             std::to_string(committed_.size()));
  committed_ = std::move(s);
  committed_kinematics_ = k;
  revert();
}

} // namespace cosmic::coupling
