#include <gtest/gtest.h>

#include <cmath>

extern "C" {
#include <apriltag/apriltag.h>
#include <apriltag/common/image_u8.h>
#include <apriltag/tag36h11.h>
}

#include "slider/sim/camera.h"
#include "test_worlds.h"

using namespace slider::sim;
using slider::core::Pose;

namespace {

struct Detection {
  int id;
  double cx, cy;
  double margin;
};

std::vector<Detection> detect(const slider::core::CameraImage& img, float decimate) {
  apriltag_family_t* tf = tag36h11_create();
  apriltag_detector_t* td = apriltag_detector_create();
  apriltag_detector_add_family(td, tf);
  td->quad_decimate = decimate;
  td->nthreads = 1;
  image_u8_t im{static_cast<int32_t>(img.width), static_cast<int32_t>(img.height), static_cast<int32_t>(img.width),
                const_cast<uint8_t*>(img.data.data())};
  zarray_t* dets = apriltag_detector_detect(td, &im);
  std::vector<Detection> out;
  for (int i = 0; i < zarray_size(dets); ++i) {
    apriltag_detection_t* d;
    zarray_get(dets, i, &d);
    out.push_back({d->id, d->c[0], d->c[1], d->decision_margin});
  }
  apriltag_detections_destroy(dets);
  apriltag_detector_destroy(td);
  tag36h11_destroy(tf);
  return out;
}

// A wall at x = 10 with a tag (id) on it at (9.99, 10, 2), facing -x.
World wallWorld() {
  World w = test::boxWorld(20, 20, 4);
  w.grid.fillBox(Vec3(10.0, 0, 0), Vec3(10.4, 20, 4));
  return w;
}

}  // namespace

class TagAtDistance : public ::testing::TestWithParam<std::tuple<double, float>> {};

TEST_P(TagAtDistance, DetectedWithRightId) {
  const auto [dist, decimate] = GetParam();
  const World w = wallWorld();
  const std::vector<Target> targets = {{137, Vec3(10.0 - 0.01, 10.0, 2.0), Vec3(-1, 0, 0)},
                                       {42, Vec3(10.0 - 0.01, 13.5, 2.0), Vec3(-1, 0, 0)}};
  const CameraRig rig{CameraConfig{}};
  const Pose body = Pose::fromYaw(Vec3(10.0 - dist, 10.0, 2.0), 0.0);
  const auto img = rig.renderFace(w.grid, targets, body, 0, 5, 3);
  ASSERT_EQ(img.data.size(), static_cast<std::size_t>(img.width) * img.height);
  EXPECT_EQ(img.stamp_ns, 5);
  const auto dets = detect(img, decimate);
  bool found = false;
  for (const auto& d : dets) {
    EXPECT_TRUE(d.id == 137 || d.id == 42) << "spurious id " << d.id;
    if (d.id == 137) {
      found = true;
      // Tag centre projects to the principal point.
      EXPECT_NEAR(d.cx, img.intrinsics.cx, 3.0);
      EXPECT_NEAR(d.cy, img.intrinsics.cy, 3.0);
    }
  }
  EXPECT_TRUE(found) << "tag 137 not detected at " << dist << " m, decimate " << decimate;
}

INSTANTIATE_TEST_SUITE_P(Camera, TagAtDistance,
                         ::testing::Values(std::make_tuple(2.0, 1.0f), std::make_tuple(2.0, 2.0f),
                                           std::make_tuple(5.0, 1.0f), std::make_tuple(5.0, 2.0f)));

TEST(Camera, TagBehindTheCameraOrOccludedIsNotDrawn) {
  World w = wallWorld();
  w.grid.fillBox(Vec3(7.0, 9.0, 0), Vec3(7.3, 11.0, 4));  // occluder between camera and tag
  const std::vector<Target> targets = {{137, Vec3(9.99, 10.0, 2.0), Vec3(-1, 0, 0)}};
  const CameraRig rig{CameraConfig{}};
  EXPECT_TRUE(detect(rig.renderFace(w.grid, targets, Pose::fromYaw(Vec3(5.0, 10.0, 2.0), 0.0), 0), 1.0f).empty());
  // The face looking away (face 2 looks along -x) sees no tag either.
  const World open = wallWorld();
  EXPECT_TRUE(detect(rig.renderFace(open.grid, targets, Pose::fromYaw(Vec3(7.0, 10.0, 2.0), 0.0), 2), 1.0f).empty());
  // Face 2 of a body yawed by pi looks along +x: detected there.
  const auto dets = detect(rig.renderFace(open.grid, targets, Pose::fromYaw(Vec3(7.0, 10.0, 2.0), M_PI), 2), 1.0f);
  ASSERT_EQ(dets.size(), 1u);
  EXPECT_EQ(dets[0].id, 137);
}

// The image does not depend on the thread count (block rows are shaded independently), so a
// lockstep run gives the same images with any `sim.camera.threads`.
TEST(Camera, ImageIsTheSameWithAnyThreadCount) {
  const World w = wallWorld();
  const std::vector<Target> targets = {{137, Vec3(9.99, 10.0, 2.0), Vec3(-1, 0, 0)}};
  CameraConfig one;
  one.threads = 1;
  CameraConfig three = one;
  three.threads = 3;
  const CameraRig a{one}, b{three};
  const Pose body = Pose::fromYaw(Vec3(6.5, 9.0, 1.7), 0.3);
  for (int face = 0; face < 2; ++face) {
    const auto ia = a.renderFace(w.grid, targets, body, face, 7, 2);
    const auto ib = b.renderFace(w.grid, targets, body, face, 7, 2);
    EXPECT_EQ(ia.data, ib.data) << "face " << face;
    std::size_t bright = 0;
    for (const std::uint8_t v : ia.data) bright += v > 200 ? 1 : 0;
    if (face == 0) {
      EXPECT_GT(bright, 100U) << "the tag is not in the image: the comparison proves little";
    }
  }
}

TEST(Camera, ExtrinsicsIntrinsicsAndShading) {
  const CameraRig rig{CameraConfig{}};
  EXPECT_EQ(rig.faceCount(), 4);
  EXPECT_DOUBLE_EQ(rig.intrinsics().fx, 320.0);
  EXPECT_DOUBLE_EQ(rig.intrinsics().cy, 540.0);
  // Optical axis (camera z) of face k in the body frame: yaw k*90 deg; y points down.
  for (int k = 0; k < 4; ++k) {
    const Pose e = rig.extrinsic(k);
    const Vec3 z = e.orientation * Vec3::UnitZ(), y = e.orientation * Vec3::UnitY(), x = e.orientation * Vec3::UnitX();
    EXPECT_TRUE(z.isApprox(Vec3(std::cos(k * M_PI / 2), std::sin(k * M_PI / 2), 0), 1e-9));
    EXPECT_TRUE(y.isApprox(Vec3(0, 0, -1), 1e-9));
    EXPECT_TRUE(x.isApprox(z.cross(Vec3(0, 0, 1)), 1e-9));  // right = forward x up
  }
  // Vertical coverage at the face edge reaches 50 deg.
  const double edge_el = std::atan(rig.intrinsics().cy / rig.intrinsics().fy * std::cos(M_PI / 4)) * 180 / M_PI;
  EXPECT_GE(edge_el, 50.0);
  // A cluttered scene renders with contrast (not a flat image).
  const World& f = test::forest();
  const auto img = rig.renderFace(f.grid, {}, f.start_pose_w, 0);
  double sum = 0, sum2 = 0;
  for (auto v : img.data) { sum += v; sum2 += static_cast<double>(v) * v; }
  const double n = static_cast<double>(img.data.size());
  EXPECT_GT(std::sqrt(sum2 / n - (sum / n) * (sum / n)), 10.0);
  EXPECT_THROW((void)rig.renderFace(f.grid, {}, f.start_pose_w, 4), std::out_of_range);
  EXPECT_THROW((void)rig.tagPattern(587), std::out_of_range);
}

TEST(Camera, ConfigValidation) {
  CameraConfig c;
  c.faces = 0;
  EXPECT_THROW(CameraRig{c}, std::invalid_argument);
  c = CameraConfig{};
  c.tag_edge_m = 0;
  EXPECT_THROW(c.validate(), std::invalid_argument);
  c = CameraConfig{};
  c.width = 8;
  EXPECT_THROW(c.validate(), std::invalid_argument);
}
