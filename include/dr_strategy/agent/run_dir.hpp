#pragma once
// The run directory as every agent caller uses it (drs train, the dr_strategy node in train
// mode, the trainer node, drs eval and serve through loadRun): the resume check and its refusal,
// the config merge and save, and the checkpoint of agent + replay + state. The torch-free part
// (paths, temp files, state.yaml, replay consistency) is core's RunDirectory, which drs
// train-wm (learn) uses directly.
#include <chrono>
#include <cstdint>
#include <memory>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include "dr_strategy/agent/agent.hpp"
#include "dr_strategy/core/replay.hpp"
#include "dr_strategy/core/run_dir.hpp"

namespace drs::agent {

/// How a new run is configured (a resumed run keeps its stored config; overrides apply to both).
struct RunSpec {
  std::string preset = "cpu";          ///< preset name or file
  std::string kind = "drstrategy";     ///< AgentConfig::kind
  std::uint64_t seed = 0;              ///< seed of a new run
  std::vector<std::string> overrides;  ///< "a.b.c=value"
};

/// A training run's directory.
///
/// Use: construct; configs() for the merged config; make the Agent and the ReplayBuffer from it;
/// start() (resume or fresh start); checkpoint() whenever a checkpoint is due. start() and
/// checkpoint() keep replay and checkpoint consistent after any kill (see RunDirectory).
class RunDir {
 public:
  /// Opens `dir` (created if missing) for training: removes temp files of an interrupted write,
  /// saying so on `log`.
  RunDir(const std::string& dir, std::ostream& log);

  /// The files.
  const core::RunDirectory& files() const { return files_; }
  /// dir/landmark_poses.yaml: where the landmarks lie (LandmarkPoses), for displays.
  static std::string landmarkPosesPath(const std::string& dir) { return dir + "/landmark_poses.yaml"; }
  /// True if the directory holds a checkpoint to resume.
  bool resuming() const { return files_.resumable(); }
  /// The run config: the stored config.yaml with spec.overrides on top when resuming, else the
  /// preset with overrides, spec.kind and spec.seed applied.
  std::pair<learn::RunConfig, AgentConfig> configs(const RunSpec& spec) const;

  /// Resumes or starts the run and returns its state. Resuming: refuses (ConfigError naming the
  /// directory) a run of another world, kind or seed than `identity` (none: adopt the stored
  /// run's), loads the agent's checkpoint and the replay it covers (steps written after it are
  /// dropped). Fresh: removes what a dead run left. Either way writes config.yaml from `agent`
  /// and sets `replay` (if any) to save its chunks in replay/. Prints one line on `out`.
  core::RunState start(const core::RunState* identity, Agent& agent, core::ReplayBuffer* replay, std::ostream& out);
  /// Writes checkpoint.pt, the replay's open chunk and state.yaml (`state.frames` as the caller
  /// counts them, the agent's updates); resets the timer of checkpointDue().
  void checkpoint(const Agent& agent, core::ReplayBuffer* replay, core::RunState& state);
  /// True if `seconds` (> 0) of wall time passed since start() or the last checkpoint().
  bool checkpointDue(double seconds) const;

 private:
  core::RunDirectory files_;
  std::chrono::steady_clock::time_point last_checkpoint_;
};

/// The config of a run directory `dir` (RunDir::configs) without opening it for training.
std::pair<learn::RunConfig, AgentConfig> runDirConfigs(const std::string& dir, const RunSpec& spec);
/// A preset's config (a name in config/ or a YAML path) with overrides on top.
std::pair<learn::RunConfig, AgentConfig> presetConfigs(const std::string& preset,
                                                       const std::vector<std::string>& overrides = {});
/// A run's stored config.yaml with overrides on top. Agent fields the file predates take their
/// defaults (what they parse to when missing), so that they can be overridden too.
std::pair<learn::RunConfig, AgentConfig> storedConfigs(const std::string& config_path,
                                                       const std::vector<std::string>& overrides = {});
/// agent.route.mode graph: (re)builds `agent`'s route graph from the run's replay (after a load,
/// whose new model the old graph does not fit); nothing for the highway.
void buildRunRoutes(Agent& agent, const std::string& run_dir, std::ostream& log);
/// Loads the agent of a run directory (its config.yaml and checkpoint.pt) to serve or evaluate
/// it; never changes the directory (a trainer may be writing it). `overrides` ("agent.a.b=v")
/// change how the loaded agent acts (agent.achiever.planner, strategy numbers); anything outside
/// agent. is refused, since the checkpoint fixes the world model. With agent.route.mode graph
/// the route graph is built from the run's replay (buildRunRoutes: RUN/replay/, a DataError
/// without it), one line on `log` if given.
std::unique_ptr<Agent> loadRun(const std::string& run_dir, int threads = 0,
                               const std::vector<std::string>& overrides = {}, std::ostream* log = nullptr);

}  // namespace drs::agent
