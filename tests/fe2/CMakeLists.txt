# Tests of the FE2 adapter (coupling/fe2) and of the fe2_biaxial app.
set(_fe2_env "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMP_NUM_THREADS=1;OMP_WAIT_POLICY=PASSIVE")
add_executable(test_fe2 test_dem_rev_model.cc test_dem_cell_model.cc)
target_link_libraries(test_fe2 PRIVATE cosmic::fe2 cosmic::test_common GTest::gtest_main cosmic::warnings)
gtest_discover_tests(test_fe2 TEST_PREFIX fe2. DISCOVERY_TIMEOUT 60
                     PROPERTIES ENVIRONMENT "${_fe2_env}")

# Work sharing between ranks (Balance ranks), on 2 ranks.
add_executable(test_fe2_parallel test_rank_balance.cc ${PROJECT_SOURCE_DIR}/tests/common/mpi_main.cc)
target_link_libraries(test_fe2_parallel PRIVATE cosmic::fe2 cosmic::test_common GTest::gtest
                      cosmic::warnings)
find_program(COSMIC_MPIEXEC NAMES mpiexec mpirun REQUIRED)
add_test(NAME fe2.parallel.np2
         COMMAND ${COSMIC_MPIEXEC} --allow-run-as-root --oversubscribe -np 2
                 $<TARGET_FILE:test_fe2_parallel>)
set_tests_properties(fe2.parallel.np2 PROPERTIES ENVIRONMENT "${_fe2_env}" TIMEOUT 180
                     PROCESSORS 2)

# The small FE2 run on 1 and 2 ranks: confined first row, compressed later rows, 1 rank = 2.
set(work ${CMAKE_CURRENT_BINARY_DIR})
set(small ${PROJECT_SOURCE_DIR}/apps/fe2/fe2_small.prm)
find_program(COSMIC_MPIEXEC NAMES mpiexec mpirun REQUIRED)
add_test(NAME app.fe2_biaxial.small_np1
         COMMAND $<TARGET_FILE:fe2_biaxial> ${small} --overwrite
         WORKING_DIRECTORY ${work})
add_test(NAME app.fe2_biaxial.small_np2
         COMMAND ${COSMIC_MPIEXEC} --allow-run-as-root --oversubscribe -np 2
                 $<TARGET_FILE:fe2_biaxial> ${work}/np2.prm --overwrite
         WORKING_DIRECTORY ${work})
file(WRITE ${work}/np2.prm "include ${small}\nsubsection Output\n set Directory = output/fe2_small_np2\nend\n")
set_tests_properties(app.fe2_biaxial.small_np1 PROPERTIES ENVIRONMENT "${_fe2_env}"
                     FIXTURES_SETUP fe2_small_np1 TIMEOUT 300)
set_tests_properties(app.fe2_biaxial.small_np2 PROPERTIES ENVIRONMENT "${_fe2_env}"
                     FIXTURES_SETUP fe2_small_np2 FIXTURES_REQUIRED fe2_small_np1 TIMEOUT 300
                     PROCESSORS 2)
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME app.fe2_biaxial.small_response
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_response.py
                 ${work}/output/fe2_small/response.csv ${work}/output/fe2_small_np2/response.csv 1e5)
set_tests_properties(app.fe2_biaxial.small_response PROPERTIES
                     FIXTURES_REQUIRED "fe2_small_np1;fe2_small_np2")

# Their ParaView output, read back: rigid platens and side walls, couple stress, 1 rank = 2.
# (numpy: Debian's python3, tests/scripts/CMakeLists.txt; scripts/install-deps.sh installs it.)
add_test(NAME app.fe2_biaxial.small_fields
         COMMAND ${COSMIC_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/check_fields.py
                 ${work}/output/fe2_small ${work}/output/fe2_small_np2)
set_tests_properties(app.fe2_biaxial.small_fields PROPERTIES
                     FIXTURES_REQUIRED "fe2_small_np1;fe2_small_np2")

# scripts/fe2_localization.py reads the small run's ParaView output and draws its map of the
# strain increment between two outputs.
add_test(NAME app.fe2_biaxial.small_localization
         COMMAND ${COSMIC_PYTHON3} ${PROJECT_SOURCE_DIR}/scripts/fe2_localization.py
                 --output ${work}/small_localization.png
                 ${work}/output/fe2_small:1:5=np1 ${work}/output/fe2_small_np2:1:5=np2)
set_tests_properties(app.fe2_biaxial.small_localization PROPERTIES
                     FIXTURES_REQUIRED "fe2_small_np1;fe2_small_np2" ENVIRONMENT MPLBACKEND=Agg
                     FAIL_REGULAR_EXPRESSION "nan|inf")

# The small run with the periodic REV constraint P, the inertial descent and quasi-static
# states, as in the main job fe2_biaxial.prm (1 rank): confined first row, compressed later rows
# (the 1-rank file is compared with itself).
file(WRITE ${work}/periodic.prm "include ${small}\nsubsection Material model\n subsection Dem rev\n  set Boundary constraint = periodic\n  set Relaxation = descent\n  set Quasi-static tolerance = 1e-4\n end\nend\nsubsection Output\n set Directory = output/fe2_small_periodic\nend\n")
add_test(NAME app.fe2_biaxial.small_periodic
         COMMAND $<TARGET_FILE:fe2_biaxial> ${work}/periodic.prm --overwrite
         WORKING_DIRECTORY ${work})
set_tests_properties(app.fe2_biaxial.small_periodic PROPERTIES ENVIRONMENT "${_fe2_env}"
                     FIXTURES_SETUP fe2_small_periodic TIMEOUT 300)
add_test(NAME app.fe2_biaxial.small_periodic_response
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_response.py
                 ${work}/output/fe2_small_periodic/response.csv
                 ${work}/output/fe2_small_periodic/response.csv 1e5)
set_tests_properties(app.fe2_biaxial.small_periodic_response PROPERTIES
                     FIXTURES_REQUIRED fe2_small_periodic)

# The small run with a periodic cell at every point (apps/fe2/fe2_cell_small.prm, Model = dem
# cell) to eps22 = -0.3 % in 3 steps, on 1 and 2 ranks: confined first row, compressed later
# rows, 1 rank = 2 ranks to 1e-8 (each cell answers what it would on any rank). The shipped file
# includes fe2_small.prm by its path from the repository root: apps/ is linked here.
file(CREATE_LINK ${PROJECT_SOURCE_DIR}/apps ${work}/apps SYMBOLIC)
foreach(np 1 2)
  file(WRITE ${work}/cell_np${np}.prm "include ${PROJECT_SOURCE_DIR}/apps/fe2/fe2_cell_small.prm\nsubsection DEM\n subsection Loading\n  set Final axial strain = 0.003\n end\nend\nsubsection Load stepping\n set Number of load steps = 3\nend\nsubsection Output\n set Directory = output/fe2_cell_np${np}\nend\n")
endforeach()
add_test(NAME app.fe2_biaxial.cell_np1
         COMMAND $<TARGET_FILE:fe2_biaxial> ${work}/cell_np1.prm --overwrite
         WORKING_DIRECTORY ${work})
add_test(NAME app.fe2_biaxial.cell_np2
         COMMAND ${COSMIC_MPIEXEC} --allow-run-as-root --oversubscribe -np 2
                 $<TARGET_FILE:fe2_biaxial> ${work}/cell_np2.prm --overwrite
         WORKING_DIRECTORY ${work})
set_tests_properties(app.fe2_biaxial.cell_np1 PROPERTIES ENVIRONMENT "${_fe2_env}"
                     FIXTURES_SETUP fe2_cell_np1 FIXTURES_REQUIRED fe2_small_np1 TIMEOUT 300)
set_tests_properties(app.fe2_biaxial.cell_np2 PROPERTIES ENVIRONMENT "${_fe2_env}"
                     FIXTURES_SETUP fe2_cell_np2 FIXTURES_REQUIRED fe2_cell_np1 TIMEOUT 300
                     PROCESSORS 2)
add_test(NAME app.fe2_biaxial.cell_response
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_response.py
                 ${work}/output/fe2_cell_np1/response.csv ${work}/output/fe2_cell_np2/response.csv
                 1e5)
set_tests_properties(app.fe2_biaxial.cell_response PROPERTIES
                     FIXTURES_REQUIRED "fe2_cell_np1;fe2_cell_np2")

# Bad input is refused by name, with a non-zero exit.
set(expect ${CMAKE_CURRENT_SOURCE_DIR}/../apps/expect_failure.sh)
function(fe2_bad_prm name text)
  file(WRITE ${work}/bad_${name}.prm "include ${small}\n${ARGN}\n")
  add_test(NAME app.fe2_biaxial.refuses.${name}
           COMMAND ${expect} "${text}" 1 $<TARGET_FILE:fe2_biaxial> ${work}/bad_${name}.prm
           WORKING_DIRECTORY ${work})
  set_tests_properties(app.fe2_biaxial.refuses.${name} PROPERTIES ENVIRONMENT "${_fe2_env}")
endfunction()
fe2_bad_prm(rev_size "Material model/Dem rev/REV size"
            "subsection Material model\n subsection Dem rev\n  set REV size = 2\n end\nend")
fe2_bad_prm(dem_grains "DEM/Specimen/Number of grains"
            "subsection DEM\n subsection Specimen\n  set Number of grains = 0\n end\nend")
fe2_bad_prm(periodic_dynamic "Material model/Dem rev/Boundary constraint"
            "subsection Material model\n subsection Dem rev\n  set Boundary constraint = periodic\n  set Solver = dynamic\n end\nend")
fe2_bad_prm(quasi_static_tolerance "Material model/Dem rev/Quasi-static tolerance"
            "subsection Material model\n subsection Dem rev\n  set Quasi-static tolerance = -1\n end\nend")
fe2_bad_prm(descent_newton_interval "Material model/Dem rev/Descent Newton interval"
            "subsection Material model\n subsection Dem rev\n  set Descent Newton interval = 0\n end\nend")
fe2_bad_prm(cell_width "Material model/Dem cell/Cell width"
            "subsection Material model\n set Model = dem cell\n subsection Dem cell\n  set Cell width = 2\n end\nend")
fe2_bad_prm(cell_averaged_fraction "Material model/Dem cell/Averaged fraction"
            "subsection Material model\n set Model = dem cell\n subsection Dem cell\n  set Averaged fraction = 0\n end\nend")
fe2_bad_prm(cell_static_tolerance "Material model/Dem cell/Static tolerance"
            "subsection Material model\n set Model = dem cell\n subsection Dem cell\n  set Static tolerance = 0\n end\nend")
fe2_bad_prm(unknown_entry "No entry with name <Cells>" "subsection Mesh\n set Cells = 3\nend")
add_test(NAME app.fe2_biaxial.refuses.folder_as_parameter_file
         COMMAND ${expect} "is a folder" 1 $<TARGET_FILE:fe2_biaxial> ${work})
set_tests_properties(app.fe2_biaxial.refuses.folder_as_parameter_file PROPERTIES
                     ENVIRONMENT "${_fe2_env}")
add_test(NAME app.fe2_biaxial.refuses.missing_file
         COMMAND ${expect} "no_such.prm" 1 $<TARGET_FILE:fe2_biaxial> ${work}/no_such.prm)
set_tests_properties(app.fe2_biaxial.refuses.missing_file PROPERTIES ENVIRONMENT "${_fe2_env}")

# Checkpoints: a run stopped on 1 or 2 ranks and restarted on 1 gives the uninterrupted
# 1-rank response (bit for bit on the same rank count); other parameters and a corrupted
# checkpoint are refused.
foreach(np_stop 1 2)
  add_test(NAME app.fe2_biaxial.restart_np${np_stop}_to_np1
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/restart.sh $<TARGET_FILE:fe2_biaxial>
                   ${COSMIC_MPIEXEC} ${small} ${work} ${np_stop} 1
                   ${work}/output/fe2_small/response.csv
                   ${CMAKE_CURRENT_SOURCE_DIR}/check_response.py
           WORKING_DIRECTORY ${work})
  set_tests_properties(app.fe2_biaxial.restart_np${np_stop}_to_np1 PROPERTIES
                       ENVIRONMENT "${_fe2_env}" FIXTURES_REQUIRED fe2_small_np1 TIMEOUT 300
                       PROCESSORS ${np_stop})
endforeach()
# The same with periodic cells: their committed states travel in the checkpoint (stopped on
# 2 ranks, restarted on 1).
add_test(NAME app.fe2_biaxial.restart_cells_np2_to_np1
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/restart.sh $<TARGET_FILE:fe2_biaxial>
                 ${COSMIC_MPIEXEC} ${work}/cell_np1.prm ${work} 2 1
                 ${work}/output/fe2_cell_np1/response.csv
                 ${CMAKE_CURRENT_SOURCE_DIR}/check_response.py cells
         WORKING_DIRECTORY ${work})
set_tests_properties(app.fe2_biaxial.restart_cells_np2_to_np1 PROPERTIES
                     ENVIRONMENT "${_fe2_env}" FIXTURES_REQUIRED fe2_cell_np1 TIMEOUT 300
                     PROCESSORS 2)
add_test(NAME app.fe2_biaxial.signal_checkpoint_restart
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/signal_restart.sh $<TARGET_FILE:fe2_biaxial>
                 ${COSMIC_MPIEXEC} ${small} ${work}
         WORKING_DIRECTORY ${work})
set_tests_properties(app.fe2_biaxial.signal_checkpoint_restart PROPERTIES
                     ENVIRONMENT "${_fe2_env}" FIXTURES_REQUIRED fe2_small_np1 TIMEOUT 300
                     PROCESSORS 2)

# The main job's DEM subsection describes the pure-DEM reference's specimen (the input of
# scripts/run-fe2.sh's reference run): otherwise FE2 refuses that run's consolidated state.
add_test(NAME app.fe2_biaxial.dem_subsection_matches_reference
         COMMAND ${COSMIC_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/check_dem_subsection.py
                 $<TARGET_FILE:dem_biaxial> ${PROJECT_SOURCE_DIR}/apps/dem/dem_biaxial.prm
                 ${PROJECT_SOURCE_DIR}/apps/fe2/fe2_biaxial.prm)
