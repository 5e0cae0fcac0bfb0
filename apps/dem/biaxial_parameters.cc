#include "biaxial_parameters.h"

#include <deal.II/base/patterns.h>
#include <fstream>
#include <sstream>

namespace cosmic::apps {

using dealii::ParameterHandler;
namespace Patterns = dealii::Patterns;

void declare_biaxial_parameters(ParameterHandler& prm) {
  const micro::BiaxialParameters d;
  const BiaxialRunOptions r;
  auto num = [](double v) {
    std::ostringstream os;
    os.precision(12);
    os << v;
    return os.str();
  };
  prm.enter_subsection("Specimen");
  prm.declare_entry("Width", num(d.width), Patterns::Double(), "Initial box width W [m], > 0.");
  prm.declare_entry("Height to width ratio", num(d.height_to_width), Patterns::Double(),
                    "Box height / width [-], > 0 (the seed uses 2).");
  prm.declare_entry("Number of grains", std::to_string(d.grains), Patterns::Integer(),
                    "Target number of Voronoi grains, >= 50 (the result is within a few %).");
  prm.declare_entry("Disorder", num(d.disorder), Patterns::Double(),
                    "Perturbation of the hexagonal seed lattice, 0..1 [-]: 0 gives regular "
                    "hexagons, larger values a wider size distribution.");
  prm.declare_entry("Random seed", std::to_string(d.seed), Patterns::Integer(0),
                    "Seed of the packing's random numbers.");
  prm.declare_entry("Density", num(d.density), Patterns::Double(), "Grain density [kg/m^3], > 0.");
  prm.leave_subsection();

  prm.enter_subsection("Contact");
  prm.declare_entry("Normal stiffness", num(d.contact.normal.stiffness), Patterns::Double(),
                    "E of the area law |f_n| = E A / l_c [Pa], > 0; keep E / p >= 1000.");
  prm.declare_entry("Damping ratio", num(d.contact.normal.damping_ratio), Patterns::Double(),
                    "Normal viscous damping as a fraction of critical for a flat contact, "
                    "0 <= zeta < 1 [-].");
  prm.declare_entry("Characteristic length", "harmonic diameter",
                    Patterns::Selection("harmonic diameter|harmonic radius"),
                    "l_c = 4 r_i r_j / (r_i + r_j) (harmonic diameter) or 2 r_i r_j / (r_i + r_j) "
                    "(harmonic radius), r the equal-area radius; walls use the limit r_j -> inf.");
  prm.declare_entry("Tangential force", d.contact.tangential.enabled ? "true" : "false",
                    Patterns::Bool(),
                    "Cundall-Strack tangential spring with a Coulomb limit (off in the seed).");
  prm.declare_entry("Tangential stiffness ratio", num(d.contact.tangential.stiffness_ratio),
                    Patterns::Double(), "k_t / k_n [-], >= 0.");
  prm.declare_entry("Friction coefficient", num(d.contact.tangential.friction), Patterns::Double(),
                    "Coulomb friction mu [-], >= 0.");
  prm.leave_subsection();

  prm.enter_subsection("Loading");
  prm.declare_entry(
      "Confining pressure", num(d.pressure), Patterns::Double(),
      "Pressure p on the side walls (and on all walls during consolidation) [Pa], > 0.");
  prm.declare_entry("Inertial number", num(d.inertial_number), Patterns::Double(),
                    "I = eps_rate d sqrt(rho / p) of the compression, 0 < I <= 1e-3 [-]: sets the "
                    "platen speed.");
  prm.declare_entry("Final axial strain", num(d.final_strain), Patterns::Double(),
                    "|eps22| at which the compression ends, 0 < . < 0.5 [-].");
  prm.leave_subsection();

  prm.enter_subsection("Consolidation");
  prm.declare_entry("Inertial number", num(d.consolidation_inertial_number), Patterns::Double(),
                    "Bounds the wall speed of the isotropic consolidation, > 0 [-].");
  prm.declare_entry("Unbalanced force tolerance", num(d.consolidation_unbalanced_force),
                    Patterns::Double(), "Mean |net force| / mean |contact force| to reach, > 0.");
  prm.declare_entry("Kinetic energy tolerance", num(d.consolidation_kinetic_energy),
                    Patterns::Double(), "Kinetic energy / (p * box area) to reach, > 0.");
  prm.declare_entry("Pressure tolerance", num(d.consolidation_pressure_tolerance),
                    Patterns::Double(), "Relative deviation of every wall pressure from p, > 0.");
  prm.declare_entry("Maximum steps", std::to_string(d.consolidation_max_steps), Patterns::Integer(),
                    "Steps after which an unconverged consolidation is an error, >= 1.");
  prm.leave_subsection();

  prm.enter_subsection("Numerics");
  prm.declare_entry("Integrator", "gear5", Patterns::Selection("gear5|verlet"),
                    "5th-order Gear predictor-corrector or velocity Verlet.");
  prm.declare_entry("Time step", num(d.time_step), Patterns::Double(),
                    "dt [s]; 0 chooses 'Time step fraction' times the bound 0.1 pi sqrt(m_min/E). "
                    "A value above the bound is refused.");
  prm.declare_entry("Time step fraction", num(d.time_step_fraction), Patterns::Double(),
                    "Fraction of the bound used when 'Time step' = 0, 0 < . <= 1 [-]. Gear is "
                    "unstable in dense packings above about 0.4.");
  prm.declare_entry("Neighbour skin", num(d.skin), Patterns::Double(),
                    "Verlet-list skin in mean grain diameters, > 0 [-].");
  prm.declare_entry("Threads", std::to_string(d.threads), Patterns::Integer(),
                    "Threads of the force loop, >= 1 (results do not depend on it).");
  prm.declare_entry("Servo gain", num(d.servo_gain), Patterns::Double(),
                    "Proportional gain of the pressure-wall servo, 0 < . <= 0.1 [-].");
  prm.declare_entry("Servo integral steps", num(d.servo_integral_steps), Patterns::Double(),
                    "Integral time of the pressure-wall servo in steps, 0 (off) or >= 1.");
  prm.declare_entry("Maximum overlap ratio", num(d.max_overlap_ratio), Patterns::Double(),
                    "Blow-up: stop when an overlap exceeds this fraction of a grain's area, > 0.");
  prm.leave_subsection();

  prm.enter_subsection("Output");
  prm.declare_entry(
      "Directory", r.output_directory, Patterns::Anything(),
      "Output folder; a folder holding results is not overwritten (see --overwrite).");
  prm.declare_entry("Response interval", std::to_string(r.response_interval), Patterns::Integer(),
                    "Steps between rows of response.csv, >= 1.");
  prm.declare_entry("Snapshot strain interval", num(r.snapshot_strain_interval), Patterns::Double(),
                    "|eps22| between snapshots (binary contact network + ParaView), > 0.");
  prm.declare_entry("Checkpoint interval", std::to_string(r.checkpoint_interval),
                    Patterns::Integer(), "Steps between checkpoints, 0 (only on a stop) or >= 1.");
  prm.declare_entry("Progress interval", num(r.progress_interval), Patterns::Double(),
                    "Seconds between progress lines, > 0.");
  prm.leave_subsection();
}

namespace {

/// Reads entries of one subsection and checks ranges, naming "Section/Entry" on failure.
class Reader {
public:
  Reader(ParameterHandler& prm, const std::string& section) : prm_(prm), section_(section) {
    prm_.enter_subsection(section);
  }
  ~Reader() { prm_.leave_subsection(); }
  std::string name(const std::string& e) const { return section_ + "/" + e; }
  double positive(const std::string& e) {
    const double v = prm_.get_double(e);
    if (!(v > 0))
      throw InputError(name(e), "must be > 0, got " + prm_.get(e));
    return v;
  }
  double non_negative(const std::string& e) {
    const double v = prm_.get_double(e);
    if (!(v >= 0))
      throw InputError(name(e), "must be >= 0, got " + prm_.get(e));
    return v;
  }
  double in_range(const std::string& e, double lo, double hi, bool lo_open, bool hi_open) {
    const double v = prm_.get_double(e);
    const bool ok = (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi);
    if (!ok) {
      std::ostringstream os;
      os << "must be in " << (lo_open ? "(" : "[") << lo << ", " << hi << (hi_open ? ")" : "]")
         << ", got " << prm_.get(e);
      throw InputError(name(e), os.str());
    }
    return v;
  }
  long at_least(const std::string& e, long lo) {
    const long v = prm_.get_integer(e);
    if (v < lo)
      throw InputError(name(e), "must be >= " + std::to_string(lo) + ", got " + prm_.get(e));
    return v;
  }
  ParameterHandler& prm() { return prm_; }

private:
  ParameterHandler& prm_;
  std::string section_;
};

} // namespace

void parse_biaxial_parameters(ParameterHandler& prm, micro::BiaxialParameters& p,
                              BiaxialRunOptions& run) {
  {
    Reader r(prm, "Specimen");
    p.width = r.positive("Width");
    p.height_to_width = r.positive("Height to width ratio");
    // Fewer grains make a specimen a few grains wide, without a bulk (a "peak" of 3 grains).
    p.grains = static_cast<int>(r.at_least("Number of grains", 50));
    p.disorder = r.in_range("Disorder", 0, 1, false, false);
    p.seed = static_cast<std::uint64_t>(r.prm().get_integer("Random seed"));
    p.density = r.positive("Density");
  }
  {
    Reader r(prm, "Contact");
    p.contact.normal.stiffness = r.positive("Normal stiffness");
    p.contact.normal.damping_ratio = r.in_range("Damping ratio", 0, 1, false, true);
    p.contact.normal.length = r.prm().get("Characteristic length") == "harmonic radius"
                                  ? micro::CharacteristicLength::harmonic_radius
                                  : micro::CharacteristicLength::harmonic_diameter;
    p.contact.tangential.enabled = r.prm().get_bool("Tangential force");
    p.contact.tangential.stiffness_ratio = r.non_negative("Tangential stiffness ratio");
    p.contact.tangential.friction = r.non_negative("Friction coefficient");
  }
  {
    Reader r(prm, "Loading");
    p.pressure = r.positive("Confining pressure");
    p.inertial_number = r.in_range("Inertial number", 0, 1e-3, true, false);
    p.final_strain = r.in_range("Final axial strain", 0, 0.5, true, true);
  }
  if (p.contact.normal.stiffness < 1000 * p.pressure)
    throw InputError("Contact/Normal stiffness",
                     "E / p = " + std::to_string(p.contact.normal.stiffness / p.pressure) +
                         " is below 1000: overlaps would not stay small (raise E or lower "
                         "'Loading/Confining pressure')");
  {
    Reader r(prm, "Consolidation");
    p.consolidation_inertial_number = r.positive("Inertial number");
    p.consolidation_unbalanced_force = r.positive("Unbalanced force tolerance");
    p.consolidation_kinetic_energy = r.positive("Kinetic energy tolerance");
    p.consolidation_pressure_tolerance = r.positive("Pressure tolerance");
    p.consolidation_max_steps = r.at_least("Maximum steps", 1);
  }
  {
    Reader r(prm, "Numerics");
    p.integrator = r.prm().get("Integrator") == "verlet" ? micro::IntegratorType::verlet
                                                         : micro::IntegratorType::gear5;
    p.time_step = r.non_negative("Time step");
    p.time_step_fraction = r.in_range("Time step fraction", 0, 1, true, false);
    p.skin = r.positive("Neighbour skin");
    p.threads = static_cast<int>(r.at_least("Threads", 1));
    p.servo_gain = r.in_range("Servo gain", 0, 0.1, true, false);
    p.servo_integral_steps = r.non_negative("Servo integral steps");
    if (p.servo_integral_steps > 0 && p.servo_integral_steps < 1)
      throw InputError(r.name("Servo integral steps"), "must be 0 (off) or >= 1");
    p.max_overlap_ratio = r.positive("Maximum overlap ratio");
  }
  {
    Reader r(prm, "Output");
    run.output_directory = r.prm().get("Directory");
    if (run.output_directory.empty())
      throw InputError(r.name("Directory"), "must not be empty");
    run.response_interval = r.at_least("Response interval", 1);
    run.snapshot_strain_interval = r.positive("Snapshot strain interval");
    run.checkpoint_interval = r.at_least("Checkpoint interval", 0);
    run.progress_interval = r.positive("Progress interval");
  }
}

void check_biaxial_test(const micro::BiaxialTest& test) {
  const double dt = test.sample().parameters().time_step;
  const double bound = test.sample().time_step_bound();
  if (dt > bound) {
    std::ostringstream os;
    os << dt << " s is above the stability bound 0.1 pi sqrt(m_min / E) = " << bound
       << " s of this packing (smallest grain mass "
       << bound * bound / (0.01 * M_PI * M_PI) * test.parameters().contact.normal.stiffness
       << " kg/m); use at most " << bound << " s, or 0 for the automatic choice";
    throw InputError("Numerics/Time step", os.str());
  }
}

} // namespace cosmic::apps

namespace cosmic::apps {

micro::BiaxialParameters read_biaxial_run(const std::string& dir) {
  ParameterHandler prm;
  declare_biaxial_parameters(prm);
  read_parameter_file(prm, dir + "/parameters.prm");
  micro::BiaxialParameters p;
  BiaxialRunOptions run;
  parse_biaxial_parameters(prm, p, run);
  p.threads = 1;
  return p;
}

} // namespace cosmic::apps
