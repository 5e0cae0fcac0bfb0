# apps: thin executables.
if(COSMIC_WITH_DEALII AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/macro/CMakeLists.txt)
  add_subdirectory(macro)
endif()
