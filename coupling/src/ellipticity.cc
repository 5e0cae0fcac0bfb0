// Loss of ellipticity of a Cosserat tangent over the band normals (ellipticity.h).
#include <cmath>
#include <cosmic/coupling/ellipticity.h>

namespace cosmic::coupling {

Eigen::Matrix2d acoustic_tensor(const Eigen::Matrix4d& c, double theta) {
  const double n[2] = {std::cos(theta), std::sin(theta)};
  Eigen::Matrix2d q = Eigen::Matrix2d::Zero();
  for (int i = 0; i < 2; ++i)
    for (int k = 0; k < 2; ++k)
      for (int j = 0; j < 2; ++j)
        for (int l = 0; l < 2; ++l)
          q(i, k) += c(2 * i + j, 2 * k + l) * n[j] * n[l];
  return q;
}

namespace {

/// 2 det Q / |Q|_F²: in [-1, 1] since |det Q| = s1 s2 <= (s1² + s2²) / 2; 1 for a zero Q, whose
/// normal has nothing to lose.
double ratio(const Eigen::Matrix4d& c, double theta) {
  const Eigen::Matrix2d q = acoustic_tensor(c, theta);
  const double f = q.squaredNorm();
  return f > 0 ? 2 * q.determinant() / f : 1.0;
}

} // namespace

Ellipticity ellipticity(const Eigen::Matrix4d& c) {
  constexpr int samples = 360;
  const double pi = std::acos(-1.0), h = pi / samples;
  Ellipticity e;
  int best = 0;
  e.indicator = ratio(c, 0.0);
  for (int s = 1; s < samples; ++s) {
    const double r = ratio(c, s * h);
    if (r < e.indicator) {
      e.indicator = r;
      best = s;
    }
  }
  // Golden section in [θ_best - h, θ_best + h]: Q(n) is quadratic in n, the ratio smooth in θ.
  const double g = 0.5 * (std::sqrt(5.0) - 1);
  double a = (best - 1) * h, b = (best + 1) * h;
  double x1 = b - g * (b - a), x2 = a + g * (b - a);
  double f1 = ratio(c, x1), f2 = ratio(c, x2);
  for (int it = 0; it < 40; ++it) {
    if (f1 < f2) {
      b = x2;
      x2 = x1;
      f2 = f1;
      x1 = b - g * (b - a);
      f1 = ratio(c, x1);
    } else {
      a = x1;
      x1 = x2;
      f1 = f2;
      x2 = a + g * (b - a);
      f2 = ratio(c, x2);
    }
  }
  const double x = f1 < f2 ? x1 : x2, f = std::min(f1, f2);
  if (f < e.indicator) {
    e.indicator = f;
    e.normal_angle = x;
  } else {
    e.normal_angle = best * h;
  }
  e.normal_angle = std::fmod(std::fmod(e.normal_angle, pi) + pi, pi);
  return e;
}

} // namespace cosmic::coupling
