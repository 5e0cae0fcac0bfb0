#pragma once
// The response table of fe2_biaxial (response.csv): the dem_biaxial columns where they apply
// (eps11, eps22 from the walls, eps_v, T11 and T22, compression negative), plus the macro
// Newton iterations and cutbacks of the step and what the REVs of all ranks did in it.
#include "cosmic/macro/biaxial_scenario.h"
#include "cosmic/macro/cosserat_problem.h"
#include "cosmic/macro/load_stepping.h"

#include <cosmic/fe2/microscale_model.h>
#include <string>

namespace cosmic::macro {

struct Fe2Row {
  double eps11 = 0, eps22 = 0, eps_v = 0, T11 = 0, T22 = 0;
  double viscous_rms = 0;  ///< RMS over the specimen of the viscous regularization's stress [Pa]
  double coupling_rms = 0; ///< RMS of the Cosserat regularization's skew stress [Pa]
  std::size_t rev_evaluations = 0, rev_newton_iterations = 0, rev_fallbacks = 0,
              rev_quasi_static = 0, rev_flowing = 0;
  /// REV evaluations made on another rank than the point's own (Balance ranks)
  std::size_t rev_moved = 0;
  std::size_t wall_released = 0; ///< u1 DoFs of the side faces off their unilateral walls
  /// points whose REV tangent dT/dγ has lost ellipticity (docs/method.md §4.5), and those whose
  /// tangent with the shares of the viscous and the Cosserat regularization has lost it
  std::size_t rev_not_elliptic = 0, not_elliptic = 0;
  long long rev_dem_steps = 0;
  double rev_seconds = 0, rev_imbalance = 0; ///< max over ranks; max / mean over ranks
};

class Fe2Response {
public:
  /// `rev_model` may be null (another material model): the REV columns stay 0.
  Fe2Response(const CosseratProblem& problem, const BiaxialScenario& scenario,
              const fe2::MicroscaleModel* rev_model, double pressure);
  /// The row of a converged step (collective: every rank calls it).
  Fe2Row record(const LoadStepInfo& info);
  const std::string& csv() const { return csv_; }
  /// newton.csv: |R_k| of every Newton iteration of every converged step.
  const std::string& newton_csv() const { return newton_csv_; }
  /// Puts back the tables of a checkpointed run (restart). A response table whose columns are
  /// this version's first ones gets 0 in the columns it lacks; any other is refused.
  void restore(std::string csv, std::string newton_csv);

private:
  /// Mean of displacement component c over boundary `id` (collective).
  double mean_boundary_displacement(dealii::types::boundary_id id, unsigned int c) const;

  const CosseratProblem& problem_;
  const BiaxialScenario& scenario_;
  const fe2::MicroscaleModel* rev_model_;
  double pressure_;
  fe2::RevStatistics seen_; ///< totals up to the previous row
  std::string csv_, newton_csv_;
};

} // namespace cosmic::macro
