# node of frontier: lidar/points + odom + map/update -> frontier/clusters (+ _state) (see ../README.md)
slider_add_node(NAME slider_frontier SOURCES frontier_node.cpp DEPS frontier_core slider::map)
