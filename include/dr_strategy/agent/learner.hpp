#pragma once
// Training and evaluation over the simulated worlds (drs_train: agent + sim): drs train, drs eval
// and train-achiever's evaluations. The loop itself, over any Env, is agent/train_loop.hpp
// (drs_agent), which the ROS nodes use without the sim.
#include <cstdint>
#include <ostream>
#include <string>
#include <vector>

#include "dr_strategy/agent/agent.hpp"
#include "dr_strategy/agent/train_loop.hpp"
#include "dr_strategy/core/env.hpp"
#include "dr_strategy/core/eval_report.hpp"

namespace drs::agent {

/// Runs (or resumes) a training run on makeEnv(o.world); prints progress; writes checkpoints,
/// replay chunks, the merged config and, at the end, the evaluation (hooks.evaluate, if unset:
/// evaluate() on a fresh env of the world). Returns the exit code.
int train(const TrainOptions& o, std::ostream& out, TrainHooks hooks = {});

/// How an evaluation runs its trials.
struct EvalOptions {
  int trials = 0;          ///< trials per goal (0 = the world's)
  /// Trial t starts from reset(seed + t), or resetNear(goal, R, seed + t). The agent's draws
  /// (the sampled posterior, the planner's) come from a stream per goal seeded with `seed` and
  /// the goal's place in the world: another seed gives another set of trials, a goal's trials are
  /// the same whichever other goals run (EvalOptions::goals), and learning's stream is left as it
  /// was. (Before 2026-12-25 the goals shared one stream, the current one for seed 0.)
  std::uint64_t seed = 0;
  /// > 0: near starts: every trial starts this many units from its goal (Env::resetNear) and the
  /// achiever drives from the first step (the achiever's rung, apart from the highway's).
  double near_radius = 0;
  int max_steps = 0;       ///< steps per trial (0 = the world's goalStepLimit)
  /// Names of the goals to run, in the world's order (empty: every goal). A name the world
  /// does not have throws InvalidInput listing the world's goals.
  std::vector<std::string> goals;
};

/// Every goal of `env` (or those of o.goals), o.trials times each, each trial a reachGoal with the world's rule from
/// the world's start or a near start (EvalOptions). Writes eval.json, map.png (trajectories by
/// phase) and landmarks.png to `out_dir` if not empty. Prints a per-goal table.
core::EvalReport evaluate(Agent& agent, core::Env& env, const EvalOptions& o, const std::string& out_dir, std::ostream& out);

}  // namespace drs::agent
