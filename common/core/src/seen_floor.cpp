#include "slider/core/seen_floor.h"

#include "slider/core/occupancy_query.h"
#include "slider/core/parallel.h"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace slider::core {

void SeenFloorConfig::validate() const {
  auto bad = [](const std::string& what) { throw std::invalid_argument("SeenFloorConfig." + what); };
  if (!(column_m > 0.05 && column_m <= 5.0)) bad("column_m must be in (0.05, 5] m");
  if (!(range_m > 0.0 && range_m <= 100.0)) bad("range_m must be in (0, 100] m");
  if (!(min_elevation_deg >= -89.0 && min_elevation_deg <= 0.0)) bad("min_elevation_deg must be in [-89, 0] deg");
  if (!(max_elevation_deg > 0.0 && max_elevation_deg <= 89.0)) bad("max_elevation_deg must be in (0, 89] deg");
  if (!(clearance_m >= -10.0 && clearance_m <= 10.0)) bad("clearance_m must be in [-10, 10] m");
  if (azimuth_rays < 8 || azimuth_rays > 7200) bad("azimuth_rays must be in [8, 7200]");
  if (threads < 1 || threads > 8) bad("threads must be in [1, 8]");
  if (!(sweep_delay_s >= 0.0 && sweep_delay_s <= 10.0)) bad("sweep_delay_s must be in [0, 10] s");
  if (!(occluder_margin_m >= 0.0 && occluder_margin_m <= 5.0)) bad("occluder_margin_m must be in [0, 5] m");
}

SeenFloor::SeenFloor(const SeenFloorConfig& cfg) : cfg_(cfg) {
  cfg_.validate();
  scratch_.resize(static_cast<std::size_t>(cfg_.threads));
  slope_ = std::tan(-cfg_.min_elevation_deg * M_PI / 180.0);
  slope_up_ = std::tan(cfg_.max_elevation_deg * M_PI / 180.0);
}

SeenFloor::Span& SeenFloor::slot(std::int64_t cx, std::int64_t cy) {
  const std::int64_t tx = tileOf(cx), ty = tileOf(cy);
  auto [it, inserted] = tiles_.try_emplace(tileKey(tx, ty));
  if (inserted) it->second.fill(Span{});
  return it->second[static_cast<std::size_t>((cy - ty * kTile) * kTile + (cx - tx * kTile))];
}

bool SeenFloor::withinRange(std::int64_t cx, std::int64_t cy, const Vec3& q) const {
  const double c = cfg_.column_m, lo_x = static_cast<double>(cx) * c, lo_y = static_cast<double>(cy) * c;
  const double far_x = std::max(std::abs(lo_x - q.x()), std::abs(lo_x + c - q.x()));
  const double far_y = std::max(std::abs(lo_y - q.y()), std::abs(lo_y + c - q.y()));
  return far_x * far_x + far_y * far_y <= cfg_.range_m * cfg_.range_m;
}

float SeenFloor::spanTop(std::int64_t cx, std::int64_t cy, const Vec3& q) const {
  const double c = cfg_.column_m, lo_x = static_cast<double>(cx) * c, lo_y = static_cast<double>(cy) * c;
  const double near_x = std::clamp(q.x(), lo_x, lo_x + c) - q.x(), near_y = std::clamp(q.y(), lo_y, lo_y + c) - q.y();
  const double far_x = std::max(std::abs(lo_x - q.x()), std::abs(lo_x + c - q.x()));
  const double far_y = std::max(std::abs(lo_y - q.y()), std::abs(lo_y + c - q.y()));
  const double up = slope_up_ * std::sqrt(near_x * near_x + near_y * near_y);
  const double by_range = std::sqrt(std::max(0.0, cfg_.range_m * cfg_.range_m - far_x * far_x - far_y * far_y));
  return static_cast<float>(q.z() + std::min(up, by_range));
}

void SeenFloor::merge(Span& s, float lo, float hi) {
  if (!(lo <= hi)) return;
  if (s.lo <= s.hi && lo <= s.hi && hi >= s.lo) {
    s.lo = std::min(s.lo, lo);
    s.hi = std::max(s.hi, hi);
  } else {
    s = Span{lo, hi};
  }
}

void SeenFloor::addSensorPose(const Vec3& q, const OccupancyQuery* occluders) {
  if (!allFinite(q)) throw std::invalid_argument("SeenFloor::addSensorPose: sensor position is not finite");
  invalidateCaches();
  if (occluders != nullptr) sweepOccluded(q, *occluders);
  else sweepCone(q);
  addBody(q);
}

void SeenFloor::sweepCone(const Vec3& q) {
  const double c = cfg_.column_m, r = cfg_.range_m;
  const std::int64_t x0 = column(q.x() - r), x1 = column(q.x() + r);
  const std::int64_t y0 = column(q.y() - r), y1 = column(q.y() + r);
  for (std::int64_t cy = y0; cy <= y1; ++cy) {
    const double lo_y = static_cast<double>(cy) * c, hi_y = lo_y + c;
    const double near_y = std::clamp(q.y(), lo_y, hi_y) - q.y();
    for (std::int64_t cx = x0; cx <= x1; ++cx) {
      if (!withinRange(cx, cy, q)) continue;
      const double lo_x = static_cast<double>(cx) * c, hi_x = lo_x + c;
      const double near_x = std::clamp(q.x(), lo_x, hi_x) - q.x();
      const auto z = static_cast<float>(q.z() - slope_ * std::sqrt(near_x * near_x + near_y * near_y));
      merge(slot(cx, cy), z, spanTop(cx, cy, q));
    }
  }
}

void SeenFloor::sweepOccluded(const Vec3& q, const OccupancyQuery& occ) {
  const double r = cfg_.range_m, res = occ.resolution();
  const std::int64_t x0 = column(q.x() - r), y0 = column(q.y() - r);
  const std::int64_t nx = column(q.x() + r) - x0 + 1, ny = column(q.y() + r) - y0 + 1;
  auto at = [&](double x, double y) {
    return static_cast<std::size_t>((column(y) - y0) * nx + (column(x) - x0));
  };
  const auto k_top = static_cast<std::int64_t>(std::floor(q.z() / res));  // the cell holding the sensor height
  // Each map column is asked once per pose (rays overlap near the sensor: 720 rays meet a cell
  // ring of 2 pi h / res cells): its highest occupied cell from k_top down to k_min and its
  // lowest from k_top + 1 up to k_max, bounds of every ray's ranges (the lowest beam never
  // descends below -slope_, the highest never rises above slope_up_; a cell of slack).
  const double reach = 0.71 * res;  // a cell's faces extend this far beyond the step point
  const double margin = cfg_.occluder_margin_m;
  const auto k_min = static_cast<int>(std::floor((q.z() - r * slope_ - margin) / res)) - 1;
  const auto k_max = static_cast<int>(std::floor((q.z() + (r + reach) * slope_up_) / res)) + 1;
  const auto gx0 = static_cast<std::int64_t>(std::floor((q.x() - r) / res)) - 1;
  const auto gy0 = static_cast<std::int64_t>(std::floor((q.y() - r) / res)) - 1;
  const auto gn = static_cast<std::int64_t>(std::ceil(2.0 * r / res)) + 3;
  for (SweepScratch& sc : scratch_) {
    sc.claim.assign(static_cast<std::size_t>(nx * ny), -std::numeric_limits<float>::infinity());
    sc.claim_top.assign(static_cast<std::size_t>(nx * ny), std::numeric_limits<float>::infinity());
    sc.shadow.assign(static_cast<std::size_t>(nx * ny), 0);
    if (sc.memo.size() != static_cast<std::size_t>(gn * gn)) {
      sc.memo.assign(static_cast<std::size_t>(gn * gn), ColumnMemo{});
      sc.generation = 0;
    }
    if (++sc.generation == 0) {  // wrapped: forget every slot
      for (auto& m : sc.memo) m.generation = 0;
      sc.generation = 1;
    }
    sc.lowest_below = std::numeric_limits<int>::max();
  }
  auto columnAt = [&](SweepScratch& sc, double x, double y) -> const ColumnMemo& {
    const auto gx = static_cast<std::int64_t>(std::floor(x / res)) - gx0, gy = static_cast<std::int64_t>(std::floor(y / res)) - gy0;
    ColumnMemo& m = sc.memo[static_cast<std::size_t>(std::clamp<std::int64_t>(gy, 0, gn - 1) * gn + std::clamp<std::int64_t>(gx, 0, gn - 1))];
    if (m.generation != sc.generation) {
      m.generation = sc.generation;
      const auto below = occ.firstOccupiedInColumn(x, y, static_cast<int>(k_top), k_min);
      const auto above = occ.firstOccupiedInColumn(x, y, static_cast<int>(k_top) + 1, k_max);
      m.below = below ? *below : std::numeric_limits<int>::min();
      if (below && *below < k_top) sc.lowest_below = std::min(sc.lowest_below, *below);  // one at the sensor's height ends the rays
      m.above = above ? *above : std::numeric_limits<int>::max();
    }
    return m;
  };
  // The tan of the beam that clears height dz (relative to the sensor) over a whole cell whose
  // centre is h away: its nearest edge when the beam must rise, its farthest when it may fall.
  // over: the beam passes above dz (a floor), else below it (a ceiling).
  auto clearing = [&](double dz, double h, bool over) {
    const double d_far = h + reach, d_near = std::max(h - reach, 1e-3);
    return over ? dz / (dz > 0.0 ? d_near : d_far) : dz / (dz >= 0.0 ? d_far : d_near);
  };
  // level_behind_occluders: the claim behind a cell at the sensor's height, the pose's level.
  const auto level_lo = static_cast<float>(q.z() - std::max(cfg_.clearance_m, 0.0));
  const auto level_hi = static_cast<float>(q.z());
  auto sweepRays = [&](SweepScratch& sc, int a_begin, int a_end) {
    std::vector<float>& claim = sc.claim;
    std::vector<float>& claim_top = sc.claim_top;
    std::vector<std::uint8_t>& shadow = sc.shadow;
    for (int a = a_begin; a < a_end; ++a) {
      const double az = 2.0 * M_PI * (a + 0.5) / cfg_.azimuth_rays;
      const double dx = std::cos(az), dy = std::sin(az);
      double t_low = -slope_;     // tan of the lowest beam that has passed over every obstacle so far
      double t_high = slope_up_;  // tan of the highest beam that has passed under every obstacle so far
      double behind = -std::numeric_limits<double>::infinity();  // the claims' floor behind the obstacles passed
      bool ended = false, level = false;
      for (double h = 0.5 * res; h <= r; h += res) {
        const double x = q.x() + h * dx, y = q.y() + h * dy;
        const std::size_t i = at(x, y);
        auto claimLevel = [&] {
          claim[i] = std::max(claim[i], level_lo);
          claim_top[i] = std::min(claim_top[i], level_hi);
        };
        if (level) {
          claimLevel();
          continue;
        }
        if (ended) {
          shadow[i] = 1;
          continue;
        }
        // The highest occupied cell from the sensor height down to as deep under the lowest beam
        // as that beam can still descend: a cell at the sensor's height ends the ray (nothing
        // behind a trunk is claimed; with level_behind_occluders the pose's level), one up to
        // the beam raises the lowest beam to pass a cell over its top (as the inflation's
        // cell), and behind any of them no claim goes under its top + occluder_margin_m. A roof
        // is met only at the -7 deg beam's grazing incidence, a return per square metre or so
        // that seldom makes a cell (2 hits occupy), its wall face at a steep one: the wall is in
        // the map, the roof beyond it often is not (campus seed 1, 1364 s: claims from 141 s,
        // 1.1 m over a roof edge at 9.0 m whose wall the map held to 8.9 m, reached 8.5 m over
        // the roof; the map held none of it).
        const auto k_low = static_cast<std::int64_t>(std::floor((q.z() + h * t_low) / res));
        const auto k_deep = cfg_.floor_behind_occluders
                                ? static_cast<std::int64_t>(std::floor((q.z() + h * t_low - (r - h) * slope_ - margin) / res))
                                : k_low;
        const ColumnMemo& col = columnAt(sc, x, y);
        if (col.below >= std::min(k_deep, k_top)) {  // the highest occupied cell in [min(k_deep, k_top), k_top]
          const std::int64_t k = col.below;
          if (k == k_top) {
            if (cfg_.level_behind_occluders) {
              level = true;
              claimLevel();
              continue;
            }
            ended = true;
          } else {
            if (k >= k_low) t_low = std::max(t_low, clearing(static_cast<double>(k + 2) * res - q.z(), h, true));
            if (cfg_.floor_behind_occluders) behind = std::max(behind, static_cast<double>(k + 1) * res + margin);
          }
        }
        // The lowest occupied cell between the sensor height and the highest beam lowers the
        // highest beam to pass a cell under its bottom: beams do not reach through a crown or a
        // roof (campus seed 1, 53.9 s: poses under a crown claimed its unseen side up to 15 m).
        if (!ended && t_high > 0.0) {
          const auto k_high = static_cast<std::int64_t>(std::floor((q.z() + (h + reach) * t_high) / res));
          if (k_high > k_top && col.above <= k_high)  // the lowest occupied cell in [k_top + 1, k_high]
            t_high = std::min(t_high, clearing(static_cast<double>(col.above - 1) * res - q.z(), h, false));
        }
        if (ended || t_high < t_low) {  // no beam passes on
          ended = true;
          shadow[i] = 1;
          continue;
        }
        claim[i] = std::max(claim[i], static_cast<float>(std::max(q.z() + h * t_low, behind)));
        const double d_top = t_high >= 0.0 ? std::max(h - reach, 0.0) : h + reach;  // the beam's lowest point over the cell
        claim_top[i] = std::min(claim_top[i], static_cast<float>(q.z() + d_top * t_high));
      }
    }
  };
  // The rays in contiguous shares, one per thread (the first on this one), then the shares
  // merged into the first scratch.
  const int n_threads = static_cast<int>(scratch_.size());
  const int rays = cfg_.azimuth_rays;
  core::runOnThreads(n_threads, [&](int t) {
    sweepRays(scratch_[static_cast<std::size_t>(t)], rays * t / n_threads, rays * (t + 1) / n_threads);
  });
  if (n_threads > 1) {
    SweepScratch& all = scratch_[0];
    for (std::size_t t = 1; t < scratch_.size(); ++t) {
      const SweepScratch& sc = scratch_[t];
      for (std::size_t k = 0; k < all.claim.size(); ++k) {
        all.claim[k] = std::max(all.claim[k], sc.claim[k]);
        all.claim_top[k] = std::min(all.claim_top[k], sc.claim_top[k]);
        all.shadow[k] = static_cast<std::uint8_t>(all.shadow[k] | sc.shadow[k]);
      }
      all.lowest_below = std::min(all.lowest_below, sc.lowest_below);
    }
  }
  const std::vector<float>& claim = scratch_[0].claim;
  const std::vector<float>& claim_top = scratch_[0].claim_top;
  const std::vector<std::uint8_t>& shadow = scratch_[0].shadow;
  const int lowest_below = scratch_[0].lowest_below;
  const float lowest_surface = cfg_.floor_at_lowest_surface && lowest_below != std::numeric_limits<int>::max()
                                   ? static_cast<float>(static_cast<double>(lowest_below + 1) * res)
                                   : -std::numeric_limits<float>::infinity();
  for (std::int64_t j = 0; j < ny; ++j) {
    for (std::int64_t i = 0; i < nx; ++i) {
      const auto k = static_cast<std::size_t>(j * nx + i);
      if (shadow[k] || !std::isfinite(claim[k]) || !withinRange(x0 + i, y0 + j, q)) continue;
      merge(slot(x0 + i, y0 + j), std::max(claim[k], lowest_surface), std::min(claim_top[k], spanTop(x0 + i, y0 + j, q)));
    }
  }
}

template <class F>
bool SeenFloor::forEachBodyColumn(const Vec3& p, F&& f) const {
  const double rad = std::max(cfg_.clearance_m, 0.0), c = cfg_.column_m;
  const std::int64_t x0 = column(p.x() - rad), x1 = column(p.x() + rad);
  const std::int64_t y0 = column(p.y() - rad), y1 = column(p.y() + rad);
  for (std::int64_t cy = y0; cy <= y1; ++cy) {
    const double lo_y = static_cast<double>(cy) * c;
    const double dy = std::clamp(p.y(), lo_y, lo_y + c) - p.y();
    for (std::int64_t cx = x0; cx <= x1; ++cx) {
      const double lo_x = static_cast<double>(cx) * c;
      const double dx = std::clamp(p.x(), lo_x, lo_x + c) - p.x();
      if (dx * dx + dy * dy > rad * rad) continue;  // a corner column the disc misses
      if (!f(cx, cy)) return false;
    }
  }
  return true;
}

void SeenFloor::invalidateCaches() {
  last_key_ = std::numeric_limits<std::int64_t>::min();
  last_tile_ = nullptr;
  last_disc_valid_ = false;
}

SeenFloor::Span SeenFloor::discSpan(double x, double y) const {
  const double rad = std::max(cfg_.clearance_m, 0.0), c = cfg_.column_m;
  const Vec3 p(x, y, 0.0);
  Span all{-std::numeric_limits<float>::infinity(), std::numeric_limits<float>::infinity()};
  auto meet = [&](std::int64_t cx, std::int64_t cy) {
    const Span s = spanAt((static_cast<double>(cx) + 0.5) * c, (static_cast<double>(cy) + 0.5) * c);
    all.lo = std::max(all.lo, s.lo);
    all.hi = std::min(all.hi, s.hi);
    return true;
  };
  DiscKey key{column(x - rad), column(y - rad), column(x + rad), column(y + rad), 0};
  const std::int64_t nx = key.x1 - key.x0 + 1, ny = key.y1 - key.y0 + 1;
  if (nx * ny > 64) {  // a disc over many columns: no cache
    forEachBodyColumn(p, meet);
    return all;
  }
  forEachBodyColumn(p, [&](std::int64_t cx, std::int64_t cy) {
    key.mask |= std::uint64_t{1} << static_cast<unsigned>((cy - key.y0) * nx + (cx - key.x0));
    return true;
  });
  if (!last_disc_valid_ || !(key == last_disc_)) {
    for (std::int64_t j = 0; j < ny; ++j)
      for (std::int64_t i = 0; i < nx; ++i)
        if (key.mask >> static_cast<unsigned>(j * nx + i) & 1U) meet(key.x0 + i, key.y0 + j);
    last_disc_ = key;
    last_disc_span_ = all;
    last_disc_valid_ = true;
  }
  return last_disc_span_;
}

bool SeenFloor::allows(const Vec3& p) const {
  const Span s = discSpan(p.x(), p.y());
  const double bottom = p.z() - cfg_.clearance_m;
  return bottom >= static_cast<double>(s.lo) && bottom <= static_cast<double>(s.hi);
}

bool SeenFloor::allowsBox(const Aabb& b, double step) const {
  if (!b.min.allFinite() || !b.max.allFinite()) return false;
  const BoxLattice l(b, step);
  const double rad = std::max(cfg_.clearance_m, 0.0), c = cfg_.column_m;
  // forEachBodyColumn per axis: the columns column(v - rad) .. column(v + rad) of each sample
  // v, each with its least squared distance to a sample that reaches it. A column is touched
  // by some point's disc when its x and y least distances add up to at most rad^2.
  auto axis = [&](int k, std::vector<double>& d2) {
    const std::int64_t c0 = column(l.at(k, 0) - rad), c1 = column(l.at(k, l.n[k]) + rad);
    d2.assign(static_cast<std::size_t>(c1 - c0 + 1), std::numeric_limits<double>::infinity());
    for (int i = 0; i <= l.n[k]; ++i) {
      const double v = l.at(k, i);
      for (std::int64_t cc = column(v - rad), ce = column(v + rad); cc <= ce; ++cc) {
        const double lo = static_cast<double>(cc) * c, d = std::clamp(v, lo, lo + c) - v;
        double& slot = d2[static_cast<std::size_t>(cc - c0)];
        slot = std::min(slot, d * d);
      }
    }
    return c0;
  };
  const std::int64_t x0 = axis(0, box_dx2_), y0 = axis(1, box_dy2_);
  const double lo_bottom = b.min.z() - cfg_.clearance_m, hi_bottom = b.max.z() - cfg_.clearance_m;
  for (std::size_t j = 0; j < box_dy2_.size(); ++j)
    for (std::size_t i = 0; i < box_dx2_.size(); ++i) {
      if (box_dx2_[i] + box_dy2_[j] > rad * rad) continue;
      const Span s = spanAt((static_cast<double>(x0 + static_cast<std::int64_t>(i)) + 0.5) * c,
                            (static_cast<double>(y0 + static_cast<std::int64_t>(j)) + 0.5) * c);
      if (!(lo_bottom >= static_cast<double>(s.lo) && hi_bottom <= static_cast<double>(s.hi))) return false;
    }
  return true;
}

void SeenFloor::addBody(const Vec3& q) {
  if (!allFinite(q)) throw std::invalid_argument("SeenFloor::addBody: body position is not finite");
  invalidateCaches();
  // The robot body was at q, so the columns its disc touches are free from q.z - clearance_m
  // to q.z + clearance_m: hovering, turning on the spot and the start pose are allowed (a
  // descent there, or a step towards an unswept column, is not; a climb is, to the body's top).
  if (cfg_.clearance_m <= 0.0) return;
  const double own = q.z() - cfg_.clearance_m, top = q.z() + cfg_.clearance_m;
  auto own_f = static_cast<float>(own), top_f = static_cast<float>(top);
  if (static_cast<double>(own_f) > own) own_f = std::nextafter(own_f, -std::numeric_limits<float>::infinity());
  if (static_cast<double>(top_f) < top) top_f = std::nextafter(top_f, std::numeric_limits<float>::infinity());
  forEachBodyColumn(q, [&](std::int64_t cx, std::int64_t cy) {
    merge(slot(cx, cy), own_f, top_f);  // rounded outward: allows(q) holds exactly
    return true;
  });
}

void SeenFloor::addPose(TimeNs stamp_ns, const Vec3& q, const OccupancyQuery* occluders,
                        const std::function<void(TimeNs, const Vec3&)>& on_swept) {
  if (!allFinite(q)) throw std::invalid_argument("SeenFloor::addPose: sensor position is not finite");
  if (!pending_.empty() && stamp_ns < pending_.back().first) pending_.clear();
  pending_.emplace_back(stamp_ns, q);
  const auto delay = static_cast<TimeNs>(cfg_.sweep_delay_s * 1e9);
  while (!pending_.empty() && pending_.front().first <= stamp_ns - delay) {
    addSensorPose(pending_.front().second, occluders);
    if (on_swept) on_swept(pending_.front().first, pending_.front().second);
    pending_.pop_front();
  }
  addBody(q);
}

void SeenFloor::forgetOutside(const Aabb& box_w) {
  invalidateCaches();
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
            it->second[static_cast<std::size_t>(j * kTile + i)] = Span{};
    ++it;
  }
}

SeenFloor::Span SeenFloor::spanAt(double x, double y) const {
  const std::int64_t cx = column(x), cy = column(y);
  const std::int64_t tx = tileOf(cx), ty = tileOf(cy);
  const std::int64_t key = tileKey(tx, ty);
  if (key != last_key_) {
    const auto it = tiles_.find(key);
    last_key_ = key;
    last_tile_ = it == tiles_.end() ? nullptr : &it->second;
  }
  if (last_tile_ == nullptr) return Span{};
  return (*last_tile_)[static_cast<std::size_t>((cy - ty * kTile) * kTile + (cx - tx * kTile))];
}

std::size_t SeenFloor::scratchBytes() const {
  std::size_t n = 0;
  for (const SweepScratch& sc : scratch_)
    n += sc.claim.capacity() * sizeof(float) + sc.claim_top.capacity() * sizeof(float) + sc.shadow.capacity() +
         sc.memo.capacity() * sizeof(ColumnMemo);
  return n;
}

std::size_t SeenFloor::bytes() const {
  // Tile payload + key + hash node overhead (two pointers) + bucket array, and the sweep's
  // scratch (the pose square's claims and the map column answers).
  return tiles_.size() * (sizeof(Tile) + sizeof(std::int64_t) + 2 * sizeof(void*)) + tiles_.bucket_count() * sizeof(void*) +
         scratchBytes() + box_dx2_.capacity() * sizeof(double) +
         box_dy2_.capacity() * sizeof(double);
}

}  // namespace slider::core
