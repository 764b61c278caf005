#pragma once
// Run-report plots drawn with OpenCV (BGR, 8-bit, white background). Each function returns
// an image of exactly `size` pixels.
#include <opencv2/core.hpp>
#include <vector>

#include "slider/core/frontier.h"
#include "slider/ground_station/metrics.h"

namespace slider::ground_station {

// Top view (x right, y up, metres, equal aspect) of the world bounds, the trajectory coloured
// by mission time (colour bar), targets perceived (filled green), seen by the geometric model
// only (green ring), missed (red), with their ids, the final frontier cluster centroids.
cv::Mat plotTopView(const RunMetrics& m, const std::vector<core::FrontierCluster>& frontiers, cv::Size size);
// Coverage (%) over time (top) and targets found (geometric / perception / total) over time.
cv::Mat plotCoverage(const RunMetrics& m, cv::Size size);
// Per-process RSS (MB) over time (top) and per-structure memory (MB) over time (bottom).
cv::Mat plotMemory(const RunMetrics& m, cv::Size size);
// One stage: histogram of the sampled per-update times (left; the last_ms of every stats
// sample, since diag/stats carries no per-sample list) and p50 / p95 / max / run mean over
// time (right).
cv::Mat plotStageTiming(const StageSummary& s, cv::Size size, int bins);

}  // namespace slider::ground_station
