#pragma once
// Actor-critic learned in imagination (DreamerV2 style), shared by the highway, explorer and
// achiever policies. Continuous actions: a Normal clipped to [-1, 1] (the clip's own gradient)
// or DreamerV2's truncated Normal (spec.dist), gradients of the lambda-return through the dynamics.
//
// Shapes: H = horizon, N = imagined trajectories, I = policy input size (feature ++ condition),
// A = action dimension.
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <torch/torch.h>

#include "dr_strategy/learn/checkpoint.hpp"
#include "dr_strategy/learn/layers.hpp"
#include "dr_strategy/learn/optim.hpp"

namespace drs::learn {

/// Sizes and hyper-parameters of one actor-critic.
struct ActorCriticSpec {
  int input = 0;          ///< I
  int action_dim = 0;     ///< A
  int layers = 4, units = 400;
  double min_std = 0.1;
  double entropy = 1e-4;  ///< entropy bonus weight
  /// The action distribution around tanh(mu): "clipped", a Normal whose sample is clipped to
  /// [-1, 1] (point masses at the bounds; a clipped sample carries no gradient), or "truncated",
  /// the Normal truncated to (-1, 1) as DreamerV2 and the official code (every sample inside,
  /// drawn by the inverse CDF, so its gradient is the exact reparameterised one).
  std::string dist = "clipped";
  /// If > 0: the actor loss adds (|mu| - mean_bound)^2 where the pre-tanh mean mu is beyond it.
  /// Without it a mean can run into tanh's flat tail, where no gradient brings it back (0: off).
  double mean_bound = 0;
  /// false: the actor's gradient flows through the rewards only, not through the slow critic's
  /// values in the λ-returns (true: DreamerV2, the whole return).
  bool value_grad = true;
  /// Share of REINFORCE in the actor's gradient: the loss mixes (1 - reinforce) x the return
  /// through the dynamics with reinforce x log pi(a) (return - slow critic value). Needs the
  /// actions (update's `action`). 0: DreamerV2 for continuous actions.
  double reinforce = 0;
  int slow_every = 100;   ///< updates between slow-critic copies
  double discount = 0.99, lambda = 0.95;
  OptimConfig actor_opt, critic_opt;
};

/// The actor's raw distribution {mu, std} at each state of an imagination rollout, kept while
/// imagining so that update() need not run the actor a second time over the same inputs. The
/// policy sees detached inputs, so these are the same function of the actor's parameters as a
/// second pass, and the actor loss and its gradients are the same.
struct ActorRecord {
  std::vector<torch::Tensor> mu, std;  ///< one [N, A] each per step, in rollout order
};

/// Policy: mean = tanh(mu), std = 2 sigmoid(s / 2) + min_std, a clipped or truncated Normal.
class ActorImpl : public torch::nn::Module {
 public:
  ActorImpl(const ActorCriticSpec& s);
  /// [N..., I] -> {mean, std}, each [N..., A].
  std::pair<torch::Tensor, torch::Tensor> dist(const torch::Tensor& input);
  /// {mu, std}: the mean before the tanh.
  std::pair<torch::Tensor, torch::Tensor> rawDist(const torch::Tensor& input);
  /// A reparameterised sample of the distribution, or the mean. With `record`, appends the raw
  /// distribution {mu, std} at `input` to it.
  torch::Tensor act(const torch::Tensor& input, bool sample, ActorRecord* record = nullptr);
  /// Log-likelihood of actions under act()'s distribution. Clipped: a density inside (-1, 1),
  /// the mass of the clipped tail at +-1; truncated: the Normal's density over the mass inside
  /// (-1, 1). mean, std, action [N..., A] -> [N...] (summed over A).
  torch::Tensor logProb(const torch::Tensor& mean, const torch::Tensor& std, const torch::Tensor& action) const;
  /// A draw of the Normal(mean, std) truncated to (-1, 1) by the inverse CDF, differentiable in
  /// mean and std.
  static torch::Tensor truncatedSample(const torch::Tensor& mean, const torch::Tensor& std);
 private:
  Mlp net_{nullptr};
  double min_std_;
  bool truncated_;
};
TORCH_MODULE(Actor);

/// λ-returns: R_t = r_t + γ ((1 - λ) v_{t+1} + λ R_{t+1}), R_H = v_H, where r_t is the reward of
/// the transition t -> t+1. reward [H, N], value [H + 1, N] -> [H, N].
torch::Tensor lambdaReturn(const torch::Tensor& reward, const torch::Tensor& value, double discount,
                           double lambda);

/// Actor, critic, slow critic and their optimizers.
class ActorCritic {
 public:
  /// `name` labels metrics and checkpoint entries (e.g. "highway").
  ActorCritic(std::string name, const ActorCriticSpec& spec, const torch::Device& device);

  /// Action for inputs [N, I] -> [N, A] (sampled, or the mean if !sample). No gradient tracking
  /// is changed: call under NoGradGuard when acting.
  torch::Tensor act(const torch::Tensor& input, bool sample = true) { return actor->act(input, sample); }
  /// A sampled action like act(input), the same numbers and random draws; appends the actor's
  /// {mu, std} at `input` to `record` for update().
  torch::Tensor act(const torch::Tensor& input, ActorRecord& record);

  /// One update from an imagined trajectory. `input` [H + 1, N, I] keeps its graph through the
  /// dynamics to the actions; `reward` [H, N] too (reward of reaching state t + 1). Only the
  /// actor's and critic's parameters change. `action` [H + 1, N, A] (action t + 1 taken in state
  /// t, as ImaginedTrajectory::action) is needed when spec.reinforce > 0. Returns metrics
  /// prefixed with the name. `record`, if given, holds the actor's distribution at the first H
  /// inputs, recorded by act(input, record) during the rollout with gradients on; without it (or
  /// if it was recorded without gradients) the actor runs again over input[0, H). `extra_loss`,
  /// if defined, is a scalar added to the actor's loss (one optimizer step for both).
  std::map<std::string, double> update(const torch::Tensor& input, const torch::Tensor& reward,
                                       const torch::Tensor& action = torch::Tensor(),
                                       const ActorRecord* record = nullptr,
                                       const torch::Tensor& extra_loss = torch::Tensor());

  /// Mean λ-return of trajectories (no gradients): input [H + 1, N, I], reward [H, N] -> [N].
  torch::Tensor meanReturn(const torch::Tensor& input, const torch::Tensor& reward);

  /// Adds actor, critics and optimizers to a checkpoint.
  void save(CheckpointWriter& w) const;
  /// Restores what save() wrote.
  void load(CheckpointReader& r);

  Actor actor{nullptr};
  Mlp critic{nullptr};
  Mlp slow_critic{nullptr};

 private:
  void copySlow();
  std::string name_;
  ActorCriticSpec spec_;
  std::unique_ptr<ModelOptimizer> actor_opt_, critic_opt_;
  std::int64_t updates_ = 0;
};

/// Turns requires_grad off for every parameter of the given modules while alive, so that a
/// policy's backward pass computes no gradients for them (it still flows through them).
class FreezeGuard {
 public:
  explicit FreezeGuard(std::vector<torch::nn::Module*> modules);
  ~FreezeGuard();
  FreezeGuard(const FreezeGuard&) = delete;
  FreezeGuard& operator=(const FreezeGuard&) = delete;

 private:
  std::vector<torch::Tensor> params_;
};

}  // namespace drs::learn
