#pragma once
// IDL <-> core conversions. The only place (besides node .cpp files) that sees generated C.
//
// toIdl(core, idl, arena): fills an outgoing sample. Flat buffers and strings ALIAS the core
//   object (no copy): the sample is valid while `in` and `arena` live (i.e. for dds_write).
//   Header.seq and frame_id are set by the Writer.
// fromIdl(idl, core): deep-copies an incoming sample (safe to keep after the loan is
//   returned) and validates it. Returns an empty string when valid, otherwise the reason it
//   is rejected (NaN, over-long or inconsistent sequences, bad enum); the Reader drops such
//   samples and counts them in diag/stats.
#include <string>

#include "slider/core/clock.h"
#include "slider/core/diag.h"
#include "slider/core/frontier.h"
#include "slider/core/map_update.h"
#include "slider/core/mission.h"
#include "slider/core/planning.h"
#include "slider/core/sensor.h"
#include "slider/core/targets.h"
#include "slider/core/topology.h"
#include "slider/core/trajectory.h"
#include "slider/core/truth.h"
#include "slider/core/viewpoint.h"
#include "slider/msg/arena.h"

#include "clock.h"
#include "diag.h"
#include "frontier.h"
#include "map.h"
#include "mission.h"
#include "planning.h"
#include "sensor.h"
#include "target.h"
#include "topology.h"
#include "truth.h"
#include "viewpoint.h"

namespace slider::msg {

#define SLIDER_MSG_CONVERSION(CoreT, IdlT)                               \
  void toIdl(const core::CoreT& in, IdlT& out, Arena& arena);            \
  [[nodiscard]] std::string fromIdl(const IdlT& in, core::CoreT& out);

SLIDER_MSG_CONVERSION(ClockTick, slider_clock_ClockTick)
SLIDER_MSG_CONVERSION(LockstepAck, slider_clock_LockstepAck)
SLIDER_MSG_CONVERSION(Odometry, slider_sensor_Odometry)
SLIDER_MSG_CONVERSION(LidarScan, slider_sensor_LidarScan)
SLIDER_MSG_CONVERSION(CameraImage, slider_sensor_CameraImage)
SLIDER_MSG_CONVERSION(MapUpdate, slider_grid_MapUpdate)
SLIDER_MSG_CONVERSION(FrontierClusterDelta, slider_frontier_FrontierClusterDelta)
SLIDER_MSG_CONVERSION(ViewpointClusterSet, slider_viewpoints_ViewpointClusterSet)
SLIDER_MSG_CONVERSION(TopoGraph, slider_topology_TopoGraph)
SLIDER_MSG_CONVERSION(Trajectory, slider_planning_Trajectory)
SLIDER_MSG_CONVERSION(PlannerStatus, slider_planning_PlannerStatus)
SLIDER_MSG_CONVERSION(TargetList, slider_target_TargetList)
SLIDER_MSG_CONVERSION(MissionCommand, slider_mission_MissionCommand)
SLIDER_MSG_CONVERSION(MissionStatus, slider_mission_MissionStatus)
SLIDER_MSG_CONVERSION(GroundTruth, slider_truth_GroundTruth)
SLIDER_MSG_CONVERSION(ComponentStats, slider_diag_ComponentStats)

#undef SLIDER_MSG_CONVERSION

// Header helpers shared by every conversion.
inline core::TimeNs stampOf(const slider_common_Header& h) { return h.stamp_ns; }

}  // namespace slider::msg
