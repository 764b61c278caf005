// Benchmark of candidate generation (Can. = viewpoint generation + clustering) for IVC vs
// full re-clustering in the same run, and of topology maintenance (Topo.), per update, on
// synthetic growing scenes (small / medium / large), on a replayed recording, or on a
// recorded simulator flight.
//
//   vptopo_bench [--out DIR] [--scenes small,medium,large] [--record DIR] [--replay FILE|DIR]
//                [--max-steps N] [--k-rate-sweep] [--no-recluster]
//
// --replay DIR: a flight recorded by slider_record (scripts/record_flights.sh): the frontier
// cluster deltas the stack's frontier node published (DIR/clusters.fcrec) are applied in order,
// each on the grid replica rebuilt from the recorded map/update samples up to the delta's
// stamp (DIR/map_odom.slmo), with the recorded robot position. Per delta: Can. for IVC and for
// re-clustering (two cores, same input), then Topo. with the IVC cluster set and the box of
// new obstacles since the previous update (a keyframe: every edge in the window re-checked),
// as the topology node does. Scenario override applied: campus viewpoint.template.max_height_m 25.
#include <algorithm>
#include <chrono>
#include <ctime>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <numeric>
#include <sstream>
#include <string>
#include <vector>

#include "slider/topology/topology_core.h"
#include "slider/viewpoint/delta_recording.h"
#include "slider/viewpoint/viewpoint_core.h"
#include "flight_replay.h"
#include "synthetic_scene.h"

namespace {

using slider::core::Vec3;
using Clock = std::chrono::steady_clock;

// Thread CPU time (ms): the machine is shared, so wall time includes waiting for a core.
double cpuMs() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e3 + static_cast<double>(ts.tv_nsec) * 1e-6;
}
struct Stamp {
  Clock::time_point wall = Clock::now();
  double cpu = cpuMs();
};
double ms(const Stamp& a, const Stamp& b) { return b.cpu - a.cpu; }
double wallMs(const Stamp& a, const Stamp& b) { return std::chrono::duration<double, std::milli>(b.wall - a.wall).count(); }

nlohmann::json summary(std::vector<double> v) {
  nlohmann::json j;
  if (v.empty()) return j;
  const double mean = std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
  double var = 0;
  for (double x : v) var += (x - mean) * (x - mean);
  std::sort(v.begin(), v.end());
  const auto pct = [&](double q) { return v[std::min(v.size() - 1, static_cast<std::size_t>(q * static_cast<double>(v.size())))]; };
  j["mean_ms"] = mean;
  j["std_ms"] = std::sqrt(var / static_cast<double>(v.size()));
  j["p50_ms"] = pct(0.5);
  j["p95_ms"] = pct(0.95);
  j["max_ms"] = v.back();
  j["count"] = v.size();
  return j;
}

slider::bench::SceneSpec specFor(const std::string& name) {
  slider::bench::SceneSpec s;
  s.name = name;
  if (name == "small") {
    s.size_x = 40, s.size_y = 30, s.seed = 11;
  } else if (name == "medium") {
    s.size_x = 90, s.size_y = 70, s.seed = 12;  // forest-sized
  } else if (name == "large") {
    s.size_x = 192, s.size_y = 156, s.seed = 13;  // garage-sized
  } else {
    throw std::invalid_argument("unknown scene '" + name + "' (small, medium, large)");
  }
  return s;
}

// Per-update figures shared by the synthetic and the replayed runs: Can. (IVC, and the
// re-clustering on the same input), Topo., and the counters of both cores.
struct Tally {
  std::vector<double> t_ivc, t_re, t_topo, t_ivc_late, t_re_late, w_ivc, w_re, w_topo;
  std::size_t fc_added = 0, fc_removed = 0, fc_changed = 0, vps = 0, unreachable = 0, max_live = 0, max_vcs = 0;
  std::size_t astar = 0, expansions = 0, straight = 0, checked = 0, pruned = 0, repaired = 0;

  void viewpoints(const slider::viewpoint::ViewpointUpdateStats& si, const Stamp& t0, const Stamp& t1) {
    t_ivc.push_back(ms(t0, t1));
    w_ivc.push_back(wallMs(t0, t1));
    fc_added += si.clusters_added;
    fc_removed += si.clusters_removed;
    fc_changed += si.clusters_changed;
    vps += si.viewpoints_generated;
    unreachable = si.unreachable_clusters;
    max_live = std::max(max_live, si.live_clusters);
    max_vcs = std::max(max_vcs, si.total_vcs);
  }
  void recluster(const Stamp& t0, const Stamp& t1) {
    t_re.push_back(ms(t0, t1));
    w_re.push_back(wallMs(t0, t1));
  }
  // After the Can. figures of update k of `total`: the last quarter is kept apart.
  void lateQuarter(std::size_t k, std::size_t total, bool with_recluster) {
    if (k < total * 3 / 4) return;
    t_ivc_late.push_back(t_ivc.back());
    if (with_recluster) t_re_late.push_back(t_re.back());
  }
  void topology(const slider::topology::TopologyStats& ts, const Stamp& t0, const Stamp& t1) {
    t_topo.push_back(ms(t0, t1));
    w_topo.push_back(wallMs(t0, t1));
    astar += ts.astar_searches;
    expansions += ts.astar_expansions;
    straight += ts.straight_tests;
    checked += ts.edges_checked;
    pruned += ts.edges_pruned;
    repaired += ts.edges_repaired;
  }
  void write(nlohmann::json& j, bool with_recluster, const slider::topology::TopologyCore& topo) const {
    j["frontier_clusters_added"] = fc_added;
    j["frontier_clusters_removed"] = fc_removed;
    j["frontier_clusters_changed"] = fc_changed;
    j["live_clusters_max"] = max_live;
    j["viewpoint_clusters_max"] = max_vcs;
    j["viewpoints_generated_ivc"] = vps;
    j["unreachable_clusters_end"] = unreachable;
    j["can_ivc"] = summary(t_ivc);
    j["can_ivc_last_quarter"] = summary(t_ivc_late);
    if (with_recluster) {
      j["can_recluster"] = summary(t_re);
      j["can_recluster_last_quarter"] = summary(t_re_late);
      j["ivc_speedup_mean"] = j["can_recluster"]["mean_ms"].get<double>() / std::max(1e-9, j["can_ivc"]["mean_ms"].get<double>());
      j["ivc_speedup_last_quarter"] = j["can_recluster_last_quarter"]["mean_ms"].get<double>() /
                                       std::max(1e-9, j["can_ivc_last_quarter"]["mean_ms"].get<double>());
    }
    j["topo"] = summary(t_topo);
    j["wall_clock"] = {{"can_ivc", summary(w_ivc)}, {"can_recluster", summary(w_re)}, {"topo", summary(w_topo)}};
    j["topo_astar_searches"] = astar;
    j["topo_astar_expansions"] = expansions;
    j["topo_straight_tests"] = straight;
    j["topo_edges_checked"] = checked;
    j["topo_edges_pruned"] = pruned;
    j["topo_edges_repaired"] = repaired;
    j["topo_nodes_end"] = topo.nodeCount();
    j["topo_edges_end"] = topo.edgeCount();
    j["topo_components_end"] = topo.connectedComponents();
  }
};

// Runs IVC, re-clustering and topology over the steps; `steps` come from the scene (synthetic)
// or from a recording (replay).
nlohmann::json run(slider::bench::SyntheticScene& scene, std::vector<slider::viewpoint::RecordedStep>* steps_in,
                   slider::viewpoint::DeltaRecording* record, std::size_t max_steps,
                   const slider::topology::TopologyConfig& topo_cfg, bool with_recluster) {
  using namespace slider;
  viewpoint::ViewpointConfig ivc_cfg;
  viewpoint::ViewpointConfig re_cfg;
  re_cfg.mode = viewpoint::ClusteringMode::kRecluster;
  viewpoint::ViewpointCore ivc(ivc_cfg), re(re_cfg);
  topology::TopologyCore topo(topo_cfg);
  Tally tally;
  const std::size_t n = steps_in ? steps_in->size() : scene.path().size();
  const std::size_t total = std::min(n, max_steps);
  for (std::size_t k = 0; k < total; ++k) {
    Vec3 robot;
    core::FrontierClusterDelta delta;
    if (steps_in) {
      robot = (*steps_in)[k].robot_w;
      delta = (*steps_in)[k].delta;
    } else {
      robot = scene.path()[k];
    }
    const core::Aabb changed = scene.moveWindow(robot);
    if (!steps_in) delta = scene.frontierDelta(robot, k + 1);
    if (record) record->steps.push_back({robot, delta});
    Stamp t0;
    const auto si = ivc.update(delta, robot, scene.grid());
    Stamp t1;
    tally.viewpoints(si, t0, t1);
    if (with_recluster) {
      t0 = Stamp{};
      (void)re.update(delta, robot, scene.grid());
      t1 = Stamp{};
      tally.recluster(t0, t1);
    }
    tally.lateQuarter(k, total, with_recluster);
    const core::ViewpointClusterSet set = ivc.clusterSet(delta.stamp_ns);
    topology::TopologyInput in;
    in.robot_w = robot;
    in.clusters = &set;
    in.map_changed_w = changed;  // empty box: nothing new in the window, no edge re-check
    t0 = Stamp{};
    const auto ts = topo.update(in, scene.grid());
    t1 = Stamp{};
    tally.topology(ts, t0, t1);
  }
  nlohmann::json j;
  j["steps"] = total;
  tally.write(j, with_recluster, topo);
  // Path quality of the final graph: graph distance / Euclidean distance over node pairs that
  // lie 10-30 m apart along the flown path.
  const auto& path = steps_in ? std::vector<Vec3>{} : scene.path();
  std::vector<double> stretch;
  std::size_t unreachable_pairs = 0;
  for (std::size_t a = 0; a + 15 < std::min(total, path.size()); a += 7) {
    const Vec3 p = path[a], q = path[std::min(a + 15, total - 1)];
    const auto gp = topo.shortestPath(p, q, scene.grid());
    if (!gp) {
      ++unreachable_pairs;
      continue;
    }
    stretch.push_back(gp->cost_m / std::max(1e-6, (q - p).norm()));
  }
  if (!stretch.empty()) {
    j["topo_path_stretch_mean"] = std::accumulate(stretch.begin(), stretch.end(), 0.0) / static_cast<double>(stretch.size());
    j["topo_path_pairs"] = stretch.size();
  }
  j["topo_path_pairs_unlinked"] = unreachable_pairs;
  return j;
}


// A recorded flight (see the header comment).
nlohmann::json runFlight(const slider::bench::FlightFiles& files, std::size_t max_steps,
                         const slider::topology::TopologyConfig& topo_cfg, bool with_recluster) {
  using namespace slider;
  const viewpoint::DeltaRecording rec = viewpoint::loadRecording(files.clusters);
  if (rec.steps.empty()) throw std::runtime_error(files.clusters + ": no steps");
  bench::MapOdomFeed feed(files.map_odom);
  map::GridReplica grid;
  viewpoint::ViewpointConfig ivc_cfg;
  if (files.world == "campus") ivc_cfg.max_height_m = 25.0;  // config/scenarios/campus.yaml
  viewpoint::ViewpointConfig re_cfg = ivc_cfg;
  re_cfg.mode = viewpoint::ClusteringMode::kRecluster;
  viewpoint::ViewpointCore ivc(ivc_cfg), re(re_cfg);
  topology::TopologyCore topo(topo_cfg);
  Tally tally;
  std::size_t keyframes = 0, no_map = 0;
  std::size_t vp_total = 0, vp_in_obstacle = 0;
  double inflation_m = 0.0;
  const std::size_t total = std::min(rec.steps.size(), max_steps);
  core::Aabb changed;
  bool full_recheck = false;
  for (std::size_t k = 0; k < total; ++k) {
    const auto& step = rec.steps[k];
    const auto fed = feed.feedUntil(step.delta.stamp_ns, grid);
    if (feed.firstUpdate()) inflation_m = feed.firstUpdate()->inflation_radius_m;
    full_recheck = full_recheck || fed.keyframe;
    keyframes += fed.keyframe ? 1 : 0;
    if (!fed.added_w.empty()) changed.extend(fed.added_w);
    if (!grid.hasMap()) ++no_map;
    const Vec3 robot = step.robot_w;
    Stamp t0;
    const auto si = ivc.update(step.delta, robot, grid);
    Stamp t1;
    tally.viewpoints(si, t0, t1);
    if (with_recluster) {
      t0 = Stamp{};
      (void)re.update(step.delta, robot, grid);
      t1 = Stamp{};
      tally.recluster(t0, t1);
    }
    tally.lateQuarter(k, total, with_recluster);
    const core::ViewpointClusterSet set = ivc.clusterSet(step.delta.stamp_ns);
    for (const auto& c : set.clusters)
      for (const auto& v : c.viewpoints) {
        ++vp_total;
        vp_in_obstacle += grid.isInflated(v.position_w) ? 1 : 0;
      }
    topology::TopologyInput in;
    in.robot_w = robot;
    in.clusters = &set;
    if (!full_recheck) {
      core::Aabb box = changed;
      if (!box.empty()) {
        box.min -= Vec3::Constant(inflation_m);
        box.max += Vec3::Constant(inflation_m);
      }
      in.map_changed_w = box;  // empty: no new obstacle, no edge re-check
    }
    t0 = Stamp{};
    const auto ts = topo.update(in, grid);
    t1 = Stamp{};
    tally.topology(ts, t0, t1);
    changed = core::Aabb{};
    full_recheck = false;
  }
  nlohmann::json j;
  j["source"] = files.dir;
  j["steps"] = total;
  j["flight_s"] = core::toSec(rec.steps[total - 1].delta.stamp_ns - rec.steps.front().delta.stamp_ns);
  j["map_updates_applied"] = feed.updates();
  j["map_updates_rejected"] = feed.rejected();
  if (!feed.firstError().empty()) j["map_first_rejection"] = feed.firstError();
  j["steps_before_first_keyframe"] = no_map;
  j["keyframes_full_recheck"] = keyframes;
  j["published_viewpoints_checked"] = vp_total;
  j["published_viewpoints_in_inflated_cells"] = vp_in_obstacle;
  tally.write(j, with_recluster, topo);
  return j;
}

}  // namespace

int main(int argc, char** argv) {
  std::string out_dir = "bench_results", record_dir, replay;
  std::vector<std::string> scenes = {"small", "medium", "large"};
  std::size_t max_steps = 1'000'000;
  bool k_sweep = false, no_recluster = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::cerr << "missing value for " << a << "\n";
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--out") out_dir = next();
    else if (a == "--record") record_dir = next();
    else if (a == "--replay") replay = next();
    else if (a == "--max-steps") max_steps = std::stoul(next());
    else if (a == "--k-rate-sweep") k_sweep = true;
    else if (a == "--no-recluster") no_recluster = true;  // flight replay: IVC + Topo. only (profiling)
    else if (a == "--scenes") {
      scenes.clear();
      std::stringstream ss(next());
      for (std::string s; std::getline(ss, s, ',');) scenes.push_back(s);
    } else {
      std::cerr << "usage: vptopo_bench [--out DIR] [--scenes small,medium,large] [--record DIR] [--replay FILE|DIR] "
                   "[--max-steps N] [--k-rate-sweep] [--no-recluster]\n";
      return 2;
    }
  }
  try {
    std::filesystem::create_directories(out_dir);
    nlohmann::json result;
    result["benchmark"] = "vptopo_bench";
    result["note"] = "Can. = ViewpointCore::update (viewpoint generation + clustering + cost updates); Topo. = TopologyCore::update; thread CPU ms per update (wall_clock: the same in wall time, includes waiting on the shared 2-core machine)";
    slider::topology::TopologyConfig topo_cfg;
    if (!replay.empty() && std::filesystem::is_directory(replay)) {
      const auto files = slider::bench::FlightFiles::fromDir(replay);
      std::cerr << "flight " << files.world << ": " << files.dir << "\n";
      result["replay"] = replay;
      result["paper_s"] = {{"forest", {{"Can", 0.030}, {"Topo", 0.019}}},
                           {"garage", {{"Can", 0.022}, {"Topo", 0.009}}},
                           {"campus", {{"Can", 0.034}, {"Topo", 0.010}}}};
      result["scenes"][files.world] = runFlight(files, max_steps, topo_cfg, !no_recluster);
    } else if (!replay.empty()) {
      auto rec = slider::viewpoint::loadRecording(replay);
      slider::bench::SyntheticScene scene(rec);
      result["replay"] = replay;
      result["scenes"][rec.scene] = run(scene, &rec.steps, nullptr, max_steps, topo_cfg, true);
    } else {
      for (const auto& name : scenes) {
        slider::bench::SyntheticScene scene(specFor(name));
        slider::viewpoint::DeltaRecording rec;
        scene.fillRecordingHeader(rec);
        std::cerr << "scene " << name << ": " << scene.obstacleCount() << " obstacles, " << scene.patchCount()
                  << " surface patches, " << scene.path().size() << " steps\n";
        auto j = run(scene, nullptr, record_dir.empty() ? nullptr : &rec, max_steps, topo_cfg, true);
        j["world_m"] = {scene.spec().size_x, scene.spec().size_y, scene.spec().size_z};
        j["obstacles"] = scene.obstacleCount();
        j["surface_patches"] = scene.patchCount();
        result["scenes"][name] = j;
        if (!record_dir.empty()) {
          std::filesystem::create_directories(record_dir);
          slider::viewpoint::saveRecording(rec, record_dir + "/" + name + ".fcrec");
        }
        std::cerr << j.dump(2) << "\n";
      }
      if (k_sweep) {
        for (double k : {1.2, 1.5, 2.0, 3.0}) {
          slider::bench::SyntheticScene scene(specFor("medium"));
          slider::topology::TopologyConfig c;
          c.k_rate = k;
          auto j = run(scene, nullptr, nullptr, max_steps, c, false);
          nlohmann::json s;
          s["topo"] = j["topo"];
          s["nodes"] = j["topo_nodes_end"];
          s["edges"] = j["topo_edges_end"];
          s["components"] = j["topo_components_end"];
          s["path_stretch_mean"] = j.value("topo_path_stretch_mean", 0.0);
          s["pairs_unlinked"] = j["topo_path_pairs_unlinked"];
          std::ostringstream key;
          key << k;
          result["k_rate_sweep_medium"][key.str()] = s;
          std::cerr << "k_rate " << k << ": " << s.dump() << "\n";
        }
      }
    }
    const std::string file = out_dir + "/vptopo_bench.json";
    std::ofstream os(file);
    os << result.dump(2) << "\n";
    std::cout << result.dump(2) << "\n";
    std::cerr << "wrote " << file << "\n";
  } catch (const std::exception& e) {
    std::cerr << "vptopo_bench: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
