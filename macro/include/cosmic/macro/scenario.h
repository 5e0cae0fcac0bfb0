#pragma once
#include <deal.II/base/index_set.h>
/**
 * @file
 * A boundary-value problem for the Cosserat solver: mesh, supports and loads as functions
 * of the load factor t in [0, 1]. The biaxial specimen and the verification problems
 * (manufactured solution, shear layer, pure bending) implement it.
 *
 * Components of the FE field: 0 = u1, 1 = u2, 2 = phi (see constitutive_model.h for the
 * sign conventions).
 */
#include <deal.II/base/point.h>
#include <deal.II/base/tensor.h>
#include <deal.II/base/types.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/grid/tria.h>
#include <deal.II/lac/affine_constraints.h>
#include <set>

namespace cosmic::macro {

class Scenario {
public:
  virtual ~Scenario() = default;

  /// Builds the (coarse) mesh with boundary ids into a serial triangulation; the solver
  /// copies it into its distributed triangulation. Throws with a clear message if the
  /// geometry is invalid.
  virtual void create_mesh(dealii::Triangulation<2>& tria) const = 0;

  /// Adds the Dirichlet constraints at load factor @p t (inhomogeneous) to @p constraints,
  /// which is initialised on the locally relevant DoFs.
  virtual void add_dirichlet_constraints(const dealii::DoFHandler<2>& dof_handler, double t,
                                         dealii::AffineConstraints<double>& constraints) const = 0;

  /// DoFs the constraints refer to beyond the locally relevant ones of this rank (e.g. the one
  /// DoF a rigid wall's displacements are tied to); added to the ghosted set. Collective.
  virtual void add_relevant_dofs(const dealii::DoFHandler<2>& /*dof_handler*/,
                                 dealii::IndexSet& /*relevant*/) const {}

  /// Boundary ids that carry a prescribed traction and/or couple traction.
  virtual std::set<dealii::types::boundary_id> loaded_boundaries() const { return {}; }

  /// Traction t (force per area) and couple traction on a loaded boundary, at x with outward
  /// normal n, load factor t.
  virtual void boundary_load(dealii::types::boundary_id /*id*/, const dealii::Point<2>& /*x*/,
                             const dealii::Tensor<1, 2>& /*normal*/, double /*t*/,
                             dealii::Tensor<1, 2>& traction, double& couple_traction) const {
    traction = 0;
    couple_traction = 0;
  }

  /// Strain per unit load factor that sets the time of rate terms (the Newton step's viscous
  /// regularization, docs/macro.md): a rate is d/dt over t = load factor times this. 1 by
  /// default; the biaxial specimen gives its final platen strain, so that a viscosity eta adds
  /// eta to the stress of homogeneous compression at the platens' rate.
  virtual double strain_per_load_factor() const { return 1.0; }

  virtual bool has_body_load() const { return false; }
  /// Body force b and body couple c at x, load factor t.
  virtual void body_load(const dealii::Point<2>& /*x*/, double /*t*/, dealii::Tensor<1, 2>& b,
                         double& c) const {
    b = 0;
    c = 0;
  }
};

} // namespace cosmic::macro
