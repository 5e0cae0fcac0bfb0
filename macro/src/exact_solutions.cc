#include "cosmic/macro/exact_solutions.h"

#include <cmath>

namespace cosmic::macro {

void ExactField::body_load(const CosseratElasticConstants& law, const Point<2>& x, Tensor<1, 2>& b,
                           double& c) const {
  const Tensor<2, 2> H[2] = {hessian(x, 0), hessian(x, 1)};
  const Tensor<1, 2> g0 = gradient(x, 0), g1 = gradient(x, 1), gphi = gradient(x, 2);
  const Tensor<2, 2> Hphi = hessian(x, 2);
  const double eps[2][2] = {{0, 1}, {-1, 0}};
  for (unsigned int i = 0; i < 2; ++i) {
    const double grad_div = H[0][0][i] + H[1][1][i]; // u_k,ki
    const double laplace = H[i][0][0] + H[i][1][1];  // u_i,jj
    const double curl = eps[i][0] * gphi[0] + eps[i][1] * gphi[1];
    b[i] = -((law.lambda + law.mu - law.mu_c) * grad_div + (law.mu + law.mu_c) * laplace +
             2 * law.mu_c * curl);
  }
  const double skew = 2 * law.mu_c * (g1[0] - g0[1] - 2 * value(x, 2)); // T21 - T12
  c = -(law.B * (Hphi[0][0] + Hphi[1][1]) + skew);
}

namespace {
/// f = sin(a x + p) sin(b y + q) and its derivatives.
struct SineProduct {
  double a, p, b, q;
  double value(const Point<2>& x) const { return std::sin(a * x[0] + p) * std::sin(b * x[1] + q); }
  Tensor<1, 2> gradient(const Point<2>& x) const {
    const double sx = std::sin(a * x[0] + p), cx = std::cos(a * x[0] + p);
    const double sy = std::sin(b * x[1] + q), cy = std::cos(b * x[1] + q);
    Tensor<1, 2> g;
    g[0] = a * cx * sy;
    g[1] = b * sx * cy;
    return g;
  }
  Tensor<2, 2> hessian(const Point<2>& x) const {
    const double sx = std::sin(a * x[0] + p), cx = std::cos(a * x[0] + p);
    const double sy = std::sin(b * x[1] + q), cy = std::cos(b * x[1] + q);
    Tensor<2, 2> h;
    h[0][0] = -a * a * sx * sy;
    h[1][1] = -b * b * sx * sy;
    h[0][1] = h[1][0] = a * b * cx * cy;
    return h;
  }
};
const double pi = M_PI;
const SineProduct trig[3] = {
    {pi, 0.3, pi, 0.7}, {1.5 * pi, 1.0, pi, 0.2}, {pi, 0.5, 1.5 * pi, 0.1}};
} // namespace

double TrigonometricField::value(const Point<2>& x, unsigned int c) const {
  return trig[c].value(x);
}
Tensor<1, 2> TrigonometricField::gradient(const Point<2>& x, unsigned int c) const {
  return trig[c].gradient(x);
}
Tensor<2, 2> TrigonometricField::hessian(const Point<2>& x, unsigned int c) const {
  return trig[c].hessian(x);
}

ShearLayerField::ShearLayerField(const CosseratElasticConstants& law, double h, double U)
    : mu_(law.mu), mu_c_(law.mu_c), h_(h) {
  w_ = std::sqrt(4 * law.mu * law.mu_c / (law.B * (law.mu + law.mu_c)));
  tau_ = (mu_ * U / h) / (1 - 2 * mu_c_ * std::tanh(w_ * h / 2) / ((mu_ + mu_c_) * w_ * h));
}

double ShearLayerField::value(const Point<2>& x, unsigned int c) const {
  const double y = x[1], ch = std::cosh(w_ * h_ / 2);
  const double a = tau_ / (2 * mu_);
  if (c == 1)
    return 0.0;
  if (c == 2)
    return -a * (1 - std::cosh(w_ * (y - h_ / 2)) / ch);
  // u(y) = [tau y - 2 mu_c int_0^y phi] / (mu + mu_c), from T_12 = (mu + mu_c) u' + 2 mu_c phi.
  const double int_phi =
      -a * (y - (std::sinh(w_ * (y - h_ / 2)) + std::sinh(w_ * h_ / 2)) / (w_ * ch));
  return (tau_ * y - 2 * mu_c_ * int_phi) / (mu_ + mu_c_);
}

Tensor<1, 2> ShearLayerField::gradient(const Point<2>& x, unsigned int c) const {
  Tensor<1, 2> g;
  if (c == 1)
    return g;
  if (c == 2) {
    g[1] = (tau_ / (2 * mu_)) * w_ * std::sinh(w_ * (x[1] - h_ / 2)) / std::cosh(w_ * h_ / 2);
    return g;
  }
  g[1] = (tau_ - 2 * mu_c_ * value(x, 2)) / (mu_ + mu_c_);
  return g;
}

Tensor<2, 2> ShearLayerField::hessian(const Point<2>& x, unsigned int c) const {
  Tensor<2, 2> H;
  if (c == 1)
    return H;
  if (c == 2) {
    H[1][1] =
        (tau_ / (2 * mu_)) * w_ * w_ * std::cosh(w_ * (x[1] - h_ / 2)) / std::cosh(w_ * h_ / 2);
    return H;
  }
  H[1][1] = -2 * mu_c_ * gradient(x, 2)[1] / (mu_ + mu_c_);
  return H;
}

PureBendingField::PureBendingField(const CosseratElasticConstants& law, double curvature)
    : k_(curvature) {
  const double nu = law.lambda / (2 * (law.lambda + law.mu));
  r_ = nu / (1 - nu);
}

double PureBendingField::value(const Point<2>& x, unsigned int c) const {
  switch (c) {
  case 0:
    return k_ * x[0] * x[1];
  case 1:
    return -0.5 * k_ * (x[0] * x[0] + r_ * x[1] * x[1]);
  default:
    return -k_ * x[0];
  }
}

Tensor<1, 2> PureBendingField::gradient(const Point<2>& x, unsigned int c) const {
  Tensor<1, 2> g;
  switch (c) {
  case 0:
    g[0] = k_ * x[1];
    g[1] = k_ * x[0];
    break;
  case 1:
    g[0] = -k_ * x[0];
    g[1] = -k_ * r_ * x[1];
    break;
  default:
    g[0] = -k_;
  }
  return g;
}

Tensor<2, 2> PureBendingField::hessian(const Point<2>&, unsigned int c) const {
  Tensor<2, 2> H;
  if (c == 0)
    H[0][1] = H[1][0] = k_;
  else if (c == 1) {
    H[0][0] = -k_;
    H[1][1] = -k_ * r_;
  }
  return H;
}

} // namespace cosmic::macro
