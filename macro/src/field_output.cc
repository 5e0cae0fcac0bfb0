#include "cosmic/macro/field_output.h"

#include "cosmic/macro/output_files.h"

#include <cmath>
#include <deal.II/base/data_out_base.h>
#include <deal.II/base/mpi.h>
#include <deal.II/base/utilities.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/lac/vector.h>
#include <deal.II/numerics/data_out.h>
#include <sstream>
#include <stdexcept>

namespace cosmic::macro {

using namespace dealii;

void FieldOutput::write(const CosseratProblem& problem, unsigned int step, double time,
                        const std::vector<PointField>& extra) {
  const auto& tria = problem.triangulation();
  const MPI_Comm comm = problem.communicator();
  const unsigned int rank = Utilities::MPI::this_mpi_process(comm);
  const unsigned int n_ranks = Utilities::MPI::n_mpi_processes(comm);

  // Cell averages of the quadrature-point data.
  static const char* names[] = {"T_11",     "T_12",     "T_21",    "T_22",     "T_12-T_21_abs",
                                "m_1",      "m_2",      "m_abs",   "gamma_11", "gamma_12",
                                "gamma_21", "gamma_22", "kappa_1", "kappa_2",  "rank"};
  constexpr unsigned int n_fields = sizeof(names) / sizeof(names[0]);
  std::vector<Vector<float>> cell_data(n_fields, Vector<float>(tria.n_active_cells()));
  std::vector<Vector<float>> extra_data(extra.size(), Vector<float>(tria.n_active_cells()));
  for (const PointField& x : extra)
    if (x.values.size() != problem.point_inputs().size())
      throw std::invalid_argument("FieldOutput: field '" + x.name + "' has " +
                                  std::to_string(x.values.size()) + " values for " +
                                  std::to_string(problem.point_inputs().size()) + " points");
  FEValues<2> fe_values(problem.mapping(), problem.fe(), problem.quadrature(), update_JxW_values);
  const auto& in = problem.point_inputs();
  const auto& out = problem.point_outputs();
  for (const auto& cell : problem.dof_handler().active_cell_iterators()) {
    if (!cell->is_locally_owned())
      continue;
    fe_values.reinit(cell);
    const std::size_t p0 = problem.first_point(cell->active_cell_index());
    double f[n_fields] = {};
    std::vector<double> fx(extra.size(), 0.0);
    double area = 0;
    for (unsigned int q = 0; q < problem.n_q_points(); ++q) {
      const double w = fe_values.JxW(q);
      const Tensor<2, 2>& T = out.stress[p0 + q];
      const Tensor<1, 2>& m = out.couple_stress[p0 + q];
      const Tensor<2, 2>& g = in.strain[p0 + q];
      const Tensor<1, 2>& k = in.curvature[p0 + q];
      const double v[n_fields - 1] = {
          T[0][0], T[0][1], T[1][0],  T[1][1], std::abs(T[0][1] - T[1][0]),
          m[0],    m[1],    m.norm(), g[0][0], g[0][1],
          g[1][0], g[1][1], k[0],     k[1]};
      for (unsigned int i = 0; i + 1 < n_fields; ++i)
        f[i] += w * v[i];
      for (std::size_t i = 0; i < extra.size(); ++i)
        fx[i] += w * extra[i].values[p0 + q];
      area += w;
    }
    const auto c = cell->active_cell_index();
    for (unsigned int i = 0; i + 1 < n_fields; ++i)
      cell_data[i][c] = f[i] / area;
    cell_data[n_fields - 1][c] = rank;
    for (std::size_t i = 0; i < extra.size(); ++i)
      extra_data[i][c] = fx[i] / area;
  }

  DataOut<2> data_out;
  data_out.attach_dof_handler(problem.dof_handler());
  const std::vector<std::string> solution_names = {"u", "u", "phi"};
  std::vector<DataComponentInterpretation::DataComponentInterpretation> interpretation = {
      DataComponentInterpretation::component_is_part_of_vector,
      DataComponentInterpretation::component_is_part_of_vector,
      DataComponentInterpretation::component_is_scalar};
  data_out.add_data_vector(problem.solution(), solution_names, DataOut<2>::type_dof_data,
                           interpretation);
  for (unsigned int i = 0; i < n_fields; ++i)
    data_out.add_data_vector(cell_data[i], names[i], DataOut<2>::type_cell_data);
  for (std::size_t i = 0; i < extra.size(); ++i)
    data_out.add_data_vector(extra_data[i], extra[i].name, DataOut<2>::type_cell_data);
  const unsigned int degree = problem.fe().base_element(0).degree;
  data_out.build_patches(problem.mapping(), degree);

  const std::string stem = basename_ + "_" + Utilities::int_to_string(step, 5);
  auto piece = [&](unsigned int r) { return stem + "." + Utilities::int_to_string(r, 4) + ".vtu"; };
  {
    std::ostringstream s;
    data_out.write_vtu(s);
    write_file_atomically(std::filesystem::path(directory_) / piece(rank), s.str());
  }
  // The index files may only point at pieces that exist: wait for all ranks.
  MPI_Barrier(comm);
  if (rank == 0) {
    std::vector<std::string> pieces;
    for (unsigned int r = 0; r < n_ranks; ++r)
      pieces.push_back(piece(r));
    std::ostringstream pvtu;
    data_out.write_pvtu_record(pvtu, pieces);
    write_file_atomically(std::filesystem::path(directory_) / (stem + ".pvtu"), pvtu.str());
    records_.emplace_back(time, stem + ".pvtu");
    std::ostringstream pvd;
    DataOutBase::write_pvd_record(pvd, records_);
    write_file_atomically(std::filesystem::path(directory_) / (basename_ + ".pvd"), pvd.str());
  }
}

} // namespace cosmic::macro
