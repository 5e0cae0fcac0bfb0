#pragma once
/**
 * @file
 * Linear Cosserat elasticity with a strain limit: the linear law (linear_cosserat.h) that
 * throws ConstitutiveFailure when max_ij |gamma_ij| exceeds a limit at any point. It stands
 * in for a model that can fail (e.g. an REV that does not reach equilibrium) and exercises
 * the cutback and partial-output paths of the solver and the apps.
 */
#include "cosmic/macro/linear_cosserat.h"

namespace cosmic::macro {

class StrainLimitedCosserat : public ConstitutiveModel {
public:
  static void declare_parameters(dealii::ParameterHandler& prm);
  void parse_parameters(dealii::ParameterHandler& prm) override;
  void initialize(std::size_t n) override { elastic_.initialize(n); }
  void evaluate(const ConstitutiveInputs& in, ConstitutiveOutputs& out) override;
  std::string name() const override { return "strain limited cosserat"; }

private:
  LinearCosserat elastic_;
  double limit_ = 0.01;
};

} // namespace cosmic::macro
