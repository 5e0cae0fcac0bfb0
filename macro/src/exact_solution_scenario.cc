#include "cosmic/macro/exact_solution_scenario.h"

#include <deal.II/grid/grid_generator.h>
#include <deal.II/numerics/vector_tools.h>

namespace cosmic::macro {

using namespace dealii;

void ExactSolutionScenario::create_mesh(Triangulation<2>& tria) const {
  // colorize = true: boundary ids 0..3 on the four sides.
  GridGenerator::subdivided_hyper_rectangle(tria, {nx_, ny_}, lower_, upper_, true);
}

void ExactSolutionScenario::add_dirichlet_constraints(const DoFHandler<2>& dof_handler, double t,
                                                      AffineConstraints<double>& constraints,
                                                      const ReleasedSupports&) const {
  const ExactFunction exact(field_, t);
  for (types::boundary_id id = 0; id < 4; ++id)
    VectorTools::interpolate_boundary_values(dof_handler, id, exact, constraints);
}

} // namespace cosmic::macro
