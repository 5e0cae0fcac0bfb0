#include "fe2_response.h"

#include <algorithm>
#include <deal.II/base/mpi.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/fe/fe_values_extractors.h>
#include <iomanip>
#include <sstream>
#include <stdexcept>

namespace cosmic::macro {

Fe2Response::Fe2Response(const CosseratProblem& problem, const BiaxialScenario& scenario,
                         const fe2::MicroscaleModel* rev_model, double pressure)
    : problem_(problem), scenario_(scenario), rev_model_(rev_model), pressure_(pressure) {
  csv_ = "step,load_factor,eps11,eps22,eps_v,T11,T22,viscous_rms,coupling_rms,newton_iterations,"
         "cutbacks,"
         "line_search_cuts,residual,stalled,extrapolated,"
         "rev_evaluations,rev_newton_iterations,rev_fallbacks,rev_quasi_static,rev_dem_steps,"
         "rev_seconds,rev_load_imbalance,rev_flowing,rev_moved,wall_released,"
         "rev_not_elliptic,not_elliptic\n";
  newton_csv_ = "step,iteration,residual\n";
}

double Fe2Response::mean_boundary_displacement(dealii::types::boundary_id id,
                                               unsigned int c) const {
  const dealii::QGauss<1> quad(problem_.fe().degree + 1);
  dealii::FEFaceValues<2> fv(problem_.mapping(), problem_.fe(), quad,
                             dealii::update_values | dealii::update_JxW_values);
  const dealii::FEValuesExtractors::Vector u(0);
  std::vector<dealii::Tensor<1, 2>> values(quad.size());
  double sum = 0, length = 0;
  for (const auto& cell : problem_.dof_handler().active_cell_iterators())
    if (cell->is_locally_owned())
      for (const auto& face : cell->face_iterators())
        if (face->at_boundary() && face->boundary_id() == id) {
          fv.reinit(cell, face);
          fv[u].get_function_values(problem_.solution(), values);
          for (unsigned int q = 0; q < quad.size(); ++q) {
            sum += values[q][c] * fv.JxW(q);
            length += fv.JxW(q);
          }
        }
  sum = dealii::Utilities::MPI::sum(sum, problem_.communicator());
  length = dealii::Utilities::MPI::sum(length, problem_.communicator());
  return length > 0 ? sum / length : 0.0;
}

void Fe2Response::restore(std::string csv, std::string newton_csv) {
  const auto header = [](const std::string& table) { return table.substr(0, table.find('\n')); };
  // A table of a version with fewer columns at its end: those columns are 0 in its rows.
  const std::string old = header(csv), now = header(csv_);
  if (old != now && now.compare(0, old.size() + 1, old + ",") == 0) {
    const std::string tail = now.substr(old.size());
    const std::string zeros(std::count(tail.begin(), tail.end(), ','), ',');
    std::string upgraded = now + '\n';
    std::istringstream rows(csv.substr(csv.find('\n') + 1));
    std::string row;
    while (std::getline(rows, row)) {
      upgraded += row;
      for (char c : zeros) {
        upgraded += c;
        upgraded += '0';
      }
      upgraded += '\n';
    }
    csv = std::move(upgraded);
  }
  if (header(csv) != header(csv_) || header(newton_csv) != header(newton_csv_))
    throw std::runtime_error("the checkpoint's response table has the columns \"" + header(csv) +
                             "\", this version writes \"" + header(csv_) +
                             "\": restart it with the version that wrote it");
  csv_ = std::move(csv);
  newton_csv_ = std::move(newton_csv);
}

Fe2Row Fe2Response::record(const LoadStepInfo& info) {
  const MPI_Comm comm = problem_.communicator();
  Fe2Row r;
  const double W = scenario_.width(), H = scenario_.height();
  if (scenario_.parameters().rigid_side_walls) {
    // The walls' positions, as the DEM's: the left one is fixed, the right one is the value of
    // the DoF its held supports are tied to (a released part of a face is off its wall).
    const auto wall = scenario_.wall_dof(BiaxialScenario::right, problem_.released_supports());
    r.eps11 = problem_.solution()(wall) / W;
  } else {
    r.eps11 = (mean_boundary_displacement(BiaxialScenario::right, 0) -
               mean_boundary_displacement(BiaxialScenario::left, 0)) /
              W;
  }
  r.eps22 = (mean_boundary_displacement(BiaxialScenario::top, 1) -
             mean_boundary_displacement(BiaxialScenario::bottom, 1)) /
            H;
  r.eps_v = r.eps11 + r.eps22;
  // T22 = platen force / platen length; the lateral faces carry the pressure (membrane).
  r.T22 = problem_.boundary_reaction(BiaxialScenario::top, 1) / W;
  r.T11 = -pressure_;
  r.viscous_rms = problem_.viscous_stress().rms;
  r.coupling_rms = problem_.regularization_rms();
  r.wall_released = problem_.released_supports().size();
  if (rev_model_) {
    const fe2::RevStatistics& t = rev_model_->total_statistics();
    using dealii::Utilities::MPI::max;
    using dealii::Utilities::MPI::sum;
    r.rev_evaluations = sum(t.evaluations - seen_.evaluations, comm);
    r.rev_newton_iterations = sum(t.newton_iterations - seen_.newton_iterations, comm);
    r.rev_fallbacks = sum(t.fallbacks - seen_.fallbacks, comm);
    r.rev_quasi_static = sum(t.quasi_static - seen_.quasi_static, comm);
    r.rev_flowing = sum(t.flowing - seen_.flowing, comm);
    r.rev_moved = sum(t.imported - seen_.imported, comm);
    r.rev_dem_steps = static_cast<long long>(
        sum(static_cast<double>(t.dem_steps - seen_.dem_steps), comm)); // exact below 2^53
    const double mine = t.seconds - seen_.seconds;
    r.rev_seconds = max(mine, comm);
    const double mean = sum(mine, comm) / dealii::Utilities::MPI::n_mpi_processes(comm);
    r.rev_imbalance = mean > 0 ? r.rev_seconds / mean : 1.0;
    // The regularizations' share of dT/dγ (docs/method.md §4.2): eta / dt on every component,
    // mu_r (γ − γᵀ) on the skew part; rows and columns 11, 12, 21, 22.
    Eigen::Matrix4d transpose = Eigen::Matrix4d::Zero();
    transpose(0, 0) = transpose(1, 2) = transpose(2, 1) = transpose(3, 3) = 1;
    const Eigen::Matrix4d added =
        problem_.viscous_modulus() * Eigen::Matrix4d::Identity() +
        problem_.regularization().couple_modulus * (Eigen::Matrix4d::Identity() - transpose);
    const fe2::MicroscaleModel::NotElliptic lost = rev_model_->not_elliptic_points(added);
    r.rev_not_elliptic = sum(lost.rev, comm);
    r.not_elliptic = sum(lost.with_added, comm);
    seen_ = t;
  }
  std::ostringstream row;
  row << std::setprecision(12) << info.step << ',' << info.load_factor << ',' << r.eps11 << ','
      << r.eps22 << ',' << r.eps_v << ',' << r.T11 << ',' << r.T22 << ',' << r.viscous_rms << ','
      << r.coupling_rms << ',' << info.newton.iterations << ',' << info.cutbacks << ','
      << info.newton.line_search_cuts << ',' << std::setprecision(6) << info.newton.final_residual
      << ',' << info.newton.stalled << ',' << info.newton.extrapolated << std::setprecision(12)
      << ',' << r.rev_evaluations << ',' << r.rev_newton_iterations << ',' << r.rev_fallbacks << ','
      << r.rev_quasi_static << ',' << r.rev_dem_steps << ',' << std::setprecision(6)
      << r.rev_seconds << ',' << r.rev_imbalance << ',' << r.rev_flowing << ',' << r.rev_moved
      << ',' << r.wall_released << ',' << r.rev_not_elliptic << ',' << r.not_elliptic << '\n';
  csv_ += row.str();
  std::ostringstream history;
  history << std::setprecision(6);
  for (std::size_t k = 0; k < info.newton.residuals.size(); ++k)
    history << info.step << ',' << k << ',' << info.newton.residuals[k] << '\n';
  newton_csv_ += history.str();
  return r;
}

} // namespace cosmic::macro
