#include "dr_strategy/agent/agent.hpp"

#include <algorithm>
#include <chrono>
#include <future>
#include <cmath>
#include <cstring>
#include <numeric>
#include <optional>
#include <random>

#include <torch/csrc/autograd/profiler_legacy.h>
#include <torch/csrc/profiler/api.h>
#include <torch/torch.h>

#include "dr_strategy/core/error.hpp"
#include "dr_strategy/core/image.hpp"
#include "dr_strategy/learn/actor_critic.hpp"
#include "dr_strategy/learn/checkpoint.hpp"
#include "dr_strategy/learn/explore.hpp"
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

struct Agent::Impl {
  learn::RunConfig run;
  AgentConfig cfg;
  std::unique_ptr<learn::WorldModelTrainer> wm;
  torch::Device device{torch::kCPU};
  int S = 0, A = 0, E = 0, Fd = 0, D = 0, N = 0;

  learn::Landmarks landmarks{nullptr};
  learn::Ensemble ensemble{nullptr};
  learn::TemporalDistance td{nullptr};
  std::unique_ptr<learn::ModelOptimizer> lm_opt, ens_opt, td_opt;
  std::unique_ptr<learn::ActorCritic> highway, explorer, achiever;
  std::mt19937_64 rng;
  std::int64_t updates = 0;

  // Acting state (one stream).
  bool has_latent = false;
  RssmState latent;
  torch::Tensor prev_action;   // [1, A]
  bool goal_mode = false;
  torch::Tensor goal_embed;    // [1, E]
  torch::Tensor goal_cond;     // [1, C] the achiever's goal input (embedding or G-landmark deter)
  torch::Tensor lm_deters;     // [N, D] decoded landmarks, refreshed at picks and goals
  torch::Tensor recent_goals;  // [M, C] goal inputs of the last batch's states (lexa_explore)
  ActInfo info;
  std::int64_t steps_since_pick = -1;
  std::vector<double> curiosity;
  std::string trace_path;  // profile the next update into this chrome trace

  bool deterGoals() const { return cfg.achiever.condition == "deter"; }

  // Run the policy phases on two lanes (CPU, two or more threads). Not while torch's profiler
  // records this thread: it would miss the other lane's ops.
  bool sideBySide() const {
    return cfg.ac.side_by_side && run.threads >= 2 && device.is_cpu() &&
           !torch::autograd::profiler::profilerEnabled();
  }

  Impl(const learn::RunConfig& r, const AgentConfig& c) : run(r), cfg(c) {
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

    const int hidden = cfg.explorer.hidden > 0 ? cfg.explorer.hidden : E;
    ensemble = learn::Ensemble(cfg.explorer.members, Fd + A, hidden, E);
    ensemble->to(device);
    ens_opt = std::make_unique<learn::ModelOptimizer>(ensemble->parameters(), cfg.explorer.opt, "ensemble");

    td = learn::TemporalDistance(E, cfg.achiever.td_layers, cfg.achiever.td_units);
    td->to(device);
    td_opt = std::make_unique<learn::ModelOptimizer>(td->parameters(), cfg.achiever.td_opt, "temporal_distance");

    auto spec = [&](int input) {
      learn::ActorCriticSpec s;
      s.input = input;
      s.action_dim = A;
      s.layers = cfg.ac.layers;
      s.units = cfg.ac.units;
      s.min_std = cfg.ac.min_std;
      s.entropy = cfg.ac.entropy;
      s.mean_bound = cfg.ac.mean_bound;
      s.value_grad = cfg.ac.value_grad;
      s.slow_every = cfg.ac.slow_every;
      s.discount = cfg.imagine.discount;
      s.lambda = cfg.imagine.lambda;
      s.actor_opt = cfg.ac.actor_opt;
      s.critic_opt = cfg.ac.critic_opt;
      return s;
    };
    highway = std::make_unique<learn::ActorCritic>("highway", spec(Fd + N), device);
    explorer = std::make_unique<learn::ActorCritic>("explorer", spec(Fd), device);
    learn::ActorCriticSpec ach = spec(Fd + (deterGoals() ? D : E));
    ach.value_grad = ach.value_grad && cfg.achiever.value_grad;
    ach.reinforce = cfg.achiever.reinforce;
    achiever = std::make_unique<learn::ActorCritic>("achiever", ach, device);
  }

  learn::RssmImpl& rssm() { return *wm->model()->rssm; }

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

  static RssmState select(const RssmState& s, const torch::Tensor& idx) {
    return {s.logits.index_select(0, idx), s.stoch.index_select(0, idx), s.deter.index_select(0, idx)};
  }

  Metrics update(const ReplayBuffer& replay) {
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
    learn::WmUpdate u = wm->update(in);
    lap("world_model");
    for (const auto& [k, v] : u.metrics) m["wm/" + k] = v;
    const int64_t B = w.batch, T = w.length;
    RssmState post = u.out.obs.post.detach();
    torch::Tensor embed = u.out.embed.detach();  // [B, T, E]
    torch::Tensor feat = u.out.feat.detach();    // [B, T, F]
    RssmState flat = post.flattenBatch();        // [B T, ...]

    // Landmarks: VQ-VAE on the deterministic states.
    learn::LandmarkOut lo = landmarks->forward(flat.deter);
    lm_opt->step(lo.loss);
    landmarks->emaUpdate(lo.z, lo.index);
    m["landmarks/recon_mse"] = lo.recon_mse.item<double>();
    m["landmarks/in_use"] = (landmarks->usage() > 0).sum().item<double>();
    if ((updates + 1) % cfg.landmarks.resample_every == 0) {
      std::mt19937_64 r(rng());
      m["landmarks/resampled"] = landmarks->resample(lo.z, r);
    }
    lap("landmarks");

    // Ensemble: predict the next embedding from (feature, next action).
    {
      auto x = torch::cat({feat.slice(1, 0, T - 1), in.action.slice(1, 1, T)}, -1).reshape({-1, Fd + A});
      auto target = embed.slice(1, 1, T).reshape({-1, E});
      auto r = ens_opt->step(ensemble->loss(x, target));
      m["ensemble/loss"] = r.loss;
    }
    lap("ensemble");

    torch::Tensor td_traj;  // achiever's predicted embeddings, for the temporal-distance model
    {
      // The policies learn through the frozen models. The three phases are independent: each
      // draws from its own generator (seeded here, in a fixed order), so they give the same
      // result whether they run one after the other or side by side.
      learn::FreezeGuard freeze({wm->model().get(), landmarks.get(), ensemble.get(), td.get()});
      const int H = cfg.imagine.horizon;
      auto sel = subsetIndex(B * T, cfg.imagine.starts);
      RssmState start = select(flat, sel);
      const int64_t n = sel.size(0);
      auto lm_all = landmarks->landmarkDeters();  // [N, D]
      auto lm_starts = subsetIndex(N, cfg.explorer.landmark_starts);
      const std::uint64_t seed_hw = rng(), seed_ex = rng(), seed_ach = rng();
      Metrics m_hw, m_ex, m_ach;
      using Clock = std::chrono::steady_clock;
      auto timed = [](Metrics& mm, const char* name, auto&& body) {
        auto t0 = Clock::now();
        body();
        mm[std::string("time/") + name] = std::chrono::duration<double>(Clock::now() - t0).count();
      };

      // Highway: target = landmark 15 steps later; where that is the current one, a random
      // landmark from the batch's assignments.
      auto highwayPhase = [&] {
        learn::GeneratorScope gen(seed_hw);
        auto idx = lo.index.reshape({B, T});
        auto target = learn::shiftTime(idx, cfg.highway.target_offset).reshape({-1});
        auto same = target == lo.index;
        auto pick = learn::randomIndex(B * T, B * T, device);
        target = torch::where(same, lo.index.index_select(0, pick), target).index_select(0, sel);
        auto cond = F::one_hot(target, N).to(torch::kFloat);
        auto traj = rssm().imagine(start, [&](const torch::Tensor& f) {
          return highway->act(torch::cat({f, cond}, -1));
        }, H);
        auto goal = lm_all.index_select(0, target);                    // [n, D]
        auto deters = traj.state.deter.slice(0, 1, H + 1);            // [H, n, D]
        auto reach = -(deters - goal.unsqueeze(0)).norm(2, -1);        // [H, n]
        auto knn = learn::particleReward(deters.reshape({H * n, D}), cfg.highway.knn).reshape({H, n});
        auto reward = reach + cfg.highway.knn_scale * knn;
        auto input = torch::cat({traj.feat, cond.unsqueeze(0).expand({H + 1, n, N})}, -1);
        m_hw = highway->update(input, reward);
        m_hw["highway/reach"] = reach.mean().item<double>();
        m_hw["highway/knn"] = knn.mean().item<double>();
      };

      // Explorer: from every landmark and the replay states; disagreement reward.
      auto explorerPhase = [&] {
        learn::GeneratorScope gen(seed_ex);
        // Landmark states: decoded deter plus a prior sample of the stochastic part.
        RssmState lstart = select(rssm().priorFromDeter(lm_all, true), lm_starts);
        RssmState both{torch::cat({lstart.logits, start.logits}), torch::cat({lstart.stoch, start.stoch}),
                       torch::cat({lstart.deter, start.deter})};
        auto traj = rssm().imagine(both, [&](const torch::Tensor& f) { return explorer->act(f); }, H);
        auto x = torch::cat({traj.feat.slice(0, 0, H), traj.action.slice(0, 1, H + 1)}, -1);
        auto reward = ensemble->disagreement(x);  // [H, n + N]
        m_ex = explorer->update(traj.feat, reward);
      };

      // Achiever: goal = the replay state goal_offset steps later in the same sequence (focused;
      // wrapping round to its start) or any state of the batch.
      auto achieverPhase = [&] {
        learn::GeneratorScope gen(seed_ach);
        torch::Tensor gidx;  // [n] indices into the flattened batch
        if (cfg.achiever.focused)
          gidx = sel.div(T, "floor") * T + (sel.remainder(T) + cfg.achiever.goal_offset).remainder(T);
        else
          gidx = learn::randomIndex(B * T, n, device);
        auto goals = embed.reshape({-1, E}).index_select(0, gidx);
        auto goal_deter = flat.deter.index_select(0, gidx);  // [n, D]
        auto cond = deterGoals() ? goal_deter : goals;        // the actor's and critic's goal input
        // Pure REINFORCE needs no gradient through the imagination.
        std::optional<torch::NoGradGuard> no_grad;
        if (cfg.achiever.reinforce >= 1) no_grad.emplace();
        auto traj = rssm().imagine(start, [&](const torch::Tensor& f) {
          return achiever->act(torch::cat({f, cond}, -1));
        }, H);
        const bool td_reward = cfg.achiever.reward == "temporal_distance";
        torch::Tensor reward, pred;
        // L2 distance of the imagined deters to the goal's deter; progress = how much closer a
        // trajectory ends than it starts.
        auto to_goal = (traj.state.deter - goal_deter.unsqueeze(0)).norm(2, -1);  // [H + 1, n]
        m_ach["achiever/progress"] = (to_goal[0] - to_goal[H]).mean().item<double>();
        m_ach["achiever/goal_distance"] = to_goal[0].mean().item<double>();
        if (cfg.achiever.focused && H == cfg.achiever.goal_offset) {
          // The same measure for the replay's own actions, imagined from the same starts (those
          // whose goal does not wrap round): how far the world model lets a perfect achiever get.
          torch::NoGradGuard ng;
          auto t = sel.remainder(T);
          auto keep = (t + H < T).nonzero().squeeze(1);
          if (keep.numel() > 0) {
            auto rows = sel.index_select(0, keep);
            auto steps = torch::arange(1, H + 1, rows.options());
            auto aidx = (rows.unsqueeze(1) + steps.unsqueeze(0)).reshape({-1});  // [k H]
            auto acts = in.action.reshape({B * T, -1}).index_select(0, aidx).view({rows.size(0), H, -1});
            auto end = rssm().imagineActions(select(start, keep), acts, true).deter.select(1, H - 1);
            auto g = goal_deter.index_select(0, keep);
            m_ach["achiever/replay_progress"] =
                (to_goal[0].index_select(0, keep) - (end - g).norm(2, -1)).mean().item<double>();
          }
        }
        if (cfg.achiever.reward == "deter") {
          reward = -to_goal.slice(0, 1, H + 1);
          torch::NoGradGuard ng;  // the embeddings only feed the temporal-distance model
          pred = wm->model()->embed_head->forward(traj.feat);
        } else {
          pred = wm->model()->embed_head->forward(traj.feat);  // [H + 1, n, E]
          auto later = pred.slice(0, 1, H + 1), goal = goals.unsqueeze(0).expand({H, n, E});
          reward = td_reward ? -td->forward(later, goal)
                             : F::cosine_similarity(later, goal, F::CosineSimilarityFuncOptions().dim(-1));
        }
        auto input = torch::cat({traj.feat, cond.unsqueeze(0).expand({H + 1, n, cond.size(1)})}, -1);
        no_grad.reset();
        for (const auto& [k, v] : achiever->update(input, reward, traj.action)) m_ach[k] = v;
        td_traj = pred.detach();
      };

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
      learn::TdPairs p = learn::temporalDistancePairs(td_traj, cfg.achiever.positives, cfg.achiever.negatives, rng);
      auto loss = (td->forward(p.a, p.b) - p.label).pow(2).mean();
      if (cfg.achiever.td_replay) {
        learn::TdPairs q = learn::sequenceTdPairs(embed, cfg.achiever.goal_offset, cfg.achiever.positives,
                                                  cfg.achiever.negatives, rng);
        loss = loss + (td->forward(q.a, q.b) - q.label).pow(2).mean();
      }
      auto r = td_opt->step(loss);
      m["temporal_distance/loss"] = r.loss;
    }
    lap("temporal_distance");
    recent_goals = deterGoals() ? flat.deter : embed.reshape({-1, E});
    ++updates;
    return m;
  }

  // --- acting ---

  torch::Tensor encodeImage(const Image& img) {
    if (img.empty()) throw InvalidInput("image is empty");
    Image x = resize(img, S, S);
    auto t = torch::from_blob(const_cast<std::uint8_t*>(x.data.data()), {1, 1, S, S, 3}, torch::kUInt8).clone().to(device);
    return wm->model()->encode(t).reshape({1, E});
  }

  void pickLandmark() {
    torch::NoGradGuard ng;
    const int H = cfg.imagine.horizon;
    lm_deters = landmarks->landmarkDeters();
    RssmState st = rssm().priorFromDeter(lm_deters, true);
    auto traj = rssm().imagine(st, [&](const torch::Tensor& f) { return explorer->act(f); }, H);
    auto x = torch::cat({traj.feat.slice(0, 0, H), traj.action.slice(0, 1, H + 1)}, -1);
    auto ret = explorer->meanReturn(traj.feat, ensemble->disagreement(x)).to(torch::kCPU).to(torch::kDouble);
    std::vector<double> c(ret.data_ptr<double>(), ret.data_ptr<double>() + N);
    double lo = *std::min_element(c.begin(), c.end()), sum = 0;
    for (double& v : c) sum += (v -= lo);
    if (!(sum > 0) || !std::isfinite(sum)) std::fill(c.begin(), c.end(), 1.0 / N);
    else for (double& v : c) v /= sum;
    curiosity = c;
    std::discrete_distribution<int> d(c.begin(), c.end());
    info.landmark = d(rng);
  }

  void setPhase(Phase p) {
    info.phase = p;
    info.phase_steps = 0;
  }

  std::vector<float> act(const Image& obs, bool is_first, bool sample) {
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
    latent = rssm().obsStep(latent, prev_action, embed, first, /*sample=*/true).post;
    auto feat = rssm().feat(latent);
    const StrategyConfig& st = cfg.strategy;
    torch::Tensor action;
    // The highway runs until the latent is within arrive_mse of its landmark or for `limit`
    // steps; returns true on the step it hands over.
    auto highwayDone = [&](int limit) {
      info.landmark_mse = (latent.deter[0] - lm_deters[info.landmark]).pow(2).mean().item<double>();
      if (info.landmark_mse >= st.arrive_mse && info.phase_steps < limit) return false;
      info.highway_arrived = info.landmark_mse < st.arrive_mse;
      return true;
    };

    if (goal_mode) {
      if (info.phase == Phase::Highway && highwayDone(st.highway_steps_eval)) {
        info.switch_step = info.phase_steps;
        setPhase(Phase::Achiever);
      }
      info.goal_distance = td->forward(wm->model()->embed_head->forward(feat), goal_embed).item<double>();
    } else {
      const bool lexa_explore = cfg.kind == "lexa_explore" && recent_goals.defined();
      if ((st.strategic_explore || lexa_explore) &&
          (steps_since_pick < 0 || steps_since_pick >= st.curious_every)) {
        steps_since_pick = 0;
        if (st.strategic_explore) {
          pickLandmark();
          setPhase(Phase::Highway);
        } else {
          std::uniform_int_distribution<int64_t> u(0, recent_goals.size(0) - 1);
          goal_cond = recent_goals[u(rng)].unsqueeze(0);
          setPhase(Phase::Achiever);
        }
      }
      if (steps_since_pick >= 0) ++steps_since_pick;
      if (info.phase == Phase::Highway && highwayDone(st.highway_steps_train)) setPhase(Phase::Explorer);
      if (info.phase == Phase::Achiever && info.phase_steps >= st.highway_steps_train) setPhase(Phase::Explorer);
    }
    switch (info.phase) {
      case Phase::Highway: {
        auto l = torch::full({1}, info.landmark, torch::TensorOptions().dtype(torch::kInt64).device(device));
        action = highway->act(torch::cat({feat, F::one_hot(l, N).to(torch::kFloat)}, -1), sample);
        break;
      }
      case Phase::Achiever: action = achiever->act(torch::cat({feat, goal_cond}, -1), sample); break;
      case Phase::Explorer: action = explorer->act(feat, sample); break;
    }
    if (!goal_mode && st.explore_noise > 0)
      action = (action + st.explore_noise * torch::randn_like(action)).clamp(-1, 1);
    ++info.phase_steps;
    prev_action = action;
    auto cpu = action.to(torch::kCPU).contiguous();
    return std::vector<float>(cpu.data_ptr<float>(), cpu.data_ptr<float>() + A);
  }

  void beginGoal(const Image& goal) {
    torch::NoGradGuard ng;
    goal_embed = encodeImage(goal);
    lm_deters = landmarks->landmarkDeters();
    // G-landmark: feed the goal image for a few zero-action steps, encode the posterior deter.
    RssmState s = rssm().initial(1);
    auto zero = torch::zeros({1, A}, torch::TensorOptions().device(device));
    for (int k = 0; k < std::max(1, cfg.strategy.goal_warmup); ++k) {
      auto first = torch::full({1}, k == 0 ? 1.0f : 0.0f, torch::TensorOptions().device(device));
      s = rssm().obsStep(s, zero, goal_embed, first, false).post;
    }
    info = ActInfo{};
    info.landmark = static_cast<int>(landmarks->assign(s.deter).item<int64_t>());
    goal_cond = deterGoals() ? s.deter : goal_embed;
    goal_mode = true;
    setPhase(cfg.strategy.strategic_achieve ? Phase::Highway : Phase::Achiever);
    if (!cfg.strategy.strategic_achieve) info.switch_step = 0;
  }

  std::string configText() const {
    YAML::Node root = YAML::Clone(run.root);
    root["world_model"] = learn::toYaml(run.world_model);
    root["agent"] = toYaml(cfg);
    YAML::Emitter e;
    e << root;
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
    w.module("ensemble", *ensemble);
    w.optimizer("ensemble", *ens_opt);
    w.module("temporal_distance", *td);
    w.optimizer("temporal_distance", *td_opt);
    highway->save(w);
    explorer->save(w);
    achiever->save(w);
    w.integer("updates", updates);
    w.rng("agent_rng", rng);
    w.write(path);
  }

  void load(const std::string& path) {
    learn::CheckpointReader r(path);
    if (r.text("format") != kFormat) throw DataError(path + ": not a dr_strategy agent checkpoint");
    YamlField stored = YamlField::parse(r.text("config"), path + " (stored config)");
    auto diff = learn::architectureDiff(learn::parseWorldModel(stored["world_model"]), run.world_model);
    auto adiff = agentArchitectureDiff(parseAgent(stored["agent"]), cfg);
    diff.insert(diff.end(), adiff.begin(), adiff.end());
    if (!diff.empty()) {
      std::string msg = "checkpoint was made with another architecture (checkpoint vs current):";
      for (const auto& d : diff) msg += "\n  " + d;
      throw ConfigError(path, msg);
    }
    r.module("world_model", *wm->model());
    r.optimizer("world_model", wm->optimizer());
    r.rng("wm_rng", wm->rng());
    r.module("landmarks", *landmarks);
    r.optimizer("landmarks", *lm_opt);
    r.module("ensemble", *ensemble);
    r.optimizer("ensemble", *ens_opt);
    r.module("temporal_distance", *td);
    r.optimizer("temporal_distance", *td_opt);
    highway->load(r);
    explorer->load(r);
    achiever->load(r);
    updates = r.integer("updates");
    r.rng("agent_rng", rng);
    has_latent = false;
    steps_since_pick = -1;
  }
};

Agent::Agent(const learn::RunConfig& run, const AgentConfig& cfg) : impl_(std::make_unique<Impl>(run, cfg)) {}
Agent::~Agent() = default;

Metrics Agent::update(const ReplayBuffer& replay) {
  if (impl_->trace_path.empty()) return impl_->update(replay);
  std::string path;
  std::swap(path, impl_->trace_path);
  torch::autograd::profiler::RecordProfile guard(path);
  return impl_->update(replay);
}
void Agent::traceNextUpdate(const std::string& path) { impl_->trace_path = path; }
std::int64_t Agent::updates() const { return impl_->updates; }

void Agent::beginExplore() {
  impl_->goal_mode = false;
  impl_->info = ActInfo{};
  impl_->steps_since_pick = -1;
  impl_->info.phase = Phase::Explorer;
}

void Agent::beginGoal(const Image& goal) { impl_->beginGoal(goal); }

std::vector<float> Agent::act(const Image& obs, bool is_first, bool sample) {
  return impl_->act(obs, is_first, sample);
}

const ActInfo& Agent::info() const { return impl_->info; }
std::vector<double> Agent::curiosity() const { return impl_->curiosity; }

std::vector<Image> Agent::landmarkImages() {
  torch::NoGradGuard ng;
  auto& I = *impl_;
  RssmState st = I.rssm().priorFromDeter(I.landmarks->landmarkDeters(), false);
  auto img = I.wm->model()->decode(I.rssm().feat(st));  // [N, 3, S, S] in [-0.5, 0.5]
  auto u8 = ((img + 0.5).clamp(0, 1) * 255).round().to(torch::kUInt8).permute({0, 2, 3, 1}).contiguous().to(torch::kCPU);
  std::vector<Image> out;
  for (int i = 0; i < I.N; ++i) {
    Image x(I.S, I.S);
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

int Agent::numLandmarks() const { return impl_->N; }
void Agent::save(const std::string& path) const { impl_->save(path); }
void Agent::load(const std::string& path) { impl_->load(path); }
std::string Agent::configText() const { return impl_->configText(); }
int Agent::imageSize() const { return impl_->S; }
int Agent::actionDim() const { return impl_->A; }
const AgentConfig& Agent::config() const { return impl_->cfg; }
learn::FidelityResult Agent::fidelity(const learn::ReplayRange& probe, const learn::ReplayRange& held,
                                      const learn::FidelitySpec& spec) {
  return learn::measureFidelity(*impl_->wm->model(), probe, held, spec);
}

}  // namespace drs::agent
