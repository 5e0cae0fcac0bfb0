cmake_minimum_required(VERSION 3.20)
project(cosmic VERSION 0.1.0 LANGUAGES CXX)

# cosmic: FE2 multiscale solver for granular media (polygon DEM <-> Cosserat FEM).
# Layers: micro (DEM, no deal.II, no MPI) <- coupling <- apps;  macro (deal.II) <- apps.

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(COSMIC_WITH_DEALII "Build the deal.II parts (macro/, parameter-file apps)" ON)
option(COSMIC_BUILD_TESTS "Build the ctest suite" ON)
option(COSMIC_BUILD_BENCHMARKS "Build the Google Benchmark executables" ON)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(CGAL REQUIRED)

if(COSMIC_WITH_DEALII)
  find_package(deal.II 9.4 REQUIRED HINTS ${DEAL_II_DIR} $ENV{DEAL_II_DIR} /usr/share/cmake/deal.II)
  # deal.II's imported target carries no include directories or flags; collect them once in an
  # interface target (deal_ii_setup_target uses the plain target_link_libraries signature, which
  # cannot be mixed with the keyword one used everywhere here). Always the Release library.
  if(NOT TARGET ${DEAL_II_TARGET_RELEASE})
    include(${DEAL_II_TARGET_CONFIG})
  endif()
  add_library(cosmic_dealii INTERFACE)
  target_include_directories(cosmic_dealii SYSTEM INTERFACE ${DEAL_II_INCLUDE_DIRS})
  target_link_libraries(cosmic_dealii INTERFACE ${DEAL_II_TARGET_RELEASE})
  separate_arguments(_cosmic_dealii_flags UNIX_COMMAND "${DEAL_II_CXX_FLAGS_RELEASE}")
  target_compile_options(cosmic_dealii INTERFACE ${_cosmic_dealii_flags})
  add_library(cosmic::dealii ALIAS cosmic_dealii)
endif()

# Warnings for our own targets only.
add_library(cosmic_warnings INTERFACE)
target_compile_options(cosmic_warnings INTERFACE -Wall -Wextra -Wpedantic)
add_library(cosmic::warnings ALIAS cosmic_warnings)

add_subdirectory(micro)
add_subdirectory(coupling)
if(COSMIC_WITH_DEALII)
  add_subdirectory(macro)
  add_subdirectory(coupling/fe2)
endif()
add_subdirectory(apps)

if(COSMIC_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
