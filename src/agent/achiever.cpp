#include "dr_strategy/agent/achiever.hpp"

#include <optional>

#include "dr_strategy/learn/checkpoint.hpp"
#include "dr_strategy/learn/random.hpp"

namespace drs::agent {

using learn::RssmState;
namespace F = torch::nn::functional;

namespace {
// The shared actor-critic spec with the achiever's own options.
learn::ActorCriticSpec achieverSpec(learn::ActorCriticSpec s, const AchieverConfig& c) {
  s.value_grad = s.value_grad && c.value_grad;
  s.reinforce = c.reinforce;
  return s;
}
}  // namespace

Achiever::Achiever(const AgentConfig& cfg, learn::ActorCriticSpec spec, learn::TemporalDistance td,
                   torch::Device device)
    : cfg_(cfg.achiever),
      device_(device),
      td_(std::move(td)),
      td_opt_(std::make_unique<learn::ModelOptimizer>(td_->parameters(), cfg.achiever.td_opt, "temporal_distance")),
      ac_("achiever", achieverSpec(std::move(spec), cfg.achiever), device) {}

std::map<std::string, double> Achiever::learn(const ImagineBatch& b, learn::WorldModelImpl& model,
                                              std::uint64_t seed) {
  learn::GeneratorScope gen(seed);
  std::map<std::string, double> m;
  const int H = b.horizon;
  const std::int64_t B = b.B, T = b.T, E = b.embed.size(2), n = b.sel.size(0);
  const auto& sel = b.sel;
  torch::Tensor gidx;  // [n] indices into the flattened batch
  if (cfg_.focused)
    gidx = sel.div(T, "floor") * T + (sel.remainder(T) + cfg_.goal_offset).remainder(T);
  else
    gidx = learn::randomIndex(B * T, n, device_);
  auto goals = goalEmbeddings(b, model, gidx);
  auto goal_deter = b.flat.deter.index_select(0, gidx);  // [n, D]
  auto cond = deterGoals() ? goal_deter : goals;          // the actor's and critic's goal input
  // Pure REINFORCE needs no gradient through the imagination.
  std::optional<torch::NoGradGuard> no_grad;
  if (cfg_.reinforce >= 1) no_grad.emplace();
  learn::ActorRecord actor;  // the actor's distribution along the rollout, for the actor loss
  auto traj = b.rssm.imagine(
      b.start, [&](const torch::Tensor& f) { return ac_.act(torch::cat({f, cond}, -1), actor); }, H,
      cfg_.imagine_sample);
  const bool td_reward = cfg_.reward == "temporal_distance";
  torch::Tensor reward, pred;
  // L2 distance of the imagined deters to the goal's deter; progress = how much closer a
  // trajectory ends than it starts.
  auto to_goal = (traj.state.deter - goal_deter.unsqueeze(0)).norm(2, -1);  // [H + 1, n]
  m["achiever/progress"] = (to_goal[0] - to_goal[H]).mean().item<double>();
  m["achiever/goal_distance"] = to_goal[0].mean().item<double>();
  if (cfg_.focused && H == cfg_.goal_offset) {
    // The same measure for the replay's own actions, imagined from the same starts (those
    // whose goal does not wrap round): how far the world model lets a perfect achiever get.
    torch::NoGradGuard ng;
    auto t = sel.remainder(T);
    auto keep = (t + H < T).nonzero().squeeze(1);
    if (keep.numel() > 0) {
      auto rows = sel.index_select(0, keep);
      auto steps = torch::arange(1, H + 1, rows.options());
      auto aidx = (rows.unsqueeze(1) + steps.unsqueeze(0)).reshape({-1});  // [k H]
      auto acts = b.action.reshape({B * T, -1}).index_select(0, aidx).view({rows.size(0), H, -1});
      auto end = b.rssm.imagineActions(selectRows(b.start, keep), acts, true).deter.select(1, H - 1);
      auto g = goal_deter.index_select(0, keep);
      m["achiever/replay_progress"] = (to_goal[0].index_select(0, keep) - (end - g).norm(2, -1)).mean().item<double>();
    }
  }
  if (cfg_.reward == "deter") {
    reward = -to_goal.slice(0, 1, H + 1);
    torch::NoGradGuard ng;  // the embeddings only feed the temporal-distance model
    pred = model.embed_head->forward(traj.feat);
  } else {
    pred = model.embed_head->forward(traj.feat);  // [H + 1, n, E]
    auto later = pred.slice(0, 1, H + 1), goal = goals.unsqueeze(0).expand({H, n, E});
    reward = td_reward ? -td_->forward(later, goal)
                       : F::cosine_similarity(later, goal, F::CosineSimilarityFuncOptions().dim(-1));
    if (td_reward) {
      // Is the reward able to tell? The predicted distance from each start to its own embedding
      // (as goals are given: 0 steps) and to its goal (goal_offset steps when focused), in horizons.
      torch::NoGradGuard ng;
      auto own = goalEmbeddings(b, model, sel);
      m["achiever/td_own"] = td_->forward(pred[0], own).mean().item<double>();
      m["achiever/td_goal"] = td_->forward(pred[0], goals).mean().item<double>();
    }
  }
  auto input = torch::cat({traj.feat, cond.unsqueeze(0).expand({H + 1, n, cond.size(1)})}, -1);
  no_grad.reset();
  torch::Tensor bc;
  if (cfg_.replay_bc > 0) {
    bc = replayCloningLoss(b, model);
    m["achiever/bc_nll"] = bc.item<double>();
    bc = cfg_.replay_bc * bc;
  }
  if (cfg_.distill > 0) {
    auto d = distillLoss(b, goal_deter, cond, m);
    m["achiever/distill_nll"] = d.item<double>();
    bc = bc.defined() ? bc + cfg_.distill * d : cfg_.distill * d;
  }
  // Under pure REINFORCE the rollout ran without gradients: update() runs the actor again.
  for (const auto& [k, v] : ac_.update(input, reward, traj.action, &actor, bc)) m[k] = v;
  imagined_ = pred.detach();
  return m;
}

torch::Tensor Achiever::goalEmbeddings(const ImagineBatch& b, learn::WorldModelImpl& model, const torch::Tensor& idx) {
  if (!predictedGoals()) return b.embed.reshape({b.B * b.T, -1}).index_select(0, idx);
  torch::NoGradGuard ng;
  return model.embed_head->forward(b.rssm.feat(selectRows(b.flat, idx)));
}

torch::Tensor Achiever::replayCloningLoss(const ImagineBatch& b, learn::WorldModelImpl& model) {
  const std::int64_t B = b.B, T = b.T, K = cfg_.goal_offset;
  // Every state t of the batch with a later one in its sequence; the goal k steps later.
  auto rows = torch::arange(B * T, torch::TensorOptions().dtype(torch::kLong).device(device_))
                  .view({B, T}).slice(1, 0, T - 1).reshape({-1});
  // Only decisions: where the next action differs from the one that led to the state. The state
  // knows its own last action, and an action held for several steps (drs collect --repeat) would
  // otherwise be cloned as "keep doing what you did", without a look at the goal.
  auto actions = b.action.reshape({B * T, -1});
  auto changed = (actions.index_select(0, rows + 1) - actions.index_select(0, rows)).abs().amax(-1) > 1e-6;
  rows = rows.index_select(0, changed.nonzero().squeeze(1));
  if (rows.numel() == 0) return torch::zeros({}, actions.options());
  auto room = (T - 1 - rows.remainder(T)).clamp_max(K);  // the most steps ahead within the sequence
  auto k = (torch::rand({rows.size(0)}, torch::TensorOptions().device(device_)) * room.to(torch::kFloat))
               .floor().to(torch::kLong).clamp_max(room - 1) + 1;
  auto goal_rows = rows + k;
  auto feat = b.rssm.feat(selectRows(b.flat, rows)).detach();
  auto goal = deterGoals() ? b.flat.deter.index_select(0, goal_rows) : goalEmbeddings(b, model, goal_rows);
  auto action = actions.index_select(0, rows + 1);  // action t + 1 is taken in state t
  auto [mu, std] = ac_.actor->rawDist(torch::cat({feat, goal.detach()}, -1));
  return -ac_.actor->logProb(torch::tanh(mu), std, action).mean();
}

torch::Tensor Achiever::distillLoss(const ImagineBatch& b, const torch::Tensor& goal_deter, const torch::Tensor& cond,
                                    std::map<std::string, double>& m) {
  const std::int64_t n = std::min<std::int64_t>(cfg_.distill_starts, goal_deter.size(0));
  const int N = std::max(1, cfg_.plan_candidates / 4), H = cfg_.goal_offset;
  const RssmState starts{b.start.logits.slice(0, 0, n).detach(), b.start.stoch.slice(0, 0, n).detach(),
                         b.start.deter.slice(0, 0, n).detach()};
  const auto goal_in = cond.slice(0, 0, n).detach();
  const auto target = goal_deter.slice(0, 0, n).detach();
  // The actor's own mean actions from the starts (mode imagination, [n, H, A]) and what they cost:
  // how much the search improves on the actor, and how far its plans lie from what it does.
  torch::Tensor own;
  {
    torch::NoGradGuard ng;
    auto tr = b.rssm.imagine(
        starts, [&](const torch::Tensor& f) { return ac_.act(torch::cat({f, goal_in}, -1), false); }, H, false);
    own = tr.action.slice(0, 1, H + 1).transpose(0, 1).contiguous();
    m["achiever/distill_own_cost"] =
        (tr.state.deter.slice(0, 1, H + 1) - target.unsqueeze(0)).norm(2, -1).mean().item<double>();
  }
  const Plans p = gradientPlans(b.rssm, starts, deterCost(target.repeat_interleave(N, 0)), {});
  m["achiever/distill_cost"] = p.cost.mean().item<double>();
  m["achiever/distill_shift"] = (p.actions - own).abs().mean().item<double>();
  // The states each action is taken in: the start, then the plan's first H - 1.
  auto feat = torch::cat({b.rssm.feat(starts).unsqueeze(1), b.rssm.feat(p.states).slice(1, 0, H - 1)}, 1).detach();
  auto goal = goal_in.unsqueeze(1).expand({n, H, cond.size(1)});
  auto [mu, std] = ac_.actor->rawDist(torch::cat({feat, goal}, -1));
  return -ac_.actor->logProb(torch::tanh(mu), std, p.actions.clamp(-0.999, 0.999)).mean();
}

double Achiever::learnTemporalDistance(const torch::Tensor& embed, std::mt19937_64& rng) {
  torch::Tensor loss = torch::zeros({}, embed.options());
  if (cfg_.td_imagined) {
    learn::TdPairs p = learn::temporalDistancePairs(imagined_, cfg_.positives, cfg_.negatives, rng);
    loss = loss + (td_->forward(p.a, p.b) - p.label).pow(2).mean();
  }
  if (cfg_.td_replay) {
    learn::TdPairs q = learn::sequenceTdPairs(embed, cfg_.goal_offset, cfg_.positives, cfg_.negatives, rng);
    loss = loss + (td_->forward(q.a, q.b) - q.label).pow(2).mean();
  }
  return td_opt_->step(loss).loss;
}

double Achiever::goalDistance(learn::WorldModelImpl& model, const torch::Tensor& feat, const torch::Tensor& goal_embed) {
  return td_->forward(model.embed_head->forward(feat), goal_embed).item<double>();
}

namespace {
// The planners' cost of action sequences [N, H, A] from `now` [1, ...]: the mean over the
// sequence of `cost` on their mode-imagined states. [N], with the graph to the actions.
torch::Tensor sequenceCost(learn::RssmImpl& rssm, const RssmState& now, const torch::Tensor& acts,
                           const Achiever::PlanCost& cost) {
  const std::int64_t N = acts.size(0);
  RssmState start{now.logits.expand({N, -1, -1}), now.stoch.expand({N, -1, -1}), now.deter.expand({N, -1})};
  return cost(rssm.imagineActions(start, acts, /*sample=*/false)).mean(1);
}
}  // namespace

Achiever::PlanCost Achiever::deterCost(const torch::Tensor& goal_deter) {
  return [goal_deter](const RssmState& s) { return (s.deter - goal_deter.unsqueeze(-2)).norm(2, -1); };
}

Achiever::PlanCost Achiever::goalCost(learn::WorldModelImpl& model, const torch::Tensor& goal_deter,
                                      const torch::Tensor& goal_image_embed, double image_distance) const {
  if (cfg_.plan_target == "deter" || (cfg_.plan_target == "near_embed" && image_distance >= cfg_.near_embed_distance))
    return deterCost(goal_deter);
  return embedCost(model, goal_image_embed);
}

Achiever::PlanCost Achiever::embedCost(learn::WorldModelImpl& model, const torch::Tensor& goal_embed) {
  return [&model, goal_embed](const RssmState& s) {
    return (model.embed_head->forward(model.rssm->feat(s)) - goal_embed.unsqueeze(-2)).norm(2, -1);
  };
}

torch::Tensor Achiever::plan(learn::RssmImpl& rssm, const RssmState& now, const PlanCost& cost,
                             const std::string& planner) {
  return planner == "gradient" ? gradientPlan(rssm, now, cost) : cemPlan(rssm, now, cost);
}

torch::Tensor Achiever::gradientPlan(learn::RssmImpl& rssm, const RssmState& now, const PlanCost& cost_of) {
  auto plan = gradientPlans(rssm, now, cost_of, warmStart()).actions[0];
  if (cfg_.plan_warm) warm_ = plan;
  return plan.slice(0, 0, 1);
}

Achiever::Plans Achiever::gradientPlans(learn::RssmImpl& rssm, const RssmState& starts, const PlanCost& cost_of,
                                        const torch::Tensor& warm) {
  // plan_candidates / 4 sequences per start, plan_iters Adam steps on their pre-tanh actions through
  // the model's mode imagination (the straight-through categorical, as the actor's gradient sees
  // it): about the compute of cem's 4 rounds of plan_candidates rollouts. Gradients go to the
  // actions only.
  const int N = std::max(1, cfg_.plan_candidates / 4), H = cfg_.goal_offset, iters = cfg_.plan_iters;
  const std::int64_t n = starts.deter.size(0), A = rssm.actionDim();
  torch::AutoGradMode grad_on(true);
  auto rep = [&](const torch::Tensor& t) { return t.detach().repeat_interleave(N, 0); };
  const RssmState from{rep(starts.logits), rep(starts.stoch), rep(starts.deter)};  // start-major
  auto u0 = 0.5 * learn::normalLike(torch::zeros({n * N, H, A}, starts.deter.options()));
  if (warm.defined()) u0 = u0 + torch::atanh(warm.clamp(-0.995, 0.995)).unsqueeze(0);
  auto u = u0.requires_grad_(true);
  torch::optim::Adam opt({u}, torch::optim::AdamOptions(cfg_.plan_lr));
  torch::Tensor cost;
  RssmState imagined;
  for (int i = 0; i <= iters; ++i) {
    imagined = rssm.imagineActions(from, torch::tanh(u), /*sample=*/false);
    cost = cost_of(imagined).mean(1);
    if (i == iters) break;
    auto g = torch::autograd::grad({cost.sum()}, {u});
    opt.zero_grad();
    u.mutable_grad() = g[0];
    opt.step();
  }
  torch::NoGradGuard ng;
  auto best = std::get<1>(cost.view({n, N}).min(1)) + torch::arange(n, torch::TensorOptions().dtype(torch::kLong).device(u.device())) * N;
  return {torch::tanh(u.index_select(0, best)), selectRows(imagined, best), cost.index_select(0, best)};
}

torch::Tensor Achiever::warmStart() const {
  if (!cfg_.plan_warm || !warm_.defined()) return {};
  return torch::cat({warm_.slice(0, 1), warm_.slice(0, -1)}, 0);
}

torch::Tensor Achiever::cemPlan(learn::RssmImpl& rssm, const RssmState& now, const PlanCost& cost_of) {
  const int N = cfg_.plan_candidates, H = cfg_.goal_offset, rounds = 4, elite = std::min(8, N);
  const std::int64_t A = rssm.actionDim();
  auto opts = now.deter.options();
  auto mean = torch::zeros({H, A}, opts), std = torch::ones({H, A}, opts);
  if (auto w = warmStart(); w.defined()) mean = w;
  for (int r = 0; r < rounds; ++r) {
    auto acts = (mean + std * learn::normalLike(torch::zeros({N, H, A}, opts))).clamp(-1.0, 1.0);
    auto cost = sequenceCost(rssm, now, acts, cost_of);
    auto best = std::get<1>(cost.topk(elite, 0, /*largest=*/false));
    auto e = acts.index_select(0, best);
    mean = e.mean(0);
    std = e.std(0, /*unbiased=*/false) + 0.05;
  }
  if (cfg_.plan_warm) warm_ = mean;
  return mean.slice(0, 0, 1);
}

void Achiever::save(learn::CheckpointWriter& w) const {
  w.module("temporal_distance", *td_);
  w.optimizer("temporal_distance", *td_opt_);
  ac_.save(w);
}

void Achiever::load(learn::CheckpointReader& r) {
  r.module("temporal_distance", *td_);
  r.optimizer("temporal_distance", *td_opt_);
  ac_.load(r);
}

}  // namespace drs::agent
