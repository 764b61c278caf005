#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "slider/frontier/scan_log.h"

namespace slider::frontier {
namespace {

std::string tmpPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("frontier_scanlog_" + std::to_string(::getpid()) + name)).string();
}

ScanRecord makeRecord(std::uint32_t seq, std::size_t n) {
  ScanRecord r;
  r.scan.stamp_ns = 1000 + seq;
  r.scan.seq = seq;
  r.scan.max_range_m = 13.0f;
  r.scan.sensor_pose_w = core::Pose::fromYaw(core::Vec3(1, 2, 3), 0.3 * seq);
  r.body_pose_w = core::Pose::fromYaw(core::Vec3(1, 2, 2.9), 0.3 * seq);
  for (std::size_t i = 0; i < 3 * n; ++i) r.scan.xyz_w.push_back(static_cast<float>(i) * 0.5f);
  return r;
}

TEST(ScanLog, RoundTrip) {
  const std::string path = tmpPath("rt.bin");
  {
    ScanLogWriter w(path);
    for (std::uint32_t s = 0; s < 3; ++s) w.write(makeRecord(s, 10 + s));
    w.close();
  }
  ScanLogReader r(path);
  ScanRecord rec;
  for (std::uint32_t s = 0; s < 3; ++s) {
    ASSERT_TRUE(r.next(rec));
    const ScanRecord ref = makeRecord(s, 10 + s);
    EXPECT_EQ(rec.scan.seq, s);
    EXPECT_EQ(rec.scan.stamp_ns, ref.scan.stamp_ns);
    EXPECT_EQ(rec.scan.xyz_w, ref.scan.xyz_w);
    EXPECT_TRUE(rec.scan.sensor_pose_w.position.isApprox(ref.scan.sensor_pose_w.position));
    EXPECT_NEAR(rec.body_pose_w.yaw(), ref.body_pose_w.yaw(), 1e-9);
  }
  EXPECT_FALSE(r.next(rec));
  EXPECT_EQ(r.records(), 3u);
  std::filesystem::remove(path);
}

TEST(ScanLog, TruncatedFileThrows) {
  const std::string path = tmpPath("trunc.bin");
  {
    ScanLogWriter w(path);
    w.write(makeRecord(0, 100));
    w.close();
  }
  std::filesystem::resize_file(path, std::filesystem::file_size(path) - 7);
  ScanLogReader r(path);
  ScanRecord rec;
  EXPECT_THROW(r.next(rec), ScanLogError);
  std::filesystem::remove(path);
}

TEST(ScanLog, BadMagicAndMissingFileThrow) {
  const std::string path = tmpPath("bad.bin");
  {
    std::ofstream f(path, std::ios::binary);
    f << "this is not a scan log at all";
  }
  EXPECT_THROW(ScanLogReader{path}, ScanLogError);
  EXPECT_THROW(ScanLogReader{tmpPath("does_not_exist.bin")}, ScanLogError);
  std::filesystem::remove(path);
}

TEST(ScanLog, CorruptRecordMarkerAndPointCountThrow) {
  const std::string path = tmpPath("corrupt.bin");
  {
    ScanLogWriter w(path);
    w.write(makeRecord(0, 4));
    w.write(makeRecord(1, 4));
    w.close();
  }
  {  // Overwrite the second record's point count with a huge value.
    std::fstream f(path, std::ios::binary | std::ios::in | std::ios::out);
    const std::size_t rec_size = 4 + 8 + 4 + 4 + 56 + 56 + 4 + 4 * 12;
    f.seekp(static_cast<std::streamoff>(16 + rec_size + 4 + 8 + 4 + 4 + 56 + 56));
    const std::uint32_t huge = 0xFFFFFFF0u;
    f.write(reinterpret_cast<const char*>(&huge), 4);
  }
  {
    ScanLogReader r(path);
    ScanRecord rec;
    EXPECT_TRUE(r.next(rec));
    EXPECT_THROW(r.next(rec), ScanLogError);
  }
  {  // Break the first record's marker.
    std::fstream f(path, std::ios::binary | std::ios::in | std::ios::out);
    f.seekp(16);
    f.write("XXXX", 4);
  }
  ScanLogReader r(path);
  ScanRecord rec;
  EXPECT_THROW(r.next(rec), ScanLogError);
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace slider::frontier
