# All topic types, generated once by idlc into one static library (build tree only).
idlc_generate(TARGET slider_idl_gen
  FILES common.idl clock.idl sensor.idl map.idl frontier.idl viewpoint.idl topology.idl
        planning.idl target.idl mission.idl truth.idl diag.idl
  DEFAULT_EXTENSIBILITY final
  WARNINGS no-implicit-extensibility)
add_library(slider_idl STATIC)
target_link_libraries(slider_idl PRIVATE slider_idl_gen)
target_link_libraries(slider_idl PUBLIC CycloneDDS::ddsc)
target_include_directories(slider_idl PUBLIC ${CMAKE_CURRENT_BINARY_DIR})
set_target_properties(slider_idl PROPERTIES POSITION_INDEPENDENT_CODE ON LINKER_LANGUAGE C)
add_library(slider::idl ALIAS slider_idl)
