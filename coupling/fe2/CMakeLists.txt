# cosmic::fe2: the FE2 adapter, the REV material point as a macro constitutive model. It links
# macro (deal.II); coupling itself stays free of deal.II. Static: every user calls
# DemRevModel::set_source, which keeps the object file, and with it the model's registration
# (a static initialiser), in the executable.
add_library(cosmic_fe2 STATIC
  src/basis_grains.cc
  src/dem_rev_model.cc
  src/rank_balance.cc
  src/source_specimen.cc
)
add_library(cosmic::fe2 ALIAS cosmic_fe2)
target_include_directories(cosmic_fe2 PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(cosmic_fe2 PUBLIC cosmic::coupling cosmic::macro PRIVATE cosmic::warnings)
