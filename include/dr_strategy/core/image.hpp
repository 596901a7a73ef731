#pragma once
// Image utilities: PNG files, resizing, tiling. OpenCV stays inside the .cpp.
#include <string>
#include <vector>

#include "dr_strategy/core/types.hpp"

namespace drs::core {

/// Writes `img` (rgb8) as a PNG; throws DataError naming the path if it cannot be written.
void savePng(const Image& img, const std::string& path);
/// Reads a PNG/JPEG as rgb8; throws DataError naming the path if missing or unreadable.
Image loadImage(const std::string& path);
/// Resizes with area averaging (down) or bilinear (up); returns a copy if the size matches.
Image resize(const Image& img, int width, int height);
/// Scales up by an integer factor with nearest-neighbour pixels (for looking at 64x64 frames).
Image upscaleNearest(const Image& img, int factor);
/// Lays `tiles` (all the same size) out in rows of `cols`, with `gap` pixels of grey between.
Image tile(const std::vector<Image>& tiles, int cols, int gap = 2);
/// Mean squared difference over all bytes scaled to [0, 1]; sizes must match.
double meanSquaredError(const Image& a, const Image& b);
/// True if `a` and `b` have one size and their mean absolute difference is below one grey level
/// (the camera did not see anything change: a robot that did not move).
bool sameImage(const Image& a, const Image& b);

}  // namespace drs::core

namespace drs::core {

/// Draws a line of `width` pixels from (x0, y0) to (x1, y1) (pixel coordinates) in colour rgb.
void drawLine(Image& img, double x0, double y0, double x1, double y1, const std::uint8_t rgb[3], int width = 1);
/// Fills a disc of radius r pixels at (x, y).
void drawDisc(Image& img, double x, double y, double r, const std::uint8_t rgb[3]);

}  // namespace drs::core
