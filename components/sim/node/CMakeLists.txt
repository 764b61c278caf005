slider_add_node(NAME slider_sim SOURCES sim_node.cpp DEPS sim_core)
