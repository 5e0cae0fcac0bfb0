#pragma once
/**
 * @file
 * A verification problem on a rectangle: the exact field times the load factor t is imposed
 * on the whole boundary (all components), and the body force / couple that make it exact for
 * the linear law are applied. Used for the manufactured solution, the shear layer (exact u,
 * phi on the side faces, as docs/method.md suggests) and pure bending.
 */
#include "cosmic/macro/exact_solutions.h"
#include "cosmic/macro/scenario.h"

#include <memory>

namespace cosmic::macro {

class ExactSolutionScenario : public Scenario {
public:
  ExactSolutionScenario(std::shared_ptr<const ExactField> field,
                        const CosseratElasticConstants& law, const Point<2>& lower,
                        const Point<2>& upper, unsigned int cells_x, unsigned int cells_y)
      : field_(std::move(field)), law_(law), lower_(lower), upper_(upper), nx_(cells_x),
        ny_(cells_y) {}

  void create_mesh(dealii::Triangulation<2>& tria) const override;
  void add_dirichlet_constraints(const dealii::DoFHandler<2>& dof_handler, double t,
                                 dealii::AffineConstraints<double>& constraints,
                                 const ReleasedSupports& released) const override;
  bool has_body_load() const override { return true; }
  void body_load(const Point<2>& x, double t, Tensor<1, 2>& b, double& c) const override {
    field_->body_load(law_, x, b, c);
    b *= t;
    c *= t;
  }
  const std::shared_ptr<const ExactField>& field() const { return field_; }

private:
  std::shared_ptr<const ExactField> field_;
  CosseratElasticConstants law_;
  Point<2> lower_, upper_;
  unsigned int nx_, ny_;
};

} // namespace cosmic::macro
