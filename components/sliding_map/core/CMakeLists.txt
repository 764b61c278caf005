# core of sliding_map (see components/sliding_map/README.md): DDS-free.
slider_add_core(NAME sliding_map_core
  SOURCES src/sliding_map.cpp src/point_store.cpp
  DEPS slider::map nanoflann::nanoflann)

slider_add_test(NAME sliding_map_core_test LABEL unit
  SOURCES test/sliding_map_test.cpp test/point_store_test.cpp
  DEPS sliding_map_core)
