#include <cmath>
#include <string>

#include "dr_strategy/core/error.hpp"
#include "dr_strategy/sim/envs.hpp"
#include "dr_strategy/sim/renderer.hpp"
#include "physics.hpp"

namespace drs::sim {

RoomsEnv::RoomsEnv(WorldSpec spec, int image_size) : WorldEnv(std::move(spec), image_size) {
  if (spec_.type != WorldType::Rooms) throw core::InvalidInput(spec_.file + ": not a rooms world");
  FloorStyle floor{spec_.rooms.floor_tile, spec_.rooms.floor_contrast};
  renderer_ = std::make_unique<Renderer>(image_size, image_size, sceneBoxes(spec_), Color{0, 0, 0}, floor,
                                         spec_.supersample);
  walls_ = std::make_unique<OdeWalls>(wallBoxes(spec_), spec_.rooms.agent_radius);
  placeAtStart();
}

RoomsEnv::~RoomsEnv() = default;

void RoomsEnv::placeAt(const core::Pose2& pose) {
  state_ = core::WorldState{};
  state_.pose = pose;
}

void RoomsEnv::advance(const std::vector<float>& a) {
  const RoomsSpec& r = spec_.rooms;
  core::Pose2& p = state_.pose;
  const double yaw = core::wrapAngle(p.yaw + a[1] * r.turn_deg * M_PI / 180.0);
  const double d = a[0] * r.move;
  const double nx = p.x + d * std::cos(yaw), ny = p.y + d * std::sin(yaw);
  // Probe the end point and the midpoint at wall mid-height. On any contact the whole action is
  // rejected, the turn too, as the official turn_and_move_agent does.
  const double z = 0.5;
  if (walls_->overlaps(nx, ny, z) || walls_->overlaps((p.x + nx) / 2, (p.y + ny) / 2, z)) return;
  p = core::Pose2{nx, ny, yaw};
}

core::Image RoomsEnv::renderState(const core::WorldState& s) {
  const double h = spec_.rooms.view_size / 2;
  const std::optional<double> up = spec_.rooms.view_turns ? std::optional<double>(s.pose.yaw) : std::nullopt;
  if (spec_.rooms.agent_marker <= 0) return renderer_->topDown(s.pose.x, s.pose.y, h, h, nullptr, up);
  Marker m;
  m.x = s.pose.x;
  m.y = s.pose.y;
  m.yaw = s.pose.yaw;
  m.length = spec_.rooms.agent_marker;
  return renderer_->topDown(s.pose.x, s.pose.y, h, h, &m, up);
}

}  // namespace drs::sim
