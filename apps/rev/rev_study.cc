// rev_study: the REV study of Ehlers et al. (2003), section 6.3, on a biaxial output folder.
//
//   rev_study [file.prm] [--input DIR] [--output DIR] [--overwrite] [--threads N]
//   rev_study --print-parameters      (the default .prm, documented)
//
// Without a file the declared defaults are used (they equal apps/rev/rev_study.prm).
// Exit status: 0 done, 1 bad input or error (the message names the entry or the file).
#include "../dem/biaxial_parameters.h"
#include "cli.h"
#include "folder_lock.h"
#include "options.h"
#include "rev_study_driver.h"

#include <deal.II/base/parameter_handler.h>
#include <iostream>
#include <sstream>

namespace {

using dealii::ParameterHandler;
namespace Patterns = dealii::Patterns;

void declare(ParameterHandler& prm) {
  const cosmic::apps::RevStudyOptions d;
  prm.enter_subsection("Input");
  prm.declare_entry("Directory", "output/dem_biaxial", Patterns::Anything(),
                    "Output folder of a dem_biaxial run (response.csv, snapshots/).");
  prm.leave_subsection();
  prm.enter_subsection("REV");
  prm.declare_entry("Sizes", "5, 19", Patterns::List(Patterns::Integer(1)),
                    "REV diameters in mean equal-area grain diameters (REV_n), a list.");
  prm.declare_entry("Number of basis particles", std::to_string(d.basis_count), Patterns::Integer(),
                    "Target number of basis particles, >= 1.");
  prm.declare_entry("Wall margin", "2", Patterns::Double(),
                    "Basis particles at least this far from every wall [mean diameters], >= 0.");
  prm.declare_entry("Threads", "1", Patterns::Integer(), "OpenMP threads, >= 1.");
  prm.leave_subsection();
  prm.enter_subsection("Band");
  prm.declare_entry("Inside grain", "-1", Patterns::Integer(-1),
                    "Grain id of the basis particle inside the first band; -1: the basis "
                    "particle with the largest accumulated rotation after the first stress drop.");
  prm.declare_entry("Outside grain", "-1", Patterns::Integer(-1),
                    "Grain id of the basis particle outside the band; -1: smallest rotation.");
  prm.declare_entry("Stress drop fraction", "0.15", Patterns::Double(),
                    "The first band forms where |T22| falls below (1 - this) times its peak, "
                    "0 < . < 1 [-].");
  prm.declare_entry("Rotation window", "0.01", Patterns::Double(),
                    "|eps22| span after the peak over which grain rotations accumulate, > 0 [-].");
  prm.declare_entry("Smoothing radius", "2", Patterns::Double(),
                    "Neighbourhood of the rotation measure [mean diameters], > 0.");
  prm.leave_subsection();
  prm.enter_subsection("Output");
  prm.declare_entry("Directory", "output/rev_study", Patterns::Anything(), "Output folder.");
  prm.declare_entry("Overwrite", "false", Patterns::Bool(),
                    "Allow writing into a folder that already holds files.");
  prm.declare_entry("ParaView", "true", Patterns::Bool(),
                    "Write rev_<n>.pvd and vtu/ point data on the basis particles.");
  prm.leave_subsection();
}

void parse(ParameterHandler& prm, cosmic::apps::RevStudyOptions& o) {
  using cosmic::apps::InputError;
  prm.enter_subsection("Input");
  o.input_directory = prm.get("Directory");
  prm.leave_subsection();
  prm.enter_subsection("REV");
  o.sizes.clear();
  {
    std::stringstream ss(prm.get("Sizes"));
    std::string item;
    while (std::getline(ss, item, ','))
      o.sizes.push_back(std::stoi(item));
  }
  if (o.sizes.empty())
    throw InputError("REV/Sizes", "give at least one size");
  for (std::size_t i = 0; i < o.sizes.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (o.sizes[i] == o.sizes[j])
        throw InputError("REV/Sizes", "size " + std::to_string(o.sizes[i]) + " is given twice");
  o.basis_count = prm.get_integer("Number of basis particles");
  if (o.basis_count < 1)
    throw InputError("REV/Number of basis particles", "must be >= 1");
  o.wall_margin = prm.get_double("Wall margin");
  if (!(o.wall_margin >= 0))
    throw InputError("REV/Wall margin", "must be >= 0");
  o.threads = prm.get_integer("Threads");
  if (o.threads < 1)
    throw InputError("REV/Threads", "must be >= 1");
  prm.leave_subsection();
  prm.enter_subsection("Band");
  o.inside_grain = prm.get_integer("Inside grain");
  o.outside_grain = prm.get_integer("Outside grain");
  o.stress_drop_fraction = prm.get_double("Stress drop fraction");
  if (!(o.stress_drop_fraction > 0 && o.stress_drop_fraction < 1))
    throw InputError("Band/Stress drop fraction", "must be in (0, 1)");
  o.rotation_window = prm.get_double("Rotation window");
  if (!(o.rotation_window > 0))
    throw InputError("Band/Rotation window", "must be > 0");
  o.smoothing_radius = prm.get_double("Smoothing radius");
  if (!(o.smoothing_radius > 0))
    throw InputError("Band/Smoothing radius", "must be > 0");
  prm.leave_subsection();
  prm.enter_subsection("Output");
  o.output_directory = prm.get("Directory");
  o.overwrite = prm.get_bool("Overwrite");
  o.write_vtu = prm.get_bool("ParaView");
  prm.leave_subsection();
}

} // namespace

int main(int argc, char** argv) {
  using namespace cosmic;
  try {
    std::string file, input, output;
    bool overwrite = false, print = false;
    long threads = 0;
    apps::Options options("rev_study");
    options.positional("file.prm", &file, "parameter file (default: the built-in defaults)")
        .text("--input", &input, "the dem_biaxial output folder to study", "DIR")
        .text("--output", &output, "the output folder", "DIR")
        .flag("--overwrite", &overwrite, "write into a folder that holds files")
        .integer("--threads", &threads, 1, "OpenMP threads")
        .flag("--print-parameters", &print, "print the documented parameters and exit");
    if (!options.parse(argc, argv))
      return 0;
    ParameterHandler prm;
    declare(prm);
    if (print) {
      prm.print_parameters(std::cout, ParameterHandler::PRM);
      return 0;
    }
    if (!file.empty())
      apps::read_parameter_file(prm, file);
    apps::RevStudyOptions o;
    parse(prm, o);
    if (!input.empty())
      o.input_directory = input;
    if (!output.empty())
      o.output_directory = output;
    if (overwrite)
      o.overwrite = true;
    if (threads > 0)
      o.threads = static_cast<int>(threads);
    const apps::FolderLock lock(o.output_directory, "rev_study");
    apps::run_rev_study(o);
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << '\n';
    return 1;
  }
}
