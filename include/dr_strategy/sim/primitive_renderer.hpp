#pragma once
// Renders rigid parts made of primitives (boxes, cylinders, spheres) at per-frame poses, offscreen,
// with a perspective camera and one directional light. Each part is compiled once into a display
// list; a frame only loads poses. Used by the kitchen, whose arm and objects move.
#include <memory>
#include <vector>

#include <Eigen/Geometry>

#include "dr_strategy/core/types.hpp"
#include "dr_strategy/sim/kitchen_model.hpp"

namespace drs::sim {

class GlContext;

/// Offscreen renderer of posed parts. Not copyable; renders on the calling thread.
class PrimitiveRenderer {
 public:
  /// A width x height colour buffer cleared to `clear` before every frame.
  PrimitiveRenderer(int width, int height, Color clear);
  ~PrimitiveRenderer();
  PrimitiveRenderer(const PrimitiveRenderer&) = delete;
  PrimitiveRenderer& operator=(const PrimitiveRenderer&) = delete;

  /// Compiles `shapes` (poses in the part frame, own colours) into a part; returns its id.
  int addPart(const std::vector<Shape>& shapes);
  /// As addPart, with every shape drawn in `color` instead of its own.
  int addPart(const std::vector<Shape>& shapes, Color color);
  /// Perspective camera at `eye` looking at `target`, `up` roughly up, vertical fov in degrees.
  void setCamera(const Eigen::Vector3d& eye, const Eigen::Vector3d& target, const Eigen::Vector3d& up,
                 double fov_deg);

  /// A part at a pose (part frame in the world).
  struct Item {
    int part = 0;
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  };
  /// Draws the items and returns the image (rgb8, top row first).
  core::Image render(const std::vector<Item>& items);
  int width() const;
  int height() const;

 private:
  std::unique_ptr<GlContext> ctx_;
  std::vector<unsigned> lists_;
  Color clear_;
  double view_[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
  double fov_deg_ = 45.0;
};

}  // namespace drs::sim
