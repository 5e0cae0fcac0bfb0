#pragma once
/// @file homogenization.h
/// The homogenization operator of the seed paper (docs/method.md section 3): average stress (61),
/// couple stress (67)_2 and stress moment (67)_1 of REVs from the contact forces on their
/// boundary particles, plus the internal (Love-Weber) form as a cross-check.
///
/// Conventions (cosmic/micro/conventions.h): T_kl = first index force direction, second index
/// normal, t_i = T_ij n_j; compression negative; moments and rotations CCW positive; 2D cross
/// product a x b = a1 b2 - a2 b1. Everything per unit thickness: T in Pa, m in N/m.
///
/// For an REV R with members fixed in a RevSet:
/// - boundary particles B: members with at least one contact with a non-member or a wall;
/// - boundary polygon: the centres of B ordered by angle about their mean (the REV centre;
///   frame-independent); V_R its (shoelace) area; x_R its area centroid;
/// - per i in B, over contacts with non-members only (walls included):
///   f^(i) = sum_c f^(i)c (49),  mbar^(i) = sum_c (x^c - x^(i)) x f^(i)c (51);
/// - with x^(i) measured from the polygon centroid x_R (so nothing depends on the origin):
///   <T>_kl = (1/V_R) sum_B f^(i)_k x^(i)_l (61),  <m>_l = (1/V_R) sum_B mbar^(i) x^(i)_l (67)_2,
///   <M>_l = (1/V_R) sum_B (x^(i) x f^(i)) x^(i)_l (67)_1;
/// - diagnostics: force imbalance sum_B f^(i), moment imbalance sum_B (x^(i) x f^(i) + mbar^(i)).
///   (61) assumes both vanish; with dynamic data they do not exactly.
/// - Love-Weber: <T>^LW = (1/V_R) sum over member-member contacts of f_on_i (x_j - x_i) with the
///   branch vector between the two centres (negative for repulsive forces: compression). <T> -
///   <T>^LW = (1/V_R) sum_members r_p (x_p - x_R) exactly, r_p the net contact force on member p;
///   `residual_bound` bounds its norm.
///
/// Identities (tested): <T>_21 - <T>_12 = (moment imbalance - sum_B mbar^(i)) / V_R, i.e.
/// -(1/V_R) sum_B mbar^(i) at REV equilibrium.

#include <Eigen/Core>
#include <cmath>
#include <cosmic/coupling/rev_set.h>
#include <cosmic/micro/snapshot.h>
#include <cstdint>
#include <utility>
#include <vector>

namespace cosmic::micro {
class Sample;
}

namespace cosmic::coupling {

/// Why an REV has no averages. Quantities that would divide by V_R are NaN unless `ok`.
enum class RevStatus : int {
  ok = 0,
  too_few_boundary_particles = 1, ///< fewer than 3 boundary particles: no polygon
  zero_area = 2,                  ///< boundary polygon area <= 1e-12 r_R^2
};

const char* to_string(RevStatus s);

struct RevResult {
  RevStatus status = RevStatus::ok;
  int members = 0;
  int boundary_particles = 0;
  double volume = 0;                                ///< V_R, boundary polygon area [m^2]
  Vec2 centroid{0, 0};                              ///< x_R, area centroid of the polygon [m]
  Eigen::Matrix2d stress = Eigen::Matrix2d::Zero(); ///< <T> (61) [Pa], stress(k, l) = <T>_kl
  Vec2 couple_stress{0, 0};                         ///< <m>_l (67)_2 [N/m]
  Vec2 stress_moment{0, 0};                         ///< <M>_l (67)_1 [N/m]
  Vec2 force_imbalance{0, 0};                       ///< sum_B f^(i) [N/m]
  double moment_imbalance = 0;    ///< sum_B (x^(i) x f^(i) + mbar^(i)) about x_R [N]
  double boundary_moment_sum = 0; ///< sum_B mbar^(i) [N]
  double boundary_force_sum = 0;  ///< sum_B |f^(i)|: scale for the imbalance [N/m]
  Eigen::Matrix2d love_weber_stress =
      Eigen::Matrix2d::Zero(); ///< <T>^LW [Pa] (if requested, else NaN)
  double residual_bound = 0;   ///< (1/V_R) sum_members |r_p| |x_p - x_R| [Pa]

  /// |<M>| of the seed: sqrt(m_1^2 + m_2^2) [N/m].
  double couple_stress_norm() const { return couple_stress.norm(); }
  /// |<T>_12 - <T>_21| [Pa].
  double asymmetry() const { return std::abs(stress(0, 1) - stress(1, 0)); }
};

struct HomogenizationOptions {
  bool love_weber = false; ///< also compute the internal form and the residual bound
  int threads = 1;         ///< OpenMP threads; results do not depend on it
};

namespace detail {
/// The contacts of one grain in fixed slots, for branch-free boundary sums: per slot the
/// partner's reference centre (NaN: empty slot; +inf: a wall), the force on the grain [N/m] and
/// its moment about the grain's centre [N]. A grain rarely has more than 7 contacts.
struct alignas(64) GrainSlots {
  static constexpr int size = 8;
  double x[size], y[size], fx[size], fy[size], m[size];
};
} // namespace detail

/// Evaluates all REVs of a RevSet at one instant. Keeps its per-instant arrays and the
/// membership index between calls (each call allocates only small per-thread scratch). Each REV is
/// computed by one thread from its members' contacts, so the results are bit-identical for any
/// thread count.
class Homogenizer {
public:
  explicit Homogenizer(const RevSet& revs) : revs_(&revs) {}

  /// Contacts in the snapshot convention (force acts on j; j < 0: wall -1-j). `centre` holds
  /// the current mass centres. Throws std::invalid_argument if the grain count differs from
  /// the RevSet's or a contact id is out of range.
  void evaluate(const std::vector<Vec2>& centre,
                const std::vector<micro::SnapshotContact>& contacts,
                std::vector<RevResult>& results, const HomogenizationOptions& options = {});
  void evaluate(const micro::ContactNetworkSnapshot& s, std::vector<RevResult>& results,
                const HomogenizationOptions& options = {}) {
    evaluate(s.centre, s.contacts, results, options);
  }
  /// Live DEM state: the contacts of the sample's last force evaluation.
  void evaluate(const micro::Sample& sample, std::vector<RevResult>& results,
                const HomogenizationOptions& options = {});

private:
  /// One contact seen from one of its grains: what the boundary sums read.
  struct GrainContact {
    Vec2 other_reference; ///< reference centre of the other grain; (inf, inf) for a wall
    Vec2 force;           ///< force on this grain [N/m]
    double moment;        ///< (x^c - x_grain) x force [N]
  };
  /// The rest of it, read only by the Love-Weber form.
  struct GrainContactLink {
    std::int32_t other; ///< the other grain, or -1 - w for wall w
    bool first;         ///< whether this is the lower-id end (counts the contact once)
  };
  /// One membership seen from the grain: REV `rev` holds it at position `k` of its member list,
  /// at reference distance `rho` from the basis particle; `radius` is the REV's scan radius.
  struct Membership {
    std::int32_t rev, k;
    double rho, radius;
    double depth() const { return radius - rho; }
  };
  /// The evaluator's circle, shrunk by a round-off margin: a member at reference distance rho
  /// with reach s may touch the outside if rho + s >= scan_radius(radius).
  static double scan_radius(double radius) { return radius * (1 - 1e-12); }
  void build_adjacency(const std::vector<Vec2>& centre,
                       const std::vector<micro::SnapshotContact>& contacts);
  void build_membership_index();
  void select_far_reaching_members();

  const RevSet* revs_;
  std::vector<std::int32_t> adj_offset_; ///< grain g: adjacency_[adj_offset_[g] ..[g+1])
  std::vector<GrainContact> adjacency_;
  std::vector<GrainContactLink> links_; ///< parallel to adjacency_
  using GrainSlots = detail::GrainSlots;
  std::vector<GrainSlots> slots_; ///< per grain: its first GrainSlots::size contacts
  std::vector<double> reach_;     ///< per grain: largest reference distance to a partner [m]
  /// Grain g: memberships_[membership_offset_[g] ..[g+1]) of the REVs that hold it beyond
  /// their rim (rev_set.h), by increasing depth. Built once per RevSet (rebuilt if it grew).
  std::vector<std::int64_t> membership_offset_;
  std::vector<Membership> memberships_;
  int indexed_revs_ = -1;
  double max_radius_ = 0;
  int max_members_ = 0;
  /// REV r: the positions far_[far_offset_[r] ..[r+1]) (increasing) of its members beyond the
  /// rim that may touch the outside. Per instant.
  std::vector<std::int32_t> far_offset_, far_, far_fill_;
  std::vector<std::pair<std::int32_t, std::int32_t>> far_pairs_;
  std::vector<Vec2> live_centre_;
  std::vector<micro::SnapshotContact> live_contacts_;
};

/// Particle stress of one grain (seed (38)): (1/A) sum_c f^c (x^c - x_M) over its contacts,
/// with A its area. Symmetric when the grain is in moment equilibrium.
Eigen::Matrix2d particle_stress(int grain, const Vec2& centre, double area,
                                const std::vector<micro::SnapshotContact>& contacts);

} // namespace cosmic::coupling
