# macro: deal.II Cosserat FE model (issue 4).

# deal.II's imported target carries no include directories or flags; collect them once in an
# interface target (deal_ii_setup_target uses the plain target_link_libraries signature, which
# cannot be mixed with the keyword one used here).
if(NOT TARGET ${DEAL_II_TARGET_RELEASE})
  include(${DEAL_II_TARGET_CONFIG}) # defines the imported targets deal.ii / deal.ii.g
endif()
add_library(cosmic_dealii INTERFACE)
target_include_directories(cosmic_dealii SYSTEM INTERFACE ${DEAL_II_INCLUDE_DIRS})
target_link_libraries(cosmic_dealii INTERFACE ${DEAL_II_TARGET_RELEASE})
separate_arguments(_cosmic_dealii_flags UNIX_COMMAND "${DEAL_II_CXX_FLAGS_RELEASE}")
target_compile_options(cosmic_dealii INTERFACE ${_cosmic_dealii_flags})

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
  src/biaxial_scenario.cc
  src/exact_solution_scenario.cc
  src/field_output.cc
  src/convergence_study.cc
)
add_library(cosmic::macro ALIAS cosmic_macro)
target_include_directories(cosmic_macro PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(cosmic_macro PUBLIC cosmic_dealii PRIVATE cosmic::warnings)
