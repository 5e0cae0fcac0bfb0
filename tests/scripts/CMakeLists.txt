# Tests of the Python scripts (scripts/): a C++ tool writes synthetic snapshots (fixture), the
# Python test reads them and runs the plot scripts. Skipped if numpy/matplotlib are missing.
add_executable(make_test_snapshots make_test_snapshots.cc)
target_link_libraries(make_test_snapshots PRIVATE cosmic::micro cosmic::test_common)

find_program(COSMIC_PYTHON3 NAMES python3 HINTS /usr/bin NO_DEFAULT_PATH)
if(NOT COSMIC_PYTHON3)
  find_program(COSMIC_PYTHON3 NAMES python3)
endif()
if(COSMIC_PYTHON3)
  execute_process(COMMAND ${COSMIC_PYTHON3} -c "import numpy, matplotlib"
                  RESULT_VARIABLE cosmic_python_modules OUTPUT_QUIET ERROR_QUIET)
endif()
if(COSMIC_PYTHON3 AND cosmic_python_modules EQUAL 0)
  set(data ${CMAKE_CURRENT_BINARY_DIR}/script_test_data)
  add_test(NAME scripts.make_test_snapshots COMMAND make_test_snapshots ${data})
  set_tests_properties(scripts.make_test_snapshots PROPERTIES FIXTURES_SETUP script_snapshots)
  add_test(NAME scripts.python
           COMMAND ${COSMIC_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/test_scripts.py ${data})
  set_tests_properties(scripts.python PROPERTIES FIXTURES_REQUIRED script_snapshots
                       ENVIRONMENT MPLBACKEND=Agg TIMEOUT 300)
  # rev_figures.py on the REV study of the tiny run (tests/apps): every figure is written.
  if(COSMIC_WITH_DEALII AND TARGET dem_biaxial AND TARGET rev_study)
    set(tiny ${CMAKE_BINARY_DIR}/tests/apps)
    add_test(NAME scripts.rev_figures
             COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_rev_figures.sh ${COSMIC_PYTHON3}
                     ${PROJECT_SOURCE_DIR}/scripts/rev_figures.py ${tiny}/out_tiny_rev
                     ${tiny}/out_tiny ${CMAKE_CURRENT_BINARY_DIR}/rev_figures)
    set_tests_properties(scripts.rev_figures PROPERTIES FIXTURES_REQUIRED rev_tiny_run
                         ENVIRONMENT MPLBACKEND=Agg TIMEOUT 300)
  endif()
else()
  message(STATUS "python3 with numpy and matplotlib not found: script tests skipped")
endif()
