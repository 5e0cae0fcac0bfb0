#pragma once
/**
 * @file
 * The biaxial specimen (docs/method.md §2, seed §6.2) as a continuum boundary-value problem.
 *
 * Boundary ids: 0 = left (x = x_min), 1 = right, 2 = bottom platen (y = y_min), 3 = top
 * platen. They are assigned geometrically after the mesh is built, for the generated
 * rectangle and for a gmsh mesh alike, so a gmsh file needs no particular physical tags.
 *
 * - bottom platen: u2 = 0; top platen: u2 = t * (Platen displacement), t the load factor
 *   (negative displacement = compression);
 * - rough platens: also u1 = 0 on both; smooth: u1 free, except u1 = 0 at the bottom-left
 *   corner to remove the rigid translation;
 * - rotation on the platens: free, or phi = 0;
 * - lateral faces: traction -p n (confining pressure p >= 0), at full value for every t,
 *   so the state at t = 0 is the confined specimen before axial loading;
 * - side walls `membrane` (default): the lateral faces deform freely under the pressure;
 *   `rigid`, as the plates of the DEM box: u1 = 0 on the left face, and u1 on the right face
 *   is one unknown (every u1 DoF of the face tied to one of them), loaded by the pressure
 *   times the height. Needs smooth platens. Their contact is `bonded` (every u1 DoF of the
 *   faces stays on its wall) or `unilateral`, as the DEM's plates, which push the grains but do
 *   not pull them: each u1 DoF of the faces is a UnilateralSupport, and the right wall's force
 *   p H acts on the DoF its held supports are tied to (nodal_loads), not on the faces.
 */
#include "cosmic/macro/scenario.h"

#include <cmath>
#include <deal.II/base/parameter_handler.h>
#include <string>

namespace cosmic::macro {

/// The macro specimen: geometry, mesh and boundary conditions (`subsection Geometry` and
/// `Boundary conditions`). The DEM specimen's parameters are micro::BiaxialParameters.
struct BiaxialSpecimen {
  std::string mesh_source = "rectangle"; ///< rectangle | gmsh
  std::string mesh_file;
  double width = 1.0, height = 2.0; ///< [m]
  unsigned int cells_x = 5, cells_y = 10;
  unsigned int global_refinements = 0;
  unsigned int corner_refinements = 0; ///< extra refinements of the cells at the four corners
  bool rough_platens = true;
  bool fixed_platen_rotation = false;
  bool rigid_side_walls = false;
  bool unilateral_side_walls = false; ///< with rigid side walls: push, do not pull
  double confining_pressure = 0.0;    ///< p [Pa]
  double platen_displacement = -0.01; ///< final top displacement [m]

  /// `subsection Geometry` and `subsection Boundary conditions`.
  static void declare_parameters(dealii::ParameterHandler& prm);
  void parse_parameters(dealii::ParameterHandler& prm);
};

class BiaxialScenario : public Scenario {
public:
  enum Boundary : dealii::types::boundary_id { left = 0, right = 1, bottom = 2, top = 3 };

  explicit BiaxialScenario(const BiaxialSpecimen& p) : p_(p) {}

  void create_mesh(dealii::Triangulation<2>& tria) const override;
  /// Corner refinements: the active cells with a vertex at a corner of the specimen, refined
  /// that many times (hanging nodes; each refinement halves the corner cell).
  void refine_mesh(dealii::Triangulation<2>& tria) const override;
  void add_dirichlet_constraints(const dealii::DoFHandler<2>& dof_handler, double t,
                                 dealii::AffineConstraints<double>& constraints,
                                 const ReleasedSupports& released) const override;
  void add_relevant_dofs(const dealii::DoFHandler<2>& dof_handler,
                         dealii::IndexSet& relevant) const override;
  std::vector<UnilateralSupport>
  unilateral_supports(const dealii::DoFHandler<2>& dof_handler) const override;
  /// The right wall: its first held u1 DoF (throws if none is held); the left wall is fixed.
  dealii::types::global_dof_index wall_dof(unsigned int wall,
                                           const ReleasedSupports& released) const override;
  std::vector<std::pair<dealii::types::global_dof_index, double>>
  nodal_loads(double t, const ReleasedSupports& released) const override;
  std::set<dealii::types::boundary_id> loaded_boundaries() const override {
    if (p_.rigid_side_walls && p_.unilateral_side_walls)
      return {};
    return {left, right};
  }
  void boundary_load(dealii::types::boundary_id id, const dealii::Point<2>& x,
                     const dealii::Tensor<1, 2>& normal, double t, dealii::Tensor<1, 2>& traction,
                     double& couple_traction) const override;
  /// The final platen strain |platen displacement| / height (after create_mesh).
  double strain_per_load_factor() const override {
    return height_ > 0 && p_.platen_displacement != 0 ? std::abs(p_.platen_displacement) / height_
                                                      : 1.0;
  }

  /// Specimen size, known after create_mesh (from the mesh's bounding box).
  double width() const { return width_; }
  double height() const { return height_; }
  const BiaxialSpecimen& parameters() const { return p_; }

private:
  BiaxialSpecimen p_;
  mutable double width_ = 0, height_ = 0;
  mutable dealii::Point<2> lower_left_;
  /// Rigid side walls: the u1 DoFs of the left and right faces, sorted, on every rank (from
  /// add_relevant_dofs).
  mutable std::vector<dealii::types::global_dof_index> left_wall_dofs_, right_wall_dofs_;
};

} // namespace cosmic::macro
