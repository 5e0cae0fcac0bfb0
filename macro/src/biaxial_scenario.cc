#include "cosmic/macro/biaxial_scenario.h"

#include <algorithm>
#include <cmath>
#include <deal.II/base/function.h>
#include <deal.II/base/mpi.h>
#include <deal.II/fe/fe.h>
#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/grid_in.h>
#include <deal.II/grid/grid_tools.h>
#include <deal.II/numerics/vector_tools.h>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace cosmic::macro {

using namespace dealii;

void BiaxialSpecimen::declare_parameters(ParameterHandler& prm) {
  prm.enter_subsection("Geometry");
  prm.declare_entry("Mesh source", "rectangle", Patterns::Selection("rectangle|gmsh"),
                    "rectangle: a structured mesh of Width x Height with Cells in x/y; gmsh: "
                    "read Mesh file (gmsh .msh, quadrilaterals); its bounding box must be the "
                    "specimen rectangle.");
  prm.declare_entry("Mesh file", "", Patterns::Anything(),
                    "gmsh mesh file, used if Mesh source = gmsh (relative to the working "
                    "directory).");
  prm.declare_entry("Width", "1.0", Patterns::Double(0.0, 1e300),
                    "Specimen width along x [m], > 0.");
  prm.declare_entry("Height", "2.0", Patterns::Double(0.0, 1e300),
                    "Specimen height along y [m], > 0.");
  prm.declare_entry("Cells in x", "5", Patterns::Integer(1, 100000), "Coarse cells along x [-].");
  prm.declare_entry("Cells in y", "10", Patterns::Integer(1, 100000), "Coarse cells along y [-].");
  prm.declare_entry("Global refinements", "0", Patterns::Integer(0, 12),
                    "Uniform refinements of the coarse mesh [-].");
  prm.declare_entry("Corner refinements", "0", Patterns::Integer(0, 12),
                    "Refinements of the cells at the four corners of the specimen, after the "
                    "uniform ones: each halves the corner cell and its neighbours follow, with "
                    "hanging nodes [-].");
  prm.leave_subsection();

  prm.enter_subsection("Boundary conditions");
  prm.declare_entry("Platens", "rough", Patterns::Selection("rough|smooth"),
                    "rough: u1 = 0 on both platens; smooth: u1 free on the platens (u1 = 0 at "
                    "the bottom-left corner only).");
  prm.declare_entry("Platen rotation", "free", Patterns::Selection("free|fixed"),
                    "free: no condition on phi; fixed: phi = 0 on both platens.");
  prm.declare_entry("Confining pressure", "0.0", Patterns::Double(0.0, 1e300),
                    "Pressure p >= 0 on the lateral faces, traction -p n [Pa]; applied in full "
                    "from load factor 0.");
  prm.declare_entry("Platen displacement", "-0.01", Patterns::Double(-1e300, 1e300),
                    "Final vertical displacement of the top platen [m]; negative = compression.");
  prm.declare_entry("Side walls", "membrane", Patterns::Selection("membrane|rigid"),
                    "membrane: the lateral faces deform freely under the pressure; rigid: as the "
                    "DEM's side plates, u1 = 0 on the left face and one uniform u1 on the right "
                    "face, loaded by p times the height (needs Platens = smooth).");
  prm.declare_entry("Side wall contact", "bonded", Patterns::Selection("bonded|unilateral"),
                    "With rigid side walls: bonded, every u1 DoF of a lateral face stays on its "
                    "wall; unilateral, as the DEM's plates, which push the grains but do not "
                    "pull them: a DoF whose wall would pull it is released (free and unloaded) "
                    "and held again where it would pass through the wall (docs/macro.md).");
  prm.leave_subsection();
}

void BiaxialSpecimen::parse_parameters(ParameterHandler& prm) {
  prm.enter_subsection("Geometry");
  mesh_source = prm.get("Mesh source");
  mesh_file = prm.get("Mesh file");
  width = prm.get_double("Width");
  height = prm.get_double("Height");
  cells_x = prm.get_integer("Cells in x");
  cells_y = prm.get_integer("Cells in y");
  global_refinements = prm.get_integer("Global refinements");
  corner_refinements = prm.get_integer("Corner refinements");
  prm.leave_subsection();
  prm.enter_subsection("Boundary conditions");
  rough_platens = prm.get("Platens") == "rough";
  fixed_platen_rotation = prm.get("Platen rotation") == "fixed";
  confining_pressure = prm.get_double("Confining pressure");
  platen_displacement = prm.get_double("Platen displacement");
  rigid_side_walls = prm.get("Side walls") == "rigid";
  unilateral_side_walls = prm.get("Side wall contact") == "unilateral";
  prm.leave_subsection();
  if (rigid_side_walls && rough_platens)
    throw std::invalid_argument("Boundary conditions/Side walls = rigid needs Boundary "
                                "conditions/Platens = smooth (a rough platen would hold the "
                                "wall)");
}

void BiaxialScenario::create_mesh(Triangulation<2>& tria) const {
  if (p_.mesh_source == "rectangle") {
    if (!(p_.width > 0) || !(p_.height > 0))
      throw std::invalid_argument("degenerate geometry: Geometry/Width and Geometry/Height must "
                                  "be > 0 (got " +
                                  std::to_string(p_.width) + " x " + std::to_string(p_.height) +
                                  ")");
    GridGenerator::subdivided_hyper_rectangle(tria, {p_.cells_x, p_.cells_y}, Point<2>(0, 0),
                                              Point<2>(p_.width, p_.height));
  } else {
    const std::string& file = p_.mesh_file;
    if (file.empty())
      throw std::invalid_argument("Geometry/Mesh source = gmsh but Geometry/Mesh file is empty");
    if (!std::filesystem::is_regular_file(file))
      throw std::runtime_error("mesh file '" + file + "' does not exist or is not a file");
    std::ifstream in(file);
    // Read into a serial triangulation first: it takes triangles too, which are then refused
    // by name (p4est, behind the distributed one, crashes on them).
    Triangulation<2> serial;
    GridIn<2> grid_in;
    grid_in.attach_triangulation(serial);
    try {
      grid_in.read_msh(in);
    } catch (const std::exception& e) {
      throw std::runtime_error("cannot read gmsh mesh '" + file + "' (malformed?): " + e.what());
    }
    if (serial.n_active_cells() == 0)
      throw std::runtime_error("gmsh mesh '" + file + "' contains no quadrilateral cells");
    if (!serial.all_reference_cells_are_hyper_cube())
      throw std::runtime_error("gmsh mesh '" + file +
                               "' has cells that are not quadrilaterals (triangles?); the "
                               "Cosserat model needs a mesh of quadrilaterals only");
    tria.copy_triangulation(serial);
  }

  // Degenerate cells (zero or negative area) make the Jacobian singular: refuse them here
  // with a message rather than fail later inside the assembly.
  for (const auto& cell : tria.active_cell_iterators())
    if (!(cell->measure() > 0))
      throw std::runtime_error("degenerate geometry: cell " + std::to_string(cell->index()) +
                               " at " +
                               [&] {
                                 std::ostringstream s;
                                 s << cell->center();
                                 return s.str();
                               }() +
                               " has non-positive area");

  const auto box = GridTools::compute_bounding_box(tria);
  const Point<2> lo = box.get_boundary_points().first, hi = box.get_boundary_points().second;
  width_ = hi[0] - lo[0];
  height_ = hi[1] - lo[1];
  lower_left_ = lo;
  if (!(width_ > 0) || !(height_ > 0))
    throw std::runtime_error("degenerate geometry: the mesh has zero width or height");
  // Small strains: a platen travel past half the height is a mistake, not a load.
  if (!(std::abs(p_.platen_displacement) <= 0.5 * height_))
    throw std::invalid_argument(
        "Boundary conditions/Platen displacement = " + std::to_string(p_.platen_displacement) +
        " m is more than half the specimen height (" + std::to_string(height_) + " m)");

  // Classify every boundary face by the side of the bounding box it lies on.
  const double tol = 1e-8 * std::max(width_, height_);
  unsigned int count[4] = {0, 0, 0, 0};
  for (const auto& face : tria.active_face_iterators()) {
    if (!face->at_boundary())
      continue;
    const Point<2> c = face->center();
    types::boundary_id id;
    if (std::abs(c[1] - lo[1]) < tol)
      id = bottom;
    else if (std::abs(c[1] - hi[1]) < tol)
      id = top;
    else if (std::abs(c[0] - lo[0]) < tol)
      id = left;
    else if (std::abs(c[0] - hi[0]) < tol)
      id = right;
    else {
      std::ostringstream s;
      s << "mesh boundary is not the rectangle of its bounding box: boundary face at " << c;
      throw std::runtime_error(s.str());
    }
    face->set_boundary_id(id);
    ++count[id];
  }
  for (unsigned int i = 0; i < 4; ++i)
    if (count[i] == 0)
      throw std::runtime_error("degenerate geometry: a side of the specimen has no faces");
}

void BiaxialScenario::refine_mesh(Triangulation<2>& tria) const {
  if (p_.corner_refinements == 0)
    return;
  // The specimen's rectangle, as create_mesh found it.
  const Point<2> lo = lower_left_, hi = lower_left_ + Point<2>(width_, height_);
  const double tol = 1e-8 * std::max(width_, height_);
  const auto at_corner = [&](const Point<2>& v) {
    return (std::abs(v[0] - lo[0]) < tol || std::abs(v[0] - hi[0]) < tol) &&
           (std::abs(v[1] - lo[1]) < tol || std::abs(v[1] - hi[1]) < tol);
  };
  for (unsigned int r = 0; r < p_.corner_refinements; ++r) {
    for (const auto& cell : tria.active_cell_iterators())
      if (cell->is_locally_owned())
        for (const unsigned int v : cell->vertex_indices())
          if (at_corner(cell->vertex(v)))
            cell->set_refine_flag();
    tria.execute_coarsening_and_refinement();
  }
}

namespace {
/// The u1 DoFs on the faces with boundary id `id` of the non-artificial cells of this rank.
std::vector<types::global_dof_index> u1_dofs_on(const DoFHandler<2>& dof_handler,
                                                types::boundary_id id) {
  const FiniteElement<2>& fe = dof_handler.get_fe();
  std::vector<types::global_dof_index> dofs(fe.n_dofs_per_face()), out;
  for (const auto& cell : dof_handler.active_cell_iterators())
    if (!cell->is_artificial())
      for (const auto& face : cell->face_iterators())
        if (face->at_boundary() && face->boundary_id() == id) {
          face->get_dof_indices(dofs);
          for (unsigned int k = 0; k < dofs.size(); ++k)
            if (fe.face_system_to_component_index(k).first == 0)
              out.push_back(dofs[k]);
        }
  return out;
}
} // namespace

void BiaxialScenario::add_dirichlet_constraints(const DoFHandler<2>& dof_handler, double t,
                                                AffineConstraints<double>& constraints,
                                                const ReleasedSupports& released) const {
  const FiniteElement<2>& fe = dof_handler.get_fe();
  const FEValuesExtractors::Scalar u1(0), u2(1), phi(2);
  const Functions::ZeroFunction<2> zero(3);
  const Functions::ConstantFunction<2> lowered(
      std::vector<double>{0.0, t * p_.platen_displacement, 0.0});
  VectorTools::interpolate_boundary_values(dof_handler, bottom, zero, constraints,
                                           fe.component_mask(u2));
  VectorTools::interpolate_boundary_values(dof_handler, top, lowered, constraints,
                                           fe.component_mask(u2));
  if (p_.rough_platens)
    for (const types::boundary_id id : {bottom, top})
      VectorTools::interpolate_boundary_values(dof_handler, id, zero, constraints,
                                               fe.component_mask(u1));
  if (p_.fixed_platen_rotation)
    for (const types::boundary_id id : {bottom, top})
      VectorTools::interpolate_boundary_values(dof_handler, id, zero, constraints,
                                               fe.component_mask(phi));
  if (p_.rigid_side_walls) {
    if (p_.rough_platens)
      throw std::invalid_argument("rigid side walls need smooth platens");
    // Left wall fixed (this also removes the rigid translation), right wall: one unknown, the
    // value of its first held DoF. Released unilateral supports stay free.
    const auto master = wall_dof(right, released);
    const auto hold = [&](types::global_dof_index dof) {
      return !released.count(dof) && constraints.can_store_line(dof) &&
             !constraints.is_constrained(dof);
    };
    for (const auto dof : u1_dofs_on(dof_handler, left))
      if (hold(dof))
        constraints.add_line(dof);
    for (const auto dof : u1_dofs_on(dof_handler, right))
      if (dof != master && hold(dof)) {
        constraints.add_line(dof);
        constraints.add_entry(dof, master, 1.0);
      }
  } else if (!p_.rough_platens) {
    // Smooth platens leave a rigid horizontal translation: pin u1 at the bottom-left corner.
    const double tol = 1e-8 * std::max(width_, height_);
    for (const auto& cell : dof_handler.active_cell_iterators())
      if (!cell->is_artificial())
        for (const unsigned int v : cell->vertex_indices())
          if (cell->vertex(v).distance(lower_left_) < tol) {
            // At a vertex, FESystem orders the DoFs by component: u1, u2, phi.
            const auto dof = cell->vertex_dof_index(v, 0);
            if (constraints.can_store_line(dof) && !constraints.is_constrained(dof))
              constraints.add_line(dof);
          }
  }
}

void BiaxialScenario::add_relevant_dofs(const DoFHandler<2>& dof_handler,
                                        IndexSet& relevant) const {
  if (!p_.rigid_side_walls)
    return;
  // The u1 DoFs of both lateral faces, sorted, the same list on every rank.
  const auto gather = [&](types::boundary_id id) {
    std::vector<types::global_dof_index> local = u1_dofs_on(dof_handler, id), all;
    for (const auto& part : Utilities::MPI::all_gather(dof_handler.get_communicator(), local))
      all.insert(all.end(), part.begin(), part.end());
    std::sort(all.begin(), all.end());
    all.erase(std::unique(all.begin(), all.end()), all.end());
    return all;
  };
  left_wall_dofs_ = gather(left);
  right_wall_dofs_ = gather(right);
  if (right_wall_dofs_.empty())
    throw std::runtime_error("rigid side walls: the right face has no DoFs");
  // The right wall's position is the value of its first held DoF: bonded, always the smallest;
  // unilateral, any of them.
  if (p_.unilateral_side_walls)
    for (const auto dof : right_wall_dofs_)
      relevant.add_index(dof);
  else
    relevant.add_index(right_wall_dofs_.front());
  relevant.compress();
}

std::vector<UnilateralSupport>
BiaxialScenario::unilateral_supports(const DoFHandler<2>& /*dof_handler*/) const {
  std::vector<UnilateralSupport> supports;
  if (!(p_.rigid_side_walls && p_.unilateral_side_walls))
    return supports;
  for (const auto dof : left_wall_dofs_)
    supports.push_back({dof, left, +1.0});
  for (const auto dof : right_wall_dofs_)
    supports.push_back({dof, right, -1.0});
  return supports;
}

types::global_dof_index BiaxialScenario::wall_dof(unsigned int wall,
                                                  const ReleasedSupports& released) const {
  if (wall != right || !p_.rigid_side_walls)
    return numbers::invalid_dof_index;
  for (const auto dof : right_wall_dofs_)
    if (!released.count(dof))
      return dof;
  throw std::runtime_error("rigid side walls: the right wall has lost contact with the "
                           "specimen (every u1 DoF of the face released)");
}

std::vector<std::pair<types::global_dof_index, double>>
BiaxialScenario::nodal_loads(double /*t*/, const ReleasedSupports& released) const {
  // Unilateral walls: the right wall's force -p H acts on the DoF its held supports are tied
  // to; the faces carry no traction (loaded_boundaries()), a released part of them is free.
  if (!(p_.rigid_side_walls && p_.unilateral_side_walls))
    return {};
  return {{wall_dof(right, released), -p_.confining_pressure * height_}};
}

void BiaxialScenario::boundary_load(types::boundary_id, const Point<2>&, const Tensor<1, 2>& n,
                                    double, Tensor<1, 2>& traction, double& couple) const {
  traction = -p_.confining_pressure * n;
  couple = 0;
}

} // namespace cosmic::macro
