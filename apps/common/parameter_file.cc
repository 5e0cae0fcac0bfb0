#include "parameter_file.h"

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <vector>

namespace cosmic::apps {

namespace {

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos)
    return "";
  return s.substr(b, s.find_last_not_of(" \t\r") - b + 1);
}

/// "set A = 1" twice within the same subsection path: the first duplicate, as
/// "<path>/<entry>" and its two lines.
void refuse_duplicates(std::istream& in, const std::string& file) {
  std::vector<std::string> path;
  std::map<std::string, int> seen; // full entry path -> line
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    std::string t = trim(line.substr(0, line.find('#')));
    if (t.rfind("subsection ", 0) == 0) {
      path.push_back(trim(t.substr(11)));
    } else if (t == "end") {
      if (!path.empty())
        path.pop_back();
    } else if (t.rfind("set ", 0) == 0) {
      const auto eq = t.find('=');
      std::string name = trim(t.substr(4, eq == std::string::npos ? std::string::npos : eq - 4));
      // deal.II treats runs of blanks in a name as one.
      std::string collapsed;
      for (char c : name)
        if (!(c == ' ' && !collapsed.empty() && collapsed.back() == ' '))
          collapsed += c;
      std::string full;
      for (const auto& p : path)
        full += p + "/";
      full += collapsed;
      const auto [it, inserted] = seen.emplace(full, n);
      if (!inserted)
        throw InputError(full, "set twice, on lines " + std::to_string(it->second) + " and " +
                                   std::to_string(n) + " of " + file +
                                   " (the last would silently win)");
    }
  }
}

} // namespace

void read_parameter_file(dealii::ParameterHandler& prm, const std::string& file) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::exists(file, ec))
    throw InputError(file, "the parameter file does not exist");
  if (fs::is_directory(file, ec))
    throw InputError(file, "is a folder, not a parameter file");
  std::ifstream in(file);
  if (!in)
    throw InputError(file, "cannot open the parameter file");
  refuse_duplicates(in, file);
  in.clear();
  in.seekg(0);
  try {
    prm.parse_input(in, file);
  } catch (const dealii::ExceptionBase& e) {
    // deal.II's message names the file, the line and the entry; keep its essential part.
    std::ostringstream os;
    e.print_info(os);
    throw InputError(file, os.str());
  }
}

} // namespace cosmic::apps
