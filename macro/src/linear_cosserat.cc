#include "cosmic/macro/linear_cosserat.h"

namespace cosmic::macro {

Tensor<4, 2> CosseratElasticConstants::stiffness() const {
  Tensor<4, 2> C;
  for (unsigned int i = 0; i < 2; ++i)
    for (unsigned int j = 0; j < 2; ++j)
      for (unsigned int k = 0; k < 2; ++k)
        for (unsigned int l = 0; l < 2; ++l)
          C[i][j][k][l] = lambda * (i == j) * (k == l) + (mu + mu_c) * (i == k) * (j == l) +
                          (mu - mu_c) * (i == l) * (j == k);
  return C;
}

Tensor<2, 2> CosseratElasticConstants::stress(const Tensor<2, 2>& gamma) const {
  Tensor<2, 2> T = (mu + mu_c) * gamma + (mu - mu_c) * dealii::transpose(gamma);
  const double tr = dealii::trace(gamma);
  T[0][0] += lambda * tr;
  T[1][1] += lambda * tr;
  return T;
}

void LinearCosserat::declare_parameters(dealii::ParameterHandler& prm) {
  using dealii::Patterns::Double;
  prm.declare_entry("Lame lambda", "1.0", Double(-1e300, 1e300),
                    "Lame constant lambda [Pa]. Plane strain; lambda + mu > 0 is required.");
  prm.declare_entry("Shear modulus", "1.0", Double(0.0, 1e300), "Shear modulus mu > 0 [Pa].");
  prm.declare_entry("Couple modulus", "0.5", Double(0.0, 1e300),
                    "Cosserat couple modulus mu_c >= 0 [Pa]; it penalises the difference between "
                    "the micro-rotation phi and the continuum rotation.");
  prm.declare_entry(
      "Bending modulus", "0.02", Double(0.0, 1e300),
      "Bending modulus B >= 0 [Pa m^2], m = B kappa. Ignored if Internal length > 0.");
  prm.declare_entry("Internal length", "0.0", Double(0.0, 1e300),
                    "Internal length l [m]. If > 0, the bending modulus is B = 2 mu l^2 "
                    "(this project's convention; some sources use 4 mu l^2).");
}

void LinearCosserat::parse_parameters(dealii::ParameterHandler& prm) {
  constants_.lambda = prm.get_double("Lame lambda");
  constants_.mu = prm.get_double("Shear modulus");
  constants_.mu_c = prm.get_double("Couple modulus");
  const double l = prm.get_double("Internal length");
  constants_.B = l > 0 ? 2.0 * constants_.mu * l * l : prm.get_double("Bending modulus");
  if (!(constants_.mu > 0))
    throw std::invalid_argument("Material model/Linear cosserat/Shear modulus must be > 0");
  if (!(constants_.lambda + constants_.mu > 0))
    throw std::invalid_argument(
        "Material model/Linear cosserat: Lame lambda + Shear modulus must be > 0");
  if (!(constants_.B > 0))
    throw std::invalid_argument(
        "Material model/Linear cosserat: Bending modulus (or Internal length) must be > 0");
}

void LinearCosserat::evaluate(const ConstitutiveInputs& in, ConstitutiveOutputs& out) {
  const Tensor<4, 2> C = constants_.stiffness();
  Tensor<2, 2> D;
  D[0][0] = D[1][1] = constants_.B;
  for (std::size_t q = 0; q < in.size(); ++q) {
    out.stress[q] = constants_.stress(in.strain[q]);
    out.couple_stress[q] = constants_.couple_stress(in.curvature[q]);
    out.dstress_dstrain[q] = C;
    out.dstress_dcurvature[q] = Tensor<3, 2>();
    out.dcouple_dstrain[q] = Tensor<3, 2>();
    out.dcouple_dcurvature[q] = D;
  }
}

COSMIC_REGISTER_CONSTITUTIVE_MODEL(LinearCosserat, "linear cosserat",
                                   "linear isotropic Cosserat elasticity (lambda, mu, mu_c, B "
                                   "or internal length l with B = 2 mu l^2)")

} // namespace cosmic::macro
