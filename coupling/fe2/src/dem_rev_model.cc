#include "basis_grains.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cosmic/coupling/ellipticity.h>
#include <cosmic/fe2/dem_rev_model.h>
#include <cosmic/micro/binary_io.h>
#include <sstream>
#include <stdexcept>

namespace cosmic::fe2 {

namespace {

constexpr const char* section = "Material model/Dem rev/";

void check(bool ok, const std::string& entry, const std::string& what) {
  if (!ok)
    throw std::invalid_argument(std::string("input entry '") + section + entry + "': " + what);
}

void store(const coupling::RevMaterialResponse& r, std::size_t q, macro::ConstitutiveOutputs& out) {
  store_response(r.average.stress, r.average.couple_stress, r.tangent, q, out);
}

/// Why a response cannot be used by the macro model (empty: it can).
std::string unusable(const coupling::RevMaterialResponse& r) {
  if (!r.converged && !r.flowing)
    return "no equilibrium (unbalanced force ratio " + std::to_string(r.unbalanced_force_ratio) +
           ", path " + to_string(r.path) + ", last Newton " +
           (r.newton_converged ? "converged" : "unconverged") + " at residual " +
           std::to_string(r.newton_residual) + ", min pivot ratio " +
           std::to_string(r.min_pivot_ratio) + ")";
  if (r.average.status != coupling::RevStatus::ok)
    return std::string("no averages (") + coupling::to_string(r.average.status) + ")";
  if (!r.tangent.allFinite())
    return "non-finite tangent";
  return {};
}

/// Evaluates `point` at k with its tangent: why it failed (empty: usable) and how long it took.
std::string evaluate_rev(coupling::RevMaterialPoint& point, const coupling::CosseratKinematics& k,
                         double& seconds) {
  const auto t0 = std::chrono::steady_clock::now();
  std::string why;
  try {
    why = unusable(point.evaluate(k, true));
  } catch (const std::exception& e) {
    why = e.what();
  }
  seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return why;
}

} // namespace

void DemRevModel::evaluate_point(std::size_t q, const coupling::CosseratKinematics& k,
                                 std::string& why) {
  why = evaluate_rev(points_[q], k, point_seconds_[q]);
  responses_[q] = points_[q].response();
}

void DemRevModel::evaluate_packed(const std::string& in, std::string& out) {
  // What fails here (a replica that cannot be cut, data that do not fit) is the point's
  // failure, reported to its owner without a state: RankBalance's callbacks must not throw.
  double seconds = 0;
  std::string why;
  std::ostringstream state;
  try {
    std::istringstream is(in);
    std::int32_t basis = 0;
    std::uint8_t held = 0;
    coupling::CosseratKinematics k;
    micro::binary::get(is, basis, "REV basis grain");
    micro::binary::get(is, held, "REV constraint");
    micro::binary::get(is, k, "REV kinematics");
    auto it = replicas_.find({basis, held != 0});
    if (it == replicas_.end()) {
      coupling::RevMaterialParameters p = rev_;
      if (held)
        p.boundary = coupling::RevBoundary::affine;
      it = replicas_
               .emplace(std::make_pair(basis, held != 0),
                        coupling::RevMaterialPoint(*source_, basis, rev_radius(), p))
               .first;
    }
    coupling::RevMaterialPoint& point = it->second;
    point.load_evaluation_input(is);
    why = evaluate_rev(point, k, seconds);
    point.save_evaluation_output(state);
  } catch (const std::exception& e) {
    why = std::string("on another rank: ") + e.what();
    state.str("");
  }
  std::ostringstream os;
  micro::binary::put(os, seconds);
  micro::binary::put(os, std::vector<char>(why.begin(), why.end()));
  out += os.str();
  out += state.str();
}

void DemRevModel::declare_parameters(dealii::ParameterHandler& prm) {
  namespace P = dealii::Patterns;
  const coupling::RevMaterialParameters d;
  prm.declare_entry("REV size", "5", P::Integer(),
                    "REV_n at every quadrature point: the grains within n/2 mean diameters of the "
                    "point's basis grain (Basis grains), >= 3.");
  prm.declare_entry("Basis grains", "inside", P::Selection("inside|nearest"),
                    "The basis grain of a quadrature point: inside, the grain nearest to the "
                    "point among those whose REV lies inside the specimen (centre at least the "
                    "REV radius from every wall; a point nearer a wall takes the REV of the "
                    "nearest such grain); nearest, the grain nearest to the point, whose REV "
                    "near a wall is cut by it (a quarter of an REV in a corner; docs/fe2.md).");
  prm.declare_entry("Solver", "newton", P::Selection("newton|dynamic"),
                    "Interior equilibrium of an REV: newton (static, exact stiffness, condensed "
                    "tangent; falls back to the dynamics where it must) | dynamic (damped DEM, "
                    "finite-difference tangent).");
  prm.declare_entry("Newton tolerance", "1e-9", P::Double(),
                    "Largest generalized force on a free grain over the mean contact force, > 0. "
                    "It sets the floor of the macro residual (Newton/Absolute residual); below "
                    "about 1e-11 some REVs reach their round-off first and fall back.");
  prm.declare_entry("Newton max iterations", std::to_string(d.newton.max_iterations), P::Integer(),
                    ">= 1.");
  prm.declare_entry("Max grain move", "0.25", P::Double(),
                    "Newton's result is refused (the dynamics take over) if a grain moved more "
                    "than this from the predictor [mean grain diameters], > 0.");
  prm.declare_entry("Relaxation tolerance", "1e-6", P::Double(),
                    "The dynamics: unbalanced force ratio at which the interior is relaxed, > 0.");
  prm.declare_entry("Stress definition", "rim half", P::Selection("rim half|boundary"),
                    "<T> of an REV: rim half (the boundary formula with the contacts between two "
                    "boundary particles counted half, free of the V_R bias, docs/method.md 5.2) | "
                    "boundary (the seed's (61)).");
  prm.declare_entry("Boundary constraint", "affine", P::Selection("affine|periodic|minimal"),
                    "How the boundary particles of an REV follow gamma and kappa (docs/method.md "
                    "5.3): affine (D, the seed's: held on the affine field, the stiff bound) | "
                    "periodic (P: opposite particles share their fluctuations) | minimal (T: "
                    "only the least-squares fit of the boundary motion is prescribed, the soft "
                    "bound). periodic and minimal need Solver = newton.");
  prm.declare_entry("Max substeps", "16", P::Integer(),
                    "periodic and minimal: an increment the REV's Newton cannot take is split "
                    "into up to this many substeps before the point fails (and the macro step "
                    "is cut back), >= 1.");
  prm.declare_entry("Relaxation", "continuation", P::Selection("continuation|descent"),
                    "How an REV that Newton (and its substeps) could not take is relaxed before "
                    "Newton polishes it; also D's first fallback before its dynamics: "
                    "continuation (pseudo-transient, damped Newton steps) | descent (inertial, "
                    "FIRE, forces only: it follows a collapsing REV through its rearrangement).");
  prm.declare_entry("Max descent iterations", std::to_string(d.max_descent_iterations),
                    P::Integer(), "Relaxation = descent: force evaluations, >= 1.");
  prm.declare_entry("Descent Newton interval", std::to_string(d.descent_newton_interval),
                    P::Integer(),
                    "Relaxation = descent: Newton is tried from the descent's state after every "
                    "this many force evaluations, and a stable equilibrium ends the descent, "
                    ">= 1.");
  prm.declare_entry("Descent stall ratio", "0.9", P::Double(),
                    "Relaxation = descent with a quasi-static tolerance: after a chunk of Descent "
                    "Newton interval evaluations that Newton cannot end, the descent stops if its "
                    "residual is above this fraction of the one after the previous chunk and its "
                    "state is acceptable as quasi-static (that state is taken), in [0, 1); 0: "
                    "never (it runs to 1e-3 of the tolerance or to Max descent iterations).");
  prm.declare_entry("Descend from relaxed", "false", P::Bool(),
                    "Relaxation = descent: an REV that relaxed in an earlier Newton iteration of "
                    "the step, and that Newton and the substeps cannot take, descends from that "
                    "relaxed state moved to the new strains (it has rearranged already), and "
                    "from the affine predictor only if that fails.");
  prm.declare_entry("Warm start", "false", P::Bool(),
                    "Newton is tried first from the REV's trial state of the previous Newton "
                    "iteration of the step, if that was a Newton equilibrium, moved to the new "
                    "strains (fewer iterations than from the committed state); where it fails, "
                    "the REV starts from its committed state as without it.");
  prm.declare_entry("Flow iterations", "0", P::Integer(),
                    "periodic and minimal with Relaxation = descent: an REV for which no "
                    "acceptable static state is found flows; it answers with its state after "
                    "exactly this many descent evaluations from the predictor (not in "
                    "equilibrium) and the tangent of its last accepted equilibrium, as the "
                    "peers' REVs answer after a fixed number of DEM steps (docs/method.md 6.4), "
                    ">= 0; 0: the point fails and the step is cut back.");
  prm.declare_entry("Flow strain", "0", P::Double(),
                    "With Flow iterations: a flowing REV asked a strain increment from its "
                    "committed state whose largest component (|dgamma_ij|, |dkappa_j| times the "
                    "mean grain diameter) is delta flows Flow iterations times min(1, delta / "
                    "this) evaluations: at its committed kinematics it answers its committed "
                    "state, and a cut-back step flows less (docs/method.md 6.4), >= 0; 0: always "
                    "Flow iterations.");
  prm.declare_entry("Steady flow", "false", P::Bool(),
                    "With Flow iterations: an REV that Newton cannot take flows at once (no "
                    "relaxation), and one that has flowed or been accepted quasi-static in a "
                    "load step (or whose committed state flows) answers every later Newton "
                    "iteration of the step by the flow from the predictor alone, with the "
                    "flow's own tangent by finite differences: a continuous function of the "
                    "strains; at the end of the step a flowing state within the Quasi-static "
                    "tolerance and stable becomes an equilibrium again (docs/method.md 6.4). "
                    "Measured in docs/fe2.md: no gain at the band's stall, several times the "
                    "cost before it.");
  prm.declare_entry(
      "Max strain increment", "0", P::Double(),
      "A point asked a strain increment from its committed state whose largest "
      "component (|dgamma_ij|, |dkappa_j| times the mean grain diameter) exceeds "
      "this fails the evaluation before any REV searches (the macro Newton halves "
      "the correction or cuts the step back): an iterate thrown far by a near-singular "
      "tangent otherwise costs every REV its longest searches, >= 0; 0: no limit.");
  prm.declare_entry("Quasi-static tolerance", "0", P::Double(),
                    "A relaxed REV whose largest force on a free grain is at most this fraction "
                    "of the larger of its mean contact force and that of the consolidated state, "
                    "and which Newton cannot polish to its tolerance, is accepted as it is (its "
                    "stress is then off by about this fraction of the larger of its stress and "
                    "the confinement), >= 0; 0: never.");
  prm.declare_entry("Threads", "1", P::Integer(),
                    "OpenMP threads per MPI rank for the REVs of the rank, >= 1.");
  prm.declare_entry("Balance ranks", "true", P::Bool(),
                    "With Threads = 1 on several MPI ranks: a rank done with its REVs in a "
                    "Newton iteration evaluates REVs of the ranks that are not (each answers as "
                    "it would on its own rank, bit for bit; docs/fe2.md). false: every rank "
                    "evaluates its own and waits for the slowest.");
}

void DemRevModel::parse_parameters(dealii::ParameterHandler& prm) {
  coupling::RevMaterialParameters r;
  const int n = prm.get_integer("REV size");
  check(n >= 3, "REV size", "must be >= 3, got " + std::to_string(n));
  r.solver =
      prm.get("Solver") == "dynamic" ? coupling::RevSolver::dynamic : coupling::RevSolver::newton;
  r.newton.tolerance = prm.get_double("Newton tolerance");
  check(r.newton.tolerance > 0, "Newton tolerance", "must be > 0");
  r.newton.max_iterations = prm.get_integer("Newton max iterations");
  check(r.newton.max_iterations >= 1, "Newton max iterations", "must be >= 1");
  r.max_grain_move = prm.get_double("Max grain move");
  check(r.max_grain_move > 0, "Max grain move", "must be > 0");
  r.unbalanced_tolerance = prm.get_double("Relaxation tolerance");
  check(r.unbalanced_tolerance > 0, "Relaxation tolerance", "must be > 0");
  r.stress = prm.get("Stress definition") == "boundary" ? coupling::RevStressDefinition::boundary
                                                        : coupling::RevStressDefinition::rim_half;
  const std::string boundary = prm.get("Boundary constraint");
  r.boundary = boundary == "periodic"  ? coupling::RevBoundary::periodic
               : boundary == "minimal" ? coupling::RevBoundary::minimal
                                       : coupling::RevBoundary::affine;
  check(r.boundary == coupling::RevBoundary::affine || r.solver == coupling::RevSolver::newton,
        "Boundary constraint", boundary + " needs Solver = newton");
  r.max_substeps = prm.get_integer("Max substeps");
  check(r.max_substeps >= 1, "Max substeps", "must be >= 1");
  r.relaxation = prm.get("Relaxation") == "descent" ? coupling::RevRelaxation::descent
                                                    : coupling::RevRelaxation::continuation;
  r.max_descent_iterations = prm.get_integer("Max descent iterations");
  check(r.max_descent_iterations >= 1, "Max descent iterations", "must be >= 1");
  r.descent_newton_interval = prm.get_integer("Descent Newton interval");
  check(r.descent_newton_interval >= 1, "Descent Newton interval", "must be >= 1");
  r.descent_stall_ratio = prm.get_double("Descent stall ratio");
  check(r.descent_stall_ratio >= 0 && r.descent_stall_ratio < 1, "Descent stall ratio",
        "must be in [0, 1)");
  r.descend_from_relaxed = prm.get_bool("Descend from relaxed");
  r.warm_start = prm.get_bool("Warm start");
  max_strain_increment_ = prm.get_double("Max strain increment");
  check(max_strain_increment_ >= 0, "Max strain increment", "must be >= 0");
  r.flow_iterations = prm.get_integer("Flow iterations");
  check(r.flow_iterations >= 0, "Flow iterations", "must be >= 0");
  r.flow_strain = prm.get_double("Flow strain");
  check(r.flow_strain >= 0, "Flow strain", "must be >= 0");
  r.steady_flow = prm.get_bool("Steady flow");
  r.quasi_static_tolerance = prm.get_double("Quasi-static tolerance");
  check(r.quasi_static_tolerance >= 0, "Quasi-static tolerance", "must be >= 0");
  const int threads = prm.get_integer("Threads");
  check(threads >= 1, "Threads", "must be >= 1");
  set_parameters(n, r, threads, max_strain_increment_, prm.get_bool("Balance ranks"));
  basis_inside_ = prm.get("Basis grains") == "inside";
}

void DemRevModel::set_parameters(int rev_size, const coupling::RevMaterialParameters& rev,
                                 int threads, double max_strain_increment, bool balance_ranks) {
  max_strain_increment_ = max_strain_increment;
  balance_ranks_ = balance_ranks;
  rev_size_ = rev_size;
  rev_ = rev;
  threads_ = threads;
}

void DemRevModel::set_source(std::shared_ptr<const micro::Sample> specimen,
                             const micro::Vec2& offset) {
  source_ = std::move(specimen);
  offset_ = offset;
}

void DemRevModel::set_communicator(MPI_Comm comm) {
  balance_ = std::make_unique<RankBalance>(comm);
}

void DemRevModel::initialize(std::size_t) {
  throw std::logic_error("DemRevModel: initialize needs the positions of the points");
}

void DemRevModel::initialize(const std::vector<macro::Point<2>>& positions) {
  if (!source_)
    throw std::logic_error("DemRevModel: no source specimen (call set_source first)");
  const micro::Sample& s = *source_;
  const double radius = rev_radius();
  const std::size_t n = positions.size();
  std::vector<micro::Vec2> x(n);
  for (std::size_t q = 0; q < n; ++q)
    x[q] = micro::Vec2(positions[q][0], positions[q][1]) + offset_;
  BasisChoice basis = choose_basis_grains(s, x, radius, basis_inside_, rev_size_);
  basis_ = std::move(basis.grain);
  near_wall_points_ = basis.near_wall;
  // One REV per point; the construction (membership, boundary, constraints) in parallel.
  std::vector<std::unique_ptr<coupling::RevMaterialPoint>> made(n);
  std::string error;
#pragma omp parallel for schedule(dynamic, 8) num_threads(threads_)
  for (std::size_t q = 0; q < n; ++q) {
    try {
      made[q] = std::make_unique<coupling::RevMaterialPoint>(s, basis_[q], radius, rev_);
      // The source state is probed with the whole static chain: the steady flow (which flows
      // where Newton fails) would hold a point that the relaxation takes.
      bool in_equilibrium = true;
      if (rev_.boundary != coupling::RevBoundary::affine && rev_.steady_flow) {
        coupling::RevMaterialParameters probe = rev_;
        probe.steady_flow = false;
        in_equilibrium = coupling::RevMaterialPoint(s, basis_[q], radius, probe)
                             .evaluate(coupling::CosseratKinematics{})
                             .converged;
      } else if (rev_.boundary != coupling::RevBoundary::affine) {
        in_equilibrium = made[q]->evaluate(coupling::CosseratKinematics{}).converged;
        made[q]->revert();
      }
      if (!in_equilibrium) {
        // P or T leaves this REV without an equilibrium even in its source state (a freed
        // boundary grain with nothing to hold it): the point keeps D, and is counted.
        coupling::RevMaterialParameters held = rev_;
        held.boundary = coupling::RevBoundary::affine;
        made[q] = std::make_unique<coupling::RevMaterialPoint>(s, basis_[q], radius, held);
      }
    } catch (const std::exception& e) {
#pragma omp critical(dem_rev_error)
      if (error.empty())
        error = "REV at quadrature point " + std::to_string(q) + ": " + e.what();
    }
  }
  if (!error.empty())
    throw std::invalid_argument("DemRevModel: " + error);
  points_.clear();
  points_.reserve(n);
  affine_fallback_points_ = 0;
  for (auto& p : made) {
    affine_fallback_points_ += p->boundary() != rev_.boundary;
    points_.push_back(std::move(*p));
  }
  responses_.assign(n, coupling::RevMaterialResponse{});
  point_seconds_.assign(n, 0.0);
  replicas_.clear();
}

void DemRevModel::evaluate(const macro::ConstitutiveInputs& in, macro::ConstitutiveOutputs& out) {
  const std::size_t n = points_.size();
  if (in.size() != n)
    throw std::logic_error("DemRevModel::evaluate: " + std::to_string(in.size()) + " inputs for " +
                           std::to_string(n) + " points");
  const auto t0 = std::chrono::steady_clock::now();
  const auto kinematics = [&](std::size_t q) { return kinematics_of(in, q); };
  // The failure of point q, naming it, its kinematics and their committed ones.
  const auto describe = [&](std::size_t q, const std::string& why) {
    const auto& c = points_[q].committed_kinematics();
    std::ostringstream os;
    os << "REV at quadrature point " << q << " (" << in.position[q][0] << ", " << in.position[q][1]
       << ") m, basis grain " << basis_[q] << ", gamma (11 12 21 22) " << in.strain[q][0][0] << ' '
       << in.strain[q][0][1] << ' ' << in.strain[q][1][0] << ' ' << in.strain[q][1][1] << " from "
       << c.strain(0, 0) << ' ' << c.strain(0, 1) << ' ' << c.strain(1, 0) << ' ' << c.strain(1, 1)
       << ": " << why;
    return os.str();
  };
  // A point asked more than the limit fails the evaluation before any REV of the rank searches:
  // the iterate is one the step will be cut back from. With the balance of ranks the rank still
  // takes its part in the exchange (the others' points), as every rank must.
  std::string refused;
  if (max_strain_increment_ > 0) {
    for (std::size_t q = 0; q < n && refused.empty(); ++q) {
      const double increment = points_[q].strain_increment(kinematics(q));
      if (increment > max_strain_increment_)
        refused = describe(q, "strain increment " + std::to_string(increment) +
                                  " from the committed state exceeds Max strain increment " +
                                  std::to_string(max_strain_increment_));
    }
  }
  if (!refused.empty() && !balanced()) {
    statistics_ = RevStatistics{};
    throw macro::ConstitutiveFailure(refused);
  }
  // Each point's search memory, restored if the evaluation fails on this rank: a failed
  // evaluation then leaves no trace, whichever points it reached (the threads' and the ranks'
  // order of work differ from run to run).
  std::vector<coupling::RevMaterialPoint::SearchMemory> memory(n);
  for (std::size_t q = 0; q < n; ++q)
    memory[q] = points_[q].search_memory();
  // After a failure the rest of this rank's points are not searched: the step is cut back.
  std::atomic<bool> failed{false};
  std::vector<std::string> why(n);
  std::vector<char> evaluated(n, 0); // searched here or elsewhere (not skipped after a failure)
  const auto take = [&](std::size_t q) {
    evaluated[q] = 1;
    if (!why[q].empty())
      failed.store(true, std::memory_order_relaxed);
  };
  // Point q here, unless this rank has failed already.
  const auto search = [&](std::size_t q) {
    if (failed.load(std::memory_order_relaxed)) {
      responses_[q] = coupling::RevMaterialResponse{};
      return;
    }
    evaluate_point(q, kinematics(q), why[q]);
    take(q);
  };
  RankBalanceStatistics shared;
  if (balanced()) {
    // The most expensive points of the last evaluation first; another rank takes every second.
    std::vector<std::size_t> order(n);
    for (std::size_t q = 0; q < n; ++q)
      order[q] = q;
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
      return point_seconds_[a] > point_seconds_[b];
    });
    RankBalance::Callbacks c;
    c.evaluate = search;
    c.pack = [&](std::size_t q, std::string& out) {
      std::ostringstream os;
      micro::binary::put(os, std::int32_t(basis_[q]));
      micro::binary::put(os, std::uint8_t(points_[q].boundary() != rev_.boundary));
      micro::binary::put(os, kinematics(q));
      points_[q].save_evaluation_input(os);
      out += os.str();
    };
    c.evaluate_packed = [&](const std::string& in, std::string& out) { evaluate_packed(in, out); };
    c.unpack = [&](std::size_t q, const std::string& result) {
      std::istringstream is(result);
      micro::binary::get(is, point_seconds_[q], "REV seconds");
      std::vector<char> error;
      micro::binary::get(is, error, "REV failure");
      if (is.peek() != std::char_traits<char>::eof()) { // else it failed before evaluating
        points_[q].load_evaluation_output(is);
        responses_[q] = points_[q].response();
      } else {
        responses_[q] = coupling::RevMaterialResponse{};
      }
      why[q].assign(error.begin(), error.end());
      if (why[q].empty())
        why[q] = unusable(responses_[q]);
      take(q);
    };
    if (!refused.empty())
      order.clear();
    shared = balance_->run(order, c);
    if (!refused.empty()) {
      statistics_ = RevStatistics{};
      statistics_.imported = shared.imported;
      throw macro::ConstitutiveFailure(refused);
    }
  } else {
#pragma omp parallel for schedule(dynamic, 4) num_threads(threads_)
    for (std::size_t q = 0; q < n; ++q)
      search(q);
  }
  // The first failing point by number names the failure; the others are stored.
  std::string failure;
  std::size_t searched = 0;
  double slowest = 0;
  for (std::size_t q = 0; q < n; ++q) {
    if (!evaluated[q])
      continue;
    ++searched;
    slowest = std::max(slowest, point_seconds_[q]);
    if (!why[q].empty()) {
      if (failure.empty())
        failure = describe(q, why[q]);
    } else {
      store(responses_[q], q, out);
    }
  }
  if (!failure.empty())
    for (std::size_t q = 0; q < n; ++q)
      points_[q].set_search_memory(memory[q]);
  statistics_ = RevStatistics{};
  statistics_.evaluations = searched;
  statistics_.exported = shared.exported;
  statistics_.imported = shared.imported;
  for (const auto& r : responses_) {
    statistics_.newton_iterations += r.newton_iterations;
    statistics_.fallbacks += r.fallback;
    statistics_.quasi_static += r.quasi_static;
    statistics_.flowing += r.flowing;
    statistics_.dem_steps += r.steps;
  }
  statistics_.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  statistics_.max_point_seconds = slowest;
  totals_.add(statistics_);
  if (!failure.empty())
    throw macro::ConstitutiveFailure(failure);
}

namespace {
/// The ellipticity indicator of a response's tangent dT/dγ plus `added`.
double ellipticity_of(const coupling::RevMaterialResponse& r,
                      const Eigen::Matrix4d& added = Eigen::Matrix4d::Zero()) {
  return ellipticity_indicator(r.tangent.topLeftCorner<4, 4>() + added);
}
} // namespace

std::string DemRevModel::description() const {
  return "REV_" + std::to_string(rev_size_) + " " + coupling::to_string(rev_.boundary);
}

std::vector<macro::PointField> DemRevModel::diagnostics() const {
  std::vector<macro::PointField> f = {{"rev_fallback", {}},    {"rev_quasi_static", {}},
                                      {"rev_flowing", {}},     {"rev_newton_iterations", {}},
                                      {"rev_residual", {}},    {"rev_min_pivot_ratio", {}},
                                      {"rev_ellipticity", {}}, {"rev_not_elliptic", {}}};
  for (auto& x : f)
    x.values.reserve(responses_.size());
  for (const auto& r : responses_) {
    f[0].values.push_back(r.fallback);
    f[1].values.push_back(r.quasi_static);
    f[2].values.push_back(r.flowing);
    f[3].values.push_back(r.newton_iterations);
    f[4].values.push_back(r.newton_residual);
    f[5].values.push_back(r.min_pivot_ratio);
    const double e = ellipticity_of(r);
    f[6].values.push_back(e);
    f[7].values.push_back(e <= 0);
  }
  return f;
}

DemRevModel::NotElliptic DemRevModel::not_elliptic_points(const Eigen::Matrix4d& added) const {
  NotElliptic n;
  const bool none = added.isZero(0.0);
  for (const auto& r : responses_) {
    const bool lost = ellipticity_of(r) <= 0;
    n.rev += lost;
    n.with_added += none ? lost : ellipticity_of(r, added) <= 0;
  }
  return n;
}

void DemRevModel::commit() {
#pragma omp parallel for schedule(static) num_threads(threads_)
  for (std::size_t q = 0; q < points_.size(); ++q)
    points_[q].commit();
}

void DemRevModel::revert() {
#pragma omp parallel for schedule(static) num_threads(threads_)
  for (std::size_t q = 0; q < points_.size(); ++q)
    points_[q].revert();
}

COSMIC_REGISTER_CONSTITUTIVE_MODEL(DemRevModel, "dem rev",
                                   "an REV of the DEM specimen at every quadrature point (FE2); "
                                   "needs the source specimen from the FE2 app")

} // namespace cosmic::fe2
