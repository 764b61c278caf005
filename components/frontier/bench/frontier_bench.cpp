// Frontier-detection benchmark (paper Table IV): per-scan time of F_local (history
// inference, window-pruned M_obs) and F_global (global M_obs, no history) on the same scans
// in the same run, plus memory per structure.
//
//   frontier_bench [--out DIR] [--scans N] [--record FILE] [--replay FILE|DIR] [--map FILE]
//                  [--world NAME] [--seed S]
//
// Default input: a synthetic forest-like flight (trees, boxes, walls, floor, ceiling; 60 x 40 x 4 m),
// MID360-like scans of ~20k points at 10 Hz, 2 m/s lawnmower path. --record writes those
// scans to a scan log; --replay reads a recorded scan log (e.g. a simulator flight recorded by
// slider_record: DIR means DIR/scans.slscan + DIR/map_odom.slmo) instead.
// Grid the detectors raycast on: with a map/odom log (--map, or DIR/map_odom.slmo) it is a
// GridReplica fed with the recorded map/update samples (exactly the grid the frontier node
// held: a scan is processed once the updates up to its stamp are applied) and the recorded
// odometry is offered to the pose history between scans (as the node does); without one it is
// built from the scans themselves with a 30 x 30 x 8 m window that follows the robot in 1 m
// steps. On a replay the scans also go (untimed) through a sliding_map core with the recorded
// window, for the memory of the point store and of the grid (paper Table IV columns).
#include <algorithm>
#include <chrono>
#include <ctime>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <random>
#include <string>
#include <variant>
#include <vector>

#include "flight_replay.h"
#include "slider/frontier/frontier_detector.h"
#include "slider/frontier/scan_log.h"
#include "slider/map/grid_replica.h"
#include "slider/sliding_map/sliding_map.h"
#include "synthetic_world.h"

namespace sf = slider::frontier;
namespace sc = slider::core;
using sc::Vec3;

namespace {

struct Args {
  std::string out = "bench_results";
  int scans = 0;  // 0: 300 synthetic scans / every scan of a replay
  std::string record, replay, map, world;
  std::uint32_t seed = 7;
};

Args parse(int argc, char** argv) {
  Args a;
  for (int i = 1; i < argc; ++i) {
    const std::string k = argv[i];
    auto val = [&]() -> std::string {
      if (i + 1 >= argc) throw std::invalid_argument("missing value for " + k);
      return argv[++i];
    };
    if (k == "--out") a.out = val();
    else if (k == "--scans") a.scans = std::stoi(val());
    else if (k == "--record") a.record = val();
    else if (k == "--replay") a.replay = val();
    else if (k == "--map") a.map = val();
    else if (k == "--world") a.world = val();
    else if (k == "--seed") a.seed = static_cast<std::uint32_t>(std::stoul(val()));
    else if (k == "--help" || k == "-h") {
      std::cout << "frontier_bench [--out DIR] [--scans N] [--record FILE] [--replay FILE|DIR] [--map FILE] [--world NAME] [--seed S]\n";
      std::exit(0);
    } else {
      throw std::invalid_argument("unknown argument " + k);
    }
  }
  if (a.scans < 0) throw std::invalid_argument("--scans must be >= 0");
  if (!a.replay.empty() && std::filesystem::is_directory(a.replay)) {
    const std::filesystem::path d(a.replay);
    if (a.map.empty() && std::filesystem::exists(d / "map_odom.slmo")) a.map = (d / "map_odom.slmo").string();
    if (a.world.empty()) a.world = std::filesystem::absolute(d).lexically_normal().filename().string();
    a.replay = (d / "scans.slscan").string();
  }
  if (!a.map.empty() && a.replay.empty()) throw std::invalid_argument("--map needs --replay");
  return a;
}

double distToSegment(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 ab = b - a;
  const double t = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
  return (a + t * ab - p).head<2>().norm();
}

// The synthetic forest flight: scene + path + scans.
std::vector<sf::ScanRecord> syntheticFlight(const Args& args, sc::Aabb& bounds) {
  bounds = sc::Aabb{Vec3(-2, -2, -0.5), Vec3(62, 42, 4.5)};
  sf::testing::SyntheticWorld world(bounds);
  const std::vector<Vec3> wps = {Vec3(3, 3, 1.5),  Vec3(57, 3, 1.5),  Vec3(57, 13, 1.5), Vec3(3, 13, 1.5),
                                 Vec3(3, 23, 1.5), Vec3(57, 23, 1.5), Vec3(57, 33, 1.5), Vec3(3, 33, 1.5)};
  auto clear_of_path = [&](const Vec3& p, double margin) {
    for (std::size_t i = 0; i + 1 < wps.size(); ++i)
      if (distToSegment(p, wps[i], wps[i + 1]) < margin) return false;
    return true;
  };
  std::mt19937 rng(args.seed);
  std::uniform_real_distribution<double> ux(0, 60), uy(0, 40), ur(0.15, 0.5), u01(0, 1);
  world.addBox(Vec3(-2, -2, -0.5), Vec3(62, 42, 0.0));  // floor
  world.addBox(Vec3(-2, -2, 4.0), Vec3(62, 42, 4.5));   // ceiling: the paper's scenes are 4 m tall
  int trees = 0;
  for (int tries = 0; trees < 170 && tries < 5000; ++tries) {
    const Vec3 c(ux(rng), uy(rng), 0);
    const double r = ur(rng);
    if (!clear_of_path(c, r + 1.2)) continue;
    world.addCylinder(c.x(), c.y(), r, 0.0, 4.0);
    ++trees;
  }
  for (int b = 0, tries = 0; b < 20 && tries < 2000; ++tries) {
    const Vec3 c(ux(rng), uy(rng), 0);
    const Vec3 half(0.4 + 1.2 * u01(rng), 0.4 + 1.2 * u01(rng), 0);
    if (!clear_of_path(c, half.head<2>().norm() + 1.2)) continue;
    world.addBox(Vec3(c.x() - half.x(), c.y() - half.y(), 0), Vec3(c.x() + half.x(), c.y() + half.y(), 0.5 + 2.5 * u01(rng)));
    ++b;
  }
  world.addBox(Vec3(20, 39, 0), Vec3(40, 39.3, 4));  // walls
  world.addBox(Vec3(-0.5, 10, 0), Vec3(-0.2, 30, 4));

  // 2 m/s at 10 Hz: 0.2 m per scan; yaw along the path, with a small oscillation.
  sf::testing::ScanPattern pat;
  pat.columns = 500;
  pat.rows = 44;
  std::vector<sf::ScanRecord> out;
  double s = 0;
  std::size_t seg = 0;
  Vec3 p = wps[0];
  const int n_scans = args.scans > 0 ? args.scans : 300;
  for (int k = 0; k < n_scans; ++k) {
    const Vec3 dir = (wps[seg + 1] - wps[seg]).normalized();
    const double yaw = std::atan2(dir.y(), dir.x()) + 0.3 * std::sin(0.05 * k);
    sf::ScanRecord rec;
    const sc::Pose body = sc::Pose::fromYaw(p, yaw);
    pat.seed = args.seed * 100003u + static_cast<std::uint32_t>(k) + 1u;
    rec.scan = sf::testing::generateScan(world, body, pat, static_cast<sc::TimeNs>(k) * 100'000'000, static_cast<std::uint32_t>(k));
    rec.body_pose_w = body;
    out.push_back(std::move(rec));
    // advance 0.2 m along the path (wrap at the end)
    double step = 0.2;
    while (step > 0) {
      const double left = (wps[seg + 1] - p).norm();
      if (left > step) {
        p += dir * step;
        step = 0;
      } else {
        p = wps[seg + 1];
        step -= left;
        seg = (seg + 1) % (wps.size() - 1);
      }
    }
    s += 0.2;
  }
  (void)s;
  return out;
}

double threadCpuMs() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e3 + static_cast<double>(ts.tv_nsec) * 1e-6;
}

struct Summary {
  double mean = 0, stddev = 0, p50 = 0, p95 = 0, max = 0;
};
Summary summarize(std::vector<double> v) {
  Summary s;
  if (v.empty()) return s;
  for (double x : v) s.mean += x;
  s.mean /= static_cast<double>(v.size());
  for (double x : v) s.stddev += (x - s.mean) * (x - s.mean);
  s.stddev = std::sqrt(s.stddev / static_cast<double>(v.size()));
  std::sort(v.begin(), v.end());
  auto pct = [&](double q) { return v[std::min(v.size() - 1, static_cast<std::size_t>(q * static_cast<double>(v.size() - 1) + 0.5))]; };
  s.p50 = pct(0.5);
  s.p95 = pct(0.95);
  s.max = v.back();
  return s;
}

nlohmann::json toJson(const Summary& s) {
  return {{"mean_ms", s.mean}, {"std_ms", s.stddev}, {"p50_ms", s.p50}, {"p95_ms", s.p95}, {"max_ms", s.max}};
}
nlohmann::json toJson(const sf::FrontierMemory& m) {
  return {{"obs_map_bytes", m.obs_map_bytes},
          {"hist_tree_bytes", m.hist_tree_bytes},
          {"hist_orientation_bytes", m.hist_orientation_bytes},
          {"env_total_bytes", m.envTotal()},
          {"cluster_queue_bytes", m.cluster_queue_bytes}};
}

struct Run {
  Run(sf::FrontierMode mode, bool grow) : det([&] {
    sf::FrontierConfig c;
    c.mode = mode;
    c.grow_clusters_in_place = grow;
    return c;
  }()) {}
  sf::FrontierDetector det;
  std::vector<double> ms, cpu_ms;
  sf::FrontierMemory peak;
  double sum_updated = 0, sum_rem = 0, sum_hist = 0, sum_new = 0, sum_reset = 0, sum_grown = 0, sum_raycasts = 0, sum_points = 0;
  std::size_t deltas = 0, nonfinite = 0;
};

}  // namespace

int main(int argc, char** argv) {
  try {
    const Args args = parse(argc, argv);
    std::vector<sf::ScanRecord> scans;
    sc::Aabb bounds;
    std::string source = "synthetic_forest";
    if (!args.replay.empty()) {
      sf::ScanLogReader reader(args.replay);
      sf::ScanRecord rec;
      while ((args.scans == 0 || static_cast<int>(scans.size()) < args.scans) && reader.next(rec)) {
        for (std::size_t i = 0; i < rec.scan.size(); ++i) {
          const Vec3 p = rec.scan.point(i).cast<double>();
          if (p.allFinite()) bounds.extend(p);
        }
        bounds.extend(rec.body_pose_w.position);
        scans.push_back(rec);
      }
      if (scans.empty()) throw std::runtime_error("replay file " + args.replay + " holds no scans");
      bounds.min.array() -= 1.0;
      bounds.max.array() += 1.0;
      source = args.replay;
    } else {
      scans = syntheticFlight(args, bounds);
    }
    if (!args.record.empty()) {
      sf::ScanLogWriter w(args.record);
      for (const auto& r : scans) w.write(r);
      w.close();
    }

    // The grid the detectors query: the recorded replica, or built from the scans as they arrive.
    std::optional<slider::bench::MapOdomFeed> feed;
    slider::map::GridReplica replica;
    std::optional<sf::testing::SyntheticWorld> synth;
    if (!args.map.empty()) feed.emplace(args.map);
    else synth.emplace(bounds);
    Vec3 window_size(30, 30, 8);
    Run local(sf::FrontierMode::kLocalHistory, false), global(sf::FrontierMode::kGlobalMap, false);
    Run local_grow(sf::FrontierMode::kLocalHistory, true);  // option grow_clusters_in_place
    const std::vector<sf::FrontierDetector*> dets = {&local.det, &global.det, &local_grow.det};
    // Memory of the sliding_map structures on a replay (untimed): a sliding_map core fed the
    // same scans with the recorded window.
    std::optional<slider::sliding_map::SlidingMap> smap;
    slider::sliding_map::SlidingMapMemory smap_peak;
    slider::map::GridMemory replica_peak;
    std::size_t total_points = 0, scans_without_map = 0;
    for (std::size_t k = 0; k < scans.size(); ++k) {
      const auto& rec = scans[k];
      total_points += rec.scan.size();
      if (feed) {
        (void)feed->feedUntil(rec.scan.stamp_ns, replica, [&](const sc::Odometry& o) {
          for (auto* d : dets) d->addHistoryPose(o.pose_w);
        });
        if (!replica.hasMap()) ++scans_without_map;
        if (!smap && feed->firstUpdate()) {
          const auto& u = *feed->firstUpdate();
          slider::sliding_map::SlidingMapConfig mc;
          mc.resolution_m = u.resolution_m;
          mc.window_size_m = u.window_size_i.cast<double>() * u.resolution_m;
          mc.inflation_radius_m = u.inflation_radius_m;
          window_size = mc.window_size_m;
          smap.emplace(mc);
        }
      } else {
        for (std::size_t i = 0; i < rec.scan.size(); ++i) {
          const Vec3 p = rec.scan.point(i).cast<double>();
          if (p.allFinite()) synth->markOccupied(p);
        }
        const Vec3 c = rec.body_pose_w.position.array().round().matrix();  // window moves in 1 m steps
        synth->centerWindow(c, window_size);
      }
      if (smap) {
        (void)smap->insertScan(rec.scan);
        (void)smap->takeUpdate(rec.scan.stamp_ns, false);
        const auto m = smap->memoryBytes();
        smap_peak.occupancy_bytes = std::max(smap_peak.occupancy_bytes, m.occupancy_bytes);
        smap_peak.inflation_bytes = std::max(smap_peak.inflation_bytes, m.inflation_bytes);
        smap_peak.counters_bytes = std::max(smap_peak.counters_bytes, m.counters_bytes);
        smap_peak.changes_bytes = std::max(smap_peak.changes_bytes, m.changes_bytes);
        if (m.point_store.total() > smap_peak.point_store.total()) smap_peak.point_store = m.point_store;
        const auto g = replica.memoryBytes();
        if (g.total() > replica_peak.total()) replica_peak = g;
      }
      const sc::OccupancyQuery& grid = feed ? static_cast<const sc::OccupancyQuery&>(replica) : *synth;
      for (Run* run : {&local, &global, &local_grow}) {
        const double c0 = threadCpuMs();
        const auto t0 = std::chrono::steady_clock::now();
        const sf::FrontierUpdate up = run->det.processScan(rec.scan, grid);
        const auto t1 = std::chrono::steady_clock::now();
        const double c1 = threadCpuMs();
        run->ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
        run->cpu_ms.push_back(c1 - c0);
        const auto& st = up.stats;
        run->sum_points += static_cast<double>(st.input_points);
        run->sum_updated += static_cast<double>(st.updated_voxels);
        run->sum_rem += static_cast<double>(st.remaining_after_current);
        run->sum_hist += static_cast<double>(st.inferred_by_history);
        run->sum_new += static_cast<double>(st.new_frontiers);
        run->sum_reset += static_cast<double>(st.reset_clusters);
        run->sum_grown += static_cast<double>(st.grown_in_place);
        run->sum_raycasts += static_cast<double>(st.history_raycasts);
        run->nonfinite += st.dropped_nonfinite;
        run->deltas += (!up.delta.changed.empty() || !up.delta.removed.empty()) ? 1 : 0;
        const auto m = run->det.memory();
        run->peak.obs_map_bytes = std::max(run->peak.obs_map_bytes, m.obs_map_bytes);
        run->peak.hist_tree_bytes = std::max(run->peak.hist_tree_bytes, m.hist_tree_bytes);
        run->peak.hist_orientation_bytes = std::max(run->peak.hist_orientation_bytes, m.hist_orientation_bytes);
        run->peak.cluster_queue_bytes = std::max(run->peak.cluster_queue_bytes, m.cluster_queue_bytes);
      }
    }

    const double n = static_cast<double>(scans.size());
    nlohmann::json j;
    j["benchmark"] = "frontier_detection";
    j["source"] = source;
    if (!args.world.empty()) j["world"] = args.world;
    j["scans"] = scans.size();
    j["flight_s"] = sc::toSec(scans.back().scan.stamp_ns - scans.front().scan.stamp_ns);
    j["mean_points_per_scan"] = static_cast<double>(total_points) / n;
    j["window_m"] = {window_size.x(), window_size.y(), window_size.z()};
    j["grid"] = feed ? "recorded map/update replica (" + args.map + ")" : "built from the scans (1 m window steps)";
    if (feed) {
      j["map_updates_applied"] = feed->updates();
      j["map_updates_rejected"] = feed->rejected();
      if (!feed->firstError().empty()) j["map_first_rejection"] = feed->firstError();
      j["odometry_offered"] = feed->odoms();
      j["scans_before_first_keyframe"] = scans_without_map;
    }
    j["paper_ms"] = {{"forest", {{"F_local", 4.80}, {"F_global", 7.29}, {"env_MB", 1.40}}},
                     {"garage", {{"F_local", 5.86}, {"F_global", 16.17}, {"env_MB", 2.92}}},
                     {"campus", {{"F_local", 5.29}, {"F_global", 9.86}, {"env_MB", 3.42}}}};
    if (smap) {
      j["sliding_map_memory_peak"] = {{"grid_bytes", smap_peak.gridTotal()},
                                      {"occupancy_bytes", smap_peak.occupancy_bytes},
                                      {"inflation_bytes", smap_peak.inflation_bytes},
                                      {"counters_bytes", smap_peak.counters_bytes},
                                      {"point_store_bytes", smap_peak.point_store.total()},
                                      {"point_store_points_bytes", smap_peak.point_store.points_bytes},
                                      {"point_store_index_bytes", smap_peak.point_store.index_bytes}};
      j["replica_grid_memory_peak_bytes"] = replica_peak.total();
    }
    for (Run* run : {&local, &global, &local_grow}) {
      nlohmann::json r;
      r["per_scan_wall"] = toJson(summarize(run->ms));
      r["per_scan_cpu"] = toJson(summarize(run->cpu_ms));  // thread CPU time: robust to a loaded machine
      r["memory_final"] = toJson(run->det.memory());
      r["memory_peak"] = toJson(run->peak);
      r["clusters_final"] = run->det.clusterCount();
      r["obs_map_voxels_final"] = run->det.observationMap().size();
      r["history_poses"] = run->det.history().size();
      r["mean_per_scan"] = {{"input_points", run->sum_points / n},
                            {"updated_voxels", run->sum_updated / n},
                            {"remaining_after_current", run->sum_rem / n},
                            {"inferred_by_history", run->sum_hist / n},
                            {"history_raycasts", run->sum_raycasts / n},
                            {"new_frontiers", run->sum_new / n},
                            {"reset_clusters", run->sum_reset / n},
                            {"grown_in_place", run->sum_grown / n}};
      r["scans_with_delta"] = run->deltas;
      j[run == &local ? "F_local" : run == &global ? "F_global" : "F_local_grow_in_place"] = r;
    }
    const double p50l = summarize(local.ms).p50, p50g = summarize(global.ms).p50;
    j["speedup_p50_wall_global_over_local"] = p50l > 0 ? p50g / p50l : 0.0;
    const double c50l = summarize(local.cpu_ms).p50, c50g = summarize(global.cpu_ms).p50;
    j["speedup_p50_cpu_global_over_local"] = c50l > 0 ? c50g / c50l : 0.0;
    std::filesystem::create_directories(args.out);
    const std::string path = (std::filesystem::path(args.out) / "frontier_bench.json").string();
    std::ofstream f(path);
    f << j.dump(2) << "\n";
    if (!f) throw std::runtime_error("cannot write " + path);
    std::cout << j.dump(2) << "\nwritten to " << path << "\n";
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "frontier_bench: " << e.what() << "\n";
    return 1;
  }
}
