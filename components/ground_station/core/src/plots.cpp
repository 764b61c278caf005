#include "slider/ground_station/plots.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>
#include <string>

#include "chart.h"

namespace slider::ground_station {

namespace {

using chart::LegendItem;
using chart::Series;

const cv::Scalar kWhite(255, 255, 255);
const cv::Scalar kBlack(0, 0, 0);
const cv::Scalar kFound(0, 160, 0);
const cv::Scalar kMissed(0, 0, 220);
const cv::Scalar kFrontier(200, 0, 200);
constexpr double kMB = 1024.0 * 1024.0;

cv::Mat blank(cv::Size size) { return cv::Mat(size, CV_8UC3, kWhite); }

std::vector<cv::Vec3b> viridis() {
  cv::Mat g(256, 1, CV_8UC1);
  for (int i = 0; i < 256; ++i) g.at<std::uint8_t>(i) = static_cast<std::uint8_t>(i);
  cv::Mat c;
  cv::applyColorMap(g, c, cv::COLORMAP_VIRIDIS);
  std::vector<cv::Vec3b> lut(256);
  for (int i = 0; i < 256; ++i) lut[static_cast<std::size_t>(i)] = c.at<cv::Vec3b>(i);
  return lut;
}

cv::Scalar toScalar(const cv::Vec3b& v) { return {static_cast<double>(v[0]), static_cast<double>(v[1]), static_cast<double>(v[2])}; }

}  // namespace

cv::Mat plotTopView(const RunMetrics& m, const std::vector<core::FrontierCluster>& frontiers, cv::Size size) {
  cv::Mat img = blank(size);
  core::Aabb b = m.world_bounds_w;
  const bool have_world = !b.empty();
  if (!have_world) {
    for (const auto& p : m.trajectory) b.extend(p.position_w);
    for (const auto& t : m.truth_targets) b.extend(t.position_w);
    for (const auto& f : frontiers) b.extend(f.centroid_w);
  }
  double x0 = 0, x1 = 10, y0 = 0, y1 = 10;
  if (!b.empty()) {
    const double pad = 0.04 * std::max({b.max.x() - b.min.x(), b.max.y() - b.min.y(), 1.0});
    x0 = b.min.x() - pad; x1 = b.max.x() + pad;
    y0 = b.min.y() - pad; y1 = b.max.y() + pad;
  }
  const int bar_w = 110;
  const cv::Rect panel(0, 0, size.width - bar_w, size.height);
  std::size_t perceived = 0, geometric_only = 0, missed = 0;
  std::vector<bool> perceived_flag(m.truth_targets.size(), false);
  for (const auto& d : m.detections)
    if (d.verdict == DetectionVerdict::kMatched && d.truth_index >= 0 &&
        static_cast<std::size_t>(d.truth_index) < perceived_flag.size())
      perceived_flag[static_cast<std::size_t>(d.truth_index)] = true;
  for (std::size_t i = 0; i < m.truth_targets.size(); ++i) {
    if (perceived_flag[i]) ++perceived;
    else if (m.truth_targets[i].seen) ++geometric_only;
    else ++missed;
  }
  const std::string title = "Top view: trajectory, targets (" + std::to_string(perceived + geometric_only) + "/" +
                            std::to_string(m.truth_targets.size()) + " found), " + std::to_string(frontiers.size()) +
                            " frontier clusters";
  const chart::Axes ax = chart::drawFrame(img, panel, x0, x1, y0, y1, title, "x (m)", "y (m)", true);
  cv::Mat clip = img(ax.area);
  const cv::Point2d off(ax.area.x, ax.area.y);
  auto px = [&](const core::Vec3& p) { return ax.toPx(p.x(), p.y()) - off; };

  if (have_world)
    cv::rectangle(clip, px(m.world_bounds_w.min), px(m.world_bounds_w.max), cv::Scalar(90, 90, 90), 2, cv::LINE_AA);

  // Trajectory coloured by time.
  const auto lut = viridis();
  double t0 = 0.0, t1 = 1.0;
  if (!m.trajectory.empty()) {
    t0 = m.trajectory.front().t_s;
    t1 = std::max(t0 + 1e-6, m.trajectory.back().t_s);
  }
  auto colorAt = [&](double t) {
    const int i = std::clamp(static_cast<int>(255.0 * (t - t0) / (t1 - t0)), 0, 255);
    return toScalar(lut[static_cast<std::size_t>(i)]);
  };
  for (std::size_t i = 1; i < m.trajectory.size(); ++i)
    cv::line(clip, px(m.trajectory[i - 1].position_w), px(m.trajectory[i].position_w), colorAt(m.trajectory[i].t_s), 2,
             cv::LINE_AA);

  for (const auto& f : frontiers)
    if (f.centroid_w.allFinite())
      cv::drawMarker(clip, px(f.centroid_w), kFrontier, cv::MARKER_TILTED_CROSS, 9, 2, cv::LINE_AA);

  for (std::size_t i = 0; i < m.truth_targets.size(); ++i) {
    const auto& t = m.truth_targets[i];
    const cv::Point2d p = px(t.position_w);
    if (perceived_flag[i]) cv::circle(clip, p, 7, kFound, cv::FILLED, cv::LINE_AA);
    else if (t.seen) cv::circle(clip, p, 7, kFound, 2, cv::LINE_AA);
    else cv::circle(clip, p, 7, kMissed, cv::FILLED, cv::LINE_AA);
    chart::text(clip, std::to_string(t.tag_id), {cvRound(p.x) + 9, cvRound(p.y) - 6}, 0.45,
                perceived_flag[i] || t.seen ? kFound : kMissed, 1);
  }
  if (!m.trajectory.empty()) {
    cv::drawMarker(clip, px(m.trajectory.front().position_w), kBlack, cv::MARKER_TRIANGLE_UP, 14, 2, cv::LINE_AA);
    cv::drawMarker(clip, px(m.trajectory.back().position_w), kBlack, cv::MARKER_SQUARE, 12, 2, cv::LINE_AA);
  }
  std::vector<LegendItem> legend = {
      {"trajectory (colour = time)", toScalar(lut[128]), LegendItem::kLine},
      {"start (triangle) / end (square)", kBlack, LegendItem::kLine},
      {"target perceived (AprilTag): " + std::to_string(perceived), kFound, LegendItem::kFilledCircle},
      {"target seen, geometric only: " + std::to_string(geometric_only), kFound, LegendItem::kRing},
      {"target missed: " + std::to_string(missed), kMissed, LegendItem::kFilledCircle},
      {"frontier cluster centroid", kFrontier, LegendItem::kCross},
  };
  if (have_world) legend.push_back({"world bounds", cv::Scalar(90, 90, 90), LegendItem::kLine});
  chart::drawLegend(img, ax, legend);
  if (m.trajectory.empty()) chart::noData(img, ax, "no trajectory");

  // Colour bar (mission time).
  const cv::Rect bar(size.width - bar_w + 20, ax.area.y, 22, ax.area.height);
  for (int r = 0; r < bar.height; ++r) {
    const int i = std::clamp(255 - 255 * r / std::max(1, bar.height - 1), 0, 255);
    cv::line(img, {bar.x, bar.y + r}, {bar.x + bar.width - 1, bar.y + r}, toScalar(lut[static_cast<std::size_t>(i)]));
  }
  cv::rectangle(img, bar, kBlack, 1);
  double step = 1.0;
  for (const double v : chart::niceTicks(t0, t1, 6, &step)) {
    const int y = bar.y + bar.height - static_cast<int>((v - t0) / (t1 - t0) * bar.height);
    cv::line(img, {bar.x + bar.width, y}, {bar.x + bar.width + 4, y}, kBlack, 1);
    chart::text(img, chart::tickLabel(v, step), {bar.x + bar.width + 6, y + 5}, 0.4);
  }
  chart::textCentered(img, "time (s)", {bar.x + bar.width / 2 + 10, bar.y - 12}, 0.45);
  return img;
}

cv::Mat plotCoverage(const RunMetrics& m, cv::Size size) {
  cv::Mat img = blank(size);
  const int h = size.height / 2;
  Series cov{"coverage of target-relevant surface", {}, {}, chart::palette(0)};
  for (const auto& p : m.coverage_series) {
    cov.x.push_back(p.t_s);
    cov.y.push_back(100.0 * p.value);
  }
  chart::lineChart(img, {0, 0, size.width, h}, {cov}, "Coverage over time", "mission time (s)", "coverage (%)", 0.0,
                   100.0);
  Series geo{"found (geometric model)", {}, {}, chart::palette(2), true};
  Series per{"found (AprilTag perception)", {}, {}, chart::palette(1), true};
  for (const auto& p : m.targets_series) {
    geo.x.push_back(p.t_s);
    geo.y.push_back(static_cast<double>(p.geometric));
    per.x.push_back(p.t_s);
    per.y.push_back(static_cast<double>(p.perception));
  }
  std::vector<Series> s = {geo, per};
  if (!geo.x.empty() && m.targets_total > 0) {
    const double tot = static_cast<double>(m.targets_total);
    s.push_back({"total targets (" + std::to_string(m.targets_total) + ")", {geo.x.front(), geo.x.back()}, {tot, tot},
                 cv::Scalar(90, 90, 90), false, true, 2});
  }
  chart::lineChart(img, {0, h, size.width, size.height - h}, s, "Targets found over time", "mission time (s)",
                   "targets", 0.0, static_cast<double>(m.targets_total) + 1.0);
  return img;
}

cv::Mat plotMemory(const RunMetrics& m, cv::Size size) {
  cv::Mat img = blank(size);
  const int h = size.height / 2;
  std::vector<Series> procs;
  for (std::size_t i = 0; i < m.processes.size(); ++i) {
    const auto& p = m.processes[i];
    Series s{p.component + " (peak " + chart::tickLabel(static_cast<double>(p.peak_rss_bytes) / kMB, 0.1) + " MB)",
             {}, {}, chart::palette(i)};
    for (const auto& v : p.series) {
      s.x.push_back(v.t_s);
      s.y.push_back(v.value / kMB);
    }
    procs.push_back(std::move(s));
  }
  chart::lineChart(img, {0, 0, size.width, h}, procs, "Process memory (RSS) over time", "mission time (s)",
                   "RSS (MB)");
  std::vector<Series> structs;
  for (std::size_t i = 0; i < m.structures.size(); ++i) {
    const auto& st = m.structures[i];
    Series s{st.component + "/" + st.name + " (peak " +
                 chart::tickLabel(static_cast<double>(st.peak_bytes) / kMB, 0.01) + " MB)",
             {}, {}, chart::palette(i)};
    for (const auto& v : st.series) {
      s.x.push_back(v.t_s);
      s.y.push_back(v.value / kMB);
    }
    structs.push_back(std::move(s));
  }
  chart::lineChart(img, {0, h, size.width, size.height - h}, structs, "Memory per data structure over time",
                   "mission time (s)", "memory (MB)");
  return img;
}

cv::Mat plotStageTiming(const StageSummary& s, cv::Size size, int bins) {
  cv::Mat img = blank(size);
  const int w = size.width / 2;
  const std::string name = s.stage + " [" + s.component + "]";

  // Histogram of sampled per-update times.
  std::vector<double> v;
  for (const double x : s.samples_ms)
    if (std::isfinite(x)) v.push_back(x);
  const cv::Rect left(0, 0, w, size.height);
  double lo = 0.0, hi = 1.0;
  if (!v.empty()) {
    lo = *std::min_element(v.begin(), v.end());
    hi = *std::max_element(v.begin(), v.end());
    if (!(hi > lo)) { lo -= 0.5; hi += 0.5; }
    lo = std::max(0.0, lo);
  }
  bins = std::max(1, bins);
  std::vector<int> counts(static_cast<std::size_t>(bins), 0);
  for (const double x : v) {
    const int b = std::clamp(static_cast<int>((x - lo) / (hi - lo) * bins), 0, bins - 1);
    ++counts[static_cast<std::size_t>(b)];
  }
  const int cmax = counts.empty() ? 1 : std::max(1, *std::max_element(counts.begin(), counts.end()));
  const double half_bin = 0.5 * (hi - lo) / std::max(1, bins);
  const chart::Axes ax = chart::drawFrame(img, left, std::max(0.0, lo - half_bin), hi + half_bin, 0.0, cmax * 1.12,
                                          name + ": histogram (" + std::to_string(v.size()) + " samples)",
                                          "time per update (ms)", "samples");
  if (v.empty()) {
    chart::noData(img, ax, "no samples");
  } else {
    for (int b = 0; b < bins; ++b) {
      const double a = lo + (hi - lo) * b / bins, e = lo + (hi - lo) * (b + 1) / bins;
      const cv::Point2d p0 = ax.toPx(a, 0.0), p1 = ax.toPx(e, counts[static_cast<std::size_t>(b)]);
      cv::rectangle(img, cv::Point(cvRound(p0.x) + 1, cvRound(p1.y)), cv::Point(cvRound(p1.x) - 1, cvRound(p0.y)),
                    chart::palette(0), cv::FILLED);
    }
    std::vector<LegendItem> legend = {{"sampled last_ms per stats message", chart::palette(0), LegendItem::kBox}};
    auto vline = [&](double x, const cv::Scalar& c, const std::string& label) {
      if (!std::isfinite(x) || x < lo || x > hi) return;
      chart::dashedLine(img, ax.toPx(x, 0.0), ax.toPx(x, cmax * 1.12), c, 2);
      legend.push_back({label, c, LegendItem::kDashed});
    };
    vline(s.mean_ms, chart::palette(3), "run mean " + chart::tickLabel(s.mean_ms, 0.001) + " ms");
    vline(s.p95_ms, chart::palette(1), "p95 " + chart::tickLabel(s.p95_ms, 0.001) + " ms");
    chart::drawLegend(img, ax, legend, false);
  }

  // Percentiles over time.
  Series p50{"p50", {}, {}, chart::palette(2)}, p95{"p95", {}, {}, chart::palette(1)},
      mx{"max", {}, {}, chart::palette(3)}, mean{"run mean", {}, {}, chart::palette(0), false, true};
  for (const auto& p : s.series) {
    for (Series* ser : {&p50, &p95, &mx, &mean}) ser->x.push_back(p.t_s);
    p50.y.push_back(p.p50_ms);
    p95.y.push_back(p.p95_ms);
    mx.y.push_back(p.max_ms);
    mean.y.push_back(p.mean_ms);
  }
  chart::lineChart(img, {w, 0, size.width - w, size.height}, {mx, p95, p50, mean}, name + ": over time",
                   "mission time (s)", "time per update (ms)");
  return img;
}

}  // namespace slider::ground_station
