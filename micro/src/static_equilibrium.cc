#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/SparseCholesky>
#include <algorithm>
#include <cmath>
#include <cosmic/micro/static_equilibrium.h>
#include <limits>
#include <stdexcept>
#include <string>

namespace cosmic::micro {

namespace {

void check(bool ok, const std::string& what) {
  if (!ok)
    throw std::invalid_argument("StaticEquilibrium: " + what);
}

} // namespace

StaticEquilibrium::StaticEquilibrium(const StaticContacts& contacts,
                                     const DofConstraints& constraints, double length,
                                     const StaticSolverParameters& parameters)
    : contacts_(contacts), constraints_(constraints), length_(length), params_(parameters) {
  check(constraints.closed(), "the constraints are not closed");
  check(constraints.dofs() == contacts.dofs(), "constraints and contacts differ in their dofs");
  check(length > 0.0, "the length scale must be > 0");
  check(params_.tolerance > 0.0, "tolerance must be > 0");
  check(params_.step_tolerance > 0.0, "step_tolerance must be > 0");
  check(params_.max_iterations >= 1, "max_iterations must be >= 1");
  check(params_.max_halvings >= 0, "max_halvings must be >= 0");
  check(params_.regularization >= 0.0, "regularization must be >= 0");
  check(params_.max_overlap_ratio > 0.0, "max_overlap_ratio must be > 0");
  check(params_.dense_limit >= 0, "dense_limit must be >= 0");
  const auto& m = constraints.masters();
  // A periodic cell's F (the last four dofs) is the drive: held, never a master.
  check(m.empty() || m.back() < 3 * contacts.grains(),
        "the constraints leave a periodic cell's deformation gradient free (hold it)");
  scale_.resize(static_cast<Eigen::Index>(m.size()));
  for (std::size_t k = 0; k < m.size(); ++k)
    scale_(static_cast<Eigen::Index>(k)) = m[k] % 3 == 2 ? 1.0 / length : 1.0;
  sparse_ = static_cast<int>(m.size()) > params_.dense_limit;
}

double StaticEquilibrium::measure(const Eigen::VectorXd& rz) const {
  const double worst = rz.size() > 0 ? rz.cwiseProduct(scale_).cwiseAbs().maxCoeff() : 0.0;
  if (worst == 0.0)
    return 0.0;
  return state_.mean_contact_force > 0.0 ? worst / state_.mean_contact_force
                                         : std::numeric_limits<double>::infinity();
}

void StaticEquilibrium::assemble(double regularization) {
  const int n = contacts_.dofs();
  const Eigen::SparseMatrix<double>& Z = constraints_.Z();
  // Scaled (rotations as lengths, see the header) and regularized: mu on the diagonal.
  const auto regularize = [&](auto& M) {
    const Eigen::Index nm = M.rows();
    double mean = 0;
    for (Eigen::Index k = 0; k < nm; ++k)
      mean += M.coeff(k, k);
    mean = nm > 0 ? mean / static_cast<double>(nm) : 0.0;
    zero_modes_ = 0;
    const double mu = regularization * (mean > 0.0 ? mean : 1.0);
    for (Eigen::Index k = 0; k < nm; ++k) {
      zero_modes_ += !(std::abs(M.coeff(k, k)) > 1e-12 * std::abs(mean));
      M.coeffRef(k, k) += mu;
    }
  };
  if (sparse_) {
    std::vector<Eigen::Triplet<double>> t;
    t.reserve(36 * state_.contacts.size());
    for (const StaticContact& c : state_.contacts)
      contacts_.scatter(c, [&](int r, int k, double v) { t.emplace_back(r, k, -v); }); // -dr/dq
    K_.resize(n, n);
    K_.setFromTriplets(t.begin(), t.end());
    Kr_sparse_ = scale_.asDiagonal() * (Z.transpose() * K_ * Z) * scale_.asDiagonal();
    regularize(Kr_sparse_);
  } else {
    K_dense_.setZero(n, n);
    for (const StaticContact& c : state_.contacts) {
      if (!contacts_.periodic() || (c.image.x() == 0 && c.image.y() == 0)) {
        const int base[2] = {3 * c.i, 3 * c.j};
        for (int a = 0; a < 2; ++a)
          for (int b = 0; b < 2; ++b)
            K_dense_.block<3, 3>(base[a], base[b]) -= c.block.block<3, 3>(3 * a, 3 * b);
      } else {
        contacts_.scatter(c, [&](int r, int k, double v) { K_dense_(r, k) -= v; }); // -dr/dq
      }
    }
    const Eigen::MatrixXd KZ = K_dense_ * Z;
    Kr_ = scale_.asDiagonal() * (Z.transpose() * KZ) * scale_.asDiagonal();
    regularize(Kr_);
  }
}

bool StaticEquilibrium::factorize() {
  if (sparse_) {
    Kr_sparse_.makeCompressed();
    sparse_lu_.compute(Kr_sparse_);
    return sparse_lu_.info() == Eigen::Success;
  }
  lu_.compute(Kr_);
  const Eigen::VectorXd d = lu_.matrixLU().diagonal().cwiseAbs();
  return d.size() == 0 || (d.minCoeff() > 1e-15 * d.maxCoeff() && std::isfinite(d.sum()));
}

double StaticEquilibrium::start(Eigen::VectorXd& q, const Eigen::VectorXd& b, Eigen::VectorXd& z,
                                Eigen::VectorXd& rz) {
  z = constraints_.masters_of(q);
  q = constraints_.expand(z, b);
  contacts_.evaluate(q, true, state_);
  rz = constraints_.Z().transpose() * state_.resultant;
  return measure(rz);
}

Eigen::VectorXd StaticEquilibrium::correction(const Eigen::VectorXd& rz) const {
  const Eigen::VectorXd srz = scale_.cwiseProduct(rz);
  return scale_.cwiseProduct(sparse_ ? Eigen::VectorXd(sparse_lu_.solve(srz)) : lu_.solve(srz));
}

double StaticEquilibrium::largest_move(const Eigen::VectorXd& dz) const {
  double step = 0;
  for (Eigen::Index m = 0; m < dz.size(); ++m)
    step = std::max(step, std::abs(dz(m)) / scale_(m)); // l theta for a rotation
  return step;
}

double StaticEquilibrium::try_masters(const Eigen::VectorXd& zt, const Eigen::VectorXd& b,
                                      Eigen::VectorXd& qt, Eigen::VectorXd& rt,
                                      StaticContactState& previous, bool jacobian) {
  qt = constraints_.expand(zt, b);
  contacts_.evaluate(qt, jacobian, previous);
  rt = constraints_.Z().transpose() * previous.resultant;
  std::swap(state_, previous); // measure() reads state_'s mean contact force
  const double mt = measure(rt);
  return state_.max_overlap_ratio <= params_.max_overlap_ratio && std::isfinite(mt)
             ? mt
             : std::numeric_limits<double>::infinity();
}

StaticSolverReport StaticEquilibrium::solve(Eigen::VectorXd& q, const Eigen::VectorXd& b) {
  check(q.size() == contacts_.dofs(), "the configuration has the wrong size");
  check(b.size() == constraints_.equations(), "the right-hand side has the wrong size");
  StaticSolverReport rep;
  Eigen::VectorXd z, rz, qt, rt;
  double meas = start(q, b, z, rz);
  StaticContactState previous;
  // Takes the trial of try_masters() as the new iterate.
  const auto accept = [&](const Eigen::VectorXd& zt, double mt) {
    z = zt;
    q = qt;
    rz = rt;
    meas = mt;
  };
  bool failed = !(state_.max_overlap_ratio <= params_.max_overlap_ratio) || !std::isfinite(meas);
  bool factorized = false; // Kr_ is the stiffness at the current iterate
  while (!failed) {
    if (rep.iterations == params_.max_iterations && meas > params_.tolerance)
      break; // (within the tolerance, the block below ends the iteration)
    assemble(params_.regularization);
    if (!factorize())
      break;
    factorized = true;
    const Eigen::VectorXd dz = correction(rz);
    if (meas <= params_.tolerance) {
      // Small forces are not enough along a soft mode: the next correction must be small too
      // (it costs no factorization, the converged state needs this one anyway). Best effort:
      // the full correction is taken if the forces stay within the tolerance; if they do not
      // (round-off), or the iterations are spent, the state is kept as converged.
      if (largest_move(dz) <= params_.step_tolerance * length_ ||
          rep.iterations == params_.max_iterations) {
        rep.converged = true;
        break;
      }
      const Eigen::VectorXd zt = z + dz;
      const double mt = try_masters(zt, b, qt, rt, previous);
      if (!(mt <= params_.tolerance)) {
        std::swap(state_, previous);
        rep.converged = true;
        break;
      }
      accept(zt, mt);
      factorized = false;
      ++rep.iterations;
      continue;
    }
    factorized = false;
    double alpha = 1.0;
    bool accepted = false;
    for (int h = 0; h <= params_.max_halvings; ++h) {
      const Eigen::VectorXd zt = z + alpha * dz;
      const double mt = try_masters(zt, b, qt, rt, previous);
      if (mt <= (1.0 - 1e-4 * alpha) * meas) {
        accept(zt, mt);
        accepted = true;
        break;
      }
      std::swap(state_, previous);
      alpha *= 0.5;
      ++rep.halvings;
    }
    ++rep.iterations;
    if (!accepted)
      break;
  }
  rep.residual_ratio = meas;
  if (!rep.converged)
    return rep;
  // The stiffness of the converged state (factorized above): stability and, later, the
  // sensitivities.
  if (!factorized) {
    assemble(params_.regularization);
    if (!factorize())
      return rep;
  }
  assess(rep);
  return rep;
}

void StaticEquilibrium::assess(StaticSolverReport& rep) const {
  rep.zero_modes = zero_modes_;
  if (sparse_) {
    Eigen::SparseMatrix<double> S = Kr_sparse_;
    S = 0.5 * (S + Eigen::SparseMatrix<double>(S.transpose()));
    Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(S);
    if (ldlt.info() == Eigen::Success) {
      const Eigen::VectorXd d = ldlt.vectorD();
      rep.min_pivot_ratio = d.size() ? d.minCoeff() / d.cwiseAbs().maxCoeff() : 1.0;
    } else {
      rep.min_pivot_ratio = -1.0;
    }
  } else {
    const Eigen::MatrixXd S = 0.5 * (Kr_ + Kr_.transpose());
    Eigen::LDLT<Eigen::MatrixXd> ldlt(S);
    const Eigen::VectorXd d = ldlt.vectorD();
    rep.min_pivot_ratio = d.size() ? d.minCoeff() / d.cwiseAbs().maxCoeff() : 1.0;
  }
  rep.stable = rep.min_pivot_ratio > 0.0;
}

StaticSolverReport StaticEquilibrium::linearize(Eigen::VectorXd& q, const Eigen::VectorXd& b) {
  check(q.size() == contacts_.dofs(), "the configuration has the wrong size");
  check(b.size() == constraints_.equations(), "the right-hand side has the wrong size");
  StaticSolverReport rep;
  Eigen::VectorXd z, rz;
  rep.residual_ratio = start(q, b, z, rz);
  assemble(params_.regularization);
  if (!factorize())
    return rep;
  assess(rep);
  return rep;
}

bool StaticEquilibrium::within(double measure, double tolerance, double reference_force) const {
  // The measure is relative to the current mean contact force; a loosening assembly is judged
  // against the reference.
  const double mean = state_.mean_contact_force;
  return measure <= tolerance || (mean > 0.0 && measure * mean <= tolerance * reference_force);
}

double StaticEquilibrium::spectral_stability() const {
  const Eigen::MatrixXd K = sparse_ ? Eigen::MatrixXd(Kr_sparse_) : Kr_;
  if (K.size() == 0)
    return 1.0;
  const Eigen::EigenSolver<Eigen::MatrixXd> eig(K, false);
  if (eig.info() != Eigen::Success)
    return -1.0;
  const Eigen::VectorXcd l = eig.eigenvalues();
  const double largest = l.cwiseAbs().maxCoeff();
  return largest > 0.0 ? l.real().minCoeff() / largest : 0.0;
}

bool StaticEquilibrium::leave_saddle(Eigen::VectorXd& q, const Eigen::VectorXd& b, double step) {
  check(q.size() == contacts_.dofs(), "the configuration has the wrong size");
  check(step > 0.0, "the step must be > 0");
  Eigen::VectorXd z, rz;
  start(q, b, z, rz);
  assemble(0.0);
  const Eigen::MatrixXd K = sparse_ ? Eigen::MatrixXd(Kr_sparse_) : Kr_;
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(0.5 * (K + K.transpose()));
  if (eig.info() != Eigen::Success || !(eig.eigenvalues()(0) < 0.0))
    return false;
  // In scaled coordinates (rotations as lengths): the largest entry of the mode moves by step.
  const Eigen::VectorXd mode = eig.eigenvectors().col(0);
  const double largest = mode.cwiseAbs().maxCoeff();
  if (!(largest > 0.0))
    return false;
  // Either sign leaves the saddle; the one along the present forces, so the first steps of a
  // descent go on downhill.
  const double sign = mode.dot(scale_.cwiseProduct(rz)) >= 0.0 ? 1.0 : -1.0;
  z += scale_.cwiseProduct(mode) * (sign * step / largest);
  q = constraints_.expand(z, b);
  return true;
}

int StaticEquilibrium::relax(Eigen::VectorXd& q, const Eigen::VectorXd& b, int max_iterations) {
  Eigen::VectorXd z, rz, qt, rt;
  double meas = start(q, b, z, rz);
  // Pseudo-transient continuation: (K + tau mean(diag) I) dz = r, tau adapted to the progress
  // (switched evolution relaxation); a large tau is a short, heavily damped time step.
  double tau = 1e-2;
  const double max_step = 0.05 * length_;
  StaticContactState previous;
  int it = 0;
  for (; it < max_iterations && std::isfinite(meas) && meas > params_.tolerance; ++it) {
    assemble(tau);
    if (!factorize()) {
      tau *= 10;
      continue;
    }
    Eigen::VectorXd dz = correction(rz);
    const double step = largest_move(dz);
    if (step > max_step)
      dz *= max_step / step;
    const Eigen::VectorXd zt = z + dz;
    const double mt = try_masters(zt, b, qt, rt, previous);
    if (!std::isfinite(mt)) {
      std::swap(state_, previous);
      tau *= 10;
      continue;
    }
    tau = std::clamp(tau * mt / meas, 1e-8, 1e4);
    z = zt;
    q = qt;
    rz = rt;
    meas = mt;
  }
  return it;
}

int StaticEquilibrium::descend(Eigen::VectorXd& q, const Eigen::VectorXd& b, int max_iterations,
                               double tolerance, double reference_force) {
  Eigen::VectorXd z, rz;
  double meas = start(q, b, z, rz);
  // Mass per master: its own scaled stiffness, floored at a fraction of the mean (rattlers);
  // in scaled coordinates y = z / scale.
  assemble(0.0);
  Eigen::VectorXd mass(z.size());
  for (Eigen::Index k = 0; k < z.size(); ++k)
    mass(k) = sparse_ ? Kr_sparse_.coeff(k, k) : Kr_(k, k);
  const double mean_mass = mass.size() ? mass.cwiseAbs().mean() : 1.0;
  const Eigen::VectorXd inv_sqrt_m =
      mass.cwiseMax(1e-2 * (mean_mass > 0 ? mean_mass : 1.0)).cwiseSqrt().cwiseInverse();
  // In w = sqrt(m) y every dof has unit mass and frequency ~1: dt ~ 0.1..1.
  const double dt_max = 1.0, f_inc = 1.1, f_dec = 0.5, alpha0 = 0.1, f_alpha = 0.99;
  const int n_min = 5;
  double dt = 0.1, alpha = alpha0;
  int positive = 0;
  Eigen::VectorXd v = Eigen::VectorXd::Zero(z.size()); // dw/dt
  const auto force = [&](const Eigen::VectorXd& r) {   // dV/dw: scaled force / sqrt(m)
    return scale_.cwiseProduct(r).cwiseProduct(inv_sqrt_m).eval();
  };
  Eigen::VectorXd F = force(rz);
  StaticContactState previous;
  Eigen::VectorXd qt, rt;
  int it = 0;
  for (; it < max_iterations && !within(meas, tolerance, reference_force); ++it) {
    const double P = F.dot(v);
    if (P > 0.0) {
      const double vn = v.norm(), fn = F.norm();
      if (fn > 0.0)
        v = (1.0 - alpha) * v + alpha * vn / fn * F;
      if (++positive > n_min) {
        dt = std::min(dt * f_inc, dt_max);
        alpha *= f_alpha;
      }
    } else {
      v.setZero();
      dt *= f_dec;
      alpha = alpha0;
      positive = 0;
    }
    v += dt * F; // semi-implicit Euler, unit masses
    // z = scale * y, y = w / sqrt(m): at most 0.05 length per dof and step.
    Eigen::VectorXd dz = scale_.cwiseProduct(inv_sqrt_m.cwiseProduct(dt * v));
    const double step = largest_move(dz);
    if (step > 0.05 * length_) {
      dz *= 0.05 * length_ / step;
      v *= 0.05 * length_ / step;
    }
    const Eigen::VectorXd zt = z + dz;
    const double mt = try_masters(zt, b, qt, rt, previous, false);
    if (!std::isfinite(mt)) { // an overlap past the blow-up limit: stop, shorter steps
      std::swap(state_, previous);
      v.setZero();
      dt *= f_dec;
      positive = 0;
      continue;
    }
    z = zt;
    q = qt;
    rz = rt;
    meas = mt;
    F = force(rz);
  }
  return it;
}

void StaticEquilibrium::sensitivities(const Eigen::MatrixXd& db, Eigen::MatrixXd& dq,
                                      Eigen::MatrixXd& dR) const {
  check(db.rows() == constraints_.equations(), "db has the wrong number of rows");
  const Eigen::SparseMatrix<double>& Z = constraints_.Z();
  const Eigen::MatrixXd particular = constraints_.N() * db;
  const Eigen::MatrixXd Kp = sparse_ ? Eigen::MatrixXd(K_ * particular) : K_dense_ * particular;
  const Eigen::MatrixXd rhs = scale_.asDiagonal() * (Z.transpose() * Kp);
  const Eigen::MatrixXd dz = scale_.asDiagonal() * (sparse_ ? Eigen::MatrixXd(sparse_lu_.solve(rhs))
                                                            : Eigen::MatrixXd(lu_.solve(rhs)));
  dq = particular - Z * dz;
  dR = sparse_ ? Eigen::MatrixXd(K_ * dq) : Eigen::MatrixXd(K_dense_ * dq);
}

} // namespace cosmic::micro
