find_package(GTest REQUIRED)
include(GoogleTest)

# Test names: <layer>.<suite>.<case> for the gtest cases of a layer (micro, coupling, macro,
# fe2, apps for the run drivers of the apps; discovered, so a new TEST runs with no other
# edit), app.<app>.<case> for runs of an app, scripts.<case> for the Python scripts. Shared
# helpers: tests/common/ ("common/x.h").
add_library(cosmic_test_common INTERFACE)
target_include_directories(cosmic_test_common INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
add_library(cosmic::test_common ALIAS cosmic_test_common)

add_subdirectory(micro)
add_subdirectory(scripts)
add_subdirectory(coupling)
add_subdirectory(apps)

if(COSMIC_WITH_DEALII AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/macro/CMakeLists.txt)
  add_subdirectory(macro)
endif()

if(COSMIC_WITH_DEALII)
  add_subdirectory(fe2)
endif()
