#pragma once
// The highway policy: drives the latent state to a landmark's decoded deter. Learns in
// imagination towards the landmark of the state target_offset steps later (a random landmark of
// the batch where that is the current one), rewarded by minus the L2 distance to it plus the
// particle (K-NN) term.
#include <cstdint>
#include <map>
#include <string>

#include "dr_strategy/agent/config.hpp"
#include "dr_strategy/agent/imagination.hpp"
#include "dr_strategy/learn/actor_critic.hpp"

namespace drs::agent {

/// Actor-critic over (feature, one-hot landmark).
class Highway {
 public:
  /// Policy over features of `feat_dim` and `landmarks` landmarks.
  Highway(const AgentConfig& cfg, const learn::ActorCriticSpec& spec, int landmarks, torch::Device device);
  /// One update from `b`'s starts; `assignment` [B T] the batch's landmark indices, `landmark_deters`
  /// [N, D]; draws from a generator seeded with `seed`. Metrics "highway/...".
  std::map<std::string, double> learn(const ImagineBatch& b, const torch::Tensor& assignment,
                                      const torch::Tensor& landmark_deters, std::uint64_t seed);
  /// Action [1, A] towards `landmark` from features [1, F].
  torch::Tensor act(const torch::Tensor& feat, int landmark, bool sample);
  /// Adds the actor-critic to a checkpoint.
  void save(learn::CheckpointWriter& w) const { ac_.save(w); }
  /// Restores what save() wrote.
  void load(learn::CheckpointReader& r) { ac_.load(r); }

 private:
  HighwayConfig cfg_;
  int N_;
  torch::Device device_;
  learn::ActorCritic ac_;
};

}  // namespace drs::agent
