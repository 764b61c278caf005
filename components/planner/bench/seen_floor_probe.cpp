// seen_floor_probe: why the planner's seen floor allowed the robot at a point. Replays a flight
// recorded by slider_record (scripts/record_flights.sh, or run_sim.sh --record DIR) through
// core::SeenFloor as the planner node sweeps it (the config defaults: an odometry pose every
// 0.1 s, its beams sweep_delay_s late with the replayed map as occluder, the body at once) and
// prints every pose that changed the span of the column holding the point, and for each sweep
// that brought the floor under the robot's bottom (z - clearance_m) the beam's path towards the
// point with the world's truth and the map's occupied cells under it; at the end the spans,
// truth and map cells of the columns around the point. The truth world is rebuilt from WORLD
// and SEED (sim::makeWorld), as the simulator does. In the forest the floor behind occluders
// is off, as config/scenarios/forest.yaml has it.
//
//   seen_floor_probe DIR WORLD SEED X,Y,Z T_END_S
#include <cmath>
#include <cstdio>
#include <exception>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "flight_replay.h"
#include "slider/core/seen_floor.h"
#include "slider/sim/world.h"
#include "slider/core/tool_main.h"

using namespace slider;

namespace {

core::Vec3 parsePoint(const std::string& s) {
  std::stringstream in(s);
  double x = 0, y = 0, z = 0;
  char c1 = 0, c2 = 0;
  if (!(in >> x >> c1 >> y >> c2 >> z) || c1 != ',' || c2 != ',' || !std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z))
    throw std::invalid_argument("point '" + s + "': expected X,Y,Z (finite metres)");
  return {x, y, z};
}

int run(int argc, char** argv) {
  if (argc != 6) {
    std::cerr << "usage: seen_floor_probe DIR WORLD SEED X,Y,Z T_END_S\n";
    return 2;
  }
  const auto files = bench::FlightFiles::fromDir(argv[1]);
  sim::WorldConfig wc;
  wc.kind = argv[2];
  wc.seed = std::stoull(argv[3]);
  const sim::World world = sim::makeWorld(wc);
  const core::Vec3 p = parsePoint(argv[4]);
  const double t_end_s = std::stod(argv[5]);
  if (!(t_end_s >= 0.0)) throw std::invalid_argument("T_END_S must be >= 0");
  const core::TimeNs t_end = core::fromSec(t_end_s);
  core::SeenFloorConfig cfg;  // config/planner.yaml's seen_floor defaults
  cfg.enabled = true;
  cfg.floor_behind_occluders = wc.kind != "forest";  // config/scenarios/forest.yaml turns it off
  core::SeenFloor floor(cfg);
  map::GridReplica grid;
  bench::MapOdomFeed feed(files.map_odom);
  const double res = world.grid.resolution();
  auto truthTop = [&](double x, double y, double below) {  // the highest truth voxel's top at or under `below`
    for (double z = below; z > world.grid.bounds().min.z(); z -= res)
      if (world.grid.isOccupied(core::Vec3(x, y, z)))
        return world.grid.bounds().min.z() + (world.grid.index(core::Vec3(x, y, z)).z() + 1) * res;
    return -std::numeric_limits<double>::infinity();
  };
  auto mapCells = [&](double x, double y, double z0, double z1) {  // the map's occupied cells' centres
    std::string s;
    char buf[16];
    for (double z = z0; z <= z1; z += grid.resolution())
      if (grid.isOccupied(core::Vec3(x, y, z))) {
        std::snprintf(buf, sizeof buf, "%.2f ", (std::floor(z / grid.resolution()) + 0.5) * grid.resolution());
        s += buf;
      }
    return s.empty() ? std::string("-") : s;
  };
  float prev_lo = std::numeric_limits<float>::infinity(), prev_hi = -std::numeric_limits<float>::infinity();
  const double bottom = p.z() - cfg.clearance_m, slope = std::tan(-cfg.min_elevation_deg * M_PI / 180.0);
  auto report = [&](bool sweep, core::TimeNs t, const core::Vec3& q) {
    const float lo = floor.floorAt(p.x(), p.y()), hi = floor.topAt(p.x(), p.y());
    if (lo == prev_lo && hi == prev_hi) return;
    std::printf("%s t=%.2f q=(%.2f,%.2f,%.2f) span [%.3f, %.3f] (was [%.3f, %.3f]) allows=%d\n", sweep ? "sweep" : "body ",
                core::toSec(t), q.x(), q.y(), q.z(), lo, hi, prev_lo, prev_hi, floor.allows(p) ? 1 : 0);
    if (sweep && lo <= bottom && !(prev_lo <= bottom)) {
      const double d = std::hypot(p.x() - q.x(), p.y() - q.y());
      for (double h = 0.25; h <= d + 0.5; h += 0.25) {
        const double x = q.x() + (p.x() - q.x()) * h / d, y = q.y() + (p.y() - q.y()) * h / d, zr = q.z() - slope * h;
        std::printf("    h=%5.2f (%.2f,%.2f) -7deg beam %.2f truth top %.2f map cells %s\n", h, x, y, zr, truthTop(x, y, q.z()),
                    mapCells(x, y, zr - 1.0, q.z()).c_str());
      }
    }
    prev_lo = lo;
    prev_hi = hi;
  };
  // The truth voxels a body of radius clearance_m at the point overlaps (what it hit, if it
  // collided), and over the replay when the map held each (a collision the floor did not allow
  // is the map's: never held, or forgotten when the window slid away).
  const double rad = cfg.clearance_m;
  std::vector<core::Vec3> hit;
  world.grid.forEachOccupiedInSphere(p, rad, [&](const core::Vec3i& v) {
    hit.push_back(world.grid.bounds().min + (v.cast<double>() + core::Vec3::Constant(0.5)) * res);
    return true;
  });
  std::vector<int> held(hit.size(), -1);  // -1 unknown yet, 0 not held, 1 held
  auto trackHeld = [&](core::TimeNs t) {
    for (std::size_t i = 0; i < hit.size(); ++i) {
      const int now = grid.isOccupied(hit[i]) ? 1 : 0;
      if (now == held[i]) continue;
      if (held[i] >= 0 || now == 1)
        std::printf("map t=%.2f: truth voxel (%.2f, %.2f, %.2f) %s%s\n", core::toSec(t), hit[i].x(), hit[i].y(), hit[i].z(),
                    now ? "occupied" : "no longer occupied", now || grid.inWindow(hit[i]) ? "" : " (outside the window)");
      held[i] = now;
    }
  };
  core::TimeNs last_sweep = 0;
  bool swept = false;
  while (!feed.done() && feed.nextStamp() <= t_end) {
    const core::TimeNs t_fed = feed.nextStamp();
    const auto fed = feed.feedUntil(t_fed, grid, [&](const core::Odometry& o) {
      if (swept && o.stamp_ns - last_sweep < core::fromSec(0.1)) return;  // planner.seen_floor.sweep_period_s
      last_sweep = o.stamp_ns;
      swept = true;
      floor.addPose(o.stamp_ns, o.pose_w.position, &grid, [&](core::TimeNs t, const core::Vec3& q) { report(true, t, q); });
      report(false, o.stamp_ns, o.pose_w.position);
    });
    if (fed.updates > 0) trackHeld(t_fed);
  }
  if (feed.rejected() > 0) std::printf("map updates rejected: %zu (%s)\n", feed.rejected(), feed.firstError().c_str());
  std::printf("at t=%.2f, around (%.2f, %.2f): truth top under z %.2f, span, map cells in [z-2, z+1]\n", t_end_s, p.x(), p.y(), p.z());
  for (double dy = -1.0; dy <= 1.01; dy += 0.5)
    for (double dx = -1.0; dx <= 1.01; dx += 0.5)
      std::printf("  (%+.1f,%+.1f) truth %.2f span [%.3f, %.3f] map %s\n", dx, dy, truthTop(p.x() + dx, p.y() + dy, p.z()),
                  floor.floorAt(p.x() + dx, p.y() + dy), floor.topAt(p.x() + dx, p.y() + dy),
                  mapCells(p.x() + dx, p.y() + dy, p.z() - 2.0, p.z() + 1.0).c_str());
  for (const core::Vec3& c : hit)
    std::printf("  truth voxel (%.2f, %.2f, %.2f) overlaps the body: map %s\n", c.x(), c.y(), c.z(),
                grid.isOccupied(c) ? "occupied" : (grid.inWindow(c) ? "not occupied" : "outside the window"));
  std::printf("body of radius %.2f at the point: %zu truth voxels overlapped; the map %s the centre (inflated layer)\n", rad,
              hit.size(), grid.isInflated(p) ? "inflates" : "does not inflate");
  return 0;
}

}  // namespace

int main(int argc, char** argv) { return slider::core::runTool("seen_floor_probe", argc, argv, run); }
