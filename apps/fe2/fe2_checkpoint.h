#pragma once
// The checkpoint of fe2_biaxial (<Output/Directory>/checkpoint.bin): the converged macro
// solution and the last step's increment of it by support point, every REV's committed state
// by quadrature-point position, the load path and the tables written so far. Keyed by positions,
// not by rank or DoF numbers, so a run checkpointed on N ranks continues on any number of ranks.
// The file is checked (micro/checked_file.h: magic, version, size, CRC-32) and carries the
// parameters it was written with; a restart with other parameters is refused naming the first
// differing entry, unless the differences are solver controls and they are allowed
// (--change-controls).
#include "cosmic/macro/cosserat_problem.h"
#include "cosmic/macro/load_stepping.h"

#include <string>
#include <utility>
#include <vector>

namespace cosmic::fe2 {
class MicroscaleModel;
}

namespace cosmic::macro {

/// What a restart needs beside the solution and the REVs.
struct Fe2RunRecord {
  LoadPathState path;
  std::string parameters; ///< the parameters as used (ParameterHandler::ShortPRM)
  std::string response_csv, newton_csv;
  std::vector<std::pair<double, std::string>> pvd; ///< (load factor, .pvtu) of the fields
  /// The solver controls this run changes against the checkpointed one (allowed changes).
  std::vector<std::string> changed_controls;
};

/// Collective; rank 0 writes `path` atomically. `revs` may be null (a model without history).
void write_fe2_checkpoint(const std::string& path, const CosseratProblem& problem,
                          const fe2::MicroscaleModel* revs, const Fe2RunRecord& record);

/// Collective: every rank reads `path`, checks it against `parameters` (ShortPRM of this
/// run), and restores the converged solution of `problem` (after setup) and the committed
/// state of every REV of `revs`. Throws std::runtime_error naming the path and the problem.
/// Other parameters are refused, unless `allow_control_changes` and they are solver controls
/// (Newton, Load stepping, Linear solver, Output, the REV solver's entries of
/// Material model/Dem rev but REV size, Boundary constraint and Stress definition).
Fe2RunRecord read_fe2_checkpoint(const std::string& path, const std::string& parameters,
                                 CosseratProblem& problem, fe2::MicroscaleModel* revs,
                                 bool allow_control_changes = false);

} // namespace cosmic::macro
