# Tests of the macro (deal.II Cosserat) layer. Registered as plain ctest entries, one per
# gtest case (gtest_discover_tests would run MPI executables at build time, which fails as
# root without the OMPI_* variables).
set(_macro_env "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMP_NUM_THREADS=1;OPENBLAS_NUM_THREADS=1")

add_executable(test_macro_constitutive test_constitutive.cc)
target_link_libraries(test_macro_constitutive PRIVATE cosmic::macro GTest::gtest_main)

add_executable(test_macro_fe test_exact_solutions.cc test_solver.cc test_newton_controls.cc test_predictor.cc test_regularization.cc test_unilateral_walls.cc test_corner_refinement.cc ${PROJECT_SOURCE_DIR}/tests/common/mpi_main.cc)
target_link_libraries(test_macro_fe PRIVATE cosmic::macro GTest::gtest)

add_executable(test_macro_parallel test_parallel.cc ${PROJECT_SOURCE_DIR}/tests/common/mpi_main.cc)
target_link_libraries(test_macro_parallel PRIVATE cosmic::macro GTest::gtest)

# One ctest entry per TEST(Suite, Case) of the executable's sources, found by scanning them
# at configure time (a source edit re-runs the configuration): a new TEST() runs with no other
# edit. gtest_discover_tests would run the MPI executables at build time instead.
function(cosmic_macro_gtests exe)
  foreach(src IN LISTS ARGN)
    set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${src})
    file(STRINGS ${src} lines REGEX "^TEST\\(")
    foreach(line IN LISTS lines)
      if(line MATCHES "^TEST\\(([A-Za-z0-9_]+), *([A-Za-z0-9_]+)\\)")
        set(name ${CMAKE_MATCH_1}.${CMAKE_MATCH_2})
        add_test(NAME macro.${name} COMMAND ${exe} --gtest_filter=${name})
        set_tests_properties(macro.${name} PROPERTIES ENVIRONMENT "${_macro_env}" TIMEOUT 120)
        set_property(GLOBAL APPEND PROPERTY cosmic_registered_${exe} "${name}")
      endif()
    endforeach()
  endforeach()
endfunction()

cosmic_macro_gtests(test_macro_constitutive test_constitutive.cc)
cosmic_macro_gtests(test_macro_fe test_exact_solutions.cc test_solver.cc test_newton_controls.cc test_predictor.cc test_regularization.cc test_unilateral_walls.cc test_corner_refinement.cc)

# The scan and the executables agree: a check that fails if a case is missed (a TEST written
# over two lines, a TEST_F) or stale.
foreach(exe test_macro_constitutive test_macro_fe)
  get_property(_registered GLOBAL PROPERTY cosmic_registered_${exe})
  string(REPLACE ";" "," _registered "${_registered}")
  add_test(NAME macro.registered.${exe}
    COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:${exe}> "-DREGISTERED=${_registered}"
            -P ${CMAKE_CURRENT_SOURCE_DIR}/check_registered.cmake)
  set_tests_properties(macro.registered.${exe} PROPERTIES ENVIRONMENT "${_macro_env}")
endforeach()

find_program(COSMIC_MPIEXEC NAMES mpiexec mpirun REQUIRED)
set(COSMIC_MPIEXEC_FLAGS --allow-run-as-root --oversubscribe)
add_test(NAME macro.parallel.np2
  COMMAND ${COSMIC_MPIEXEC} ${COSMIC_MPIEXEC_FLAGS} -np 2 $<TARGET_FILE:test_macro_parallel>)
set_tests_properties(macro.parallel.np2 PROPERTIES ENVIRONMENT "${_macro_env}" TIMEOUT 180
  PROCESSORS 2)

# Application tests (bad input, output safety, convergence-rate assertion) need the apps.
if(TARGET macro_biaxial)
  set(_apps_dir ${CMAKE_CURRENT_SOURCE_DIR}/apps)
  set(_work ${CMAKE_CURRENT_BINARY_DIR}/app_runs)
  file(MAKE_DIRECTORY ${_work})
  # Runs COMMAND in WORK; EXPECT = success|failure; REGEX must match the output;
  # optional FILE must exist afterwards and match FILE_REGEX.
  function(cosmic_macro_app_test name expect regex)
    cmake_parse_arguments(A "" "FILE;FILE_REGEX" "COMMAND" ${ARGN})
    string(REPLACE ";" "|" _cmd "${A_COMMAND}")
    add_test(NAME app.${name}
      COMMAND ${CMAKE_COMMAND} "-DCMD=${_cmd}" -DEXPECT=${expect} "-DREGEX=${regex}"
              -DWORK=${_work} "-DFILE=${A_FILE}" "-DFILE_REGEX=${A_FILE_REGEX}"
              -P ${CMAKE_CURRENT_SOURCE_DIR}/run_app.cmake)
    set_tests_properties(app.${name} PROPERTIES ENVIRONMENT "${_macro_env}" TIMEOUT 120)
  endfunction()

  set(_bi $<TARGET_FILE:macro_biaxial>)
  cosmic_macro_app_test(macro_biaxial.small success "Step +3 +t = +1"
    COMMAND ${_bi} ${_apps_dir}/biaxial_small.prm --overwrite
    FILE biaxial_small/stress_strain.csv FILE_REGEX "^step,load_factor,eps22,T22")
  set_tests_properties(app.macro_biaxial.small PROPERTIES FIXTURES_SETUP biaxial_small_out)
  cosmic_macro_app_test(macro_biaxial.refuses_to_overwrite failure "refusing to overwrite"
    COMMAND ${_bi} ${_apps_dir}/biaxial_small.prm)
  set_tests_properties(app.macro_biaxial.refuses_to_overwrite PROPERTIES
    FIXTURES_REQUIRED biaxial_small_out)
  cosmic_macro_app_test(macro_biaxial.gmsh_np2 success "2 MPI rank"
    COMMAND ${COSMIC_MPIEXEC} ${COSMIC_MPIEXEC_FLAGS} -np 2 ${_bi}
            ${_apps_dir}/biaxial_gmsh.prm --overwrite
    FILE biaxial_gmsh/biaxial.pvd FILE_REGEX "biaxial_00002.pvtu")
  cosmic_macro_app_test(macro_biaxial.refuses.bad_value failure "Shear modulus"
    COMMAND ${_bi} ${_apps_dir}/bad_value.prm)
  cosmic_macro_app_test(macro_biaxial.refuses.bad_entry failure "Shaer modulus"
    COMMAND ${_bi} ${_apps_dir}/bad_entry.prm)
  cosmic_macro_app_test(macro_biaxial.refuses.bad_selection failure "Platens"
    COMMAND ${_bi} ${_apps_dir}/bad_selection.prm)
  cosmic_macro_app_test(macro_biaxial.refuses.duplicate_entry failure "Output/Directory': set twice, on lines 7 and 8"
    COMMAND ${_bi} ${_apps_dir}/duplicate_entry.prm)
  cosmic_macro_app_test(macro_biaxial.refuses.folder_as_parameter_file failure "is a folder"
    COMMAND ${_bi} ${_apps_dir})
  cosmic_macro_app_test(macro_biaxial.refuses.missing_prm failure "does not exist"
    COMMAND ${_bi} ${_apps_dir}/no_such_file.prm)
  cosmic_macro_app_test(macro_biaxial.refuses.missing_mesh failure "mesh file .*no_such_mesh.msh. does not exist"
    COMMAND ${_bi} ${_apps_dir}/missing_mesh.prm)
  cosmic_macro_app_test(macro_biaxial.refuses.malformed_mesh failure "cannot read gmsh mesh"
    COMMAND ${_bi} ${_apps_dir}/malformed_mesh.prm)
  cosmic_macro_app_test(macro_biaxial.refuses.degenerate_geometry failure "degenerate geometry"
    COMMAND ${_bi} ${_apps_dir}/degenerate.prm)
  cosmic_macro_app_test(macro_biaxial.refuses.triangle_mesh failure "not quadrilaterals"
    COMMAND ${_bi} ${_apps_dir}/triangle_mesh.prm)
  cosmic_macro_app_test(macro_biaxial.refuses.implausible_platen_displacement failure
    "Platen displacement = -1.5.* more than half the specimen height"
    COMMAND ${_bi} ${_apps_dir}/implausible_platen.prm)
  # Fails at the strain limit part-way: non-zero exit, the converged steps stay on disk.
  cosmic_macro_app_test(macro_biaxial.fails_part_way failure "strain limit exceeded"
    COMMAND ${_bi} ${_apps_dir}/fails_part_way.prm --overwrite
    FILE fails_part_way/stress_strain.csv FILE_REGEX "\n2,")
  add_test(NAME app.macro_biaxial.fault.overwrite_with_a_shorter_run
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/overwrite_shorter.sh ${_bi}
                   ${_apps_dir}/biaxial_small.prm ${_work})
  set_tests_properties(app.macro_biaxial.fault.overwrite_with_a_shorter_run PROPERTIES
                       ENVIRONMENT "${_macro_env}" TIMEOUT 120)
  # A fault on one rank of two (rank 0 cannot write its table: a folder is in the way) stops
  # the whole job with a non-zero exit and names the rank; before, rank 1 waited forever.
  file(WRITE ${_work}/fault_rank0.prm
       "include ${_apps_dir}/biaxial_small.prm\nsubsection Output\n set Directory = fault_rank0\nend\n")
  file(MAKE_DIRECTORY ${_work}/fault_rank0/stress_strain.csv)
  cosmic_macro_app_test(macro_biaxial.fault.one_rank_fails failure "error on rank 0"
    COMMAND ${COSMIC_MPIEXEC} ${COSMIC_MPIEXEC_FLAGS} -np 2 ${_bi} ${_work}/fault_rank0.prm
            --overwrite)
  set_tests_properties(app.macro_biaxial.fault.one_rank_fails PROPERTIES TIMEOUT 60
                       PROCESSORS 2)
endif()

if(TARGET macro_convergence)
  cosmic_macro_app_test(macro_convergence.rates success "observed rates"
    COMMAND $<TARGET_FILE:macro_convergence> ${_apps_dir}/convergence_small.prm --overwrite
    FILE convergence_small/convergence.txt FILE_REGEX "L2\\(u\\)")
endif()
