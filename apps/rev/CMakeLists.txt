# The REV study app: the study itself lives in cosmic::coupling; this is the .prm layer.
add_executable(rev_study rev_study.cc)
target_link_libraries(rev_study PRIVATE cosmic::coupling cosmic::dem_app_parameters cosmic::app_cli cosmic::warnings)
# The condensed REV tangent against finite differences on REVs cut from a biaxial run.
add_executable(rev_tangent_check rev_tangent_check.cc)
target_link_libraries(rev_tangent_check PRIVATE cosmic::coupling cosmic::dem_app_parameters cosmic::app_cli cosmic::warnings)
# REV material points under the boundary constraints D, P and T on the homogeneous path.
add_executable(rev_constraint_study rev_constraint_study.cc)
target_link_libraries(rev_constraint_study PRIVATE cosmic::coupling cosmic::dem_app_parameters cosmic::app_cli cosmic::warnings)
