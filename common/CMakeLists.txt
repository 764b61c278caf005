# slider::core — shared domain types (Eigen + std only). No DDS, no YAML, no logging.
add_library(slider_core STATIC core/src/trajectory.cpp core/src/seen_floor.cpp)
target_include_directories(slider_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/core/include)
target_link_libraries(slider_core PUBLIC Eigen3::Eigen)
set_target_properties(slider_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
slider_target_defaults(slider_core)
add_library(slider::core ALIAS slider_core)

add_subdirectory(map)
if(NOT SLIDER_CORES_ONLY)
  add_subdirectory(msg)
  add_subdirectory(dds)
  add_subdirectory(node)
endif()
