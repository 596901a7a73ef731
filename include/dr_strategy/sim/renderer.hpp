#pragma once
// Renders a static scene of coloured boxes offscreen, top-down (orthographic) or first person.
#include <memory>
#include <optional>
#include <vector>

#include "dr_strategy/core/types.hpp"
#include "dr_strategy/sim/world_spec.hpp"

namespace drs::sim {

class GlContext;

/// How floors are textured.
struct FloorStyle {
  double tile = 0.0;      ///< checker tile side in world units; 0 = plain colour
  double contrast = 0.0;  ///< darkening of odd tiles, 0..1
};

/// An arrow drawn on top of a top-down view: tip `length` * 0.6 ahead of (x, y) along `yaw`.
struct Marker {
  double x = 0, y = 0, yaw = 0, length = 0;
  Color color{1.0f, 1.0f, 1.0f};
};

/// Owns a GL context with the scene compiled once into display lists; each render only moves
/// the camera. Faces are shaded by orientation (top 1.0, x faces 0.8, y faces 0.65) so that
/// walls and corners stay visible without lights.
class Renderer {
 public:
  /// Compiles `boxes` for images of width x height; `clear` is the background (sky) colour.
  /// With supersample k > 1 it renders k*width x k*height and averages each k x k block, so
  /// that edges land between pixels and moves smaller than a pixel still change the image.
  Renderer(int width, int height, const std::vector<SceneBox>& boxes, Color clear, FloorStyle floor,
           int supersample = 1);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  /// Orthographic view straight down, world-aligned (+x right, +y up in the image), showing
  /// [cx - half_w, cx + half_w] x [cy - half_h, cy + half_h].
  /// With `marker`, draws its arrow over the scene. With `up_yaw`, the view turns about its
  /// centre so that the world direction `up_yaw` (radians from +x) points up in the image.
  core::Image topDown(double cx, double cy, double half_w, double half_h, const Marker* marker = nullptr,
                std::optional<double> up_yaw = std::nullopt);
  /// Perspective view from (x, y, z) looking along `yaw` (horizontal), vertical fov in degrees.
  core::Image firstPerson(double x, double y, double z, double yaw, double fov_deg);
  int width() const;
  int height() const;

 private:
  core::Image readImage();
  std::unique_ptr<GlContext> ctx_;
  int width_, height_, supersample_;
  unsigned top_list_ = 0, persp_list_ = 0, texture_ = 0;
};

}  // namespace drs::sim
