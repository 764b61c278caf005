add_subdirectory(core)
# The command-line detector needs no DDS: built in cores-only builds too.
add_subdirectory(tools)
add_subdirectory(bench)
if(NOT SLIDER_CORES_ONLY)
  add_subdirectory(node)
endif()
