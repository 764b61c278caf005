#include "slider/sim/camera.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "slider/core/parallel.h"

extern "C" {
#include <apriltag/apriltag.h>
#include <apriltag/common/image_u8.h>
#include <apriltag/tag36h11.h>
}

namespace slider::sim {

void CameraConfig::validate() const {
  if (faces < 1 || faces > 8) throw std::invalid_argument("CameraConfig.faces must be in [1, 8]");
  if (width < 16 || width > 4096) throw std::invalid_argument("CameraConfig.width must be in [16, 4096]");
  if (height < 16 || height > 4096) throw std::invalid_argument("CameraConfig.height must be in [16, 4096]");
  if (!(rate_hz > 0.0 && rate_hz <= 60.0)) throw std::invalid_argument("CameraConfig.rate_hz must be in (0, 60]");
  if (!(tag_edge_m > 0.0 && tag_edge_m <= 5.0)) throw std::invalid_argument("CameraConfig.tag_edge_m must be in (0, 5]");
  if (!(max_render_range_m > 0.0 && max_render_range_m <= 500.0))
    throw std::invalid_argument("CameraConfig.max_render_range_m must be in (0, 500]");
  if (threads < 1 || threads > 16) throw std::invalid_argument("CameraConfig.threads must be in [1, 16]");
  if (shading_step < 1 || shading_step > 8) throw std::invalid_argument("CameraConfig.shading_step must be in [1, 8]");
  if (!offset_b.allFinite()) throw std::invalid_argument("CameraConfig.offset_b must be finite");
  if (!(vfov_min_deg >= -90.0 && vfov_min_deg < vfov_max_deg && vfov_max_deg <= 90.0))
    throw std::invalid_argument("CameraConfig.vfov_min_deg/vfov_max_deg must satisfy -90 <= min < max <= 90");
}

CameraRig::CameraRig(const CameraConfig& cfg) : cfg_(cfg) {
  cfg_.validate();
  const double half_h = M_PI / cfg_.faces;
  K_.fx = K_.fy = 0.5 * cfg_.width / std::tan(std::min(half_h, 1.5));
  K_.cx = 0.5 * cfg_.width;
  K_.cy = 0.5 * cfg_.height;
  apriltag_family_t* tf = tag36h11_create();
  patterns_.resize(tf->ncodes);
  for (std::uint32_t id = 0; id < tf->ncodes; ++id) {
    image_u8_t* im = apriltag_to_image(tf, id);
    auto& p = patterns_[id];
    p.assign(static_cast<std::size_t>(kTagCells * kTagCells), 255);
    const int w = std::min(im->width, kTagCells), h = std::min(im->height, kTagCells);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) p[static_cast<std::size_t>(y * kTagCells + x)] = im->buf[y * im->stride + x];
    image_u8_destroy(im);
  }
  tag36h11_destroy(tf);
}

const std::vector<std::uint8_t>& CameraRig::tagPattern(int id) const {
  if (id < 0 || static_cast<std::size_t>(id) >= patterns_.size())
    throw std::out_of_range("CameraRig::tagPattern: tag id " + std::to_string(id) + " not in tag36h11");
  return patterns_[static_cast<std::size_t>(id)];
}

core::Pose CameraRig::extrinsic(int face) const {
  const double psi = 2.0 * M_PI * face / cfg_.faces;
  Eigen::Matrix3d R;
  R.col(0) = Vec3(std::sin(psi), -std::cos(psi), 0.0);  // x right
  R.col(1) = Vec3(0.0, 0.0, -1.0);                      // y down
  R.col(2) = Vec3(std::cos(psi), std::sin(psi), 0.0);   // z forward
  return core::Pose{cfg_.offset_b, core::Quat(R).normalized()};
}

namespace {

struct TagQuad {
  Vec3 c, n, right, up;
  double half;
  const std::vector<std::uint8_t>* pattern;
};

std::uint32_t hash3(int x, int y, int z) {
  std::uint32_t h = static_cast<std::uint32_t>(x) * 73856093u ^ static_cast<std::uint32_t>(y) * 19349663u ^
                    static_cast<std::uint32_t>(z) * 83492791u;
  h ^= h >> 13;
  h *= 0x5bd1e995u;
  return h ^ (h >> 15);
}

}  // namespace

core::CameraImage CameraRig::renderFace(const VoxelWorld& world, const std::vector<Target>& targets,
                                        const core::Pose& body_pose_w, int face, core::TimeNs stamp_ns,
                                        std::uint32_t seq) const {
  if (face < 0 || face >= cfg_.faces) throw std::out_of_range("CameraRig::renderFace: face " + std::to_string(face));
  core::CameraImage img;
  img.stamp_ns = stamp_ns;
  img.seq = seq;
  img.camera_id = static_cast<std::uint8_t>(face);
  img.width = static_cast<std::uint32_t>(cfg_.width);
  img.height = static_cast<std::uint32_t>(cfg_.height);
  img.intrinsics = K_;
  img.extrinsic_b = extrinsic(face);
  img.body_pose_w = body_pose_w;
  img.data.assign(static_cast<std::size_t>(cfg_.width) * static_cast<std::size_t>(cfg_.height), 0);
  const core::Pose cam_w = body_pose_w * img.extrinsic_b;
  const Eigen::Matrix3d R = cam_w.orientation.toRotationMatrix();
  const Vec3 o = cam_w.position;
  const double range = cfg_.max_render_range_m;
  // Tags that can appear: in range and facing the camera.
  std::vector<TagQuad> quads;
  const double half = 0.5 * cfg_.tag_edge_m * kTagCells / 8.0;
  for (const Target& t : targets) {
    const Vec3 to_cam = o - t.position_w;
    if (to_cam.norm() > range || to_cam.dot(t.normal_w) <= 0.0) continue;
    if (t.tag_id < 0 || static_cast<std::size_t>(t.tag_id) >= patterns_.size()) continue;
    const Vec3 n = t.normal_w.normalized();
    Vec3 up = Vec3::UnitZ() - n * n.z();
    if (up.norm() < 0.2) up = Vec3::UnitX() - n * n.x();
    up.normalize();
    quads.push_back({t.position_w, n, up.cross(n), up, half, &patterns_[static_cast<std::size_t>(t.tag_id)]});
  }
  const Vec3 sun = Vec3(0.45, 0.3, 0.84).normalized();
  const double res = world.resolution();
  const int W = cfg_.width, H = cfg_.height, S = cfg_.shading_step;
  auto rayDir = [&](double u, double v) { return (R * Vec3((u - K_.cx) / K_.fx, (v - K_.cy) / K_.fy, 1.0)).normalized(); };
  // Surface shade along one ray: returns the grey value and the hit distance (inf = sky).
  auto shadeSurface = [&](const Vec3& d, double& t_surf) {
    const auto hit = world.raycast(o, d, range);
    if (!hit) {
      t_surf = std::numeric_limits<double>::infinity();
      return 170.0 + 60.0 * std::max(0.0, d.z());  // sky
    }
    t_surf = hit->distance_m;
    const Vec3i vx = hit->voxel;
    double albedo;
    if (hit->normal_w.z() > 0.5 && hit->point_w.z() < world.bounds().min.z() + 1.5 * res) {
      const int cx = static_cast<int>(std::floor(hit->point_w.x())), cy = static_cast<int>(std::floor(hit->point_w.y()));
      albedo = ((cx + cy) & 1) ? 0.50 : 0.58;  // ground: 1 m checker
    } else {
      albedo = 0.55 + 0.3 * static_cast<double>(hash3(vx.x() / 5, vx.y() / 5, vx.z() / 5) & 255u) / 255.0;
    }
    const double lambert = 0.45 + 0.55 * std::max(0.0, hit->normal_w.dot(sun));
    const double fog = std::exp(-hit->distance_m / 60.0);
    return 255.0 * (albedo * lambert * fog + 0.8 * (1.0 - fog));
  };
  // Tag value along a pixel ray, or -1 when no tag is in front of t_surf (+15 cm: a tag
  // just behind a voxel face of its own curved surface still shows).
  auto shadeTag = [&](const Vec3& d, double t_surf) {
    double value = -1.0, t_best = t_surf + 0.15;
    for (const TagQuad& q : quads) {
      const double dn = d.dot(q.n);
      if (dn >= -1e-6) continue;
      const double t = (q.c - o).dot(q.n) / dn;
      if (t <= 0.0 || t >= t_best) continue;
      const Vec3 rel = o + d * t - q.c;
      const double x = rel.dot(q.right), y = rel.dot(q.up);
      if (std::abs(x) > q.half || std::abs(y) > q.half) continue;
      const int cx = std::clamp(static_cast<int>((x + q.half) / (2 * q.half) * kTagCells), 0, kTagCells - 1);
      const int cy = std::clamp(static_cast<int>((q.half - y) / (2 * q.half) * kTagCells), 0, kTagCells - 1);
      value = (*q.pattern)[static_cast<std::size_t>(cy * kTagCells + cx)] > 127 ? 235.0 : 20.0;
      t_best = t;
    }
    return value;
  };
  // Surfaces are ray cast once per S x S pixel block (at its centre); tags are evaluated
  // per pixel (an analytic plane test), so tag edges stay sharp at full resolution.
  auto shadeBlockRow = [&](int bv) {
    const int v0 = bv * S, v1 = std::min(H, v0 + S);
    for (int u0 = 0; u0 < W; u0 += S) {
      const int u1 = std::min(W, u0 + S);
      double t_surf;
      const double surf = shadeSurface(rayDir(0.5 * (u0 + u1), 0.5 * (v0 + v1)), t_surf);
      for (int v = v0; v < v1; ++v) {
        std::uint8_t* row = img.data.data() + static_cast<std::size_t>(v) * static_cast<std::size_t>(W);
        for (int u = u0; u < u1; ++u) {
          double value = quads.empty() ? -1.0 : shadeTag(rayDir(u + 0.5, v + 0.5), t_surf);
          if (value < 0.0) value = surf;
          row[u] = static_cast<std::uint8_t>(std::clamp(value, 0.0, 255.0));
        }
      }
    }
  };
  const int block_rows = (H + S - 1) / S;
  const int threads = std::max(1, std::min(cfg_.threads, block_rows));
  core::runOnThreads(threads, [&](int t) {
    for (int bv = t; bv < block_rows; bv += threads) shadeBlockRow(bv);
  });
  return img;
}

std::vector<core::CameraImage> CameraRig::renderAll(const VoxelWorld& world, const std::vector<Target>& targets,
                                                    const core::Pose& body_pose_w, core::TimeNs stamp_ns,
                                                    std::uint32_t seq) const {
  std::vector<core::CameraImage> out;
  out.reserve(static_cast<std::size_t>(cfg_.faces));
  for (int f = 0; f < cfg_.faces; ++f) out.push_back(renderFace(world, targets, body_pose_w, f, stamp_ns, seq));
  return out;
}

}  // namespace slider::sim
