#pragma once
// The achiever: the goal-conditioned policy and its temporal-distance reward model. It learns in
// imagination towards goals drawn from the replay (the state goal_offset steps later in the same
// sequence when focused, any state of the batch otherwise); the reward is minus the predicted
// temporal distance (or the cosine / deter alternatives of docs/options.md). A new achiever
// variant is a change to this file.
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <random>
#include <string>

#include "dr_strategy/agent/config.hpp"
#include "dr_strategy/agent/imagination.hpp"
#include "dr_strategy/learn/actor_critic.hpp"
#include "dr_strategy/learn/explore.hpp"
#include "dr_strategy/learn/optim.hpp"
#include "dr_strategy/learn/world_model.hpp"

namespace drs::agent {

/// The achiever's actor-critic, the temporal-distance model and its optimizer.
class Achiever {
 public:
  /// `td` is made by the caller, before the policies (the agent's fixed initialisation order);
  /// `spec` the shared actor-critic spec with the achiever's input size.
  Achiever(const AgentConfig& cfg, learn::ActorCriticSpec spec, learn::TemporalDistance td, torch::Device device);
  /// True if the goal input is the goal's deter (achiever.condition: deter), else its embedding.
  bool deterGoals() const { return cfg_.condition == "deter"; }
  /// True if a goal's embedding is the embedding head's prediction from its posterior state
  /// (achiever.goal_embed: predicted), else the encoder's embedding of its image.
  bool predictedGoals() const { return cfg_.goal_embed == "predicted"; }
  /// One actor-critic update from `b`'s starts; `model` gives the embedding head. Draws from a
  /// generator seeded with `seed`. Keeps the imagined embeddings for learnTemporalDistance().
  /// Metrics "achiever/...".
  std::map<std::string, double> learn(const ImagineBatch& b, learn::WorldModelImpl& model, std::uint64_t seed);
  /// One temporal-distance update on the last learn()'s imagined rollouts (and on replay pairs of
  /// `embed` [B, T, E] if achiever.td_replay). Returns the loss.
  double learnTemporalDistance(const torch::Tensor& embed, std::mt19937_64& rng);
  /// Predicted temporal distance (in horizons) from features [1, F] to the goal embedding [1, E].
  double goalDistance(learn::WorldModelImpl& model, const torch::Tensor& feat, const torch::Tensor& goal_embed);
  /// A planner's distance of imagined states [N, H, ...] to its goal: [N, H], with the graph.
  using PlanCost = std::function<torch::Tensor(const learn::RssmState& imagined)>;
  /// L2 distance of the imagined deters to `goal_deter` [1, D].
  static PlanCost deterCost(const torch::Tensor& goal_deter);
  /// L2 from the embedding head's prediction of each imagined state to `goal_embed` [1, E].
  static PlanCost embedCost(learn::WorldModelImpl& model, const torch::Tensor& goal_embed);
  /// achiever.plan_target: the distance to the goal image the achiever's phase plans against:
  /// to `goal_deter` [1, D], or ("embed") of the embedding head's prediction to the encoder's
  /// embedding of the goal image `goal_image_embed` [1, E].
  /// "near_embed": the latter when `image_distance` (the current frame's embedding to the goal
  /// image's, L2) is below near_embed_distance, else the former.
  PlanCost goalCost(learn::WorldModelImpl& model, const torch::Tensor& goal_deter,
                    const torch::Tensor& goal_image_embed, double image_distance) const;
  /// planner "cem": the first action [1, A] of the action sequence (goal_offset steps) whose
  /// imagined states from `now` stay nearest the goal by `cost` on average, found by the
  /// cross-entropy method (AchieverConfig::planner).
  /// planner "gradient": the same search by gradient descent on the actions through the model.
  torch::Tensor plan(learn::RssmImpl& rssm, const learn::RssmState& now, const PlanCost& cost) {
    return plan(rssm, now, cost, cfg_.planner);
  }
  /// The same with the search `planner` ("cem" or "gradient"), for agent.route's hops.
  torch::Tensor plan(learn::RssmImpl& rssm, const learn::RssmState& now, const PlanCost& cost,
                     const std::string& planner);
  bool plans() const { return cfg_.planner != "policy"; }
  /// Forgets the last plan (achiever.plan_warm): a new goal or exploration begins.
  void forgetPlan() { warm_ = torch::Tensor(); }
  /// Action [1, A] from features [1, F] towards the goal input `goal` [1, C].
  torch::Tensor act(const torch::Tensor& feat, const torch::Tensor& goal, bool sample = true) {
    return ac_.act(torch::cat({feat, goal}, -1), sample);
  }
  /// The temporal-distance model (frozen while the policies learn).
  learn::TemporalDistanceImpl* temporalDistance() { return td_.get(); }
  /// Adds the temporal-distance model, its optimizer and the actor-critic to a checkpoint.
  void save(learn::CheckpointWriter& w) const;
  /// Restores what save() wrote.
  void load(learn::CheckpointReader& r);

 private:
  torch::Tensor cemPlan(learn::RssmImpl& rssm, const learn::RssmState& now, const PlanCost& cost);
  torch::Tensor gradientPlan(learn::RssmImpl& rssm, const learn::RssmState& now, const PlanCost& cost);
  /// The gradient planner's search from each of `starts` [n, ...] at once (plan_candidates / 4
  /// sequences each; `cost` sees the n x candidates rollouts, start-major): per start the best
  /// sequence's actions [n, H, A], its mode-imagined states [n, H, ...] (state h follows action h)
  /// and its cost [n]. `warm` [H, A] (or undefined): the sequences start around it.
  struct Plans {
    torch::Tensor actions;
    learn::RssmState states;
    torch::Tensor cost;
  };
  Plans gradientPlans(learn::RssmImpl& rssm, const learn::RssmState& starts, const PlanCost& cost,
                      const torch::Tensor& warm);
  /// Planner distillation (achiever.distill): the gradient planner's plans from the first
  /// distill_starts imagination starts to their goals' deters; minus the actor's mean
  /// log-likelihood of each plan's actions in the states the plan passes through, goal `cond`.
  torch::Tensor distillLoss(const ImagineBatch& b, const torch::Tensor& goal_deter, const torch::Tensor& cond,
                            std::map<std::string, double>& m);
  /// Hindsight behaviour cloning (achiever.replay_bc): minus the mean log-likelihood of the
  /// replay's actions towards the states they reached 1..goal_offset steps later.
  torch::Tensor replayCloningLoss(const ImagineBatch& b, learn::WorldModelImpl& model);
  /// The goal embeddings [k, E] of the batch's flattened states `idx` (achiever.goal_embed).
  torch::Tensor goalEmbeddings(const ImagineBatch& b, learn::WorldModelImpl& model, const torch::Tensor& idx);

  AchieverConfig cfg_;
  torch::Device device_;
  learn::TemporalDistance td_;
  std::unique_ptr<learn::ModelOptimizer> td_opt_;
  learn::ActorCritic ac_;
  torch::Tensor imagined_;  // [H + 1, n, E] embeddings of the last learn()'s rollouts
  torch::Tensor warm_;      // [H, A] the last plan (achiever.plan_warm), undefined: none
  /// The last plan shifted one step, its last action repeated ([H, A]; undefined: none or off).
  torch::Tensor warmStart() const;
};

}  // namespace drs::agent
