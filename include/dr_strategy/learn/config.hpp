#pragma once
// Configuration of the learning code, read from the presets in config/ (paper, cpu, tiny).
// Torch-free so that tools and nodes can read and print configs cheaply.
#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

#include "dr_strategy/core/yaml_util.hpp"

namespace drs::learn {

/// Convolutional image encoder: convs of the given kernels, stride 2, no padding, ELU,
/// channels depth * 2^i.
struct EncoderConfig {
  int depth = 48;                        ///< channels of the first conv
  std::vector<int> kernels{4, 4, 4, 4};  ///< one kernel size per conv
  /// Frames per encoder input: 1, each frame alone (the paper); 2, the frame beside the one
  /// before it (6 channels; a sequence's first frame beside itself), so that the encoder sees how
  /// the view moved. A world-model switch (drs train-wm, drs fidelity): the agent refuses it.
  int frames = 1;
};

/// Image decoder: linear feat -> (32 * depth) x 1 x 1, then stride-2 upsampling layers of the
/// given kernels with channels depth * 2^(n-i-2), the last one giving 3 channels.
struct DecoderConfig {
  int depth = 48;                        ///< channels of the second-to-last layer
  std::vector<int> kernels{5, 5, 6, 6};  ///< transposed-conv kernel per layer
  /// "conv_transpose" (the paper's layers) or "subpixel": each layer as a 3x3 conv to 4x the
  /// channels + pixel shuffle, cropped to the transposed conv's size. The sub-pixel layer spans
  /// exactly the functions of a kernel-6 stride-2 transposed conv and runs on oneDNN.
  std::string kind = "conv_transpose";
  /// The first layer (a 1x1 input grown to kernels[0] x kernels[0]) as one linear map from the
  /// feature. The paper's dense projection (to 32 * depth channels) and its first transposed
  /// conv have no activation between them, so they are one linear map too: this computes the
  /// same kind of function without the projection and without the first conv's multiplications
  /// of padding zeros.
  bool linear_start = false;
  /// Output channels of every layer but the last (which gives 3); empty: depth << (n - i - 2).
  std::vector<int> channels;
  /// Output channels of layer i of n.
  int layerChannels(int i, int n) const {
    if (i == n - 1) return 3;
    return channels.empty() ? depth << (n - i - 2) : channels[static_cast<std::size_t>(i)];
  }
};

/// Recurrent state-space model with discrete latents (or Gaussian ones, `discrete` false).
struct RssmConfig {
  int deter = 200;            ///< GRU state size
  int hidden = 200;           ///< hidden layer size of the transition and representation nets
  int stoch = 32;             ///< stochastic variables: categorical, or Gaussian with `discrete` false
  int classes = 32;           ///< classes per categorical variable (unused by Gaussian latents)
  double update_bias = -1.0;  ///< added to the GRU update gate before the sigmoid
  /// true: categorical latents with straight-through samples (DreamerV2, the paper); false:
  /// diagonal Gaussian latents with reparameterised samples, std = softplus + 0.1 (DreamerV1).
  bool discrete = true;
  /// Values per variable in a state's stochastic part ([..., S, stochPer()]) and in its
  /// distribution parameters ([..., S, paramsPer()]: logits, or mean and raw std).
  int stochPer() const { return discrete ? classes : 1; }
  int paramsPer() const { return discrete ? classes : 2; }
  /// Size of the stochastic part of the feature.
  int stochDim() const { return stoch * stochPer(); }
};

/// Multi-layer perceptron with ELU.
struct MlpConfig {
  int layers = 4;   ///< hidden layers
  int units = 400;  ///< units per hidden layer
};

/// KL balancing and free nats (DreamerV2).
struct KlConfig {
  double free = 1.0;     ///< free nats
  double balance = 0.8;  ///< weight of the prior-training term KL(sg(post) || prior)
  double scale = 1.0;    ///< scale of the KL loss
  bool free_avg = true;  ///< apply free nats to the batch mean (true) or per element (false)
  /// Latent overshooting (PlaNet; 1: none, as the paper): the prior rolled d = 2..overshoot steps
  /// from each posterior state under the recorded actions also learns to predict the posterior d
  /// steps later, so the state must carry what decides where several actions lead (the heading).
  int overshoot = 1;
  double overshoot_scale = 1.0;  ///< weight of the mean overshooting KL (no free nats)
};

/// Adam with global-norm clipping and decoupled weight decay (param *= 1 - wd, per update).
struct OptimConfig {
  double lr = 3e-4;   ///< learning rate
  double eps = 1e-5;  ///< Adam epsilon
  double clip = 100;  ///< global gradient-norm clip (0 = none)
  double wd = 1e-6;   ///< weight decay factor per update
};

/// World model: encoder, RSSM, image decoder, embedding head, loss and optimizer.
struct WorldModelConfig {
  int image_size = 64;              ///< frames are image_size x image_size x 3
  int action_dim = 0;               ///< set from the data or the env (not in the preset)
  EncoderConfig encoder;            ///< image encoder
  DecoderConfig decoder;            ///< image decoder
  RssmConfig rssm;                  ///< latent dynamics
  MlpConfig embed_head;             ///< feat -> encoder embedding predictor
  bool embed_head_grad = false;     ///< let the embedding head's loss shape the state
  KlConfig kl;                      ///< KL loss
  double image_scale = 1.0;         ///< image loss scale
  double embed_scale = 1.0;         ///< embedding-head loss scale
  /// Scale of a second image loss decoded from the one-step prior (0: none, as the paper): the
  /// state before frame t must then predict frame t, not only carry what the frame shows.
  double prior_image_scale = 0.0;
  /// Scale of the embedding head's loss on the one-step prior (0: none, as the paper): the state
  /// before frame t, through the dynamics alone, must predict the encoder's embedding of frame t,
  /// which places the agent far more precisely than the drawn frames (docs/experiments.md).
  double prior_embed_scale = 0.0;
  /// Scale of an inverse-dynamics loss (0: none, as the paper): a head reads the action between
  /// two successive posterior states (all of state t-1, the stochastic part of state t), which
  /// asks the state for the heading (a move's sign shows only against it) and for what the
  /// actions change.
  double inverse_scale = 0.0;
  /// The robot's heading (cos, sin of the odometry's yaw) as a second observation beside the
  /// image (false: images only, as the paper): it goes into the posterior beside the image's
  /// embedding and is decoded from the state (loss compass_scale), as DreamerV3 encodes and
  /// decodes every vector observation. The paper's top-down view never shows the heading; a
  /// robot's odometry always has it. Steps without a known yaw (NaN) go in as zeros, unscored.
  bool compass = false;
  double compass_scale = 10.0;  ///< the compass head's loss scale (if compass; at 1 the image loss drowns it)
  /// Share of training sequences whose compass goes into the posterior as zeros (unknown) for
  /// the whole sequence (0: none). A goal image comes without a heading: this teaches the
  /// posterior that case, which it otherwise never sees. The head is still scored on them.
  double compass_dropout = 0.0;
  OptimConfig opt;                  ///< model optimizer
  int batch = 50;                   ///< sequences per batch
  int length = 50;                  ///< steps per sequence

  /// Side of the encoder's last feature map (throws ConfigError if the image is too small).
  int encoderOutSide() const;
  /// Size of the encoder embedding (channels x side^2 of the last conv).
  int embedDim() const;
  /// Size of the model state feature: the stochastic part (stoch * classes) + deter.
  int featDim() const { return rssm.stochDim() + rssm.deter; }
  /// Size of what the posterior reads beside the deterministic state: the embedding, and the
  /// compass's two numbers if on.
  int postInputDim() const { return embedDim() + (compass ? 2 : 0); }
  /// Side of the decoder output; must equal image_size (checked by validate()).
  int decoderOutSide() const;
  /// Throws ConfigError naming the field if sizes are inconsistent (e.g. decoder output size).
  void validate(const std::string& where) const;
};

/// Replay settings of a run.
struct ReplayPreset {
  std::uint64_t capacity = 1000000;  ///< steps in memory
  std::uint64_t chunk = 1000;        ///< steps per chunk file
};

/// World-model training loop settings (drs train-wm).
struct TrainWmConfig {
  int log_every = 10;          ///< updates between progress lines (also time-limited)
  int checkpoint_every = 500;  ///< updates between checkpoints
  int eval_sequences = 16;     ///< held-out sequences for open-loop evaluation
  int eval_context = 5;        ///< observed frames before the open-loop prediction
  int eval_horizon = 15;       ///< predicted frames
  double holdout = 0.1;        ///< fraction of the data (the newest) held out for evaluation
  int fidelity_every = 0;      ///< updates between fidelity measurements into RUN/fidelity.jsonl (0: none)
};

/// A whole preset: process settings plus per-module sections. `root` keeps the merged YAML so
/// that later modules (agent:) read their own sections from the same file.
struct RunConfig {
  std::string name;           ///< preset name or file
  std::string device = "cpu"; ///< torch device: "cpu" or "cuda[:n]"
  int threads = 2;            ///< torch intra-op threads
  std::uint64_t seed = 0;     ///< seed of torch and of replay sampling
  WorldModelConfig world_model;
  ReplayPreset replay;
  TrainWmConfig train_wm;
  YAML::Node root;            ///< the merged document (overrides applied)
};

/// Path of a preset: an existing file as is, else config/<name>.yaml of the package.
/// Throws ConfigError listing the known presets if neither exists.
std::string resolvePresetPath(const std::string& name_or_path);
/// Loads a preset and applies overrides "a.b.c=value" (value parsed as YAML); unknown fields
/// and bad values throw ConfigError naming the file, field and value. Fields of `defaults` (a
/// tree of the same shape) that the file lacks are added before the overrides, so that a run
/// stored before a field existed can still override it (pass the values a missing field takes).
RunConfig loadRunConfig(const std::string& name_or_path, const std::vector<std::string>& overrides = {},
                        const YAML::Node& defaults = YAML::Node());
/// Moves fields renamed since older runs were stored to their new place in `root` (a whole run
/// config; today only agent.train.replay_chunk -> replay.chunk), one warning line per moved field
/// and file on `log` (null: quiet), once per process. Throws ConfigError naming `where` if the old and the new field are both
/// present and disagree. loadRunConfig applies it before defaults and overrides.
void moveRenamedFields(YAML::Node root, const std::string& where, std::ostream* log);
/// Parses the world_model section; unknown fields throw.
WorldModelConfig parseWorldModel(const core::YamlField& node);
/// The world_model section as YAML (every field, including action_dim).
YAML::Node toYaml(const WorldModelConfig& c);
/// The merged document as text, with world_model replaced by `c` (for runs and checkpoints).
std::string dumpRunConfig(const RunConfig& c);
/// Architecture fields that differ, as "world_model.rssm.deter: 200 vs 64" (empty = compatible).
std::vector<std::string> architectureDiff(const WorldModelConfig& a, const WorldModelConfig& b);

}  // namespace drs::learn
