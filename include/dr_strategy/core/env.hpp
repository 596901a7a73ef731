#pragma once
// The environment interface the agent, the tools and the simulator node use.
#include <cstdint>
#include <string>
#include <vector>

#include "dr_strategy/core/types.hpp"

namespace drs::core {

/// A non-episodic world seen through a camera.
///
/// Contract:
/// - reset(seed) puts the agent at the world's start; the same seed and the same actions give
///   the same observations, bit for bit.
/// - step(a) takes an action of length actionDim() with every value finite and in [-1, 1];
///   anything else throws InvalidInput and leaves the state unchanged.
/// - After episodeLength() steps an observation has is_last = true, and the next one
///   is_first = true. Rooms and mazes are non-episodic: the agent continues from where it is.
///   The kitchen is episodic (as LEXA's): the step after is_last returns its start state.
/// - renderState() does not change the world's state.
class Env {
 public:
  virtual ~Env() = default;

  /// Name of the world, e.g. "four_rooms".
  virtual std::string name() const = 0;
  /// Number of action dimensions; each in [-1, 1].
  virtual int actionDim() const = 0;
  /// Width and height of observations in pixels.
  virtual int imageSize() const = 0;
  /// Steps per episode (the episode boundary is recorded, the world is not reset).
  virtual int episodeLength() const = 0;
  /// Seconds of simulated time per step.
  virtual double stepSeconds() const = 0;

  /// Puts the agent at the start; returns the first observation.
  virtual Observation reset(std::uint64_t seed) = 0;
  /// Near-start evaluation: puts the agent `radius` units (Euclidean) from `goal`'s position, at
  /// a free place whose straight line to the goal touches no wall, heading uniform; returns the
  /// first observation. The same goal, radius and seed give the same place. Throws InvalidInput
  /// if the world has no such place, and by default (a world without poses, e.g. the kitchen).
  virtual Observation resetNear(const Goal& goal, double radius, std::uint64_t seed);
  /// Applies one action; throws InvalidInput on a bad action.
  virtual Observation step(const std::vector<float>& action) = 0;
  /// The current ground-truth state.
  virtual WorldState state() const = 0;

  /// Renders the view the agent would have in `state`, without moving the agent.
  virtual Image renderState(const WorldState& state) = 0;
  /// The evaluation goals of this world.
  virtual const std::vector<Goal>& goals() const = 0;
  /// True if `state` satisfies the success rule for `goal`.
  virtual bool success(const Goal& goal, const WorldState& state) const = 0;
  /// Steps allowed to reach an evaluation goal.
  virtual int goalStepLimit() const = 0;
  /// Trials per goal in the evaluation.
  virtual int goalTrials() const = 0;
};

}  // namespace drs::core

namespace drs::core {

/// Throws InvalidInput unless `action` has `dim` finite values in [-1, 1]; names the bad entry.
void checkAction(const std::vector<float>& action, int dim);

/// Wraps an angle to (-pi, pi].
double wrapAngle(double a);

/// The worlds' pose rule (rooms, mazes; WorldEnv::success and the ROS simulator's): |dx| + |dy| <
/// position_l1 and, if heading_deg > 0, the heading error below heading_deg.
bool poseSuccess(const Pose2& goal, const Pose2& pose, double position_l1, double heading_deg);

}  // namespace drs::core
