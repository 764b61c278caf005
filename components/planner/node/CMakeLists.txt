# node of planner: viewpoint/clusters + topology/graph + map + odom -> planning/trajectory + planning/status
slider_add_node(NAME slider_planner SOURCES planner_node.cpp DEPS planner_core slider::map)
