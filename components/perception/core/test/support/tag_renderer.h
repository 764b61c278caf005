#pragma once
// Synthetic camera frames with AprilTags for tests and benchmarks: a tag pattern
// (apriltag_to_image via tagPattern) placed as a planar square in 3D and projected into a
// pinhole camera by inverse mapping per pixel (ray -> tag plane -> pattern cell), with
// supersampling for anti-aliased edges, over a shaded / textured background.
//
// Pixel convention: OpenCV (centre of the top-left pixel at (0, 0)), like the detector's
// output. Tag frame as in tag_detector.h: x right, y down, z into the tag.
#include <opencv2/core/mat.hpp>

#include <cstdint>
#include <string>
#include <vector>

#include "slider/core/geometry.h"
#include "slider/core/sensor.h"

namespace slider::perception::testing {

struct TagPlacement {
  std::string family = "tag36h11";
  int id = 0;
  double tag_size_m = 0.5;        // black-square edge
  core::Pose camera_tag;          // T_camera_tag
  std::uint8_t dark = 20;         // grey level of black cells
  std::uint8_t light = 235;       // grey level of white cells
};

enum class Background : std::uint8_t { kUniform, kShaded, kTextured };

// A w x h CV_8UC1 background. kShaded: smooth gradients and vignetting; kTextured: shaded
// plus random rectangles, ellipses and lines of random grey (quad-like clutter).
cv::Mat makeBackground(int width, int height, Background kind, std::uint32_t seed);

// Renders the tag into `image` (CV_8UC1) with `supersample`^2 rays per pixel.
void renderTag(cv::Mat& image, const core::PinholeIntrinsics& k, const TagPlacement& tag, int supersample = 3);

// Adds zero-mean Gaussian noise (sigma in grey levels), saturating.
void addNoise(cv::Mat& image, double sigma, std::uint32_t seed);

// T_world_tag of a tag centred at centre_w whose front faces outward_normal_w, upright:
// the tag's y (down) is world -z projected onto the tag plane (world x is used for a
// horizontal tag).
core::Pose tagPoseFacing(const core::Vec3& centre_w, const core::Vec3& outward_normal_w);

// T_camera_tag for a tag at `distance_m` on the optical axis, turned by yaw_rad about its
// own vertical (y) axis and pitch_rad about its horizontal (x) axis; (0, 0) faces the camera.
core::Pose tagInFrontOfCamera(double distance_m, double yaw_rad = 0.0, double pitch_rad = 0.0,
                              const core::Vec3& offset_c = core::Vec3::Zero());

// Projects the 4 outer corners of the black square (libapriltag corner order) into the image.
std::vector<Eigen::Vector2d> projectTagCorners(const core::PinholeIntrinsics& k, const TagPlacement& tag);

// A camera-looking-forward extrinsic T_body_camera: camera z = body x, camera x = -body y,
// camera y = -body z, at position p_b.
core::Pose forwardCameraExtrinsic(const core::Vec3& p_b = core::Vec3::Zero());

// Wraps a CV_8UC1 image as a mono8 CameraImage (copies the pixels).
core::CameraImage toCameraImage(const cv::Mat& gray, const core::PinholeIntrinsics& k, core::TimeNs stamp_ns,
                                const core::Pose& extrinsic_b, const core::Pose& body_pose_w);

}  // namespace slider::perception::testing
