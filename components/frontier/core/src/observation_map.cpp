#include "slider/frontier/observation_map.h"

#include <algorithm>

namespace slider::frontier {

VoxelKey ObservationMap::blockKey(VoxelKey key) {
  const core::Vec3i i = VoxelGridSpec::unpack(key);
  return VoxelGridSpec::pack(core::Vec3i(i.x() >> 2, i.y() >> 2, i.z() >> 2));  // floor division by 4
}

int ObservationMap::bitOf(VoxelKey key) {
  const core::Vec3i i = VoxelGridSpec::unpack(key);
  return (i.x() & 3) | ((i.y() & 3) << 2) | ((i.z() & 3) << 4);
}

VoxelKey ObservationMap::voxelKey(VoxelKey block_key, int bit) {
  const core::Vec3i b = VoxelGridSpec::unpack(block_key);
  return VoxelGridSpec::pack(core::Vec3i(4 * b.x() + (bit & 3), 4 * b.y() + ((bit >> 2) & 3), 4 * b.z() + ((bit >> 4) & 3)));
}

ObsVoxel* ObservationMap::find(VoxelKey key) {
  return const_cast<ObsVoxel*>(static_cast<const ObservationMap*>(this)->find(key));
}

const ObsVoxel* ObservationMap::find(VoxelKey key) const {
  const auto it = blocks_.find(blockKey(key));
  if (it == blocks_.end()) return nullptr;
  const int bit = bitOf(key);
  const std::uint64_t m = it->second.mask;
  if ((m >> bit & 1U) == 0) return nullptr;
  return &it->second.voxels[static_cast<std::size_t>(rank(m, bit))];
}

std::pair<ObsVoxel*, bool> ObservationMap::emplace(VoxelKey key) {
  Block& b = blocks_[blockKey(key)];
  const int bit = bitOf(key);
  const auto r = static_cast<std::size_t>(rank(b.mask, bit));
  if ((b.mask >> bit & 1U) != 0) return {&b.voxels[r], false};
  b.mask |= std::uint64_t{1} << bit;
  ++size_;
  // Grow by 4 voxels, not by doubling: a block holds at most 64 and most hold 10-30 (surfaces),
  // so doubling left a quarter of the map's bytes unused on average.
  if (b.voxels.size() == b.voxels.capacity()) b.voxels.reserve(std::min<std::size_t>(b.voxels.size() + 4, 64));
  auto it = b.voxels.insert(b.voxels.begin() + static_cast<std::ptrdiff_t>(r), ObsVoxel{});
  return {&*it, true};
}

std::size_t ObservationMap::prune(const core::Aabb& bounds, const VoxelGridSpec& spec) {
  std::size_t removed = 0;
  const double edge = 4.0 * spec.size_m;
  for (auto it = blocks_.begin(); it != blocks_.end();) {
    Block& b = it->second;
    const core::Vec3i bi = VoxelGridSpec::unpack(it->first);
    const core::Vec3 lo = bi.cast<double>() * edge, hi = lo + core::Vec3::Constant(edge);
    // Voxel centres span [lo + size/2, hi - size/2].
    const core::Vec3 c_lo = lo + core::Vec3::Constant(0.5 * spec.size_m), c_hi = hi - core::Vec3::Constant(0.5 * spec.size_m);
    if (bounds.contains(c_lo) && bounds.contains(c_hi)) {
      ++it;
      continue;
    }
    std::uint64_t kept_mask = 0;
    std::vector<ObsVoxel> kept;
    std::uint64_t m = b.mask;
    for (std::size_t r = 0; m != 0; ++r, m &= m - 1) {
      const int bit = std::countr_zero(m);
      if (bounds.contains(spec.center(voxelKey(it->first, bit)))) {
        kept_mask |= std::uint64_t{1} << bit;
        kept.push_back(b.voxels[r]);
      } else {
        ++removed;
      }
    }
    if (kept_mask == 0) {
      it = blocks_.erase(it);
      continue;
    }
    if (kept_mask != b.mask) {
      b.mask = kept_mask;
      kept.shrink_to_fit();
      b.voxels = std::move(kept);
    }
    ++it;
  }
  size_ -= removed;
  return removed;
}

std::size_t ObservationMap::memoryBytes() const {
  // libstdc++ node: next pointer + (key, Block); the hash of an integer key is not cached.
  // Allocations carry an 8-byte malloc header and are rounded up to 16 bytes.
  auto alloc = [](std::size_t n) { return n == 0 ? std::size_t{0} : (n + 8 + 15) / 16 * 16; };
  std::size_t bytes = sizeof(blocks_) + blocks_.bucket_count() * sizeof(void*);
  for (const auto& [k, b] : blocks_) {
    bytes += alloc(sizeof(void*) + sizeof(std::pair<const VoxelKey, Block>));
    bytes += alloc(b.voxels.capacity() * sizeof(ObsVoxel));
  }
  return bytes;
}

}  // namespace slider::frontier
