#pragma once
// QoS profiles. Which topic uses which profile is decided in ONE table:
// common/msg/include/slider/msg/topics.h.
namespace slider::dds {

enum class QosProfile {
  kSensor,    // best-effort, keep-last depth, volatile: high-rate sensor streams
  kReliable,  // reliable, keep-last depth, volatile: deltas, commands
  kState,     // reliable, keep-last depth, transient-local: keyframes, graphs, status (late joiners catch up)
};

// In lockstep runs every sensor stream is made reliable so no sample is lost (determinism).
struct QosOptions {
  bool reliable_sensors = false;
};

}  // namespace slider::dds
