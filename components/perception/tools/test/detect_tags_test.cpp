// Runs the real slider_detect_tags executable on images written to a temporary directory.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <sys/wait.h>

#include "tag_renderer.h"

namespace slider::perception {
namespace {

namespace fs = std::filesystem;

struct RunResult {
  int exit_code = -1;
  std::string out;
};

RunResult run(const std::string& args) {
  const std::string cmd = std::string(SLIDER_DETECT_TAGS_EXE) + " " + args + " 2>/dev/null";
  RunResult r;
  FILE* p = popen(cmd.c_str(), "r");
  if (p == nullptr) return r;
  std::array<char, 4096> buf{};
  std::size_t n = 0;
  while ((n = fread(buf.data(), 1, buf.size(), p)) > 0) r.out.append(buf.data(), n);
  const int status = pclose(p);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

class DetectTagsTool : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("slider_detect_tags_test_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    cv::Mat img = testing::makeBackground(640, 480, testing::Background::kShaded, 3);
    testing::TagPlacement tag;
    tag.id = 77;
    tag.tag_size_m = 0.5;
    tag.camera_tag = testing::tagInFrontOfCamera(2.0, 0.3, 0.0);
    testing::renderTag(img, k_, tag);
    png_ = (dir_ / "tag.png").string();
    jpg_ = (dir_ / "tag.jpg").string();
    ASSERT_TRUE(cv::imwrite(png_, img));
    ASSERT_TRUE(cv::imwrite(jpg_, img, {cv::IMWRITE_JPEG_QUALITY, 90}));
    empty_png_ = (dir_ / "blank.png").string();
    ASSERT_TRUE(cv::imwrite(empty_png_, testing::makeBackground(320, 240, testing::Background::kTextured, 9)));
    corrupt_ = (dir_ / "corrupt.png").string();
    std::ofstream(corrupt_) << "\x89PNG\r\n\x1a\n this is not really a png";
  }
  void TearDown() override { fs::remove_all(dir_); }

  fs::path dir_;
  std::string png_, jpg_, empty_png_, corrupt_;
  core::PinholeIntrinsics k_{320.0, 320.0, 319.5, 239.5};
};

TEST_F(DetectTagsTool, PrintsDetectionsAsJson) {
  const RunResult r = run(png_ + " " + jpg_ + " " + empty_png_);
  ASSERT_EQ(r.exit_code, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j.size(), 3u);
  for (int i = 0; i < 2; ++i) {
    ASSERT_EQ(j[i]["detections"].size(), 1u) << j[i].dump();
    const auto& d = j[i]["detections"][0];
    EXPECT_EQ(d["id"], 77);
    EXPECT_EQ(d["family"], "tag36h11");
    EXPECT_EQ(d["corners_px"].size(), 4u);
    EXPECT_GT(d["decision_margin"].get<double>(), 30.0);
    EXPECT_NEAR(d["centre_px"][0].get<double>(), 319.5, 2.0);
    EXPECT_FALSE(d.contains("pose"));
  }
  EXPECT_EQ(j[0]["width"], 640);
  EXPECT_EQ(j[2]["detections"].size(), 0u);
}

TEST_F(DetectTagsTool, PoseWithIntrinsicsAndTagSize) {
  const RunResult r = run("--fx 320 --fy 320 --cx 319.5 --cy 239.5 --tag-size 0.5 " + png_);
  ASSERT_EQ(r.exit_code, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  const auto& pose = j[0]["detections"][0]["pose"];
  ASSERT_TRUE(pose.is_object()) << r.out;
  EXPECT_NEAR(pose["position_m"][2].get<double>(), 2.0, 0.05);
  EXPECT_NEAR(pose["distance_m"].get<double>(), 2.0, 0.05);
  // Incomplete intrinsics: usage error.
  EXPECT_EQ(run("--fx 320 " + png_).exit_code, 2);
}

TEST_F(DetectTagsTool, UnreadableFilesGiveAnErrorAndNonZeroExit) {
  const RunResult r = run(png_ + " " + corrupt_ + " " + (dir_ / "missing.png").string());
  EXPECT_EQ(r.exit_code, 1);
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j.size(), 3u);
  EXPECT_EQ(j[0]["detections"].size(), 1u);  // the good file is still reported
  EXPECT_NE(j[1]["error"].get<std::string>().find("not a readable image"), std::string::npos);
  EXPECT_EQ(j[2]["error"], "no such file");
  EXPECT_EQ(run("--family nonsense " + png_).exit_code, 2);
  EXPECT_NE(run("").exit_code, 0);  // no files
}

}  // namespace
}  // namespace slider::perception
