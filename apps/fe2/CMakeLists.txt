# The FE2 app: the Cosserat model of the biaxial specimen with an REV at every quadrature
# point. Ships its default inputs in this folder.
add_executable(fe2_biaxial fe2_biaxial.cc fe2_response.cc fe2_checkpoint.cc)
target_link_libraries(fe2_biaxial PRIVATE cosmic::fe2 cosmic::dem_app_parameters cosmic::app_parameter_file
                      cosmic::warnings)
target_compile_definitions(fe2_biaxial PRIVATE COSMIC_APP_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
