#pragma once
// Internal drawing helpers for the report plots: axes with nice ticks, labels, legend.
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

namespace slider::ground_station::chart {

struct Series {
  std::string label;
  std::vector<double> x, y;
  cv::Scalar color;
  bool step = false;      // draw as a step function (counts)
  bool dashed = false;
  int thickness = 2;
};

struct Axes {
  cv::Rect area;                 // plot area (inside the axes)
  double x0 = 0, x1 = 1, y0 = 0, y1 = 1;
  [[nodiscard]] cv::Point2d toPx(double x, double y) const;
};

cv::Scalar palette(std::size_t i);
std::vector<double> niceTicks(double lo, double hi, int target, double* step_out = nullptr);
std::string tickLabel(double v, double step);

void text(cv::Mat& img, const std::string& s, cv::Point org, double scale = 0.5, cv::Scalar color = {0, 0, 0},
          int thickness = 1);
cv::Size textSize(const std::string& s, double scale = 0.5, int thickness = 1);
void textCentered(cv::Mat& img, const std::string& s, cv::Point center, double scale = 0.5,
                  cv::Scalar color = {0, 0, 0}, int thickness = 1);
void textVertical(cv::Mat& img, const std::string& s, cv::Point center, double scale = 0.5);
void dashedLine(cv::Mat& img, cv::Point2d a, cv::Point2d b, cv::Scalar color, int thickness);

// Frame inside `panel`: reserves margins for title, tick labels and axis labels, draws the
// frame, ticks, grid, labels and title; returns the axes to draw data in.
Axes drawFrame(cv::Mat& img, cv::Rect panel, double x0, double x1, double y0, double y1, const std::string& title,
               const std::string& xlabel, const std::string& ylabel, bool equal_aspect = false);

struct LegendItem {
  std::string label;
  cv::Scalar color;
  enum Kind { kLine, kDashed, kFilledCircle, kRing, kCross, kBox } kind = kLine;
};
void drawLegend(cv::Mat& img, const Axes& ax, const std::vector<LegendItem>& items, bool top_left = true);

// Line chart with legend; empty series are skipped, "no data" is written when nothing is left.
void lineChart(cv::Mat& img, cv::Rect panel, const std::vector<Series>& series, const std::string& title,
               const std::string& xlabel, const std::string& ylabel, std::optional<double> y_min = 0.0,
               std::optional<double> y_max = std::nullopt);

void noData(cv::Mat& img, const Axes& ax, const std::string& why = "no data");

}  // namespace slider::ground_station::chart
