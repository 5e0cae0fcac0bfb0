# The pure-DEM biaxial app. The run driver (biaxial_run.h) needs no deal.II and is built in
# every configuration; the .prm layer is the only part that needs deal.II (ParameterHandler).
add_library(cosmic_dem_run STATIC biaxial_run.cc local_strain.cc)
add_library(cosmic::dem_run ALIAS cosmic_dem_run)
target_include_directories(cosmic_dem_run PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(cosmic_dem_run PUBLIC cosmic::micro PRIVATE cosmic::warnings)
# The strain neighbourhoods of grains of a run have undergone (snapshots only, no deal.II).
add_executable(dem_local_strain dem_local_strain.cc)
target_link_libraries(dem_local_strain PRIVATE cosmic::dem_run cosmic::coupling cosmic::app_cli cosmic::warnings)

if(NOT COSMIC_WITH_DEALII)
  return()
endif()
add_library(cosmic_dem_app_parameters biaxial_parameters.cc)
add_library(cosmic::dem_app_parameters ALIAS cosmic_dem_app_parameters)
target_include_directories(cosmic_dem_app_parameters PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(cosmic_dem_app_parameters PUBLIC cosmic::dem_run cosmic::dealii cosmic::app_parameter_file PRIVATE cosmic::warnings)

add_executable(dem_biaxial dem_biaxial.cc)
target_link_libraries(dem_biaxial PRIVATE cosmic::dem_app_parameters cosmic::app_cli cosmic::warnings)
