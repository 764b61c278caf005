# slider::msg — IDL <-> core conversions and the topic table.
add_library(slider_msg STATIC src/convert.cpp)
target_include_directories(slider_msg PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include ${CMAKE_CURRENT_SOURCE_DIR}/../dds/include)
target_link_libraries(slider_msg PUBLIC slider::core slider::idl)
slider_target_defaults(slider_msg)
add_library(slider::msg ALIAS slider_msg)

slider_add_test(NAME msg_roundtrip_test LABEL unit SOURCES test/roundtrip_test.cpp DEPS slider::msg)
