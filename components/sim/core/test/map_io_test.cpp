#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>
#include <unistd.h>

#include "slider/sim/world.h"

using namespace slider::sim;

namespace {

// The test files live in one directory per test process, removed when the tests end.
std::filesystem::path tmpDir() {
  return std::filesystem::temp_directory_path() / ("sim_map_io_" + std::to_string(::getpid()));
}

class RemoveTmpDir : public ::testing::Environment {
 public:
  void TearDown() override {
    std::error_code ec;
    std::filesystem::remove_all(tmpDir(), ec);
  }
};
[[maybe_unused]] ::testing::Environment* const kRemoveTmpDir = ::testing::AddGlobalTestEnvironment(new RemoveTmpDir);

std::string tmpPath(const std::string& name) {
  const auto dir = tmpDir();
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

void writeFile(const std::string& path, const std::string& bytes) {
  std::ofstream f(path, std::ios::binary);
  f.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

// A 2 x 1 m wall of points at x = 3 (0.05 m spacing), plus one NaN point.
std::vector<float> wallPoints() {
  std::vector<float> p;
  for (int i = 0; i < 40; ++i)
    for (int j = 0; j < 20; ++j) {
      p.push_back(3.0f);
      p.push_back(0.05f * static_cast<float>(i));
      p.push_back(0.05f * static_cast<float>(j));
    }
  return p;
}

std::string pcdHeader(std::size_t n, const std::string& data) {
  return "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z intensity\nSIZE 4 4 4 4\nTYPE F F F F\nCOUNT 1 1 1 1\nWIDTH " +
         std::to_string(n) + "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " + std::to_string(n) + "\nDATA " + data + "\n";
}

std::string pcdBinary(const std::vector<float>& p, bool with_nan) {
  const std::size_t n = p.size() / 3 + (with_nan ? 1 : 0);
  std::string s = pcdHeader(n, "binary");
  for (std::size_t i = 0; i < p.size() / 3; ++i) {
    const float v[4] = {p[3 * i], p[3 * i + 1], p[3 * i + 2], 1.0f};
    s.append(reinterpret_cast<const char*>(v), sizeof(v));
  }
  if (with_nan) {
    const float v[4] = {NAN, 0, 0, 0};
    s.append(reinterpret_cast<const char*>(v), sizeof(v));
  }
  return s;
}

std::string plyBinary(const std::vector<float>& p) {
  std::string s = "ply\nformat binary_little_endian 1.0\ncomment test\nelement vertex " + std::to_string(p.size() / 3) +
                  "\nproperty float x\nproperty float y\nproperty float z\nproperty uchar red\nend_header\n";
  for (std::size_t i = 0; i < p.size() / 3; ++i) {
    s.append(reinterpret_cast<const char*>(&p[3 * i]), 12);
    s.push_back('\x7f');
  }
  return s;
}

void expectError(const std::string& path, const std::string& needle) {
  try {
    (void)loadPointCloud(path);
    FAIL() << "no error for " << path;
  } catch (const std::runtime_error& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(path), std::string::npos) << msg;
    EXPECT_NE(msg.find(needle), std::string::npos) << "expected '" << needle << "' in: " << msg;
  }
}

}  // namespace

TEST(MapIo, PcdAsciiAndBinaryAndPlyAgree) {
  const auto pts = wallPoints();
  std::string ascii = pcdHeader(pts.size() / 3, "ascii");
  for (std::size_t i = 0; i < pts.size() / 3; ++i)
    ascii += std::to_string(pts[3 * i]) + " " + std::to_string(pts[3 * i + 1]) + " " + std::to_string(pts[3 * i + 2]) + " 1\n";
  const std::string a = tmpPath("wall_ascii.pcd"), b = tmpPath("wall_bin.pcd"), c = tmpPath("wall_bin.ply"),
                    d = tmpPath("wall_ascii.ply");
  writeFile(a, ascii);
  writeFile(b, pcdBinary(pts, true));
  writeFile(c, plyBinary(pts));
  std::string ply_ascii = "ply\nformat ascii 1.0\nelement vertex " + std::to_string(pts.size() / 3) +
                          "\nproperty float x\nproperty float y\nproperty float z\nelement face 0\n"
                          "property list uchar int vertex_indices\nend_header\n";
  for (std::size_t i = 0; i < pts.size() / 3; ++i)
    ply_ascii += std::to_string(pts[3 * i]) + " " + std::to_string(pts[3 * i + 1]) + " " + std::to_string(pts[3 * i + 2]) + "\n";
  writeFile(d, ply_ascii);
  const PointCloud pa = loadPointCloud(a), pb = loadPointCloud(b), pc = loadPointCloud(c), pd = loadPointCloud(d);
  EXPECT_EQ(pa.size(), 800u);
  EXPECT_EQ(pb.size(), 800u);
  EXPECT_EQ(pb.non_finite, 1u);
  EXPECT_EQ(pc.size(), 800u);
  EXPECT_EQ(pd.size(), 800u);
  for (std::size_t i = 0; i < pb.xyz.size(); ++i) {
    EXPECT_FLOAT_EQ(pb.xyz[i], pts[i]);
    EXPECT_FLOAT_EQ(pc.xyz[i], pts[i]);
    EXPECT_NEAR(pa.xyz[i], pts[i], 1e-5);
    EXPECT_NEAR(pd.xyz[i], pts[i], 1e-5);
  }
  // Voxelised with bounds from the data (padded) and with given bounds.
  const World w = worldFromPointCloud(pb, b, std::nullopt, 1.0, 0.1, true);
  EXPECT_TRUE(w.grid.isOccupied(Vec3(3.0, 1.0, 0.5)));
  EXPECT_FALSE(w.grid.isOccupied(Vec3(2.5, 1.0, 0.5)));
  EXPECT_NEAR(w.bounds().min.x(), 2.0, 1e-6);
  EXPECT_TRUE(isFreeForRobot(w, w.start_pose_w.position, 0.3));
  const World g = worldFromPointCloud(pb, b, slider::core::Aabb{Vec3(0, 0, 0), Vec3(10, 1.0, 3)}, 0, 0.1, false);
  EXPECT_NEAR(g.bounds().max.x(), 10.0, 1e-6);
  EXPECT_GT(g.load_stats.points_out_of_bounds, 0u);  // y >= 1 dropped
  // Through makeWorld.
  WorldConfig cfg;
  cfg.kind = "file";
  cfg.map_path = c;
  cfg.map_add_ground = true;
  const World m = makeWorld(cfg);
  EXPECT_TRUE(m.grid.isOccupied(Vec3(3.0, 1.0, 0.5)));
}

TEST(MapIo, BadFilesGiveClearErrors) {
  const auto pts = wallPoints();
  const std::string empty = tmpPath("empty.pcd");
  writeFile(empty, "");
  expectError(empty, "empty");
  expectError(tmpPath("missing.pcd"), "cannot open");

  const std::string trunc = tmpPath("trunc.pcd");
  const std::string full = pcdBinary(pts, false);
  writeFile(trunc, full.substr(0, full.size() - 100));
  expectError(trunc, "truncated");

  const std::string trunc_ascii = tmpPath("trunc_ascii.pcd");
  writeFile(trunc_ascii, pcdHeader(10, "ascii") + "1 2 3 4\n1 2 3 4\n");
  expectError(trunc_ascii, "truncated");

  const std::string garbage = tmpPath("garbage.pcd");
  writeFile(garbage, "hello world\nthis is not a point cloud\n");
  expectError(garbage, "not a PCD");

  const std::string nodata = tmpPath("nodata.pcd");
  writeFile(nodata, "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 3\nHEIGHT 1\nPOINTS 3\n");
  expectError(nodata, "DATA");

  const std::string zero = tmpPath("zero.pcd");
  writeFile(zero, pcdHeader(0, "ascii"));
  expectError(zero, "empty");

  const std::string bad_num = tmpPath("badnum.pcd");
  writeFile(bad_num, pcdHeader(2, "ascii") + "1 2 3 4\n1 x 3 4\n");
  expectError(bad_num, "non-numeric");

  const std::string compressed = tmpPath("compressed.pcd");
  writeFile(compressed, pcdHeader(2, "binary_compressed") + "xxxxxxxx");
  expectError(compressed, "binary_compressed");

  const std::string noxyz = tmpPath("noxyz.pcd");
  writeFile(noxyz, "FIELDS a b c\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA ascii\n1 2 3\n");
  expectError(noxyz, "x y z");

  const std::string ply_magic = tmpPath("magic.ply");
  writeFile(ply_magic, "plx\nformat ascii 1.0\nend_header\n");
  expectError(ply_magic, "not a PLY");

  const std::string ply_be = tmpPath("bigendian.ply");
  writeFile(ply_be, "ply\nformat binary_big_endian 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
                    "property float z\nend_header\n123456789012");
  expectError(ply_be, "binary_big_endian");

  const std::string ply_trunc = tmpPath("trunc.ply");
  const std::string pfull = plyBinary(pts);
  writeFile(ply_trunc, pfull.substr(0, pfull.size() - 7));
  expectError(ply_trunc, "truncated");

  const std::string ply_nohdr = tmpPath("nohdr.ply");
  writeFile(ply_nohdr, "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n");
  expectError(ply_nohdr, "end_header");

  const std::string ext = tmpPath("cloud.xyz");
  writeFile(ext, "1 2 3\n");
  expectError(ext, "extension");

  // All NaN: no finite points.
  const std::string nan = tmpPath("nan.pcd");
  writeFile(nan, pcdHeader(1, "ascii") + "nan nan nan 1\n");
  expectError(nan, "no finite points");
}
