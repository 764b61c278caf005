# core of ground_station (see components/ground_station/README.md)
slider_add_core(NAME ground_station_core
  SOURCES
    src/json_writer.cpp
    src/target_matching.cpp
    src/mission_monitor.cpp
    src/health_monitor.cpp
    src/metrics.cpp
    src/status_line.cpp
    src/chart.cpp
    src/plots.cpp
    src/report_writer.cpp
  DEPS opencv_core opencv_imgproc opencv_imgcodecs)
