#include "dr_strategy/agent/strategy.hpp"

namespace drs::agent {

Strategy::Strategy(const AgentConfig& cfg) : cfg_(cfg.strategy), lexa_explore_(cfg.kind == "lexa_explore") {}

void Strategy::beginExplore() {
  goal_mode_ = false;
  info_ = ActInfo{};
  steps_since_pick_ = -1;
  info_.phase = core::Phase::Explorer;
}

void Strategy::beginGoal(int goal_landmark, bool achiever_only) {
  info_ = ActInfo{};
  info_.landmark = goal_landmark;
  goal_mode_ = true;
  const bool highway = cfg_.strategic_achieve && !achiever_only;
  setPhase(highway ? core::Phase::Highway : core::Phase::Achiever);
  if (!highway) info_.switch_step = 0;
}

void Strategy::setPhase(core::Phase p) {
  info_.phase = p;
  info_.phase_steps = 0;
}

bool Strategy::highwayDone(const StrategyInputs& in, int limit) {
  info_.landmark_mse = in.landmark_mse(info_.landmark);
  const bool at = in.arrived ? in.arrived(info_.landmark) : info_.landmark_mse < cfg_.arrive_mse;
  if (!at && info_.phase_steps < limit) return false;
  info_.highway_arrived = at;
  return true;
}

core::Phase Strategy::next(const StrategyInputs& in, std::mt19937_64& rng, std::int64_t& lexa_goal) {
  lexa_goal = -1;
  if (goal_mode_) {
    if (info_.phase == core::Phase::Highway && highwayDone(in, cfg_.highway_steps_eval)) {
      info_.switch_step = info_.phase_steps;
      setPhase(core::Phase::Achiever);
    }
    return info_.phase;
  }
  const std::int64_t goals = lexa_explore_ ? in.lexa_goals() : 0;
  if ((cfg_.strategic_explore || goals > 0) && (steps_since_pick_ < 0 || steps_since_pick_ >= cfg_.curious_every)) {
    steps_since_pick_ = 0;
    if (cfg_.strategic_explore) {
      curiosity_ = in.curiosity();
      std::discrete_distribution<int> d(curiosity_.begin(), curiosity_.end());
      info_.landmark = d(rng);
      setPhase(core::Phase::Highway);
    } else {
      std::uniform_int_distribution<std::int64_t> u(0, goals - 1);
      lexa_goal = u(rng);
      setPhase(core::Phase::Achiever);
    }
  }
  if (steps_since_pick_ >= 0) ++steps_since_pick_;
  if (info_.phase == core::Phase::Highway && highwayDone(in, cfg_.highway_steps_train)) setPhase(core::Phase::Explorer);
  if (info_.phase == core::Phase::Achiever && info_.phase_steps >= cfg_.highway_steps_train) setPhase(core::Phase::Explorer);
  return info_.phase;
}

}  // namespace drs::agent
