#include "cosmic/macro/strain_limited_cosserat.h"

#include <cmath>
#include <sstream>

namespace cosmic::macro {

void StrainLimitedCosserat::declare_parameters(dealii::ParameterHandler& prm) {
  LinearCosserat::declare_parameters(prm);
  prm.declare_entry("Strain limit", "0.01", dealii::Patterns::Double(0.0, 1e300),
                    "Largest admissible |gamma_ij| [-]; beyond it the model reports a "
                    "constitutive failure.");
}

void StrainLimitedCosserat::parse_parameters(dealii::ParameterHandler& prm) {
  elastic_.parse_parameters(prm);
  limit_ = prm.get_double("Strain limit");
}

void StrainLimitedCosserat::evaluate(const ConstitutiveInputs& in, ConstitutiveOutputs& out) {
  for (std::size_t q = 0; q < in.size(); ++q)
    for (unsigned int i = 0; i < 2; ++i)
      for (unsigned int j = 0; j < 2; ++j)
        if (std::abs(in.strain[q][i][j]) > limit_) {
          std::ostringstream s;
          s << "strain limit exceeded at " << in.position[q] << ": |gamma_" << i + 1 << j + 1
            << "| = " << std::abs(in.strain[q][i][j]) << " > " << limit_;
          throw ConstitutiveFailure(s.str());
        }
  elastic_.evaluate(in, out);
}

COSMIC_REGISTER_CONSTITUTIVE_MODEL(StrainLimitedCosserat, "strain limited cosserat",
                                   "linear Cosserat elasticity that fails (ConstitutiveFailure) "
                                   "beyond a strain limit; for testing failure handling")

} // namespace cosmic::macro
