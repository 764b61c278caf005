// sim_bench: world build time and memory, LiDAR scan time (20k rays), camera frame time,
// coverage update time, per world. Figures go to <out>/sim_bench.json and stdout.
//   sim_bench [--out DIR] [--scans N] [--frames N] [--lidar-threads N] [--camera-threads N]
//             [--worlds forest,garage,campus]
#include <algorithm>
#include <chrono>
#include <ctime>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "slider/sim/camera.h"
#include "slider/sim/lidar.h"
#include "slider/sim/observation.h"
#include "slider/sim/rng.h"
#include "slider/sim/targets.h"
#include "slider/sim/world.h"

using namespace slider;
using Clock = std::chrono::steady_clock;

namespace {
double ms(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double, std::milli>(b - a).count(); }
// Process CPU time (all threads) in ms: less sensitive than wall time to other load.
double cpuMs() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e3 + static_cast<double>(ts.tv_nsec) * 1e-6;
}

nlohmann::json summary(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  double sum = 0;
  for (double x : v) sum += x;
  auto pct = [&](double p) { return v.empty() ? 0.0 : v[std::min(v.size() - 1, static_cast<std::size_t>(p * (v.size() - 1) + 0.5))]; };
  return {{"n", v.size()}, {"mean_ms", v.empty() ? 0.0 : sum / v.size()}, {"p50_ms", pct(0.5)}, {"p95_ms", pct(0.95)},
          {"max_ms", v.empty() ? 0.0 : v.back()}};
}
}  // namespace

int main(int argc, char** argv) {
  std::string out_dir = "bench_results", worlds_arg = "forest,garage,campus";
  int scans = 50, frames = 3, lidar_threads = 1, camera_threads = 1;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) { std::cerr << "missing value for " << a << "\n"; std::exit(2); }
      return argv[++i];
    };
    if (a == "--out") out_dir = next();
    else if (a == "--scans") scans = std::stoi(next());
    else if (a == "--frames") frames = std::stoi(next());
    else if (a == "--lidar-threads") lidar_threads = std::stoi(next());
    else if (a == "--camera-threads") camera_threads = std::stoi(next());
    else if (a == "--worlds") worlds_arg = next();
    else { std::cerr << "unknown argument " << a << "\n"; return 2; }
  }
  std::vector<std::string> worlds;
  std::stringstream ss(worlds_arg);
  for (std::string w; std::getline(ss, w, ',');) worlds.push_back(w);

  nlohmann::json result;
  result["lidar_threads"] = lidar_threads;
  result["camera_threads"] = camera_threads;
  result["note"] = "*_ms: wall time; *_cpu: process CPU time (all threads). The machine is shared: wall times include waiting for the CPU.";
  for (const std::string& name : worlds) {
    nlohmann::json j;
    sim::WorldConfig wc;
    wc.kind = name;
    auto t0 = Clock::now();
    const double wc0 = cpuMs();
    const sim::World world = sim::makeWorld(wc);
    j["world_build_cpu_ms"] = cpuMs() - wc0;
    auto t1 = Clock::now();
    const sim::Reachability reach(world);
    auto t2 = Clock::now();
    const auto targets = sim::placeTargets(world, reach, sim::TargetConfig{});
    auto t3 = Clock::now();
    sim::CoverageTracker cov(world, sim::ObservationConfig{});
    auto t4 = Clock::now();
    j["world_build_ms"] = ms(t0, t1);
    j["reachability_build_ms"] = ms(t1, t2);
    j["target_placement_ms"] = ms(t2, t3);
    j["coverage_index_build_ms"] = ms(t3, t4);
    j["world_memory_bytes"] = world.memoryBytes();
    j["coverage_memory_bytes"] = cov.memoryBytes();
    j["reachability_memory_bytes"] = reach.memoryBytes();
    j["occupied_voxels"] = world.grid.occupiedCount();
    j["surface_voxels"] = cov.surfaceVoxels();
    j["targets"] = targets.size();

    // Poses: random reachable free points (seeded).
    sim::Rng rng(42);
    std::vector<core::Pose> poses;
    const auto b = world.bounds();
    while (static_cast<int>(poses.size()) < std::max(scans, frames)) {
      const core::Vec3 p(rng.uniform(b.min.x(), b.max.x()), rng.uniform(b.min.y(), b.max.y()),
                         rng.uniform(world.flight_z_min_m + 0.5, std::min(world.flight_z_max_m - 0.5, 3.0)));
      if (reach.reachable(p) && sim::isFreeForRobot(world, p, 0.3)) poses.push_back(core::Pose::fromYaw(p, rng.uniform(-3.14, 3.14)));
    }
    sim::LidarConfig lc;
    lc.threads = lidar_threads;
    const sim::Lidar lidar(lc);
    std::vector<double> scan_ms, scan_cpu;
    double returns = 0;
    for (int s = 0; s < scans; ++s) {
      auto a = Clock::now();
      const double c0 = cpuMs();
      const auto scan = lidar.scan(world.grid, poses[static_cast<std::size_t>(s)], 0, static_cast<std::uint64_t>(s));
      scan_cpu.push_back(cpuMs() - c0);
      auto e = Clock::now();
      scan_ms.push_back(ms(a, e));
      returns += static_cast<double>(scan.size());
    }
    j["lidar_scan"] = summary(scan_ms);
    j["lidar_scan_cpu"] = summary(scan_cpu);
    j["lidar_points_per_scan"] = lc.points_per_scan;
    j["lidar_mean_returns"] = returns / std::max(1, scans);

    sim::CameraConfig cc;
    cc.threads = camera_threads;
    const sim::CameraRig rig(cc);
    std::vector<double> frame_ms, frame_cpu;
    for (int f = 0; f < frames; ++f) {
      auto a = Clock::now();
      const double c0 = cpuMs();
      const auto imgs = rig.renderAll(world.grid, targets, poses[static_cast<std::size_t>(f)]);
      frame_cpu.push_back(cpuMs() - c0);
      auto e = Clock::now();
      frame_ms.push_back(ms(a, e));
    }
    j["camera_frame"] = summary(frame_ms);
    j["camera_frame_cpu"] = summary(frame_cpu);
    j["camera_shading_step"] = cc.shading_step;
    j["camera_faces"] = cc.faces;
    j["camera_face_px"] = std::to_string(cc.width) + "x" + std::to_string(cc.height);

    std::vector<double> cov_ms, cov_cpu;
    for (int s = 0; s < scans; ++s) {
      auto a = Clock::now();
      const double c0 = cpuMs();
      cov.observe(world.grid, poses[static_cast<std::size_t>(s)]);
      cov_cpu.push_back(cpuMs() - c0);
      auto e = Clock::now();
      cov_ms.push_back(ms(a, e));
    }
    j["coverage_update"] = summary(cov_ms);
    j["coverage_update_cpu"] = summary(cov_cpu);
    j["coverage_after_updates"] = cov.coverage();
    result[name] = j;
    std::cout << name << ": " << j.dump() << "\n" << std::flush;
  }
  std::filesystem::create_directories(out_dir);
  const std::string path = out_dir + "/sim_bench.json";
  std::ofstream(path) << result.dump(2) << "\n";
  std::cout << "wrote " << path << "\n";
  return 0;
}
