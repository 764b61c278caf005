# node of topology: viewpoint/clusters + odom + map -> topology/graph (see ../README.md)
slider_add_node(NAME slider_topology SOURCES topology_node.cpp DEPS topology_core slider::map)
