// RevMaterialPoint's committed state in binary, for the checkpoints of FE2 runs, and what an
// evaluation reads and leaves, for evaluating a point in another process.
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
constexpr char input_magic[9] = "COSMREVI";
constexpr char output_magic[9] = "COSMREVO";
constexpr std::uint32_t exchange_version = 2; // 2: with the flow latch

void put_q(std::ostream& os, const Eigen::VectorXd& q) {
  micro::binary::put(os, std::vector<double>(q.data(), q.data() + q.size()));
}
Eigen::VectorXd get_q(std::istream& is, const char* what) {
  std::vector<double> v;
  micro::binary::get(is, v, what);
  return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
}

/// A sample of `like`'s grain count, with its background damping (which Sample::save does not
/// write: the REV's constructor sets it).
micro::Sample get_sample(std::istream& is, const micro::Sample& like) {
  micro::Sample s = micro::Sample::load(is);
  if (s.size() != like.size())
    throw std::runtime_error("REV state of " + std::to_string(s.size()) + " grains for an REV of " +
                             std::to_string(like.size()));
  s.set_background_damping(like.background_damping());
  return s;
}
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
  committed_ = get_sample(is, committed_);
  committed_kinematics_ = k;
  committed_equilibrium_ = (kind & 1) != 0;
  committed_quasi_static_ = (kind & 2) != 0;
  committed_flowing_ = (kind & 4) != 0;
  committed_tangent_ = tangent;
  revert();
}

void RevMaterialPoint::set_search_memory(const SearchMemory& m) {
  relaxed_q_ = m.relaxed_q;
  warm_q_ = m.warm_q;
  relaxed_kinematics_ = m.relaxed_kinematics;
  warm_kinematics_ = m.warm_kinematics;
  relaxed_valid_ = m.relaxed_valid;
  warm_valid_ = m.warm_valid;
  flow_latched_ = m.flow_latched;
}

namespace {
void put_memory(std::ostream& os, const RevMaterialPoint::SearchMemory& m) {
  micro::binary::put(os, m.relaxed_kinematics);
  micro::binary::put(os, m.warm_kinematics);
  micro::binary::put(os, std::uint8_t((m.relaxed_valid ? 1 : 0) | (m.warm_valid ? 2 : 0) |
                                      (m.flow_latched ? 4 : 0)));
  put_q(os, m.relaxed_q);
  put_q(os, m.warm_q);
}
RevMaterialPoint::SearchMemory get_memory(std::istream& is) {
  RevMaterialPoint::SearchMemory m;
  micro::binary::get(is, m.relaxed_kinematics, "REV relaxed kinematics");
  micro::binary::get(is, m.warm_kinematics, "REV warm-start kinematics");
  std::uint8_t valid = 0;
  micro::binary::get(is, valid, "REV search memory");
  m.relaxed_valid = (valid & 1) != 0;
  m.warm_valid = (valid & 2) != 0;
  m.flow_latched = (valid & 4) != 0;
  m.relaxed_q = get_q(is, "REV relaxed state");
  m.warm_q = get_q(is, "REV warm-start state");
  return m;
}
} // namespace

void RevMaterialPoint::save_evaluation_input(std::ostream& os) const {
  micro::binary::put_header(os, input_magic, exchange_version);
  save(os); // the committed state, as a checkpoint has it
  put_memory(os, search_memory());
}

void RevMaterialPoint::load_evaluation_input(std::istream& is) {
  micro::binary::check_header(is, input_magic, exchange_version, "REV evaluation input");
  load(is); // drops the trial state and the search memory
  set_search_memory(get_memory(is));
}

void RevMaterialPoint::save_evaluation_output(std::ostream& os) const {
  micro::binary::put_header(os, output_magic, exchange_version);
  micro::binary::put(os, trial_kinematics_);
  const std::uint8_t kind = (has_trial_ ? 1 : 0) | (trial_equilibrium_ ? 2 : 0) |
                            (trial_quasi_static_ ? 4 : 0) | (trial_flowing_ ? 8 : 0);
  micro::binary::put(os, kind);
  micro::binary::put(os, trial_tangent_);
  // evaluate() computes a committed equilibrium's tangent where it was not asked before.
  micro::binary::put(os, committed_tangent_);
  micro::binary::put(os, response_);
  put_memory(os, search_memory());
  trial_.save(os);
}

void RevMaterialPoint::load_evaluation_output(std::istream& is) {
  micro::binary::check_header(is, output_magic, exchange_version, "REV evaluation output");
  CosseratKinematics k;
  micro::binary::get(is, k, "REV kinematics");
  std::uint8_t kind = 0;
  micro::binary::get(is, kind, "REV trial kind");
  Eigen::Matrix<double, 6, 6> trial_tangent, committed_tangent;
  micro::binary::get(is, trial_tangent, "REV tangent");
  micro::binary::get(is, committed_tangent, "REV tangent");
  RevMaterialResponse response;
  micro::binary::get(is, response, "REV response");
  const SearchMemory memory = get_memory(is);
  trial_ = get_sample(is, committed_);
  trial_kinematics_ = k;
  has_trial_ = (kind & 1) != 0;
  trial_equilibrium_ = (kind & 2) != 0;
  trial_quasi_static_ = (kind & 4) != 0;
  trial_flowing_ = (kind & 8) != 0;
  trial_tangent_ = trial_tangent;
  committed_tangent_ = committed_tangent;
  response_ = response;
  set_search_memory(memory);
}

} // namespace cosmic::coupling
