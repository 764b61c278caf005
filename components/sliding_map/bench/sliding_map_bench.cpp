// sliding_map benchmark. Writes bench_results/sliding_map_bench.json (directory from --out).
//   sliding_map_bench [--out DIR] [--scans N] [--points N] [--raycast-scans N] [--quick]
//   sliding_map_bench --replay FLIGHT_DIR [--out DIR]   (writes DIR/sliding_map_replay.json)
// --replay: the map/update stream a recorded flight's sliding map published
// (FLIGHT_DIR/map_odom.slmo, scripts/record_flights.sh) applied to the two replicas the
// consumer nodes hold (with the inflated layer: planner, topology, viewpoint; occupancy only:
// frontier), CPU per delta and per keyframe, and the replica checked against a grid built
// afresh from the last keyframe.
// Figures: insertScan (20k-point scans of a synthetic cluttered scene, 5 m/s flight at 10 Hz),
// slide, takeUpdate (delta / keyframe), hit-only vs miss counting (raycasting), point store
// kd-tree (nanoflann dynamic) vs brute force: insert / box delete / radius / kNN, memory per
// structure for 30x30x8 m and 30x30x30 m windows.
#include <algorithm>
#include <chrono>
#include <ctime>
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

#include "map_odom_log.h"
#include "slider/map/grid_replica.h"
#include "slider/sliding_map/sliding_map.h"
#include "synthetic_scene.h"

using namespace slider;
using namespace slider::sliding_map;
using nlohmann::json;

namespace {

// Timings are THREAD CPU time (ms): the machine is shared by several builds at once, so wall
// time mostly measures the scheduler. The flights also report their total wall time.
struct CpuClock {
  using time_point = double;
  static double now() {
    timespec ts{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return static_cast<double>(ts.tv_sec) * 1e3 + static_cast<double>(ts.tv_nsec) * 1e-6;
  }
};
double msSince(double t0) { return CpuClock::now() - t0; }
using Clock = CpuClock;

json summary(std::vector<double> v) {
  json j;
  j["count"] = v.size();
  if (v.empty()) return j;
  std::sort(v.begin(), v.end());
  double sum = 0;
  for (double x : v) sum += x;
  const auto at = [&](double q) { return v[std::min(v.size() - 1, static_cast<std::size_t>(q * static_cast<double>(v.size())))]; };
  j["mean"] = sum / static_cast<double>(v.size());
  j["p50"] = at(0.5);
  j["p95"] = at(0.95);
  j["max"] = v.back();
  return j;
}

struct FlightResult {
  json j;
  std::vector<core::LidarScan> scans;  // kept for reuse
};

// A square loop of 30 m legs at 0.5 m per scan, altitude 1.0-2.0 m.
std::vector<Vec3> flightPath(int scans) {
  std::vector<Vec3> path;
  Vec3 p(-40, -40, 1.5);
  int leg = 0;
  for (int k = 0; k < scans; ++k) {
    const Vec3 dir = (leg % 2 == 0) ? Vec3(1, 0, 0) : Vec3(0, 1, 0);
    p += dir * 0.5 * ((leg % 4 < 2) ? 1.0 : -1.0);
    if ((k + 1) % 60 == 0) ++leg;
    p.z() = 1.5 + 0.5 * std::sin(0.05 * k);
    path.push_back(p);
  }
  return path;
}

json runFlight(const SlidingMapConfig& cfg, const std::vector<core::LidarScan>& scans, bool check_replica) {
  const auto wall0 = std::chrono::steady_clock::now();
  SlidingMap map(cfg);
  map::GridReplica replica;
  std::vector<double> insert_ms, slide_ms, delta_ms, apply_ms, keyframe_ms, keyframe_apply_ms;
  std::vector<double> delta_cells;
  std::size_t used = 0, dropped = 0, slides = 0;
  replica.applyUpdate(map.takeUpdate(0, true));
  for (std::size_t k = 0; k < scans.size(); ++k) {
    const auto& s = scans[k];
    auto t0 = Clock::now();
    const SlideStats sl = map.updatePosition(s.sensor_pose_w.position);
    const double slide = msSince(t0);
    if (sl.slid) {
      slide_ms.push_back(slide);
      ++slides;
    }
    t0 = Clock::now();
    const ScanInsertStats st = map.insertScan(s);
    insert_ms.push_back(msSince(t0));
    used += st.points_used;
    dropped += st.points_in - st.points_used;
    t0 = Clock::now();
    const bool kf = k % 50 == 49;
    const core::MapUpdate u = map.takeUpdate(static_cast<core::TimeNs>(k), kf);
    (kf ? keyframe_ms : delta_ms).push_back(msSince(t0));
    if (!kf) delta_cells.push_back(static_cast<double>((u.occupied_added.size() + u.occupied_removed.size()) / 3));
    if (check_replica) {
      t0 = Clock::now();
      const auto r = replica.applyUpdate(u);
      (kf ? keyframe_apply_ms : apply_ms).push_back(msSince(t0));
      if (!r.ok()) std::cerr << "replica: " << r.reason << "\n";
    }
  }
  json j;
  j["wall_s_total"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  j["timing"] = "thread CPU time, ms";
  j["scans"] = scans.size();
  j["points_per_scan_mean"] = static_cast<double>(used + dropped) / static_cast<double>(scans.size());
  j["points_used_total"] = used;
  j["points_dropped_total"] = dropped;
  j["insert_scan_ms"] = summary(insert_ms);
  j["slides"] = slides;
  j["slide_ms"] = summary(slide_ms);
  j["take_update_delta_ms"] = summary(delta_ms);
  j["take_update_keyframe_ms"] = summary(keyframe_ms);
  j["delta_cells"] = summary(delta_cells);
  j["occupied_cells_end"] = map.grid().occupiedCount();
  j["point_store_points_end"] = map.pointStore().size();
  if (check_replica) {
    j["replica_apply_delta_ms"] = summary(apply_ms);
    j["replica_apply_keyframe_ms"] = summary(keyframe_apply_ms);
    j["replica_equal_at_end"] = map.grid().occupiedCells() == replica.occupiedCells();
  }
  const SlidingMapMemory m = map.memoryBytes();
  j["memory_bytes"] = {{"occupancy", m.occupancy_bytes}, {"inflation", m.inflation_bytes},
                       {"counters", m.counters_bytes}, {"change_set", m.changes_bytes},
                       {"grid_total", m.gridTotal()}, {"point_store", m.point_store.total()},
                       {"total", m.total()}, {"replica_total", replica.memoryBytes().total()}};
  return j;
}

json benchPointStore(PointStoreBackend backend, const std::vector<Vec3f>& cloud, std::size_t queries) {
  PointStoreConfig pc;
  pc.backend = backend;
  LocalPointStore store(pc);
  std::vector<double> insert_ms, delete_ms;
  const std::size_t batch = 5000;
  for (std::size_t i = 0; i < cloud.size(); i += batch) {
    std::vector<Vec3f> b(cloud.begin() + static_cast<std::ptrdiff_t>(i),
                         cloud.begin() + static_cast<std::ptrdiff_t>(std::min(cloud.size(), i + batch)));
    const auto t0 = Clock::now();
    store.insert(b);
    insert_ms.push_back(msSince(t0));
  }
  const std::size_t n = store.size();
  std::mt19937 rng(9);
  std::uniform_int_distribution<std::size_t> pick(0, cloud.size() - 1);
  std::normal_distribution<float> jitter(0.0f, 0.3f);
  std::vector<Vec3f> qs;
  for (std::size_t q = 0; q < queries; ++q) qs.push_back(cloud[pick(rng)] + Vec3f(jitter(rng), jitter(rng), jitter(rng)));
  std::size_t found = 0;
  auto t0 = Clock::now();
  for (const auto& q : qs) found += store.radiusSearch(q, 0.5f).size();
  const double radius_us = msSince(t0) * 1000.0 / static_cast<double>(qs.size());
  t0 = Clock::now();
  for (const auto& q : qs) found += store.nearestK(q, 10).size();
  const double knn_us = msSince(t0) * 1000.0 / static_cast<double>(qs.size());
  t0 = Clock::now();
  for (const auto& q : qs) found += store.nearestK(q, 1).size();
  const double nn_us = msSince(t0) * 1000.0 / static_cast<double>(qs.size());
  // box delete as the window slides by 1 m along x, 10 times
  core::Aabb box;
  box.min = Vec3(-1e9, -1e9, -1e9);
  box.max = Vec3(1e9, 1e9, 1e9);
  float xmin = cloud.front().x();
  for (const auto& p : cloud) xmin = std::min(xmin, p.x());
  std::size_t deleted = 0;
  for (int s = 1; s <= 10; ++s) {
    box.min.x() = static_cast<double>(xmin) + s;
    t0 = Clock::now();
    deleted += store.removeOutside(box);
    delete_ms.push_back(msSince(t0));
  }
  json j;
  j["points"] = n;
  j["insert_batch_5000_ms"] = summary(insert_ms);
  j["radius_0_5m_query_us"] = radius_us;
  j["knn10_query_us"] = knn_us;
  j["nn1_query_us"] = nn_us;
  j["box_delete_1m_slide_ms"] = summary(delete_ms);
  j["deleted_points"] = deleted;
  j["memory_bytes_after"] = store.memoryBytes().total();
  j["checksum"] = found;
  return j;
}

// Replays a recorded map/update stream into both kinds of replica (see the header comment).
json replayReplicas(const std::string& flight_dir) {
  bench::MapOdomLogReader reader(flight_dir + "/map_odom.slmo");
  map::GridReplica inflated(map::ReplicaLayers::kOccupancyAndInflation);
  map::GridReplica occupancy(map::ReplicaLayers::kOccupancyOnly);
  std::vector<double> delta_ms, slid_delta_ms, still_delta_ms, keyframe_ms, delta_occ_ms, keyframe_occ_ms, delta_cells, keyframe_cells;
  std::optional<core::MapUpdate> last_keyframe;
  std::vector<core::MapUpdate> since_keyframe;  // the deltas after it (for the check at the end)
  std::size_t rejected = 0;
  core::TimeNs t_first = 0, t_last = 0;
  bench::MapOdomLogReader::Record rec;
  while (reader.next(rec)) {
    const auto* u = std::get_if<core::MapUpdate>(&rec);
    if (u == nullptr) continue;
    if (t_first == 0) t_first = u->stamp_ns;
    t_last = u->stamp_ns;
    auto t0 = Clock::now();
    const map::ApplyResult r = inflated.applyUpdate(*u);
    const bool ok = r.ok();
    (u->keyframe ? keyframe_ms : delta_ms).push_back(msSince(t0));
    if (!u->keyframe) (r.slid ? slid_delta_ms : still_delta_ms).push_back(delta_ms.back());
    t0 = Clock::now();
    const bool ok_occ = occupancy.applyUpdate(*u).ok();
    (u->keyframe ? keyframe_occ_ms : delta_occ_ms).push_back(msSince(t0));
    (u->keyframe ? keyframe_cells : delta_cells)
        .push_back(static_cast<double>((u->occupied_added.size() + u->occupied_removed.size()) / 3));
    if (!ok || !ok_occ) ++rejected;
    if (u->keyframe) {
      last_keyframe = *u;
      since_keyframe.clear();
    } else {
      since_keyframe.push_back(*u);
    }
  }
  json j;
  j["flight"] = flight_dir;
  j["timing"] = "thread CPU time, ms";
  j["updates"] = delta_ms.size() + keyframe_ms.size();
  j["keyframes"] = keyframe_ms.size();
  j["rejected"] = rejected;
  j["span_s"] = core::toSec(t_last - t_first);
  j["delta_cells"] = summary(delta_cells);
  j["keyframe_cells"] = summary(keyframe_cells);
  j["inflated_replica_delta_ms"] = summary(delta_ms);
  j["inflated_replica_keyframe_ms"] = summary(keyframe_ms);
  j["inflated_replica_delta_with_slide_ms"] = summary(slid_delta_ms);
  j["inflated_replica_delta_without_slide_ms"] = summary(still_delta_ms);
  j["occupancy_replica_delta_ms"] = summary(delta_occ_ms);
  j["occupancy_replica_keyframe_ms"] = summary(keyframe_occ_ms);
  auto total = [](const std::vector<double>& a, const std::vector<double>& b) {
    double s = 0;
    for (double x : a) s += x;
    for (double x : b) s += x;
    return s;
  };
  const double span = std::max(1e-9, core::toSec(t_last - t_first));
  j["inflated_replica_cpu_ms_per_sim_s"] = total(delta_ms, keyframe_ms) / span;
  j["occupancy_replica_cpu_ms_per_sim_s"] = total(delta_occ_ms, keyframe_occ_ms) / span;
  j["inflated_replica_memory_bytes"] = inflated.memoryBytes().total();
  j["occupancy_replica_memory_bytes"] = occupancy.memoryBytes().total();
  // The replica's state after the whole stream against a grid built afresh from the last
  // keyframe and the deltas after it: equal occupied cells and equal inflation per cell.
  bool equal = false;
  if (last_keyframe) {
    map::GridReplica fresh;
    fresh.applyUpdate(*last_keyframe);
    for (const core::MapUpdate& u : since_keyframe) fresh.applyUpdate(u);
    equal = fresh.occupiedCells() == inflated.occupiedCells() && fresh.occupiedCells() == occupancy.occupiedCells();
    const map::OccupancyGrid* a = fresh.grid();
    const map::OccupancyGrid* b = inflated.grid();
    if (equal && a != nullptr && b != nullptr) {
      const map::IndexBox w = a->index().window();
      Vec3i i;
      for (i.x() = w.min.x(); equal && i.x() <= w.max.x(); ++i.x())
        for (i.y() = w.min.y(); equal && i.y() <= w.max.y(); ++i.y())
          for (i.z() = w.min.z(); i.z() <= w.max.z(); ++i.z())
            if (a->inflationCount(i) != b->inflationCount(i)) { equal = false; break; }
    }
  }
  j["replicas_equal_to_fresh_at_end"] = equal;
  return j;
}

}  // namespace

int main(int argc, char** argv) {
  std::string out_dir = "bench_results";
  int n_scans = 300, n_points = 20000, raycast_scans = 60;
  std::string replay_dir;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) { std::cerr << "missing value for " << a << "\n"; std::exit(2); }
      return argv[++i];
    };
    if (a == "--out") out_dir = next();
    else if (a == "--scans") n_scans = std::stoi(next());
    else if (a == "--points") n_points = std::stoi(next());
    else if (a == "--raycast-scans") raycast_scans = std::stoi(next());
    else if (a == "--quick") { n_scans = 60; raycast_scans = 10; }
    else if (a == "--replay") replay_dir = next();
    else { std::cerr << "unknown argument " << a << "\n"; return 2; }
  }
  if (!replay_dir.empty()) {
    json out;
    try {
      out = replayReplicas(replay_dir);
    } catch (const std::exception& e) {
      std::cerr << "sliding_map_bench: --replay " << replay_dir << ": " << e.what() << "\n";
      return 1;
    }
    out["benchmark"] = "sliding_map_replay";
    std::filesystem::create_directories(out_dir);
    const std::string path_out = out_dir + "/sliding_map_replay.json";
    std::ofstream(path_out) << out.dump(2) << "\n";
    std::cout << out.dump(2) << "\nwritten to " << path_out << "\n";
    return 0;
  }
  json out;
  out["benchmark"] = "sliding_map";
  out["config"] = {{"scans", n_scans}, {"returns_per_scan", n_points}, {"scene", "synthetic: 900 pillars + 250 boxes + ground, 120x120 m"},
                   {"flight", "0.5 m per scan (5 m/s at 10 Hz), z 1.0-2.0 m"}};
  const sliding_map::testing::SyntheticScene scene(60.0, 900, 250, 42);
  std::mt19937 rng(1);
  const auto path = flightPath(n_scans);
  std::vector<core::LidarScan> scans;
  std::size_t total_pts = 0;
  for (int k = 0; k < n_scans; ++k) {
    scans.push_back(scene.scan(path[static_cast<std::size_t>(k)], static_cast<std::size_t>(n_points), 13.0, rng, k, true));
    total_pts += scans.back().size();
  }
  out["config"]["returns_per_scan_mean"] = static_cast<double>(total_pts) / n_scans;

  SlidingMapConfig base;  // 30x30x8 m, 0.1 m, inflation 0.3 m, 2 hits, no misses
  std::cout << "flight 30x30x8 hits only...\n";
  out["flight_30x30x8_hits_only"] = runFlight(base, scans, true);
  SlidingMapConfig no_store = base;
  no_store.point_store_enabled = false;
  std::cout << "flight 30x30x8 without point store...\n";
  out["flight_30x30x8_hits_only_no_point_store"] = runFlight(no_store, scans, false);
  SlidingMapConfig misses = base;
  misses.misses_to_clear = 2;
  std::cout << "flight 30x30x8 with miss counting (raycasting)...\n";
  const std::vector<core::LidarScan> few(scans.begin(), scans.begin() + std::min<std::ptrdiff_t>(raycast_scans, n_scans));
  out["flight_30x30x8_miss_counting"] = runFlight(misses, few, true);
  SlidingMapConfig tall = base;
  tall.window_size_m = Vec3(30, 30, 30);
  std::cout << "flight 30x30x30 hits only...\n";
  out["flight_30x30x30_hits_only"] = runFlight(tall, few, true);

  // point store: clouds as the sliding map stores them (downsampled to 0.1 m), and larger
  std::cout << "point store...\n";
  SlidingMapConfig cap = base;
  cap.window_size_m = Vec3(60, 60, 8);
  cap.slide_threshold_m = 4.0;
  SlidingMap collector(cap);
  for (std::size_t k = 0; k < scans.size(); k += 2) collector.insertScan(scans[k]);
  std::vector<Vec3f> cloud = collector.pointStore().points();
  std::shuffle(cloud.begin(), cloud.end(), rng);
  json ps;
  for (std::size_t n : {std::size_t{20000}, std::size_t{100000}, cloud.size()}) {
    if (n > cloud.size()) continue;
    std::vector<Vec3f> c(cloud.begin(), cloud.begin() + static_cast<std::ptrdiff_t>(n));
    const std::string key = std::to_string(n);
    ps[key]["nanoflann_dynamic"] = benchPointStore(PointStoreBackend::kNanoflann, c, 2000);
    ps[key]["brute_force"] = benchPointStore(PointStoreBackend::kBruteForce, c, n > 50000 ? 100 : 300);
  }
  out["point_store"] = ps;

  std::filesystem::create_directories(out_dir);
  const std::string path_out = out_dir + "/sliding_map_bench.json";
  std::ofstream(path_out) << out.dump(2) << "\n";
  std::cout << out.dump(2) << "\nwritten to " << path_out << "\n";
  return 0;
}
