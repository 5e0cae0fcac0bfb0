# apps: thin executables that read a .prm and wire the layers together.
if(COSMIC_WITH_DEALII)
  add_subdirectory(dem)
endif()
if(COSMIC_WITH_DEALII AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/macro/CMakeLists.txt)
  add_subdirectory(macro)
endif()
