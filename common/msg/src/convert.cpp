#include "slider/msg/convert.h"

#include <cmath>
#include <cstring>
#include <string_view>
#include <type_traits>

namespace slider::msg {
namespace {

// ---- small helpers -------------------------------------------------------------------

char* cstr(const std::string& s) { return const_cast<char*>(s.c_str()); }
std::string str(const char* s) { return s ? std::string(s) : std::string(); }

template <class Seq, class T>
void alias(Seq& seq, const std::vector<T>& v) {
  using Elem = std::remove_pointer_t<decltype(seq._buffer)>;
  static_assert(sizeof(Elem) == sizeof(T));
  seq._maximum = seq._length = static_cast<std::uint32_t>(v.size());
  seq._buffer = v.empty() ? nullptr : reinterpret_cast<Elem*>(const_cast<T*>(v.data()));
  seq._release = false;
}

template <class Seq>
auto allocSeq(Seq& seq, std::size_t n, Arena& arena) {
  using Elem = std::remove_pointer_t<decltype(seq._buffer)>;
  seq._maximum = seq._length = static_cast<std::uint32_t>(n);
  seq._buffer = arena.alloc<Elem>(n);
  seq._release = false;
  return seq._buffer;
}

template <class Seq, class T>
void copyOut(const Seq& seq, std::vector<T>& v) {
  v.resize(seq._length);
  if (seq._length) std::memcpy(v.data(), seq._buffer, seq._length * sizeof(T));
}

void setVec(slider_common_Vec3& o, const core::Vec3& v) { o.x = v.x(); o.y = v.y(); o.z = v.z(); }
core::Vec3 getVec(const slider_common_Vec3& v) { return {v.x, v.y, v.z}; }
void setPose(slider_common_Pose& o, const core::Pose& p) {
  setVec(o.position, p.position);
  o.orientation.w = p.orientation.w(); o.orientation.x = p.orientation.x();
  o.orientation.y = p.orientation.y(); o.orientation.z = p.orientation.z();
}

bool finite(double v) { return std::isfinite(v); }
bool finite(const slider_common_Vec3& v) { return finite(v.x) && finite(v.y) && finite(v.z); }
bool finiteFloats(const float* p, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) if (!std::isfinite(p[i])) return false;
  return true;
}

// Validates and converts a pose; the quaternion must be finite and of roughly unit norm.
std::string getPose(const slider_common_Pose& in, core::Pose& out, std::string_view what) {
  const auto& q = in.orientation;
  if (!finite(in.position) || !finite(q.w) || !finite(q.x) || !finite(q.y) || !finite(q.z))
    return std::string(what) + ": non-finite value";
  const double n = std::sqrt(q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z);
  if (std::abs(n - 1.0) > 1e-3) return std::string(what) + ": quaternion not unit (norm " + std::to_string(n) + ")";
  out.position = getVec(in.position);
  out.orientation = core::Quat(q.w / n, q.x / n, q.y / n, q.z / n);
  return {};
}

std::string tooLong(std::string_view what, std::size_t n, std::size_t max) {
  return std::string(what) + ": " + std::to_string(n) + " elements exceeds the limit of " + std::to_string(max);
}

void getHeader(const slider_common_Header& h, core::TimeNs& stamp, std::uint32_t& seq) {
  stamp = h.stamp_ns;
  seq = h.seq;
}
void setHeader(slider_common_Header& h, core::TimeNs stamp, std::uint32_t seq) {
  h.stamp_ns = stamp;
  h.seq = seq;
  h.frame_id = const_cast<char*>("");
}

bool nameOk(const char* s) { return s == nullptr || std::strlen(s) <= slider_common_MAX_NAME_LENGTH; }

}  // namespace

// ---- clock ---------------------------------------------------------------------------

namespace {
void fillTopicCounts(dds_sequence_slider_clock_TopicCount& seq, const std::vector<core::TopicCount>& v, Arena& arena) {
  auto* b = allocSeq(seq, v.size(), arena);
  for (std::size_t i = 0; i < v.size(); ++i) { b[i].topic = cstr(v[i].topic); b[i].last_seq = v[i].last_seq; }
}
void getTopicCounts(const dds_sequence_slider_clock_TopicCount& seq, std::vector<core::TopicCount>& v) {
  v.resize(seq._length);
  for (std::uint32_t i = 0; i < seq._length; ++i) v[i] = {str(seq._buffer[i].topic), seq._buffer[i].last_seq};
}
}  // namespace

void toIdl(const core::ClockTick& in, slider_clock_ClockTick& out, Arena& arena) {
  setHeader(out.header, in.sim_time_ns, 0);
  out.sim_time_ns = in.sim_time_ns;
  out.step = in.step;
  out.mode = static_cast<std::uint8_t>(in.mode);
  out.rate = in.rate;
  fillTopicCounts(out.released, in.released, arena);
}
std::string fromIdl(const slider_clock_ClockTick& in, core::ClockTick& out) {
  if (in.mode > slider_clock_MODE_LOCKSTEP) return "mode: unknown value " + std::to_string(in.mode);
  if (!finite(in.rate) || in.rate <= 0) return "rate: must be finite and > 0";
  if (in.released._length > slider_diag_MAX_ENTRIES) return tooLong("released", in.released._length, slider_diag_MAX_ENTRIES);
  out.sim_time_ns = in.sim_time_ns;
  out.step = in.step;
  out.mode = static_cast<core::ClockMode>(in.mode);
  out.rate = in.rate;
  getTopicCounts(in.released, out.released);
  return {};
}

void toIdl(const core::LockstepAck& in, slider_clock_LockstepAck& out, Arena& arena) {
  setHeader(out.header, 0, 0);
  out.component = cstr(in.component);
  out.step = in.step;
  fillTopicCounts(out.written, in.written, arena);
  fillTopicCounts(out.taken, in.taken, arena);
}
std::string fromIdl(const slider_clock_LockstepAck& in, core::LockstepAck& out) {
  if (!nameOk(in.component)) return "component: name too long";
  if (in.written._length > slider_diag_MAX_ENTRIES) return tooLong("written", in.written._length, slider_diag_MAX_ENTRIES);
  if (in.taken._length > slider_diag_MAX_ENTRIES) return tooLong("taken", in.taken._length, slider_diag_MAX_ENTRIES);
  out.component = str(in.component);
  out.step = in.step;
  getTopicCounts(in.written, out.written);
  getTopicCounts(in.taken, out.taken);
  return {};
}

// ---- sensor --------------------------------------------------------------------------

void toIdl(const core::Odometry& in, slider_sensor_Odometry& out, Arena&) {
  setHeader(out.header, in.stamp_ns, in.seq);
  setPose(out.pose, in.pose_w);
  setVec(out.velocity, in.velocity_w);
  setVec(out.angular_velocity, in.angular_velocity_b);
}
std::string fromIdl(const slider_sensor_Odometry& in, core::Odometry& out) {
  getHeader(in.header, out.stamp_ns, out.seq);
  if (auto e = getPose(in.pose, out.pose_w, "pose"); !e.empty()) return e;
  if (!finite(in.velocity) || !finite(in.angular_velocity)) return "velocity: non-finite value";
  out.velocity_w = getVec(in.velocity);
  out.angular_velocity_b = getVec(in.angular_velocity);
  return {};
}

void toIdl(const core::LidarScan& in, slider_sensor_LidarScan& out, Arena&) {
  setHeader(out.header, in.stamp_ns, in.seq);
  setPose(out.sensor_pose, in.sensor_pose_w);
  out.max_range_m = in.max_range_m;
  out.num_points = static_cast<std::uint32_t>(in.size());
  alias(out.xyz, in.xyz_w);
}
// NaN points are passed through: sensors report "no return" that way, and the cores drop
// and count them per point. A NaN sensor pose rejects the scan.
std::string fromIdl(const slider_sensor_LidarScan& in, core::LidarScan& out) {
  getHeader(in.header, out.stamp_ns, out.seq);
  if (in.num_points > slider_sensor_MAX_SCAN_POINTS) return tooLong("xyz", in.num_points, slider_sensor_MAX_SCAN_POINTS);
  if (in.xyz._length != 3ull * in.num_points)
    return "xyz: length " + std::to_string(in.xyz._length) + " != 3 * num_points (" + std::to_string(in.num_points) + ")";
  if (auto e = getPose(in.sensor_pose, out.sensor_pose_w, "sensor_pose"); !e.empty()) return e;
  if (!std::isfinite(in.max_range_m) || in.max_range_m < 0) return "max_range_m: must be finite and >= 0";
  out.max_range_m = in.max_range_m;
  copyOut(in.xyz, out.xyz_w);
  return {};
}

void toIdl(const core::CameraImage& in, slider_sensor_CameraImage& out, Arena&) {
  setHeader(out.header, in.stamp_ns, in.seq);
  out.camera_id = in.camera_id;
  out.width = in.width;
  out.height = in.height;
  out.encoding = cstr(in.encoding);
  out.fx = in.intrinsics.fx; out.fy = in.intrinsics.fy; out.cx = in.intrinsics.cx; out.cy = in.intrinsics.cy;
  setPose(out.extrinsic, in.extrinsic_b);
  setPose(out.body_pose, in.body_pose_w);
  alias(out.data, in.data);
}
std::string fromIdl(const slider_sensor_CameraImage& in, core::CameraImage& out) {
  getHeader(in.header, out.stamp_ns, out.seq);
  if (in.data._length > slider_sensor_MAX_IMAGE_BYTES) return tooLong("data", in.data._length, slider_sensor_MAX_IMAGE_BYTES);
  const std::string enc = str(in.encoding);
  if (enc != "mono8") return "encoding: unsupported '" + enc + "' (mono8 only)";
  if (static_cast<std::uint64_t>(in.width) * in.height != in.data._length)
    return "data: length " + std::to_string(in.data._length) + " != width*height";
  if (!finite(in.fx) || !finite(in.fy) || !finite(in.cx) || !finite(in.cy) || in.fx <= 0 || in.fy <= 0)
    return "intrinsics: must be finite with fx, fy > 0";
  if (auto e = getPose(in.extrinsic, out.extrinsic_b, "extrinsic"); !e.empty()) return e;
  if (auto e = getPose(in.body_pose, out.body_pose_w, "body_pose"); !e.empty()) return e;
  out.camera_id = in.camera_id;
  out.width = in.width;
  out.height = in.height;
  out.encoding = enc;
  out.intrinsics = {in.fx, in.fy, in.cx, in.cy};
  copyOut(in.data, out.data);
  return {};
}

// ---- map -----------------------------------------------------------------------------

void toIdl(const core::MapUpdate& in, slider_grid_MapUpdate& out, Arena&) {
  setHeader(out.header, in.stamp_ns, in.seq);
  out.keyframe = in.keyframe;
  out.resolution_m = in.resolution_m;
  out.window_size_x = in.window_size_i.x(); out.window_size_y = in.window_size_i.y(); out.window_size_z = in.window_size_i.z();
  out.window_center_x = in.window_center_i.x(); out.window_center_y = in.window_center_i.y(); out.window_center_z = in.window_center_i.z();
  out.inflation_radius_m = in.inflation_radius_m;
  alias(out.occupied_added, in.occupied_added);
  alias(out.occupied_removed, in.occupied_removed);
}
std::string fromIdl(const slider_grid_MapUpdate& in, core::MapUpdate& out) {
  getHeader(in.header, out.stamp_ns, out.seq);
  if (!finite(in.resolution_m) || in.resolution_m <= 0) return "resolution_m: must be finite and > 0";
  if (!finite(in.inflation_radius_m) || in.inflation_radius_m < 0) return "inflation_radius_m: must be finite and >= 0";
  for (std::int32_t s : {in.window_size_x, in.window_size_y, in.window_size_z})
    if (s <= 0 || s % 2 == 0) return "window_size: must be odd and > 0 (got " + std::to_string(s) + ")";
  for (const auto* seq : {&in.occupied_added, &in.occupied_removed}) {
    if (seq->_length % 3 != 0) return "occupied cells: flat length " + std::to_string(seq->_length) + " not a multiple of 3";
    if (seq->_length > 3ull * slider_grid_MAX_CELLS) return tooLong("occupied cells", seq->_length / 3, slider_grid_MAX_CELLS);
  }
  out.keyframe = in.keyframe;
  out.resolution_m = in.resolution_m;
  out.window_size_i = {in.window_size_x, in.window_size_y, in.window_size_z};
  out.window_center_i = {in.window_center_x, in.window_center_y, in.window_center_z};
  out.inflation_radius_m = in.inflation_radius_m;
  copyOut(in.occupied_added, out.occupied_added);
  copyOut(in.occupied_removed, out.occupied_removed);
  return {};
}

// ---- frontier ------------------------------------------------------------------------

void toIdl(const core::FrontierClusterDelta& in, slider_frontier_FrontierClusterDelta& out, Arena& arena) {
  setHeader(out.header, in.stamp_ns, in.seq);
  out.version = in.version;
  out.full_state = in.full_state;
  out.total_clusters = in.total_clusters;
  auto* b = allocSeq(out.changed, in.changed.size(), arena);
  for (std::size_t i = 0; i < in.changed.size(); ++i) {
    const auto& c = in.changed[i];
    auto& o = b[i];
    o.id = c.id;
    o.type = static_cast<std::uint8_t>(c.type);
    setVec(o.centroid, c.centroid_w);
    setVec(o.normal, c.normal_w);
    setVec(o.box_min, c.box_w.min);
    setVec(o.box_max, c.box_w.max);
    alias(o.voxels, c.voxels_w);
    alias(o.normals, c.normals_w);
  }
  alias(out.removed, in.removed);
}
std::string fromIdl(const slider_frontier_FrontierClusterDelta& in, core::FrontierClusterDelta& out) {
  getHeader(in.header, out.stamp_ns, out.seq);
  if (in.changed._length > slider_frontier_MAX_CLUSTERS) return tooLong("changed", in.changed._length, slider_frontier_MAX_CLUSTERS);
  if (in.removed._length > slider_frontier_MAX_CLUSTERS) return tooLong("removed", in.removed._length, slider_frontier_MAX_CLUSTERS);
  out.version = in.version;
  out.full_state = in.full_state;
  out.total_clusters = in.total_clusters;
  out.changed.resize(in.changed._length);
  for (std::uint32_t i = 0; i < in.changed._length; ++i) {
    const auto& c = in.changed._buffer[i];
    auto& o = out.changed[i];
    const std::string at = "changed[" + std::to_string(i) + "]";
    if (c.type > slider_frontier_TYPE_CAMERA) return at + ".type: unknown value";
    if (c.voxels._length % 3 != 0 || c.voxels._length != c.normals._length)
      return at + ": voxels/normals lengths inconsistent";
    if (c.voxels._length > 3ull * slider_frontier_MAX_VOXELS) return tooLong(at + ".voxels", c.voxels._length / 3, slider_frontier_MAX_VOXELS);
    if (!finite(c.centroid) || !finite(c.normal) || !finite(c.box_min) || !finite(c.box_max) ||
        !finiteFloats(c.voxels._buffer, c.voxels._length) || !finiteFloats(c.normals._buffer, c.normals._length))
      return at + ": non-finite value";
    o.id = c.id;
    o.type = static_cast<core::FrontierType>(c.type);
    o.centroid_w = getVec(c.centroid);
    o.normal_w = getVec(c.normal);
    o.box_w.min = getVec(c.box_min);
    o.box_w.max = getVec(c.box_max);
    copyOut(c.voxels, o.voxels_w);
    copyOut(c.normals, o.normals_w);
  }
  copyOut(in.removed, out.removed);
  return {};
}

// ---- viewpoints ----------------------------------------------------------------------

void toIdl(const core::ViewpointClusterSet& in, slider_viewpoints_ViewpointClusterSet& out, Arena& arena) {
  setHeader(out.header, in.stamp_ns, in.seq);
  out.version = in.version;
  out.frontier_version = in.frontier_version;
  auto* b = allocSeq(out.clusters, in.clusters.size(), arena);
  for (std::size_t i = 0; i < in.clusters.size(); ++i) {
    const auto& c = in.clusters[i];
    b[i].id = c.id;
    setVec(b[i].center, c.center_w);
    alias(b[i].frontier_ids, c.frontier_ids);
    auto* v = allocSeq(b[i].viewpoints, c.viewpoints.size(), arena);
    for (std::size_t j = 0; j < c.viewpoints.size(); ++j) {
      setVec(v[j].position, c.viewpoints[j].position_w);
      v[j].yaw_rad = c.viewpoints[j].yaw_rad;
      v[j].cluster_id = c.viewpoints[j].cluster_id;
      v[j].gain = c.viewpoints[j].gain;
    }
  }
}
std::string fromIdl(const slider_viewpoints_ViewpointClusterSet& in, core::ViewpointClusterSet& out) {
  getHeader(in.header, out.stamp_ns, out.seq);
  if (in.clusters._length > slider_viewpoints_MAX_VIEWPOINT_CLUSTERS)
    return tooLong("clusters", in.clusters._length, slider_viewpoints_MAX_VIEWPOINT_CLUSTERS);
  out.version = in.version;
  out.frontier_version = in.frontier_version;
  out.clusters.resize(in.clusters._length);
  for (std::uint32_t i = 0; i < in.clusters._length; ++i) {
    const auto& c = in.clusters._buffer[i];
    auto& o = out.clusters[i];
    const std::string at = "clusters[" + std::to_string(i) + "]";
    if (!finite(c.center)) return at + ".center: non-finite value";
    if (c.frontier_ids._length > slider_frontier_MAX_CLUSTERS || c.viewpoints._length > slider_frontier_MAX_CLUSTERS)
      return tooLong(at, c.viewpoints._length, slider_frontier_MAX_CLUSTERS);
    o.id = c.id;
    o.center_w = getVec(c.center);
    copyOut(c.frontier_ids, o.frontier_ids);
    o.viewpoints.resize(c.viewpoints._length);
    for (std::uint32_t j = 0; j < c.viewpoints._length; ++j) {
      const auto& v = c.viewpoints._buffer[j];
      if (!finite(v.position) || !finite(v.yaw_rad)) return at + ".viewpoints: non-finite value";
      o.viewpoints[j] = {getVec(v.position), v.yaw_rad, v.cluster_id, v.gain};
    }
  }
  return {};
}

// ---- topology ------------------------------------------------------------------------

void toIdl(const core::TopoGraph& in, slider_topology_TopoGraph& out, Arena& arena) {
  setHeader(out.header, in.stamp_ns, in.seq);
  out.version = in.version;
  auto* n = allocSeq(out.nodes, in.nodes.size(), arena);
  for (std::size_t i = 0; i < in.nodes.size(); ++i) {
    n[i].id = in.nodes[i].id;
    setVec(n[i].position, in.nodes[i].position_w);
    n[i].kind = static_cast<std::uint8_t>(in.nodes[i].kind);
  }
  auto* e = allocSeq(out.edges, in.edges.size(), arena);
  for (std::size_t i = 0; i < in.edges.size(); ++i) e[i] = {in.edges[i].from, in.edges[i].to, in.edges[i].cost_m};
}
std::string fromIdl(const slider_topology_TopoGraph& in, core::TopoGraph& out) {
  getHeader(in.header, out.stamp_ns, out.seq);
  if (in.nodes._length > slider_topology_MAX_NODES) return tooLong("nodes", in.nodes._length, slider_topology_MAX_NODES);
  if (in.edges._length > 16ull * slider_topology_MAX_NODES) return tooLong("edges", in.edges._length, 16ull * slider_topology_MAX_NODES);
  out.version = in.version;
  out.nodes.resize(in.nodes._length);
  for (std::uint32_t i = 0; i < in.nodes._length; ++i) {
    const auto& n = in.nodes._buffer[i];
    if (!finite(n.position)) return "nodes[" + std::to_string(i) + "]: non-finite position";
    if (n.kind > slider_topology_NODE_SPLIT) return "nodes[" + std::to_string(i) + "].kind: unknown value";
    out.nodes[i] = {n.id, getVec(n.position), static_cast<core::TopoNodeKind>(n.kind)};
  }
  out.edges.resize(in.edges._length);
  for (std::uint32_t i = 0; i < in.edges._length; ++i) {
    const auto& e = in.edges._buffer[i];
    if (!finite(e.cost_m) || e.cost_m < 0) return "edges[" + std::to_string(i) + "].cost_m: must be finite and >= 0";
    out.edges[i] = {e.from, e.to, e.cost_m};
  }
  return {};
}

// ---- planning ------------------------------------------------------------------------

void toIdl(const core::Trajectory& in, slider_planning_Trajectory& out, Arena& arena) {
  setHeader(out.header, in.stamp_ns, in.seq);
  out.id = in.id;
  out.start_time_ns = in.start_time_ns;
  auto* b = allocSeq(out.pieces, in.pieces.size(), arena);
  for (std::size_t i = 0; i < in.pieces.size(); ++i) {
    const auto& p = in.pieces[i];
    b[i].duration_s = p.duration_s;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 6; ++c) b[i].coeffs[6 * r + c] = p.coeffs(r, c);
    for (int c = 0; c < 4; ++c) b[i].yaw_coeffs[c] = p.yaw_coeffs[c];
  }
}
std::string fromIdl(const slider_planning_Trajectory& in, core::Trajectory& out) {
  getHeader(in.header, out.stamp_ns, out.seq);
  if (in.pieces._length > slider_planning_MAX_PIECES) return tooLong("pieces", in.pieces._length, slider_planning_MAX_PIECES);
  out.id = in.id;
  out.start_time_ns = in.start_time_ns;
  out.pieces.resize(in.pieces._length);
  for (std::uint32_t i = 0; i < in.pieces._length; ++i) {
    const auto& p = in.pieces._buffer[i];
    const std::string at = "pieces[" + std::to_string(i) + "]";
    if (!finite(p.duration_s) || p.duration_s <= 0) return at + ".duration_s: must be finite and > 0";
    auto& o = out.pieces[i];
    o.duration_s = p.duration_s;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 6; ++c) {
        if (!finite(p.coeffs[6 * r + c])) return at + ".coeffs: non-finite value";
        o.coeffs(r, c) = p.coeffs[6 * r + c];
      }
    for (int c = 0; c < 4; ++c) {
      if (!finite(p.yaw_coeffs[c])) return at + ".yaw_coeffs: non-finite value";
      o.yaw_coeffs[c] = p.yaw_coeffs[c];
    }
  }
  return {};
}

void toIdl(const core::PlannerStatus& in, slider_planning_PlannerStatus& out, Arena&) {
  setHeader(out.header, in.stamp_ns, in.seq);
  out.state = static_cast<std::uint8_t>(in.state);
  out.has_goal = in.has_goal;
  setVec(out.goal, in.goal_w);
  out.goal_yaw_rad = in.goal_yaw_rad;
  out.goal_cluster_id = in.goal_cluster_id;
  alias(out.tour, in.tour);
  out.remaining_frontier_clusters = in.remaining_frontier_clusters;
  out.replans = in.replans;
  out.failed_replans = in.failed_replans;
  out.detail = cstr(in.detail);
}
std::string fromIdl(const slider_planning_PlannerStatus& in, core::PlannerStatus& out) {
  getHeader(in.header, out.stamp_ns, out.seq);
  if (in.state > slider_planning_STATE_PAUSED) return "state: unknown value " + std::to_string(in.state);
  if (in.tour._length > slider_planning_MAX_TOUR) return tooLong("tour", in.tour._length, slider_planning_MAX_TOUR);
  if (!finite(in.goal) || !finite(in.goal_yaw_rad)) return "goal: non-finite value";
  out.state = static_cast<core::PlannerState>(in.state);
  out.has_goal = in.has_goal;
  out.goal_w = getVec(in.goal);
  out.goal_yaw_rad = in.goal_yaw_rad;
  out.goal_cluster_id = in.goal_cluster_id;
  copyOut(in.tour, out.tour);
  out.remaining_frontier_clusters = in.remaining_frontier_clusters;
  out.replans = in.replans;
  out.failed_replans = in.failed_replans;
  out.detail = str(in.detail);
  return {};
}

// ---- targets -------------------------------------------------------------------------

void toIdl(const core::TargetList& in, slider_target_TargetList& out, Arena& arena) {
  setHeader(out.header, in.stamp_ns, in.seq);
  auto* b = allocSeq(out.targets, in.targets.size(), arena);
  for (std::size_t i = 0; i < in.targets.size(); ++i) {
    const auto& t = in.targets[i];
    b[i].tag_id = t.tag_id;
    b[i].family = cstr(t.family);
    setVec(b[i].position, t.position_w);
    setVec(b[i].normal, t.normal_w);
    b[i].sightings = t.sightings;
    b[i].first_seen_ns = t.first_seen_ns;
    b[i].last_seen_ns = t.last_seen_ns;
    b[i].spread_m = t.spread_m;
    b[i].best_margin = t.best_margin;
  }
}
std::string fromIdl(const slider_target_TargetList& in, core::TargetList& out) {
  getHeader(in.header, out.stamp_ns, out.seq);
  if (in.targets._length > slider_target_MAX_TARGETS) return tooLong("targets", in.targets._length, slider_target_MAX_TARGETS);
  out.targets.resize(in.targets._length);
  for (std::uint32_t i = 0; i < in.targets._length; ++i) {
    const auto& t = in.targets._buffer[i];
    if (!finite(t.position) || !finite(t.normal) || !finite(t.spread_m) || !finite(t.best_margin))
      return "targets[" + std::to_string(i) + "]: non-finite value";
    if (!nameOk(t.family)) return "targets[" + std::to_string(i) + "].family: too long";
    out.targets[i] = {t.tag_id, str(t.family), getVec(t.position), getVec(t.normal), t.sightings,
                      t.first_seen_ns, t.last_seen_ns, t.spread_m, t.best_margin};
  }
  return {};
}

// ---- mission -------------------------------------------------------------------------

void toIdl(const core::MissionCommand& in, slider_mission_MissionCommand& out, Arena&) {
  setHeader(out.header, in.stamp_ns, in.seq);
  out.command = static_cast<std::uint8_t>(in.command);
  out.issuer = cstr(in.issuer);
  out.reason = cstr(in.reason);
}
std::string fromIdl(const slider_mission_MissionCommand& in, core::MissionCommand& out) {
  getHeader(in.header, out.stamp_ns, out.seq);
  if (in.command > slider_mission_CMD_END) return "command: unknown value " + std::to_string(in.command);
  if (!nameOk(in.issuer)) return "issuer: too long";
  out.command = static_cast<core::MissionCommandKind>(in.command);
  out.issuer = str(in.issuer);
  out.reason = str(in.reason);
  return {};
}

void toIdl(const core::MissionStatus& in, slider_mission_MissionStatus& out, Arena&) {
  setHeader(out.header, in.stamp_ns, in.seq);
  out.state = static_cast<std::uint8_t>(in.state);
  out.started_ns = in.started_ns;
  out.ended_ns = in.ended_ns;
  out.end_reason = cstr(in.end_reason);
}
std::string fromIdl(const slider_mission_MissionStatus& in, core::MissionStatus& out) {
  getHeader(in.header, out.stamp_ns, out.seq);
  if (in.state > slider_mission_STATE_ABORTED) return "state: unknown value " + std::to_string(in.state);
  out.state = static_cast<core::MissionState>(in.state);
  out.started_ns = in.started_ns;
  out.ended_ns = in.ended_ns;
  out.end_reason = str(in.end_reason);
  return {};
}

// ---- truth ---------------------------------------------------------------------------

void toIdl(const core::GroundTruth& in, slider_truth_GroundTruth& out, Arena& arena) {
  setHeader(out.header, in.stamp_ns, in.seq);
  auto* b = allocSeq(out.targets, in.targets.size(), arena);
  for (std::size_t i = 0; i < in.targets.size(); ++i) {
    const auto& t = in.targets[i];
    b[i].tag_id = t.tag_id;
    setVec(b[i].position, t.position_w);
    setVec(b[i].normal, t.normal_w);
    b[i].seen = t.seen;
    b[i].seen_ns = t.seen_ns;
  }
  out.coverage = in.coverage;
  out.collisions = in.collisions;
  out.velocity_violations = in.velocity_violations;
  out.acceleration_violations = in.acceleration_violations;
  out.distance_m = in.distance_m;
  out.max_speed_mps = in.max_speed_mps;
  setVec(out.world_min, in.world_bounds_w.min);
  setVec(out.world_max, in.world_bounds_w.max);
}
std::string fromIdl(const slider_truth_GroundTruth& in, core::GroundTruth& out) {
  getHeader(in.header, out.stamp_ns, out.seq);
  if (in.targets._length > slider_target_MAX_TARGETS) return tooLong("targets", in.targets._length, slider_target_MAX_TARGETS);
  if (!finite(in.coverage) || !finite(in.distance_m) || !finite(in.max_speed_mps) || !finite(in.world_min) || !finite(in.world_max))
    return "non-finite value";
  out.targets.resize(in.targets._length);
  for (std::uint32_t i = 0; i < in.targets._length; ++i) {
    const auto& t = in.targets._buffer[i];
    if (!finite(t.position) || !finite(t.normal)) return "targets[" + std::to_string(i) + "]: non-finite value";
    out.targets[i] = {t.tag_id, getVec(t.position), getVec(t.normal), t.seen, t.seen_ns};
  }
  out.coverage = in.coverage;
  out.collisions = in.collisions;
  out.velocity_violations = in.velocity_violations;
  out.acceleration_violations = in.acceleration_violations;
  out.distance_m = in.distance_m;
  out.max_speed_mps = in.max_speed_mps;
  out.world_bounds_w.min = getVec(in.world_min);
  out.world_bounds_w.max = getVec(in.world_max);
  return {};
}

// ---- diag ----------------------------------------------------------------------------

void toIdl(const core::ComponentStats& in, slider_diag_ComponentStats& out, Arena& arena) {
  setHeader(out.header, in.stamp_ns, in.seq);
  out.component = cstr(in.component);
  out.host = cstr(in.host);
  out.pid = in.pid;
  out.state = static_cast<std::uint8_t>(in.state);
  out.cpu_percent = in.cpu_percent;
  out.rss_bytes = in.rss_bytes;
  out.peak_rss_bytes = in.peak_rss_bytes;
  auto* s = allocSeq(out.stages, in.stages.size(), arena);
  for (std::size_t i = 0; i < in.stages.size(); ++i) {
    const auto& t = in.stages[i];
    s[i] = {cstr(t.name), t.count, t.mean_ms, t.p50_ms, t.p95_ms, t.max_ms, t.last_ms, t.cpu_mean_ms};
  }
  auto named = [&](dds_sequence_slider_diag_NamedValue& seq, const std::vector<core::NamedValue>& v) {
    auto* b = allocSeq(seq, v.size(), arena);
    for (std::size_t i = 0; i < v.size(); ++i) b[i] = {cstr(v[i].name), v[i].value};
  };
  named(out.memory_bytes, in.memory_bytes);
  named(out.counters, in.counters);
}
std::string fromIdl(const slider_diag_ComponentStats& in, core::ComponentStats& out) {
  getHeader(in.header, out.stamp_ns, out.seq);
  if (!nameOk(in.component) || !nameOk(in.host)) return "component/host: name too long";
  if (in.state > slider_diag_STATE_ERROR) return "state: unknown value " + std::to_string(in.state);
  for (std::uint32_t n : {in.stages._length, in.memory_bytes._length, in.counters._length})
    if (n > slider_diag_MAX_ENTRIES) return tooLong("stages/memory_bytes/counters", n, slider_diag_MAX_ENTRIES);
  if (!finite(in.cpu_percent)) return "cpu_percent: non-finite value";
  out.component = str(in.component);
  out.host = str(in.host);
  out.pid = in.pid;
  out.state = static_cast<core::ComponentState>(in.state);
  out.cpu_percent = in.cpu_percent;
  out.rss_bytes = in.rss_bytes;
  out.peak_rss_bytes = in.peak_rss_bytes;
  out.stages.resize(in.stages._length);
  for (std::uint32_t i = 0; i < in.stages._length; ++i) {
    const auto& t = in.stages._buffer[i];
    if (!finite(t.mean_ms) || !finite(t.p50_ms) || !finite(t.p95_ms) || !finite(t.max_ms) || !finite(t.last_ms) ||
        !finite(t.cpu_mean_ms))
      return "stages[" + std::to_string(i) + "]: non-finite value";
    out.stages[i] = {str(t.name), t.count, t.mean_ms, t.p50_ms, t.p95_ms, t.max_ms, t.last_ms, t.cpu_mean_ms};
  }
  auto named = [](const dds_sequence_slider_diag_NamedValue& seq, std::vector<core::NamedValue>& v) {
    v.resize(seq._length);
    for (std::uint32_t i = 0; i < seq._length; ++i) v[i] = {str(seq._buffer[i].name), seq._buffer[i].value};
  };
  named(in.memory_bytes, out.memory_bytes);
  named(in.counters, out.counters);
  return {};
}

}  // namespace slider::msg
