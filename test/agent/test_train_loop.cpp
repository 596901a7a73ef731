// An actor of a fleet (TrainOptions::learn false): trainOnEnv acts and reports every step, but
// keeps no replay and never updates; its model comes only through on_episode_start, which runs
// at the session's first observation and at every episode start, never within an episode.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>
#include <unistd.h>

#include "dr_strategy/agent/run_dir.hpp"
#include "dr_strategy/agent/train_loop.hpp"
#include "dr_strategy/core/error.hpp"
#include "fake_env.hpp"

using namespace drs;
using namespace drs::agent;
namespace fs = std::filesystem;

namespace {
// FakeEnv in episodes of `period` steps (the step that starts one is is_first).
class EpisodicFake : public test::FakeEnv {
 public:
  explicit EpisodicFake(int period) : FakeEnv(16), period_(period) {}
  core::Observation step(const std::vector<float>& a) override {
    core::Observation o = FakeEnv::step(a);
    o.is_first = steps() % period_ == 0;
    return o;
  }

 private:
  int period_;
};

// FakeEnv whose motors do nothing: every step shows the same image.
class StuckFake : public test::FakeEnv {
 public:
  StuckFake() : FakeEnv(16) {}
  core::Observation step(const std::vector<float>& a) override { return FakeEnv::step(std::vector<float>(a.size(), 0.0f)); }
};

// A tiny-preset session over the fake world: `frames` frames into `out`, one thread, no final
// evaluation, with `overrides`.
TrainOptions tinySession(const fs::path& out, std::uint64_t frames, std::vector<std::string> overrides) {
  TrainOptions o;
  o.world = "fake";
  o.preset = "tiny";
  o.out = out.string();
  o.frames = frames;
  o.threads = 1;
  o.final_eval = false;
  o.overrides = std::move(overrides);
  return o;
}
}  // namespace

TEST(Actor, ActsWithoutLearningAndTakesModelsOnlyAtEpisodeStarts) {
  const fs::path dir = fs::temp_directory_path() / ("drs_test_actor_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  // A learner's checkpoint for the actor to take.
  const std::string learner = (dir / "learner.pt").string();
  {
    TrainOptions lo;
    lo.world = "fake";
    lo.preset = "tiny";
    lo.out = (dir / "learner").string();
    auto [run, cfg] = runConfigs(lo);
    run.world_model.action_dim = 2;
    Agent a(run, cfg);
    a.save(learner);
  }
  EpisodicFake env(50);
  TrainOptions o = tinySession(dir / "actor", 260, {"agent.train.seed_frames=30"});  // the policy acts from frame 30
  o.learn = false;
  TrainHooks h;
  std::uint64_t frames = 0;
  bool last_first = false, updated = false, acted = false;
  std::vector<std::uint64_t> starts;
  h.on_step = [&](Agent&, const TrainStep& s) {
    frames = s.frames;
    last_first = s.obs.is_first;
    updated |= s.update != nullptr;
    acted |= s.acting;
  };
  h.on_episode_start = [&](Agent& a) {
    EXPECT_TRUE(last_first || frames == 0) << "called within an episode at frame " << frames;
    starts.push_back(frames);
    if (frames == 100) a.load(learner, true);
  };
  std::ostringstream log;
  ASSERT_EQ(trainOnEnv(o, env, log, h), 0) << log.str();
  EXPECT_EQ(starts, (std::vector<std::uint64_t>{0, 50, 100, 150, 200, 250}));
  EXPECT_TRUE(acted);
  EXPECT_FALSE(updated);
  EXPECT_NE(log.str().find("acting (learning off)"), std::string::npos) << log.str();
  // Its run directory holds its checkpoint and state, no replay.
  EXPECT_TRUE(fs::exists(dir / "actor" / "checkpoint.pt"));
  std::size_t chunks = 0;
  if (fs::exists(dir / "actor" / "replay"))
    for (const auto& e : fs::directory_iterator(dir / "actor" / "replay")) chunks += e.path().extension() == ".drsr";
  EXPECT_EQ(chunks, 0u);
  // drs eval --set and serve's ~set: a loaded run acts with agent.* overrides; the rest is the
  // checkpoint's and is refused.
  const std::string actor = (dir / "actor").string();
  EXPECT_EQ(loadRun(actor, 1, {"agent.achiever.planner=gradient"})->config().achiever.planner, "gradient");
  EXPECT_EQ(loadRun(actor, 1)->config().achiever.planner, "policy");
  // A route graph needs the run's replay, and this actor kept none.
  EXPECT_THROW(loadRun(actor, 1, {"agent.route.mode=graph"}), core::DataError);
  EXPECT_THROW(loadRun(actor, 1, {"world_model.rssm.deter=8"}), core::ConfigError);
  EXPECT_THROW(loadRun(actor, 1, {"agent.achiever.planner=dijkstra"}), core::ConfigError);
  fs::remove_all(dir);
}

TEST(Learner, ExploresOverARouteGraphRebuiltFromItsReplay) {
  const fs::path dir = fs::temp_directory_path() / ("drs_test_routes_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  EpisodicFake env(100);
  TrainOptions o = tinySession(
      dir / "run", 300,
      {"agent.train.seed_frames=100", "agent.route.mode=graph", "agent.route.explore=true", "agent.route.nodes=3",
       "agent.route.sequences=32", "agent.route.min_edge=1", "agent.route.rebuild_every=50",
       "agent.achiever.plan_candidates=8", "agent.strategy.curious_every=20", "agent.strategy.highway_steps_train=10"});
  TrainHooks h;
  int routed = 0, highway = 0;
  std::ostringstream hops;
  h.on_step = [&](Agent& a, const TrainStep& s) {
    if (!s.acting || a.info().phase != core::Phase::Highway) return;
    ++highway;
    hops << a.info().route_hops << " ";
    routed += a.info().route_node >= 0;  // driven over the graph towards the curious landmark's node
  };
  std::ostringstream log;
  ASSERT_EQ(trainOnEnv(o, env, log, h), 0) << log.str();
  EXPECT_GT(highway, 0);
  EXPECT_GT(routed, 0) << "no highway step was routed over the graph: " << hops.str() << "\n" << log.str();
  EXPECT_NE(log.str().find("frame 110: route graph: 3 nodes"), std::string::npos) << log.str();
  EXPECT_LT(routed, highway);  // the learned highway drove before the first graph
  // Loaded to serve or evaluate (drs eval, the node), the run builds its graph from its replay.
  std::ostringstream load_log;
  auto served = loadRun(o.out, 1, {}, &load_log);
  EXPECT_NE(load_log.str().find("route graph: 3 nodes"), std::string::npos) << load_log.str();
  served->beginGoal(env.renderState(env.goals()[0].state));
  EXPECT_EQ(served->act(env.reset(0).image, true, false).size(), 2u);
  fs::remove_all(dir);
}

// agent.train.seed_repeat: the seed phase's random actions are held for R steps (a new one at
// each episode start), as drs collect --repeat R; 1 draws a new action every step.
TEST(Learner, SeedFramesHoldEachRandomActionForSeedRepeatSteps) {
  struct Step {
    std::uint64_t frames;
    bool first;
    std::vector<float> action;
  };
  auto seedSteps = [](int repeat) {
    const fs::path dir = fs::temp_directory_path() / ("drs_test_seed_" + std::to_string(::getpid()));
    fs::remove_all(dir);
    EpisodicFake env(50);
    const TrainOptions o =
        tinySession(dir, 90, {"agent.train.seed_frames=90", "agent.train.seed_repeat=" + std::to_string(repeat)});
    std::vector<Step> steps;
    TrainHooks h;
    h.on_step = [&](Agent&, const TrainStep& s) {
      EXPECT_FALSE(s.acting);
      steps.push_back({s.frames, s.obs.is_first, s.action});
    };
    std::ostringstream log;
    EXPECT_EQ(trainOnEnv(o, env, log, h), 0) << log.str();
    fs::remove_all(dir);
    return steps;
  };
  const auto held = seedSteps(4), fresh = seedSteps(1);
  ASSERT_EQ(held.size(), 91u);  // the reset's observation and 90 steps
  int same = 0, changed = 0;
  for (std::size_t i = 2; i < held.size(); ++i) {
    const Step &now = held[i], &before = held[i - 1];
    if (now.first || before.first) continue;  // an episode's first step stores no action
    const bool drawn = (now.frames - 1) % 4 == 0;  // the step taken at frames % 4 == 0 draws anew
    (now.action == before.action ? same : changed) += 1;
    if (drawn) {
      EXPECT_NE(now.action, before.action) << "frame " << now.frames;
    } else {
      EXPECT_EQ(now.action, before.action) << "frame " << now.frames;
    }
  }
  EXPECT_GT(same, 3 * changed / 2);
  EXPECT_GT(changed, 15);
  for (std::size_t i = 2; i < fresh.size(); ++i) {
    if (!fresh[i].first && !fresh[i - 1].first) {
      EXPECT_NE(fresh[i].action, fresh[i - 1].action) << "frame " << fresh[i].frames;
    }
  }
}

// drs train reports the share of recent acting steps whose image did not change: all of them
// where the motors do nothing, fewer where the point moves.
TEST(Learner, ReportsTheShareOfActingStepsThatDidNotMove) {
  auto lastStill = [](core::Env& env, const fs::path& dir) {
    fs::remove_all(dir);
    std::ostringstream log;
    EXPECT_EQ(trainOnEnv(tinySession(dir, 115, {"agent.train.seed_frames=60", "agent.train.train_every=1"}), env, log), 0) << log.str();
    std::ifstream m(dir / "metrics.jsonl");
    std::string line, last;
    while (std::getline(m, line))
      if (line.find("acting_still") != std::string::npos) last = line;
    fs::remove_all(dir);
    const auto at = last.find("\"acting_still\": ");
    EXPECT_NE(at, std::string::npos) << log.str();
    return at == std::string::npos ? -1.0 : std::stod(last.substr(at + 16));
  };
  const fs::path dir = fs::temp_directory_path() / ("drs_test_still_" + std::to_string(::getpid()));
  StuckFake stuck;
  EpisodicFake moving(1000);
  EXPECT_DOUBLE_EQ(lastStill(stuck, dir), 1.0);
  const double moved = lastStill(moving, dir);
  EXPECT_GE(moved, 0.0);
  EXPECT_LT(moved, 1.0);
}

// Goal evaluations come after every eval_every frames of acting, at seed_frames + k * eval_every:
// none while the seed frames are random (nothing is learned yet), each once, and at the same
// frames when the run is resumed between them; at a last frame that is an evaluation's, once.
TEST(Learner, EvaluatesEveryEvalEveryFramesOfActingAcrossAResumeAndOnceAtTheEnd) {
  const fs::path dir = fs::temp_directory_path() / ("drs_test_evals_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  std::vector<std::uint64_t> at;
  std::uint64_t frames = 0;
  TrainHooks h;
  h.on_step = [&](Agent&, const TrainStep& s) { frames = s.frames; };
  h.evaluate = [&](Agent&, const std::string& out) {
    EXPECT_EQ(out, (dir / ("eval_" + std::to_string(frames))).string());
    at.push_back(frames);
    return core::EvalReport("fake");
  };
  const std::vector<std::string> sets = {"agent.train.seed_frames=60", "agent.train.eval_every=25",
                                         "agent.train.train_every=5"};
  for (std::uint64_t until : {95, 150}) {  // stopped at 95 and resumed to 150
    test::FakeEnv env(16);
    std::ostringstream log;
    ASSERT_EQ(trainOnEnv(tinySession(dir, until, sets), env, log, h), 0) << log.str();
  }
  EXPECT_EQ(at, (std::vector<std::uint64_t>{85, 110, 135}));
  // A run whose last frame is an evaluation's, with the final evaluation on: evaluated once
  // there, as the final one (RUN/eval).
  fs::remove_all(dir);
  at.clear();
  std::vector<std::string> outs;
  h.evaluate = [&](Agent&, const std::string& out) {
    at.push_back(frames);
    outs.push_back(out);
    return core::EvalReport("fake");
  };
  test::FakeEnv env(16);
  std::ostringstream log;
  TrainOptions o = tinySession(dir, 110, sets);
  o.final_eval = true;
  ASSERT_EQ(trainOnEnv(o, env, log, h), 0) << log.str();
  EXPECT_EQ(at, (std::vector<std::uint64_t>{85, 110}));
  EXPECT_EQ(outs.back(), (dir / "eval").string());
  fs::remove_all(dir);
}

// The imagination-fidelity measurement (metrics.jsonl, curves.png) comes every fidelity_every
// frames of acting: once right after the seed frames (the model before learning), then at each
// multiple, not once for every multiple that passed during the seed frames.
TEST(Learner, MeasuresFidelityOnceAfterTheSeedFramesThenEveryFidelityEvery) {
  const fs::path dir = fs::temp_directory_path() / ("drs_test_fidelity_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  test::FakeEnv env(16);
  std::ostringstream log;
  ASSERT_EQ(trainOnEnv(tinySession(dir, 1450, {"agent.train.seed_frames=1000", "agent.train.fidelity_every=200",
                                               "agent.train.train_every=10"}),
                       env, log),
            0)
      << log.str();
  std::ifstream metrics(dir / "metrics.jsonl");
  std::vector<long> at;
  for (std::string line; std::getline(metrics, line);)
    if (line.find("fidelity/pos_k15") != std::string::npos) at.push_back(std::stol(line.substr(line.find(':') + 1)));
  EXPECT_EQ(at, (std::vector<long>{1001, 1200, 1400}));
  fs::remove_all(dir);
}
