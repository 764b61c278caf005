# node of sliding_map: lidar/points (+ odom) -> map/update, map/keyframe (see ../README.md)
slider_add_node(NAME slider_sliding_map SOURCES sliding_map_node.cpp DEPS sliding_map_core)
