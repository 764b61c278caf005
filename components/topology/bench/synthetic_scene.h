#pragma once
// Synthetic growing scenes for the viewpoint / topology benchmarks: a world of trees
// (vertical cylinders) and walls / pillars (boxes), a robot flying a lawnmower path, a sliding
// 30 x 30 m window rasterised around it, and frontier clusters made from patches of obstacle
// surface: a patch becomes an FC when the LiDAR first sees it (within r_lidar, line of sight),
// is removed when the camera has seen it well (within 3 m, facing, line of sight), and FCs near
// the robot are sometimes re-clustered (changed: part of their voxels observed).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "dense_test_grid.h"
#include "slider/core/frontier.h"
#include "slider/viewpoint/delta_recording.h"

namespace slider::bench {

struct SceneSpec {
  std::string name;
  double size_x = 40, size_y = 30, size_z = 4;  // m
  double tree_density = 1.0 / 40.0;             // trees per m^2
  double wall_density = 1.0 / 250.0;            // walls / pillars per m^2
  double lane_spacing = 10.0;                   // lawnmower lane spacing, m
  double step_m = 1.5;                          // robot travel per update, m
  std::uint32_t seed = 1;
};

struct Patch {
  core::FrontierCluster fc;  // id assigned on discovery
  bool discovered = false, removed = false;
};

class SyntheticScene {
 public:
  static constexpr double kWindowXY = 30.0, kRes = 0.1, kInflation = 0.3, kLidarRange = 12.0, kCameraSeen = 3.0;

  explicit SyntheticScene(const SceneSpec& spec) : spec_(spec), rng_(spec.seed), grid_(core::Vec3::Zero(), core::Vec3::Ones(), kRes, kInflation) {
    buildPath();
    placeObstacles();
    buildPatches();
  }
  // From a recording: obstacles and steps come from the file.
  explicit SyntheticScene(const viewpoint::DeltaRecording& rec)
      : rng_(1), grid_(core::Vec3::Zero(), core::Vec3::Ones(), kRes, kInflation) {
    spec_.name = rec.scene;
    if (!rec.world_w.empty()) spec_.size_z = rec.world_w.max.z();
    boxes_ = rec.boxes;
    cylinders_ = rec.cylinders;
  }

  [[nodiscard]] const std::vector<core::Vec3>& path() const { return path_; }
  [[nodiscard]] const testing::DenseTestGrid& grid() const { return grid_; }
  [[nodiscard]] const SceneSpec& spec() const { return spec_; }
  [[nodiscard]] std::size_t obstacleCount() const { return boxes_.size() + cylinders_.size(); }
  [[nodiscard]] std::size_t patchCount() const { return patches_.size(); }

  // Slides the window to the robot; returns the box of obstacles that newly entered it.
  core::Aabb moveWindow(const core::Vec3& robot) {
    const core::Vec3 half(kWindowXY / 2, kWindowXY / 2, 0);
    core::Vec3 lo = robot - half, hi = robot + half;
    lo.z() = -0.5;
    hi.z() = spec_.size_z + 0.5;
    grid_.reset(lo, hi);
    core::Aabb win;
    win.extend(lo);
    win.extend(hi);
    core::Aabb changed;
    for (std::size_t i = 0; i < boxes_.size(); ++i) {
      core::Aabb b;
      b.extend(boxes_[i].min_w);
      b.extend(boxes_[i].max_w);
      if (!b.intersects(win)) continue;
      grid_.addBox(boxes_[i].min_w, boxes_[i].max_w);
      if (!b.intersects(prev_win_)) changed.extend(b);
    }
    for (const auto& c : cylinders_) {
      core::Aabb b;
      b.extend(core::Vec3(c.cx - c.radius, c.cy - c.radius, c.z0));
      b.extend(core::Vec3(c.cx + c.radius, c.cy + c.radius, c.z1));
      if (!b.intersects(win)) continue;
      grid_.addCylinder(c.cx, c.cy, c.radius, c.z0, c.z1);
      if (!b.intersects(prev_win_)) changed.extend(b);
    }
    prev_win_ = win;
    if (!changed.empty()) {
      changed.min -= core::Vec3::Constant(kInflation);
      changed.max += core::Vec3::Constant(kInflation);
    }
    return changed;
  }

  // Frontier delta for the robot at `robot` (call after moveWindow).
  core::FrontierClusterDelta frontierDelta(const core::Vec3& robot, std::uint64_t step) {
    core::FrontierClusterDelta d;
    d.seq = static_cast<std::uint32_t>(step);
    d.stamp_ns = static_cast<core::TimeNs>(step) * 200'000'000;
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (Patch& p : patches_) {
      if (p.removed) continue;
      const core::Vec3 c = p.fc.centroid_w;
      const double dist = (c - robot).norm();
      if (dist > kLidarRange) continue;
      if (!grid_.inWindow(c)) continue;
      if (p.fc.normal_w.dot(robot - c) <= 0.0) continue;  // back side of the surface
      if (!grid_.lineFree(robot, c + 0.15 * p.fc.normal_w, false)) continue;
      if (!p.discovered) {
        p.discovered = true;
        p.fc.id = next_id_++;
        d.changed.push_back(p.fc);
        ++live_;
      } else if (dist <= kCameraSeen) {
        p.removed = true;
        d.removed.push_back(p.fc.id);
        --live_;
      } else if (dist < 8.0 && p.fc.size() > 8 && u(rng_) < 0.05) {
        // Part of it observed: drop every 4th voxel (re-clustered by the frontier module).
        core::FrontierCluster& fc = p.fc;
        std::vector<float> v, n;
        for (std::size_t i = 0; i < fc.size(); ++i) {
          if (i % 4 == 3) continue;
          v.insert(v.end(), fc.voxels_w.begin() + 3 * i, fc.voxels_w.begin() + 3 * i + 3);
          n.insert(n.end(), fc.normals_w.begin() + 3 * i, fc.normals_w.begin() + 3 * i + 3);
        }
        fc.voxels_w = v;
        fc.normals_w = n;
        recomputeStats(fc);
        d.changed.push_back(fc);
      }
    }
    d.version = step;
    d.total_clusters = live_;
    return d;
  }

  void fillRecordingHeader(viewpoint::DeltaRecording& rec) const {
    rec.scene = spec_.name;
    rec.world_w = core::Aabb{};
    rec.world_w.extend(core::Vec3(0, 0, 0));
    rec.world_w.extend(core::Vec3(spec_.size_x, spec_.size_y, spec_.size_z));
    rec.boxes = boxes_;
    rec.cylinders = cylinders_;
  }

 private:
  void buildPath() {
    const double x0 = 3.0, x1 = spec_.size_x - 3.0;
    bool forward = true;
    for (double y = spec_.lane_spacing / 2; y < spec_.size_y; y += spec_.lane_spacing) {
      lanes_.push_back(y);
      const double a = forward ? x0 : x1, b = forward ? x1 : x0;
      const int n = static_cast<int>(std::ceil(std::abs(b - a) / spec_.step_m));
      for (int i = 0; i <= n; ++i) path_.emplace_back(a + (b - a) * i / n, y, 1.5);
      const double ny = y + spec_.lane_spacing;
      if (ny < spec_.size_y) {
        const int m = static_cast<int>(std::ceil(spec_.lane_spacing / spec_.step_m));
        for (int i = 1; i < m; ++i) path_.emplace_back(b, y + spec_.lane_spacing * i / m, 1.5);
      }
      forward = !forward;
    }
  }
  bool nearPath(double x, double y, double r) const {
    for (double ly : lanes_)
      if (std::abs(y - ly) < r) return true;
    if (std::abs(x - 3.0) < r || std::abs(x - (spec_.size_x - 3.0)) < r) return true;
    return false;
  }
  void placeObstacles() {
    const double area = spec_.size_x * spec_.size_y;
    std::uniform_real_distribution<double> ux(0.0, spec_.size_x), uy(0.0, spec_.size_y), ur(0.2, 0.5), u01(0.0, 1.0);
    const auto trees = static_cast<std::size_t>(area * spec_.tree_density);
    for (std::size_t i = 0; i < trees; ++i) {
      const double x = ux(rng_), y = uy(rng_), r = ur(rng_);
      if (nearPath(x, y, r + 1.2)) continue;
      cylinders_.push_back({x, y, r, 0.0, spec_.size_z});
    }
    const auto walls = static_cast<std::size_t>(area * spec_.wall_density);
    for (std::size_t i = 0; i < walls; ++i) {
      const double x = ux(rng_), y = uy(rng_);
      const bool pillar = u01(rng_) < 0.4;
      const bool along_x = u01(rng_) < 0.5;
      const double lx = pillar ? 0.8 : (along_x ? 5.0 : 0.3), ly = pillar ? 0.8 : (along_x ? 0.3 : 4.0);
      const core::Vec3 lo(x, y, 0.0), hi(x + lx, y + ly, spec_.size_z);
      bool blocked = false;
      for (double t = 0; t <= 1.0; t += 0.1) blocked = blocked || nearPath(x + t * lx, y + t * ly, 1.5);
      if (blocked) continue;
      boxes_.push_back({lo, hi});
    }
  }
  static void recomputeStats(core::FrontierCluster& fc) {
    core::Vec3 c = core::Vec3::Zero(), n = core::Vec3::Zero();
    fc.box_w = core::Aabb{};
    for (std::size_t i = 0; i < fc.size(); ++i) {
      const core::Vec3 p(fc.voxels_w[3 * i], fc.voxels_w[3 * i + 1], fc.voxels_w[3 * i + 2]);
      c += p;
      n += core::Vec3(fc.normals_w[3 * i], fc.normals_w[3 * i + 1], fc.normals_w[3 * i + 2]);
      fc.box_w.extend(p);
    }
    fc.centroid_w = c / static_cast<double>(fc.size());
    fc.normal_w = n.normalized();
  }
  void addPatch(std::vector<core::Vec3> pts, std::vector<core::Vec3> nrm) {
    if (pts.size() < 4) return;
    Patch p;
    p.fc.type = core::FrontierType::kCamera;
    for (std::size_t i = 0; i < pts.size(); ++i)
      for (int k = 0; k < 3; ++k) {
        p.fc.voxels_w.push_back(static_cast<float>(pts[i][k]));
        p.fc.normals_w.push_back(static_cast<float>(nrm[i][k]));
      }
    recomputeStats(p.fc);
    patches_.push_back(std::move(p));
  }
  void buildPatches() {
    const double s = 0.2, z_lo = 0.6, z_hi = std::min(spec_.size_z - 0.4, 3.6);
    const double band = 1.5;
    for (const auto& c : cylinders_) {
      constexpr int kSectors = 6;
      for (int sct = 0; sct < kSectors; ++sct)
        for (double zb = z_lo; zb < z_hi; zb += band) {
          std::vector<core::Vec3> pts, nrm;
          const double a0 = 2 * M_PI * sct / kSectors, a1 = 2 * M_PI * (sct + 1) / kSectors;
          const double da = s / c.radius;
          for (double a = a0; a < a1; a += da)
            for (double z = zb; z < std::min(zb + band, z_hi); z += s) {
              const core::Vec3 n(std::cos(a), std::sin(a), 0);
              pts.push_back(core::Vec3(c.cx, c.cy, z) + (c.radius - 0.05) * n);
              nrm.push_back(n);
            }
          addPatch(pts, nrm);
        }
    }
    for (const auto& b : boxes_) {
      // four side faces, split into 2 m x 1.5 m patches
      for (int face = 0; face < 4; ++face) {
        const int axis = face / 2;  // 0: faces normal to x, 1: normal to y
        const double sign = (face % 2 == 0) ? -1.0 : 1.0;
        const double plane = sign < 0 ? b.min_w[axis] + 0.05 : b.max_w[axis] - 0.05;
        const int other = 1 - axis;
        for (double u0 = b.min_w[other]; u0 < b.max_w[other] - 1e-6; u0 += 2.0)
          for (double zb = z_lo; zb < z_hi; zb += band) {
            std::vector<core::Vec3> pts, nrm;
            core::Vec3 n = core::Vec3::Zero();
            n[axis] = sign;
            for (double u = u0 + s / 2; u < std::min(u0 + 2.0, b.max_w[other]); u += s)
              for (double z = zb; z < std::min(zb + band, z_hi); z += s) {
                core::Vec3 p;
                p[axis] = plane;
                p[other] = u;
                p.z() = z;
                pts.push_back(p);
                nrm.push_back(n);
              }
            addPatch(pts, nrm);
          }
      }
    }
  }

  SceneSpec spec_;
  std::mt19937 rng_;
  testing::DenseTestGrid grid_;
  std::vector<viewpoint::RecordedBox> boxes_;
  std::vector<viewpoint::RecordedCylinder> cylinders_;
  std::vector<Patch> patches_;
  std::vector<core::Vec3> path_;
  std::vector<double> lanes_;
  core::Aabb prev_win_;
  std::uint32_t next_id_ = 1;
  std::uint32_t live_ = 0;
};

}  // namespace slider::bench
