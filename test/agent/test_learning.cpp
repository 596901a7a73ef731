// Learning end to end on a tiny world (test/data/tiny_room.yaml, tiny preset): after training,
// the achiever gets closer to nearby goal images than the same agent did before training.
//
// DISABLED: the agent does not pass it yet. Measured (one thread, seed 0, 1,180 updates, about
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
// beyond this test's budget of about 3 minutes. Nor does the cpu preset's achiever, the gradient
// planner, pass it on this budget (2026-12-24, `agent.achiever.planner=gradient` and the compass
// on the same tiny training): closest 1.29 before and 1.24 after, success 5/32 and 2/32; the
// tiny world model at 1,180 updates does not yet hold the place. Enable it when it passes.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <sstream>

#include "dr_strategy/agent/learner.hpp"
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

TEST(Learning, DISABLED_AchieverGetsCloserToNearbyGoalsAfterTraining) {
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
