#pragma once
/// @file rev_study_options.h
/// Pieces shared by the REV path studies (rev_constraint_study, rev_shear_study): the list of
/// REV sizes and of boundary constraints, the fallback options, the REV parameters they set,
/// and the consolidated specimen with the basis grains the REVs are cut around.

#include "../dem/biaxial_parameters.h"
#include "cli.h"
#include "options.h"

#include <algorithm>
#include <cosmic/coupling/basis_particles.h>
#include <cosmic/coupling/rev_material_point.h>
#include <cosmic/micro/snapshot_io.h>
#include <filesystem>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace cosmic::apps {

/// "5,9,19" -> {5, 9, 19}; each at least 3, none twice.
inline std::vector<long> parse_rev_sizes(const std::string& list) {
  std::vector<long> sizes;
  std::stringstream s(list);
  for (std::string f; std::getline(s, f, ',');) {
    const auto v = integer_option("--sizes", f, 3);
    if (!v)
      throw std::invalid_argument("--sizes: '" + list + "'");
    if (std::find(sizes.begin(), sizes.end(), *v) != sizes.end())
      throw std::invalid_argument("--sizes: " + f + " is listed twice");
    sizes.push_back(*v);
  }
  return sizes;
}

/// A boundary constraint of the command line: its letter and the REV's constraint.
struct RevConstraintChoice {
  const char* label;
  coupling::RevBoundary boundary;
};

/// "D,P,T" (any of them, in that order) -> the constraints; UsageError otherwise.
inline std::vector<RevConstraintChoice> parse_rev_constraints(const std::string& list) {
  static const RevConstraintChoice all[] = {{"D", coupling::RevBoundary::affine},
                                            {"P", coupling::RevBoundary::periodic},
                                            {"T", coupling::RevBoundary::minimal}};
  std::vector<RevConstraintChoice> out;
  for (const auto& c : all)
    if (("," + list + ",").find(std::string(",") + c.label + ",") != std::string::npos)
      out.push_back(c);
  if (out.empty() || list.find_first_not_of("DPT,") != std::string::npos)
    throw UsageError("--constraints lists D, P and/or T, not '" + list + "'");
  return out;
}

/// The REV parameters of the studies: the rim-half average (the FE2 default), the constraint,
/// and the fallback relaxation ("continuation" or "descent") with its quasi-static tolerance.
inline coupling::RevMaterialParameters study_rev_parameters(coupling::RevBoundary boundary,
                                                            const std::string& relaxation,
                                                            double quasi_static) {
  coupling::RevMaterialParameters params;
  params.stress = coupling::RevStressDefinition::rim_half;
  params.boundary = boundary;
  params.relaxation = relaxation == "descent" ? coupling::RevRelaxation::descent
                                              : coupling::RevRelaxation::continuation;
  params.quasi_static_tolerance = quasi_static;
  return params;
}

/// --relaxation and --quasi-static: UsageError unless "continuation" or "descent", and a
/// number >= 0; returns the tolerance.
inline double parse_fallback_options(const std::string& relaxation, const std::string& quasi) {
  if (relaxation != "continuation" && relaxation != "descent")
    throw UsageError("--relaxation is continuation or descent, not '" + relaxation + "'");
  const auto t = parse_number(quasi);
  if (!t || !(*t >= 0))
    throw UsageError("--quasi-static needs a tolerance >= 0, got '" + quasi + "'");
  return *t;
}

/// The command line of a path study: the options every one has, with their defaults (the
/// study's own in the constructor), and their values checked by parse().
struct PathStudyOptions {
  PathStudyOptions(std::string sizes_, std::string constraints_, std::string relaxation_,
                   std::string quasi_, std::string final_)
      : sizes(std::move(sizes_)), constraints(std::move(constraints_)),
        relaxation(std::move(relaxation_)), quasi(std::move(quasi_)),
        final_text(std::move(final_)) {}

  std::string input = "output/dem_biaxial", output, sizes, constraints, relaxation, quasi,
              final_text;
  long count = 12, increments = 100, threads = 2;
  std::vector<RevConstraintChoice> kinds; ///< after parse()
  double quasi_static = 0;                ///< after parse()
  double final_value = 0;                 ///< --final, after parse()

  /// Registers --input, --sizes, --constraints, --count, --final (help `final_help`),
  /// --increments, --relaxation, --quasi-static, --output (default `table` beside the input)
  /// and --threads.
  void add_to(Options& o, const std::string& final_help, const std::string& final_metavar,
              const std::string& table) {
    o.text("--input", &input, "the dem_biaxial output folder", "DIR")
        .text("--sizes", &sizes, "REV sizes, comma-separated", sizes)
        .text("--constraints", &constraints, "of D, P and T, comma-separated", constraints)
        .integer("--count", &count, 1, "REVs per size")
        .text("--final", &final_text, final_help, final_metavar)
        .integer("--increments", &increments, 1, "increments of the path")
        .text("--relaxation", &relaxation, "the REVs' fallback relaxation", "continuation|descent")
        .text("--quasi-static", &quasi, "the REVs' quasi-static tolerance (0: off)", "TOL")
        .text("--output", &output, "the table (default: " + table + " beside the input)", "FILE")
        .integer("--threads", &threads, 1, "OpenMP threads");
    table_ = table;
  }
  /// Parses the command line: false after --help. Checks --final against (0, final_max] (or
  /// (0, final_max) if not `final_max_included`; `what`: "a strain", "a shear"), the constraints
  /// and the fallback options (UsageError), and sets the default table.
  bool parse(Options& options, int argc, char** argv, double final_max, bool final_max_included,
             const std::string& what) {
    if (!options.parse(argc, argv))
      return false;
    const auto x = parse_number(final_text);
    final_value = x.value_or(0.0);
    const bool below = final_max_included ? final_value <= final_max : final_value < final_max;
    if (!x || !(final_value > 0 && below)) {
      std::ostringstream range;
      range << "(0, " << final_max << (final_max_included ? "]" : ")");
      throw UsageError("--final needs " + what + " in " + range.str() + ", got '" + final_text +
                       "'");
    }
    quasi_static = parse_fallback_options(relaxation, quasi);
    kinds = parse_rev_constraints(constraints);
    if (output.empty())
      output = (std::filesystem::path(input).parent_path() / table_).string();
    return true;
  }

private:
  std::string table_;
};

/// The consolidated specimen of a dem_biaxial run folder: its parameters, its snapshot 0, the
/// sample rebuilt from it, and the mean equal-area grain diameter.
struct StudySpecimen {
  micro::BiaxialParameters parameters;
  micro::ContactNetworkSnapshot reference;
  micro::Sample sample;
  double diameter = 0;

  explicit StudySpecimen(const std::string& dir)
      : parameters(read_biaxial_run(dir)),
        reference(micro::read_snapshot(dir + "/snapshots/snapshot_0000.bin")),
        sample(micro::sample_from_snapshot(parameters, reference, true)),
        diameter(sample.mean_equal_area_diameter()) {}

  /// The REV radius of REV_n, and about `count` basis grains spread over the specimen at least
  /// that radius (and half a grain) from every wall; std::runtime_error if there is none.
  double radius(long n) const { return 0.5 * static_cast<double>(n) * diameter; }
  std::vector<int> basis(long n, long count) const {
    const auto b =
        coupling::select_basis_particles(reference.centre, reference.wall_position,
                                         static_cast<int>(count), radius(n) + 0.5 * diameter);
    if (b.empty())
      throw std::runtime_error("no grain lies a REV_" + std::to_string(n) +
                               " radius from every wall");
    return b;
  }
};

} // namespace cosmic::apps
