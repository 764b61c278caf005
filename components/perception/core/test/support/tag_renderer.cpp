#include "tag_renderer.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <random>

#include "slider/perception/tag_family.h"

namespace slider::perception::testing {

cv::Mat makeBackground(int width, int height, Background kind, std::uint32_t seed) {
  cv::Mat img(height, width, CV_8UC1, cv::Scalar(128));
  if (kind == Background::kUniform) return img;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double gx = (u(rng) - 0.5) * 120.0, gy = (u(rng) - 0.5) * 120.0;
  const double base = 90.0 + 60.0 * u(rng);
  for (int r = 0; r < height; ++r) {
    auto* row = img.ptr<std::uint8_t>(r);
    for (int c = 0; c < width; ++c) {
      const double x = static_cast<double>(c) / width - 0.5, y = static_cast<double>(r) / height - 0.5;
      const double vignette = 1.0 - 0.6 * (x * x + y * y);
      const double v = (base + gx * x + gy * y) * vignette + 10.0 * std::sin(7.0 * x + 3.0 * y);
      row[c] = cv::saturate_cast<std::uint8_t>(v);
    }
  }
  if (kind == Background::kShaded) return img;
  const int n = 40 + static_cast<int>(40 * u(rng));
  for (int i = 0; i < n; ++i) {
    const cv::Point p(static_cast<int>(u(rng) * width), static_cast<int>(u(rng) * height));
    const cv::Scalar grey(20.0 + 215.0 * u(rng));
    const int sz = 5 + static_cast<int>(u(rng) * std::min(width, height) / 5.0);
    switch (i % 3) {
      case 0: {
        const cv::RotatedRect rr(cv::Point2f(p), cv::Size2f(static_cast<float>(sz), static_cast<float>(sz * (0.5 + u(rng)))),
                                 static_cast<float>(u(rng) * 180.0));
        cv::Point2f pts[4];
        rr.points(pts);
        std::vector<cv::Point> poly(pts, pts + 4);
        cv::fillConvexPoly(img, poly, grey, cv::LINE_AA);
        break;
      }
      case 1: cv::ellipse(img, p, cv::Size(sz / 2, sz / 3), u(rng) * 180.0, 0, 360, grey, -1, cv::LINE_AA); break;
      default:
        cv::line(img, p, cv::Point(p.x + sz, p.y + static_cast<int>((u(rng) - 0.5) * sz)), grey,
                 1 + static_cast<int>(u(rng) * 4), cv::LINE_AA);
    }
  }
  // Small checkerboards: strong quads with no valid code.
  for (int i = 0; i < 3; ++i) {
    const int cell = 6 + static_cast<int>(u(rng) * 14);
    const int x0 = static_cast<int>(u(rng) * std::max(1, width - 8 * cell));
    const int y0 = static_cast<int>(u(rng) * std::max(1, height - 8 * cell));
    for (int a = 0; a < 6; ++a) {
      for (int b = 0; b < 6; ++b) {
        cv::rectangle(img, cv::Rect(x0 + a * cell, y0 + b * cell, cell, cell),
                      cv::Scalar(((a + b) % 2) != 0 ? 30 : 220), -1);
      }
    }
  }
  return img;
}

void addNoise(cv::Mat& image, double sigma, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0.0, sigma);
  for (int r = 0; r < image.rows; ++r) {
    auto* row = image.ptr<std::uint8_t>(r);
    for (int c = 0; c < image.cols; ++c) row[c] = cv::saturate_cast<std::uint8_t>(row[c] + n(rng));
  }
}

namespace {
// Half the edge of the whole pattern (incl. the white border) in metres.
double patternHalfEdge(const TagFamilyInfo& info, double tag_size_m) {
  return 0.5 * tag_size_m * info.total_width / info.width_at_border;
}
}  // namespace

void renderTag(cv::Mat& image, const core::PinholeIntrinsics& k, const TagPlacement& tag, int supersample) {
  const TagFamilyInfo info = tagFamilyInfo(tag.family);
  const cv::Mat pattern = tagPattern(tag.family, tag.id);
  const double half = patternHalfEdge(info, tag.tag_size_m);
  const double cell = 2.0 * half / info.total_width;
  const Eigen::Matrix3d r_tc = tag.camera_tag.orientation.toRotationMatrix().transpose();
  const Eigen::Vector3d o_t = -(r_tc * tag.camera_tag.position);  // camera centre in tag frame
  if (std::abs(o_t.z()) < 1e-9) return;                              // seen edge-on

  // Pixel bounding box of the pattern (whole image when a corner is behind the camera).
  int c0 = 0, r0 = 0, c1 = image.cols - 1, r1 = image.rows - 1;
  {
    bool all_front = true;
    double umin = 1e18, umax = -1e18, vmin = 1e18, vmax = -1e18;
    for (int i = 0; i < 4; ++i) {
      const core::Vec3 p_t((i == 0 || i == 3) ? -half : half, (i < 2) ? -half : half, 0.0);
      const core::Vec3 p_c = tag.camera_tag.transform(p_t);
      if (p_c.z() <= 1e-6) { all_front = false; break; }
      const double uu = k.fx * p_c.x() / p_c.z() + k.cx, vv = k.fy * p_c.y() / p_c.z() + k.cy;
      umin = std::min(umin, uu); umax = std::max(umax, uu); vmin = std::min(vmin, vv); vmax = std::max(vmax, vv);
    }
    if (all_front) {
      c0 = std::max(c0, static_cast<int>(std::floor(umin)) - 1);
      c1 = std::min(c1, static_cast<int>(std::ceil(umax)) + 1);
      r0 = std::max(r0, static_cast<int>(std::floor(vmin)) - 1);
      r1 = std::min(r1, static_cast<int>(std::ceil(vmax)) + 1);
    }
  }
  const int ss = std::max(1, supersample);
  const double inv_ss = 1.0 / ss;
  for (int r = r0; r <= r1; ++r) {
    auto* row = image.ptr<std::uint8_t>(r);
    for (int c = c0; c <= c1; ++c) {
      double sum = 0.0;
      int hits = 0;
      for (int sy = 0; sy < ss; ++sy) {
        for (int sx = 0; sx < ss; ++sx) {
          const double u = c - 0.5 + (sx + 0.5) * inv_ss;
          const double v = r - 0.5 + (sy + 0.5) * inv_ss;
          const Eigen::Vector3d d_t = r_tc * Eigen::Vector3d((u - k.cx) / k.fx, (v - k.cy) / k.fy, 1.0);
          if (std::abs(d_t.z()) < 1e-12) continue;
          const double lambda = -o_t.z() / d_t.z();
          if (lambda <= 0.0) continue;
          const double x = o_t.x() + lambda * d_t.x(), y = o_t.y() + lambda * d_t.y();
          const int col = static_cast<int>(std::floor((x + half) / cell));
          const int prow = static_cast<int>(std::floor((y + half) / cell));
          if (col < 0 || prow < 0 || col >= info.total_width || prow >= info.total_width) continue;
          sum += pattern.at<std::uint8_t>(prow, col) < 128 ? tag.dark : tag.light;
          ++hits;
        }
      }
      if (hits == 0) continue;
      const double bg = row[c];
      row[c] = cv::saturate_cast<std::uint8_t>((sum + bg * (ss * ss - hits)) / (ss * ss));
    }
  }
}

core::Pose tagPoseFacing(const core::Vec3& centre_w, const core::Vec3& outward_normal_w) {
  const core::Vec3 z = -outward_normal_w.normalized();  // into the tag
  core::Vec3 down = -core::Vec3::UnitZ();
  core::Vec3 y = down - down.dot(z) * z;
  if (y.norm() < 1e-6) y = core::Vec3::UnitX() - core::Vec3::UnitX().dot(z) * z;
  y.normalize();
  const core::Vec3 x = y.cross(z);
  Eigen::Matrix3d r;
  r.col(0) = x;
  r.col(1) = y;
  r.col(2) = z;
  return core::Pose{centre_w, core::Quat(r).normalized()};
}

core::Pose tagInFrontOfCamera(double distance_m, double yaw_rad, double pitch_rad, const core::Vec3& offset_c) {
  const core::Quat q = core::Quat(Eigen::AngleAxisd(yaw_rad, core::Vec3::UnitY())) *
                       core::Quat(Eigen::AngleAxisd(pitch_rad, core::Vec3::UnitX()));
  return core::Pose{core::Vec3(0.0, 0.0, distance_m) + offset_c, q.normalized()};
}

std::vector<Eigen::Vector2d> projectTagCorners(const core::PinholeIntrinsics& k, const TagPlacement& tag) {
  // libapriltag's corner order in the tag frame (x right, y down): (-1, 1), (1, 1), (1, -1), (-1, -1).
  const double s = 0.5 * tag.tag_size_m;
  const core::Vec3 corners_t[4] = {{-s, s, 0.0}, {s, s, 0.0}, {s, -s, 0.0}, {-s, -s, 0.0}};
  std::vector<Eigen::Vector2d> out;
  for (const auto& p_t : corners_t) {
    const core::Vec3 p_c = tag.camera_tag.transform(p_t);
    out.emplace_back(k.fx * p_c.x() / p_c.z() + k.cx, k.fy * p_c.y() / p_c.z() + k.cy);
  }
  return out;
}

core::Pose forwardCameraExtrinsic(const core::Vec3& p_b) {
  Eigen::Matrix3d r;  // columns: camera axes in body coordinates
  r.col(0) = -core::Vec3::UnitY();
  r.col(1) = -core::Vec3::UnitZ();
  r.col(2) = core::Vec3::UnitX();
  return core::Pose{p_b, core::Quat(r).normalized()};
}

core::CameraImage toCameraImage(const cv::Mat& gray, const core::PinholeIntrinsics& k, core::TimeNs stamp_ns,
                                const core::Pose& extrinsic_b, const core::Pose& body_pose_w) {
  core::CameraImage img;
  img.stamp_ns = stamp_ns;
  img.width = static_cast<std::uint32_t>(gray.cols);
  img.height = static_cast<std::uint32_t>(gray.rows);
  img.encoding = "mono8";
  img.intrinsics = k;
  img.extrinsic_b = extrinsic_b;
  img.body_pose_w = body_pose_w;
  img.data.resize(static_cast<std::size_t>(gray.cols) * static_cast<std::size_t>(gray.rows));
  for (int r = 0; r < gray.rows; ++r) {
    const auto* src = gray.ptr<std::uint8_t>(r);
    std::copy(src, src + gray.cols, img.data.begin() + static_cast<std::ptrdiff_t>(r) * gray.cols);
  }
  return img;
}

}  // namespace slider::perception::testing
