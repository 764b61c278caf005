#include "slider/core/seen_floor.h"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace slider::core {

void SeenFloorConfig::validate() const {
  auto bad = [](const std::string& what) { throw std::invalid_argument("SeenFloorConfig." + what); };
  if (!(column_m > 0.05 && column_m <= 5.0)) bad("column_m must be in (0.05, 5] m");
  if (!(range_m > 0.0 && range_m <= 100.0)) bad("range_m must be in (0, 100] m");
  if (!(min_elevation_deg >= -89.0 && min_elevation_deg <= 0.0)) bad("min_elevation_deg must be in [-89, 0] deg");
  if (!(clearance_m >= -10.0 && clearance_m <= 10.0)) bad("clearance_m must be in [-10, 10] m");
}

SeenFloor::SeenFloor(const SeenFloorConfig& cfg) : cfg_(cfg) {
  cfg_.validate();
  slope_ = std::tan(-cfg_.min_elevation_deg * M_PI / 180.0);
}

float& SeenFloor::slot(std::int64_t cx, std::int64_t cy) {
  const std::int64_t tx = tileOf(cx), ty = tileOf(cy);
  auto [it, inserted] = tiles_.try_emplace(tileKey(tx, ty));
  if (inserted) it->second.fill(std::numeric_limits<float>::infinity());
  return it->second[static_cast<std::size_t>((cy - ty * kTile) * kTile + (cx - tx * kTile))];
}

void SeenFloor::addSensorPose(const Vec3& q) {
  if (!allFinite(q)) throw std::invalid_argument("SeenFloor::addSensorPose: sensor position is not finite");
  last_key_ = std::numeric_limits<std::int64_t>::min();
  last_tile_ = nullptr;
  const double c = cfg_.column_m, r = cfg_.range_m;
  const std::int64_t x0 = column(q.x() - r), x1 = column(q.x() + r);
  const std::int64_t y0 = column(q.y() - r), y1 = column(q.y() + r);
  for (std::int64_t cy = y0; cy <= y1; ++cy) {
    const double lo_y = static_cast<double>(cy) * c, hi_y = lo_y + c;
    const double near_y = std::clamp(q.y(), lo_y, hi_y) - q.y();
    const double far_y = std::max(std::abs(lo_y - q.y()), std::abs(hi_y - q.y()));
    for (std::int64_t cx = x0; cx <= x1; ++cx) {
      const double lo_x = static_cast<double>(cx) * c, hi_x = lo_x + c;
      const double far_x = std::max(std::abs(lo_x - q.x()), std::abs(hi_x - q.x()));
      if (far_x * far_x + far_y * far_y > r * r) continue;  // part of the column out of range
      const double near_x = std::clamp(q.x(), lo_x, hi_x) - q.x();
      const auto z = static_cast<float>(q.z() - slope_ * std::sqrt(near_x * near_x + near_y * near_y));
      float& f = slot(cx, cy);
      f = std::min(f, z);
    }
  }
  // The robot body was at q, so its own column is free down to q.z - clearance_m: hovering,
  // turning on the spot and the start pose are allowed (a descent there is not).
  if (cfg_.clearance_m > 0.0) {
    float& f = slot(column(q.x()), column(q.y()));
    const double own = q.z() - cfg_.clearance_m;
    auto own_f = static_cast<float>(own);
    if (static_cast<double>(own_f) > own) own_f = std::nextafter(own_f, -std::numeric_limits<float>::infinity());
    f = std::min(f, own_f);  // rounded down: allows(q) holds exactly
  }
}

void SeenFloor::forgetOutside(const Aabb& box_w) {
  last_key_ = std::numeric_limits<std::int64_t>::min();
  last_tile_ = nullptr;
  if (box_w.empty()) {
    tiles_.clear();
    return;
  }
  // Columns entirely inside: [cx0, cx1] x [cy0, cy1].
  const double c = cfg_.column_m;
  const auto cx0 = static_cast<std::int64_t>(std::ceil(box_w.min.x() / c)), cx1 = column(box_w.max.x()) - 1;
  const auto cy0 = static_cast<std::int64_t>(std::ceil(box_w.min.y() / c)), cy1 = column(box_w.max.y()) - 1;
  for (auto it = tiles_.begin(); it != tiles_.end();) {
    const std::int64_t tx = it->first >> 32, ty = static_cast<std::int32_t>(it->first & 0xffffffffLL);
    const std::int64_t bx = tx * kTile, by = ty * kTile;
    if (bx + kTile - 1 < cx0 || bx > cx1 || by + kTile - 1 < cy0 || by > cy1) {
      it = tiles_.erase(it);
      continue;
    }
    if (bx < cx0 || bx + kTile - 1 > cx1 || by < cy0 || by + kTile - 1 > cy1)
      for (int j = 0; j < kTile; ++j)
        for (int i = 0; i < kTile; ++i)
          if (bx + i < cx0 || bx + i > cx1 || by + j < cy0 || by + j > cy1)
            it->second[static_cast<std::size_t>(j * kTile + i)] = std::numeric_limits<float>::infinity();
    ++it;
  }
}

float SeenFloor::floorAt(double x, double y) const {
  const std::int64_t cx = column(x), cy = column(y);
  const std::int64_t tx = tileOf(cx), ty = tileOf(cy);
  const std::int64_t key = tileKey(tx, ty);
  if (key != last_key_) {
    const auto it = tiles_.find(key);
    last_key_ = key;
    last_tile_ = it == tiles_.end() ? nullptr : &it->second;
  }
  if (last_tile_ == nullptr) return std::numeric_limits<float>::infinity();
  return (*last_tile_)[static_cast<std::size_t>((cy - ty * kTile) * kTile + (cx - tx * kTile))];
}

std::size_t SeenFloor::bytes() const {
  // Tile payload + key + hash node overhead (two pointers) + bucket array.
  return tiles_.size() * (sizeof(Tile) + sizeof(std::int64_t) + 2 * sizeof(void*)) + tiles_.bucket_count() * sizeof(void*);
}

}  // namespace slider::core
