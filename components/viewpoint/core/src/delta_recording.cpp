#include "slider/viewpoint/delta_recording.h"

#include <charconv>
#include <fstream>
#include <istream>
#include <ostream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <type_traits>

namespace slider::viewpoint {
namespace {

constexpr const char* kMagic = "SLIDER_FC_RECORDING";

class LineReader {
 public:
  LineReader(std::istream& is, std::string source) : is_(is), source_(std::move(source)) {}
  // Next non-empty, non-comment line; false at end of input.
  bool next(std::istringstream& out, std::string& keyword) {
    std::string line;
    while (std::getline(is_, line)) {
      ++line_no_;
      const auto first = line.find_first_not_of(" \t\r");
      if (first == std::string::npos || line[first] == '#') continue;
      out.clear();
      out.str(line);
      out >> keyword;
      return true;
    }
    return false;
  }
  [[noreturn]] void fail(const std::string& what) const {
    throw std::runtime_error(source_ + ":" + std::to_string(line_no_) + ": " + what);
  }
  template <class T>
  T get(std::istringstream& ss, const char* field) const {
    T v{};
    if (!(ss >> v)) fail(std::string("missing or bad value for ") + field);
    return v;
  }
  core::Vec3 vec(std::istringstream& ss, const char* field) const {
    const double x = get<double>(ss, field), y = get<double>(ss, field), z = get<double>(ss, field);
    return {x, y, z};
  }
  void expectEnd(std::istringstream& ss) const {
    std::string extra;
    if (ss >> extra) fail("unexpected trailing token '" + extra + "'");
  }

 private:
  std::istream& is_;
  std::string source_;
  std::size_t line_no_ = 0;
};

}  // namespace

namespace {

// The text of a recording, built in one buffer: numbers by std::to_chars, the shortest text
// that reads back to the same value (a garage checkpoint of 1876 clusters took 0.88 s through
// an ostream at 17 / 9 digits).
class TextOut {
 public:
  TextOut& operator<<(const char* s) {
    buf_ += s;
    return *this;
  }
  TextOut& operator<<(const std::string& s) {
    buf_ += s;
    return *this;
  }
  template <class T>
    requires std::is_arithmetic_v<T>
  TextOut& operator<<(T v) {
    char tmp[64];
    const auto r = std::to_chars(tmp, tmp + sizeof tmp, v);
    buf_.append(tmp, r.ptr);
    return *this;
  }
  TextOut& operator<<(const core::Vec3& v) { return *this << v.x() << " " << v.y() << " " << v.z(); }
  [[nodiscard]] const std::string& text() const { return buf_; }

 private:
  std::string buf_;
};

}  // namespace

void writeRecording(const DeltaRecording& rec, std::ostream& os) {
  TextOut out;
  out << kMagic << " 1\n";
  out << "scene " << (rec.scene.empty() ? std::string("unnamed") : rec.scene) << "\n";
  if (!rec.world_w.empty()) out << "world " << rec.world_w.min << " " << rec.world_w.max << "\n";
  for (const auto& b : rec.boxes) out << "box " << b.min_w << " " << b.max_w << "\n";
  for (const auto& c : rec.cylinders) out << "cylinder " << c.cx << " " << c.cy << " " << c.radius << " " << c.z0 << " " << c.z1 << "\n";
  for (const auto& s : rec.steps) {
    const auto& d = s.delta;
    out << "step " << d.stamp_ns << " " << d.seq << " " << d.version << " " << (d.full_state ? 1 : 0) << " " << s.robot_w
        << " " << d.changed.size() << " " << d.removed.size() << " " << d.total_clusters << "\n";
    for (const auto& fc : d.changed) {
      const bool has_normals = fc.normals_w.size() == fc.voxels_w.size();
      out << "fc " << fc.id << " " << static_cast<int>(fc.type) << " " << fc.centroid_w << " " << fc.normal_w << " "
          << fc.box_w.min << " " << fc.box_w.max << " " << fc.size() << " " << (has_normals ? 1 : 0) << "\nv";
      for (std::size_t i = 0; i < fc.size(); ++i) {
        out << " " << fc.voxels_w[3 * i] << " " << fc.voxels_w[3 * i + 1] << " " << fc.voxels_w[3 * i + 2];
        if (has_normals) out << " " << fc.normals_w[3 * i] << " " << fc.normals_w[3 * i + 1] << " " << fc.normals_w[3 * i + 2];
      }
      out << "\n";
    }
    out << "removed";
    for (std::uint32_t id : d.removed) out << " " << id;
    out << "\n";
  }
  out << "end\n";
  os.write(out.text().data(), static_cast<std::streamsize>(out.text().size()));
}

DeltaRecording readRecording(std::istream& is, const std::string& source_name) {
  LineReader r(is, source_name);
  DeltaRecording rec;
  std::istringstream ss;
  std::string kw;
  if (!r.next(ss, kw)) r.fail("empty input");
  if (kw != kMagic) r.fail(std::string("not a recording (expected '") + kMagic + "')");
  if (r.get<int>(ss, "format version") != 1) r.fail("unsupported format version");
  bool ended = false;
  while (r.next(ss, kw)) {
    if (kw == "scene") {
      rec.scene = r.get<std::string>(ss, "scene name");
    } else if (kw == "world") {
      rec.world_w.min = r.vec(ss, "world min");
      rec.world_w.max = r.vec(ss, "world max");
    } else if (kw == "box") {
      RecordedBox b;
      b.min_w = r.vec(ss, "box min");
      b.max_w = r.vec(ss, "box max");
      rec.boxes.push_back(b);
    } else if (kw == "cylinder") {
      RecordedCylinder c;
      c.cx = r.get<double>(ss, "cylinder cx");
      c.cy = r.get<double>(ss, "cylinder cy");
      c.radius = r.get<double>(ss, "cylinder radius");
      c.z0 = r.get<double>(ss, "cylinder z0");
      c.z1 = r.get<double>(ss, "cylinder z1");
      rec.cylinders.push_back(c);
    } else if (kw == "step") {
      RecordedStep s;
      auto& d = s.delta;
      d.stamp_ns = r.get<std::int64_t>(ss, "stamp_ns");
      d.seq = r.get<std::uint32_t>(ss, "seq");
      d.version = r.get<std::uint64_t>(ss, "version");
      d.full_state = r.get<int>(ss, "full_state") != 0;
      s.robot_w = r.vec(ss, "robot position");
      const auto n_changed = r.get<std::size_t>(ss, "n_changed");
      const auto n_removed = r.get<std::size_t>(ss, "n_removed");
      d.total_clusters = r.get<std::uint32_t>(ss, "total_clusters");
      r.expectEnd(ss);
      if (n_changed > 10'000'000 || n_removed > 10'000'000) r.fail("implausible cluster count");
      for (std::size_t i = 0; i < n_changed; ++i) {
        if (!r.next(ss, kw) || kw != "fc") r.fail("expected 'fc' line " + std::to_string(i + 1) + " of " + std::to_string(n_changed));
        core::FrontierCluster fc;
        fc.id = r.get<std::uint32_t>(ss, "fc id");
        const int type = r.get<int>(ss, "fc type");
        if (type != 0 && type != 1) r.fail("fc type must be 0 or 1");
        fc.type = static_cast<core::FrontierType>(type);
        fc.centroid_w = r.vec(ss, "fc centroid");
        fc.normal_w = r.vec(ss, "fc normal");
        fc.box_w.min = r.vec(ss, "fc box min");
        fc.box_w.max = r.vec(ss, "fc box max");
        const auto n_vox = r.get<std::size_t>(ss, "n_voxels");
        const bool has_normals = r.get<int>(ss, "has_normals") != 0;
        if (n_vox > 100'000'000) r.fail("implausible voxel count");
        if (!r.next(ss, kw) || kw != "v") r.fail("expected 'v' line after fc " + std::to_string(fc.id));
        fc.voxels_w.reserve(3 * n_vox);
        for (std::size_t k = 0; k < n_vox; ++k) {
          for (int a = 0; a < 3; ++a) fc.voxels_w.push_back(r.get<float>(ss, "voxel coordinate"));
          if (has_normals)
            for (int a = 0; a < 3; ++a) fc.normals_w.push_back(r.get<float>(ss, "voxel normal"));
        }
        r.expectEnd(ss);
        d.changed.push_back(std::move(fc));
      }
      if (!r.next(ss, kw) || kw != "removed") r.fail("expected 'removed' line");
      for (std::size_t i = 0; i < n_removed; ++i) d.removed.push_back(r.get<std::uint32_t>(ss, "removed id"));
      r.expectEnd(ss);
      rec.steps.push_back(std::move(s));
    } else if (kw == "end") {
      ended = true;
      break;
    } else {
      r.fail("unknown record '" + kw + "'");
    }
  }
  if (!ended) r.fail("truncated recording (no 'end' line)");
  return rec;
}

void saveRecording(const DeltaRecording& rec, const std::string& path) {
  std::ofstream os(path);
  if (!os) throw std::runtime_error("cannot write recording " + path);
  writeRecording(rec, os);
  if (!os) throw std::runtime_error("write failed for recording " + path);
}

DeltaRecording loadRecording(const std::string& path) {
  std::ifstream is(path);
  if (!is) throw std::runtime_error("cannot open recording " + path);
  return readRecording(is, path);
}

}  // namespace slider::viewpoint
