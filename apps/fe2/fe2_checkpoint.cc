#include "fe2_checkpoint.h"

#include <cmath>
#include <cosmic/fe2/microscale_model.h>
#include <cosmic/micro/binary_io.h>
#include <cosmic/micro/checked_file.h>
#include <cstring>
#include <deal.II/base/mpi.h>
#include <map>
#include <sstream>
#include <stdexcept>

namespace cosmic::macro {

namespace {

constexpr char magic[9] = "COSMFE2C";
constexpr std::uint32_t version = 3; // 2: the load path's count of small steps; 3: walls

void put_text(std::ostream& os, const std::string& s) {
  micro::binary::put(os, std::vector<char>(s.begin(), s.end()));
}
std::string get_text(std::istream& is, const char* what) {
  std::vector<char> v;
  micro::binary::get(is, v, what);
  return {v.begin(), v.end()};
}

/// Every rank's `mine`, on rank 0 (empty elsewhere).
std::vector<std::string> gather(MPI_Comm comm, const std::string& mine) {
  const int n = static_cast<int>(dealii::Utilities::MPI::n_mpi_processes(comm));
  const bool root = dealii::Utilities::MPI::this_mpi_process(comm) == 0;
  int size = static_cast<int>(mine.size());
  std::vector<int> sizes(n), offsets(n);
  MPI_Gather(&size, 1, MPI_INT, sizes.data(), 1, MPI_INT, 0, comm);
  std::string all;
  if (root) {
    for (int r = 1; r < n; ++r)
      offsets[r] = offsets[r - 1] + sizes[r - 1];
    all.resize(static_cast<std::size_t>(offsets[n - 1] + sizes[n - 1]));
  }
  MPI_Gatherv(mine.data(), size, MPI_CHAR, all.data(), sizes.data(), offsets.data(), MPI_CHAR, 0,
              comm);
  std::vector<std::string> pieces;
  if (root)
    for (int r = 0; r < n; ++r)
      pieces.push_back(all.substr(offsets[r], sizes[r]));
  return pieces;
}

std::pair<long long, long long> key(double x, double y) {
  return {std::llround(x * 1e10), std::llround(y * 1e10)};
}

/// "path/entry" -> value of a ShortPRM text.
std::map<std::string, std::string> entries(const std::string& prm) {
  std::map<std::string, std::string> e;
  std::vector<std::string> path;
  std::istringstream in(prm);
  for (std::string line; std::getline(in, line);) {
    const auto b = line.find_first_not_of(" \t");
    if (b == std::string::npos)
      continue;
    line = line.substr(b);
    if (line.rfind("subsection ", 0) == 0)
      path.push_back(line.substr(11));
    else if (line == "end" && !path.empty())
      path.pop_back();
    else if (line.rfind("set ", 0) == 0) {
      const auto eq = line.find('=');
      std::string name = line.substr(4, eq - 4), value = line.substr(eq + 1);
      name.erase(name.find_last_not_of(' ') + 1);
      value.erase(0, value.find_first_not_of(' '));
      std::string full;
      for (const auto& p : path)
        full += p + "/";
      e[full + name] = value;
    }
  }
  return e;
}

/// Entries that set how the problem is solved, not which problem: the Newton, load-stepping
/// and linear-solver controls, the output entries, and the REV solver's controls (all of
/// `Material model/Dem rev` but the REV's size, basis grains, boundary constraint and stress
/// definition).
bool is_solver_control(const std::string& name) {
  for (const char* prefix : {"Newton/", "Load stepping/", "Linear solver/", "Output/"})
    if (name.rfind(prefix, 0) == 0)
      return true;
  const std::string rev = "Material model/Dem rev/";
  if (name.rfind(rev, 0) != 0)
    return false;
  const std::string entry = name.substr(rev.size());
  return entry != "REV size" && entry != "Basis grains" && entry != "Boundary constraint" &&
         entry != "Stress definition";
}

/// The entries that differ between the checkpointed run and this one, as "'name' was A in the
/// checkpointed run, is B now". Threads per rank do not change the results and may differ.
/// Throws std::runtime_error with the first difference that is not allowed: any, unless
/// `allow_controls`, then any that is not a solver control.
std::vector<std::string> differences(const std::string& was, const std::string& now,
                                     bool allow_controls) {
  const auto a = entries(was), b = entries(now);
  std::vector<std::string> found;
  const auto note = [&](const std::string& name, const std::string& old, const std::string& is) {
    const std::string d =
        "'" + name + "' was " + old + " in the checkpointed run, is " + is + " now";
    if (!allow_controls || !is_solver_control(name))
      throw std::runtime_error(d + (allow_controls ? " (not a solver control)" : ""));
    found.push_back(d);
  };
  for (const auto& [name, value] : b) {
    if (name.size() >= 7 && name.compare(name.size() - 7, 7, "Threads") == 0)
      continue;
    const auto it = a.find(name);
    const std::string old = it == a.end() ? "(not set)" : it->second;
    if (old != value)
      note(name, old, value);
  }
  for (const auto& [name, value] : a)
    if (!b.count(name))
      note(name, value, "not set");
  return found;
}

} // namespace

void write_fe2_checkpoint(const std::string& path, const CosseratProblem& problem,
                          const fe2::MicroscaleModel* revs, const Fe2RunRecord& record) {
  const MPI_Comm comm = problem.communicator();
  std::ostringstream nodal(std::ios::binary), points(std::ios::binary);
  const auto write_records = [](std::ostream& os, const std::vector<std::array<double, 4>>& v) {
    os.write(reinterpret_cast<const char*>(v.data()),
             static_cast<std::streamsize>(v.size() * sizeof(v[0])));
  };
  std::ostringstream step(std::ios::binary);
  write_records(nodal, problem.owned_nodal_values());
  write_records(step, problem.owned_step_increment());
  std::ostringstream released(std::ios::binary);
  write_records(released, problem.owned_released_records());
  const std::size_t n_local = revs ? revs->size() : 0;
  for (std::size_t q = 0; q < n_local; ++q) {
    const auto& x = problem.point_inputs().position[q];
    std::ostringstream state(std::ios::binary);
    revs->save_point(q, state);
    micro::binary::put(points, x[0]);
    micro::binary::put(points, x[1]);
    put_text(points, state.str());
  }
  const auto all_nodal = gather(comm, nodal.str());
  const auto all_step = gather(comm, step.str());
  const auto all_released = gather(comm, released.str());
  const auto all_points = gather(comm, points.str());
  const auto n_points = dealii::Utilities::MPI::sum<std::uint64_t>(n_local, comm);
  if (dealii::Utilities::MPI::this_mpi_process(comm) == 0)
    micro::write_checked_file(path, magic, version, [&](std::ostream& os) {
      using micro::binary::put;
      put_text(os, record.parameters);
      put(os, record.path);
      put_text(os, record.response_csv);
      put_text(os, record.newton_csv);
      put(os, static_cast<std::uint64_t>(record.pvd.size()));
      for (const auto& [t, file] : record.pvd) {
        put(os, t);
        put_text(os, file);
      }
      const auto joined = [](const std::vector<std::string>& pieces) {
        std::string all;
        for (const auto& piece : pieces)
          all += piece;
        return all;
      };
      put_text(os, joined(all_nodal));
      put(os, n_points);
      for (const auto& piece : all_points)
        os.write(piece.data(), static_cast<std::streamsize>(piece.size()));
      // The last step's increment, which the extrapolated predictor starts the next from.
      put_text(os, joined(all_step));
      put(os, problem.step_load_increment());
      // The unilateral wall supports off their wall (docs/macro.md).
      put_text(os, joined(all_released));
    });
  MPI_Barrier(comm); // the file is complete before any rank goes on (and may stop)
}

Fe2RunRecord read_fe2_checkpoint(const std::string& path, const std::string& parameters,
                                 CosseratProblem& problem, fe2::MicroscaleModel* revs,
                                 bool allow_control_changes) {
  const MPI_Comm comm = problem.communicator();
  Fe2RunRecord record;
  // Every rank reads and checks the file; a refusal is the same on every rank.
  std::istringstream is(micro::read_checked_file(path, magic, version, "FE2 checkpoint"),
                        std::ios::binary);
  const auto fail = [&](const std::string& why) {
    return std::runtime_error("cannot restart from '" + path + "': " + why);
  };
  using micro::binary::get;
  std::map<std::pair<long long, long long>, std::string> states;
  std::uint64_t n_points = 0;
  try {
    record.parameters = get_text(is, "parameters");
    record.changed_controls = differences(record.parameters, parameters, allow_control_changes);
    get(is, record.path, "load path");
    record.response_csv = get_text(is, "response table");
    record.newton_csv = get_text(is, "Newton table");
    std::uint64_t n_pvd = 0;
    get(is, n_pvd, "field index");
    for (std::uint64_t i = 0; i < n_pvd && is; ++i) {
      double t = 0;
      get(is, t, "field index");
      record.pvd.emplace_back(t, get_text(is, "field index"));
    }
    const auto records = [&](const char* what, bool every_dof = true) {
      const std::string bytes = get_text(is, what);
      if (bytes.size() % sizeof(std::array<double, 4>) != 0)
        throw std::runtime_error(std::string(what) + " records of " + std::to_string(bytes.size()) +
                                 " bytes");
      std::vector<std::array<double, 4>> values(bytes.size() / sizeof(std::array<double, 4>));
      std::memcpy(values.data(), bytes.data(), bytes.size());
      if (every_dof && values.size() != problem.n_dofs())
        throw std::runtime_error("it holds " + std::to_string(values.size()) + " " + what +
                                 " values, this mesh has " + std::to_string(problem.n_dofs()) +
                                 " DoFs");
      return values;
    };
    problem.set_nodal_values(records("solution"), record.path.load_factor);
    get(is, n_points, "REV count");
    for (std::uint64_t i = 0; i < n_points; ++i) {
      double x = 0, y = 0;
      get(is, x, "REV position");
      get(is, y, "REV position");
      states[key(x, y)] = get_text(is, "REV state");
    }
    const auto increment = records("step increment");
    double load_increment = 0;
    get(is, load_increment, "step increment");
    problem.set_step_increment(increment, load_increment);
    problem.set_released_records(records("released wall support", false));
    if (is.peek() != std::char_traits<char>::eof())
      throw std::runtime_error("trailing bytes after the released wall supports");
  } catch (const std::runtime_error& e) {
    throw fail(e.what());
  }
  const std::size_t n_local = revs ? revs->size() : 0;
  if (dealii::Utilities::MPI::sum<std::uint64_t>(n_local, comm) != n_points)
    throw fail("it holds " + std::to_string(n_points) + " REV states, this run has " +
               std::to_string(dealii::Utilities::MPI::sum<std::uint64_t>(n_local, comm)) +
               " quadrature points with REVs");
  std::string error;
  for (std::size_t q = 0; q < n_local && error.empty(); ++q) {
    const auto& x = problem.point_inputs().position[q];
    const auto it = states.find(key(x[0], x[1]));
    try {
      if (it == states.end())
        throw std::runtime_error("no state");
      std::istringstream state(it->second, std::ios::binary);
      revs->load_point(q, state);
    } catch (const std::exception& e) {
      std::ostringstream s;
      s << "REV at (" << x[0] << ", " << x[1] << ") m: " << e.what();
      error = s.str();
    }
  }
  // Agreed: if one rank cannot restore its REVs, every rank stops.
  const int failed = dealii::Utilities::MPI::max(error.empty() ? 0 : 1, comm);
  if (failed)
    throw fail(error.empty() ? "an REV state on another rank does not fit" : error);
  return record;
}

} // namespace cosmic::macro
