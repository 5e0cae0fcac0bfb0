#pragma once
/// @file microscale_model.h
/// What the FE² app asks of a material law made of DEM material points, beside the
/// macro::ConstitutiveModel interface: the source specimen, the points' committed states for
/// checkpoints, their cost and their diagnostics. DemRevModel (REVs cut from the specimen) and
/// DemCellModel (periodic cells of its kind of grains) are the two.

#include <Eigen/Core>
#include <cosmic/coupling/rev_material_point.h>
#include <cosmic/macro/constitutive_model.h>
#include <cosmic/macro/field_output.h>
#include <cosmic/micro/biaxial.h>
#include <cosmic/micro/sample.h>
#include <cstdint>
#include <istream>
#include <memory>
#include <mpi.h>
#include <ostream>
#include <string>
#include <vector>

namespace cosmic::fe2 {

/// What the points of a rank did in the last evaluation.
struct RevStatistics {
  std::size_t evaluations = 0;
  std::size_t newton_iterations = 0;
  std::size_t fallbacks = 0;    ///< Newton refused: damped dynamics
  std::size_t quasi_static = 0; ///< accepted within the quasi-static tolerance
  std::size_t flowing = 0;      ///< no static state: the bounded flow answered (Flow iterations)
  std::int64_t dem_steps = 0;   ///< of the dynamics (fallbacks, solver dynamic, or the cells)
  double seconds = 0;           ///< wall time of the evaluation
  double max_point_seconds = 0; ///< the slowest point
  std::size_t exported = 0;     ///< points of this rank evaluated by another (Balance ranks)
  std::size_t imported = 0;     ///< points of other ranks evaluated here

  /// Adds another evaluation's counts (the slowest point is the larger).
  void add(const RevStatistics& s);
};

class MicroscaleModel : public macro::ConstitutiveModel {
public:
  /// The consolidated specimen, the shift from the macro frame to its frame, and the
  /// parameters it was made with. Must be called before initialize().
  virtual void set_source(std::shared_ptr<const micro::Sample> specimen, const micro::Vec2& offset,
                          const micro::BiaxialParameters& made_with) = 0;
  /// Collective over `comm` where a model shares work between ranks; others ignore it.
  virtual void set_communicator(MPI_Comm) {}
  /// The points of this rank.
  virtual std::size_t size() const = 0;
  /// The committed state of point q, for checkpoints; load_point restores it in a model set up
  /// with the same parameters and source.
  virtual void save_point(std::size_t q, std::ostream& os) const = 0;
  virtual void load_point(std::size_t q, std::istream& is) = 0;
  /// Sums over every evaluation so far (rejected attempts included).
  virtual const RevStatistics& total_statistics() const = 0;
  /// One value per point of what its last evaluation did, for the field output.
  virtual std::vector<macro::PointField> diagnostics() const = 0;
  /// The points of this rank whose last tangent dT/dγ has lost ellipticity (indicator <= 0):
  /// `rev` of the point's tangent alone, `with_added` of it plus `added` (rows and columns in
  /// the order 11, 12, 21, 22).
  struct NotElliptic {
    std::size_t rev = 0, with_added = 0;
  };
  virtual NotElliptic not_elliptic_points(const Eigen::Matrix4d& added) const = 0;
  /// What sits at the points, for the log: "REV_5 periodic", "periodic cells 8 grains wide".
  virtual std::string description() const = 0;
};

/// Point q's kinematics from the macro inputs.
coupling::CosseratKinematics kinematics_of(const macro::ConstitutiveInputs& in, std::size_t q);

/// Stores a point's <T>, <m> and its tangent d(T11, T12, T21, T22, m1, m2) / d(gamma11,
/// gamma12, gamma21, gamma22, kappa1, kappa2) into the blocks of macro::ConstitutiveOutputs
/// (constitutive_model.h).
void store_response(const Eigen::Matrix2d& stress, const micro::Vec2& couple_stress,
                    const Eigen::Matrix<double, 6, 6>& tangent, std::size_t q,
                    macro::ConstitutiveOutputs& out);

/// The ellipticity indicator of dT/dγ = c (coupling/ellipticity.h); 1 (nothing lost) for a
/// tangent that is not finite.
double ellipticity_indicator(const Eigen::Matrix4d& c);

} // namespace cosmic::fe2
