#pragma once
// The DreamerV2 world model of Dr. Strategy: conv encoder, RSSM, image decoder and the embedding
// head (predicts the encoder embedding from the state, used by the achiever's goal space).
//
// Shapes: B sequences of T steps, S = image_size, A = action_dim, E = embedDim(), F = featDim().
#include <torch/torch.h>

#include "dr_strategy/core/replay.hpp"
#include "dr_strategy/learn/config.hpp"
#include "dr_strategy/learn/layers.hpp"
#include "dr_strategy/learn/rssm.hpp"

namespace drs::learn {

/// A training batch on the model's device.
struct WmInputs {
  torch::Tensor image;     ///< [B, T, S, S, 3] uint8 (rgb8 frames as stored in replay)
  torch::Tensor action;    ///< [B, T, A] float; action t led to frame t
  torch::Tensor is_first;  ///< [B, T] float 0/1
  /// [B, T, 2] float: cos, sin of the recorded yaw, zeros where it is unknown (or no state
  /// was kept); undefined if the batch keeps no state. The model reads it only with compass on.
  torch::Tensor compass;
  torch::Tensor compass_known;  ///< [B, T] float 0/1: the yaw of the step is known
};

/// Copies a replay batch to tensors on `device`.
WmInputs toInputs(const core::ReplayBatch& b, const torch::Device& device);
/// The compass observation [N, 2] of yaws (radians; NaN: unknown, zeros) on `device`.
torch::Tensor compassOf(const std::vector<float>& yaws, const torch::Device& device);

/// Everything loss() computed; tensors keep their graph unless detached by the caller.
struct WmLoss {
  torch::Tensor total;       ///< scalar: kl.scale * kl + image_scale * image + embed_scale * embed
                             ///< (+ prior_image_scale * prior_image + prior_embed_scale * prior_embed
                             ///< + inverse_scale * inverse + kl.overshoot_scale * overshoot)
  torch::Tensor kl_loss;     ///< scalar, balanced with free nats (before kl.scale)
  torch::Tensor kl_value;    ///< scalar: mean KL(post || prior)
  torch::Tensor image_loss;  ///< scalar: per-frame Gaussian NLL, 0.5 * sum of squared errors
  torch::Tensor embed_loss;  ///< scalar: per-step 0.5 * squared error of the embedding head
  torch::Tensor prior_image_loss;  ///< scalar like image_loss, decoded from the prior (if scaled)
  torch::Tensor prior_embed_loss;  ///< scalar like embed_loss, predicted from the prior (if scaled)
  torch::Tensor inverse_loss;      ///< scalar: squared error of the inverse-dynamics head (if scaled)
  torch::Tensor overshoot_loss;    ///< scalar: mean KL(sg post_{t+d} || d-step prior), d >= 2 (if kl.overshoot > 1)
  torch::Tensor compass_loss;      ///< scalar: per-step 0.5 * squared error of the compass head (if compass)
  RssmObservation obs;       ///< posterior and prior, [B, T, ...]
  torch::Tensor embed;       ///< [B, T, E] encoder output
  torch::Tensor feat;        ///< [B, T, F] posterior features
};

/// Open-loop prediction: observe `context` frames, then imagine under the recorded actions.
struct OpenLoop {
  torch::Tensor truth;      ///< [B, K, 3, S, S] in [0, 1], the K frames after the context
  torch::Tensor pred;       ///< [B, K, 3, S, S] in [0, 1], decoded prior rollout
  torch::Tensor recon;      ///< [B, C, 3, S, S] in [0, 1], decoded posterior of the context
  torch::Tensor context;    ///< [B, C, 3, S, S] in [0, 1], the observed frames
  torch::Tensor mse_model;  ///< [K] mean squared error per predicted step
  torch::Tensor mse_copy;   ///< [K] same for the copy-the-last-context-frame baseline
};

/// Encoder + RSSM + decoder + embedding head.
class WorldModelImpl : public torch::nn::Module {
 public:
  /// Builds the modules; throws ConfigError if c.action_dim < 1 or sizes do not fit.
  explicit WorldModelImpl(const WorldModelConfig& c);

  /// uint8 [..., S, S, 3] -> float [N, 3, S, S] = x / 255 - 0.5 (channels-last strides).
  torch::Tensor preprocess(const torch::Tensor& image) const;
  /// uint8 [B, T, S, S, 3] -> embedding [B, T, E]. With encoder.frames 2 each frame goes in
  /// beside the one before it in its sequence; the first, and any with is_first [B, T] set,
  /// beside itself.
  torch::Tensor encode(const torch::Tensor& image, const torch::Tensor& is_first = {});
  /// Preprocessed frames [B T, 3, S, S] as the encoder takes them (encoder.frames).
  torch::Tensor encoderInput(const torch::Tensor& x, int64_t B, int64_t T, const torch::Tensor& is_first) const;
  /// What the posterior reads beside the deterministic state: the embedding [..., E], with the
  /// compass [..., 2] after it if the model has one (an undefined compass goes in as zeros:
  /// unknown). [..., postInputDim()].
  torch::Tensor postInput(const torch::Tensor& embed, const torch::Tensor& compass) const;
  /// A goal image's posterior, as the agent encodes a goal: its embedding [B, E] fed alone for
  /// max(1, warmup) zero-action steps from the initial state, the posterior's mode. A goal image
  /// has no heading: with the compass, headings = 0 feeds zeros (unknown); headings = H > 0 tries
  /// H evenly spaced headings and keeps, per goal, the posterior whose embedding-head prediction
  /// is nearest the goal's embedding (the heading that explains the image best).
  RssmState goalLatent(const torch::Tensor& embed, int warmup, int headings = 0);
  /// feat [..., F] -> image mean [..., 3, S, S] in the preprocessed range.
  torch::Tensor decode(const torch::Tensor& feat);
  /// The inverse head's input for each step t >= 1 of a [B, T] sequence: feature t-1 and the
  /// posterior's stochastic part at t (never the deterministic state at t, which holds action t).
  /// [B, T-1, F + stoch * classes].
  static torch::Tensor inverseInput(const torch::Tensor& feat, const torch::Tensor& post_stoch);
  /// Latent overshooting (kl.overshoot = D > 1): mean over d = 2..D and every start t whose
  /// rollout crosses no is_first of KL(sg post_{t+d} || prior rolled d steps from post_t).
  torch::Tensor overshootLoss(const WmInputs& in, const RssmObservation& obs);
  /// The training loss over a batch; `start` [B, ...] continues earlier sequences.
  WmLoss loss(const WmInputs& in, const RssmState* start = nullptr);
  /// Open-loop evaluation on sequences of length >= context + K (no gradients).
  OpenLoop openLoop(const WmInputs& in, int context, int horizon);

  /// The configuration.
  const WorldModelConfig& config() const { return c_; }

  ConvEncoder encoder{nullptr};  ///< image -> embedding
  Rssm rssm{nullptr};            ///< latent dynamics
  ConvDecoder decoder{nullptr};  ///< feature -> image
  Mlp embed_head{nullptr};       ///< feature -> predicted embedding
  Mlp inverse_head{nullptr};     ///< state t-1 + stochastic part of t -> the action between (if scaled)
  Mlp compass_head{nullptr};     ///< feature -> cos, sin of the heading (if compass)

 private:
  WorldModelConfig c_;
};
TORCH_MODULE(WorldModel);

/// Torch device from a config string ("cpu", "cuda", "cuda:1"); throws ConfigError if the build
/// has no CUDA or the string is malformed.
torch::Device parseDevice(const std::string& s);

}  // namespace drs::learn
