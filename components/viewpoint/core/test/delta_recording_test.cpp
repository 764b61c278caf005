#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <sstream>

#include "fc_fixtures.h"
#include "slider/viewpoint/delta_recording.h"

namespace slider::viewpoint {
namespace {

DeltaRecording sample() {
  DeltaRecording rec;
  rec.scene = "street";
  rec.world_w.extend(core::Vec3(-1, -2, 0));
  rec.world_w.extend(core::Vec3(10, 20, 4));
  rec.boxes.push_back({core::Vec3(0, 0, 0), core::Vec3(1, 2, 3)});
  rec.cylinders.push_back({4.5, 5.5, 0.25, 0, 4});
  RecordedStep s;
  s.robot_w = core::Vec3(1.5, 2.25, 1.5);
  s.delta.stamp_ns = 123456789;
  s.delta.seq = 7;
  s.delta.version = 9;
  s.delta.changed.push_back(testing::wallPatch(3, 0, 5.05, 0, 1, 1, 2, -1));
  s.delta.changed.push_back(testing::wallPatch(4, 1, 2.05, 0, 1, 1, 2, 1));
  s.delta.changed.back().normals_w.clear();  // normals are optional
  s.delta.removed = {1, 2};
  s.delta.total_clusters = 2;
  rec.steps.push_back(s);
  RecordedStep e;
  e.delta.full_state = true;
  rec.steps.push_back(e);
  return rec;
}

TEST(DeltaRecording, RoundTrip) {
  const DeltaRecording rec = sample();
  std::stringstream ss;
  writeRecording(rec, ss);
  const DeltaRecording back = readRecording(ss, "mem");
  EXPECT_EQ(back.scene, rec.scene);
  EXPECT_EQ(back.world_w, rec.world_w);
  ASSERT_EQ(back.boxes.size(), 1u);
  EXPECT_EQ(back.boxes[0].max_w, rec.boxes[0].max_w);
  ASSERT_EQ(back.cylinders.size(), 1u);
  EXPECT_EQ(back.cylinders[0].radius, 0.25);
  ASSERT_EQ(back.steps.size(), 2u);
  EXPECT_EQ(back.steps[0].robot_w, rec.steps[0].robot_w);
  const auto& a = back.steps[0].delta;
  const auto& b = rec.steps[0].delta;
  ASSERT_EQ(a.changed.size(), b.changed.size());
  for (std::size_t i = 0; i < a.changed.size(); ++i) {
    EXPECT_EQ(a.changed[i].centroid_w, b.changed[i].centroid_w) << i;
    EXPECT_EQ(a.changed[i].normal_w, b.changed[i].normal_w) << i;
    EXPECT_EQ(a.changed[i].voxels_w, b.changed[i].voxels_w) << i;
    EXPECT_EQ(a.changed[i].normals_w, b.changed[i].normals_w) << i;
    EXPECT_EQ(a.changed[i].box_w, b.changed[i].box_w) << i;
  }
  EXPECT_EQ(a.removed, b.removed);
  EXPECT_EQ(a, b);
  EXPECT_EQ(back.steps[1].delta, rec.steps[1].delta);
}

void expectError(const std::string& text, const std::string& needle) {
  std::stringstream ss(text);
  try {
    (void)readRecording(ss, "rec.txt");
    ADD_FAILURE() << "no error for: " << text;
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("rec.txt:"), std::string::npos) << e.what();
  }
}

// Numbers are written as the shortest text that reads back to the same value: random doubles
// and floats over many magnitudes (and -0, the extremes) come back bit for bit.
TEST(DeltaRecording, NumbersRoundTripExactly) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> mant(-1.0, 1.0);
  std::uniform_int_distribution<int> expo(-30, 30);
  auto any = [&] { return std::ldexp(mant(rng), expo(rng)); };
  DeltaRecording rec;
  RecordedStep s;
  s.robot_w = core::Vec3(any(), -0.0, std::numeric_limits<double>::max());
  s.delta.stamp_ns = std::numeric_limits<std::int64_t>::max();
  for (std::uint32_t id = 1; id <= 20; ++id) {
    core::FrontierCluster fc;
    fc.id = id;
    fc.centroid_w = core::Vec3(any(), any(), any());
    fc.normal_w = core::Vec3(any(), std::numeric_limits<double>::min(), 0.1 + 0.2);
    fc.box_w.min = core::Vec3(any(), any(), any());
    fc.box_w.max = core::Vec3(any(), any(), any());
    for (int k = 0; k < 30; ++k) {
      fc.voxels_w.push_back(static_cast<float>(any()));
      fc.normals_w.push_back(static_cast<float>(any()));
    }
    fc.voxels_w.push_back(std::numeric_limits<float>::max());
    fc.voxels_w.push_back(std::numeric_limits<float>::denorm_min());
    fc.voxels_w.push_back(-0.0f);
    fc.normals_w.insert(fc.normals_w.end(), {0.1f, 0.2f, 0.3f});
    s.delta.changed.push_back(std::move(fc));
  }
  rec.steps.push_back(s);
  std::stringstream ss;
  writeRecording(rec, ss);
  const DeltaRecording back = readRecording(ss, "mem");
  ASSERT_EQ(back.steps.size(), 1u);
  EXPECT_EQ(back.steps[0].delta, rec.steps[0].delta);
  EXPECT_EQ(back.steps[0].robot_w, rec.steps[0].robot_w);
  EXPECT_TRUE(std::signbit(back.steps[0].robot_w.y()));
  EXPECT_TRUE(std::signbit(back.steps[0].delta.changed[0].voxels_w[32]));
}

TEST(DeltaRecording, ClearErrorsOnMalformedInput) {
  expectError("", "empty input");
  expectError("HELLO 1\n", "not a recording");
  expectError("SLIDER_FC_RECORDING 2\n", "unsupported format version");
  expectError("SLIDER_FC_RECORDING 1\nscene a\n", "truncated");
  expectError("SLIDER_FC_RECORDING 1\nbogus 1\nend\n", "unknown record 'bogus'");
  expectError("SLIDER_FC_RECORDING 1\nstep 0 0 0 0 1 2 x 0 0 0\nend\n", "robot position");
  expectError("SLIDER_FC_RECORDING 1\nstep 0 0 0 0 1 2 3 1 0 0\nremoved\nend\n", "expected 'fc' line");
  expectError("SLIDER_FC_RECORDING 1\nstep 0 0 0 0 1 2 3 1 0 0\nfc 1 0 0 0 0 1 0 0 0 0 0 1 1 1 2 0\nv 1 2 3\nremoved\nend\n",
              "voxel coordinate");
  expectError("SLIDER_FC_RECORDING 1\nstep 0 0 0 0 1 2 3 1 0 0\nfc 1 5 0 0 0 1 0 0 0 0 0 1 1 1 1 0\n", "fc type");
  // A line number is reported.
  expectError("SLIDER_FC_RECORDING 1\n# comment\nscene a\nbox 1 2\n", "rec.txt:4:");
}

}  // namespace
}  // namespace slider::viewpoint
