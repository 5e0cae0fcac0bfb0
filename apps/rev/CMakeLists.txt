# The REV study app: the study itself lives in cosmic::coupling; this is the .prm layer.
add_executable(rev_study rev_study.cc)
target_link_libraries(rev_study PRIVATE cosmic::coupling cosmic::dem_app_parameters cosmic::app_cli cosmic::warnings)
