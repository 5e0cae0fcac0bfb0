#include "cosmic/macro/output_files.h"

#include <deal.II/base/mpi.h>
#include <fstream>
#include <regex>
#include <stdexcept>

namespace cosmic::macro {

void write_file_atomically(const std::filesystem::path& path, const std::string& content) {
  const std::filesystem::path tmp = path.string() + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out << content;
    out.close();
    if (!out)
      throw std::runtime_error("cannot write output file '" + tmp.string() + "'");
  }
  std::filesystem::rename(tmp, path);
}

namespace {
/// Whether `dir` holds anything but the run's own lock (apps/common/folder_lock.h).
bool holds_files(const std::filesystem::path& dir) {
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(dir, ec))
    if (e.path().filename() != ".cosmic-lock")
      return true;
  return false;
}
} // namespace

void prepare_output_directory(const std::string& directory, bool overwrite, MPI_Comm comm,
                              const std::vector<std::string>& own) {
  std::string error;
  if (dealii::Utilities::MPI::this_mpi_process(comm) == 0) {
    namespace fs = std::filesystem;
    std::error_code ec;
    const fs::path dir(directory);
    if (fs::exists(dir, ec) && !fs::is_directory(dir, ec))
      error = "output path '" + directory + "' exists and is not a folder";
    else if (fs::exists(dir, ec) && holds_files(dir) && !overwrite)
      error = "output folder '" + directory +
              "' exists and is not empty; refusing to overwrite earlier results (set "
              "Output/Overwrite = true, pass --overwrite, or choose another folder)";
    else if (!fs::create_directories(dir, ec) && ec)
      error = "cannot create output folder '" + directory + "': " + ec.message();
    else if (overwrite && !own.empty()) {
      std::vector<std::regex> patterns;
      for (const auto& o : own)
        patterns.emplace_back(o + R"((\.tmp(-[0-9]+)?)?)"); // and temporaries of atomic writes
      std::vector<fs::path> old;
      for (const auto& e : fs::directory_iterator(dir, ec))
        if (e.is_regular_file())
          for (const auto& r : patterns)
            if (std::regex_match(e.path().filename().string(), r)) {
              old.push_back(e.path());
              break;
            }
      for (const auto& f : old)
        if (!fs::remove(f, ec) && ec)
          error = "cannot remove the earlier result '" + f.string() + "': " + ec.message();
    }
  }
  error = dealii::Utilities::MPI::broadcast(comm, error, 0);
  if (!error.empty())
    throw std::runtime_error(error);
}

} // namespace cosmic::macro
