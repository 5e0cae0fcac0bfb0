#pragma once
/// @file biaxial_parameters.h
/// The .prm interface of the pure-DEM biaxial app: declares every entry (with range, units and
/// meaning), parses a file, and checks what a pattern cannot (strict positivity, E/p, the time
/// step against the stability bound), naming the offending entry.

#include <cosmic/micro/biaxial.h>
#include <cosmic/micro/biaxial_run.h>
#include <deal.II/base/parameter_handler.h>
#include <stdexcept>
#include <string>

namespace cosmic::apps {

/// A bad input entry: `entry` is its path in the .prm, e.g. "Contact/Normal stiffness".
class InputError : public std::runtime_error {
public:
  InputError(const std::string& entry, const std::string& message)
      : std::runtime_error("input entry '" + entry + "': " + message), entry(entry) {}
  std::string entry;
};

void declare_biaxial_parameters(dealii::ParameterHandler& prm);

/// Reads the entries into the structs; throws InputError for values out of range.
void parse_biaxial_parameters(dealii::ParameterHandler& prm, micro::BiaxialParameters& p,
                              micro::BiaxialRunOptions& run);

/// Checks that need the built packing: the time step against the stability bound.
void check_biaxial_test(const micro::BiaxialTest& test);

/// Reads `file` (throws InputError naming the file or the entry on failure).
void read_parameter_file(dealii::ParameterHandler& prm, const std::string& file);

/// The parameters of the dem_biaxial run in folder `dir` (its parameters.prm), with one thread.
micro::BiaxialParameters read_biaxial_run(const std::string& dir);

} // namespace cosmic::apps
