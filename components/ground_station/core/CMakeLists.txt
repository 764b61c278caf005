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
    src/supervisor_log.cpp
  DEPS opencv_core opencv_imgproc opencv_imgcodecs)

slider_add_test(NAME ground_station_core_test LABEL unit
  SOURCES
    test/metrics_test.cpp
    test/health_monitor_test.cpp
    test/mission_monitor_test.cpp
    test/report_writer_test.cpp
    test/supervisor_log_test.cpp
    test/compare_runs_test.cpp
  DEPS ground_station_core nlohmann_json::nlohmann_json opencv_imgcodecs)

slider_add_bench(NAME ground_station_bench SOURCES bench/ground_station_bench.cpp
  DEPS ground_station_core nlohmann_json::nlohmann_json)
