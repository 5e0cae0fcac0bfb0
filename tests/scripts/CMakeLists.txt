# Tests of the Python scripts (scripts/): a C++ tool writes synthetic snapshots (fixture), the
# Python test reads them and runs the plot scripts. Skipped if numpy/matplotlib are missing.
add_executable(make_test_snapshots make_test_snapshots.cc)
target_link_libraries(make_test_snapshots PRIVATE cosmic::micro)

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
else()
  message(STATUS "python3 with numpy and matplotlib not found: script tests skipped")
endif()
