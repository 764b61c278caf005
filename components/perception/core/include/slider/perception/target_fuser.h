#pragma once
// Turns tag detections into world-frame sightings and fuses repeated sightings of one tag id
// into one target.
//
//   T_world_tag = T_world_body(stamp) * T_body_camera * T_camera_tag
//   position_w  = T_world_tag.position            (tag centre)
//   normal_w    = T_world_tag.orientation * (0, 0, -1)   (outward: the tag frame's z points
//                                                        into the tag, see tag_detector.h)
//
// Fusion per id: sightings are grouped into position hypotheses (a sighting joins the nearest
// hypothesis whose mean is within outlier_distance_m, else starts a new one). The hypothesis
// with the most sightings (ties: the earliest) is the target; sightings in the others are
// outliers, rejected and counted. A target is confirmed once it has confirm_sightings
// sightings. Per hypothesis: running mean position and normal, count, first/last seen,
// spread = RMS distance of its sightings from the mean (Welford), best decision margin.
#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "slider/core/geometry.h"
#include "slider/core/targets.h"
#include "slider/core/time.h"
#include "slider/perception/odometry_buffer.h"
#include "slider/perception/tag_detector.h"

namespace slider::perception {

struct TargetFuserConfig {
  // Family name written into every TargetDetection (the detector's family).
  std::string family = "tag36h11";
  // Sightings needed before a target is reported, [1, 1000].
  std::uint32_t confirm_sightings = 2;
  // A sighting further than this from a hypothesis mean does not join it, m, (0, 100].
  double outlier_distance_m = 1.0;
  // Sightings with the tag further than this from the camera are dropped, m, (0, 1000].
  // Pose noise grows with range; the paper's reliable camera range is 5 m.
  double max_range_m = 8.0;
  // Position hypotheses kept per id, [1, 16]; when all are taken an unmatched sighting is
  // dropped as an outlier.
  std::uint32_t max_hypotheses_per_id = 4;

  void validate() const;  // throws std::invalid_argument naming the field
};

// One detection turned into the world frame.
struct TagSighting {
  int id = -1;
  core::TimeNs stamp_ns = 0;
  core::Vec3 position_w = core::Vec3::Zero();
  core::Vec3 normal_w = core::Vec3::UnitX();
  double range_m = 0.0;        // camera to tag centre
  double decision_margin = 0.0;
};

// Per call (frame) counts. Every input detection lands in exactly one of the last six.
struct FuseStats {
  std::size_t detections = 0;    // input detections
  std::size_t fused = 0;         // joined the id's best hypothesis
  std::size_t outliers = 0;      // rejected: not consistent with the id's best hypothesis
  std::size_t no_tag_pose = 0;   // detection without a pose (no intrinsics / bad fit)
  std::size_t no_odometry = 0;   // no body pose for the image stamp
  std::size_t out_of_range = 0;  // further than max_range_m
  std::size_t invalid = 0;       // non-finite pose / extrinsic, negative id
  std::size_t newly_confirmed = 0;  // targets that reached confirm_sightings in this call
  PoseLookupStatus odometry_status = PoseLookupStatus::kOk;  // for the frame's stamp
};

// Everything known about one id (confirmed or not).
struct TargetTrack {
  core::TargetDetection target;  // from the best hypothesis
  bool confirmed = false;
  std::uint32_t outliers = 0;    // sightings outside the best hypothesis (incl. dropped ones)
  std::uint32_t hypotheses = 0;
};

class TargetFuser {
 public:
  explicit TargetFuser(const TargetFuserConfig& config = {});  // validates config

  // One camera frame: body pose from the odometry buffer at `stamp_ns`, extrinsic
  // T_body_camera (CameraImage::extrinsic_b).
  FuseStats addFrame(const std::vector<TagDetection>& detections, core::TimeNs stamp_ns,
                     const core::Pose& body_camera, const OdometryBuffer& odometry);
  // One camera frame with a known camera pose T_world_camera.
  FuseStats addFrame(const std::vector<TagDetection>& detections, core::TimeNs stamp_ns,
                     const core::Pose& world_camera);

  // Detection (with pose) -> world sighting; nullopt without a pose or on non-finite values.
  [[nodiscard]] static std::optional<TagSighting> toWorld(const TagDetection& detection, core::TimeNs stamp_ns,
                                                          const core::Pose& world_camera);

  // Confirmed targets, sorted by id.
  [[nodiscard]] core::TargetList confirmedTargets(core::TimeNs stamp_ns, std::uint32_t seq) const;
  // All ids seen so far (confirmed or not), sorted by id.
  [[nodiscard]] std::vector<TargetTrack> tracks() const;
  [[nodiscard]] std::size_t confirmedCount() const;
  // Totals over all calls.
  [[nodiscard]] const FuseStats& totals() const { return totals_; }
  void clear();

 private:
  struct Hypothesis {
    core::Vec3 mean_w = core::Vec3::Zero();
    double m2 = 0.0;  // sum of squared distances from the running mean (Welford)
    core::Vec3 normal_sum_w = core::Vec3::Zero();
    std::uint32_t count = 0;
    core::TimeNs first_seen_ns = 0;
    core::TimeNs last_seen_ns = 0;
    double best_margin = 0.0;
  };
  struct IdState {
    std::vector<Hypothesis> hypotheses;
    std::uint32_t dropped = 0;  // unmatched sightings with no hypothesis slot left
  };
  // Returns true when the sighting ended up in the id's best hypothesis.
  bool addSighting(const TagSighting& s, bool& newly_confirmed);
  [[nodiscard]] static std::size_t bestIndex(const IdState& st);
  [[nodiscard]] TargetTrack makeTrack(int id, const IdState& st) const;

  TargetFuserConfig config_;
  std::map<int, IdState> ids_;
  FuseStats totals_;
};

}  // namespace slider::perception
