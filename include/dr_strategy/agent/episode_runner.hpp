#pragma once
// The episode runner: one goal trial of an Agent over any Env (an in-process world, the ROS
// simulator, a test's fake), with one stop rule, a per-step observer and a returned trace. The
// dr_strategy node's service and action, drs eval (and through the node eval_goals) and
// bench_reach run their goals here; none has a loop of its own.
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "dr_strategy/agent/agent.hpp"
#include "dr_strategy/core/env.hpp"
#include "dr_strategy/core/eval_report.hpp"

namespace drs::agent {

/// What a trial is to reach.
struct GoalTarget {
  core::Image image;                ///< the goal image shown to the agent (beginGoal)
  std::optional<core::Goal> truth;  ///< ground truth: when set, the world's rule (Env::success) ends the trial
};

/// The trial's limits (the stop rule's thresholds).
struct GoalLimits {
  int max_steps = 0;           ///< env steps at most (<= 0: the env's goalStepLimit())
  double reach_distance = -1;  ///< > 0: stop once the agent's predicted distance falls below it
  bool sample = false;         ///< sample the policies' actions (false: their means, as evaluation)
  bool achiever_only = false;  ///< the achiever from the first step, no highway (near-start evaluation)
};

/// How a trial ended.
enum class GoalEnd {
  Success,    ///< the world's rule held (GoalTarget::truth)
  Reached,    ///< the agent's predicted distance fell below GoalLimits::reach_distance
  StepLimit,  ///< max_steps steps were taken
  Stopped,    ///< the observer asked to stop (a cancel, a newer goal, shutdown)
};

/// A trial's trace. TrialRecord's ground truth (start first), plus what the agent did: the
/// highway's part (landmark, arrival, hand-over step) is separate from the achiever's (the states
/// from states[switch_step] on), so either can be judged on its own.
struct GoalTrace : core::TrialRecord {
  /// The agent's predicted distance to the goal at each act, in order (one per step taken, plus
  /// one when the trial ended by Reached).
  std::vector<double> distances;
  std::vector<double> act_seconds;   ///< wall time of each act (as distances)
  std::vector<double> step_seconds;  ///< wall time of each env step
  GoalEnd end = GoalEnd::StepLimit;
  int landmark = -1;      ///< the goal's landmark the highway headed for (-1: achiever only)
  double distance = 0.0;  ///< the last predicted distance (0 if the agent never acted)
  std::string message;    ///< one line on how the trial ended, for people
};

/// What the observer sees: the start (step 0, before any act) and the observation after each step.
struct GoalStep {
  int step;                ///< steps taken so far
  const core::Observation& obs;  ///< the current observation (the start at step 0)
  const ActInfo& info;     ///< the agent's strategy state after its last act
};

/// Called at the start and after every step; returning false stops the trial (GoalEnd::Stopped)
/// before the agent acts again.
using GoalObserver = std::function<bool(const GoalStep&)>;

/// Runs one goal trial from `start` (an observation of `env`'s current state: after reset(seed),
/// after placing the agent anywhere the env allows, or wherever the last trial left it).
///
/// The stop rule, checked in this order before every act: the observer said stop; the world's
/// rule holds for the current state (if `goal.truth`); `max_steps` steps are taken. After every
/// act: the predicted distance is below `reach_distance` (if > 0). The agent acts on exactly the
/// observations it steps from (plus the last one when Reached), so a trial consumes the agent's
/// random numbers the same way whoever calls it.
GoalTrace reachGoal(core::Env& env, Agent& agent, const GoalTarget& goal, const core::Observation& start,
                    const GoalLimits& limits, const GoalObserver& observer = {});

/// Counts the highway's arrivals at the hand-overs of a stream of acts (training's explore phases):
/// a pick is a highway phase that ended; it arrived if it ended by reaching its landmark.
struct HighwayArrivals {
  std::uint64_t picks = 0, arrivals = 0;
  /// Feeds the strategy state after an act.
  void observe(const ActInfo& info);
  /// arrivals / picks, or -1 before the first pick.
  double rate() const { return picks ? static_cast<double>(arrivals) / picks : -1; }

 private:
  core::Phase prev_ = core::Phase::Explorer;
};

}  // namespace drs::agent
