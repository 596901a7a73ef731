#pragma once
// A run directory's files and the rules that keep them consistent after any kill (no torch):
// the paths, temp files left by an interrupted write, state.yaml (what the checkpoint covers)
// and the replay chunks beside it. agent::RunDir adds the agent's config and checkpoint on top;
// drs train-wm (learn) uses this part directly.
#include <cstdint>
#include <functional>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include "dr_strategy/core/replay.hpp"

namespace drs::core {

/// What state.yaml records beside a run's checkpoint.
struct RunState {
  std::string world, kind;    ///< the run's identity with `seed`: a resume with others is refused
  std::uint64_t seed = 0;
  std::uint64_t frames = 0;   ///< env frames the checkpoint covers
  std::int64_t updates = 0;   ///< updates of the checkpoint (-1: not recorded, an older run)
  double seconds = 0;         ///< wall time spent training over every resume (0: not recorded)
  bool has_replay = false;    ///< false: an older run's state, which covers all of replay/
  ReplayMark replay;          ///< where the replay the checkpoint covers ends in replay/
  std::uint64_t replay_steps = 0;  ///< replay steps the checkpoint covers (for reports)
  std::vector<std::string> sources;  ///< trainer: the bag files (absolute) replay holds
  std::int64_t update_target = -1;   ///< trainer: the update count the bags' budget ends at
};

/// A run directory: config.yaml, checkpoint.pt, state.yaml, replay/ and metrics.jsonl.
///
/// Consistency after any kill: checkpoint.pt and the replay chunks are written first, state.yaml
/// last (atomically), so state.yaml names a checkpoint and a replay mark that are both on disk.
/// On resume, replay beyond that mark (steps written after the checkpoint) is dropped; on a
/// fresh start, what a run that died before its first checkpoint left is removed.
class RunDirectory {
 public:
  /// The run directory `dir` (nothing is touched on disk; readers such as a serving node use
  /// it while a trainer writes).
  explicit RunDirectory(std::string dir) : dir_(std::move(dir)) {}
  /// Creates the directory if missing; throws DataError naming it if that fails.
  void create() const;
  /// Removes every `*.tmp` file (the remains of a write that a kill interrupted; the file it
  /// was replacing is intact) in the directory and in replay/, saying so on `log`. For the
  /// process that writes the run, when it starts. Returns the files removed.
  std::vector<std::string> removeTemps(std::ostream& log) const;

  /// The directory.
  const std::string& dir() const { return dir_; }
  /// dir/config.yaml.
  std::string configPath() const { return dir_ + "/config.yaml"; }
  /// dir/checkpoint.pt.
  std::string checkpointPath() const { return dir_ + "/checkpoint.pt"; }
  /// dir/state.yaml.
  std::string statePath() const { return dir_ + "/state.yaml"; }
  /// dir/replay.
  std::string replayDir() const { return dir_ + "/replay"; }
  /// dir/metrics.jsonl.
  std::string metricsPath() const { return dir_ + "/metrics.jsonl"; }
  /// dir/evals.jsonl: one line per evaluation during a run (core/curves.hpp).
  std::string evalsPath() const { return dir_ + "/evals.jsonl"; }
  /// dir/curves.png: the run's learning curves (core/curves.hpp).
  std::string curvesPath() const { return dir_ + "/curves.png"; }

  /// True if the directory holds a run to resume: checkpoint.pt, config.yaml and state.yaml.
  bool resumable() const;
  /// Reads state.yaml; throws ConfigError naming the file and field if it is malformed.
  RunState readState() const;
  /// The stored state, if `wanted`'s world, kind and seed are the stored run's; otherwise
  /// throws ConfigError naming the directory and both values ("resume it with the same options
  /// or use another directory").
  RunState resumeCheck(const RunState& wanted) const;
  /// For a fresh start: removes replay chunks, state.yaml and metrics.jsonl that a run which
  /// died before its first checkpoint left, saying so on `log`.
  void clearStale(std::ostream& log) const;
  /// Loads the replay `state` covers into `replay` (everything for an older state), drops what
  /// lies beyond it on disk and saves new steps after it. Reports the chunks read, damaged
  /// chunks skipped and steps dropped.
  ReplayLoadReport resumeReplay(ReplayBuffer& replay, const RunState& state) const;
  /// Writes config.yaml atomically.
  void writeConfig(const std::string& text) const;
  /// Commits a checkpoint: flushes `replay` (if any) and records its mark in `state`, calls
  /// `save_checkpoint(checkpointPath())`, then writes state.yaml (the commit point).
  void commit(RunState& state, ReplayBuffer* replay,
              const std::function<void(const std::string&)>& save_checkpoint) const;

 private:
  std::string dir_;
};

}  // namespace drs::core
