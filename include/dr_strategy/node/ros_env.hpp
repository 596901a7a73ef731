#pragma once
// RosEnv: the drs::Env interface over a running simulator node's services, so the agent's own
// loops (training, goal reaching) drive the ROS simulator exactly as they drive an in-process world.
#include <memory>
#include <string>
#include <vector>

#include <ros/ros.h>

#include "dr_strategy/core/env.hpp"

namespace drs::node {

/// Where the simulator is and how to talk to it.
struct RosEnvParams {
  std::string simulator = "simulator";  ///< namespace of the simulator's private services/params
  int image_size = 0;                   ///< resize observations to this (0: keep the simulator's)
  double wait_s = 30.0;                 ///< how long the constructor waits for the simulator
};

/// Env over ~step, ~reset, ~observe, ~render_goal and ~eval_goals (persistent service clients,
/// reconnected once if a call fails). Contract of Env, plus:
/// - a refused action (the simulator answers success=false) throws InvalidInput with its reason;
///   a failed call (simulator gone) throws DataError naming the service;
/// - success() applies the simulator's pose rule (position_l1, heading_deg); joint-based rules
///   (the kitchen) are not available through ROS and return false.
/// Not thread-safe: one caller at a time.
class RosEnv : public core::Env {
 public:
  /// Waits for the simulator's services and params; throws DataError if they do not come.
  RosEnv(ros::NodeHandle nh, const RosEnvParams& params);
  ~RosEnv() override;

  std::string name() const override { return name_; }
  int actionDim() const override { return action_dim_; }
  int imageSize() const override { return image_size_; }
  int episodeLength() const override { return episode_length_; }
  double stepSeconds() const override { return step_seconds_; }
  core::Observation reset(std::uint64_t seed) override;
  /// ~reset with near_radius and the goal's index (by name) in the simulator's goal set.
  core::Observation resetNear(const core::Goal& goal, double radius, std::uint64_t seed) override;
  core::Observation step(const std::vector<float>& action) override;
  core::WorldState state() const override { return state_; }
  core::Image renderState(const core::WorldState& state) override;
  const std::vector<core::Goal>& goals() const override { return goals_; }
  bool success(const core::Goal& goal, const core::WorldState& state) const override;
  int goalStepLimit() const override { return step_limit_; }
  int goalTrials() const override { return trials_; }

  /// The simulator's current observation, without stepping (~observe).
  core::Observation observe();
  /// Goal images as the simulator serves them (same order as goals()).
  const std::vector<core::Image>& goalImages() const { return goal_images_; }

 private:
  // ~reset with the request's fields; a refusal throws InvalidInput with the simulator's reason.
  core::Observation callReset(std::uint64_t seed, double near_radius, int near_goal);

  struct Clients;
  RosEnvParams params_;
  std::unique_ptr<Clients> clients_;
  std::string name_;
  int action_dim_ = 0, image_size_ = 0, episode_length_ = 0, step_limit_ = 0, trials_ = 0;
  double step_seconds_ = 0.0, position_l1_ = 0.0, heading_deg_ = -1.0;
  std::vector<core::Goal> goals_;
  std::vector<core::Image> goal_images_;
  core::WorldState state_;
};

}  // namespace drs::node
