// frontier_probe: why camera frontiers stay open beside a flown path. Replays a recorded flight
// (scripts/record_flights.sh) through the frontier detector with the node's config, and after
// every scan compares, for each voxel of a camera-tier cluster within the camera's good range
// and elevation band, the detector's view test (the voxel's stored normal against the incidence
// limit, a line of sight in the recorded map ending occlusion_backoff_m short) with the truth
// world's (a normal from the truth's solid cells around the voxel, the same line cast in the
// truth grid). Where the map blocks a line the truth leaves free, the first blocking map cell is
// described (distance from the voxel, height, whether the truth holds it). The truth world is
// rebuilt from WORLD and SEED (sim::makeWorld), as the simulator does.
//
//   frontier_probe DIR WORLD SEED [--config FILE ...] [--set frontier.KEY=VALUE ...]
//                  [--until S] [--out FILE]
//
// --config: YAML files merged in order (the node's: config/frontier.yaml, then the scenario's);
// none: the built-in defaults. Figures are printed and written as JSON (--out, default
// frontier_probe.json).
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <unordered_map>
#include <vector>

#include "flight_replay.h"
#include "frontier_config_reader.h"
#include "slider/frontier/frontier_detector.h"
#include "slider/frontier/scan_log.h"
#include "slider/frontier/sensor_model.h"
#include "slider/map/grid_replica.h"
#include "slider/sim/world.h"
#include "slider/core/tool_main.h"

using namespace slider;
using core::Vec3;

namespace {

constexpr const char* kUsage =
    "usage: frontier_probe DIR WORLD SEED [--config FILE ...] [--set frontier.KEY=VALUE ...] [--until S] [--out FILE]\n";

// Outward normal of the truth's solid at c: away from the centroid of the occupied cells within
// 0.5 m. Zero when the truth holds nothing there (the voxel is no truth surface).
Vec3 truthNormal(const sim::VoxelWorld& g, const Vec3& c) {
  Vec3 sum = Vec3::Zero();
  int n = 0;
  const double res = g.resolution();
  g.forEachOccupiedInSphere(c, 0.5, [&](const core::Vec3i& v) {
    sum += g.bounds().min + (v.cast<double>() + Vec3::Constant(0.5)) * res - c;
    ++n;
    return true;
  });
  if (n == 0 || sum.norm() < 1e-9) return Vec3::Zero();
  return -sum.normalized();
}

bool truthLineFree(const sim::VoxelWorld& g, const Vec3& a, const Vec3& b) {
  const Vec3 d = b - a;
  const double len = d.norm();
  if (len < 1e-9) return !g.isOccupied(a);
  return g.raycastDistance(a, d / len, len) < 0.0;
}

// The first occupied map point along a -> b (0.02 m steps), if any.
std::optional<Vec3> firstMapBlock(const map::GridReplica& grid, const Vec3& a, const Vec3& b) {
  const Vec3 d = b - a;
  const double len = d.norm();
  const int steps = static_cast<int>(std::ceil(len / 0.02));
  for (int i = 0; i <= steps; ++i) {
    const Vec3 p = a + d * (static_cast<double>(i) / std::max(steps, 1));
    if (grid.isOccupied(p)) return p;
  }
  return std::nullopt;
}

struct VoxelFlags {
  bool truth_ok = false;   // some pose: in range and band, truth normal facing, truth line free
  bool sys_face = false;   // some pose: stored normal facing
  bool gap_line = false;   // some pose: stored normal facing, map line blocked, truth line free
  bool gap_face = false;   // some pose: truth facing and truth line free, stored normal not facing
};

std::string binOf(double v, const std::vector<double>& edges) {
  for (std::size_t i = 0; i + 1 < edges.size(); ++i)
    if (v < edges[i + 1]) return std::to_string(edges[i]).substr(0, 4) + "-" + std::to_string(edges[i + 1]).substr(0, 4);
  return ">" + std::to_string(edges.back()).substr(0, 4);
}

int run(int argc, char** argv) {
  if (argc < 4) {
    std::cerr << kUsage;
    return 2;
  }
  const auto files = bench::FlightFiles::fromDir(argv[1]);
  sim::WorldConfig wc;
  wc.kind = argv[2];
  auto number = [](const std::string& what, const std::string& v) {
    std::size_t used = 0;
    double x = 0.0;
    try { x = std::stod(v, &used); } catch (const std::exception&) { used = 0; }
    if (used != v.size() || !std::isfinite(x) || x < 0.0) throw std::invalid_argument(what + " '" + v + "' is not a number >= 0");
    return x;
  };
  const double seed = number("SEED", argv[3]);
  if (seed != std::floor(seed)) throw std::invalid_argument(std::string("SEED '") + argv[3] + "' is not a whole number");
  wc.seed = static_cast<std::uint64_t>(seed);
  std::vector<std::string> configs, overrides;
  std::string out = "frontier_probe.json";
  double until_s = 1e18;
  for (int i = 4; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--config" && i + 1 < argc) configs.emplace_back(argv[++i]);
    else if (a == "--set" && i + 1 < argc) overrides.emplace_back(argv[++i]);
    else if (a == "--until" && i + 1 < argc) until_s = number("--until", argv[++i]);
    else if (a == "--out" && i + 1 < argc) out = argv[++i];
    else {
      std::cerr << kUsage;
      return 2;
    }
  }
  frontier::FrontierConfig cfg;
  if (!configs.empty()) frontier::readDetectorConfig(config::Config::loadFiles(configs).section("frontier"), cfg);
  if (!overrides.empty()) {
    auto over = config::Config::fromString("{}", "--set", overrides);
    frontier::readDetectorConfig(over.section("frontier"), cfg);
    over.checkAllUsed();
  }
  cfg.validate();
  const sim::World world = sim::makeWorld(wc);
  const sim::VoxelWorld& truth = world.grid;

  frontier::FrontierDetector det(cfg);
  const frontier::SensorModel camera(cfg.camera, cfg.camera_max_incidence_deg);
  map::GridReplica replica(map::ReplicaLayers::kOccupancyOnly);  // as the node holds it
  bench::MapOdomFeed feed(files.map_odom);
  frontier::ScanLogReader reader(files.scans);
  frontier::ScanRecord rec;

  std::map<std::string, std::uint64_t> table;  // per evaluation: the four verdicts
  std::map<std::string, std::uint64_t> blocker_dist, blocker_z, blocker_truth, truth_normal_missing;
  std::unordered_map<std::uint64_t, Vec3> truth_normals;
  std::unordered_map<std::uint64_t, VoxelFlags> flags;
  std::uint64_t evaluations = 0, scans = 0;
  const double vs = cfg.voxel_size_m;
  auto keyOf = [&](const Vec3& c) {
    const core::Vec3i i = (c / vs).array().floor().cast<int>();
    return (static_cast<std::uint64_t>(i.x() + (1 << 20)) << 42) | (static_cast<std::uint64_t>(i.y() + (1 << 20)) << 21) |
           static_cast<std::uint64_t>(i.z() + (1 << 20));
  };
  double last_t = 0;
  while (reader.next(rec)) {
    if (core::toSec(rec.scan.stamp_ns) > until_s) break;
    (void)feed.feedUntil(rec.scan.stamp_ns, replica, [&](const core::Odometry& o) { (void)det.addHistoryPose(o.pose_w); });
    (void)det.processScan(rec.scan, replica);
    ++scans;
    last_t = core::toSec(rec.scan.stamp_ns);
    const core::Pose cam = rec.scan.sensor_pose_w * cfg.lidar_in_body.inverse() * cfg.camera_in_body;  // as the detector
    const double r2 = cfg.camera.good_range_m * cfg.camera.good_range_m;
    for (const std::uint32_t id : det.clusterIds()) {
      const core::FrontierCluster* fc = det.cluster(id);
      if (fc == nullptr || fc->type != core::FrontierType::kCamera) continue;
      const Vec3 nearest = cam.position.cwiseMax(fc->box_w.min).cwiseMin(fc->box_w.max);
      if ((nearest - cam.position).squaredNorm() > r2) continue;
      for (std::size_t i = 0; i < fc->size(); ++i) {
        const Vec3 c(fc->voxels_w[3 * i], fc->voxels_w[3 * i + 1], fc->voxels_w[3 * i + 2]);
        double d = 0;
        if (!camera.inFovAndRange(cam, c, &d)) continue;
        const Vec3 n_sys(fc->normals_w[3 * i], fc->normals_w[3 * i + 1], fc->normals_w[3 * i + 2]);
        const std::uint64_t k = keyOf(c);
        auto it = truth_normals.find(k);
        if (it == truth_normals.end()) it = truth_normals.emplace(k, truthNormal(truth, c)).first;
        const Vec3& n_truth = it->second;
        const bool has_truth = n_truth.squaredNorm() > 0.5;
        const bool sys_face = camera.facing(cam.position, c, n_sys);
        const bool truth_face = has_truth && camera.facing(cam.position, c, n_truth);
        const Vec3 to_s = cam.position - c;
        const Vec3 end = d > cfg.occlusion_backoff_m ? Vec3(c + to_s * (cfg.occlusion_backoff_m / d)) : cam.position;
        const bool map_free = replica.lineFree(cam.position, end, false);
        const bool truth_free = truthLineFree(truth, cam.position, end);
        ++evaluations;
        if (!has_truth) ++truth_normal_missing[c.z() < 0.5 ? "z<0.5" : c.z() < 1.0 ? "z0.5-1" : "z>=1"];
        ++table[std::string("sys_face=") + (sys_face ? "1" : "0") + " truth_face=" + (truth_face ? "1" : "0") +
                " map_free=" + (map_free ? "1" : "0") + " truth_free=" + (truth_free ? "1" : "0")];
        VoxelFlags& f = flags[k];
        f.truth_ok |= truth_face && truth_free;
        f.sys_face |= sys_face;
        f.gap_face |= truth_face && truth_free && !sys_face;
        if (sys_face && !map_free && truth_free) {
          f.gap_line = true;
          if (const auto b = firstMapBlock(replica, cam.position, end)) {
            ++blocker_dist[binOf((*b - c).norm(), {0.0, 0.3, 0.6, 1.0, 2.0, 3.0})];
            ++blocker_z[binOf(b->z(), {-1.0, 0.2, 0.5, 1.0, 1.5, 2.0, 3.0})];
            std::string t = "no truth cell within 0.15 m";
            if (truth.isOccupied(*b)) t = "truth occupied";
            else {
              bool near = false;
              truth.forEachOccupiedInSphere(*b, 0.15, [&](const core::Vec3i&) { near = true; return false; });
              if (near) t = "truth occupied within 0.15 m";
            }
            ++blocker_truth[t];
          }
        }
      }
    }
  }
  // The clusters left at the end: voxels by height and tier; the camera's by what was seen of
  // them along the way.
  const std::vector<double> z_edges = {-1.0, 0.5, 1.0, 1.5, 2.0, 2.5, 3.0, 3.5, 4.0, 6.0, 10.0, 20.0};
  std::uint64_t left = 0, left_truth_ok = 0, left_gap_line = 0, left_gap_face = 0, left_never_evaluated = 0;
  std::map<std::string, std::uint64_t> left_by_z, left_lidar_by_z, left_evaluated_by_z;
  for (const std::uint32_t id : det.clusterIds()) {
    const core::FrontierCluster* fc = det.cluster(id);
    if (fc == nullptr) continue;
    for (std::size_t i = 0; i < fc->size(); ++i) {
      const Vec3 c(fc->voxels_w[3 * i], fc->voxels_w[3 * i + 1], fc->voxels_w[3 * i + 2]);
      if (fc->type != core::FrontierType::kCamera) {
        ++left_lidar_by_z[binOf(c.z(), z_edges)];
        continue;
      }
      ++left;
      ++left_by_z[binOf(c.z(), z_edges)];
      const auto it = flags.find(keyOf(c));
      if (it == flags.end()) {
        ++left_never_evaluated;
        continue;
      }
      ++left_evaluated_by_z[binOf(c.z(), z_edges)];
      left_truth_ok += it->second.truth_ok;
      left_gap_line += it->second.gap_line;
      left_gap_face += it->second.gap_face;
    }
  }
  nlohmann::json j;
  j["flight"] = files.dir;
  j["world"] = wc.kind;
  j["seed"] = wc.seed;
  j["scans"] = scans;
  j["until_s"] = last_t;
  j["clusters_end"] = det.clusterCount();
  j["evaluations"] = evaluations;
  j["lidar_voxels_left_by_z_m"] = left_lidar_by_z;
  j["verdicts"] = table;
  j["gap_blocker_distance_from_voxel_m"] = blocker_dist;
  j["gap_blocker_z_m"] = blocker_z;
  j["gap_blocker_in_truth"] = blocker_truth;
  j["evaluations_without_truth_surface"] = truth_normal_missing;
  j["camera_voxels_left"] = {{"total", left},
                             {"by_z_m", left_by_z},
                             {"never_in_range_and_band", left_never_evaluated},
                             {"in_range_and_band_by_z_m", left_evaluated_by_z},
                             {"truth_visible_from_some_pose", left_truth_ok},
                             {"map_blocked_a_truth_free_line", left_gap_line},
                             {"stored_normal_not_facing_where_truth_faced", left_gap_face}};
  std::ofstream f(out);
  f << j.dump(2) << "\n";
  if (!f) throw std::runtime_error("cannot write " + out);
  std::cout << j.dump(2) << "\nwritten to " << out << "\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) { return slider::core::runTool("frontier_probe", argc, argv, run); }
