#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include <cmath>
#include <stdexcept>
#include <string>

#include "slider/perception/tag_detector.h"
#include "slider/perception/tag_family.h"
#include "tag_renderer.h"

namespace slider::perception {
namespace {

using testing::Background;
using testing::TagPlacement;

constexpr double kDeg = M_PI / 180.0;
// A 640x480 camera face with a 90 deg horizontal field of view.
const core::PinholeIntrinsics kVga{320.0, 320.0, 319.5, 239.5};

cv::Mat frameWithTag(const TagPlacement& tag, const core::PinholeIntrinsics& k = kVga, int w = 640, int h = 480,
                     std::uint32_t seed = 1) {
  cv::Mat img = testing::makeBackground(w, h, Background::kShaded, seed);
  testing::renderTag(img, k, tag);
  testing::addNoise(img, 2.0, seed + 100);
  return img;
}

double angleBetween(const core::Quat& a, const core::Quat& b) { return a.angularDistance(b); }

TEST(TagDetectorConfig, DefaultsAreValid) { EXPECT_NO_THROW(TagDetectorConfig{}.validate()); }

TEST(TagDetectorConfig, BadFieldsAreNamed) {
  auto expect_field = [](TagDetectorConfig c, const std::string& field) {
    try {
      c.validate();
      FAIL() << "no throw for " << field;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  TagDetectorConfig c;
  c.family = "tag99h99";
  expect_field(c, "family");
  c = {};
  c.quad_decimate = 0.5;
  expect_field(c, "quad_decimate");
  c = {};
  c.quad_sigma = std::nan("");
  expect_field(c, "quad_sigma");
  c = {};
  c.nthreads = 0;
  expect_field(c, "nthreads");
  c = {};
  c.tag_size_m = 0.0;
  expect_field(c, "tag_size_m");
  c = {};
  c.max_hamming = 4;
  expect_field(c, "max_hamming");
  c = {};
  c.min_decision_margin = -1.0;
  expect_field(c, "min_decision_margin");
  c = {};
  c.decode_sharpening = -0.1;
  expect_field(c, "decode_sharpening");
  EXPECT_THROW(TagDetector(TagDetectorConfig{.family = "nope"}), std::invalid_argument);
}

TEST(TagFamily, InfoAndPattern) {
  const TagFamilyInfo info = tagFamilyInfo("tag36h11");
  EXPECT_EQ(info.total_width, 10);
  EXPECT_EQ(info.width_at_border, 8);
  EXPECT_EQ(info.ncodes, 587u);
  const cv::Mat p = tagPattern("tag36h11", 3);
  ASSERT_EQ(p.rows, 10);
  ASSERT_EQ(p.cols, 10);
  EXPECT_EQ(p.at<std::uint8_t>(0, 0), 255);  // white outer border
  EXPECT_EQ(p.at<std::uint8_t>(1, 1), 0);    // black square
  EXPECT_NE(cv::norm(p, tagPattern("tag36h11", 4)), 0.0);
  EXPECT_THROW((void)tagPattern("tag36h11", 587), std::invalid_argument);
  EXPECT_THROW((void)tagPattern("tag36h11", -1), std::invalid_argument);
  EXPECT_THROW((void)tagFamilyInfo("bogus"), std::invalid_argument);
  for (const auto& f : supportedTagFamilies()) EXPECT_NO_THROW(TagDetector(TagDetectorConfig{.family = f})) << f;
}

// Fronto-parallel tags at 1..5 m: right id, corners within a pixel, pose close to truth.
TEST(TagDetector, DetectsFrontalTagsAtOneToFiveMetres) {
  TagDetector det;
  for (int dist = 1; dist <= 5; ++dist) {
    TagPlacement tag;
    tag.id = 10 + dist;
    tag.camera_tag = testing::tagInFrontOfCamera(dist, 0.0, 0.0, core::Vec3(0.1, -0.05, 0.0));
    const cv::Mat img = frameWithTag(tag);
    const DetectionResult r = det.detect(img, kVga);
    ASSERT_EQ(r.tags.size(), 1u) << "distance " << dist;
    const TagDetection& d = r.tags[0];
    EXPECT_EQ(d.id, tag.id);
    EXPECT_EQ(d.hamming, 0);
    EXPECT_GE(d.decision_margin, det.config().min_decision_margin);
    const auto truth = testing::projectTagCorners(kVga, tag);
    for (int c = 0; c < 4; ++c) {
      EXPECT_LT((d.corners_px[static_cast<std::size_t>(c)] - truth[static_cast<std::size_t>(c)]).norm(), 1.0)
          << "corner " << c << " at " << dist << " m: " << d.corners_px[static_cast<std::size_t>(c)].transpose()
          << " vs " << truth[static_cast<std::size_t>(c)].transpose();
    }
    ASSERT_TRUE(d.pose.has_value());
    EXPECT_LT((d.pose->camera_tag.position - tag.camera_tag.position).norm(), 0.02 * dist) << dist << " m";
    EXPECT_LT(angleBetween(d.pose->camera_tag.orientation, tag.camera_tag.orientation), 5.0 * kDeg) << dist;
    EXPECT_EQ(r.stats.accepted, 1u);
  }
}

// Oblique tags (turned up to 60 deg about either axis), 1..5 m.
TEST(TagDetector, DetectsObliqueTagsUpTo60Degrees) {
  TagDetectorConfig cfg;
  TagDetector det(cfg);
  int id = 100;
  for (int dist = 1; dist <= 5; ++dist) {
    for (double angle_deg : {30.0, 45.0, 60.0}) {
      for (int axis = 0; axis < 2; ++axis) {
        TagPlacement tag;
        tag.id = id++;
        const double a = (dist % 2 == 0 ? -1.0 : 1.0) * angle_deg * kDeg;
        tag.camera_tag = testing::tagInFrontOfCamera(dist, axis == 0 ? a : 0.0, axis == 1 ? a : 0.0);
        const DetectionResult r = det.detect(frameWithTag(tag, kVga, 640, 480, static_cast<std::uint32_t>(id)), kVga);
        ASSERT_EQ(r.tags.size(), 1u) << dist << " m, " << angle_deg << " deg, axis " << axis;
        EXPECT_EQ(r.tags[0].id, tag.id);
        ASSERT_TRUE(r.tags[0].pose.has_value());
        EXPECT_LT((r.tags[0].pose->camera_tag.position - tag.camera_tag.position).norm(), 0.03 * dist)
            << dist << " m, " << angle_deg << " deg";
      }
    }
  }
}

TEST(TagDetector, OutwardNormalPointsAtTheCamera) {
  TagDetector det;
  TagPlacement tag;
  tag.id = 7;
  tag.camera_tag = testing::tagInFrontOfCamera(2.0, 30.0 * kDeg, 0.0);
  const DetectionResult r = det.detect(frameWithTag(tag), kVga);
  ASSERT_EQ(r.tags.size(), 1u);
  ASSERT_TRUE(r.tags[0].pose);
  const core::Pose& p = r.tags[0].pose->camera_tag;
  const core::Vec3 outward = p.orientation * core::Vec3(0, 0, -1);
  EXPECT_GT(outward.dot(-p.position.normalized()), 0.8);  // cos(30 deg) = 0.87
}

TEST(TagDetector, SeveralTagsInOneFrameSortedById) {
  TagDetector det;
  cv::Mat img = testing::makeBackground(1280, 720, Background::kTextured, 5);
  const core::PinholeIntrinsics k{640.0, 640.0, 639.5, 359.5};
  const int ids[] = {42, 3, 17};
  for (int i = 0; i < 3; ++i) {
    TagPlacement tag;
    tag.id = ids[i];
    tag.camera_tag = testing::tagInFrontOfCamera(3.0, 0.2 * i, 0.0, core::Vec3(-1.5 + 1.5 * i, 0.0, 0.0));
    testing::renderTag(img, k, tag);
  }
  const DetectionResult r = det.detect(img, k);
  ASSERT_EQ(r.tags.size(), 3u);
  EXPECT_EQ(r.tags[0].id, 3);
  EXPECT_EQ(r.tags[1].id, 17);
  EXPECT_EQ(r.tags[2].id, 42);
}

TEST(TagDetector, OtherFamilies) {
  for (const char* fam : {"tag25h9", "tagStandard41h12", "tag16h5"}) {
    TagDetectorConfig cfg;
    cfg.family = fam;
    cfg.max_hamming = 0;
    TagDetector det(cfg);
    TagPlacement tag;
    tag.family = fam;
    tag.id = 5;
    tag.camera_tag = testing::tagInFrontOfCamera(2.0, 0.3, 0.0);
    const DetectionResult r = det.detect(frameWithTag(tag), kVga);
    ASSERT_EQ(r.tags.size(), 1u) << fam;
    EXPECT_EQ(r.tags[0].id, 5) << fam;
    // A tag36h11 detector does not report the other family's tag.
    TagDetector d36;
    EXPECT_TRUE(d36.detect(frameWithTag(tag), kVga).tags.empty()) << fam;
  }
}

TEST(TagDetector, NoDetectionsOnTagFreeFrames) {
  TagDetector det;
  TagDetectorConfig fine;
  fine.quad_decimate = 1.0;
  TagDetector det_fine(fine);
  std::size_t raw = 0;
  for (std::uint32_t seed = 1; seed <= 12; ++seed) {
    for (Background bg : {Background::kUniform, Background::kShaded, Background::kTextured}) {
      cv::Mat img = testing::makeBackground(640, 480, bg, seed);
      if (seed % 2 == 0) testing::addNoise(img, 4.0 + seed, seed);
      EXPECT_TRUE(det.detect(img, kVga).tags.empty()) << "seed " << seed;
      const DetectionResult r = det_fine.detect(img, kVga);
      EXPECT_TRUE(r.tags.empty()) << "seed " << seed << " (decimate 1)";
      raw += r.stats.raw_detections;
    }
  }
  // Pure noise.
  cv::Mat noise(480, 640, CV_8UC1, cv::Scalar(128));
  testing::addNoise(noise, 60.0, 7);
  EXPECT_TRUE(det_fine.detect(noise, kVga).tags.empty());
  RecordProperty("raw_detections_on_clutter", static_cast<int>(raw));
}

TEST(TagDetector, WeakDetectionsAreRejectedAndCounted) {
  TagPlacement tag;
  tag.id = 9;
  tag.camera_tag = testing::tagInFrontOfCamera(2.0);
  tag.dark = 110;  // low contrast -> low decision margin
  tag.light = 150;
  const cv::Mat img = frameWithTag(tag);
  TagDetectorConfig lenient;
  lenient.min_decision_margin = 0.0;
  const DetectionResult all = TagDetector(lenient).detect(img, kVga);
  ASSERT_EQ(all.tags.size(), 1u);
  const double margin = all.tags[0].decision_margin;
  TagDetectorConfig strict;
  strict.min_decision_margin = margin + 1.0;
  const DetectionResult r = TagDetector(strict).detect(img, kVga);
  EXPECT_TRUE(r.tags.empty());
  EXPECT_EQ(r.stats.rejected_margin, 1u);
  EXPECT_EQ(r.stats.raw_detections, 1u);
}

TEST(TagDetector, NoPoseWithoutIntrinsics) {
  TagDetector det;
  TagPlacement tag;
  tag.camera_tag = testing::tagInFrontOfCamera(2.0);
  const DetectionResult r = det.detect(frameWithTag(tag));
  ASSERT_EQ(r.tags.size(), 1u);
  EXPECT_FALSE(r.tags[0].pose.has_value());
}

TEST(TagDetector, CameraImageInput) {
  TagDetector det;
  TagPlacement tag;
  tag.id = 21;
  tag.camera_tag = testing::tagInFrontOfCamera(3.0, 0.4, 0.0);
  const core::CameraImage img =
      testing::toCameraImage(frameWithTag(tag), kVga, 5, testing::forwardCameraExtrinsic(), core::Pose{});
  const DetectionResult r = det.detect(img);
  ASSERT_EQ(r.tags.size(), 1u);
  EXPECT_EQ(r.tags[0].id, 21);
  EXPECT_TRUE(r.tags[0].pose.has_value());
}

TEST(TagDetector, ColourInputIsConverted) {
  TagDetector det;
  TagPlacement tag;
  tag.id = 33;
  tag.camera_tag = testing::tagInFrontOfCamera(2.0);
  const cv::Mat grey = frameWithTag(tag);
  cv::Mat bgr;
  cv::Mat channels[] = {grey, grey, grey};
  cv::merge(channels, 3, bgr);
  const DetectionResult r = det.detect(bgr);
  ASSERT_EQ(r.tags.size(), 1u);
  EXPECT_EQ(r.tags[0].id, 33);
}

void expectInvalid(TagDetector& det, const core::CameraImage& img, const std::string& needle) {
  try {
    (void)det.detect(img);
    FAIL() << "no throw, expected '" << needle << "'";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

TEST(TagDetector, BadImagesGiveClearErrors) {
  TagDetector det;
  core::CameraImage img;
  img.intrinsics = kVga;
  expectInvalid(det, img, "empty");
  img.width = 640;
  img.height = 480;
  img.data.assign(640 * 479, 0);
  expectInvalid(det, img, "data length");
  img.data.assign(640 * 480 + 1, 0);
  expectInvalid(det, img, "data length");
  img.data.assign(640 * 480, 0);
  img.encoding = "rgb8";
  expectInvalid(det, img, "encoding");
  img.encoding = "mono8";
  img.intrinsics.fx = 0.0;
  expectInvalid(det, img, "fx");
  img.intrinsics = kVga;
  img.intrinsics.cx = std::nan("");
  expectInvalid(det, img, "finite");
  img.intrinsics = kVga;
  EXPECT_NO_THROW((void)det.detect(img));

  EXPECT_THROW((void)det.detect(cv::Mat()), std::invalid_argument);
  EXPECT_THROW((void)det.detect(cv::Mat(10, 10, CV_32FC1, cv::Scalar(0))), std::invalid_argument);
  EXPECT_THROW((void)det.detect(cv::Mat(10, 10, CV_16UC1, cv::Scalar(0))), std::invalid_argument);
  EXPECT_THROW((void)det.detect(cv::Mat(10, 10, CV_8UC1, cv::Scalar(0)), core::PinholeIntrinsics{}),
               std::invalid_argument);
}

TEST(TagDetector, TinyAndOddImagesAreHandled) {
  TagDetector det;
  for (int w : {1, 2, 3, 9, 10, 11, 17}) {
    for (int h : {1, 2, 5, 10, 13}) {
      cv::Mat img(h, w, CV_8UC1, cv::Scalar(0));
      testing::addNoise(img, 80.0, static_cast<std::uint32_t>(w * 31 + h));
      EXPECT_TRUE(det.detect(img).tags.empty()) << w << "x" << h;
    }
  }
  // A non-contiguous region of interest (stride != width) works too.
  TagPlacement tag;
  tag.id = 2;
  tag.camera_tag = testing::tagInFrontOfCamera(1.5);
  const cv::Mat full = frameWithTag(tag);
  const cv::Mat roi = full(cv::Rect(100, 60, 440, 360));
  const DetectionResult r = det.detect(roi);
  ASSERT_EQ(r.tags.size(), 1u);
  EXPECT_EQ(r.tags[0].id, 2);
}

TEST(TagDetector, MovedDetectorStillWorks) {
  TagDetector a;
  TagDetector b(std::move(a));
  TagPlacement tag;
  tag.id = 4;
  tag.camera_tag = testing::tagInFrontOfCamera(2.0);
  EXPECT_EQ(b.detect(frameWithTag(tag)).tags.size(), 1u);
  TagDetector c(TagDetectorConfig{.family = "tag25h9"});
  c = std::move(b);
  EXPECT_EQ(c.detect(frameWithTag(tag)).tags.size(), 1u);
}

}  // namespace
}  // namespace slider::perception
