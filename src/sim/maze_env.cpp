#include <cmath>
#include <iostream>

#include "dr_strategy/core/error.hpp"
#include "dr_strategy/sim/envs.hpp"
#include "dr_strategy/sim/renderer.hpp"
#include "physics.hpp"

namespace drs::sim {

MazeEnv::MazeEnv(WorldSpec spec, int image_size) : WorldEnv(std::move(spec), image_size) {
  if (spec_.type != WorldType::Maze) throw core::InvalidInput(spec_.file + ": not a maze world");
  renderer_ = std::make_unique<Renderer>(image_size, image_size, sceneBoxes(spec_), spec_.maze.sky,
                                         FloorStyle{}, spec_.supersample);
  walls_ = std::make_unique<OdeWalls>(wallBoxes(spec_), spec_.maze.ball_radius);
  ball_ = std::make_unique<OdeBall>(*walls_, spec_.maze.ball_radius);
  placeAtStart();
}

MazeEnv::~MazeEnv() = default;

void MazeEnv::placeAt(const core::Pose2& pose) {
  state_ = core::WorldState{};
  state_.pose = pose;
  ball_->place(pose.x, pose.y);
}

void MazeEnv::advance(const std::vector<float>& a) {
  const MazeSpec& m = spec_.maze;
  const core::Pose2 before = state_.pose;
  const double dt = 1.0 / (m.control_hz * m.substeps);
  double yaw = state_.pose.yaw;
  for (int i = 0; i < m.substeps; ++i) {
    yaw = core::wrapAngle(yaw + a[1] * m.max_turn_deg * M_PI / 180.0 * dt);
    const double v = a[0] * m.max_speed;
    ball_->step(v * std::cos(yaw), v * std::sin(yaw), dt);
  }
  double x, y;
  ball_->position(x, y);
  // A ball that left the free space (or went non-finite) is reported and put back.
  const int col = static_cast<int>(std::floor(x / m.cell));
  const int row = m.rows() - 1 - static_cast<int>(std::floor(y / m.cell));
  if (!std::isfinite(x) || !std::isfinite(y) || m.isWall(row, col)) {
    ++physics_resets_;
    std::cerr << "[MazeEnv] physics left the free space at (" << x << ", " << y
              << "); restoring the previous pose (reset #" << physics_resets_ << ")\n";
    ball_->place(before.x, before.y);
    state_.pose = before;
    return;
  }
  state_.pose = core::Pose2{x, y, yaw};
}

core::Image MazeEnv::renderState(const core::WorldState& s) {
  return renderer_->firstPerson(s.pose.x, s.pose.y, spec_.maze.camera_height, s.pose.yaw,
                                spec_.maze.fov_deg);
}

}  // namespace drs::sim
