// The FE2 constitutive model 'dem cell' (coupling/fe2/dem_cell_model.h): points that share a
// cell answer as that cell's material point driven directly, bit for bit, on 1 and 2 threads;
// at zero strain they carry the confinement; the cell of a point depends on where it is; a
// drive past Max steps is a ConstitutiveFailure that leaves no trace; bad entries are refused by
// name.
#include "common/relaxed_packing.h"

#include <cmath>
#include <cosmic/fe2/dem_cell_model.h>
#include <gtest/gtest.h>

using namespace cosmic;

namespace {

std::shared_ptr<const micro::Sample> source() {
  static const auto s = std::make_shared<const micro::Sample>(test::relaxed_packing().sample);
  return s;
}

micro::BiaxialParameters specimen() {
  micro::BiaxialParameters bp;
  bp.pressure = 1e5;
  return bp;
}

fe2::DemCellModel model(int threads, long max_steps = 2000000,
                        coupling::CellSolver solver = coupling::CellSolver::static_equilibrium) {
  fe2::DemCellModel m;
  coupling::CellMaterialParameters c;
  c.max_steps = max_steps;
  c.solver = solver;
  m.set_parameters(5, 3, c, threads);
  m.set_source(source(), micro::Vec2(0, 0), specimen());
  return m;
}

std::vector<macro::Point<2>> positions() {
  const micro::Sample& s = *source();
  std::vector<macro::Point<2>> x;
  for (int g = 0; g < s.size(); g += std::max(1, s.size() / 8))
    x.emplace_back(s.position(g).x(), s.position(g).y());
  return x;
}

macro::ConstitutiveInputs inputs(const std::vector<macro::Point<2>>& x, double g22, double g12) {
  macro::ConstitutiveInputs in;
  in.resize(x.size());
  for (std::size_t q = 0; q < x.size(); ++q) {
    in.position[q] = x[q];
    in.strain[q][1][1] = g22;
    in.strain[q][0][1] = g12;
    in.curvature[q][0] = 10.0 * q;
  }
  return in;
}

} // namespace

TEST(DemCellModel, PointsAnswerAsTheirCellDrivenDirectlyOnAnyThreadCount) {
  const auto x = positions();
  const auto in = inputs(x, -1e-3, 5e-4);
  macro::ConstitutiveOutputs one, two;
  one.resize(x.size());
  two.resize(x.size());
  fe2::DemCellModel a = model(1), b = model(2);
  a.initialize(x);
  b.initialize(x);
  a.evaluate(in, one);
  b.evaluate(in, two);
  ASSERT_EQ(a.cells().size(), 3u);
  for (std::size_t q = 0; q < x.size(); ++q) {
    EXPECT_EQ(a.cell_of_point(q), b.cell_of_point(q));
    coupling::CellMaterialPoint direct(a.cells()[a.cell_of_point(q)],
                                       coupling::CellMaterialParameters{});
    const auto r = direct.apply(fe2::kinematics_of(in, q));
    for (int i = 0; i < 2; ++i) {
      EXPECT_EQ(one.couple_stress[q][i], r.couple_stress(i));
      for (int j = 0; j < 2; ++j) {
        EXPECT_EQ(one.stress[q][i][j], r.stress(i, j)) << "point " << q;
        EXPECT_EQ(two.stress[q][i][j], r.stress(i, j)) << "point " << q;
        for (int k = 0; k < 2; ++k)
          for (int l = 0; l < 2; ++l)
            EXPECT_EQ(one.dstress_dstrain[q][i][j][k][l], r.tangent(2 * i + j, 2 * k + l));
      }
    }
  }
  // The same places in another order take the same cells.
  std::vector<macro::Point<2>> reversed(x.rbegin(), x.rend());
  fe2::DemCellModel c = model(1);
  c.initialize(reversed);
  for (std::size_t q = 0; q < x.size(); ++q)
    EXPECT_EQ(c.cell_of_point(x.size() - 1 - q), a.cell_of_point(q));
}

TEST(DemCellModel, AtZeroStrainThePointsCarryTheConfinement) {
  const auto x = positions();
  fe2::DemCellModel m = model(1);
  m.initialize(x);
  macro::ConstitutiveOutputs out;
  out.resize(x.size());
  m.evaluate(inputs(x, 0, 0), out);
  for (std::size_t q = 0; q < x.size(); ++q) {
    EXPECT_NEAR(out.stress[q][0][0], -1e5, 3e3) << "point " << q;
    EXPECT_NEAR(out.stress[q][1][1], -1e5, 3e3) << "point " << q;
  }
}

TEST(DemCellModel, ADriveTooLongIsAConstitutiveFailureThatLeavesNoTrace) {
  // The dynamic drive (the static solver drives only where its Newton fails).
  const auto x = positions();
  fe2::DemCellModel m = model(1, 500, coupling::CellSolver::dynamic);
  m.initialize(x);
  macro::ConstitutiveOutputs out;
  out.resize(x.size());
  const auto small = inputs(x, -1e-4, 0);
  m.evaluate(small, out);
  const Eigen::Matrix2d before = m.point(0).trial_cell().stress();
  EXPECT_THROW(m.evaluate(inputs(x, -0.05, 0), out), macro::ConstitutiveFailure);
  for (std::size_t q = 0; q < x.size(); ++q) // the committed states are untouched
    EXPECT_EQ(m.point(q).committed_kinematics().strain, Eigen::Matrix2d::Zero());
  // A strain that is not a number, or that inverts the cell, is refused.
  auto nan = small;
  nan.strain[0][1][1] = std::nan("");
  EXPECT_THROW(m.evaluate(nan, out), macro::ConstitutiveFailure);
  auto inverted = small;
  inverted.strain[1][0][0] = -1.5;
  EXPECT_THROW(m.evaluate(inverted, out), macro::ConstitutiveFailure);
  m.evaluate(small, out);
  EXPECT_EQ(m.point(0).trial_cell().stress(), before);
  m.commit();
  EXPECT_EQ(m.point(0).committed_kinematics().strain(1, 1), -1e-4);
}

TEST(DemCellModel, RefusesBadEntriesByName) {
  dealii::ParameterHandler prm;
  prm.enter_subsection("Dem cell");
  fe2::DemCellModel::declare_parameters(prm);
  prm.set("Distinct cells", "0");
  fe2::DemCellModel m;
  try {
    m.parse_parameters(prm);
    FAIL() << "Distinct cells = 0 was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("Material model/Dem cell/Distinct cells"),
              std::string::npos)
        << e.what();
  }
}

TEST(DemCellModel, TangentPerStepServesTheStepAndIsFreshAfterCommitOrRevert) {
  // With Tangent per step, the second evaluation of a step answers its own stress with the
  // first one's tangent; after commit (and after revert) the tangent is the finite difference
  // at the new point, as a point driven directly gives it.
  const auto x = positions();
  fe2::DemCellModel m;
  m.set_parameters(5, 3, coupling::CellMaterialParameters{}, 1, 0, true);
  m.set_source(source(), micro::Vec2(0, 0), specimen());
  m.initialize(x);
  macro::ConstitutiveOutputs first, second, after;
  first.resize(x.size());
  second.resize(x.size());
  after.resize(x.size());
  const auto a = inputs(x, -1e-3, 0), b = inputs(x, -1.2e-3, 1e-4);
  m.evaluate(a, first);
  m.evaluate(b, second);
  const auto direct = [&](std::size_t q, const macro::ConstitutiveInputs& in,
                          const coupling::CosseratKinematics& from) {
    coupling::CellMaterialPoint p(m.cells()[m.cell_of_point(q)],
                                  coupling::CellMaterialParameters{});
    if ((from.strain.array() != 0).any()) {
      p.apply(from);
      p.commit();
    }
    return p.apply(fe2::kinematics_of(in, q));
  };
  for (std::size_t q = 0; q < x.size(); ++q) {
    EXPECT_EQ(second.dstress_dstrain[q][1][1][1][1], first.dstress_dstrain[q][1][1][1][1]);
    EXPECT_EQ(second.stress[q][1][1], direct(q, b, {}).stress(1, 1)) << "point " << q;
  }
  // A revert: the tangent is fresh again.
  m.revert();
  m.evaluate(b, after);
  for (std::size_t q = 0; q < x.size(); ++q)
    EXPECT_EQ(after.dstress_dstrain[q][1][1][1][1], direct(q, b, {}).tangent(3, 3));
  // A commit at b, then c: the tangent is that of c from b.
  m.commit();
  const auto c = inputs(x, -1.4e-3, 2e-4);
  m.evaluate(c, after);
  for (std::size_t q = 0; q < x.size(); ++q)
    EXPECT_EQ(after.dstress_dstrain[q][1][1][1][1],
              direct(q, c, fe2::kinematics_of(b, q)).tangent(3, 3));
}
