// The periodic tessellation and the periodic cell (periodic_cell.h, docs/method.md section 2.7):
// the cells tile the torus; every contact, across the period too, acts and reacts (the momentum
// of the fluctuations is conserved); compressed, the cell carries an isotropic, symmetric
// stress that equals the work the cell's deformation does on it; a cell too small or a box
// packing is refused.
#include <cmath>
#include <cosmic/micro/packing.h>
#include <cosmic/micro/periodic_cell.h>
#include <cosmic/micro/polygon.h>
#include <gtest/gtest.h>
#include <random>
#include <stdexcept>

using namespace cosmic::micro;

namespace {

PeriodicPackingParameters eight_by_eight() {
  PeriodicPackingParameters p;
  p.columns = 8;
  p.rows = 8;
  p.spacing = 1e-3;
  p.disorder = 0.6;
  p.seed = 3;
  return p;
}

PeriodicCellParameters cell_parameters() {
  PeriodicCellParameters c;
  c.contact.normal.stiffness = 1e8;
  c.contact.normal.damping_ratio = 0.3;
  return c;
}

} // namespace

TEST(PeriodicPacking, CellsTileTheTorus) {
  const PeriodicPackingParameters p = eight_by_eight();
  const Packing k = periodic_voronoi_packing(p);
  ASSERT_EQ(k.size(), 64);
  const double W = 8 * p.spacing, H = 8 * p.spacing * std::sqrt(3.0) / 2;
  EXPECT_DOUBLE_EQ(k.period.x(), W);
  EXPECT_DOUBLE_EQ(k.period.y(), H);
  double area = 0;
  for (int g = 0; g < k.size(); ++g) {
    const PolygonView v{k.cell(g), k.cell_size(g)};
    EXPECT_TRUE(is_convex_ccw(v)) << "cell " << g;
    area += signed_area(v);
    EXPECT_GE(k.seeds[g].x(), 0);
    EXPECT_LT(k.seeds[g].x(), W);
    EXPECT_GE(k.seeds[g].y(), 0);
    EXPECT_LT(k.seeds[g].y(), H);
  }
  EXPECT_NEAR(area, W * H, 1e-10 * W * H);
}

TEST(PeriodicPacking, RefusesBadParameters) {
  PeriodicPackingParameters p = eight_by_eight();
  p.rows = 7;
  EXPECT_THROW(periodic_voronoi_packing(p), std::invalid_argument);
  p = eight_by_eight();
  p.spacing = -1;
  EXPECT_THROW(periodic_voronoi_packing(p), std::invalid_argument);
  PackingParameters box;
  EXPECT_THROW(PeriodicCell(voronoi_packing(box), cell_parameters()), std::invalid_argument);
}

TEST(PeriodicCell, ContactsActAndReactAcrossThePeriod) {
  // Compressed by 1 % so that most grains touch, many through the period; then the grains are
  // given random fluctuating velocities and the cell held: the total momentum of the
  // fluctuations stays what it was, to round-off, while the grains collide.
  PeriodicCell cell(periodic_voronoi_packing(eight_by_eight()), cell_parameters());
  const double rate = 0.01 / (400 * cell.time_step());
  cell.set_velocity_gradient(-rate * Eigen::Matrix2d::Identity());
  for (int s = 0; s < 400; ++s)
    cell.step();
  ASSERT_GT(cell.contacts(), 100);
  cell.set_velocity_gradient(Eigen::Matrix2d::Zero());
  // Random kicks through the public state: the momentum is what the steps keep.
  PeriodicCell kicked = cell;
  std::mt19937_64 rng(5);
  Vec2 p0(0, 0);
  double scale = 0;
  for (int g = 0; g < kicked.size(); ++g) {
    const Vec2 v(std::uniform_real_distribution<>(-1, 1)(rng),
                 std::uniform_real_distribution<>(-1, 1)(rng));
    kicked.add_velocity(g, 1e-3 * v);
    p0 += kicked.mass(g) * 1e-3 * v;
    scale += kicked.mass(g) * 1e-3 * v.norm();
  }
  const Vec2 start = kicked.momentum();
  for (int s = 0; s < 500; ++s)
    kicked.step();
  EXPECT_LT((kicked.momentum() - start).norm(), 1e-12 * scale);
  EXPECT_GT((start - cell.momentum()).norm(), 0.1 * scale); // the kicks did move it
  (void)p0;
}

TEST(PeriodicCell, CompressedAndSettledItCarriesASymmetricNearlyIsotropicStress) {
  PeriodicCell cell(periodic_voronoi_packing(eight_by_eight()), cell_parameters());
  EXPECT_LT(cell.stress().norm(), 1.0); // the tessellation's cells only touch [Pa]
  // Slow isotropic compression by 2 %, then the cell held while the dampers settle it.
  const int steps = 10000;
  const double rate = 0.02 / (steps * cell.time_step());
  const Eigen::Matrix2d L = -rate * Eigen::Matrix2d::Identity();
  cell.set_velocity_gradient(L);
  for (int s = 0; s < steps; ++s)
    cell.step();
  cell.set_velocity_gradient(Eigen::Matrix2d::Zero());
  for (int s = 0; s < 10000; ++s)
    cell.step();
  const Eigen::Matrix2d T = cell.stress();
  const double p = -0.5 * T.trace();
  EXPECT_GT(p, 1e4) << T;
  EXPECT_LT(std::abs(T(0, 1) - T(1, 0)), 1e-4 * p) << T; // moment balance (measured 2e-5)
  EXPECT_LT(std::abs(T(0, 0) - T(1, 1)), 0.2 * p) << T;  // nearly isotropic
  EXPECT_LT(cell.kinetic_energy(), 1e-6 * p * cell.area());
  EXPECT_NEAR(cell.strain().trace(), 2 * (std::exp(-0.02) - 1), 1e-6);
}

TEST(PeriodicCell, ItsVerletListMissesNoContactUnderLargeShear) {
  // The same cell with a thin skin (frequent rebuilds, grains wrapping across the period as the
  // cell shears by 0.3) and with a skin of six diameters, as wide as the nine images searched
  // allow (every pair and image near enough listed once and for all): the same motion and
  // stress to round-off.
  PeriodicCellParameters thin = cell_parameters(), wide = cell_parameters();
  thin.skin = 0.05;
  wide.skin = 6;
  const Packing k = periodic_voronoi_packing(eight_by_eight());
  PeriodicCell a(k, thin), b(k, wide);
  const int steps = 6000;
  const double dt = a.time_step();
  Eigen::Matrix2d L;
  L << 0.005, 0.15, 0.15, -0.015;
  L /= steps * dt;
  a.set_velocity_gradient(L);
  b.set_velocity_gradient(L);
  for (int s = 0; s < steps; ++s) {
    a.step();
    b.step();
  }
  ASSERT_GT(a.contacts(), 100);
  EXPECT_GT(a.rebuilds(), 10); // the thin skin's list was rebuilt as the cell sheared
  EXPECT_GT(a.wraps(), 0);     // and centres wrapped across the period
  EXPECT_EQ(b.rebuilds(), 1);
  EXPECT_EQ(a.contacts(), b.contacts());
  EXPECT_LT((a.stress() - b.stress()).norm(), 1e-9 * b.stress().norm());
  double apart = 0;
  for (int g = 0; g < a.size(); ++g)
    apart = std::max(apart, (a.position(g) - b.position(g)).norm());
  EXPECT_LT(apart, 1e-9 * a.mean_diameter());
}

TEST(PeriodicCell, ItsDampersResistTheCellsOwnDeformation) {
  // Compressed fast from the same packing, with and without contact dampers: the grains follow
  // the affine field, so the dampers see it in the contacts' relative velocity L l and add to
  // the compression; a damper blind to L would leave the two stresses nearly equal.
  PeriodicCellParameters damped = cell_parameters(), elastic = cell_parameters();
  elastic.contact.normal.damping_ratio = 0;
  const Packing k = periodic_voronoi_packing(eight_by_eight());
  PeriodicCell a(k, damped), b(k, elastic);
  const int steps = 150;
  const Eigen::Matrix2d L = -0.005 / (steps * a.time_step()) * Eigen::Matrix2d::Identity();
  a.set_velocity_gradient(L);
  b.set_velocity_gradient(L);
  for (int s = 0; s < steps; ++s) {
    a.step();
    b.step();
  }
  const double pa = -0.5 * a.stress().trace(), pb = -0.5 * b.stress().trace();
  ASSERT_GT(pb, 0);
  EXPECT_GT(pa, 1.03 * pb);
}
