// Detection time per frame of the perception core's TagDetector on synthetic frames
// (textured background, noise, a few tags at 1.5-5 m turned up to 50 deg), for each
// resolution x quad_decimate x nthreads. Figures go to <out>/perception_bench.json and stdout.
//
//   perception_bench --out bench_results --res 640x480 --res 1280x720 --frames 40
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <random>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "slider/perception/tag_detector.h"
#include "tag_renderer.h"

namespace {

using namespace slider;
using namespace slider::perception;

struct Frame {
  cv::Mat image;
  int tags = 0;
};

double percentile(std::vector<double> v, double p) {
  std::sort(v.begin(), v.end());
  const double idx = p * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(idx));
  const auto hi = static_cast<std::size_t>(std::ceil(idx));
  return v[lo] + (v[hi] - v[lo]) * (idx - static_cast<double>(lo));
}

std::vector<Frame> makeFrames(int w, int h, const core::PinholeIntrinsics& k, int n, int tags_per_frame,
                              const std::string& family, double tag_size_m) {
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Frame> frames;
  for (int f = 0; f < n; ++f) {
    Frame fr;
    fr.image = testing::makeBackground(w, h, testing::Background::kTextured, static_cast<std::uint32_t>(f + 1));
    for (int t = 0; t < tags_per_frame; ++t) {
      testing::TagPlacement tag;
      tag.family = family;
      tag.id = f * tags_per_frame + t;
      tag.tag_size_m = tag_size_m;
      const double dist = 1.5 + 3.5 * u(rng);
      // Spread the tags across the image width.
      const double x = (static_cast<double>(t) + 0.5) / tags_per_frame - 0.5;
      const core::Vec3 offset(x * dist * w / k.fx * 0.8, (u(rng) - 0.5) * dist * 0.3, 0.0);
      tag.camera_tag = testing::tagInFrontOfCamera(dist, (u(rng) - 0.5) * 100.0 * M_PI / 180.0,
                                                   (u(rng) - 0.5) * 40.0 * M_PI / 180.0, offset);
      testing::renderTag(fr.image, k, tag, 2);
      ++fr.tags;
    }
    testing::addNoise(fr.image, 3.0, static_cast<std::uint32_t>(f + 77));
    frames.push_back(std::move(fr));
  }
  return frames;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"perception core benchmark: AprilTag detection time per frame"};
  std::string out_dir = "bench_results";
  std::vector<std::string> resolutions{"640x480", "1280x720"};
  std::vector<double> decimations{1.0, 2.0};
  std::vector<int> threads{1, 2};
  int frames_n = 30;
  int tags_per_frame = 3;
  std::string family = "tag36h11";
  double tag_size_m = 0.5;
  double hfov_deg = 90.0;
  app.add_option("--out", out_dir, "output directory")->capture_default_str();
  app.add_option("--res", resolutions, "resolutions WxH (repeatable)")->capture_default_str();
  app.add_option("--decimate", decimations, "quad_decimate values")->capture_default_str();
  app.add_option("--threads", threads, "nthreads values")->capture_default_str();
  app.add_option("--frames", frames_n, "distinct frames per resolution (each timed once per config)")
      ->capture_default_str();
  app.add_option("--tags", tags_per_frame, "tags per frame")->capture_default_str();
  app.add_option("--family", family, "tag family")->capture_default_str();
  app.add_option("--tag-size", tag_size_m, "tag black-square edge, m")->capture_default_str();
  app.add_option("--hfov", hfov_deg, "horizontal field of view of the synthetic camera, deg")->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  if (frames_n < 1 || tags_per_frame < 0) {
    std::cerr << "perception_bench: --frames must be >= 1 and --tags >= 0\n";
    return 2;
  }

  nlohmann::json results = nlohmann::json::array();
  for (const std::string& res : resolutions) {
    int w = 0, h = 0;
    if (std::sscanf(res.c_str(), "%dx%d", &w, &h) != 2 || w < 16 || h < 16) {
      std::cerr << "perception_bench: bad resolution '" << res << "' (want WxH)\n";
      return 2;
    }
    const double f = 0.5 * w / std::tan(0.5 * hfov_deg * M_PI / 180.0);
    const core::PinholeIntrinsics k{f, f, 0.5 * (w - 1), 0.5 * (h - 1)};
    const std::vector<Frame> frames = makeFrames(w, h, k, frames_n, tags_per_frame, family, tag_size_m);
    for (double dec : decimations) {
      for (int nt : threads) {
        TagDetectorConfig cfg;
        cfg.family = family;
        cfg.tag_size_m = tag_size_m;
        cfg.quad_decimate = dec;
        cfg.nthreads = nt;
        TagDetector det(cfg);
        (void)det.detect(frames[0].image, k);  // warm-up (worker pool, caches)
        std::vector<double> ms;
        std::size_t found = 0, rendered = 0;
        for (const Frame& fr : frames) {
          const auto t0 = std::chrono::steady_clock::now();
          const DetectionResult r = det.detect(fr.image, k);
          const auto t1 = std::chrono::steady_clock::now();
          ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
          found += r.tags.size();
          rendered += static_cast<std::size_t>(fr.tags);
        }
        double mean = 0.0;
        for (double v : ms) mean += v;
        mean /= static_cast<double>(ms.size());
        nlohmann::json row = {{"width", w},
                              {"height", h},
                              {"quad_decimate", dec},
                              {"nthreads", nt},
                              {"frames", ms.size()},
                              {"median_ms", percentile(ms, 0.5)},
                              {"p95_ms", percentile(ms, 0.95)},
                              {"mean_ms", mean},
                              {"min_ms", *std::min_element(ms.begin(), ms.end())},
                              {"max_ms", *std::max_element(ms.begin(), ms.end())},
                              {"tags_rendered", rendered},
                              {"tags_detected", found}};
        std::printf("%5dx%-5d decimate %.1f threads %d: median %7.2f ms  p95 %7.2f ms  detected %zu/%zu\n", w, h,
                    dec, nt, row["median_ms"].get<double>(), row["p95_ms"].get<double>(), found, rendered);
        results.push_back(row);
      }
    }
  }
  nlohmann::json doc = {{"benchmark", "perception_tag_detection"},
                        {"family", family},
                        {"tag_size_m", tag_size_m},
                        {"hfov_deg", hfov_deg},
                        {"tags_per_frame", tags_per_frame},
                        {"hardware_threads", std::thread::hardware_concurrency()},
                        {"results", results}};
  std::error_code ec;
  std::filesystem::create_directories(out_dir, ec);
  const std::filesystem::path path = std::filesystem::path(out_dir) / "perception_bench.json";
  std::ofstream file(path);
  if (!file) {
    std::cerr << "perception_bench: cannot write " << path << "\n";
    return 1;
  }
  file << doc.dump(2) << "\n";
  std::cout << doc.dump(2) << "\n" << "written to " << path.string() << "\n";
  return 0;
}
