// The episode runner's stop rule, observer and trace over FakeEnv with an untrained tiny agent
// (what stops a trial and what the trace holds, not skill).
#include <gtest/gtest.h>

#include <sstream>

#include <torch/torch.h>

#include "dr_strategy/agent/episode_runner.hpp"
#include "dr_strategy/agent/learner.hpp"
#include "fake_env.hpp"

using namespace drs;
using namespace drs::agent;
using drs::test::FakeEnv;

namespace {

std::unique_ptr<Agent> tinyAgent(std::vector<std::string> overrides = {}) {
  learn::RunConfig run = learn::loadRunConfig("tiny", overrides);
  run.world_model.action_dim = 2;
  return std::make_unique<Agent>(run, parseAgent(core::YamlField(run.root["agent"], "tiny", "agent")));
}

GoalTarget target(FakeEnv& env, int goal, bool truth) {
  GoalTarget t{env.renderState(env.goals()[goal].state), std::nullopt};
  if (truth) t.truth = env.goals()[goal];
  return t;
}

}  // namespace

TEST(EpisodeRunner, TheStepLimitStopsAfterExactlyThatManyActsAndSteps) {
  FakeEnv env;
  auto agent = tinyAgent();
  GoalLimits lim;
  lim.max_steps = 7;
  GoalTrace t = reachGoal(env, *agent, target(env, 1, false), env.reset(0), lim);
  EXPECT_EQ(t.end, GoalEnd::StepLimit) << t.message;
  EXPECT_EQ(t.steps, 7);
  EXPECT_EQ(env.steps(), 7);
  EXPECT_EQ(t.distances.size(), 7u);
  EXPECT_EQ(t.states.size(), 8u);
  EXPECT_EQ(t.phases.size(), 8u);
  EXPECT_FALSE(t.success);
  EXPECT_DOUBLE_EQ(t.distance, t.distances.back());
}

TEST(EpisodeRunner, ZeroStepsMeansTheWorldsLimit) {
  FakeEnv env(16, 5);
  auto agent = tinyAgent();
  GoalTrace t = reachGoal(env, *agent, target(env, 1, false), env.reset(0), GoalLimits{});
  EXPECT_EQ(t.steps, 5);
}

TEST(EpisodeRunner, TheWorldsRuleEndsTheTrialBeforeTheAgentActsAgain) {
  FakeEnv env;
  auto agent = tinyAgent();
  // A start within the rule's 0.5 of the goal: success at step 0, no act, no step.
  const core::Pose2 g = env.goals()[0].state.pose;
  GoalTrace t = reachGoal(env, *agent, target(env, 0, true), env.place({g.x + 0.2, g.y, 0}), GoalLimits{});
  EXPECT_EQ(t.end, GoalEnd::Success);
  EXPECT_TRUE(t.success);
  EXPECT_EQ(t.steps, 0);
  EXPECT_TRUE(t.distances.empty());
  EXPECT_EQ(env.steps(), 0);
  // Without the truth the same start runs to the limit.
  GoalLimits lim;
  lim.max_steps = 3;
  GoalTrace u = reachGoal(env, *agent, target(env, 0, false), env.place({g.x + 0.2, g.y, 0}), lim);
  EXPECT_EQ(u.end, GoalEnd::StepLimit);
  EXPECT_EQ(u.steps, 3);
}

TEST(EpisodeRunner, ATrialStartsWhereTheCallerPutTheAgent) {
  FakeEnv env;
  auto agent = tinyAgent();
  GoalLimits lim;
  lim.max_steps = 2;
  GoalTrace t = reachGoal(env, *agent, target(env, 1, false), env.place({2, 3, 0}), lim);
  EXPECT_DOUBLE_EQ(t.states[0].pose.x, 2);
  EXPECT_DOUBLE_EQ(t.states[0].pose.y, 3);
  EXPECT_EQ(env.resets(), 0);
}

TEST(EpisodeRunner, TheReachDistanceIsCheckedAfterTheAct) {
  FakeEnv env;
  auto agent = tinyAgent();
  GoalLimits lim;
  lim.reach_distance = 1e9;  // any prediction is below it
  GoalTrace t = reachGoal(env, *agent, target(env, 1, false), env.reset(0), lim);
  EXPECT_EQ(t.end, GoalEnd::Reached) << t.message;
  EXPECT_EQ(t.steps, 0);
  EXPECT_EQ(t.distances.size(), 1u);
  EXPECT_EQ(env.steps(), 0);
}

TEST(EpisodeRunner, TheObserverSeesTheStartAndEveryStepAndCanStop) {
  FakeEnv env;
  auto agent = tinyAgent();
  std::vector<int> seen;
  std::vector<double> xs;
  GoalTrace t = reachGoal(env, *agent, target(env, 1, false), env.reset(0), GoalLimits{}, [&](const GoalStep& s) {
    seen.push_back(s.step);
    xs.push_back(s.obs.state.pose.x);
    return s.step < 3;
  });
  EXPECT_EQ(t.end, GoalEnd::Stopped);
  EXPECT_EQ(t.steps, 3);
  EXPECT_EQ(seen, (std::vector<int>{0, 1, 2, 3}));
  for (size_t k = 0; k < xs.size(); ++k) EXPECT_DOUBLE_EQ(xs[k], t.states[k].pose.x);
}

TEST(EpisodeRunner, TheTraceSeparatesTheHighwayFromTheAchiever) {
  FakeEnv env;
  // An untrained highway rarely arrives: it hands over at its step limit.
  auto agent = tinyAgent({"agent.strategy.highway_steps_eval=4"});
  GoalLimits lim;
  lim.max_steps = 10;
  GoalTrace t = reachGoal(env, *agent, target(env, 1, false), env.reset(0), lim);
  ASSERT_GE(t.switch_step, 0);
  ASSERT_LE(t.switch_step, 4);
  EXPECT_GE(t.landmark, 0);
  if (t.switch_step < 4) {
    EXPECT_TRUE(t.highway_arrived);
  }
  for (int k = 0; k <= t.steps; ++k)
    EXPECT_EQ(t.phases[k], k <= t.switch_step ? core::Phase::Highway : core::Phase::Achiever) << "state " << k;

  // Achiever only: the achiever drives from the start, no landmark.
  auto solo = tinyAgent({"agent.strategy.strategic_achieve=false"});
  GoalTrace u = reachGoal(env, *solo, target(env, 1, false), env.reset(0), lim);
  EXPECT_EQ(u.switch_step, 0);
  EXPECT_EQ(u.landmark, -1);
  for (core::Phase p : u.phases) EXPECT_EQ(p, core::Phase::Achiever);
}

TEST(EpisodeRunner, SameSeedSameTrace) {
  // Agents share torch's generator (seeded at construction): one agent at a time.
  GoalLimits lim;
  lim.max_steps = 12;
  auto run = [&] {
    FakeEnv env;
    auto agent = tinyAgent();
    return reachGoal(env, *agent, target(env, 1, true), env.reset(0), lim);
  };
  GoalTrace s = run(), t = run();
  ASSERT_EQ(s.steps, t.steps);
  for (int k = 0; k <= s.steps; ++k) {
    EXPECT_EQ(s.states[k].pose.x, t.states[k].pose.x);
    EXPECT_EQ(s.states[k].pose.y, t.states[k].pose.y);
  }
  EXPECT_EQ(s.distances, t.distances);
}

TEST(HighwayArrivals, CountsEveryEndOfAHighwayPhaseAndItsArrivals) {
  HighwayArrivals h;
  EXPECT_LT(h.rate(), 0);
  auto info = [](core::Phase p, bool arrived) {
    ActInfo i;
    i.phase = p;
    i.highway_arrived = arrived;
    return i;
  };
  for (const ActInfo& i : {info(core::Phase::Explorer, false), info(core::Phase::Highway, false), info(core::Phase::Highway, false),
                           info(core::Phase::Explorer, true), info(core::Phase::Explorer, true), info(core::Phase::Highway, true),
                           info(core::Phase::Explorer, false)})
    h.observe(i);
  EXPECT_EQ(h.picks, 2u);
  EXPECT_EQ(h.arrivals, 1u);
  EXPECT_DOUBLE_EQ(h.rate(), 0.5);
}

TEST(EpisodeRunner, AchieverOnlyTrialsHandOverAtTheFirstStep) {
  FakeEnv env;
  auto agent = tinyAgent();
  ASSERT_TRUE(agent->config().strategy.strategic_achieve);
  GoalLimits lim;
  lim.max_steps = 4;
  GoalTrace strategic = reachGoal(env, *agent, target(env, 1, false), env.reset(0), lim);
  EXPECT_EQ(strategic.phases[0], core::Phase::Highway);
  EXPECT_NE(strategic.switch_step, 0);
  EXPECT_GE(strategic.landmark, 0);
  lim.achiever_only = true;
  GoalTrace t = reachGoal(env, *agent, target(env, 1, false), env.reset(0), lim);
  EXPECT_EQ(t.switch_step, 0);
  EXPECT_EQ(t.landmark, -1);
  EXPECT_FALSE(t.highway_arrived);
  for (core::Phase p : t.phases) EXPECT_EQ(p, core::Phase::Achiever);
}

TEST(EpisodeRunner, NearStartEvaluationStartsEveryTrialAtTheRadiusAchieverOnly) {
  FakeEnv env(16, 50);
  auto agent = tinyAgent();
  EvalOptions o;
  o.trials = 3;
  o.seed = 1;
  o.near_radius = 2.0;
  o.max_steps = 6;
  std::ostringstream out;
  core::EvalReport r = evaluate(*agent, env, o, "", out);
  EXPECT_EQ(r.starts(), "near:2");
  ASSERT_EQ(r.trials().size(), 6u);
  EXPECT_EQ(env.resets(), 6);
  for (size_t i = 0; i < r.trials().size(); ++i) {
    const core::TrialRecord& t = r.trials()[i];
    const core::Goal& g = env.goals()[i / 3];
    // The fake's near start: the goal plus radius at angle seed + trial, clamped to the square.
    const double a = static_cast<double>(o.seed + i % 3);
    EXPECT_NEAR(t.states[0].pose.x, std::clamp(g.state.pose.x + 2 * std::cos(a), 0.0, 10.0), 1e-12);
    EXPECT_NEAR(t.states[0].pose.y, std::clamp(g.state.pose.y + 2 * std::sin(a), 0.0, 10.0), 1e-12);
    EXPECT_EQ(t.switch_step, 0);
    EXPECT_LE(t.steps, 6);
    for (core::Phase p : t.phases) EXPECT_EQ(p, core::Phase::Achiever);
  }
  EXPECT_EQ(r.goals()[0].highway_trials, 0);
  EXPECT_NE(out.str().find("near:2 starts (achiever only)"), std::string::npos) << out.str();
  EXPECT_NE(r.goalLine(0).find("achiever only"), std::string::npos) << r.goalLine(0);
  // From the world's start the same agent begins with the highway.
  o.near_radius = 0;
  core::EvalReport w = evaluate(*agent, env, o, "", out);
  EXPECT_EQ(w.starts(), "world");
  EXPECT_EQ(w.goals()[0].highway_trials, 3);
  EXPECT_DOUBLE_EQ(w.trials()[0].states[0].pose.x, 5);
  // The agent's draws come from streams of their own: the same seed, the same trials.
  o.seed = 5;
  auto poses = [](const core::EvalReport& r) {
    std::vector<double> v;
    for (const auto& t : r.trials())
      for (const auto& s : t.states) v.push_back(s.pose.x), v.push_back(s.pose.y);
    return v;
  };
  const auto first = poses(evaluate(*agent, env, o, "", out));
  EXPECT_EQ(poses(evaluate(*agent, env, o, "", out)), first);
  o.seed = 6;
  EXPECT_NE(poses(evaluate(*agent, env, o, "", out)), first);  // another seed: other trials
  // ...and the evaluations left the global stream alone: the draws after them follow on.
  torch::manual_seed(0);
  const auto a = torch::rand({4});
  torch::manual_seed(0);
  evaluate(*agent, env, o, "", out);
  EXPECT_TRUE(torch::equal(torch::rand({4}), a));
  o.seed = 5;
  // Some goals only, by name; a name the world lacks is refused with the world's names.
  o.goals = {env.goals()[1].name};
  core::EvalReport one = evaluate(*agent, env, o, "", out);
  ASSERT_EQ(one.goals().size(), 1u);
  EXPECT_EQ(one.goals()[0].name, env.goals()[1].name);
  EXPECT_EQ(one.trials().size(), 3u);
  // ...whose trials are the whole evaluation's for that goal (a stream per goal), also at seed 0.
  for (std::uint64_t seed : {0, 5}) {
    o.seed = seed;
    o.goals.clear();
    const auto all = poses(evaluate(*agent, env, o, "", out));
    o.goals = {env.goals()[1].name};
    const auto second = poses(evaluate(*agent, env, o, "", out));
    ASSERT_LT(second.size(), all.size());
    EXPECT_EQ(std::vector<double>(all.end() - second.size(), all.end()), second) << "seed " << seed;
  }
  o.goals = {"nowhere"};
  try {
    evaluate(*agent, env, o, "", out);
    ADD_FAILURE() << "an unknown goal was accepted";
  } catch (const core::InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("no goal 'nowhere'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(env.goals()[0].name), std::string::npos) << e.what();
  }
}
