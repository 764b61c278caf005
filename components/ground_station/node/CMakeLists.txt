# node of ground_station (see components/ground_station/README.md)
slider_add_node(NAME slider_ground_station SOURCES ground_station_node.cpp
  DEPS ground_station_core nlohmann_json::nlohmann_json)

slider_add_test(NAME ground_station_node_test LABEL component SOURCES test/ground_station_node_test.cpp
  DEPS slider_test_support nlohmann_json::nlohmann_json TIMEOUT 120)
