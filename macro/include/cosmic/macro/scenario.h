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
#include <utility>
#include <vector>

namespace cosmic::macro {

/// A boundary DoF that a rigid wall holds only while the wall pushes on the body: a unilateral
/// support, as the DEM's side plates, which push the grains but do not pull them. Held, the
/// DoF is constrained to the wall; released, it is free and unloaded. CosseratProblem keeps
/// which supports are released and updates them at the end of each step's Newton iteration
/// (docs/macro.md, "Side walls").
struct UnilateralSupport {
  dealii::types::global_dof_index dof;
  unsigned int wall; ///< the scenario's number of the wall (Scenario::wall_dof)
  /// +1: the wall pushes the body along +x_c (c the DoF's component), -1: along -x_c.
  double direction;
};
/// The unilateral supports that are off their wall, by DoF index (the same set on every rank).
using ReleasedSupports = std::set<dealii::types::global_dof_index>;

class Scenario {
public:
  virtual ~Scenario() = default;

  /// Builds the (coarse) mesh with boundary ids into a serial triangulation; the solver
  /// copies it into its distributed triangulation. Throws with a clear message if the
  /// geometry is invalid.
  virtual void create_mesh(dealii::Triangulation<2>& tria) const = 0;

  /// Refines the distributed mesh locally after its uniform refinements (and before the DoFs
  /// are distributed); nothing by default. Collective.
  virtual void refine_mesh(dealii::Triangulation<2>& /*tria*/) const {}

  /// Adds the Dirichlet constraints at load factor @p t (inhomogeneous) to @p constraints,
  /// which is initialised on the locally relevant DoFs. The unilateral supports in
  /// @p released are left free.
  virtual void add_dirichlet_constraints(const dealii::DoFHandler<2>& dof_handler, double t,
                                         dealii::AffineConstraints<double>& constraints,
                                         const ReleasedSupports& released) const = 0;

  /// The unilateral supports, the same list on every rank (after add_relevant_dofs); none by
  /// default. Collective.
  virtual std::vector<UnilateralSupport>
  unilateral_supports(const dealii::DoFHandler<2>& /*dof_handler*/) const {
    return {};
  }
  /// The DoF whose value is the position of wall @p wall while @p released are off it (a
  /// locally relevant DoF on every rank), or invalid_dof_index for a wall fixed at 0.
  virtual dealii::types::global_dof_index wall_dof(unsigned int /*wall*/,
                                                   const ReleasedSupports& /*released*/) const {
    return dealii::numbers::invalid_dof_index;
  }
  /// Point forces on DoFs at load factor @p t, as (DoF, force) pairs (e.g. the load of a rigid
  /// wall on the DoF its supports are tied to); none by default.
  virtual std::vector<std::pair<dealii::types::global_dof_index, double>>
  nodal_loads(double /*t*/, const ReleasedSupports& /*released*/) const {
    return {};
  }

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
