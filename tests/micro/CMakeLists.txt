# test_micro: the DEM library (no deal.II).
add_executable(test_micro
  test_polygon.cc
  test_integrator.cc
  test_contact.cc
  test_sample.cc
  test_overlap_paths.cc
  test_biaxial.cc
  test_neighbor_list.cc
  test_packing.cc
  test_periodic_cell.cc
  test_periodic_cell_hold.cc
  test_overlap.cc
  test_overlap_walls.cc
  test_overlap_derivatives.cc
  test_static_equilibrium.cc
  test_periodic_static.cc
  test_atomic_file.cc
  test_checked_file.cc
  test_snapshot_io.cc
  test_vtk_output.cc
)
target_link_libraries(test_micro PRIVATE cosmic::micro cosmic::test_common GTest::gtest_main CGAL::CGAL)
# Passive OpenMP waiting: ctest -j runs tests side by side, and spinning threads that share a
# core with another test slow both down by large factors.
gtest_discover_tests(test_micro TEST_PREFIX micro. DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT "OMP_WAIT_POLICY=PASSIVE")

