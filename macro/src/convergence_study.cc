#include "cosmic/macro/convergence_study.h"

#include "cosmic/macro/cosserat_problem.h"
#include "cosmic/macro/exact_solution_scenario.h"

#include <cmath>
#include <stdexcept>

namespace cosmic::macro {

std::vector<ConvergenceLevel>
run_convergence_study(MPI_Comm comm, const ConvergenceSettings& settings, bool verbose) {
  auto field = std::make_shared<const TrigonometricField>();
  std::vector<ConvergenceLevel> levels;
  for (unsigned int k = 0; k < settings.levels; ++k) {
    const unsigned int n = settings.coarse_cells << k;
    ExactSolutionScenario scenario(field, settings.law, Point<2>(0, 0), Point<2>(1, 1), n, n);
    LinearCosserat model(settings.law);
    CosseratProblem problem(comm, scenario, model, settings.fe, settings.newton, settings.solver, 0,
                            verbose);
    problem.setup();
    const NewtonResult r = problem.solve_step(1.0);
    if (!r.converged)
      throw std::runtime_error("convergence study: level " + std::to_string(k) +
                               " did not converge: " + r.failure);
    problem.accept_step();
    std::pair<double, double> norms;
    const auto [eu, ephi] = problem.l2_errors(ExactFunction(field), &norms);
    levels.push_back({n, 1.0 / n, problem.n_dofs(), eu, ephi, eu / norms.first, ephi / norms.second,
                      r.iterations});
  }
  return levels;
}

double observed_rate(const std::vector<ConvergenceLevel>& levels, std::size_t k, bool rotation) {
  const auto& a = levels.at(k - 1);
  const auto& b = levels.at(k);
  const double ea = rotation ? a.error_phi : a.error_u, eb = rotation ? b.error_phi : b.error_u;
  return std::log(ea / eb) / std::log(a.h / b.h);
}

void fill_convergence_table(const std::vector<ConvergenceLevel>& levels,
                            dealii::ConvergenceTable& table) {
  for (const auto& l : levels) {
    table.add_value("cells/side", l.cells_per_side);
    table.add_value("h", l.h);
    table.add_value("DoFs", static_cast<unsigned long long>(l.dofs));
    table.add_value("L2(u)", l.error_u);
    table.add_value("L2(phi)", l.error_phi);
  }
  table.set_scientific("h", true);
  table.set_scientific("L2(u)", true);
  table.set_scientific("L2(phi)", true);
  table.set_precision("L2(u)", 4);
  table.set_precision("L2(phi)", 4);
  table.evaluate_convergence_rates("L2(u)", "cells/side",
                                   dealii::ConvergenceTable::reduction_rate_log2, 1);
  table.evaluate_convergence_rates("L2(phi)", "cells/side",
                                   dealii::ConvergenceTable::reduction_rate_log2, 1);
}

} // namespace cosmic::macro
