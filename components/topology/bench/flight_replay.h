#pragma once
// Replaying a flight recorded by slider_record (scripts/record_flights.sh) through the cores:
// the files of a flight directory, and the map/update + odometry stream applied up to a stamp
// to a GridReplica (the same grid every consumer node holds). Header only; used by
// frontier_bench, vptopo_bench, planner_bench and the fixture tests.
#include <filesystem>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <variant>

#include "map_odom_log.h"
#include "slider/core/geometry.h"
#include "slider/map/grid_replica.h"

namespace slider::bench {

// DIR/scans.slscan, DIR/clusters.fcrec, DIR/map_odom.slmo; world = the directory's name.
struct FlightFiles {
  std::string dir, scans, clusters, map_odom, world;
  static FlightFiles fromDir(const std::string& d) {
    if (!std::filesystem::is_directory(d)) throw std::runtime_error("flight directory '" + d + "' does not exist");
    const std::filesystem::path p(d);
    FlightFiles f;
    f.dir = d;
    f.scans = (p / "scans.slscan").string();
    f.clusters = (p / "clusters.fcrec").string();
    f.map_odom = (p / "map_odom.slmo").string();
    f.world = std::filesystem::absolute(p).lexically_normal().filename().string();
    if (f.world.empty()) f.world = std::filesystem::absolute(p).lexically_normal().parent_path().filename().string();
    return f;
  }
};

// The recorded map/update + odometry stream, consumed in stamp order.
class MapOdomFeed {
 public:
  struct Fed {
    std::size_t updates = 0, rejected = 0, odoms = 0;
    bool keyframe = false;  // a keyframe was applied: everything in the window may have changed
    core::Aabb added_w;     // cells that became occupied by the deltas applied (cell centres)
  };

  explicit MapOdomFeed(const std::string& path) : reader_(path) { advance(); }

  // Applies every map update and takes every odometry sample with stamp <= t (in file order).
  Fed feedUntil(core::TimeNs t, map::GridReplica& grid, const std::function<void(const core::Odometry&)>& on_odom = {}) {
    Fed fed;
    while (have_ && stampOf(next_) <= t) {
      if (auto* u = std::get_if<core::MapUpdate>(&next_)) {
        const auto r = grid.applyUpdate(*u);
        ++fed.updates;
        ++updates_;
        if (!r.ok()) {
          ++fed.rejected;
          ++rejected_;
          if (first_error_.empty()) first_error_ = std::string(map::toString(r.status)) + ": " + r.reason;
        } else if (u->keyframe) {
          fed.keyframe = true;
        } else {
          for (std::size_t i = 0; i + 2 < u->occupied_added.size(); i += 3)
            fed.added_w.extend((core::Vec3(u->occupied_added[i], u->occupied_added[i + 1], u->occupied_added[i + 2]).array() + 0.5) *
                               u->resolution_m);
        }
        if (!first_update_) {
          first_update_ = *u;
          first_update_->occupied_added.clear();
          first_update_->occupied_removed.clear();
        }
      } else {
        const auto& o = std::get<core::Odometry>(next_);
        if (on_odom) on_odom(o);
        last_odom_ = o;
        ++fed.odoms;
        ++odoms_;
      }
      advance();
    }
    return fed;
  }

  [[nodiscard]] bool done() const { return !have_; }
  [[nodiscard]] core::TimeNs nextStamp() const { return have_ ? stampOf(next_) : 0; }
  [[nodiscard]] const std::optional<core::Odometry>& lastOdom() const { return last_odom_; }
  // Window, resolution and inflation of the first update (its cell lists emptied).
  [[nodiscard]] const std::optional<core::MapUpdate>& firstUpdate() const { return first_update_; }
  [[nodiscard]] std::size_t updates() const { return updates_; }
  [[nodiscard]] std::size_t rejected() const { return rejected_; }
  [[nodiscard]] std::size_t odoms() const { return odoms_; }
  [[nodiscard]] const std::string& firstError() const { return first_error_; }

 private:
  static core::TimeNs stampOf(const MapOdomLogReader::Record& r) {
    return std::visit([](const auto& x) { return x.stamp_ns; }, r);
  }
  void advance() { have_ = reader_.next(next_); }

  MapOdomLogReader reader_;
  MapOdomLogReader::Record next_;
  bool have_ = false;
  std::optional<core::Odometry> last_odom_;
  std::optional<core::MapUpdate> first_update_;
  std::size_t updates_ = 0, rejected_ = 0, odoms_ = 0;
  std::string first_error_;
};

}  // namespace slider::bench
