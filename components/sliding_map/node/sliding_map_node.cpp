// slider_sliding_map: lidar/points (+ odom) -> map/update (a delta after every scan, a keyframe
// every keyframe_period_s of scan time) and map/keyframe (the latest keyframe, transient-local,
// for late joiners and restarted consumers).
//
// The window slides to the sensor position carried by each scan (deterministic: it does not
// depend on how odom and scans interleave). slide_on_odom: true also slides on odom between
// scans (lower latency of the window, but the result then depends on arrival order).
// A keyframe is written on map/update too, in sequence, so a replica that follows map/update
// alone stays consistent; a replica that lost a delta waits for the next keyframe on either.
#include <string>
#include <utility>
#include <vector>

#include "slider/node/context.h"
#include "slider/sliding_map/sliding_map.h"

namespace slider::sliding_map {

class SlidingMapNode {
 public:
  explicit SlidingMapNode(node::Context& ctx) : ctx_(ctx), map_(readConfig(ctx)) {
    updates_ = &ctx.advertise<msg::topics::MapUpdates>();
    keyframes_ = &ctx.advertise<msg::topics::MapKeyframe>();
    ctx.subscribe<msg::topics::LidarPoints>([this](core::LidarScan&& s) { onScan(s); });
    ctx.subscribe<msg::topics::Odom>([this](core::Odometry&& o) { onOdom(o); });
    ctx.every(1.0, [this](node::TimeNs) { reportMemory(); });
  }

 private:
  SlidingMapConfig readConfig(node::Context& ctx) {
    SlidingMapConfig c;
    auto s = ctx.config();
    s.get("resolution_m", c.resolution_m, {1e-3, 1.0}, "m");
    std::vector<double> win{c.window_size_m.x(), c.window_size_m.y(), c.window_size_m.z()};
    s.get("window_size_m", win, 3);
    c.window_size_m = Vec3(win[0], win[1], win[2]);
    s.get("inflation_radius_m", c.inflation_radius_m, {0.0, 2.4}, "m");
    s.get("slide_threshold_m", c.slide_threshold_m, {1e-3, 1000.0}, "m");
    s.get("hits_to_occupy", c.hits_to_occupy, {1, 15});
    s.get("misses_to_clear", c.misses_to_clear, {0, 16});
    s.get("min_range_m", c.min_range_m, {0.0, 200.0}, "m");
    s.get("max_range_m", c.max_range_m, {1e-3, 200.0}, "m");
    // Only entered when present: common/node's Section::section() on a missing key of a map
    // section throws yaml-cpp's InvalidNode (assignment to a zombie node; reported upstream).
    if (s.has("point_store")) {
      auto ps = s.section("point_store");
      ps.get("enabled", c.point_store_enabled);
      ps.get("global", c.point_store_global);
      ps.get("leaf_m", c.point_store.leaf_m, {1e-3, 10.0}, "m");
      std::string backend = "nanoflann";
      ps.getChoice("backend", backend, {"nanoflann", "brute_force"});
      c.point_store.backend = backend == "nanoflann" ? PointStoreBackend::kNanoflann : PointStoreBackend::kBruteForce;
    }
    s.get("keyframe_period_s", keyframe_period_s_, {0.0, 3600.0}, "s");
    s.get("slide_on_odom", slide_on_odom_);
    c.validate();
    return c;
  }

  void onOdom(const core::Odometry& o) {
    ctx_.stats().add("sliding_map.odom");
    if (!slide_on_odom_) return;
    const SlideStats s = map_.updatePosition(o.pose_w.position);
    if (s.slid) ctx_.stats().add("sliding_map.slides_on_odom");
  }

  void onScan(const core::LidarScan& scan) {
    ScanInsertStats st;
    {
      auto t = ctx_.stats().time("sliding_map.insert");
      st = map_.insertScan(scan);
    }
    auto& stats = ctx_.stats();
    stats.add("sliding_map.scans");
    if (st.rejected) {
      stats.add("sliding_map.rejected_scans");
      return;
    }
    stats.add("sliding_map.points_used", st.points_used);
    stats.add("sliding_map.dropped_nan", st.dropped_nan);
    stats.add("sliding_map.dropped_too_close", st.dropped_too_close);
    stats.add("sliding_map.dropped_out_of_range", st.dropped_out_of_range);
    stats.add("sliding_map.dropped_out_of_window", st.dropped_out_of_window);
    if (st.slid) stats.add("sliding_map.slides");
    const bool keyframe = !published_any_ || keyframe_period_s_ <= 0.0 ||
                          scan.stamp_ns - last_keyframe_ns_ >= core::fromSec(keyframe_period_s_);
    core::MapUpdate u;
    {
      auto t = stats.time(keyframe ? "sliding_map.keyframe" : "sliding_map.delta");
      u = map_.takeUpdate(scan.stamp_ns, keyframe);
    }
    updates_->write(u);
    if (keyframe) {
      keyframes_->write(u);
      last_keyframe_ns_ = scan.stamp_ns;
      stats.add("sliding_map.keyframes");
    }
    published_any_ = true;
    stats.set("sliding_map.occupied_cells", map_.grid().occupiedCount());
    stats.set("sliding_map.point_store_points", map_.pointStore().size());
  }

  void reportMemory() {
    const SlidingMapMemory m = map_.memoryBytes();
    ctx_.stats().setBytes("sliding_map.grid", m.gridTotal());
    ctx_.stats().setBytes("sliding_map.grid_occupancy", m.occupancy_bytes);
    ctx_.stats().setBytes("sliding_map.grid_inflation", m.inflation_bytes);
    ctx_.stats().setBytes("sliding_map.grid_counters", m.counters_bytes);
    ctx_.stats().setBytes("sliding_map.point_store", m.point_store.total());
  }

  node::Context& ctx_;
  // Declared before map_: readConfig() (which initialises map_) sets them, and a member
  // declared later would be re-initialised to its default afterwards.
  double keyframe_period_s_ = 1.0;
  bool slide_on_odom_ = false;
  SlidingMap map_;
  dds::Writer<msg::topics::MapUpdates>* updates_ = nullptr;
  dds::Writer<msg::topics::MapKeyframe>* keyframes_ = nullptr;
  bool published_any_ = false;
  core::TimeNs last_keyframe_ns_ = 0;
};

}  // namespace slider::sliding_map

int main(int argc, char** argv) {
  return slider::node::run<slider::sliding_map::SlidingMapNode>(argc, argv, "sliding_map");
}
