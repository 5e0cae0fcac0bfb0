#pragma once
/// @file dem_rev_model.h
/// The FE² material law: one REV material point (coupling/rev_material_point.h) at every
/// quadrature point of the rank, as a macro::ConstitutiveModel registered as "dem rev"
/// (docs/fe2.md, docs/method.md sections 5 and 6).
///
/// - Source: the consolidated specimen (source_specimen.h), handed over with set_source()
///   before the FE model's setup. A quadrature point at reference position X (macro frame)
///   sits at X + offset in the specimen; its basis grain is the grain whose centre is nearest
///   to it among the grains whose REV lies inside the specimen (`Basis grains = inside`: the
///   centre at least the REV radius from every wall), or among all grains (`nearest`, whose
///   REVs near a wall are cut by it), its REV that of `REV size` n (radius n d / 2).
/// - Kinematics: the macro strain gamma and curvature kappa of the point drive its REV
///   (total, from the consolidated state); the REV answers with <T>, <m> and its tangent.
/// - The points of a rank are evaluated in parallel with OpenMP (`Threads`, default 1: one per
///   MPI rank). With one thread per rank and a communicator (set_communicator), a rank that is
///   done with its points evaluates points of the ranks that are not (`Balance ranks`,
///   rank_balance.h): each point answers what it would answer at home, bit for bit.
/// - A blow-up, or an REV that reaches no equilibrium (and does not flow, see `Flow
///   iterations`), is a ConstitutiveFailure naming the point: the load step is cut back. A
///   failed evaluation leaves no trace in the points (their search memory is restored), so
///   that what follows does not depend on which points it reached. commit() / revert() reach
///   every REV.

#include <cosmic/coupling/rev_material_point.h>
#include <cosmic/fe2/microscale_model.h>
#include <cosmic/fe2/rank_balance.h>
#include <cosmic/macro/constitutive_model.h>
#include <cosmic/macro/field_output.h>
#include <cosmic/micro/sample.h>
#include <limits>
#include <map>
#include <memory>
#include <vector>

namespace cosmic::fe2 {

class DemRevModel : public MicroscaleModel {
public:
  static void declare_parameters(dealii::ParameterHandler& prm);
  void parse_parameters(dealii::ParameterHandler& prm) override;

  /// The consolidated specimen and the shift from the macro frame to its frame. Must be
  /// called before initialize().
  void set_source(std::shared_ptr<const micro::Sample> specimen, const micro::Vec2& offset);
  void set_source(std::shared_ptr<const micro::Sample> specimen, const micro::Vec2& offset,
                  const micro::BiaxialParameters&) override {
    set_source(std::move(specimen), offset);
  }
  /// Collective over `comm`: the ranks whose points this model's instances on the other ranks
  /// hold, for `Balance ranks`. Without it (or on one rank) every rank evaluates its own.
  void set_communicator(MPI_Comm comm) override;
  /// Sets the parameters directly (tests and tools); `max_strain_increment` as the entry.
  void set_parameters(int rev_size, const coupling::RevMaterialParameters& rev, int threads,
                      double max_strain_increment = 0, bool balance_ranks = true);

  /// `Basis grains`: true (`inside`, the entry's default) picks each point's basis grain among
  /// the grains whose REV lies inside the walls of the source (or, without walls, the box of
  /// its centres); false (`nearest`, the default of set_parameters) among all grains.
  void set_basis_inside(bool inside) { basis_inside_ = inside; }

  /// Refuses: the REVs need the points' positions.
  void initialize(std::size_t n_points) override;
  void initialize(const std::vector<macro::Point<2>>& positions) override;
  void evaluate(const macro::ConstitutiveInputs& in, macro::ConstitutiveOutputs& out) override;
  void commit() override;
  void revert() override;
  std::string name() const override { return "dem rev"; }

  std::size_t size() const override { return points_.size(); }
  std::string description() const override;
  const coupling::RevMaterialPoint& point(std::size_t q) const { return points_[q]; }
  /// The committed state of point q (RevMaterialPoint::save / load), for checkpoints.
  void save_point(std::size_t q, std::ostream& os) const override { points_[q].save(os); }
  void load_point(std::size_t q, std::istream& is) override { points_[q].load(is); }
  int basis_grain(std::size_t q) const { return basis_[q]; }
  const coupling::RevMaterialResponse& response(std::size_t q) const { return responses_[q]; }
  const RevStatistics& last_statistics() const { return statistics_; }
  /// What each point's REV did in the last evaluation, for the field output (one value per
  /// point): rev_fallback, rev_quasi_static, rev_flowing (0/1), rev_newton_iterations, and
  /// rev_residual and rev_min_pivot_ratio of its last static solve (RevMaterialResponse), and
  /// rev_ellipticity, the ellipticity indicator of its tangent dT/dγ, with rev_not_elliptic
  /// (0/1: the indicator is <= 0; coupling/ellipticity.h, docs/method.md §4.5).
  std::vector<macro::PointField> diagnostics() const override;
  /// The points of this rank whose last tangent dT/dγ has lost ellipticity (indicator <= 0):
  /// `rev` of the REV's tangent alone, `with_added` of it plus `added` (e.g. the macro
  /// regularizations' share, rows and columns in the order 11, 12, 21, 22).
  NotElliptic not_elliptic_points(const Eigen::Matrix4d& added) const override;
  /// Sums over every evaluation so far (rejected attempts included); max_point_seconds is the
  /// largest of any evaluation.
  const RevStatistics& total_statistics() const override { return totals_; }
  int rev_size() const { return rev_size_; }
  /// P or T: the points of this rank whose REV has no equilibrium in its source state under
  /// that constraint, and which therefore keep D.
  std::size_t affine_fallback_points() const { return affine_fallback_points_; }
  /// `Basis grains = inside`: the points of this rank nearer a wall than the REV radius,
  /// which take the REV of the nearest grain whose REV lies inside the walls.
  std::size_t near_wall_points() const { return near_wall_points_; }
  const coupling::RevMaterialParameters& rev_parameters() const { return rev_; }

private:
  /// Evaluates point q here: responses_[q], why[q] (empty: usable), point_seconds_[q].
  void evaluate_point(std::size_t q, const coupling::CosseratKinematics& k, std::string& why);
  /// Another rank's point, packed by RankBalance (basis grain, constraint, kinematics, input
  /// state), evaluated in a replica of it; appends the result (seconds, failure, output state).
  void evaluate_packed(const std::string& in, std::string& out);
  /// REV_n's radius: n / 2 mean grain diameters of the source.
  double rev_radius() const { return 0.5 * rev_size_ * source_->mean_equal_area_diameter(); }
  bool balanced() const {
    return balance_ranks_ && balance_ && balance_->size() > 1 && threads_ == 1;
  }

  std::shared_ptr<const micro::Sample> source_;
  micro::Vec2 offset_{0, 0};
  int rev_size_ = 5;
  bool basis_inside_ = false;
  std::size_t near_wall_points_ = 0;
  int threads_ = 1;
  coupling::RevMaterialParameters rev_;
  std::vector<coupling::RevMaterialPoint> points_;
  std::vector<int> basis_;
  std::vector<coupling::RevMaterialResponse> responses_;
  RevStatistics statistics_, totals_;
  std::size_t affine_fallback_points_ = 0;
  double max_strain_increment_ = 0; ///< `Max strain increment` (0: none)
  bool balance_ranks_ = true;       ///< `Balance ranks`
  std::unique_ptr<RankBalance> balance_;
  std::vector<double> point_seconds_; ///< of each point's last evaluation: the order of the next
  /// REVs of other ranks' points evaluated here, by basis grain and whether the REV keeps D.
  std::map<std::pair<int, bool>, coupling::RevMaterialPoint> replicas_;
};

} // namespace cosmic::fe2
