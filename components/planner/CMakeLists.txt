add_subdirectory(core)
if(NOT SLIDER_CORES_ONLY)
  add_subdirectory(node)
endif()
