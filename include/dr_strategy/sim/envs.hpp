#pragma once
// The Env implementations of the navigation worlds.
#include <cstdint>
#include <memory>
#include <vector>

#include "dr_strategy/core/env.hpp"
#include "dr_strategy/sim/world_spec.hpp"

namespace drs::sim {

class Renderer;
class OdeWalls;
class OdeBall;

/// What every world shares: spec, goals, the success rule and non-episodic episode flags.
class WorldEnv : public core::Env {
 public:
  /// Takes the (validated) spec; renders images of image_size x image_size.
  WorldEnv(WorldSpec spec, int image_size);
  ~WorldEnv() override;

  std::string name() const override { return spec_.name; }
  int imageSize() const override { return image_size_; }
  int episodeLength() const override { return spec_.episode_length; }
  const std::vector<core::Goal>& goals() const override { return spec_.goals; }
  bool success(const core::Goal& goal, const core::WorldState& state) const override;
  int goalStepLimit() const override { return spec_.goal_step_limit; }
  int goalTrials() const override { return spec_.goal_trials; }
  core::Observation reset(std::uint64_t seed) override;
  /// Rooms and mazes: up to 10,000 random directions (from `seed`) at distance `radius`; the line
  /// to the goal is checked every 0.05 units with the agent's radius.
  core::Observation resetNear(const core::Goal& goal, double radius, std::uint64_t seed) override;
  core::Observation step(const std::vector<float>& action) override;
  core::WorldState state() const override { return state_; }

  /// Throws InvalidInput naming the value if the agent cannot be in `state`: rooms and mazes
  /// refuse a pose that is not finite, inside a wall or outside the world (as world files do).
  virtual void checkState(const core::WorldState& state) const;
  /// The spec this env was made from.
  const WorldSpec& spec() const { return spec_; }
  /// Times the physics produced an invalid state that was reported and undone.
  int physicsResets() const { return physics_resets_; }

 protected:
  /// Moves the agent by one validated action (updates state_).
  virtual void advance(const std::vector<float>& action) = 0;
  /// Puts the agent at the spec's start (updates state_ and physics).
  virtual void placeAtStart() = 0;
  /// Puts the agent at a free pose (updates state_ and physics); worlds without poses throw.
  virtual void placeAt(const core::Pose2& pose);
  /// Builds the observation of the current state.
  core::Observation observe(bool is_first, bool is_last);

  WorldSpec spec_;
  int image_size_;
  core::WorldState state_;
  std::uint64_t steps_ = 0;
  std::uint64_t seed_ = 0;
  bool next_is_first_ = false;
  int physics_resets_ = 0;
  std::unique_ptr<Renderer> renderer_;
};

/// 2D rooms: turn by turn_deg * a[1], then move `move` * a[0] forward; a move that would touch a
/// wall is rejected (the turn is kept). Observation: world-aligned top-down window of
/// view_size x view_size around the agent, agent not drawn (unless rooms.agent_marker > 0).
class RoomsEnv : public WorldEnv {
 public:
  RoomsEnv(WorldSpec spec, int image_size);
  ~RoomsEnv() override;
  int actionDim() const override { return 2; }
  double stepSeconds() const override { return spec_.rooms.step_seconds; }
  core::Image renderState(const core::WorldState& state) override;

 protected:
  void advance(const std::vector<float>& action) override;
  void placeAtStart() override { placeAt(spec_.start); }
  void placeAt(const core::Pose2& pose) override;

 private:
  std::unique_ptr<OdeWalls> walls_;
};

/// 3D maze: a ball that rolls at up to max_speed * a[0] along its heading while steering at
/// max_turn_deg * a[1] per second, control at control_hz, ODE contacts with the walls.
/// Observation: first-person perspective at camera_height.
class MazeEnv : public WorldEnv {
 public:
  MazeEnv(WorldSpec spec, int image_size);
  ~MazeEnv() override;
  int actionDim() const override { return 2; }
  double stepSeconds() const override { return 1.0 / spec_.maze.control_hz; }
  core::Image renderState(const core::WorldState& state) override;

 protected:
  void advance(const std::vector<float>& action) override;
  void placeAtStart() override { placeAt(spec_.start); }
  void placeAt(const core::Pose2& pose) override;

 private:
  std::unique_ptr<OdeWalls> walls_;
  std::unique_ptr<OdeBall> ball_;
};

}  // namespace drs::sim
