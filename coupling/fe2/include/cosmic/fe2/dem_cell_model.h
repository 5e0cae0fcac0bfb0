#pragma once
/// @file dem_cell_model.h
/// The FE² material law with a periodic cell of the specimen's kind of grains at every
/// quadrature point (coupling/cell_material_point.h), as a macro::ConstitutiveModel registered
/// as "dem cell" (docs/fe2.md, "Periodic cells at the points"; docs/method.md section 6.7).
///
/// - Cells: `Distinct cells` K tessellations of the specimen's lattice spacing, disorder and
///   grains, `Cell width` grains wide, with the seeds s K + 1 ... s K + K (s the specimen's
///   seed), each consolidated to the specimen's -p I. Point q takes cell k(q), a hash of the
///   specimen grain nearest to it: the choice depends on where the point is, not on the rank
///   that holds it.
/// - Kinematics: the point's gamma and kappa (total, from the consolidated state) drive its
///   cell as a DEM at the `Inertial number`; it answers <T>, <m> = B kappa and its tangent
///   (`Tangent`), at every evaluation or, with `Tangent per step`, at the first of each load
///   step only (the later ones reuse it: a modified Newton).
/// - Points of a rank are evaluated in parallel with OpenMP (`Threads`). A blow-up, a drive
///   longer than `Max steps` or a strain increment above `Max strain increment` is a
///   ConstitutiveFailure naming the point: the load step is cut back. Every point is evaluated
///   even then, so that what each answers depends on its own inputs alone. commit() / revert()
///   reach every cell.

#include <cosmic/coupling/cell_material_point.h>
#include <cosmic/fe2/microscale_model.h>
#include <memory>
#include <vector>

namespace cosmic::fe2 {

class DemCellModel : public MicroscaleModel {
public:
  static void declare_parameters(dealii::ParameterHandler& prm);
  void parse_parameters(dealii::ParameterHandler& prm) override;
  /// The parameters directly (tests and tools); throws std::invalid_argument for values out
  /// of range.
  void set_parameters(int width, int distinct, const coupling::CellMaterialParameters& cell,
                      int threads, double max_strain_increment = 0, bool tangent_per_step = false);

  void set_source(std::shared_ptr<const micro::Sample> specimen, const micro::Vec2& offset,
                  const micro::BiaxialParameters& made_with) override;
  /// Refuses: the cells are chosen by the points' positions.
  void initialize(std::size_t n_points) override;
  void initialize(const std::vector<macro::Point<2>>& positions) override;
  void evaluate(const macro::ConstitutiveInputs& in, macro::ConstitutiveOutputs& out) override;
  void commit() override;
  void revert() override;
  std::string name() const override { return "dem cell"; }

  std::size_t size() const override { return points_.size(); }
  void save_point(std::size_t q, std::ostream& os) const override { points_[q].save(os); }
  void load_point(std::size_t q, std::istream& is) override { points_[q].load(is); }
  const RevStatistics& total_statistics() const override { return totals_; }
  const RevStatistics& last_statistics() const { return statistics_; }
  /// cell_dem_steps, cell_contacts, cell_area_change (det(I + gamma) - 1) and
  /// cell_ellipticity (of the tangent it answered) of each point's last evaluation.
  std::vector<macro::PointField> diagnostics() const override;
  NotElliptic not_elliptic_points(const Eigen::Matrix4d& added) const override;
  std::string description() const override;

  const coupling::CellMaterialPoint& point(std::size_t q) const { return points_[q]; }
  const coupling::CellMaterialResponse& response(std::size_t q) const { return responses_[q]; }
  /// The distinct consolidated cells (after initialize()) and each point's.
  const std::vector<micro::PeriodicCell>& cells() const { return cells_; }
  int cell_of_point(std::size_t q) const { return cell_of_[q]; }

private:
  std::shared_ptr<const micro::Sample> source_;
  micro::Vec2 offset_{0, 0};
  micro::BiaxialParameters specimen_;
  int width_ = 8, distinct_ = 8, threads_ = 1;
  double max_strain_increment_ = 0;
  double consolidation_tolerance_ = 0.01;
  /// `Tangent per step`: a point's tangent from its first successful evaluation after a commit
  /// or revert serves its later ones in the step (a modified Newton).
  bool tangent_per_step_ = false;
  std::vector<char> has_tangent_;
  std::vector<Eigen::Matrix4d> step_tangents_;
  coupling::CellMaterialParameters cell_;
  std::vector<micro::PeriodicCell> cells_;
  std::vector<int> cell_of_;
  std::vector<coupling::CellMaterialPoint> points_;
  std::vector<coupling::CellMaterialResponse> responses_;
  RevStatistics statistics_, totals_;
};

} // namespace cosmic::fe2
