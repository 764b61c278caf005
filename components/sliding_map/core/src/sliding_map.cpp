#include "slider/sliding_map/sliding_map.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace slider::sliding_map {
namespace {

// Global indices are packed 21 bits per axis: |idx| < 2^20 cells (105 km at 0.1 m).
constexpr int kKeyBits = 21;
constexpr std::int64_t kKeyOffset = std::int64_t{1} << (kKeyBits - 1);
constexpr std::uint64_t kKeyMask = (std::uint64_t{1} << kKeyBits) - 1;

std::uint64_t packKey(const Vec3i& i) {
  auto f = [](int v) { return static_cast<std::uint64_t>(static_cast<std::int64_t>(v) + kKeyOffset) & kKeyMask; };
  return (f(i.x()) << (2 * kKeyBits)) | (f(i.y()) << kKeyBits) | f(i.z());
}
Vec3i unpackKey(std::uint64_t k) {
  auto g = [](std::uint64_t v) { return static_cast<int>(static_cast<std::int64_t>(v & kKeyMask) - kKeyOffset); };
  return {g(k >> (2 * kKeyBits)), g(k >> kKeyBits), g(k)};
}
void pushIdx(std::vector<std::int32_t>& v, const Vec3i& i) { v.insert(v.end(), {i.x(), i.y(), i.z()}); }
bool lexLess(const Vec3i& p, const Vec3i& q) {
  return std::lexicographical_compare(p.data(), p.data() + 3, q.data(), q.data() + 3);
}

}  // namespace

Vec3i SlidingMapConfig::windowCells() const {
  Vec3i c;
  for (int ax = 0; ax < 3; ++ax)
    c[ax] = 2 * static_cast<int>(std::lround(window_size_m[ax] / (2.0 * resolution_m))) + 1;
  return c;
}

void SlidingMapConfig::validate() const {
  auto bad = [](const std::string& field, const std::string& rule) {
    throw std::invalid_argument("SlidingMapConfig." + field + " " + rule);
  };
  if (!std::isfinite(resolution_m) || resolution_m <= 0.0 || resolution_m > 1.0) bad("resolution_m", "must be in (0, 1]");
  for (int ax = 0; ax < 3; ++ax)
    if (!std::isfinite(window_size_m[ax]) || window_size_m[ax] < resolution_m)
      bad("window_size_m", "must be finite and >= resolution_m on every axis");
  const Vec3i cells = windowCells();
  if (cells.maxCoeff() > map::SlidingIndex::kMaxCellsPerAxis ||
      static_cast<std::int64_t>(cells.x()) * cells.y() * cells.z() > map::SlidingIndex::kMaxCells)
    bad("window_size_m", "gives too many cells");
  if (!std::isfinite(inflation_radius_m) || inflation_radius_m < 0.0 || inflation_radius_m > 2.4 ||
      inflation_radius_m / resolution_m > 25.0)
    bad("inflation_radius_m", "must be in [0, 2.4] and <= 25 cells");
  const double half_min = 0.5 * window_size_m.minCoeff();
  if (!std::isfinite(slide_threshold_m) || slide_threshold_m <= 0.0 || slide_threshold_m > half_min)
    bad("slide_threshold_m", "must be in (0, half the smallest window edge]");
  if (hits_to_occupy < 1 || hits_to_occupy > 15) bad("hits_to_occupy", "must be in [1, 15]");
  if (misses_to_clear < 0 || misses_to_clear > 16) bad("misses_to_clear", "must be in [0, 16]");
  if (!std::isfinite(max_range_m) || max_range_m <= 0.0 || max_range_m > 200.0) bad("max_range_m", "must be in (0, 200]");
  if (!std::isfinite(min_range_m) || min_range_m < 0.0 || min_range_m >= max_range_m)
    bad("min_range_m", "must be in [0, max_range_m)");
  try {
    point_store.validate();
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("SlidingMapConfig.") + e.what());
  }
}

namespace {
const SlidingMapConfig& validated(const SlidingMapConfig& c) {
  c.validate();
  return c;
}
}  // namespace

SlidingMap::SlidingMap(const SlidingMapConfig& config)
    : config_(validated(config)),
      grid_(config.resolution_m, config.windowCells(), Vec3i::Zero(), config.inflation_radius_m),
      counters_(grid_.index().cellCount(), 0),
      count_cap_(static_cast<std::uint8_t>(config.hits_to_occupy + std::max(config.misses_to_clear, 1) - 1)),
      store_(config.point_store),
      store_filter_(config.point_store.leaf_m == config.resolution_m) {}

void SlidingMap::noteChange(const Vec3i& idx_g, bool was_occupied) {
  changes_.try_emplace(packKey(idx_g), was_occupied);  // keeps the state at the last update
}

SlideStats SlidingMap::slideTo(const Vec3i& center_g) {
  SlideStats s;
  if (center_g == grid_.index().center()) return s;
  s.slid = true;
  grid_.slideTo(
      center_g,
      [&](const Vec3i& c) {
        noteChange(c, true);
        ++s.cells_cleared;
      },
      [&](std::size_t addr, std::size_t len) {  // hit counters of the slots that left
        std::fill_n(counters_.begin() + static_cast<std::ptrdiff_t>(addr), len, std::uint8_t{0});
      });
  const map::SlidingIndex& idx = grid_.index();
  if (config_.point_store_enabled && !config_.point_store_global) s.points_removed = store_.removeOutside(idx.bounds());
  return s;
}

SlideStats SlidingMap::updatePosition(const Vec3& p_w) {
  if (!p_w.allFinite()) return {};
  const Vec3i target = grid_.index().toGlobal(p_w);
  if ((target.cwiseAbs().array() >= static_cast<int>(kKeyOffset) - grid_.index().size().array()).any()) return {};
  const Vec3 centre_w = grid_.index().cellCenter(grid_.index().center());
  if (positioned_ && (p_w - centre_w).norm() <= config_.slide_threshold_m) return {};
  positioned_ = true;
  return slideTo(target);
}

ScanInsertStats SlidingMap::insertScan(const core::LidarScan& scan) {
  ScanInsertStats st;
  st.points_in = scan.size();
  const Vec3 origin = scan.sensor_pose_w.position;
  if (!origin.allFinite() || !scan.sensor_pose_w.orientation.coeffs().allFinite()) {
    st.rejected = true;
    st.reason = "sensor_pose_w is not finite";
    return st;
  }
  if (scan.xyz_w.size() % 3 != 0) {
    st.rejected = true;
    st.reason = "xyz_w length is not a multiple of 3";
    return st;
  }
  st.slid = updatePosition(origin).slid;
  const map::SlidingIndex& idx = grid_.index();
  double max_range = config_.max_range_m;
  if (std::isfinite(scan.max_range_m) && scan.max_range_m > 0.0f) max_range = std::min(max_range, double{scan.max_range_m});
  const double min2 = config_.min_range_m * config_.min_range_m, max2 = max_range * max_range;
  const bool raycast = config_.misses_to_clear > 0;
  touched_.clear();
  store_batch_.clear();
  std::vector<Vec3> ray_ends;
  for (std::size_t i = 0; i < scan.size(); ++i) {
    const Vec3f pf = scan.point(i);
    if (!pf.allFinite()) {
      ++st.dropped_nan;
      continue;
    }
    const Vec3 p = pf.cast<double>();
    const double d2 = (p - origin).squaredNorm();
    if (d2 < min2) {
      ++st.dropped_too_close;
      continue;
    }
    if (d2 > max2) {
      ++st.dropped_out_of_range;
      continue;
    }
    const Vec3i c = idx.toGlobal(p);
    if (!idx.inWindow(c)) {
      ++st.dropped_out_of_window;
      continue;
    }
    ++st.points_used;
    const auto a = static_cast<std::uint32_t>(idx.address(c));
    if ((counters_[a] & kHitFlag) == 0) {
      counters_[a] |= kHitFlag;
      touched_.push_back(a);
      ++st.cells_hit;
    }
    if (raycast) ray_ends.push_back(p);
    // Point store pre-filter: when its leaf equals the cell size, one point per cell is all
    // it keeps, so only the first point of a cell is offered (saves the hash look-ups).
    if (config_.point_store_enabled) {
      if (!store_filter_) {
        store_batch_.push_back(pf);
      } else if ((counters_[a] & kStoredFlag) == 0) {
        counters_[a] |= kStoredFlag;
        store_batch_.push_back(pf);
      }
    }
  }
  if (raycast) {
    for (const Vec3& p : ray_ends) {
      const Vec3i end = idx.toGlobal(p);
      grid_.walk(origin, p, [&](const Vec3i& c, double, std::size_t addr) {
        if (c == end) return true;
        const auto a = static_cast<std::uint32_t>(addr);
        if ((counters_[a] & (kHitFlag | kMissFlag)) == 0) {
          counters_[a] |= kMissFlag;
          touched_.push_back(a);
          ++st.cells_missed;
        }
        return false;
      });
    }
  }
  const int n_occ = config_.hits_to_occupy;
  for (const std::uint32_t a : touched_) {
    const std::uint8_t c = counters_[a];
    const std::uint8_t keep = c & kStoredFlag;
    const int before = c & kCountMask;
    int after = before;
    if ((c & kHitFlag) != 0) after = std::min(before + 1, int{count_cap_});
    else if ((c & kMissFlag) != 0 && before > 0) after = before - 1;
    counters_[a] = static_cast<std::uint8_t>(after | keep);
    const bool was = before >= n_occ, now = after >= n_occ;
    if (was == now) continue;
    const Vec3i g = idx.localToGlobal(idx.addressToLocal(a));
    if (now) {
      grid_.setOccupied(g);
      ++st.cells_occupied;
    } else {
      grid_.clearOccupied(g);
      ++st.cells_cleared;
    }
    noteChange(g, was);
  }
  if (config_.point_store_enabled) st.points_stored = store_.insert(store_batch_);
  return st;
}

core::MapUpdate SlidingMap::takeUpdate(core::TimeNs stamp_ns, bool keyframe) {
  core::MapUpdate u;
  u.stamp_ns = stamp_ns;
  u.seq = seq_++;
  u.keyframe = keyframe;
  u.resolution_m = grid_.index().resolution();
  u.window_size_i = grid_.index().size();
  u.window_center_i = grid_.index().center();
  u.inflation_radius_m = grid_.inflationRadius();
  if (keyframe) {
    const auto cells = grid_.occupiedCells();
    u.occupied_added.reserve(3 * cells.size());
    for (const Vec3i& c : cells) pushIdx(u.occupied_added, c);
  } else {
    std::vector<Vec3i> added, removed;
    for (const auto& [key, was] : changes_) {
      const Vec3i c = unpackKey(key);
      const bool now = grid_.occupiedAt(c);
      if (now && !was) added.push_back(c);
      else if (!now && was && grid_.index().inWindow(c)) removed.push_back(c);
      // !now && was && outside: the replica's slide clears it
    }
    std::sort(added.begin(), added.end(), lexLess);
    std::sort(removed.begin(), removed.end(), lexLess);
    u.occupied_added.reserve(3 * added.size());
    u.occupied_removed.reserve(3 * removed.size());
    for (const Vec3i& c : added) pushIdx(u.occupied_added, c);
    for (const Vec3i& c : removed) pushIdx(u.occupied_removed, c);
  }
  changes_.clear();
  return u;
}

SlidingMapMemory SlidingMap::memoryBytes() const {
  SlidingMapMemory m;
  const map::GridMemory g = grid_.memoryBytes();
  m.occupancy_bytes = g.occupancy_bytes;
  m.inflation_bytes = g.inflation_bytes;
  m.counters_bytes = counters_.capacity() + touched_.capacity() * sizeof(std::uint32_t);
  m.changes_bytes = changes_.bucket_count() * sizeof(void*) +
                    changes_.size() * (sizeof(std::pair<const std::uint64_t, bool>) + 2 * sizeof(void*));
  m.point_store = store_.memoryBytes();
  return m;
}

}  // namespace slider::sliding_map
