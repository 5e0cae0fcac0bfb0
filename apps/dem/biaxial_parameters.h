#pragma once
/// @file biaxial_parameters.h
/// The .prm interface of the pure-DEM biaxial app: declares every entry (with range, units and
/// meaning), parses a file, and checks what a pattern cannot (strict positivity, E/p, the time
/// step against the stability bound), naming the offending entry.

#include "biaxial_run.h"
#include "parameter_file.h"

#include <cosmic/micro/biaxial.h>
#include <deal.II/base/parameter_handler.h>
#include <stdexcept>
#include <string>

namespace cosmic::apps {

void declare_biaxial_parameters(dealii::ParameterHandler& prm);

/// Reads the entries into the structs; throws InputError for values out of range.
void parse_biaxial_parameters(dealii::ParameterHandler& prm, micro::BiaxialParameters& p,
                              BiaxialRunOptions& run);

/// Checks that need the built packing: the time step against the stability bound.
void check_biaxial_test(const micro::BiaxialTest& test);

/// The parameters of the dem_biaxial run in folder `dir` (its parameters.prm), with one thread.
micro::BiaxialParameters read_biaxial_run(const std::string& dir);

} // namespace cosmic::apps
