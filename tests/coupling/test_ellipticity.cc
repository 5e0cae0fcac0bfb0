// Loss of ellipticity (ellipticity.h) against closed forms: isotropic Cosserat elasticity, whose
// acoustic tensor (μ + μ_c) I + (λ + μ − μ_c) n ⊗ n does not depend on n, and plane-strain J2
// plasticity with associated flow, which loses ellipticity at a zero hardening modulus on bands
// at 45° to the principal axes.
#include <cmath>
#include <cosmic/coupling/ellipticity.h>
#include <gtest/gtest.h>

using cosmic::coupling::acoustic_tensor;
using cosmic::coupling::ellipticity;

namespace {

/// Row or column of component (i, j) in the tangent's order (11, 12, 21, 22).
int at(int i, int j) {
  return 2 * i + j;
}

Eigen::Matrix4d isotropic_cosserat(double lambda, double mu, double mu_c) {
  Eigen::Matrix4d c = Eigen::Matrix4d::Zero();
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j)
      for (int k = 0; k < 2; ++k)
        for (int l = 0; l < 2; ++l)
          c(at(i, j), at(k, l)) = lambda * (i == j) * (k == l) + (mu + mu_c) * (i == k) * (j == l) +
                                  (mu - mu_c) * (i == l) * (j == k);
  return c;
}

/// Plane-strain J2 flow theory, associated, hardening modulus h, loaded along the deviatoric
/// direction N = diag(1, -1) / sqrt(2): C = C_e - (C_e N)(N C_e) / (N C_e N + h).
Eigen::Matrix4d j2_plastic(double lambda, double mu, double h) {
  const Eigen::Matrix4d ce = isotropic_cosserat(lambda, mu, 0.0);
  Eigen::Vector4d n = Eigen::Vector4d::Zero();
  n(at(0, 0)) = 1 / std::sqrt(2.0);
  n(at(1, 1)) = -1 / std::sqrt(2.0);
  const Eigen::Vector4d a = ce * n;
  return ce - a * a.transpose() / (n.dot(a) + h);
}

} // namespace

TEST(Ellipticity, AcousticTensorOfIsotropicCosseratElasticity) {
  const double lambda = 2.0, mu = 1.0, mu_c = 0.3;
  const Eigen::Matrix4d c = isotropic_cosserat(lambda, mu, mu_c);
  for (double theta : {0.0, 0.4, 1.1, 2.9}) {
    const Eigen::Vector2d n(std::cos(theta), std::sin(theta));
    const Eigen::Matrix2d expected =
        (mu + mu_c) * Eigen::Matrix2d::Identity() + (lambda + mu - mu_c) * n * n.transpose();
    EXPECT_LT((acoustic_tensor(c, theta) - expected).norm(), 1e-14);
  }
  // det = (μ + μ_c)(λ + 2μ), |Q|² = (μ + μ_c)² + (λ + 2μ)², for every normal.
  const double a = mu + mu_c, b = lambda + 2 * mu;
  EXPECT_NEAR(ellipticity(c).indicator, 2 * a * b / (a * a + b * b), 1e-12);
  // A negative shear modulus loses ellipticity for every normal.
  EXPECT_LT(ellipticity(isotropic_cosserat(lambda, -0.5, 0.3)).indicator, 0);
}

TEST(Ellipticity, PlaneStrainJ2LosesItAtZeroHardeningOnBandsAt45Degrees) {
  const double lambda = 2.0, mu = 1.0, pi = std::acos(-1.0);
  const auto e0 = ellipticity(j2_plastic(lambda, mu, 0.0));
  EXPECT_NEAR(e0.indicator, 0.0, 1e-10);
  EXPECT_NEAR(std::min(std::abs(e0.normal_angle - pi / 4), std::abs(e0.normal_angle - 3 * pi / 4)),
              0.0, 1e-6);
  EXPECT_GT(ellipticity(j2_plastic(lambda, mu, 0.01)).indicator, 1e-3);
  const auto soft = ellipticity(j2_plastic(lambda, mu, -0.01));
  EXPECT_LT(soft.indicator, -1e-3);
  EXPECT_NEAR(
      std::min(std::abs(soft.normal_angle - pi / 4), std::abs(soft.normal_angle - 3 * pi / 4)), 0.0,
      1e-6);
}

TEST(Ellipticity, MinimumMatchesAFineScanOfAnAnisotropicTangent) {
  // A non-symmetric, anisotropic tangent: the refined minimum against 200 000 angles.
  Eigen::Matrix4d c = j2_plastic(1.5, 1.0, -0.02);
  c(at(0, 1), at(1, 1)) += 0.3;
  c(at(1, 0), at(0, 0)) -= 0.2;
  c(at(0, 0), at(0, 1)) += 0.15;
  const auto e = ellipticity(c);
  const double pi = std::acos(-1.0);
  double best = 2, where = 0;
  for (int s = 0; s < 200000; ++s) {
    const double theta = pi * s / 200000;
    const Eigen::Matrix2d q = acoustic_tensor(c, theta);
    const double r = 2 * q.determinant() / q.squaredNorm();
    if (r < best) {
      best = r;
      where = theta;
    }
  }
  EXPECT_LE(e.indicator, best + 1e-12);
  EXPECT_NEAR(e.indicator, best, 1e-9);
  EXPECT_NEAR(e.normal_angle, where, 1e-4);
  EXPECT_GE(e.normal_angle, 0);
  EXPECT_LT(e.normal_angle, pi);
}
