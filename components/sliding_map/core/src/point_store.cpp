#include "slider/sliding_map/point_store.h"

// nanoflann 1.4.3's dynamic index copies trees whose root_bbox GCC 12 cannot prove
// initialised (a false -Wmaybe-uninitialized inside the library): silenced for this file only.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <nanoflann.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <unordered_map>

namespace slider::sliding_map {
namespace {

std::uint64_t voxelKey(const Vec3f& p, double inv_leaf) {
  constexpr std::int64_t kOff = std::int64_t{1} << 20;
  constexpr std::uint64_t kMask = (std::uint64_t{1} << 21) - 1;
  auto f = [&](float v) {
    const auto i = static_cast<std::int64_t>(std::floor(static_cast<double>(v) * inv_leaf));
    return static_cast<std::uint64_t>(std::clamp<std::int64_t>(i + kOff, 0, 2 * kOff - 1)) & kMask;
  };
  return (f(p.x()) << 42) | (f(p.y()) << 21) | f(p.z());
}

}  // namespace

void PointStoreConfig::validate() const {
  if (!std::isfinite(leaf_m) || leaf_m <= 0.0 || leaf_m > 10.0)
    throw std::invalid_argument("point_store.leaf_m must be in (0, 10], got " + std::to_string(leaf_m));
  if (compact_min_deleted < 1) throw std::invalid_argument("point_store.compact_min_deleted must be >= 1");
  if (backend != PointStoreBackend::kNanoflann && backend != PointStoreBackend::kBruteForce)
    throw std::invalid_argument("point_store.backend is unknown");
}

struct LocalPointStore::Impl {
  // nanoflann dataset adaptor over pts (removed points stay until compaction).
  struct Dataset {
    const std::vector<Vec3f>* pts = nullptr;
    [[nodiscard]] std::size_t kdtree_get_point_count() const { return pts->size(); }
    [[nodiscard]] float kdtree_get_pt(std::size_t i, std::size_t d) const { return (*pts)[i][static_cast<int>(d)]; }
    template <class B>
    bool kdtree_get_bbox(B&) const { return false; }
  };
  using Tree = nanoflann::KDTreeSingleIndexDynamicAdaptor<nanoflann::L2_Simple_Adaptor<float, Dataset>, Dataset, 3,
                                                          std::uint32_t>;

  PointStoreConfig cfg;
  double inv_leaf = 10.0;
  std::vector<Vec3f> pts;
  std::vector<std::uint8_t> alive;
  std::unordered_map<std::uint64_t, std::uint32_t> voxels;  // voxel -> point index
  std::size_t deleted = 0;
  Dataset ds;
  std::unique_ptr<Tree> tree;

  explicit Impl(const PointStoreConfig& c) : cfg(c), inv_leaf(1.0 / c.leaf_m) {
    ds.pts = &pts;
    resetTree();
  }
  [[nodiscard]] bool useTree() const { return cfg.backend == PointStoreBackend::kNanoflann; }
  void resetTree() {
    tree.reset();
    if (useTree())
      tree = std::make_unique<Tree>(3, ds, nanoflann::KDTreeSingleIndexAdaptorParams(16), std::size_t{1} << 24);
  }

  std::size_t insert(const std::vector<Vec3f>& in) {
    const auto first = static_cast<std::uint32_t>(pts.size());
    for (const Vec3f& p : in) {
      if (!p.allFinite()) continue;
      const auto [it, fresh] = voxels.try_emplace(voxelKey(p, inv_leaf), static_cast<std::uint32_t>(pts.size()));
      if (!fresh) continue;
      pts.push_back(p);
      alive.push_back(1);
    }
    const auto last = static_cast<std::uint32_t>(pts.size());
    if (tree && last > first) tree->addPoints(first, last - 1);
    return last - first;
  }

  template <class Pred>
  std::size_t removeIf(Pred&& del) {
    // sequential pass over the point array (cache friendly); hash erase only for deletions
    std::size_t n = 0;
    for (std::uint32_t i = 0; i < pts.size(); ++i) {
      if (alive[i] == 0 || !del(pts[i])) continue;
      alive[i] = 0;
      if (tree) tree->removePoint(i);
      voxels.erase(voxelKey(pts[i], inv_leaf));
      ++n;
    }
    deleted += n;
    if (deleted >= std::max(cfg.compact_min_deleted, voxels.size())) compact();
    return n;
  }

  void compact() {
    std::vector<Vec3f> kept;
    kept.reserve(voxels.size());
    for (std::uint32_t i = 0; i < pts.size(); ++i) {
      if (alive[i] == 0) continue;
      voxels[voxelKey(pts[i], inv_leaf)] = static_cast<std::uint32_t>(kept.size());
      kept.push_back(pts[i]);
    }
    pts = std::move(kept);
    pts.shrink_to_fit();
    alive.assign(pts.size(), 1);
    alive.shrink_to_fit();
    deleted = 0;
    resetTree();  // the nanoflann constructor indexes every point already in the dataset
  }

  [[nodiscard]] std::vector<Vec3f> radius(const Vec3f& q, float r) const {
    std::vector<std::pair<float, std::uint32_t>> hits;  // (d2, idx)
    const float r2 = r * r;
    if (tree) {
      std::vector<std::pair<std::uint32_t, float>> res;
      nanoflann::RadiusResultSet<float, std::uint32_t> set(r2, res);
      tree->findNeighbors(set, q.data(), nanoflann::SearchParams(32, 0.0f, false));
      for (const auto& [i, d2] : res) hits.emplace_back(d2, i);
    } else {
      for (std::uint32_t i = 0; i < pts.size(); ++i) {
        if (alive[i] == 0) continue;
        const float d2 = (pts[i] - q).squaredNorm();
        if (d2 <= r2) hits.emplace_back(d2, i);
      }
    }
    std::sort(hits.begin(), hits.end());
    std::vector<Vec3f> out;
    out.reserve(hits.size());
    for (const auto& h : hits) out.push_back(pts[h.second]);
    return out;
  }

  [[nodiscard]] std::vector<Vec3f> knn(const Vec3f& q, std::size_t k) const {
    k = std::min(k, voxels.size());
    std::vector<Vec3f> out;
    if (k == 0) return out;
    std::vector<std::pair<float, std::uint32_t>> hits;
    if (tree) {
      std::vector<std::uint32_t> idx(k);
      std::vector<float> d2(k);
      nanoflann::KNNResultSet<float, std::uint32_t, std::size_t> set(k);
      set.init(idx.data(), d2.data());
      tree->findNeighbors(set, q.data(), nanoflann::SearchParams());
      for (std::size_t j = 0; j < set.size(); ++j) hits.emplace_back(d2[j], idx[j]);
    } else {
      for (std::uint32_t i = 0; i < pts.size(); ++i)
        if (alive[i] != 0) hits.emplace_back((pts[i] - q).squaredNorm(), i);
      std::partial_sort(hits.begin(), hits.begin() + static_cast<std::ptrdiff_t>(k), hits.end());
      hits.resize(k);
    }
    std::sort(hits.begin(), hits.end());
    out.reserve(hits.size());
    for (const auto& h : hits) out.push_back(pts[h.second]);
    return out;
  }

  [[nodiscard]] PointStoreMemory memory() const {
    PointStoreMemory m;
    m.points_bytes = pts.capacity() * sizeof(Vec3f) + alive.capacity();
    m.voxel_bytes = voxels.bucket_count() * sizeof(void*) +
                    voxels.size() * (sizeof(std::pair<const std::uint64_t, std::uint32_t>) + 2 * sizeof(void*));
    if (tree) {
      // per point: treeIndex (int) + vAcc (uint32) + a share of the nodes (leaf size 16:
      // ~2 nodes per 16 points, ~48 bytes each) + the removed-point set of the lazy deletion
      m.index_bytes = pts.size() * (sizeof(int) + sizeof(std::uint32_t) + 6) + deleted * 3 * sizeof(void*);
    }
    return m;
  }
};

LocalPointStore::LocalPointStore(const PointStoreConfig& config) {
  config.validate();
  impl_ = std::make_unique<Impl>(config);
}
LocalPointStore::~LocalPointStore() = default;
LocalPointStore::LocalPointStore(LocalPointStore&&) noexcept = default;
LocalPointStore& LocalPointStore::operator=(LocalPointStore&&) noexcept = default;

std::size_t LocalPointStore::insert(const std::vector<Vec3f>& points) { return impl_->insert(points); }
std::size_t LocalPointStore::removeOutside(const Aabb& box_w) {
  return impl_->removeIf([&](const Vec3f& p) { return !box_w.contains(p.cast<double>()); });
}
std::size_t LocalPointStore::removeInside(const Aabb& box_w) {
  return impl_->removeIf([&](const Vec3f& p) { return box_w.contains(p.cast<double>()); });
}
void LocalPointStore::clear() { impl_ = std::make_unique<Impl>(impl_->cfg); }
std::vector<Vec3f> LocalPointStore::radiusSearch(const Vec3f& q, float radius_m) const {
  if (!q.allFinite() || !std::isfinite(radius_m) || radius_m < 0.0f) return {};
  return impl_->radius(q, radius_m);
}
std::vector<Vec3f> LocalPointStore::nearestK(const Vec3f& q, std::size_t k) const {
  if (!q.allFinite()) return {};
  return impl_->knn(q, k);
}
std::size_t LocalPointStore::size() const { return impl_->voxels.size(); }
std::vector<Vec3f> LocalPointStore::points() const {
  std::vector<Vec3f> out;
  out.reserve(impl_->voxels.size());
  for (const auto& [key, i] : impl_->voxels) out.push_back(impl_->pts[i]);
  return out;
}
PointStoreMemory LocalPointStore::memoryBytes() const { return impl_->memory(); }
const PointStoreConfig& LocalPointStore::config() const { return impl_->cfg; }

}  // namespace slider::sliding_map

#pragma GCC diagnostic pop
