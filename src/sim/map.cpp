#include "dr_strategy/sim/map.hpp"

#include <algorithm>
#include <cmath>

#include "dr_strategy/sim/renderer.hpp"

namespace drs::sim {

namespace {
SceneBox marker(double x, double y, double r, Color c) {
  SceneBox b;
  b.min = {x - r, y - r, 5.0};
  b.max = {x + r, y + r, 5.1};
  b.color = c;
  b.kind = BoxKind::Decoration;
  return b;
}
}  // namespace

WorldMap renderMap(const WorldSpec& spec, int long_side, bool markers) {
  auto b = worldBounds(spec);
  const double margin = 1.0;
  const double w = b[2] - b[0] + 2 * margin, h = b[3] - b[1] + 2 * margin;
  const int pw = std::max(8, static_cast<int>(std::round(long_side * std::min(1.0, w / h))));
  const int ph = std::max(8, static_cast<int>(std::round(long_side * std::min(1.0, h / w))));
  std::vector<SceneBox> boxes = sceneBoxes(spec);
  if (markers) {
    const double r = 0.012 * std::max(w, h);
    boxes.push_back(marker(spec.start.x, spec.start.y, r, Color{0.1f, 0.9f, 0.1f}));
    for (const core::Goal& g : spec.goals)
      boxes.push_back(marker(g.state.pose.x, g.state.pose.y, r, Color{0.95f, 0.05f, 0.05f}));
  }
  FloorStyle floor;
  if (spec.type == WorldType::Rooms) floor = FloorStyle{spec.rooms.floor_tile, spec.rooms.floor_contrast};
  Renderer r(pw, ph, boxes, Color{0, 0, 0}, floor);
  WorldMap m;
  m.image = r.topDown((b[0] + b[2]) / 2, (b[1] + b[3]) / 2, w / 2, h / 2);
  m.x0 = b[0] - margin;
  m.y0 = b[1] - margin;
  m.scale = pw / w;
  return m;
}

}  // namespace drs::sim
