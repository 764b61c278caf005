# Test support shared by component and integration tests.
add_library(slider_test_support STATIC support/process.cpp)
target_include_directories(slider_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_link_libraries(slider_test_support PUBLIC slider::node GTest::gtest)
slider_target_defaults(slider_test_support)

slider_add_node(NAME slider_dds_probe SOURCES tools/dds_probe.cpp)

slider_add_test(NAME dds_transport_test LABEL component SOURCES component/dds_transport_test.cpp
  DEPS slider_test_support TIMEOUT 120)

# slider_sim as the lockstep coordinator: ticks, and no acks of its own.
slider_add_test(NAME sim_lockstep_test LABEL component SOURCES component/sim_lockstep_test.cpp
  DEPS slider_test_support TIMEOUT 120)

slider_add_test(NAME mission_quick_test LABEL integration SOURCES integration/mission_quick_test.cpp
  DEPS slider_test_support nlohmann_json::nlohmann_json TIMEOUT 3100)

slider_add_bench(NAME dds_bench SOURCES bench/dds_bench.cpp DEPS slider_test_support nlohmann_json::nlohmann_json CLI11::CLI11)

# The head of a recorded forest flight (tests/fixtures/forest_head) through the frontier,
# viewpoint and topology cores (no DDS).
if(TARGET frontier_core AND TARGET viewpoint_core AND TARGET topology_core)
  slider_add_test(NAME flight_fixture_test LABEL unit SOURCES component/flight_fixture_test.cpp
    DEPS frontier_core viewpoint_core topology_core slider::map TIMEOUT 60)
  target_include_directories(flight_fixture_test PRIVATE ${CMAKE_SOURCE_DIR}/components/topology/bench)
endif()

# slider_record as a real process: what it writes equals what was published; bad paths exit 2.
if(TARGET slider_record)
  slider_add_test(NAME record_node_test LABEL component SOURCES component/record_node_test.cpp
    DEPS slider_test_support frontier_core viewpoint_core TIMEOUT 60)
  target_include_directories(record_node_test PRIVATE ${CMAKE_SOURCE_DIR}/components/topology/bench)
  add_dependencies(record_node_test slider_record)
endif()

# target_probe as a real process: verdicts on hand-made passes, bad input a one-line error.
if(TARGET target_probe)
  slider_add_test(NAME target_probe_test LABEL component SOURCES component/target_probe_test.cpp
    DEPS slider_test_support sim_core nlohmann_json::nlohmann_json TIMEOUT 120)
  add_dependencies(target_probe_test target_probe)
endif()
