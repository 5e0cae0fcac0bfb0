# The REV apps. The study program (rev_study_driver.h) and the shear-band analysis
# (shear_band.h) need no deal.II and are built in every configuration; the executables read a
# .prm (deal.II).
add_library(cosmic_rev_study_driver STATIC rev_study_driver.cc shear_band.cc)
add_library(cosmic::rev_study_driver ALIAS cosmic_rev_study_driver)
target_include_directories(cosmic_rev_study_driver PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(cosmic_rev_study_driver PUBLIC cosmic::coupling PRIVATE cosmic::warnings)

if(NOT COSMIC_WITH_DEALII)
  return()
endif()
# The REV study app: the .prm layer of cosmic::rev_study_driver.
add_executable(rev_study rev_study.cc)
target_link_libraries(rev_study PRIVATE cosmic::rev_study_driver cosmic::dem_app_parameters cosmic::app_cli cosmic::warnings)
# The condensed REV tangent against finite differences on REVs cut from a biaxial run.
add_executable(rev_tangent_check rev_tangent_check.cc)
target_link_libraries(rev_tangent_check PRIVATE cosmic::rev_study_driver cosmic::dem_app_parameters cosmic::app_cli cosmic::warnings)
# REV material points under the boundary constraints D, P and T on the homogeneous path.
add_executable(rev_constraint_study rev_constraint_study.cc)
target_link_libraries(rev_constraint_study PRIVATE cosmic::coupling cosmic::dem_app_parameters cosmic::app_cli cosmic::warnings)
# REV material points in simple shear at constant normal stress, towards the critical state.
add_executable(rev_shear_study rev_shear_study.cc)
target_link_libraries(rev_shear_study PRIVATE cosmic::coupling cosmic::dem_app_parameters cosmic::app_cli cosmic::warnings)
