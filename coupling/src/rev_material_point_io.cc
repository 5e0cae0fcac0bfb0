// RevMaterialPoint's committed state in binary, for the checkpoints of FE2 runs.
#include "cosmic/coupling/rev_material_point.h"

#include <cosmic/micro/binary_io.h>
#include <istream>
#include <ostream>
#include <stdexcept>

namespace cosmic::coupling {

namespace {
constexpr char magic[9] = "COSMREV1";
constexpr std::uint32_t version = 2; // 2: with the kind of the committed equilibrium
} // namespace

void RevMaterialPoint::save(std::ostream& os) const {
  micro::binary::put_header(os, magic, version);
  micro::binary::put(os, committed_kinematics_.strain);
  micro::binary::put(os, committed_kinematics_.curvature);
  const std::uint8_t kind = (committed_equilibrium_ ? 1 : 0) | (committed_quasi_static_ ? 2 : 0);
  micro::binary::put(os, kind);
  committed_.save(os);
}

void RevMaterialPoint::load(std::istream& is) {
  micro::binary::check_header(is, magic, version, "REV state");
  CosseratKinematics k;
  micro::binary::get(is, k.strain, "REV strain");
  micro::binary::get(is, k.curvature, "REV curvature");
  std::uint8_t kind = 0;
  micro::binary::get(is, kind, "REV equilibrium kind");
  micro::Sample s = micro::Sample::load(is);
  if (s.size() != committed_.size())
    throw std::runtime_error("REV state of " + std::to_string(s.size()) + " grains for an REV of " +
                             std::to_string(committed_.size()));
  committed_ = std::move(s);
  committed_kinematics_ = k;
  committed_equilibrium_ = (kind & 1) != 0;
  committed_quasi_static_ = (kind & 2) != 0;
  revert();
}

} // namespace cosmic::coupling
