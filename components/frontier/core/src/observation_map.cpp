#include "slider/frontier/observation_map.h"

#include <algorithm>
#include <new>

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

namespace {
// splitmix64's finaliser: packed voxel coordinates differ in few low bits per axis.
std::size_t mix(std::uint64_t x) {
  x ^= x >> 30;
  x *= 0xbf58476d1ce4e5b9ULL;
  x ^= x >> 27;
  x *= 0x94d049bb133111ebULL;
  x ^= x >> 31;
  return static_cast<std::size_t>(x);
}
// Heap bytes of one allocation of n bytes: glibc's 8-byte header, rounded up to 16.
std::size_t allocBytes(std::size_t n) { return n == 0 ? 0 : (n + 8 + 15) / 16 * 16; }
constexpr std::uint32_t kBlockVoxels = 64;
// The table's load limit: at most 3/4 of the slots hold a block.
bool overloaded(std::size_t blocks, std::size_t slots) { return 4 * blocks > 3 * slots; }
}  // namespace

ObservationMap::ObservationMap(ObservationMap&& o) noexcept
    : slots_(std::move(o.slots_)), blocks_(std::exchange(o.blocks_, 0)), size_(std::exchange(o.size_, 0)) {
  o.slots_.clear();
}

ObservationMap& ObservationMap::operator=(ObservationMap&& o) noexcept {
  if (this != &o) {
    for (Slot& s : slots_) freeBlock(s.block);
    slots_ = std::move(o.slots_);
    o.slots_.clear();
    blocks_ = std::exchange(o.blocks_, 0);
    size_ = std::exchange(o.size_, 0);
  }
  return *this;
}

ObservationMap::~ObservationMap() {
  for (Slot& s : slots_) freeBlock(s.block);
}

ObservationMap::Block* ObservationMap::allocBlock(std::uint32_t capacity) {
  void* mem = ::operator new(sizeof(Block) + capacity * sizeof(ObsVoxel));
  Block* b = new (mem) Block{};
  b->capacity = capacity;
  return b;
}

ObservationMap::Block* ObservationMap::reallocBlock(Block* b, std::uint32_t capacity, std::uint64_t mask) {
  Block* g = allocBlock(capacity);
  g->mask = mask;
  std::copy_n(b->voxels(), std::popcount(mask), g->voxels());
  freeBlock(b);
  return g;
}

void ObservationMap::freeBlock(Block* b) {
  if (b == nullptr) return;
  b->~Block();
  ::operator delete(static_cast<void*>(b));
}

std::size_t ObservationMap::slotOf(VoxelKey block_key) const {
  const std::size_t mask = slots_.size() - 1;
  for (std::size_t i = mix(block_key) & mask;; i = (i + 1) & mask)
    if (slots_[i].block == nullptr || slots_[i].key == block_key) return i;
}

void ObservationMap::rehash(std::size_t slot_count) {
  std::vector<Slot> old(slot_count);
  old.swap(slots_);
  for (const Slot& s : old)
    if (s.block != nullptr) slots_[slotOf(s.key)] = s;
}

ObsVoxel* ObservationMap::find(VoxelKey key) {
  return const_cast<ObsVoxel*>(static_cast<const ObservationMap*>(this)->find(key));
}

const ObsVoxel* ObservationMap::find(VoxelKey key) const {
  if (slots_.empty()) return nullptr;
  const Block* b = slots_[slotOf(blockKey(key))].block;
  if (b == nullptr) return nullptr;
  const int bit = bitOf(key);
  if ((b->mask >> bit & 1U) == 0) return nullptr;
  return b->voxels() + rank(b->mask, bit);
}

std::pair<ObsVoxel*, bool> ObservationMap::emplace(VoxelKey key) {
  const VoxelKey bkey = blockKey(key);
  if (overloaded(blocks_ + 1, slots_.size())) rehash(slots_.empty() ? 16 : 2 * slots_.size());
  Slot& s = slots_[slotOf(bkey)];
  if (s.block == nullptr) {
    s.key = bkey;
    s.block = allocBlock(4);
    ++blocks_;
  }
  Block* b = s.block;
  const int bit = bitOf(key);
  const auto r = static_cast<std::size_t>(rank(b->mask, bit));
  if ((b->mask >> bit & 1U) != 0) return {b->voxels() + r, false};
  const auto n = static_cast<std::size_t>(std::popcount(b->mask));
  // Grow by 4 voxels, not by doubling: a block holds at most 64 and most hold 10-30 (surfaces),
  // so doubling left a quarter of the map's bytes unused on average.
  if (n == b->capacity) s.block = b = reallocBlock(b, std::min<std::uint32_t>(b->capacity + 4, kBlockVoxels), b->mask);
  ObsVoxel* v = b->voxels();
  std::copy_backward(v + r, v + n, v + n + 1);
  v[r] = ObsVoxel{};
  b->mask |= std::uint64_t{1} << bit;
  ++size_;
  return {v + r, true};
}

std::size_t ObservationMap::prune(const core::Aabb& bounds, const VoxelGridSpec& spec) {
  std::size_t removed = 0, emptied = 0;
  const double edge = 4.0 * spec.size_m;
  for (Slot& s : slots_) {
    Block* b = s.block;
    if (b == nullptr) continue;
    const core::Vec3i bi = VoxelGridSpec::unpack(s.key);
    const core::Vec3 lo = bi.cast<double>() * edge, hi = lo + core::Vec3::Constant(edge);
    // Voxel centres span [lo + size/2, hi - size/2].
    const core::Vec3 c_lo = lo + core::Vec3::Constant(0.5 * spec.size_m), c_hi = hi - core::Vec3::Constant(0.5 * spec.size_m);
    if (bounds.contains(c_lo) && bounds.contains(c_hi)) continue;
    std::uint64_t kept_mask = 0;
    std::uint32_t kept = 0;
    ObsVoxel* v = b->voxels();
    std::uint64_t m = b->mask;
    for (std::size_t r = 0; m != 0; ++r, m &= m - 1) {
      const int bit = std::countr_zero(m);
      if (bounds.contains(spec.center(voxelKey(s.key, bit)))) {
        kept_mask |= std::uint64_t{1} << bit;
        v[kept++] = v[r];  // kept <= r: compaction in place
      } else {
        ++removed;
      }
    }
    if (kept_mask == b->mask) continue;
    if (kept == 0) {
      freeBlock(b);
      s.block = nullptr;  // the table is rebuilt below: linear probing has no holes
      ++emptied;
      continue;
    }
    s.block = reallocBlock(b, kept, kept_mask);  // exact fit: a cut block rarely grows again
  }
  if (emptied > 0) {
    blocks_ -= emptied;
    std::size_t n = 16;
    while (overloaded(blocks_, n)) n *= 2;
    rehash(n);
  }
  size_ -= removed;
  return removed;
}

std::size_t ObservationMap::memoryBytes() const {
  std::size_t bytes = allocBytes(slots_.capacity() * sizeof(Slot));
  for (const Slot& s : slots_)
    if (s.block != nullptr) bytes += allocBytes(sizeof(Block) + s.block->capacity * sizeof(ObsVoxel));
  return bytes;
}

}  // namespace slider::frontier
