# test_coupling: the homogenization operator, the REV study and the REV material point (no
# deal.II).
add_executable(test_coupling
  test_homogenization.cc
  test_equilibrium.cc
  test_member_counts.cc
  test_rev_study.cc
  test_rev_material_point.cc
  test_rev_boundary_constraints.cc
)
target_link_libraries(test_coupling PRIVATE cosmic::coupling cosmic::test_common GTest::gtest_main cosmic::warnings)
gtest_discover_tests(test_coupling TEST_PREFIX coupling. DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT "OMP_WAIT_POLICY=PASSIVE")

# The rev_study app (needs deal.II for its .prm): bad input named, non-zero exit.
if(TARGET rev_study)
  set(expect ${CMAKE_CURRENT_SOURCE_DIR}/../apps/expect_failure.sh)
  set(work ${CMAKE_CURRENT_BINARY_DIR})
  function(rev_bad_prm name text)
    file(WRITE ${work}/rev_${name}.prm "${ARGN}\n")
    add_test(NAME app.rev_study.refuses.${name}
             COMMAND ${expect} "${text}" 1 $<TARGET_FILE:rev_study> ${work}/rev_${name}.prm
             WORKING_DIRECTORY ${work})
  endfunction()
  rev_bad_prm(zero_size "Sizes" "subsection REV\n set Sizes = 5, 0\nend")
  rev_bad_prm(drop_fraction "Band/Stress drop fraction"
              "subsection Band\n set Stress drop fraction = 2\nend")
  rev_bad_prm(basis_count "REV/Number of basis particles"
              "subsection REV\n set Number of basis particles = 0\nend")
  rev_bad_prm(missing_input "response.csv"
              "subsection Input\n set Directory = ${work}/no_such_run\nend\nsubsection Output\n set Directory = ${work}/rev_out_missing\nend")
  add_test(NAME app.rev_study.refuses.bad_option
           COMMAND ${expect} "--threads" 1 $<TARGET_FILE:rev_study> --threads zero)
endif()
