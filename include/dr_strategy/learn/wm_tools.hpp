#pragma once
// Torch-free entry points of the world-model tools (drs train-wm, drs bench wm), so that the
// drs tool's command files compile without libtorch headers.
#include <ostream>
#include <functional>
#include <string>
#include <vector>

#include "dr_strategy/core/replay.hpp"
#include "dr_strategy/learn/config.hpp"
#include "dr_strategy/learn/fidelity.hpp"

namespace drs::learn {

/// Options of `drs train-wm`.
struct TrainWmOptions {
  std::string data_dir;                ///< replay directory (drs collect --out)
  std::string preset = "cpu";          ///< preset name or YAML file
  std::string out_dir;                 ///< run directory: config.yaml, checkpoint.pt, eval files
  int updates = 1000;                  ///< total updates of the run (a resumed run continues)
  int threads = 0;                     ///< torch threads (0 = from the preset)
  std::vector<std::string> overrides;  ///< "a.b.c=value" applied to the preset
  std::function<bool()> stop;          ///< polled every update: true checkpoints and returns 0
};

/// Trains (or resumes) a world model, prints progress, checkpoints, and ends with the open-loop
/// evaluation on held-out sequences and a PNG strip. The run directory is core's RunDirectory:
/// temp files of an interrupted write are removed (and reported); a resumed run keeps its stored
/// config.yaml (overrides on top). Returns the process exit code.
int trainWorldModel(const TrainWmOptions& o, std::ostream& out);

/// Every step of a replay directory (`drs collect --out`) for `run`'s world model: throws
/// DataError if it holds no chunks, ConfigError if its frames are not run.world_model.image_size
/// (naming both and the collect option); sets run.world_model.action_dim from it; reports the
/// chunks loaded on `out`.
core::ReplayBuffer loadReplayData(RunConfig& run, const std::string& dir, std::ostream& out);

/// The data a `drs train-wm` run trained on (RUN/train_wm.yaml): its replay directory and the
/// first held-out global step (the newest steps from there on were never trained on).
struct TrainWmData {
  std::string data_dir;
  std::uint64_t holdout_begin = 0;
};
/// Reads RUN/train_wm.yaml; false if the run has none (not a train-wm run, or an older one).
bool readTrainWmData(const std::string& run_dir, TrainWmData* d);

/// Loads the world model of a `drs train-wm` run (RUN/config.yaml + RUN/checkpoint.pt) and
/// measures its fidelity (learn/fidelity.hpp) with `threads` torch threads (0: the run's).
FidelityResult wmRunFidelity(const std::string& run_dir, const ReplayRange& probe, const ReplayRange& held,
                             const FidelitySpec& spec, int threads);

/// Options of `drs bench wm`.
struct BenchWmOptions {
  std::string preset = "cpu";          ///< preset name or YAML file
  int updates = 10;                    ///< timed updates
  int warmup = 2;                      ///< untimed updates first
  int threads = 2;                     ///< torch threads
  int action_dim = 2;                  ///< synthetic action size
  bool profile = false;                ///< also time the phases of an update
  std::string trace;                   ///< write a chrome trace of one update to this file
  std::vector<std::string> overrides;  ///< "a.b.c=value"
};

/// Times world-model updates on synthetic data; last line "s_per_update=<median>".
int benchWorldModel(const BenchWmOptions& o, std::ostream& out);

}  // namespace drs::learn
