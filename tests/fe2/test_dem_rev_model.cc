// The FE2 constitutive model 'dem rev' (coupling/fe2): points at one place equal one REV
// driven directly (bit for bit, on 1 and 2 threads), the tangent passes the macro model's
// finite-difference check, the prestress at zero strain is the confining pressure with the
// rim-half stress (and not with the seed's), basis grains inside the walls keep every REV
// whole, a blown-up REV is a ConstitutiveFailure that
// leaves no trace, so is an increment above the limit, and bad entries are refused by name.
#include "common/relaxed_packing.h"

#include <algorithm>
#include <cosmic/fe2/dem_rev_model.h>
#include <cosmic/macro/tangent_check.h>
#include <gtest/gtest.h>

using namespace cosmic;

namespace {

std::shared_ptr<const micro::Sample> source() {
  static const auto s = std::make_shared<const micro::Sample>(test::relaxed_packing().sample);
  return s;
}

/// Quadrature-point positions in the specimen's frame (offset 0).
std::vector<macro::Point<2>> at(const micro::Vec2& x, std::size_t n) {
  return std::vector<macro::Point<2>>(n, macro::Point<2>(x.x(), x.y()));
}

macro::ConstitutiveInputs inputs(const std::vector<macro::Point<2>>& x, double g11, double g22,
                                 double g12) {
  macro::ConstitutiveInputs in;
  in.resize(x.size());
  for (std::size_t q = 0; q < x.size(); ++q) {
    in.position[q] = x[q];
    in.strain[q][0][0] = g11;
    in.strain[q][1][1] = g22;
    in.strain[q][0][1] = g12;
    in.curvature[q][0] = 0.02 * g22 / test::relaxed_packing().mean_diameter;
  }
  return in;
}

fe2::DemRevModel model(int threads, coupling::RevStressDefinition stress, double tolerance,
                       double max_strain_increment = 0) {
  fe2::DemRevModel m;
  coupling::RevMaterialParameters p;
  p.stress = stress;
  p.newton.tolerance = tolerance;
  m.set_parameters(5, p, threads, max_strain_increment);
  m.set_source(source(), micro::Vec2(0, 0));
  return m;
}

} // namespace

TEST(DemRevModel, PointsAtOnePlaceEqualOneRevDrivenDirectly) {
  const micro::Sample& s = *source();
  const int basis = micro::central_grain(s);
  const auto x = at(s.position(basis) + micro::Vec2(1e-6, 0), 4);
  const auto in = inputs(x, 0.4e-4, -1e-4, 0.2e-4);
  coupling::RevMaterialParameters p;
  p.stress = coupling::RevStressDefinition::rim_half;
  coupling::RevMaterialPoint direct(s, basis, 2.5 * s.mean_equal_area_diameter(), p);
  coupling::CosseratKinematics k;
  k.strain << 0.4e-4, 0.2e-4, 0, -1e-4;
  k.curvature = micro::Vec2(in.curvature[0][0], 0);
  const auto& r = direct.evaluate(k, true);
  for (int threads : {1, 2}) {
    auto m = model(threads, coupling::RevStressDefinition::rim_half, 1e-9);
    m.initialize(x);
    macro::ConstitutiveOutputs out;
    out.resize(x.size());
    m.evaluate(in, out);
    for (std::size_t q = 0; q < x.size(); ++q) {
      EXPECT_EQ(m.basis_grain(q), basis);
      for (int i = 0; i < 2; ++i) {
        EXPECT_EQ(out.couple_stress[q][i], r.average.couple_stress(i));
        for (int j = 0; j < 2; ++j) {
          EXPECT_EQ(out.stress[q][i][j], r.average.stress(i, j)) << threads << " threads";
          EXPECT_EQ(out.dstress_dstrain[q][i][j][1][1], r.tangent(2 * i + j, 3));
          EXPECT_EQ(out.dcouple_dcurvature[q][i][j], r.tangent(4 + i, 4 + j));
        }
      }
    }
    EXPECT_EQ(m.last_statistics().evaluations, x.size());
  }
}

TEST(DemRevModel, TangentPassesTheMacroFiniteDifferenceCheck) {
  const micro::Sample& s = *source();
  const int basis = micro::central_grain(s);
  std::vector<macro::Point<2>> x;
  for (int k = -1; k <= 1; ++k)
    x.push_back(macro::Point<2>(s.position(basis).x() + k * 2e-3, s.position(basis).y()));
  // A tight REV tolerance for sharp differences; at 1e-12 Newton meets round-off and falls back.
  auto m = model(1, coupling::RevStressDefinition::rim_half, 1e-11);
  m.initialize(x);
  const auto in = inputs(x, 0.4e-4, -1e-4, 0.2e-4);
  const auto res = macro::check_tangent(m, in, 1e-7, 1e-3);
  EXPECT_TRUE(res.passed) << res.max_relative_error << " at " << res.worst_entry;
}

TEST(DemRevModel, PrestressIsTheConfiningPressureWithTheRimHalfStress) {
  // REV_5 at 15 points spread over the 200-grain packing, at zero strain: the mean <T> is
  // -p I within 3 % with the rim contacts counted half; the seed's formula overshoots.
  const micro::Sample& s = *source();
  const auto& w = s.walls();
  std::vector<macro::Point<2>> x;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 5; ++j)
      x.push_back(macro::Point<2>(w.point(micro::Walls::left).x() + (i + 0.5) / 3 * w.width(),
                                  w.point(micro::Walls::bottom).y() + (j + 0.5) / 5 * w.height()));
  const auto in = inputs(x, 0, 0, 0);
  double mean[2][2] = {{0, 0}, {0, 0}};
  int k = 0;
  for (auto def :
       {coupling::RevStressDefinition::rim_half, coupling::RevStressDefinition::boundary}) {
    auto m = model(2, def, 1e-9);
    m.initialize(x);
    macro::ConstitutiveOutputs out;
    out.resize(x.size());
    m.evaluate(in, out);
    for (std::size_t q = 0; q < x.size(); ++q) {
      mean[k][0] += out.stress[q][0][0] / x.size();
      mean[k][1] += out.stress[q][1][1] / x.size();
    }
    ++k;
  }
  const double p = 1e5;
  EXPECT_NEAR(mean[0][0], -p, 0.03 * p);
  EXPECT_NEAR(mean[0][1], -p, 0.03 * p);
  EXPECT_LT(mean[1][0] + mean[1][1], 2 * -1.05 * p); // the V_R bias of the seed's formula
  std::printf("mean <T>11, <T>22 at zero strain over 15 REV_5: rim half %.1f, %.1f kPa; "
              "boundary formula %.1f, %.1f kPa (p = 100 kPa)\n",
              mean[0][0] / 1e3, mean[0][1] / 1e3, mean[1][0] / 1e3, mean[1][1] / 1e3);
}

// A point in a corner of the specimen: its nearest grain's REV is cut by the two walls (about
// a quarter of an REV), while with `Basis grains = inside` every point gets a whole REV from
// within the walls, the same as before away from them, and the prestress stays -p I.
TEST(DemRevModel, InsideBasisGrainsKeepEveryRevWhole) {
  const micro::Sample& s = *source();
  const auto& w = s.walls();
  const double left = w.point(micro::Walls::left).x(), right = w.point(micro::Walls::right).x();
  const double bottom = w.point(micro::Walls::bottom).y(), top = w.point(micro::Walls::top).y();
  const double radius = 2.5 * s.mean_equal_area_diameter();
  std::vector<macro::Point<2>> x = {macro::Point<2>(left, bottom), macro::Point<2>(right, bottom),
                                    macro::Point<2>(left, top), macro::Point<2>(right, top)};
  const int centre = micro::central_grain(s);
  x.push_back(macro::Point<2>(s.position(centre).x(), s.position(centre).y()));
  auto nearest = model(1, coupling::RevStressDefinition::rim_half, 1e-9);
  auto inside = model(1, coupling::RevStressDefinition::rim_half, 1e-9);
  inside.set_basis_inside(true);
  nearest.initialize(x);
  inside.initialize(x);
  EXPECT_EQ(inside.near_wall_points(), 4u);
  EXPECT_EQ(nearest.near_wall_points(), 0u);
  const int whole = nearest.point(4).members();
  EXPECT_EQ(nearest.basis_grain(4), centre);
  EXPECT_EQ(inside.basis_grain(4), centre);
  for (std::size_t q = 0; q < 4; ++q) {
    EXPECT_LT(nearest.point(q).members(), 0.6 * whole) << "corner " << q;
    const micro::Vec2 c = s.position(inside.basis_grain(q));
    EXPECT_GE(std::min({c.x() - left, right - c.x(), c.y() - bottom, top - c.y()}), radius)
        << "corner " << q;
    EXPECT_GE(inside.point(q).members(), 0.75 * whole) << "corner " << q;
  }
  // The prestress over 15 points spread over the packing, as above, with whole REVs.
  std::vector<macro::Point<2>> spread;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 5; ++j)
      spread.push_back(
          macro::Point<2>(left + (i + 0.5) / 3 * w.width(), bottom + (j + 0.5) / 5 * w.height()));
  auto m = model(2, coupling::RevStressDefinition::rim_half, 1e-9);
  m.set_basis_inside(true);
  m.initialize(spread);
  macro::ConstitutiveOutputs out;
  out.resize(spread.size());
  m.evaluate(inputs(spread, 0, 0, 0), out);
  double mean[2] = {0, 0};
  for (std::size_t q = 0; q < spread.size(); ++q)
    for (int i = 0; i < 2; ++i)
      mean[i] += out.stress[q][i][i] / spread.size();
  const double p = 1e5;
  EXPECT_NEAR(mean[0], -p, 0.03 * p);
  EXPECT_NEAR(mean[1], -p, 0.03 * p);
  std::printf("corner REV_5 members: nearest %d %d %d %d, inside %d %d %d %d, whole %d; mean "
              "<T>11, <T>22 at zero strain over 15 whole REV_5: %.1f, %.1f kPa\n",
              nearest.point(0).members(), nearest.point(1).members(), nearest.point(2).members(),
              nearest.point(3).members(), inside.point(0).members(), inside.point(1).members(),
              inside.point(2).members(), inside.point(3).members(), whole, mean[0] / 1e3,
              mean[1] / 1e3);
}

TEST(DemRevModel, BlowUpIsAConstitutiveFailureThatLeavesNoTrace) {
  const micro::Sample& s = *source();
  const auto x = at(s.position(micro::central_grain(s)), 2);
  auto m = model(1, coupling::RevStressDefinition::rim_half, 1e-9);
  m.initialize(x);
  macro::ConstitutiveOutputs first, again;
  first.resize(2);
  again.resize(2);
  m.evaluate(inputs(x, 0, -1e-4, 0), first);
  m.revert();
  try {
    macro::ConstitutiveOutputs out;
    out.resize(2);
    m.evaluate(inputs(x, -0.4, -0.4, 0), out);
    FAIL() << "a crushed REV answered";
  } catch (const macro::ConstitutiveFailure& e) {
    EXPECT_NE(std::string(e.what()).find("quadrature point"), std::string::npos) << e.what();
  }
  m.revert();
  m.evaluate(inputs(x, 0, -1e-4, 0), again);
  EXPECT_EQ(first.stress[0], again.stress[0]);
  EXPECT_EQ(first.dstress_dstrain[1], again.dstress_dstrain[1]);
}

// An evaluation that fails at a point after others have been searched leaves no trace in them:
// with warm starts, the next evaluation answers as if the failed one had not happened (the
// points it reached would otherwise start from its states), bit for bit.
TEST(DemRevModel, FailedEvaluationLeavesNoTraceInTheWarmStarts) {
  const micro::Sample& s = *source();
  const int basis = micro::central_grain(s);
  std::vector<macro::Point<2>> x;
  for (int k = -1; k <= 1; ++k)
    x.push_back(macro::Point<2>(s.position(basis).x() + k * 2e-3, s.position(basis).y()));
  const auto make = [&] {
    fe2::DemRevModel m;
    coupling::RevMaterialParameters p;
    p.stress = coupling::RevStressDefinition::rim_half;
    p.warm_start = true;
    m.set_parameters(5, p, 1);
    m.set_source(source(), micro::Vec2(0, 0));
    m.initialize(x);
    return m;
  };
  auto m = make(), reference = make();
  std::vector<macro::ConstitutiveOutputs> out(2);
  for (auto& o : out)
    o.resize(x.size());
  m.evaluate(inputs(x, 0, -1e-4, 0), out[0]);
  reference.evaluate(inputs(x, 0, -1e-4, 0), out[1]);
  // The first two points are searched at other strains, the last is crushed.
  macro::ConstitutiveInputs failing = inputs(x, 0.5e-4, -3e-4, 1e-4);
  failing.strain[2] = inputs(x, -0.4, -0.4, 0).strain[2];
  EXPECT_THROW(m.evaluate(failing, out[0]), macro::ConstitutiveFailure);
  EXPECT_EQ(m.last_statistics().evaluations, 3u);
  const auto next = inputs(x, 0.1e-4, -1.5e-4, 0);
  m.evaluate(next, out[0]);
  reference.evaluate(next, out[1]);
  EXPECT_EQ(m.last_statistics().newton_iterations, reference.last_statistics().newton_iterations);
  for (std::size_t q = 0; q < x.size(); ++q) {
    EXPECT_TRUE(m.response(q).warm_started) << "point " << q;
    EXPECT_EQ(out[0].stress[q], out[1].stress[q]) << "point " << q;
    EXPECT_EQ(out[0].dstress_dstrain[q], out[1].dstress_dstrain[q]) << "point " << q;
  }
}

// A point asked a strain increment above `Max strain increment` fails at once, naming the
// limit, without searching (the REV's trial state is not touched: the next evaluation within the
// limit answers as if the refused one had not happened).
TEST(DemRevModel, MaxStrainIncrementFailsAPointWithoutASearch) {
  const auto x = at(source()->position(micro::central_grain(*source())), 2);
  std::vector<macro::ConstitutiveOutputs> out(2);
  for (auto& o : out)
    o.resize(2);
  const macro::ConstitutiveOutputs& expected = out[0];
  auto reference = model(1, coupling::RevStressDefinition::rim_half, 1e-9);
  reference.initialize(x);
  reference.evaluate(inputs(x, 0, -1e-4, 0), out[0]);
  auto m = model(1, coupling::RevStressDefinition::rim_half, 1e-9, 1e-3);
  m.initialize(x);
  try {
    m.evaluate(inputs(x, 0, -2e-3, 0), out[1]);
    FAIL() << "an increment of 2e-3 passed a limit of 1e-3";
  } catch (const macro::ConstitutiveFailure& e) {
    EXPECT_NE(std::string(e.what()).find("Max strain increment"), std::string::npos) << e.what();
  }
  EXPECT_EQ(m.last_statistics().newton_iterations, 0u);
  // Nor is any other point searched: the first point is asked a small increment, the second
  // the one over the limit.
  macro::ConstitutiveInputs mixed = inputs(x, 0, -2e-3, 0);
  mixed.strain[0] = inputs(x, 0, -1e-4, 0).strain[0];
  EXPECT_THROW(m.evaluate(mixed, out[1]), macro::ConstitutiveFailure);
  EXPECT_EQ(m.last_statistics().newton_iterations, 0u);
  EXPECT_EQ(m.last_statistics().evaluations, 0u);
  m.revert();
  m.evaluate(inputs(x, 0, -1e-4, 0), out[1]);
  EXPECT_EQ(out[1].stress[0], expected.stress[0]);
  EXPECT_EQ(out[1].dstress_dstrain[1], expected.dstress_dstrain[1]);
}

TEST(DemRevModel, RefusesBadEntriesByName) {
  dealii::ParameterHandler prm;
  macro::ModelFactory::declare_parameters(prm);
  prm.enter_subsection("Material model");
  prm.set("Model", "dem rev");
  prm.enter_subsection("Dem rev");
  prm.set("REV size", "2");
  prm.leave_subsection();
  prm.leave_subsection();
  try {
    macro::ModelFactory::create(prm);
    FAIL() << "accepted REV size 2";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("Material model/Dem rev/REV size"), std::string::npos)
        << e.what();
  }
  fe2::DemRevModel m;
  EXPECT_THROW(m.initialize(std::vector<macro::Point<2>>(3)), std::logic_error); // no source
}
