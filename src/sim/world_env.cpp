#include <cmath>
#include <random>
#include <string>

#include "dr_strategy/core/error.hpp"
#include "dr_strategy/sim/envs.hpp"
#include "dr_strategy/sim/renderer.hpp"  // the destructor of WorldEnv's renderer
#include "physics.hpp"

namespace drs::sim {

WorldEnv::WorldEnv(WorldSpec spec, int image_size) : spec_(std::move(spec)), image_size_(image_size) {
  if (image_size < 8 || image_size > 1024)
    throw core::InvalidInput("image size " + std::to_string(image_size) + " outside 8..1024");
}

WorldEnv::~WorldEnv() = default;

bool WorldEnv::success(const core::Goal& goal, const core::WorldState& s) const {
  return core::poseSuccess(goal.state.pose, s.pose, spec_.success.position_l1, spec_.success.heading_deg);
}

void WorldEnv::checkState(const core::WorldState& s) const {
  const core::Pose2& p = s.pose;
  if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.yaw))
    throw core::InvalidInput("pose is not finite (x=" + std::to_string(p.x) + ", y=" + std::to_string(p.y) +
                       ", yaw=" + std::to_string(p.yaw) + ")");
  const double radius = spec_.type == WorldType::Rooms ? spec_.rooms.agent_radius : spec_.maze.ball_radius;
  if (!isFree(spec_, p.x, p.y, radius))
    throw core::InvalidInput("pose inside a wall or outside the world of " + spec_.name + " (x=" + std::to_string(p.x) +
                       ", y=" + std::to_string(p.y) + ")");
}

core::Observation WorldEnv::observe(bool is_first, bool is_last) {
  core::Observation o;
  o.image = renderState(state_);
  o.state = state_;
  o.is_first = is_first;
  o.is_last = is_last;
  o.step = steps_;
  return o;
}

core::Observation WorldEnv::reset(std::uint64_t seed) {
  seed_ = seed;  // the worlds are deterministic; the seed is kept for the record
  steps_ = 0;
  next_is_first_ = false;
  placeAtStart();
  return observe(true, false);
}

void WorldEnv::placeAt(const core::Pose2&) {
  throw core::InvalidInput(spec_.name + " has no poses to place the agent at");
}

core::Observation WorldEnv::resetNear(const core::Goal& goal, double radius, std::uint64_t seed) {
  if (spec_.type == WorldType::Kitchen) return core::Env::resetNear(goal, radius, seed);
  if (!(radius > 0) || !std::isfinite(radius))
    throw core::InvalidInput("near-start radius must be a positive number, got " + std::to_string(radius));
  const double r = spec_.type == WorldType::Rooms ? spec_.rooms.agent_radius : spec_.maze.ball_radius;
  const core::Pose2& g = goal.state.pose;
  std::uint64_t h = 1469598103934665603ull;  // FNV-1a of the goal's name: each goal its own places
  for (unsigned char c : goal.name) h = (h ^ c) * 1099511628211ull;
  std::mt19937_64 rng(seed * 0x9E3779B97F4A7C15ull ^ h);
  std::uniform_real_distribution<double> angle(-M_PI, M_PI);
  const int n = std::max(1, static_cast<int>(std::ceil(radius / 0.05)));
  for (int attempt = 0; attempt < 10000; ++attempt) {
    const double a = angle(rng), yaw = angle(rng);
    const double x = g.x + radius * std::cos(a), y = g.y + radius * std::sin(a);
    bool clear = true;
    for (int i = 0; i <= n && clear; ++i) {
      const double f = static_cast<double>(i) / n;
      clear = isFree(spec_, x + f * (g.x - x), y + f * (g.y - y), r);
    }
    if (!clear) continue;
    seed_ = seed;
    steps_ = 0;
    next_is_first_ = false;
    placeAt(core::Pose2{x, y, yaw});
    return observe(true, false);
  }
  throw core::InvalidInput("no free place " + std::to_string(radius) + " units from goal " + goal.name + " of " +
                     spec_.name + " with a clear line to it");
}

core::Observation WorldEnv::step(const std::vector<float>& action) {
  core::checkAction(action, actionDim());
  advance(action);
  ++steps_;
  bool first = next_is_first_;
  bool last = steps_ % static_cast<std::uint64_t>(spec_.episode_length) == 0;
  next_is_first_ = last;
  return observe(first, last);
}

}  // namespace drs::sim
