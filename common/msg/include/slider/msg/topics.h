#pragma once
// THE topic table: every topic of the system, its types, QoS profile and depth, in one place.
//
//   name                       core type                    profile   depth  lockstep-tracked
//   sim/clock                  ClockTick                    reliable      1  no (it drives the steps)
//   sim/lockstep               LockstepAck (key component)  reliable      1  no (the protocol itself)
//   sim/truth                  GroundTruth                  state         1  yes
//   odom                       Odometry                     sensor       10  yes
//   lidar/points               LidarScan                    sensor        4  yes
//   camera/images              CameraImage                  sensor        8  yes
//   map/update                 MapUpdate (deltas+keyframes) reliable     50  yes
//   map/keyframe               MapUpdate (keyframes)        state         1  yes
//   frontier/clusters          FrontierClusterDelta         reliable    100  yes
//   frontier/clusters_state    FrontierClusterDelta (full)  state         1  yes
//   viewpoint/clusters         ViewpointClusterSet          state         1  yes
//   topology/graph             TopoGraph                    state         1  yes
//   planning/trajectory        Trajectory                   state         1  yes
//   planning/status            PlannerStatus                state         1  yes
//   targets/detections         TargetList                   state         1  yes
//   mission/command            MissionCommand               state         1  no (many writers)
//   mission/status             MissionStatus                state         1  no
//   diag/stats                 ComponentStats (key comp.)   state         1  no (every component writes)
//
// "sensor" = best-effort keep-last (made reliable in lockstep runs), "reliable" = reliable
// keep-last volatile, "state" = reliable keep-last transient-local (late joiners catch up).
#include "slider/dds/qos.h"
#include "slider/msg/convert.h"

namespace slider::msg::topics {

#define SLIDER_TOPIC(Tag, CoreT, IdlT, Name, Frame, Profile, Depth, Tracked)            \
  struct Tag {                                                                          \
    using Core = core::CoreT;                                                           \
    using Idl = IdlT;                                                                   \
    static constexpr const char* kName = Name;                                          \
    static constexpr const char* kFrameId = Frame;                                      \
    static constexpr dds::QosProfile kProfile = dds::QosProfile::Profile;               \
    static constexpr int kDepth = Depth;                                                \
    static constexpr bool kLockstepTracked = Tracked;                                   \
    static const dds_topic_descriptor_t* descriptor() { return &IdlT##_desc; }          \
  };

SLIDER_TOPIC(SimClock, ClockTick, slider_clock_ClockTick, "sim/clock", "", kReliable, 1, false)
SLIDER_TOPIC(Lockstep, LockstepAck, slider_clock_LockstepAck, "sim/lockstep", "", kReliable, 1, false)
SLIDER_TOPIC(SimTruth, GroundTruth, slider_truth_GroundTruth, "sim/truth", "world", kState, 1, true)
SLIDER_TOPIC(Odom, Odometry, slider_sensor_Odometry, "odom", "world", kSensor, 10, true)
SLIDER_TOPIC(LidarPoints, LidarScan, slider_sensor_LidarScan, "lidar/points", "world", kSensor, 4, true)
SLIDER_TOPIC(CameraImages, CameraImage, slider_sensor_CameraImage, "camera/images", "camera", kSensor, 8, true)
SLIDER_TOPIC(MapUpdates, MapUpdate, slider_grid_MapUpdate, "map/update", "world", kReliable, 50, true)
SLIDER_TOPIC(MapKeyframe, MapUpdate, slider_grid_MapUpdate, "map/keyframe", "world", kState, 1, true)
SLIDER_TOPIC(FrontierClusters, FrontierClusterDelta, slider_frontier_FrontierClusterDelta, "frontier/clusters", "world", kReliable, 100, true)
SLIDER_TOPIC(FrontierClustersState, FrontierClusterDelta, slider_frontier_FrontierClusterDelta, "frontier/clusters_state", "world", kState, 1, true)
SLIDER_TOPIC(ViewpointClusters, ViewpointClusterSet, slider_viewpoints_ViewpointClusterSet, "viewpoint/clusters", "world", kState, 1, true)
SLIDER_TOPIC(TopologyGraph, TopoGraph, slider_topology_TopoGraph, "topology/graph", "world", kState, 1, true)
SLIDER_TOPIC(PlanningTrajectory, Trajectory, slider_planning_Trajectory, "planning/trajectory", "world", kState, 1, true)
SLIDER_TOPIC(PlanningStatus, PlannerStatus, slider_planning_PlannerStatus, "planning/status", "world", kState, 1, true)
SLIDER_TOPIC(TargetDetections, TargetList, slider_target_TargetList, "targets/detections", "world", kState, 1, true)
SLIDER_TOPIC(MissionCommands, MissionCommand, slider_mission_MissionCommand, "mission/command", "", kState, 1, false)
SLIDER_TOPIC(MissionStatusTopic, MissionStatus, slider_mission_MissionStatus, "mission/status", "", kState, 1, false)
SLIDER_TOPIC(DiagStats, ComponentStats, slider_diag_ComponentStats, "diag/stats", "", kState, 1, false)

#undef SLIDER_TOPIC

}  // namespace slider::msg::topics
