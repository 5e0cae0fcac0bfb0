// Constitutive layer: registry, the linear Cosserat law against hand-computed values, and the
// finite-difference tangent checker (which must pass on a correct model and fail on a wrong one).
#include "cosmic/macro/constitutive_model.h"
#include "cosmic/macro/linear_cosserat.h"
#include "cosmic/macro/tangent_check.h"

#include <cmath>
#include <gtest/gtest.h>

using namespace cosmic::macro;

namespace cosmic::macro {
/// A deliberately wrong model: the linear law with dT_12/dgamma_21 off by 1 %. The checker
/// must catch it. Registered through the public macro, which tests the macro too.
class WrongTangentModel : public LinearCosserat {
public:
  static void declare_parameters(dealii::ParameterHandler& prm) {
    LinearCosserat::declare_parameters(prm);
  }
  void evaluate(const ConstitutiveInputs& in, ConstitutiveOutputs& out) override {
    LinearCosserat::evaluate(in, out);
    for (auto& C : out.dstress_dstrain)
      C[0][1][1][0] *= 1.01;
  }
  std::string name() const override { return "wrong tangent (test)"; }
};
COSMIC_REGISTER_CONSTITUTIVE_MODEL(WrongTangentModel, "wrong tangent (test)",
                                   "linear law with a 1% error in one tangent entry")
} // namespace cosmic::macro

namespace {
ConstitutiveInputs sample_states() {
  ConstitutiveInputs in;
  in.resize(3);
  const double g[3][4] = {{1e-3, 2e-3, -5e-4, -3e-3}, {0, 0, 0, 0}, {0.2, -0.1, 0.3, 0.05}};
  for (unsigned int q = 0; q < 3; ++q) {
    for (unsigned int a = 0; a < 4; ++a)
      in.strain[q][a / 2][a % 2] = g[q][a];
    in.curvature[q][0] = 0.1 * q - 0.05;
    in.curvature[q][1] = 0.02 * q;
  }
  return in;
}
} // namespace

TEST(MacroConstitutive, RegistryKnowsModels) {
  const std::string names = ModelFactory::pattern_names();
  EXPECT_NE(names.find("linear cosserat"), std::string::npos);
  EXPECT_NE(names.find("strain limited cosserat"), std::string::npos);
  EXPECT_EQ(ModelFactory::create_default("linear cosserat")->name(), "linear cosserat");
}

TEST(MacroConstitutive, LinearLawMatchesHandComputation) {
  const CosseratElasticConstants c{2.0, 3.0, 0.7, 0.05};
  LinearCosserat model(c);
  ConstitutiveInputs in;
  in.resize(1);
  const double g11 = 1e-3, g12 = 4e-3, g21 = -2e-3, g22 = -5e-4;
  in.strain[0][0][0] = g11;
  in.strain[0][0][1] = g12;
  in.strain[0][1][0] = g21;
  in.strain[0][1][1] = g22;
  in.curvature[0][0] = 0.3;
  in.curvature[0][1] = -0.2;
  ConstitutiveOutputs out;
  out.resize(1);
  model.evaluate(in, out);
  const double tr = g11 + g22;
  const auto& T = out.stress[0];
  EXPECT_NEAR(T[0][0], c.lambda * tr + 2 * c.mu * g11, 1e-15);
  EXPECT_NEAR(T[1][1], c.lambda * tr + 2 * c.mu * g22, 1e-15);
  EXPECT_NEAR(T[0][1], (c.mu + c.mu_c) * g12 + (c.mu - c.mu_c) * g21, 1e-15);
  EXPECT_NEAR(T[1][0], (c.mu + c.mu_c) * g21 + (c.mu - c.mu_c) * g12, 1e-15);
  // The skew part of T is 2 mu_c times the skew part of gamma: T21 - T12 = 2 mu_c (g21 - g12).
  EXPECT_NEAR(T[1][0] - T[0][1], 2 * c.mu_c * (g21 - g12), 1e-15);
  EXPECT_NEAR(out.couple_stress[0][0], c.B * 0.3, 1e-15);
  EXPECT_NEAR(out.couple_stress[0][1], c.B * -0.2, 1e-15);
}

TEST(MacroConstitutive, InternalLengthGivesBendingModulus) {
  dealii::ParameterHandler prm;
  ModelFactory::declare_parameters(prm);
  prm.enter_subsection("Material model");
  prm.enter_subsection("Linear cosserat");
  prm.set("Shear modulus", "3.0");
  prm.set("Internal length", "0.1");
  prm.leave_subsection();
  prm.leave_subsection();
  auto model = ModelFactory::create(prm);
  const auto* linear = dynamic_cast<const LinearCosserat*>(model.get());
  ASSERT_NE(linear, nullptr);
  EXPECT_NEAR(linear->constants().B, 2 * 3.0 * 0.1 * 0.1, 1e-15); // B = 2 mu l^2
}

TEST(MacroConstitutive, InvalidConstantsAreRejected) {
  dealii::ParameterHandler prm;
  ModelFactory::declare_parameters(prm);
  prm.enter_subsection("Material model");
  prm.enter_subsection("Linear cosserat");
  prm.set("Shear modulus", "0.0");
  prm.leave_subsection();
  prm.leave_subsection();
  EXPECT_THROW(ModelFactory::create(prm), std::invalid_argument);
}

TEST(MacroConstitutive, FiniteDifferenceTangentCheckPasses) {
  for (const char* name : {"linear cosserat", "strain limited cosserat"}) {
    auto model = ModelFactory::create_default(name);
    const ConstitutiveInputs in = name[0] == 'l' ? sample_states() : [] {
      ConstitutiveInputs small = sample_states();
      small.strain[2] *= 0.01; // inside the strain limit
      return small;
    }();
    model->initialize(in.size());
    const TangentCheckResult r = check_tangent(*model, in, 1e-6, 1e-7);
    EXPECT_TRUE(r.passed) << name << ": " << r.max_relative_error << " at " << r.worst_entry;
  }
}

TEST(MacroConstitutive, FiniteDifferenceTangentCheckCatchesWrongTangent) {
  auto model = ModelFactory::create_default("wrong tangent (test)");
  const ConstitutiveInputs in = sample_states();
  model->initialize(in.size());
  const TangentCheckResult r = check_tangent(*model, in, 1e-6, 1e-7);
  EXPECT_FALSE(r.passed);
  // 1 % of (mu - mu_c) = 0.5, relative to the largest tangent entry C_1111 = lambda + 2 mu = 3.
  EXPECT_NEAR(r.max_relative_error, 0.01 * 0.5 / 3.0, 1e-6) << r.worst_entry;
  EXPECT_NE(r.worst_entry.find("dT/dgamma[0][1][1][0]"), std::string::npos) << r.worst_entry;
}

TEST(MacroConstitutive, StrainLimitRaisesConstitutiveFailure) {
  auto model = ModelFactory::create_default("strain limited cosserat");
  ConstitutiveInputs in = sample_states(); // point 2 has |gamma| = 0.3 > 0.01
  ConstitutiveOutputs out;
  out.resize(in.size());
  model->initialize(in.size());
  EXPECT_THROW(model->evaluate(in, out), ConstitutiveFailure);
}
