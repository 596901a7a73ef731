#pragma once
// The strategy: which policy drives at every act (Dr. Strategy's state machine). Exploring:
// every curious_every steps a landmark is picked by curiosity and the highway drives to it until
// it arrives (latent MSE below arrive_mse) or highway_steps_train steps pass, then the explorer
// drives (LEXA-Explore: the achiever to a replay goal instead of the highway). Reaching a goal:
// the highway to the goal's landmark until arrival or highway_steps_eval steps, then the
// achiever (or the achiever from the start without strategic achievement).
#include <cstdint>
#include <functional>
#include <random>
#include <vector>

#include "dr_strategy/agent/agent.hpp"

namespace drs::agent {

/// What the strategy asks of the agent when it needs it (called only then).
struct StrategyInputs {
  /// MSE of the current latent deter to landmark `l`'s deter (the highway's arrival test).
  std::function<double(int l)> landmark_mse;
  /// Every landmark's curiosity (sums to 1), for a curious pick.
  std::function<std::vector<double>()> curiosity;
  /// LEXA-Explore: replay goals available to draw from (0: none yet).
  std::function<std::int64_t()> lexa_goals;
  /// Over a route graph (agent.route): true once the latent is in the node of landmark `l`'s
  /// target (in goal mode the goal's node), which replaces the landmark test as the highway's
  /// arrival. Unset: the landmark test.
  std::function<bool(int l)> arrived;
};

/// The state machine and its ActInfo. Draws its picks from the agent's RNG.
class Strategy {
 public:
  /// Strategy of `cfg` (strategy section and kind).
  explicit Strategy(const AgentConfig& cfg);
  /// Exploration mode, picking a landmark at the next act.
  void beginExplore();
  /// Goal mode towards the goal's landmark `goal_landmark` (the achiever from the start if
  /// `achiever_only` or the config has no strategic achievement).
  void beginGoal(int goal_landmark, bool achiever_only = false);
  /// Before an act: advances the state machine and returns the phase that acts now. A LEXA-Explore
  /// goal drawn at this step is returned in `lexa_goal` (-1: none).
  core::Phase next(const StrategyInputs& in, std::mt19937_64& rng, std::int64_t& lexa_goal);
  /// After the act (counts the phase's steps).
  void acted() { ++info_.phase_steps; }
  /// True in goal mode.
  bool goalMode() const { return goal_mode_; }
  /// The state after the last act (goal_distance and landmark_mse are filled in by the agent too).
  ActInfo& info() { return info_; }
  /// The state after the last act.
  const ActInfo& info() const { return info_; }
  /// Curiosity of every landmark at the last pick (empty before).
  const std::vector<double>& curiosity() const { return curiosity_; }
  /// Forgets the pick schedule (after a checkpoint load).
  void resetSchedule() { steps_since_pick_ = -1; }

 private:
  void setPhase(core::Phase p);
  // The highway runs until the latent is within arrive_mse of its landmark or for `limit` steps;
  // true on the step it hands over.
  bool highwayDone(const StrategyInputs& in, int limit);

  StrategyConfig cfg_;
  bool lexa_explore_;
  bool goal_mode_ = false;
  std::int64_t steps_since_pick_ = -1;
  ActInfo info_;
  std::vector<double> curiosity_;
};

}  // namespace drs::agent
