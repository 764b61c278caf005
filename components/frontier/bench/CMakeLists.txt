# Frontier-detection benchmark: F_local vs F_global per scan on a synthetic cluttered flight
# (or a recorded scan log), figures to JSON.
slider_add_bench(NAME frontier_bench SOURCES frontier_bench.cpp
  DEPS frontier_core nlohmann_json::nlohmann_json)
if(TARGET frontier_bench)
  target_include_directories(frontier_bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../core/test)
endif()
