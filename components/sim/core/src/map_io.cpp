// PCD / PLY point-cloud readers (x y z only) and voxelisation into a World.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "slider/sim/world.h"

namespace slider::sim {
namespace {

[[noreturn]] void fail(const std::string& path, const std::string& what) {
  throw std::runtime_error("map file '" + path + "': " + what);
}

std::string readAll(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) fail(path, "cannot open");
  std::ostringstream ss;
  ss << f.rdbuf();
  std::string data = ss.str();
  if (data.empty()) fail(path, "file is empty");
  return data;
}

std::vector<std::string> split(const std::string& line) {
  std::istringstream is(line);
  std::vector<std::string> out;
  std::string tok;
  while (is >> tok) out.push_back(tok);
  return out;
}

// Reads one header line starting at pos; returns false at end of data.
bool nextLine(const std::string& data, std::size_t& pos, std::string& line) {
  if (pos >= data.size()) return false;
  std::size_t e = data.find('\n', pos);
  if (e == std::string::npos) e = data.size();
  line = data.substr(pos, e - pos);
  if (!line.empty() && line.back() == '\r') line.pop_back();
  pos = e + 1;
  return true;
}

long long parseCount(const std::string& path, const std::string& tok, const char* what) {
  try {
    std::size_t used = 0;
    const long long v = std::stoll(tok, &used);
    if (used != tok.size() || v < 0) throw std::invalid_argument(tok);
    return v;
  } catch (const std::exception&) {
    fail(path, std::string("bad ") + what + " '" + tok + "'");
  }
}

double parseNumber(const std::string& path, const char* s, char** end, std::size_t line_no) {
  const double v = std::strtod(s, end);
  if (*end == s) fail(path, "non-numeric value in data line " + std::to_string(line_no));
  return v;
}

void pushPoint(PointCloud& pc, double x, double y, double z) {
  if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z)) { ++pc.non_finite; return; }
  pc.xyz.push_back(static_cast<float>(x));
  pc.xyz.push_back(static_cast<float>(y));
  pc.xyz.push_back(static_cast<float>(z));
}

// Reads a scalar of the given type/size from raw bytes (little endian host).
double readScalar(const unsigned char* p, char type, int size) {
  switch (type) {
    case 'F':
      if (size == 4) { float f; std::memcpy(&f, p, 4); return f; }
      { double d; std::memcpy(&d, p, 8); return d; }
    case 'I':
      if (size == 1) return static_cast<std::int8_t>(p[0]);
      if (size == 2) { std::int16_t v; std::memcpy(&v, p, 2); return v; }
      if (size == 4) { std::int32_t v; std::memcpy(&v, p, 4); return v; }
      { std::int64_t v; std::memcpy(&v, p, 8); return static_cast<double>(v); }
    default:
      if (size == 1) return p[0];
      if (size == 2) { std::uint16_t v; std::memcpy(&v, p, 2); return v; }
      if (size == 4) { std::uint32_t v; std::memcpy(&v, p, 4); return v; }
      { std::uint64_t v; std::memcpy(&v, p, 8); return static_cast<double>(v); }
  }
}

}  // namespace

PointCloud loadPcd(const std::string& path) {
  const std::string data = readAll(path);
  std::size_t pos = 0;
  std::string line;
  std::vector<std::string> fields, types;
  std::vector<int> sizes, counts;
  long long width = -1, height = 1, points = -1;
  std::string encoding;
  bool saw_fields = false;
  while (nextLine(data, pos, line)) {
    if (line.empty() || line[0] == '#') continue;
    const auto tok = split(line);
    if (tok.empty()) continue;
    const std::string& key = tok[0];
    if (key == "VERSION") continue;
    if (key == "FIELDS") { fields.assign(tok.begin() + 1, tok.end()); saw_fields = true; }
    else if (key == "SIZE") { for (std::size_t i = 1; i < tok.size(); ++i) sizes.push_back(static_cast<int>(parseCount(path, tok[i], "SIZE"))); }
    else if (key == "TYPE") types.assign(tok.begin() + 1, tok.end());
    else if (key == "COUNT") { for (std::size_t i = 1; i < tok.size(); ++i) counts.push_back(static_cast<int>(parseCount(path, tok[i], "COUNT"))); }
    else if (key == "WIDTH" && tok.size() == 2) width = parseCount(path, tok[1], "WIDTH");
    else if (key == "HEIGHT" && tok.size() == 2) height = parseCount(path, tok[1], "HEIGHT");
    else if (key == "VIEWPOINT") continue;
    else if (key == "POINTS" && tok.size() == 2) points = parseCount(path, tok[1], "POINTS");
    else if (key == "DATA" && tok.size() == 2) { encoding = tok[1]; break; }
    else fail(path, "not a PCD file (unexpected header line '" + line.substr(0, 40) + "')");
  }
  if (!saw_fields) fail(path, "PCD header has no FIELDS line");
  if (encoding.empty()) fail(path, "PCD header has no DATA line (truncated header?)");
  if (counts.empty()) counts.assign(fields.size(), 1);
  if (sizes.size() != fields.size() || types.size() != fields.size() || counts.size() != fields.size())
    fail(path, "PCD header FIELDS/SIZE/TYPE/COUNT lengths differ");
  if (points < 0) points = width * height;
  if (width >= 0 && width * height != points) fail(path, "PCD header WIDTH*HEIGHT != POINTS");
  if (points == 0) fail(path, "point cloud is empty (POINTS 0)");
  int ix = -1, iy = -1, iz = -1, stride = 0, values_per_point = 0;
  std::vector<int> offset(fields.size()), value_index(fields.size());
  for (std::size_t i = 0; i < fields.size(); ++i) {
    if (types[i].size() != 1 || std::string("FIU").find(types[i][0]) == std::string::npos)
      fail(path, "PCD TYPE '" + types[i] + "' unknown");
    if (sizes[i] != 1 && sizes[i] != 2 && sizes[i] != 4 && sizes[i] != 8) fail(path, "PCD SIZE must be 1, 2, 4 or 8");
    offset[i] = stride;
    value_index[i] = values_per_point;
    stride += sizes[i] * counts[i];
    values_per_point += counts[i];
    const int idx = static_cast<int>(i);
    if (fields[i] == "x") ix = idx;
    if (fields[i] == "y") iy = idx;
    if (fields[i] == "z") iz = idx;
  }
  if (ix < 0 || iy < 0 || iz < 0) fail(path, "PCD has no x y z fields");
  for (int f : {ix, iy, iz})
    if (types[static_cast<std::size_t>(f)] != "F" || counts[static_cast<std::size_t>(f)] != 1)
      fail(path, "PCD x/y/z must be float (TYPE F, COUNT 1)");
  PointCloud pc;
  const auto n = static_cast<std::size_t>(points);
  pc.xyz.reserve(3 * std::min<std::size_t>(n, 50'000'000));
  if (encoding == "ascii") {
    std::size_t read = 0, line_no = 0;
    while (read < n && nextLine(data, pos, line)) {
      ++line_no;
      if (line.find_first_not_of(" \t") == std::string::npos) continue;
      std::vector<double> v;
      const char* s = line.c_str();
      char* end = nullptr;
      for (int k = 0; k < values_per_point; ++k) {
        v.push_back(parseNumber(path, s, &end, line_no));
        s = end;
      }
      pushPoint(pc, v[static_cast<std::size_t>(value_index[static_cast<std::size_t>(ix)])],
                v[static_cast<std::size_t>(value_index[static_cast<std::size_t>(iy)])],
                v[static_cast<std::size_t>(value_index[static_cast<std::size_t>(iz)])]);
      ++read;
    }
    if (read < n) fail(path, "truncated: header says " + std::to_string(n) + " points, found " + std::to_string(read));
  } else if (encoding == "binary") {
    const std::size_t need = n * static_cast<std::size_t>(stride);
    if (data.size() - std::min(pos, data.size()) < need)
      fail(path, "truncated: binary data needs " + std::to_string(need) + " bytes, file has " +
                     std::to_string(data.size() - std::min(pos, data.size())));
    const auto* base = reinterpret_cast<const unsigned char*>(data.data() + pos);
    for (std::size_t i = 0; i < n; ++i) {
      const unsigned char* p = base + i * static_cast<std::size_t>(stride);
      auto get = [&](int f) {
        const auto fi = static_cast<std::size_t>(f);
        return readScalar(p + offset[fi], 'F', sizes[fi]);
      };
      pushPoint(pc, get(ix), get(iy), get(iz));
    }
  } else if (encoding == "binary_compressed") {
    fail(path, "PCD DATA binary_compressed is not supported (save as binary or ascii)");
  } else {
    fail(path, "PCD DATA '" + encoding + "' unknown");
  }
  if (pc.size() == 0) fail(path, "no finite points");
  return pc;
}

PointCloud loadPly(const std::string& path) {
  const std::string data = readAll(path);
  std::size_t pos = 0;
  std::string line;
  if (!nextLine(data, pos, line) || line != "ply") fail(path, "not a PLY file (first line is not 'ply')");
  struct Prop { std::string name; char type; int size; bool list; };
  struct Element { std::string name; long long count; std::vector<Prop> props; };
  std::vector<Element> elements;
  std::string format;
  bool end_header = false;
  auto plyType = [&](const std::string& t, char& type, int& size) {
    if (t == "char" || t == "int8") { type = 'I'; size = 1; }
    else if (t == "uchar" || t == "uint8") { type = 'U'; size = 1; }
    else if (t == "short" || t == "int16") { type = 'I'; size = 2; }
    else if (t == "ushort" || t == "uint16") { type = 'U'; size = 2; }
    else if (t == "int" || t == "int32") { type = 'I'; size = 4; }
    else if (t == "uint" || t == "uint32") { type = 'U'; size = 4; }
    else if (t == "float" || t == "float32") { type = 'F'; size = 4; }
    else if (t == "double" || t == "float64") { type = 'F'; size = 8; }
    else fail(path, "PLY property type '" + t + "' unknown");
  };
  while (nextLine(data, pos, line)) {
    const auto tok = split(line);
    if (tok.empty()) continue;
    if (tok[0] == "format" && tok.size() >= 2) format = tok[1];
    else if (tok[0] == "comment" || tok[0] == "obj_info") continue;
    else if (tok[0] == "element" && tok.size() == 3) elements.push_back({tok[1], parseCount(path, tok[2], "element count"), {}});
    else if (tok[0] == "property" && tok.size() >= 3) {
      if (elements.empty()) fail(path, "PLY property before any element");
      Prop p{};
      if (tok[1] == "list") {
        if (tok.size() != 5) fail(path, "PLY bad list property");
        p.list = true;
        p.name = tok[4];
        plyType(tok[2], p.type, p.size);
      } else {
        p.name = tok[2];
        plyType(tok[1], p.type, p.size);
      }
      elements.back().props.push_back(p);
    } else if (tok[0] == "end_header") { end_header = true; break; }
    else fail(path, "PLY header line '" + line.substr(0, 40) + "' unknown");
  }
  if (!end_header) fail(path, "PLY header has no end_header (truncated header?)");
  if (format != "ascii" && format != "binary_little_endian")
    fail(path, "PLY format '" + format + "' not supported (ascii or binary_little_endian)");
  std::size_t vi = elements.size();
  for (std::size_t i = 0; i < elements.size(); ++i)
    if (elements[i].name == "vertex") { vi = i; break; }
  if (vi == elements.size()) fail(path, "PLY has no vertex element");
  const Element& ve = elements[vi];
  if (ve.count == 0) fail(path, "point cloud is empty (0 vertices)");
  int ix = -1, iy = -1, iz = -1;
  for (std::size_t k = 0; k < ve.props.size(); ++k) {
    if (ve.props[k].list) fail(path, "PLY vertex list properties are not supported");
    if (ve.props[k].name == "x") ix = static_cast<int>(k);
    if (ve.props[k].name == "y") iy = static_cast<int>(k);
    if (ve.props[k].name == "z") iz = static_cast<int>(k);
  }
  if (ix < 0 || iy < 0 || iz < 0) fail(path, "PLY vertex has no x y z properties");
  PointCloud pc;
  const auto n = static_cast<std::size_t>(ve.count);
  if (format == "ascii") {
    // Skip lines of elements before the vertices (one line per item).
    for (std::size_t e = 0; e < vi; ++e)
      for (long long k = 0; k < elements[e].count; ++k)
        if (!nextLine(data, pos, line)) fail(path, "truncated before the vertex data");
    std::size_t read = 0, line_no = 0;
    std::vector<double> v(ve.props.size());
    while (read < n && nextLine(data, pos, line)) {
      ++line_no;
      if (line.find_first_not_of(" \t") == std::string::npos) continue;
      const char* s = line.c_str();
      char* end = nullptr;
      for (std::size_t k = 0; k < v.size(); ++k) {
        v[k] = parseNumber(path, s, &end, line_no);
        s = end;
      }
      pushPoint(pc, v[static_cast<std::size_t>(ix)], v[static_cast<std::size_t>(iy)], v[static_cast<std::size_t>(iz)]);
      ++read;
    }
    if (read < n) fail(path, "truncated: header says " + std::to_string(n) + " vertices, found " + std::to_string(read));
  } else {
    std::size_t off = pos;
    for (std::size_t e = 0; e < vi; ++e) {
      for (const Prop& p : elements[e].props)
        if (p.list) fail(path, "PLY binary: list properties before the vertex element are not supported");
      std::size_t sz = 0;
      for (const Prop& p : elements[e].props) sz += static_cast<std::size_t>(p.size);
      off += sz * static_cast<std::size_t>(elements[e].count);
    }
    std::vector<int> poff(ve.props.size());
    int stride = 0;
    for (std::size_t k = 0; k < ve.props.size(); ++k) { poff[k] = stride; stride += ve.props[k].size; }
    const std::size_t need = n * static_cast<std::size_t>(stride);
    if (off > data.size() || data.size() - off < need)
      fail(path, "truncated: binary vertex data needs " + std::to_string(need) + " bytes, file has " +
                     std::to_string(off > data.size() ? 0 : data.size() - off));
    const auto* base = reinterpret_cast<const unsigned char*>(data.data() + off);
    pc.xyz.reserve(3 * n);
    for (std::size_t i = 0; i < n; ++i) {
      const unsigned char* p = base + i * static_cast<std::size_t>(stride);
      auto get = [&](int k) {
        const Prop& pr = ve.props[static_cast<std::size_t>(k)];
        return readScalar(p + poff[static_cast<std::size_t>(k)], pr.type, pr.size);
      };
      pushPoint(pc, get(ix), get(iy), get(iz));
    }
  }
  if (pc.size() == 0) fail(path, "no finite points");
  return pc;
}

PointCloud loadPointCloud(const std::string& path) {
  auto ends = [&](const char* ext) {
    const std::size_t n = std::strlen(ext);
    if (path.size() < n) return false;
    std::string tail = path.substr(path.size() - n);
    std::transform(tail.begin(), tail.end(), tail.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return tail == ext;
  };
  if (ends(".pcd")) return loadPcd(path);
  if (ends(".ply")) return loadPly(path);
  fail(path, "unknown extension (expected .pcd or .ply)");
}

World worldFromPointCloud(const PointCloud& cloud, const std::string& name, const std::optional<Aabb>& bounds,
                          double padding_m, double resolution_m, bool add_ground) {
  if (cloud.size() == 0) throw std::runtime_error("map '" + name + "': point cloud is empty");
  Aabb b;
  if (bounds) {
    b = *bounds;
  } else {
    for (std::size_t i = 0; i < cloud.size(); ++i)
      b.extend(Vec3(cloud.xyz[3 * i], cloud.xyz[3 * i + 1], cloud.xyz[3 * i + 2]));
    b.min -= Vec3::Constant(padding_m);
    b.max += Vec3::Constant(padding_m);
    b.max = b.max.cwiseMax(b.min + Vec3::Constant(resolution_m));
  }
  World w;
  w.name = name;
  w.grid = VoxelWorld(b, resolution_m);
  w.load_stats.points_read = cloud.size();
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const Vec3 p(cloud.xyz[3 * i], cloud.xyz[3 * i + 1], cloud.xyz[3 * i + 2]);
    const Vec3i idx = w.grid.index(p);
    if (!w.grid.inGrid(idx.x(), idx.y(), idx.z())) { ++w.load_stats.points_out_of_bounds; continue; }
    w.grid.set(idx.x(), idx.y(), idx.z(), true);
  }
  const Aabb gb = w.grid.bounds();
  if (add_ground) w.grid.fillBox(gb.min, Vec3(gb.max.x(), gb.max.y(), gb.min.z() + resolution_m * 0.99));
  w.load_stats.voxels_occupied = w.grid.occupiedCount();
  w.flight_z_min_m = gb.min.z() + resolution_m;
  w.flight_z_max_m = gb.max.z();
  // Default start: the free spot nearest the centre of the xy extent at 1.5 m above the floor.
  const double z = std::min(gb.min.z() + 1.5, 0.5 * (gb.min.z() + gb.max.z()));
  const Vec3 c(0.5 * (gb.min.x() + gb.max.x()), 0.5 * (gb.min.y() + gb.max.y()), z);
  w.start_pose_w = core::Pose::fromYaw(c, 0.0);
  const double rmax = 0.5 * std::max(gb.max.x() - gb.min.x(), gb.max.y() - gb.min.y());
  for (double r = 0.0; r <= rmax; r += 0.5) {
    const int n = std::max(1, static_cast<int>(2 * M_PI * r / 0.5));
    bool found = false;
    for (int k = 0; k < n && !found; ++k) {
      const double a = 2 * M_PI * k / n;
      const Vec3 p = c + Vec3(r * std::cos(a), r * std::sin(a), 0.0);
      if (isFreeForRobot(w, p, 0.5)) { w.start_pose_w = core::Pose::fromYaw(p, 0.0); found = true; }
    }
    if (found) break;
  }
  w.grid.buildSkipDistances();
  return w;
}

}  // namespace slider::sim
