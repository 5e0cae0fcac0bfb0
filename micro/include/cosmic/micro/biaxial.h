#pragma once
/// @file biaxial.h
/// The biaxial test of the seed paper (section 6.2) as a state machine over a DEM sample:
/// a Voronoi packing in a rigid box; stage 1 isotropic consolidation (all four walls under the
/// confining pressure p) until the sample is at rest; stage 2 strain-controlled compression
/// (platens approach each other at constant speed, side walls keep p) to a final axial strain.
///
/// Strains are measured from the consolidated box, compression negative:
/// eps11 = (W - W0)/W0, eps22 = (H - H0)/H0, eps_v = (W H - W0 H0)/(W0 H0) (exact area change).
/// Stresses from the wall forces, compression negative: T11 = -(F_left + F_right)/(2 H),
/// T22 = -(F_bottom + F_top)/(2 W).

#include <cosmic/micro/sample.h>
#include <cosmic/micro/snapshot.h>
#include <cstdint>
#include <iosfwd>
#include <string>

namespace cosmic::micro {

struct BiaxialParameters {
  static ContactParameters default_contact() {
    ContactParameters c;
    c.normal.stiffness = 1e8;
    c.normal.damping_ratio = 0.3;
    return c;
  }

  // specimen
  double width = 0.04;          ///< initial box width W [m]
  double height_to_width = 2.0; ///< H / W [-]
  int grains = 2500;            ///< target number of grains
  double disorder = 0.6;        ///< lattice perturbation of the Voronoi seeds, 0..1 [-]
  std::uint64_t seed = 1;       ///< random seed of the packing
  double density = 2650;        ///< grain density [kg/m^3]
  // contact law and loading
  ContactParameters contact = default_contact(); ///< E = 1e8 Pa (E/p = 1000), zeta = 0.3
  double pressure = 1e5;                         ///< confining pressure p [Pa]
  double inertial_number = 2.5e-4; ///< I = eps_rate d sqrt(rho/p) of the compression [-]
  double final_strain = 0.10;      ///< axial compression to reach, |eps22| [-]
  // consolidation
  double consolidation_inertial_number = 1e-3;    ///< bounds the servo speed of consolidation
  double consolidation_unbalanced_force = 1e-3;   ///< stop when the unbalanced force ratio is below
  double consolidation_kinetic_energy = 1e-7;     ///< ... and KE / (p * box area) is below
  double consolidation_pressure_tolerance = 0.01; ///< ... and every wall is within this of p
  std::int64_t consolidation_max_steps = 200000;
  // numerics
  IntegratorType integrator = IntegratorType::gear5;
  double time_step = 0;             ///< dt [s]; 0: time_step_fraction * stability bound
  double time_step_fraction = 0.25; ///< of the bound 0.1 pi sqrt(m_min / E), when dt = 0
  double skin = 0.1;                ///< neighbour-list skin in mean grain diameters [-]
  int threads = 2;
  double servo_gain = 0.02;          ///< pressure-wall servo: proportional gain (walls.h)
  double servo_integral_steps = 200; ///< pressure-wall servo: integral time in steps (walls.h)
  double max_overlap_ratio = 0.2;    ///< blow-up limit: overlap area / smaller grain area

  /// Physics and numerics that determine the results, as text (excludes threads and I/O).
  std::string fingerprint() const;
};

/// 64-bit FNV-1a hash. fnv1a64(parameters.fingerprint()) is the run id of the snapshots of a
/// biaxial run (ContactNetworkSnapshot::run_id).
std::uint64_t fnv1a64(const std::string& text);

/// One row of the macroscopic response.
struct BiaxialResponse {
  std::int64_t step = 0;
  double time = 0; ///< since the start of the stage [s]
  double eps11 = 0, eps22 = 0, eps_v = 0;
  double T11 = 0, T22 = 0;   ///< [Pa]
  double kinetic_energy = 0; ///< [J/m]
  double coordination = 0;
  double max_overlap_ratio = 0;
  double unbalanced_force = 0;
};

class BiaxialTest {
public:
  enum class Stage : int { consolidation = 0, compression = 1, done = 2 };

  /// Builds the packing and the sample (throws std::invalid_argument on bad parameters).
  explicit BiaxialTest(const BiaxialParameters& p);
  /// Throws std::invalid_argument if the time step exceeds the stability bound (a run driver
  /// calls it before the first step; an app may check first to name its own input entry).
  void check() const;

  /// Advances one time step, switching stages when their criteria are met.
  void advance();
  Stage stage() const { return stage_; }
  BiaxialResponse response() const;
  /// eps22 alone, without the pass over all contacts that response() makes.
  double axial_strain() const { return (sample_.walls().height() - H0_) / H0_; }
  /// Whether consolidation has converged at the current state (evaluated every step of it).
  bool consolidated() const;

  Sample& sample() { return sample_; }
  const Sample& sample() const { return sample_; }
  const BiaxialParameters& parameters() const { return params_; }
  double mean_diameter() const { return d_mean_; }
  double compression_strain_rate() const;
  std::int64_t stage_start_step() const { return stage_start_step_; }

  void save(std::ostream& os) const;
  /// Restores a saved test; the parameters must have the same fingerprint.
  void load(std::istream& is);

private:
  void start_compression();

  BiaxialParameters params_;
  Sample sample_;
  Stage stage_ = Stage::consolidation;
  double d_mean_ = 0;
  double W0_ = 0, H0_ = 0; ///< box at the start of the current stage
  double t0_ = 0;          ///< time at the start of the current stage
  std::int64_t stage_start_step_ = 0;
};

/// A specimen of `p` consolidated to the confining pressure, then held with fixed walls for
/// `hold_steps` steps so that the grains settle further: a source state for REVs (the REV
/// material point of coupling/, tests, benchmarks).
Sample relaxed_specimen(const BiaxialParameters& p, int hold_steps = 2000);

/// The grains of a biaxial snapshot (its world polygons, at rest) as a sample with the contact
/// law, density, integrator and time step of `p`, and fixed walls where the snapshot had them
/// if `walls`: a source state for REVs cut from a run. Grain g of the sample is grain g of the
/// snapshot (its centre is the polygon's centroid, its rotation 0). Contacts are evaluated.
Sample sample_from_snapshot(const BiaxialParameters& p, const ContactNetworkSnapshot& s,
                            bool walls);

/// The grain whose centre is nearest to the mean of all centres (the lowest id on ties).
int central_grain(const Sample& s);

} // namespace cosmic::micro
