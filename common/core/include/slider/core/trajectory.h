#pragma once
// Piecewise-polynomial trajectory: position quintic per piece, yaw cubic per piece.
// p(t) = sum_{i=0..5} c_i t^i with t in [0, duration_s] local to the piece.
#include <cstdint>
#include <vector>

#include "slider/core/geometry.h"
#include "slider/core/time.h"

namespace slider::core {

struct PolyPiece {
  double duration_s = 0.0;
  Eigen::Matrix<double, 3, 6> coeffs = Eigen::Matrix<double, 3, 6>::Zero();  // rows x,y,z; col i = t^i
  Eigen::Vector4d yaw_coeffs = Eigen::Vector4d::Zero();                      // yaw(t) = sum y_i t^i (rad)
  bool operator==(const PolyPiece&) const = default;
};

struct TrajectoryState {
  Vec3 position = Vec3::Zero(), velocity = Vec3::Zero(), acceleration = Vec3::Zero();
  double yaw = 0.0, yaw_rate = 0.0;
};

struct Trajectory {
  TimeNs stamp_ns = 0;                 // when it was planned
  std::uint32_t seq = 0;
  std::uint64_t id = 0;                // increments per published trajectory
  TimeNs start_time_ns = 0;            // mission time at which piece 0 starts
  std::vector<PolyPiece> pieces;
  [[nodiscard]] double duration() const;
  // State at mission time t (clamped to [start, end]: before start = start, after end = end
  // state with zero velocity/acceleration).
  [[nodiscard]] TrajectoryState evaluate(TimeNs t_ns) const;
  [[nodiscard]] TrajectoryState evaluateLocal(double t_s) const;  // t from start
  bool operator==(const Trajectory&) const = default;
};

}  // namespace slider::core
