add_subdirectory(core)
if(TARGET viewpoint_core)
  # Can. (viewpoint) and Topo. (topology) timings on synthetic growing scenes / replays
  slider_add_bench(NAME vptopo_bench SOURCES bench/vptopo_bench.cpp
    DEPS topology_core viewpoint_core slider::map nlohmann_json::nlohmann_json)
  if(TARGET vptopo_bench)
    target_include_directories(vptopo_bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/bench
      ${CMAKE_SOURCE_DIR}/components/viewpoint/core/test)
  endif()
endif()
if(NOT SLIDER_CORES_ONLY)
  add_subdirectory(node)
endif()
