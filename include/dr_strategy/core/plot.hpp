#pragma once
// Line charts as images, for people to look at (fidelity.png, curves.png). No torch.
#include <string>
#include <vector>

#include "dr_strategy/core/types.hpp"

namespace drs::core {

/// One line of a chart: points (x[i], y[i]); non-finite y values leave a gap.
struct PlotSeries {
  std::string label;          ///< legend text
  std::vector<double> x, y;   ///< same length
  std::uint8_t rgb[3] = {31, 119, 180};  ///< line colour
  bool dashed = false;        ///< dashed line (for baselines)
};

/// A chart: axes with ticks, a title, axis labels and a legend.
struct PlotSpec {
  std::string title, xlabel, ylabel;
  std::vector<PlotSeries> series;
  int width = 480, height = 320;  ///< pixels
  bool y_from_zero = true;        ///< the y axis starts at 0 (else at the smallest value)
};

/// Draws the chart; series without finite points are listed in the legend only.
Image linePlot(const PlotSpec& spec);
/// Puts images side by side (top-aligned) on a white background, `gap` pixels apart.
Image hconcat(const std::vector<Image>& images, int gap = 8);
/// Stacks images (left-aligned) on a white background, `gap` pixels apart.
Image vconcat(const std::vector<Image>& images, int gap = 8);
/// The k-th colour of a fixed palette of distinguishable colours.
void paletteColour(int k, std::uint8_t rgb[3]);

}  // namespace drs::core
