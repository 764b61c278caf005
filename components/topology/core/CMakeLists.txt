# topology_core: sparse topological graph (see ../README.md)
slider_add_core(NAME topology_core SOURCES src/topology_core.cpp)

slider_add_test(NAME topology_core_test LABEL unit
  SOURCES test/topology_core_test.cpp
  DEPS topology_core)
if(TARGET topology_core_test)
  # shared dense test grid (header only) lives with the viewpoint tests
  target_include_directories(topology_core_test PRIVATE ${CMAKE_SOURCE_DIR}/components/viewpoint/core/test)
endif()
