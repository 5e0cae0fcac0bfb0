// The periodic cell as a Cosserat material point (periodic_cell.h, docs/method.md section 2.7):
// its affine tangent is the derivative of its stress under affine maps; the rotation hold keeps
// the grains' mean rotation, and a spin of the cell against it is resisted no more than the
// affine bound says; a saved state steps on as the original does, bit for bit.
#include "periodic_fixture.h"

#include <cmath>
#include <cosmic/micro/packing.h>
#include <cosmic/micro/periodic_cell.h>
#include <gtest/gtest.h>
#include <random>
#include <sstream>

using namespace cosmic::micro;

namespace {

using periodic_fixture::compressed_cell;

/// The unit strain E_kl in the layout of affine_tangent (column 2 k + l).
Eigen::Matrix2d unit(int column) {
  Eigen::Matrix2d e = Eigen::Matrix2d::Zero();
  e(column / 2, column % 2) = 1;
  return e;
}

Eigen::Vector4d flat(const Eigen::Matrix2d& T) {
  return {T(0, 0), T(0, 1), T(1, 0), T(1, 1)};
}

} // namespace

TEST(PeriodicCellTangent, IsTheDerivativeOfTheStressUnderAffineMaps) {
  // At rest (no damper force), the stress of the cell mapped by I + h E_kl, by central
  // differences, against the tangent's column kl. The normal's turn, which the tangent leaves
  // out, is what is left.
  // Settled under 0.2 % of compression, then sheared affinely by 0.3 %: a stress with a
  // deviator, whose terms in the tangent are not symmetric.
  PeriodicCell cell = compressed_cell(0.002, 2000);
  cell.stop();
  cell.deform_affinely(Eigen::Matrix2d::Identity() + 3e-3 * unit(1));
  ASSERT_GT(cell.contacts(), 100);
  const Eigen::Matrix4d C = cell.affine_tangent();
  const double h = 1e-7;
  Eigen::Matrix4d fd;
  for (int c = 0; c < 4; ++c) {
    PeriodicCell plus = cell, minus = cell;
    plus.deform_affinely(Eigen::Matrix2d::Identity() + h * unit(c));
    minus.deform_affinely(Eigen::Matrix2d::Identity() - h * unit(c));
    fd.col(c) = flat(plus.stress() - minus.stress()) / (2 * h);
  }
  const double scale = C.cwiseAbs().maxCoeff();
  EXPECT_GT(scale, 100 * std::abs(cell.stress()(0, 0)));
  EXPECT_LT((fd - C).cwiseAbs().maxCoeff(), 1e-2 * scale) << "C =\n" << C << "\nfd =\n" << fd;
  // The stiffness part, k_n (n_i l_j)(n_k l_l), is symmetric in (ij) <-> (kl); what is not is
  // the stress's own: T_il delta_jk - T_ij delta_kl (branch stretch and area), exactly.
  const Eigen::Matrix2d& T = cell.stress();
  Eigen::Matrix4d G = Eigen::Matrix4d::Zero();
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j)
      for (int k = 0; k < 2; ++k)
        for (int l = 0; l < 2; ++l)
          G(2 * i + j, 2 * k + l) = (j == k ? T(i, l) : 0.0) - (k == l ? T(i, j) : 0.0);
  EXPECT_LT((C - C.transpose() - (G - G.transpose())).cwiseAbs().maxCoeff(), 1e-9 * scale);
  EXPECT_GT((G - G.transpose()).cwiseAbs().maxCoeff(), 0.2 * std::abs(T(0, 1)));
  EXPECT_GT(std::abs(T(0, 1)), 0.1 * std::abs(T(0, 0)));
}

TEST(PeriodicCellHold, KeepsTheGrainsMeanRotationWhileTheyCollide) {
  PeriodicCell cell = compressed_cell(0.01, 0);
  std::mt19937 rng(7);
  std::normal_distribution<double> kick(0.0, 0.05);
  for (int g = 0; g < cell.size(); ++g)
    cell.add_velocity(g, Vec2(kick(rng), kick(rng)));
  cell.set_rotation_hold(true);
  const double theta0 = cell.mean_rotation();
  Eigen::Matrix2d L = Eigen::Matrix2d::Zero();
  L(0, 1) = 0.2 / (3000 * cell.time_step()); // a simple shear of 0.2 rotates every grain
  cell.set_velocity_gradient(L);
  for (int s = 0; s < 3000; ++s)
    cell.step();
  EXPECT_NEAR(cell.mean_rotation(), theta0, 1e-12);
  // Without the hold the same shear turns the grains on average (by about -0.1).
  PeriodicCell free = compressed_cell(0.01, 0);
  free.set_velocity_gradient(L);
  for (int s = 0; s < 3000; ++s)
    free.step();
  EXPECT_LT(free.mean_rotation(), -0.02);
}

TEST(PeriodicCellHold, ResistsASpinOfTheCellNoMoreThanTheAffineBound) {
  // A slow rigid spin of the cell by 5e-3 rad: free, the grains turn with it and the stress
  // stays symmetric; held, they cannot, and the skew stress answers with the sign of the
  // affine response and at most its size.
  const double angle = 5e-3;
  const int steps = 4000;
  Eigen::Matrix2d W;
  W << 0, -1, 1, 0;
  const Eigen::Matrix2d L = angle / steps * W; // per step
  const auto spun = [&](bool hold, Eigen::Matrix4d* C) {
    PeriodicCell cell = compressed_cell(0.002, 30000);
    cell.set_rotation_hold(hold);
    if (C)
      *C = cell.affine_tangent();
    cell.set_velocity_gradient(L / cell.time_step());
    for (int s = 0; s < steps; ++s)
      cell.step();
    cell.set_velocity_gradient(Eigen::Matrix2d::Zero());
    for (int s = 0; s < 20000; ++s)
      cell.step();
    return cell.stress();
  };
  Eigen::Matrix4d C;
  const Eigen::Matrix2d held = spun(true, &C), free = spun(false, nullptr);
  const double p = -0.5 * held.trace();
  const Eigen::Vector4d affine = C * flat(angle * W);
  const double skew_affine = affine(2) - affine(1), skew_held = held(1, 0) - held(0, 1);
  EXPECT_LT(std::abs(free(1, 0) - free(0, 1)), 2e-3 * p);
  EXPECT_GT(skew_held * skew_affine, 0) << "held " << skew_held << ", affine " << skew_affine;
  EXPECT_GT(std::abs(skew_held), 5 * std::abs(free(1, 0) - free(0, 1)));
  EXPECT_LT(std::abs(skew_held), 1.02 * std::abs(skew_affine));
}

TEST(PeriodicCellState, ASavedCellStepsOnAsTheOriginalBitForBit) {
  PeriodicCell cell = compressed_cell(0.01, 0);
  cell.set_rotation_hold(true);
  Eigen::Matrix2d L = Eigen::Matrix2d::Zero();
  L(0, 1) = 0.3 / (4000 * cell.time_step());
  cell.set_velocity_gradient(L);
  for (int s = 0; s < 1500; ++s)
    cell.step();
  std::stringstream state;
  cell.save(state);
  PeriodicCell copy = compressed_cell(0.0, 0); // another state of the same packing
  copy.load(state);
  for (int s = 0; s < 2500; ++s) {
    cell.step();
    copy.step();
  }
  EXPECT_GT(cell.rebuilds(), 1);
  EXPECT_EQ(copy.rebuilds(), cell.rebuilds());
  for (int g = 0; g < cell.size(); ++g) {
    EXPECT_EQ(copy.unwrapped_position(g).x(), cell.unwrapped_position(g).x());
    EXPECT_EQ(copy.unwrapped_position(g).y(), cell.unwrapped_position(g).y());
    EXPECT_EQ(copy.rotation(g), cell.rotation(g));
  }
  EXPECT_EQ(copy.stress(), cell.stress());
  std::stringstream truncated(state.str().substr(0, 40));
  EXPECT_THROW(copy.load(truncated), std::runtime_error);
}
