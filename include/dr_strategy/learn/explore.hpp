#pragma once
// Intrinsic-reward models: the Plan2Explore disagreement ensemble (explorer) and the
// temporal-distance predictor (achiever), reference.md.
//
// Shapes: N = states, F = feature, A = action, E = embedding, M = ensemble members.
#include <random>

#include <torch/torch.h>

#include "dr_strategy/learn/layers.hpp"

namespace drs::learn {

/// M members, each Linear(F + A -> H) -> ReLU -> Linear(H -> E), evaluated together with
/// batched matrix products.
class EnsembleImpl : public torch::nn::Module {
 public:
  EnsembleImpl(int members, int in, int hidden, int out);
  /// x [N, in] -> predictions [M, N, out]
  torch::Tensor forward(const torch::Tensor& x);
  /// Mean over members of the MSE to target [N, out].
  torch::Tensor loss(const torch::Tensor& x, const torch::Tensor& target);
  /// Disagreement: variance across members, mean over dims: x [..., in] -> [...]. With the
  /// members frozen (or no grad) on CPU in float, a written-out forward and input gradient.
  torch::Tensor disagreement(const torch::Tensor& x);

  torch::Tensor w1, b1, w2, b2;
  bool fused = true;  ///< false: always autograd's formula (the reference of the tests)
};
TORCH_MODULE(Ensemble);

/// Predicts the temporal distance between two embeddings: MLP(2E -> 1).
class TemporalDistanceImpl : public torch::nn::Module {
 public:
  TemporalDistanceImpl(int embed, int layers, int units);
  /// a [..., E], b [..., E] -> [...] predicted (steps from a to b) / horizon.
  torch::Tensor forward(const torch::Tensor& a, const torch::Tensor& b);
  Mlp net{nullptr};
};
TORCH_MODULE(TemporalDistance);

/// Training pairs for the temporal-distance predictor from trajectories [H + 1, N, E]:
/// `positives` pairs (i <= j, same trajectory) labelled (j - i) / H and `negatives` pairs from
/// different trajectories labelled (H + 1) / H. Returns {a [P, E], b [P, E], label [P]}.
struct TdPairs {
  torch::Tensor a, b, label;
};
TdPairs temporalDistancePairs(const torch::Tensor& traj, int positives, int negatives, std::mt19937_64& rng);
/// The same from real sequences [B, T, E] (batch-major, as replay gives them): `positives` pairs
/// (t, t + k) of one sequence with k uniform in 0..min(horizon, T - 1 - t), labelled k / horizon,
/// and `negatives` pairs from different sequences labelled (horizon + 1) / horizon.
TdPairs sequenceTdPairs(const torch::Tensor& seq, int horizon, int positives, int negatives, std::mt19937_64& rng);

/// Particle-based novelty of the highway reward: each point's mean distance to its k nearest
/// other points, minus 1e-4, clipped at 0. points [M, D] -> [M].
/// rows > 0 and < M: the distance matrix is taken `rows` rows at a time without gradients, only
/// to find each point's neighbours; their distances and the gradient to the points are then
/// written out over the M k pairs (float CPU points; otherwise the neighbours' distances are
/// computed again with autograd). Memory about rows x M + M k instead of several M x M matrices, no
/// M x M backward. The same neighbours, values and gradients up to float rounding.
torch::Tensor particleReward(const torch::Tensor& points, int k, int64_t rows = 0);

/// The element `offset` steps later in the same sequence, wrapping around (a circular shift
/// along dim 1): x [B, T, ...] -> [B, T, ...] with out[b, t] = x[b, (t + offset) mod T].
torch::Tensor shiftTime(const torch::Tensor& x, int offset);

}  // namespace drs::learn
