#pragma once
// M_obs: the local observation-quality map (paper Table I, M^obs_rc). A hash map from a
// 0.2 m voxel id to the voxel's LiDAR and camera observation state. In F_local it holds
// only voxels inside the sliding window (prune() drops the rest when the window moves);
// in F_global it is never pruned.
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "slider/core/geometry.h"

namespace slider::frontier {

// Voxel ids: signed integer voxel coordinates packed into 64 bits (21 bits per axis,
// +-2^20 voxels = +-209 km at 0.2 m).
using VoxelKey = std::uint64_t;

struct VoxelGridSpec {
  double size_m = 0.2;
  [[nodiscard]] core::Vec3i index(const core::Vec3& p_w) const {
    return {static_cast<int>(std::floor(p_w.x() / size_m)), static_cast<int>(std::floor(p_w.y() / size_m)),
            static_cast<int>(std::floor(p_w.z() / size_m))};
  }
  [[nodiscard]] core::Vec3 center(const core::Vec3i& idx) const {
    return (idx.cast<double>() + core::Vec3::Constant(0.5)) * size_m;
  }
  [[nodiscard]] core::Vec3 center(VoxelKey key) const { return center(unpack(key)); }
  static VoxelKey pack(const core::Vec3i& idx) {
    constexpr std::uint64_t kMask = (1ULL << 21) - 1;
    constexpr int kOffset = 1 << 20;
    return ((static_cast<std::uint64_t>(idx.x() + kOffset) & kMask) << 42) |
           ((static_cast<std::uint64_t>(idx.y() + kOffset) & kMask) << 21) |
           (static_cast<std::uint64_t>(idx.z() + kOffset) & kMask);
  }
  static core::Vec3i unpack(VoxelKey key) {
    constexpr std::uint64_t kMask = (1ULL << 21) - 1;
    constexpr int kOffset = 1 << 20;
    return {static_cast<int>((key >> 42) & kMask) - kOffset, static_cast<int>((key >> 21) & kMask) - kOffset,
            static_cast<int>(key & kMask) - kOffset};
  }
  // True when the index is representable (|i| < 2^20 on every axis).
  static bool representable(const core::Vec3i& idx) {
    constexpr int kLimit = (1 << 20) - 1;
    return (idx.array().abs() < kLimit).all();
  }
};

// Frontier tier recorded for a voxel: what L_clu (or the pending pool) currently holds it as.
enum class FrontierTier : std::uint8_t { kNone = 0, kLidar = 1, kCamera = 2 };

// Observation state of one voxel for one sensor.
enum class Quality : std::uint8_t {
  kPoor = 0,      // seen, not (yet) sufficiently observed; not yet judged this scan (S_old)
  kGood = 1,      // sufficiently observed (in FoV, visible, within the good range)
  kFrontier = 2,  // judged insufficient by the current pose and the history: a frontier
};

// 12 bytes (was 20: the normal as three floats; 40 before that: the best-distance fields were
// written, never read). The normal is stored in octahedral coordinates, two 16-bit integers
// (error below 0.01 deg; Cigolle et al., "A Survey of Efficient Representations for
// Independent Unit Vectors", JCGT 2014).
struct ObsVoxel {
  std::int16_t n_oct[2] = {0, 0};  // unit surface normal towards the sensor, octahedral (0, 0): +z
  std::uint32_t hist_checked = 0;  // history poses [0, hist_checked) already tested for this voxel
  Quality lidar = Quality::kPoor;
  Quality camera = Quality::kPoor;
  std::uint8_t normal_support = 0;  // scan points behind the normal estimate (saturates at 255)
  FrontierTier recorded = FrontierTier::kNone;  // tier under which L_clu / pending holds it
  [[nodiscard]] bool wellObserved() const { return lidar == Quality::kGood && camera == Quality::kGood; }
  // The octahedron's lower half folded onto the outer triangles of the square and back (its
  // own inverse).
  static void foldOctahedral(double& x, double& y) {
    const double t = x;
    x = (1.0 - std::abs(y)) * (t >= 0.0 ? 1.0 : -1.0);
    y = (1.0 - std::abs(t)) * (y >= 0.0 ? 1.0 : -1.0);
  }
  [[nodiscard]] core::Vec3 normal() const {
    double x = n_oct[0] / 32767.0, y = n_oct[1] / 32767.0;
    const double z = 1.0 - std::abs(x) - std::abs(y);
    if (z < 0.0) foldOctahedral(x, y);
    return core::Vec3(x, y, z).normalized();
  }
  // normal_w need not be unit length; a zero or non-finite vector stores +z.
  void setNormal(const core::Vec3& normal_w) {
    const double l1 = normal_w.lpNorm<1>();
    if (!(l1 > 1e-12) || !std::isfinite(l1)) {
      n_oct[0] = n_oct[1] = 0;
      return;
    }
    double x = normal_w.x() / l1, y = normal_w.y() / l1;
    if (normal_w.z() < 0.0) foldOctahedral(x, y);
    n_oct[0] = static_cast<std::int16_t>(std::lround(std::clamp(x, -1.0, 1.0) * 32767.0));
    n_oct[1] = static_cast<std::int16_t>(std::lround(std::clamp(y, -1.0, 1.0) * 32767.0));
  }
};
static_assert(sizeof(ObsVoxel) == 12);

// The map: a hash of 4x4x4-voxel blocks (0.8 m at 0.2 m); each block holds a 64-bit mask of
// the voxels present and their ObsVoxels packed in mask order, so a voxel costs its 12 bytes
// plus a share of its block (observed voxels lie on surfaces: ~10-30 per block). The block
// table is open addressing with linear probing: a 16-byte slot (block key, pointer to the
// block: a 16-byte header and the voxels in one allocation) at a load of at most 3/4, where a
// std::unordered_map node cost 64 bytes plus its bucket and a second allocation per block.
// Pointers returned by find()/emplace() stay valid until the next emplace() or prune().
class ObservationMap {
 public:
  ObservationMap() = default;
  ObservationMap(const ObservationMap&) = delete;
  ObservationMap& operator=(const ObservationMap&) = delete;
  ObservationMap(ObservationMap&& o) noexcept;
  ObservationMap& operator=(ObservationMap&& o) noexcept;
  ~ObservationMap();

  ObsVoxel* find(VoxelKey key);
  [[nodiscard]] const ObsVoxel* find(VoxelKey key) const;
  // Inserts a default voxel if absent; returns it and whether it was inserted. Invalidates
  // pointers previously returned (for voxels of the same block).
  std::pair<ObsVoxel*, bool> emplace(VoxelKey key);
  // Removes every voxel whose centre lies outside `bounds`; returns how many were removed.
  std::size_t prune(const core::Aabb& bounds, const VoxelGridSpec& spec);
  [[nodiscard]] std::size_t size() const { return size_; }
  [[nodiscard]] std::size_t blockCount() const { return blocks_; }
  // f(VoxelKey, const ObsVoxel&) for every voxel, in no particular order.
  template <class F>
  void forEach(F&& f) const {
    for (const Slot& s : slots_) {
      if (s.block == nullptr) continue;
      std::uint64_t m = s.block->mask;
      const ObsVoxel* v = s.block->voxels();
      for (std::size_t r = 0; m != 0; ++r, m &= m - 1) f(voxelKey(s.key, std::countr_zero(m)), v[r]);
    }
  }
  // Heap bytes: the slot array and every block (header + voxel array at its capacity), each
  // allocation with its 8-byte malloc header, rounded up to 16 bytes.
  [[nodiscard]] std::size_t memoryBytes() const;

 private:
  struct Block {
    std::uint64_t mask = 0;        // voxels present; popcount = how many voxels follow
    std::uint32_t capacity = 0;    // voxels the allocation holds (<= 64)
    std::uint32_t reserved = 0;
    ObsVoxel* voxels() { return reinterpret_cast<ObsVoxel*>(this + 1); }
    [[nodiscard]] const ObsVoxel* voxels() const { return reinterpret_cast<const ObsVoxel*>(this + 1); }
  };
  static_assert(sizeof(Block) % alignof(ObsVoxel) == 0);
  struct Slot {
    VoxelKey key = 0;
    Block* block = nullptr;  // nullptr: empty slot
  };
  static Block* allocBlock(std::uint32_t capacity);
  static void freeBlock(Block* b);
  // A new block of `capacity` holding b's first popcount(mask) voxels under `mask`; frees b.
  static Block* reallocBlock(Block* b, std::uint32_t capacity, std::uint64_t mask);
  [[nodiscard]] std::size_t slotOf(VoxelKey block_key) const;  // its slot, or the empty one where it would go
  void rehash(std::size_t slot_count);
  static VoxelKey blockKey(VoxelKey key);
  static int bitOf(VoxelKey key);
  static VoxelKey voxelKey(VoxelKey block_key, int bit);
  static int rank(std::uint64_t mask, int bit) { return std::popcount(mask & ((std::uint64_t{1} << bit) - 1)); }

  std::vector<Slot> slots_;  // size 0 or a power of two
  std::size_t blocks_ = 0;
  std::size_t size_ = 0;
};

}  // namespace slider::frontier
