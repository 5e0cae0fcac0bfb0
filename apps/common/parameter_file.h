#pragma once
/// @file parameter_file.h
/// The one way the apps read a .prm file, and their one input-error type.
#include <deal.II/base/parameter_handler.h>
#include <stdexcept>
#include <string>

namespace cosmic::apps {

/// A bad input entry: `entry` is its path in the .prm, e.g. "Contact/Normal stiffness", or the
/// file when the file itself is at fault. The message reads "input entry '<entry>': <why>".
class InputError : public std::runtime_error {
public:
  InputError(const std::string& entry, const std::string& message)
      : std::runtime_error("input entry '" + entry + "': " + message), entry(entry) {}
  std::string entry;
};

/// Reads `file` into `prm`. Throws InputError naming the file if it is missing or a folder,
/// naming the lines if an entry is set twice in one subsection (deal.II would keep the last
/// silently), and with deal.II's message (file, line, entry) for an unknown entry or a value
/// outside its pattern.
void read_parameter_file(dealii::ParameterHandler& prm, const std::string& file);

} // namespace cosmic::apps
