// sim_snapshot: writes PNGs of a simulated world.
//   <out>/<world>_top.png     top view (obstacle height), targets (red, with normal) and start (green)
//   <out>/<world>_camera.png  the 4 omni-camera faces side by side from a pose
// and prints the AprilTag detections found in the camera faces.
//   sim_snapshot [--world forest|garage|campus] [--seed N] [--out DIR]
//                [--pose x,y,z,yaw_deg | --target K] [--distance M]
// Default camera pose: --distance (3.5 m) in front of target 0, facing it.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <string>

extern "C" {
#include <apriltag/apriltag.h>
#include <apriltag/tag36h11.h>
}

#include "slider/sim/simulator.h"

using namespace slider;

int main(int argc, char** argv) {
  std::string world_kind = "forest", out_dir = "snapshots", pose_arg;
  std::uint64_t seed = 1;
  int target_k = 0;
  double distance = 3.5;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) { std::cerr << "missing value for " << a << "\n"; std::exit(2); }
      return argv[++i];
    };
    if (a == "--world") world_kind = next();
    else if (a == "--seed") seed = std::stoull(next());
    else if (a == "--out") out_dir = next();
    else if (a == "--pose") pose_arg = next();
    else if (a == "--target") target_k = std::stoi(next());
    else if (a == "--distance") distance = std::stod(next());
    else { std::cerr << "unknown argument " << a << "\n"; return 2; }
  }
  try {
    sim::SimulatorConfig cfg;
    cfg.world.kind = world_kind;
    cfg.world.seed = seed;
    const sim::Simulator simr(cfg);
    const sim::World& w = simr.world();
    std::filesystem::create_directories(out_dir);

    // Top view.
    const sim::VoxelWorld& g = w.grid;
    const core::Vec3i dims = g.dims();
    const double ext = std::max(w.bounds().max.x() - w.bounds().min.x(), w.bounds().max.y() - w.bounds().min.y());
    const double ppm = std::min(8.0, 1100.0 / ext);  // pixels per metre
    const int W = static_cast<int>(std::ceil((w.bounds().max.x() - w.bounds().min.x()) * ppm));
    const int H = static_cast<int>(std::ceil((w.bounds().max.y() - w.bounds().min.y()) * ppm));
    cv::Mat height(H, W, CV_32F, cv::Scalar(0));
    const int z_top = std::min(dims.z() - 1, static_cast<int>(std::floor((w.flight_z_max_m - g.bounds().min.z()) / g.resolution())) - 1);
    for (int iy = 0; iy < dims.y(); ++iy)
      for (int ix = 0; ix < dims.x(); ++ix) {
        int top = 0;
        for (int iz = z_top; iz >= 1; --iz)
          if (g.isOccupied(ix, iy, iz)) { top = iz; break; }
        if (!top) continue;
        const int px = static_cast<int>(ix * g.resolution() * ppm), py = H - 1 - static_cast<int>(iy * g.resolution() * ppm);
        if (px < 0 || py < 0 || px >= W || py >= H) continue;
        float& h = height.at<float>(py, px);
        h = std::max(h, static_cast<float>((top + 1) * g.resolution()));
      }
    cv::Mat top(H, W, CV_8UC3);
    const double zmax = w.flight_z_max_m;
    for (int y = 0; y < H; ++y)
      for (int x = 0; x < W; ++x) {
        const double h = height.at<float>(y, x);
        const int v = h <= 0 ? 235 : static_cast<int>(150 - 120 * std::min(1.0, h / zmax));
        top.at<cv::Vec3b>(y, x) = h <= 0 ? cv::Vec3b(235, 235, 235) : cv::Vec3b(static_cast<uchar>(v + 20), static_cast<uchar>(v), static_cast<uchar>(v));
      }
    auto toPx = [&](const core::Vec3& p) {
      return cv::Point(static_cast<int>((p.x() - w.bounds().min.x()) * ppm), H - 1 - static_cast<int>((p.y() - w.bounds().min.y()) * ppm));
    };
    for (const auto& t : simr.targets()) {
      const cv::Point c = toPx(t.position_w);
      cv::arrowedLine(top, c, toPx(t.position_w + t.normal_w * 2.5), cv::Scalar(0, 0, 255), 2, cv::LINE_AA, 0, 0.3);
      cv::circle(top, c, 5, cv::Scalar(0, 0, 230), -1, cv::LINE_AA);
      cv::putText(top, std::to_string(t.tag_id), c + cv::Point(6, -6), cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(0, 0, 160), 1, cv::LINE_AA);
    }
    const core::Vec3 s = w.start_pose_w.position;
    cv::circle(top, toPx(s), 7, cv::Scalar(0, 170, 0), -1, cv::LINE_AA);
    cv::arrowedLine(top, toPx(s), toPx(s + w.start_pose_w.orientation * core::Vec3(4, 0, 0)), cv::Scalar(0, 140, 0), 2, cv::LINE_AA);
    std::ostringstream title;
    title << w.name << " " << (w.bounds().max - w.bounds().min).transpose() << " m, seed " << seed << ", "
          << simr.targets().size() << " targets (red), start (green)";
    cv::putText(top, title.str(), cv::Point(8, 18), cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
    const std::string top_path = out_dir + "/" + w.name + "_top.png";
    cv::imwrite(top_path, top);
    std::cout << "wrote " << top_path << " (" << W << "x" << H << ")\n";

    // Camera frame.
    core::Pose body;
    if (!pose_arg.empty()) {
      double x, y, z, yaw;
      if (std::sscanf(pose_arg.c_str(), "%lf,%lf,%lf,%lf", &x, &y, &z, &yaw) != 4) {
        std::cerr << "--pose wants x,y,z,yaw_deg\n";
        return 2;
      }
      body = core::Pose::fromYaw(core::Vec3(x, y, z), yaw * M_PI / 180.0);
    } else {
      const auto& t = simr.targets().at(static_cast<std::size_t>(target_k));
      core::Vec3 p = t.position_w + t.normal_w * distance;
      body = core::Pose::fromYaw(p, std::atan2(-t.normal_w.y(), -t.normal_w.x()));
    }
    const auto faces = simr.cameraRig().renderAll(w.grid, simr.targets(), body);
    const int fw = static_cast<int>(faces[0].width), fh = static_cast<int>(faces[0].height), gap = 4;
    cv::Mat strip(fh, static_cast<int>(faces.size()) * (fw + gap) - gap, CV_8UC1, cv::Scalar(255));
    apriltag_family_t* tf = tag36h11_create();
    apriltag_detector_t* td = apriltag_detector_create();
    apriltag_detector_add_family(td, tf);
    td->quad_decimate = 2.0f;
    for (std::size_t f = 0; f < faces.size(); ++f) {
      cv::Mat face(fh, fw, CV_8UC1, const_cast<std::uint8_t*>(faces[f].data.data()));
      face.copyTo(strip(cv::Rect(static_cast<int>(f) * (fw + gap), 0, fw, fh)));
      image_u8_t im{fw, fh, fw, const_cast<std::uint8_t*>(faces[f].data.data())};
      zarray_t* dets = apriltag_detector_detect(td, &im);
      for (int i = 0; i < zarray_size(dets); ++i) {
        apriltag_detection_t* d;
        zarray_get(dets, i, &d);
        std::cout << "face " << f << ": tag " << d->id << " at (" << d->c[0] << ", " << d->c[1] << ") margin "
                  << d->decision_margin << "\n";
      }
      apriltag_detections_destroy(dets);
    }
    apriltag_detector_destroy(td);
    tag36h11_destroy(tf);
    const std::string cam_path = out_dir + "/" + w.name + "_camera.png";
    cv::imwrite(cam_path, strip);
    std::cout << "wrote " << cam_path << " from pose " << body.position.transpose() << " yaw "
              << body.yaw() * 180.0 / M_PI << " deg\n";
  } catch (const std::exception& e) {
    std::cerr << "sim_snapshot: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
