#include "slider/frontier/observation_map.h"

namespace slider::frontier {

std::size_t ObservationMap::prune(const core::Aabb& bounds, const VoxelGridSpec& spec) {
  std::size_t removed = 0;
  for (auto it = map_.begin(); it != map_.end();) {
    if (!bounds.contains(spec.center(it->first))) {
      it = map_.erase(it);
      ++removed;
    } else {
      ++it;
    }
  }
  return removed;
}

std::size_t ObservationMap::memoryBytes() const {
  // libstdc++ node: next pointer + value (key, ObsVoxel); the hash of an integer key is not
  // cached. Allocations are rounded up to 16 bytes by malloc.
  constexpr std::size_t kNode = sizeof(void*) + sizeof(Map::value_type);
  constexpr std::size_t kNodeAlloc = (kNode + 8 + 15) / 16 * 16;  // + malloc header
  return sizeof(Map) + map_.bucket_count() * sizeof(void*) + map_.size() * kNodeAlloc;
}

}  // namespace slider::frontier
