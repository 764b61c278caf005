# slider::dds — RAII wrapper of the Cyclone DDS C API (participant, typed writer/reader, executor).
add_library(slider_dds STATIC src/participant.cpp src/executor.cpp)
target_include_directories(slider_dds PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(slider_dds PUBLIC slider::msg CycloneDDS::ddsc)
slider_target_defaults(slider_dds)
add_library(slider::dds ALIAS slider_dds)
