#include "slider/frontier/scan_log.h"

#include <cmath>
#include <cstring>

namespace slider::frontier {
namespace {

constexpr char kMagic[8] = {'S', 'L', 'D', 'R', 'S', 'C', 'N', '1'};
constexpr std::uint32_t kVersion = 1;
constexpr std::uint32_t kRecordMagic = 0x4E414353;

void poseToArray(const core::Pose& p, double a[7]) {
  a[0] = p.position.x(); a[1] = p.position.y(); a[2] = p.position.z();
  a[3] = p.orientation.w(); a[4] = p.orientation.x(); a[5] = p.orientation.y(); a[6] = p.orientation.z();
}
bool arrayToPose(const double a[7], core::Pose& p) {
  for (int i = 0; i < 7; ++i) if (!std::isfinite(a[i])) return false;
  p.position = core::Vec3(a[0], a[1], a[2]);
  p.orientation = core::Quat(a[3], a[4], a[5], a[6]);
  const double n = p.orientation.norm();
  if (n < 0.5 || n > 1.5) return false;
  p.orientation.normalize();
  return true;
}

}  // namespace

ScanLogWriter::ScanLogWriter(const std::string& path) : out_(path, std::ios::binary | std::ios::trunc), path_(path) {
  if (!out_) throw ScanLogError("scan log: cannot open '" + path + "' for writing");
  const std::uint32_t hdr[2] = {kVersion, 0};
  out_.write(kMagic, sizeof kMagic);
  out_.write(reinterpret_cast<const char*>(hdr), sizeof hdr);
  if (!out_) throw ScanLogError("scan log: write failed on '" + path + "'");
}

void ScanLogWriter::write(const ScanRecord& rec) {
  if (rec.scan.xyz_w.size() % 3 != 0) throw ScanLogError("scan log: xyz_w length is not a multiple of 3");
  if (rec.scan.size() > ScanLogReader::kMaxPoints) throw ScanLogError("scan log: too many points in one scan");
  double sp[7], bp[7];
  poseToArray(rec.scan.sensor_pose_w, sp);
  poseToArray(rec.body_pose_w, bp);
  const std::uint32_t n = static_cast<std::uint32_t>(rec.scan.size());
  out_.write(reinterpret_cast<const char*>(&kRecordMagic), 4);
  out_.write(reinterpret_cast<const char*>(&rec.scan.stamp_ns), 8);
  out_.write(reinterpret_cast<const char*>(&rec.scan.seq), 4);
  out_.write(reinterpret_cast<const char*>(&rec.scan.max_range_m), 4);
  out_.write(reinterpret_cast<const char*>(sp), sizeof sp);
  out_.write(reinterpret_cast<const char*>(bp), sizeof bp);
  out_.write(reinterpret_cast<const char*>(&n), 4);
  out_.write(reinterpret_cast<const char*>(rec.scan.xyz_w.data()),
             static_cast<std::streamsize>(rec.scan.xyz_w.size() * sizeof(float)));
  if (!out_) throw ScanLogError("scan log: write failed on '" + path_ + "'");
  ++records_;
}

void ScanLogWriter::close() {
  out_.flush();
  out_.close();
  if (out_.fail()) throw ScanLogError("scan log: closing '" + path_ + "' failed");
}

ScanLogReader::ScanLogReader(const std::string& path) : in_(path, std::ios::binary), path_(path) {
  if (!in_) throw ScanLogError("scan log: cannot open '" + path + "'");
  char magic[8];
  std::uint32_t hdr[2];
  in_.read(magic, 8);
  in_.read(reinterpret_cast<char*>(hdr), sizeof hdr);
  if (in_.gcount() != sizeof hdr || std::memcmp(magic, kMagic, 8) != 0) {
    throw ScanLogError("scan log: '" + path + "' is not a scan log (bad magic or short header)");
  }
  if (hdr[0] != kVersion) {
    throw ScanLogError("scan log: '" + path + "' has unsupported version " + std::to_string(hdr[0]));
  }
  offset_ = 16;
}

void ScanLogReader::readBytes(void* dst, std::size_t n, const char* what) {
  in_.read(static_cast<char*>(dst), static_cast<std::streamsize>(n));
  if (static_cast<std::size_t>(in_.gcount()) != n) {
    throw ScanLogError("scan log: '" + path_ + "' truncated in record " + std::to_string(records_) + " (" + what +
                       ") at byte " + std::to_string(offset_));
  }
  offset_ += n;
}

bool ScanLogReader::next(ScanRecord& rec) {
  std::uint32_t magic = 0;
  in_.read(reinterpret_cast<char*>(&magic), 4);
  if (in_.gcount() == 0 && in_.eof()) return false;
  if (in_.gcount() != 4) {
    throw ScanLogError("scan log: '" + path_ + "' truncated at byte " + std::to_string(offset_));
  }
  if (magic != kRecordMagic) {
    throw ScanLogError("scan log: '" + path_ + "' corrupt: bad record marker at byte " + std::to_string(offset_));
  }
  offset_ += 4;
  double sp[7], bp[7];
  std::uint32_t n = 0;
  readBytes(&rec.scan.stamp_ns, 8, "stamp");
  readBytes(&rec.scan.seq, 4, "seq");
  readBytes(&rec.scan.max_range_m, 4, "max_range");
  readBytes(sp, sizeof sp, "sensor pose");
  readBytes(bp, sizeof bp, "body pose");
  readBytes(&n, 4, "point count");
  if (n > kMaxPoints) {
    throw ScanLogError("scan log: '" + path_ + "' corrupt: record " + std::to_string(records_) + " claims " +
                       std::to_string(n) + " points");
  }
  if (!arrayToPose(sp, rec.scan.sensor_pose_w) || !arrayToPose(bp, rec.body_pose_w)) {
    throw ScanLogError("scan log: '" + path_ + "' corrupt: non-finite or non-unit pose in record " +
                       std::to_string(records_));
  }
  rec.scan.xyz_w.resize(3 * static_cast<std::size_t>(n));
  readBytes(rec.scan.xyz_w.data(), rec.scan.xyz_w.size() * sizeof(float), "points");
  ++records_;
  return true;
}

}  // namespace slider::frontier
