#pragma once
// Configuration of the Dr. Strategy agent and its baselines: the `agent:` section of a preset.
// Torch-free. Defaults are the paper's / the official code's numbers (reference.md).
#include <string>

#include "dr_strategy/core/yaml_util.hpp"
#include "dr_strategy/learn/config.hpp"

namespace drs::agent {

/// Actor-critic shared by the highway, explorer and achiever policies (DreamerV2 style).
struct ActorCriticConfig {
  int layers = 4;             ///< hidden layers of actor and critic
  int units = 400;            ///< units per hidden layer
  double min_std = 0.1;       ///< the action distribution's minimum std
  std::string dist = "clipped";  ///< clipped | truncated Normal actions (learn::ActorCriticSpec::dist)
  double entropy = 1e-4;      ///< actor entropy bonus
  double mean_bound = 0;      ///< > 0: penalise pre-tanh means beyond it (learn::ActorCriticSpec)
  bool value_grad = true;     ///< actor gradient through the critic's values too (learn::ActorCriticSpec)
  int slow_every = 100;       ///< updates between slow-critic copies
  /// With threads >= 2 on the CPU, the explorer learns on a second thread while the highway and
  /// the achiever learn on the first. Their memory peaks then add up: the paper's sizes need
  /// more than 24 GB side by side (false: one after the other).
  bool side_by_side = true;
  learn::OptimConfig actor_opt{8e-5, 1e-5, 100, 1e-6};
  learn::OptimConfig critic_opt{8e-5, 1e-5, 100, 1e-6};
};

/// Landmarks: VQ-VAE over the deterministic state with an EMA codebook.
struct LandmarkConfig {
  int codes = 64;             ///< number of landmarks N
  int code_dim = 16;          ///< code dimension
  int layers = 4;             ///< encoder/decoder hidden layers (LayerNorm + ELU)
  int units = 400;
  double decay = 0.99;        ///< EMA decay of the codebook
  double eps = 1e-5;          ///< Laplace smoothing of the EMA cluster sizes
  double commit = 1e-4;       ///< commitment loss weight
  int resample_every = 200;   ///< updates between resampling unused codes
  learn::OptimConfig opt{8e-5, 1e-5, 100, 1e-6};
};

/// Imagination shared by the three policies.
struct ImagineConfig {
  int horizon = 15;
  double discount = 0.99;
  double lambda = 0.95;
  int starts = 0;  ///< replay states imagination starts from (0 = every B x T posterior state)
};

/// Highway policy: reach the decoded landmark.
struct HighwayConfig {
  int target_offset = 15;     ///< target = landmark of the state this many steps later
  int knn = 30;               ///< neighbours of the particle term
  double knn_scale = 1.0;     ///< weight of the particle term
  /// Rows of the particle term's distance matrix at a time (0: the whole matrix); more imagined
  /// states than this are blocked (learn::particleReward: same numbers, far less memory).
  int knn_block = 4096;
};

/// Explorer: Plan2Explore disagreement of an ensemble predicting the next embedding.
struct ExplorerConfig {
  int members = 5;
  int hidden = 0;             ///< hidden units per member (0 = embedding size, as the paper)
  int landmark_starts = 0;    ///< landmarks imagination starts from per update (0 = all, as the paper)
  learn::OptimConfig opt{3e-4, 1e-5, 100, 1e-6};
};

/// Achiever: goal-embedding conditioned, temporal-distance reward.
struct AchieverConfig {
  int goal_offset = 15;       ///< focused sampling: goal = embedding this many steps later
  bool focused = true;        ///< false: goals drawn at random from the batch (LEXA)
  int td_layers = 4, td_units = 400;
  int positives = 256, negatives = 25;
  /// Reward: "temporal_distance" (the paper: -predicted steps to the goal), "cosine" (LEXA's
  /// alternative: cosine similarity of the predicted embedding and the goal embedding) or
  /// "deter" (-L2 distance of the imagined deter to the goal's posterior deter in replay, the
  /// highway's reach reward; the actor is still conditioned on the goal embedding only).
  std::string reward = "temporal_distance";
  /// Also train the temporal-distance model on replay pairs (real embeddings up to goal_offset
  /// steps apart, labelled by their offset), not only on the achiever's imagined rollouts.
  bool td_replay = false;
  /// false: fit the temporal distance on those replay pairs only, not on the achiever's imagined
  /// rollouts (needs td_replay): a reward whose scale is that of the recorded motion and does not
  /// drift with the achiever's own trajectories. true: the paper.
  bool td_imagined = true;
  /// The achiever's goal input: "embed" (the paper: the goal image's encoder embedding) or
  /// "deter" (the goal's deter: in training its replay posterior, at test time the G-landmark
  /// deter that picks the goal's landmark).
  std::string condition = "embed";
  /// A goal's embedding, in the reward and as the actor's input: "encoder" (the paper: the
  /// encoder's embedding of its image) or "predicted" (the embedding head's prediction from its
  /// posterior state: the kind of vector the temporal distance is trained on, imagined states'
  /// embedding-head predictions).
  std::string goal_embed = "encoder";
  /// false: the achiever alone learns through its rewards only (actor_critic.value_grad for all).
  bool value_grad = true;
  /// Share of REINFORCE in the achiever's actor gradient (learn::ActorCriticSpec::reinforce):
  /// 0 = through the dynamics only (the paper), 1 = REINFORCE only.
  double reinforce = 0;
  /// Weight of hindsight behaviour cloning on real replay (0: off, the paper). The actor also
  /// maximises the likelihood of the replay's action taken in state t with, as its goal, the
  /// state k steps later in the same sequence (k uniform in 1..goal_offset): what the recorded
  /// actions did reach, learned without imagination. Only where the action changes (a decision;
  /// a held action would be cloned from the state's memory of its last action).
  double replay_bc = 0;
  /// Weight of planner distillation (0: off, the paper). The actor also maximises the
  /// likelihood of the gradient planner's actions (plan_candidates, plan_iters, plan_lr): each
  /// update plans from distill_starts of the imagination starts to their goals' deters, all at
  /// once, and the actor fits each plan's actions in the states the plan passes through, with the
  /// same goal input. A policy that acts as the planner would, at a policy's speed.
  double distill = 0;
  int distill_starts = 8;
  /// How the achiever acts: "policy" (the paper: its actor) or "cem" (a yardstick, not the paper:
  /// at every step the cross-entropy method searches plan_candidates action sequences of
  /// goal_offset steps in the frozen model's imagination for the one whose deters stay nearest
  /// the goal's latent deter (4 rounds, the best 8 refit a Gaussian) and takes its first action.
  /// It needs no learning: what a perfect optimiser of the deter distance gets from this model).
  /// "gradient": the same search by Adam on plan_candidates / 4 action sequences through the
  /// model's mode imagination (8 steps).
  std::string planner = "policy";
  /// The achiever's imagination draws each step's stochastic state (true, the paper) or takes
  /// its mode (false: a deterministic rollout, as the planners search; the straight-through
  /// gradient is then the softmax's at the mode).
  bool imagine_sample = true;
  int plan_candidates = 64;
  /// gradient: Adam steps per search and their learning rate (on the pre-tanh actions).
  int plan_iters = 8;
  double plan_lr = 0.3;
  /// The planners start from their last plan, shifted one step (its last action repeated), as
  /// model-predictive control warm-starts (false: every step's search starts afresh). gradient:
  /// its sequences start around it (the same noise added); cem: its first mean. Forgotten at every new goal.
  bool plan_warm = false;
  /// What the planners bring near the goal in the achiever's phase: "deter", the goal image's
  /// latent deter (its posterior after goal_warmup steps, as the G-landmark), or "embed": the
  /// encoder's embedding of the goal image, against the embedding head's prediction from each
  /// imagined state (the space that places the robot most precisely; the goal's latent is not
  /// used). "near_embed": "deter" while the current frame's encoder embedding is at least
  /// near_embed_distance (L2) from the goal image's, "embed" below it: the deter brings the agent
  /// near without confusing the goal with a look-alike place, the embedding places it within the
  /// last fraction of a unit, where deters hardly differ. The route graph's hops always plan in
  /// deters (its nodes are deters).
  std::string plan_target = "deter";
  double near_embed_distance = 6.0;
  learn::OptimConfig td_opt{3e-4, 1e-5, 100, 1e-6};
};

/// The strategies that drive the agent in the world.
struct StrategyConfig {
  bool strategic_explore = true;  ///< curious landmark -> highway -> explorer (false: explorer only)
  bool strategic_achieve = true;  ///< goal -> landmark -> highway -> achiever (false: achiever only)
  int curious_every = 1000;       ///< T_F: steps between curious-landmark picks
  int highway_steps_train = 100;  ///< T_L while exploring
  int highway_steps_eval = 700;   ///< T_L while achieving a goal
  double arrive_mse = 0.07;       ///< highway arrival: MSE(deter, landmark deter) below this
  int goal_warmup = 3;            ///< zero-action steps fed with the goal image to encode it
  /// With world_model.compass: 0 encodes a goal image with a zero heading (unknown); H > 0 tries
  /// H headings and keeps the one that explains the image best (learn::WorldModelImpl::goalLatent).
  int goal_headings = 0;
  double explore_noise = 0.0;     ///< extra Gaussian action noise while exploring
  /// Recovery while exploring (not the paper; 0: off): after this many consecutive steps whose
  /// camera image did not change, one uniform random action is held for unstick_steps steps, as
  /// a robot's recovery behaviour backs it off an obstacle it is pushing against.
  int unstick = 0;
  int unstick_steps = 10;         ///< steps the recovery's random action is held
};

/// Goal mode's way to the goal's room (docs/options.md; a departure from the paper, off in every
/// preset): "highway", the learned highway policy to the G-landmark (the paper), or "graph", hop by
/// hop over a RouteGraph of the replay's states (agent/routes.hpp), every hop driven by `planner`
/// towards the next node's centre until the agent is in the goal's node; then the achiever. With
/// `explore`, exploration's highway phase goes to its curious landmark's node the same way.
struct RouteConfig {
  std::string mode = "highway";
  std::string planner = "gradient";  ///< cem | gradient: the achiever's searches (AchieverConfig::planner)
  int nodes = 128;                   ///< k-means centres of the replay's posterior deters
  int sequences = 1024;              ///< replay windows of world_model.length observed to build it
  int min_edge = 2;                  ///< transitions from one node's states to another's that make an edge
  int iters = 20;                    ///< Lloyd rounds after k-means++
  int warmup = 5;                    ///< steps at each window's start left out (the posterior settling)
  bool explore = false;              ///< graph: exploring too (drs train rebuilds it every rebuild_every frames)
  int rebuild_every = 5000;          ///< graph + explore: frames between rebuilds while training
  /// graph: steps of the way with no node nearer the target than before, after which the hop
  /// out of the nearest node reached (the frontier) is dropped for this target and the route
  /// planned again without it (RouteFollower); 0: every edge kept.
  int hop_patience = 0;
  /// graph: where a goal image is placed. "latent": the goal image's latent (its posterior after
  /// strategy.goal_warmup zero-action steps from a blank state, the paper's G-landmark); "replay":
  /// the posterior of the graph's replay state whose frame the encoder embeds nearest the goal
  /// image (place recognition over the robot's own experience); its deter is then the goal's
  /// node and the achiever's planner target; "node": that replay state gives the goal's node only,
  /// the achiever's target stays the goal image's latent.
  std::string goal = "latent";
  /// graph, goal replay | node: how the achiever finishes in the goal's node. "achiever": its
  /// planner straight at the goal (achiever.plan_target). "path": over a graph of the replay
  /// states of the goal's node and of the nodes path_reach hops into it (agent::NodePath: a move
  /// to the next step of a window, or frames embedded within path_link of each other), the planner targets the embedding of the state
  /// path_lookahead states ahead of the one that looks most like the current frame, until that
  /// state is the goal's own (then achiever.plan_target's way). A frame that only looks like the
  /// goal image (a look-alike box) is then still some states away.
  std::string finish = "achiever";
  int path_lookahead = 3;
  int path_reach = 1;  ///< path: the states of the nodes up to this many hops into the goal's node too
  double path_link = 3.0;
  int path_patience = 0;  ///< path: steps without getting nearer the goal's state before the frontier's edge is dropped (0: never)
};

/// The learner loop.
struct TrainConfig {
  int seed_frames = 4000;         ///< random-action frames before learning
  /// Steps each seed frame's random action is held (1: a new uniform action every step, as the
  /// paper's prefill; drs collect --repeat R holds them as this does, and walks further).
  int seed_repeat = 1;
  int train_every = 10;           ///< env frames per update of every module
  int eval_every = 0;             ///< frames between evaluations (0 = only at the end)
  int checkpoint_every = 25000;   ///< frames between checkpoints
  double checkpoint_seconds = 60; ///< also checkpoint when this much wall time passed (0: off)
  int eval_trials = 0;            ///< trials per goal (0 = the world's)
  /// Frames between world-model fidelity measurements into metrics.jsonl (0 = none): the newest
  /// replay steps imagined under their actions, poses read by a probe over the rest.
  int fidelity_every = 0;
};

/// The whole agent section.
struct AgentConfig {
  std::string kind = "drstrategy";  ///< drstrategy | lexa | lexa_explore | no_strategic_explore |
                                    ///< no_strategic_achieve | no_focused
  ActorCriticConfig ac;
  ImagineConfig imagine;
  LandmarkConfig landmarks;
  HighwayConfig highway;
  ExplorerConfig explorer;
  AchieverConfig achiever;
  StrategyConfig strategy;
  RouteConfig route;
  TrainConfig train;
};

/// Parses the `agent:` section (every field optional; unknown fields throw ConfigError).
AgentConfig parseAgent(const core::YamlField& node);
/// Applies a baseline or ablation by name (see AgentConfig::kind); throws ConfigError if unknown.
void applyKind(AgentConfig& c, const std::string& kind);
/// The section as YAML, for the saved run config.
YAML::Node toYaml(const AgentConfig& c);
/// The document a run saves as its config.yaml: the merged run config with its seed and the
/// world-model and agent sections as parsed (every field, defaults filled in).
YAML::Node savedConfig(const learn::RunConfig& run, const AgentConfig& c);

}  // namespace drs::agent
