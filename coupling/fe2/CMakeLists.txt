# cosmic::fe2: the FE2 adapters, the DEM material points (REVs, periodic cells) as macro
# constitutive models. It links macro (deal.II); coupling itself stays free of deal.II. An
# object library: every object file, and with it each model's registration (a static
# initialiser), is in every executable that links it.
add_library(cosmic_fe2 OBJECT
  src/basis_grains.cc
  src/dem_cell_model.cc
  src/dem_rev_model.cc
  src/microscale_model.cc
  src/rank_balance.cc
  src/source_specimen.cc
)
add_library(cosmic::fe2 ALIAS cosmic_fe2)
target_include_directories(cosmic_fe2 PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(cosmic_fe2 PUBLIC cosmic::coupling cosmic::macro PRIVATE cosmic::warnings)
