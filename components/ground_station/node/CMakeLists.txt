# node of ground_station (see components/ground_station/README.md)
slider_add_node(NAME slider_ground_station SOURCES ground_station_node.cpp
  DEPS ground_station_core nlohmann_json::nlohmann_json)

slider_add_test(NAME ground_station_node_test LABEL component SOURCES test/ground_station_node_test.cpp
  DEPS slider_test_support nlohmann_json::nlohmann_json TIMEOUT 120)

# slider_echo: one-line summaries of topics (a debugging aid for operators).
add_executable(slider_echo echo_main.cpp)
target_link_libraries(slider_echo PRIVATE slider::dds slider::msg CLI11::CLI11)
slider_target_defaults(slider_echo)
install(TARGETS slider_echo RUNTIME DESTINATION bin)
