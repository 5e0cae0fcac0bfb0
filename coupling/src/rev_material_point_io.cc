// RevMaterialPoint's committed state in binary, for the checkpoints of FE2 runs.
#include "cosmic/coupling/rev_material_point.h"

#include <cosmic/micro/binary_io.h>
#include <istream>
#include <limits>
#include <ostream>
#include <stdexcept>

namespace cosmic::coupling {

namespace {
constexpr char magic[9] = "COSMREV1";
// 2: with the kind of the committed equilibrium; 3: with its tangent and whether it flows (read:
// 2 and 3).
constexpr std::uint32_t version = 3;
} // namespace

void RevMaterialPoint::save(std::ostream& os) const {
  micro::binary::put_header(os, magic, version);
  micro::binary::put(os, committed_kinematics_.strain);
  micro::binary::put(os, committed_kinematics_.curvature);
  const std::uint8_t kind = (committed_equilibrium_ ? 1 : 0) | (committed_quasi_static_ ? 2 : 0) |
                            (committed_flowing_ ? 4 : 0);
  micro::binary::put(os, kind);
  micro::binary::put(os, committed_tangent_);
  committed_.save(os);
}

void RevMaterialPoint::load(std::istream& is) {
  const std::uint32_t v = micro::binary::read_header(is, magic, 2, version, "REV state");
  CosseratKinematics k;
  micro::binary::get(is, k.strain, "REV strain");
  micro::binary::get(is, k.curvature, "REV curvature");
  std::uint8_t kind = 0;
  micro::binary::get(is, kind, "REV equilibrium kind");
  // Version 2 has no tangent: a flowing REV condenses the committed equilibrium's when asked.
  Eigen::Matrix<double, 6, 6> tangent =
      Eigen::Matrix<double, 6, 6>::Constant(std::numeric_limits<double>::quiet_NaN());
  if (v >= 3)
    micro::binary::get(is, tangent, "REV tangent");
  micro::Sample s = micro::Sample::load(is);
  if (s.size() != committed_.size())
    throw std::runtime_error("REV state of " + std::to_string(s.size()) + " grains for an REV of " +
                             std::to_string(committed_.size()));
  committed_ = std::move(s);
  committed_kinematics_ = k;
  committed_equilibrium_ = (kind & 1) != 0;
  committed_quasi_static_ = (kind & 2) != 0;
  committed_flowing_ = (kind & 4) != 0;
  committed_tangent_ = tangent;
  revert();
}

} // namespace cosmic::coupling
