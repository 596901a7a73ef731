#pragma once
// The achiever's rung (drs train-achiever): the achiever and its temporal distance learn alone,
// in imagination, on a frozen world model from `drs train-wm`, over that run's replay; every
// eval_every updates a near-start evaluation (EvalOptions::near_radius) measures it on the
// world. Minutes per experiment instead of an hour-long agent run, and it says whether the
// achiever fails on its own or only after the highway.
#include <cstdint>
#include <ostream>
#include <string>
#include <vector>

namespace drs::agent {

/// Options of drs train-achiever.
struct AchieverRunOptions {
  std::string wm_run;                  ///< a drs train-wm run directory (config.yaml, checkpoint.pt, train_wm.yaml)
  std::string data;                    ///< replay to learn from (empty: the wm run's data, from train_wm.yaml)
  std::string out;                     ///< run directory: config.yaml, checkpoint.pt, state.yaml, achiever.jsonl
  std::string world = "four_rooms";    ///< the world the evaluations run on
  std::vector<std::string> overrides;  ///< "agent.a.b=value" on the wm run's config
  int updates = 2000;                  ///< total achiever updates (a resumed run continues to it)
  int eval_every = 500;                ///< updates between evaluations (and one before the first)
  double near_radius = 3.0;            ///< the evaluation's starts (EvalOptions::near_radius)
  int steps = 200;                     ///< steps per evaluation trial
  int trials = 10;                     ///< trials per goal per evaluation (8 goals: 80, about 45 s)
  int threads = 0;                     ///< torch threads (0: the config's)
  std::uint64_t seed = 0;              ///< the agent's seed (torch, sampling)
};

/// Runs (or resumes) an achiever run; prints progress and each evaluation's summary, appends
/// {updates, wall_s, success_rate, within, achiever_closest, ...} to OUT/achiever.jsonl,
/// checkpoints at every evaluation (OUT is then a run `drs eval` loads) and writes the last
/// evaluation's report to OUT/eval_near_R/. Returns the exit code.
int trainAchiever(const AchieverRunOptions& o, std::ostream& out);

}  // namespace drs::agent
