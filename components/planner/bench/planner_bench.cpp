// Planner core benchmark: ATSP solver time, global selection (Sel.) time per replan with
// 10 / 50 / 150 viewpoint clusters, local planning time per replan on random cluttered maps.
// Writes <out>/planner_bench.json and prints it.
//
//   planner_bench [--out DIR] [--replay DIR [--max-replans N] [--no-seen-floor]]
//                 [--closed-loop WORLD[,WORLD...] [--seed N] [--goals N]] [--config F] [--set K=V ...]
//
// --closed-loop: the local planner flies a seeded goal chain on the world's truth grid, with
// plans ending at rest at each goal, flying through them, and giving each up 4 m before it
// (see benchClosedLoop); --config / --set: the planner YAML's limits and local sections (and
// with --replay also planner.fly_through).
//
// --replay DIR: recorded situations of a simulator flight (slider_record, see
// scripts/record_flights.sh) instead of the synthetic ones. The viewpoint clusters and the
// topological graph are not recorded: they are rebuilt by replaying DIR/clusters.fcrec (the
// frontier deltas the stack published) through the viewpoint core (IVC) and the topology core
// on the grid replica rebuilt from DIR/map_odom.slmo, as the nodes do (viewpoint per delta,
// topology every 0.2 s, each new graph version handed to the graph paths). Every 0.1 s of recorded
// time (planner.replan_period_s) the planner core replans from the recorded odometry: Sel. =
// Planner::selectGoal, local planning = Planner::planSelected, timed separately in thread CPU
// time, exactly the two stages the planner node times. The trajectory being flown passed to
// the next replan is the bench's own previous one (the start state follows the recorded
// odometry when the robot is farther than replan_deviation_m from it). As in the node the
// planner sees the grid through the flight envelope: the seen floor (config defaults, in the forest
// without the floor behind occluders as config/scenarios/forest.yaml: the
// occluded sweep of every recorded pose 0.1 s apart, 1 s late, the body at once; swept
// untimed) and, in campus and garage, the scenarios' flight band (0.5 m up); --no-seen-floor
// plans on the bare grid.
#include <array>
#include <algorithm>
#include <cctype>
#include <chrono>
#include <ctime>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "flight_replay.h"
#include "planner_config.h"
#include "slider/core/occupancy_query.h"
#include "slider/core/seen_floor.h"
#include "slider/planner/atsp.h"
#include "slider/planner/planner.h"
#include "slider/topology/topology_core.h"
#include "slider/viewpoint/delta_recording.h"
#include "slider/viewpoint/viewpoint_core.h"
#include "slider/planner/local_planner.h"
#include "slider/planner/target_selector.h"
#include "slider/sim/world.h"
#include "test_grid.h"

using namespace slider;
using namespace slider::planner;
using Clock = std::chrono::steady_clock;

namespace {

nlohmann::json summary(std::vector<double> ms) {
  nlohmann::json j;
  if (ms.empty()) return j;
  double mean = 0.0;
  for (double v : ms) mean += v;
  mean /= static_cast<double>(ms.size());
  double var = 0.0;
  for (double v : ms) var += (v - mean) * (v - mean);
  std::sort(ms.begin(), ms.end());
  const auto p95 = ms[std::min(ms.size() - 1, static_cast<std::size_t>(std::ceil(0.95 * static_cast<double>(ms.size()))) - 1)];
  j["n"] = ms.size();
  j["mean_ms"] = mean;
  j["std_ms"] = std::sqrt(var / static_cast<double>(ms.size()));
  j["p50_ms"] = ms[std::min(ms.size() - 1, static_cast<std::size_t>(std::ceil(0.5 * static_cast<double>(ms.size()))) - 1)];
  j["p95_ms"] = p95;
  j["max_ms"] = ms.back();
  return j;
}

double msSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

// CPU time of this thread (ms): on the shared 2-core machine wall time includes waiting for
// the CPU; both are reported.
double cpuMs() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e3 + static_cast<double>(ts.tv_nsec) * 1e-6;
}

Eigen::MatrixXd randomAtsp(int n, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0.0, 100.0), s(0.0, 30.0);
  std::vector<Eigen::Vector2d> p(static_cast<std::size_t>(n));
  for (auto& q : p) q = {u(rng), u(rng)};
  Eigen::MatrixXd c(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) c(i, j) = i == j ? 0.0 : (p[static_cast<std::size_t>(i)] - p[static_cast<std::size_t>(j)]).norm() + s(rng);
  return c;
}

nlohmann::json benchAtsp() {
  nlohmann::json out;
  std::mt19937 rng(5);
  // Quality vs Held-Karp (heuristic forced) for n <= 12.
  {
    AtspConfig h;
    h.exact_max_nodes = 1;
    double sum_gap = 0.0, worst = 0.0;
    int cnt = 0, optimal = 0;
    for (int n = 5; n <= 12; ++n)
      for (int r = 0; r < 25; ++r) {
        const auto c = randomAtsp(n, rng);
        const double ex = solveOpenAtspExact(c).cost;
        const double gap = solveOpenAtsp(c, h).cost / ex - 1.0;
        sum_gap += gap;
        worst = std::max(worst, gap);
        optimal += gap < 1e-9;
        ++cnt;
      }
    out["heuristic_vs_exact_n5_12"] = {{"instances", cnt}, {"mean_gap", sum_gap / cnt}, {"worst_gap", worst}, {"optimal", optimal}};
  }
  for (int n : {12, 20, 50, 100, 200}) {
    const int reps = n <= 50 ? 20 : (n <= 100 ? 10 : 5);
    std::vector<double> ms, cpu;
    for (int r = 0; r < reps; ++r) {
      const auto c = randomAtsp(n, rng);
      const auto t0 = Clock::now();
      const double c0 = cpuMs();
      const auto res = solveOpenAtsp(c);
      cpu.push_back(cpuMs() - c0);
      ms.push_back(msSince(t0));
      if (res.order.size() != static_cast<std::size_t>(n)) std::cerr << "bad tour\n";
    }
    std::string key = "n";  // not "n" + to_string(n): GCC 12 warns (-Wrestrict, a false positive) once inlined into main
    key += std::to_string(n);
    out[key] = {{"wall", summary(ms)}, {"cpu", summary(cpu)}};
  }
  return out;
}

// Synthetic situation: n VCs with 1..4 viewpoints in a 90 x 70 m area, a sparse graph over
// the viewpoints plus a lattice of odometry nodes, the robot wandering between replans.
nlohmann::json benchSelection(int n_vc, SelectionMode mode) {
  std::mt19937 rng(static_cast<unsigned>(100 + n_vc));
  std::uniform_real_distribution<double> ux(0.0, 90.0), uy(0.0, 70.0), uz(0.5, 3.5), uyaw(-M_PI, M_PI), off(-3.0, 3.0);
  std::uniform_int_distribution<int> nvp(1, 4);
  core::ViewpointClusterSet set;
  core::TopoGraph graph;
  std::uint32_t fc = 1, node = 1;
  for (int k = 0; k < n_vc; ++k) {
    core::ViewpointCluster c;
    c.id = static_cast<std::uint32_t>(k + 1);
    c.center_w = Vec3(ux(rng), uy(rng), 2.0);
    const int m = nvp(rng);
    for (int v = 0; v < m; ++v) {
      core::Viewpoint vp;
      vp.position_w = c.center_w + Vec3(off(rng), off(rng), off(rng) * 0.3);
      vp.yaw_rad = uyaw(rng);
      vp.cluster_id = fc++;
      c.frontier_ids.push_back(vp.cluster_id);
      c.viewpoints.push_back(vp);
      graph.nodes.push_back({node++, vp.position_w, core::TopoNodeKind::kViewpoint});
    }
    set.clusters.push_back(c);
  }
  for (double x = 0; x <= 90; x += 6)
    for (double y = 0; y <= 70; y += 6) graph.nodes.push_back({node++, Vec3(x, y, 1.5), core::TopoNodeKind::kOdometry});
  for (std::size_t i = 0; i < graph.nodes.size(); ++i)
    for (std::size_t j = i + 1; j < graph.nodes.size(); ++j) {
      const double d = (graph.nodes[i].position_w - graph.nodes[j].position_w).norm();
      if (d < 8.5) graph.edges.push_back({graph.nodes[i].id, graph.nodes[j].id, d * 1.1});
    }
  TopoGraphPaths paths(graph);
  TargetSelectorConfig cfg;
  cfg.mode = mode;
  TargetSelector sel(cfg);
  Vec3 robot(45, 35, 1.5), vel(2, 0, 0);
  std::vector<double> ms, cpu;
  int kept = 0;
  for (int r = 0; r < 60; ++r) {
    const auto t0 = Clock::now();
    const double c0 = cpuMs();
    const auto res = sel.select(robot, vel, 0.0, set, paths);
    cpu.push_back(cpuMs() - c0);
    ms.push_back(msSince(t0));
    kept += res.stats.kept_previous;
    if (res.has_goal) {
      const Vec3 d = res.goal.position_w - robot;
      robot += d.normalized() * std::min(0.5, d.norm());  // 0.1 s at 5 m/s
    }
  }
  nlohmann::json j;
  j["wall"] = summary(ms);
  j["cpu"] = summary(cpu);
  j["graph_nodes"] = graph.nodes.size();
  j["graph_edges"] = graph.edges.size();
  j["viewpoints"] = fc - 1;
  j["kept_previous_goal"] = kept;
  return j;
}

nlohmann::json benchLocal() {
  std::vector<double> ms, cpu;
  std::vector<double> exp, boxes, iters;
  int plans = 0, ok = 0, collisions = 0;
  for (int seed = 0; seed < 8; ++seed) {
    std::mt19937 rng(static_cast<unsigned>(seed));
    testutil::TestGrid g(Vec3(-2, -12, -1), Vec3(40, 12, 4), 0.1);
    const Vec3 start(0, 0, 1), goal(36, 0, 1);
    testutil::addForest(g, Vec3(2, -11, -1), Vec3(38, 11, 4), 160, 0.6, rng, {start, goal}, 1.0);
    g.inflate(0.3);
    LocalPlanner lp;
    PlanStart s;
    s.position_w = start;
    core::Trajectory cur;
    core::TimeNs now = 0;
    for (int step = 0; step < 150; ++step) {
      g.setWindow(s.position_w, Vec3(15, 15, 4));
      const auto t0 = Clock::now();
      const double c0 = cpuMs();
      const auto r = lp.plan(s, {s.position_w, goal}, 0.0, g, now, cur.pieces.empty() ? nullptr : &cur);
      cpu.push_back(cpuMs() - c0);
      ms.push_back(msSince(t0));
      ++plans;
      ok += r.success;
      exp.push_back(r.stats.astar_expansions);
      boxes.push_back(r.stats.corridor_boxes);
      iters.push_back(r.stats.refine_iterations);
      collisions += !lp.check(r.trajectory, g).collision_free;
      cur = r.trajectory;
      now += core::fromSec(0.1);
      const auto st = cur.evaluate(now);
      s.position_w = st.position;
      s.velocity_w = st.velocity;
      s.acceleration_w = st.acceleration;
      s.yaw_rad = st.yaw;
      s.yaw_rate = st.yaw_rate;
      if ((s.position_w - goal).norm() < 0.3) break;
    }
  }
  auto mean = [](const std::vector<double>& v) {
    double s = 0;
    for (double x : v) s += x;
    return v.empty() ? 0.0 : s / static_cast<double>(v.size());
  };
  nlohmann::json j;
  j["wall"] = summary(ms);
  j["cpu"] = summary(cpu);
  j["plans"] = plans;
  j["success_rate"] = static_cast<double>(ok) / plans;
  j["returned_colliding"] = collisions;
  j["mean_astar_expansions"] = mean(exp);
  j["mean_corridor_boxes"] = mean(boxes);
  j["mean_refine_iterations"] = mean(iters);
  j["map"] = "40x24x5 m, 160 trees r<=0.6 m, res 0.1 m, inflation 0.3 m, window 30x30x8 m";
  return j;
}


// Closed loop on a world's truth grid (everything known, inflated by the map's 0.4 m, a
// 30 x 30 x 8 m window around the robot): the local planner flies a seeded chain of goals
// (hops of 3-8 m in line of sight, turning up to 60 deg, heights 0.7-3.5 m, free; a U-turn
// after 199 misses), replanning every 0.1 s
// from the trajectory's state, as the node does. "stop": each plan ends at rest at its goal
// (fly_through off); "through": the reference goes on to the next goal and the goal is the
// local planner's via (fly_through on). A goal counts as reached within 0.6 m
// (goal_reached_dist_m), given up after 10 s. Measures what the local planner alone makes of
// such a chain: mean speed, share of time below 1 m/s, speed when a goal is reached.
nlohmann::json benchClosedLoop(const std::string& world_name, std::uint64_t seed, int n_goals, const LocalPlannerConfig& lcfg) {
  sim::World w = world_name == "forest" ? sim::makeForest(seed)
               : world_name == "open"   ? sim::makeForest(seed, 0.0)
               : world_name == "garage" ? sim::makeGarage(seed)
               : world_name == "campus" ? sim::makeCampus(seed)
                                        : throw std::invalid_argument("--closed-loop: unknown world '" + world_name + "' (forest, garage, campus, open)");
  const core::Aabb b = w.grid.bounds();
  const auto d = w.grid.dims();
  testutil::TestGrid g(b.min, b.max, w.grid.resolution());
  for (int z = 0; z < d.z(); ++z)
    for (int y = 0; y < d.y(); ++y)
      for (int x = 0; x < d.x(); ++x)
        if (w.grid.isOccupied(x, y, z)) g.setOccupied(w.grid.center({x, y, z}));
  g.inflate(0.4);
  const Vec3 half(15, 15, 4);
  // The goal chain.
  std::mt19937 rng(static_cast<unsigned>(seed));
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  const double z_lo = std::max(0.7, w.flight_z_min_m + 0.6), z_hi = std::min(3.5, w.flight_z_max_m - 0.5);
  auto freeAround = [&](const Vec3& p) {
    for (double dx = -0.2; dx <= 0.2; dx += 0.1)
      for (double dy = -0.2; dy <= 0.2; dy += 0.1)
        for (double dz = -0.2; dz <= 0.2; dz += 0.1)
          if (g.isInflated(p + Vec3(dx, dy, dz))) return false;
    return true;
  };
  g.setWindowBounds(b);
  std::vector<Vec3> goals{w.start_pose_w.position};
  double heading = w.start_pose_w.yaw();
  for (int tries = 0; static_cast<int>(goals.size()) <= n_goals && tries < 200 * n_goals; ++tries) {
    const double turn = (u01(rng) - 0.5) * 2.0 * (M_PI / 3.0) + (tries % 200 == 199 ? M_PI : 0.0);
    const double hop = 3.0 + 5.0 * u01(rng), yaw = heading + turn;
    const Vec3 p = goals.back() + Vec3(std::cos(yaw), std::sin(yaw), 0.0) * hop;
    const Vec3 q(p.x(), p.y(), z_lo + (z_hi - z_lo) * u01(rng));
    if (!b.contains(q - Vec3::Constant(1.0)) || !b.contains(q + Vec3::Constant(1.0)) || !freeAround(q) ||
        !g.lineFree(goals.back(), q, true))
      continue;
    goals.push_back(q);
    heading = yaw;
  }
  nlohmann::json out;
  out["world"] = world_name;
  out["seed"] = seed;
  out["goals"] = goals.size() - 1;
  out["note"] = "truth grid inflated 0.4 m, window 30x30x8 m, replan 0.1 s, reached within 0.6 m (switch: 4 m), 10 s per goal";
  // stop: each plan ends at rest at its goal, reached at 0.6 m; through: the goal is the via on
  // the way to the next one; switch: plans end at rest at the goal, but the next goal replaces
  // it 4 m before (as a mission's frontier goals vanish when their cluster is seen).
  for (const std::string mode : {"stop", "through", "switch"}) {
    const bool through = mode == "through";
    const double reach_m = mode == "switch" ? 4.0 : 0.6;
    LocalPlanner lp(lcfg);
    PlanStart s;
    s.position_w = goals.front();
    s.yaw_rad = w.start_pose_w.yaw();
    core::Trajectory cur;
    core::TimeNs now = 0;
    double flown = 0.0, t = 0.0, slow_s = 0.0, v_reach = 0.0, vmax = 0.0, amax = 0.0;
    int reached = 0, given_up = 0, plans = 0, failed = 0, collisions = 0;
    std::vector<double> cpu;
    std::map<std::string, int> fail_kinds;
    for (std::size_t gi = 1; gi < goals.size(); ++gi) {
      const Vec3 goal = goals[gi];
      bool ok = false;
      for (double tg = 0.0; tg < 10.0; tg += 0.1) {
        g.setWindow(s.position_w, half);
        std::vector<Vec3> ref{s.position_w, goal};
        if (through && gi + 1 < goals.size()) ref.push_back(goals[gi + 1]);
        const double c0 = cpuMs();
        const auto r = lp.plan(s, ref, 0.0, g, now, cur.pieces.empty() ? nullptr : &cur, through ? &goal : nullptr);
        cpu.push_back(cpuMs() - c0);
        ++plans;
        failed += !r.success;
        if (!r.success)
          ++fail_kinds[std::string(toString(r.stats.failure)) +
                       (r.stats.failure != LocalFailure::kTrajectoryFailed ? ""
                        : r.stats.left_corridor                           ? " (left the corridor)"
                                                                          : " (over the limits)")];
        cur = r.trajectory;
        for (int k = 1; k <= 10; ++k) {  // fly 0.1 s, checked every 10 ms against the truth
          const auto st = cur.evaluate(now + core::fromSec(0.01 * k));
          collisions += w.grid.sphereCollides(st.position, 0.3);
          vmax = std::max(vmax, st.velocity.norm());
          amax = std::max(amax, st.acceleration.norm());
        }
        now += core::fromSec(0.1);
        const Vec3 p0 = s.position_w;
        s = PlanStart::from(cur.evaluate(now));
        flown += (s.position_w - p0).norm();
        t += 0.1;
        if (s.velocity_w.norm() < 1.0) slow_s += 0.1;
        if ((s.position_w - goal).norm() < reach_m) {
          ok = true;
          v_reach += s.velocity_w.norm();
          break;
        }
      }
      reached += ok;
      given_up += !ok;
    }
    nlohmann::json m;
    m["reached"] = reached;
    m["given_up"] = given_up;
    m["time_s"] = t;
    m["flown_m"] = flown;
    m["mean_speed_mps"] = t > 0 ? flown / t : 0.0;
    m["time_below_1mps"] = t > 0 ? slow_s / t : 0.0;
    m["speed_at_reach_mps"] = reached ? v_reach / reached : 0.0;
    m["failed_plans"] = plans ? static_cast<double>(failed) / plans : 0.0;
    m["failures"] = fail_kinds;
    m["collision_samples"] = collisions;
    m["max_speed_mps"] = vmax;
    m["max_accel_mps2"] = amax;
    m["cpu"] = summary(cpu);
    out[mode] = m;
  }
  return out;
}

nlohmann::json benchRecorded(const std::string& dir, std::size_t max_replans, bool seen_floor, PlannerConfig pcfg,
                             const TopoGraphPathsConfig& paths_cfg) {
  const auto files = bench::FlightFiles::fromDir(dir);
  const viewpoint::DeltaRecording rec = viewpoint::loadRecording(files.clusters);
  bench::MapOdomFeed feed(files.map_odom);
  map::GridReplica grid;
  viewpoint::ViewpointConfig vcfg;
  if (files.world == "campus") vcfg.max_height_m = 25.0;  // config/scenarios/campus.yaml
  viewpoint::ViewpointCore vps(vcfg);
  topology::TopologyCore topo{topology::TopologyConfig{}};
  pcfg.selector.v_max = pcfg.local.v_max;  // as the planner node does
  pcfg.selector.yaw_rate_max = pcfg.local.yaw_rate_max;
  Planner planner(pcfg);
  core::TopoGraph graph;
  TopoGraphPaths paths(graph, &grid, paths_cfg);
  core::ViewpointClusterSet set;
  const core::TimeNs period = core::fromSec(0.1), topo_period = core::fromSec(0.2);
  if (rec.steps.empty()) throw std::runtime_error(files.clusters + ": no steps");
  core::SeenFloorConfig floor_cfg;
  floor_cfg.floor_behind_occluders = files.world != "forest";  // config/scenarios/forest.yaml
  core::SeenFloor floor{floor_cfg};
  const double band_min = files.world == "forest" ? -1e4 : 0.5, band_max = files.world == "campus" ? 25.0 : 1e4;
  const core::FlightEnvelopeQuery envelope(grid, band_min, band_max, seen_floor ? &floor : nullptr);
  core::TimeNs t = rec.steps.front().delta.stamp_ns;
  const core::TimeNs t_end = rec.steps.back().delta.stamp_ns;
  core::TimeNs last_topo = t - topo_period;
  std::size_t next_step = 0;
  bool new_set = false, full_recheck = false;
  core::Aabb changed;
  std::uint64_t graph_version = 0;
  core::Trajectory cur;
  bool have_traj = false;
  std::vector<double> floor_cpu, sel_cpu, loc_cpu, sel_wall, loc_wall, vcs, vps_n, graph_nodes, atsp_nodes;
  int replans = 0, with_goal = 0, success = 0, braking = 0, kept = 0, new_goals = 0, exact = 0, colliding = 0, colliding_braking = 0, start_inflated = 0, colliding_start_inflated = 0;
  std::map<std::string, int> failures, failure_details;
  struct GoalBin { int replans = 0, ending_at_goal = 0; std::vector<double> planned, planned_1s, boxes; };
  static constexpr std::array<double, 5> kGoalBins{2.0, 4.0, 6.0, 8.0, 12.0};  // m: upper bounds, then beyond
  std::array<GoalBin, kGoalBins.size() + 1> goal_bins{};
  while (t <= t_end && static_cast<std::size_t>(replans) < max_replans) {
    const auto fed = feed.feedUntil(t, grid);
    full_recheck = full_recheck || fed.keyframe;
    if (!fed.added_w.empty()) changed.extend(fed.added_w);
    while (next_step < rec.steps.size() && rec.steps[next_step].delta.stamp_ns <= t) {
      const auto& st = rec.steps[next_step++];
      (void)vps.update(st.delta, st.robot_w, grid);
      new_set = true;
    }
    if (new_set) set = vps.clusterSet(t);
    if (t - last_topo >= topo_period && feed.lastOdom()) {
      topology::TopologyInput in;
      in.robot_w = feed.lastOdom()->pose_w.position;
      in.clusters = new_set ? &set : nullptr;
      if (!full_recheck) {
        core::Aabb box = changed;
        const double infl = feed.firstUpdate() ? feed.firstUpdate()->inflation_radius_m : 0.0;
        if (!box.empty()) {
          box.min -= Vec3::Constant(infl);
          box.max += Vec3::Constant(infl);
        }
        in.map_changed_w = box;
      }
      (void)topo.update(in, grid);
      new_set = false;
      full_recheck = false;
      changed = core::Aabb{};
      last_topo = t;
      if (topo.version() != graph_version) {
        graph = topo.graph(t);
        paths.setGraph(graph);
        graph_version = topo.version();
      }
    }
    if (seen_floor && feed.lastOdom()) {
      const double c0 = cpuMs();
      floor.addPose(t, feed.lastOdom()->pose_w.position, &grid);
      floor_cpu.push_back(cpuMs() - c0);
    }
    if (feed.lastOdom() && !set.clusters.empty()) {
      PlannerInput in;
      in.now_ns = t;
      in.odometry = *feed.lastOdom();
      in.clusters = &set;
      in.paths = &paths;
      in.map = &envelope;
      in.current = have_traj ? &cur : nullptr;
      auto w0 = Clock::now();
      double c0 = cpuMs();
      PlannerOutput out = planner.selectGoal(in);
      sel_cpu.push_back(cpuMs() - c0);
      sel_wall.push_back(msSince(w0));
      w0 = Clock::now();
      c0 = cpuMs();
      out = planner.planSelected(in, std::move(out));
      loc_cpu.push_back(cpuMs() - c0);
      loc_wall.push_back(msSince(w0));
      ++replans;
      with_goal += out.selection.has_goal;
      success += out.local_success;
      braking += out.braking;
      kept += out.selection.stats.kept_previous;
      new_goals += out.selection.has_goal && !out.selection.stats.kept_previous;
      exact += out.selection.stats.atsp_exact;
      if (out.local.failure != LocalFailure::kNone) {
        ++failures[toString(out.local.failure)];
        std::string d = out.local.detail;   // counts stripped: "(12 pieces, 3 boxes)" -> "(# pieces, # boxes)"
        std::string key;
        for (std::size_t i = 0; i < d.size(); ++i) {
          if (std::isdigit(static_cast<unsigned char>(d[i]))) {
            while (i + 1 < d.size() && (std::isdigit(static_cast<unsigned char>(d[i + 1])) || d[i + 1] == '.')) ++i;
            key += '#';
          } else {
            key += d[i];
          }
        }
        ++failure_details[key];
      }
      // The returned trajectory checked on the grid it was planned on (what the node would publish).
      const bool inflated_start = envelope.isInflated(in.odometry.pose_w.position);
      start_inflated += inflated_start ? 1 : 0;
      if (!out.trajectory.pieces.empty() && !planner.localPlanner().check(out.trajectory, envelope).collision_free) {
        ++colliding;
        colliding_braking += out.braking ? 1 : 0;
        colliding_start_inflated += inflated_start ? 1 : 0;
      }
      if (out.selection.has_goal) {
        // By the goal's distance: how often the plan ends at the goal, and the plan's speed.
        const double gd = (in.odometry.pose_w.position - out.selection.goal.position_w).norm();
        const std::size_t b = static_cast<std::size_t>(std::upper_bound(kGoalBins.begin(), kGoalBins.end(), gd) - kGoalBins.begin());
        GoalBin& gb = goal_bins[b];
        ++gb.replans;
        gb.ending_at_goal += !out.guide_path_w.empty() && (out.guide_path_w.back() - out.selection.goal.position_w).norm() < 0.3;
        if (out.local_success && !out.trajectory.pieces.empty()) {
          const double d = out.trajectory.duration();
          double peak = 0.0;
          for (double tt = 0.0; tt < d; tt += 0.05) peak = std::max(peak, out.trajectory.evaluateLocal(tt).velocity.norm());
          gb.planned.push_back(peak);
          gb.planned_1s.push_back(out.trajectory.evaluateLocal(std::min(1.0, d)).velocity.norm());
          gb.boxes.push_back(out.local.corridor_boxes);
        }
      }
      vcs.push_back(out.selection.stats.clusters_used);
      vps_n.push_back(out.selection.stats.viewpoints);
      atsp_nodes.push_back(out.selection.stats.atsp_nodes);
      graph_nodes.push_back(static_cast<double>(graph.nodes.size()));
      cur = out.trajectory;
      cur.stamp_ns = t;
      have_traj = !cur.pieces.empty();
    }
    t += period;
  }
  auto mean = [](const std::vector<double>& v) {
    double s = 0;
    for (double x : v) s += x;
    return v.empty() ? 0.0 : s / static_cast<double>(v.size());
  };
  auto maxOf = [](const std::vector<double>& v) { return v.empty() ? 0.0 : *std::max_element(v.begin(), v.end()); };
  nlohmann::json j;
  j["source"] = files.dir;
  j["replans"] = replans;
  j["flight_s"] = core::toSec(t_end - rec.steps.front().delta.stamp_ns);
  j["selection"] = {{"cpu", summary(sel_cpu)}, {"wall", summary(sel_wall)}};
  j["local_planning"] = {{"cpu", summary(loc_cpu)}, {"wall", summary(loc_wall)}};
  if (seen_floor) j["seen_floor_add_pose"] = {{"cpu", summary(floor_cpu)}};
  j["replans_with_goal"] = with_goal;
  j["local_success"] = success;
  j["braking"] = braking;
  j["kept_previous_goal"] = kept;
  j["new_goals"] = new_goals;
  j["atsp_exact"] = exact;
  j["returned_colliding"] = colliding;
  j["returned_colliding_braking"] = colliding_braking;
  j["returned_colliding_odometry_in_inflated_cell"] = colliding_start_inflated;
  j["replans_odometry_in_inflated_cell"] = start_inflated;
  j["local_failures"] = failures;
  j["local_failure_details"] = failure_details;
  j["vcs_used_mean"] = mean(vcs);
  j["vcs_used_max"] = maxOf(vcs);
  j["viewpoints_mean"] = mean(vps_n);
  j["atsp_nodes_mean"] = mean(atsp_nodes);
  j["atsp_nodes_max"] = maxOf(atsp_nodes);
  j["graph_nodes_mean"] = mean(graph_nodes);
  j["map_updates_applied"] = feed.updates();
  j["map_updates_rejected"] = feed.rejected();
  for (std::size_t b = 0; b < goal_bins.size(); ++b) {
    const GoalBin& gb = goal_bins[b];
    const std::string lo = b == 0 ? "0" : std::to_string(static_cast<int>(kGoalBins[b - 1]));
    const std::string hi = b < kGoalBins.size() ? std::to_string(static_cast<int>(kGoalBins[b])) : "inf";
    j["plans_by_goal_distance"].push_back({{"goal_distance_m", lo + "-" + hi}, {"replans", gb.replans},
                                           {"ending_at_goal", gb.ending_at_goal}, {"successful", gb.planned.size()},
                                           {"planned_peak_speed_mean", mean(gb.planned)},
                                           {"planned_speed_at_1s_mean", mean(gb.planned_1s)},
                                           {"corridor_boxes_mean", mean(gb.boxes)}});
  }
  return j;
}

}  // namespace

constexpr const char* kUsage =
    "usage: planner_bench [--out DIR] [--replay DIR [--max-replans N] [--no-seen-floor]]\n"
    "                     [--closed-loop WORLD[,WORLD...] [--seed N] [--goals N]]\n"
    "                     [--config PLANNER_YAML] [--set planner.[local.|selection.]KEY=VALUE ...]\n";

// The planner YAML as the node reads it: the file's planner section, then the --set overrides
// (every override key must be one read here): limits and local into `local`, and with `planner`
// its fly_through, mode and selection section (the graph attachment radius into `paths`).
void readConfig(const std::string& file, const std::vector<std::string>& overrides, LocalPlannerConfig& local,
                PlannerConfig* planner, TopoGraphPathsConfig* paths) {
  auto read = [&](const config::Section& sec) {
    readLocalConfig(sec, local);
    if (planner != nullptr && paths != nullptr) {
      sec.get("fly_through", planner->fly_through);
      readSelectionConfig(sec, local, planner->selector, *paths);
    }
  };
  if (!file.empty()) read(config::Config::load(file).section("planner"));
  if (!overrides.empty()) {
    auto over = config::Config::fromString("{}", "--set", overrides);
    read(over.section("planner"));
    over.checkAllUsed();
  }
}

int main(int argc, char** argv) {
  std::string out_dir = "bench_results", replay, closed_loop, config_file;
  std::vector<std::string> overrides;
  std::uint64_t loop_seed = 1;
  int loop_goals = 150;
  std::size_t max_replans = 1'000'000;
  bool seen_floor = true;
  bool bad_arg = false;
  // A whole number in [lo, hi], else a one-line error naming the option.
  auto count = [&](const std::string& opt, const std::string& v, double lo, double hi) -> double {
    std::size_t used = 0;
    double x = 0.0;
    try { x = std::stod(v, &used); } catch (const std::exception&) { used = 0; }
    if (used != v.size() || !(x >= lo && x <= hi) || x != std::floor(x)) {
      std::cerr << "planner_bench: " << opt << " '" << v << "' is not a whole number in [" << lo << ", " << hi << "]\n";
      bad_arg = true;
    }
    return x;
  };
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--out" && i + 1 < argc) out_dir = argv[++i];
    else if (a.rfind("--out=", 0) == 0) out_dir = a.substr(6);
    else if (a == "--replay" && i + 1 < argc) replay = argv[++i];
    else if (a == "--max-replans" && i + 1 < argc) max_replans = static_cast<std::size_t>(count(a, argv[++i], 1, 1e9));
    else if (a == "--no-seen-floor") seen_floor = false;
    else if (a == "--closed-loop" && i + 1 < argc) closed_loop = argv[++i];
    else if (a == "--seed" && i + 1 < argc) loop_seed = static_cast<std::uint64_t>(count(a, argv[++i], 0, 1e15));
    else if (a == "--goals" && i + 1 < argc) loop_goals = static_cast<int>(count(a, argv[++i], 1, 1e5));
    else if (a == "--config" && i + 1 < argc) config_file = argv[++i];
    else if (a == "--set" && i + 1 < argc) overrides.emplace_back(argv[++i]);
    else { std::cerr << kUsage; return 2; }
    if (bad_arg) return 2;
  }
  try {
    nlohmann::json j;
    if (!closed_loop.empty()) {
      // The local planner's configuration as the node reads it: the file's planner.limits and
      // planner.local, then the --set overrides (every override key must be one it reads).
      LocalPlannerConfig lcfg;
      readConfig(config_file, overrides, lcfg, nullptr, nullptr);
      j["benchmark"] = "planner_closed_loop";
      j["config_file"] = config_file;
      j["overrides"] = overrides;
      std::stringstream names(closed_loop);
      for (std::string name; std::getline(names, name, ',');) j["worlds"][name] = benchClosedLoop(name, loop_seed, loop_goals, lcfg);
    } else if (!replay.empty()) {
      j["benchmark"] = "planner_recorded";
      j["note"] = "Sel. = Planner::selectGoal, local = Planner::planSelected per replan (0.1 s of recorded time), thread CPU ms (wall: the same in wall time)";
      j["paper_sel_s"] = {{"forest", 0.014}, {"garage", 0.010}, {"campus", 0.009}};
      const auto files = bench::FlightFiles::fromDir(replay);
      PlannerConfig pcfg;
      TopoGraphPathsConfig paths_cfg;
      readConfig(config_file, overrides, pcfg.local, &pcfg, &paths_cfg);
      j["config_file"] = config_file;
      j["overrides"] = overrides;
      j["worlds"][files.world] = benchRecorded(replay, max_replans, seen_floor, pcfg, paths_cfg);
      j["worlds"][files.world]["seen_floor"] = seen_floor;
    } else {
      j["atsp"] = benchAtsp();
      for (int n : {10, 50, 150}) {
        j["selection_tour"]["vc" + std::to_string(n)] = benchSelection(n, SelectionMode::kTour);
        j["selection_greedy"]["vc" + std::to_string(n)] = benchSelection(n, SelectionMode::kGreedyNearest);
      }
      j["local_planning"] = benchLocal();
    }
    std::filesystem::create_directories(out_dir);
    const auto path = std::filesystem::path(out_dir) / "planner_bench.json";
    std::ofstream f(path);
    f << j.dump(2) << "\n";
    if (!f) throw std::runtime_error("cannot write " + path.string());
    std::cout << j.dump(2) << "\nwritten to " << path << "\n";
  } catch (const std::exception& e) {
    std::cerr << "planner_bench: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
