#pragma once
// A binary log of map/update samples and odometry from a recorded flight (written by
// slider_record, read by the frontier / vptopo / planner benchmarks and the fixture tests), so
// that the benches rebuild the exact grid replica the stack's consumers held (GridReplica fed
// with the same updates) and the robot state at every replan. Header only: the recorder
// (components/ground_station/node) and the benches include it without a library.
//
// Layout (little-endian, as written by x86-64 / aarch64 hosts):
//   file header: char magic[8] = "SLDRMOD1", uint32 version = 1, uint32 reserved = 0
//   record:      uint32 kind, then
//     kind 0x5550414D ("MAPU"): int64 stamp_ns, uint32 seq, uint32 keyframe (0|1),
//                  double resolution_m, int32 window_size_i[3], int32 window_center_i[3],
//                  double inflation_radius_m, uint32 n_added, uint32 n_removed (cells),
//                  int32 added[3 * n_added], int32 removed[3 * n_removed]   (global indices)
//     kind 0x4D4F444F ("ODOM"): int64 stamp_ns, uint32 seq, uint32 reserved = 0,
//                  double pose[7] (px py pz qw qx qy qz), double velocity_w[3],
//                  double angular_velocity_b[3]
// The reader throws MapOdomLogError("<path>: ... at byte N") on a bad magic, an unknown
// version or record kind, a truncated record, a non-finite value or an absurd cell count; a
// clean end of file (at a record boundary) ends the stream.
#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <stdexcept>
#include <string>
#include <variant>

#include "slider/core/map_update.h"
#include "slider/core/sensor.h"

namespace slider::bench {

class MapOdomLogError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

namespace map_odom_log {
inline constexpr char kMagic[8] = {'S', 'L', 'D', 'R', 'M', 'O', 'D', '1'};
inline constexpr std::uint32_t kVersion = 1;
inline constexpr std::uint32_t kMapKind = 0x5550414D;   // "MAPU"
inline constexpr std::uint32_t kOdomKind = 0x4D4F444F;  // "ODOM"
inline constexpr std::uint32_t kMaxCells = 50'000'000;
}  // namespace map_odom_log

class MapOdomLogWriter {
 public:
  explicit MapOdomLogWriter(const std::string& path) : out_(path, std::ios::binary | std::ios::trunc), path_(path) {
    if (!out_) throw MapOdomLogError("map/odom log: cannot open '" + path + "' for writing: " + std::strerror(errno));
    const std::uint32_t hdr[2] = {map_odom_log::kVersion, 0};
    out_.write(map_odom_log::kMagic, sizeof map_odom_log::kMagic);
    put(hdr, sizeof hdr);
    check();
  }
  void write(const core::MapUpdate& u) {
    if (u.occupied_added.size() % 3 != 0 || u.occupied_removed.size() % 3 != 0)
      throw MapOdomLogError("map/odom log: map update index arrays are not a multiple of 3");
    const std::uint32_t kind = map_odom_log::kMapKind, key = u.keyframe ? 1u : 0u;
    const auto n_add = static_cast<std::uint32_t>(u.occupied_added.size() / 3);
    const auto n_rem = static_cast<std::uint32_t>(u.occupied_removed.size() / 3);
    const std::int32_t size[3] = {u.window_size_i.x(), u.window_size_i.y(), u.window_size_i.z()};
    const std::int32_t center[3] = {u.window_center_i.x(), u.window_center_i.y(), u.window_center_i.z()};
    put(&kind, 4);
    put(&u.stamp_ns, 8);
    put(&u.seq, 4);
    put(&key, 4);
    put(&u.resolution_m, 8);
    put(size, sizeof size);
    put(center, sizeof center);
    put(&u.inflation_radius_m, 8);
    put(&n_add, 4);
    put(&n_rem, 4);
    put(u.occupied_added.data(), u.occupied_added.size() * sizeof(std::int32_t));
    put(u.occupied_removed.data(), u.occupied_removed.size() * sizeof(std::int32_t));
    check();
    ++map_records_;
  }
  void write(const core::Odometry& o) {
    const std::uint32_t kind = map_odom_log::kOdomKind, reserved = 0;
    const double pose[7] = {o.pose_w.position.x(),    o.pose_w.position.y(),    o.pose_w.position.z(), o.pose_w.orientation.w(),
                            o.pose_w.orientation.x(), o.pose_w.orientation.y(), o.pose_w.orientation.z()};
    const double v[3] = {o.velocity_w.x(), o.velocity_w.y(), o.velocity_w.z()};
    const double w[3] = {o.angular_velocity_b.x(), o.angular_velocity_b.y(), o.angular_velocity_b.z()};
    put(&kind, 4);
    put(&o.stamp_ns, 8);
    put(&o.seq, 4);
    put(&reserved, 4);
    put(pose, sizeof pose);
    put(v, sizeof v);
    put(w, sizeof w);
    check();
    ++odom_records_;
  }
  void close() {
    out_.flush();
    check();
    out_.close();
    if (out_.fail()) throw MapOdomLogError("map/odom log: closing '" + path_ + "' failed");
  }
  [[nodiscard]] std::uint64_t mapRecords() const { return map_records_; }
  [[nodiscard]] std::uint64_t odomRecords() const { return odom_records_; }

 private:
  void put(const void* p, std::size_t n) { out_.write(static_cast<const char*>(p), static_cast<std::streamsize>(n)); }
  void check() {
    if (!out_) throw MapOdomLogError("map/odom log: write failed on '" + path_ + "': " + std::strerror(errno));
  }
  std::ofstream out_;
  std::string path_;
  std::uint64_t map_records_ = 0, odom_records_ = 0;
};

class MapOdomLogReader {
 public:
  using Record = std::variant<core::MapUpdate, core::Odometry>;

  explicit MapOdomLogReader(const std::string& path) : in_(path, std::ios::binary), path_(path) {
    if (!in_) throw MapOdomLogError("map/odom log: cannot open '" + path + "'");
    char magic[8] = {};
    std::uint32_t hdr[2] = {};
    in_.read(magic, 8);
    in_.read(reinterpret_cast<char*>(hdr), sizeof hdr);
    if (in_.gcount() != sizeof hdr || std::memcmp(magic, map_odom_log::kMagic, 8) != 0)
      throw MapOdomLogError("map/odom log: '" + path + "' is not a map/odom log (bad magic or short header)");
    if (hdr[0] != map_odom_log::kVersion)
      throw MapOdomLogError("map/odom log: '" + path + "' has unsupported version " + std::to_string(hdr[0]));
    offset_ = 16;
  }

  // Next record; false at a clean end of file. Throws MapOdomLogError on anything malformed.
  bool next(Record& rec) {
    std::uint32_t kind = 0;
    in_.read(reinterpret_cast<char*>(&kind), 4);
    if (in_.gcount() == 0 && in_.eof()) return false;
    if (in_.gcount() != 4) fail("truncated record kind");
    offset_ += 4;
    if (kind == map_odom_log::kMapKind) {
      core::MapUpdate u;
      std::uint32_t key = 0, n_add = 0, n_rem = 0;
      std::int32_t size[3], center[3];
      get(&u.stamp_ns, 8, "map stamp");
      get(&u.seq, 4, "map seq");
      get(&key, 4, "map keyframe flag");
      get(&u.resolution_m, 8, "map resolution");
      get(size, sizeof size, "map window size");
      get(center, sizeof center, "map window centre");
      get(&u.inflation_radius_m, 8, "map inflation radius");
      get(&n_add, 4, "map added count");
      get(&n_rem, 4, "map removed count");
      if (key > 1) fail("keyframe flag is " + std::to_string(key) + " (expected 0 or 1)");
      if (!std::isfinite(u.resolution_m) || !(u.resolution_m > 0) || !std::isfinite(u.inflation_radius_m))
        fail("non-finite or non-positive resolution / inflation");
      if (n_add > map_odom_log::kMaxCells || n_rem > map_odom_log::kMaxCells)
        fail("implausible cell count " + std::to_string(std::max(n_add, n_rem)));
      u.keyframe = key == 1;
      u.window_size_i = core::Vec3i(size[0], size[1], size[2]);
      u.window_center_i = core::Vec3i(center[0], center[1], center[2]);
      u.occupied_added.resize(3 * static_cast<std::size_t>(n_add));
      u.occupied_removed.resize(3 * static_cast<std::size_t>(n_rem));
      get(u.occupied_added.data(), u.occupied_added.size() * 4, "map added cells");
      get(u.occupied_removed.data(), u.occupied_removed.size() * 4, "map removed cells");
      ++map_records_;
      rec = std::move(u);
      return true;
    }
    if (kind == map_odom_log::kOdomKind) {
      core::Odometry o;
      std::uint32_t reserved = 0;
      double pose[7], v[3], w[3];
      get(&o.stamp_ns, 8, "odom stamp");
      get(&o.seq, 4, "odom seq");
      get(&reserved, 4, "odom reserved");
      get(pose, sizeof pose, "odom pose");
      get(v, sizeof v, "odom velocity");
      get(w, sizeof w, "odom angular velocity");
      for (double x : pose) if (!std::isfinite(x)) fail("non-finite odometry pose");
      for (int i = 0; i < 3; ++i) if (!std::isfinite(v[i]) || !std::isfinite(w[i])) fail("non-finite odometry velocity");
      o.pose_w.position = core::Vec3(pose[0], pose[1], pose[2]);
      o.pose_w.orientation = core::Quat(pose[3], pose[4], pose[5], pose[6]);
      const double n = o.pose_w.orientation.norm();
      if (n < 0.5 || n > 1.5) fail("odometry quaternion norm " + std::to_string(n));
      o.pose_w.orientation.normalize();
      o.velocity_w = core::Vec3(v[0], v[1], v[2]);
      o.angular_velocity_b = core::Vec3(w[0], w[1], w[2]);
      ++odom_records_;
      rec = std::move(o);
      return true;
    }
    offset_ -= 4;
    fail("unknown record kind 0x" + hex(kind));
  }
  [[nodiscard]] std::uint64_t mapRecords() const { return map_records_; }
  [[nodiscard]] std::uint64_t odomRecords() const { return odom_records_; }

 private:
  static std::string hex(std::uint32_t v) {
    char b[16];
    std::snprintf(b, sizeof b, "%08x", v);
    return b;
  }
  [[noreturn]] void fail(const std::string& what) const {
    throw MapOdomLogError("map/odom log: '" + path_ + "': " + what + " at byte " + std::to_string(offset_));
  }
  void get(void* dst, std::size_t n, const char* what) {
    in_.read(static_cast<char*>(dst), static_cast<std::streamsize>(n));
    if (static_cast<std::size_t>(in_.gcount()) != n) fail(std::string("truncated record (") + what + ")");
    offset_ += n;
  }
  std::ifstream in_;
  std::string path_;
  std::uint64_t offset_ = 0, map_records_ = 0, odom_records_ = 0;
};

}  // namespace slider::bench
