#include "slider/sim/targets.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <stdexcept>
#include <string>

#include "slider/sim/rng.h"

namespace slider::sim {

Reachability::Reachability(const World& world, double robot_radius_m, double step_m) : step_(step_m) {
  const double margin = robot_radius_m + 0.05;
  if (!(step_m > 0.0 && step_m <= 2.0 * margin))
    throw std::invalid_argument("Reachability: step_m must be in (0, 2*(robot_radius+0.05)]");
  const VoxelWorld& g = world.grid;
  const Aabb b = g.bounds();
  const double zlo = std::max(b.min.z(), world.flight_z_min_m) + margin;
  const double zhi = std::min(b.max.z(), world.flight_z_max_m) - margin;
  origin_ = Vec3(b.min.x() + margin, b.min.y() + margin, zlo);
  // Put the start exactly on the lattice so the BFS seed is the start itself.
  const Vec3 s = world.start_pose_w.position;
  for (int a = 0; a < 3; ++a) origin_[a] = s[a] - std::floor((s[a] - origin_[a]) / step_) * step_;
  n_[0] = std::max(0, static_cast<int>(std::floor((b.max.x() - margin - origin_.x()) / step_)) + 1);
  n_[1] = std::max(0, static_cast<int>(std::floor((b.max.y() - margin - origin_.y()) / step_)) + 1);
  n_[2] = std::max(0, static_cast<int>(std::floor((zhi - origin_.z()) / step_)) + 1);
  flags_.assign(static_cast<std::size_t>(n_[0]) * n_[1] * n_[2], 0);
  auto id = [&](int i, int j, int k) { return (static_cast<std::size_t>(k) * n_[1] + j) * n_[0] + i; };
  const double res = g.resolution();
  const int half = static_cast<int>(std::ceil(margin / res - 1e-9));
  auto free = [&](int i, int j, int k) {
    const Vec3i c = g.index(point(i, j, k));
    return !g.anyOccupied(c - Vec3i::Constant(half), c + Vec3i::Constant(half));
  };
  const int si = static_cast<int>(std::lround((s.x() - origin_.x()) / step_));
  const int sj = static_cast<int>(std::lround((s.y() - origin_.y()) / step_));
  const int sk = static_cast<int>(std::lround((s.z() - origin_.z()) / step_));
  if (si < 0 || sj < 0 || sk < 0 || si >= n_[0] || sj >= n_[1] || sk >= n_[2]) return;
  // Lazy evaluation of freeness during the BFS: only cells touched are tested.
  // flags: 0 untested, 1 blocked, 2 reachable
  std::deque<std::size_t> queue;
  if (!free(si, sj, sk)) return;
  flags_[id(si, sj, sk)] = 2;
  queue.push_back(id(si, sj, sk));
  const std::size_t layer = static_cast<std::size_t>(n_[0]) * n_[1];
  while (!queue.empty()) {
    const std::size_t c = queue.front();
    queue.pop_front();
    ++reachable_count_;
    const int k = static_cast<int>(c / layer), j = static_cast<int>((c % layer) / n_[0]), i = static_cast<int>(c % n_[0]);
    const int nb[6][3] = {{i + 1, j, k}, {i - 1, j, k}, {i, j + 1, k}, {i, j - 1, k}, {i, j, k + 1}, {i, j, k - 1}};
    for (const auto& q : nb) {
      if (q[0] < 0 || q[1] < 0 || q[2] < 0 || q[0] >= n_[0] || q[1] >= n_[1] || q[2] >= n_[2]) continue;
      const std::size_t qi = id(q[0], q[1], q[2]);
      if (flags_[qi] != 0) continue;
      if (free(q[0], q[1], q[2])) {
        flags_[qi] = 2;
        queue.push_back(qi);
      } else {
        flags_[qi] = 1;
      }
    }
  }
}

bool Reachability::reachable(const Vec3& p_w) const {
  if (!p_w.allFinite() || flags_.empty()) return false;
  int q[3];
  for (int a = 0; a < 3; ++a) {
    q[a] = static_cast<int>(std::lround((p_w[a] - origin_[a]) / step_));
    if (q[a] < 0 || q[a] >= n_[a]) return false;
  }
  return flags_[(static_cast<std::size_t>(q[2]) * n_[1] + q[1]) * n_[0] + q[0]] == 2;
}

void TargetConfig::validate() const {
  if (count < 0 || count > 587) throw std::invalid_argument("TargetConfig.count must be in [0, 587]");
  if (first_tag_id < 0 || first_tag_id + count > 587)
    throw std::invalid_argument("TargetConfig.first_tag_id must be in [0, 587 - count]");
  if (!(min_height_m < max_height_m)) throw std::invalid_argument("TargetConfig.min_height_m must be < max_height_m");
  if (!(min_separation_m >= 0.0 && min_separation_m <= 100.0))
    throw std::invalid_argument("TargetConfig.min_separation_m must be in [0, 100]");
  if (!(max_normal_z >= 0.0 && max_normal_z <= 1.0)) throw std::invalid_argument("TargetConfig.max_normal_z must be in [0, 1]");
  if (!(surface_offset_m >= 0.0 && surface_offset_m <= 0.1))
    throw std::invalid_argument("TargetConfig.surface_offset_m must be in [0, 0.1]");
  if (!(robot_radius_m > 0.0 && robot_radius_m <= 2.0))
    throw std::invalid_argument("TargetConfig.robot_radius_m must be in (0, 2]");
}

Vec3 surfaceNormal(const VoxelWorld& g, const Vec3i& v) {
  Vec3 n = Vec3::Zero();
  for (int dz = -2; dz <= 2; ++dz)
    for (int dy = -2; dy <= 2; ++dy)
      for (int dx = -2; dx <= 2; ++dx) {
        if (dx == 0 && dy == 0 && dz == 0) continue;
        const int ix = v.x() + dx, iy = v.y() + dy, iz = v.z() + dz;
        // Outside the grid counts as free.
        if (!g.isOccupied(ix, iy, iz)) n += Vec3(dx, dy, dz).normalized();
      }
  const double len = n.norm();
  return len > 1e-6 ? Vec3(n / len) : Vec3(Vec3::Zero());
}

std::vector<Target> placeTargets(const World& world, const Reachability& reach, const TargetConfig& cfg) {
  cfg.validate();
  std::vector<Target> out;
  if (cfg.count == 0) return out;
  const VoxelWorld& g = world.grid;
  const Aabb b = g.bounds();
  const double res = g.resolution();
  const double zlo = std::max(cfg.min_height_m, world.flight_z_min_m + 0.3);
  const double zhi = std::min(cfg.max_height_m, world.flight_z_max_m - 0.3);
  if (!(zlo < zhi)) throw std::runtime_error("placeTargets: empty height band in world '" + world.name + "'");
  Rng rng(mixSeed(cfg.seed, 0x7A6));
  double sep = cfg.min_separation_m;
  const long long max_tries = 400000;
  long long tries = 0, since_last = 0;
  const Vec3 ext = b.max - b.min;
  while (static_cast<int>(out.size()) < cfg.count) {
    if (++tries > max_tries)
      throw std::runtime_error("placeTargets: placed only " + std::to_string(out.size()) + " of " +
                               std::to_string(cfg.count) + " targets in world '" + world.name + "'");
    if (++since_last > 20000) { sep *= 0.7; since_last = 0; }
    // Random ray from a random reachable free point: hits an obstacle surface.
    const Vec3 o(b.min.x() + rng.uniform() * ext.x(), b.min.y() + rng.uniform() * ext.y(), rng.uniform(zlo, zhi));
    if (!reach.reachable(o) || g.sphereCollides(o, cfg.robot_radius_m)) continue;
    const double az = rng.uniform(0.0, 2.0 * M_PI), el = rng.uniform(-0.3, 0.3);
    const Vec3 d(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
    const auto hit = g.raycast(o, d, 4.0);
    if (!hit || hit->distance_m < 0.6) continue;
    const Vec3 n = surfaceNormal(g, hit->voxel);
    if (n.isZero() || std::abs(n.z()) > cfg.max_normal_z) continue;
    const Vec3 vc = g.center(hit->voxel);
    if (g.isOccupied(vc + n * res)) continue;
    // On the entered voxel face, backed off along the ray into the free voxel before it.
    const Vec3 pos = hit->point_w - d * std::max(cfg.surface_offset_m, 1e-3);
    if (g.isOccupied(pos) || g.isOccupied(pos + n * res)) continue;
    if (pos.z() < zlo || pos.z() > zhi) continue;
    bool far = true;
    for (const Target& t : out) far = far && (t.position_w - pos).norm() >= sep;
    if (!far) continue;
    bool ok = false;  // a reachable viewing spot in front of the tag with line of sight
    for (double dist : {0.6, 1.0, 1.5, 2.0, 2.5}) {
      const Vec3 vp = pos + n * dist;
      if (!reach.reachable(vp) || g.sphereCollides(vp, cfg.robot_radius_m)) continue;
      const auto h2 = g.raycast(vp, pos - vp, (pos - vp).norm());
      if (!h2 || h2->distance_m >= (pos - vp).norm() - res) { ok = true; break; }
    }
    if (!ok) continue;
    out.push_back(Target{cfg.first_tag_id + static_cast<int>(out.size()), pos, n});
    since_last = 0;
  }
  return out;
}

}  // namespace slider::sim
