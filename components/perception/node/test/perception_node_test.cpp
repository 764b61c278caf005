// The real slider_perception process on a private DDS domain, fed odom and rendered camera
// images over DDS: it publishes the confirmed target with the right id and world position,
// drops a corrupt image, and stops cleanly on SIGINT.
#include <gtest/gtest.h>

#include <csignal>
#include <thread>

#include "bus.h"
#include "process.h"
#include "tag_renderer.h"

namespace slider::test {
namespace {

using namespace std::chrono_literals;
namespace pt = slider::perception::testing;

TEST(PerceptionNode, PublishesConfirmedTargetFromImagesAndOdom) {
  const std::string dir = tempDir("slider_perception");
  const std::uint32_t domain = randomDomain();
  // The rendered tags use the test renderer's default size; tell the detector (the shipped
  // config matches the simulator's tags instead).
  const std::string tag_size = "perception.detector.tag_size_m=" + std::to_string(pt::TagPlacement{}.tag_size_m);
  Process node = Process::spawn({"slider_perception", "--set", tag_size}, ddsEnv(domain), dir + "/perception.log");
  Bus bus(domain);
  auto& odom_w = bus.writer<msg::topics::Odom>();
  auto& image_w = bus.writer<msg::topics::CameraImages>();
  auto& got = bus.collect<msg::topics::TargetDetections>();
  ASSERT_TRUE(bus.spinUntil([&] { return odom_w.matchedReaders() > 0 && image_w.matchedReaders() > 0; }, 10s))
      << readFile(dir + "/perception.log");

  const core::PinholeIntrinsics k{320.0, 320.0, 319.5, 239.5};
  const core::Pose body_camera = pt::forwardCameraExtrinsic(core::Vec3(0.1, 0.0, 0.0));
  const core::Pose body_w = core::Pose::fromYaw(core::Vec3(2.0, 1.0, 1.5), 0.5);
  const core::Pose world_camera = body_w * body_camera;
  const core::Pose camera_tag = pt::tagInFrontOfCamera(3.0, 0.3, 0.0, core::Vec3(0.3, 0.0, 0.0));
  const core::Vec3 tag_w = world_camera.transform(camera_tag.position);

  const core::TimeNs t0 = 1'000'000'000;
  for (int i = 0; i < 4; ++i) {
    const core::TimeNs stamp = t0 + i * 100'000'000;
    // A corrupt image first (wrong data length): dropped, the node goes on.
    if (i == 1) {
      core::CameraImage bad = pt::toCameraImage(cv::Mat(480, 640, CV_8UC1, cv::Scalar(0)), k, stamp, body_camera, body_w);
      bad.data.resize(100);
      image_w.write(bad);
    }
    pt::TagPlacement tag;
    tag.id = 12;
    tag.camera_tag = camera_tag;
    cv::Mat img = pt::makeBackground(640, 480, pt::Background::kTextured, static_cast<std::uint32_t>(i + 1));
    pt::renderTag(img, k, tag);
    pt::addNoise(img, 2.0, static_cast<std::uint32_t>(i + 50));
    image_w.write(pt::toCameraImage(img, k, stamp, body_camera, body_w));  // before its odom: waits
    core::Odometry od;
    od.stamp_ns = stamp + 50'000'000;
    od.pose_w = body_w;
    if (i == 0) {
      core::Odometry first = od;
      first.stamp_ns = t0 - 50'000'000;
      odom_w.write(first);
    }
    odom_w.write(od);
    bus.spinFor(100ms);
  }
  ASSERT_TRUE(bus.spinUntil([&] { return !got.empty() && !got.back().targets.empty() &&
                                         got.back().targets[0].sightings >= 4; }, 15s))
      << readFile(dir + "/perception.log");
  const core::TargetList& list = got.back();
  ASSERT_EQ(list.targets.size(), 1u);
  EXPECT_EQ(list.targets[0].tag_id, 12);
  EXPECT_EQ(list.targets[0].family, "tag36h11");
  EXPECT_LT((list.targets[0].position_w - tag_w).norm(), 0.2);
  EXPECT_EQ(list.targets[0].first_seen_ns, t0);

  node.signal(SIGINT);
  EXPECT_EQ(node.wait(5s), 0) << readFile(dir + "/perception.log");
}

TEST(PerceptionNode, BadConfigIsOneLineAndExitTwo) {
  const std::string dir = tempDir("slider_perception_cfg");
  Process node = Process::spawn({"slider_perception", "--set", "perception.detector.family=tag99"},
                                ddsEnv(randomDomain()), dir + "/bad.log");
  EXPECT_EQ(node.wait(10s), 2);
  EXPECT_NE(readFile(dir + "/bad.log").find("family"), std::string::npos) << readFile(dir + "/bad.log");
}

}  // namespace
}  // namespace slider::test
