#pragma once
// How faithfully a world model imagines, in world units: after C observed steps it imagines k
// steps under the recorded actions; a probe fitted on posterior latents of training data with
// their ground-truth poses (an MLP regressor, or k nearest neighbours) reads a pose off each
// imagined latent.
// Torch-free: the types, the report and the plot; measureFidelity() is in fidelity_torch.hpp.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "dr_strategy/core/replay.hpp"
#include "dr_strategy/core/types.hpp"

namespace drs::learn {

/// What to measure.
struct FidelitySpec {
  int context = 5;                         ///< observed steps before imagining (C)
  std::vector<int> horizons{1, 3, 5, 10, 15};  ///< imagined steps k reported (max = rollout length)
  int sequences = 64;                      ///< held-out sequences, spread evenly over the held range
  /// Posterior latents the probe holds (from the probe range). The k-NN probe needs density: on
  /// four_rooms' raw frames it reads 0.65 units from 20,000 states and 0.14 from 80,000.
  int probe_states = 80000;
  int probe_k = 5;                         ///< neighbours averaged by the k-NN probe
  /// "knn" (the mean pose of the probe_k nearest latents) or "mlp" (a small regressor fitted
  /// for probe_steps: at 1,500 it underfits, 1.56 units on four_rooms' raw frames, so it is not
  /// the default; it is the probe for views that turn with the agent, where one place has as many
  /// looks as headings and no k-NN over 80,000 states is dense enough: 2.36 on four_rooms_ego's
  /// raw frames)
  std::string probe = "knn";
  int probe_steps = 1500;                  ///< Adam steps (batch 256) fitting the MLP probe
  /// "deter" (the GRU state), "feat" (stoch ++ deter) or "embed" (the encoder's embedding of a
  /// frame, before the latent: k = 0 reads the last observed frame, k > 0 the imagined frames
  /// encoded again; it shows whether the encoder or the latent loses the pose) or "pixels" (the
  /// frames themselves: the floor that a perfect encoder would reach through this probe)
  std::string probe_input = "deter";
  bool sample = false;                     ///< sample the prior while imagining (false: its mode)
  /// Zero-action steps a frame is fed alone to form a goal's latent, as the agent encodes a goal
  /// image (agent.strategy.goal_warmup), for goal_pos.
  int goal_warmup = 3;
  int goal_headings = 0;                   ///< and the headings it tries (agent.strategy.goal_headings)
  int strip_sequences = 4;                 ///< sequences drawn in the frame strip
  std::uint64_t seed = 0;                  ///< picks the probe's sequences
};

/// Steps [begin, end) of a replay buffer.
struct ReplayRange {
  const core::ReplayBuffer* buffer = nullptr;
  std::uint64_t begin = 0, end = 0;
};

/// One imagined horizon k.
struct FidelityRow {
  int k = 0;
  double mse_model = 0;      ///< image MSE of the imagined frame (pixels in [0, 1])
  double mse_copy = 0;       ///< image MSE of copying the last context frame
  double pos_error = 0;      ///< mean L2 (x, y) of the probe's pose of the imagined latent (world units)
  double yaw_error_deg = 0;  ///< mean absolute heading error of it, degrees
  double true_move = 0;      ///< mean L2 between the true poses at the context's end and k steps later
  double share = 0;          ///< 1 - pos_error / true_move: the share of the true displacement reproduced
};

/// The measurement.
struct FidelityResult {
  int sequences = 0;          ///< held-out sequences used
  int probe_states = 0;       ///< latents the probe holds (0: no ground truth, pose columns unset)
  bool has_pose = false;      ///< the data kept ground-truth poses
  double floor_pos = 0;       ///< k = 0: the probe's error on the posterior latents (its floor)
  double floor_yaw_deg = 0;   ///< same for the heading
  /// The probe's error on the latent of the last context frame fed alone as a goal image is
  /// (from the initial state, goal_warmup zero-action steps, the heading unknown): how well a goal's
  /// latent, from which the agent picks the goal's landmark, places the goal. Latent probes only.
  double goal_pos = 0;
  /// k = 0 for the frames: image MSE of the posterior's reconstruction of the last context frame
  /// (how sharply the model draws what it has just seen; the imagined rows cannot beat it)
  double recon_mse = 0;
  std::vector<FidelityRow> rows;
  std::vector<core::Image> strip;   ///< per strip sequence two rows (true, model) of strip_cols frames
  int strip_cols = 0;         ///< C + max k
};

/// Held-out sequence starts: `n` evenly spread starts of `length`-step windows in [begin, end)
/// that hold no episode start after their first step. Fewer if the range is short.
std::vector<std::uint64_t> fidelityStarts(const ReplayRange& held, int length, int n);

/// The table as text (one line per k, k = 0 the probe floor).
std::string fidelityTable(const FidelityResult& r);
/// The result as a JSON object (rows, floor, counts).
std::string fidelityJson(const FidelityResult& r, const std::map<std::string, std::string>& info = {});
/// Error against k for each measure, with the frame strip below.
core::Image fidelityPlot(const FidelityResult& r, const std::string& title);
/// Adds "fidelity/pos_k<k>", "fidelity/share_k<k>", "fidelity/mse_k<k>", "fidelity/copy_k<k>"
/// for the given ks (those measured), "fidelity/floor" and "fidelity/goal" to `m`.
void addFidelityMetrics(const FidelityResult& r, const std::vector<int>& ks, std::map<std::string, double>& m);

}  // namespace drs::learn
