// Procedural worlds. All randomness comes from Rng(seed); layouts keep every passage the
// generator creates at least kMinGap wide so a 0.3 m drone can fly them.
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "slider/sim/rng.h"
#include "slider/sim/world.h"

namespace slider::sim {
namespace {

constexpr double kMinGap = 1.6;  // m, free gap kept between footprints of separate obstacles

struct Disc {
  double x, y, r;
};
struct Rect {
  double x0, y0, x1, y1;
  [[nodiscard]] bool overlaps(const Rect& o, double gap) const {
    return x0 - gap < o.x1 && o.x0 - gap < x1 && y0 - gap < o.y1 && o.y0 - gap < y1;
  }
  [[nodiscard]] double distTo(double x, double y) const {
    const double dx = std::max({x0 - x, 0.0, x - x1}), dy = std::max({y0 - y, 0.0, y - y1});
    return std::hypot(dx, dy);
  }
};

bool discFits(const std::vector<Disc>& discs, const Disc& d, double gap) {
  for (const Disc& o : discs)
    if (std::hypot(o.x - d.x, o.y - d.y) < o.r + d.r + gap) return false;
  return true;
}

void addGround(World& w) {
  const Aabb b = w.grid.bounds();
  w.grid.fillBox(Vec3(b.min.x(), b.min.y(), b.min.z()), Vec3(b.max.x(), b.max.y(), b.min.z() + w.grid.resolution() * 0.99));
}

// A tree trunk with a few low branches (capsules) starting at the trunk.
void addTree(VoxelWorld& g, Rng& rng, double x, double y, double trunk_r, double height, int branches,
             double branch_len_max) {
  g.fillCylinderZ(x, y, trunk_r, 0.0, height);
  for (int b = 0; b < branches; ++b) {
    const double yaw = rng.uniform(0.0, 2.0 * M_PI);
    const double z = rng.uniform(0.8, std::min(3.2, height - 0.2));
    const double len = rng.uniform(0.4, branch_len_max);
    const double rise = rng.uniform(-0.1, 0.5);
    const Vec3 a(x, y, z);
    const Vec3 e(x + std::cos(yaw) * (trunk_r + len), y + std::sin(yaw) * (trunk_r + len), z + rise);
    g.fillCapsule(a, e, rng.uniform(0.05, 0.09));
  }
}

}  // namespace

World makeForest(std::uint64_t seed, double density, double res) {
  World w;
  w.name = "forest";
  w.grid = VoxelWorld(Aabb{Vec3(0, 0, 0), Vec3(90, 70, 4)}, res);
  w.flight_z_min_m = 0.1;
  w.flight_z_max_m = 4.0;
  w.start_pose_w = core::Pose::fromYaw(Vec3(3.0, 35.0, 1.5), 0.0);
  addGround(w);
  Rng rng(mixSeed(seed, 0xF0));
  std::vector<Disc> discs;
  discs.push_back({w.start_pose_w.position.x(), w.start_pose_w.position.y(), 1.5});  // keep the start clear
  const int max_trees = static_cast<int>(380 * density);
  for (int attempt = 0, trees = 0; attempt < 20000 && trees < max_trees; ++attempt) {
    const double trunk_r = rng.uniform() < 0.7 ? rng.uniform(0.1, 0.25) : rng.uniform(0.25, 0.45);
    const int branches = rng.uniformInt(0, 3);
    const double blen = branches > 0 ? 1.1 : 0.0;
    const Disc d{rng.uniform(1.0, 89.0), rng.uniform(1.0, 69.0), trunk_r + blen};
    if (!discFits(discs, d, kMinGap)) continue;
    discs.push_back(d);
    addTree(w.grid, rng, d.x, d.y, trunk_r, 4.0, branches, blen);
    ++trees;
  }
  const int max_bushes = static_cast<int>(110 * density);
  for (int attempt = 0, bushes = 0; attempt < 20000 && bushes < max_bushes; ++attempt) {
    const Vec3 radii(rng.uniform(0.35, 0.9), rng.uniform(0.35, 0.9), rng.uniform(0.3, 0.8));
    const Disc d{rng.uniform(1.0, 89.0), rng.uniform(1.0, 69.0), std::max(radii.x(), radii.y())};
    if (!discFits(discs, d, kMinGap)) continue;
    discs.push_back(d);
    w.grid.fillEllipsoid(Vec3(d.x, d.y, rng.uniform(0.1, 0.4)), radii);
    ++bushes;
  }
  // A few fallen logs lying on the ground.
  const int max_logs = static_cast<int>(12 * density);
  for (int attempt = 0, logs = 0; attempt < 4000 && logs < max_logs; ++attempt) {
    const double len = rng.uniform(2.0, 4.0), yaw = rng.uniform(0.0, M_PI), r = rng.uniform(0.15, 0.3);
    const Disc d{rng.uniform(3.0, 87.0), rng.uniform(3.0, 67.0), len / 2 + r};
    if (!discFits(discs, d, kMinGap)) continue;
    discs.push_back(d);
    const Vec3 half(std::cos(yaw) * len / 2, std::sin(yaw) * len / 2, 0.0);
    const Vec3 c(d.x, d.y, 0.1 + r);
    w.grid.fillCapsule(c - half, c + half, r);
    ++logs;
  }
  w.grid.buildSkipDistances();
  return w;
}

World makeGarage(std::uint64_t seed, double density, double res) {
  World w;
  w.name = "garage";
  const double X = 192, Y = 156, Z = 4;
  w.grid = VoxelWorld(Aabb{Vec3(0, 0, 0), Vec3(X, Y, Z)}, res);
  w.flight_z_min_m = 0.1;
  w.flight_z_max_m = Z - 0.2;
  w.start_pose_w = core::Pose::fromYaw(Vec3(4.0, 4.0, 1.5), 0.0);
  addGround(w);
  VoxelWorld& g = w.grid;
  Rng rng(mixSeed(seed, 0x6A));
  g.fillBox(Vec3(0, 0, Z - 0.2), Vec3(X, Y, Z));            // ceiling slab
  g.fillBox(Vec3(0, 0, 0), Vec3(0.3, Y, Z));                 // outer walls
  g.fillBox(Vec3(X - 0.3, 0, 0), Vec3(X, Y, Z));
  g.fillBox(Vec3(0, 0, 0), Vec3(X, 0.3, Z));
  g.fillBox(Vec3(0, Y - 0.3, 0), Vec3(X, Y, Z));
  const double cell = 8.0;
  const int ncx = static_cast<int>(X / cell), ncy = static_cast<int>(Y / cell);  // 24 x 19 (last row 4 m)
  // Pillars on the 8 m grid lines.
  for (int i = 1; i < ncx; ++i)
    for (int j = 1; j <= ncy; ++j) {
      const double px = i * cell, py = j * cell;
      if (py > Y - 2.0) continue;
      g.fillBox(Vec3(px - 0.3, py - 0.3, 0), Vec3(px + 0.3, py + 0.3, Z));
    }
  // cell usage: 0 free, 1 car bay, 2 room, 3 ramp, 4 start
  std::vector<int> use(static_cast<std::size_t>(ncx * ncy), 0);
  auto at = [&](int i, int j) -> int& { return use[static_cast<std::size_t>(j * ncx + i)]; };
  at(0, 0) = 4;
  // Long partition walls along pillar lines with 3 m door gaps every ~16-24 m (corridors).
  const double wall_x[] = {48.0, 96.0, 144.0};
  for (double wx : wall_x) {
    double y = 0.3;
    while (y < Y - 0.3) {
      const double seg = rng.uniform(10.0, 20.0);
      const double y_end = std::min(Y - 0.3, y + seg);
      g.fillBox(Vec3(wx - 0.1, y, 0), Vec3(wx + 0.1, y_end, Z));
      y = y_end + 3.0;  // door gap
    }
  }
  const double wall_y[] = {56.0, 104.0};
  for (double wy : wall_y) {
    double x = 0.3;
    while (x < X - 0.3) {
      const double seg = rng.uniform(12.0, 24.0);
      const double x_end = std::min(X - 0.3, x + seg);
      g.fillBox(Vec3(x, wy - 0.1, 0), Vec3(x_end, wy + 0.1, Z));
      x = x_end + 3.5;
    }
  }
  // Rooms: walls just inside a cell, a 2 m door on a random side, some shelves inside.
  const int rooms = static_cast<int>(14 * density);
  for (int r = 0, tries = 0; r < rooms && tries < 500; ++tries) {
    const int i = rng.uniformInt(0, ncx - 1), j = rng.uniformInt(0, ncy - 2);
    // No room in the three cells beside the start cell either: two rooms there, their walls
    // 0.8 m inside the cell and the pillars on the lines between, leave gaps narrower than the
    // robot, and seed 5 boxed the robot into the start's 8 x 8 m (all 16 targets were placed,
    // and found in 8 s, there; test World.TheStartReachesMostOfEveryGarage). A draw there is
    // drawn again, so a world whose rooms never fell there is the same as before.
    if (at(i, j) != 0 || (i <= 1 && j <= 1)) continue;
    at(i, j) = 2;
    ++r;
    const double x0 = i * cell + 0.8, y0 = j * cell + 0.8, x1 = x0 + cell - 1.6, y1 = y0 + cell - 1.6;
    const int door = rng.uniformInt(0, 3);
    const double dm = rng.uniform(1.5, cell - 4.1);  // door start along the side
    auto wallX = [&](double y, bool has_door) {   // wall along x at y
      if (!has_door) { g.fillBox(Vec3(x0, y - 0.1, 0), Vec3(x1, y + 0.1, Z)); return; }
      g.fillBox(Vec3(x0, y - 0.1, 0), Vec3(x0 + dm, y + 0.1, Z));
      g.fillBox(Vec3(x0 + dm + 2.0, y - 0.1, 0), Vec3(x1, y + 0.1, Z));
    };
    auto wallY = [&](double x, bool has_door) {
      if (!has_door) { g.fillBox(Vec3(x - 0.1, y0, 0), Vec3(x + 0.1, y1, Z)); return; }
      g.fillBox(Vec3(x - 0.1, y0, 0), Vec3(x + 0.1, y0 + dm, Z));
      g.fillBox(Vec3(x - 0.1, y0 + dm + 2.0, 0), Vec3(x + 0.1, y1, Z));
    };
    wallX(y0, door == 0);
    wallX(y1, door == 1);
    wallY(x0, door == 2);
    wallY(x1, door == 3);
    if (rng.chance(0.7)) {  // a shelf against the wall opposite the door
      const double sh = rng.uniform(1.2, 2.2);
      if (door == 0) g.fillBox(Vec3(x0 + 1.0, y1 - 0.7, 0), Vec3(x1 - 1.0, y1 - 0.1, sh));
      else if (door == 1) g.fillBox(Vec3(x0 + 1.0, y0 + 0.1, 0), Vec3(x1 - 1.0, y0 + 0.7, sh));
      else if (door == 2) g.fillBox(Vec3(x1 - 0.7, y0 + 1.0, 0), Vec3(x1 - 0.1, y1 - 1.0, sh));
      else g.fillBox(Vec3(x0 + 0.1, y0 + 1.0, 0), Vec3(x0 + 0.7, y1 - 1.0, sh));
    }
  }
  // Ramps: a 2-cell slope along x rising to a 1.5 m deck over the third cell (hollow below).
  const int ramps = static_cast<int>(4 * density);
  for (int r = 0, tries = 0; r < ramps && tries < 500; ++tries) {
    const int i = rng.uniformInt(0, ncx - 3), j = rng.uniformInt(0, ncy - 2);
    if (at(i, j) || at(i + 1, j) || at(i + 2, j)) continue;
    at(i, j) = at(i + 1, j) = at(i + 2, j) = 3;
    ++r;
    const double x0 = i * cell + 0.6, y0 = j * cell + 1.5, y1 = y0 + 4.0;
    const double deck = 1.5;
    g.fillRamp(x0, x0 + 2 * cell - 0.6, y0, y1, 0.1, deck / (2 * cell - 0.6), 0.0, 0.2);
    g.fillBox(Vec3(x0 + 2 * cell - 0.6, y0, deck - 0.2), Vec3(x0 + 3 * cell - 1.2, y1, deck));
    g.fillBox(Vec3(x0 + 2 * cell - 0.6, y0, 0), Vec3(x0 + 2 * cell - 0.3, y0 + 0.3, deck));  // deck posts
    g.fillBox(Vec3(x0 + 3 * cell - 1.5, y1 - 0.3, 0), Vec3(x0 + 3 * cell - 1.2, y1, deck));
  }
  // Parked cars (body + cabin), one or two per free cell, nose along y.
  for (int j = 0; j < ncy - 1; ++j)
    for (int i = 0; i < ncx; ++i) {
      if (at(i, j) != 0) continue;
      if (!rng.chance(std::min(0.95, 0.7 * density))) continue;
      at(i, j) = 1;
      const int cars = rng.chance(0.45) ? 2 : 1;
      for (int c = 0; c < cars; ++c) {
        const double cw = rng.uniform(1.7, 1.95), cl = rng.uniform(4.0, 4.8), ch = rng.uniform(1.3, 1.7);
        const double x0 = i * cell + (c == 0 ? 1.2 : 4.7);
        const double y0 = j * cell + rng.uniform(0.9, cell - cl - 0.9);
        g.fillBox(Vec3(x0, y0, 0), Vec3(x0 + cw, y0 + cl, ch * 0.55));
        g.fillBox(Vec3(x0 + 0.1, y0 + cl * 0.25, ch * 0.55), Vec3(x0 + cw - 0.1, y0 + cl * 0.8, ch));
      }
    }
  w.grid.buildSkipDistances();
  return w;
}

World makeCampus(std::uint64_t seed, double density, double res) {
  World w;
  w.name = "campus";
  const double X = 140, Y = 120, Z = 27;
  w.grid = VoxelWorld(Aabb{Vec3(0, 0, 0), Vec3(X, Y, Z)}, res);
  w.flight_z_min_m = 0.1;
  w.flight_z_max_m = Z;
  w.start_pose_w = core::Pose::fromYaw(Vec3(4.0, 60.0, 1.5), 0.0);
  addGround(w);
  VoxelWorld& g = w.grid;
  Rng rng(mixSeed(seed, 0xCA));
  // Open areas (plazas) that stay free of buildings.
  std::vector<Disc> plazas;
  for (int p = 0; p < 2; ++p) plazas.push_back({rng.uniform(30.0, 110.0), rng.uniform(25.0, 95.0), rng.uniform(9.0, 14.0)});
  std::vector<Rect> buildings;
  const double heights[] = {6, 9, 12, 15, 18, 22, 25};
  const int max_buildings = static_cast<int>(26 * density);
  for (int attempt = 0; attempt < 6000 && static_cast<int>(buildings.size()) < max_buildings; ++attempt) {
    const double bw = rng.uniform(8.0, 28.0), bd = rng.uniform(8.0, 24.0);
    const double x0 = rng.uniform(2.0, X - 2.0 - bw), y0 = rng.uniform(2.0, Y - 2.0 - bd);
    const Rect r{x0, y0, x0 + bw, y0 + bd};
    bool ok = r.distTo(w.start_pose_w.position.x(), w.start_pose_w.position.y()) > 6.0;
    for (const Disc& p : plazas) ok = ok && r.distTo(p.x, p.y) > p.r;
    for (const Rect& o : buildings) ok = ok && !r.overlaps(o, 4.0);
    if (!ok) continue;
    buildings.push_back(r);
    const double h = heights[rng.uniformInt(0, 6)];
    g.fillBox(Vec3(r.x0, r.y0, 0), Vec3(r.x1, r.y1, h));
    if (rng.chance(0.4)) {  // a wing of another height (L shapes, terraces)
      const double ww = bw * rng.uniform(0.3, 0.6), wd = bd * rng.uniform(0.3, 0.6);
      const double wh = std::min(Z - 1.0, heights[rng.uniformInt(0, 6)]);
      const double wx = rng.chance(0.5) ? r.x0 : r.x1 - ww, wy = rng.chance(0.5) ? r.y0 : r.y1 - wd;
      g.fillBox(Vec3(wx, wy, 0), Vec3(wx + ww, wy + wd, wh));
    }
    if (rng.chance(0.35)) {  // roof structure
      const double cx = rng.uniform(r.x0 + 2, r.x1 - 2), cy = rng.uniform(r.y0 + 2, r.y1 - 2);
      g.fillBox(Vec3(cx - 1.5, cy - 1.5, h), Vec3(cx + 1.5, cy + 1.5, std::min(Z - 1.0, h + 2.5)));
    }
    if (rng.chance(0.4)) {  // a passage through the building (4 m wide, 4.5 m tall)
      if (bw >= bd) {
        const double px = rng.uniform(r.x0 + 2.0, r.x1 - 6.0);
        g.fillBox(Vec3(px, r.y0 - 0.5, 0.1), Vec3(px + 4.0, r.y1 + 0.5, 4.5), false);
      } else {
        const double py = rng.uniform(r.y0 + 2.0, r.y1 - 6.0);
        g.fillBox(Vec3(r.x0 - 0.5, py, 0.1), Vec3(r.x1 + 0.5, py + 4.0, 4.5), false);
      }
    }
  }
  // Trees (trunk + canopy) and lamp posts in the open space, clear of buildings.
  std::vector<Disc> discs;
  discs.push_back({w.start_pose_w.position.x(), w.start_pose_w.position.y(), 2.0});
  auto clearOfBuildings = [&](const Disc& d) {
    for (const Rect& o : buildings)
      if (o.distTo(d.x, d.y) < d.r + kMinGap + 0.5) return false;
    return true;
  };
  const int max_trees = static_cast<int>(160 * density);
  for (int attempt = 0, trees = 0; attempt < 20000 && trees < max_trees; ++attempt) {
    const double trunk_r = rng.uniform(0.15, 0.4), hgt = rng.uniform(4.0, 10.0), crown = rng.uniform(1.2, 2.8);
    const Disc d{rng.uniform(1.5, X - 1.5), rng.uniform(1.5, Y - 1.5), crown};
    if (!discFits(discs, d, kMinGap) || !clearOfBuildings(d)) continue;
    discs.push_back(d);
    g.fillCylinderZ(d.x, d.y, trunk_r, 0.0, hgt);
    g.fillEllipsoid(Vec3(d.x, d.y, hgt), Vec3(crown, crown, crown * rng.uniform(0.6, 1.0)));
    ++trees;
  }
  const int max_posts = static_cast<int>(60 * density);
  for (int attempt = 0, posts = 0; attempt < 8000 && posts < max_posts; ++attempt) {
    const Disc d{rng.uniform(1.5, X - 1.5), rng.uniform(1.5, Y - 1.5), 0.6};
    if (!discFits(discs, d, kMinGap) || !clearOfBuildings(d)) continue;
    discs.push_back(d);
    if (rng.chance(0.5)) {
      g.fillCylinderZ(d.x, d.y, 0.1, 0.0, rng.uniform(3.5, 6.0));  // lamp post
    } else {
      const double yaw = rng.chance(0.5) ? 0.0 : M_PI / 2;      // bench / low wall
      const Vec3 half(std::cos(yaw) * 0.6, std::sin(yaw) * 0.6, 0.0);
      g.fillBox(Vec3(d.x, d.y, 0) - half.cwiseAbs() - Vec3(0.25, 0.25, 0), Vec3(d.x, d.y, 0.6) + half.cwiseAbs() + Vec3(0.25, 0.25, 0));
    }
    ++posts;
  }
  w.grid.buildSkipDistances();
  return w;
}

bool isFreeForRobot(const World& w, const core::Vec3& p, double radius_m) {
  if (!p.allFinite()) return false;
  const Aabb b = w.grid.bounds();
  if (!b.contains(p)) return false;
  if (p.z() < w.flight_z_min_m || p.z() > w.flight_z_max_m) return false;
  return !w.grid.sphereCollides(p, radius_m);
}

void WorldConfig::validate() const {
  if (kind != "forest" && kind != "garage" && kind != "campus" && kind != "file")
    throw std::invalid_argument("WorldConfig.kind must be forest, garage, campus or file, got '" + kind + "'");
  if (!(resolution_m > 0.0 && resolution_m <= 1.0))
    throw std::invalid_argument("WorldConfig.resolution_m must be in (0, 1]");
  if (!(density >= 0.1 && density <= 3.0)) throw std::invalid_argument("WorldConfig.density must be in [0.1, 3]");
  if (kind == "file" && map_path.empty()) throw std::invalid_argument("WorldConfig.map_path is required for kind 'file'");
  if (!(map_padding_m >= 0.0 && map_padding_m <= 50.0))
    throw std::invalid_argument("WorldConfig.map_padding_m must be in [0, 50]");
  if (map_bounds && (map_bounds->empty() || !map_bounds->min.allFinite() || !map_bounds->max.allFinite()))
    throw std::invalid_argument("WorldConfig.map_bounds must be a finite non-empty box");
  if (start_pose_w && (!start_pose_w->position.allFinite() || !start_pose_w->orientation.coeffs().allFinite()))
    throw std::invalid_argument("WorldConfig.start_pose_w must be finite");
}

World makeWorld(const WorldConfig& cfg) {
  cfg.validate();
  World w;
  if (cfg.kind == "forest") w = makeForest(cfg.seed, cfg.density, cfg.resolution_m);
  else if (cfg.kind == "garage") w = makeGarage(cfg.seed, cfg.density, cfg.resolution_m);
  else if (cfg.kind == "campus") w = makeCampus(cfg.seed, cfg.density, cfg.resolution_m);
  else {
    const PointCloud pc = loadPointCloud(cfg.map_path);
    w = worldFromPointCloud(pc, cfg.map_path, cfg.map_bounds, cfg.map_padding_m, cfg.resolution_m, cfg.map_add_ground);
    w.load_stats.points_non_finite += pc.non_finite;
  }
  if (cfg.start_pose_w) w.start_pose_w = *cfg.start_pose_w;
  if (!isFreeForRobot(w, w.start_pose_w.position, 0.3))
    throw std::invalid_argument("WorldConfig.start_pose_w: start position is not free in world '" + w.name + "'");
  return w;
}

}  // namespace slider::sim
