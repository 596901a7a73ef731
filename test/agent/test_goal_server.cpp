// The dr_strategy node's serve rules (GoalServer) without a roscore: busy refusals, an action
// goal preempting another, checkpoints announced during a goal loaded before the next one.
#include <gtest/gtest.h>

#include <condition_variable>
#include <future>
#include <mutex>

#include "dr_strategy/agent/goal_server.hpp"
#include "fake_env.hpp"

using namespace drs;
using namespace drs::agent;
using drs::test::FakeEnv;

namespace {

std::unique_ptr<Agent> tinyAgent() {
  learn::RunConfig run = learn::loadRunConfig("tiny");
  run.world_model.action_dim = 2;
  return std::make_unique<Agent>(run, parseAgent(core::YamlField(run.root["agent"], "tiny", "agent")));
}

// A gate a running goal's observer waits at until the test opens it.
struct Gate {
  std::mutex m;
  std::condition_variable cv;
  bool reached = false, open = false;
  bool pass() {
    std::unique_lock<std::mutex> l(m);
    reached = true;
    cv.notify_all();
    cv.wait(l, [&] { return open; });
    return true;
  }
  void waitReached() {
    std::unique_lock<std::mutex> l(m);
    cv.wait(l, [&] { return reached; });
  }
  void release() {
    std::lock_guard<std::mutex> l(m);
    open = true;
    cv.notify_all();
  }
};

struct Fixture {
  FakeEnv env;
  std::unique_ptr<Agent> agent = tinyAgent();
  std::vector<std::string> events;  // loads and goal starts, in order
  std::mutex events_mutex;
  GoalServer server{env, *agent, [this] { return env.observe(true); }, [this](const std::string& p) {
                      std::lock_guard<std::mutex> l(events_mutex);
                      events.push_back("load " + p);
                    }};
  GoalTarget goal{env.renderState(env.goals()[1].state), std::nullopt};
  GoalLimits limits(int steps) {
    GoalLimits l;
    l.max_steps = steps;
    return l;
  }
  // A goal whose observer stops at `gate` on its first step.
  std::future<ServeResult> gated(GoalCaller c, Gate& gate, int steps = 5) {
    return std::async(std::launch::async, [this, c, &gate, steps] {
      return server.serve(c, goal, limits(steps), {}, [&gate](const GoalStep& s) { return s.step != 1 || gate.pass(); });
    });
  }
};

}  // namespace

TEST(GoalServer, AServiceGoalWhileAnyGoalRunsIsRefused) {
  Fixture f;
  for (GoalCaller running : {GoalCaller::Service, GoalCaller::Action}) {
    Gate gate;
    auto first = f.gated(running, gate);
    gate.waitReached();
    EXPECT_TRUE(f.server.busy());
    ServeResult r = f.server.serve(GoalCaller::Service, f.goal, f.limits(3));
    EXPECT_FALSE(r.accepted);
    EXPECT_NE(r.refusal.find("busy"), std::string::npos) << r.refusal;
    gate.release();
    ServeResult done = first.get();
    ASSERT_TRUE(done.accepted);
    EXPECT_EQ(done.trace.steps, 5);
    EXPECT_FALSE(f.server.busy());
  }
}

TEST(GoalServer, AnActionGoalWhileAServiceGoalRunsIsRefused) {
  Fixture f;
  Gate gate;
  auto service = f.gated(GoalCaller::Service, gate);
  gate.waitReached();
  ServeResult r = f.server.serve(GoalCaller::Action, f.goal, f.limits(3));
  EXPECT_FALSE(r.accepted);
  EXPECT_NE(r.refusal.find("service goal is running"), std::string::npos) << r.refusal;
  gate.release();
  EXPECT_TRUE(service.get().accepted);
}

TEST(GoalServer, ANewActionGoalPreemptsTheRunningOne) {
  Fixture f;
  Gate gate;
  auto first = std::async(std::launch::async, [&] {
    return f.server.serve(GoalCaller::Action, f.goal, f.limits(100000), {}, [&gate](const GoalStep& s) {
      if (s.step == 1) gate.pass();
      return true;
    });
  });
  gate.waitReached();
  gate.release();  // the first goal runs on; the second must stop it to start
  ServeResult second = f.server.serve(GoalCaller::Action, f.goal, f.limits(3));
  ServeResult r = first.get();
  ASSERT_TRUE(r.accepted);
  EXPECT_EQ(r.trace.end, GoalEnd::Stopped) << r.trace.message;
  EXPECT_LT(r.trace.steps, 100000);
  ASSERT_TRUE(second.accepted) << second.refusal;
  EXPECT_EQ(second.trace.end, GoalEnd::StepLimit);
  EXPECT_EQ(second.trace.steps, 3);
}

TEST(GoalServer, StopIsPolledBeforeEveryAct) {
  Fixture f;
  int polls = 0;
  ServeResult r = f.server.serve(GoalCaller::Service, f.goal, f.limits(50), [&] { return ++polls > 4; });
  ASSERT_TRUE(r.accepted);
  EXPECT_EQ(r.trace.end, GoalEnd::Stopped);
  EXPECT_EQ(r.trace.steps, 4);
}

TEST(GoalServer, ACheckpointAnnouncedDuringAGoalLoadsBeforeTheNextGoal) {
  Fixture f;
  EXPECT_TRUE(f.server.announce("idle.pt"));  // idle: at once
  ASSERT_EQ(f.events, (std::vector<std::string>{"load idle.pt"}));
  Gate gate;
  auto first = f.gated(GoalCaller::Action, gate);
  gate.waitReached();
  EXPECT_FALSE(f.server.announce("a.pt"));
  EXPECT_FALSE(f.server.announce("b.pt"));  // the latest announcement wins
  gate.release();
  ASSERT_TRUE(first.get().accepted);
  EXPECT_EQ(f.events.size(), 1u);  // nothing loaded during the goal
  ServeResult next = f.server.serve(GoalCaller::Service, f.goal, f.limits(2), {}, [&](const GoalStep& s) {
    if (s.step == 0) {
      std::lock_guard<std::mutex> l(f.events_mutex);
      f.events.push_back("goal");
    }
    return true;
  });
  ASSERT_TRUE(next.accepted);
  EXPECT_EQ(f.events, (std::vector<std::string>{"load idle.pt", "load b.pt", "goal"}));
}

TEST(GoalServer, AFailingTrialFreesTheServer) {
  Fixture f;
  EXPECT_THROW(f.server.serve(GoalCaller::Service, f.goal, f.limits(5), {},
                              [](const GoalStep& s) -> bool { throw core::InvalidInput("refused action"); }),
               core::InvalidInput);
  EXPECT_FALSE(f.server.busy());
  EXPECT_TRUE(f.server.serve(GoalCaller::Service, f.goal, f.limits(1)).accepted);
}
