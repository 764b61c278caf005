// slider_perception: AprilTag targets from camera/images and odom -> targets/detections.
//
// Every image is detected when it arrives (stage perception.detect). Its detections are fused
// with the body pose interpolated from odom at the image stamp; an image newer than the
// newest odom sample waits (detections only, at most `max_pending_frames`) until odom covers
// its stamp, so arrival order does not change the result. The full list of confirmed targets
// is published (reliable, transient-local: late joiners get it) whenever a confirmed target
// changed, and again every `publish_period_s`.
#include <algorithm>
#include <deque>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "slider/node/context.h"
#include "slider/perception/odometry_buffer.h"
#include "slider/perception/tag_detector.h"
#include "slider/perception/target_fuser.h"

namespace slider::perception {

class PerceptionNode {
 public:
  explicit PerceptionNode(node::Context& ctx) : ctx_(ctx) {
    // Absent sections keep the defaults. (common/node's Section::section() throws yaml-cpp's
    // InvalidNode for a missing key, so only existing sections are opened.)
    config::Config& doc = ctx.configDocument();
    if (doc.root().has(ctx.name())) readConfig(ctx.config());
    det_cfg_.validate();
    odom_cfg_.validate();
    fuse_cfg_.family = det_cfg_.family;
    fuse_cfg_.validate();

    detector_ = TagDetector(det_cfg_);
    odom_ = OdometryBuffer(odom_cfg_);
    fuser_ = TargetFuser(fuse_cfg_);

    targets_ = &ctx.advertise<msg::topics::TargetDetections>();
    ctx.subscribe<msg::topics::Odom>([this](core::Odometry&& m) { onOdom(m); });
    ctx.subscribe<msg::topics::CameraImages>([this](core::CameraImage&& m) { onImage(m); });
    ctx.every(publish_period_s_, [this](node::TimeNs now) { publish(last_stamp_ns_ != 0 ? last_stamp_ns_ : now); });
  }

 private:
  void readConfig(const config::Section& c) {
    if (c.has("detector")) {
      auto d = c.section("detector");
      d.getChoice("family", det_cfg_.family, supportedTagFamilies());
      d.get("tag_size_m", det_cfg_.tag_size_m, {1e-3, 100.0}, "m");
      d.get("quad_decimate", det_cfg_.quad_decimate, {1.0, 16.0});
      d.get("quad_sigma", det_cfg_.quad_sigma, {0.0, 10.0}, "px");
      d.get("nthreads", det_cfg_.nthreads, {1, 64});
      d.get("refine_edges", det_cfg_.refine_edges);
      d.get("decode_sharpening", det_cfg_.decode_sharpening, {0.0, 10.0});
      d.get("min_decision_margin", det_cfg_.min_decision_margin, {0.0, 1000.0});
      d.get("max_hamming", det_cfg_.max_hamming, {0, 3});
      d.get("max_pose_error", det_cfg_.max_pose_error, {0.0, 1e6}, "m^2");
    }
    if (c.has("odometry")) {
      auto o = c.section("odometry");
      std::uint32_t capacity = static_cast<std::uint32_t>(odom_cfg_.capacity);
      double max_gap_s = core::toSec(odom_cfg_.max_gap_ns);
      double end_tol_s = core::toSec(odom_cfg_.end_tolerance_ns);
      o.get("capacity", capacity, {2u, 1'000'000u}, "samples");
      o.get("max_gap_s", max_gap_s, {1e-6, 60.0}, "s");
      o.get("end_tolerance_s", end_tol_s, {0.0, 60.0}, "s");
      odom_cfg_.capacity = capacity;
      odom_cfg_.max_gap_ns = core::fromSec(max_gap_s);
      odom_cfg_.end_tolerance_ns = core::fromSec(end_tol_s);
    }
    if (c.has("fuser")) {
      auto f = c.section("fuser");
      f.get("confirm_sightings", fuse_cfg_.confirm_sightings, {1u, 1000u});
      f.get("outlier_distance_m", fuse_cfg_.outlier_distance_m, {1e-3, 100.0}, "m");
      f.get("max_range_m", fuse_cfg_.max_range_m, {1e-3, 1000.0}, "m");
      f.get("max_hypotheses_per_id", fuse_cfg_.max_hypotheses_per_id, {1u, 16u});
    }
    c.getChoice("pose_source", pose_source_, {"odom", "image"});
    c.get("publish_period_s", publish_period_s_, {0.05, 3600.0}, "s");
    c.get("max_pending_frames", max_pending_, {1u, 10'000u}, "frames");
  }

  struct PendingFrame {
    core::TimeNs stamp_ns;
    core::Pose body_camera;
    std::vector<TagDetection> tags;
  };

  void onOdom(const core::Odometry& m) {
    if (!odom_.insert(m)) {
      ctx_.stats().add("perception.odom_rejected");
      return;
    }
    bool changed = false;
    while (!pending_.empty() && pending_.front().stamp_ns <= odom_.newestStamp() + odom_cfg_.end_tolerance_ns) {
      PendingFrame fr = std::move(pending_.front());
      pending_.pop_front();
      changed |= fuse(fr.tags, fr.stamp_ns, fr.body_camera, nullptr);
    }
    if (changed) publishIfChanged();
  }

  void onImage(const core::CameraImage& image) {
    ctx_.stats().add("perception.images");
    DetectionResult r;
    try {
      auto t = ctx_.stats().time("perception.detect");
      r = detector_.detect(image);
    } catch (const std::invalid_argument& e) {
      ctx_.stats().add("perception.bad_images");
      if (bad_logged_++ < 5) log::warn("perception: dropped image seq {}: {}", image.seq, e.what());
      return;
    }
    ctx_.stats().add("perception.detections", r.tags.size());
    ctx_.stats().add("perception.rejected_margin", r.stats.rejected_margin);
    ctx_.stats().add("perception.rejected_hamming", r.stats.rejected_hamming);
    ctx_.stats().add("perception.pose_failures", r.stats.pose_failures);
    if (r.tags.empty()) return;

    bool changed = false;
    if (pose_source_ == "image") {
      changed = fuse(r.tags, image.stamp_ns, image.extrinsic_b, &image.body_pose_w);
    } else if (image.stamp_ns > odom_.newestStamp() + odom_cfg_.end_tolerance_ns) {
      pending_.push_back(PendingFrame{image.stamp_ns, image.extrinsic_b, std::move(r.tags)});
      while (pending_.size() > max_pending_) {
        ctx_.stats().add("perception.no_odometry", pending_.front().tags.size());
        pending_.pop_front();
      }
    } else {
      changed = fuse(r.tags, image.stamp_ns, image.extrinsic_b, nullptr);
    }
    if (changed) publishIfChanged();
  }

  // Returns true when a confirmed target changed.
  bool fuse(const std::vector<TagDetection>& tags, core::TimeNs stamp_ns, const core::Pose& body_camera,
            const core::Pose* body_world) {
    const FuseStats s = body_world != nullptr ? fuser_.addFrame(tags, stamp_ns, *body_world * body_camera)
                                              : fuser_.addFrame(tags, stamp_ns, body_camera, odom_);
    ctx_.stats().add("perception.fused", s.fused);
    ctx_.stats().add("perception.outliers", s.outliers);
    ctx_.stats().add("perception.no_odometry", s.no_odometry);
    ctx_.stats().add("perception.no_tag_pose", s.no_tag_pose);
    ctx_.stats().add("perception.out_of_range", s.out_of_range);
    ctx_.stats().add("perception.invalid", s.invalid);
    ctx_.stats().set("perception.confirmed_targets", fuser_.confirmedCount());
    if (s.fused > 0) last_stamp_ns_ = std::max(last_stamp_ns_, stamp_ns);
    return s.fused > 0 && fuser_.confirmedCount() > 0;
  }

  // Publishes when the confirmed list differs from the last one published.
  void publishIfChanged() {
    core::TargetList list = fuser_.confirmedTargets(last_stamp_ns_, 0);
    if (list.targets != last_published_) publish(std::move(list));
  }
  void publish(core::TimeNs stamp_ns) { publish(fuser_.confirmedTargets(stamp_ns, 0)); }
  void publish(core::TargetList&& list) {
    targets_->write(list);  // seq set by the writer
    last_published_ = std::move(list.targets);
  }

  node::Context& ctx_;
  TagDetectorConfig det_cfg_;
  OdometryBufferConfig odom_cfg_;
  TargetFuserConfig fuse_cfg_;
  std::string pose_source_ = "odom";
  double publish_period_s_ = 1.0;
  std::uint32_t max_pending_ = 64;
  TagDetector detector_{det_cfg_};
  OdometryBuffer odom_{odom_cfg_};
  TargetFuser fuser_{fuse_cfg_};
  std::deque<PendingFrame> pending_;
  dds::Writer<msg::topics::TargetDetections>* targets_ = nullptr;
  core::TimeNs last_stamp_ns_ = 0;
  std::vector<core::TargetDetection> last_published_;
  int bad_logged_ = 0;
};

}  // namespace slider::perception

int main(int argc, char** argv) {
  return slider::node::run<slider::perception::PerceptionNode>(argc, argv, "perception");
}
