# Detection time per frame vs resolution, decimation and threads. Writes JSON to --out.
slider_add_bench(NAME perception_bench SOURCES perception_bench.cpp
  DEPS perception_core perception_test_support CLI11::CLI11 nlohmann_json::nlohmann_json)
