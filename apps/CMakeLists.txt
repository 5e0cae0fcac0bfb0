# apps: thin executables that read a .prm and wire the layers together, and the study drivers
# they run (apps/dem, apps/rev: static libraries without deal.II, built in every configuration;
# only their .prm layers and executables need deal.II).
if(COSMIC_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
# Header-only command-line helpers shared by the apps.
add_library(cosmic_app_cli INTERFACE)
target_include_directories(cosmic_app_cli INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/common)
add_library(cosmic::app_cli ALIAS cosmic_app_cli)

if(COSMIC_WITH_DEALII)
  # The one .prm reader of the apps and their input-error type (apps/common/parameter_file.h).
  add_library(cosmic_app_parameter_file STATIC common/parameter_file.cc)
  target_include_directories(cosmic_app_parameter_file PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/common)
  target_link_libraries(cosmic_app_parameter_file PUBLIC cosmic::dealii PRIVATE cosmic::warnings)
  add_library(cosmic::app_parameter_file ALIAS cosmic_app_parameter_file)
endif()

add_subdirectory(dem)
add_subdirectory(rev)
if(COSMIC_WITH_DEALII AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/macro/CMakeLists.txt)
  add_subdirectory(macro)
endif()
if(COSMIC_WITH_DEALII)
  add_subdirectory(fe2)
endif()
