#pragma once
// A full top-down map of a world, for people to look at (drs render, evaluation plots).
#include "dr_strategy/core/types.hpp"
#include "dr_strategy/sim/world_spec.hpp"

namespace drs::sim {

/// A rendered map and the transform from world coordinates to its pixels.
struct WorldMap {
  core::Image image;
  double x0 = 0, y0 = 0;  ///< world coordinates of the map's bottom-left corner
  double scale = 1;       ///< pixels per world unit
  /// Pixel column of world x.
  double px(double x) const { return (x - x0) * scale; }
  /// Pixel row of world y (row 0 at the top).
  double py(double y) const { return image.height - (y - y0) * scale; }
};

/// Renders the whole world top-down, `long_side` pixels on its longer side, with the start
/// (green) and the goals (red) marked if `markers`.
WorldMap renderMap(const WorldSpec& spec, int long_side, bool markers = true);

}  // namespace drs::sim
