#pragma once
// World-model training state: model, optimizer, counters, sampling RNG; checkpoints of all of it.
#include <map>
#include <random>
#include <string>

#include <torch/torch.h>

#include "dr_strategy/core/replay.hpp"
#include "dr_strategy/learn/checkpoint.hpp"
#include "dr_strategy/learn/config.hpp"
#include "dr_strategy/learn/optim.hpp"
#include "dr_strategy/learn/world_model.hpp"

namespace drs::learn {

/// One world-model update's outcome.
struct WmUpdate {
  bool applied = false;                   ///< false: non-finite loss or gradient, skipped
  std::map<std::string, double> metrics;  ///< loss, kl, kl_loss, image, embed, grad_norm
  WmLoss out;                             ///< the loss pass (posterior states for the agent)
};

/// Owns a world model and its optimizer and trains it from replay batches.
///
/// Determinism: construction seeds torch's CPU generator and the sampling RNG from config.seed;
/// save() stores both, so load() + the same calls reproduce an uninterrupted run bit for bit
/// (same thread count). Checkpoints hold the merged config; load() refuses a checkpoint whose
/// architecture differs, naming each differing field.
class WorldModelTrainer {
 public:
  /// config.world_model.action_dim must be set. Sets torch's thread count to config.threads.
  explicit WorldModelTrainer(const RunConfig& config);

  /// One update on `in`.
  WmUpdate update(const WmInputs& in);
  /// Samples config batch x length from `replay` with the trainer's RNG, then updates.
  WmUpdate update(const core::ReplayBuffer& replay);

  /// Writes model, optimizer, counters, RNG states and config to `path` atomically.
  void save(const std::string& path) const;
  /// Restores a checkpoint written by save(); throws ConfigError if its architecture differs
  /// (listing the fields), DataError if the file is unusable.
  void load(const std::string& path);

  /// Updates applied so far.
  std::int64_t updates() const { return opt_->applied(); }
  /// Updates skipped because of non-finite values.
  std::int64_t skipped() const { return opt_->skipped(); }
  /// The model.
  WorldModel& model() { return model_; }
  /// The optimizer.
  ModelOptimizer& optimizer() { return *opt_; }
  /// The sampling RNG.
  std::mt19937_64& rng() { return rng_; }
  /// The device the model lives on.
  const torch::Device& device() const { return device_; }
  /// The configuration.
  const RunConfig& config() const { return config_; }

 private:
  RunConfig config_;
  torch::Device device_;
  WorldModel model_{nullptr};
  std::unique_ptr<ModelOptimizer> opt_;
  std::mt19937_64 rng_;
};

/// The config stored in a checkpoint (for tools that inspect a run).
RunConfig checkpointConfig(const std::string& path);
/// The same from a reader already open on `path` (DataError: not a world-model checkpoint).
RunConfig checkpointConfig(CheckpointReader& r, const std::string& path);

}  // namespace drs::learn
