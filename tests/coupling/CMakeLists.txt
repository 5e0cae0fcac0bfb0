# test_coupling: the homogenization operator and the REV study (no deal.II).
add_executable(test_coupling
  test_homogenization.cc
  test_equilibrium.cc
  test_member_counts.cc
)
target_link_libraries(test_coupling PRIVATE cosmic::coupling GTest::gtest_main cosmic::warnings)
gtest_discover_tests(test_coupling DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT "OMP_WAIT_POLICY=PASSIVE")
