#include "dr_strategy/agent/agent.hpp"

#include <algorithm>
#include <chrono>
#include <future>
#include <cmath>
#include <cstring>
#include <numeric>
#include <ostream>
#include <random>
#include <tuple>

#include <ATen/record_function.h>
#include <torch/csrc/autograd/profiler_legacy.h>
#include <torch/csrc/profiler/api.h>
#include <torch/torch.h>

#include "dr_strategy/core/error.hpp"
#include "dr_strategy/core/image.hpp"
#include "dr_strategy/agent/achiever.hpp"
#include "dr_strategy/agent/explorer.hpp"
#include "dr_strategy/agent/highway.hpp"
#include "dr_strategy/agent/routes.hpp"
#include "dr_strategy/agent/strategy.hpp"
#include "dr_strategy/learn/checkpoint.hpp"
#include "dr_strategy/learn/landmarks.hpp"
#include "dr_strategy/learn/random.hpp"
#include "dr_strategy/learn/fidelity_torch.hpp"
#include "dr_strategy/learn/wm_trainer.hpp"
#include "dr_strategy/learn/world_model.hpp"

namespace drs::agent {

using learn::RssmState;
namespace F = torch::nn::functional;

namespace {

constexpr const char* kFormat = "dr_strategy agent checkpoint v1";

// The config stored in an agent checkpoint, older checkpoints' renamed fields moved to their names.
core::YamlField storedAgentConfig(learn::CheckpointReader& r, const std::string& path) {
  core::YamlField stored = core::YamlField::parse(r.text("config"), path + " (stored config)");
  learn::moveRenamedFields(stored.node(), path + " (stored config)", nullptr);
  return stored;
}

// The pose recorded with step `k` of a replay batch (core::stateVector: x, y, yaw first); none
// where the replay keeps no truth or this step's is unknown.
std::optional<core::Pose2> recordedPose(const core::ReplayBatch& b, std::size_t k) {
  if (b.state_dim < 3) return std::nullopt;
  const float* s = b.state.data() + k * static_cast<std::size_t>(b.state_dim);
  if (!std::isfinite(s[0]) || !std::isfinite(s[1])) return std::nullopt;
  return core::Pose2{s[0], s[1], s[2]};
}

// Architecture fields of the agent section that must match for a checkpoint to load.
std::vector<std::string> agentArchitectureDiff(const AgentConfig& a, const AgentConfig& b) {
  std::vector<std::string> out;
  auto cmp = [&](const char* name, double x, double y) {
    if (x != y) out.push_back(std::string("agent.") + name + ": " + std::to_string(x) + " vs " + std::to_string(y));
  };
  cmp("actor_critic.layers", a.ac.layers, b.ac.layers);
  cmp("actor_critic.units", a.ac.units, b.ac.units);
  cmp("landmarks.codes", a.landmarks.codes, b.landmarks.codes);
  cmp("landmarks.code_dim", a.landmarks.code_dim, b.landmarks.code_dim);
  cmp("landmarks.layers", a.landmarks.layers, b.landmarks.layers);
  cmp("landmarks.units", a.landmarks.units, b.landmarks.units);
  cmp("explorer.members", a.explorer.members, b.explorer.members);
  cmp("explorer.hidden", a.explorer.hidden, b.explorer.hidden);
  cmp("achiever.td_layers", a.achiever.td_layers, b.achiever.td_layers);
  cmp("achiever.td_units", a.achiever.td_units, b.achiever.td_units);
  if (a.achiever.condition != b.achiever.condition)
    out.push_back("agent.achiever.condition: " + a.achiever.condition + " vs " + b.achiever.condition);
  return out;
}

}  // namespace

// The agent: the world model and the landmarks it learns, the three policies (highway.cpp,
// explorer.cpp, achiever.cpp) and the strategy that drives them (strategy.cpp). This file
// orders the update (which module learns when, from which random numbers) and the act.
struct Agent::Impl {
  learn::RunConfig run;
  AgentConfig cfg;
  std::unique_ptr<learn::WorldModelTrainer> wm;
  torch::Device device{torch::kCPU};
  int S = 0, A = 0, E = 0, Fd = 0, D = 0, N = 0;

  learn::Landmarks landmarks{nullptr};
  std::unique_ptr<learn::ModelOptimizer> lm_opt;
  std::unique_ptr<Highway> highway;
  std::unique_ptr<Explorer> explorer;
  std::unique_ptr<Achiever> achiever;
  Strategy strategy;
  std::mt19937_64 rng;
  std::int64_t updates = 0;

  // Acting state (one stream).
  bool has_latent = false;
  RssmState latent;
  torch::Tensor prev_action;   // [1, A]
  torch::Tensor goal_embed;    // [1, E]
  torch::Tensor goal_image_embed;  // [1, E] the encoder's embedding of the goal image
  torch::Tensor goal_cond;     // [1, C] the achiever's goal input (embedding or G-landmark deter)
  torch::Tensor goal_deter;    // [1, D] the goal image's latent deter (G-landmark; the planner's target)
  torch::Tensor lm_deters;     // [N, D] decoded landmarks, refreshed at picks and goals
  torch::Tensor recent_goals;  // [M, C] goal inputs of the last batch's states (lexa_explore)
  RouteGraph routes;           // agent.route.mode graph: built by buildRoutes()
  int goal_node = -1;          // the goal's node of `routes`
  RouteFollower follow;        // the way over `routes` to the current target (route.hop_patience)
  torch::Tensor route_embeds;  // [M, E] encoder embeddings of the graph's replay states (route.goal replay | node)
  torch::Tensor route_deters;  // [M, D] and their posterior deters
  std::vector<std::optional<core::Pose2>> route_poses;  // [M] and their recorded poses (none: unknown)
  std::vector<int> route_node_of;          // [M] and their nodes
  std::vector<std::uint8_t> route_first;   // [M] and whether each starts an episode
  int route_steps = 0;                     // states kept per window (M = windows x route_steps)
  NodePath finish_path;                    // route.finish path: over the states of the goal's node and its neighbours
  core::Image last_obs;                // agent.strategy.unstick: the previous camera image,
  int still_steps = 0;                 // the steps in a row it did not change,
  int recover_left = 0;                // the recovery's steps left
  torch::Tensor recover_action;        // and its held random action [1, A]
  std::string trace_path;      // profile the next update into this chrome trace

  // Run the policy phases on two lanes (CPU, two or more threads). Not while torch's profiler
  // records this thread: it would miss the other lane's ops.
  bool sideBySide() const {
    return cfg.ac.side_by_side && run.threads >= 2 && device.is_cpu() &&
           !torch::autograd::profiler::profilerEnabled();
  }

  learn::ActorCriticSpec policySpec(int input) const {
    learn::ActorCriticSpec s;
    s.input = input;
    s.action_dim = A;
    s.layers = cfg.ac.layers;
    s.units = cfg.ac.units;
    s.min_std = cfg.ac.min_std;
    s.dist = cfg.ac.dist;
    s.entropy = cfg.ac.entropy;
    s.mean_bound = cfg.ac.mean_bound;
    s.value_grad = cfg.ac.value_grad;
    s.slow_every = cfg.ac.slow_every;
    s.discount = cfg.imagine.discount;
    s.lambda = cfg.imagine.lambda;
    s.actor_opt = cfg.ac.actor_opt;
    s.critic_opt = cfg.ac.critic_opt;
    return s;
  }

  Impl(const learn::RunConfig& r, const AgentConfig& c) : run(r), cfg(c), strategy(c) {
    if (run.world_model.encoder.frames != 1)
      throw core::ConfigError(run.name + ": world_model.encoder.frames",
                        "the agent encodes one frame at a time (goal images, acting); frames " +
                            std::to_string(run.world_model.encoder.frames) +
                            " is a world-model experiment for drs train-wm and drs fidelity");
    wm = std::make_unique<learn::WorldModelTrainer>(run);
    device = wm->device();
    const auto& w = run.world_model;
    S = w.image_size;
    A = w.action_dim;
    E = w.embedDim();
    Fd = w.featDim();
    D = w.rssm.deter;
    N = cfg.landmarks.codes;
    rng.seed(run.seed * 7919 + 17);

    learn::LandmarkSpec ls;
    ls.deter = D;
    ls.codes = N;
    ls.code_dim = cfg.landmarks.code_dim;
    ls.layers = cfg.landmarks.layers;
    ls.units = cfg.landmarks.units;
    ls.decay = cfg.landmarks.decay;
    ls.eps = cfg.landmarks.eps;
    ls.commit = cfg.landmarks.commit;
    landmarks = learn::Landmarks(ls);
    landmarks->to(device);
    lm_opt = std::make_unique<learn::ModelOptimizer>(landmarks->parameters(), cfg.landmarks.opt, "landmarks");

    // Parameters are initialised from torch's generator in this fixed order: landmarks, ensemble,
    // temporal distance, then the highway's, explorer's and achiever's actor-critics.
    const int hidden = cfg.explorer.hidden > 0 ? cfg.explorer.hidden : E;
    learn::Ensemble ensemble(cfg.explorer.members, Fd + A, hidden, E);
    ensemble->to(device);
    learn::TemporalDistance td(E, cfg.achiever.td_layers, cfg.achiever.td_units);
    td->to(device);
    highway = std::make_unique<Highway>(cfg, policySpec(Fd + N), N, device);
    explorer = std::make_unique<Explorer>(cfg, policySpec(Fd), std::move(ensemble), Fd, A, device);
    const bool deter_goals = cfg.achiever.condition == "deter";
    achiever = std::make_unique<Achiever>(cfg, policySpec(Fd + (deter_goals ? D : E)), std::move(td), device);
  }

  learn::RssmImpl& rssm() { return *wm->model()->rssm; }
  static torch::Tensor cpuRow(const torch::Tensor& x) { return x.to(torch::kCPU).contiguous(); }

  // A replay batch's embeddings [B, T, E] and posterior states, with the frozen model.
  std::pair<torch::Tensor, RssmState> posterior(const learn::WmInputs& in) {
    torch::NoGradGuard ng;
    auto embed = wm->model()->encode(in.image, in.is_first);
    return {embed, rssm().observe(wm->model()->postInput(embed, in.compass), in.action, in.is_first).post};
  }

  // Indices of `want` distinct elements of [0, total) drawn with the agent's RNG, or all of them
  // if want <= 0 or want >= total (imagination starts: replay states, landmarks).
  torch::Tensor subsetIndex(int64_t total, int want) {
    if (want <= 0 || want >= total) return torch::arange(total, torch::TensorOptions().dtype(torch::kInt64).device(device));
    std::vector<int64_t> all(total);
    std::iota(all.begin(), all.end(), 0);
    std::shuffle(all.begin(), all.end(), rng);
    all.resize(want);
    return torch::tensor(all, torch::kInt64).to(device);
  }

  Metrics update(const core::ReplayBuffer& replay, UpdateScope scope) {
    Metrics m;
    auto clock = std::chrono::steady_clock::now();
    auto lap = [&](const char* name) {  // wall time per phase, reported as time/<phase>
      auto now = std::chrono::steady_clock::now();
      m[std::string("time/") + name] = std::chrono::duration<double>(now - clock).count();
      clock = now;
    };
    const auto& w = run.world_model;
    learn::WmInputs in = learn::toInputs(replay.sample(w.batch, w.length, wm->rng()), device);
    lap("sample");
    const int64_t B = w.batch, T = w.length;
    RssmState post;
    torch::Tensor embed, feat;  // [B, T, E], [B, T, F]
    if (scope == UpdateScope::All) {
      RECORD_USER_SCOPE("phase:world_model");
      learn::WmUpdate u = wm->update(in);
      for (const auto& [k, v] : u.metrics) m["wm/" + k] = v;
      post = u.out.obs.post.detach();
      embed = u.out.embed.detach();
      feat = u.out.feat.detach();
    } else {
      torch::NoGradGuard ng;
      std::tie(embed, post) = posterior(in);
      feat = rssm().feat(post);
    }
    lap("world_model");
    RssmState flat = post.flattenBatch();  // [B T, ...]
    if (scope == UpdateScope::Achiever) {
      {
        learn::FreezeGuard freeze({wm->model().get(), achiever->temporalDistance()});
        auto sel = subsetIndex(B * T, cfg.imagine.starts);
        RssmState start = selectRows(flat, sel);
        const ImagineBatch batch{rssm(), flat, embed, in.action, start, sel, B, T, cfg.imagine.horizon};
        Metrics m_ach = achiever->learn(batch, *wm->model(), rng());
        m.insert(m_ach.begin(), m_ach.end());
      }
      lap("achiever");
      m["temporal_distance/loss"] = achiever->learnTemporalDistance(embed, rng);
      lap("temporal_distance");
      recent_goals = achiever->deterGoals() ? flat.deter : embed.reshape({-1, E});
      ++updates;
      return m;
    }

    // Landmarks: VQ-VAE on the deterministic states.
    learn::LandmarkOut lo;
    {
      RECORD_USER_SCOPE("phase:landmarks");
      lo = landmarks->forward(flat.deter);
      lm_opt->step(lo.loss);
      landmarks->emaUpdate(lo.z, lo.index);
    }
    m["landmarks/recon_mse"] = lo.recon_mse.item<double>();
    m["landmarks/in_use"] = (landmarks->usage() > 0).sum().item<double>();
    if ((updates + 1) % cfg.landmarks.resample_every == 0) {
      std::mt19937_64 r(rng());
      m["landmarks/resampled"] = landmarks->resample(lo.z, r);
    }
    lap("landmarks");

    {
      RECORD_USER_SCOPE("phase:ensemble");
      m["ensemble/loss"] = explorer->learnEnsemble(feat, in.action, embed);
    }
    lap("ensemble");

    {
      // The policies learn through the frozen models. The three phases are independent: each
      // draws from its own generator (seeded here, in a fixed order), so they give the same
      // result whether they run one after the other or side by side.
      learn::FreezeGuard freeze({wm->model().get(), landmarks.get(), explorer->ensemble(), achiever->temporalDistance()});
      auto sel = subsetIndex(B * T, cfg.imagine.starts);
      RssmState start = selectRows(flat, sel);
      const ImagineBatch batch{rssm(), flat, embed, in.action, start, sel, B, T, cfg.imagine.horizon};
      auto lm_all = landmarks->landmarkDeters();  // [N, D]
      auto lm_starts = subsetIndex(N, cfg.explorer.landmark_starts);
      const std::uint64_t seed_hw = rng(), seed_ex = rng(), seed_ach = rng();
      Metrics m_hw, m_ex, m_ach;
      using Clock = std::chrono::steady_clock;
      auto timed = [](Metrics& mm, const char* name, auto&& body) {
        RECORD_USER_SCOPE(std::string("phase:") + name);  // a scope of the profiler's trace
        auto t0 = Clock::now();
        body();
        mm[std::string("time/") + name] = std::chrono::duration<double>(Clock::now() - t0).count();
      };
      auto highwayPhase = [&] { m_hw = highway->learn(batch, lo.index, lm_all, seed_hw); };
      auto explorerPhase = [&] { m_ex = explorer->learn(batch, lm_all, lm_starts, seed_ex); };
      auto achieverPhase = [&] { m_ach = achiever->learn(batch, *wm->model(), seed_ach); };

      const bool side_by_side = sideBySide();
      m["policies/side_by_side"] = side_by_side;  // 1: the policy phases ran on two threads at once
      if (side_by_side) {
        // Highway and achiever gain little from a second thread, the explorer (its ensemble)
        // more: explorer on one lane, highway then achiever on the other, one thread each.
        auto ex = std::async(std::launch::async, [&] {
          learn::IntraOpThreads one(1);
          timed(m_ex, "explorer", explorerPhase);
        });
        {
          learn::IntraOpThreads one(1);
          timed(m_hw, "highway", highwayPhase);
          timed(m_ach, "achiever", achieverPhase);
        }
        ex.get();
      } else {
        timed(m_hw, "highway", highwayPhase);
        timed(m_ex, "explorer", explorerPhase);
        timed(m_ach, "achiever", achieverPhase);
      }
      for (const Metrics* part : {&m_hw, &m_ex, &m_ach}) m.insert(part->begin(), part->end());
      lap("policies");
    }

    // Temporal distance on the achiever's own imagined rollouts.
    {
      RECORD_USER_SCOPE("phase:temporal_distance");
      m["temporal_distance/loss"] = achiever->learnTemporalDistance(embed, rng);
    }
    lap("temporal_distance");
    recent_goals = achiever->deterGoals() ? flat.deter : embed.reshape({-1, E});
    ++updates;
    return m;
  }

  // --- acting ---

  torch::Tensor encodeImage(const core::Image& img) {
    if (img.empty()) throw core::InvalidInput("image is empty");
    core::Image x = core::resize(img, S, S);
    auto t = torch::from_blob(const_cast<std::uint8_t*>(x.data.data()), {1, 1, S, S, 3}, torch::kUInt8).clone().to(device);
    return wm->model()->encode(t).reshape({1, E});
  }

  std::vector<float> act(const core::Image& obs, bool is_first, bool sample, double yaw) {
    torch::NoGradGuard ng;
    auto embed = encodeImage(obs);
    if (!has_latent) {
      latent = rssm().initial(1);
      prev_action = torch::zeros({1, A}, torch::TensorOptions().device(device));
      is_first = true;
      has_latent = true;
    }
    auto first = torch::full({1}, is_first ? 1.0f : 0.0f, torch::TensorOptions().device(device));
    // The posterior is always sampled, as DreamerV2's policy does in evaluation too
    // (eval_state_mean off): trials of one goal differ; `sample` only picks mean actions.
    auto compass = wm->model()->config().compass ? learn::compassOf({static_cast<float>(yaw)}, device) : torch::Tensor();
    auto post_in = wm->model()->postInput(embed, compass);
    latent = rssm().obsStep(latent, prev_action, post_in, first, /*sample=*/true).post;
    auto feat = rssm().feat(latent);
    StrategyInputs in;
    in.landmark_mse = [&](int l) { return (latent.deter[0] - lm_deters[l]).pow(2).mean().item<double>(); };
    in.curiosity = [&] {
      lm_deters = landmarks->landmarkDeters();
      return explorer->curiosity(rssm(), lm_deters, cfg.imagine.horizon);
    };
    in.lexa_goals = [&] { return recent_goals.defined() ? recent_goals.size(0) : std::int64_t{0}; };
    // Over a route graph: the node the latent is in, and the target's node (the goal's, or the
    // curious landmark's while exploring with agent.route.explore).
    const bool routed = strategy.goalMode() ? goal_node >= 0 : cfg.route.explore && !routes.empty();
    int here = -1;
    auto targetNode = [&](int l) { return strategy.goalMode() ? goal_node : routes.node(cpuRow(lm_deters[l]).data_ptr<float>()); };
    if (routed) {
      here = routes.node(cpuRow(latent.deter[0]).data_ptr<float>());
      in.arrived = [&](int l) { return here == targetNode(l); };
    }
    std::int64_t lexa_goal = -1;
    const core::Phase phase = strategy.next(in, rng, lexa_goal);
    if (lexa_goal >= 0) goal_cond = recent_goals[lexa_goal].unsqueeze(0);
    if (strategy.goalMode()) {
      strategy.info().goal_distance = achiever->goalDistance(*wm->model(), feat, goal_embed);
      strategy.info().goal_image_distance = (embed - goal_image_embed).norm().item<double>();
    }
    torch::Tensor action;
    switch (phase) {
      case core::Phase::Highway:
        if (routed) {
          const int l = strategy.info().landmark, to = targetNode(l);
          const int hop = follow.hop(here, to);  // -1: no route, straight at the target
          strategy.info().route_node = here;
          strategy.info().route_hops = follow.hops(here, to);
          auto target = hop >= 0 ? torch::from_blob(const_cast<float*>(routes.centre(hop)), {1, D}, torch::kFloat32).to(device)
                        : strategy.goalMode() ? goal_deter
                                              : lm_deters[l].unsqueeze(0);
          action = achiever->plan(rssm(), latent, Achiever::deterCost(target), cfg.route.planner);
        } else {
          action = highway->act(feat, strategy.info().landmark, sample);
        }
        break;
      case core::Phase::Achiever:
        if (achiever->plans() && strategy.goalMode()) {
          auto& inf = strategy.info();
          Achiever::PlanCost cost;
          // route.finish path: a subgoal along the node's states until the frame's nearest state is
          // the goal's (a frame that only looks like the goal is elsewhere on the path).
          inf.path_hops = -1;
          if (!finish_path.empty()) {
            const NodePath::Step st = finish_path.follow(cpuRow(embed[0]).data_ptr<float>(), cfg.route.path_lookahead,
                                                           cfg.route.path_patience);
            inf.path_hops = st.hops;
            if (st.hops > 0) {  // the goal's own state ahead: the goal image itself (that state is only near it)
              auto sub = st.subgoal == finish_path.goal()
                             ? goal_image_embed
                             : torch::from_blob(const_cast<float*>(finish_path.embed(st.subgoal)), {1, E}, torch::kFloat32).to(device);
              cost = Achiever::embedCost(*wm->model(), sub);
            }
          }
          if (!cost) cost = achiever->goalCost(*wm->model(), goal_deter, goal_image_embed, inf.goal_image_distance);
          action = achiever->plan(rssm(), latent, cost);
        } else {
          action = achiever->act(feat, goal_cond, sample);
        }
        break;
      case core::Phase::Explorer: action = explorer->act(feat, sample); break;
    }
    if (!strategy.goalMode() && cfg.strategy.explore_noise > 0)
      action = (action + cfg.strategy.explore_noise * torch::randn_like(action)).clamp(-1, 1);
    strategy.info().recovering = false;
    if (!strategy.goalMode() && cfg.strategy.unstick > 0) action = unstick(obs, is_first, action);
    strategy.acted();
    prev_action = action;
    auto cpu = action.to(torch::kCPU).contiguous();
    return std::vector<float>(cpu.data_ptr<float>(), cpu.data_ptr<float>() + A);
  }

  // agent.strategy.unstick: after `unstick` steps in a row whose image equals the one before
  // (core::sameImage), one uniform random action for unstick_steps.
  torch::Tensor unstick(const core::Image& obs, bool is_first, const torch::Tensor& action) {
    const bool same = !is_first && core::sameImage(obs, last_obs);
    last_obs = obs;
    still_steps = same ? still_steps + 1 : 0;
    if (is_first) recover_left = 0;
    if (recover_left == 0 && still_steps >= cfg.strategy.unstick) {
      std::uniform_real_distribution<float> u(-1.0f, 1.0f);
      std::vector<float> a(A);
      for (float& x : a) x = u(rng);
      recover_action = torch::tensor(a).reshape({1, A}).to(device);
      recover_left = cfg.strategy.unstick_steps;
      still_steps = 0;
    }
    if (recover_left == 0) return action;
    --recover_left;
    strategy.info().recovering = true;
    return recover_action;
  }

  void beginGoal(const core::Image& goal, bool achiever_only) {
    torch::NoGradGuard ng;
    achiever->forgetPlan();
    goal_embed = goal_image_embed = encodeImage(goal);
    lm_deters = landmarks->landmarkDeters();
    // G-landmark: feed the goal image for a few zero-action steps, encode the posterior deter.
    const RssmState s = wm->model()->goalLatent(goal_embed, cfg.strategy.goal_warmup, cfg.strategy.goal_headings);
    // achiever.goal_embed: predicted: the goal as the embedding head sees its posterior state.
    if (achiever->predictedGoals()) goal_embed = wm->model()->embed_head->forward(rssm().feat(s));
    goal_deter = s.deter;
    goal_cond = achiever->deterGoals() ? s.deter : goal_embed;
    goal_node = -1;
    std::optional<core::Pose2> goal_place;
    torch::Tensor place = goal_deter;  // where the goal is: its landmark and its node of the graph
    if (cfg.route.mode == "graph") {
      if (routes.empty())
        throw core::InvalidInput("agent.route.mode graph: no route graph yet (Agent::buildRoutes from the run's replay)");
      // route.goal replay | node: the replay state that looks most like the goal image places the
      // goal; with replay it is the planner's target too.
      std::int64_t nearest = -1;
      if (cfg.route.goal != "latent") {
        nearest = (route_embeds - goal_image_embed).pow(2).sum(-1).argmin().item<std::int64_t>();
        place = route_deters[nearest].unsqueeze(0);
        goal_place = route_poses[static_cast<std::size_t>(nearest)];
        if (cfg.route.goal == "replay") goal_deter = place;
      }
      goal_node = routes.node(cpuRow(place[0]).data_ptr<float>());
      finish_path = NodePath{};
      if (cfg.route.finish == "path") buildPath(nearest);
      follow.reset(routes);
    }
    strategy.beginGoal(static_cast<int>(landmarks->assign(place).item<int64_t>()), achiever_only);
    strategy.info().goal_node = goal_node;
    strategy.info().goal_place = goal_place;
  }

  // route.finish path: the replay states of the goal's node and of the nodes route.path_reach
  // hops from it, the paths leading to `goal` (a state of the goal's node).
  void buildPath(std::int64_t goal) {
    std::vector<std::int64_t> members;
    int goal_member = -1;
    for (std::size_t i = 0; i < route_node_of.size(); ++i) {
      const int h = routes.hops(route_node_of[i], goal_node);  // the node's and those route.path_reach hops in
      if (h < 0 || h > cfg.route.path_reach) continue;
      if (static_cast<std::int64_t>(i) == goal) goal_member = static_cast<int>(members.size());
      members.push_back(static_cast<std::int64_t>(i));
    }
    if (goal_member < 0) return;  // cannot happen: the goal's node is its state's
    auto e = route_embeds.index_select(0, torch::tensor(members, torch::kInt64).to(device)).to(torch::kCPU).contiguous();
    std::vector<float> embeds(e.data_ptr<float>(), e.data_ptr<float>() + e.numel());
    std::vector<std::int64_t> seq;
    std::vector<int> step;
    std::vector<std::uint8_t> first;
    for (std::int64_t i : members) {
      seq.push_back(i / route_steps);
      step.push_back(static_cast<int>(i % route_steps));
      first.push_back(route_first[static_cast<std::size_t>(i)]);
    }
    finish_path.build(embeds, E, seq, step, first, cfg.route.path_link, goal_member);
  }

  void buildRoutes(const core::ReplayBuffer& replay, std::ostream& out) {
    if (cfg.route.mode != "graph") return;
    torch::NoGradGuard ng;
    const int T = run.world_model.length, B = cfg.route.sequences;
    if (replay.windows(T) == 0) throw core::DataError("agent.route: the replay holds no window of " + std::to_string(T) + " steps");
    // Not the training streams (the replay draw's nor torch's): routes leave learning as it was.
    std::mt19937_64 r(run.seed * 104729 + 3);
    learn::GeneratorScope own(run.seed * 104729 + 5);
    std::vector<float> deters;
    std::vector<std::uint8_t> first;
    std::vector<torch::Tensor> embeds;  // route.goal replay | node: [b, T - warmup, E] per slice
    route_poses.clear();
    deters.reserve(static_cast<std::size_t>(B) * T * D);
    const bool keep_embeds = cfg.route.goal != "latent";
    const int W = std::min(cfg.route.warmup, T - 1);
    for (int done = 0; done < B;) {
      const int b = std::min(64, B - done);  // observe in slices of 64 windows
      const core::ReplayBatch batch = replay.sample(b, T, r);
      learn::WmInputs in = learn::toInputs(batch, device);
      auto [embed, post] = posterior(in);
      auto d = post.deter.to(torch::kCPU).contiguous();  // [b, T, D]
      if (keep_embeds) {
        embeds.push_back(embed.slice(1, W).to(torch::kCPU));
        for (int i = 0; i < b; ++i)
          for (int t = W; t < T; ++t) route_poses.push_back(recordedPose(batch, i * T + t));
      }
      deters.insert(deters.end(), d.data_ptr<float>(), d.data_ptr<float>() + d.numel());
      auto f = in.is_first.to(torch::kCPU).to(torch::kUInt8).contiguous();
      first.insert(first.end(), f.data_ptr<std::uint8_t>(), f.data_ptr<std::uint8_t>() + f.numel());
      done += b;
    }
    routes.build(deters, first, B, T, D, cfg.route, run.seed * 7 + 1);
    follow = RouteFollower(cfg.route.hop_patience);
    follow.reset(routes);
    route_embeds = route_deters = torch::Tensor();
    route_node_of.clear();
    route_first.clear();
    finish_path = NodePath{};
    route_steps = T - W;
    if (keep_embeds) {
      if (cfg.route.finish == "path")  // each state's node, for the paths over a goal's node
        for (int b = 0; b < B; ++b)
          for (int t = W; t < T; ++t) {
            const std::size_t k = static_cast<std::size_t>(b) * T + t;
            route_node_of.push_back(routes.node(deters.data() + k * D));
            route_first.push_back(first[k]);
          }
      route_embeds = torch::cat(embeds, 0).reshape({-1, E}).to(device);
      route_deters = torch::from_blob(deters.data(), {B, T, D}, torch::kFloat32).slice(1, W).reshape({-1, D}).clone().to(device);
    }
    out << "route graph: " << routes.nodes() << " nodes, " << routes.edges() << " edges, "
        << static_cast<int>(100 * routes.reachable() + 0.5) << "% of node pairs connected, from "
        << B * (T - cfg.route.warmup) << " replay states" << std::endl;
  }

  std::string configText() const {
    YAML::Emitter e;
    e << savedConfig(run, cfg);
    return e.c_str();
  }

  void save(const std::string& path) const {
    learn::CheckpointWriter w;
    w.text("format", kFormat);
    w.text("config", configText());
    w.module("world_model", *wm->model());
    w.optimizer("world_model", wm->optimizer());
    w.rng("wm_rng", wm->rng());
    w.module("landmarks", *landmarks);
    w.optimizer("landmarks", *lm_opt);
    highway->save(w);
    explorer->save(w);
    achiever->save(w);
    w.integer("updates", updates);
    w.rng("agent_rng", rng);
    w.write(path);
  }

  void loadWorldModel(const std::string& path) {
    // An agent's checkpoint (its world model) or a train-wm one; DataError: neither.
    learn::CheckpointReader r(path);
    learn::WorldModelConfig stored;
    if (r.text("format") == kFormat) {
      const core::YamlField agent_cfg = storedAgentConfig(r, path);
      stored = learn::parseWorldModel(agent_cfg["world_model"]);
    } else {
      stored = learn::checkpointConfig(r, path).world_model;
    }
    auto diff = learn::architectureDiff(stored, run.world_model);
    if (!diff.empty()) {
      std::string msg = "world model was made with another architecture (checkpoint vs agent):";
      for (const auto& d : diff) msg += "\n  " + d;
      throw core::ConfigError(path, msg);
    }
    r.module("world_model", *wm->model());
    wm->model()->to(device);
    has_latent = false;
  }

  void load(const std::string& path, bool keep_random) {
    const std::mt19937_64 own_rng = rng, own_wm_rng = wm->rng();
    learn::CheckpointReader r(path);
    if (r.text("format") != kFormat) throw core::DataError(path + ": not a dr_strategy agent checkpoint");
    const core::YamlField stored = storedAgentConfig(r, path);
    auto diff = learn::architectureDiff(learn::parseWorldModel(stored["world_model"]), run.world_model);
    auto adiff = agentArchitectureDiff(parseAgent(stored["agent"]), cfg);
    diff.insert(diff.end(), adiff.begin(), adiff.end());
    if (!diff.empty()) {
      std::string msg = "checkpoint was made with another architecture (checkpoint vs current):";
      for (const auto& d : diff) msg += "\n  " + d;
      throw core::ConfigError(path, msg);
    }
    r.module("world_model", *wm->model());
    r.optimizer("world_model", wm->optimizer());
    r.rng("wm_rng", wm->rng());
    r.module("landmarks", *landmarks);
    r.optimizer("landmarks", *lm_opt);
    highway->load(r);
    explorer->load(r);
    achiever->load(r);
    updates = r.integer("updates");
    r.rng("agent_rng", rng);
    if (keep_random) {
      rng = own_rng;
      wm->rng() = own_wm_rng;
    }
    has_latent = false;
    strategy.resetSchedule();
    routes = RouteGraph{};  // its centres are the old model's deters: buildRoutes() again
    finish_path = NodePath{};
    follow = RouteFollower{};
    goal_node = -1;
  }
};

Agent::Agent(const learn::RunConfig& run, const AgentConfig& cfg) : impl_(std::make_unique<Impl>(run, cfg)) {}
Agent::~Agent() = default;

Metrics Agent::update(const core::ReplayBuffer& replay, UpdateScope scope) {
  if (impl_->trace_path.empty()) return impl_->update(replay, scope);
  std::string path;
  std::swap(path, impl_->trace_path);
  torch::autograd::profiler::RecordProfile guard(path);
  return impl_->update(replay, scope);
}
void Agent::loadWorldModel(const std::string& path) { impl_->loadWorldModel(path); }
void Agent::traceNextUpdate(const std::string& path) { impl_->trace_path = path; }
std::int64_t Agent::updates() const { return impl_->updates; }

void Agent::beginExplore() {
  impl_->achiever->forgetPlan();
  impl_->strategy.beginExplore();
}

void Agent::beginGoal(const core::Image& goal, bool achiever_only) { impl_->beginGoal(goal, achiever_only); }
void Agent::buildRoutes(const core::ReplayBuffer& replay, std::ostream& out) { impl_->buildRoutes(replay, out); }
bool Agent::needsRoutes() const { return impl_->cfg.route.mode == "graph"; }

std::vector<float> Agent::act(const core::Image& obs, bool is_first, bool sample, double yaw) {
  return impl_->act(obs, is_first, sample, yaw);
}

const ActInfo& Agent::info() const { return impl_->strategy.info(); }
std::vector<double> Agent::curiosity() const { return impl_->strategy.curiosity(); }

std::vector<core::Image> Agent::landmarkImages() {
  torch::NoGradGuard ng;
  auto& I = *impl_;
  RssmState st = I.rssm().priorFromDeter(I.landmarks->landmarkDeters(), false);
  auto img = I.wm->model()->decode(I.rssm().feat(st));  // [N, 3, S, S] in [-0.5, 0.5]
  auto u8 = ((img + 0.5).clamp(0, 1) * 255).round().to(torch::kUInt8).permute({0, 2, 3, 1}).contiguous().to(torch::kCPU);
  std::vector<core::Image> out;
  for (int i = 0; i < I.N; ++i) {
    core::Image x(I.S, I.S);
    std::memcpy(x.data.data(), u8[i].data_ptr<std::uint8_t>(), x.data.size());
    out.push_back(std::move(x));
  }
  return out;
}

int Agent::currentLandmark() const {
  if (!impl_->has_latent) return -1;
  torch::NoGradGuard ng;
  return static_cast<int>(impl_->landmarks->assign(impl_->latent.deter).item<int64_t>());
}

std::vector<double> Agent::computeCuriosity() {
  // Its own generator: the agent's random streams (and so its runs) are not touched.
  learn::GeneratorScope gen(0x6375726fULL);
  torch::NoGradGuard ng;
  return impl_->explorer->curiosity(impl_->rssm(), impl_->landmarks->landmarkDeters(), impl_->cfg.imagine.horizon);
}

int Agent::numLandmarks() const { return impl_->N; }
void Agent::save(const std::string& path) const { impl_->save(path); }
void Agent::load(const std::string& path, bool keep_random) { impl_->load(path, keep_random); }
std::string Agent::configText() const { return impl_->configText(); }
int Agent::imageSize() const { return impl_->S; }
int Agent::actionDim() const { return impl_->A; }
const AgentConfig& Agent::config() const { return impl_->cfg; }
learn::FidelityResult Agent::fidelity(const learn::ReplayRange& probe, const learn::ReplayRange& held,
                                      learn::FidelitySpec spec) {
  spec.goal_warmup = impl_->cfg.strategy.goal_warmup;  // goals encoded as this agent encodes them
  spec.goal_headings = impl_->cfg.strategy.goal_headings;
  return learn::measureFidelity(*impl_->wm->model(), probe, held, spec);
}

}  // namespace drs::agent
