#include "slider/perception/tag_detector.h"
#include "slider/perception/tag_family.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <stdexcept>
#include <utility>

extern "C" {
#include <apriltag/apriltag.h>
#include <apriltag/apriltag_pose.h>
#include <apriltag/tag16h5.h>
#include <apriltag/tag25h9.h>
#include <apriltag/tag36h10.h>
#include <apriltag/tag36h11.h>
#include <apriltag/tagCircle21h7.h>
#include <apriltag/tagCircle49h12.h>
#include <apriltag/tagCustom48h12.h>
#include <apriltag/tagStandard41h12.h>
#include <apriltag/tagStandard52h13.h>
}

namespace slider::perception {
namespace {

struct FamilyEntry {
  const char* name;
  apriltag_family_t* (*create)();
  void (*destroy)(apriltag_family_t*);
};

constexpr FamilyEntry kFamilies[] = {
    {"tag36h11", tag36h11_create, tag36h11_destroy},
    {"tag36h10", tag36h10_create, tag36h10_destroy},
    {"tag25h9", tag25h9_create, tag25h9_destroy},
    {"tag16h5", tag16h5_create, tag16h5_destroy},
    {"tagStandard41h12", tagStandard41h12_create, tagStandard41h12_destroy},
    {"tagStandard52h13", tagStandard52h13_create, tagStandard52h13_destroy},
    {"tagCircle21h7", tagCircle21h7_create, tagCircle21h7_destroy},
    {"tagCircle49h12", tagCircle49h12_create, tagCircle49h12_destroy},
    {"tagCustom48h12", tagCustom48h12_create, tagCustom48h12_destroy},
};

const FamilyEntry* findFamily(const std::string& name) {
  for (const auto& f : kFamilies) {
    if (name == f.name) return &f;
  }
  return nullptr;
}

[[noreturn]] void bad(const std::string& field, const std::string& why) {
  throw std::invalid_argument("TagDetectorConfig." + field + ": " + why);
}

bool inRange(double v, double lo, double hi) { return std::isfinite(v) && v >= lo && v <= hi; }

// The Debian build of libapriltag does not export matd_destroy; a matd_t is one calloc'd
// block (header + flexible array), so free() releases it.
void freeMatd(matd_t* m) { std::free(m); }

// libapriltag places the centre of the top-left pixel at (0.5, 0.5); OpenCV at (0, 0).
constexpr double kApriltagToOpenCvPx = -0.5;

}  // namespace

TagFamilyInfo tagFamilyInfo(const std::string& family) {
  const FamilyEntry* entry = findFamily(family);
  if (entry == nullptr) throw std::invalid_argument("unknown tag family '" + family + "'");
  apriltag_family_t* fam = entry->create();
  TagFamilyInfo info;
  info.name = family;
  info.ncodes = fam->ncodes;
  info.nbits = fam->nbits;
  info.total_width = fam->total_width;
  info.width_at_border = fam->width_at_border;
  info.reversed_border = fam->reversed_border;
  entry->destroy(fam);
  return info;
}

cv::Mat tagPattern(const std::string& family, int id) {
  const FamilyEntry* entry = findFamily(family);
  if (entry == nullptr) throw std::invalid_argument("unknown tag family '" + family + "'");
  apriltag_family_t* fam = entry->create();
  if (id < 0 || static_cast<std::uint32_t>(id) >= fam->ncodes) {
    const std::uint32_t n = fam->ncodes;
    entry->destroy(fam);
    throw std::invalid_argument("tag id " + std::to_string(id) + " outside [0, " + std::to_string(n) + ") for " +
                                family);
  }
  image_u8_t* im = apriltag_to_image(fam, id);
  cv::Mat out(im->height, im->width, CV_8UC1);
  for (int r = 0; r < im->height; ++r) {
    for (int c = 0; c < im->width; ++c) {
      const uint8_t v = im->buf[r * im->stride + c];
      out.at<uint8_t>(r, c) = v;
    }
  }
  // image_u8 from apriltag_to_image is two calloc'd blocks (struct + buffer).
  std::free(im->buf);
  std::free(im);
  entry->destroy(fam);
  return out;
}

const std::vector<std::string>& supportedTagFamilies() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (const auto& f : kFamilies) n.emplace_back(f.name);
    return n;
  }();
  return names;
}

void TagDetectorConfig::validate() const {
  if (findFamily(family) == nullptr) {
    std::string list;
    for (const auto& n : supportedTagFamilies()) list += (list.empty() ? "" : ", ") + n;
    bad("family", "unknown tag family '" + family + "' (supported: " + list + ")");
  }
  if (!inRange(tag_size_m, 0.0, 100.0) || tag_size_m <= 0.0) bad("tag_size_m", "must be in (0, 100] m");
  if (!inRange(quad_decimate, 1.0, 16.0)) bad("quad_decimate", "must be in [1, 16]");
  if (!inRange(quad_sigma, 0.0, 10.0)) bad("quad_sigma", "must be in [0, 10] px");
  if (nthreads < 1 || nthreads > 64) bad("nthreads", "must be in [1, 64]");
  if (!inRange(decode_sharpening, 0.0, 10.0)) bad("decode_sharpening", "must be in [0, 10]");
  if (!inRange(min_decision_margin, 0.0, 1000.0)) bad("min_decision_margin", "must be in [0, 1000]");
  if (max_hamming < 0 || max_hamming > 3) bad("max_hamming", "must be in [0, 3]");
  if (!(max_pose_error >= 0.0) || std::isnan(max_pose_error)) bad("max_pose_error", "must be >= 0");
}

void validateIntrinsics(const core::PinholeIntrinsics& k) {
  if (!std::isfinite(k.fx) || !std::isfinite(k.fy) || !std::isfinite(k.cx) || !std::isfinite(k.cy)) {
    throw std::invalid_argument("camera intrinsics: fx, fy, cx, cy must be finite");
  }
  if (k.fx <= 0.0 || k.fy <= 0.0) {
    throw std::invalid_argument("camera intrinsics: fx and fy must be > 0 (got fx=" + std::to_string(k.fx) +
                                ", fy=" + std::to_string(k.fy) + ")");
  }
}

void validateCameraImage(const core::CameraImage& image) {
  if (image.encoding != "mono8") {
    throw std::invalid_argument("camera image: unsupported encoding '" + image.encoding + "' (only mono8)");
  }
  if (image.width == 0 || image.height == 0) {
    throw std::invalid_argument("camera image: empty image (" + std::to_string(image.width) + "x" +
                                std::to_string(image.height) + ")");
  }
  const std::size_t expected = static_cast<std::size_t>(image.width) * image.height;
  if (image.data.size() != expected) {
    throw std::invalid_argument("camera image: data length " + std::to_string(image.data.size()) +
                                " does not match " + std::to_string(image.width) + "x" +
                                std::to_string(image.height) + " mono8 (" + std::to_string(expected) + " bytes)");
  }
  if (image.width > 1u << 15 || image.height > 1u << 15) {
    throw std::invalid_argument("camera image: dimensions above 32768 px are not supported");
  }
}

TagDetector::TagDetector(const TagDetectorConfig& config) : config_(config) {
  config_.validate();
  const FamilyEntry* fam = findFamily(config_.family);
  family_ = fam->create();
  family_destroy_ = fam->destroy;
  detector_ = apriltag_detector_create();
  if (family_ == nullptr || detector_ == nullptr) {
    release();
    throw std::runtime_error("TagDetector: libapriltag failed to create the detector");
  }
  apriltag_detector_add_family_bits(detector_, family_, config_.max_hamming);
  detector_->quad_decimate = static_cast<float>(config_.quad_decimate);
  detector_->quad_sigma = static_cast<float>(config_.quad_sigma);
  detector_->nthreads = config_.nthreads;
  detector_->refine_edges = config_.refine_edges;
  detector_->decode_sharpening = config_.decode_sharpening;
}

TagDetector::~TagDetector() { release(); }

TagDetector::TagDetector(TagDetector&& other) noexcept
    : config_(std::move(other.config_)),
      detector_(std::exchange(other.detector_, nullptr)),
      family_(std::exchange(other.family_, nullptr)),
      family_destroy_(std::exchange(other.family_destroy_, nullptr)) {}

TagDetector& TagDetector::operator=(TagDetector&& other) noexcept {
  if (this != &other) {
    release();
    config_ = std::move(other.config_);
    detector_ = std::exchange(other.detector_, nullptr);
    family_ = std::exchange(other.family_, nullptr);
    family_destroy_ = std::exchange(other.family_destroy_, nullptr);
  }
  return *this;
}

void TagDetector::release() noexcept {
  if (detector_ != nullptr) apriltag_detector_destroy(detector_);
  if (family_ != nullptr && family_destroy_ != nullptr) family_destroy_(family_);
  detector_ = nullptr;
  family_ = nullptr;
}

DetectionResult TagDetector::detect(const core::CameraImage& image) {
  validateCameraImage(image);
  validateIntrinsics(image.intrinsics);
  // Wrap without copying; libapriltag only reads the buffer.
  const cv::Mat gray(static_cast<int>(image.height), static_cast<int>(image.width), CV_8UC1,
                     const_cast<std::uint8_t*>(image.data.data()));
  return detectGray(gray, &image.intrinsics);
}

DetectionResult TagDetector::detect(const cv::Mat& image, const std::optional<core::PinholeIntrinsics>& intrinsics) {
  if (image.empty()) throw std::invalid_argument("image: empty (0 pixels)");
  if (image.dims != 2) throw std::invalid_argument("image: must be 2-dimensional");
  if (intrinsics) validateIntrinsics(*intrinsics);
  cv::Mat gray;
  switch (image.type()) {
    case CV_8UC1: gray = image; break;
    case CV_8UC3: cv::cvtColor(image, gray, cv::COLOR_BGR2GRAY); break;
    case CV_8UC4: cv::cvtColor(image, gray, cv::COLOR_BGRA2GRAY); break;
    default:
      throw std::invalid_argument("image: unsupported pixel type (need 8-bit with 1, 3 or 4 channels, got type " +
                                  std::to_string(image.type()) + ")");
  }
  return detectGray(gray, intrinsics ? &*intrinsics : nullptr);
}

DetectionResult TagDetector::detectGray(const cv::Mat& gray, const core::PinholeIntrinsics* intrinsics) {
  DetectionResult result;
  if (detector_ == nullptr) throw std::logic_error("TagDetector: used after move");
  // libapriltag cannot hold a tag in fewer pixels than the family's total width; tiny images
  // are valid input with nothing in them (and libapriltag misbehaves on 1-2 px images).
  if (gray.cols < family_->total_width || gray.rows < family_->total_width) return result;

  image_u8_t im{gray.cols, gray.rows, static_cast<int32_t>(gray.step[0]), const_cast<uint8_t*>(gray.ptr<uint8_t>(0))};
  zarray_t* detections = apriltag_detector_detect(detector_, &im);
  if (detections == nullptr) throw std::runtime_error("TagDetector: libapriltag returned no result");

  const int n = zarray_size(detections);
  result.stats.raw_detections = static_cast<std::size_t>(n);
  for (int i = 0; i < n; ++i) {
    apriltag_detection_t* det = nullptr;
    zarray_get(detections, i, &det);
    if (det->hamming > config_.max_hamming) {
      ++result.stats.rejected_hamming;
      continue;
    }
    if (!(static_cast<double>(det->decision_margin) >= config_.min_decision_margin)) {
      ++result.stats.rejected_margin;
      continue;
    }
    TagDetection out;
    out.id = det->id;
    out.hamming = det->hamming;
    out.decision_margin = static_cast<double>(det->decision_margin);
    for (int c = 0; c < 4; ++c) {
      out.corners_px[static_cast<std::size_t>(c)] =
          Eigen::Vector2d(det->p[c][0] + kApriltagToOpenCvPx, det->p[c][1] + kApriltagToOpenCvPx);
    }
    out.centre_px = Eigen::Vector2d(det->c[0] + kApriltagToOpenCvPx, det->c[1] + kApriltagToOpenCvPx);

    if (intrinsics != nullptr) {
      // estimate_tag_pose works in libapriltag's pixel convention: shift the principal point.
      apriltag_detection_info_t info{det, config_.tag_size_m, intrinsics->fx, intrinsics->fy,
                                     intrinsics->cx - kApriltagToOpenCvPx, intrinsics->cy - kApriltagToOpenCvPx};
      apriltag_pose_t pose{nullptr, nullptr};
      const double err = estimate_tag_pose(&info, &pose);
      bool ok = pose.R != nullptr && pose.t != nullptr && std::isfinite(err) &&
                (config_.max_pose_error <= 0.0 || err <= config_.max_pose_error);
      if (ok) {
        Eigen::Matrix3d r;
        Eigen::Vector3d t;
        for (int row = 0; row < 3; ++row) {
          t(row) = pose.t->data[row];
          for (int col = 0; col < 3; ++col) r(row, col) = pose.R->data[row * 3 + col];
        }
        ok = r.allFinite() && t.allFinite() && std::abs(r.determinant() - 1.0) < 1e-3;
        if (ok) {
          TagPose tp;
          tp.camera_tag.position = t;
          tp.camera_tag.orientation = core::Quat(r).normalized();
          tp.object_space_error = err;
          out.pose = tp;
        }
      }
      if (!ok) ++result.stats.pose_failures;
      freeMatd(pose.R);
      freeMatd(pose.t);
    }
    result.tags.push_back(std::move(out));
  }
  apriltag_detections_destroy(detections);

  std::sort(result.tags.begin(), result.tags.end(), [](const TagDetection& a, const TagDetection& b) {
    return a.id != b.id ? a.id < b.id : a.decision_margin > b.decision_margin;
  });
  result.stats.accepted = result.tags.size();
  return result;
}

}  // namespace slider::perception
