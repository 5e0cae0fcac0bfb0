// CosseratProblem's solution as partition-independent records (support point, component).
#include "cosmic/macro/cosserat_problem.h"

#include <cmath>
#include <deal.II/base/mpi.h>
#include <deal.II/dofs/dof_tools.h>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>
#include <tuple>

namespace cosmic::macro {

using namespace dealii;

namespace {
/// Support points on a grid of 1e-10 m: the same point computed on another partition has
/// the same key.
using Key = std::tuple<int, long long, long long>;
Key key(double x, double y, int component) {
  return {component, std::llround(x * 1e10), std::llround(y * 1e10)};
}

/// For every locally relevant DoF: its component (u1 = 0, u2 = 1, phi = 2).
std::map<types::global_dof_index, int> components(const DoFHandler<2>& dofs) {
  std::map<types::global_dof_index, int> c;
  for (unsigned int k = 0; k < 3; ++k) {
    ComponentMask mask(3, false);
    mask.set(k, true);
    for (const auto i : DoFTools::extract_dofs(dofs, mask))
      c[i] = static_cast<int>(k);
  }
  return c;
}

/// The support point and component of every locally owned DoF, in the order of `owned`.
struct Support {
  types::global_dof_index index;
  Point<2> x;
  int component;
};
std::vector<Support> owned_supports(const Mapping<2>& mapping, const DoFHandler<2>& dofs,
                                    const IndexSet& owned) {
  std::map<types::global_dof_index, Point<2>> points;
  DoFTools::map_dofs_to_support_points(mapping, dofs, points);
  const auto component = components(dofs);
  std::vector<Support> supports;
  supports.reserve(owned.n_elements());
  for (const auto i : owned)
    supports.push_back({i, points.at(i), component.at(i)});
  return supports;
}
} // namespace

std::vector<std::array<double, 4>>
CosseratProblem::owned_records(const PETScWrappers::MPI::Vector& v) const {
  std::vector<std::array<double, 4>> records;
  for (const auto& d : owned_supports(mapping_, dof_handler_, owned_))
    records.push_back({d.x[0], d.x[1], double(d.component), v(d.index)});
  return records;
}

void CosseratProblem::assign_records(const std::vector<std::array<double, 4>>& records,
                                     PETScWrappers::MPI::Vector& v) const {
  std::map<Key, double> value;
  for (const auto& r : records)
    value[key(r[0], r[1], static_cast<int>(r[2]))] = r[3];
  for (const auto& d : owned_supports(mapping_, dof_handler_, owned_)) {
    const auto it = value.find(key(d.x[0], d.x[1], d.component));
    if (it == value.end()) {
      std::ostringstream s;
      s << "no value for DoF " << d.index << " (component " << d.component << " at (" << d.x[0]
        << ", " << d.x[1] << ") m): the records belong to another mesh or element";
      throw std::runtime_error(s.str());
    }
    v(d.index) = it->second;
  }
  v.compress(VectorOperation::insert);
}

std::vector<std::array<double, 4>> CosseratProblem::owned_nodal_values() const {
  return owned_records(converged_solution_);
}

void CosseratProblem::set_nodal_values(const std::vector<std::array<double, 4>>& records,
                                       double load_factor) {
  assign_records(records, converged_solution_);
  solution_ = converged_solution_;
  solution_ghosted_ = solution_;
  converged_load_ = load_factor;
  previous_increment_ = 0;
  previous_load_increment_ = 0;
}

std::vector<std::array<double, 4>> CosseratProblem::owned_step_increment() const {
  return owned_records(previous_increment_);
}

void CosseratProblem::set_step_increment(const std::vector<std::array<double, 4>>& records,
                                         double load_increment) {
  assign_records(records, previous_increment_);
  previous_load_increment_ = load_increment;
}

std::vector<std::array<double, 4>> CosseratProblem::owned_released_records() const {
  std::vector<std::array<double, 4>> records;
  if (committed_released_.empty())
    return records;
  for (const auto& d : owned_supports(mapping_, dof_handler_, owned_))
    if (committed_released_.count(d.index))
      records.push_back({d.x[0], d.x[1], double(d.component), 1.0});
  return records;
}

void CosseratProblem::set_released_records(const std::vector<std::array<double, 4>>& records) {
  std::set<Key> keys;
  for (const auto& r : records)
    keys.insert(key(r[0], r[1], static_cast<int>(r[2])));
  std::set<types::global_dof_index> supports;
  for (const auto& s : supports_)
    supports.insert(s.dof);
  std::vector<types::global_dof_index> local;
  std::size_t matched = 0;
  for (const auto& d : owned_supports(mapping_, dof_handler_, owned_))
    if (keys.count(key(d.x[0], d.x[1], d.component))) {
      if (!supports.count(d.index)) {
        std::ostringstream s;
        s << "a released support at (" << d.x[0] << ", " << d.x[1] << ") m, component "
          << d.component << ", is not a unilateral support of this problem";
        throw std::runtime_error(s.str());
      }
      local.push_back(d.index);
      ++matched;
    }
  if (Utilities::MPI::sum(matched, comm_) != records.size()) // every rank has every record
    throw std::runtime_error("released supports of the checkpoint are not DoFs of this mesh");
  released_.clear();
  for (const auto& part : Utilities::MPI::all_gather(comm_, local))
    released_.insert(part.begin(), part.end());
  committed_released_ = released_;
  make_constraints(converged_load_);
  make_sparsity_pattern();
}

} // namespace cosmic::macro
