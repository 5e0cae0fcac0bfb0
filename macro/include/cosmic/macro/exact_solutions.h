#pragma once
/**
 * @file
 * Closed-form Cosserat fields for verification (docs/method.md §4), with the body force and
 * body couple that make them exact for the linear law:
 *
 *   b_i = -[(lambda + mu - mu_c) u_k,ki + (mu + mu_c) u_i,jj + 2 mu_c eps_ij phi,j],
 *   c   = -[B phi,jj + T_21 - T_12],  T_21 - T_12 = 2 mu_c (u_2,1 - u_1,2 - 2 phi),
 *
 * from T_ij,j + b_i = 0 and m_j,j + T_21 - T_12 + c = 0. Components: 0 = u1, 1 = u2, 2 = phi.
 */
#include "cosmic/macro/linear_cosserat.h"

#include <deal.II/base/function.h>
#include <memory>

namespace cosmic::macro {

/// A smooth field (u1, u2, phi) with first and second derivatives.
class ExactField {
public:
  virtual ~ExactField() = default;
  virtual double value(const Point<2>& x, unsigned int component) const = 0;
  virtual Tensor<1, 2> gradient(const Point<2>& x, unsigned int component) const = 0;
  virtual Tensor<2, 2> hessian(const Point<2>& x, unsigned int component) const = 0;

  /// Body force and couple that make this field an equilibrium state of @p law.
  void body_load(const CosseratElasticConstants& law, const Point<2>& x, Tensor<1, 2>& b,
                 double& c) const;
};

/// Manufactured solution: products of sines with incommensurate phases, so that no
/// component is polynomial or vanishes on the boundary.
class TrigonometricField : public ExactField {
public:
  double value(const Point<2>& x, unsigned int component) const override;
  Tensor<1, 2> gradient(const Point<2>& x, unsigned int component) const override;
  Tensor<2, 2> hessian(const Point<2>& x, unsigned int component) const override;
};

/// Simple shear of the layer 0 <= y <= h: u = (u(y), 0), phi(y), u(0) = phi(0) = phi(h) = 0,
/// u(h) = U (docs/method.md §4; lambda plays no role).
class ShearLayerField : public ExactField {
public:
  ShearLayerField(const CosseratElasticConstants& law, double h, double U);
  /// Shear stress T_12, constant through the layer.
  double shear_stress() const { return tau_; }
  double value(const Point<2>& x, unsigned int component) const override;
  Tensor<1, 2> gradient(const Point<2>& x, unsigned int component) const override;
  Tensor<2, 2> hessian(const Point<2>& x, unsigned int component) const override;

private:
  double mu_, mu_c_, h_, w_, tau_;
};

/// Pure bending: u1 = k x y, u2 = -(k/2)(x^2 + nu/(1-nu) y^2), phi = -k x, with the
/// plane-strain Poisson ratio nu = lambda / (2 (lambda + mu)). T11 = E' k y, m_1 = -B k,
/// everything else zero, no body load; exactly representable by Q2 / Q1.
class PureBendingField : public ExactField {
public:
  PureBendingField(const CosseratElasticConstants& law, double curvature);
  double value(const Point<2>& x, unsigned int component) const override;
  Tensor<1, 2> gradient(const Point<2>& x, unsigned int component) const override;
  Tensor<2, 2> hessian(const Point<2>& x, unsigned int component) const override;

private:
  double k_, r_; ///< curvature, nu / (1 - nu)
};

/// An ExactField times a factor, as a 3-component dealii::Function (boundary values, errors).
class ExactFunction : public dealii::Function<2> {
public:
  ExactFunction(std::shared_ptr<const ExactField> field, double factor = 1.0)
      : dealii::Function<2>(3), field_(std::move(field)), factor_(factor) {}
  double value(const Point<2>& x, unsigned int component = 0) const override {
    return factor_ * field_->value(x, component);
  }
  Tensor<1, 2> gradient(const Point<2>& x, unsigned int component = 0) const override {
    return factor_ * field_->gradient(x, component);
  }

private:
  std::shared_ptr<const ExactField> field_;
  double factor_;
};

} // namespace cosmic::macro
