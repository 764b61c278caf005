# slider::map — the sliding-grid index math, the occupancy/inflation grid and GridReplica
# (applies map/update). Shared by sliding_map and every consumer. DDS-free (slider::core + Eigen).
# See components/sliding_map/README.md.
add_library(slider_map STATIC
  src/sliding_index.cpp
  src/occupancy_grid.cpp
  src/grid_replica.cpp)
target_include_directories(slider_map PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(slider_map PUBLIC slider::core)
set_target_properties(slider_map PROPERTIES POSITION_INDEPENDENT_CODE ON)
slider_target_defaults(slider_map)
add_library(slider::map ALIAS slider_map)

slider_add_test(NAME slider_map_test LABEL unit
  SOURCES test/sliding_index_test.cpp test/occupancy_grid_test.cpp test/grid_replica_test.cpp
  DEPS slider::map)

slider_add_bench(NAME grid_bench SOURCES bench/grid_bench.cpp DEPS slider::map benchmark::benchmark)
