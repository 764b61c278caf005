# sliding_map benchmark: figures to JSON (--out DIR, default bench_results/). Not a test.
slider_add_bench(NAME sliding_map_bench
  SOURCES sliding_map_bench.cpp
  DEPS sliding_map_core nlohmann_json::nlohmann_json)
if(TARGET sliding_map_bench)
  target_include_directories(sliding_map_bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../core/test
    ${CMAKE_SOURCE_DIR}/components/topology/bench)
endif()
