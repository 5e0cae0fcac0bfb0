// CellMaterialPoint: a periodic cell of the specimen's grains as a Cosserat material point
// (cell_material_point.h, docs/method.md section 6.7).
#include "cosmic/coupling/cell_material_point.h"

#include "rev_evaluate.h"

#include <algorithm>
#include <cmath>
#include <cosmic/micro/binary_io.h>
#include <cosmic/micro/packing.h>
#include <cosmic/micro/static_equilibrium.h>
#include <sstream>
#include <stdexcept>

namespace cosmic::coupling {

namespace {
constexpr char magic[9] = "COSMCMP1";
constexpr std::uint32_t version = 2; // 2: the static solver's predictor

void need(bool ok, const std::string& what) {
  if (!ok)
    throw std::invalid_argument("CellMaterialParameters: " + what);
}

/// The drive's strain rate for inertial number I: I / (d sqrt(rho / p)).
double rate_of(double inertial, const micro::PeriodicCell& cell, double density, double p) {
  return inertial / (cell.mean_diameter() * std::sqrt(density / p));
}

} // namespace

int cell_rows(int columns) {
  return std::max(4, 2 * static_cast<int>(std::lround(columns / std::sqrt(3.0))));
}

micro::PeriodicCell cell_of_specimen_kind(const micro::BiaxialParameters& bp, int columns,
                                          std::uint64_t seed) {
  if (columns < 3)
    throw std::invalid_argument("a periodic cell needs at least 3 grains across (" +
                                std::to_string(columns) + " given)");
  micro::PeriodicPackingParameters pp;
  pp.columns = columns;
  pp.rows = cell_rows(columns);
  // The specimen's lattice spacing: its box holds its grains, a^2 sqrt(3) / 2 each.
  const double box = bp.width * bp.width * bp.height_to_width;
  pp.spacing = std::sqrt(box / (bp.grains * std::sqrt(3.0) / 2));
  pp.disorder = bp.disorder;
  pp.seed = seed;
  micro::PeriodicCellParameters cp;
  cp.contact = bp.contact;
  cp.density = bp.density;
  cp.time_step = bp.time_step;
  cp.time_step_fraction = bp.time_step_fraction;
  cp.max_overlap_ratio = bp.max_overlap_ratio;
  return micro::PeriodicCell(micro::periodic_voronoi_packing(pp), cp);
}

std::int64_t consolidate_cell(micro::PeriodicCell& cell, const CellConsolidation& c) {
  if (!(c.pressure > 0) || !(c.inertial_number > 0) || !(c.tolerance > 0) ||
      !(c.kinetic_energy > 0) || c.window < 1 || c.max_steps < c.window)
    throw std::invalid_argument("CellConsolidation: pressure, inertial_number, tolerance and "
                                "kinetic_energy must be > 0, window >= 1, max_steps >= window");
  const double p = c.pressure, dt = cell.time_step();
  const double v_max = rate_of(c.inertial_number, cell, cell.parameters().density, p);
  micro::NormalStressServo servo = c.servo;
  std::int64_t steps = 0;
  double miss = 0, ke = 0;
  while (steps < c.max_steps) {
    Eigen::Matrix2d sum = Eigen::Matrix2d::Zero();
    for (long s = 0; s < c.window; ++s, ++steps) {
      const Eigen::Vector2d r = servo.rates(cell.stress(), p, cell.affine_stiffness(), dt, v_max);
      cell.set_velocity_gradient(r.asDiagonal());
      cell.step();
      sum += cell.stress();
    }
    const Eigen::Matrix2d mean = sum / static_cast<double>(c.window);
    miss = std::max({std::abs(mean(0, 0) + p), std::abs(mean(1, 1) + p),
                     0.5 * std::abs(mean(0, 1) + mean(1, 0))}) /
           p;
    ke = cell.kinetic_energy() / (p * cell.area());
    if (miss <= c.tolerance && ke <= c.kinetic_energy) {
      cell.set_velocity_gradient(Eigen::Matrix2d::Zero());
      return steps;
    }
  }
  std::ostringstream m;
  m << "the periodic cell is not consolidated at -p in " << c.max_steps
    << " steps (its stress misses by " << 100 * miss << " % of p, kinetic energy ratio " << ke
    << ")";
  throw std::runtime_error(m.str());
}

void CellMaterialParameters::check() const {
  need(pressure > 0, "pressure must be > 0");
  need(inertial_number > 0, "inertial_number must be > 0");
  need(min_steps >= 1, "min_steps must be >= 1");
  need(max_steps >= min_steps, "max_steps must be >= min_steps");
  need(relaxation_steps >= 0, "relaxation_steps must be >= 0");
  need(averaged_fraction > 0 && averaged_fraction <= 1, "averaged_fraction must lie in (0, 1]");
  need(bending_modulus >= 0, "bending_modulus must be >= 0");
  need(tangent_strain > 0 && tangent_strain < 0.01, "tangent_strain must lie in (0, 0.01)");
  need(static_tolerance > 0, "static_tolerance must be > 0");
  need(static_iterations >= 1, "static_iterations must be >= 1");
}

CellMaterialPoint::CellMaterialPoint(micro::PeriodicCell consolidated,
                                     const CellMaterialParameters& parameters)
    : params_(parameters), committed_(std::move(consolidated)), trial_(committed_) {
  params_.check();
  committed_.set_velocity_gradient(Eigen::Matrix2d::Zero());
  committed_.set_rotation_hold(true);
  trial_ = committed_;
  consolidated_F_ = Eigen::Matrix2d::Identity() + committed_.strain();
  strain_rate_ = rate_of(params_.inertial_number, committed_, committed_.parameters().density,
                         params_.pressure);
  held_rotation_ = committed_.mean_rotation();
  if (params_.solver == CellSolver::static_equilibrium) {
    contacts_ = micro::StaticContacts(committed_);
    // F (equations 0-3), grain 0's centre (4, 5: the cell's translation), the mean rotation
    // weighted by the inertia (6: the hold).
    const int n = committed_.size();
    constraints_ = micro::DofConstraints(contacts_.dofs());
    for (int c = 0; c < 4; ++c)
      constraints_.fix(3 * n + c);
    constraints_.fix(0);
    constraints_.fix(1);
    double total = 0;
    for (int g = 0; g < n; ++g)
      total += committed_.inertia(g);
    std::vector<std::pair<int, double>> mean;
    for (int g = 0; g < n; ++g)
      mean.push_back({3 * g + 2, committed_.inertia(g) / total});
    constraints_.add(mean);
    constraints_.close();
    // The consolidated cell at rest is near an equilibrium: the static answers count from it.
    // (Where Newton finds none, the committed state stays the consolidated one, without a
    // predictor: the first evaluation starts from its affine map.)
    CellMaterialResponse r;
    if (!equilibrate(committed_, Eigen::VectorXd(), r, false, committed_dq_))
      committed_dq_.resize(0, 0);
    trial_ = committed_;
    trial_dq_ = committed_dq_;
  }
}

void CellMaterialPoint::sensitivities(const micro::StaticEquilibrium& solver, Eigen::MatrixXd& dq,
                                      Eigen::MatrixXd& dR) {
  Eigen::MatrixXd db = Eigen::MatrixXd::Zero(7, 4);
  db.topRows<4>().setIdentity(); // the four entries of F
  solver.sensitivities(db, dq, dR);
}

void CellMaterialPoint::condensed_tangent(const micro::StaticEquilibrium& solver,
                                          const Eigen::MatrixXd& dR, const Eigen::VectorXd& q,
                                          const micro::PeriodicCell& cell,
                                          CellMaterialResponse& r) const {
  const int n = cell.size();
  // The condensed tangent (docs/method.md section 6.7): at an equilibrium
  // T = -r_F F^T / |det h|, and r_F's derivative along the equilibria is -dR/dF.
  const auto square = [](const auto& v) {
    Eigen::Matrix2d m;
    m << v(0), v(1), v(2), v(3);
    return m;
  };
  const Eigen::Matrix2d F = square(q.tail<4>());
  const Eigen::Matrix2d rF = square(solver.state().resultant.tail<4>());
  const double area = std::abs((F * cell.reference_periods()).determinant());
  const Eigen::Matrix2d T = -rF * F.transpose() / area;
  const Eigen::Matrix2d FinvT = F.inverse().transpose(); // d ln det F / dF
  Eigen::Matrix4d dTdF;
  for (int c = 0; c < 4; ++c) {
    Eigen::Matrix2d E = Eigen::Matrix2d::Zero();
    E(c / 2, c % 2) = 1;
    const Eigen::Matrix2d drF = -square(dR.block<4, 1>(3 * n, c));
    const Eigen::Matrix2d dT =
        -(drF * F.transpose() + rF * E.transpose()) / area - T * FinvT(c / 2, c % 2);
    dTdF.col(c) << dT(0, 0), dT(0, 1), dT(1, 0), dT(1, 1);
  }
  // dF = dgamma F_c: dT/dgamma_ml = sum_j dT/dF_mj (F_c)_lj.
  for (int m = 0; m < 2; ++m)
    for (int l = 0; l < 2; ++l)
      r.tangent.block<4, 1>(0, 2 * m + l) =
          dTdF.col(2 * m) * consolidated_F_(l, 0) + dTdF.col(2 * m + 1) * consolidated_F_(l, 1);
}

micro::StaticSolverParameters
CellMaterialPoint::solver_parameters(const micro::PeriodicCell& cell) const {
  micro::StaticSolverParameters sp;
  sp.tolerance = params_.static_tolerance;
  sp.max_iterations = params_.static_iterations;
  sp.max_overlap_ratio = cell.parameters().max_overlap_ratio;
  // The hold's mean rotation couples every rotation densely, the contacts sparsely. An
  // evaluation of 80 grains took 3.2 ms with the dense factorization and 5.6 ms with the
  // sparse one (bench_cell, docs/performance.md): dense up to 130 grains.
  sp.dense_limit = 400;
  return sp;
}

Eigen::VectorXd CellMaterialPoint::constraint_values(const Eigen::VectorXd& q) const {
  Eigen::VectorXd b(7);
  b.head<4>() = q.tail<4>(); // F
  b(4) = q(0);               // grain 0's centre where q has it
  b(5) = q(1);
  b(6) = held_rotation_;
  return b;
}

bool CellMaterialPoint::linearized_tangent(const micro::PeriodicCell& cell,
                                           CellMaterialResponse& r) const {
  Eigen::VectorXd q = contacts_.configuration(cell);
  const Eigen::VectorXd b = constraint_values(q);
  micro::StaticEquilibrium solver(contacts_, constraints_, cell.mean_diameter(),
                                  solver_parameters(cell));
  const micro::StaticSolverReport rep = solver.linearize(q, b);
  if (!(rep.min_pivot_ratio != 0 || rep.stable))
    return false;
  Eigen::MatrixXd dq, dR;
  sensitivities(solver, dq, dR);
  condensed_tangent(solver, dR, q, cell, r);
  return r.tangent.topLeftCorner<4, 4>().allFinite();
}

bool CellMaterialPoint::equilibrate(micro::PeriodicCell& cell, const Eigen::VectorXd& start,
                                    CellMaterialResponse& r, bool tangent,
                                    Eigen::MatrixXd& dq) const {
  const int n = cell.size();
  Eigen::VectorXd q = start.size() > 0 ? start : contacts_.configuration(cell);
  const Eigen::VectorXd b = constraint_values(q);
  micro::StaticEquilibrium solver(contacts_, constraints_, cell.mean_diameter(),
                                  solver_parameters(cell));
  const micro::StaticSolverReport rep = solver.solve(q, b);
  r.newton_iterations += rep.iterations;
  if (!rep.converged || !(rep.stable || solver.spectral_stability() > -detail::stability_round_off))
    return false;
  std::vector<Vec2> x(n);
  std::vector<double> theta(n);
  for (int g = 0; g < n; ++g) {
    x[g] = Vec2(q(3 * g), q(3 * g + 1));
    theta[g] = q(3 * g + 2);
  }
  micro::PeriodicCell placed = cell;
  try {
    placed.place(x, theta);
  } catch (const std::exception&) {
    return false; // (a blow-up or a cell too thin: the dynamics decide)
  }
  // The equilibria's derivative, dq/dF (the next solve's predictor) and dR/dF (the tangent's).
  Eigen::MatrixXd dR;
  sensitivities(solver, dq, dR);
  // place() wraps a centre x into the cell as x - F h0 w (w integer, as it computes it): the
  // derivative of the wrapped centre is dx/dF_ab - e_a (h0 w)_b.
  const Eigen::Matrix2d h = placed.periods(), h_inv = h.inverse();
  for (int g = 0; g < n; ++g) {
    const Vec2 f = h_inv * x[g];
    const Vec2 w(std::floor(f.x()), std::floor(f.y()));
    if (w.x() == 0 && w.y() == 0)
      continue;
    const Vec2 shift = placed.reference_periods() * w;
    for (int a = 0; a < 2; ++a)
      for (int b = 0; b < 2; ++b)
        dq(3 * g + a, 2 * a + b) -= shift(b);
  }
  cell = std::move(placed);
  if (tangent)
    condensed_tangent(solver, dR, q, cell, r);
  return true;
}

Eigen::Matrix2d CellMaterialPoint::solve_static(micro::PeriodicCell& cell,
                                                const CosseratKinematics& k, long n, bool tangent,
                                                CellMaterialResponse& r,
                                                Eigen::MatrixXd& dq) const {
  // The cell at the trial F; Newton from the committed equilibrium moved along its derivative,
  // q_c + dq/dF (F - F_c), and failing that from the committed state mapped affinely.
  const Eigen::Matrix2d F0 = Eigen::Matrix2d::Identity() + committed_.strain(), F = cell_F(k);
  bool mapped = true;
  try {
    cell.deform_affinely(F * F0.inverse());
  } catch (const std::exception&) {
    mapped = false; // its affine map overlaps too far, or is too thin: the dynamics decide
  }
  if (mapped && committed_dq_.size() > 0) {
    const Eigen::Vector4d dF(F(0, 0) - F0(0, 0), F(0, 1) - F0(0, 1), F(1, 0) - F0(1, 0),
                             F(1, 1) - F0(1, 1));
    Eigen::VectorXd q = contacts_.configuration(committed_) + committed_dq_ * dF;
    q.tail<4>() << F(0, 0), F(0, 1), F(1, 0), F(1, 1);
    if (equilibrate(cell, q, r, tangent, dq)) {
      r.fallback = 0;
      return cell.stress();
    }
  }
  if (mapped && equilibrate(cell, Eigen::VectorXd(), r, tangent, dq)) {
    r.fallback = 0;
    return cell.stress();
  }
  // The cell rearranges: the dynamic drive follows it, Newton settles its end.
  refuse_long_drive(n);
  cell = committed_;
  const Eigen::Matrix2d dynamic = drive(cell, F, n);
  r.steps += n + params_.relaxation_steps;
  if (equilibrate(cell, Eigen::VectorXd(), r, tangent, dq)) {
    r.fallback = 1;
    return cell.stress();
  }
  // Neither: the drive's answer, and the condensed tangent of its end without equilibrium
  // (one factorization instead of the drive's finite differences).
  r.fallback = !tangent || linearized_tangent(cell, r) ? 2 : 3;
  dq.resize(0, 0);
  return dynamic;
}

void CellMaterialPoint::refuse_long_drive(long n) const {
  if (n > params_.max_steps) {
    std::ostringstream m;
    m << "the cell's drive to the trial strain needs " << n << " DEM steps (at most "
      << params_.max_steps << ")";
    throw std::runtime_error(m.str());
  }
}

Eigen::Matrix2d CellMaterialPoint::cell_F(const CosseratKinematics& k) const {
  return (Eigen::Matrix2d::Identity() + k.strain) * consolidated_F_;
}

long CellMaterialPoint::drive_steps(const CosseratKinematics& k) const {
  const Eigen::Matrix2d F0 = Eigen::Matrix2d::Identity() + committed_.strain();
  const Eigen::Matrix2d change = cell_F(k) * F0.inverse() - Eigen::Matrix2d::Identity();
  const double steps =
      std::ceil(change.cwiseAbs().maxCoeff() / (strain_rate_ * committed_.time_step()));
  // Past max_steps (or not a number) the drive is refused: any value above it will do.
  if (!(steps <= static_cast<double>(params_.max_steps)))
    return params_.max_steps + 1;
  return std::max(params_.min_steps, static_cast<long>(steps));
}

Eigen::Matrix2d CellMaterialPoint::drive(micro::PeriodicCell& cell, const Eigen::Matrix2d& target,
                                         long n) const {
  const double dt = cell.time_step();
  const long relax = params_.relaxation_steps;
  const long averaged = std::max(
      1L, std::lround(params_.averaged_fraction * static_cast<double>(relax > 0 ? relax : n)));
  Eigen::Matrix2d sum = Eigen::Matrix2d::Zero();
  for (long s = 0; s < n; ++s) {
    // The rest of the way in the steps left: F += dt L F lands on the target at the last.
    const Eigen::Matrix2d F = Eigen::Matrix2d::Identity() + cell.strain();
    cell.set_velocity_gradient((target - F) * F.inverse() / (static_cast<double>(n - s) * dt));
    cell.step();
    if (relax == 0 && s >= n - averaged)
      sum += cell.stress();
  }
  cell.set_velocity_gradient(Eigen::Matrix2d::Zero());
  for (long s = 0; s < relax; ++s) {
    cell.step();
    if (s >= relax - averaged)
      sum += cell.stress();
  }
  return sum / static_cast<double>(averaged);
}

CellMaterialResponse CellMaterialPoint::apply(const CosseratKinematics& k, bool tangent) {
  try {
    return trial(k, tangent);
  } catch (...) {
    revert(); // the trial state is the committed one after a failure
    throw;
  }
}

CellMaterialResponse CellMaterialPoint::trial(const CosseratKinematics& k, bool tangent) {
  if (!k.strain.allFinite() || !k.curvature.allFinite() ||
      !((Eigen::Matrix2d::Identity() + k.strain).determinant() > 0))
    throw std::runtime_error("the cell cannot take a strain that is not finite or inverts it");
  const long n = drive_steps(k);
  if (params_.solver == CellSolver::dynamic)
    refuse_long_drive(n);
  micro::PeriodicCell cell = committed_;
  CellMaterialResponse r;
  Eigen::MatrixXd dq;
  if (params_.solver == CellSolver::static_equilibrium) {
    r.stress = solve_static(cell, k, n, tangent, r, dq);
  } else {
    r.stress = drive(cell, cell_F(k), n);
    r.steps = n + params_.relaxation_steps;
  }
  r.couple_stress = params_.bending_modulus * k.curvature;
  r.tangent.bottomRightCorner<2, 2>() = params_.bending_modulus * Eigen::Matrix2d::Identity();
  if (!tangent) {
    r.tangent.topLeftCorner<4, 4>().setConstant(std::numeric_limits<double>::quiet_NaN());
  } else if (params_.solver == CellSolver::static_equilibrium && r.fallback < 3) {
    // The condensed tangent, set by equilibrate() or linearized_tangent().
  } else if (params_.tangent == CellTangent::affine) {
    // The cell's tangent is to an increment dH of the current state, dF = dH F; here
    // dF = dgamma F_c, so dH = dgamma (I + gamma)^-1: dT/dgamma_kl = sum_m C(ij, km) M_lm.
    const Eigen::Matrix4d C = cell.affine_tangent();
    const Eigen::Matrix2d M = (Eigen::Matrix2d::Identity() + k.strain).inverse();
    for (int row = 0; row < 4; ++row)
      for (int kk = 0; kk < 2; ++kk)
        for (int l = 0; l < 2; ++l) {
          double v = 0;
          for (int m = 0; m < 2; ++m)
            v += C(row, 2 * kk + m) * M(l, m);
          r.tangent(row, 2 * kk + l) = v;
        }
  } else {
    // Forward differences of this very answer: the same drive, its steps and relaxation, to
    // gamma + h E_c from the committed state.
    const double h = params_.tangent_strain;
    for (int c = 0; c < 4; ++c) {
      CosseratKinematics kc = k;
      kc.strain(c / 2, c % 2) += h;
      micro::PeriodicCell probe = committed_;
      const Eigen::Matrix2d d = (drive(probe, cell_F(kc), n) - r.stress) / h;
      r.tangent.block<4, 1>(0, c) << d(0, 0), d(0, 1), d(1, 0), d(1, 1);
      r.steps += n + params_.relaxation_steps;
    }
  }
  r.contacts = cell.contacts();
  r.area_change = (Eigen::Matrix2d::Identity() + k.strain).determinant() - 1;
  trial_ = std::move(cell);
  trial_dq_ = std::move(dq);
  trial_kinematics_ = k;
  return r;
}

void CellMaterialPoint::commit() {
  committed_ = trial_;
  committed_dq_ = trial_dq_;
  committed_kinematics_ = trial_kinematics_;
}

void CellMaterialPoint::revert() {
  trial_ = committed_;
  trial_dq_ = committed_dq_;
  trial_kinematics_ = committed_kinematics_;
}

void CellMaterialPoint::save(std::ostream& os) const {
  micro::binary::put_header(os, magic, version);
  micro::binary::put(os, committed_kinematics_.strain);
  micro::binary::put(os, committed_kinematics_.curvature);
  committed_.save(os);
  // The static solver's predictor, so that a restarted point answers as the original.
  std::vector<double> dq(committed_dq_.data(), committed_dq_.data() + committed_dq_.size());
  micro::binary::put(os, dq);
}

void CellMaterialPoint::load(std::istream& is) {
  micro::binary::check_header(is, magic, version, "cell material point state");
  CosseratKinematics k;
  micro::binary::get(is, k.strain, "cell point strain");
  micro::binary::get(is, k.curvature, "cell point curvature");
  micro::PeriodicCell c = committed_;
  c.load(is);
  std::vector<double> dq;
  micro::binary::get(is, dq, "cell point predictor");
  const std::size_t columns = 4, rows = dq.size() / columns;
  if (dq.size() % columns != 0 || (rows != 0 && rows != static_cast<std::size_t>(contacts_.dofs())))
    throw std::runtime_error("cell material point state: a predictor of " +
                             std::to_string(dq.size()) + " entries for " +
                             std::to_string(contacts_.dofs()) + " dofs");
  committed_ = std::move(c);
  committed_dq_ = Eigen::Map<const Eigen::MatrixXd>(dq.data(), static_cast<Eigen::Index>(rows),
                                                    static_cast<Eigen::Index>(rows ? 4 : 0));
  committed_kinematics_ = k;
  revert();
}

} // namespace cosmic::coupling
