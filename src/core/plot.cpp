#include "dr_strategy/core/plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>

#include <opencv2/imgproc.hpp>

namespace drs::core {

namespace {

cv::Scalar colour(const std::uint8_t rgb[3]) { return cv::Scalar(rgb[0], rgb[1], rgb[2]); }

std::string tickText(double v) {
  char buf[32];
  const double a = std::fabs(v);
  if (a != 0 && (a >= 1e5 || a < 1e-2))
    std::snprintf(buf, sizeof buf, "%.0e", v);
  else if (a >= 100 || v == std::floor(v))
    std::snprintf(buf, sizeof buf, "%.0f", v);
  else
    std::snprintf(buf, sizeof buf, "%.2g", v);
  return buf;
}

// About `n` round tick values covering [lo, hi].
std::vector<double> ticks(double lo, double hi, int n) {
  const double span = hi - lo;
  if (!(span > 0)) return {lo};
  const double raw = span / n, mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = mag;
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (m * mag >= raw) {
      step = m * mag;
      break;
    }
  std::vector<double> out;
  for (double v = std::ceil(lo / step) * step; v <= hi + 1e-9 * span; v += step) out.push_back(v);
  return out;
}

Image fromMat(const cv::Mat& m) {
  Image im(m.cols, m.rows);
  for (int y = 0; y < m.rows; ++y) std::memcpy(im.at(0, y), m.ptr(y), static_cast<std::size_t>(m.cols) * 3);
  return im;
}

}  // namespace

void paletteColour(int k, std::uint8_t rgb[3]) {
  static const std::uint8_t p[8][3] = {{31, 119, 180}, {255, 127, 14}, {44, 160, 44},  {214, 39, 40},
                                       {148, 103, 189}, {140, 86, 75}, {227, 119, 194}, {127, 127, 127}};
  const auto* c = p[((k % 8) + 8) % 8];
  std::copy(c, c + 3, rgb);
}

Image linePlot(const PlotSpec& s) {
  cv::Mat m(s.height, s.width, CV_8UC3, cv::Scalar(255, 255, 255));
  const int font = cv::FONT_HERSHEY_SIMPLEX;
  const double fs = 0.38;
  double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, y0 = x0, y1 = -x0;
  for (const auto& se : s.series)
    for (std::size_t i = 0; i < se.x.size() && i < se.y.size(); ++i)
      if (std::isfinite(se.x[i]) && std::isfinite(se.y[i])) {
        x0 = std::min(x0, se.x[i]);
        x1 = std::max(x1, se.x[i]);
        y0 = std::min(y0, se.y[i]);
        y1 = std::max(y1, se.y[i]);
      }
  if (!std::isfinite(x0)) x0 = 0, x1 = 1, y0 = 0, y1 = 1;
  if (s.y_from_zero) y0 = std::min(0.0, y0);
  if (x1 <= x0) x1 = x0 + 1;
  if (y1 <= y0) y1 = y0 + 1;
  y1 += 0.05 * (y1 - y0);
  const int L = 52, R = 12, T = 24, B = 40;  // margins
  const int pw = s.width - L - R, ph = s.height - T - B;
  auto X = [&](double v) { return L + (v - x0) / (x1 - x0) * pw; };
  auto Y = [&](double v) { return T + ph - (v - y0) / (y1 - y0) * ph; };
  const cv::Scalar grid(225, 225, 225), ink(40, 40, 40);
  for (double v : ticks(y0, y1, 5)) {
    const int y = static_cast<int>(std::lround(Y(v)));
    cv::line(m, {L, y}, {L + pw, y}, grid, 1);
    cv::putText(m, tickText(v), {4, y + 4}, font, fs, ink, 1, cv::LINE_AA);
  }
  for (double v : ticks(x0, x1, 6)) {
    const int x = static_cast<int>(std::lround(X(v)));
    cv::line(m, {x, T}, {x, T + ph}, grid, 1);
    cv::putText(m, tickText(v), {x - 8, T + ph + 14}, font, fs, ink, 1, cv::LINE_AA);
  }
  cv::rectangle(m, {L, T}, {L + pw, T + ph}, ink, 1);
  cv::putText(m, s.title, {L, 16}, font, 0.45, ink, 1, cv::LINE_AA);
  cv::putText(m, s.xlabel, {L + pw / 2 - 4 * static_cast<int>(s.xlabel.size()) / 2, s.height - 8}, font, fs, ink, 1,
              cv::LINE_AA);
  cv::putText(m, s.ylabel, {L + 4, T + 12}, font, fs, cv::Scalar(110, 110, 110), 1, cv::LINE_AA);
  int ly = T + 14;
  for (const auto& se : s.series) {
    std::vector<cv::Point> run;
    auto flush = [&] {
      if (run.size() == 1) cv::circle(m, run[0], 2, colour(se.rgb), cv::FILLED, cv::LINE_AA);
      for (std::size_t i = 1; i < run.size(); ++i) {
        if (!se.dashed) {
          cv::line(m, run[i - 1], run[i], colour(se.rgb), 2, cv::LINE_AA);
          continue;
        }
        // Dashes of 6 pixels, gaps of 4, along the segment (every segment stays visible).
        const cv::Point2d a = run[i - 1], d = cv::Point2d(run[i]) - a;
        const double len = std::hypot(d.x, d.y);
        for (double t = 0; t < len; t += 10) {
          const double e = std::min(len, t + 6);
          cv::line(m, a + d * (t / len), a + d * (e / len), colour(se.rgb), 2, cv::LINE_AA);
        }
      }
      for (const auto& p : run) cv::circle(m, p, 2, colour(se.rgb), cv::FILLED, cv::LINE_AA);
      run.clear();
    };
    for (std::size_t i = 0; i < se.x.size() && i < se.y.size(); ++i) {
      if (!std::isfinite(se.x[i]) || !std::isfinite(se.y[i])) {
        flush();
        continue;
      }
      run.emplace_back(static_cast<int>(std::lround(X(se.x[i]))), static_cast<int>(std::lround(Y(se.y[i]))));
    }
    flush();
    if (se.label.empty()) continue;
    const int lx = L + pw - 150;
    cv::line(m, {lx, ly - 4}, {lx + 18, ly - 4}, colour(se.rgb), 2, cv::LINE_AA);
    cv::putText(m, se.label, {lx + 22, ly}, font, fs, ink, 1, cv::LINE_AA);
    ly += 14;
  }
  return fromMat(m);
}

namespace {

Image concat(const std::vector<Image>& images, int gap, bool horizontal) {
  int w = 0, h = 0;
  for (const auto& im : images) {
    if (horizontal) {
      w += im.width + (w ? gap : 0);
      h = std::max(h, im.height);
    } else {
      h += im.height + (h ? gap : 0);
      w = std::max(w, im.width);
    }
  }
  Image out(std::max(w, 1), std::max(h, 1));
  std::fill(out.data.begin(), out.data.end(), 255);
  int off = 0;
  for (const auto& im : images) {
    for (int y = 0; y < im.height; ++y)
      std::memcpy(horizontal ? out.at(off, y) : out.at(0, off + y), im.at(0, y), static_cast<std::size_t>(im.width) * 3);
    off += (horizontal ? im.width : im.height) + gap;
  }
  return out;
}

}  // namespace

Image hconcat(const std::vector<Image>& images, int gap) { return concat(images, gap, true); }
Image vconcat(const std::vector<Image>& images, int gap) { return concat(images, gap, false); }

}  // namespace drs::core
