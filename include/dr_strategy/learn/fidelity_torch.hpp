#pragma once
// measureFidelity(): the torch half of learn/fidelity.hpp.
#include <functional>
#include <memory>

#include "dr_strategy/learn/fidelity.hpp"
#include "dr_strategy/learn/world_model.hpp"

namespace drs::learn {

/// A pose probe over latents `keys` [N, D] with ground truth `poses` [N, 3] (x, y, yaw). k-NN:
/// the mean position and circular-mean heading of the k nearest keys (L2). MLP (fit() called):
/// a regressor of (x, y, cos yaw, sin yaw) on standardised latents.
struct PoseProbe {
  torch::Tensor keys;   ///< [N, D]
  torch::Tensor poses;  ///< [N, 3] x, y, yaw
  int k = 5;            ///< neighbours (k-NN)
  /// Fits the MLP (2 x 256 ELU, Adam, `steps` batches of 256) and predicts with it from then
  /// on. torch's default generator is left as it was, so a training run's draws do not change.
  void fit(int steps = 1500, std::uint64_t seed = 0);
  /// Queries [M, D] -> poses [M, 3].
  torch::Tensor predict(const torch::Tensor& queries) const;

 private:
  std::shared_ptr<torch::nn::Module> holder_;  ///< the fitted MLP (empty: k-NN)
  std::function<torch::Tensor(const torch::Tensor&)> mlp_;
};

/// Fills r.floor_pos / floor_yaw_deg (the probe on `start`) and the pose columns of every row of
/// r (row.k in [1, K]): `start` [B, D] latents at the context's last step, `imagined` [B, K, D]
/// the latents k = 1..K steps later, `truth` [B, context + K, 3]. Rows whose truth is unknown
/// (NaN) are left out of the means.
void scorePoses(const PoseProbe& probe, const torch::Tensor& start, const torch::Tensor& imagined,
                const torch::Tensor& truth, int context, FidelityResult& r);

/// Measures `model` on held-out windows of `held` with a probe fitted on posterior latents of
/// `probe` (both ranges need ground truth for the pose columns; without it only image errors
/// are reported). No gradients; the model's mode is left as it was. Throws InvalidInput if
/// `held` has no window of C + max k steps.
FidelityResult measureFidelity(WorldModelImpl& model, const ReplayRange& probe, const ReplayRange& held,
                               const FidelitySpec& spec);

}  // namespace drs::learn
