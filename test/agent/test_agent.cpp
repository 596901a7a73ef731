// The agent end to end on the tiny preset: updates, strategy state machine, determinism,
// checkpoints.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <sstream>

#include "dr_strategy/agent/agent.hpp"
#include "dr_strategy/agent/landmark_poses.hpp"
#include "dr_strategy/agent/run_dir.hpp"
#include "dr_strategy/core/error.hpp"
#include "dr_strategy/learn/checkpoint.hpp"
#include "dr_strategy/learn/wm_trainer.hpp"
#include "dr_strategy/learn/world_model.hpp"

using namespace drs;
using namespace drs::agent;

namespace {

std::pair<learn::RunConfig, AgentConfig> tiny(std::vector<std::string> overrides = {}) {
  learn::RunConfig run = learn::loadRunConfig("tiny", overrides);
  run.world_model.action_dim = 2;
  AgentConfig cfg = parseAgent(core::YamlField(run.root["agent"], "tiny", "agent"));
  return {run, cfg};
}

// A replay of a smooth synthetic stream: a bright square drifting with the action.
// A square wandering over a blank frame; with `poses`, its centre is recorded as each step's pose.
core::ReplayBuffer syntheticReplay(int image_size, int steps, unsigned seed, bool poses = false) {
  core::ReplayConfig rc;
  rc.image_size = image_size;
  rc.state_dim = poses ? 3 : 0;
  rc.action_dim = 2;
  rc.capacity = steps;
  rc.chunk = steps;
  core::ReplayBuffer r(rc);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-1, 1);
  double x = image_size / 2.0, y = image_size / 2.0;
  for (int i = 0; i < steps; ++i) {
    std::vector<float> a = {u(rng), u(rng)};
    x = std::min(image_size - 3.0, std::max(2.0, x + a[0]));
    y = std::min(image_size - 3.0, std::max(2.0, y + a[1]));
    core::Image img(image_size, image_size);
    for (int py = 0; py < image_size; ++py)
      for (int px = 0; px < image_size; ++px)
        if (std::abs(px - x) < 2 && std::abs(py - y) < 2) img.at(px, py)[0] = img.at(px, py)[1] = 255;
    r.add(img, i == 0 ? std::vector<float>{0, 0} : a, i == 0, false,
          poses ? std::vector<float>{static_cast<float>(x), static_cast<float>(y), 0} : std::vector<float>{});
  }
  return r;
}

}  // namespace

TEST(Agent, UpdatesEveryModuleWithFiniteMetrics) {
  auto [run, cfg] = tiny();
  Agent agent(run, cfg);
  auto replay = syntheticReplay(run.world_model.image_size, 400, 1);
  Metrics m = agent.update(replay);
  for (const char* k : {"wm/loss", "landmarks/recon_mse", "ensemble/loss", "highway/actor_loss",
                        "explorer/actor_loss", "achiever/actor_loss", "temporal_distance/loss"}) {
    ASSERT_TRUE(m.count(k)) << k;
    EXPECT_TRUE(std::isfinite(m[k])) << k;
  }
  EXPECT_EQ(agent.updates(), 1);
  for (const char* k : {"achiever/progress", "achiever/goal_distance", "achiever/replay_progress"}) {
    ASSERT_TRUE(m.count(k)) << k;
    EXPECT_TRUE(std::isfinite(m[k])) << k;
  }
  EXPECT_GT(m["achiever/goal_distance"], 0);
}

TEST(Agent, AchieverRewardOptionsGiveFiniteUpdates) {
  auto replay = syntheticReplay(16, 400, 4);
  // The alternative rewards, and REINFORCE (mixed, and alone without gradients through imagination).
  const std::vector<std::vector<std::string>> variants = {{"agent.achiever.reward=cosine"},
                                                          {"agent.achiever.reward=deter"},
                                                          {"agent.achiever.reinforce=0.5"},
                                                          {"agent.achiever.reinforce=1", "agent.achiever.reward=deter"},
                                                          {"agent.achiever.goal_embed=predicted"},
                                                          {"agent.achiever.td_replay=true", "agent.achiever.td_imagined=false"}};
  for (const auto& v : variants) {
    auto [run, cfg] = tiny(v);
    const std::string r = v.back();
    Agent agent(run, cfg);
    Metrics m = agent.update(replay);
    for (const char* k : {"achiever/actor_loss", "achiever/reward", "achiever/progress", "temporal_distance/loss"})
      EXPECT_TRUE(std::isfinite(m[k])) << r << " " << k;
    if (m.count("achiever/td_own")) {
      EXPECT_TRUE(std::isfinite(m["achiever/td_own"] + m["achiever/td_goal"])) << r;
    }
  }
  EXPECT_THROW(tiny({"agent.achiever.reward=distance"}), core::ConfigError);
  EXPECT_THROW(tiny({"agent.achiever.reinforce=2"}), core::ConfigError);
  EXPECT_THROW(tiny({"agent.achiever.goal_embed=decoder"}), core::ConfigError);
  EXPECT_THROW(tiny({"agent.achiever.td_imagined=false"}), core::ConfigError);  // no pairs left to learn from
}

TEST(Agent, SameSeedSameUpdatesAndActions) {
  // Agents share torch's global generator (seeded at construction), so runs are compared one
  // after the other, as two processes would run them.
  auto [run, cfg] = tiny();
  auto replay = syntheticReplay(run.world_model.image_size, 400, 2);
  auto once = [&](std::vector<std::vector<float>>& actions) {
    Agent a(run, cfg);
    Metrics m;
    for (int i = 0; i < 3; ++i) m = a.update(replay);
    a.beginExplore();
    core::Image img(run.world_model.image_size, run.world_model.image_size);
    for (int i = 0; i < 20; ++i) actions.push_back(a.act(img, i == 0));
    return m;
  };
  std::vector<std::vector<float>> aa, ab;
  Metrics ma = once(aa), mb = once(ab);
  EXPECT_EQ(ma["wm/loss"], mb["wm/loss"]);
  EXPECT_EQ(ma["achiever/return"], mb["achiever/return"]);
  EXPECT_EQ(aa, ab);
  // Another seed gives another run.
  run.seed = 5;
  std::vector<std::vector<float>> ac;
  Metrics mc = once(ac);
  EXPECT_NE(ma["wm/loss"], mc["wm/loss"]);
}

TEST(Agent, PolicyPhasesSideBySideGiveTheSameUpdateAsOneAfterTheOther) {
  // With 2 threads the explorer learns on a second thread while the highway and the achiever
  // learn on the first; a profiled update runs them one after the other. Same numbers either way,
  // up to float rounding: side by side each phase runs on one thread, one after the other on two.
  auto [run, cfg] = tiny();
  ASSERT_GE(run.threads, 2);
  auto replay = syntheticReplay(run.world_model.image_size, 400, 3);
  const auto trace = (std::filesystem::temp_directory_path() / "drs_side_by_side_trace.json").string();
  auto once = [&](bool profiled) {
    Agent a(run, cfg);
    Metrics m = a.update(replay);
    if (profiled) a.traceNextUpdate(trace);
    return std::make_pair(m, a.update(replay));
  };
  auto [side1, side2] = once(false);
  auto [side1b, sequential] = once(true);
  EXPECT_TRUE(std::filesystem::exists(trace));
  std::filesystem::remove(trace);
  ASSERT_EQ(side1["wm/loss"], side1b["wm/loss"]);
  EXPECT_EQ(side2["policies/side_by_side"], 1.0);
  EXPECT_EQ(sequential["policies/side_by_side"], 0.0);
  int compared = 0;
  for (const auto& [k, v] : side2) {
    if (k.rfind("time/", 0) == 0 || k == "policies/side_by_side") continue;
    ASSERT_TRUE(sequential.count(k)) << k;
    EXPECT_NEAR(v, sequential[k], 1e-4 * (1 + std::abs(v))) << k;
    ++compared;
  }
  EXPECT_GT(compared, 20);
  for (const char* k : {"highway/return", "explorer/return", "achiever/return"}) EXPECT_TRUE(side2.count(k)) << k;
  // actor_critic.side_by_side false (the paper preset, for memory) runs them one after the
  // other without a profiler, with the same numbers.
  auto [run2, cfg2] = tiny({"agent.actor_critic.side_by_side=false"});
  ASSERT_FALSE(cfg2.ac.side_by_side);
  Agent off(run2, cfg2);
  Metrics first = off.update(replay);
  EXPECT_EQ(first["policies/side_by_side"], 0.0);
  EXPECT_EQ(side1["policies/side_by_side"], 1.0);
  EXPECT_NEAR(first["achiever/return"], side1["achiever/return"], 1e-4 * (1 + std::abs(side1["achiever/return"])));
  EXPECT_NEAR(first["explorer/return"], side1["explorer/return"], 1e-4 * (1 + std::abs(side1["explorer/return"])));
}

namespace {
// Every metric of the tiny preset's first updates and the actions that follow, exploring and
// reaching a goal: what the agent learned, as numbers.
std::vector<std::pair<std::string, double>> tinyRunNumbers() {
  auto [run, cfg] = tiny();
  auto replay = syntheticReplay(run.world_model.image_size, 400, 6);
  Agent a(run, cfg);
  std::vector<std::pair<std::string, double>> out;
  for (int i = 0; i < 4; ++i)
    for (const auto& [k, v] : a.update(replay))
      if (k.rfind("time/", 0) != 0) out.emplace_back("update" + std::to_string(i) + "/" + k, v);
  const int S = run.world_model.image_size;
  core::Image obs(S, S), goal(S, S);
  for (int p = 0; p < 3; ++p) goal.at(3 + p, 4)[0] = goal.at(3 + p, 4)[1] = 255;
  auto acts = [&](const std::string& what, int steps) {
    for (int i = 0; i < steps; ++i) {
      const auto action = a.act(obs, i == 0);
      for (std::size_t j = 0; j < action.size(); ++j)
        out.emplace_back(what + std::to_string(i) + "/" + std::to_string(j), action[j]);
    }
  };
  a.beginExplore();
  acts("explore", 12);
  a.beginGoal(goal);
  acts("goal", 12);
  return out;
}
}  // namespace

TEST(Agent, TinyPresetLearnsTheStoredNumbers) {
  // Speed work must not change what is learned: the same seed gives the numbers that the code of
  // 2026-12-17 (before the imagination and actor-loss speed changes) computed, up to float
  // rounding. Regenerate only for a change that is meant to alter learning, and say so:
  //   DRS_WRITE_AGENT_NUMBERS=FILE test_agent --gtest_filter=Agent.TinyPresetLearnsTheStoredNumbers
  const auto got = tinyRunNumbers();
  if (const char* w = std::getenv("DRS_WRITE_AGENT_NUMBERS")) {
    std::ofstream f(w);
    f.precision(9);
    for (const auto& [k, v] : got) f << k << " " << v << "\n";
    GTEST_SKIP() << "wrote " << got.size() << " numbers to " << w;
  }
  const char* src = std::getenv("DRS_SOURCE_DIR");
  ASSERT_NE(src, nullptr) << "DRS_SOURCE_DIR is set by ctest";
  std::ifstream f(std::string(src) + "/test/data/agent_numbers_tiny.txt");
  ASSERT_TRUE(f.good());
  std::map<std::string, double> want;
  std::string k;
  double v;
  while (f >> k >> v) want[k] = v;
  // Every stored number must come out again; a metric added since (a new diagnostic) may not
  // be stored, but then it changes no stored number either.
  std::map<std::string, double> have(got.begin(), got.end());
  ASSERT_GE(want.size(), 196u);
  for (const auto& [key, value] : want) {
    ASSERT_TRUE(have.count(key)) << key << " is no longer computed";
    EXPECT_NEAR(have[key], value, 1e-3 * (1 + std::abs(value))) << key;
  }
}

TEST(Agent, HighwaySwitchesToTheAchieverAtTheThresholdOrAtTL) {
  // Threshold so high that the highway arrives at once: the achiever takes over on step 0.
  auto [run, cfg] = tiny();
  cfg.strategy.arrive_mse = 1e9;
  Agent a(run, cfg);
  core::Image goal(run.world_model.image_size, run.world_model.image_size);
  a.beginGoal(goal);
  EXPECT_EQ(a.info().phase, core::Phase::Highway);
  a.act(goal, true, false);
  EXPECT_EQ(a.info().phase, core::Phase::Achiever);
  EXPECT_EQ(a.info().switch_step, 0);
  EXPECT_TRUE(a.info().highway_arrived);
  // Threshold 0: the highway runs exactly T_L steps.
  cfg.strategy.arrive_mse = 0.0;
  Agent b(run, cfg);
  b.beginGoal(goal);
  const int tl = cfg.strategy.highway_steps_eval;
  for (int i = 0; i < tl; ++i) {
    b.act(goal, i == 0, false);
    ASSERT_EQ(b.info().phase, core::Phase::Highway) << i;
  }
  b.act(goal, false, false);
  EXPECT_EQ(b.info().phase, core::Phase::Achiever);
  EXPECT_EQ(b.info().switch_step, tl);
  EXPECT_FALSE(b.info().highway_arrived);
  // Without strategic achievement the achiever drives from the start.
  cfg.strategy.strategic_achieve = false;
  Agent c(run, cfg);
  c.beginGoal(goal);
  c.act(goal, true, false);
  EXPECT_EQ(c.info().phase, core::Phase::Achiever);
}

TEST(Agent, ExplorationPicksLandmarksByCuriosityThenExplores) {
  auto [run, cfg] = tiny();
  cfg.strategy.arrive_mse = 0.0;  // never arrives: highway for T_L steps, then explorer
  Agent a(run, cfg);
  auto replay = syntheticReplay(run.world_model.image_size, 400, 3);
  a.update(replay);
  a.beginExplore();
  core::Image img(run.world_model.image_size, run.world_model.image_size);
  a.act(img, true);
  EXPECT_EQ(a.info().phase, core::Phase::Highway);
  auto c = a.curiosity();
  ASSERT_EQ(static_cast<int>(c.size()), a.numLandmarks());
  double sum = 0;
  for (double v : c) {
    EXPECT_GE(v, 0.0);
    sum += v;
  }
  EXPECT_NEAR(sum, 1.0, 1e-6);
  for (int i = 0; i < cfg.strategy.highway_steps_train; ++i) a.act(img, false);
  EXPECT_EQ(a.info().phase, core::Phase::Explorer);
}

TEST(Agent, UnstickHoldsARandomActionAfterStillImagesWhileExploringOnly) {
  auto [run, cfg] = tiny();
  cfg.strategy.unstick = 3;
  cfg.strategy.unstick_steps = 5;
  auto replay = syntheticReplay(run.world_model.image_size, 400, 3);
  const int S = run.world_model.image_size;
  core::Image still(S, S), other(S, S);
  for (int y = 0; y < S; ++y) other.at(y, y)[1] = 200;
  // Exploring in front of an unchanging image: three policy steps, then five of one random action,
  // and as the image still did not change, five of another.
  Agent a(run, cfg);
  a.update(replay);
  a.beginExplore();
  std::vector<std::vector<float>> acts;
  for (int i = 0; i < 13; ++i) {
    acts.push_back(a.act(still, i == 0));
    EXPECT_EQ(a.info().recovering, i >= 3) << i;
    for (float v : acts.back()) {
      EXPECT_GE(v, -1.0f);
      EXPECT_LE(v, 1.0f);
    }
  }
  for (int i = 4; i < 8; ++i) EXPECT_EQ(acts[i], acts[3]) << i;
  for (int i = 9; i < 13; ++i) EXPECT_EQ(acts[i], acts[8]) << i;
  EXPECT_NE(acts[8], acts[3]);
  // A new episode starts the count again.
  a.act(still, true);
  EXPECT_FALSE(a.info().recovering);
  // Images that change never trigger it; nor does an unchanging one in goal mode, or unstick 0.
  for (int i = 0; i < 12; ++i) {
    a.act(i % 2 ? still : other, false);
    EXPECT_FALSE(a.info().recovering) << i;
  }
  a.beginGoal(still);
  for (int i = 0; i < 12; ++i) {
    a.act(still, i == 0);
    EXPECT_FALSE(a.info().recovering) << i;
  }
  cfg.strategy.unstick = 0;
  Agent b(run, cfg);
  b.update(replay);
  b.beginExplore();
  for (int i = 0; i < 12; ++i) {
    b.act(still, i == 0);
    EXPECT_FALSE(b.info().recovering) << i;
  }
}

TEST(Agent, CheckpointRoundTripAndArchitectureCheck) {
  auto [run, cfg] = tiny();
  auto replay = syntheticReplay(run.world_model.image_size, 400, 4);
  Agent a(run, cfg);
  a.update(replay);
  const std::string path = (std::filesystem::temp_directory_path() / "drs_agent_test.pt").string();
  a.save(path);
  Metrics ma = a.update(replay);
  // A new agent from the checkpoint continues exactly as `a` did (optimizers and RNGs restored).
  Agent b(run, cfg);
  b.load(path);
  EXPECT_EQ(b.updates(), 1);
  Metrics mb = b.update(replay);
  EXPECT_EQ(ma["wm/loss"], mb["wm/loss"]);
  EXPECT_EQ(ma["highway/actor_loss"], mb["highway/actor_loss"]);
  // Another architecture is refused, naming the field.
  AgentConfig other = cfg;
  other.landmarks.codes = 16;
  Agent c(run, other);
  try {
    c.load(path);
    FAIL() << "no throw";
  } catch (const core::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("landmarks.codes"), std::string::npos) << e.what();
  }
  EXPECT_THROW(b.load("/nonexistent/ckpt.pt"), std::exception);
}

namespace {
// The world model stored in checkpoint `path` (an agent's or train-wm's).
learn::WorldModel storedWorldModel(const learn::RunConfig& run, const std::string& path) {
  learn::WorldModel m(run.world_model);
  learn::CheckpointReader r(path);
  r.module("world_model", *m);
  return m;
}
core::Image frameOf(const core::ReplayBuffer& r, std::uint64_t g) {
  core::Image img(r.config().image_size, r.config().image_size);
  std::memcpy(img.data.data(), r.frame(g), r.frameBytes());
  return img;
}
bool sameParameters(const torch::nn::Module& a, const torch::nn::Module& b) {
  auto pa = a.parameters(), pb = b.parameters();
  if (pa.size() != pb.size()) return false;
  for (size_t i = 0; i < pa.size(); ++i)
    if (!torch::equal(pa[i], pb[i])) return false;
  return true;
}
}  // namespace

TEST(Agent, AchieverScopeTrainsTheAchieverAloneOnAFrozenWorldModel) {
  auto [run, cfg] = tiny();
  auto replay = syntheticReplay(run.world_model.image_size, 400, 5);
  Agent a(run, cfg);
  a.update(replay);
  const auto dir = std::filesystem::temp_directory_path();
  const std::string before = (dir / "drs_scope_before.pt").string(), after = (dir / "drs_scope_after.pt").string();
  a.save(before);
  const core::Image goal = frameOf(replay, replay.begin() + 50), obs = frameOf(replay, replay.begin() + 40);
  auto action = [&] {  // the achiever's mean action from a fresh latent, the posterior's draw fixed
    torch::manual_seed(3);
    a.beginGoal(goal, true);
    return a.act(obs, true, false);
  };
  const std::vector<float> a1 = action();
  for (int i = 0; i < 3; ++i) {
    Metrics m = a.update(replay, UpdateScope::Achiever);
    for (const char* k : {"achiever/actor_loss", "achiever/critic_loss", "temporal_distance/loss"}) {
      ASSERT_TRUE(m.count(k)) << k;
      EXPECT_TRUE(std::isfinite(m[k])) << k;
    }
    for (const char* k : {"wm/loss", "landmarks/recon_mse", "ensemble/loss", "highway/actor_loss", "explorer/actor_loss"})
      EXPECT_FALSE(m.count(k)) << k << " was trained";
  }
  EXPECT_EQ(a.updates(), 4);
  a.save(after);
  EXPECT_TRUE(sameParameters(*storedWorldModel(run, before), *storedWorldModel(run, after)));
  EXPECT_NE(action(), a1) << "the achiever did not change";
  // The landmarks stayed too: their decoded images are the same as from the earlier checkpoint.
  Agent b(run, cfg);
  b.load(before);
  const auto la = a.landmarkImages(), lb = b.landmarkImages();
  ASSERT_EQ(la.size(), lb.size());
  for (size_t i = 0; i < la.size(); ++i) EXPECT_EQ(la[i].data, lb[i].data) << "landmark " << i;
}

TEST(Agent, ReplayCloningLearnsTheActionsThatReachedTheGoals) {
  // achiever.replay_bc: the actor also fits the replay's actions towards the states they led to.
  // Here each frame shows the square where the action that led to it put it, so the goal frame
  // (one step ahead) tells the action. A Normal that ignores the goal can fit the uniform
  // actions no better than 2 x 0.5 log(2 pi e / 3) = 1.74 nats; learning from the goal must.
  auto [run, cfg] = tiny({"agent.achiever.replay_bc=10", "agent.achiever.goal_offset=1",
                          "agent.actor_critic.actor_opt.lr=3.0e-3"});
  const int n = run.world_model.image_size;
  core::ReplayConfig rc;
  rc.image_size = n;
  rc.action_dim = 2;
  rc.capacity = rc.chunk = 400;
  core::ReplayBuffer replay(rc);
  std::mt19937 rng(6);
  std::uniform_real_distribution<float> u(-1, 1);
  for (int i = 0; i < 400; ++i) {
    const std::vector<float> a = {u(rng), u(rng)};
    const double x = n / 2.0 + a[0] * (n / 2.0 - 3), y = n / 2.0 + a[1] * (n / 2.0 - 3);
    core::Image img(n, n);
    for (int py = 0; py < n; ++py)
      for (int px = 0; px < n; ++px)
        if (std::abs(px - x) < 2 && std::abs(py - y) < 2) img.at(px, py)[0] = img.at(px, py)[1] = 255;
    replay.add(img, a, i == 0, false);
  }
  Agent a(run, cfg);
  a.update(replay);
  double first = 0, last = 0;
  const int updates = 40;
  for (int i = 0; i < updates; ++i) {
    Metrics m = a.update(replay, UpdateScope::Achiever);
    ASSERT_TRUE(m.count("achiever/bc_nll"));
    if (i < 3) first += m["achiever/bc_nll"] / 3;
    if (i >= updates - 5) last += m["achiever/bc_nll"] / 5;
  }
  EXPECT_LT(last, 1.6) << "first " << first << " last " << last;
  auto [run0, cfg0] = tiny();
  Agent b(run0, cfg0);
  EXPECT_FALSE(b.update(replay).count("achiever/bc_nll")) << "off by default (the paper)";
}

TEST(Agent, DistillationFitsTheGradientPlannersActions) {
  // achiever.distill: the actor also fits the gradient planner's plans from imagination starts
  // to their goals. Its likelihood of the plans' actions must rise with training (here from
  // about 2.3 to about 1.7 nats while the actor also learns from its rewards).
  auto [run, cfg] = tiny({"agent.achiever.distill=10", "agent.achiever.distill_starts=16",
                          "agent.achiever.plan_candidates=8", "agent.achiever.plan_iters=4",
                          "agent.actor_critic.actor_opt.lr=3.0e-3"});
  auto replay = syntheticReplay(run.world_model.image_size, 400, 6);
  Agent a(run, cfg);
  for (int i = 0; i < 3; ++i) a.update(replay);
  double first = 0, last = 0, plan = 0, own = 0;
  const int updates = 120;
  for (int i = 0; i < updates; ++i) {
    Metrics m = a.update(replay, UpdateScope::Achiever);
    ASSERT_TRUE(m.count("achiever/distill_nll") && m.count("achiever/distill_cost") &&
                m.count("achiever/distill_own_cost") && m.count("achiever/distill_shift"));
    ASSERT_TRUE(std::isfinite(m["achiever/distill_nll"]));
    if (i < 5) first += m["achiever/distill_nll"] / 5;
    if (i >= updates - 20) last += m["achiever/distill_nll"] / 20;
    plan += m["achiever/distill_cost"] / updates;
    own += m["achiever/distill_own_cost"] / updates;
  }
  EXPECT_LT(last, first - 0.2) << "first " << first << " last " << last;
  EXPECT_LT(plan, own) << "the search improves on the actor's own actions";
  auto [run0, cfg0] = tiny();
  Agent b(run0, cfg0);
  EXPECT_FALSE(b.update(replay).count("achiever/distill_nll")) << "off by default (the paper)";
}

TEST(Agent, LoadWorldModelTakesATrainWmOrAnAgentCheckpointAndRefusesOthers) {
  auto [run, cfg] = tiny();
  auto replay = syntheticReplay(run.world_model.image_size, 400, 6);
  const auto dir = std::filesystem::temp_directory_path();
  const std::string wm_path = (dir / "drs_wm_only.pt").string(), agent_path = (dir / "drs_wm_agent.pt").string();
  learn::RunConfig wm_run = run;
  wm_run.seed = 42;  // other weights than the agent's own
  learn::WorldModelTrainer t(wm_run);
  t.update(replay);
  t.save(wm_path);
  Agent a(run, cfg);
  a.loadWorldModel(wm_path);
  a.save(agent_path);
  EXPECT_TRUE(sameParameters(*storedWorldModel(run, wm_path), *storedWorldModel(run, agent_path)));
  // Another architecture is refused naming the field; an agent checkpoint is not a world model's.
  auto [other, other_cfg] = tiny({"world_model.rssm.deter=32"});
  Agent c(other, other_cfg);
  try {
    c.loadWorldModel(wm_path);
    FAIL() << "no throw";
  } catch (const core::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("rssm.deter"), std::string::npos) << e.what();
  }
  // An agent's checkpoint gives its world model (drs train-achiever --wm AGENT_RUN).
  Agent d(run, cfg);
  d.loadWorldModel(agent_path);
  const std::string d_path = (dir / "drs_wm_agent_d.pt").string();
  d.save(d_path);
  EXPECT_TRUE(sameParameters(*storedWorldModel(run, wm_path), *storedWorldModel(run, d_path)));
  const std::string junk = (dir / "drs_wm_junk.pt").string();
  std::ofstream(junk) << "not a checkpoint";
  EXPECT_THROW(a.loadWorldModel(junk), core::DataError);
}

TEST(Agent, RefusesTheTwoFrameEncoderWithTheReason) {
  auto [run, cfg] = tiny({"world_model.encoder.frames=2"});
  try {
    Agent a(run, cfg);
    FAIL() << "no throw";
  } catch (const core::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("encoder.frames"), std::string::npos) << e.what();
  }
}

TEST(Agent, StoredConfigWithTheOldReplayChunkFieldLoadsWithItsValue) {
  // A run directory's config.yaml from before replay.chunk was the one field.
  YAML::Node doc = YAML::Clone(tiny().first.root);
  doc["agent"]["train"]["replay_chunk"] = doc["replay"]["chunk"].as<int>();
  const std::string path = ::testing::TempDir() + "/old_agent_config.yaml";
  {
    std::ofstream f(path);
    f << YAML::Dump(doc);
  }
  auto [run, cfg] = storedConfigs(path, {"replay.chunk=30"});
  EXPECT_EQ(run.replay.chunk, 30u);
  EXPECT_EQ(storedConfigs(path).first.replay.chunk, tiny().first.replay.chunk);
  EXPECT_FALSE(toYaml(cfg)["train"]["replay_chunk"].IsDefined());
}

TEST(AgentConfig, EveryFieldRoundTripsAndUnknownOrBadFieldsAreNamed) {
  // The section written out parses back to the same section, every field included.
  AgentConfig c = tiny().second;
  c.achiever.reward = "cosine";
  c.achiever.td_opt.lr = 1.25e-3;
  c.highway.knn_block = 17;
  c.train.fidelity_every = 123;
  const YAML::Node n = toYaml(c);
  EXPECT_EQ(YAML::Dump(toYaml(parseAgent(core::YamlField(n, "t", "agent")))), YAML::Dump(n));
  EXPECT_EQ(n["achiever"]["td_opt"]["lr"].as<double>(), 1.25e-3);
  const auto error = [](const std::string& text) -> std::string {
    try {
      parseAgent(core::YamlField(YAML::Load(text), "t", "agent"));
    } catch (const core::ConfigError& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_NE(error("{achiever: {bogus: 1}}").find("bogus"), std::string::npos) << error("{achiever: {bogus: 1}}");
  EXPECT_NE(error("{bogus: {}}").find("bogus"), std::string::npos);
  EXPECT_NE(error("{imagine: {starts: -1}}").find("agent.imagine.starts"), std::string::npos);
  EXPECT_NE(error("{achiever: {reward: foo}}").find("expected temporal_distance, cosine or deter"), std::string::npos);
  EXPECT_NE(error("{achiever: {td_opt: {lr: 2}}}").find("agent.achiever.td_opt.lr"), std::string::npos)
      << error("{achiever: {td_opt: {lr: 2}}}");
  EXPECT_NE(error("{explorer: {members: 1}}").find("2 members"), std::string::npos);
  EXPECT_NE(error("{achiever: {td_imagined: false}}").find("td_replay"), std::string::npos);
  EXPECT_EQ(error("{achiever: {td_imagined: false, td_replay: true}}"), "");
  EXPECT_NE(error("{kind: nope}").find("unknown agent"), std::string::npos);
}

TEST(Agent, SavedConfigHoldsTheRunsOwnSeed) {
  // train-achiever on a world model trained with seed 1 runs with its own --seed (0 here): the
  // saved config must say 0, not the seed its document was loaded with.
  auto [run, cfg] = tiny({"seed=1"});
  run.seed = 0;
  const YAML::Node saved = savedConfig(run, cfg);
  EXPECT_EQ(saved["seed"].as<int>(), 0);
  EXPECT_EQ(saved["agent"]["achiever"]["reward"].as<std::string>(), cfg.achiever.reward);
  EXPECT_EQ(saved["world_model"]["image_size"].as<int>(), run.world_model.image_size);
  // What the agent writes to config.yaml is this document.
  Agent agent(run, cfg);
  EXPECT_EQ(YAML::Load(agent.configText())["seed"].as<int>(), 0);
}

TEST(LandmarkPoses, MeansSurviveASaveAndBadFilesAreRefused) {
  LandmarkPoses p(3);
  p.add(0, {1.0, 2.0, 0.5});
  p.add(0, {3.0, 4.0, 0.0});
  p.add(2, {-1.0, 5.0, 0.0});
  p.add(-1, {9.0, 9.0, 0.0});  // before the first act(): ignored
  p.add(3, {9.0, 9.0, 0.0});
  EXPECT_EQ(p.total(), 3u);
  EXPECT_EQ(p.inUse(), 2);
  const std::string path = (std::filesystem::temp_directory_path() / "drs_test_landmark_poses.yaml").string();
  p.save(path);
  LandmarkPoses q = LandmarkPoses::load(path);
  ASSERT_EQ(q.size(), 3);
  EXPECT_EQ(q.count(0), 2u);
  EXPECT_EQ(q.count(1), 0u);
  EXPECT_DOUBLE_EQ(q.mean(0).x, 2.0);
  EXPECT_DOUBLE_EQ(q.mean(0).y, 3.0);
  EXPECT_DOUBLE_EQ(q.mean(2).y, 5.0);
  std::ofstream(path) << "sum_x: [1, 2]\nsum_y: [1]\ncount: [1, 1]\n";
  EXPECT_THROW(LandmarkPoses::load(path), core::ConfigError);
  std::filesystem::remove(path);
}

TEST(Agent, CuriosityComputedForServingLeavesTheRunUnchanged) {
  auto [run, cfg] = tiny();
  auto replay = syntheticReplay(run.world_model.image_size, 400, 3);
  auto once = [&](bool compute, std::vector<double>* curiosity) {
    Agent a(run, cfg);
    a.update(replay);
    if (compute) *curiosity = a.computeCuriosity();
    a.beginExplore();
    std::vector<std::vector<float>> actions;
    core::Image img(run.world_model.image_size, run.world_model.image_size);
    for (int i = 0; i < 10; ++i) actions.push_back(a.act(img, i == 0));
    return actions;
  };
  std::vector<double> c;
  const auto plain = once(false, nullptr);
  const auto with = once(true, &c);
  ASSERT_EQ(static_cast<int>(c.size()), Agent(run, cfg).numLandmarks());
  double sum = 0;
  for (double v : c) {
    EXPECT_GE(v, 0.0);
    sum += v;
  }
  EXPECT_NEAR(sum, 1.0, 1e-9);
  EXPECT_EQ(plain, with);
}

TEST(Agent, ACompassModelActsOnTheYawAndThePapersIgnoresIt) {
  auto actions = [](const std::vector<std::string>& set, double yaw) {
    auto [run, cfg] = tiny(set);
    Agent a(run, cfg);
    auto replay = syntheticReplay(run.world_model.image_size, 400, 1);  // no yaw kept: unknown
    Metrics m = a.update(replay);
    EXPECT_TRUE(std::isfinite(m["wm/loss"]));
    a.beginExplore();
    core::Image img(run.world_model.image_size, run.world_model.image_size);
    torch::manual_seed(5);  // the posterior is sampled
    return a.act(img, true, false, yaw);
  };
  EXPECT_NE(actions({"world_model.compass=true"}, 0.0), actions({"world_model.compass=true"}, 2.0));
  EXPECT_EQ(actions({}, 0.0), actions({}, 2.0));
}

// The planners (achiever.planner: cem, gradient) act in goal mode by searching the model's imagination:
// its actions are in range and depend on the goal image; in exploration the policy acts. Both
// targets (achiever.plan_target: the goal's latent deter, or the goal image's embedding against
// the embedding head's predictions) steer them, each its own way; near_embed takes the deter's
// until the frame looks like the goal (its embedding within near_embed_distance), then the embedding's.
TEST(Agent, ThePlannersActTowardsTheGoalTheyWereGiven) {
  std::map<std::string, std::vector<float>> by_target;
  // near_embed with a distance nothing reaches is deter, with one everything is within is embed.
  const std::vector<std::pair<std::string, std::string>> targets = {
      {"deter", "deter"}, {"embed", "embed"}, {"near_embed", "0"}, {"near_embed", "1e9"}};
  for (const auto& [target, within] : targets)
  for (const std::string planner : {"cem", "gradient"}) {
    SCOPED_TRACE(planner + " " + target + " " + within);
    auto [run, cfg] = tiny({"agent.achiever.planner=" + planner, "agent.achiever.plan_candidates=16",
                            "agent.achiever.plan_target=" + target,
                            "agent.achiever.near_embed_distance=" + (target == "near_embed" ? within : "6")});
    Agent a(run, cfg);
    auto replay = syntheticReplay(run.world_model.image_size, 400, 1);
    a.update(replay);
    const int S = run.world_model.image_size;
    core::Image obs(S, S), dark(S, S), bright(S, S);
    for (auto& v : bright.data) v = 250;
    for (std::size_t i = 0; i < dark.data.size(); i += 3) dark.data[i] = 200;  // red
    auto planned = [&](const core::Image& goal) {
      a.beginGoal(goal, /*achiever_only=*/true);
      torch::manual_seed(7);
      return a.act(obs, true, false);
    };
    const auto to_bright = planned(bright), to_dark = planned(dark);
    ASSERT_EQ(to_bright.size(), static_cast<std::size_t>(run.world_model.action_dim));
    for (float v : to_bright) EXPECT_TRUE(v >= -1.0f && v <= 1.0f) << v;
    EXPECT_NE(to_bright, to_dark);
    EXPECT_EQ(planned(bright), to_bright);  // the same goal and seed: the same plan
    EXPECT_EQ(a.info().phase, core::Phase::Achiever);
    EXPECT_GT(a.info().goal_image_distance, 0);  // the blank frame is not the goal image
    if (planner == "gradient") by_target[target == "near_embed" ? target + within : target] = to_bright;
  }
  EXPECT_NE(by_target["deter"], by_target["embed"]);  // another cost, another plan from the same draws
  EXPECT_EQ(by_target["near_embed0"], by_target["deter"]);
  EXPECT_EQ(by_target["near_embed1e9"], by_target["embed"]);
}

// In goal mode the agent reports how alike its frame and the goal image are (encoder embeddings):
// nothing between a frame and itself.
TEST(Agent, TheGoalImageDistanceIsZeroAtTheGoalImageItself) {
  auto [run, cfg] = tiny({"agent.achiever.planner=gradient", "agent.achiever.plan_candidates=8"});
  Agent a(run, cfg);
  const int S = run.world_model.image_size;
  core::Image goal(S, S), other(S, S);
  for (auto& v : goal.data) v = 250;
  a.beginGoal(goal, /*achiever_only=*/true);
  a.act(goal, true, false);
  EXPECT_EQ(a.info().goal_image_distance, 0);
  a.act(other, false, false);
  EXPECT_GT(a.info().goal_image_distance, 0);
}

// achiever.plan_warm: each search starts from the last plan, shifted one step; a new goal
// forgets it. Off, the second step's search is the same as if it were the first.
TEST(Agent, WarmPlansCarryTheLastPlanToTheNextStepUntilANewGoal) {
  for (const std::string planner : {"cem", "gradient"}) {
    SCOPED_TRACE(planner);
    auto secondActs = [&](bool warm) {
      auto [run, cfg] = tiny({"agent.achiever.planner=" + planner, "agent.achiever.plan_candidates=16",
                              std::string("agent.achiever.plan_warm=") + (warm ? "true" : "false")});
      Agent a(run, cfg);
      auto replay = syntheticReplay(run.world_model.image_size, 400, 1);
      a.update(replay);
      const int S = run.world_model.image_size;
      core::Image obs(S, S), goal(S, S);
      for (auto& v : goal.data) v = 250;
      std::vector<std::vector<float>> out;
      for (int trial = 0; trial < 2; ++trial) {
        a.beginGoal(goal, /*achiever_only=*/true);
        torch::manual_seed(7);
        a.act(obs, true, false);
        torch::manual_seed(8);
        out.push_back(a.act(obs, false, false));
      }
      return out;
    };
    const auto cold = secondActs(false), warm = secondActs(true);
    EXPECT_NE(cold[0], warm[0]);   // the second step started from the first step's plan
    EXPECT_EQ(warm[0], warm[1]);   // a new goal forgot it: the same seeds, the same acts
    EXPECT_EQ(cold[0], cold[1]);
  }
}

// agent.route.goal replay: a goal image is placed at the graph's replay state whose frame the
// encoder embeds nearest it. It needs the graph; a frame of the replay lands in a node, the same
// one every time, and frames from opposite corners land apart.
// route.goal replay | node: the goal's node from the replay state that looks most like the goal
// image; with node the achiever's target stays the goal image's own latent. The pose recorded with
// that replay state is where the agent placed the goal (ActInfo::goal_place, the eval's column).
TEST(Agent, GoalImagesArePlacedAtTheReplayStateThatLooksMostLikeThem) {
  const int S = tiny().first.world_model.image_size;
  auto replay = syntheticReplay(S, 400, 1, /*poses=*/true);
  auto corner = [&](int cx, int cy) {  // the replay's picture of the square at (cx, cy)
    core::Image img(S, S);
    for (int py = 0; py < S; ++py)
      for (int px = 0; px < S; ++px)
        if (std::abs(px - cx) < 2 && std::abs(py - cy) < 2) img.at(px, py)[0] = img.at(px, py)[1] = 255;
    return img;
  };
  struct Placed {
    int low, high;                 // the goal nodes of two corners' pictures
    std::vector<float> achieving;  // the first achiever-only action towards the low corner
    std::optional<core::Pose2> low_at, high_at;  // where the two corners were placed
  };
  auto place = [&](const std::string& goal) {
    auto [run, cfg] = tiny({"agent.route.mode=graph", "agent.route.goal=" + goal, "agent.route.nodes=8",
                            "agent.route.sequences=16", "agent.achiever.planner=gradient", "agent.achiever.plan_candidates=8"});
    Agent a(run, cfg);
    a.update(replay);
    EXPECT_THROW(a.beginGoal(corner(2, 2)), core::InvalidInput);  // no graph yet
    std::ostringstream log;
    a.buildRoutes(replay, log);
    auto nodeOf = [&](const core::Image& g) {
      a.beginGoal(g);
      return a.info().goal_node;
    };
    Placed p{nodeOf(corner(2, 2)), nodeOf(corner(S - 3, S - 3)), {}, {}, {}};
    p.high_at = a.info().goal_place;
    EXPECT_EQ(nodeOf(corner(2, 2)), p.low) << goal;
    p.low_at = a.info().goal_place;
    a.beginGoal(corner(2, 2), /*achiever_only=*/true);
    p.achieving = a.act(corner(S - 3, S - 3), true, false);
    return p;
  };
  const Placed latent = place("latent"), replayed = place("replay"), node = place("node");
  EXPECT_GE(replayed.low, 0);
  EXPECT_LT(replayed.low, 8);
  EXPECT_GE(replayed.high, 0);
  EXPECT_NE(replayed.low, replayed.high);
  EXPECT_EQ(node.low, replayed.low);
  EXPECT_EQ(node.high, replayed.high);
  EXPECT_EQ(node.achieving, latent.achieving);    // node: the planner's target is the goal's latent,
  EXPECT_NE(replayed.achieving, latent.achieving);  // replay: the retrieved state
  EXPECT_FALSE(latent.low_at);  // the goal's own latent has no recorded pose
  for (const Placed* p : {&replayed, &node}) {
    ASSERT_TRUE(p->low_at && p->high_at);
    auto l1 = [](const core::Pose2& q, double c) { return std::abs(q.x - c) + std::abs(q.y - c); };
    // A recorded square centre (the walk keeps to [2, S - 3]), the low corner's nearer its own corner.
    for (const auto& q : {*p->low_at, *p->high_at}) {
      EXPECT_GE(std::min(q.x, q.y), 2.0);
      EXPECT_LE(std::max(q.x, q.y), S - 3.0);
    }
    EXPECT_LT(l1(*p->low_at, 2), l1(*p->high_at, 2));
    EXPECT_LT(l1(*p->high_at, S - 3), l1(*p->low_at, S - 3));
  }
  // Without poses in the replay, no place is claimed.
  auto [run, cfg] = tiny({"agent.route.mode=graph", "agent.route.goal=node", "agent.route.nodes=8",
                          "agent.route.sequences=16", "agent.achiever.planner=gradient", "agent.achiever.plan_candidates=8"});
  Agent a(run, cfg);
  auto blind = syntheticReplay(S, 400, 1);
  a.update(blind);
  std::ostringstream log;
  a.buildRoutes(blind, log);
  a.beginGoal(corner(2, 2));
  EXPECT_GE(a.info().goal_node, 0);
  EXPECT_FALSE(a.info().goal_place);
}

// agent.route.finish path: in the achiever's phase the planner heads for a replay state of the
// goal's node a few states along a path to the goal's state, from the state that looks most like
// the frame: a frame elsewhere in the node is some states away (ActInfo::path_hops) and plans
// otherwise than straight at the goal; the goal image itself is at the path's end (0: the
// achiever's own target). finish achiever follows no path; path needs the goal's replay state.
TEST(Agent, TheLastLegFollowsThePathOverTheGoalNodesReplayStates) {
  const int S = tiny().first.world_model.image_size;
  auto replay = syntheticReplay(S, 400, 1, /*poses=*/true);
  auto square = [&](int cx, int cy) {
    core::Image img(S, S);
    for (int py = 0; py < S; ++py)
      for (int px = 0; px < S; ++px)
        if (std::abs(px - cx) < 2 && std::abs(py - cy) < 2) img.at(px, py)[0] = img.at(px, py)[1] = 255;
    return img;
  };
  auto agentWith = [&](const std::string& finish) {
    auto [run, cfg] = tiny({"agent.route.mode=graph", "agent.route.goal=replay", "agent.route.finish=" + finish,
                            "agent.route.nodes=2", "agent.route.sequences=16", "agent.achiever.planner=gradient",
                            "agent.achiever.plan_candidates=8", "agent.achiever.near_embed_distance=0"});
    auto a = std::make_unique<Agent>(run, cfg);
    a->update(replay);
    std::ostringstream log;
    a->buildRoutes(replay, log);
    return a;
  };
  auto path = agentWith("path"), direct = agentWith("achiever");
  const core::Image goal = square(S / 2, S / 2);
  auto firstAct = [&](Agent& a, const core::Image& frame) {
    a.beginGoal(goal, /*achiever_only=*/true);
    torch::manual_seed(7);
    return a.act(frame, true, false);
  };
  EXPECT_EQ(firstAct(*path, goal), firstAct(*direct, goal));  // at the path's end: the same target
  EXPECT_EQ(path->info().path_hops, 0);
  EXPECT_EQ(direct->info().path_hops, -1);
  // Frames of the walk, in the goal's node and joined to the goal's state: some states away.
  int followed = 0;
  for (int c = 3; c < S - 3; ++c) {
    const core::Image frame = square(c, S / 2 + 1);
    const auto via = firstAct(*path, frame);
    if (path->info().path_hops <= 0) continue;
    ++followed;
    EXPECT_NE(via, firstAct(*direct, frame)) << c;
    EXPECT_EQ(direct->info().path_hops, -1);
  }
  EXPECT_GE(followed, 1);
  EXPECT_THROW(tiny({"agent.route.mode=graph", "agent.route.finish=path"}), core::ConfigError);  // goal: latent
}

TEST(Agent, OverARouteGraphGoalsNeedTheGraphWhichLeavesLearningAsItWas) {
  const std::vector<std::string> graph = {"agent.route.mode=graph", "agent.route.nodes=8", "agent.route.sequences=8",
                                          "agent.achiever.plan_candidates=16"};
  auto [run, cfg] = tiny(graph);
  const int S = run.world_model.image_size;
  auto replay = syntheticReplay(S, 400, 1);
  core::Image obs(S, S), goal(S, S);
  for (auto& v : goal.data) v = 250;
  auto twoUpdates = [&](bool routes_between) {
    Agent a(run, cfg);
    a.update(replay);
    if (routes_between) {
      EXPECT_THROW(a.beginGoal(goal), core::InvalidInput);  // no graph yet: the error says what to call
      std::ostringstream log;
      a.buildRoutes(replay, log);
      EXPECT_NE(log.str().find("route graph: 8 nodes"), std::string::npos) << log.str();
    }
    return a.update(replay);
  };
  const Metrics without = twoUpdates(false), with = twoUpdates(true);
  EXPECT_EQ(without.at("wm/loss"), with.at("wm/loss"));
  EXPECT_EQ(without.at("achiever/return"), with.at("achiever/return"));

  {  // With the graph, a goal is driven hop by hop (or handed to the achiever in its node).
    Agent a(run, cfg);
    a.update(replay);
    std::ostringstream log;
    a.buildRoutes(replay, log);
    a.beginGoal(goal);
    for (int i = 0; i < 3; ++i) {
      auto act = a.act(obs, i == 0, false);
      for (float v : act) EXPECT_TRUE(v >= -1.0f && v <= 1.0f) << v;
      if (a.info().phase == core::Phase::Achiever) {
        EXPECT_TRUE(a.info().highway_arrived);  // in the goal's node
      }
    }
  }

  // A loaded checkpoint is another model: its graph is built again.
  Agent a(run, cfg);
  std::ostringstream log;
  a.buildRoutes(replay, log);
  const auto path = std::filesystem::temp_directory_path() / "drs_routes_ckpt.pt";
  a.save(path.string());
  a.load(path.string());
  EXPECT_THROW(a.beginGoal(goal), core::InvalidInput);
  std::filesystem::remove(path);
  // The paper's highway needs no graph.
  auto [run2, cfg2] = tiny();
  Agent b(run2, cfg2);
  EXPECT_FALSE(b.needsRoutes());
  b.buildRoutes(replay, log);  // a no-op
  b.beginGoal(goal);
}
