// Planner core benchmark: ATSP solver time, global selection (Sel.) time per replan with
// 10 / 50 / 150 viewpoint clusters, local planning time per replan on random cluttered maps.
// Writes <out>/planner_bench.json and prints it.
#include <algorithm>
#include <chrono>
#include <ctime>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <random>
#include <string>
#include <vector>

#include "slider/planner/atsp.h"
#include "slider/planner/local_planner.h"
#include "slider/planner/target_selector.h"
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
    out["n" + std::to_string(n)] = {{"wall", summary(ms)}, {"cpu", summary(cpu)}};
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

}  // namespace

int main(int argc, char** argv) {
  std::string out_dir = "bench_results";
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--out" && i + 1 < argc) out_dir = argv[++i];
    else if (a.rfind("--out=", 0) == 0) out_dir = a.substr(6);
    else { std::cerr << "usage: planner_bench [--out DIR]\n"; return 2; }
  }
  nlohmann::json j;
  j["atsp"] = benchAtsp();
  for (int n : {10, 50, 150}) {
    j["selection_tour"]["vc" + std::to_string(n)] = benchSelection(n, SelectionMode::kTour);
    j["selection_greedy"]["vc" + std::to_string(n)] = benchSelection(n, SelectionMode::kGreedyNearest);
  }
  j["local_planning"] = benchLocal();
  std::filesystem::create_directories(out_dir);
  const auto path = std::filesystem::path(out_dir) / "planner_bench.json";
  std::ofstream(path) << j.dump(2) << "\n";
  std::cout << j.dump(2) << "\nwritten to " << path << "\n";
  return 0;
}
