#pragma once
// A simple binary log of LiDAR scans + body poses, so that a recorded simulator flight can be
// replayed through the frontier core (benchmarks, regression fixtures).
//
// Layout (little-endian, as written by x86-64 / aarch64 hosts):
//   file header:  char magic[8] = "SLDRSCN1", uint32 version = 1, uint32 reserved = 0
//   per record:   uint32 record_magic = 0x4E414353 ("SCAN"), int64 stamp_ns, uint32 seq,
//                 float max_range_m, double sensor_pose[7], double body_pose[7]
//                 (px py pz qw qx qy qz), uint32 num_points, float xyz[3 * num_points]
// A reader throws ScanLogError (with the byte offset) on a bad magic, an unknown version, a
// truncated record, a non-finite pose or an absurd point count; a clean end of file ends the
// stream.
#include <cstdint>
#include <fstream>
#include <stdexcept>
#include <string>

#include "slider/core/sensor.h"

namespace slider::frontier {

struct ScanRecord {
  core::LidarScan scan;   // world-frame points + sensor pose
  core::Pose body_pose_w; // odometry body pose at the scan stamp
};

class ScanLogError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class ScanLogWriter {
 public:
  explicit ScanLogWriter(const std::string& path);  // throws ScanLogError if it cannot open
  void write(const ScanRecord& rec);                 // throws ScanLogError on I/O failure
  void close();
  [[nodiscard]] std::uint64_t records() const { return records_; }

 private:
  std::ofstream out_;
  std::string path_;
  std::uint64_t records_ = 0;
};

class ScanLogReader {
 public:
  static constexpr std::uint32_t kMaxPoints = 10'000'000;
  explicit ScanLogReader(const std::string& path);  // throws ScanLogError (missing file, bad header)
  // Reads the next record. Returns false at a clean end of file; throws ScanLogError on a
  // corrupt or truncated record.
  bool next(ScanRecord& rec);
  [[nodiscard]] std::uint64_t records() const { return records_; }

 private:
  void readBytes(void* dst, std::size_t n, const char* what);
  std::ifstream in_;
  std::string path_;
  std::uint64_t offset_ = 0;
  std::uint64_t records_ = 0;
};

}  // namespace slider::frontier
