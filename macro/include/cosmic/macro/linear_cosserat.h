#pragma once
/**
 * @file
 * Linear isotropic Cosserat (micropolar) elasticity, plane strain (docs/method.md §4):
 *
 *   T = lambda tr(gamma) I + (mu + mu_c) gamma + (mu - mu_c) gamma^T,    m = B kappa,
 *
 * with the Lame constant lambda, the shear modulus mu, the Cosserat couple modulus mu_c >= 0
 * and the bending modulus B. If an internal length l > 0 is given, B = 2 mu l^2 (this project's
 * choice; some sources use 4 mu l^2). Stateless: commit/revert are no-ops.
 * Conventions of T, m, gamma, kappa: see constitutive_model.h.
 */
#include "cosmic/macro/constitutive_model.h"

namespace cosmic::macro {

/// Elastic constants of the linear law, in consistent stress units (e.g. Pa; B in Pa m^2).
struct CosseratElasticConstants {
  double lambda = 1.0;
  double mu = 1.0;
  double mu_c = 0.5;
  double B = 0.02;

  /// dT/dgamma: C_ijkl = lambda d_ij d_kl + (mu + mu_c) d_ik d_jl + (mu - mu_c) d_il d_jk.
  Tensor<4, 2> stiffness() const;
  Tensor<2, 2> stress(const Tensor<2, 2>& gamma) const;
  Tensor<1, 2> couple_stress(const Tensor<1, 2>& kappa) const { return B * kappa; }
};

class LinearCosserat : public ConstitutiveModel {
public:
  LinearCosserat() = default;
  explicit LinearCosserat(const CosseratElasticConstants& c) : constants_(c) {}

  static void declare_parameters(dealii::ParameterHandler& prm);
  void parse_parameters(dealii::ParameterHandler& prm) override;
  void initialize(std::size_t) override {}
  void evaluate(const ConstitutiveInputs& in, ConstitutiveOutputs& out) override;
  std::string name() const override { return "linear cosserat"; }

  const CosseratElasticConstants& constants() const { return constants_; }

private:
  CosseratElasticConstants constants_;
};

} // namespace cosmic::macro
