# Thin executables of the macro (Cosserat) model. Each ships a default .prm in this folder
# and runs with no arguments.
foreach(app macro_biaxial macro_convergence macro_benchmark)
  add_executable(${app} ${app}.cc)
  target_link_libraries(${app} PRIVATE cosmic::macro cosmic::app_parameter_file cosmic::warnings)
  target_compile_definitions(${app} PRIVATE COSMIC_APP_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
endforeach()
