#include "dr_strategy/agent/episode_runner.hpp"

#include <chrono>
#include <cstdio>

namespace drs::agent {

namespace {
using Clock = std::chrono::steady_clock;
double seconds(Clock::time_point since) { return std::chrono::duration<double>(Clock::now() - since).count(); }

std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.4g", v);
  return b;
}
}  // namespace

GoalTrace reachGoal(core::Env& env, Agent& agent, const GoalTarget& goal, const core::Observation& start,
                    const GoalLimits& limits, const GoalObserver& observer) {
  const int max_steps = limits.max_steps > 0 ? limits.max_steps : env.goalStepLimit();
  GoalTrace tr;
  agent.beginGoal(goal.image, limits.achiever_only);
  core::Observation obs = start;
  tr.states.push_back(obs.state);
  tr.phases.push_back(agent.info().phase);
  bool first = true;
  for (;;) {
    if (observer && !observer(GoalStep{tr.steps, obs, agent.info()})) {
      tr.end = GoalEnd::Stopped;
      tr.message = "preempted after " + std::to_string(tr.steps) + " steps";
      break;
    }
    if (goal.truth && env.success(*goal.truth, obs.state)) {
      tr.end = GoalEnd::Success;
      tr.success = true;
      tr.message = "reached by the world's rule after " + std::to_string(tr.steps) + " steps";
      break;
    }
    if (tr.steps >= max_steps) {
      tr.end = GoalEnd::StepLimit;
      tr.message = "step limit " + std::to_string(max_steps) + " reached; predicted distance " + num(tr.distance) +
                   (limits.reach_distance > 0 ? " >= " + num(limits.reach_distance) : "");
      break;
    }
    auto t0 = Clock::now();
    const std::vector<float> a = agent.act(obs.image, first, limits.sample, obs.state.pose.yaw);
    tr.act_seconds.push_back(seconds(t0));
    first = false;
    tr.distance = agent.info().goal_distance;
    tr.distances.push_back(tr.distance);
    if (limits.reach_distance > 0 && tr.distance < limits.reach_distance) {
      tr.end = GoalEnd::Reached;
      tr.message = "reached by the agent's estimate after " + std::to_string(tr.steps) + " steps (predicted distance " +
                   num(tr.distance) + " < " + num(limits.reach_distance) + ")";
      break;
    }
    t0 = Clock::now();
    obs = env.step(a);
    tr.step_seconds.push_back(seconds(t0));
    ++tr.steps;
    tr.states.push_back(obs.state);
    tr.phases.push_back(agent.info().phase);
  }
  const ActInfo& inf = agent.info();
  tr.landmark = agent.config().strategy.strategic_achieve && !limits.achiever_only ? inf.landmark : -1;
  tr.switch_step = inf.switch_step;
  tr.highway_arrived = inf.highway_arrived;
  tr.placed = inf.goal_place;
  return tr;
}

void HighwayArrivals::observe(const ActInfo& info) {
  if (prev_ == core::Phase::Highway && info.phase != core::Phase::Highway) {
    ++picks;
    arrivals += info.highway_arrived;
  }
  prev_ = info.phase;
}

}  // namespace drs::agent
