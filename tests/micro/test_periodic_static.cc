// Static equilibrium of a periodic cell (static_contacts.h, docs/method.md section 2.7): the
// resultants' Jacobian through the images and F is their derivative; at an equilibrium of the
// grains the cell's Love–Weber stress equals the generalized force on F, -r_F F^T / |det h|
// (the internal formula against the boundary one), every contact acts and reacts, the held mean
// rotation's torque is the stress's skew part; the condensed tangent is the derivative of the
// equilibria.
#include "periodic_fixture.h"

#include <cmath>
#include <cosmic/micro/dof_constraints.h>
#include <cosmic/micro/packing.h>
#include <cosmic/micro/periodic_cell.h>
#include <cosmic/micro/static_contacts.h>
#include <cosmic/micro/static_equilibrium.h>
#include <gtest/gtest.h>
#include <random>

using namespace cosmic::micro;

namespace {

/// An 8 x 8 cell compressed by 0.4 % and settled, sheared affinely by `shear` (a deviator).
PeriodicCell loaded_cell(double shear) {
  PeriodicCell cell = periodic_fixture::compressed_cell(0.004, 3000, 7);
  Eigen::Matrix2d A = Eigen::Matrix2d::Identity();
  A(0, 1) = shear;
  cell.deform_affinely(A);
  cell.stop();
  return cell;
}

/// dr/dq assembled densely from the contacts (the solver's K is its negative).
Eigen::MatrixXd jacobian(const StaticContacts& sc, const StaticContactState& st) {
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(sc.dofs(), sc.dofs());
  for (const StaticContact& c : st.contacts)
    sc.scatter(c, [&](int r, int k, double v) { J(r, k) += v; });
  return J;
}

/// The cell's constraints: F held (equations 0-3), grain 0's centre (4, 5), the grains' mean
/// rotation weighted by their inertia (6).
DofConstraints cell_constraints(const PeriodicCell& cell) {
  const int n = cell.size();
  DofConstraints dc(3 * n + 4);
  for (int k = 0; k < 4; ++k)
    dc.fix(3 * n + k);
  dc.fix(0);
  dc.fix(1);
  std::vector<std::pair<int, double>> mean;
  double total = 0;
  for (int g = 0; g < n; ++g)
    total += cell.inertia(g);
  for (int g = 0; g < n; ++g)
    mean.push_back({3 * g + 2, cell.inertia(g) / total});
  dc.add(mean);
  dc.close();
  return dc;
}

Eigen::VectorXd values(const Eigen::VectorXd& q, const PeriodicCell& cell) {
  const int n = cell.size();
  Eigen::VectorXd b(7);
  b.head<4>() = q.tail<4>();
  b(4) = q(0);
  b(5) = q(1);
  double s = 0, total = 0;
  for (int g = 0; g < n; ++g) {
    s += cell.inertia(g) * q(3 * g + 2);
    total += cell.inertia(g);
  }
  b(6) = s / total;
  return b;
}

Eigen::Matrix2d boundary_stress(const StaticContacts& sc, const StaticContactState& st,
                                const PeriodicCell& cell, const Eigen::Matrix2d& F) {
  const int f0 = 3 * sc.grains();
  Eigen::Matrix2d rF;
  rF << st.resultant(f0), st.resultant(f0 + 1), st.resultant(f0 + 2), st.resultant(f0 + 3);
  return -rF * F.transpose() / std::abs((F * cell.reference_periods()).determinant());
}

} // namespace

TEST(PeriodicStatic, JacobianIsTheDerivativeOfTheResultants) {
  const PeriodicCell cell = loaded_cell(0.003);
  const StaticContacts sc(cell);
  ASSERT_TRUE(sc.periodic());
  ASSERT_EQ(sc.dofs(), 3 * cell.size() + 4);
  Eigen::VectorXd q = sc.configuration(cell);
  // Off equilibrium: every grain moved a little.
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  const double d = cell.mean_diameter();
  for (int g = 0; g < cell.size(); ++g) {
    q(3 * g) += 2e-4 * d * u(rng);
    q(3 * g + 1) += 2e-4 * d * u(rng);
    q(3 * g + 2) += 2e-4 * u(rng);
  }
  StaticContactState st;
  sc.evaluate(q, true, st);
  int images = 0;
  for (const StaticContact& c : st.contacts)
    images += c.image.norm() > 0;
  ASSERT_GT(images, 10); // the cell's boundary is crossed
  const Eigen::MatrixXd J = jacobian(sc, st);
  // Central differences, column by column: translations by 1e-7 d, rotations and F by 1e-7.
  // Compared in the solver's scaling, rotations as lengths l theta and moments as M / l, the
  // entries of F (strains) as lengths l F and the force on F as r_F / l.
  const int n = cell.size();
  const auto scale_of = [&](int k) { return k < 3 * n && k % 3 != 2 ? 1.0 : 1.0 / d; };
  double worst = 0, largest = 0;
  for (int k = 0; k < sc.dofs(); ++k) {
    const double h = k < 3 * n && k % 3 != 2 ? 1e-7 * d : 1e-7;
    Eigen::VectorXd qp = q, qm = q;
    qp(k) += h;
    qm(k) -= h;
    StaticContactState sp, sm;
    sc.evaluate(qp, false, sp);
    sc.evaluate(qm, false, sm);
    const Eigen::VectorXd fd = (sp.resultant - sm.resultant) / (2 * h);
    for (int r = 0; r < sc.dofs(); ++r) {
      const double w = scale_of(r) * scale_of(k);
      worst = std::max(worst, std::abs(fd(r) - J(r, k)) * w);
      largest = std::max(largest, std::abs(J(r, k)) * w);
    }
  }
  EXPECT_LT(worst, 1e-5 * largest) << "largest scaled difference " << worst << " of " << largest;
  // The terms through F are there: a strain of the cell moves the images.
  const double corner = J.bottomRightCorner<4, 4>().cwiseAbs().maxCoeff() / (d * d);
  EXPECT_GT(corner, 1e-3 * largest);
}

TEST(PeriodicStatic, EquilibriumStressIsTheForceOnTheCell) {
  PeriodicCell cell = loaded_cell(0.003);
  const StaticContacts sc(cell);
  const DofConstraints dc = cell_constraints(cell);
  StaticEquilibrium solver(sc, dc, cell.mean_diameter());
  Eigen::VectorXd q = sc.configuration(cell);
  const Eigen::VectorXd b = values(q, cell);
  const StaticSolverReport rep = solver.solve(q, b);
  ASSERT_TRUE(rep.converged) << rep.residual_ratio;
  const StaticContactState& st = solver.state();
  const int n = cell.size();
  // Action = reaction: the grains' resultants sum to zero, and so every free grain's force
  // and the held grain's.
  Vec2 total(0, 0);
  for (int g = 0; g < n; ++g)
    total += st.resultant.segment<2>(3 * g);
  EXPECT_LT(total.norm(), 1e-9 * st.mean_contact_force);
  EXPECT_LT(st.resultant.segment<2>(0).norm(), 1e-8 * st.mean_contact_force);
  // The held rotation's torques are proportional to the inertia: M_g = lambda I_g.
  double total_inertia = 0, torque = 0;
  for (int g = 0; g < n; ++g) {
    total_inertia += cell.inertia(g);
    torque += st.resultant(3 * g + 2);
  }
  for (int g = 0; g < n; ++g)
    EXPECT_NEAR(st.resultant(3 * g + 2), torque * cell.inertia(g) / total_inertia,
                1e-8 * st.mean_contact_force * cell.mean_diameter());
  // The cell placed there: its Love–Weber stress (the internal formula) against the force on
  // F (the boundary's).
  std::vector<Vec2> x(n);
  std::vector<double> theta(n);
  for (int g = 0; g < n; ++g) {
    x[g] = Vec2(q(3 * g), q(3 * g + 1));
    theta[g] = q(3 * g + 2);
  }
  cell.place(x, theta);
  Eigen::Matrix2d F;
  F << q(3 * n), q(3 * n + 1), q(3 * n + 2), q(3 * n + 3);
  const Eigen::Matrix2d T = cell.stress(), Tb = boundary_stress(sc, st, cell, F);
  EXPECT_LT((T - Tb).norm(), 1e-8 * T.norm()) << T << "\n" << Tb;
  EXPECT_EQ(cell.contacts(), static_cast<int>(st.contacts.size()));
  EXPECT_GT(std::abs(T(0, 1) + T(1, 0)), 1e-2 * std::abs(T.trace())); // it carries a shear
  // The skew part answers the torque that holds the mean rotation: (T21 - T12) A is the sum
  // of the contacts' torques, which the hold's balance (R = -r on the rotations).
  EXPECT_GT(std::abs(torque), 1e-4 * std::abs(T.trace()) * cell.area());
  EXPECT_NEAR((T(1, 0) - T(0, 1)) * cell.area(), torque, 1e-6 * std::abs(T.trace()) * cell.area());
}

TEST(PeriodicStatic, CondensedTangentIsTheDerivativeOfTheEquilibria) {
  const PeriodicCell cell = loaded_cell(0.003);
  const StaticContacts sc(cell);
  const DofConstraints dc = cell_constraints(cell);
  StaticSolverParameters sp;
  sp.tolerance = 1e-11;
  StaticEquilibrium solver(sc, dc, cell.mean_diameter(), sp);
  Eigen::VectorXd q0 = sc.configuration(cell);
  const Eigen::VectorXd b0 = values(q0, cell);
  ASSERT_TRUE(solver.solve(q0, b0).converged);
  const int f0 = 3 * cell.size();
  // dR/db for the four entries of F: R = -r, so d r_F = -dR's last rows.
  Eigen::MatrixXd db = Eigen::MatrixXd::Zero(7, 4), dq, dR;
  db.topRows<4>().setIdentity();
  solver.sensitivities(db, dq, dR);
  const Eigen::Matrix4d drF = -dR.bottomRows<4>();
  // Each column against central differences of equilibria at F +- h E_k, each solved from the
  // equilibrium mapped affinely.
  const double h = 1e-6;
  const double scale = drF.cwiseAbs().maxCoeff();
  for (int k = 0; k < 4; ++k) {
    Eigen::Vector4d r[2];
    for (int side = 0; side < 2; ++side) {
      Eigen::VectorXd q = q0, b = b0;
      b(k) += side ? h : -h;
      Eigen::Matrix2d F0, F1;
      F0 << b0(0), b0(1), b0(2), b0(3);
      F1 << b(0), b(1), b(2), b(3);
      const Eigen::Matrix2d A = F1 * F0.inverse();
      for (int g = 1; g < cell.size(); ++g) // grain 0 is held where it is
        q.segment<2>(3 * g) = Vec2(q(0), q(1)) + A * (q.segment<2>(3 * g) - Vec2(q(0), q(1)));
      StaticEquilibrium s(sc, dc, cell.mean_diameter(), sp);
      ASSERT_TRUE(s.solve(q, b).converged) << k << " " << side;
      r[side] = s.state().resultant.segment<4>(f0);
    }
    const Eigen::Vector4d fd = (r[1] - r[0]) / (2 * h);
    EXPECT_LT((fd - drF.col(k)).cwiseAbs().maxCoeff(), 1e-4 * scale)
        << "column " << k << ": " << fd.transpose() << " against " << drF.col(k).transpose();
  }
  // The fluctuations matter: the condensed stiffness is below the affine one (grains fixed).
  const Eigen::MatrixXd J = jacobian(sc, solver.state());
  const Eigen::Matrix4d affine = J.bottomRightCorner<4, 4>();
  // (r_F falls as the cell is stretched: the images move apart.)
  EXPECT_LT(-drF(0, 0), -0.95 * affine(0, 0));
  EXPECT_GT(-drF(0, 0), 0);
}
