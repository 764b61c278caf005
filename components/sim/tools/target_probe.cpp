// target_probe: why a mission missed its targets. Replays a run's trajectory (report.json,
// series.trajectory, 10 Hz) through the simulator's geometric observation model, target by
// target, and says for each pose within r_good which test failed first: the camera's vertical
// FoV, the facing limit (the tag's normal against the direction to the camera), or the line of
// sight in the truth world (and how far in front of the tag it was blocked). The world and the
// targets are rebuilt from the simulator's config as the node reads it; the targets' positions
// must match the report's (else the config is not the run's: a one-line error).
//
//   target_probe REPORT_JSON [--config FILE ...] [--set sim.KEY=VALUE ...] [--out FILE]
//
// --config: the simulator's YAML files in order (config/sim.yaml, then the scenario's); the run's
// seeds as run_sim.sh sets them: --set sim.world.seed=S --set sim.targets.seed=S+6. Figures are
// printed and written as JSON (--out, default target_probe.json).
#include <cmath>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "sim_config_reader.h"
#include "slider/node/config.h"
#include "slider/sim/simulator.h"
#include "slider/core/tool_main.h"

using namespace slider;
using core::Vec3;

namespace {

constexpr const char* kUsage =
    "usage: target_probe REPORT_JSON [--config FILE ...] [--set sim.KEY=VALUE ...] [--out FILE]\n";

struct Sample {
  double t = 0.0;
  Vec3 p = Vec3::Zero();
};

struct TargetStats {
  double closest_m = 1e18, closest_t = 0.0;
  double front_m = 1e18, front_t = 0.0;     // closest pose in the FoV and the facing limit (any range)
  double front_block_m = -1.0;              // at that pose: distance in front of the tag the line was blocked (-1: clear)
  int in_range = 0, fov = 0, facing = 0, blocked = 0, visible = 0;
  double first_visible_t = -1.0;
  double blocked_nearest_m = 1e18, blocked_nearest_t = 0.0, blocked_gap_m = 0.0;  // closest blocked pose
};

std::vector<Sample> readTrajectory(const nlohmann::json& report, const std::string& path) {
  const auto* series = report.contains("series") ? &report["series"] : nullptr;
  if (series == nullptr || !series->contains("trajectory") || !(*series)["trajectory"].is_array())
    throw std::runtime_error(path + ": no series.trajectory");
  std::vector<Sample> out;
  for (const auto& row : (*series)["trajectory"]) {
    const bool numbers = row.is_array() && row.size() >= 4 && row[0].is_number() && row[1].is_number() &&
                         row[2].is_number() && row[3].is_number();  // a NaN is written as null
    if (!numbers)
      throw std::runtime_error(path + ": series.trajectory row " + std::to_string(out.size()) + " is not [t, x, y, z, ...] numbers");
    Sample s{row[0].get<double>(), Vec3(row[1].get<double>(), row[2].get<double>(), row[3].get<double>())};
    if (!std::isfinite(s.t) || !s.p.allFinite()) throw std::runtime_error(path + ": series.trajectory holds a non-finite value at t " + std::to_string(s.t));
    out.push_back(s);
  }
  if (out.empty()) throw std::runtime_error(path + ": series.trajectory is empty");
  return out;
}

std::string reason(const TargetStats& s, double r_good, bool report_seen) {
  if (s.visible > 0)
    return report_seen ? "visible"
                       : "visible in " + std::to_string(s.visible) + " replayed poses only (at the model's edge)";
  if (s.in_range == 0) return s.front_m <= 2.0 * r_good ? "never within r_good (in front within 2 r_good)" : "never within r_good";
  if (s.blocked > 0) return "in front within r_good, line of sight blocked";
  if (s.facing > 0) return "within r_good only beside or behind it (facing limit)";
  return "within r_good only outside the vertical FoV";
}

int run(int argc, char** argv) {
  if (argc < 2) {
    std::cerr << kUsage;
    return 2;
  }
  const std::string report_path = argv[1];
  std::vector<std::string> configs, overrides;
  std::string out = "target_probe.json";
  for (int i = 2; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--config" && i + 1 < argc) configs.emplace_back(argv[++i]);
    else if (a == "--set" && i + 1 < argc) overrides.emplace_back(argv[++i]);
    else if (a == "--out" && i + 1 < argc) out = argv[++i];
    else {
      std::cerr << kUsage;
      return 2;
    }
  }
  std::ifstream in(report_path);
  if (!in) throw std::runtime_error("cannot read " + report_path);
  nlohmann::json report;
  try {
    report = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(report_path + ": not JSON (" + e.what() + ")");
  }
  const std::vector<Sample> traj = readTrajectory(report, report_path);
  if (!report.contains("targets") || !report["targets"].contains("truth"))
    throw std::runtime_error(report_path + ": no targets.truth");
  const auto& truth = report["targets"]["truth"];

  sim::SimulatorConfig cfg;
  if (!configs.empty()) sim::readWorldConfig(config::Config::loadFiles(configs).section("sim"), cfg);
  if (!overrides.empty()) {
    auto over = config::Config::fromString("{}", "--set", overrides);
    sim::readWorldConfig(over.section("sim"), cfg);
    over.checkAllUsed();
  }
  const sim::Simulator simr(cfg);
  const sim::VoxelWorld& world = simr.world().grid;
  const sim::ObservationConfig& oc = simr.config().observation;
  const auto& targets = simr.targets();
  if (targets.size() != truth.size())
    throw std::runtime_error("the config places " + std::to_string(targets.size()) + " targets, " + report_path + " holds " +
                             std::to_string(truth.size()) + ": not the run's config (seeds?)");
  for (std::size_t k = 0; k < targets.size(); ++k) {
    const auto& p = truth[k]["position_w"];
    const Vec3 rp(p[0].get<double>(), p[1].get<double>(), p[2].get<double>());
    if ((rp - targets[k].position_w).norm() > 1e-3 || truth[k]["tag_id"].get<int>() != targets[k].tag_id)
      throw std::runtime_error("target " + std::to_string(k) + " of " + report_path + " is " +
                               std::to_string((rp - targets[k].position_w).norm()) +
                               " m from the config's: not the run's config (seeds? --set sim.world.seed=S --set sim.targets.seed=S+6)");
  }

  std::vector<TargetStats> stats(targets.size());
  for (std::size_t k = 0; k < targets.size(); ++k) {
    const sim::Target& tg = targets[k];
    TargetStats& s = stats[k];
    for (const Sample& smp : traj) {
      const core::Pose cam = core::Pose::fromYaw(smp.p, 0.0);  // yaw-only body, camera at its centre
      const double dist = (tg.position_w - cam.position).norm();
      if (dist < s.closest_m) s.closest_m = dist, s.closest_t = smp.t;
      if (dist > oc.r_good_m && dist >= s.front_m) continue;  // neither counted nor a closer front pose
      // The model's own tests, at any range: within r_good it is the simulator's verdict.
      const sim::TargetView v = sim::viewTarget(world, oc, cam, tg.position_w, tg.normal_w, /*check_range=*/false);
      const bool in_front = v.result == sim::ViewTest::kVisible || v.result == sim::ViewTest::kBlocked;
      if (in_front && dist < s.front_m) s.front_m = dist, s.front_t = smp.t, s.front_block_m = v.blocked_in_front_m;
      if (dist > oc.r_good_m) continue;
      ++s.in_range;
      switch (v.result) {
        case sim::ViewTest::kVisible:
          ++s.visible;
          if (s.first_visible_t < 0.0) s.first_visible_t = smp.t;
          break;
        case sim::ViewTest::kFov: ++s.fov; break;
        case sim::ViewTest::kFacing: ++s.facing; break;
        case sim::ViewTest::kBlocked:
          ++s.blocked;
          if (dist < s.blocked_nearest_m) s.blocked_nearest_m = dist, s.blocked_nearest_t = smp.t, s.blocked_gap_m = v.blocked_in_front_m;
          break;
        case sim::ViewTest::kRange: break;  // only at the camera's own position
      }
    }
  }

  nlohmann::json j;
  j["report"] = report_path;
  j["world"] = cfg.world.kind;
  j["world_seed"] = cfg.world.seed;
  j["targets_seed"] = cfg.targets.seed;
  j["poses"] = traj.size();
  j["r_good_m"] = oc.r_good_m;
  j["max_view_angle_deg"] = oc.max_view_angle_deg;
  int mismatched = 0;
  std::printf("%-4s %-6s %-28s %-9s %-16s %-22s %-26s %s\n", "tag", "report", "position (normal)", "probe", "closest m (t)",
              "front m (t, blocked at)", "within r_good: fov/face/los", "reason");
  for (std::size_t k = 0; k < targets.size(); ++k) {
    const sim::Target& tg = targets[k];
    const TargetStats& s = stats[k];
    const bool seen = truth[k].value("seen", false);
    const double seen_s = seen && truth[k]["seen_s"].is_number() ? truth[k]["seen_s"].get<double>() : -1.0;
    // The report's trajectory is sampled 0.02 s off the simulator's 0.1 s checks: a pose on the
    // edge of the model may flip. The report and the replay agree when both saw it within 1 s.
    const bool agree = seen ? (s.first_visible_t >= 0.0 && std::abs(s.first_visible_t - seen_s) <= 1.0) : s.visible <= 2;
    if (!agree) ++mismatched;
    char pos[64], front[64], counts[64];
    std::snprintf(pos, sizeof pos, "%.1f,%.1f,%.1f (%+.1f,%+.1f)", tg.position_w.x(), tg.position_w.y(), tg.position_w.z(),
                  tg.normal_w.x(), tg.normal_w.y());
    if (s.front_m < 1e17)
      std::snprintf(front, sizeof front, "%.1f (%.0f s, %s)", s.front_m, s.front_t,
                    s.front_block_m < 0.0 ? "clear" : (std::to_string(s.front_block_m).substr(0, 4) + " m").c_str());
    else
      std::snprintf(front, sizeof front, "never");
    std::snprintf(counts, sizeof counts, "%d: %d/%d/%d", s.in_range, s.fov, s.facing, s.blocked);
    std::printf("%-4d %-6s %-28s %-9s %-16s %-22s %-26s %s%s\n", tg.tag_id,
                seen ? (std::to_string(static_cast<int>(seen_s)) + "s").c_str() : "missed", pos,
                s.first_visible_t >= 0.0 ? (std::to_string(static_cast<int>(s.first_visible_t)) + "s").c_str() : "-",
                (std::to_string(s.closest_m).substr(0, 4) + " (" + std::to_string(static_cast<int>(s.closest_t)) + ")").c_str(),
                front, counts, reason(s, oc.r_good_m, seen).c_str(), agree ? "" : "  [replay disagrees with the report]");
    nlohmann::json t;
    t["tag_id"] = tg.tag_id;
    t["position_w"] = {tg.position_w.x(), tg.position_w.y(), tg.position_w.z()};
    t["normal_w"] = {tg.normal_w.x(), tg.normal_w.y(), tg.normal_w.z()};
    t["report_seen"] = seen;
    t["report_seen_s"] = seen ? nlohmann::json(seen_s) : nlohmann::json(nullptr);
    t["replay_first_visible_s"] = s.first_visible_t >= 0.0 ? nlohmann::json(s.first_visible_t) : nlohmann::json(nullptr);
    t["replay_agrees"] = agree;
    t["closest_m"] = s.closest_m;
    t["closest_t_s"] = s.closest_t;
    t["front_m"] = s.front_m < 1e17 ? nlohmann::json(s.front_m) : nlohmann::json(nullptr);
    t["front_t_s"] = s.front_m < 1e17 ? nlohmann::json(s.front_t) : nlohmann::json(nullptr);
    t["front_blocked_in_front_m"] = s.front_block_m < 0.0 ? nlohmann::json(nullptr) : nlohmann::json(s.front_block_m);
    t["poses_within_r_good"] = s.in_range;
    t["poses_fov"] = s.fov;
    t["poses_facing"] = s.facing;
    t["poses_blocked"] = s.blocked;
    t["poses_visible"] = s.visible;
    if (s.blocked > 0) {
      t["blocked_nearest_m"] = s.blocked_nearest_m;
      t["blocked_nearest_t_s"] = s.blocked_nearest_t;
      t["blocked_nearest_in_front_m"] = s.blocked_gap_m;
    }
    t["reason"] = reason(s, oc.r_good_m, seen);
    j["targets"].push_back(t);
  }
  j["replay_disagreements"] = mismatched;
  std::ofstream f(out);
  if (!f) throw std::runtime_error("cannot write " + out);
  f << j.dump(1) << "\n";
  std::printf("%d of %zu targets: the replay disagrees with the report; wrote %s\n", mismatched, targets.size(), out.c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) { return slider::core::runTool("target_probe", argc, argv, run); }
