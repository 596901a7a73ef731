#pragma once
// The Dr. Strategy agent (and its baselines, by config): world model, landmarks, highway,
// explorer and achiever, the strategies that drive them, learning and checkpoints.
// Torch-free interface (pimpl), so nodes and tools that use it compile without libtorch headers.
#include <cstdint>
#include <iosfwd>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "dr_strategy/agent/config.hpp"
#include "dr_strategy/core/replay.hpp"
#include "dr_strategy/core/types.hpp"
#include "dr_strategy/learn/config.hpp"
#include "dr_strategy/learn/fidelity.hpp"

namespace drs::agent {

/// Which policy is driving (core's Phase, used by the evaluation report too).
using drs::core::Phase;
using drs::core::phaseName;

/// What the agent is doing, after the last act().
struct ActInfo {
  core::Phase phase = core::Phase::Explorer;
  int landmark = -1;            ///< target landmark of the highway (or the goal's landmark)
  double landmark_mse = 0.0;    ///< MSE(deter, landmark deter) at this step
  int phase_steps = 0;          ///< steps spent in the current phase
  int switch_step = -1;         ///< goal mode: step at which the achiever took over (-1: not yet)
  double goal_distance = 0.0;   ///< goal mode: predicted temporal distance to the goal (in horizons)
  /// goal mode: L2 distance of the current frame's encoder embedding to the goal image's (how
  /// alike the two views are, by the encoder; achiever.plan_target near_embed switches on it).
  double goal_image_distance = 0.0;
  /// route.finish path, in the achiever's phase: states from the frame's nearest state of the
  /// goal's node to the goal's (-1: not following a path).
  int path_hops = -1;
  bool highway_arrived = false; ///< the last highway phase ended by arriving (not by T_L)
  int route_node = -1;          ///< highway over a route graph (agent.route): the node the latent is in (-1: not routed)
  int route_hops = -1;          ///< the same: hops left to the target's node (-1: no route there)
  int goal_node = -1;           ///< goal mode over a route graph: the goal's node (-1: none)
  /// goal mode, agent.route.goal node | replay: the recorded pose of the replay state the goal
  /// image was matched to (none: placed otherwise, or the replay kept no poses).
  std::optional<core::Pose2> goal_place;
  bool recovering = false;      ///< exploring: this act is agent.strategy.unstick's random action
};

/// Metrics of one update of every module: "wm/loss", "highway/return", ...
using Metrics = std::map<std::string, double>;

/// Which modules an update trains.
enum class UpdateScope {
  All,       ///< every module: the paper's update
  Achiever,  ///< the achiever and its temporal distance only, on the world model as it is (frozen)
};

/// The agent. One observation stream at a time (act() keeps its latent state).
///
/// Determinism: construction seeds torch's generator and the agent's RNG from the run seed;
/// the same seed, config, thread count and inputs give the same actions and updates.
class Agent {
 public:
  /// `run` holds the world-model section (action_dim must be set); `cfg` the agent section.
  Agent(const learn::RunConfig& run, const AgentConfig& cfg);
  ~Agent();
  Agent(const Agent&) = delete;
  Agent& operator=(const Agent&) = delete;

  /// One update of every module on one batch sampled from `replay` (world model, landmarks,
  /// ensemble, highway, explorer, temporal distance, achiever), or of the achiever alone
  /// (UpdateScope::Achiever: the batch's posterior is computed without training the world model).
  Metrics update(const core::ReplayBuffer& replay, UpdateScope scope = UpdateScope::All);
  /// Updates done.
  std::int64_t updates() const;
  /// Records the next update with torch's autograd profiler into a chrome trace at `path`.
  void traceNextUpdate(const std::string& path);

  /// Exploration mode: curious landmark -> highway -> explorer (or explorer only, per config).
  void beginExplore();
  /// Goal mode: reach `goal` (rgb8, resized to the model's image size): G-landmark -> highway ->
  /// achiever (or achiever only, per config or `achiever_only`: near-start evaluation). Throws
  /// InvalidInput for an empty image.
  void beginGoal(const core::Image& goal, bool achiever_only = false);
  /// agent.route.mode graph: builds the route graph from `replay` (the world model's posterior
  /// deters of agent.route.sequences windows; its own random numbers, so training is unchanged)
  /// and prints one line on `out`. Needed before beginGoal(); a no-op for the highway.
  void buildRoutes(const core::ReplayBuffer& replay, std::ostream& out);
  /// True if goals need buildRoutes() first.
  bool needsRoutes() const;
  /// Feeds the observation that followed the previous action (`is_first` at a stream start)
  /// and returns the next action. `sample` = false takes the policies' means (evaluation); the
  /// latent state is sampled from the posterior either way. `yaw`: the robot's heading from
  /// odometry (radians), read only by a world model with compass on (NaN: unknown).
  std::vector<float> act(const core::Image& obs, bool is_first, bool sample = true,
                         double yaw = std::numeric_limits<double>::quiet_NaN());
  /// State of the strategy after the last act().
  const ActInfo& info() const;

  /// Curiosity of every landmark (sums to 1), as computed at the last pick (empty before).
  std::vector<double> curiosity() const;
  /// Curiosity of every landmark computed now from the model (for a loaded agent that has not
  /// explored, e.g. when serving); draws from its own generator, so nothing else changes.
  std::vector<double> computeCuriosity();
  /// Decoded images of every landmark (rgb8, the model's image size).
  std::vector<core::Image> landmarkImages();
  /// Landmark index of the current latent state (-1 before the first act()).
  int currentLandmark() const;
  /// Number of landmarks.
  int numLandmarks() const;

  /// Writes every module, optimizer, counter, RNG and the config to `path` atomically.
  void save(const std::string& path) const;
  /// Restores a checkpoint; throws ConfigError if its architecture differs (naming fields).
  /// `keep_random`: keep this agent's own random generators (an actor of a fleet takes the
  /// learner's model but goes on drawing its own landmarks and samples, not the learner's).
  void load(const std::string& path, bool keep_random = false);
  /// Takes the world model's weights from a `drs train-wm` checkpoint or from an agent's (not
  /// its optimizer; every other module stays). Throws DataError if `path` is neither, ConfigError
  /// if its world-model architecture differs from this agent's (naming the fields).
  void loadWorldModel(const std::string& path);
  /// The merged config as YAML text (world model + agent), as saved with checkpoints.
  std::string configText() const;
  /// Image size the model expects.
  int imageSize() const;
  /// Action dimension.
  int actionDim() const;
  /// Agent configuration.
  const AgentConfig& config() const;
  /// How faithfully the world model imagines (learn/fidelity.hpp): held-out windows of `held`,
  /// poses read by a probe over posterior latents of `probe`; goal latents encoded as this agent
  /// encodes goal images (spec's goal_warmup and goal_headings replaced by the strategy's). Changes
  /// no state but torch's.
  learn::FidelityResult fidelity(const learn::ReplayRange& probe, const learn::ReplayRange& held,
                                 learn::FidelitySpec spec);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace drs::agent
