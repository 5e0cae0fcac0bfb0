#pragma once
// A test model with a position-dependent law: two linear layers (tests/macro).
#include "cosmic/macro/linear_cosserat.h"

#include <stdexcept>
#include <vector>

namespace cosmic::macro::test_models {

/// Two linear layers: below y = 1 one that expands sideways under axial compression (nu = 0.4),
/// above it one that does not (lambda = 0, nu = 0). Between rigid walls the lower layer pushes
/// the walls apart, and the upper one, bonded, is pulled after them.
class TwoLayers : public ConstitutiveModel {
public:
  void parse_parameters(dealii::ParameterHandler&) override {}
  void initialize(std::size_t) override { throw std::logic_error("positions needed"); }
  void initialize(const std::vector<Point<2>>& x) override {
    upper_.clear();
    for (const auto& p : x)
      upper_.push_back(p[1] > 1.0);
  }
  void evaluate(const ConstitutiveInputs& in, ConstitutiveOutputs& out) override {
    lower_law_.evaluate(in, out);
    ConstitutiveOutputs up;
    up.resize(in.size());
    upper_law_.evaluate(in, up);
    for (std::size_t q = 0; q < in.size(); ++q)
      if (upper_[q]) {
        out.stress[q] = up.stress[q];
        out.couple_stress[q] = up.couple_stress[q];
        out.dstress_dstrain[q] = up.dstress_dstrain[q];
        out.dstress_dcurvature[q] = up.dstress_dcurvature[q];
        out.dcouple_dstrain[q] = up.dcouple_dstrain[q];
        out.dcouple_dcurvature[q] = up.dcouple_dcurvature[q];
      }
  }
  std::string name() const override { return "two layers"; }

private:
  LinearCosserat lower_law_{CosseratElasticConstants{4.0, 1.0, 0.3, 0.01}};
  LinearCosserat upper_law_{CosseratElasticConstants{0.0, 1.0, 0.3, 0.01}};
  std::vector<bool> upper_;
};

} // namespace cosmic::macro::test_models
