#include "chart.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <opencv2/imgproc.hpp>

namespace slider::ground_station::chart {

namespace {
constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;
const cv::Scalar kBlack(0, 0, 0);
const cv::Scalar kGrid(225, 225, 225);
}  // namespace

cv::Point2d Axes::toPx(double x, double y) const {
  const double fx = x1 > x0 ? (x - x0) / (x1 - x0) : 0.5;
  const double fy = y1 > y0 ? (y - y0) / (y1 - y0) : 0.5;
  return {area.x + fx * area.width, area.y + area.height - fy * area.height};
}

cv::Scalar palette(std::size_t i) {
  // Tableau 10 (BGR).
  static const cv::Scalar p[] = {{180, 119, 31}, {14, 127, 255}, {44, 160, 44}, {40, 39, 214}, {189, 103, 148},
                                 {75, 86, 140},  {194, 119, 227}, {127, 127, 127}, {34, 189, 188}, {207, 190, 23}};
  return p[i % 10];
}

std::vector<double> niceTicks(double lo, double hi, int target, double* step_out) {
  std::vector<double> t;
  if (!(hi > lo) || !std::isfinite(lo) || !std::isfinite(hi)) return t;
  const double raw = (hi - lo) / std::max(1, target);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  const double n = raw / mag;
  const double step = (n < 1.5 ? 1.0 : n < 3.0 ? 2.0 : n < 7.0 ? 5.0 : 10.0) * mag;
  if (step_out) *step_out = step;
  for (double v = std::ceil(lo / step - 1e-9) * step; v <= hi + step * 1e-9; v += step) {
    t.push_back(std::abs(v) < step * 1e-9 ? 0.0 : v);
    if (t.size() > 100) break;
  }
  return t;
}

std::string tickLabel(double v, double step) {
  const int decimals = step > 0.0 ? std::max(0, static_cast<int>(-std::floor(std::log10(step) + 1e-9))) : 2;
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*f", std::min(decimals, 6), v);
  return buf;
}

cv::Size textSize(const std::string& s, double scale, int thickness) {
  int baseline = 0;
  return cv::getTextSize(s, kFont, scale, thickness, &baseline);
}

void text(cv::Mat& img, const std::string& s, cv::Point org, double scale, cv::Scalar color, int thickness) {
  cv::putText(img, s, org, kFont, scale, color, thickness, cv::LINE_AA);
}

void textCentered(cv::Mat& img, const std::string& s, cv::Point center, double scale, cv::Scalar color,
                  int thickness) {
  const cv::Size ts = textSize(s, scale, thickness);
  text(img, s, {center.x - ts.width / 2, center.y + ts.height / 2}, scale, color, thickness);
}

void textVertical(cv::Mat& img, const std::string& s, cv::Point center, double scale) {
  int baseline = 0;
  const cv::Size ts = cv::getTextSize(s, kFont, scale, 1, &baseline);
  cv::Mat tmp(ts.height + baseline + 4, ts.width + 4, img.type(), cv::Scalar(255, 255, 255));
  cv::putText(tmp, s, {2, ts.height + 2}, kFont, scale, kBlack, 1, cv::LINE_AA);
  cv::Mat rot;
  cv::rotate(tmp, rot, cv::ROTATE_90_COUNTERCLOCKWISE);
  cv::Rect dst(center.x - rot.cols / 2, center.y - rot.rows / 2, rot.cols, rot.rows);
  const cv::Rect clipped = dst & cv::Rect(0, 0, img.cols, img.rows);
  if (clipped.area() <= 0) return;
  const cv::Rect src(clipped.x - dst.x, clipped.y - dst.y, clipped.width, clipped.height);
  cv::Mat roi = img(clipped);
  cv::min(roi, rot(src), roi);
}

void dashedLine(cv::Mat& img, cv::Point2d a, cv::Point2d b, cv::Scalar color, int thickness) {
  const double len = cv::norm(b - a);
  const double dash = 8.0, gap = 5.0;
  if (len < 1e-9) return;
  const cv::Point2d dir = (b - a) / len;
  for (double s = 0.0; s < len; s += dash + gap) {
    const double e = std::min(len, s + dash);
    cv::line(img, a + dir * s, a + dir * e, color, thickness, cv::LINE_AA);
  }
}

Axes drawFrame(cv::Mat& img, cv::Rect panel, double x0, double x1, double y0, double y1, const std::string& title,
               const std::string& xlabel, const std::string& ylabel, bool equal_aspect) {
  const int left = 80, right = 25, top = 40, bottom = 55;
  Axes ax;
  ax.area = cv::Rect(panel.x + left, panel.y + top, std::max(10, panel.width - left - right),
                     std::max(10, panel.height - top - bottom));
  if (!(x1 > x0)) { x0 -= 0.5; x1 += 0.5; }
  if (!(y1 > y0)) { y0 -= 0.5; y1 += 0.5; }
  if (equal_aspect) {
    const double sx = (x1 - x0) / ax.area.width, sy = (y1 - y0) / ax.area.height;
    const double s = std::max(sx, sy);
    const double cx = 0.5 * (x0 + x1), cy = 0.5 * (y0 + y1);
    x0 = cx - 0.5 * s * ax.area.width;
    x1 = cx + 0.5 * s * ax.area.width;
    y0 = cy - 0.5 * s * ax.area.height;
    y1 = cy + 0.5 * s * ax.area.height;
  }
  ax.x0 = x0; ax.x1 = x1; ax.y0 = y0; ax.y1 = y1;

  double xs = 1.0, ys = 1.0;
  const auto xt = niceTicks(x0, x1, std::max(3, ax.area.width / 110), &xs);
  const auto yt = niceTicks(y0, y1, std::max(3, ax.area.height / 60), &ys);
  for (const double v : xt) {
    const cv::Point2d p = ax.toPx(v, y0);
    cv::line(img, {static_cast<int>(p.x), ax.area.y}, {static_cast<int>(p.x), ax.area.y + ax.area.height}, kGrid, 1);
    cv::line(img, {static_cast<int>(p.x), ax.area.y + ax.area.height},
             {static_cast<int>(p.x), ax.area.y + ax.area.height + 5}, kBlack, 1);
    textCentered(img, tickLabel(v, xs), {static_cast<int>(p.x), ax.area.y + ax.area.height + 16}, 0.42);
  }
  for (const double v : yt) {
    const cv::Point2d p = ax.toPx(x0, v);
    cv::line(img, {ax.area.x, static_cast<int>(p.y)}, {ax.area.x + ax.area.width, static_cast<int>(p.y)}, kGrid, 1);
    cv::line(img, {ax.area.x - 5, static_cast<int>(p.y)}, {ax.area.x, static_cast<int>(p.y)}, kBlack, 1);
    const std::string l = tickLabel(v, ys);
    const cv::Size ts = textSize(l, 0.42);
    text(img, l, {ax.area.x - 8 - ts.width, static_cast<int>(p.y) + ts.height / 2}, 0.42);
  }
  cv::rectangle(img, ax.area, kBlack, 1);
  double title_scale = 0.62;
  while (title_scale > 0.35 && textSize(title, title_scale, 2).width > panel.width - 20) title_scale -= 0.04;
  textCentered(img, title, {panel.x + panel.width / 2, panel.y + 18}, title_scale, kBlack, 2);
  textCentered(img, xlabel, {ax.area.x + ax.area.width / 2, ax.area.y + ax.area.height + 40}, 0.5);
  textVertical(img, ylabel, {panel.x + 16, ax.area.y + ax.area.height / 2}, 0.5);
  return ax;
}

void drawLegend(cv::Mat& img, const Axes& ax, const std::vector<LegendItem>& items, bool top_left) {
  if (items.empty()) return;
  int w = 0;
  for (const auto& it : items) w = std::max(w, textSize(it.label, 0.45).width);
  const int row = 20, box_w = w + 50, box_h = static_cast<int>(items.size()) * row + 8;
  const int x = top_left ? ax.area.x + 8 : ax.area.x + ax.area.width - box_w - 8;
  const int y = ax.area.y + 8;
  cv::Rect box(x, y, box_w, box_h);
  box &= cv::Rect(0, 0, img.cols, img.rows);
  cv::Mat roi = img(box);
  cv::Mat white(roi.size(), roi.type(), cv::Scalar(255, 255, 255));
  cv::addWeighted(roi, 0.15, white, 0.85, 0.0, roi);
  cv::rectangle(img, box, cv::Scalar(160, 160, 160), 1);
  for (std::size_t i = 0; i < items.size(); ++i) {
    const int cy = y + 14 + static_cast<int>(i) * row;
    const cv::Point a(x + 8, cy - 4), b(x + 34, cy - 4), c(x + 21, cy - 4);
    const auto& it = items[i];
    switch (it.kind) {
      case LegendItem::kLine: cv::line(img, a, b, it.color, 2, cv::LINE_AA); break;
      case LegendItem::kDashed: dashedLine(img, a, b, it.color, 2); break;
      case LegendItem::kFilledCircle: cv::circle(img, c, 6, it.color, cv::FILLED, cv::LINE_AA); break;
      case LegendItem::kRing: cv::circle(img, c, 6, it.color, 2, cv::LINE_AA); break;
      case LegendItem::kCross:
        cv::drawMarker(img, c, it.color, cv::MARKER_TILTED_CROSS, 10, 2, cv::LINE_AA);
        break;
      case LegendItem::kBox: cv::rectangle(img, {x + 12, cy - 10}, {x + 30, cy + 2}, it.color, cv::FILLED); break;
    }
    text(img, it.label, {x + 42, cy}, 0.45);
  }
}

void noData(cv::Mat& img, const Axes& ax, const std::string& why) {
  textCentered(img, why, {ax.area.x + ax.area.width / 2, ax.area.y + ax.area.height / 2}, 0.7,
               cv::Scalar(120, 120, 120), 2);
}

void lineChart(cv::Mat& img, cv::Rect panel, const std::vector<Series>& series, const std::string& title,
               const std::string& xlabel, const std::string& ylabel, std::optional<double> y_min,
               std::optional<double> y_max) {
  const double inf = std::numeric_limits<double>::infinity();
  double x0 = inf, x1 = -inf, y0 = inf, y1 = -inf;
  bool any = false;
  for (const auto& s : series)
    for (std::size_t i = 0; i < std::min(s.x.size(), s.y.size()); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      any = true;
      x0 = std::min(x0, s.x[i]); x1 = std::max(x1, s.x[i]);
      y0 = std::min(y0, s.y[i]); y1 = std::max(y1, s.y[i]);
    }
  if (!any) { x0 = 0; x1 = 1; y0 = 0; y1 = 1; }
  if (y_min) y0 = std::min(*y_min, y0);
  if (y_max) y1 = *y_max;
  else if (y1 > y0) y1 += 0.08 * (y1 - y0);
  else y1 = y0 + 1.0;
  const Axes ax = drawFrame(img, panel, x0, x1, y0, y1, title, xlabel, ylabel);
  if (!any) { noData(img, ax); return; }
  std::vector<LegendItem> legend;
  cv::Mat clip = img(ax.area);
  for (std::size_t k = 0; k < series.size(); ++k) {
    const auto& s = series[k];
    std::vector<cv::Point2d> pts;
    for (std::size_t i = 0; i < std::min(s.x.size(), s.y.size()); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      const cv::Point2d p = ax.toPx(s.x[i], s.y[i]) - cv::Point2d(ax.area.x, ax.area.y);
      if (s.step && !pts.empty()) pts.emplace_back(p.x, pts.back().y);
      pts.push_back(p);
    }
    if (pts.empty()) continue;
    if (pts.size() == 1) {
      cv::circle(clip, pts[0], 3, s.color, cv::FILLED, cv::LINE_AA);
    } else if (s.dashed) {
      for (std::size_t i = 1; i < pts.size(); ++i) dashedLine(clip, pts[i - 1], pts[i], s.color, s.thickness);
    } else {
      std::vector<cv::Point> ip;
      ip.reserve(pts.size());
      for (const auto& p : pts) ip.emplace_back(cvRound(p.x), cvRound(p.y));
      cv::polylines(clip, ip, false, s.color, s.thickness, cv::LINE_AA);
    }
    if (!s.label.empty()) legend.push_back({s.label, s.color, s.dashed ? LegendItem::kDashed : LegendItem::kLine});
  }
  drawLegend(img, ax, legend);
}

}  // namespace slider::ground_station::chart
