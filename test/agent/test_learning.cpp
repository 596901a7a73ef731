// Learning end to end on a tiny world (test/data/tiny_room.yaml, tiny preset): after training,
// the achiever gets closer to nearby goal images than the same agent did before training.
//
// The cpu preset's achiever, the gradient planner over the world model, does (the enabled test
// below): it learns as its world model learns the room. The paper's learned achiever does not yet
// (the disabled test). Measured for the learned one (one thread, seed 0, 1,180 updates, about
// 110 s): mean closest approach 1.39 before and 1.43 after (4 trials per goal); a run of the same
// training evaluated with 2 trials gave 1.07, so the difference is evaluation noise. The trained
// achiever's trajectories barely depend on the goal (issue 5's note). Why (docs/experiments.md,
// 2026-12-13): the achiever's action means saturate within ~200 updates (achiever/saturated 0.9),
// to the same corner whatever the reward (also with the reward set to zero), and then every goal
// gets the same action. Two limits were measured (docs/experiments.md, "How faithful is imagination"):
// imagined open-loop, the replay's own actions close only 18-38% of the deter distance to a goal
// in this room (achiever/replay_progress), and the achiever closes 3% of it. On the four_rooms
// compass model (docs/experiments.md, 2026-12-18) the learned achiever does improve, but only
// from about 10,000 updates on (mean closest 2.73 -> 1.60 in 30,000 updates, 73 minutes): far
// beyond this test's budget of about 3 minutes. Enable it when it passes.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <sstream>

#include "dr_strategy/agent/learner.hpp"
#include "dr_strategy/agent/run_dir.hpp"
#include "dr_strategy/core/collect.hpp"
#include "dr_strategy/learn/wm_tools.hpp"
#include "dr_strategy/sim/make_env.hpp"

using namespace drs;
using namespace drs::sim;
using namespace drs::agent;
namespace fs = std::filesystem;

namespace {
core::EvalReport evalRun(const std::string& run_dir, const std::string& world) {
  auto agent = loadRun(run_dir, 1);
  EnvOptions eo;
  eo.image_size = agent->imageSize();
  auto env = makeEnv(world, eo);
  std::ostringstream quiet;
  EvalOptions eval;
  eval.trials = 4;
  return evaluate(*agent, *env, eval, "", quiet);
}
}  // namespace

TEST(Learning, DISABLED_LearnedAchieverGetsCloserToNearbyGoalsAfterTraining) {
  const char* src = std::getenv("DRS_SOURCE_DIR");
  ASSERT_NE(src, nullptr) << "DRS_SOURCE_DIR is set by ctest";
  TrainOptions o;
  o.world = std::string(src) + "/test/data/tiny_room.yaml";
  o.preset = "tiny";
  o.seed = 0;
  o.threads = 1;  // deterministic, and no OpenMP spin-waiting when the machine is loaded
  o.final_eval = false;
  // The achiever alone (no landmark first).
  o.overrides = {"agent.strategy.strategic_achieve=false"};
  o.out = (fs::temp_directory_path() / "drs_learning_test").string();
  fs::remove_all(o.out);
  std::ostringstream log;
  o.frames = 200;  // the seed frames: no update yet
  ASSERT_EQ(train(o, log), 0) << log.str();
  core::EvalReport before = evalRun(o.out, o.world);
  o.frames = 12000;  // resumes the same run: 1,180 updates
  ASSERT_EQ(train(o, log), 0) << log.str();
  core::EvalReport after = evalRun(o.out, o.world);
  // Start: 1.5 (the four axis goals) to 2.0 (the diagonal ones) from every goal.
  EXPECT_LT(after.meanClosest(), before.meanClosest() - 0.2)
      << "closest approach before " << before.meanClosest() << ", after " << after.meanClosest();
  EXPECT_GE(after.successRate(), before.successRate());
  fs::remove_all(o.out);
}

TEST(Learning, PlannerAchieverReachesNearbyGoalsOnceTheWorldModelHasLearnedTheRoom) {
  // The cpu preset's achiever (agent.achiever.planner=gradient, world_model.compass) from near
  // starts, 1.5 units from each goal, 15 steps, on the world model of `drs train-wm` over a random
  // walk of the room: before its first update and after 2,000 (resumed). Measured (one thread,
  // 2026-12-24, 8 goals x 4 trials): this test, success 6/32 -> 14/32, mean closest 1.17 -> 0.76
  // (2026-12-25, a stream per goal in the evaluation: 6/32 -> 16/32, 1.26 -> 0.78).
  // By hand (drs collect, train-wm, train-achiever --updates 0; "before" after one update): seed 0
  // 5/32 -> 13/32, 1.32 -> 0.79 (1,000 updates: 10/32, 0.92); seed 1 of the walk and the model
  // 2/32 -> 15/32, 1.40 -> 0.80 (1,000: 6/32, 1.11, too close to call). About 60 s of one core.
  const char* src = std::getenv("DRS_SOURCE_DIR");
  ASSERT_NE(src, nullptr) << "DRS_SOURCE_DIR is set by ctest";
  const std::string world = std::string(src) + "/test/data/tiny_room.yaml";
  const fs::path dir = fs::temp_directory_path() / "drs_learning_planner";
  fs::remove_all(dir);
  EnvOptions eo;
  eo.image_size = 16;  // the tiny preset's
  auto env = makeEnv(world, eo);
  core::CollectOptions walk;
  walk.steps = 10000;
  walk.repeat = 4;  // as the cpu preset's seed frames
  core::collectRandom(*env, walk, (dir / "data").string());

  learn::TrainWmOptions wm;
  wm.data_dir = (dir / "data").string();
  wm.preset = "tiny";
  wm.out_dir = (dir / "wm").string();
  wm.threads = 1;
  wm.overrides = {"world_model.compass=true"};
  auto reach = [&](int updates) {
    wm.updates = updates;
    std::ostringstream log;
    EXPECT_EQ(learn::trainWorldModel(wm, log), 0) << log.str();
    auto [run, cfg] = storedConfigs(wm.out_dir + "/config.yaml", {"agent.achiever.planner=gradient"});
    run.threads = 1;
    Agent agent(run, cfg);
    agent.loadWorldModel(wm.out_dir + "/checkpoint.pt");
    EvalOptions eval;
    eval.trials = 4;
    eval.seed = 1000;
    eval.near_radius = 1.5;
    eval.max_steps = 15;
    std::ostringstream quiet;
    return evaluate(agent, *env, eval, "", quiet);
  };
  const core::EvalReport before = reach(0);
  const core::EvalReport after = reach(2000);
  std::cout << "before:" << before.summaryLine() << "after:" << after.summaryLine();
  EXPECT_EQ(after.trials().size(), 32u);
  EXPECT_LT(after.meanClosest(), before.meanClosest() - 0.3)
      << "closest approach before " << before.meanClosest() << ", after " << after.meanClosest();
  EXPECT_GE(after.successRate(), before.successRate() + 0.15)
      << "success before " << before.successRate() << ", after " << after.successRate();
  fs::remove_all(dir);
}
