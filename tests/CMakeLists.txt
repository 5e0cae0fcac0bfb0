find_package(GTest REQUIRED)
include(GoogleTest)

# One executable per layer; each test case is registered with ctest individually.
add_executable(test_micro
  micro/test_polygon.cc
  micro/test_integrator.cc
  micro/test_contact.cc
  micro/test_sample.cc
  micro/test_overlap_paths.cc
  micro/test_biaxial.cc
  micro/test_neighbor_list.cc
  micro/test_packing.cc
  micro/test_overlap.cc
  micro/test_overlap_walls.cc
  micro/test_overlap_derivatives.cc
  micro/test_static_equilibrium.cc
  micro/test_atomic_file.cc
  micro/test_snapshot_io.cc
  micro/test_vtk_output.cc
)
target_link_libraries(test_micro PRIVATE cosmic::micro GTest::gtest_main CGAL::CGAL)
# Passive OpenMP waiting: ctest -j runs tests side by side, and spinning threads that share a
# core with another test slow both down by large factors.
gtest_discover_tests(test_micro DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT "OMP_WAIT_POLICY=PASSIVE")

add_subdirectory(scripts)
add_subdirectory(coupling)

if(COSMIC_WITH_DEALII AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/macro/CMakeLists.txt)
  add_subdirectory(macro)
endif()

if(COSMIC_WITH_DEALII)
  add_subdirectory(fe2)
  add_subdirectory(apps)
endif()
