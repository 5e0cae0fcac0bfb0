# micro: the 2D polygon DEM. Depends on Eigen (all of it) and CGAL (packing.cc only).
add_library(cosmic_micro
  src/polygon.cc
  src/overlap.cc
  src/overlap_derivatives.cc
  src/static_contacts.cc
  src/dof_constraints.cc
  src/static_equilibrium.cc
  src/integrator.cc
  src/walls.cc
  src/neighbor_list.cc
  src/sample.cc
  src/sample_io.cc
  src/periodic_cell.cc
  src/packing.cc
  src/biaxial.cc
  src/atomic_file.cc
  src/checked_file.cc
  src/crc32.cc
  src/snapshot_io.cc
  src/vtu_builder.cc
  src/vtk_output.cc
  src/pvd_collection.cc
)
add_library(cosmic::micro ALIAS cosmic_micro)
target_include_directories(cosmic_micro PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(cosmic_micro PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX PRIVATE CGAL::CGAL cosmic::warnings)
target_compile_options(cosmic_micro PRIVATE -O3)
