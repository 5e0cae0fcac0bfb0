# coupling: homogenization operator and REV material point (docs/homogenization.md).
# Depends only on micro (no deal.II), so it is unit-tested and benchmarked alone.
add_library(cosmic_coupling
  src/rev_set.cc
  src/homogenization.cc
  src/boundary_average.cc
  src/rev_boundary_constraints.cc
  src/rev_material_point.cc
  src/rev_evaluate.cc
  src/rev_material_point_io.cc
  src/homogenizer_index.cc
  src/basis_particles.cc
  src/rev_output.cc
  src/ellipticity.cc
  src/rev_flow.cc
  src/cell_material_point.cc
)
add_library(cosmic::coupling ALIAS cosmic_coupling)
target_include_directories(cosmic_coupling PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(cosmic_coupling PUBLIC cosmic::micro PRIVATE cosmic::warnings)
# -ffp-contract=off: the REV membership test (rev_set.h) must round the same wherever inlined.
target_compile_options(cosmic_coupling PRIVATE -O3 -ffp-contract=off)
