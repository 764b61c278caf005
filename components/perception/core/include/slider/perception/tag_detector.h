#pragma once
// AprilTag detection on camera images (libapriltag 3.3 + OpenCV 4).
//
// Frames (see slider/core/sensor.h): the camera frame is x right, y down, z forward (optical
// axis). The tag frame is the one libapriltag's estimate_tag_pose uses: origin at the tag
// centre, x to the tag's right, y down the tag, z INTO the tag (away from a viewer in front
// of it). The tag's outward normal (towards the viewer) is therefore -z of the tag frame.
//
// Pixel convention: corners and centre are in OpenCV pixel coordinates (the centre of the
// top-left pixel is (0, 0)); libapriltag's own convention (centre of the top-left pixel at
// (0.5, 0.5)) is converted on output.
//
// The tag size is the edge of the black square (the "width at border" of the family, e.g. 8
// of the 10 cells of a tag36h11 image), in metres.
#include <opencv2/core/mat.hpp>

#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "slider/core/geometry.h"
#include "slider/core/sensor.h"

// Opaque libapriltag types (kept out of this header so users need no apriltag includes).
struct apriltag_detector;
struct apriltag_family;

namespace slider::perception {

// Detector parameters. Defaults are the values the tests and benchmarks were run with.
struct TagDetectorConfig {
  // Tag family: tag36h11, tag36h10, tag25h9, tag16h5, tagStandard41h12, tagStandard52h13,
  // tagCircle21h7, tagCircle49h12, tagCustom48h12.
  std::string family = "tag36h11";
  // Edge of the tag's black square, metres, (0, 100]. Used for the pose only; must match the
  // printed (or simulated) tags.
  double tag_size_m = 0.5;
  // Quad detection on an image decimated by this factor, [1, 16]. 2 is ~3x faster than 1 but
  // needs ~24 px black squares instead of ~14 px. Corners are refined at full resolution.
  double quad_decimate = 2.0;
  // Gaussian blur sigma (pixels) applied before quad detection, [0, 10]; 0 = none.
  double quad_sigma = 0.0;
  // Worker threads inside libapriltag, [1, 64].
  int nthreads = 1;
  // Snap quad edges to strong gradients at full resolution (recommended with decimation).
  bool refine_edges = true;
  // Sharpening of the decoded bit image, [0, 10]; 0.25 is libapriltag's default.
  double decode_sharpening = 0.25;
  // Detections with a decision margin below this are rejected, [0, 1000]. Real tags on
  // synthetic frames score 60-200; false positives on clutter score below ~20.
  double min_decision_margin = 30.0;
  // Detections with more corrected bits than this are rejected, [0, 3]. The decoder is also
  // built to correct at most this many bits (more bits = more memory, more false positives).
  int max_hamming = 1;
  // Pose detections whose object-space error (m^2, from estimate_tag_pose) exceeds this are
  // kept but get no pose, [0, inf). 0 disables the check.
  double max_pose_error = 1e-2;

  // Throws std::invalid_argument naming the first bad field.
  void validate() const;
};

// Pose of a tag in the camera frame (T_camera_tag), from estimate_tag_pose.
struct TagPose {
  core::Pose camera_tag;       // tag frame in camera frame
  double object_space_error = 0.0;  // m^2, as returned by estimate_tag_pose
};

struct TagDetection {
  int id = -1;
  int hamming = 0;                    // bits corrected
  double decision_margin = 0.0;       // libapriltag's decision margin (higher = more certain)
  // Corners of the black square in libapriltag's order: tag-frame (-s, +s), (+s, +s),
  // (+s, -s), (-s, -s) for half-size s, i.e. bottom-left, bottom-right, top-right, top-left of
  // an upright tag seen from the front (counter-clockwise in the image).
  std::array<Eigen::Vector2d, 4> corners_px{Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero(),
                                            Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero()};
  Eigen::Vector2d centre_px = Eigen::Vector2d::Zero();
  std::optional<TagPose> pose;        // present when intrinsics were given and the fit was good
};

struct DetectionStats {
  std::size_t raw_detections = 0;     // decoded by libapriltag before our filters
  std::size_t rejected_margin = 0;    // below min_decision_margin
  std::size_t rejected_hamming = 0;   // above max_hamming
  std::size_t pose_failures = 0;      // pose requested but not finite / error above max_pose_error
  std::size_t accepted = 0;
};

struct DetectionResult {
  std::vector<TagDetection> tags;     // sorted by id, then by decreasing margin
  DetectionStats stats;
};

// Names accepted by TagDetectorConfig::family.
[[nodiscard]] const std::vector<std::string>& supportedTagFamilies();

// Checks the image's size, encoding and data length; throws std::invalid_argument with a
// message naming the problem. Exposed so callers can validate without detecting.
void validateCameraImage(const core::CameraImage& image);

// Checks that intrinsics are finite with fx, fy > 0; throws std::invalid_argument.
void validateIntrinsics(const core::PinholeIntrinsics& intrinsics);

// Owns a libapriltag detector and family. Move-only. Not thread-safe: one detect() at a time
// per instance (libapriltag parallelises internally with nthreads).
class TagDetector {
 public:
  explicit TagDetector(const TagDetectorConfig& config = {});  // validates config
  ~TagDetector();
  TagDetector(TagDetector&& other) noexcept;
  TagDetector& operator=(TagDetector&& other) noexcept;
  TagDetector(const TagDetector&) = delete;
  TagDetector& operator=(const TagDetector&) = delete;

  // Detects tags in a mono8 camera image; poses use image.intrinsics and the configured tag
  // size. Throws std::invalid_argument on an empty image, data length != width*height, an
  // encoding other than mono8, or invalid intrinsics.
  DetectionResult detect(const core::CameraImage& image);

  // Detects tags in an 8-bit image (CV_8UC1; CV_8UC3 / CV_8UC4 are taken as BGR / BGRA and
  // converted to grey). Poses only when intrinsics are given. Throws std::invalid_argument on
  // an empty image or another pixel type.
  DetectionResult detect(const cv::Mat& image,
                         const std::optional<core::PinholeIntrinsics>& intrinsics = std::nullopt);

  [[nodiscard]] const TagDetectorConfig& config() const { return config_; }

 private:
  DetectionResult detectGray(const cv::Mat& gray, const core::PinholeIntrinsics* intrinsics);
  void release() noexcept;

  TagDetectorConfig config_;
  apriltag_detector* detector_ = nullptr;
  apriltag_family* family_ = nullptr;
  void (*family_destroy_)(apriltag_family*) = nullptr;
};

}  // namespace slider::perception
