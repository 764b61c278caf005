# One helper per artifact kind. Sources are always listed by hand.
#
#   slider_add_core(NAME <target> SOURCES ... [DEPS ...])
#       A DDS-free algorithm library (components/<name>/core). It may link Eigen, OpenCV,
#       apriltag, nanoflann and slider::core / slider::map only. DDS, generated IDL, YAML and
#       spdlog are not reachable from it: their include paths are never added, so a stray
#       #include <dds/dds.h> fails to compile.
#   slider_add_node(NAME <executable> SOURCES ... [DEPS ...])
#       A component process (components/<name>/node): links the DDS adapter layer.
#   slider_add_test(NAME <test> LABEL unit|component|integration SOURCES ... [DEPS ...]
#                   [TIMEOUT s])
#       A GoogleTest executable registered with CTest under the given label.
#   slider_add_bench(NAME <exe> SOURCES ... [DEPS ...])
#       A benchmark executable (label bench; not part of the default test run).

set(SLIDER_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wcast-align
    -Wunused -Woverloaded-virtual -Wdouble-promotion -Wformat=2)

function(slider_target_defaults target)
  target_compile_options(${target} PRIVATE $<$<COMPILE_LANGUAGE:CXX>:${SLIDER_WARNINGS}>)
  target_compile_features(${target} PUBLIC cxx_std_20)
endfunction()

set(SLIDER_CORE_ALLOWED_DEPS slider::core slider::map Eigen3::Eigen nanoflann::nanoflann
    opencv_core opencv_imgproc opencv_imgcodecs apriltag::apriltag apriltag::apriltag-utils Threads::Threads)

function(slider_add_core)
  cmake_parse_arguments(A "" "NAME" "SOURCES;DEPS" ${ARGN})
  foreach(dep IN LISTS A_DEPS)
    if(NOT dep IN_LIST SLIDER_CORE_ALLOWED_DEPS AND NOT dep MATCHES "_core$")
      message(FATAL_ERROR "core ${A_NAME} may not depend on ${dep} (cores stay DDS/YAML/log-free)")
    endif()
  endforeach()
  add_library(${A_NAME} STATIC ${A_SOURCES})
  target_include_directories(${A_NAME} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_link_libraries(${A_NAME} PUBLIC slider::core ${A_DEPS})
  set_target_properties(${A_NAME} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  slider_target_defaults(${A_NAME})
endfunction()

function(slider_add_node)
  cmake_parse_arguments(A "" "NAME" "SOURCES;DEPS" ${ARGN})
  add_executable(${A_NAME} ${A_SOURCES})
  target_link_libraries(${A_NAME} PRIVATE slider::node ${A_DEPS})
  slider_target_defaults(${A_NAME})
  install(TARGETS ${A_NAME} RUNTIME DESTINATION bin)
endfunction()

function(slider_add_test)
  cmake_parse_arguments(A "" "NAME;LABEL;TIMEOUT" "SOURCES;DEPS" ${ARGN})
  if(NOT SLIDER_BUILD_TESTS)
    return()
  endif()
  if(NOT A_LABEL MATCHES "^(unit|component|integration)$")
    message(FATAL_ERROR "test ${A_NAME}: LABEL must be unit, component or integration")
  endif()
  if(NOT A_TIMEOUT)
    set(A_TIMEOUT 120)
  endif()
  add_executable(${A_NAME} ${A_SOURCES})
  target_link_libraries(${A_NAME} PRIVATE ${A_DEPS} GTest::gtest GTest::gtest_main)
  slider_target_defaults(${A_NAME})
  add_test(NAME ${A_NAME} COMMAND ${A_NAME} WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  set_tests_properties(${A_NAME} PROPERTIES LABELS ${A_LABEL} TIMEOUT ${A_TIMEOUT}
    ENVIRONMENT "SLIDER_BIN_DIR=${CMAKE_BINARY_DIR}/bin;SLIDER_SOURCE_DIR=${CMAKE_SOURCE_DIR}")
endfunction()

function(slider_add_bench)
  cmake_parse_arguments(A "" "NAME" "SOURCES;DEPS" ${ARGN})
  if(NOT SLIDER_BUILD_BENCH)
    return()
  endif()
  add_executable(${A_NAME} ${A_SOURCES})
  target_link_libraries(${A_NAME} PRIVATE ${A_DEPS})
  slider_target_defaults(${A_NAME})
endfunction()
