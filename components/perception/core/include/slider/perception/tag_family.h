#pragma once
// Tag family facts and pattern images, from libapriltag (for rendering tags, e.g. in the
// simulator or in tests, and for turning a tag size into an image size).
#include <opencv2/core/mat.hpp>

#include <cstdint>
#include <string>

namespace slider::perception {

struct TagFamilyInfo {
  std::string name;
  std::uint32_t ncodes = 0;     // valid ids are [0, ncodes)
  std::uint32_t nbits = 0;      // payload bits
  int total_width = 0;          // cells across the pattern image, incl. the outer border
  int width_at_border = 0;      // cells across the black square (= the "tag size")
  bool reversed_border = false; // true for tagStandard*/tagCircle* (white inside black)
};

// Throws std::invalid_argument for an unknown family (see supportedTagFamilies()).
[[nodiscard]] TagFamilyInfo tagFamilyInfo(const std::string& family);

// The pattern of tag `id`: CV_8UC1, total_width x total_width cells, one pixel per cell,
// 0 = black, 255 = white, as libapriltag's apriltag_to_image renders it. Throws std::invalid_argument for an unknown family or an
// id outside [0, ncodes).
[[nodiscard]] cv::Mat tagPattern(const std::string& family, int id);

}  // namespace slider::perception
