#include "slider/core/trajectory.h"

#include <algorithm>

namespace slider::core {

double Trajectory::duration() const {
  double d = 0.0;
  for (const auto& p : pieces) d += p.duration_s;
  return d;
}

TrajectoryState Trajectory::evaluateLocal(double t_s) const {
  TrajectoryState s;
  if (pieces.empty()) return s;
  bool past_end = false;
  std::size_t k = 0;
  double t = std::max(0.0, t_s);
  for (; k < pieces.size(); ++k) {
    if (t <= pieces[k].duration_s || k + 1 == pieces.size()) break;
    t -= pieces[k].duration_s;
  }
  const PolyPiece& pc = pieces[k];
  if (t > pc.duration_s) { t = pc.duration_s; past_end = true; }
  double tp[6] = {1, t, t * t, t * t * t, t * t * t * t, t * t * t * t * t};
  for (int i = 0; i < 6; ++i) s.position += pc.coeffs.col(i) * tp[i];
  for (int i = 1; i < 6; ++i) s.velocity += pc.coeffs.col(i) * (i * tp[i - 1]);
  for (int i = 2; i < 6; ++i) s.acceleration += pc.coeffs.col(i) * (i * (i - 1) * tp[i - 2]);
  for (int i = 0; i < 4; ++i) s.yaw += pc.yaw_coeffs[i] * tp[i];
  for (int i = 1; i < 4; ++i) s.yaw_rate += pc.yaw_coeffs[i] * (i * tp[i - 1]);
  s.yaw = wrapAngle(s.yaw);
  if (past_end) { s.velocity.setZero(); s.acceleration.setZero(); s.yaw_rate = 0.0; }
  return s;
}

TrajectoryState Trajectory::evaluate(TimeNs t_ns) const {
  return evaluateLocal(toSec(t_ns - start_time_ns));
}

}  // namespace slider::core
