#include "dr_strategy/core/image.hpp"

#include <algorithm>
#include <cmath>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "dr_strategy/core/error.hpp"

namespace drs::core {

namespace {
cv::Mat wrap(const Image& img) {
  return cv::Mat(img.height, img.width, CV_8UC3, const_cast<std::uint8_t*>(img.data.data()));
}
Image fromMat(const cv::Mat& m) {
  Image out(m.cols, m.rows);
  cv::Mat dst(m.rows, m.cols, CV_8UC3, out.data.data());
  m.copyTo(dst);
  return out;
}
}  // namespace

void savePng(const Image& img, const std::string& path) {
  if (img.empty()) throw DataError(path + ": refusing to write an empty image");
  cv::Mat bgr;
  cv::cvtColor(wrap(img), bgr, cv::COLOR_RGB2BGR);
  bool ok = false;
  try {
    ok = cv::imwrite(path, bgr);
  } catch (const cv::Exception& e) {
    throw DataError(path + ": cannot write image: " + e.what());
  }
  if (!ok) throw DataError(path + ": cannot write image");
}

Image loadImage(const std::string& path) {
  cv::Mat bgr = cv::imread(path, cv::IMREAD_COLOR);
  if (bgr.empty()) throw DataError(path + ": cannot read image (missing or not an image)");
  cv::Mat rgb;
  cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
  return fromMat(rgb);
}

Image resize(const Image& img, int width, int height) {
  if (img.width == width && img.height == height) return img;
  if (img.empty() || width <= 0 || height <= 0) throw InvalidInput("resize: empty image or size");
  cv::Mat out;
  int interp = (width < img.width || height < img.height) ? cv::INTER_AREA : cv::INTER_LINEAR;
  cv::resize(wrap(img), out, cv::Size(width, height), 0, 0, interp);
  return fromMat(out);
}

Image upscaleNearest(const Image& img, int factor) {
  Image out(img.width * factor, img.height * factor);
  for (int y = 0; y < out.height; ++y)
    for (int x = 0; x < out.width; ++x) {
      const std::uint8_t* s = img.at(x / factor, y / factor);
      std::uint8_t* d = out.at(x, y);
      d[0] = s[0];
      d[1] = s[1];
      d[2] = s[2];
    }
  return out;
}

Image tile(const std::vector<Image>& tiles, int cols, int gap) {
  if (tiles.empty()) return Image();
  int w = tiles[0].width, h = tiles[0].height;
  int n = static_cast<int>(tiles.size());
  cols = std::max(1, std::min(cols, n));
  int rows = (n + cols - 1) / cols;
  Image out(cols * w + (cols + 1) * gap, rows * h + (rows + 1) * gap);
  std::fill(out.data.begin(), out.data.end(), 128);
  for (int i = 0; i < n; ++i) {
    if (tiles[i].width != w || tiles[i].height != h) throw InvalidInput("tile: images differ in size");
    int ox = gap + (i % cols) * (w + gap), oy = gap + (i / cols) * (h + gap);
    for (int y = 0; y < h; ++y)
      std::copy(tiles[i].at(0, y), tiles[i].at(0, y) + 3 * w, out.at(ox, oy + y));
  }
  return out;
}

double meanSquaredError(const Image& a, const Image& b) {
  if (a.width != b.width || a.height != b.height) throw InvalidInput("meanSquaredError: size mismatch");
  double s = 0.0;
  for (size_t i = 0; i < a.data.size(); ++i) {
    double d = (a.data[i] - b.data[i]) / 255.0;
    s += d * d;
  }
  return a.data.empty() ? 0.0 : s / a.data.size();
}

bool sameImage(const Image& a, const Image& b) {
  if (a.width != b.width || a.height != b.height || a.data.size() != b.data.size()) return false;
  std::uint64_t diff = 0;
  for (std::size_t i = 0; i < a.data.size(); ++i) diff += a.data[i] > b.data[i] ? a.data[i] - b.data[i] : b.data[i] - a.data[i];
  return diff < a.data.size();
}

}  // namespace drs::core

namespace drs::core {

void drawDisc(Image& img, double cx, double cy, double r, const std::uint8_t rgb[3]) {
  const int x0 = std::max(0, static_cast<int>(std::floor(cx - r))), x1 = std::min(img.width - 1, static_cast<int>(std::ceil(cx + r)));
  const int y0 = std::max(0, static_cast<int>(std::floor(cy - r))), y1 = std::min(img.height - 1, static_cast<int>(std::ceil(cy + r)));
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x)
      if ((x - cx) * (x - cx) + (y - cy) * (y - cy) <= r * r) {
        std::uint8_t* p = img.at(x, y);
        p[0] = rgb[0];
        p[1] = rgb[1];
        p[2] = rgb[2];
      }
}

void drawLine(Image& img, double x0, double y0, double x1, double y1, const std::uint8_t rgb[3], int width) {
  const double len = std::hypot(x1 - x0, y1 - y0);
  const int n = std::max(1, static_cast<int>(std::ceil(len * 2)));
  for (int i = 0; i <= n; ++i) {
    const double t = static_cast<double>(i) / n;
    drawDisc(img, x0 + t * (x1 - x0), y0 + t * (y1 - y0), std::max(0.5, width / 2.0), rgb);
  }
}

}  // namespace drs::core
