#pragma once
// The explorer: Plan2Explore's disagreement of an ensemble that predicts the next embedding is
// its reward; it learns in imagination from the replay's states and from landmarks, and its
// imagined return from each landmark is that landmark's curiosity (the strategy's pick).
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "dr_strategy/agent/config.hpp"
#include "dr_strategy/agent/imagination.hpp"
#include "dr_strategy/learn/actor_critic.hpp"
#include "dr_strategy/learn/explore.hpp"
#include "dr_strategy/learn/optim.hpp"

namespace drs::agent {

/// The ensemble, its optimizer and the explorer's actor-critic.
class Explorer {
 public:
  /// `ensemble` is made by the caller, before the policies, so that parameters are initialised
  /// in the agent's fixed order; `feat_dim` and `action_dim` are its input's parts.
  Explorer(const AgentConfig& cfg, const learn::ActorCriticSpec& spec, learn::Ensemble ensemble, int feat_dim,
           int action_dim, torch::Device device);
  /// One ensemble update: predict the embedding of state t + 1 from (feature t, action t + 1).
  /// feat [B, T, F], action [B, T, A], embed [B, T, E]. Returns the loss.
  double learnEnsemble(const torch::Tensor& feat, const torch::Tensor& action, const torch::Tensor& embed);
  /// One actor-critic update from `b`'s starts and the landmarks `landmark_starts` of
  /// `landmark_deters` [N, D] (a prior sample of their stochastic part); disagreement reward.
  /// Draws from a generator seeded with `seed`. Metrics "explorer/...".
  std::map<std::string, double> learn(const ImagineBatch& b, const torch::Tensor& landmark_deters,
                                      const torch::Tensor& landmark_starts, std::uint64_t seed);
  /// Curiosity of each landmark of `landmark_deters` [N, D]: the explorer's imagined mean return
  /// from it over `horizon` steps, shifted to a minimum of 0 and normalised to sum 1 (uniform if
  /// that is not possible).
  std::vector<double> curiosity(learn::RssmImpl& rssm, const torch::Tensor& landmark_deters, int horizon);
  /// Action [1, A] from features [1, F].
  torch::Tensor act(const torch::Tensor& feat, bool sample) { return ac_.act(feat, sample); }
  /// The ensemble (frozen while the policies learn).
  learn::EnsembleImpl* ensemble() { return ensemble_.get(); }
  /// Adds the ensemble, its optimizer and the actor-critic to a checkpoint.
  void save(learn::CheckpointWriter& w) const;
  /// Restores what save() wrote.
  void load(learn::CheckpointReader& r);

 private:
  int Fd_, A_;
  learn::Ensemble ensemble_;
  std::unique_ptr<learn::ModelOptimizer> opt_;
  learn::ActorCritic ac_;
};

}  // namespace drs::agent
