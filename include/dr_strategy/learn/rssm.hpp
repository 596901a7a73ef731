#pragma once
// DreamerV2 recurrent state-space model with 32 x 32 (configurable) discrete latents.
//
// Shapes: S = rssm.stoch variables, C = rssm.classes, D = rssm.deter, A = action_dim,
// E = embedding size, F = S * C + D (feature). A state holds [N, ...]; sequences from observe()
// are batch-major [B, T, ...]; imagination trajectories are time-major [H + 1, N, ...].
#include <functional>

#include <torch/torch.h>

#include "dr_strategy/learn/config.hpp"
#include "dr_strategy/learn/layers.hpp"

namespace drs::learn {

/// Latent state (or a sequence of them: leading dims vary, trailing dims are fixed).
struct RssmState {
  torch::Tensor logits;  ///< [..., S, C] categorical logits of the stochastic part (Gaussian: [..., S, 2], mean and raw std)
  torch::Tensor stoch;   ///< [..., S, C] one-hot sample with straight-through gradients (Gaussian: [..., S, 1])
  torch::Tensor deter;   ///< [..., D] GRU state

  /// The same state with every tensor detached.
  RssmState detach() const { return {logits.detach(), stoch.detach(), deter.detach()}; }
  /// Flattens the leading dims of a [B, T, ...] sequence to [B * T, ...].
  RssmState flattenBatch() const;
  /// Element t of the second dim of a [B, T, ...] sequence: [B, ...].
  RssmState at(int64_t t) const;
};

/// Output of observe(): posterior and prior over a batch of sequences, [B, T, ...] each.
struct RssmObservation {
  RssmState post;   ///< q(z_t | h_t, e_t)
  RssmState prior;  ///< p(z_t | h_t)
};

/// KL loss terms (DreamerV2 kl_loss with forward = false).
struct KlTerms {
  torch::Tensor loss;   ///< scalar: (1 - balance) max(mean KL(post || sg prior), free)
                        ///<       + balance max(mean KL(sg post || prior), free)
  torch::Tensor value;  ///< [B, T] KL(post || prior) summed over the S variables (no free nats)
};

/// The policy seen by imagine(): feature [N, F] (detached) -> action [N, A].
using LatentPolicy = std::function<torch::Tensor(const torch::Tensor& feat)>;

/// A prior rollout, time-major. Step 0 is the start state; action[k] led to state k (zero at 0).
struct ImaginedTrajectory {
  RssmState state;      ///< [H + 1, N, ...]
  torch::Tensor feat;   ///< [H + 1, N, F]
  torch::Tensor action; ///< [H + 1, N, A]
};

/// The RSSM: transition (prior) h_t = GRU(h_{t-1}, [z_{t-1}, a_t]); z_t ~ p(z | h_t);
/// representation (posterior) z_t ~ q(z | h_t, e_t). is_first resets state and action to zero.
class RssmImpl : public torch::nn::Module {
 public:
  /// Sizes from `c.rssm`, inputs of c.action_dim actions and `embed_dim` embeddings.
  RssmImpl(const RssmConfig& c, int action_dim, int embed_dim);

  /// Zero state [N, ...] on the module's device.
  RssmState initial(int64_t n) const;
  /// Prior step: prev [N, ...], action [N, A] -> prior [N, ...]; sample or take the mode.
  RssmState imgStep(const RssmState& prev, const torch::Tensor& action, bool sample = true);
  /// Posterior step: returns {post, prior}; is_first [N] (float 0/1) resets prev and action.
  RssmObservation obsStep(const RssmState& prev, const torch::Tensor& action,
                          const torch::Tensor& embed, const torch::Tensor& is_first,
                          bool sample = true);
  /// Posterior over sequences: embed [B, T, E], action [B, T, A], is_first [B, T] (float);
  /// `start` [B, ...] continues a previous sequence (default: zero state).
  RssmObservation observe(const torch::Tensor& embed, const torch::Tensor& action,
                          const torch::Tensor& is_first, const RssmState* start = nullptr,
                          bool sample = true);
  /// Open-loop prior rollout under given actions: start [B, ...], actions [B, K, A]
  /// -> priors [B, K, ...] (state k follows action k).
  RssmState imagineActions(const RssmState& start, const torch::Tensor& actions, bool sample = true);
  /// Prior rollout under a policy for `horizon` steps from `start` [N, ...] (time-major result).
  /// Gradients flow through the dynamics into the actions (the policy sees detached features).
  /// `sample`: each step's stochastic state drawn (true) or its mode.
  ImaginedTrajectory imagine(const RssmState& start, const LatentPolicy& policy, int horizon, bool sample = true);

  /// Feature of a state: [..., S * C + D].
  torch::Tensor feat(const RssmState& s) const;
  /// KL(lhs || rhs) between categorical states given logits [..., S, C], summed over S -> [...].
  static torch::Tensor kl(const torch::Tensor& lhs_logits, const torch::Tensor& rhs_logits);
  /// KL(lhs || rhs) between diagonal Gaussians given [..., S, 2] (mean, raw std), summed over S.
  static torch::Tensor klGaussian(const torch::Tensor& lhs, const torch::Tensor& rhs);
  /// KL balancing with free nats over [B, T] states, categorical or (discrete false) Gaussian.
  static KlTerms klLoss(const RssmState& post, const RssmState& prior, const KlConfig& c, bool discrete = true);
  /// One-hot sample with straight-through gradients (sample + probs - sg(probs)); or the mode.
  static torch::Tensor sampleStraightThrough(const torch::Tensor& logits, bool sample);
  /// Gaussian latents from [..., S, 2] (mean, raw std): mean + std * noise (reparameterised), or
  /// the mean; [..., S, 1].
  static torch::Tensor sampleGaussian(const torch::Tensor& params, bool sample);
  /// The stochastic part drawn from distribution parameters (logits, or mean and raw std).
  torch::Tensor draw(const torch::Tensor& params, bool sample) const;
  /// The expected stochastic part: class probabilities, or the mean; shaped like a sample.
  torch::Tensor expected(const torch::Tensor& params) const;

  /// Sizes.
  const RssmConfig& config() const { return c_; }
  /// Action dimension A.
  int actionDim() const { return action_dim_; }

  /// Prior of a given deter [N, D]: the stochastic part sampled (or its mode) from p(z | h).
  RssmState priorFromDeter(const torch::Tensor& deter, bool sample);

 private:
  RssmConfig c_;
  int action_dim_, embed_dim_;
  torch::nn::Linear img_in_{nullptr}, img_out_{nullptr}, img_dist_{nullptr};
  torch::nn::Linear obs_out_{nullptr}, obs_dist_{nullptr};
  GruCell cell_{nullptr};
};
TORCH_MODULE(Rssm);

}  // namespace drs::learn
