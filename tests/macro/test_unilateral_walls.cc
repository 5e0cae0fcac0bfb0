// Rigid side walls that push but do not pull (BiaxialSpecimen::unilateral_side_walls; the
// active set of CosseratProblem::update_supports, docs/macro.md).
#include "cosmic/macro/biaxial_scenario.h"
#include "cosmic/macro/cosserat_problem.h"
#include "cosmic/macro/linear_cosserat.h"
#include "small_specimen.h"
#include "two_layers.h"

#include <cmath>
#include <deal.II/base/mpi.h>
#include <deal.II/dofs/dof_tools.h>
#include <gtest/gtest.h>
#include <map>
#include <memory>
#include <vector>

using namespace cosmic::macro;
using cosmic::macro::test_models::TwoLayers;

namespace {

/// The small specimen of the solver tests between rigid side walls.
BiaxialSpecimen walls(bool unilateral) {
  BiaxialSpecimen bp = fixtures::small_specimen(false, 1e-3);
  bp.rigid_side_walls = true;
  bp.unilateral_side_walls = unilateral;
  return bp;
}

struct WallRun {
  BiaxialScenario scenario;
  std::unique_ptr<ConstitutiveModel> model;
  std::unique_ptr<CosseratProblem> problem;
  WallRun(const BiaxialSpecimen& bp, std::unique_ptr<ConstitutiveModel> m)
      : scenario(bp), model(std::move(m)) {
    problem = std::make_unique<CosseratProblem>(MPI_COMM_WORLD, scenario, *model,
                                                FiniteElementParameters{2, 1}, NewtonParameters{},
                                                LinearSolverParameters{}, 0, false);
    problem->setup();
  }
  NewtonResult step(double t) {
    NewtonResult r = problem->solve_step(t);
    EXPECT_TRUE(r.converged) << r.failure;
    problem->accept_step();
    return r;
  }
  /// The u1 DoFs of the lateral faces: support point, direction, force on the body, and the
  /// gap to the wall (>= 0 off it), for the locally owned ones.
  struct Support {
    Point<2> x;
    double direction, force, gap;
    bool released;
  };
  std::vector<Support> supports(const std::vector<dealii::types::global_dof_index>& dofs,
                                double direction, double wall) const {
    std::map<dealii::types::global_dof_index, Point<2>> points;
    dealii::DoFTools::map_dofs_to_support_points(problem->mapping(), problem->dof_handler(),
                                                 points);
    const auto owned = problem->dof_handler().locally_owned_dofs();
    std::vector<Support> out;
    for (const auto dof : dofs)
      if (owned.is_element(dof))
        out.push_back({points.at(dof), direction, problem->support_force(dof),
                       direction * (problem->solution()(dof) - wall),
                       problem->released_supports().count(dof) > 0});
    return out;
  }
};

/// The u1 DoFs of face `id` that are locally relevant.
std::vector<dealii::types::global_dof_index> face_u1(const CosseratProblem& p,
                                                     dealii::types::boundary_id id) {
  dealii::ComponentMask mask(3, false);
  mask.set(0, true);
  std::vector<dealii::types::global_dof_index> dofs;
  for (const auto i : dealii::DoFTools::extract_boundary_dofs(p.dof_handler(), mask, {id}))
    dofs.push_back(i);
  return dofs;
}

} // namespace

// A homogeneous specimen pushes on every support: unilateral walls hold every DoF and give
// the bonded walls' response; the left wall carries p H, which its face no longer does.
TEST(MacroUnilateralWalls, EqualBondedWallsWhereTheBodyPushesEverywhere) {
  const CosseratElasticConstants law{2.0, 1.0, 0.3, 0.01};
  WallRun bonded(walls(false), std::make_unique<LinearCosserat>(law));
  WallRun unilateral(walls(true), std::make_unique<LinearCosserat>(law));
  for (const double t : {0.0, 0.5, 1.0}) {
    bonded.step(t);
    const NewtonResult r = unilateral.step(t);
    EXPECT_EQ(r.support_changes, 0u) << "t = " << t;
    EXPECT_TRUE(unilateral.problem->released_supports().empty());
    const double T22 = bonded.problem->boundary_reaction(BiaxialScenario::top, 1);
    EXPECT_NEAR(unilateral.problem->boundary_reaction(BiaxialScenario::top, 1), T22,
                1e-9 * std::abs(T22));
    const auto wall = unilateral.scenario.wall_dof(BiaxialScenario::right, {});
    EXPECT_NEAR(unilateral.problem->solution()(wall), bonded.problem->solution()(wall),
                1e-12 + 1e-9 * std::abs(bonded.problem->solution()(wall)));
  }
  const double pH = 1e-3 * unilateral.scenario.height();
  EXPECT_NEAR(unilateral.problem->boundary_reaction(BiaxialScenario::left, 0), pH, 1e-9 * pH);
  EXPECT_EQ(unilateral.problem->unilateral_supports().size(),
            face_u1(*unilateral.problem, BiaxialScenario::left).size() +
                face_u1(*unilateral.problem, BiaxialScenario::right).size());
  EXPECT_TRUE(bonded.problem->unilateral_supports().empty());
}

// The layer that does not expand leaves both walls: held supports push (none pulls), released
// ones are off their wall (none passes through it), each wall carries p H, and the bonded
// walls, which hold the same layer, pull on it.
TEST(MacroUnilateralWalls, TheLayerThatDoesNotExpandLeavesTheWalls) {
  WallRun bonded(walls(false), std::make_unique<TwoLayers>());
  WallRun unilateral(walls(true), std::make_unique<TwoLayers>());
  unsigned int changes = 0;
  for (const double t : {0.0, 0.5, 1.0}) {
    bonded.step(t);
    changes += unilateral.step(t).support_changes;
  }
  EXPECT_GT(changes, 0u);
  CosseratProblem& p = *unilateral.problem;
  const auto right_wall =
      unilateral.scenario.wall_dof(BiaxialScenario::right, p.released_supports());
  const double u_right = p.solution()(right_wall);
  EXPECT_GT(u_right, 0.0); // the lower layer pushed the walls apart
  auto supports = unilateral.supports(face_u1(p, BiaxialScenario::left), +1.0, 0.0);
  const auto right = unilateral.supports(face_u1(p, BiaxialScenario::right), -1.0, u_right);
  supports.insert(supports.end(), right.begin(), right.end());
  const double f_scale = 1e-3 * 0.5; // p times the height of a cell
  double left_force = 0, right_force = 0;
  unsigned int lower_held = 0, upper_released = 0, n_lower = 0, n_upper = 0;
  for (const auto& s : supports) {
    if (s.released) {
      EXPECT_GE(s.gap, -1e-12) << "released support at " << s.x << " passes through its wall";
      EXPECT_NEAR(s.force, 0.0, 1e-6 * f_scale) << "released support at " << s.x << " is loaded";
    } else {
      EXPECT_NEAR(s.gap, 0.0, 1e-12) << "held support at " << s.x << " is off its wall";
      EXPECT_GE(s.direction * s.force, -1e-3 * f_scale) << "the wall pulls at " << s.x;
      (s.direction > 0 ? left_force : right_force) += s.force;
    }
    if (s.x[1] < 0.75) {
      ++n_lower;
      lower_held += !s.released;
    } else if (s.x[1] > 1.25) {
      ++n_upper;
      upper_released += s.released;
      if (s.released)
        EXPECT_GT(s.gap, 1e-6) << "at " << s.x;
    }
  }
  left_force = dealii::Utilities::MPI::sum(left_force, MPI_COMM_WORLD);
  right_force = dealii::Utilities::MPI::sum(right_force, MPI_COMM_WORLD);
  const auto sum = [](unsigned int v) { return dealii::Utilities::MPI::sum(v, MPI_COMM_WORLD); };
  EXPECT_EQ(sum(lower_held), sum(n_lower));     // the lower layer stays on both walls
  EXPECT_EQ(sum(upper_released), sum(n_upper)); // the upper one leaves them
  EXPECT_GT(sum(n_upper), 0u);
  const double pH = 1e-3 * unilateral.scenario.height();
  EXPECT_NEAR(left_force, pH, 1e-8 * pH);
  EXPECT_NEAR(right_force, -pH, 1e-8 * pH);

  // Bonded, the walls hold the upper layer by pulling on it.
  CosseratProblem& b = *bonded.problem;
  const double u_bonded = b.solution()(unilateral.scenario.wall_dof(BiaxialScenario::right, {}));
  double most_pull = 0;
  for (const auto& s : bonded.supports(face_u1(b, BiaxialScenario::left), +1.0, 0.0))
    most_pull = std::min(most_pull, s.direction * s.force);
  for (const auto& s : bonded.supports(face_u1(b, BiaxialScenario::right), -1.0, u_bonded))
    most_pull = std::min(most_pull, s.direction * s.force);
  EXPECT_LT(dealii::Utilities::MPI::min(most_pull, MPI_COMM_WORLD), -0.1 * f_scale);
}

// A problem given the accepted state's nodal values and released supports continues as the
// uninterrupted one: its next step needs no change of the supports and gives the same forces.
TEST(MacroUnilateralWalls, ReleasedSupportsRestartFromTheirRecords) {
  WallRun run(walls(true), std::make_unique<TwoLayers>());
  run.step(0.0);
  run.step(0.5);
  ASSERT_FALSE(run.problem->released_supports().empty());
  std::vector<std::array<double, 4>> nodal, released;
  for (const auto& part :
       dealii::Utilities::MPI::all_gather(MPI_COMM_WORLD, run.problem->owned_nodal_values()))
    nodal.insert(nodal.end(), part.begin(), part.end());
  for (const auto& part :
       dealii::Utilities::MPI::all_gather(MPI_COMM_WORLD, run.problem->owned_released_records()))
    released.insert(released.end(), part.begin(), part.end());
  const NewtonResult uninterrupted = run.step(0.75);

  WallRun restarted(walls(true), std::make_unique<TwoLayers>());
  restarted.problem->set_nodal_values(nodal, 0.5);
  restarted.problem->set_released_records(released);
  EXPECT_EQ(restarted.problem->released_supports().size(), released.size());
  const NewtonResult r = restarted.step(0.75);
  EXPECT_EQ(r.support_changes, uninterrupted.support_changes);
  EXPECT_EQ(restarted.problem->released_supports(), run.problem->released_supports());
  const double f = run.problem->boundary_reaction(BiaxialScenario::top, 1);
  EXPECT_NEAR(restarted.problem->boundary_reaction(BiaxialScenario::top, 1), f, 1e-9 * std::abs(f));

  // Records of another problem's DoFs are refused.
  WallRun other(walls(true), std::make_unique<TwoLayers>());
  std::vector<std::array<double, 4>> wrong = released;
  wrong.push_back({0.5, 0.5, 0.0, 1.0}); // an interior DoF
  EXPECT_THROW(other.problem->set_released_records(wrong), std::runtime_error);
}
