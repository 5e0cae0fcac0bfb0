#pragma once
// Shared by the solver tests: a linear law that fails on large strain increments (so that load
// steps are cut back), the smooth 2 x 2 specimen under homogeneous compression, and the run of
// one such step that must be cut back to a quarter.
#include "cosmic/macro/biaxial_scenario.h"
#include "cosmic/macro/cosserat_problem.h"
#include "cosmic/macro/linear_cosserat.h"
#include "cosmic/macro/load_stepping.h"

#include <algorithm>
#include <vector>

namespace cosmic::macro::test_models {

/// Linear law with history: the committed strain of every point. A trial whose strain
/// differs from the committed one by more than `max_increment` anywhere is a constitutive
/// failure, so large load steps must be cut back. Records every commit for inspection.
class IncrementLimitedModel : public LinearCosserat {
public:
  IncrementLimitedModel(const CosseratElasticConstants& c, double max_increment)
      : LinearCosserat(c), max_increment_(max_increment) {}
  void initialize(std::size_t n) override {
    committed_.assign(n, Tensor<2, 2>());
    trial_ = committed_;
  }
  void evaluate(const ConstitutiveInputs& in, ConstitutiveOutputs& out) override {
    for (std::size_t q = 0; q < in.size(); ++q) {
      if ((in.strain[q] - committed_[q]).norm() > max_increment_)
        throw ConstitutiveFailure("strain increment too large");
      trial_[q] = in.strain[q];
    }
    LinearCosserat::evaluate(in, out);
  }
  void commit() override {
    double largest = 0;
    for (std::size_t q = 0; q < trial_.size(); ++q)
      largest = std::max(largest, (trial_[q] - committed_[q]).norm());
    committed_increments.push_back(largest);
    committed_ = trial_;
  }
  void revert() override { trial_ = committed_; }
  std::vector<double> committed_increments;

private:
  double max_increment_;
  std::vector<Tensor<2, 2>> committed_, trial_;
};

inline BiaxialSpecimen smooth_specimen() {
  BiaxialSpecimen bp;
  bp.width = 1.0;
  bp.height = 2.0;
  bp.cells_x = 2;
  bp.cells_y = 2;
  bp.rough_platens = false;
  bp.platen_displacement = -0.02; // eps22 = -0.01, homogeneous
  return bp;
}

/// The smooth specimen in one load step that must be cut back to a quarter: a full step
/// (|dgamma| ~ 0.012) fails the model's limit of 0.003, up to 5 halvings.
struct CutBackRun {
  const CosseratElasticConstants law{2.0, 1.0, 0.3, 0.01};
  BiaxialScenario scenario{smooth_specimen()};
  IncrementLimitedModel model{law, 0.003};
  CosseratProblem problem{MPI_COMM_WORLD, scenario, model, {2, 1}, {}, {}, 0, false};
  LoadSteppingParameters steps;
  CutBackRun() {
    problem.setup();
    steps.n_steps = 1;
    steps.max_cutbacks = 5;
  }
};

} // namespace cosmic::macro::test_models
