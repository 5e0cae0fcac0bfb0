#pragma once
/// @file sample.h
/// A DEM sample: rigid convex polygon grains, optional rigid box walls, contacts with history,
/// and the time integrator. Self-contained (no globals), cheap to copy and to serialize, so that
/// thousands can live side by side (one per FE² quadrature point). The step loop allocates only
/// when the neighbour list outgrows its capacity.
///
/// Conventions: see conventions.h. Each grain has three dofs, the centre x_M and the rotation
/// theta (accumulated, counter-clockwise). Grain shapes are stored in the body frame about the
/// centre; world vertex k of grain g is x_M + R(theta) b_k.

#include <cosmic/micro/contact_law.h>
#include <cosmic/micro/integrator.h>
#include <cosmic/micro/neighbor_list.h>
#include <cosmic/micro/overlap.h>
#include <cosmic/micro/polygon.h>
#include <cosmic/micro/snapshot.h>
#include <cosmic/micro/walls.h>
#include <cstdint>
#include <iosfwd>
#include <stdexcept>
#include <string>
#include <vector>

namespace cosmic::micro {

struct SampleParameters {
  ContactParameters contact;
  IntegratorType integrator = IntegratorType::gear5;
  double time_step = 0; ///< dt [s]
  double skin = 0;      ///< neighbour-list skin [m]
  int threads = 1;      ///< OpenMP threads of the force loop (results do not depend on it)
  bool walls = false;   ///< whether the four box walls exist
  double max_overlap_ratio = 0.2; ///< blow-up: overlap area / smaller grain area above this
};

/// A numerical blow-up: NaN, an excessive overlap, or a grain leaving the box.
class BlowUp : public std::runtime_error {
public:
  BlowUp(const std::string& what, std::int64_t step, int grain)
      : std::runtime_error(what), step(step), grain(grain) {}
  std::int64_t step;
  int grain;
};

/// Result of the last force evaluation for one entry of the neighbour list.
struct PairResult {
  Vec2 point{0, 0};            ///< contact point (overlap centroid)
  Vec2 normal{0, 0};           ///< unit normal from i to j
  Vec2 force{0, 0};            ///< total force on j (on i: -force) [N/m]
  double area = 0;             ///< overlap area [m^2]; 0 if not in contact
  double normal_stiffness = 0; ///< k_n = E L / l_c [Pa]
};

struct Diagnostics {
  double kinetic_energy = 0;         ///< translational + rotational [J/m]
  double max_overlap_ratio = 0;      ///< largest overlap area / smaller grain area
  double mean_coordination = 0;      ///< 2 * grain–grain contacts / grains
  double unbalanced_force_ratio = 0; ///< mean |net force| on free grains / mean |contact force|
  int grain_contacts = 0;
  int wall_contacts = 0;
};

class Sample {
public:
  Sample() = default;
  explicit Sample(const SampleParameters& p) : params_(p) {}

  // ---- building ----
  /// Adds a grain from its world-frame convex CCW polygon; returns its id.
  int add_grain(const std::vector<Vec2>& world_vertices, double density);
  void set_velocity(int g, const Vec2& v, double omega);
  void set_position(int g, const Vec2& x, double theta);
  /// Every grain at rest: velocities and the higher derivatives of the integrator state zero
  /// (prescribed motions too). For states found by a static solver.
  void set_at_rest();

  // ---- kinematic control ----
  /// Grain g moves with velocity v and angular velocity omega, whatever the forces.
  /// Viscous damping of the free grains [1/s]: their accelerations become F/m - c v and
  /// M/I - c omega. A relaxation aid: it vanishes at rest, so equilibria are unchanged, and the
  /// contact forces, reactions and diagnostics do not include it. Not saved with the state;
  /// 0 (the default) is the plain DEM. Throws std::invalid_argument for c < 0.
  void set_background_damping(double c);
  double background_damping() const { return background_damping_; }
  void prescribe_motion(int g, const Vec2& v, double omega);
  void release(int g);
  bool is_prescribed(int g) const { return prescribed_[3 * g] != 0; }
  /// Sum of the contact forces on grain g, and of their moments about its centre (last step).
  Vec2 contact_force(int g) const { return force_[g]; }
  double contact_moment(int g) const { return torque_[g]; }
  /// Force and moment the kinematic constraint exerts on a prescribed grain (quasi-static:
  /// the negative of the contact resultants).
  Vec2 reaction_force(int g) const { return -force_[g]; }
  double reaction_moment(int g) const { return -torque_[g]; }

  // ---- running ----
  void step();
  void run(std::int64_t steps);
  /// Evaluates the contact forces at the current state without advancing and without touching
  /// the contact history (for diagnostics and snapshots of a freshly built sample).
  void evaluate_forces();

  // ---- queries ----
  int size() const { return static_cast<int>(mass_.size()); }
  const SampleParameters& parameters() const { return params_; }
  SampleParameters& parameters() { return params_; }
  Walls& walls() { return walls_; }
  const Walls& walls() const { return walls_; }
  std::int64_t step_count() const { return step_; }
  double time() const { return time_; }
  Vec2 position(int g) const { return {dofs_.r[0][3 * g], dofs_.r[0][3 * g + 1]}; }
  double rotation(int g) const { return dofs_.r[0][3 * g + 2]; }
  Vec2 velocity(int g) const;
  double angular_velocity(int g) const;
  double mass(int g) const { return mass_[g]; }
  double inertia(int g) const { return inertia_[g]; }
  double area(int g) const { return area_[g]; }
  double radius(int g) const { return radius_[g]; } ///< equal-area radius
  double bounding_radius(int g) const { return bounding_radius_[g]; }
  /// Body-frame vertices of grain g, about its centre: world vertex k = x_M + R(theta) b_k.
  PolygonView body_polygon(int g) const {
    return {body_.data() + offset_[g], offset_[g + 1] - offset_[g]};
  }
  PolygonView world_polygon(int g) const {
    return {world_.data() + offset_[g], offset_[g + 1] - offset_[g]};
  }
  const std::vector<ContactPair>& pairs() const { return neighbors_.pairs; }
  const std::vector<PairResult>& pair_results() const { return results_; }
  const NeighborList& neighbor_list() const { return neighbors_; }

  double kinetic_energy() const;
  /// Sum of E A^2 / (2 L l_c) over contacts: the exact spring energy of flat contacts.
  double elastic_energy() const;
  Diagnostics diagnostics() const;
  /// The largest overlap area over the smaller grain's area at the last force evaluation.
  double max_overlap_ratio() const { return max_overlap_ratio_; }
  /// 0.1 pi sqrt(m_min / E): the stability bound of the area law (docs/method.md section 2).
  double time_step_bound() const;
  double mean_equal_area_diameter() const;
  /// Grains, walls and contacts of the last force evaluation.
  ContactNetworkSnapshot snapshot(std::uint64_t run_id = 0) const;

  // ---- checkpoint ----
  /// Whole state in binary; a loaded sample continues bit-identically.
  void save(std::ostream& os) const;
  static Sample load(std::istream& is);

private:
  void update_world_vertices();
  void compute_body_normals();
  ConvexShape shape(int g) const {
    return {world_.data() + offset_[g], world_normal_.data() + offset_[g],
            offset_[g + 1] - offset_[g], centre_[g], bounding_radius_[g]};
  }
  void compute_forces(bool update_history);
  void check_state() const;

  SampleParameters params_;
  Walls walls_;
  // grains
  std::vector<Vec2> body_;              ///< body-frame vertices, flat
  std::vector<Vec2> body_normal_;       ///< unit outward edge normals in the body frame (derived)
  std::vector<std::int32_t> offset_{0}; ///< grain g: body_[offset_[g] .. offset_[g+1])
  std::vector<double> mass_, inertia_, area_, radius_, bounding_radius_;
  // state
  DofState dofs_;                         ///< dofs 3g, 3g+1, 3g+2 = x, y, theta
  std::vector<unsigned char> prescribed_; ///< per dof
  std::int64_t step_ = 0;
  double time_ = 0;
  NeighborList neighbors_;
  // work arrays, recomputed every step
  std::vector<Vec2> world_, world_normal_, centre_, velocity_; ///< at the predicted state
  std::vector<double> omega_;
  std::vector<PairResult> results_;
  std::vector<Vec2> force_;
  std::vector<double> torque_, accel_;
  double max_overlap_ratio_ = 0;
  double background_damping_ = 0; ///< [1/s], see set_background_damping; not saved
  int max_overlap_pair_ = -1;
};

} // namespace cosmic::micro
