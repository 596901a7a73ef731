#pragma once
// measureFidelity(): the torch half of learn/fidelity.hpp.
#include "dr_strategy/learn/fidelity.hpp"
#include "dr_strategy/learn/world_model.hpp"

namespace drs::learn {

/// A k-nearest-neighbour pose probe: the mean position and circular-mean heading of the k
/// latents nearest (L2) to a query, among `keys` [N, D] with ground truth `poses` [N, 3].
struct PoseProbe {
  torch::Tensor keys;   ///< [N, D]
  torch::Tensor poses;  ///< [N, 3] x, y, yaw
  int k = 5;            ///< neighbours
  /// Queries [M, D] -> poses [M, 3].
  torch::Tensor predict(const torch::Tensor& queries) const;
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
