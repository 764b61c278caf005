// slider_detect_tags: detect AprilTags in image files and print them as JSON.
//
//   slider_detect_tags photo.jpg frame.png                       # ids, corners, centres, margins
//   slider_detect_tags --fx 600 --fy 600 --tag-size 0.16 a.png   # + pose of each tag (camera frame)
//
// Output (stdout): a JSON array, one object per file, in argument order. An unreadable file
// gets {"file": ..., "error": ...} and a line on stderr; the exit code is then 1 (2 for bad
// options). Camera frame of the pose: x right, y down, z forward; tag frame: x right, y down,
// z into the tag (libapriltag's convention).
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include <cstdio>
#include <exception>
#include <filesystem>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "slider/perception/tag_detector.h"

namespace {

using nlohmann::json;
using slider::perception::DetectionResult;
using slider::perception::TagDetection;

json toJson(const TagDetection& d, const std::string& family) {
  json j;
  j["id"] = d.id;
  j["family"] = family;
  j["hamming"] = d.hamming;
  j["decision_margin"] = d.decision_margin;
  j["centre_px"] = {d.centre_px.x(), d.centre_px.y()};
  json corners = json::array();
  for (const auto& c : d.corners_px) corners.push_back({c.x(), c.y()});
  j["corners_px"] = corners;
  if (d.pose) {
    const auto& p = d.pose->camera_tag;
    const auto& q = p.orientation;
    const Eigen::Matrix3d r = q.toRotationMatrix();
    json rot = json::array();
    for (int i = 0; i < 3; ++i) rot.push_back({r(i, 0), r(i, 1), r(i, 2)});
    j["pose"] = {{"position_m", {p.position.x(), p.position.y(), p.position.z()}},
                 {"quaternion_wxyz", {q.w(), q.x(), q.y(), q.z()}},
                 {"rotation", rot},
                 {"distance_m", p.position.norm()},
                 {"object_space_error", d.pose->object_space_error}};
  }
  return j;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Detect AprilTags in image files (JPEG/PNG/...) and print them as JSON."};
  std::vector<std::string> files;
  slider::perception::TagDetectorConfig cfg;
  cfg.nthreads = 1;
  std::optional<double> fx, fy, cx, cy, tag_size;
  int indent = 2;
  app.add_option("files", files, "image files")->required();
  app.add_option("--family", cfg.family, "tag family")->capture_default_str();
  app.add_option("--decimate", cfg.quad_decimate, "quad decimation [1, 16]")->capture_default_str();
  app.add_option("--sigma", cfg.quad_sigma, "Gaussian blur sigma, px")->capture_default_str();
  app.add_option("--threads", cfg.nthreads, "detector threads")->capture_default_str();
  app.add_option("--refine-edges", cfg.refine_edges, "refine quad edges (true/false)")->capture_default_str();
  app.add_option("--sharpening", cfg.decode_sharpening, "decode sharpening")->capture_default_str();
  app.add_option("--min-margin", cfg.min_decision_margin, "minimum decision margin")->capture_default_str();
  app.add_option("--max-hamming", cfg.max_hamming, "maximum corrected bits [0, 3]")->capture_default_str();
  app.add_option("--fx", fx, "focal length x, px (pose needs --fx --fy --tag-size)");
  app.add_option("--fy", fy, "focal length y, px");
  app.add_option("--cx", cx, "principal point x, px (default: image centre)");
  app.add_option("--cy", cy, "principal point y, px (default: image centre)");
  app.add_option("--tag-size", tag_size, "black-square edge of the tags, m");
  app.add_option("--indent", indent, "JSON indent (-1 = one line)")->capture_default_str();
  CLI11_PARSE(app, argc, argv);

  const bool want_pose = fx || fy || cx || cy || tag_size;
  if (want_pose && !(fx && fy && tag_size)) {
    std::cerr << "slider_detect_tags: error: a pose needs --fx, --fy and --tag-size (--cx/--cy optional)\n";
    return 2;
  }
  if (tag_size) cfg.tag_size_m = *tag_size;

  std::optional<slider::perception::TagDetector> detector;
  try {
    detector.emplace(cfg);
  } catch (const std::exception& e) {
    std::cerr << "slider_detect_tags: error: " << e.what() << "\n";
    return 2;
  }

  json out = json::array();
  int failures = 0;
  for (const std::string& file : files) {
    json entry;
    entry["file"] = file;
    std::string error;
    std::error_code ec;
    cv::Mat image;
    if (!std::filesystem::is_regular_file(file, ec)) {
      error = "no such file";
    } else {
      try {
        image = cv::imread(file, cv::IMREAD_GRAYSCALE);
      } catch (const cv::Exception& e) {
        error = std::string("OpenCV could not decode it: ") + e.what();
      }
      if (error.empty() && image.empty()) error = "not a readable image (corrupt or unsupported format)";
    }
    if (error.empty()) {
      try {
        std::optional<slider::core::PinholeIntrinsics> k;
        if (want_pose) {
          k = slider::core::PinholeIntrinsics{*fx, *fy, cx ? *cx : 0.5 * (image.cols - 1),
                                              cy ? *cy : 0.5 * (image.rows - 1)};
        }
        const DetectionResult r = detector->detect(image, k);
        entry["width"] = image.cols;
        entry["height"] = image.rows;
        json dets = json::array();
        for (const auto& d : r.tags) dets.push_back(toJson(d, cfg.family));
        entry["detections"] = dets;
        entry["stats"] = {{"raw_detections", r.stats.raw_detections},
                          {"rejected_margin", r.stats.rejected_margin},
                          {"rejected_hamming", r.stats.rejected_hamming},
                          {"pose_failures", r.stats.pose_failures}};
      } catch (const std::exception& e) {
        error = e.what();
      }
    }
    if (!error.empty()) {
      entry["error"] = error;
      std::cerr << "slider_detect_tags: error: " << file << ": " << error << "\n";
      ++failures;
    }
    out.push_back(entry);
  }
  std::cout << out.dump(indent) << std::endl;
  return failures == 0 ? 0 : 1;
}
