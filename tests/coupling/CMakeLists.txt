# test_coupling: the homogenization operator and the REV material point (no deal.II).
add_executable(test_coupling
  test_homogenization.cc
  test_equilibrium.cc
  test_member_counts.cc
  test_rev_material_point.cc
  test_rev_material_point_newton.cc
  test_rev_boundary_constraints.cc
  test_rev_flow.cc
  test_rev_steady_flow.cc
  test_rev_dem_flow.cc
  test_cell_material_point.cc
  test_cell_static.cc
  test_ellipticity.cc
  test_rev_ellipticity.cc
)
target_link_libraries(test_coupling PRIVATE cosmic::coupling cosmic::test_common GTest::gtest_main cosmic::warnings)
gtest_discover_tests(test_coupling TEST_PREFIX coupling. DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT "OMP_WAIT_POLICY=PASSIVE")
