#include "basis_grains.h"

#include <algorithm>
#include <chrono>
#include <cosmic/fe2/dem_cell_model.h>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace cosmic::fe2 {

namespace {

constexpr const char* section = "Material model/Dem cell/";

/// A default value as an entry's text, without std::to_string's six fixed decimals.
std::string text(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

void check(bool ok, const std::string& entry, const std::string& what) {
  if (!ok)
    throw std::invalid_argument(std::string("input entry '") + section + entry + "': " + what);
}

} // namespace

void DemCellModel::declare_parameters(dealii::ParameterHandler& prm) {
  namespace P = dealii::Patterns;
  const coupling::CellMaterialParameters d;
  prm.declare_entry("Cell width", "8", P::Integer(),
                    "Grains across a periodic cell (and about as many rows), >= 3: 8 holds 80 "
                    "grains (docs/fe2.md, \"A periodic cell reaches the critical state\").");
  prm.declare_entry("Distinct cells", "8", P::Integer(),
                    "Tessellations consolidated for the points, >= 1; each point takes one by a "
                    "hash of the specimen grain nearest to it.");
  prm.declare_entry("Solver", "static", P::Selection("static|dynamic"),
                    "How a cell answers its trial strain: static (Newton to the static "
                    "equilibrium from the committed state mapped affinely, its tangent the "
                    "condensed one; where the cell rearranges, the dynamic drive and Newton from "
                    "its end) | dynamic (the drive as a DEM at the inertial number and the "
                    "relaxation; its tangent as `Tangent` says). docs/fe2.md.");
  prm.declare_entry("Static tolerance", text(d.static_tolerance), P::Double(),
                    "Static solver: the largest force on a grain over the mean contact force at "
                    "which a cell is in equilibrium, > 0.");
  prm.declare_entry("Static iterations", std::to_string(d.static_iterations), P::Integer(),
                    "Static solver: Newton iterations per attempt, >= 1.");
  prm.declare_entry("Inertial number", text(d.inertial_number), P::Double(),
                    "The rate of a cell's drive to its trial strain: the largest strain rate "
                    "times d sqrt(rho / p), > 0 (quasi-static below about 1e-2; docs/fe2.md).");
  prm.declare_entry("Min steps", std::to_string(d.min_steps), P::Integer(),
                    "DEM steps of an evaluation at least, >= 1.");
  prm.declare_entry("Max steps", std::to_string(d.max_steps), P::Integer(),
                    "An evaluation that needs more DEM steps fails (the load step is cut "
                    "back), >= Min steps.");
  prm.declare_entry("Relaxation steps", std::to_string(d.relaxation_steps), P::Integer(),
                    "Steps a cell is held at its trial strain after the drive, >= 0 (an 8-wide "
                    "cell is crossed by the contact law's elastic wave in about 110 steps).");
  prm.declare_entry("Averaged fraction", text(d.averaged_fraction), P::Double(),
                    "The stress answered is the mean over this last fraction of the relaxation's "
                    "steps (of the drive's without relaxation), in (0, 1].");
  prm.declare_entry("Bending modulus", text(d.bending_modulus), P::Double(),
                    "B [N] of m = B kappa: a periodic cell carries no curvature (the default is "
                    "the bending modulus of the specimen's REV_5 at rest, docs/homogenization.md), "
                    ">= 0.");
  prm.declare_entry("Tangent", "finite differences", P::Selection("finite differences|affine"),
                    "dT/dgamma of a cell answered by its dynamics (Solver = dynamic, or a static "
                    "cell whose equilibrium Newton cannot find): finite differences (of its answer "
                    "itself, four more "
                    "drives: Newton converges as on an exact tangent) | affine (the contacts' "
                    "Voigt bound, free, the FE2-DEM peers' choice: ten times too stiff against a "
                    "spin of the cell, so that Newton converges linearly; docs/fe2.md).");
  prm.declare_entry("Tangent per step", "false", P::Bool(),
                    "The cells' tangents of the first evaluation of a load step serve its later "
                    "Newton iterations (a modified Newton: each iteration then costs one drive "
                    "per cell instead of five with finite differences).");
  prm.declare_entry("Tangent strain", text(d.tangent_strain), P::Double(),
                    "The strain step h of the finite differences, in (0, 0.01).");
  prm.declare_entry("Consolidation tolerance", "0.01", P::Double(),
                    "The cells are consolidated until their mean normal stresses over 500 steps "
                    "are within this fraction of p of -p, in (0, 0.1].");
  prm.declare_entry("Max strain increment", "0.1", P::Double(),
                    "A point asked a strain increment from its committed state whose largest "
                    "component (|dgamma_ij|, |dkappa_j| times the mean grain diameter) exceeds "
                    "this fails the evaluation at once, >= 0; 0: no limit.");
  prm.declare_entry("Threads", "1", P::Integer(),
                    "OpenMP threads per MPI rank for the cells of the rank, >= 1.");
}

void DemCellModel::parse_parameters(dealii::ParameterHandler& prm) {
  coupling::CellMaterialParameters c;
  const long width = prm.get_integer("Cell width");
  check(width >= 3 && width <= 1000, "Cell width",
        "must be in [3, 1000], got " + std::to_string(width));
  const long distinct = prm.get_integer("Distinct cells");
  check(distinct >= 1 && distinct <= 100000, "Distinct cells",
        "must be in [1, 100000], got " + std::to_string(distinct));
  c.inertial_number = prm.get_double("Inertial number");
  check(c.inertial_number > 0, "Inertial number", "must be > 0");
  c.min_steps = prm.get_integer("Min steps");
  check(c.min_steps >= 1, "Min steps", "must be >= 1");
  c.max_steps = prm.get_integer("Max steps");
  check(c.max_steps >= c.min_steps, "Max steps", "must be >= Min steps");
  c.relaxation_steps = prm.get_integer("Relaxation steps");
  check(c.relaxation_steps >= 0, "Relaxation steps", "must be >= 0");
  c.averaged_fraction = prm.get_double("Averaged fraction");
  check(c.averaged_fraction > 0 && c.averaged_fraction <= 1, "Averaged fraction",
        "must be in (0, 1]");
  c.tangent = prm.get("Tangent") == "affine" ? coupling::CellTangent::affine
                                             : coupling::CellTangent::finite_differences;
  c.solver = prm.get("Solver") == "dynamic" ? coupling::CellSolver::dynamic
                                            : coupling::CellSolver::static_equilibrium;
  c.static_tolerance = prm.get_double("Static tolerance");
  check(c.static_tolerance > 0, "Static tolerance", "must be > 0");
  c.static_iterations = static_cast<int>(prm.get_integer("Static iterations"));
  check(c.static_iterations >= 1 && c.static_iterations <= 10000, "Static iterations",
        "must be in [1, 10000]");
  c.tangent_strain = prm.get_double("Tangent strain");
  check(c.tangent_strain > 0 && c.tangent_strain < 0.01, "Tangent strain", "must be in (0, 0.01)");
  c.bending_modulus = prm.get_double("Bending modulus");
  check(c.bending_modulus >= 0, "Bending modulus", "must be >= 0");
  consolidation_tolerance_ = prm.get_double("Consolidation tolerance");
  check(consolidation_tolerance_ > 0 && consolidation_tolerance_ <= 0.1, "Consolidation tolerance",
        "must be in (0, 0.1]");
  const double increment = prm.get_double("Max strain increment");
  check(increment >= 0, "Max strain increment", "must be >= 0");
  const long threads = prm.get_integer("Threads");
  check(threads >= 1 && threads <= 1024, "Threads", "must be in [1, 1024]");
  set_parameters(static_cast<int>(width), static_cast<int>(distinct), c, static_cast<int>(threads),
                 increment, prm.get_bool("Tangent per step"));
}

void DemCellModel::set_parameters(int width, int distinct,
                                  const coupling::CellMaterialParameters& cell, int threads,
                                  double max_strain_increment, bool tangent_per_step) {
  if (width < 3 || width > 1000 || distinct < 1 || distinct > 100000 || threads < 1 ||
      !(max_strain_increment >= 0))
    throw std::invalid_argument("DemCellModel::set_parameters: width " + std::to_string(width) +
                                ", distinct " + std::to_string(distinct) + ", threads " +
                                std::to_string(threads) + ", max strain increment " +
                                std::to_string(max_strain_increment) + " out of range");
  cell.check();
  tangent_per_step_ = tangent_per_step;
  width_ = width;
  distinct_ = distinct;
  cell_ = cell;
  threads_ = threads;
  max_strain_increment_ = max_strain_increment;
}

void DemCellModel::set_source(std::shared_ptr<const micro::Sample> specimen,
                              const micro::Vec2& offset,
                              const micro::BiaxialParameters& made_with) {
  source_ = std::move(specimen);
  offset_ = offset;
  specimen_ = made_with;
}

std::string DemCellModel::description() const {
  std::ostringstream s;
  s << distinct_ << " periodic cells " << width_ << " grains wide";
  if (!cells_.empty())
    s << " (" << cells_.front().size() << " grains)";
  return s.str();
}

void DemCellModel::initialize(std::size_t) {
  throw std::logic_error("DemCellModel: initialize needs the positions of the points");
}

void DemCellModel::initialize(const std::vector<macro::Point<2>>& positions) {
  if (!source_)
    throw std::logic_error("DemCellModel: no source specimen (call set_source first)");
  cell_.pressure = specimen_.pressure;
  // The distinct cells, consolidated in parallel.
  std::vector<std::unique_ptr<micro::PeriodicCell>> made(distinct_);
  std::string error;
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads_)
  for (int k = 0; k < distinct_; ++k) {
    try {
      auto cell = std::make_unique<micro::PeriodicCell>(coupling::cell_of_specimen_kind(
          specimen_, width_, specimen_.seed * static_cast<std::uint64_t>(distinct_) + k + 1));
      coupling::CellConsolidation c;
      c.pressure = specimen_.pressure;
      c.inertial_number = specimen_.consolidation_inertial_number;
      c.tolerance = consolidation_tolerance_;
      c.kinetic_energy = specimen_.consolidation_kinetic_energy;
      c.servo.gain = specimen_.servo_gain;
      c.servo.integral_steps = specimen_.servo_integral_steps;
      coupling::consolidate_cell(*cell, c);
      made[k] = std::move(cell);
    } catch (const std::exception& e) {
#pragma omp critical(dem_cell_error)
      if (error.empty())
        error = "cell " + std::to_string(k) + ": " + e.what();
    }
  }
  if (!error.empty())
    throw std::invalid_argument("DemCellModel: " + error);
  cells_.clear();
  for (auto& c : made)
    cells_.push_back(std::move(*c));
  // One material point per distinct cell (its constructor settles the static equilibrium
  // once), copied to the points that take it.
  std::vector<coupling::CellMaterialPoint> prototypes;
  prototypes.reserve(cells_.size());
  for (const micro::PeriodicCell& c : cells_)
    prototypes.emplace_back(c, cell_);
  // Each point's cell: a hash of the nearest grain of the specimen (among all grains, as
  // `dem rev` with `Basis grains = nearest` picks its basis grain).
  const std::size_t n = positions.size();
  std::vector<micro::Vec2> x(n);
  for (std::size_t q = 0; q < n; ++q)
    x[q] = micro::Vec2(positions[q][0], positions[q][1]) + offset_;
  const std::vector<int> nearest = choose_basis_grains(*source_, x, 0.0, false, 0).grain;
  cell_of_.assign(n, 0);
  points_.clear();
  points_.reserve(n);
  for (std::size_t q = 0; q < n; ++q) {
    cell_of_[q] = static_cast<int>(micro::fnv1a64("grain " + std::to_string(nearest[q])) %
                                   static_cast<std::uint64_t>(distinct_));
    points_.push_back(prototypes[cell_of_[q]]);
  }
  responses_.assign(n, coupling::CellMaterialResponse{});
  has_tangent_.assign(n, 0);
  step_tangents_.assign(n, Eigen::Matrix4d::Zero());
}

void DemCellModel::evaluate(const macro::ConstitutiveInputs& in, macro::ConstitutiveOutputs& out) {
  const std::size_t n = points_.size();
  if (in.size() != n)
    throw std::logic_error("DemCellModel::evaluate: " + std::to_string(in.size()) + " inputs for " +
                           std::to_string(n) + " points");
  const auto t0 = std::chrono::steady_clock::now();
  const double d = cells_.empty() ? 0.0 : cells_.front().mean_diameter();
  const auto describe = [&](std::size_t q, const std::string& why) {
    const auto& c = points_[q].committed_kinematics();
    std::ostringstream os;
    os << "cell at quadrature point " << q << " (" << in.position[q][0] << ", " << in.position[q][1]
       << ") m, gamma (11 12 21 22) " << in.strain[q][0][0] << ' ' << in.strain[q][0][1] << ' '
       << in.strain[q][1][0] << ' ' << in.strain[q][1][1] << " from " << c.strain(0, 0) << ' '
       << c.strain(0, 1) << ' ' << c.strain(1, 0) << ' ' << c.strain(1, 1) << ": " << why;
    return os.str();
  };
  statistics_ = RevStatistics{};
  if (max_strain_increment_ > 0)
    for (std::size_t q = 0; q < n; ++q) {
      const coupling::CosseratKinematics k = kinematics_of(in, q);
      const auto& c = points_[q].committed_kinematics();
      const double increment = std::max((k.strain - c.strain).cwiseAbs().maxCoeff(),
                                        d * (k.curvature - c.curvature).cwiseAbs().maxCoeff());
      if (!(increment <= max_strain_increment_)) // a NaN too
        throw macro::ConstitutiveFailure(
            describe(q, "strain increment " + std::to_string(increment) +
                            " from the committed state exceeds Max strain increment " +
                            std::to_string(max_strain_increment_)));
    }
  // Every point is evaluated, failed or not: what a point answers, and whether it keeps its
  // tangent for the step (`Tangent per step`), depends on its own inputs alone, not on the
  // order of the threads or on the other points of its rank.
  std::vector<std::string> why(n);
  std::vector<double> seconds(n, 0.0);
#pragma omp parallel for schedule(dynamic, 4) num_threads(threads_)
  for (std::size_t q = 0; q < n; ++q) {
    const auto s0 = std::chrono::steady_clock::now();
    const bool fresh = !(tangent_per_step_ && has_tangent_[q]);
    try {
      responses_[q] = points_[q].apply(kinematics_of(in, q), fresh);
      if (!fresh)
        responses_[q].tangent.topLeftCorner<4, 4>() = step_tangents_[q];
      else if (tangent_per_step_) {
        step_tangents_[q] = responses_[q].tangent.topLeftCorner<4, 4>();
        has_tangent_[q] = 1;
      }
    } catch (const std::exception& e) {
      why[q] = e.what();
      responses_[q] = coupling::CellMaterialResponse{};
    } catch (...) {
      why[q] = "an unknown exception";
      responses_[q] = coupling::CellMaterialResponse{};
    }
    seconds[q] = std::chrono::duration<double>(std::chrono::steady_clock::now() - s0).count();
  }
  std::string failure;
  for (std::size_t q = 0; q < n; ++q) {
    if (!why[q].empty() && failure.empty())
      failure = describe(q, why[q]);
    if (why[q].empty())
      store_response(responses_[q].stress, responses_[q].couple_stress, responses_[q].tangent, q,
                     out);
    statistics_.evaluations += 1;
    statistics_.dem_steps += responses_[q].steps;
    statistics_.newton_iterations += responses_[q].newton_iterations;
    statistics_.fallbacks += responses_[q].fallback > 0;
    statistics_.max_point_seconds = std::max(statistics_.max_point_seconds, seconds[q]);
  }
  statistics_.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  totals_.add(statistics_);
  if (!failure.empty())
    throw macro::ConstitutiveFailure(failure);
}

void DemCellModel::commit() {
  std::fill(has_tangent_.begin(), has_tangent_.end(), 0);
#pragma omp parallel for schedule(static) num_threads(threads_)
  for (std::size_t q = 0; q < points_.size(); ++q)
    points_[q].commit();
}

void DemCellModel::revert() {
  std::fill(has_tangent_.begin(), has_tangent_.end(), 0);
#pragma omp parallel for schedule(static) num_threads(threads_)
  for (std::size_t q = 0; q < points_.size(); ++q)
    points_[q].revert();
}

std::vector<macro::PointField> DemCellModel::diagnostics() const {
  std::vector<macro::PointField> f = {{"cell_dem_steps", {}},         {"cell_contacts", {}},
                                      {"cell_area_change", {}},       {"cell_ellipticity", {}},
                                      {"cell_newton_iterations", {}}, {"cell_fallback", {}}};
  for (const auto& r : responses_) {
    f[0].values.push_back(static_cast<double>(r.steps));
    f[1].values.push_back(r.contacts);
    f[2].values.push_back(r.area_change);
    f[3].values.push_back(ellipticity_indicator(r.tangent.topLeftCorner<4, 4>()));
    f[4].values.push_back(r.newton_iterations);
    f[5].values.push_back(r.fallback);
  }
  return f;
}

MicroscaleModel::NotElliptic DemCellModel::not_elliptic_points(const Eigen::Matrix4d& added) const {
  NotElliptic n;
  for (const auto& r : responses_) {
    n.rev += ellipticity_indicator(r.tangent.topLeftCorner<4, 4>()) <= 0;
    n.with_added += ellipticity_indicator(r.tangent.topLeftCorner<4, 4>() + added) <= 0;
  }
  return n;
}

COSMIC_REGISTER_CONSTITUTIVE_MODEL(DemCellModel, "dem cell",
                                   "a periodic cell of the DEM specimen's kind of grains at every "
                                   "quadrature point (FE2); needs the source specimen from the "
                                   "FE2 app")

} // namespace cosmic::fe2
