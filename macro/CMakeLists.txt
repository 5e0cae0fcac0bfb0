# macro: deal.II Cosserat FE model (docs/macro.md).

# A shared library: constitutive models register themselves from static initialisers,
# which a static archive would drop when no symbol of their object file is referenced.
add_library(cosmic_macro SHARED
  src/constitutive_model.cc
  src/linear_cosserat.cc
  src/strain_limited_cosserat.cc
  src/tangent_check.cc
  src/parameters.cc
  src/exact_solutions.cc
  src/load_stepping.cc
  src/output_files.cc
  src/cosserat_problem.cc
  src/cosserat_newton.cc
  src/unilateral_supports.cc
  src/redundant_direct_solver.cc
  src/nodal_values.cc
  src/biaxial_scenario.cc
  src/exact_solution_scenario.cc
  src/field_output.cc
  src/convergence_study.cc
)
add_library(cosmic::macro ALIAS cosmic_macro)
target_include_directories(cosmic_macro PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(cosmic_macro PUBLIC cosmic::dealii PRIVATE cosmic::warnings)
