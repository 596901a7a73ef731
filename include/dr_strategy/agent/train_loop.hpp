#pragma once
// The paper's training loop over any Env, ROS-free and sim-free (drs_agent): the dr_strategy
// node trains over the ROS simulator with it, drs train over an in-process world
// (agent/learner.hpp). The run directory it resumes is agent/run_dir.hpp.
#include <cstdint>
#include <functional>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include "dr_strategy/agent/agent.hpp"
#include "dr_strategy/agent/run_dir.hpp"
#include "dr_strategy/core/env.hpp"
#include "dr_strategy/core/eval_report.hpp"

namespace drs::agent {

/// Options of a training run (drs train).
struct TrainOptions {
  std::string world = "four_rooms";    ///< world name or file
  std::string preset = "cpu";          ///< preset name or file
  std::string kind = "drstrategy";     ///< agent or baseline (AgentConfig::kind)
  std::uint64_t frames = 100000;       ///< total environment frames of the run
  std::uint64_t seed = 0;
  std::string out;                     ///< run directory (resumed if it holds a checkpoint)
  std::vector<std::string> overrides;  ///< "a.b.c=value" on the preset
  int threads = 0;                     ///< torch threads (0 = preset)
  bool final_eval = true;              ///< evaluate at the end
  /// false: an actor of a fleet: acts (seed frames, then the agent's strategy) and reports
  /// every step, but keeps no replay and never updates; its model comes from
  /// TrainHooks::on_episode_start (a learner's checkpoints).
  bool learn = true;
};

/// The evaluation report (core's, shared with eval_goals).
using drs::core::EvalReport;

/// What the training loop reports after every env step (and for the first observation).
struct TrainStep {
  const core::Observation& obs;             ///< the observation this step produced
  const std::vector<float>& action;   ///< the action that led to it, as stored (zeros at is_first)
  std::uint64_t frames;               ///< frames of the run after this step
  bool acting;                        ///< false during the seed frames (random actions)
  const Metrics* update;              ///< metrics of the update done after this step, or nullptr
};

/// Optional hooks of trainOnEnv.
struct TrainHooks {
  /// After every env step (publish experience, diagnostics, markers).
  std::function<void(Agent&, const TrainStep&)> on_step;
  /// After every checkpoint write, with the checkpoint's path.
  std::function<void(const std::string& checkpoint)> on_checkpoint;
  /// Polled every step: true ends the run early (a checkpoint is written, no final evaluation).
  std::function<bool()> stop;
  /// The exit code trainOnEnv returns after a stop (none: 0), e.g. 130 after SIGINT.
  std::function<int()> stopped_exit_code;
  /// Before the agent acts on the first observation of the session and of every episode
  /// (is_first): the place where an actor takes its learner's newest checkpoint.
  std::function<void(Agent&)> on_episode_start;
  /// Periodic (train.eval_every) and final evaluations writing to `dir`; none if empty.
  std::function<core::EvalReport(Agent&, const std::string& dir)> evaluate;
};

/// The run config of `o` (RunDir::configs of o.out): the run directory's stored config when
/// resuming (o.overrides on top), else the preset with overrides, o.kind and o.seed applied.
std::pair<learn::RunConfig, AgentConfig> runConfigs(const TrainOptions& o);

/// Imagination fidelity of the agent's world model (learn/fidelity.hpp, k = 1, 5, 15) on the
/// newest replay steps (2,000 or a tenth, whichever is less: barely trained on yet), poses read
/// by a probe over the rest: "fidelity/pos_k5", "fidelity/share_k15", "fidelity/goal" (the goal
/// latent's error, with the agent's goal_warmup), ... (pose entries only if
/// replay keeps ground truth). Empty if replay is too short.
Metrics replayFidelity(Agent& agent, const core::ReplayBuffer& replay);

/// The paper's loop over any env (an in-process world or the ROS simulator): seed frames of
/// random actions, then the agent acts and every train_every frames updates every module;
/// replay chunks, checkpoints (every checkpoint_every frames, every checkpoint_seconds and at
/// the end or a stop), state.yaml and metrics.jsonl in o.out; resumes a run directory (RunDir).
/// o.world names the run (kept in state.yaml). With o.learn false it only acts (an actor).
/// Returns the process exit code.
int trainOnEnv(const TrainOptions& o, core::Env& env, std::ostream& out, const TrainHooks& hooks = {});

}  // namespace drs::agent
