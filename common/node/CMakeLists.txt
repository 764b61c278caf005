# slider::node — the component skeleton: runtime context, config, logging, stats.
add_library(slider_node STATIC src/context.cpp src/config.cpp src/stats.cpp src/log.cpp src/lockstep.cpp)
target_include_directories(slider_node PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(slider_node PUBLIC slider::dds slider::msg slider::core yaml-cpp spdlog::spdlog CLI11::CLI11 Threads::Threads)
target_compile_definitions(slider_node PRIVATE SLIDER_SOURCE_CONFIG_DIR="${CMAKE_SOURCE_DIR}/config")
slider_target_defaults(slider_node)
add_library(slider::node ALIAS slider_node)

slider_add_test(NAME node_config_test LABEL unit SOURCES test/config_test.cpp DEPS slider::node)
slider_add_test(NAME node_stats_test LABEL unit SOURCES test/stats_test.cpp DEPS slider::node)
slider_add_test(NAME node_lockstep_test LABEL unit SOURCES test/lockstep_test.cpp DEPS slider::node)
