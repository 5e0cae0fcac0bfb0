// Work sharing between MPI ranks (coupling/fe2/rank_balance.h), on 2 ranks:
// - RankBalance evaluates every item exactly once, its result reaches its owner, work moves
//   from the busy rank to the idle one, and back-to-back runs do not mix their messages;
// - DemRevModel with `Balance ranks` answers bit for bit as without it (stresses, tangents,
//   solver counts and committed states) through warm starts, commits and reverts, while
//   points of the busy rank are evaluated on the other; a rank that refuses an iterate
//   (Max strain increment) still evaluates the other rank's points, which answer as without.
#include "common/relaxed_packing.h"

#include <chrono>
#include <cosmic/fe2/dem_rev_model.h>
#include <cosmic/fe2/rank_balance.h>
#include <cosmic/micro/binary_io.h>
#include <gtest/gtest.h>
#include <mpi.h>
#include <sstream>
#include <thread>

using namespace cosmic;

namespace {

int rank() {
  int r = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &r);
  return r;
}
int ranks() {
  int n = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &n);
  return n;
}
std::size_t sum(std::size_t v) {
  unsigned long long in = v, out = 0;
  MPI_Allreduce(&in, &out, 1, MPI_UNSIGNED_LONG_LONG, MPI_SUM, MPI_COMM_WORLD);
  return static_cast<std::size_t>(out);
}

/// The value of item i of rank r.
double value(int r, std::size_t i) {
  return 1000.0 * r + 3.0 * static_cast<double>(i) + 0.5;
}

} // namespace

TEST(RankBalance, EveryItemOnceWithItsOwnerAndWorkMoves) {
  ASSERT_EQ(ranks(), 2);
  fe2::RankBalance balance(MPI_COMM_WORLD);
  // The third time the idle rank has no items of its own at all.
  for (int round = 0; round < 3; ++round) {
    const int busy = round % 2;
    const std::size_t n = rank() == busy ? 60 : (round == 2 ? 0 : 3);
    std::vector<double> result(n, -1.0);
    std::vector<int> times(n, 0); // how often item i was taken (here or from elsewhere)
    const auto work = [] { std::this_thread::sleep_for(std::chrono::milliseconds(2)); };
    fe2::RankBalance::Callbacks c;
    c.evaluate = [&](std::size_t i) {
      work();
      result[i] = value(rank(), i);
      ++times[i];
    };
    c.pack = [&](std::size_t i, std::string& out) {
      std::ostringstream os;
      micro::binary::put(os, std::int32_t(rank()));
      micro::binary::put(os, std::uint64_t(i));
      out += os.str();
    };
    c.evaluate_packed = [&](const std::string& in, std::string& out) {
      std::istringstream is(in);
      std::int32_t owner = 0;
      std::uint64_t i = 0;
      micro::binary::get(is, owner, "owner");
      micro::binary::get(is, i, "item");
      EXPECT_NE(owner, rank()) << "an item of this rank came back to it";
      work();
      std::ostringstream os;
      micro::binary::put(os, value(owner, i));
      out += os.str();
    };
    c.unpack = [&](std::size_t i, const std::string& bytes) {
      std::istringstream is(bytes);
      micro::binary::get(is, result[i], "result");
      ++times[i];
    };
    std::vector<std::size_t> order(n);
    for (std::size_t i = 0; i < n; ++i)
      order[i] = n - 1 - i;
    const fe2::RankBalanceStatistics s = balance.run(order, c);
    for (std::size_t i = 0; i < n; ++i) {
      EXPECT_EQ(times[i], 1) << "item " << i << " of rank " << rank();
      EXPECT_EQ(result[i], value(rank(), i)) << "item " << i << " of rank " << rank();
    }
    // The idle rank took items of the busy one; what left one rank arrived at the other.
    EXPECT_EQ(sum(s.exported), sum(s.imported));
    if (rank() != busy) {
      EXPECT_GT(s.imported, 0u);
      EXPECT_EQ(s.exported, 0u);
    }
    std::size_t evaluated_here = s.imported;
    for (int t : times)
      evaluated_here += t;
    evaluated_here -= s.exported;
    EXPECT_EQ(sum(evaluated_here), round == 2 ? 60u : 63u);
  }
}

namespace {

fe2::DemRevModel rev_model(bool balance) {
  fe2::DemRevModel m;
  // The main job's REV: P, the descent, quasi-static states, warm starts and the flow.
  coupling::RevMaterialParameters p;
  p.stress = coupling::RevStressDefinition::rim_half;
  p.boundary = coupling::RevBoundary::periodic;
  p.relaxation = coupling::RevRelaxation::descent;
  p.quasi_static_tolerance = 1e-2;
  p.descend_from_relaxed = true;
  p.warm_start = true;
  p.flow_iterations = 500;
  m.set_parameters(5, p, 1, 0, balance);
  m.set_source(std::make_shared<const micro::Sample>(test::relaxed_packing().sample),
               micro::Vec2(0, 0));
  m.set_communicator(MPI_COMM_WORLD);
  return m;
}

macro::ConstitutiveInputs inputs(const std::vector<macro::Point<2>>& x, double scale) {
  macro::ConstitutiveInputs in;
  in.resize(x.size());
  for (std::size_t q = 0; q < x.size(); ++q) {
    const double s = scale * (1 + 0.05 * static_cast<double>(q % 5));
    in.position[q] = x[q];
    in.strain[q][0][0] = 0.5 * s;
    in.strain[q][1][1] = -s;
    in.strain[q][0][1] = 0.3 * s;
    in.strain[q][1][0] = -0.1 * s;
    in.curvature[q][0] = 0.02 * s / test::relaxed_packing().mean_diameter;
  }
  return in;
}

} // namespace

TEST(DemRevModelBalance, AnswersBitForBitAsWithoutWhileWorkMoves) {
  ASSERT_EQ(ranks(), 2);
  // Rank 0 holds 18 points spread over the packing, rank 1 one: rank 1 takes rank 0's.
  const auto& w = test::relaxed_packing().sample.walls();
  std::vector<macro::Point<2>> x;
  const int nx = rank() == 0 ? 3 : 1, ny = rank() == 0 ? 6 : 1;
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j)
      x.push_back(macro::Point<2>(w.point(micro::Walls::left).x() + (i + 0.5) / nx * w.width(),
                                  w.point(micro::Walls::bottom).y() + (j + 0.5) / ny * w.height()));
  auto balanced = rev_model(true), alone = rev_model(false);
  balanced.initialize(x);
  alone.initialize(x);
  std::size_t imported = 0;
  // Two iterates of a step (the second warm-started), a commit, a larger step, a revert, again.
  const std::vector<std::pair<double, char>> path = {
      {2e-3, 'e'}, {2.1e-3, 'c'}, {6e-3, 'e'}, {6.3e-3, 'r'}, {6e-3, 'e'}};
  for (std::size_t k = 0; k < path.size(); ++k) {
    const auto in = inputs(x, path[k].first);
    macro::ConstitutiveOutputs a, b;
    a.resize(x.size());
    b.resize(x.size());
    balanced.evaluate(in, a);
    alone.evaluate(in, b);
    imported += balanced.last_statistics().imported;
    EXPECT_EQ(balanced.last_statistics().newton_iterations,
              alone.last_statistics().newton_iterations)
        << "evaluation " << k;
    EXPECT_EQ(balanced.last_statistics().fallbacks, alone.last_statistics().fallbacks);
    EXPECT_EQ(alone.last_statistics().imported + alone.last_statistics().exported, 0u);
    for (std::size_t q = 0; q < x.size(); ++q) {
      EXPECT_EQ(a.stress[q], b.stress[q]) << "evaluation " << k << ", point " << q;
      EXPECT_EQ(a.couple_stress[q], b.couple_stress[q]);
      EXPECT_EQ(a.dstress_dstrain[q], b.dstress_dstrain[q]);
      EXPECT_EQ(a.dstress_dcurvature[q], b.dstress_dcurvature[q]);
      EXPECT_EQ(a.dcouple_dstrain[q], b.dcouple_dstrain[q]);
      EXPECT_EQ(a.dcouple_dcurvature[q], b.dcouple_dcurvature[q]);
      EXPECT_EQ(balanced.response(q).warm_started, alone.response(q).warm_started);
    }
    if (path[k].second == 'c') {
      balanced.commit();
      alone.commit();
    } else if (path[k].second == 'r') {
      balanced.revert();
      alone.revert();
    }
  }
  // The committed states: kinematics, grains and their forces.
  for (std::size_t q = 0; q < x.size(); ++q) {
    const auto& a = balanced.point(q);
    const auto& b = alone.point(q);
    EXPECT_EQ(a.committed_kinematics().strain, b.committed_kinematics().strain);
    const micro::Sample &sa = a.committed_state(), &sb = b.committed_state();
    ASSERT_EQ(sa.size(), sb.size());
    for (int g = 0; g < sa.size(); ++g) {
      EXPECT_EQ(sa.position(g), sb.position(g)) << "point " << q << ", grain " << g;
      EXPECT_EQ(sa.rotation(g), sb.rotation(g)) << "point " << q << ", grain " << g;
      EXPECT_EQ(sa.contact_force(g), sb.contact_force(g)) << "point " << q << ", grain " << g;
    }
  }
  // Work did move: rank 1 evaluated points of rank 0.
  if (rank() == 1) {
    EXPECT_GT(imported, 0u);
  }
  EXPECT_GT(sum(imported), 0u);
}

TEST(DemRevModelBalance, ARankThatRefusesAnIterateStillServesTheOther) {
  ASSERT_EQ(ranks(), 2);
  const auto& w = test::relaxed_packing().sample.walls();
  std::vector<macro::Point<2>> x;
  const int n = rank() == 1 ? 12 : 2;
  for (int j = 0; j < n; ++j)
    x.push_back(macro::Point<2>(w.point(micro::Walls::left).x() + 0.5 * w.width(),
                                w.point(micro::Walls::bottom).y() + (j + 0.5) / n * w.height()));
  auto balanced = rev_model(true), alone = rev_model(false);
  coupling::RevMaterialParameters p = balanced.rev_parameters();
  balanced.set_parameters(5, p, 1, 1e-2, true);
  alone.set_parameters(5, p, 1, 1e-2, false);
  balanced.initialize(x);
  alone.initialize(x);
  // Rank 0 is asked 5e-2 of strain, over the limit; rank 1 2e-3.
  const auto in = inputs(x, rank() == 0 ? 5e-2 : 2e-3);
  macro::ConstitutiveOutputs a, b;
  a.resize(x.size());
  b.resize(x.size());
  if (rank() == 0) {
    EXPECT_THROW(balanced.evaluate(in, a), macro::ConstitutiveFailure);
    EXPECT_EQ(balanced.last_statistics().evaluations, 0u);
    EXPECT_GT(balanced.last_statistics().imported, 0u); // rank 1's points
  } else {
    balanced.evaluate(in, a);
    alone.evaluate(in, b);
    EXPECT_GT(balanced.last_statistics().exported, 0u);
    for (std::size_t q = 0; q < x.size(); ++q) {
      EXPECT_EQ(a.stress[q], b.stress[q]) << "point " << q;
      EXPECT_EQ(a.dstress_dstrain[q], b.dstress_dstrain[q]) << "point " << q;
    }
  }
}
