# node of viewpoint: frontier/clusters + odom + map -> viewpoint/clusters (see ../README.md)
slider_add_node(NAME slider_viewpoint SOURCES viewpoint_node.cpp DEPS viewpoint_core slider::map)
