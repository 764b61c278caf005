#include "slider/perception/target_fuser.h"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace slider::perception {
namespace {
bool finitePose(const core::Pose& p) {
  return p.position.allFinite() && p.orientation.coeffs().allFinite() && p.orientation.norm() > 1e-9;
}
void accumulate(FuseStats& total, const FuseStats& s) {
  total.detections += s.detections;
  total.fused += s.fused;
  total.outliers += s.outliers;
  total.no_tag_pose += s.no_tag_pose;
  total.no_odometry += s.no_odometry;
  total.out_of_range += s.out_of_range;
  total.invalid += s.invalid;
  total.newly_confirmed += s.newly_confirmed;
  total.odometry_status = s.odometry_status;
}
}  // namespace

void TargetFuserConfig::validate() const {
  if (family.empty()) throw std::invalid_argument("TargetFuserConfig.family: must not be empty");
  if (confirm_sightings < 1 || confirm_sightings > 1000) {
    throw std::invalid_argument("TargetFuserConfig.confirm_sightings: must be in [1, 1000]");
  }
  if (!std::isfinite(outlier_distance_m) || outlier_distance_m <= 0.0 || outlier_distance_m > 100.0) {
    throw std::invalid_argument("TargetFuserConfig.outlier_distance_m: must be in (0, 100] m");
  }
  if (!std::isfinite(max_range_m) || max_range_m <= 0.0 || max_range_m > 1000.0) {
    throw std::invalid_argument("TargetFuserConfig.max_range_m: must be in (0, 1000] m");
  }
  if (max_hypotheses_per_id < 1 || max_hypotheses_per_id > 16) {
    throw std::invalid_argument("TargetFuserConfig.max_hypotheses_per_id: must be in [1, 16]");
  }
}

TargetFuser::TargetFuser(const TargetFuserConfig& config) : config_(config) { config_.validate(); }

void TargetFuser::clear() {
  ids_.clear();
  totals_ = FuseStats{};
}

std::optional<TagSighting> TargetFuser::toWorld(const TagDetection& d, core::TimeNs stamp_ns,
                                                const core::Pose& world_camera) {
  if (!d.pose || !finitePose(d.pose->camera_tag) || !finitePose(world_camera)) return std::nullopt;
  const core::Pose world_tag = world_camera * d.pose->camera_tag;
  TagSighting s;
  s.id = d.id;
  s.stamp_ns = stamp_ns;
  s.position_w = world_tag.position;
  s.normal_w = (world_tag.orientation * core::Vec3(0.0, 0.0, -1.0)).normalized();
  s.range_m = d.pose->camera_tag.position.norm();
  s.decision_margin = d.decision_margin;
  if (!s.position_w.allFinite() || !s.normal_w.allFinite()) return std::nullopt;
  return s;
}

FuseStats TargetFuser::addFrame(const std::vector<TagDetection>& detections, core::TimeNs stamp_ns,
                                const core::Pose& body_camera, const OdometryBuffer& odometry) {
  const PoseLookup body = odometry.poseAt(stamp_ns);
  if (!body.ok()) {
    FuseStats s;
    s.detections = detections.size();
    s.no_odometry = detections.size();
    s.odometry_status = body.status;
    accumulate(totals_, s);
    return s;
  }
  return addFrame(detections, stamp_ns, body.pose_w * body_camera);
}

FuseStats TargetFuser::addFrame(const std::vector<TagDetection>& detections, core::TimeNs stamp_ns,
                                const core::Pose& world_camera) {
  FuseStats s;
  s.detections = detections.size();
  const bool camera_ok = finitePose(world_camera);
  for (const TagDetection& d : detections) {
    if (!d.pose) {
      ++s.no_tag_pose;
      continue;
    }
    if (!camera_ok || d.id < 0) {
      ++s.invalid;
      continue;
    }
    const std::optional<TagSighting> sighting = toWorld(d, stamp_ns, world_camera);
    if (!sighting) {
      ++s.invalid;
      continue;
    }
    if (sighting->range_m > config_.max_range_m) {
      ++s.out_of_range;
      continue;
    }
    bool confirmed_now = false;
    if (addSighting(*sighting, confirmed_now)) {
      ++s.fused;
    } else {
      ++s.outliers;
    }
    if (confirmed_now) ++s.newly_confirmed;
  }
  accumulate(totals_, s);
  return s;
}

std::size_t TargetFuser::bestIndex(const IdState& st) {
  std::size_t best = 0;
  for (std::size_t i = 1; i < st.hypotheses.size(); ++i) {
    const Hypothesis& h = st.hypotheses[i];
    const Hypothesis& b = st.hypotheses[best];
    if (h.count > b.count || (h.count == b.count && h.first_seen_ns < b.first_seen_ns)) best = i;
  }
  return best;
}

bool TargetFuser::addSighting(const TagSighting& s, bool& newly_confirmed) {
  IdState& st = ids_[s.id];
  const bool was_confirmed = !st.hypotheses.empty() && st.hypotheses[bestIndex(st)].count >= config_.confirm_sightings;

  // Nearest hypothesis within the outlier distance.
  std::size_t nearest = st.hypotheses.size();
  double nearest_d = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < st.hypotheses.size(); ++i) {
    const double dist = (s.position_w - st.hypotheses[i].mean_w).norm();
    if (dist <= config_.outlier_distance_m && dist < nearest_d) {
      nearest = i;
      nearest_d = dist;
    }
  }
  if (nearest == st.hypotheses.size()) {
    if (st.hypotheses.size() >= config_.max_hypotheses_per_id) {
      ++st.dropped;
      return false;
    }
    Hypothesis h;
    h.first_seen_ns = s.stamp_ns;
    h.last_seen_ns = s.stamp_ns;
    h.best_margin = s.decision_margin;
    h.mean_w = s.position_w;
    st.hypotheses.push_back(h);
  }
  Hypothesis& h = st.hypotheses[nearest];
  // Welford update of the mean and of the sum of squared distances from it.
  ++h.count;
  const core::Vec3 delta = s.position_w - h.mean_w;
  h.mean_w += delta / static_cast<double>(h.count);
  h.m2 += delta.dot(s.position_w - h.mean_w);
  h.normal_sum_w += s.normal_w;
  h.first_seen_ns = std::min(h.first_seen_ns, s.stamp_ns);
  h.last_seen_ns = std::max(h.last_seen_ns, s.stamp_ns);
  h.best_margin = std::max(h.best_margin, s.decision_margin);

  const std::size_t best = bestIndex(st);
  newly_confirmed = !was_confirmed && st.hypotheses[best].count >= config_.confirm_sightings;
  return best == nearest;
}

TargetTrack TargetFuser::makeTrack(int id, const IdState& st) const {
  TargetTrack t;
  const std::size_t best = bestIndex(st);
  const Hypothesis& h = st.hypotheses[best];
  t.target.tag_id = id;
  t.target.family = config_.family;
  t.target.position_w = h.mean_w;
  const double nn = h.normal_sum_w.norm();
  t.target.normal_w = nn > 1e-9 ? core::Vec3(h.normal_sum_w / nn) : core::Vec3::UnitX();
  t.target.sightings = h.count;
  t.target.first_seen_ns = h.first_seen_ns;
  t.target.last_seen_ns = h.last_seen_ns;
  t.target.spread_m = h.count > 0 ? std::sqrt(std::max(0.0, h.m2) / static_cast<double>(h.count)) : 0.0;
  t.target.best_margin = h.best_margin;
  t.confirmed = h.count >= config_.confirm_sightings;
  std::uint32_t others = st.dropped;
  for (std::size_t i = 0; i < st.hypotheses.size(); ++i) {
    if (i != best) others += st.hypotheses[i].count;
  }
  t.outliers = others;
  t.hypotheses = static_cast<std::uint32_t>(st.hypotheses.size());
  return t;
}

std::vector<TargetTrack> TargetFuser::tracks() const {
  std::vector<TargetTrack> out;
  out.reserve(ids_.size());
  for (const auto& [id, st] : ids_) {
    if (!st.hypotheses.empty()) out.push_back(makeTrack(id, st));
  }
  return out;
}

std::size_t TargetFuser::confirmedCount() const {
  std::size_t n = 0;
  for (const auto& [id, st] : ids_) {
    if (!st.hypotheses.empty() && st.hypotheses[bestIndex(st)].count >= config_.confirm_sightings) ++n;
  }
  return n;
}

core::TargetList TargetFuser::confirmedTargets(core::TimeNs stamp_ns, std::uint32_t seq) const {
  core::TargetList list;
  list.stamp_ns = stamp_ns;
  list.seq = seq;
  for (const auto& [id, st] : ids_) {
    if (st.hypotheses.empty()) continue;
    TargetTrack t = makeTrack(id, st);
    if (t.confirmed) list.targets.push_back(std::move(t.target));
  }
  return list;
}

}  // namespace slider::perception
